/* whirl: Bode, polar, orbit and deflected-shape plots of the unbalance
 * response through the plot API (include/whirl/plot.h).  Writers only: the
 * numbers come from whirl_response / whirl_internal_loads.  Displacements are
 * drawn in µm (mm when the largest is >= 1 mm), speeds in rpm, every axis
 * label carries its unit and, for amplitudes, the 0-pk / pk-pk convention. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/plot.h"
#include "whirl/response.h"
#include "whirl/units.h"

#define FIG_W 520.0 /* figure width [pt] */

typedef struct len_unit {
  double scale;     /* plotted value per metre */
  const char *name; /* "µm" or "mm" */
} len_unit;

static len_unit pick_unit(double max_m) {
  len_unit u = {1e6, "µm"};
  if (max_m >= 1e-3) u = (len_unit){1e3, "mm"};
  return u;
}

static double amp_scale(whirl_amplitude_kind k) { return k == WHIRL_AMP_PKPK ? 2.0 : 1.0; }

static void node_name(const whirl_system *sys, size_t node, char *buf, size_t n) {
  if (sys->node_label[node] == WHIRL_NODE_GENERATED) snprintf(buf, n, "mesh node at z = %.4g m", sys->node_z[node]);
  else snprintf(buf, n, "node %ld", sys->node_label[node]);
}

/* Hand the figure over (out) or free it; the status of the build. */
static whirl_status finish(whirl_plot *p, whirl_status s, whirl_plot **out, whirl_error *err) {
  if (!p) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory creating a plot");
  if (s) {
    whirl_error_set(err, s, NULL, 0, 0, "could not build the plot (%s)", whirl_status_string(s));
    whirl_plot_free(p);
    return s;
  }
  *out = p;
  return WHIRL_OK;
}

static whirl_status check_report(const whirl_response_report *rep, whirl_plot **out, whirl_error *err) {
  if (out) *out = NULL;
  if (!rep || !rep->sys || !rep->resp || !out)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "nothing to plot");
  return WHIRL_OK;
}

/* Phase with NaN inserted where it wraps through 0/360, so the line breaks
 * instead of crossing the panel.  out_x, out_y hold up to 2n points. */
static size_t phase_line(const double *x, const double *ph, size_t n, double *ox, double *oy) {
  size_t m = 0;
  for (size_t i = 0; i < n; i++) {
    if (i > 0 && isfinite(ph[i]) && isfinite(ph[i - 1]) && fabs(ph[i] - ph[i - 1]) > 180.0) {
      ox[m] = NAN;
      oy[m++] = NAN;
    }
    ox[m] = x[i];
    oy[m++] = ph[i];
  }
  return m;
}

