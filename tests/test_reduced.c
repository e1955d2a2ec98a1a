/*
 * The reduced-order integrator (flapfe/reduced.h).
 *  - Galerkin identity: the full-order residual of the reduced solution is
 *    orthogonal to every basis shape, for a flapping wing with blade-element
 *    air, Rayleigh damping and a host load, under Newmark and generalized-
 *    alpha. Every projected term (mass, added mass, damping, the fifteen
 *    rotating-frame bases and their weights, the inertial, aerodynamic and
 *    host loads) enters the residual, so a wrong one leaves a projection of
 *    the size of that term; the tolerance is 1e-9 of the residual's scale
 *    (round-off of sums over 2094 DOF, with the loads iterated to 1e-12).
 *  - The basis: mass-orthonormal with the added mass; a state in its span
 *    round-trips through set_state / state.
 *  - Accuracy on the insect wing (the claim of bench/rom): the peak root
 *    shear and bending moment of the periodic cycle at 9.07 and 11.6 Hz
 *    against the full-order run at the same step; the bench measures 0.005 %,
 *    the test allows 0.2 % (relaxed, as the issue allows, for other BLAS and
 *    compilers).
 *  - Error control: eta is sampled and small.
 *  - The state-dependent load's first estimate in a step: extrapolated over
 *    the steps actually taken, it is exact for a load quadratic in time, so
 *    each step converges in one pass, at a fixed step and at alternating
 *    steps alike (the equal-step weights 3, -3, 1 are 6 % off there).
 *  - The model is not the integrators' scratch: the instant the host set on
 *    it (its inertial load and rotating modes) is the same, bit for bit,
 *    after a full-order and a reduced-order run on it (each integrator
 *    combines the rotating-frame operators in its own storage).
 *  - Refusals.
 */
#include "test_util.h"

#define PI 3.14159265358979323846

typedef struct wing {
  flapfe_mesh *mesh;
  flapfe_model *mo;
  flapfe_aero *ae;
  flapfe_kinematics *base, *kin;
} wing;

static void wing_setup(wing *w, double f) {
  memset(w, 0, sizeof *w);
  assert_ok(flapfe_wing_read(FLAPFE_DATA_DIR "/wings/insect_wing.txt", 1, NULL, 0, &w->mesh,
                             NULL));
  assert_ok(flapfe_model_create(w->mesh, NULL, &w->mo));
  assert_ok(flapfe_model_assemble(w->mo));
  assert_ok(flapfe_model_setup_rotation(w->mo, FLAPFE_STIFFENING_MEMBRANE));
  assert_ok(flapfe_aero_create_blade_element(w->mo, NULL, &w->ae));
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), f, 30.0 * PI / 180.0, 0.0, 0.0, 30.0 * PI / 180.0, PI / 2, 0.0};
  assert_ok(flapfe_kinematics_create_harmonic(&h, &w->base));
  assert_ok(flapfe_kinematics_create_ramped(w->base, 2.0 / f, &w->kin));
}

static void wing_free(wing *w) {
  flapfe_kinematics_free(w->kin);
  flapfe_kinematics_free(w->base);
  flapfe_aero_free(w->ae);
  flapfe_model_free(w->mo);
  flapfe_mesh_free(w->mesh);
}

static int host_pressure(double t, const double *q, const double *v, size_t n, double *f,
                         void *user) {
  const double *load = user;
  (void)q, (void)v;
  for (size_t i = 0; i < n; ++i) f[i] = sin(40.0 * t) * load[i];
  return 0;
}

static void galerkin(int scheme) {
  wing w;
  wing_setup(&w, 11.6);
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.scheme = scheme;
  io.rayleigh_mass = 2.0, io.rayleigh_stiff = 1e-5;
  flapfe_reduced_options ro = FLAPFE_REDUCED_OPTIONS_INIT;
  ro.load_tol = 1e-12, ro.residual_every = 0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, &io, &ro, &it));
  const size_t n = flapfe_model_dof_count(w.mo);
  double *load = calloc(n, sizeof *load), *res = calloc(n, sizeof *res),
         *v = calloc(n, sizeof *v);
  const double p[3] = {0.0, 0.0, 0.3};
  assert_ok(flapfe_model_uniform_load(w.mo, p, 0, load, n));
  assert_ok(flapfe_integrator_add_load(it, host_pressure, 0, load, NULL));
  for (int s = 0; s < 60; ++s) assert_ok(flapfe_integrator_step(it, 1.0 / (11.6 * 100)));
  double eta = -1.0;
  assert_ok(flapfe_integrator_reduced_residual(it, &eta, res, n));
  flapfe_reduced_report rep;
  assert_ok(flapfe_integrator_reduced_report(it, &rep));
  assert_true(rep.size == rep.modes + rep.corrections && rep.size >= 9);
  /* the residual's scale: the inertial load of the motion now (the model
   * holds the host's instant, not the integrator's: set it) */
  double *fin = calloc(n, sizeof *fin), scale = 0.0, rn = 0.0;
  flapfe_rigid_state now;
  assert_ok(flapfe_integrator_rigid_state(it, &now));
  assert_ok(flapfe_model_set_state(w.mo, &now));
  assert_ok(flapfe_model_inertial_load(w.mo, fin, n));
  for (size_t i = 0; i < n; ++i) scale += fin[i] * fin[i], rn += res[i] * res[i];
  scale = sqrt(scale);
  assert_true(sqrt(rn) > 1e-6 * scale); /* the basis does miss something */
  for (size_t j = 0; j < rep.size; ++j) {
    assert_ok(flapfe_integrator_reduced_basis(it, j, v, n));
    double d = 0.0, vn = 0.0;
    for (size_t i = 0; i < n; ++i) d += v[i] * res[i], vn += v[i] * v[i];
    if (!(fabs(d) <= 1e-9 * sqrt(vn) * scale))
      fail_msg("shape %zu: v . r = %.3g, scale %.3g", j, d, sqrt(vn) * scale);
  }
  free(fin), free(load), free(res), free(v);
  flapfe_integrator_free(it);
  wing_free(&w);
}

static void test_galerkin_newmark(void **state) {
  (void)state;
  galerkin(FLAPFE_SCHEME_NEWMARK);
}

static void test_galerkin_alpha(void **state) {
  (void)state;
  galerkin(FLAPFE_SCHEME_GENERALIZED_ALPHA);
}

