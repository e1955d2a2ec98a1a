/*
 * Aerodynamic models (doc/theory.md, section 10) against closed forms:
 *  - the coefficient fits at published values (Dickinson et al. 1999 at 45
 *    degrees: C_L = 1.8046, C_D = 1.7037; Wang et al. 2004), and Dickinson's
 *    as the series the strip loop evaluates against its trigonometric form;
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
  /* Dickinson's fit is evaluated on [0, 90 deg] as its Taylor series about
   * 45 deg (coefficients.c): against the trigonometric form at 20001 angles
   * there and as many on each side (the form itself), within 4e-15 (measured
   * 2.5e-15: the series' rounding; the first term left out is below 2e-18,
   * one term short of the table 1e-16 to 1e-12) */
  double worst = 0.0;
  for (int k = -20000; k <= 60000; ++k) { /* -90 to 270 deg: the series inside, the form out */
    const double a = 0.5 * PI * k / 20000.0, d = a * 180.0 / PI;
    assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_DICKINSON, a, &cl, &cd));
    worst = fmax(worst, fabs(cl - (0.225 + 1.58 * sin((2.13 * d - 7.20) * PI / 180))));
    worst = fmax(worst, fabs(cd - (1.92 - 1.55 * cos((2.04 * d - 9.82) * PI / 180))));
  }
  printf("    Dickinson's fit as a series: worst %.2e against sin and cos\n", worst);
  assert_true(worst <= 4e-15);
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
  flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, f, n, NULL, &al));
  test_plate_resultants(mo, f, r);
  /* the air (along +Y) seen from a plate pitched nose-down by beta comes from
   * above: U_B,z = -U sin(beta), so the load is -pi rho U^2 S sin(beta);
   * the w functions integrate the pressure exactly (partition of unity) */
  const double S = L * c, exact = -PI * rho * U * U * S * sin(beta);
  assert_near(r[0], exact, 1e-12 * fabs(exact));
  assert_near(al.force[2], exact, 1e-12 * fabs(exact));
  assert_rel(-r[0], PI * rho * U * U * S * beta, 1e-6); /* the paper's small-angle form */
  /* uniform pressure: centre of pressure at the plate centre */
  assert_near(r[2], -exact * L / 2, 1e-12 * fabs(exact));
  /* the same pitch as a deformation instead (w = beta y, w_y = beta, the wing
   * at rest): the aerodynamic stiffness K_a must give the linearised lift
   * -pi rho U^2 S beta, through the slope term U_y w,y of V_n */
  double *q = calloc(n, sizeof *q);
  test_linear_w(mo, 0.0, 0.0, beta, q);
  assert_ok(flapfe_aero_evaluate(ae, 0.0, NULL, q, NULL, NULL, f, n, NULL, &al));
  test_plate_resultants(mo, f, r);
  assert_near(r[0], -PI * rho * U * U * S * beta, 1e-12 * fabs(exact));
  free(q);
  /* flapping down at Omega about y (R = I): the plate at x moves at -Omega x
   * along z, the air meets it from below at +Omega x, so the load is
   * pi rho U Omega int x dA = pi rho U Omega S L/2 (the paper's U x theta'
   * term); a pitch rate about x adds -pi rho U omega_x int y dA */
  flapfe_rigid_state sf;
  memset(&sf, 0, sizeof sf);
  sf.R[0] = sf.R[4] = sf.R[8] = 1.0;
  sf.omega[1] = 3.0, sf.omega[0] = 2.0;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &sf, NULL, NULL, NULL, f, n, NULL, &al));
  test_plate_resultants(mo, f, r);
  const double flap = PI * rho * U * (3.0 * S * L / 2 - 2.0 * S * c / 2);
  assert_near(r[0], flap, 1e-12 * fabs(flap));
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
  double f1, *phi = malloc(n * sizeof *phi);
  double *mphi = malloc(n * sizeof *mphi);
  assert_ok(flapfe_modal_frequency(md, 0, &f1));
  assert_ok(flapfe_modal_shape(md, 0, phi, n));
  assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, phi, mphi));
  const double w = 2 * PI * f1, rho = 1.225, U = 2.0, rhos_h = 3000 * 0.0025;
  const double zeta = PI * rho * U / (2.0 * rhos_h * w);
  const double uinf[3] = {0, U, 0};
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_quasi_steady(mo, rho, uinf, &ae));
  /* starts from a mass-normalised mode (metres on this plate): a scale-free
   * linear test, so no bound on the displacement */
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  o.divergence_ratio = 0.0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, ae, &o, &it));
  assert_ok(flapfe_integrator_set_state(it, 0.0, phi, NULL));
  const double T = 1.0 / f1, dt = T / 200.0;
  double A0 = 0.0, A1 = 0.0;
  double gap = 0.0, scale = 0.0;
  for (int s = 0; s <= 1000; ++s) {
    if (s) assert_ok(flapfe_integrator_step(it, dt));
    /* reactions = summation, the aerodynamic part with its damping and
     * stiffness terms (f_a - C_a v - K_a q) included */
    flapfe_root_loads rl = FLAPFE_ROOT_LOADS_INIT;
    assert_ok(flapfe_integrator_root_loads(it, NULL, &rl));
    scale = fmax(scale, fabs(rl.total[2]));
    gap = fmax(gap, fabs(rl.summed[2] - rl.total[2]));
    if (s) assert_true(fabs(rl.aero[2]) > 0.0);
    if (s == 0) A0 = test_mode_envelope(it, mphi, n, w, zeta);
    if (s == 1000) A1 = test_mode_envelope(it, mphi, n, w, zeta);
  }
  assert_true(gap < 1e-8 * scale);
  const double measured = log(A0 / A1) / (w * 5 * T);
  /* Budget: the mode is pure bending (u = v = 0) and C_a is pi rho U / (rho_s h)
   * times the w-block of M, so C_a is diagonal in the modes; what remains is
   * the K_a coupling through the mode's slight chordwise curvature and
   * Newmark's amplitude error O((w dt)^2) = 1e-3 at 200 steps a period. */
  assert_rel_v("quasi-steady air: damping ratio of the first bending mode",
               "closed form pi rho U / (2 rho_s h omega) (thin-aerofoil damping)", measured, zeta,
               5e-3);
  flapfe_integrator_free(it);
  flapfe_aero_free(ae);
  flapfe_modal_free(md);
  free(phi), free(mphi);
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
    flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
    assert_ok(flapfe_aero_evaluate(ae, 0.01 * step, &s, NULL, NULL, NULL, f, n, strips, &al));
    test_plate_resultants(mo, f, r);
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
    /* at the centre of pressure d_cp c behind the leading edge y = 0,
     * d_cp = 0.82 alpha / pi + 0.05 (Dickson et al. 2006): moment about x */
    const double dcp = 0.82 * (PI / 2 - beta) / PI + 0.05;
    assert_near(r[1], F * dcp * c, 1e-12 * F * c);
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
/* The rotational force -pi rho |U| c omega_a (y_3/4 - y_a) of a plate
 * revolving at Om about its flap axis, pitched by beta and pitching at bd
 * (pitch axis on the leading edge y = 0): |U| = Om x, so the force is
 * -pi rho c Om bd (y_3/4 - y_a) L^2 / 2, y_3/4 the three-quarter chord of the
 * flow: 3c/4 when the air meets the leading edge first (beta > 0), c/4 when
 * it meets the trailing edge first (beta < 0); exactly 90 degrees (no
 * chordwise flow, no edge met first) takes mid-chord. It acts at
 * rotational_cop behind the flow's leading edge: mid-chord by default. */