static whirl_status figure_bode(const whirl_response_report *rep, whirl_plot **out, whirl_error *err) {
  whirl_status s = check_report(rep, out, err);
  if (s) return s;
  const whirl_response *r = rep->resp;
  size_t ns = r->n_speeds;
  double sc = amp_scale(rep->amplitude), amax = 0.0;
  for (size_t i = 0; i < ns * r->n_probes; i++) amax = fmax(amax, sc * fmax(cabs(r->x[i]), cabs(r->y[i])));
  len_unit u = pick_unit(amax);
  double *rpm = malloc((ns ? ns : 1) * sizeof *rpm), *amp = malloc((ns ? ns : 1) * sizeof *amp);
  double *ph = malloc((ns ? ns : 1) * sizeof *ph);
  double *px = malloc((2 * ns + 1) * sizeof *px), *py = malloc((2 * ns + 1) * sizeof *py);
  whirl_plot *p = whirl_plot_new(FIG_W, 430, 2);
  if (!rpm || !amp || !ph || !px || !py || !p) {
    whirl_plot_free(p);
    p = NULL;
    goto out;
  }
  for (size_t k = 0; k < ns; k++) rpm[k] = r->speeds[k] / WHIRL_RPM_TO_RAD_S;
  char ylab[64], title[160];
  snprintf(ylab, sizeof ylab, "amplitude [%s %s]", u.name, whirl_amplitude_name(rep->amplitude));
  snprintf(title, sizeof title, "Unbalance response%s%s", rep->title ? ": " : "", rep->title ? rep->title : "");
  s = whirl_plot_title(p, title);
  if (!s) s = whirl_plot_share_x(p, 1);
  if (!s) s = whirl_plot_panel_weight(p, 0, 1.6);
  if (!s) s = whirl_plot_axes(p, 0, "speed [rpm]", ylab, WHIRL_PLOT_GRID);
  if (!s) s = whirl_plot_axes(p, 1, "speed [rpm]", "phase lag [deg]", WHIRL_PLOT_GRID);
  if (!s) s = whirl_plot_limits(p, 1, NAN, NAN, 0.0, 360.0);
  if (!s) s = whirl_plot_tick_step(p, 1, WHIRL_PLOT_Y, 90.0);
  /* headroom above the highest peak for its label */
  double top = amax * u.scale;
  for (size_t i = 0; rep->peaks && i < rep->peaks->n; i++) top = fmax(top, u.scale * sc * rep->peaks->peak[i].amp);
  if (!s) s = whirl_plot_limits(p, 0, NAN, NAN, 0.0, top > 0.0 ? 1.2 * top : NAN);
  if (!s && rep->operating)
    for (int panel = 0; panel < 2 && !s; panel++)
      s = whirl_plot_band(p, panel, WHIRL_PLOT_X, rep->operating->min / WHIRL_RPM_TO_RAD_S,
                          rep->operating->max / WHIRL_RPM_TO_RAD_S, (whirl_rgba){0.55, 0.55, 0.55, 0.18},
                          panel == 1 ? "operating range" : NULL);
  for (size_t pr = 0; pr < r->n_probes && !s; pr++) {
    char name[64];
    node_name(rep->sys, r->probe[pr], name, sizeof name);
    for (int dir = 0; dir < 2 && !s; dir++) {
      const double complex *z = (dir ? r->y : r->x) + pr * ns;
      for (size_t k = 0; k < ns; k++) {
        whirl_orbit o;
        whirl_orbit_from_xy(dir ? 0.0 : z[k], dir ? z[k] : 0.0, &o);
        amp[k] = u.scale * sc * cabs(z[k]);
        ph[k] = dir ? o.phase_y : o.phase_x;
      }
      char label[96];
      snprintf(label, sizeof label, "%s %s", name, dir ? "y" : "x");
      whirl_plot_style st = {.color = whirl_plot_palette((int)pr), .dash = dir ? WHIRL_PLOT_DASHED : WHIRL_PLOT_SOLID,
                             .label = label};
      /* the legend goes into the phase panel: the amplitude panel's free
       * corners are taken by the peak labels */
      size_t m = phase_line(rpm, ph, ns, px, py);
      if (!s) s = whirl_plot_line(p, 1, px, py, m, &st);
      st.label = NULL;
      if (!s) s = whirl_plot_line(p, 0, rpm, amp, ns, &st);
    }
  }
  /* peaks: marker on the major-axis amplitude and the AF */
  for (size_t i = 0; rep->peaks && i < rep->peaks->n && !s; i++) {
    const whirl_peak *pk = &rep->peaks->peak[i];
    double x = pk->speed / WHIRL_RPM_TO_RAD_S, y = u.scale * sc * pk->amp;
    whirl_plot_style mk = {.color = pk->verdict == WHIRL_VERDICT_FAIL ? whirl_plot_rgb(0.8, 0.1, 0.1)
                                                                       : whirl_plot_rgb(0.1, 0.1, 0.1),
                           .width = -1, .marker = WHIRL_PLOT_MARKER_DIAMOND, .marker_size = 6};
    s = whirl_plot_line(p, 0, &x, &y, 1, &mk);
    /* one label per resonance, at the highest of the probes that peak there */
    int dup = 0;
    for (size_t j = 0; j < rep->peaks->n; j++) {
      const whirl_peak *q = &rep->peaks->peak[j];
      if (j != i && fabs(q->speed - pk->speed) <= 0.005 * pk->speed && (q->amp > pk->amp || (q->amp == pk->amp && j < i)))
        dup = 1;
    }
    if (dup) continue;
    char txt[96];
    if (isnan(pk->af)) snprintf(txt, sizeof txt, "%.0f rpm, AF n/a", x);
    else snprintf(txt, sizeof txt, pk->af >= 100.0 ? "%.0f rpm, AF %.0f" : "%.0f rpm, AF %.1f", x, pk->af);
    if (pk->verdict != WHIRL_VERDICT_NONE)
      snprintf(txt + strlen(txt), sizeof txt - strlen(txt), ", SM %.0f%% (%.0f%% req.) %s", pk->sm_actual, pk->sm_required,
               whirl_verdict_name(pk->verdict));
    if (!s) s = whirl_plot_text(p, 0, x, y, txt, WHIRL_PLOT_S, 0, 7);
  }
  /* up to two probes the legend fits into a corner; more go to the right */
  if (!s) s = whirl_plot_legend(p, 1, r->n_probes > 2 ? WHIRL_PLOT_OUTSIDE : WHIRL_PLOT_BEST);
out:
  free(rpm);
  free(amp);
  free(ph);
  free(px);
  free(py);
  return finish(p, s, out, err);
}

