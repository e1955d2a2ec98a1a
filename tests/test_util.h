/* Shared helpers for the CMocka tests (header-only, test code only). */
#ifndef FLAPFE_TEST_UTIL_H
#define FLAPFE_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <flapfe/flapfe.h>

/* |a - b| <= tol, with the values in the failure message. */
#define assert_near(a, b, tol)                                                 \
  do {                                                                         \
    const double a_ = (a), b_ = (b), t_ = (tol);                               \
    if (!(fabs(a_ - b_) <= t_))                                                \
      fail_msg("%s = %.15g, expected %s = %.15g within %.3g (diff %.3g)", #a,  \
               a_, #b, b_, t_, a_ - b_);                                       \
  } while (0)

/* |a/b - 1| <= rel */
#define assert_rel(a, b, rel)                                                  \
  do {                                                                         \
    const double a_ = (a), b_ = (b), r_ = (rel);                               \
    if (!(fabs(a_ / b_ - 1.0) <= r_))                                          \
      fail_msg("%s = %.10g, expected %s = %.10g within %.3g relative "         \
               "(off by %.3g)",                                                \
               #a, a_, #b, b_, r_, a_ / b_ - 1.0);                             \
  } while (0)

#define assert_ok(expr)                                                        \
  do {                                                                         \
    const int st_ = (expr);                                                    \
    if (st_ != FLAPFE_OK)                                                      \
      fail_msg("%s returned %d (%s): %s", #expr, st_, flapfe_strerror(st_),    \
               flapfe_last_error());                                           \
  } while (0)

/* The call fails with `code` and the detail message contains `needle`. */
#define assert_fails(expr, code, needle)                                       \
  do {                                                                         \
    const int st_ = (expr);                                                    \
    if (st_ != (code))                                                         \
      fail_msg("%s returned %d (%s), expected %d; detail: %s", #expr, st_,     \
               flapfe_strerror(st_), (int)(code), flapfe_last_error());        \
    if (strstr(flapfe_last_error(), (needle)) == NULL)                         \
      fail_msg("%s: detail '%s' does not mention '%s'", #expr,                 \
               flapfe_last_error(), (needle));                                 \
  } while (0)

/* Whether the suite runs in the sanitizer build or as a second build's
 * repeat (CI sets FLAPFE_TEST_SANITIZED there, or FLAPFE_TEST_QUICK for the
 * clang build): the long physics runs, which the gcc release build checks,
 * then skip, so that the other builds see every code path in a few short runs
 * without taking the CI's time. */
/* A validation case for scripts/validate.sh (doc/validation.md): asserts
 * |a / b - 1| <= rel like assert_rel and prints one record,
 *   @validation|case|reference (its source)|tolerance|measured|pass
 * (name and ref: string literals). */
#define assert_rel_v(name, ref, a, b, rel)                                              \
  do {                                                                                \
    const double a_v = (a), b_v = (b), e_v = fabs(a_v / b_v - 1.0);                   \
    printf("@validation|%s|%s|%.3g relative|%.3g (%.6g against %.6g)|%s\n", name, ref,  \
           (double)(rel), e_v, a_v, b_v, e_v <= (rel) ? "pass" : "FAIL");             \
    assert_rel(a_v, b_v, rel);                                                        \
  } while (0)

/* A validation record for a case that is not a relative difference. */
#define test_validation(name, ref, tol_text, measured_fmt, measured, pass)              \
  printf("@validation|%s|%s|%s|" measured_fmt "|%s\n", name, ref, tol_text, measured,   \
         (pass) ? "pass" : "FAIL")

static inline int test_sanitized(void) {
  return getenv("FLAPFE_TEST_SANITIZED") != NULL || getenv("FLAPFE_TEST_QUICK") != NULL;
}

/* The node nearest to (x, y). */
static inline size_t test_node_at(const flapfe_mesh *m, double x, double y) {
  const size_t nn = flapfe_mesh_node_count(m);
  size_t best = 0;
  double bd = INFINITY;
  for (size_t i = 0; i < nn; ++i) {
    double p[2];
    if (flapfe_mesh_node_xy(m, i, p)) fail_msg("test_node_at: %s", flapfe_last_error());
    const double d = hypot(p[0] - x, p[1] - y);
    if (d < bd) bd = d, best = i;
  }
  return best;
}

/* An assembled model of the mesh with the given geometry. */
static inline flapfe_model *test_model_geometry(const flapfe_mesh *mesh, flapfe_geometry g) {
  flapfe_model_options o = FLAPFE_MODEL_OPTIONS_INIT;
  o.geometry = g;
  flapfe_model *mo = NULL;
  if (flapfe_model_create(mesh, &o, &mo) || flapfe_model_assemble(mo))
    fail_msg("test_model_geometry: %s", flapfe_last_error());
  return mo;
}

/* A uniform rectangular plate mesh [0, L] x [0, B], nx x ny elements, one
 * isotropic section, optionally clamped on x = 0. */
static inline flapfe_mesh *test_plate(double L, double B, size_t nx, size_t ny,
                                      double h, double E, double nu, double rho,
                                      int clamp) {
  double *x = malloc((nx + 1) * sizeof *x), *y = malloc((ny + 1) * sizeof *y);
  for (size_t i = 0; i <= nx; ++i) x[i] = L * (double)i / (double)nx;
  for (size_t j = 0; j <= ny; ++j) y[j] = B * (double)j / (double)ny;
  flapfe_material *m = NULL;
  flapfe_mesh *mesh = NULL;
  if (flapfe_material_create_isotropic(E, nu, rho, &m) ||
      flapfe_mesh_create_grid(x, nx + 1, y, ny + 1, NULL, 0, &mesh) ||
      flapfe_mesh_set_section(mesh, FLAPFE_ALL_ELEMENTS, m, h, 0.0) ||
      (clamp && flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0.0, 1e-12, NULL)))
    fail_msg("test_plate: %s", flapfe_last_error());
  flapfe_material_free(m);
  free(x);
  free(y);
  return mesh;
}

static inline flapfe_model *test_model(const flapfe_mesh *mesh) {
  flapfe_model *mo = NULL;
  if (flapfe_model_create(mesh, NULL, &mo) || flapfe_model_assemble(mo))
    fail_msg("test_model_geometry: %s", flapfe_last_error());
  return mo;
}

/* The lowest k modes of an assembled model by `method`, solved. */
static inline flapfe_modal *test_modes(const flapfe_model *mo, size_t k, int method) {
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  o.n_modes = k;
  o.method = method;
  flapfe_modal *md = NULL;
  if (flapfe_modal_create(mo, &o, &md) || flapfe_modal_solve(md))
    fail_msg("test_modes: %s", flapfe_last_error());
  return md;
}

/* Estimate of the largest eigenvalue of the free pencil (K, M): max over
 * unclamped DOFs of K_ii / M_ii. Full-spectrum LAPACK eigen-solvers have an
 * absolute eigenvalue error of order eps times this. */
static inline double test_lambda_max(const flapfe_model *mo) {
  const size_t n = flapfe_model_dof_count(mo), kd = flapfe_model_bandwidth(mo);
  double *kb = malloc((kd + 1) * n * sizeof *kb), *mb = malloc((kd + 1) * n * sizeof *mb);
  flapfe_model_export_band(mo, FLAPFE_MATRIX_STIFFNESS, kb, kd + 1);
  flapfe_model_export_band(mo, FLAPFE_MATRIX_MASS, mb, kd + 1);
  double lmax = 0.0;
  for (size_t r = 0; r < n; ++r) {
    int c;
    flapfe_model_dof_clamped(mo, r, &c);
    if (!c) lmax = fmax(lmax, kb[r * (kd + 1)] / mb[r * (kd + 1)]);
  }
  free(kb);
  free(mb);
  return lmax;
}

/* A nodal plate load's resultants by the rigid modes: F_z, M_x (w = y, w_y =
 * 1), M_y (w = -x, w_x = -1), about the body origin. */
static inline void test_plate_resultants(const flapfe_model *mo, const double *f, double r[3]) {
  const flapfe_mesh *me = flapfe_model_mesh(mo);
  r[0] = r[1] = r[2] = 0.0;
  for (size_t k = 0; k < flapfe_mesh_node_count(me); ++k) {
    double xy[2];
    size_t i;
    flapfe_mesh_node_xy(me, k, xy);
    flapfe_model_dof_index(mo, k, FLAPFE_DOF_W, &i);
    r[0] += f[i];
    r[1] += xy[1] * f[i] + f[i + 2];
    r[2] -= xy[0] * f[i] + f[i + 1];
  }
}

/* The factor the modal solver's AUTO choice used for the first two modes
 * of a 120 x 120 plate clamped at its root, its section 0.1 mm off its
 * mid-plane (so membrane and bending couple and the whole pencil is
 * factorised: 87 120 free DOF at kd 737, n kd^2 = 4.7e10, above the 3e10
 * from which AUTO considers CHOLMOD). */
static inline int test_auto_factor_of_large_plate(void) {
  flapfe_mesh *me = test_plate(1.0, 1.0, 120, 120, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_material *mat = NULL;
  if (flapfe_material_create_isotropic(70e9, 0.3, 2700, &mat) ||
      flapfe_mesh_set_section(me, FLAPFE_ALL_ELEMENTS, mat, 1e-3, 1e-4))
    fail_msg("test_auto_factor_of_large_plate: %s", flapfe_last_error());
  flapfe_material_free(mat);
  flapfe_model *mo = test_model(me);
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  o.n_modes = 2, o.method = FLAPFE_EIG_ARPACK, o.factor = FLAPFE_FACTOR_AUTO;
  flapfe_modal *md = NULL;
  if (flapfe_modal_create(mo, &o, &md) || flapfe_modal_solve(md))
    fail_msg("test_auto_factor_of_large_plate: %s", flapfe_last_error());
  const int used = flapfe_modal_factor_used(md);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
  return used;
}

/* The DOF vector of the plane w = c + ax x + ay y (slopes ax, ay; zero u, v,
 * twist): interpolated exactly by the BFS w functions. */
static inline void test_linear_w(const flapfe_model *mo, double c, double ax, double ay,
                                 double *w) {
  const flapfe_mesh *me = flapfe_model_mesh(mo);
  memset(w, 0, flapfe_model_dof_count(mo) * sizeof *w);
  for (size_t nd = 0; nd < flapfe_mesh_node_count(me); ++nd) {
    double xy[2];
    size_t i;
    flapfe_mesh_node_xy(me, nd, xy);
    flapfe_model_dof_index(mo, nd, FLAPFE_DOF_W, &i);
    w[i] = c + ax * xy[0] + ay * xy[1], w[i + 1] = ax, w[i + 2] = ay;
  }
}

/* The decay envelope of one mode of an integrator's state: with mphi = M phi
 * of a mass-normalised mode, eta = mphi . q, and a damped oscillator of
 * frequency w and ratio zeta has
 * eta^2 + ((eta' + zeta w eta) / w_d)^2 = A^2 e^{-2 zeta w t}. */
static inline double test_mode_envelope(const flapfe_integrator *it, const double *mphi,
                                        size_t n, double w, double zeta) {
  double *q = malloc(n * sizeof *q), *v = malloc(n * sizeof *v), eta = 0, etad = 0;
  if (flapfe_integrator_state(it, q, v, NULL, n)) fail_msg("test_mode_envelope: %s", flapfe_last_error());
  for (size_t i = 0; i < n; ++i) eta += mphi[i] * q[i], etad += mphi[i] * v[i];
  free(q), free(v);
  const double wd = w * sqrt(1 - zeta * zeta);
  return sqrt(eta * eta + pow((etad + zeta * w * eta) / wd, 2));
}


/* The 0.1 m square aluminium plate (h = 0.5 mm), nx x nx elements, clamped
 * on all four edges (the von Karman tests' plate). */
static inline flapfe_mesh *test_clamped_square(size_t nx) {
  flapfe_mesh *mesh = test_plate(0.1, 0.1, nx, nx, 5e-4, 70e9, 0.3, 2700.0, 1);
  if (flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0.1, 1e-9, NULL) ||
      flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_Y, 0.0, 1e-9, NULL) ||
      flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_Y, 0.1, 1e-9, NULL))
    fail_msg("test_clamped_square: %s", flapfe_last_error());
  return mesh;
}

/* Kinetic + strain + clamp-penalty energy of the state (q, v); work: n. */
static inline double test_mech_energy(const flapfe_model *mo, const double *q, const double *v,
                                      double *work) {
  const size_t n = flapfe_model_dof_count(mo);
  double U, T = 0.0, P = 0.0, pen;
  if (flapfe_model_internal_force(mo, q, work, n, &U) ||
      flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, v, work) || flapfe_model_penalty(mo, &pen))
    fail_msg("test_mech_energy: %s", flapfe_last_error());
  for (size_t i = 0; i < n; ++i) T += 0.5 * v[i] * work[i];
  for (size_t i = 0; i < n; ++i) {
    int c;
    if (flapfe_model_dof_clamped(mo, i, &c)) fail_msg("test_mech_energy: %s", flapfe_last_error());
    if (c) P += 0.5 * pen * q[i] * q[i];
  }
  return U + T + P;
}

#endif
