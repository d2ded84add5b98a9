/* `whirl magnets`: forces and stiffnesses of the model's permanent-magnet
 * bearings at their static operating point, computed from the magnet
 * geometry (include/whirl/magnet.h); force/stiffness/torque curves over a
 * displacement or tilt sweep (--sweep); the work-area analysis of the
 * seed-001 thesis (--work-area).  The magnet geometry always comes from the
 * model's magnet_bearings (no separate SPEC file). */
#include <cjson/cJSON.h>
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_impl.h"
#include "whirl/magnet.h"
#include "whirl/plot.h"
#include "whirl/static.h"

static const cli_option magnets_options[] = {
    {"ring-model", 1, "circular (face-charge quadrature, default: as in the model) or square (equal-volume cuboids)"},
    {"json", 0, "print the results as JSON on stdout instead of a table"},
    {"csv", 1, "--sweep/--work-area: write the results as CSV to FILE ('-' = stdout)"},
    {"svg", 1, "--sweep: write force, stiffness and torque curves to FILE (FILE_z.svg, ... for several axes)"},
    {"sweep", 1, "AXIS:FROM:TO:COUNT[,AXIS:...]: z (axial), r (radial, along x) [mm, um, m] or t (tilt about y) [mrad, rad, deg]"},
    {"about", 1, "--sweep reference: operating (static operating point, default), nominal (the model's offset, coaxial) or centred (coaxial, stacks level)"},
    {"work-area", 0, "stator positions where the rotor is lifted, axially unstable and radially stable (seed-001 thesis)"},
    {"rings", 1, "--work-area: rings per stack, N or N..M (default: the bearing's)"},
    {"pattern", 1, "--work-area: same, alternating or both (default: the bearing's)"},
    {"range", 1, "--work-area: stator positions FROM:TO (default -10mm:10mm, the thesis's)"},
    {"step", 1, "--work-area: scan step (default 0.05mm; limits are bisected to 1e-5 mm)"},
    {"load", 1, "--work-area: best point = where the lift equals this load [N] (default: largest lift x radial stiffness)"},
    {"bearing", 1, "only magnet bearing K (1-based, model order)"},
    {"quiet", 0, "no progress output"},
    {NULL, 0, NULL}};

/* What one bearing reports at the operating point (K = -dF/du, positive = restoring). */
typedef struct magnet_report {
  long node;         /* user id of the rotor node */
  int rings;
  double offset;     /* rotor-stack centre above the stator stack at the operating point [m] */
  const char *model; /* ring model name */
  double u[3];       /* rotor stack displacement relative to the stator [m] */
  double f[3];       /* force on the rotor stack [N] */
  double torque[3];  /* torque about the rotor-stack centre [N m] */
  double K[25];      /* (x, y, z, θx, θy) stiffness, row-major; NAN where not available */
} magnet_report;

static whirl_magnet_stack_spec bearing_spec(const whirl_magnet_bearing *mb, const whirl_magnet_ring_model *force_model) {
  whirl_magnet_stack_spec spec = {.rotor = {mb->rotor_od, mb->rotor_id, mb->rotor_h},
                                  .stator = {mb->stator_od, mb->stator_id, mb->stator_h},
                                  .n_rings = mb->rings, .spacing = mb->spacing, .Br = mb->Br,
                                  .alternating = mb->alternating, .offset = mb->offset, .rel_tol = mb->tol};
  spec.model = force_model ? force_model
                           : (mb->ring_model == WHIRL_RING_SQUARE ? whirl_magnet_ring_square : whirl_magnet_ring_circular);
  return spec;
}

static void bearing_disp(const whirl_magnet_bearing *mb, const double *q, double u[3]) {
  for (int d = 0; d < 3; d++) {
    u[d] = q ? q[6 * mb->node + (size_t)d] : 0.0;
    if (q && mb->to != WHIRL_GROUND) u[d] -= q[6 * (size_t)mb->to + (size_t)d];
  }
}

static whirl_status evaluate(const whirl_model *md, const double *q, size_t b, const whirl_magnet_ring_model *force_model,
                             magnet_report *rep, whirl_error *err) {
  const whirl_magnet_bearing *mb = &md->magnet_bearings[b];
  whirl_magnet_stack_spec spec = bearing_spec(mb, force_model);
  bearing_disp(mb, q, rep->u);
  whirl_magnet_eval ev;
  whirl_status s = whirl_magnet_stack_eval(&spec, rep->u, WHIRL_MAGNET_STIFFNESS | WHIRL_MAGNET_TORQUE, &ev, err);
  if (!s) s = whirl_magnet_stack_stiffness5(&spec, rep->u, rep->K, err);
  if (s) return s;
  rep->node = md->nodes[mb->node].id;
  rep->rings = mb->rings;
  rep->offset = mb->offset + rep->u[2];
  rep->model = whirl_magnet_ring_model_name(spec.model);
  memcpy(rep->f, ev.f, sizeof rep->f);
  memcpy(rep->torque, ev.torque, sizeof rep->torque);
  return WHIRL_OK;
}

/* cJSON number, or null when not finite. */
static int add_num(cJSON *o, const char *key, double v) {
  return isfinite(v) ? cJSON_AddNumberToObject(o, key, v) != NULL : cJSON_AddNullToObject(o, key) != NULL;
}

