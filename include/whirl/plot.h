/* whirl: 2-D technical charts (Campbell, Bode, polar, orbit, mode shape,
 * scatter, heat map) drawn with cairo to SVG, PNG or PDF.
 *
 * A figure holds 1..WHIRL_PLOT_MAX_PANELS panels stacked vertically (panel 0
 * on top).  Every call copies what it is given into the figure; nothing is
 * drawn until whirl_plot_save, so autoscaling sees all series and one figure
 * can be saved to several formats.  Sizes are in points (1 pt = 1/72 in).
 *
 *   whirl_plot *p = whirl_plot_new(360, 270, 1);
 *   whirl_plot_axes(p, 0, "speed [rpm]", "frequency [Hz]", WHIRL_PLOT_GRID);
 *   whirl_plot_style fw = {.color = whirl_plot_palette(0), .label = "forward"};
 *   whirl_plot_line(p, 0, rpm, f1, n, &fw);
 *   whirl_plot_abline(p, 0, 1.0 / 60, 0, &(whirl_plot_style){.dash = WHIRL_PLOT_DASHED,
 *                                                               .label = "1X"});
 *   whirl_plot_legend(p, 0, WHIRL_PLOT_BEST);
 *   whirl_plot_save(p, "campbell.svg", &err);
 *   whirl_plot_free(p);
 *
 * Data rules (all series): points with a non-finite coordinate (or, on a log
 * axis, a non-positive one) are skipped; in a line such a point breaks the
 * line.  n = 0 is fine.  An empty panel still draws its axes.  Axis labels are
 * drawn as given (put units in brackets: "speed [rpm]"); text is UTF-8.
 *
 * Functions other than whirl_plot_save return WHIRL_EINVAL for a NULL figure,
 * a panel out of range, NULL data with n > 0, or non-finite parameters, and
 * WHIRL_ENOMEM when a copy cannot be made; the figure is unchanged then. */
#ifndef WHIRL_PLOT_H
#define WHIRL_PLOT_H

#include <stddef.h>

#include "whirl/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WHIRL_PLOT_MAX_PANELS 16
#define WHIRL_PLOT_PNG_SCALE 2.0 /* pixels per point of PNGs written by whirl_plot_save */

typedef struct whirl_plot whirl_plot;

typedef struct whirl_rgba {
  double r, g, b; /* [0, 1] */
  double a;       /* opacity [0, 1]; in a style, a = 0 means "choose automatically" */
} whirl_rgba;

/* Axis flags for whirl_plot_axes. */
enum {
  WHIRL_PLOT_LOGX = 1u << 0,         /* logarithmic x axis (decade ticks) */
  WHIRL_PLOT_LOGY = 1u << 1,         /* logarithmic y axis */
  WHIRL_PLOT_EQUAL_ASPECT = 1u << 2, /* one data unit is as long in x as in y (orbits, polar) */
  WHIRL_PLOT_GRID = 1u << 3,         /* light grid lines at the major ticks */
  WHIRL_PLOT_TIGHT = 1u << 4         /* autoscale to the data range, not outward to whole ticks */
};

typedef enum whirl_plot_axis { WHIRL_PLOT_X = 0, WHIRL_PLOT_Y = 1 } whirl_plot_axis;

typedef enum whirl_plot_dash {
  WHIRL_PLOT_SOLID = 0,
  WHIRL_PLOT_DASHED,
  WHIRL_PLOT_DOTTED,
  WHIRL_PLOT_DASHDOT
} whirl_plot_dash;

typedef enum whirl_plot_marker {
  WHIRL_PLOT_MARKER_NONE = 0,
  WHIRL_PLOT_MARKER_CIRCLE,
  WHIRL_PLOT_MARKER_SQUARE,
  WHIRL_PLOT_MARKER_DIAMOND,
  WHIRL_PLOT_MARKER_TRIANGLE,
  WHIRL_PLOT_MARKER_CROSS, /* x */
  WHIRL_PLOT_MARKER_PLUS,  /* + */
  WHIRL_PLOT_MARKER_DOT    /* small filled square; the fast choice for 100k+ points */
} whirl_plot_marker;

/* Where a text box sits relative to its point (compass directions: SW = the
 * point is the box's lower-left corner), and legend corners. */
typedef enum whirl_plot_anchor {
  WHIRL_PLOT_SW = 0,
  WHIRL_PLOT_S,
  WHIRL_PLOT_SE,
  WHIRL_PLOT_W,
  WHIRL_PLOT_C,
  WHIRL_PLOT_E,
  WHIRL_PLOT_NW,
  WHIRL_PLOT_N,
  WHIRL_PLOT_NE,
  WHIRL_PLOT_BEST,   /* legend only: the inside corner covering the fewest data points */
  WHIRL_PLOT_OUTSIDE /* legend only: right of the panel (and its colour bar), top-aligned */
} whirl_plot_anchor;