/* V^T (M + Ma) V = I; a state in the span round-trips exactly. */
static void test_basis_and_state(void **state) {
  (void)state;
  wing w;
  wing_setup(&w, 9.07);
  flapfe_integrator *it = NULL, *full = NULL;
  assert_ok(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, NULL, NULL, &it));
  assert_int_equal(flapfe_integrator_is_reduced(it), 1);
  assert_ok(flapfe_integrator_create(w.mo, w.kin, w.ae, NULL, &full));
  assert_int_equal(flapfe_integrator_is_reduced(full), 0);
  const size_t n = flapfe_model_dof_count(w.mo);
  flapfe_reduced_report rep;
  assert_ok(flapfe_integrator_reduced_report(it, &rep));
  double *V = calloc(n * rep.size, sizeof *V), *q = calloc(n, sizeof *q), *back = calloc(n, sizeof *back);
  double *y = calloc(n, sizeof *y), *ab = NULL;
  for (size_t j = 0; j < rep.size; ++j) assert_ok(flapfe_integrator_reduced_basis(it, j, V + j * n, n));
  /* M + Ma from the full-order effective matrix at dt with the mass term only
   * is not exposed; use M from the model and the added mass through the
   * symmetric effective part: A(dt) - A(2 dt) ~ (3/4) c0 (M + Ma) at dt */
  const size_t kd = flapfe_model_bandwidth(w.mo), ld = kd + 1;
  ab = calloc(ld * n, sizeof *ab);
  double *ab2 = calloc(ld * n, sizeof *ab2);
  const double dt = 1e-4, c0 = 1.0 / (0.25 * dt * dt), c02 = 1.0 / (0.25 * 4 * dt * dt);
  assert_ok(flapfe_integrator_export_effective(full, dt, FLAPFE_EFFECTIVE_SYMMETRIC, ab, ld));
  assert_ok(flapfe_integrator_export_effective(full, 2 * dt, FLAPFE_EFFECTIVE_SYMMETRIC, ab2, ld));
  /* the difference is (c0 - c02) (M + Ma) + (c1 - c1') (C + Ca, symmetric
   * part; zero here: no damping and C_a = 0 for the blade element) */
  for (size_t p = 0; p < ld * n; ++p) ab[p] = (ab[p] - ab2[p]) / (c0 - c02);
  for (size_t a = 0; a < rep.size; ++a) {
    /* y = (M + Ma) v_a from the lower band */
    const double *va = V + a * n;
    for (size_t i = 0; i < n; ++i) y[i] = 0.0;
    for (size_t j = 0; j < n; ++j)
      for (size_t i = j; i < n && i <= j + kd; ++i) {
        const double mij = ab[(i - j) + j * ld];
        y[i] += mij * va[j];
        if (i != j) y[j] += mij * va[i];
      }
    for (size_t b = 0; b < rep.size; ++b) {
      double d = 0.0;
      for (size_t i = 0; i < n; ++i) d += V[b * n + i] * y[i];
      /* the difference quotient (A(dt) - A(2 dt)) / (c0 - c0') loses about eps
       * times the stiffness entries it subtracts over c0 - c0' = 3e8 (the
       * penalty rows are ~0 in the basis): measured 1.1e-12; 1e-10 allows a
       * hundred times that for other BLAS builds */
      assert_near(d, a == b ? 1.0 : 0.0, 1e-10);
    }
  }
  for (size_t i = 0; i < n; ++i) q[i] = 1e-3 * V[2 * n + i] - 4e-4 * V[(rep.size - 1) * n + i];
  assert_ok(flapfe_integrator_set_state(it, 0.01, q, NULL));
  assert_ok(flapfe_integrator_state(it, back, NULL, NULL, n));
  double qn = 0.0, dn = 0.0;
  for (size_t i = 0; i < n; ++i) qn += q[i] * q[i], dn += (q[i] - back[i]) * (q[i] - back[i]);
  assert_true(sqrt(dn) <= 1e-12 * sqrt(qn));
  assert_near(flapfe_integrator_time(it), 0.01, 0.0);
  /* The consistent acceleration of a deformed, moving state on the flapping
   * wing (set_state with q and v): the reduced balance is the Galerkin
   * projection of the full one, so with q and v in the basis V^T (M + Ma) a
   * agrees between the reduced and the full-order integrator — every term of
   * the balance enters (the motion's inertia, Coriolis G v, the rotating
   * stiffness on q, damping, the air's state-dependent load of the deformed
   * moving wing). Measured 4e-13 of the largest component; 1e-9 allowed (the
   * full order's mass solve against the reduced r x r one). A reduced
   * set_state that drops the velocity's terms or the rotation misses by
   * their size (the Coriolis part alone is percents here). */
  double *v = calloc(n, sizeof *v), *ar = calloc(n, sizeof *ar), *af = calloc(n, sizeof *af);
  for (size_t i = 0; i < n; ++i) v[i] = 0.05 * V[i] - 0.02 * V[n + i] + 0.01 * V[3 * n + i];
  assert_ok(flapfe_integrator_set_state(it, 0.013, q, v));
  assert_ok(flapfe_integrator_set_state(full, 0.013, q, v));
  assert_ok(flapfe_integrator_state(it, NULL, NULL, ar, n));
  assert_ok(flapfe_integrator_state(full, NULL, NULL, af, n));
  double worst = 0.0, scale = 0.0;
  for (size_t b = 0; b < rep.size; ++b) {
    double pr = 0.0, pf = 0.0;
    for (int which = 0; which < 2; ++which) {
      const double *acc = which ? af : ar;
      for (size_t i = 0; i < n; ++i) y[i] = 0.0;
      for (size_t j = 0; j < n; ++j)
        for (size_t i = j; i < n && i <= j + kd; ++i) {
          const double mij = ab[(i - j) + j * ld];
          y[i] += mij * acc[j];
          if (i != j) y[j] += mij * acc[i];
        }
      double d = 0.0;
      for (size_t i = 0; i < n; ++i) d += V[b * n + i] * y[i];
      if (which) pf = d;
      else pr = d;
    }
    worst = fmax(worst, fabs(pr - pf)), scale = fmax(scale, fabs(pf));
  }
  printf("    set_state of a deformed moving state: V^T M a, reduced against full: %.2e of %.3g\n",
         worst / scale, scale);
  assert_true(scale > 0.0 && worst <= 1e-9 * scale);
  free(v), free(ar), free(af);
  free(V), free(q), free(back), free(y), free(ab), free(ab2);
  flapfe_integrator_free(full);
  flapfe_integrator_free(it);
  wing_free(&w);
}

