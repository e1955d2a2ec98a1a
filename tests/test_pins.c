/*
 * Decision rules pinned where they are not degenerate (issue 34, item 1): each
 * test takes the rule through the branch an earlier test did not, on a case
 * whose answer a wrong rule changes, and says which mutant of
 * scripts/mutants.txt it kills.
 */
#include "test_util.h"

/* a constant load: the array in user, n DOFs */
static int const_load(double t, const double *q, const double *v, size_t n, double *f, void *user) {
  (void) q, (void) v;
  const double *p = user;
  /* a pulse: on for t < p[n] */
  for (size_t i = 0; i < n; ++i) f[i] = t < p[n] ? p[i] : 0.0;
  return 0;
}

/* 1. flapfe_static_options.max_halvings: a von Karman solve that needs k
 * halvings of its increment converges with max_halvings = k and fails with
 * k - 1 (the load: 40 N/m on the free edge of a 0.1 m square, 0.5 mm, in one
 * increment; measured k = 4). Kills "static: one halving fewer". */
static void static_halvings_are_counted(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.1, 0.1, 4, 4, 5e-4, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model_geometry(me, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  double *f = calloc(n, 8), *q = calloc(n, 8);
  const double p[3] = {0.0, 0.0, 40.0};
  assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 0.1, 1e-9, p, f, n));
  flapfe_static_options o = FLAPFE_STATIC_OPTIONS_INIT;
  o.increments = 1;
  flapfe_static_stats s = FLAPFE_STATIC_STATS_INIT;
  assert_ok(flapfe_static_solve(mo, f, NULL, NULL, &o, q, &s));
  const unsigned k = s.halvings;
  print_message("%u halvings\n", k);
  assert_true(k >= 2);
  for (size_t i = 0; i < n; ++i) q[i] = 0.0;
  o.max_halvings = k;
  assert_ok(flapfe_static_solve(mo, f, NULL, NULL, &o, q, NULL));
  for (size_t i = 0; i < n; ++i) q[i] = 0.0;
  o.max_halvings = k - 1;
  assert_fails(flapfe_static_solve(mo, f, NULL, NULL, &o, q, NULL), FLAPFE_ENOCONV, "load factor");
  free(f), free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* 2. flapfe_deflection_measures' span is the larger side of the mesh's box:
 * on a plate 0.1 m in x and 0.3 m in y, a tip deflection of 30 mm is 0.1 of
 * the span (0.3 of the x side). Kills "deflection ratio over the x side". */
static void deflection_ratio_over_the_longer_side(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.1, 0.3, 2, 6, 1e-3, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  double *q = calloc(n, 8);
  size_t iw;
  assert_ok(flapfe_model_dof_index(mo, test_node_at(me, 0.1, 0.3), FLAPFE_DOF_W, &iw));
  q[iw] = 0.03;
  flapfe_deflection_measures d = {sizeof d, 0, 0, 0, 0, 0, 0};
  assert_ok(flapfe_model_deflection_measures(mo, q, &d));
  assert_true(d.max_deflection == 0.03);
  assert_near(d.deflection_ratio, 0.1, 1e-15);
  free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* 8. The run's range flag latches: a load pulse bends a cantilever past the
 * linear range (slope > 0.1 rad) early, and heavy damping brings it back;
 * at the end the state is within the range (its root loads say 0) and the
 * run's statistics still say 1. Kills "range flag of the last state only". */
static void range_flag_latches(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.1, 0.02, 4, 1, 1e-3, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  double *p = calloc(n + 1, 8);
  const double e[3] = {0.0, 0.0, 200.0}; /* N/m on the tip edge: slope ~0.3 rad statically */
  assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 0.1, 1e-9, e, p, n));
  p[n] = 0.02; /* on for 20 ms */
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.rayleigh_mass = 2000.0; /* well past critical at mode 1 (85 Hz): the pulse dies out */
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &io, &it));
  assert_ok(flapfe_integrator_add_load(it, const_load, 0, p, NULL));
  assert_ok(flapfe_integrator_advance(it, 0.3, 1e-4, NULL));
  flapfe_step_stats s = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_step_stats(it, &s));
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  assert_ok(flapfe_integrator_root_loads(it, NULL, &L));
  print_message("run: max slope %.3f rad (flag %d); now %.2e rad (flag %d)\n", s.max_slope,
                s.linear_range_exceeded, L.max_slope, L.linear_range_exceeded);
  assert_true(s.max_slope > FLAPFE_LINEAR_SLOPE && L.max_slope < 0.01 * FLAPFE_LINEAR_SLOPE);
  assert_int_equal(L.linear_range_exceeded, 0);
  assert_int_equal(s.linear_range_exceeded, 1);
  assert_int_equal(s.model_range_exceeded, 1); /* a linear model's own range is the linear one */
  flapfe_integrator_free(it);
  free(p);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* 7. The stability report's freq_hz is the damped frequency Im(mu) / 2 pi,
 * not |mu| / 2 pi: with 50 % structural damping at mode 1 (mass-
 * proportional, a = 4 pi f1 zeta) and the air all but off (1e-3 m/s), mode 1
 * reads f1 sqrt(1 - zeta^2) = 0.866 f1 and damping ratio 0.5, where |mu|/2 pi
 * is f1. Kills "stability frequency from |mu|". */
