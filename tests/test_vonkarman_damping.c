/*
 * Stiffness-proportional damping of the von Karman plate, consistent with
 * its strains (src/element/bfs_vonkarman_viscous.c, compiled in; theory
 * section 16, "Damping"). The viscous force is b K_mat(q) q': the material
 * tangent int B~^T C B~ (the tangent less its geometric part) applied to the
 * velocity, so it acts on the rate of the model's own strains. Pinned here:
 *  - it vanishes, to round-off, for the motions whose von Karman membrane
 *    strain rate is zero: the inward in-plane relief of a bending strip
 *    (what the linear b K q' resisted with the whole membrane stiffness,
 *    0.7's artefact, shown beside it) and a rigid rotation with its second-
 *    order shortening; for an exact finite rotation it is of the order
 *    von Karman neglects (theta^2 / 2 of the linear form's);
 *  - it is the material part of the kernel's tangent (a second route: the
 *    tangent's closed-form Gram products, the force by sum factorisation),
 *    for a plain and an offset (coupled) section, assumed and pointwise
 *    strains;
 *  - K_mat is symmetric and its power q'.f >= 0 (dissipation).
 * Tolerances: round-off of the element's sums (1e-11 of the largest term);
 * the rotation's theta^2 / 2 with 10 % for its theta^4 rest.
 */
#include "test_util.h"
#include "../src/element/element.h"

static void iso_section(double E, double nu, double h, double z0, double A[9], double B[9],
                        double D[9]) {
  const double c = E / (1.0 - nu * nu);
  const double q[9] = {c, c * nu, 0, c * nu, c, 0, 0, 0, 0.5 * c * (1.0 - nu)};
  flapfe__section_from_q(q, h, z0, A, B, D);
}

static double maxabs(const double *x, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m = fmax(m, fabs(x[i]));
  return m;
}

static void mv24(const double *K, const double *x, double *y) {
  for (int i = 0; i < 24; ++i) {
    double s = 0.0;
    for (int j = 0; j < 24; ++j) s += K[i + 24 * j] * x[j];
    y[i] = s;
  }
}

/* The whole viscous force per unit b: K_e qd + the kernel's part beyond. */
static void viscous(double a, double b, const double A[9], const double B[9], const double D[9],
                    const flapfe_gauss *rule, int assumed, const double q[24],
                    const double qd[24], double f[24], double flin[24]) {
  double Ke[576], fn[24];
  flapfe__bfs_stiffness(a, b, A, B, D, rule, Ke);
  mv24(Ke, qd, flin);
  flapfe__bfs_vonkarman_viscous_nl(a, b, A, B, rule, assumed, q, qd, fn);
  for (int i = 0; i < 24; ++i) f[i] = flin[i] + fn[i];
}

/* One element [0, a] x [0, b] bent into w = k x^2 / 2 with the in-plane
 * relief u = -k^2 a^2 x / 6 that the assumed strain needs (the element mean
 * of w_x^2 / 2 is k^2 a^2 / 6): membrane strain-free, curvature -k. Moving
 * along the family (k' = 1): w' = x^2 / 2, w_x' = x, u' = -k a^2 x / 3; the
 * von Karman strain rate u_x' + P(w_x w_x') = -k a^2 / 3 + k a^2 / 3 = 0,
 * so the whole viscous force is the bending one, K_e applied to the w part
 * of the velocity (a symmetric section: no coupling). The linear K_e q'
 * resists u' with the membrane stiffness: its in-plane rows are the
 * artefact. */
