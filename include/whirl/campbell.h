/* whirl: Campbell diagrams — damped natural frequencies of tracked modes
 * against spin speed, with veering/crossing detection and critical speeds.
 *
 * Pipeline (docs/campbell.md):
 *   1. whirl_modal_solve at every requested speed (OpenMP over speeds; each
 *      speed independent, results written into preallocated slots, so a
 *      parallel run gives the same bytes as a serial one), solving
 *      n_modes + n_extra modes so that branches entering or leaving the
 *      window at the top are told apart from the wanted ones;
 *   2. tracking: complex MAC between the mode shapes at neighbouring speeds,
 *      MAC(a, b) = |a^H W b|² / ((a^H W a)(b^H W b)) over all live DOFs with
 *      W = diag(M) (so metres and radians are not added; W = I gives the
 *      plain MAC, src/solve/campbell_impl.h), assignment
 *      maximising the total MAC (Hungarian algorithm); where the assignment is
 *      ambiguous (best MAC below mac_min, or a competitor within mac_margin),
 *      the interval is bisected and re-solved, up to refine_depth levels;
 *   3. polishing: crossings of two branches, intersections of branches with
 *      the excitation lines n·Ω and veering minima are located by inserting
 *      the estimated speed (inverse quadratic interpolation of the
 *      difference, parabola vertex of the squared gap) and re-solving, so
 *      reported speeds are not limited by the grid;
 *   4. events: a crossing is a sign change of f_p - f_q between two tracked
 *      branches; a veering is a local minimum of |f_p - f_q| across which the
 *      shapes exchange (the MAC of each branch with itself across the valley
 *      is lower than the MAC with the other branch).
 *
 * A veering narrower than the finest refined interval cannot be resolved by
 * neighbour MACs: it is then reported as a crossing, or counted in
 * stats.n_unresolved when the MAC stays ambiguous (see docs/campbell.md). */
#ifndef WHIRL_CAMPBELL_H
#define WHIRL_CAMPBELL_H

#include <stddef.h>

#include "whirl/error.h"
#include "whirl/modal.h"
#include "whirl/system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Defaults of whirl_campbell_opts_default. */
#define WHIRL_CAMPBELL_MAC_MIN 0.8      /* best MAC below this: ambiguous [-] */
#define WHIRL_CAMPBELL_MAC_MARGIN 0.1   /* competitor within this of the best: ambiguous [-] */
#define WHIRL_CAMPBELL_MAC_BREAK 0.5    /* assigned MAC below this after refinement: the branch
                                           ends and a new one starts [-] */
#define WHIRL_CAMPBELL_REFINE_DEPTH 8   /* bisection levels per user interval */
#define WHIRL_CAMPBELL_POLISH_ITER 6    /* re-solves per crossing / critical speed / veering */
#define WHIRL_CAMPBELL_MAX_SPEEDS 100000 /* safety limit on user speeds */
#define WHIRL_CAMPBELL_RB_TOL 1e-6      /* reduced basis: certificate |δλ| / |λ| of every wanted mode */
#define WHIRL_CAMPBELL_RB_MAX_FULL 16   /* reduced basis: full solves for the basis before the
                                           failing points are solved fully */

/* Progress report: `done` of `total` modal solves so far (total grows when
 * refinement adds speeds).  Called from one thread only. */
typedef void (*whirl_campbell_progress_fn)(void *ctx, size_t done, size_t total);

/* Eigensolver of the sweep (docs/campbell.md, "Reduced-basis sweep"). */
typedef enum whirl_campbell_solver {
  WHIRL_CAMPBELL_SOLVER_AUTO = 0, /* REDUCED when the modal solver would take its sparse path
                                     (method not DENSE, live DOFs > WHIRL_MODAL_DENSE_MAX and
                                     4 (n_modes + n_extra) <= live DOFs), else FULL */
  WHIRL_CAMPBELL_SOLVER_FULL,     /* whirl_modal_solve at every speed: the reference */
  WHIRL_CAMPBELL_SOLVER_REDUCED   /* Rayleigh-Ritz on the shapes of full solves at a few anchor
                                     speeds, dense and parallel per speed, every wanted mode
                                     certified by its error estimate, a full solve added
                                     where the certificate fails */
} whirl_campbell_solver;

