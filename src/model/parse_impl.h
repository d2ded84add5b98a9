/* whirl: internals shared by the model reader (parse.c) and the semantic
 * checks (validate.c).  Not installed, not part of the public API.
 *
 * The public structs carry one source position per entry.  To point an error
 * at the offending token rather than at the start of its entry, the reader
 * also records a position per field ("slot") of every entry in a
 * whirl_srcmap; validate.c uses it when present and falls back to the entry
 * position otherwise (programmatic models have no map). */
#ifndef WHIRL_MODEL_PARSE_IMPL_H
#define WHIRL_MODEL_PARSE_IMPL_H

#include <stddef.h>

#include "whirl/model.h"

/* The tables of a model, in the order the reader processes them. */
typedef enum whirl_section {
  WHIRL_SEC_TOP, /* the model itself: one "entry" */
  WHIRL_SEC_MATERIAL,
  WHIRL_SEC_NODE,
  WHIRL_SEC_ROD,
  WHIRL_SEC_MASS,
  WHIRL_SEC_BEARING,
  WHIRL_SEC_UNBALANCE,
  WHIRL_SEC_LOAD,
  WHIRL_SEC_MAGNET,
  WHIRL_SEC_JOURNAL,   /* journal_bearings */
  WHIRL_SEC_RIGID,     /* rigid_links */
  WHIRL_SEC_MAGCTL,    /* magnetic_controls */
  WHIRL_SEC_HARMONIC,  /* harmonic_loads */
  WHIRL_SEC_BASE,      /* base_motion: a mapping, one entry when present */
  WHIRL_SEC_OPERATING, /* operating: a mapping, one entry when present */
  WHIRL_SEC_COUNT
} whirl_section;

/* Field slots per section.  A list-valued field has one slot per element
 * (rod nodes and diameters: one per end; gravity: one per component). */
enum { WHIRL_TOP_VERSION, WHIRL_TOP_GX, WHIRL_TOP_GY, WHIRL_TOP_GZ, WHIRL_TOP_NSLOTS };
enum { WHIRL_MAT_NAME, WHIRL_MAT_E, WHIRL_MAT_NU, WHIRL_MAT_G, WHIRL_MAT_RHO, WHIRL_MAT_NSLOTS };
enum { WHIRL_NODE_ID, WHIRL_NODE_Z, WHIRL_NODE_NSLOTS };
enum {
  WHIRL_ROD_NODE0,
  WHIRL_ROD_NODE1,
  WHIRL_ROD_OD0,
  WHIRL_ROD_OD1,
  WHIRL_ROD_ID0,
  WHIRL_ROD_ID1,
  WHIRL_ROD_MATERIAL,
  WHIRL_ROD_DIVISIONS,
  WHIRL_ROD_ADDED_MASS,
  WHIRL_ROD_SHEAR_COEF,
  WHIRL_ROD_NSLOTS
};
enum { WHIRL_MASS_NODE, WHIRL_MASS_M, WHIRL_MASS_JT, WHIRL_MASS_JP, WHIRL_MASS_NSLOTS };
enum {
  WHIRL_BRG_NODE,
  WHIRL_BRG_TO,
  WHIRL_BRG_KXX,
  WHIRL_BRG_KXY,
  WHIRL_BRG_KYX,
  WHIRL_BRG_KYY,
  WHIRL_BRG_CXX,
  WHIRL_BRG_CXY,
  WHIRL_BRG_CYX,
  WHIRL_BRG_CYY,
  WHIRL_BRG_KZZ,
  WHIRL_BRG_CZZ,
  WHIRL_BRG_KTT,
  WHIRL_BRG_CTT,
  WHIRL_BRG_KTOR,
  WHIRL_BRG_CTOR,
  WHIRL_BRG_SPEEDS, /* the `speeds` list of a speed-dependent bearing (a table's slot is its key's) */
  WHIRL_BRG_NSLOTS
};
enum { WHIRL_UNB_NODE, WHIRL_UNB_ME, WHIRL_UNB_PHASE, WHIRL_UNB_NSLOTS };
enum {
  WHIRL_LOAD_NODE,
  WHIRL_LOAD_FX,
  WHIRL_LOAD_FY,
  WHIRL_LOAD_FZ,
  WHIRL_LOAD_MX,
  WHIRL_LOAD_MY,
  WHIRL_LOAD_MZ,
  WHIRL_LOAD_NSLOTS
};
enum {
  WHIRL_MAG_NODE,
  WHIRL_MAG_TO,
  WHIRL_MAG_RINGS,
  WHIRL_MAG_ROTOR_OD,
  WHIRL_MAG_ROTOR_ID,
  WHIRL_MAG_ROTOR_H,
  WHIRL_MAG_STATOR_OD,
  WHIRL_MAG_STATOR_ID,
  WHIRL_MAG_STATOR_H,
  WHIRL_MAG_SPACING,
  WHIRL_MAG_BR,
  WHIRL_MAG_MAGNETISATION,
  WHIRL_MAG_OFFSET,
  WHIRL_MAG_RING_MODEL,
  WHIRL_MAG_TOL,
  WHIRL_MAG_NSLOTS
};

