/* whirl: finite-element matrices and the linear-element interface (private).
 *
 * Sign conventions (shared by every element; summarised in system.h):
 *   - DOFs per node (x, y, z, θx, θy, θz), rotations right-handed about +x,
 *     +y, +z.  For small rotations of the section of a rotor along +z this
 *     gives dx/dz = θy and dy/dz = -θx (Euler-Bernoulli limit; with shear
 *     deformation θ is the rotation of the section, not the slope).
 *   - Bending in the x-z plane uses the textbook beam variables (w, φ) =
 *     (x, θy); in the y-z plane (w, φ) = (y, -θx).
 *   - Gyroscopic matrix G multiplies Ω q' in M q'' + (C + Ω G) q' + K q = f.
 *     From the kinetic energy of a spinning axisymmetric body, T ⊃ Ω Jp θx' θy
 *     (spin about +z, rotations θx then θy), Lagrange's equations give
 *         Jt θx'' + Ω Jp θy' = Mx,   Jt θy'' - Ω Jp θx' = My,
 *     i.e. G = Jp [[0, 1], [-1, 0]] on (θx, θy): skew-symmetric, and the
 *     forward-whirl frequency of a disk on a tilt spring rises with Ω.
 *
 * Element matrices are dense, column-major: a[i + n j] is row i, column j. */
#ifndef WHIRL_FE_IMPL_H
#define WHIRL_FE_IMPL_H

#include <stddef.h>

#include "whirl/error.h"
#include "whirl/model.h"
#include "whirl/sparse.h"
#include "whirl/nonlinear.h"
#include "whirl/system.h"

#define WHIRL_FE_NODE_NDOF WHIRL_DOF_PER_NODE    /* 6 */
#define WHIRL_FE_ROD_NDOF (2 * WHIRL_DOF_PER_NODE) /* 12: two nodes */

/* Cross-section of a circular (solid or hollow) shaft. */
typedef struct whirl_fe_section {
  double A;     /* area [m^2] */
  double Idiam; /* diametral second moment of area, about x or y [m^4] */
  double Ip;    /* polar second moment of area, = 2 Idiam, also the torsion constant [m^4] */
  double kappa; /* Timoshenko shear coefficient [-] */
} whirl_fe_section;

/* A uniform Timoshenko element. */
typedef struct whirl_fe_beam {
  double L;          /* length [m] */
  double E;          /* Young's modulus [Pa] */
  double G;          /* shear modulus [Pa] */
  double rho;        /* density [kg/m^3] */
  double added_mass; /* non-structural mass per length [kg/m], translational only */
  whirl_fe_section s;
} whirl_fe_beam;

/* Cowper (1966) shear coefficient of a hollow circular section,
 *   κ = 6 (1 + ν)(1 + m²)² / ((7 + 6ν)(1 + m²)² + (20 + 12ν) m²),  m = id/od.
 * G. R. Cowper, "The shear coefficient in Timoshenko's beam theory",
 * J. Appl. Mech. 33 (1966) 335-340, table 1. */
double whirl_fe_cowper_kappa(double id_over_od, double nu);

/* Section of a circular tube of outer diameter od and inner diameter id [m].
 * kappa > 0 is used as given; kappa == 0 takes Cowper's value with
 * ν = E / (2 G) - 1. */
whirl_status whirl_fe_section_circular(double od, double id, double E, double G, double kappa,
                                       whirl_fe_section *s);

/* Shear deformation parameter Φ = 12 E I / (κ G A L²) [-]. */
double whirl_fe_beam_phi(const whirl_fe_beam *b);

/* 12 x 12 matrices of a 2-node Timoshenko rotor element (DOFs node 0 then
 * node 1, each (x, y, z, θx, θy, θz)): consistent mass (translational with
 * added mass, rotary, axial, torsional), gyroscopic and stiffness (bending
 * with shear, axial bar, torsion).  Any output may be NULL.
 * Nelson, "A finite rotating shaft element using Timoshenko beam theory",
 * J. Mech. Design 102 (1980) 793-803; Friswell, Penny, Garvey & Lees,
 * "Dynamics of Rotating Machines" (CUP 2010), ch. 5. */
