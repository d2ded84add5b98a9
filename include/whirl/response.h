/* whirl: steady-state unbalance response, API 684 checks, balance quality,
 * deflected shape and internal loads.
 *
 * Equations.  For the system of system.h, M q'' + (C + Ω G) q' + K q = f, a
 * load synchronous with the spin, f(t) = Re(F e^{iΩt}), has the steady state
 * q(t) = Re(Q e^{iΩt}) with
 *
 *     D(Ω) Q = F,   D(Ω) = K - Ω² M + iΩ (C + Ω G).
 *
 * An unbalance me [kg m] at angle φ (from +x towards +y at spin angle 0) sits
 * at angle Ωt + φ at time t, so its centrifugal force is
 *     f_x = me Ω² cos(Ωt + φ),  f_y = me Ω² sin(Ωt + φ),
 * i.e. F_x = me Ω² e^{iφ}, F_y = -i me Ω² e^{iφ} (Re(-i e^{iθ}) = sin θ): a
 * force rotating forward (with the spin).  D is factorised once per speed,
 * sparse (UMFPACK complex LU, the symbolic analysis done once for all
 * speeds) or dense (LAPACK zgesv) for small systems; speeds run in parallel
 * (OpenMP) with results identical to a serial run.  Only the connected
 * components of D's pattern that carry load are solved (the axial and
 * torsional DOFs of a rotor loaded laterally are exactly zero).
 *
 * Amplitudes are 0-pk (zero to peak) everywhere in this API: x(t) = |X|
 * cos(Ωt + arg X) swings between -|X| and +|X|.  Writers convert to pk-pk
 * (2 |X|) on request and label every output with the convention.
 *
 * Phase (lag, degrees in [0, 360)): how far the response in a probe direction
 * trails the force that an unbalance at the reference angle (φ = 0) exerts in
 * that direction: phase_x = -arg X (force cos Ωt), phase_y = -90° - arg Y
 * (force sin Ωt = cos(Ωt - 90°)).  For a Jeffcott rotor with its unbalance at
 * φ = 0 both equal the textbook lag atan2(cΩ, k - mΩ²): 0 well below the
 * critical speed, 90° at it, towards 180° above.  An unbalance at φ shifts
 * every lag by -φ.
 *
 * Orbits.  With z = x + i y, x = Re(X e^{iΩt}), y = Re(Y e^{iΩt}):
 *     z(t) = r_f e^{iΩt} + conj(r_b) e^{-iΩt},   r_f = (X + iY)/2,  r_b = (X - iY)/2,
 * a forward circle of radius |r_f| plus a backward circle of radius |r_b|.
 * The orbit is an ellipse with semi-major axis |r_f| + |r_b| (the two
 * phasors aligned), semi-minor axis ||r_f| - |r_b||, major axis at angle
 * (arg r_f - arg r_b)/2 from +x, traversed forward (in the sense of the spin,
 * +x towards +y) when |r_f| > |r_b|, backward when |r_f| < |r_b|, and a
 * straight line when they are equal. */
#ifndef WHIRL_RESPONSE_H
#define WHIRL_RESPONSE_H

#include <complex.h>
#include <stddef.h>

#include "whirl/error.h"
#include "whirl/modal.h"
#include "whirl/model.h"
#include "whirl/system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- steady-state response ------------------------------------------------ */

typedef enum whirl_response_method {
  WHIRL_RESPONSE_AUTO = 0, /* dense up to WHIRL_RESPONSE_DENSE_MAX solved DOFs, sparse above */
  WHIRL_RESPONSE_DENSE,    /* LAPACK zgesv on the dense D(Ω) */
  WHIRL_RESPONSE_SPARSE    /* UMFPACK umfpack_zl_* (one symbolic analysis, one numeric LU per speed) */
} whirl_response_method;

#define WHIRL_RESPONSE_DENSE_MAX 200 /* solved DOFs up to which AUTO picks the dense path */
/* Sparse path: iterative refinement steps (with the same LU) while the
 * backward error exceeds WHIRL_RESPONSE_BACKWARD_TOL (about 1000 ε). */
#define WHIRL_RESPONSE_REFINE_STEPS 2
#define WHIRL_RESPONSE_BACKWARD_TOL 2e-13

