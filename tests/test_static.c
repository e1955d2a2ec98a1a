/*
 * The static solver (flapfe/static.h) and the von Karman plate at model
 * level, against closed forms and an independent non-linear shell code:
 *  - linear geometry: one linear solve (K + P) q = f per increment;
 *  - small loads: von Karman equals linear to 1e-8;
 *  - the von Karman end-moment strip, W / L = phi / 2, -U / L = phi^2 / 6
 *    with phi = M L / EI (exact for these strains, no axial force);
 *  - the cantilever strip of Sze, Liu & Lo (2004), end shear: von Karman's
 *    own closed form (W = P L^3 / 3 EI, U = -(P / EI)^2 L^5 / 15) and its
 *    departure from the inextensible elastica, integrated here (RK4 with
 *    shooting: an independent reference);
 *  - the clamped square plate under pressure up to w / h = 1.8 against
 *    CalculiX (S8R shells, NLGEOM; scripts/reference/clamped_plate_ccx.py);
 *  - Euler's buckling load of the cantilever column: the tangent stops
 *    being positive definite there (the geometric tangent's sign and size);
 *  - refusals, each leaving q and the statistics as they were.
 */
#include <lapacke.h>

#include "test_util.h"


static size_t dof(const flapfe_model *mo, size_t node, flapfe_dof d) {
  size_t i;
  assert_ok(flapfe_model_dof_index(mo, node, d, &i));
  return i;
}

static flapfe_model *make_model(const flapfe_mesh *mesh, flapfe_geometry g) {
  flapfe_model *mo = test_model_geometry(mesh, g);
  assert_int_equal(flapfe_model_geometry(mo), g);
  return mo;
}

/* The Sze, Liu & Lo strip: L = 10, b = 1, h = 0.1, E = 1.2e6, nu = 0
 * (EI = 100, P_max = 4), clamped on x = 0. */
static flapfe_mesh *sze_strip(size_t nx) {
  return test_plate(10.0, 1.0, nx, 2, 0.1, 1.2e6, 0.0, 1.0, 1);
}

/* Linear geometry: the solve is (K + P) q = f, checked against LAPACK's
 * banded Cholesky on the exported stiffness. One iteration in all: the
 * secant predictor is exact for a linear problem, so later increments start
 * converged. */
static void linear_geometry_is_one_linear_solve(void **state) {
  (void)state;
  flapfe_mesh *mesh = sze_strip(6);
  flapfe_model *mo = make_model(mesh, FLAPFE_GEOMETRY_LINEAR);
  const size_t n = flapfe_model_dof_count(mo), kd = flapfe_model_bandwidth(mo);
  double *f = calloc(n, sizeof *f), *q = calloc(n, sizeof *q), *ab = calloc((kd + 1) * n, 8);
  const double p[3] = {0.3, -0.2, 0.5};
  assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 10.0, 1e-9, p, f, n));
  flapfe_static_options o = FLAPFE_STATIC_OPTIONS_INIT;
  o.increments = 3;
  flapfe_static_stats s = FLAPFE_STATIC_STATS_INIT;
  assert_ok(flapfe_static_solve(mo, f, NULL, NULL, &o, q, &s));
  assert_int_equal(s.increments, 3);
  assert_int_equal(s.iterations, 1);
  assert_int_equal(s.halvings, 0);
  assert_ok(flapfe_model_export_band(mo, FLAPFE_MATRIX_STIFFNESS, ab, kd + 1));
  double *x = malloc(n * sizeof *x);
  memcpy(x, f, n * sizeof *x);
  assert_int_equal(LAPACKE_dpbsv(LAPACK_COL_MAJOR, 'L', (lapack_int)n, (lapack_int)kd, 1, ab,
                                 (lapack_int)(kd + 1), x, (lapack_int)n), 0);
  double qs = 0.0;
  for (size_t i = 0; i < n; ++i) qs = fmax(qs, fabs(x[i]));
  for (size_t i = 0; i < n; ++i) assert_near(q[i], x[i], 1e-10 * qs);
  /* the reported energy is q.K q / 2 of the free K */
  double *fi = malloc(n * sizeof *fi), U;
  assert_ok(flapfe_model_internal_force(mo, q, fi, n, &U));
  assert_rel(s.energy, U, 1e-12);
  free(fi), free(x), free(ab), free(f), free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

