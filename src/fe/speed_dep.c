/* whirl: speed-dependent bearing coefficients in the assembled system
 * (include/whirl/system.h, model.h whirl_bearing tables).
 *
 * A tabulated coefficient k of bearing b contributes v_k(Ω) times a fixed
 * unit pattern to K or C: one lateral entry of the 6 x 6 node block, or for
 * a node-to-node bearing the four entries of [[B, -B], [-B, B]], each
 * reduced by the rigid-link constraint (Tᵀ A T: an entry on a slave DOF
 * becomes up to four master entries with coefficients d, -d).  Those terms
 * (matrix, live row, live column, coefficient, table) are found once; their
 * positions in K.val / C.val ("slots", one per distinct entry) keep the
 * constant part of the entry (every other element and the bearings'
 * constant coefficients), so moving to a speed is
 *     val[slot] = base[slot] + Σ_terms coef v_table(Ω)
 * in O(terms), deterministic (terms in a fixed order) and exact for
 * repeated calls.  The entries stay in the pattern even where their value
 * is 0 at some speed, so a factorisation's symbolic analysis never changes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe/fe_impl.h"
#include "whirl/interp.h"

typedef struct spd_table {
  size_t n;  /* points */
  double *x; /* speeds [rad/s] (owned) */
  double *y; /* values [N/m or N s/m] (owned) */
} spd_table;

typedef struct spd_term {
  int mat;      /* 0: K, 1: C */
  size_t row, col; /* live indexes */
  size_t table;
  double coef;  /* ±1 times the rigid-link coefficients [-, m, m^2] */
  size_t slot;  /* filled by bind */
} spd_term;

typedef struct spd_slot {
  int mat;
  size_t pos;   /* index into K.val or C.val */
  double base;  /* the entry without the tabulated terms */
} spd_slot;

struct whirl_speed_dep {
  size_t n_tables;
  spd_table *tables;
  size_t n_terms;
  spd_term *terms;
  size_t n_slots;
  spd_slot *slots;
  double lo, hi; /* common range of the tables [rad/s] */
};

void whirl_fe_speed_dep_free(struct whirl_speed_dep *d) {
  if (!d) return;
  for (size_t t = 0; t < d->n_tables; t++) {
    free(d->tables[t].x);
    free(d->tables[t].y);
  }
  free(d->tables);
  free(d->terms);
  free(d->slots);
  free(d);
}

static int is_tabulated(const whirl_bearing *b, int k) { return b->n_speeds >= 2 && b->speeds && b->table[k]; }

void whirl_fe_bearing_at(const whirl_bearing *b, double speed, double K[36], double C[36]) {
  whirl_bearing v = *b;
  double *dst[WHIRL_BRG_NTABLES] = {&v.kxx, &v.kxy, &v.kyx, &v.kyy, &v.cxx, &v.cxy, &v.cyx, &v.cyy};
  for (int k = 0; k < WHIRL_BRG_NTABLES; k++) *dst[k] = whirl_bearing_coef(b, k, speed);
  v.n_speeds = 0;
  whirl_fe_bearing(&v, K, C);
}

/* Lateral DOF pair of coefficient k: row, column in (x, y). */
static void coef_dofs(int k, int *r, int *c) {
  static const int rc[4][2] = {{WHIRL_DOF_X, WHIRL_DOF_X}, {WHIRL_DOF_X, WHIRL_DOF_Y},
                               {WHIRL_DOF_Y, WHIRL_DOF_X}, {WHIRL_DOF_Y, WHIRL_DOF_Y}};
  *r = rc[k % 4][0];
  *c = rc[k % 4][1];
}

/* The full-numbering entries (row, col, sign) of coefficient k of bearing b:
 * 1 to ground, 4 node to node.  Returns the count. */
static int unit_entries(const whirl_bearing *b, int k, size_t row[4], size_t col[4], double sign[4]) {
  int r, c;
  coef_dofs(k, &r, &c);
  size_t a = WHIRL_DOF_PER_NODE * b->node;
  if (b->to == WHIRL_GROUND) {
    row[0] = a + (size_t)r, col[0] = a + (size_t)c, sign[0] = 1.0;
    return 1;
  }
  size_t o = WHIRL_DOF_PER_NODE * (size_t)b->to, base[2] = {a, o};
  int n = 0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++, n++) {
      row[n] = base[i] + (size_t)r;
      col[n] = base[j] + (size_t)c;
      sign[n] = i == j ? 1.0 : -1.0;
    }
  return n;
}

