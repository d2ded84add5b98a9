/* whirl: the permanent-magnet ring stack as a nonlinear element
 * (include/whirl/nl_elements.h).  The physics is whirl_magnet_stack_eval
 * (magnet_stack.c); this file only maps element DOFs to the stack's relative
 * displacement and back.
 *
 * Element DOFs (x, y, z, θx, θy, θz) of the rotor node, then of the stator
 * node when there is one.  u = q_rotor - q_stator (translations only): the
 * stack force F(u) acts on the rotor and -F(u) on the stator, and with the
 * stack stiffness K = -dF/du the force Jacobian is [[-K, K], [K, -K]].  The
 * stack's tilt stiffness and its moment about the node are not modelled yet
 * (the rotor stack is taken as a point load at its node): only the masked
 * translational DOFs carry anything.
 *
 * With a table (whirl_nl_magnet_stack_set_table, include/whirl/magnet_table.h)
 * force and Jacobian come from the table's interpolant inside its envelope;
 * outside, the stack is evaluated directly (counted) or, with the EVENT
 * policy, the margin also measures the distance to the envelope boundary so
 * the transient stops there. */
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/magnet.h"
#include "whirl/magnet_table.h"
#include "whirl/nl_elements.h"

typedef struct magnet_element_params {
  whirl_magnet_stack_spec spec;
  double radial_gap; /* radial clearance between nested rotor and stator rings [m]; INFINITY when not nested */
  int two_nodes;     /* 1: the stator stack sits on a node (12 element DOFs); 0: on ground (6) */
  whirl_magnet_table *table;  /* NULL: direct evaluation */
  int table_event;            /* 1: the envelope boundary is an event (WHIRL_MAGNET_TABLE_EVENT) */
  atomic_long n_fallback;     /* evaluations outside the table's envelope (direct) */
} magnet_element_params;

static size_t magnet_states(const void *params) {
  (void)params;
  return 0;
}

/* Relative translation u = q_rotor - q_stator of the rotor stack [m]. */
static void relative_disp(const whirl_nl_point *x, int two_nodes, double u[3]) {
  for (int d = 0; d < 3; d++) u[d] = x->q[d] - (two_nodes ? x->q[6 + d] : 0.0);
}

static whirl_status magnet_force(const void *params, const whirl_nl_point *x, double *f, double *dfdq,
                                 double *dfdqd, whirl_error *err) {
  const magnet_element_params *mp = params;
  const size_t nd = mp->two_nodes ? 12 : 6;
  double u[3];
  relative_disp(x, mp->two_nodes, u);
  whirl_magnet_eval ev;
  double dFdu_t[9];
  if (mp->table && whirl_magnet_table_eval(mp->table, u, ev.f, dfdq ? dFdu_t : NULL) == 0) {
    if (dfdq)
      for (int k = 0; k < 9; k++) ev.K[k] = -dFdu_t[k];
  } else {
    if (mp->table) atomic_fetch_add_explicit(&((magnet_element_params *)mp)->n_fallback, 1, memory_order_relaxed);
    unsigned what = dfdq ? WHIRL_MAGNET_STIFFNESS : WHIRL_MAGNET_FORCE;
    whirl_status s = whirl_magnet_stack_eval(&mp->spec, u, what, &ev, err);
    if (s) return s;
  }
  memset(f, 0, nd * sizeof *f);
  for (int d = 0; d < 3; d++) {
    f[d] = ev.f[d];
    if (mp->two_nodes) f[6 + d] = -ev.f[d];
  }
  if (dfdq) {
    memset(dfdq, 0, nd * nd * sizeof *dfdq);
    /* column-major: dfdq[j * nd + i] = df_i / dq_j; dF/du = -K (row-major K[3 i + j]) */
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double dFdu = -ev.K[3 * i + j];
        dfdq[(size_t)j * nd + (size_t)i] = dFdu;
        if (mp->two_nodes) {
          dfdq[(size_t)(6 + j) * nd + (size_t)i] = -dFdu;
          dfdq[(size_t)j * nd + (size_t)(6 + i)] = -dFdu;
          dfdq[(size_t)(6 + j) * nd + (size_t)(6 + i)] = dFdu;
        }
      }
  }
  if (dfdqd) memset(dfdqd, 0, nd * nd * sizeof *dfdqd); /* magnets at rest: no velocity dependence */
  return WHIRL_OK;
}

