/* whirl: the validated rotor model (SI units throughout).
 *
 * A whirl_model is what a model file means, after parsing and validation:
 * node and element tables with references resolved to 0-based indexes, every
 * number in SI, and the source position of each entry so later stages can
 * point at the line that caused a problem.  Models are built by the YAML
 * parser (whirl_model_load / whirl_model_parse) or programmatically with the
 * whirl_model_add_* functions followed by whirl_model_validate.
 *
 * Coordinates: rotor axis z; lateral x, y; rotations θx, θy about x, y; spin
 * about +z (see docs/model-format.md). */
#ifndef WHIRL_MODEL_H
#define WHIRL_MODEL_H

#include <stddef.h>

#include "whirl/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WHIRL_FORMAT_VERSION 1 /* highest `whirl:` file format version understood */
#define WHIRL_NAME_MAX 64      /* longest material name, including the NUL */
#define WHIRL_GROUND (-1)      /* node index meaning "fixed ground" */

typedef struct whirl_srcpos {
  int line; /* 1-based line in the model file, 0 when built in code */
  int col;  /* 1-based column, 0 when built in code */
} whirl_srcpos;

typedef struct whirl_material {
  char name[WHIRL_NAME_MAX];
  double E;   /* Young's modulus [Pa] */
  double G;   /* shear modulus [Pa] (from nu as E / (2 (1 + nu)) when nu is given) */
  double rho; /* density [kg/m^3] */
  whirl_srcpos pos;
} whirl_material;

typedef struct whirl_node {
  long id;  /* user label from the file (any integer, unique) */
  double z; /* axial position [m] */
  whirl_srcpos pos;
} whirl_node;

/* Timoshenko rod between two nodes.  Diameters are given at both ends; a
 * uniform rod has od[0] == od[1] and id[0] == id[1].  A tapered rod is meshed
 * into `divisions` uniform elements, each with the section at its mid-length. */
typedef struct whirl_rod {
  size_t node[2];    /* node indexes (0-based into whirl_model.nodes), z[node[0]] < z[node[1]] */
  double od[2];      /* outer diameter at node[0] and node[1] [m] */
  double id[2];      /* inner diameter at node[0] and node[1] [m], 0 for solid */
  size_t material;   /* index into whirl_model.materials */
  int divisions;     /* number of equal elements the rod is meshed into, >= 1 */
  double added_mass; /* non-structural mass per length [kg/m] (translational only) */
  double shear_coef; /* Timoshenko shear coefficient kappa; 0 = from the section (Cowper 1966, hollow circle) */
  whirl_srcpos pos;
} whirl_rod;

/* Lumped rigid body at a node: hub, disk, magnet carrier. */
typedef struct whirl_mass {
  size_t node; /* node index */
  double m;    /* mass [kg] */
  double Jt;   /* transverse (diametral) moment of inertia about the node [kg m^2] */
  double Jp;   /* polar moment of inertia about z [kg m^2] */
  whirl_srcpos pos;
} whirl_mass;

/* Linear bearing / spring-damper.  Force on `node`: f = -K (q_node - q_to) -
 * C (q_node' - q_to'), with the reaction on `to` (or ground).  The lateral
 * blocks are K = [[kxx, kxy], [kyx, kyy]], C likewise.
 *
 * Speed-dependent coefficients (oil-film or seal data): with n_speeds >= 2
 * table speeds, each of the 8 lateral coefficients may be a table of
 * n_speeds values over those speeds (table[WHIRL_BRG_TABLE_KXX] ...), which
 * replaces its scalar (the scalar field is then ignored and 0 from the
 * reader).  Values between the speeds follow the monotone cubic
 * (include/whirl/interp.h); outside [speeds[0], speeds[n_speeds-1]] the end
 * values hold and the analyses say so (system.h). */
