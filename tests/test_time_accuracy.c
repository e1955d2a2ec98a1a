/*
 * Time accuracy (issue 20): the local error estimate's order and size, the
 * step controller against exact and converged references, and divergence.
 *
 * The single-mode oscillator: the clamped plate started in its first mode,
 * q(t) = s phi (cos w t) for the discrete system exactly (phi, w from the
 * modal solve, mass-orthonormal), so a step's true local error is known in
 * closed form: from the exact state at t0, one step of h against
 * s phi cos w (t0 + h) (and the velocity term for a start off the turning
 * point).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

static const double PI = 3.14159265358979323846;

typedef struct oscillator {
  flapfe_mesh *m;
  flapfe_model *mo;
  size_t n;
  double w, s; /* rad/s; the shape's scale (tip deflection 1 mm) */
  double *phi, *q, *v, *e;
} oscillator;

static void osc_init(oscillator *o) {
  o->m = test_plate(0.1, 0.04, 8, 4, 5e-4, 70e9, 0.3, 2700, 1);
  o->mo = test_model(o->m);
  o->n = flapfe_model_dof_count(o->mo);
  flapfe_modal *md = test_modes(o->mo, 1, FLAPFE_EIG_LAPACK_BAND);
  double lam;
  assert_ok(flapfe_modal_eigenvalue(md, 0, &lam));
  o->w = sqrt(lam);
  o->phi = malloc(o->n * sizeof(double)), o->q = malloc(o->n * sizeof(double));
  o->v = malloc(o->n * sizeof(double)), o->e = malloc(o->n * sizeof(double));
  assert_ok(flapfe_modal_shape(md, 0, o->phi, o->n));
  double d[3];
  assert_ok(flapfe_model_probe(o->mo, o->phi, 0.1, 0.02, d));
  o->s = 1e-3 / fabs(d[2]);
  flapfe_modal_free(md);
}

static void osc_free(oscillator *o) {
  free(o->phi), free(o->q), free(o->v), free(o->e);
  flapfe_model_free(o->mo);
  flapfe_mesh_free(o->m);
}

/* The exact state at t: q = s phi cos wt, v = -s w phi sin wt. */
static void osc_exact(const oscillator *o, double t, double *q, double *v) {
  for (size_t i = 0; i < o->n; ++i) {
    q[i] = o->s * o->phi[i] * cos(o->w * t);
    if (v) v[i] = -o->s * o->w * o->phi[i] * sin(o->w * t);
  }
}

/* Largest translation (u, v, w) of x - the exact displacement at t [m]. */
static double osc_error(const oscillator *o, const double *x, double t) {
  osc_exact(o, t, o->e, NULL);
  double m = 0.0;
  for (size_t i = 0; i < o->n; i += 6)
    for (int k = 0; k < 3; ++k) m = fmax(m, fabs(x[i + k] - o->e[i + k]));
  return m;
}

/* One step of h from the exact state at t0: the true local error and the
 * integrator's estimate. */
static void one_step(const oscillator *o, const flapfe_integrator_options *io, double t0,
                     double h, double *truth, double *est) {
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(o->mo, NULL, NULL, io, &it));
  osc_exact(o, t0, o->q, o->v);
  assert_ok(flapfe_integrator_set_state(it, t0, o->q, o->v));
  assert_ok(flapfe_integrator_step(it, h));
  flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_step_stats(it, &ss));
  assert_ok(flapfe_integrator_state(it, o->q, NULL, NULL, o->n));
  *truth = osc_error(o, o->q, t0 + h);
  *est = ss.error_estimate;
  flapfe_integrator_free(it);
}

/* The estimate's order: halving h divides the true local error and the
 * estimate alike by 2^(p+1) = 8 (p = 2, both schemes), and the estimate is
 * the true error's leading term, so their ratio tends to 1 (its next term is
 * O(w h) relative: 8 % at 80 steps per period, so 10 % allowed at the finest
 * step, 2.5 % on the halving ratios of 8). Failing it: a wrong coefficient
 * (beta - 1/6 for generalized-alpha is 30 % off), or the estimate of the
 * wrong step. */
