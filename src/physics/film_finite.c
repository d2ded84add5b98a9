/* whirl: finite-length journal bearing, the 2-D Reynolds equation by finite
 * differences (fluid_film.h, docs/fluid-film.md §finite).
 *
 * Equation.  With p = P p̃, P = 12 μ R²/c² [Pa s], ζ = 2z/L and
 * h̄ = 1 - ε cos θ, the Reynolds equation of fluid_film.h becomes
 *
 *     ∂/∂θ (h̄³ ∂p̃/∂θ) + (D/L)² h̄³ ∂²p̃/∂ζ² = G̃ = a sin θ - u cos θ   [1/s]
 *
 * (a = (ε ω - 2w)/2, u = ε', film_impl.h), p̃ = 0 at the ends ζ = ±1 and
 * periodic in θ.  The aligned journal makes p̃ even in ζ, so only ζ in
 * [0, 1] is solved, with ∂p̃/∂ζ = 0 at ζ = 0.
 *
 * Discretisation.  Nodes θ_i = i Δθ (i < n_theta), ζ_j = j Δζ (j < n_axial;
 * ζ = 1 is the Dirichlet end), the 5-point finite-volume stencil with h̄³
 * at the cell faces θ_{i±1/2} (exact), half cells at ζ = 0.  Each row is
 * multiplied by its cell area, so the matrix A of A p̃ = b is symmetric, has
 * a positive diagonal and non-positive off-diagonals and is weakly
 * diagonally dominant (strictly at the Dirichlet end): a nonsingular
 * M-matrix.  Ordering the θ lines 0, n-1, 1, n-2, ... turns the periodic
 * ring into a band of half-width 2 n_axial, solved by banded Cholesky
 * (LAPACK dpbtrf/dpbtrs): O(n_theta n_axial³) per factorisation.
 * Second-order accurate where p is smooth.
 *
 * Film regions.
 *   pi_film, positive_pressure: the full-film (Sommerfeld) solution, one
 *     solve; integrated over θ in [π, 2π] (= [-π, 0]; [0, π] for ω < 0) or
 *     as max(p̃, 0).
 *   reynolds: the linear complementarity problem p̃ >= 0, A p̃ - b >= 0,
 *     p̃ (A p̃ - b) = 0 (Christopherson's condition; the free boundary takes
 *     ∂p/∂n = 0, Swift-Stieber), solved exactly by the primal-dual active
 *     set method (Hintermüller, Ito & Kunisch, SIAM J. Optim. 13 (2003)
 *     865-888), which for M-matrices converges monotonically in finitely
 *     many steps from the full-film solution; one factorisation per step,
 *     started from the solution on a coarser grid (fd_field).
 *   feed_at_max_film additionally pins p̃ = 0 on the line θ = π.
 * Forces: f = -R L P ∫∫ p̃ (cos, sin) dθ dζ over ζ in [0, 1] (both halves),
 * trapezoidal rule in θ (periodic: spectrally accurate where p̃ is smooth),
 * Simpson's rule in ζ (n_axial even; exact for the short-bearing parabola,
 * whose nodal values the 3-point stencil also reproduces exactly).
 * Derivatives: central differences in film_element.c (6 more solves per
 * Jacobian). */
#include "physics/film_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Active-set iterations before giving up (each is one factorisation). */
#define FD_MAX_ACTIVE_SET_IT 500
/* Grid search limits and start (whirl_film_finite_grid). */
#define FD_GRID_MAX_THETA 4096
#define FD_GRID_MAX_AXIAL 512
#define FD_GRID_START_THETA 24
#define FD_GRID_START_AXIAL 4
/* Coarsest circumferential grid of the reynolds warm start (fd_field). */
#define FD_COARSEST_THETA 24
/* Largest band storage n (2 n_axial + 1) [doubles] (240 MB). */
#define FD_MAX_BAND 30000000.0

enum { NODE_FREE = 0, NODE_CAVITATED = 1, NODE_PINNED = 2 };