static void blade_element_rotational_force(void **state) {
  (void)state;
  const double L = 0.1, c = 0.03, rho = 1.225, Om = 60.0, bd = 25.0;
  flapfe_mesh *me = test_plate(L, c, 10, 4, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  double *f = malloc(n * sizeof *f), r[3];
  const double beta[3] = {0.35, -0.35, 0.0}, y34[3] = {0.75 * c, 0.25 * c, 0.5 * c};
  for (int cop = 0; cop < 2; ++cop)
    for (int k = 0; k < 3; ++k) {
      flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
      o.terms = FLAPFE_AERO_ROTATIONAL;
      if (cop) o.rotational_cop = 0.25;
      flapfe_aero *ae = NULL;
      assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
      flapfe_rigid_state s;
      memset(&s, 0, sizeof s);
      const double cb = cos(beta[k]), sb = sin(beta[k]);
      const double R[9] = {1, 0, 0, 0, cb, sb, 0, -sb, cb}; /* R_X(beta), column-major */
      memcpy(s.R, R, sizeof R);
      s.omega[0] = bd, s.omega[1] = Om * cb, s.omega[2] = -Om * sb;
      flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
      assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, f, n, NULL, &al));
      test_plate_resultants(mo, f, r);
      const double F = -PI * rho * bd * c * Om * y34[k] * L * L / 2;
      assert_near(r[0], F, 1e-12 * fabs(F));
      assert_near(al.term_force[1][2], F, 1e-12 * fabs(F));
      /* moment about x: F times the point of action, mid-chord, or the
       * quarter chord behind the flow's leading edge (c/4 or 3c/4) */
      const double yr = !cop || k == 2 ? 0.5 * c : k == 0 ? 0.25 * c : 0.75 * c;
      assert_near(r[1], F * yr, 1e-12 * fabs(F) * c);
      /* along the span the force grows as |U| = Om x: its centre at 2L/3
       * (two Gauss points per strip are exact for it), M_y = -F 2L/3 */
      assert_near(r[2], -F * 2 * L / 3, 1e-12 * fabs(F) * L);
      assert_near(al.moment[1], -F * 2 * L / 3, 1e-12 * fabs(F) * L);
      flapfe_aero_free(ae);
    }
  /* the section's twist rate counts as pitch rate: omega_a = omega_x + phi'.
   * The body revolving without pitching, the plate twisting at bd about the
   * pitch axis y_a = c/2 (w' = bd (y - c/2): no heave rate there), the air
   * from the leading edge: F = -pi rho c bd (3c/4 - c/2) Om L^2 / 2 */
  {
    flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
    o.terms = FLAPFE_AERO_ROTATIONAL, o.pitch_axis = c / 2;
    flapfe_aero *ae = NULL;
    assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
    const double cb = cos(0.35), sb = sin(0.35);
    flapfe_rigid_state s;
    memset(&s, 0, sizeof s);
    const double R[9] = {1, 0, 0, 0, cb, sb, 0, -sb, cb};
    memcpy(s.R, R, sizeof R);
    s.omega[1] = Om * cb, s.omega[2] = -Om * sb;
    double *v = malloc(n * sizeof *v);
    test_linear_w(mo, -bd * c / 2, 0.0, bd, v);
    flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
    assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, v, NULL, f, n, NULL, &al));
    test_plate_resultants(mo, f, r);
    const double F = -PI * rho * bd * c * Om * (0.25 * c) * L * L / 2;
    assert_near(r[0], F, 1e-12 * fabs(F));
    free(v);
    flapfe_aero_free(ae);
  }
  free(f);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* A stepped, tapered wing: chord c_i on column i, so int c r^2 dr and
 * int c r^3 dr are sums over the columns of c_i times exact integrals. */
