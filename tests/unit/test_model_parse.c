/* The model-file reader (src/model/parse.c) and the semantic checks
 * (src/model/validate.c).  Expected values are the numbers written in the
 * YAML texts below, G = E / (2 (1 + nu)) for isotropic material, and the
 * YAML 1.2 core schema (yaml.org/spec/1.2.2, section 10.3) for how a plain
 * scalar is typed.  Error positions are counted by hand from the texts. */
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
#include <unistd.h>

#include "whirl/model.h"

/* ---- helpers ------------------------------------------------------------ */

static whirl_model *parse_ok(const char *text) {
  whirl_model *m = NULL;
  whirl_error err;
  whirl_status st = whirl_model_parse(text, strlen(text), "t.yaml", &m, &err);
  if (st != WHIRL_OK) {
    char buf[1024];
    whirl_error_format(&err, buf, sizeof buf);
    print_error("unexpected failure: %s\n--- input ---\n%s\n", buf, text);
  }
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

/* Parse c->text and compare with the expectation; returns false (after
 * printing both) on a mismatch so that a table reports all its failures. */
static bool check_bad(const bad_case *c) {
  whirl_model *m = (whirl_model *)1;
  whirl_error err;
  whirl_status st = whirl_model_parse(c->text, strlen(c->text), "t.yaml", &m, &err);
  char buf[1024];
  whirl_error_format(&err, buf, sizeof buf);
  bool ok = st == c->code && err.line == c->line && err.col == c->col && strstr(err.message, c->fragment) &&
            m == NULL && err.code == st && strcmp(err.file, "t.yaml") == 0;
  if (!ok)
    print_error("input:\n%s\nexpected [%d] %d:%d: ...%s...\n     got [%d] %s\n\n", c->text, c->code,
                c->line, c->col, c->fragment, st, buf);
  if (st == WHIRL_OK) whirl_model_free(m);
  return ok;
}

static void expect_bad(const bad_case *c) { assert_true(check_bad(c)); }

static void expect_bad_all(const bad_case *cases, size_t n) {
  size_t failed = 0;
  for (size_t i = 0; i < n; i++) failed += !check_bad(&cases[i]);
  assert_int_equal(failed, 0);
}

#define N(a) (sizeof(a) / sizeof((a)[0]))

/* Header most snippets share: one material, three nodes. */
#define HEAD                                          \
  "whirl: 1\n"                                        \
  "materials:\n"                                      \
  "  - {name: steel, E: 2e11, nu: 0.3, rho: 7800}\n" \
  "nodes:\n"                                          \
  "  - {id: 1, z: 0}\n"                               \
  "  - {id: 2, z: 0.5}\n"                             \
  "  - {id: 3, z: 1.0}\n"
/* HEAD is lines 1-7; the next line is 8. */

/* ---- valid models --------------------------------------------------------- */

static const char *const block_model =
    "# a comment line\n"
    "whirl: 1                      # format version\n"
    "title: \"Jeffcott rotor\"\n"
    "gravity: [0, -9.81, 0]\n"
    "materials:\n"
    "  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}\n"
    "  - name: alu\n"
    "    E: 7.0e10\n"
    "    G: 2.6e10\n"
    "    rho: 2700\n"
    "nodes:\n"
    "  - {id: 1, z: 0.0}\n"
    "  - {id: 2, z: 0.5}\n"
    "  - {id: -7, z: 0.75}\n"
    "rods:\n"
    "  - {nodes: [1, 2], od: 0.05, id: 0.0, material: steel}\n"
    "  - nodes: [-7, 2]\n"
    "    od: [0.03, 0.04]\n"
    "    id: [0.01, 0.02]\n"
    "    material: alu\n"
    "    divisions: 4\n"
    "    added_mass: 1.5\n"
    "    shear_coef: 0.9\n"
    "masses:\n"
    "  - {node: 2, m: 2.0, Jt: 0.01, Jp: 0.02}\n"
    "bearings:\n"
    "  - {node: 1, kxx: 1e6, kyy: 2e6, kxy: 3, kyx: -4, cxx: 5, cyy: 6, cxy: 7, cyx: 8}\n"
    "  - {node: -7, to: 2, kzz: 9, czz: 10, ktt: 11, ctt: 12, ktor: 13, ctor: 14}\n"
    "unbalance:\n"
    "  - {node: 2, me: 1.0e-4, phase: 0.5}\n"
    "loads:\n"
    "  - {node: 2, fx: 1, fy: -100, fz: 2, mx: 3, my: 4, mz: 5}\n";

/* Check everything in block_model (also used for its flow-style twin). */
static void check_block_model(const whirl_model *m) {
  assert_int_equal(m->version, 1);
  assert_string_equal(m->title, "Jeffcott rotor");
  assert_true(m->gravity[0] == 0 && m->gravity[1] == -9.81 && m->gravity[2] == 0);

  assert_int_equal(m->n_materials, 2);
  assert_string_equal(m->materials[0].name, "steel");
  assert_true(m->materials[0].E == 2.11e11 && m->materials[0].rho == 7810);
  assert_true(fabs(m->materials[0].G - 2.11e11 / 2.6) <= 1e-15 * 2.11e11);
  assert_string_equal(m->materials[1].name, "alu");
  assert_true(m->materials[1].G == 2.6e10);

  assert_int_equal(m->n_nodes, 3);
  assert_true(m->nodes[2].id == -7 && m->nodes[2].z == 0.75);

  assert_int_equal(m->n_rods, 2);
  const whirl_rod *r0 = &m->rods[0], *r1 = &m->rods[1];
  assert_true(r0->node[0] == 0 && r0->node[1] == 1);
  assert_true(r0->od[0] == 0.05 && r0->od[1] == 0.05 && r0->id[0] == 0 && r0->id[1] == 0);
  assert_int_equal(r0->material, 0);
  assert_int_equal(r0->divisions, 1);
  assert_true(r0->added_mass == 0 && r0->shear_coef == 0);
  /* Written [-7, 2] with -7 at z = 0.75 > 0.5: stored as [2, -7], ends swapped. */
  assert_true(r1->node[0] == 1 && r1->node[1] == 2);
  assert_true(r1->od[0] == 0.04 && r1->od[1] == 0.03);
  assert_true(r1->id[0] == 0.02 && r1->id[1] == 0.01);
  assert_int_equal(r1->material, 1);
  assert_int_equal(r1->divisions, 4);
  assert_true(r1->added_mass == 1.5 && r1->shear_coef == 0.9);

  assert_int_equal(m->n_masses, 1);
  assert_true(m->masses[0].node == 1 && m->masses[0].m == 2.0 && m->masses[0].Jt == 0.01 &&
              m->masses[0].Jp == 0.02);

  assert_int_equal(m->n_bearings, 2);
  const whirl_bearing *b0 = &m->bearings[0], *b1 = &m->bearings[1];
  assert_true(b0->node == 0 && b0->to == WHIRL_GROUND);
  assert_true(b0->kxx == 1e6 && b0->kyy == 2e6 && b0->kxy == 3 && b0->kyx == -4);
  assert_true(b0->cxx == 5 && b0->cyy == 6 && b0->cxy == 7 && b0->cyx == 8);
  assert_true(b0->kzz == 0 && b0->czz == 0 && b0->ktt == 0 && b0->ctt == 0 && b0->ktor == 0 && b0->ctor == 0);
  assert_true(b1->node == 2 && b1->to == 1);
  assert_true(b1->kxx == 0 && b1->cyx == 0);
  assert_true(b1->kzz == 9 && b1->czz == 10 && b1->ktt == 11 && b1->ctt == 12 && b1->ktor == 13 &&
              b1->ctor == 14);

  assert_int_equal(m->n_unbalances, 1);
  assert_true(m->unbalances[0].node == 1 && m->unbalances[0].me == 1.0e-4 && m->unbalances[0].phase == 0.5);
  assert_int_equal(m->n_loads, 1);
  const whirl_load *l = &m->loads[0];
  assert_true(l->node == 1 && l->f[0] == 1 && l->f[1] == -100 && l->f[2] == 2);
  assert_true(l->mom[0] == 3 && l->mom[1] == 4 && l->mom[2] == 5);
}

static void test_block_style(void **state) {
  (void)state;
  whirl_model *m = parse_ok(block_model);
  check_block_model(m);
  assert_string_equal(m->source, "t.yaml");
  /* Entry positions: the flow mapping's '{', or a block mapping's first key. */
  assert_true(m->materials[0].pos.line == 6 && m->materials[0].pos.col == 5);
  assert_true(m->materials[1].pos.line == 7 && m->materials[1].pos.col == 5);
  assert_true(m->nodes[2].pos.line == 14 && m->nodes[2].pos.col == 5);
  assert_true(m->rods[1].pos.line == 17 && m->rods[1].pos.col == 5);
  assert_true(m->gravity_pos.line == 4 && m->gravity_pos.col == 10);
  assert_int_equal(whirl_model_validate(m, NULL), WHIRL_OK);
  whirl_model_free(m);
}

static void test_flow_style(void **state) {
  (void)state;
  /* block_model as one flow mapping over several lines. */
  const char *text =
      "{whirl: 1, title: 'Jeffcott rotor', gravity: [0, -9.81, 0],\n"
      " materials: [{name: steel, E: 2.11e11, nu: 0.3, rho: 7810},\n"
      "             {name: alu, E: 7.0e10, G: 2.6e10, rho: 2700}],\n"
      " nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.5}, {id: -7, z: 0.75}],\n"
      " rods: [{nodes: [1, 2], od: 0.05, id: 0.0, material: steel},\n"
      "        {nodes: [-7, 2], od: [0.03, 0.04], id: [0.01, 0.02], material: alu,\n"
      "         divisions: 4, added_mass: 1.5, shear_coef: 0.9}],\n"
      " masses: [{node: 2, m: 2.0, Jt: 0.01, Jp: 0.02}],\n"
      " bearings: [{node: 1, kxx: 1e6, kyy: 2e6, kxy: 3, kyx: -4, cxx: 5, cyy: 6, cxy: 7, cyx: 8},\n"
      "            {node: -7, to: 2, kzz: 9, czz: 10, ktt: 11, ctt: 12, ktor: 13, ctor: 14}],\n"
      " unbalance: [{node: 2, me: 1.0e-4, phase: 0.5}],\n"
      " loads: [{node: 2, fx: 1, fy: -100, fz: 2, mx: 3, my: 4, mz: 5}]}\n";
  whirl_model *m = parse_ok(text);
  check_block_model(m);
  whirl_model_free(m);

  /* Block lists of block mappings, keys in a different order, a document
   * marker and an end marker. */
  m = parse_ok("---\n"
               "nodes:\n"
               "- z: 1\n"
               "  id: 5\n"
               "- id: 6\n"
               "  z: 2\n"
               "whirl: 1\n"
               "...\n");
  assert_int_equal(m->n_nodes, 2);
  assert_true(m->nodes[0].id == 5 && m->nodes[0].z == 1 && m->nodes[1].id == 6);
  whirl_model_free(m);
}

static void test_defaults(void **state) {
  (void)state;
  whirl_model *m = parse_ok(HEAD
                            "rods: [{nodes: [1, 2], od: 0.05, material: steel}]\n"
                            "masses: [{node: 2, m: 1}]\n"
                            "bearings: [{node: 1}]\n"
                            "unbalance: [{node: 2, me: 0}]\n"
                            "loads: [{node: 3}]\n");
  assert_null(m->title);
  assert_true(m->gravity[0] == 0 && m->gravity[1] == 0 && m->gravity[2] == 0);
  assert_true(m->rods[0].id[0] == 0 && m->rods[0].id[1] == 0 && m->rods[0].divisions == 1);
  assert_true(m->rods[0].added_mass == 0 && m->rods[0].shear_coef == 0);
  assert_true(m->masses[0].Jt == 0 && m->masses[0].Jp == 0);
  const whirl_bearing *b = &m->bearings[0];
  assert_int_equal(b->to, WHIRL_GROUND);
  assert_true(b->kxx == 0 && b->kxy == 0 && b->kyx == 0 && b->kyy == 0 && b->cxx == 0 && b->cxy == 0 &&
              b->cyx == 0 && b->cyy == 0 && b->kzz == 0 && b->czz == 0 && b->ktt == 0 && b->ctt == 0 &&
              b->ktor == 0 && b->ctor == 0);
  assert_true(m->unbalances[0].phase == 0);
  for (int i = 0; i < 3; i++) assert_true(m->loads[0].f[i] == 0 && m->loads[0].mom[i] == 0);
  whirl_model_free(m);

  /* Optional tables may be absent or empty. */
  m = parse_ok("whirl: 1\nnodes: [{id: 1, z: 0}]\nrods: []\nmaterials: []\n");
  assert_true(m->n_rods == 0 && m->n_materials == 0 && m->n_bearings == 0);
  whirl_model_free(m);
}

static void test_nu_or_G(void **state) {
  (void)state;
  /* E = 2.6e11, nu = 0.3 gives G = 2.6e11 / 2.6 = 1e11 exactly as written. */
  whirl_model *m = parse_ok("whirl: 1\n"
                            "materials:\n"
                            "  - {name: a, E: 2.6e11, nu: 0.3, rho: 1}\n"
                            "  - {name: b, E: 2.6e11, G: 1e11, rho: 1}\n"
                            "  - {name: c, E: 1, nu: -0.5, rho: 1}\n"
                            "nodes: [{id: 1, z: 0}]\n");
  assert_true(fabs(m->materials[0].G - 1e11) <= 1e-15 * 1e11);
  assert_true(m->materials[1].G == 1e11);
  assert_true(m->materials[2].G == 1.0); /* 1 / (2 * 0.5) */
  whirl_model_free(m);
}

static void test_tapered_and_reversed_rods(void **state) {
  (void)state;
  whirl_model *m = parse_ok(HEAD "rods:\n"
                                 "  - {nodes: [3, 2], od: [0.02, 0.06], id: [0, 0.03], material: steel}\n"
                                 "  - {nodes: [1, 2], od: [0.06, 0.02], id: 0.01, material: steel}\n");
  /* First: written from node 3 (z 1.0) to node 2 (z 0.5); stored 2 -> 3. */
  assert_true(m->rods[0].node[0] == 1 && m->rods[0].node[1] == 2);
  assert_true(m->rods[0].od[0] == 0.06 && m->rods[0].od[1] == 0.02);
  assert_true(m->rods[0].id[0] == 0.03 && m->rods[0].id[1] == 0);
  assert_true(m->rods[1].node[0] == 0 && m->rods[1].od[0] == 0.06 && m->rods[1].od[1] == 0.02);
  assert_true(m->rods[1].id[0] == 0.01 && m->rods[1].id[1] == 0.01);
  whirl_model_free(m);

  /* After the swap, messages still point at the value that is wrong: the
   * end at node 3 (written first, column 38) has id 0.03 >= od 0.02. */
  bad_case c = {HEAD "rods:\n"
                     "  - {nodes: [3, 2], od: [0.02, 0.06], id: [0.03, 0], material: steel}\n",
                WHIRL_EINVAL, 9, 44, "inner diameter id = 0.03 m must be less than outer diameter od = 0.02 m at node 3"};
  expect_bad(&c);
}

static void test_numbers_core_schema(void **state) {
  (void)state;
  struct {
    const char *text;
    double z;
  } ok[] = {
      {"1e6", 1e6}, {"2.11e11", 2.11e11}, {"-7707", -7707}, {".5", 0.5},   {"+3", 3},
      {"0x10", 16}, {"0o17", 15},         {"1.", 1},        {"-.5", -0.5}, {"1E-3", 1e-3},
      {"+1.5e+2", 150}, {"007", 7},       {"0", 0},         {"-0.0", 0},   {"1e-400", 0},
  };
  for (size_t i = 0; i < N(ok); i++) {
    char text[128];
    snprintf(text, sizeof text, "whirl: 1\nnodes: [{id: 1, z: %s}]\n", ok[i].text);
    whirl_model *m = parse_ok(text);
    assert_true(m->nodes[0].z == ok[i].z);
    whirl_model_free(m);
  }
  struct {
    const char *text;
    long id;
  } ints[] = {{"1e3", 1000}, {"0x10", 16}, {"-5", -5}, {"+7", 7}, {"1.0", 1}, {"0o10", 8},
              {"9223372036854775807", 9223372036854775807L}, {"-9223372036854775808", -9223372036854775807L - 1}};
  for (size_t i = 0; i < N(ints); i++) {
    char text[128];
    snprintf(text, sizeof text, "whirl: 1\nnodes: [{id: %s, z: 0}]\n", ints[i].text);
    whirl_model *m = parse_ok(text);
    assert_true(m->nodes[0].id == ints[i].id);
    whirl_model_free(m);
  }
  /* Column 20 is the value of z, column 14 the value of id. */
  bad_case bad[] = {
      {"whirl: 1\nnodes: [{id: 1, z: \"1e6\"}]\n", WHIRL_EPARSE, 2, 20, "expected a number for 'z' in node, got a string \"1e6\""},
      {"whirl: 1\nnodes: [{id: 1, z: '2'}]\n", WHIRL_EPARSE, 2, 20, "got a string \"2\""},
      {"whirl: 1\nnodes: [{id: 1, z: 1_000}]\n", WHIRL_EPARSE, 2, 20, "got a string \"1_000\""},
      {"whirl: 1\nnodes: [{id: 1, z: 0b101}]\n", WHIRL_EPARSE, 2, 20, "got a string"},
      {"whirl: 1\nnodes: [{id: 1, z: -0x10}]\n", WHIRL_EPARSE, 2, 20, "got a string"},
      {"whirl: 1\nnodes: [{id: 1, z: true}]\n", WHIRL_EPARSE, 2, 20, "got a boolean true"},
      {"whirl: 1\nnodes: [{id: 1, z: ~}]\n", WHIRL_EPARSE, 2, 20, "got null"},
      {"whirl: 1\nnodes: [{id: 1, z: }]\n", WHIRL_EPARSE, 2, 20, "got null"},
      {"whirl: 1\nnodes: [{id: 1, z: [1]}]\n", WHIRL_EPARSE, 2, 20, "got a list"},
      {"whirl: 1\nnodes: [{id: 1, z: {a: 1}}]\n", WHIRL_EPARSE, 2, 20, "got a mapping"},
      {"whirl: 1\nnodes: [{id: 1, z: .inf}]\n", WHIRL_EINVAL, 2, 20, "must be a finite number, got .inf"},
      {"whirl: 1\nnodes: [{id: 1, z: -.Inf}]\n", WHIRL_EINVAL, 2, 20, "must be a finite number"},
      {"whirl: 1\nnodes: [{id: 1, z: .NaN}]\n", WHIRL_EINVAL, 2, 20, "must be a finite number, got .NaN"},
      {"whirl: 1\nnodes: [{id: 1, z: 1e400}]\n", WHIRL_EINVAL, 2, 20, "number 1e400 for 'z' in node is out of range"},
      {"whirl: 1\nnodes: [{id: 1, z: -1e309}]\n", WHIRL_EINVAL, 2, 20, "out of range"},
      {"whirl: 1\nnodes: [{id: 1.5, z: 0}]\n", WHIRL_EPARSE, 2, 14, "expected an integer for 'id' in node, got 1.5"},
      {"whirl: 1\nnodes: [{id: \"1\", z: 0}]\n", WHIRL_EPARSE, 2, 14, "expected an integer"},
      {"whirl: 1\nnodes: [{id: 9223372036854775808, z: 0}]\n", WHIRL_EINVAL, 2, 14, "out of range"},
      {"whirl: 1\nnodes: [{id: 1e19, z: 0}]\n", WHIRL_EINVAL, 2, 14, "out of range"},
      {"whirl: 1\nnodes: [{id: .inf, z: 0}]\n", WHIRL_EPARSE, 2, 14, "expected an integer"},
      {"whirl: 1\nnodes: [{id: 0x1FFFFFFFFFFFFFFFF, z: 0}]\n", WHIRL_EINVAL, 2, 14, "out of range"},
  };
  expect_bad_all(bad, N(bad));
}

static void test_strings(void **state) {
  (void)state;
  whirl_model *m = parse_ok("whirl: 1\n"
                            "title: |\n"
                            "  two\n"
                            "  lines\n"
                            "materials: [{name: '4340', E: 1, nu: 0, rho: 1}, {name: \"a b\", E: 1, nu: 0, rho: 1}]\n"
                            "nodes: [{id: 1, z: 0}, {id: 2, z: 1}]\n"
                            "rods: [{nodes: [1, 2], od: 1, material: \"4340\"}, {nodes: [1, 2], od: 1, material: a b}]\n");
  assert_string_equal(m->title, "two\nlines\n");
  assert_string_equal(m->materials[0].name, "4340");
  assert_int_equal(m->rods[0].material, 0);
  assert_int_equal(m->rods[1].material, 1);
  whirl_model_free(m);

  char longname[200], name64[65];
  memset(name64, 'a', 64), name64[64] = '\0';
  snprintf(longname, sizeof longname, "whirl: 1\nmaterials: [{name: %s, E: 1, nu: 0, rho: 1}]\nnodes: []\n", name64);
  bad_case bad[] = {
      {"whirl: 1\nmaterials: [{name: 4340, E: 1, nu: 0, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 20,
       "expected a string for 'name' in material, got an integer 4340 (quote it: \"4340\")"},
      {"whirl: 1\nmaterials: [{name: '', E: 1, nu: 0, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EINVAL, 2, 20,
       "'name' in material is empty"},
      {longname, WHIRL_EINVAL, 2, 20, "is longer than 63 bytes"},
      {"whirl: 1\nmaterials: [{name: \"a\\0b\", E: 1, nu: 0, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 20,
       "contains a NUL character"},
      {"whirl: 1\ntitle: 2024\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 8, "expected a string for 'title'"},
      {"whirl: 1\ntitle:\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 7, "expected a string for 'title', got null"},
  };
  expect_bad_all(bad, N(bad));
}

static void test_gravity_and_loads(void **state) {
  (void)state;
  whirl_model *m = parse_ok("whirl: 1\ngravity: [1, -9.81, 0x2]\nnodes: [{id: 4, z: 0}]\n"
                            "loads:\n  - {node: 4, fy: -100}\n  - {node: 4, mz: 7.5, fz: 1}\n");
  assert_true(m->gravity[0] == 1 && m->gravity[1] == -9.81 && m->gravity[2] == 2);
  assert_int_equal(m->n_loads, 2);
  assert_true(m->loads[0].f[1] == -100 && m->loads[0].f[0] == 0 && m->loads[0].mom[2] == 0);
  assert_true(m->loads[1].mom[2] == 7.5 && m->loads[1].f[2] == 1);
  whirl_model_free(m);
  bad_case bad[] = {
      {"whirl: 1\ngravity: [0, 1]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 10,
       "expected a list of 3 numbers for 'gravity', got a list of 2"},
      {"whirl: 1\ngravity: 9.81\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 10,
       "expected a list of 3 numbers for 'gravity', got a number 9.81"},
      {"whirl: 1\ngravity: [0, x, 0]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 14, "got a string \"x\""},
      {"whirl: 1\ngravity: [0, 0, .nan]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EINVAL, 2, 17, "finite"},
  };
  expect_bad_all(bad, N(bad));
}

/* ---- errors, one class at a time --------------------------------------- */

static void test_syntax_and_structure_errors(void **state) {
  (void)state;
  bad_case bad[] = {
      {"", WHIRL_EPARSE, 1, 1, "no YAML document"},
      {"# nothing\n\n# here\n", WHIRL_EPARSE, 1, 1, "no YAML document"},
      {"- whirl: 1\n", WHIRL_EPARSE, 1, 1, "top level of a model must be a mapping"},
      {"whirl\n", WHIRL_EPARSE, 1, 1, "must be a mapping (key: value), got a string"},
      {"---\n", WHIRL_EPARSE, 2, 1, "must be a mapping (key: value), got null"},
      {"whirl: 1\nnodes:\n\t- {id: 1, z: 0}\n", WHIRL_EPARSE, 3, 1, "tabs are not allowed"},
      {"whirl: 1\nnodes: [{id: 1, z: 0}\n", WHIRL_EPARSE, 3, 1, "YAML syntax error"},
      {"whirl: 1\n  nodes: []\n", WHIRL_EPARSE, 2, 8, "YAML syntax error: mapping values are not allowed"},
      {"whirl: 1\nnodes: [{id: 1, z: 0}]\n---\nwhirl: 1\n", WHIRL_EPARSE, 3, 1, "one YAML document"},
      {"whirl: 1\nnodes: {id: 1, z: 0}\n", WHIRL_EPARSE, 2, 8, "expected a list of node entries for 'nodes', got a mapping"},
      {"whirl: 1\nnodes:\n", WHIRL_EPARSE, 2, 7, "expected a list of node entries for 'nodes', got null"},
      {"whirl: 1\nnodes: [[1, 0]]\n", WHIRL_EPARSE, 2, 9, "expected a mapping (one node) for 'nodes', got a list"},
      {"whirl: 1\nnodes: [{[id]: 1, z: 0}]\n", WHIRL_EPARSE, 2, 10, "keys in node must be plain names"},
      {"whirl: 1\n[nodes]: 1\n", WHIRL_EPARSE, 2, 1, "top-level keys must be plain names"},
      {"whirl: 1\nnodes: []\n", WHIRL_EINVAL, 2, 8, "'nodes' is empty"},
      {"whirl: 1\n", WHIRL_EPARSE, 1, 1, "missing required key 'nodes'"},
  };
  expect_bad_all(bad, N(bad));
}

static void test_version_errors(void **state) {
  (void)state;
  bad_case bad[] = {
      {"title: x\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 1, 1, "missing required key 'whirl'"},
      /* The version is checked before the other keys: a newer file's unknown
       * keys are not the problem. */
      {"whirl: 2\nanalyses: []\n", WHIRL_EUNSUPPORTED, 1, 8, "unsupported format version whirl: 2"},
      {"nodes: [{id: 1, z: 0}]\nwhirl: 0\n", WHIRL_EUNSUPPORTED, 2, 8, "unsupported format version whirl: 0"},
      {"whirl: 1.5\n", WHIRL_EPARSE, 1, 8, "expected an integer for 'whirl', got 1.5"},
      {"whirl: '1'\n", WHIRL_EPARSE, 1, 8, "expected an integer for 'whirl', got a string \"1\""},
      {"whirl:\n", WHIRL_EPARSE, 1, 7, "expected an integer for 'whirl', got null"},
      {"whirl: 1\nwhirl: 1\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 1,
       "duplicate top-level key 'whirl' (first given at line 1, column 1)"},
  };
  expect_bad_all(bad, N(bad));
  whirl_model *m = parse_ok("whirl: 1.0\nnodes: [{id: 1, z: 0}]\n");
  assert_int_equal(m->version, 1);
  whirl_model_free(m);
}

static void test_unknown_keys(void **state) {
  (void)state;
  bad_case bad[] = {
      {HEAD "bearings:\n  - {node: 1, kxxx: 1e6}\n", WHIRL_EPARSE, 9, 15,
       "unknown key 'kxxx' in bearing (did you mean 'kxx'?)"},
      {HEAD "bearings:\n  - {node: 1, kyx: 0, kzy: 1}\n", WHIRL_EPARSE, 9, 23, "unknown key 'kzy' in bearing (did you mean 'kxy'?)"},
      {HEAD "bearings:\n  - {node: 1, ckk: 1}\n", WHIRL_EPARSE, 9, 15, "unknown key 'ckk' in bearing"},
      {HEAD "masses:\n  - {node: 1, m: 1, M: 2}\n", WHIRL_EPARSE, 9, 21, "unknown key 'M' in mass (did you mean 'm'?)"},
      {HEAD "masses:\n  - {node: 1, x: 2}\n", WHIRL_EPARSE, 9, 15, "unknown key 'x' in mass"},
      {HEAD "rods:\n  - {nodes: [1, 2], od: 1, material: steel, divsions: 2}\n", WHIRL_EPARSE, 9, 45,
       "(did you mean 'divisions'?)"},
      {HEAD "rods:\n  - {ndoes: [1, 2]}\n", WHIRL_EPARSE, 9, 6, "unknown key 'ndoes' in rod (did you mean 'nodes'?)"},
      {HEAD "analysis: []\n", WHIRL_EPARSE, 8, 1, "unknown top-level key 'analysis' (did you mean 'analyses'?)"},
      {HEAD "bearing: []\n", WHIRL_EPARSE, 8, 1, "unknown top-level key 'bearing' (did you mean 'bearings'?)"},
      {HEAD "unbalances: []\n", WHIRL_EPARSE, 8, 1, "(did you mean 'unbalance'?)"},
      {HEAD "Gravity: [0, 0, 0]\n", WHIRL_EPARSE, 8, 1, "(did you mean 'gravity'?)"},
      {"whirl: 1\nmaterials: [{name: s, E: 1, nu: 0.3, rho: 1, density: 2}]\nnodes: [{id: 1, z: 0}]\n",
       WHIRL_EPARSE, 2, 46, "unknown key 'density' in material"},
      {"whirl: 1\nnodes: [{id: 1, z: 0, x: 0}]\n", WHIRL_EPARSE, 2, 23, "unknown key 'x' in node"},
      {"whirl: 1\n<<: {a: 1}\n", WHIRL_EPARSE, 2, 1, "unknown top-level key '<<'"},
  };
  expect_bad_all(bad, N(bad));
}

static void test_missing_and_duplicate_keys(void **state) {
  (void)state;
  bad_case bad[] = {
      {"whirl: 1\nnodes: [{id: 1}]\n", WHIRL_EPARSE, 2, 9, "missing required key 'z' in node"},
      {"whirl: 1\nnodes:\n  - z: 1\n", WHIRL_EPARSE, 3, 5, "missing required key 'id' in node"},
      {"whirl: 1\nnodes: [{}]\n", WHIRL_EPARSE, 2, 9, "missing required key 'id' in node"},
      {HEAD "rods: [{nodes: [1, 2], material: steel}]\n", WHIRL_EPARSE, 8, 8, "missing required key 'od' in rod"},
      {HEAD "rods: [{nodes: [1, 2], od: 1}]\n", WHIRL_EPARSE, 8, 8, "missing required key 'material' in rod"},
      {HEAD "rods: [{od: 1, material: steel}]\n", WHIRL_EPARSE, 8, 8, "missing required key 'nodes' in rod"},
      {HEAD "masses: [{node: 1}]\n", WHIRL_EPARSE, 8, 10, "missing required key 'm' in mass"},
      {HEAD "bearings: [{kxx: 1}]\n", WHIRL_EPARSE, 8, 12, "missing required key 'node' in bearing"},
      {HEAD "unbalance: [{node: 1}]\n", WHIRL_EPARSE, 8, 13, "missing required key 'me' in unbalance"},
      {HEAD "loads: [{fx: 1}]\n", WHIRL_EPARSE, 8, 9, "missing required key 'node' in load"},
      {"whirl: 1\nmaterials: [{name: s, nu: 0.3, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 13,
       "missing required key 'E' in material"},
      {"whirl: 1\nmaterials: [{name: s, E: 1, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2, 13,
       "missing required key 'nu' or 'G' in material"},
      {"whirl: 1\nmaterials: [{name: s, E: 1, nu: 0.3, G: 1, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EPARSE, 2,
       41, "material 's' gives both 'nu' and 'G'"},
      {"whirl: 1\nnodes: [{id: 1, z: 0, z: 1}]\n", WHIRL_EPARSE, 2, 23,
       "duplicate key 'z' in node (first given at line 2, column 17)"},
      {HEAD "bearings:\n  - node: 1\n    kxx: 1\n    kxx: 2\n", WHIRL_EPARSE, 11, 5, "duplicate key 'kxx' in bearing"},
      {HEAD "nodes: []\n", WHIRL_EPARSE, 8, 1, "duplicate top-level key 'nodes' (first given at line 4, column 1)"},
  };
  expect_bad_all(bad, N(bad));
}

static void test_range_errors(void **state) {
  (void)state;
  /* Material values are at: name 20, E 29 (value "E: 1" form below). */
  bad_case bad[] = {
      {"whirl: 1\nmaterials: [{name: s, E: 0, nu: 0.3, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EINVAL, 2, 26,
       "material #1: E = 0 Pa must be > 0"},
      {"whirl: 1\nmaterials: [{name: s, E: 1, G: -1, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EINVAL, 2, 32,
       "G = -1 Pa must be > 0"},
      {"whirl: 1\nmaterials: [{name: s, E: 1, nu: 0.3, rho: -7800}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EINVAL, 2,
       43, "rho = -7800 kg/m^3 must be > 0"},
      {"whirl: 1\nmaterials: [{name: s, E: 1, nu: 0.5, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EINVAL, 2, 33,
       "Poisson's ratio nu = 0.5 must be in (-1, 0.5)"},
      {"whirl: 1\nmaterials: [{name: s, E: 1, nu: -1, rho: 1}]\nnodes: [{id: 1, z: 0}]\n", WHIRL_EINVAL, 2, 33,
       "nu = -1 must be in (-1, 0.5)"},
      {HEAD "rods: [{nodes: [1, 2], od: 0, material: steel}]\n", WHIRL_EINVAL, 8, 28, "rod #1: od = 0 m must be > 0"},
      {HEAD "rods: [{nodes: [1, 2], od: [0.05, -1], material: steel}]\n", WHIRL_EINVAL, 8, 35, "od = -1 m must be > 0"},
      {HEAD "rods: [{nodes: [1, 2], od: 0.05, id: -0.01, material: steel}]\n", WHIRL_EINVAL, 8, 38,
       "id = -0.01 m must be >= 0"},
      {HEAD "rods: [{nodes: [1, 2], od: 0.05, id: 0.05, material: steel}]\n", WHIRL_EINVAL, 8, 38,
       "inner diameter id = 0.05 m must be less than outer diameter od = 0.05 m"},
      {HEAD "rods: [{nodes: [1, 2], od: [0.05, 0.03], id: 0.04, material: steel}]\n", WHIRL_EINVAL, 8, 46,
       "id = 0.04 m must be less than outer diameter od = 0.03 m at node 2"},
      {HEAD "rods: [{nodes: [1, 2], od: 1, material: steel, divisions: 0}]\n", WHIRL_EINVAL, 8, 59,
       "divisions = 0 must be between 1 and 100000"},
      {HEAD "rods: [{nodes: [1, 2], od: 1, material: steel, divisions: 100001}]\n", WHIRL_EINVAL, 8, 59,
       "must be between 1 and 100000"},
      {HEAD "rods: [{nodes: [1, 2], od: 1, material: steel, divisions: 1e12}]\n", WHIRL_EINVAL, 8, 59,
       "integer 1000000000000 for 'divisions' in rod is out of range"},
      {HEAD "rods: [{nodes: [1, 2], od: 1, material: steel, divisions: 2.5}]\n", WHIRL_EPARSE, 8, 59,
       "expected an integer for 'divisions'"},
      {HEAD "rods: [{nodes: [1, 2], od: 1, material: steel, added_mass: -1}]\n", WHIRL_EINVAL, 8, 60,
       "added_mass = -1 kg/m must be >= 0"},
      {HEAD "rods: [{nodes: [1, 2], od: 1, material: steel, shear_coef: 1.5}]\n", WHIRL_EINVAL, 8, 60,
       "shear_coef = 1.5 must be in [0, 1]"},
      {HEAD "rods: [{nodes: [1, 2], od: [1, 2, 3], material: steel}]\n", WHIRL_EPARSE, 8, 28,
       "expected a number or a list of 2 numbers for 'od' in rod, got a list of 3"},
      {HEAD "masses: [{node: 1, m: -2}]\n", WHIRL_EINVAL, 8, 23, "mass #1: m = -2 kg must be >= 0"},
      {HEAD "masses: [{node: 1, m: 2, Jt: -1}]\n", WHIRL_EINVAL, 8, 30, "Jt = -1 kg m^2 must be >= 0"},
      {HEAD "masses: [{node: 1, m: 2, Jp: -1}]\n", WHIRL_EINVAL, 8, 30, "Jp = -1 kg m^2 must be >= 0"},
      {HEAD "unbalance: [{node: 1, me: -1e-4}]\n", WHIRL_EINVAL, 8, 27, "unbalance #1: me = -0.0001 kg m must be >= 0"},
  };
  expect_bad_all(bad, N(bad));
}

static void test_reference_errors(void **state) {
  (void)state;
  bad_case bad[] = {
      {HEAD "masses: [{node: 7, m: 1}]\n", WHIRL_EINVAL, 8, 17, "'node' in mass refers to undefined node 7"},
      {HEAD "rods: [{nodes: [1, 4], od: 1, material: steel}]\n", WHIRL_EINVAL, 8, 20, "'nodes' in rod refers to undefined node 4"},
      {HEAD "rods: [{nodes: [1, 2, 3], od: 1, material: steel}]\n", WHIRL_EPARSE, 8, 16,
       "expected a list of 2 node ids [a, b] for 'nodes' in rod, got a list of 3"},
      {HEAD "rods: [{nodes: 1, od: 1, material: steel}]\n", WHIRL_EPARSE, 8, 16, "expected a list of 2 node ids"},
      {HEAD "rods: [{nodes: [1, 2], od: 1, material: stel}]\n", WHIRL_EINVAL, 8, 41,
       "'material' in rod refers to undefined material 'stel' (did you mean 'steel'?)"},
      {HEAD "rods: [{nodes: [1, 2], od: 1, material: copper}]\n", WHIRL_EINVAL, 8, 41, "undefined material 'copper'"},
      {"whirl: 1\nnodes: [{id: 1, z: 0}, {id: 2, z: 1}]\nrods: [{nodes: [1, 2], od: 1, material: steel}]\n",
       WHIRL_EINVAL, 3, 41, "undefined material 'steel'"},
      {HEAD "bearings: [{node: 1, to: 9}]\n", WHIRL_EINVAL, 8, 26, "'to' in bearing refers to undefined node 9"},
      {HEAD "bearings: [{node: 2, to: 2}]\n", WHIRL_EINVAL, 8, 26, "bearing #1: bearing connects node 2 to itself"},
      {HEAD "unbalance: [{node: 0, me: 1}]\n", WHIRL_EINVAL, 8, 20, "undefined node 0"},
      {HEAD "loads: [{node: -1}]\n", WHIRL_EINVAL, 8, 16, "undefined node -1"},
      {HEAD "rods: [{nodes: [2, 2], od: 1, material: steel}]\n", WHIRL_EINVAL, 8, 17, "zero-length rod: both ends are node 2"},
      {"whirl: 1\nmaterials: [{name: s, E: 1, nu: 0, rho: 1}]\nnodes: [{id: 1, z: 0.5}, {id: 2, z: 0.5}]\n"
       "rods: [{nodes: [1, 2], od: 1, material: s}]\n",
       WHIRL_EINVAL, 4, 17, "zero-length rod: nodes 1 and 2 are both at z = 0.5 m"},
      {"whirl: 1\nnodes:\n  - {id: 1, z: 0}\n  - {id: 2, z: 1}\n  - {id: 1, z: 2}\n", WHIRL_EINVAL, 5, 10,
       "node #3: duplicate node id 1 (first defined at line 3, column 10)"},
      {"whirl: 1\nmaterials:\n  - {name: s, E: 1, nu: 0, rho: 1}\n  - {name: s, E: 2, nu: 0, rho: 2}\n"
       "nodes: [{id: 1, z: 0}]\n",
       WHIRL_EINVAL, 4, 12, "material #2: duplicate material name 's' (first defined at line 3, column 12)"},
  };
  expect_bad_all(bad, N(bad));
}

/* ---- hostile input ------------------------------------------------------ */

static void test_yaml_features_refused(void **state) {
  (void)state;
  bad_case bad[] = {
      {"whirl: 1\nnodes: [&n {id: 1, z: 0}]\n", WHIRL_ELIMIT, 2, 9, "anchors and aliases are not supported"},
      {"whirl: 1\nm: &a 1\nnodes: [{id: *a, z: 0}]\n", WHIRL_ELIMIT, 2, 4, "anchors and aliases are not supported"},
      {"whirl: 1\nnodes: [{id: *a, z: 0}]\n", WHIRL_ELIMIT, 2, 14, "alias '*a'"},
      {"whirl: 1\nnodes: [{id: !!int 1, z: 0}]\n", WHIRL_EUNSUPPORTED, 2, 14, "YAML tags are not supported"},
      {"whirl: 1\nnodes: !!seq [{id: 1, z: 0}]\n", WHIRL_EUNSUPPORTED, 2, 8, "YAML tags are not supported"},
      {"--- !!map\nwhirl: 1\n", WHIRL_EUNSUPPORTED, 1, 5, "YAML tags are not supported"},
      {"whirl: 1\ntitle: \"\xff\"\n", WHIRL_EPARSE, 2, 9, "invalid leading UTF-8 octet (byte 0xff)"},
      {"whirl: 1\ntitle: \"\xc3\"\n", WHIRL_EPARSE, 2, 10, "invalid trailing UTF-8 octet (byte 0x22)"},
      {"whirl: 1\ntitle: \"\x01\"\n", WHIRL_EPARSE, 2, 9, "control characters are not allowed"},
  };
  expect_bad_all(bad, N(bad));

  /* A NUL byte cannot be written in a C string literal test; build it. */
  char text[] = "whirl: 1\nti?le: x\n";
  text[11] = '\0';
  whirl_model *m = NULL;
  whirl_error err;
  assert_int_equal(whirl_model_parse(text, sizeof text - 1, "t.yaml", &m, &err), WHIRL_EPARSE);
  assert_null(m);
  assert_true(err.line == 2 && err.col == 3);
  assert_non_null(strstr(err.message, "NUL byte"));
}

/* Grow a string: n copies of `unit` between `head` and `tail`. */
static char *repeat(const char *head, const char *unit, size_t n, const char *tail, size_t *len) {
  size_t hl = strlen(head), ul = strlen(unit), tl = strlen(tail);
  char *s = malloc(hl + n * ul + tl + 1);
  assert_non_null(s);
  memcpy(s, head, hl);
  for (size_t i = 0; i < n; i++) memcpy(s + hl + i * ul, unit, ul);
  memcpy(s + hl + n * ul, tail, tl + 1);
  *len = hl + n * ul + tl;
  return s;
}

static void test_limits(void **state) {
  (void)state;
  whirl_model *m = NULL;
  whirl_error err;
  size_t len;

  /* 200 nested flow lists: refused at the 65th, column 9 + 64. */
  char *deep = repeat("whirl: 1\nx: ", "[", 200, "", &len);
  assert_int_equal(whirl_model_parse(deep, len, "t.yaml", &m, &err), WHIRL_ELIMIT);
  assert_true(err.line == 2 && err.col == 4 + 63);
  assert_non_null(strstr(err.message, "nested deeper than 64"));
  free(deep);

  /* Block nesting as well: "a:\n b:\n  c: ..." */
  char *block = malloc(200 * 202 + 64);
  assert_non_null(block);
  size_t o = (size_t)sprintf(block, "whirl: 1\n");
  for (int i = 0; i < 200; i++) o += (size_t)sprintf(block + o, "%*sk:\n", i, "");
  assert_int_equal(whirl_model_parse(block, o, "t.yaml", &m, &err), WHIRL_ELIMIT);
  free(block);

  /* Size: one byte over the limit is refused before it is looked at. */
  char *big = malloc((size_t)WHIRL_MODEL_MAX_BYTES + 1);
  assert_non_null(big);
  memset(big, ' ', (size_t)WHIRL_MODEL_MAX_BYTES + 1);
  assert_int_equal(whirl_model_parse(big, (size_t)WHIRL_MODEL_MAX_BYTES + 1, "t.yaml", &m, &err), WHIRL_ELIMIT);
  assert_non_null(strstr(err.message, "larger than the limit"));
  free(big);

  /* Events: a 16 MB file of empty lists inside a mapping has more than 10
   * million events; it is refused without running out of anything. */
  size_t n = ((size_t)WHIRL_MODEL_MAX_BYTES - 64) / 3;
  char *many = repeat("whirl: 1\nx: [", "[],", n, "]\n", &len);
  assert_true(len <= WHIRL_MODEL_MAX_BYTES);
  assert_int_equal(whirl_model_parse(many, len, "t.yaml", &m, &err), WHIRL_ELIMIT);
  assert_non_null(strstr(err.message, "more than 10000000 YAML events"));
  assert_int_equal(err.line, 2);
  free(many);
  assert_null(m);
}

/* The billion-laughs document: nine levels of aliases to ten copies each. */
static void test_alias_bomb(void **state) {
  (void)state;
  const char *text = "whirl: 1\n"
                     "a: &a [\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\"]\n"
                     "b: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]\n"
                     "c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b]\n";
  whirl_model *m = NULL;
  whirl_error err;
  assert_int_equal(whirl_model_parse(text, strlen(text), "t.yaml", &m, &err), WHIRL_ELIMIT);
  assert_true(err.line == 2 && err.col == 4);
  assert_non_null(strstr(err.message, "anchors and aliases are not supported"));
}

/* 100 000 nodes with shuffled ids, each rod referring to two of them: the
 * lookup must be a search, not a scan (a scan is 10^10 comparisons and would
 * run into the test timeout). */
static void test_many_nodes(void **state) {
  (void)state;
  enum { NN = 100000 };
  long *ids = malloc(NN * sizeof *ids);
  assert_non_null(ids);
  for (long i = 0; i < NN; i++) ids[i] = 3 * i - NN; /* distinct, some negative */
  unsigned long rng = 12345;
  for (long i = NN - 1; i > 0; i--) { /* Fisher-Yates with an LCG */
    rng = rng * 6364136223846793005UL + 1442695040888963407UL;
    long j = (long)((rng >> 33) % (unsigned long)(i + 1));
    long t = ids[i];
    ids[i] = ids[j], ids[j] = t;
  }
  size_t cap = (size_t)NN * 120 + 256, o = 0;
  char *text = malloc(cap);
  assert_non_null(text);
  o += (size_t)snprintf(text + o, cap - o, "whirl: 1\nmaterials: [{name: s, E: 1, nu: 0, rho: 1}]\nnodes:\n");
  for (long i = 0; i < NN; i++) o += (size_t)snprintf(text + o, cap - o, "- {id: %ld, z: %ld}\n", ids[i], i);
  o += (size_t)snprintf(text + o, cap - o, "rods:\n");
  for (long i = 0; i + 1 < NN; i++)
    o += (size_t)snprintf(text + o, cap - o, "- {nodes: [%ld, %ld], od: 1, material: s}\n", ids[i + 1], ids[i]);
  whirl_model *m = NULL;
  whirl_error err;
  whirl_status st = whirl_model_parse(text, o, "big.yaml", &m, &err);
  if (st != WHIRL_OK) print_error("%s:%d:%d: %s\n", err.file, err.line, err.col, err.message);
  assert_int_equal(st, WHIRL_OK);
  assert_int_equal(m->n_nodes, NN);
  assert_int_equal(m->n_rods, NN - 1);
  for (size_t i = 0; i + 1 < NN; i++) { /* written reversed, stored increasing z */
    assert_int_equal(m->rods[i].node[0], i);
    assert_int_equal(m->rods[i].node[1], i + 1);
  }
  whirl_model_free(m);

  /* A duplicate id as the last of 100 000 nodes is found and pointed at:
   * nodes start on line 4, "- {id: " is 7 columns. */
  o = (size_t)snprintf(text, cap, "whirl: 1\nmaterials: []\nnodes:\n");
  for (long i = 0; i < NN; i++) o += (size_t)snprintf(text + o, cap - o, "- {id: %ld, z: %ld}\n", ids[i], i);
  o += (size_t)snprintf(text + o, cap - o, "- {id: %ld, z: -1}\n", ids[NN / 2]);
  assert_int_equal(whirl_model_parse(text, o, "big.yaml", &m, &err), WHIRL_EINVAL);
  assert_int_equal(err.line, 4 + NN);
  assert_int_equal(err.col, 8);
  assert_non_null(strstr(err.message, "duplicate node id"));
  free(text);
  free(ids);
}

/* ---- files -------------------------------------------------------------- */

static void test_load(void **state) {
  (void)state;
  whirl_model *m = (whirl_model *)1;
  whirl_error err;
  char buf[1024];

  assert_int_equal(whirl_model_load("/nonexistent/dir/x.yaml", &m, &err), WHIRL_EIO);
  assert_null(m);
  assert_non_null(strstr(err.message, "cannot open: No such file"));
  whirl_error_format(&err, buf, sizeof buf);
  assert_string_equal(buf, "/nonexistent/dir/x.yaml: cannot open: No such file or directory");

  char path[] = "/tmp/whirl_test_parse_XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  const char *text = "whirl: 1\nnodes: [{id: 1, z: 0}]\nbearings:\n  - {node: 1, kxxx: 1e6}\n";
  assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
  close(fd);
  assert_int_equal(whirl_model_load(path, &m, &err), WHIRL_EPARSE);
  whirl_error_format(&err, buf, sizeof buf);
  char want[256];
  snprintf(want, sizeof want, "%s:4:15: unknown key 'kxxx' in bearing (did you mean 'kxx'?)", path);
  assert_string_equal(buf, want);

  /* A valid file: the model knows where it came from. */
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs("whirl: 1\nnodes: [{id: 1, z: 0}]\n", fp);
  fclose(fp);
  assert_int_equal(whirl_model_load(path, &m, &err), WHIRL_OK);
  assert_string_equal(m->source, path);
  whirl_model_free(m);

  /* One byte over the size limit. */
  fp = fopen(path, "w");
  assert_non_null(fp);
  assert_int_equal(fseek(fp, (long)WHIRL_MODEL_MAX_BYTES, SEEK_SET), 0);
  fputc('\n', fp);
  fclose(fp);
  assert_int_equal(whirl_model_load(path, &m, &err), WHIRL_ELIMIT);
  assert_null(m);
  assert_non_null(strstr(err.message, "larger than the limit"));
  unlink(path);

  /* An endless stream is cut off at the limit rather than read forever. */
  if (access("/dev/zero", R_OK) == 0) {
    assert_int_equal(whirl_model_load("/dev/zero", &m, &err), WHIRL_ELIMIT);
    assert_null(m);
  }
  /* A directory opens but cannot be read. */
  assert_int_equal(whirl_model_load("/", &m, &err), WHIRL_EIO);
  assert_non_null(strstr(err.message, "cannot read"));

  /* The Jeffcott example parses. */
  assert_int_equal(whirl_model_load(WHIRL_SOURCE_DIR "/models/jeffcott.yaml", &m, &err), WHIRL_OK);
  assert_true(m->n_nodes >= 1 && m->n_masses >= 1 && m->n_bearings >= 1);
  whirl_model_free(m);
}

static void test_bad_arguments(void **state) {
  (void)state;
  whirl_model *m = NULL;
  whirl_error err;
  assert_int_equal(whirl_model_parse("whirl: 1\n", 9, "t", NULL, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_model_parse(NULL, 5, "t", &m, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_model_load(NULL, &m, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_model_load("x", NULL, &err), WHIRL_EINVAL);
  /* No error record and no name are fine. */
  assert_int_equal(whirl_model_parse("whirl: 3\n", 9, NULL, &m, NULL), WHIRL_EUNSUPPORTED);
  assert_int_equal(whirl_model_parse(NULL, 0, NULL, &m, &err), WHIRL_EPARSE);
  assert_string_equal(err.file, "<memory>");
  /* The length is what counts, not a terminator. */
  const char *text = "whirl: 1\nnodes: [{id: 1, z: 0}]\ngarbage";
  assert_int_equal(whirl_model_parse(text, strlen(text) - 7, "t", &m, &err), WHIRL_OK);
  whirl_model_free(m);
}

/* ---- programmatic models ------------------------------------------------- */

/* Two nodes, a rod, a mass, a bearing: valid. */
static whirl_model *small_model(void) {
  whirl_model *m = whirl_model_new(NULL);
  assert_non_null(m);
  whirl_material mat = {.name = "steel", .E = 2e11, .G = 8e10, .rho = 7800};
  assert_int_equal(whirl_model_add_material(m, &mat, NULL), WHIRL_OK);
  whirl_node a = {.id = 10, .z = 0}, b = {.id = 20, .z = 0.5};
  size_t ia, ib;
  assert_int_equal(whirl_model_add_node(m, &a, &ia), WHIRL_OK);
  assert_int_equal(whirl_model_add_node(m, &b, &ib), WHIRL_OK);
  whirl_rod rod = {.node = {ia, ib}, .od = {0.05, 0.05}, .material = 0, .divisions = 2};
  assert_int_equal(whirl_model_add_rod(m, &rod, NULL), WHIRL_OK);
  whirl_mass mass = {.node = ib, .m = 2};
  assert_int_equal(whirl_model_add_mass(m, &mass, NULL), WHIRL_OK);
  whirl_bearing brg = {.node = ia, .to = WHIRL_GROUND, .kxx = 1e6, .kyy = 1e6};
  assert_int_equal(whirl_model_add_bearing(m, &brg, NULL), WHIRL_OK);
  whirl_unbalance u = {.node = ib, .me = 1e-4};
  assert_int_equal(whirl_model_add_unbalance(m, &u, NULL), WHIRL_OK);
  whirl_load l = {.node = ib, .f = {0, -10, 0}};
  assert_int_equal(whirl_model_add_load(m, &l, NULL), WHIRL_OK);
  return m;
}

static void expect_invalid(whirl_model *m, const char *fragment) {
  whirl_error err;
  char buf[1024];
  whirl_status st = whirl_model_validate(m, &err);
  assert_int_equal(st, err.code);
  whirl_error_format(&err, buf, sizeof buf);
  if (err.code == WHIRL_OK || !strstr(buf, fragment)) {
    print_error("expected \"%s\", got [%d] \"%s\"\n", fragment, err.code, buf);
    fail();
  }
  /* Built in code: no position, so the text is "<memory>: message". */
  assert_int_equal(err.line, 0);
  assert_int_equal(strncmp(buf, "<memory>: ", 10), 0);
  whirl_model_free(m);
}

static void test_programmatic(void **state) {
  (void)state;
  whirl_model *m = small_model();
  whirl_error err;
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_OK);
  assert_int_equal(err.code, WHIRL_OK);
  assert_int_equal(whirl_model_validate(m, NULL), WHIRL_OK);
  assert_int_equal(whirl_model_find_node(m, 20), 1);
  whirl_model_free(m);
  assert_int_equal(whirl_model_validate(NULL, &err), WHIRL_EINVAL);

  m = small_model(); m->materials[0].E = -1;
  expect_invalid(m, "<memory>: material #1: E = -1 Pa must be > 0");
  m = small_model(); m->materials[0].G = NAN;
  expect_invalid(m, "material #1: G is not a finite number");
  m = small_model(); m->materials[0].name[0] = '\0';
  expect_invalid(m, "material #1: name is empty");
  m = small_model(); memset(m->materials[0].name, 'x', WHIRL_NAME_MAX);
  expect_invalid(m, "name is longer than 63 bytes");
  m = small_model();
  whirl_material again = m->materials[0]; /* a copy: adding may move the array */
  assert_int_equal(whirl_model_add_material(m, &again, NULL), WHIRL_OK);
  expect_invalid(m, "material #2: duplicate material name 'steel'");
  m = small_model(); m->nodes[1].id = 10;
  expect_invalid(m, "node #2: duplicate node id 10");
  m = small_model(); m->nodes[0].z = INFINITY;
  expect_invalid(m, "node #1: z is not a finite number");
  m = small_model(); m->rods[0].id[1] = 0.06;
  expect_invalid(m, "rod #1: inner diameter id = 0.06 m must be less than outer diameter od = 0.05 m at node 20");
  m = small_model(); m->rods[0].od[0] = 0;
  expect_invalid(m, "rod #1: od = 0 m must be > 0");
  m = small_model(); m->rods[0].node[1] = 2;
  expect_invalid(m, "rod #1: node index 2 is out of range (the model has 2 nodes)");
  m = small_model(); m->rods[0].material = 1;
  expect_invalid(m, "rod #1: material index 1 is out of range");
  m = small_model(); m->rods[0].divisions = 0;
  expect_invalid(m, "rod #1: divisions = 0 must be between 1 and 100000");
  m = small_model(); m->rods[0].node[1] = 0;
  expect_invalid(m, "rod #1: zero-length rod: both ends are node 10");
  m = small_model(); m->nodes[1].z = 0;
  expect_invalid(m, "zero-length rod: nodes 10 and 20 are both at z = 0 m");
  m = small_model(); m->rods[0].node[0] = 1, m->rods[0].node[1] = 0;
  expect_invalid(m, "rod #1: node[0] (node 20, z = 0.5 m) must have the smaller z");
  m = small_model(); m->masses[0].Jp = -1;
  expect_invalid(m, "mass #1: Jp = -1 kg m^2 must be >= 0");
  m = small_model(); m->masses[0].node = 5;
  expect_invalid(m, "mass #1: node index 5 is out of range");
  m = small_model(); m->bearings[0].to = 0;
  expect_invalid(m, "bearing #1: bearing connects node 10 to itself");
  m = small_model(); m->bearings[0].to = 7;
  expect_invalid(m, "bearing #1: 'to' node index 7 is out of range");
  m = small_model(); m->bearings[0].to = -2;
  expect_invalid(m, "'to' node index -2 is out of range");
  m = small_model(); m->bearings[0].cxy = NAN;
  expect_invalid(m, "bearing #1: cxy is not a finite number");
  m = small_model(); m->unbalances[0].phase = INFINITY;
  expect_invalid(m, "unbalance #1: phase is not a finite number");
  m = small_model(); m->loads[0].mom[2] = NAN;
  expect_invalid(m, "load #1: mz is not a finite number");
  m = small_model(); m->gravity[1] = NAN;
  expect_invalid(m, "<memory>: gravity[1] is not a finite number");
  m = small_model(); m->version = 2;
  expect_invalid(m, "unsupported format version whirl: 2");
  m = whirl_model_new("code");
  whirl_error_clear(&err);
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_string_equal(err.message, "the model has no nodes");
  assert_string_equal(err.file, "code");
  whirl_model_free(m);

  /* A bearing between two nodes is fine. */
  m = small_model(); m->bearings[0].to = 1;
  assert_int_equal(whirl_model_validate(m, NULL), WHIRL_OK);
  whirl_model_free(m);
}

/* analyses: option values as command-line text (numbers as written, lists
 * joined with ',', booleans as flags), positions, default names, deep copy;
 * the shape and name rules with their positions. */
static void test_analyses(void **state) {
  (void)state;
  whirl_model *m = parse_ok(HEAD "analyses:\n"
                                 "  - command: modal\n"
                                 "    options: {modes: 6, rtol: 1e-8, speed: 0x10, json: true, quiet: False}\n"
                                 "  - name: spin_1\n"
                                 "    command: transient\n"
                                 "    options:\n"
                                 "      t-end: 300s\n"
                                 "      probe: [1, 2]\n"
                                 "      torque: 'const:0.001'\n"
                                 "  - {command: static}\n");
  assert_int_equal(m->n_analyses, 3);
  const whirl_analysis *a = &m->analyses[0];
  assert_string_equal(a->name, "modal-1");
  assert_string_equal(a->command, "modal");
  assert_int_equal(a->pos.line, 9);
  assert_int_equal(a->name_pos.line, 9); /* defaulted: the entry's position */
  assert_int_equal(a->command_pos.col, 14);
  assert_int_equal(a->n_options, 5);
  const char *keys[] = {"modes", "rtol", "speed", "json", "quiet"};
  const char *vals[] = {"6", "1e-8", "0x10", "true", "false"};
  const int flags[] = {0, 0, 0, 1, 1};
  for (int k = 0; k < 5; k++) {
    assert_string_equal(a->options[k].key, keys[k]);
    assert_string_equal(a->options[k].value, vals[k]);
    assert_int_equal(a->options[k].flag, flags[k]);
    assert_int_equal(a->options[k].key_pos.line, 10);
  }
  assert_int_equal(a->options[0].key_pos.col, 15);
  assert_int_equal(a->options[0].value_pos.col, 22);
  a = &m->analyses[1];
  assert_string_equal(a->name, "spin_1");
  assert_int_equal(a->name_pos.line, 11);
  assert_int_equal(a->name_pos.col, 11);
  assert_int_equal(a->n_options, 3);
  assert_string_equal(a->options[1].value, "1,2");
  assert_string_equal(a->options[2].value, "const:0.001");
  assert_int_equal(a->options[1].value_pos.line, 15);
  assert_string_equal(m->analyses[2].name, "static-3");
  assert_int_equal(m->analyses[2].n_options, 0);
  whirl_model *c = whirl_model_copy(m);
  assert_non_null(c);
  assert_int_equal(c->n_analyses, 3);
  assert_ptr_not_equal(c->analyses[1].options, m->analyses[1].options);
  assert_string_equal(c->analyses[1].options[1].value, "1,2");
  whirl_model_free(m);
  assert_string_equal(c->analyses[0].options[3].key, "json");
  whirl_model_free(c);
  m = parse_ok(HEAD "analyses: []\n");
  assert_int_equal(m->n_analyses, 0);
  whirl_model_free(m);

  bad_case bad[] = {
      {HEAD "analyses: {command: modal}\n", WHIRL_EPARSE, 8, 11, "expected a list of analysis entries for 'analyses'"},
      {HEAD "analyses: [modal]\n", WHIRL_EPARSE, 8, 12, "expected a mapping (one analysis)"},
      {HEAD "analyses:\n  - {name: a}\n", WHIRL_EPARSE, 9, 5, "missing required key 'command' in analysis"},
      {HEAD "analyses:\n  - {command: modal, option: {}}\n", WHIRL_EPARSE, 9, 22,
       "unknown key 'option' in analysis (did you mean 'options'?)"},
      {HEAD "analyses:\n  - {command: 3}\n", WHIRL_EPARSE, 9, 15, "expected a string for 'command' in analysis"},
      {HEAD "analyses:\n  - {command: modl}\n", WHIRL_EINVAL, 9, 15, "unknown command 'modl' (did you mean 'modal'?)"},
      {HEAD "analyses:\n  - {command: run}\n", WHIRL_EINVAL, 9, 15, "unknown command 'run'"},
      {HEAD "analyses:\n  - {command: check}\n", WHIRL_EINVAL, 9, 15, "unknown command 'check'"},
      {HEAD "analyses:\n  - {command: modal, name: 'a b'}\n", WHIRL_EINVAL, 9, 28, "may only hold letters"},
      {HEAD "analyses:\n  - {command: modal, name: ../x}\n", WHIRL_EINVAL, 9, 28, "may only hold letters"},
      {HEAD "analyses:\n  - {command: modal, name: ''}\n", WHIRL_EINVAL, 9, 28, "'name' in analysis is empty"},
      {HEAD "analyses:\n  - {command: modal, name: a}\n  - {command: static, name: a}\n", WHIRL_EINVAL, 10, 29,
       "analysis #2: duplicate name 'a' (first used by analysis #1 at line 9, column 5)"},
      {HEAD "analyses:\n  - {command: modal}\n  - {command: static, name: modal-1}\n", WHIRL_EINVAL, 10, 29,
       "duplicate name 'modal-1'"},
      {HEAD "analyses:\n  - {command: modal, name: modal-2}\n  - {command: modal}\n", WHIRL_EINVAL, 10, 5,
       "duplicate name 'modal-2' (the default name of this entry: give it a 'name')"},
      {HEAD "analyses:\n  - {command: modal, options: [json]}\n", WHIRL_EPARSE, 9, 31,
       "expected a mapping of option: value"},
      {HEAD "analyses:\n  - {command: modal, options: {modes: }}\n", WHIRL_EPARSE, 9, 32, "'modes' in the options of analysis 'modal-1' has no value"},
      {HEAD "analyses:\n  - {command: modal, options: {modes: {a: 1}}}\n", WHIRL_EPARSE, 9, 39,
       "expected a value (text, a number, true for a flag, or a list of values) for 'modes'"},
      {HEAD "analyses:\n  - {command: modal, options: {modes: []}}\n", WHIRL_EINVAL, 9, 39, "is an empty list"},
      {HEAD "analyses:\n  - {command: modal, options: {modes: [1, [2]]}}\n", WHIRL_EPARSE, 9, 43,
       "expected text or a number in the list"},
      {HEAD "analyses:\n  - {command: modal, options: {modes: [true]}}\n", WHIRL_EPARSE, 9, 40, "got a boolean"},
      {HEAD "analyses:\n  - {command: modal, options: {--modes: 4}}\n", WHIRL_EPARSE, 9, 32,
       "write option names without the leading '--' ('modes')"},
      {HEAD "analyses:\n  - {command: modal, options: {'mo des': 4}}\n", WHIRL_EPARSE, 9, 32, "is not an option name"},
      {HEAD "analyses:\n  - {command: modal, options: {5: 4}}\n", WHIRL_EPARSE, 9, 32, "expected a string for 'option name'"},
      {HEAD "analyses:\n  - {command: modal, options: {[a]: 4}}\n", WHIRL_EPARSE, 9, 32, "must be plain names"},
      {HEAD "analyses:\n  - {command: modal, options: {modes: 4, modes: 5}}\n", WHIRL_EPARSE, 9, 42,
       "duplicate option 'modes' in analysis 'modal-1' (first given at line 9, column 32)"},
  };
  expect_bad_all(bad, N(bad));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_analyses),
      cmocka_unit_test(test_block_style),
      cmocka_unit_test(test_flow_style),
      cmocka_unit_test(test_defaults),
      cmocka_unit_test(test_nu_or_G),
      cmocka_unit_test(test_tapered_and_reversed_rods),
      cmocka_unit_test(test_numbers_core_schema),
      cmocka_unit_test(test_strings),
      cmocka_unit_test(test_gravity_and_loads),
      cmocka_unit_test(test_syntax_and_structure_errors),
      cmocka_unit_test(test_version_errors),
      cmocka_unit_test(test_unknown_keys),
      cmocka_unit_test(test_missing_and_duplicate_keys),
      cmocka_unit_test(test_range_errors),
      cmocka_unit_test(test_reference_errors),
      cmocka_unit_test(test_yaml_features_refused),
      cmocka_unit_test(test_limits),
      cmocka_unit_test(test_alias_bomb),
      cmocka_unit_test(test_many_nodes),
      cmocka_unit_test(test_load),
      cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_programmatic),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
