/*
 * The von Karman plate in the integrator (Newton in every step):
 *  - a pressure ramped slowly onto a damped clamped plate settles on the
 *    static solver's equilibrium (tests/test_static.c holds that one to
 *    CalculiX): the dynamic residual has the static one at rest;
 *  - free vibration at large amplitude without damping keeps its energy
 *    (kinetic + strain) within a measured bound over 100 periods, and its
 *    period (the plate hardens by 43 %) is CalculiX's;
 *  - refusals: the direct solve, a prestress stiffening, the reduced order.
 */
#include "test_util.h"




typedef struct ramp {
  const double *f;
  double T; /* smooth ramp 0 -> 1 over [0, T], then held */
} ramp;

static int ramp_load(double t, const double *q, const double *v, size_t n, double *f, void *user) {
  (void)q, (void)v;
  const ramp *r = user;
  const double s = t >= r->T ? 1.0 : 0.5 * (1.0 - cos(3.14159265358979323846 * t / r->T));
  for (size_t i = 0; i < n; ++i) f[i] = s * r->f[i];
  return 0;
}

/* 16 kPa (w / h = 1.8 at rest) ramped over 40 ms onto the plate (first
 * linear mode 441 Hz) with mass-proportional damping of 20 % at that mode,
 * held 30 ms more (30 of its e-folding times): the remaining transient is
 * ~1e-10 of the deflection, so the state equals the static solution within
 * the two solvers' tolerances (1e-9 relative residuals) and the time
 * discretisation's quasi-static error (0, at rest); 1e-6 allows for both. */
static void a_slow_ramp_settles_on_the_static_equilibrium(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  flapfe_mesh *mesh = test_clamped_square(8);
  flapfe_model *mo = test_model_geometry(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  double *f = calloc(n, 8), *qs = calloc(n, 8), *q = calloc(n, 8);
  const double pz[3] = {0.0, 0.0, 16000.0};
  assert_ok(flapfe_model_uniform_load(mo, pz, 0, f, n));
  assert_ok(flapfe_static_solve(mo, f, NULL, NULL, NULL, qs, NULL));
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  o.rayleigh_mass = 2.0 * 0.2 * 2.0 * 3.14159265358979323846 * 441.0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &o, &it));
  ramp r = {f, 0.04};
  assert_ok(flapfe_integrator_add_load(it, ramp_load, 0, &r, NULL));
  flapfe_step_stats s = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_advance(it, 0.07, 1e-4, &s));
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  /* the range of validity: the run's largest panel bulge is at least the
   * final state's (w / h = 1.8: beyond the linear range), reported by the
   * step statistics and the root loads alike */
  flapfe_deflection_measures dm = FLAPFE_DEFLECTION_MEASURES_INIT;
  assert_ok(flapfe_model_deflection_measures(mo, q, &dm));
  assert_true(dm.panel_ratio > 1.7 && dm.panel_ratio < 1.9);
  assert_true(s.max_panel_ratio >= dm.panel_ratio && s.max_panel_ratio < 1.2 * dm.panel_ratio);
  assert_int_equal(s.linear_range_exceeded, 1);
  flapfe_root_loads rl = FLAPFE_ROOT_LOADS_INIT;
  assert_ok(flapfe_integrator_root_loads(it, NULL, &rl));
  assert_near(rl.panel_ratio, dm.panel_ratio, 0.0);
  assert_near(rl.max_slope, dm.max_slope, 0.0);
  assert_int_equal(rl.linear_range_exceeded, 1);
  double qm = 0.0;
  for (size_t i = 0; i < n; ++i) qm = fmax(qm, fabs(qs[i]));
  for (size_t i = 0; i < n; ++i) assert_near(q[i], qs[i], 1e-6 * qm);
  flapfe_integrator_free(it);
  free(f), free(qs), free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}


/* Released from the static shape under 16 kPa (w / h = 1.8) at t = 0; the
 * centre's downward zero crossings over the first six linear periods. */
typedef struct free_run {
  double emax;    /* largest |E / E0 - 1| */
  double period;  /* mean interval of the downward crossings / linear period */
  int crossings;
} free_run;

