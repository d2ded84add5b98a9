/* whirl: a tilted rotor stack (circular ring model), and the 5 x 5 rigid
 * stiffness of a stack in (x, y, z, θx, θy).
 *
 * Method.  The contour reduction of magnet_ring_circular.c needs parallel
 * faces, so a tilted rotor is done the other way round: the field of the
 * stator stack is evaluated in closed form and integrated over the rotor's
 * charged faces.  In the Amperian picture an axially magnetised ring (J, radii
 * ri < ro, height h) is a solenoid sheet of radius ro carrying the surface
 * current J/μ0 [A/m] minus one of radius ri; touching rings of equal J merge
 * into one sheet pair.  The field of a finite solenoid sheet (radius a,
 * half-length b, centred at z = 0) is (C. Derby and S. Olbert, "Cylindrical
 * magnets and ideal solenoids", Am. J. Phys. 78 (2010) 229-235, eqs. 7-8):
 *
 *     B0 = J/π,  z± = z ± b,  α± = a / sqrt(z±² + (ρ + a)²),  β± = z± / sqrt(z±² + (ρ + a)²),
 *     γ = (a - ρ)/(a + ρ),  k±² = (z±² + (a - ρ)²) / (z±² + (a + ρ)²),
 *     Bρ = B0 [α+ C(k+, 1, 1, -1) - α- C(k-, 1, 1, -1)],
 *     Bz = B0 a/(a + ρ) [β+ C(k+, γ², 1, γ) - β- C(k-, γ², 1, γ)],
 *
 * with Bulirsch's complete elliptic integral C(kc, p, c, s) = ∫_0^{π/2}
 * (c cos²φ + s sin²φ) / ((cos²φ + p sin²φ) sqrt(cos²φ + kc² sin²φ)) dφ
 * (R. Bulirsch, Numer. Math. 13 (1969) 305-315; the iteration as given by
 * Derby and Olbert, run to 1e-8 of the quadratically converging AGM step,
 * i.e. full double precision).  The rotor faces lie outside the stator's
 * material, where H = B/μ0, so the force and the torque about the
 * rotor-stack centre c are
 *
 *     F = Σ_faces σ/μ0 ∫ B(c + R p) dS,   T = Σ_faces σ/μ0 ∫ (R p) × B(c + R p) dS,
 *
 * p the face point relative to c in the untilted stack, R the rotation by
 * the rotation vector (θx, θy, 0) (Rodrigues), σ = ±J the face charge.
 *
 * Quadrature.  Per rotor face: Gauss-Legendre panels in the radius (12
 * nodes, panel width <= the least distance d from the face to any stator
 * sheet: the nearest singularity is then >= 2 half-widths away, error ~3.7^-24)
 * and the periodic trapezoidal rule in the angle with N = (ln(1/tol) + 3) /
 * (0.8 η) nodes, η = d / (outer radius of the face's circle about the
 * axis), the half-width of the strip where the integrand is analytic
 * (Trefethen and Weideman, SIAM Review 56 (2014) 385-458).  d is a lower
 * bound that accounts for the tilt (a point moves by at most |θ| |p|). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "physics/magnet_impl.h"

#define PI 3.14159265358979323846
#define MAX_R_PANELS 64

/* Bulirsch's cel(kc, p, c, s), kc != 0. */
static double cel(double kc, double p, double c, double s) {
  double k = fabs(kc), pp = p, cc = c, ss = s, em = 1.0, f, g, q, kk;
  if (p > 0.0) {
    pp = sqrt(p);
    ss = s / pp;
  } else {
    f = kc * kc;
    q = 1.0 - f;
    g = 1.0 - pp;
    f = f - pp;
    q = q * (ss - c * pp);
    pp = sqrt(f / g);
    cc = (c - ss) / g;
    ss = -q / (g * g * pp) + cc * pp;
  }
  f = cc;
  cc = cc + ss / pp;
  g = k / pp;
  ss = 2.0 * (ss + f * g);
  pp = g + pp;
  g = em;
  em = k + em;
  kk = k;
  for (int it = 0; it < 60 && fabs(g - k) > g * 1e-8; it++) {
    k = 2.0 * sqrt(kk);
    kk = k * em;
    f = cc;
    cc = cc + ss / pp;
    g = kk / pp;
    ss = 2.0 * (ss + f * g);
    pp = g + pp;
    g = em;
    em = k + em;
  }
  return 0.5 * PI * (ss + cc * em) / (em * (em + pp));
}

double whirl_magnet_cel(double kc, double p, double c, double s) { return cel(kc, p, c, s); }

