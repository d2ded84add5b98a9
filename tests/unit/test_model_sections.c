/* The model-file sections for journal bearings, rigid links, magnetic
 * controls, harmonic loads, base motion and operating conditions
 * (src/model/parse.c, src/model/validate.c, docs/model-format.md).
 * Expected values are the numbers written in the YAML texts below; speeds
 * with units convert by 1 rpm = 2π/60 rad/s and 1 Hz = 2π rad/s; error
 * positions are counted by hand from the texts. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/model.h"

#define N(a) (sizeof(a) / sizeof((a)[0]))
#define PI 3.14159265358979323846

static whirl_model *parse_ok(const char *text) {
  whirl_model *m = NULL;
  whirl_error err;
  whirl_status st = whirl_model_parse(text, strlen(text), "s.yaml", &m, &err);
  if (st != WHIRL_OK) print_error("unexpected failure: %d:%d: %s\n--- input ---\n%s\n", err.line, err.col, err.message, text);
  assert_int_equal(st, WHIRL_OK);
  assert_non_null(m);
  return m;
}

typedef struct bad_case {
  const char *text;
  whirl_status code;
  int line, col;
  const char *fragment;
} bad_case;

static bool check_bad(const bad_case *c) {
  whirl_model *m = (whirl_model *)1;
  whirl_error err;
  whirl_status st = whirl_model_parse(c->text, strlen(c->text), "s.yaml", &m, &err);
  bool ok = st == c->code && err.line == c->line && err.col == c->col && strstr(err.message, c->fragment) && m == NULL;
  if (!ok)
    print_error("input:\n%s\nexpected [%d] %d:%d: ...%s...\n     got [%d] %d:%d: %s\n\n", c->text, c->code, c->line,
                c->col, c->fragment, st, err.line, err.col, err.message);
  if (st == WHIRL_OK) whirl_model_free(m);
  return ok;
}

static void expect_bad_all(const bad_case *cases, size_t n) {
  size_t failed = 0;
  for (size_t i = 0; i < n; i++) failed += !check_bad(&cases[i]);
  assert_int_equal(failed, 0);
}

/* Nodes 1..5; HEAD is lines 1-7, the next line is 8. */
#define HEAD           \
  "whirl: 1\n"         \
  "nodes:\n"           \
  "  - {id: 1, z: 0}\n" \
  "  - {id: 2, z: 0.1}\n" \
  "  - {id: 3, z: 0.2}\n" \
  "  - {id: 4, z: 0.3}\n" \
  "  - {id: 5, z: 0.4}\n"

/* Every key of every new section, none at its default. */
static const char *const full_model =
    HEAD
    "journal_bearings:\n"
    "  - {node: 2, to: 5, model: finite, diameter: 0.05, length: 0.02, clearance: 5e-5,\n"
    "     viscosity: 0.03, cavitation: reynolds, eps_max: 0.9, n_theta: 64, n_axial: 8,\n"
    "     tol: 1e-4, feed_at_max_film: true}\n"
    "  - {node: 4, model: seed002_printed, diameter: 0.1, length: 0.4, clearance: 1e-4,\n"
    "     viscosity: 0.01, cavitation: positive_pressure, feed_at_max_film: 0}\n"
    "  - {node: 3, model: long, diameter: 0.1, length: 0.4, clearance: 1e-4, viscosity: 0.01,\n"
    "     cavitation: pi_film}\n"
    "  - {node: 1, model: short, diameter: 0.1, length: 0.02, clearance: 1e-4, viscosity: 0.01}\n"
    "rigid_links:\n"
    "  - {master: 3, slaves: [2, 4]}\n"
    "  - master: 1\n"
    "    slaves:\n"
    "      - 5\n"
    "magnetic_controls:\n"
    "  - {node: 3, to: 1, kp: 1.5e5, kd: 120, x0: 1e-5, y0: -2e-5, eta: 0.6, kz: 3e5,\n"
    "     beta: 2.5, sigma: -0.5, n: 1.5}\n"
    "  - {node: 2, kp: -1e4}\n"
    "harmonic_loads:\n"
    "  - {node: 2, fx: 1, fy: 2, fz: 3, mx: 4, my: 5, mz: 6, freq: 100, phase: 0.25}\n"
    "  - {node: 4, fy: -7.5, freq: 50}\n"
    "base_motion:\n"
    "  x: 1e-3\n"
    "  y: 2e-3\n"
    "  z: 3e-3\n"
    "  tx: 4e-4\n"
    "  ty: 5e-4\n"
    "  tz: 6e-4\n"
    "  phase_x: 0.1\n"
    "  phase_y: 0.2\n"
    "  phase_z: 0.3\n"
    "  phase_tx: 0.4\n"
    "  phase_ty: 0.5\n"
    "  phase_tz: 0.6\n"
    "  freq: 31.5\n"
    "operating: {speed: 3000rpm, speed_min: 100, speed_max: 50 Hz}\n";

