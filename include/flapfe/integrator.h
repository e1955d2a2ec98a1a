/**
 * @file
 * flapfe/integrator.h - host-driven time integration of the wing carried by a
 * prescribed motion, and the loads it puts on its root.
 *
 * Units: SI (s, m, N, N m), radians.
 *
 * Equations of motion in the body frame (doc/theory.md, sections 4-6):
 *   M q'' + (G + C) q' + (K + K_G + K_ww + K_wd) q = F_in + F_aero + F_ext,
 * with the rotating-frame terms re-combined from the model's basis matrices
 * at every step for the kinematic state at that time, C = a M + b K Rayleigh
 * damping (none by default, as in the paper), and the clamps enforced by the
 * model's penalty.
 *
 * The right-hand side is a sum of load terms: the rigid-motion inertia F_in
 * (with a motion), the aerodynamic model (with an aero handle) and any host
 * load callbacks (flapfe_integrator_add_load). A term may bring constant
 * matrices (added mass, aerodynamic damping and stiffness), which move to the
 * left side, and may depend on the structural state; then every step
 * iterates on those loads, re-using the step's factorisation, until the
 * change of the state-dependent load in a pass is below load_tol relative to
 * that load (flapfe_integrator_step_stats reports the passes).
 *
 * A von Karman model (flapfe_model_options.geometry) has the plate's internal
 * force f_int(q) in place of K q: its non-linear part is a state-dependent
 * term with a tangent, and each step is Newton's method on the balance (the
 * kept factor renewed at the iterate when a pass cuts the residual by less
 * than ten, a backtracking line search on the residual, the first pass
 * linearised about q + dt q'; doc/theory.md, section 16). A step whose
 * matrix is indefinite (a panel compressed past buckling) is solved by LDL^T
 * and counted (flapfe_step_stats.negative_pivots); one that does not
 * converge is cut back (options.max_cut_backs; theory section 6.2). Its
 * stiffness-proportional damping rayleigh_stiff acts on the rate of the
 * plate's own (von Karman) strains, b K_mat(q) q' (flapfe_model_damping_force),
 * not on the linear strains, which would resist a bending plate's in-plane
 * relief. It needs the iterative solve and, with a motion,
 * FLAPFE_STIFFENING_NONE (its stiffening is its own in-plane field); both are
 * checked at creation.
 *
 * Schemes: Newmark (gamma, beta; default average acceleration 1/2, 1/4, which
 * conserves energy and is second-order) and generalized-alpha (Chung &
 * Hulbert 1993; spectral radius rho_inf at infinite frequency) to damp
 * spurious high modes.
 *
 * Linear solves: by default ("iterative") one Cholesky factorisation of the
 * time-invariant symmetric part of the effective matrix is kept and each step
 * iterates on the small time-varying part (rotating-frame terms) until the
 * residual is below `tol` relative; if that does not converge the reference is
 * refactorised once with the current symmetric part. "direct" re-combines and
 * LU-factorises the whole effective matrix every step (the plain method,
 * kept for reference and benchmarking).
 *
 * Choosing the time step: by accuracy, not by habit. Each step's local
 * displacement error can be estimated (Zienkiewicz & Xie, seen through the
 * step's own factor; flapfe_step_stats.error_estimate, options
 * estimate_error), and flapfe_integrator_advance_adaptive and run_periodic's
 * step_rtol choose the steps from it. By hand: the response's highest
 * frequency that matters (on a flapping wing often its first mode, not the
 * stroke) needs 20 steps per period or more for about 1 % (the scheme's
 * amplitude error (w dt)^2 / 12 and phase error (w dt)^3 / 12 a step);
 * modes above 1 / (2 dt) are not resolved and average acceleration keeps
 * them ringing, generalized-alpha damps them. doc/development.md's table gives the
 * main job's measured errors against the steps.
 *
 * Divergence: every step's trial state is checked before it is committed; a
 * displacement beyond divergence_ratio spans (default 1) fails the step with
 * FLAPFE_EDIVERGED (non-finite values with FLAPFE_ENONFINITE), keeping the
 * last good state: a linear plate spun past its first frequency without
 * stiffening, or an undamped resonance, stops there instead of running on.
 *
 * The host drives: one call, one step. A step that fails (callback error,
 * non-finite result, no convergence) returns an error and leaves the state at
 * the last good step. The integrator borrows the model and the kinematics:
 * both must outlive it, and the model must not be used by anyone else while
 * the integrator runs (the integrator sets its kinematic state).
 */
