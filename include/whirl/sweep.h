/* whirl: parameter studies of the transient response — bifurcation
 * diagrams, chaos maps, largest Lyapunov exponents.
 *
 * A sweep runs the transient (include/whirl/transient.h) once or twice per
 * point of a 1-D or 2-D grid of parameter values.  A parameter is a model
 * file path set with whirl_model_set_number on a per-point copy of the model
 * ("base_motion.y", "journal_bearings[0].viscosity", "masses[0].m"), or one
 * of the run parameters
 *     "speed"      the spin speed [rad/s] (the spin is prescribed, constant),
 *     "frequency"  the excitation frequency ν [rad/s]: base_motion.freq and
 *                  the frequency of every harmonic load.
 * Points are independent and computed in any order, in OpenMP threads or
 * (through the CLI) in MPI ranks; each point's numbers depend only on the
 * point, so every distribution of the work gives the same bytes.
 *
 * Excitation and Poincaré section.  The excitation frequency ν is the base
 * motion's, else the first harmonic load's, else the spin speed (unbalance).
 * With T_e = 2π/ν, each run starts at t0 = ψ/ν (ψ = strobe_phase) for base
 * motion and harmonic loads, or with spin angle φ0 = ψ for unbalance
 * excitation, so that the section times t0 + m T_e all lie at excitation
 * phase ψ (ν t + phase_d = ψ + phase_d + 2πm): the transient samples at
 * dt_out = T_e / samples_per_period and every samples_per_period-th sample
 * is a section point — exact times, no interpolation.  The run length is
 * n_periods = floor(t_end / T_e) whole periods.  Sections with
 * t >= t0 + discard (t_end' - t0) are kept (the first part is the transient).
 *
 * Chaos criterion (seed 000 eq. 29, ../shared/reference/seed-000-mhd-rotor.md:
 * "wandering trajectories").  Two runs from nearby initial conditions: the
 * first from the operating point plus q_offset, the second from the
 * operating point plus (1 + perturb_rel) q_offset, plus perturb_abs on the
 * probe's sampled DOF.  Over [t1, T] (t1 = t0 + discard (T - t0), discard =
 * 2/3 in the seed), A_x = ½ (max x - min x); the motion is chaotic in x when
 * |x(t*) - x̃(t*)| > κ A_x at some sample t* in [t1, T] (0 < κ < 1), likewise
 * for y.  Samples: samples_per_period per excitation period.
 *
 * Largest Lyapunov exponent (Benettin, Galgani, Giorgilli & Strelcyn,
 * Meccanica 15 (1980) 9-20, two-trajectory renormalisation): a reference
 * run and a companion at distance d0 (Euclidean norm over all live
 * displacements and velocities, SI) are integrated over segments of
 * τ = lyap_periods excitation periods; at the end of each segment
 * d = |y2 - y1|, Σ ln(d / d0) accumulates, and the companion is
 * reset to y1 + d0 (y2 - y1)/d; λ = Σ / (time after the discarded
 * transient) [1/s].  Models with internal element states (Bouc-Wen) are
 * WHIRL_EUNSUPPORTED (the trajectory does not record the states needed to
 * restart a segment). */
#ifndef WHIRL_SWEEP_H
#define WHIRL_SWEEP_H

#include <stddef.h>

#include "whirl/error.h"
#include "whirl/model.h"
#include "whirl/transient.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WHIRL_SWEEP_PATH_MAX 128 /* longest parameter path, including the NUL */

typedef enum whirl_sweep_kind {
  WHIRL_SWEEP_BIFURCATION = 0, /* Poincaré points per value (one trajectory a point) */
  WHIRL_SWEEP_CHAOS            /* wandering-trajectories criterion (two trajectories a point) */
} whirl_sweep_kind;

typedef enum whirl_sweep_coord {
  WHIRL_SWEEP_COORD_X = 0, /* the probe's x displacement [m] */
  WHIRL_SWEEP_COORD_Y,     /* its y displacement [m] */
  WHIRL_SWEEP_COORD_R      /* its radial displacement sqrt(x² + y²) from the axis [m] */
} whirl_sweep_coord;

