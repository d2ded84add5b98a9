/* whirl: plots of trajectories and spectrograms through the plot API
 * (include/whirl/plot.h): orbits, speed vs time, radial vibration with its
 * envelope vs time and vs speed, and the spectrogram heat map of a
 * run-down.  Writers only; long histories are thinned to at most
 * MAX_LINE_POINTS points per line (every k-th sample) to keep vector files
 * small, which is stated in the axis label when it happens. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/plot.h"
#include "whirl/spectrum.h"
#include "whirl/transient.h"
#include "whirl/units.h"

#define FIG_W 520.0           /* figure width [pt] */
#define MAX_LINE_POINTS 40000 /* points per plotted line */
#define ENVELOPE_WINDOWS 600  /* envelope resolution over the run */
#define SPECTROGRAM_DECADES 4 /* colour range of the spectrogram (80 dB) */
#define WATERFALL_CELLS 400   /* speed cells of the waterfall heat map */

typedef struct len_unit {
  double scale;     /* plotted value per metre */
  const char *name; /* "µm" or "mm" */
} len_unit;

static len_unit pick_unit(double max_m) {
  len_unit u = {1e6, "µm"};
  if (max_m >= 1e-3) u = (len_unit){1e3, "mm"};
  return u;
}


static void probe_title(const whirl_trajectory *tr, size_t p, char *buf, size_t n) {
  if (tr->probe_label[p] == WHIRL_NODE_GENERATED) snprintf(buf, n, "mesh node at z = %.4g m", tr->probe_z[p]);
  else snprintf(buf, n, "node %ld", tr->probe_label[p]);
}

static size_t stride_for(size_t n) { return n > MAX_LINE_POINTS ? (n + MAX_LINE_POINTS - 1) / MAX_LINE_POINTS : 1; }

static whirl_status check_tr(const whirl_trajectory *tr, const char *path, whirl_error *err) {
  if (!tr || !path || tr->n_samples == 0) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "nothing to plot");
  return WHIRL_OK;
}

static double max_radial(const whirl_trajectory *tr) {
  double m = 0.0;
  for (size_t k = 0; k < tr->n_samples; k++)
    for (size_t p = 0; p < tr->n_probes; p++) {
      const double *q = tr->q + k * 6 * tr->n_probes + 6 * p, *q0 = tr->q_operating + 6 * p;
      m = fmax(m, fmax(fabs(q[0] - q0[0]), fabs(q[1] - q0[1])));
    }
  return m;
}

whirl_status whirl_trajectory_plot_orbit(const whirl_trajectory *tr, const char *path, whirl_error *err) {
  whirl_status s = check_tr(tr, path, err);
  if (s) return s;
  len_unit u = pick_unit(max_radial(tr));
  size_t st = stride_for(tr->n_samples), m = (tr->n_samples + st - 1) / st;
  double *x = malloc(m * sizeof *x), *y = malloc(m * sizeof *y);
  whirl_plot *p = whirl_plot_new(FIG_W, FIG_W, 1);
  if (!x || !y || !p) {
    whirl_plot_free(p);
    p = NULL;
    goto out;
  }
  char xl[64], yl[64], title[128];
  snprintf(xl, sizeof xl, "x - x₀ [%s]", u.name);
  snprintf(yl, sizeof yl, "y - y₀ [%s]", u.name);
  snprintf(title, sizeof title, "orbits, %.4g to %.4g s%s", tr->t[0], tr->t[tr->n_samples - 1],
           tr->linearized ? " (linearised model)" : "");
  s = whirl_plot_title(p, title);
  if (!s) s = whirl_plot_axes(p, 0, xl, yl, WHIRL_PLOT_EQUAL_ASPECT | WHIRL_PLOT_GRID);
  for (size_t pr = 0; pr < tr->n_probes && !s; pr++) {
    size_t j = 0;
    for (size_t k = 0; k < tr->n_samples; k += st, j++) {
      const double *q = tr->q + k * 6 * tr->n_probes + 6 * pr, *q0 = tr->q_operating + 6 * pr;
      x[j] = u.scale * (q[0] - q0[0]);
      y[j] = u.scale * (q[1] - q0[1]);
    }
    char lab[64];
    probe_title(tr, pr, lab, sizeof lab);
    whirl_plot_style sty = {.width = 0.6, .label = lab};
    s = whirl_plot_line(p, 0, x, y, j, &sty);
  }
  if (!s && tr->n_probes > 1) s = whirl_plot_legend(p, 0, WHIRL_PLOT_OUTSIDE);
out:
  free(x);
  free(y);
  return whirl_plot_save_free(p, s, path, err);
}

