/*
 * Kinematics: rotation sequence and body rates against finite differences of
 * R (doc/theory.md, section 1), continuity of the corrected spin-up law, analytic
 * derivatives of the Fourier and spline laws, callback failures.
 */
#include "test_util.h"

static const double PI = 3.14159265358979323846;

/* A smooth flap/pitch law with every derivative non-zero. */
static int flap_pitch_law(double t, flapfe_flap_pitch *o, void *user) {
  (void)user;
  const double w = 2 * PI * 3.0;
  o->theta = 0.8 * sin(w * t) + 0.1, o->theta_dot = 0.8 * w * cos(w * t);
  o->theta_ddot = -0.8 * w * w * sin(w * t);
  o->beta = 0.5 * cos(w * t + 0.3), o->beta_dot = -0.5 * w * sin(w * t + 0.3);
  o->beta_ddot = -0.5 * w * w * cos(w * t + 0.3);
  return 0;
}

static void flap_pitch_rates_match_rotation(void **state) {
  (void)state;
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_flap_pitch(flap_pitch_law, NULL, NULL, &k));
  /* Central differences with h = 1e-5 s: truncation ~ (w h)^2 ~ 4e-8 of the
   * rates; round-off ~ eps / h ~ 1e-11. 1e-6 separates a right formula from
   * any wrong one (the paper's Eq. 15 swap of beta for beta' is O(1) off). */
  for (double t = 0.0; t < 0.34; t += 0.037) {
    double ew, ed;
    assert_ok(flapfe_kinematics_check(k, t, 1e-5, &ew, &ed));
    assert_true(ew < 1e-6);
    assert_true(ed < 1e-6);
  }
  /* R is orthonormal with det +1; omega = (beta', theta' cos b, -theta' sin b). */
  flapfe_rigid_state s;
  flapfe_flap_pitch a;
  assert_ok(flapfe_kinematics_eval(k, 0.05, &s));
  assert_ok(flapfe_kinematics_angles(k, 0.05, &a));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = 0;
      for (int l = 0; l < 3; ++l) d += s.R[l + 3 * i] * s.R[l + 3 * j];
      assert_near(d, i == j, 1e-15);
    }
  assert_near(s.omega[0], a.beta_dot, 1e-15);
  assert_near(s.omega[1], a.theta_dot * cos(a.beta), 1e-12);
  assert_near(s.omega[2], -a.theta_dot * sin(a.beta), 1e-12);
  flapfe_kinematics_free(k);
}

static void spin_up_is_continuous_at_t_s(void **state) {
  (void)state;
  const double axis[3] = {0, 2, 0}; /* normalised inside */
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_spin_up(axis, 6.0, 15.0, &k));
  flapfe_rigid_state a, b, mid;
  const double e = 1e-9;
  assert_ok(flapfe_kinematics_eval(k, 15.0 - e, &a));
  assert_ok(flapfe_kinematics_eval(k, 15.0 + e, &b));
  /* omega and omega_dot continuous (the printed "t/2 pi" is not). */
  assert_near(a.omega[1], 6.0, 1e-8);
  assert_near(b.omega[1], 6.0, 1e-12);
  assert_near(a.omega_dot[1], 0.0, 1e-8);
  assert_near(b.omega_dot[1], 0.0, 1e-12);
  /* half way: omega = omega_s (1/2 - sin(pi)/(2 pi)) = 3 */
  assert_ok(flapfe_kinematics_eval(k, 7.5, &mid));
  assert_near(mid.omega[1], 3.0, 1e-12);
  assert_near(mid.omega[0], 0.0, 0.0);
  for (double t = 0.5; t < 30.0; t += 1.7) {
    double ew, ed;
    assert_ok(flapfe_kinematics_check(k, t, 1e-4, &ew, &ed));
    assert_true(ew < 1e-7);
    assert_true(ed < 1e-6);
  }
  flapfe_kinematics_free(k);
}

static void constant_rate_and_quaternions(void **state) {
  (void)state;
  const double axis[3] = {0, 0, 1};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_constant_rate(axis, 2.0, &k));
  flapfe_rigid_state s;
  assert_ok(flapfe_kinematics_eval(k, PI / 4, &s)); /* 90 degrees about z */
  assert_near(s.R[1], 1.0, 1e-15);                  /* x_B -> y_I */
  assert_near(s.omega[2], 2.0, 0.0);
  flapfe_kinematics_free(k);
}

static int quat_law(double t, flapfe_rigid_state *s, void *user) {
  const double half = 0.5 * 1.5 * t;
  s->use_quat = 1;
  s->quat[0] = cos(half), s->quat[1] = 0, s->quat[2] = sin(half), s->quat[3] = 0;
  s->omega[1] = 1.5;
  (void)user;
  return 0;
}

