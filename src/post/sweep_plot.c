/* whirl: plots of sweeps through the plot API (include/whirl/plot.h):
 * bifurcation diagram (Poincaré points vs the parameter), chaos map (one
 * cell per grid point, categories with a legend), amplitude map with level
 * contours (marching squares over the cell centres), Poincaré map.
 * Writers only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/plot.h"
#include "whirl/sweep.h"

#define FIG_W 520.0
#define FIG_H 400.0
#define N_LEVELS 6 /* amplitude contour levels */

typedef struct len_unit {
  double scale;
  const char *name;
} len_unit;

static len_unit pick_unit(double max_m) {
  if (max_m >= 1e-3) return (len_unit){1e3, "mm"};
  if (max_m >= 1e-6 || max_m == 0.0) return (len_unit){1e6, "µm"};
  if (max_m >= 1e-9) return (len_unit){1e9, "nm"}; /* seed 002: journals move ~1e-7 m */
  return (len_unit){1.0, "m"};
}


static double coord_of(const double *sec4, whirl_sweep_coord c) {
  return c == WHIRL_SWEEP_COORD_X ? sec4[0] : c == WHIRL_SWEEP_COORD_Y ? sec4[1] : hypot(sec4[0], sec4[1]);
}
static double coord_vel(const double *sec4, whirl_sweep_coord c) {
  if (c == WHIRL_SWEEP_COORD_X) return sec4[2];
  if (c == WHIRL_SWEEP_COORD_Y) return sec4[3];
  double r = hypot(sec4[0], sec4[1]);
  return r > 0 ? (sec4[0] * sec4[2] + sec4[1] * sec4[3]) / r : 0.0;
}
static const char *coord_label(whirl_sweep_coord c) {
  return c == WHIRL_SWEEP_COORD_X ? "x" : c == WHIRL_SWEEP_COORD_Y ? "y" : "r";
}

whirl_status whirl_sweep_plot_bifurcation(const whirl_sweep *sw, const char *path, whirl_error *err) {
  size_t total = 0;
  double vmax = 0.0;
  for (size_t k = 0; k < sw->n1 * sw->n2; k++) {
    total += sw->pt[k].n_sec;
    for (size_t m = 0; m < sw->pt[k].n_sec; m++) vmax = fmax(vmax, fabs(coord_of(sw->pt[k].sec + 4 * m, sw->coord)));
  }
  len_unit u = pick_unit(vmax);
  whirl_plot *p = whirl_plot_new(FIG_W, FIG_H, 1);
  double *x = malloc((total ? total : 1) * sizeof *x), *y = malloc((total ? total : 1) * sizeof *y);
  whirl_status s = (!x || !y) ? WHIRL_ENOMEM : WHIRL_OK;
  if (p && !s) {
    char yl[96], title[320];
    snprintf(yl, sizeof yl, "%s at node %ld, Poincaré section [%s]", coord_label(sw->coord), sw->probe_label,
             u.name);
    snprintf(title, sizeof title, "bifurcation diagram: %s (section at phase %.3g rad, last %.0f %% of each run)",
             sw->p1.path, sw->strobe_phase, 100.0 * (1.0 - sw->discard));
    s = whirl_plot_title(p, title);
    if (!s) s = whirl_plot_axes(p, 0, sw->p1.path, yl, WHIRL_PLOT_GRID);
    for (size_t j = 0; j < sw->n2 && !s; j++) {
      size_t n = 0;
      for (size_t i = 0; i < sw->n1; i++) {
        const whirl_sweep_point *pt = &sw->pt[i + sw->n1 * j];
        for (size_t m = 0; m < pt->n_sec; m++) {
          x[n] = pt->p1;
          y[n] = u.scale * coord_of(pt->sec + 4 * m, sw->coord);
          n++;
        }
      }
      char lab[160];
      snprintf(lab, sizeof lab, "%s = %.4g", sw->p2.path, sw->n2 > 1 ? sw->pt[sw->n1 * j].p2 : 0.0);
      whirl_plot_style st = {.color = sw->n2 > 1 ? whirl_plot_palette((int)j) : whirl_plot_rgb(0, 0, 0),
                             .marker = WHIRL_PLOT_MARKER_DOT,
                             .marker_size = 1.5,
                             .label = sw->n2 > 1 && sw->n2 <= 8 ? lab : NULL};
      s = whirl_plot_scatter(p, 0, x, y, NULL, n, &st);
    }
    if (!s && sw->n2 > 1 && sw->n2 <= 8) s = whirl_plot_legend(p, 0, WHIRL_PLOT_OUTSIDE);
  }
  free(x);
  free(y);
  return whirl_plot_save_free(p, s, path, err);
}

/* categories of the chaos map */
enum { CAT_REGULAR = 0, CAT_X, CAT_Y, CAT_BOTH, CAT_EVENT, CAT_FAILED, N_CAT };
static const char *const cat_name[N_CAT] = {"regular", "chaotic in x", "chaotic in y", "chaotic in x and y",
                                             "element event", "failed"};

