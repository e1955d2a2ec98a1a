/*
 * The aerodynamic models projected on a reduced basis, private: for the
 * reduced-order integrator, through the load terms' project op
 * (src/assembly/load_term.h). W is n x m column-major, its first r columns
 * the basis V (q = V x); the projections are W^T f, so the extra m - r
 * columns (the rigid-body modes) give the loads' resultants too.
 */
#ifndef FLAPFE_AERO_REDUCED_H
#define FLAPFE_AERO_REDUCED_H

#include <stddef.h>

#include "aero_impl.h"

/* The coefficients c of a rigid-motion load sum_j c_j g_j at the state s
 * (NULL: at rest); 0 if the load is zero there. */
typedef int (*flapfe_aero_coef_fn)(const struct flapfe_aero *a, const flapfe_rigid_state *s,
                                   double c[3]);

/* reduced.c: the projection of the load sum_j coef_j(s) a->g_j. */
int flapfe__aero_project_rigid(const struct flapfe_aero *a, flapfe_aero_coef_fn coef,
                              const double *W, size_t n, size_t m, flapfe_reduced_load *out);

#endif /* FLAPFE_AERO_REDUCED_H */
