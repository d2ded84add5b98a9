/* whirl: tabulated magnet-stack force (include/whirl/magnet_table.h).
 *
 * Bicubic Hermite patches on a uniform (r, z) grid; per node eight numbers,
 * [F_r, ∂F_r/∂r, ∂F_r/∂z, ∂²F_r/∂r∂z, F_z, ∂F_z/∂r, ∂F_z/∂z, ∂²F_z/∂r∂z].
 * The cubic Hermite basis on s in [0, 1] is
 *     P0 = (1 + 2s)(1 - s)²,  P1 = s²(3 - 2s),  Q0 = s(1 - s)²,  Q1 = s²(s - 1)
 * (de Boor, A Practical Guide to Splines, 2001, ch. IV; the bicubic patch is
 * its tensor product, e.g. Press et al., Numerical Recipes 3rd ed. §3.6.3),
 * which interpolates values and first derivatives with an O(h⁴) error. */
#include "whirl/magnet_table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "physics/magnet_impl.h"

#define NV 8 /* numbers per node */

struct whirl_magnet_table {
  whirl_magnet_stack_spec spec; /* copy of the stack */
  int n_r, n_z;                 /* intervals */
  double r_max, z_min, z_max;   /* envelope [m] */
  double h_r, h_z;              /* grid steps [m] */
  double *node;                 /* (n_r + 1)(n_z + 1) x NV, node (i, j) at NV (j (n_r + 1) + i) */
  whirl_magnet_table_info info;
};

whirl_magnet_table_opts whirl_magnet_table_opts_default(void) {
  whirl_magnet_table_opts o;
  memset(&o, 0, sizeof o);
  return o;
}

/* Node coordinates; the last node sits exactly on the envelope's edge (no
 * rounding past a contact radius). */
static double node_r(const whirl_magnet_table *t, int i) { return i == t->n_r ? t->r_max : i * t->h_r; }
static double node_z(const whirl_magnet_table *t, int j) { return j == t->n_z ? t->z_max : t->z_min + j * t->h_z; }

/* The patch of cell (i, j) at local (s, u): F_r, F_z and their r, z derivatives
 * (out[0..5] = F_r, ∂F_r/∂r, ∂F_r/∂z, F_z, ∂F_z/∂r, ∂F_z/∂z). */
static void patch(const whirl_magnet_table *t, int i, int j, double s, double u, double out[6]) {
  const double hr = t->h_r, hz = t->h_z;
  const double P[2] = {(1 + 2 * s) * (1 - s) * (1 - s), s * s * (3 - 2 * s)};
  const double Q[2] = {s * (1 - s) * (1 - s), s * s * (s - 1)};
  const double dP[2] = {6 * s * s - 6 * s, 6 * s - 6 * s * s};
  const double dQ[2] = {3 * s * s - 4 * s + 1, 3 * s * s - 2 * s};
  const double Pz[2] = {(1 + 2 * u) * (1 - u) * (1 - u), u * u * (3 - 2 * u)};
  const double Qz[2] = {u * (1 - u) * (1 - u), u * u * (u - 1)};
  const double dPz[2] = {6 * u * u - 6 * u, 6 * u - 6 * u * u};
  const double dQz[2] = {3 * u * u - 4 * u + 1, 3 * u * u - 2 * u};
  for (int c = 0; c < 2; c++) {
    double v = 0, vr = 0, vz = 0;
    for (int b = 0; b < 2; b++)
      for (int a = 0; a < 2; a++) {
        const double *d = t->node + NV * ((size_t)(j + b) * (size_t)(t->n_r + 1) + (size_t)(i + a)) + 4 * c;
        const double F = d[0], Fr = hr * d[1], Fz = hz * d[2], Frz = hr * hz * d[3];
        v += P[a] * Pz[b] * F + Q[a] * Pz[b] * Fr + P[a] * Qz[b] * Fz + Q[a] * Qz[b] * Frz;
        vr += dP[a] * Pz[b] * F + dQ[a] * Pz[b] * Fr + dP[a] * Qz[b] * Fz + dQ[a] * Qz[b] * Frz;
        vz += P[a] * dPz[b] * F + Q[a] * dPz[b] * Fr + P[a] * dQz[b] * Fz + Q[a] * dQz[b] * Frz;
      }
    out[3 * c] = v;
    out[3 * c + 1] = vr / hr;
    out[3 * c + 2] = vz / hz;
  }
}

