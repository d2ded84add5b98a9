/* whirl: transient response in the time domain (SUNDIALS IDA).
 *
 * Equations.  With live DOFs q (system.h), their velocities v, the spin angle
 * φ and speed Ω = φ' about +z, and the internal states s of the nonlinear
 * elements, IDA solves the residual form F(t, y, y') = 0 of
 *
 *     q' - v = 0                                          (massive DOFs)
 *     M v' + (C + Ω G) v + K q = f_static + f_nl(q, v, φ, Ω, s, t)
 *                                + f_unb(φ, Ω, Ω') + f_base(t) + f_ext(t)
 *     φ' - Ω = 0
 *     Jp Ω' + Σ_u me_u (a_yu cos θ_u - a_xu sin θ_u) = T(t, Ω)
 *     s' = state_rate(q, v, φ, Ω, s, t)
 *
 * y = (q, v, φ, Ω, s).  A live DOF without mass (M row zero: a rotation of a
 * point mass with a tilt spring, a housing node) has no velocity state: its
 * velocity is q' itself and its row is a first-order (damped) or algebraic
 * (undamped) equation, so the DAE stays of index 1.  Consistent initial
 * derivatives: one linear solve with dF/dy' when every live DOF has mass (F
 * is affine in y' then), IDACalcIC (IDA_YA_YDP_INIT with the id vector)
 * otherwise.
 *
 * Unbalance with the spin angle as a state.  An unbalance me = m e at phase
 * β sits at r = e (cos θ, sin θ), θ = φ + β, relative to its node; its
 * inertial force on the rotor is -m r'' with r'' = e (-Ω² cos θ - Ω' sin θ,
 * -Ω² sin θ + Ω' cos θ), i.e.
 *     f_x = me (Ω² cos θ + Ω' sin θ),   f_y = me (Ω² sin θ - Ω' cos θ),
 * which at constant speed is the force of response.h.  The spin equation
 * carries the reaction: Lagrange's equation for φ with the kinetic energy
 * cross term me φ' (-x' sin θ + y' cos θ) gives the torque
 * me (a_y cos θ - a_x sin θ) (a = the node's lateral acceleration; the
 * m e² term is dropped against Jp).  With it the energy
 *     E = ½ v'Mv + ½ q'Kq + ½ Jp Ω² + Σ_u me_u Ω (-x'_u sin θ_u + y'_u cos θ_u)
 * is conserved by an undamped, torque-free model (tested); this is the
 * Sommerfeld coupling that lets a weak drive stall at a critical speed.
 * Set opts.no_unbalance_torque to drop it.
 *
 * Spin.  WHIRL_SPIN_FREE integrates the spin equation with the torques
 * below (Jp = sys->total_Jp unless opts.Jp is set); WHIRL_SPIN_PRESCRIBED
 * fixes Ω = speed0 and φ = phi0 + speed0 (t - t0) and drops both states.
 * A free spin-down stops at an event when Ω falls to opts.stop_speed
 * (default 0: a constant friction torque would otherwise drive the rotor
 * backwards); a negative stop_speed never stops.
 *
 * Base motion.  The ground moves as u_g,d(t) = amp[d] sin(ν t + phase[d])
 * in each direction d of (x, y, z, θx, θy, θz).  Every linear bearing to
 * ground in `bearings` (the model's table) then pulls with K_b u_g + C_b u_g'
 * (its force law f = -K_b (q - u_g) - C_b (q' - u_g')), and every nonlinear
 * element attached to one node sees q - u_g, q' - u_g'.  Elements between
 * two nodes and node-to-node bearings see relative motion and are not
 * affected.  Displacements in the results stay absolute.
 *
 * Jacobian.  dF/dy + c_j dF/dy' is assembled from M, C, G, K, the elements'
 * analytic dfdq, dfdqd (whirl_system_nl_eval triplets), G v for the Ω column,
 * the unbalance and torque derivatives; columns the element interface does
 * not provide (element forces and state rates with respect to φ, Ω and the
 * states) are forward differences.  Dense (SUNDenseMatrix + LAPACK-free
 * SUNLinSol_Dense) up to WHIRL_TRANSIENT_DENSE_MAX equations, KLU sparse
 * (CSC, fixed pattern) above, or as chosen.
 *
 * Events.  Each nonlinear element with a margin() is an IDA root function
 * (direction: margin decreasing through 0).  At a root the run stops, the
 * trajectory ends at the root time, the status is WHIRL_OK and
 * result->event says which element (its model source position) and what
 * ("contact", "film rupture").  An element whose margin is <= 0 at t0 is
 * WHIRL_EINVAL.  An element that refuses to be evaluated past its event
 * (its force fails where its margin is <= 0) ends the run at that event too,
 * located at IDA's last accepted step.  Integrator failure (step size underflow, no convergence) is
 * WHIRL_ENOCONV; *out then still holds the samples up to the failure.
 *
 * Output.  Samples at t0, t0 + dt_out, ..., t_end (IDA_NORMAL to each output
 * time: IDA interpolates with its own polynomial, so dt_out does not limit
 * the step and a fine dt_out for spectra costs only storage). */
