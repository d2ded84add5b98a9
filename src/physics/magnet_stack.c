/* whirl: magnet stacks (bearings of n rotor and n stator rings), the ring
 * model table, and the numerics shared by the magnet files.
 *
 * A stack is a list of charged faces: ring k (bottom ring k = 0) of height
 * h spans [z0 + k (h + spacing), z0 + k (h + spacing) + h] and carries +J_k
 * on its top face and -J_k on its bottom face.  Faces that coincide (rings
 * stacked touching, spacing = 0) are merged by adding their charges: for
 * same-direction rings they cancel, so a touching stack of n rings costs as
 * much as one ring of height n h.  The force on the rotor stack is the sum
 * over (stator face, rotor face) pairs of σ1 σ2 / (4π μ0) times the model's
 * pair integral (magnet_impl.h). */
#include "physics/magnet_impl.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ---- shared numerics ----------------------------------------------------- */

/* 12-point Gauss-Legendre (nodes: roots of P12, weights 2/((1-x²) P12'(x)²),
 * computed in 40-digit arithmetic). */
const double whirl_magnet_gl12_x[6] = {0.1252334085114689154724, 0.3678314989981801937527,
                                       0.5873179542866174472967, 0.7699026741943046870369,
                                       0.9041172563704748566785, 0.9815606342467192506905};
const double whirl_magnet_gl12_w[6] = {0.2491470458134027850006, 0.2334925365383548087608,
                                       0.2031674267230659217491, 0.1600783285433462263347,
                                       0.1069393259953184309603, 0.04717533638651182719462};

/* Gauss-Kronrod 7/15 (QUADPACK qk15): Kronrod nodes ±xgk[k] (xgk[7] = 0);
 * xgk[1], xgk[3], xgk[5], xgk[7] are the 7-point Gauss nodes, weights wg. */
static const double xgk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                              0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                              0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                              0.207784955007898467600689403773245, 0.0};
static const double wgk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                              0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                              0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                              0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                             0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

#define GK_MAXC 4

typedef struct gk_interval {
  double a, b;
  double res[GK_MAXC]; /* Kronrod result per component */
  double err;          /* Σ_c |Kronrod - Gauss| */
  double abs;          /* Σ_c Kronrod estimate of ∫|g_c| */
} gk_interval;

static void gk15(whirl_magnet_vec_fn g, void *ctx, int n, gk_interval *iv) {
  double c = 0.5 * (iv->a + iv->b), h = 0.5 * (iv->b - iv->a);
  double rk[GK_MAXC] = {0}, rg[GK_MAXC] = {0}, ra[GK_MAXC] = {0}, y1[GK_MAXC], y2[GK_MAXC];
  for (int k = 0; k < 8; k++) {
    if (k == 7) {
      g(c, ctx, y1);
      for (int i = 0; i < n; i++) {
        rk[i] += wgk[7] * y1[i];
        rg[i] += wg[3] * y1[i];
        ra[i] += wgk[7] * fabs(y1[i]);
      }
      break;
    }
    g(c - h * xgk[k], ctx, y1);
    g(c + h * xgk[k], ctx, y2);
    for (int i = 0; i < n; i++) {
      rk[i] += wgk[k] * (y1[i] + y2[i]);
      ra[i] += wgk[k] * (fabs(y1[i]) + fabs(y2[i]));
      if (k & 1) rg[i] += wg[k / 2] * (y1[i] + y2[i]);
    }
  }
  iv->err = 0.0;
  iv->abs = 0.0;
  for (int i = 0; i < n; i++) {
    iv->res[i] = h * rk[i];
    iv->err += fabs(h * (rk[i] - rg[i]));
    iv->abs += fabs(h) * ra[i];
  }
}

