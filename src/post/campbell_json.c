/* whirl: Campbell results to JSON (cJSON) and CSV (include/whirl/campbell.h).
 * Writers format; they never solve.  Output depends only on the result and
 * the view, never on timing or thread count, so runs compare byte for byte. */
#include "whirl/campbell.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/units.h"

/* Output position of each branch (-1 when not kept). */
static long *out_index(const whirl_campbell *c, const whirl_campbell_view *v, size_t *n_out) {
  long *idx = malloc((c->n_branches ? c->n_branches : 1) * sizeof *idx);
  size_t m = 0;
  if (!idx) return NULL;
  for (size_t b = 0; b < c->n_branches; b++) idx[b] = (!v || !v->keep || v->keep[b]) ? (long)m++ : -1;
  *n_out = m;
  return idx;
}

static cJSON *number_or_null(double x) { return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull(); }

/* Array of one field of branch b over all speeds: 0 freq, 1 logdec, 2 zeta,
 * 3 whirl, 4 type (strings null where the branch is absent). */
static cJSON *branch_array(const whirl_campbell *c, size_t b, int field) {
  cJSON *a = cJSON_CreateArray();
  for (size_t k = 0; a && k < c->n_speeds; k++) {
    const whirl_campbell_point *p = whirl_campbell_at(c, b, k);
    int absent = isnan(p->freq_hz);
    cJSON *x;
    switch (field) {
    case 0: x = number_or_null(p->freq_hz); break;
    case 1: x = number_or_null(p->logdec); break;
    case 2: x = number_or_null(p->zeta); break;
    case 3: x = absent ? cJSON_CreateNull() : cJSON_CreateString(whirl_whirl_name(p->whirl)); break;
    default: x = absent ? cJSON_CreateNull() : cJSON_CreateString(whirl_mode_type_name(p->type)); break;
    }
    if (!x || !cJSON_AddItemToArray(a, x)) {
      cJSON_Delete(x);
      cJSON_Delete(a);
      return NULL;
    }
  }
  return a;
}

static cJSON *pair(long i, long j) {
  cJSON *a = cJSON_CreateArray();
  if (a && cJSON_AddItemToArray(a, cJSON_CreateNumber((double)i)) &&
      cJSON_AddItemToArray(a, cJSON_CreateNumber((double)j)))
    return a;
  cJSON_Delete(a);
  return NULL;
}

static int add_speed(cJSON *o, const char *key_rad, const char *key_rpm, double w) {
  return cJSON_AddNumberToObject(o, key_rad, w) &&
         (!key_rpm || cJSON_AddNumberToObject(o, key_rpm, w / WHIRL_RPM_TO_RAD_S));
}

