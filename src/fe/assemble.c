/* whirl: assembly of the linear system (include/whirl/system.h).
 *
 * Every stage is linear in the model size: meshing walks the rods once,
 * elements append triplets, whirl_csc_from_triplets sorts by counting, DOF
 * elimination and renumbering are single passes over the stored entries. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fe/fe_impl.h"

const whirl_fe_linear_kind whirl_fe_linear_kinds[] = {
    {"rods", whirl_fe_rod_count, whirl_fe_rod_add},
    {"masses", whirl_fe_mass_count, whirl_fe_mass_add},
    {"bearings", whirl_fe_bearing_count, whirl_fe_bearing_add},
};
const size_t whirl_fe_n_linear_kinds = sizeof whirl_fe_linear_kinds / sizeof whirl_fe_linear_kinds[0];

const whirl_fe_nl_kind whirl_fe_nl_kinds[] = {
    {"magnet_bearings", whirl_fe_magnet_count, whirl_fe_magnet_make},
    {"journal_bearings", whirl_fe_journal_count, whirl_fe_journal_make},
    {"magnetic_controls", whirl_fe_magnetic_control_count, whirl_fe_magnetic_control_make},
};
const size_t whirl_fe_n_nl_kinds = sizeof whirl_fe_nl_kinds / sizeof whirl_fe_nl_kinds[0];

whirl_status whirl_fe_add_block(whirl_triplets *t, const size_t *dof, size_t n, const double *a) {
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      whirl_status s = whirl_triplets_add(t, dof[i], dof[j], a[i + n * j]);
      if (s) return s;
    }
  return WHIRL_OK;
}

static const char *const dof_name[WHIRL_DOF_PER_NODE] = {"fx", "fy", "fz", "mx", "my", "mz"};

/* Mark every DOF that has an entry in the row or column of a. */
static void mark_used(const whirl_csc *a, unsigned char *used) {
  for (size_t j = 0; j < a->ncol; j++)
    for (whirl_index p = a->colptr[j]; p < a->colptr[j + 1]; p++) {
      used[j] = 1;
      used[a->rowind[p]] = 1;
    }
}

/* The live-DOF copy of a full-numbering matrix (eliminated DOFs have empty
 * rows and columns by construction, and the renumbering is monotone, so rows
 * stay sorted). */
static whirl_status compact(const whirl_csc *full, const long *live_of_full, const size_t *full_of_live,
                            size_t n, whirl_csc *out) {
  memset(out, 0, sizeof *out);
  size_t nnz = whirl_csc_nnz(full);
  out->nrow = out->ncol = n;
  out->colptr = calloc(n + 1, sizeof *out->colptr);
  out->rowind = malloc((nnz ? nnz : 1) * sizeof *out->rowind);
  out->val = malloc((nnz ? nnz : 1) * sizeof *out->val);
  if (!out->colptr || !out->rowind || !out->val) {
    whirl_csc_free(out);
    return WHIRL_ENOMEM;
  }
  whirl_index w = 0;
  for (size_t j = 0; j < n; j++) {
    size_t jf = full_of_live[j];
    for (whirl_index p = full->colptr[jf]; p < full->colptr[jf + 1]; p++) {
      out->rowind[w] = live_of_full[full->rowind[p]];
      out->val[w] = full->val[p];
      w++;
    }
    out->colptr[j + 1] = w;
  }
  return WHIRL_OK;
}

/* Σ a_ij over live i, j both of DOF type d: r^T A r for the unit rigid
 * motion r of type d (total mass for d = x, total polar inertia for θz). */
static double rigid_quadratic(const whirl_csc *a, const size_t *full_of_live, int d) {
  double sum = 0.0;
  for (size_t j = 0; j < a->ncol; j++) {
    if (full_of_live[j] % WHIRL_DOF_PER_NODE != (size_t)d) continue;
    for (whirl_index p = a->colptr[j]; p < a->colptr[j + 1]; p++)
      if (full_of_live[a->rowind[p]] % WHIRL_DOF_PER_NODE == (size_t)d) sum += a->val[p];
  }
  return sum;
}