whirl_status whirl_magnet_gk_integrate(whirl_magnet_vec_fn g, void *ctx, int n,
                                       const double *breaks, int n_breaks, double rel_tol,
                                       double abs_tol, double *result, long *n_eval, whirl_error *err) {
  if (n < 1 || n > GK_MAXC || n_breaks < 2 || n_breaks - 1 > WHIRL_MAGNET_GK_MAX_INTERVALS)
    return whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "magnet quadrature: bad arguments");
  gk_interval iv[WHIRL_MAGNET_GK_MAX_INTERVALS];
  int m = 0;
  for (int k = 0; k + 1 < n_breaks; k++) {
    if (!(breaks[k + 1] > breaks[k])) continue;
    iv[m].a = breaks[k];
    iv[m].b = breaks[k + 1];
    gk15(g, ctx, n, &iv[m]);
    m++;
  }
  long evals = 15L * m;
  for (;;) {
    double tot_err = 0.0, tot_abs = 0.0;
    int worst = -1;
    for (int k = 0; k < m; k++) {
      tot_err += iv[k].err;
      tot_abs += iv[k].abs;
      if (worst < 0 || iv[k].err > iv[worst].err) worst = k;
    }
    if (worst < 0 || tot_err <= fmax(fmax(rel_tol, 1e3 * DBL_EPSILON) * tot_abs, abs_tol)) break;
    if (m == WHIRL_MAGNET_GK_MAX_INTERVALS) {
      if (n_eval) *n_eval += evals;
      return whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                             "magnet quadrature: error %.3g of %.3g not below %.3g after %d "
                             "intervals (magnets in contact?)",
                             tot_err, tot_abs, rel_tol, m);
    }
    double mid = 0.5 * (iv[worst].a + iv[worst].b);
    iv[m].a = mid;
    iv[m].b = iv[worst].b;
    iv[worst].b = mid;
    gk15(g, ctx, n, &iv[worst]);
    gk15(g, ctx, n, &iv[m]);
    m++;
    evals += 30;
  }
  for (int i = 0; i < n; i++) {
    result[i] = 0.0;
    for (int k = 0; k < m; k++) result[i] += iv[k].res[i];
  }
  if (n_eval) *n_eval += evals;
  return WHIRL_OK;
}

void whirl_magnet_accumulate(const whirl_magnet_pair_out *p, double c, double lever,
                             unsigned what, whirl_magnet_eval *ev) {
  for (int i = 0; i < 3; i++) ev->f[i] += c * p->f[i];
  if (what & WHIRL_MAGNET_TORQUE) {
    /* T = Σ (r - centre) x dF with r - centre = (x2 - dx, y2 - dy, lever) */
    ev->torque[0] += c * (p->m[1] - lever * p->f[1]);
    ev->torque[1] += c * (lever * p->f[0] - p->m[0]);
    ev->torque[2] += c * p->m[2];
  }
  if (what & WHIRL_MAGNET_STIFFNESS)
    for (int i = 0; i < 9; i++) ev->K[i] -= c * p->df[i];
  if (p->max_nodes > ev->max_nodes) ev->max_nodes = p->max_nodes;
}

/* ---- model table --------------------------------------------------------- */

const whirl_magnet_ring_model *const whirl_magnet_ring_models[] = {
    &whirl_magnet_ring_circular_type, &whirl_magnet_ring_square_type, NULL};

const char *whirl_magnet_ring_model_name(const whirl_magnet_ring_model *model) {
  return model ? model->name : "circular";
}

whirl_status whirl_magnet_ring_model_find(const char *name, const whirl_magnet_ring_model **model,
                                          whirl_error *err) {
  if (!name || !model)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet ring model: NULL argument");
  for (int k = 0; whirl_magnet_ring_models[k]; k++)
    if (strcmp(name, whirl_magnet_ring_models[k]->name) == 0) {
      *model = whirl_magnet_ring_models[k];
      return WHIRL_OK;
    }
  return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                         "unknown magnet ring model '%s' (known: circular, square)", name);
}

static int ring_ok(const whirl_magnet_ring *r) {
  return isfinite(r->od) && isfinite(r->id) && isfinite(r->h) && r->od > 0.0 && r->id >= 0.0 &&
         r->id < r->od && r->h > 0.0;
}

