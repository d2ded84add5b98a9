/* whirl: private interface between the modal front end (modal.c) and its
 * back ends.  Not installed.
 *
 *   modal_op.c         shared pieces of the shift-invert back ends: the shift
 *                      rule, the velocity scale, rigid-mode deflation
 *   modal_rigid.c      rigid-body null space of K from connectivity
 *   modal_dense.c      general problem, dense: explicit OP, LAPACK dgeev
 *   modal_arpack.c     general problem, sparse: ARPACK dnaupd, UMFPACK
 *   modal_symmetric.c  D = 0: K φ = ω² M φ, dense LAPACK dsygvd or sparse
 *                      ARPACK dsaupd with CHOLMOD
 *
 * Problem.  (λ² M + λ D + K) u = 0 with D = C + Ω G, solved in first-order
 * (companion) form z = [u; λ u]:
 *
 *     A z = λ B z,   A = [[0, I], [-K, -D]],   B = [[I, 0], [0, M]].
 *
 * Row 1 is the identity λ u = λ u; row 2 is -K u - D (λ u) = λ M (λ u).  A
 * singular M (massless DOF) makes B singular: those directions give infinite
 * eigenvalues, which every back end discards.
 *
 * Shift-invert (modal_dense.c, modal_arpack.c).  Both iterate on, or form,
 * OP = (A - σ B)⁻¹ B for a real shift σ: A z = λ B z  <=>  OP z = ν z with
 * ν = 1 / (λ - σ), so λ = σ + 1/ν and infinite λ are ν = 0.  Applying OP to
 * w = [w1; w2] means solving (A - σ B) [x; v] = [a; b] = B w = [w1; M w2]:
 *
 *     row 1:  v - σ x = a                      =>  v = a + σ x
 *     row 2:  -K x - D v - σ M v = b
 *             -K x - (D + σ M)(a + σ x) = b    =>  P(σ) x = -b - (D + σ M) a
 *
 * with P(σ) = K + σ D + σ² M (n x n, factorised once).  So
 *
 *     x = -P(σ)⁻¹ (M (w2 + σ w1) + D w1),   v = w1 + σ x.
 *
 * The back ends work in z' = [u; v / γ] (velocity scale γ [rad/s], see
 * modal_op.c), i.e. on OP' = T OP T⁻¹ with T = diag(I, I/γ): w2 above is
 * replaced by γ w2' and v' = v / γ.  A diagonal similarity changes no
 * eigenvalue, only how well the two halves of the Krylov vectors balance.
 *
 * For D = 0 the same P(σ) = K + σ² M = K - (-σ²) M is the shifted matrix of
 * the symmetric problem K φ = ω² M φ at the shift -σ², so all back ends
 * share one shift rule (whirl_modal_shift).
 *
 * Rigid modes.  λ = 0 is an eigenvalue exactly when K is singular; its
 * eigenvectors are null(K).  For a rotor these are the rigid-body motions of
 * unsupported directions, known from connectivity (modal_rigid.c).  Left in
 * the operator they spoil the accuracy of everything else: P(σ) has singular
 * values ~σ² m along them, every solve returns a rigid component (ω/σ)²
 * times larger than the flexible part, and the LU's backward error eps ‖P‖
 * on that large vector becomes an error eps (ω_scale/σ)² (measured 1e-5 on a
 * free-free beam) in the flexible modes.  The back ends therefore deflate
 * the λ = 0 invariant subspace with its spectral projector Π (modal_op.c):
 * OP is applied to (I - Π) w and the result projected again, so no solve ever
 * sees a rigid right-hand side; the rigid modes are reported from the known
 * null space (λ = 0 exactly).
 *
 * Scaling.  The front end hands the back ends the problem in scaled DOFs
 * u = S ũ, S = diag(s) (s_i = 1/sqrt(M_ii), i.e. unit modal mass per DOF;
 * massless DOFs by their stiffness, see modal.c): M̃ = S M S, D̃ = S D S,
 * K̃ = S K S.  A congruence changes no eigenvalue; it makes the results
 * independent of the units of the DOFs (metres against radians) and the
 * norms below meaningful.  ω_scale = sqrt(‖K̃‖₁ / ‖M̃‖₁) (fallbacks in
 * modal.c) is the frequency unit of the problem (Fan, Lin & Van Dooren,
 * "Normwise scaling of second order polynomial matrices", SIAM J. Matrix
 * Anal. Appl. 26 (2004) 252-256): a mode is RIGID when |λ| < WHIRL_MODAL_RIGID_REL
 * ω_scale.  Eigenvectors stay in scaled DOFs until the front end writes the
 * shapes.
 *
 * Gyroscopic sign convention (shared with src/fe, see fe_impl.h).  A disk of
 * polar inertia Jp spinning at Ω about +z, tilted by small right-handed
 * rotations θx, θy, has its axis along n = (θy, -θx, 1) (R_x(θ) e_z =
 * (0, -sin θ, cos θ), R_y(θ) e_z = (sin θ, 0, cos θ)).  Its angular momentum is
 * H = Jt (θx', θy', 0) + Jp Ω n, so the moment balance dH/dt = -kθ θ gives
 *
 *     Jt θx'' + Jp Ω θy' + kθ θx = 0,
 *     Jt θy'' - Jp Ω θx' + kθ θy = 0,
 *
 * i.e. G = Jp [[0, 1], [-1, 0]] on (θx, θy) (the same form as the disk
 * gyroscopic matrix of Friswell et al., "Dynamics of Rotating Machines", CUP
 * 2010).  Substituting θx = Re(e^{iωt}), θy = Re(-i e^{iωt}) (a counter-
 * clockwise, i.e. forward, precession, see below) gives
 * Jt ω² - Jp Ω ω - kθ = 0: the forward root ω = [Jp Ω + sqrt(Jp²Ω² + 4 Jt kθ)]
 * / (2 Jt) rises with Ω (gyroscopic stiffening), the backward one falls.  The
 * unit test test_modal.c checks exactly this.
 *
 * Whirl sense.  A node moving as x = Re(X e^{iωt}), y = Re(Y e^{iωt}) with
 * ω = Im λ > 0 sweeps the mean angular rate <x y' - y x'> = (ω/2) Im(X conj Y)
 * = -(ω/2) Im(conj(X) Y).  X = 1, Y = -i gives x = cos ωt, y = sin ωt:
 * counter-clockwise seen from +z, the sense of the spin, i.e. FORWARD, and
 * Im(conj X Y) = -1.  Hence forward <=> Im(conj(X) Y) < 0.  The axis tip of a
 * tilted section is at (θy, -θx), whose rate θy(-θx)' - (-θx) θy' = θx θy' -
 * θy θx' has the same form, so (Θx, Θy) orbits use the same test. */