void whirl_fe_speed_mark(const whirl_model *md, const whirl_system *sys, unsigned char *used) {
  for (size_t i = 0; i < md->n_bearings; i++) {
    const whirl_bearing *b = &md->bearings[i];
    for (int k = 0; k < WHIRL_BRG_NTABLES; k++) {
      if (!is_tabulated(b, k)) continue;
      size_t row[4], col[4];
      double sg[4];
      int ne = unit_entries(b, k, row, col, sg);
      for (int e = 0; e < ne; e++) {
        size_t f[2] = {row[e], col[e]};
        for (int rc = 0; rc < 2; rc++) {
          size_t idx[2];
          double cf[2];
          size_t nt = whirl_fe_full_terms(sys, f[rc], idx, cf);
          for (size_t t = 0; t < nt; t++)
            if (cf[t] != 0.0) used[idx[t]] = 1;
        }
      }
    }
  }
}

/* Position of (i, j) in a, or -1. */
static long csc_find(const whirl_csc *a, size_t i, size_t j) {
  if (!a->colptr || j >= a->ncol) return -1;
  whirl_index lo = a->colptr[j], hi = a->colptr[j + 1];
  while (lo < hi) {
    whirl_index mid = lo + (hi - lo) / 2;
    if ((size_t)a->rowind[mid] < i) lo = mid + 1;
    else hi = mid;
  }
  return (lo < a->colptr[j + 1] && (size_t)a->rowind[lo] == i) ? (long)lo : -1;
}

/* Add the (row, col) of every term of matrix `mat` that a lacks, as
 * explicit zeros (a rebuilt with merged columns, rows kept sorted). */
static whirl_status ensure_pattern(whirl_csc *a, const struct whirl_speed_dep *d, int mat) {
  size_t extra = 0;
  for (size_t t = 0; t < d->n_terms; t++)
    if (d->terms[t].mat == mat && csc_find(a, d->terms[t].row, d->terms[t].col) < 0) extra++;
  if (extra == 0) return WHIRL_OK;
  /* triplets of a plus the missing entries, then merged by a counting pass */
  size_t n = a->ncol, nnz = whirl_csc_nnz(a), tot = nnz + extra;
  whirl_index *cp = calloc(n + 1, sizeof *cp), *ri = malloc(tot * sizeof *ri);
  double *vv = malloc(tot * sizeof *vv);
  unsigned char *add = calloc(d->n_terms ? d->n_terms : 1, 1);
  if (!cp || !ri || !vv || !add) {
    free(cp), free(ri), free(vv), free(add);
    return WHIRL_ENOMEM;
  }
  for (size_t t = 0; t < d->n_terms; t++) {
    const spd_term *m = &d->terms[t];
    if (m->mat != mat || csc_find(a, m->row, m->col) >= 0) continue;
    /* duplicates among the missing terms: keep the first */
    int dup = 0;
    for (size_t u = 0; u < t && !dup; u++)
      dup = add[u] && d->terms[u].row == m->row && d->terms[u].col == m->col;
    if (!dup) add[t] = 1;
  }
  /* column by column: old entries and new ones merged by row */
  size_t w = 0;
  for (size_t j = 0; j < n; j++) {
    cp[j] = (whirl_index)w;
    size_t start = w;
    for (whirl_index p = a->colptr ? a->colptr[j] : 0; a->colptr && p < a->colptr[j + 1]; p++) {
      ri[w] = a->rowind[p];
      vv[w] = a->val[p];
      w++;
    }
    for (size_t t = 0; t < d->n_terms; t++)
      if (add[t] && d->terms[t].col == j) {
        ri[w] = (whirl_index)d->terms[t].row;
        vv[w] = 0.0;
        w++;
      }
    /* insertion sort of the column by row (columns are short) */
    for (size_t p = start + 1; p < w; p++) {
      whirl_index r = ri[p];
      double v = vv[p];
      size_t q = p;
      while (q > start && ri[q - 1] > r) {
        ri[q] = ri[q - 1];
        vv[q] = vv[q - 1];
        q--;
      }
      ri[q] = r;
      vv[q] = v;
    }
  }
  cp[n] = (whirl_index)w;
  free(add);
  free(a->colptr);
  free(a->rowind);
  free(a->val);
  a->colptr = cp;
  a->rowind = ri;
  a->val = vv;
  return WHIRL_OK;
}

