/*
 * Every rotating-frame term pinned by a closed form, for a general rigid
 * state (all components of omega, omega_dot and a0 non-zero) on a plate that
 * is not centred on any axis ([0.2, 1.2] x [-0.3, 0.4]):
 *  - rigid-field projections: for unit translation fields t_a, t_b,
 *    t_a^T G t_b = 2 m e_a . (omega x e_b), t_a^T K_wd t_b = m e_a . (omega_dot x e_b),
 *    t_a^T K_ww t_b = m e_a . (omega x (omega x e_b)), and for the small-rotation
 *    field r_k about e_k, r_k^T G t_b = 2 e_k . (m c x (omega x e_b));
 *  - the inertial load: t_a^T F_in = -m e_a . (a0 + omega_dot x c + omega x (omega x c)),
 *    r_k^T F_in = -e_k . (m c x a0 + J omega_dot + omega x J omega), J about the origin;
 *  - the dynamic stiffening: for w = x (w_x = 1), w^T K_G w = int N_xx dA =
 *    int b_x (x - x0) dA by parts from the clamped edge x = x0 (the strip
 *    method's definition; the membrane method's virtual work with u* = x - x0);
 *  - the Coriolis term in a step: a free plate spinning at Omega about x with a
 *    uniform normal velocity V accelerates at 2 Omega V + Omega^2 y along y;
 *  - root loads: the inertial part about a reference point off the origin
 *    against the closed forms above, signs included; weight under a0;
 *  - generalized-alpha at rho_inf = 0.2 and 0.8 (alpha_m != 0) against an
 *    independent single-mode recursion of Chung & Hulbert (1993);
 *  - Rayleigh damping from two ratios: modes 1 and 3 decay at the promised
 *    zeta.
 * Quadrature makes all the projections exact: the tolerances are round-off.
 */
#include "test_util.h"

static const double PI = 3.14159265358979323846;
static const double X0 = 0.2, X1 = 1.2, Y0 = -0.3, Y1 = 0.4, H = 2e-3, RHO = 2700;

static flapfe_mesh *offset_plate(int clamp) {
  double x[7], y[5];
  for (int i = 0; i <= 6; ++i) x[i] = X0 + (X1 - X0) * i / 6;
  for (int j = 0; j <= 4; ++j) y[j] = Y0 + (Y1 - Y0) * j / 4;
  flapfe_material *m = NULL;
  flapfe_mesh *me = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, RHO, &m));
  assert_ok(flapfe_mesh_create_grid(x, 7, y, 5, NULL, 0, &me));
  assert_ok(flapfe_mesh_set_section(me, FLAPFE_ALL_ELEMENTS, m, H, 0.0));
  if (clamp) assert_ok(flapfe_mesh_clamp_line(me, FLAPFE_AXIS_X, X0, 1e-12, NULL));
  flapfe_material_free(m);
  return me;
}

/* Moments of the rectangle: <x^k> etc. over area; mass m. */
static double mean_pow(double a, double b, int k) {
  return (pow(b, k + 1) - pow(a, k + 1)) / ((k + 1) * (b - a));
}
static double mass(void) { return RHO * H * (X1 - X0) * (Y1 - Y0); }
static void inertia(double J[9], double c[3]) {
  const double m = mass(), xx = mean_pow(X0, X1, 2), yy = mean_pow(Y0, Y1, 2);
  const double xy = mean_pow(X0, X1, 1) * mean_pow(Y0, Y1, 1);
  const double Jl[9] = {m * yy, -m * xy, 0, -m * xy, m * xx, 0, 0, 0, m * (xx + yy)};
  memcpy(J, Jl, sizeof Jl);
  c[0] = mean_pow(X0, X1, 1), c[1] = mean_pow(Y0, Y1, 1), c[2] = 0.0;
}

