/* Model handle: numbering and bandwidth, band/CSR export, identities of the
 * assembled M and K, the penalty, and the error paths. */
#include <sys/resource.h>

#include "test_util.h"

#if defined(__SANITIZE_ADDRESS__)
#define FLAPFE_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FLAPFE_TEST_ASAN 1
#endif
#endif

static flapfe_mesh *table1(size_t nx, size_t ny, int clamp) {
  return test_plate(1.0, 0.5, nx, ny, 0.0025, 70e9, 0.3, 3000, clamp);
}

static void bandwidth_follows_the_short_side(void **state) {
  (void)state;
  /* 20 x 10 elements: 21 x 11 nodes; numbering along the 11-node chord gives
   * a node bandwidth of 12 (diagonal neighbour), kd = 6 * 12 + 5. */
  flapfe_mesh *a = table1(20, 10, 1), *b = test_plate(0.5, 1.0, 10, 20, 0.0025,
                                                        70e9, 0.3, 3000, 1);
  flapfe_model *ma = NULL, *mb = NULL;
  assert_ok(flapfe_model_create(a, NULL, &ma));
  assert_ok(flapfe_model_create(b, NULL, &mb));
  assert_int_equal(flapfe_model_dof_count(ma), 6 * 231);
  assert_int_equal(flapfe_model_bandwidth(ma), 77);
  assert_int_equal(flapfe_model_bandwidth(mb), 77);
  flapfe_model_free(ma);
  flapfe_model_free(mb);
  flapfe_mesh_free(a);
  flapfe_mesh_free(b);
}

static void scrambled_explicit_mesh_keeps_a_small_band(void **state) {
  (void)state;
  /* A 12 x 6 grid given as explicit nodes in a random-looking order. */
  const size_t nx = 12, ny = 6, nn = (nx + 1) * (ny + 1);
  double *xy = malloc(2 * nn * sizeof *xy);
  size_t *perm = malloc(nn * sizeof *perm), *conn = malloc(4 * nx * ny * sizeof *conn);
  for (size_t i = 0; i < nn; ++i) perm[i] = (i * 37) % nn; /* 37 coprime to 91 */
  for (size_t j = 0; j <= ny; ++j)
    for (size_t i = 0; i <= nx; ++i) {
      const size_t p = perm[i + j * (nx + 1)];
      xy[2 * p] = 0.1 * (double)i, xy[2 * p + 1] = 0.07 * (double)j;
    }
  for (size_t j = 0; j < ny; ++j)
    for (size_t i = 0; i < nx; ++i) {
      size_t *c = conn + 4 * (i + j * nx);
      c[0] = perm[i + j * (nx + 1)], c[1] = perm[i + 1 + j * (nx + 1)];
      c[2] = perm[i + 1 + (j + 1) * (nx + 1)], c[3] = perm[i + (j + 1) * (nx + 1)];
    }
  flapfe_mesh *m = NULL;
  flapfe_material *mat = NULL;
  assert_ok(flapfe_mesh_create(xy, nn, conn, nx * ny, &m));
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000, &mat));
  assert_ok(flapfe_mesh_set_section(m, FLAPFE_ALL_ELEMENTS, mat, 1e-3, 0));
  flapfe_model *mo = NULL;
  assert_ok(flapfe_model_create(m, NULL, &mo));
  /* Optimal for this grid: node bandwidth ny + 2 = 8. */
  assert_int_equal(flapfe_model_bandwidth(mo), 6 * 8 + 5);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
  flapfe_material_free(mat);
  free(xy);
  free(perm);
  free(conn);
}

