/*
 * Solver layer, private: the integrator's structure and its three seams.
 *
 *  - Loads (loads.c): the right-hand side is a sum of load terms (rigid-motion
 *    inertia, aerodynamics, host loads). A term adds its load for a time, the
 *    model's kinematic state and a structural state (q, v); it may bring
 *    constant matrices (added mass, damping, stiffness) that move to the left
 *    side, and may be non-linear in the state, in which case the step
 *    iterates on it.
 *  - The effective matrix (effective.c), built in one place only: a
 *    symmetric part for a band factorisation plus the rest on the node-pair
 *    pattern.
 *  - Linear solvers (linsolve_*.c) behind one set-up / solve pair.
 *
 * scheme.c holds the time scheme, full_order.c and reduced.c the two
 * steppers (stepper.h), root_loads.c the loads on the root.
 */
#ifndef FLAPFE_INTEGRATOR_IMPL_H
#define FLAPFE_INTEGRATOR_IMPL_H

#include <lapacke.h>
#include <stddef.h>

#include "flapfe/integrator.h"
#include "solver.h"
#include "stepper.h"
#include "../assembly/load_term.h"

#define FLAPFE_MAX_LOAD_TERMS 8

/* Coefficients of the effective matrix of one step:
 *   A = cm (M + Ma) + cf [(K + P + K_rot + Ka) + c1 (C + Ca + G)]. */
typedef struct flapfe_step_coef {
  double cm, cf, c1, dt;
} flapfe_step_coef;

struct flapfe_integrator;
struct flapfe_effective;
typedef struct flapfe_range_bound flapfe_range_bound;

/* A linear solver of the step's system A x = r, as the pieces of the step's
 * fixed-point iteration (full_order.c): A = A0 + D with A0 factorised. The
 * operator (M, C, K, the terms' matrices and the rotating-frame matrices of
 * the model's current instant) is the integrator's, read only; the factor
 * and its key are the solver's (struct flapfe_effective).
 * setup: once per step, after the model holds the step's kinematic state;
 * apply: dq = A0^-1 r; rest: y = D x, NULL when A0 = A; refresh: renew A0
 * with the current state when the iteration stalls, NULL if it cannot. */
typedef struct flapfe_linsolve_ops {
  int (*setup)(const struct flapfe_integrator *it, struct flapfe_effective *e);
  int (*apply)(const struct flapfe_integrator *it, struct flapfe_effective *e, const double *r,
               double *dq);
  void (*rest)(const struct flapfe_integrator *it, const struct flapfe_effective *e,
               const double *x, double *y);
  int (*refresh)(const struct flapfe_integrator *it, struct flapfe_effective *e);
} flapfe_linsolve_ops;

extern const flapfe_linsolve_ops flapfe_linsolve_cholesky; /* kept factor + iteration */
extern const flapfe_linsolve_ops flapfe_linsolve_lu;       /* re-combine + LU */

/* The effective operator of the full-order step and its factor. The factor
 * is kept while its key holds: the step's coefficients (cm, cf, c1) and the
 * version of the integrator's constant operator (it->op_version) it was
 * made from; the time-varying rotating-frame part it snapshots (S) is
 * corrected by the iteration through D. */
typedef struct flapfe_effective {
  const flapfe_linsolve_ops *ls;
  flapfe_step_coef coef;  /* this step's */
  flapfe_band A0;         /* symmetric part (factor), also scratch */
  flapfe_step_coef key;   /* the coefficients A0 was factorised with */
  unsigned long key_version;
  int A0_valid;
  int refactored;         /* this step made a new factor */
  int ldlt;               /* A0 holds an LDL^T factor (Cholesky refused it: indefinite) */
  size_t negative;        /* its negative pivots (0 for a Cholesky factor) */
  double *S;              /* snapshot of K_G + K_ww (+ the terms' tangents) in A0 (pattern) */
  flapfe_load_ctx tctx;   /* the state the terms' tangents are taken at (set by the stepper) */
  double *T;              /* the terms' tangent inside S (pattern), or NULL if none has one */
  double *D;              /* the rest of A for the step (pattern) */
  double *gb;             /* general band for LU */
  size_t gb_ld;
  lapack_int *ipiv;
} flapfe_effective;

/* The integrator: the equations (model, motion, air, options, load terms),
 * the committed state and one stepper behind stepper.h's interface. */
