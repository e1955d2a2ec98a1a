/*
 * The integrator's load seam (flapfe_integrator_add_load) and the options
 * ABI:
 *  - a uniform pressure on the Table 1 plate, heavily damped to its static
 *    limit, against the static solution of (K + P) q = f solved here from the
 *    exported stiffness; root loads against the closed-form resultants;
 *  - a state-dependent host load f = -kappa M q (a spring on every mass
 *    element), which must iterate inside each step: the first mode then
 *    vibrates at w' = sqrt(w1^2 + kappa), and average-acceleration Newmark
 *    (the trapezoidal rule) gives q_n = q_0 cos(n theta), theta = 2
 *    atan(w' dt / 2), exactly;
 *  - failing and non-finite callbacks, destructors, all-or-nothing calls;
 *  - an _options_init given an older, shorter struct writes nothing beyond it.
 */
#include <lapacke.h>
#include <stdint.h>

#include "test_util.h"

static const double L = 1.0, B = 0.5, H = 0.0025, E = 70e9, NU = 0.3, RHO = 3000;

typedef struct pressure {
  const double *f; /* consistent nodal load of the pressure */
  int calls, destroyed;
} pressure;

static int pressure_load(double t, const double *q, const double *v, size_t n, double *f,
                         void *user) {
  (void)t, (void)q, (void)v;
  pressure *p = user;
  memcpy(f, p->f, n * sizeof *f);
  ++p->calls;
  return 0;
}

static void pressure_destroy(void *user) { ++((pressure *)user)->destroyed; }

/* Tip deflection w(L, B/2) of a DOF vector. */
static double tip_w(const flapfe_model *mo, const double *q) {
  double d[3];
  assert_ok(flapfe_model_probe(mo, q, L, 0.5 * B, d));
  return d[2];
}

static double first_omega(const flapfe_model *mo) {
  flapfe_modal *md = test_modes(mo, 1, FLAPFE_EIG_LAPACK_BAND);
  double f;
  assert_ok(flapfe_modal_frequency(md, 0, &f));
  flapfe_modal_free(md);
  return 2 * 3.14159265358979323846 * f;
}

static void uniform_pressure_static_limit(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(L, B, 16, 8, H, E, NU, RHO, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo), kd = flapfe_model_bandwidth(mo);
  const double p0 = 10.0, traction[3] = {0, 0, p0};
  double *f = malloc(n * sizeof *f), *qs = malloc(n * sizeof *qs), *q = malloc(n * sizeof *q);
  double *kb = malloc((kd + 1) * n * sizeof *kb);
  assert_ok(flapfe_model_uniform_load(mo, traction, 0, f, n));
  /* the static solution (K + P) q = f, by this test's own Cholesky solve */
  assert_ok(flapfe_model_export_band(mo, FLAPFE_MATRIX_STIFFNESS, kb, kd + 1));
  memcpy(qs, f, n * sizeof *qs);
  assert_int_equal(LAPACKE_dpbsv(LAPACK_COL_MAJOR, 'L', (int)n, (int)kd, 1, kb, (int)kd + 1, qs,
                                 (int)n), 0);
  /* Rayleigh a = w1, b = 1/w1: every mode at least critically damped
   * (zeta(w) = (w1/w + w/w1)/2 >= 1), all decaying at least as e^{-w1 t}
   * (w1 = 12.6/s); after 3 s the transient is below 1e-14 (times the
   * polynomial factor of the critical mode, < 40): the budget is the linear
   * solves' 1e-12, the tolerance 1e-6 the issue's. Rayleigh damping does not
   * reach the penalty's own stiff modes at the clamp (the penalty is no
   * material): generalized-alpha with rho_inf = 0 annihilates them, or the
   * reactions would ring. */
  const double w1 = first_omega(mo);
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  o.rayleigh_mass = w1, o.rayleigh_stiff = 1.0 / w1;
  o.scheme = FLAPFE_SCHEME_GENERALIZED_ALPHA, o.rho_inf = 0.0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &o, &it));
  pressure pr = {f, 0, 0};
  assert_ok(flapfe_integrator_add_load(it, pressure_load, 0, &pr, pressure_destroy));
  assert_true(pr.calls > 0); /* the consistent acceleration saw the load */
  for (int s = 0; s < 600; ++s) assert_ok(flapfe_integrator_step(it, 0.005));
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  assert_rel(tip_w(mo, q), tip_w(mo, qs), 1e-6);
  /* Resultants: the w functions interpolate w = 1 exactly, so the consistent
   * load of p is p S in z and -p S L/2 about y (w = -x); the wing pushes its
   * root with the load it carries. */
  flapfe_root_loads rl = FLAPFE_ROOT_LOADS_INIT;
  assert_ok(flapfe_integrator_root_loads(it, NULL, &rl));
  const double S = L * B;
  assert_near(rl.external[2], p0 * S, 1e-12 * p0 * S);
  assert_near(rl.external[4], -p0 * S * L / 2, 1e-12 * p0 * S);
  for (int k = 0; k < 6; ++k) {
    assert_near(rl.total[k], rl.external[k], 1e-6 * p0 * S);
    assert_near(rl.summed[k], rl.external[k], 1e-6 * p0 * S);
    assert_near(rl.aero[k], 0.0, 0.0);
    assert_near(rl.inertial[k], 0.0, 0.0);
  }
  flapfe_integrator_free(it);
  assert_int_equal(pr.destroyed, 1);
  free(f), free(qs), free(q), free(kb);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