/* Meshing: FE node count and the first interior node of each rod. */
whirl_status whirl_fe_mesh_rods(const whirl_model *md, size_t *rod_first_node, size_t *n_nodes,
                                size_t *n_elements, whirl_error *err) {
  size_t n = md->n_nodes, ne = 0;
  for (size_t r = 0; r < md->n_rods; r++) {
    const whirl_rod *rod = &md->rods[r];
    if (rod->divisions < 1 || rod->node[0] >= md->n_nodes || rod->node[1] >= md->n_nodes)
      return whirl_error_set(err, WHIRL_EINVAL, md->source, rod->pos.line, rod->pos.col,
                             "rod %zu: node index or divisions out of range", r + 1);
    size_t div = (size_t)rod->divisions;
    if (n > SIZE_MAX / (4 * WHIRL_DOF_PER_NODE) - div)
      return whirl_error_set(err, WHIRL_ELIMIT, md->source, rod->pos.line, rod->pos.col,
                             "rod %zu: too many divisions", r + 1);
    rod_first_node[r] = n;
    n += div - 1;
    ne += div;
  }
  *n_nodes = n;
  *n_elements = ne;
  return WHIRL_OK;
}

static void node_tables(const whirl_model *md, const size_t *rod_first_node, whirl_system *sys) {
  for (size_t i = 0; i < md->n_nodes; i++) {
    sys->node_z[i] = md->nodes[i].z;
    sys->node_label[i] = md->nodes[i].id;
  }
  for (size_t r = 0; r < md->n_rods; r++) {
    const whirl_rod *rod = &md->rods[r];
    double z0 = md->nodes[rod->node[0]].z, z1 = md->nodes[rod->node[1]].z;
    for (int k = 1; k < rod->divisions; k++) {
      size_t fe = rod_first_node[r] + (size_t)k - 1;
      sys->node_z[fe] = z0 + (z1 - z0) * k / rod->divisions;
      sys->node_label[fe] = WHIRL_NODE_GENERATED;
    }
  }
}

/* ---- rigid links --------------------------------------------------------
 * The dependency table (system.h): per slave node 6 dependent DOFs on the
 * master's DOFs.  Links that slipped past validation are refused here with
 * the link's source position: a node that is its own master, a slave of two
 * links, and chains (a slave that is also a master), whose one-level table
 * would silently drop the outer link's motion. */
enum { ROLE_NONE = 0, ROLE_MASTER = 1, ROLE_SLAVE = 2 };

static whirl_status link_error(const whirl_model *md, size_t l, whirl_error *err, const char *what, long id) {
  const whirl_rigid_link *lk = &md->rigid_links[l];
  return whirl_error_set(err, WHIRL_EINVAL, md->source, lk->pos.line, lk->pos.col, "rigid link %zu: node %ld %s",
                         l + 1, id, what);
}