whirl_status whirl_campbell_to_json(const whirl_campbell *c, const whirl_campbell_view *v,
                                    char **json, whirl_error *err) {
  *json = NULL;
  size_t n_out = 0;
  long *idx = out_index(c, v, &n_out);
  cJSON *root = idx ? cJSON_CreateObject() : NULL;
  int ok = root != NULL;
  cJSON *sp = ok ? cJSON_CreateDoubleArray(c->speed, (int)c->n_speeds) : NULL;
  ok = ok && sp && cJSON_AddItemToObject(root, "speeds_rad_s", sp);
  cJSON *ins = ok ? cJSON_AddArrayToObject(root, "inserted") : NULL;
  ok = ok && ins;
  for (size_t k = 0; ok && k < c->n_speeds; k++) ok = cJSON_AddItemToArray(ins, cJSON_CreateBool(c->inserted[k]));
  static const char *const fields[5] = {"freq_hz", "logdec", "zeta", "whirl", "type"};
  cJSON *modes = ok ? cJSON_AddArrayToObject(root, "modes") : NULL;
  ok = ok && modes;
  for (size_t b = 0; ok && b < c->n_branches; b++) {
    if (idx[b] < 0) continue;
    cJSON *o = cJSON_CreateObject();
    ok = o && cJSON_AddItemToArray(modes, o);
    ok = ok && cJSON_AddNumberToObject(o, "branch", (double)b);
    ok = ok && cJSON_AddStringToObject(o, "branch_type", whirl_mode_type_name(whirl_campbell_branch_type(c, b)));
    for (int f = 0; ok && f < 5; f++) {
      cJSON *a = branch_array(c, b, f);
      ok = a && cJSON_AddItemToObject(o, fields[f], a);
    }
  }
  cJSON *crit = ok ? cJSON_AddArrayToObject(root, "critical_speeds") : NULL;
  ok = ok && crit;
  for (size_t i = 0; ok && v && i < v->n_critical; i++) {
    const whirl_campbell_critical *x = &v->critical[i];
    if (x->mode >= c->n_branches || idx[x->mode] < 0) continue;
    cJSON *o = cJSON_CreateObject();
    ok = o && cJSON_AddItemToArray(crit, o);
    ok = ok && add_speed(o, "speed_rad_s", "speed_rpm", x->speed);
    ok = ok && cJSON_AddNumberToObject(o, "freq_hz", x->freq_hz);
    ok = ok && cJSON_AddNumberToObject(o, "mode", (double)idx[x->mode]);
    ok = ok && cJSON_AddNumberToObject(o, "order", x->order);
    ok = ok && cJSON_AddStringToObject(o, "whirl", whirl_whirl_name(x->whirl));
    ok = ok && cJSON_AddStringToObject(o, "type", whirl_mode_type_name(x->type));
    ok = ok && cJSON_AddBoolToObject(o, "outside_bearing_data", x->outside_bearing_data) != NULL;
  }
  cJSON *veer = ok ? cJSON_AddArrayToObject(root, "veerings") : NULL;
  ok = ok && veer;
  for (size_t i = 0; ok && i < c->n_veerings; i++) {
    const whirl_campbell_veering *x = &c->veering[i];
    if (idx[x->mode[0]] < 0 || idx[x->mode[1]] < 0) continue;
    cJSON *o = cJSON_CreateObject();
    ok = o && cJSON_AddItemToArray(veer, o);
    ok = ok && cJSON_AddItemToObject(o, "modes", pair(idx[x->mode[0]], idx[x->mode[1]]));
    ok = ok && add_speed(o, "speed_rad_s", "speed_rpm", x->speed);
    ok = ok && cJSON_AddNumberToObject(o, "gap_hz", x->gap_hz);
    ok = ok && cJSON_AddNumberToObject(o, "freq_hz", x->freq_hz);
    ok = ok && add_speed(o, "speed_lo_rad_s", NULL, x->speed_lo);
    ok = ok && add_speed(o, "speed_hi_rad_s", NULL, x->speed_hi);
    ok = ok && cJSON_AddNumberToObject(o, "mac_self", x->mac_self);
    ok = ok && cJSON_AddNumberToObject(o, "mac_cross", x->mac_cross);
  }
  cJSON *cross = ok ? cJSON_AddArrayToObject(root, "crossings") : NULL;
  ok = ok && cross;
  for (size_t i = 0; ok && i < c->n_crossings; i++) {
    const whirl_campbell_crossing *x = &c->crossing[i];
    if (idx[x->mode[0]] < 0 || idx[x->mode[1]] < 0) continue;
    cJSON *o = cJSON_CreateObject();
    ok = o && cJSON_AddItemToArray(cross, o);
    ok = ok && cJSON_AddItemToObject(o, "modes", pair(idx[x->mode[0]], idx[x->mode[1]]));
    ok = ok && add_speed(o, "speed_rad_s", "speed_rpm", x->speed);
    ok = ok && cJSON_AddNumberToObject(o, "freq_hz", x->freq_hz);
  }
  cJSON *st = ok ? cJSON_AddObjectToObject(root, "stats") : NULL;
  ok = ok && st;
  const struct {
    const char *name;
    double value;
  } stats[] = {{"speeds_requested", (double)c->stats.n_user},
               {"speeds_inserted", (double)c->stats.n_inserted},
               {"bisections", (double)c->stats.n_refine},
               {"polishing_solves", (double)c->stats.n_polish},
               {"rounds", (double)c->stats.n_rounds},
               {"unresolved_intervals", (double)c->stats.n_unresolved},
               {"budget_dropped", (double)c->stats.n_budget_hit},
               {"circular_pairs", (double)c->stats.n_circular},
               {"modes_solved_per_speed", (double)c->stats.n_solve},
               {"dofs", (double)c->stats.n_dof},
               {"full_solves", (double)c->stats.n_full_solves},
               {"reduced_solves", (double)c->stats.n_reduced_solves},
               {"reduced_rejected", (double)c->stats.n_rejected},
               {"basis_size", (double)c->stats.basis_dim},
               {"certificate_max", c->stats.cert_max}};
  for (size_t i = 0; ok && i < sizeof stats / sizeof stats[0]; i++)
    ok = cJSON_AddNumberToObject(st, stats[i].name, stats[i].value) != NULL;
  ok = ok && cJSON_AddStringToObject(st, "method", c->stats.method == WHIRL_MODAL_SPARSE ? "sparse" : "dense");
  ok = ok && cJSON_AddStringToObject(st, "solver",
                                     c->stats.solver == WHIRL_CAMPBELL_SOLVER_REDUCED ? "reduced" : "full");
  if (ok) *json = cJSON_Print(root);
  cJSON_Delete(root);
  free(idx);
  if (!*json) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory writing JSON");
  return WHIRL_OK;
}