static char *to_json(const magnet_report *r, size_t n) {
  cJSON *root = cJSON_CreateObject();
  cJSON *arr = root ? cJSON_AddArrayToObject(root, "magnet_bearings") : NULL;
  int ok = arr != NULL;
  ok = ok && cJSON_AddStringToObject(root, "stiffness_convention",
                                     "K = -dF/du (positive = restoring); the seed-001 thesis prints +dF/du");
  ok = ok && cJSON_AddStringToObject(root, "tilt", "about the rotor-stack centre; ktt = -dTy/dθy, k_x_ty = -dFx/dθy, k_ty_x = -dTy/dx");
  for (size_t b = 0; ok && b < n; b++) {
    const double *K = r[b].K;
    cJSON *o = cJSON_CreateObject();
    ok = o && cJSON_AddItemToArray(arr, o);
    ok = ok && cJSON_AddNumberToObject(o, "node", (double)r[b].node) &&
         cJSON_AddNumberToObject(o, "rings", r[b].rings) && cJSON_AddNumberToObject(o, "offset_m", r[b].offset) &&
         cJSON_AddStringToObject(o, "ring_model", r[b].model) &&
         cJSON_AddNumberToObject(o, "fx_n", r[b].f[0]) && cJSON_AddNumberToObject(o, "fy_n", r[b].f[1]) &&
         cJSON_AddNumberToObject(o, "fz_n", r[b].f[2]) && cJSON_AddNumberToObject(o, "tx_n_m", r[b].torque[0]) &&
         cJSON_AddNumberToObject(o, "ty_n_m", r[b].torque[1]) && cJSON_AddNumberToObject(o, "kzz_n_per_m", K[12]) &&
         cJSON_AddNumberToObject(o, "krr_n_per_m", 0.5 * (K[0] + K[6])) &&
         cJSON_AddNumberToObject(o, "kxx_n_per_m", K[0]) && cJSON_AddNumberToObject(o, "kyy_n_per_m", K[6]) &&
         cJSON_AddNumberToObject(o, "earnshaw_trace_n_per_m", K[0] + K[6] + K[12]) &&
         add_num(o, "ktt_n_m_per_rad", 0.5 * (K[18] + K[24])) && add_num(o, "ktxtx_n_m_per_rad", K[18]) &&
         add_num(o, "ktyty_n_m_per_rad", K[24]) && add_num(o, "k_x_ty_n_per_rad", K[4]) &&
         add_num(o, "k_ty_x_n", K[20]) && add_num(o, "k_y_tx_n_per_rad", K[8]) && add_num(o, "k_tx_y_n", K[16]);
    cJSON *km = ok ? cJSON_AddArrayToObject(o, "k5_x_y_z_tx_ty") : NULL;
    ok = km != NULL;
    for (int i = 0; ok && i < 5; i++) {
      cJSON *row = cJSON_CreateArray();
      ok = row && cJSON_AddItemToArray(km, row);
      for (int j = 0; ok && j < 5; j++)
        ok = cJSON_AddItemToArray(row, isfinite(K[5 * i + j]) ? cJSON_CreateNumber(K[5 * i + j]) : cJSON_CreateNull());
    }
  }
  char *text = ok ? cJSON_Print(root) : NULL;
  cJSON_Delete(root);
  return text;
}

/* ---- option values ----------------------------------------------------- */

/* "VALUE[UNIT]" with UNIT from the table (factor to SI); *had_unit tells
 * whether one was given.  Returns 0 on success. */
typedef struct unit_def {
  const char *name;
  double factor;
} unit_def;
static const unit_def length_units[] = {{"mm", 1e-3}, {"um", 1e-6}, {"µm", 1e-6}, {"m", 1.0}, {NULL, 0}};
static const unit_def angle_units[] = {{"mrad", 1e-3}, {"urad", 1e-6}, {"rad", 1.0}, {"deg", 3.14159265358979323846 / 180}, {NULL, 0}};

static int parse_quantity(const char *s, size_t len, const unit_def *units, double *v, int *had_unit) {
  char buf[64];
  if (len == 0 || len >= sizeof buf) return -1;
  memcpy(buf, s, len);
  buf[len] = '\0';
  char *end;
  double x = strtod(buf, &end);
  if (end == buf || !isfinite(x)) return -1;
  while (*end == ' ') end++;
  *had_unit = *end != '\0';
  if (*had_unit) {
    int k = 0;
    while (units[k].name && strcmp(end, units[k].name) != 0) k++;
    if (!units[k].name) return -1;
    x *= units[k].factor;
  }
  *v = x;
  return 0;
}

/* "FROM:TO" quantities; a bare FROM takes TO's unit, a bare TO is allowed only as 0. */
static int parse_interval(const char *s, const unit_def *units, double *a, double *b) {
  const char *colon = strchr(s, ':');
  if (!colon) return -1;
  int ua, ub;
  if (parse_quantity(s, (size_t)(colon - s), units, a, &ua) ||
      parse_quantity(colon + 1, strlen(colon + 1), units, b, &ub))
    return -1;
  if (!ub && *b != 0.0) return -1;
  if (!ua && ub) { /* FROM in TO's unit: re-parse TO's suffix */
    const char *t = colon + 1;
    char *end;
    double tv = strtod(t, &end);
    if (tv != 0.0) *a *= *b / tv;
    else {
      int k = 0;
      while (*end == ' ') end++;
      while (units[k].name && strcmp(end, units[k].name) != 0) k++;
      if (units[k].name) *a *= units[k].factor;
    }
  } else if (!ua && *a != 0.0)
    return -1;
  return 0;
}

typedef struct sweep_axis {
  char axis;    /* 'z', 'r' or 't' */
  double from, to; /* [m] or [rad] */
  int count;
} sweep_axis;

#define MAX_AXES 3

static int parse_sweep(const char *text, sweep_axis *ax, int *n_ax) {
  *n_ax = 0;
  const char *p = text;
  while (*p) {
    const char *comma = strchr(p, ',');
    size_t len = comma ? (size_t)(comma - p) : strlen(p);
    char item[128];
    if (len < 3 || len >= sizeof item || *n_ax == MAX_AXES) return -1;
    memcpy(item, p, len);
    item[len] = '\0';
    sweep_axis *a = &ax[(*n_ax)++];
    a->axis = item[0];
    if ((a->axis != 'z' && a->axis != 'r' && a->axis != 't') || item[1] != ':') return -1;
    char *last = strrchr(item, ':');
    if (last == item + 1) return -1;
    char *endc;
    long c = strtol(last + 1, &endc, 10);
    if (*endc || last[1] == '\0' || c < 2 || c > 100000) return -1;
    a->count = (int)c;
    *last = '\0';
    if (parse_interval(item + 2, a->axis == 't' ? angle_units : length_units, &a->from, &a->to)) return -1;
    if (!(a->to > a->from)) return -1;
    p += len;
    if (*p == ',') p++;
  }
  return *n_ax > 0 ? 0 : -1;
}

/* ---- sweeps -------------------------------------------------------------- */