#ifndef FLAPFE_INTEGRATOR_H
#define FLAPFE_INTEGRATOR_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/kinematics.h"
#include "flapfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque integrator. */
typedef struct flapfe_integrator flapfe_integrator;

/** Aerodynamic model handle (flapfe/aero.h); NULL for none. */
typedef struct flapfe_aero flapfe_aero;

/** The time scheme. */
typedef enum flapfe_scheme {
  FLAPFE_SCHEME_NEWMARK = 0,          /**< Newmark (gamma, beta) */
  FLAPFE_SCHEME_GENERALIZED_ALPHA = 1 /**< Chung & Hulbert's generalized-alpha (rho_inf) */
} flapfe_scheme;

/** How a step's linear system is solved. */
typedef enum flapfe_linear_solve {
  FLAPFE_SOLVE_ITERATIVE = 0, /**< reference factorisation + iteration (fast) */
  FLAPFE_SOLVE_DIRECT = 1     /**< re-combine and LU-factorise every step */
} flapfe_linear_solve;

/** Integrator options. Initialise with FLAPFE_INTEGRATOR_OPTIONS_INIT. */
typedef struct flapfe_integrator_options {
  size_t struct_size;     /**< sizeof(flapfe_integrator_options) */
  int scheme;             /**< flapfe_scheme (NEWMARK) */
  double gamma; /**< Newmark parameters (0.5, 0.25) */
  double beta; /**< Newmark parameters (0.5, 0.25) */
  double rho_inf;         /**< generalized-alpha spectral radius in [0, 1] (0.8) */
  double rayleigh_mass;   /**< a in C = a M + b K [1/s] (0) */
  double rayleigh_stiff;  /**< b [s] (0); on a von Karman model it acts on the von Karman
                               strain rates (b K_mat(q) q', since 0.8) */
  int linear_solve;       /**< flapfe_linear_solve (ITERATIVE) */
  double tol;             /**< relative residual of the iteration (1e-12) */
  size_t max_iter;        /**< iterations before refactorising (30) */
  int gyroscopic;         /**< include G (1) */
  double load_tol;        /**< relative change of the state-dependent loads (1e-10) */
  size_t max_load_iter;   /**< passes on the state-dependent loads per step (50) */
  /* since 0.6 */
  double divergence_ratio; /**< a step whose largest displacement (u, v or w) exceeds
                                this many spans fails with FLAPFE_EDIVERGED and keeps
                                the last good state (1; 0: no bound). No plate model
                                means anything beyond its own span. */
  int estimate_error;      /**< 1: estimate every step's local error (flapfe_step_stats.
                                error_estimate; one more back-substitution a step); 0 (the
                                default): only the steps of the adaptive calls, which need it */
  /* since 0.8 */
  size_t max_cut_backs;    /**< a full-order step whose iteration does not converge, or
                                whose effective matrix cannot be factorised, is taken as two
                                halves, each split again if it must, at most this many times
                                (6: down to dt / 64; 0: fail at once, as before 0.8; at most
                                20). A call that fails after them changes nothing. The step
                                controller's calls (advance_adaptive, run_periodic with a step
                                tolerance) shorten their own steps instead. */
} flapfe_integrator_options;