static void blade_element_tapered_revolving_wing(void **state) {
  (void)state;
  enum { NX = 8, NY = 4 };
  const double L = 0.1, cmax = 0.04, rho = 1.225, Om = 50.0, beta = PI / 5;
  double x[NX + 1], y[NY + 1];
  for (int i = 0; i <= NX; ++i) x[i] = L * i / NX;
  for (int j = 0; j <= NY; ++j) y[j] = cmax * j / NY;
  unsigned char mask[NX * NY];
  int rows[NX];
  for (int i = 0; i < NX; ++i) {
    rows[i] = NY - i / 3; /* 4, 4, 4, 3, 3, 3, 2, 2 cells of chord */
    for (int j = 0; j < NY; ++j) mask[i + NX * j] = j < rows[i];
  }
  flapfe_material *mat = NULL;
  flapfe_mesh *me = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 2700, &mat));
  assert_ok(flapfe_mesh_create_grid(x, NX + 1, y, NY + 1, mask, sizeof mask, &me));
  assert_ok(flapfe_mesh_set_section(me, FLAPFE_ALL_ELEMENTS, mat, 1e-3, 0.0));
  assert_ok(flapfe_mesh_clamp_line(me, FLAPFE_AXIS_X, 0.0, 1e-12, NULL));
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  o.terms = FLAPFE_AERO_TRANSLATIONAL, o.fit = FLAPFE_FIT_WANG;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
  assert_int_equal(flapfe_aero_strip_count(ae), NX);
  revolve rv = {Om, beta};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_flap_pitch(revolving, &rv, NULL, &k));
  flapfe_rigid_state s;
  assert_ok(flapfe_kinematics_eval(k, 0.0, &s));
  double *f = malloc(n * sizeof *f), r[3];
  flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, f, n, NULL, &al));
  test_plate_resultants(mo, f, r);
  const double a = PI / 2 - beta, cn = 1.2 * sin(2 * a) * cos(a) + (1.4 - cos(2 * a)) * sin(a);
  double I2 = 0.0, I3 = 0.0;
  for (int i = 0; i < NX; ++i) {
    const double c = cmax * rows[i] / NY;
    I2 += c * (pow(x[i + 1], 3) - pow(x[i], 3)) / 3;
    I3 += c * (pow(x[i + 1], 4) - pow(x[i], 4)) / 4;
  }
  assert_near(r[0], 0.5 * rho * cn * Om * Om * I2, 1e-12 * r[0]);
  assert_near(r[2], -0.5 * rho * cn * Om * Om * I3, 1e-12 * r[0] * L);
  free(f);
  flapfe_kinematics_free(k);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
  flapfe_material_free(mat);
}

