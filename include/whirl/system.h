/* whirl: the assembled linear system
 *
 *     M q'' + (C + Ω G) q' + K q = f
 *
 * with 6 DOF per FE node in the order (x, y, z, θx, θy, θz).  Rods are meshed
 * (divisions create interior nodes), elements add their matrices as triplets,
 * and DOFs with no mass, no damping and no stiffness at all (the rotations of
 * a bare point mass) are removed: the solvers see only live DOFs.  Ω is the
 * spin speed [rad/s] about +z; G is skew-symmetric.
 *
 * Sign conventions: rotations are right-handed about +x, +y, +z, so for small
 * rotations of a section dx/dz = θy and dy/dz = -θx (Euler-Bernoulli limit).
 * A disk of polar inertia Jp contributes G = Jp [[0, 1], [-1, 0]] on
 * (θx, θy); with it the forward whirl (orbit in the sense of +z spin)
 * stiffens with Ω.  A bearing's K, C enter as given in f = -K q - C q' (row x
 * is (kxx, kxy)), so K and C may be unsymmetric.
 *
 * Rigid links (model.h whirl_rigid_link): every slave node moves with its
 * master as one rigid body.  For nodes on the rotor axis, with
 * d = z_s - z_m [m] and the sign convention above (dx/dz = θy, dy/dz = -θx),
 *     x_s = x_m + d θy_m,   y_s = y_m - d θx_m,   z_s = z_m,   θ_s = θ_m.
 * Each full DOF is therefore live (a solver unknown), eliminated (nothing
 * acts on it; it stays 0) or dependent (a slave DOF: a combination of at most
 * two master DOFs, q_full = T q_live).  Assembly adds every element in the
 * full numbering and reduces it once, M_r = Tᵀ M T (likewise C, G, K), so an
 * element at a slave node acts on the master; loads at a slave DOF enter as
 * Tᵀ f, and the nonlinear elements gather expanded displacements and scatter
 * their forces and Jacobians with T.  Going from live to full is always
 * whirl_system_expand (or whirl_system_dof_terms for single DOFs), so output
 * at a slave node shows the rigid-body motion. */
#ifndef WHIRL_SYSTEM_H
#define WHIRL_SYSTEM_H

#include <stddef.h>

#include "whirl/error.h"
#include "whirl/model.h"
#include "whirl/nonlinear.h"
#include "whirl/sparse.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WHIRL_DOF_PER_NODE 6
enum { WHIRL_DOF_X = 0, WHIRL_DOF_Y, WHIRL_DOF_Z, WHIRL_DOF_TX, WHIRL_DOF_TY, WHIRL_DOF_TZ };
#define WHIRL_NODE_GENERATED (-1L) /* label of an interior mesh node created by `divisions` */

/* A dependent full DOF (a slave DOF of a rigid link):
 *     q[full] = Σ_k coef[k] q[master[k]]   (k < n_terms). */
typedef struct whirl_dof_dep {
  size_t full;      /* the dependent DOF, 6 node + dof */
  size_t link;      /* index of the model's rigid link (whirl_model.rigid_links) that makes it dependent */
  int n_terms;      /* 1 (same DOF of the master) or 2 (a translation also following a tilt) */
  size_t master[2]; /* master full DOFs (the master node's DOF of the same type first, then its tilt) */
  long live[2];     /* their live indexes, -1 when that master DOF is eliminated (the term is then 0) */
  double coef[2];   /* 1 [-] for the same DOF; d or -d [m/rad] for x following θy, y following θx */
} whirl_dof_dep;

typedef struct whirl_system {
  size_t n_nodes;        /* FE nodes: the model's nodes first (same order), then interior mesh nodes */
  double *node_z;        /* axial position of each FE node [m] */
  long *node_label;      /* user id of each FE node, WHIRL_NODE_GENERATED for interior nodes */
  size_t n_full;         /* 6 n_nodes */
  size_t n;              /* live DOFs (matrix dimension) */
  long *live_of_full;    /* n_full: live index of each full DOF, -1 when eliminated */
  size_t *full_of_live;  /* n: full DOF index (6 node + dof) of each live DOF */
  size_t n_dep;          /* dependent DOFs: 6 per slave node of a rigid link */
  whirl_dof_dep *dep;    /* n_dep, ascending by full DOF */
  long *dep_of_full;     /* n_full: index into dep of each dependent full DOF, -1 otherwise;
                            NULL when the model has no rigid links (then n_dep = 0) */
  whirl_csc M;           /* mass [kg, kg m^2] (n x n, symmetric) */
  whirl_csc C;           /* damping [N s/m, N m s/rad] (n x n) */
  whirl_csc G;           /* gyroscopic, multiplies Ω q' (n x n, skew-symmetric) [kg m^2] */
  whirl_csc K;           /* stiffness [N/m, N m/rad] (n x n) */
  double *f_static;      /* n: gravity (consistent, M r_g with r_g = g on every translational DOF) plus static loads [N, N m] */
  double total_mass;     /* rotor mass incl. added and lumped masses, r_x^T M r_x for the unit x translation [kg] */
  double total_Jp;       /* polar inertia about z, r^T M r for the unit rotation θz [kg m^2] */
  size_t n_elements;     /* Timoshenko elements after meshing */
  size_t n_nl;           /* nonlinear elements (magnet stacks, oil films, ...) */
  whirl_nl_element *nl;  /* their operations and parameters; not part of M, C, G, K */
  double speed;          /* spin speed [rad/s] at which K and C hold the speed-dependent bearing
                            entries (whirl_system_set_speed); assembly: the model's operating.speed, else 0 */
  struct whirl_speed_dep *spd; /* the speed-dependent entries of K and C (private, src/fe/speed_dep.c);
                            NULL when no bearing gives tables over speed */
} whirl_system;

