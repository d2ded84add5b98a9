/* Parameter access by file path: whirl_model_set_number / _get_number
 * (src/model/parse.c).  Expected values are the numbers written in the YAML
 * text below (so a path must land on exactly the value its key was read
 * into), G = E / (2 (1 + nu)) for isotropic material, and the rod end order
 * of docs/model-format.md (stored with z increasing). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "whirl/model.h"

static const char *const text =
    "whirl: 1\n"
    "gravity: [0.5, -9.81, 0.25]\n"
    "materials:\n"
    "  - {name: steel, E: 2e11, nu: 0.25, rho: 7800}\n"
    "  - {name: alu, E: 7e10, G: 2.6e10, rho: 2700}\n"
    "nodes:\n"
    "  - {id: 1, z: 0}\n"
    "  - {id: 2, z: 0.5}\n"
    "  - {id: 3, z: 1.0}\n"
    "rods:\n"
    "  - {nodes: [1, 2], od: 0.05, material: steel, divisions: 3}\n"
    "  - {nodes: [3, 2], od: [0.03, 0.04], material: alu}\n" /* stored as [2, 3]: od = [0.04, 0.03] */
    "masses:\n"
    "  - {node: 1, m: 1.5}\n"
    "  - {node: 2, m: 2.5, Jt: 0.01}\n"
    "  - {node: 3, m: 3.5, Jp: 0.02}\n"
    "bearings:\n"
    "  - {node: 1, kxx: 1e6, cyy: 40}\n"
    "unbalance:\n"
    "  - {node: 2, me: 1e-4, phase: 0.5}\n"
    "loads:\n"
    "  - {node: 2, fy: -100}\n"
    "magnet_bearings:\n"
    "  - {node: 3, rings: 2, rotor_od: 0.02, rotor_h: 0.005, stator_od: 0.05, stator_id: 0.03,\n"
    "     stator_h: 0.005, Br: 1.2, offset: 0, magnetisation: alternating}\n";

static whirl_model *load(void) {
  whirl_model *m = NULL;
  whirl_error err;
  whirl_status st = whirl_model_parse(text, strlen(text), "p.yaml", &m, &err);
  if (st != WHIRL_OK) print_error("%s:%d:%d: %s\n", err.file, err.line, err.col, err.message);
  assert_int_equal(st, WHIRL_OK);
  return m;
}

static double get(const whirl_model *m, const char *path) {
  double v = NAN;
  whirl_error err;
  whirl_status st = whirl_model_get_number(m, path, &v, &err);
  if (st != WHIRL_OK) print_error("get %s: %s\n", path, err.message);
  assert_int_equal(st, WHIRL_OK);
  return v;
}

static void set(whirl_model *m, const char *path, double v) {
  whirl_error err;
  whirl_status st = whirl_model_set_number(m, path, v, &err);
  if (st != WHIRL_OK) print_error("set %s: %s\n", path, err.message);
  assert_int_equal(st, WHIRL_OK);
}

/* A refused path: EINVAL, the path and `fragment` in the message, no position. */
static void refused(whirl_model *m, const char *path, const char *fragment) {
  whirl_error err;
  double v = 0;
  whirl_status st = whirl_model_get_number(m, path, &v, &err);
  if (st != WHIRL_EINVAL || !strstr(err.message, fragment))
    print_error("get %s: expected ...%s..., got [%d] %s\n", path, fragment, st, err.message);
  assert_int_equal(st, WHIRL_EINVAL);
  assert_non_null(strstr(err.message, fragment));
  assert_int_equal(err.line, 0);
  st = whirl_model_set_number(m, path, 1.0, &err);
  if (st != WHIRL_EINVAL || !strstr(err.message, fragment))
    print_error("set %s: expected ...%s..., got [%d] %s\n", path, fragment, st, err.message);
  assert_int_equal(st, WHIRL_EINVAL);
  assert_non_null(strstr(err.message, fragment));
}