typedef struct fd_grid {
  int nt, nz;           /* intervals over 2π and over ζ in [0, 1] */
  double dth, dz, DL2;  /* Δθ [rad], Δζ [-], (D/L)² [-] */
  double *h3n, *h3f;    /* h̄³ at nodes θ_i and faces θ_{i+1/2} [-] */
  double *G;            /* G̃ at θ_i [1/s] */
  int *pos;             /* band position of θ line i */
} fd_grid;

static size_t fd_index(const fd_grid *g, int i, int j) { return (size_t)g->pos[i] * (size_t)g->nz + (size_t)j; }

/* The four stencil neighbours of node (i, j) and their couplings (the
 * positive magnitudes of the off-diagonal entries); returns the count. */
static int fd_neighbours(const fd_grid *g, int i, int j, size_t nb[4], double cf[4]) {
  const double wj = j == 0 ? 0.5 : 1.0;
  const double cth = wj * g->dz / g->dth, czz = g->DL2 * g->dth / g->dz * g->h3n[i];
  int n = 0;
  nb[n] = fd_index(g, (i + 1) % g->nt, j);
  cf[n++] = cth * g->h3f[i];
  nb[n] = fd_index(g, (i + g->nt - 1) % g->nt, j);
  cf[n++] = cth * g->h3f[(i + g->nt - 1) % g->nt];
  if (j + 1 < g->nz) {
    nb[n] = fd_index(g, i, j + 1);
    cf[n++] = czz;
  }
  if (j > 0) {
    nb[n] = fd_index(g, i, j - 1);
    cf[n++] = czz;
  }
  return n;
}

/* Diagonal of row (i, j): all couplings, including the one to the
 * Dirichlet end (j = n_axial - 1) which has no off-diagonal entry. */
static double fd_diagonal(const fd_grid *g, int i, int j) {
  const double wj = j == 0 ? 0.5 : 1.0;
  const double cth = wj * g->dz / g->dth, czz = g->DL2 * g->dth / g->dz * g->h3n[i];
  return cth * (g->h3f[i] + g->h3f[(i + g->nt - 1) % g->nt]) + czz * (j > 0 ? 2.0 : 1.0);
}

/* Right-hand side b of row (i, j) (cell area times -G̃). */
static double fd_rhs(const fd_grid *g, int i, int j) {
  return -(j == 0 ? 0.5 : 1.0) * g->dth * g->dz * g->G[i];
}

/* Solve for p̃ (band order, fd_index) with the nodes whose state is not
 * NODE_FREE held at 0. */
static whirl_status fd_solve(const fd_grid *g, const unsigned char *state, double *ab, double *p,
                             whirl_error *err) {
  const size_t n = (size_t)g->nt * (size_t)g->nz, kd = 2 * (size_t)g->nz, ldab = kd + 1;
  memset(ab, 0, n * ldab * sizeof *ab);
  for (int i = 0; i < g->nt; i++)
    for (int j = 0; j < g->nz; j++) {
      const size_t r = fd_index(g, i, j);
      if (state[r] != NODE_FREE) {
        ab[r * ldab] = 1.0;
        p[r] = 0.0;
        continue;
      }
      ab[r * ldab] = fd_diagonal(g, i, j);
      p[r] = fd_rhs(g, i, j);
      size_t nb[4];
      double cf[4];
      const int m = fd_neighbours(g, i, j, nb, cf);
      for (int q = 0; q < m; q++)
        if (nb[q] < r && state[nb[q]] == NODE_FREE) ab[(r - nb[q]) + nb[q] * ldab] = -cf[q];
    }
  lapack_int info = LAPACKE_dpbtrf(LAPACK_COL_MAJOR, 'L', (lapack_int)n, (lapack_int)kd, ab, (lapack_int)ldab);
  if (info == 0)
    info = LAPACKE_dpbtrs(LAPACK_COL_MAJOR, 'L', (lapack_int)n, (lapack_int)kd, 1, ab, (lapack_int)ldab, p,
                          (lapack_int)n);
  if (info != 0)
    return whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0,
                           "fluid film (finite): banded Cholesky failed (LAPACK info %d)", (int)info);
  return WHIRL_OK;
}

/* One active-set update (Hintermüller et al.): free nodes with p̃ < 0
 * cavitate; cavitated nodes whose multiplier λ = (A p̃ - b) < 0 are freed.
 * Returns the number of nodes that changed. */
