/* whirl: drawing plot figures with cairo, and writing them to files.
 *
 * Coordinates are points with y down (cairo's user space); a PNG scales them
 * by its pixels-per-point.  Layout is iterated: tick labels decide the
 * margins, the margins decide the plot areas, the areas decide how many
 * ticks fit.  Data are clipped in double precision before they reach cairo,
 * whose fixed-point coordinates would wrap for far-away points. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include "post/plot_impl.h"
#include "whirl/io.h"

/* Sanitizer builds only: LeakSanitizer reports fontconfig's process-lifetime
 * caches (reached through cairo's font cache) as leaks at exit, which would
 * fail every ASan test that draws text.  There, drop both caches at exit. */
#if defined(__SANITIZE_ADDRESS__)
#define PLOT_RELEASE_FONT_CACHES 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PLOT_RELEASE_FONT_CACHES 1
#endif
#endif
#ifdef PLOT_RELEASE_FONT_CACHES
#include <dlfcn.h>
#include <pthread.h>
static void release_font_caches(void) {
  cairo_debug_reset_static_data();
  void *self = dlopen(NULL, RTLD_LAZY); /* fontconfig is loaded as cairo's dependency */
  if (self) {
    void (*fc_fini)(void);
    *(void **)&fc_fini = dlsym(self, "FcFini");
    if (fc_fini) fc_fini();
    dlclose(self);
  }
}
static pthread_once_t release_once = PTHREAD_ONCE_INIT;
static void register_release(void) { atexit(release_font_caches); }
#endif

#define FONT "sans-serif"
#define FS_TICK 9.0   /* tick labels [pt] */
#define FS_LABEL 10.0 /* axis and colour-bar labels */
#define FS_TITLE 11.0
#define FS_SMALL 8.5  /* annotations and legend */
#define TICK_LEN 4.0
#define MINOR_LEN 2.2
#define TICK_PAD 3.0  /* tick to its label */
#define LABEL_PAD 5.0 /* tick labels to the axis label */
#define PAGE_PAD 6.0
#define CBAR_GAP 10.0
#define CBAR_W 10.0
#define FRAME_W 0.8
#define DEFAULT_LW 1.25
#define DEFAULT_MARKER 4.5
#define DEFAULT_DOT 1.0
#define MIN_PLOT 12.0 /* smallest plot area side; below it things overlap but still draw */

static const whirl_rgba INK = {0.13, 0.13, 0.13, 1.0};
static const whirl_rgba GRID = {0.86, 0.86, 0.86, 1.0};
static const whirl_rgba GRID_MINOR = {0.93, 0.93, 0.93, 1.0};

typedef struct axis_geo {
  int log;
  double lo, hi;   /* limits [data units] */
  double tlo, thi; /* the same in the axis scale (log10 on log axes) */
  plot_ticks t;
} axis_geo;

typedef struct panel_geo {
  double x, y, w, h; /* plot area [pt], (x, y) its top-left corner */
  axis_geo ax, ay;
  int show_xticks;   /* draw x tick labels */
  int show_xlabel;
  const char *xlabel;
  int has_color;     /* the panel has colour-mapped data */
  int show_cbar;
  int clog;
  double cmin, cmax;
  plot_ticks ct;
  whirl_rgba lut[PLOT_LUT_N];
} panel_geo;

typedef struct render_ctx {
  cairo_t *cr;
  const whirl_plot *p;
  int svg;          /* SVG output: upsample heat maps (viewers smooth images) */
  panel_geo g[WHIRL_PLOT_MAX_PANELS];
  double tick_asc, tick_h;   /* tick font ascent and ascent + descent [pt] */
  double label_asc, label_h; /* axis label font */
  double title_asc, title_h;
  whirl_status status;       /* first allocation failure while drawing */
} render_ctx;

static double legend_outside_extent(render_ctx *rc, int idx);

/* ---- small helpers ---- */

static void set_color(cairo_t *cr, whirl_rgba c) {
  double r = fmin(fmax(c.r, 0), 1), g = fmin(fmax(c.g, 0), 1), b = fmin(fmax(c.b, 0), 1);
  double a = fmin(fmax(c.a, 0), 1);
  cairo_set_source_rgba(cr, r, g, b, a);
}

