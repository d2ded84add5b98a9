/* whirl: linear bearing (spring-damper), node to ground or node to node.
 *
 * Force on the node f = -K q - C q' (model.h), so K and C enter the system
 * matrices as given: row x of the lateral block is (kxx, kxy), row y is
 * (kyx, kyy).  Cross-coupled terms make K and C unsymmetric, which is why the
 * solvers use LU, not Cholesky.  Between two nodes a, b the relative motion
 * q_a - q_b is what the spring sees, giving [[B, -B], [-B, B]]. */
#include <string.h>

#include "fe/fe_impl.h"

/* The 6 x 6 node block: lateral 2 x 2 on (x, y), then z, θx, θy, θz. */
static void bearing_block(double B[36], double xx, double xy, double yx, double yy, double zz,
                          double tt, double tor) {
  const int n = WHIRL_FE_NODE_NDOF;
  memset(B, 0, 36 * sizeof *B);
  B[WHIRL_DOF_X + n * WHIRL_DOF_X] = xx;
  B[WHIRL_DOF_X + n * WHIRL_DOF_Y] = xy;
  B[WHIRL_DOF_Y + n * WHIRL_DOF_X] = yx;
  B[WHIRL_DOF_Y + n * WHIRL_DOF_Y] = yy;
  B[WHIRL_DOF_Z + n * WHIRL_DOF_Z] = zz;
  B[WHIRL_DOF_TX + n * WHIRL_DOF_TX] = tt;
  B[WHIRL_DOF_TY + n * WHIRL_DOF_TY] = tt;
  B[WHIRL_DOF_TZ + n * WHIRL_DOF_TZ] = tor;
}

void whirl_fe_bearing(const whirl_bearing *b, double K[36], double C[36]) {
  /* a coefficient given as a table over speed is not part of the constant block */
  double v[WHIRL_BRG_NTABLES] = {b->kxx, b->kxy, b->kyx, b->kyy, b->cxx, b->cxy, b->cyx, b->cyy};
  if (b->n_speeds >= 2 && b->speeds)
    for (int k = 0; k < WHIRL_BRG_NTABLES; k++)
      if (b->table[k]) v[k] = 0.0;
  if (K) bearing_block(K, v[0], v[1], v[2], v[3], b->kzz, b->ktt, b->ktor);
  if (C) bearing_block(C, v[4], v[5], v[6], v[7], b->czz, b->ctt, b->ctor);
}

size_t whirl_fe_bearing_count(const whirl_model *model) { return model->n_bearings; }

/* [[B, -B], [-B, B]] (12 x 12) from the 6 x 6 block B. */
static void node_to_node(const double B[36], double E[144]) {
  const int n = WHIRL_FE_NODE_NDOF, N = 2 * WHIRL_FE_NODE_NDOF;
  for (int j = 0; j < N; j++)
    for (int i = 0; i < N; i++) {
      double sign = (i < n) == (j < n) ? 1.0 : -1.0;
      E[i + N * j] = sign * B[i % n + n * (j % n)];
    }
}

whirl_status whirl_fe_bearing_add(const whirl_fe_mesh *mesh, size_t i, whirl_fe_target *t,
                                  whirl_error *err) {
  const whirl_model *md = mesh->model;
  const whirl_bearing *b = &md->bearings[i];
  int grounded = b->to == WHIRL_GROUND;
  if (b->node >= md->n_nodes || (!grounded && (b->to < 0 || (size_t)b->to >= md->n_nodes)) ||
      (!grounded && (size_t)b->to == b->node))
    return whirl_error_set(err, WHIRL_EINVAL, md->source, b->pos.line, b->pos.col,
                           "bearing %zu: node or `to` out of range (or both the same node)", i + 1);
  size_t nodes[2] = {b->node, grounded ? 0 : (size_t)b->to}, dof[WHIRL_FE_ROD_NDOF];
  size_t ndof = grounded ? WHIRL_FE_NODE_NDOF : WHIRL_FE_ROD_NDOF;
  for (size_t d = 0; d < ndof; d++)
    dof[d] = WHIRL_FE_NODE_NDOF * nodes[d / WHIRL_FE_NODE_NDOF] + d % WHIRL_FE_NODE_NDOF;
  double K[36], C[36], E[144];
  whirl_fe_bearing(b, K, C);
  const double *blocks[2] = {K, C};
  whirl_triplets *targets[2] = {t->K, t->C};
  whirl_status s = WHIRL_OK;
  for (int k = 0; k < 2 && !s; k++) {
    if (grounded) {
      s = whirl_fe_add_block(targets[k], dof, ndof, blocks[k]);
    } else {
      node_to_node(blocks[k], E);
      s = whirl_fe_add_block(targets[k], dof, ndof, E);
    }
  }
  if (s) return whirl_error_set(err, s, NULL, 0, 0, "bearing %zu: %s", i + 1, whirl_status_string(s));
  return WHIRL_OK;
}