enum {
  WHIRL_BRG_TABLE_KXX = 0, WHIRL_BRG_TABLE_KXY, WHIRL_BRG_TABLE_KYX, WHIRL_BRG_TABLE_KYY,
  WHIRL_BRG_TABLE_CXX, WHIRL_BRG_TABLE_CXY, WHIRL_BRG_TABLE_CYX, WHIRL_BRG_TABLE_CYY,
  WHIRL_BRG_NTABLES
};
typedef struct whirl_bearing {
  size_t node; /* node index */
  long to;     /* second node index, or WHIRL_GROUND */
  double kxx, kxy, kyx, kyy; /* lateral stiffness [N/m] */
  double cxx, cxy, cyx, cyy; /* lateral damping [N s/m] */
  double kzz, czz;           /* axial stiffness [N/m] and damping [N s/m] */
  double ktt, ctt;           /* tilt stiffness [N m/rad] and damping [N m s/rad], on θx and θy */
  double ktor, ctor;         /* torsional stiffness [N m/rad] and damping [N m s/rad], on θz */
  size_t n_speeds;           /* table points, 0 = constant coefficients only, else >= 2 */
  double *speeds;            /* n_speeds spin speeds [rad/s], strictly increasing (owned by the model) */
  double *table[WHIRL_BRG_NTABLES]; /* per coefficient (kxx..cyy order): n_speeds values [N/m] or
                                       [N s/m] at speeds[], or NULL = the scalar (owned by the model) */
  whirl_srcpos pos;
} whirl_bearing;

/* Name of table k ("kxx" .. "cyy"). */
const char *whirl_bearing_table_name(int k);
/* Coefficient k of bearing b at spin speed `speed` [rad/s]: the table's
 * monotone cubic (end values held outside) or the scalar. */
double whirl_bearing_coef(const whirl_bearing *b, int k, double speed);

typedef struct whirl_unbalance {
  size_t node;  /* node index */
  double me;    /* unbalance magnitude, mass times eccentricity [kg m] */
  double phase; /* angular position at spin angle 0, from +x towards +y [rad] */
  whirl_srcpos pos;
} whirl_unbalance;

/* Static (constant) load at a node, in global axes. */
typedef struct whirl_load {
  size_t node;   /* node index */
  double f[3];   /* force fx, fy, fz [N] */
  double mom[3]; /* moment mx, my, mz [N m] */
  whirl_srcpos pos;
} whirl_load;

/* Passive permanent-magnet ring bearing: a stack of `rings` axially
 * magnetised rotor rings on `node` facing (usually nested inside) a stack of
 * as many stator rings on `to` or ground.  The forces come from the magnet
 * geometry (src/physics/magnet_*.c); modal and Campbell analyses linearise
 * the bearing at the static operating point, the transient uses the full
 * nonlinear force. */
enum { WHIRL_RING_CIRCULAR = 0, WHIRL_RING_SQUARE = 1 };
typedef struct whirl_magnet_bearing {
  size_t node;        /* rotor node carrying the rotor stack (stack centre at the node) */
  long to;            /* node carrying the stator stack, or WHIRL_GROUND */
  int rings;          /* rings per stack (rotor and stator alike), >= 1 */
  double rotor_od, rotor_id, rotor_h;    /* rotor ring outer/inner diameter and height [m] */
  double stator_od, stator_id, stator_h; /* stator ring outer/inner diameter and height [m] */
  double spacing;     /* axial gap between consecutive rings of a stack [m], 0 = touching */
  double Br;          /* remanence of every ring [T] */
  int alternating;    /* 0: all rings magnetised alike ("same"); 1: ring k along (-1)^k z */
  double offset;      /* rotor-stack centre above the stator-stack centre at zero displacement [m] */
  int ring_model;     /* WHIRL_RING_CIRCULAR (face-charge quadrature) or WHIRL_RING_SQUARE (equal-volume cuboids) */
  double tol;         /* relative accuracy of the circular ring model, 0 = library default */
  whirl_srcpos pos;
} whirl_magnet_bearing;

/* Plain journal bearing (oil film) between a journal node and its housing or
 * sleeve node (or ground); the forces come from src/physics/film_*.c
 * (include/whirl/fluid_film.h, docs/fluid-film.md).  Element DOFs: x, y of
 * both sides; the journal spins with the rotor speed. */