typedef struct spring {
  const flapfe_model *mo;
  double kappa;
} spring;

static int spring_load(double t, const double *q, const double *v, size_t n, double *f,
                       void *user) {
  (void)t, (void)v;
  const spring *s = user;
  if (flapfe_model_matvec(s->mo, FLAPFE_MATRIX_MASS, q, f)) return 1;
  for (size_t i = 0; i < n; ++i) f[i] *= -s->kappa;
  return 0;
}

static void state_dependent_load_iterates(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(L, B, 8, 4, H, E, NU, RHO, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_modal *md = test_modes(mo, 1, FLAPFE_EIG_LAPACK_BAND);
  double f1, *phi = malloc(n * sizeof *phi), *q = malloc(n * sizeof *q);
  assert_ok(flapfe_modal_frequency(md, 0, &f1));
  assert_ok(flapfe_modal_shape(md, 0, phi, n));
  const double w1 = 2 * 3.14159265358979323846 * f1, kappa = 3.0 * w1 * w1;
  const double wp = sqrt(w1 * w1 + kappa), dt = (2 * 3.14159265358979323846 / wp) / 40.0;
  const double theta = 2.0 * atan(0.5 * wp * dt);
  /* starts from a mass-normalised mode (metres on this plate): a scale-free
   * linear test, so no bound on the displacement */
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  o.divergence_ratio = 0.0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &o, &it));
  spring sp = {mo, kappa};
  assert_ok(flapfe_integrator_add_load(it, spring_load, 1, &sp, NULL));
  assert_ok(flapfe_integrator_set_state(it, 0.0, phi, NULL));
  const double w0 = tip_w(mo, phi);
  size_t iters = 0, max_iters = 0;
  for (int s = 1; s <= 100; ++s) {
    assert_ok(flapfe_integrator_step(it, dt));
    flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
    assert_ok(flapfe_integrator_step_stats(it, &ss));
    iters = ss.load_passes;
    if (iters > max_iters) max_iters = iters;
    assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
    /* budget: the penalty's 1e-8 on the mode and the load iteration's 1e-10
     * per step over 100 steps */
    assert_near(tip_w(mo, q) / w0, cos(s * theta), 1e-6);
  }
  /* a contraction of ratio kappa dt^2/4 = 0.018: about six passes to 1e-10 */
  assert_true(max_iters >= 2 && max_iters <= 10);
  /* one pass cannot converge: the step fails and keeps the last good state */
  o.max_iter = 1, o.max_load_iter = 1;
  flapfe_integrator *one = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &o, &one));
  assert_ok(flapfe_integrator_add_load(one, spring_load, 1, &sp, NULL));
  assert_ok(flapfe_integrator_set_state(one, 0.0, phi, NULL));
  assert_fails(flapfe_integrator_step(one, dt), FLAPFE_ENOCONV, "did not converge");
  assert_near(flapfe_integrator_time(one), 0.0, 0.0);
  assert_ok(flapfe_integrator_state(one, q, NULL, NULL, n));
  for (size_t i = 0; i < n; ++i) assert_near(q[i], phi[i], 0.0);
  flapfe_integrator_free(one);
  flapfe_integrator_free(it);
  flapfe_modal_free(md);
  free(phi), free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