/* ---- CSV -------------------------------------------------------------------- */

typedef struct sbuf {
  char *s;
  size_t len, cap;
  int failed;
} sbuf;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void sb_printf(sbuf *b, const char *fmt, ...) {
  if (b->failed) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(b->s ? b->s + b->len : NULL, b->s ? b->cap - b->len : 0, fmt, ap);
    va_end(ap);
    if (n < 0) {
      b->failed = 1;
      return;
    }
    if (b->s && b->len + (size_t)n < b->cap) {
      b->len += (size_t)n;
      return;
    }
    size_t cap = 2 * (b->cap + (size_t)n) + 256;
    char *s = realloc(b->s, cap);
    if (!s) {
      b->failed = 1;
      return;
    }
    b->s = s;
    b->cap = cap;
  }
}

/* Shortest text that reads back to the same double (%.17g fallback). */
static void sb_number(sbuf *b, double x) {
  char t[32];
  snprintf(t, sizeof t, "%.15g", x);
  if (strtod(t, NULL) != x) snprintf(t, sizeof t, "%.17g", x);
  sb_printf(b, "%s", t);
}

whirl_status whirl_campbell_to_csv(const whirl_campbell *c, const whirl_campbell_view *v,
                                   char **csv, whirl_error *err) {
  *csv = NULL;
  size_t n_out = 0;
  long *idx = out_index(c, v, &n_out);
  if (!idx) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory writing CSV");
  sbuf b = {0};
  sb_printf(&b, "speed_rad_s,speed_rpm,inserted");
  for (size_t j = 0; j < c->n_branches; j++)
    if (idx[j] >= 0) sb_printf(&b, ",m%ld_freq_hz,m%ld_logdec,m%ld_whirl", idx[j], idx[j], idx[j]);
  sb_printf(&b, "\n");
  for (size_t k = 0; k < c->n_speeds; k++) {
    sb_number(&b, c->speed[k]);
    sb_printf(&b, ",");
    sb_number(&b, c->speed[k] / WHIRL_RPM_TO_RAD_S);
    sb_printf(&b, ",%d", c->inserted[k] ? 1 : 0);
    for (size_t j = 0; j < c->n_branches; j++) {
      if (idx[j] < 0) continue;
      const whirl_campbell_point *p = whirl_campbell_at(c, j, k);
      if (isnan(p->freq_hz)) {
        sb_printf(&b, ",,,");
        continue;
      }
      sb_printf(&b, ",");
      sb_number(&b, p->freq_hz);
      sb_printf(&b, ",");
      if (isfinite(p->logdec)) sb_number(&b, p->logdec);
      sb_printf(&b, ",%s", whirl_whirl_name(p->whirl));
    }
    sb_printf(&b, "\n");
  }
  free(idx);
  if (b.failed) {
    free(b.s);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory writing CSV");
  }
  if (b.len && b.s[b.len - 1] == '\n') b.s[--b.len] = '\0'; /* cli_emit adds the final newline */
  *csv = b.s;
  return WHIRL_OK;
}
