/* whirl: drawing of the rotor for the report (include/whirl/report.h) —
 * shaft profile, disks, bearings, node labels — as inline SVG.
 *
 * Geometry only from the model.  The axis z runs left to right; radii are
 * drawn about a horizontal centre line with their own scale (stated under
 * the drawing) so that a slender shaft and its large disks both stay
 * visible.  A lumped mass with m, Jp, Jt is drawn as the solid disk with
 * the same values: Jp = m r^2 / 2 gives r, Jt = m (3 r^2 + t^2) / 12 gives
 * the thickness t (a thin disk when 12 Jt / m < 3 r^2).  No ids, no scripts:
 * safe to inline any number of times. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "post/report_impl.h"
#include "whirl/report.h"

#define DRAW_H 300.0      /* drawing height [px] */
#define MARGIN_X 50.0     /* left and right margins [px] */
#define HALF_H 95.0       /* largest radius drawn [px] */
#define MIN_THICK 3.0     /* thinnest disk / bearing drawn [px] */

typedef struct disk_geo {
  double r, t; /* radius and thickness [m]; r = 0: a point mass */
} disk_geo;

static disk_geo disk_of(const whirl_mass *ms) {
  disk_geo g = {0.0, 0.0};
  if (!(ms->m > 0.0) || !(ms->Jp > 0.0)) return g;
  g.r = sqrt(2.0 * ms->Jp / ms->m);
  double t2 = 12.0 * ms->Jt / ms->m - 3.0 * g.r * g.r;
  g.t = t2 > 0.0 ? sqrt(t2) : 0.0;
  return g;
}

/* Largest radius of anything drawn at a node [m]. */
static double max_radius(const whirl_model *m) {
  double r = 0.0;
  for (size_t i = 0; i < m->n_rods; i++) r = fmax(r, 0.5 * fmax(m->rods[i].od[0], m->rods[i].od[1]));
  for (size_t i = 0; i < m->n_masses; i++) r = fmax(r, disk_of(&m->masses[i]).r);
  for (size_t i = 0; i < m->n_magnet_bearings; i++)
    r = fmax(r, 0.5 * fmax(m->magnet_bearings[i].stator_od, m->magnet_bearings[i].rotor_od));
  for (size_t i = 0; i < m->n_journal_bearings; i++) r = fmax(r, 0.5 * m->journal_bearings[i].D * 1.6);
  return r;
}

/* Radius of the shaft surface at node n [m] (largest rod end there; 0 without rods). */
static double shaft_radius_at(const whirl_model *m, size_t n) {
  double r = 0.0;
  for (size_t i = 0; i < m->n_rods; i++)
    for (int e = 0; e < 2; e++)
      if (m->rods[i].node[e] == n) r = fmax(r, 0.5 * m->rods[i].od[e]);
  return r;
}

typedef struct view {
  double z0, sa, sr, yc; /* z origin [m], axial and radial scales [px/m], centre line y [px] */
} view;

static double X(const view *v, double z) { return MARGIN_X + (z - v->z0) * v->sa; }

/* A spring-and-ground bearing symbol under (and mirrored over) the shaft. */
static void bearing_symbol(rbuf *b, double x, double y_surf, int dir, const char *color) {
  double y0 = y_surf, y1 = y_surf + dir * 34.0;
  rb_printf(b, "<polyline points=\"%.1f,%.1f", x, y0);
  for (int k = 1; k <= 6; k++) rb_printf(b, " %.1f,%.1f", x + ((k % 2) ? 5.0 : -5.0), y0 + dir * 4.0 * k);
  rb_printf(b, " %.1f,%.1f %.1f,%.1f\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"/>\n", x, y0 + dir * 28.0, x,
            y1, color);
  rb_printf(b, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"2\"/>\n", x - 10,
            y1, x + 10, y1, color);
  for (int k = 0; k < 5; k++)
    rb_printf(b, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"1\"/>\n",
              x - 10 + 5.0 * k, y1, x - 14 + 5.0 * k, y1 + dir * 5.0, color);
}

