/*
 * Modal analysis against published plate and beam tables
 * (../shared/reference/README.md sections 1-3), the identities of the
 * eigenvectors, the agreement of the three back ends, and the error paths.
 */
#include "test_util.h"

static const double PI = 3.14159265358979323846;

static flapfe_modal *solve(const flapfe_model *mo, size_t k, int method) {
  flapfe_modal *md = test_modes(mo, k, method);
  assert_int_equal(flapfe_modal_count(md), k);
  return md;
}

static double freq(const flapfe_modal *md, size_t i) {
  double f;
  assert_ok(flapfe_modal_frequency(md, i, &f));
  return f;
}

/* Reference section 1: thin-plate (Rayleigh-Ritz, converged) frequencies of
 * the Table 1 plate. Tolerance 0.1 %, as the issue asks; the BFS element is
 * conforming and converges from above, so a 16 x 8 mesh is well inside. */
static const double THIN[5] = {2.0003, 8.6088, 12.4659, 28.0202, 34.9831};
static const flapfe_mode_kind KIND[5] = {
    FLAPFE_MODE_SPANWISE_BENDING, FLAPFE_MODE_TORSION, FLAPFE_MODE_SPANWISE_BENDING,
    FLAPFE_MODE_TORSION, FLAPFE_MODE_SPANWISE_BENDING};

