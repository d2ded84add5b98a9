/* whirl: Campbell tracking pass over the stored shapes (campbell_impl.h),
 * event detection (crossings, veerings), critical speeds, selection.
 *
 * Assignment.  Between neighbouring speeds a, b the weight of pairing mode i
 * of a with mode j of b is the complex MAC (Allemang, "The modal assurance
 * criterion — twenty years of use and abuse", Sound and Vibration 37 (2003)
 * 14-21; complex form |a^H b|² / ((a^H a)(b^H b)), which is invariant to the
 * arbitrary complex scaling of eigenvectors), and the assignment maximises
 * the sum (Hungarian algorithm).  Frequencies play no part: sorting by
 * frequency would swap labels at every crossing.
 *
 * Degenerate clusters (equal λ, campbell_impl.h) have no preferred basis, so
 * MACs are summed over the cluster block before they are judged: a pair
 * (i, j) is judged by C = Σ MAC over cluster(i) x cluster(j), divided by the
 * smaller cluster size, and competitors inside the same cluster do not count.
 *
 * Ambiguity (the interval is bisected): for a pair involving a wanted mode,
 * C < mac_min, or another candidate (row or column, outside the clusters)
 * with MAC > C - mac_margin.  A pair with C < mac_break after refinement
 * ends its branch; the mode at b starts a new one.
 *
 * Events.  d(Ω) = f_p - f_q is sampled at the sweep points; a crossing is a
 * sign change of d between samples with |d| > tol (tol = 1e-9 of the largest
 * frequency, so the round-off difference of a degenerate pair never counts),
 * located by linear interpolation between the straddling samples and
 * polished by inserting the inverse-quadratic estimate of the zero (see
 * zp_polish_speed) until a sample lies within WHIRL_CAMPBELL_CONV_REL of the
 * frequency scale of zero.  Critical speeds are the same with the line n Ω / 2π in place
 * of f_q.  A veering is an interior local minimum of |d| (> tol) across whose
 * valley — from the nearest local maximum of |d| on the left to the one on
 * the right — the shapes exchange: mean MAC of each branch with the other
 * branch across the valley above the mean MAC with itself.  Its minimum is
 * located by the vertex of the parabola through d² at the three samples
 * around the minimum (exact for the 2 x 2 model of two linear branches with
 * constant coupling c, d² = (s (Ω - Ω0))² + (2c)², e.g. Leissa, "On a curve
 * veering aberration", ZAMP 25 (1974) 99-111), polished by inserting the
 * vertex until it sits on a sample and then shrinking the stencil. */
#include "solve/campbell_impl.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/units.h"

void campbell_tracks_free(campbell_tracks *t) {
  free(t->mode);
  free(t->ambiguous);
  memset(t, 0, sizeof *t);
}

/* ---- MAC ------------------------------------------------------------------ */

double campbell_mac(const campbell_sweep *sw, const campbell_pt *a, size_t i, const campbell_pt *b,
                    size_t j) {
  size_t n = sw->n_dof;
  const float *ar = a->re + i * n, *ai = a->im + i * n, *br = b->re + j * n, *bi = b->im + j * n;
  double sr = 0.0, si = 0.0;
  /* conj(a) b summed in double; the simd reduction order is fixed at compile
   * time, so serial and parallel runs give the same bits. */
#pragma omp simd reduction(+ : sr, si)
  for (size_t k = 0; k < n; k++) {
    double xr = ar[k], xi = ai[k], yr = br[k], yi = bi[k];
    sr += xr * yr + xi * yi;
    si += xr * yi - xi * yr;
  }
  double den = a->norm2[i] * b->norm2[j];
  return den > 0.0 ? (sr * sr + si * si) / den : 0.0;
}

whirl_status campbell_sweep_mac(campbell_sweep *sw, int n_threads) {
  if (sw->n < 2) return WHIRL_OK;
  size_t *todo = malloc((sw->n - 1) * sizeof *todo), nt = 0;
  if (!todo) return WHIRL_ENOMEM;
  for (size_t k = 0; k + 1 < sw->n; k++) {
    campbell_pt *a = sw->pt[k];
    const campbell_pt *b = sw->pt[k + 1];
    if (a->mac && a->mac_speed == b->speed) continue;
    free(a->mac);
    a->mac = malloc(campbell_nz(a->n * b->n) * sizeof *a->mac);
    if (!a->mac) {
      free(todo);
      return WHIRL_ENOMEM;
    }
    a->mac_nr = b->n;
    a->mac_speed = b->speed;
    todo[nt++] = k;
  }
  long n_todo = (long)nt;
#pragma omp parallel for schedule(dynamic, 1) num_threads(n_threads)
  for (long t = 0; t < n_todo; t++) {
    campbell_pt *a = sw->pt[todo[t]];
    const campbell_pt *b = sw->pt[todo[t] + 1];
    for (size_t i = 0; i < a->n; i++)
      for (size_t j = 0; j < b->n; j++) a->mac[i * b->n + j] = campbell_mac(sw, a, i, b, j);
  }
  free(todo);
  return WHIRL_OK;
}

/* ---- assignment ------------------------------------------------------------ */

