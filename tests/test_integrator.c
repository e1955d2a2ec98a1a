/*
 * Time integration: energy conservation and period error of average
 * acceleration (exact discrete-frequency formula), quasi-static centrifugal
 * elongation, Kane's spin-up (../shared/reference/README.md section 4),
 * root loads (reactions vs force summation), solver agreement, errors.
 */
#include "test_util.h"

static const double PI = 3.14159265358979323846;

static double energy(const flapfe_model *mo, const double *q, const double *v, size_t n) {
  double *t = malloc(n * sizeof *t), e = 0.0;
  flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, v, t);
  for (size_t i = 0; i < n; ++i) e += 0.5 * v[i] * t[i];
  flapfe_model_matvec(mo, FLAPFE_MATRIX_STIFFNESS, q, t);
  for (size_t i = 0; i < n; ++i) e += 0.5 * q[i] * t[i];
  free(t);
  return e;
}

/* Average acceleration on M q'' + K q = 0 conserves E = v'Mv/2 + q'Kq/2
 * exactly; only round-off accumulates (1e-10 over 2000 steps). A pure mode
 * evolves as the discrete oscillator eta_n = cos(w~ n dt) with
 * w~ dt = 2 atan(w dt / 2): the period error is second order in dt. */
static void free_vibration_energy_and_period(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 8, 4, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(m);
  flapfe_modal *md = test_modes(mo, 10, FLAPFE_EIG_AUTO);
  const size_t n = flapfe_model_dof_count(mo);
  double *phi = malloc(n * sizeof *phi), *q = malloc(n * sizeof *q), *v = malloc(n * sizeof *v);
  assert_ok(flapfe_modal_shape(md, 0, phi, n));
  double lam, f1;
  flapfe_modal_eigenvalue(md, 0, &lam);
  flapfe_modal_frequency(md, 0, &f1);
  const double w = sqrt(lam), T = 1.0 / f1;
  double err[2];
  for (int r = 0; r < 2; ++r) {
    const double dt = T / (r == 0 ? 40.0 : 80.0);
    flapfe_integrator *it = NULL;
    assert_ok(flapfe_integrator_create(mo, NULL, NULL, NULL, &it));
    for (size_t i = 0; i < n; ++i) q[i] = 0.01 * phi[i];
    assert_ok(flapfe_integrator_set_state(it, 0.0, q, NULL));
    memset(v, 0, n * sizeof *v);
    const double E0 = energy(mo, q, v, n);
    double eta[3] = {0};
    for (int s = 1; s <= 2000; ++s) {
      assert_ok(flapfe_integrator_step(it, dt));
      if (s >= 998 && s <= 1000) {
        assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
        assert_ok(flapfe_modal_project(md, q, n, &eta[s - 998], 1));
      }
    }
    assert_ok(flapfe_integrator_state(it, q, v, NULL, n));
    assert_rel(energy(mo, q, v, n), E0, 1e-10);
    /* discrete frequency from the three-term recurrence */
    const double c = (eta[0] + eta[2]) / (2.0 * eta[1]);
    const double wd = acos(c) / dt;
    assert_rel(wd, 2.0 * atan(w * dt / 2.0) / dt, 1e-7);
    err[r] = fabs(wd / w - 1.0);
    flapfe_integrator_free(it);
  }
  printf("    period error: dt = T/40 %.3e, T/80 %.3e, ratio %.3f (2nd order: 4)\n", err[0],
         err[1], err[0] / err[1]);
  assert_true(err[0] / err[1] > 3.9 && err[0] / err[1] < 4.1);
  free(phi), free(q), free(v);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Slow spin-up about z (in-plane centrifugal load): a uniform nu = 0 strip
 * elongates quasi-statically by u(L) = rho W^2 L^3 / (3 E). The dynamic part
 * and the spin softening are of relative size W^2 / w_axial^2 ~ 1e-7, the
 * bilinear bar is nodally exact, so 1e-3 covers what remains. */
static void quasi_static_centrifugal_elongation(void **state) {
  (void)state;
  const double L = 1.0, E = 70e9, rho = 3000, W = 20.0;
  flapfe_mesh *m = test_plate(L, 0.05, 20, 2, 0.002, E, 0.0, rho, 1);
  flapfe_model *mo = test_model(m);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_spin_up((const double[3]){0, 0, 1}, W, 2.0, &k));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  for (int s = 0; s < 2500; ++s) assert_ok(flapfe_integrator_step(it, 1e-3));
  const size_t n = flapfe_model_dof_count(mo);
  double *q = malloc(n * sizeof *q), d[3];
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  assert_ok(flapfe_model_probe(mo, q, L, 0.025, d));
  /* The bar u'' + k^2 u = -k^2 x (k^2 = rho W^2 / E: the centrifugal load and
   * the spin softening K_ww of u itself), u(0) = 0, u'(L) = 0, has
   * u(L) = tan(kL)/k - L = (k^2 L^3 / 3)(1 + 2 k^2 L^2 / 5 + ...); linear
   * elements are nodally exact for it. The first-order formula rho W^2 L^3/(3E)
   * is 6.9e-6 below. Left over (seen: 6e-7): the axial vibration the spin-up
   * leaves and the penalty's 1e-8; tolerance 2e-6. */
  const double kk = sqrt(rho * W * W / E), exact = tan(kk * L) / kk - L;
  assert_rel(d[0], exact, 2e-6);
  assert_true(fabs(d[0] / (rho * W * W * L * L * L / (3 * E)) - 1) > 5e-6); /* softening seen */
  free(q);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Kane, Ryan & Banerjee (1987), plate stand-in of reference section 4:
 * L = 10 m, b = 0.3 m, h = 0.02 m, nu = 0, E = 70 GPa, rho = 200 kg/m^3,
 * spin-up to 6 rad/s in 15 s about the chordwise axis y (bending in the
 * plane of rotation). With stiffening the tip lags (positive w in the body
 * frame) by a bounded amount and after t_s oscillates with small amplitude
 * about zero; without it the linear model diverges (6 > 3.80 rad/s). */
static int kane_status; /* the run's first failing status (0: none) */
static double kane_t_fail, kane_w_kept; /* its time, and the tip of the state kept */

static double kane_run(flapfe_stiffening method, double *peak, double *late) {
  flapfe_mesh *m = test_plate(10.0, 0.3, 20, 2, 0.02, 70e9, 0.0, 200, 1);
  flapfe_model *mo = test_model(m);
  assert_ok(flapfe_model_setup_rotation(mo, method));
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_spin_up((const double[3]){0, 1, 0}, 6.0, 15.0, &k));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  const size_t n = flapfe_model_dof_count(mo);
  double *q = malloc(n * sizeof *q), d[3], last = 0;
  *peak = 0, *late = 0;
  kane_status = 0;
  for (int s = 1; s <= 3000; ++s) {
    const double t_before = flapfe_integrator_time(it);
    if ((kane_status = flapfe_integrator_step(it, 0.01)) != FLAPFE_OK) {
      /* the last good state is kept: its time, and a finite tip */
      kane_t_fail = t_before + 0.01;
      assert_true(flapfe_integrator_time(it) == t_before);
      assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
      assert_ok(flapfe_model_probe(mo, q, 10.0, 0.15, d));
      kane_w_kept = d[2];
      break;
    }
    assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
    assert_ok(flapfe_model_probe(mo, q, 10.0, 0.15, d));
    if (fabs(d[2]) > fabs(*peak)) *peak = d[2]; /* signed: the lag's direction */
    if (s * 0.01 > 16.0) *late = fmax(*late, fabs(d[2]));
    last = d[2];
  }
  free(q);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
  return last;
}