static void check_full(const whirl_model *m) {
  assert_int_equal(m->n_journal_bearings, 4);
  const whirl_journal_bearing *j = &m->journal_bearings[0];
  assert_int_equal(j->node, 1);
  assert_int_equal(j->to, 4);
  assert_int_equal(j->model, WHIRL_JOURNAL_FINITE);
  assert_true(j->D == 0.05 && j->L == 0.02 && j->c == 5e-5 && j->mu == 0.03);
  assert_int_equal(j->cavitation, WHIRL_CAV_REYNOLDS);
  assert_true(j->eps_max == 0.9 && j->tol == 1e-4);
  assert_int_equal(j->n_theta, 64);
  assert_int_equal(j->n_axial, 8);
  assert_int_equal(j->feed_at_max_film, 1);
  assert_int_equal(j->pos.line, 9);
  assert_int_equal(j->pos.col, 5);
  j = &m->journal_bearings[1];
  assert_int_equal(j->node, 3);
  assert_int_equal(j->to, WHIRL_GROUND);
  assert_int_equal(j->model, WHIRL_JOURNAL_SEED002_PRINTED);
  assert_int_equal(j->cavitation, WHIRL_CAV_POSITIVE_PRESSURE);
  assert_int_equal(j->feed_at_max_film, 0);
  assert_true(j->eps_max == 0 && j->tol == 0 && j->n_theta == 0 && j->n_axial == 0);
  assert_int_equal(m->journal_bearings[2].model, WHIRL_JOURNAL_LONG);
  assert_int_equal(m->journal_bearings[2].cavitation, WHIRL_CAV_PI_FILM);
  assert_int_equal(m->journal_bearings[3].model, WHIRL_JOURNAL_SHORT);
  assert_int_equal(m->journal_bearings[3].cavitation, WHIRL_CAV_PI_FILM); /* the default */

  assert_int_equal(m->n_rigid_links, 2);
  assert_int_equal(m->rigid_links[0].master, 2);
  assert_int_equal(m->rigid_links[0].n_slaves, 2);
  assert_int_equal(m->rigid_links[0].slaves[0], 1);
  assert_int_equal(m->rigid_links[0].slaves[1], 3);
  assert_int_equal(m->rigid_links[1].master, 0);
  assert_int_equal(m->rigid_links[1].n_slaves, 1);
  assert_int_equal(m->rigid_links[1].slaves[0], 4);
  assert_int_equal(m->rigid_links[1].pos.line, 19);

  assert_int_equal(m->n_magnetic_controls, 2);
  const whirl_magnetic_control *c = &m->magnetic_controls[0];
  assert_int_equal(c->node, 2);
  assert_int_equal(c->to, 0);
  assert_true(c->kp == 1.5e5 && c->kd == 120 && c->x0 == 1e-5 && c->y0 == -2e-5);
  assert_true(c->eta == 0.6 && c->kz == 3e5 && c->beta == 2.5 && c->sigma == -0.5 && c->n == 1.5);
  c = &m->magnetic_controls[1];
  assert_int_equal(c->to, WHIRL_GROUND);
  assert_true(c->kp == -1e4 && c->kd == 0 && c->eta == 1 && c->n == 1 && c->kz == 0); /* defaults */

  assert_int_equal(m->n_harmonic_loads, 2);
  const whirl_harmonic_load *h = &m->harmonic_loads[0];
  assert_int_equal(h->node, 1);
  assert_true(h->f[0] == 1 && h->f[1] == 2 && h->f[2] == 3);
  assert_true(h->mom[0] == 4 && h->mom[1] == 5 && h->mom[2] == 6);
  assert_true(h->freq == 100 && h->phase == 0.25);
  h = &m->harmonic_loads[1];
  assert_true(h->f[0] == 0 && h->f[1] == -7.5 && h->freq == 50 && h->phase == 0);

  const whirl_base_motion *b = &m->base_motion;
  assert_int_equal(b->present, 1);
  const double amp[6] = {1e-3, 2e-3, 3e-3, 4e-4, 5e-4, 6e-4}, ph[6] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  for (int d = 0; d < 6; d++) assert_true(b->amp[d] == amp[d] && b->phase[d] == ph[d]);
  assert_true(b->freq == 31.5);
  assert_int_equal(b->pos.line, 30);
  assert_int_equal(b->pos.col, 3);

  const whirl_operating *o = &m->operating;
  assert_int_equal(o->present, 1);
  assert_true(fabs(o->speed - 3000 * 2 * PI / 60) <= 1e-12 * o->speed);
  assert_true(o->speed_min == 100);
  assert_true(fabs(o->speed_max - 50 * 2 * PI) <= 1e-12 * o->speed_max);
}

