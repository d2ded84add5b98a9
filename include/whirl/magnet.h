/* whirl: forces, torques and stiffnesses of permanent magnets (issue 4).
 *
 * Model.  Rigid magnets, uniformly magnetised along ±z with magnetisation
 * J = Br [T] (μ0 M), relative permeability 1.  A magnet is equivalent to two
 * charged faces, surface charge σ = J·n [T] (+J on the face the
 * magnetisation points out of, -J on the other); for μ_r = 1 this is exact.
 * The force on face 2 from face 1 is
 *
 *     F = σ1 σ2 / (4π μ0) ∫∫ (r2 - r1) / |r2 - r1|³ dS1 dS2     [N]
 *
 * and force, torque and stiffness of two magnets are sums over their face
 * pairs.  Total force and torque on a body in an external field are the same
 * in the charge and the Amperian-current pictures, so the torque is the
 * moment of the face forces.
 *
 * Conventions.
 *   - Force and torque act on the "moving" body (the rotor stack, the
 *     `moving` cuboid); the torque is about that body's centre.
 *   - Stiffness K[3 i + j] = -∂F_i/∂u_j [N/m], u the translation of the
 *     moving body: positive = restoring.  K is symmetric (conservative
 *     forces) and, for two bodies in free space, trace K = 0 (Earnshaw).
 *     The seed-001 thesis prints +dF/du: its "axial stiffness 1.54e4" is
 *     K_zz = -1.54e4 here, its "radial -7707" is K_xx = +7707.
 *   - Stacks: the rotor-stack centre is `offset` [m] above the stator-stack
 *     centre.  The thesis places the stator "1 mm below the rotor", i.e.
 *     offset = +1e-3; its work-area charts use the stator position
 *     s = -offset.
 *
 * Ring models (GSL-style type table, chosen per stack):
 *   whirl_magnet_ring_circular: annular faces, interaction reduced exactly to
 *     double contour integrals over the face boundaries (2-D potential
 *     theory), evaluated by the periodic trapezoidal rule in the rotor-circle
 *     angle and sinh-mapped Gauss-Legendre panels in the stator-circle angle.
 *     Node counts follow the analytic-strip distance of the nearest
 *     singularity, so the error stays below rel_tol (default 1e-10) at any
 *     eccentricity short of contact.  Measured (tests/unit/test_magnet_ring.c):
 *     force and torque agree with an independent 4-D quadrature and with a
 *     Hankel-transform integral to < 1e-12 relative, stiffness with
 *     differences of the force to 1e-8 (the differences' own error), and
 *     refining to rel_tol = 1e-14 changes results by < 1e-13, at the seed
 *     geometry up to 1 µm from radial contact.  Cost: ~0.1-0.4 ms per 4+4
 *     stack evaluation (validation/seed001/magnets.md), growing as rings
 *     approach contact.  Magnets touching face to face (coplanar faces whose
 *     edges meet) are refused with WHIRL_EINVAL.
 *   whirl_magnet_ring_square: the seed thesis's method.  Each ring becomes a
 *     square "prismatic ring" of equal volume and height (sides
 *     sqrt(π)/2 · diameter, whirl_magnet_square_equivalent), i.e. an outer
 *     cuboid minus an inner cuboid; forces and stiffnesses are closed form
 *     (Akoun & Yonnet, IEEE Trans. Magn. 20(5) 1984 1962-1964, and its
 *     derivatives), torques a 1-D adaptive quadrature of closed-form strip
 *     forces.  Square rings are displaced along x (flat sides facing).
 *
 * Supported motion: rotor translation (dx, dy, dz) in whirl_magnet_stack_eval
 * (the face pairs stay parallel; the torque at zero tilt is exact).  A
 * tilted rotor stack (circular model only) is whirl_magnet_stack_eval_tilted
 * (magnet_tilt.c: the stator field in closed form, Derby & Olbert 2010,
 * integrated over the tilted rotor faces), and whirl_magnet_stack_stiffness5
 * gives the rigid 5 x 5 stiffness in (x, y, z, θx, θy) with the tilt
 * stiffness and the translation-tilt coupling. */
#ifndef WHIRL_MAGNET_H
#define WHIRL_MAGNET_H

#include "whirl/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Vacuum permeability 4π·1e-7 [H/m] (the exact pre-2019 SI value, used by
 * the seed thesis; the CODATA 2018 value differs by 5.5e-10 relative). */
#define WHIRL_MAGNET_MU0 (4e-7 * 3.14159265358979323846)

/* Default relative accuracy of the circular ring model. */
#define WHIRL_MAGNET_DEFAULT_TOL 1e-10

