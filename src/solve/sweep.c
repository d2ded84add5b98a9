/* whirl: parameter sweeps of the transient response — the driver behind
 * bifurcation diagrams and chaos maps (include/whirl/sweep.h).
 *
 * Each grid point: copy the model, set the swept values
 * (whirl_model_set_number, or the run parameters "speed" / "frequency"),
 * validate, assemble (only when a parameter changes the assembled system:
 * loads, base motion and operating values do not, so one shared system
 * serves every point), fill the transient options from the model
 * (whirl_transient_opts_from_model), run, and reduce the trajectory to the
 * point's numbers.  Points are independent and reentrant: OpenMP threads
 * take them dynamically; MPI ranks (driven by the CLI) take index % n_ranks.
 * Nothing in a point depends on which thread or rank computed it, and BLAS
 * is held single-threaded during the sweep (threaded BLAS rounds
 * differently), so every distribution gives the same bytes. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/sweep.h"

extern int openblas_get_num_threads(void) __attribute__((weak));
extern void openblas_set_num_threads(int n) __attribute__((weak));

#define TWO_PI 6.283185307179586476925286766559

whirl_sweep_opts whirl_sweep_opts_default(void) {
  whirl_sweep_opts o;
  memset(&o, 0, sizeof o);
  o.kind = WHIRL_SWEEP_BIFURCATION;
  o.discard = 0.5;
  o.samples_per_period = 32;
  o.kappa = 0.1;
  o.perturb_rel = 0.005;
  o.rtol = 1e-6;
  return o;
}

double whirl_sweep_param_value(const whirl_sweep_param *p, size_t k) {
  if (p->n <= 1) return p->from;
  if (k == p->n - 1) return p->to;
  return p->from + (p->to - p->from) * (double)k / (double)(p->n - 1);
}

static int is_run_param(const char *path) { return strcmp(path, "speed") == 0 || strcmp(path, "frequency") == 0; }

/* Parameters that leave the assembled system alone: they only change the
 * transient options (loads, ground motion, operating speed). */
static int keeps_system(const char *path) {
  static const char *const prefixes[] = {"base_motion.", "harmonic_loads[", "unbalance[", "operating."};
  if (!path[0] || is_run_param(path)) return 1;
  for (size_t i = 0; i < sizeof prefixes / sizeof prefixes[0]; i++)
    if (strncmp(path, prefixes[i], strlen(prefixes[i])) == 0) return 1;
  return 0;
}

/* Set one parameter on the point's model copy; run parameters go to *speed. */
static whirl_status set_param(whirl_model *md, const char *path, double v, double *speed, whirl_error *err) {
  if (!path[0]) return WHIRL_OK;
  if (strcmp(path, "speed") == 0) {
    *speed = v;
    return WHIRL_OK;
  }
  if (strcmp(path, "frequency") == 0) {
    if (!md->base_motion.present && md->n_harmonic_loads == 0)
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                             "sweep: parameter 'frequency': the model has no base_motion or harmonic_loads to "
                             "set it on (an unbalance is excited at the spin speed: sweep 'speed')");
    if (md->base_motion.present) md->base_motion.freq = v;
    for (size_t h = 0; h < md->n_harmonic_loads; h++) md->harmonic_loads[h].freq = v;
    return WHIRL_OK;
  }
  return whirl_model_set_number(md, path, v, err);
}

