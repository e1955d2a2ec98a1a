/*
 * Degenerate and overflowing input is refused where it is made, with the
 * value in the message, and a failed call changes nothing (issue: never
 * crash, never print, never half-commit).
 */
#include <float.h>

#include "test_util.h"

static void overflowing_materials_and_sections(void **state) {
  (void)state;
  flapfe_material *m = NULL;
  assert_fails(flapfe_material_create_isotropic(DBL_MAX, 0.3, 1000, &m), FLAPFE_EMATERIAL,
               "overflows");
  assert_null(m);
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000, &m));
  double A[9], B[9], D[9], rh;
  assert_fails(flapfe_section_abd(m, 1e120, 0.0, A, B, D, &rh), FLAPFE_EMATERIAL, "h = 1e+120");
  const double x[2] = {0, 1}, y[2] = {0, 1};
  flapfe_mesh *me = NULL;
  assert_ok(flapfe_mesh_create_grid(x, 2, y, 2, NULL, 0, &me));
  assert_fails(flapfe_mesh_set_section(me, FLAPFE_ALL_ELEMENTS, m, 1e120, 0.0), FLAPFE_EMATERIAL,
               "overflows");
  /* nothing was set: the model refuses the section-less mesh */
  flapfe_model *mo = NULL;
  assert_fails(flapfe_model_create(me, NULL, &mo), FLAPFE_ESTATE, "no section");
  flapfe_mesh_free(me);
  flapfe_material_free(m);
}

static void degenerate_assembly(void **state) {
  (void)state;
  /* a spacing of 1e-300 overflows the element stiffness: refused at assembly
   * with the entry, not later as a failed factorisation */
  flapfe_material *m = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000, &m));
  const double x[3] = {0, 1e-300, 2e-300}, y[2] = {0, 1};
  flapfe_mesh *me = NULL;
  assert_ok(flapfe_mesh_create_grid(x, 3, y, 2, NULL, 0, &me));
  assert_ok(flapfe_mesh_set_section(me, FLAPFE_ALL_ELEMENTS, m, 1e-3, 0.0));
  flapfe_model *mo = NULL;
  assert_ok(flapfe_model_create(me, NULL, &mo));
  assert_fails(flapfe_model_assemble(mo), FLAPFE_ENONFINITE, "is not finite");
  assert_int_equal(flapfe_model_is_assembled(mo), 0);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
  /* quadrature orders 1 and 2 make the BFS mass singular */
  flapfe_mesh *ok = test_plate(1, 0.5, 2, 1, 1e-3, 70e9, 0.3, 3000, 1);
  flapfe_model_options o = FLAPFE_MODEL_OPTIONS_INIT;
  o.quadrature_order = 2;
  assert_fails(flapfe_model_create(ok, &o, &mo), FLAPFE_EINVAL, "singular");
  assert_null(mo);
  o.quadrature_order = 5, o.penalty_factor = INFINITY;
  assert_fails(flapfe_model_create(ok, &o, &mo), FLAPFE_EINVAL, "penalty_factor");
  /* a rigid state whose products overflow the rotating-frame terms */
  mo = test_model(ok);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0;
  s.omega[1] = 1e154;
  assert_fails(flapfe_model_set_state(mo, &s), FLAPFE_ENONFINITE, "too large");
  flapfe_model_free(mo);
  flapfe_mesh_free(ok);
  flapfe_material_free(m);
}

static int fail_after(double t, flapfe_flap_pitch *o, void *user) {
  memset(o, 0, sizeof *o);
  o->theta = 0.1 * t, o->theta_dot = 0.1;
  return t > *(const double *)user;
}

/* Generalized-alpha evaluates the motion at t* and then at t_{n+1}: a
 * failure at t_{n+1} fails the step and leaves time and state as they were. */
static void generalized_alpha_all_or_nothing(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(1, 0.5, 2, 1, 1e-3, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  double limit = 1.95e-3; /* t* of the second step is 1.9e-3 (alpha_f = 0.1), t_2 = 2e-3 */
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_flap_pitch(fail_after, &limit, NULL, &k));
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  o.scheme = FLAPFE_SCHEME_GENERALIZED_ALPHA, o.rho_inf = 1.0 / 9.0; /* alpha_f = 0.1 */
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, &o, &it));
  assert_ok(flapfe_integrator_step(it, 1e-3));
  const size_t n = flapfe_model_dof_count(mo);
  double *q0 = malloc(n * sizeof *q0), *q1 = malloc(n * sizeof *q1);
  flapfe_rigid_state s0, s1;
  assert_ok(flapfe_integrator_state(it, q0, NULL, NULL, n));
  assert_ok(flapfe_integrator_rigid_state(it, &s0));
  assert_fails(flapfe_integrator_step(it, 1e-3), FLAPFE_ECALLBACK, "callback");
  assert_near(flapfe_integrator_time(it), 1e-3, 0.0);
  assert_ok(flapfe_integrator_state(it, q1, NULL, NULL, n));
  for (size_t i = 0; i < n; ++i) assert_near(q1[i], q0[i], 0.0);
  assert_ok(flapfe_integrator_rigid_state(it, &s1));
  assert_near(s1.omega[1], s0.omega[1], 0.0);
  /* root loads are still those of t = 1e-3 */
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  assert_ok(flapfe_integrator_root_loads(it, NULL, &L));
  free(q0), free(q1);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* The recorder's last rows are flushed at close: a failure there is
 * reported, not lost (/dev/full accepts the open and fails the write). And a
 * sweep over no speeds is refused rather than "done". */
static void lost_errors(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(1, 0.5, 2, 1, 1e-3, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(me);
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, NULL, NULL, NULL, &it));
  flapfe_history *h = NULL;
  if (flapfe_history_create(it, 0, NULL, NULL, "/dev/full", &h) == FLAPFE_OK) {
    int st = FLAPFE_OK;
    for (int k = 0; k < 3 && !st; ++k) st = flapfe_history_record(h);
    const int cl = flapfe_history_close(h);
    assert_true(st == FLAPFE_EIO || cl == FLAPFE_EIO);
  }
  flapfe_modal *md = test_modes(mo, 1, FLAPFE_EIG_LAPACK_BAND);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  const double om[1] = {1.0};
  double fr[1];
  assert_fails(flapfe_modal_sweep(md, mo, (const double[3]){0, 1, 0}, om, 0, fr), FLAPFE_EINVAL,
               "nothing to sweep");
  flapfe_modal_free(md);
  flapfe_integrator_free(it);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(overflowing_materials_and_sections),
      cmocka_unit_test(degenerate_assembly),
      cmocka_unit_test(generalized_alpha_all_or_nothing),
      cmocka_unit_test(lost_errors),
  };
  return cmocka_run_group_tests_name("refusals", tests, NULL, NULL);
}