/* What an evaluation computes (bit mask); the force is always computed. */
#define WHIRL_MAGNET_FORCE 0u
#define WHIRL_MAGNET_TORQUE 1u
#define WHIRL_MAGNET_STIFFNESS 2u

/* Results of one evaluation.  Fields not requested are set to 0. */
typedef struct whirl_magnet_eval {
  double f[3];       /* force on the moving body [N] */
  double torque[3];  /* torque on the moving body about its centre [N m] */
  double K[9];       /* stiffness K[3 i + j] = -∂F_i/∂u_j [N/m], row-major */
  long n_face_pairs; /* charged-face pairs evaluated (after merging coincident faces) */
  long n_kernel;     /* kernel evaluations (closed-form corner terms or quadrature nodes) */
  int max_nodes;     /* circular model: largest trapezoid node count in the rotor-circle angle */
} whirl_magnet_eval;

/* ---- cuboids (Akoun & Yonnet 1984) ------------------------------------- */

/* A cuboid magnet with edges along x, y, z, magnetised along z. */
typedef struct whirl_magnet_cuboid {
  double size[3];   /* edge lengths along x, y, z [m] (2a, 2b, 2c in Akoun & Yonnet) */
  double centre[3]; /* centre position [m] */
  double J;         /* magnetisation along +z [T] (Br; negative = along -z) */
} whirl_magnet_cuboid;

/* Force, torque (about moving->centre) and stiffness on `moving` from
 * `fixed`.  what: WHIRL_MAGNET_TORQUE | WHIRL_MAGNET_STIFFNESS or 0.
 * Closed form except the torque (adaptive Gauss-Kronrod, 1e-12 relative).
 * The cuboids may overlap: the result is then that of the superposed
 * magnetisations (a square ring is an outer minus an inner cuboid), which is
 * also what touching magnets give.  Where edges of coplanar faces meet along
 * a line (touching side by side) the stiffness is infinite (log
 * singularity) and is returned as computed from the regularised corner
 * terms. */
whirl_status whirl_magnet_cuboid_eval(const whirl_magnet_cuboid *fixed,
                                      const whirl_magnet_cuboid *moving, unsigned what,
                                      whirl_magnet_eval *out, whirl_error *err);

/* ---- rings and stacks ---------------------------------------------------- */

/* An axially magnetised ring (id = 0: a cylinder). */
typedef struct whirl_magnet_ring {
  double od; /* outer diameter [m] */
  double id; /* inner diameter [m], 0 <= id < od */
  double h;  /* height along z [m] */
} whirl_magnet_ring;

/* A ring model (row of the type table; opaque). */
typedef struct whirl_magnet_ring_model whirl_magnet_ring_model;

extern const whirl_magnet_ring_model *const whirl_magnet_ring_circular;
extern const whirl_magnet_ring_model *const whirl_magnet_ring_square;
/* All models, NULL-terminated: {circular, square, NULL}. */
extern const whirl_magnet_ring_model *const whirl_magnet_ring_models[];

/* "circular" or "square".  Never NULL. */
const char *whirl_magnet_ring_model_name(const whirl_magnet_ring_model *model);
/* Look a model up by name; WHIRL_EINVAL (listing the names) if unknown. */
whirl_status whirl_magnet_ring_model_find(const char *name, const whirl_magnet_ring_model **model,
                                          whirl_error *err);

/* Outer and inner side [m] of the square ring with the same volume and
 * height: side = sqrt(π)/2 · diameter (equal face area).  Seed 001: stator
 * 37/32 mm -> 32.8/28.4 mm, rotor 29.5/24.5 mm -> 26.1/21.7 mm. */
whirl_status whirl_magnet_square_equivalent(const whirl_magnet_ring *ring, double *side_outer,
                                            double *side_inner, whirl_error *err);

/* A magnetic bearing: a stack of n_rings rotor rings nested in (or facing) a
 * stack of n_rings stator rings, both coaxial with z at zero displacement.
 * Ring k = 0 is the bottom ring of each stack; ring k of both stacks is
 * magnetised J_k = Br (same direction) or (-1)^k Br (alternating). */
typedef struct whirl_magnet_stack_spec {
  whirl_magnet_ring rotor, stator;
  int n_rings;       /* rings per stack, 1..WHIRL_MAGNET_MAX_RINGS */
  double spacing;    /* axial gap between consecutive rings of a stack [m] (0 = touching) */
  double Br;         /* remanence of all rings [T] */
  int alternating;   /* 0: all magnetised +z; 1: ring k along (-1)^k z */
  double offset;     /* rotor-stack centre above stator-stack centre [m] (seed: 1e-3) */
  const whirl_magnet_ring_model *model; /* NULL = whirl_magnet_ring_circular */
  double rel_tol;    /* circular model (and square-model torque) accuracy in [1e-14, 1e-2]; 0 = default */
} whirl_magnet_stack_spec;