static whirl_status rigid_links(const whirl_model *md, whirl_system *sys, whirl_error *err) {
  if (md->n_rigid_links == 0) return WHIRL_OK;
  size_t nn = md->n_nodes, n_slaves = 0;
  unsigned char *role = calloc(nn ? nn : 1, 1);
  size_t *owner = calloc(nn ? nn : 1, sizeof *owner); /* link of each slave / first link of each master */
  whirl_status s = WHIRL_ENOMEM;
  if (!role || !owner) goto done;
  s = WHIRL_EINVAL;
  for (size_t l = 0; l < md->n_rigid_links; l++) {
    const whirl_rigid_link *lk = &md->rigid_links[l];
    if (lk->master >= nn || lk->n_slaves == 0 || !lk->slaves) {
      whirl_error_set(err, WHIRL_EINVAL, md->source, lk->pos.line, lk->pos.col,
                      "rigid link %zu: master node index out of range or no slaves", l + 1);
      goto done;
    }
    if (role[lk->master] == ROLE_NONE) owner[lk->master] = l;
    role[lk->master] = ROLE_MASTER;
  }
  for (size_t l = 0; l < md->n_rigid_links; l++) {
    const whirl_rigid_link *lk = &md->rigid_links[l];
    for (size_t k = 0; k < lk->n_slaves; k++) {
      size_t sl = lk->slaves[k];
      if (sl >= nn) {
        whirl_error_set(err, WHIRL_EINVAL, md->source, lk->pos.line, lk->pos.col,
                        "rigid link %zu: slave %zu: node index out of range", l + 1, k + 1);
        goto done;
      }
      long id = md->nodes[sl].id;
      if (sl == lk->master) {
        link_error(md, l, err, "is its own master (a slave must be another node)", id);
        goto done;
      }
      if (role[sl] == ROLE_SLAVE) {
        const whirl_srcpos *op = &md->rigid_links[owner[sl]].pos;
        whirl_error_set(err, WHIRL_EINVAL, md->source, lk->pos.line, lk->pos.col,
                        "rigid link %zu: node %ld is already a slave of rigid link %zu (line %d): a node follows "
                        "one master",
                        l + 1, id, owner[sl] + 1, op->line);
        goto done;
      }
      if (role[sl] == ROLE_MASTER) {
        const whirl_srcpos *op = &md->rigid_links[owner[sl]].pos;
        whirl_error_set(err, WHIRL_EINVAL, md->source, lk->pos.line, lk->pos.col,
                        "rigid link %zu: slave node %ld is the master of rigid link %zu (line %d): chained links "
                        "are not supported; make every node of the rigid body a slave of one master",
                        l + 1, id, owner[sl] + 1, op->line);
        goto done;
      }
      role[sl] = ROLE_SLAVE;
      owner[sl] = l;
      n_slaves++;
    }
  }
  s = WHIRL_ENOMEM;
  sys->n_dep = WHIRL_DOF_PER_NODE * n_slaves;
  sys->dep = calloc(sys->n_dep, sizeof *sys->dep);
  sys->dep_of_full = malloc(sys->n_full * sizeof *sys->dep_of_full);
  if (!sys->dep || !sys->dep_of_full) goto done;
  for (size_t f = 0; f < sys->n_full; f++) sys->dep_of_full[f] = -1;
  size_t k = 0;
  for (size_t sl = 0; sl < nn; sl++) { /* ascending by node, so dep is ascending by full DOF */
    if (role[sl] != ROLE_SLAVE) continue;
    size_t ms = md->rigid_links[owner[sl]].master, f0 = WHIRL_DOF_PER_NODE * sl, m0 = WHIRL_DOF_PER_NODE * ms;
    double d = md->nodes[sl].z - md->nodes[ms].z; /* [m] */
    for (int dof = 0; dof < WHIRL_DOF_PER_NODE; dof++, k++) {
      whirl_dof_dep *e = &sys->dep[k];
      e->full = f0 + (size_t)dof;
      e->link = owner[sl];
      e->n_terms = 1;
      e->master[0] = m0 + (size_t)dof;
      e->coef[0] = 1.0;
      e->live[0] = e->live[1] = -1;
      /* x_s = x_m + d θy_m, y_s = y_m - d θx_m (dx/dz = θy, dy/dz = -θx) */
      if (dof == WHIRL_DOF_X && d != 0.0) {
        e->n_terms = 2;
        e->master[1] = m0 + WHIRL_DOF_TY;
        e->coef[1] = d;
      } else if (dof == WHIRL_DOF_Y && d != 0.0) {
        e->n_terms = 2;
        e->master[1] = m0 + WHIRL_DOF_TX;
        e->coef[1] = -d;
      }
      sys->dep_of_full[e->full] = (long)k;
    }
  }
  s = WHIRL_OK;
done:
  free(role);
  free(owner);
  return s;
}

/* Full DOFs and coefficients that full DOF f stands for after the
 * constraint: itself, or its master DOFs. */
size_t whirl_fe_full_terms(const whirl_system *sys, size_t f, size_t idx[2], double c[2]) {
  long k = sys->dep_of_full ? sys->dep_of_full[f] : -1;
  if (k < 0) {
    idx[0] = f;
    c[0] = 1.0;
    return 1;
  }
  const whirl_dof_dep *d = &sys->dep[k];
  size_t n = 0;
  for (int t = 0; t < d->n_terms; t++) {
    idx[n] = d->master[t];
    c[n] = d->coef[t];
    n++;
  }
  return n;
}

/* Tᵀ A T in the full numbering: each triplet on a dependent row or column is
 * replaced by its master terms, so the dependent rows and columns end up
 * empty (and are never live). */