static whirl_status figure_polar(const whirl_response_report *rep, whirl_plot **out, whirl_error *err) {
  whirl_status s = check_report(rep, out, err);
  if (s) return s;
  const whirl_response *r = rep->resp;
  size_t ns = r->n_speeds;
  double sc = amp_scale(rep->amplitude), amax = 0.0;
  for (size_t i = 0; i < ns * r->n_probes; i++) amax = fmax(amax, sc * cabs(r->x[i]));
  len_unit u = pick_unit(amax);
  double *re = malloc((ns ? ns : 1) * sizeof *re), *im = malloc((ns ? ns : 1) * sizeof *im);
  whirl_plot *p = whirl_plot_new(FIG_W, FIG_W, 1);
  if (!re || !im || !p) {
    whirl_plot_free(p);
    p = NULL;
    goto out;
  }
  char xl[64], yl[64];
  snprintf(xl, sizeof xl, "Re x [%s %s]", u.name, whirl_amplitude_name(rep->amplitude));
  snprintf(yl, sizeof yl, "Im x [%s %s]", u.name, whirl_amplitude_name(rep->amplitude));
  s = whirl_plot_title(p, "Polar plot of the x response (phase lag clockwise; spin counter-clockwise)");
  if (!s) s = whirl_plot_axes(p, 0, xl, yl, WHIRL_PLOT_GRID | WHIRL_PLOT_EQUAL_ASPECT);
  /* axes through the origin */
  whirl_plot_style ax = {.color = whirl_plot_rgb(0.6, 0.6, 0.6), .width = 0.6};
  if (!s) s = whirl_plot_abline(p, 0, 0.0, 0.0, &ax);
  if (!s) s = whirl_plot_vline(p, 0, 0.0, &ax);
  for (size_t pr = 0; pr < r->n_probes && !s; pr++) {
    for (size_t k = 0; k < ns; k++) {
      re[k] = u.scale * sc * creal(r->x[pr * ns + k]);
      im[k] = u.scale * sc * cimag(r->x[pr * ns + k]);
    }
    char label[80];
    node_name(rep->sys, r->probe[pr], label, sizeof label);
    whirl_plot_style st = {.color = whirl_plot_palette((int)pr), .label = label};
    s = whirl_plot_line(p, 0, re, im, ns, &st);
  }
  /* speed labels at the peaks of each probe */
  for (size_t i = 0; rep->peaks && i < rep->peaks->n && !s; i++) {
    size_t pr = rep->peaks->probe[i], k = rep->peaks->peak[i].index;
    double x = u.scale * sc * creal(r->x[pr * ns + k]), y = u.scale * sc * cimag(r->x[pr * ns + k]);
    whirl_plot_style mk = {.color = whirl_plot_palette((int)pr), .width = -1, .marker = WHIRL_PLOT_MARKER_CIRCLE,
                           .marker_size = 5};
    s = whirl_plot_line(p, 0, &x, &y, 1, &mk);
    int dup = 0; /* label a resonance once, at its first probe */
    for (size_t j = 0; j < i; j++) dup |= fabs(rep->peaks->peak[j].speed - rep->peaks->peak[i].speed) <= 0.005 * rep->peaks->peak[i].speed;
    if (dup) continue;
    char txt[48];
    snprintf(txt, sizeof txt, "%.0f rpm", r->speeds[k] / WHIRL_RPM_TO_RAD_S);
    if (!s) s = whirl_plot_text(p, 0, x, y, txt, WHIRL_PLOT_W, 6, 0);
  }
  if (!s) s = whirl_plot_legend(p, 0, WHIRL_PLOT_BEST);
out:
  free(re);
  free(im);
  return finish(p, s, out, err);
}