static void stability_frequency_is_the_damped_one(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.1, 0.05, 8, 4, 0.5e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  flapfe_modal *md = test_modes(mo, 6, FLAPFE_EIG_AUTO);
  double f1;
  assert_ok(flapfe_modal_frequency(md, 0, &f1));
  const double zeta = 0.5, pi = 3.14159265358979323846;
  flapfe_thin_aerofoil_options air = FLAPFE_THIN_AEROFOIL_OPTIONS_INIT;
  air.free_stream[1] = 1e-3;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_thin_aerofoil(mo, &air, &ae));
  flapfe_stability_options so = FLAPFE_STABILITY_OPTIONS_INIT;
  so.rayleigh_mass = 4.0 * pi * f1 * zeta;
  flapfe_aeroelastic_mode modes[12];
  size_t cnt = 0;
  assert_ok(flapfe_aeroelastic_eigen(ae, md, &so, modes, NULL, 12, &cnt));
  assert_true(cnt >= 1);
  /* the branch nearest mode 1: the smallest |mu| (ascending order) */
  print_message("f1 %.4f Hz: mode 1 reads %.4f Hz, zeta %.4f\n", f1, modes[0].freq_hz,
                modes[0].damping_ratio);
  /* 1e-5: the air at 1e-3 m/s moves it by 3e-6 (measured); |mu| would be 13 % off */
  assert_near(modes[0].freq_hz / f1, sqrt(1.0 - zeta * zeta), 1e-5);
  assert_near(modes[0].damping_ratio, zeta, 1e-5);
  flapfe_aero_free(ae);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* A quasi-static cantilever (f1 = 85 Hz) under host loads at 0.2 Hz: a tip
 * force F sin(w t) (1 N) and a couple of forces +-P sin(w t) at x = 0.1 and
 * 0.05 m (20 N: 1 N m, ten times the force's moment, no net force), each
 * amplitude growing by its own fraction a cycle (the couple's P0 may be 0). */
typedef struct drift_load {
  size_t tip, mid;           /* the w DOFs */
  double P0, gF, gP, period; /* the couple's forces [N]; growth a cycle of force, couple */
} drift_load;

static int drifting(double t, const double *q, const double *v, size_t n, double *f, void *user) {
  (void) q, (void) v;
  const drift_load *d = user;
  const double pi = 3.14159265358979323846, c = t / d->period, s = sin(2 * pi * c);
  for (size_t i = 0; i < n; ++i) f[i] = 0.0;
  const double P = d->P0 * (1.0 + d->gP * c) * s;
  f[d->tip] = 1.0 * (1.0 + d->gF * c) * s + P;
  f[d->mid] = -P;
  return 0;
}

static int periodic_run(double P0, double gF, double gP, flapfe_cycle_peaks *pk) {
  flapfe_mesh *me = test_plate(0.1, 0.02, 4, 1, 1e-3, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model(me);
  drift_load d = {0, 0, P0, gF, gP, 5.0};
  assert_ok(flapfe_model_dof_index(mo, test_node_at(me, 0.1, 0.0), FLAPFE_DOF_W, &d.tip));
  assert_ok(flapfe_model_dof_index(mo, test_node_at(me, 0.05, 0.0), FLAPFE_DOF_W, &d.mid));
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  /* no ringing: 50 % at mode 1 from internal (stiffness) damping, which puts
   * no net force on the plate, so the couple's shear is its inertia's alone,
   * (0.2 / 85)^2 of it: 1e-4 N, whose growth is below the noise allowance */
  io.rayleigh_stiff = 0.5 / (3.14159265358979323846 * 85.0);
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &io, &it));
  assert_ok(flapfe_integrator_add_load(it, drifting, 0, &d, NULL));
  flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
  po.period = d.period, po.steps_per_cycle = 100, po.tol = 0.01, po.max_cycles = 8;
  *pk = (flapfe_cycle_peaks) FLAPFE_CYCLE_PEAKS_INIT;
  const int st = flapfe_integrator_run_periodic(it, &po, NULL, NULL, pk);
  print_message(
      "growth F %g, couple %g a cycle: %s after %zu cycles, change %.4f (Fz %.4g, "
      "My %.4g)\n",
      gF, gP, flapfe_strerror(st), pk->cycles, pk->change, pk->total[2], pk->total[4]);
  flapfe_integrator_free(it);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
  return st;
}

/* 11, 12. run_periodic's test reads the moments as well as the forces, and a
 * steady drift below tol is no periodic state: with tol = 1 %,
 *  - everything steady: periodic;
 *  - the couple growing 3 % a cycle (the moments' peaks drift, the forces'
 *    do not): not periodic (a test on the forces alone calls it periodic);
 *  - the force growing 0.5 % a cycle (every change below tol, none falling):
 *    not periodic (the noise allowance, tol / 1000, does not cover it). */
static void periodic_reads_moments_and_trends(void **state) {
  (void) state;
  flapfe_cycle_peaks pk;
  assert_ok(periodic_run(20.0, 0.0, 0.0, &pk));
  assert_int_equal(periodic_run(20.0, 0.0, 0.03, &pk), FLAPFE_ENOCONV);
  assert_true(pk.change > 0.01); /* the moments' change, reported */
  /* the force alone, growing 0.5 % a cycle: its peaks' change 0.5 % */
  assert_ok(periodic_run(0.0, 0.0, 0.0, &pk));
  assert_int_equal(periodic_run(0.0, 0.005, 0.0, &pk), FLAPFE_ENOCONV);
  assert_true(pk.change < 0.01 && pk.change > 1e-3);
}

/* A 2 Hz tip force on the cantilever (quasi-static: f1 = 85 Hz) whose offset
 * B exp(-t / tau) decays by 10 % a cycle: peaks 1 + B 0.9^c (N), a transient
 * of exactly geometric decay. */
typedef struct ring_load {
  size_t tip;
  double kick;
} ring_load;

static int ringing(double t, const double *q, const double *v, size_t n, double *f, void *user) {
  (void) q, (void) v;
  const ring_load *r = user;
  const double tau = 0.5 / log(1.0 / 0.9);
  for (size_t i = 0; i < n; ++i) f[i] = 0.0;
  f[r->tip] = sin(2 * 3.14159265358979323846 * 2.0 * t) + r->kick * exp(-t / tau);
  return 0;
}

static double ringing_run(double kick, double tol, flapfe_cycle_peaks *pk) {
  flapfe_mesh *me = test_plate(0.1, 0.02, 4, 1, 1e-3, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model(me);
  ring_load r = {0, kick};
  assert_ok(flapfe_model_dof_index(mo, test_node_at(me, 0.1, 0.0), FLAPFE_DOF_W, &r.tip));
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.rayleigh_stiff = 0.5 / (3.14159265358979323846 * 85.0); /* no ringing (pins 11, 12) */
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &io, &it));
  assert_ok(flapfe_integrator_add_load(it, ringing, 0, &r, NULL));
  flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
  po.period = 0.5, po.steps_per_cycle = 400, po.tol = tol, po.max_cycles = 60;
  *pk = (flapfe_cycle_peaks) FLAPFE_CYCLE_PEAKS_INIT;
  assert_ok(flapfe_integrator_run_periodic(it, &po, NULL, NULL, pk));
  flapfe_integrator_free(it);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
  return pk->total[2];
}