/* (r, z) inside the envelope -> cell and local coordinates. */
static void locate(const whirl_magnet_table *t, double r, double z, int *i, int *j, double *s, double *u) {
  int a = (int)(r / t->h_r), b = (int)((z - t->z_min) / t->h_z);
  if (a > t->n_r - 1) a = t->n_r - 1;
  if (b > t->n_z - 1) b = t->n_z - 1;
  if (a < 0) a = 0;
  if (b < 0) b = 0;
  *i = a;
  *j = b;
  *s = (r - a * t->h_r) / t->h_r;
  *u = (z - (t->z_min + b * t->h_z)) / t->h_z;
}

static void eval_rz(const whirl_magnet_table *t, double r, double z, double out[6]) {
  int i, j;
  double s, u;
  locate(t, r, z, &i, &j, &s, &u);
  patch(t, i, j, s, u, out);
}

int whirl_magnet_table_eval(const whirl_magnet_table *t, const double disp[3], double f[3], double dFdu[9]) {
  const double x = disp[0], y = disp[1], z = disp[2], r = hypot(x, y);
  if (!(r <= t->r_max && z >= t->z_min && z <= t->z_max)) return 1; /* also NaN */
  double v[6];
  eval_rz(t, r, z, v);
  /* direction of the radial offset; at r = 0 any, F_r(0) = 0 */
  double c = 1.0, sn = 0.0, fr_over_r = v[1];
  if (r > 0.0) {
    c = x / r;
    sn = y / r;
    fr_over_r = v[0] / r;
  }
  f[0] = v[0] * c;
  f[1] = v[0] * sn;
  f[2] = v[3];
  if (dFdu) {
    /* F_x = F_r x / r: ∂/∂x = F_r' c² + (F_r / r) s², ∂/∂y = (F_r' - F_r / r) c s */
    dFdu[0] = v[1] * c * c + fr_over_r * sn * sn;
    dFdu[1] = (v[1] - fr_over_r) * c * sn;
    dFdu[2] = v[2] * c;
    dFdu[3] = dFdu[1];
    dFdu[4] = v[1] * sn * sn + fr_over_r * c * c;
    dFdu[5] = v[2] * sn;
    dFdu[6] = v[4] * c;
    dFdu[7] = v[4] * sn;
    dFdu[8] = v[5];
  }
  return 0;
}

double whirl_magnet_table_margin(const whirl_magnet_table *t, const double disp[3]) {
  double m = t->r_max - hypot(disp[0], disp[1]);
  m = fmin(m, disp[2] - t->z_min);
  return fmin(m, t->z_max - disp[2]);
}

const whirl_magnet_table_info *whirl_magnet_table_get_info(const whirl_magnet_table *t) { return &t->info; }

void whirl_magnet_table_free(whirl_magnet_table *t) {
  if (!t) return;
  free(t->node);
  free(t);
}

/* ---- building ------------------------------------------------------------------- */

/* Direct evaluation at (r, 0, z). */
static whirl_status direct(const whirl_magnet_table *t, double r, double z, unsigned what, whirl_magnet_eval *ev,
                           whirl_error *err) {
  const double d[3] = {r, 0.0, z};
  return whirl_magnet_stack_eval(&t->spec, d, what, ev, err);
}

/* Second-order difference of g at index k of an equally spaced sequence
 * g[k * stride], k = 0..n (n >= 2), step h: central inside, one-sided at the ends. */