/* x, y of probe pr at the orbit speed: from the deflected shape when it was
 * computed at that speed, else at the nearest sweep speed k. */
static void orbit_xy(const whirl_response_report *rep, size_t pr, size_t k, int from_shape, double complex *X,
                     double complex *Y) {
  const whirl_response *r = rep->resp;
  if (from_shape) {
    *X = rep->shape_q[WHIRL_DOF_PER_NODE * r->probe[pr] + WHIRL_DOF_X];
    *Y = rep->shape_q[WHIRL_DOF_PER_NODE * r->probe[pr] + WHIRL_DOF_Y];
  } else {
    *X = r->x[pr * r->n_speeds + k];
    *Y = r->y[pr * r->n_speeds + k];
  }
}

/* Index of the sweep speed nearest to w. */
static size_t nearest_speed(const whirl_response *r, double w) {
  size_t best = 0;
  for (size_t k = 1; k < r->n_speeds; k++)
    if (fabs(r->speeds[k] - w) < fabs(r->speeds[best] - w)) best = k;
  return best;
}

#define ORBIT_POINTS 241

static whirl_status figure_orbit(const whirl_response_report *rep, whirl_plot **out, whirl_error *err) {
  whirl_status s = check_report(rep, out, err);
  if (s) return s;
  const whirl_response *r = rep->resp;
  size_t k = nearest_speed(r, rep->orbit_speed);
  int from_shape = rep->shape_q && rep->shape_speed == rep->orbit_speed;
  double speed = from_shape ? rep->shape_speed : r->speeds[k], amax = 0.0;
  for (size_t pr = 0; pr < r->n_probes; pr++) {
    double complex X, Y;
    orbit_xy(rep, pr, k, from_shape, &X, &Y);
    whirl_orbit o;
    whirl_orbit_from_xy(X, Y, &o);
    amax = fmax(amax, o.major);
  }
  len_unit u = pick_unit(amax);
  /* wider than tall: the legend (with the semi-axes) goes to the right of the square plot area */
  whirl_plot *p = whirl_plot_new(FIG_W + 240.0, FIG_W, 1);
  if (!p) return finish(NULL, WHIRL_ENOMEM, out, err);
  char title[128], xl[32], yl[32];
  snprintf(title, sizeof title, "Orbits at %.0f rpm (filled dot: spin angle 0, open dot: 30° later)",
           speed / WHIRL_RPM_TO_RAD_S);
  snprintf(xl, sizeof xl, "x [%s]", u.name);
  snprintf(yl, sizeof yl, "y [%s]", u.name);
  s = whirl_plot_title(p, title);
  if (!s) s = whirl_plot_axes(p, 0, xl, yl, WHIRL_PLOT_GRID | WHIRL_PLOT_EQUAL_ASPECT);
  whirl_plot_style ax = {.color = whirl_plot_rgb(0.6, 0.6, 0.6), .width = 0.6};
  if (!s) s = whirl_plot_abline(p, 0, 0.0, 0.0, &ax);
  if (!s) s = whirl_plot_vline(p, 0, 0.0, &ax);
  for (size_t pr = 0; pr < r->n_probes && !s; pr++) {
    double complex X, Y;
    orbit_xy(rep, pr, k, from_shape, &X, &Y);
    double ox[ORBIT_POINTS], oy[ORBIT_POINTS];
    for (int i = 0; i < ORBIT_POINTS; i++) {
      double complex e = cexp(I * 2.0 * WHIRL_PI * i / (ORBIT_POINTS - 1));
      ox[i] = u.scale * creal(X * e);
      oy[i] = u.scale * creal(Y * e);
    }
    whirl_orbit o;
    whirl_orbit_from_xy(X, Y, &o);
    char name[64], label[160];
    node_name(rep->sys, r->probe[pr], name, sizeof name);
    snprintf(label, sizeof label, "%s: %s, %.3g x %.3g %s 0-pk", name, whirl_whirl_name(o.whirl),
             u.scale * o.major, u.scale * o.minor, u.name);
    whirl_plot_style st = {.color = whirl_plot_palette((int)pr), .label = label};
    s = whirl_plot_line(p, 0, ox, oy, ORBIT_POINTS, &st);
    /* keyphasor dot at spin angle 0, and a small open marker a little later
     * to show the sense of travel */
    whirl_plot_style dot = {.color = st.color, .width = -1, .marker = WHIRL_PLOT_MARKER_CIRCLE, .marker_size = 6};
    if (!s) s = whirl_plot_line(p, 0, ox, oy, 1, &dot);
    dot.marker_open = 1;
    dot.marker_size = 4;
    if (!s) s = whirl_plot_line(p, 0, ox + ORBIT_POINTS / 12, oy + ORBIT_POINTS / 12, 1, &dot);
  }
  if (!s) s = whirl_plot_legend(p, 0, WHIRL_PLOT_OUTSIDE);
  return finish(p, s, out, err);
}

