/*
 * Rotating-frame terms and dynamic stiffening against the rotating
 * Euler-Bernoulli cantilever tables (../shared/reference/README.md section 3),
 * the identities of the bases (symmetry, skew-symmetry, sign, total loads) and
 * the error paths.
 */
#include "test_util.h"

/* Reference section 3 (Hodges & Rutkowski 1981; Wright et al. 1982). */
static const double GAM[] = {0, 1, 2, 3, 4, 5, 6, 8, 10};
static const double FLAP1[] = {3.5160, 3.6816, 4.1373, 4.7973, 5.5850, 6.4495, 7.3604, 9.2568, 11.2023};
static const double FLAP2[] = {22.0345, 22.1810, 22.6149, 23.3203, 24.2734, 25.4461, 26.8091, 29.9954, 33.6404};
static const double CHORD1[] = {3.5160, 3.5432, 3.6218, 3.7435, 3.8977, 4.0739, 4.2632, 4.6571, 5.0490};
static const double CHORD2[] = {22.0345, 22.1585, 22.5263, 23.1265, 23.9415, 24.9500, 26.1290, 28.9089, 32.1197};

/* Narrow plate L = 1 m, b = 0.05 m (b/L = 0.05), nu = 0: a beam with
 * EI = E b h^3 / 12, rho A = rho b h; gamma = Omega sqrt(rho A L^4 / EI). */
static const double L = 1.0, Bw = 0.05, H = 0.002, E = 70e9, RHO = 3000;

static double beam_scale(void) { return sqrt(12 * RHO / (E * H * H)) * L * L; }

static flapfe_model *narrow(flapfe_stiffening method) {
  flapfe_mesh *m = test_plate(L, Bw, 40, 2, H, E, 0.0, RHO, 1);
  flapfe_model *mo = test_model(m);
  flapfe_mesh_free(m);
  assert_ok(flapfe_model_setup_rotation(mo, method));
  return mo;
}

static void set_rate(flapfe_model *mo, int axis, double w) {
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.omega[axis] = w;
  assert_ok(flapfe_model_set_state(mo, &s));
}

/* First two spanwise-bending lambdas at rate gamma about `axis`. */
static void bending_lambdas(flapfe_model *mo, flapfe_modal *md, int axis, double gamma,
                            double lam[2]) {
  const double s = beam_scale();
  set_rate(mo, axis, gamma / s);
  assert_ok(flapfe_modal_solve_rotating(md));
  size_t found = 0;
  for (size_t i = 0; i < flapfe_modal_count(md) && found < 2; ++i) {
    flapfe_mode_kind k;
    assert_ok(flapfe_modal_kind(md, i, &k, NULL));
    if (k != FLAPFE_MODE_SPANWISE_BENDING) continue;
    double ev;
    assert_ok(flapfe_modal_eigenvalue(md, i, &ev));
    lam[found++] = copysign(sqrt(fabs(ev)), ev) * s;
  }
  assert_int_equal(found, 2);
}

/* 0.5 %: the tolerance; the 40 x 2 plate itself is within 0.2 % of
 * the beam at rest (test_modal) and the stiffening adds no approximation for
 * a narrow nu = 0 strip. */