static whirl_status constrain(whirl_triplets *t, const whirl_system *sys) {
  if (sys->n_dep == 0) return WHIRL_OK;
  whirl_triplets out;
  whirl_status s = whirl_triplets_init(&out, t->nrow, t->ncol, t->nnz + t->nnz / 2 + 16);
  if (s) return s;
  for (size_t p = 0; p < t->nnz; p++) {
    size_t ri[2], ci[2];
    double rc[2], cc[2];
    size_t nr = whirl_fe_full_terms(sys, (size_t)t->row[p], ri, rc), nc = whirl_fe_full_terms(sys, (size_t)t->col[p], ci, cc);
    for (size_t a = 0; a < nr; a++)
      for (size_t b = 0; b < nc; b++)
        if ((s = whirl_triplets_add(&out, ri[a], ci[b], rc[a] * cc[b] * t->val[p]))) {
          whirl_triplets_free(&out);
          return s;
        }
  }
  whirl_triplets_free(t);
  *t = out;
  return WHIRL_OK;
}

/* f_static = M r_g + loads (r_g: every translational DOF moves by g). */
static whirl_status static_loads(const whirl_model *md, whirl_system *sys, whirl_error *err) {
  double *rg = calloc(sys->n ? sys->n : 1, sizeof *rg);
  if (!rg) return WHIRL_ENOMEM;
  for (size_t k = 0; k < sys->n; k++) {
    size_t d = sys->full_of_live[k] % WHIRL_DOF_PER_NODE;
    if (d <= WHIRL_DOF_Z) rg[k] = md->gravity[d];
  }
  whirl_csc_gemv(&sys->M, 1.0, rg, 0.0, sys->f_static);
  free(rg);
  for (size_t l = 0; l < md->n_loads; l++) {
    const whirl_load *ld = &md->loads[l];
    if (ld->node >= md->n_nodes)
      return whirl_error_set(err, WHIRL_EINVAL, md->source, ld->pos.line, ld->pos.col,
                             "load %zu: node index out of range", l + 1);
    const double v[WHIRL_DOF_PER_NODE] = {ld->f[0], ld->f[1], ld->f[2], ld->mom[0], ld->mom[1], ld->mom[2]};
    for (int d = 0; d < WHIRL_DOF_PER_NODE; d++) {
      if (v[d] == 0.0) continue;
      size_t live[2];
      double c[2];
      /* a load at a slave node of a rigid link acts on its master (Tᵀ f) */
      size_t nt = whirl_system_dof_terms(sys, WHIRL_DOF_PER_NODE * ld->node + (size_t)d, live, c);
      if (nt == 0)
        return whirl_error_set(err, WHIRL_EINVAL, md->source, ld->pos.line, ld->pos.col,
                               "load on node %ld: %s acts on a DOF with no mass, stiffness or damping "
                               "(nothing at the node can carry it)",
                               md->nodes[ld->node].id, dof_name[d]);
      for (size_t t = 0; t < nt; t++) sys->f_static[live[t]] += c[t] * v[d];
    }
  }
  return WHIRL_OK;
}

/* Build the nonlinear elements and keep the DOFs they act on live. */
static whirl_status make_nonlinear(const whirl_fe_mesh *mesh, whirl_system *sys, unsigned char *used,
                                   whirl_error *err) {
  size_t total = 0;
  for (size_t k = 0; k < whirl_fe_n_nl_kinds; k++) total += whirl_fe_nl_kinds[k].count(mesh->model);
  if (total == 0) return WHIRL_OK;
  sys->nl = calloc(total, sizeof *sys->nl);
  if (!sys->nl) return WHIRL_ENOMEM;
  for (size_t k = 0; k < whirl_fe_n_nl_kinds; k++) {
    size_t count = whirl_fe_nl_kinds[k].count(mesh->model);
    for (size_t i = 0; i < count; i++) {
      whirl_nl_element *e = &sys->nl[sys->n_nl];
      whirl_status s = whirl_fe_nl_kinds[k].make(mesh, i, e, err);
      if (s) return s;
      sys->n_nl++;
      for (size_t d = 0; d < whirl_nl_ndof(e); d++)
        if (e->dof_mask & (1u << d)) {
          /* at a slave node of a rigid link the element acts on the master's DOFs */
          size_t idx[2];
          double c[2];
          size_t nt = whirl_fe_full_terms(sys, WHIRL_DOF_PER_NODE * e->node[d / WHIRL_DOF_PER_NODE] + d % WHIRL_DOF_PER_NODE,
                                 idx, c);
          for (size_t t = 0; t < nt; t++)
            if (c[t] != 0.0) used[idx[t]] = 1;
        }
    }
  }
  return WHIRL_OK;
}

