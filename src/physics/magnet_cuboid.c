/* whirl: cuboid magnets and the "square" ring model (closed form).
 *
 * Source: G. Akoun and J.-P. Yonnet, "3D analytical calculation of the
 * forces exerted between two cuboidal magnets", IEEE Trans. Magn. 20(5)
 * (1984) 1962-1964.  For two parallel rectangles, face 1 = [-a, a] x [-b, b]
 * at z1 and face 2 = [dx - A, dx + A] x [dy - B, dy + B] at z2, with corner
 * differences u = x2 - x1, v = y2 - y1, w = z2 - z1 and r = |(u, v, w)|,
 *
 *     ∫∫∫∫ (u, v, w) / r³ dx1 dy1 dx2 dy2 = Σ (-1)^(i+j+k+l) φ(u_ij, v_kl, w)
 *
 * over the 16 corner pairs (i, k: corner of face 1, j, l: of face 2; index
 * 0 = upper edge), with ∂²/∂u² ∂²/∂v² φ = (u, v, w) / r³:
 *
 *     φx = ½(v² - w²) ln(r - u) + u v ln(r - v) + v w atan(u v / (r w)) + ½ r u
 *     φy = ½(u² - w²) ln(r - v) + u v ln(r - u) + u w atan(u v / (r w)) + ½ r v
 *     φz = -u w ln(r - u) - v w ln(r - v) + u v atan(u v / (r w)) - r w.
 *
 * A cuboid pair is the sum over its four face pairs with charge signs (the
 * 64-term sum of the paper).  Stiffness: ∂f_i/∂d_j = Σ ± D_ij with the
 * corner derivatives D_ij = ∂φ_i/∂u_j, simplified by dropping terms that
 * cancel in the alternating sums (terms without u, or linear in v with no
 * other v dependence, and the same with u, v exchanged):
 *
 *     Dxx = v ln(r - v) + r          Dxy = v ln(r - u) + u ln(r - v) + w atan(.)
 *     Dyy = u ln(r - u) + r          Dxz = -w ln(r - u) + v atan(.)
 *     Dzz = -u ln(r - u) - v ln(r - v) - 2 r      Dyz = -w ln(r - v) + u atan(.)
 *
 * (checked against differentiated φ in tests/unit/test_magnet_cuboid.c;
 * Dxx + Dyy + Dzz = 0 corner by corner, Earnshaw).  The same D give the force
 * on a strip x2 = x of face 2 (f(x) = Σ_{i,k,l} ± ∂φ/∂u), whose first
 * moments make the torque; they are integrated by adaptive Gauss-Kronrod.
 *
 * Degenerate corners.  ln(r - u) is evaluated as ln((v² + w²)/(r + u)) for
 * u > 0 (no cancellation).  It is infinite when v = w = 0, u > 0: the
 * coefficients of the force terms then vanish (limits 0·ln 0 = 0), and in
 * the stiffness terms u ln(r - u) the divergent part u ln(v² + w²) cancels
 * between the corners of one edge pair unless the faces touch along an edge
 * (where the stiffness is genuinely infinite), so it is dropped: u ln(r - u)
 * := -|u| ln(2|u|).  atan(u v / (r w)) at w = 0 is the one-sided limit
 * wsign · (π/2) sgn(u v) (see magnet_impl.h). */
#include "physics/magnet_impl.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ln(r - u) with q = (r² - u²) = the other two squares summed; regularised
 * at q = 0 as described above. */
static double log_r_minus(double u, double q, double r) {
  if (q > 0.0) return u > 0.0 ? log(q / (r + u)) : log(r - u);
  if (u == 0.0) return 0.0; /* r = 0: every coefficient vanishes */
  return (u > 0.0 ? -1.0 : 1.0) * log(2.0 * fabs(u));
}

/* Corner terms at (u, v, w): phi[3] (if non-NULL) and D[6] = {xx, yy, zz,
 * xy, xz, yz} (if non-NULL). */
static void ay_corner(double u, double v, double w, int wsign, double *phi, double *D) {
  double u2 = u * u, v2 = v * v, w2 = w * w;
  double r = sqrt(u2 + v2 + w2);
  double L1 = log_r_minus(u, v2 + w2, r); /* ln(r - u) */
  double L2 = log_r_minus(v, u2 + w2, r); /* ln(r - v) */
  double A;                               /* atan(u v / (r w)) */
  if (w != 0.0) A = atan(u * v / (r * w));
  else A = (u * v == 0.0) ? 0.0 : wsign * copysign(PI / 2, u * v);
  if (phi) {
    phi[0] = 0.5 * (v2 - w2) * L1 + u * v * L2 + v * w * A + 0.5 * r * u;
    phi[1] = 0.5 * (u2 - w2) * L2 + u * v * L1 + u * w * A + 0.5 * r * v;
    phi[2] = -u * w * L1 - v * w * L2 + u * v * A - r * w;
  }
  if (D) {
    D[0] = v * L2 + r;
    D[1] = u * L1 + r;
    D[2] = -u * L1 - v * L2 - 2.0 * r;
    D[3] = v * L1 + u * L2 + w * A;
    D[4] = -w * L1 + v * A;
    D[5] = -w * L2 + u * A;
  }
}