static void cross(const double a[3], const double b[3], double r[3]) {
  r[0] = a[1] * b[2] - a[2] * b[1], r[1] = a[2] * b[0] - a[0] * b[2], r[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static double vdot(const double *a, const double *b, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

/* Rigid fields: k = 0, 1, 2 translations, 3, 4, 5 small rotations about
 * x, y, z through the origin (w = 1, y, -x are planes: test_linear_w). */
static void rigid_field(const flapfe_model *mo, int k, double *f) {
  if (k >= 2 && k <= 4) {
    test_linear_w(mo, k == 2 ? 1.0 : 0.0, k == 4 ? -1.0 : 0.0, k == 3 ? 1.0 : 0.0, f);
    return;
  }
  const flapfe_mesh *me = flapfe_model_mesh(mo);
  memset(f, 0, flapfe_model_dof_count(mo) * sizeof *f);
  for (size_t n = 0; n < flapfe_mesh_node_count(me); ++n) {
    double xy[2];
    size_t i;
    flapfe_mesh_node_xy(me, n, xy);
    flapfe_model_dof_index(mo, n, FLAPFE_DOF_U, &i);
    if (k < 2) f[i + (size_t)k] = 1.0;                      /* u or v */
    else f[i] = -xy[1], f[i + 1] = xy[0];                    /* in-plane rotation */
  }
}

static flapfe_rigid_state general_state(void) {
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0;
  const double w[3] = {1.3, -2.1, 0.7}, wd[3] = {-4.0, 2.5, 3.3}, a0[3] = {0.9, -1.7, 2.2};
  memcpy(s.omega, w, sizeof w), memcpy(s.omega_dot, wd, sizeof wd), memcpy(s.a0, a0, sizeof a0);
  return s;
}

static void rigid_projections(void **state) {
  (void)state;
  flapfe_mesh *me = offset_plate(1);
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  const flapfe_rigid_state s = general_state();
  assert_ok(flapfe_model_set_state(mo, &s));
  const size_t n = flapfe_model_dof_count(mo);
  double *t[6], *y = malloc(n * sizeof *y), *F = malloc(n * sizeof *F);
  for (int k = 0; k < 6; ++k) t[k] = malloc(n * sizeof *t[k]), rigid_field(mo, k, t[k]);
  const double m = mass();
  double J[9], c[3];
  inertia(J, c);
  const double e[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double scale = m * 10.0; /* |omega|^2, |omega_dot| ~ 10 */
  for (int b = 0; b < 3; ++b) {
    double wxe[3], wdxe[3], wwxe[3], cw[3];
    cross(s.omega, e[b], wxe), cross(s.omega_dot, e[b], wdxe), cross(s.omega, wxe, wwxe);
    cross(c, wxe, cw);
    assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_GYROSCOPIC, t[b], y));
    for (int a = 0; a < 3; ++a) assert_near(vdot(t[a], y, n), 2 * m * dot(e[a], wxe), 1e-12 * scale);
    for (int k = 0; k < 3; ++k) assert_near(vdot(t[3 + k], y, n), 2 * m * dot(e[k], cw), 1e-12 * scale);
    assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_EULER, t[b], y));
    for (int a = 0; a < 3; ++a) assert_near(vdot(t[a], y, n), m * dot(e[a], wdxe), 1e-12 * scale);
    assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_SPIN_SOFTENING, t[b], y));
    for (int a = 0; a < 3; ++a) assert_near(vdot(t[a], y, n), m * dot(e[a], wwxe), 1e-12 * scale);
  }
  /* the inertial load */
  assert_ok(flapfe_model_inertial_load(mo, F, n));
  double wdc[3], wc[3], wwc[3], acc[3], ca0[3], Jw[3], Jwd[3], wJw[3];
  cross(s.omega_dot, c, wdc), cross(s.omega, c, wc), cross(s.omega, wc, wwc), cross(c, s.a0, ca0);
  for (int i = 0; i < 3; ++i) {
    acc[i] = s.a0[i] + wdc[i] + wwc[i];
    Jw[i] = Jwd[i] = 0;
    for (int k = 0; k < 3; ++k) Jw[i] += J[i + 3 * k] * s.omega[k], Jwd[i] += J[i + 3 * k] * s.omega_dot[k];
  }
  cross(s.omega, Jw, wJw);
  for (int a = 0; a < 3; ++a) {
    assert_near(vdot(t[a], F, n), -m * acc[a], 1e-12 * scale);
    assert_near(vdot(t[3 + a], F, n), -(m * ca0[a] + Jwd[a] + wJw[a]), 1e-12 * scale);
  }
  for (int k = 0; k < 6; ++k) free(t[k]);
  free(y), free(F);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* int b_x (x - x0) dA, b = -rho h (a0 + w' x X + w x (w x X)), X = (x, y, 0). */
static double kg_energy_reference(const flapfe_rigid_state *s) {
  const double *w = s->omega, *wd = s->omega_dot, *a0 = s->a0, rh = RHO * H;
  const double w2 = dot(w, w), A = (X1 - X0) * (Y1 - Y0);
  const double mx = mean_pow(X0, X1, 1), mxx = mean_pow(X0, X1, 2), my = mean_pow(Y0, Y1, 1);
  /* b_x / (-rho h) = a0_x - w'_z y + w_x (w_x x + w_y y) - |w|^2 x = p + q x + r y */
  const double p = a0[0], q = w[0] * w[0] - w2, r = -wd[2] + w[0] * w[1];
  /* int (p + q x + r y)(x - x0) dA, x and y independent on the rectangle */
  return -rh * A * (p * (mx - X0) + q * (mxx - X0 * mx) + r * my * (mx - X0));
}

static void geometric_stiffness_energy(void **state) {
  (void)state;
  const flapfe_stiffening methods[2] = {FLAPFE_STIFFENING_STRIP, FLAPFE_STIFFENING_MEMBRANE};
  for (int k = 0; k < 2; ++k) {
    flapfe_mesh *me = offset_plate(1);
    flapfe_model *mo = test_model(me);
    assert_ok(flapfe_model_setup_rotation(mo, methods[k]));
    const flapfe_rigid_state s = general_state();
    assert_ok(flapfe_model_set_state(mo, &s));
    const size_t n = flapfe_model_dof_count(mo);
    double *w = calloc(n, sizeof *w), *y = malloc(n * sizeof *y);
    test_linear_w(mo, 0.0, 1.0, 0.0, w); /* w = x */
    assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_GEOMETRIC, w, y));
    const double ref = kg_energy_reference(&s);
    /* exact for both: the strip integral by parts, the membrane by virtual work
     * with u* = x - x0 (in the element space and zero on the clamp, so the
     * penalty does no work): round-off (seen: < 1e-14) */
    assert_near(vdot(w, y, n), ref, 1e-12 * fabs(ref));
    free(w), free(y);
    flapfe_model_free(mo);
    flapfe_mesh_free(me);
  }
}