/** flapfe_integrator_options with its defaults (the values in its fields' comments). */
#define FLAPFE_INTEGRATOR_OPTIONS_INIT                                          \
  {sizeof(flapfe_integrator_options), FLAPFE_SCHEME_NEWMARK, 0.5, 0.25, 0.8, 0.0, \
   0.0, FLAPFE_SOLVE_ITERATIVE, 1e-12, 30u, 1, 1e-10, 50u, 1.0, 0, 6u}

/**
 * Writes the defaults into the first min(size, sizeof *opts) bytes of *opts
 * and sets struct_size to that: pass sizeof of the struct the host was built
 * with, so a host built against an older, smaller struct stays safe.
 */
FLAPFE_API void flapfe_integrator_options_init(flapfe_integrator_options *opts, size_t size);

/**
 * Rayleigh coefficients a, b giving damping ratios zeta1 at f1 and zeta2 at
 * f2 [Hz] (f1 != f2, both > 0): zeta(f) = a / (4 pi f) + b pi f.
 */
FLAPFE_API int flapfe_rayleigh_from_ratios(double f1, double zeta1, double f2,
                                           double zeta2, double *a, double *b);

/**
 * Creates an integrator for an assembled model moved by `kin` (NULL: the
 * wing at rest in an inertial frame). With a motion, the model must have its
 * rotation set up (flapfe_model_setup_rotation, which picks the stiffening).
 * aero may be NULL (no air). The state starts at t = 0, q = q' = 0, with the
 * consistent acceleration. Allocates all workspace.
 *
 * The model is only read, never changed, by the integrator (its rotating-
 * frame operators are combined in the integrator's own storage), so several
 * integrators on several threads may share one assembled, set-up model; it
 * must outlive them and not be changed (assembled again, set up again) while
 * they exist. flapfe_model_set_state sets the host's instant on the model,
 * which no integrator reads or changes.
 */
FLAPFE_API int flapfe_integrator_create(const flapfe_model *model,
                                        const flapfe_kinematics *kin, const flapfe_aero *aero,
                                        const flapfe_integrator_options *opts,
                                        flapfe_integrator **out);

/** Frees an integrator; NULL is accepted. */
FLAPFE_API void flapfe_integrator_free(flapfe_integrator *integ);

/**
 * Sets the state at time t: q and v (NULL for zero, length >= dof count); the
 * acceleration is recomputed consistently from the equations of motion. Lag
 * states (an aerodynamic model with wagner = 1) are set to the developed
 * flow of the new state: each lagged load equals its quasi-steady value, as
 * after a long time at that state (flapfe_integrator_set_lag_state sets
 * others).
 */
FLAPFE_API int flapfe_integrator_set_state(flapfe_integrator *integ, double t,
                                           const double *q, const double *v);

/** One step of dt > 0 [s]. Allocates nothing. */
FLAPFE_API int flapfe_integrator_step(flapfe_integrator *integ, double dt);

/** Current time [s]. */
FLAPFE_API double flapfe_integrator_time(const flapfe_integrator *integ);

/** The model the integrator steps (NULL for a NULL integrator); valid while
 * the integrator is. */
FLAPFE_API const flapfe_model *flapfe_integrator_model(const flapfe_integrator *integ);

/** The aerodynamic model the integrator was created with, or NULL (also for
 * a NULL integrator). */
FLAPFE_API const flapfe_aero *flapfe_integrator_aero(const flapfe_integrator *integ);

/**
 * Lag states: the Wagner circulation states of the aerodynamic model (two per
 * lagged channel: per blade-element strip point, or per DOF of the
 * thin-aerofoil model; 0 without lag). They are part of the integrator's
 * state: a step advances them with the structure (committed only when the
 * step succeeds), run_periodic and sweeps carry them, set_state settles
 * them. The reduced-order integrator refuses a model with lag states.
 */
FLAPFE_API size_t flapfe_integrator_lag_count(const flapfe_integrator *integ);
/** Copies the lag states into z[0 .. count) (len >= count; z may be NULL when
 * the count is 0). */