#ifndef WHIRL_TRANSIENT_H
#define WHIRL_TRANSIENT_H

#include <stddef.h>

#include "whirl/error.h"
#include "whirl/model.h"
#include "whirl/system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- torques on the spin ------------------------------------------------------ */

typedef enum whirl_torque_kind {
  WHIRL_TORQUE_CONSTANT = 0, /* T = value [N m] */
  WHIRL_TORQUE_VISCOUS,      /* T = value Ω, value = c [N m s/rad] */
  WHIRL_TORQUE_TABLE_SPEED,  /* T = table(Ω), x = speeds [rad/s] */
  WHIRL_TORQUE_TABLE_TIME    /* T = table(t), x = times [s] */
} whirl_torque_kind;

typedef enum whirl_torque_role {
  WHIRL_TORQUE_RESIST = 0, /* subtracted: a positive value opposes +z spin (bearing drag, windage) */
  WHIRL_TORQUE_DRIVE       /* added: a motor */
} whirl_torque_role;

typedef enum whirl_interp {
  WHIRL_INTERP_LINEAR = 0,  /* piecewise linear */
  WHIRL_INTERP_MONOTONE     /* monotone piecewise cubic Hermite (Fritsch & Carlson, SIAM J. Numer.
                               Anal. 17 (1980) 238-246): C1, no overshoot between the points */
} whirl_interp;

typedef struct whirl_torque {
  whirl_torque_kind kind;
  whirl_torque_role role;
  double value;        /* CONSTANT: torque [N m]; VISCOUS: coefficient [N m s/rad]; tables: unused */
  size_t n;            /* table points, >= 2 */
  const double *x;     /* n abscissae, strictly increasing (speed [rad/s] or time [s]) */
  const double *y;     /* n torques [N m]; held constant outside [x[0], x[n-1]] */
  whirl_interp interp;
} whirl_torque;

/* Value of one torque term (its sign as given, before the role) at time t
 * and speed Ω, and its derivative with respect to Ω (may be NULL). */
double whirl_torque_eval(const whirl_torque *tq, double t, double speed, double *dT_dspeed);
/* Check a torque term (finite values, table sorted); WHIRL_EINVAL with a message. */
whirl_status whirl_torque_check(const whirl_torque *tq, whirl_error *err);

/* ---- options ---------------------------------------------------------------------- */

typedef enum whirl_spin_mode {
  WHIRL_SPIN_FREE = 0,   /* φ, Ω are states; Jp Ω' = T */
  WHIRL_SPIN_PRESCRIBED  /* Ω = speed0 constant, φ = phi0 + speed0 (t - t0) */
} whirl_spin_mode;

typedef enum whirl_transient_ls {
  WHIRL_TRANSIENT_LS_AUTO = 0, /* dense up to WHIRL_TRANSIENT_DENSE_MAX equations, KLU above */
  WHIRL_TRANSIENT_LS_DENSE,    /* SUNDenseMatrix + SUNLinSol_Dense */
  WHIRL_TRANSIENT_LS_KLU       /* SUNSparseMatrix (CSC) + SUNLinSol_KLU */
} whirl_transient_ls;