static void peaks(wing *w, int reduced, const flapfe_reduced_options *ro, double f, double out[2],
                  double *eta) {
  flapfe_integrator *it = NULL;
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.rayleigh_mass = 4.0, io.rayleigh_stiff = 1.5e-4; /* ~2 % at the first modes */
  if (reduced) assert_ok(flapfe_integrator_create_reduced(w->mo, w->kin, w->ae, &io, ro, &it));
  else assert_ok(flapfe_integrator_create(w->mo, w->kin, w->ae, &io, &it));
  flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
  po.period = 1.0 / f, po.steps_per_cycle = 100, po.tol = 5e-3, po.min_cycles = 4;
  flapfe_cycle_peaks pk = FLAPFE_CYCLE_PEAKS_INIT;
  assert_ok(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk));
  out[0] = pk.total[2], out[1] = pk.total[4];
  if (reduced && eta) assert_ok(flapfe_integrator_reduced_residual(it, eta, NULL, 0));
  flapfe_integrator_free(it);
}

static void test_insect_wing_accuracy(void **state) {
  (void)state;
  const double freqs[2] = {9.07, 11.6};
  for (int k = 0; k < 2; ++k) {
    wing w;
    wing_setup(&w, freqs[k]);
    double full[2], rom[2], bare[2], eta_rom = 0.0, eta_bare = 0.0;
    peaks(&w, 0, NULL, freqs[k], full, NULL);
    peaks(&w, 1, NULL, freqs[k], rom, &eta_rom);
    flapfe_reduced_options ro = FLAPFE_REDUCED_OPTIONS_INIT;
    ro.corrections = 0, ro.modes = 16; /* as many shapes, modes only */
    peaks(&w, 1, &ro, freqs[k], bare, &eta_bare);
    char n0[96], n1[96];
    snprintf(n0, sizeof n0, "reduced order, insect wing at %g Hz: peak root shear", freqs[k]);
    snprintf(n1, sizeof n1, "reduced order, insect wing at %g Hz: peak root moment", freqs[k]);
    assert_rel_v(n0, "the full-order run, same steps", rom[0], full[0], 2e-3);
    assert_rel_v(n1, "the full-order run, same steps", rom[1], full[1], 2e-3);
    /* modes alone do as well for the force-summation root loads (measured
     * 1e-5 at 9.07 Hz): the corrections are for the field, not the loads */
    assert_rel(bare[0], full[0], 2e-3);
    assert_rel(bare[1], full[1], 2e-3);
    /* the error control: the unresolved displacement stays small (measured
     * 0.010 - 0.014) */
    assert_true(eta_rom > 0.0 && eta_rom < 0.05);
    assert_true(eta_bare > 0.0 && eta_bare < 0.05);
    wing_free(&w);
  }
}

/* The report covers the time step too (issue 20): at 4 Hz the main job's
 * first mode (22.9 Hz) gets 8.7 of 50 steps per cycle and the periodic peaks
 * come out more than 1 % low against 1600 steps (measured 4.4 %), which the
 * reduction's eta cannot see (it stays at its usual ~0.01) but the time
 * step's estimate does: above step_warn (measured 3.5e-3), the warning set;
 * at 400 steps the peaks are within 0.2 % and the estimate far below
 * (9e-6), no warning. */
static void run_rom(wing *w, double f, size_t spc, double pk[2], flapfe_reduced_report *rep,
                    double *dte) {
  flapfe_integrator *it = NULL;
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  assert_ok(flapfe_rayleigh_from_ratios(22.9, 0.02, 34.2, 0.02, &io.rayleigh_mass,
                                        &io.rayleigh_stiff));
  assert_ok(flapfe_integrator_create_reduced(w->mo, w->kin, w->ae, &io, NULL, &it));
  flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
  po.period = 1.0 / f, po.steps_per_cycle = spc, po.tol = 1e-3, po.min_cycles = 4;
  flapfe_cycle_peaks c = FLAPFE_CYCLE_PEAKS_INIT;
  assert_ok(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &c));
  pk[0] = c.total[2], pk[1] = c.total[4];
  assert_ok(flapfe_integrator_reduced_residual(it, NULL, NULL, 0));
  assert_ok(flapfe_integrator_reduced_report(it, rep));
  assert_ok(flapfe_integrator_reduced_step_error(it, NULL, dte, NULL));
  flapfe_integrator_free(it);
}

static void test_report_covers_time_step(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  wing w;
  wing_setup(&w, 4.0);
  double coarse[2], fine[2], ref[2], d50, d400, d1600;
  flapfe_reduced_report r50, r400, r1600;
  run_rom(&w, 4.0, 50, coarse, &r50, &d50);
  run_rom(&w, 4.0, 400, fine, &r400, &d400);
  run_rom(&w, 4.0, 1600, ref, &r1600, &d1600);
  printf("    4 Hz: 50 steps: peaks %+.2f %%, %+.2f %%, step error %.2e, eta %.3f, warning %d\n"
         "          400 steps: %+.2f %%, %+.2f %%, step error %.2e, eta %.3f, warning %d\n",
         100 * (coarse[0] / ref[0] - 1), 100 * (coarse[1] / ref[1] - 1), d50, r50.max_eta,
         r50.warning, 100 * (fine[0] / ref[0] - 1), 100 * (fine[1] / ref[1] - 1), d400,
         r400.max_eta, r400.warning);
  assert_true(fabs(coarse[0] / ref[0] - 1) > 0.01 && fabs(coarse[1] / ref[1] - 1) > 0.01);
  assert_true(r50.max_eta < 0.02 && d50 > 1e-3 && r50.warning == 1);
  assert_rel(fine[0], ref[0], 2e-3);
  assert_rel(fine[1], ref[1], 2e-3);
  assert_true(d400 < 1e-4 && r400.warning == 0);
  flapfe_integrator *full = NULL;
  assert_ok(flapfe_integrator_create(w.mo, w.kin, w.ae, NULL, &full));
  assert_fails(flapfe_integrator_reduced_step_error(full, NULL, NULL, NULL), FLAPFE_ESTATE,
               "not a reduced-order integrator");
  flapfe_integrator_free(full);
  wing_free(&w);
}