/* One sweep point (K = -dF/du, positive = restoring). */
typedef struct sweep_point {
  double s;              /* sweep coordinate: displacement from the reference [m] or tilt [rad] */
  double offset;         /* rotor-stack centre above the stator-stack centre [m] */
  double ex;             /* radial (x) displacement of the rotor stack [m] */
  double tilt;           /* tilt about y [rad] */
  double fx, fz, ty;     /* [N], [N], [N m] */
  double kxx, kyy, kzz, kxz; /* [N/m]; NAN on tilt sweeps */
  double ktt;            /* -dTy/dθy [N m/rad] on tilt sweeps, else NAN */
} sweep_point;

/* Values below 1e-12 of their scale are the quadrature's rounding (e.g. the
 * torque of a coaxial stack, exactly 0 by symmetry): shown as 0, so curves
 * and tables do not plot noise. */
static double snap(double v, double scale) { return fabs(v) <= 1e-12 * scale ? 0.0 : v; }

static void clean_point(const whirl_magnet_stack_spec *spec, sweep_point *p) {
  double fs = fabs(p->fx) + fabs(p->fz), ks = fabs(p->kxx) + fabs(p->kzz);
  p->fx = snap(p->fx, fs);
  p->fz = snap(p->fz, fs);
  p->ty = snap(p->ty, fs * fmax(spec->rotor.od, spec->stator.od));
  if (isfinite(ks)) {
    p->kxz = snap(p->kxz, ks);
    p->kxx = snap(p->kxx, ks);
    p->kyy = snap(p->kyy, ks);
    p->kzz = snap(p->kzz, ks);
  }
}

static whirl_status sweep_eval(const whirl_magnet_stack_spec *spec, const double u0[3], char axis, double s,
                               sweep_point *pt, whirl_error *err) {
  double u[3] = {u0[0], u0[1], u0[2]};
  pt->s = s;
  pt->tilt = 0.0;
  pt->kxx = pt->kyy = pt->kzz = pt->kxz = pt->ktt = NAN;
  if (axis == 'z') u[2] += s;
  if (axis == 'r') u[0] += s;
  pt->offset = spec->offset + u[2];
  pt->ex = u[0];
  if (axis != 't') {
    whirl_magnet_eval ev;
    whirl_status st = whirl_magnet_stack_eval(spec, u, WHIRL_MAGNET_STIFFNESS | WHIRL_MAGNET_TORQUE, &ev, err);
    if (st) return st;
    pt->fx = ev.f[0];
    pt->fz = ev.f[2];
    pt->ty = ev.torque[1];
    pt->kxx = ev.K[0];
    pt->kyy = ev.K[4];
    pt->kzz = ev.K[8];
    pt->kxz = ev.K[2];
    clean_point(spec, pt);
    return WHIRL_OK;
  }
  pt->tilt = s;
  double f[3], T[3], fp[3], Tp[3], fm[3], Tm[3], h = 1e-4;
  double t0[2] = {0.0, s}, tp[2] = {0.0, s + h}, tm[2] = {0.0, s - h};
  whirl_status st = whirl_magnet_stack_eval_tilted(spec, u, t0, f, T, err);
  if (!st) st = whirl_magnet_stack_eval_tilted(spec, u, tp, fp, Tp, err);
  if (!st) st = whirl_magnet_stack_eval_tilted(spec, u, tm, fm, Tm, err);
  if (st) return st;
  pt->fx = f[0];
  pt->fz = f[2];
  pt->ty = T[1];
  pt->ktt = -(Tp[1] - Tm[1]) / (2.0 * h);
  clean_point(spec, pt);
  return WHIRL_OK;
}

typedef struct sweep_curve {
  size_t bearing;   /* model index */
  long node;
  int rings;
  const char *model;
  char axis;
  sweep_point *pt;
  int n;
} sweep_curve;

static const char *axis_name(char a) { return a == 'z' ? "z" : a == 'r' ? "r" : "t"; }

static char *sweep_json(const sweep_curve *c, int n, const char *about) {
  cJSON *root = cJSON_CreateObject();
  int ok = root && cJSON_AddStringToObject(root, "stiffness_convention",
                                           "K = -dF/du, ktt = -dTy/dtheta_y (positive = restoring); the seed-001 thesis prints +dF/du") &&
           cJSON_AddStringToObject(root, "about", about) &&
           cJSON_AddStringToObject(root, "axes", "z: axial displacement [m], r: radial displacement along x [m], t: tilt about y through the rotor-stack centre [rad]");
  cJSON *arr = ok ? cJSON_AddArrayToObject(root, "sweeps") : NULL;
  ok = arr != NULL;
  for (int k = 0; ok && k < n; k++) {
    cJSON *o = cJSON_CreateObject();
    ok = o && cJSON_AddItemToArray(arr, o) && cJSON_AddNumberToObject(o, "bearing", (double)c[k].bearing + 1) &&
         cJSON_AddNumberToObject(o, "node", (double)c[k].node) && cJSON_AddNumberToObject(o, "rings", c[k].rings) &&
         cJSON_AddStringToObject(o, "ring_model", c[k].model) && cJSON_AddStringToObject(o, "axis", axis_name(c[k].axis));
    cJSON *pts = ok ? cJSON_AddArrayToObject(o, "points") : NULL;
    ok = pts != NULL;
    for (int i = 0; ok && i < c[k].n; i++) {
      const sweep_point *p = &c[k].pt[i];
      cJSON *q = cJSON_CreateObject();
      ok = q && cJSON_AddItemToArray(pts, q) && add_num(q, c[k].axis == 't' ? "s_rad" : "s_m", p->s) &&
           add_num(q, "offset_m", p->offset) && add_num(q, "x_m", p->ex) && add_num(q, "tilt_rad", p->tilt) &&
           add_num(q, "fx_n", p->fx) && add_num(q, "fz_n", p->fz) && add_num(q, "ty_n_m", p->ty) &&
           add_num(q, "kxx_n_per_m", p->kxx) && add_num(q, "kyy_n_per_m", p->kyy) &&
           add_num(q, "kzz_n_per_m", p->kzz) && add_num(q, "kxz_n_per_m", p->kxz) &&
           add_num(q, "ktt_n_m_per_rad", p->ktt);
    }
  }
  char *text = ok ? cJSON_Print(root) : NULL;
  cJSON_Delete(root);
  return text;
}

/* Growable text buffer for tables and CSV. */
typedef struct text_buf {
  char *s;
  size_t len, cap;
  int oom;
} text_buf;

