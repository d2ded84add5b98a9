/* whirl: the nonlinear element types (rows of whirl_nl_type) and the
 * constructors of their parameters from model entries.  The FE glue in
 * src/fe/ uses these to put elements into the system; solvers only ever see
 * the whirl_nl_type operations (include/whirl/nonlinear.h). */
#ifndef WHIRL_NL_ELEMENTS_H
#define WHIRL_NL_ELEMENTS_H

#include "whirl/error.h"
#include "whirl/model.h"
#include "whirl/nonlinear.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Permanent-magnet ring stack (src/physics/nl_magnet_stack.c).  Element
 * DOFs: x, y, z of the rotor node (and of the stator node when `to` is a
 * node); the force is the full stack force at the relative displacement,
 * its Jacobian the stack stiffness.  Event margin: the radial gap left
 * between nested rings [m] (contact when it reaches 0). */
extern const whirl_nl_type whirl_nl_magnet_stack;

/* Parameters for whirl_nl_magnet_stack from a model entry; *params is
 * released by whirl_nl_magnet_stack.free_params. */
whirl_status whirl_nl_magnet_stack_params(const whirl_magnet_bearing *mb, void **params, whirl_error *err);

/* Active magnetic bearing: PD control about a set point with an optional
 * Bouc-Wen hysteretic part (src/physics/nl_magnetic_control.c; the model
 * entry whirl_magnetic_control documents the law and units).  Element DOFs:
 * x, y of the rotor node (and of the stator node when `to` is a node), u =
 * their difference.  n_states = 2 (z_x, z_y [N], in that order) when
 * eta < 1, else 0.  force: f = -kd u' - eta kp (u - u0) - (1 - eta) z on the
 * node, -f on `to`, with the exact dfdq (-eta kp) and dfdqd (-kd); the
 * dependence on z is not in the Jacobians (solvers difference the state
 * columns).  state_rate: the Bouc-Wen law.  No events. */
extern const whirl_nl_type whirl_nl_magnetic_control;

/* Parameters for whirl_nl_magnetic_control from a model entry (checked:
 * finite, 0 <= eta <= 1, n >= 1 when eta < 1); released by free_params. */
whirl_status whirl_nl_magnetic_control_params(const whirl_magnetic_control *mc, void **params, whirl_error *err);

/* The Bouc-Wen rate z' = kz u' - beta |u'| |z|^(n-1) z - sigma u' |z|^n of one
 * axis [N/s] (u' [m/s], z [N]). */
double whirl_bouc_wen_rate(double kz, double beta, double sigma, double n, double ud, double z);

#ifdef __cplusplus
}
#endif
#endif