static void narrow_plate_matches_beam_tables(void **state) {
  (void)state;
  const flapfe_stiffening methods[2] = {FLAPFE_STIFFENING_STRIP, FLAPFE_STIFFENING_MEMBRANE};
  for (int mth = 0; mth < 2; ++mth) {
    flapfe_model *mo = narrow(methods[mth]);
    flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
    o.n_modes = 4;
    flapfe_modal *md = NULL;
    assert_ok(flapfe_modal_create(mo, &o, &md));
    for (size_t g = 0; g < sizeof GAM / sizeof GAM[0]; ++g) {
      double lam[2];
      bending_lambdas(mo, md, 2, GAM[g], lam); /* about z: flapwise */
      char nm[4][128];
      const char *how = mth ? "membrane" : "strip";
      snprintf(nm[0], 128, "rotating beam (%s), gamma %g, flapwise mode 1", how, GAM[g]);
      snprintf(nm[1], 128, "rotating beam (%s), gamma %g, flapwise mode 2", how, GAM[g]);
      snprintf(nm[2], 128, "rotating beam (%s), gamma %g, chordwise mode 1", how, GAM[g]);
      snprintf(nm[3], 128, "rotating beam (%s), gamma %g, chordwise mode 2", how, GAM[g]);
      const char *src = "Hodges & Rutkowski (1981), Wright et al. (1982)";
      assert_rel_v(nm[0], src, lam[0], FLAP1[g], 5e-3);
      assert_rel_v(nm[1], src, lam[1], FLAP2[g], 5e-3);
      bending_lambdas(mo, md, 1, GAM[g], lam); /* about y: chordwise */
      assert_rel_v(nm[2], src, lam[0], CHORD1[g], 5e-3);
      assert_rel_v(nm[3], src, lam[1], CHORD2[g], 5e-3);
    }
    flapfe_modal_free(md);
    flapfe_model_free(mo);
  }
}

/* Without stiffening: about z the bending modes do not see the rotation (the
 * softening acts on u, v only); about y, K_ww = -Omega^2 (S_xx + S_zz) and M
 * does not couple u with w, so lambda(Omega) = lambda(0) - Omega^2 exactly:
 * only round-off of the eigen-solve remains. Shift-invert (ARPACK) resolves
 * lambda to a tolerance relative to its distance from the shift, itself about
 * lambda(0) + Omega^2 about either axis (the shift follows the spin), hence
 * 1e-9 of that (measured up to 1.5e-9 lambda(0) about z, 1e-9 lambda(0) before
 * the in-plane / bending split of 0.7.1); the LAPACK band path (a build
 * without ARPACK) has an absolute error of ~eps lambda_max, hence 100 eps
 * lambda_max on top. */
static void no_stiffening_softens_exactly(void **state) {
  (void)state;
  flapfe_model *mo = narrow(FLAPFE_STIFFENING_NONE);
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  o.n_modes = 3;
  flapfe_modal *md = NULL;
  assert_ok(flapfe_modal_create(mo, &o, &md));
  set_rate(mo, 2, 0.0);
  assert_ok(flapfe_modal_solve_rotating(md));
  const double band_err =
      flapfe_modal_method_used(md) == FLAPFE_EIG_ARPACK ? 0.0 : 100 * 2.2e-16 * test_lambda_max(mo);
  double l0[3];
  for (size_t i = 0; i < 3; ++i) assert_ok(flapfe_modal_eigenvalue(md, i, &l0[i]));
  const double s = beam_scale();
  for (double gam = 2; gam <= 10; gam += 4) {
    const double w = gam / s;
    set_rate(mo, 2, w);
    assert_ok(flapfe_modal_solve_rotating(md));
    for (size_t i = 0; i < 3; ++i) {
      double l;
      assert_ok(flapfe_modal_eigenvalue(md, i, &l));
      assert_near(l, l0[i], 1e-9 * (l0[i] + w * w) + band_err);
    }
    set_rate(mo, 1, w);
    assert_ok(flapfe_modal_solve_rotating(md)); /* indefinite beyond gamma 3.5 */
    for (size_t i = 0; i < 3; ++i) {
      double l;
      assert_ok(flapfe_modal_eigenvalue(md, i, &l));
      assert_near(l, l0[i] - w * w, 1e-9 * (l0[i] + w * w) + band_err);
    }
  }
  flapfe_modal_free(md);
  flapfe_model_free(mo);
}

/* Table 1 plate about y (the paper's flapping axis): the paper's strip
 * resultants and the consistent membrane solution agree within 0.5 % for the
 * first three modes up to 30 rad/s; both stiffen. */
