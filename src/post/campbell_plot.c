/* whirl: Campbell diagram and stability map through the plot API
 * (include/whirl/plot.h).  Writer only: everything drawn comes from the
 * whirl_campbell result and the view.
 *
 * Top panel: frequency [Hz] against speed [rpm] of the kept branches,
 * coloured by whirl direction (forward / backward / mixed / none) or through
 * a colour map of the log decrement or damping ratio; excitation lines
 * f = n Ω / 2π dashed with their "nX" label where they leave the panel;
 * critical speeds as diamonds labelled with their speed; veering regions as
 * shaded bands; each branch labelled with its output index ("m3") at its
 * last sample, the index used in the JSON and CSV.  Bottom panel: log
 * decrement against speed, same colours, with the stability limit δ = 0. */
#include "whirl/campbell.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/plot.h"
#include "whirl/units.h"

#define PLOT_W 560.0 /* default page width [pt] */
#define PLOT_H 640.0 /* default page height [pt] */

/* Whirl colours: Okabe-Ito blue, vermillion, bluish green; grey for none. */
static whirl_rgba whirl_color(whirl_whirl_dir w) {
  switch (w) {
  case WHIRL_WHIRL_FORWARD: return whirl_plot_palette(0);
  case WHIRL_WHIRL_BACKWARD: return whirl_plot_palette(1);
  case WHIRL_WHIRL_MIXED: return whirl_plot_palette(2);
  default: return whirl_plot_rgb(0.55, 0.55, 0.55);
  }
}

typedef struct plot_buf {
  double *x, *y, *z; /* n_speeds each */
} plot_buf;

/* Branch b as runs of constant whirl, each run drawn through the first
 * sample of the next one so the branch stays connected.  y_of: 0 frequency,
 * 1 log decrement.  The first run of each whirl direction carries its
 * legend label (labelled[] flags, shared across branches). */
static whirl_status draw_by_whirl(whirl_plot *p, int panel, const whirl_campbell *c, size_t b,
                                  const double *rpm, int y_of, plot_buf *buf, int *labelled) {
  size_t n = c->n_speeds, k = 0;
  whirl_status s = WHIRL_OK;
  while (k < n && !s) {
    const whirl_campbell_point *p0 = whirl_campbell_at(c, b, k);
    if (isnan(p0->freq_hz)) {
      k++;
      continue;
    }
    whirl_whirl_dir w = p0->whirl;
    size_t m = 0, j = k;
    for (; j < n; j++) {
      const whirl_campbell_point *q = whirl_campbell_at(c, b, j);
      if (isnan(q->freq_hz)) break;
      buf->x[m] = rpm[j];
      buf->y[m++] = y_of ? q->logdec : q->freq_hz;
      if (q->whirl != w) break; /* first sample of the next run closes this one */
    }
    whirl_plot_style st = {.color = whirl_color(w), .width = 1.5};
    if (!labelled[w]) {
      st.label = w == WHIRL_WHIRL_NONE ? "no whirl" : whirl_whirl_name(w);
      labelled[w] = 1;
    }
    s = whirl_plot_line(p, panel, buf->x, buf->y, m, &st);
    k = (j < n && !isnan(whirl_campbell_at(c, b, j)->freq_hz)) ? j : j + 1;
  }
  return s;
}

/* Branch b through the panel's colour map of log decrement or ζ. */
static whirl_status draw_by_map(whirl_plot *p, int panel, const whirl_campbell *c, size_t b,
                                const double *rpm, int y_of, whirl_campbell_color color,
                                plot_buf *buf) {
  for (size_t k = 0; k < c->n_speeds; k++) {
    const whirl_campbell_point *q = whirl_campbell_at(c, b, k);
    buf->x[k] = rpm[k];
    buf->y[k] = y_of ? q->logdec : q->freq_hz;
    buf->z[k] = color == WHIRL_CAMPBELL_COLOR_ZETA ? q->zeta : q->logdec;
  }
  whirl_plot_style st = {.width = 2.0};
  return whirl_plot_line_colored(p, panel, buf->x, buf->y, buf->z, c->n_speeds, &st);
}