static void set_font(cairo_t *cr, double size, int bold) {
  cairo_select_font_face(cr, FONT, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

static double text_width(cairo_t *cr, const char *s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s, &e);
  return e.x_advance;
}

/* Show s with its box anchored at (x, y) by anchor (y down; the box spans
 * the font's ascent and descent).  within (x0, y0, x1, y1) or NULL: shift the
 * box to stay inside.  halo: a white outline under the glyphs. */
static void show_text_box(cairo_t *cr, const char *s, double x, double y, whirl_plot_anchor a,
                          int halo, const double *within) {
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  double w = text_width(cr, s), h = fe.ascent + fe.descent;
  int col = (int)a % 3, row = (int)a / 3; /* col 0 W, 1 centre, 2 E; row 0 S, 1 middle, 2 N */
  double left = x - (col == 0 ? 0 : col == 1 ? w / 2 : w);
  double top = row == 0 ? y - h : row == 1 ? y - h / 2 : y;
  if (within) {
    if (left + w > within[2]) left = within[2] - w;
    if (left < within[0]) left = within[0];
    if (top + h > within[3]) top = within[3] - h;
    if (top < within[1]) top = within[1];
  }
  cairo_move_to(cr, left, top + fe.ascent);
  if (halo) {
    cairo_save(cr);
    cairo_text_path(cr, s);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_set_line_width(cr, 2.4);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_restore(cr);
    cairo_move_to(cr, left, top + fe.ascent);
  }
  cairo_show_text(cr, s);
}

static void show_anchored(cairo_t *cr, const char *s, double x, double y, whirl_plot_anchor a,
                          int halo) {
  show_text_box(cr, s, x, y, a, halo, NULL);
}

/* Font size that makes s fit in max_w (never below 60% of size). */
static double fit_size(cairo_t *cr, const char *s, double size, int bold, double max_w) {
  set_font(cr, size, bold);
  double w = text_width(cr, s);
  if (w > max_w && max_w > 0) size = fmax(0.6 * size, size * max_w / w);
  set_font(cr, size, bold);
  return size;
}

/* ---- transforms ---- */

static double ascale(const axis_geo *a, double v) {
  if (!a->log) return v;
  return v > 0 ? log10(v) : -HUGE_VAL;
}
static double dev_x(const panel_geo *g, double v) {
  return g->x + (ascale(&g->ax, v) - g->ax.tlo) / (g->ax.thi - g->ax.tlo) * g->w;
}
static double dev_y(const panel_geo *g, double v) {
  return g->y + g->h - (ascale(&g->ay, v) - g->ay.tlo) / (g->ay.thi - g->ay.tlo) * g->h;
}
static int point_ok(double x, double y, int logx, int logy) {
  return isfinite(x) && isfinite(y) && (!logx || x > 0) && (!logy || y > 0);
}
/* Device point of a data point, or 0 when it cannot be drawn. */
static int to_dev(const panel_geo *g, double x, double y, double *X, double *Y) {
  if (!point_ok(x, y, g->ax.log, g->ay.log)) return 0;
  *X = dev_x(g, x);
  *Y = dev_y(g, y);
  return isfinite(*X) && isfinite(*Y) && fabs(*X) < 1e12 && fabs(*Y) < 1e12;
}

/* Colour-scale position in [0, 1] of value c; NaN when c is NaN (or, on a
 * log scale, not positive and not -inf).  +-inf clamp to the ends. */
static double color_t(const panel_geo *g, double c) {
  if (isnan(c)) return NAN;
  if (g->clog) {
    if (c == HUGE_VAL) return 1;
    if (!(c > 0)) return 0;
    double t = (log10(c) - log10(g->cmin)) / (log10(g->cmax) - log10(g->cmin));
    return t < 0 ? 0 : t > 1 ? 1 : t;
  }
  if (isinf(c)) return c > 0 ? 1 : 0;
  double t = (c - g->cmin) / (g->cmax - g->cmin);
  return t < 0 ? 0 : t > 1 ? 1 : t;
}
static int lut_index(double t) {
  int i = (int)lrint(t * (PLOT_LUT_N - 1));
  return i < 0 ? 0 : i >= PLOT_LUT_N ? PLOT_LUT_N - 1 : i;
}

/* Liang-Barsky: clip segment (x0,y0)-(x1,y1) to the rectangle; 0 if outside. */
static int clip_segment(double r[4], double *x0, double *y0, double *x1, double *y1) {
  double dx = *x1 - *x0, dy = *y1 - *y0, t0 = 0, t1 = 1;
  double p[4] = {-dx, dx, -dy, dy};
  double q[4] = {*x0 - r[0], r[1] - *x0, *y0 - r[2], r[3] - *y0};
  for (int i = 0; i < 4; i++) {
    if (p[i] == 0) {
      if (q[i] < 0) return 0;
    } else {
      double t = q[i] / p[i];
      if (p[i] < 0) {
        if (t > t1) return 0;
        if (t > t0) t0 = t;
      } else {
        if (t < t0) return 0;
        if (t < t1) t1 = t;
      }
    }
  }
  double ax = *x0 + t0 * dx, ay = *y0 + t0 * dy, bx = *x0 + t1 * dx, by = *y0 + t1 * dy;
  *x0 = ax;
  *y0 = ay;
  *x1 = bx;
  *y1 = by;
  return 1;
}

/* ---- data ranges ---- */

static void range_add(double r[2], double v) {
  if (v < r[0]) r[0] = v;
  if (v > r[1]) r[1] = v;
}

/* Range of the panel's drawable data along x (which = 0) or y (1). */
static void data_range(const plot_panel *pn, int which, int logx, int logy, double r[2]) {
  r[0] = HUGE_VAL;
  r[1] = -HUGE_VAL;
  for (size_t k = 0; k < pn->n_series; k++) {
    const plot_series *s = &pn->s[k];
    if (s->kind == PLOT_LINE || s->kind == PLOT_LINE_COLORED || s->kind == PLOT_SCATTER) {
      const double *v = which ? s->y : s->x;
      for (size_t i = 0; i < s->n; i++)
        if (point_ok(s->x[i], s->y[i], logx, logy)) range_add(r, v[i]);
    } else if (s->kind == PLOT_HEATMAP && s->n > 0) {
      double a = which ? s->y0 : s->x0, b = which ? s->y1 : s->x1;
      int lg = which ? logy : logx;
      if (!lg || (a > 0 && b > 0)) {
        range_add(r, a);
        range_add(r, b);
      }
    }
  }
}

static int has_color_data(const plot_panel *pn) {
  for (size_t k = 0; k < pn->n_series; k++) {
    const plot_series *s = &pn->s[k];
    if (s->kind == PLOT_LINE_COLORED || s->kind == PLOT_HEATMAP ||
        (s->kind == PLOT_SCATTER && s->c))
      return 1;
  }
  return 0;
}

static void color_range(const plot_panel *pn, int log, double r[2]) {
  r[0] = HUGE_VAL;
  r[1] = -HUGE_VAL;
  for (size_t k = 0; k < pn->n_series; k++) {
    const plot_series *s = &pn->s[k];
    if (!s->c) continue;
    for (size_t i = 0; i < s->n; i++) {
      double c = s->c[i];
      if (isfinite(c) && (!log || c > 0)) range_add(r, c);
    }
  }
}

/* Limits from fixed ends (NAN = none) and the data range, padded. */
static void resolve_limits(double dlo, double dhi, double flo, double fhi, int log, double *lo,
                           double *hi) {
  if (log) {
    if (!(flo > 0)) flo = NAN;
    if (!(fhi > 0)) fhi = NAN;
  }
  double a = isnan(flo) ? dlo : flo, b = isnan(fhi) ? dhi : fhi;
  if (!(a <= b) || !isfinite(a) || !isfinite(b)) {
    if (!isnan(flo))
      a = b = flo;
    else if (!isnan(fhi))
      a = b = fhi;
  }
  plot_pad_range(&a, &b, log);
  if (!isnan(flo)) a = flo;
  if (!isnan(fhi)) b = fhi;
  if (!(a < b)) {
    if (!isnan(flo))
      b = log ? a * 10 : a + (a == 0 ? 1 : fabs(a));
    else
      a = log ? b / 10 : b - (b == 0 ? 1 : fabs(b));
  }
  *lo = a;
  *hi = b;
}

static int ticks_for(double lo, double hi, int log, int max_ticks, int snap, double step,
                     plot_ticks *t) {
  return log ? plot_ticks_log(lo, hi, max_ticks, snap, t)
             : plot_ticks_linear(lo, hi, max_ticks, snap, step, t);
}

static void axis_finish(axis_geo *a) {
  a->tlo = ascale(a, a->lo);
  a->thi = ascale(a, a->hi);
  if (!(a->thi > a->tlo)) { /* precision exhausted: keep the map invertible */
    a->thi = a->tlo + 1;
  }
}

/* Do the tick labels of a fit along an axis of length len [pt] without
 * touching (horizontal: label widths plus a gap; vertical: text height)? */
static int labels_fit(render_ctx *rc, const axis_geo *a, double len, int horizontal) {
  cairo_t *cr = rc->cr;
  set_font(cr, FS_TICK, 0);
  double prev_pos = 0, prev_half = 0;
  for (int i = 0; i < a->t.n; i++) {
    double u = (ascale(a, a->t.v[i]) - a->tlo) / (a->thi - a->tlo) * len, half;
    if (horizontal) {
      char buf[64];
      plot_tick_label(&a->t, i, buf, sizeof buf);
      half = text_width(cr, buf) / 2 + 5;
    } else {
      half = rc->tick_h / 2 + 2;
    }
    if (i > 0 && u - prev_pos < prev_half + half) return 0;
    prev_pos = u;
    prev_half = half;
  }
  return 1;
}

/* Most ticks an axis of length len may carry: about one per 36 pt across,
 * one per 26 pt up, between 3 and 10; fewer when the labels collide. */
static int max_ticks_for(double len, int horizontal) {
  int m = (int)(len / (horizontal ? 36.0 : 26.0));
  return m < 3 ? 3 : m > 10 ? 10 : m;
}

/* Limits and ticks of one axis.  Fixed ends (flo, fhi; NAN = automatic)
 * stay; automatic ends move out to whole ticks unless tight.  The densest
 * tick set whose labels fit wins, which also keeps the outward snap small. */
static void choose_axis(render_ctx *rc, axis_geo *a, double dlo, double dhi, double flo,
                        double fhi, int log, int tight, double step, double len, int horizontal) {
  if (log && !(flo > 0)) flo = NAN;
  if (log && !(fhi > 0)) fhi = NAN;
  double lo, hi;
  a->log = log;
  resolve_limits(dlo, dhi, flo, fhi, log, &lo, &hi);
  int snap = !tight && (isnan(flo) || isnan(fhi));
  for (int m = max_ticks_for(len, horizontal); m >= 2; m--) {
    a->lo = lo;
    a->hi = hi;
    plot_ticks t;
    if (snap && ticks_for(lo, hi, log, m, 1, step, &t) >= 2 && t.lo < t.hi && (!log || t.lo > 0)) {
      if (isnan(flo)) a->lo = t.lo;
      if (isnan(fhi)) a->hi = t.hi;
    }
    axis_finish(a);
    ticks_for(a->lo, a->hi, log, m, 0, step, &a->t);
    if (a->t.n < 2 || labels_fit(rc, a, len, horizontal)) break;
  }
}

/* Ticks inside fixed limits (after an equal-aspect adjustment, colour bars). */
static void axis_ticks(render_ctx *rc, axis_geo *a, double len, int horizontal, double step) {
  axis_finish(a);
  for (int m = max_ticks_for(len, horizontal); m >= 2; m--) {
    ticks_for(a->lo, a->hi, a->log, m, 0, step, &a->t);
    if (a->t.n < 2 || labels_fit(rc, a, len, horizontal)) break;
  }
}

static double max_tick_label_width(render_ctx *rc, const plot_ticks *t) {
  set_font(rc->cr, FS_TICK, 0);
  double w = 0;
  for (int i = 0; i < t->n; i++) {
    char buf[64];
    plot_tick_label(t, i, buf, sizeof buf);
    w = fmax(w, text_width(rc->cr, buf));
  }
  return w;
}

/* ---- layout ---- */

static void resolve_panel_axes(render_ctx *rc) {
  const whirl_plot *p = rc->p;
  const plot_panel *bottom = &p->panel[p->n_panels - 1];
  double shared[2] = {HUGE_VAL, -HUGE_VAL}, sflo = NAN, sfhi = NAN;
  int slog = (bottom->flags & WHIRL_PLOT_LOGX) != 0;
  if (p->share_x) {
    for (int i = 0; i < p->n_panels; i++) {
      const plot_panel *pn = &p->panel[i];
      double r[2];
      data_range(pn, 0, slog, (pn->flags & WHIRL_PLOT_LOGY) != 0, r);
      range_add(shared, r[0]);
      range_add(shared, r[1]);
      if (isnan(sflo) && !isnan(pn->lim[0])) sflo = pn->lim[0];
      if (isnan(sfhi) && !isnan(pn->lim[1])) sfhi = pn->lim[1];
    }
  }
  for (int i = 0; i < p->n_panels; i++) {
    const plot_panel *pn = &p->panel[i];
    panel_geo *g = &rc->g[i];
    int logx = p->share_x ? slog : (pn->flags & WHIRL_PLOT_LOGX) != 0;
    int logy = (pn->flags & WHIRL_PLOT_LOGY) != 0;
    int tight = (pn->flags & WHIRL_PLOT_TIGHT) != 0;
    double rx[2], ry[2];
    data_range(pn, 0, logx, logy, rx);
    data_range(pn, 1, logx, logy, ry);
    double xstep = p->share_x ? bottom->step[0] : pn->step[0];
    if (p->share_x)
      choose_axis(rc, &g->ax, shared[0], shared[1], sflo, sfhi, logx,
                  (bottom->flags & WHIRL_PLOT_TIGHT) != 0, xstep, g->w, 1);
    else
      choose_axis(rc, &g->ax, rx[0], rx[1], pn->lim[0], pn->lim[1], logx, tight, xstep, g->w, 1);
    choose_axis(rc, &g->ay, ry[0], ry[1], pn->lim[2], pn->lim[3], logy, tight, pn->step[1], g->h, 0);

    if ((pn->flags & WHIRL_PLOT_EQUAL_ASPECT) && !logx && !logy) {
      /* Grow the range of the axis with fewer units per point. */
      double ux = (g->ax.hi - g->ax.lo) / g->w, uy = (g->ay.hi - g->ay.lo) / g->h;
      if (ux > uy || p->share_x) {
        double c = 0.5 * (g->ay.lo + g->ay.hi), half = 0.5 * ux * g->h;
        if (half > 0.5 * (g->ay.hi - g->ay.lo)) {
          g->ay.lo = c - half;
          g->ay.hi = c + half;
          axis_ticks(rc, &g->ay, g->h, 0, pn->step[1]);
        }
      } else {
        double c = 0.5 * (g->ax.lo + g->ax.hi), half = 0.5 * uy * g->w;
        g->ax.lo = c - half;
        g->ax.hi = c + half;
        axis_ticks(rc, &g->ax, g->w, 1, xstep);
      }
    }

    g->has_color = has_color_data(pn);
    g->show_cbar = g->has_color && !(pn->cflags & WHIRL_PLOT_NO_COLORBAR);
    g->clog = (pn->cflags & WHIRL_PLOT_LOGC) != 0;
    if (g->has_color) {
      double cr_[2];
      color_range(pn, g->clog, cr_);
      resolve_limits(cr_[0], cr_[1], pn->cmin, pn->cmax, g->clog, &g->cmin, &g->cmax);
      axis_geo ca = {.log = g->clog, .lo = g->cmin, .hi = g->cmax};
      axis_ticks(rc, &ca, g->h, 0, 0);
      g->ct = ca.t;
      plot_cmap_lut(pn->cmap, g->lut);
    }
    g->show_xticks = !p->share_x || i == p->n_panels - 1;
    g->xlabel = p->share_x ? p->panel[p->n_panels - 1].xlabel : pn->xlabel;
    if (p->share_x && !g->xlabel)
      for (int j = p->n_panels - 1; j >= 0 && !g->xlabel; j--) g->xlabel = p->panel[j].xlabel;
    g->show_xlabel = g->xlabel && g->show_xticks;
  }
}

static double cbar_extent(render_ctx *rc, int i) {
  const panel_geo *g = &rc->g[i];
  if (!g->show_cbar) return 0;
  double e = CBAR_GAP + CBAR_W + TICK_LEN - 1 + TICK_PAD + max_tick_label_width(rc, &g->ct);
  if (rc->p->panel[i].clabel) e += LABEL_PAD + rc->label_h;
  return e;
}

static void layout(render_ctx *rc) {
  const whirl_plot *p = rc->p;
  cairo_t *cr = rc->cr;
  cairo_font_extents_t fe;
  set_font(cr, FS_TICK, 0);
  cairo_font_extents(cr, &fe);
  rc->tick_asc = fe.ascent;
  rc->tick_h = fe.ascent + fe.descent;
  set_font(cr, FS_LABEL, 0);
  cairo_font_extents(cr, &fe);
  rc->label_asc = fe.ascent;
  rc->label_h = fe.ascent + fe.descent;
  set_font(cr, FS_TITLE, 1);
  cairo_font_extents(cr, &fe);
  rc->title_asc = fe.ascent;
  rc->title_h = fe.ascent + fe.descent;

  int any_ylabel = 0;
  for (int i = 0; i < p->n_panels; i++) any_ylabel |= p->panel[i].ylabel != NULL;
  double left = 50, right = 15;
  for (int iter = 0; iter < 3; iter++) {
    double top = PAGE_PAD + rc->tick_h / 2 + (p->title ? rc->title_h + 6 : 0);
    double gaps[WHIRL_PLOT_MAX_PANELS] = {0}, gap_sum = 0, wsum = 0;
    for (int i = 0; i + 1 < p->n_panels; i++) {
      const panel_geo *g = &rc->g[i];
      int xl = p->share_x ? 0 : p->panel[i].xlabel != NULL;
      /* Shared x: the two tick labels at the frames meet here; keep 6 pt between. */
      gaps[i] = p->share_x ? rc->tick_h + 6
                           : TICK_LEN + TICK_PAD + rc->tick_h + (xl ? LABEL_PAD + rc->label_h : 0) +
                                 8 + rc->tick_h / 2;
      (void)g;
      gap_sum += gaps[i];
    }
    for (int i = 0; i < p->n_panels; i++) wsum += p->panel[i].weight;
    const panel_geo *gb = &rc->g[p->n_panels - 1];
    int bottom_xl = iter == 0 ? 1 : gb->show_xlabel;
    double bottom = TICK_LEN + TICK_PAD + rc->tick_h + (bottom_xl ? LABEL_PAD + rc->label_h : 0) +
                    PAGE_PAD;
    double avail = p->height - top - bottom - gap_sum;
    if (avail < MIN_PLOT * p->n_panels) avail = MIN_PLOT * p->n_panels;
    double w = p->width - left - right;
    if (w < MIN_PLOT) w = MIN_PLOT;
    double y = top;
    for (int i = 0; i < p->n_panels; i++) {
      panel_geo *g = &rc->g[i];
      g->x = left;
      g->y = y;
      g->w = w;
      g->h = fmax(MIN_PLOT, avail * p->panel[i].weight / wsum);
      y += g->h + gaps[i];
    }
    resolve_panel_axes(rc);

    /* Margins from what the ticks turned out to be. */
    double ytw = 0, cbar = 0, x_over_l = 0, x_over_r = 0;
    set_font(cr, FS_TICK, 0);
    for (int i = 0; i < p->n_panels; i++) {
      panel_geo *g = &rc->g[i];
      ytw = fmax(ytw, max_tick_label_width(rc, &g->ay.t));
      cbar = fmax(cbar, cbar_extent(rc, i) + legend_outside_extent(rc, i));
      if (g->show_xticks && g->ax.t.n > 0) {
        char buf[64];
        plot_tick_label(&g->ax.t, 0, buf, sizeof buf);
        double u0 = (ascale(&g->ax, g->ax.t.v[0]) - g->ax.tlo) / (g->ax.thi - g->ax.tlo) * g->w;
        x_over_l = fmax(x_over_l, text_width(cr, buf) / 2 - u0);
        plot_tick_label(&g->ax.t, g->ax.t.n - 1, buf, sizeof buf);
        double u1 = (ascale(&g->ax, g->ax.t.v[g->ax.t.n - 1]) - g->ax.tlo) /
                    (g->ax.thi - g->ax.tlo) * g->w;
        x_over_r = fmax(x_over_r, text_width(cr, buf) / 2 - (g->w - u1));
      }
    }
    left = PAGE_PAD + (any_ylabel ? rc->label_h + LABEL_PAD : 0) + ytw + TICK_PAD + TICK_LEN;
    left = fmax(left, PAGE_PAD + x_over_l);
    right = PAGE_PAD + fmax(cbar, fmax(0, x_over_r)) + (cbar > 0 ? 0 : 4);
  }
}

/* ---- drawing the data ---- */

static void set_dash(cairo_t *cr, whirl_plot_dash d, double lw) {
  double u = fmax(lw, 0.8);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  switch (d) {
  case WHIRL_PLOT_DASHED: {
    double a[2] = {3.7 * u, 1.6 * u};
    cairo_set_dash(cr, a, 2, 0);
    break;
  }
  case WHIRL_PLOT_DOTTED: {
    double a[2] = {0, 2.0 * u};
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_dash(cr, a, 2, 0);
    break;
  }
  case WHIRL_PLOT_DASHDOT: {
    double a[4] = {6.4 * u, 1.6 * u, 1.0 * u, 1.6 * u};
    cairo_set_dash(cr, a, 4, 0);
    break;
  }
  case WHIRL_PLOT_SOLID:
  default:
    cairo_set_dash(cr, NULL, 0, 0);
    break;
  }
}

static double line_width(const whirl_plot_style *st) {
  return st->width == 0 ? DEFAULT_LW : st->width;
}
static double marker_size(const whirl_plot_style *st) {
  if (st->marker_size > 0) return st->marker_size;
  return st->marker == WHIRL_PLOT_MARKER_DOT ? DEFAULT_DOT : DEFAULT_MARKER;
}

/* Rectangle used to clip data paths: the plot area grown by a margin so
 * clipped ends and round joins fall outside the visible area. */
static void clip_rect(const panel_geo *g, double margin, double r[4]) {
  r[0] = g->x - margin;
  r[1] = g->x + g->w + margin;
  r[2] = g->y - margin;
  r[3] = g->y + g->h + margin;
}

/* Append the polyline to the current path, clipped; breaks at bad points. */
static void path_polyline(cairo_t *cr, const panel_geo *g, const double *x, const double *y,
                          size_t n) {
  double r[4];
  clip_rect(g, 8, r);
  int have_prev = 0, pen = 0;
  double px = 0, py = 0, lx = 0, ly = 0; /* previous point; pen position */
  for (size_t i = 0; i < n; i++) {
    double X, Y;
    if (!to_dev(g, x[i], y[i], &X, &Y)) {
      have_prev = pen = 0;
      continue;
    }
    if (have_prev) {
      double ax = px, ay = py, bx = X, by = Y;
      if (clip_segment(r, &ax, &ay, &bx, &by)) {
        if (!pen || ax != lx || ay != ly) cairo_move_to(cr, ax, ay);
        cairo_line_to(cr, bx, by);
        pen = 1;
        lx = bx;
        ly = by;
      } else {
        pen = 0;
      }
    }
    px = X;
    py = Y;
    have_prev = 1;
  }
}

static void marker_path(cairo_t *cr, whirl_plot_marker m, double X, double Y, double s) {
  double h = s / 2;
  switch (m) {
  case WHIRL_PLOT_MARKER_CIRCLE:
    cairo_new_sub_path(cr);
    cairo_arc(cr, X, Y, h, 0, 2 * PLOT_PI);
    cairo_close_path(cr);
    break;
  case WHIRL_PLOT_MARKER_SQUARE:
    cairo_rectangle(cr, X - 0.85 * h, Y - 0.85 * h, 1.7 * h, 1.7 * h);
    break;
  case WHIRL_PLOT_MARKER_DIAMOND:
    cairo_move_to(cr, X, Y - 1.1 * h);
    cairo_line_to(cr, X + 0.8 * h, Y);
    cairo_line_to(cr, X, Y + 1.1 * h);
    cairo_line_to(cr, X - 0.8 * h, Y);
    cairo_close_path(cr);
    break;
  case WHIRL_PLOT_MARKER_TRIANGLE:
    cairo_move_to(cr, X, Y - 1.1 * h);
    cairo_line_to(cr, X + h, Y + 0.65 * h);
    cairo_line_to(cr, X - h, Y + 0.65 * h);
    cairo_close_path(cr);
    break;
  case WHIRL_PLOT_MARKER_CROSS:
    cairo_move_to(cr, X - 0.75 * h, Y - 0.75 * h);
    cairo_line_to(cr, X + 0.75 * h, Y + 0.75 * h);
    cairo_move_to(cr, X - 0.75 * h, Y + 0.75 * h);
    cairo_line_to(cr, X + 0.75 * h, Y - 0.75 * h);
    break;
  case WHIRL_PLOT_MARKER_PLUS:
    cairo_move_to(cr, X - h, Y);
    cairo_line_to(cr, X + h, Y);
    cairo_move_to(cr, X, Y - h);
    cairo_line_to(cr, X, Y + h);
    break;
  case WHIRL_PLOT_MARKER_DOT:
    cairo_rectangle(cr, X - h, Y - h, s, s);
    break;
  case WHIRL_PLOT_MARKER_NONE:
  default:
    break;
  }
}

static int marker_stroked(whirl_plot_marker m) {
  return m == WHIRL_PLOT_MARKER_CROSS || m == WHIRL_PLOT_MARKER_PLUS;
}

/* Paint the current path of markers in colour c. */
static void finish_markers(cairo_t *cr, const whirl_plot_style *st, whirl_rgba c) {
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  double lw = fmax(0.8, fmin(line_width(st) > 0 ? line_width(st) : DEFAULT_LW, 1.5));
  if (marker_stroked(st->marker)) {
    set_color(cr, c);
    cairo_set_line_width(cr, lw);
    cairo_stroke(cr);
  } else if (st->marker_open) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill_preserve(cr);
    set_color(cr, c);
    cairo_set_line_width(cr, lw);
    cairo_stroke(cr);
  } else {
    set_color(cr, c);
    cairo_fill(cr);
  }
}