/* Positions and base values from the current K, C (which hold the constant
 * parts on the terms' entries). */
static whirl_status bind(whirl_system *sys, struct whirl_speed_dep *d) {
  whirl_csc *mats[2] = {&sys->K, &sys->C};
  whirl_status s;
  for (int m = 0; m < 2; m++)
    if ((s = ensure_pattern(mats[m], d, m))) return s;
  free(d->slots);
  d->slots = malloc((d->n_terms ? d->n_terms : 1) * sizeof *d->slots);
  if (!d->slots) return WHIRL_ENOMEM;
  d->n_slots = 0;
  for (size_t t = 0; t < d->n_terms; t++) {
    spd_term *m = &d->terms[t];
    long pos = csc_find(mats[m->mat], m->row, m->col);
    if (pos < 0) return WHIRL_EINTERNAL;
    size_t sl = 0;
    while (sl < d->n_slots && !(d->slots[sl].mat == m->mat && d->slots[sl].pos == (size_t)pos)) sl++;
    if (sl == d->n_slots) {
      d->slots[sl] = (spd_slot){.mat = m->mat, .pos = (size_t)pos, .base = mats[m->mat]->val[pos]};
      d->n_slots++;
    }
    m->slot = sl;
  }
  return WHIRL_OK;
}

static whirl_status add_term(struct whirl_speed_dep *d, size_t *cap, spd_term t) {
  if (d->n_terms == *cap) {
    size_t nc = *cap ? 2 * *cap : 16;
    spd_term *p = realloc(d->terms, nc * sizeof *p);
    if (!p) return WHIRL_ENOMEM;
    d->terms = p;
    *cap = nc;
  }
  d->terms[d->n_terms++] = t;
  return WHIRL_OK;
}

whirl_status whirl_fe_speed_build(const whirl_model *md, whirl_system *sys, double speed) {
  size_t n_tab = 0;
  for (size_t i = 0; i < md->n_bearings; i++)
    for (int k = 0; k < WHIRL_BRG_NTABLES; k++) n_tab += is_tabulated(&md->bearings[i], k);
  sys->speed = speed;
  if (n_tab == 0) return WHIRL_OK;
  struct whirl_speed_dep *d = calloc(1, sizeof *d);
  if (!d) return WHIRL_ENOMEM;
  d->tables = calloc(n_tab, sizeof *d->tables);
  whirl_status s = WHIRL_ENOMEM;
  size_t cap = 0;
  if (!d->tables) goto fail;
  d->lo = -HUGE_VAL;
  d->hi = HUGE_VAL;
  for (size_t i = 0; i < md->n_bearings; i++) {
    const whirl_bearing *b = &md->bearings[i];
    for (int k = 0; k < WHIRL_BRG_NTABLES; k++) {
      if (!is_tabulated(b, k)) continue;
      size_t ti = d->n_tables++;
      spd_table *tb = &d->tables[ti];
      tb->n = b->n_speeds;
      tb->x = malloc(tb->n * sizeof *tb->x);
      tb->y = malloc(tb->n * sizeof *tb->y);
      if (!tb->x || !tb->y) goto fail;
      memcpy(tb->x, b->speeds, tb->n * sizeof *tb->x);
      memcpy(tb->y, b->table[k], tb->n * sizeof *tb->y);
      d->lo = fmax(d->lo, tb->x[0]);
      d->hi = fmin(d->hi, tb->x[tb->n - 1]);
      size_t row[4], col[4];
      double sg[4];
      int ne = unit_entries(b, k, row, col, sg);
      for (int e = 0; e < ne; e++) {
        size_t li[2], lj[2];
        double ci[2], cj[2];
        size_t nr = whirl_system_dof_terms(sys, row[e], li, ci), nc = whirl_system_dof_terms(sys, col[e], lj, cj);
        for (size_t a = 0; a < nr; a++)
          for (size_t c = 0; c < nc; c++)
            if ((s = add_term(d, &cap, (spd_term){.mat = k >= 4, .row = li[a], .col = lj[c], .table = ti,
                                                  .coef = sg[e] * ci[a] * cj[c]})))
              goto fail;
      }
    }
  }
  if ((s = bind(sys, d))) goto fail;
  sys->spd = d;
  whirl_system_set_speed(sys, speed);
  return WHIRL_OK;
fail:
  whirl_fe_speed_dep_free(d);
  return s ? s : WHIRL_ENOMEM;
}

