/*
 * BFS element (pure functions of src/element, compiled into this test):
 * quadrature exactness, interpolation identities, rigid-body modes, mass;
 * and, through the public API, the patch tests on a non-uniform grid.
 */
#include <lapacke.h>

#include "test_util.h"
#include "../src/element/element.h"

static void gauss_rules_are_exact(void **state) {
  (void)state;
  /* An n-point Gauss-Legendre rule integrates x^p exactly for p <= 2n - 1. */
  for (unsigned n = 1; n <= FLAPFE_GAUSS_MAX; ++n) {
    flapfe_gauss g;
    assert_int_equal(flapfe__gauss_legendre(n, &g), 0);
    for (unsigned p = 0; p <= 2 * n - 1; ++p) {
      double s = 0.0;
      for (unsigned i = 0; i < n; ++i) s += g.w[i] * pow(g.x[i], p);
      const double exact = p % 2 ? 0.0 : 2.0 / (p + 1);
      assert_near(s, exact, 1e-14);
    }
  }
  flapfe_gauss g;
  assert_int_equal(flapfe__gauss_legendre(0, &g), -1);
  assert_int_equal(flapfe__gauss_legendre(FLAPFE_GAUSS_MAX + 1, &g), -1);
}

/* Nodal interpolation: function 4k+j carries quantity j of node k. */
static void shape_functions_are_nodal(void **state) {
  (void)state;
  const double a = 0.3, b = 0.17;
  const double S[4] = {0, 1, 1, 0}, T[4] = {0, 0, 1, 1};
  for (int k = 0; k < 4; ++k) {
    flapfe_bfs_point p;
    flapfe__bfs_eval(a, b, S[k], T[k], &p);
    for (int f = 0; f < 16; ++f) {
      const int node = f / 4, q = f % 4;
      const double one = node == k ? 1.0 : 0.0;
      assert_near(p.nw[f], q == 0 ? one : 0.0, 1e-15);
      assert_near(p.nw_x[f], q == 1 ? one : 0.0, 1e-14);
      assert_near(p.nw_y[f], q == 2 ? one : 0.0, 1e-14);
      assert_near(p.nw_xy[f], q == 3 ? one : 0.0, 1e-13);
    }
    for (int l = 0; l < 4; ++l) assert_near(p.nu[l], l == k ? 1.0 : 0.0, 1e-15);
  }
}

/* The bicubic space holds x^i y^j, i, j <= 3, exactly (nodal values of the
 * field reproduce it everywhere inside). */
static void bicubic_fields_are_reproduced(void **state) {
  (void)state;
  const double a = 0.3, b = 0.17, X[4] = {0, a, a, 0}, Y[4] = {0, 0, b, b};
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; j <= 3; ++j) {
      double q[16];
      for (int k = 0; k < 4; ++k) {
        const double x = X[k], y = Y[k];
        q[4 * k + 0] = pow(x, i) * pow(y, j);
        q[4 * k + 1] = i ? i * pow(x, i - 1) * pow(y, j) : 0.0;
        q[4 * k + 2] = j ? j * pow(x, i) * pow(y, j - 1) : 0.0;
        q[4 * k + 3] = i && j ? i * j * pow(x, i - 1) * pow(y, j - 1) : 0.0;
      }
      flapfe_bfs_point p;
      flapfe__bfs_eval(a, b, 0.37, 0.71, &p);
      double w = 0.0, wxx = 0.0;
      for (int f = 0; f < 16; ++f) w += p.nw[f] * q[f], wxx += p.nw_xx[f] * q[f];
      const double x = 0.37 * a, y = 0.71 * b;
      assert_near(w, pow(x, i) * pow(y, j), 1e-15);
      assert_near(wxx, i >= 2 ? i * (i - 1) * pow(x, i - 2) * pow(y, j) : 0.0, 1e-12);
    }
}

static void section_coupled(double A[9], double B[9], double D[9]) {
  /* Orthotropic layer offset from the reference plane (B != 0), thick enough
   * against the element size (h^2/12 ~ a^2/10) that membrane and bending
   * eigenvalues share a scale and a zero mode cannot hide among small ones.
   * The count of zero-energy modes is algebraic: it does not depend on h. */
  const double E1 = 140e9, E2 = 10e9, nu = 0.3, G = 5e9, h = 0.2, z0 = 0.05;
  const double nu21 = nu * E2 / E1, den = 1 - nu * nu21;
  const double q[9] = {E1 / den, nu * E2 / den, 0, nu * E2 / den, E2 / den, 0, 0, 0, G};
  flapfe__section_from_q(q, h, z0, A, B, D);
}

