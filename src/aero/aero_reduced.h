/*
 * The aerodynamic models projected on a reduced basis (reduced.c), private:
 * for the reduced-order integrator. W is n x m column-major, its first r
 * columns the basis V (q = V x); the projections are W^T f, so the extra
 * m - r columns (the rigid-body modes) give the loads' resultants too.
 */
#ifndef FLAPFE_AERO_REDUCED_H
#define FLAPFE_AERO_REDUCED_H

#include <stddef.h>

#include "aero_impl.h"

typedef struct flapfe_aero_reduced {
  const struct flapfe_aero *a;
  size_t r, m, ns;
  int be;        /* strip forces (translational or rotational terms) */
  double *rd;    /* per strip: heave row (r), pitch row (r) */
  double *ld3;   /* per strip: W^T of the unit F, My, Mx loads (m each) */
  double *g[3];  /* W^T g_j (m each), NULL without rigid-motion loads */
} flapfe_aero_reduced;

/* Blade element and quasi-steady reduce; host pressure laws do not. */
int flapfe_aero_reduced_supported(const struct flapfe_aero *a);
int flapfe_aero_reduce(const struct flapfe_aero *a, const double *W, size_t r, size_t m,
                       flapfe_aero_reduced **out);
void flapfe_aero_reduced_free(flapfe_aero_reduced *ra);
/* fr[0 .. m-1] += the projected state-independent load (rigid motion). */
void flapfe_aero_reduced_linear(const flapfe_aero_reduced *ra, const flapfe_rigid_state *s,
                                double *fr);
/* fr += the projected strip loads at the reduced state x, x'. */
int flapfe_aero_reduced_nonlinear(const flapfe_aero_reduced *ra, const flapfe_rigid_state *s,
                                  const double *x, const double *xd, double *fr);

#endif /* FLAPFE_AERO_REDUCED_H */