/* Harmonic flap at a fixed pitch, every 1/40 of a cycle: the translational
 * load is 1/2 rho C_N(90 deg - beta) theta'^2 c L^3 / 3 with theta' of that
 * instant, and vanishes at stroke reversal. The reported power equals the
 * nodal load times the rigid velocity field (w = omega_x y - omega_y x,
 * w_x = -omega_y, w_y = omega_x), an independent path through the strip
 * load distribution: the work over a cycle equals the integral of the power. */
static void blade_element_harmonic_flap(void **state) {
  (void)state;
  const double L = 0.1, c = 0.03, rho = 1.225, f0 = 20.0, beta = 0.4;
  flapfe_mesh *me = test_plate(L, c, 10, 4, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  o.terms = FLAPFE_AERO_TRANSLATIONAL | FLAPFE_AERO_ROTATIONAL;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), f0, 0.8, 0.0, 0.0, 0.0, 0.0, beta};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &k));
  double *f = malloc(n * sizeof *f), r[3], cl, cd;
  const double a = PI / 2 - beta;
  assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_DICKINSON, a, &cl, &cd));
  const double cn = cl * cos(a) + cd * sin(a);
  const flapfe_mesh *mm = flapfe_model_mesh(mo);
  for (int step = 0; step < 40; ++step) {
    const double t = step / (40.0 * f0);
    flapfe_rigid_state s;
    flapfe_flap_pitch fp;
    assert_ok(flapfe_kinematics_eval(k, t, &s));
    assert_ok(flapfe_kinematics_angles(k, t, &fp));
    flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
    assert_ok(flapfe_aero_evaluate(ae, t, &s, NULL, NULL, NULL, f, n, NULL, &al));
    test_plate_resultants(mo, f, r);
    const double F = 0.5 * rho * cn * fp.theta_dot * fp.theta_dot * c * L * L * L / 3;
    const double sgn = fp.theta_dot >= 0 ? 1.0 : -1.0;
    assert_near(r[0], sgn * F, 1e-12 * (0.5 * rho * cn * 1e4 * c * L * L * L));
    double p = 0.0;
    for (size_t kk = 0; kk < flapfe_mesh_node_count(mm); ++kk) {
      double xy[2];
      size_t i;
      flapfe_mesh_node_xy(mm, kk, xy);
      flapfe_model_dof_index(mo, kk, FLAPFE_DOF_W, &i);
      p += f[i] * (s.omega[0] * xy[1] - s.omega[1] * xy[0]) - f[i + 1] * s.omega[1] +
           f[i + 2] * s.omega[0];
    }
    assert_near(al.power, p, 1e-12 * (fabs(p) + 1e-3));
  }
  free(f);
  flapfe_kinematics_free(k);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* Hover: stroke phi = (Phi/2) sin(2 pi f t) about the vertical axis, the wing
 * turned over at reversal so that alpha stays fixed (pitch gamma = alpha
 * sign(phi')). The lift (inertial vertical force, normal and chordwise parts
 * together) is 1/2 rho C_L(alpha) phi'^2 c r^2 per span at every instant, so
 * over a uniformly sampled cycle its mean is 1/2 rho C_L <phi'^2> c L^3 / 3,
 * <phi'^2> = (pi f Phi)^2 / 2. */
static void blade_element_hover_mean_lift(void **state) {
  (void)state;
  const double L = 0.05, c = 0.02, rho = 1.225, f0 = 25.0, Phi = 2.0, alpha = 0.6;
  flapfe_mesh *me = test_plate(L, c, 10, 4, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  o.terms = FLAPFE_AERO_TRANSLATIONAL;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
  double cl, cd, mean = 0.0;
  assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_DICKINSON, alpha, &cl, &cd));
  const int N = 64;
  for (int k = 0; k < N; ++k) {
    const double t = (k + 0.25) / (N * f0), w = 2 * PI * f0;
    const double ph = 0.5 * Phi * sin(w * t), phd = 0.5 * Phi * w * cos(w * t);
    const double g = phd >= 0 ? alpha : -alpha;
    /* R = R_Z(phi) R_X(g): stroke about inertial Z, pitch about the span */
    const double cz = cos(ph), sz = sin(ph), cx = cos(g), sx = sin(g);
    flapfe_rigid_state s;
    memset(&s, 0, sizeof s);
    const double R[9] = {cz, sz, 0, -sz * cx, cz * cx, sx, sz * sx, -cz * sx, cx};
    memcpy(s.R, R, sizeof R);
    s.omega[1] = phd * sx, s.omega[2] = phd * cx; /* R_X^T (0, 0, phi') */
    flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
    assert_ok(flapfe_aero_evaluate(ae, t, &s, NULL, NULL, NULL, NULL, 0, NULL, &al));
    const double lift = 0.5 * rho * cl * phd * phd * c * L * L * L / 3;
    assert_near(al.force_inertial[2], lift, 1e-12 * 0.5 * rho * cl * 1e4 * c * L * L * L);
    mean += al.force_inertial[2] / N;
  }
  const double expect = 0.5 * rho * cl * 0.5 * pow(PI * f0 * Phi, 2) * c * L * L * L / 3;
  assert_near(mean, expect, 1e-12 * expect);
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
  flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, f, n, NULL, &al));
  test_plate_resultants(mo, f, r);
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
  test_plate_resultants(mo, f, r);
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
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 10.0, 0.7, 0.0, 0.0, 0.7, PI / 2, 0.0};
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
    flapfe_root_loads rl = FLAPFE_ROOT_LOADS_INIT;
    assert_ok(flapfe_integrator_root_loads(it, NULL, &rl));
    for (int j = 0; j < 6; ++j) peak = fmax(peak, fabs(rl.total[j]));
    /* reactions = summation, the aerodynamic part included; the budget is
     * the linear and load iterations' 1e-10 relative */
    for (int j = 0; j < 6; ++j) assert_near(rl.summed[j], rl.total[j], 1e-7 * peak);
    peak_aero = fmax(peak_aero, fabs(rl.aero[2]));
  }
  flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_step_stats(it, &ss));
  iters = ss.load_passes;
  assert_true(iters >= 1 && iters < 50);
  assert_true(peak_aero > 1e-3); /* a 0.1 m wing at 10 Hz, 40 deg: tens of mN */
  flapfe_integrator_free(it);
  flapfe_aero_free(ae);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* As the wing stiffens, its aerodynamic root loads approach those of the
 * rigid wing following the same motion (flapfe_aero_evaluate with no
 * structural state). The VTK output carries the aerodynamic pressure. */