static whirl_status figure_shape(const whirl_response_report *rep, whirl_plot **out, whirl_error *err) {
  whirl_status s = check_report(rep, out, err);
  if (s) return s;
  if (!rep->shape_q || !rep->loads)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no deflected shape to plot (use --shape-at)");
  const whirl_system *sys = rep->sys;
  const whirl_internal_loads *L = rep->loads;
  double sc = amp_scale(rep->amplitude);
  size_t nn = sys->n_nodes, nst = L->n_stations;
  /* along the stations (element ends in z order); a NaN point where a new
   * shaft starts (an element's first end not at the previous station's z) */
  size_t cap = 2 * nst + 1, m = 0;
  double *z = malloc(cap * sizeof *z), *maj = malloc(cap * sizeof *maj), *mnr = malloc(cap * sizeof *mnr);
  double *mom = malloc(cap * sizeof *mom), *shr = malloc(cap * sizeof *shr);
  whirl_plot *p = whirl_plot_new(FIG_W, 560, 3);
  if (!z || !maj || !mnr || !mom || !shr || !p) {
    whirl_plot_free(p);
    p = NULL;
    goto out;
  }
  double amax = 0.0;
  for (size_t i = 0; i < nn; i++) {
    whirl_orbit o;
    whirl_orbit_from_xy(rep->shape_q[WHIRL_DOF_PER_NODE * i], rep->shape_q[WHIRL_DOF_PER_NODE * i + 1], &o);
    amax = fmax(amax, sc * o.major);
  }
  len_unit u = pick_unit(amax);
  for (size_t k = 0; k < nst; k++) {
    const whirl_load_station *st = &L->station[k];
    if (k > 0 && st->end == 0 && st->z != L->station[k - 1].z) {
      z[m] = maj[m] = mnr[m] = mom[m] = shr[m] = NAN;
      m++;
    }
    whirl_orbit o;
    whirl_orbit_from_xy(rep->shape_q[WHIRL_DOF_PER_NODE * st->node], rep->shape_q[WHIRL_DOF_PER_NODE * st->node + 1],
                        &o);
    z[m] = st->z;
    maj[m] = u.scale * sc * o.major;
    mnr[m] = u.scale * sc * o.minor;
    mom[m] = sc * st->moment;
    shr[m] = sc * st->shear;
    m++;
  }
  char title[128], l0[64], l1[64], l2[64];
  snprintf(title, sizeof title, "Deflected shape and internal loads at %.0f rpm", rep->shape_speed / WHIRL_RPM_TO_RAD_S);
  snprintf(l0, sizeof l0, "orbit semi-axis [%s %s]", u.name, whirl_amplitude_name(rep->amplitude));
  snprintf(l1, sizeof l1, "bending moment [N m %s]", whirl_amplitude_name(rep->amplitude));
  snprintf(l2, sizeof l2, "shear force [N %s]", whirl_amplitude_name(rep->amplitude));
  s = whirl_plot_title(p, title);
  if (!s) s = whirl_plot_share_x(p, 1);
  if (!s) s = whirl_plot_axes(p, 0, "z [m]", l0, WHIRL_PLOT_GRID);
  if (!s) s = whirl_plot_axes(p, 1, "z [m]", l1, WHIRL_PLOT_GRID);
  if (!s) s = whirl_plot_axes(p, 2, "z [m]", l2, WHIRL_PLOT_GRID);
  for (int panel = 0; panel < 3 && !s; panel++) s = whirl_plot_limits(p, panel, NAN, NAN, 0.0, NAN);
  whirl_plot_style a = {.color = whirl_plot_palette(0), .label = "major", .marker = WHIRL_PLOT_MARKER_DOT};
  whirl_plot_style b = {.color = whirl_plot_palette(0), .dash = WHIRL_PLOT_DASHED, .label = "minor"};
  if (!s) s = whirl_plot_line(p, 0, z, maj, m, &a);
  if (!s) s = whirl_plot_line(p, 0, z, mnr, m, &b);
  whirl_plot_style ms = {.color = whirl_plot_palette(1)}, vs = {.color = whirl_plot_palette(2)};
  if (!s) s = whirl_plot_line(p, 1, z, mom, m, &ms);
  if (!s) s = whirl_plot_line(p, 2, z, shr, m, &vs);
  /* the shaft's extent, and bearings (dotted) and lumped masses (dashed) as vertical lines */
  double z0 = INFINITY, z1 = -INFINITY;
  for (size_t k = 0; k < nst; k++) {
    z0 = fmin(z0, L->station[k].z);
    z1 = fmax(z1, L->station[k].z);
  }
  if (!s && z1 > z0)
    for (int panel = 0; panel < 3 && !s; panel++) s = whirl_plot_limits(p, panel, z0, z1, 0.0, NAN);
  if (rep->model) {
    const whirl_model *md = rep->model;
    whirl_plot_style bl = {.color = whirl_plot_rgb(0.45, 0.45, 0.45), .dash = WHIRL_PLOT_DOTTED, .width = 0.8};
    whirl_plot_style ml = {.color = whirl_plot_rgb(0.45, 0.45, 0.45), .dash = WHIRL_PLOT_DASHED, .width = 0.6};
    size_t nb = md->n_bearings, nm = md->n_masses;
    for (size_t j = 0; j < nb + nm && !s; j++) {
      double zj = md->nodes[j < nb ? md->bearings[j].node : md->masses[j - nb].node].z;
      for (int panel = 0; panel < 3 && !s; panel++) s = whirl_plot_vline(p, panel, zj, j < nb ? &bl : &ml);
      /* labels inside the frame: left of a line in the right half, right of it in the left half */
      int right_half = zj > 0.5 * (z0 + z1);
      if (!s) s = whirl_plot_text(p, 0, zj, 0.0, j < nb ? "bearing" : "mass", right_half ? WHIRL_PLOT_SE : WHIRL_PLOT_SW,
                                  right_half ? -2 : 2, 2);
    }
  }
  if (!s) s = whirl_plot_legend(p, 0, WHIRL_PLOT_BEST);
out:
  free(z);
  free(maj);
  free(mnr);
  free(mom);
  free(shr);
  return finish(p, s, out, err);
}

