/* whirl: the design-review report page (include/whirl/report.h,
 * docs/report.md).  Writer only: it formats the results it is given and
 * judges them against the API 684 separation margins and the stability
 * criterion; it never solves. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "post/report_impl.h"
#include "whirl/io.h"
#include "whirl/plot.h"
#include "whirl/report.h"
#include "whirl/units.h"

#define RPM(w) ((w) / WHIRL_RPM_TO_RAD_S)
#define UNDAMPED_LOGDEC 1e-6 /* |logdec| below this: an undamped mode, neither stable nor unstable [-] */
#define PEAK_MATCH_REL 0.05  /* a response peak within 5 % of a critical speed gives that critical its AF */

/* ---- model totals ---------------------------------------------------------- */

void whirl_model_totals_compute(const whirl_model *m, whirl_model_totals *t) {
  memset(t, 0, sizeof *t);
  if (!m) return;
  double zmin = HUGE_VAL, zmax = -HUGE_VAL;
  for (size_t i = 0; i < m->n_nodes; i++) {
    zmin = fmin(zmin, m->nodes[i].z);
    zmax = fmax(zmax, m->nodes[i].z);
  }
  t->length = m->n_nodes ? zmax - zmin : 0.0;
  /* pass 1: mass and centre; pass 2: transverse inertia about the centre */
  double mz = 0.0;
  for (int pass = 0; pass < 2; pass++) {
    for (size_t i = 0; i < m->n_rods; i++) {
      const whirl_rod *r = &m->rods[i];
      double rho = m->materials[r->material].rho, z0 = m->nodes[r->node[0]].z, z1 = m->nodes[r->node[1]].z;
      int d = r->divisions > 0 ? r->divisions : 1;
      double h = (z1 - z0) / d;
      for (int j = 0; j < d; j++) {
        double s = (j + 0.5) / d, od = r->od[0] + s * (r->od[1] - r->od[0]), id = r->id[0] + s * (r->id[1] - r->id[0]);
        double A = WHIRL_PI / 4.0 * (od * od - id * id), Ia = WHIRL_PI / 64.0 * (od * od * od * od - id * id * id * id);
        double me = (rho * A + r->added_mass) * h, zc = z0 + (j + 0.5) * h;
        if (pass == 0) {
          t->mass += me;
          t->shaft_mass += me;
          mz += me * zc;
          t->Ip += 2.0 * rho * Ia * h; /* polar moment of area = 2 I */
          t->n_elements++;
        } else {
          t->It += rho * Ia * h + me * h * h / 12.0 + me * (zc - t->z_cg) * (zc - t->z_cg);
        }
      }
    }
    for (size_t i = 0; i < m->n_masses; i++) {
      const whirl_mass *ms = &m->masses[i];
      double z = m->nodes[ms->node].z;
      if (pass == 0) {
        t->mass += ms->m;
        mz += ms->m * z;
        t->Ip += ms->Jp;
      } else {
        t->It += ms->Jt + ms->m * (z - t->z_cg) * (z - t->z_cg);
      }
    }
    if (pass == 0) t->z_cg = t->mass > 0.0 ? mz / t->mass : 0.0;
  }
}

/* ---- verdict ------------------------------------------------------------------ */

typedef enum chk { CHK_NA = 0, CHK_PASS, CHK_WARN, CHK_FAIL } chk;
static const char *chk_name(chk c) {
  static const char *const n[] = {"not judged", "pass", "remark", "fail"};
  return n[c];
}

typedef struct check {
  const char *name;
  chk state;
  char text[600];
} check;

/* Output index of each kept branch (-1 dropped), as in the JSON and the plot labels. */
static long *branch_index(const whirl_campbell *c, const whirl_campbell_view *v) {
  long *idx = malloc((c->n_branches ? c->n_branches : 1) * sizeof *idx);
  if (!idx) return NULL;
  long k = 0;
  for (size_t b = 0; b < c->n_branches; b++) idx[b] = (!v || !v->keep || v->keep[b]) ? k++ : -1;
  return idx;
}

static int in_range(const whirl_operating_range *op, double w) { return !op || (w >= op->min && w <= op->max); }

/* Minimum log decrement of branch b over the operating range (all speeds
 * without one); NAN when the branch has no point there. */
static double branch_min_logdec(const whirl_campbell *c, size_t b, const whirl_operating_range *op, double *at) {
  double dmin = NAN;
  *at = NAN;
  for (size_t k = 0; k < c->n_speeds; k++) {
    const whirl_campbell_point *p = whirl_campbell_at(c, b, k);
    if (isnan(p->logdec) || !in_range(op, c->speed[k])) continue;
    if (isnan(dmin) || p->logdec < dmin) {
      dmin = p->logdec;
      *at = c->speed[k];
    }
  }
  return dmin;
}

/* The critical speed's AF: that of the nearest response peak within
 * PEAK_MATCH_REL, else NAN (API 684 then takes the largest margins). */
static double critical_af(const whirl_report_input *in, double speed) {
  double af = NAN, best = HUGE_VAL;
  for (size_t i = 0; in->peaks && i < in->peaks->n; i++) {
    double d = fabs(in->peaks->peak[i].speed - speed);
    if (d <= PEAK_MATCH_REL * speed && d < best) {
      best = d;
      af = in->peaks->peak[i].af;
    }
  }
  return af;
}

static void judge_critical(const whirl_report_input *in, const whirl_campbell_critical *cr, whirl_peak *pk) {
  memset(pk, 0, sizeof *pk);
  pk->speed = cr->speed;
  pk->af = critical_af(in, cr->speed);
  pk->n1 = pk->n2 = NAN;
  if (in->operating) whirl_api684_judge(pk, in->operating);
  else {
    pk->sm_actual = pk->sm_required = NAN;
    pk->verdict = WHIRL_VERDICT_NONE;
  }
}