/* Assemble the model (which must have passed whirl_model_validate; indexes,
 * rod lengths and sections are checked again, with the entry's source
 * position).  A static load on an eliminated DOF is WHIRL_EINVAL. */
whirl_status whirl_system_assemble(const whirl_model *model, whirl_system **out, whirl_error *err);
void whirl_system_free(whirl_system *sys);

/* FE node index of model node `model_node` is the same index (model nodes come first). */

/* Generalised forces of all nonlinear elements at the full-DOF state q, qd
 * (n_full each; qd may be NULL = at rest), spin speed phid: f (n_live) gets
 * += the forces, and when K_nl/C_nl are non-NULL they receive the
 * linearisation -df/dq, -df/dq' as live-DOF triplets.  No-op without
 * nonlinear elements. */
whirl_status whirl_system_nl_forces(const whirl_system *sys, const double *q, const double *qd, double phid,
                                    double *f, whirl_triplets *K_nl, whirl_triplets *C_nl, whirl_error *err);

/* The full state at which whirl_system_nl_eval evaluates the elements (the
 * transient solver's view; whirl_system_nl_forces is the static special case
 * t = 0, φ = 0, no states, no base motion). */
typedef struct whirl_system_point {
  double t;                /* time [s] */
  const double *q;         /* n_full displacements [m, rad], dependent (slave) DOFs filled in
                              (whirl_system_expand): elements at a slave node read them */
  const double *qd;        /* n_full velocities [m/s, rad/s], likewise; NULL = at rest */
  double phi;              /* spin angle [rad] */
  double phid;             /* spin speed [rad/s] */
  const double *s;         /* whirl_system_nl_n_states(sys) internal states, the elements' in element
                              order; NULL = none passed (elements then see s = NULL) */
  const double *q_ground;  /* 6: displacement (x, y, z, θx, θy, θz) of the ground side of elements
                              attached to one node (base motion) [m, rad]; the element sees
                              q_node - q_ground.  NULL = fixed ground */
  const double *qd_ground; /* 6: velocity of that ground [m/s, rad/s]; NULL = 0 */
} whirl_system_point;

/* Total number of internal states of the nonlinear elements. */
size_t whirl_system_nl_n_states(const whirl_system *sys);

/* Element k's evaluation point at the system point x: gathers its DOFs into
 * qe, qde (WHIRL_NL_MAX_DOF each; shifted by the ground motion for a
 * one-node element) and points s at its states (s_offset = the sum of the
 * n_states of the elements before k). */
void whirl_system_nl_point(const whirl_system *sys, size_t k, const whirl_system_point *x, size_t s_offset,
                           double *qe, double *qde, whirl_nl_point *out);

/* All elements at x: f (n live) gets += the forces; K_nl, C_nl (may be NULL)
 * get the live-DOF triplets of -df/dq, -df/dq' (an element DOF at a slave
 * node of a rigid link is scattered to its master's live DOFs: Tᵀ f,
 * Tᵀ (df/dq) T); sd (may be NULL) receives the
 * state rates (whirl_system_nl_n_states entries, element order). */
whirl_status whirl_system_nl_eval(const whirl_system *sys, const whirl_system_point *x, double *f,
                                  whirl_triplets *K_nl, whirl_triplets *C_nl, double *sd, whirl_error *err);

/* A copy of `sys` whose K and C include the nonlinear elements linearised at
 * the full-DOF static state q0 (n_full) and spin speed phid; the copy has no
 * nonlinear elements (n_nl = 0), so every linear solver takes it as is. */
whirl_status whirl_system_linearize(const whirl_system *sys, const double *q0, double phid,
                                    whirl_system **out, whirl_error *err);