/* Integrator defaults (whirl_transient_opts fields left 0). */
#define WHIRL_TRANSIENT_DEFAULT_RTOL 1e-6   /* relative tolerance [-] */
#define WHIRL_TRANSIENT_DEFAULT_ATOL_Q 1e-12 /* on displacements [m, rad] */

#define WHIRL_TRANSIENT_DENSE_MAX 50 /* dense LU O(n^3), its solves O(n^2): KLU wins above ~50 (bench) */

typedef struct whirl_transient_base_motion {
  double amp[6];                  /* ground displacement amplitude per direction (x, y, z, θx, θy, θz) [m, rad] */
  double phase[6];                /* phase of each direction [rad] */
  double freq;                    /* ν [rad/s], > 0 */
  const whirl_bearing *bearings;  /* the model's bearings (node = FE node index); those with
                                     to == WHIRL_GROUND transmit the motion */
  size_t n_bearings;
} whirl_transient_base_motion;

typedef struct whirl_transient_opts {
  double t0;                     /* start time [s] */
  double t_end;                  /* end time [s], > t0 */
  double dt_out;                 /* output interval [s], > 0; the last sample is at t_end */

  /* spin */
  whirl_spin_mode spin;
  double speed0;                 /* Ω(t0) [rad/s] */
  double phi0;                   /* φ(t0) [rad] */
  double Jp;                     /* polar inertia of the spin equation [kg m^2]; 0 = sys->total_Jp */
  const whirl_torque *torques;   /* n_torques terms summed: T = Σ drive - Σ resist */
  size_t n_torques;
  double stop_speed;             /* free spin: stop (event) when Ω falls to this [rad/s]; < 0: never.
                                    Ignored when speed0 <= stop_speed (run-ups) */

  /* loads */
  const whirl_unbalance *unbalances; /* node = FE node index (needs live, massive x and y) */
  size_t n_unbalances;
  int no_unbalance_torque;       /* 1: drop the unbalance reaction in the spin equation */
  const whirl_transient_base_motion *base; /* NULL: fixed ground */
  /* Optional time-dependent load: f (n live entries, zeroed by the caller of
   * the callback) += f_ext(t) [N, N m].  Returns non-zero on failure. */
  int (*force)(double t, double *f, void *ctx);
  void *force_ctx;

  /* initial state */
  const double *q_init;          /* n_full displacements; NULL: the static operating point
                                    (whirl_static_solve_nonlinear_at speed0, with f_static) */
  const double *q_offset;        /* n_full added to it (an initial lateral offset); NULL: none */
  const double *qd_init;         /* n_full initial velocities; NULL: at rest */
  const double *s_init;          /* whirl_system_nl_n_states(sys) initial states; NULL: zeros */

  /* model variant */
  double rayleigh_beta;          /* stiffness-proportional damping C += β K [s]; 0: none.  Gives mode r
                                    the damping ratio β ω_r / 2: a finite-element mesh's highest modes,
                                    which an undamped run started from an offset must resolve, die out
                                    (β = 1e-6 s: ζ = 0.25 at 5e5 rad/s, 3e-5 at 60 rad/s) */
  int linearize;                 /* 1: replace the nonlinear elements by their linearisation at
                                    the initial operating point and speed0
                                    (whirl_system_linearize), with the constant force that keeps
                                    that point in equilibrium; no events */

  /* integrator */
  whirl_transient_ls ls;
  double rtol;                   /* relative tolerance [-]; 0: 1e-6 */
  double atol_q;                 /* absolute tolerance on displacements [m, rad]; 0: 1e-12 */
  double atol_v;                 /* on velocities [m/s, rad/s]; 0: 1e-9 */
  double atol_phi;               /* on the spin angle [rad]; 0: 1e-6 */
  double atol_speed;             /* on the spin speed [rad/s]; 0: 1e-6 */
  double atol_s;                 /* on internal states [their units]; 0: 1e-9 */
  double max_step;               /* largest internal step [s]; 0: no limit */
  double min_step;               /* smallest internal step [s]; 0: 1e-12 min(t_end - t0, dt_out).  Stops
                                    a run that creeps towards a state an element refuses.  Relative
                                    to the output interval, not only the span: a long run of a model
                                    with a fast initial layer (seed 002: journal films on light
                                    sleeves, time constant ~2e-11 s) must still resolve it */
  int max_order;                 /* highest BDF order, 1..5; 0: 5.  Orders above 2 are not A-stable: an
                                    undamped model with excited modes far above the resolved ones
                                    (fine shaft meshes) may run faster with 2 */
  long max_steps;                /* total internal steps before giving up; 0: 10^7 */

  /* recording */
  const size_t *probes;          /* FE node indexes whose 6 DOFs are recorded; NULL: all nodes */
  size_t n_probes;
  int store_velocity;            /* 1: also record the probes' velocities */
  /* Optional progress report after each sample. */
  void (*progress)(double t, double t0, double t_end, void *ctx);
  void *progress_ctx;
} whirl_transient_opts;

