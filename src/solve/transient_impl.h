/* whirl: transient solver internals (private; include/whirl/transient.h).
 *
 * State vector layout y (length n_eq):
 *   [0, n)                 q: live DOF displacements (system numbering)
 *   [n, n + n_m)           v: velocities of the massive live DOFs (vel_of maps live -> v index)
 *   i_phi, i_speed         φ, Ω (free spin only)
 *   [i_s, i_s + n_s)       internal states of the nonlinear elements, in element order
 * Residual rows: force rows [0, n) (one per live DOF), kinematic rows
 * q'_j - v_j at n + vel_of[j], the two spin rows, the state rows. */
#ifndef WHIRL_TRANSIENT_IMPL_H
#define WHIRL_TRANSIENT_IMPL_H

#include <stddef.h>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "whirl/sparse.h"
#include "whirl/system.h"
#include "whirl/transient.h"

typedef struct tran_ctx tran_ctx;

/* Linear solver variant (one file each, selected like a GSL stepper type):
 * create the matrix and solver, start a Jacobian fill, add one entry. */
typedef struct tran_ls_type {
  const char *name;
  whirl_transient_ls kind;
  whirl_status (*create)(tran_ctx *c, SUNContext sun, N_Vector y, SUNMatrix *A, SUNLinearSolver *LS,
                         whirl_error *err);
  void (*begin)(tran_ctx *c, SUNMatrix A);                        /* all values 0 (pattern kept) */
  void (*add)(tran_ctx *c, SUNMatrix A, size_t i, size_t j, double v); /* A(i, j) += v */
  size_t (*nnz)(const tran_ctx *c, SUNMatrix A);
} tran_ls_type;

extern const tran_ls_type whirl_tran_ls_dense, whirl_tran_ls_klu;

/* An unbalance at a node whose x and y are each a combination of at most two
 * live DOFs (one for an ordinary node; at a slave node of a rigid link
 * x_s = x_m + d θy_m, y_s = y_m - d θx_m): the force enters row l[a][t] with
 * coef[a][t], and the node's acceleration is Σ coef a_l. */
typedef struct tran_unbalance {
  size_t n[2];       /* terms of x (a = 0) and y (a = 1) */
  size_t l[2][2];    /* their live DOFs */
  double coef[2][2]; /* their coefficients [-, m/rad] */
  double me;         /* [kg m] */
  double beta;       /* phase [rad] */
} tran_unbalance;

struct tran_ctx {
  const whirl_system *sys;          /* the system integrated (the linearised copy with opts.linearize) */
  const whirl_csc *K_beta;          /* stiffness Rayleigh β multiplies: the model's own K, without the
                                       linearised elements (so --linear and nonlinear runs damp alike) */
  const whirl_transient_opts *opts;
  int spd;                          /* 1: bearing K, C depend on the spin speed (system.h) */
  whirl_csc K, C;                   /* K and C used by the residual and Jacobian: sys's pattern; with
                                       spd, their values (kc, owned) at the current spin speed c->speed */
  double *kc;                       /* nnz(K) + nnz(C) values when spd, else NULL (K, C = sys's) */
  unsigned char *spd_rows;          /* n: rows the speed-dependent entries touch (Jacobian Ω column) */
  size_t n;                         /* live DOFs */
  size_t n_m;                       /* massive live DOFs (velocity states) */
  long *vel_of;                     /* n: v index of a live DOF, -1 when massless */
  size_t *live_of_vel;              /* n_m */
  int free_spin;                    /* 1: φ, Ω are states */
  size_t i_phi, i_speed, i_s;       /* positions in y */
  size_t n_s;                       /* internal states */
  size_t n_eq;
  size_t *s_off;                    /* n_nl: offset of each element's states */
  size_t max_ns;                    /* largest n_states of one element */
  double Jp;                        /* polar inertia of the spin equation [kg m^2] */
  double stop_speed;                /* [rad/s]; the stop root is active when stop_root >= 0 */

  size_t n_ub;
  tran_unbalance *ub;

  int has_base;
  double base_amp[6], base_phase[6], base_nu; /* [m, rad], [rad], [rad/s] */
  double *Kg, *Cg;                  /* n x 6 each (column d = direction d): Σ over ground bearings of
                                       K_b, C_b restricted to live rows [N/m, N s/m] */

  double *f_const;                  /* n: f_static + the linearisation's bias force [N, N m] */

  /* work arrays */
  double *qf, *qdf;                 /* n_full scatter of q and of the velocities */
  double *u;                        /* n live velocities (v, or q' for massless DOFs) */
  double *a;                        /* n live accelerations (v'; 0 for massless DOFs) */
  double *f;                        /* n force work */
  double *f1;                       /* n force work (finite differences) */
  double *sd, *sd1;                 /* n_s state rate work */
  double *sbuf;                     /* n_s perturbed states */
  whirl_triplets tk, tc;            /* element Jacobian triplets */
  double ground_q[6], ground_qd[6]; /* base motion at the current time */

  /* current point (set by tran_eval_point) */
  double t, phi, speed, speed_d;

  /* events */
  size_t n_roots;
  size_t *root_elem;                /* element of each root function; the stop root is last */
  long stop_root;                   /* index of the stop-speed root, -1 when none */
  long pending_root;                /* root whose element refused the last residual evaluation with
                                       its margin <= 0 (a step past the event), -1 when none */

  /* linear solver */
  const tran_ls_type *ls;
  whirl_csc pattern;                /* KLU: the fixed CSC pattern of the Jacobian */
  long pattern_miss;                /* KLU: nonzero entries that fell outside the pattern (a bug) */

  /* callback failures (IDA only sees a return code) */
  whirl_status cb_status;
  whirl_error cb_err;
  char ida_msg[320];
};

/* The Jacobian pattern as triplets (all positions any evaluation may fill). */
whirl_status tran_jac_pattern(tran_ctx *c, whirl_triplets *t);

#endif