whirl_status whirl_system_assemble(const whirl_model *model, whirl_system **out, whirl_error *err) {
  whirl_error_clear(err);
  if (!out) return WHIRL_EINVAL;
  *out = NULL;
  if (!model) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no model");
  whirl_status s = WHIRL_ENOMEM;
  whirl_triplets trip[4] = {{0}};
  whirl_csc full[4] = {{0}};
  unsigned char *used = NULL;
  size_t *rod_first_node = calloc(model->n_rods ? model->n_rods : 1, sizeof *rod_first_node);
  whirl_system *sys = calloc(1, sizeof *sys);
  if (!rod_first_node || !sys) goto fail;

  s = whirl_fe_mesh_rods(model, rod_first_node, &sys->n_nodes, &sys->n_elements, err);
  if (s) goto fail;
  s = WHIRL_ENOMEM;
  size_t nf = WHIRL_DOF_PER_NODE * sys->n_nodes;
  sys->n_full = nf;
  sys->node_z = malloc((sys->n_nodes ? sys->n_nodes : 1) * sizeof *sys->node_z);
  sys->node_label = malloc((sys->n_nodes ? sys->n_nodes : 1) * sizeof *sys->node_label);
  sys->live_of_full = malloc((nf ? nf : 1) * sizeof *sys->live_of_full);
  used = calloc(nf ? nf : 1, 1);
  if (!sys->node_z || !sys->node_label || !sys->live_of_full || !used) goto fail;
  node_tables(model, rod_first_node, sys);
  if ((s = rigid_links(model, sys, err))) goto fail;
  s = WHIRL_ENOMEM;

  /* Triplets in the full numbering (they grow on demand; this is the count of
   * nonzeros of a rod element's K or M, of a node-to-node bearing, of a disk). */
  size_t cap = 40 * sys->n_elements + 32 * model->n_bearings + 8 * model->n_masses;
  for (int k = 0; k < 4; k++)
    if ((s = whirl_triplets_init(&trip[k], nf, nf, cap))) goto fail;
  whirl_fe_target target = {&trip[0], &trip[1], &trip[2], &trip[3]};
  whirl_fe_mesh mesh = {model, rod_first_node};
  for (size_t k = 0; k < whirl_fe_n_linear_kinds; k++) {
    const whirl_fe_linear_kind *kind = &whirl_fe_linear_kinds[k];
    size_t count = kind->count(model);
    for (size_t i = 0; i < count; i++)
      if ((s = kind->add(&mesh, i, &target, err))) goto fail;
  }
  for (int k = 0; k < 4; k++) {
    if ((s = constrain(&trip[k], sys))) goto fail; /* rigid links: Tᵀ A T */
    if ((s = whirl_csc_from_triplets(&trip[k], &full[k]))) goto fail;
    whirl_triplets_free(&trip[k]);
    mark_used(&full[k], used);
  }
  if ((s = make_nonlinear(&mesh, sys, used, err))) goto fail;
  whirl_fe_speed_mark(model, sys, used); /* tabulated bearing coefficients keep their DOFs live */

  /* DOF elimination: a DOF no matrix touches carries nothing. */
  size_t n = 0;
  for (size_t f = 0; f < nf; f++) sys->live_of_full[f] = used[f] ? (long)n++ : -1;
  sys->n = n;
  s = WHIRL_ENOMEM;
  sys->full_of_live = malloc((n ? n : 1) * sizeof *sys->full_of_live);
  sys->f_static = calloc(n ? n : 1, sizeof *sys->f_static);
  if (!sys->full_of_live || !sys->f_static) goto fail;
  for (size_t f = 0; f < nf; f++)
    if (used[f]) sys->full_of_live[sys->live_of_full[f]] = f;
  for (size_t k = 0; k < sys->n_dep; k++)
    for (int t = 0; t < sys->dep[k].n_terms; t++) sys->dep[k].live[t] = sys->live_of_full[sys->dep[k].master[t]];
  whirl_csc *dst[4] = {&sys->M, &sys->C, &sys->G, &sys->K};
  for (int k = 0; k < 4; k++) {
    if ((s = compact(&full[k], sys->live_of_full, sys->full_of_live, n, dst[k]))) goto fail;
    whirl_csc_free(&full[k]);
  }

  /* speed-dependent bearing entries, at the model's operating speed (0 when not given) */
  if ((s = whirl_fe_speed_build(model, sys, model->operating.present ? model->operating.speed : 0.0))) goto fail;
  if ((s = static_loads(model, sys, err))) goto fail;
  sys->total_mass = rigid_quadratic(&sys->M, sys->full_of_live, WHIRL_DOF_X);
  sys->total_Jp = rigid_quadratic(&sys->M, sys->full_of_live, WHIRL_DOF_TZ);
  free(rod_first_node);
  free(used);
  *out = sys;
  return WHIRL_OK;

fail:
  if (s == WHIRL_ENOMEM && err && err->code == WHIRL_OK)
    whirl_error_set(err, s, NULL, 0, 0, "out of memory while assembling the system");
  for (int k = 0; k < 4; k++) {
    whirl_triplets_free(&trip[k]);
    whirl_csc_free(&full[k]);
  }
  free(rod_first_node);
  free(used);
  whirl_system_free(sys);
  return s;
}