whirl_status whirl_rotor_drawing_svg(const whirl_model *m, double width_px, char **svg, whirl_error *err) {
  if (!svg || !m || m->n_nodes == 0 || !(width_px >= 200.0) || !(width_px <= 10000.0))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "rotor drawing: no model or bad width");
  *svg = NULL;
  double zmin = HUGE_VAL, zmax = -HUGE_VAL;
  for (size_t i = 0; i < m->n_nodes; i++) {
    zmin = fmin(zmin, m->nodes[i].z);
    zmax = fmax(zmax, m->nodes[i].z);
  }
  double L = zmax - zmin, rmax = max_radius(m);
  view v = {zmin, 0.0, 0.0, 0.5 * DRAW_H - 10.0};
  double wdraw = width_px - 2 * MARGIN_X;
  if (L > 0.0) v.sa = wdraw / L;
  else {
    /* a single node (point-mass rotor): centre it */
    v.z0 = zmin - 0.5 * wdraw / 1000.0;
    v.sa = 1000.0;
  }
  if (!(rmax > 0.0)) rmax = L > 0.0 ? 0.02 * L : 0.01;
  v.sr = HALF_H / rmax;

  rbuf b = {0};
  rb_printf(&b,
            "<svg width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
            "role=\"img\" aria-label=\"rotor drawing\" font-family=\"sans-serif\" font-size=\"11\">\n",
            width_px, DRAW_H, width_px, DRAW_H);
  rb_put(&b, "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n");
  /* centre line */
  rb_printf(&b,
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#888\" stroke-width=\"0.8\" "
            "stroke-dasharray=\"12 3 2 3\"/>\n",
            MARGIN_X - 20, v.yc, width_px - MARGIN_X + 20, v.yc);
  /* shaft: each rod as its tapered outline, the bore lighter */
  for (size_t i = 0; i < m->n_rods; i++) {
    const whirl_rod *r = &m->rods[i];
    double x0 = X(&v, m->nodes[r->node[0]].z), x1 = X(&v, m->nodes[r->node[1]].z);
    double ro0 = 0.5 * r->od[0] * v.sr, ro1 = 0.5 * r->od[1] * v.sr;
    rb_printf(&b,
              "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f %.1f,%.1f\" fill=\"#b8c2cc\" stroke=\"#34495e\" "
              "stroke-width=\"1\"><title>rod %zu: od %.4g..%.4g m, id %.4g..%.4g m, %s, %d elements</title></polygon>\n",
              x0, v.yc - ro0, x1, v.yc - ro1, x1, v.yc + ro1, x0, v.yc + ro0, i + 1, r->od[0], r->od[1], r->id[0],
              r->id[1], m->materials[r->material].name, r->divisions);
    if (r->id[0] > 0.0 || r->id[1] > 0.0) {
      double ri0 = 0.5 * r->id[0] * v.sr, ri1 = 0.5 * r->id[1] * v.sr;
      rb_printf(&b,
                "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f %.1f,%.1f\" fill=\"#eef1f4\" stroke=\"#34495e\" "
                "stroke-width=\"0.5\"/>\n",
                x0, v.yc - ri0, x1, v.yc - ri1, x1, v.yc + ri1, x0, v.yc + ri0);
    }
  }
  /* disks and point masses */
  for (size_t i = 0; i < m->n_masses; i++) {
    const whirl_mass *ms = &m->masses[i];
    double x = X(&v, m->nodes[ms->node].z);
    disk_geo g = disk_of(ms);
    if (g.r > 0.0) {
      double w = fmax(g.t * v.sa, MIN_THICK), h = g.r * v.sr;
      rb_printf(&b,
                "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#5d8aa8\" fill-opacity=\"0.85\" "
                "stroke=\"#1b3a57\" stroke-width=\"1\"><title>mass %zu: %.4g kg, Jp %.4g, Jt %.4g kg m^2</title></rect>\n",
                x - 0.5 * w, v.yc - h, w, 2 * h, i + 1, ms->m, ms->Jp, ms->Jt);
      rb_printf(&b, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#1b3a57\">%.3g kg</text>\n", x,
                v.yc - h - 6, ms->m);
    } else {
      rb_printf(&b,
                "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"7\" fill=\"#1b3a57\"><title>point mass %zu: %.4g kg</title></circle>\n",
                x, v.yc, i + 1, ms->m);
      rb_printf(&b, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#1b3a57\">%.3g kg</text>\n", x,
                v.yc - 14, ms->m);
    }
  }
  /* magnet bearings: stator stack (outer) and rotor stack, above and below */
  for (size_t i = 0; i < m->n_magnet_bearings; i++) {
    const whirl_magnet_bearing *mb = &m->magnet_bearings[i];
    double x = X(&v, m->nodes[mb->node].z);
    double hr = (mb->rings * mb->rotor_h + (mb->rings - 1) * mb->spacing) * v.sa;
    double hs = (mb->rings * mb->stator_h + (mb->rings - 1) * mb->spacing) * v.sa;
    double xs = x - mb->offset * v.sa; /* stator centre: the rotor stack sits `offset` above it */
    for (int side = -1; side <= 1; side += 2) {
      double a = 0.5 * mb->rotor_id * v.sr, c = 0.5 * mb->rotor_od * v.sr;
      double y = side < 0 ? v.yc - c : v.yc + a;
      rb_printf(&b,
                "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#e67e22\" stroke=\"#7e3f0a\" "
                "stroke-width=\"0.8\"/>\n",
                x - 0.5 * fmax(hr, MIN_THICK), y, fmax(hr, MIN_THICK), fmax(c - a, 1.0));
      a = 0.5 * mb->stator_id * v.sr;
      c = 0.5 * mb->stator_od * v.sr;
      y = side < 0 ? v.yc - c : v.yc + a;
      rb_printf(&b,
                "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#c0392b\" fill-opacity=\"0.75\" "
                "stroke=\"#641e16\" stroke-width=\"0.8\"/>\n",
                xs - 0.5 * fmax(hs, MIN_THICK), y, fmax(hs, MIN_THICK), fmax(c - a, 1.0));
    }
    rb_printf(&b, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#7e3f0a\">MB%zu (%d+%d rings)</text>\n",
              x, v.yc - 0.5 * mb->stator_od * v.sr - 6, i + 1, mb->rings, mb->rings);
  }
  /* journal bearings: the sleeve around the journal */
  for (size_t i = 0; i < m->n_journal_bearings; i++) {
    const whirl_journal_bearing *jb = &m->journal_bearings[i];
    double x = X(&v, m->nodes[jb->node].z), w = fmax(jb->L * v.sa, MIN_THICK);
    double a = 0.5 * jb->D * v.sr + 2.0, c = 0.5 * jb->D * 1.6 * v.sr;
    for (int side = -1; side <= 1; side += 2)
      rb_printf(&b,
                "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#f1c40f\" stroke=\"#7d6608\" "
                "stroke-width=\"0.8\"/>\n",
                x - 0.5 * w, side < 0 ? v.yc - c : v.yc + a, w, fmax(c - a, 2.0));
    rb_printf(&b, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#7d6608\">JB%zu</text>\n", x,
              v.yc - c - 6, i + 1);
  }
  /* linear bearings: springs to ground under and over the shaft; node-to-node links as a dashed line */
  for (size_t i = 0; i < m->n_bearings; i++) {
    const whirl_bearing *br = &m->bearings[i];
    double x = X(&v, m->nodes[br->node].z);
    double rs = fmax(shaft_radius_at(m, br->node) * v.sr, 7.0);
    int lateral = br->kxx != 0.0 || br->kyy != 0.0 || br->kxy != 0.0 || br->kyx != 0.0 || br->cxx != 0.0 ||
                  br->cyy != 0.0 || br->cxy != 0.0 || br->cyx != 0.0 || br->ktt != 0.0;
    const char *col = lateral ? "#145a32" : "#6c3483";
    if (br->to != WHIRL_GROUND) {
      double x2 = X(&v, m->nodes[br->to].z);
      rb_printf(&b,
                "<path d=\"M %.1f %.1f Q %.1f %.1f %.1f %.1f\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\" "
                "stroke-dasharray=\"4 3\"/>\n",
                x, v.yc + rs, 0.5 * (x + x2), v.yc + rs + 40, x2, v.yc + rs, col);
    } else if (lateral) {
      bearing_symbol(&b, x, v.yc + rs, 1, col);
      bearing_symbol(&b, x, v.yc - rs, -1, col);
    } else {
      /* axial-only support (thrust bearing, pivot): a wedge at the end */
      rb_printf(&b, "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f\" fill=\"%s\"/>\n", x, v.yc, x - 14, v.yc - 9,
                x - 14, v.yc + 9, col);
    }
    rb_printf(&b, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"%s\">B%zu</text>\n", x,
              v.yc + rs + (lateral ? 54 : 22), col, i + 1);
  }
  /* unbalances: a small arrow above the shaft */
  for (size_t i = 0; i < m->n_unbalances; i++) {
    double x = X(&v, m->nodes[m->unbalances[i].node].z);
    rb_printf(&b, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#c0392b\" font-size=\"13\">&#x2609;</text>\n",
              x + 9, v.yc + 4);
  }
  /* node ticks and labels along the bottom */
  double yl = DRAW_H - 34;
  rb_printf(&b, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#555\" stroke-width=\"0.8\"/>\n",
            X(&v, zmin), yl, X(&v, zmax), yl);
  for (size_t i = 0; i < m->n_nodes; i++) {
    double x = X(&v, m->nodes[i].z);
    rb_printf(&b, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#555\" stroke-width=\"0.8\"/>\n", x,
              yl - 4, x, yl + 4);
    rb_printf(&b, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#333\">%ld</text>\n", x, yl + 16,
              m->nodes[i].id);
  }
  double factor = v.sa > 0.0 ? v.sr / v.sa : 1.0;
  rb_printf(&b,
            "<text x=\"%.1f\" y=\"%.1f\" fill=\"#555\">node ids; z from %.4g m to %.4g m; radial scale %s%.3g "
            "&#x00d7; axial</text>\n",
            MARGIN_X, DRAW_H - 4, zmin, zmax, "", L > 0.0 ? factor : 1.0);
  rb_put(&b, "</svg>\n");
  if (b.failed) {
    rb_free(&b);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory drawing the rotor");
  }
  *svg = b.d;
  return WHIRL_OK;
}