whirl_status whirl_sweep_new(const whirl_sweep_opts *o, whirl_sweep **out, whirl_error *err) {
  *out = NULL;
  if (!o || o->p1.n < 1 || !o->p1.path[0])
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: the first parameter needs a path and n >= 1");
  size_t n1 = o->p1.n, n2 = o->p2.n ? o->p2.n : 1;
  if (n1 > 100000 || n2 > 100000 || n1 * n2 > 10000000)
    return whirl_error_set(err, WHIRL_ELIMIT, NULL, 0, 0, "sweep: %zu x %zu points is more than 10^7", n1, n2);
  whirl_sweep *sw = calloc(1, sizeof *sw);
  if (sw) sw->pt = calloc(n1 * n2, sizeof *sw->pt);
  if (!sw || !sw->pt) {
    free(sw);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "sweep: out of memory");
  }
  sw->kind = o->kind;
  sw->p1 = o->p1;
  sw->p2 = o->p2;
  sw->n1 = n1;
  sw->n2 = n2;
  sw->coord = o->coord;
  sw->probe = o->probe;
  sw->discard = o->discard;
  sw->kappa = o->kappa > 0 ? o->kappa : 0.1;
  sw->strobe_phase = o->strobe_phase;
  sw->samples_per_period = o->samples_per_period > 0 ? o->samples_per_period : 32;
  for (size_t j = 0; j < n2; j++)
    for (size_t i = 0; i < n1; i++) {
      whirl_sweep_point *p = &sw->pt[i + n1 * j];
      p->p1 = whirl_sweep_param_value(&o->p1, i);
      p->p2 = o->p2.n ? whirl_sweep_param_value(&o->p2, j) : 0.0;
      p->lyapunov = NAN;
    }
  sw->stats.n_points = n1 * n2;
  *out = sw;
  return WHIRL_OK;
}

void whirl_sweep_free(whirl_sweep *sw) {
  if (!sw) return;
  for (size_t k = 0; sw->pt && k < sw->n1 * sw->n2; k++) free(sw->pt[k].sec);
  free(sw->pt);
  free(sw);
}

void whirl_sweep_count(whirl_sweep *sw) {
  whirl_sweep_stats *st = &sw->stats;
  st->n_ok = st->n_event = st->n_failed = st->n_chaotic = st->n_lyapunov = 0;
  st->n_steps = 0;
  for (size_t k = 0; k < sw->n1 * sw->n2; k++) {
    const whirl_sweep_point *p = &sw->pt[k];
    if (p->status == WHIRL_SWEEP_PT_OK) st->n_ok++;
    if (p->status == WHIRL_SWEEP_PT_EVENT) st->n_event++;
    if (p->status == WHIRL_SWEEP_PT_FAILED) st->n_failed++;
    if (p->status != WHIRL_SWEEP_PT_PENDING) {
      st->n_steps += p->n_steps;
      if (p->chaotic) st->n_chaotic++;
      if (isfinite(p->lyapunov)) st->n_lyapunov++;
    }
  }
}

/* ---- options ---------------------------------------------------------------- */

static whirl_status check_param(const whirl_model *model, const whirl_sweep_param *p, const char *which,
                                whirl_error *err) {
  if (strnlen(p->path, WHIRL_SWEEP_PATH_MAX) >= WHIRL_SWEEP_PATH_MAX)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: %s: path too long", which);
  if (!isfinite(p->from) || !isfinite(p->to))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: %s '%s': range must be finite", which, p->path);
  if (strcmp(p->path, "speed") == 0 && (p->from < 0 || p->to < 0))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: %s 'speed': speeds must be >= 0", which);
  /* both ends must make a valid model (the range is linear, so the bounds
   * of the validator's simple range checks hold in between) */
  for (int e = 0; e < 2; e++) {
    whirl_model *md = whirl_model_copy(model);
    if (!md) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "sweep: out of memory");
    double sp = 0.0, v = e ? p->to : p->from;
    whirl_status s = set_param(md, p->path, v, &sp, err);
    if (!s && (s = whirl_model_validate(md, err)))
      snprintf(err->message + strlen(err->message), sizeof err->message - strlen(err->message),
               " (with %s = %.6g)", p->path, v);
    whirl_model_free(md);
    if (s) return s;
  }
  return WHIRL_OK;
}

