/*
 * LDL^T of a symmetric band matrix without pivoting, for an effective
 * matrix that Cholesky refuses (doc/theory.md, section 6.2): a von Karman
 * plate whose thin panels are compressed past their buckling load has a
 * tangent with negative eigenvalues, and when they outweigh the step's mass
 * term c0 M the effective matrix of the step is indefinite. That is
 * physics, not an error: the step's balance still has a solution near the
 * predictor. The factor A = L D L^T (L unit lower band, D diagonal) keeps the
 * band (no pivoting), and by Sylvester's law of inertia the number of
 * negative entries of D is the number of negative eigenvalues of A.
 *
 * Without pivoting the factor is only as stable as the pivots are large: a
 * pivot below PIVOT_TOL of its own row's diagonal entry (cancellation: a
 * matrix singular or close to it, or growth from an unlucky elimination
 * order; the diagonal spans 16 decades with the clamp penalty, so no global
 * scale serves) is refused, and the caller treats the step as not converged (it is cut back).
 * The column update is the trailing block's rank-one update, dense in the
 * band layout with leading dimension kd (as in LAPACK's dpbtf2).
 */
#include <cblas.h>
#include <math.h>

#include "../core/core.h"
#include "solver.h"

#define PIVOT_TOL 1e-13

int flapfe__band_ldlt(flapfe_band *A, size_t *negative) {
  const size_t n = A->n, kd = A->kd, ld = A->ld;
  double *ab = A->ab;
  double *diag = flapfe__malloc(n * sizeof(double) + 1);
  if (!diag) return -1;
  for (size_t j = 0; j < n; ++j) diag[j] = fabs(ab[j * ld]);
  size_t neg = 0;
  for (size_t j = 0; j < n; ++j) {
    double *col = ab + j * ld;
    const double d = col[0];
    if (!(fabs(d) > PIVOT_TOL * diag[j]) || !isfinite(d)) {
      flapfe__free(diag);
      return -1;
    }
    if (d < 0.0) ++neg;
    const size_t m = kd < n - 1 - j ? kd : n - 1 - j;
    if (m) {
      /* trailing block -= w w^T / d, w the column below the pivot */
      cblas_dsyr(CblasColMajor, CblasLower, (int)m, -1.0 / d, col + 1, 1, col + ld,
                 (int)(kd ? kd : 1));
      cblas_dscal((int)m, 1.0 / d, col + 1, 1);
    }
  }
  flapfe__free(diag);
  *negative = neg;
  return 0;
}

void flapfe__band_ldlt_solve(const flapfe_band *A, double *x) {
  const size_t n = A->n, kd = A->kd, ld = A->ld;
  const double *ab = A->ab;
  for (size_t j = 0; j < n; ++j) { /* L y = x */
    const double xj = x[j];
    const size_t m = kd < n - 1 - j ? kd : n - 1 - j;
    const double *l = ab + j * ld + 1;
    for (size_t i = 0; i < m; ++i) x[j + 1 + i] -= l[i] * xj;
  }
  for (size_t j = 0; j < n; ++j) x[j] /= ab[j * ld]; /* D z = y */
  for (size_t j = n; j-- > 0;) {                     /* L^T x = z */
    const size_t m = kd < n - 1 - j ? kd : n - 1 - j;
    const double *l = ab + j * ld + 1;
    double s = x[j];
    for (size_t i = 0; i < m; ++i) s -= l[i] * x[j + 1 + i];
    x[j] = s;
  }
}