static void check_stability(const whirl_report_input *in, check *c) {
  c->name = "Stability (log decrement of every mode)";
  double dmin = HUGE_VAL, at = NAN;
  long which = -1;
  size_t n_undamped = 0, n = 0;
  const char *src = NULL;
  if (in->campbell) {
    long *idx = branch_index(in->campbell, in->campbell_view);
    if (!idx) return;
    src = in->operating ? "Campbell branches over the operating range" : "Campbell branches over the computed speeds";
    for (size_t b = 0; b < in->campbell->n_branches; b++) {
      if (idx[b] < 0 || whirl_campbell_branch_type(in->campbell, b) == WHIRL_MODE_RIGID) continue;
      double w, d = branch_min_logdec(in->campbell, b, in->operating, &w);
      if (isnan(d)) continue;
      n++;
      if (fabs(d) <= UNDAMPED_LOGDEC) n_undamped++;
      else if (d < dmin) {
        dmin = d;
        at = w;
        which = idx[b];
      }
    }
    free(idx);
  } else if (in->modes) {
    src = "modes at the analysis speed";
    for (size_t k = 0; k < in->modes->n_modes; k++) {
      const whirl_mode *md = &in->modes->mode[k];
      if (md->type == WHIRL_MODE_RIGID) continue;
      n++;
      if (fabs(md->logdec) <= UNDAMPED_LOGDEC) n_undamped++;
      else if (md->logdec < dmin) {
        dmin = md->logdec;
        at = in->modes->speed;
        which = (long)k;
      }
    }
  } else {
    snprintf(c->text, sizeof c->text, "no modes were computed");
    return;
  }
  if (n == 0) {
    snprintf(c->text, sizeof c->text, "no flexible modes in the %s", src);
    return;
  }
  if (n_undamped == n) {
    snprintf(c->text, sizeof c->text,
             "all %zu modes of the %s are undamped (log decrement 0): the model has no damping, so stability "
             "cannot be judged", n, src);
    return;
  }
  if (dmin < 0.0) {
    c->state = CHK_FAIL;
    snprintf(c->text, sizeof c->text, "unstable: mode %ld has log decrement %.3g at %.6g rpm (%s)", which, dmin,
             RPM(at), src);
  } else if (dmin < WHIRL_REPORT_LOGDEC_MIN || n_undamped) {
    c->state = CHK_WARN;
    if (dmin < WHIRL_REPORT_LOGDEC_MIN)
      snprintf(c->text, sizeof c->text,
               "stable, but mode %ld is lightly damped: log decrement %.3g at %.6g rpm, below %.2g (API 617 "
               "Level II acceptance)%s (%s)",
               which, dmin, RPM(at), WHIRL_REPORT_LOGDEC_MIN,
               n_undamped ? "; some modes are undamped" : "", src);
    else
      snprintf(c->text, sizeof c->text,
               "stable (smallest log decrement %.3g, mode %ld), but %zu of %zu modes are undamped (%s)", dmin, which,
               n_undamped, n, src);
  } else {
    c->state = CHK_PASS;
    snprintf(c->text, sizeof c->text, "stable: smallest log decrement %.3g (mode %ld at %.6g rpm) >= %.2g (%s)",
             dmin, which, RPM(at), WHIRL_REPORT_LOGDEC_MIN, src);
  }
}

static void check_criticals(const whirl_report_input *in, check *c) {
  c->name = "Separation margins of the critical speeds (API 684, from the Campbell diagram)";
  if (!in->campbell) {
    snprintf(c->text, sizeof c->text, "no Campbell diagram: %s", in->campbell_skip ? in->campbell_skip : "not computed");
    return;
  }
  if (!in->operating) {
    snprintf(c->text, sizeof c->text, "no operating speed range given, so the margins are not judged");
    return;
  }
  const whirl_campbell_view *v = in->campbell_view;
  size_t n = v ? v->n_critical : 0, n_fail = 0;
  double worst = HUGE_VAL, worst_speed = NAN;
  for (size_t i = 0; i < n; i++) {
    whirl_peak pk;
    judge_critical(in, &v->critical[i], &pk);
    if (pk.verdict == WHIRL_VERDICT_FAIL) {
      n_fail++;
      if (pk.sm_actual - pk.sm_required < worst) {
        worst = pk.sm_actual - pk.sm_required;
        worst_speed = pk.speed;
      }
    }
  }
  if (n == 0) {
    c->state = CHK_PASS;
    snprintf(c->text, sizeof c->text, "no critical speed in the computed range %.6g..%.6g rpm",
             RPM(in->campbell->speed[0]), RPM(in->campbell->speed[in->campbell->n_speeds - 1]));
  } else if (n_fail) {
    c->state = CHK_FAIL;
    snprintf(c->text, sizeof c->text, "%zu of %zu critical speeds lack the required margin (worst at %.6g rpm, %.1f "
             "points short)", n_fail, n, RPM(worst_speed), -worst);
  } else {
    c->state = CHK_PASS;
    snprintf(c->text, sizeof c->text, "all %zu critical speeds have the required margin", n);
  }
}

static void check_peaks(const whirl_report_input *in, check *c) {
  c->name = "Unbalance response peaks (API 684 amplification factor and separation margin)";
  if (!in->response) {
    snprintf(c->text, sizeof c->text, "no unbalance response: %s", in->response_skip ? in->response_skip : "not computed");
    return;
  }
  if (!in->operating) {
    snprintf(c->text, sizeof c->text, "no operating speed range given, so the margins are not judged");
    return;
  }
  size_t n = in->peaks ? in->peaks->n : 0, n_fail = 0;
  for (size_t i = 0; i < n; i++) n_fail += in->peaks->peak[i].verdict == WHIRL_VERDICT_FAIL;
  if (n == 0) {
    c->state = CHK_PASS;
    snprintf(c->text, sizeof c->text, "no resonance peak in the response sweep");
  } else if (n_fail) {
    c->state = CHK_FAIL;
    snprintf(c->text, sizeof c->text, "%zu of %zu peaks fail their separation margin", n_fail, n);
  } else {
    c->state = CHK_PASS;
    snprintf(c->text, sizeof c->text, "all %zu peaks pass their separation margin", n);
  }
}

/* ---- page pieces ---------------------------------------------------------------- */

static const char *STYLE =
    "body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#222;line-height:1.4}"
    "h1{font-size:1.6em;margin-bottom:0.2em}h2{border-bottom:2px solid #34495e;padding-bottom:2px;margin-top:1.6em}"
    "table{border-collapse:collapse;margin:0.5em 0;font-size:0.9em}"
    "th,td{border:1px solid #bbb;padding:3px 7px;text-align:right}th{background:#eef1f4}"
    "td.l,th.l{text-align:left}.pass{background:#d5f5e3}.fail{background:#fadbd8}.remark{background:#fcf3cf}"
    ".na{background:#eeeeee}.skip{color:#7b241c;font-style:italic}"
    ".verdict{font-size:1.3em;font-weight:bold;padding:0.4em 0.8em;display:inline-block;border:2px solid #555}"
    "figure{margin:0.5em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}"
    ".shapes{display:flex;flex-wrap:wrap;gap:8px}.shapes img{width:360px}"
    "caption{caption-side:bottom;text-align:left;font-size:0.85em;color:#555;padding-top:3px}"
    ".small{font-size:0.85em;color:#555}";

static const char *chk_class(chk c) {
  static const char *const n[] = {"na", "pass", "remark", "fail"};
  return n[c];
}

static void skipped(rbuf *b, const char *what, const char *why) {
  rb_put(b, "<p class=\"skip\">");
  rb_escape(b, what);
  rb_put(b, " skipped: ");
  rb_escape(b, why ? why : "not computed");
  rb_put(b, "</p>\n");
}

/* "%.4g" or "–" for non-finite values. */
static void num(rbuf *b, const char *fmt, double v) {
  if (isfinite(v)) rb_printf(b, fmt, v + 0.0); /* + 0.0: no "-0" */
  else if (v == HUGE_VAL) rb_put(b, "&#x221e;");
  else rb_put(b, "&#x2013;");
}