whirl_status whirl_sweep_check(const whirl_model *model, const whirl_sweep_opts *o, whirl_error *err) {
  if (!model || !o) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: NULL argument");
  if (!o->p1.path[0] || o->p1.n < 1)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: a first parameter (path and n >= 1) is required");
  if (o->kind != WHIRL_SWEEP_BIFURCATION && o->kind != WHIRL_SWEEP_CHAOS)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: unknown kind");
  if (!(o->t_end > 0.0) || !isfinite(o->t_end))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: t_end must be > 0");
  if (!(o->discard >= 0.0 && o->discard < 1.0))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: discard must be in [0, 1), got %g", o->discard);
  if (o->kappa < 0.0 || o->kappa >= 1.0 || !isfinite(o->kappa))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: kappa must be in (0, 1), got %g", o->kappa);
  if (o->samples_per_period < 0 || o->samples_per_period > 100000)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: samples per period must be 1..100000");
  if (!isfinite(o->strobe_phase) || !isfinite(o->speed) || o->speed < 0 || !isfinite(o->perturb_rel) ||
      !isfinite(o->perturb_abs) || !(o->lyap_d0 >= 0.0) || o->lyap_periods < 0 || !(o->rtol >= 0.0 && o->rtol < 0.1))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: bad numeric option (phase, speed, perturbation, "
                                                          "d0, periods or rtol)");
  if (o->probe >= model->n_nodes)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: probe node index %zu out of range", o->probe);
  if (o->p2.n && !o->p2.path[0])
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: the second parameter needs a path");
  if (o->p2.n && strcmp(o->p1.path, o->p2.path) == 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: both parameters are '%s'", o->p1.path);
  whirl_status s = check_param(model, &o->p1, "parameter", err);
  if (!s && o->p2.n) s = check_param(model, &o->p2, "second parameter", err);
  return s;
}

/* ---- one point ------------------------------------------------------------------ */

typedef struct sweep_ctx {
  const whirl_model *model;
  const whirl_sweep_opts *o;
  const whirl_system *shared; /* NULL: assemble per point */
  size_t n_full;              /* of the shared (or first) system: the offsets' length */
  whirl_sweep *sw;
} sweep_ctx;

/* The run of one point: model copy with the values set, its system, the
 * filled options.  Released by point_setup_free. */
typedef struct point_setup {
  whirl_model *md;
  whirl_system *own;
  const whirl_system *sys;
  whirl_transient_model_loads *loads;
  whirl_transient_opts to;
  double nu, Te, t1;
  double *off2;
} point_setup;

static void point_setup_free(point_setup *ps) {
  whirl_transient_model_loads_free(ps->loads);
  whirl_system_free(ps->own);
  whirl_model_free(ps->md);
  free(ps->off2);
  memset(ps, 0, sizeof *ps);
}

static whirl_status point_setup_make(const sweep_ctx *c, const whirl_sweep_point *pt, point_setup *ps,
                                     whirl_error *err) {
  const whirl_sweep_opts *o = c->o;
  memset(ps, 0, sizeof *ps);
  ps->md = whirl_model_copy(c->model);
  if (!ps->md) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "sweep: out of memory");
  double speed = -1.0;
  whirl_status s = set_param(ps->md, o->p1.path, pt->p1, &speed, err);
  if (!s && o->p2.n) s = set_param(ps->md, o->p2.path, pt->p2, &speed, err);
  if (!s) s = whirl_model_validate(ps->md, err);
  if (s) return s;
  if (c->shared) ps->sys = c->shared;
  else if ((s = whirl_system_assemble(ps->md, &ps->own, err))) return s;
  else ps->sys = ps->own;
  if (ps->sys->n_full != c->n_full)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: the mesh changes with the parameter (%zu DOFs "
                                                          "instead of %zu): not supported", ps->sys->n_full, c->n_full);
  whirl_transient_opts *to = &ps->to;
  *to = whirl_transient_opts_default();
  if ((s = whirl_transient_opts_from_model(ps->md, ps->sys, to, &ps->loads, err))) return s;
  if (speed < 0.0) speed = o->speed > 0.0 ? o->speed : to->speed0;
  to->spin = WHIRL_SPIN_PRESCRIBED;
  to->speed0 = speed;
  /* excitation frequency: base motion, harmonic load, else the spin */
  int timed = 1;
  if (ps->md->base_motion.present) ps->nu = ps->md->base_motion.freq;
  else if (ps->md->n_harmonic_loads) ps->nu = ps->md->harmonic_loads[0].freq;
  else {
    ps->nu = speed;
    timed = 0;
  }
  if (!(ps->nu > 0.0) || !isfinite(ps->nu))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "sweep: no periodic excitation to strobe (no base_motion, no harmonic_loads, spin "
                           "speed %g rad/s)", speed);
  ps->Te = TWO_PI / ps->nu;
  double n_per = floor(o->t_end / ps->Te + 1e-9);
  if (n_per < 1.0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: t_end %g s is shorter than one excitation period "
                                                          "(%g s)", o->t_end, ps->Te);
  int k = c->sw->samples_per_period;
  if (n_per * k > 2e8) return whirl_error_set(err, WHIRL_ELIMIT, NULL, 0, 0, "sweep: too many samples per run");
  /* on the section at t0 (time-driven excitation) or φ0 (unbalance) */
  to->t0 = timed ? o->strobe_phase / ps->nu : 0.0;
  to->phi0 = timed ? speed * to->t0 : o->strobe_phase;
  to->dt_out = ps->Te / k;
  to->t_end = to->t0 + n_per * ps->Te;
  /* IDA's step floor relative to the excitation period, not to the whole
   * run (the transient's default 1e-12 (t_end - t0)): a run of many periods
   * must still resolve the initial layer that the start on the section
   * excites (seed 002: journal films of ~1e11 N s/m on a 10 kg sleeve, time
   * constant ~2e-11 s, failed at t = 0 with h = hmin = 2e-11 s in a 20 s run). */
  to->min_step = 1e-12 * ps->Te;
  ps->t1 = to->t0 + o->discard * (to->t_end - to->t0) - 1e-9 * to->dt_out;
  to->probes = &o->probe;
  to->n_probes = 1;
  to->store_velocity = 1;
  to->q_offset = o->q_offset;
  if (o->rtol > 0) to->rtol = o->rtol;
  if (o->atol_q > 0) to->atol_q = o->atol_q;
  if (o->atol_v > 0) to->atol_v = o->atol_v;
  if (o->atol_s > 0) to->atol_s = o->atol_s;
  return WHIRL_OK;
}