/* ---- speed-dependent bearing coefficients -------------------------------
 * A linear bearing may give kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy as tables
 * over the spin speed (model.h whirl_bearing: `speeds` [rad/s] and the
 * coefficient lists [N/m], [N s/m]), interpolated with the monotone cubic of
 * include/whirl/interp.h; outside a table's range the end values hold.
 * Assembly records, once, where those coefficients land in K and C (their
 * positions in K.val and C.val after the rigid-link reduction, the entries
 * kept in the pattern even when a value is 0) and the constant rest of each
 * such entry, so moving to another speed rewrites only those entries:
 * O(number of tabulated terms), no re-assembly, no pattern change.  M, G,
 * f_static and the pattern of K and C never depend on the speed.
 *
 * Which speed K and C hold: sys->speed.  Every solver that works at a speed
 * sets it (modal at --speed, unbalance response per speed, transient at the
 * current spin speed, Campbell per speed).
 *
 * Reentrancy.  whirl_system_set_speed writes sys->K.val and sys->C.val: one
 * thread per system.  Threads sharing one system (Campbell's OpenMP loop over
 * speeds) each take a view instead:
 *
 *     whirl_system_view v;
 *     if (whirl_system_view_at_speed(sys, speed, &v)) ...ENOMEM...;
 *     whirl_modal_solve(&v.sys, &mo, &modes, &err);   // any const whirl_system * use
 *     whirl_system_view_free(&v);
 *
 * The view is a struct copy of *sys that shares every array except K.val and
 * C.val, which it owns (copied from sys, then the speed entries rewritten):
 * 8 (nnz(K) + nnz(C)) bytes and one memcpy per speed, and nothing at all
 * (v.sys is a plain copy, no allocation) when the system does not depend on
 * speed.  Never pass &v.sys to whirl_system_free or whirl_system_linearize;
 * it is valid while sys is.  Reading sys from several threads is safe. */

/* 1 when K or C depend on the spin speed (some bearing gives tables), else 0. */
int whirl_system_speed_dependent(const whirl_system *sys);

/* The speed range where every bearing table has data: the intersection of
 * [speeds[0], speeds[n-1]] over all tables [rad/s].  Without tables
 * *lo = -HUGE_VAL, *hi = HUGE_VAL.  Returns the number of tables. */
size_t whirl_system_speed_range(const whirl_system *sys, double *lo, double *hi);

/* Number of bearing tables whose range does not contain `speed` (their end
 * values are used there): 0 inside the common range. */
size_t whirl_system_speed_outside(const whirl_system *sys, double speed);

/* Put K and C at spin speed `speed` [rad/s] (sys->speed = speed).  Not
 * thread-safe on a shared system (see above).  Returns the number of tables
 * that were held at an end value (whirl_system_speed_outside). */
size_t whirl_system_set_speed(whirl_system *sys, double speed);

/* Reentrant low-level form: K_val (nnz(K)) and C_val (nnz(C)) must hold
 * sys->K.val and sys->C.val (or a previous call's output for this system);
 * the speed-dependent entries are rewritten for `speed`, nothing else is
 * touched.  Either may be NULL (then skipped).  Returns as above. */
size_t whirl_system_speed_values(const whirl_system *sys, double speed, double *K_val, double *C_val);

typedef struct whirl_system_view {
  whirl_system sys; /* use as const whirl_system *: &v.sys */
  double *val;      /* owned: K values then C values; NULL when sys does not depend on speed */
} whirl_system_view;

/* A per-thread view of sys at `speed` (see above).  WHIRL_ENOMEM (v zeroed)
 * when out of memory. */
whirl_status whirl_system_view_at_speed(const whirl_system *sys, double speed, whirl_system_view *v);
void whirl_system_view_free(whirl_system_view *v);

/* Spin-speed derivative of the bearing forces' linear terms, for Jacobians:
 * y (n live) += (dK/dΩ) q + (dC/dΩ) qd at `speed`, with the analytic
 * derivative of the interpolant (0 outside a table).  q or qd may be NULL
 * (= 0).  rows (may be NULL, n entries) gets 1 on every row any
 * speed-dependent entry can touch (the Jacobian pattern). */
void whirl_system_speed_dforce(const whirl_system *sys, double speed, const double *q, const double *qd,
                               double *y, unsigned char *rows);

/* Live DOF of (FE node, dof), -1 when eliminated or dependent (a slave DOF
 * of a rigid link; see whirl_system_dof_terms). */
long whirl_system_dof(const whirl_system *sys, size_t fe_node, int dof);

/* The live DOFs a full DOF is made of: q[full] = Σ_k coef[k] q_live[live[k]].
 * Returns the number of terms: 1 for a live DOF (itself, coefficient 1),
 * 0 for an eliminated DOF or an out-of-range index, 1 or 2 for a dependent
 * DOF (terms on eliminated master DOFs and zero coefficients left out).  A
 * generalised force F on the full DOF enters the live equations as
 * coef[k] F on row live[k] (Tᵀ). */
size_t whirl_system_dof_terms(const whirl_system *sys, size_t full, size_t live[2], double coef[2]);

/* q_full (n_full) = T q_live (n): live values, dependent DOFs from their
 * masters, eliminated DOFs 0.  The strided form reads q_live[stride i] and
 * writes q_full[stride f] (stride 2 on a double complex array cast to
 * double * expands the real parts, offset by one the imaginary parts). */
void whirl_system_expand(const whirl_system *sys, const double *q_live, double *q_full);
void whirl_system_expand_strided(const whirl_system *sys, const double *q_live, double *q_full, size_t stride);

/* Recompute the dependent entries of a full vector from its live entries (in
 * place, stride as above): for code that scattered live values itself. */
void whirl_system_fill_dependent(const whirl_system *sys, double *q_full, size_t stride);

#ifdef __cplusplus
}
#endif
#endif
