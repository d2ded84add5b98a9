/* whirl: model construction and lifetime (validation is in validate.c, the
 * YAML reader in parse.c). */
#include "whirl/model.h"

#include <stdlib.h>

#include "whirl/interp.h"
#include <string.h>

whirl_model *whirl_model_new(const char *source) {
  whirl_model *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  m->version = WHIRL_FORMAT_VERSION;
  m->source = strdup(source ? source : "<memory>");
  if (!m->source) {
    free(m);
    return NULL;
  }
  return m;
}

/* Append one element of `size` bytes to a growable array; capacity doubles
 * so n appends cost O(n).  The capacity is implied by the count: 4 for up to
 * 4 entries, then the next power of two (arrays are only ever appended to).
 * `item` may point into the array itself (re-adding an entry). */
static whirl_status push(void **array, size_t *count, const void *item, size_t size, size_t *index) {
  size_t n = *count;
  if (n == 0 || (n >= 4 && (n & (n - 1)) == 0)) { /* full */
    size_t cap = n ? 2 * n : 4;
    if (cap > ((size_t)-1) / size) return WHIRL_ENOMEM;
    const char *old = *array;
    int inside = old && (const char *)item >= old && (const char *)item < old + n * size;
    size_t offset = inside ? (size_t)((const char *)item - old) : 0;
    void *p = realloc(*array, cap * size);
    if (!p) return WHIRL_ENOMEM;
    *array = p;
    if (inside) item = (const char *)p + offset;
  }
  memcpy((char *)*array + n * size, item, size);
  if (index) *index = n;
  *count = n + 1;
  return WHIRL_OK;
}

#define WHIRL_MODEL_ADDER(fn, type, arr, cnt)                                        \
  whirl_status fn(whirl_model *m, const type *item, size_t *index) {                  \
    if (!m || !item) return WHIRL_EINVAL;                                             \
    return push((void **)&m->arr, &m->cnt, item, sizeof *item, index);                \
  }
WHIRL_MODEL_ADDER(whirl_model_add_material, whirl_material, materials, n_materials)
WHIRL_MODEL_ADDER(whirl_model_add_node, whirl_node, nodes, n_nodes)
WHIRL_MODEL_ADDER(whirl_model_add_rod, whirl_rod, rods, n_rods)
WHIRL_MODEL_ADDER(whirl_model_add_mass, whirl_mass, masses, n_masses)
WHIRL_MODEL_ADDER(whirl_model_add_unbalance, whirl_unbalance, unbalances, n_unbalances)
WHIRL_MODEL_ADDER(whirl_model_add_load, whirl_load, loads, n_loads)
WHIRL_MODEL_ADDER(whirl_model_add_magnet_bearing, whirl_magnet_bearing, magnet_bearings, n_magnet_bearings)
WHIRL_MODEL_ADDER(whirl_model_add_journal_bearing, whirl_journal_bearing, journal_bearings, n_journal_bearings)
WHIRL_MODEL_ADDER(whirl_model_add_magnetic_control, whirl_magnetic_control, magnetic_controls,
                  n_magnetic_controls)
WHIRL_MODEL_ADDER(whirl_model_add_harmonic_load, whirl_harmonic_load, harmonic_loads, n_harmonic_loads)
#undef WHIRL_MODEL_ADDER

const char *whirl_bearing_table_name(int k) {
  static const char *const names[WHIRL_BRG_NTABLES] = {"kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"};
  return k >= 0 && k < WHIRL_BRG_NTABLES ? names[k] : "?";
}

double whirl_bearing_coef(const whirl_bearing *b, int k, double speed) {
  if (b->n_speeds >= 2 && b->speeds && b->table[k])
    return whirl_interp_monotone(b->speeds, b->table[k], b->n_speeds, speed, NULL);
  const double scalar[WHIRL_BRG_NTABLES] = {b->kxx, b->kxy, b->kyx, b->kyy, b->cxx, b->cxy, b->cyx, b->cyy};
  return scalar[k];
}

static void bearing_tables_free(whirl_bearing *b) {
  free(b->speeds);
  b->speeds = NULL;
  for (int k = 0; k < WHIRL_BRG_NTABLES; k++) {
    free(b->table[k]);
    b->table[k] = NULL;
  }
}