/* 10. run_periodic's trend test: a decaying transient whose change has
 * fallen below tol but whose geometric rest (change r / (1 - r), r = 0.9:
 * nine times the change) has not is not yet periodic; the cycle returned is
 * within about tol of the steady one (1 N, quasi-static: its dynamic
 * amplification (2 / 85)^2 = 6e-4), where a test on the change alone returns
 * one about 9 tol off (B 0.9^c = 0.09 when the change B 0.1 0.9^c is 0.01). */
static void periodic_waits_for_a_decaying_transient(void **state) {
  (void) state;
  flapfe_cycle_peaks pk;
  const double tol = 0.01, steady = 1.0, got = ringing_run(1.0, tol, &pk);
  print_message("steady Fz %.6f N; with the kick %.6f after %zu cycles (change %.2e, rest %.2e)\n",
                steady, got, pk.cycles, pk.change, pk.remaining);
  assert_true(pk.remaining <= tol);
  assert_true(fabs(got / steady - 1.0) <= 1.5 * tol);
}

/* 3. The panel's support plane fits both slopes when its supports are not
 * symmetric (sum dx dy != 0): a thin panel (0.1 mm) supported by the root
 * clamp (x = 0) and a thick strip along its top edge (1 mm, y = 0.05..0.06),
 * an L of supports; a rigid tilt w = 0.002 + 0.05 x - 0.03 y has no bulge.
 * Kills the two "panel plane: cross term" mutants. */