static void table1_plate_matches_thin_plate_reference(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 16, 8, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(m);
  flapfe_modal *md = solve(mo, 5, FLAPFE_EIG_AUTO);
  for (size_t i = 0; i < 5; ++i) {
    assert_rel(freq(md, i), THIN[i], 1e-3);
    flapfe_mode_kind k;
    assert_ok(flapfe_modal_kind(md, i, &k, NULL));
    assert_int_equal(k, KIND[i]);
  }
  size_t order = 0;
  flapfe_mode_kind k;
  assert_ok(flapfe_modal_kind(md, 4, &k, &order));
  assert_int_equal(order, 3); /* the fifth mode is the 3rd spanwise bending */
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

static void table1_convergence_order(void **state) {
  (void)state;
  /* Observed order p = log2(e_h / e_{h/2}) of the frequency error against
   * the next-finer mesh (the reference has only 5 digits). Printed for the
   * record. The conforming BFS element converges monotonically from above;
   * a smooth solution would give h^4, but the stress singularities at the
   * two clamped-free corners limit the rate to about h^2 (observed 2.0-3.1),
   * so the assertion is monotone convergence at a rate above 1.5. */
  double f[4][5];
  const size_t nx[4] = {4, 8, 16, 32};
  for (int r = 0; r < 4; ++r) {
    flapfe_mesh *m = test_plate(1.0, 0.5, nx[r], nx[r] / 2, 0.0025, 70e9, 0.3, 3000, 1);
    flapfe_model *mo = test_model(m);
    flapfe_modal *md = solve(mo, 5, FLAPFE_EIG_AUTO);
    for (int i = 0; i < 5; ++i) f[r][i] = freq(md, (size_t)i);
    flapfe_modal_free(md);
    flapfe_model_free(mo);
    flapfe_mesh_free(m);
  }
  printf("    observed convergence order (meshes 4x2 -> 8x4 -> 16x8, vs 32x16):\n");
  for (int i = 0; i < 5; ++i) {
    const double e0 = f[0][i] - f[3][i], e1 = f[1][i] - f[3][i], e2 = f[2][i] - f[3][i];
    const double p1 = log2(e0 / e1), p2 = log2(e1 / e2);
    printf("    mode %d: f(32x16) = %.6f Hz, p = %.2f, %.2f\n", i + 1, f[3][i], p1, p2);
    assert_true(e1 > 0 && e2 > 0); /* monotone from above */
    assert_true(p1 > 1.5 && p2 > 1.5);
  }
}

/* Reference section 2: square C-F-F-F plate, nu = 0.3, converged Ritz values
 * of lambda = omega a^2 sqrt(rho h / D) (Leissa 1973). 0.1 %. */
static void square_cantilever_matches_leissa(void **state) {
  (void)state;
  const double conv[5] = {3.4710, 8.5064, 21.284, 27.199, 30.955};
  const double E = 70e9, nu = 0.3, rho = 3000, h = 0.01, a = 1.0;
  flapfe_mesh *m = test_plate(a, a, 16, 16, h, E, nu, rho, 1);
  flapfe_model *mo = test_model(m);
  flapfe_modal *md = solve(mo, 5, FLAPFE_EIG_AUTO);
  const double D = E * h * h * h / (12 * (1 - nu * nu));
  for (size_t i = 0; i < 5; ++i) {
    const double lam = 2 * PI * freq(md, i) * a * a * sqrt(rho * h / D);
    char name[96];
    snprintf(name, sizeof name, "square C-F-F-F plate, frequency parameter of mode %zu", i + 1);
    assert_rel_v(name, "Leissa (1973), converged Ritz values", lam, conv[i], 1e-3);
  }
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Reference section 3, gamma = 0: a narrow plate (b/L = 0.05) with nu = 0 is
 * an Euler-Bernoulli cantilever with EI = E b h^3 / 12; lambda = 3.5160 and
 * 22.0345. 0.2 % (plate vs beam: the tolerance). */
static void narrow_plate_is_an_euler_bernoulli_beam(void **state) {
  (void)state;
  const double L = 1.0, b = 0.05, h = 0.002, E = 70e9, rho = 3000;
  flapfe_mesh *m = test_plate(L, b, 40, 2, h, E, 0.0, rho, 1);
  flapfe_model *mo = test_model(m);
  flapfe_modal *md = solve(mo, 4, FLAPFE_EIG_AUTO);
  const double s = L * L * sqrt(rho * h / (E * h * h * h / 12));
  const double eb[2] = {3.5160, 22.0345};
  size_t found = 0;
  for (size_t i = 0; i < 4 && found < 2; ++i) {
    flapfe_mode_kind k;
    assert_ok(flapfe_modal_kind(md, i, &k, NULL));
    if (k != FLAPFE_MODE_SPANWISE_BENDING) continue;
    assert_rel(2 * PI * freq(md, i) * s, eb[found], 2e-3);
    ++found;
  }
  assert_int_equal(found, 2);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* A free plate has six rigid-body modes (3 in-plane, 3 out-of-plane), then
 * elastic ones; both back ends agree. */
static void free_plate_has_six_rigid_modes(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 12, 6, 0.0025, 70e9, 0.3, 3000, 0);
  flapfe_model *mo = test_model(m);
  int methods[2] = {FLAPFE_EIG_LAPACK_BAND, FLAPFE_EIG_ARPACK};
  double first_elastic[2] = {0, 0};
  for (int t = 0; t < 2; ++t) {
    if (methods[t] == FLAPFE_EIG_ARPACK && !flapfe_modal_arpack_available()) continue;
    flapfe_modal *md = solve(mo, 8, methods[t]);
    /* Rigid modes: |lambda| tiny against the first elastic one (~ 2e4). */
    for (size_t i = 0; i < 6; ++i) {
      double lam;
      flapfe_modal_eigenvalue(md, i, &lam);
      assert_true(fabs(lam) < 1e-6 * 2e4);
      flapfe_mode_kind k;
      assert_ok(flapfe_modal_kind(md, i, &k, NULL));
      assert_int_equal(k, FLAPFE_MODE_RIGID);
    }
    first_elastic[t] = freq(md, 6);
    assert_true(first_elastic[t] > 5.0);
    flapfe_modal_free(md);
  }
  if (flapfe_modal_arpack_available())
    assert_rel(first_elastic[1], first_elastic[0], 1e-9);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Eigenvectors: phi^T M phi = I and phi^T K phi = diag(lambda) (phi vanishes
 * on the clamped DOFs, so the penalty does not enter). The three back ends
 * give the same frequencies (1e-9: all solve to near machine precision) and
 * the same shapes up to sign (MAC > 1 - 1e-9). */
static void back_ends_agree_and_modes_are_orthonormal(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 12, 6, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(m);
  const size_t n = flapfe_model_dof_count(mo), k = 6;
  double *phi = malloc(3 * k * n * sizeof *phi), *t = malloc(n * sizeof *t);
  double lam[3][6];
  const int methods[3] = {FLAPFE_EIG_LAPACK_BAND, FLAPFE_EIG_LAPACK_DENSE,
                          FLAPFE_EIG_ARPACK};
  const int nm = flapfe_modal_arpack_available() ? 3 : 2;
  for (int t3 = 0; t3 < nm; ++t3) {
    flapfe_modal *md = solve(mo, k, methods[t3]);
    assert_int_equal(flapfe_modal_method_used(md), methods[t3]);
    for (size_t i = 0; i < k; ++i) {
      assert_ok(flapfe_modal_eigenvalue(md, i, &lam[t3][i]));
      assert_ok(flapfe_modal_shape(md, i, phi + (t3 * k + i) * n, n));
    }
    flapfe_modal_free(md);
  }
  for (size_t i = 0; i < k; ++i)
    for (size_t j = 0; j < k; ++j) {
      const double *pi = phi + i * n, *pj = phi + j * n;
      double mij = 0.0, kij = 0.0;
      assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, pj, t));
      for (size_t r = 0; r < n; ++r) mij += pi[r] * t[r];
      assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_STIFFNESS, pj, t));
      for (size_t r = 0; r < n; ++r) kij += pi[r] * t[r];
      assert_near(mij, i == j ? 1.0 : 0.0, 1e-10);
      assert_near(kij, i == j ? lam[0][i] : 0.0, 1e-8 * lam[0][k - 1]);
    }
  /* dsbgvx and dsygvx reduce the whole pencil: their absolute eigenvalue
   * error is ~ eps * lambda_max, with lambda_max ~ max K_ii / M_ii. ARPACK's
   * shift-invert is accurate relative to each lambda. Allow 100 eps lambda_max. */
  const double lmax = test_lambda_max(mo);
  for (int t3 = 1; t3 < nm; ++t3)
    for (size_t i = 0; i < k; ++i) {
      assert_near(lam[t3][i], lam[0][i], 100 * 2.2e-16 * lmax);
      const double *a = phi + i * n, *b = phi + (t3 * k + i) * n;
      assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, b, t));
      double ab = 0.0;
      for (size_t r = 0; r < n; ++r) ab += a[r] * t[r];
      assert_true(ab * ab > 1.0 - 1e-9); /* MAC with unit modal masses */
    }
  free(phi);
  free(t);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* The two factors of the ARPACK path (banded LAPACK, sparse CHOLMOD) give
 * the same modes: at rest and rotating (K + K_G + K_ww from its band). Both
 * are exact factorisations of the same K - sigma M, so the eigenvalues agree
 * to ARPACK's tolerance relative to each (1e-12 asked; 1e-10 allowed). */