#define WHIRL_MAGNET_MAX_RINGS 1000

/* Force, torque and/or stiffness on the rotor stack displaced by
 * disp = (dx, dy, dz) [m] from its nominal position.  WHIRL_EINVAL for bad
 * geometry or intersecting rotor and stator rings; WHIRL_ENOCONV when the
 * circular model would need more than 65536 angle nodes (rings within
 * ~1e-5 of their size from contact). */
whirl_status whirl_magnet_stack_eval(const whirl_magnet_stack_spec *spec, const double disp[3],
                                     unsigned what, whirl_magnet_eval *out, whirl_error *err);

/* Shorthands: f [N] (and torque [N m] when non-NULL); K [N/m]. */
whirl_status whirl_magnet_stack_force(const whirl_magnet_stack_spec *spec, const double disp[3],
                                      double f[3], double torque[3], whirl_error *err);
whirl_status whirl_magnet_stack_stiffness(const whirl_magnet_stack_spec *spec,
                                          const double disp[3], double K[9], whirl_error *err);

/* ---- tilt (magnet_tilt.c) ------------------------------------------------ */

/* Force [N] and torque about the rotor-stack centre [N m] on the rotor stack
 * displaced by disp [m] and then tilted about its centre by the rotation
 * vector (tilt[0], tilt[1], 0) [rad] (rotation by |θ| about the axis
 * (θx, θy, 0)/|θ|; |θ| < 0.5).  Circular ring model only (WHIRL_EINVAL for
 * the square model); accuracy ~spec->rel_tol (at zero tilt it agrees with
 * whirl_magnet_stack_eval to 1e-9, tests/unit/test_magnet_tilt.c).  Cost:
 * ~10-50 ms per seed stack (face quadrature, not contour integrals).
 * WHIRL_EINVAL when a tilted ring could touch the stator. */
whirl_status whirl_magnet_stack_eval_tilted(const whirl_magnet_stack_spec *spec, const double disp[3],
                                            const double tilt[2], double f[3], double torque[3],
                                            whirl_error *err);

/* Rigid stiffness of the rotor stack at displacement disp and zero tilt in
 * q = (x, y, z, θx, θy): K[5 i + j] = -∂Q_i/∂q_j [N/m, N/rad, N m/m, N m/rad],
 * Q = (Fx, Fy, Fz, Tx, Ty), positive = restoring.  The translation block is
 * the analytic K of whirl_magnet_stack_eval; the torque rows' translation
 * columns are differences of its torque (any ring model); the tilt columns
 * are differences of whirl_magnet_stack_eval_tilted (circular model; NAN
 * for the square model).  Both coupling blocks are computed, so the symmetry
 * K[5 i + 3 + j] = K[5 (3 + j) + i] of a conservative force is a check of
 * two independent methods.  Differences: 4-point Richardson with steps 1 %
 * of the radial gap (and that over the lever for the tilt). */
whirl_status whirl_magnet_stack_stiffness5(const whirl_magnet_stack_spec *spec, const double disp[3],
                                           double K[25], whirl_error *err);

/* ---- work areas (magnet_work.c) ------------------------------------------ */

/* One range of rotor-stack offsets (the spec's `offset`) where the rotor is
 * lifted (Fz > 0), axially unstable (K_zz < 0) and radially stable
 * (K_rr > 0), at zero displacement.  The thesis's stator position is
 * -offset. */
typedef struct whirl_magnet_work_range {
  double lo, hi;            /* offset limits [m] (bisected to 1e-8 m; a scan end when open there) */
  double peak_offset;       /* where the lift is largest in the range [m] (on the scan grid or a limit) */
  double peak_fz;           /* that lift [N] */
  double best_offset;       /* best point [m] (see whirl_magnet_work_areas); NAN when none */
  double best_fz, best_krr, best_kzz; /* at the best point [N], [N/m], [N/m] */
} whirl_magnet_work_range;

/* Work areas of `spec` for offsets in [lo, hi] [m], scanned in steps of
 * `step` [m] (at most 1e6 steps); limits bisected to 1e-8 m.  Best point of
 * a range: load <= 0: the offset maximising Fz · K_rr (lift and radial
 * centring together); load > 0 [N]: the offset where Fz = load with the
 * largest K_rr, NAN if the range never carries it.  Writes up to max ranges
 * in ascending offset, the total found in *n. */
whirl_status whirl_magnet_work_areas(const whirl_magnet_stack_spec *spec, double lo, double hi, double step,
                                     double load, whirl_magnet_work_range *ranges, int max, int *n,
                                     whirl_error *err);

#ifdef __cplusplus
}
#endif
#endif