static void grid_extent(const whirl_sweep *sw, double *x0, double *x1, double *y0, double *y1) {
  /* cells centred on the values */
  double d1 = sw->n1 > 1 ? (sw->p1.to - sw->p1.from) / (double)(sw->n1 - 1) : fmax(fabs(sw->p1.from), 1.0) * 0.1;
  double d2 = sw->n2 > 1 ? (sw->p2.to - sw->p2.from) / (double)(sw->n2 - 1) : 1.0;
  *x0 = sw->p1.from - 0.5 * d1;
  *x1 = sw->p1.from + ((double)sw->n1 - 0.5) * d1;
  double base2 = sw->p2.n ? sw->p2.from : 0.0;
  *y0 = base2 - 0.5 * d2;
  *y1 = base2 + ((double)sw->n2 - 0.5) * d2;
}

whirl_status whirl_sweep_plot_chaos(const whirl_sweep *sw, const char *path, whirl_error *err) {
  size_t n = sw->n1 * sw->n2;
  double *z = malloc(n * sizeof *z);
  whirl_plot *p = whirl_plot_new(FIG_W + 120, FIG_H, 1);
  whirl_status s = z ? WHIRL_OK : WHIRL_ENOMEM;
  if (p && !s) {
    for (size_t k = 0; k < n; k++) {
      const whirl_sweep_point *pt = &sw->pt[k];
      int c = pt->status == WHIRL_SWEEP_PT_OK       ? (pt->chaotic & 3)
              : pt->status == WHIRL_SWEEP_PT_EVENT  ? CAT_EVENT
              : pt->status == WHIRL_SWEEP_PT_FAILED ? CAT_FAILED
                                                    : -1;
      z[k] = c < 0 ? NAN : (double)c;
    }
    double x0, x1, y0, y1;
    grid_extent(sw, &x0, &x1, &y0, &y1);
    char title[200];
    snprintf(title, sizeof title, "chaos map (wandering trajectories, κ = %.3g, last %.0f %% of each run)", sw->kappa,
             100.0 * (1.0 - sw->discard));
    s = whirl_plot_title(p, title);
    if (!s) s = whirl_plot_axes(p, 0, sw->p1.path, sw->p2.n ? sw->p2.path : "", WHIRL_PLOT_TIGHT);
    if (!s) s = whirl_plot_colorbar(p, 0, WHIRL_PLOT_VIRIDIS, 0.0, (double)(N_CAT - 1), NULL, WHIRL_PLOT_NO_COLORBAR);
    if (!s) s = whirl_plot_heatmap(p, 0, z, sw->n1, sw->n2, x0, x1, y0, y1);
    for (int c = 0; c < N_CAT && !s; c++) {
      whirl_plot_style st = {.color = whirl_plot_cmap_eval(WHIRL_PLOT_VIRIDIS, (double)c / (N_CAT - 1)),
                             .width = -1,
                             .marker = WHIRL_PLOT_MARKER_SQUARE,
                             .label = cat_name[c]};
      s = whirl_plot_scatter(p, 0, NULL, NULL, NULL, 0, &st);
    }
    if (!s) s = whirl_plot_legend(p, 0, WHIRL_PLOT_OUTSIDE);
  }
  free(z);
  return whirl_plot_save_free(p, s, path, err);
}

/* Marching squares over the cell centres: segments of the level-c line of
 * v (n1 x n2) appended to xs, ys with a NaN break after each segment. */
static size_t contour_level(const double *v, size_t n1, size_t n2, const double *gx, const double *gy, double c,
                            double *xs, double *ys, size_t at) {
  for (size_t j = 0; j + 1 < n2; j++)
    for (size_t i = 0; i + 1 < n1; i++) {
      double a[4] = {v[i + n1 * j], v[i + 1 + n1 * j], v[i + 1 + n1 * (j + 1)], v[i + n1 * (j + 1)]};
      double px[4] = {gx[i], gx[i + 1], gx[i + 1], gx[i]}, py[4] = {gy[j], gy[j], gy[j + 1], gy[j + 1]};
      if (!isfinite(a[0]) || !isfinite(a[1]) || !isfinite(a[2]) || !isfinite(a[3])) continue;
      double cx[4], cy[4];
      int m = 0;
      for (int e = 0; e < 4; e++) {
        int f = (e + 1) & 3;
        if ((a[e] < c) != (a[f] < c)) {
          double t = (c - a[e]) / (a[f] - a[e]);
          cx[m] = px[e] + t * (px[f] - px[e]);
          cy[m] = py[e] + t * (py[f] - py[e]);
          m++;
        }
      }
      /* 2 crossings: one segment; 4 (saddle): pair them edge by edge */
      for (int q = 0; q + 1 < m; q += 2) {
        xs[at] = cx[q];
        ys[at] = cy[q];
        xs[at + 1] = cx[q + 1];
        ys[at + 1] = cy[q + 1];
        xs[at + 2] = ys[at + 2] = NAN;
        at += 3;
      }
    }
  return at;
}