/* Samples of coordinate d of probe 0 from sample k0 on. */
static const double *coord_ptr(const whirl_trajectory *tr, size_t k0, int d) { return tr->q + 6 * k0 + (size_t)d; }

static size_t first_kept(const whirl_trajectory *tr, double t1) {
  size_t k0 = 0;
  while (k0 < tr->n_samples && tr->t[k0] < t1) k0++;
  return k0;
}

static int run_status(whirl_status s, const whirl_trajectory *tr) {
  if (s || !tr) return WHIRL_SWEEP_PT_FAILED;
  return tr->event.kind == WHIRL_EVENT_ELEMENT ? WHIRL_SWEEP_PT_EVENT : WHIRL_SWEEP_PT_OK;
}

static void point_compute(const sweep_ctx *c, size_t idx, whirl_sweep_point *pt, whirl_error *perr) {
  const whirl_sweep_opts *o = c->o;
  whirl_error err;
  whirl_error_clear(&err);
  point_setup ps;
  whirl_trajectory *tr = NULL, *tr2 = NULL;
  pt->lyapunov = NAN;
  pt->t_stop = NAN;
  pt->n_steps = 0;
  for (int d = 0; d < 2; d++) pt->amp[d] = pt->div[d] = pt->mean[d] = NAN;
  whirl_status s = point_setup_make(c, pt, &ps, &err);
  if (s) {
    pt->status = WHIRL_SWEEP_PT_FAILED;
    goto out;
  }
  s = whirl_transient_solve(ps.sys, &ps.to, &tr, &err);
  pt->status = run_status(s, tr);
  if (tr) {
    pt->n_steps += tr->stats.n_steps;
    pt->t_stop = tr->t[tr->n_samples - 1];
  }
  if (s) goto out;
  size_t k0 = first_kept(tr, ps.t1), n = tr->n_samples - k0;
  if (tr->event.kind != WHIRL_EVENT_NONE && n > 0) n--; /* the event sample is off the grid */
  for (int d = 0; d < 2; d++)
    whirl_chaos_wandering(coord_ptr(tr, k0, d), NULL, n, 6, 0.0, 0.0, &pt->amp[d], NULL, &pt->mean[d]);
  size_t k = (size_t)c->sw->samples_per_period;
  size_t ns = whirl_poincare_sample(tr, 0, k, ps.t1, NULL, 0);
  if (ns) {
    pt->sec = malloc(4 * ns * sizeof *pt->sec);
    if (!pt->sec) {
      s = whirl_error_set(&err, WHIRL_ENOMEM, NULL, 0, 0, "sweep: out of memory");
      pt->status = WHIRL_SWEEP_PT_FAILED;
      goto out;
    }
    pt->n_sec = whirl_poincare_sample(tr, 0, k, ps.t1, pt->sec, ns);
  }
  if (o->kind == WHIRL_SWEEP_CHAOS && pt->status == WHIRL_SWEEP_PT_OK) {
    ps.off2 = calloc(c->n_full, sizeof *ps.off2);
    if (!ps.off2) {
      pt->status = WHIRL_SWEEP_PT_FAILED;
      goto out;
    }
    for (size_t f = 0; f < c->n_full; f++) ps.off2[f] = o->q_offset ? (1.0 + o->perturb_rel) * o->q_offset[f] : 0.0;
    for (int d = 0; d < 2; d++)
      if (whirl_system_dof(ps.sys, o->probe, d) >= 0) ps.off2[6 * o->probe + (size_t)d] += o->perturb_abs;
    ps.to.q_offset = ps.off2;
    s = whirl_transient_solve(ps.sys, &ps.to, &tr2, &err);
    if (tr2) pt->n_steps += tr2->stats.n_steps;
    pt->status = run_status(s, tr2);
    if (s) goto out;
    size_t m = tr2->n_samples < tr->n_samples ? tr2->n_samples : tr->n_samples;
    if (tr2->event.kind != WHIRL_EVENT_NONE && m > 0) m--;
    size_t nn = m > k0 ? m - k0 : 0;
    pt->chaotic = 0;
    for (int d = 0; d < 2; d++) {
      double amp, mean;
      double noise = whirl_chaos_noise_floor(pt->amp[d], pt->mean[d],
                                             ps.to.rtol > 0 ? ps.to.rtol : WHIRL_TRANSIENT_DEFAULT_RTOL,
                                             ps.to.atol_q > 0 ? ps.to.atol_q : WHIRL_TRANSIENT_DEFAULT_ATOL_Q);
      if (whirl_chaos_wandering(coord_ptr(tr, k0, d), coord_ptr(tr2, k0, d), nn, 6, c->sw->kappa, noise, &amp,
                                &pt->div[d], &mean))
        pt->chaotic |= 1 << d;
    }
  }
  if (o->lyapunov_every && pt->status == WHIRL_SWEEP_PT_OK) {
    size_t i = idx % c->sw->n1, j = idx / c->sw->n1;
    if (i % o->lyapunov_every == 0 && j % o->lyapunov_every == 0) {
      long st = 0;
      ps.to.q_offset = o->q_offset;
      int per = o->lyap_periods > 0 ? o->lyap_periods : 1;
      double d0 = o->lyap_d0 > 0 ? o->lyap_d0 : 1e-8;
      s = whirl_lyapunov_largest(ps.sys, &ps.to, per * ps.Te, ps.t1, d0, &pt->lyapunov, &st, &err);
      pt->n_steps += st;
      if (s == WHIRL_EUNSUPPORTED) s = WHIRL_OK; /* recorded as NaN */
      if (s) pt->status = WHIRL_SWEEP_PT_FAILED;
    }
  }
out:
  if (s && perr && perr->code == WHIRL_OK) {
    *perr = err;
    char *m = perr->message;
    size_t used = strlen(m);
    snprintf(m + used, sizeof perr->message - used, " (point %zu: %s = %.6g)", idx, o->p1.path, pt->p1);
    if (o->p2.n) {
      used = strlen(m);
      snprintf(m + used, sizeof perr->message - used, " [%s = %.6g]", o->p2.path, pt->p2);
    }
  }
  whirl_trajectory_free(tr);
  whirl_trajectory_free(tr2);
  point_setup_free(&ps);
}