/* A state-dependent host load that happens to depend on time only, as
 * p(t) u with p quadratic: the extrapolation through three balance points
 * reproduces it to round-off. */
static int quadratic_load(double t, const double *q, const double *v, size_t n, double *f,
                          void *user) {
  const double *u = user, p = 1.0 + 30.0 * t + 900.0 * t * t;
  (void)q, (void)v;
  for (size_t i = 0; i < n; ++i) f[i] = p * u[i];
  return 0;
}

static void test_load_predictor(void **state) {
  (void)state;
  flapfe_mesh *mesh = test_plate(0.1, 0.05, 8, 4, 1e-3, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model(mesh);
  const size_t n = flapfe_model_dof_count(mo);
  double *u = calloc(n, sizeof *u);
  const double p[3] = {0.0, 0.0, 5.0};
  assert_ok(flapfe_model_uniform_load(mo, p, 0, u, n));
  for (int alternate = 0; alternate < 2; ++alternate) {
    flapfe_integrator *it = NULL;
    assert_ok(flapfe_integrator_create_reduced(mo, NULL, NULL, NULL, NULL, &it));
    assert_ok(flapfe_integrator_add_load(it, quadratic_load, 1, u, NULL));
    for (int s = 0; s < 12; ++s) {
      const double dt = alternate && s % 2 ? 2e-3 : 1e-3;
      assert_ok(flapfe_integrator_step(it, dt));
      flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
      assert_ok(flapfe_integrator_step_stats(it, &ss));
      const size_t passes = ss.load_passes;
      if (s >= 3) assert_int_equal(passes, 1); /* three loads of history */
      else assert_true(passes >= 1);
    }
    flapfe_integrator_free(it);
  }
  free(u);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

/* The load iteration's skipped check (reduced.c, load_pass_fn; theory 11,
 * "One evaluation a step"): a step may take the second pass's solution
 * without evaluating its loads when rho^ |d0| <= load_tol F_max, rho^ 1.5
 * times the largest contraction |d1| / |d0| its last checked steps saw,
 * F_max the run's largest state-dependent load. What a step leaves is
 * measured directly: by the Galerkin identity (test_galerkin_*) the
 * projected full-order residual V^T r of a reduced state is nothing but the
 * load inconsistency V^T F(q) - f_used, so every step must have
 * |V^T r| <= load_tol max_run |V^T F| (1.2 load_tol allowed: the test's
 * F_max is taken at the states, the step's at its first pass).
 *  - a host spring -c (u . q) u plus a forcing sin(w t) u on a plate: the
 *    fixed-point map contracts by a few tenths a pass, the forcing (20 steps
 *    a period) makes the first pass miss by a few per cent; a rule that
 *    skipped without the estimate (one correction always) leaves 0.1 - 0.3
 *    of that, beyond load_tol (it fails here, and the Galerkin test too);
 *  - the insect wing at 13 Hz, 80 steps a cycle (the bench's setting),
 *    contraction about 0.03: the check is skipped at most steps. */
typedef struct spring {
  const double *u;
  double c, w;
} spring;

static int spring_load(double t, const double *q, const double *v, size_t n, double *f,
                       void *user) {
  const spring *s = user;
  (void)v;
  double uq = 0.0;
  for (size_t i = 0; i < n; ++i) uq += s->u[i] * q[i];
  const double p = sin(s->w * t) - s->c * uq;
  for (size_t i = 0; i < n; ++i) f[i] = p * s->u[i];
  return 0;
}

/* |V^T x| over the basis of a reduced integrator (v: n scratch). */
static double projected(const flapfe_integrator *it, size_t n, const double *x, double *v) {
  flapfe_reduced_report rep;
  assert_ok(flapfe_integrator_reduced_report(it, &rep));
  double s = 0.0;
  for (size_t j = 0; j < rep.size; ++j) {
    assert_ok(flapfe_integrator_reduced_basis(it, j, v, n));
    double d = 0.0;
    for (size_t i = 0; i < n; ++i) d += v[i] * x[i];
    s += d * d;
  }
  return sqrt(s);
}

/* Steps it by dt; returns the largest |V^T r| / max_run |V^T F| of the steps
 * and counts those that skipped the check. F of a state: load(it, f). */
typedef void (*state_load)(flapfe_integrator *it, void *user, double *f, size_t n);

static double inconsistency(flapfe_integrator *it, size_t n, double dt, size_t steps,
                            state_load load, void *user, size_t *skipped) {
  double *res = calloc(n, sizeof *res), *f = calloc(n, sizeof *f), *v = calloc(n, sizeof *v);
  double fmax_run = 0.0, worst = 0.0;
  *skipped = 0;
  for (size_t k = 0; k < steps; ++k) {
    assert_ok(flapfe_integrator_step(it, dt));
    flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
    assert_ok(flapfe_integrator_step_stats(it, &ss));
    *skipped += ss.load_passes < ss.iterations;
    assert_ok(flapfe_integrator_reduced_residual(it, NULL, res, n));
    load(it, user, f, n);
    fmax_run = fmax(fmax_run, projected(it, n, f, v));
    worst = fmax(worst, projected(it, n, res, v) / fmax_run);
  }
  free(res), free(f), free(v);
  return worst;
}

static void spring_at(flapfe_integrator *it, void *user, double *f, size_t n) {
  double *q = calloc(n, sizeof *q);
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  const double t = flapfe_integrator_time(it);
  assert_int_equal(spring_load(t, q, NULL, n, f, user), 0);
  free(q);
}

static void air_at(flapfe_integrator *it, void *user, double *f, size_t n) {
  (void)user;
  flapfe_aero_loads L = FLAPFE_AERO_LOADS_INIT;
  assert_ok(flapfe_integrator_aero_loads(it, f, n, NULL, &L));
}

static void test_skipped_check_keeps_loads(void **state) {
  (void)state;
  const flapfe_reduced_options d = FLAPFE_REDUCED_OPTIONS_INIT;
  const double tol = d.load_tol;
  flapfe_mesh *mesh = test_plate(0.1, 0.05, 8, 4, 1e-3, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model(mesh);
  const size_t n = flapfe_model_dof_count(mo);
  double *u = calloc(n, sizeof *u);
  const double p[3] = {0.0, 0.0, 50.0};
  assert_ok(flapfe_model_uniform_load(mo, p, 0, u, n));
  const double dt = 1e-4;
  const double cs[3] = {1e5, 1e6, 3e6};
  for (int k = 0; k < 3; ++k) {
    spring sp = {u, cs[k], 2.0 * PI / (20.0 * dt)};
    flapfe_reduced_options ro = FLAPFE_REDUCED_OPTIONS_INIT;
    ro.residual_every = 0;
    flapfe_integrator *it = NULL;
    assert_ok(flapfe_integrator_create_reduced(mo, NULL, NULL, NULL, &ro, &it));
    assert_ok(flapfe_integrator_add_load(it, spring_load, 1, &sp, NULL));
    size_t skipped = 0;
    const double worst = inconsistency(it, n, dt, 200, spring_at, &sp, &skipped);
    printf("    spring c = %g: checks skipped at %zu of 200 steps, worst |V^T r| %.2e of "
           "the largest load\n", cs[k], skipped, worst);
    assert_true(worst <= 1.2 * tol);
    if (k < 2) assert_true(skipped >= 100);
    flapfe_integrator_free(it);
  }
  free(u);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  if (test_sanitized()) return; /* the wing: the release builds */
  wing w;
  wing_setup(&w, 13.0);
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  assert_ok(flapfe_rayleigh_from_ratios(22.9, 0.02, 34.2, 0.02, &io.rayleigh_mass,
                                        &io.rayleigh_stiff));
  flapfe_reduced_options ro = FLAPFE_REDUCED_OPTIONS_INIT;
  ro.residual_every = 0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, &io, &ro, &it));
  const size_t nw = flapfe_model_dof_count(w.mo);
  size_t skipped = 0;
  const double worst = inconsistency(it, nw, 1.0 / (13.0 * 80), 160, air_at, NULL, &skipped);
  printf("    insect wing, 13 Hz: checks skipped at %zu of 160 steps, worst |V^T r| %.2e of "
         "the largest air load\n", skipped, worst);
  assert_true(worst <= 1.2 * tol);
  assert_true(skipped >= 80);
  flapfe_integrator_free(it);
  wing_free(&w);
}

/* The trial check's measures of a reduced state (range_bound.c): node
 * groups measured only where their bound from their own reference could
 * exceed the run's maximum, the panels' bulges as one product. They must be
 * the expanded state's: over 800 steps (10 cycles) of the insect wing at
 * 13 Hz from rest (the maxima raised at 80 steps, the later cycles coming
 * back near them again and again, where a bound too small would miss a
 * rise) the run's largest slope, deflection ratio and panel ratio are those
 * of the expanded states (flapfe_model_deflection_measures), to 1e-12 (the
 * same sums in another order); and a divergence bound set between two
 * steps' largest translations (u, v, w over all nodes) stops the run at the
 * first step past it, keeping the one before. (240 steps left a halved
 * slope bound and a bound without its reference deflection unseen.) */
static double largest_translation(const flapfe_model *mo, size_t nn, const double *q) {
  double m = 0.0;
  for (size_t i = 0; i < nn; ++i)
    for (int d = FLAPFE_DOF_U; d <= FLAPFE_DOF_W; ++d) {
      size_t k;
      assert_ok(flapfe_model_dof_index(mo, i, (flapfe_dof)d, &k));
      m = fmax(m, fabs(q[k]));
    }
  return m;
}

/* The run's maxima of the expanded states so far, against the integrator's. */
typedef struct tracked {
  double slope, defl, panel;
  size_t raised;
} tracked;

static void track_and_compare(const flapfe_integrator *it, const flapfe_model *mo, double *q,
                              size_t n, tracked *tr) {
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  flapfe_deflection_measures m = FLAPFE_DEFLECTION_MEASURES_INIT;
  assert_ok(flapfe_model_deflection_measures(mo, q, &m));
  tr->raised += m.max_slope > tr->slope || m.deflection_ratio > tr->defl ||
                m.panel_ratio > tr->panel;
  tr->slope = fmax(tr->slope, m.max_slope), tr->defl = fmax(tr->defl, m.deflection_ratio);
  tr->panel = fmax(tr->panel, m.panel_ratio);
  flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_step_stats(it, &ss));
  assert_rel(ss.max_slope, tr->slope, 1e-12);
  assert_rel(ss.max_deflection_ratio, tr->defl, 1e-12);
  assert_rel(ss.max_panel_ratio, tr->panel, 1e-12);
}