#ifndef WHIRL_SOLVE_MODAL_IMPL_H
#define WHIRL_SOLVE_MODAL_IMPL_H

#include <complex.h>
#include <stddef.h>

#include "whirl/error.h"
#include "whirl/modal.h"
#include "whirl/sparse.h"
#include "whirl/system.h"

/* |λ| < WHIRL_MODAL_RIGID_REL ω_scale: rigid-body mode (λ reported as 0).  The
 * double zero of an undamped free direction is a 2x2 Jordan block, which any
 * backward-stable eigensolver only resolves to ~sqrt(eps) ω_scale ≈ 1.5e-8
 * ω_scale; 1e-6 leaves a factor ~70 above that noise.  Only used for rigid
 * motions that modal_rigid.c did not find (and so could not deflate). */
#define WHIRL_MODAL_RIGID_REL 1e-6

/* Rigid-cluster eigenvectors are merged into one mode per independent motion:
 * singular values of the unit eigenvectors' real and imaginary parts below
 * this fraction of the largest are taken as the same motion.  The two
 * eigenvectors of a perturbed Jordan block agree to O(sqrt(eps)) (dense) or
 * O(sqrt(tol)) = 1e-6 (ARPACK); distinct rigid motions are O(1) apart. */
#define WHIRL_MODAL_RIGID_RANK_TOL 1e-3

