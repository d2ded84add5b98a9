/* whirl: the design-review report — one self-contained HTML page with the
 * model, its modes, the Campbell diagram, critical speeds with API 684
 * separation margins, stability, unbalance response, magnet bearings and a
 * verdict (docs/report.md).
 *
 * Writer only: every number comes from the result structs passed in
 * (computed by the solvers; `whirl report`, src/cli/cmd_report.c, runs
 * them); the writer derives only summary quantities of the model itself
 * (total mass and inertia from the rod sections and lumped masses).
 *
 * The page has no scripts, no style sheets or fonts from elsewhere and no
 * links to other files: figures are SVG documents rendered by the plot
 * module (whirl_plot_svg) and embedded as <img src="data:image/svg+xml;
 * base64,...">, which keeps each figure's cairo ids (glyphs, clips,
 * surfaces) in its own document so that several figures never collide; the
 * rotor drawing is plain inline SVG without ids.  The same inputs give the
 * same bytes (no time stamp). */
#ifndef WHIRL_REPORT_H
#define WHIRL_REPORT_H

#include <stddef.h>

#include "whirl/campbell.h"
#include "whirl/error.h"
#include "whirl/modal.h"
#include "whirl/model.h"
#include "whirl/response.h"
#include "whirl/system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A magnet bearing at the static operating point (whirl magnets). */
typedef struct whirl_report_magnet {
  long node;            /* user id of the rotor node */
  int rings;            /* rings per stack */
  double offset;        /* rotor-stack centre above the stator stack at the operating point [m] */
  const char *ring_model; /* "circular" / "square" */
  double f[3];          /* force on the rotor stack [N] */
  double K[9];          /* stiffness K = -dF/du, row-major [N/m] (positive = restoring) */
} whirl_report_magnet;

/* One line of the "settings" table (both strings copied as text). */
typedef struct whirl_report_setting {
  const char *key;
  const char *value;
} whirl_report_setting;

/* Log decrement below which a mode is called lightly damped (API 617 8th
 * ed. Level II stability acceptance: logdec > 0.1) [-]. */
#define WHIRL_REPORT_LOGDEC_MIN 0.1

/* Everything the report shows.  A NULL result is a skipped section: its
 * *_skip text says why (shown on the page; NULL = "not computed"). */
typedef struct whirl_report_input {
  const char *model_path;          /* as given on the command line */
  const whirl_model *model;        /* required */
  const whirl_system *sys;         /* the (linearised) system the analyses used; required */
  const char *version;             /* whirl version string */

  const whirl_modes *modes;        /* modal table and mode shapes at modes->speed */
  const char *modes_skip;
  size_t n_shape_plots;            /* mode-shape figures (first non-rigid modes); 0 = 6 */

  const whirl_campbell *campbell;  /* Campbell diagram and stability map */
  const whirl_campbell_view *campbell_view; /* kept branches, critical speeds, orders */
  const char *campbell_skip;

  const whirl_operating_range *operating; /* NULL: no operating range, margins not judged */
  const char *operating_source;    /* where the range came from ("model", "--operating") */
  double operating_speed;          /* nominal speed [rad/s], 0 = none */

  const whirl_response *response;  /* unbalance response at the model's unbalances */
  const whirl_response_peaks *peaks;
  const char *response_skip;

  const whirl_report_magnet *magnets; /* n_magnets entries; NULL when the model has none */
  size_t n_magnets;
  const char *magnets_skip;        /* when the model has magnet bearings but they were not evaluated */

  const whirl_report_setting *settings; /* run settings (command line, speeds, solvers) */
  size_t n_settings;
  const char *const *notes;        /* free-text notes (linearisation, warnings); n_notes */
  size_t n_notes;
} whirl_report_input;

/* The page as a malloc'd NUL-terminated string (*len bytes; len may be NULL).
 * WHIRL_EINVAL without a model or system; a figure that cannot be drawn is
 * an error, not an empty box. */
whirl_status whirl_report_html(const whirl_report_input *in, char **html, size_t *len, whirl_error *err);

/* The page written atomically to path (whirl_atomic_open/commit). */
whirl_status whirl_report_write(const whirl_report_input *in, const char *path, whirl_error *err);

/* Rotor drawing: inline SVG (no ids, no external references) of the shaft
 * profile (rods with their outer and inner diameters), disks (lumped masses
 * drawn as the solid disk with the same m, Jp, Jt when that exists), linear,
 * magnet and journal bearings and node labels, width_px wide.  Radial sizes
 * are exaggerated by a stated factor so that slender shafts stay visible.
 * Malloc'd string. */
whirl_status whirl_rotor_drawing_svg(const whirl_model *m, double width_px, char **svg, whirl_error *err);

/* Model totals computed from the model alone (rod sections meshed as the
 * assembler does: `divisions` equal elements with the section at their
 * mid-length; lumped masses): mass [kg], axial position of the centre of
 * mass [m], polar moment about the z axis Ip [kg m^2] and transverse moment
 * about the centre of mass It [kg m^2]. */
typedef struct whirl_model_totals {
  double mass, z_cg, Ip, It;
  double shaft_mass;  /* rods including added mass [kg] */
  double length;      /* z extent of the nodes [m] */
  size_t n_elements;  /* rod elements after meshing */
} whirl_model_totals;
void whirl_model_totals_compute(const whirl_model *m, whirl_model_totals *t);

#ifdef __cplusplus
}
#endif
#endif