static void estimate_order(void **state) {
  (void)state;
  oscillator o;
  osc_init(&o);
  const double T = 2 * PI / o.w, t0 = 0.13 * T;
  for (int sch = 0; sch < 2; ++sch) {
    flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
    io.estimate_error = 1;
    if (sch) io.scheme = FLAPFE_SCHEME_GENERALIZED_ALPHA, io.rho_inf = 0.6;
    double tr[4], es[4];
    for (int k = 0; k < 4; ++k) one_step(&o, &io, t0, T / (40.0 * (1 << k)), &tr[k], &es[k]);
    for (int k = 0; k < 4; ++k)
      printf("    %s h = T/%-4d true %.4e  estimate %.4e  ratio %.4f%s", sch ? "alpha  " : "Newmark",
             40 << k, tr[k], es[k], es[k] / tr[k],
             k ? "" : "\n");
    for (int k = 1; k < 4; ++k) {
      if (k > 1) printf("\n");
      printf("  halving: true / %.3f, estimate / %.3f", tr[k - 1] / tr[k], es[k - 1] / es[k]);
    }
    printf("\n");
    const char *sn = sch ? "generalized-alpha" : "Newmark";
    char n1[96], n2[96], n3[96];
    snprintf(n1, sizeof n1, "%s: true local error, halving dt", sn);
    snprintf(n2, sizeof n2, "%s: estimated local error, halving dt", sn);
    snprintf(n3, sizeof n3, "%s: estimated / true local error at 320 steps a period", sn);
    assert_rel_v(n1, "2^(p+1) = 8 (second order)", tr[2] / tr[3], 8.0, 0.025);
    assert_rel_v(n2, "2^(p+1) = 8 (second order)", es[2] / es[3], 8.0, 0.025);
    assert_rel_v(n3, "the exact single-mode solution", es[3], tr[3], 0.10);
  }
  osc_free(&o);
}

/* The controller on the oscillator over 1.75 periods (ending at a zero
 * crossing, where the phase error is all in the displacement): every
 * accepted step's estimate within its bound, and the error at the end what
 * the local errors add up to (an oscillator's phase error: between 0.3 and
 * 2.5 of their sum, error_sum: measured 1.95 and 2.2, above 1 because a
 * step near a turning point makes a phase error that is hardly a
 * displacement error yet, and shows in full at the zero crossing); at rtol 1e-6 instead of 1e-4 the steps grow
 * by 100^(1/3) = 4.64 and the final error falls by 100^(2/3) = 21.5 (the
 * controller's order; 25 % allowed for the discrete step counts). */
static void controller_on_oscillator(void **state) {
  (void)state;
  oscillator o;
  osc_init(&o);
  const double T = 2 * PI / o.w;
  double err[2], steps[2];
  for (int r = 0; r < 2; ++r) {
    flapfe_integrator *it = NULL;
    assert_ok(flapfe_integrator_create(o.mo, NULL, NULL, NULL, &it));
    osc_exact(&o, 0.0, o.q, o.v);
    assert_ok(flapfe_integrator_set_state(it, 0.0, o.q, o.v));
    flapfe_step_control c = FLAPFE_STEP_CONTROL_INIT;
    c.rtol = r ? 1e-6 : 1e-4;
    flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
    assert_ok(flapfe_integrator_advance_adaptive(it, 1.75 * T, &c, &ss));
    assert_true(fabs(flapfe_integrator_time(it) - 1.75 * T) <= 1e-14 * T);
    assert_ok(flapfe_integrator_state(it, o.q, NULL, NULL, o.n));
    err[r] = osc_error(&o, o.q, flapfe_integrator_time(it));
    steps[r] = (double)ss.steps;
    printf("    rtol %.0e: %zu steps (%zu rejected, dt %.3g..%.3g T), error %.3e m = %.3f of "
           "the estimates' sum %.3e\n", c.rtol, ss.steps, ss.rejected, ss.min_dt / T,
           ss.max_dt / T, err[r], err[r] / ss.error_sum, ss.error_sum);
    assert_true(err[r] <= 2.5 * ss.error_sum && err[r] >= 0.3 * ss.error_sum);
    /* the tolerance held at every accepted step: a step's estimate is at
     * most rtol times the largest translation (atol is negligible) */
    double amp = 0.0;
    for (size_t i = 0; i < o.n; i += 6)
      for (int k = 0; k < 3; ++k) amp = fmax(amp, fabs(o.s * o.phi[i + k]));
    assert_true(ss.error_sum <= (double)ss.steps * (c.rtol * amp + c.atol));
    flapfe_integrator_free(it);
  }
  printf("    steps x %.3f (4.64), error / %.2f (21.5)\n", steps[1] / steps[0], err[0] / err[1]);
  assert_rel(steps[1] / steps[0], 4.64, 0.25);
  assert_rel(err[0] / err[1], 21.5, 0.25);
  osc_free(&o);
}

