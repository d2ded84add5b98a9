/* whirl: journal bearings of the model as oil-film nonlinear elements of the
 * system (a row of whirl_fe_nl_kinds; the physics is src/physics/film_*.c).
 * Model entry -> whirl_film_bearing: R = D/2, the model and film-region
 * codes of model.h mapped to the film rows; element DOFs x, y of the journal
 * node (and of the housing / sleeve node). */
#include <stdio.h>
#include <string.h>

#include "fe/fe_impl.h"
#include "whirl/fluid_film.h"

size_t whirl_fe_journal_count(const whirl_model *model) { return model->n_journal_bearings; }

/* The film row of a WHIRL_JOURNAL_* code, NULL if unknown. */
static const whirl_film_model *film_model_of(int model) {
  switch (model) {
  case WHIRL_JOURNAL_SHORT: return whirl_film_short;
  case WHIRL_JOURNAL_LONG: return whirl_film_long;
  case WHIRL_JOURNAL_FINITE: return whirl_film_finite;
  case WHIRL_JOURNAL_SEED002_PRINTED: return whirl_film_seed002_printed;
  default: return NULL;
  }
}

static int film_cavitation_of(int cav, whirl_film_cavitation *out) {
  switch (cav) {
  case WHIRL_CAV_PI_FILM: *out = WHIRL_FILM_PI_FILM; return 1;
  case WHIRL_CAV_POSITIVE_PRESSURE: *out = WHIRL_FILM_POSITIVE_PRESSURE; return 1;
  case WHIRL_CAV_REYNOLDS: *out = WHIRL_FILM_REYNOLDS; return 1;
  default: return 0;
  }
}

whirl_status whirl_fe_journal_bearing(const whirl_journal_bearing *jb, whirl_film_bearing *b) {
  memset(b, 0, sizeof *b);
  b->model = film_model_of(jb->model);
  if (!b->model || !film_cavitation_of(jb->cavitation, &b->cavitation)) return WHIRL_EINVAL;
  b->R = 0.5 * jb->D;
  b->L = jb->L;
  b->c = jb->c;
  b->mu = jb->mu;
  b->eps_max = jb->eps_max;
  b->n_theta = jb->n_theta;
  b->n_axial = jb->n_axial;
  b->tol = jb->tol;
  b->feed_at_max_film = jb->feed_at_max_film;
  return WHIRL_OK;
}

whirl_status whirl_fe_journal_make(const whirl_fe_mesh *mesh, size_t i, whirl_nl_element *e, whirl_error *err) {
  const whirl_model *md = mesh->model;
  const whirl_journal_bearing *jb = &md->journal_bearings[i];
  if (jb->node >= md->n_nodes || (jb->to != WHIRL_GROUND && (jb->to < 0 || (size_t)jb->to >= md->n_nodes)))
    return whirl_error_set(err, WHIRL_EINVAL, md->source, jb->pos.line, jb->pos.col,
                           "journal bearing %zu: node index out of range", i + 1);
  whirl_film_bearing b;
  if (whirl_fe_journal_bearing(jb, &b))
    return whirl_error_set(err, WHIRL_EINVAL, md->source, jb->pos.line, jb->pos.col,
                           "journal bearing %zu: unknown model %d or cavitation %d", i + 1, jb->model,
                           jb->cavitation);
  whirl_status s = whirl_film_element_init(&b, jb->node, jb->to, e, err);
  if (s) {
    /* the film's message, with the entry's position */
    char msg[WHIRL_ERROR_MSG_MAX];
    snprintf(msg, sizeof msg, "%s", err ? err->message : "");
    return whirl_error_set(err, s, md->source, jb->pos.line, jb->pos.col, "journal bearing %zu (node %ld): %.400s",
                           i + 1, md->nodes[jb->node].id, msg);
  }
  e->pos = jb->pos;
  return WHIRL_OK;
}