FLAPFE_API int flapfe_integrator_lag_state(const flapfe_integrator *integ, double *z,
                                           size_t len);
/** Replaces the lag states (len == count, all finite). The rest of the state
 * (q, v, a and the lagged channels' last inputs) is unchanged. */
FLAPFE_API int flapfe_integrator_set_lag_state(flapfe_integrator *integ, const double *z,
                                               size_t len);

/** Copies the state (any pointer may be NULL; each of length >= dof count). */
FLAPFE_API int flapfe_integrator_state(const flapfe_integrator *integ, double *q,
                                       double *v, double *a, size_t len);

/**
 * Statistics of the integrator's steps. An output struct: the host sets
 * struct_size (FLAPFE_STEP_STATS_INIT) and the library writes no more than
 * that, so the struct may grow at its end without breaking older hosts.
 */
typedef struct flapfe_step_stats {
  size_t struct_size; /**< sizeof(flapfe_step_stats) as the host was built */
  size_t iterations;  /**< last step: linear solves (summed over the passes on
                           state-dependent loads) */
  size_t load_passes; /**< last step: evaluations of the state-dependent loads
                           (0 if there are none) */
  int refactored;     /**< last step: 1 if it made a new factorisation */
  size_t steps;       /**< steps taken since creation or the last set_state */
  double last_dt;     /**< size of the last step [s] (0 before the first) */
  /* since 0.5: the range of validity, the largest values over the states
   * since creation or the last set_state (flapfe_deflection_measures) */
  double max_slope;            /**< largest nodal |grad w| [rad] */
  double max_deflection_ratio; /**< largest |w| over the span */
  double max_panel_ratio;      /**< largest panel bulge over its thickness */
  int linear_range_exceeded;   /**< 1 if a state left the linear plate's range (never a print:
                                    hosts decide; meaningful for either geometry) */
  /* since 0.6: the time step's accuracy */
  double error_estimate; /**< last step: its estimated local displacement error (0 unless
                              estimated: options.estimate_error or an adaptive call), the
                              largest translation (u, v, w) of dt^2 (beta - (1 - am) /
                              (6 (1 - af))) (a_{n+1} - a_n) [m] (Zienkiewicz & Xie) */
  size_t rejected;       /**< steps the controller rejected and retried (counted like steps) */
  double min_dt; /**< smallest and largest step taken (counted like steps) [s] */
  double max_dt; /**< smallest and largest step taken (counted like steps) [s] */
  double error_sum;      /**< sum of the steps' error_estimate (counted like steps) [m]: the
                              local errors of an oscillation's steps add up (phase error), so
                              this estimates the run's displacement error */
  /* since 0.8 */
  size_t negative_pivots;  /**< last step: negative pivots of the effective matrix it was
                                solved with (0: positive definite, Cholesky). A von Karman
                                plate's panels compressed past buckling make it indefinite
                                (physics, not an error): the step then takes an LDL^T factor,
                                and this counts the matrix's negative eigenvalues */
  size_t indefinite_steps; /**< steps (counted like steps) solved with an indefinite matrix */
  size_t cut_backs;        /**< halvings of steps (counted like steps): a step that did not
                                converge whole is split (options.max_cut_backs), and the
                                calls after it start split as deeply until eight of them
                                needed no deeper cut */
  int model_range_exceeded; /**< 1 if a state left the range of the model's own geometry
                                 (flapfe_deflection_measures.model_range_exceeded) */
} flapfe_step_stats;

/** flapfe_step_stats with its defaults (the values in its fields' comments). */
#define FLAPFE_STEP_STATS_INIT                                                   \
  {sizeof(flapfe_step_stats), 0u, 0u, 0, 0u, 0.0, 0.0, 0.0, 0.0, 0, 0.0, 0u, 0.0, 0.0, 0.0, 0u, 0u, 0u, 0}

/** The statistics into *stats (struct_size set by the host). */
FLAPFE_API int flapfe_integrator_step_stats(const flapfe_integrator *integ,
                                            flapfe_step_stats *stats);