static void test_measures_are_the_expanded_states(void **state) {
  (void)state;
  wing w;
  wing_setup(&w, 13.0);
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  assert_ok(flapfe_rayleigh_from_ratios(22.9, 0.02, 34.2, 0.02, &io.rayleigh_mass,
                                        &io.rayleigh_stiff));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, &io, NULL, &it));
  const size_t n = flapfe_model_dof_count(w.mo), nn = flapfe_mesh_node_count(w.mesh);
  const size_t steps = 800;
  const double dt = 1.0 / (13.0 * 80);
  double *q = calloc(n, sizeof *q), *size = calloc(steps, sizeof *size);
  tracked tr = {0, 0, 0, 0};
  for (size_t k = 0; k < steps; ++k) {
    assert_ok(flapfe_integrator_step(it, dt));
    track_and_compare(it, w.mo, q, n, &tr);
    size[k] = largest_translation(w.mo, nn, q);
  }
  printf("    %zu of %zu steps raised a maximum; slope %.3g, deflection %.3g of the span, "
         "panel %.3g\n", tr.raised, steps, tr.slope, tr.defl, tr.panel);
  assert_true(tr.raised >= 20 && tr.raised <= steps - 20 && tr.panel > 0.0);
  flapfe_integrator_free(it);
  /* divergence: the bound halfway between the largest translation up to a
   * step and the next step's, where it grows */
  size_t k1 = 20;
  double before = 0.0;
  for (size_t k = 0; k < k1; ++k) before = fmax(before, size[k]);
  while (k1 < steps && !(size[k1] > before * 1.01)) before = fmax(before, size[k1++]);
  assert_true(k1 < steps);
  double bbox[4];
  assert_ok(flapfe_mesh_bbox(w.mesh, bbox));
  const double span = fmax(bbox[1] - bbox[0], bbox[3] - bbox[2]);
  io.divergence_ratio = 0.5 * (before + size[k1]) / span;
  assert_ok(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, &io, NULL, &it));
  int st = FLAPFE_OK;
  size_t k = 0;
  for (; k < steps && st == FLAPFE_OK; ++k) st = flapfe_integrator_step(it, dt);
  assert_int_equal(st, FLAPFE_EDIVERGED);
  assert_int_equal(k - 1, k1);
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
  assert_rel(largest_translation(w.mo, nn, q), size[k1 - 1], 1e-12);
  flapfe_integrator_free(it);
  free(q), free(size);
  wing_free(&w);
}