whirl_status whirl_magnet_square_equivalent(const whirl_magnet_ring *ring, double *side_outer,
                                            double *side_inner, whirl_error *err) {
  if (!ring || !side_outer || !side_inner)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet square equivalent: NULL argument");
  if (!ring_ok(ring))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet ring: need finite od > id >= 0 and h > 0 (got od %g, id %g, h %g)",
                           ring->od, ring->id, ring->h);
  /* equal area of each disk: s² = π d² / 4 */
  *side_outer = 2.0 * whirl_magnet_ring_square_type.face_scale * 0.5 * ring->od;
  *side_inner = 2.0 * whirl_magnet_ring_square_type.face_scale * 0.5 * ring->id;
  return WHIRL_OK;
}

/* One stack's charged faces, ascending in z, coincident faces merged and
 * zero-charge faces dropped; returns the count.  bottoms[k] = bottom height
 * of ring k.  faces has room for 2 n. */
int whirl_magnet_stack_faces(const whirl_magnet_ring *ring, double scale, int n, double spacing,
                             double Br, int alternating, double zc, double tol_z,
                             whirl_magnet_face *faces, double *bottoms) {
  double pitch = ring->h + spacing, H = n * ring->h + (n - 1) * spacing;
  double z0 = zc - 0.5 * H;
  int m = 0;
  for (int k = 0; k < n; k++) {
    double J = (alternating && (k & 1)) ? -Br : Br;
    double zb = z0 + k * pitch, zt = zb + ring->h;
    bottoms[k] = zb;
    for (int side = 0; side < 2; side++) {
      double z = side ? zt : zb, sigma = side ? J : -J;
      if (m > 0 && fabs(z - faces[m - 1].z) <= tol_z) {
        faces[m - 1].sigma += sigma;
        continue;
      }
      faces[m].ro = scale * 0.5 * ring->od;
      faces[m].ri = scale * 0.5 * ring->id;
      faces[m].z = z;
      faces[m].sigma = sigma;
      m++;
    }
  }
  int kept = 0;
  for (int k = 0; k < m; k++)
    if (fabs(faces[k].sigma) > 1e-12 * fabs(Br)) faces[kept++] = faces[k];
  return kept;
}