/* A direction r (unit 2-norm, scaled DOFs) is in the null space of K̃ when
 * ‖K̃ r‖ and ‖K̃ᵀ r‖ are below this fraction of the largest column 2-norm of
 * K̃ in its connected component: the criterion of the static solve
 * (src/solve/static.c, "a support softer than 1e-12 of the stiffness it is
 * attached to counts as none"), and ω² < 1e-12 ω_scale² is the rigid
 * threshold above.  The same fraction decides D̃ r = 0. */
#define WHIRL_MODAL_NULL_TOL 1e-12

/* Backward error above which a Ritz pair is rejected as spurious:
 * η = ‖(λ²M + λD + K) u‖ / ((|λ|²‖M‖ + |λ|‖D‖ + ‖K‖) ‖u‖) (Tisseur, "Backward
 * error and condition of polynomial eigenvalue problems", Linear Algebra Appl.
 * 309 (2000) 339-361, Thm 1, with unit weights on the 1-norms), evaluated on
 * the scaled matrices. */
#define WHIRL_MODAL_RESIDUAL_MAX 1e-8

/* Everything the back ends need, built once by the front end. */
typedef struct whirl_modal_problem {
  const whirl_system *sys;
  size_t n;           /* live DOFs */
  double speed;       /* Ω [rad/s] */
  double *dof_scale;  /* n: s_i, physical u_i = s_i ũ_i (owned) */
  whirl_csc M, D, K;  /* S M S, S (C + Ω G) S, S K S (owned) */
  double norm_M;      /* 1-norms (max column sums) of the scaled matrices */
  double norm_D;
  double norm_K;
  double omega_scale; /* frequency unit [rad/s], > 0 */
  int symmetric;      /* D = 0 and M, K symmetric to rounding: K φ = ω² M φ applies */
  size_t n_massless;  /* DOFs whose column of M is zero */
  size_t n_rigid;     /* null(K) found from connectivity: columns of rigid */
  size_t n_null;      /* dimension of null(K̃) found from connectivity (>= n_rigid: the basis
                         is dropped, n_rigid = 0, when a rigid motion has no mass); the
                         numerical rigid cluster (whirl_modal_collapse_rigid) never has more
                         independent motions than n_null minus the exact zeros pushed */
  double *rigid;      /* n x n_rigid, scaled DOFs, M̃-orthonormal (owned) */
} whirl_modal_problem;

/* Candidate eigenpairs: one per conjugate pair (Im λ > 0) or real eigenvalue,
 * finite only.  u is column-major n x cap, scaled DOFs. */
typedef struct whirl_modal_eigs {
  size_t n;          /* rows of u (live DOFs) */
  size_t count, cap;
  double complex *lambda;
  double complex *u;
} whirl_modal_eigs;

whirl_status whirl_modal_eigs_init(whirl_modal_eigs *e, size_t n, size_t cap);
/* Append (λ, u[0..n)) or, with u_im != NULL, (λ, u_re + i u_im); grows.  sign
 * multiplies u_im (-1 to store the conjugate vector). */
whirl_status whirl_modal_eigs_push(whirl_modal_eigs *e, double complex lambda, const double *u_re,
                                   const double *u_im, double sign, size_t stride);
void whirl_modal_eigs_free(whirl_modal_eigs *e);
/* Append the deflated rigid modes (λ = 0, u = column of p->rigid). */
whirl_status whirl_modal_eigs_push_rigid(const whirl_modal_problem *p, whirl_modal_eigs *e);