static void stiffness_has_exactly_six_rigid_modes(void **state) {
  (void)state;
  double A[9], B[9], D[9], K[576], w[24];
  section_coupled(A, B, D);
  flapfe_gauss g;
  flapfe__gauss_legendre(5, &g);
  flapfe__bfs_stiffness(0.3, 0.17, A, B, D, &g, K);
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 24; ++j) assert_true(K[i + 24 * j] == K[j + 24 * i]);
  assert_int_equal(LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'L', 24, K, 24, w), 0);
  const double top = w[23];
  /* Three in-plane (2 translations, rotation) and three bending (w = 1, x, y)
   * zero-energy modes, no more: the 7th eigenvalue is a genuine stiffness. */
  for (int i = 0; i < 6; ++i) assert_true(fabs(w[i]) < 1e-13 * top);
  printf("    element K eigenvalues / max: 6th %.2e, 7th %.2e\n", w[5] / top,
         w[6] / top);
  /* Slopes and twist carry other units than displacements, which spreads the
   * nonzero spectrum over ~6 decades (7th ~ 1e-6 max here); the zero modes
   * sit at round-off (~1e-16). Require a gap of more than five decades. */
  assert_true(w[6] > 1e-8 * top);
}

static void mass_is_spd_and_carries_the_element_mass(void **state) {
  (void)state;
  double M[576], L[576];
  flapfe_gauss g;
  flapfe__gauss_legendre(5, &g);
  const double a = 0.3, b = 0.17, rh = 7.5;
  flapfe__bfs_mass(a, b, rh, &g, M);
  memcpy(L, M, sizeof L);
  assert_int_equal(LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', 24, L, 24), 0);
  /* Rigid translation along x, y, z: q^T M q = rho h a b. */
  for (int d = 0; d < 3; ++d) {
    double q[24] = {0};
    for (int k = 0; k < 4; ++k) q[6 * k + d] = 1.0;
    double s = 0.0;
    for (int i = 0; i < 24; ++i)
      for (int j = 0; j < 24; ++j) s += q[i] * M[i + 24 * j] * q[j];
    assert_rel(s, rh * a * b, 1e-14);
  }
}

/* ---- patch tests through the public API -------------------------------- */

typedef struct patch {
  flapfe_mesh *mesh;
  flapfe_model *model;
  double A[9], B[9], D[9], area;
} patch;

static void patch_build(patch *p, double offset) {
  /* Deliberately non-uniform spacing. */
  const double x[5] = {0.0, 0.13, 0.4, 0.47, 1.0}, y[4] = {0.0, 0.05, 0.31, 0.5};
  flapfe_material *m = NULL;
  assert_ok(flapfe_material_create_orthotropic(140e9, 10e9, 0.3, 5e9, 1600, &m));
  assert_ok(flapfe_mesh_create_grid(x, 5, y, 4, NULL, 0, &p->mesh));
  assert_ok(flapfe_mesh_set_section(p->mesh, FLAPFE_ALL_ELEMENTS, m, 2e-3, offset));
  assert_ok(flapfe_section_abd(m, 2e-3, offset, p->A, p->B, p->D, NULL));
  flapfe_material_free(m);
  p->model = test_model(p->mesh);
  p->area = 0.5;
}

/* Field: u = e0 x + g y, v = e1 y, w = -(k0 x^2 + k1 y^2)/2 - k2 x y / 2 ...
 * generalised strains (eps_xx, eps_yy, gamma_xy, kappa_xx, kappa_yy, kappa_xy)
 * = (e0, e1, g, k0, k1, k2) with kappa = (-w_xx, -w_yy, -2 w_xy). */
static void patch_field(const patch *p, const double s[6], double *q) {
  const size_t nn = flapfe_mesh_node_count(p->mesh);
  for (size_t n = 0; n < nn; ++n) {
    double xy[2];
    flapfe_mesh_node_xy(p->mesh, n, xy);
    const double x = xy[0], y = xy[1];
    const double val[6] = {
        s[0] * x + s[2] * y, s[1] * y,
        -0.5 * s[3] * x * x - 0.5 * s[4] * y * y - 0.5 * s[5] * x * y,
        -s[3] * x - 0.5 * s[5] * y, -s[4] * y - 0.5 * s[5] * x, -0.5 * s[5]};
    for (int d = 0; d < 6; ++d) {
      size_t g;
      flapfe_model_dof_index(p->model, n, (flapfe_dof)d, &g);
      q[g] = val[d];
    }
  }
}

static void run_patch(double offset, const double s[6]) {
  patch p;
  patch_build(&p, offset);
  const size_t n = flapfe_model_dof_count(p.model);
  double *q = calloc(n, sizeof *q), *r = calloc(n, sizeof *r);
  patch_field(&p, s, q);
  assert_ok(flapfe_model_matvec(p.model, FLAPFE_MATRIX_STIFFNESS, q, r));
  /* Energy: 1/2 q^T K q = 1/2 s^T C s * area exactly (constant strain). */
  double e = 0.0;
  for (size_t i = 0; i < n; ++i) e += 0.5 * q[i] * r[i];
  double C[36];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      C[i + 6 * j] = p.A[i + 3 * j];
      C[i + 6 * (j + 3)] = C[(j + 3) + 6 * i] = p.B[i + 3 * j];
      C[(i + 3) + 6 * (j + 3)] = p.D[i + 3 * j];
    }
  double ref = 0.0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) ref += 0.5 * s[i] * C[i + 6 * j] * s[j];
  ref *= p.area;
  /* Quadrature of polynomial integrands is exact: only round-off remains. */
  assert_rel(e, ref, 1e-11);
  /* Interior nodes carry no force: the constant field is in equilibrium. */
  double rmax = 0.0;
  for (size_t i = 0; i < n; ++i) rmax = fmax(rmax, fabs(r[i]));
  const size_t nn = flapfe_mesh_node_count(p.mesh);
  for (size_t k = 0; k < nn; ++k) {
    double xy[2];
    flapfe_mesh_node_xy(p.mesh, k, xy);
    if (xy[0] == 0.0 || xy[0] == 1.0 || xy[1] == 0.0 || xy[1] == 0.5) continue;
    for (int d = 0; d < 6; ++d) {
      size_t g;
      flapfe_model_dof_index(p.model, k, (flapfe_dof)d, &g);
      assert_true(fabs(r[g]) <= 1e-10 * rmax);
    }
  }
  free(q);
  free(r);
  flapfe_model_free(p.model);
  flapfe_mesh_free(p.mesh);
}