/* The strip method with both ends of a strip free (the chordwise strips of a
 * plate clamped at x = x0): each point integrates towards the free end its
 * force points to. Spinning about x, b_y = rho h w^2 y points away from y = 0,
 * so N_yy = rho h w^2 (y1^2 - y^2)/2 for y > 0 and (y0^2 - y^2)/2 for y < 0,
 * and for w = y: w^T K_G w = int N_yy dA = rho h w^2 Lx (y1^3 + |y0|^3)/3
 * (the grid has a line at y = 0, so the kink is on an element edge and the
 * quadrature is exact). */
static void strip_method_both_ends_free(void **state) {
  (void)state;
  double x[7], y[8];
  for (int i = 0; i <= 6; ++i) x[i] = X0 + (X1 - X0) * i / 6;
  for (int j = 0; j <= 7; ++j) y[j] = -0.3 + 0.1 * j;
  flapfe_material *m = NULL;
  flapfe_mesh *me = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, RHO, &m));
  assert_ok(flapfe_mesh_create_grid(x, 7, y, 8, NULL, 0, &me));
  assert_ok(flapfe_mesh_set_section(me, FLAPFE_ALL_ELEMENTS, m, H, 0.0));
  assert_ok(flapfe_mesh_clamp_line(me, FLAPFE_AXIS_X, X0, 1e-12, NULL));
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0;
  const double W = 3.0;
  s.omega[0] = W;
  assert_ok(flapfe_model_set_state(mo, &s));
  const size_t n = flapfe_model_dof_count(mo);
  double *w = calloc(n, sizeof *w), *r = malloc(n * sizeof *r);
  test_linear_w(mo, 0.0, 0.0, 1.0, w); /* w = y */
  assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_GEOMETRIC, w, r));
  const double ref = RHO * H * W * W * (X1 - X0) * (pow(0.4, 3) + pow(0.3, 3)) / 3;
  assert_near(vdot(w, r, n), ref, 1e-12 * ref);
  free(w), free(r);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
  flapfe_material_free(m);
}