whirl_status whirl_sweep_plot_amplitude(const whirl_sweep *sw, const char *path, whirl_error *err) {
  size_t n = sw->n1 * sw->n2;
  double vmax = 0.0;
  for (size_t k = 0; k < n; k++) vmax = fmax(vmax, fmax(sw->pt[k].amp[0], sw->pt[k].amp[1]));
  len_unit u = pick_unit(vmax);
  double *z = malloc(n * sizeof *z), *gx = malloc(sw->n1 * sizeof *gx), *gy = malloc(sw->n2 * sizeof *gy);
  size_t cap = 6 * n * N_LEVELS + 1;
  double *xs = malloc(cap * sizeof *xs), *ys = malloc(cap * sizeof *ys);
  whirl_plot *p = whirl_plot_new(FIG_W + 60, FIG_H, 1);
  whirl_status s = (z && gx && gy && xs && ys) ? WHIRL_OK : WHIRL_ENOMEM;
  if (p && !s) {
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = 0; k < n; k++) {
      const whirl_sweep_point *pt = &sw->pt[k];
      z[k] = pt->status == WHIRL_SWEEP_PT_OK ? u.scale * fmax(pt->amp[0], pt->amp[1]) : NAN;
      if (isfinite(z[k])) {
        lo = fmin(lo, z[k]);
        hi = fmax(hi, z[k]);
      }
    }
    for (size_t i = 0; i < sw->n1; i++) gx[i] = sw->pt[i].p1;
    for (size_t j = 0; j < sw->n2; j++) gy[j] = sw->pt[sw->n1 * j].p2;
    double x0, x1, y0, y1;
    grid_extent(sw, &x0, &x1, &y0, &y1);
    char cl[64];
    snprintf(cl, sizeof cl, "max(A_x, A_y) [%s]", u.name);
    s = whirl_plot_title(p, "amplitude ½ (max - min) over the kept part of each run, with level contours");
    if (!s) s = whirl_plot_axes(p, 0, sw->p1.path, sw->p2.n ? sw->p2.path : "", WHIRL_PLOT_TIGHT);
    if (!s) s = whirl_plot_colorbar(p, 0, WHIRL_PLOT_VIRIDIS, NAN, NAN, cl, 0);
    if (!s) s = whirl_plot_heatmap(p, 0, z, sw->n1, sw->n2, x0, x1, y0, y1);
    if (!s && sw->n1 > 1 && sw->n2 > 1 && hi > lo) {
      size_t at = 0;
      for (int l = 1; l <= N_LEVELS; l++)
        at = contour_level(z, sw->n1, sw->n2, gx, gy, lo + (hi - lo) * l / (N_LEVELS + 1.0), xs, ys, at);
      whirl_plot_style st = {.color = whirl_plot_rgb(1, 1, 1), .width = 0.8};
      s = whirl_plot_line(p, 0, xs, ys, at, &st);
    }
  }
  free(z);
  free(gx);
  free(gy);
  free(xs);
  free(ys);
  return whirl_plot_save_free(p, s, path, err);
}

whirl_status whirl_poincare_plot(const double *sec, size_t n, whirl_sweep_coord coord, const char *title,
                                 const char *path, whirl_error *err) {
  double vmax = 0.0, wmax = 0.0;
  for (size_t k = 0; k < n; k++) {
    vmax = fmax(vmax, fabs(coord_of(sec + 4 * k, coord)));
    wmax = fmax(wmax, fabs(coord_vel(sec + 4 * k, coord)));
  }
  len_unit u = pick_unit(vmax), w = pick_unit(wmax);
  double *x = malloc((n ? n : 1) * sizeof *x), *y = malloc((n ? n : 1) * sizeof *y);
  whirl_plot *p = whirl_plot_new(FIG_W, FIG_W * 0.8, 1);
  whirl_status s = (x && y) ? WHIRL_OK : WHIRL_ENOMEM;
  if (p && !s) {
    for (size_t k = 0; k < n; k++) {
      x[k] = u.scale * coord_of(sec + 4 * k, coord);
      y[k] = w.scale * coord_vel(sec + 4 * k, coord);
    }
    char xl[64], yl[64];
    snprintf(xl, sizeof xl, "%s [%s]", coord_label(coord), u.name);
    snprintf(yl, sizeof yl, "d%s/dt [%s/s]", coord_label(coord), w.name);
    s = whirl_plot_title(p, title);
    if (!s) s = whirl_plot_axes(p, 0, xl, yl, WHIRL_PLOT_GRID);
    whirl_plot_style st = {.color = whirl_plot_rgb(0, 0, 0), .marker = WHIRL_PLOT_MARKER_CIRCLE, .marker_size = 2.5};
    if (!s) s = whirl_plot_scatter(p, 0, x, y, NULL, n, &st);
  }
  free(x);
  free(y);
  return whirl_plot_save_free(p, s, path, err);
}