static double diff2(const double *g, size_t stride, int k, int n, double h) {
  if (k == 0) return (-3 * g[0] + 4 * g[stride] - g[2 * stride]) / (2 * h);
  if (k == n) return (3 * g[(size_t)n * stride] - 4 * g[(size_t)(n - 1) * stride] + g[(size_t)(n - 2) * stride]) / (2 * h);
  return (g[(size_t)(k + 1) * stride] - g[(size_t)(k - 1) * stride]) / (2 * h);
}

/* Values and first derivatives at every node from the direct evaluation,
 * then the cross derivatives. */
static whirl_status fill_nodes(whirl_magnet_table *t, whirl_error *err) {
  const int nr = t->n_r, nz = t->n_z;
  const size_t w = (size_t)nr + 1;
  for (int j = 0; j <= nz; j++)
    for (int i = 0; i <= nr; i++) {
      whirl_magnet_eval ev;
      whirl_status st = direct(t, node_r(t, i), node_z(t, j), WHIRL_MAGNET_STIFFNESS, &ev, err);
      t->info.n_direct++;
      if (st) return st;
      double *d = t->node + NV * ((size_t)j * w + (size_t)i);
      /* dF/du = -K, K row-major [3 i + j]; at θ = 0 row x is F_r, row z is F_z */
      d[0] = ev.f[0];
      d[1] = -ev.K[0];
      d[2] = -ev.K[2];
      d[4] = ev.f[2];
      d[5] = -ev.K[6];
      d[6] = -ev.K[8];
      if (i == 0) { /* axial symmetry, exactly: F_r odd, F_z even in r */
        d[0] = 0.0;
        d[2] = 0.0;
        d[5] = 0.0;
      }
    }
  /* ∂²F/∂r∂z: the mean of d/dz(∂F/∂r) and d/dr(∂F/∂z), each a second-order
   * difference of exact first derivatives.  At r = 0 the r-difference uses
   * the mirror node: ∂F_r/∂z is odd in r (ghost value -g(h): (g(h) - g(-h)) / 2h
   * = g(h) / h), ∂F_z/∂z even (derivative 0, and so ∂²F_z/∂r∂z = 0). */
  for (int j = 0; j <= nz; j++)
    for (int i = 0; i <= nr; i++) {
      double *d = t->node + NV * ((size_t)j * w + (size_t)i);
      for (int c = 0; c < 2; c++) {
        const double *col = t->node + NV * (size_t)i + 4 * c; /* node (i, 0) of component c */
        const double *row = t->node + NV * ((size_t)j * w) + 4 * c;
        double dz_of_dr = diff2(col + 1, NV * w, j, nz, t->h_z);
        double dr_of_dz;
        if (i == 0) dr_of_dz = c == 0 ? row[NV + 2] / t->h_r : 0.0;
        else dr_of_dz = diff2(row + 2, NV, i, nr, t->h_r);
        d[4 * c + 3] = 0.5 * (dz_of_dr + dr_of_dz);
      }
      if (i == 0) d[7] = 0.0;
    }
  return WHIRL_OK;
}

/* Errors at the check points: cell centres (force and stiffness) and edge
 * midpoints (force).  e_r: at the midpoints of r-edges, e_z: of z-edges, e_c:
 * at the centres; relative to S_r, S_z. */
