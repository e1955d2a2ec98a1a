/*
 * Steps chosen by accuracy: the controller of
 * flapfe_integrator_advance_adaptive (doc/theory.md, "Time-step error and
 * divergence"). Each trial step's local error estimate (step_check.c) is
 * held against atol + rtol * (largest displacement so far); a step over it
 * is rejected, which the trial/commit state block makes traceless, and the
 * next size follows the estimate's third order in dt with a safety factor
 * and growth limits (Hairer, Norsett & Wanner, "Solving ODEs I", II.4).
 */
#include <float.h>
#include <math.h>

#include "../core/core.h"
#include "integrator_impl.h"

static int check_control(const flapfe_step_control *in, flapfe_step_control *c, const char *fn) {
  const flapfe_step_control d = FLAPFE_STEP_CONTROL_INIT;
  *c = d;
  if (in) {
    const int st = flapfe__options_take(c, sizeof *c, in, offsetof(flapfe_step_control, dt_init),
                                        fn, "ctl");
    if (st) return st;
  }
  if (!(c->rtol > 0.0 && c->rtol < 1.0) || !(c->atol >= 0.0) || !isfinite(c->atol))
    return flapfe__fail(FLAPFE_EINVAL, "%s: need 0 < rtol < 1 (got %g) and a finite atol >= 0 "
                        "(got %g)", fn, c->rtol, c->atol);
  if (!(c->dt_init >= 0.0) || !(c->dt_min >= 0.0) || !(c->dt_max >= 0.0) ||
      !isfinite(c->dt_init) || !isfinite(c->dt_min) || !isfinite(c->dt_max))
    return flapfe__fail(FLAPFE_EINVAL, "%s: dt_init = %g, dt_min = %g, dt_max = %g must be "
                        "finite and >= 0 (0: the default)", fn, c->dt_init, c->dt_min, c->dt_max);
  if (c->dt_max > 0.0 && c->dt_min > c->dt_max)
    return flapfe__fail(FLAPFE_EINVAL, "%s: dt_min = %g above dt_max = %g", fn, c->dt_min,
                        c->dt_max);
  if (!(c->safety > 0.0 && c->safety <= 1.0) || !(c->grow >= 1.0) || !isfinite(c->grow) ||
      !(c->shrink > 0.0 && c->shrink < 1.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: need safety in (0, 1] (got %g), a finite grow >= 1 "
                        "(%g), shrink in (0, 1) (%g)", fn, c->safety, c->grow, c->shrink);
  return FLAPFE_OK;
}

/* The factor on dt that the error ratio asks for, within the limits. */
static double control_factor(double ratio, double safety, double grow, double shrink) {
  if (!(ratio > 0.0)) return grow;
  const double f = safety * pow(ratio, -1.0 / 3.0);
  return f > grow ? grow : f < shrink ? shrink : f;
}

static int integrator_advance_adaptive_call(flapfe_integrator *it, double t_out,
                                       const flapfe_step_control *ctl, flapfe_step_stats *stats) {
  static const char fn[] = "flapfe_integrator_advance_adaptive";
  FLAPFE_CHECK_NULL(it, "integrator");
  int st = stats ? flapfe__output_check(stats, STEP_STATS_V1, fn, "stats") : FLAPFE_OK;
  if (st) return st;
  flapfe_step_control c;
  if ((st = check_control(ctl, &c, fn))) return st;
  const double t0 = it->cur.t, span = t_out - t0;
  if (!isfinite(t_out) || !(span > 0.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: t_out = %g must be finite and after the current "
                        "time %g", fn, t_out, t0);
  const double dt_min = c.dt_min > 0.0 ? c.dt_min : 1e-12 * span;
  const double dt_max = c.dt_max > 0.0 ? c.dt_max : INFINITY;
  double h = c.dt_init > 0.0 ? c.dt_init : it->dt_next > 0.0 ? it->dt_next : span / 100.0;
  h = fmin(fmax(h, dt_min), dt_max);
  const size_t steps0 = it->nsteps, rej0 = it->rejected;
  const double sum0 = it->err_sum;
  double hmin = INFINITY, hmax = 0.0;
  it->ctl_on = 1, it->ctl_rtol = c.rtol, it->ctl_atol = c.atol;
  const double eps = 4.0 * DBL_EPSILON * fmax(fabs(t_out), fabs(t0));
  while (!st && t_out - it->cur.t > eps) {
    const double left = t_out - it->cur.t;
    /* land on t_out: the last step takes what is left, the one before it
     * half of two steps' worth, so no step is a sliver */
    const double take = h >= left ? left : h > 0.5 * left ? 0.5 * left : h;
    st = flapfe_integrator_step(it, take);
    if (st == FLAPFE_OK) {
      hmin = fmin(hmin, take), hmax = fmax(hmax, take);
      const double f = control_factor(it->chk_ratio, c.safety, c.grow, c.shrink);
      /* a shortened landing step says nothing against the longer proposal */
      h = fmin(fmax(take * f, take < h ? h : dt_min), dt_max);
      continue;
    }
    double f;
    if (st == FLAPFE__REJECT) {
      ++it->rejected;
      f = control_factor(it->chk_ratio, c.safety, 1.0, c.shrink);
    } else if (st == FLAPFE_ENOCONV) {
      f = 0.25;
    } else {
      break;
    }
    if (take <= dt_min * (1.0 + 1e-12)) {
      st = st == FLAPFE__REJECT
               ? flapfe__fail(FLAPFE_ENOCONV, "%s: at t = %g the error control needs a step "
                              "below dt_min = %g (local error %.3g times its bound at that "
                              "step); the state stays at t = %g", fn, it->cur.t, dt_min,
                              it->chk_ratio, it->cur.t)
               : flapfe__fail(FLAPFE_ENOCONV, "%s: at t = %g the step does not converge even at "
                              "dt_min = %g; the state stays there", fn, it->cur.t, dt_min);
      break;
    }
    h = fmax(take * f, dt_min);
    st = FLAPFE_OK;
  }
  it->ctl_on = 0;
  it->dt_next = h;
  if (stats) {
    flapfe_step_stats s;
    flapfe__integ_stats_of(it, &s);
    s.steps = it->nsteps - steps0, s.rejected = it->rejected - rej0;
    s.min_dt = s.steps ? hmin : 0.0, s.max_dt = hmax, s.error_sum = it->err_sum - sum0;
    flapfe__output_put(stats, &s, sizeof s);
  }
  return st;
}

/* The public call: success leaves flapfe_last_error() as it was (a failure
 * inside that the call recovered from is not reported); a failure names it. */
int flapfe_integrator_advance_adaptive(flapfe_integrator *it, double t_out,
                                       const flapfe_step_control *ctl, flapfe_step_stats *stats) {
  flapfe__error_saved saved;
  flapfe__error_save(&saved);
  const int st = integrator_advance_adaptive_call(it, t_out, ctl, stats);
  if (st == FLAPFE_OK) flapfe__error_restore(&saved);
  return flapfe__named("flapfe_integrator_advance_adaptive", st);
}