static void table1_strip_and_membrane_agree(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 16, 8, 0.0025, 70e9, 0.3, 3000, 1);
  double f[2][4][3];
  const double speeds[4] = {0, 10, 20, 30}, axis[3] = {0, 1, 0};
  const flapfe_stiffening methods[2] = {FLAPFE_STIFFENING_STRIP, FLAPFE_STIFFENING_MEMBRANE};
  for (int mth = 0; mth < 2; ++mth) {
    flapfe_model *mo = test_model(m);
    assert_ok(flapfe_model_setup_rotation(mo, methods[mth]));
    flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
    o.n_modes = 3;
    flapfe_modal *md = NULL;
    assert_ok(flapfe_modal_create(mo, &o, &md));
    assert_ok(flapfe_modal_sweep(md, mo, axis, speeds, 4, &f[mth][0][0]));
    flapfe_modal_free(md);
    flapfe_model_free(mo);
  }
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < 3; ++i) {
      assert_rel(f[0][s][i], f[1][s][i], 5e-3);
      if (s > 0 && i == 0) assert_true(f[0][s][0] > f[0][s - 1][0]); /* stiffens */
    }
  flapfe_mesh_free(m);
}

/* Symmetry of the combined matrices (doc/theory.md, section 4): G and K_wd skew,
 * K_ww symmetric negative semi-definite, K_G symmetric; exact by
 * construction, so checked to the last bit (skew: a_ij == -a_ji). */
static void combined_matrices_have_their_symmetry(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(0.3, 0.2, 4, 3, 0.002, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(m);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  const double w[3] = {1.3, -2.1, 0.7}, wd[3] = {0.4, 0.9, -1.1}, a0[3] = {3, -1, 9.81};
  memcpy(s.omega, w, sizeof w), memcpy(s.omega_dot, wd, sizeof wd), memcpy(s.a0, a0, sizeof a0);
  assert_ok(flapfe_model_set_state(mo, &s));
  const size_t n = flapfe_model_dof_count(mo);
  size_t nnz;
  assert_ok(flapfe_model_export_csr(mo, FLAPFE_MATRIX_GYROSCOPIC, NULL, NULL, NULL, 0, &nnz));
  size_t *rp = malloc((n + 1) * sizeof *rp), *col = malloc(nnz * sizeof *col);
  double *v = malloc(nnz * sizeof *v);
  const flapfe_matrix which[5] = {FLAPFE_MATRIX_GYROSCOPIC, FLAPFE_MATRIX_EULER,
                                  FLAPFE_MATRIX_SPIN_SOFTENING, FLAPFE_MATRIX_GEOMETRIC,
                                  FLAPFE_MATRIX_ROTATING};
  for (int t = 0; t < 5; ++t) {
    const double sign = t < 2 ? -1.0 : 1.0;
    assert_ok(flapfe_model_export_csr(mo, which[t], rp, col, v, nnz, &nnz));
    double vmax = 0.0;
    for (size_t k = 0; k < nnz; ++k) vmax = fmax(vmax, fabs(v[k]));
    assert_true(vmax > 0.0);
    for (size_t i = 0; i < n; ++i)
      for (size_t k = rp[i]; k < rp[i + 1]; ++k) {
        size_t q = rp[col[k]];
        while (col[q] != i) ++q;
        if (v[q] != sign * v[k]) fail_msg("matrix %d: (%zu,%zu) %.17g vs %.17g", (int)which[t], i, col[k], v[k], v[q]);
      }
  }
  /* x^T K_ww x <= 0 for any x: [w x]^2 = w w^T - |w|^2 I <= 0. */
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
  for (int trial = 0; trial < 5; ++trial) {
    for (size_t i = 0; i < n; ++i) x[i] = sin(1.7 * (double)i + trial) + 0.3 * cos(0.3 * (double)i * trial);
    assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_SPIN_SOFTENING, x, y));
    double q = 0;
    for (size_t i = 0; i < n; ++i) q += x[i] * y[i];
    assert_true(q <= 1e-12);
  }
  free(rp), free(col), free(v), free(x), free(y);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Total inertial load: a rigid translation e_a as virtual displacement picks
 * the resultant force. About y at rate W: F_x = rho h W^2 int x dA
 * = rho h W^2 b L^2 / 2; a base acceleration a0 gives -m a0. Exact
 * (polynomial integrands), so 1e-12. */
