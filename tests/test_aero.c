/*
 * Aerodynamic models (doc/theory.md, section 10) against closed forms:
 *  - the coefficient fits at published values (Dickinson et al. 1999 at 45
 *    degrees: C_L = 1.8046, C_D = 1.7037; Wang et al. 2004);
 *  - the paper's model: a rigid plate pitched by beta in a free stream U
 *    carries pi rho U^2 S sin(beta) (the paper's pi rho U^2 S beta to 1e-6 at
 *    beta = 1e-3); its aerodynamic damping makes the first bending mode of
 *    the Table 1 plate decay at zeta = pi rho U / (2 rho_s h omega);
 *  - the blade-element model: a rigid rectangular wing revolving about its
 *    flap axis at a fixed pitch carries 1/2 rho C_N Omega^2 c L^3/3 at
 *    alpha = 90 deg - beta, with root moment 1/2 rho C_N Omega^2 c L^4/4;
 *    a heaving rigid plate feels Sedov's added mass (pi/4) rho c^2 per span;
 *  - a coupled flapping run: reactions equal the force summation (with the
 *    aerodynamic part), which is non-zero, and the load iteration runs.
 */
#include "test_util.h"

static const double PI = 3.14159265358979323846;

static void coefficient_fits(void **state) {
  (void)state;
  double cl, cd;
  assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_DICKINSON, PI / 4, &cl, &cd));
  /* published to four decimals */
  assert_near(cl, 1.8046, 5e-5);
  assert_near(cd, 1.7037, 5e-5);
  assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_WANG, PI / 4, &cl, &cd));
  assert_near(cl, 1.2, 1e-15);
  assert_near(cd, 1.4, 1e-15);
  assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_WANG, 0.0, &cl, &cd));
  assert_near(cl, 0.0, 1e-15);
  assert_near(cd, 0.4, 1e-15);
  assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_WANG, PI / 2, &cl, &cd));
  assert_near(cl, 0.0, 1e-15);
  assert_near(cd, 2.4, 1e-15);
  /* Dickinson at 90 deg: C_D = 1.92 - 1.55 cos(173.78 deg) = 3.4609 */
  assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_DICKINSON, PI / 2, &cl, &cd));
  assert_near(cd, 1.92 - 1.55 * cos((2.04 * 90 - 9.82) * PI / 180), 1e-14);
  assert_true(cd > 3.46 && cd < 3.462);
  assert_fails(flapfe_aero_fit_coefficients(FLAPFE_FIT_HOST, 0.1, &cl, &cd), FLAPFE_EINVAL,
               "fit");
}

/* Nodal-load resultants by the rigid modes: F_z, M_x (w = y), M_y (w = -x). */
static void plate_resultants(const flapfe_model *mo, const double *f, double r[3]) {
  const flapfe_mesh *me = flapfe_model_mesh(mo);
  r[0] = r[1] = r[2] = 0.0;
  for (size_t k = 0; k < flapfe_mesh_node_count(me); ++k) {
    double xy[2];
    size_t i;
    flapfe_mesh_node_xy(me, k, xy);
    flapfe_model_dof_index(mo, k, FLAPFE_DOF_W, &i);
    r[0] += f[i];
    r[1] += xy[1] * f[i] + f[i + 2];
    r[2] -= xy[0] * f[i] + f[i + 1];
  }
}

typedef struct pitch_only {
  double beta;
} pitch_only;

static int const_pitch(double t, flapfe_flap_pitch *o, void *user) {
  (void)t;
  memset(o, 0, sizeof *o);
  o->beta = ((pitch_only *)user)->beta;
  return 0;
}

typedef struct revolve {
  double omega, beta;
} revolve;

static int revolving(double t, flapfe_flap_pitch *o, void *user) {
  const revolve *r = user;
  memset(o, 0, sizeof *o);
  o->theta = r->omega * t, o->theta_dot = r->omega;
  o->beta = r->beta;
  return 0;
}