static void panel_plane_with_asymmetric_supports(void **state) {
  (void) state;
  double x[7], y[7];
  for (int i = 0; i < 7; ++i) x[i] = y[i] = 0.01 * i;
  flapfe_material *al = NULL;
  flapfe_mesh *mesh = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 2700.0, &al));
  assert_ok(flapfe_mesh_create_grid(x, 7, y, 7, NULL, 0, &mesh));
  for (size_t e = 0; e < 36; ++e)
    assert_ok(flapfe_mesh_set_section(mesh, e, al, e / 6 == 5 ? 1e-3 : 1e-4, 0.0));
  assert_ok(flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0.0, 1e-9, NULL));
  flapfe_model *mo = test_model(mesh);
  const size_t n = flapfe_model_dof_count(mo);
  double *q = calloc(n, 8);
  for (size_t v = 0; v < 49; ++v) {
    double p[2];
    size_t i;
    assert_ok(flapfe_mesh_node_xy(mesh, v, p));
    assert_ok(flapfe_model_dof_index(mo, v, FLAPFE_DOF_W, &i));
    q[i] = 0.002 + 0.05 * p[0] - 0.03 * p[1];
  }
  flapfe_deflection_measures m = {sizeof m, 0, 0, 0, 0, 0, 0};
  assert_ok(flapfe_model_deflection_measures(mo, q, &m));
  print_message("tilt: panel ratio %.3e\n", m.panel_ratio);
  assert_near(m.panel_ratio, 0.0, 1e-9); /* round-off of w ~ 1e-3 over h = 1e-4 */
  free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  flapfe_material_free(al);
}