/* The controller's failure: a step bound (dt_min = dt_max) too coarse for
 * the tolerance ends with ENOCONV, the state at the last accepted step (here
 * none: the start), and a message naming dt_min. */
static void controller_refuses_below_dt_min(void **state) {
  (void)state;
  oscillator o;
  osc_init(&o);
  const double T = 2 * PI / o.w;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(o.mo, NULL, NULL, NULL, &it));
  osc_exact(&o, 0.0, o.q, o.v);
  assert_ok(flapfe_integrator_set_state(it, 0.0, o.q, o.v));
  flapfe_step_control c = FLAPFE_STEP_CONTROL_INIT;
  c.rtol = 1e-8, c.dt_min = c.dt_max = T / 20.0;
  flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
  assert_fails(flapfe_integrator_advance_adaptive(it, T, &c, &ss), FLAPFE_ENOCONV, "dt_min");
  assert_true(flapfe_integrator_time(it) == 0.0);
  assert_int_equal(ss.steps, 0);
  assert_true(ss.rejected >= 1);
  double *q = malloc(o.n * sizeof *q);
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, o.n));
  assert_true(osc_error(&o, q, 0.0) == 0.0); /* the start, untouched */
  free(q);
  flapfe_integrator_free(it);
  osc_free(&o);
}

/* Kane, Ryan & Banerjee's spin-up (the plate stand-in of test_integrator):
 * the controlled run at rtol 1e-4 against a converged fixed-step run (dt =
 * 1 ms; its own error against 0.5 ms below 1e-5 m): the peak tip lag within
 * 1 % of the reference, in fewer steps than the 10 ms the example takes. */
static double kane_peak_fixed(double dt) {
  flapfe_mesh *m = test_plate(10.0, 0.3, 20, 2, 0.02, 70e9, 0.0, 200, 1);
  flapfe_model *mo = test_model(m);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP));
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_spin_up((const double[3]){0, 1, 0}, 6.0, 15.0, &k));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, NULL, NULL, &it));
  const size_t n = flapfe_model_dof_count(mo);
  double *q = malloc(n * sizeof *q), d[3], peak = 0.0;
  const double t_out = 0.1;
  for (int s = 1; s <= 200; ++s) {
    if (dt > 0.0) assert_ok(flapfe_integrator_advance(it, s * t_out, dt, NULL));
    else assert_ok(flapfe_integrator_advance_adaptive(it, s * t_out, NULL, NULL));
    assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
    assert_ok(flapfe_model_probe(mo, q, 10.0, 0.15, d));
    peak = fmax(peak, d[2]);
  }
  if (dt == 0.0) {
    flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
    assert_ok(flapfe_integrator_step_stats(it, &ss));
    printf("    adaptive: %zu steps, %zu rejected, dt %.3g .. %.3g s\n", ss.steps, ss.rejected,
           ss.min_dt, ss.max_dt);
    assert_true(ss.steps < 2000);
  }
  free(q);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
  return peak;
}