static double flex_rigid_gap(double E, int write_vtk) {
  flapfe_mesh *me = test_plate(0.1, 0.04, 10, 4, 0.5e-3, E, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 10.0, 0.7, 0.0, 0.0, 0.7, PI / 2, 0.0};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &k));
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  o.terms = FLAPFE_AERO_TRANSLATIONAL | FLAPFE_AERO_ROTATIONAL;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.scheme = FLAPFE_SCHEME_GENERALIZED_ALPHA, io.rho_inf = 0.5; /* damp the start-up ringing */
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, ae, &io, &it));
  const size_t n = flapfe_model_dof_count(mo);
  double gap = 0.0, ref = 0.0, *f = malloc(n * sizeof *f);
  for (int s = 1; s <= 400; ++s) {
    assert_ok(flapfe_integrator_step(it, 1e-4));
    if (s % 50) continue;
    flapfe_root_loads rl = FLAPFE_ROOT_LOADS_INIT;
    flapfe_aero_loads rig = FLAPFE_AERO_LOADS_INIT, cur = FLAPFE_AERO_LOADS_INIT;
    flapfe_rigid_state st;
    assert_ok(flapfe_integrator_root_loads(it, NULL, &rl));
    assert_ok(flapfe_kinematics_eval(k, flapfe_integrator_time(it), &st));
    assert_ok(flapfe_aero_evaluate(ae, flapfe_integrator_time(it), &st, NULL, NULL, NULL, NULL, 0,
                                   NULL, &rig));
    assert_ok(flapfe_integrator_aero_loads(it, f, n, NULL, &cur));
    /* the root loads' aero part is the projection of the same nodal load */
    double r[3];
    test_plate_resultants(mo, f, r);
    assert_near(rl.aero[2], r[0], 1e-12 * fabs(r[0]));
    assert_near(rl.aero[4], r[2], 1e-12 * fabs(r[0]) * 0.1);
    gap = fmax(gap, fabs(rl.aero[2] - (rig.force[2] - rig.tangential[2])));
    ref = fmax(ref, fabs(rig.force[2]));
  }
  if (write_vtk) {
    assert_ok(flapfe_integrator_write_vtk(it, "test_aero_pressure.vtk"));
    FILE *fp = fopen("test_aero_pressure.vtk", "r");
    assert_non_null(fp);
    char line[256];
    int found = 0;
    while (fgets(line, sizeof line, fp)) found |= strstr(line, "VECTORS aero_pressure") != NULL;
    fclose(fp);
    assert_true(found);
    remove("test_aero_pressure.vtk");
  }
  free(f);
  flapfe_integrator_free(it);
  flapfe_aero_free(ae);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
  return gap / ref;
}

