/*
 * Hinge offsets (flapfe_kinematics_create_mounted).
 *  - Closed forms: a constant flap rate Omega about an axis a distance e
 *    inboard of the root gives the root the velocity (0, 0, -Omega e) and the
 *    centripetal acceleration (-Omega^2 e, 0, 0) in body axes; a constant
 *    pitch rate about an axis at y_p gives a0 = beta'^2 (0, y_p, 0) (towards
 *    the axis) and v0 = beta' y_p (0, 0, -1)... measured against these to 1e-12.
 *  - Equivalence (the proof that every term sees the offsets): a plate on
 *    [0, L] x [0, c] mounted with its flap axis at x = -e and its pitch axis
 *    at y = y_p moves exactly as the same plate meshed at [e, L + e] x [-y_p,
 *    c - y_p] under the plain motion about the origin: after 60 steps with
 *    blade-element air and membrane stiffening the tip deflection and all six
 *    root-load components about the hinge agree to 1e-8 relative (the two
 *    runs differ only in round-off; a mounting term with a wrong sign or
 *    missing changes the loads by percents).
 *  - Refusals.
 */
#include "test_util.h"

#define PI 3.14159265358979323846

typedef struct rates {
  double theta_rate, beta_rate;
} rates;

static int const_rates(double t, flapfe_flap_pitch *o, void *user) {
  const rates *r = user;
  memset(o, 0, sizeof *o);
  o->theta = r->theta_rate * t, o->theta_dot = r->theta_rate;
  o->beta = r->beta_rate * t, o->beta_dot = r->beta_rate;
  return 0;
}

static void test_closed_forms(void **state) {
  (void)state;
  rates r = {7.0, 0.0};
  flapfe_kinematics *base = NULL, *k = NULL;
  assert_ok(flapfe_kinematics_create_flap_pitch(const_rates, &r, NULL, &base));
  const double e = 0.02;
  flapfe_mounting m = {sizeof(flapfe_mounting), {-e, 0.0}, 0.0};
  assert_ok(flapfe_kinematics_create_mounted(base, &m, &k));
  flapfe_rigid_state s;
  for (int j = 0; j < 5; ++j) {
    assert_ok(flapfe_kinematics_eval(k, 0.031 * j, &s));
    assert_near(s.v0[0], 0.0, 1e-14);
    assert_near(s.v0[1], 0.0, 1e-14);
    assert_near(s.v0[2], -r.theta_rate * e, 1e-14);
    assert_near(s.a0[0], -r.theta_rate * r.theta_rate * e, 1e-12);
    assert_near(s.a0[1], 0.0, 1e-12);
    assert_near(s.a0[2], 0.0, 1e-12);
    double h[3];
    assert_ok(flapfe_kinematics_hinge_point(k, 0.031 * j, h));
    assert_near(h[0], -e, 1e-15);
    assert_near(h[1], 0.0, 1e-15);
    assert_near(h[2], 0.0, 1e-15);
  }
  flapfe_kinematics_free(k);
  /* pitch about y = y_p at a constant rate */
  r.theta_rate = 0.0, r.beta_rate = 11.0;
  const double yp = 0.015;
  m.flap_axis[0] = 0.0, m.flap_axis[1] = yp, m.pitch_axis_y = yp;
  assert_ok(flapfe_kinematics_create_mounted(base, &m, &k));
  for (int j = 0; j < 5; ++j) {
    assert_ok(flapfe_kinematics_eval(k, 0.017 * j, &s));
    assert_near(s.a0[0], 0.0, 1e-12);
    assert_near(s.a0[1], r.beta_rate * r.beta_rate * yp, 1e-12);
    assert_near(s.a0[2], 0.0, 1e-12);
    assert_near(s.v0[1], 0.0, 1e-14);
    assert_near(s.v0[2], -r.beta_rate * yp, 1e-14);
  }
  flapfe_mounting back = FLAPFE_MOUNTING_INIT;
  assert_ok(flapfe_kinematics_mounting(k, &back));
  assert_near(back.pitch_axis_y, yp, 0.0);
  /* an output struct: a newer host's size is kept, its extra bytes untouched */
  struct {
    flapfe_mounting now;
    double later;
  } big;
  big.now.struct_size = sizeof big, big.later = 42.0;
  assert_ok(flapfe_kinematics_mounting(k, &big.now));
  assert_int_equal(big.now.struct_size, sizeof big);
  assert_true(big.later == 42.0 && big.now.pitch_axis_y == yp);
  flapfe_flap_pitch a;
  assert_ok(flapfe_kinematics_angles(k, 0.1, &a)); /* the base's angles */
  assert_near(a.beta, 1.1, 1e-15);
  flapfe_kinematics_free(k);
  flapfe_kinematics_free(base);
}

typedef struct run_out {
  double tip, loads[6], summed[6];
} run_out;