static size_t fd_update_active_set(const fd_grid *g, unsigned char *state, const double *p) {
  const size_t n = (size_t)g->nt * (size_t)g->nz;
  double pmax = 0.0, bmax = 0.0; /* scales of p̃ and of a full cell's right-hand side */
  for (size_t r = 0; r < n; r++) pmax = fmax(pmax, fabs(p[r]));
  for (int i = 0; i < g->nt; i++) bmax = fmax(bmax, fabs(g->dth * g->dz * g->G[i]));
  /* thresholds against rounding-level chatter */
  const double ptol = 1e-13 * pmax, ltol = 1e-13 * bmax;
  size_t changed = 0;
  for (int i = 0; i < g->nt; i++)
    for (int j = 0; j < g->nz; j++) {
      const size_t r = fd_index(g, i, j);
      if (state[r] == NODE_FREE) {
        if (p[r] < -ptol) {
          state[r] = NODE_CAVITATED;
          changed++;
        }
      } else if (state[r] == NODE_CAVITATED) {
        size_t nb[4];
        double cf[4];
        const int m = fd_neighbours(g, i, j, nb, cf);
        double lambda = -fd_rhs(g, i, j);
        for (int q = 0; q < m; q++) lambda -= cf[q] * p[nb[q]];
        if (lambda < -ltol) {
          state[r] = NODE_FREE;
          changed++;
        }
      }
    }
  return changed;
}

/* One discretised problem: grid, pressure p̃ (band order), node states. */
typedef struct fd_problem {
  fd_grid g;
  double *buf;          /* h3n, h3f, G (n_theta each), then p (n nodes) */
  double *p;            /* p̃ = p / P [1/s], fd_index order */
  unsigned char *state; /* NODE_FREE / NODE_CAVITATED / NODE_PINNED, fd_index order */
} fd_problem;

static void fd_free(fd_problem *pr) {
  free(pr->buf);
  free(pr->g.pos);
  free(pr->state);
}

static whirl_status fd_setup(const whirl_film_bearing *b, const whirl_film_kin *k, int nt, int nz,
                             fd_problem *pr, whirl_error *err) {
  const size_t n = (size_t)nt * (size_t)nz;
  *pr = (fd_problem){.g = {.nt = nt, .nz = nz, .dth = 2.0 * WHIRL_FILM_PI / nt, .dz = 1.0 / nz}};
  if ((double)n * (2.0 * nz + 1.0) > FD_MAX_BAND)
    return whirl_error_set(err, WHIRL_ELIMIT, NULL, 0, 0,
                           "fluid film (finite): grid %d x %d needs more than %.0f MB of band storage",
                           nt, nz, FD_MAX_BAND * 8e-6);
  fd_grid *g = &pr->g;
  g->DL2 = (2.0 * b->R / b->L) * (2.0 * b->R / b->L);
  pr->buf = malloc((3 * (size_t)nt + n) * sizeof *pr->buf);
  g->pos = malloc((size_t)nt * sizeof *g->pos);
  pr->state = calloc(n, 1);
  if (!pr->buf || !g->pos || !pr->state) {
    fd_free(pr);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (finite film grid %d x %d)", nt, nz);
  }
  g->h3n = pr->buf;
  g->h3f = pr->buf + nt;
  g->G = pr->buf + 2 * nt;
  pr->p = pr->buf + 3 * nt;
  const double a = 0.5 * (k->eps * k->omega - 2.0 * k->w);
  for (int i = 0; i < nt; i++) {
    const double th = i * g->dth, hn = 1.0 - k->eps * cos(th), hf = 1.0 - k->eps * cos(th + 0.5 * g->dth);
    g->h3n[i] = hn * hn * hn;
    g->h3f[i] = hf * hf * hf;
    g->G[i] = a * sin(th) - k->u * cos(th);
    g->pos[i] = i < nt / 2 ? 2 * i : 2 * (nt - 1 - i) + 1;
  }
  if (b->feed_at_max_film)
    for (int j = 0; j < nz; j++) pr->state[fd_index(g, nt / 2, j)] = NODE_PINNED;
  return WHIRL_OK;
}

