/* Dense vector helpers, written once for every layer (core.h). */
#include <cblas.h>
#include <math.h>
#include <string.h>

#include "core.h"

double flapfe__dot(const double *x, const double *y, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += x[i] * y[i];
  return s;
}

double flapfe__norm2(const double *x, size_t n) { return sqrt(flapfe__dot(x, x, n)); }

void flapfe__project_columns(const double *W, size_t n, size_t m, const double *f, double *y) {
  for (size_t j = 0; j < m; ++j) y[j] = flapfe__dot(W + j * n, f, n);
}

void flapfe__rotate3(const double *R, int transpose, const double x[3], double y[3]) {
  for (int i = 0; i < 3; ++i) {
    y[i] = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double r = !R ? (double)(k == i) : transpose ? R[k + 3 * i] : R[i + 3 * k];
      y[i] += r * x[k];
    }
  }
}

void flapfe__rotation_check(const double R[9], double *err, double *det) {
  double e = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double d = 0.0;
      for (int k = 0; k < 3; ++k) d += R[k + 3 * a] * R[k + 3 * b];
      e = fmax(e, fabs(d - (a == b)));
    }
  *err = e;
  *det = R[0] * (R[4] * R[8] - R[7] * R[5]) - R[3] * (R[1] * R[8] - R[7] * R[2]) +
         R[6] * (R[1] * R[5] - R[4] * R[2]);
}

void flapfe__expand_columns(const double *W, size_t n, size_t r, const double *x, double *f) {
  /* BLAS: the reduced integrator expands its state every step (for the
   * range measures and the divergence check), 2 n r flops; measured on the
   * insect wing (n = 2094, r = 16) 4.5 instructions a multiply-add in the
   * plain loop, 60 % of the reduced step with the measures */
  if (!n) return;
  if (!r) {
    memset(f, 0, n * sizeof *f);
    return;
  }
  cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)r, 1.0, W, (int)n, x, 1, 0.0, f, 1);
}
