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
 * newmark.c holds the time scheme; root_loads.c the loads on the root.
 */
#ifndef FLAPFE_INTEGRATOR_IMPL_H
#define FLAPFE_INTEGRATOR_IMPL_H

#include <lapacke.h>
#include <stddef.h>

#include "flapfe/integrator.h"
#include "solver.h"
#include "../assembly/load_term.h"

#define FLAPFE_MAX_LOAD_TERMS 8

/* Coefficients of the effective matrix of one step:
 *   A = cm (M + Ma) + cf [(K + P + K_rot + Ka) + c1 (C + Ca + G)]. */
typedef struct flapfe_step_coef {
  double cm, cf, c1, dt;
} flapfe_step_coef;

struct flapfe_integrator;

/* A linear solver of the step's system A x = r, as the pieces of the step's
 * fixed-point iteration (newmark.c): A = A0 + D with A0 factorised.
 * setup: once per step, after the model holds the step's kinematic state;
 * apply: dq = A0^-1 r; rest: y = D x, NULL when A0 = A; refresh: renew A0
 * with the current state when the iteration stalls, NULL if it cannot. */
typedef struct flapfe_linsolve_ops {
  int (*setup)(struct flapfe_integrator *it);
  int (*apply)(struct flapfe_integrator *it, const double *r, double *dq);
  void (*rest)(const struct flapfe_integrator *it, const double *x, double *y);
  int (*refresh)(struct flapfe_integrator *it);
} flapfe_linsolve_ops;

extern const flapfe_linsolve_ops flapfe_linsolve_cholesky; /* kept factor + iteration */
extern const flapfe_linsolve_ops flapfe_linsolve_lu;       /* re-combine + LU */

struct flapfe_integrator {
  flapfe_model *mo;
  const flapfe_kinematics *kin;
  const flapfe_aero *aero;
  flapfe_integrator_options o;
  double am, af, gam, bet;
  size_t n, nnz;          /* DOFs; pattern entries (0 without a pattern part) */
  double t;
  double *q, *v, *a;      /* state at t */
  double *w1, *w2, *w3, *w4, *w5; /* work vectors */
  double *rhs, *rlin, *x, *xprev, *res, *dq, *fnl;
  double *rig;            /* 6 rigid-body modes (root loads) */
  flapfe_rigid_state state; /* kinematic state the model holds */
  /* loads */
  flapfe_load_term terms[FLAPFE_MAX_LOAD_TERMS];
  size_t nterms;
  int nonlinear;          /* some term is non-linear */
  double *Ma, *Ca, *Ka;   /* sums of the terms' constant matrices (or NULL) */
  double *Mt;             /* M + Ma on the mass pattern (mo->Ms), or NULL */
  double *skew[3];        /* their skew parts (X - X^T)/2, NULL where X is symmetric */
  /* effective matrix and linear solvers */
  flapfe_step_coef coef;
  const flapfe_linsolve_ops *ls;
  flapfe_band A0;         /* symmetric part (factor), also scratch */
  double A0_dt;
  int A0_valid;
  double *S;              /* snapshot of K_G + K_ww inside A0 (pattern) */
  double *D;              /* the rest of A for the step (pattern) */
  double *gb;             /* general band for LU */
  size_t gb_ld;
  lapack_int *ipiv;
  int fnl_valid;          /* fnl holds the last step's state-dependent load */
  struct flapfe_reduced *rom; /* reduced-order integrator (reduced.c), or NULL */
  /* statistics of the last step */
  size_t last_iter, last_load_iter;
  int last_refactor;
};

static inline int flapfe_integ_rotating(const struct flapfe_integrator *it) {
  return it->kin != NULL;
}

/* integrator.c: evaluate the motion at t and combine the model for it (fn
 * names the public call for errors); restore a saved kinematic state. */
int flapfe_integ_set_kinematics(struct flapfe_integrator *it, double t, const char *fn);
void flapfe_integ_restore_kinematics(struct flapfe_integrator *it,
                                     const flapfe_rigid_state *saved);

/* effective.c: the symmetric part
 *   cm (M + Ma) + cf [K + P + c1 (a M + b K) + S] + sym(cm Ma' + cf c1 Ca + cf Ka)
 * (S on the pattern, may be NULL) into the lower band out, and the rest of A
 * on the pattern into D (needs it->nnz > 0). */
void flapfe_effective_symmetric(const struct flapfe_integrator *it, const flapfe_step_coef *c,
                                const double *S, flapfe_band *out);
void flapfe_effective_rest(const struct flapfe_integrator *it, const flapfe_step_coef *c,
                           const double *S, double *D);

/* The whole A in LAPACK general band storage (kl = ku = kd, the dgbtrf
 * layout, leading dimension ld >= 3 kd + 1), with sym and D as scratch. */
void flapfe_effective_general(const struct flapfe_integrator *it, const flapfe_step_coef *c,
                              flapfe_band *sym, double *D, double *gb, size_t ld);

/* operators.c, damping.c: products with the left-hand-side matrices, with
 * the load terms' constant matrices if `added` (damping: scratch w4). */
void flapfe_integ_mass_mv(const struct flapfe_integrator *it, const double *x, double *y,
                          int added);
void flapfe_integ_damping_mv(const struct flapfe_integrator *it, const double *x, double *y,
                             int added);
void flapfe_integ_stiffness_mv(const struct flapfe_integrator *it, const double *x, double *y,
                               int added);
/* y = (K_G + K_ww + K_wd) x, or 0 without motion (the deformation-dependent
 * rotating-frame stiffness). */
void flapfe_integ_rotating_mv(const struct flapfe_integrator *it, const double *x, double *y);

/* loads.c */
int flapfe_loads_add(struct flapfe_integrator *it, const flapfe_load_term *term);
void flapfe_loads_free(struct flapfe_integrator *it);
/* The rigid-motion inertia term F_in (for an integrator with a motion). */
int flapfe_loads_add_inertial(struct flapfe_integrator *it);
/* Builds Ma, Ca, Ka from the terms (after all are added). */
int flapfe_loads_finalise(struct flapfe_integrator *it);
/* f = sum of the terms' eval for which (nonlinear == which or which < 0). */
int flapfe_loads_eval(const struct flapfe_integrator *it, const flapfe_load_ctx *c, int which,
                      double *f);
/* The full load of the terms of one part, eval - M a - C v - K q, at the
 * integrator's current state; scratch w4, w5. */
int flapfe_loads_part(const struct flapfe_integrator *it, int part, double *f);

#endif /* FLAPFE_INTEGRATOR_IMPL_H */