#define LOGDEC_MIN_SPAN 0.02 /* least log-decrement range of the stability panel and of the
                                log-decrement colour map [-]; δ ≈ 2π ζ, so the damping-ratio
                                colour map gets LOGDEC_MIN_SPAN / 2π */

/* Widen [*lo, *hi] to at least `span`, about its middle but never leaving
 * 0 above the range: an undamped model has |δ| ~ 1e-13 of round-off (seed
 * 001's magnet rotor), which must neither be zoomed into nor coloured. */
static void min_span(double *lo, double *hi, double span) {
  if (*hi - *lo >= span) return;
  double mid = 0.5 * (*hi + *lo);
  *lo = fmin(0.0, mid - 0.5 * span);
  *hi = *lo + span;
}
#define LABEL_GAP_PT 9.0 /* least vertical distance between branch labels [pt] */
#define LABEL_CHAR_PT 5.6 /* width of a label character, 10 pt sans [pt] (estimate) */
#define LABEL_H_PT 11.0   /* height of a label [pt] (estimate) */
#define PANEL_W_FRAC 0.87 /* plot area / page width of the Campbell panel (estimate) */
#define PANEL_H_FRAC 0.60 /* plot area / page height of the Campbell panel (estimate) */

typedef struct label_box {
  double x, y, w, h; /* lower-left corner and size [pt], y up */
} label_box;

static int boxes_overlap(const label_box *a, const label_box *b) {
  return a->x < b->x + b->w && b->x < a->x + a->w && a->y < b->y + b->h && b->y < a->y + a->h;
}

typedef struct branch_label {
  double x, y, y0;       /* position [rpm, Hz]; y0 the branch's own frequency */
  size_t index;          /* output index */
} branch_label;

static int cmp_label(const void *a, const void *b) {
  const branch_label *x = a, *y = b;
  if (x->y0 != y->y0) return x->y0 < y->y0 ? -1 : 1;
  return (x->index > y->index) - (x->index < y->index);
}

/* Sort by frequency and push labels up until consecutive ones are `gap`
 * apart, then shift the whole stack down if it leaves the top (ymax). */
static void spread_labels(branch_label *l, size_t n, double gap, double ymax) {
  if (n == 0) return;
  qsort(l, n, sizeof *l, cmp_label);
  for (size_t i = 1; i < n; i++)
    if (l[i].y < l[i - 1].y + gap) l[i].y = l[i - 1].y + gap;
  if (l[n - 1].y <= ymax) return;
  l[n - 1].y = ymax;
  for (size_t i = n - 1; i-- > 0;)
    if (l[i].y > l[i + 1].y - gap) l[i].y = l[i + 1].y - gap;
}

/* Hand the figure over (out) or free it; the status of the build. */
static whirl_status finish(whirl_plot *p, whirl_status s, whirl_plot **out, whirl_error *err) {
  if (!p) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory creating a plot");
  if (s) {
    whirl_error_set(err, s, NULL, 0, 0, "could not build the Campbell plot (%s)", whirl_status_string(s));
    whirl_plot_free(p);
    return s;
  }
  *out = p;
  return WHIRL_OK;
}

whirl_status whirl_campbell_plot(const whirl_campbell *c, const whirl_campbell_view *v,
                                 const whirl_campbell_plot_opts *po, const char *path,
                                 whirl_error *err) {
  whirl_error_clear(err);
  if (!path) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell plot: no file name");
  whirl_plot *p = NULL;
  whirl_status s = whirl_campbell_figure(c, v, po, &p, err);
  if (s) return s;
  s = whirl_plot_save(p, path, err);
  whirl_plot_free(p);
  return s;
}