static void patch_constant_membrane_strain(void **state) {
  (void)state;
  run_patch(0.0, (const double[6]){1e-3, -4e-4, 7e-4, 0, 0, 0});
}
static void patch_constant_curvature(void **state) {
  (void)state;
  run_patch(0.0, (const double[6]){0, 0, 0, 0.3, -0.2, 0});
}
static void patch_constant_twist(void **state) {
  (void)state;
  run_patch(0.0, (const double[6]){0, 0, 0, 0, 0, 0.4});
}
static void patch_coupled_section(void **state) {
  (void)state; /* offset layer: B != 0 couples membrane strain and curvature */
  run_patch(3e-4, (const double[6]){1e-3, -4e-4, 7e-4, 0.3, -0.2, 0.4});
}

/* Geometric stiffness patch test: a constant membrane resultant tensor N
 * (Nxx, Nyy, Nxy) and a linear w = al x + be y give
 * q^T K_G q = int (Nxx al^2 + 2 Nxy al be + Nyy be^2) dA = (...) a b exactly;
 * and K_G q = 0 for w = const. Each resultant is tested on its own. */
static void geometric_stiffness_patch(void **state) {
  (void)state;
  const double a = 0.3, b = 0.17;
  flapfe_gauss rule;
  assert_int_equal(flapfe__gauss_legendre(5, &rule), 0);
  const double Ns[4][3] = {{2.0, 0, 0}, {0, 3.0, 0}, {0, 0, 1.5}, {1.1, -0.7, 0.4}};
  for (int c = 0; c < 4; ++c) {
    double nres[3 * 25], kg[256];
    for (int p = 0; p < 25; ++p)
      for (int k = 0; k < 3; ++k) nres[3 * p + k] = Ns[c][k];
    flapfe__bfs_geometric(a, b, &rule, nres, kg);
    const double al = 0.8, be = -1.3;
    double q[16];
    const double xy[4][2] = {{0, 0}, {a, 0}, {a, b}, {0, b}};
    for (int k = 0; k < 4; ++k) {
      q[4 * k] = al * xy[k][0] + be * xy[k][1], q[4 * k + 1] = al, q[4 * k + 2] = be, q[4 * k + 3] = 0;
    }
    double e = 0.0;
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 16; ++j) e += q[i] * kg[i + 16 * j] * q[j];
    const double ref = (Ns[c][0] * al * al + 2 * Ns[c][2] * al * be + Ns[c][1] * be * be) * a * b;
    assert_near(e, ref, 1e-13 * (fabs(ref) + a * b));
    /* a constant w does not strain: K_G has it in its null space */
    double q1[16] = {0};
    for (int k = 0; k < 4; ++k) q1[4 * k] = 1.0;
    for (int i = 0; i < 16; ++i) {
      double r = 0;
      for (int j = 0; j < 16; ++j) r += kg[i + 16 * j] * q1[j];
      assert_near(r, 0.0, 1e-13);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(gauss_rules_are_exact),
      cmocka_unit_test(shape_functions_are_nodal),
      cmocka_unit_test(bicubic_fields_are_reproduced),
      cmocka_unit_test(stiffness_has_exactly_six_rigid_modes),
      cmocka_unit_test(mass_is_spd_and_carries_the_element_mass),
      cmocka_unit_test(patch_constant_membrane_strain),
      cmocka_unit_test(patch_constant_curvature),
      cmocka_unit_test(patch_constant_twist),
      cmocka_unit_test(patch_coupled_section),
      cmocka_unit_test(geometric_stiffness_patch),
  };
  return cmocka_run_group_tests_name("element", tests, NULL, NULL);
}
