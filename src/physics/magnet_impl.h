/* whirl: private interface of the magnet module (include/whirl/magnet.h).
 * Not installed.
 *
 * Everything reduces to pairs of uniformly charged planar faces with normal
 * z: face 1 (fixed body: stator, `fixed` cuboid) centred on the z axis at
 * height z1, face 2 (moving body) centred at (dx, dy) in its plane at height
 * z2, w = z2 - z1.  A pair function returns the pure geometric integrals
 *
 *     f  = ∫∫ (r2 - r1) / |r2 - r1|³ dS1 dS2                        [m²]
 *     df = ∂f/∂d  (d = translation of face 2)                          [m]
 *     m  = ( ∫ (x2 - dx) dfz, ∫ (y2 - dy) dfz,
 *            ∫ [(x2 - dx) dfy - (y2 - dy) dfx] )                      [m³]
 *
 * (dfz etc. the integrand of f at the point r2 of face 2).  The caller
 * multiplies by σ1 σ2 / (4π μ0) [N/m²] and turns the moments into a torque
 * about the body centre (whirl_magnet_accumulate).
 *
 * Coplanar faces (w = 0).  The axial force between two coplanar faces whose
 * projections overlap jumps by σ1 σ2 A_overlap / (2 μ0) between w -> 0- and
 * w -> 0+ (two charged sheets).  Physical bodies only meet that case when
 * they touch face to face, and then the limit from the side where they do
 * not interpenetrate is meant; superposed sheets (square ring = outer minus
 * inner cuboid) cancel the jump as long as every term uses the same
 * one-sided limit.  So w = 0 is evaluated as the limit w -> 0 with the sign
 * `wsign` (+1, -1, or 0 for the mean of both), which the caller sets from
 * the sign of the moving body's centre height over the fixed body's. */
#ifndef WHIRL_PHYSICS_MAGNET_IMPL_H
#define WHIRL_PHYSICS_MAGNET_IMPL_H

#include "whirl/error.h"
#include "whirl/magnet.h"

/* |z2 - z1| below this fraction of the geometry's size counts as coplanar:
 * rounding in face heights must not choose the side of the jump above. */
#define WHIRL_MAGNET_COPLANAR_REL 1e-12

/* Circular model: largest trapezoid node count per circle pair. */
#define WHIRL_MAGNET_MAX_ANGLE_NODES 65536

/* Adaptive Gauss-Kronrod (square-model torque): most subintervals. */
#define WHIRL_MAGNET_GK_MAX_INTERVALS 400

/* A charged annular face (circular: radii; square: half-sides). */
typedef struct whirl_magnet_face {
  double ro;    /* outer radius or outer half-side [m] */
  double ri;    /* inner radius or inner half-side [m] (0: solid face) */
  double z;     /* height of the face [m] */
  double sigma; /* surface charge density J·n [T] */
} whirl_magnet_face;

typedef struct whirl_magnet_pair_out {
  double f[3];   /* force integral on face 2 [m²] */
  double df[9];  /* ∂f_i/∂d_j, row-major [m] (filled with WHIRL_MAGNET_STIFFNESS) */
  double m[3];   /* moments about the face-2 centre [m³] (filled with WHIRL_MAGNET_TORQUE) */
  long n_kernel; /* kernel evaluations */
  int max_nodes; /* largest angle node count (circular model) */
} whirl_magnet_pair_out;

/* Interaction of face 1 (centred at the origin) and face 2 (centred at
 * (dx, dy)), w = z2 - z1 (already snapped to 0 when coplanar).  Sets *out. */
typedef whirl_status (*whirl_magnet_pair_fn)(const whirl_magnet_face *f1,
                                             const whirl_magnet_face *f2, double dx, double dy,
                                             double w, int wsign, unsigned what, double rel_tol,
                                             whirl_magnet_pair_out *out, whirl_error *err);

/* 1 when the open cross-sections (annuli) of ring 1 (at the origin) and
 * ring 2 (centred at (dx, dy)) intersect, with sizes as in whirl_magnet_face. */