static void controller_on_kane(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  const double ref = kane_peak_fixed(1e-3), half = kane_peak_fixed(5e-4);
  const double ad = kane_peak_fixed(0.0);
  printf("    peak tip lag: 1 ms %.6f m, 0.5 ms %.6f m, adaptive %.6f m (%.2e relative)\n", ref,
         half, ad, ad / ref - 1);
  assert_true(fabs(ref - half) < 1e-5);
  assert_rel_v("Kane spin-up, adaptive steps (rtol 1e-4): peak tip lag",
               "a converged fixed-step run (1 ms)", ad, ref, 1e-2);
}

/* ---- run_periodic: growth refused, periodicity found, steps by tolerance ---- */

/* A body force g(t) M e_z on the oscillator's plate (e_z: unit w). */
typedef struct body_load {
  const double *mez;
  double g0, w; /* m/s^2; rad/s (0: the ramp g0 t) */
} body_load;

static int body_fn(double t, const double *q, const double *v, size_t n, double *f, void *user) {
  (void)q, (void)v;
  const body_load *b = user;
  const double g = b->w > 0.0 ? b->g0 * sin(b->w * t) : b->g0 * t;
  for (size_t i = 0; i < n; ++i) f[i] = g * b->mez[i];
  return 0;
}

static flapfe_integrator *loaded_cut(const oscillator *o, body_load *b, double zeta,
                                     size_t max_cut_backs) {
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.max_cut_backs = max_cut_backs;
  if (zeta > 0.0) { /* zeta at the first mode and at three times its frequency */
    const double f1 = o->w / (2 * PI);
    assert_ok(flapfe_rayleigh_from_ratios(f1, zeta, 3 * f1, zeta, &io.rayleigh_mass,
                                          &io.rayleigh_stiff));
  }
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(o->mo, NULL, NULL, &io, &it));
  assert_ok(flapfe_integrator_add_load(it, body_fn, 0, b, NULL));
  return it;
}

static flapfe_integrator *loaded(const oscillator *o, body_load *b, double zeta) {
  return loaded_cut(o, b, zeta, 6);
}

static double *unit_w_mass(const oscillator *o) {
  double *ez = malloc(o->n * sizeof *ez), *mez = malloc(o->n * sizeof *mez);
  test_linear_w(o->mo, 1.0, 0.0, 0.0, ez);
  assert_ok(flapfe_model_matvec(o->mo, FLAPFE_MATRIX_MASS, ez, mez));
  free(ez);
  return mez;
}

/* Two responses that grow without bound, whose peaks' relative change per
 * cycle falls like 1 / cycles and so crossed the tolerance (0.5.0 reported
 * both periodic: the ramp after 102 cycles, the resonance after 97): a load
 * growing in time on the damped plate (quasi-static, its peaks grow
 * linearly) and the undamped plate driven at its first frequency (the
 * amplitude grows linearly). Both are now ENOCONV "not periodic" after 150
 * cycles, with their changes near 1/150 in the message; and the same plate,
 * damped and driven below resonance, is periodic with the changes falling
 * geometrically (its reported cycle against 20 more cycles: within tol). */