/* A stator solenoid sheet: radius a [m], z from zl to zh [m], J [T] (B0 = J/π; negative for an inner sheet). */
typedef struct sheet {
  double a, zl, zh, J;
} sheet;

/* B [T] (ρ, z components) of one sheet at (rho, z). */
static void sheet_field(const sheet *s, double rho, double z, double *Br, double *Bz) {
  const double a = s->a, b = 0.5 * (s->zh - s->zl), zr = z - 0.5 * (s->zh + s->zl), B0 = s->J / PI;
  const double g = (a - rho) / (a + rho);
  double br = 0.0, bz = 0.0;
  for (int e = 0; e < 2; e++) {
    double zz = e ? zr - b : zr + b, sg = e ? -1.0 : 1.0;
    double den = sqrt(zz * zz + (rho + a) * (rho + a));
    double kc = sqrt((zz * zz + (a - rho) * (a - rho))) / den;
    br += sg * (a / den) * cel(kc, 1.0, 1.0, -1.0);
    bz += sg * (zz / den) * cel(kc, g * g, 1.0, g);
  }
  *Br = B0 * br;
  *Bz = B0 * a / (a + rho) * bz;
}

/* Sheets of the stator stack (rings k at their heights, touching equal rings merged). */
static int stator_sheets(const whirl_magnet_stack_spec *sp, double tol_z, sheet *out) {
  const int n = sp->n_rings;
  const double h = sp->stator.h, pitch = h + sp->spacing, H = n * h + (n - 1) * sp->spacing;
  double zl = -0.5 * H, zh = zl + h, J = sp->Br;
  int m = 0;
  for (int k = 1; k <= n; k++) {
    double Jk = k < n ? ((sp->alternating && (k & 1)) ? -sp->Br : sp->Br) : 0.0;
    double zb = -0.5 * H + k * pitch;
    if (k < n && Jk == J && fabs(zb - zh) <= tol_z) {
      zh = zb + h;
      continue;
    }
    out[m++] = (sheet){0.5 * sp->stator.od, zl, zh, J};
    if (sp->stator.id > 0.0) out[m++] = (sheet){0.5 * sp->stator.id, zl, zh, -J};
    zl = zb;
    zh = zb + h;
    J = Jk;
  }
  return m;
}

/* Quadrature plan of one rotor face. */
typedef struct face_plan {
  whirl_magnet_face f;
  double pz;    /* face height above the rotor-stack centre [m] */
  int n_phi;    /* trapezoid nodes in the angle */
  int n_panels; /* Gauss-Legendre panels in the radius */
} face_plan;

typedef struct tilt_plan {
  sheet *sh;
  int n_sh;
  face_plan *fp;
  int n_fp;
  double c[3]; /* rotor-stack centre [m] */
} tilt_plan;

static void plan_free(tilt_plan *p) {
  free(p->sh);
  free(p->fp);
}

