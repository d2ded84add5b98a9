/* whirl: tick selection and tick labels for the plot module.
 *
 * Linear axes take the smallest step m 10^k (m = 1, 2, 5) that gives at most
 * the allowed number of ticks: the classic "nice numbers" choice (Heckbert,
 * "Nice numbers for graph labels", Graphics Gems I, 1990), with the count
 * limit coming from the axis length.  Log axes tick at powers of ten when
 * the range spans a decade, else at 1-2-5 multiples or linear steps. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "post/plot_impl.h"

#define TICK_EPS 1e-9 /* relative slack when testing "is a multiple of the step" */

static int clamp_int(int v, int lo, int hi) { return v < lo ? lo : v > hi ? hi : v; }

/* m 10^k computed so that decimal steps such as 0.2 are the nearest doubles. */
static double step_value(double m, int k) { return k >= 0 ? m * pow(10.0, k) : m / pow(10.0, -k); }

/* Tick i0 + i of a step m 10^k, again via exact integers where possible. */
static double tick_value(double idx, double m, int k) {
  return k >= 0 ? idx * m * pow(10.0, k) : idx * m / pow(10.0, -k);
}

static int two_ticks(double lo, double hi, plot_ticks *t) {
  t->lo = lo;
  t->hi = hi;
  t->n = 2;
  t->v[0] = lo;
  t->v[1] = hi;
  t->step = hi - lo;
  return 2;
}

int plot_ticks_linear(double lo, double hi, int max_ticks, int snap, double fixed_step,
                      plot_ticks *t) {
  memset(t, 0, sizeof *t);
  t->lo = lo;
  t->hi = hi;
  if (!(isfinite(lo) && isfinite(hi) && lo < hi)) return 0;
  double span = hi - lo;
  /* Beyond ~1e9 ticks' worth of offset the step is below double resolution
   * at these values (or the span overflowed): label only the ends. */
  if (!isfinite(span) || fmax(fabs(lo), fabs(hi)) / span > 1e9) return two_ticks(lo, hi, t);
  max_ticks = clamp_int(max_ticks, 2, PLOT_TICKS_MAX);

  if (fixed_step > 0 && isfinite(fixed_step) && span / fixed_step <= PLOT_TICKS_MAX - 2) {
    double i0 = snap ? floor(lo / fixed_step + TICK_EPS) : ceil(lo / fixed_step - TICK_EPS);
    double i1 = snap ? ceil(hi / fixed_step - TICK_EPS) : floor(hi / fixed_step + TICK_EPS);
    if (i1 - i0 >= 1) {
      t->n = (int)(i1 - i0) + 1;
      for (int i = 0; i < t->n; i++) t->v[i] = (i0 + i) * fixed_step;
      t->step = fixed_step;
      if (snap) {
        t->lo = t->v[0];
        t->hi = t->v[t->n - 1];
      }
      return t->n;
    }
    /* A step longer than the range: fall through to automatic ticks. */
  }

  static const double mult[3] = {1.0, 2.0, 5.0};
  int k = (int)floor(log10(span / max_ticks)) - 1;
  double best_i0 = 0, best_m = 1;
  int best_k = 0, best_n = 0, have = 0;
  for (int kk = k; kk <= k + 3 && !have; kk++) {
    for (int j = 0; j < 3; j++) {
      double s = step_value(mult[j], kk);
      double i0 = snap ? floor(lo / s + TICK_EPS) : ceil(lo / s - TICK_EPS);
      double i1 = snap ? ceil(hi / s - TICK_EPS) : floor(hi / s + TICK_EPS);
      double n = i1 - i0 + 1;
      if (n > PLOT_TICKS_MAX) continue;
      if (n <= max_ticks) {
        /* Inside fixed limits a coarse step may leave a single tick; keep
         * the previous (finer) candidate then, if there was one. */
        if (n < 2 && best_n >= 2) {
          have = 1;
          break;
        }
        best_i0 = i0;
        best_m = mult[j];
        best_k = kk;
        best_n = (int)n;
        have = 1;
        break;
      }
      best_i0 = i0;
      best_m = mult[j];
      best_k = kk;
      best_n = (int)n;
    }
  }
  if (best_n < 2 && snap) best_n = 2; /* cannot happen for lo < hi; kept for safety */
  if (best_n < 1) return two_ticks(lo, hi, t);
  t->n = best_n;
  for (int i = 0; i < t->n; i++) t->v[i] = tick_value(best_i0 + i, best_m, best_k);
  t->step = step_value(best_m, best_k);
  if (snap) {
    t->lo = t->v[0];
    t->hi = t->v[t->n - 1];
  }
  return t->n;
}