typedef struct flaky {
  double fail_after; /* fail for t > fail_after */
  int nonfinite, destroyed;
} flaky;

static int flaky_load(double t, const double *q, const double *v, size_t n, double *f,
                      void *user) {
  (void)q, (void)v;
  flaky *k = user;
  if (t > k->fail_after) {
    if (!k->nonfinite) return -1;
    f[n / 2] = NAN;
  }
  return 0;
}

static void flaky_destroy(void *user) { ++((flaky *)user)->destroyed; }

static void load_error_paths(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(L, B, 4, 2, H, E, NU, RHO, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, NULL, &it));
  flaky k = {-1.0, 0, 0};
  /* NULL arguments: refused, the destructor still runs */
  assert_fails(flapfe_integrator_add_load(NULL, flaky_load, 0, &k, flaky_destroy), FLAPFE_EINVAL,
               "integrator");
  assert_int_equal(k.destroyed, 1);
  assert_fails(flapfe_integrator_add_load(it, NULL, 0, &k, flaky_destroy), FLAPFE_EINVAL, "fn");
  assert_int_equal(k.destroyed, 2);
  /* a load failing at once: the add fails, the integrator stays as it was */
  assert_fails(flapfe_integrator_add_load(it, flaky_load, 0, &k, flaky_destroy),
               FLAPFE_ECALLBACK, "host load");
  assert_int_equal(k.destroyed, 3);
  assert_ok(flapfe_integrator_step(it, 1e-3));
  /* failing later: the step fails and keeps the last good state */
  flaky late = {1.5e-3, 0, 0};
  assert_ok(flapfe_integrator_add_load(it, flaky_load, 1, &late, flaky_destroy));
  assert_fails(flapfe_integrator_step(it, 1e-3), FLAPFE_ECALLBACK, "host load");
  assert_near(flapfe_integrator_time(it), 1e-3, 0.0);
  late.nonfinite = 1;
  assert_fails(flapfe_integrator_step(it, 1e-3), FLAPFE_ENONFINITE, "non-finite");
  assert_near(flapfe_integrator_time(it), 1e-3, 0.0);
  double *q = malloc(n * sizeof *q);
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  for (size_t i = 0; i < n; ++i) assert_near(q[i], 0.0, 0.0);
  /* set_state is all or nothing too */
  for (size_t i = 0; i < n; ++i) q[i] = 1e-6;
  assert_fails(flapfe_integrator_set_state(it, 1.0, q, NULL), FLAPFE_ENONFINITE, "non-finite");
  assert_near(flapfe_integrator_time(it), 1e-3, 0.0);
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  for (size_t i = 0; i < n; ++i) assert_near(q[i], 0.0, 0.0);
  free(q);
  flapfe_integrator_free(it);
  assert_int_equal(late.destroyed, 1);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* A host built against an older, shorter options struct: init must not
 * write past it, and create must accept it with defaults for the rest. */