/**
 * Advances to the output time t_out > the current time by equal steps of at
 * most dt_max: n = ceil((t_out - t) / dt_max) steps of (t_out - t) / n, so the
 * run lands on t_out exactly (to round-off in the time sum) without a short
 * last step. stats (may be NULL) receives the statistics, steps counting
 * those of this call. On a failing step the state stays at the last step
 * that succeeded (its time says how far the call got) and the status is the
 * step's. (The time-accuracy controller will choose the steps here.)
 */
FLAPFE_API int flapfe_integrator_advance(flapfe_integrator *integ, double t_out,
                                         double dt_max, flapfe_step_stats *stats);

/**
 * The step controller of flapfe_integrator_advance_adaptive. Initialise with
 * FLAPFE_STEP_CONTROL_INIT.
 *
 * Each step's local displacement error e (flapfe_step_stats.error_estimate)
 * must satisfy e <= atol + rtol * s, s the largest displacement (u, v, w) of
 * the states since creation or the last set_state and of the trial state:
 * a relative tolerance on the motion's own size, so that zero crossings of
 * an oscillation do not force tiny steps. The local error is third order in
 * dt (the schemes are second-order), so the next step is
 * dt * min(grow, max(shrink, safety * (1 / ratio)^(1/3))), ratio = e over its
 * bound; a step with ratio > 1 is retried shorter and leaves no trace.
 * What rtol means for a whole run: the errors of accepted steps add up,
 * roughly, so the displacement's error after N steps is about N times a
 * step's (an oscillator's phase error); over a cycle resolved by ~100 steps,
 * rtol = 1e-4 gives about 1 % (doc/development.md's table gives measured figures).
 */
typedef struct flapfe_step_control {
  size_t struct_size; /**< sizeof(flapfe_step_control) */
  double rtol;        /**< relative local error (1e-4), > 0 */
  double atol;        /**< absolute local error [m] (1e-12), >= 0 */
  double dt_init;     /**< first step [s] (0: the last proposal, else (t_out - t) / 100) */
  double dt_min;      /**< smallest step allowed [s] (0: 1e-12 of the interval) */
  double dt_max;      /**< largest step [s] (0: no limit but the interval) */
  double safety;      /**< factor on the optimal step (0.9), in (0, 1] */
  double grow;        /**< largest growth of the step from one to the next (2), >= 1 */
  double shrink;      /**< largest reduction (0.2), in (0, 1) */
} flapfe_step_control;

/** flapfe_step_control with its defaults (the values in its fields' comments). */
#define FLAPFE_STEP_CONTROL_INIT                                                 \
  {sizeof(flapfe_step_control), 1e-4, 1e-12, 0.0, 0.0, 0.0, 0.9, 2.0, 0.2}

/**
 * Advances to t_out > the current time with steps chosen by the controller
 * (ctl; NULL: the defaults), landing on t_out (the last steps are shortened
 * so none is a sliver). A step the controller rejects is retried shorter; a
 * step whose non-linear iteration fails (FLAPFE_ENOCONV) is retried at a
 * quarter of its size. Fails with FLAPFE_ENOCONV when a step would need to
 * be below dt_min, and with any step's own failure (FLAPFE_EDIVERGED, a
 * callback); on failure the state stays at the last step that succeeded. The
 * proposal for the next step is kept for the next call (set_state forgets
 * it). stats (may be NULL) counts the steps and rejections of this call.
 */
FLAPFE_API int flapfe_integrator_advance_adaptive(flapfe_integrator *integ, double t_out,
                                                  const flapfe_step_control *ctl,
                                                  flapfe_step_stats *stats);

/**
 * A host load: fill f[0 .. n-1] (zeroed before the call) with the generalized
 * body-frame nodal forces [N, N m per DOF] at time t for the structural state
 * q, q' (length n each); return 0, or non-zero to fail the step
 * (FLAPFE_ECALLBACK; a non-finite f gives FLAPFE_ENONFINITE). For a pressure
 * or body force, f = int N^T p dA: the consistent nodal load.
 */