static whirl_status embed(rbuf *b, whirl_plot *p, const char *alt, const char *cls, whirl_error *err) {
  char *svg = NULL;
  size_t n = 0;
  whirl_status s = whirl_plot_svg(p, &svg, &n, err);
  if (s) return s;
  rb_printf(b, "<img%s%s%s alt=\"", cls ? " class=\"" : "", cls ? cls : "", cls ? "\"" : "");
  rb_escape(b, alt);
  rb_put(b, "\" src=\"data:image/svg+xml;base64,");
  rb_base64(b, (const unsigned char *)svg, n);
  rb_put(b, "\">\n");
  free(svg);
  return WHIRL_OK;
}

static const char *node_name(const whirl_system *sys, size_t node, char *buf, size_t n) {
  if (sys->node_label[node] == WHIRL_NODE_GENERATED) snprintf(buf, n, "mesh z=%.4g m", sys->node_z[node]);
  else snprintf(buf, n, "%ld", sys->node_label[node]);
  return buf;
}

static void section_summary(rbuf *b, const whirl_report_input *in) {
  const whirl_model *m = in->model;
  whirl_model_totals t;
  whirl_model_totals_compute(m, &t);
  rb_put(b, "<section id=\"summary\"><h2>1. Model</h2>\n<table><tbody>\n");
  rb_put(b, "<tr><th class=\"l\">title</th><td class=\"l\">");
  rb_escape(b, m->title ? m->title : "(none)");
  rb_put(b, "</td></tr>\n<tr><th class=\"l\">file</th><td class=\"l\">");
  rb_escape(b, in->model_path ? in->model_path : m->source);
  rb_put(b, "</td></tr>\n");
  rb_printf(b, "<tr><th class=\"l\">nodes (model / FE)</th><td class=\"l\">%zu / %zu</td></tr>\n", m->n_nodes,
            in->sys->n_nodes);
  rb_printf(b, "<tr><th class=\"l\">rods / Timoshenko elements</th><td class=\"l\">%zu / %zu</td></tr>\n", m->n_rods,
            t.n_elements);
  rb_printf(b, "<tr><th class=\"l\">live degrees of freedom</th><td class=\"l\">%zu</td></tr>\n", in->sys->n);
  rb_printf(b,
            "<tr><th class=\"l\">lumped masses / bearings / magnet bearings / journal bearings</th><td class=\"l\">%zu / "
            "%zu / %zu / %zu</td></tr>\n",
            m->n_masses, m->n_bearings, m->n_magnet_bearings, m->n_journal_bearings);
  rb_printf(b, "<tr><th class=\"l\">unbalances / static loads</th><td class=\"l\">%zu / %zu</td></tr>\n",
            m->n_unbalances, m->n_loads);
  rb_printf(b, "<tr><th class=\"l\">gravity [m/s&#xb2;]</th><td class=\"l\">(%g, %g, %g)</td></tr>\n", m->gravity[0],
            m->gravity[1], m->gravity[2]);
  rb_printf(b, "<tr><th class=\"l\">length [m]</th><td class=\"l\">%.6g</td></tr>\n", t.length);
  rb_printf(b, "<tr><th class=\"l\">total mass [kg]</th><td class=\"l\">%.6g (shaft %.6g, lumped %.6g)</td></tr>\n",
            t.mass, t.shaft_mass, t.mass - t.shaft_mass);
  rb_printf(b, "<tr><th class=\"l\">centre of mass z [m]</th><td class=\"l\">%.6g</td></tr>\n", t.z_cg);
  rb_printf(b, "<tr><th class=\"l\">polar moment of inertia I<sub>p</sub> [kg m&#xb2;]</th><td class=\"l\">%.6g</td></tr>\n",
            t.Ip);
  rb_printf(b,
            "<tr><th class=\"l\">transverse moment of inertia about the centre of mass I<sub>t</sub> [kg m&#xb2;]</th>"
            "<td class=\"l\">%.6g</td></tr>\n", t.It);
  rb_put(b, "</tbody><caption>Totals from the rod sections (each element with its mid-length section) and the lumped "
            "masses; the assembled mass matrix gives ");
  rb_printf(b, "%.6g kg and I<sub>p</sub> = %.6g kg m&#xb2;.</caption></table>\n", in->sys->total_mass, in->sys->total_Jp);

  if (m->n_masses) {
    rb_put(b, "<table><thead><tr><th>mass</th><th>node</th><th>z [m]</th><th>m [kg]</th><th>J<sub>t</sub> [kg m&#xb2;]</th>"
              "<th>J<sub>p</sub> [kg m&#xb2;]</th></tr></thead><tbody>\n");
    for (size_t i = 0; i < m->n_masses; i++) {
      const whirl_mass *ms = &m->masses[i];
      rb_printf(b, "<tr><td>%zu</td><td>%ld</td><td>%.6g</td><td>%.6g</td><td>%.6g</td><td>%.6g</td></tr>\n", i + 1,
                m->nodes[ms->node].id, m->nodes[ms->node].z, ms->m, ms->Jt, ms->Jp);
    }
    rb_put(b, "</tbody></table>\n");
  }
  if (m->n_bearings) {
    rb_put(b, "<table><thead><tr><th>bearing</th><th>node</th><th>to</th><th>k<sub>xx</sub> [N/m]</th>"
              "<th>k<sub>yy</sub> [N/m]</th><th>k<sub>xy</sub> / k<sub>yx</sub> [N/m]</th><th>c<sub>xx</sub> [N s/m]</th>"
              "<th>c<sub>yy</sub> [N s/m]</th><th>c<sub>xy</sub> / c<sub>yx</sub> [N s/m]</th><th>k<sub>zz</sub> [N/m]</th>"
              "</tr></thead><tbody>\n");
    for (size_t i = 0; i < m->n_bearings; i++) {
      const whirl_bearing *br = &m->bearings[i];
      rb_printf(b, "<tr><td>B%zu</td><td>%ld</td>", i + 1, m->nodes[br->node].id);
      if (br->to == WHIRL_GROUND) rb_put(b, "<td>ground</td>");
      else rb_printf(b, "<td>%ld</td>", m->nodes[br->to].id);
      rb_printf(b, "<td>%.4g</td><td>%.4g</td><td>%.4g / %.4g</td><td>%.4g</td><td>%.4g</td><td>%.4g / %.4g</td>"
                   "<td>%.4g</td></tr>\n",
                br->kxx, br->kyy, br->kxy, br->kyx, br->cxx, br->cyy, br->cxy, br->cyx, br->kzz);
    }
    rb_put(b, "</tbody></table>\n");
  }
  if (m->n_journal_bearings) {
    static const char *const jname[] = {"short", "long", "finite", "seed002_printed"};
    rb_put(b, "<table><thead><tr><th>journal bearing</th><th>node</th><th>model</th><th>D [m]</th><th>L [m]</th>"
              "<th>c [m]</th><th>&#x3bc; [Pa s]</th></tr></thead><tbody>\n");
    for (size_t i = 0; i < m->n_journal_bearings; i++) {
      const whirl_journal_bearing *jb = &m->journal_bearings[i];
      rb_printf(b, "<tr><td>JB%zu</td><td>%ld</td><td>%s</td><td>%.4g</td><td>%.4g</td><td>%.4g</td><td>%.4g</td></tr>\n",
                i + 1, m->nodes[jb->node].id, (jb->model >= 0 && jb->model < 4) ? jname[jb->model] : "?", jb->D, jb->L,
                jb->c, jb->mu);
    }
    rb_put(b, "</tbody></table>\n");
  }
  if (m->n_unbalances) {
    rb_put(b, "<table><thead><tr><th>unbalance</th><th>node</th><th>me [kg m]</th><th>me [g mm]</th>"
              "<th>phase [deg]</th></tr></thead><tbody>\n");
    for (size_t i = 0; i < m->n_unbalances; i++) {
      const whirl_unbalance *u = &m->unbalances[i];
      rb_printf(b, "<tr><td>%zu</td><td>%ld</td><td>%.4g</td><td>%.4g</td><td>%.4g</td></tr>\n", i + 1,
                m->nodes[u->node].id, u->me, u->me * 1e6, u->phase * 180.0 / WHIRL_PI);
    }
    rb_put(b, "</tbody></table>\n");
  }
  rb_put(b, "</section>\n");
}