static void options_short_struct(void **state) {
  (void)state;
  unsigned char buf[sizeof(flapfe_integrator_options) + 32];
  const size_t old = offsetof(flapfe_integrator_options, load_tol);
  memset(buf, 0xAB, sizeof buf);
  flapfe_integrator_options *o = (flapfe_integrator_options *)(void *)buf;
  flapfe_integrator_options_init(o, old);
  assert_int_equal(o->struct_size, old);
  for (size_t i = old; i < sizeof buf; ++i) assert_int_equal(buf[i], 0xAB);
  flapfe_mesh *me = test_plate(L, B, 4, 2, H, E, NU, RHO, 1);
  flapfe_model *mo = test_model(me);
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, o, &it));
  flapfe_integrator_free(it);
  unsigned char mb[sizeof(flapfe_model_options) + 16];
  memset(mb, 0xCD, sizeof mb);
  const size_t mold = offsetof(flapfe_model_options, penalty_factor);
  flapfe_model_options_init((flapfe_model_options *)(void *)mb, mold);
  for (size_t i = mold; i < sizeof mb; ++i) assert_int_equal(mb[i], 0xCD);
  flapfe_model *m2 = NULL;
  assert_ok(flapfe_model_create(me, (flapfe_model_options *)(void *)mb, &m2));
  flapfe_model_free(m2);
  unsigned char db[sizeof(flapfe_modal_options) + 16];
  memset(db, 0xEF, sizeof db);
  const size_t dold = offsetof(flapfe_modal_options, method);
  flapfe_modal_options_init((flapfe_modal_options *)(void *)db, dold);
  for (size_t i = dold; i < sizeof db; ++i) assert_int_equal(db[i], 0xEF);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* A velocity-dependent host load under generalized-alpha: f = -c M q' given
 * as a state-dependent load is the same equation as mass-proportional
 * Rayleigh damping c M, and both enter the balance at the same mid-point
 * velocity (1 - af) v_{n+1} + af v_n, so the two runs agree to the load
 * iteration's tolerance (load_tol 1e-10; measured 1.7e-11, 1e-8 allowed);
 * a load evaluated at another velocity (v_{n+1}, or v_n) differs at O(af c dt)
 * per step, 1e-3 after the run. */
static int damping_load(double t, const double *q, const double *v, size_t n, double *f,
                        void *user) {
  const flapfe_model *mo = user;
  (void)t, (void)q;
  if (flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, v, f)) return 1;
  for (size_t i = 0; i < n; ++i) f[i] *= -40.0;
  return 0;
}

static void velocity_load_under_alpha(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(0.1, 0.04, 8, 4, 5e-4, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(m);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_modal *md = test_modes(mo, 1, FLAPFE_EIG_LAPACK_BAND);
  double *phi = calloc(n, sizeof *phi), *qa = calloc(n, sizeof *qa), *qb = calloc(n, sizeof *qb);
  assert_ok(flapfe_modal_shape(md, 0, phi, n));
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  /* starts from a mass-normalised mode (metres on this plate): a scale-free
   * linear test, so no bound on the displacement */
  o.scheme = FLAPFE_SCHEME_GENERALIZED_ALPHA, o.rho_inf = 0.6, o.divergence_ratio = 0.0;
  flapfe_integrator *a = NULL, *b = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &o, &a));
  assert_ok(flapfe_integrator_add_load(a, damping_load, 1, mo, NULL));
  o.rayleigh_mass = 40.0;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &o, &b));
  assert_ok(flapfe_integrator_set_state(a, 0.0, phi, NULL));
  assert_ok(flapfe_integrator_set_state(b, 0.0, phi, NULL));
  for (int s = 0; s < 200; ++s) {
    assert_ok(flapfe_integrator_step(a, 2e-4));
    assert_ok(flapfe_integrator_step(b, 2e-4));
  }
  assert_ok(flapfe_integrator_state(a, qa, NULL, NULL, n));
  assert_ok(flapfe_integrator_state(b, qb, NULL, NULL, n));
  double d = 0.0, s = 0.0, s0 = 0.0;
  for (size_t i = 0; i < n; ++i)
    d = fmax(d, fabs(qa[i] - qb[i])), s = fmax(s, fabs(qb[i])), s0 = fmax(s0, fabs(phi[i]));
  assert_true(s > 0.1 * s0); /* the mode has not died out (c t / 2 = 0.8: about e^-0.8) */
  assert_true(d <= 1e-8 * s);
  free(phi), free(qa), free(qb);
  flapfe_integrator_free(a), flapfe_integrator_free(b);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(uniform_pressure_static_limit),
      cmocka_unit_test(state_dependent_load_iterates),
      cmocka_unit_test(load_error_paths),
      cmocka_unit_test(options_short_struct),
      cmocka_unit_test(velocity_load_under_alpha),
  };
  return cmocka_run_group_tests_name("loads", tests, NULL, NULL);
}