typedef int (*flapfe_load_fn)(double t, const double *q, const double *v, size_t n,
                              double *f, void *user);

/**
 * Adds a host load to the right-hand side (gravity, a measured pressure, a
 * control force). state_dependent = 0 promises that f depends on t only; 1
 * makes every step iterate on it. Its resultants are reported as the
 * `external` part of the root loads. The acceleration of the current state is
 * made consistent with the new load. destroy (may be NULL) is called on user
 * when the integrator is freed, and at once if this call fails (which leaves
 * the integrator as it was). At most 8 load terms per integrator, the
 * built-in ones included.
 */
FLAPFE_API int flapfe_integrator_add_load(flapfe_integrator *integ, flapfe_load_fn fn,
                                          int state_dependent, void *user,
                                          flapfe_destroy_fn destroy);

/** Which part of the effective matrix to export. */
typedef enum flapfe_effective_part {
  FLAPFE_EFFECTIVE_FULL = 0,     /**< the whole matrix, LAPACK general band */
  FLAPFE_EFFECTIVE_SYMMETRIC = 1 /**< the symmetric part the default solve factorises */
} flapfe_effective_part;

/**
 * Copies the effective matrix of a step of dt [s] at the model's current
 * kinematic state, A = (1-am) c0 (M + Ma) + (1-af) [K + P + K_G + K_ww + K_wd
 * + Ka + c1 (C + Ca + G)] (c0 = 1/(beta dt^2), c1 = gamma/(beta dt)), for hosts
 * that bring their own solver. FULL: LAPACK general band with kl = ku = kd
 * (flapfe_model_bandwidth), the dgbtrf layout: A(i,j) at ab[2 kd + i - j +
 * j ldab], ldab >= 3 kd + 1, n columns. SYMMETRIC: the part the default
 * solve factorises (everything symmetric, with K_G + K_ww of the current
 * state) in lower symmetric band storage, ldab >= kd + 1. Allocates scratch.
 */
FLAPFE_API int flapfe_integrator_export_effective(const flapfe_integrator *integ, double dt,
                                                  flapfe_effective_part part, double *ab,
                                                  size_t ldab);

/** Root loads of the current state, all in body axes about ref = (x, y, z).
 * An output struct: initialise with FLAPFE_ROOT_LOADS_INIT (struct_size),
 * the library writes no more than struct_size bytes. */
typedef struct flapfe_root_loads {
  size_t struct_size; /**< sizeof(flapfe_root_loads) as the host was built */
  double total[6];    /**< from the penalty reactions: Fx Fy Fz [N], Mx My Mz [N m] */
  double summed[6];   /**< the same from the force summation on the free wing */
  double inertial[6]; /**< rigid-body inertial part: the prescribed motion's
                           inertia forces on the undeformed wing (F_in) */
  double elastic[6];  /**< the part due to the deformation: -(M q'' + C q' +
                           (K_G + K_ww + K_wd) q + G q') projected; for a von
                           Karman model also -(f_int(q) - K q), the membrane
                           forces acting on the deflected shape */
  double aero[6];     /**< aerodynamic part (0 without an aero model) */
  double external[6]; /**< host loads (flapfe_integrator_add_load) */
  /* since 0.5: the range of validity of the state (flapfe_deflection_measures) */
  double max_slope;          /**< largest nodal |grad w| [rad] */
  double deflection_ratio;   /**< largest |w| over the span */
  double panel_ratio;        /**< largest panel bulge over its thickness */
  int linear_range_exceeded; /**< 1 if the state is beyond the linear plate's range */
  /* since 0.8 */
  int model_range_exceeded;  /**< 1 if it is beyond its own geometry's range
                                  (flapfe_deflection_measures) */
} flapfe_root_loads;