static void run(double x0, double y0, int mounted, double e, double yp, run_out *o) {
  const double L = 0.1, c = 0.04;
  double x[11], y[5];
  for (int i = 0; i <= 10; ++i) x[i] = x0 + L * i / 10.0;
  for (int j = 0; j <= 4; ++j) y[j] = y0 + c * j / 4.0;
  flapfe_material *mat = NULL;
  flapfe_mesh *mesh = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 2700, &mat));
  assert_ok(flapfe_mesh_create_grid(x, 11, y, 5, NULL, 0, &mesh));
  assert_ok(flapfe_mesh_set_section(mesh, FLAPFE_ALL_ELEMENTS, mat, 0.5e-3, 0.0));
  assert_ok(flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, x0, 1e-12, NULL));
  flapfe_model *mo = test_model(mesh);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  flapfe_blade_element_options bo = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  bo.pitch_axis = mounted ? yp : 0.0;
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, &bo, &ae));
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 20.0, 0.5, 0.0, 0.0, 0.4, PI / 2, 0.0};
  flapfe_kinematics *base = NULL, *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &base));
  if (mounted) {
    const flapfe_mounting m = {sizeof(flapfe_mounting), {-e, yp}, yp};
    assert_ok(flapfe_kinematics_create_mounted(base, &m, &k));
  }
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.rayleigh_mass = 5.0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, mounted ? k : base, ae, &io, &it));
  for (int s = 0; s < 60; ++s) assert_ok(flapfe_integrator_step(it, 1.0 / (20.0 * 200)));
  const size_t n = flapfe_model_dof_count(mo);
  double *q = malloc(n * sizeof *q), d[3];
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  assert_ok(flapfe_model_probe(mo, q, x0 + L, y0 + c, d));
  o->tip = d[2];
  flapfe_root_loads rl = FLAPFE_ROOT_LOADS_INIT;
  assert_ok(flapfe_integrator_root_loads(it, NULL, &rl)); /* about the hinge */
  memcpy(o->loads, rl.total, sizeof o->loads);
  memcpy(o->summed, rl.summed, sizeof o->summed);
  free(q);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k), flapfe_kinematics_free(base);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  flapfe_material_free(mat);
}

static void test_equivalent_to_a_shifted_mesh(void **state) {
  (void)state;
  const double e = 0.012, yp = 0.01;
  run_out a, b;
  run(0.0, 0.0, 1, e, yp, &a);  /* the mesh at the root, the axes off it */
  run(e, -yp, 0, 0.0, 0.0, &b); /* the mesh moved, the axes through the origin */
  assert_rel(a.tip, b.tip, 1e-8);
  double F = 0, M = 0;
  for (int k = 0; k < 3; ++k) F = fmax(F, fabs(b.loads[k])), M = fmax(M, fabs(b.loads[3 + k]));
  for (int k = 0; k < 3; ++k) {
    assert_near(a.loads[k], b.loads[k], 1e-8 * F);
    assert_near(a.loads[3 + k], b.loads[3 + k], 1e-8 * M);
    assert_near(a.summed[k], b.summed[k], 1e-8 * F);
    assert_near(a.summed[3 + k], b.summed[3 + k], 1e-8 * M);
  }
  /* and the offsets matter: the plain motion on the unshifted mesh differs */
  run_out c;
  run(0.0, 0.0, 0, 0.0, 0.0, &c);
  assert_true(fabs(c.loads[2] - b.loads[2]) > 1e-2 * F);
}

static int general(double t, flapfe_rigid_state *s, void *user) {
  (void)t, (void)user;
  s->R[0] = s->R[4] = s->R[8] = 1.0;
  return 0;
}

static void test_refusals(void **state) {
  (void)state;
  flapfe_kinematics *g = NULL, *base = NULL, *k = NULL, *k2 = NULL;
  flapfe_mounting m = {sizeof(flapfe_mounting), {-0.01, 0.0}, 0.0};
  assert_ok(flapfe_kinematics_create_rigid(general, NULL, NULL, &g));
  assert_fails(flapfe_kinematics_create_mounted(g, &m, &k), FLAPFE_EUNSUPPORTED, "flap/pitch");
  assert_null(k);
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 10.0, 0.5, 0.0, 0.0, 0.3, 0.0, 0.0};
  assert_ok(flapfe_kinematics_create_harmonic(&h, &base));
  m.pitch_axis_y = NAN;
  assert_fails(flapfe_kinematics_create_mounted(base, &m, &k), FLAPFE_EINVAL, "finite");
  m.pitch_axis_y = 0.0, m.struct_size = 4;
  assert_fails(flapfe_kinematics_create_mounted(base, &m, &k), FLAPFE_EINVAL, "struct_size");
  m.struct_size = sizeof m;
  assert_ok(flapfe_kinematics_create_mounted(base, &m, &k));
  assert_fails(flapfe_kinematics_create_mounted(k, &m, &k2), FLAPFE_EINVAL, "mounted already");
  assert_fails(flapfe_kinematics_create_ramped(k, 0.1, &k2), FLAPFE_EUNSUPPORTED, "ramp the angles");
  flapfe_mounting out = FLAPFE_MOUNTING_INIT;
  assert_fails(flapfe_kinematics_mounting(base, &out), FLAPFE_ESTATE, "not mounted");
  double p[3] = {1, 1, 1};
  assert_ok(flapfe_kinematics_hinge_point(base, 0.0, p));
  assert_true(p[0] == 0.0 && p[1] == 0.0 && p[2] == 0.0);
  /* the blade-element pitch axis must be the mounting's */
  m.pitch_axis_y = 0.01;
  flapfe_kinematics *k3 = NULL;
  assert_ok(flapfe_kinematics_create_mounted(base, &m, &k3));
  flapfe_mesh *mesh = test_plate(0.1, 0.04, 4, 2, 0.5e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(mesh);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, NULL, &ae));
  flapfe_integrator *it = NULL;
  assert_fails(flapfe_integrator_create(mo, k3, ae, NULL, &it), FLAPFE_EINVAL,
               "mounting's pitch axis");
  assert_null(it);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  flapfe_kinematics_free(k3), flapfe_kinematics_free(k), flapfe_kinematics_free(base);
  flapfe_kinematics_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_closed_forms),
      cmocka_unit_test(test_equivalent_to_a_shifted_mesh),
      cmocka_unit_test(test_refusals),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