typedef int (*whirl_magnet_overlap_fn)(double ro1, double ri1, double ro2, double ri2, double dx,
                                       double dy);

/* A row of the ring-model type table. */
struct whirl_magnet_ring_model {
  const char *name;
  double face_scale; /* face size (radius or half-side) per ring radius: 1 or sqrt(π)/2 */
  whirl_magnet_pair_fn pair;
  whirl_magnet_overlap_fn overlap;
};

/* The rows (defined in magnet_ring_circular.c and magnet_cuboid.c). */
extern const whirl_magnet_ring_model whirl_magnet_ring_circular_type;
extern const whirl_magnet_ring_model whirl_magnet_ring_square_type;

/* Rectangle-pair integrals (Akoun & Yonnet closed form, magnet_cuboid.c):
 * face 1 = [-h1x, h1x] x [-h1y, h1y], face 2 = [dx - h2x, dx + h2x] x
 * [dy - h2y, dy + h2y]; adds `scale` times the result to *acc. */
whirl_status whirl_magnet_rect_pair(double h1x, double h1y, double h2x, double h2y, double dx,
                                    double dy, double w, int wsign, unsigned what, double rel_tol,
                                    double scale, whirl_magnet_pair_out *acc, whirl_error *err);

/* ---- shared numerics (magnet_stack.c) ---------------------------------- */

/* 12-point Gauss-Legendre rule on [-1, 1]: nodes ±x[k], weights w[k]. */
extern const double whirl_magnet_gl12_x[6];
extern const double whirl_magnet_gl12_w[6];

/* Vector integrand y[0..n) = g(x). */
typedef void (*whirl_magnet_vec_fn)(double x, void *ctx, double *y);

/* ∫ g over [breaks[0], breaks[n_breaks-1]] (n <= 4 components) by globally
 * adaptive Gauss-Kronrod 7/15 (Piessens et al., QUADPACK, 1983, routine
 * QAG), started on the given breakpoints (where g may be singular; g is
 * never evaluated at a breakpoint).  Stops when the summed error estimate
 * is below rel_tol times ∫|g| summed over the components (plus a floor of
 * 1e3 eps), or below abs_tol (for integrals that vanish, e.g. the moments of
 * coaxial coplanar faces, whose ∫|g| is rounding noise).  WHIRL_ENOCONV
 * after WHIRL_MAGNET_GK_MAX_INTERVALS intervals. */
whirl_status whirl_magnet_gk_integrate(whirl_magnet_vec_fn g, void *ctx, int n,
                                       const double *breaks, int n_breaks, double rel_tol,
                                       double abs_tol, double *result, long *n_eval, whirl_error *err);

/* Adds the pair integrals times c = σ1 σ2 / (4π μ0) [N/m²] to *ev: force,
 * torque about the moving body's centre (`lever` = z2 minus its height [m])
 * and stiffness K = -c df, as requested by `what`. */
void whirl_magnet_accumulate(const whirl_magnet_pair_out *p, double c, double lever,
                             unsigned what, whirl_magnet_eval *ev);

/* One stack's charged faces (ring radii times `scale`), ascending in z, for
 * n rings of `ring` with the stack centre at height zc: coincident faces
 * (|dz| <= tol_z) merged, zero-charge faces dropped; returns the count.
 * bottoms[k] = bottom height of ring k.  faces has room for 2 n
 * (magnet_stack.c). */
int whirl_magnet_stack_faces(const whirl_magnet_ring *ring, double scale, int n, double spacing,
                             double Br, int alternating, double zc, double tol_z,
                             whirl_magnet_face *faces, double *bottoms);

/* Bulirsch's complete elliptic integral cel(kc, p, c, s) (magnet_tilt.c). */
double whirl_magnet_cel(double kc, double p, double c, double s);

/* sign(x) as -1, 0, +1. */
static inline int whirl_magnet_sign(double x) { return (x > 0) - (x < 0); }

#endif