/** flapfe_root_loads with its defaults (the values in its fields' comments). */
#define FLAPFE_ROOT_LOADS_INIT {sizeof(flapfe_root_loads), {0}, {0}, {0}, {0}, {0}, {0}, 0.0, 0.0, 0.0, 0, 0}

/**
 * The force and moment the wing exerts on its root (the clamped nodes), about
 * the point ref[3] in body axes (NULL: the flap hinge point - the body origin,
 * or for a mounted motion flapfe_kinematics_hinge_point at the current time). total comes from the penalty reactions P q; summed from the
 * loads on the free wing, inertial + elastic + aero + external; with Newmark
 * the two agree up to the solver tolerance; with generalized-alpha they differ
 * at first order in dt (its acceleration belongs to t + (alpha_m - alpha_f) dt:
 * 0.3 % at 500 steps per cycle in a flapping test), the reactions being the
 * ones to trust. Resultants are taken by the rigid-body modes of the mesh
 * (virtual work), so slope DOFs contribute their moments consistently.
 */
FLAPFE_API int flapfe_integrator_root_loads(const flapfe_integrator *integ,
                                            const double ref[3],
                                            flapfe_root_loads *loads);

/** The rigid state the integrator's model holds (the motion at the current
 * time; zero rates and R = I without a motion). */
FLAPFE_API int flapfe_integrator_rigid_state(const flapfe_integrator *integ,
                                             flapfe_rigid_state *s);

/**
 * Body-axis resultants (Fx, Fy, Fz, Mx, My, Mz) in inertial (stroke-frame)
 * axes: R F and R M. With the paper's flap/pitch motion the flap axis is the
 * inertial Y axis and the pitch axis the body x axis, so for root loads about
 * the body origin out[4] is the moment about the flap axis and body[3] the
 * moment about the pitch axis. body and out may be the same array.
 */
FLAPFE_API int flapfe_loads_to_inertial(const flapfe_rigid_state *s, const double body[6],
                                        double out[6]);

/** How flapfe_integrator_run_periodic runs. Initialise with the _INIT macro. */
typedef struct flapfe_periodic_options {
  size_t struct_size;     /**< sizeof(flapfe_periodic_options) */
  double period;          /**< the motion's period [s], > 0 */
  size_t steps_per_cycle; /**< time steps per period (200) */
  double tol;             /**< cycle-to-cycle change of the peak root loads that
                               counts as periodic (0.01) */
  size_t min_cycles;      /**< cycles run before the change is judged (2) */
  size_t max_cycles;      /**< cycles run before giving up (40) */
  const double *ref;      /**< root-load reference point, NULL: the origin */
  /* since 0.6 */
  double step_rtol;       /**< > 0: the steps per cycle are chosen so that every step's
                               local error estimate stays within step_rtol times the
                               largest displacement (+ step_atol), starting from
                               steps_per_cycle (flapfe_step_control); a step whose
                               iteration does not converge is taken in halves (split
                               again down to 1/64, since 0.7.1); 0 (the default):
                               steps_per_cycle as given, and such a step fails the run */
  double step_atol;       /**< absolute local error with step_rtol [m] (1e-12) */
} flapfe_periodic_options;

/** flapfe_periodic_options with its defaults (the values in its fields' comments). */
#define FLAPFE_PERIODIC_OPTIONS_INIT                                            \
  {sizeof(flapfe_periodic_options), 0.0, 200u, 0.01, 2u, 40u, NULL, 0.0, 1e-12}

/** Peaks of the root loads over the last cycle run. An output struct:
 * initialise with FLAPFE_CYCLE_PEAKS_INIT. */