static whirl_status section_rotor(rbuf *b, const whirl_report_input *in, whirl_error *err) {
  char *svg = NULL;
  whirl_status s = whirl_rotor_drawing_svg(in->model, 1000.0, &svg, err);
  if (s) return s;
  rb_put(b, "<section id=\"rotor\"><h2>2. Rotor</h2>\n<figure>\n");
  rb_put(b, svg);
  rb_put(b, "<figcaption class=\"small\">Shaft profile (rods, bores lighter), disks drawn as the solid disk with the "
            "lumped m, J<sub>p</sub>, J<sub>t</sub> (a circle: a point mass), linear bearings B (springs; a wedge: axial "
            "only), magnet bearings MB (rotor rings orange, stator rings red), journal bearings JB, unbalances "
            "&#x2609;.</figcaption></figure></section>\n");
  free(svg);
  return WHIRL_OK;
}

static void section_modes(rbuf *b, const whirl_report_input *in) {
  rb_put(b, "<section id=\"modes\"><h2>3. Modes</h2>\n");
  const whirl_modes *md = in->modes;
  if (!md) {
    skipped(b, "The modal analysis was", in->modes_skip);
    rb_put(b, "</section>\n");
    return;
  }
  rb_printf(b, "<p>Damped modes at %.6g rpm (%.6g rad/s), %zu live DOF, %s solver.</p>\n", RPM(md->speed), md->speed,
            md->stats.n_dof, md->stats.method == WHIRL_MODAL_SPARSE ? "sparse (ARPACK)" : "dense (LAPACK)");
  rb_put(b, "<table><thead><tr><th>mode</th><th>f<sub>d</sub> [Hz]</th><th>f<sub>d</sub> [rpm]</th>"
            "<th>&#x3c9;<sub>n</sub> [rad/s]</th><th>&#x3b6; [-]</th><th>log dec [-]</th><th class=\"l\">whirl</th>"
            "<th class=\"l\">type</th></tr></thead><tbody>\n");
  for (size_t k = 0; k < md->n_modes; k++) {
    const whirl_mode *m = &md->mode[k];
    rb_printf(b, "<tr><td>%zu</td><td>%.6g</td><td>%.6g</td><td>%.6g</td><td>", k, m->freq_hz + 0.0, m->freq_hz * 60.0 + 0.0,
              m->wn + 0.0);
    num(b, "%.4g", m->zeta);
    rb_put(b, "</td><td>");
    num(b, "%.4g", m->logdec);
    rb_printf(b, "</td><td class=\"l\">%s</td><td class=\"l\">%s</td></tr>\n", whirl_whirl_name(m->whirl),
              whirl_mode_type_name(m->type));
  }
  rb_put(b, "</tbody></table></section>\n");
}

/* z-order of the FE nodes. */
static int cmp_z_ctx_less(const double *z, size_t a, size_t c) { return z[a] < z[c]; }