typedef struct whirl_response_opts {
  const double *speeds;               /* n_speeds spin speeds Ω [rad/s], finite, >= 0, any order */
  size_t n_speeds;
  const size_t *probes;               /* n_probes FE node indexes whose x, y response is kept */
  size_t n_probes;
  const whirl_unbalance *unbalances;  /* node = FE node index (= model node index); me [kg m], phase [rad] */
  size_t n_unbalances;
  whirl_response_method method;
  int n_threads;                      /* OpenMP threads over speeds; 0 = OpenMP default, 1 = serial */
  /* Optional progress report, called from one thread only with the number
   * of speeds finished so far (not necessarily every value). */
  void (*progress)(size_t done, size_t total, void *ctx);
  void *progress_ctx;
} whirl_response_opts;

typedef struct whirl_response_stats {
  size_t n_dof;         /* live DOFs of the system */
  size_t n_solved;      /* DOFs in the loaded components, the dimension of the solved D(Ω) */
  size_t nnz;           /* stored entries of the solved D(Ω) (pattern of K, M, C, G together) */
  int method;           /* whirl_response_method used: DENSE or SPARSE */
  int n_threads;        /* threads used */
  long n_factor;        /* numeric factorisations (speeds with Ω > 0, or Ω = 0 with a load) */
  double max_residual;  /* max over speeds of the backward error ||D Q - F|| / || |D| |Q| + |F| ||
                           (infinity norms) after the solve [-]: a few ε for a stable solve */
  double min_rcond;     /* smallest reciprocal pivot ratio min|u_ii| / max|u_ii| over speeds [-]
                           (UMFPACK's estimate; for the dense path from zgesv's U), 1 if no solve */
  double seconds;       /* wall-clock time of the sweep (and refinement) [s] */
  size_t n_inserted;    /* speeds inserted by whirl_response_refine */
} whirl_response_stats;

typedef struct whirl_response {
  size_t n_speeds;
  double *speeds;       /* n_speeds, as given [rad/s] */
  size_t n_probes;
  size_t *probe;        /* n_probes FE node indexes */
  double complex *x;    /* n_probes x n_speeds, x[p * n_speeds + k]: complex 0-pk amplitude of x at
                           probe p, speed k [m]; x(t) = Re(x e^{iΩt}) */
  double complex *y;    /* same for y [m] */
  whirl_response_stats stats;
} whirl_response;

/* Unbalance response at every speed.  WHIRL_EINVAL for bad options (a probe
 * or unbalance node out of range or without live x, y DOFs, a negative or
 * non-finite speed, no unbalance), WHIRL_ESINGULAR when D(Ω) is singular at
 * a speed (an undamped resonance hit exactly; the message names the speed). */
whirl_status whirl_response_solve(const whirl_system *sys, const whirl_response_opts *opts,
                                  whirl_response **out, whirl_error *err);
void whirl_response_free(whirl_response *r);

/* For programs, not called by the library: keep large freed blocks in the
 * process (glibc mallopt: M_MMAP_THRESHOLD 256 MiB, M_TRIM_THRESHOLD
 * 512 MiB).  UMFPACK allocates and frees its factor memory (~4 MB for 4000
 * DOFs) at every speed; glibc maps and unmaps a block that size each time,
 * and on a virtual machine where a page fault costs ~40 µs those faults were
 * 70 % of a sweep and serialised the threads.  Process-wide, hence left to
 * the program (the CLI and bench/bench_unbalance call it); no-op without
 * glibc. */
void whirl_response_malloc_tune(void);

/* The unbalance load F(Ω) on the live DOFs (n complex entries [N]). */
whirl_status whirl_unbalance_load(const whirl_system *sys, const whirl_unbalance *ub, size_t n_ub,
                                  double speed, double complex *f, whirl_error *err);

/* One speed, whole vector: solve D(Ω) Q = F for a complex load F on the live
 * DOFs (n entries [N, N m]) and return Q in the full numbering (q_full:
 * n_full entries [m, rad], eliminated DOFs and unloaded components 0).  At
 * Ω = 0 this is the static solve K Q = F.  stats may be NULL. */
whirl_status whirl_response_harmonic(const whirl_system *sys, double speed, const double complex *f,
                                     whirl_response_method method, double complex *q_full,
                                     whirl_response_stats *stats, whirl_error *err);

/* ---- orbits and phase -------------------------------------------------------- */

typedef struct whirl_orbit {
  double amp_x, amp_y;     /* 0-pk amplitudes |X|, |Y| [m] */
  double phase_x, phase_y; /* phase lags (convention above) [deg], in [0, 360) */
  double r_forward;        /* forward circle radius |X + iY| / 2 [m] */
  double r_backward;       /* backward circle radius |X - iY| / 2 [m] */
  double major, minor;     /* semi-axes |r_f| + |r_b|, ||r_f| - |r_b|| [m] (0-pk) */
  double angle;            /* direction of the major axis from +x towards +y [deg], in (-90, 90] */
  whirl_whirl_dir whirl;   /* FORWARD, BACKWARD, or NONE for a straight line (or no motion) */
} whirl_orbit;