enum {
  WHIRL_JOURNAL_SHORT = 0,           /* Ocvirk short bearing, closed form */
  WHIRL_JOURNAL_LONG = 1,            /* Sommerfeld long bearing (Gümbel π-film), closed form */
  WHIRL_JOURNAL_FINITE = 2,          /* Reynolds equation by finite differences */
  WHIRL_JOURNAL_SEED002_PRINTED = 3  /* the long-bearing Cartesian forces exactly as printed in seed
                                        002's eqs. 15-16 and 19 (known to be inconsistent; a labelled
                                        variant for reproducing the paper, never the default) */
};
enum { WHIRL_CAV_PI_FILM = 0, WHIRL_CAV_POSITIVE_PRESSURE = 1, WHIRL_CAV_REYNOLDS = 2 };
typedef struct whirl_journal_bearing {
  size_t node;        /* journal node index */
  long to;            /* housing / sleeve node index, or WHIRL_GROUND */
  int model;          /* WHIRL_JOURNAL_* (file key `model`: short | long | finite | seed002_printed) */
  double D;           /* journal diameter [m] (file key `diameter`) */
  double L;           /* bearing length [m] (`length`) */
  double c;           /* radial clearance [m] (`clearance`) */
  double mu;          /* dynamic viscosity [Pa s] (`viscosity`) */
  int cavitation;     /* WHIRL_CAV_* (`cavitation`: pi_film | positive_pressure | reynolds), default pi_film */
  double eps_max;     /* event threshold on the eccentricity ratio, 0 < eps_max < 1; 0 = 0.95 */
  int n_theta;        /* finite model: circumferential intervals (even >= 8), 0 = from tol */
  int n_axial;        /* finite model: axial intervals over L/2 (even >= 2), 0 = from tol */
  double tol;         /* finite model: relative force accuracy of the grid, 0 = 1e-3 */
  int feed_at_max_film; /* finite model: 1 = p = 0 on the line of maximum film (Raimondi & Boyd 360°) */
  whirl_srcpos pos;
} whirl_journal_bearing;

/* Rigid link (LUPOS "rigid body"): every slave node moves with the master
 * node as one rigid body, u_s = u_m + θ_m × (0, 0, z_s - z_m), θ_s = θ_m.
 * A rigid rotor is its mass (a `masses` entry at the master, usually the
 * centre of gravity) plus links to its journal nodes.  Slave DOFs are not
 * solver unknowns; elements at slave nodes act on the master. */
typedef struct whirl_rigid_link {
  size_t master;    /* master node index */
  size_t n_slaves;  /* >= 1 */
  size_t *slaves;   /* slave node indexes (owned by the model) */
  whirl_srcpos pos;
} whirl_rigid_link;

/* Active magnetic bearing as a PD controller about a set point, with an
 * optional Bouc-Wen hysteretic part (the magnetic material's memory, seed
 * 000 eq. 28).  Per lateral axis (u = x or y relative to `to`/ground):
 *     f_u = -kd u' - eta kp (u - u0) - (1 - eta) z_u
 *     z_u' = kz u' - beta |u'| |z_u|^(n-1) z_u - sigma u' |z_u|^n
 * eta = 1 (default) is the pure PD bearing with no states; eta < 1 adds the
 * two states z_x, z_y [N].  Units: kp, kz [N/m], kd [N s/m], beta, sigma
 * [1/(m N^(n-1))], n >= 1 [-]. */
typedef struct whirl_magnetic_control {
  size_t node;   /* rotor node index */
  long to;       /* stator node index, or WHIRL_GROUND */
  double kp;     /* stiffness-like (proportional) gain [N/m] */
  double kd;     /* damping-like (derivative) gain [N s/m] */
  double x0, y0; /* set point: the equilibrium the controller holds [m] */
  double eta;    /* weight of the elastic part, 0 <= eta <= 1; default 1 (no hysteresis) */
  double kz;     /* Bouc-Wen initial slope [N/m] */
  double beta;   /* Bouc-Wen shape parameter */
  double sigma;  /* Bouc-Wen shape parameter */
  double n;      /* Bouc-Wen exponent, >= 1 (default 1) */
  whirl_srcpos pos;
} whirl_magnetic_control;

/* Harmonic load at a node, in global axes: f(t) = amp sin(freq t + phase)
 * (added to the static loads in the transient; the unbalance response
 * ignores it). */
typedef struct whirl_harmonic_load {
  size_t node;   /* node index */
  double f[3];   /* force amplitudes fx, fy, fz [N] */
  double mom[3]; /* moment amplitudes mx, my, mz [N m] */
  double freq;   /* angular frequency [rad/s], > 0 */
  double phase;  /* [rad] */
  whirl_srcpos pos;
} whirl_harmonic_load;