static void bending_relief_is_not_damped(void **state) {
  (void)state;
  const double a = 0.01, b = 0.006;
  double A[9], B[9], D[9];
  iso_section(7e9, 0.25, 1e-4, 0.0, A, B, D);
  flapfe_gauss rule;
  assert_int_equal(flapfe__gauss_legendre(5, &rule), 0);
  const double xs[4] = {0, a, a, 0};
  for (double k = 5.0; k <= 40.0; k *= 2.0) { /* slopes k a = 0.05 .. 0.4 */
    double q[24] = {0}, qd[24] = {0}, qw[24] = {0}, f[24], flin[24], fb[24], Ke[576];
    for (int n = 0; n < 4; ++n) {
      const double x = xs[n];
      q[6 * n] = -k * k * a * a * x / 6.0, q[6 * n + 2] = 0.5 * k * x * x, q[6 * n + 3] = k * x;
      qd[6 * n] = -k * a * a * x / 3.0, qd[6 * n + 2] = 0.5 * x * x, qd[6 * n + 3] = x;
      qw[6 * n + 2] = qd[6 * n + 2], qw[6 * n + 3] = qd[6 * n + 3];
    }
    { /* the assumed strain only: the pointwise one locks, the strip stretches */
      viscous(a, b, A, B, D, &rule, 1, q, qd, f, flin);
      flapfe__bfs_stiffness(a, b, A, B, D, &rule, Ke);
      mv24(Ke, qw, fb);
      const double scale = maxabs(flin, 24);
      double inplane = 0.0, lin_inplane = 0.0;
      for (int n = 0; n < 4; ++n)
        for (int d = 0; d < 2; ++d)
          inplane = fmax(inplane, fabs(f[6 * n + d])),
          lin_inplane = fmax(lin_inplane, fabs(flin[6 * n + d]));
      printf("    k a = %.2f: in-plane viscous force %.2e, the linear b K q' %.2e\n", k * a,
             inplane, lin_inplane);
      assert_true(lin_inplane > 1e-3 * scale); /* the artefact is there to remove */
      for (int i = 0; i < 24; ++i) assert_near(f[i], fb[i], 1e-11 * scale);
    }
  }
}

/* w = th x + ph y with u = -(th^2/2) x - th ph y / 2, v = -(ph^2/2) y -
 * th ph x / 2 is strain-free for every th, ph: moving along it the viscous
 * force is zero to round-off. An exact rotation about y, u = (cos th - 1) x,
 * w = sin th x, has the strain rate -sin th (1 - cos th) th' where the linear
 * form sees u_x' = -sin th th': a force theta^2 / 2 of the linear form's. */
static void rigid_rotation_is_not_damped(void **state) {
  (void)state;
  const double a = 0.05, b = 0.03;
  double A[9], B[9], D[9];
  iso_section(70e9, 0.3, 5e-4, 0.0, A, B, D);
  flapfe_gauss rule;
  assert_int_equal(flapfe__gauss_legendre(5, &rule), 0);
  const double xy[4][2] = {{0, 0}, {a, 0}, {a, b}, {0, b}};
  const double th = 0.2, ph = -0.15, thd = 3.0, phd = 2.0;
  for (int assumed = 0; assumed < 2; ++assumed) {
    double q[24], qd[24], f[24], flin[24];
    for (int k = 0; k < 4; ++k) {
      const double x = xy[k][0], y = xy[k][1];
      q[6 * k + 0] = -0.5 * th * th * x - 0.5 * th * ph * y;
      q[6 * k + 1] = -0.5 * ph * ph * y - 0.5 * th * ph * x;
      q[6 * k + 2] = th * x + ph * y;
      q[6 * k + 3] = th, q[6 * k + 4] = ph, q[6 * k + 5] = 0.0;
      qd[6 * k + 0] = -th * thd * x - 0.5 * (thd * ph + th * phd) * y;
      qd[6 * k + 1] = -ph * phd * y - 0.5 * (thd * ph + th * phd) * x;
      qd[6 * k + 2] = thd * x + phd * y;
      qd[6 * k + 3] = thd, qd[6 * k + 4] = phd, qd[6 * k + 5] = 0.0;
    }
    viscous(a, b, A, B, D, &rule, assumed, q, qd, f, flin);
    assert_true(maxabs(flin, 24) > 0.0);
    assert_near(maxabs(f, 24), 0.0, 1e-11 * maxabs(flin, 24));
  }
  for (double t = 0.05; t <= 0.2; t *= 2.0) { /* exact rotations */
    double q[24] = {0}, qd[24] = {0}, f[24], flin[24];
    for (int k = 0; k < 4; ++k) {
      const double x = xy[k][0];
      q[6 * k] = (cos(t) - 1.0) * x, q[6 * k + 2] = sin(t) * x, q[6 * k + 3] = sin(t);
      qd[6 * k] = -sin(t) * x, qd[6 * k + 2] = cos(t) * x, qd[6 * k + 3] = cos(t);
    }
    viscous(a, b, A, B, D, &rule, 1, q, qd, f, flin);
    const double ratio = maxabs(f, 24) / maxabs(flin, 24);
    printf("    exact rotation %.2f rad: viscous / linear form %.3e (theta^2 / 2 = %.3e)\n", t,
           ratio, 0.5 * t * t);
    assert_true(ratio < 1.1 * 0.5 * t * t && ratio > 0.5 * 0.5 * t * t);
  }
}