static void test_every_field(void **state) {
  (void)state;
  whirl_model *m = parse_ok(full_model);
  check_full(m);
  whirl_model_free(m);
}

/* Absent sections: empty tables, present = 0. */
static void test_absent(void **state) {
  (void)state;
  whirl_model *m = parse_ok(HEAD "rigid_links: []\njournal_bearings: []\n");
  assert_int_equal(m->n_journal_bearings + m->n_rigid_links + m->n_magnetic_controls + m->n_harmonic_loads, 0);
  assert_int_equal(m->base_motion.present, 0);
  assert_int_equal(m->operating.present, 0);
  whirl_model_free(m);
  /* An empty operating mapping is present with nothing given. */
  m = parse_ok(HEAD "operating: {}\nbase_motion: {freq: 1}\n");
  assert_int_equal(m->operating.present, 1);
  assert_true(m->operating.speed == 0 && m->operating.speed_max == 0);
  assert_int_equal(m->base_motion.present, 1);
  assert_true(m->base_motion.amp[1] == 0);
  whirl_model_free(m);
}

/* A deep copy: equal contents, separate slave arrays, both freed cleanly
 * (run under ASan by scripts/test). */
static void test_copy(void **state) {
  (void)state;
  whirl_model *m = parse_ok(full_model);
  whirl_model *c = whirl_model_copy(m);
  assert_non_null(c);
  check_full(c);
  assert_ptr_not_equal(c->rigid_links[0].slaves, m->rigid_links[0].slaves);
  assert_ptr_not_equal(c->journal_bearings, m->journal_bearings);
  c->rigid_links[0].slaves[0] = 4; /* changing the copy leaves the original */
  assert_int_equal(m->rigid_links[0].slaves[0], 1);
  whirl_model_free(m);
  c->rigid_links[0].slaves[0] = 1;
  assert_int_equal(whirl_model_validate(c, NULL), WHIRL_OK);
  whirl_model_free(c);
}