static void test_get_file_values(void **state) {
  (void)state;
  whirl_model *m = load();
  assert_true(get(m, "gravity[0]") == 0.5);
  assert_true(get(m, "gravity[1]") == -9.81);
  assert_true(get(m, "gravity[2]") == 0.25);
  assert_true(get(m, "materials[0].E") == 2e11);
  assert_true(get(m, "materials[1].G") == 2.6e10);
  assert_true(get(m, "materials[1].rho") == 2700);
  /* nu is not stored; it comes back from E and G (exact for 0.25: G = 8e10). */
  assert_true(get(m, "materials[0].nu") == 0.25);
  assert_true(get(m, "nodes[1].z") == 0.5);
  assert_true(get(m, "rods[0].od") == 0.05);
  assert_true(get(m, "rods[0].od[1]") == 0.05);
  assert_true(get(m, "rods[0].divisions") == 3);
  assert_true(get(m, "rods[1].od[0]") == 0.04); /* the end at node 2, the smaller z */
  assert_true(get(m, "rods[1].od[1]") == 0.03);
  assert_true(get(m, "rods[1].id") == 0);
  assert_true(get(m, "masses[0].m") == 1.5);
  assert_true(get(m, "masses[2].m") == 3.5);
  assert_true(get(m, "masses[1].Jt") == 0.01);
  assert_true(get(m, "masses[2].Jp") == 0.02);
  assert_true(get(m, "bearings[0].kxx") == 1e6);
  assert_true(get(m, "bearings[0].cyy") == 40);
  assert_true(get(m, "bearings[0].kyy") == 0);
  assert_true(get(m, "unbalance[0].me") == 1e-4);
  assert_true(get(m, "unbalance[0].phase") == 0.5);
  assert_true(get(m, "loads[0].fy") == -100);
  assert_true(get(m, "loads[0].mz") == 0);
  assert_true(get(m, "magnet_bearings[0].Br") == 1.2);
  assert_true(get(m, "magnet_bearings[0].rings") == 2);
  assert_true(get(m, "magnet_bearings[0].stator_id") == 0.03);
  whirl_model_free(m);
}

static void test_set_lands_in_struct(void **state) {
  (void)state;
  whirl_model *m = load();
  set(m, "masses[2].m", 7.25);
  assert_true(m->masses[2].m == 7.25);
  assert_true(m->masses[0].m == 1.5 && m->masses[1].m == 2.5); /* neighbours untouched */
  set(m, "bearings[0].kxy", -3e4);
  assert_true(m->bearings[0].kxy == -3e4);
  assert_true(m->bearings[0].kxx == 1e6);
  set(m, "gravity[1]", -1.62);
  assert_true(m->gravity[1] == -1.62 && m->gravity[0] == 0.5 && m->gravity[2] == 0.25);
  set(m, "loads[0].mx", 12);
  assert_true(m->loads[0].mom[0] == 12 && m->loads[0].f[1] == -100);
  set(m, "nodes[2].z", 1.25);
  assert_true(m->nodes[2].z == 1.25);
  /* Both ends without an index, one end with. */
  set(m, "rods[1].od", 0.06);
  assert_true(m->rods[1].od[0] == 0.06 && m->rods[1].od[1] == 0.06);
  set(m, "rods[1].id[1]", 0.01);
  assert_true(m->rods[1].id[0] == 0 && m->rods[1].id[1] == 0.01);
  whirl_error err;
  double v;
  assert_int_equal(whirl_model_get_number(m, "rods[1].id", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "the two ends differ"));
  /* Integers. */
  set(m, "rods[0].divisions", 8);
  assert_int_equal(m->rods[0].divisions, 8);
  assert_int_equal(whirl_model_set_number(m, "rods[0].divisions", 2.5, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "expected an integer, got 2.5"));
  assert_int_equal(m->rods[0].divisions, 8);
  /* nu recomputes G from the current E: G = 2e11 / (2 (1 + 0.3)). */
  set(m, "materials[0].nu", 0.3);
  assert_true(fabs(m->materials[0].G - 2e11 / 2.6) <= 1e-15 * m->materials[0].G);
  assert_int_equal(whirl_model_set_number(m, "materials[0].nu", 0.5, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "must be in (-1, 0.5)"));
  /* Non-finite values are refused before anything is written. */
  assert_int_equal(whirl_model_set_number(m, "masses[0].m", NAN, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "not a finite number"));
  assert_true(m->masses[0].m == 1.5);
  /* The model still validates, and a bad value is left to validation. */
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_OK);
  set(m, "masses[1].m", -1);
  assert_int_equal(whirl_model_validate(m, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "mass #2: m = -1 kg must be >= 0"));
  whirl_model_free(m);
}