/* A state with every DOF non-zero (slopes ~0.1, twist ~0.5 / a) and two
 * velocities. */
static void sample(double a, double s, double q[24]) {
  for (int i = 0; i < 24; ++i) {
    const double r = sin(1.7 * i + s);
    switch (i % 6) {
    case 0: case 1: q[i] = 1e-4 * a * r; break;
    case 2: q[i] = 0.05 * a * r; break;
    case 3: case 4: q[i] = 0.1 * r; break;
    default: q[i] = 0.5 / a * r;
    }
  }
}

/* f_v = K_mat(q) qd, K_mat = K_e + (K_nl at mscale 2 - K_nl at mscale 1):
 * the tangent's material part, by the tangent's own route. Then K_mat's
 * symmetry (qd1.f(qd2) = qd2.f(qd1)) and the power qd.f > 0. */
static void it_is_the_material_tangent(void **state) {
  (void)state;
  const double a = 0.02, b = 0.013;
  flapfe_gauss rule;
  assert_int_equal(flapfe__gauss_legendre(5, &rule), 0);
  for (int sec = 0; sec < 2; ++sec) {
    double A[9], B[9], D[9];
    iso_section(7e9, 0.25, 1e-4, sec ? 3e-5 : 0.0, A, B, D); /* sec 1: an offset section */
    for (int assumed = 0; assumed < 2; ++assumed) {
      double q[24], qd1[24], qd2[24], K1[576], K2[576], Ke[576], Km[576];
      sample(a, 0.3, q), sample(a, 1.1, qd1), sample(a, 2.9, qd2);
      flapfe__bfs_stiffness(a, b, A, B, D, &rule, Ke);
      flapfe__bfs_vonkarman_nl_scaled(a, b, A, B, D, &rule, assumed, q, 1.0, NULL, NULL, K1);
      flapfe__bfs_vonkarman_nl_scaled(a, b, A, B, D, &rule, assumed, q, 2.0, NULL, NULL, K2);
      for (int i = 0; i < 576; ++i) Km[i] = Ke[i] + K2[i] - K1[i];
      double f1[24], f2[24], l1[24], l2[24], g1[24];
      viscous(a, b, A, B, D, &rule, assumed, q, qd1, f1, l1);
      viscous(a, b, A, B, D, &rule, assumed, q, qd2, f2, l2);
      mv24(Km, qd1, g1);
      const double s = maxabs(f1, 24);
      for (int i = 0; i < 24; ++i) assert_near(f1[i], g1[i], 1e-10 * s);
      double p12 = 0.0, p21 = 0.0, p11 = 0.0, p11lin = 0.0;
      for (int i = 0; i < 24; ++i)
        p12 += qd1[i] * f2[i], p21 += qd2[i] * f1[i], p11 += qd1[i] * f1[i],
            p11lin += qd1[i] * l1[i];
      assert_near(p12, p21, 1e-10 * fabs(p11));
      assert_true(p11 > 0.0);
      /* the non-linear part matters here (else the test proves nothing) */
      assert_true(fabs(p11 - p11lin) > 1e-3 * p11);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bending_relief_is_not_damped),
      cmocka_unit_test(rigid_rotation_is_not_damped),
      cmocka_unit_test(it_is_the_material_tangent),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