void whirl_fe_timoshenko(const whirl_fe_beam *b, double M[144], double G[144], double K[144]);

/* 6 x 6 matrices of a rigid body at a node: m on x, y, z; Jt on θx, θy; Jp
 * on θz; G = Jp [[0, 1], [-1, 0]] on (θx, θy).  Any output may be NULL. */
void whirl_fe_lumped_mass(const whirl_mass *mass, double M[36], double G[36]);

/* 6 x 6 stiffness and damping of a bearing between a node and ground: K and C
 * with the lateral 2 x 2 blocks acting on (x, y) as in f = -K q - C q'.
 * Between two nodes the element matrix is [[B, -B], [-B, B]].  The constant
 * part only: a coefficient given as a table over speed is 0 here (assembly
 * adds it through the speed-dependent entries, speed_dep.c). */
void whirl_fe_bearing(const whirl_bearing *b, double K[36], double C[36]);
/* The same with the tables evaluated at spin speed `speed` [rad/s]. */
void whirl_fe_bearing_at(const whirl_bearing *b, double speed, double K[36], double C[36]);

/* ---- speed-dependent entries (speed_dep.c, system.h) ---------------------
 * whirl_fe_speed_mark: before DOF elimination, mark the full DOFs the
 * tabulated coefficients act on (after the rigid-link reduction).
 * whirl_fe_speed_build: after compaction (K, C hold the constant parts),
 * record the terms and their positions (adding explicit zeros to the
 * pattern where needed) and put K, C at `speed`.
 * whirl_fe_speed_base: copies of sys->K, sys->C with the constant parts
 * only (the speed terms removed exactly).
 * whirl_fe_speed_clone: give `to` (whose K, C hold constant parts on the same
 * live DOFs, e.g. base + nonlinear linearisation) from's tables and terms,
 * bound to to's pattern, at from->speed. */
struct whirl_speed_dep;
void whirl_fe_speed_mark(const whirl_model *md, const whirl_system *sys, unsigned char *used);
whirl_status whirl_fe_speed_build(const whirl_model *md, whirl_system *sys, double speed);
whirl_status whirl_fe_speed_base(const whirl_system *sys, whirl_csc *K, whirl_csc *C);
whirl_status whirl_fe_speed_clone(const whirl_system *from, whirl_system *to);
void whirl_fe_speed_dep_free(struct whirl_speed_dep *d);
/* Full DOFs and coefficients full DOF f stands for after the rigid-link
 * constraint: itself, or its master DOFs (assemble.c). */
size_t whirl_fe_full_terms(const whirl_system *sys, size_t f, size_t idx[2], double c[2]);

/* ---- linear-element interface ------------------------------------------
 * Assembly walks whirl_fe_linear_kinds[]: each row counts the instances of
 * one element kind in the model and adds the matrices of instance i as
 * triplets in the full (6 per node) numbering.  A new kind (linearised magnet
 * bearing, rigid link) is one more row. */

typedef struct whirl_fe_mesh {
  const whirl_model *model;
  const size_t *rod_first_node; /* per rod: FE index of its first interior node (FE nodes are
                                   the model's nodes, then the rods' interior nodes in rod order) */
} whirl_fe_mesh;

typedef struct whirl_fe_target {
  whirl_triplets *M; /* mass [kg, kg m^2] */
  whirl_triplets *C; /* damping [N s/m, N m s/rad] */
  whirl_triplets *G; /* gyroscopic [kg m^2] (multiplies Ω q') */
  whirl_triplets *K; /* stiffness [N/m, N m/rad] */
} whirl_fe_target;