/* ---- the sweep --------------------------------------------------------------------- */

whirl_status whirl_sweep_run(const whirl_model *model, const whirl_sweep_opts *o, whirl_sweep *sw, whirl_error *err) {
  double t_start = omp_get_wtime();
  whirl_status s = whirl_sweep_check(model, o, err);
  if (s) return s;
  if (!sw || sw->n1 != o->p1.n || sw->n2 != (o->p2.n ? o->p2.n : 1))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: results grid does not match the options");
  sweep_ctx c = {.model = model, .o = o, .sw = sw};
  int reassemble = !keeps_system(o->p1.path) || (o->p2.n && !keeps_system(o->p2.path));
  whirl_system *shared = NULL;
  /* the shared system (or the base model's, for the offsets' length) */
  if ((s = whirl_system_assemble(model, &shared, err))) return s;
  c.n_full = shared->n_full;
  if (!reassemble) c.shared = shared;
  /* a live DOF or a rigid-link slave's (the trajectory records a slave's
   * rigid-body motion): whirl_system_dof alone refuses slave probes */
  size_t pl[2];
  double pc[2];
  if (o->probe >= shared->n_nodes ||
      (whirl_system_dof_terms(shared, 6 * o->probe + WHIRL_DOF_X, pl, pc) == 0 &&
       whirl_system_dof_terms(shared, 6 * o->probe + WHIRL_DOF_Y, pl, pc) == 0)) {
    whirl_system_free(shared);
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: the probe node has no lateral DOFs");
  }
  sw->probe_label = model->nodes[o->probe].id;

  /* the first point's excitation (for the results' header) */
  {
    point_setup ps;
    whirl_error e1;
    whirl_sweep_point p0 = sw->pt[0];
    s = point_setup_make(&c, &p0, &ps, &e1);
    if (!s) {
      sw->excitation_freq = ps.nu;
      sw->t_end_used = ps.to.t_end;
    }
    point_setup_free(&ps);
    if (s) {
      *err = e1;
      whirl_system_free(shared);
      return s;
    }
  }

  size_t total = sw->n1 * sw->n2, n_todo = 0;
  size_t *todo = malloc((total ? total : 1) * sizeof *todo);
  if (!todo) {
    whirl_system_free(shared);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "sweep: out of memory");
  }
  int nr = o->n_ranks > 1 ? o->n_ranks : 1;
  for (size_t k = 0; k < total; k++)
    if ((int)(k % (size_t)nr) == o->rank && !(o->skip && o->skip[k])) todo[n_todo++] = k;

  int nt = o->threads > 0 ? o->threads : omp_get_max_threads();
  if (nt < 1) nt = 1;
  int blas_threads = 0;
  if (openblas_get_num_threads && openblas_set_num_threads) {
    blas_threads = openblas_get_num_threads();
    openblas_set_num_threads(1);
  }
  int stop = 0;
  size_t done = 0;
  whirl_error first_err;
  whirl_error_clear(&first_err);
  long nn = (long)n_todo;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (long q = 0; q < nn; q++) {
    int stopped;
#pragma omp atomic read
    stopped = stop;
    if (stopped) continue;
    size_t idx = todo[q];
    whirl_sweep_point *pt = &sw->pt[idx];
    whirl_error e;
    whirl_error_clear(&e);
    point_compute(&c, idx, pt, &e);
#pragma omp critical(whirl_sweep_point_done)
    {
      if (e.code && !first_err.code) first_err = e;
      if (!stop && o->on_point && o->on_point(idx, pt, o->on_point_ctx)) stop = 1;
      done++;
    }
    if (o->progress && omp_get_thread_num() == 0) {
      size_t d;
#pragma omp atomic read
      d = done;
      o->progress(d, n_todo, o->progress_ctx);
    }
  }
  if (blas_threads > 0) openblas_set_num_threads(blas_threads);
  free(todo);
  whirl_system_free(shared);
  sw->stats.n_computed = done;
  sw->stats.n_skipped = total - n_todo;
  sw->stats.reassemble = reassemble;
  sw->stats.threads = nt;
  whirl_sweep_count(sw);
  sw->stats.seconds = omp_get_wtime() - t_start;
  if (o->progress) o->progress(done, n_todo, o->progress_ctx);
  if (stop) return whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "sweep: stopped after %zu points", done);
  /* a point's failure is in its status; the first message is kept for the caller */
  if (first_err.code && err) {
    whirl_error_clear(err);
    *err = first_err;
    err->code = WHIRL_OK;
  }
  return WHIRL_OK;
}