static void inertial_load_resultants(void **state) {
  (void)state;
  const double Lp = 1.0, Bp = 0.5, h = 0.0025, rho = 3000, W = 3.0;
  flapfe_mesh *m = test_plate(Lp, Bp, 8, 4, h, 70e9, 0.3, rho, 1);
  flapfe_model *mo = test_model(m);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_NONE));
  const size_t n = flapfe_model_dof_count(mo);
  double *F = malloc(n * sizeof *F);
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.omega[1] = W;
  s.a0[2] = -9.81;
  assert_ok(flapfe_model_set_state(mo, &s));
  assert_ok(flapfe_model_inertial_load(mo, F, n));
  double fx = 0, fy = 0, fz = 0;
  for (size_t k = 0; k < flapfe_mesh_node_count(m); ++k) {
    size_t g;
    flapfe_model_dof_index(mo, k, FLAPFE_DOF_U, &g);
    fx += F[g], fy += F[g + 1], fz += F[g + 2];
  }
  const double rh = rho * h;
  assert_rel(fx, rh * W * W * Bp * Lp * Lp / 2, 1e-12);
  assert_near(fy, 0.0, 1e-12);
  assert_rel(fz, rh * Lp * Bp * 9.81, 1e-12);
  free(F);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Gyroscopic reduction: at rest it returns the real frequencies; rotating
 * about z, G couples only u and v, so the bending frequencies are those of
 * the non-gyroscopic solve and the system stays conservative (Re s ~ 0). */
static void gyroscopic_frequencies(void **state) {
  (void)state;
  flapfe_model *mo = narrow(FLAPFE_STIFFENING_STRIP);
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  o.n_modes = 6;
  flapfe_modal *md = NULL;
  assert_ok(flapfe_modal_create(mo, &o, &md));
  double hz[6], re;
  set_rate(mo, 2, 10.0);
  assert_ok(flapfe_modal_solve_rotating(md));
  assert_ok(flapfe_modal_gyroscopic(md, hz, 6, &re));
  double f0, f1;
  flapfe_modal_frequency(md, 0, &f0);
  flapfe_modal_frequency(md, 1, &f1);
  assert_rel(hz[0], f0, 1e-9);
  assert_rel(hz[1], f1, 1e-9);
  assert_true(re < 1e-8);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
}

static void rotating_error_paths(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 4, 2, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_mesh *fm = test_plate(1.0, 0.5, 4, 2, 0.0025, 70e9, 0.3, 3000, 0);
  flapfe_model *mo = NULL, *fr = test_model(fm);
  assert_ok(flapfe_model_create(m, NULL, &mo));
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  assert_fails(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP), FLAPFE_ESTATE,
               "not assembled");
  assert_ok(flapfe_model_assemble(mo));
  assert_fails(flapfe_model_set_state(mo, &s), FLAPFE_ESTATE, "setup_rotation");
  assert_fails(flapfe_model_setup_rotation(mo, (flapfe_stiffening)7), FLAPFE_EINVAL,
               "unknown stiffening method 7");
  flapfe_modal *md = NULL;
  assert_ok(flapfe_modal_create(mo, NULL, &md));
  assert_fails(flapfe_modal_solve_rotating(md), FLAPFE_ESTATE, "setup_rotation");
  double hz[10];
  assert_ok(flapfe_modal_solve(md));
  assert_fails(flapfe_modal_gyroscopic(md, hz, 10, NULL), FLAPFE_ESTATE,
               "not from flapfe_modal_solve_rotating");
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  s.omega[0] = NAN;
  assert_fails(flapfe_model_set_state(mo, &s), FLAPFE_ENONFINITE, "not finite");
  double f[4];
  assert_fails(flapfe_model_inertial_load(mo, f, 4), FLAPFE_EINVAL, "len = 4");
  const double zero[3] = {0, 0, 0}, speeds[1] = {1.0};
  double out[10];
  assert_fails(flapfe_modal_sweep(md, mo, zero, speeds, 1, out), FLAPFE_EINVAL, "axis");
  assert_fails(flapfe_modal_sweep(md, fr, (const double[3]){0, 1, 0}, speeds, 1, out), FLAPFE_EINVAL,
               "not the solver's model");
  assert_fails(flapfe_model_setup_rotation(fr, FLAPFE_STIFFENING_MEMBRANE), FLAPFE_ESTATE,
               "needs a clamped node");
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_model_free(fr);
  flapfe_mesh_free(m);
  flapfe_mesh_free(fm);
}