static void quaternion_callback_matches_fd(void **state) {
  (void)state;
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_rigid(quat_law, NULL, NULL, &k));
  double ew, ed;
  assert_ok(flapfe_kinematics_check(k, 0.3, 1e-5, &ew, &ed));
  assert_true(ew < 1e-8);
  flapfe_kinematics_free(k);
}

static void fourier_and_table_derivatives(void **state) {
  (void)state;
  const double ta[3] = {0.1, 0.5, 0.05}, tb[3] = {0, 0.2, -0.1};
  const double ba[3] = {0.0, 0.0, 0.3}, bb[3] = {0, 0.4, 0.0};
  flapfe_kinematics *f = NULL, *tab = NULL;
  assert_ok(flapfe_kinematics_create_fourier(10.0, 3, ta, tb, ba, bb, &f));
  /* Sample the same law for the table: 64 points per period. */
  enum { N = 64 };
  double th[N], be[N];
  for (int i = 0; i < N; ++i) {
    flapfe_flap_pitch a;
    assert_ok(flapfe_kinematics_angles(f, 0.1 * i / N, &a));
    th[i] = a.theta, be[i] = a.beta;
  }
  assert_ok(flapfe_kinematics_create_table(0.1, N, th, be, &tab));
  for (double t = 0.0013; t < 0.2; t += 0.0119) {
    flapfe_flap_pitch a, b, ap, am;
    assert_ok(flapfe_kinematics_angles(f, t, &a));
    assert_ok(flapfe_kinematics_angles(tab, t, &b));
    /* Analytic derivatives vs central differences (h = 1e-6 s). Rates reach
     * ~40 rad/s and accelerations ~2e4 rad/s^2 here (harmonics up to 20 Hz);
     * the truncation h^2 y'''/6 and round-off eps |y| / h are both below 1e-6
     * of those scales, hence tolerances of 1e-6 times them. */
    const double h = 1e-6;
    assert_ok(flapfe_kinematics_angles(f, t + h, &ap));
    assert_ok(flapfe_kinematics_angles(f, t - h, &am));
    assert_near((ap.theta - am.theta) / (2 * h), a.theta_dot, 1e-6 * 40);
    assert_near((ap.theta_dot - am.theta_dot) / (2 * h), a.theta_ddot, 1e-6 * 2e4);
    assert_ok(flapfe_kinematics_angles(tab, t + h, &ap));
    assert_ok(flapfe_kinematics_angles(tab, t - h, &am));
    assert_near((ap.theta - am.theta) / (2 * h), b.theta_dot, 1e-6 * 40);
    assert_near((ap.beta_dot - am.beta_dot) / (2 * h), b.beta_ddot, 1e-6 * 2e4);
    /* The spline interpolates the series: cubic spline error ~ h^4 f''''/384
     * with h = T/64: ~ (2 pi 20 * 0.1/64)^4 / 384 * 0.3 rad ~ 1e-4 rad. */
    assert_near(b.theta, a.theta, 2e-4);
    assert_near(b.beta, a.beta, 2e-4);
    /* its rate error ~ h^3 f''''/24: ~0.02 rad/s of ~40 */
    assert_near(b.theta_dot, a.theta_dot, 0.05);
  }
  /* The table is periodic and C2 across the period boundary. */
  flapfe_flap_pitch l, r;
  assert_ok(flapfe_kinematics_angles(tab, 0.1 - 1e-12, &l));
  assert_ok(flapfe_kinematics_angles(tab, 0.1 + 1e-12, &r));
  assert_near(l.theta, r.theta, 1e-9);
  assert_near(l.theta_dot, r.theta_dot, 1e-6);
  assert_near(l.theta_ddot, r.theta_ddot, 1e-3);
  flapfe_kinematics_free(f);
  flapfe_kinematics_free(tab);
}

static int failing_law(double t, flapfe_flap_pitch *o, void *user) {
  (void)o, (void)user;
  return t > 1.0 ? 7 : 0;
}
static int nan_law(double t, flapfe_rigid_state *s, void *user) {
  (void)t, (void)user;
  s->omega[0] = NAN;
  return 0;
}
static int bad_quat_law(double t, flapfe_rigid_state *s, void *user) {
  (void)t, (void)user;
  s->use_quat = 1;
  s->quat[0] = 2.0;
  return 0;
}
/* R11 = 2 (user != NULL) or R = 0: neither is a rotation */
static int bad_matrix_law(double t, flapfe_rigid_state *s, void *user) {
  (void)t;
  if (user) s->R[0] = 2.0;
  else memset(s->R, 0, sizeof s->R);
  return 0;
}
static int destroyed;
static void count_destroy(void *user) {
  (void)user;
  ++destroyed;
}

