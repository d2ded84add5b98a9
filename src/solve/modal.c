/* whirl: modal analysis front end (include/whirl/modal.h).
 *
 * Checks the input, builds the shared problem description (D = C + Ω G, the
 * DOF scaling and scaled matrices, norms, frequency scale, symmetry, the
 * rigid-body null space), picks a back end from the table below (symmetric
 * when D = 0, else general; dense or sparse), then turns the candidate
 * eigenpairs into reported modes: selection of the n_modes smallest |λ|,
 * ordering by damped frequency, rigid/axial/torsional/lateral type, whirl
 * direction and normalised shapes.  Conventions (gyroscopic sign, whirl
 * sense, scaling) are derived in modal_impl.h. */
#include "solve/modal_impl.h"

#include "whirl/units.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Whirl classification thresholds (see orbit_sense). */
#define WHIRL_ORBIT_MIN_REL 1e-3  /* orbits smaller than this fraction of the largest are ignored */
#define WHIRL_ORBIT_FLAT_REL 1e-6 /* |2 Im(conj X Y)| / (|X|² + |Y|²) below this: flat (no sense) */
#define WHIRL_TRANSLATION_SHARE 1e-2 /* translational share of lateral energy to judge by x, y */
/* Shape normalisation: first entry within this relative distance of the
 * largest magnitude is the reference (deterministic under round-off ties). */
#define WHIRL_SHAPE_TIE_REL 1e-9

const char *whirl_whirl_name(whirl_whirl_dir w) {
  switch (w) {
  case WHIRL_WHIRL_FORWARD: return "forward";
  case WHIRL_WHIRL_BACKWARD: return "backward";
  case WHIRL_WHIRL_MIXED: return "mixed";
  case WHIRL_WHIRL_NONE: return "none";
  }
  return "none";
}

const char *whirl_mode_type_name(whirl_mode_type t) {
  switch (t) {
  case WHIRL_MODE_LATERAL: return "lateral";
  case WHIRL_MODE_AXIAL: return "axial";
  case WHIRL_MODE_TORSIONAL: return "torsional";
  case WHIRL_MODE_RIGID: return "rigid";
  }
  return "lateral";
}

void whirl_modes_free(whirl_modes *modes) {
  if (!modes) return;
  free(modes->mode);
  free(modes->shape);
  free(modes);
}

/* ---- candidate eigenpair lists ---------------------------------------- */

whirl_status whirl_modal_eigs_init(whirl_modal_eigs *e, size_t n, size_t cap) {
  memset(e, 0, sizeof *e);
  if (cap < 4) cap = 4;
  e->n = n;
  e->lambda = malloc(cap * sizeof *e->lambda);
  e->u = malloc(cap * n * sizeof *e->u);
  if (!e->lambda || !e->u) {
    whirl_modal_eigs_free(e);
    return WHIRL_ENOMEM;
  }
  e->cap = cap;
  return WHIRL_OK;
}

whirl_status whirl_modal_eigs_push(whirl_modal_eigs *e, double complex lambda, const double *u_re,
                                   const double *u_im, double sign, size_t stride) {
  if (e->count == e->cap) {
    size_t cap = 2 * e->cap;
    double complex *l = realloc(e->lambda, cap * sizeof *l);
    if (!l) return WHIRL_ENOMEM;
    e->lambda = l;
    double complex *u = realloc(e->u, cap * e->n * sizeof *u);
    if (!u) return WHIRL_ENOMEM;
    e->u = u;
    e->cap = cap;
  }
  double complex *dst = e->u + e->count * e->n;
  for (size_t i = 0; i < e->n; i++)
    dst[i] = u_re[i * stride] + (u_im ? sign * u_im[i * stride] * I : 0.0);
  e->lambda[e->count++] = lambda;
  return WHIRL_OK;
}

void whirl_modal_eigs_free(whirl_modal_eigs *e) {
  free(e->lambda);
  free(e->u);
  memset(e, 0, sizeof *e);
}

whirl_status whirl_modal_eigs_push_rigid(const whirl_modal_problem *p, whirl_modal_eigs *e) {
  for (size_t j = 0; j < p->n_rigid; j++) {
    whirl_status s = whirl_modal_eigs_push(e, 0.0, p->rigid + j * p->n, NULL, 1.0, 1);
    if (s) return s;
  }
  return WHIRL_OK;
}

/* ---- small linear algebra helpers -------------------------------------- */

static double csc_norm1(const whirl_csc *a) {
  double nrm = 0.0;
  for (size_t j = 0; j < a->ncol; j++) {
    double s = 0.0;
    for (whirl_index p = a->colptr[j]; p < a->colptr[j + 1]; p++) s += fabs(a->val[p]);
    if (s > nrm) nrm = s;
  }
  return nrm;
}

