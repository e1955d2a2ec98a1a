/*
 * Von Karman element kernel (src/element/bfs_vonkarman.c, compiled in):
 * its force and tangent are the exact derivatives of its strain energy
 * (central differences), it is the linear element at rest, a finite rigid
 * rotation with the matching in-plane shortening is strain-free (the sign and
 * factor of each quadratic strain part), and a uniform stretch gives the
 * prestress stiffness of the linear element's K_G kernel (the geometric
 * tangent's sign and size).
 */
#include <lapacke.h>

#include "test_util.h"
#include "../src/element/element.h"

static void iso_section(double E, double nu, double h, double z0, double A[9], double B[9],
                        double D[9]) {
  const double c = E / (1.0 - nu * nu);
  const double q[9] = {c, c * nu, 0, c * nu, c, 0, 0, 0, 0.5 * c * (1.0 - nu)};
  flapfe__section_from_q(q, h, z0, A, B, D);
}

static double maxabs(const double *x, size_t n) {
  double m = 0.0;
  for (size_t i = 0; i < n; ++i)
    if (fabs(x[i]) > m) m = fabs(x[i]);
  return m;
}

/* A state with every DOF non-zero: in-plane ~1e-4 a, w ~ 0.05 a, slopes
 * ~0.1, twist ~0.5 / a (large enough that the quadratic parts dominate). */
static void sample_state(double a, double q[24]) {
  for (int i = 0; i < 24; ++i) {
    const double r = sin(1.7 * i + 0.3);
    switch (i % 6) {
    case 0: case 1: q[i] = 1e-4 * a * r; break;
    case 2: q[i] = 0.05 * a * r; break;
    case 3: case 4: q[i] = 0.1 * r; break;
    default: q[i] = 0.5 / a * r;
    }
  }
}

static void at_rest_it_is_the_linear_element(void **state) {
  (void)state;
  const double a = 0.3, b = 0.17;
  double A[9], B[9], D[9], K0[576], K[576], f[24], U, q[24] = {0};
  iso_section(70e9, 0.3, 1e-3, 2e-4, A, B, D);
  flapfe_gauss rule;
  assert_int_equal(flapfe__gauss_legendre(5, &rule), 0);
  flapfe__bfs_stiffness(a, b, A, B, D, &rule, K0);
  for (int assumed = 0; assumed < 2; ++assumed) {
    flapfe__bfs_vonkarman(a, b, A, B, D, &rule, assumed, q, &U, f, K);
    const double s = maxabs(K0, 576);
    for (int i = 0; i < 576; ++i) assert_near(K[i], K0[i], 1e-13 * s);
    assert_near(U, 0.0, 0.0);
    assert_near(maxabs(f, 24), 0.0, 0.0);
    /* a small state: f = K0 q to first order. At 1e-12 of the sample state
     * the quadratic strains, slope^2 ~ 1e-26, are 1e-10 of the in-plane
     * ones, u / a ~ 1e-16: 1e-8 is the small-load budget */
    sample_state(a, q);
    for (int i = 0; i < 24; ++i) q[i] *= 1e-12;
    flapfe__bfs_vonkarman(a, b, A, B, D, &rule, assumed, q, &U, f, NULL);
    double fl[24];
    for (int i = 0; i < 24; ++i) {
      fl[i] = 0.0;
      for (int j = 0; j < 24; ++j) fl[i] += K0[i + 24 * j] * q[j];
    }
    const double fs = maxabs(fl, 24);
    for (int i = 0; i < 24; ++i) assert_near(f[i], fl[i], 1e-8 * fs);
    memset(q, 0, sizeof q);
  }
}

/* Central differences of a quartic energy and a cubic force: truncation
 * h^2/6 |third derivative| ~ 1e-9 relative at h = 1e-5 of each DOF's scale,
 * round-off ~1e-16 / 1e-5; 1e-6 relative to the largest entry is the
 * issue's budget with a margin of 100 over both. */
static void force_and_tangent_are_the_energy_derivatives(void **state) {
  (void)state;
  const double a = 0.03, b = 0.02;
  double A[9], B[9], D[9], q[24];
  iso_section(70e9, 0.3, 5e-4, 1e-4, A, B, D);
  flapfe_gauss rule;
  assert_int_equal(flapfe__gauss_legendre(5, &rule), 0);
  sample_state(a, q);
  for (int assumed = 0; assumed < 2; ++assumed) {
    double f[24], K[576];
    flapfe__bfs_vonkarman(a, b, A, B, D, &rule, assumed, q, NULL, f, K);
    const double fs = maxabs(f, 24);
    double Kd[576];
    for (int j = 0; j < 24; ++j) {
      const double h = 1e-5 * (fabs(q[j]) + 1e-6);
      double qp[24], qm[24], fp[24], fm[24], Up, Um;
      memcpy(qp, q, sizeof qp), memcpy(qm, q, sizeof qm);
      qp[j] += h, qm[j] -= h;
      flapfe__bfs_vonkarman(a, b, A, B, D, &rule, assumed, qp, &Up, fp, NULL);
      flapfe__bfs_vonkarman(a, b, A, B, D, &rule, assumed, qm, &Um, fm, NULL);
      /* f_j against the energy, scaled by the DOF's own force scale */
      const double fj = (Up - Um) / (2.0 * h);
      double kj = 0.0;
      for (int i = 0; i < 24; ++i) {
        Kd[i + 24 * j] = (fp[i] - fm[i]) / (2.0 * h);
        kj = fmax(kj, fabs(K[i + 24 * j]));
      }
      assert_near(f[j], fj, 1e-6 * (fabs(f[j]) + 1e-3 * fs));
      for (int i = 0; i < 24; ++i) assert_near(K[i + 24 * j], Kd[i + 24 * j], 1e-6 * kj);
    }
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) assert_near(K[i + 24 * j], K[j + 24 * i], 0.0);
  }
}