/* |r_f| and |r_b| closer than this fraction of their sum: a straight line. */
#define WHIRL_ORBIT_LINE_REL 1e-9

void whirl_orbit_from_xy(double complex x, double complex y, whirl_orbit *o);

/* ---- peaks, amplification factor, API 684 separation margins -------------- */

typedef enum whirl_verdict {
  WHIRL_VERDICT_NONE = 0, /* no operating range given: nothing to judge */
  WHIRL_VERDICT_PASS,
  WHIRL_VERDICT_FAIL
} whirl_verdict;

typedef enum whirl_margin_side {
  WHIRL_SIDE_BELOW = 0, /* peak below the minimum operating speed */
  WHIRL_SIDE_ABOVE,     /* peak above the maximum continuous speed */
  WHIRL_SIDE_INSIDE     /* peak inside the operating range */
} whirl_margin_side;

/* Operating speed range [rad/s]: min <= max, both > 0. */
typedef struct whirl_operating_range {
  double min, max;
} whirl_operating_range;

typedef struct whirl_peak {
  size_t index;          /* sample with the local maximum */
  double speed;          /* peak speed N_c [rad/s]: vertex of the parabola through the 3 samples */
  double amp;            /* peak amplitude (same unit as the input curve) */
  double n1, n2;         /* half-power speeds N_1 < N_c < N_2 where amp / sqrt(2) is crossed,
                            linearly interpolated [rad/s]; NaN when the curve does not fall that
                            low before the sweep ends or a higher point is met */
  double af;             /* amplification factor N_c / (N_2 - N_1) [-]; NaN when n1 or n2 is NaN */
  size_t band_samples;   /* samples strictly between N_1 and N_2 (0 when either is NaN); fewer
                            than WHIRL_PEAK_MIN_BAND_SAMPLES: the sweep is too coarse for the AF */
  int refined;           /* 1 when whirl_response_refine inserted speeds at this peak */
  /* API 684 (needs an operating range; NaN / NONE otherwise): */
  whirl_margin_side side;
  double sm_required;    /* required separation margin [%] (0 when AF < 2.5) */
  double sm_actual;      /* 100 (N_min - N_c) / N_min below, 100 (N_c - N_max) / N_max above,
                            minus the distance to the nearer end in the same measure inside [%] */
  whirl_verdict verdict;
} whirl_peak;

/* API 684 required separation margin for amplification factor af [%]:
 *   AF < 2.5: 0 (critically damped, no margin required);
 *   else below: min(16, 17 (1 - 1/(AF - 1.5))), above: min(26, 10 + 17 (1 - 1/(AF - 1.5))).
 * A NaN af (half-power points not found) takes the caps, 16 and 26. */
void whirl_api684_required_margin(double af, double *below_pct, double *above_pct);

/* Side, actual and required margin and verdict of a peak against range op. */
void whirl_api684_judge(whirl_peak *pk, const whirl_operating_range *op);

/* Local maxima of amp over speeds (ascending, n >= 3; the end samples are
 * never peaks), each with its half-power amplification factor and, when op
 * is not NULL, its API 684 verdict.  *peaks is malloc'd (NULL when none). */
whirl_status whirl_find_peaks(const double *speeds, const double *amp, size_t n,
                              const whirl_operating_range *op, whirl_peak **peaks, size_t *n_peaks,
                              whirl_error *err);

#define WHIRL_PEAK_MIN_BAND_SAMPLES 5 /* see whirl_peak.band_samples */

/* ---- balance quality -------------------------------------------------------- */

/* ISO 21940-11:2016 (formerly ISO 1940-1), permissible residual unbalance of
 * a rigid rotor of balance quality grade G [mm/s] (G2.5 -> 2.5), mass
 * [kg] at the maximum service speed Ω [rad/s]:
 *     e_per = 1000 G / Ω  [g mm / kg = µm],   U_per = e_per m  [g mm].
 * Either output may be NULL. */
whirl_status whirl_iso21940_residual(double grade_mm_s, double mass_kg, double speed_rad_s,
                                     double *u_per_g_mm, double *e_per_um, whirl_error *err);