whirl_status whirl_sweep_point_trajectory(const whirl_model *model, const whirl_sweep_opts *o, size_t index,
                                          whirl_trajectory **tr, double *t1, double *excitation_freq,
                                          whirl_error *err) {
  *tr = NULL;
  whirl_status s = whirl_sweep_check(model, o, err);
  if (s) return s;
  whirl_sweep *sw = NULL;
  if ((s = whirl_sweep_new(o, &sw, err))) return s;
  if (index >= sw->n1 * sw->n2) {
    whirl_sweep_free(sw);
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "sweep: point %zu out of range", index);
  }
  whirl_system *base = NULL;
  if ((s = whirl_system_assemble(model, &base, err))) {
    whirl_sweep_free(sw);
    return s;
  }
  sweep_ctx c = {.model = model, .o = o, .sw = sw, .n_full = base->n_full};
  int reassemble = !keeps_system(o->p1.path) || (o->p2.n && !keeps_system(o->p2.path));
  if (!reassemble) c.shared = base;
  point_setup ps;
  s = point_setup_make(&c, &sw->pt[index], &ps, err);
  if (!s) {
    s = whirl_transient_solve(ps.sys, &ps.to, tr, err);
    if (t1) *t1 = ps.t1;
    if (excitation_freq) *excitation_freq = ps.nu;
  }
  point_setup_free(&ps);
  whirl_system_free(base);
  whirl_sweep_free(sw);
  return s;
}

