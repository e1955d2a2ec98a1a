/*
 * The von Karman plate's consistent damping and its Newton in the
 * integrator (theory sections 6.2 and 16, "Damping"):
 *  - a damped large-amplitude free vibration closes its energy balance:
 *    kinetic + strain energy + the work of flapfe_model_damping_force
 *    (b K_mat(q) v, whose power is b int eps'.C eps' >= 0) stay at the
 *    released energy, to the scheme's own non-linear drift (the undamped
 *    run's, measured beside it), while the damping takes most of it;
 *  - at small amplitude the damped von Karman run is the linear one (1e-6:
 *    the membrane terms are (w/h)^2 ~ 1e-12 of the bending);
 *  - a step whose effective matrix is indefinite (a strip compressed past
 *    its Euler loads, the step long enough that c0 M does not hide it) is
 *    solved by LDL^T, its negative pivots the number of Euler loads below
 *    the applied one (Sylvester's inertia: 0, 1, 2 for P / P1 = 0.5, 2, 12
 *    with P2 = 9 P1 for a cantilever).
 */
#include "test_util.h"



typedef struct balance {
  double drift;     /* largest |E + D - E0| / E0 */
  double dissipated; /* D at the end / E0 */
  double *q_end;    /* the final state (caller frees) */
} balance;

/* Released from scale x the static shape under 16 kPa (w / h = 1.8 at scale
 * 1) with stiffness-proportional damping b; 200 steps a linear period (1/441
 * s), `periods` of them. D: the damping force's work, by the trapezoidal
 * rule on its power at the steps' ends (the scheme's own quadrature of a
 * linear damper's work). */
static balance damped_release(flapfe_geometry g, double scale, double b, double periods) {
  flapfe_mesh *mesh = test_clamped_square(4);
  flapfe_model *mo = test_model_geometry(mesh, g);
  const size_t n = flapfe_model_dof_count(mo);
  double *f = calloc(n, 8), *q = calloc(n, 8), *v = calloc(n, 8), *wk = calloc(n, 8);
  double *fd = calloc(n, 8);
  const double pz[3] = {0.0, 0.0, 16000.0};
  assert_ok(flapfe_model_uniform_load(mo, pz, 0, f, n));
  {
    flapfe_model *vk = test_model_geometry(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
    assert_ok(flapfe_static_solve(vk, f, NULL, NULL, NULL, q, NULL));
    flapfe_model_free(vk);
  }
  for (size_t i = 0; i < n; ++i) q[i] *= scale;
  const double E0 = test_mech_energy(mo, q, v, wk);
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.rayleigh_stiff = b;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &io, &it));
  assert_ok(flapfe_integrator_set_state(it, 0.0, q, NULL));
  const double dt = 1.0 / 441.0 / 200.0;
  const int nsteps = (int)(periods * 200 + 0.5);
  balance out = {0.0, 0.0, NULL};
  double D = 0.0, P0 = 0.0; /* P at the state before: zero at release */
  for (int k = 1; k <= nsteps; ++k) {
    assert_ok(flapfe_integrator_step(it, dt));
    assert_ok(flapfe_integrator_state(it, q, v, NULL, n));
    assert_ok(flapfe_model_damping_force(mo, 0.0, b, q, v, fd, n));
    double P = 0.0;
    for (size_t i = 0; i < n; ++i) P += v[i] * fd[i];
    assert_true(P >= 0.0); /* b int eps'.C eps' */
    D += 0.5 * dt * (P0 + P), P0 = P;
    out.drift = fmax(out.drift, fabs(test_mech_energy(mo, q, v, wk) + D - E0) / E0);
  }
  out.dissipated = D / E0;
  out.q_end = q;
  flapfe_integrator_free(it);
  free(f), free(v), free(wk), free(fd);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  return out;
}

/* b: 2 % of critical at the linear first mode (441 Hz), b = 2 zeta / w. Six
 * periods dissipate most of the energy; the balance closes to the
 * undamped run's drift (the trapezoidal rule is not energy-conserving for
 * the cubic force) plus the damper quadrature's O(dt^2). */