static void kane_spin_up(void **state) {
  (void)state;
  double peak, late, peak_m;
  kane_run(FLAPFE_STIFFENING_STRIP, &peak, &late);
  printf("    strip:    peak tip lag %.4f m, after t_s %.4f m\n", peak, late);
  /* spinning up about +y moves the tip towards -z: lagging, it deflects +z */
  assert_true(peak > 0.2 && peak < 1.0); /* Kane's figure: ~0.5 m, signed */
  assert_true(late < 0.02);              /* small oscillation about zero */
  kane_run(FLAPFE_STIFFENING_MEMBRANE, &peak_m, &late);
  printf("    membrane: peak tip lag %.4f m, after t_s %.4f m\n", peak_m, late);
  /* for a beam-like strip (nu = 0) the two prestress methods are the same
   * physics: seen 4e-4 apart, 1 % allowed */
  assert_rel(peak_m, peak, 1e-2);
  assert_true(late < 0.02);
  assert_int_equal(kane_status, FLAPFE_OK);
  /* without stiffening the spin softens the beam past its first frequency
   * (3.80 rad/s, reached at t = 8.5 s of the ramp): the deflection grows without
   * bound (it reached 1e6 m before 0.6 had a bound) and the step that takes
   * it past the span (divergence_ratio = 1, 10 m) fails, keeping the state
   * before it */
  kane_run(FLAPFE_STIFFENING_NONE, &peak, &late);
  printf("    none:     diverged at t = %.2f s (%s), the kept tip at %.3g m\n", kane_t_fail,
         flapfe_last_error(), kane_w_kept);
  test_validation("Kane's beam spun up without stiffening (linear plate)", "diverges past its "
                  "first frequency (3.80 rad/s)", "FLAPFE_EDIVERGED before t_s = 15 s",
                  "stopped at t = %.2f s", kane_t_fail,
                  kane_status == FLAPFE_EDIVERGED && kane_t_fail < 15.0);
  assert_int_equal(kane_status, FLAPFE_EDIVERGED);
  assert_non_null(strstr(flapfe_last_error(), "diverged at t = "));
  assert_true(kane_t_fail > 8.5 && kane_t_fail < 15.0);
  assert_true(fabs(kane_w_kept) > 1.0 && fabs(kane_w_kept) <= 10.0);
}

