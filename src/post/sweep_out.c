/* whirl: sweep results as JSON (cJSON) and CSV.  Writers only; no
 * wall-clock time in either, so a serial, threaded, MPI or resumed run of the
 * same sweep writes the same bytes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "whirl/io.h"
#include "whirl/sweep.h"

static cJSON *num(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

static const char *kind_name(whirl_sweep_kind k) { return k == WHIRL_SWEEP_CHAOS ? "chaos" : "bifurcation"; }
static const char *coord_name(whirl_sweep_coord c) {
  return c == WHIRL_SWEEP_COORD_X ? "x" : c == WHIRL_SWEEP_COORD_Y ? "y" : "r";
}
static const char *status_name(int s) {
  switch (s) {
  case WHIRL_SWEEP_PT_OK:
    return "ok";
  case WHIRL_SWEEP_PT_EVENT:
    return "event";
  case WHIRL_SWEEP_PT_FAILED:
    return "failed";
  default:
    return "pending";
  }
}

static cJSON *param_json(const whirl_sweep_param *p) {
  cJSON *o = cJSON_CreateObject();
  if (!o) return NULL;
  cJSON_AddStringToObject(o, "path", p->path);
  cJSON_AddItemToObject(o, "from", num(p->from));
  cJSON_AddItemToObject(o, "to", num(p->to));
  cJSON_AddNumberToObject(o, "n", (double)p->n);
  return o;
}

whirl_status whirl_sweep_to_json(const whirl_sweep *sw, char **json, whirl_error *err) {
  *json = NULL;
  cJSON *root = cJSON_CreateObject();
  if (!root) goto oom;
  cJSON_AddStringToObject(root, "analysis", "sweep");
  cJSON_AddStringToObject(root, "kind", kind_name(sw->kind));
  cJSON *params = cJSON_AddArrayToObject(root, "parameters");
  if (!params) goto oom;
  cJSON_AddItemToArray(params, param_json(&sw->p1));
  if (sw->p2.n) cJSON_AddItemToArray(params, param_json(&sw->p2));
  cJSON_AddNumberToObject(root, "n1", (double)sw->n1);
  cJSON_AddNumberToObject(root, "n2", (double)sw->n2);
  cJSON_AddItemToObject(root, "excitation_freq_rad_s", num(sw->excitation_freq));
  cJSON_AddItemToObject(root, "t_end_s", num(sw->t_end_used));
  cJSON_AddItemToObject(root, "discard", num(sw->discard));
  cJSON_AddItemToObject(root, "strobe_phase_rad", num(sw->strobe_phase));
  cJSON_AddNumberToObject(root, "samples_per_period", sw->samples_per_period);
  if (sw->kind == WHIRL_SWEEP_CHAOS) cJSON_AddItemToObject(root, "kappa", num(sw->kappa));
  cJSON_AddNumberToObject(root, "probe", (double)sw->probe_label);
  cJSON_AddStringToObject(root, "coordinate", coord_name(sw->coord));
  cJSON *st = cJSON_AddObjectToObject(root, "stats");
  if (!st) goto oom;
  cJSON_AddNumberToObject(st, "points", (double)(sw->n1 * sw->n2));
  cJSON_AddNumberToObject(st, "ok", (double)sw->stats.n_ok);
  cJSON_AddNumberToObject(st, "event", (double)sw->stats.n_event);
  cJSON_AddNumberToObject(st, "failed", (double)sw->stats.n_failed);
  if (sw->kind == WHIRL_SWEEP_CHAOS) cJSON_AddNumberToObject(st, "chaotic", (double)sw->stats.n_chaotic);
  cJSON_AddNumberToObject(st, "lyapunov", (double)sw->stats.n_lyapunov);
  cJSON_AddNumberToObject(st, "ida_steps", (double)sw->stats.n_steps);
  cJSON *pts = cJSON_AddArrayToObject(root, "points");
  if (!pts) goto oom;
  for (size_t j = 0; j < sw->n2; j++)
    for (size_t i = 0; i < sw->n1; i++) {
      const whirl_sweep_point *p = &sw->pt[i + sw->n1 * j];
      cJSON *o = cJSON_CreateObject();
      if (!o || !cJSON_AddItemToArray(pts, o)) {
        cJSON_Delete(o);
        goto oom;
      }
      cJSON_AddNumberToObject(o, "i", (double)i);
      if (sw->p2.n) cJSON_AddNumberToObject(o, "j", (double)j);
      cJSON_AddItemToObject(o, "p1", num(p->p1));
      if (sw->p2.n) cJSON_AddItemToObject(o, "p2", num(p->p2));
      cJSON_AddStringToObject(o, "status", status_name(p->status));
      if (sw->kind == WHIRL_SWEEP_CHAOS) {
        cJSON_AddBoolToObject(o, "chaotic_x", (p->chaotic & 1) != 0);
        cJSON_AddBoolToObject(o, "chaotic_y", (p->chaotic & 2) != 0);
        cJSON_AddItemToObject(o, "div_x_m", num(p->div[0]));
        cJSON_AddItemToObject(o, "div_y_m", num(p->div[1]));
      }
      cJSON_AddItemToObject(o, "amp_x_m", num(p->amp[0]));
      cJSON_AddItemToObject(o, "amp_y_m", num(p->amp[1]));
      cJSON_AddItemToObject(o, "mean_x_m", num(p->mean[0]));
      cJSON_AddItemToObject(o, "mean_y_m", num(p->mean[1]));
      cJSON_AddItemToObject(o, "lyapunov_1_s", num(p->lyapunov));
      cJSON_AddItemToObject(o, "t_stop_s", num(p->t_stop));
      cJSON_AddNumberToObject(o, "ida_steps", (double)p->n_steps);
      cJSON_AddNumberToObject(o, "n_poincare", (double)p->n_sec);
      if (sw->kind == WHIRL_SWEEP_BIFURCATION) {
        /* [x, y, vx, vy] per section point [m, m/s] */
        cJSON *sec = cJSON_AddArrayToObject(o, "poincare");
        if (!sec) goto oom;
        for (size_t k = 0; k < p->n_sec; k++) {
          cJSON *row = cJSON_CreateArray();
          if (!row || !cJSON_AddItemToArray(sec, row)) {
            cJSON_Delete(row);
            goto oom;
          }
          for (int d = 0; d < 4; d++) cJSON_AddItemToArray(row, num(p->sec[4 * k + (size_t)d]));
        }
      }
    }
  *json = cJSON_Print(root);
  cJSON_Delete(root);
  if (!*json) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "sweep JSON: out of memory");
  return WHIRL_OK;