static void damped_energy_balance_closes(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  const double b = 2.0 * 0.02 / (2.0 * 3.14159265358979323846 * 441.0);
  balance free_ = damped_release(FLAPFE_GEOMETRY_VON_KARMAN, 1.0, 0.0, 6.0);
  balance damp = damped_release(FLAPFE_GEOMETRY_VON_KARMAN, 1.0, b, 6.0);
  printf("    undamped drift %.3e; damped: drift %.3e, dissipated %.3f of E0\n", free_.drift,
         damp.drift, damp.dissipated);
  assert_true(damp.dissipated > 0.3);
  assert_true(damp.drift < free_.drift + 1e-3);
  free(free_.q_end), free(damp.q_end);
}

/* At 1e-6 of the amplitude the membrane terms are ~1e-12 of the bending:
 * the damped von Karman run is the linear one. */
static void small_amplitude_damped_is_linear(void **state) {
  (void)state;
  const double b = 2.0 * 0.02 / (2.0 * 3.14159265358979323846 * 441.0);
  balance vk = damped_release(FLAPFE_GEOMETRY_VON_KARMAN, 1e-6, b, 2.0);
  balance lin = damped_release(FLAPFE_GEOMETRY_LINEAR, 1e-6, b, 2.0);
  double qm = 0.0, d = 0.0;
  for (size_t i = 0; lin.q_end && i < 6 * 25; ++i)
    qm = fmax(qm, fabs(lin.q_end[i])), d = fmax(d, fabs(vk.q_end[i] - lin.q_end[i]));
  printf("    small amplitude: |q_vk - q_lin| / |q| = %.2e\n", d / qm);
  assert_true(qm > 0.0);
  assert_true(d <= 1e-6 * qm);
  free(vk.q_end), free(lin.q_end);
}

typedef struct edge {
  const double *f;
} edge;

static int edge_fn(double t, const double *q, const double *v, size_t n, double *f, void *user) {
  (void)t, (void)q, (void)v;
  const edge *e = user;
  memcpy(f, e->f, n * sizeof *f);
  return 0;
}

/* A cantilever strip (L = 0.1, width 0.01, h = 5e-4, nu = 0), 8 x 1
 * elements, compressed by an end load P in its flat state (u = -P x / EA:
 * an equilibrium, unstable past P1 = pi^2 EI / 4 L^2). One step of 1 s from
 * rest (c0 M = 4 M: far below the tangent's negative part) stays at the
 * equilibrium; its effective matrix has as many negative pivots as Euler
 * loads below P. */
static void indefinite_step_counts_its_pivots(void **state) {
  (void)state;
  const double L = 0.1, B = 0.01, h = 5e-4, E = 70e9;
  const double EI = E * B * h * h * h / 12.0, P1 = 9.8696044010893586 * EI / (4.0 * L * L);
  const double ratios[3] = {0.5, 2.0, 12.0};
  const size_t expect[3] = {0, 1, 2};
  flapfe_mesh *mesh = test_plate(L, B, 8, 1, h, E, 0.0, 2700.0, 1);
  flapfe_model *mo = test_model_geometry(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo), nn = flapfe_mesh_node_count(mesh);
  double *f = calloc(n, 8), *q = calloc(n, 8), *q1 = calloc(n, 8);
  for (int r = 0; r < 3; ++r) {
    const double P = ratios[r] * P1, p[3] = {-P / B, 0.0, 0.0};
    assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, L, 1e-9, p, f, n));
    for (size_t k = 0; k < nn; ++k) {
      double xy[2];
      size_t iu;
      assert_ok(flapfe_mesh_node_xy(mesh, k, xy));
      assert_ok(flapfe_model_dof_index(mo, k, FLAPFE_DOF_U, &iu));
      q[iu] = -P * xy[0] / (E * h * B);
    }
    edge e = {f};
    flapfe_integrator *it = NULL;
    assert_ok(flapfe_integrator_create(mo, NULL, NULL, NULL, &it));
    assert_ok(flapfe_integrator_add_load(it, edge_fn, 0, &e, NULL));
    assert_ok(flapfe_integrator_set_state(it, 0.0, q, NULL));
    assert_ok(flapfe_integrator_step(it, 1.0));
    flapfe_step_stats s = FLAPFE_STEP_STATS_INIT;
    assert_ok(flapfe_integrator_step_stats(it, &s));
    printf("    P = %4.1f P1: %zu negative pivots, %zu indefinite steps\n", ratios[r],
           s.negative_pivots, s.indefinite_steps);
    assert_int_equal(s.negative_pivots, expect[r]);
    assert_int_equal(s.indefinite_steps, expect[r] ? 1 : 0);
    assert_int_equal(s.cut_backs, 0);
    assert_ok(flapfe_integrator_state(it, q1, NULL, NULL, n));
    double qm = 0.0, d = 0.0;
    for (size_t i = 0; i < n; ++i) qm = fmax(qm, fabs(q[i])), d = fmax(d, fabs(q1[i] - q[i]));
    assert_true(d <= 1e-9 * qm); /* the equilibrium kept */
    flapfe_integrator_free(it);
  }
  free(f), free(q), free(q1);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