static void draw_line(render_ctx *rc, const panel_geo *g, const plot_series *s) {
  cairo_t *cr = rc->cr;
  double lw = line_width(&s->style);
  if (lw > 0 && s->n > 1) {
    cairo_new_path(cr);
    path_polyline(cr, g, s->x, s->y, s->n);
    set_color(cr, s->color);
    cairo_set_line_width(cr, lw);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    set_dash(cr, s->style.dash, lw);
    cairo_stroke(cr);
  }
  if (s->style.marker != WHIRL_PLOT_MARKER_NONE) {
    double ms = marker_size(&s->style), r[4];
    clip_rect(g, ms, r);
    cairo_new_path(cr);
    for (size_t i = 0; i < s->n; i++) {
      double X, Y;
      if (!to_dev(g, s->x[i], s->y[i], &X, &Y)) continue;
      if (X < r[0] || X > r[1] || Y < r[2] || Y > r[3]) continue;
      marker_path(cr, s->style.marker, X, Y, ms);
    }
    finish_markers(cr, &s->style, s->color);
  }
}

static void draw_line_colored(render_ctx *rc, const panel_geo *g, const plot_series *s) {
  cairo_t *cr = rc->cr;
  double lw = line_width(&s->style), r[4];
  clip_rect(g, 8, r);
  if (lw > 0 && s->n > 1) {
    cairo_set_line_width(cr, lw);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    set_dash(cr, s->style.dash, lw);
    /* Round caps hide the seams between runs of different colour. */
    if (s->style.dash == WHIRL_PLOT_SOLID) cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    int run_bin = -1;
    double lx = 0, ly = 0;
    int pen = 0;
    cairo_new_path(cr);
    for (size_t i = 1; i < s->n; i++) {
      double X0, Y0, X1, Y1;
      /* Mean of the ends; inf with a finite end stays inf (clamps), inf - inf is NaN. */
      double t = color_t(g, 0.5 * (s->c[i - 1] + s->c[i]));
      if (isnan(t) ||
          !to_dev(g, s->x[i - 1], s->y[i - 1], &X0, &Y0) || !to_dev(g, s->x[i], s->y[i], &X1, &Y1) ||
          !clip_segment(r, &X0, &Y0, &X1, &Y1)) {
        pen = 0;
        continue;
      }
      int bin = lut_index(t);
      if (bin != run_bin) {
        if (run_bin >= 0) {
          set_color(cr, g->lut[run_bin]);
          cairo_stroke(cr);
        }
        run_bin = bin;
        pen = 0;
      }
      if (!pen || X0 != lx || Y0 != ly) cairo_move_to(cr, X0, Y0);
      cairo_line_to(cr, X1, Y1);
      pen = 1;
      lx = X1;
      ly = Y1;
    }
    if (run_bin >= 0) {
      set_color(cr, g->lut[run_bin]);
      cairo_stroke(cr);
    }
    cairo_new_path(cr);
  }
  if (s->style.marker != WHIRL_PLOT_MARKER_NONE) {
    double ms = marker_size(&s->style);
    for (size_t i = 0; i < s->n; i++) {
      double X, Y, t = color_t(g, s->c[i]);
      if (isnan(t) || !to_dev(g, s->x[i], s->y[i], &X, &Y)) continue;
      if (X < r[0] || X > r[1] || Y < r[2] || Y > r[3]) continue;
      cairo_new_path(cr);
      marker_path(cr, s->style.marker, X, Y, ms);
      finish_markers(cr, &s->style, g->lut[lut_index(t)]);
    }
  }
}