whirl_status whirl_fe_speed_base(const whirl_system *sys, whirl_csc *K, whirl_csc *C) {
  const whirl_csc *src[2] = {&sys->K, &sys->C};
  whirl_csc *dst[2] = {K, C};
  for (int m = 0; m < 2; m++) {
    memset(dst[m], 0, sizeof *dst[m]);
    size_t n = src[m]->ncol, nnz = whirl_csc_nnz(src[m]);
    dst[m]->nrow = src[m]->nrow;
    dst[m]->ncol = n;
    dst[m]->colptr = malloc((n + 1) * sizeof *dst[m]->colptr);
    dst[m]->rowind = malloc((nnz ? nnz : 1) * sizeof *dst[m]->rowind);
    dst[m]->val = malloc((nnz ? nnz : 1) * sizeof *dst[m]->val);
    if (!dst[m]->colptr || !dst[m]->rowind || !dst[m]->val) {
      whirl_csc_free(K);
      whirl_csc_free(C);
      return WHIRL_ENOMEM;
    }
    if (src[m]->colptr) memcpy(dst[m]->colptr, src[m]->colptr, (n + 1) * sizeof *dst[m]->colptr);
    else memset(dst[m]->colptr, 0, (n + 1) * sizeof *dst[m]->colptr);
    if (nnz) {
      memcpy(dst[m]->rowind, src[m]->rowind, nnz * sizeof *dst[m]->rowind);
      memcpy(dst[m]->val, src[m]->val, nnz * sizeof *dst[m]->val);
    }
  }
  const struct whirl_speed_dep *d = sys->spd;
  for (size_t sl = 0; d && sl < d->n_slots; sl++) dst[d->slots[sl].mat]->val[d->slots[sl].pos] = d->slots[sl].base;
  return WHIRL_OK;
}

whirl_status whirl_fe_speed_clone(const whirl_system *from, whirl_system *to) {
  to->spd = NULL;
  to->speed = from->speed;
  const struct whirl_speed_dep *f = from->spd;
  if (!f) return WHIRL_OK;
  struct whirl_speed_dep *d = calloc(1, sizeof *d);
  if (!d) return WHIRL_ENOMEM;
  d->lo = f->lo;
  d->hi = f->hi;
  d->tables = calloc(f->n_tables, sizeof *d->tables);
  d->terms = malloc(f->n_terms * sizeof *d->terms);
  whirl_status s = WHIRL_ENOMEM;
  if (!d->tables || !d->terms) goto fail;
  for (size_t t = 0; t < f->n_tables; t++) {
    spd_table *tb = &d->tables[t];
    d->n_tables++;
    tb->n = f->tables[t].n;
    tb->x = malloc(tb->n * sizeof *tb->x);
    tb->y = malloc(tb->n * sizeof *tb->y);
    if (!tb->x || !tb->y) goto fail;
    memcpy(tb->x, f->tables[t].x, tb->n * sizeof *tb->x);
    memcpy(tb->y, f->tables[t].y, tb->n * sizeof *tb->y);
  }
  memcpy(d->terms, f->terms, f->n_terms * sizeof *d->terms);
  d->n_terms = f->n_terms;
  if ((s = bind(to, d))) goto fail;
  to->spd = d;
  whirl_system_set_speed(to, from->speed);
  return WHIRL_OK;
fail:
  whirl_fe_speed_dep_free(d);
  return s ? s : WHIRL_ENOMEM;
}