whirl_status whirl_trajectory_plot_speed(const whirl_trajectory *tr, const char *path, whirl_error *err) {
  whirl_status s = check_tr(tr, path, err);
  if (s) return s;
  size_t st = stride_for(tr->n_samples), m = (tr->n_samples + st - 1) / st;
  double *t = malloc(m * sizeof *t), *w = malloc(m * sizeof *w);
  whirl_plot *p = whirl_plot_new(FIG_W, 300, 1);
  if (!t || !w || !p) {
    whirl_plot_free(p);
    p = NULL;
    goto out;
  }
  size_t j = 0;
  for (size_t k = 0; k < tr->n_samples; k += st, j++) {
    t[j] = tr->t[k];
    w[j] = tr->speed[k];
  }
  s = whirl_plot_title(p, "spin speed");
  if (!s) s = whirl_plot_axes(p, 0, "time [s]", "speed [rad/s]", WHIRL_PLOT_GRID);
  if (!s) s = whirl_plot_line(p, 0, t, w, j, NULL);
  if (!s && tr->event.kind != WHIRL_EVENT_NONE) {
    whirl_plot_style ev = {.color = whirl_plot_palette(1), .dash = WHIRL_PLOT_DASHED, .label = tr->event.what};
    s = whirl_plot_vline(p, 0, tr->event.t, &ev);
    if (!s) s = whirl_plot_legend(p, 0, WHIRL_PLOT_BEST);
  }
out:
  free(t);
  free(w);
  return whirl_plot_save_free(p, s, path, err);
}

whirl_status whirl_trajectory_plot_envelope(const whirl_trajectory *tr, const char *path, whirl_error *err) {
  whirl_status s = check_tr(tr, path, err);
  if (s) return s;
  len_unit u = pick_unit(max_radial(tr));
  size_t n = tr->n_samples, st = stride_for(n), m = (n + st - 1) / st;
  size_t win = n / ENVELOPE_WINDOWS > 0 ? n / ENVELOPE_WINDOWS : 1, nw = (n + win - 1) / win;
  double *t = malloc(m * sizeof *t), *r = malloc(n * sizeof *r), *rs = malloc(m * sizeof *rs);
  double *env = malloc(nw * sizeof *env), *tm = malloc(nw * sizeof *tm), *wm = malloc(nw * sizeof *wm);
  whirl_plot *p = whirl_plot_new(FIG_W, 480, 2);
  if (!t || !r || !rs || !env || !tm || !wm || !p) {
    whirl_plot_free(p);
    p = NULL;
    goto out;
  }
  char yl[64];
  snprintf(yl, sizeof yl, "radial vibration [%s]", u.name);
  s = whirl_plot_title(p, tr->linearized ? "radial vibration and envelope (linearised model)"
                                         : "radial vibration and envelope");
  if (!s) s = whirl_plot_axes(p, 0, "time [s]", yl, WHIRL_PLOT_GRID);
  if (!s) s = whirl_plot_axes(p, 1, "speed [rad/s]", yl, WHIRL_PLOT_GRID);
  for (size_t pr = 0; pr < tr->n_probes && !s; pr++) {
    char lab[64];
    probe_title(tr, pr, lab, sizeof lab);
    if ((s = whirl_trajectory_radial(tr, pr, r, err))) break;
    size_t j = 0;
    for (size_t k = 0; k < n; k += st, j++) {
      t[j] = tr->t[k];
      rs[j] = u.scale * r[k];
    }
    if ((s = whirl_trajectory_envelope(tr, pr, win, env, tm, wm, err))) break;
    for (size_t k = 0; k < nw; k++) env[k] *= u.scale;
    whirl_rgba c = whirl_plot_palette((int)pr);
    whirl_plot_style thin = {.color = {c.r, c.g, c.b, 0.35}, .width = 0.4};
    whirl_plot_style thick = {.color = c, .width = 1.4, .label = lab};
    if (!s) s = whirl_plot_line(p, 0, t, rs, j, &thin);
    if (!s) s = whirl_plot_line(p, 0, tm, env, nw, &thick);
    if (!s) s = whirl_plot_line(p, 1, wm, env, nw, &thick);
  }
  if (!s) s = whirl_plot_legend(p, 0, WHIRL_PLOT_BEST);
out:
  free(t);
  free(r);
  free(rs);
  free(env);
  free(tm);
  free(wm);
  return whirl_plot_save_free(p, s, path, err);
}