static void flexible_wing_approaches_rigid(void **state) {
  (void)state;
  const double g1 = flex_rigid_gap(70e9, 1), g2 = flex_rigid_gap(70e11, 0);
  print_message("aero root force, flexible vs rigid: %.3g at E, %.3g at 100 E\n", g1, g2);
  /* The gap is the start-up vibration's velocity (the motion starts at full
   * rate from rest), which scales as (load / stiffness) times frequency, i.e.
   * as E^-1/2: 100 times stiffer must give at least 10 times closer (seen:
   * 0.33 -> 0.015). */
  assert_true(g2 < 0.1 * g1);
  assert_true(g2 < 0.02);
}

/* A pressure p = k x (a load varying along the span). */
static int span_pressure(const flapfe_pressure_point *pt, double *p, void *user) {
  *p = *(const double *)user * pt->x;
  return 0;
}

/* flapfe_aero_evaluate's reported moment about the body y axis, M_y = -int x
 * f dA, for loads that vary along x, against closed forms on [0, L] x [0, c]:
 * a host pressure k x (M_y = -k c L^3 / 3); the paper's model in a stream U
 * with a flap rate omega_y (p = pi rho U omega_y x: M_y = -pi rho U omega_y c
 * L^3 / 3); the blade element's added mass under omega_dot_y (dV_n/dt =
 * -omega_dot_y x, f = m_a omega_dot_y x per span: M_y = -m_a omega_dot_y
 * L^3 / 3, m_a = pi rho c^2 / 4). */
static void reported_moment_of_spanwise_loads(void **state) {
  (void)state;
  const double L = 0.12, c = 0.03, rho = 1.225, k = 50.0, U = 4.0, wy = 30.0, wdy = 900.0;
  flapfe_mesh *me = test_plate(L, c, 6, 4, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0;
  flapfe_aero *ae = NULL;
  flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
  double kk = k;
  assert_ok(flapfe_aero_create_pressure(mo, NULL, span_pressure, &kk, NULL, &ae));
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, NULL, 0, NULL, &al));
  double My = -k * c * L * L * L / 3;
  assert_near(al.moment[1], My, 1e-12 * fabs(My));
  assert_near(al.force[2], k * c * L * L / 2, 1e-12 * k * c * L * L);
  flapfe_aero_free(ae);
  const double uinf[3] = {0.0, U, 0.0};
  assert_ok(flapfe_aero_create_quasi_steady(mo, rho, uinf, &ae));
  s.omega[1] = wy;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, NULL, 0, NULL, &al));
  My = -PI * rho * U * wy * c * L * L * L / 3;
  assert_near(al.moment[1], My, 1e-12 * fabs(My));
  flapfe_aero_free(ae);
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  o.terms = FLAPFE_AERO_ADDED_MASS;
  assert_ok(flapfe_aero_create_blade_element(mo, &o, &ae));
  s.omega[1] = 0.0, s.omega_dot[1] = wdy;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, NULL, 0, NULL, &al));
  My = -PI * rho * c * c / 4 * wdy * L * L * L / 3;
  assert_near(al.moment[1], My, 1e-12 * fabs(My));
  assert_near(al.term_force[2][2], -3 * My / (2 * L), 1e-12 * fabs(My) / L);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