/* A load 1e-9 of the strip's P_max: the slopes are ~1e-9, the quadratic
 * strains 1e-18 against linear in-plane strains from the in-plane load of
 * ~1e-10: the two geometries agree to 1e-8 of the displacement. */
static void small_loads_reproduce_the_linear_solution(void **state) {
  (void)state;
  flapfe_mesh *mesh = sze_strip(4);
  flapfe_model *lin = make_model(mesh, FLAPFE_GEOMETRY_LINEAR);
  flapfe_model *vk = make_model(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(lin);
  double *f = calloc(n, 8), *q1 = calloc(n, 8), *q2 = calloc(n, 8);
  const double p[3] = {4e-9, 1e-9, 4e-9};
  assert_ok(flapfe_model_edge_load(lin, FLAPFE_AXIS_X, 10.0, 1e-9, p, f, n));
  assert_ok(flapfe_static_solve(lin, f, NULL, NULL, NULL, q1, NULL));
  assert_ok(flapfe_static_solve(vk, f, NULL, NULL, NULL, q2, NULL));
  double qs = 0.0;
  for (size_t i = 0; i < n; ++i) qs = fmax(qs, fabs(q1[i]));
  for (size_t i = 0; i < n; ++i) assert_near(q2[i], q1[i], 1e-8 * qs);
  free(f), free(q1), free(q2);
  flapfe_model_free(lin), flapfe_model_free(vk);
  flapfe_mesh_free(mesh);
}

/* A uniform end moment M on the strip (one element across, nu = 0): no axial
 * force, so w = phi x^2 / (2 L) and u_x = -w_x^2 / 2 exactly: W = phi L / 2,
 * U = -phi^2 L / 6, phi = M L / EI. With the assumed membrane strain both are
 * exact on any mesh (the element means of w_x^2 / 2 integrate to the exact
 * shortening), so the tolerance is the solver's (rtol 1e-9 -> 1e-8). The
 * pointwise strains lock here: tests/test_vonkarman.c shows it. */
static void end_moment_strip_is_exact(void **state) {
  (void)state;
  const double L = 1.0, B = 0.1, h = 0.01, E = 1e9, EI = E * B * h * h * h / 12.0;
  for (size_t nx = 2; nx <= 8; nx *= 2) {
    flapfe_mesh *mesh = test_plate(L, B, nx, 1, h, E, 0.0, 1.0, 1);
    flapfe_model *mo = make_model(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
    const size_t n = flapfe_model_dof_count(mo);
    double *f = calloc(n, 8), *q = calloc(n, 8);
    const double phi = 0.5, M = phi * EI / L, m = M / B;
    /* the consistent load of a uniform edge moment m: along the edge x = L,
     * w_x is cubic Hermite in y of (w_x, w_xy) */
    const size_t a = test_node_at(mesh, L, 0.0), b = test_node_at(mesh, L, B);
    f[dof(mo, a, FLAPFE_DOF_WX)] = f[dof(mo, b, FLAPFE_DOF_WX)] = 0.5 * m * B;
    f[dof(mo, a, FLAPFE_DOF_WXY)] = m * B * B / 12.0;
    f[dof(mo, b, FLAPFE_DOF_WXY)] = -m * B * B / 12.0;
    flapfe_static_stats s = FLAPFE_STATIC_STATS_INIT;
    assert_ok(flapfe_static_solve(mo, f, NULL, NULL, NULL, q, &s));
    for (int k = 0; k < 2; ++k) {
      const size_t t = k ? b : a;
      assert_rel(q[dof(mo, t, FLAPFE_DOF_W)], phi * L / 2.0, 1e-8);
      assert_rel(q[dof(mo, t, FLAPFE_DOF_U)], -phi * phi * L / 6.0, 1e-8);
      assert_rel(q[dof(mo, t, FLAPFE_DOF_WX)], phi, 1e-8);
    }
    free(f), free(q);
    flapfe_model_free(mo);
    flapfe_mesh_free(mesh);
  }
}

/* The inextensible elastica of the end-loaded cantilever, EI theta'' =
 * -P cos(theta), theta(0) = 0, theta'(L) = 0, by RK4 (4000 steps, error
 * ~1e-12) and bisection on theta'(0): tip W / L and U / L for k = P L^2/EI. */
static void elastica(double k, double *W, double *U) {
  const int m = 4000;
  const double hs = 1.0 / m;
  double lo = 0.0, hi = 1.5 * k, y[4] = {0};
  for (int it = 0; it < 80; ++it) {
    const double c = 0.5 * (lo + hi);
    y[0] = 0.0, y[1] = c, y[2] = y[3] = 0.0;
    for (int i = 0; i < m; ++i) {
      double k1[4], k2[4], k3[4], k4[4], t[4];
#define ELASTICA_F(o, v) (o[0] = v[1], o[1] = -k * cos(v[0]), o[2] = sin(v[0]), o[3] = cos(v[0]))
      ELASTICA_F(k1, y);
      for (int j = 0; j < 4; ++j) t[j] = y[j] + 0.5 * hs * k1[j];
      ELASTICA_F(k2, t);
      for (int j = 0; j < 4; ++j) t[j] = y[j] + 0.5 * hs * k2[j];
      ELASTICA_F(k3, t);
      for (int j = 0; j < 4; ++j) t[j] = y[j] + hs * k3[j];
      ELASTICA_F(k4, t);
#undef ELASTICA_F
      for (int j = 0; j < 4; ++j) y[j] += hs / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    if (y[1] > 0.0) hi = c;
    else lo = c;
  }
  *W = y[2], *U = y[3] - 1.0;
}

/* Sze, Liu & Lo (2004), Table 2a's problem: P = P/P_max x 4 spread along the
 * free edge. Von Karman has no axial force here (the load is transverse and
 * fixed in direction), so W is the linear value and U the shortening of the
 * linear shape, both exact on the bicubic mesh (1e-8: the solver's).
 * Against the elastica (the large-rotation answer Sze tabulates) von
 * Karman's departure is what doc/theory.md states as the range: W within
 * 0.5 % up to P/P_max = 0.05 (tip slope 0.1 rad), 1.8 % at 0.1 (0.2 rad),
 * 14.6 % at 0.3 (0.6 rad); pinned within 0.1 points of those figures. */
static void cantilever_strip_against_von_karman_and_the_elastica(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  flapfe_mesh *mesh = sze_strip(8);
  flapfe_model *mo = make_model(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo), tip = test_node_at(mesh, 10.0, 0.5);
  double *f = calloc(n, 8), *q = calloc(n, 8);
  const double ratio[3] = {0.05, 0.1, 0.3}, dep[3] = {0.46, 1.80, 14.61};
  double prev = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double P = 4.0 * ratio[c], k = P * 100.0 / 100.0; /* P L^2 / EI */
    const double p[3] = {0.0, 0.0, P};
    assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 10.0, 1e-9, p, f, n));
    flapfe_static_options o = FLAPFE_STATIC_OPTIONS_INIT;
    o.lambda0 = prev / P; /* from the previous solution */
    assert_ok(flapfe_static_solve(mo, f, NULL, NULL, &o, q, NULL));
    prev = P;
    const double W = q[dof(mo, tip, FLAPFE_DOF_W)], U = q[dof(mo, tip, FLAPFE_DOF_U)];
    assert_rel(W, 10.0 * k / 3.0, 1e-8);
    assert_rel(U, -10.0 * k * k / 15.0, 1e-8);
    double We, Ue;
    elastica(k, &We, &Ue);
    assert_near(100.0 * (W / (10.0 * We) - 1.0), dep[c], 0.1);
    assert_true(fabs(U) > fabs(10.0 * Ue)); /* it over-shortens */
  }
  free(f), free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

/* The clamped square plate (a = 0.1 m, h = 0.5 mm, E = 70 GPa, nu = 0.3, all
 * DOFs of the edges fixed) under uniform pressure, the loads applied in turn.
 * Reference: CalculiX 2.20, S8R, NLGEOM, meshes 24, 40 and 56 per side,
 * extrapolated to zero element size (the differences fall by 2.33 = the
 * ratio of the element-size steps: first order, from the shell's
 * rotation constraint on the edges); extrapolation uncertainty ~0.1 % on w,
 * ~0.5 % on u. Centre deflection w and x-displacement u at (a/4, a/2).
 * This 16 x 16 mesh is converged to 0.05 % on w and 1.6 % on u (24 x 24
 * changes them by that), so: w within 0.2 %, u within 2 %. Linear theory
 * (0.00126 p a^4 / D) is 4 % above at the first load and 75 % at the last. */
static void clamped_plate_matches_calculix(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  const double a = 0.1;
  flapfe_mesh *mesh = test_plate(a, a, 16, 16, 5e-4, 70e9, 0.3, 2700.0, 1);
  assert_ok(flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, a, 1e-9, NULL));
  assert_ok(flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_Y, 0.0, 1e-9, NULL));
  assert_ok(flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_Y, a, 1e-9, NULL));
  flapfe_model *mo = make_model(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  const size_t iw = dof(mo, test_node_at(mesh, a / 2, a / 2), FLAPFE_DOF_W);
  const size_t iu = dof(mo, test_node_at(mesh, a / 4, a / 2), FLAPFE_DOF_U);
  const double p[5] = {1000, 2000, 4000, 8000, 16000};
  const double w_ref[5] = {1.5075e-4, 2.7282e-4, 4.4380e-4, 6.5266e-4, 8.9718e-4};
  const double u_ref[5] = {-4.5173e-8, -1.5630e-7, -4.6000e-7, -1.1446e-6, -2.4926e-6};
  double *f = calloc(n, 8), *q = calloc(n, 8);
  const double D = 70e9 * pow(5e-4, 3) / (12.0 * (1.0 - 0.09));
  for (int c = 0; c < 5; ++c) {
    const double pz[3] = {0.0, 0.0, p[c]};
    assert_ok(flapfe_model_uniform_load(mo, pz, 0, f, n));
    flapfe_static_options o = FLAPFE_STATIC_OPTIONS_INIT;
    o.lambda0 = c ? p[c - 1] / p[c] : 0.0;
    flapfe_static_stats s = FLAPFE_STATIC_STATS_INIT;
    assert_ok(flapfe_static_solve(mo, f, NULL, NULL, &o, q, &s));
    char nw[96], nu[96];
    snprintf(nw, sizeof nw, "clamped plate under %g Pa, von Karman: centre deflection", p[c]);
    snprintf(nu, sizeof nu, "clamped plate under %g Pa, von Karman: in-plane u", p[c]);
    assert_rel_v(nw, "CalculiX S8R NLGEOM, extrapolated to zero element size", q[iw], w_ref[c], 2e-3);
    assert_rel_v(nu, "CalculiX S8R NLGEOM, extrapolated to zero element size", q[iu], u_ref[c], 2e-2);
    assert_true(q[iw] < 0.00126 * p[c] * pow(a, 4) / D); /* stiffer than linear */
    assert_true(s.residual <= 1e-9);
    assert_true(s.iterations <= 4 * s.increments); /* quadratic convergence */
  }
  free(f), free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

/* Euler's cantilever column, P_cr = pi^2 EI / (4 L^2) = 2.4674 for the strip
 * (8 cubic elements: within 1e-5 of it). A compressive end load of 0.97 P_cr
 * is carried with w = 0; at 1.03 P_cr the tangent is indefinite and the
 * solve is refused with q and the statistics untouched. A geometric tangent
 * of the wrong sign or size moves the limit past one side or the other. */
static void euler_load_is_where_the_tangent_fails(void **state) {
  (void)state;
  flapfe_mesh *mesh = sze_strip(8);
  flapfe_model *mo = make_model(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  double *f = calloc(n, 8), *q = calloc(n, 8), *q0 = calloc(n, 8);
  const double pi = 3.14159265358979323846, Pcr = pi * pi * 100.0 / (4.0 * 100.0);
  double p[3] = {-0.97 * Pcr, 0.0, 0.0};
  assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 10.0, 1e-9, p, f, n));
  assert_ok(flapfe_static_solve(mo, f, NULL, NULL, NULL, q, NULL));
  p[0] = -1.03 * Pcr;
  assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 10.0, 1e-9, p, f, n));
  for (size_t i = 0; i < n; ++i) q[i] = q0[i] = 0.0;
  flapfe_static_stats s = FLAPFE_STATIC_STATS_INIT;
  s.iterations = 77;
  flapfe_static_options o = FLAPFE_STATIC_OPTIONS_INIT;
  o.increments = 1, o.max_halvings = 3;
  assert_fails(flapfe_static_solve(mo, f, NULL, NULL, &o, q, &s), FLAPFE_ENOCONV,
               "positive definite");
  assert_int_equal(s.iterations, 77);
  assert_memory_equal(q, q0, n * sizeof *q);
  free(f), free(q), free(q0);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

