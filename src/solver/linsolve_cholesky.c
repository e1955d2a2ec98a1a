/*
 * The iterative linear solve of a step (the default): the symmetric part A0
 * of the effective matrix (effective.c) factorised by banded Cholesky and
 * kept while its key holds (the step's coefficients and the constant
 * operator's version), the rest D applied in the step's fixed-point
 * iteration (full_order.c). A0 holds a snapshot S of the symmetric
 * rotating-frame stiffness K_G + K_ww at the instant it was factorised;
 * when the iteration stalls (the motion has drifted far from that
 * instant), refresh renews the snapshot and the factor.
 */
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

/* Whether A0 holds a snapshot S: of the rotating-frame stiffness, and of
 * the load terms' tangents (the von Karman plate's) at e->tctx. */
static int has_snapshot(const flapfe_integrator *it) {
  return flapfe__integ_rotating(it) || flapfe__loads_have_tangent(it);
}

static int factor(const flapfe_integrator *it, flapfe_effective *e) {
  const int rot = flapfe__integ_rotating(it), snap = has_snapshot(it);
  if (rot)
    for (size_t p = 0; p < it->nnz; ++p) e->S[p] = it->rop.Kg[p] + it->rop.Kww[p];
  else if (snap)
    memset(e->S, 0, it->nnz * sizeof(double));
  if (e->T) { /* the terms' tangent, kept apart for the step's linearised start */
    memset(e->T, 0, it->nnz * sizeof(double));
    const int st = flapfe__loads_tangent(it, &e->tctx, e->T);
    if (st) {
      e->A0_valid = 0;
      return st;
    }
    for (size_t p = 0; p < it->nnz; ++p) e->S[p] += e->T[p];
  }
  flapfe__effective_symmetric(it, &e->coef, snap ? e->S : NULL, &e->A0);
  lapack_int info = LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)it->n,
                                        (lapack_int)e->A0.kd, e->A0.ab, (lapack_int)e->A0.ld);
  e->ldlt = 0, e->negative = 0;
  if (info && e->T) {
    /* Not positive definite with a term's tangent in it (a von Karman
     * plate's compressed panels past buckling): indefinite, not an error.
     * The same matrix again, by LDL^T, its negative pivots counted. */
    flapfe__effective_symmetric(it, &e->coef, e->S, &e->A0);
    if (!flapfe__band_ldlt(&e->A0, &e->negative)) info = 0, e->ldlt = 1;
    else e->negative = 0;
  }
  if (info) {
    e->A0_valid = 0;
    return flapfe__fail(FLAPFE_ELAPACK,
                       "flapfe_integrator_step: effective matrix not positive definite "
                       "(dpbtrf info %d) at dt = %g%s", (int)info, e->coef.dt,
                       e->T ? ", and singular to working precision (LDL^T)" : "");
  }
  e->A0_valid = 1, e->key = e->coef, e->key_version = it->op_version;
  e->refactored = 1;
  if (it->nnz) flapfe__effective_rest(it, &e->coef, snap ? e->S : NULL, e->D);
  return FLAPFE_OK;
}

/* The factor fits the step when it was made with the same coefficients of
 * the same constant operator. */
static int key_holds(const flapfe_integrator *it, const flapfe_effective *e) {
  return e->A0_valid && e->key_version == it->op_version && e->key.cm == e->coef.cm &&
         e->key.cf == e->coef.cf && e->key.c1 == e->coef.c1;
}

static int setup(const flapfe_integrator *it, flapfe_effective *e) {
  e->refactored = 0;
  if (!key_holds(it, e)) return factor(it, e);
  if (it->nnz) flapfe__effective_rest(it, &e->coef, has_snapshot(it) ? e->S : NULL, e->D);
  return FLAPFE_OK;
}

static int apply(const flapfe_integrator *it, flapfe_effective *e, const double *r, double *dq) {
  const lapack_int N = (lapack_int)it->n;
  memcpy(dq, r, it->n * sizeof(double));
  if (e->ldlt) {
    flapfe__band_ldlt_solve(&e->A0, dq);
    return FLAPFE_OK;
  }
  const lapack_int info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', N, (lapack_int)e->A0.kd, 1,
                                              e->A0.ab, (lapack_int)e->A0.ld, dq, N);
  return info ? flapfe__fail(FLAPFE_ELAPACK, "flapfe_integrator_step: dpbtrs info %d", (int)info)
              : FLAPFE_OK;
}

static void rest(const flapfe_integrator *it, const flapfe_effective *e, const double *x,
                 double *y) {
  flapfe__csr_gemv(&it->mo->pat, e->D, 1.0, x, 0.0, y);
}

const flapfe_linsolve_ops flapfe_linsolve_cholesky = {setup, apply, rest, factor};