/* Solve the problem from its current node states: once for the full film,
 * to convergence of the active set for reynolds.  *n_it: factorisations. */
static whirl_status fd_run(const whirl_film_bearing *b, const whirl_film_kin *k, fd_problem *pr,
                           int *n_it, whirl_error *err) {
  const fd_grid *g = &pr->g;
  const size_t n = (size_t)g->nt * (size_t)g->nz, ldab = 2 * (size_t)g->nz + 1;
  double *ab = malloc(n * ldab * sizeof *ab);
  if (!ab)
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (finite film grid %d x %d)", g->nt,
                           g->nz);
  whirl_status s = WHIRL_OK;
  for (*n_it = 1;; (*n_it)++) {
    if ((s = fd_solve(g, pr->state, ab, pr->p, err))) break;
    if (b->cavitation != WHIRL_FILM_REYNOLDS || fd_update_active_set(g, pr->state, pr->p) == 0) break;
    if (*n_it >= FD_MAX_ACTIVE_SET_IT) {
      s = whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                          "fluid film (finite): cavitation active set did not settle in %d iterations "
                          "(eps = %g, grid %d x %d)",
                          FD_MAX_ACTIVE_SET_IT, k->eps, g->nt, g->nz);
      break;
    }
  }
  free(ab);
  return s;
}

/* The pressure field on an nt x nz grid.  With reynolds cavitation the
 * active set starts from the solution on the grid coarsened twice in each
 * direction that allows it (recursively): the free boundary is then nearly
 * in place and the fine grid needs few of its expensive active-set steps
 * (the result does not depend on the start, only the cost). */
static whirl_status fd_field(const whirl_film_bearing *b, const whirl_film_kin *k, int nt, int nz,
                             fd_problem *pr, int *n_it, whirl_error *err) {
  whirl_status s = fd_setup(b, k, nt, nz, pr, err);
  if (s) return s;
  const int ct = nt % 4 == 0 && nt / 2 >= FD_COARSEST_THETA, cz = nz % 2 == 0 && nz / 2 >= 2;
  if (b->cavitation == WHIRL_FILM_REYNOLDS && (ct || cz)) {
    fd_problem c;
    int c_it;
    const int ntc = ct ? nt / 2 : nt, nzc = cz ? nz / 2 : nz;
    if ((s = fd_field(b, k, ntc, nzc, &c, &c_it, err))) {
      fd_free(pr);
      return s;
    }
    for (int i = 0; i < nt; i++)
      for (int j = 0; j < nz; j++) {
        unsigned char *st = &pr->state[fd_index(&pr->g, i, j)];
        const unsigned char cs = c.state[fd_index(&c.g, ct ? i / 2 : i, cz ? j / 2 : j)];
        if (*st != NODE_PINNED && cs == NODE_CAVITATED) *st = NODE_CAVITATED;
      }
    fd_free(&c);
  }
  if ((s = fd_run(b, k, pr, n_it, err))) fd_free(pr);
  return s;
}

/* Force on an nt x nz grid. */
static whirl_status fd_force(const whirl_film_bearing *b, const whirl_film_kin *k, int nt, int nz,
                             whirl_film_pf *out, whirl_error *err) {
  fd_problem pr;
  int n_it;
  whirl_status s = fd_field(b, k, nt, nz, &pr, &n_it, err);
  if (s) return s;
  const fd_grid *g = &pr.g;
  /* weights: Simpson in ζ (1, 4, 2, ..., 4, [1 at ζ = 1 where p̃ = 0]) / 3;
   * trapezoidal in θ: periodic, or the
   * half [π, 2π] ([0, π] for ω < 0) with half weights at its ends for pi_film */
  double sr = 0.0, st = 0.0;
  for (int i = 0; i < nt; i++) {
    double wt = 1.0;
    if (b->cavitation == WHIRL_FILM_PI_FILM) {
      const int inside = k->omega < 0 ? i < nt / 2 : i > nt / 2; /* [0, π] for ω < 0 */
      wt = inside && i != 0 ? 1.0 : i == nt / 2 || i == 0 ? 0.5 : 0.0;
    }
    if (wt == 0.0) continue;
    double col = 0.0;
    for (int j = 0; j < nz; j++) {
      double pij = pr.p[fd_index(g, i, j)];
      if (b->cavitation == WHIRL_FILM_POSITIVE_PRESSURE) pij = fmax(pij, 0.0);
      col += (j == 0 ? 1.0 : j % 2 ? 4.0 : 2.0) / 3.0 * pij;
    }
    sr += wt * col * cos(i * g->dth);
    st += wt * col * sin(i * g->dth);
  }
  const double K = 12.0 * b->mu * b->R * b->R * b->R * b->L / (b->c * b->c); /* R L P [N s] */
  *out = (whirl_film_pf){0};
  out->fr = -K * g->dth * g->dz * sr;
  out->ft = -K * g->dth * g->dz * st;
  fd_free(&pr);
  return WHIRL_OK;
}