static void band_and_sparse_factors_agree(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 16, 8, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(m);
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  o.n_modes = 6, o.method = FLAPFE_EIG_ARPACK, o.factor = FLAPFE_FACTOR_CHOLMOD;
  flapfe_modal *md = NULL;
  if (!flapfe_modal_arpack_available()) {
    skip();
  }
  if (!flapfe_modal_cholmod_available()) {
    assert_fails(flapfe_modal_create(mo, &o, &md), FLAPFE_EUNSUPPORTED, "CHOLMOD");
    assert_null(md);
    flapfe_model_free(mo);
    flapfe_mesh_free(m);
    return;
  }
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0;
  s.omega[1] = 20.0;
  double lam[2][2][6];
  for (int rot = 0; rot < 2; ++rot)
    for (int f = 0; f < 2; ++f) {
      o.factor = f ? FLAPFE_FACTOR_CHOLMOD : FLAPFE_FACTOR_BAND;
      assert_ok(flapfe_modal_create(mo, &o, &md));
      if (rot) {
        assert_ok(flapfe_model_set_state(mo, &s));
        assert_ok(flapfe_modal_solve_rotating(md));
      } else {
        assert_ok(flapfe_modal_solve(md));
      }
      assert_int_equal(flapfe_modal_factor_used(md), o.factor);
      for (size_t i = 0; i < 6; ++i) assert_ok(flapfe_modal_eigenvalue(md, i, &lam[rot][f][i]));
      flapfe_modal_free(md);
    }
  for (int rot = 0; rot < 2; ++rot)
    for (size_t i = 0; i < 6; ++i) assert_rel(lam[rot][1][i], lam[rot][0][i], 1e-10);
  /* the rotation did change them (about y: flapwise stiffening) */
  assert_true(fabs(lam[1][0][0] / lam[0][0][0] - 1.0) > 1e-3);
  o.factor = 7;
  assert_fails(flapfe_modal_create(mo, &o, &md), FLAPFE_EINVAL, "factor");
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* A strip [0, 1] x [0, 0.04] clamped at x = 0, 40 x 2 elements, thickness h,
 * mid-plane at z = off. */
static flapfe_model *strip_model(double h, double off, flapfe_mesh **mesh) {
  double x[41], y[3] = {0.0, 0.02, 0.04};
  for (int i = 0; i <= 40; ++i) x[i] = i / 40.0;
  flapfe_material *m = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 2700, &m));
  assert_ok(flapfe_mesh_create_grid(x, 41, y, 3, NULL, 0, mesh));
  assert_ok(flapfe_mesh_set_section(*mesh, FLAPFE_ALL_ELEMENTS, m, h, off));
  assert_ok(flapfe_mesh_clamp_line(*mesh, FLAPFE_AXIS_X, 0.0, 1e-12, NULL));
  flapfe_material_free(m);
  return test_model(*mesh);
}

