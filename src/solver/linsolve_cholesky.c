/*
 * The default linear solver of a step: one Cholesky factorisation of the
 * symmetric part A0 of the effective matrix is kept while dt stays the same,
 * with a snapshot S of the symmetric rotating-frame part (K_G + K_ww) taken
 * at factorisation; the step iterates dx = A0^-1 res, res <- -D dx on the
 * rest D = A - A0 (so an iteration costs one back-substitution and one
 * sparse product). If the iteration stalls, A0 is refactorised with the
 * current S (refresh).
 */
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

static int factor(flapfe_integrator *it) {
  const flapfe_model *mo = it->mo;
  const int rot = flapfe_integ_rotating(it);
  if (rot)
    for (size_t p = 0; p < it->nnz; ++p) it->S[p] = mo->rot.Kg[p] + mo->rot.Kww[p];
  flapfe_effective_symmetric(it, &it->coef, rot ? it->S : NULL, &it->A0);
  lapack_int info = LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)it->n,
                                        (lapack_int)it->A0.kd, it->A0.ab, (lapack_int)it->A0.ld);
  if (info) {
    it->A0_valid = 0;
    return flapfe_fail(FLAPFE_ELAPACK,
                       "flapfe_integrator_step: effective matrix not positive definite "
                       "(dpbtrf info %d) at dt = %g", (int)info, it->coef.dt);
  }
  it->A0_valid = 1, it->A0_dt = it->coef.dt;
  it->last_refactor = 1;
  if (it->nnz) flapfe_effective_rest(it, &it->coef, rot ? it->S : NULL, it->D);
  return FLAPFE_OK;
}

static int setup(flapfe_integrator *it) {
  it->last_refactor = 0;
  if (!it->A0_valid || it->A0_dt != it->coef.dt) return factor(it);
  if (it->nnz) flapfe_effective_rest(it, &it->coef, flapfe_integ_rotating(it) ? it->S : NULL, it->D);
  return FLAPFE_OK;
}

static int apply(flapfe_integrator *it, const double *r, double *dq) {
  const lapack_int N = (lapack_int)it->n;
  memcpy(dq, r, it->n * sizeof(double));
  const lapack_int info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', N, (lapack_int)it->A0.kd, 1,
                                              it->A0.ab, (lapack_int)it->A0.ld, dq, N);
  return info ? flapfe_fail(FLAPFE_ELAPACK, "flapfe_integrator_step: dpbtrs info %d", (int)info)
              : FLAPFE_OK;
}

static void rest(const flapfe_integrator *it, const double *x, double *y) {
  flapfe_csr_gemv(&it->mo->pat, it->D, 1.0, x, 0.0, y);
}

const flapfe_linsolve_ops flapfe_linsolve_cholesky = {setup, apply, rest, factor};
