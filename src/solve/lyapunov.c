/* whirl: largest Lyapunov exponent of a transient problem by the
 * two-trajectory renormalisation method of Benettin, Galgani, Giorgilli &
 * Strelcyn, "Lyapunov characteristic exponents for smooth dynamical systems
 * and for Hamiltonian systems; a method for computing all of them", Meccanica
 * 15 (1980) 9-20 (part 2: numerical application).
 *
 * A reference trajectory y1 and a companion y2 = y1 + d0 u are integrated
 * over segments of length τ; at the end of segment i the distance
 * d_i = |y2 - y1| (Euclidean over the live displacements and velocities, SI)
 * gives ln(d_i / d0_i), and the companion restarts at y1 + d0_{i+1} (y2 -
 * y1) / d_i.  λ = Σ ln(d_i / d0_i) / (the time those segments cover).  The
 * start distance d0_i is the caller's d0 or 1e-4 |y1| at the segment start,
 * whichever is larger: the two runs are integrated separately, each with an
 * error of about rtol |y1|, which must stay far below their separation
 * (with d0 = 1e-8 against |y1| = 1e-3 and rtol 1e-6 the estimate of -ζ ω_n
 * was 7 % off; measured while writing tests/cli/sweep.sh).  With d0 small the
 * companion stays in the linear neighbourhood of y1, so λ is the growth rate
 * of the tangent flow along the dominant direction; for a linear damped
 * oscillator it is the decay rate -ζ ω_n of the free response (tested).
 *
 * Each segment is a fresh transient run from the end state of the previous
 * one (the trajectory records all nodes with velocities and the elements'
 * internal states, so the state is complete).  Internal states (Bouc-Wen
 * forces) carry over unperturbed and do not enter the distance: its units
 * are those of the mechanical state, and a hysteretic force that diverges
 * does so through the displacements it drives. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/sweep.h"

/* End state of tr (all nodes, with velocities) into q, qd (n_full) and
 * its internal states into s (tr->n_states). */
static void end_state(const whirl_trajectory *tr, size_t n_full, double *q, double *qd, double *s) {
  size_t last = tr->n_samples - 1, w = 6 * tr->n_probes;
  for (size_t j = 0; j < tr->n_states; j++) s[j] = tr->s[last * tr->n_states + j];
  memset(q, 0, n_full * sizeof *q);
  memset(qd, 0, n_full * sizeof *qd);
  for (size_t p = 0; p < tr->n_probes; p++)
    for (int d = 0; d < 6; d++) {
      size_t f = 6 * tr->probe[p] + (size_t)d;
      if (f >= n_full) continue;
      q[f] = tr->q[last * w + 6 * p + (size_t)d];
      qd[f] = tr->qd[last * w + 6 * p + (size_t)d];
    }
}

/* Companion distance for a segment starting at (q, v): d0, or 1e-4 of the
 * state's norm when that is larger, so that the two runs' integration errors
 * (about rtol |y| each) stay far below their separation. */
#define LYAP_REL_D0 1e-4

static double state_norm(const whirl_system *sys, const double *q, const double *v) {
  double s = 0.0;
  for (size_t i = 0; i < sys->n; i++) {
    size_t f = sys->full_of_live[i];
    s += q[f] * q[f] + v[f] * v[f];
  }
  return sqrt(s);
}

static double distance(const whirl_system *sys, const double *q1, const double *v1, const double *q2,
                       const double *v2) {
  double s = 0.0;
  for (size_t i = 0; i < sys->n; i++) {
    size_t f = sys->full_of_live[i];
    double a = q2[f] - q1[f], b = v2[f] - v1[f];
    s += a * a + b * b;
  }
  return sqrt(s);
}

