/*
 * Running a flapping wing to its periodic response: whole cycles until the
 * peak root loads stop changing from one cycle to the next. And the frames
 * root loads are reported in.
 */
#include <math.h>
#include <string.h>

#include "../core/core.h"
#include "flapfe/aero.h"
#include "integrator_impl.h"

int flapfe_integrator_rigid_state(const flapfe_integrator *it, flapfe_rigid_state *s) {
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(s, "s");
  if (flapfe__integ_rotating(it)) {
    *s = it->state;
  } else {
    memset(s, 0, sizeof *s);
    s->R[0] = s->R[4] = s->R[8] = 1.0;
  }
  return FLAPFE_OK;
}

int flapfe_loads_to_inertial(const flapfe_rigid_state *s, const double body[6], double out[6]) {
  FLAPFE_CHECK_NULL(s, "s");
  FLAPFE_CHECK_NULL(body, "body");
  FLAPFE_CHECK_NULL(out, "out");
  if (!flapfe__all_finite(s->R, 9) || !flapfe__all_finite(body, 6))
    return flapfe__fail(FLAPFE_ENONFINITE, "flapfe_loads_to_inertial: R or body is not finite");
  double r[6];
  for (int b = 0; b < 2; ++b) flapfe__rotate3(s->R, 0, body + 3 * b, r + 3 * b);
  memcpy(out, r, sizeof r);
  return FLAPFE_OK;
}

static void peak(double p[6], const double v[6]) {
  for (int k = 0; k < 6; ++k) p[k] = fmax(p[k], fabs(v[k]));
}

/* Change of the peaks between two cycles, forces and moments each relative
 * to their largest peak. */
static double change(const double a[6], const double b[6]) {
  double c = 0.0;
  for (int g = 0; g < 2; ++g) {
    double scale = 0.0, d = 0.0;
    for (int k = 3 * g; k < 3 * g + 3; ++k) scale = fmax(scale, b[k]), d = fmax(d, fabs(a[k] - b[k]));
    if (scale > 0.0) c = fmax(c, d / scale);
  }
  return c;
}

/* A change this far below the tolerance counts as converged whatever its
 * trend: the load iterations' noise (1e-10 relative) has no trend to read. */
#define NOISE_FRACTION 1e-3

/* With a step tolerance the steps are the run's to choose: a step whose
 * iteration does not converge (it leaves no trace) is taken as two halves,
 * each split again if it must, down to 2^-SPLIT_DEPTH of the cycle's step;
 * the cycle keeps its steps (the peaks are sampled at their ends). Measured:
 * the insect wing with its air at 11.6 and 13 Hz started at 50 steps a cycle
 * fails one step's iteration near the first stroke reversal of the ramp
 * (the flow side turning over), which halves fix. */
enum { SPLIT_DEPTH = 6 };
static int step_or_split(flapfe_integrator *it, double dt, int depth) {
  int st = flapfe_integrator_step(it, dt);
  if (st != FLAPFE_ENOCONV || depth == 0) return st;
  st = step_or_split(it, 0.5 * dt, depth - 1);
  if (!st) st = step_or_split(it, 0.5 * dt, depth - 1);
  return st;
}

