/* whirl: semantic checks of a model (see whirl_model_validate in model.h).
 *
 * One set of rules for models read from a file and models built in code.
 * The reader passes a whirl_srcmap so that each message points at the
 * offending field; without one (programmatic models) the entry position is
 * used, which is line 0, and the message then carries no position.
 *
 * Checks run section by section in file-format order (version, gravity,
 * materials, nodes, rods, masses, bearings, unbalance, loads) and stop at the
 * first problem.  Numeric range rules are data (the tables below) applied by
 * one loop; only the rules that relate several fields are written out. */
#include <math.h>
#include <stdbool.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/parse_impl.h"

#define WHIRL_STR_(x) #x
#define WHIRL_STR(x) WHIRL_STR_(x)
#define WHIRL_DIVISIONS_MAX 100000 /* meshing a rod finer than this is a typo, not a model */

const int whirl_section_nslots[WHIRL_SEC_COUNT] = {
    WHIRL_TOP_NSLOTS,  WHIRL_MAT_NSLOTS, WHIRL_NODE_NSLOTS, WHIRL_ROD_NSLOTS,
    WHIRL_MASS_NSLOTS, WHIRL_BRG_NSLOTS, WHIRL_UNB_NSLOTS,  WHIRL_LOAD_NSLOTS, WHIRL_MAG_NSLOTS,
};

whirl_srcpos whirl_srcmap_get(const whirl_srcmap *map, whirl_section sec, size_t entry, int slot,
                              whirl_srcpos fallback) {
  if (!map || sec < 0 || sec >= WHIRL_SEC_COUNT || !map->pos[sec] || entry >= map->n_entries[sec] ||
      slot < 0 || slot >= whirl_section_nslots[sec])
    return fallback;
  whirl_srcpos p = map->pos[sec][entry * (size_t)whirl_section_nslots[sec] + (size_t)slot];
  return p.line > 0 ? p : fallback;
}

/* ---- reporting ------------------------------------------------------- */

typedef struct check {
  const whirl_model *m;
  const whirl_srcmap *map; /* may be NULL */
  whirl_error *err;        /* may be NULL */
} check;

static const char *const section_what[WHIRL_SEC_COUNT] = {
    "", "material", "node", "rod", "mass", "bearing", "unbalance", "load", "magnet bearing",
};

/* Record "<what> #<n>: <message>" (or just the message for the top level)
 * at the field's position.  Always returns WHIRL_EINVAL. */