/* Node counts valid for every tilt with |θ| <= theta_max. */
static whirl_status plan_make(const whirl_magnet_stack_spec *sp, const double disp[3], double theta_max,
                              tilt_plan *p, whirl_error *err) {
  memset(p, 0, sizeof *p);
  if (!sp || !disp)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet tilt: NULL argument");
  if (sp->model && sp->model != whirl_magnet_ring_circular)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet tilt: only the circular ring model supports a tilted rotor");
  /* the translated, untilted stack must be valid: let the stack evaluation check the geometry */
  whirl_magnet_eval ev;
  whirl_status st = whirl_magnet_stack_eval(sp, disp, 0u, &ev, err);
  if (st) return st;
  if (!(theta_max >= 0.0) || !(theta_max < 0.5))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet tilt: tilt %g rad outside [0, 0.5)", theta_max);
  const int n = sp->n_rings;
  const double tol = sp->rel_tol == 0.0 ? WHIRL_MAGNET_DEFAULT_TOL : sp->rel_tol;
  const double zrc = sp->offset + disp[2], e = hypot(disp[0], disp[1]);
  const double L = fmax(sp->stator.od, sp->rotor.od) + 2.0 * n * (sp->stator.h + sp->rotor.h + sp->spacing) + fabs(zrc) + e;
  const double tol_z = WHIRL_MAGNET_COPLANAR_REL * L;
  p->sh = malloc(2 * (size_t)n * sizeof *p->sh);
  p->fp = malloc(2 * (size_t)n * sizeof *p->fp);
  whirl_magnet_face *faces = malloc(2 * (size_t)n * sizeof *faces);
  double *bot = malloc((size_t)n * sizeof *bot);
  if (!p->sh || !p->fp || !faces || !bot) {
    free(faces);
    free(bot);
    plan_free(p);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "magnet tilt: out of memory");
  }
  p->n_sh = stator_sheets(sp, tol_z, p->sh);
  int nf = whirl_magnet_stack_faces(&sp->rotor, 1.0, n, sp->spacing, sp->Br, sp->alternating, zrc, tol_z, faces, bot);
  free(bot);
  p->c[0] = disp[0];
  p->c[1] = disp[1];
  p->c[2] = zrc;
  for (int k = 0; k < nf; k++) {
    face_plan *fp = &p->fp[p->n_fp++];
    fp->f = faces[k];
    fp->pz = faces[k].z - zrc;
    const double ro = faces[k].ro, ri = faces[k].ri;
    const double delta = theta_max * hypot(ro, fp->pz) * (1.0 + 1e-9);
    double rmin = e <= ri ? ri - e : 0.0, rmax = ro + e;
    double zmin = faces[k].z - theta_max * ro, zmax = faces[k].z + theta_max * ro;
    double d = HUGE_VAL;
    for (int s = 0; s < p->n_sh; s++) {
      const sheet *q = &p->sh[s];
      double dr = fmax(0.0, fmax(rmin - delta - q->a, q->a - rmax - delta));
      double dz = fmax(0.0, fmax(q->zl - zmax, zmin - q->zh));
      d = fmin(d, hypot(dr, dz));
    }
    if (!(d > 1e-9 * L)) {
      free(faces);
      plan_free(p);
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                             "magnet tilt: a tilted rotor ring may touch the stator (tilt up to %g rad at "
                             "displacement (%g, %g, %g) m)",
                             theta_max, disp[0], disp[1], disp[2]);
    }
    double eta = d / (rmax + delta);
    double nphi = (log(1.0 / tol) + 3.0) / (0.8 * eta);
    int panels = (int)ceil((ro - ri) / d);
    if (!(nphi <= WHIRL_MAGNET_MAX_ANGLE_NODES) || panels > MAX_R_PANELS) {
      free(faces);
      plan_free(p);
      return whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                             "magnet tilt: rotor and stator rings within %.3g m: too close for the face quadrature", d);
    }
    fp->n_phi = ((int)ceil(nphi) + 3) / 4 * 4;
    if (fp->n_phi < 16) fp->n_phi = 16;
    fp->n_panels = panels < 1 ? 1 : panels;
  }
  free(faces);
  return WHIRL_OK;
}

/* Rodrigues rotation matrix (row-major) of the rotation vector (tx, ty, 0). */
static void rotation(double tx, double ty, double R[9]) {
  double t = hypot(tx, ty);
  double nx = t > 0.0 ? tx / t : 1.0, ny = t > 0.0 ? ty / t : 0.0;
  double c = cos(t), s = sin(t), v = 1.0 - c;
  R[0] = c + nx * nx * v;
  R[1] = nx * ny * v;
  R[2] = ny * s;
  R[3] = nx * ny * v;
  R[4] = c + ny * ny * v;
  R[5] = -nx * s;
  R[6] = -ny * s;
  R[7] = nx * s;
  R[8] = c;
}

static void plan_eval(const tilt_plan *p, const double tilt[2], double F[3], double T[3], long *n_kernel) {
  double R[9];
  rotation(tilt[0], tilt[1], R);
  memset(F, 0, 3 * sizeof *F);
  memset(T, 0, 3 * sizeof *T);
  long nk = 0;
  for (int k = 0; k < p->n_fp; k++) {
    const face_plan *fp = &p->fp[k];
    const double ro = fp->f.ro, ri = fp->f.ri, hw = 0.5 * (ro - ri) / fp->n_panels;
    const double scale = fp->f.sigma / WHIRL_MAGNET_MU0 * (2.0 * PI / fp->n_phi);
    for (int pa = 0; pa < fp->n_panels; pa++) {
      double mid = ri + (2 * pa + 1) * hw;
      for (int g = 0; g < 12; g++) {
        double x = g < 6 ? -whirl_magnet_gl12_x[5 - g] : whirl_magnet_gl12_x[g - 6];
        double wg = g < 6 ? whirl_magnet_gl12_w[5 - g] : whirl_magnet_gl12_w[g - 6];
        double r = mid + hw * x, wr = wg * hw * r * scale;
        for (int j = 0; j < fp->n_phi; j++) {
          double ph = 2.0 * PI * j / fp->n_phi;
          double q[3] = {r * cos(ph), r * sin(ph), fp->pz}, rp[3];
          for (int i = 0; i < 3; i++) rp[i] = R[3 * i] * q[0] + R[3 * i + 1] * q[1] + R[3 * i + 2] * q[2];
          double X = p->c[0] + rp[0], Y = p->c[1] + rp[1], Z = p->c[2] + rp[2], rho = hypot(X, Y);
          double br = 0.0, bz = 0.0;
          for (int s = 0; s < p->n_sh; s++) {
            double a, b;
            sheet_field(&p->sh[s], rho, Z, &a, &b);
            br += a;
            bz += b;
          }
          double B[3] = {rho > 0.0 ? br * X / rho : 0.0, rho > 0.0 ? br * Y / rho : 0.0, bz};
          for (int i = 0; i < 3; i++) F[i] += wr * B[i];
          T[0] += wr * (rp[1] * B[2] - rp[2] * B[1]);
          T[1] += wr * (rp[2] * B[0] - rp[0] * B[2]);
          T[2] += wr * (rp[0] * B[1] - rp[1] * B[0]);
        }
      }
    }
    nk += 12L * fp->n_panels * fp->n_phi * p->n_sh;
  }
  if (n_kernel) *n_kernel += nk;
}

