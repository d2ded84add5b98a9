/* whirl: the model's loads and operating speed as transient options
 * (include/whirl/transient.h, whirl_transient_opts_from_model).
 *
 * Harmonic loads f(t) = amp sin(ν t + phase) are the f_ext callback: each
 * load's nonzero components are resolved once to live DOFs (a table of
 * (live DOF, amplitude, ν, phase)), so a residual evaluation costs one sine
 * per component.  Base motion is the model's record with the model's bearing
 * table (FE node index = model node index). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/transient.h"

typedef struct harmonic_term {
  size_t live;  /* live DOF */
  double amp;   /* [N, N m] */
  double freq;  /* [rad/s] */
  double phase; /* [rad] */
} harmonic_term;

struct whirl_transient_model_loads {
  whirl_transient_base_motion base;
  size_t n_terms;
  harmonic_term *terms;
  int (*prev_force)(double t, double *f, void *ctx); /* the caller's f_ext, called first */
  void *prev_ctx;
};

static const char *const comp_name[6] = {"fx", "fy", "fz", "mx", "my", "mz"};

static int harmonic_force(double t, double *f, void *ctx) {
  const whirl_transient_model_loads *L = ctx;
  if (L->prev_force && L->prev_force(t, f, L->prev_ctx)) return 1;
  for (size_t k = 0; k < L->n_terms; k++) {
    const harmonic_term *h = &L->terms[k];
    f[h->live] += h->amp * sin(h->freq * t + h->phase);
  }
  return 0;
}

whirl_status whirl_transient_opts_from_model(const whirl_model *model, const whirl_system *sys,
                                             whirl_transient_opts *opts, whirl_transient_model_loads **loads,
                                             whirl_error *err) {
  if (loads) *loads = NULL;
  if (!model || !sys || !opts || !loads)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "transient options from model: NULL argument");
  whirl_transient_model_loads *L = calloc(1, sizeof *L);
  size_t cap = 6 * model->n_harmonic_loads;
  if (!L || (cap && !(L->terms = malloc(cap * sizeof *L->terms)))) {
    free(L);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (transient loads)");
  }
  for (size_t i = 0; i < model->n_harmonic_loads; i++) {
    const whirl_harmonic_load *h = &model->harmonic_loads[i];
    const double amp[6] = {h->f[0], h->f[1], h->f[2], h->mom[0], h->mom[1], h->mom[2]};
    if (h->node >= model->n_nodes || h->node >= sys->n_nodes || !isfinite(h->freq) || !(h->freq > 0.0) ||
        !isfinite(h->phase)) {
      whirl_transient_model_loads_free(L);
      return whirl_error_set(err, WHIRL_EINVAL, model->source, h->pos.line, h->pos.col,
                             "harmonic load %zu: node out of range, or frequency (%g rad/s) not positive and "
                             "finite, or phase not finite",
                             i + 1, h->freq);
    }
    for (int d = 0; d < 6; d++) {
      if (amp[d] == 0.0) continue;
      long l = whirl_system_dof(sys, h->node, d);
      if (l < 0 || !isfinite(amp[d])) {
        whirl_transient_model_loads_free(L);
        return whirl_error_set(err, WHIRL_EINVAL, model->source, h->pos.line, h->pos.col,
                               "harmonic load on node %ld: %s %s", model->nodes[h->node].id, comp_name[d],
                               l < 0 ? "acts on a DOF with no mass, stiffness or damping (nothing at the node "
                                       "can carry it)"
                                     : "is not finite");
      }
      L->terms[L->n_terms++] = (harmonic_term){(size_t)l, amp[d], h->freq, h->phase};
    }
  }
  const whirl_base_motion *bm = &model->base_motion;
  if (bm->present) {
    int moving = 0;
    for (int d = 0; d < 6; d++) {
      if (!isfinite(bm->amp[d]) || !isfinite(bm->phase[d])) moving = -1;
      else if (moving >= 0 && bm->amp[d] != 0.0) moving = 1;
    }
    if (moving < 0 || !isfinite(bm->freq) || !(bm->freq > 0.0)) {
      whirl_transient_model_loads_free(L);
      return whirl_error_set(err, WHIRL_EINVAL, model->source, bm->pos.line, bm->pos.col,
                             "base_motion: amplitudes and phases must be finite and the frequency positive "
                             "(got %g rad/s)",
                             bm->freq);
    }
    memcpy(L->base.amp, bm->amp, sizeof L->base.amp);
    memcpy(L->base.phase, bm->phase, sizeof L->base.phase);
    L->base.freq = bm->freq;
    L->base.bearings = model->bearings;
    L->base.n_bearings = model->n_bearings;
    opts->base = &L->base;
  } else {
    opts->base = NULL;
  }
  opts->unbalances = model->unbalances;
  opts->n_unbalances = model->n_unbalances;
  if (L->n_terms) {
    L->prev_force = opts->force;
    L->prev_ctx = opts->force_ctx;
    opts->force = harmonic_force;
    opts->force_ctx = L;
  }
  if (model->operating.present && isfinite(model->operating.speed) && model->operating.speed > 0.0)
    opts->speed0 = model->operating.speed;
  *loads = L;
  return WHIRL_OK;
}

void whirl_transient_model_loads_free(whirl_transient_model_loads *loads) {
  if (!loads) return;
  free(loads->terms);
  free(loads);
}