static whirl_status fail(const check *c, whirl_section sec, size_t entry, int slot,
                         whirl_srcpos entry_pos, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;
static whirl_status fail(const check *c, whirl_section sec, size_t entry, int slot,
                         whirl_srcpos entry_pos, const char *fmt, ...) {
  char msg[WHIRL_ERROR_MSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  whirl_srcpos at = whirl_srcmap_get(c->map, sec, entry, slot, entry_pos);
  const char *file = c->m->source ? c->m->source : "<memory>";
  if (sec == WHIRL_SEC_TOP)
    return whirl_error_set(c->err, WHIRL_EINVAL, file, at.line, at.col, "%s", msg);
  return whirl_error_set(c->err, WHIRL_EINVAL, file, at.line, at.col, "%s #%zu: %s",
                         section_what[sec], entry + 1, msg);
}

whirl_status whirl_check_version(const whirl_model *m, long version, whirl_srcpos pos,
                                 whirl_error *err) {
  if (version >= 1 && version <= WHIRL_FORMAT_VERSION) return WHIRL_OK;
  return whirl_error_set(err, WHIRL_EUNSUPPORTED, m && m->source ? m->source : "<memory>", pos.line,
                         pos.col,
                         "unsupported format version whirl: %ld (this program reads version %s)",
                         version, WHIRL_FORMAT_VERSION == 1 ? "1" : "1 to " WHIRL_STR(WHIRL_FORMAT_VERSION));
}

/* ---- the tables of a model, generically ------------------------------- */

/* Base address, count and element size of a section's array.  The top level
 * is the model itself, one entry. */
const char *whirl_section_entries(const whirl_model *m, whirl_section sec, size_t *n, size_t *size) {
  switch (sec) {
  case WHIRL_SEC_TOP: *n = 1, *size = sizeof *m; return (const char *)m;
  case WHIRL_SEC_MATERIAL: *n = m->n_materials, *size = sizeof *m->materials; return (const char *)m->materials;
  case WHIRL_SEC_NODE: *n = m->n_nodes, *size = sizeof *m->nodes; return (const char *)m->nodes;
  case WHIRL_SEC_ROD: *n = m->n_rods, *size = sizeof *m->rods; return (const char *)m->rods;
  case WHIRL_SEC_MASS: *n = m->n_masses, *size = sizeof *m->masses; return (const char *)m->masses;
  case WHIRL_SEC_BEARING: *n = m->n_bearings, *size = sizeof *m->bearings; return (const char *)m->bearings;
  case WHIRL_SEC_UNBALANCE: *n = m->n_unbalances, *size = sizeof *m->unbalances; return (const char *)m->unbalances;
  case WHIRL_SEC_LOAD: *n = m->n_loads, *size = sizeof *m->loads; return (const char *)m->loads;
  case WHIRL_SEC_MAGNET:
    *n = m->n_magnet_bearings, *size = sizeof *m->magnet_bearings;
    return (const char *)m->magnet_bearings;
  case WHIRL_SEC_COUNT: break;
  }
  *n = 0, *size = 0;
  return NULL;
}

/* Offset of the whirl_srcpos of an entry (the top level uses gravity_pos:
 * its only positioned fields are the gravity components). */
static const size_t section_pos_offset[WHIRL_SEC_COUNT] = {
    offsetof(whirl_model, gravity_pos),   offsetof(whirl_material, pos), offsetof(whirl_node, pos),
    offsetof(whirl_rod, pos),             offsetof(whirl_mass, pos),     offsetof(whirl_bearing, pos),
    offsetof(whirl_unbalance, pos),       offsetof(whirl_load, pos),     offsetof(whirl_magnet_bearing, pos),
};

static whirl_srcpos entry_pos(const char *entry, whirl_section sec) {
  whirl_srcpos p;
  memcpy(&p, entry + section_pos_offset[sec], sizeof p);
  return p;
}

/* ---- numeric range rules ---------------------------------------------- */

typedef enum rule {
  RULE_FINITE,   /* any finite value */
  RULE_POSITIVE, /* finite, > 0 */
  RULE_NONNEG,   /* finite, >= 0 */
  RULE_UNIT      /* finite, in [0, 1] */
} rule;

typedef struct num_rule {
  whirl_section sec;
  int slot;
  size_t offset; /* of a double in the section's struct */
  rule r;
  const char *name; /* the file-format key */
  const char *unit; /* for messages, "" when dimensionless */
} num_rule;

#define D1 sizeof(double) /* offset of the second element of a double[2] / [3] */
static const num_rule num_rules[] = {
    {WHIRL_SEC_TOP, WHIRL_TOP_GX, offsetof(whirl_model, gravity), RULE_FINITE, "gravity[0]", "m/s^2"},
    {WHIRL_SEC_TOP, WHIRL_TOP_GY, offsetof(whirl_model, gravity) + D1, RULE_FINITE, "gravity[1]", "m/s^2"},
    {WHIRL_SEC_TOP, WHIRL_TOP_GZ, offsetof(whirl_model, gravity) + 2 * D1, RULE_FINITE, "gravity[2]", "m/s^2"},
    {WHIRL_SEC_MATERIAL, WHIRL_MAT_E, offsetof(whirl_material, E), RULE_POSITIVE, "E", "Pa"},
    {WHIRL_SEC_MATERIAL, WHIRL_MAT_G, offsetof(whirl_material, G), RULE_POSITIVE, "G", "Pa"},
    {WHIRL_SEC_MATERIAL, WHIRL_MAT_RHO, offsetof(whirl_material, rho), RULE_POSITIVE, "rho", "kg/m^3"},
    {WHIRL_SEC_NODE, WHIRL_NODE_Z, offsetof(whirl_node, z), RULE_FINITE, "z", "m"},
    {WHIRL_SEC_ROD, WHIRL_ROD_OD0, offsetof(whirl_rod, od), RULE_POSITIVE, "od", "m"},
    {WHIRL_SEC_ROD, WHIRL_ROD_OD1, offsetof(whirl_rod, od) + D1, RULE_POSITIVE, "od", "m"},
    {WHIRL_SEC_ROD, WHIRL_ROD_ID0, offsetof(whirl_rod, id), RULE_NONNEG, "id", "m"},
    {WHIRL_SEC_ROD, WHIRL_ROD_ID1, offsetof(whirl_rod, id) + D1, RULE_NONNEG, "id", "m"},
    {WHIRL_SEC_ROD, WHIRL_ROD_ADDED_MASS, offsetof(whirl_rod, added_mass), RULE_NONNEG, "added_mass", "kg/m"},
    {WHIRL_SEC_ROD, WHIRL_ROD_SHEAR_COEF, offsetof(whirl_rod, shear_coef), RULE_UNIT, "shear_coef", ""},
    {WHIRL_SEC_MASS, WHIRL_MASS_M, offsetof(whirl_mass, m), RULE_NONNEG, "m", "kg"},
    {WHIRL_SEC_MASS, WHIRL_MASS_JT, offsetof(whirl_mass, Jt), RULE_NONNEG, "Jt", "kg m^2"},
    {WHIRL_SEC_MASS, WHIRL_MASS_JP, offsetof(whirl_mass, Jp), RULE_NONNEG, "Jp", "kg m^2"},
    /* Bearing coefficients may have any sign (cross-coupling, negative
     * magnetic stiffness); they only have to be numbers. */
    {WHIRL_SEC_BEARING, WHIRL_BRG_KXX, offsetof(whirl_bearing, kxx), RULE_FINITE, "kxx", "N/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_KXY, offsetof(whirl_bearing, kxy), RULE_FINITE, "kxy", "N/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_KYX, offsetof(whirl_bearing, kyx), RULE_FINITE, "kyx", "N/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_KYY, offsetof(whirl_bearing, kyy), RULE_FINITE, "kyy", "N/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_CXX, offsetof(whirl_bearing, cxx), RULE_FINITE, "cxx", "N s/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_CXY, offsetof(whirl_bearing, cxy), RULE_FINITE, "cxy", "N s/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_CYX, offsetof(whirl_bearing, cyx), RULE_FINITE, "cyx", "N s/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_CYY, offsetof(whirl_bearing, cyy), RULE_FINITE, "cyy", "N s/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_KZZ, offsetof(whirl_bearing, kzz), RULE_FINITE, "kzz", "N/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_CZZ, offsetof(whirl_bearing, czz), RULE_FINITE, "czz", "N s/m"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_KTT, offsetof(whirl_bearing, ktt), RULE_FINITE, "ktt", "N m/rad"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_CTT, offsetof(whirl_bearing, ctt), RULE_FINITE, "ctt", "N m s/rad"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_KTOR, offsetof(whirl_bearing, ktor), RULE_FINITE, "ktor", "N m/rad"},
    {WHIRL_SEC_BEARING, WHIRL_BRG_CTOR, offsetof(whirl_bearing, ctor), RULE_FINITE, "ctor", "N m s/rad"},
    {WHIRL_SEC_UNBALANCE, WHIRL_UNB_ME, offsetof(whirl_unbalance, me), RULE_NONNEG, "me", "kg m"},
    {WHIRL_SEC_UNBALANCE, WHIRL_UNB_PHASE, offsetof(whirl_unbalance, phase), RULE_FINITE, "phase", "rad"},
    {WHIRL_SEC_LOAD, WHIRL_LOAD_FX, offsetof(whirl_load, f), RULE_FINITE, "fx", "N"},
    {WHIRL_SEC_LOAD, WHIRL_LOAD_FY, offsetof(whirl_load, f) + D1, RULE_FINITE, "fy", "N"},
    {WHIRL_SEC_LOAD, WHIRL_LOAD_FZ, offsetof(whirl_load, f) + 2 * D1, RULE_FINITE, "fz", "N"},
    {WHIRL_SEC_LOAD, WHIRL_LOAD_MX, offsetof(whirl_load, mom), RULE_FINITE, "mx", "N m"},
    {WHIRL_SEC_LOAD, WHIRL_LOAD_MY, offsetof(whirl_load, mom) + D1, RULE_FINITE, "my", "N m"},
    {WHIRL_SEC_LOAD, WHIRL_LOAD_MZ, offsetof(whirl_load, mom) + 2 * D1, RULE_FINITE, "mz", "N m"},
#define MAG(S, f, r, unit) {WHIRL_SEC_MAGNET, WHIRL_MAG_##S, offsetof(whirl_magnet_bearing, f), r, #f, unit}
    MAG(ROTOR_OD, rotor_od, RULE_POSITIVE, "m"),   MAG(ROTOR_ID, rotor_id, RULE_NONNEG, "m"),
    MAG(ROTOR_H, rotor_h, RULE_POSITIVE, "m"),     MAG(STATOR_OD, stator_od, RULE_POSITIVE, "m"),
    MAG(STATOR_ID, stator_id, RULE_NONNEG, "m"),   MAG(STATOR_H, stator_h, RULE_POSITIVE, "m"),
    MAG(SPACING, spacing, RULE_NONNEG, "m"),       MAG(BR, Br, RULE_POSITIVE, "T"),
    MAG(OFFSET, offset, RULE_FINITE, "m"),         MAG(TOL, tol, RULE_UNIT, ""),
#undef MAG
};
#undef D1

static whirl_status check_number(const check *c, const num_rule *r, size_t i, const char *entry) {
  double v;
  memcpy(&v, entry + r->offset, sizeof v);
  const char *sp = r->unit[0] ? " " : "";
  if (!isfinite(v)) return fail(c, r->sec, i, r->slot, entry_pos(entry, r->sec), "%s is not a finite number", r->name);
  switch (r->r) {
  case RULE_FINITE: return WHIRL_OK;
  case RULE_POSITIVE:
    if (v > 0) return WHIRL_OK;
    return fail(c, r->sec, i, r->slot, entry_pos(entry, r->sec), "%s = %g%s%s must be > 0", r->name, v, sp, r->unit);
  case RULE_NONNEG:
    if (v >= 0) return WHIRL_OK;
    return fail(c, r->sec, i, r->slot, entry_pos(entry, r->sec), "%s = %g%s%s must be >= 0", r->name, v, sp, r->unit);
  case RULE_UNIT:
    if (v >= 0 && v <= 1) return WHIRL_OK;
    return fail(c, r->sec, i, r->slot, entry_pos(entry, r->sec), "%s = %g must be in [0, 1] (0 = automatic)", r->name, v);
  }
  return WHIRL_OK;
}

/* Apply every numeric rule of `sec` to entry i. */
static whirl_status check_numbers(const check *c, whirl_section sec, size_t i, const char *entry) {
  for (size_t k = 0; k < sizeof num_rules / sizeof num_rules[0]; k++) {
    if (num_rules[k].sec != sec) continue;
    whirl_status st = check_number(c, &num_rules[k], i, entry);
    if (st != WHIRL_OK) return st;
  }
  return WHIRL_OK;
}

/* ---- node references --------------------------------------------------- */

typedef struct node_ref {
  whirl_section sec;
  int slot;
  size_t offset; /* of a size_t node index */
} node_ref;

static const node_ref node_refs[] = {
    {WHIRL_SEC_ROD, WHIRL_ROD_NODE0, offsetof(whirl_rod, node)},
    {WHIRL_SEC_ROD, WHIRL_ROD_NODE1, offsetof(whirl_rod, node) + sizeof(size_t)},
    {WHIRL_SEC_MASS, WHIRL_MASS_NODE, offsetof(whirl_mass, node)},
    {WHIRL_SEC_BEARING, WHIRL_BRG_NODE, offsetof(whirl_bearing, node)},
    {WHIRL_SEC_UNBALANCE, WHIRL_UNB_NODE, offsetof(whirl_unbalance, node)},
    {WHIRL_SEC_LOAD, WHIRL_LOAD_NODE, offsetof(whirl_load, node)},
    {WHIRL_SEC_MAGNET, WHIRL_MAG_NODE, offsetof(whirl_magnet_bearing, node)},
};

static whirl_status check_node_refs(const check *c, whirl_section sec, size_t i, const char *entry) {
  for (size_t k = 0; k < sizeof node_refs / sizeof node_refs[0]; k++) {
    if (node_refs[k].sec != sec) continue;
    size_t node;
    memcpy(&node, entry + node_refs[k].offset, sizeof node);
    if (node >= c->m->n_nodes)
      return fail(c, sec, i, node_refs[k].slot, entry_pos(entry, sec),
                  "node index %zu is out of range (the model has %zu nodes)", node, c->m->n_nodes);
  }
  return WHIRL_OK;
}

/* ---- rules relating several fields ------------------------------------ */

static whirl_status check_rod(const check *c, size_t i) {
  const whirl_model *m = c->m;
  const whirl_rod *r = &m->rods[i];
  if (r->material >= m->n_materials)
    return fail(c, WHIRL_SEC_ROD, i, WHIRL_ROD_MATERIAL, r->pos,
                "material index %zu is out of range (the model has %zu materials)", r->material,
                m->n_materials);
  if (r->divisions < 1 || r->divisions > WHIRL_DIVISIONS_MAX)
    return fail(c, WHIRL_SEC_ROD, i, WHIRL_ROD_DIVISIONS, r->pos,
                "divisions = %d must be between 1 and %d", r->divisions, WHIRL_DIVISIONS_MAX);
  const whirl_node *a = &m->nodes[r->node[0]], *b = &m->nodes[r->node[1]];
  bool tapered = r->od[0] != r->od[1] || r->id[0] != r->id[1];
  for (int end = 0; end < 2; end++) {
    if (r->id[end] < r->od[end]) continue;
    char at[48] = ""; /* which end, when the ends differ */
    if (tapered) snprintf(at, sizeof at, " at node %ld", (end ? b : a)->id);
    return fail(c, WHIRL_SEC_ROD, i, end ? WHIRL_ROD_ID1 : WHIRL_ROD_ID0, r->pos,
                "inner diameter id = %g m must be less than outer diameter od = %g m%s", r->id[end],
                r->od[end], at);
  }
  if (r->node[0] == r->node[1])
    return fail(c, WHIRL_SEC_ROD, i, WHIRL_ROD_NODE0, r->pos,
                "zero-length rod: both ends are node %ld", a->id);
  if (a->z == b->z)
    return fail(c, WHIRL_SEC_ROD, i, WHIRL_ROD_NODE0, r->pos,
                "zero-length rod: nodes %ld and %ld are both at z = %g m", a->id, b->id, a->z);
  if (a->z > b->z)
    return fail(c, WHIRL_SEC_ROD, i, WHIRL_ROD_NODE0, r->pos,
                "node[0] (node %ld, z = %g m) must have the smaller z (node %ld is at z = %g m)", a->id,
                a->z, b->id, b->z);
  return WHIRL_OK;
}

/* A second node `to` of a two-node element: ground, or another valid node. */
static whirl_status check_to(const check *c, whirl_section sec, size_t i, int slot, size_t node, long to,
                             whirl_srcpos pos) {
  if (to == WHIRL_GROUND) return WHIRL_OK;
  if (to < 0 || (unsigned long)to >= c->m->n_nodes)
    return fail(c, sec, i, slot, pos, "'to' node index %ld is out of range (the model has %zu nodes; %d means ground)",
                to, c->m->n_nodes, WHIRL_GROUND);
  if ((size_t)to == node)
    return fail(c, sec, i, slot, pos, "%s connects node %ld to itself ('to' must be another node, or omitted for ground)",
                section_what[sec], c->m->nodes[node].id);
  return WHIRL_OK;
}

static whirl_status check_bearing(const check *c, size_t i) {
  const whirl_bearing *b = &c->m->bearings[i];
  return check_to(c, WHIRL_SEC_BEARING, i, WHIRL_BRG_TO, b->node, b->to, b->pos);
}

#define WHIRL_MAGNET_RINGS_MAX 1000 /* rings per stack */

/* Ring counts, ring sections, and rotor and stator magnets that do not
 * occupy the same space at the nominal position: either nested radially
 * (one stack inside the other's bore) or apart axially. */
static whirl_status check_magnet(const check *c, size_t i) {
  const whirl_magnet_bearing *mb = &c->m->magnet_bearings[i];
  whirl_status st = check_to(c, WHIRL_SEC_MAGNET, i, WHIRL_MAG_TO, mb->node, mb->to, mb->pos);
  if (st) return st;
  if (mb->rings < 1 || mb->rings > WHIRL_MAGNET_RINGS_MAX)
    return fail(c, WHIRL_SEC_MAGNET, i, WHIRL_MAG_RINGS, mb->pos, "rings = %d must be between 1 and %d", mb->rings,
                WHIRL_MAGNET_RINGS_MAX);
  if (mb->rotor_id >= mb->rotor_od)
    return fail(c, WHIRL_SEC_MAGNET, i, WHIRL_MAG_ROTOR_ID, mb->pos,
                "rotor ring inner diameter rotor_id = %g m must be less than rotor_od = %g m", mb->rotor_id, mb->rotor_od);
  if (mb->stator_id >= mb->stator_od)
    return fail(c, WHIRL_SEC_MAGNET, i, WHIRL_MAG_STATOR_ID, mb->pos,
                "stator ring inner diameter stator_id = %g m must be less than stator_od = %g m", mb->stator_id,
                mb->stator_od);
  int nested = mb->rotor_od <= mb->stator_id || mb->stator_od <= mb->rotor_id;
  double hr = mb->rings * mb->rotor_h + (mb->rings - 1) * mb->spacing;
  double hs = mb->rings * mb->stator_h + (mb->rings - 1) * mb->spacing;
  if (!nested && fabs(mb->offset) < 0.5 * (hr + hs))
    return fail(c, WHIRL_SEC_MAGNET, i, WHIRL_MAG_OFFSET, mb->pos,
                "rotor and stator rings overlap: they are neither nested (rotor_od <= stator_id) nor axially apart "
                "(|offset| = %g m < %g m, half the sum of the stack heights)",
                fabs(mb->offset), 0.5 * (hr + hs));
  return WHIRL_OK;
}

/* ---- lookup tables ---------------------------------------------------- */

static int node_key_cmp(const void *pa, const void *pb) {
  const whirl_node_key *a = pa, *b = pb;
  if (a->id != b->id) return a->id < b->id ? -1 : 1;
  return (a->index > b->index) - (a->index < b->index);
}

static int material_key_cmp(const void *pa, const void *pb) {
  const whirl_material_key *a = pa, *b = pb;
  int d = strcmp(a->name, b->name);
  if (d) return d;
  return (a->index > b->index) - (a->index < b->index);
}

/* In a table sorted by (key, index), the entry that repeats an earlier key
 * and comes first in file order: the second element of the run whose second
 * element has the smallest index.  Returns the table position or n. */
static size_t first_repeat(const void *table, size_t n, size_t size,
                           int (*same)(const void *, const void *), size_t (*index_of)(const void *)) {
  size_t best = n;
  const char *t = table;
  for (size_t k = 1; k < n; k++) {
    if (!same(t + (k - 1) * size, t + k * size)) continue;
    if (k >= 2 && same(t + (k - 2) * size, t + k * size)) continue; /* not the run's second */
    if (best == n || index_of(t + k * size) < index_of(t + best * size)) best = k;
  }
  return best;
}

static int node_same(const void *a, const void *b) {
  return ((const whirl_node_key *)a)->id == ((const whirl_node_key *)b)->id;
}
static size_t node_index_of(const void *a) { return ((const whirl_node_key *)a)->index; }
static int material_same(const void *a, const void *b) {
  return strcmp(((const whirl_material_key *)a)->name, ((const whirl_material_key *)b)->name) == 0;
}
static size_t material_index_of(const void *a) { return ((const whirl_material_key *)a)->index; }

/* " (first defined at line L)" when the earlier entry has a position. */
static void first_at(char *buf, size_t size, whirl_srcpos p) {
  if (p.line > 0)
    snprintf(buf, size, " (first defined at line %d, column %d)", p.line, p.col);
  else
    buf[0] = '\0';
}

whirl_status whirl_node_table(const whirl_model *m, const whirl_srcmap *map, whirl_node_key **out,
                              whirl_error *err) {
  *out = NULL;
  size_t n = m->n_nodes;
  if (n == 0) return WHIRL_OK;
  whirl_node_key *t = malloc(n * sizeof *t);
  if (!t) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (node table)");
  for (size_t i = 0; i < n; i++) t[i] = (whirl_node_key){m->nodes[i].id, i};
  qsort(t, n, sizeof *t, node_key_cmp);
  size_t k = first_repeat(t, n, sizeof *t, node_same, node_index_of);
  if (k < n) {
    check c = {m, map, err};
    size_t first = t[k - 1].index, dup = t[k].index;
    char where[64];
    first_at(where, sizeof where,
             whirl_srcmap_get(map, WHIRL_SEC_NODE, first, WHIRL_NODE_ID, m->nodes[first].pos));
    free(t);
    return fail(&c, WHIRL_SEC_NODE, dup, WHIRL_NODE_ID, m->nodes[dup].pos, "duplicate node id %ld%s",
                m->nodes[dup].id, where);
  }
  *out = t;
  return WHIRL_OK;
}

long whirl_node_table_find(const whirl_node_key *table, size_t n, long id) {
  size_t lo = 0, hi = n; /* invariant: the answer, if any, is in [lo, hi) */
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (table[mid].id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < n && table[lo].id == id ? (long)table[lo].index : -1;
}

whirl_status whirl_material_table(const whirl_model *m, const whirl_srcmap *map,
                                  whirl_material_key **out, whirl_error *err) {
  *out = NULL;
  size_t n = m->n_materials;
  check c = {m, map, err};
  for (size_t i = 0; i < n; i++) {
    const whirl_material *mat = &m->materials[i];
    if (!memchr(mat->name, '\0', sizeof mat->name))
      return fail(&c, WHIRL_SEC_MATERIAL, i, WHIRL_MAT_NAME, mat->pos,
                  "name is longer than %d bytes", WHIRL_NAME_MAX - 1);
    if (mat->name[0] == '\0')
      return fail(&c, WHIRL_SEC_MATERIAL, i, WHIRL_MAT_NAME, mat->pos, "name is empty");
  }
  if (n == 0) return WHIRL_OK;
  whirl_material_key *t = malloc(n * sizeof *t);
  if (!t) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (material table)");
  for (size_t i = 0; i < n; i++) t[i] = (whirl_material_key){m->materials[i].name, i};
  qsort(t, n, sizeof *t, material_key_cmp);
  size_t k = first_repeat(t, n, sizeof *t, material_same, material_index_of);
  if (k < n) {
    size_t first = t[k - 1].index, dup = t[k].index;
    char where[64];
    first_at(where, sizeof where,
             whirl_srcmap_get(map, WHIRL_SEC_MATERIAL, first, WHIRL_MAT_NAME, m->materials[first].pos));
    free(t);
    return fail(&c, WHIRL_SEC_MATERIAL, dup, WHIRL_MAT_NAME, m->materials[dup].pos,
                "duplicate material name '%s'%s", m->materials[dup].name, where);
  }
  *out = t;
  return WHIRL_OK;
}

long whirl_material_table_find(const whirl_material_key *table, size_t n, const char *name) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (strcmp(table[mid].name, name) < 0)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < n && strcmp(table[lo].name, name) == 0 ? (long)table[lo].index : -1;
}

/* ---- the whole model -------------------------------------------------- */

whirl_status whirl_model_check(const whirl_model *m, const whirl_srcmap *map, whirl_error *err) {
  if (!m) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no model");
  check c = {m, map, err};
  whirl_status st = whirl_check_version(
      m, m->version, whirl_srcmap_get(map, WHIRL_SEC_TOP, 0, WHIRL_TOP_VERSION, (whirl_srcpos){0, 0}), err);
  if (st != WHIRL_OK) return st;
  if (m->n_nodes == 0) return fail(&c, WHIRL_SEC_TOP, 0, -1, (whirl_srcpos){0, 0}, "the model has no nodes");

  /* Uniqueness of node ids and material names (the tables are only built to
   * find repeats here; the reader keeps its own for lookups). */
  whirl_node_key *nodes = NULL;
  whirl_material_key *mats = NULL;
  if ((st = whirl_node_table(m, map, &nodes, err)) != WHIRL_OK) return st;
  free(nodes);
  if ((st = whirl_material_table(m, map, &mats, err)) != WHIRL_OK) return st;
  free(mats);

  for (int s = 0; s < WHIRL_SEC_COUNT; s++) {
    whirl_section sec = (whirl_section)s;
    size_t n, size;
    const char *base = whirl_section_entries(m, sec, &n, &size);
    for (size_t i = 0; i < n; i++) {
      const char *entry = base + i * size;
      if ((st = check_numbers(&c, sec, i, entry)) != WHIRL_OK) return st;
      if ((st = check_node_refs(&c, sec, i, entry)) != WHIRL_OK) return st;
      if (sec == WHIRL_SEC_ROD && (st = check_rod(&c, i)) != WHIRL_OK) return st;
      if (sec == WHIRL_SEC_BEARING && (st = check_bearing(&c, i)) != WHIRL_OK) return st;
      if (sec == WHIRL_SEC_MAGNET && (st = check_magnet(&c, i)) != WHIRL_OK) return st;
    }
  }
  return WHIRL_OK;
}

whirl_status whirl_model_validate(const whirl_model *m, whirl_error *err) {
  whirl_error_clear(err);
  return whirl_model_check(m, NULL, err);
}