/* Defaults: t0 = 0, SPIN_FREE, stop_speed = 0, rtol 1e-6 (the zero fields
 * documented above), everything else 0/NULL.  t_end, dt_out are the
 * caller's. */
whirl_transient_opts whirl_transient_opts_default(void);

/* ---- the model's loads (src/solve/transient_model.c) ---------------------------- */

/* What whirl_transient_opts_from_model allocates for the options it fills
 * (the base-motion record, the harmonic loads' live-DOF table); opaque. */
typedef struct whirl_transient_model_loads whirl_transient_model_loads;

/* Fill the load and spin fields of *opts from the model `model` that `sys`
 * was assembled from (FE node index = model node index):
 *   - opts->unbalances, n_unbalances = the model's unbalances;
 *   - opts->base = model->base_motion with the model's bearings, when present
 *     (base_motion.present), else NULL;
 *   - opts->force = the model's harmonic loads, f = amp sin(freq t + phase)
 *     on the node's live DOFs, plus whatever opts->force was on entry (it is
 *     kept and called first, with its own ctx);
 *   - opts->speed0 = model->operating.speed when the model gives one (> 0),
 *     else unchanged.
 * Every other field is left as it is, so call it on
 * whirl_transient_opts_default() (or the caller's options) and override
 * afterwards (command-line options).  *loads owns what the options point to;
 * `model` must outlive the options too (they point into its tables).
 * WHIRL_EINVAL (with the entry's source position) for a harmonic load on an
 * eliminated DOF or a non-finite / non-positive frequency; WHIRL_ENOMEM. */
whirl_status whirl_transient_opts_from_model(const whirl_model *model, const whirl_system *sys,
                                             whirl_transient_opts *opts, whirl_transient_model_loads **loads,
                                             whirl_error *err);
void whirl_transient_model_loads_free(whirl_transient_model_loads *loads);

/* ---- initial offsets ------------------------------------------------------------- */

/* One initial offset: (node, dof) moves by value. */
typedef struct whirl_offset {
  size_t node;  /* FE node index */
  int dof;      /* WHIRL_DOF_X .. WHIRL_DOF_TZ */
  double value; /* [m, rad] */
} whirl_offset;

/* Initial offsets as the rotor would take them when pushed: the static
 * deflection of the tangent system at the static operating point at spin
 * speed `speed` [rad/s] (whirl_static_solve_nonlinear_at, then
 * whirl_system_linearize there, with speed-dependent bearings at that
 * speed) under point loads at the terms' (node, dof), their sizes chosen so
 * that every listed (node, dof) moves by exactly its value (one small dense
 * solve over the terms' unit-load shapes; with one term, the shape scaled);
 * the result is added into q_offset (n_full, accumulated).  Listed DOFs are
 * prescribed, the others follow statically: an x push alone also moves y
 * through a film's cross-coupled stiffness, while pushing x and y together
 * gives exactly (x, y).  WHIRL_ESINGULAR when the terms are not independent
 * (the same DOF twice).  Pass
 * the transient's speed0: a rotor on oil films has no operating point and no
 * film stiffness at rest.  A flexible rotor displaced this
 * way starts without the shaft's high modes that displacing one node alone
 * would excite (they would force IDA to resolve them).  WHIRL_ESINGULAR
 * when the rotor is free in that direction (no support: use a rigid
 * translation instead); the static solve's error (WHIRL_ENOCONV, ...) when
 * there is no operating point at that speed. */