whirl_status whirl_spectrogram_plot(const whirl_spectrogram *sg, int by_speed, double f_max, double scale,
                                    const char *amp_unit, const char *path, whirl_error *err) {
  if (!sg || !path || sg->n_seg == 0) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "nothing to plot");
  int have_speed = isfinite(sg->speed[0]);
  if (by_speed && !have_speed) by_speed = 0;
  size_t nf = sg->n_freq;
  if (f_max > 0.0) {
    nf = (size_t)floor(f_max / sg->df) + 1;
    if (nf > sg->n_freq) nf = sg->n_freq;
  }
  if (nf < 2) nf = sg->n_freq < 2 ? sg->n_freq : 2;
  whirl_status s = WHIRL_OK;
  whirl_plot *p = whirl_plot_new(FIG_W, 380, 1);
  size_t cells = sg->n_seg * nf;
  double *z = malloc(cells * sizeof *z), *xs = NULL, *line_x = NULL, *line_y = NULL;
  if (!p || !z) {
    whirl_plot_free(p);
    p = NULL;
    goto out;
  }
  /* log colour scale over SPECTROGRAM_DECADES below the largest amplitude
   * (lower values take the end colour); non-positive ones are left out */
  double zmax = 0.0;
  for (size_t g = 0; g < sg->n_seg; g++)
    for (size_t j = 0; j < nf; j++) {
      double a = scale * sg->amp[g * sg->n_freq + j];
      z[j * sg->n_seg + g] = a > 0.0 ? a : NAN; /* heat map rows are frequencies */
      if (a > zmax) zmax = a;
    }
  char cl[64];
  snprintf(cl, sizeof cl, "amplitude [%s]", amp_unit ? amp_unit : "");
  s = whirl_plot_title(p, by_speed ? "waterfall of the run-down (spectrogram vs speed)" : "spectrogram");
  if (!s) s = whirl_plot_axes(p, 0, by_speed ? "speed [rad/s]" : "time [s]", "frequency [Hz]", WHIRL_PLOT_TIGHT);
  if (!s)
    s = whirl_plot_colorbar(p, 0, WHIRL_PLOT_VIRIDIS, zmax > 0.0 ? zmax * pow(10.0, -SPECTROGRAM_DECADES) : NAN,
                            zmax > 0.0 ? zmax : NAN, cl, WHIRL_PLOT_LOGC);
  double fmax_plot = (double)(nf - 1) * sg->df;
  if (!s && !by_speed) {
    double dt_seg = sg->n_seg > 1 ? sg->t[1] - sg->t[0] : 1.0;
    s = whirl_plot_heatmap(p, 0, z, sg->n_seg, nf, sg->t[0] - 0.5 * dt_seg, sg->t[sg->n_seg - 1] + 0.5 * dt_seg,
                           -0.5 * sg->df, fmax_plot + 0.5 * sg->df);
  } else if (!s) {
    /* the segments' speeds are not evenly spaced (a run-down slows
     * exponentially): resample onto WATERFALL_CELLS even speed cells, each
     * showing the segment of nearest speed */
    double smin = INFINITY, smax = -INFINITY;
    for (size_t g = 0; g < sg->n_seg; g++) {
      smin = fmin(smin, sg->speed[g]);
      smax = fmax(smax, sg->speed[g]);
    }
    size_t nx = WATERFALL_CELLS;
    if (!(smax > smin)) nx = 1;
    xs = malloc(nx * nf * sizeof *xs);
    if (!xs) {
      s = WHIRL_ENOMEM;
      goto out;
    }
    double ds = nx > 1 ? (smax - smin) / (double)(nx - 1) : 1.0;
    for (size_t i = 0; i < nx; i++) {
      double sc = smin + (double)i * ds;
      size_t best = 0;
      for (size_t g = 1; g < sg->n_seg; g++)
        if (fabs(sg->speed[g] - sc) < fabs(sg->speed[best] - sc)) best = g;
      for (size_t j = 0; j < nf; j++) xs[j * nx + i] = z[j * sg->n_seg + best];
    }
    s = whirl_plot_heatmap(p, 0, xs, nx, nf, smin - 0.5 * ds, smax + 0.5 * ds, -0.5 * sg->df, fmax_plot + 0.5 * sg->df);
  }
  if (!s && have_speed) {
    /* the 1X line: spin frequency Ω / 2π */
    line_x = malloc(sg->n_seg * sizeof *line_x);
    line_y = malloc(sg->n_seg * sizeof *line_y);
    if (!line_x || !line_y) {
      s = WHIRL_ENOMEM;
      goto out;
    }
    for (size_t g = 0; g < sg->n_seg; g++) {
      line_x[g] = by_speed ? sg->speed[g] : sg->t[g];
      double f1 = sg->speed[g] / (2 * WHIRL_PI);
      line_y[g] = f1 <= fmax_plot ? f1 : NAN;
    }
    whirl_plot_style one = {.color = {1.0, 1.0, 1.0, 0.9}, .width = 0.8, .dash = WHIRL_PLOT_DASHED, .label = "1X"};
    s = whirl_plot_line(p, 0, line_x, line_y, sg->n_seg, &one);
    if (!s) s = whirl_plot_legend(p, 0, WHIRL_PLOT_NE);
  }
out:
  free(z);
  free(xs);
  free(line_x);
  free(line_y);
  return whirl_plot_save_free(p, s, path, err);
}