whirl_status whirl_campbell_figure(const whirl_campbell *c, const whirl_campbell_view *v,
                                   const whirl_campbell_plot_opts *po, whirl_plot **fig,
                                   whirl_error *err) {
  whirl_error_clear(err);
  if (fig) *fig = NULL;
  if (!c || !fig || c->n_speeds == 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell plot: nothing to plot");
  whirl_campbell_plot_opts def = {0};
  if (!po) po = &def;
  size_t n = c->n_speeds, nb = c->n_branches;
  const unsigned char *keep = v ? v->keep : NULL;
  static const double one_x = 1.0;
  const double *orders = (v && v->n_orders) ? v->orders : &one_x;
  size_t n_orders = (v && v->n_orders) ? v->n_orders : 1;
  double W = po->width > 0 ? po->width : PLOT_W, H = po->height > 0 ? po->height : PLOT_H;

  double *rpm = malloc((n ? n : 1) * sizeof *rpm);
  branch_label *lab = malloc((nb ? nb : 1) * sizeof *lab);
  plot_buf buf = {malloc((n ? n : 1) * sizeof *buf.x), malloc((n ? n : 1) * sizeof *buf.y),
                  malloc((n ? n : 1) * sizeof *buf.z)};
  whirl_plot *p = whirl_plot_new(W, H, 2);
  whirl_status s = WHIRL_OK;
  if (!rpm || !lab || !buf.x || !buf.y || !buf.z || !p) {
    whirl_plot_free(p);
    p = NULL;
    goto out;
  }
  for (size_t k = 0; k < n; k++) rpm[k] = c->speed[k] / WHIRL_RPM_TO_RAD_S;
  /* frequency axis top: --fmax, else the highest kept frequency + 5 % */
  double ftop = 0.0;
  for (size_t b = 0; b < nb; b++)
    for (size_t k = 0; (!keep || keep[b]) && k < n; k++) {
      double f = whirl_campbell_at(c, b, k)->freq_hz;
      if (isfinite(f) && f > ftop) ftop = f;
    }
  ftop = po->fmax_hz > 0 ? po->fmax_hz : (ftop > 0 ? 1.05 * ftop : 1.0);
  double x0 = c->speed[0] / WHIRL_RPM_TO_RAD_S;
  double x1 = n > 1 ? c->speed[n - 1] / WHIRL_RPM_TO_RAD_S : x0 + 1.0;

  char title[200];
  snprintf(title, sizeof title, "Campbell diagram%s%s", po->title ? ": " : "", po->title ? po->title : "");
  s = whirl_plot_title(p, title);
  if (!s) s = whirl_plot_share_x(p, 1);
  if (!s) s = whirl_plot_panel_weight(p, 0, 2.2);
  if (!s) s = whirl_plot_axes(p, 0, "speed [rpm]", "frequency [Hz]", WHIRL_PLOT_GRID);
  if (!s) s = whirl_plot_axes(p, 1, "speed [rpm]", "log decrement [-]", WHIRL_PLOT_GRID | WHIRL_PLOT_TIGHT);
  if (!s) s = whirl_plot_limits(p, 0, x0, x1, 0.0, ftop);
  /* stability map: always show the limit δ = 0 */
  double dlo = 0.0, dhi = 0.0;
  for (size_t b = 0; b < nb; b++)
    for (size_t k = 0; (!keep || keep[b]) && k < n; k++) {
      double d = whirl_campbell_at(c, b, k)->logdec;
      if (isfinite(d)) {
        dlo = fmin(dlo, d);
        dhi = fmax(dhi, d);
      }
    }
  /* an undamped model has |δ| ~ 1e-13 of round-off: do not zoom into it */
  min_span(&dlo, &dhi, LOGDEC_MIN_SPAN);
  double dpad = 0.05 * (dhi - dlo);
  if (!s) s = whirl_plot_limits(p, 1, x0, x1, dlo < 0.0 ? dlo - dpad : 0.0, dhi + dpad);
  int by_map = po->color == WHIRL_CAMPBELL_COLOR_LOGDEC || po->color == WHIRL_CAMPBELL_COLOR_ZETA;
  const char *cbar = po->color == WHIRL_CAMPBELL_COLOR_ZETA ? "damping ratio [-]" : "log decrement [-]";
  /* colour range: the coloured quantity over the kept branches, with the
   * same least span as the stability panel (else round-off gets colours) */
  double clo = HUGE_VAL, chi = -HUGE_VAL;
  for (size_t b = 0; by_map && b < nb; b++)
    for (size_t k = 0; (!keep || keep[b]) && k < n; k++) {
      const whirl_campbell_point *q = whirl_campbell_at(c, b, k);
      double z = po->color == WHIRL_CAMPBELL_COLOR_ZETA ? q->zeta : q->logdec;
      if (isfinite(z)) {
        clo = fmin(clo, z);
        chi = fmax(chi, z);
      }
    }
  if (clo > chi) clo = chi = 0.0;
  min_span(&clo, &chi, po->color == WHIRL_CAMPBELL_COLOR_ZETA ? LOGDEC_MIN_SPAN / (2.0 * WHIRL_PI) : LOGDEC_MIN_SPAN);
  for (int panel = 0; by_map && panel < 2 && !s; panel++)
    s = whirl_plot_colorbar(p, panel, WHIRL_PLOT_VIRIDIS, clo, chi, panel == 0 ? cbar : NULL,
                            panel == 0 ? 0u : WHIRL_PLOT_NO_COLORBAR);

  /* veering regions, beneath everything */
  int veer_labelled = 0;
  for (size_t i = 0; i < c->n_veerings && !s; i++) {
    const whirl_campbell_veering *ve = &c->veering[i];
    if (keep && (!keep[ve->mode[0]] || !keep[ve->mode[1]])) continue;
    double a = ve->speed_lo / WHIRL_RPM_TO_RAD_S, b = ve->speed_hi / WHIRL_RPM_TO_RAD_S;
    whirl_rgba shade = {0.90, 0.62, 0.0, 0.22}; /* Okabe-Ito orange, translucent */
    for (int panel = 0; panel < 2 && !s; panel++)
      s = whirl_plot_band(p, panel, WHIRL_PLOT_X, a, b, shade,
                          (panel == 0 && !veer_labelled) ? "veering" : NULL);
    veer_labelled = 1;
  }

  /* excitation lines f [Hz] = n rpm / 60 */
  for (size_t o = 0; o < n_orders && !s; o++) {
    whirl_plot_style st = {.color = whirl_plot_rgb(0.35, 0.35, 0.35), .width = 0.9, .dash = WHIRL_PLOT_DASHED};
    s = whirl_plot_abline(p, 0, orders[o] / 60.0, 0.0, &st);
    char name[32];
    snprintf(name, sizeof name, "%gX", orders[o]);
    double xe = fmin(x1, ftop * 60.0 / orders[o]), ye = orders[o] * xe / 60.0;
    if (!s) s = whirl_plot_text(p, 0, xe, ye, name, xe < x1 ? WHIRL_PLOT_NE : WHIRL_PLOT_NW, 2, -12);
  }

  /* branches */
  int labelled[4] = {0, 0, 0, 0};
  size_t out = 0, n_lab = 0;
  for (size_t b = 0; b < nb && !s; b++) {
    if (keep && !keep[b]) continue;
    for (int panel = 0; panel < 2 && !s; panel++)
      s = by_map ? draw_by_map(p, panel, c, b, rpm, panel, po->color, &buf)
                 : draw_by_whirl(p, panel, c, b, rpm, panel, &buf, labelled);
    /* index label at the last sample below the frequency axis top */
    size_t last = n;
    for (size_t k = 0; k < n; k++) {
      double f = whirl_campbell_at(c, b, k)->freq_hz;
      if (isfinite(f) && f <= ftop) last = k;
    }
    if (last < n) {
      lab[n_lab].x = rpm[last];
      lab[n_lab].y = lab[n_lab].y0 = whirl_campbell_at(c, b, last)->freq_hz;
      lab[n_lab++].index = out;
    }
    out++;
  }
  /* Labels pushed apart to LABEL_GAP_PT of the panel height (about 0.62 of
   * the page for the Campbell panel), then drawn left of their points. */
  double gap = ftop * LABEL_GAP_PT / (PANEL_H_FRAC * H);
  spread_labels(lab, n_lab, gap, ftop);
  for (size_t i = 0; i < n_lab && !s; i++) {
    char txt[16];
    snprintf(txt, sizeof txt, "m%zu", lab[i].index);
    s = whirl_plot_text(p, 0, lab[i].x, lab[i].y, txt, WHIRL_PLOT_E, -3, 0);
  }

  /* critical speeds: a diamond each; a label where it does not collide with
   * one already placed (the value is in the table and the JSON anyway) */
  int crit_labelled = 0;
  size_t n_boxes = 0;
  label_box *boxes = v && v->n_critical ? malloc(v->n_critical * sizeof *boxes) : NULL;
  double sx = PANEL_W_FRAC * W / (x1 - x0), sy = PANEL_H_FRAC * H / ftop; /* approx. pt per unit */
  /* markers; labels in two passes, forward and mixed first (they are the
   * ones unbalance excites most), so that a collision drops a backward label */
  for (size_t i = 0; v && i < v->n_critical && !s; i++) {
    const whirl_campbell_critical *cr = &v->critical[i];
    if (keep && !keep[cr->mode]) continue;
    double x = cr->speed / WHIRL_RPM_TO_RAD_S, y = cr->freq_hz;
    whirl_plot_style mk = {.color = whirl_plot_rgb(0.1, 0.1, 0.1), .width = -1,
                           .marker = WHIRL_PLOT_MARKER_DIAMOND, .marker_size = 6.5,
                           .label = crit_labelled ? NULL : "critical speed"};
    crit_labelled = 1;
    s = whirl_plot_scatter(p, 0, &x, &y, NULL, 1, &mk);
  }
  for (int pass = 0; pass < 2 && boxes && !s; pass++)
    for (size_t i = 0; i < v->n_critical && !s; i++) {
      const whirl_campbell_critical *cr = &v->critical[i];
      int backward = cr->whirl == WHIRL_WHIRL_BACKWARD;
      if ((keep && !keep[cr->mode]) || backward != pass) continue;
      double x = cr->speed / WHIRL_RPM_TO_RAD_S, y = cr->freq_hz;
      if (y > ftop) continue;
      char txt[48];
      snprintf(txt, sizeof txt, "%.0f rpm", x);
      /* forward branches usually lie above backward ones: try above-left for
       * forward and below-right for backward first, then the other corners */
      static const struct {
        whirl_plot_anchor anchor;
        double dx, dy, bx, by; /* text offset [pt]; box corner relative to the point [box units] */
      } place[4] = {{WHIRL_PLOT_SE, -5, 3, -1, 0}, {WHIRL_PLOT_NW, 5, -3, 0, -1},
                    {WHIRL_PLOT_SW, 5, 3, 0, 0},   {WHIRL_PLOT_NE, -5, -3, -1, -1}};
      double bw = LABEL_CHAR_PT * (double)strlen(txt), bh = LABEL_H_PT;
      for (int t = 0; t < 4; t++) {
        int q = (backward + t) % 4;
        label_box b = {(x - x0) * sx + place[q].dx + place[q].bx * bw, y * sy + place[q].dy + place[q].by * bh,
                       bw, bh};
        /* whirl_plot_text nudges text into the plot area: so does the estimate */
        b.x = fmax(0.0, fmin(b.x, PANEL_W_FRAC * W - bw));
        b.y = fmax(0.0, fmin(b.y, PANEL_H_FRAC * H - bh));
        size_t j = 0;
        while (j < n_boxes && !boxes_overlap(&b, &boxes[j])) j++;
        if (j < n_boxes) continue;
        boxes[n_boxes++] = b;
        s = whirl_plot_text(p, 0, x, y, txt, place[q].anchor, place[q].dx, place[q].dy);
        break;
      }
    }
  free(boxes);

  /* stability limit */
  if (!s) {
    whirl_plot_style lim = {.color = whirl_plot_rgb(0.75, 0.1, 0.1), .width = 0.9, .dash = WHIRL_PLOT_DOTTED,
                            .label = "stability limit"};
    s = whirl_plot_abline(p, 1, 0.0, 0.0, &lim);
  }
  if (!s) s = whirl_plot_legend(p, 0, WHIRL_PLOT_NW);
  if (!s) s = whirl_plot_legend(p, 1, WHIRL_PLOT_BEST);
out:
  free(rpm);
  free(lab);
  free(buf.x);
  free(buf.y);
  free(buf.z);
  return finish(p, s, fig, err);
}