typedef struct whirl_campbell_opts {
  const double *speeds;     /* spin speeds Ω [rad/s], strictly ascending, finite */
  size_t n_speeds;          /* >= 1 */
  size_t n_modes;           /* branches wanted: the n_modes smallest |λ| at each speed */
  size_t n_extra;           /* extra modes solved per speed for tracking; 0 = max(4, n_modes / 2) */
  whirl_modal_method method; /* eigensolver per speed (AUTO: the modal solver's choice) */
  double mac_min;           /* ambiguity threshold on the assigned MAC [-] (WHIRL_CAMPBELL_MAC_MIN) */
  double mac_margin;        /* ambiguity margin to the best competitor [-] */
  double mac_break;         /* assigned MAC below which a branch is cut [-] */
  int refine_depth;         /* bisection levels per user interval, 0 = no refinement */
  int polish_iter;          /* re-solves per event (crossing, critical, veering), 0 = none */
  size_t max_inserted;      /* cap on speeds added by refinement and polishing; 0 = 2 n_speeds + 16 */
  const double *orders;     /* excitation orders n of the lines n·Ω whose intersections are polished */
  size_t n_orders;          /* (NULL/0: 1X only) */
  unsigned polish_whirl;    /* bit (1u << whirl_whirl_dir) of branches whose critical speeds are
                               polished; 0 = forward and mixed */
  int n_threads;            /* OpenMP threads over speeds; 0 = OpenMP default, 1 = serial */
  whirl_campbell_progress_fn progress; /* may be NULL */
  void *progress_ctx;
  whirl_campbell_solver solver; /* AUTO (default), FULL or REDUCED */
  double rb_tol;            /* REDUCED: a reduced solve is accepted when every wanted mode has
                               |δλ| / |λ| <= rb_tol (first-order error estimate on the full
                               matrices); 0 = WHIRL_CAMPBELL_RB_TOL */
  size_t rb_max_full;       /* REDUCED: full solves that may enrich the basis (anchors included);
                               points still failing after that are solved fully; 0 = 16 */
} whirl_campbell_opts;

/* Fill *o with the defaults above (speeds NULL, n_modes 10, AUTO). */
void whirl_campbell_opts_default(whirl_campbell_opts *o);

/* One branch at one speed. */
typedef struct whirl_campbell_point {
  double freq_hz;        /* damped natural frequency ω_d / 2π [Hz]; NAN where the branch is absent */
  double logdec;         /* log decrement [-], positive = stable; HUGE_VAL overdamped; NAN absent */
  double zeta;           /* damping ratio [-]; NAN absent */
  double freq_err_hz;    /* first-order error estimate of freq_hz from the eigenpair's
                            residual (src/solve/campbell_impl.h) [Hz]; NAN absent */
  whirl_whirl_dir whirl; /* NONE where absent */
  whirl_mode_type type;
} whirl_campbell_point;

typedef struct whirl_campbell_veering {
  size_t mode[2];        /* branch indexes, mode[0] the lower branch at the minimum */
  double speed;          /* Ω at the minimum gap [rad/s] */
  double gap_hz;         /* minimum |f_1 - f_0| [Hz] */
  double freq_hz;        /* mean frequency of the two at the minimum [Hz] */
  double speed_lo;       /* region where the gap is below 2 gap_hz, from the samples
                            (within the valley of the gap) [rad/s] (for shading) */
  double speed_hi;       /* [rad/s] */
  double mac_self;       /* mean MAC of each branch with itself across the valley [-] */
  double mac_cross;      /* mean MAC of each branch with the other across the valley [-] */
} whirl_campbell_veering;

typedef struct whirl_campbell_crossing {
  size_t mode[2];        /* branch indexes, mode[0] the lower one before the crossing */
  double speed;          /* Ω where f_0 = f_1 (linear interpolation between the
                            bracketing, polished speeds) [rad/s] */
  double freq_hz;        /* frequency there [Hz] */
} whirl_campbell_crossing;