typedef struct flapfe_cycle_peaks {
  size_t struct_size;     /**< sizeof(flapfe_cycle_peaks) as the host was built */
  size_t cycles;          /**< cycles run */
  double change;          /**< relative change of the peaks from the cycle before:
                               max over forces (and over moments) of the change of a
                               component's peak |.| over the largest force (moment)
                               peak */
  double total[6];        /**< max |.| over the cycle of each component, reactions */
  double inertial[6]; /**< of each part */
  double elastic[6]; /**< of each part */
  double aero[6]; /**< of each part */
  double external[6]; /**< of each part */
  /* since 0.6 */
  double remaining;       /**< the change still to come, estimated from the last changes'
                               geometric decay, change r / (1 - r), r = change / the change
                               before (infinite while they do not fall) */
  size_t steps_per_cycle; /**< steps of the last cycle */
  double max_error_ratio; /**< largest local error estimate of its steps over the bound
                               (with step_rtol; 0 without) */
  /* since 0.7 */
  double mean_lift;       /**< the cycle's mean aerodynamic lift, flapfe_aero_loads.lift
                               over its steps [N] (0 without an aero model) */
  double mean_thrust;     /**< the same for flapfe_aero_loads.thrust [N] */
  /* since 0.8: the cycle's own range of validity, over its steps' states (the
   * step statistics' include the ramp and the transient) */
  double max_slope;            /**< largest nodal |grad w| [rad] */
  double max_deflection_ratio; /**< largest |w| over the span */
  double max_panel_ratio;      /**< largest panel bulge over its thickness */
  int linear_range_exceeded;   /**< 1 if a state of the cycle left the linear plate's range */
  int model_range_exceeded;    /**< 1 if one left the range of the model's own geometry */
} flapfe_cycle_peaks;

/** flapfe_cycle_peaks with its defaults (the values in its fields' comments). */
#define FLAPFE_CYCLE_PEAKS_INIT                                                  \
  {sizeof(flapfe_cycle_peaks), 0u, 0.0, {0}, {0}, {0}, {0}, {0}, 0.0, 0u, 0.0, 0.0, 0.0, \
   0.0, 0.0, 0.0, 0, 0}

/** Called after every step of run_periodic with the cycle (0-based) and the
 * step within it (1 .. steps_per_cycle); non-zero stops the run (ECALLBACK). */
typedef int (*flapfe_step_fn)(const flapfe_integrator *integ, size_t cycle, size_t step,
                              void *user);

/**
 * Steps whole cycles of the motion (each of equal steps, so every cycle
 * samples the same phases) until the response is periodic, judged on the
 * peak root loads, not assumed: after min_cycles, a cycle is the periodic
 * one when its peaks differ from the cycle before's by at most tol AND the
 * changes fall: the change still to come, estimated from their geometric
 * decay (remaining = d r / (1 - r), r = d / d_before), is at most tol too; a
 * change below tol / 1000 counts as converged whatever its trend (the
 * iterations' noise). So a call needs three cycles (two changes) at least,
 * unless the change is that small. So a response that grows without bound (a load
 * growing in time, an undamped resonance), whose relative change falls
 * only like 1 / cycles with r -> 1, is never reported periodic: after
 * max_cycles FLAPFE_ENOCONV says "not periodic" with the last changes. With
 * step_rtol the steps per cycle follow the local error estimate: a cycle
 * whose largest estimate exceeds its bound raises them (by the estimate's
 * third order) and the judgment starts again at the new count; a periodic
 * cycle has all its steps within the bound. on_step (may be NULL) sees
 * every step, e.g. to record the cycle that turns out to be the last. peaks
 * receives the last cycle's peaks and changes (also on ENOCONV), and with an
 * aero model the cycle's mean lift and thrust (flapfe_integrator_aero_loads
 * after each step, flapfe/aero.h; it allocates two DOF-length vectors per
 * call). A step's
 * failure (FLAPFE_EDIVERGED among them) ends the run with its status.
 */
FLAPFE_API int flapfe_integrator_run_periodic(flapfe_integrator *integ,
                                              const flapfe_periodic_options *opts,
                                              flapfe_step_fn on_step, void *user,
                                              flapfe_cycle_peaks *peaks);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_INTEGRATOR_H */