typedef struct whirl_fe_linear_kind {
  const char *name; /* model table name, for messages: "rods", "masses", ... */
  size_t (*count)(const whirl_model *model);
  /* Add instance i.  Errors carry the instance's source position. */
  whirl_status (*add)(const whirl_fe_mesh *mesh, size_t i, whirl_fe_target *t, whirl_error *err);
} whirl_fe_linear_kind;

extern const whirl_fe_linear_kind whirl_fe_linear_kinds[];
extern const size_t whirl_fe_n_linear_kinds;

/* Nonlinear element kinds: each row counts its model entries and builds one
 * whirl_nl_element (type row, owned parameters, FE nodes, DOF mask) from
 * entry i.  Assembly keeps the masked DOFs live and hands the elements to the
 * system; the elements add nothing to M, C, G, K. */
typedef struct whirl_fe_nl_kind {
  const char *name;
  size_t (*count)(const whirl_model *model);
  whirl_status (*make)(const whirl_fe_mesh *mesh, size_t i, whirl_nl_element *e, whirl_error *err);
} whirl_fe_nl_kind;

extern const whirl_fe_nl_kind whirl_fe_nl_kinds[];
extern const size_t whirl_fe_n_nl_kinds;

/* The rows of whirl_fe_nl_kinds (magnet_bearing.c). */
size_t whirl_fe_magnet_count(const whirl_model *model);
whirl_status whirl_fe_magnet_make(const whirl_fe_mesh *mesh, size_t i, whirl_nl_element *e, whirl_error *err);
/* journal_bearing.c: oil films; magnetic_control.c: PD / Bouc-Wen magnetic controls. */
size_t whirl_fe_journal_count(const whirl_model *model);
whirl_status whirl_fe_journal_make(const whirl_fe_mesh *mesh, size_t i, whirl_nl_element *e, whirl_error *err);
size_t whirl_fe_magnetic_control_count(const whirl_model *model);
whirl_status whirl_fe_magnetic_control_make(const whirl_fe_mesh *mesh, size_t i, whirl_nl_element *e,
                                            whirl_error *err);
struct whirl_film_bearing;
/* The film bearing of a model entry (R = D/2, codes mapped); WHIRL_EINVAL for an unknown code. */
whirl_status whirl_fe_journal_bearing(const whirl_journal_bearing *jb, struct whirl_film_bearing *b);

/* The rows of whirl_fe_linear_kinds (timoshenko.c, mass.c, bearing.c). */
size_t whirl_fe_rod_count(const whirl_model *model);
whirl_status whirl_fe_rod_add(const whirl_fe_mesh *mesh, size_t i, whirl_fe_target *t, whirl_error *err);
size_t whirl_fe_mass_count(const whirl_model *model);
whirl_status whirl_fe_mass_add(const whirl_fe_mesh *mesh, size_t i, whirl_fe_target *t, whirl_error *err);
size_t whirl_fe_bearing_count(const whirl_model *model);
whirl_status whirl_fe_bearing_add(const whirl_fe_mesh *mesh, size_t i, whirl_fe_target *t,
                                  whirl_error *err);

/* Element k (0 <= k < divisions) of rod i: the uniform beam it is built from
 * (section at the element's mid-length) and its FE nodes, node[0] at the
 * smaller z.  The one place that turns a rod into elements: used by
 * whirl_fe_rod_add and by the recovery of element end forces
 * (src/solve/internal_loads.c).  Errors carry the rod's source position. */
whirl_status whirl_fe_rod_element(const whirl_fe_mesh *mesh, size_t i, int k, whirl_fe_beam *b,
                                  size_t node[2], whirl_error *err);

/* Meshing of the rods (assemble.c): per rod the FE index of its first
 * interior node, the FE node count and the element count. */
whirl_status whirl_fe_mesh_rods(const whirl_model *md, size_t *rod_first_node, size_t *n_nodes,
                                size_t *n_elements, whirl_error *err);

/* Add the dense n x n column-major block a at the full DOFs dof[0..n-1]. */
whirl_status whirl_fe_add_block(whirl_triplets *t, const size_t *dof, size_t n, const double *a);

#endif