static whirl_status section_shapes(rbuf *b, const whirl_report_input *in, whirl_error *err) {
  rb_put(b, "<section id=\"shapes\"><h2>4. Mode shapes</h2>\n");
  const whirl_modes *md = in->modes;
  const whirl_system *sys = in->sys;
  if (!md) {
    skipped(b, "The mode shapes were", in->modes_skip);
    rb_put(b, "</section>\n");
    return WHIRL_OK;
  }
  size_t nn = sys->n_nodes, want = in->n_shape_plots ? in->n_shape_plots : 6;
  size_t *order = malloc((nn ? nn : 1) * sizeof *order);
  double *z = malloc((nn ? nn : 1) * sizeof *z), *y = malloc((nn ? nn : 1) * sizeof *y);
  if (!order || !z || !y) {
    free(order);
    free(z);
    free(y);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory");
  }
  /* insertion sort by z: n log n is not needed for a drawing of a few hundred nodes */
  for (size_t i = 0; i < nn; i++) {
    size_t j = i;
    while (j > 0 && cmp_z_ctx_less(sys->node_z, i, order[j - 1])) {
      order[j] = order[j - 1];
      j--;
    }
    order[j] = i;
  }
  for (size_t i = 0; i < nn; i++) z[i] = sys->node_z[order[i]];
  rb_put(b, "<p>Normalised deflected shapes along the shaft at the modal speed.  Lateral modes: the orbit's semi-major "
            "axis at each node, signed by its phase relative to the node of largest motion (so nodal points show as sign "
            "changes); axial and torsional modes: z and &#x3b8;<sub>z</sub>.  Dotted lines: bearings.</p>\n"
            "<div class=\"shapes\">\n");
  whirl_status s = WHIRL_OK;
  size_t drawn = 0;
  for (size_t k = 0; k < md->n_modes && drawn < want && !s; k++) {
    const whirl_mode *m = &md->mode[k];
    if (m->type == WHIRL_MODE_RIGID) continue;
    const double complex *q = md->shape + k * md->n_full;
    int dof = m->type == WHIRL_MODE_AXIAL ? WHIRL_DOF_Z : m->type == WHIRL_MODE_TORSIONAL ? WHIRL_DOF_TZ : -1;
    /* reference node: largest motion in the plotted measure */
    size_t ref = 0;
    double best = -1.0;
    for (size_t i = 0; i < nn; i++) {
      double a = dof >= 0 ? cabs(q[6 * i + (size_t)dof])
                          : cabs(q[6 * i]) * cabs(q[6 * i]) + cabs(q[6 * i + 1]) * cabs(q[6 * i + 1]);
      if (a > best) {
        best = a;
        ref = i;
      }
    }
    double ymax = 0.0;
    for (size_t i = 0; i < nn; i++) {
      size_t n = order[i];
      double v;
      if (dof >= 0) v = creal(q[6 * n + (size_t)dof] * conj(q[6 * ref + (size_t)dof]));
      else {
        whirl_orbit o;
        whirl_orbit_from_xy(q[6 * n], q[6 * n + 1], &o);
        double sgn = creal(conj(q[6 * ref]) * q[6 * n] + conj(q[6 * ref + 1]) * q[6 * n + 1]);
        v = (sgn < 0 ? -1.0 : 1.0) * o.major;
      }
      y[i] = v;
      ymax = fmax(ymax, fabs(v));
    }
    for (size_t i = 0; i < nn; i++) y[i] = ymax > 0.0 ? y[i] / ymax : 0.0;
    whirl_plot *p = whirl_plot_new(300, 190, 1);
    if (!p) {
      s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory");
      break;
    }
    char title[160];
    snprintf(title, sizeof title, "mode %zu: %.4g Hz, %s %s, log dec %.3g", k, m->freq_hz, whirl_whirl_name(m->whirl),
             whirl_mode_type_name(m->type), m->logdec);
    s = whirl_plot_title(p, title);
    if (!s) s = whirl_plot_axes(p, 0, "z [m]", "normalised deflection [-]", WHIRL_PLOT_GRID);
    if (!s) s = whirl_plot_limits(p, 0, NAN, NAN, -1.1, 1.1);
    whirl_plot_style zero = {.color = whirl_plot_rgb(0.5, 0.5, 0.5), .width = 0.6};
    if (!s) s = whirl_plot_abline(p, 0, 0.0, 0.0, &zero);
    whirl_plot_style bst = {.color = whirl_plot_rgb(0.08, 0.35, 0.2), .width = 0.8, .dash = WHIRL_PLOT_DOTTED};
    for (size_t i = 0; i < in->model->n_bearings && !s; i++)
      s = whirl_plot_vline(p, 0, in->model->nodes[in->model->bearings[i].node].z, &bst);
    for (size_t i = 0; i < in->model->n_magnet_bearings && !s; i++)
      s = whirl_plot_vline(p, 0, in->model->nodes[in->model->magnet_bearings[i].node].z, &bst);
    for (size_t i = 0; i < in->model->n_journal_bearings && !s; i++)
      s = whirl_plot_vline(p, 0, in->model->nodes[in->model->journal_bearings[i].node].z, &bst);
    whirl_plot_style ln = {.color = whirl_plot_palette(0), .width = 1.6, .marker = nn <= 60 ? WHIRL_PLOT_MARKER_CIRCLE : 0,
                           .marker_size = 3};
    if (!s) s = whirl_plot_line(p, 0, z, y, nn, &ln);
    if (s && !err->code) whirl_error_set(err, s, NULL, 0, 0, "could not build a mode-shape plot");
    if (!s) s = embed(b, p, title, NULL, err);
    whirl_plot_free(p);
    drawn++;
  }
  free(order);
  free(z);
  free(y);
  if (s) return s;
  rb_put(b, "</div>\n");
  if (drawn == 0) rb_put(b, "<p class=\"skip\">No flexible modes to draw (all computed modes are rigid-body modes).</p>\n");
  rb_put(b, "</section>\n");
  return WHIRL_OK;
}

static whirl_status add_operating_band(whirl_plot *p, int panel, const whirl_report_input *in) {
  if (!in->operating) return WHIRL_OK;
  return whirl_plot_band(p, panel, WHIRL_PLOT_X, RPM(in->operating->min), RPM(in->operating->max),
                         (whirl_rgba){0.95, 0.77, 0.06, 0.25}, panel == 0 ? "operating range" : NULL);
}

static whirl_status section_campbell(rbuf *b, const whirl_report_input *in, whirl_error *err) {
  rb_put(b, "<section id=\"campbell\"><h2>5. Campbell diagram</h2>\n");
  const whirl_campbell *c = in->campbell;
  if (!c) {
    skipped(b, "The Campbell diagram was", in->campbell_skip);
    rb_put(b, "</section>\n");
    return WHIRL_OK;
  }
  const whirl_campbell_view *v = in->campbell_view;
  rb_printf(b, "<p>%zu speeds from %.6g to %.6g rpm (%zu requested, %zu inserted by tracking refinement and polishing), "
               "%zu branches solved.  Branches are tracked by the modal assurance criterion of their shapes; critical "
               "speeds are the intersections of forward (and mixed) branches with the excitation lines.</p>\n",
            c->n_speeds, RPM(c->speed[0]), RPM(c->speed[c->n_speeds - 1]), c->stats.n_user, c->stats.n_inserted,
            c->n_branches);
  whirl_plot *p = NULL;
  whirl_campbell_plot_opts po = {.color = WHIRL_CAMPBELL_COLOR_WHIRL, .title = in->model->title, .width = 640, .height = 620};
  whirl_status s = whirl_campbell_figure(c, v, &po, &p, err);
  if (!s) s = add_operating_band(p, 0, in);
  if (!s) s = add_operating_band(p, 1, in);
  if (s && !err->code) whirl_error_set(err, s, NULL, 0, 0, "could not build the Campbell plot");
  if (!s) s = embed(b, p, "Campbell diagram and log decrement against speed", NULL, err);
  whirl_plot_free(p);
  if (s) return s;
  long *idx = branch_index(c, v);
  if (!idx) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory");
  size_t nv = 0, nx = 0;
  for (size_t i = 0; i < c->n_veerings; i++) nv += idx[c->veering[i].mode[0]] >= 0 && idx[c->veering[i].mode[1]] >= 0;
  for (size_t i = 0; i < c->n_crossings; i++)
    nx += idx[c->crossing[i].mode[0]] >= 0 && idx[c->crossing[i].mode[1]] >= 0;
  if (nv) {
    rb_put(b, "<table><thead><tr><th>veering</th><th>modes</th><th>speed [rpm]</th><th>minimum gap [Hz]</th>"
              "<th>frequency [Hz]</th><th>MAC self / cross [-]</th></tr></thead><tbody>\n");
    size_t k = 0;
    for (size_t i = 0; i < c->n_veerings; i++) {
      const whirl_campbell_veering *w = &c->veering[i];
      if (idx[w->mode[0]] < 0 || idx[w->mode[1]] < 0) continue;
      rb_printf(b, "<tr><td>%zu</td><td>m%ld, m%ld</td><td>%.6g</td><td>%.4g</td><td>%.5g</td><td>%.3f / %.3f</td></tr>\n",
                ++k, idx[w->mode[0]], idx[w->mode[1]], RPM(w->speed), w->gap_hz, w->freq_hz, w->mac_self, w->mac_cross);
    }
    rb_put(b, "</tbody><caption>Veerings: two branches approach and repel while their shapes exchange (shaded in the "
              "diagram).</caption></table>\n");
  } else {
    rb_put(b, "<p>No veering between the drawn branches.</p>\n");
  }
  if (nx) {
    rb_put(b, "<table><thead><tr><th>crossing</th><th>modes</th><th>speed [rpm]</th><th>frequency [Hz]</th></tr></thead>"
              "<tbody>\n");
    size_t k = 0;
    for (size_t i = 0; i < c->n_crossings; i++) {
      const whirl_campbell_crossing *x = &c->crossing[i];
      if (idx[x->mode[0]] < 0 || idx[x->mode[1]] < 0) continue;
      rb_printf(b, "<tr><td>%zu</td><td>m%ld, m%ld</td><td>%.6g</td><td>%.5g</td></tr>\n", ++k, idx[x->mode[0]],
                idx[x->mode[1]], RPM(x->speed), x->freq_hz);
    }
    rb_put(b, "</tbody></table>\n");
  }
  if (c->stats.n_unresolved)
    rb_printf(b, "<p class=\"skip\">%zu speed intervals stayed ambiguous at the refinement limit.</p>\n",
              c->stats.n_unresolved);
  free(idx);
  rb_put(b, "</section>\n");
  return WHIRL_OK;
}