/* The rectangle pair: edges of face 1 (index 0 = upper) and face 2. */
typedef struct rect_geom {
  double x1[2], y1[2]; /* face 1 edges [m] */
  double x2[2], y2[2]; /* face 2 edges [m] */
  double dx, dy;       /* face-2 centre [m] */
  double w;            /* z2 - z1 [m] */
  int wsign;
} rect_geom;

/* Strip integrands for the moments.  x-strip at x2 = x: line force
 * f(x) = Σ_{i,k,l} (-1)^(i+k+l) D_x.(x - x1_i, v_kl, w); returns
 * y = ((x - dx) f_z, (x - dx) f_y).  y-strip at y2 = y: f(y) = Σ_{i,j,k}
 * (-1)^(i+j+k) D_y.(u_ij, y - y1_k, w); returns ((y - dy) f_z, (y - dy) f_x). */
static void strip_x(double x, void *ctx, double *y) {
  const rect_geom *g = ctx;
  double fy = 0.0, fz = 0.0, D[6];
  for (int i = 0; i < 2; i++)
    for (int k = 0; k < 2; k++)
      for (int l = 0; l < 2; l++) {
        double s = ((i + k + l) & 1) ? -1.0 : 1.0;
        ay_corner(x - g->x1[i], g->y2[l] - g->y1[k], g->w, g->wsign, NULL, D);
        fy += s * D[3];
        fz += s * D[4];
      }
  y[0] = (x - g->dx) * fz;
  y[1] = (x - g->dx) * fy;
}

static void strip_y(double yv, void *ctx, double *y) {
  const rect_geom *g = ctx;
  double fx = 0.0, fz = 0.0, D[6];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < 2; k++) {
        double s = ((i + j + k) & 1) ? -1.0 : 1.0;
        ay_corner(g->x2[j] - g->x1[i], yv - g->y1[k], g->w, g->wsign, NULL, D);
        fx += s * D[3];
        fz += s * D[5];
      }
  y[0] = (yv - g->dy) * fz;
  y[1] = (yv - g->dy) * fx;
}

/* ∫ of a strip integrand over face 2's extent [lo, hi], broken at face 1's
 * edges e[0..1] where they fall inside (the integrand's near-singularities). */
static whirl_status strip_moment(whirl_magnet_vec_fn fn, rect_geom *g, double lo, double hi,
                                 const double e[2], double rel_tol, double res[2], long *n_eval,
                                 whirl_error *err) {
  double br[4];
  int nb = 0;
  br[nb++] = lo;
  double a = fmin(e[0], e[1]), b = fmax(e[0], e[1]);
  if (a > lo && a < hi) br[nb++] = a;
  if (b > lo && b < hi && b != a) br[nb++] = b;
  br[nb++] = hi;
  /* absolute floor: rel_tol 1e-6 of the moment scale S³ [m³] of faces of size S */
  double S = fmax(hi - lo, fmax(fabs(e[0]), fabs(e[1])) + fmax(fabs(lo), fabs(hi)));
  return whirl_magnet_gk_integrate(fn, g, 2, br, nb, rel_tol, 1e-6 * rel_tol * S * S * S, res, n_eval, err);
}

whirl_status whirl_magnet_rect_pair(double h1x, double h1y, double h2x, double h2y, double dx,
                                    double dy, double w, int wsign, unsigned what, double rel_tol,
                                    double scale, whirl_magnet_pair_out *acc, whirl_error *err) {
  rect_geom g = {{h1x, -h1x}, {h1y, -h1y}, {dx + h2x, dx - h2x}, {dy + h2y, dy - h2y}, dx, dy, w,
                 wsign};
  double f[3] = {0, 0, 0}, df[6] = {0, 0, 0, 0, 0, 0};
  int stiff = (what & WHIRL_MAGNET_STIFFNESS) != 0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < 2; k++)
        for (int l = 0; l < 2; l++) {
          double s = ((i + j + k + l) & 1) ? -1.0 : 1.0, phi[3], D[6];
          ay_corner(g.x2[j] - g.x1[i], g.y2[l] - g.y1[k], w, wsign, phi, stiff ? D : NULL);
          for (int c = 0; c < 3; c++) f[c] += s * phi[c];
          if (stiff)
            for (int c = 0; c < 6; c++) df[c] += s * D[c];
        }
  acc->n_kernel += 16;
  for (int c = 0; c < 3; c++) acc->f[c] += scale * f[c];
  if (stiff) {
    /* D order {xx, yy, zz, xy, xz, yz} -> row-major symmetric 3x3 */
    static const int map[9] = {0, 3, 4, 3, 1, 5, 4, 5, 2};
    for (int c = 0; c < 9; c++) acc->df[c] += scale * df[map[c]];
  }
  if (what & WHIRL_MAGNET_TORQUE) {
    double mx[2], my[2];
    long pts = 0; /* strip evaluations, 8 corner terms each */
    whirl_status st = strip_moment(strip_x, &g, dx - h2x, dx + h2x, g.x1, rel_tol, mx, &pts, err);
    if (!st) st = strip_moment(strip_y, &g, dy - h2y, dy + h2y, g.y1, rel_tol, my, &pts, err);
    acc->n_kernel += 8 * pts;
    if (st) return st;
    acc->m[0] += scale * mx[0];
    acc->m[1] += scale * my[0];
    acc->m[2] += scale * (mx[1] - my[1]);
  }
  return WHIRL_OK;
}