whirl_status whirl_lyapunov_largest(const whirl_system *sys, const whirl_transient_opts *opts, double tau,
                                    double t_from, double d0, double *lambda, long *steps, whirl_error *err) {
  if (lambda) *lambda = NAN;
  if (steps) *steps = 0;
  if (!sys || !opts || !lambda) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "lyapunov: NULL argument");
  if (!(tau > 0.0) || !isfinite(tau) || !(d0 > 0.0) || !isfinite(d0))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "lyapunov: segment length and d0 must be > 0");
  if (sys->n == 0) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "lyapunov: no live DOFs");
  size_t nf = sys->n_full, ns = whirl_system_nl_n_states(sys);
  double *buf = calloc(4 * nf + 2 * ns + 1, sizeof *buf);
  if (!buf) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "lyapunov: out of memory");
  double *q1 = buf, *v1 = buf + nf, *q2 = buf + 2 * nf, *v2 = buf + 3 * nf;
  double *s1 = buf + 4 * nf, *s2 = s1 + ns; /* internal states of the two runs */
  /* companion direction: the first recorded probe's x (else the first live DOF) */
  size_t dir = sys->full_of_live[0];
  if (opts->probes && opts->n_probes && whirl_system_dof(sys, opts->probes[0], WHIRL_DOF_X) >= 0)
    dir = 6 * opts->probes[0] + WHIRL_DOF_X;

  whirl_status s = WHIRL_OK;
  double t = opts->t0, phi = opts->phi0, speed = opts->speed0, sum = 0.0, span = 0.0, dseg = d0;
  long nsteps = 0;
  int first = 1;
  while (t < opts->t_end - 1e-12 * fabs(opts->t_end)) {
    double t_next = fmin(t + tau, opts->t_end);
    if (opts->t_end - t_next < 1e-9 * tau) t_next = opts->t_end;
    whirl_trajectory *tr1 = NULL, *tr2 = NULL;
    whirl_transient_opts o = *opts;
    o.t0 = t;
    o.t_end = t_next;
    o.dt_out = t_next - t;
    o.phi0 = phi;
    o.speed0 = speed;
    o.probes = NULL; /* all nodes */
    o.n_probes = 0;
    o.store_velocity = 1;
    o.progress = NULL;
    if (!first) {
      o.q_init = q1;
      o.qd_init = v1;
      o.q_offset = NULL;
      if (ns) o.s_init = s1;
    }
    s = whirl_transient_solve(sys, &o, &tr1, err);
    if (!s && first) {
      /* the reference's initial state as the trajectory recorded it */
      for (size_t p = 0; p < tr1->n_probes; p++)
        for (int d = 0; d < 6; d++) {
          q2[6 * tr1->probe[p] + (size_t)d] = tr1->q[6 * p + (size_t)d];
          v2[6 * tr1->probe[p] + (size_t)d] = tr1->qd[6 * p + (size_t)d];
        }
      dseg = fmax(d0, LYAP_REL_D0 * state_norm(sys, q2, v2));
      q2[dir] += dseg;
      for (size_t j = 0; j < ns && j < tr1->n_states; j++) s2[j] = tr1->s[j];
    }
    if (!s) {
      nsteps += tr1->stats.n_steps;
      o.q_init = q2;
      o.qd_init = v2;
      o.q_offset = NULL;
      if (ns) o.s_init = s2;
      s = whirl_transient_solve(sys, &o, &tr2, err);
      if (!s) nsteps += tr2->stats.n_steps;
    }
    if (!s && (tr1->event.kind != WHIRL_EVENT_NONE || tr2->event.kind != WHIRL_EVENT_NONE)) {
      whirl_trajectory_free(tr1);
      whirl_trajectory_free(tr2);
      break; /* λ stays NaN: the motion ended at an event */
    }
    if (!s) {
      end_state(tr1, nf, q1, v1, s1);
      end_state(tr2, nf, q2, v2, s2);
      phi = tr1->phi[tr1->n_samples - 1];
      speed = tr1->speed[tr1->n_samples - 1];
    }
    whirl_trajectory_free(tr1);
    whirl_trajectory_free(tr2);
    if (s) break;
    double d = distance(sys, q1, v1, q2, v2);
    if (!(d > 0.0) || !isfinite(d)) {
      s = whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0, "lyapunov: companion distance %g at t = %g s", d, t_next);
      break;
    }
    if (t_next > t_from + 1e-12 * fabs(t_from)) {
      sum += log(d / dseg);
      span += t_next - t;
    }
    double dnext = fmax(d0, LYAP_REL_D0 * state_norm(sys, q1, v1));
    for (size_t f = 0; f < nf; f++) {
      q2[f] = q1[f] + dnext * (q2[f] - q1[f]) / d;
      v2[f] = v1[f] + dnext * (v2[f] - v1[f]) / d;
    }
    for (size_t j = 0; j < ns; j++) s2[j] = s1[j] + dnext * (s2[j] - s1[j]) / d; /* same contraction */
    dseg = dnext;
    t = t_next;
    first = 0;
  }
  if (!s && span > 0.0 && t >= opts->t_end - 1e-12 * fabs(opts->t_end)) *lambda = sum / span;
  if (steps) *steps = nsteps;
  free(buf);
  return s;
}
