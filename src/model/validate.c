/* whirl: semantic checks of a model (see whirl_model_validate in model.h).
 *
 * One set of rules for models read from a file and models built in code.
 * The reader passes a whirl_srcmap so that each message points at the
 * offending field; without one (programmatic models) the entry position is
 * used, which is line 0, and the message then carries no position.
 *
 * Checks run section by section in file-format order (version, gravity,
 * materials, nodes, rods, masses, bearings, unbalance, loads, magnet
 * bearings, journal bearings, rigid links, magnetic controls, harmonic
 * loads, base motion, operating) and stop at the first problem.  Numeric range rules are data (the tables below) applied by
 * one loop; only the rules that relate several fields are written out. */
#include <ctype.h>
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
    WHIRL_JB_NSLOTS,   WHIRL_RL_NSLOTS,  WHIRL_MC_NSLOTS,   WHIRL_HL_NSLOTS,   WHIRL_BASE_NSLOTS,
    WHIRL_OP_NSLOTS,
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
    "journal bearing", "rigid link", "magnetic control", "harmonic load", "base_motion", "operating",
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
  if (sec == WHIRL_SEC_BASE || sec == WHIRL_SEC_OPERATING) /* one mapping: no entry number */
    return whirl_error_set(c->err, WHIRL_EINVAL, file, at.line, at.col, "%s: %s", section_what[sec], msg);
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
  case WHIRL_SEC_JOURNAL:
    *n = m->n_journal_bearings, *size = sizeof *m->journal_bearings;
    return (const char *)m->journal_bearings;
  case WHIRL_SEC_RIGID: *n = m->n_rigid_links, *size = sizeof *m->rigid_links; return (const char *)m->rigid_links;
  case WHIRL_SEC_MAGCTL:
    *n = m->n_magnetic_controls, *size = sizeof *m->magnetic_controls;
    return (const char *)m->magnetic_controls;
  case WHIRL_SEC_HARMONIC:
    *n = m->n_harmonic_loads, *size = sizeof *m->harmonic_loads;
    return (const char *)m->harmonic_loads;
  case WHIRL_SEC_BASE:
    *n = m->base_motion.present ? 1 : 0, *size = sizeof m->base_motion;
    return (const char *)&m->base_motion;
  case WHIRL_SEC_OPERATING:
    *n = m->operating.present ? 1 : 0, *size = sizeof m->operating;
    return (const char *)&m->operating;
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
    offsetof(whirl_journal_bearing, pos), offsetof(whirl_rigid_link, pos), offsetof(whirl_magnetic_control, pos),
    offsetof(whirl_harmonic_load, pos),   offsetof(whirl_base_motion, pos), offsetof(whirl_operating, pos),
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
  RULE_UNIT,     /* finite, in [0, 1], 0 meaning "automatic" */
  RULE_FRACTION  /* finite, in [0, 1] (a weight) */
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
    /* Journal bearings: the film geometry and oil must be physical; the
     * keyword, grid and eps_max rules are in check_journal. */
#define JB(S, f, r, key, unit) {WHIRL_SEC_JOURNAL, WHIRL_JB_##S, offsetof(whirl_journal_bearing, f), r, key, unit}
    JB(DIAMETER, D, RULE_POSITIVE, "diameter", "m"),    JB(LENGTH, L, RULE_POSITIVE, "length", "m"),
    JB(CLEARANCE, c, RULE_POSITIVE, "clearance", "m"),  JB(VISCOSITY, mu, RULE_POSITIVE, "viscosity", "Pa s"),
    JB(EPS_MAX, eps_max, RULE_FINITE, "eps_max", ""),   JB(TOL, tol, RULE_FINITE, "tol", ""),
#undef JB
    /* Magnetic controls: gains of either sign (a destabilising negative
     * stiffness is a legitimate model); eta a weight; n in check_magctl. */
#define MC(S, f, r, unit) {WHIRL_SEC_MAGCTL, WHIRL_MC_##S, offsetof(whirl_magnetic_control, f), r, #f, unit}
    MC(KP, kp, RULE_FINITE, "N/m"),   MC(KD, kd, RULE_FINITE, "N s/m"),  MC(X0, x0, RULE_FINITE, "m"),
    MC(Y0, y0, RULE_FINITE, "m"),     MC(ETA, eta, RULE_FRACTION, ""),   MC(KZ, kz, RULE_FINITE, "N/m"),
    MC(BETA, beta, RULE_FINITE, ""),  MC(SIGMA, sigma, RULE_FINITE, ""), MC(N, n, RULE_FINITE, ""),