/* API 684 (2005) Level I / API 617 test unbalance U = 6350 W / N [g mm] with
 * W the static journal load [kg] and N the maximum continuous speed [rpm]
 * (= 4 W / N oz in with W in lb). */
whirl_status whirl_api684_test_unbalance(double journal_load_kg, double mcs_rpm, double *u_g_mm,
                                         whirl_error *err);

/* "G2.5", "g6.3" or "2.5" -> 2.5 [mm/s]; > 0 and finite. */
whirl_status whirl_parse_balance_grade(const char *text, double *grade_mm_s, whirl_error *err);

/* ---- internal loads ---------------------------------------------------------- */

/* Stress resultants at one end of one rod element: the force and moment the
 * part of the shaft at larger z exerts across the section on the part at
 * smaller z, in global axes, as complex amplitudes (r(t) = Re(R e^{iΩt})).
 * From the element end forces f_e = (K_e - Ω² M_e + iΩ² G_e) q_e (stiffness
 * plus the element's own consistent inertia and gyroscopic moments; rods
 * carry no damping): R = f_e at the element's right end and -f_e at its
 * left end.  Lumped masses, bearings and loads act at the nodes, so R jumps
 * there between the two elements that meet.  Sign check: a beam simply
 * supported at z = 0 and L with a force +P x̂ at z = a has, for z < a,
 * Vx = P b / L and My = -P b z / L (b = L - a). */
typedef struct whirl_load_station {
  size_t element;       /* element index (rods in model order, elements by increasing z) */
  size_t node;          /* FE node of this end */
  int end;              /* 0 = the element's end at smaller z, 1 = at larger z */
  double z;             /* axial position [m] */
  double complex r[6];  /* Vx, Vy [N], N (axial) [N], Mx, My [N m], T (torque) [N m] */
  double shear;         /* max over time of |(Vx, Vy)| [N]: semi-major of their ellipse (0-pk) */
  double moment;        /* max over time of |(Mx, My)| [N m], likewise (0-pk) */
} whirl_load_station;

typedef struct whirl_internal_loads {
  double speed;                 /* Ω [rad/s] */
  size_t n_stations;            /* 2 per rod element */
  whirl_load_station *station;  /* sorted by z, then end (the left-element end first) */
} whirl_internal_loads;

/* model: the model sys was assembled from; q_full: the response vector at
 * speed (whirl_response_harmonic). */
whirl_status whirl_internal_loads_compute(const whirl_model *model, const whirl_system *sys, double speed,
                                          const double complex *q_full, whirl_internal_loads **out,
                                          whirl_error *err);
void whirl_internal_loads_free(whirl_internal_loads *l);

/* ---- writers ------------------------------------------------------------------ */

typedef enum whirl_amplitude_kind {
  WHIRL_AMP_0PK = 0, /* zero to peak, |X| */
  WHIRL_AMP_PKPK     /* peak to peak, 2 |X| */
} whirl_amplitude_kind;

const char *whirl_amplitude_name(whirl_amplitude_kind k); /* "0-pk", "pk-pk" */
const char *whirl_verdict_name(whirl_verdict v);          /* "n/a", "pass", "fail" */
const char *whirl_margin_side_name(whirl_margin_side s);  /* "below", "above", "inside" */

/* Peaks of each probe's major semi-axis (the amplitude in the worst
 * direction), with API 684 judgement when op is not NULL. */
typedef struct whirl_response_peaks {
  size_t n;
  whirl_peak *peak;  /* n peaks */
  size_t *probe;     /* n: probe index (into whirl_response.probe) of each peak */
} whirl_response_peaks;

whirl_status whirl_response_peaks_find(const whirl_response *r, const whirl_operating_range *op,
                                       whirl_response_peaks *out, whirl_error *err);

/* Adaptive refinement of under-resolved peaks: around every peak with fewer
 * than WHIRL_PEAK_MIN_BAND_SAMPLES samples in its half-power band (or with a
 * half-power point missing because the band is narrower than the sweep
 * step), local sweeps of WHIRL_PEAK_REFINE_POINTS speeds are solved,
 * re-centred and re-sized until the band holds WHIRL_PEAK_REFINE_BAND samples
 * (at most WHIRL_PEAK_REFINE_ITER sweeps per peak, inside the original
 * range).  Once the band is known the local speeds are N_c + (BW/2) tan θ
 * for θ uniform in ±WHIRL_PEAK_REFINE_THETA degrees: evenly spaced in the
 * phase of a single-DOF resonance, so half of them fall inside the band and
 * the polar plot's circle is evenly sampled.  Every solved speed is inserted into r (all probes; speeds stay
 * ascending), then the peaks are found again on the merged curve, so curves,
 * peaks and writers agree; peaks whose band or maximum gained inserted
 * speeds have refined = 1.  opts: those of the sweep r came from (its speeds
 * are not used); r->stats accumulates the extra factorisations. */