/* Prescribed motion of the ground (foundation, floor), top-level
 * `base_motion`: u_d(t) = amp[d] sin(freq t + phase[d]) per direction d of
 * (x, y, z, θx, θy, θz).  It drives every linear bearing and one-node
 * nonlinear element to ground (include/whirl/transient.h). */
typedef struct whirl_base_motion {
  int present;      /* 0 when the file has no base_motion */
  double amp[6];    /* amplitudes [m, rad] (file keys x, y, z, tx, ty, tz) */
  double phase[6];  /* phases [rad] (phase_x, ..., phase_tz) */
  double freq;      /* angular frequency [rad/s], > 0 */
  whirl_srcpos pos;
} whirl_base_motion;

/* Operating conditions, top-level `operating`: the default spin speed of
 * analyses that need one (transient, static at speed) and the operating
 * speed range of the API 684 separation-margin checks. */
typedef struct whirl_operating {
  int present;        /* 0 when the file has no operating section */
  double speed;       /* nominal spin speed [rad/s] (0 = not given) */
  double speed_min;   /* operating range [rad/s]; both 0 = not given */
  double speed_max;
  whirl_srcpos pos;
} whirl_operating;

/* One entry of the top-level `analyses:` list: a whirl subcommand run on
 * this model by `whirl run`, with its command-line options written as a
 * mapping (docs/model-format.md).  The reader keeps option names and values
 * as text; the CLI checks the names against the command's own option table
 * and builds the command line from them, so an analysis means exactly what
 * the equivalent command line means. */
#define WHIRL_ANALYSIS_MAX 1024        /* analyses per model */
#define WHIRL_ANALYSIS_OPTIONS_MAX 64  /* options per analysis (no command has half as many) */
typedef struct whirl_analysis_option {
  char *key;   /* option name without the leading "--" (owned by the model) */
  char *value; /* command-line text: the scalar as written, a list joined with ','; for a flag
                  "true" or "false" (owned by the model) */
  int flag;    /* 1: written as a boolean (true = give the flag, false = leave it out) */
  whirl_srcpos key_pos, value_pos;
} whirl_analysis_option;
typedef struct whirl_analysis {
  char name[WHIRL_NAME_MAX];    /* unique, [A-Za-z0-9_-]+; default "<command>-<k>" (k 1-based) */
  char command[WHIRL_NAME_MAX]; /* one of whirl_analysis_commands[] */
  size_t n_options;
  whirl_analysis_option *options; /* in file order (owned by the model) */
  whirl_srcpos pos, name_pos, command_pos; /* entry, `name` value (entry when defaulted), `command` value */
} whirl_analysis;

/* The subcommands an analysis may name (those that take a MODEL), NULL-terminated. */
extern const char *const whirl_analysis_commands[];

typedef struct whirl_model {
  char *source;         /* file name for messages ("<memory>" when built in code) */
  int version;          /* `whirl:` format version */
  char *title;          /* may be NULL */
  double gravity[3];    /* gravitational acceleration [m/s^2], default 0 */
  whirl_srcpos gravity_pos;

  size_t n_materials;
  whirl_material *materials;
  size_t n_nodes;
  whirl_node *nodes;    /* in file order */
  size_t n_rods;
  whirl_rod *rods;
  size_t n_masses;
  whirl_mass *masses;
  size_t n_bearings;
  whirl_bearing *bearings;
  size_t n_unbalances;
  whirl_unbalance *unbalances;
  size_t n_loads;
  whirl_load *loads;
  size_t n_magnet_bearings;
  whirl_magnet_bearing *magnet_bearings;
  size_t n_journal_bearings;
  whirl_journal_bearing *journal_bearings;
  size_t n_rigid_links;
  whirl_rigid_link *rigid_links;      /* each owns its slaves[] */
  size_t n_magnetic_controls;
  whirl_magnetic_control *magnetic_controls;
  size_t n_harmonic_loads;
  whirl_harmonic_load *harmonic_loads;
  whirl_base_motion base_motion;
  whirl_operating operating;
  size_t n_analyses;
  whirl_analysis *analyses;           /* each owns its options[] and their strings */
} whirl_model;

