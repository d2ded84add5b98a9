/* Figures of validation/seed000 (run.sh builds this against libwhirl).
 *
 *   seed000_figs pair MODEL W Q OUT.png TITLE
 *       one run of the chaos sweep's first trajectory (whirl_sweep_point_trajectory,
 *       the same set-up as `whirl sweep --kind chaos`: T = 200, kept part after
 *       2/3, 64 samples a period, start x = y = 1e-8) at excitation frequency W and
 *       amplitude Q: (a) phase portrait y' vs y, (b) hysteresis loop z2 vs y (the
 *       Bouc-Wen state recorded by the transient), (c) Poincaré map (y, y' once
 *       per excitation period), (d) amplitude spectrum of y (Hann) - all over the
 *       kept part [t1, T] (a run ended by an event: over what was computed).
 *   seed000_figs map SWEEP.csv XLABEL OUT.png TITLE
 *       A_y of each grid point of a chaos sweep as a heat map (events: blank,
 *       marked x), the points chaotic in y (eq. 29 on the vertical motion, the
 *       chapter's maps) marked with circles.
 * Units: the model's (seed 000 dimensionless). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/model.h"
#include "whirl/plot.h"
#include "whirl/spectrum.h"
#include "whirl/sweep.h"

static int fail(const whirl_error *e) {
  fprintf(stderr, "seed000_figs: %s\n", e->message);
  return 1;
}

static int pair(const char *model_path, double w, double q, const char *out, const char *title) {
  whirl_error err = {0};
  whirl_model *m = NULL;
  if (whirl_model_load(model_path, &m, &err)) return fail(&err);
  whirl_sweep_opts o = whirl_sweep_opts_default();
  o.kind = WHIRL_SWEEP_CHAOS;
  snprintf(o.p1.path, sizeof o.p1.path, "frequency");
  o.p1.from = o.p1.to = w;
  o.p1.n = 1;
  snprintf(o.p2.path, sizeof o.p2.path, "harmonic_loads[0].fy");
  o.p2.from = o.p2.to = q;
  o.p2.n = 1;
  o.t_end = 200.0;
  o.discard = 2.0 / 3.0;
  o.kappa = 1.0 / 3.0;
  o.samples_per_period = 64;
  double off[6] = {1e-8, 1e-8, 0, 0, 0, 0}; /* one node: FE DOFs 0..5 */
  o.q_offset = off;
  o.threads = 1;
  whirl_trajectory *tr = NULL;
  double t1 = 0, nu = 0;
  whirl_status s = whirl_sweep_point_trajectory(m, &o, 0, &tr, &t1, &nu, &err);
  if (s && !tr) return fail(&err);
  size_t n = tr->n_samples, k0 = 0;
  if (tr->t[n - 1] < t1) t1 = 0; /* ended early (event): show the whole run */
  while (k0 < n && tr->t[k0] < t1) k0++;
  size_t nk = n - k0;
  double *y = malloc(nk * sizeof *y), *yd = malloc(nk * sizeof *yd), *z = malloc(nk * sizeof *z);
  double *py = malloc(nk * sizeof *py), *pyd = malloc(nk * sizeof *pyd);
  size_t np = 0;
  for (size_t k = k0; k < n; k++) {
    size_t i = k - k0;
    y[i] = tr->q[k * 6 * tr->n_probes + 1];
    yd[i] = tr->qd ? tr->qd[k * 6 * tr->n_probes + 1] : NAN;
    z[i] = tr->n_states >= 2 ? 1e6 * tr->s[k * tr->n_states + 1] : NAN; /* plotted in 1e-6 */
    if (k % (size_t)o.samples_per_period == 0) {
      py[np] = y[i];
      pyd[np++] = yd[i];
    }
  }
  whirl_spectrum *sp = NULL;
  if (whirl_spectrum_amplitude(y, nk, tr->t[1] - tr->t[0], WHIRL_WINDOW_HANN, 1, &sp, &err)) return fail(&err);
  /* frequencies as multiples of the excitation: f [Hz] 2 pi / nu */
  double *fr = malloc(sp->n_freq * sizeof *fr), *am = malloc(sp->n_freq * sizeof *am);
  size_t nf = 0;
  for (size_t i = 1; i < sp->n_freq; i++) {
    double r = sp->freq[i] * 2 * M_PI / nu;
    if (r > 6) break;
    fr[nf] = r;
    am[nf++] = sp->amp[i] > 0 ? sp->amp[i] : NAN;
  }
  whirl_plot *p = whirl_plot_new(720, 560, 4);
  char t[256];
  snprintf(t, sizeof t, "%s: w = %g, Q = %g (tau %.0f..%.0f%s)", title, w, q, tr->t[k0], tr->t[n - 1],
           tr->event.kind ? ", ended by an event" : "");
  whirl_plot_title(p, t);
  whirl_plot_style ln = {.color = whirl_plot_palette(0), .width = 0.6};
  whirl_plot_style dot = {.color = whirl_plot_palette(1), .width = -1, .marker = WHIRL_PLOT_MARKER_CIRCLE,
                          .marker_size = 3.5};
  whirl_plot_axes(p, 0, "y [c]", "y' [c omega]", WHIRL_PLOT_GRID);
  whirl_plot_line(p, 0, y, yd, nk, &ln);
  whirl_plot_axes(p, 1, "y [c]", "z2 [1e-6 m c omega^2]", WHIRL_PLOT_GRID);
  whirl_plot_line(p, 1, y, z, nk, &ln);
  whirl_plot_axes(p, 2, "y [c] (Poincaré section, phase 0)", "y' [c omega]", WHIRL_PLOT_GRID);
  whirl_plot_scatter(p, 2, py, pyd, NULL, np, &dot);
  /* the phase portrait's box, so that a periodic orbit shows as one point (not zoomed into rounding) */
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t i = 0; i < nk; i++) {
    lo[0] = fmin(lo[0], y[i]), hi[0] = fmax(hi[0], y[i]);
    lo[1] = fmin(lo[1], yd[i]), hi[1] = fmax(hi[1], yd[i]);
  }
  if (hi[0] > lo[0] && hi[1] > lo[1])
    whirl_plot_limits(p, 2, lo[0] - 0.05 * (hi[0] - lo[0]), hi[0] + 0.05 * (hi[0] - lo[0]),
                      lo[1] - 0.05 * (hi[1] - lo[1]), hi[1] + 0.05 * (hi[1] - lo[1]));
  whirl_plot_axes(p, 3, "frequency / excitation frequency", "|Y| [c] (0-pk, Hann)", WHIRL_PLOT_GRID | WHIRL_PLOT_LOGY);
  whirl_plot_line(p, 3, fr, am, nf, &ln);
  s = whirl_plot_save(p, out, &err);
  whirl_plot_free(p);
  double ymax = 0, zmax = 0;
  for (size_t i = 0; i < nk; i++) {
    ymax = fmax(ymax, fabs(y[i]));
    zmax = fmax(zmax, fabs(z[i]));
  }
  printf("%s: tau %.4g..%.4g, %zu samples, %zu section points, max |y| %.4g, max |z2| %.4g e-6, event: %s\n", out,
         tr->t[k0], tr->t[n - 1], nk, np, ymax, zmax, tr->event.kind ? tr->event.what : "none");
  whirl_spectrum_free(sp);
  whirl_trajectory_free(tr);
  whirl_model_free(m);
  free(y), free(yd), free(z), free(py), free(pyd), free(fr), free(am);
  return s ? fail(&err) : 0;
}