static void test_paths(void **state) {
  (void)state;
  whirl_model *m = parse_ok(full_model);
  whirl_error err;
  double v;
  assert_int_equal(whirl_model_get_number(m, "journal_bearings[0].viscosity", &v, &err), WHIRL_OK);
  assert_true(v == 0.03);
  assert_int_equal(whirl_model_set_number(m, "journal_bearings[0].viscosity", 0.05, &err), WHIRL_OK);
  assert_true(m->journal_bearings[0].mu == 0.05);
  assert_int_equal(whirl_model_set_number(m, "journal_bearings[1].clearance", 2e-4, &err), WHIRL_OK);
  assert_true(m->journal_bearings[1].c == 2e-4);
  assert_int_equal(whirl_model_set_number(m, "journal_bearings[0].n_theta", 128, &err), WHIRL_OK);
  assert_int_equal(m->journal_bearings[0].n_theta, 128);
  assert_int_equal(whirl_model_set_number(m, "journal_bearings[0].feed_at_max_film", 0, &err), WHIRL_OK);
  assert_int_equal(m->journal_bearings[0].feed_at_max_film, 0);
  assert_int_equal(whirl_model_set_number(m, "journal_bearings[0].feed_at_max_film", 2, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "expected 0 or 1"));
  assert_int_equal(whirl_model_get_number(m, "harmonic_loads[1].fy", &v, &err), WHIRL_OK);
  assert_true(v == -7.5);
  assert_int_equal(whirl_model_set_number(m, "harmonic_loads[1].fy", 9, &err), WHIRL_OK);
  assert_true(m->harmonic_loads[1].f[1] == 9 && m->harmonic_loads[1].f[0] == 0);
  assert_int_equal(whirl_model_set_number(m, "harmonic_loads[0].freq", 12, &err), WHIRL_OK);
  assert_true(m->harmonic_loads[0].freq == 12);
  assert_int_equal(whirl_model_get_number(m, "base_motion.y", &v, &err), WHIRL_OK);
  assert_true(v == 2e-3);
  assert_int_equal(whirl_model_set_number(m, "base_motion.phase_tz", -1, &err), WHIRL_OK);
  assert_true(m->base_motion.phase[5] == -1 && m->base_motion.phase[4] == 0.5);
  assert_int_equal(whirl_model_set_number(m, "operating.speed", 400, &err), WHIRL_OK);
  assert_true(m->operating.speed == 400);
  assert_int_equal(whirl_model_set_number(m, "magnetic_controls[0].eta", 0.25, &err), WHIRL_OK);
  assert_true(m->magnetic_controls[0].eta == 0.25);
  assert_int_equal(whirl_model_get_number(m, "magnetic_controls[1].n", &v, &err), WHIRL_OK);
  assert_true(v == 1);
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_OK);

  /* refusals */
  assert_int_equal(whirl_model_get_number(m, "rigid_links[0].slaves", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "'slaves' refers to nodes"));
  assert_int_equal(whirl_model_get_number(m, "journal_bearings[0].model", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "is a name or keyword"));
  assert_int_equal(whirl_model_get_number(m, "journal_bearings[0].viscosty", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "(did you mean 'viscosity'?)"));
  assert_int_equal(whirl_model_get_number(m, "journal_bearing[0].viscosity", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "(did you mean 'journal_bearings'?)"));
  assert_int_equal(whirl_model_get_number(m, "harmonic_loads[2].fy", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "'harmonic_loads' has 2 entries (0 to 1)"));
  assert_int_equal(whirl_model_get_number(m, "base_motion[0].y", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "'base_motion' is a mapping, not a list"));
  assert_int_equal(whirl_model_get_number(m, "operating.sped", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "(did you mean 'speed'?)"));
  whirl_model_free(m);

  /* A mapping section the file lacks: get refuses, set creates it. */
  m = parse_ok(HEAD);
  assert_int_equal(whirl_model_get_number(m, "operating.speed", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "the model has no 'operating' section"));
  assert_int_equal(whirl_model_set_number(m, "operating.speed", 250, &err), WHIRL_OK);
  assert_int_equal(m->operating.present, 1);
  assert_true(m->operating.speed == 250);
  assert_int_equal(whirl_model_get_number(m, "operating.speed", &v, &err), WHIRL_OK);
  assert_true(v == 250);
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_OK);
  /* A refused set does not create it. */
  assert_int_equal(whirl_model_set_number(m, "base_motion.y", NAN, &err), WHIRL_EINVAL);
  assert_int_equal(m->base_motion.present, 0);
  whirl_model_free(m);
}