/* Open-addressing set of 64-bit keys (0 reserved as empty). */
typedef struct keyset {
  uint64_t *k;
  size_t mask;
  size_t count, limit; /* stop inserting at limit (70% full): no endless probing */
} keyset;

static uint64_t mix64(uint64_t x) { /* splitmix64 finaliser */
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
/* 1 when key was new (or the set is full, so the caller just draws). */
static int keyset_insert(keyset *ks, uint64_t key) {
  if (ks->count >= ks->limit) return 1;
  size_t i = (size_t)mix64(key) & ks->mask;
  while (ks->k[i]) {
    if (ks->k[i] == key) return 0;
    i = (i + 1) & ks->mask;
  }
  ks->k[i] = key;
  ks->count++;
  return 1;
}

typedef struct dev_pt {
  float x, y; /* [pt] */
  int bin;    /* colour table index, 0 for single-colour */
} dev_pt;

static void draw_scatter(render_ctx *rc, const panel_geo *g, const plot_series *s) {
  cairo_t *cr = rc->cr;
  if (s->n == 0) return;
  double ms = marker_size(&s->style), r[4];
  clip_rect(g, ms, r);
  int colored = s->c != NULL;
  int opaque = colored || s->color.a >= 1;
  dev_pt *pt = malloc(s->n * sizeof *pt);
  if (!pt) {
    rc->status = WHIRL_ENOMEM;
    return;
  }
  /* Quarter-point cells (a PNG pixel is half a point): drawing an opaque
   * marker twice into the same cell changes nothing visible. */
  keyset ks = {NULL, 0, 0, 0};
  if (opaque && s->n > 64) {
    size_t cap = 64; /* at most 2^24 slots (128 MB) however many points */
    while (cap < 2 * s->n && cap < ((size_t)1 << 24)) cap <<= 1;
    ks.k = calloc(cap, sizeof *ks.k);
    ks.mask = cap - 1;
    ks.limit = cap / 10 * 7;
  }
  size_t m = 0;
  int count[PLOT_LUT_N] = {0};
  for (size_t i = 0; i < s->n; i++) {
    double X, Y;
    if (!to_dev(g, s->x[i], s->y[i], &X, &Y)) continue;
    if (X < r[0] || X > r[1] || Y < r[2] || Y > r[3]) continue;
    int bin = 0;
    if (colored) {
      double t = color_t(g, s->c[i]);
      if (isnan(t)) continue;
      bin = lut_index(t);
    }
    if (ks.k) {
      uint64_t qx = (uint64_t)(int64_t)floor((X - r[0]) * 4) & 0xFFFFFu;
      uint64_t qy = (uint64_t)(int64_t)floor((Y - r[2]) * 4) & 0xFFFFFu;
      uint64_t key = ((uint64_t)bin << 40 | qx << 20 | qy) + 1;
      if (!keyset_insert(&ks, key)) continue;
    }
    pt[m].x = (float)X;
    pt[m].y = (float)Y;
    pt[m].bin = bin;
    count[bin]++;
    m++;
  }
  free(ks.k);
  if (!colored) {
    cairo_new_path(cr);
    for (size_t i = 0; i < m; i++) marker_path(cr, s->style.marker, pt[i].x, pt[i].y, ms);
    finish_markers(cr, &s->style, s->color);
  } else {
    /* One path per colour: counting sort by table index. */
    size_t start[PLOT_LUT_N + 1];
    start[0] = 0;
    for (int b = 0; b < PLOT_LUT_N; b++) start[b + 1] = start[b] + (size_t)count[b];
    size_t *order = malloc((m ? m : 1) * sizeof *order);
    if (!order) {
      free(pt);
      rc->status = WHIRL_ENOMEM;
      return;
    }
    size_t pos[PLOT_LUT_N];
    memcpy(pos, start, sizeof pos);
    for (size_t i = 0; i < m; i++) order[pos[pt[i].bin]++] = i;
    for (int b = 0; b < PLOT_LUT_N; b++) {
      if (start[b] == start[b + 1]) continue;
      cairo_new_path(cr);
      for (size_t j = start[b]; j < start[b + 1]; j++)
        marker_path(cr, s->style.marker, pt[order[j]].x, pt[order[j]].y, ms);
      finish_markers(cr, &s->style, g->lut[b]);
    }
    free(order);
  }
  free(pt);
}

static void draw_abline(render_ctx *rc, const panel_geo *g, const plot_series *s) {
  cairo_t *cr = rc->cr;
  double lw = line_width(&s->style);
  if (!(lw > 0)) lw = DEFAULT_LW;
  cairo_new_path(cr);
  if (s->kind == PLOT_VLINE) {
    double X = dev_x(g, s->x0);
    if (!isfinite(X) || X < g->x - 1 || X > g->x + g->w + 1) return;
    cairo_move_to(cr, X, g->y);
    cairo_line_to(cr, X, g->y + g->h);
  } else {
    /* Sampled evenly in the axis scale, so curved images on log axes are right. */
    enum { NS = 257 };
    double xs[NS], ys[NS];
    int ns = (g->ax.log || g->ay.log) ? NS : 2;
    for (int i = 0; i < ns; i++) {
      double u = g->ax.tlo + (g->ax.thi - g->ax.tlo) * i / (ns - 1);
      xs[i] = g->ax.log ? pow(10.0, u) : u;
      ys[i] = s->x0 * xs[i] + s->y0;
    }
    path_polyline(cr, g, xs, ys, (size_t)ns);
  }
  set_color(cr, s->color);
  cairo_set_line_width(cr, lw);
  set_dash(cr, s->style.dash, lw);
  cairo_stroke(cr);
}

/* Device coordinate of v clamped to the plot area (bands may extend past it). */
static double clamp_dev(double X, double lo, double hi) {
  if (isnan(X)) return lo;
  return X < lo ? lo : X > hi ? hi : X;
}

static void draw_band(render_ctx *rc, const panel_geo *g, const plot_series *s) {
  cairo_t *cr = rc->cr;
  cairo_new_path(cr);
  if (s->axis == WHIRL_PLOT_X) {
    double a = clamp_dev(dev_x(g, s->x0), g->x, g->x + g->w);
    double b = clamp_dev(dev_x(g, s->x1), g->x, g->x + g->w);
    if (s->x1 <= 0 && g->ax.log) return;
    cairo_rectangle(cr, fmin(a, b), g->y, fmax(fabs(b - a), 0.5), g->h);
  } else {
    double a = clamp_dev(dev_y(g, s->x0), g->y, g->y + g->h);
    double b = clamp_dev(dev_y(g, s->x1), g->y, g->y + g->h);
    if (s->x1 <= 0 && g->ay.log) return;
    cairo_rectangle(cr, g->x, fmin(a, b), g->w, fmax(fabs(b - a), 0.5));
  }
  set_color(cr, s->color);
  cairo_fill(cr);
}

static void draw_heatmap(render_ctx *rc, const panel_geo *g, const plot_series *s) {
  cairo_t *cr = rc->cr;
  if (s->n == 0) return;
  if ((g->ax.log && !(s->x0 > 0 && s->x1 > 0)) || (g->ay.log && !(s->y0 > 0 && s->y1 > 0))) return;
  double X0 = dev_x(g, s->x0), X1 = dev_x(g, s->x1), Y0 = dev_y(g, s->y0), Y1 = dev_y(g, s->y1);
  if (!isfinite(X0) || !isfinite(X1) || !isfinite(Y0) || !isfinite(Y1)) return;
  if (fabs(X1 - X0) > 1e7 || fabs(Y1 - Y0) > 1e7) return; /* absurdly zoomed in */
  /* SVG viewers smooth embedded images; repeat pixels so cells stay sharp. */
  int k = 1;
  if (rc->svg) {
    size_t side = s->nx > s->ny ? s->nx : s->ny;
    k = (int)(1024 / (side ? side : 1));
    k = k < 1 ? 1 : k > 16 ? 16 : k;
  }
  int W = (int)s->nx * k, H = (int)s->ny * k;
  if (W > 32767 || H > 32767) k = 1, W = (int)s->nx, H = (int)s->ny;
  cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
  if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(img);
    rc->status = WHIRL_ENOMEM;
    return;
  }
  cairo_surface_flush(img);
  unsigned char *data = cairo_image_surface_get_data(img);
  int stride = cairo_image_surface_get_stride(img);
  for (size_t j = 0; j < s->ny; j++) {
    for (size_t i = 0; i < s->nx; i++) {
      double t = color_t(g, s->c[j * s->nx + i]);
      uint32_t px = 0; /* transparent */
      if (!isnan(t)) {
        whirl_rgba c = g->lut[lut_index(t)];
        uint32_t R = (uint32_t)lrint(c.r * 255), G = (uint32_t)lrint(c.g * 255),
                 B = (uint32_t)lrint(c.b * 255);
        px = 0xFF000000u | R << 16 | G << 8 | B;
      }
      /* Row 0 of the grid is at y0, the bottom of the image. */
      for (int a = 0; a < k; a++) {
        uint32_t *row = (uint32_t *)(data + (size_t)((s->ny - 1 - j) * (size_t)k + (size_t)a) * (size_t)stride);
        for (int b = 0; b < k; b++) row[i * (size_t)k + (size_t)b] = px;
      }
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_save(cr);
  cairo_rectangle(cr, g->x, g->y, g->w, g->h);
  cairo_clip(cr);
  cairo_translate(cr, X0, Y1);
  cairo_scale(cr, (X1 - X0) / W, (Y0 - Y1) / H);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
  cairo_rectangle(cr, 0, 0, W, H);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_surface_destroy(img);
}

static void draw_text_item(render_ctx *rc, const panel_geo *g, const plot_series *s) {
  double X, Y;
  if (!to_dev(g, s->x0, s->y0, &X, &Y)) return;
  if (X < g->x - 0.5 || X > g->x + g->w + 0.5 || Y < g->y - 0.5 || Y > g->y + g->h + 0.5) return;
  set_font(rc->cr, FS_SMALL, 0);
  set_color(rc->cr, s->color);
  const double inside[4] = {g->x + 2, g->y + 2, g->x + g->w - 2, g->y + g->h - 2};
  show_text_box(rc->cr, s->text, X + s->dx, Y - s->dy, s->anchor, 1, inside);
}

/* ---- axes, legend, colour bar ---- */

static void draw_grid(render_ctx *rc, const panel_geo *g) {
  cairo_t *cr = rc->cr;
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (int pass = 0; pass < 2; pass++) {
    const axis_geo *axes[2] = {&g->ax, &g->ay};
    cairo_new_path(cr);
    for (int a = 0; a < 2; a++) {
      const plot_ticks *t = &axes[a]->t;
      int n = pass ? t->n : t->n_minor;
      const double *v = pass ? t->v : t->minor;
      for (int i = 0; i < n; i++) {
        if (a == 0) {
          double X = dev_x(g, v[i]);
          if (X <= g->x + 0.1 || X >= g->x + g->w - 0.1) continue;
          cairo_move_to(cr, X, g->y);
          cairo_line_to(cr, X, g->y + g->h);
        } else {
          double Y = dev_y(g, v[i]);
          if (Y <= g->y + 0.1 || Y >= g->y + g->h - 0.1) continue;
          cairo_move_to(cr, g->x, Y);
          cairo_line_to(cr, g->x + g->w, Y);
        }
      }
    }
    set_color(cr, pass ? GRID : GRID_MINOR);
    cairo_set_line_width(cr, pass ? 0.5 : 0.4);
    cairo_stroke(cr);
  }
}

static void draw_axes(render_ctx *rc, int idx) {
  cairo_t *cr = rc->cr;
  const panel_geo *g = &rc->g[idx];
  const plot_panel *pn = &rc->p->panel[idx];
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  set_color(cr, INK);
  cairo_set_line_width(cr, FRAME_W);
  cairo_rectangle(cr, g->x, g->y, g->w, g->h);
  cairo_stroke(cr);

  /* Ticks outward on the bottom and left, minor ones shorter. */
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_new_path(cr);
  for (int minor = 0; minor < 2; minor++) {
    double len = minor ? MINOR_LEN : TICK_LEN;
    int nx = minor ? g->ax.t.n_minor : g->ax.t.n, ny = minor ? g->ay.t.n_minor : g->ay.t.n;
    for (int i = 0; i < nx; i++) {
      double X = dev_x(g, minor ? g->ax.t.minor[i] : g->ax.t.v[i]);
      if (X < g->x - 0.01 || X > g->x + g->w + 0.01) continue;
      cairo_move_to(cr, X, g->y + g->h);
      cairo_line_to(cr, X, g->y + g->h + len);
    }
    for (int i = 0; i < ny; i++) {
      double Y = dev_y(g, minor ? g->ay.t.minor[i] : g->ay.t.v[i]);
      if (Y < g->y - 0.01 || Y > g->y + g->h + 0.01) continue;
      cairo_move_to(cr, g->x, Y);
      cairo_line_to(cr, g->x - len, Y);
    }
  }
  cairo_set_line_width(cr, FRAME_W);
  cairo_stroke(cr);

  set_font(cr, FS_TICK, 0);
  char buf[64];
  if (g->show_xticks)
    for (int i = 0; i < g->ax.t.n; i++) {
      plot_tick_label(&g->ax.t, i, buf, sizeof buf);
      show_anchored(cr, buf, dev_x(g, g->ax.t.v[i]), g->y + g->h + TICK_LEN + TICK_PAD,
                    WHIRL_PLOT_N, 0);
    }
  for (int i = 0; i < g->ay.t.n; i++) {
    plot_tick_label(&g->ay.t, i, buf, sizeof buf);
    show_anchored(cr, buf, g->x - TICK_LEN - TICK_PAD, dev_y(g, g->ay.t.v[i]), WHIRL_PLOT_E, 0);
  }

  if (g->show_xlabel) {
    fit_size(cr, g->xlabel, FS_LABEL, 0, g->w + 40);
    double top = g->y + g->h + TICK_LEN + TICK_PAD + rc->tick_h + LABEL_PAD;
    show_anchored(cr, g->xlabel, g->x + g->w / 2, top, WHIRL_PLOT_N, 0);
  }
  if (pn->ylabel) {
    cairo_save(cr);
    fit_size(cr, pn->ylabel, FS_LABEL, 0, g->h + 2 * TICK_LEN + 20);
    cairo_translate(cr, PAGE_PAD, g->y + g->h / 2);
    cairo_rotate(cr, -PLOT_PI / 2);
    show_anchored(cr, pn->ylabel, 0, 0, WHIRL_PLOT_N, 0);
    cairo_restore(cr);
  }
}

static void draw_colorbar(render_ctx *rc, int idx) {
  cairo_t *cr = rc->cr;
  const panel_geo *g = &rc->g[idx];
  const plot_panel *pn = &rc->p->panel[idx];
  if (!g->show_cbar) return;
  double bx = g->x + g->w + CBAR_GAP, by = g->y, bh = g->h;
  cairo_pattern_t *grad = cairo_pattern_create_linear(0, by + bh, 0, by);
  for (int i = 0; i <= 64; i++) {
    whirl_rgba c = g->lut[lut_index(i / 64.0)];
    cairo_pattern_add_color_stop_rgb(grad, i / 64.0, c.r, c.g, c.b);
  }
  cairo_rectangle(cr, bx, by, CBAR_W, bh);
  cairo_set_source(cr, grad);
  cairo_fill(cr);
  cairo_pattern_destroy(grad);
  set_color(cr, INK);
  cairo_set_line_width(cr, FRAME_W * 0.8);
  cairo_rectangle(cr, bx, by, CBAR_W, bh);
  cairo_stroke(cr);

  axis_geo ca = {.log = g->clog, .lo = g->cmin, .hi = g->cmax, .t = g->ct};
  axis_finish(&ca);
  set_font(cr, FS_TICK, 0);
  char buf[64];
  double tx = bx + CBAR_W;
  cairo_new_path(cr);
  for (int minor = 0; minor < 2; minor++) {
    int n = minor ? ca.t.n_minor : ca.t.n;
    for (int i = 0; i < n; i++) {
      double v = minor ? ca.t.minor[i] : ca.t.v[i];
      double Y = by + bh - (ascale(&ca, v) - ca.tlo) / (ca.thi - ca.tlo) * bh;
      if (Y < by - 0.01 || Y > by + bh + 0.01) continue;
      cairo_move_to(cr, tx, Y);
      cairo_line_to(cr, tx + (minor ? MINOR_LEN : TICK_LEN - 1), Y);
    }
  }
  cairo_set_line_width(cr, FRAME_W * 0.8);
  cairo_stroke(cr);
  double wmax = 0;
  for (int i = 0; i < ca.t.n; i++) {
    double Y = by + bh - (ascale(&ca, ca.t.v[i]) - ca.tlo) / (ca.thi - ca.tlo) * bh;
    plot_tick_label(&ca.t, i, buf, sizeof buf);
    wmax = fmax(wmax, text_width(cr, buf));
    show_anchored(cr, buf, tx + TICK_LEN - 1 + TICK_PAD, Y, WHIRL_PLOT_W, 0);
  }
  if (pn->clabel) {
    cairo_save(cr);
    fit_size(cr, pn->clabel, FS_LABEL, 0, bh + 20);
    cairo_translate(cr, tx + TICK_LEN - 1 + TICK_PAD + wmax + LABEL_PAD, by + bh / 2);
    cairo_rotate(cr, -PLOT_PI / 2); /* reads bottom-up like the y label; N = box to the right */
    show_anchored(cr, pn->clabel, 0, 0, WHIRL_PLOT_N, 0);
    cairo_restore(cr);
  }
}

/* Legend sample for a series in the box (x, y, w, h). */
static void legend_sample(render_ctx *rc, const panel_geo *g, const plot_series *s, double x,
                          double y, double w, double h) {
  cairo_t *cr = rc->cr;
  double ym = y + h / 2;
  if (s->kind == PLOT_BAND) {
    cairo_rectangle(cr, x + 2, y + 1.5, w - 4, h - 3);
    set_color(cr, s->color);
    cairo_fill(cr);
    return;
  }
  double lw = line_width(&s->style);
  if (s->kind == PLOT_LINE_COLORED) {
    if (lw > 0) { /* the line's dash over a stretch of the colour map */
      cairo_pattern_t *grad = cairo_pattern_create_linear(x, ym, x + w, ym);
      for (int k = 0; k <= 4; k++) {
        whirl_rgba c = g->lut[lut_index(0.15 + 0.7 * k / 4.0)];
        cairo_pattern_add_color_stop_rgb(grad, k / 4.0, c.r, c.g, c.b);
      }
      cairo_move_to(cr, x, ym);
      cairo_line_to(cr, x + w, ym);
      cairo_set_source(cr, grad);
      cairo_set_line_width(cr, lw);
      set_dash(cr, s->style.dash, lw);
      cairo_stroke(cr);
      cairo_pattern_destroy(grad);
    }
    if (s->style.marker != WHIRL_PLOT_MARKER_NONE) {
      marker_path(cr, s->style.marker, x + w / 2, ym, marker_size(&s->style));
      finish_markers(cr, &s->style, g->lut[lut_index(0.85)]);
    }
    return;
  }
  if (s->kind == PLOT_SCATTER && s->c) { /* three markers across the colour map */
    whirl_plot_style st = s->style;
    double ms = fmin(fmax(marker_size(&st), 3.5), 0.3 * w);
    st.marker_size = ms;
    for (int k = 0; k < 3; k++) {
      cairo_new_path(cr);
      marker_path(cr, st.marker, x + ms / 2 + (w - ms) * k / 2.0, ym, ms);
      finish_markers(cr, &st, g->lut[lut_index(0.1 + 0.4 * k)]);
    }
    return;
  }
  if (s->kind != PLOT_SCATTER && lw > 0) {
    cairo_move_to(cr, x, ym);
    cairo_line_to(cr, x + w, ym);
    set_color(cr, s->color);
    cairo_set_line_width(cr, lw);
    set_dash(cr, s->style.dash, lw);
    cairo_stroke(cr);
  }
  if (s->style.marker != WHIRL_PLOT_MARKER_NONE) {
    whirl_plot_style st = s->style;
    if (s->kind == PLOT_SCATTER && marker_size(&st) < 4) st.marker_size = 4; /* visible sample */
    marker_path(cr, st.marker, x + w / 2, ym, marker_size(&st));
    finish_markers(cr, &st, s->color);
  }
}

/* Data points of the panel inside a device box (sampled on long series). */
static size_t points_in_box(const panel_geo *g, const plot_panel *pn, double bx, double by,
                            double bw, double bh) {
  size_t hits = 0;
  for (size_t k = 0; k < pn->n_series; k++) {
    const plot_series *s = &pn->s[k];
    if (s->kind == PLOT_HEATMAP && s->n) hits += 1;
    if (s->kind == PLOT_TEXT) { /* covering a label is worse than covering a point */
      double X, Y;
      if (to_dev(g, s->x0, s->y0, &X, &Y) && X + s->dx >= bx - 10 && X + s->dx <= bx + bw + 10 &&
          Y - s->dy >= by - 6 && Y - s->dy <= by + bh + 6)
        hits += 40;
      continue;
    }
    if (s->kind == PLOT_VLINE) {
      double X = dev_x(g, s->x0);
      if (X >= bx && X <= bx + bw) hits += 10;
      continue;
    }
    if (s->kind == PLOT_ABLINE) {
      for (int i = 0; i <= 64; i++) {
        double u = g->ax.tlo + (g->ax.thi - g->ax.tlo) * i / 64.0, xv = g->ax.log ? pow(10.0, u) : u;
        double X, Y;
        if (to_dev(g, xv, s->x0 * xv + s->y0, &X, &Y) && X >= bx && X <= bx + bw && Y >= by &&
            Y <= by + bh)
          hits++;
      }
      continue;
    }
    if (!(s->kind == PLOT_LINE || s->kind == PLOT_LINE_COLORED || s->kind == PLOT_SCATTER))
      continue;
    size_t stride = s->n > 4000 ? s->n / 4000 : 1;
    for (size_t i = 0; i < s->n; i += stride) {
      double X, Y;
      if (to_dev(g, s->x[i], s->y[i], &X, &Y) && X >= bx && X <= bx + bw && Y >= by &&
          Y <= by + bh)
        hits += stride;
      /* Also the midpoint of line segments, so lines crossing the box count. */
      if (s->kind != PLOT_SCATTER && i + 1 < s->n && stride == 1) {
        double X2, Y2;
        if (to_dev(g, 0.5 * (s->x[i] + s->x[i + 1]), 0.5 * (s->y[i] + s->y[i + 1]), &X2, &Y2) &&
            X2 >= bx && X2 <= bx + bw && Y2 >= by && Y2 <= by + bh)
          hits++;
      }
    }
  }
  return hits;
}

#define LEG_PAD 4.0   /* legend box padding */
#define LEG_SAMPLE 20.0
#define LEG_GAP 5.0
#define LEG_INSET 6.0 /* legend box from the plot frame */
#define LEG_OUT_GAP 8.0

/* Size of a panel's legend box; 0 when it has no labelled series. */
static int legend_size(render_ctx *rc, int idx, double *bw, double *bh, double *row) {
  cairo_t *cr = rc->cr;
  const plot_panel *pn = &rc->p->panel[idx];
  if (!pn->legend) return 0;
  set_font(cr, FS_SMALL, 0);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  size_t n = 0;
  double tw = 0;
  for (size_t k = 0; k < pn->n_series; k++)
    if (pn->s[k].label) {
      n++;
      tw = fmax(tw, text_width(cr, pn->s[k].label));
    }
  if (n == 0) return 0;
  *row = fmax(fe.ascent + fe.descent + 2, 7);
  *bw = LEG_PAD + LEG_SAMPLE + LEG_GAP + tw + LEG_PAD;
  *bh = 2 * LEG_PAD + *row * (double)n - 2;
  return 1;
}

/* Room an OUTSIDE legend takes right of the panel (and its colour bar). */
static double legend_outside_extent(render_ctx *rc, int idx) {
  double bw, bh, row;
  if (rc->p->panel[idx].legend_corner != WHIRL_PLOT_OUTSIDE || !legend_size(rc, idx, &bw, &bh, &row))
    return 0;
  return LEG_OUT_GAP + bw;
}

static void draw_legend(render_ctx *rc, int idx) {
  cairo_t *cr = rc->cr;
  const panel_geo *g = &rc->g[idx];
  const plot_panel *pn = &rc->p->panel[idx];
  double bw, bh, row;
  if (!legend_size(rc, idx, &bw, &bh, &row)) return;
  whirl_plot_anchor corner = pn->legend_corner;
  double x, y;
  if (corner == WHIRL_PLOT_OUTSIDE) {
    x = g->x + g->w + cbar_extent(rc, idx) + LEG_OUT_GAP;
    y = g->y;
  } else {
    double pos[9][2];
    for (int a = 0; a < 9; a++) {
      int col = a % 3, rw = a / 3; /* 0 W / 1 centre / 2 E; 0 S / 1 middle / 2 N */
      pos[a][0] = col == 0   ? g->x + LEG_INSET
                  : col == 1 ? g->x + (g->w - bw) / 2
                             : g->x + g->w - LEG_INSET - bw;
      pos[a][1] = rw == 2   ? g->y + LEG_INSET
                  : rw == 1 ? g->y + (g->h - bh) / 2
                            : g->y + g->h - LEG_INSET - bh;
    }
    if (corner == WHIRL_PLOT_BEST) {
      static const whirl_plot_anchor order[4] = {WHIRL_PLOT_NE, WHIRL_PLOT_NW, WHIRL_PLOT_SE,
                                                 WHIRL_PLOT_SW};
      size_t best = (size_t)-1;
      for (int j = 0; j < 4; j++) {
        size_t h = points_in_box(g, pn, pos[order[j]][0], pos[order[j]][1], bw, bh);
        if (h < best) {
          best = h;
          corner = order[j];
        }
      }
    }
    x = pos[corner][0];
    y = pos[corner][1];
  }
  cairo_rectangle(cr, x, y, bw, bh);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0.6, 0.6, 0.6, 1);
  cairo_set_line_width(cr, 0.5);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_stroke(cr);
  double yy = y + LEG_PAD;
  for (size_t k = 0; k < pn->n_series; k++) {
    const plot_series *s = &pn->s[k];
    if (!s->label) continue;
    cairo_save(cr);
    legend_sample(rc, g, s, x + LEG_PAD, yy, LEG_SAMPLE, row - 2);
    cairo_restore(cr);
    set_font(cr, FS_SMALL, 0);
    set_color(cr, INK);
    show_anchored(cr, s->label, x + LEG_PAD + LEG_SAMPLE + LEG_GAP, yy + (row - 2) / 2,
                  WHIRL_PLOT_W, 0);
    yy += row;
  }
}

static void draw_panel(render_ctx *rc, int idx) {
  cairo_t *cr = rc->cr;
  const panel_geo *g = &rc->g[idx];
  const plot_panel *pn = &rc->p->panel[idx];
  cairo_save(cr);
  cairo_rectangle(cr, g->x, g->y, g->w, g->h);
  cairo_clip(cr);
  /* Under the data: heat maps, bands, grid, reference lines. */
  for (size_t k = 0; k < pn->n_series; k++)
    if (pn->s[k].kind == PLOT_HEATMAP) draw_heatmap(rc, g, &pn->s[k]);
  for (size_t k = 0; k < pn->n_series; k++)
    if (pn->s[k].kind == PLOT_BAND) draw_band(rc, g, &pn->s[k]);
  if (pn->flags & WHIRL_PLOT_GRID) draw_grid(rc, g);
  for (size_t k = 0; k < pn->n_series; k++)
    if (pn->s[k].kind == PLOT_ABLINE || pn->s[k].kind == PLOT_VLINE) draw_abline(rc, g, &pn->s[k]);
  for (size_t k = 0; k < pn->n_series; k++) {
    const plot_series *s = &pn->s[k];
    if (s->kind == PLOT_LINE)
      draw_line(rc, g, s);
    else if (s->kind == PLOT_LINE_COLORED)
      draw_line_colored(rc, g, s);
    else if (s->kind == PLOT_SCATTER)
      draw_scatter(rc, g, s);
  }
  cairo_restore(cr);
  draw_axes(rc, idx);
  /* Annotations over the frame (so labels near an edge are not cut), then the legend. */
  for (size_t k = 0; k < pn->n_series; k++)
    if (pn->s[k].kind == PLOT_TEXT) draw_text_item(rc, g, &pn->s[k]);
  draw_legend(rc, idx);
  draw_colorbar(rc, idx);
}

static whirl_status render(const whirl_plot *p, cairo_t *cr, int svg) {
#ifdef PLOT_RELEASE_FONT_CACHES
  pthread_once(&release_once, register_release);
#endif
  render_ctx *rc = calloc(1, sizeof *rc);
  if (!rc) return WHIRL_ENOMEM;
  rc->cr = cr;
  rc->p = p;
  rc->svg = svg;
  /* Unhinted metrics: the same layout in every format and resolution. */
  cairo_font_options_t *fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  layout(rc);
  for (int i = 0; i < p->n_panels; i++) draw_panel(rc, i);
  if (p->title) {
    const panel_geo *g = &rc->g[0];
    fit_size(cr, p->title, FS_TITLE, 1, p->width - 2 * PAGE_PAD);
    set_color(cr, INK);
    double cx = g->x + g->w / 2;
    cairo_text_extents_t e;
    cairo_text_extents(cr, p->title, &e);
    if (cx - e.x_advance / 2 < PAGE_PAD) cx = PAGE_PAD + e.x_advance / 2;
    if (cx + e.x_advance / 2 > p->width - PAGE_PAD) cx = p->width - PAGE_PAD - e.x_advance / 2;
    show_anchored(cr, p->title, cx, PAGE_PAD, WHIRL_PLOT_N, 0);
  }
  whirl_status s = rc->status;
  if (!s && cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    s = cairo_status(cr) == CAIRO_STATUS_NO_MEMORY ? WHIRL_ENOMEM : WHIRL_EINTERNAL;
  free(rc);
  return s;
}

/* ---- output ---- */

static cairo_status_t write_fp(void *closure, const unsigned char *data, unsigned int length) {
  FILE *fp = closure;
  return fwrite(data, 1, length, fp) == length ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

static whirl_status cairo_failure(cairo_status_t st, const char *path, whirl_error *err) {
  if (st == CAIRO_STATUS_WRITE_ERROR)
    return whirl_error_set(err, WHIRL_EIO, path, 0, 0, "cannot write plot");
  if (st == CAIRO_STATUS_NO_MEMORY)
    return whirl_error_set(err, WHIRL_ENOMEM, path, 0, 0, "out of memory drawing plot");
  return whirl_error_set(err, WHIRL_EINTERNAL, path, 0, 0, "cairo: %s", cairo_status_to_string(st));
}

static int ext_is(const char *path, const char *ext) {
  const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
  if (!dot || (slash && dot < slash)) return 0;
  dot++;
  size_t n = strlen(ext);
  if (strlen(dot) != n) return 0;
  for (size_t i = 0; i < n; i++) {
    char c = dot[i];
    if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
    if (c != ext[i]) return 0;
  }
  return 1;
}

/* Growable memory sink for cairo streams. */
typedef struct membuf {
  unsigned char *d;
  size_t n, cap;
} membuf;

static cairo_status_t write_mem(void *closure, const unsigned char *data, unsigned int length) {
  membuf *b = closure;
  if (length > SIZE_MAX - b->n) return CAIRO_STATUS_NO_MEMORY;
  if (b->n + length > b->cap) {
    size_t cap = b->cap ? b->cap : 65536;
    while (cap < b->n + length) {
      if (cap > SIZE_MAX / 2) return CAIRO_STATUS_NO_MEMORY;
      cap *= 2;
    }
    unsigned char *d = realloc(b->d, cap);
    if (!d) return CAIRO_STATUS_NO_MEMORY;
    b->d = d;
    b->cap = cap;
  }
  memcpy(b->d + b->n, data, length);
  b->n += length;
  return CAIRO_STATUS_SUCCESS;
}

/* cairo names SVG elements "surfaceN" and "imageN" after process-wide
 * surface counters, so the same figure saved twice differs.  Renumber them
 * in order of first appearance (ids and references alike, so the mapping is
 * consistent); inside base64 data a '"' or '#' cannot occur, so no payload
 * is touched. */
static int write_svg_renumbered(FILE *fp, const membuf *b) {
  static const char *const prefix[2] = {"surface", "image"};
  unsigned long *map[2] = {NULL, NULL};
  size_t n_map[2] = {0, 0}, cap_map[2] = {0, 0};
  size_t done = 0, i = 0;
  int ok = 1;
  while (ok && i < b->n) {
    unsigned char ch = b->d[i];
    int which = -1;
    size_t plen = 0;
    if (ch == '"' || ch == '#') {
      for (int k = 0; k < 2; k++) {
        plen = strlen(prefix[k]);
        if (b->n - i - 1 > plen && memcmp(b->d + i + 1, prefix[k], plen) == 0 &&
            b->d[i + 1 + plen] >= '0' && b->d[i + 1 + plen] <= '9') {
          which = k;
          break;
        }
      }
    }
    if (which < 0) {
      i++;
      continue;
    }
    size_t j = i + 1 + plen;
    unsigned long v = 0;
    while (j < b->n && b->d[j] >= '0' && b->d[j] <= '9' && v < 100000000UL)
      v = v * 10 + (unsigned long)(b->d[j++] - '0');
    size_t k;
    for (k = 0; k < n_map[which] && map[which][k] != v; k++) {}
    if (k == n_map[which]) {
      if (n_map[which] == cap_map[which]) {
        size_t cap = cap_map[which] ? 2 * cap_map[which] : 16;
        unsigned long *m = realloc(map[which], cap * sizeof *m);
        if (!m) {
          ok = 0;
          break;
        }
        map[which] = m;
        cap_map[which] = cap;
      }
      map[which][n_map[which]++] = v;
    }
    ok &= fwrite(b->d + done, 1, i + 1 - done, fp) == i + 1 - done;
    ok &= fprintf(fp, "%s%zu", prefix[which], k + 1) > 0;
    done = i = j;
  }
  if (ok && done < b->n) ok = fwrite(b->d + done, 1, b->n - done, fp) == b->n - done;
  free(map[0]);
  free(map[1]);
  return ok;
}

static whirl_status save_vector(const whirl_plot *p, const char *path, int pdf, whirl_error *err) {
  whirl_atomic_file f;
  whirl_status s = whirl_atomic_open(&f, path, err);
  if (s) return s;
  cairo_surface_t *surf;
  membuf mb = {NULL, 0, 0};
  if (pdf) {
    surf = cairo_pdf_surface_create_for_stream(write_fp, f.fp, p->width, p->height);
    cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_CREATOR, "whirl");
  } else {
    surf = cairo_svg_surface_create_for_stream(write_mem, &mb, p->width, p->height);
    cairo_svg_surface_restrict_to_version(surf, CAIRO_SVG_VERSION_1_1);
    cairo_svg_surface_set_document_unit(surf, CAIRO_SVG_UNIT_PT);
  }
  cairo_status_t cst = cairo_surface_status(surf);
  if (cst != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surf);
    free(mb.d);
    whirl_atomic_abort(&f);
    return cairo_failure(cst, path, err);
  }
  cairo_t *cr = cairo_create(surf);
  s = render(p, cr, !pdf);
  cairo_destroy(cr);
  cairo_surface_finish(surf);
  cst = cairo_surface_status(surf);
  cairo_surface_destroy(surf);
  if (!s && cst == CAIRO_STATUS_SUCCESS && !pdf && !write_svg_renumbered(f.fp, &mb))
    cst = CAIRO_STATUS_WRITE_ERROR;
  free(mb.d);
  if (s) {
    whirl_atomic_abort(&f);
    return whirl_error_set(err, s, path, 0, 0, "cannot draw plot: %s", whirl_status_string(s));
  }
  if (cst != CAIRO_STATUS_SUCCESS) {
    whirl_atomic_abort(&f);
    return cairo_failure(cst, path, err);
  }
  return whirl_atomic_commit(&f, err);
}

whirl_status whirl_plot_svg(const whirl_plot *p, char **svg, size_t *len, whirl_error *err) {
  if (!svg) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "whirl_plot_svg: no output pointer");
  *svg = NULL;
  if (len) *len = 0;
  if (!p) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "whirl_plot_svg: no figure");
  membuf mb = {NULL, 0, 0};
  cairo_surface_t *surf = cairo_svg_surface_create_for_stream(write_mem, &mb, p->width, p->height);
  cairo_svg_surface_restrict_to_version(surf, CAIRO_SVG_VERSION_1_1);
  cairo_svg_surface_set_document_unit(surf, CAIRO_SVG_UNIT_PT);
  cairo_status_t cst = cairo_surface_status(surf);
  if (cst != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surf);
    free(mb.d);
    return cairo_failure(cst, "<memory>", err);
  }
  cairo_t *cr = cairo_create(surf);
  whirl_status s = render(p, cr, 1);
  cairo_destroy(cr);
  cairo_surface_finish(surf);
  cst = cairo_surface_status(surf);
  cairo_surface_destroy(surf);
  /* the same renumbering as the file writer, through a memory stream */
  char *text = NULL;
  size_t n = 0;
  if (!s && cst == CAIRO_STATUS_SUCCESS) {
    FILE *ms = open_memstream(&text, &n);
    int ok = ms && write_svg_renumbered(ms, &mb);
    if (ms && fclose(ms) != 0) ok = 0;
    if (!ok) cst = CAIRO_STATUS_NO_MEMORY;
  }
  free(mb.d);
  if (s || cst != CAIRO_STATUS_SUCCESS) {
    free(text);
    if (s) return whirl_error_set(err, s, NULL, 0, 0, "cannot draw plot: %s", whirl_status_string(s));
    return cairo_failure(cst, "<memory>", err);
  }
  *svg = text;
  if (len) *len = n;
  return WHIRL_OK;
}