static void tb_printf(text_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void tb_printf(text_buf *b, const char *fmt, ...) {
  if (b->oom) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(b->s ? b->s + b->len : NULL, b->s ? b->cap - b->len : 0, fmt, ap);
    va_end(ap);
    if (n < 0) {
      b->oom = 1;
      return;
    }
    if (b->s && b->len + (size_t)n < b->cap) {
      b->len += (size_t)n;
      return;
    }
    size_t cap = 2 * (b->cap + (size_t)n + 256);
    char *s = realloc(b->s, cap);
    if (!s) {
      b->oom = 1;
      return;
    }
    b->s = s;
    b->cap = cap;
  }
}

static void fmt_num(text_buf *b, const char *fmt, double v) {
  if (isfinite(v)) tb_printf(b, fmt, v);
}

static void sweep_csv(const sweep_curve *c, int n, text_buf *b) {
  tb_printf(b, "bearing,node,rings,ring_model,axis,s [m or rad],offset [m],x [m],tilt [rad],fx [N],fz [N],ty [N m],"
               "kxx [N/m],kyy [N/m],kzz [N/m],kxz [N/m],ktt [N m/rad]\n");
  for (int k = 0; k < n; k++)
    for (int i = 0; i < c[k].n; i++) {
      const sweep_point *p = &c[k].pt[i];
      tb_printf(b, "%zu,%ld,%d,%s,%s", c[k].bearing + 1, c[k].node, c[k].rings, c[k].model, axis_name(c[k].axis));
      const double v[12] = {p->s, p->offset, p->ex, p->tilt, p->fx, p->fz, p->ty, p->kxx, p->kyy, p->kzz, p->kxz, p->ktt};
      for (int j = 0; j < 12; j++) {
        tb_printf(b, ",");
        fmt_num(b, "%.10g", v[j]);
      }
      tb_printf(b, "\n");
    }
}

static void sweep_table(const sweep_curve *c, int n, const char *path, const char *about, text_buf *b) {
  tb_printf(b, "whirl magnets: %s, sweeps about the %s position; K = -dF/du, ktt = -dTy/dθy (positive = restoring; "
               "the seed-001 thesis prints +dF/du)\n", path, about);
  for (int k = 0; k < n; k++) {
    int t = c[k].axis == 't';
    tb_printf(b, "\nbearing %zu (node %ld, %d+%d rings, %s): %s sweep\n", c[k].bearing + 1, c[k].node, c[k].rings,
              c[k].rings, c[k].model, t ? "tilt about y" : c[k].axis == 'z' ? "axial" : "radial (x)");
    if (t)
      tb_printf(b, "%12s %12s %12s %12s %14s %16s\n", "tilt [mrad]", "offset [mm]", "fx [N]", "fz [N]", "ty [N m]",
                "ktt [N m/rad]");
    else
      tb_printf(b, "%12s %12s %12s %12s %12s %14s %14s %14s %14s\n", c[k].axis == 'z' ? "dz [mm]" : "dx [mm]",
                "offset [mm]", "fx [N]", "fz [N]", "ty [N m]", "kxx [N/m]", "kyy [N/m]", "kzz [N/m]", "kxz [N/m]");
    for (int i = 0; i < c[k].n; i++) {
      const sweep_point *p = &c[k].pt[i];
      if (t)
        tb_printf(b, "%12.5g %12.6g %12.6g %12.6g %14.6g %16.6g\n", 1e3 * p->s, 1e3 * p->offset, p->fx, p->fz, p->ty,
                  p->ktt);
      else
        tb_printf(b, "%12.5g %12.6g %12.6g %12.6g %12.6g %14.6g %14.6g %14.6g %14.6g\n", 1e3 * p->s, 1e3 * p->offset,
                  p->fx, p->fz, p->ty, p->kxx, p->kyy, p->kzz, p->kxz);
    }
  }
}

/* Three panels per axis: forces, stiffnesses, torque (and tilt stiffness). */
static whirl_status sweep_plot(const sweep_curve *c, int n, char axis, const char *path, const char *about,
                               whirl_error *err) {
  int t = axis == 't';
  whirl_plot *p = whirl_plot_new(460, 560, 3);
  if (!p) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (plot)");
  char title[160];
  snprintf(title, sizeof title, "magnet bearings: %s sweep about the %s position",
           t ? "tilt" : axis == 'z' ? "axial" : "radial", about);
  whirl_plot_title(p, title);
  whirl_plot_share_x(p, 1);
  const char *xl = t ? "tilt about y [mrad]" : axis == 'z' ? "axial displacement dz [mm]" : "radial displacement dx [mm]";
  whirl_plot_axes(p, 0, xl, "force on the rotor stack [N]", WHIRL_PLOT_GRID);
  whirl_plot_axes(p, 1, xl, t ? "ktt = -dTy/dθy [N m/rad]" : "stiffness K = -dF/du [N/m]", WHIRL_PLOT_GRID);
  whirl_plot_axes(p, 2, xl, "torque Ty [N m]", WHIRL_PLOT_GRID);
  whirl_status st = WHIRL_OK;
  int colour = 0;
  for (int k = 0; k < n && !st; k++) {
    if (c[k].axis != axis) continue;
    int m = c[k].n;
    double *x = malloc(6 * (size_t)m * sizeof *x);
    if (!x) {
      st = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (plot)");
      break;
    }
    double *fz = x + m, *fx = fz + m, *k1 = fx + m, *k2 = k1 + m, *ty = k2 + m;
    for (int i = 0; i < m; i++) {
      const sweep_point *q = &c[k].pt[i];
      x[i] = 1e3 * q->s;
      fz[i] = q->fz;
      fx[i] = q->fx;
      k1[i] = t ? q->ktt : q->kzz;
      k2[i] = t ? NAN : 0.5 * (q->kxx + q->kyy);
      ty[i] = q->ty;
    }
    char l1[96], l2[96], l3[96], l4[96];
    snprintf(l1, sizeof l1, "Fz, bearing %zu (%d+%d)", c[k].bearing + 1, c[k].rings, c[k].rings);
    snprintf(l2, sizeof l2, "Fx, bearing %zu", c[k].bearing + 1);
    snprintf(l3, sizeof l3, t ? "ktt, bearing %zu" : "kzz, bearing %zu", c[k].bearing + 1);
    snprintf(l4, sizeof l4, "krr, bearing %zu", c[k].bearing + 1);
    whirl_rgba col = whirl_plot_palette(colour++);
    whirl_plot_style s1 = {.color = col, .label = l1}, s2 = {.color = col, .dash = WHIRL_PLOT_DASHED, .label = l2};
    whirl_plot_style s3 = {.color = col, .label = l3}, s4 = {.color = col, .dash = WHIRL_PLOT_DASHED, .label = l4};
    whirl_plot_style s5 = {.color = col, .label = l1 + 4};
    if (!st) st = whirl_plot_line(p, 0, x, fz, (size_t)m, &s1);
    if (!st) st = whirl_plot_line(p, 0, x, fx, (size_t)m, &s2);
    if (!st) st = whirl_plot_line(p, 1, x, k1, (size_t)m, &s3);
    if (!st && !t) st = whirl_plot_line(p, 1, x, k2, (size_t)m, &s4);
    if (!st) st = whirl_plot_line(p, 2, x, ty, (size_t)m, &s5);
    free(x);
    if (st) whirl_error_set(err, st, NULL, 0, 0, "plot: bad data");
  }
  for (int i = 0; i < 3; i++) {
    whirl_plot_abline(p, i, 0.0, 0.0, &(whirl_plot_style){.color = whirl_plot_rgb(0.5, 0.5, 0.5), .width = 0.6});
    whirl_plot_legend(p, i, WHIRL_PLOT_BEST);
  }
  if (!st) st = whirl_plot_save(p, path, err);
  whirl_plot_free(p);
  return st;
}

