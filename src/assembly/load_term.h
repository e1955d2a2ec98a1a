/*
 * A load term of the equations of motion, private: the shape in which the
 * rigid-motion inertia, the aerodynamic models (src/aero) and host loads
 * reach the integrator's right-hand side (src/solver/loads.c). Defined here,
 * below both, so that the aerodynamic models need not know the integrator.
 */
#ifndef FLAPFE_LOAD_TERM_H
#define FLAPFE_LOAD_TERM_H

#include "flapfe/kinematics.h"

/* Where a load term's resultants go in flapfe_root_loads. */
typedef enum flapfe_load_part {
  FLAPFE_PART_INERTIAL = 0,
  FLAPFE_PART_AERO = 1,
  FLAPFE_PART_EXTERNAL = 2
} flapfe_load_part;

/* What a load term sees: time, rigid state (NULL for a wing at rest) and the
 * structural state q, v at that time (never NULL; zero for the rigid wing). */
typedef struct flapfe_load_ctx {
  double t;
  const flapfe_rigid_state *state;
  const double *q, *v;
} flapfe_load_ctx;

typedef struct flapfe_load_term {
  int part;      /* flapfe_load_part */
  int nonlinear; /* depends on q or v: the step iterates on it */
  /* f[0 .. n-1] += the term's load; a non-zero status fails the step. */
  int (*eval)(void *self, const flapfe_load_ctx *c, double *f);
  void *self;
  void (*destroy)(void *self);
  /* Constant matrices on the node-pair pattern (NULL: none), on the left
   * side: the term's full load is eval - M q'' - C q' - K q. M must be
   * symmetric. Owned by the term. */
  const double *M, *C, *K;
} flapfe_load_term;

#endif /* FLAPFE_LOAD_TERM_H */