static free_run free_vibration(size_t nx, int steps_per_period, double periods) {
  flapfe_mesh *mesh = test_clamped_square(nx);
  flapfe_model *mo = test_model_geometry(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  size_t ic;
  assert_ok(flapfe_model_dof_index(mo, test_node_at(mesh, 0.05, 0.05), FLAPFE_DOF_W, &ic));
  double *f = calloc(n, 8), *q = calloc(n, 8), *v = calloc(n, 8), *wk = calloc(n, 8);
  const double pz[3] = {0.0, 0.0, 16000.0};
  assert_ok(flapfe_model_uniform_load(mo, pz, 0, f, n));
  assert_ok(flapfe_static_solve(mo, f, NULL, NULL, NULL, q, NULL));
  const double E0 = test_mech_energy(mo, q, v, wk);
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, NULL, &it));
  assert_ok(flapfe_integrator_set_state(it, 0.0, q, NULL));
  const double T_lin = 1.0 / 441.0, dt = T_lin / steps_per_period;
  double prev = q[ic], t_first = -1.0, t_last = -1.0;
  free_run out = {0.0, 0.0, 0};
  const int nsteps = (int)(periods * steps_per_period + 0.5);
  for (int k = 1; k <= nsteps; ++k) {
    assert_ok(flapfe_integrator_step(it, dt));
    assert_ok(flapfe_integrator_state(it, q, v, NULL, n));
    out.emax = fmax(out.emax, fabs(test_mech_energy(mo, q, v, wk) / E0 - 1.0));
    if (prev > 0.0 && q[ic] <= 0.0) {
      const double tc = (k - 1 + prev / (prev - q[ic])) * dt;
      if (t_first < 0) t_first = tc;
      t_last = tc, ++out.crossings;
    }
    prev = q[ic];
  }
  out.period = (t_last - t_first) / (out.crossings - 1) / T_lin;
  flapfe_integrator_free(it);
  free(f), free(q), free(v), free(wk);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  return out;
}

/* Newmark's average acceleration conserves a linear system's energy
 * exactly; with the von Karman force it does not, and the energy wanders
 * (it exchanges with the in-plane field, whose modes this step does not
 * resolve) without a trend. Measured on 4 x 4 elements at 80 steps per
 * linear period over 100 periods: 1.46 % at most (2.1 % on 6 x 6, 5.6 % at
 * 40 steps); the bound is 2 %. */
static void large_free_vibration_keeps_its_energy(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  const free_run r = free_vibration(4, 80, 100.0);
  assert_true(r.emax < 0.02);
  assert_true(r.crossings > 120); /* it kept vibrating: 146 measured */
}

/* The period at this amplitude against CalculiX's (S8R 16 x 16, NLGEOM,
 * *DYNAMIC with its alpha = -0.05; scripts/reference/
 * clamped_plate_free_vibration_ccx.py 16 16000 6 100): 9 downward crossings
 * of the centre in six linear periods, mean interval 0.6986 of the linear
 * period 1/441 s (the plate hardens by 43 %). Ours on 8 x 8 at 200 steps a
 * period: 0.6985 (12 x 12: 0.6999). Tolerance 1 %: the reference's mesh
 * (0.3 % on the static deflection) and the two schemes' period errors. */
static void hardened_period_matches_calculix(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  const free_run r = free_vibration(8, 200, 6.0);
  assert_int_equal(r.crossings, 9);
  assert_rel_v("clamped plate, large-amplitude free vibration: period / linear period",
               "CalculiX S8R NLGEOM *DYNAMIC", r.period, 0.6986, 0.01);
}

/* A flapping cantilever in von Karman mode (stiffening from its own
 * in-plane field): the force summation, with the non-linear elastic force
 * in the deformation's part, equals the penalty reactions to the Newton
 * tolerance at every step (Newmark), while the tip deflects by ~8 % of the
 * span; without that part the moments miss by the membrane forces' lever
 * arm (a mutant that drops it fails here). */
static void root_loads_sum_to_the_reactions(void **state) {
  (void)state;
  flapfe_mesh *mesh = test_plate(0.1, 0.04, 8, 3, 3e-4, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model_geometry(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_NONE));
  flapfe_harmonic h = FLAPFE_HARMONIC_INIT;
  h.frequency = 15.0, h.theta_amp = 0.5, h.beta_amp = 0.2, h.beta_phase = 1.2;
  flapfe_kinematics *kin = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &kin));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, kin, NULL, NULL, &it));
  const size_t n = flapfe_model_dof_count(mo);
  size_t iw;
  assert_ok(flapfe_model_dof_index(mo, test_node_at(mesh, 0.1, 0.04), FLAPFE_DOF_W, &iw));
  double *q = calloc(n, 8), scale = 0.0, wmax = 0.0, gap = 0.0, mgap = 0.0;
  const int steps = test_sanitized() ? 40 : 400; /* one cycle (a tenth under sanitizers) */
  for (int s = 1; s <= steps; ++s) {
    assert_ok(flapfe_integrator_step(it, 1e-4));
    flapfe_root_loads R = FLAPFE_ROOT_LOADS_INIT;
    assert_ok(flapfe_integrator_root_loads(it, NULL, &R));
    assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
    wmax = fmax(wmax, fabs(q[iw]));
    for (int c = 0; c < 6; ++c) {
      scale = fmax(scale, fabs(R.total[c]));
      gap = fmax(gap, fabs(R.total[c] - R.summed[c]));
    }
    for (int c = 3; c < 6; ++c) mgap = fmax(mgap, fabs(R.total[c] - R.summed[c]));
  }
  if (!test_sanitized()) assert_true(wmax > 0.05 * 0.1); /* large: beyond the linear range */
  assert_true(gap <= 1e-8 * scale);
  (void)mgap;
  free(q);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(kin);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