static int pressure_cb(double lambda, const double *q, size_t n, double *f, void *user) {
  (void)q;
  const double *fr = user;
  for (size_t i = 0; i < n; ++i) f[i] = lambda * fr[i];
  return 0;
}
static int failing_cb(double lambda, const double *q, size_t n, double *f, void *user) {
  (void)q, (void)n, (void)f, (void)user;
  return lambda > 0.5;
}
static int nan_cb(double lambda, const double *q, size_t n, double *f, void *user) {
  (void)q, (void)user, (void)lambda;
  f[n - 1] = NAN;
  return 0;
}

/* A host load equal to lambda f_ref gives the f_ref answer; refusals are
 * specific and change nothing. */
static void host_loads_and_refusals(void **state) {
  (void)state;
  flapfe_mesh *mesh = test_plate(0.1, 0.1, 6, 6, 5e-4, 70e9, 0.3, 2700.0, 1);
  assert_ok(flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0.1, 1e-9, NULL));
  flapfe_model *mo = make_model(mesh, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  double *f = calloc(n, 8), *q1 = calloc(n, 8), *q2 = calloc(n, 8), *q0 = calloc(n, 8);
  const double pz[3] = {0.0, 0.0, 20000.0};
  assert_ok(flapfe_model_uniform_load(mo, pz, 0, f, n));
  assert_ok(flapfe_static_solve(mo, f, NULL, NULL, NULL, q1, NULL));
  assert_ok(flapfe_static_solve(mo, NULL, pressure_cb, f, NULL, q2, NULL));
  for (size_t i = 0; i < n; ++i) assert_near(q2[i], q1[i], 1e-9 * fabs(q1[i]) + 1e-18);
  flapfe_static_stats s = FLAPFE_STATIC_STATS_INIT, s0;
  s.iterations = 5;
  s0 = s;
  flapfe_static_options o = FLAPFE_STATIC_OPTIONS_INIT;
  /* one iteration, no halving: Newton cannot converge at w / h ~ 2 */
  o.increments = 1, o.max_iterations = 1, o.max_halvings = 0;
  assert_fails(flapfe_static_solve(mo, f, NULL, NULL, &o, q0, &s), FLAPFE_ENOCONV,
               "no equilibrium found beyond load factor 0");
  assert_fails(flapfe_static_solve(mo, f, failing_cb, NULL, NULL, q0, &s), FLAPFE_ECALLBACK,
               "host load callback failed at load factor");
  assert_fails(flapfe_static_solve(mo, f, nan_cb, NULL, NULL, q0, &s), FLAPFE_ENONFINITE,
               "host load is not finite");
  assert_memory_equal(&s, &s0, sizeof s);
  for (size_t i = 0; i < n; ++i) assert_true(q0[i] == 0.0);
  assert_fails(flapfe_static_solve(mo, NULL, NULL, NULL, NULL, q0, NULL), FLAPFE_EINVAL,
               "no load");
  assert_fails(flapfe_static_solve(NULL, f, NULL, NULL, NULL, q0, NULL), FLAPFE_EINVAL, "model");
  assert_fails(flapfe_static_solve(mo, f, NULL, NULL, NULL, NULL, NULL), FLAPFE_EINVAL, "'q'");
  const struct { unsigned inc, it, halv; double rtol, l0; const char *needle; } bad[] = {
      {0, 30, 12, 1e-9, 0.0, "increments = 0"},      {10, 0, 12, 1e-9, 0.0, "max_iterations = 0"},
      {10, 30, 61, 1e-9, 0.0, "max_halvings = 61"},  {10, 30, 12, 0.0, 0.0, "rtol = 0"},
      {10, 30, 12, NAN, 0.0, "rtol = nan"},          {10, 30, 12, 1e-9, 1.0, "lambda0 = 1"},
      {10, 30, 12, 1e-9, -0.1, "lambda0 = -0.1"},
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
    o = (flapfe_static_options)FLAPFE_STATIC_OPTIONS_INIT;
    o.increments = bad[k].inc, o.max_iterations = bad[k].it, o.max_halvings = bad[k].halv;
    o.rtol = bad[k].rtol, o.lambda0 = bad[k].l0;
    assert_fails(flapfe_static_solve(mo, f, NULL, NULL, &o, q0, NULL), FLAPFE_EINVAL,
                 bad[k].needle);
  }
  q0[3] = NAN;
  assert_fails(flapfe_static_solve(mo, f, NULL, NULL, NULL, q0, NULL), FLAPFE_ENONFINITE,
               "q[3] = nan");
  q0[3] = 0.0;
  f[5] = INFINITY;
  assert_fails(flapfe_static_solve(mo, f, NULL, NULL, NULL, q0, NULL), FLAPFE_ENONFINITE,
               "f_ref[5] = inf");
  /* not assembled */
  flapfe_model *raw = NULL;
  assert_ok(flapfe_model_create(mesh, NULL, &raw));
  assert_fails(flapfe_static_solve(raw, f, NULL, NULL, NULL, q0, NULL), FLAPFE_ESTATE,
               "not assembled");
  assert_fails(flapfe_model_internal_force(raw, q0, f, n, NULL), FLAPFE_ESTATE, "not assembled");
  flapfe_model_free(raw);
  /* model options */
  flapfe_model_options mopt = FLAPFE_MODEL_OPTIONS_INIT;
  mopt.geometry = (flapfe_geometry)2;
  assert_fails(flapfe_model_create(mesh, &mopt, &raw), FLAPFE_EINVAL, "geometry = 2");
  /* edge loads */
  const double pl[3] = {0, 0, 1};
  assert_fails(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 0.05 + 1e-3, 1e-9, pl, f, n),
               FLAPFE_EINVAL, "no element edge lies on x = 0.051");
  assert_fails(flapfe_model_edge_load(mo, (flapfe_axis)3, 0.0, 1e-9, pl, f, n), FLAPFE_EINVAL,
               "axis 3");
  assert_fails(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 0.0, 1e-9, pl, f, n - 1), FLAPFE_EINVAL,
               "len");
  free(f), free(q1), free(q2), free(q0);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