/* r += c A (ur + i ui) for real A, complex c; y: 2 n scratch doubles. */
static void csc_apply_complex(const whirl_csc *a, double complex c, const double *ur,
                              const double *ui, double *y, double complex *r) {
  size_t n = a->nrow;
  double *yr = y, *yi = y + n;
  whirl_csc_gemv(a, 1.0, ur, 0.0, yr);
  whirl_csc_gemv(a, 1.0, ui, 0.0, yi);
  for (size_t i = 0; i < n; i++) r[i] += c * (yr[i] + yi[i] * I);
}

/* r = Σ_k c_k A_k u over the three coefficient matrices of the quadratic.
 * work: 4 n doubles. */
static void quadratic_apply(const whirl_modal_problem *p, double complex cM, double complex cD,
                            double complex cK, const double complex *u, double *work,
                            double complex *r) {
  size_t n = p->n;
  double *ur = work, *ui = work + n;
  for (size_t i = 0; i < n; i++) {
    ur[i] = creal(u[i]);
    ui[i] = cimag(u[i]);
    r[i] = 0.0;
  }
  csc_apply_complex(&p->M, cM, ur, ui, work + 2 * n, r);
  csc_apply_complex(&p->D, cD, ur, ui, work + 2 * n, r);
  csc_apply_complex(&p->K, cK, ur, ui, work + 2 * n, r);
}

static double cnorm2(const double complex *u, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += creal(u[i]) * creal(u[i]) + cimag(u[i]) * cimag(u[i]);
  return sqrt(s);
}

double whirl_modal_backward_error(const whirl_modal_problem *p, double complex lambda,
                                  const double complex *u, double *work) {
  size_t n = p->n;
  double complex *r = (double complex *)(void *)(work + 4 * n);
  quadratic_apply(p, lambda * lambda, lambda, 1.0, u, work, r);
  double a = cabs(lambda), floor_a = WHIRL_MODAL_RIGID_REL * p->omega_scale;
  if (a < floor_a) a = floor_a;
  double scale = (a * a * p->norm_M + a * p->norm_D + p->norm_K) * cnorm2(u, n);
  return scale > 0.0 ? cnorm2(r, n) / scale : 0.0;
}

/* ---- rigid-body cluster ------------------------------------------------- */

whirl_status whirl_modal_collapse_rigid(const whirl_modal_problem *p, whirl_modal_eigs *e) {
  size_t n = e->n, nr = 0, exact = 0;
  double thr = WHIRL_MODAL_RIGID_REL * p->omega_scale;
  for (size_t k = 0; k < e->count; k++)
    if (cabs(e->lambda[k]) < thr) {
      nr++;
      exact += e->lambda[k] == 0.0;
    }
  /* nothing numerical to merge: keep the exact basis (whirl_modal_eigs_push_rigid) */
  if (nr == 0 || exact == nr) return WHIRL_OK;
  /* No rigid motion of K left over: the small eigenvalues are genuine modes
   * (see modal_impl.h). */
  size_t allowed = p->n_null > exact ? p->n_null - exact : 0;
  if (allowed == 0) return WHIRL_OK;

  /* Columns Re û, Im û of every unit eigenvector û in the cluster. */
  size_t ncol = 2 * nr, kmin = n < ncol ? n : ncol;
  double *w = malloc(n * ncol * sizeof *w);
  double *s = malloc(kmin * sizeof *s);
  double *uu = malloc(n * kmin * sizeof *uu);
  double *superb = malloc((kmin > 1 ? kmin : 2) * sizeof *superb);
  whirl_status status = WHIRL_ENOMEM;
  if (!w || !s || !uu || !superb) goto done;
  size_t c = 0;
  for (size_t k = 0; k < e->count; k++) {
    if (cabs(e->lambda[k]) >= thr) continue;
    const double complex *u = e->u + k * n;
    double nrm = cnorm2(u, n);
    if (nrm == 0.0) nrm = 1.0;
    for (size_t i = 0; i < n; i++) {
      w[c * n + i] = creal(u[i]) / nrm;
      w[(c + 1) * n + i] = cimag(u[i]) / nrm;
    }
    c += 2;
  }
  lapack_int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'S', 'N', (lapack_int)n, (lapack_int)ncol, w,
                                   (lapack_int)n, s, uu, (lapack_int)n, NULL, 1, superb);
  if (info != 0) {
    status = WHIRL_EINTERNAL;
    goto done;
  }
  size_t g = 0;
  while (g < kmin && s[g] > WHIRL_MODAL_RIGID_RANK_TOL * s[0]) g++;
  if (g > exact + allowed) g = exact + allowed; /* the exact zeros are among the columns */

  /* Compact the non-rigid pairs to the front, then append the rigid basis
   * (g <= nr, so it fits in the freed slots). */
  size_t keep = 0;
  for (size_t k = 0; k < e->count; k++) {
    if (cabs(e->lambda[k]) < thr) continue;
    if (keep != k) {
      e->lambda[keep] = e->lambda[k];
      memmove(e->u + keep * n, e->u + k * n, n * sizeof *e->u);
    }
    keep++;
  }
  e->count = keep;
  for (size_t j = 0; j < g; j++) {
    status = whirl_modal_eigs_push(e, 0.0, uu + j * n, NULL, 1.0, 1);
    if (status) goto done;
  }
  status = WHIRL_OK;