/* ---- work areas ---------------------------------------------------------- */

typedef struct work_case {
  size_t bearing;
  int rings, alternating;
  const char *model;
  whirl_magnet_work_range r[32];
  int n;
} work_case;

/* Stator position (the thesis's coordinate) of an offset, in mm; limits at
 * coplanar stacks come out of the bisection as +-5e-9 m: printed as 0. */
static double spos(double offset) {
  double v = -1e3 * offset;
  return fabs(v) < 1e-5 ? 0.0 : v;
}

static void work_table(const work_case *w, int n, const char *path, double load, text_buf *b) {
  tb_printf(b, "whirl magnets: %s, work areas: stator positions (= -offset, the seed-001 thesis's coordinate) where the\n"
               "rotor is lifted (fz > 0), axially unstable (kzz < 0) and radially stable (krr > 0); K = -dF/du.\n"
               "best point: %s\n",
            path, load > 0.0 ? "where fz equals the load, with the largest krr" : "largest fz x krr");
  if (load > 0.0) tb_printf(b, "load: %.6g N\n", load);
  tb_printf(b, "%7s %5s %11s %9s %20s %10s %10s %12s %12s %10s %10s\n", "bearing", "rings", "pattern", "model",
            "stator pos. [mm]", "best [mm]", "fz [N]", "krr [N/m]", "kzz [N/m]", "peak [N]", "at [mm]");
  for (int k = 0; k < n; k++) {
    if (w[k].n == 0)
      tb_printf(b, "%7zu %5d %11s %9s %20s\n", w[k].bearing + 1, w[k].rings, w[k].alternating ? "alternating" : "same",
                w[k].model, "none");
    for (int i = w[k].n - 1; i >= 0; i--) { /* ascending stator position */
      const whirl_magnet_work_range *r = &w[k].r[i];
      char rng[48];
      snprintf(rng, sizeof rng, "%.3f..%.3f", spos(r->hi), spos(r->lo));
      tb_printf(b, "%7zu %5d %11s %9s %20s ", w[k].bearing + 1, w[k].rings, w[k].alternating ? "alternating" : "same",
                w[k].model, rng);
      if (isfinite(r->best_offset))
        tb_printf(b, "%10.3f %10.4g %12.6g %12.6g", spos(r->best_offset), r->best_fz, r->best_krr, r->best_kzz);
      else
        tb_printf(b, "%10s %10s %12s %12s", "-", "-", "-", "-");
      tb_printf(b, " %10.4g %10.3f\n", r->peak_fz, spos(r->peak_offset));
    }
  }
}

static void work_csv(const work_case *w, int n, text_buf *b) {
  tb_printf(b, "bearing,rings,pattern,ring_model,stator_from [m],stator_to [m],best_stator [m],best_fz [N],"
               "best_krr [N/m],best_kzz [N/m],peak_fz [N],peak_stator [m]\n");
  for (int k = 0; k < n; k++)
    for (int i = w[k].n - 1; i >= 0; i--) {
      const whirl_magnet_work_range *r = &w[k].r[i];
      tb_printf(b, "%zu,%d,%s,%s,%.10g,%.10g,", w[k].bearing + 1, w[k].rings, w[k].alternating ? "alternating" : "same",
                w[k].model, 1e-3 * spos(r->hi), 1e-3 * spos(r->lo));
      fmt_num(b, "%.10g", isfinite(r->best_offset) ? 1e-3 * spos(r->best_offset) : NAN);
      tb_printf(b, ",");
      fmt_num(b, "%.10g", r->best_fz);
      tb_printf(b, ",");
      fmt_num(b, "%.10g", r->best_krr);
      tb_printf(b, ",");
      fmt_num(b, "%.10g", r->best_kzz);
      tb_printf(b, ",%.10g,%.10g\n", r->peak_fz, 1e-3 * spos(r->peak_offset));
    }
}