#undef MC
#define HL(S, f, r, key, unit) {WHIRL_SEC_HARMONIC, WHIRL_HL_##S, offsetof(whirl_harmonic_load, f), r, key, unit}
    HL(FX, f, RULE_FINITE, "fx", "N"),   HL(FY, f[1], RULE_FINITE, "fy", "N"),   HL(FZ, f[2], RULE_FINITE, "fz", "N"),
    HL(MX, mom, RULE_FINITE, "mx", "N m"), HL(MY, mom[1], RULE_FINITE, "my", "N m"),
    HL(MZ, mom[2], RULE_FINITE, "mz", "N m"), HL(FREQ, freq, RULE_POSITIVE, "freq", "rad/s"),
    HL(PHASE, phase, RULE_FINITE, "phase", "rad"),
#undef HL
#define BASE(k, f, key, unit) {WHIRL_SEC_BASE, k, offsetof(whirl_base_motion, f), RULE_FINITE, key, unit}
    BASE(WHIRL_BASE_AMP + 0, amp[0], "x", "m"),      BASE(WHIRL_BASE_AMP + 1, amp[1], "y", "m"),
    BASE(WHIRL_BASE_AMP + 2, amp[2], "z", "m"),      BASE(WHIRL_BASE_AMP + 3, amp[3], "tx", "rad"),
    BASE(WHIRL_BASE_AMP + 4, amp[4], "ty", "rad"),   BASE(WHIRL_BASE_AMP + 5, amp[5], "tz", "rad"),
    BASE(WHIRL_BASE_PHASE + 0, phase[0], "phase_x", "rad"),   BASE(WHIRL_BASE_PHASE + 1, phase[1], "phase_y", "rad"),
    BASE(WHIRL_BASE_PHASE + 2, phase[2], "phase_z", "rad"),   BASE(WHIRL_BASE_PHASE + 3, phase[3], "phase_tx", "rad"),
    BASE(WHIRL_BASE_PHASE + 4, phase[4], "phase_ty", "rad"),  BASE(WHIRL_BASE_PHASE + 5, phase[5], "phase_tz", "rad"),
#undef BASE
    {WHIRL_SEC_BASE, WHIRL_BASE_FREQ, offsetof(whirl_base_motion, freq), RULE_POSITIVE, "freq", "rad/s"},
    {WHIRL_SEC_OPERATING, WHIRL_OP_SPEED, offsetof(whirl_operating, speed), RULE_NONNEG, "speed", "rad/s"},
    {WHIRL_SEC_OPERATING, WHIRL_OP_SPEED_MIN, offsetof(whirl_operating, speed_min), RULE_NONNEG, "speed_min", "rad/s"},
    {WHIRL_SEC_OPERATING, WHIRL_OP_SPEED_MAX, offsetof(whirl_operating, speed_max), RULE_NONNEG, "speed_max", "rad/s"},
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
  case RULE_FRACTION:
    if (v >= 0 && v <= 1) return WHIRL_OK;
    return fail(c, r->sec, i, r->slot, entry_pos(entry, r->sec), "%s = %g must be in [0, 1]", r->name, v);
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
    {WHIRL_SEC_JOURNAL, WHIRL_JB_NODE, offsetof(whirl_journal_bearing, node)},
    {WHIRL_SEC_RIGID, WHIRL_RL_MASTER, offsetof(whirl_rigid_link, master)},
    {WHIRL_SEC_MAGCTL, WHIRL_MC_NODE, offsetof(whirl_magnetic_control, node)},
    {WHIRL_SEC_HARMONIC, WHIRL_HL_NODE, offsetof(whirl_harmonic_load, node)},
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

#define WHIRL_BEARING_TABLE_MAX 100000 /* points per speed table */

/* Speed tables (model.h): at least 2 points, speeds finite, >= 0 and
 * strictly increasing (the interpolant needs distinct abscissae), values
 * finite.  Positions: the list's key (the element is named in the message). */
