/*
 * A load term of the equations of motion, private: the shape in which the
 * rigid-motion inertia, the aerodynamic models (src/aero) and host loads
 * reach the integrators' right-hand side (src/solver/loads.c). Defined here,
 * below both, so that the aerodynamic models need not know the integrator.
 *
 * A term is an ops table (what kind of load it is) and an instance that
 * belongs to one integrator (made when the integrator is created, destroyed
 * with it), so per-integrator data never lives in a shared handle: the
 * aerodynamic model a term reads stays const. A term may offer its
 * projection on a reduced basis; without one the reduced-order integrator
 * evaluates it on the expanded state. A state-dependent term may offer its
 * tangent, which the full-order step puts into the matrix it factorises
 * (Newton, with the tangent refreshed when the iteration stalls).
 */
#ifndef FLAPFE_LOAD_TERM_H
#define FLAPFE_LOAD_TERM_H

#include <stddef.h>

#include "flapfe/kinematics.h"

/* Where a load term's resultants go in flapfe_root_loads. */
typedef enum flapfe_load_part {
  FLAPFE_PART_INERTIAL = 0,
  FLAPFE_PART_AERO = 1,
  FLAPFE_PART_EXTERNAL = 2,
  FLAPFE_PART_STRUCTURE = 3 /* the plate's own non-linear elastic force: in `elastic` */
} flapfe_load_part;

/* How a term with states of its own (flapfe_term_states) evaluates. */
enum {
  /* from its committed states to the context's time (a step's trial, or a
   * report at the committed time), the result written to its trial */
  FLAPFE_LOAD_STEP = 0,
  /* as if its states had settled at the context's inputs (the developed
   * flow of a new state, flapfe_integrator_set_state), into its trial */
  FLAPFE_LOAD_SETTLED = 1
};

/* What a load term sees: time, rigid state (NULL for a wing at rest) and the
 * structural state q, v at that time (never NULL; zero for the rigid wing);
 * mode a FLAPFE_LOAD_* and the scheme's af (a generalized-alpha balance is
 * at t* = t_n + (1 - af) dt, its loads the mix (1 - af) F_{n+1} + af F_n):
 * only terms with states read those two. */
typedef struct flapfe_load_ctx {
  double t;
  const flapfe_rigid_state *state;
  const double *q, *v;
  int mode;
  double af;
  /* for a tangent: dv/dq at the balance point, the step's c1 = gamma /
   * (beta dt) (a term whose load depends on v folds c1 dF/dv into its
   * tangent); 0 where no step is being solved */
  double c1;
} flapfe_load_ctx;

/* A term's own states (the Wagner lag states of an aerodynamic model): the
 * committed values, and a trial that every evaluation writes (so the last
 * evaluation of a step, at its converged iterate, is the trial). A step that
 * succeeds commits the trial; a failed one leaves the committed values. */
typedef struct flapfe_term_states {
  size_t (*count)(const void *inst);                 /* committed states */
  void (*get)(const void *inst, double *z);          /* copies them out */
  void (*set)(void *inst, const double *z);          /* replaces them */
  /* the trial (at the step's end, t_{n+1}) becomes the committed state */
  void (*commit)(void *inst);
} flapfe_term_states;

/* A term projected on a reduced basis W = [V, six rigid-body modes] (n x m,
 * column-major, the first r columns V): its load W^T f for a reduced state. */
typedef struct flapfe_reduced_load {
  /* fr[0 .. m-1] += W^T f at time t, rigid state s (NULL at rest) and the
   * reduced state x, xd (r each); a non-zero status fails the step. */
  int (*residual)(const void *self, double t, const flapfe_rigid_state *s, const double *x,
                  const double *xd, double *fr);
  void (*destroy)(void *self);
  void *self;
} flapfe_reduced_load;

typedef struct flapfe_load_ops {
  /* f[0 .. n-1] += the term's load at c; a non-zero status fails the step. */
  int (*residual)(void *inst, const flapfe_load_ctx *c, double *f);
  /* Optional (NULL: evaluated expanded): the projection of the term on W
   * (n x m, the first r columns the basis), into *out. */
  int (*project)(const void *inst, const double *W, size_t n, size_t r, size_t m,
                 flapfe_reduced_load *out);
  void (*destroy)(void *inst); /* may be NULL */
  /* Optional (NULL: the term's state dependence is left to the iteration):
   * kt[p] += the p-th pattern value of -d(residual)/dq at c, symmetric, for
   * the factor of the step's Newton iteration (src/solver/linsolve_*.c). */
  int (*tangent)(void *inst, const flapfe_load_ctx *c, double *kt);
  /* Optional (NULL: no states of its own). */
  const flapfe_term_states *states;
} flapfe_load_ops;

typedef struct flapfe_load_term {
  const flapfe_load_ops *ops;
  void *inst;    /* this integrator's instance */
  int part;      /* flapfe_load_part */
  int nonlinear; /* depends on q or v: the step iterates on it */
  /* Constant matrices on the node-pair pattern (NULL: none), on the left
   * side: the term's full load is residual - M q'' - C q' - K q. M must be
   * symmetric. Owned by the term's source, alive while the term is. */
  const double *M, *C, *K;
} flapfe_load_term;

#endif /* FLAPFE_LOAD_TERM_H */