whirl_status whirl_transient_static_offset_at(const whirl_system *sys, double speed, const whirl_offset *terms,
                                              size_t n_terms, double *q_offset, whirl_error *err);
/* The same at speed 0 (rotors whose supports do not depend on the speed). */
whirl_status whirl_transient_static_offset(const whirl_system *sys, const whirl_offset *terms, size_t n_terms,
                                           double *q_offset, whirl_error *err);

/* ---- results ---------------------------------------------------------------------- */

typedef enum whirl_event_kind {
  WHIRL_EVENT_NONE = 0,  /* ran to t_end */
  WHIRL_EVENT_ELEMENT,   /* a nonlinear element's margin reached 0 (contact, film rupture) */
  WHIRL_EVENT_STOP_SPEED /* the free spin fell to opts.stop_speed (the rotor stopped) */
} whirl_event_kind;

typedef struct whirl_transient_event {
  whirl_event_kind kind;
  double t;            /* time of the event [s] */
  double speed;        /* Ω at the event [rad/s] */
  size_t element;      /* index into sys->nl (ELEMENT) */
  whirl_srcpos pos;    /* the element's model entry (0:0 when built in code) */
  char type[32];       /* element type name ("magnet_stack") */
  char what[64];       /* what happened ("contact", "film rupture", "stop speed") */
  char message[256];   /* one line for users: "t = 12.3 s, 61.3 rad/s: magnet_stack (line 14:5): contact" */
} whirl_transient_event;

typedef struct whirl_transient_stats {
  long n_steps;          /* IDA internal steps */
  long n_res_evals;      /* residual evaluations by IDA (IDAGetNumResEvals) */
  long n_jac_evals;      /* Jacobian evaluations */
  long n_lin_setups;     /* linear solver setups (factorisations) */
  long n_nonlin_iters;   /* Newton iterations */
  long n_nonlin_fails;   /* Newton convergence failures */
  long n_err_fails;      /* local error test failures */
  long n_root_evals;     /* root (event) function evaluations */
  int last_order;        /* BDF order of the last step */
  double last_step;      /* last step size [s] */
  double t_reached;      /* last time integrated to [s] */
  size_t n_eq;           /* equations (length of y) */
  size_t n_massless;     /* live DOFs without mass (no velocity state) */
  size_t jac_nnz;        /* stored Jacobian entries (n_eq^2 for dense) */
  int ls;                /* linear solver used: WHIRL_TRANSIENT_LS_DENSE or _KLU */
  double rtol;           /* relative tolerance used [-] */
  double seconds;        /* wall-clock time of the integration incl. set-up [s] */
} whirl_transient_stats;

typedef struct whirl_trajectory {
  size_t n_samples;
  double *t;             /* n_samples times [s] */
  size_t n_probes;
  size_t *probe;         /* n_probes FE node indexes */
  long *probe_label;     /* their user ids (WHIRL_NODE_GENERATED for interior nodes) */
  double *probe_z;       /* their axial positions [m] */
  double *q;             /* n_samples x 6 n_probes: q[k * 6 n_probes + 6 p + d] = DOF d (x, y, z,
                            θx, θy, θz) of probe p at sample k [m, rad], absolute */
  double *qd;            /* same layout, velocities [m/s, rad/s]; NULL unless store_velocity */
  size_t n_states;       /* internal states of the nonlinear elements (whirl_system_nl_n_states of the
                            integrated system; 0 for a linearised run) */
  double *s;             /* n_samples x n_states: s[k * n_states + j] = state j at sample k, element
                            order [the states' units, e.g. N for Bouc-Wen]; NULL when n_states == 0 */
  double *phi;           /* n_samples spin angle [rad] */
  double *speed;         /* n_samples spin speed Ω [rad/s] */
  double *q_operating;   /* 6 n_probes: the operating point (q_init or the static solution) at the
                            probes [m, rad], from which the vibration is measured */
  int linearized;        /* 1 when opts.linearize was used */
  whirl_transient_event event;
  whirl_transient_stats stats;
} whirl_trajectory;