typedef struct whirl_campbell_stats {
  size_t n_user;         /* speeds requested */
  size_t n_inserted;     /* speeds added by refinement and polishing */
  size_t n_refine;       /* ... of which bisections of ambiguous intervals */
  size_t n_polish;       /* ... of which polishing solves */
  size_t n_rounds;       /* refinement rounds (each solves its new speeds in parallel) */
  size_t n_unresolved;   /* intervals still ambiguous at the depth / budget limit */
  size_t n_budget_hit;   /* new speeds dropped because max_inserted was reached */
  size_t n_circular;     /* degenerate mode pairs put into the forward/backward circular basis */
  size_t n_solve;        /* modes solved per speed (n_modes + n_extra) */
  size_t n_dof;          /* live DOFs */
  int method;            /* whirl_modal_method the modal solver used at the first speed */
  int n_threads;         /* OpenMP threads used */
  long n_arpack_iter;    /* summed over all speeds (sparse path) */
  long n_op;             /* ... */
  long n_factor;         /* ... */
  int solver;            /* whirl_campbell_solver used (FULL or REDUCED) */
  size_t n_full_solves;  /* speeds solved by whirl_modal_solve (REDUCED: anchors, enrichments and
                            fallbacks) */
  size_t n_reduced_solves; /* reduced solves accepted by the certificate */
  size_t n_rejected;     /* reduced solves rejected (the point was then re-solved) */
  size_t basis_dim;      /* final reduced basis size (0 for FULL) */
  double cert_max;       /* largest |δλ| / |λ| of a wanted mode over the accepted reduced solves */
  double seconds_solve;  /* wall time in modal solves [s] */
  double seconds_track;  /* wall time in MAC, tracking and event passes [s] */
} whirl_campbell_stats;

typedef struct whirl_campbell {
  size_t n_speeds;             /* all speeds, user and inserted, ascending */
  double *speed;               /* [rad/s] */
  unsigned char *inserted;     /* n_speeds: 1 where added by refinement or polishing */
  size_t n_branches;
  whirl_campbell_point *point; /* n_branches x n_speeds, branch-major: point[b n_speeds + s] */
  size_t n_veerings;
  whirl_campbell_veering *veering;
  size_t n_crossings;
  whirl_campbell_crossing *crossing;
  whirl_campbell_stats stats;
  double bearing_lo, bearing_hi; /* speed range where the bearing tables have data
                                    (whirl_system_speed_range) [rad/s]; -HUGE_VAL, HUGE_VAL without tables */
} whirl_campbell;

whirl_status whirl_campbell_solve(const whirl_system *sys, const whirl_campbell_opts *opts,
                                  whirl_campbell **out, whirl_error *err);
void whirl_campbell_free(whirl_campbell *c);

/* Point of branch b at speed index s. */
static inline const whirl_campbell_point *whirl_campbell_at(const whirl_campbell *c, size_t b,
                                                            size_t s) {
  return &c->point[b * c->n_speeds + s];
}

/* ---- selection --------------------------------------------------------- */

/* A branch is kept when its most frequent type is in type_mask, and at
 * least one of its points has fmin_hz <= f <= fmax_hz and logdec <= logdec_max. */
typedef struct whirl_campbell_filter {
  unsigned type_mask;    /* bits (1u << whirl_mode_type); 0 = all but RIGID */
  double fmin_hz;        /* [Hz], default 0 */
  double fmax_hz;        /* [Hz], default HUGE_VAL */
  double logdec_max;     /* [-], default HUGE_VAL (all) */
} whirl_campbell_filter;

void whirl_campbell_filter_default(whirl_campbell_filter *f);
/* keep[b] = 1 for kept branches (n_branches entries). */
void whirl_campbell_select(const whirl_campbell *c, const whirl_campbell_filter *f,
                           unsigned char *keep);
/* Most frequent type of branch b over its points (ties: lower enum value). */
whirl_mode_type whirl_campbell_branch_type(const whirl_campbell *c, size_t b);

/* ---- critical speeds ----------------------------------------------------- */

typedef struct whirl_campbell_critical {
  size_t mode;           /* branch index */
  double order;          /* excitation order n (line f = n Ω / 2π) [-] */
  double speed;          /* Ω_c [rad/s] */
  double freq_hz;        /* n Ω_c / 2π [Hz] */
  whirl_whirl_dir whirl; /* whirl of the branch at the nearer bracketing speed */
  whirl_mode_type type;
  int outside_bearing_data; /* 1: Ω_c lies outside the speed range where every speed-dependent
                               bearing table has data (whirl_campbell.bearing_lo..hi): the bearing
                               coefficients there are held end values, the speed is not reliable */
} whirl_campbell_critical;