static void csr_matches_band_and_is_symmetric(void **state) {
  (void)state;
  flapfe_mesh *m = table1(6, 3, 1);
  flapfe_model *mo = test_model(m);
  const size_t n = flapfe_model_dof_count(mo), kd = flapfe_model_bandwidth(mo);
  for (int which = 0; which < 2; ++which) {
    size_t nnz = 0;
    assert_ok(flapfe_model_export_csr(mo, (flapfe_matrix)which, NULL, NULL, NULL, 0, &nnz));
    size_t *rp = malloc((n + 1) * sizeof *rp), *col = malloc(nnz * sizeof *col);
    double *val = malloc(nnz * sizeof *val), *ab = malloc((kd + 3) * n * sizeof *ab);
    assert_ok(flapfe_model_export_csr(mo, (flapfe_matrix)which, rp, col, val, nnz, &nnz));
    assert_ok(flapfe_model_export_band(mo, (flapfe_matrix)which, ab, kd + 3));
    assert_int_equal(rp[n], nnz);
    for (size_t i = 0; i < n; ++i)
      for (size_t k = rp[i]; k < rp[i + 1]; ++k) {
        const size_t j = col[k];
        if (k > rp[i]) assert_true(col[k - 1] < j);
        const double bij = i >= j ? ab[(i - j) + j * (kd + 3)] : ab[(j - i) + i * (kd + 3)];
        assert_true(val[k] == bij);
        /* the transposed entry exists and is equal */
        size_t t = rp[j];
        while (t < rp[j + 1] && col[t] != i) ++t;
        assert_true(t < rp[j + 1] && val[t] == val[k]);
      }
    free(rp);
    free(col);
    free(val);
    free(ab);
  }
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

/* Rigid-body fields: translations (u, v, w), in-plane rotation (u = -y,
 * v = x), and the two bending rotations w = x, w = y. */
static void rigid_field(const flapfe_model *mo, int r, double *q) {
  const flapfe_mesh *m = flapfe_model_mesh(mo);
  const size_t n = flapfe_model_dof_count(mo);
  memset(q, 0, n * sizeof *q);
  for (size_t k = 0; k < flapfe_mesh_node_count(m); ++k) {
    double xy[2];
    size_t g;
    flapfe_mesh_node_xy(m, k, xy);
    flapfe_model_dof_index(mo, k, FLAPFE_DOF_U, &g);
    double *d = q + g;
    switch (r) {
    case 0: d[0] = 1; break;
    case 1: d[1] = 1; break;
    case 2: d[2] = 1; break;
    case 3: d[0] = -xy[1], d[1] = xy[0]; break;
    case 4: d[2] = xy[0], d[3] = 1; break;
    case 5: d[2] = xy[1], d[4] = 1; break;
    }
  }
}

static void mass_and_rigid_body_identities(void **state) {
  (void)state;
  flapfe_mesh *m = table1(8, 4, 0); /* free plate: no penalty */
  flapfe_model *mo = test_model(m);
  const size_t n = flapfe_model_dof_count(mo);
  double *q = malloc(n * sizeof *q), *r = malloc(n * sizeof *r);
  const size_t kd = flapfe_model_bandwidth(mo);
  double *ab = malloc((kd + 1) * n * sizeof *ab), kmax = 0.0;
  assert_ok(flapfe_model_export_band(mo, FLAPFE_MATRIX_STIFFNESS, ab, kd + 1));
  for (size_t i = 0; i < n; ++i) kmax = fmax(kmax, ab[i * (kd + 1)]);
  free(ab);
  for (int k = 0; k < 6; ++k) {
    rigid_field(mo, k, q);
    assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_STIFFNESS, q, r));
    double rmax = 0.0;
    for (size_t i = 0; i < n; ++i) rmax = fmax(rmax, fabs(r[i]));
    /* Zero strain energy: K q vanishes up to round-off in sums of entries
     * of size max K_ii (|q| <= 1 here); 1e-12 leaves room for ~1e3 ulps. */
    assert_true(rmax < 1e-12 * kmax);
    if (k < 3) { /* translations carry the total mass rho h L B = 3.75 kg */
      assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, q, r));
      double mq = 0.0;
      for (size_t i = 0; i < n; ++i) mq += q[i] * r[i];
      assert_rel(mq, 3000 * 0.0025 * 0.5, 1e-13);
    }
  }
  free(q);
  free(r);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

static void penalty_is_scaled_from_the_stiffness(void **state) {
  (void)state;
  flapfe_mesh *m = table1(4, 2, 1);
  flapfe_model_options o = FLAPFE_MODEL_OPTIONS_INIT;
  o.penalty_factor = 1e6;
  flapfe_model *free_m = NULL, *pen = NULL;
  flapfe_mesh *unclamped = table1(4, 2, 0);
  assert_ok(flapfe_model_create(unclamped, &o, &free_m));
  assert_ok(flapfe_model_create(m, &o, &pen));
  assert_ok(flapfe_model_assemble(free_m));
  assert_ok(flapfe_model_assemble(pen));
  const size_t n = flapfe_model_dof_count(pen), kd = flapfe_model_bandwidth(pen);
  double *a = malloc((kd + 1) * n * sizeof *a), *b = malloc((kd + 1) * n * sizeof *b);
  assert_ok(flapfe_model_export_band(free_m, FLAPFE_MATRIX_STIFFNESS, a, kd + 1));
  assert_ok(flapfe_model_export_band(pen, FLAPFE_MATRIX_STIFFNESS, b, kd + 1));
  double kmax = 0.0, p = 0.0;
  for (size_t i = 0; i < n; ++i) kmax = fmax(kmax, a[i * (kd + 1)]);
  assert_ok(flapfe_model_penalty(pen, &p));
  assert_rel(p, 1e6 * kmax, 1e-15);
  for (size_t i = 0; i < n; ++i) {
    int c;
    assert_ok(flapfe_model_dof_clamped(pen, i, &c));
    assert_true(b[i * (kd + 1)] == a[i * (kd + 1)] + (c ? p : 0.0));
  }
  free(a);
  free(b);
  flapfe_model_free(free_m);
  flapfe_model_free(pen);
  flapfe_mesh_free(m);
  flapfe_mesh_free(unclamped);
}

