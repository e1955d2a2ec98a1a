/*
 * The default linear solver of a step: one Cholesky factorisation of the
 * symmetric part A0 of the effective matrix is kept while dt stays the same,
 * with a snapshot S of the symmetric rotating-frame part (K_G + K_ww) taken
 * at factorisation; each solve iterates dx = A0^-1 res, res <- -D dx on the
 * rest D = A - A0 (so an iteration costs one back-substitution and one
 * sparse product). If the iteration does not converge, A0 is refactorised
 * once with the current S and the solve is retried.
 */
#include <math.h>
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

static double norm2(const double *x, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += x[i] * x[i];
  return sqrt(s);
}

static int solve(flapfe_integrator *it, const double *rhs, double *x) {
  const size_t n = it->n;
  const lapack_int N = (lapack_int)n, KD = (lapack_int)it->A0.kd, LD = (lapack_int)it->A0.ld;
  const double rn = norm2(rhs, n);
  for (int attempt = 0; attempt < 2; ++attempt) {
    memset(x, 0, n * sizeof(double));
    memcpy(it->res, rhs, n * sizeof(double));
    double prev = INFINITY;
    for (size_t k = 0; k < it->o.max_iter; ++k) {
      memcpy(it->dq, it->res, n * sizeof(double));
      LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', N, KD, 1, it->A0.ab, LD, it->dq, N);
      for (size_t i = 0; i < n; ++i) x[i] += it->dq[i];
      ++it->last_iter;
      if (!it->nnz) return FLAPFE_OK; /* A = A0 */
      /* res_{k+1} = res_k - A dq = -D dq, since A0 dq = res_k */
      flapfe_csr_gemv(&it->mo->pat, it->D, -1.0, it->dq, 0.0, it->res);
      const double r = norm2(it->res, n);
      if (!(r <= prev) && k > 2) break; /* diverging */
      prev = r;
      if (r <= it->o.tol * rn || rn == 0.0) return FLAPFE_OK;
    }
    /* Not converged: put the current symmetric rotating part into A0. */
    const int st = factor(it);
    if (st) return st;
  }
  return flapfe_fail(FLAPFE_ENOCONV,
                     "flapfe_integrator_step: the iteration did not converge in %zu "
                     "iterations at t = %g (reduce dt, raise max_iter, or use the direct "
                     "solve)", it->o.max_iter, it->t + it->coef.dt);
}

const flapfe_linsolve_ops flapfe_linsolve_cholesky = {setup, solve};