/* Typed values: booleans, speeds. */
static void test_values(void **state) {
  (void)state;
  whirl_model *m = parse_ok(HEAD
                            "journal_bearings:\n"
                            "  - {node: 1, model: finite, diameter: 0.1, length: 0.1, clearance: 1e-4, viscosity: 0.01,\n"
                            "     feed_at_max_film: False}\n"
                            "  - {node: 2, model: finite, diameter: 0.1, length: 0.1, clearance: 1e-4, viscosity: 0.01,\n"
                            "     feed_at_max_film: 1}\n"
                            "operating: {speed: 314.5, speed_max: \"1000 rad/s\"}\n");
  assert_int_equal(m->journal_bearings[0].feed_at_max_film, 0);
  assert_int_equal(m->journal_bearings[1].feed_at_max_film, 1);
  assert_true(m->operating.speed == 314.5 && m->operating.speed_max == 1000 && m->operating.speed_min == 0);
  whirl_model_free(m);
}

#define JB0 "journal_bearings:\n  - {node: 1, model: short, diameter: 0.1, length: 0.02, clearance: 1e-4, viscosity: 0.01"
/* JB0 is lines 8-9; its keys start at column 5 of line 9: node at 5, model at 14,
 * diameter 28, length 43, clearance 57, viscosity 74; the closing brace 91. */