/* Intersections of the branches with the lines f = n Ω / 2π for each order,
 * by linear interpolation of f_b(Ω) - n Ω / 2π between consecutive speeds
 * (exact for linear branches; polished speeds make it exact to the solver's
 * accuracy elsewhere).  Only branches with keep[b] (NULL = all) whose whirl
 * at the intersection is in whirl_mask (bits 1u << whirl_whirl_dir), and only
 * within [speed_min, speed_max] (the computed range when both are 0).  A
 * branch touching the line at a grid point counts once.  Critical speeds
 * outside [c->bearing_lo, c->bearing_hi] are kept and flagged
 * (outside_bearing_data).  Sorted by speed,
 * then order, then branch. *out is malloc'd (NULL when none). */
whirl_status whirl_campbell_critical_speeds(const whirl_campbell *c, const double *orders,
                                            size_t n_orders, unsigned whirl_mask,
                                            const unsigned char *keep, double speed_min,
                                            double speed_max, whirl_campbell_critical **out,
                                            size_t *n_out, whirl_error *err);

/* ---- writers (src/post/campbell_json.c, campbell_plot.c) ---------------- */

/* What to write: kept branches (renumbered 0.. in output order), the
 * critical speeds and the excitation orders drawn. */
typedef struct whirl_campbell_view {
  const unsigned char *keep;                /* n_branches flags, NULL = all */
  const whirl_campbell_critical *critical;  /* may be NULL */
  size_t n_critical;
  const double *orders;                     /* excitation lines (NULL/0: 1X) */
  size_t n_orders;
} whirl_campbell_view;

/* {"speeds_rad_s": [...], "inserted": [bool...], "modes": [{"branch", "freq_hz": [...],
 *  "logdec": [...], "zeta": [...], "whirl": [...], "type": [...]}, ...],
 *  "critical_speeds": [{"speed_rad_s", "speed_rpm", "freq_hz", "mode", "order",
 *  "whirl", "type"}], "veerings": [{"modes": [i, j], "speed_rad_s", "speed_rpm",
 *  "gap_hz", "freq_hz", "speed_lo_rad_s", "speed_hi_rad_s", "mac_self", "mac_cross"}],
 *  "crossings": [{"modes": [i, j], "speed_rad_s", "speed_rpm", "freq_hz"}],
 *  "stats": {...}}; NAN and infinities are null.  Malloc'd string. */
whirl_status whirl_campbell_to_json(const whirl_campbell *c, const whirl_campbell_view *v,
                                    char **json, whirl_error *err);
/* One row per speed: speed_rad_s,speed_rpm,inserted, then per kept branch
 * m<k>_freq_hz,m<k>_logdec,m<k>_whirl (empty where absent). */
whirl_status whirl_campbell_to_csv(const whirl_campbell *c, const whirl_campbell_view *v,
                                   char **csv, whirl_error *err);

typedef enum whirl_campbell_color {
  WHIRL_CAMPBELL_COLOR_WHIRL = 0, /* forward / backward / mixed colours */
  WHIRL_CAMPBELL_COLOR_LOGDEC,    /* log decrement through a colour map */
  WHIRL_CAMPBELL_COLOR_ZETA       /* damping ratio through a colour map */
} whirl_campbell_color;

typedef struct whirl_campbell_plot_opts {
  whirl_campbell_color color;
  double fmax_hz;        /* upper frequency axis limit [Hz]; 0 = automatic */
  const char *title;     /* model title for the figure title; may be NULL */
  double width, height;  /* page size [pt]; 0 = 560 x 640 */
} whirl_campbell_plot_opts;

/* Campbell diagram (top panel: branches, excitation lines dashed, critical
 * speeds marked and labelled, veering regions shaded) and log decrement
 * against speed (bottom panel: the stability map), written atomically to
 * `path` in the format of its extension (.svg, .png, .pdf; plot.h).  Speeds
 * are drawn in rpm.  po may be NULL (defaults). */
whirl_status whirl_campbell_plot(const whirl_campbell *c, const whirl_campbell_view *v,
                                 const whirl_campbell_plot_opts *po, const char *path,
                                 whirl_error *err);

/* The same figure, not saved: *out is the caller's (whirl_plot_free), for
 * embedding (whirl_plot_svg) or further annotation. */
struct whirl_plot;
whirl_status whirl_campbell_figure(const whirl_campbell *c, const whirl_campbell_view *v,
                                   const whirl_campbell_plot_opts *po, struct whirl_plot **out,
                                   whirl_error *err);

#ifdef __cplusplus
}
#endif
#endif