static whirl_status check(whirl_magnet_table *t, double *e_r, double *e_z, double *e_c, whirl_error *err) {
  const int nr = t->n_r, nz = t->n_z;
  double sr = 0, sz = 0;
  for (size_t k = 0; k < (size_t)(nr + 1) * (size_t)(nz + 1); k++) {
    sr = fmax(sr, fabs(t->node[NV * k]));
    sz = fmax(sz, fabs(t->node[NV * k + 4]));
  }
  t->info.s_fr = sr;
  t->info.s_fz = sz;
  sr = fmax(sr, 1e-300);
  sz = fmax(sz, 1e-300);
  double er = 0, ez = 0, ec = 0, efr = 0, efz = 0, dk = 0, kmax = 0;
  for (int kind = 0; kind < 3; kind++) /* 0: r-edge midpoints, 1: z-edge midpoints, 2: centres */
    for (int j = 0; j <= nz - (kind != 0); j++)
      for (int i = 0; i <= nr - (kind != 1); i++) {
        double r = (kind != 1) ? (i + 0.5) * t->h_r : node_r(t, i);
        double z = (kind != 0) ? t->z_min + (j + 0.5) * t->h_z : node_z(t, j);
        whirl_magnet_eval ev;
        whirl_status st = direct(t, r, z, kind == 2 ? WHIRL_MAGNET_STIFFNESS : WHIRL_MAGNET_FORCE, &ev, err);
        t->info.n_direct++;
        if (st) return st;
        const double d[3] = {r, 0.0, z};
        double f[3], J[9];
        whirl_magnet_table_eval(t, d, f, J);
        double a = fabs(f[0] - ev.f[0]) / sr, b = fabs(f[2] - ev.f[2]) / sz, e = fmax(a, b);
        efr = fmax(efr, a);
        efz = fmax(efz, b);
        if (kind == 0) er = fmax(er, e);
        else if (kind == 1) ez = fmax(ez, e);
        else {
          ec = fmax(ec, e);
          for (int q = 0; q < 9; q++) {
            dk = fmax(dk, fabs(-J[q] - ev.K[q]));
            kmax = fmax(kmax, fabs(ev.K[q]));
          }
        }
      }
  *e_r = er;
  *e_z = ez;
  *e_c = ec;
  t->info.err = fmax(er, fmax(ez, ec));
  t->info.err_fr = efr;
  t->info.err_fz = efz;
  t->info.err_k = kmax > 0 ? dk / kmax : 0.0;
  return WHIRL_OK;
}

/* New interval count for an axis whose error e should come below target
 * (error ~ h⁴), with a 10 % margin, at least x1.25 and at most x4. */
static int refine(int n, double e, double target) {
  double f = 1.1 * pow(e / target, 0.25);
  f = fmin(fmax(f, 1.25), 4.0);
  return (int)ceil(n * f);
}