static void test_bad_journal(void **state) {
  (void)state;
  const bad_case cases[] = {
      {HEAD JB0 ", model: long}\n", WHIRL_EPARSE, 9, 92, "duplicate key 'model'"},
      {HEAD "journal_bearings:\n  - {node: 1, model: shrt, diameter: 0.1, length: 0.02, clearance: 1e-4, viscosity: 0.01}\n",
       WHIRL_EPARSE, 9, 22, "model must be 'short', 'long', 'finite' or 'seed002_printed', not 'shrt' (did you mean 'short'?)"},
      {HEAD JB0 ", cavitation: half}\n", WHIRL_EPARSE, 9, 104, "cavitation must be 'pi_film', 'positive_pressure' or 'reynolds'"},
      {HEAD "journal_bearings:\n  - {node: 1, model: short, diameter: 0.1, length: 0.02, clearance: 1e-4}\n", WHIRL_EPARSE,
       9, 5, "missing required key 'viscosity' in journal bearing"},
      {HEAD "journal_bearings:\n  - {node: 1, model: short, diameter: 0.1, length: 0.02, clearance: 0, viscosity: 0.01}\n",
       WHIRL_EINVAL, 9, 69, "journal bearing #1: clearance = 0 m must be > 0"},
      {HEAD "journal_bearings:\n  - {node: 1, model: short, diameter: 0.1, length: 0.02, clearance: 0.05, viscosity: 0.01}\n",
       WHIRL_EINVAL, 9, 69, "clearance = 0.05 m must be less than the journal radius"},
      {HEAD "journal_bearings:\n  - {node: 1, model: short, diameter: 0.1, length: -1, clearance: 1e-4, viscosity: 0.01}\n",
       WHIRL_EINVAL, 9, 52, "length = -1 m must be > 0"},
      {HEAD "journal_bearings:\n  - {node: 1, model: short, diameter: 0.1, length: 0.02, clearance: 1e-4, viscosity: .nan}\n",
       WHIRL_EINVAL, 9, 86, "'viscosity' in journal bearing must be a finite number"},
      {HEAD JB0 ", to: 1}\n", WHIRL_EINVAL, 9, 96, "journal bearing connects node 1 to itself"},
      {HEAD JB0 ", to: 9}\n", WHIRL_EINVAL, 9, 96, "'to' in journal bearing refers to undefined node 9"},
      {HEAD JB0 ", cavitation: reynolds}\n", WHIRL_EINVAL, 9, 104, "cavitation 'reynolds' (Swift-Stieber film rupture) needs model 'finite'"},
      {HEAD JB0 ", eps_max: 1}\n", WHIRL_EINVAL, 9, 101, "eps_max = 1 must be in (0, 1)"},
      {HEAD JB0 ", eps_max: -0.1}\n", WHIRL_EINVAL, 9, 101, "eps_max = -0.1 must be in (0, 1)"},
      {HEAD JB0 ", n_theta: 7}\n", WHIRL_EINVAL, 9, 101, "n_theta = 7 must be 0 (from tol) or even in [8, 4096]"},
      {HEAD JB0 ", n_theta: 6}\n", WHIRL_EINVAL, 9, 101, "n_theta = 6 must be 0"},
      {HEAD JB0 ", n_axial: 3}\n", WHIRL_EINVAL, 9, 101, "n_axial = 3 must be 0 (from tol) or even in [2, 512]"},
      {HEAD JB0 ", n_axial: 1024}\n", WHIRL_EINVAL, 9, 101, "n_axial = 1024 must be 0"},
      {HEAD JB0 ", n_theta: 2.5}\n", WHIRL_EPARSE, 9, 101, "expected an integer for 'n_theta' in journal bearing"},
      {HEAD JB0 ", tol: 0.9}\n", WHIRL_EINVAL, 9, 97, "tol = 0.9 must be 0 (default 1e-3) or in [1e-8, 0.5]"},
      {HEAD JB0 ", feed_at_max_film: yes}\n", WHIRL_EPARSE, 9, 110, "expected true or false for 'feed_at_max_film'"},
      {HEAD JB0 ", feed_at_max_film: 2}\n", WHIRL_EINVAL, 9, 110, "must be true or false (or 1 or 0), got 2"},
      {HEAD JB0 ", feed_at_max_film: true}\n", WHIRL_EINVAL, 9, 110, "feed_at_max_film (p = 0 on the line of maximum film) needs model 'finite'"},
      {HEAD JB0 ", viscosty: 1}\n", WHIRL_EPARSE, 9, 92, "unknown key 'viscosty' in journal bearing (did you mean 'viscosity'?)"},
      {HEAD "journal_bearings: {node: 1}\n", WHIRL_EPARSE, 8, 19, "expected a list of journal bearing entries"},
  };
  expect_bad_all(cases, N(cases));
}

static void test_bad_rigid(void **state) {
  (void)state;
  const bad_case cases[] = {
      {HEAD "rigid_links:\n  - {master: 1, slaves: [2, 1]}\n", WHIRL_EINVAL, 9, 29,
       "rigid link #1: node 1 is the link's master and cannot also be its slave"},
      {HEAD "rigid_links:\n  - {master: 1, slaves: [2, 3, 2]}\n", WHIRL_EINVAL, 9, 32,
       "rigid link #1: node 2 is listed twice in slaves (first at line 9, column 26)"},
      {HEAD "rigid_links:\n  - {master: 1, slaves: [2]}\n  - {master: 4, slaves: [3, 2]}\n", WHIRL_EINVAL, 10, 29,
       "rigid link #2: node 2 is already a slave of rigid link #1 (first at line 9, column 26)"},
      {HEAD "rigid_links:\n  - {master: 1, slaves: [2]}\n  - {master: 2, slaves: [3]}\n", WHIRL_EINVAL, 10, 14,
       "rigid link #2: master node 2 is a slave of rigid link #1 (at line 9, column 26); links cannot be chained"},
      {HEAD "rigid_links:\n  - {master: 3, slaves: [4]}\n  - {master: 1, slaves: [3]}\n", WHIRL_EINVAL, 9, 14,
       "rigid link #1: master node 3 is a slave of rigid link #2 (at line 10, column 26)"},
      {HEAD "rigid_links:\n  - {master: 1, slaves: []}\n", WHIRL_EINVAL, 9, 25, "'slaves' in rigid link is empty"},
      {HEAD "rigid_links:\n  - {master: 1, slaves: 2}\n", WHIRL_EPARSE, 9, 25, "expected a list of node ids for 'slaves'"},
      {HEAD "rigid_links:\n  - {master: 1, slaves: [2, 8]}\n", WHIRL_EINVAL, 9, 29, "'slaves' in rigid link refers to undefined node 8"},
      {HEAD "rigid_links:\n  - {slaves: [2]}\n", WHIRL_EPARSE, 9, 5, "missing required key 'master' in rigid link"},
      {HEAD "rigid_links:\n  - {master: 1}\n", WHIRL_EPARSE, 9, 5, "missing required key 'slaves' in rigid link"},
  };
  expect_bad_all(cases, N(cases));
}

