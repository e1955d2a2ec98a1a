/*
 * The band LDL^T of an indefinite effective matrix (src/solver/band_ldlt.c,
 * compiled in): on symmetric band matrices with negative eigenvalues (a
 * diagonally dominant band made indefinite by a shift, as c0 M + K_t of a
 * buckling plate), the solve equals LAPACK's dense dgesv (1e-10 relative:
 * the condition number ~1e3 times round-off) and the negative pivots are
 * the negative eigenvalues counted by LAPACK's dsbev (Sylvester's law of
 * inertia: exact). A matrix with a zero pivot is refused.
 */
#include <lapacke.h>

#include "test_util.h"
#include "../src/solver/solver.h"

/* the library's allocator is internal: this test brings its own */
void *flapfe__malloc(size_t size) { return malloc(size); }
void flapfe__free(void *p) { free(p); }
void *flapfe__calloc(size_t n, size_t size) { return calloc(n, size); }
int flapfe__mul_size(size_t a, size_t b, size_t *out) {
  if (b && a > (size_t)-1 / b) return -1;
  *out = a * b;
  return 0;
}

static void make(size_t n, size_t kd, double shift, flapfe_band *A, double *dense) {
  assert_int_equal(flapfe__band_alloc(A, n, kd), 0);
  memset(dense, 0, n * n * sizeof *dense);
  for (size_t j = 0; j < n; ++j)
    for (size_t i = j; i <= j + kd && i < n; ++i) {
      double v = i == j ? 4.0 + sin(0.37 * (double)j) - shift : 0.7 * cos(1.3 * (double)(i + 2 * j));
      *flapfe__band_at(A, i, j) = v;
      if (i == 0 && j == 0 && shift > 2.2) v = -3.0; /* a negative first pivot too */
      *flapfe__band_at(A, i, j) = v;
      dense[i + n * j] = dense[j + n * i] = v;
    }
}

static void solves_and_counts(void **state) {
  (void)state;
  const size_t n = 60, kd = 5;
  const double shifts[4] = {0.0, 1.5, 2.0, 2.5};
  for (int s = 0; s < 4; ++s) {
    flapfe_band A, W;
    double *dense = malloc(n * n * 8), *x = malloc(n * 8), *y = malloc(n * 8), *ev = malloc(n * 8);
    lapack_int *piv = malloc(n * sizeof *piv);
    make(n, kd, shifts[s], &A, dense);
    make(n, kd, shifts[s], &W, dense);
    /* LAPACK's eigenvalues of the same band */
    assert_int_equal(LAPACKE_dsbev(LAPACK_COL_MAJOR, 'N', 'L', (lapack_int)n, (lapack_int)kd,
                                   W.ab, (lapack_int)W.ld, ev, NULL, 1), 0);
    size_t neg_ref = 0;
    double gap = INFINITY;
    for (size_t i = 0; i < n; ++i) neg_ref += ev[i] < 0.0, gap = fmin(gap, fabs(ev[i]));
    size_t neg = 99;
    assert_int_equal(flapfe__band_ldlt(&A, &neg), 0);
    printf("    shift %.1f: %zu negative pivots, %zu negative eigenvalues (smallest |ev| %.2e)\n",
           shifts[s], neg, neg_ref, gap);
    assert_int_equal(neg, neg_ref);
    if (s > 0) assert_true(neg > 0); /* indefinite cases are there */
    for (size_t i = 0; i < n; ++i) x[i] = y[i] = cos(0.9 * (double)i) + 0.1 * (double)i;
    flapfe__band_ldlt_solve(&A, x);
    assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, dense, (lapack_int)n, piv,
                                   y, (lapack_int)n), 0);
    double ym = 0.0;
    for (size_t i = 0; i < n; ++i) ym = fmax(ym, fabs(y[i]));
    for (size_t i = 0; i < n; ++i) assert_near(x[i], y[i], 1e-10 * ym);
    flapfe__band_free(&A), flapfe__band_free(&W);
    free(dense), free(x), free(y), free(ev), free(piv);
  }
}

/* A pivot at round-off of its diagonal (a singular leading block: 1 - 1
 * with 1e-14 left) is refused, not divided by. */
static void refuses_a_zero_pivot(void **state) {
  (void)state;
  flapfe_band A;
  assert_int_equal(flapfe__band_alloc(&A, 3, 1), 0);
  *flapfe__band_at(&A, 0, 0) = 1.0, *flapfe__band_at(&A, 1, 0) = 1.0;
  *flapfe__band_at(&A, 1, 1) = 1.0 + 1e-14, *flapfe__band_at(&A, 2, 1) = 2.0;
  *flapfe__band_at(&A, 2, 2) = 3.0; /* the second pivot is 1e-14 */
  size_t neg = 0;
  assert_int_equal(flapfe__band_ldlt(&A, &neg), -1);
  flapfe__band_free(&A);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(solves_and_counts),
      cmocka_unit_test(refuses_a_zero_pivot),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