whirl_status whirl_magnet_table_build(const whirl_magnet_stack_spec *spec, const whirl_magnet_table_opts *opts,
                                      whirl_magnet_table **out, whirl_error *err) {
  if (!out) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet table: NULL argument");
  *out = NULL;
  if (!spec) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet table: NULL argument");
  whirl_magnet_table_opts o = opts ? *opts : whirl_magnet_table_opts_default();
  if (spec->model && spec->model != whirl_magnet_ring_circular)
    return whirl_error_set(err, WHIRL_EUNSUPPORTED, NULL, 0, 0,
                           "magnet table: needs the axisymmetric circular ring model (got '%s')",
                           whirl_magnet_ring_model_name(spec->model));
  double stack_tol = spec->rel_tol == 0.0 ? WHIRL_MAGNET_DEFAULT_TOL : spec->rel_tol;
  double tol = o.tol == 0.0 ? WHIRL_MAGNET_TABLE_DEFAULT_TOL : o.tol;
  if (!(tol >= 10.0 * stack_tol && tol <= 0.1))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet table: tol %g outside [%g, 0.1] (at least 10 x the stack's accuracy %g)", tol,
                           10.0 * stack_tol, stack_tol);
  double gap = INFINITY;
  if (spec->rotor.od <= spec->stator.id) gap = 0.5 * (spec->stator.id - spec->rotor.od);
  else if (spec->stator.od <= spec->rotor.id) gap = 0.5 * (spec->rotor.id - spec->stator.od);
  double r_max = o.r_max != 0.0 ? o.r_max : isfinite(gap) ? gap : 0.1 * spec->rotor.od;
  double z_min = o.z_min, z_max = o.z_max;
  if (z_min == 0.0 && z_max == 0.0) {
    z_min = -WHIRL_MAGNET_TABLE_DEFAULT_DZ;
    z_max = WHIRL_MAGNET_TABLE_DEFAULT_DZ;
  }
  if (!(isfinite(r_max) && r_max > 0.0 && isfinite(z_min) && isfinite(z_max) && z_max > z_min))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet table: need 0 < r_max and z_min < z_max, finite (got r_max %g, z %g .. %g)",
                           r_max, z_min, z_max);
  if (o.n_r < 0 || o.n_z < 0 || (o.n_r && o.n_r < 2) || (o.n_z && o.n_z < 2) || o.n_r > WHIRL_MAGNET_TABLE_MAX_N ||
      o.n_z > WHIRL_MAGNET_TABLE_MAX_N)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet table: n_r, n_z must be 0 or 2..%d (got %d, %d)",
                           WHIRL_MAGNET_TABLE_MAX_N, o.n_r, o.n_z);
  if (o.outside != WHIRL_MAGNET_TABLE_FALLBACK && o.outside != WHIRL_MAGNET_TABLE_EVENT)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet table: unknown outside policy %d", (int)o.outside);

  whirl_magnet_table *t = calloc(1, sizeof *t);
  if (!t) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "magnet table: out of memory");
  t->spec = *spec;
  t->r_max = r_max;
  t->z_min = z_min;
  t->z_max = z_max;
  t->info.tol = tol;
  t->info.r_max = r_max;
  t->info.z_min = z_min;
  t->info.z_max = z_max;
  int nr = o.n_r ? o.n_r : 4, nz = o.n_z ? o.n_z : 2;
  whirl_status st = WHIRL_OK;
  for (int it = 0;; it++) {
    free(t->node);
    t->node = malloc(NV * (size_t)(nr + 1) * (size_t)(nz + 1) * sizeof *t->node);
    if (!t->node) {
      st = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "magnet table: out of memory (%d x %d)", nr, nz);
      break;
    }
    t->n_r = nr;
    t->n_z = nz;
    t->h_r = r_max / nr;
    t->h_z = (z_max - z_min) / nz;
    t->info.n_r = nr;
    t->info.n_z = nz;
    t->info.refinements = it;
    double er, ez, ec;
    if ((st = fill_nodes(t, err)) || (st = check(t, &er, &ez, &ec, err))) {
      if ((st == WHIRL_EINVAL || st == WHIRL_ENOCONV) && err) { /* rings intersecting or too close */
        char why[WHIRL_ERROR_MSG_MAX];
        snprintf(why, sizeof why, "%s", err->message);
        st = whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                             "magnet table: the stack cannot be evaluated over r <= %g m, z in [%g, %g] m: %.300s",
                             r_max, z_min, z_max, why);
      }
      break;
    }
    /* The midpoints are where a 1-D cubic Hermite error s²(1 - s)² peaks, not
     * exactly the 2-D patch's: random points showed up to 1.3 x the midpoint
     * maximum (test_magnet_table.c), so the midpoints must meet tol / 2. */
    const double target = WHIRL_MAGNET_TABLE_SAFETY * tol;
    if (t->info.err <= target || (o.n_r && o.n_z)) break;
    int nr2 = nr, nz2 = nz;
    if (!o.n_r && er > 0.5 * target) nr2 = refine(nr, er, 0.5 * target);
    if (!o.n_z && ez > 0.5 * target) nz2 = refine(nz, ez, 0.5 * target);
    if (nr2 == nr && nz2 == nz) { /* only the centres fail: both axes a little */
      if (!o.n_r) nr2 = refine(nr, ec, target);
      if (!o.n_z) nz2 = refine(nz, ec, target);
    }
    if (nr2 > WHIRL_MAGNET_TABLE_MAX_N || nz2 > WHIRL_MAGNET_TABLE_MAX_N) {
      st = whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                           "magnet table: error %.3g > tol %.3g with %d x %d intervals; the next grid (%d x %d) "
                           "exceeds %d per axis",
                           t->info.err, tol, nr, nz, nr2, nz2, WHIRL_MAGNET_TABLE_MAX_N);
      break;
    }
    nr = nr2;
    nz = nz2;
  }
  if (st) {
    whirl_magnet_table_free(t);
    return st;
  }
  *out = t;
  return WHIRL_OK;
}