static void periodic_refuses_growth(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  oscillator o;
  osc_init(&o);
  double *mez = unit_w_mass(&o);
  const double f1 = o.w / (2 * PI);
  flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
  po.period = 1.0 / f1, po.steps_per_cycle = 40, po.tol = 0.01, po.max_cycles = 150;
  flapfe_cycle_peaks pk = FLAPFE_CYCLE_PEAKS_INIT;
  /* the ramp: 100 m/s^2 after 150 cycles (a tip deflection of ~2 mm) */
  body_load ramp = {mez, 100.0 * f1 / 150.0, 0.0};
  flapfe_integrator *it = loaded(&o, &ramp, 0.02);
  assert_fails(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk), FLAPFE_ENOCONV,
               "still to come");
  printf("    ramp:      %s\n", flapfe_last_error());
  test_validation("run_periodic on a load growing in time", "not periodic (0.5 said periodic "
                  "after 102 cycles)", "FLAPFE_ENOCONV", "refused after %zu cycles", pk.cycles,
                  pk.cycles == 150 && !(pk.remaining <= po.tol));
  assert_true(pk.cycles == 150 && pk.change < po.tol && !(pk.remaining <= po.tol));
  flapfe_integrator_free(it);
  /* the resonance: 1 m/s^2, ~1 cm of tip amplitude after 150 cycles */
  body_load res = {mez, 1.0, o.w};
  it = loaded(&o, &res, 0.0);
  assert_fails(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk), FLAPFE_ENOCONV,
               "still to come");
  printf("    resonance: %s\n", flapfe_last_error());
  test_validation("run_periodic on an undamped resonance", "not periodic (0.5 said periodic "
                  "after 97 cycles)", "FLAPFE_ENOCONV", "refused after %zu cycles", pk.cycles,
                  pk.cycles == 150 && !(pk.remaining <= po.tol));
  assert_true(pk.cycles == 150 && pk.change < po.tol && !(pk.remaining <= po.tol));
  flapfe_integrator_free(it);
  /* below resonance, damped: periodic */
  body_load sub = {mez, 10.0, 0.5 * o.w};
  it = loaded(&o, &sub, 0.02);
  po.period = 2.0 / f1, po.tol = 1e-3;
  assert_ok(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk));
  printf("    damped, f1 / 2: periodic after %zu cycles, change %.3g, remaining %.3g\n",
         pk.cycles, pk.change, pk.remaining);
  assert_true(pk.change <= po.tol && pk.remaining <= po.tol && pk.cycles >= 3);
  flapfe_cycle_peaks later = FLAPFE_CYCLE_PEAKS_INIT;
  po.min_cycles = po.max_cycles = 20, po.tol = 1.0; /* 20 more cycles, whatever they show */
  assert_ok(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &later));
  assert_rel(later.total[2], pk.total[2], 1e-3);
  assert_rel(later.total[4], pk.total[4], 1e-3);
  flapfe_integrator_free(it);
  free(mez);
  osc_free(&o);
}

/* Divergence in a periodic run: the undamped resonance driven 100 times
 * harder passes the span (0.1 m) in about 15 cycles; the step that would
 * take it there fails with FLAPFE_EDIVERGED, and the state kept is the step
 * before (finite, within the span). A NaN reference point is refused before
 * any step. */
static void periodic_divergence(void **state) {
  (void)state;
  oscillator o;
  osc_init(&o);
  double *mez = unit_w_mass(&o);
  const double f1 = o.w / (2 * PI);
  body_load res = {mez, 100.0, o.w};
  flapfe_integrator *it = loaded(&o, &res, 0.0);
  flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
  po.period = 1.0 / f1, po.steps_per_cycle = 40, po.max_cycles = 150;
  const double bad_ref[3] = {0.0, NAN, 0.0};
  po.ref = bad_ref;
  flapfe_cycle_peaks pk = FLAPFE_CYCLE_PEAKS_INIT;
  assert_fails(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk), FLAPFE_EINVAL, "ref");
  assert_true(flapfe_integrator_time(it) == 0.0);
  po.ref = NULL;
  assert_fails(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk), FLAPFE_EDIVERGED,
               "diverged at t = ");
  const double t = flapfe_integrator_time(it);
  printf("    %s\n", flapfe_last_error());
  assert_true(t > 5.0 / f1 && t < 40.0 / f1);
  double *q = malloc(o.n * sizeof *q);
  assert_ok(flapfe_integrator_state(it, q, NULL, NULL, o.n));
  flapfe_deflection_measures dm = FLAPFE_DEFLECTION_MEASURES_INIT;
  assert_ok(flapfe_model_deflection_measures(o.mo, q, &dm));
  assert_true(dm.deflection_ratio > 0.5 && dm.deflection_ratio <= 1.0);
  free(q);
  flapfe_integrator_free(it);
  free(mez);
  osc_free(&o);
}

/* The periodic peak root shear and moment against a reference's, 1e-3
 * relative (the tolerance argued at each use). */