/* The same along single shapes, where the bounds are exact: a reduced state
 * x_j v_j has every measure |x_j| s(v_j), and its bound from a reference on
 * the same shape, |x_ref| s + |x_j - x_ref| s, equals it once |x_j| passes
 * |x_ref| with the same sign. The insect wing at rest (its 8 modes, no
 * corrections without motion or air) driven in resonance along shape j by
 * the host load t sin(w_j t) M v_j (which the mass-orthonormal basis keeps
 * on that shape), 10 periods at 40 steps: each half-period's peak raises the
 * maxima by a little and a bound any smaller than the rule (a seminorm or a
 * reference term short) misses it; so every step's maxima must again be the
 * expanded state's to 1e-12, for the first, a middle and the last shape.
 * Along one shape every measure rises with the largest translation, whose
 * bound alone would catch them all; so after the first shape (its motion
 * left to die down under mass-proportional damping, 17 % at the first mode)
 * the run goes on along the shape of the steepest slope for its size until
 * its size nears the first's: there only the slope bounds see the slope rise;
 * and back on the first shape until its slope nears the run's: there only
 * the size bounds (translation, deflection) see the size rise. (Of those
 * two either alone would do while the states bend, |w| being then the
 * largest translation: a mutant dropping one reference is not seen.) */
typedef struct resonant {
  const double *Mv;
  double w, amp;
} resonant;

static int resonant_load(double t, const double *q, const double *v, size_t n, double *f,
                         void *user) {
  const resonant *rs = user;
  (void)q, (void)v;
  const double p = rs->amp * t * sin(rs->w * t);
  for (size_t i = 0; i < n; ++i) f[i] = p * rs->Mv[i];
  return 0;
}

/* The resonant load of shape j: M v_j, its frequency from v_j . K v_j (V is
 * mass-orthonormal), amplitude scale * w^2 (v, Kv: n scratch). */
static void shape_drive(const flapfe_integrator *it, const flapfe_model *mo, size_t n, size_t j,
                        double scale, double *v, double *Mv, double *Kv, resonant *rs) {
  assert_ok(flapfe_integrator_reduced_basis(it, j, v, n));
  assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, v, Mv));
  assert_ok(flapfe_model_matvec(mo, FLAPFE_MATRIX_STIFFNESS, v, Kv));
  double w2 = 0.0;
  for (size_t i = 0; i < n; ++i) w2 += v[i] * Kv[i];
  rs->Mv = Mv, rs->w = sqrt(w2), rs->amp = scale * w2;
}

static void test_measures_along_one_shape(void **state) {
  (void)state;
  wing w;
  wing_setup(&w, 13.0);
  const size_t n = flapfe_model_dof_count(w.mo);
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.divergence_ratio = 0.0;
  io.rayleigh_mass = 50.0; /* 17 % of critical at the first mode, 2.5 % at the seventh */
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create_reduced(w.mo, NULL, NULL, &io, NULL, &it));
  flapfe_reduced_report rep;
  assert_ok(flapfe_integrator_reduced_report(it, &rep));
  flapfe_integrator_free(it);
  double *v = calloc(n, sizeof *v), *Mv = calloc(n, sizeof *Mv), *Kv = calloc(n, sizeof *Kv),
         *q = calloc(n, sizeof *q);
  const size_t shapes[3] = {0, rep.size / 2, rep.size - 1};
  for (int c = 0; c < 3; ++c) {
    assert_ok(flapfe_integrator_create_reduced(w.mo, NULL, NULL, &io, NULL, &it));
    resonant rs;
    shape_drive(it, w.mo, n, shapes[c], 1e-4, v, Mv, Kv, &rs);
    assert_ok(flapfe_integrator_add_load(it, resonant_load, 0, &rs, NULL));
    const double dt = 2.0 * PI / rs.w / 40.0;
    tracked tr = {0, 0, 0, 0};
    for (size_t k = 0; k < 400; ++k) {
      assert_ok(flapfe_integrator_step(it, dt));
      track_and_compare(it, w.mo, q, n, &tr);
    }
    printf("    shape %zu (%.4g Hz): %zu of 400 steps raised a maximum\n", shapes[c],
           rs.w / (2.0 * PI), tr.raised);
    assert_true(tr.raised >= 20);
    if (c == 0) { /* then the shape of the steepest slope for its size, until its size
                   * nears the first's: only the slope bounds can see it rise */
      const size_t nn = flapfe_mesh_node_count(w.mesh);
      double t1 = 0.0; /* the first shape's largest size; then its motion dies down */
      rs.amp = 0.0;
      for (size_t k = 0; k < 400; ++k) {
        t1 = fmax(t1, largest_translation(w.mo, nn, q));
        assert_ok(flapfe_integrator_step(it, dt));
        track_and_compare(it, w.mo, q, n, &tr);
      }
      const double s1 = tr.slope;
      size_t best = 0;
      double ratio = 0.0;
      for (size_t j = 1; j < rep.size; ++j) {
        assert_ok(flapfe_integrator_reduced_basis(it, j, v, n));
        flapfe_deflection_measures m = FLAPFE_DEFLECTION_MEASURES_INIT;
        assert_ok(flapfe_model_deflection_measures(w.mo, v, &m));
        const double rj = m.max_slope / largest_translation(w.mo, nn, v);
        if (rj > ratio) ratio = rj, best = j;
      }
      assert_true(ratio > 2.0 * s1 / t1);
      shape_drive(it, w.mo, n, best, 1e-5, v, Mv, Kv, &rs);
      const double dt2 = 2.0 * PI / rs.w / 40.0;
      size_t rises = 0, k = 0;
      for (; k < 4000 && largest_translation(w.mo, nn, q) < 0.9 * t1; ++k) {
        const double before = tr.slope;
        assert_ok(flapfe_integrator_step(it, dt2));
        track_and_compare(it, w.mo, q, n, &tr);
        rises += tr.slope > before;
      }
      printf("    then shape %zu (%.4g Hz): the slope raised at %zu of %zu steps, the size "
             "below the first's\n", best, rs.w / (2.0 * PI), rises, k);
      assert_true(rises >= 10);
      /* and back on the first shape, from rest again, until its slope nears the
       * run's: now the size rises while the slope does not */
      double t2 = 0.0;
      rs.amp = 0.0;
      for (size_t j = 0; j < 400; ++j) {
        t2 = fmax(t2, largest_translation(w.mo, nn, q));
        assert_ok(flapfe_integrator_step(it, dt2));
        track_and_compare(it, w.mo, q, n, &tr);
      }
      shape_drive(it, w.mo, n, shapes[0], 1e-4, v, Mv, Kv, &rs);
      size_t grows = 0;
      double tmax = fmax(t1, t2);
      const double smax = tr.slope;
      for (k = 0; k < 4000; ++k) {
        assert_ok(flapfe_integrator_step(it, dt));
        track_and_compare(it, w.mo, q, n, &tr);
        const double tq = largest_translation(w.mo, nn, q);
        if (tq > tmax && tr.slope <= smax) ++grows;
        tmax = fmax(tmax, tq);
        flapfe_deflection_measures m = FLAPFE_DEFLECTION_MEASURES_INIT;
        assert_ok(flapfe_model_deflection_measures(w.mo, q, &m));
        if (m.max_slope > 0.9 * smax) break;
      }
      printf("    then shape %zu again: the size raised at %zu of %zu steps, the slope below "
             "the run's\n", shapes[0], grows, k);
      assert_true(grows >= 10);
    }
    flapfe_integrator_free(it);
  }
  free(v), free(Mv), free(Kv), free(q);
  wing_free(&w);
}