static char *work_json(const work_case *w, int n, double load) {
  cJSON *root = cJSON_CreateObject();
  int ok = root && cJSON_AddStringToObject(root, "stiffness_convention", "K = -dF/du (positive = restoring)") &&
           cJSON_AddStringToObject(root, "coordinate", "stator position = -offset [m] (the seed-001 thesis's)") &&
           cJSON_AddStringToObject(root, "best_point", load > 0.0 ? "fz = load with the largest krr" : "largest fz * krr") &&
           add_num(root, "load_n", load > 0.0 ? load : NAN);
  cJSON *arr = ok ? cJSON_AddArrayToObject(root, "work_areas") : NULL;
  ok = arr != NULL;
  for (int k = 0; ok && k < n; k++) {
    cJSON *o = cJSON_CreateObject();
    ok = o && cJSON_AddItemToArray(arr, o) && cJSON_AddNumberToObject(o, "bearing", (double)w[k].bearing + 1) &&
         cJSON_AddNumberToObject(o, "rings", w[k].rings) &&
         cJSON_AddStringToObject(o, "pattern", w[k].alternating ? "alternating" : "same") &&
         cJSON_AddStringToObject(o, "ring_model", w[k].model);
    cJSON *rs = ok ? cJSON_AddArrayToObject(o, "ranges") : NULL;
    ok = rs != NULL;
    for (int i = w[k].n - 1; ok && i >= 0; i--) {
      const whirl_magnet_work_range *r = &w[k].r[i];
      cJSON *q = cJSON_CreateObject();
      ok = q && cJSON_AddItemToArray(rs, q) && add_num(q, "stator_from_m", 1e-3 * spos(r->hi)) &&
           add_num(q, "stator_to_m", 1e-3 * spos(r->lo)) &&
           add_num(q, "best_stator_m", isfinite(r->best_offset) ? 1e-3 * spos(r->best_offset) : NAN) &&
           add_num(q, "best_fz_n", r->best_fz) && add_num(q, "best_krr_n_per_m", r->best_krr) &&
           add_num(q, "best_kzz_n_per_m", r->best_kzz) && add_num(q, "peak_fz_n", r->peak_fz) &&
           add_num(q, "peak_stator_m", 1e-3 * spos(r->peak_offset));
    }
  }
  char *text = ok ? cJSON_Print(root) : NULL;
  cJSON_Delete(root);
  return text;
}

/* ---- the command ----------------------------------------------------------- */

static int usage_error(const char *opt, const char *msg) {
  fprintf(stderr, "whirl magnets: --%s: %s\n", opt, msg);
  return WHIRL_EXIT_USAGE;
}

static int emit_text(const char *path, text_buf *b) {
  if (b->oom) return WHIRL_EXIT_FAIL;
  if (b->len && b->s[b->len - 1] == '\n') b->s[--b->len] = '\0';
  return cli_emit(path, b->s ? b->s : "");
}