static void assert_peaks_match(const char *what, const char *against,
                               const flapfe_cycle_peaks *pk, const double ref[2]) {
  char shear[160], moment[160];
  snprintf(shear, sizeof shear, "%s: peak root shear", what);
  snprintf(moment, sizeof moment, "%s: peak root moment", what);
  assert_rel_v(shear, against, pk->total[2], ref[0], 1e-3);
  assert_rel_v(moment, against, pk->total[4], ref[1], 1e-3);
}

/* run_periodic with a step tolerance: started at 8 steps per cycle (too
 * coarse), the count rises until every step's estimate is within its bound;
 * the periodic peaks then agree with a converged fixed-step run (800 steps
 * per cycle). A forced periodic response has no phase error to accumulate;
 * its peaks carry the scheme's amplitude error at the forcing frequency,
 * about (w dt)^2 / 12 = 5.7e-4 at the 76 steps the controller chose
 * (measured 3.3e-5 and 2.1e-5): 1e-3 asserted. */
static void periodic_step_tolerance(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  oscillator o;
  osc_init(&o);
  double *mez = unit_w_mass(&o);
  const double f1 = o.w / (2 * PI);
  body_load sub = {mez, 10.0, 0.5 * o.w};
  double ref[2] = {0, 0};
  for (int r = 0; r < 2; ++r) {
    flapfe_integrator *it = loaded(&o, &sub, 0.02);
    flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
    po.period = 2.0 / f1, po.tol = 1e-4, po.max_cycles = 80;
    if (r == 0) po.steps_per_cycle = 800;
    else po.steps_per_cycle = 8, po.step_rtol = 1e-4;
    flapfe_cycle_peaks pk = FLAPFE_CYCLE_PEAKS_INIT;
    assert_ok(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk));
    if (r == 0) {
      ref[0] = pk.total[2], ref[1] = pk.total[4];
    } else {
      printf("    step_rtol 1e-4: %zu steps per cycle (from 8), largest error ratio %.3f, "
             "%zu cycles; peaks Fz %.3e, My %.3e against 800 steps\n", pk.steps_per_cycle,
             pk.max_error_ratio, pk.cycles, pk.total[2] / ref[0] - 1, pk.total[4] / ref[1] - 1);
      assert_true(pk.steps_per_cycle > 8 && pk.max_error_ratio <= 1.0);
      assert_peaks_match("run_periodic with step_rtol 1e-4", "800 fixed steps a cycle", &pk,
                         ref);
    }
    flapfe_integrator_free(it);
  }
  free(mez);
  osc_free(&o);
}

/* A state-dependent host load iterated at each step (not in the factor):
 * a spring to ground f = -kappa M q, its fixed-point map's ratio
 * kappa / (4 / dt^2 + lambda) per mode for the average acceleration. */
typedef struct spring_load {
  const flapfe_model *mo;
  double kappa;
} spring_load;

static int spring_fn(double t, const double *q, const double *v, size_t n, double *f, void *user) {
  (void)t, (void)v;
  const spring_load *s = user;
  if (flapfe_model_matvec(s->mo, FLAPFE_MATRIX_MASS, q, f)) return 1;
  for (size_t i = 0; i < n; ++i) f[i] *= -s->kappa;
  return 0;
}

/* A step whose iteration cannot converge (the spring's map has ratios far
 * above 1 in several modes at 8 steps a cycle) fails a fixed-step run with
 * FLAPFE_ENOCONV when the integrator may not cut back (max_cut_backs = 0,
 * 0.7's behaviour); with its cut-backs (the default) the same run takes the
 * step in halves and goes through; with a step tolerance run_periodic takes
 * that step in halves (0.7.0 failed the run) and its peaks agree with a converged
 * fixed-step run (3200 steps a cycle) within the controller's 1e-4 and the
 * forced response's amplitude error ((w dt)^2 / 12 at the plate's stiffened
 * frequency, sqrt(1 + kappa / w^2) = 6.4 times its own: 1e-3 asserted, as
 * periodic_step_tolerance). */
