/* whirl: magnetic controls (PD / Bouc-Wen active magnetic bearings) of the
 * model as nonlinear elements of the system (a row of whirl_fe_nl_kinds). */
#include <stdio.h>

#include "fe/fe_impl.h"
#include "whirl/nl_elements.h"

size_t whirl_fe_magnetic_control_count(const whirl_model *model) { return model->n_magnetic_controls; }

whirl_status whirl_fe_magnetic_control_make(const whirl_fe_mesh *mesh, size_t i, whirl_nl_element *e,
                                            whirl_error *err) {
  const whirl_model *md = mesh->model;
  const whirl_magnetic_control *mc = &md->magnetic_controls[i];
  if (mc->node >= md->n_nodes || (mc->to != WHIRL_GROUND && (mc->to < 0 || (size_t)mc->to >= md->n_nodes ||
                                                           (size_t)mc->to == mc->node)))
    return whirl_error_set(err, WHIRL_EINVAL, md->source, mc->pos.line, mc->pos.col,
                           "magnetic control %zu: node index out of range (or to == node)", i + 1);
  whirl_status s = whirl_nl_magnetic_control_params(mc, &e->params, err);
  if (s) {
    char msg[WHIRL_ERROR_MSG_MAX];
    snprintf(msg, sizeof msg, "%s", err ? err->message : "");
    return whirl_error_set(err, s, md->source, mc->pos.line, mc->pos.col, "magnetic control %zu: %.400s", i + 1, msg);
  }
  e->type = &whirl_nl_magnetic_control;
  e->n_nodes = mc->to == WHIRL_GROUND ? 1 : 2;
  e->node[0] = mc->node;
  e->node[1] = mc->to == WHIRL_GROUND ? mc->node : (size_t)mc->to;
  e->dof_mask = 0x3u | (e->n_nodes == 2 ? 0x3u << 6 : 0u); /* x, y of each attached node */
  e->pos = mc->pos;
  return WHIRL_OK;
}