typedef struct uniform_p {
  double p, U;
  int calls, bad, destroyed, fail;
} uniform_p;

static int uniform_pressure(const flapfe_pressure_point *pt, double *p, void *user) {
  uniform_p *u = user;
  ++u->calls;
  /* a plate at rest in a stream along +y: the air is in the plane, alpha 0 */
  if (fabs(pt->normal[2] - 1.0) > 1e-15 || fabs(pt->air[1] - u->U) > 1e-12 ||
      fabs(pt->alpha) > 1e-15)
    ++u->bad;
  *p = u->p;
  return u->fail;
}

static void uniform_destroy(void *user) { ++((uniform_p *)user)->destroyed; }

static void host_pressure_law(void **state) {
  (void)state;
  const double L = 0.2, c = 0.05;
  flapfe_mesh *me = test_plate(L, c, 8, 4, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  uniform_p u = {3.0, 4.0, 0, 0, 0, 0};
  const double uinf[3] = {0.0, u.U, 0.0};
  flapfe_aero *ae = NULL;
  assert_fails(flapfe_aero_create_pressure(mo, uinf, NULL, &u, uniform_destroy, &ae),
               FLAPFE_EINVAL, "fn");
  assert_int_equal(u.destroyed, 1); /* a failed create still releases user */
  assert_ok(flapfe_aero_create_pressure(mo, uinf, uniform_pressure, &u, uniform_destroy, &ae));
  double *f = malloc(n * sizeof *f), r[3];
  flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, NULL, NULL, NULL, NULL, f, n, NULL, &al));
  test_plate_resultants(mo, f, r);
  assert_int_equal(u.calls, 8 * 4 * 25); /* every 5 x 5 Gauss point */
  assert_int_equal(u.bad, 0);
  assert_near(r[0], u.p * L * c, 1e-12 * u.p * L * c);
  assert_near(r[2], -u.p * L * c * L / 2, 1e-12 * u.p * L * c);
  /* in an integrator: a failing law fails the creation (the consistent
   * acceleration evaluates it) and nothing is leaked */
  u.fail = 1;
  flapfe_integrator *it = NULL;
  assert_fails(flapfe_integrator_create(mo, NULL, ae, NULL, &it), FLAPFE_ECALLBACK, "pressure");
  assert_null(it);
  u.fail = 0;
  assert_ok(flapfe_integrator_create(mo, NULL, ae, NULL, &it));
  assert_ok(flapfe_integrator_step(it, 1e-3));
  u.fail = 1;
  assert_fails(flapfe_integrator_step(it, 1e-3), FLAPFE_ECALLBACK, "pressure");
  assert_near(flapfe_integrator_time(it), 1e-3, 0.0);
  flapfe_integrator_free(it);
  free(f);
  flapfe_aero_free(ae);
  assert_int_equal(u.destroyed, 2);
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
      cmocka_unit_test(blade_element_tapered_revolving_wing),
      cmocka_unit_test(blade_element_harmonic_flap),
      cmocka_unit_test(blade_element_hover_mean_lift),
      cmocka_unit_test(blade_element_added_mass_of_heaving_plate),
      cmocka_unit_test(blade_element_coupled_run),
      cmocka_unit_test(flexible_wing_approaches_rigid),
      cmocka_unit_test(host_pressure_law),
      cmocka_unit_test(reported_moment_of_spanwise_loads),
  };
  return cmocka_run_group_tests_name("aero", tests, NULL, NULL);
}