/* ---- one point as text (journal, MPI gather) ---------------------------------------- */

static int append(char **buf, size_t *len, size_t *cap, const char *fmt, double v) {
  char tmp[40];
  int n = snprintf(tmp, sizeof tmp, fmt, v);
  if (n < 0) return -1;
  if (*len + (size_t)n + 2 > *cap) {
    size_t nc = 2 * (*cap + (size_t)n + 2);
    char *nb = realloc(*buf, nc);
    if (!nb) return -1;
    *buf = nb;
    *cap = nc;
  }
  memcpy(*buf + *len, tmp, (size_t)n + 1);
  *len += (size_t)n;
  return 0;
}

whirl_status whirl_sweep_point_format(size_t index, const whirl_sweep_point *pt, char **line, whirl_error *err) {
  size_t cap = 256 + 100 * pt->n_sec, len = 0;
  char *b = malloc(cap);
  if (!b) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "sweep: out of memory");
  len = (size_t)snprintf(b, cap, "%zu %d", index, pt->status);
  int bad = 0;
  bad |= append(&b, &len, &cap, " %.17g", pt->p1);
  bad |= append(&b, &len, &cap, " %.17g", pt->p2);
  bad |= append(&b, &len, &cap, " %.0f", (double)pt->chaotic);
  const double v[] = {pt->amp[0], pt->amp[1], pt->div[0], pt->div[1], pt->mean[0], pt->mean[1], pt->lyapunov,
                      pt->t_stop};
  for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) bad |= append(&b, &len, &cap, " %.17g", v[k]);
  bad |= append(&b, &len, &cap, " %.0f", (double)pt->n_steps);
  bad |= append(&b, &len, &cap, " %.0f", (double)pt->n_sec);
  for (size_t k = 0; k < 4 * pt->n_sec; k++) bad |= append(&b, &len, &cap, " %.17g", pt->sec[k]);
  if (bad) {
    free(b);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "sweep: out of memory");
  }
  *line = b;
  return WHIRL_OK;
}