#define PNG_MAX_SIDE 32767
#define PNG_MAX_PIXELS 100000000.0 /* 400 MB of ARGB */

whirl_status whirl_plot_save_png(const whirl_plot *p, const char *path, double scale,
                                 whirl_error *err) {
  if (!p || !path || !*path)
    return whirl_error_set(err, WHIRL_EINVAL, path, 0, 0, "no figure or no path");
  if (!(scale >= 0.1 && scale <= 20))
    return whirl_error_set(err, WHIRL_EINVAL, path, 0, 0, "PNG scale %g outside [0.1, 20]", scale);
  double wpx = nearbyint(p->width * scale), hpx = nearbyint(p->height * scale);
  if (wpx < 1 || hpx < 1 || wpx > PNG_MAX_SIDE || hpx > PNG_MAX_SIDE || wpx * hpx > PNG_MAX_PIXELS)
    return whirl_error_set(err, WHIRL_ELIMIT, path, 0, 0, "PNG of %.0f x %.0f pixels is too large",
                           wpx, hpx);
  whirl_atomic_file f;
  whirl_status s = whirl_atomic_open(&f, path, err);
  if (s) return s;
  cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)wpx, (int)hpx);
  cairo_status_t cst = cairo_surface_status(surf);
  if (cst != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surf);
    whirl_atomic_abort(&f);
    return cairo_failure(cst, path, err);
  }
  cairo_t *cr = cairo_create(surf);
  cairo_scale(cr, wpx / p->width, hpx / p->height);
  s = render(p, cr, 0);
  cairo_destroy(cr);
  cairo_surface_flush(surf);
  if (!s) cst = cairo_surface_write_to_png_stream(surf, write_fp, f.fp);
  cairo_surface_destroy(surf);
  if (s) {
    whirl_atomic_abort(&f);
    return whirl_error_set(err, s, path, 0, 0, "cannot draw plot: %s", whirl_status_string(s));
  }
  if (cst != CAIRO_STATUS_SUCCESS) {
    whirl_atomic_abort(&f);
    return cairo_failure(cst, path, err);
  }
  return whirl_atomic_commit(&f, err);
}

whirl_status whirl_plot_save_free(whirl_plot *p, whirl_status built, const char *path, whirl_error *err) {
  if (!p) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory creating a plot");
  whirl_status s = built;
  if (!s) s = whirl_plot_save(p, path, err);
  else whirl_error_set(err, s, NULL, 0, 0, "could not build the plot for %s (%s)", path, whirl_status_string(s));
  whirl_plot_free(p);
  return s;
}

whirl_status whirl_plot_save(const whirl_plot *p, const char *path, whirl_error *err) {
  if (!p || !path || !*path)
    return whirl_error_set(err, WHIRL_EINVAL, path, 0, 0, "no figure or no path");
  if (ext_is(path, "png")) return whirl_plot_save_png(p, path, WHIRL_PLOT_PNG_SCALE, err);
  if (ext_is(path, "svg")) return save_vector(p, path, 0, err);
  if (ext_is(path, "pdf")) return save_vector(p, path, 1, err);
  return whirl_error_set(err, WHIRL_EINVAL, path, 0, 0,
                         "unknown plot format (use .svg, .png or .pdf)");
}