static int integrator_run_periodic_call(flapfe_integrator *it, const flapfe_periodic_options *opts,
                                   flapfe_step_fn on_step, void *user, flapfe_cycle_peaks *out) {
  static const char fn[] = "flapfe_integrator_run_periodic";
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(opts, "opts");
  int st0 = flapfe__output_check(out, offsetof(flapfe_cycle_peaks, remaining), fn, "peaks");
  if (st0) return st0;
  flapfe_periodic_options o = FLAPFE_PERIODIC_OPTIONS_INIT;
  st0 = flapfe__options_take(&o, sizeof o, opts, offsetof(flapfe_periodic_options, tol), fn,
                                "opts");
  if (st0) return st0;
  if (!(o.period > 0.0) || !isfinite(o.period) || o.steps_per_cycle < 4 ||
      o.steps_per_cycle > 10000000u || !(o.tol > 0.0) || o.max_cycles < 1 ||
      o.min_cycles > o.max_cycles)
    return flapfe__fail(FLAPFE_EINVAL, "%s: need period > 0 (got %g), steps_per_cycle in 4..1e7 "
                       "(%zu), tol > 0 (%g), 1 <= max_cycles (%zu), min_cycles <= max_cycles (%zu)",
                       fn, o.period, o.steps_per_cycle, o.tol, o.max_cycles, o.min_cycles);
  if (o.ref && !flapfe__all_finite(o.ref, 3))
    return flapfe__fail(FLAPFE_EINVAL, "%s: the reference point ref is not finite", fn);
  if (!(o.step_rtol >= 0.0 && o.step_rtol < 1.0) || !(o.step_atol >= 0.0) ||
      !isfinite(o.step_atol))
    return flapfe__fail(FLAPFE_EINVAL, "%s: need 0 <= step_rtol < 1 (got %g) and a finite "
                        "step_atol >= 0 (got %g)", fn, o.step_rtol, o.step_atol);
  const int adapt = o.step_rtol > 0.0;
  size_t N = o.steps_per_cycle;
  flapfe_cycle_peaks cur, prev;
  memset(&prev, 0, sizeof prev);
  memset(&cur, 0, sizeof cur);
  flapfe__output_put(out, &cur, sizeof cur);
  int have_prev = 0;
  double d_before = INFINITY, hist[3] = {INFINITY, INFINITY, INFINITY};
  it->est_on = adapt;
  int st = FLAPFE_OK;
  for (size_t c = 0; c < o.max_cycles && !st; ++c) {
    memset(&cur, 0, sizeof cur);
    const double dt = o.period / (double)N;
    double rmax = 0.0;
    for (size_t s = 1; s <= N && !st; ++s) {
      st = adapt ? step_or_split(it, dt, SPLIT_DEPTH) : flapfe_integrator_step(it, dt);
      flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
      if (!st) st = flapfe_integrator_root_loads(it, o.ref, &L);
      if (st) break;
      if (adapt) rmax = fmax(rmax, it->last_err / (o.step_atol + o.step_rtol * it->run_size));
      peak(cur.total, L.total), peak(cur.inertial, L.inertial), peak(cur.elastic, L.elastic);
      peak(cur.aero, L.aero), peak(cur.external, L.external);
      cur.max_slope = fmax(cur.max_slope, L.max_slope);
      cur.max_deflection_ratio = fmax(cur.max_deflection_ratio, L.deflection_ratio);
      cur.max_panel_ratio = fmax(cur.max_panel_ratio, L.panel_ratio);
      cur.linear_range_exceeded |= L.linear_range_exceeded;
      cur.model_range_exceeded |= L.model_range_exceeded;
      if (it->aero) {
        flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
        if ((st = flapfe_integrator_aero_loads(it, NULL, 0, NULL, &al))) break;
        cur.mean_lift += al.lift / (double)N, cur.mean_thrust += al.thrust / (double)N;
      }
      if (on_step && on_step(it, c, s, user))
        st = flapfe__fail(FLAPFE_ECALLBACK, "%s: the step callback stopped the run in cycle %zu",
                          fn, c + 1);
    }
    if (st) break;
    const double d = have_prev ? change(cur.total, prev.total) : INFINITY;
    const double r = isfinite(d_before) && d_before > 0.0 ? d / d_before : INFINITY;
    cur.cycles = c + 1, cur.change = d, cur.steps_per_cycle = N, cur.max_error_ratio = rmax;
    cur.remaining = d <= NOISE_FRACTION * o.tol ? d : r < 1.0 ? d * r / (1.0 - r) : INFINITY;
    flapfe__output_put(out, &cur, sizeof cur);
    hist[0] = hist[1], hist[1] = hist[2], hist[2] = d;
    /* the step count for the tolerance: raised when a step exceeded its
     * bound, lowered when all are far within it, to half the bound either
     * way (the estimate is third order in dt; the gap keeps the count from
     * see-sawing); the judgment then starts again, the phases sampled having
     * changed */
    const int coarse = adapt && rmax > 1.0, fine = adapt && rmax < 0.1 && N > 4;
    if (coarse || fine) {
      double want = ceil((double)N * cbrt(rmax / 0.5));
      if (want < 4.0) want = 4.0;
      if (!(want <= 1e7)) {
        st = flapfe__fail(FLAPFE_ENOCONV, "%s: the step tolerance %g needs %g steps per cycle "
                          "(1e7 allowed)", fn, o.step_rtol, want);
        break;
      }
      if (coarse && (size_t)want <= N) want = (double)N + 1.0;
      if ((size_t)want != N) {
        N = (size_t)want;
        have_prev = 0, d_before = INFINITY;
        continue;
      }
    }
    if (c + 1 >= o.min_cycles && d <= o.tol && cur.remaining <= o.tol) {
      it->est_on = 0;
      return FLAPFE_OK;
    }
    d_before = d, prev = cur, have_prev = 1;
  }
  it->est_on = 0;
  if (st) return st;
  /* how the changes go: the ratio of the last two and what it leaves to
   * come (a decaying transient: a finite rest, more cycles will do; growth
   * or drift: a ratio near or above 1, no end) */
  const double ratio = hist[2] / hist[1];
  return flapfe__fail(FLAPFE_ENOCONV, "%s: not periodic after %zu cycles: the peak root loads "
                     "changed by %.3g, %.3g, %.3g over the last cycles (tol %g), the last %.3f of "
                     "the one before, so %.3g still to come (a ratio near 1: the response grows "
                     "or drifts); add damping, ramp the motion in, or allow more cycles", fn,
                     o.max_cycles, hist[0], hist[1], hist[2], o.tol, ratio, cur.remaining);
}

/* The public call: success leaves flapfe_last_error() as it was (a failure
 * inside that the call recovered from is not reported); a failure names it. */
int flapfe_integrator_run_periodic(flapfe_integrator *it, const flapfe_periodic_options *opts,
                                   flapfe_step_fn on_step, void *user, flapfe_cycle_peaks *out) {
  flapfe__error_saved saved;
  flapfe__error_save(&saved);
  const int st = integrator_run_periodic_call(it, opts, on_step, user, out);
  if (st == FLAPFE_OK) flapfe__error_restore(&saved);
  return flapfe__named("flapfe_integrator_run_periodic", st);
}
