/*
 * Running a flapping wing to its periodic response: whole cycles until the
 * peak root loads stop changing from one cycle to the next. And the frames
 * root loads are reported in.
 */
#include <math.h>
#include <string.h>

#include "../core/core.h"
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

int flapfe_integrator_run_periodic(flapfe_integrator *it, const flapfe_periodic_options *opts,
                                   flapfe_step_fn on_step, void *user, flapfe_cycle_peaks *out) {
  static const char fn[] = "flapfe_integrator_run_periodic";
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(opts, "opts");
  int st0 = flapfe__output_check(out, sizeof *out, fn, "peaks");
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
  const double dt = o.period / (double)o.steps_per_cycle;
  flapfe_cycle_peaks cur, prev;
  memset(&prev, 0, sizeof prev);
  memset(&cur, 0, sizeof cur);
  flapfe__output_put(out, &cur, sizeof cur);
  for (size_t c = 0; c < o.max_cycles; ++c) {
    memset(&cur, 0, sizeof cur);
    for (size_t s = 1; s <= o.steps_per_cycle; ++s) {
      int st = flapfe_integrator_step(it, dt);
      flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
      if (!st) st = flapfe_integrator_root_loads(it, o.ref, &L);
      if (st) return st;
      peak(cur.total, L.total), peak(cur.inertial, L.inertial), peak(cur.elastic, L.elastic);
      peak(cur.aero, L.aero), peak(cur.external, L.external);
      if (on_step && on_step(it, c, s, user))
        return flapfe__fail(FLAPFE_ECALLBACK, "%s: the step callback stopped the run in cycle %zu",
                           fn, c + 1);
    }
    cur.cycles = c + 1;
    cur.change = c ? change(cur.total, prev.total) : INFINITY;
    flapfe__output_put(out, &cur, sizeof cur);
    if (c + 1 >= o.min_cycles && cur.change <= o.tol) return FLAPFE_OK;
    prev = cur;
  }
  return flapfe__fail(FLAPFE_ENOCONV, "%s: not periodic after %zu cycles: the peak root loads "
                     "still change by %.3g per cycle (tol %g); add damping, ramp the motion in, "
                     "or allow more cycles", fn, o.max_cycles, cur.change, o.tol);
}