/* Integrate from t0 to t_end (or an event).  WHIRL_EINVAL for bad options
 * (message names the field), WHIRL_ENOCONV when IDA fails (partial result in
 * *out), WHIRL_ELIMIT when the samples would exceed WHIRL_TRANSIENT_MAX_VALUES. */
#define WHIRL_TRANSIENT_MAX_VALUES ((size_t)1 << 28) /* stored doubles (2 GiB) */
whirl_status whirl_transient_solve(const whirl_system *sys, const whirl_transient_opts *opts,
                                   whirl_trajectory **out, whirl_error *err);
void whirl_trajectory_free(whirl_trajectory *tr);

/* Probe index of FE node `fe_node` in tr, -1 when not recorded. */
long whirl_trajectory_probe(const whirl_trajectory *tr, size_t fe_node);

/* ---- post-processing of a trajectory ------------------------------------------ */

/* Radial vibration r_k = |(x, y)_k - (x, y)_operating| of probe p at every
 * sample (r: n_samples) [m]. */
whirl_status whirl_trajectory_radial(const whirl_trajectory *tr, size_t p, double *r, whirl_error *err);

/* Envelope of the radial vibration: the maximum of r over consecutive
 * windows of `window` samples (env, t_mid: n_windows = ceil(n / window)
 * entries, caller-allocated), with the mean speed per window. */
whirl_status whirl_trajectory_envelope(const whirl_trajectory *tr, size_t p, size_t window, double *env,
                                       double *t_mid, double *speed_mid, whirl_error *err);

/* The resonance passage: the sample with the largest radial vibration of
 * probe p after time t_from [s] (skip the initial transient), its time [s],
 * speed [rad/s] and amplitude [m]. */
whirl_status whirl_trajectory_peak(const whirl_trajectory *tr, size_t p, double t_from, double *t_peak,
                                   double *speed_peak, double *r_peak, whirl_error *err);

/* ---- writers (src/post/transient_out.c) --------------------------------------- */

/* Time histories as CSV: t, phi, speed, then per probe the 6 DOFs (and
 * velocities when stored), header "t [s],phi [rad],speed [rad/s],n1_x [m],...".
 * Written atomically. */
whirl_status whirl_trajectory_write_csv(const whirl_trajectory *tr, const char *path, whirl_error *err);
/* The same as a MATLAB level-5 MAT file (matio): variables t, phi, speed (column
 * vectors), q (n_samples x 6 n_probes, column 6 p + d), qd when stored,
 * probe_label, probe_z, q_operating.  Written atomically. */
whirl_status whirl_trajectory_write_mat(const whirl_trajectory *tr, const char *path, whirl_error *err);
/* JSON summary (malloc'd string): samples, times, event, statistics, per probe
 * the peak radial vibration after t_from with its time and speed. */
whirl_status whirl_trajectory_summary_json(const whirl_trajectory *tr, double t_from, char **json,
                                           whirl_error *err);

/* ---- plots (src/post/transient_plot.c) ------------------------------------------ */

/* Orbits (y vs x relative to the operating point, every probe) [mm]. */
whirl_status whirl_trajectory_plot_orbit(const whirl_trajectory *tr, const char *path, whirl_error *err);
/* Spin speed vs time [rad/s]. */
whirl_status whirl_trajectory_plot_speed(const whirl_trajectory *tr, const char *path, whirl_error *err);
/* Radial vibration and its envelope vs time (top) and vs speed (bottom) [mm]. */
whirl_status whirl_trajectory_plot_envelope(const whirl_trajectory *tr, const char *path, whirl_error *err);

#ifdef __cplusplus
}
#endif
#endif