whirl_status campbell_hungarian(size_t n, const double *w, long *row_to_col) {
  /* Minimum-cost form with cost -w, 1-based arrays (index 0 is the virtual
   * column of the augmenting-path search). */
  double *u = calloc(n + 1, sizeof *u), *v = calloc(n + 1, sizeof *v);
  double *minv = malloc((n + 1) * sizeof *minv);
  size_t *p = calloc(n + 1, sizeof *p), *way = calloc(n + 1, sizeof *way);
  unsigned char *used = malloc(n + 1);
  whirl_status s = WHIRL_ENOMEM;
  if (!u || !v || !minv || !p || !way || !used) goto done;
  for (size_t i = 1; i <= n; i++) {
    p[0] = i;
    size_t j0 = 0;
    for (size_t j = 0; j <= n; j++) {
      minv[j] = HUGE_VAL;
      used[j] = 0;
    }
    do {
      used[j0] = 1;
      size_t i0 = p[j0], j1 = 0;
      double delta = HUGE_VAL;
      for (size_t j = 1; j <= n; j++) {
        if (used[j]) continue;
        double cur = -w[(i0 - 1) * n + (j - 1)] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (size_t j = 0; j <= n; j++) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  for (size_t j = 1; j <= n; j++) row_to_col[p[j] - 1] = (long)(j - 1);
  s = WHIRL_OK;
done:
  free(u);
  free(v);
  free(minv);
  free(p);
  free(way);
  free(used);
  return s;
}

static size_t cluster_end(const campbell_pt *p, size_t i) {
  size_t e = (size_t)p->cluster[i];
  while (e < p->n && p->cluster[e] == p->cluster[i]) e++;
  return e;
}

/* MAC of the pair (i of a, j of b) judged over their degenerate clusters. */
static double cluster_mac(const campbell_pt *a, size_t i, const campbell_pt *b, size_t j) {
  size_t i0 = (size_t)a->cluster[i], i1 = cluster_end(a, i);
  size_t j0 = (size_t)b->cluster[j], j1 = cluster_end(b, j);
  double s = 0.0;
  for (size_t r = i0; r < i1; r++)
    for (size_t q = j0; q < j1; q++) s += a->mac[r * a->mac_nr + q];
  size_t m = (i1 - i0) < (j1 - j0) ? (i1 - i0) : (j1 - j0);
  s /= (double)m;
  return s < 1.0 ? s : 1.0;
}

/* Best MAC of a competitor of pair (i, j): other columns of row i outside
 * cluster(j), other rows of column j outside cluster(i). */
static double competitor_mac(const campbell_pt *a, size_t i, const campbell_pt *b, size_t j) {
  double best = 0.0;
  int cj = b->cluster[j], ci = a->cluster[i];
  for (size_t q = 0; q < b->n; q++)
    if (b->cluster[q] != cj && a->mac[i * a->mac_nr + q] > best) best = a->mac[i * a->mac_nr + q];
  for (size_t r = 0; r < a->n; r++)
    if (a->cluster[r] != ci && a->mac[r * a->mac_nr + j] > best) best = a->mac[r * a->mac_nr + j];
  return best;
}

static long new_branch(campbell_tracks *tr) {
  if (tr->n_br == tr->cap_br) {
    size_t cap = tr->cap_br ? 2 * tr->cap_br : 16;
    long *m = realloc(tr->mode, cap * tr->n_pts * sizeof *m);
    if (!m) return -1;
    tr->mode = m;
    tr->cap_br = cap;
  }
  long *row = tr->mode + tr->n_br * tr->n_pts;
  for (size_t k = 0; k < tr->n_pts; k++) row[k] = -1;
  return (long)tr->n_br++;
}

whirl_status campbell_track(const campbell_sweep *sw, const campbell_params *par,
                            campbell_tracks *tr) {
  memset(tr, 0, sizeof *tr);
  size_t np = sw->n, nmax = 1;
  tr->n_pts = np;
  for (size_t k = 0; k < np; k++)
    if (sw->pt[k]->n > nmax) nmax = sw->pt[k]->n;
  tr->ambiguous = calloc(np, 1);
  long *cur = malloc(nmax * sizeof *cur), *next = malloc(nmax * sizeof *next);
  long *r2c = malloc(nmax * sizeof *r2c);
  unsigned char *taken = malloc(nmax);
  double *w = malloc(nmax * nmax * sizeof *w);
  whirl_status s = WHIRL_ENOMEM;
  if (!tr->ambiguous || !cur || !next || !r2c || !taken || !w) goto done;
  for (size_t i = 0; i < sw->pt[0]->n; i++) {
    if ((cur[i] = new_branch(tr)) < 0) goto done;
    tr->mode[(size_t)cur[i] * np] = (long)i;
  }
  for (size_t k = 0; k + 1 < np; k++) {
    const campbell_pt *a = sw->pt[k], *b = sw->pt[k + 1];
    size_t na = a->n, nb = b->n, n = na > nb ? na : nb;
    for (size_t r = 0; r < n; r++)
      for (size_t q = 0; q < n; q++) w[r * n + q] = (r < na && q < nb) ? a->mac[r * a->mac_nr + q] : 0.0;
    if (n && (s = campbell_hungarian(n, w, r2c))) goto done;
    s = WHIRL_ENOMEM;
    int amb = 0;
    memset(taken, 0, nb);
    for (size_t j = 0; j < nb; j++) next[j] = -1;
    for (size_t i = 0; i < na; i++) {
      size_t j = (size_t)r2c[i];
      if (j >= nb) { /* no partner: the mode leaves the solved set */
        amb |= a->wanted[i];
        continue;
      }
      taken[j] = 1;
      double c = cluster_mac(a, i, b, j);
      if (c >= par->mac_break) next[j] = cur[i];
      if ((a->wanted[i] || b->wanted[j]) &&
          (c < par->mac_min || competitor_mac(a, i, b, j) > c - par->mac_margin))
        amb = 1;
    }
    for (size_t j = 0; j < nb; j++) {
      if (!taken[j]) amb |= b->wanted[j];
      if (next[j] < 0 && (next[j] = new_branch(tr)) < 0) goto done;
      tr->mode[(size_t)next[j] * np + k + 1] = (long)j;
    }
    tr->ambiguous[k] = (unsigned char)amb;
    tr->n_ambiguous += (size_t)amb;
    long *t = cur;
    cur = next;
    next = t;
  }
  s = WHIRL_OK;
done:
  free(cur);
  free(next);
  free(r2c);
  free(taken);
  free(w);
  if (s) campbell_tracks_free(tr);
  return s;
}

/* ---- sampled branches and zero crossings ---------------------------------- */

/* Frequencies and their error estimates of branch rows over the sweep:
 * F[b n + k], E[b n + k] [Hz], NAN where absent.  One allocation: E = F + nb n. */
static double *branch_freqs(const campbell_sweep *sw, const campbell_tracks *tr, const size_t *br,
                            size_t nb) {
  size_t n = sw->n;
  double *F = malloc(campbell_nz(2 * nb * n) * sizeof *F);
  if (!F) return NULL;
  double *E = F + nb * n;
  for (size_t b = 0; b < nb; b++)
    for (size_t k = 0; k < n; k++) {
      long m = tr->mode[br[b] * n + k];
      F[b * n + k] = m < 0 ? NAN : sw->pt[k]->mode[m].freq_hz;
      E[b * n + k] = m < 0 ? NAN : sw->pt[k]->err_hz[m];
    }
  return F;
}

static double freq_scale(const double *F, size_t len) {
  double s = 0.0;
  for (size_t i = 0; i < len; i++)
    if (fabs(F[i]) > s) s = fabs(F[i]);
  return s > 0.0 ? s : 1.0;
}

/* d_k = fa[k] - (fb ? fb[k] : order speed[k] / 2π) [Hz] sampled over the sweep. */
typedef struct zero_problem {
  const double *speed;   /* n samples [rad/s] */
  size_t n;
  const double *fa, *fb; /* branch frequencies [Hz], NAN absent; fb NULL: the line */
  const double *ea, *eb; /* their error estimates [Hz] (eb unused for the line) */
  double order;          /* excitation order of the line */
  double sig_floor;      /* |d| above max(this, error bound) counts for the sign [Hz] */
  double conv_floor;     /* a sample with |d| below max(this, error bound) ends polishing [Hz] */
} zero_problem;

/* Floors of the zero finder's tolerances [Hz], relative to the largest
 * frequency of F (len values). */
static void zero_floors(const double *F, size_t len, zero_problem *z) {
  double fs = freq_scale(F, len);
  z->sig_floor = WHIRL_CAMPBELL_ZERO_REL * fs;
  z->conv_floor = WHIRL_CAMPBELL_CONV_REL * fs;
}

/* What the samples resolve of d at k: the cluster factor times the summed
 * error estimates (campbell_impl.h) [Hz]. */
static double zp_err(const zero_problem *z, size_t k) {
  double e = z->ea[k] + (z->fb ? z->eb[k] : 0.0);
  return WHIRL_CAMPBELL_CLUSTER_FACTOR * (isnan(e) ? 0.0 : e);
}

static double zp_d(const zero_problem *z, size_t k) {
  return z->fa[k] - (z->fb ? z->fb[k] : z->order * z->speed[k] / (2.0 * WHIRL_PI));
}

/* A zero of d between samples j and j + 1 at speed `speed` (linear
 * interpolation); sign_before is the sign of d before it; `polished` when a
 * sample in the bracket has |d| <= tol_conv (nothing left to refine). */
typedef void (*zero_fn)(void *ctx, const zero_problem *z, size_t j, double speed, int sign_before,
                        int polished);

/* Zeros of d over runs where both are present (see the header comment). */
static void find_zeros(const zero_problem *z, zero_fn fn, void *ctx) {
  long last = -1;
  double d_last = 0.0;
  for (size_t k = 0; k < z->n; k++) {
    double d = zp_d(z, k);
    if (isnan(d)) {
      last = -1;
      continue;
    }
    if (fabs(d) <= fmax(z->sig_floor, zp_err(z, k))) continue;
    if (last >= 0 && (d > 0.0) != (d_last > 0.0)) {
      size_t j = (size_t)last;
      double dj = d_last, dj1 = d;
      int polished = 0;
      for (size_t i = (size_t)last + 1; i < k; i++) polished |= fabs(zp_d(z, i)) <= fmax(z->conv_floor, zp_err(z, i));
      for (; j < k; j++) { /* first straddling pair */
        dj = zp_d(z, j);
        dj1 = zp_d(z, j + 1);
        if (dj * dj1 <= 0.0 && dj != dj1) break;
      }
      double t = dj / (dj - dj1);
      fn(ctx, z, j, z->speed[j] + t * (z->speed[j + 1] - z->speed[j]), d_last > 0.0 ? 1 : -1, polished);
    }
    last = (long)k;
    d_last = d;
  }
}

/* Next polishing speed in (speed[j], speed[j+1]): inverse quadratic
 * interpolation through the straddling pair and the nearer outer neighbour
 * (as in Brent's method, "Algorithms for minimization without derivatives",
 * 1973, ch. 4), which converges superlinearly where regula falsi would creep
 * in from one side; the linear estimate when that fails or leaves the bracket. */
static double zp_polish_speed(const zero_problem *z, size_t j, double linear) {
  double x0 = z->speed[j], x1 = z->speed[j + 1], d0 = zp_d(z, j), d1 = zp_d(z, j + 1);
  long c = -1;
  if (j > 0 && !isnan(zp_d(z, j - 1))) c = (long)j - 1;
  if (j + 2 < z->n && !isnan(zp_d(z, j + 2)) &&
      (c < 0 || z->speed[j + 2] - x1 < x0 - z->speed[(size_t)c]))
    c = (long)j + 2;
  if (c < 0) return linear;
  double x2 = z->speed[c], d2 = zp_d(z, (size_t)c);
  if (d0 == d1 || d0 == d2 || d1 == d2) return linear;
  double x = x0 * d1 * d2 / ((d0 - d1) * (d0 - d2)) + x1 * d0 * d2 / ((d1 - d0) * (d1 - d2)) +
             x2 * d0 * d1 / ((d2 - d0) * (d2 - d1));
  return (x > x0 && x < x1) ? x : linear;
}

/* ---- veerings ----------------------------------------------------------------- */

typedef struct veer_found {
  size_t a, b;           /* positions in the branch list (a lower at the minimum) */
  size_t k;              /* sample of the minimum */
  double speed, gap, freq, lo, hi, self, cross;
  int converged;         /* the parabola vertex is at the sample */
  double stencil;        /* half-width of the 3-sample stencil [rad/s] */
  double half_width;     /* least |Ω - Ω0| where the gap is twice the minimum [rad/s] */
} veer_found;

typedef void (*veer_fn)(void *ctx, const veer_found *v);

static double pair_mac(const campbell_sweep *sw, const campbell_tracks *tr, size_t p, size_t k,
                       size_t q, size_t l) {
  size_t n = sw->n;
  return campbell_mac(sw, sw->pt[k], (size_t)tr->mode[p * n + k], sw->pt[l],
                      (size_t)tr->mode[q * n + l]);
}

static void find_veerings(const campbell_sweep *sw, const campbell_tracks *tr, const size_t *br,
                          size_t nb, const double *F, double floor_hz, veer_fn fn, void *ctx) {
  const double *E = F + nb * sw->n;
  size_t n = sw->n;
  for (size_t a = 0; a < nb; a++)
    for (size_t b = a + 1; b < nb; b++) {
      const double *fa = F + a * n, *fb = F + b * n;
#define GAP(i) fabs(fa[i] - fb[i])
#define RES(i) (WHIRL_CAMPBELL_CLUSTER_FACTOR * (E[a * n + (i)] + E[b * n + (i)]))
      for (size_t k = 1; k + 1 < n; k++) {
        if (isnan(fa[k - 1] - fb[k - 1]) || isnan(fa[k] - fb[k]) || isnan(fa[k + 1] - fb[k + 1]))
          continue;
        double g = GAP(k);
        if (!(GAP(k - 1) > g && g <= GAP(k + 1)) || g <= fmax(floor_hz, RES(k))) continue;
        /* The valley: outwards while the gap grows or stays within the
         * samples' error (a bump below it is noise, not the valley's edge);
         * reported once, from its lowest sample. */
        size_t L = k, R = k;
        while (L > 0 && !isnan(fa[L - 1] - fb[L - 1]) && GAP(L - 1) > GAP(L) - fmax(RES(L - 1), RES(L))) L--;
        while (R + 1 < n && !isnan(fa[R + 1] - fb[R + 1]) && GAP(R + 1) > GAP(R) - fmax(RES(R + 1), RES(R))) R++;
        size_t kmin = L;
        for (size_t i = L + 1; i <= R; i++)
          if (GAP(i) < GAP(kmin)) kmin = i;
        if (kmin != k) continue;
        size_t p = br[a], q = br[b];
        double self = 0.5 * (pair_mac(sw, tr, p, L, p, R) + pair_mac(sw, tr, q, L, q, R));
        double cross = 0.5 * (pair_mac(sw, tr, p, L, q, R) + pair_mac(sw, tr, q, L, p, R));
        if (!(cross > self)) continue;
        /* Parabola through d² at k-1, k, k+1 (abscissae relative to Ω_k). */
        double x0 = sw->pt[k - 1]->speed - sw->pt[k]->speed, x2 = sw->pt[k + 1]->speed - sw->pt[k]->speed;
        double y0 = GAP(k - 1) * GAP(k - 1), y1 = g * g, y2 = GAP(k + 1) * GAP(k + 1);
        double d01 = (y1 - y0) / (0.0 - x0), d12 = (y2 - y1) / x2;
        double qa = (d12 - d01) / (x2 - x0), qb = d01 - qa * x0;
        veer_found v = {.a = fa[k] <= fb[k] ? a : b, .b = fa[k] <= fb[k] ? b : a, .k = k,
                        .speed = sw->pt[k]->speed, .gap = g, .self = self, .cross = cross,
                        .converged = 1};
        double xs = qa > 0.0 ? -qb / (2.0 * qa) : 0.0, ys = y1 - qa * xs * xs;
        if (qa > 0.0 && xs > x0 && xs < x2 && ys > 0.0) {
          v.speed = sw->pt[k]->speed + xs;
          v.gap = sqrt(ys);
          v.converged = fabs(xs) <= WHIRL_CAMPBELL_POLISH_REL * (x2 - x0);
        }
        /* interpolated mean frequency at the vertex */
        size_t j = xs < 0.0 ? k - 1 : k;
        double t = (v.speed - sw->pt[j]->speed) / (sw->pt[j + 1]->speed - sw->pt[j]->speed);
        v.freq = 0.5 * ((1 - t) * (fa[j] + fb[j]) + t * (fa[j + 1] + fb[j + 1]));
        /* Region where the gap is below twice its minimum, from the samples
         * (interpolated where the gap passes 2 g0; the valley's edge
         * otherwise).  Its half-width sizes the polishing stencil. */
        double twice = 2.0 * v.gap;
        v.lo = sw->pt[L]->speed;
        v.hi = sw->pt[R]->speed;
        for (size_t i = k; i > L; i--)
          if (GAP(i - 1) >= twice) {
            double u = (twice - GAP(i)) / (GAP(i - 1) - GAP(i));
            v.lo = sw->pt[i]->speed - u * (sw->pt[i]->speed - sw->pt[i - 1]->speed);
            break;
          }
        for (size_t i = k; i < R; i++)
          if (GAP(i + 1) >= twice) {
            double u = (twice - GAP(i)) / (GAP(i + 1) - GAP(i));
            v.hi = sw->pt[i]->speed + u * (sw->pt[i + 1]->speed - sw->pt[i]->speed);
            break;
          }
        v.half_width = fmax(fmin(v.speed - v.lo, v.hi - v.speed), 0.0);
        v.stencil = fmax(-x0, x2);
        fn(ctx, &v);
      }
#undef GAP
#undef RES
    }
}

/* ---- suggestions for the next round ------------------------------------------- */

typedef struct suggest_ctx {
  const campbell_sweep *sw;
  const campbell_tracks *tr;
  const campbell_params *par;
  const size_t *br;      /* branch rows */
  size_t p, q;           /* current pair (rows) or branch (p) */
  double *speed;
  unsigned char *kind;
  size_t n, cap;
  int failed;
} suggest_ctx;

static void push(suggest_ctx *c, double speed, unsigned char kind) {
  if (c->n == c->cap) {
    size_t cap = c->cap ? 2 * c->cap : 64;
    double *s = realloc(c->speed, cap * sizeof *s);
    if (!s) {
      c->failed = 1;
      return;
    }
    c->speed = s;
    unsigned char *k = realloc(c->kind, cap);
    if (!k) {
      c->failed = 1;
      return;
    }
    c->kind = k;
    c->cap = cap;
  }
  c->speed[c->n] = speed;
  c->kind[c->n++] = kind;
}

static int wanted_at(const campbell_sweep *sw, const campbell_tracks *tr, size_t row, size_t k) {
  long m = tr->mode[row * sw->n + k];
  return m >= 0 && sw->pt[k]->wanted[m];
}

/* Polishing is allowed in interval (j, j+1): not ambiguous, level left. */
static int may_polish(const suggest_ctx *c, size_t j) {
  const campbell_pt *l = c->sw->pt[j], *r = c->sw->pt[j + 1];
  int lvl = (l->polish > r->polish ? l->polish : r->polish) + 1;
  return !c->tr->ambiguous[j] && lvl <= c->par->polish_iter;
}

static void on_crossing_suggest(void *ctx, const zero_problem *z, size_t j, double speed,
                                int sign_before, int polished) {
  suggest_ctx *c = ctx;
  (void)sign_before;
  if (polished || !may_polish(c, j)) return;
  int pw = wanted_at(c->sw, c->tr, c->p, j) || wanted_at(c->sw, c->tr, c->p, j + 1);
  int qw = wanted_at(c->sw, c->tr, c->q, j) || wanted_at(c->sw, c->tr, c->q, j + 1);
  if (pw && qw) push(c, zp_polish_speed(z, j, speed), 2);
}

static void on_critical_suggest(void *ctx, const zero_problem *z, size_t j, double speed,
                                int sign_before, int polished) {
  suggest_ctx *c = ctx;
  (void)sign_before;
  if (polished || !may_polish(c, j)) return;
  const campbell_sweep *sw = c->sw;
  int ok = 0;
  for (size_t k = j; k <= j + 1; k++) {
    long m = c->tr->mode[c->p * sw->n + k];
    const whirl_mode *md = &sw->pt[k]->mode[m];
    if (sw->pt[k]->wanted[m] && md->type != WHIRL_MODE_RIGID &&
        (c->par->polish_whirl & (1u << md->whirl)))
      ok = 1;
  }
  if (ok) push(c, zp_polish_speed(z, j, speed), 2);
}

/* Veering minimum: the parabola vertex until it sits on a sample, then two
 * samples at ±WHIRL_CAMPBELL_STENCIL_REL half-widths around it, so the fit
 * is made on a stencil small against the veering (campbell_impl.h). */
static void on_veering_suggest(void *ctx, const veer_found *v) {
  suggest_ctx *c = ctx;
  if (!may_polish(c, v->k - 1) || !may_polish(c, v->k)) return;
  if (!wanted_at(c->sw, c->tr, c->br[v->a], v->k) || !wanted_at(c->sw, c->tr, c->br[v->b], v->k)) return;
  double delta = WHIRL_CAMPBELL_STENCIL_REL * v->half_width;
  if (!v->converged) {
    push(c, v->speed, 2);
  } else if (v->half_width > 0.0 && v->stencil > 2.0 * delta) {
    push(c, v->speed - delta, 2);
    push(c, v->speed + delta, 2);
  }
}

typedef struct speed_kind {
  double speed;
  unsigned char kind;
} speed_kind;

static int cmp_speed_kind(const void *x, const void *y) {
  const speed_kind *a = x, *b = y;
  if (a->speed != b->speed) return a->speed < b->speed ? -1 : 1;
  return (a->kind > b->kind) - (a->kind < b->kind);
}

whirl_status campbell_suggest(const campbell_sweep *sw, const campbell_tracks *tr,
                              const campbell_params *par, double **speeds, unsigned char **kind,
                              size_t *n_out) {
  *speeds = NULL;
  *kind = NULL;
  *n_out = 0;
  size_t n = sw->n, nb = tr->n_br;
  suggest_ctx c = {.sw = sw, .tr = tr, .par = par};
  size_t *br = malloc(campbell_nz(nb) * sizeof *br);
  double *sp = malloc(n * sizeof *sp), *F = NULL;
  speed_kind *sk = NULL;
  whirl_status s = WHIRL_ENOMEM;
  if (!br || !sp) goto done;
  for (size_t b = 0; b < nb; b++) br[b] = b;
  c.br = br;
  for (size_t k = 0; k < n; k++) sp[k] = sw->pt[k]->speed;
  /* Bisection of ambiguous intervals. */
  for (size_t k = 0; k + 1 < n; k++) {
    const campbell_pt *l = sw->pt[k], *r = sw->pt[k + 1];
    int depth = (l->depth > r->depth ? l->depth : r->depth) + 1;
    if (tr->ambiguous[k] && depth <= par->refine_depth) push(&c, 0.5 * (l->speed + r->speed), 1);
  }
  /* Polishing. */
  if (par->polish_iter > 0 && n >= 2) {
    if (!(F = branch_freqs(sw, tr, br, nb))) goto done;
    zero_problem z = {.speed = sp, .n = n};
    zero_floors(F, nb * n, &z);
    const double *E = F + nb * n;
    for (c.p = 0; c.p < nb; c.p++) {
      z.fa = F + c.p * n;
      z.ea = E + c.p * n;
      z.order = 0.0;
      for (c.q = c.p + 1; c.q < nb; c.q++) {
        z.fb = F + c.q * n;
        z.eb = E + c.q * n;
        find_zeros(&z, on_crossing_suggest, &c);
      }
      z.fb = NULL;
      for (size_t o = 0; o < par->n_orders; o++) {
        z.order = par->orders[o];
        find_zeros(&z, on_critical_suggest, &c);
      }
    }
    find_veerings(sw, tr, br, nb, F, z.sig_floor, on_veering_suggest, &c);
  }
  if (c.failed) goto done;
  /* Sorted, without speeds (nearly) already solved or suggested twice; a
   * bisection wins over a polishing speed at the same place. */
  sk = malloc(campbell_nz(c.n) * sizeof *sk);
  if (!sk) goto done;
  for (size_t i = 0; i < c.n; i++) sk[i] = (speed_kind){c.speed[i], c.kind[i]};
  qsort(sk, c.n, sizeof *sk, cmp_speed_kind);
  size_t m = 0;
  for (size_t i = 0; i < c.n; i++) {
    double x = sk[i].speed;
    size_t lo = 0, hi = n; /* first sample >= x */
    while (lo < hi) {
      size_t mid = (lo + hi) / 2;
      if (sp[mid] < x) lo = mid + 1;
      else hi = mid;
    }
    if (lo == 0 || lo >= n) continue; /* outside the range (cannot happen) */
    double h = sp[lo] - sp[lo - 1], eps = WHIRL_CAMPBELL_POLISH_REL * h;
    if (x - sp[lo - 1] <= eps || sp[lo] - x <= eps) continue;
    if (m > 0 && x - sk[m - 1].speed <= eps) continue;
    sk[m++] = sk[i];
  }
  if (m) {
    *speeds = malloc(m * sizeof **speeds);
    *kind = malloc(m);
    if (!*speeds || !*kind) {
      free(*speeds);
      free(*kind);
      *speeds = NULL;
      *kind = NULL;
      goto done;
    }
    for (size_t i = 0; i < m; i++) {
      (*speeds)[i] = sk[i].speed;
      (*kind)[i] = sk[i].kind;
    }
  }
  *n_out = m;
  s = WHIRL_OK;
done:
  free(br);
  free(sp);
  free(F);
  free(sk);
  free(c.speed);
  free(c.kind);
  return s;
}

/* ---- result ---------------------------------------------------------------------- */

typedef struct br_key {
  double f0;
  size_t first, row;
} br_key;

static int cmp_br(const void *x, const void *y) {
  const br_key *a = x, *b = y;
  if (a->f0 != b->f0) return a->f0 < b->f0 ? -1 : 1;
  if (a->first != b->first) return a->first < b->first ? -1 : 1;
  return (a->row > b->row) - (a->row < b->row);
}

typedef struct event_ctx {
  const double *F;
  const double *sp;
  size_t n;
  size_t a, b;           /* output positions of the current pair */
  whirl_campbell *c;
  size_t cap_x, cap_v;
  int failed;
} event_ctx;

static void on_crossing_result(void *ctx, const zero_problem *z, size_t j, double speed,
                               int sign_before, int polished) {
  event_ctx *e = ctx;
  (void)z;
  (void)polished;
  whirl_campbell *c = e->c;
  if (c->n_crossings == e->cap_x) {
    size_t cap = e->cap_x ? 2 * e->cap_x : 8;
    whirl_campbell_crossing *x = realloc(c->crossing, cap * sizeof *x);
    if (!x) {
      e->failed = 1;
      return;
    }
    c->crossing = x;
    e->cap_x = cap;
  }
  const double *fa = e->F + e->a * e->n;
  double t = (speed - e->sp[j]) / (e->sp[j + 1] - e->sp[j]);
  whirl_campbell_crossing *x = &c->crossing[c->n_crossings++];
  x->mode[0] = sign_before < 0 ? e->a : e->b; /* d = f_a - f_b < 0: a was lower */
  x->mode[1] = sign_before < 0 ? e->b : e->a;
  x->speed = speed;
  x->freq_hz = (1 - t) * fa[j] + t * fa[j + 1];
}

static void on_veering_result(void *ctx, const veer_found *v) {
  event_ctx *e = ctx;
  whirl_campbell *c = e->c;
  if (c->n_veerings == e->cap_v) {
    size_t cap = e->cap_v ? 2 * e->cap_v : 8;
    whirl_campbell_veering *x = realloc(c->veering, cap * sizeof *x);
    if (!x) {
      e->failed = 1;
      return;
    }
    c->veering = x;
    e->cap_v = cap;
  }
  whirl_campbell_veering *x = &c->veering[c->n_veerings++];
  x->mode[0] = v->a;
  x->mode[1] = v->b;
  x->speed = v->speed;
  x->gap_hz = v->gap;
  x->freq_hz = v->freq;
  x->speed_lo = v->lo;
  x->speed_hi = v->hi;
  x->mac_self = v->self;
  x->mac_cross = v->cross;
}

/* Events sort by speed, then by their mode pair. */
static int cmp_event(double sa, const size_t ma[2], double sb, const size_t mb[2]) {
  if (sa != sb) return sa < sb ? -1 : 1;
  if (ma[0] != mb[0]) return ma[0] < mb[0] ? -1 : 1;
  return (ma[1] > mb[1]) - (ma[1] < mb[1]);
}

static int cmp_crossing(const void *x, const void *y) {
  const whirl_campbell_crossing *a = x, *b = y;
  return cmp_event(a->speed, a->mode, b->speed, b->mode);
}

static int cmp_veering(const void *x, const void *y) {
  const whirl_campbell_veering *a = x, *b = y;
  return cmp_event(a->speed, a->mode, b->speed, b->mode);
}

whirl_status campbell_result(const campbell_sweep *sw, const campbell_tracks *tr,
                             const campbell_params *par, whirl_campbell *c) {
  (void)par;
  size_t n = sw->n, nb = 0;
  br_key *key = malloc(campbell_nz(tr->n_br) * sizeof *key);
  size_t *br = malloc(campbell_nz(tr->n_br) * sizeof *br);
  double *F = NULL, *sp = malloc(n * sizeof *sp);
  whirl_status s = WHIRL_ENOMEM;
  if (!key || !br || !sp) goto done;
  /* Output branches: wanted at one speed at least, by frequency at their first sample. */
  for (size_t b = 0; b < tr->n_br; b++) {
    int want = 0;
    size_t first = n;
    for (size_t k = 0; k < n; k++) {
      long m = tr->mode[b * n + k];
      if (m < 0) continue;
      if (first == n) first = k;
      want |= sw->pt[k]->wanted[m];
    }
    if (!want) continue;
    key[nb].first = first;
    key[nb].row = b;
    key[nb].f0 = sw->pt[first]->mode[tr->mode[b * n + first]].freq_hz;
    nb++;
  }
  qsort(key, nb, sizeof *key, cmp_br);
  for (size_t b = 0; b < nb; b++) br[b] = key[b].row;

  c->n_speeds = n;
  c->n_branches = nb;
  c->speed = malloc(n * sizeof *c->speed);
  c->inserted = malloc(n);
  c->point = malloc(campbell_nz(nb * n) * sizeof *c->point);
  if (!c->speed || !c->inserted || !c->point) goto done;
  for (size_t k = 0; k < n; k++) {
    sp[k] = c->speed[k] = sw->pt[k]->speed;
    c->inserted[k] = sw->pt[k]->inserted != 0;
  }
  for (size_t b = 0; b < nb; b++)
    for (size_t k = 0; k < n; k++) {
      whirl_campbell_point *pt = &c->point[b * n + k];
      long m = tr->mode[br[b] * n + k];
      if (m < 0) {
        *pt = (whirl_campbell_point){.freq_hz = NAN, .logdec = NAN, .zeta = NAN, .freq_err_hz = NAN,
                                     .whirl = WHIRL_WHIRL_NONE, .type = WHIRL_MODE_LATERAL};
        continue;
      }
      const whirl_mode *md = &sw->pt[k]->mode[m];
      *pt = (whirl_campbell_point){.freq_hz = md->freq_hz, .logdec = md->logdec, .zeta = md->zeta,
                                   .freq_err_hz = sw->pt[k]->err_hz[m], .whirl = md->whirl,
                                   .type = md->type};
    }
  if (!(F = branch_freqs(sw, tr, br, nb))) goto done;
  zero_problem z = {.speed = sp, .n = n};
  zero_floors(F, nb * n, &z);
  const double *E = F + nb * n;
  event_ctx e = {.F = F, .sp = sp, .n = n, .c = c};
  for (e.a = 0; e.a < nb; e.a++)
    for (e.b = e.a + 1; e.b < nb; e.b++) {
      z.fa = F + e.a * n;
      z.ea = E + e.a * n;
      z.fb = F + e.b * n;
      z.eb = E + e.b * n;
      find_zeros(&z, on_crossing_result, &e);
    }
  find_veerings(sw, tr, br, nb, F, z.sig_floor, on_veering_result, &e);
  if (e.failed) goto done;
  if (c->n_crossings) qsort(c->crossing, c->n_crossings, sizeof *c->crossing, cmp_crossing);
  if (c->n_veerings) qsort(c->veering, c->n_veerings, sizeof *c->veering, cmp_veering);
  s = WHIRL_OK;
done:
  free(key);
  free(br);
  free(F);
  free(sp);
  return s;
}

/* ---- public: free, selection, critical speeds ---------------------------------- */

void whirl_campbell_free(whirl_campbell *c) {
  if (!c) return;
  free(c->speed);
  free(c->inserted);
  free(c->point);
  free(c->veering);
  free(c->crossing);
  free(c);
}

void whirl_campbell_filter_default(whirl_campbell_filter *f) {
  f->type_mask = 0;
  f->fmin_hz = 0.0;
  f->fmax_hz = HUGE_VAL;
  f->logdec_max = HUGE_VAL;
}

whirl_mode_type whirl_campbell_branch_type(const whirl_campbell *c, size_t b) {
  size_t count[4] = {0, 0, 0, 0};
  for (size_t k = 0; k < c->n_speeds; k++) {
    const whirl_campbell_point *p = whirl_campbell_at(c, b, k);
    if (!isnan(p->freq_hz) && (unsigned)p->type < 4) count[p->type]++;
  }
  size_t best = 0;
  for (size_t t = 1; t < 4; t++)
    if (count[t] > count[best]) best = t;
  return (whirl_mode_type)best;
}

void whirl_campbell_select(const whirl_campbell *c, const whirl_campbell_filter *f,
                           unsigned char *keep) {
  unsigned mask = f->type_mask ? f->type_mask : ~(1u << WHIRL_MODE_RIGID);
  for (size_t b = 0; b < c->n_branches; b++) {
    keep[b] = 0;
    if (!(mask & (1u << whirl_campbell_branch_type(c, b)))) continue;
    for (size_t k = 0; k < c->n_speeds && !keep[b]; k++) {
      const whirl_campbell_point *p = whirl_campbell_at(c, b, k);
      keep[b] = !isnan(p->freq_hz) && p->freq_hz >= f->fmin_hz && p->freq_hz <= f->fmax_hz &&
                !(p->logdec > f->logdec_max);
    }
  }
}

typedef struct crit_ctx {
  const whirl_campbell *c;
  size_t b;
  double order, smin, smax;
  unsigned mask;
  whirl_campbell_critical *list;
  size_t n, cap;
  int failed;
} crit_ctx;

static void on_critical(void *ctx, const zero_problem *z, size_t j, double speed, int sign_before,
                        int polished) {
  crit_ctx *x = ctx;
  (void)z;
  (void)sign_before;
  (void)polished;
  const whirl_campbell *c = x->c;
  if (speed < x->smin || speed > x->smax) return;
  size_t near = speed - c->speed[j] <= c->speed[j + 1] - speed ? j : j + 1;
  const whirl_campbell_point *p = whirl_campbell_at(c, x->b, near);
  if (!(x->mask & (1u << p->whirl))) return;
  if (x->n == x->cap) {
    size_t cap = x->cap ? 2 * x->cap : 8;
    whirl_campbell_critical *l = realloc(x->list, cap * sizeof *l);
    if (!l) {
      x->failed = 1;
      return;
    }
    x->list = l;
    x->cap = cap;
  }
  x->list[x->n++] = (whirl_campbell_critical){.mode = x->b, .order = x->order, .speed = speed,
                                               .freq_hz = x->order * speed / (2.0 * WHIRL_PI),
                                               .whirl = p->whirl, .type = p->type};
}

static int cmp_critical(const void *x, const void *y) {
  const whirl_campbell_critical *a = x, *b = y;
  if (a->speed != b->speed) return a->speed < b->speed ? -1 : 1;
  if (a->order != b->order) return a->order < b->order ? -1 : 1;
  return (a->mode > b->mode) - (a->mode < b->mode);
}

whirl_status whirl_campbell_critical_speeds(const whirl_campbell *c, const double *orders,
                                            size_t n_orders, unsigned whirl_mask,
                                            const unsigned char *keep, double speed_min,
                                            double speed_max, whirl_campbell_critical **out,
                                            size_t *n_out, whirl_error *err) {
  whirl_error_clear(err);
  if (!c || !out || !n_out || (n_orders && !orders))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell: NULL argument");
  *out = NULL;
  *n_out = 0;
  static const double one_x = 1.0;
  if (n_orders == 0) {
    orders = &one_x;
    n_orders = 1;
  }
  for (size_t o = 0; o < n_orders; o++)
    if (!(orders[o] > 0.0) || !isfinite(orders[o]))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell: excitation orders must be positive");
  if (c->n_speeds < 2) return WHIRL_OK;
  if (speed_min == 0.0 && speed_max == 0.0) {
    speed_min = c->speed[0];
    speed_max = c->speed[c->n_speeds - 1];
  }
  size_t n = c->n_speeds;
  double *F = malloc(campbell_nz(2 * c->n_branches * n) * sizeof *F), *E = F + c->n_branches * n;
  if (!F) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "campbell: out of memory");
  for (size_t b = 0; b < c->n_branches; b++)
    for (size_t k = 0; k < n; k++) {
      F[b * n + k] = whirl_campbell_at(c, b, k)->freq_hz;
      E[b * n + k] = whirl_campbell_at(c, b, k)->freq_err_hz;
    }
  zero_problem z = {.speed = c->speed, .n = n};
  zero_floors(F, c->n_branches * n, &z);
  crit_ctx x = {.c = c, .smin = speed_min, .smax = speed_max, .mask = whirl_mask};
  for (x.b = 0; x.b < c->n_branches; x.b++) {
    if (keep && !keep[x.b]) continue;
    z.fa = F + x.b * n;
    z.ea = E + x.b * n;
    for (size_t o = 0; o < n_orders; o++) {
      x.order = z.order = orders[o];
      find_zeros(&z, on_critical, &x);
    }
  }
  free(F);
  if (x.failed) {
    free(x.list);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "campbell: out of memory");
  }
  if (x.n) qsort(x.list, x.n, sizeof *x.list, cmp_critical);
  /* a result built by hand (bearing_lo = bearing_hi = 0 from calloc) has no tables */
  int ranged = c->bearing_lo < c->bearing_hi;
  for (size_t i = 0; i < x.n; i++)
    x.list[i].outside_bearing_data = ranged && !(x.list[i].speed >= c->bearing_lo && x.list[i].speed <= c->bearing_hi);
  *out = x.list;
  *n_out = x.n;
  return WHIRL_OK;
}