/* A cantilever plate (0.1 x 0.03 m, 0.3 mm aluminium; first bending mode
 * 283 rad/s) spun up about its chordwise root axis y to 150 rad/s in
 * 0.1 s, a pressure ramped on over the same time to a deflection of ~1 %
 * of the thickness, damped (20 % at the first mode, mass-proportional) and
 * held to t = 0.4 s: the tip deflection of the spinning equilibrium
 * (K + K_G + K_ww) w = f. */
typedef struct small_spin {
  const double *f;
} small_spin;

static int small_pressure(double t, const double *q, const double *v, size_t n, double *f,
                          void *user) {
  (void)q, (void)v;
  const small_spin *p = user;
  const double s = t >= 0.1 ? 1.0 : 0.5 * (1.0 - cos(3.14159265358979323846 * t / 0.1));
  for (size_t i = 0; i < n; ++i) f[i] = s * p->f[i];
  return 0;
}

static double spinning_tip(flapfe_geometry g, flapfe_stiffening stiff) {
  flapfe_mesh *mesh = test_plate(0.1, 0.03, 10, 2, 3e-4, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model_geometry(mesh, g);
  assert_ok(flapfe_model_setup_rotation(mo, stiff));
  const double axis[3] = {0.0, 1.0, 0.0};
  flapfe_kinematics *kin = NULL;
  assert_ok(flapfe_kinematics_create_spin_up(axis, 150.0, 0.1, &kin));
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  o.rayleigh_mass = 2.0 * 0.2 * 283.0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, kin, NULL, &o, &it));
  const size_t n = flapfe_model_dof_count(mo);
  double *f = calloc(n, 8), *q = calloc(n, 8);
  const double pz[3] = {0.0, 0.0, 0.1}; /* Pa */
  assert_ok(flapfe_model_uniform_load(mo, pz, 0, f, n));
  small_spin sp = {f};
  assert_ok(flapfe_integrator_add_load(it, small_pressure, 0, &sp, NULL));
  assert_ok(flapfe_integrator_advance(it, 0.4, 5e-4, NULL));
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  size_t iw;
  assert_ok(flapfe_model_dof_index(mo, test_node_at(mesh, 0.1, 0.015), FLAPFE_DOF_W, &iw));
  const double w = q[iw];
  free(f), free(q);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(kin);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  return w;
}

/* At small amplitude the von Karman plate's own in-plane field gives the
 * linear plate's membrane-prestress stiffening (FLAPFE_STIFFENING_MEMBRANE,
 * the in-plane static solve under the body forces): the spinning
 * equilibrium's tip deflection agrees within 0.5 % (the bound;
 * measured 1e-5),
 * while the linear plate without stiffening is off by far more. */
static void small_amplitude_is_the_membrane_prestress(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  const double vk = spinning_tip(FLAPFE_GEOMETRY_VON_KARMAN, FLAPFE_STIFFENING_NONE);
  const double mem = spinning_tip(FLAPFE_GEOMETRY_LINEAR, FLAPFE_STIFFENING_MEMBRANE);
  const double none = spinning_tip(FLAPFE_GEOMETRY_LINEAR, FLAPFE_STIFFENING_NONE);
  assert_true(fabs(mem) < 0.05 * 3e-4 && fabs(mem) > 1e-7); /* small: w / h < 0.05 */
  assert_rel(vk, mem, 5e-3);
  assert_true(fabs(none / mem - 1.0) > 0.1);
}

/* What a von Karman model refuses in the integrators, with the reason. */
static void refusals(void **state) {
  (void)state;
  flapfe_mesh *mesh = test_clamped_square(4);
  flapfe_model *mo = test_model_geometry(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  flapfe_integrator *it = NULL;
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  o.linear_solve = FLAPFE_SOLVE_DIRECT;
  assert_fails(flapfe_integrator_create(mo, NULL, NULL, &o, &it), FLAPFE_EINVAL,
               "FLAPFE_SOLVE_DIRECT is for linear models");
  assert_null(it);
  assert_fails(flapfe_integrator_create_reduced(mo, NULL, NULL, NULL, NULL, &it), FLAPFE_EINVAL,
               "needs the full-order integrator");
  flapfe_harmonic h = FLAPFE_HARMONIC_INIT;
  h.frequency = 10.0, h.theta_amp = 0.5;
  flapfe_kinematics *kin = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &kin));
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  assert_fails(flapfe_integrator_create(mo, kin, NULL, NULL, &it), FLAPFE_EINVAL,
               "FLAPFE_STIFFENING_NONE");
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_NONE));
  assert_ok(flapfe_integrator_create(mo, kin, NULL, NULL, &it));
  flapfe_integrator_free(it);
  flapfe_kinematics_free(kin);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(a_slow_ramp_settles_on_the_static_equilibrium),
      cmocka_unit_test(large_free_vibration_keeps_its_energy),
      cmocka_unit_test(hardened_period_matches_calculix),
      cmocka_unit_test(root_loads_sum_to_the_reactions),
      cmocka_unit_test(small_amplitude_is_the_membrane_prestress),
      cmocka_unit_test(refusals),
  };
  return cmocka_run_group_tests_name("vk_dynamics", tests, NULL, NULL);
}
