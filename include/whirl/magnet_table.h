/* whirl: a precomputed smooth table of a magnet stack's force over its
 * working envelope (issue: "magnet bearings with the full nonlinear force of
 * the magnet issue, evaluated directly or from a precomputed smooth table
 * over the working envelope with its interpolation error stated and
 * tested").
 *
 * Why.  One direct stack evaluation (whirl_magnet_stack_eval, circular ring
 * model) costs ~0.1-0.4 ms; a transient calls it once per residual, so the
 * seed-001 spin-down spent > 90 % of its time there.  A table evaluation is
 * a few hundred flops.
 *
 * What is tabulated.  A stack of circular rings is axisymmetric: with the
 * rotor stack displaced by u = (x, y, z) and r = |(x, y)|,
 *     F = (F_r(r, z) x / r, F_r(r, z) y / r, F_z(r, z)),
 * F_r odd and F_z even in r, so F_r(0, z) = 0.  The two functions of (r, z)
 * are tabulated on a uniform grid over r in [0, r_max], z in [z_min, z_max]
 * (z = axial displacement of the rotor stack from its nominal offset) and
 * interpolated by bicubic Hermite patches: values and first derivatives at
 * the nodes are the direct evaluation's force and stiffness (exact, to the
 * stack's rel_tol), the cross derivatives d2F/dr dz are central differences
 * of those exact first derivatives (second order, so the patch stays
 * fourth-order accurate); at r = 0 the symmetry is imposed exactly
 * (F_r = dF_r/dz = dF_z/dr = d2F_z/dr dz = 0).  The interpolant is C1 and
 * its Jacobian is the exact derivative of the interpolated force (tested
 * against central differences of the table), including the tangential term
 * dF_y/dy = F_r / r at θ = 0 that makes the radial stiffness isotropic.
 *
 * Accuracy.  The grid is chosen from the requested tolerance: the table is
 * built, the force is evaluated directly at every cell centre and at the
 * midpoint of every cell edge, and the error
 *     e = max over those points of max(|ΔF_r| / S_r, |ΔF_z| / S_z),
 *     S_r, S_z = max |F_r|, max |F_z| over the grid nodes,
 * (each component relative to its own largest value over the envelope) must
 * be <= WHIRL_MAGNET_TABLE_SAFETY tol = tol / 2; otherwise the axis whose edge
 * midpoints show the larger error is refined by the factor the h^4 error law
 * asks for, and the table is rebuilt.  The factor 2 covers the patch's
 * error between the check points (random points of the seed-001 tables:
 * up to 1.3 x the midpoint maximum), so the stated bound is tol anywhere
 * in the envelope; the tests check it at random points against direct
 * evaluations.  The measured errors are returned in whirl_magnet_table_info.
 *
 * Outside the envelope the table returns no value (whirl_magnet_table_eval
 * returns 1): it never extrapolates.  The magnet-stack element then either
 * evaluates the stack directly (WHIRL_MAGNET_TABLE_FALLBACK, counted:
 * whirl_nl_magnet_stack_table_fallbacks) or, with WHIRL_MAGNET_TABLE_EVENT,
 * raises an event at the envelope boundary (its margin becomes the smaller
 * of the contact gap and the distance to the envelope boundary), so a
 * transient stops there with "left the magnet-table envelope".
 *
 * Only the circular ring model is axisymmetric; a table of a square-ring
 * stack is WHIRL_EUNSUPPORTED. */
#ifndef WHIRL_MAGNET_TABLE_H
#define WHIRL_MAGNET_TABLE_H

#include <stddef.h>

#include "whirl/error.h"
#include "whirl/magnet.h"
#include "whirl/nonlinear.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default requested accuracy of a table (see the header comment for the
 * error measure), and the bound below which the transient uses it by
 * default. */
#define WHIRL_MAGNET_TABLE_DEFAULT_TOL 1e-6
/* Share of tol the error at the check points must meet. */
#define WHIRL_MAGNET_TABLE_SAFETY 0.5
/* Default axial half-range of the envelope about the nominal offset [m]. */
#define WHIRL_MAGNET_TABLE_DEFAULT_DZ 2.5e-4
/* Largest grid intervals per axis when the grid is chosen from tol. */
#define WHIRL_MAGNET_TABLE_MAX_N 512

typedef enum whirl_magnet_table_outside {
  WHIRL_MAGNET_TABLE_FALLBACK = 0, /* outside the envelope: direct evaluation (counted) */
  WHIRL_MAGNET_TABLE_EVENT         /* the element raises an event at the envelope boundary */
} whirl_magnet_table_outside;