static double pow10i(int d) { return pow(10.0, d); }

int plot_ticks_log(double lo, double hi, int max_ticks, int snap, plot_ticks *t) {
  memset(t, 0, sizeof *t);
  t->lo = lo;
  t->hi = hi;
  t->log = 1;
  if (!(isfinite(lo) && isfinite(hi) && lo > 0 && lo < hi)) return 0;
  max_ticks = clamp_int(max_ticks, 2, PLOT_TICKS_MAX);
  double L = log10(lo), H = log10(hi);

  if (H - L < 1 - TICK_EPS) {
    /* Less than a decade: linear ticks read best. */
    plot_ticks lin;
    plot_ticks_linear(lo, hi, max_ticks, snap, 0, &lin);
    if (snap && !(lin.lo > 0)) plot_ticks_linear(lo, hi, max_ticks, 0, 0, &lin);
    *t = lin;
    t->log = 1;
    return t->n;
  }
  if (snap) {
    L = floor(L + TICK_EPS);
    H = ceil(H - TICK_EPS);
    t->lo = pow10i((int)L);
    t->hi = pow10i((int)H);
  }
  double d0 = ceil(L - TICK_EPS), d1 = floor(H + TICK_EPS);
  static const int kstep[] = {1, 2, 3, 5, 10, 20, 25, 50, 100};
  int k = 100;
  for (size_t j = 0; j < sizeof kstep / sizeof kstep[0]; j++) {
    double n = floor(d1 / kstep[j]) - ceil(d0 / kstep[j]) + 1;
    if (n <= max_ticks) {
      k = kstep[j];
      break;
    }
  }
  int n_dec = (int)(floor(d1 / k) - ceil(d0 / k) + 1);
  double lo_t = t->lo * (1 - TICK_EPS), hi_t = t->hi * (1 + TICK_EPS);
  if (n_dec >= 3 || k > 1) {
    t->decade = 1;
    t->step = k;
    for (double d = ceil(d0 / k) * k; d <= d1 && t->n < PLOT_TICKS_MAX; d += k)
      t->v[t->n++] = pow10i((int)d);
    if (k == 1 && d1 - d0 <= 12) {
      for (double d = d0 - 1; d <= d1; d++)
        for (int m = 2; m <= 9 && t->n_minor < PLOT_MINOR_MAX; m++) {
          double v = m * pow10i((int)d);
          if (v >= lo_t && v <= hi_t) t->minor[t->n_minor++] = v;
        }
    }
    return t->n;
  }
  /* One or two decades: 1-2-5 multiples, the rest minor. */
  t->step = 0;
  for (double d = d0 - 1; d <= d1; d++)
    for (int m = 1; m <= 9; m++) {
      double v = m * pow10i((int)d);
      if (v < lo_t || v > hi_t) continue;
      if ((m == 1 || m == 2 || m == 5) && t->n < PLOT_TICKS_MAX)
        t->v[t->n++] = v;
      else if (t->n_minor < PLOT_MINOR_MAX)
        t->minor[t->n_minor++] = v;
    }
  if (t->n > max_ticks) { /* too many for the axis: keep 1 and 5 only... */
    int w = 0;
    for (int i = 0; i < t->n; i++) {
      double m = t->v[i] / pow10i((int)floor(log10(t->v[i]) + TICK_EPS));
      if (fabs(m - 2) > 1e-6) t->v[w++] = t->v[i];
    }
    t->n = w;
  }
  return t->n;
}

/* ---- labels ---- */

static const char *const SUPER[10] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                      "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
#define UMINUS "\u2212"       /* typographic minus */
#define SUPER_MINUS "\u207b"  /* superscript minus */

/* Copy src to buf replacing '-' by U+2212 and "e-05" by "e−5". */
static void typeset(const char *src, char *buf, size_t size) {
  size_t o = 0;
  for (const char *p = src; *p && o + 4 < size; p++) {
    if (*p == '-') {
      memcpy(buf + o, UMINUS, 3);
      o += 3;
    } else if (*p == '+' && p > src && p[-1] == 'e') {
      continue;
    } else if (*p == '0' && p > src &&
               (p[-1] == 'e' || ((p[-1] == '-' || p[-1] == '+') && p > src + 1 && p[-2] == 'e')) &&
               p[1] >= '0' && p[1] <= '9') {
      continue; /* leading zero of an exponent */
    } else {
      buf[o++] = *p;
    }
  }
  buf[o] = '\0';
}