whirl_status whirl_magnet_stack_eval_tilted(const whirl_magnet_stack_spec *spec, const double disp[3],
                                            const double tilt[2], double f[3], double torque[3],
                                            whirl_error *err) {
  if (!tilt || !f || !torque || !isfinite(tilt[0]) || !isfinite(tilt[1]))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet tilt: NULL argument or tilt not finite");
  tilt_plan p;
  whirl_status st = plan_make(spec, disp, hypot(tilt[0], tilt[1]), &p, err);
  if (st) return st;
  plan_eval(&p, tilt, f, torque, NULL);
  plan_free(&p);
  return WHIRL_OK;
}

/* Richardson-extrapolated central difference (h and 2h, error O(h^4)). */
static double rich(double fp1, double fm1, double fp2, double fm2, double h) {
  return (8.0 * (fp1 - fm1) - (fp2 - fm2)) / (12.0 * h);
}

whirl_status whirl_magnet_stack_stiffness5(const whirl_magnet_stack_spec *spec, const double disp[3],
                                           double K[25], whirl_error *err) {
  if (!spec || !disp || !K) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet stiffness5: NULL argument");
  whirl_magnet_eval e0;
  whirl_status st = whirl_magnet_stack_eval(spec, disp, WHIRL_MAGNET_STIFFNESS | WHIRL_MAGNET_TORQUE, &e0, err);
  if (st) return st;
  for (int i = 0; i < 25; i++) K[i] = NAN;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) K[5 * i + j] = e0.K[3 * i + j];
  /* length scale of the field variation: the radial gap of nested rings, else the axial size */
  double gap = fmax(0.5 * (spec->stator.id - spec->rotor.od), 0.5 * (spec->rotor.id - spec->stator.od));
  if (!(gap > 0.0)) gap = fmin(spec->rotor.h, spec->stator.h);
  const double h = 1e-2 * gap;
  /* torque rows, translation columns: -dT/du from the stack model's torque */
  for (int j = 0; j < 3; j++) {
    double T[4][3];
    const double m[4] = {1, -1, 2, -2};
    for (int s = 0; s < 4 && !st; s++) {
      double d[3] = {disp[0], disp[1], disp[2]};
      d[j] += m[s] * h;
      whirl_magnet_eval e;
      st = whirl_magnet_stack_eval(spec, d, WHIRL_MAGNET_TORQUE, &e, err);
      memcpy(T[s], e.torque, sizeof T[s]);
    }
    if (st) return st;
    for (int i = 0; i < 2; i++) K[5 * (3 + i) + j] = -rich(T[0][i], T[1][i], T[2][i], T[3][i], h);
  }
  if (spec->model && spec->model != whirl_magnet_ring_circular) return WHIRL_OK; /* no tilt columns */
  /* tilt columns: -d(F, T)/dθ of the tilted rotor, one node plan for the whole stencil */
  double lever = 0.5 * fmax(spec->rotor.od, spec->n_rings * (spec->rotor.h + spec->spacing));
  const double ht = h / lever;
  tilt_plan p;
  if ((st = plan_make(spec, disp, 2.0 * ht, &p, err))) return st;
  for (int j = 0; j < 2; j++) {
    double Q[4][6];
    const double m[4] = {1, -1, 2, -2};
    for (int s = 0; s < 4; s++) {
      double t[2] = {0.0, 0.0};
      t[j] = m[s] * ht;
      plan_eval(&p, t, Q[s], Q[s] + 3, NULL);
    }
    for (int i = 0; i < 5; i++) K[5 * i + 3 + j] = -rich(Q[0][i], Q[1][i], Q[2][i], Q[3][i], ht);
  }
  plan_free(&p);
  return WHIRL_OK;
}