/* The paper's quasi-steady air on a clamped plate at rest in an inclined
 * stream: its load pi rho U int N_w U_z dA (a constant pressure) less its
 * damping and stiffness terms. The reduced run gets the same aerodynamic
 * root force and moment as the full order after the same steps: measured
 * 1e-5 relative (the q-dependent part through a truncated basis), 1e-4
 * allowed. (Before 0.4 the reduced model dropped the constant part at rest:
 * its aerodynamic force was the full order's less 100 %.) */
static void test_quasi_steady_at_rest(void **state) {
  (void)state;
  flapfe_mesh *mesh = test_plate(0.1, 0.04, 10, 4, 5e-4, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model(mesh);
  const double U[3] = {0.0, -6.0, 0.8};
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_quasi_steady(mo, 1.2, U, &ae));
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.rayleigh_mass = 400.0;
  double Fz[2], My[2];
  for (int reduced = 0; reduced < 2; ++reduced) {
    flapfe_integrator *it = NULL;
    if (reduced) assert_ok(flapfe_integrator_create_reduced(mo, NULL, ae, &io, NULL, &it));
    else assert_ok(flapfe_integrator_create(mo, NULL, ae, &io, &it));
    for (int s = 0; s < 300; ++s) assert_ok(flapfe_integrator_step(it, 1e-3));
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    assert_ok(flapfe_integrator_root_loads(it, NULL, &L));
    Fz[reduced] = L.aero[2], My[reduced] = L.aero[4];
    flapfe_integrator_free(it);
  }
  assert_true(Fz[0] > 0.05); /* U_z > 0 pushes up: 0.073 N */
  assert_rel(Fz[1], Fz[0], 1e-4);
  assert_rel(My[1], My[0], 1e-4);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

static void test_model_unchanged_by_runs(void **state) {
  (void)state;
  wing w;
  wing_setup(&w, 11.6);
  const size_t n = flapfe_model_dof_count(w.mo);
  flapfe_rigid_state host;
  assert_ok(flapfe_kinematics_eval(w.kin, 0.123, &host));
  assert_ok(flapfe_model_set_state(w.mo, &host));
  double *f0 = calloc(n, sizeof *f0), *f1 = calloc(n, sizeof *f1), lam0[3], lam1[3];
  flapfe_modal_options mo = FLAPFE_MODAL_OPTIONS_INIT;
  mo.n_modes = 3;
  flapfe_modal *md = NULL;
  assert_ok(flapfe_modal_create(w.mo, &mo, &md));
  assert_ok(flapfe_model_inertial_load(w.mo, f0, n));
  assert_ok(flapfe_modal_solve_rotating(md));
  for (size_t k = 0; k < 3; ++k) assert_ok(flapfe_modal_eigenvalue(md, k, &lam0[k]));
  for (int reduced = 0; reduced < 2; ++reduced) {
    flapfe_integrator *it = NULL;
    if (reduced) assert_ok(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, NULL, NULL, &it));
    else assert_ok(flapfe_integrator_create(w.mo, w.kin, w.ae, NULL, &it));
    for (int s = 0; s < 20; ++s) assert_ok(flapfe_integrator_step(it, 1e-4));
    double eta;
    if (reduced) assert_ok(flapfe_integrator_reduced_residual(it, &eta, NULL, 0));
    flapfe_integrator_free(it);
    assert_ok(flapfe_model_inertial_load(w.mo, f1, n));
    assert_memory_equal(f0, f1, n * sizeof *f0);
    assert_ok(flapfe_modal_solve_rotating(md)); /* its band still the host's */
    for (size_t k = 0; k < 3; ++k) {
      assert_ok(flapfe_modal_eigenvalue(md, k, &lam1[k]));
      assert_true(lam1[k] == lam0[k]);
    }
  }
  flapfe_modal_free(md);
  free(f0), free(f1);
  wing_free(&w);
}

/* The reduced integrator under generalized-alpha (gamma != 1/2 in its
 * velocity update) and its root loads about a reference point off the origin
 * (their transfer M(r0) = M(0) - r0 x F and their Coriolis parts Fx, Fy, Mz),
 * against the full order on a flapping plate with blade-element air, same
 * steps: every component of the summed root loads within 5e-4 of the largest
 * of its kind (forces, moments); measured 1.8e-5 and 6.0e-5 (12 modes and the
 * static corrections). The Coriolis parts Fx and Mz are 2 % and 10 % of
 * those largest, so dropping or mis-signing them is 40 to 200 times the
 * tolerance; a wrong transfer or velocity update is of the loads' size. */