/* w = th x + ph y is a finite rotation of the plane; with
 * u = -(th^2 / 2) x - th ph y / 2, v = -(ph^2 / 2) y - th ph x / 2 every von
 * Karman strain vanishes exactly (eps_x = -th^2/2 + th^2/2, gamma =
 * -th ph + th ph), so the energy and the force are zero to round-off. A
 * quadratic part with the wrong sign or factor leaves th^4-sized strain. */
static void a_rotation_with_its_shortening_is_strain_free(void **state) {
  (void)state;
  const double a = 0.05, b = 0.03, th = 0.2, ph = -0.15;
  double A[9], B[9], D[9];
  iso_section(70e9, 0.3, 5e-4, 0.0, A, B, D);
  flapfe_gauss rule;
  assert_int_equal(flapfe__gauss_legendre(5, &rule), 0);
  const double xy[4][2] = {{0, 0}, {a, 0}, {a, b}, {0, b}};
  double q[24], q0[24];
  for (int k = 0; k < 4; ++k) {
    const double x = xy[k][0], y = xy[k][1];
    q[6 * k + 0] = -0.5 * th * th * x - 0.5 * th * ph * y;
    q[6 * k + 1] = -0.5 * ph * ph * y - 0.5 * th * ph * x;
    q[6 * k + 2] = th * x + ph * y;
    q[6 * k + 3] = th, q[6 * k + 4] = ph, q[6 * k + 5] = 0.0;
  }
  memcpy(q0, q, sizeof q0);
  for (int k = 0; k < 4; ++k) q0[6 * k] = q0[6 * k + 1] = 0.0; /* no shortening */
  for (int assumed = 0; assumed < 2; ++assumed) {
    double U, U0, f[24], f0[24];
    flapfe__bfs_vonkarman(a, b, A, B, D, &rule, assumed, q, &U, f, NULL);
    flapfe__bfs_vonkarman(a, b, A, B, D, &rule, assumed, q0, &U0, f0, NULL);
    assert_true(U0 > 0.0);
    assert_near(U, 0.0, 1e-12 * U0);
    assert_near(maxabs(f, 24), 0.0, 1e-10 * maxabs(f0, 24));
  }
}

/* A uniform stretch u = ex x, v = ey y (w = 0) has N = A (ex, ey, 0), and the
 * tangent's w block less the linear one is the prestress stiffness of that
 * N: the linear element's K_G kernel (patch-tested in test_element). */
static void stretch_gives_the_prestress_stiffness(void **state) {
  (void)state;
  const double a = 0.04, b = 0.025, ex = 2e-4, ey = -7e-5;
  double A[9], B[9], D[9];
  iso_section(70e9, 0.3, 5e-4, 0.0, A, B, D);
  flapfe_gauss rule;
  assert_int_equal(flapfe__gauss_legendre(5, &rule), 0);
  const double xy[4][2] = {{0, 0}, {a, 0}, {a, b}, {0, b}};
  double q[24] = {0}, K[576], K0[576], kg[256], nres[75];
  for (int k = 0; k < 4; ++k) q[6 * k] = ex * xy[k][0], q[6 * k + 1] = ey * xy[k][1];
  const double N[3] = {A[0] * ex + A[3] * ey, A[1] * ex + A[4] * ey, 0.0};
  for (int p = 0; p < 25; ++p) memcpy(nres + 3 * p, N, sizeof N);
  flapfe__bfs_geometric(a, b, &rule, nres, kg);
  flapfe__bfs_stiffness(a, b, A, B, D, &rule, K0);
  const double s = maxabs(kg, 256);
  assert_true(s > 0.0);
  for (int assumed = 0; assumed < 2; ++assumed) {
    flapfe__bfs_vonkarman(a, b, A, B, D, &rule, assumed, q, NULL, NULL, K);
    for (int g = 0; g < 16; ++g)
      for (int e = 0; e < 16; ++e) {
        const int i = flapfe__bfs_wdof(e), j = flapfe__bfs_wdof(g);
        assert_near(K[i + 24 * j] - K0[i + 24 * j], kg[e + 16 * g], 1e-9 * s);
      }
  }
}

