/*
 * The plain linear solver of a step: the whole effective matrix re-combined
 * and LU-factorised (LAPACK general band) every step. Kept for reference and
 * benchmarking, and for matrices the iteration cannot handle.
 */
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

static int setup(flapfe_integrator *it) {
  const size_t n = it->n, kd = it->mo->kd;
  flapfe_effective_general(it, &it->coef, &it->A0, it->D, it->gb, it->gb_ld);
  it->A0_valid = 0; /* A0 was scratch */
  lapack_int info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n,
                                        (lapack_int)kd, (lapack_int)kd, it->gb, (lapack_int)it->gb_ld,
                                        it->ipiv);
  it->last_refactor = 1;
  if (info)
    return flapfe_fail(FLAPFE_ELAPACK, "flapfe_integrator_step: dgbtrf info %d", (int)info);
  return FLAPFE_OK;
}

static int apply(flapfe_integrator *it, const double *r, double *x) {
  const size_t n = it->n, kd = it->mo->kd;
  memcpy(x, r, n * sizeof(double));
  lapack_int info = LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)kd,
                                        (lapack_int)kd, 1, it->gb, (lapack_int)it->gb_ld,
                                        it->ipiv, x, (lapack_int)n);
  if (info)
    return flapfe_fail(FLAPFE_ELAPACK, "flapfe_integrator_step: dgbtrs info %d", (int)info);
  return FLAPFE_OK;
}

const flapfe_linsolve_ops flapfe_linsolve_lu = {setup, apply, NULL, NULL};