/* The range flags per geometry (flapfe_deflection_measures, 0.8): the
 * clamped plate at w / h = 1.8 is beyond the linear plate's range (its
 * bulge) and within the von Karman plate's (slope ~0.03 rad); a rigidly
 * tilted strip at 0.12 rad is beyond the linear slope only, at 0.2 rad
 * beyond both. */
static void range_flags_per_geometry(void **state) {
  (void)state;
  flapfe_mesh *mesh = test_clamped_square(4);
  flapfe_model *vk = test_model_geometry(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  flapfe_model *lin = test_model_geometry(mesh, FLAPFE_GEOMETRY_LINEAR);
  const size_t n = flapfe_model_dof_count(vk);
  double *f = calloc(n, 8), *q = calloc(n, 8);
  const double pz[3] = {0.0, 0.0, 16000.0};
  assert_ok(flapfe_model_uniform_load(vk, pz, 0, f, n));
  assert_ok(flapfe_static_solve(vk, f, NULL, NULL, NULL, q, NULL));
  flapfe_deflection_measures a = FLAPFE_DEFLECTION_MEASURES_INIT, b = a;
  assert_ok(flapfe_model_deflection_measures(vk, q, &a));
  assert_ok(flapfe_model_deflection_measures(lin, q, &b));
  assert_true(a.panel_ratio > 1.7 && a.max_slope < FLAPFE_VONKARMAN_SLOPE);
  assert_int_equal(a.linear_range_exceeded, 1), assert_int_equal(a.model_range_exceeded, 0);
  assert_int_equal(b.linear_range_exceeded, 1), assert_int_equal(b.model_range_exceeded, 1);
  free(f), free(q);
  flapfe_model_free(vk), flapfe_model_free(lin), flapfe_mesh_free(mesh);
  mesh = test_plate(0.1, 0.01, 4, 1, 5e-4, 70e9, 0.0, 2700.0, 1);
  vk = test_model_geometry(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t m = flapfe_model_dof_count(vk), nn = flapfe_mesh_node_count(mesh);
  q = calloc(m, 8);
  const double tilt[2] = {0.12, 0.2};
  for (int k = 0; k < 2; ++k) {
    for (size_t i = 0; i < nn; ++i) {
      double xy[2];
      size_t iw, ix;
      assert_ok(flapfe_mesh_node_xy(mesh, i, xy));
      assert_ok(flapfe_model_dof_index(vk, i, FLAPFE_DOF_W, &iw));
      assert_ok(flapfe_model_dof_index(vk, i, FLAPFE_DOF_WX, &ix));
      q[iw] = tilt[k] * xy[0], q[ix] = tilt[k];
    }
    flapfe_deflection_measures c = FLAPFE_DEFLECTION_MEASURES_INIT;
    assert_ok(flapfe_model_deflection_measures(vk, q, &c));
    assert_near(c.max_slope, tilt[k], 1e-12);
    assert_int_equal(c.linear_range_exceeded, 1);
    assert_int_equal(c.model_range_exceeded, k == 1);
  }
  free(q);
  flapfe_model_free(vk), flapfe_mesh_free(mesh);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(damped_energy_balance_closes),
      cmocka_unit_test(small_amplitude_damped_is_linear),
      cmocka_unit_test(indefinite_step_counts_its_pivots),
      cmocka_unit_test(range_flags_per_geometry),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