done:
  free(w);
  free(s);
  free(uu);
  free(superb);
  return status;
}

/* ---- input checks and problem set-up ------------------------------------ */

static whirl_status check_matrix(const whirl_csc *a, const char *name, size_t n, whirl_error *err) {
  if (a->nrow != n || a->ncol != n || !a->colptr)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "modal: matrix %s is %zu x %zu, expected %zu x %zu", name, a->nrow,
                           a->ncol, n, n);
  if (a->colptr[0] != 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "modal: matrix %s: bad column pointers",
                           name);
  for (size_t j = 0; j < n; j++) {
    if (a->colptr[j + 1] < a->colptr[j])
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                             "modal: matrix %s: bad column pointers", name);
    for (whirl_index q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
      if (a->rowind[q] < 0 || (size_t)a->rowind[q] >= n)
        return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                               "modal: matrix %s: row index out of range", name);
      if (!isfinite(a->val[q]))
        return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                               "modal: matrix %s has a non-finite entry at (%ld, %zu)", name,
                               (long)a->rowind[q], j);
    }
  }
  return WHIRL_OK;
}

static whirl_status check_input(const whirl_system *sys, const whirl_modal_opts *opts,
                                whirl_error *err) {
  if (!sys || !opts)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "modal: NULL system or options");
  if (sys->n == 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "modal: the system has no live DOFs");
  if (!sys->full_of_live || sys->n_full != WHIRL_DOF_PER_NODE * sys->n_nodes)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "modal: inconsistent DOF maps");
  for (size_t i = 0; i < sys->n; i++)
    if (sys->full_of_live[i] >= sys->n_full)
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                             "modal: live DOF %zu maps outside the full DOF range", i);
  if (!isfinite(opts->speed) || !isfinite(opts->shift))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "modal: speed and shift must be finite");
  if (opts->method != WHIRL_MODAL_AUTO && opts->method != WHIRL_MODAL_DENSE &&
      opts->method != WHIRL_MODAL_SPARSE)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "modal: unknown method %d",
                           (int)opts->method);
  const whirl_csc *mat[4] = {&sys->M, &sys->C, &sys->G, &sys->K};
  const char *name[4] = {"M", "C", "G", "K"};
  for (int k = 0; k < 4; k++) {
    whirl_status s = check_matrix(mat[k], name[k], sys->n, err);
    if (s) return s;
  }
  return WHIRL_OK;
}

static void problem_free(whirl_modal_problem *p) {
  free(p->dof_scale);
  whirl_csc_free(&p->M);
  whirl_csc_free(&p->D);
  whirl_csc_free(&p->K);
  free(p->rigid);
  memset(p, 0, sizeof *p);
}

/* S A S as a new matrix with A's pattern. */
static whirl_status csc_scaled(const whirl_csc *a, const double *s, whirl_csc *out) {
  memset(out, 0, sizeof *out);
  size_t n = a->ncol, nz = whirl_csc_nnz(a);
  out->nrow = a->nrow;
  out->ncol = n;
  out->colptr = malloc((n + 1) * sizeof *out->colptr);
  out->rowind = malloc((nz ? nz : 1) * sizeof *out->rowind);
  out->val = malloc((nz ? nz : 1) * sizeof *out->val);
  if (!out->colptr || !out->rowind || !out->val) {
    whirl_csc_free(out);
    return WHIRL_ENOMEM;
  }
  memcpy(out->colptr, a->colptr, (n + 1) * sizeof *out->colptr);
  if (nz) memcpy(out->rowind, a->rowind, nz * sizeof *out->rowind);
  for (size_t j = 0; j < n; j++)
    for (whirl_index q = a->colptr[j]; q < a->colptr[j + 1]; q++)
      out->val[q] = s[a->rowind[q]] * a->val[q] * s[j];
  return WHIRL_OK;
}

/* Entries that differ from their transpose partner by more than this
 * fraction of the larger are asymmetric; assembly sums the two triangles in
 * the same order, so a symmetric model is symmetric to a few ulps, while
 * physical asymmetry (cross-coupled bearings) is an O(1) fraction of its
 * entry. */
#define WHIRL_MODAL_SYM_TOL 1e-13

static int csc_symmetric(const whirl_csc *a) {
  for (size_t j = 0; j < a->ncol; j++)
    for (whirl_index q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
      double x = a->val[q], y = whirl_csc_get(a, j, (size_t)a->rowind[q]);
      if (fabs(x - y) > WHIRL_MODAL_SYM_TOL * fmax(fabs(x), fabs(y))) return 0;
    }
  return 1;
}

/* DOF scale s_i [physical unit per scaled unit]: 1/sqrt(M_ii) makes every
 * massive DOF a unit modal mass, whatever its unit (m or rad); a massless DOF
 * gets K̃_ii = ω_m² (ω_m² = the largest K_ii / M_ii), or D̃_ii = ω_m when it
 * only has damping, so that no row of the scaled problem is out of
 * proportion.  Only conditioning depends on S, never a result. */
