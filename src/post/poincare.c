/* whirl: Poincaré section of a sampled trajectory.
 *
 * The sweep driver (src/solve/sweep.c) starts each run on the section
 * (excitation phase ψ) and samples at T_e / k, so the section points are
 * exactly every k-th sample: no interpolation between samples is needed
 * (IDA's own interpolant already produced the sample at the section time). */
#include <stddef.h>

#include "whirl/sweep.h"

size_t whirl_poincare_sample(const whirl_trajectory *tr, size_t p, size_t k, double t1, double *sec, size_t cap) {
  if (!tr || p >= tr->n_probes || k == 0) return 0;
  size_t w = 6 * tr->n_probes, n = 0;
  for (size_t s = 0; s < tr->n_samples; s += k) {
    /* a final sample at an event time is off the section */
    if (tr->event.kind != WHIRL_EVENT_NONE && s == tr->n_samples - 1 && s > 0) break;
    if (tr->t[s] < t1) continue;
    if (n < cap) {
      const double *q = tr->q + s * w + 6 * p;
      const double *qd = tr->qd ? tr->qd + s * w + 6 * p : NULL;
      sec[4 * n + 0] = q[WHIRL_DOF_X];
      sec[4 * n + 1] = q[WHIRL_DOF_Y];
      sec[4 * n + 2] = qd ? qd[WHIRL_DOF_X] : 0.0;
      sec[4 * n + 3] = qd ? qd[WHIRL_DOF_Y] : 0.0;
    }
    n++;
  }
  return n;
}
