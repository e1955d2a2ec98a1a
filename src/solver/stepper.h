/*
 * Solver layer, private: what every time stepper shares.
 *
 *  - The time scheme (scheme.c): Newmark and generalized-alpha written once
 *    for any vector length, the full-order step on n DOFs and the reduced one
 *    on r coordinates alike: the step's coefficients, the predictor, the
 *    mid-step point where loads are evaluated, the corrector.
 *  - The state block (scheme.c): t, q, v, a of one length; a step writes a
 *    trial block and a successful step swaps it in (nothing of a failed step
 *    reaches the state).
 *  - The stepper interface: the integrator's public calls (integrator.c)
 *    reach the full-order stepper (full_order.c) and the reduced-order one
 *    (reduced.c) only through this table, so neither knows the other.
 */
#ifndef FLAPFE_STEPPER_H
#define FLAPFE_STEPPER_H

#include <stddef.h>

#include "flapfe/integrator.h"

/* ---- the scheme ---- */

/* Generalized-alpha parameters (am = af = 0: Newmark with gam, bet). */
typedef struct flapfe_time_scheme {
  double am, af, gam, bet;
} flapfe_time_scheme;

/* One step of size dt from t: a_{n+1} = c0 q_{n+1} + abar,
 * v_{n+1} = c1 q_{n+1} + vbar; the balance at tstar = t + (1 - af) dt, whose
 * effective matrix is cm M + cf (K + c1 C) with cm = (1 - am) c0, cf = 1 - af. */
typedef struct flapfe_scheme_step {
  double dt, c0, c1, cm, cf, tstar;
} flapfe_scheme_step;

void flapfe__scheme_from_options(const flapfe_integrator_options *o, flapfe_time_scheme *s);
void flapfe__scheme_step_init(const flapfe_time_scheme *s, double t, double dt, flapfe_scheme_step *c);
/* abar, vbar of the step from (q, v, a). */
void flapfe__scheme_predict(const flapfe_time_scheme *s, const flapfe_scheme_step *c, size_t n,
                           const double *q, const double *v, const double *a, double *abar,
                           double *vbar);
/* The inertia and damping arguments of the balance's right-hand side:
 * ma = (1-am) abar + am a_n, cv = (1-af) vbar + af v_n. */
void flapfe__scheme_rhs_mix(const flapfe_time_scheme *s, size_t n, const double *abar,
                           const double *vbar, const double *a, const double *v, double *ma,
                           double *cv);
/* The balance point of the iterate x: qs = (1-af) x + af q_n,
 * vs = (1-af) (c1 x + vbar) + af v_n. */
void flapfe__scheme_midpoint(const flapfe_time_scheme *s, const flapfe_scheme_step *c, size_t n,
                            const double *x, const double *vbar, const double *q,
                            const double *v, double *qs, double *vs);
/* The new state from the solution x: q1 = x, a1 = c0 x + abar, v1 = c1 x + vbar
 * (q1 may be x). */
void flapfe__scheme_correct(const flapfe_scheme_step *c, size_t n, const double *x,
                           const double *abar, const double *vbar, double *q1, double *v1,
                           double *a1);

/* ---- the state block ---- */

typedef struct flapfe_state_block {
  double t;
  size_t n;
  double *q, *v, *a;
} flapfe_state_block;

/* Allocates zeroed q, v, a of length n (-1 without memory, nothing held). */
int flapfe__state_alloc(flapfe_state_block *s, size_t n);
void flapfe__state_free(flapfe_state_block *s);
/* Exchanges two blocks of the same length (accepting a trial state). */
void flapfe__state_swap(flapfe_state_block *a, flapfe_state_block *b);

/* ---- the non-linear iteration (iterate.c) ---- */

/* One pass at the iterate z (k = 0, 1, ...): set *done if z is converged, or
 * *stalled to stop, else write the correction dz; a non-zero status stops
 * the iteration with that status. */
typedef int (*flapfe__pass_fn)(void *ctx, size_t k, const double *z, double *dz, int *done,
                               int *stalled);

typedef struct flapfe__iteration {
  size_t n;        /* length of z */
  size_t max_pass; /* passes allowed */
  int aitken;      /* relax by Aitken's factor (needs prev) */
  double *prev;    /* n scratch: the last correction */
} flapfe__iteration;

/* Passes until one says done (FLAPFE_OK), one stalls or max_pass are made
 * (FLAPFE_ENOCONV, no message: the caller says what did not converge), or
 * one fails (its status); *passes counts the passes made. */
int flapfe__iterate(const flapfe__iteration *o, double *z, double *dz, flapfe__pass_fn pass,
                    void *ctx, size_t *passes);

/* ---- the stepper interface ---- */

struct flapfe_integrator;

typedef struct flapfe_stepper_ops {
  int reduced; /* a reduced-order stepper (no full-order effective matrix) */
  /* The state at t from full-length q, v (NULL: zero), with the consistent
   * acceleration; all or nothing (a failure changes nothing). */
  int (*set_state)(struct flapfe_integrator *it, double t, const double *q, const double *v);
  /* Derives the acceleration again at the current state (the equations
   * changed: a load term was added); all or nothing. */
  int (*refresh_state)(struct flapfe_integrator *it);
  /* One step of dt (> 0, finite, checked by the caller) on the trial state,
   * swapped in on success; a failure leaves the state as it was. */
  int (*step)(struct flapfe_integrator *it, double dt);
  /* Full-length q, v, a of the current state (each may be NULL). */
  void (*state)(const struct flapfe_integrator *it, double *q, double *v, double *a);
  /* Root loads about r0 (finite) at the current state. */
  int (*root_loads)(const struct flapfe_integrator *it, const double r0[3],
                    flapfe_root_loads *L);
  void (*destroy)(void *impl);
  /* Full-length y (n) of a vector x in the stepper's coordinates; NULL when
   * they are the full-length DOFs. */
  void (*expand)(const struct flapfe_integrator *it, const double *x, double *y);
  /* Inside a step of dt, before its commit: y = A^-1 (cm M x) with the step's
   * effective matrix A = cm M + cf (K + c1 C) (its kept factor), in the
   * stepper's coordinates: the error estimate seen through the step, which
   * leaves the modes it resolves as they are and reduces those it does not
   * (w dt >> 1) by 1 / (beta (w dt)^2). */
  int (*filter)(struct flapfe_integrator *it, double dt, const double *x, double *y);
  /* Forgets what the stepper carries from step to step beyond the state (a
   * load estimate), after the integrator put an earlier state back
   * (a failed cut-back); NULL if it carries nothing. */
  void (*discard)(struct flapfe_integrator *it);
} flapfe_stepper_ops;

#endif /* FLAPFE_STEPPER_H */