/* The ARPACK path solves the in-plane (u, v) and bending blocks apart when
 * nothing couples them (src/solver/eig_split.c). Checked against the dense
 * LAPACK solve of the whole pencil (an independent back end) on the strip:
 * thin (h = B / 500: the in-plane modes lie far above, which the in-plane
 * block's definiteness check proves without solving it), thick (h = B / 2:
 * in-plane bending interleaves with flapwise bending, so the in-plane block
 * is solved and its modes merged in order) and the thick one off its
 * mid-plane (B != 0 couples the blocks: the whole pencil is solved). The
 * in-plane share of each mode (its mass-weighted u, v part) must agree too.
 * Tolerance as back_ends_agree: 100 eps lambda_max, the dense solve's
 * absolute error. */
static void split_solve_is_the_whole_pencils(void **state) {
  (void)state;
  if (!flapfe_modal_arpack_available()) skip();
  const double hs[3] = {8e-5, 0.02, 0.02}, offs[3] = {0.0, 0.0, 0.004};
  const size_t k = 10;
  for (int c = 0; c < 3; ++c) {
    flapfe_mesh *me = NULL;
    flapfe_model *mo = strip_model(hs[c], offs[c], &me);
    const size_t n = flapfe_model_dof_count(mo);
    double *phi = malloc(n * sizeof *phi), *t = malloc(n * sizeof *t);
    double lam[2][10], share[2][10];
    const int methods[2] = {FLAPFE_EIG_ARPACK, FLAPFE_EIG_LAPACK_DENSE};
    for (int w = 0; w < 2; ++w) {
      flapfe_modal *md = solve(mo, k, methods[w]);
      for (size_t i = 0; i < k; ++i) {
        assert_ok(flapfe_modal_eigenvalue(md, i, &lam[w][i]));
        assert_ok(flapfe_modal_shape(md, i, phi, n));
        assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, phi, t));
        double ip = 0.0;
        for (size_t r = 0; r < n; ++r) ip += r % 6 < 2 ? phi[r] * t[r] : 0.0;
        share[w][i] = ip;
      }
      flapfe_modal_free(md);
    }
    const double lmax = test_lambda_max(mo);
    size_t inplane = 0;
    for (size_t i = 0; i < k; ++i) {
      assert_near(lam[0][i], lam[1][i], 100 * 2.2e-16 * lmax + 1e-10 * lam[1][i]);
      assert_near(share[0][i], share[1][i], 1e-6);
      inplane += share[0][i] > 0.5;
    }
    if (c == 0) assert_int_equal(inplane, 0);
    else assert_true(inplane >= 2); /* the case that needs the in-plane block */
    free(phi), free(t);
    flapfe_model_free(mo);
    flapfe_mesh_free(me);
  }
}

/* AUTO picks CHOLMOD for a large factorised system (n kd^2 >= 3e10; test_util.h)
 * when no host allocator is set (in
 * this process none is; tests/test_alloc_faults.c checks the other side). */
static void auto_factor_picks_cholmod_when_large(void **state) {
  (void)state;
  if (test_sanitized() || !flapfe_modal_cholmod_available() || !flapfe_modal_arpack_available())
    skip();
  assert_int_equal(test_auto_factor_of_large_plate(), FLAPFE_FACTOR_CHOLMOD);
}