static int spin_about_x(double t, flapfe_flap_pitch *o, void *user) {
  memset(o, 0, sizeof *o);
  o->beta = *(double *)user * t, o->beta_dot = *(double *)user;
  return 0;
}

static void coriolis_acceleration(void **state) {
  (void)state;
  flapfe_mesh *me = offset_plate(0); /* free: nothing holds the plate */
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  double Om = 3.0;
  const double V = 0.7;
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_flap_pitch(spin_about_x, &Om, NULL, &k));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  const size_t n = flapfe_model_dof_count(mo);
  double *v = calloc(n, sizeof *v), *a = malloc(n * sizeof *a);
  const flapfe_mesh *mm = flapfe_model_mesh(mo);
  for (size_t nd = 0; nd < flapfe_mesh_node_count(mm); ++nd) {
    size_t i;
    flapfe_model_dof_index(mo, nd, FLAPFE_DOF_W, &i);
    v[i] = V;
  }
  assert_ok(flapfe_integrator_set_state(it, 0.0, NULL, v));
  assert_ok(flapfe_integrator_state(it, NULL, NULL, a, n));
  /* a = -2 omega x v - omega x (omega x X) = (0, 2 Omega V + Omega^2 y, 0) */
  for (size_t nd = 0; nd < flapfe_mesh_node_count(mm); ++nd) {
    double xy[2];
    size_t i;
    flapfe_mesh_node_xy(mm, nd, xy);
    flapfe_model_dof_index(mo, nd, FLAPFE_DOF_U, &i);
    assert_near(a[i], 0.0, 1e-11);
    assert_near(a[i + 1], 2 * Om * V + Om * Om * xy[1], 1e-11);
    assert_near(a[i + 2], 0.0, 1e-11);
  }
  free(v), free(a);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

static int constant_state(double t, flapfe_rigid_state *s, void *user) {
  (void)t;
  *s = *(const flapfe_rigid_state *)user;
  return 0;
}

static void root_loads_closed_forms(void **state) {
  (void)state;
  flapfe_mesh *me = offset_plate(1);
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  flapfe_rigid_state s = general_state();
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_rigid(constant_state, &s, NULL, &k));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  const double m = mass(), ref[3] = {0.1, -0.2, 0.05};
  double J[9], c[3];
  inertia(J, c);
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  assert_ok(flapfe_integrator_root_loads(it, ref, &L));
  double wdc[3], wc[3], wwc[3], F[3], M0[3], Jw[3], Jwd[3], wJw[3], ca0[3], rF[3];
  cross(s.omega_dot, c, wdc), cross(s.omega, c, wc), cross(s.omega, wc, wwc), cross(c, s.a0, ca0);
  for (int i = 0; i < 3; ++i) {
    F[i] = -m * (s.a0[i] + wdc[i] + wwc[i]);
    Jw[i] = Jwd[i] = 0;
    for (int j = 0; j < 3; ++j) Jw[i] += J[i + 3 * j] * s.omega[j], Jwd[i] += J[i + 3 * j] * s.omega_dot[j];
  }
  cross(s.omega, Jw, wJw);
  for (int i = 0; i < 3; ++i) M0[i] = -(m * ca0[i] + Jwd[i] + wJw[i]);
  cross(ref, F, rF);
  const double scale = m * 10.0;
  for (int i = 0; i < 3; ++i) {
    assert_near(L.inertial[i], F[i], 1e-12 * scale);
    /* about ref: M_ref = M_0 - ref x F */
    assert_near(L.inertial[3 + i], M0[i] - rF[i], 1e-12 * scale);
  }
  flapfe_integrator_free(it);
  /* weight: the base accelerating up at g is the wing's weight pulling down;
   * its moment about the root point: (c x (0, 0, -m g)), My = +m g c_x */
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0;
  s.a0[2] = 9.81;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  assert_ok(flapfe_integrator_root_loads(it, NULL, &L));
  assert_near(L.inertial[2], -m * 9.81, 1e-12 * m * 9.81);
  assert_near(L.inertial[4], m * 9.81 * c[0], 1e-12 * m * 9.81);
  assert_near(L.inertial[3], -m * 9.81 * c[1], 1e-12 * m * 9.81);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* Chung & Hulbert's generalized-alpha for q'' + w^2 q = 0, q(0) = 1, q'(0) = 0. */