static void quasi_steady_lift_of_pitched_plate(void **state) {
  (void)state;
  const double L = 0.2, c = 0.05, U = 10.0, rho = 1.225, beta = 1e-3;
  flapfe_mesh *me = test_plate(L, c, 8, 4, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_aero *ae = NULL;
  const double zero[3] = {0, 0, 0}, uinf[3] = {0, U, 0};
  assert_fails(flapfe_aero_create_quasi_steady(mo, rho, zero, &ae), FLAPFE_EINVAL,
               "blade-element");
  assert_null(ae);
  assert_ok(flapfe_aero_create_quasi_steady(mo, rho, uinf, &ae));
  pitch_only p = {beta};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_flap_pitch(const_pitch, &p, NULL, &k));
  flapfe_rigid_state s;
  assert_ok(flapfe_kinematics_eval(k, 0.0, &s));
  double *f = malloc(n * sizeof *f), r[3];
  flapfe_aero_loads al;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, f, n, NULL, &al));
  plate_resultants(mo, f, r);
  /* the air (along +Y) seen from a plate pitched nose-down by beta comes from
   * above: U_B,z = -U sin(beta), so the load is -pi rho U^2 S sin(beta);
   * the w functions integrate the pressure exactly (partition of unity) */
  const double S = L * c, exact = -PI * rho * U * U * S * sin(beta);
  assert_near(r[0], exact, 1e-12 * fabs(exact));
  assert_near(al.force[2], exact, 1e-12 * fabs(exact));
  assert_rel(-r[0], PI * rho * U * U * S * beta, 1e-6); /* the paper's small-angle form */
  /* uniform pressure: centre of pressure at the plate centre */
  assert_near(r[2], -exact * L / 2, 1e-12 * fabs(exact));
  free(f);
  flapfe_kinematics_free(k);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* zeta of the first mode from the decay of its modal amplitude: for a damped
 * oscillator eta^2 + ((eta' + zeta w eta)/w_d)^2 = A^2 e^{-2 zeta w t}. */
static void quasi_steady_damping_of_bending_mode(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(1.0, 0.5, 16, 8, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_modal *md = test_modes(mo, 1, FLAPFE_EIG_LAPACK_BAND);
  double f1, *phi = malloc(n * sizeof *phi), *q = malloc(n * sizeof *q), *v = malloc(n * sizeof *v);
  double *mphi = malloc(n * sizeof *mphi);
  assert_ok(flapfe_modal_frequency(md, 0, &f1));
  assert_ok(flapfe_modal_shape(md, 0, phi, n));
  assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, phi, mphi));
  const double w = 2 * PI * f1, rho = 1.225, U = 2.0, rhos_h = 3000 * 0.0025;
  const double zeta = PI * rho * U / (2.0 * rhos_h * w);
  const double uinf[3] = {0, U, 0};
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_quasi_steady(mo, rho, uinf, &ae));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, ae, NULL, &it));
  assert_ok(flapfe_integrator_set_state(it, 0.0, phi, NULL));
  const double T = 1.0 / f1, dt = T / 200.0, wd = w * sqrt(1 - zeta * zeta);
  double A0 = 0.0, A1 = 0.0;
  for (int s = 0; s <= 1000; ++s) {
    if (s) assert_ok(flapfe_integrator_step(it, dt));
    if (s == 0 || s == 1000) {
      assert_ok(flapfe_integrator_state(it, q, v, NULL, n));
      double eta = 0, etad = 0;
      for (size_t i = 0; i < n; ++i) eta += mphi[i] * q[i], etad += mphi[i] * v[i];
      const double A = sqrt(eta * eta + pow((etad + zeta * w * eta) / wd, 2));
      if (s == 0) A0 = A;
      else A1 = A;
    }
  }
  const double measured = log(A0 / A1) / (w * 5 * T);
  /* Budget: the mode is pure bending (u = v = 0) and C_a is pi rho U / (rho_s h)
   * times the w-block of M, so C_a is diagonal in the modes; what remains is
   * the K_a coupling through the mode's slight chordwise curvature and
   * Newmark's amplitude error O((w dt)^2) = 1e-3 at 200 steps a period. */
  assert_rel(measured, zeta, 5e-3);
  flapfe_integrator_free(it);
  flapfe_aero_free(ae);
  flapfe_modal_free(md);
  free(phi), free(q), free(v), free(mphi);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

static void blade_element_revolving_wing(void **state) {
  (void)state;
  const double L = 0.1, c = 0.03, rho = 1.225, Om = 60.0, beta = PI / 6;
  flapfe_mesh *me = test_plate(L, c, 10, 4, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_blade_element_options o;
  flapfe_blade_element_options_init(&o, sizeof o);
  o.terms = FLAPFE_AERO_TRANSLATIONAL;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
  assert_int_equal(flapfe_aero_strip_count(ae), 10);
  revolve rv = {Om, beta};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_flap_pitch(revolving, &rv, NULL, &k));
  double *f = malloc(n * sizeof *f), r[3], strips[40];
  for (int step = 0; step < 3; ++step) {
    flapfe_rigid_state s;
    assert_ok(flapfe_kinematics_eval(k, 0.01 * step, &s));
    flapfe_aero_loads al;
    assert_ok(flapfe_aero_evaluate(ae, 0.01 * step, &s, NULL, NULL, NULL, f, n, strips, &al));
    plate_resultants(mo, f, r);
    /* air at (x, 0, 0): (0, Omega x sin beta, Omega x cos beta): alpha = 90 deg
     * - beta on every strip; two Gauss points per strip make the integrals of
     * x^2 and x^3 exact, so only round-off remains */
    double cl, cd;
    assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_DICKINSON, PI / 2 - beta, &cl, &cd));
    const double cn = cl * cos(PI / 2 - beta) + cd * sin(PI / 2 - beta);
    const double F = 0.5 * rho * cn * Om * Om * c * L * L * L / 3;
    const double My = -0.5 * rho * cn * Om * Om * c * L * L * L * L / 4;
    assert_near(r[0], F, 1e-12 * F);
    assert_near(r[2], My, 1e-12 * fabs(My));
    for (size_t j = 0; j < 10; ++j) assert_near(strips[4 * j + 1], PI / 2 - beta, 1e-12);
    assert_true(al.power < 0.0); /* the wing works on the air */
  }
  free(f);
  flapfe_kinematics_free(k);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* Rotational force of a revolving wing pitching nose-down at beta' about its
 * leading edge (y_a = 0, x0_hat = 0): the three-quarter chord rises, the air
 * there moves down relative to the plate, so F_r = -pi 0.75 rho |U| beta' c^2
 * per span with |U| = Omega x: in total -0.75 pi rho beta' c^2 Omega L^2 / 2. */