static void section_critical(rbuf *b, const whirl_report_input *in) {
  rb_put(b, "<section id=\"critical\"><h2>6. Critical speeds and separation margins</h2>\n");
  const whirl_campbell *c = in->campbell;
  if (!c) {
    skipped(b, "The critical speeds were", in->campbell_skip);
    rb_put(b, "</section>\n");
    return;
  }
  const whirl_campbell_view *v = in->campbell_view;
  if (in->operating)
    rb_printf(b, "<p>Operating range %.6g..%.6g rpm (%s).  API 684: the required margin depends on the amplification "
                 "factor AF of the resonance, taken from the unbalance-response peak within %.0f %% of the critical "
                 "speed; without one the largest margins apply (16 %% below, 26 %% above).</p>\n",
              RPM(in->operating->min), RPM(in->operating->max), in->operating_source ? in->operating_source : "given",
              100 * PEAK_MATCH_REL);
  else
    rb_put(b, "<p class=\"skip\">No operating speed range: the margins are not judged (give one in the model's "
              "<code>operating</code> section or with <code>--operating MIN:MAX</code>).</p>\n");
  size_t n = v ? v->n_critical : 0;
  if (n == 0) {
    rb_printf(b, "<p>No critical speed in the computed range %.6g..%.6g rpm.</p></section>\n", RPM(c->speed[0]),
              RPM(c->speed[c->n_speeds - 1]));
    return;
  }
  long *idx = branch_index(c, v);
  rb_put(b, "<table><thead><tr><th>speed [rpm]</th><th>speed [rad/s]</th><th>order</th><th>branch</th>"
            "<th class=\"l\">whirl</th><th class=\"l\">type</th><th>AF [-]</th><th class=\"l\">side</th>"
            "<th>SM required [%]</th><th>SM actual [%]</th><th class=\"l\">verdict</th></tr></thead><tbody>\n");
  for (size_t i = 0; i < n; i++) {
    const whirl_campbell_critical *cr = &v->critical[i];
    whirl_peak pk;
    judge_critical(in, cr, &pk);
    const char *cls = pk.verdict == WHIRL_VERDICT_PASS ? "pass" : pk.verdict == WHIRL_VERDICT_FAIL ? "fail" : "na";
    rb_printf(b, "<tr><td>%.6g</td><td>%.6g</td><td>%gX</td><td>m%ld</td><td class=\"l\">%s</td><td class=\"l\">%s</td><td>",
              RPM(cr->speed), cr->speed, cr->order, idx ? idx[cr->mode] : (long)cr->mode, whirl_whirl_name(cr->whirl),
              whirl_mode_type_name(cr->type));
    num(b, "%.3g", pk.af);
    rb_printf(b, "</td><td class=\"l\">%s</td><td>", pk.verdict == WHIRL_VERDICT_NONE ? "&#x2013;" : whirl_margin_side_name(pk.side));
    num(b, "%.1f", pk.sm_required);
    rb_put(b, "</td><td>");
    num(b, "%.1f", pk.sm_actual);
    rb_printf(b, "</td><td class=\"l %s\">%s</td></tr>\n", cls, whirl_verdict_name(pk.verdict));
  }
  free(idx);
  rb_put(b, "</tbody></table></section>\n");
}