static double sdof_alpha(double w, double dt, double rho, int steps) {
  const double am = (2 * rho - 1) / (rho + 1), af = rho / (rho + 1);
  const double ga = 0.5 - am + af, be = 0.25 * (1 - am + af) * (1 - am + af);
  double q = 1, v = 0, a = -w * w * q;
  for (int s = 0; s < steps; ++s) {
    /* (1-am) a1 + am a + w^2 [(1-af) q1 + af q] = 0 with
     * q1 = q + dt v + dt^2 [(1/2 - be) a + be a1] */
    const double qp = q + dt * v + dt * dt * (0.5 - be) * a;
    const double a1 = -(am * a + w * w * ((1 - af) * qp + af * q)) /
                      ((1 - am) + w * w * (1 - af) * be * dt * dt);
    const double q1 = qp + be * dt * dt * a1, v1 = v + dt * ((1 - ga) * a + ga * a1);
    q = q1, v = v1, a = a1;
  }
  return q;
}

static void generalized_alpha_matches_sdof(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(1.0, 0.5, 8, 4, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(me);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_modal *md = test_modes(mo, 1, FLAPFE_EIG_LAPACK_BAND);
  double lam, *phi = malloc(n * sizeof *phi), *q = malloc(n * sizeof *q), *mphi = malloc(n * sizeof *mphi);
  assert_ok(flapfe_modal_eigenvalue(md, 0, &lam));
  assert_ok(flapfe_modal_shape(md, 0, phi, n));
  assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, phi, mphi));
  const double w = sqrt(lam), rhos[2] = {0.2, 0.8};
  for (int r = 0; r < 2; ++r) {
    flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
    /* starts from a mass-normalised mode (metres on this plate): a scale-free
     * linear test, so no bound on the displacement */
    o.scheme = FLAPFE_SCHEME_GENERALIZED_ALPHA, o.rho_inf = rhos[r], o.divergence_ratio = 0.0;
    flapfe_integrator *it = NULL;
    assert_ok(flapfe_integrator_create(mo, NULL, NULL, &o, &it));
    assert_ok(flapfe_integrator_set_state(it, 0.0, phi, NULL));
    /* one coarse (w dt = 1.5, where the schemes differ by tens of per cent)
     * and one fine step size */
    const double dts[2] = {1.5 / w, 0.05 / w};
    for (int d = 0; d < 2; ++d) {
      assert_ok(flapfe_integrator_set_state(it, 0.0, phi, NULL));
      for (int s = 1; s <= 40; ++s) {
        assert_ok(flapfe_integrator_step(it, dts[d]));
        assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
        double eta = 0;
        for (size_t i = 0; i < n; ++i) eta += mphi[i] * q[i];
        /* budget: the penalty's 1e-8 on the mode, over 40 steps */
        assert_near(eta, sdof_alpha(w, dts[d], rhos[r], s), 1e-6);
      }
    }
    flapfe_integrator_free(it);
  }
  free(phi), free(q), free(mphi);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* Generalized-alpha balances the equations of motion at the intermediate
 * times, and its acceleration a_{n+1} approximates q'' at t_{n+1} + (alpha_m -
 * alpha_f) dt, so at t_{n+1}, where the root loads are taken, reactions and
 * force summation differ at first order in dt (seen: 0.49 % and 0.27 % of the
 * load at dt = 2e-4 and 1e-4, ratio 1.84) once the stiff modes' start-up
 * transient has been damped; Newmark balances at t_{n+1} and has no gap. */
static double alpha_gap(double dt, int scheme) {
  flapfe_mesh *me = test_plate(0.1, 0.04, 8, 4, 0.5e-3, 60e9, 0.33, 2400, 1);
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 20.0, 0.6, 0.0, 0.0, 0.5, PI / 2, 0.0};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &k));
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  o.scheme = scheme, o.rho_inf = 0.8;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, &o, &it));
  double gap = 0.0, scale = 0.0;
  const int steps = (int)lround(0.02 / dt);
  for (int s = 1; s <= steps; ++s) {
    assert_ok(flapfe_integrator_step(it, dt));
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    assert_ok(flapfe_integrator_root_loads(it, NULL, &L));
    for (int j = 0; j < 3; ++j) {
      scale = fmax(scale, fabs(L.total[j]));
      /* after the start-up transient of the stiff modes, which generalized-
       * alpha damps by rho_inf per step */
      if (s > steps / 2) gap = fmax(gap, fabs(L.summed[j] - L.total[j]));
    }
  }
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
  return gap / scale;
}