void whirl_system_free(whirl_system *sys) {
  if (!sys) return;
  free(sys->node_z);
  free(sys->node_label);
  free(sys->live_of_full);
  free(sys->full_of_live);
  free(sys->dep);
  free(sys->dep_of_full);
  whirl_csc_free(&sys->M);
  whirl_csc_free(&sys->C);
  whirl_csc_free(&sys->G);
  whirl_csc_free(&sys->K);
  free(sys->f_static);
  whirl_fe_speed_dep_free(sys->spd);
  for (size_t k = 0; k < sys->n_nl; k++)
    if (sys->nl[k].type && sys->nl[k].type->free_params) sys->nl[k].type->free_params(sys->nl[k].params);
  free(sys->nl);
  free(sys);
}

long whirl_system_dof(const whirl_system *sys, size_t fe_node, int dof) {
  if (!sys || fe_node >= sys->n_nodes || dof < 0 || dof >= WHIRL_DOF_PER_NODE) return -1;
  return sys->live_of_full[WHIRL_DOF_PER_NODE * fe_node + (size_t)dof];
}

size_t whirl_system_dof_terms(const whirl_system *sys, size_t full, size_t live[2], double coef[2]) {
  if (!sys || full >= sys->n_full) return 0;
  long l = sys->live_of_full[full];
  if (l >= 0) {
    live[0] = (size_t)l;
    coef[0] = 1.0;
    return 1;
  }
  long k = sys->dep_of_full ? sys->dep_of_full[full] : -1;
  if (k < 0) return 0;
  const whirl_dof_dep *d = &sys->dep[k];
  size_t n = 0;
  for (int t = 0; t < d->n_terms; t++)
    if (d->live[t] >= 0 && d->coef[t] != 0.0) {
      live[n] = (size_t)d->live[t];
      coef[n] = d->coef[t];
      n++;
    }
  return n;
}

void whirl_system_fill_dependent(const whirl_system *sys, double *q_full, size_t stride) {
  for (size_t k = 0; k < sys->n_dep; k++) {
    const whirl_dof_dep *d = &sys->dep[k];
    double v = 0.0;
    for (int t = 0; t < d->n_terms; t++)
      if (d->live[t] >= 0) v += d->coef[t] * q_full[stride * d->master[t]];
    q_full[stride * d->full] = v;
  }
}

void whirl_system_expand_strided(const whirl_system *sys, const double *q_live, double *q_full, size_t stride) {
  for (size_t f = 0; f < sys->n_full; f++) q_full[stride * f] = 0.0;
  for (size_t i = 0; i < sys->n; i++) q_full[stride * sys->full_of_live[i]] = q_live[stride * i];
  whirl_system_fill_dependent(sys, q_full, stride);
}

void whirl_system_expand(const whirl_system *sys, const double *q_live, double *q_full) {
  whirl_system_expand_strided(sys, q_live, q_full, 1);
}