/* ---- figures and files ---- */

typedef whirl_status (*figure_fn)(const whirl_response_report *, whirl_plot **, whirl_error *);
static const figure_fn figures[] = {figure_bode, figure_polar, figure_orbit, figure_shape};

whirl_status whirl_response_figure(const whirl_response_report *rep, whirl_response_plot_kind kind,
                                   whirl_plot **out, whirl_error *err) {
  if ((unsigned)kind >= sizeof figures / sizeof figures[0])
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "unknown response plot kind %d", (int)kind);
  return figures[kind](rep, out, err);
}

static whirl_status save_figure(const whirl_response_report *rep, whirl_response_plot_kind kind, const char *path,
                                whirl_error *err) {
  if (!path) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "nothing to plot");
  whirl_plot *p = NULL;
  whirl_status s = whirl_response_figure(rep, kind, &p, err);
  if (s) return s;
  s = whirl_plot_save(p, path, err);
  whirl_plot_free(p);
  return s;
}

whirl_status whirl_response_plot_bode(const whirl_response_report *rep, const char *path, whirl_error *err) {
  return save_figure(rep, WHIRL_RESPONSE_PLOT_BODE, path, err);
}
whirl_status whirl_response_plot_polar(const whirl_response_report *rep, const char *path, whirl_error *err) {
  return save_figure(rep, WHIRL_RESPONSE_PLOT_POLAR, path, err);
}
whirl_status whirl_response_plot_orbit(const whirl_response_report *rep, const char *path, whirl_error *err) {
  return save_figure(rep, WHIRL_RESPONSE_PLOT_ORBIT, path, err);
}
whirl_status whirl_response_plot_shape(const whirl_response_report *rep, const char *path, whirl_error *err) {
  return save_figure(rep, WHIRL_RESPONSE_PLOT_SHAPE, path, err);
}