static void test_bad_others(void **state) {
  (void)state;
  const bad_case cases[] = {
      /* magnetic controls */
      {HEAD "magnetic_controls:\n  - {node: 1, kp: 1e5, eta: 1.5}\n", WHIRL_EINVAL, 9, 29,
       "magnetic control #1: eta = 1.5 must be in [0, 1]"},
      {HEAD "magnetic_controls:\n  - {node: 1, kp: 1e5, eta: 0.5}\n", WHIRL_EPARSE, 9, 29,
       "missing key 'kz' in magnetic control: eta = 0.5 < 1"},
      {HEAD "magnetic_controls:\n  - {node: 1, kp: 1e5, n: 0.5}\n", WHIRL_EINVAL, 9, 27, "Bouc-Wen exponent n = 0.5 must be >= 1"},
      {HEAD "magnetic_controls:\n  - {node: 1, to: 1, kp: 1e5}\n", WHIRL_EINVAL, 9, 19, "magnetic control connects node 1 to itself"},
      {HEAD "magnetic_controls:\n  - {node: 1, kp: .inf}\n", WHIRL_EINVAL, 9, 19, "'kp' in magnetic control must be a finite number"},
      /* harmonic loads */
      {HEAD "harmonic_loads:\n  - {node: 1, fy: 10}\n", WHIRL_EPARSE, 9, 5, "missing required key 'freq' in harmonic load"},
      {HEAD "harmonic_loads:\n  - {node: 1, fy: 10, freq: 0}\n", WHIRL_EINVAL, 9, 29, "harmonic load #1: freq = 0 rad/s must be > 0"},
      {HEAD "harmonic_loads:\n  - {node: 6, fy: 10, freq: 1}\n", WHIRL_EINVAL, 9, 12, "refers to undefined node 6"},
      /* base motion */
      {HEAD "base_motion:\n  - {y: 1e-3, freq: 10}\n", WHIRL_EPARSE, 9, 3, "expected a mapping (key: value) for 'base_motion', got a list of 1"},
      {HEAD "base_motion: {y: 1e-3}\n", WHIRL_EPARSE, 8, 14, "missing required key 'freq' in base motion"},
      {HEAD "base_motion: {y: 1e-3, freq: -5}\n", WHIRL_EINVAL, 8, 30, "base_motion: freq = -5 rad/s must be > 0"},
      {HEAD "base_motion: {yy: 1e-3, freq: 5}\n", WHIRL_EPARSE, 8, 15, "unknown key 'yy' in base motion (did you mean 'y'?)"},
      /* operating */
      {HEAD "operating: {speed_min: 200, speed_max: 100}\n", WHIRL_EINVAL, 8, 24,
       "operating: speed_min = 200 rad/s must be <= speed_max = 100 rad/s"},
      {HEAD "operating: {speed_min: 200}\n", WHIRL_EPARSE, 8, 24, "'speed_min' in operating needs 'speed_max'"},
      {HEAD "operating: {speed: -1}\n", WHIRL_EINVAL, 8, 20, "operating: speed = -1 rad/s must be >= 0"},
      {HEAD "operating: {speed: 3000rpn}\n", WHIRL_EINVAL, 8, 20, "'speed' in operating: unknown speed unit in '3000rpn'"},
      {HEAD "operating: {speed: fast}\n", WHIRL_EINVAL, 8, 20, "'speed' in operating: bad speed 'fast'"},
      {HEAD "operating: {speed: [1, 2]}\n", WHIRL_EPARSE, 8, 20, "expected a speed (a number in rad/s, or e.g. 3000rpm)"},
      {HEAD "operating: {speed: 1e999rpm}\n", WHIRL_EINVAL, 8, 20, "'speed' in operating: bad speed"},
      {HEAD "operating: {speed: -100rpm}\n", WHIRL_EINVAL, 8, 20, "speed = -10.47"},
      {HEAD "operating: 5\n", WHIRL_EPARSE, 8, 12, "expected a mapping (key: value) for 'operating'"},
  };
  expect_bad_all(cases, N(cases));
}