static void dof_scales(const whirl_system *sys, const whirl_csc *D, double *s) {
  size_t n = sys->n;
  double wm2 = 0.0;
  for (size_t i = 0; i < n; i++) {
    double m = fabs(whirl_csc_get(&sys->M, i, i)), k = fabs(whirl_csc_get(&sys->K, i, i));
    if (m > 0.0 && k / m > wm2) wm2 = k / m;
  }
  if (!(wm2 > 0.0) || !isfinite(wm2)) wm2 = 1.0;
  for (size_t i = 0; i < n; i++) {
    double m = fabs(whirl_csc_get(&sys->M, i, i)), k = fabs(whirl_csc_get(&sys->K, i, i));
    double d = fabs(whirl_csc_get(D, i, i));
    if (m > 0.0) s[i] = 1.0 / sqrt(m);
    else if (k > 0.0) s[i] = sqrt(wm2 / k);
    else if (d > 0.0) s[i] = sqrt(sqrt(wm2) / d);
    else s[i] = 1.0;
  }
}

static whirl_status problem_init(whirl_modal_problem *p, const whirl_system *sys, double speed,
                                 whirl_error *err) {
  memset(p, 0, sizeof *p);
  p->sys = sys;
  p->n = sys->n;
  p->speed = speed;
  whirl_csc D;
  whirl_status s = whirl_csc_axpby(1.0, &sys->C, speed, &sys->G, &D);
  if (s) return whirl_error_set(err, s, NULL, 0, 0, "modal: out of memory forming C + Ω G");
  p->dof_scale = malloc(sys->n * sizeof *p->dof_scale);
  if (!p->dof_scale) {
    whirl_csc_free(&D);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "modal: out of memory");
  }
  dof_scales(sys, &D, p->dof_scale);
  s = csc_scaled(&sys->M, p->dof_scale, &p->M);
  if (!s) s = csc_scaled(&D, p->dof_scale, &p->D);
  if (!s) s = csc_scaled(&sys->K, p->dof_scale, &p->K);
  whirl_csc_free(&D);
  if (s) {
    problem_free(p);
    return whirl_error_set(err, s, NULL, 0, 0, "modal: out of memory scaling the matrices");
  }
  p->norm_M = csc_norm1(&p->M);
  p->norm_D = csc_norm1(&p->D);
  p->norm_K = csc_norm1(&p->K);
  /* Frequency unit [rad/s]: sqrt(‖K‖/‖M‖) when both exist; otherwise the
   * first-order rates ‖D‖/‖M‖ (free spinning or damped body) or ‖K‖/‖D‖
   * (massless spring-damper); 1 rad/s for a system with a single nonzero
   * coefficient matrix (all its eigenvalues are 0 or infinite). */
  if (p->norm_K > 0.0 && p->norm_M > 0.0) p->omega_scale = sqrt(p->norm_K / p->norm_M);
  else if (p->norm_D > 0.0 && p->norm_M > 0.0) p->omega_scale = p->norm_D / p->norm_M;
  else if (p->norm_K > 0.0 && p->norm_D > 0.0) p->omega_scale = p->norm_K / p->norm_D;
  else p->omega_scale = 1.0;
  p->symmetric = whirl_csc_nnz(&p->D) == 0 && csc_symmetric(&p->M) && csc_symmetric(&p->K);
  for (size_t j = 0; j < p->n; j++)
    if (p->M.colptr[j + 1] == p->M.colptr[j]) p->n_massless++;
  if ((s = whirl_modal_rigid_find(p))) {
    problem_free(p);
    return whirl_error_set(err, s, NULL, 0, 0, "modal: rigid-body null space failed (%s)",
                           whirl_status_string(s));
  }
  return WHIRL_OK;
}

/* ---- per-mode classification -------------------------------------------- */

enum { GROUP_TRANSLATION = 0, GROUP_TILT, GROUP_AXIAL, GROUP_TORSION, N_GROUPS };

static int dof_group(size_t full_dof) {
  switch (full_dof % WHIRL_DOF_PER_NODE) {
  case WHIRL_DOF_X:
  case WHIRL_DOF_Y: return GROUP_TRANSLATION;
  case WHIRL_DOF_TX:
  case WHIRL_DOF_TY: return GROUP_TILT;
  case WHIRL_DOF_Z: return GROUP_AXIAL;
  default: return GROUP_TORSION;
  }
}

/* Energy of each DOF group: Re Σ_{i ∈ group} conj(u_i) ((|λ|² M + K) u)_i,
 * i.e. the kinetic energy amplitude (velocity λ u) plus the strain energy
 * amplitude, split by rows.  Falls back to Σ |u_i|² when the total is not
 * positive (massless, stiffless motion). work: 6 n doubles. */