typedef struct whirl_magnet_table_opts {
  double tol;    /* requested accuracy e (see above), in [1e-12, 1e-1]; 0: WHIRL_MAGNET_TABLE_DEFAULT_TOL */
  double r_max;  /* radial extent [m]; 0: the radial gap of nested rings (contact), else a tenth of the
                    rotor ring's outer diameter */
  double z_min;  /* axial range of the rotor stack's displacement [m]; both 0: ± WHIRL_MAGNET_TABLE_DEFAULT_DZ */
  double z_max;
  int n_r, n_z;  /* grid intervals per axis; 0: chosen from tol (a given count is kept as is) */
  whirl_magnet_table_outside outside; /* element behaviour outside (whirl_nl_magnet_stack_set_table) */
} whirl_magnet_table_opts;

/* Defaults: every field 0 (tol 1e-6, envelope from the geometry, grid from tol, fallback). */
whirl_magnet_table_opts whirl_magnet_table_opts_default(void);

/* What was built and how accurate it is (measured against direct evaluations). */
typedef struct whirl_magnet_table_info {
  int n_r, n_z;          /* grid intervals */
  double r_max;          /* envelope [m] */
  double z_min, z_max;   /* [m] */
  double tol;            /* requested accuracy */
  double err;            /* measured e at the cell centres and edge midpoints (<= tol / 2 unless the grid was given) */
  double err_fr, err_fz; /* the same per component: max |ΔF_r| / S_r, max |ΔF_z| / S_z */
  double err_k;          /* stiffness error at the cell centres: max |ΔK_ij| / max |K_ij| over the 9 entries [-] */
  double s_fr, s_fz;     /* S_r, S_z: largest |F_r|, |F_z| over the grid nodes [N] */
  int refinements;       /* rebuilds after the first grid */
  long n_direct;         /* direct stack evaluations made (nodes and checks, all builds) */
} whirl_magnet_table_info;

typedef struct whirl_magnet_table whirl_magnet_table;

/* Build the table of `spec` (copied; spec->model must be the circular ring
 * model, the default).  WHIRL_EINVAL for bad options or an envelope the
 * stack cannot be evaluated over (rings intersecting inside it),
 * WHIRL_EUNSUPPORTED for square rings, WHIRL_ENOCONV when tol is not reached
 * with WHIRL_MAGNET_TABLE_MAX_N intervals per axis (message: the error
 * reached). */
whirl_status whirl_magnet_table_build(const whirl_magnet_stack_spec *spec, const whirl_magnet_table_opts *opts,
                                      whirl_magnet_table **out, whirl_error *err);
void whirl_magnet_table_free(whirl_magnet_table *table);
const whirl_magnet_table_info *whirl_magnet_table_get_info(const whirl_magnet_table *table);

/* Force on the rotor stack [N] at displacement disp [m] and, when dFdu is
 * non-NULL, its derivative dFdu[3 i + j] = dF_i/du_j [N/m] (row-major; the
 * stack stiffness is K = -dFdu).  Returns 0 inside the envelope, 1 outside
 * (r > r_max or z outside [z_min, z_max]; nothing written). */
int whirl_magnet_table_eval(const whirl_magnet_table *table, const double disp[3], double f[3], double dFdu[9]);

/* Distance to the envelope boundary [m]: min(r_max - r, z - z_min, z_max - z);
 * > 0 inside.  Continuous in disp (an event function). */
double whirl_magnet_table_margin(const whirl_magnet_table *table, const double disp[3]);

/* ---- the magnet-stack element (include/whirl/nl_elements.h) -------------------- */

/* Make a whirl_nl_magnet_stack element evaluate its force (and Jacobian)
 * from a table built with *opts (NULL: remove the table, evaluate directly
 * again).  *info (may be NULL) receives the table's info.  WHIRL_EINVAL when
 * the element is not a magnet stack; the build's errors otherwise (the
 * element is then unchanged). */
whirl_status whirl_nl_magnet_stack_set_table(whirl_nl_element *e, const whirl_magnet_table_opts *opts,
                                             whirl_magnet_table_info *info, whirl_error *err);
/* The element's table, NULL when it evaluates directly. */
const whirl_magnet_table *whirl_nl_magnet_stack_table(const whirl_nl_element *e);
/* Evaluations outside the envelope that fell back to the direct force since
 * the table was set (0 for elements without a table). */
long whirl_nl_magnet_stack_table_fallbacks(const whirl_nl_element *e);

#ifdef __cplusplus
}
#endif
#endif