/* Programmatic models get the same rules without positions. */
static void test_programmatic(void **state) {
  (void)state;
  whirl_model *m = parse_ok(HEAD);
  whirl_error err;
  size_t slaves[2] = {1, 1};
  whirl_rigid_link l = {.master = 0, .n_slaves = 2, .slaves = slaves};
  assert_int_equal(whirl_model_add_rigid_link(m, &l, NULL), WHIRL_OK);
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_string_equal(err.message, "rigid link #1: node 2 is listed twice in slaves");
  assert_int_equal(err.line, 0);
  m->rigid_links[0].slaves[1] = 7;
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_string_equal(err.message, "rigid link #1: slave node index 7 is out of range (the model has 5 nodes)");
  m->rigid_links[0].slaves[1] = 2;
  m->rigid_links[0].master = 9;
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "rigid link #1: node index 9 is out of range"));
  m->rigid_links[0].master = 0;
  m->rigid_links[0].n_slaves = 0;
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "rigid link #1: no slaves"));
  m->rigid_links[0].n_slaves = 2;
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_OK);

  whirl_journal_bearing jb = {.node = 0, .to = WHIRL_GROUND, .model = 7, .D = 0.1, .L = 0.1, .c = 1e-4, .mu = 0.01};
  assert_int_equal(whirl_model_add_journal_bearing(m, &jb, NULL), WHIRL_OK);
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "journal bearing #1: model 7 is not a journal bearing model"));
  m->journal_bearings[0].model = WHIRL_JOURNAL_FINITE;
  m->journal_bearings[0].cavitation = WHIRL_CAV_REYNOLDS;
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_OK);

  m->operating = (whirl_operating){.present = 1, .speed_min = 5, .speed_max = 1};
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_string_equal(err.message, "operating: speed_min = 5 rad/s must be <= speed_max = 1 rad/s");
  m->operating.present = 0; /* not present: not checked */
  m->base_motion = (whirl_base_motion){.present = 1, .freq = 0};
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_string_equal(err.message, "base_motion: freq = 0 rad/s must be > 0");
  m->base_motion.freq = 3;
  whirl_magnetic_control mc = {.node = 1, .to = WHIRL_GROUND, .eta = 1, .n = 1, .kp = 1};
  assert_int_equal(whirl_model_add_magnetic_control(m, &mc, NULL), WHIRL_OK);
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_OK);
  m->magnetic_controls[0].eta = -0.5;
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_string_equal(err.message, "magnetic control #1: eta = -0.5 must be in [0, 1]");
  whirl_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_every_field), cmocka_unit_test(test_absent),       cmocka_unit_test(test_copy),
      cmocka_unit_test(test_paths),       cmocka_unit_test(test_values),       cmocka_unit_test(test_bad_journal),
      cmocka_unit_test(test_bad_rigid),   cmocka_unit_test(test_bad_others),   cmocka_unit_test(test_programmatic),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