static void group_energy(const whirl_modal_problem *p, double complex lambda,
                         const double complex *u, double *work, double e[N_GROUPS]) {
  size_t n = p->n;
  double complex *r = (double complex *)(void *)(work + 4 * n);
  double a2 = creal(lambda) * creal(lambda) + cimag(lambda) * cimag(lambda);
  quadratic_apply(p, a2, 0.0, 1.0, u, work, r);
  double total = 0.0;
  for (int g = 0; g < N_GROUPS; g++) e[g] = 0.0;
  for (size_t i = 0; i < n; i++) {
    double v = creal(conj(u[i]) * r[i]);
    e[dof_group(p->sys->full_of_live[i])] += v;
    total += v;
  }
  if (total > 0.0 && isfinite(total)) return;
  for (int g = 0; g < N_GROUPS; g++) e[g] = 0.0;
  for (size_t i = 0; i < n; i++) {
    double v = creal(u[i]) * creal(u[i]) + cimag(u[i]) * cimag(u[i]);
    e[dof_group(p->sys->full_of_live[i])] += v;
  }
}

static whirl_mode_type classify_type(const double e[N_GROUPS]) {
  double lat = e[GROUP_TRANSLATION] + e[GROUP_TILT];
  if (e[GROUP_AXIAL] > lat && e[GROUP_AXIAL] >= e[GROUP_TORSION]) return WHIRL_MODE_AXIAL;
  if (e[GROUP_TORSION] > lat && e[GROUP_TORSION] > e[GROUP_AXIAL]) return WHIRL_MODE_TORSIONAL;
  return WHIRL_MODE_LATERAL;
}

/* Orbit sense of every node from the full shape (6 entries per node), using
 * the pair (x, y) at offset `off` = WHIRL_DOF_X or (θx, θy) at WHIRL_DOF_TX.
 * Forward <=> Im(conj X Y) < 0 (modal_impl.h).  Nodes whose orbit size
 * sqrt(|X|² + |Y|²) is below WHIRL_ORBIT_MIN_REL of the largest, or whose
 * orbit is flat (minor/major axis ratio b/a with 2ab/(a²+b²) =
 * |2 Im(conj X Y)|/(|X|²+|Y|²) below WHIRL_ORBIT_FLAT_REL, i.e. b/a < 5e-7,
 * the round-off level of the eigenvectors) have no sense and are skipped.
 * No node with a sense: NONE (a planar mode). */
static whirl_whirl_dir orbit_sense(const double complex *shape, size_t n_nodes, int off) {
  double amax = 0.0;
  for (size_t k = 0; k < n_nodes; k++) {
    double complex X = shape[6 * k + off], Y = shape[6 * k + off + 1];
    double a = sqrt(creal(X * conj(X)) + creal(Y * conj(Y)));
    if (a > amax) amax = a;
  }
  if (amax == 0.0) return WHIRL_WHIRL_NONE;
  int fwd = 0, bwd = 0;
  for (size_t k = 0; k < n_nodes; k++) {
    double complex X = shape[6 * k + off], Y = shape[6 * k + off + 1];
    double a2 = creal(X * conj(X)) + creal(Y * conj(Y));
    if (sqrt(a2) < WHIRL_ORBIT_MIN_REL * amax) continue;
    double s = cimag(conj(X) * Y);
    if (fabs(2.0 * s) < WHIRL_ORBIT_FLAT_REL * a2) continue;
    if (s < 0.0) fwd = 1;
    else bwd = 1;
  }
  if (fwd && bwd) return WHIRL_WHIRL_MIXED;
  if (fwd) return WHIRL_WHIRL_FORWARD;
  if (bwd) return WHIRL_WHIRL_BACKWARD;
  return WHIRL_WHIRL_NONE;
}

/* Scatter the physical displacements S ũ (live) into shape (full), slave
 * DOFs of rigid links from their masters (whirl_system_fill_dependent), then
 * normalised to max |.| = 1 with that entry real positive. */
static void make_shape(const whirl_modal_problem *p, const double complex *ut,
                       double complex *shape) {
  const whirl_system *sys = p->sys;
  memset(shape, 0, sys->n_full * sizeof *shape);
  for (size_t i = 0; i < sys->n; i++) shape[sys->full_of_live[i]] = p->dof_scale[i] * ut[i];
  /* a double complex is two doubles (C11 6.2.5p13): real parts, then imaginary */
  whirl_system_fill_dependent(sys, (double *)(void *)shape, 2);
  whirl_system_fill_dependent(sys, (double *)(void *)shape + 1, 2);
  double amax = 0.0;
  for (size_t f = 0; f < sys->n_full; f++)
    if (cabs(shape[f]) > amax) amax = cabs(shape[f]);
  if (amax == 0.0) return;
  size_t ref = 0;
  while (cabs(shape[ref]) < (1.0 - WHIRL_SHAPE_TIE_REL) * amax) ref++;
  double complex scale = 1.0 / shape[ref];
  for (size_t f = 0; f < sys->n_full; f++) shape[f] *= scale;
  shape[ref] = 1.0;
}