static whirl_status check_bearing_tables(const check *c, size_t i) {
  const whirl_bearing *b = &c->m->bearings[i];
  if (b->n_speeds == 0) return WHIRL_OK;
  if (!b->speeds)
    return fail(c, WHIRL_SEC_BEARING, i, WHIRL_BRG_SPEEDS, b->pos, "n_speeds = %zu but no 'speeds' array", b->n_speeds);
  if (b->n_speeds < 2)
    return fail(c, WHIRL_SEC_BEARING, i, WHIRL_BRG_SPEEDS, b->pos,
                "'speeds' has 1 point: a table over speed needs at least 2 (or give the coefficients as numbers)");
  if (b->n_speeds > WHIRL_BEARING_TABLE_MAX)
    return fail(c, WHIRL_SEC_BEARING, i, WHIRL_BRG_SPEEDS, b->pos, "'speeds' has %zu points, more than %d",
                b->n_speeds, WHIRL_BEARING_TABLE_MAX);
  for (size_t k = 0; k < b->n_speeds; k++) {
    double w = b->speeds[k];
    if (!isfinite(w) || w < 0.0)
      return fail(c, WHIRL_SEC_BEARING, i, WHIRL_BRG_SPEEDS, b->pos,
                  "speeds[%zu] = %g rad/s must be a finite speed >= 0", k, w);
    if (k > 0 && !(w > b->speeds[k - 1]))
      return fail(c, WHIRL_SEC_BEARING, i, WHIRL_BRG_SPEEDS, b->pos,
                  "'speeds' must increase strictly: speeds[%zu] = %g rad/s is not above speeds[%zu] = %g rad/s", k,
                  w, k - 1, b->speeds[k - 1]);
  }
  int any = 0;
  for (int t = 0; t < WHIRL_BRG_NTABLES; t++) {
    if (!b->table[t]) continue;
    any = 1;
    for (size_t k = 0; k < b->n_speeds; k++)
      if (!isfinite(b->table[t][k]))
        return fail(c, WHIRL_SEC_BEARING, i, WHIRL_BRG_KXX + t, b->pos, "%s[%zu] = %g must be a finite number",
                    whirl_bearing_table_name(t), k, b->table[t][k]);
  }
  if (!any)
    return fail(c, WHIRL_SEC_BEARING, i, WHIRL_BRG_SPEEDS, b->pos,
                "'speeds' without a coefficient table: give kxx, ..., cyy as lists over the speeds");
  return WHIRL_OK;
}