struct flapfe_integrator {
  const flapfe_model *mo;
  const flapfe_kinematics *kin;
  const flapfe_aero *aero;
  flapfe_integrator_options o;
  flapfe_time_scheme sc;
  size_t n, nnz;          /* DOFs; pattern entries (0 without a pattern part) */
  /* the state: current and trial, of the stepper's length (n or the basis
   * size), and the motion the model holds at cur.t */
  flapfe_state_block cur, trial;
  flapfe_rigid_state state;
  flapfe_rot_op rop;      /* the rotating-frame operators at `state` (moving wing) */
  /* the stepper */
  const flapfe_stepper_ops *ops;
  void *impl;
  /* loads */
  flapfe_load_term terms[FLAPFE_MAX_LOAD_TERMS];
  size_t nterms;
  int nonlinear;          /* some term is non-linear */
  double *Ma, *Ca, *Ka;   /* sums of the terms' constant matrices (or NULL) */
  double *Mt;             /* M + Ma on the mass pattern (mo->Ms), or NULL */
  double *skew[3];        /* their skew parts (X - X^T)/2, NULL where X is symmetric */
  unsigned long op_version; /* changes when the constant operator does */
  double *opw;            /* scratch of the operator products (damping.c) only */
  /* statistics: of the last step, and steps since creation or set_state */
  size_t last_iter, last_load_iter;
  int last_refactor;
  size_t last_negative;   /* negative pivots of the last step's factor */
  size_t indefinite_steps; /* steps since creation or set_state taken with an indefinite factor */
  size_t cut_backs;       /* steps taken in halves (flapfe_integrator_step), likewise */
  size_t cut_level;       /* the remembered cut: calls start in 2^cut_level parts */
  size_t cut_good;        /* calls at that level that needed no deeper cut */
  size_t nsteps;
  double last_dt;
  flapfe_deflection_measures run; /* the largest measures since creation or set_state */
  size_t rejected;        /* steps the controller rejected, since creation or set_state */
  double min_dt, max_dt;  /* smallest and largest accepted step (0 before any) */
  double last_err;        /* the last step's local error estimate [m] */
  double err_sum;         /* their sum since creation or set_state [m] */
  /* the trial check (step_check.c): its full-length scratch (n each) and
   * what it measured of the trial state */
  double *chk_e, *chk_q, *chk_r;
  flapfe_deflection_measures chk_m;
  double chk_err, chk_qsize, chk_ratio;
  flapfe_range_bound *rb;  /* a reduced stepper's piecewise measures (range_bound.c), or NULL */
  double run_size;        /* largest translation of the states since creation or set_state [m] */
  /* the step controller while one runs (adaptive.c) */
  int ctl_on;
  int est_on;             /* estimate every step's error (run_periodic with step_rtol) */
  double ctl_rtol, ctl_atol;
  double dt_next;         /* the controller's proposal for the next step (0: none) */
};

/* A step the running controller rejects (never returned by a public call). */
#define FLAPFE__REJECT 1

/* step_check.c: the trial state's error estimate, divergence and the
 * controller's verdict, before a stepper commits it: FLAPFE_OK, FLAPFE__REJECT
 * (the controller wants a shorter step; no message) or a failure. */
int flapfe__integ_check_trial(struct flapfe_integrator *it, double dt);
/* The coefficient of dt^2 (a_{n+1} - a_n) in the local error estimate. */
double flapfe__scheme_error_coef(const flapfe_time_scheme *s);
/* integrator.c: the statistics as the host sees them. */
void flapfe__integ_stats_of(const struct flapfe_integrator *it, flapfe_step_stats *s);
/* The first versioned layout of flapfe_step_stats (0.4), which older hosts have. */
#define STEP_STATS_V1 offsetof(flapfe_step_stats, max_slope)
/* integrator.c: the statistics of a step just committed. */
void flapfe__integ_committed(struct flapfe_integrator *it, double dt);
/* step_check.c: folds measures into it->run. */
void flapfe__integ_track_range_of(struct flapfe_integrator *it,
                                  const flapfe_deflection_measures *m);

/* integrator.c: folds the current state's deflection measures into it->run. */
void flapfe__integ_track_range(struct flapfe_integrator *it);

/* range_bound.c: a reduced state's trial-check measures (the largest
 * translation, deflection, slope, panel ratio), piece by piece, for the
 * basis V (n x r, ld n; kept by the caller, which owns it). check: *size the
 * trial's largest translation where it could exceed size_limit (else 0, or
 * a smaller value: every piece not measured is below the limit), *m the
 * run's maxima raised by the trial's; a non-finite x gives a NaN *size.
 * create returns 0, or -1 without memory. */
int flapfe__range_bound_create(const flapfe_model *mo, const double *V, size_t n, size_t r,
                               flapfe_range_bound **out);
void flapfe__range_bound_free(flapfe_range_bound *b);
void flapfe__range_bound_check(flapfe_range_bound *b, const flapfe_model *mo, const double *x,
                               const flapfe_deflection_measures *run, double size_limit,
                               double *size, flapfe_deflection_measures *m);