/* Decimals that show every multiple of step exactly (0.25 -> 2, 90 -> 0).
 * The test is relative to the scaled step and needs a whole number >= 1:
 * an absolute slack let any step below 1e-6 pass at d = 0, and a 2e-14
 * step (a bifurcation diagram of a 1e-7 m quantity) printed every tick
 * as "0" (seen on seed 002). */
static int step_decimals(double step) {
  for (int d = 0; d <= 12; d++) {
    double s = step * pow(10.0, d), r = nearbyint(s);
    if (r >= 1.0 && fabs(s - r) <= 1e-6 * s) return d;
  }
  return 12;
}

static void strip_zeros(char *s) {
  char *dot = strchr(s, '.');
  if (!dot) return;
  char *e = strchr(s, 'e');
  char tail[32] = "";
  if (e) {
    snprintf(tail, sizeof tail, "%s", e);
    *e = '\0';
  }
  size_t n = strlen(s);
  while (n > 0 && s[n - 1] == '0') s[--n] = '\0';
  if (n > 0 && s[n - 1] == '.') s[--n] = '\0';
  strcat(s, tail);
}

void plot_tick_label(const plot_ticks *t, int i, char *buf, size_t size) {
  char raw[64];
  if (!buf || size == 0) return;
  buf[0] = '\0';
  if (!t || i < 0 || i >= t->n) return;
  double v = t->v[i];
  if (t->log && t->decade) {
    int d = (int)lrint(log10(v));
    int plain = 1;
    for (int j = 0; j < t->n; j++) {
      double e = log10(t->v[j]);
      if (e < -2.5 || e > 4.5) plain = 0;
    }
    if (!plain) {
      size_t o = (size_t)snprintf(buf, size, "10");
      char digits[16];
      snprintf(digits, sizeof digits, "%d", d < 0 ? -d : d);
      if (d < 0 && o + 4 < size) {
        memcpy(buf + o, SUPER_MINUS, 3);
        o += 3;
      }
      for (const char *p = digits; *p && o + 4 < size; p++) {
        const char *sup = SUPER[*p - '0'];
        size_t l = strlen(sup);
        memcpy(buf + o, sup, l);
        o += l;
      }
      buf[o] = '\0';
      return;
    }
    snprintf(raw, sizeof raw, "%.*f", d < 0 ? -d : 0, v);
    typeset(raw, buf, size);
    return;
  }
  double step = t->step;
  if (!(step > 0) || t->log) {
    /* 1-2-5 ticks on a log axis, or the two-end fallback: shortest %g. */
    snprintf(raw, sizeof raw, "%.6g", v);
    strip_zeros(raw);
    typeset(raw, buf, size);
    return;
  }
  if (fabs(v) < 1e-9 * step) {
    snprintf(buf, size, "0");
    return;
  }
  /* Scientific form when plain numbers would get long: six digits before the
   * point or more than three after it. */
  double amax = fmax(fabs(t->v[0]), fabs(t->v[t->n - 1]));
  int dec = step_decimals(step);
  if (amax >= 1e5 || dec > 3) {
    int e = (int)floor(log10(fabs(v)) + 1e-9);
    int es = (int)floor(log10(step) + 1e-9);
    int md = e - es;
    if (md < 0) md = 0;
    if (md > 12) md = 12;
    double mant = v / pow(10.0, e);
    snprintf(raw, sizeof raw, "%.*fe%d", md, mant, e);
    strip_zeros(raw);
  } else {
    snprintf(raw, sizeof raw, "%.*f", dec, v);
  }
  typeset(raw, buf, size);
}

void plot_pad_range(double *lo, double *hi, int log) {
  double a = *lo, b = *hi;
  if (!(a <= b) || !isfinite(a) || !isfinite(b) || (log && !(a > 0))) {
    *lo = log ? 1.0 : 0.0;
    *hi = log ? 10.0 : 1.0;
    return;
  }
  if (log) {
    if (b <= a * (1 + 1e-12)) {
      a /= 2;
      b *= 2;
    }
  } else if (b - a <= 1e-12 * fmax(fabs(a), fabs(b))) {
    double v = 0.5 * (a + b);
    double d = v == 0 ? 1.0 : 0.1 * fabs(v);
    a = v - d;
    b = v + d;
  }
  *lo = a;
  *hi = b;
}