whirl_status whirl_magnet_stack_eval(const whirl_magnet_stack_spec *spec, const double disp[3],
                                     unsigned what, whirl_magnet_eval *out, whirl_error *err) {
  if (!spec || !disp || !out)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet stack: NULL argument");
  memset(out, 0, sizeof *out);
  const whirl_magnet_ring_model *model = spec->model ? spec->model : whirl_magnet_ring_circular;
  int known = 0;
  for (int k = 0; whirl_magnet_ring_models[k]; k++) known |= model == whirl_magnet_ring_models[k];
  if (!known)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet stack: model is not one of whirl_magnet_ring_models");
  if (!ring_ok(&spec->rotor) || !ring_ok(&spec->stator))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet stack: rings need finite od > id >= 0 and h > 0");
  if (spec->n_rings < 1 || spec->n_rings > WHIRL_MAGNET_MAX_RINGS)
    return whirl_error_set(err, spec->n_rings < 1 ? WHIRL_EINVAL : WHIRL_ELIMIT, NULL, 0, 0,
                           "magnet stack: n_rings %d outside 1..%d", spec->n_rings,
                           WHIRL_MAGNET_MAX_RINGS);
  if (!isfinite(spec->spacing) || spec->spacing < 0.0 || !isfinite(spec->Br) ||
      !isfinite(spec->offset) || (spec->alternating != 0 && spec->alternating != 1))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet stack: need finite spacing >= 0, Br, offset and alternating 0/1");
  double tol = spec->rel_tol == 0.0 ? WHIRL_MAGNET_DEFAULT_TOL : spec->rel_tol;
  if (!(tol >= 1e-14 && tol <= 1e-2))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "magnet stack: rel_tol %g outside [1e-14, 1e-2] (0 = default)", tol);
  for (int k = 0; k < 3; k++)
    if (!isfinite(disp[k]))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet stack: displacement not finite");

  const int n = spec->n_rings;
  const double dx = disp[0], dy = disp[1], zrc = spec->offset + disp[2];
  const double Hs = n * spec->stator.h + (n - 1) * spec->spacing;
  const double Hr = n * spec->rotor.h + (n - 1) * spec->spacing;
  const double L = fmax(spec->stator.od, spec->rotor.od) + Hs + Hr + fabs(zrc) + hypot(dx, dy);
  const double tol_z = WHIRL_MAGNET_COPLANAR_REL * L;

  whirl_magnet_face *fs = malloc(4 * (size_t)n * sizeof *fs);
  double *bot = malloc(2 * (size_t)n * sizeof *bot);
  if (!fs || !bot) {
    free(fs);
    free(bot);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "magnet stack: out of memory");
  }
  whirl_magnet_face *fr = fs + 2 * n;
  int ns = whirl_magnet_stack_faces(&spec->stator, model->face_scale, n, spec->spacing, spec->Br,
                                    spec->alternating, 0.0, tol_z, fs, bot);
  int nr = whirl_magnet_stack_faces(&spec->rotor, model->face_scale, n, spec->spacing, spec->Br,
                                    spec->alternating, zrc, tol_z, fr, bot + n);

  /* rotor and stator rings may touch but not intersect */
  whirl_status st = WHIRL_OK;
  int axial = 0;
  for (int a = 0; a < n && !axial; a++)
    for (int b = 0; b < n && !axial; b++)
      axial = bot[n + b] < bot[a] + spec->stator.h - tol_z &&
              bot[a] < bot[n + b] + spec->rotor.h - tol_z;
  double so = model->face_scale * 0.5 * spec->stator.od, si = model->face_scale * 0.5 * spec->stator.id;
  double ro = model->face_scale * 0.5 * spec->rotor.od, ri = model->face_scale * 0.5 * spec->rotor.id;
  if (axial && model->overlap(so, si, ro, ri, dx, dy))
    st = whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                         "magnet stack: rotor and stator rings intersect at displacement "
                         "(%g, %g, %g) m",
                         disp[0], disp[1], disp[2]);

  const int wsign = whirl_magnet_sign(zrc);
  for (int a = 0; a < ns && !st; a++)
    for (int b = 0; b < nr && !st; b++) {
      double w = fr[b].z - fs[a].z;
      if (fabs(w) <= tol_z) w = 0.0;
      whirl_magnet_pair_out p;
      st = model->pair(&fs[a], &fr[b], dx, dy, w, wsign, what, tol, &p, err);
      if (st) break;
      whirl_magnet_accumulate(&p, fs[a].sigma * fr[b].sigma / (4.0 * PI * WHIRL_MAGNET_MU0),
                              fr[b].z - zrc, what, out);
      out->n_kernel += p.n_kernel;
      out->n_face_pairs++;
    }
  free(fs);
  free(bot);
  return st;
}

whirl_status whirl_magnet_stack_force(const whirl_magnet_stack_spec *spec, const double disp[3],
                                      double f[3], double torque[3], whirl_error *err) {
  if (!f) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet stack: NULL argument");
  whirl_magnet_eval ev;
  whirl_status st =
      whirl_magnet_stack_eval(spec, disp, torque ? WHIRL_MAGNET_TORQUE : 0u, &ev, err);
  if (st) return st;
  memcpy(f, ev.f, sizeof ev.f);
  if (torque) memcpy(torque, ev.torque, sizeof ev.torque);
  return WHIRL_OK;
}

whirl_status whirl_magnet_stack_stiffness(const whirl_magnet_stack_spec *spec,
                                          const double disp[3], double K[9], whirl_error *err) {
  if (!K) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet stack: NULL argument");
  whirl_magnet_eval ev;
  whirl_status st = whirl_magnet_stack_eval(spec, disp, WHIRL_MAGNET_STIFFNESS, &ev, err);
  if (st) return st;
  memcpy(K, ev.K, sizeof ev.K);
  return WHIRL_OK;
}