/* How a series is drawn.  A zero-initialised style (or NULL) is a solid line
 * of the default width in the panel's next palette colour, without markers
 * and without a legend entry. */
typedef struct whirl_plot_style {
  whirl_rgba color;         /* a = 0: next colour of whirl_plot_palette for this panel */
  double width;             /* line width [pt]; 0 = 1.25 pt; < 0 = no line (markers only) */
  whirl_plot_dash dash;
  whirl_plot_marker marker;
  double marker_size;       /* marker width [pt]; 0 = 4.5 pt (1 pt for DOT) */
  int marker_open;          /* non-zero: outline markers instead of filled ones */
  const char *label;        /* legend entry (copied); NULL or "" = none */
} whirl_plot_style;

typedef enum whirl_plot_cmap {
  WHIRL_PLOT_VIRIDIS = 0, /* sequential, perceptually uniform (matplotlib viridis) */
  WHIRL_PLOT_COOLWARM,    /* diverging blue-white-red (Moreland's smooth cool-warm) */
  WHIRL_PLOT_GREYS        /* sequential white to black (prints in greyscale) */
} whirl_plot_cmap;

/* ---- colours ---- */

/* Colour-blind-safe qualitative palette (Okabe & Ito 2008, reordered so the
 * first colours are the most distinct on white): blue, vermillion, bluish
 * green, reddish purple, sky blue, orange, black, yellow; i wraps around. */
whirl_rgba whirl_plot_palette(int i);
/* Colour of map m at t in [0, 1] (clamped; NaN gives transparent). */
whirl_rgba whirl_plot_cmap_eval(whirl_plot_cmap m, double t);
static inline whirl_rgba whirl_plot_rgb(double r, double g, double b) {
  whirl_rgba c = {r, g, b, 1.0};
  return c;
}

/* ---- figure ---- */

/* width, height: page size [pt], each in [50, 10000]; n_panels in
 * [1, WHIRL_PLOT_MAX_PANELS].  NULL on bad arguments or no memory. */
whirl_plot *whirl_plot_new(double width_pt, double height_pt, int n_panels);
void whirl_plot_free(whirl_plot *p); /* NULL is fine */

whirl_status whirl_plot_title(whirl_plot *p, const char *title); /* NULL clears */

/* All panels use one x range (the union of their data unless set) and only
 * the bottom panel draws x tick labels and the x label (Bode plots).  The
 * bottom panel's LOGX, TIGHT and x tick step apply to every panel. */
whirl_status whirl_plot_share_x(whirl_plot *p, int on);

/* Relative height of a panel (default 1; > 0). */
whirl_status whirl_plot_panel_weight(whirl_plot *p, int panel, double weight);

/* ---- axes ---- */

/* Labels (copied; NULL = none) and WHIRL_PLOT_* axis flags of a panel. */
whirl_status whirl_plot_axes(whirl_plot *p, int panel, const char *xlabel, const char *ylabel,
                             unsigned flags);
/* Fixed axis limits; NAN leaves that end automatic.  min < max when both are given. */
whirl_status whirl_plot_limits(whirl_plot *p, int panel, double xmin, double xmax, double ymin,
                               double ymax);
/* Fixed major tick step on a linear axis (e.g. 90 for phase in degrees); 0 = automatic. */
whirl_status whirl_plot_tick_step(whirl_plot *p, int panel, whirl_plot_axis axis, double step);

/* ---- series ---- */

/* Polyline through (x[i], y[i]); with a marker, markers at the points too. */
whirl_status whirl_plot_line(whirl_plot *p, int panel, const double *x, const double *y, size_t n,
                             const whirl_plot_style *style);
/* Polyline whose segments take the panel's colour map at c (segment colour =
 * mean of its end values; c = +-inf takes the end colour, as for an overdamped
 * mode's log decrement; NaN c leaves the segment out).  style.color unused. */
whirl_status whirl_plot_line_colored(whirl_plot *p, int panel, const double *x, const double *y,
                                     const double *c, size_t n, const whirl_plot_style *style);
/* Markers only (style.marker NONE means DOT).  c = NULL: style colour; else
 * each point takes the panel's colour map at c[i] (+-inf clamp, NaN skips).
 * Built for 100k+ points: opaque points that fall on the same quarter-point
 * cell are drawn once. */