static inline int flapfe__integ_rotating(const struct flapfe_integrator *it) {
  return it->kin != NULL;
}

/* integrator.c: checks the arguments of a create call (fn names it) and
 * makes the equations' part of an integrator, without a stepper. */
int flapfe__integ_create_equations(const flapfe_model *mo, const flapfe_kinematics *kin,
                                  const flapfe_aero *aero, const flapfe_integrator_options *opts,
                                  const char *fn, struct flapfe_integrator **out);

/* effective.c: the symmetric part
 *   cm (M + Ma) + cf [K + P + c1 (a M + b K) + S] + sym(cm Ma' + cf c1 Ca + cf Ka)
 * (S on the pattern, may be NULL) into the lower band out, and the rest of A
 * on the pattern into D (needs it->nnz > 0). */
void flapfe__effective_symmetric(const struct flapfe_integrator *it, const flapfe_step_coef *c,
                                const double *S, flapfe_band *out);
void flapfe__effective_rest(const struct flapfe_integrator *it, const flapfe_step_coef *c,
                           const double *S, double *D);

/* The whole A in LAPACK general band storage (kl = ku = kd, the dgbtrf
 * layout, leading dimension ld >= 3 kd + 1), with sym and D as scratch. */
void flapfe__effective_general(const struct flapfe_integrator *it, const flapfe_step_coef *c,
                              flapfe_band *sym, double *D, double *gb, size_t ld);

/* operators.c, damping.c: products with the left-hand-side matrices, with
 * the load terms' constant matrices if `added` (damping: scratch it->opw). */
void flapfe__integ_mass_mv(const struct flapfe_integrator *it, const double *x, double *y,
                          int added);
void flapfe__integ_damping_mv(const struct flapfe_integrator *it, const double *x, double *y,
                             int added);
void flapfe__integ_stiffness_mv(const struct flapfe_integrator *it, const double *x, double *y,
                               int added);
/* y = (K_G + K_ww + K_wd) x, or 0 without motion (the deformation-dependent
 * rotating-frame stiffness). */
void flapfe__integ_rotating_mv(const struct flapfe_integrator *it, const double *x, double *y);

/* loads.c */
int flapfe__loads_add(struct flapfe_integrator *it, const flapfe_load_term *term);
void flapfe__loads_free(struct flapfe_integrator *it);
/* The rigid-motion inertia term F_in (for an integrator with a motion). */
int flapfe__loads_add_inertial(struct flapfe_integrator *it);
/* internal_term.c: the von Karman plate's non-linear elastic force as a
 * state-dependent term with a tangent; the sum of the terms' tangents
 * (kt += -dF/dq on the pattern) and whether any term has one. */
int flapfe__loads_add_internal(struct flapfe_integrator *it);
int flapfe__loads_tangent(const struct flapfe_integrator *it, const flapfe_load_ctx *c,
                          double *kt);
int flapfe__loads_have_tangent(const struct flapfe_integrator *it);
/* Builds Ma, Ca, Ka from the terms (after all are added). */
int flapfe__loads_finalise(struct flapfe_integrator *it);
/* f = sum of the terms' eval for which (FLAPFE_TERMS_*). */
int flapfe__loads_eval(const struct flapfe_integrator *it, const flapfe_load_ctx *c, int which,
                      double *f);
/* The full load of the terms of one part, eval - M a - C v - K q, at the
 * context's state with the acceleration a. */
int flapfe__loads_part(const struct flapfe_integrator *it, const flapfe_load_ctx *c,
                      const double *a, int part, double *f);

/* The terms' own states (flapfe_term_states): commit every trial (after a
 * step or a new state is accepted); their total count; copy all out or in,
 * term after term. */
void flapfe__loads_commit(struct flapfe_integrator *it);
size_t flapfe__loads_state_count(const struct flapfe_integrator *it);
void flapfe__loads_state_get(const struct flapfe_integrator *it, double *z);
void flapfe__loads_state_set(struct flapfe_integrator *it, const double *z);

/* The load terms to evaluate: FLAPFE_TERMS_ALL, or those that do not (LINEAR)
 * or do (STATE) depend on the structural state. */
enum { FLAPFE_TERMS_ALL = -1, FLAPFE_TERMS_LINEAR = 0, FLAPFE_TERMS_STATE = 1 };

/* The rigid state at t (the held one for a wing at rest), checked finite. */
int flapfe__integ_motion_at(const struct flapfe_integrator *it, double t,
                           flapfe_rigid_state *s);

#endif /* FLAPFE_INTEGRATOR_IMPL_H */