static void test_alpha_and_reference_point(void **state) {
  (void)state;
  flapfe_mesh *mesh = test_plate(0.1, 0.04, 10, 4, 5e-4, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model(mesh);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, NULL, &ae));
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 12.0, 0.6, 0.0, 0.0, 0.5, PI / 2, 0.1};
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &k));
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.scheme = FLAPFE_SCHEME_GENERALIZED_ALPHA, io.rho_inf = 0.5;
  const double r0[3] = {0.06, 0.03, 0.0};
  double out[2][6];
  for (int reduced = 0; reduced < 2; ++reduced) {
    flapfe_reduced_options ro = FLAPFE_REDUCED_OPTIONS_INIT;
    ro.modes = 12;
    flapfe_integrator *it = NULL;
    if (reduced) assert_ok(flapfe_integrator_create_reduced(mo, k, ae, &io, &ro, &it));
    else assert_ok(flapfe_integrator_create(mo, k, ae, &io, &it));
    for (int s = 0; s < 50; ++s) assert_ok(flapfe_integrator_step(it, 1.0 / (12.0 * 200)));
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    assert_ok(flapfe_integrator_root_loads(it, r0, &L));
    memcpy(out[reduced], L.summed, sizeof out[reduced]);
    flapfe_integrator_free(it);
  }
  double fmaxv = 0, mmaxv = 0, ferr = 0, merr = 0;
  for (int c = 0; c < 3; ++c) {
    fmaxv = fmax(fmaxv, fabs(out[0][c])), mmaxv = fmax(mmaxv, fabs(out[0][3 + c]));
    ferr = fmax(ferr, fabs(out[1][c] - out[0][c])), merr = fmax(merr, fabs(out[1][3 + c] - out[0][3 + c]));
  }
  if (!(ferr <= 5e-4 * fmaxv) || !(merr <= 5e-4 * mmaxv))
    fail_msg("reduced vs full: force error %.3g of %.3g, moment error %.3g of %.3g", ferr, fmaxv,
             merr, mmaxv);
  flapfe_kinematics_free(k);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
}

static void test_refusals(void **state) {
  (void)state;
  wing w;
  wing_setup(&w, 10.0);
  flapfe_integrator *it = NULL, *full = NULL;
  /* each bad field alone, on the defaults */
  static const struct {
    int field;
    const char *needle;
  } bad[] = {{0, "modes"},          {1, "correction_tol"}, {2, "correction flags"},
             {3, "load_tol"},       {4, "residual_warn"},  {5, "struct_size"},
             {6, "step_warn = 0"}};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
    flapfe_reduced_options ro = FLAPFE_REDUCED_OPTIONS_INIT;
    switch (bad[k].field) {
    case 0: ro.modes = 0; break;
    case 1: ro.correction_tol = 1.5; break;
    case 2: ro.corrections = 8; break;
    case 3: ro.load_tol = 0.0; break;
    case 4: ro.residual_warn = NAN; break;
    case 6: ro.step_warn = 0.0; break;
    default: ro.struct_size = 3; break;
    }
    it = (flapfe_integrator *)&it;
    assert_fails(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, NULL, &ro, &it),
                 FLAPFE_EINVAL, bad[k].needle);
    assert_null(it);
  }
  assert_fails(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, NULL, NULL, NULL),
               FLAPFE_EINVAL, "out");
  /* the bound on the correction shapes (issue 22): at most max_corrections are
   * kept, the basis is modes + corrections; the defaults keep 8 of the more
   * the blade element and the inertia give, so 3 must cut them to 3 */
  {
    flapfe_reduced_options ro = FLAPFE_REDUCED_OPTIONS_INIT;
    ro.max_corrections = 3;
    flapfe_integrator *few = NULL;
    flapfe_reduced_report r3;
    assert_ok(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, NULL, &ro, &few));
    assert_ok(flapfe_integrator_reduced_report(few, &r3));
    assert_int_equal(r3.corrections, 3);
    assert_int_equal(r3.size, r3.modes + 3);
    flapfe_integrator_free(few);
  }
  /* a short options struct from an older host gets the defaults beyond it */
  flapfe_reduced_options small;
  flapfe_reduced_options_init(&small, offsetof(flapfe_reduced_options, residual_every));
  assert_int_equal(small.struct_size, offsetof(flapfe_reduced_options, residual_every));
  assert_int_equal(small.modes, 8);
  assert_ok(flapfe_integrator_create_reduced(w.mo, w.kin, w.ae, NULL, &small, &it));
  assert_ok(flapfe_integrator_create(w.mo, w.kin, w.ae, NULL, &full));
  flapfe_reduced_report rep;
  double eta, v[4];
  assert_fails(flapfe_integrator_reduced_report(full, &rep), FLAPFE_ESTATE, "not a reduced");
  assert_fails(flapfe_integrator_reduced_residual(full, &eta, NULL, 0), FLAPFE_ESTATE,
               "not a reduced");
  assert_fails(flapfe_integrator_reduced_basis(it, 1000, v, 4), FLAPFE_ERANGE, "shape 1000");
  assert_fails(flapfe_integrator_reduced_basis(it, 0, v, 4), FLAPFE_EINVAL, "len");
  assert_fails(flapfe_integrator_reduced_residual(it, &eta, v, 4), FLAPFE_EINVAL, "len");
  assert_fails(flapfe_integrator_export_effective(it, 1e-3, FLAPFE_EFFECTIVE_FULL, v, 100000),
               FLAPFE_ESTATE, "reduced-order");
  /* a failing step keeps the state */
  assert_ok(flapfe_integrator_step(it, 1e-3));
  const double t = flapfe_integrator_time(it);
  assert_fails(flapfe_integrator_step(it, -1.0), FLAPFE_EINVAL, "dt");
  assert_near(flapfe_integrator_time(it), t, 0.0);
  flapfe_integrator_free(full);
  flapfe_integrator_free(it);
  wing_free(&w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_galerkin_newmark), cmocka_unit_test(test_galerkin_alpha),
      cmocka_unit_test(test_basis_and_state), cmocka_unit_test(test_insect_wing_accuracy),
      cmocka_unit_test(test_load_predictor), cmocka_unit_test(test_model_unchanged_by_runs),
      cmocka_unit_test(test_quasi_steady_at_rest),
      cmocka_unit_test(test_alpha_and_reference_point), cmocka_unit_test(test_refusals),
      cmocka_unit_test(test_report_covers_time_step),
      cmocka_unit_test(test_skipped_check_keeps_loads),
      cmocka_unit_test(test_measures_are_the_expanded_states),
      cmocka_unit_test(test_measures_along_one_shape),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