typedef struct whirl_sweep_param {
  char path[WHIRL_SWEEP_PATH_MAX]; /* model path or "speed" / "frequency"; "" = no parameter */
  double from;                     /* first value [SI units of the path] */
  double to;                       /* last value [SI]; values evenly spaced from..to */
  size_t n;                        /* number of values, >= 1 (n = 1: from only) */
} whirl_sweep_param;

struct whirl_sweep_point;

typedef struct whirl_sweep_opts {
  whirl_sweep_kind kind;
  whirl_sweep_param p1;          /* first parameter (x axis), required */
  whirl_sweep_param p2;          /* second parameter (y axis of a map); n = 0: 1-D sweep */
  double t_end;                  /* run length [s] (rounded down to whole excitation periods) */
  double discard;                /* fraction of the run discarded as transient, [0, 1); chaos: 2/3 in seed 000 */
  double strobe_phase;           /* excitation phase ψ of the Poincaré section [rad] */
  int samples_per_period;        /* transient samples per excitation period, >= 1 (0: 32) */
  double speed;                  /* spin speed [rad/s] unless swept; 0 with no "speed" parameter: the
                                    model's operating.speed */
  size_t probe;                  /* FE (= model) node index of the sampled node */
  whirl_sweep_coord coord;       /* sampled coordinate of the bifurcation diagram */
  const double *q_offset;        /* n_full initial offset from the operating point (may be NULL) [m, rad];
                                    FE numbering of the base system */
  double kappa;                  /* chaos threshold 0 < κ < 1 (0: 0.1) */
  double perturb_rel;            /* second trajectory: offset × (1 + perturb_rel) (0: 0.005) [-] */
  double perturb_abs;            /* plus this on the probe's x and y [m]; 0: none */
  size_t lyapunov_every;         /* largest Lyapunov exponent on every k-th value of each parameter
                                    (indices i % k == 0 and j % k == 0); 0: none.  Any kind */
  double lyap_d0;                /* smallest companion distance d0 [SI state norm] (0: 1e-8); a segment
                                    starts at max(d0, 1e-4 |y|) */
  int lyap_periods;              /* excitation periods per renormalisation segment (0: 1) */
  double rtol;                   /* transient relative tolerance (0: 1e-6) */
  double atol_q;                 /* absolute tolerance on displacements [m, rad] (0: transient default) */
  double atol_v;                 /* on velocities [m/s, rad/s] (0: transient default) */
  double atol_s;                 /* on internal element states [their units, e.g. N] (0: transient default) */
  int threads;                   /* OpenMP threads (0: omp_get_max_threads) */
  int rank, n_ranks;             /* compute only points with index % n_ranks == rank (n_ranks 0 or 1: all) */
  const unsigned char *skip;     /* n_points flags: 1 = already done (resume), not computed; may be NULL */
  /* Called after each completed point (from whichever thread computed it,
   * serialised by the library): the journal of a resumable sweep.  A
   * non-zero return stops the sweep (WHIRL_EINTERNAL "stopped"). */
  int (*on_point)(size_t index, const struct whirl_sweep_point *pt, void *ctx);
  void *on_point_ctx;
  /* Progress (points done, total), from the master thread only. */
  void (*progress)(size_t done, size_t total, void *ctx);
  void *progress_ctx;
} whirl_sweep_opts;

/* Defaults: bifurcation, discard 0.5, 32 samples a period, κ 0.1,
 * perturb_rel 0.005, rtol 1e-6, everything else 0. */
whirl_sweep_opts whirl_sweep_opts_default(void);

enum {
  WHIRL_SWEEP_PT_PENDING = 0, /* not computed (another rank, or stopped) */
  WHIRL_SWEEP_PT_OK,          /* ran to the end */
  WHIRL_SWEEP_PT_EVENT,       /* an element event (contact, film rupture) ended a run early */
  WHIRL_SWEEP_PT_FAILED       /* the integrator failed */
};