static flapfe_model *flapping_model(flapfe_mesh **m) {
  *m = test_plate(0.1, 0.04, 8, 4, 0.0005, 60e9, 0.33, 2400, 1);
  flapfe_model *mo = test_model(*m);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  return mo;
}

/* The flap/pitch motion of the flapping tests: 25 Hz, 0.6 and 0.4 rad. */
static flapfe_kinematics *flapping_motion(void) {
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 25.0, 0.6, 0.0, 0.0, 0.4, PI / 2, 0.0};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &k));
  return k;
}

/* Root loads: the penalty reactions and the force summation on the free
 * wing are independent computations that agree when the equations of motion
 * hold; the iterative solve leaves a residual of tol = 1e-12 relative, so
 * they agree to 1e-8 of the load scale at every step of a flapping run. */
static void root_loads_reactions_match_summation(void **state) {
  (void)state;
  flapfe_mesh *m;
  flapfe_model *mo = flapping_model(&m);
  flapfe_kinematics *k = flapping_motion();
  flapfe_integrator *it = NULL, *dir = NULL;
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  assert_ok(flapfe_integrator_create(mo, k, NULL, &o, &it));
  double scale = 0.0;
  for (int s = 1; s <= 200; ++s) {
    assert_ok(flapfe_integrator_step(it, 2e-4));
    flapfe_root_loads R = FLAPFE_ROOT_LOADS_INIT;
    assert_ok(flapfe_integrator_root_loads(it, NULL, &R));
    for (int c = 0; c < 6; ++c) scale = fmax(scale, fabs(R.total[c]));
    for (int c = 0; c < 6; ++c) assert_near(R.total[c], R.summed[c], 1e-8 * scale);
  }
  assert_true(scale > 1e-3);
  /* The direct (LU every step) and iterative solves give the same answers:
   * displacements w and root loads to 1e-8 relative. Both solves carry the
   * round-off of the effective matrix, whose DOF scales differ by orders of
   * magnitude; the twist DOF w_xy [1/m] is the least determined and agrees to
   * ~5e-8 of its largest value, so all DOF types are held to 1e-7. */
  const size_t n = flapfe_model_dof_count(mo);
  double *q1 = malloc(n * sizeof *q1), *q2 = malloc(n * sizeof *q2);
  flapfe_root_loads R1 = FLAPFE_ROOT_LOADS_INIT, R2 = FLAPFE_ROOT_LOADS_INIT;
  assert_ok(flapfe_integrator_state(it, q1, NULL, NULL, n));
  assert_ok(flapfe_integrator_root_loads(it, NULL, &R1));
  o.linear_solve = FLAPFE_SOLVE_DIRECT;
  assert_ok(flapfe_integrator_create(mo, k, NULL, &o, &dir));
  for (int s = 1; s <= 200; ++s) assert_ok(flapfe_integrator_step(dir, 2e-4));
  assert_ok(flapfe_integrator_state(dir, q2, NULL, NULL, n));
  assert_ok(flapfe_integrator_root_loads(dir, NULL, &R2));
  for (int d = 0; d < 6; ++d) {
    double qm = 0, dm = 0;
    for (size_t i = (size_t)d; i < n; i += 6)
      qm = fmax(qm, fabs(q2[i])), dm = fmax(dm, fabs(q1[i] - q2[i]));
    printf("    direct vs iterative, DOF type %d: %.2e relative\n", d, dm / qm);
    assert_true(dm <= (d == FLAPFE_DOF_W ? 1e-8 : 1e-7) * qm);
  }
  double lm = 0;
  for (int c = 0; c < 6; ++c) lm = fmax(lm, fabs(R2.total[c]));
  for (int c = 0; c < 6; ++c) assert_near(R1.total[c], R2.total[c], 1e-8 * lm);
  free(q1), free(q2);
  flapfe_integrator_free(it);
  flapfe_integrator_free(dir);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Generalized-alpha with rho_inf < 1 damps a mode resolved by few steps per
 * period and leaves a well-resolved one nearly untouched (Chung & Hulbert:
 * second-order accurate, algorithmic damping ~ (w dt)^3 at low w dt). */
static void generalized_alpha_damps_high_modes(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 8, 4, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(m);
  flapfe_modal *md = test_modes(mo, 10, FLAPFE_EIG_AUTO);
  const size_t n = flapfe_model_dof_count(mo);
  double *phi = malloc(n * sizeof *phi), *q = malloc(n * sizeof *q), *v = malloc(n * sizeof *v);
  double f10;
  flapfe_modal_frequency(md, 9, &f10);
  const double dt = 0.5 / f10; /* 2 steps per period of mode 10, ~80 for mode 1 */
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  /* starts from a mass-normalised mode (metres on this plate): a scale-free
   * linear test, so no bound on the displacement */
  o.scheme = FLAPFE_SCHEME_GENERALIZED_ALPHA, o.rho_inf = 0.5, o.divergence_ratio = 0.0;
  double ratio[2];
  for (int r = 0; r < 2; ++r) {
    flapfe_integrator *it = NULL;
    assert_ok(flapfe_integrator_create(mo, NULL, NULL, &o, &it));
    assert_ok(flapfe_modal_shape(md, r == 0 ? 0 : 9, phi, n));
    assert_ok(flapfe_integrator_set_state(it, 0.0, phi, NULL));
    memset(v, 0, n * sizeof *v);
    const double e0 = energy(mo, phi, v, n);
    for (int s = 0; s < 40; ++s) assert_ok(flapfe_integrator_step(it, dt));
    assert_ok(flapfe_integrator_state(it, q, v, NULL, n));
    ratio[r] = energy(mo, q, v, n) / e0;
    flapfe_integrator_free(it);
  }
  printf("    energy kept after 40 steps: mode 1 %.6f, mode 10 %.3e\n", ratio[0], ratio[1]);
  assert_true(ratio[0] > 0.999 && ratio[0] <= 1.0 + 1e-9);
  assert_true(ratio[1] < 1e-3);
  free(phi), free(q), free(v);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

static void rayleigh_and_probe(void **state) {
  (void)state;
  double a, b;
  assert_ok(flapfe_rayleigh_from_ratios(2.0, 0.02, 30.0, 0.05, &a, &b));
  assert_rel(a / (4 * PI * 2.0) + b * PI * 2.0, 0.02, 1e-14);
  assert_rel(a / (4 * PI * 30.0) + b * PI * 30.0, 0.05, 1e-14);
  assert_fails(flapfe_rayleigh_from_ratios(2.0, 0.02, 2.0, 0.05, &a, &b), FLAPFE_EINVAL, "f1");
  /* Probe reproduces an exactly representable field w = x^2 y, u = 3x + y. */
  flapfe_mesh *m = test_plate(1.0, 0.5, 3, 2, 0.0025, 70e9, 0.3, 3000, 0);
  flapfe_model *mo = test_model(m);
  const size_t n = flapfe_model_dof_count(mo);
  double *q = calloc(n, sizeof *q), xy[2], d[3];
  for (size_t k = 0; k < flapfe_mesh_node_count(m); ++k) {
    size_t g;
    flapfe_mesh_node_xy(m, k, xy);
    flapfe_model_dof_index(mo, k, FLAPFE_DOF_U, &g);
    const double x = xy[0], y = xy[1];
    q[g] = 3 * x + y, q[g + 2] = x * x * y, q[g + 3] = 2 * x * y, q[g + 4] = x * x, q[g + 5] = 2 * x;
  }
  assert_ok(flapfe_model_probe(mo, q, 0.61, 0.37, d));
  assert_near(d[0], 3 * 0.61 + 0.37, 1e-14);
  assert_near(d[2], 0.61 * 0.61 * 0.37, 1e-14);
  assert_fails(flapfe_model_probe(mo, q, 1.5, 0.2, d), FLAPFE_ERANGE, "lies on no element");
  free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

static int fail_late(double t, flapfe_flap_pitch *o, void *user) {
  (void)user;
  memset(o, 0, sizeof *o);
  o->theta = 0.1 * t;
  o->theta_dot = 0.1;
  return t > 0.0105 ? 3 : 0;
}

static int blow_up(double t, flapfe_rigid_state *s, void *user) {
  (void)user;
  s->omega[1] = t > 0.0025 ? 1e200 : 1.0; /* omega^2 overflows */
  return 0;
}

/* A step whose matrices or result are not finite fails and leaves the state at
 * the last good step; VTK and PVD output of the state. */
static void non_finite_step_and_output(void **state) {
  (void)state;
  flapfe_mesh *m;
  flapfe_model *mo = flapping_model(&m);
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_rigid(blow_up, NULL, NULL, &k));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  assert_ok(flapfe_integrator_step(it, 1e-3));
  assert_ok(flapfe_integrator_step(it, 1e-3));
  const size_t n = flapfe_model_dof_count(mo);
  double *q0 = malloc(n * sizeof *q0), *q1 = malloc(n * sizeof *q1);
  assert_ok(flapfe_integrator_state(it, q0, NULL, NULL, n));
  const int st = flapfe_integrator_step(it, 1e-3);
  assert_true(st == FLAPFE_ENONFINITE || st == FLAPFE_ELAPACK || st == FLAPFE_ENOCONV);
  assert_true(flapfe_integrator_time(it) == 2e-3);
  assert_ok(flapfe_integrator_state(it, q1, NULL, NULL, n));
  assert_memory_equal(q0, q1, n * sizeof *q0);
  assert_ok(flapfe_integrator_write_vtk(it, "test_integrator_0.vtk"));
  const double times[1] = {2e-3};
  const char *files[1] = {"test_integrator_0.vtk"};
  assert_ok(flapfe_write_pvd(1, times, files, "test_integrator.pvd"));
  FILE *fp = fopen("test_integrator.pvd", "r");
  char buf[512];
  const size_t len = fread(buf, 1, sizeof buf - 1, fp);
  buf[len] = 0;
  fclose(fp);
  assert_non_null(strstr(buf, "timestep=\"0.002\" part=\"0\" file=\"test_integrator_0.vtk\""));
  fp = fopen("test_integrator_0.vtk", "r");
  assert_non_null(fp);
  fclose(fp);
  remove("test_integrator.pvd");
  remove("test_integrator_0.vtk");
  assert_fails(flapfe_write_pvd(1, times, files, "/nonexistent-dir/x.pvd"), FLAPFE_EIO,
               "cannot open");
  /* a file name with XML markup is escaped; a non-finite time is refused */
  const char *odd[1] = {"a\"b<c>&d.vtk"};
  assert_ok(flapfe_write_pvd(1, times, odd, "test_integrator_odd.pvd"));
  fp = fopen("test_integrator_odd.pvd", "r");
  const size_t len2 = fread(buf, 1, sizeof buf - 1, fp);
  buf[len2] = 0;
  fclose(fp);
  remove("test_integrator_odd.pvd");
  assert_non_null(strstr(buf, "file=\"a&quot;b&lt;c&gt;&amp;d.vtk\"/>"));
  const double bad_t[1] = {NAN};
  assert_fails(flapfe_write_pvd(1, bad_t, files, "test_integrator_bad.pvd"), FLAPFE_EINVAL,
               "not finite");
  free(q0), free(q1);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* The CSV recorder writes the state it is given: the last row's probe w and
 * root Fz are the integrator's own values (printed with 10 digits). */
static void history_recorder(void **state) {
  (void)state;
  flapfe_mesh *m;
  flapfe_model *mo = flapping_model(&m);
  flapfe_kinematics *k = flapping_motion();
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  const double probes[4] = {0.1, 0.02, 0.05, 0.0};
  flapfe_history *hist = NULL;
  assert_fails(flapfe_history_create(it, 1, (const double[2]){0.3, 0.0}, NULL, "x.csv", &hist),
               FLAPFE_ERANGE, "lies on no element");
  assert_fails(flapfe_history_create(it, 2, probes, NULL, "/nonexistent-dir/x.csv", &hist),
               FLAPFE_EIO, "cannot open");
  assert_ok(flapfe_history_create(it, 2, probes, NULL, "test_history.csv", &hist));
  for (int s = 0; s < 5; ++s) {
    assert_ok(flapfe_integrator_step(it, 2e-4));
    assert_ok(flapfe_history_record(hist));
  }
  flapfe_history_free(hist);
  const size_t n = flapfe_model_dof_count(mo);
  double *q = malloc(n * sizeof *q), d[3];
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  assert_ok(flapfe_model_probe(mo, q, 0.1, 0.02, d));
  assert_ok(flapfe_integrator_root_loads(it, NULL, &L));
  FILE *fp = fopen("test_history.csv", "r");
  assert_non_null(fp);
  char line[4096];
  int rows = 0;
  double v[13] = {0};
  assert_non_null(fgets(line, sizeof line, fp));
  assert_string_equal(line, "t,u1,v1,w1,u2,v2,w2,root_Fx,root_Fy,root_Fz,root_Mx,root_My,root_Mz\n");
  while (fgets(line, sizeof line, fp)) {
    ++rows;
    char *c = line;
    for (int j = 0; j < 13; ++j) v[j] = strtod(c, &c), c += *c == ',';
  }
  fclose(fp);
  remove("test_history.csv");
  assert_int_equal(rows, 5);
  assert_near(v[0], 1e-3, 1e-12);
  assert_rel(v[3], d[2], 1e-9);
  assert_rel(v[9], L.total[2], 1e-9);
  free(q);
  flapfe_history_free(NULL);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

static void integrator_error_paths(void **state) {
  (void)state;
  flapfe_mesh *m;
  flapfe_model *mo = flapping_model(&m);
  flapfe_integrator *it = (flapfe_integrator *)&it;
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_flap_pitch(fail_late, NULL, NULL, &k));
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  o.gamma = 0.4;
  assert_fails(flapfe_integrator_create(mo, k, NULL, &o, &it), FLAPFE_EINVAL, "gamma = 0.4");
  assert_null(it);
  flapfe_integrator_options_init(&o, sizeof o);
  o.rayleigh_mass = -1;
  assert_fails(flapfe_integrator_create(mo, k, NULL, &o, &it), FLAPFE_EINVAL, "Rayleigh");
  flapfe_mesh *m2 = test_plate(1.0, 0.5, 2, 1, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *plain = test_model(m2);
  flapfe_aero *other = NULL; /* an aerodynamic model of another model */
  assert_ok(flapfe_aero_create_blade_element(plain, NULL, &other));
  assert_fails(flapfe_integrator_create(mo, k, other, NULL, &it), FLAPFE_EINVAL,
               "another model");
  assert_null(it);
  flapfe_aero_free(other);
  assert_fails(flapfe_integrator_create(plain, k, NULL, NULL, &it), FLAPFE_ESTATE,
               "setup_rotation");
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  assert_fails(flapfe_integrator_step(it, 0.0), FLAPFE_EINVAL, "dt = 0");
  assert_fails(flapfe_integrator_step(it, NAN), FLAPFE_EINVAL, "dt = nan");
  for (int s = 0; s < 10; ++s) assert_ok(flapfe_integrator_step(it, 1e-3));
  const size_t n = flapfe_model_dof_count(mo);
  double *q0 = malloc(n * sizeof *q0), *q1 = malloc(n * sizeof *q1);
  assert_ok(flapfe_integrator_state(it, q0, NULL, NULL, n));
  const double t0 = flapfe_integrator_time(it);
  /* the callback fails at t = 0.011: error, state left at the last good step */
  assert_fails(flapfe_integrator_step(it, 1e-3), FLAPFE_ECALLBACK, "returned 3");
  assert_ok(flapfe_integrator_state(it, q1, NULL, NULL, n));
  assert_true(flapfe_integrator_time(it) == t0);
  assert_memory_equal(q0, q1, n * sizeof *q0);
  assert_fails(flapfe_integrator_state(it, q1, NULL, NULL, 3), FLAPFE_EINVAL, "len = 3");
  double bad[3] = {NAN, 0, 0};
  assert_fails(flapfe_integrator_root_loads(it, bad, &(flapfe_root_loads)FLAPFE_ROOT_LOADS_INIT), FLAPFE_EINVAL,
               "ref");
  free(q0), free(q1);
  flapfe_integrator_free(it);
  flapfe_integrator_free(NULL);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_model_free(plain);
  flapfe_mesh_free(m);
  flapfe_mesh_free(m2);
}

/* advance lands on t_out in equal steps: n = ceil(span / dt_max) steps of
 * span / n, the same arithmetic as n manual steps (bit for bit); stats count
 * the call's steps; a failing step (a host load that fails after t = 3 ms)
 * leaves the state at the last step that succeeded. */
static int fails_after_3ms(double t, const double *q, const double *v, size_t n, double *f,
                     void *user) {
  (void)q, (void)v, (void)n, (void)f, (void)user;
  return t > 3e-3 ? 1 : 0;
}

static void advance_to_output_time(void **state) {
  (void)state;
  flapfe_mesh *m;
  flapfe_model *mo = flapping_model(&m);
  flapfe_kinematics *k = flapping_motion();
  flapfe_integrator *a = NULL, *b = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &a));
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &b));
  flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_advance(a, 2e-3, 3e-4, &ss)); /* 7 steps of 2e-3 / 7 */
  assert_int_equal(ss.steps, 7);
  assert_true(ss.last_dt == 2e-3 / 7.0);
  for (int s = 0; s < 7; ++s) assert_ok(flapfe_integrator_step(b, 2e-3 / 7.0));
  const size_t n = flapfe_model_dof_count(mo);
  double *qa = malloc(n * sizeof *qa), *qb = malloc(n * sizeof *qb);
  assert_ok(flapfe_integrator_state(a, qa, NULL, NULL, n));
  assert_ok(flapfe_integrator_state(b, qb, NULL, NULL, n));
  assert_memory_equal(qa, qb, n * sizeof *qa);
  assert_near(flapfe_integrator_time(a), 2e-3, 1e-18);
  /* an exact multiple takes exactly that many steps */
  assert_ok(flapfe_integrator_advance(a, 3e-3, 2.5e-4, &ss));
  assert_int_equal(ss.steps, 4);
  /* then a step fails at t > 3 ms: the time stays at the last good step */
  assert_ok(flapfe_integrator_add_load(a, fails_after_3ms, 0, NULL, NULL));
  const double t_good = flapfe_integrator_time(a);
  assert_fails(flapfe_integrator_advance(a, 4e-3, 2.5e-4, &ss), FLAPFE_ECALLBACK, "callback");
  assert_int_equal(ss.steps, 0);
  assert_true(flapfe_integrator_time(a) == t_good);
  free(qa), free(qb);
  flapfe_integrator_free(a), flapfe_integrator_free(b);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Output structs are written up to the host's struct_size and no further:
 * a host built against a larger (newer) struct keeps its extra bytes and its
 * struct_size; one below the known size is refused before any work. */
