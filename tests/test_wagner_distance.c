/*
 * Pin 4 (issue 34): Wagner's lag measures the distance travelled over a step
 * with the speed changing within it. The channel (src/aero/wagner.c) takes
 * ds = dt (|U_n| + |U_n+1|) / (2 b), exact for a speed linear in time, and
 * integrates its states exactly for an input linear in s; so the response to
 * an input that goes from 0 to 1 over the first step and stays at 1, on a
 * wing accelerating from 2 to 12 m/s in 0.1 s (b = 0.01 m), equals the closed
 * form at the exact distance s(t) = (U0 t + a t^2 / 2) / b to round-off, at
 * any step. Taking the step's end speed instead moves it by 1.4e-3 at 10 steps.
 * Kills "Wagner: distance from the end speed".
 */
#include "test_util.h"

#include "../src/aero/aero_impl.h"

static const double A[2] = {0.165, 0.335}, B[2] = {0.0455, 0.3}; /* R. T. Jones */

/* the closed form: input linear in s on [0, s1] from 0 to 1, then 1 */
static double exact(double s, double s1) {
  double y = 1.0 - A[0] - A[1];
  for (int i = 0; i < 2; ++i) {
    const double x = B[i] * s1, g = -expm1(-x) / x;
    const double z1 = A[i] * (1.0 - g);
    y += A[i] + (z1 - A[i]) * exp(-B[i] * (s - s1));
  }
  return y;
}

static void distance_at_a_changing_speed(void **state) {
  (void) state;
  const double U0 = 2.0, acc = 100.0, b = 0.01, T = 0.1;
  for (int n = 10; n <= 1000; n *= 10) {
    flapfe_lag l;
    assert_int_equal(flapfe__lag_alloc(&l, 1), 0);
    l.sp[0] = U0; /* the committed state at t = 0: input 0, speed U0 */
    const double dt = T / n;
    double y = 0.0;
    for (int k = 1; k <= n; ++k) {
      const double t = k * dt;
      y = flapfe__lag_channel(&l, 0, t, 1.0, U0 + acc * t, b, FLAPFE_LOAD_STEP, 0.0);
      flapfe__lag_commit(&l);
    }
    const double s = (U0 * T + 0.5 * acc * T * T) / b, s1 = (U0 * dt + 0.5 * acc * dt * dt) / b;
    print_message("%d steps: y %.15f, closed form %.15f\n", n, y, exact(s, s1));
    assert_near(y, exact(s, s1), 1e-13);
    flapfe__lag_free(&l);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(distance_at_a_changing_speed)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