static void describe_mode(const whirl_modal_problem *p, double complex lambda,
                          const double complex *u, const double complex *shape, double *work,
                          whirl_mode *m) {
  memset(m, 0, sizeof *m);
  if (lambda == 0.0) { /* the rigid cluster was collapsed to exact zeros */
    m->type = WHIRL_MODE_RIGID;
    m->whirl = WHIRL_WHIRL_NONE;
    return;
  }
  m->lambda = lambda;
  m->wn = cabs(lambda);
  m->freq_hz = cimag(lambda) / (2.0 * WHIRL_PI);
  m->zeta = -creal(lambda) / m->wn;
  if (m->zeta >= 1.0) m->logdec = HUGE_VAL; /* overdamped: no oscillation to decrement */
  else if (m->zeta <= -1.0) m->logdec = -HUGE_VAL; /* real, growing */
  else m->logdec = 2.0 * WHIRL_PI * m->zeta / sqrt(1.0 - m->zeta * m->zeta);
  double e[N_GROUPS];
  group_energy(p, lambda, u, work, e);
  m->type = classify_type(e);
  m->whirl = WHIRL_WHIRL_NONE;
  if (m->type != WHIRL_MODE_LATERAL || cimag(lambda) <= 0.0) return;
  double lat = e[GROUP_TRANSLATION] + e[GROUP_TILT];
  int off = (e[GROUP_TRANSLATION] >= WHIRL_TRANSLATION_SHARE * lat) ? WHIRL_DOF_X : WHIRL_DOF_TX;
  m->whirl = orbit_sense(shape, p->sys->n_nodes, off);
}

/* ---- selection and ordering --------------------------------------------- */

typedef struct sort_key {
  double k1, k2;
  size_t idx;
} sort_key;

static int cmp_key(const void *a, const void *b) {
  const sort_key *x = a, *y = b;
  if (x->k1 != y->k1) return x->k1 < y->k1 ? -1 : 1;
  if (x->k2 != y->k2) return x->k2 < y->k2 ? -1 : 1;
  return x->idx < y->idx ? -1 : (x->idx > y->idx);
}

/* The reported modes from the candidate pairs e (scaled DOFs of p): the
 * n_modes smallest |λ| (all when 0), ascending by damped frequency, ties by
 * |λ|, typed and with normalised full shapes. */
static whirl_status modal_finish(const whirl_modal_problem *pp, const whirl_modal_eigs *ep,
                                 size_t n_modes, const whirl_modal_stats *st, whirl_modes **out,
                                 whirl_error *err) {
  const whirl_system *sys = pp->sys;
  const whirl_modal_problem p = *pp;
  const whirl_modal_eigs e = *ep;
  whirl_modal_stats stats = *st;
  whirl_status s = WHIRL_OK;
  whirl_modes *res = NULL;
  sort_key *key = NULL;
  double *work = NULL;
  /* The n_modes smallest |λ| ... */
  size_t nm = e.count;
  if (n_modes > 0 && n_modes < nm) nm = n_modes;
  key = malloc((e.count ? e.count : 1) * sizeof *key);
  work = malloc(6 * sys->n * sizeof *work);
  res = calloc(1, sizeof *res);
  if (!key || !work || !res) goto nomem;
  for (size_t k = 0; k < e.count; k++) {
    key[k].k1 = cabs(e.lambda[k]);
    key[k].k2 = 0.0;
    key[k].idx = k;
  }
  qsort(key, e.count, sizeof *key, cmp_key);
  /* ... ascending by damped frequency, ties by |λ|. */
  for (size_t k = 0; k < nm; k++) {
    key[k].k2 = key[k].k1;
    key[k].k1 = cimag(e.lambda[key[k].idx]) / (2.0 * WHIRL_PI);
  }
  qsort(key, nm, sizeof *key, cmp_key);

  res->speed = p.speed;
  res->n_modes = nm;
  res->n_full = sys->n_full;
  res->mode = calloc(nm ? nm : 1, sizeof *res->mode);
  res->shape = calloc((nm ? nm : 1) * sys->n_full, sizeof *res->shape);
  if (!res->mode || !res->shape) goto nomem;
  for (size_t k = 0; k < nm; k++) {
    size_t j = key[k].idx;
    const double complex *u = e.u + j * sys->n;
    double complex *shape = res->shape + k * sys->n_full;
    make_shape(&p, u, shape);
    describe_mode(&p, e.lambda[j], u, shape, work, &res->mode[k]);
  }
  res->stats = stats;
  *out = res;
  res = NULL;
  goto done;
nomem:
  s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "modal: out of memory");
  whirl_modes_free(res);
done:
  free(key);
  free(work);
  return s;
}


/* ---- entry point --------------------------------------------------------- */

/* Back ends by [symmetric problem][sparse]. */
static const whirl_modal_backend backends[2][2] = {
    {whirl_modal_dense_eigs, whirl_modal_arpack_eigs},
    {whirl_modal_symmetric_dense_eigs, whirl_modal_symmetric_sparse_eigs},
};

