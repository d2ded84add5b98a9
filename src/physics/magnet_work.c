/* whirl: the work-area analysis of the seed-001 thesis (sections 4.1.2 to
 * 4.4.3): offsets of the rotor stack over its stator stack where the rotor
 * is lifted (Fz > 0), axially unstable (K_zz < 0: the thesis's "positive
 * axial stiffness") and radially stable (K_rr > 0).  The thesis sweeps the
 * stator over ±10 mm and reads the ranges off the curves; here the sweep
 * grid finds the sign changes and bisection pins each limit to 1e-8 m.
 *
 * Best point of a range (the thesis's "optimal force developed" is the force
 * at its chosen position, which it states only for the 1 mm layout):
 *   - load <= 0: the point maximising Fz · K_rr, lift and radial centring
 *     together (both vanish at the ends of a same-direction range: Fz at
 *     coplanar rings, K_rr at the force peak); golden-section search around
 *     the best grid point;
 *   - load > 0: the point where Fz = load with the largest K_rr (bisection
 *     of Fz - load between grid points); NAN when the range never carries
 *     the load. */
#include <math.h>
#include <string.h>

#include "whirl/magnet.h"

typedef struct work_point {
  double fz, krr, kzz; /* [N], [N/m], [N/m] */
  int ok;              /* lifted, axially unstable, radially stable */
} work_point;

static whirl_status at(const whirl_magnet_stack_spec *s0, double offset, work_point *p, whirl_error *err) {
  whirl_magnet_stack_spec s = *s0;
  s.offset = offset;
  const double d[3] = {0.0, 0.0, 0.0};
  whirl_magnet_eval e;
  whirl_status st = whirl_magnet_stack_eval(&s, d, WHIRL_MAGNET_STIFFNESS, &e, err);
  if (st) return st;
  p->fz = e.f[2];
  p->krr = 0.5 * (e.K[0] + e.K[4]);
  p->kzz = e.K[8];
  p->ok = p->fz > 0.0 && p->kzz < 0.0 && p->krr > 0.0;
  return WHIRL_OK;
}

/* Golden-section maximum of Fz K_rr over [a, b] (tolerance 1e-8 m). */
static whirl_status best_product(const whirl_magnet_stack_spec *s, double a, double b, double *x,
                                 whirl_error *err) {
  const double g = 0.5 * (sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  work_point pc, pd;
  whirl_status st = at(s, c, &pc, err);
  if (!st) st = at(s, d, &pd, err);
  while (!st && b - a > 1e-8) {
    if (pc.fz * pc.krr > pd.fz * pd.krr) {
      b = d;
      d = c;
      pd = pc;
      c = b - g * (b - a);
      st = at(s, c, &pc, err);
    } else {
      a = c;
      c = d;
      pc = pd;
      d = a + g * (b - a);
      st = at(s, d, &pd, err);
    }
  }
  *x = 0.5 * (a + b);
  return st;
}

whirl_status whirl_magnet_work_areas(const whirl_magnet_stack_spec *spec, double lo, double hi, double step,
                                     double load, whirl_magnet_work_range *r, int max, int *n_ranges,
                                     whirl_error *err) {
  if (!spec || !n_ranges || (max > 0 && !r))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet work areas: NULL argument");
  *n_ranges = 0;
  if (!isfinite(lo) || !isfinite(hi) || !(hi > lo) || !(step > 0.0) || !isfinite(load) ||
      (hi - lo) / step > 1e6)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet work areas: need finite lo < hi, 0 < step with at most 1e6 steps, finite load");
  int n = 0, in = 0;
  long steps = (long)ceil((hi - lo) / step - 1e-9);
  double prev_x = lo, best_grid = NAN, best_val = -1.0, load_krr = -1.0;
  work_point p, prev = {0};
  whirl_status st = WHIRL_OK;
  whirl_magnet_work_range cur;
  for (long k = 0; k <= steps && !st; k++) {
    double x = k == steps ? hi : lo + k * step;
    if ((st = at(spec, x, &p, err))) break;
    if (k > 0 && p.ok != in) {
      /* bisect the limit between prev_x and x */
      double a = prev_x, b = x;
      work_point q;
      while (b - a > 1e-8 && !st) {
        double m = 0.5 * (a + b);
        if ((st = at(spec, m, &q, err))) break;
        if (q.ok == in) a = m;
        else b = m;
      }
      double lim = 0.5 * (a + b);
      if (!in) {
        memset(&cur, 0, sizeof cur);
        cur.lo = lim;
        cur.best_offset = NAN;
        best_grid = NAN;
        best_val = -1.0;
        load_krr = -1.0;
      } else {
        cur.hi = lim;
        if (n < max) r[n] = cur;
        n++;
      }
    } else if (k == 0 && p.ok) {
      memset(&cur, 0, sizeof cur);
      cur.lo = lo;
      cur.best_offset = NAN;
    }
    if (p.ok) {
      if (p.fz > cur.peak_fz) {
        cur.peak_fz = p.fz;
        cur.peak_offset = x;
      }
      if (load <= 0.0 && p.fz * p.krr > best_val) {
        best_val = p.fz * p.krr;
        best_grid = x;
        cur.best_offset = x;
      }
      if (load > 0.0 && k > 0 && in && (prev.fz - load) * (p.fz - load) <= 0.0 && prev.fz != p.fz) {
        double a = prev_x, b = x, fa = prev.fz - load;
        work_point q = p;
        while (b - a > 1e-9 && !st) {
          double m = 0.5 * (a + b);
          if ((st = at(spec, m, &q, err))) break;
          if ((q.fz - load > 0.0) == (fa > 0.0)) a = m;
          else b = m;
        }
        if (q.ok && q.krr > load_krr) {
          load_krr = q.krr;
          cur.best_offset = 0.5 * (a + b);
        }
      }
    }
    in = p.ok;
    prev = p;
    prev_x = x;
  }
  if (!st && in) {
    cur.hi = hi;
    if (n < max) r[n] = cur;
    n++;
  }
  /* refine the best points and evaluate them */
  for (int i = 0; i < n && i < max && !st; i++) {
    for (int e = 0; e < 2 && !st; e++) { /* the lift often peaks at a limit (same direction: K_zz = 0 there) */
      work_point q;
      double x = e ? r[i].hi : r[i].lo;
      st = at(spec, x, &q, err);
      if (!st && q.fz > r[i].peak_fz) {
        r[i].peak_fz = q.fz;
        r[i].peak_offset = x;
      }
    }
    if (st) break;
    if (load <= 0.0 && isfinite(r[i].best_offset)) {
      double a = fmax(r[i].lo, r[i].best_offset - step), b = fmin(r[i].hi, r[i].best_offset + step);
      st = best_product(spec, a, b, &r[i].best_offset, err);
    }
    if (!st && isfinite(r[i].best_offset)) {
      work_point q;
      st = at(spec, r[i].best_offset, &q, err);
      r[i].best_fz = q.fz;
      r[i].best_krr = q.krr;
      r[i].best_kzz = q.kzz;
    } else {
      r[i].best_fz = r[i].best_krr = r[i].best_kzz = NAN;
    }
  }
  (void)best_grid;
  *n_ranges = n;
  return st;
}