static whirl_status finite_eval(const whirl_film_bearing *b, const whirl_film_kin *k, unsigned want,
                                unsigned *done, whirl_film_pf *out, whirl_error *err) {
  (void)want;
  *done = 0; /* derivatives by central differences (film_element.c) */
  return fd_force(b, k, b->n_theta, b->n_axial, out, err);
}

const whirl_film_model whirl_film_finite_type = {"finite",
                                                 (1u << WHIRL_FILM_PI_FILM) |
                                                     (1u << WHIRL_FILM_POSITIVE_PRESSURE) |
                                                     (1u << WHIRL_FILM_REYNOLDS),
                                                 finite_eval, 0};

/* ---- grid choice --------------------------------------------------------- */

whirl_status whirl_film_finite_grid(const whirl_film_bearing *b, double eps, double tol, int *n_theta,
                                    int *n_axial, whirl_error *err) {
  whirl_status s = whirl_film_bearing_check(b, err);
  if (s) return s;
  if (!(eps > 0 && eps < 1) || !(tol >= 1e-8 && tol <= 0.5) || !n_theta || !n_axial || *n_theta < 0 ||
      *n_axial < 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film grid: need 0 < eps < 1 (got %g) and tol in [1e-8, 0.5] (got %g)",
                           eps, tol);
  /* A direction given on input (> 0) stays fixed. */
  const int fix_t = *n_theta > 0, fix_z = *n_axial > 0;
  int nt = fix_t ? *n_theta : FD_GRID_START_THETA, nz = fix_z ? *n_axial : FD_GRID_START_AXIAL;
  const whirl_film_kin k = {eps, 0.0, 0.0, 1.0}; /* static; the force is linear in ω */
  whirl_film_pf f0, ft, fz;
  if ((s = fd_force(b, &k, nt, nz, &f0, err))) return s;
  for (;;) {
    /* Richardson: for a second-order scheme the error of the coarser grid
     * is 4/3 of its difference from the grid refined once. */
    const double fmag = hypot(f0.fr, f0.ft);
    double et = 0.0, ez = 0.0;
    if (!fix_t) {
      if ((s = fd_force(b, &k, 2 * nt, nz, &ft, err))) return s;
      et = 4.0 / 3.0 * hypot(ft.fr - f0.fr, ft.ft - f0.ft) / fmag;
    }
    if (!fix_z) {
      if ((s = fd_force(b, &k, nt, 2 * nz, &fz, err))) return s;
      ez = 4.0 / 3.0 * hypot(fz.fr - f0.fr, fz.ft - f0.ft) / fmag;
    }
    if (et + ez <= tol) break;
    if (et >= ez) {
      nt *= 2;
      f0 = ft;
    } else {
      nz *= 2;
      f0 = fz;
    }
    if (nt > FD_GRID_MAX_THETA || nz > FD_GRID_MAX_AXIAL)
      return whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                             "fluid film grid: relative accuracy %g at eps = %g needs more than "
                             "%d x %d nodes",
                             tol, eps, FD_GRID_MAX_THETA, FD_GRID_MAX_AXIAL);
  }
  *n_theta = nt;
  *n_axial = nz;
  return WHIRL_OK;
}