whirl_status whirl_plot_scatter(whirl_plot *p, int panel, const double *x, const double *y,
                                const double *c, size_t n, const whirl_plot_style *style);
/* Straight reference line y = slope x + intercept across the whole panel
 * (excitation orders 1X, 2X; horizontal lines).  Not used for autoscaling. */
whirl_status whirl_plot_abline(whirl_plot *p, int panel, double slope, double intercept,
                               const whirl_plot_style *style);
/* Vertical reference line x = x0 across the panel.  Not used for autoscaling. */
whirl_status whirl_plot_vline(whirl_plot *p, int panel, double x0, const whirl_plot_style *style);
/* Shaded band a <= x <= b (axis X: vertical band, e.g. veering or operating
 * range) or a <= y <= b (axis Y), drawn beneath the series.  color.a = 0:
 * translucent grey.  label: legend entry or NULL.  Not used for autoscaling. */
whirl_status whirl_plot_band(whirl_plot *p, int panel, whirl_plot_axis axis, double a, double b,
                             whirl_rgba color, const char *label);
/* Text at data point (x, y), placed by anchor (not BEST/OUTSIDE) and shifted
 * by (dx, dy) [pt, +dy up]; drawn over the data on a white halo, nudged to
 * stay inside the plot area; skipped when (x, y) is out of view.  Not used
 * for autoscaling. */
whirl_status whirl_plot_text(whirl_plot *p, int panel, double x, double y, const char *text,
                             whirl_plot_anchor anchor, double dx_pt, double dy_pt);
/* Grid of values: z[j * nx + i] fills cell i of nx across [x0, x1] and row j
 * of ny across [y0, y1] (row 0 at y0), cells evenly spaced in the axis scale
 * (so log-spaced on a log axis).  NaN z is left transparent, +-inf takes the
 * end colour.  Uses the panel's colour map.  nx, ny <= 32767 (WHIRL_ELIMIT). */
whirl_status whirl_plot_heatmap(whirl_plot *p, int panel, const double *z, size_t nx, size_t ny,
                                double x0, double x1, double y0, double y1);

/* ---- colour scale, legend ---- */

/* The panel's colour map and range for line_colored, colour scatter and
 * heat maps (default viridis, automatic range).  cmin/cmax NAN = range of
 * the panel's colour data.  A colour bar with this label is drawn to the
 * right of a panel that has colour data; label NULL = bar without label.
 * flags: WHIRL_PLOT_LOGC for a logarithmic scale, WHIRL_PLOT_NO_COLORBAR. */
enum { WHIRL_PLOT_LOGC = 1u << 0, WHIRL_PLOT_NO_COLORBAR = 1u << 1 };
whirl_status whirl_plot_colorbar(whirl_plot *p, int panel, whirl_plot_cmap cmap, double cmin,
                                 double cmax, const char *label, unsigned flags);

/* Draw a legend of the labelled series and bands, inside the panel at corner
 * (any compass anchor, or BEST) or OUTSIDE to its right.  Off until called. */
whirl_status whirl_plot_legend(whirl_plot *p, int panel, whirl_plot_anchor corner);

/* ---- output ---- */

/* Render to path by its extension (case-insensitive): .svg, .pdf (vector,
 * sizes in pt) or .png (WHIRL_PLOT_PNG_SCALE pixels per pt).  Written to a
 * temporary and renamed, so a failure leaves no file.  Unknown extension:
 * WHIRL_EINVAL; unwritable path: WHIRL_EIO. */
whirl_status whirl_plot_save(const whirl_plot *p, const char *path, whirl_error *err);
/* The end of a figure writer: p == NULL is out of memory; a failed build
 * (built != WHIRL_OK) is reported for path; otherwise p is saved to path.
 * p is freed in every case.  Returns the first failure. */
whirl_status whirl_plot_save_free(whirl_plot *p, whirl_status built, const char *path, whirl_error *err);
/* The SVG document whirl_plot_save would write, into memory: *svg is a
 * malloc'd NUL-terminated string of *len bytes (len may be NULL).  For
 * embedding figures in other documents (the HTML report). */
whirl_status whirl_plot_svg(const whirl_plot *p, char **svg, size_t *len, whirl_error *err);
/* PNG with a chosen resolution, scale in [0.1, 20] pixels per pt; the image is
 * round(width * scale) x round(height * scale) pixels. */
whirl_status whirl_plot_save_png(const whirl_plot *p, const char *path, double scale,
                                 whirl_error *err);

#ifdef __cplusplus
}
#endif
#endif