/* A blade-element plate wing 0.1 x 0.03 m (pitch axis on its leading edge,
 * y = 0) in a chordwise stream of 5 m/s (air moving towards +y, meeting the
 * leading edge), at rest or pitching at omega_x. */
static flapfe_aero *be_wing(flapfe_model **mo, flapfe_mesh **me) {
  *me = test_plate(0.1, 0.03, 4, 3, 0.5e-3, 70e9, 0.3, 2700.0, 1);
  *mo = test_model(*me);
  assert_ok(flapfe_model_setup_rotation(*mo, FLAPFE_STIFFENING_MEMBRANE));
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  o.free_stream[1] = 5.0;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(*mo, &o, &ae));
  return ae;
}

/* 5. The strip normal tilts with the elastic pitch: the plate twisted leading
 * edge up (w = -phi y, slope 0.1: the trailing edge down) in the stream meets
 * it at alpha = atan 0.1 and is pushed up; the force across the stream (the
 * normal force along the tilted normal and the reported chordwise force
 * along the tilted chord together) is the lift, F_z = 1/2 rho U^2 S C_L(alpha)
 * of the Dickinson fit, to round-off. Kills "strip normal: tilt sign". */
static void pitched_plate_in_a_stream(void **state) {
  (void) state;
  flapfe_mesh *me;
  flapfe_model *mo;
  flapfe_aero *ae = be_wing(&mo, &me);
  const size_t n = flapfe_model_dof_count(mo);
  double *q = calloc(n, 8);
  const double phi = 0.1;
  for (size_t v = 0; v < flapfe_mesh_node_count(me); ++v) {
    double p[2];
    size_t iw, iy;
    assert_ok(flapfe_mesh_node_xy(me, v, p));
    assert_ok(flapfe_model_dof_index(mo, v, FLAPFE_DOF_W, &iw));
    assert_ok(flapfe_model_dof_index(mo, v, FLAPFE_DOF_WY, &iy));
    q[iw] = -phi * p[1], q[iy] = -phi;
  }
  flapfe_aero_loads L = FLAPFE_AERO_LOADS_INIT;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, NULL, q, NULL, NULL, NULL, 0, NULL, &L));
  double cl, cd;
  assert_ok(flapfe_aero_fit_coefficients(FLAPFE_FIT_DICKINSON, atan(phi), &cl, &cd));
  const double ref = 0.5 * 1.225 * 25.0 * 0.1 * 0.03 * cl;
  print_message("F_z %.6g N, closed form %.6g N\n", L.force[2], ref);
  assert_true(L.force[2] > 0.0);
  assert_near(L.force[2] / ref, 1.0, 1e-12);
  free(q);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* 6. The reported air power has its pitch-rate term: the flat wing pitching
 * at omega_x = 2 rad/s about its leading edge (the body x axis) in the stream
 * moves at omega_x y, so the air works on it at omega_x times its moment
 * about x (every force normal to the flat plate: M_x = sum y F_z), to
 * round-off; without the term the power would be 0. Kills "air power:
 * pitch-rate term dropped". */
static void air_power_of_a_pitching_wing(void **state) {
  (void) state;
  flapfe_mesh *me;
  flapfe_model *mo;
  flapfe_aero *ae = be_wing(&mo, &me);
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0, s.omega[0] = 2.0;
  flapfe_aero_loads L = FLAPFE_AERO_LOADS_INIT;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, NULL, 0, NULL, &L));
  print_message("power %.6g W, omega_x M_x %.6g W\n", L.power, 2.0 * L.moment[0]);
  assert_true(fabs(L.power) > 1e-6);
  assert_near(L.power, 2.0 * L.moment[0], 1e-12 * fabs(L.power));
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* 9. The adaptive stepper retries a step whose iteration does not converge
 * at a quarter of it: a von Karman strip under a sudden tip load (50 N/m,
 * bending it to 0.5 rad) with Newton held to 4 passes, started with a 10 ms
 * step that cannot converge, reaches 10 ms in shorter steps. Kills
 * "adaptive: a non-converging step ends the call". */