/* ---- public API (system.h) ------------------------------------------------ */

int whirl_system_speed_dependent(const whirl_system *sys) { return sys && sys->spd && sys->spd->n_tables > 0; }

size_t whirl_system_speed_range(const whirl_system *sys, double *lo, double *hi) {
  const struct whirl_speed_dep *d = sys ? sys->spd : NULL;
  if (lo) *lo = d ? d->lo : -HUGE_VAL;
  if (hi) *hi = d ? d->hi : HUGE_VAL;
  return d ? d->n_tables : 0;
}

size_t whirl_system_speed_outside(const whirl_system *sys, double speed) {
  const struct whirl_speed_dep *d = sys ? sys->spd : NULL;
  size_t n = 0;
  for (size_t t = 0; d && t < d->n_tables; t++)
    n += !(speed >= d->tables[t].x[0] && speed <= d->tables[t].x[d->tables[t].n - 1]);
  return n;
}

size_t whirl_system_speed_values(const whirl_system *sys, double speed, double *K_val, double *C_val) {
  const struct whirl_speed_dep *d = sys ? sys->spd : NULL;
  if (!d) return 0;
  double *val[2] = {K_val, C_val};
  for (size_t sl = 0; sl < d->n_slots; sl++)
    if (val[d->slots[sl].mat]) val[d->slots[sl].mat][d->slots[sl].pos] = d->slots[sl].base;
  /* one interpolation per table; tables are few, terms per table few */
  for (size_t t = 0, p = 0; t < d->n_tables; t++) {
    const spd_table *tb = &d->tables[t];
    double v = whirl_interp_monotone(tb->x, tb->y, tb->n, speed, NULL);
    for (; p < d->n_terms && d->terms[p].table == t; p++) {
      const spd_term *m = &d->terms[p];
      double *dst = val[m->mat];
      if (dst) dst[d->slots[m->slot].pos] += m->coef * v;
    }
  }
  return whirl_system_speed_outside(sys, speed);
}

size_t whirl_system_set_speed(whirl_system *sys, double speed) {
  if (!sys) return 0;
  sys->speed = speed;
  return whirl_system_speed_values(sys, speed, sys->K.val, sys->C.val);
}

whirl_status whirl_system_view_at_speed(const whirl_system *sys, double speed, whirl_system_view *v) {
  memset(v, 0, sizeof *v);
  if (!sys) return WHIRL_EINVAL;
  v->sys = *sys;
  v->sys.speed = speed;
  if (!whirl_system_speed_dependent(sys)) return WHIRL_OK;
  size_t nk = whirl_csc_nnz(&sys->K), nc = whirl_csc_nnz(&sys->C);
  v->val = malloc((nk + nc ? nk + nc : 1) * sizeof *v->val);
  if (!v->val) {
    memset(v, 0, sizeof *v);
    return WHIRL_ENOMEM;
  }
  if (nk) memcpy(v->val, sys->K.val, nk * sizeof *v->val);
  if (nc) memcpy(v->val + nk, sys->C.val, nc * sizeof *v->val);
  v->sys.K.val = v->val;
  v->sys.C.val = v->val + nk;
  whirl_system_speed_values(sys, speed, v->sys.K.val, v->sys.C.val);
  return WHIRL_OK;
}

void whirl_system_view_free(whirl_system_view *v) {
  if (!v) return;
  free(v->val);
  memset(v, 0, sizeof *v);
}

void whirl_system_speed_dforce(const whirl_system *sys, double speed, const double *q, const double *qd,
                               double *y, unsigned char *rows) {
  const struct whirl_speed_dep *d = sys ? sys->spd : NULL;
  if (!d) return;
  for (size_t t = 0, p = 0; t < d->n_tables; t++) {
    const spd_table *tb = &d->tables[t];
    double dv = 0.0;
    if (y) whirl_interp_monotone(tb->x, tb->y, tb->n, speed, &dv);
    for (; p < d->n_terms && d->terms[p].table == t; p++) {
      const spd_term *m = &d->terms[p];
      if (rows) rows[m->row] = 1;
      const double *x = m->mat ? qd : q;
      if (y && x) y[m->row] += m->coef * dv * x[m->col];
    }
  }
}