static whirl_status section_stability(rbuf *b, const whirl_report_input *in, whirl_error *err) {
  rb_put(b, "<section id=\"stability\"><h2>7. Stability</h2>\n");
  const whirl_campbell *c = in->campbell;
  if (!c) {
    skipped(b, "The stability map was", in->campbell_skip);
    if (in->modes) rb_put(b, "<p>The log decrements at the modal speed are in the modal table.</p>\n");
    rb_put(b, "</section>\n");
    return WHIRL_OK;
  }
  const whirl_campbell_view *v = in->campbell_view;
  long *idx = branch_index(c, v);
  double *rpm = malloc(c->n_speeds * sizeof *rpm), *d = malloc(c->n_speeds * sizeof *d);
  whirl_plot *p = whirl_plot_new(560, 300, 1);
  whirl_status s = (!idx || !rpm || !d || !p) ? WHIRL_ENOMEM : WHIRL_OK;
  if (!s) s = whirl_plot_title(p, "Stability map: log decrement of each branch");
  if (!s) s = whirl_plot_axes(p, 0, "speed [rpm]", "log decrement [-]", WHIRL_PLOT_GRID);
  if (!s) s = add_operating_band(p, 0, in);
  whirl_plot_style lim = {.color = whirl_plot_rgb(0.75, 0.2, 0.15), .width = 1.0, .label = "stability limit 0"};
  whirl_plot_style l01 = {.color = whirl_plot_rgb(0.75, 0.55, 0.1), .width = 0.8, .dash = WHIRL_PLOT_DASHED,
                          .label = "0.1 (API 617)"};
  if (!s) s = whirl_plot_abline(p, 0, 0.0, 0.0, &lim);
  if (!s) s = whirl_plot_abline(p, 0, 0.0, WHIRL_REPORT_LOGDEC_MIN, &l01);
  double top = 0.0;
  for (size_t k = 0; !s && k < c->n_speeds; k++) rpm[k] = RPM(c->speed[k]);
  for (size_t br = 0; !s && br < c->n_branches; br++) {
    if (idx[br] < 0 || whirl_campbell_branch_type(c, br) == WHIRL_MODE_RIGID) continue;
    for (size_t k = 0; k < c->n_speeds; k++) {
      double ld = whirl_campbell_at(c, br, k)->logdec;
      d[k] = isfinite(ld) ? ld : NAN;
      if (isfinite(ld)) top = fmax(top, ld);
    }
    char lab[16];
    snprintf(lab, sizeof lab, "m%ld", idx[br]);
    whirl_plot_style st = {.color = whirl_plot_palette((int)idx[br] + 2), .label = idx[br] < 8 ? lab : NULL};
    s = whirl_plot_line(p, 0, rpm, d, c->n_speeds, &st);
  }
  if (!s) s = whirl_plot_legend(p, 0, WHIRL_PLOT_OUTSIDE);
  if (s && !err->code) whirl_error_set(err, s, NULL, 0, 0, "could not build the stability map");
  if (!s) s = embed(b, p, "stability map", NULL, err);
  whirl_plot_free(p);
  free(rpm);
  free(d);
  if (s) {
    free(idx);
    return s;
  }
  rb_printf(b, "<table><thead><tr><th>branch</th><th class=\"l\">type</th><th>min log dec [-]</th><th>at [rpm]</th>"
               "<th class=\"l\">assessment</th></tr></thead><tbody>\n");
  for (size_t br = 0; br < c->n_branches; br++) {
    if (idx[br] < 0) continue;
    whirl_mode_type t = whirl_campbell_branch_type(c, br);
    double at, dm = branch_min_logdec(c, br, in->operating, &at);
    const char *cls = "na", *txt = "outside the operating range";
    if (t == WHIRL_MODE_RIGID) txt = "rigid-body mode";
    else if (!isnan(dm)) {
      if (fabs(dm) <= UNDAMPED_LOGDEC) cls = "remark", txt = "undamped";
      else if (dm < 0) cls = "fail", txt = "unstable";
      else if (dm < WHIRL_REPORT_LOGDEC_MIN) cls = "remark", txt = "stable, lightly damped";
      else cls = "pass", txt = "stable";
    }
    rb_printf(b, "<tr><td>m%ld</td><td class=\"l\">%s</td><td>", idx[br], whirl_mode_type_name(t));
    num(b, "%.4g", dm);
    rb_put(b, "</td><td>");
    num(b, "%.6g", RPM(at));
    rb_printf(b, "</td><td class=\"l %s\">%s</td></tr>\n", cls, txt);
  }
  rb_printf(b, "</tbody><caption>Smallest log decrement of each branch over %s.</caption></table>\n",
            in->operating ? "the operating range" : "the computed speeds");
  free(idx);
  rb_put(b, "</section>\n");
  return WHIRL_OK;
}

static whirl_status section_unbalance(rbuf *b, const whirl_report_input *in, whirl_error *err) {
  rb_put(b, "<section id=\"unbalance\"><h2>8. Unbalance response</h2>\n");
  const whirl_response *r = in->response;
  if (!r) {
    skipped(b, "The unbalance response was", in->response_skip);
    rb_put(b, "</section>\n");
    return WHIRL_OK;
  }
  rb_printf(b, "<p>Steady-state response to the model's %zu unbalance%s, %zu speeds from %.6g to %.6g rpm (%zu inserted "
               "at peaks), amplitudes 0-pk (zero to peak).  Peaks are local maxima of the orbit's semi-major axis; AF = "
               "N<sub>c</sub> / (N<sub>2</sub> &#x2212; N<sub>1</sub>) from the half-power points.</p>\n",
            in->model->n_unbalances, in->model->n_unbalances == 1 ? "" : "s", r->n_speeds, RPM(r->speeds[0]),
            RPM(r->speeds[r->n_speeds - 1]), r->stats.n_inserted);
  whirl_response_report rep = {.model = in->model, .title = in->model->title, .sys = in->sys, .resp = r,
                               .peaks = in->peaks, .operating = in->operating, .amplitude = WHIRL_AMP_0PK,
                               .orbit_speed = r->speeds[r->n_speeds - 1]};
  whirl_plot *p = NULL;
  whirl_status s = whirl_response_figure(&rep, WHIRL_RESPONSE_PLOT_BODE, &p, err);
  if (!s) s = embed(b, p, "Bode plot of the unbalance response", NULL, err);
  whirl_plot_free(p);
  if (s) return s;
  size_t n = in->peaks ? in->peaks->n : 0;
  if (n == 0) {
    rb_put(b, "<p>No resonance peak in the sweep.</p></section>\n");
    return WHIRL_OK;
  }
  rb_put(b, "<table><thead><tr><th>probe node</th><th>speed [rpm]</th><th>amplitude [&#x3bc;m 0-pk]</th><th>AF [-]</th>"
            "<th class=\"l\">side</th><th>SM required [%]</th><th>SM actual [%]</th><th class=\"l\">verdict</th></tr>"
            "</thead><tbody>\n");
  for (size_t i = 0; i < n; i++) {
    const whirl_peak *pk = &in->peaks->peak[i];
    char nm[64];
    const char *cls = pk->verdict == WHIRL_VERDICT_PASS ? "pass" : pk->verdict == WHIRL_VERDICT_FAIL ? "fail" : "na";
    rb_printf(b, "<tr><td>%s</td><td>%.6g</td><td>%.4g</td><td>", node_name(in->sys, r->probe[in->peaks->probe[i]], nm, sizeof nm),
              RPM(pk->speed), 1e6 * pk->amp);
    num(b, "%.3g", pk->af);
    rb_printf(b, "</td><td class=\"l\">%s</td><td>", pk->verdict == WHIRL_VERDICT_NONE ? "&#x2013;" : whirl_margin_side_name(pk->side));
    num(b, "%.1f", pk->sm_required);
    rb_put(b, "</td><td>");
    num(b, "%.1f", pk->sm_actual);
    rb_printf(b, "</td><td class=\"l %s\">%s</td></tr>\n", cls, whirl_verdict_name(pk->verdict));
  }
  rb_put(b, "</tbody><caption>API 684 required margin: AF &lt; 2.5 none; otherwise below the range min(16, 17 (1 &#x2212; "
            "1/(AF &#x2212; 1.5))) %, above min(26, 10 + 17 (1 &#x2212; 1/(AF &#x2212; 1.5))) %.</caption></table>\n");
  rb_put(b, "</section>\n");
  return WHIRL_OK;
}