static whirl_status modal_solve(const whirl_system *sys, const whirl_modal_opts *opts,
                                int allow_symmetric, whirl_modes **out, whirl_error *err) {
  whirl_error_clear(err);
  if (!out) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "modal: NULL output");
  *out = NULL;
  whirl_status s = check_input(sys, opts, err);
  if (s) return s;

  whirl_modal_method method = opts->method;
  if (method == WHIRL_MODAL_AUTO) /* see WHIRL_MODAL_DENSE_MAX */
    method = (sys->n > WHIRL_MODAL_DENSE_MAX && opts->n_modes > 0 && 4 * opts->n_modes <= sys->n)
                 ? WHIRL_MODAL_SPARSE
                 : WHIRL_MODAL_DENSE;
  if (method == WHIRL_MODAL_SPARSE && opts->n_modes == 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "modal: all modes (n_modes = 0) need the dense method, not sparse");

  whirl_modal_problem p;
  s = problem_init(&p, sys, opts->speed, err);
  if (s) return s;

  whirl_modal_stats stats;
  memset(&stats, 0, sizeof stats);
  stats.n_dof = sys->n;
  stats.method = (int)method;
  whirl_modal_eigs e;
  memset(&e, 0, sizeof e);
  int sparse = method == WHIRL_MODAL_SPARSE;
  int sym = p.symmetric && allow_symmetric;
  s = backends[sym][sparse](&p, opts->n_modes, opts->shift, &e, &stats, err);
  if (sym && s == WHIRL_EUNSUPPORTED) { /* not positive definite: general problem */
    whirl_error_clear(err);
    whirl_modal_stats keep = stats;
    memset(&stats, 0, sizeof stats);
    stats.n_dof = sys->n;
    stats.method = (int)method;
    stats.n_factor = keep.n_factor;
    sym = 0;
    s = backends[0][sparse](&p, opts->n_modes, opts->shift, &e, &stats, err);
  }
  if (s) goto fail;
  stats.symmetric = sym;

  s = modal_finish(&p, &e, opts->n_modes, &stats, out, err);
  goto done;
fail:
done:
  whirl_modal_eigs_free(&e);
  problem_free(&p);
  return s;
}

whirl_status whirl_modal_solve(const whirl_system *sys, const whirl_modal_opts *opts,
                               whirl_modes **out, whirl_error *err) {
  return modal_solve(sys, opts, 1, out, err);
}

whirl_status whirl_modal_solve_general(const whirl_system *sys, const whirl_modal_opts *opts,
                                       whirl_modes **out, whirl_error *err) {
  return modal_solve(sys, opts, 0, out, err);
}

/* ---- projected (reduced-basis) solve ------------------------------------ */

/* Dense n x n column-major a as CSC (exact zeros dropped). */
static whirl_status dense_to_csc(const double *a, size_t n, whirl_csc *out) {
  whirl_triplets t;
  whirl_status s = whirl_triplets_init(&t, n, n, n * n);
  for (size_t j = 0; !s && j < n; j++)
    for (size_t i = 0; !s && i < n; i++) s = whirl_triplets_add(&t, i, j, a[j * n + i]);
  if (!s) s = whirl_csc_from_triplets(&t, out);
  whirl_triplets_free(&t);
  return s;
}