static void generalized_alpha_reactions(void **state) {
  (void)state;
  const double g1 = alpha_gap(2e-4, FLAPFE_SCHEME_GENERALIZED_ALPHA);
  const double g2 = alpha_gap(1e-4, FLAPFE_SCHEME_GENERALIZED_ALPHA);
  const double gn = alpha_gap(2e-4, FLAPFE_SCHEME_NEWMARK);
  print_message("reactions vs summation: alpha %.3g, %.3g (ratio %.2f); Newmark %.3g\n", g1, g2,
                g1 / g2, gn);
  assert_true(g1 / g2 > 1.6 && g1 / g2 < 2.5); /* first order */
  assert_true(g2 < 5e-3);
  assert_true(gn < 1e-8);                      /* the solver tolerance */
}

/* A mode's damping ratio from its decay: for a damped oscillator
 * eta^2 + ((eta' + zeta w eta)/w_d)^2 = A^2 e^{-2 zeta w t}. */
static double measured_zeta(const flapfe_model *mo, const flapfe_modal *md, size_t i,
                            double zeta, double a, double b) {
  const size_t n = flapfe_model_dof_count(mo);
  double f, *phi = malloc(n * sizeof *phi), *mphi = malloc(n * sizeof *mphi);

  assert_ok(flapfe_modal_frequency(md, i, &f));
  assert_ok(flapfe_modal_shape(md, i, phi, n));
  assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, phi, mphi));
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  /* starts from a mass-normalised mode (metres on this plate): a scale-free
   * linear test, so no bound on the displacement */
  o.rayleigh_mass = a, o.rayleigh_stiff = b, o.divergence_ratio = 0.0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create((flapfe_model *)mo, NULL, NULL, &o, &it));
  assert_ok(flapfe_integrator_set_state(it, 0.0, phi, NULL));
  const double w = 2 * PI * f, T = 1 / f, dt = T / 400;
  double A[2];
  A[0] = test_mode_envelope(it, mphi, n, w, zeta);
  for (int s = 0; s < 1200; ++s) assert_ok(flapfe_integrator_step(it, dt));
  A[1] = test_mode_envelope(it, mphi, n, w, zeta);
  flapfe_integrator_free(it);
  free(phi), free(mphi);
  return log(A[0] / A[1]) / (w * 3 * T);
}

static void rayleigh_damping_ratios(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(1.0, 0.5, 8, 4, 0.0025, 70e9, 0.3, 3000, 1);
  flapfe_model *mo = test_model(me);
  flapfe_modal *md = test_modes(mo, 3, FLAPFE_EIG_LAPACK_BAND);
  double f1, f3, a, b;
  assert_ok(flapfe_modal_frequency(md, 0, &f1));
  assert_ok(flapfe_modal_frequency(md, 2, &f3));
  assert_ok(flapfe_rayleigh_from_ratios(f1, 0.05, f3, 0.02, &a, &b));
  /* C = a M + b K is diagonal in the modes: each decays as an oscillator;
   * budget Newmark's amplitude error O((w dt)^2) at 400 steps a period */
  assert_rel_v("Rayleigh damping from two ratios: decay of mode 1", "the requested ratio 0.05",
               measured_zeta(mo, md, 0, 0.05, a, b), 0.05, 2e-3);
  assert_rel_v("Rayleigh damping from two ratios: decay of mode 3", "the requested ratio 0.02",
               measured_zeta(mo, md, 2, 0.02, a, b), 0.02, 2e-3);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(rigid_projections),
      cmocka_unit_test(geometric_stiffness_energy),
      cmocka_unit_test(strip_method_both_ends_free),
      cmocka_unit_test(coriolis_acceleration),
      cmocka_unit_test(root_loads_closed_forms),
      cmocka_unit_test(generalized_alpha_matches_sdof),
      cmocka_unit_test(generalized_alpha_reactions),
      cmocka_unit_test(rayleigh_damping_ratios),
  };
  return cmocka_run_group_tests_name("closed_forms", tests, NULL, NULL);
}