/* The edge load is consistent: its resultants are the line load's, about
 * any point (force P along the edge, moment P times the lever arm), and an
 * interior line shared by two elements counts once. */
static void edge_load_resultants(void **state) {
  (void)state;
  flapfe_mesh *mesh = test_plate(0.3, 0.2, 3, 4, 1e-3, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = make_model(mesh, FLAPFE_GEOMETRY_LINEAR);
  const size_t n = flapfe_model_dof_count(mo);
  double *f = calloc(n, 8), r[6];
  const double p[3] = {2.0, -3.0, 5.0}, ref[3] = {0.0, 0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    const flapfe_axis ax = k ? FLAPFE_AXIS_Y : FLAPFE_AXIS_X;
    const double v = k ? 0.1 : 0.2, len = k ? 0.3 : 0.2; /* interior lines */
    assert_ok(flapfe_model_edge_load(mo, ax, v, 1e-9, p, f, n));
    assert_ok(flapfe_model_resultants(mo, f, ref, r));
    for (int d = 0; d < 3; ++d) assert_near(r[d], p[d] * len, 1e-12);
    /* centroid of the line: (0.2, 0.1) on x = 0.2, (0.15, 0.1) on y = 0.1 */
    const double cx = k ? 0.15 : 0.2, cy = 0.1;
    assert_near(r[3], cy * p[2] * len, 1e-12);        /* Mx = y Fz */
    assert_near(r[4], -cx * p[2] * len, 1e-12);       /* My = -x Fz */
    assert_near(r[5], (cx * p[1] - cy * p[0]) * len, 1e-12);
  }
  free(f);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

/* The deflection measures (flapfe_model_deflection_measures): on a plate
 * with a thick frame ring (h = 1 mm) around a thin inner panel (0.1 mm),
 * clamped on x = 0: a planar field (a rigid tilt) has no panel bulge and
 * its slope; a bump at the panel's centre is its bulge over the panel's
 * thickness; a bump at a frame corner is none (the frame is not a panel:
 * its only support, the clamp, is a line); a single-section cantilever has
 * no panel; the clamped-all-round plate is one, its bulge the centre's
 * w / h. */
static void deflection_measures(void **state) {
  (void)state;
  double x[7], y[7];
  for (int i = 0; i < 7; ++i) x[i] = y[i] = 0.01 * i;
  flapfe_material *al = NULL;
  flapfe_mesh *mesh = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 2700.0, &al));
  assert_ok(flapfe_mesh_create_grid(x, 7, y, 7, NULL, 0, &mesh));
  for (size_t e = 0; e < 36; ++e) {
    const size_t i = e % 6, j = e / 6;
    const int inner = i >= 1 && i <= 4 && j >= 1 && j <= 4;
    assert_ok(flapfe_mesh_set_section(mesh, e, al, inner ? 1e-4 : 1e-3, 0.0));
  }
  assert_ok(flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0.0, 1e-9, NULL));
  flapfe_model *mo = make_model(mesh, FLAPFE_GEOMETRY_LINEAR);
  const size_t n = flapfe_model_dof_count(mo);
  double *q = calloc(n, 8);
  flapfe_deflection_measures m = FLAPFE_DEFLECTION_MEASURES_INIT;
  /* a rigid tilt w = 0.002 + 0.05 x - 0.03 y */
  for (size_t v = 0; v < 49; ++v) {
    double p[2];
    assert_ok(flapfe_mesh_node_xy(mesh, v, p));
    q[dof(mo, v, FLAPFE_DOF_W)] = 0.002 + 0.05 * p[0] - 0.03 * p[1];
    q[dof(mo, v, FLAPFE_DOF_WX)] = 0.05, q[dof(mo, v, FLAPFE_DOF_WY)] = -0.03;
  }
  assert_ok(flapfe_model_deflection_measures(mo, q, &m));
  assert_near(m.panel_ratio, 0.0, 1e-10);
  assert_near(m.max_slope, hypot(0.05, -0.03), 1e-15);
  assert_near(m.max_deflection, 0.002 + 0.05 * 0.06, 1e-15);
  assert_near(m.deflection_ratio, m.max_deflection / 0.06, 1e-15);
  assert_int_equal(m.linear_range_exceeded, 0);
  memset(q, 0, n * 8);
  q[dof(mo, test_node_at(mesh, 0.03, 0.03), FLAPFE_DOF_W)] = 3e-5; /* the panel's centre */
  assert_ok(flapfe_model_deflection_measures(mo, q, &m));
  assert_near(m.panel_ratio, 0.3, 1e-12);
  assert_int_equal(m.linear_range_exceeded, 1); /* 0.3 > FLAPFE_LINEAR_PANEL */
  memset(q, 0, n * 8);
  q[dof(mo, test_node_at(mesh, 0.06, 0.06), FLAPFE_DOF_W)] = 3e-5; /* a frame corner */
  assert_ok(flapfe_model_deflection_measures(mo, q, &m));
  assert_near(m.panel_ratio, 0.0, 0.0);
  q[dof(mo, 5, FLAPFE_DOF_WX)] = 0.2; /* a slope beyond the linear range */
  assert_ok(flapfe_model_deflection_measures(mo, q, &m));
  assert_int_equal(m.linear_range_exceeded, 1);
  q[7] = NAN;
  assert_fails(flapfe_model_deflection_measures(mo, q, &m), FLAPFE_ENONFINITE, "not finite");
  assert_fails(flapfe_model_deflection_measures(mo, q, &(flapfe_deflection_measures){4, 0, 0, 0, 0, 0, 0}),
               FLAPFE_EINVAL, "struct_size");
  assert_fails(flapfe_model_deflection_measures(mo, NULL, &m), FLAPFE_EINVAL, "'q'");
  free(q);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  flapfe_material_free(al);
  /* single section, root clamp: no panel; clamped all round: one */
  for (int all = 0; all < 2; ++all) {
    flapfe_mesh *pm = test_plate(0.1, 0.1, 4, 4, 5e-4, 70e9, 0.3, 2700.0, 1);
    if (all) {
      assert_ok(flapfe_mesh_clamp_line(pm, FLAPFE_AXIS_X, 0.1, 1e-9, NULL));
      assert_ok(flapfe_mesh_clamp_line(pm, FLAPFE_AXIS_Y, 0.0, 1e-9, NULL));
      assert_ok(flapfe_mesh_clamp_line(pm, FLAPFE_AXIS_Y, 0.1, 1e-9, NULL));
    }
    flapfe_model *pmo = make_model(pm, FLAPFE_GEOMETRY_LINEAR);
    double *pq = calloc(flapfe_model_dof_count(pmo), 8);
    pq[dof(pmo, test_node_at(pm, 0.05, 0.05), FLAPFE_DOF_W)] = 1e-4;
    assert_ok(flapfe_model_deflection_measures(pmo, pq, &m));
    assert_near(m.panel_ratio, all ? 0.2 : 0.0, 1e-12);
    free(pq);
    flapfe_model_free(pmo);
    flapfe_mesh_free(pm);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(linear_geometry_is_one_linear_solve),
      cmocka_unit_test(small_loads_reproduce_the_linear_solution),
      cmocka_unit_test(end_moment_strip_is_exact),
      cmocka_unit_test(cantilever_strip_against_von_karman_and_the_elastica),
      cmocka_unit_test(clamped_plate_matches_calculix),
      cmocka_unit_test(euler_load_is_where_the_tangent_fails),
      cmocka_unit_test(host_loads_and_refusals),
      cmocka_unit_test(edge_load_resultants),
      cmocka_unit_test(deflection_measures),
  };
  return cmocka_run_group_tests_name("static", tests, NULL, NULL);
}