/* b's tables as owned copies in *dst (a struct copy of b); 0 or -1 (nothing owned then). */
static int bearing_tables_dup(whirl_bearing *dst, const whirl_bearing *b) {
  *dst = *b;
  dst->speeds = NULL;
  for (int k = 0; k < WHIRL_BRG_NTABLES; k++) dst->table[k] = NULL;
  if (!b->speeds || b->n_speeds == 0) {
    dst->n_speeds = 0;
    return 0;
  }
  size_t bytes = b->n_speeds * sizeof(double);
  if (b->n_speeds > ((size_t)-1) / sizeof(double) || !(dst->speeds = malloc(bytes))) return -1;
  memcpy(dst->speeds, b->speeds, bytes);
  for (int k = 0; k < WHIRL_BRG_NTABLES; k++) {
    if (!b->table[k]) continue;
    if (!(dst->table[k] = malloc(bytes))) {
      bearing_tables_free(dst);
      return -1;
    }
    memcpy(dst->table[k], b->table[k], bytes);
  }
  return 0;
}

whirl_status whirl_model_add_bearing(whirl_model *m, const whirl_bearing *b, size_t *index) {
  if (!m || !b) return WHIRL_EINVAL;
  whirl_bearing copy;
  if (bearing_tables_dup(&copy, b)) return WHIRL_ENOMEM;
  whirl_status s = push((void **)&m->bearings, &m->n_bearings, &copy, sizeof copy, index);
  if (s) bearing_tables_free(&copy);
  return s;
}

whirl_status whirl_model_add_rigid_link(whirl_model *m, const whirl_rigid_link *link, size_t *index) {
  if (!m || !link || (link->n_slaves && !link->slaves)) return WHIRL_EINVAL;
  whirl_rigid_link copy = *link;
  copy.slaves = malloc((link->n_slaves ? link->n_slaves : 1) * sizeof *copy.slaves);
  if (!copy.slaves) return WHIRL_ENOMEM;
  if (link->n_slaves) memcpy(copy.slaves, link->slaves, link->n_slaves * sizeof *copy.slaves);
  whirl_status s = push((void **)&m->rigid_links, &m->n_rigid_links, &copy, sizeof copy, index);
  if (s) free(copy.slaves);
  return s;
}

const char *const whirl_analysis_commands[] = {"modal",     "static",  "campbell", "unbalance", "transient",
                                               "sweep",     "magnets", "report",   "balance",   NULL};

static void analysis_options_free(whirl_analysis *a) {
  for (size_t k = 0; k < a->n_options; k++) {
    free(a->options[k].key);
    free(a->options[k].value);
  }
  free(a->options);
  a->options = NULL;
  a->n_options = 0;
}

whirl_status whirl_model_add_analysis(whirl_model *m, const whirl_analysis *a, size_t *index) {
  if (!m || !a || (a->n_options && !a->options)) return WHIRL_EINVAL;
  whirl_analysis copy = *a;
  copy.n_options = 0;
  copy.options = calloc(a->n_options ? a->n_options : 1, sizeof *copy.options);
  if (!copy.options) return WHIRL_ENOMEM;
  for (size_t k = 0; k < a->n_options; k++) {
    const whirl_analysis_option *o = &a->options[k];
    whirl_analysis_option *d = &copy.options[k];
    *d = *o;
    d->key = strdup(o->key ? o->key : "");
    d->value = strdup(o->value ? o->value : "");
    copy.n_options = k + 1;
    if (!d->key || !d->value) {
      analysis_options_free(&copy);
      return WHIRL_ENOMEM;
    }
  }
  whirl_status s = push((void **)&m->analyses, &m->n_analyses, &copy, sizeof copy, index);
  if (s) analysis_options_free(&copy);
  return s;
}

/* A copy of n items of `size` bytes (NULL for none). */
static int dup_array(void **dst, const void *src, size_t n, size_t size) {
  *dst = NULL;
  if (!n) return 0;
  /* keep the capacity rule of push(): at least 4, else the next power of two */
  size_t cap = 4;
  while (cap < n) cap *= 2;
  *dst = malloc(cap * size);
  if (!*dst) return -1;
  memcpy(*dst, src, n * size);
  return 0;
}