static whirl_status check_bearing(const check *c, size_t i) {
  const whirl_bearing *b = &c->m->bearings[i];
  whirl_status st = check_to(c, WHIRL_SEC_BEARING, i, WHIRL_BRG_TO, b->node, b->to, b->pos);
  return st ? st : check_bearing_tables(c, i);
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

/* Journal bearings: the rules of whirl_film_bearing_check
 * (src/physics/film_element.c, include/whirl/fluid_film.h) at the
 * offending key, so a model that validates can always be assembled. */
#define WHIRL_JB_NTHETA_MAX 4096 /* whirl_film_finite_grid's limits */
#define WHIRL_JB_NAXIAL_MAX 512
static whirl_status check_journal(const check *c, size_t i) {
  const whirl_journal_bearing *jb = &c->m->journal_bearings[i];
  const whirl_section S = WHIRL_SEC_JOURNAL;
  whirl_status st = check_to(c, S, i, WHIRL_JB_TO, jb->node, jb->to, jb->pos);
  if (st) return st;
  if (jb->model < WHIRL_JOURNAL_SHORT || jb->model > WHIRL_JOURNAL_SEED002_PRINTED)
    return fail(c, S, i, WHIRL_JB_MODEL, jb->pos, "model %d is not a journal bearing model (0 to 3)", jb->model);
  if (jb->cavitation < WHIRL_CAV_PI_FILM || jb->cavitation > WHIRL_CAV_REYNOLDS)
    return fail(c, S, i, WHIRL_JB_CAVITATION, jb->pos, "cavitation %d is not a film region (0 to 2)", jb->cavitation);
  if (!(jb->c < 0.5 * jb->D))
    return fail(c, S, i, WHIRL_JB_CLEARANCE, jb->pos,
                "clearance = %g m must be less than the journal radius diameter/2 = %g m (a radial clearance)",
                jb->c, 0.5 * jb->D);
  bool finite = jb->model == WHIRL_JOURNAL_FINITE;
  if (jb->cavitation == WHIRL_CAV_REYNOLDS && !finite)
    return fail(c, S, i, WHIRL_JB_CAVITATION, jb->pos,
                "cavitation 'reynolds' (Swift-Stieber film rupture) needs model 'finite'");
  if (!(jb->eps_max >= 0 && jb->eps_max < 1))
    return fail(c, S, i, WHIRL_JB_EPS_MAX, jb->pos,
                "eps_max = %g must be in (0, 1), or 0 for the default %g", jb->eps_max, 0.95);
  if (jb->n_theta < 0 || (jb->n_theta > 0 && (jb->n_theta < 8 || jb->n_theta % 2 || jb->n_theta > WHIRL_JB_NTHETA_MAX)))
    return fail(c, S, i, WHIRL_JB_N_THETA, jb->pos, "n_theta = %d must be 0 (from tol) or even in [8, %d]",
                jb->n_theta, WHIRL_JB_NTHETA_MAX);
  if (jb->n_axial < 0 || (jb->n_axial > 0 && (jb->n_axial < 2 || jb->n_axial % 2 || jb->n_axial > WHIRL_JB_NAXIAL_MAX)))
    return fail(c, S, i, WHIRL_JB_N_AXIAL, jb->pos, "n_axial = %d must be 0 (from tol) or even in [2, %d]",
                jb->n_axial, WHIRL_JB_NAXIAL_MAX);
  /* Below 1e-8 the grid search cannot resolve the Richardson estimate;
   * above 0.5 the "accuracy" is meaningless. */
  if (!(jb->tol == 0 || (jb->tol >= 1e-8 && jb->tol <= 0.5)))
    return fail(c, S, i, WHIRL_JB_TOL, jb->pos, "tol = %g must be 0 (default 1e-3) or in [1e-8, 0.5]", jb->tol);
  if (jb->feed_at_max_film != 0 && jb->feed_at_max_film != 1)
    return fail(c, S, i, WHIRL_JB_FEED, jb->pos, "feed_at_max_film = %d must be 0 or 1", jb->feed_at_max_film);
  if (jb->feed_at_max_film && !finite)
    return fail(c, S, i, WHIRL_JB_FEED, jb->pos, "feed_at_max_film (p = 0 on the line of maximum film) needs model 'finite'");
  return WHIRL_OK;
}

static whirl_status check_magctl(const check *c, size_t i) {
  const whirl_magnetic_control *mc = &c->m->magnetic_controls[i];
  whirl_status st = check_to(c, WHIRL_SEC_MAGCTL, i, WHIRL_MC_TO, mc->node, mc->to, mc->pos);
  if (st) return st;
  /* |z|^(n-1) must stay bounded at z = 0 (seed 000 eq. 28 uses n >= 1). */
  if (!(mc->n >= 1))
    return fail(c, WHIRL_SEC_MAGCTL, i, WHIRL_MC_N, mc->pos, "Bouc-Wen exponent n = %g must be >= 1", mc->n);
  return WHIRL_OK;
}

static whirl_status check_operating(const check *c) {
  const whirl_operating *op = &c->m->operating;
  if (op->speed_min > op->speed_max)
    return fail(c, WHIRL_SEC_OPERATING, 0, WHIRL_OP_SPEED_MIN, op->pos,
                "speed_min = %g rad/s must be <= speed_max = %g rad/s", op->speed_min, op->speed_max);
  return WHIRL_OK;
}

/* Rigid links: every slave a valid node other than its master, no node a
 * slave twice (in one link or two), and no chains (a slave that is itself
 * a master): each slave's DOFs are eliminated onto one master exactly
 * once.  O(nodes + slaves). */
static whirl_srcpos slave_at(const check *c, size_t flat, whirl_srcpos fallback) {
  if (c->map && c->map->slave_pos && flat < c->map->n_slave_pos && c->map->slave_pos[flat].line > 0)
    return c->map->slave_pos[flat];
  return fallback;
}

static whirl_status slave_fail(const check *c, size_t link, size_t flat, whirl_srcpos fallback, const char *fmt,
                               ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static whirl_status slave_fail(const check *c, size_t link, size_t flat, whirl_srcpos fallback, const char *fmt,
                               ...) {
  char msg[WHIRL_ERROR_MSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  whirl_srcpos at = slave_at(c, flat, fallback);
  return whirl_error_set(c->err, WHIRL_EINVAL, c->m->source ? c->m->source : "<memory>", at.line, at.col,
                         "rigid link #%zu: %s", link + 1, msg);
}

static whirl_status check_rigid_links(const check *c) {
  const whirl_model *m = c->m;
  if (m->n_rigid_links == 0) return WHIRL_OK;
  /* owner[k]: 1 + flat index of node k's slave entry, 0 when not a slave */
  size_t *owner = calloc(m->n_nodes, sizeof *owner);
  size_t *owner_link = calloc(m->n_nodes, sizeof *owner_link);
  whirl_status st = WHIRL_OK;
  if (!owner || !owner_link) {
    st = whirl_error_set(c->err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (rigid link check)");
    goto done;
  }
  size_t flat = 0;
  for (size_t i = 0; i < m->n_rigid_links && !st; i++) {
    const whirl_rigid_link *l = &m->rigid_links[i];
    if (l->n_slaves == 0 || !l->slaves) {
      st = fail(c, WHIRL_SEC_RIGID, i, WHIRL_RL_SLAVES, l->pos, "no slaves: list at least one node id");
      break;
    }
    for (size_t k = 0; k < l->n_slaves; k++, flat++) {
      size_t s = l->slaves[k];
      if (s >= m->n_nodes) {
        st = slave_fail(c, i, flat, l->pos, "slave node index %zu is out of range (the model has %zu nodes)", s,
                        m->n_nodes);
        break;
      }
      if (s == l->master) {
        st = slave_fail(c, i, flat, l->pos, "node %ld is the link's master and cannot also be its slave",
                        m->nodes[s].id);
        break;
      }
      if (owner[s]) {
        char where[64] = "";
        whirl_srcpos p = slave_at(c, owner[s] - 1, (whirl_srcpos){0, 0});
        if (p.line > 0) snprintf(where, sizeof where, " (first at line %d, column %d)", p.line, p.col);
        if (owner_link[s] == i)
          st = slave_fail(c, i, flat, l->pos, "node %ld is listed twice in slaves%s", m->nodes[s].id, where);
        else
          st = slave_fail(c, i, flat, l->pos, "node %ld is already a slave of rigid link #%zu%s: a node moves with one master",
                          m->nodes[s].id, owner_link[s] + 1, where);
        break;
      }
      owner[s] = flat + 1;
      owner_link[s] = i;
    }
  }
  for (size_t i = 0; i < m->n_rigid_links && !st; i++) {
    const whirl_rigid_link *l = &m->rigid_links[i];
    size_t s = l->master;
    if (s < m->n_nodes && owner[s]) {
      char where[64] = "";
      whirl_srcpos p = slave_at(c, owner[s] - 1, (whirl_srcpos){0, 0});
      if (p.line > 0) snprintf(where, sizeof where, " (at line %d, column %d)", p.line, p.col);
      st = fail(c, WHIRL_SEC_RIGID, i, WHIRL_RL_MASTER, l->pos,
                "master node %ld is a slave of rigid link #%zu%s; links cannot be chained: "
                "list this link's slaves in rigid link #%zu instead",
                m->nodes[s].id, owner_link[s] + 1, where, owner_link[s] + 1);
    }
  }
done:
  free(owner);
  free(owner_link);
  return st;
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

/* ---- analyses ------------------------------------------------------- */

/* Names of the analyses: [A-Za-z0-9_-]+ (they name output directories and
 * `whirl run --only` arguments, so no spaces, commas or slashes). */
static bool analysis_name_ok(const char *s) {
  if (!*s) return false;
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '_' || *s == '-')) return false;
  return true;
}

typedef struct analysis_key {
  const char *name;
  size_t index;
} analysis_key;

static int analysis_key_cmp(const void *pa, const void *pb) {
  const analysis_key *a = pa, *b = pb;
  int d = strcmp(a->name, b->name);
  return d ? d : (a->index > b->index) - (a->index < b->index);
}

static whirl_status analysis_fail(const check *c, whirl_srcpos at, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static whirl_status analysis_fail(const check *c, whirl_srcpos at, const char *fmt, ...) {
  char msg[WHIRL_ERROR_MSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return whirl_error_set(c->err, WHIRL_EINVAL, c->m->source ? c->m->source : "<memory>", at.line, at.col, "%s",
                         msg);
}

/* Each analysis: a known command, a well-formed name, option names given;
 * then the names unique (sorted, O(n log n)).  Whether the options are the
 * command's is the CLI's to say (it owns the option tables). */
static whirl_status check_analyses(const check *c) {
  const whirl_model *m = c->m;
  if (m->n_analyses == 0) return WHIRL_OK;
  if (m->n_analyses > WHIRL_ANALYSIS_MAX)
    return analysis_fail(c, m->analyses[WHIRL_ANALYSIS_MAX].pos, "more than %d analyses", WHIRL_ANALYSIS_MAX);
  size_t n_commands = 0;
  while (whirl_analysis_commands[n_commands]) n_commands++;
  for (size_t i = 0; i < m->n_analyses; i++) {
    const whirl_analysis *a = &m->analyses[i];
    size_t k = 0;
    while (k < n_commands && strcmp(a->command, whirl_analysis_commands[k]) != 0) k++;
    if (k == n_commands) {
      const char *near = whirl_closest_name(a->command, whirl_analysis_commands, n_commands);
      char hint[WHIRL_NAME_MAX + 32] = "";
      if (near) snprintf(hint, sizeof hint, " (did you mean '%s'?)", near);
      return analysis_fail(c, a->command_pos,
                           "analysis #%zu: unknown command '%.40s'%s; an analysis runs modal, static, campbell, "
                           "unbalance, transient, sweep, magnets, report or balance",
                           i + 1, a->command, hint);
    }
    if (!analysis_name_ok(a->name))
      return analysis_fail(c, a->name_pos,
                           "analysis #%zu: name '%.40s' may only hold letters, digits, '_' and '-'", i + 1, a->name);
    if (a->n_options > WHIRL_ANALYSIS_OPTIONS_MAX)
      return analysis_fail(c, a->options[WHIRL_ANALYSIS_OPTIONS_MAX].key_pos, "analysis '%s': more than %d options",
                           a->name, WHIRL_ANALYSIS_OPTIONS_MAX);
    for (size_t o = 0; o < a->n_options; o++) {
      const whirl_analysis_option *op = &a->options[o];
      if (!op->key || !op->key[0] || !op->value)
        return analysis_fail(c, op->key_pos, "analysis '%s': option #%zu has no name or no value", a->name, o + 1);
      for (size_t p = 0; p < o; p++)
        if (strcmp(a->options[p].key, op->key) == 0)
          return analysis_fail(c, op->key_pos, "analysis '%s': option '%.40s' given twice (first at line %d, column %d)",
                               a->name, op->key, a->options[p].key_pos.line, a->options[p].key_pos.col);
    }
  }
  analysis_key *keys = malloc(m->n_analyses * sizeof *keys);
  if (!keys) return whirl_error_set(c->err, WHIRL_ENOMEM, m->source, 0, 0, "out of memory checking the analyses");
  for (size_t i = 0; i < m->n_analyses; i++) keys[i] = (analysis_key){m->analyses[i].name, i};
  qsort(keys, m->n_analyses, sizeof *keys, analysis_key_cmp);
  /* The repeat reported is the earliest second occurrence in file order. */
  size_t worst = m->n_analyses, first = 0;
  for (size_t i = 1; i < m->n_analyses; i++)
    if (strcmp(keys[i].name, keys[i - 1].name) == 0 && keys[i].index < worst) {
      size_t j = i - 1;
      while (j > 0 && strcmp(keys[j - 1].name, keys[i].name) == 0) j--;
      worst = keys[i].index, first = keys[j].index;
    }
  free(keys);
  if (worst == m->n_analyses) return WHIRL_OK;
  const whirl_analysis *a = &m->analyses[worst], *f = &m->analyses[first];
  int defaulted = a->name_pos.line == a->pos.line && a->name_pos.col == a->pos.col && a->pos.line > 0;
  return analysis_fail(c, a->name_pos, "analysis #%zu: duplicate name '%s'%s (first used by analysis #%zu at line %d, column %d)",
                       worst + 1, a->name, defaulted ? " (the default name of this entry: give it a 'name')" : "",
                       first + 1, f->pos.line, f->pos.col);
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
      if (sec == WHIRL_SEC_JOURNAL && (st = check_journal(&c, i)) != WHIRL_OK) return st;
      if (sec == WHIRL_SEC_MAGCTL && (st = check_magctl(&c, i)) != WHIRL_OK) return st;
      if (sec == WHIRL_SEC_OPERATING && (st = check_operating(&c)) != WHIRL_OK) return st;
    }
    /* after every link's master reference was checked */
    if (sec == WHIRL_SEC_RIGID && (st = check_rigid_links(&c)) != WHIRL_OK) return st;
  }
  return check_analyses(&c);
}

whirl_status whirl_model_validate(const whirl_model *m, whirl_error *err) {
  whirl_error_clear(err);
  return whirl_model_check(m, NULL, err);
}