static void model_error_paths(void **state) {
  (void)state;
  flapfe_model *mo = (flapfe_model *)&mo;
  const double x[3] = {0, 1, 2}, y[2] = {0, 1};
  flapfe_mesh *bare = NULL;
  assert_ok(flapfe_mesh_create_grid(x, 3, y, 2, NULL, 0, &bare));
  assert_fails(flapfe_model_create(bare, NULL, &mo), FLAPFE_ESTATE,
               "element 0 has no section");
  assert_null(mo);
  flapfe_mesh_free(bare);
  flapfe_mesh *m = table1(2, 1, 1);
  flapfe_model_options o;
  flapfe_model_options_init(&o, sizeof o);
  o.quadrature_order = 0;
  assert_fails(flapfe_model_create(m, &o, &mo), FLAPFE_EINVAL, "quadrature_order = 0");
  o.quadrature_order = 17;
  assert_fails(flapfe_model_create(m, &o, &mo), FLAPFE_EINVAL, "quadrature_order = 17");
  flapfe_model_options_init(&o, sizeof o);
  o.penalty_factor = NAN;
  assert_fails(flapfe_model_create(m, &o, &mo), FLAPFE_EINVAL, "penalty_factor");
  o.struct_size = 3;
  assert_fails(flapfe_model_create(m, &o, &mo), FLAPFE_EINVAL, "struct_size = 3");
  assert_fails(flapfe_model_create(NULL, NULL, &mo), FLAPFE_EINVAL, "mesh");
  assert_ok(flapfe_model_create(m, NULL, &mo));
  double p, buf[1];
  size_t nnz, g;
  assert_fails(flapfe_model_penalty(mo, &p), FLAPFE_ESTATE, "not assembled");
  assert_fails(flapfe_model_export_band(mo, FLAPFE_MATRIX_MASS, buf, 1), FLAPFE_ESTATE,
               "not assembled");
  assert_ok(flapfe_model_assemble(mo));
  assert_fails(flapfe_model_export_band(mo, FLAPFE_MATRIX_MASS, buf, 1), FLAPFE_EINVAL,
               "ldab = 1");
  assert_fails(flapfe_model_export_band(mo, (flapfe_matrix)9, buf, 100), FLAPFE_EINVAL,
               "unknown matrix 9");
  assert_fails(flapfe_model_export_band(mo, FLAPFE_MATRIX_GEOMETRIC, buf, 100),
               FLAPFE_ESTATE, "setup_rotation");
  assert_ok(flapfe_model_export_csr(mo, FLAPFE_MATRIX_MASS, NULL, NULL, NULL, 0, &nnz));
  size_t rp[40], col[1];
  assert_fails(flapfe_model_export_csr(mo, FLAPFE_MATRIX_MASS, rp, col, buf, 1, &nnz),
               FLAPFE_EINVAL, "cap = 1");
  assert_fails(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, buf, buf), FLAPFE_EINVAL,
               "overlap");
  assert_fails(flapfe_model_dof_index(mo, 6, FLAPFE_DOF_W, &g), FLAPFE_ERANGE, "node 6");
  assert_fails(flapfe_model_dof_index(mo, 0, (flapfe_dof)6, &g), FLAPFE_EINVAL, "dof 6");
  /* The model owns a copy of the mesh: freeing the mesh leaves it usable. */
  flapfe_mesh_free(m);
  assert_int_equal(flapfe_mesh_node_count(flapfe_model_mesh(mo)), 6);
  assert_ok(flapfe_model_assemble(mo));
  flapfe_model_free(mo);
  flapfe_model_free(NULL);
}

static void allocation_failure_is_reported(void **state) {
  (void)state;
#ifdef FLAPFE_TEST_ASAN
  skip(); /* ASan reserves address space up front: RLIMIT_AS cannot be used */
#else
  /* 400 x 200 plate: its sparse K and M take ~700 MB. Under a 256 MB
   * address-space limit their allocation must fail cleanly. */
  flapfe_mesh *m = table1(400, 200, 1);
  struct rlimit old, lim;
  getrlimit(RLIMIT_AS, &old);
  lim = old;
  lim.rlim_cur = (rlim_t)256 << 20;
  assert_int_equal(setrlimit(RLIMIT_AS, &lim), 0);
  flapfe_model *mo = (flapfe_model *)&mo;
  const int st = flapfe_model_create(m, NULL, &mo);
  setrlimit(RLIMIT_AS, &old);
  assert_int_equal(st, FLAPFE_ENOMEM);
  assert_non_null(strstr(flapfe_last_error(), "sparse K and M"));
  assert_null(mo);
  flapfe_mesh_free(m);
#endif
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bandwidth_follows_the_short_side),
      cmocka_unit_test(scrambled_explicit_mesh_keeps_a_small_band),
      cmocka_unit_test(csr_matches_band_and_is_symmetric),
      cmocka_unit_test(mass_and_rigid_body_identities),
      cmocka_unit_test(penalty_is_scaled_from_the_stiffness),
      cmocka_unit_test(model_error_paths),
      cmocka_unit_test(allocation_failure_is_reported),
  };
  return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}
