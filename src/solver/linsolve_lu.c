/*
 * The plain linear solver of a step: the whole effective matrix re-combined
 * and LU-factorised (LAPACK general band) every step. Kept for reference and
 * benchmarking, and for matrices the iteration cannot handle.
 */
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

static int setup(const flapfe_integrator *it, flapfe_effective *e) {
  const size_t n = it->n, kd = it->mo->kd;
  flapfe__effective_general(it, &e->coef, &e->A0, e->D, e->gb, e->gb_ld);
  e->A0_valid = 0; /* A0 was scratch */
  lapack_int info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n,
                                        (lapack_int)kd, (lapack_int)kd, e->gb, (lapack_int)e->gb_ld,
                                        e->ipiv);
  e->refactored = 1;
  if (info)
    return flapfe__fail(FLAPFE_ELAPACK, "flapfe_integrator_step: dgbtrf info %d", (int)info);
  return FLAPFE_OK;
}

static int apply(const flapfe_integrator *it, flapfe_effective *e, const double *r, double *x) {
  const size_t n = it->n, kd = it->mo->kd;
  memcpy(x, r, n * sizeof(double));
  lapack_int info = LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)kd,
                                        (lapack_int)kd, 1, e->gb, (lapack_int)e->gb_ld,
                                        e->ipiv, x, (lapack_int)n);
  if (info)
    return flapfe__fail(FLAPFE_ELAPACK, "flapfe_integrator_step: dgbtrs info %d", (int)info);
  return FLAPFE_OK;
}

const flapfe_linsolve_ops flapfe_linsolve_lu = {setup, apply, NULL, NULL};