whirl_status whirl_modal_solve_projected(const whirl_system *sys, const whirl_modal_opts *opts,
                                         const whirl_modal_basis *b, whirl_modes **out,
                                         whirl_error *err) {
  whirl_error_clear(err);
  if (!out) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "modal: NULL output");
  *out = NULL;
  whirl_status s = check_input(sys, opts, err);
  if (s) return s;
  if (!b || b->n != sys->n || b->r == 0 || !b->V)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "modal: empty or mismatched basis");
  size_t n = sys->n, r = b->r;
  whirl_modal_problem p, q;
  memset(&q, 0, sizeof q);
  if ((s = problem_init(&p, sys, opts->speed, err))) return s;
  whirl_modal_eigs er, e;
  memset(&er, 0, sizeof er);
  memset(&e, 0, sizeof e);
  whirl_modal_stats stats;
  memset(&stats, 0, sizeof stats);
  stats.n_dof = n;
  stats.method = (int)WHIRL_MODAL_DENSE;
  double *Dr = malloc(r * r * sizeof *Dr), *u = malloc(n * sizeof *u), *Mu = malloc(n * sizeof *Mu);
  double *yr = malloc(2 * r * sizeof *yr), *x = malloc(2 * n * sizeof *x);
  sort_key *sel = NULL;
  if (!Dr || !u || !Mu || !yr || !x) goto nomem;
  for (size_t k = 0; k < r * r; k++) Dr[k] = b->Cr[k] + opts->speed * b->Gr[k];

  /* The reduced problem: n = r, no DOF scaling (V is M-orthonormal, so
   * Vᵀ M V = I to rounding). */
  q.sys = sys;
  q.n = r;
  q.speed = opts->speed;
  if ((s = dense_to_csc(b->Mr, r, &q.M)) || (s = dense_to_csc(Dr, r, &q.D)) ||
      (s = dense_to_csc(b->Kr, r, &q.K)))
    goto lib;
  q.norm_M = csc_norm1(&q.M);
  q.norm_D = csc_norm1(&q.D);
  q.norm_K = csc_norm1(&q.K);
  q.omega_scale = (q.norm_K > 0.0 && q.norm_M > 0.0) ? sqrt(q.norm_K / q.norm_M) : p.omega_scale;
  q.symmetric = whirl_csc_nnz(&q.D) == 0 && csc_symmetric(&q.M) && csc_symmetric(&q.K);
  /* Rigid motions of the full problem in the basis coordinates c = Vᵀ M u
   * (u = S ũ physical); kept only when every one lies in span V (to 1e-8 in
   * the M-norm), else the reduced problem has no exact null space. */
  if (p.n_rigid > 0) {
    q.rigid = malloc(r * p.n_rigid * sizeof *q.rigid);
    if (!q.rigid) goto nomem;
    int inside = 1;
    for (size_t j = 0; j < p.n_rigid && inside; j++) {
      for (size_t i = 0; i < n; i++) u[i] = p.dof_scale[i] * p.rigid[j * n + i];
      whirl_csc_gemv(&sys->M, 1.0, u, 0.0, Mu);
      double *c = q.rigid + j * r, umu = 0.0;
      for (size_t i = 0; i < n; i++) umu += u[i] * Mu[i];
      double cc = 0.0;
      for (size_t k = 0; k < r; k++) {
        double acc = 0.0;
        for (size_t i = 0; i < n; i++) acc += b->V[k * n + i] * Mu[i];
        c[k] = acc;
        cc += acc * acc;
      }
      inside = umu > 0.0 && umu - cc <= 1e-8 * umu; /* ‖u - V c‖²_M = uᵀ M u - ‖c‖² */
    }
    if (inside) q.n_rigid = q.n_null = p.n_rigid;
    else {
      free(q.rigid);
      q.rigid = NULL;
    }
  }
  int sym = q.symmetric;
  s = backends[sym][0](&q, opts->n_modes, 0.0, &er, &stats, err);
  if (sym && s == WHIRL_EUNSUPPORTED) {
    whirl_error_clear(err);
    sym = 0;
    s = backends[0][0](&q, opts->n_modes, 0.0, &er, &stats, err);
  }
  if (s) goto fail;
  stats.symmetric = sym;
  stats.n_dof = n;
  /* Lift the n_modes smallest |λ| (what modal_finish selects; lifting all
   * 2r would cost O(n r²)): ũ = S⁻¹ V y in the full problem's scaled DOFs. */
  sel = malloc((er.count ? er.count : 1) * sizeof *sel);
  if (!sel) goto nomem;
  for (size_t k = 0; k < er.count; k++) {
    sel[k].k1 = cabs(er.lambda[k]);
    sel[k].k2 = 0.0;
    sel[k].idx = k;
  }
  qsort(sel, er.count, sizeof *sel, cmp_key);
  size_t n_lift = er.count;
  if (opts->n_modes > 0 && opts->n_modes < n_lift) n_lift = opts->n_modes;
  if ((s = whirl_modal_eigs_init(&e, n, n_lift))) goto lib;
  /* one product V [Re Y | Im Y] (n x 2 n_lift) */
  free(yr);
  free(x);
  yr = malloc(2 * r * (n_lift ? n_lift : 1) * sizeof *yr);
  x = malloc(2 * n * (n_lift ? n_lift : 1) * sizeof *x);
  if (!yr || !x) goto nomem;
  for (size_t kk = 0; kk < n_lift; kk++) {
    const double complex *y = er.u + sel[kk].idx * r;
    for (size_t j = 0; j < r; j++) {
      yr[2 * kk * r + j] = creal(y[j]);
      yr[(2 * kk + 1) * r + j] = cimag(y[j]);
    }
  }
  if (n_lift > 0)
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)(2 * n_lift), (int)r, 1.0, b->V,
                (int)n, yr, (int)r, 0.0, x, (int)n);
  for (size_t kk = 0; kk < n_lift; kk++) {
    double *xr = x + 2 * kk * n, *xi = xr + n;
    for (size_t i = 0; i < n; i++) {
      xr[i] /= p.dof_scale[i];
      xi[i] /= p.dof_scale[i];
    }
    if ((s = whirl_modal_eigs_push(&e, er.lambda[sel[kk].idx], xr, xi, 1.0, 1))) goto lib;
  }
  s = modal_finish(&p, &e, opts->n_modes, &stats, out, err);
  goto done;
lib:
  if (s == WHIRL_ENOMEM) goto nomem;
  s = whirl_error_set(err, s, NULL, 0, 0, "modal: projected solve failed (%s)", whirl_status_string(s));
  goto fail;
nomem:
  s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "modal: out of memory");
fail:
done:
  free(Dr);
  free(u);
  free(Mu);
  free(yr);
  free(x);
  free(sel);
  whirl_modal_eigs_free(&er);
  whirl_modal_eigs_free(&e);
  q.sys = NULL;
  problem_free(&q);
  problem_free(&p);
  return s;
}