typedef struct whirl_sweep_point {
  int status;          /* WHIRL_SWEEP_PT_* */
  double p1, p2;       /* parameter values [SI] (p2 = 0 for a 1-D sweep) */
  int chaotic;         /* chaos: bit 0 chaotic in x, bit 1 in y */
  double amp[2];       /* A_x, A_y = ½ (max - min) over [t1, T] of the first run [m] */
  double div[2];       /* chaos: max |x - x̃|, |y - ỹ| over [t1, T] [m] */
  double mean[2];      /* mean x, y over [t1, T] [m] */
  double lyapunov;     /* largest Lyapunov exponent [1/s]; NaN when not computed */
  double t_stop;       /* time the first run ended [s] (< T after an event or failure) */
  long n_steps;        /* IDA steps of all runs of the point */
  size_t n_sec;        /* Poincaré section points kept */
  double *sec;         /* 4 n_sec: x, y, vx, vy of the probe at each section [m, m/s] */
} whirl_sweep_point;

typedef struct whirl_sweep_stats {
  size_t n_points;        /* grid points */
  size_t n_computed;      /* computed in this call */
  size_t n_skipped;       /* skipped (resume) or other ranks' */
  size_t n_ok, n_event, n_failed; /* by status, over all points with a status */
  size_t n_chaotic;       /* chaos: points chaotic in x or y */
  size_t n_lyapunov;      /* points with a Lyapunov exponent */
  long n_steps;           /* IDA steps, all points with a status */
  int reassemble;         /* 1 when the parameters change the assembled system (per-point assembly) */
  int threads;            /* OpenMP threads used */
  double seconds;         /* wall-clock time of the call [s] (not written to deterministic output) */
} whirl_sweep_stats;

typedef struct whirl_sweep {
  whirl_sweep_kind kind;
  whirl_sweep_param p1, p2;
  size_t n1, n2;              /* grid size (n2 = 1 for a 1-D sweep) */
  double excitation_freq;     /* ν at the first point [rad/s] (it varies with "frequency"/"speed") */
  double t_end_used;          /* first point's run end [s] */
  whirl_sweep_coord coord;
  size_t probe;               /* FE node index */
  long probe_label;           /* its model id */
  double discard, kappa, strobe_phase;
  int samples_per_period;
  whirl_sweep_point *pt;      /* n1 n2 points, index i + n1 j (i over p1, j over p2) */
  whirl_sweep_stats stats;
} whirl_sweep;

/* An empty result grid (points PENDING with their parameter values). */
whirl_status whirl_sweep_new(const whirl_sweep_opts *opts, whirl_sweep **out, whirl_error *err);
void whirl_sweep_free(whirl_sweep *sw);

/* Value k of a parameter. */
double whirl_sweep_param_value(const whirl_sweep_param *p, size_t k);

/* Check the options against the model (paths exist, ranges, probe), without
 * running anything.  WHIRL_EINVAL with a message naming the option. */
whirl_status whirl_sweep_check(const whirl_model *model, const whirl_sweep_opts *opts, whirl_error *err);

/* Compute the points of *sw that opts selects (rank, skip) in parallel.
 * A point's run failure is recorded in its status, not returned; the
 * return value is an error of the set-up (bad option, model), of memory, or
 * WHIRL_EINTERNAL when on_point stopped the sweep. */
whirl_status whirl_sweep_run(const whirl_model *model, const whirl_sweep_opts *opts, whirl_sweep *sw,
                             whirl_error *err);

/* The first run of grid point `index` (i + n1 j) as the sweep does it,
 * returned whole (probe recorded with velocities) for phase portraits,
 * Poincaré maps and spectra at chosen values; *t1 gets the start of the
 * kept part [s], *excitation_freq ν [rad/s] (both may be NULL). */
whirl_status whirl_sweep_point_trajectory(const whirl_model *model, const whirl_sweep_opts *opts, size_t index,
                                          whirl_trajectory **tr, double *t1, double *excitation_freq,
                                          whirl_error *err);

/* Recount sw->stats' status counters over all points (after merging). */
void whirl_sweep_count(whirl_sweep *sw);

/* One point as one text line (no newline; %.17g numbers, so parsing gives
 * the same bits): "index status p1 p2 chaotic ampx ampy divx divy meanx
 * meany lyap t_stop steps n_sec [x y vx vy]...".  malloc'd string. */
whirl_status whirl_sweep_point_format(size_t index, const whirl_sweep_point *pt, char **line, whirl_error *err);
/* Parse such a line into sw (index < n1 n2, its p1, p2 equal to the grid's):
 * WHIRL_EPARSE for anything else.  *index gets the point's index. */