static void periodic_splits_a_step_that_does_not_converge(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  oscillator o;
  osc_init(&o);
  double *mez = unit_w_mass(&o);
  const double f1 = o.w / (2 * PI);
  body_load sub = {mez, 10.0, 0.5 * o.w};
  spring_load sp = {o.mo, 40.0 * o.w * o.w};
  double ref[2] = {0, 0};
  for (int r = 0; r < 4; ++r) {
    flapfe_integrator *it = loaded_cut(&o, &sub, 0.02, r == 1 ? 0 : 6);
    assert_ok(flapfe_integrator_add_load(it, spring_fn, 1, &sp, NULL));
    flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
    po.period = 2.0 / f1, po.tol = 1e-4, po.max_cycles = 80;
    flapfe_cycle_peaks pk = FLAPFE_CYCLE_PEAKS_INIT;
    if (r == 0) { /* the reference */
      po.steps_per_cycle = 3200;
      assert_ok(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk));
      ref[0] = pk.total[2], ref[1] = pk.total[4];
    } else if (r == 1) { /* 8 fixed steps a cycle: the first step fails */
      po.steps_per_cycle = 8;
      assert_fails(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk), FLAPFE_ENOCONV,
                   "did not converge");
    } else if (r == 3) { /* the same with cut-backs: through, by halves */
      po.steps_per_cycle = 8;
      assert_ok(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk));
      flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
      assert_ok(flapfe_integrator_step_stats(it, &ss));
      printf("    8 fixed steps a cycle with cut-backs: %zu halvings\n", ss.cut_backs);
      assert_true(ss.cut_backs > 0);
    } else {
      po.steps_per_cycle = 8, po.step_rtol = 1e-4;
      assert_ok(flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk));
      printf("    spring kappa = 40 w^2, from 8 steps a cycle: %zu steps a cycle; peaks Fz "
             "%.3e, My %.3e against 3200 steps\n", pk.steps_per_cycle,
             pk.total[2] / ref[0] - 1, pk.total[4] / ref[1] - 1);
      assert_peaks_match("run_periodic with step_rtol 1e-4, a step split",
                         "3200 fixed steps a cycle", &pk, ref);
    }
    flapfe_integrator_free(it);
  }
  free(mez);
  osc_free(&o);
}

/* The cycle's own range measures (flapfe_cycle_peaks, 0.8): the largest
 * slope of the reported cycle's states, as the step callback sees them in
 * the root loads, exactly; below the run's (the step statistics include the
 * start's transient: a load applied at once overshoots its periodic
 * response). */
typedef struct slope_track {
  size_t cycle;
  double cyc_max, last_cycle_max;
} slope_track;

static int track_slope(const flapfe_integrator *it, size_t cycle, size_t step, void *user) {
  slope_track *t = user;
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  if (flapfe_integrator_root_loads(it, NULL, &L)) return 1;
  if (cycle != t->cycle) t->cycle = cycle, t->cyc_max = 0.0;
  t->cyc_max = fmax(t->cyc_max, L.max_slope);
  t->last_cycle_max = t->cyc_max;
  (void)step;
  return 0;
}

static void periodic_reports_the_cycles_range(void **state) {
  (void)state;
  oscillator o;
  osc_init(&o);
  double *mez = unit_w_mass(&o);
  const double f1 = o.w / (2 * PI);
  body_load sub = {mez, 10.0, 0.5 * o.w};
  flapfe_integrator *it = loaded(&o, &sub, 0.05);
  flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
  po.period = 2.0 / f1, po.steps_per_cycle = 40, po.tol = 1e-3;
  flapfe_cycle_peaks pk = FLAPFE_CYCLE_PEAKS_INIT;
  slope_track tr = {(size_t)-1, 0.0, 0.0};
  assert_ok(flapfe_integrator_run_periodic(it, &po, track_slope, &tr, &pk));
  flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_step_stats(it, &ss));
  printf("    cycle's largest slope %.4g, the run's %.4g\n", pk.max_slope, ss.max_slope);
  assert_true(pk.max_slope > 0.0);
  assert_true(pk.max_slope == tr.last_cycle_max);
  assert_true(ss.max_slope > 1.05 * pk.max_slope);
  assert_int_equal(pk.model_range_exceeded, pk.linear_range_exceeded); /* a linear model */
  flapfe_integrator_free(it);
  free(mez);
  osc_free(&o);
}