static void test_refused_paths(void **state) {
  (void)state;
  whirl_model *m = load();
  refused(m, "massses[0].m", "unknown section 'massses' (did you mean 'masses'?)");
  refused(m, "masses[0].mm", "unknown key 'mm' in mass (did you mean 'm'?)");
  refused(m, "bearings[0].kxxx", "(did you mean 'kxx'?)");
  refused(m, "masses[3].m", "index 3 is out of range: 'masses' has 3 entries (0 to 2)");
  refused(m, "masses[99999999999999999999999].m", "out of range: 'masses' has 3 entries");
  refused(m, "loads[1].fx", "'loads' has 1 entry (0 to 0)");
  refused(m, "masses.m", "'masses' is a list: give an entry index");
  refused(m, "masses[0]", "name a key of the mass");
  refused(m, "masses[0].node", "'node' refers to nodes");
  refused(m, "rods[0].nodes", "'nodes' refers to nodes");
  refused(m, "bearings[0].to", "'to' refers to nodes");
  refused(m, "rods[0].material", "'material' refers to a material");
  refused(m, "nodes[0].id", "'id' is a node label");
  refused(m, "materials[0].name", "'name' is a name or keyword");
  refused(m, "magnet_bearings[0].magnetisation", "is a name or keyword");
  refused(m, "masses[0].m[0]", "'m' is a single value, not a list");
  refused(m, "rods[0].od[2]", "'od' has 2 ends");
  refused(m, "gravity", "'gravity' has 3 components");
  refused(m, "gravity[3]", "'gravity' has 3 components");
  refused(m, "gravity.x", "'gravity' is a list of 3 numbers");
  refused(m, "whirl", "format version");
  refused(m, "title", "'title' is text");
  refused(m, "", "malformed path");
  refused(m, "masses[0].", "malformed path");
  refused(m, "masses[].m", "malformed path");
  refused(m, "masses[-1].m", "malformed path");
  refused(m, "masses[0].m extra", "malformed path");
  refused(m, "masses[0].m.x", "malformed path");
  refused(m, "masses[0", "malformed path");
  whirl_error err;
  assert_int_equal(whirl_model_get_number(m, NULL, NULL, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_model_get_number(NULL, "masses[0].m", NULL, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_model_get_number(m, "masses[0].m", NULL, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_model_set_number(NULL, "masses[0].m", 1, NULL), WHIRL_EINVAL);
  /* The message names the path. */
  assert_int_equal(whirl_model_get_number(m, "masses[7].m", NULL, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "parameter 'masses[7].m': "));
  whirl_model_free(m);
}

/* An empty table says so rather than "0 to -1". */
static void test_empty_section(void **state) {
  (void)state;
  const char *t = "whirl: 1\nnodes: [{id: 1, z: 0}]\n";
  whirl_model *m = NULL;
  assert_int_equal(whirl_model_parse(t, strlen(t), "e.yaml", &m, NULL), WHIRL_OK);
  refused(m, "bearings[0].kxx", "index 0 is out of range: 'bearings' is empty in this model");
  whirl_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_get_file_values),
      cmocka_unit_test(test_set_lands_in_struct),
      cmocka_unit_test(test_refused_paths),
      cmocka_unit_test(test_empty_section),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