static void section_magnets(rbuf *b, const whirl_report_input *in) {
  if (in->model->n_magnet_bearings == 0) return;
  rb_put(b, "<section id=\"magnets\"><h2>9. Magnet bearings</h2>\n");
  if (!in->magnets) {
    skipped(b, "The magnet-bearing characteristics were", in->magnets_skip);
    rb_put(b, "</section>\n");
    return;
  }
  rb_put(b, "<p>Forces and stiffnesses at the static operating point, from the magnet geometry (face-charge model); "
            "stiffness K = &#x2212;dF/du (positive = restoring).  Earnshaw: k<sub>xx</sub> + k<sub>yy</sub> + "
            "k<sub>zz</sub> = 0 for passive magnets, so the trace checks the quadrature.</p>\n");
  rb_put(b, "<table><thead><tr><th>bearing</th><th>node</th><th>rings</th><th>offset [mm]</th><th class=\"l\">ring model</th>"
            "<th>f<sub>z</sub> [N]</th><th>k<sub>rr</sub> [N/m]</th><th>k<sub>zz</sub> [N/m]</th><th>trace [N/m]</th>"
            "</tr></thead><tbody>\n");
  for (size_t i = 0; i < in->n_magnets; i++) {
    const whirl_report_magnet *mg = &in->magnets[i];
    rb_printf(b, "<tr><td>MB%zu</td><td>%ld</td><td>%d</td><td>%.5g</td><td class=\"l\">%s</td><td>%.5g</td><td>%.5g</td>"
                 "<td>%.5g</td><td>%.3g</td></tr>\n",
              i + 1, mg->node, mg->rings, 1e3 * mg->offset, mg->ring_model ? mg->ring_model : "?", mg->f[2],
              0.5 * (mg->K[0] + mg->K[4]), mg->K[8], mg->K[0] + mg->K[4] + mg->K[8]);
  }
  rb_put(b, "</tbody></table></section>\n");
}

static void section_settings(rbuf *b, const whirl_report_input *in) {
  rb_put(b, "<section id=\"settings\"><h2>Run settings</h2>\n<table><tbody>\n");
  rb_put(b, "<tr><th class=\"l\">whirl version</th><td class=\"l\">");
  rb_escape(b, in->version ? in->version : "unknown");
  rb_put(b, "</td></tr>\n");
  for (size_t i = 0; i < in->n_settings; i++) {
    rb_put(b, "<tr><th class=\"l\">");
    rb_escape(b, in->settings[i].key);
    rb_put(b, "</th><td class=\"l\">");
    rb_escape(b, in->settings[i].value);
    rb_put(b, "</td></tr>\n");
  }
  rb_put(b, "</tbody></table>\n");
  if (in->n_notes) {
    rb_put(b, "<ul class=\"small\">\n");
    for (size_t i = 0; i < in->n_notes; i++) {
      rb_put(b, "<li>");
      rb_escape(b, in->notes[i]);
      rb_put(b, "</li>\n");
    }
    rb_put(b, "</ul>\n");
  }
  rb_put(b, "</section>\n");
}

/* ---- page ------------------------------------------------------------------------ */

whirl_status whirl_report_html(const whirl_report_input *in, char **html, size_t *len, whirl_error *err) {
  if (html) *html = NULL;
  if (len) *len = 0;
  if (!in || !in->model || !in->sys || !html)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "report: no model or system");
  if (in->campbell && in->campbell->n_speeds == 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "report: empty Campbell diagram");
  if (in->response && in->response->n_speeds == 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "report: empty response sweep");
  check ck[3];
  memset(ck, 0, sizeof ck);
  check_stability(in, &ck[0]);
  check_criticals(in, &ck[1]);
  check_peaks(in, &ck[2]);
  int any_fail = 0, any_na = 0, any_warn = 0, all_na = 1;
  for (int i = 0; i < 3; i++) {
    any_fail |= ck[i].state == CHK_FAIL;
    any_warn |= ck[i].state == CHK_WARN;
    any_na |= ck[i].state == CHK_NA;
    all_na &= ck[i].state == CHK_NA;
  }
  const char *verdict = any_fail ? "FAIL" : all_na ? "NOT JUDGED" : any_na ? "INCOMPLETE" : any_warn ? "PASS WITH REMARKS" : "PASS";
  const char *vcls = any_fail ? "fail" : (all_na || any_na) ? "na" : any_warn ? "remark" : "pass";

  rbuf b = {0};
  const char *title = in->model->title ? in->model->title : (in->model_path ? in->model_path : "rotor");
  rb_put(&b, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
             "<meta name=\"generator\" content=\"whirl ");
  rb_escape(&b, in->version ? in->version : "");
  rb_put(&b, "\">\n<title>Design review: ");
  rb_escape(&b, title);
  rb_printf(&b, "</title>\n<style>%s</style>\n</head>\n<body>\n<header>\n<h1>Rotordynamic design review: ", STYLE);
  rb_escape(&b, title);
  rb_put(&b, "</h1>\n<p class=\"small\">model <code>");
  rb_escape(&b, in->model_path ? in->model_path : in->model->source);
  rb_put(&b, "</code>, whirl ");
  rb_escape(&b, in->version ? in->version : "");
  rb_put(&b, "</p>\n</header>\n");

  rb_printf(&b, "<section id=\"verdict\"><h2>Verdict</h2>\n<p class=\"verdict %s\">%s</p>\n", vcls, verdict);
  rb_put(&b, "<table><thead><tr><th class=\"l\">check</th><th class=\"l\">result</th><th class=\"l\">detail</th></tr></thead>"
             "<tbody>\n");
  for (int i = 0; i < 3; i++) {
    rb_put(&b, "<tr><td class=\"l\">");
    rb_escape(&b, ck[i].name);
    rb_printf(&b, "</td><td class=\"l %s\">%s</td><td class=\"l\">", chk_class(ck[i].state), chk_name(ck[i].state));
    rb_escape(&b, ck[i].text);
    rb_put(&b, "</td></tr>\n");
  }
  rb_put(&b, "</tbody></table>\n<p class=\"small\">PASS needs every check to pass; a remark (lightly damped or undamped "
             "modes) does not fail the design but is listed; INCOMPLETE means a check could not be made (the reason is "
             "given).</p>\n</section>\n");
  whirl_status s = WHIRL_OK;
  whirl_error_clear(err);
  section_summary(&b, in);
  if (!s) s = section_rotor(&b, in, err);
  if (!s) section_modes(&b, in);
  if (!s) s = section_shapes(&b, in, err);
  if (!s) s = section_campbell(&b, in, err);
  if (!s) section_critical(&b, in);
  if (!s) s = section_stability(&b, in, err);
  if (!s) s = section_unbalance(&b, in, err);
  if (!s) section_magnets(&b, in);
  if (!s) section_settings(&b, in);
  rb_put(&b, "<footer class=\"small\"><p>Generated by whirl; every figure is embedded in this file.  Equations and "
             "sources: docs/report.md, docs/campbell.md, docs/unbalance.md.</p></footer>\n</body>\n</html>\n");
  if (s) {
    rb_free(&b);
    return s;
  }
  if (b.failed) {
    rb_free(&b);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory writing the report");
  }
  *html = b.d;
  if (len) *len = b.n;
  return WHIRL_OK;
}

whirl_status whirl_report_write(const whirl_report_input *in, const char *path, whirl_error *err) {
  char *html = NULL;
  size_t n = 0;
  whirl_status s = whirl_report_html(in, &html, &n, err);
  if (s) return s;
  s = whirl_write_file_atomic(path, html, n, err);
  free(html);
  return s;
}