#define WHIRL_PEAK_REFINE_POINTS 41
#define WHIRL_PEAK_REFINE_BAND 16
#define WHIRL_PEAK_REFINE_ITER 6
#define WHIRL_PEAK_REFINE_THETA 80.0 /* [deg] */
whirl_status whirl_response_refine(const whirl_system *sys, const whirl_response_opts *opts, whirl_response *r,
                                   const whirl_operating_range *op, whirl_response_peaks *peaks, whirl_error *err);
void whirl_response_peaks_free(whirl_response_peaks *pk);

/* Everything the writers need about one run. */
typedef struct whirl_response_report {
  const whirl_model *model;             /* for bearing positions in the shape plot; may be NULL */
  const char *title;                    /* plot title suffix (the model's title); may be NULL */
  const whirl_system *sys;
  const whirl_response *resp;
  const whirl_response_peaks *peaks;    /* may be NULL */
  const whirl_operating_range *operating;   /* may be NULL */
  whirl_amplitude_kind amplitude;
  /* deflected shape at one speed (all NULL when not asked for): */
  const double complex *shape_q;        /* n_full response vector at shape_speed [m, rad] */
  double shape_speed;                   /* [rad/s] */
  const whirl_internal_loads *loads;
  double orbit_speed;                   /* speed of the orbit plot [rad/s] (nearest sweep speed) */
} whirl_response_report;

/* {"speeds_rad_s": [...], "amplitude": "0-pk", "phase": "...", "units": {...},
 *  "probes": [{"node", "z_m", "amp_x", "phase_x", "amp_y", "phase_y", "major", "minor",
 *              "angle_deg", "whirl"}], "peaks": [{"probe", "speed_rad_s", "amp", "af",
 *  "n1_rad_s", "n2_rad_s", "side", "sm_required_pct", "sm_actual_pct", "verdict"}],
 *  "operating_rad_s": [min, max] | null, "solver": {...}, "shape": {...} (with a shape)}.
 * Probe "node" is the user label.  Non-finite numbers are null. */
whirl_status whirl_response_to_json(const whirl_response_report *rep, char **json, whirl_error *err);

/* One row per speed: speed_rad_s, speed_rpm, then per probe amp/phase of x
 * and y, major, minor (headers carry units and the amplitude convention). */
whirl_status whirl_response_to_csv(const whirl_response_report *rep, char **csv, whirl_error *err);

/* Plots through whirl_plot (by extension: .svg, .png, .pdf):
 *   bode:  amplitude [µm] and phase lag [deg] vs speed [rpm], x and y of every probe,
 *          peaks marked with their AF, the operating range shaded;
 *   polar: Re, Im of each probe's x response (phase lag clockwise: spin is counter-clockwise);
 *   orbit: the orbit of each probe at rep->orbit_speed (nearest sweep speed), a dot at spin
 *          angle 0 and an open dot 30° later (the sense of travel);
 *   shape: orbit semi-axes along the shaft, bending moment and shear force (needs shape_q and
 *          loads). */
whirl_status whirl_response_plot_bode(const whirl_response_report *rep, const char *path, whirl_error *err);
whirl_status whirl_response_plot_polar(const whirl_response_report *rep, const char *path, whirl_error *err);
whirl_status whirl_response_plot_orbit(const whirl_response_report *rep, const char *path, whirl_error *err);
whirl_status whirl_response_plot_shape(const whirl_response_report *rep, const char *path, whirl_error *err);

/* The same figures, not saved: *out is the caller's (whirl_plot_free), for
 * embedding (whirl_plot_svg). */
typedef enum whirl_response_plot_kind {
  WHIRL_RESPONSE_PLOT_BODE = 0,
  WHIRL_RESPONSE_PLOT_POLAR,
  WHIRL_RESPONSE_PLOT_ORBIT,
  WHIRL_RESPONSE_PLOT_SHAPE
} whirl_response_plot_kind;
struct whirl_plot;
whirl_status whirl_response_figure(const whirl_response_report *rep, whirl_response_plot_kind kind,
                                   struct whirl_plot **out, whirl_error *err);

#ifdef __cplusplus
}
#endif
#endif