/* solve_rotating_at combines the state in the solver's own storage: the
 * same modes, bit for bit, as set_state + solve_rotating (the same
 * arithmetic), the model's own state (its inertial load) untouched, and the
 * gyroscopic frequencies taken from the instant the modes were solved at. */
static void solve_at_leaves_the_model(void **state) {
  (void)state;
  flapfe_model *mo = narrow(FLAPFE_STIFFENING_MEMBRANE);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  o.n_modes = 4;
  flapfe_modal *md = NULL;
  assert_ok(flapfe_modal_create(mo, &o, &md));
  flapfe_rigid_state host, spin;
  memset(&host, 0, sizeof host), memset(&spin, 0, sizeof spin);
  host.omega[1] = 3.0, spin.omega[2] = 12.0;
  assert_ok(flapfe_model_set_state(mo, &spin));
  assert_ok(flapfe_modal_solve_rotating(md));
  double lam[4], hz[4], hz_at[4];
  for (size_t i = 0; i < 4; ++i) assert_ok(flapfe_modal_eigenvalue(md, i, &lam[i]));
  assert_ok(flapfe_modal_gyroscopic(md, hz, 4, NULL));
  double *f0 = calloc(n, sizeof *f0), *f1 = calloc(n, sizeof *f1);
  assert_ok(flapfe_model_set_state(mo, &host));
  assert_ok(flapfe_model_inertial_load(mo, f0, n));
  assert_ok(flapfe_modal_solve_rotating_at(md, &spin));
  for (size_t i = 0; i < 4; ++i) {
    double ev;
    assert_ok(flapfe_modal_eigenvalue(md, i, &ev));
    assert_true(ev == lam[i]);
  }
  assert_ok(flapfe_modal_gyroscopic(md, hz_at, 4, NULL));
  assert_memory_equal(hz, hz_at, sizeof hz);
  assert_ok(flapfe_model_inertial_load(mo, f1, n));
  assert_memory_equal(f0, f1, n * sizeof *f0);
  /* a refused state keeps the held modes */
  spin.omega[0] = NAN;
  assert_fails(flapfe_modal_solve_rotating_at(md, &spin), FLAPFE_ENONFINITE, "not finite");
  assert_int_equal(flapfe_modal_count(md), 4);
  assert_fails(flapfe_modal_solve_rotating_at(md, NULL), FLAPFE_EINVAL, "state");
  free(f0), free(f1);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(narrow_plate_matches_beam_tables),
      cmocka_unit_test(no_stiffening_softens_exactly),
      cmocka_unit_test(table1_strip_and_membrane_agree),
      cmocka_unit_test(combined_matrices_have_their_symmetry),
      cmocka_unit_test(inertial_load_resultants),
      cmocka_unit_test(gyroscopic_frequencies),
      cmocka_unit_test(rotating_error_paths),
      cmocka_unit_test(solve_at_leaves_the_model),
  };
  return cmocka_run_group_tests_name("rotating", tests, NULL, NULL);
}