enum {
  WHIRL_JB_NODE,
  WHIRL_JB_TO,
  WHIRL_JB_MODEL,
  WHIRL_JB_DIAMETER,
  WHIRL_JB_LENGTH,
  WHIRL_JB_CLEARANCE,
  WHIRL_JB_VISCOSITY,
  WHIRL_JB_CAVITATION,
  WHIRL_JB_EPS_MAX,
  WHIRL_JB_N_THETA,
  WHIRL_JB_N_AXIAL,
  WHIRL_JB_TOL,
  WHIRL_JB_FEED,
  WHIRL_JB_NSLOTS
};
/* A rigid link's slaves are a list of any length: WHIRL_RL_SLAVES is the
 * list itself; each slave's position is in whirl_srcmap.slave_pos. */
enum { WHIRL_RL_MASTER, WHIRL_RL_SLAVES, WHIRL_RL_NSLOTS };
enum {
  WHIRL_MC_NODE,
  WHIRL_MC_TO,
  WHIRL_MC_KP,
  WHIRL_MC_KD,
  WHIRL_MC_X0,
  WHIRL_MC_Y0,
  WHIRL_MC_ETA,
  WHIRL_MC_KZ,
  WHIRL_MC_BETA,
  WHIRL_MC_SIGMA,
  WHIRL_MC_N,
  WHIRL_MC_NSLOTS
};
enum {
  WHIRL_HL_NODE,
  WHIRL_HL_FX,
  WHIRL_HL_FY,
  WHIRL_HL_FZ,
  WHIRL_HL_MX,
  WHIRL_HL_MY,
  WHIRL_HL_MZ,
  WHIRL_HL_FREQ,
  WHIRL_HL_PHASE,
  WHIRL_HL_NSLOTS
};
/* Amplitude of direction d at WHIRL_BASE_AMP + d, its phase at
 * WHIRL_BASE_PHASE + d (d = x, y, z, θx, θy, θz). */
enum { WHIRL_BASE_AMP = 0, WHIRL_BASE_PHASE = 6, WHIRL_BASE_FREQ = 12, WHIRL_BASE_NSLOTS };
enum { WHIRL_OP_SPEED, WHIRL_OP_SPEED_MIN, WHIRL_OP_SPEED_MAX, WHIRL_OP_NSLOTS };

/* Number of slots of each section (indexed by whirl_section). */
extern const int whirl_section_nslots[WHIRL_SEC_COUNT];

/* Per-field source positions: entry i of section s, slot k is
 * pos[s][i * whirl_section_nslots[s] + k]; line 0 means "not recorded". */
typedef struct whirl_srcmap {
  whirl_srcpos *pos[WHIRL_SEC_COUNT];
  size_t n_entries[WHIRL_SEC_COUNT];
  /* Positions of the rigid links' slaves, all links' lists concatenated in
   * link order (link i's start at the sum of n_slaves of links 0..i-1). */
  whirl_srcpos *slave_pos;
  size_t n_slave_pos;
} whirl_srcmap;

/* Position of a field, or `fallback` when the map (which may be NULL) has
 * none recorded. */
whirl_srcpos whirl_srcmap_get(const whirl_srcmap *map, whirl_section sec, size_t entry, int slot,
                              whirl_srcpos fallback);

/* Base address, count and element size of a section's array in the model
 * (the top level is the model itself, one entry; a mapping section such as
 * base_motion is one entry when present, none otherwise). */
const char *whirl_section_entries(const whirl_model *m, whirl_section sec, size_t *n, size_t *size);

/* whirl_model_validate with field positions from `map` (may be NULL). */
whirl_status whirl_model_check(const whirl_model *m, const whirl_srcmap *map, whirl_error *err);

/* The `whirl:` format version check, one place for reader and validator. */
whirl_status whirl_check_version(const whirl_model *m, long version, whirl_srcpos pos,
                                 whirl_error *err);

/* Node lookup by user id in O(log n): a table of (id, index) sorted by id.
 * Building it reports duplicate ids (the first repeated entry in file order,
 * at its id field) as WHIRL_EINVAL.  *out is NULL when there are no nodes;
 * free it with free(). */
typedef struct whirl_node_key {
  long id;
  size_t index;
} whirl_node_key;
whirl_status whirl_node_table(const whirl_model *m, const whirl_srcmap *map, whirl_node_key **out,
                              whirl_error *err);
long whirl_node_table_find(const whirl_node_key *table, size_t n, long id);

/* The same for material names (pointers into m->materials; the table is
 * valid while the model's material array is not reallocated). */
typedef struct whirl_material_key {
  const char *name;
  size_t index;
} whirl_material_key;
whirl_status whirl_material_table(const whirl_model *m, const whirl_srcmap *map,
                                  whirl_material_key **out, whirl_error *err);
long whirl_material_table_find(const whirl_material_key *table, size_t n, const char *name);

#endif