static int run_magnets(const cli_command *cmd, const cli_args *args) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl magnets %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  const char *path = args->positional[0], *v;
  whirl_error err;
  whirl_error_clear(&err);
  const whirl_magnet_ring_model *force_model = NULL;
  if ((v = cli_get(cmd, args, "ring-model")) && whirl_magnet_ring_model_find(v, &force_model, &err) != WHIRL_OK)
    return usage_error("ring-model", err.message);
  const char *sweep_txt = cli_get(cmd, args, "sweep"), *csv = cli_get(cmd, args, "csv"), *svg = cli_get(cmd, args, "svg");
  int work = cli_get(cmd, args, "work-area") != NULL, json = cli_get(cmd, args, "json") != NULL;
  if (work && sweep_txt) return usage_error("work-area", "cannot be combined with --sweep");
  if (json && csv && strcmp(csv, "-") == 0) return usage_error("csv", "'-' (stdout) cannot be combined with --json");
  if (csv && !work && !sweep_txt) return usage_error("csv", "needs --sweep or --work-area");
  if (svg && !sweep_txt) return usage_error("svg", "needs --sweep");
  static const char *const sweep_only[] = {"about", NULL};
  static const char *const work_only[] = {"rings", "pattern", "range", "step", "load", NULL};
  for (int i = 0; sweep_only[i]; i++)
    if (cli_get(cmd, args, sweep_only[i]) && !sweep_txt) return usage_error(sweep_only[i], "needs --sweep");
  for (int i = 0; work_only[i]; i++)
    if (cli_get(cmd, args, work_only[i]) && !work) return usage_error(work_only[i], "needs --work-area");
  sweep_axis ax[MAX_AXES];
  int n_ax = 0;
  if (sweep_txt && parse_sweep(sweep_txt, ax, &n_ax))
    return usage_error("sweep", "expected AXIS:FROM:TO:COUNT[,...] with AXIS z, r (lengths: mm, um, m) or t "
                                "(angles: mrad, rad, deg), FROM < TO, COUNT 2..100000, e.g. z:-10mm:10mm:201");
  for (int i = 0; i < n_ax; i++)
    for (int j = 0; j < i; j++)
      if (ax[i].axis == ax[j].axis) return usage_error("sweep", "an axis is given twice");
  const char *about = "operating";
  if ((v = cli_get(cmd, args, "about"))) {
    if (strcmp(v, "operating") && strcmp(v, "nominal") && strcmp(v, "centred") && strcmp(v, "centered"))
      return usage_error("about", "expected operating, nominal or centred");
    about = strcmp(v, "centered") == 0 ? "centred" : v;
  }
  int ring_lo = 0, ring_hi = 0, pat_lo = -1, pat_hi = -1;
  double wlo = -10e-3, whi = 10e-3, step = 0.05e-3, load = 0.0;
  if ((v = cli_get(cmd, args, "rings"))) {
    char *e;
    long a = strtol(v, &e, 10), b = a;
    if (e[0] == '.' && e[1] == '.') b = strtol(e + 2, &e, 10);
    if (*e || e == v || a < 1 || b < a || b > 64) return usage_error("rings", "expected N or N..M with 1 <= N <= M <= 64");
    ring_lo = (int)a;
    ring_hi = (int)b;
  }
  if ((v = cli_get(cmd, args, "pattern"))) {
    if (strcmp(v, "same") == 0) pat_lo = pat_hi = 0;
    else if (strcmp(v, "alternating") == 0) pat_lo = pat_hi = 1;
    else if (strcmp(v, "both") == 0) pat_lo = 0, pat_hi = 1;
    else return usage_error("pattern", "expected same, alternating or both");
  }
  if ((v = cli_get(cmd, args, "range"))) {
    double a, b;
    if (parse_interval(v, length_units, &a, &b) || !(b > a))
      return usage_error("range", "expected FROM:TO stator positions with a length unit (mm, um, m), FROM < TO");
    wlo = -b; /* offsets */
    whi = -a;
  }
  if ((v = cli_get(cmd, args, "step"))) {
    int u;
    if (parse_quantity(v, strlen(v), length_units, &step, &u) || !u || !(step > 0.0))
      return usage_error("step", "expected a positive length with its unit, e.g. 0.05mm");
  }
  if ((whi - wlo) / step > 1e6) return usage_error("step", "more than 1e6 steps over the range");
  if ((v = cli_get(cmd, args, "load"))) {
    char *e;
    load = strtod(v, &e);
    if (*e == 'N') e++;
    if (*e || e == v || !isfinite(load) || !(load > 0.0)) return usage_error("load", "expected a positive force in N");
  }
  long only = 0;
  if ((v = cli_get(cmd, args, "bearing"))) {
    char *e;
    only = strtol(v, &e, 10);
    if (*e || e == v || only < 1) return usage_error("bearing", "expected a bearing number 1, 2, ...");
  }

  whirl_model *md;
  whirl_system *sys;
  int rc = cli_load_system(path, &md, &sys);
  if (rc) return rc;
  size_t nb = md->n_magnet_bearings;
  magnet_report *rep = calloc(nb + 1, sizeof *rep);
  sweep_curve *curves = calloc(nb * MAX_AXES + 1, sizeof *curves);
  work_case *wc = NULL;
  int n_curves = 0, n_wc = 0;
  whirl_static_result *op = NULL;
  char *jtext = NULL;
  text_buf tb = {0};
  if (!rep || !curves) {
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  if (nb == 0) {
    fprintf(stderr, "whirl magnets: %s has no magnet_bearings\n", path);
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  if (only > (long)nb) {
    fprintf(stderr, "whirl magnets: --bearing: %s has %zu magnet bearing%s\n", path, nb, nb == 1 ? "" : "s");
    rc = WHIRL_EXIT_USAGE;
    goto done;
  }
  if (work) {
    int nr = ring_lo ? ring_hi - ring_lo + 1 : 1, np = pat_lo >= 0 ? pat_hi - pat_lo + 1 : 1;
    wc = calloc(nb * (size_t)nr * (size_t)np, sizeof *wc);
    if (!wc) {
      rc = WHIRL_EXIT_FAIL;
      goto done;
    }
    int progress = cli_show_progress(cmd, args);
    for (size_t b = 0; b < nb; b++) {
      if (only && (long)b + 1 != only) continue;
      const whirl_magnet_bearing *mb = &md->magnet_bearings[b];
      for (int n = ring_lo ? ring_lo : mb->rings; n <= (ring_lo ? ring_hi : mb->rings); n++)
        for (int pa = pat_lo >= 0 ? pat_lo : mb->alternating; pa <= (pat_lo >= 0 ? pat_hi : mb->alternating); pa++) {
          whirl_magnet_stack_spec spec = bearing_spec(mb, force_model);
          spec.n_rings = n;
          spec.alternating = pa;
          work_case *w = &wc[n_wc++];
          w->bearing = b;
          w->rings = n;
          w->alternating = pa;
          w->model = whirl_magnet_ring_model_name(spec.model);
          if (progress) fprintf(stderr, "\rwhirl magnets: bearing %zu, %d rings, %s ...", b + 1, n, pa ? "alternating" : "same");
          if (whirl_magnet_work_areas(&spec, wlo, whi, step, load, w->r, 32, &w->n, &err) != WHIRL_OK) goto fail;
          if (w->n > 32) w->n = 32;
        }
    }
    if (progress) fprintf(stderr, "\r%60s\r", "");
    if (csv) {
      work_csv(wc, n_wc, &tb);
      if ((rc = emit_text(csv, &tb))) goto done;
      if (strcmp(csv, "-") == 0) goto done;
      free(tb.s);
      tb = (text_buf){0};
    }
    if (json) {
      if (!(jtext = work_json(wc, n_wc, load))) goto fail;
      rc = cli_emit(NULL, jtext);
      goto done;
    }
    work_table(wc, n_wc, path, load, &tb);
    rc = emit_text(NULL, &tb);
    goto done;
  }

  int need_op = !sweep_txt || strcmp(about, "operating") == 0;
  if (need_op && whirl_static_solve_nonlinear(sys, NULL, &op, NULL, &err) != WHIRL_OK) goto fail;
  if (sweep_txt) {
    int progress = cli_show_progress(cmd, args);
    for (size_t b = 0; b < nb; b++) {
      if (only && (long)b + 1 != only) continue;
      const whirl_magnet_bearing *mb = &md->magnet_bearings[b];
      whirl_magnet_stack_spec spec = bearing_spec(mb, force_model);
      double u0[3] = {0, 0, 0};
      if (strcmp(about, "operating") == 0) bearing_disp(mb, op->q, u0);
      if (strcmp(about, "centred") == 0) spec.offset = 0.0;
      for (int a = 0; a < n_ax; a++) {
        if (ax[a].axis == 't' && spec.model != whirl_magnet_ring_circular) {
          fprintf(stderr, "whirl magnets: --sweep t: the tilted stack needs the circular ring model (bearing %zu is %s)\n",
                  b + 1, whirl_magnet_ring_model_name(spec.model));
          rc = WHIRL_EXIT_USAGE;
          goto done;
        }
        sweep_curve *c = &curves[n_curves++];
        c->bearing = b;
        c->node = md->nodes[mb->node].id;
        c->rings = mb->rings;
        c->model = whirl_magnet_ring_model_name(spec.model);
        c->axis = ax[a].axis;
        c->n = ax[a].count;
        if (!(c->pt = calloc((size_t)c->n, sizeof *c->pt))) {
          rc = WHIRL_EXIT_FAIL;
          goto done;
        }
        for (int i = 0; i < c->n; i++) {
          double s = ax[a].from + (ax[a].to - ax[a].from) * i / (c->n - 1);
          if (progress) fprintf(stderr, "\rwhirl magnets: bearing %zu, %s sweep, point %d/%d", b + 1, axis_name(c->axis), i + 1, c->n);
          if (sweep_eval(&spec, u0, c->axis, s, &c->pt[i], &err) != WHIRL_OK) {
            char msg[WHIRL_ERROR_MSG_MAX];
            snprintf(msg, sizeof msg, "bearing %zu, %s = %g %s: %.400s", b + 1, axis_name(c->axis),
                     1e3 * s, c->axis == 't' ? "mrad" : "mm", err.message);
            snprintf(err.message, sizeof err.message, "%s", msg);
            goto fail;
          }
        }
      }
    }
    if (progress) fprintf(stderr, "\r%60s\r", "");
    if (svg) {
      for (int a = 0; a < n_ax; a++) {
        char sfx[4] = {'_', ax[a].axis, 0, 0};
        char *file = n_ax == 1 ? strdup(svg) : cli_with_suffix(svg, sfx);
        whirl_status st = file ? sweep_plot(curves, n_curves, ax[a].axis, file, about, &err) : WHIRL_ENOMEM;
        free(file);
        if (st) goto fail;
      }
    }
    if (csv) {
      sweep_csv(curves, n_curves, &tb);
      if ((rc = emit_text(csv, &tb))) goto done;
      if (strcmp(csv, "-") == 0) goto done;
      free(tb.s);
      tb = (text_buf){0};
    }
    if (json) {
      if (!(jtext = sweep_json(curves, n_curves, about))) goto fail;
      rc = cli_emit(NULL, jtext);
      goto done;
    }
    sweep_table(curves, n_curves, path, about, &tb);
    rc = emit_text(NULL, &tb);
    goto done;
  }

  size_t n_rep = 0;
  for (size_t b = 0; b < nb; b++) {
    if (only && (long)b + 1 != only) continue;
    if (evaluate(md, op->q, b, force_model, &rep[n_rep++], &err) != WHIRL_OK) goto fail;
  }
  if (json) {
    if (!(jtext = to_json(rep, n_rep))) goto fail;
    rc = cli_emit(NULL, jtext);
    goto done;
  }
  printf("whirl magnets: %s at the static operating point; stiffness K = -dF/du (positive = restoring)\n", path);
  printf("%6s %6s %12s %10s %12s %14s %14s %14s %16s %14s\n", "node", "rings", "offset [m]", "model", "fz [N]",
         "krr [N/m]", "kzz [N/m]", "trace [N/m]", "ktt [N m/rad]", "kx,ty [N/rad]");
  for (size_t b = 0; b < n_rep; b++) {
    const double *K = rep[b].K;
    printf("%6ld %6d %12.6g %10s %12.6g %14.6g %14.6g %14.3g", rep[b].node, rep[b].rings, rep[b].offset, rep[b].model,
           rep[b].f[2], 0.5 * (K[0] + K[6]), K[12], K[0] + K[6] + K[12]);
    if (isfinite(K[24])) printf(" %16.6g %14.6g\n", 0.5 * (K[18] + K[24]), K[4]);
    else printf(" %16s %14.6g\n", "n/a", K[20]);
  }
  printf("tilt about the rotor-stack centre: ktt = -dT/dθ (circular ring model only), kx,ty = -dFx/dθy = -dTy/dx\n");
  goto done;
fail:
  if (!err.file[0]) snprintf(err.file, sizeof err.file, "%s", path);
  cli_report(&err);
  rc = WHIRL_EXIT_FAIL;
done:
  free(jtext);
  free(tb.s);
  free(rep);
  for (int k = 0; k < n_curves; k++) free(curves[k].pt);
  free(curves);
  free(wc);
  whirl_static_result_free(op);
  whirl_system_free(sys);
  whirl_model_free(md);
  return rc;
}

const cli_command cli_cmd_magnets = {
    "magnets",
    "MODEL [--ring-model circular|square] [--json] [--bearing K] [--sweep z:-10mm:10mm:201[,r:..][,t:..] [--about "
    "operating|nominal|centred] [--csv FILE] [--svg FILE]] [--work-area [--rings N..M] [--pattern same|alternating|both] "
    "[--range FROM:TO] [--step S] [--load N] [--csv FILE]]",
    "forces, stiffnesses (translation and tilt), sweeps and work areas of the permanent-magnet bearings",
    "Without --sweep or --work-area: finds the static operating point (gravity,\n"
    "static loads, the full nonlinear magnet forces) and reports for each magnet\n"
    "bearing the rotor-stack offset above its stator stack, the axial force, the\n"
    "radial and axial stiffness from the magnet geometry, and the tilt stiffness\n"
    "ktt = -dT/dθ about the rotor-stack centre with the translation-tilt coupling\n"
    "kx,ty = -dFx/dθy (= -dTy/dx; circular ring model only: a tilted stack is\n"
    "integrated over its faces, about 0.1 s per bearing, more for alternating\n"
    "stacks). Stiffness follows the bearing convention K = -dF/du (positive =\n"
    "restoring): a radially stable, axially unstable bearing has krr > 0 and\n"
    "kzz < 0. (Theses often print dF/dx, the opposite sign; the seed-001 thesis\n"
    "does.) Earnshaw's theorem makes kxx + kyy + kzz = 0; the table prints that\n"
    "trace as a check of the quadrature. The magnet geometry is the model's\n"
    "magnet_bearings; there is no separate geometry file.\n"
    "\n"
    "--sweep AXIS:FROM:TO:COUNT[,...] moves the rotor stack relative to its\n"
    "stator: z axially, r radially (along x), t tilts it about y through its\n"
    "centre (circular model); about the operating point (--about operating,\n"
    "default), the model's nominal geometry (nominal: coaxial at the model's\n"
    "offset) or the centred position (centred: coaxial, stack centres level).\n"
    "Columns: displacement, offset, Fx, Fz [N], torque Ty [N m], kxx, kyy, kzz,\n"
    "kxz [N/m] (ktt [N m/rad] on tilt sweeps, central differences of Ty over\n"
    "±0.1 mrad). --csv FILE writes them as CSV, --json prints JSON, --svg FILE\n"
    "plots forces, stiffnesses and torque (FILE_z.svg, FILE_r.svg, ... for\n"
    "several axes).\n"
    "\n"
    "--work-area scans the stator position (= -offset, the thesis's coordinate)\n"
    "over --range (default -10mm:10mm) in --step (0.05mm) and prints the ranges\n"
    "where the rotor is lifted (fz > 0), axially unstable (kzz < 0) and radially\n"
    "stable (krr > 0), limits bisected to 1e-5 mm, for --rings N..M and\n"
    "--pattern same|alternating|both (default: the bearing's own), with the\n"
    "force at each range's best point (largest fz x krr, or with --load N the\n"
    "point where fz = N with the largest krr) and its peak lift.",
    magnets_options, run_magnets};