static int next_double(const char **p, double *v) {
  char *end = NULL;
  *v = strtod(*p, &end);
  if (end == *p) return -1;
  *p = end;
  return 0;
}

whirl_status whirl_sweep_point_parse(whirl_sweep *sw, const char *line, size_t *index, whirl_error *err) {
  const char *p = line;
  double v[16];
  for (int k = 0; k < 15; k++)
    if (next_double(&p, &v[k])) return whirl_error_set(err, WHIRL_EPARSE, NULL, 0, 0, "sweep: short point line");
  size_t total = sw->n1 * sw->n2;
  if (!(v[0] >= 0 && v[0] < (double)total && v[0] == floor(v[0])) || !(v[1] >= 1 && v[1] <= 3) ||
      !(v[14] >= 0 && v[14] <= 1e9 && v[14] == floor(v[14])))
    return whirl_error_set(err, WHIRL_EPARSE, NULL, 0, 0, "sweep: bad point index, status or count");
  size_t idx = (size_t)v[0], ns = (size_t)v[14];
  whirl_sweep_point *pt = &sw->pt[idx];
  if (v[2] != pt->p1 || v[3] != pt->p2)
    return whirl_error_set(err, WHIRL_EPARSE, NULL, 0, 0, "sweep: point %zu has other parameter values", idx);
  double *sec = ns ? malloc(4 * ns * sizeof *sec) : NULL;
  if (ns && !sec) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "sweep: out of memory");
  for (size_t k = 0; k < 4 * ns; k++)
    if (next_double(&p, &sec[k])) {
      free(sec);
      return whirl_error_set(err, WHIRL_EPARSE, NULL, 0, 0, "sweep: point %zu: short section data", idx);
    }
  while (*p == ' ' || *p == '\n' || *p == '\r') p++;
  if (*p) {
    free(sec);
    return whirl_error_set(err, WHIRL_EPARSE, NULL, 0, 0, "sweep: point %zu: trailing text", idx);
  }
  free(pt->sec);
  pt->status = (int)v[1];
  pt->chaotic = (int)v[4];
  pt->amp[0] = v[5];
  pt->amp[1] = v[6];
  pt->div[0] = v[7];
  pt->div[1] = v[8];
  pt->mean[0] = v[9];
  pt->mean[1] = v[10];
  pt->lyapunov = v[11];
  pt->t_stop = v[12];
  pt->n_steps = (long)v[13];
  pt->n_sec = ns;
  pt->sec = sec;
  if (index) *index = idx;
  return WHIRL_OK;
}