static void vtk_output(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 4, 2, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(m);
  flapfe_modal *md = solve(mo, 3, FLAPFE_EIG_AUTO);
  const char *path = "test_modal_out.vtk";
  assert_ok(flapfe_modal_write_vtk(md, path));
  FILE *fp = fopen(path, "r");
  assert_non_null(fp);
  char buf[65536];
  const size_t len = fread(buf, 1, sizeof buf - 1, fp);
  buf[len] = '\0';
  fclose(fp);
  assert_non_null(strstr(buf, "POINTS 15 double"));
  assert_non_null(strstr(buf, "CELLS 8 40"));
  assert_non_null(strstr(buf, "VECTORS mode_1_"));
  assert_non_null(strstr(buf, "VECTORS mode_3_"));
  remove(path);
  assert_fails(flapfe_modal_write_vtk(md, "/nonexistent-dir/x.vtk"), FLAPFE_EIO,
               "cannot open");
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

static void modal_error_paths(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 8, 4, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = NULL;
  assert_ok(flapfe_model_create(m, NULL, &mo));
  flapfe_modal *md = (flapfe_modal *)&md;
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  o.n_modes = 0;
  assert_fails(flapfe_modal_create(mo, &o, &md), FLAPFE_EINVAL, "n_modes = 0");
  assert_null(md);
  o.n_modes = 1000;
  assert_fails(flapfe_modal_create(mo, &o, &md), FLAPFE_EINVAL, "n_modes = 1000");
  flapfe_modal_options_init(&o, sizeof o);
  o.method = 9;
  assert_fails(flapfe_modal_create(mo, &o, &md), FLAPFE_EINVAL, "unknown method 9");
  flapfe_modal_options_init(&o, sizeof o);
  o.use_shift = 1, o.shift = NAN;
  assert_fails(flapfe_modal_create(mo, &o, &md), FLAPFE_EINVAL, "shift");
  flapfe_modal_options_init(&o, sizeof o);
  o.struct_size = 1;
  assert_fails(flapfe_modal_create(mo, &o, &md), FLAPFE_EINVAL, "struct_size = 1");
  assert_fails(flapfe_modal_create(NULL, NULL, &md), FLAPFE_EINVAL, "model");
  assert_ok(flapfe_modal_create(mo, NULL, &md));
  double f, phi[4];
  assert_fails(flapfe_modal_solve(md), FLAPFE_ESTATE, "not assembled");
  assert_fails(flapfe_modal_frequency(md, 0, &f), FLAPFE_ESTATE, "no modes");
  assert_ok(flapfe_model_assemble(mo));
  assert_ok(flapfe_modal_solve(md));
  assert_fails(flapfe_modal_frequency(md, 10, &f), FLAPFE_ERANGE, "mode 10 >= 10");
  assert_fails(flapfe_modal_shape(md, 0, phi, 4), FLAPFE_EINVAL, "len = 4");
  flapfe_modal_free(md);
  if (flapfe_modal_arpack_available()) {
    /* A shift above the lowest eigenvalue makes K - sigma M indefinite. */
    flapfe_modal_options_init(&o, sizeof o);
    o.method = FLAPFE_EIG_ARPACK, o.use_shift = 1, o.shift = 1e4, o.n_modes = 3;
    assert_ok(flapfe_modal_create(mo, &o, &md));
    assert_fails(flapfe_modal_solve(md), FLAPFE_ELAPACK, "not positive definite");
    assert_int_equal(flapfe_modal_count(md), 0);
    flapfe_modal_free(md);
  } else {
    flapfe_modal_options_init(&o, sizeof o);
    o.method = FLAPFE_EIG_ARPACK;
    assert_fails(flapfe_modal_create(mo, &o, &md), FLAPFE_EUNSUPPORTED, "ARPACK");
  }
  flapfe_modal_free(NULL);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(table1_plate_matches_thin_plate_reference),
      cmocka_unit_test(table1_convergence_order),
      cmocka_unit_test(square_cantilever_matches_leissa),
      cmocka_unit_test(narrow_plate_is_an_euler_bernoulli_beam),
      cmocka_unit_test(free_plate_has_six_rigid_modes),
      cmocka_unit_test(back_ends_agree_and_modes_are_orthonormal),
      cmocka_unit_test(band_and_sparse_factors_agree),
      cmocka_unit_test(split_solve_is_the_whole_pencils),
      cmocka_unit_test(auto_factor_picks_cholmod_when_large),
      cmocka_unit_test(vtk_output),
      cmocka_unit_test(modal_error_paths),
  };
  return cmocka_run_group_tests_name("modal", tests, NULL, NULL);
}