whirl_status whirl_sweep_point_parse(whirl_sweep *sw, const char *line, size_t *index, whirl_error *err);

/* ---- single-point analyses (src/post/poincare.c, src/post/chaos.c) ----------- */

/* Section samples of probe p of tr: every k-th sample from sample 0 with
 * t >= t1 (tr sampled at T_e / k from a section time).  sec gets 4 values
 * (x, y, vx, vy; velocities 0 when not stored) per point, capacity cap
 * points; returns the number of points (may exceed cap: then only cap are
 * written). */
size_t whirl_poincare_sample(const whirl_trajectory *tr, size_t p, size_t k, double t1, double *sec, size_t cap);

/* Wandering-trajectories criterion on two sampled signals a, b (n samples
 * each, the part [t1, T] only): amp = ½ (max a - min a), div = max |a - b|;
 * returns 1 when div > kappa amp and div > noise.  `noise` [signal units] is
 * the level below which a difference of the two runs is integration error,
 * not wandering (a coordinate the excitation leaves at rest, |x| ~ atol,
 * would otherwise be "chaotic" at random); the sweep passes
 * whirl_chaos_noise_floor.  mean (may be NULL) gets the mean of a. */
int whirl_chaos_wandering(const double *a, const double *b, size_t n, size_t stride, double kappa, double noise,
                          double *amp, double *div, double *mean);

/* Noise floor of the difference of two integrated runs of a signal with
 * midrange-free amplitude amp and mean `mean`: 10 (rtol (|mean| + 2 amp) +
 * atol) — ten times the local error bound IDA holds each run to (rtol |y| +
 * atol), with |mean| + 2 amp >= max |a|. */
double whirl_chaos_noise_floor(double amp, double mean, double rtol, double atol);

/* Largest Lyapunov exponent of the transient problem (sys, opts) by
 * Benettin's renormalisation: segments of length tau [s] from opts->t0 to
 * opts->t_end, exponents accumulated after t_from [s]; d0 the smallest companion
 * distance (state norm, SI; a segment starts at max(d0, 1e-4 |y|)).  The reference starts at opts' initial state,
 * the companion displaced along the probe's x displacement.  *steps (may be
 * NULL) gets the IDA steps. */
whirl_status whirl_lyapunov_largest(const whirl_system *sys, const whirl_transient_opts *opts, double tau,
                                    double t_from, double d0, double *lambda, long *steps, whirl_error *err);

/* ---- writers (src/post/sweep_out.c, sweep_plot.c) ------------------------------ */

/* {"analysis": "sweep", "kind", "parameters": [...], "grid", ..., "points": [...]}
 * (malloc'd string; no wall-clock time, so it is reproducible). */
whirl_status whirl_sweep_to_json(const whirl_sweep *sw, char **json, whirl_error *err);
/* CSV: bifurcation "p1,k,x,y,vx,vy" one row per section point (status rows
 * with no points get one row of NaN); chaos "p1,p2,status,chaotic_x,..."
 * one row per point.  Atomic. */
whirl_status whirl_sweep_write_csv(const whirl_sweep *sw, const char *path, whirl_error *err);
/* Bifurcation diagram: the sampled coordinate of every section point vs the
 * first parameter (a 2-D sweep draws one series per value of the second). */
whirl_status whirl_sweep_plot_bifurcation(const whirl_sweep *sw, const char *path, whirl_error *err);
/* Chaos map: one cell per grid point, regular / chaotic in x / in y / both /
 * event / failed, with a legend. */
whirl_status whirl_sweep_plot_chaos(const whirl_sweep *sw, const char *path, whirl_error *err);
/* Amplitude map: max(A_x, A_y) per cell with level contours. */
whirl_status whirl_sweep_plot_amplitude(const whirl_sweep *sw, const char *path, whirl_error *err);
/* Poincaré map (section points, coordinate vs its velocity) of one trajectory. */
whirl_status whirl_poincare_plot(const double *sec, size_t n, whirl_sweep_coord coord, const char *title,
                                 const char *path, whirl_error *err);

#ifdef __cplusplus
}
#endif
#endif