/* Replace all eigenpairs with |λ| < WHIRL_MODAL_RIGID_REL ω_scale by one pair
 * (λ = 0, real unit u) per independent rigid motion (see
 * WHIRL_MODAL_RIGID_RANK_TOL).  Idempotent; a cluster made only of exact
 * zeros (the deflated null space) is left as it is.  Only when K has rigid
 * motions that were not deflated (p->n_null above the exact zeros in e): a
 * small |λ| alone proves nothing, because ω_scale is set by the stiffest,
 * lightest DOFs (a light shaft on soft bearings: ω_scale ~ 1e9 rad/s against
 * bearing modes at 57 rad/s, tests/unit/test_modal_supported.c), and a supported rotor has no rigid mode
 * whatever the spread of its spectrum.  At most that many motions are
 * collapsed.  Back ends call it after
 * whirl_modal_eigs_push_rigid, which merges rigid motions that modal_rigid.c
 * did not find with the deflated ones. */
whirl_status whirl_modal_collapse_rigid(const whirl_modal_problem *p, whirl_modal_eigs *e);

/* Backward error η of (λ, u) (see WHIRL_MODAL_RESIDUAL_MAX); |λ| is floored
 * at the rigid threshold so that exact rigid modes of a K = 0 system are not
 * judged against a vanishing scale.  work: 6 n doubles. */
double whirl_modal_backward_error(const whirl_modal_problem *p, double complex lambda,
                                  const double complex *u, double *work);

/* ---- shared by the shift-invert back ends (modal_op.c) ----------------- */

/* Shift of attempt k = 0, 1, ...: the user's shift (k = 0 only) or the
 * automatic rule of modal_op.c.  Returns 0 when there is no attempt k. */
int whirl_modal_shift(const whirl_modal_problem *p, double user_shift, int k, double *sigma);

/* Velocity scale γ [rad/s] of z' = [u; v/γ] (modal_op.c): the Rayleigh
 * quotient of u (scaled DOFs, may be NULL), else ω_scale.  work: n doubles. */
double whirl_modal_velocity_scale(const whirl_modal_problem *p, const double *u, double *work);

/* Oblique projector Π = V Yᵀ (Yᵀ V = I) onto the λ = 0 invariant subspace,
 * along the other eigenvectors.  rows = 2n (companion form, in z') or n
 * (symmetric form, M̃-orthogonal). */
typedef struct whirl_modal_deflation {
  size_t rows, q;
  double *V, *Y; /* rows x q, column-major */
  double *work;  /* q */
} whirl_modal_deflation;

/* Companion form with velocity scale γ.  q = 0 (nothing to deflate) when
 * there is no rigid motion or the damping acts on it in a way the projector
 * does not cover; *deflated then says whether p->rigid was deflated. */
whirl_status whirl_modal_deflation_companion(const whirl_modal_problem *p, double gamma,
                                             whirl_modal_deflation *d, int *deflated);
/* Symmetric form: Π = R Rᵀ M̃. */
whirl_status whirl_modal_deflation_symmetric(const whirl_modal_problem *p,
                                             whirl_modal_deflation *d);
/* z <- (I - Π) z for ncol columns of leading dimension ld. */
void whirl_modal_deflate(const whirl_modal_deflation *d, double *z, size_t ld, size_t ncol);
void whirl_modal_deflation_free(whirl_modal_deflation *d);

/* ARPACK keeps its reverse-communication state in Fortran SAVE variables and
 * common blocks, so at most one ARPACK run may be in progress per process;
 * every back end that calls ARPACK holds this lock for the whole run. */
void whirl_modal_arpack_lock(void);
void whirl_modal_arpack_unlock(void);
/* r[0..n) pseudo-random in (-1, 1) from a fixed seed, so that runs repeat:
 * the raw start vector of both ARPACK back ends (modal_arpack.c). */