/* A spring that switches on at t_on, so stiff (4000 w^2: kappa dt^2 >> 1 at
 * any step tried here) that no pass converges past it. */
typedef struct late_spring {
  const flapfe_model *mo;
  double kappa, t_on;
} late_spring;

static int late_spring_fn(double t, const double *q, const double *v, size_t n, double *f,
                          void *user) {
  (void)v;
  const late_spring *s = user;
  if (flapfe_model_matvec(s->mo, FLAPFE_MATRIX_MASS, q, f)) return 1;
  for (size_t i = 0; i < n; ++i) f[i] *= t > s->t_on ? -s->kappa : 0.0;
  return 0;
}

/* A step that fails even in halves changes nothing: max_cut_backs = 2 and
 * the spring on at 0.8 of the step, so the first half and the third
 * quarter are taken (the state blocks swapped twice) before the last
 * quarter fails. Time, state and statistics are then bit for bit those
 * before the call, the message says what was tried, and the integrator goes
 * on from there. */
static void failed_cut_back_changes_nothing(void **state) {
  (void)state;
  oscillator o;
  osc_init(&o);
  double *mez = unit_w_mass(&o);
  const double f1 = o.w / (2 * PI), dt = 1.0 / f1 / 8.0;
  body_load sub = {mez, 10.0, 0.5 * o.w};
  flapfe_integrator *it = loaded_cut(&o, &sub, 0.02, 2);
  const size_t n = o.n;
  double *q0 = malloc(3 * n * 8), *q1 = malloc(3 * n * 8);
  /* a few good steps first, so the state is not zero */
  for (int k = 0; k < 5; ++k) assert_ok(flapfe_integrator_step(it, dt / 4.0));
  const double t0 = flapfe_integrator_time(it);
  late_spring sp = {o.mo, 4000.0 * o.w * o.w, t0 + 0.8 * dt};
  assert_ok(flapfe_integrator_add_load(it, late_spring_fn, 1, &sp, NULL));
  flapfe_step_stats s0 = FLAPFE_STEP_STATS_INIT, s1 = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_step_stats(it, &s0));
  assert_ok(flapfe_integrator_state(it, q0, q0 + n, q0 + 2 * n, n));
  assert_fails(flapfe_integrator_step(it, dt), FLAPFE_ENOCONV, "nor in parts down to dt / 4");
  assert_ok(flapfe_integrator_state(it, q1, q1 + n, q1 + 2 * n, n));
  assert_ok(flapfe_integrator_step_stats(it, &s1));
  assert_true(flapfe_integrator_time(it) == t0);
  assert_memory_equal(q0, q1, 3 * n * 8);
  assert_int_equal(s1.steps, s0.steps);
  assert_int_equal(s1.cut_backs, s0.cut_backs);
  assert_true(s1.max_slope == s0.max_slope && s1.min_dt == s0.min_dt);
  /* and it goes on from there as if the call had not been */
  assert_ok(flapfe_integrator_step(it, 0.5 * dt));
  flapfe_integrator_free(it);
  free(q0), free(q1), free(mez);
  osc_free(&o);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(estimate_order),
      cmocka_unit_test(controller_on_oscillator),
      cmocka_unit_test(controller_refuses_below_dt_min),
      cmocka_unit_test(controller_on_kane),
      cmocka_unit_test(periodic_refuses_growth),
      cmocka_unit_test(periodic_divergence),
      cmocka_unit_test(periodic_step_tolerance),
      cmocka_unit_test(periodic_splits_a_step_that_does_not_converge),
      cmocka_unit_test(failed_cut_back_changes_nothing),
      cmocka_unit_test(periodic_reports_the_cycles_range),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
