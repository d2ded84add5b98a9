/* whirl: static deflection K q = f (gravity and static loads).
 *
 * Real rotors are often free axially or torsionally, so K may be singular.
 * The solve splits the DOFs into the connected components of K's graph: a
 * component with no load stays at zero, a loaded one is solved with a sparse
 * LU (UMFPACK); a loaded component that is still singular (a rotor free in a
 * loaded direction) is WHIRL_ESINGULAR with a message naming the direction
 * and the support to add ("rotor is free in z under load: add an axial
 * support (kzz)"), or, for a mechanism that is not a rigid-body motion, the
 * DOF where the factorization broke down.  A support softer than 1e-12 of the
 * stiffness it is attached to counts as none. */
#ifndef WHIRL_STATIC_H
#define WHIRL_STATIC_H

#include <stddef.h>

#include "whirl/error.h"
#include "whirl/system.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct whirl_static_result {
  size_t n_full;  /* 6 n_nodes */
  double *q;      /* n_full displacements [m, rad] (eliminated DOFs 0) */
  double residual; /* ||K q - f|| / ||f|| over the live DOFs (0 when f = 0) */
} whirl_static_result;

/* f: n live-DOF load vector, or NULL for sys->f_static. */
whirl_status whirl_static_solve(const whirl_system *sys, const double *f, whirl_static_result **out,
                                whirl_error *err);
/* Static operating point with the nonlinear elements: Newton iterations on
 * K q - f_nl(q) = f (f = sys->f_static when NULL) with the tangent K - df_nl/dq,
 * each step solved by whirl_static_solve (so unloaded free directions stay 0),
 * damped by halving when the residual grows.  Converged when the update is
 * below 1e-12 of the displacement scale (and 1e-15 m absolute); fails with
 * WHIRL_ENOCONV after WHIRL_STATIC_NEWTON_MAX iterations.  Without nonlinear
 * elements it is the linear solve.  *iterations (may be NULL) gets the count. */
#define WHIRL_STATIC_NEWTON_MAX 60
whirl_status whirl_static_solve_nonlinear(const whirl_system *sys, const double *f, whirl_static_result **out,
                                          int *iterations, whirl_error *err);
/* The same with the elements evaluated at spin speed `speed` [rad/s]
 * (whirl_static_solve_nonlinear is speed 0): an oil film carries load only
 * when the journal spins, so a journal-bearing rotor's operating point needs
 * its speed.  The tangent includes the speed-dependent stiffness (unsymmetric
 * for a film). */
whirl_status whirl_static_solve_nonlinear_at(const whirl_system *sys, const double *f, double speed,
                                             whirl_static_result **out, int *iterations, whirl_error *err);

void whirl_static_result_free(whirl_static_result *r);

#ifdef __cplusplus
}
#endif
#endif