/* Locking, shown on the end-moment strip (length 1, width 0.1, thickness
 * 0.01, nu = 0, one element across, clamped at x = 0; an end moment bending
 * it to phi = M L / EI = 0.5 rad). Von Karman's exact answer is W = phi L / 2
 * (no axial force: the strip shortens freely). Assembled and solved here by
 * dense Newton from the kernel alone. The assumed strain gets it on every
 * mesh (the bilinear u can cancel each element's mean of w_x^2 / 2); the
 * pointwise strains cannot cancel w_x^2 / 2 inside an element, the strip
 * stretches: W is 85 % short on 2 elements and still 50 % short on 16,
 * converging only slowly as the elements shrink. */
static double strip_tip(size_t nx, int assumed) {
  const double L = 1.0, B = 0.1, h = 0.01, E = 1e9, EI = E * B * h * h * h / 12.0, phi = 0.5;
  const double a = L / (double)nx;
  double A[9], Bm[9], D[9];
  iso_section(E, 0.0, h, 0.0, A, Bm, D);
  flapfe_gauss rule;
  assert_int_equal(flapfe__gauss_legendre(5, &rule), 0);
  const size_t nn = 2 * (nx + 1), n = 6 * nn;
  double *q = calloc(n, 8), *f = calloc(n, 8), *r = calloc(n, 8), *T = calloc(n * n, 8);
  lapack_int *piv = calloc(n, sizeof *piv);
  const double m = phi * EI / L / B; /* moment per width at x = L */
  const size_t t0 = nx, t1 = 2 * nx + 1; /* the tip nodes (y = 0, y = B) */
  f[6 * t0 + 3] = f[6 * t1 + 3] = 0.5 * m * B;
  f[6 * t0 + 5] = m * B * B / 12.0, f[6 * t1 + 5] = -m * B * B / 12.0;
  for (int it = 0, inc = 1; inc <= 10; ++it) {
    for (size_t i = 0; i < n; ++i) r[i] = 0.1 * inc * f[i];
    memset(T, 0, n * n * 8);
    for (size_t e = 0; e < nx; ++e) {
      const size_t c[4] = {e, e + 1, e + 2 + nx, e + 1 + nx};
      double qe[24], fe[24], ke[576];
      for (int k = 0; k < 4; ++k)
        for (int d = 0; d < 6; ++d) qe[6 * k + d] = q[6 * c[k] + (size_t)d];
      flapfe__bfs_vonkarman(a, B, A, Bm, D, &rule, assumed, qe, NULL, fe, ke);
      for (int i = 0; i < 24; ++i) {
        const size_t gi = 6 * c[i / 6] + (size_t)(i % 6);
        r[gi] -= fe[i];
        for (int j = 0; j < 24; ++j) T[gi + n * (6 * c[j / 6] + (size_t)(j % 6))] += ke[i + 24 * j];
      }
    }
    /* clamp x = 0 (nodes 0 and nx + 1) by replacing their rows */
    const size_t cl[2] = {0, nx + 1};
    for (int k = 0; k < 2; ++k)
      for (int d = 0; d < 6; ++d) {
        const size_t g = 6 * cl[k] + (size_t)d;
        for (size_t j = 0; j < n; ++j) T[g + n * j] = T[j + n * g] = 0.0;
        T[g + n * g] = 1.0, r[g] = 0.0;
      }
    double rn = 0.0, fn = 0.0;
    for (size_t i = 0; i < n; ++i) rn += r[i] * r[i], fn += f[i] * f[i];
    if (rn <= 1e-18 * fn) { /* 1e-9 relative: the next of ten load increments */
      ++inc, it = 0;
      continue;
    }
    assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, T, (lapack_int)n, piv, r,
                                   (lapack_int)n), 0);
    for (size_t i = 0; i < n; ++i) q[i] += r[i];
    assert_true(it < 30);
  }
  const double W = q[6 * t0 + 2] / (phi * L / 2.0);
  free(q), free(f), free(r), free(T), free(piv);
  return W;
}

static void the_assumed_strain_does_not_lock(void **state) {
  (void)state;
  double prev_err = INFINITY;
  for (size_t nx = 2; nx <= 16; nx *= 2) {
    const double ok = strip_tip(nx, 1), locked = strip_tip(nx, 0);
    assert_near(ok, 1.0, 1e-9);
    const double err = 1.0 - locked;
    if (nx == 16) assert_true(err > 0.4); /* measured: 85 % short at 2, 50 % at 16 */
    assert_true(err > 0.0 && err < prev_err); /* converging from the stiff side */
    prev_err = err;
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(at_rest_it_is_the_linear_element),
      cmocka_unit_test(force_and_tangent_are_the_energy_derivatives),
      cmocka_unit_test(a_rotation_with_its_shortening_is_strain_free),
      cmocka_unit_test(stretch_gives_the_prestress_stiffness),
      cmocka_unit_test(the_assumed_strain_does_not_lock),
  };
  return cmocka_run_group_tests_name("vonkarman", tests, NULL, NULL);
}