static double magnet_margin(const void *params, const whirl_nl_point *x, const char **what) {
  const magnet_element_params *mp = params;
  double u[3];
  relative_disp(x, mp->two_nodes, u);
  if (what) *what = "magnet ring contact (radial gap closed)";
  double m = mp->radial_gap - hypot(u[0], u[1]);
  if (mp->table && mp->table_event) {
    double me = whirl_magnet_table_margin(mp->table, u);
    if (me < m) {
      if (what) *what = "left the magnet-table envelope";
      m = me;
    }
  }
  return m;
}

static void magnet_free(void *params) {
  magnet_element_params *mp = params;
  if (mp) whirl_magnet_table_free(mp->table);
  free(mp);
}

const whirl_nl_type whirl_nl_magnet_stack = {"magnet_stack", magnet_states, magnet_force, NULL, magnet_margin,
                                             magnet_free};

whirl_status whirl_nl_magnet_stack_set_table(whirl_nl_element *e, const whirl_magnet_table_opts *opts,
                                             whirl_magnet_table_info *info, whirl_error *err) {
  if (!e || e->type != &whirl_nl_magnet_stack || !e->params)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnet table: the element is not a magnet stack");
  magnet_element_params *mp = e->params;
  whirl_magnet_table *t = NULL;
  if (opts) {
    whirl_status s = whirl_magnet_table_build(&mp->spec, opts, &t, err);
    if (s) return s;
    if (info) *info = *whirl_magnet_table_get_info(t);
  }
  whirl_magnet_table_free(mp->table);
  mp->table = t;
  mp->table_event = opts && opts->outside == WHIRL_MAGNET_TABLE_EVENT;
  atomic_store(&mp->n_fallback, 0);
  return WHIRL_OK;
}

const whirl_magnet_table *whirl_nl_magnet_stack_table(const whirl_nl_element *e) {
  if (!e || e->type != &whirl_nl_magnet_stack || !e->params) return NULL;
  return ((const magnet_element_params *)e->params)->table;
}

long whirl_nl_magnet_stack_table_fallbacks(const whirl_nl_element *e) {
  if (!e || e->type != &whirl_nl_magnet_stack || !e->params) return 0;
  return atomic_load(&((magnet_element_params *)e->params)->n_fallback);
}

whirl_status whirl_nl_magnet_stack_params(const whirl_magnet_bearing *mb, void **params, whirl_error *err) {
  *params = NULL;
  magnet_element_params *mp = calloc(1, sizeof *mp);
  if (!mp) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (magnet bearing)");
  whirl_magnet_stack_spec *s = &mp->spec;
  s->rotor = (whirl_magnet_ring){mb->rotor_od, mb->rotor_id, mb->rotor_h};
  s->stator = (whirl_magnet_ring){mb->stator_od, mb->stator_id, mb->stator_h};
  s->n_rings = mb->rings;
  s->spacing = mb->spacing;
  s->Br = mb->Br;
  s->alternating = mb->alternating;
  s->offset = mb->offset;
  s->model = mb->ring_model == WHIRL_RING_SQUARE ? whirl_magnet_ring_square : whirl_magnet_ring_circular;
  s->rel_tol = mb->tol;
  if (mb->rotor_od <= mb->stator_id) mp->radial_gap = 0.5 * (mb->stator_id - mb->rotor_od);
  else if (mb->stator_od <= mb->rotor_id) mp->radial_gap = 0.5 * (mb->rotor_id - mb->stator_od);
  else mp->radial_gap = INFINITY; /* facing stacks: no radial contact */
  mp->two_nodes = mb->to != WHIRL_GROUND;
  atomic_init(&mp->n_fallback, 0);
  *params = mp;
  return WHIRL_OK;
}