static void blade_element_rotational_force(void **state) {
  (void)state;
  const double L = 0.1, c = 0.03, rho = 1.225, Om = 60.0, bd = 25.0;
  flapfe_mesh *me = test_plate(L, c, 10, 4, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  o.terms = FLAPFE_AERO_ROTATIONAL;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0;
  s.omega[0] = bd, s.omega[1] = Om; /* beta = 0: flap about y, pitch rate about x */
  double *f = malloc(n * sizeof *f), r[3];
  flapfe_aero_loads al;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, f, n, NULL, &al));
  plate_resultants(mo, f, r);
  const double F = -0.75 * PI * rho * bd * c * c * Om * L * L / 2;
  assert_near(r[0], F, 1e-12 * fabs(F));
  assert_near(al.term_force[1][2], F, 1e-12 * fabs(F));
  /* at mid-chord: moment about x is F c / 2 */
  assert_near(r[1], F * c / 2, 1e-12 * fabs(F) * c);
  free(f);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

static void blade_element_added_mass_of_heaving_plate(void **state) {
  (void)state;
  const double L = 0.1, c = 0.03, rho = 1.225, acc = 7.0;
  flapfe_mesh *me = test_plate(L, c, 10, 4, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  o.terms = FLAPFE_AERO_ADDED_MASS;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0;
  s.a0[2] = acc;
  double *f = malloc(n * sizeof *f), r[3];
  flapfe_aero_loads al;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, f, n, NULL, &al));
  plate_resultants(mo, f, r);
  /* Sedov: (pi/4) rho c^2 per span against the acceleration, at mid-chord */
  const double F = -PI / 4 * rho * c * c * L * acc;
  assert_near(r[0], F, 1e-12 * fabs(F));
  assert_near(r[1], F * c / 2, 1e-12 * fabs(F) * c);
  assert_near(al.term_force[2][2], F, 1e-12 * fabs(F));
  /* pitch acceleration about the leading edge (x axis): a_z = omega_dot_x y;
   * moment about x -omega_dot_x L (m_pp + (c/2)^2 m_hh), Sedov's m_pp = pi
   * rho b^4 / 8 about mid-chord moved to the edge by the parallel axes */
  s.a0[2] = 0.0, s.omega_dot[0] = 40.0;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, f, n, NULL, &al));
  plate_resultants(mo, f, r);
  const double b = c / 2, mhh = PI * rho * b * b, mpp = PI * rho * b * b * b * b / 8;
  const double Mx = -40.0 * L * (mpp + b * b * mhh);
  assert_near(r[1], Mx, 1e-12 * fabs(Mx));
  assert_near(r[0], -40.0 * L * mhh * b, 1e-12 * fabs(Mx) / c);
  free(f);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

static void blade_element_coupled_run(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(0.1, 0.04, 10, 4, 0.5e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  const flapfe_harmonic h = {10.0, 0.7, 0.0, 0.0, 0.7, PI / 2, 0.0};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &k));
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, NULL, &ae));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, ae, NULL, &it));
  double peak_aero = 0.0, peak = 0.0;
  size_t iters = 0;
  for (int s = 0; s < 500; ++s) {
    assert_ok(flapfe_integrator_step(it, 1e-4));
    flapfe_root_loads rl;
    assert_ok(flapfe_integrator_root_loads(it, NULL, &rl));
    for (int j = 0; j < 6; ++j) peak = fmax(peak, fabs(rl.total[j]));
    /* reactions = summation, the aerodynamic part included; the budget is
     * the linear and load iterations' 1e-10 relative */
    for (int j = 0; j < 6; ++j) assert_near(rl.summed[j], rl.total[j], 1e-7 * peak);
    peak_aero = fmax(peak_aero, fabs(rl.aero[2]));
  }
  assert_ok(flapfe_integrator_last_load_iterations(it, &iters));
  assert_true(iters >= 1 && iters < 50);
  assert_true(peak_aero > 1e-3); /* a 0.1 m wing at 10 Hz, 40 deg: tens of mN */
  flapfe_integrator_free(it);
  flapfe_aero_free(ae);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(coefficient_fits),
      cmocka_unit_test(quasi_steady_lift_of_pitched_plate),
      cmocka_unit_test(quasi_steady_damping_of_bending_mode),
      cmocka_unit_test(blade_element_revolving_wing),
      cmocka_unit_test(blade_element_rotational_force),
      cmocka_unit_test(blade_element_added_mass_of_heaving_plate),
      cmocka_unit_test(blade_element_coupled_run),
  };
  return cmocka_run_group_tests_name("aero", tests, NULL, NULL);
}