/* sweep.csv of a chaos map: p1,p2,status,chaotic_x,chaotic_y,amp_x,amp_y,... */
static int map(const char *csv, const char *xlabel, const char *out, const char *title) {
  FILE *f = fopen(csv, "r");
  if (!f) {
    perror(csv);
    return 1;
  }
  char line[4096];
  if (!fgets(line, sizeof line, f)) return 1;
  char ylabel[256] = "Q";
  {
    char *c1 = strchr(line, ','), *c2 = c1 ? strchr(c1 + 1, ',') : NULL;
    if (c1 && c2) snprintf(ylabel, sizeof ylabel, "%.*s", (int)(c2 - c1 - 1), c1 + 1);
  }
  size_t cap = 1 << 16, n = 0;
  double *p1 = malloc(cap * sizeof *p1), *p2 = malloc(cap * sizeof *p2), *ay = malloc(cap * sizeof *ay);
  int *cy = malloc(cap * sizeof *cy), *ev = malloc(cap * sizeof *ev);
  while (n < cap && fgets(line, sizeof line, f)) {
    char st[32];
    int cx, c;
    double ax, a;
    if (sscanf(line, "%lf,%lf,%31[^,],%d,%d,%lf,%lf", &p1[n], &p2[n], st, &cx, &c, &ax, &a) < 5) continue;
    ev[n] = strcmp(st, "ok") != 0;
    cy[n] = c;
    ay[n] = ev[n] ? NAN : a;
    n++;
  }
  fclose(f);
  /* grid: p1 fastest (index i + n1 j) */
  size_t n1 = 1;
  while (n1 < n && p2[n1] == p2[0]) n1++;
  size_t n2 = n / n1;
  double d1 = n1 > 1 ? (p1[n1 - 1] - p1[0]) / (n1 - 1) : 1, d2 = n2 > 1 ? (p2[n - 1] - p2[0]) / (n2 - 1) : 1;
  double *cx = malloc(n * sizeof *cx), *cyy = malloc(n * sizeof *cyy), *ex = malloc(n * sizeof *ex),
         *ey = malloc(n * sizeof *ey);
  size_t nc = 0, ne = 0;
  for (size_t k = 0; k < n; k++) {
    if (cy[k] && !ev[k]) cx[nc] = p1[k], cyy[nc++] = p2[k];
    if (ev[k]) ex[ne] = p1[k], ey[ne++] = p2[k];
  }
  whirl_plot *p = whirl_plot_new(520, 400, 1);
  char t[512];
  snprintf(t, sizeof t, "%s: %zu x %zu, %zu chaotic in y, %zu ended by contact", title, n1, n2, nc, ne);
  whirl_plot_title(p, t);
  whirl_plot_axes(p, 0, xlabel, ylabel, 0);
  whirl_plot_colorbar(p, 0, WHIRL_PLOT_VIRIDIS, NAN, NAN, "A_y [c]", 0);
  whirl_plot_heatmap(p, 0, ay, n1, n2, p1[0] - d1 / 2, p1[n1 - 1] + d1 / 2, p2[0] - d2 / 2, p2[n - 1] + d2 / 2);
  whirl_plot_style cs = {.color = whirl_plot_rgb(1, 0.2, 0.2), .width = -1, .marker = WHIRL_PLOT_MARKER_CIRCLE,
                         .marker_size = 3.5, .label = "chaotic in y (eq. 29)"};
  whirl_plot_style es = {.color = whirl_plot_rgb(0.4, 0.4, 0.4), .width = -1, .marker = WHIRL_PLOT_MARKER_CROSS,
                         .marker_size = 3.0, .label = "contact (eps = 0.95)"};
  if (nc) whirl_plot_scatter(p, 0, cx, cyy, NULL, nc, &cs);
  if (ne) whirl_plot_scatter(p, 0, ex, ey, NULL, ne, &es);
  if (nc || ne) whirl_plot_legend(p, 0, WHIRL_PLOT_BEST);
  whirl_error err = {0};
  whirl_status s = whirl_plot_save(p, out, &err);
  whirl_plot_free(p);
  printf("%s: %zu x %zu points, %zu chaotic in y, %zu events\n", out, n1, n2, nc, ne);
  free(p1), free(p2), free(ay), free(cy), free(ev), free(cx), free(cyy), free(ex), free(ey);
  return s ? fail(&err) : 0;
}

int main(int argc, char **argv) {
  if (argc == 7 && strcmp(argv[1], "pair") == 0) return pair(argv[2], atof(argv[3]), atof(argv[4]), argv[5], argv[6]);
  if (argc == 6 && strcmp(argv[1], "map") == 0) return map(argv[2], argv[3], argv[4], argv[5]);
  fprintf(stderr, "usage: seed000_figs pair MODEL W Q OUT.png TITLE | map SWEEP.csv XLABEL OUT.png TITLE\n");
  return 2;
}