static void output_structs_respect_struct_size(void **state) {
  (void)state;
  flapfe_mesh *m;
  flapfe_model *mo = flapping_model(&m);
  flapfe_kinematics *k = flapping_motion();
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  for (int s = 0; s < 3; ++s) assert_ok(flapfe_integrator_step(it, 1e-4));
  struct newer_loads {
    flapfe_root_loads now;
    unsigned char later[64]; /* fields a later version adds */
  } big;
  memset(&big, 0xA5, sizeof big);
  big.now.struct_size = sizeof big;
  assert_ok(flapfe_integrator_root_loads(it, NULL, &big.now));
  assert_int_equal(big.now.struct_size, sizeof big);
  for (size_t i = 0; i < sizeof big.later; ++i) assert_int_equal(big.later[i], 0xA5);
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  assert_ok(flapfe_integrator_root_loads(it, NULL, &L));
  assert_memory_equal(L.total, big.now.total, sizeof L - sizeof(size_t));
  assert_true(L.total[2] != 0.0);
  flapfe_root_loads old = FLAPFE_ROOT_LOADS_INIT;
  old.struct_size = offsetof(flapfe_root_loads, external);
  old.total[0] = 7.0;
  assert_fails(flapfe_integrator_root_loads(it, NULL, &old), FLAPFE_EINVAL, "_INIT");
  assert_true(old.total[0] == 7.0);
  struct newer_stats {
    flapfe_step_stats now;
    double later[4];
  } st;
  memset(&st, 0xA5, sizeof st);
  st.now.struct_size = sizeof st;
  assert_ok(flapfe_integrator_step_stats(it, &st.now));
  assert_int_equal(st.now.steps, 3);
  assert_true(st.now.last_dt == 1e-4 && st.now.iterations >= 1);
  const unsigned char *later = (const unsigned char *)st.later;
  for (size_t i = 0; i < sizeof st.later; ++i) assert_int_equal(later[i], 0xA5);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Body-axis resultants to inertial axes rotate by R, not R^T: R a quarter
 * turn about z takes a body force along x to inertial y and a body moment
 * about y to inertial -x. */
static void loads_to_inertial_direction(void **state) {
  (void)state;
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  const double R[9] = {0, 1, 0, -1, 0, 0, 0, 0, 1}; /* column-major */
  memcpy(s.R, R, sizeof R);
  const double body[6] = {1, 0, 0, 0, 1, 0};
  double out[6];
  assert_ok(flapfe_loads_to_inertial(&s, body, out));
  const double expect[6] = {0, 1, 0, -1, 0, 0};
  for (int k = 0; k < 6; ++k) assert_near(out[k], expect[k], 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(free_vibration_energy_and_period),
      cmocka_unit_test(quasi_static_centrifugal_elongation),
      cmocka_unit_test(kane_spin_up),
      cmocka_unit_test(root_loads_reactions_match_summation),
      cmocka_unit_test(generalized_alpha_damps_high_modes),
      cmocka_unit_test(rayleigh_and_probe),
      cmocka_unit_test(non_finite_step_and_output),
      cmocka_unit_test(history_recorder),
      cmocka_unit_test(integrator_error_paths),
      cmocka_unit_test(advance_to_output_time),
      cmocka_unit_test(output_structs_respect_struct_size),
      cmocka_unit_test(loads_to_inertial_direction),
  };
  return cmocka_run_group_tests_name("integrator", tests, NULL, NULL);
}