static void errors_are_reported_and_never_used(void **state) {
  (void)state;
  flapfe_kinematics *k = NULL;
  flapfe_rigid_state s;
  destroyed = 0;
  assert_ok(flapfe_kinematics_create_flap_pitch(failing_law, NULL, count_destroy, &k));
  assert_ok(flapfe_kinematics_eval(k, 0.5, &s));
  assert_fails(flapfe_kinematics_eval(k, 2.0, &s), FLAPFE_ECALLBACK, "returned 7 at t = 2");
  flapfe_kinematics_free(k);
  assert_int_equal(destroyed, 1);
  assert_ok(flapfe_kinematics_create_rigid(nan_law, NULL, NULL, &k));
  assert_fails(flapfe_kinematics_eval(k, 0.0, &s), FLAPFE_ENONFINITE, "not finite");
  flapfe_kinematics_free(k);
  assert_ok(flapfe_kinematics_create_rigid(bad_quat_law, NULL, NULL, &k));
  /* the header promises ECALLBACK or ENONFINITE for a bad callback output */
  assert_fails(flapfe_kinematics_eval(k, 0.0, &s), FLAPFE_ECALLBACK, "quaternion of norm 2");
  assert_fails(flapfe_kinematics_angles(k, 0.0, NULL), FLAPFE_EINVAL, "out");
  flapfe_flap_pitch a;
  assert_fails(flapfe_kinematics_angles(k, 0.0, &a), FLAPFE_ESTATE, "not a flap/pitch");
  assert_fails(flapfe_kinematics_check(k, 0.0, 0.0, NULL, NULL), FLAPFE_EINVAL, "h = 0");
  flapfe_kinematics_free(k);
  /* a host's R is checked as a quaternion is (was accepted) */
  int flag = 1;
  assert_ok(flapfe_kinematics_create_rigid(bad_matrix_law, &flag, NULL, &k));
  assert_fails(flapfe_kinematics_eval(k, 0.0, &s), FLAPFE_ECALLBACK, "not a rotation");
  flapfe_kinematics_free(k);
  assert_ok(flapfe_kinematics_create_rigid(bad_matrix_law, NULL, NULL, &k));
  assert_fails(flapfe_kinematics_eval(k, 0.0, &s), FLAPFE_ECALLBACK, "det 0");
  flapfe_kinematics_free(k);
  /* the destructor runs also when creation fails */
  destroyed = 0;
  assert_fails(flapfe_kinematics_create_flap_pitch(NULL, NULL, count_destroy, &k),
               FLAPFE_EINVAL, "fn");
  assert_int_equal(destroyed, 1);
  assert_null(k);
  const double zero[3] = {0, 0, 0}, y[3] = {0, 1, 0};
  assert_fails(flapfe_kinematics_create_constant_rate(zero, 1.0, &k), FLAPFE_EINVAL, "zero");
  assert_fails(flapfe_kinematics_create_spin_up(y, 6.0, 0.0, &k), FLAPFE_EINVAL, "t_s = 0");
  assert_fails(flapfe_kinematics_create_table(1.0, 3, zero, zero, &k), FLAPFE_EINVAL,
               "need at least 4");
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), -1.0, 0, 0, 0, 0, 0, 0};
  assert_fails(flapfe_kinematics_create_harmonic(&h, &k), FLAPFE_EINVAL, "frequency");
  flapfe_kinematics_free(NULL);
}

static void harmonic_law(void **state) {
  (void)state;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 9.07, 0.7, 0.0, 0.05, 0.3, PI / 2, 0.0};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &k));
  flapfe_flap_pitch a;
  const double t = 0.013;
  assert_ok(flapfe_kinematics_angles(k, t, &a));
  const double w = 2 * PI * 9.07;
  assert_near(a.theta, 0.05 + 0.7 * sin(w * t), 1e-14);
  assert_near(a.beta, 0.3 * sin(w * t + PI / 2), 1e-14);
  assert_near(a.theta_ddot, -0.7 * w * w * sin(w * t), 1e-9);
  flapfe_kinematics_free(k);
}

/* A tiny but valid axis (1e-200: its square underflows) is a direction, not
 * the zero vector. */
static void tiny_axis_is_valid(void **state) {
  (void)state;
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_constant_rate((const double[3]){0, 1e-200, 0}, 2.0, &k));
  flapfe_rigid_state s;
  assert_ok(flapfe_kinematics_eval(k, 0.5, &s));
  assert_near(s.omega[1], 2.0, 1e-15);
  flapfe_kinematics_free(k);
  assert_fails(flapfe_kinematics_create_constant_rate((const double[3]){0, 0, 0}, 2.0, &k),
               FLAPFE_EINVAL, "zero vector");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(tiny_axis_is_valid),
      cmocka_unit_test(flap_pitch_rates_match_rotation),
      cmocka_unit_test(spin_up_is_continuous_at_t_s),
      cmocka_unit_test(constant_rate_and_quaternions),
      cmocka_unit_test(quaternion_callback_matches_fd),
      cmocka_unit_test(fourier_and_table_derivatives),
      cmocka_unit_test(errors_are_reported_and_never_used),
      cmocka_unit_test(harmonic_law),
  };
  return cmocka_run_group_tests_name("kinematics", tests, NULL, NULL);
}