/* Read and validate a model file.  On failure *out is NULL and err carries
 * file:line:col.  Files larger than WHIRL_MODEL_MAX_BYTES are refused. */
#define WHIRL_MODEL_MAX_BYTES (16u * 1024u * 1024u)
whirl_status whirl_model_load(const char *path, whirl_model **out, whirl_error *err);

/* Same from a buffer; `name` is used in messages. */
whirl_status whirl_model_parse(const char *text, size_t len, const char *name, whirl_model **out,
                               whirl_error *err);

/* Programmatic construction: an empty model (version 1, no gravity), then
 * whirl_model_add_*; each copies its argument and returns its index through
 * `index` (may be NULL).  Call whirl_model_validate before assembling. */
whirl_model *whirl_model_new(const char *source);
whirl_status whirl_model_add_material(whirl_model *m, const whirl_material *mat, size_t *index);
whirl_status whirl_model_add_node(whirl_model *m, const whirl_node *node, size_t *index);
whirl_status whirl_model_add_rod(whirl_model *m, const whirl_rod *rod, size_t *index);
whirl_status whirl_model_add_mass(whirl_model *m, const whirl_mass *mass, size_t *index);
/* Copies b->speeds and b->table[] (the caller keeps its arrays). */
whirl_status whirl_model_add_bearing(whirl_model *m, const whirl_bearing *b, size_t *index);
whirl_status whirl_model_add_unbalance(whirl_model *m, const whirl_unbalance *u, size_t *index);
whirl_status whirl_model_add_load(whirl_model *m, const whirl_load *load, size_t *index);
whirl_status whirl_model_add_magnet_bearing(whirl_model *m, const whirl_magnet_bearing *mb, size_t *index);
whirl_status whirl_model_add_journal_bearing(whirl_model *m, const whirl_journal_bearing *jb, size_t *index);
/* Copies link->slaves[] (the caller keeps its array). */
whirl_status whirl_model_add_rigid_link(whirl_model *m, const whirl_rigid_link *link, size_t *index);
whirl_status whirl_model_add_magnetic_control(whirl_model *m, const whirl_magnetic_control *mc, size_t *index);
whirl_status whirl_model_add_harmonic_load(whirl_model *m, const whirl_harmonic_load *h, size_t *index);

/* Parameter access by the path of its key in the model file, for sweeps and
 * command-line overrides: "journal_bearings[0].viscosity",
 * "harmonic_loads[1].fy", "base_motion.y", "masses[2].m",
 * "operating.speed", "gravity[1]", "bearings[0].kxx[3]" (entry 3 of a
 * speed table; "bearings[0].speeds[1]" a table speed; a tabulated
 * coefficient without an index is refused).  Values are SI (the file's numbers
 * after unit conversion).  Only numeric keys; the entry must exist.
 * WHIRL_EINVAL with a message naming the path (and a suggestion) otherwise.
 * Call whirl_model_validate after setting. */
whirl_status whirl_model_set_number(whirl_model *m, const char *path, double value, whirl_error *err);
whirl_status whirl_model_get_number(const whirl_model *m, const char *path, double *value, whirl_error *err);

/* Append a copy of `a` (its options and their strings are copied). */
whirl_status whirl_model_add_analysis(whirl_model *m, const whirl_analysis *a, size_t *index);

/* The name in names[0..n) closest to `word` within 2 edits (letter case
 * ignored), or NULL: the "did you mean" of the reader, for the CLI's checks. */
const char *whirl_closest_name(const char *word, const char *const *names, size_t n);

/* Deep copy (for a sweep's per-thread models); NULL when out of memory. */
whirl_model *whirl_model_copy(const whirl_model *m);

/* Semantic checks shared by the parser and programmatic models: finite and
 * in-range numbers, valid indexes, unique node ids, nonzero element lengths,
 * id < od.  Reports the first problem with its source position. */
whirl_status whirl_model_validate(const whirl_model *m, whirl_error *err);

/* Index of the node with user label `id`, or -1.  A linear scan, for a few
 * lookups (CLI probes); bulk resolution (the parser) uses a sorted table. */
long whirl_model_find_node(const whirl_model *m, long id);

void whirl_model_free(whirl_model *m);

#ifdef __cplusplus
}
#endif
#endif