/* ---- square ring model: square annulus = outer square minus inner ------ */

static whirl_status square_pair(const whirl_magnet_face *f1, const whirl_magnet_face *f2,
                                double dx, double dy, double w, int wsign, unsigned what,
                                double rel_tol, whirl_magnet_pair_out *out, whirl_error *err) {
  memset(out, 0, sizeof *out);
  const double h1[2] = {f1->ro, f1->ri}, h2[2] = {f2->ro, f2->ri};
  for (int a = 0; a < 2; a++) {
    if (h1[a] <= 0.0) continue;
    for (int b = 0; b < 2; b++) {
      if (h2[b] <= 0.0) continue;
      double s = ((a + b) & 1) ? -1.0 : 1.0; /* inner squares carry the opposite charge */
      whirl_status st = whirl_magnet_rect_pair(h1[a], h1[a], h2[b], h2[b], dx, dy, w, wsign, what,
                                               rel_tol, s, out, err);
      if (st) return st;
    }
  }
  return WHIRL_OK;
}

/* Square annuli (half-sides) intersect unless their outer squares are apart
 * or one outer square lies in the other's hole (closed: touching is allowed). */
static int square_overlap(double ro1, double ri1, double ro2, double ri2, double dx, double dy) {
  double ax = fabs(dx), ay = fabs(dy);
  if (ax >= ro1 + ro2 || ay >= ro1 + ro2) return 0;
  if (ax + ro2 <= ri1 && ay + ro2 <= ri1) return 0;
  if (ax + ro1 <= ri2 && ay + ro1 <= ri2) return 0;
  return 1;
}

const whirl_magnet_ring_model whirl_magnet_ring_square_type = {
    "square", 0.88622692545275801365 /* sqrt(π)/2: equal face area */, square_pair,
    square_overlap};
const whirl_magnet_ring_model *const whirl_magnet_ring_square = &whirl_magnet_ring_square_type;

/* ---- cuboid pairs -------------------------------------------------------- */

static int cuboid_ok(const whirl_magnet_cuboid *c) {
  for (int k = 0; k < 3; k++)
    if (!(c->size[k] > 0.0) || !isfinite(c->size[k]) || !isfinite(c->centre[k])) return 0;
  return isfinite(c->J);
}

whirl_status whirl_magnet_cuboid_eval(const whirl_magnet_cuboid *fixed,
                                      const whirl_magnet_cuboid *moving, unsigned what,
                                      whirl_magnet_eval *out, whirl_error *err) {
  if (!fixed || !moving || !out)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet cuboid: NULL argument");
  memset(out, 0, sizeof *out);
  if (!cuboid_ok(fixed) || !cuboid_ok(moving))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet cuboid: sizes must be positive and all values finite");
  double d[3], L = 0.0;
  for (int k = 0; k < 3; k++) {
    d[k] = moving->centre[k] - fixed->centre[k];
    L = fmax(L, fmax(fixed->size[k], moving->size[k]) + fabs(d[k]));
  }
  const double c1 = 0.5 * fixed->size[2], c2 = 0.5 * moving->size[2];
  const int wsign = whirl_magnet_sign(d[2]);
  for (int p = 0; p < 2; p++)     /* face of the fixed cuboid: 0 top, 1 bottom */
    for (int q = 0; q < 2; q++) { /* face of the moving cuboid */
      double z1 = p ? -c1 : c1, z2 = d[2] + (q ? -c2 : c2);
      double w = z2 - z1;
      if (fabs(w) <= WHIRL_MAGNET_COPLANAR_REL * L) w = 0.0;
      whirl_magnet_pair_out pr;
      memset(&pr, 0, sizeof pr);
      whirl_status st = whirl_magnet_rect_pair(0.5 * fixed->size[0], 0.5 * fixed->size[1],
                                               0.5 * moving->size[0], 0.5 * moving->size[1], d[0],
                                               d[1], w, wsign, what, 1e-12, 1.0, &pr, err);
      if (st) return st;
      double sig = (p ? -fixed->J : fixed->J) * (q ? -moving->J : moving->J);
      whirl_magnet_accumulate(&pr, sig / (4.0 * PI * WHIRL_MAGNET_MU0), z2 - d[2], what, out);
      out->n_kernel += pr.n_kernel;
      out->n_face_pairs++;
    }
  return WHIRL_OK;
}