oom:
  cJSON_Delete(root);
  return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "sweep JSON: out of memory");
}

/* %.10g, NaN as "nan" (deterministic) */
static void g(FILE *f, double v) {
  if (isnan(v)) fputs("nan", f);
  else fprintf(f, "%.10g", v);
}

whirl_status whirl_sweep_write_csv(const whirl_sweep *sw, const char *path, whirl_error *err) {
  whirl_atomic_file af;
  whirl_status s = whirl_atomic_open(&af, path, err);
  if (s) return s;
  FILE *f = af.fp;
  const char *p2 = sw->p2.n ? sw->p2.path : "p2";
  if (sw->kind == WHIRL_SWEEP_BIFURCATION) {
    fprintf(f, "%s,%s,k,x [m],y [m],vx [m/s],vy [m/s],status\n", sw->p1.path, p2);
    for (size_t j = 0; j < sw->n2; j++)
      for (size_t i = 0; i < sw->n1; i++) {
        const whirl_sweep_point *p = &sw->pt[i + sw->n1 * j];
        size_t n = p->n_sec ? p->n_sec : 1;
        for (size_t k = 0; k < n; k++) {
          g(f, p->p1);
          fputc(',', f);
          g(f, p->p2);
          fprintf(f, ",%zu", k);
          for (int d = 0; d < 4; d++) {
            fputc(',', f);
            g(f, p->n_sec ? p->sec[4 * k + (size_t)d] : NAN);
          }
          fprintf(f, ",%s\n", status_name(p->status));
        }
      }
  } else {
    fprintf(f, "%s,%s,status,chaotic_x,chaotic_y,amp_x [m],amp_y [m],div_x [m],div_y [m],mean_x [m],mean_y [m],"
               "lyapunov [1/s]\n",
            sw->p1.path, p2);
    for (size_t j = 0; j < sw->n2; j++)
      for (size_t i = 0; i < sw->n1; i++) {
        const whirl_sweep_point *p = &sw->pt[i + sw->n1 * j];
        g(f, p->p1);
        fputc(',', f);
        g(f, p->p2);
        fprintf(f, ",%s,%d,%d", status_name(p->status), (p->chaotic & 1) != 0, (p->chaotic & 2) != 0);
        const double v[] = {p->amp[0], p->amp[1], p->div[0], p->div[1], p->mean[0], p->mean[1], p->lyapunov};
        for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
          fputc(',', f);
          g(f, v[k]);
        }
        fputc('\n', f);
      }
  }
  if (ferror(f)) {
    whirl_atomic_abort(&af);
    return whirl_error_set(err, WHIRL_EIO, NULL, 0, 0, "%s: write failed", path);
  }
  return whirl_atomic_commit(&af, err);
}
