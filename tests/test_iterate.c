/*
 * The non-linear iteration (src/solver/iterate.c, compiled into this test):
 * its loop, its stop conditions and Aitken's relaxation, on maps whose fixed
 * points and iterates are known in closed form.
 *  - T(z) = -2 z + 3 (fixed point 1): the plain iteration diverges
 *    (|T'| = 2), Aitken's relaxation is the secant method on T(z) - z, exact
 *    for a linear map from its second correction: done on the third pass.
 *  - A contraction T(z) = z/2 + 1 converges plainly: z_k = 2 - 2^(1-k) from 0.
 *  - A pass error stops the loop with its status; a stall stops it with
 *    FLAPFE_ENOCONV; max_pass bounds the passes.
 */
#include <math.h>

#include "test_util.h"
#include "../src/solver/stepper.h"

typedef struct lin {
  double a, b, tol;
  int fail_at, stall_at;
} lin;

static int lin_pass(void *ctx, size_t k, const double *z, double *dz, int *done, int *stalled) {
  const lin *m = ctx;
  if ((int)k == m->fail_at) return FLAPFE_ECALLBACK;
  if ((int)k == m->stall_at) {
    *stalled = 1;
    return FLAPFE_OK;
  }
  dz[0] = m->a * z[0] + m->b - z[0];
  *done = fabs(dz[0]) <= m->tol;
  return FLAPFE_OK;
}

static void aitken_solves_a_diverging_map(void **state) {
  (void)state;
  lin m = {-2.0, 3.0, 1e-12, -1, -1};
  double z = 0.0, dz = 0.0, prev = 0.0;
  size_t passes = 0;
  const flapfe__iteration plain = {1, 50, 0, NULL};
  assert_int_equal(flapfe__iterate(&plain, &z, &dz, lin_pass, &m, &passes), FLAPFE_ENOCONV);
  assert_int_equal(passes, 50);
  assert_true(fabs(z - 1.0) > 1e10); /* |z_k - 1| = 2^k */
  z = 0.0;
  const flapfe__iteration relaxed = {1, 50, 1, &prev};
  assert_ok(flapfe__iterate(&relaxed, &z, &dz, lin_pass, &m, &passes));
  assert_int_equal(passes, 3);
  assert_near(z, 1.0, 1e-15);
}

static void plain_contraction(void **state) {
  (void)state;
  lin m = {0.5, 1.0, 0x1p-20, -1, -1};
  double z = 0.0, dz = 0.0;
  size_t passes = 0;
  const flapfe__iteration plain = {1, 100, 0, NULL};
  assert_ok(flapfe__iterate(&plain, &z, &dz, lin_pass, &m, &passes));
  /* z_k = 2 - 2^(1-k), dz_k = 1 - z_k / 2 = 2^-k: below 2^-20 first at k = 20 */
  assert_int_equal(passes, 21);
  assert_true(z == 2.0 - 0x1p-19);
}

static void stops(void **state) {
  (void)state;
  double z = 0.0, dz = 0.0;
  size_t passes = 0;
  const flapfe__iteration o = {1, 100, 0, NULL};
  lin fail = {0.5, 1.0, 0.0, 3, -1};
  assert_int_equal(flapfe__iterate(&o, &z, &dz, lin_pass, &fail, &passes), FLAPFE_ECALLBACK);
  assert_int_equal(passes, 4);
  z = 0.0;
  lin stall = {0.5, 1.0, 0.0, -1, 5};
  assert_int_equal(flapfe__iterate(&o, &z, &dz, lin_pass, &stall, &passes), FLAPFE_ENOCONV);
  assert_int_equal(passes, 6);
  assert_true(z == 2.0 - 0x1p-4); /* five corrections made */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(aitken_solves_a_diverging_map),
      cmocka_unit_test(plain_contraction),
      cmocka_unit_test(stops),
  };
  return cmocka_run_group_tests_name("iterate", tests, NULL, NULL);
}