whirl_model *whirl_model_copy(const whirl_model *m) {
  if (!m) return NULL;
  whirl_model *c = calloc(1, sizeof *c);
  if (!c) return NULL;
  *c = *m;
  c->source = NULL;
  c->title = NULL;
  c->materials = NULL;
  c->nodes = NULL;
  c->rods = NULL;
  c->masses = NULL;
  c->bearings = NULL;
  c->n_bearings = 0; /* re-added below with their tables */
  c->unbalances = NULL;
  c->loads = NULL;
  c->magnet_bearings = NULL;
  c->journal_bearings = NULL;
  c->rigid_links = NULL;
  c->magnetic_controls = NULL;
  c->harmonic_loads = NULL;
  c->n_rigid_links = 0;
  c->analyses = NULL;
  c->n_analyses = 0;
  int bad = !(c->source = strdup(m->source ? m->source : "<memory>"));
  if (m->title && !(c->title = strdup(m->title))) bad = 1;
  bad |= dup_array((void **)&c->materials, m->materials, m->n_materials, sizeof *m->materials);
  bad |= dup_array((void **)&c->nodes, m->nodes, m->n_nodes, sizeof *m->nodes);
  bad |= dup_array((void **)&c->rods, m->rods, m->n_rods, sizeof *m->rods);
  bad |= dup_array((void **)&c->masses, m->masses, m->n_masses, sizeof *m->masses);
  for (size_t i = 0; !bad && i < m->n_bearings; i++)
    bad |= whirl_model_add_bearing(c, &m->bearings[i], NULL) != WHIRL_OK;
  bad |= dup_array((void **)&c->unbalances, m->unbalances, m->n_unbalances, sizeof *m->unbalances);
  bad |= dup_array((void **)&c->loads, m->loads, m->n_loads, sizeof *m->loads);
  bad |= dup_array((void **)&c->magnet_bearings, m->magnet_bearings, m->n_magnet_bearings,
                   sizeof *m->magnet_bearings);
  bad |= dup_array((void **)&c->journal_bearings, m->journal_bearings, m->n_journal_bearings,
                   sizeof *m->journal_bearings);
  bad |= dup_array((void **)&c->magnetic_controls, m->magnetic_controls, m->n_magnetic_controls,
                   sizeof *m->magnetic_controls);
  bad |= dup_array((void **)&c->harmonic_loads, m->harmonic_loads, m->n_harmonic_loads,
                   sizeof *m->harmonic_loads);
  for (size_t i = 0; !bad && i < m->n_rigid_links; i++)
    bad |= whirl_model_add_rigid_link(c, &m->rigid_links[i], NULL) != WHIRL_OK;
  for (size_t i = 0; !bad && i < m->n_analyses; i++)
    bad |= whirl_model_add_analysis(c, &m->analyses[i], NULL) != WHIRL_OK;
  if (bad) {
    whirl_model_free(c);
    return NULL;
  }
  return c;
}

long whirl_model_find_node(const whirl_model *m, long id) {
  if (!m) return -1;
  for (size_t i = 0; i < m->n_nodes; i++)
    if (m->nodes[i].id == id) return (long)i;
  return -1;
}

void whirl_model_free(whirl_model *m) {
  if (!m) return;
  free(m->source);
  free(m->title);
  free(m->materials);
  free(m->nodes);
  free(m->rods);
  free(m->masses);
  for (size_t i = 0; i < m->n_bearings; i++) bearing_tables_free(&m->bearings[i]);
  free(m->bearings);
  free(m->unbalances);
  free(m->loads);
  free(m->magnet_bearings);
  free(m->journal_bearings);
  for (size_t i = 0; i < m->n_rigid_links; i++) free(m->rigid_links[i].slaves);
  free(m->rigid_links);
  free(m->magnetic_controls);
  free(m->harmonic_loads);
  for (size_t i = 0; i < m->n_analyses; i++) analysis_options_free(&m->analyses[i]);
  free(m->analyses);
  free(m);
}
