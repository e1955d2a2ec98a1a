/* Material handle and sections: closed-form Q and A, B, D, and refusals. */
#include "test_util.h"

static void isotropic_q_matches_closed_form(void **state) {
  (void)state;
  flapfe_material *m = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000.0, &m));
  double q[9], rho;
  assert_ok(flapfe_material_q(m, q));
  assert_ok(flapfe_material_density(m, &rho));
  const double c = 70e9 / (1 - 0.09);
  /* Exact formulas, so only round-off separates the values. */
  assert_rel(q[0], c, 1e-15);
  assert_rel(q[4], c, 1e-15);
  assert_rel(q[1], 0.3 * c, 1e-15);
  assert_rel(q[3], 0.3 * c, 1e-15);
  assert_rel(q[8], 70e9 / 2.6, 1e-15); /* G = E/(2(1+nu)) */
  assert_true(q[2] == 0 && q[5] == 0 && q[6] == 0 && q[7] == 0);
  assert_true(rho == 3000.0);
  flapfe_material_free(m);
}

static void orthotropic_q_and_symmetry(void **state) {
  (void)state;
  flapfe_material *m = NULL;
  assert_ok(flapfe_material_create_orthotropic(140e9, 10e9, 0.3, 5e9, 1600, &m));
  double q[9];
  assert_ok(flapfe_material_q(m, q));
  const double nu21 = 0.3 * 10e9 / 140e9, den = 1 - 0.3 * nu21;
  assert_rel(q[0], 140e9 / den, 1e-15);
  assert_rel(q[4], 10e9 / den, 1e-15);
  assert_rel(q[1], 0.3 * 10e9 / den, 1e-15);
  assert_rel(q[3], nu21 * 140e9 / den, 1e-14); /* Maxwell-Betti symmetry */
  assert_rel(q[8], 5e9, 1e-15);
  flapfe_material_free(m);
}

static void section_abd_closed_form(void **state) {
  (void)state;
  flapfe_material *m = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000.0, &m));
  double q[9], A[9], B[9], D[9], rh;
  assert_ok(flapfe_material_q(m, q));
  const double h = 0.0025, z0 = 0.001;
  assert_ok(flapfe_section_abd(m, h, 0.0, A, B, D, &rh));
  assert_rel(A[0], q[0] * h, 1e-15);
  assert_true(B[0] == 0.0 && B[4] == 0.0);
  assert_rel(D[0], q[0] * h * h * h / 12, 1e-15); /* E h^3 / (12 (1 - nu^2)) */
  assert_rel(rh, 7.5, 1e-15);
  /* Offset layer: B = Q h z0, D = Q (h^3/12 + h z0^2) (parallel axes). */
  assert_ok(flapfe_section_abd(m, h, z0, A, B, D, NULL));
  assert_rel(B[0], q[0] * h * z0, 1e-15);
  assert_rel(D[4], q[4] * (h * h * h / 12 + h * z0 * z0), 1e-15);
  flapfe_material_free(m);
}

static void bad_values_are_refused_with_their_name(void **state) {
  (void)state;
  flapfe_material *m = (flapfe_material *)&m; /* must be reset to NULL */
  assert_fails(flapfe_material_create_isotropic(0.0, 0.3, 1.0, &m),
               FLAPFE_EMATERIAL, "E = 0");
  assert_null(m);
  assert_fails(flapfe_material_create_isotropic(-1e9, 0.3, 1.0, &m),
               FLAPFE_EMATERIAL, "E = -1e+09");
  assert_fails(flapfe_material_create_isotropic(NAN, 0.3, 1.0, &m),
               FLAPFE_EMATERIAL, "not finite");
  assert_fails(flapfe_material_create_isotropic(1e9, 0.5, 1.0, &m),
               FLAPFE_EMATERIAL, "nu = 0.5");
  assert_fails(flapfe_material_create_isotropic(1e9, -1.0, 1.0, &m),
               FLAPFE_EMATERIAL, "nu = -1");
  assert_fails(flapfe_material_create_isotropic(1e9, NAN, 1.0, &m),
               FLAPFE_EMATERIAL, "nu = nan");
  assert_fails(flapfe_material_create_isotropic(1e9, 0.3, 0.0, &m),
               FLAPFE_EMATERIAL, "rho = 0");
  assert_fails(flapfe_material_create_isotropic(1e9, 0.3, INFINITY, &m),
               FLAPFE_EMATERIAL, "rho = inf");
  assert_fails(flapfe_material_create_orthotropic(1e9, 1e9, 0.3, -1.0, 1.0, &m),
               FLAPFE_EMATERIAL, "G12 = -1");
  /* nu12 = 2 with E1 = E2: nu12 nu21 = 4 >= 1, Q indefinite. */
  assert_fails(flapfe_material_create_orthotropic(1e9, 1e9, 2.0, 1e8, 1.0, &m),
               FLAPFE_EMATERIAL, "not positive definite");
  assert_null(m);
  assert_fails(flapfe_material_create_isotropic(1e9, 0.3, 1.0, NULL), FLAPFE_EINVAL,
               "out");
  assert_ok(flapfe_material_create_isotropic(1e9, 0.3, 1.0, &m));
  assert_fails(flapfe_section_abd(m, 0.0, 0.0, NULL, NULL, NULL, NULL),
               FLAPFE_EMATERIAL, "h = 0");
  assert_fails(flapfe_section_abd(m, 1e-3, NAN, NULL, NULL, NULL, NULL),
               FLAPFE_EMATERIAL, "offset");
  assert_fails(flapfe_material_q(NULL, (double[9]){0}), FLAPFE_EINVAL, "mat");
  flapfe_material_free(m);
  flapfe_material_free(NULL); /* accepted */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(isotropic_q_matches_closed_form),
      cmocka_unit_test(orthotropic_q_and_symmetry),
      cmocka_unit_test(section_abd_closed_form),
      cmocka_unit_test(bad_values_are_refused_with_their_name),
  };
  return cmocka_run_group_tests_name("material", tests, NULL, NULL);
}