void whirl_modal_arpack_random(double *r, size_t n);

/* ---- rigid-body null space (modal_rigid.c) ----------------------------- */

/* Canonical rigid motion k (0..2 translations x, y, z; 3, 4 tilts θx, θy in
 * radians; 5 rotation θz) at a DOF of type d (WHIRL_DOF_X..) on the axis at
 * distance dz [m] from the pivot: dx/dz = θy, dy/dz = -θx (fe_impl.h).  Used
 * by the rigid-mode detection and by the static solve's free-direction check
 * (src/solve/static.c). */
double whirl_rigid_motion_value(int k, int d, double dz);
/* Fill p->rigid / p->n_rigid from the connected components of K̃. */
whirl_status whirl_modal_rigid_find(whirl_modal_problem *p);

/* ---- back ends ----------------------------------------------------------- */

/* A back end fills `out` with candidate pairs including the rigid modes (λ =
 * 0), at least the n_modes smallest |λ| (all finite ones when n_modes = 0,
 * dense only).  WHIRL_EUNSUPPORTED from the symmetric back ends means "not
 * applicable to this problem" (M not positive definite, K - σ M not positive
 * definite): the front end then uses the general one. */
typedef whirl_status (*whirl_modal_backend)(const whirl_modal_problem *p, size_t n_modes,
                                            double shift, whirl_modal_eigs *out,
                                            whirl_modal_stats *stats, whirl_error *err);

whirl_status whirl_modal_dense_eigs(const whirl_modal_problem *p, size_t n_modes, double shift,
                                    whirl_modal_eigs *out, whirl_modal_stats *stats,
                                    whirl_error *err);
whirl_status whirl_modal_arpack_eigs(const whirl_modal_problem *p, size_t n_modes, double shift,
                                     whirl_modal_eigs *out, whirl_modal_stats *stats,
                                     whirl_error *err);
whirl_status whirl_modal_symmetric_dense_eigs(const whirl_modal_problem *p, size_t n_modes,
                                              double shift, whirl_modal_eigs *out,
                                              whirl_modal_stats *stats, whirl_error *err);
whirl_status whirl_modal_symmetric_sparse_eigs(const whirl_modal_problem *p, size_t n_modes,
                                               double shift, whirl_modal_eigs *out,
                                               whirl_modal_stats *stats, whirl_error *err);

/* A reduced basis for whirl_modal_solve_projected (src/solve/campbell_reduced.c
 * builds it): r real vectors over the live DOFs, M-orthonormal, and the
 * projections Vᵀ A V of M, C, G, K of the system they are used with. */
typedef struct whirl_modal_basis {
  size_t n, r;                     /* live DOFs, basis vectors */
  const double *V;                 /* n x r column-major, physical units, Vᵀ M V = I */
  const double *Mr, *Cr, *Gr, *Kr; /* r x r column-major */
} whirl_modal_basis;

/* Rayleigh-Ritz: the modes of the projected quadratic problem
 * (λ² Mr + λ (Cr + Ω Gr) + Kr) y = 0, solved densely (the dense back ends,
 * reentrant: no ARPACK), lifted to u = V y and reported exactly as
 * whirl_modal_solve reports them (selection, order, type, whirl, shapes).
 * The full problem's rigid motions are deflated when they lie in span V.
 * No accuracy claim: the caller checks the residuals (the Campbell driver's
 * certificate, docs/campbell.md). */
whirl_status whirl_modal_solve_projected(const whirl_system *sys, const whirl_modal_opts *opts,
                                         const whirl_modal_basis *b, whirl_modes **out,
                                         whirl_error *err);

/* Test hook: whirl_modal_solve with the symmetric back ends disabled, so a
 * test can compare both formulations on one model. */
whirl_status whirl_modal_solve_general(const whirl_system *sys, const whirl_modal_opts *opts,
                                       whirl_modes **out, whirl_error *err);

#endif