static void adaptive_retries_a_non_converging_step(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.1, 0.05, 4, 2, 0.5e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model_geometry(me, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  double *p = calloc(n + 1, 8);
  const double e[3] = {0.0, 0.0, 50.0};
  assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 0.1, 1e-9, e, p, n));
  p[n] = INFINITY; /* always on */
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.max_load_iter = 4;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, &io, &it));
  assert_ok(flapfe_integrator_add_load(it, const_load, 0, p, NULL));
  /* (under the controller a step does not cut itself back: its calls choose) */
  flapfe_step_control c = FLAPFE_STEP_CONTROL_INIT;
  c.rtol = 1e-2, c.dt_init = 1e-2;
  flapfe_step_stats s = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_advance_adaptive(it, 1e-2, &c, &s));
  print_message("%zu steps, %zu rejected, smallest %.3g s, slope %.3f rad\n", s.steps, s.rejected,
                s.min_dt, s.max_slope);
  assert_true(s.steps > 1 && s.min_dt <= 0.25 * 1e-2 * (1 + 1e-12));
  assert_near(flapfe_integrator_time(it), 1e-2, 1e-15);
  flapfe_integrator_free(it);
  free(p);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* 13. The block-split eigen-solve (eig_split.c: in-plane and bending apart,
 * the ARPACK path) refuses an operator that couples them: the tangent of a
 * von Karman plate bent statically (a tip load of 20 N/m on a 0.1 m square,
 * 0.5 mm: its membrane forces couple w to u, v) has, by ARPACK, the modes
 * the LAPACK band solver finds, to the eigen-solvers' tolerance. Kills
 * "split solve of a coupled tangent". Skipped without ARPACK. */
static void split_solve_refuses_a_coupled_tangent(void **state) {
  (void) state;
  if (!flapfe_modal_arpack_available()) skip();
  flapfe_mesh *me = test_plate(0.1, 0.1, 8, 6, 5e-4, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model_geometry(me, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  double *f = calloc(n, 8), *q = calloc(n, 8);
  const double p[3] = {0.0, 0.0, 20.0};
  assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 0.1, 1e-9, p, f, n));
  assert_ok(flapfe_static_solve(mo, f, NULL, NULL, NULL, q, NULL));
  double hz[2][4];
  for (int k = 0; k < 2; ++k) {
    flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
    o.n_modes = 4, o.method = k ? FLAPFE_EIG_ARPACK : FLAPFE_EIG_LAPACK_BAND;
    flapfe_modal *md = NULL;
    assert_ok(flapfe_modal_create(mo, &o, &md));
    assert_ok(flapfe_modal_solve_tangent(md, q, n, NULL));
    for (size_t i = 0; i < 4; ++i) assert_ok(flapfe_modal_frequency(md, i, &hz[k][i]));
    flapfe_modal_free(md);
  }
  print_message("tangent modes: band %.6f %.6f %.6f %.6f, ARPACK %.6f %.6f %.6f %.6f Hz\n",
                hz[0][0], hz[0][1], hz[0][2], hz[0][3], hz[1][0], hz[1][1], hz[1][2], hz[1][3]);
  for (size_t i = 0; i < 4; ++i) assert_near(hz[1][i] / hz[0][i], 1.0, 1e-8);
  free(f), free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(static_halvings_are_counted),
      cmocka_unit_test(deflection_ratio_over_the_longer_side),
      cmocka_unit_test(range_flag_latches),
      cmocka_unit_test(stability_frequency_is_the_damped_one),
      cmocka_unit_test(periodic_reads_moments_and_trends),
      cmocka_unit_test(periodic_waits_for_a_decaying_transient),
      cmocka_unit_test(panel_plane_with_asymmetric_supports),
      cmocka_unit_test(pitched_plate_in_a_stream),
      cmocka_unit_test(air_power_of_a_pitching_wing),
      cmocka_unit_test(adaptive_retries_a_non_converging_step),
      cmocka_unit_test(split_solve_refuses_a_coupled_tangent),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
