/*
 * What every step's trial state passes before it is committed, for the full
 * and the reduced order alike (doc/theory.md, "Time-step error and
 * divergence"):
 *
 *  - the local error estimate of the step (Zienkiewicz & Xie 1991): the
 *    scheme's displacement against the Taylor series to third order, with
 *    the jerk taken from the change of acceleration over the step,
 *      e0 = dt^2 [beta - (1 - am) / (6 (1 - af))] (a_{n+1} - a_n),
 *    seen through the step's own effective matrix, e = A^-1 (cm M e0): a
 *    mode the step resolves keeps its estimate (a factor 1 / (1 + beta
 *    (w dt)^2), 1.006 at 40 steps per period), one it does not resolve (the
 *    penalty's, the in-plane ones: w dt >> 1, tiny displacements but
 *    accelerations that average acceleration never damps) counts by its
 *    displacement rather than by dt^2 times its acceleration, which would
 *    otherwise drive the steps down for nothing (measured: an estimate 2e4
 *    times the true error, falling as dt^2 instead of dt^3);
 *    measured as the largest translation (u, v, w) of e [m];
 *  - divergence: the largest translation of the trial state against the
 *    span (flapfe_integrator_options.divergence_ratio);
 *  - the step controller's verdict, when one is running (adaptive.c).
 *
 * A reduced stepper's error vector is expanded through its basis first (its
 * `expand` op), its state measured piece by piece (range_bound.c), so the
 * measures are those of the full-length state.
 */
#include <math.h>
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

double flapfe__scheme_error_coef(const flapfe_time_scheme *s) {
  return s->bet - (1.0 - s->am) / (6.0 * (1.0 - s->af));
}

/* Largest |x| over the translation DOFs (u, v, w) of a full-length vector. */
static double max_translation(const flapfe_model *mo, const double *x) {
  double m = 0.0;
  for (size_t i = 0; i < mo->mesh->nn; ++i) {
    const double *d = x + 6 * mo->pos[i];
    for (int k = FLAPFE_DOF_U; k <= FLAPFE_DOF_W; ++k) {
      const double a = fabs(d[k]);
      m = a > m || a != a ? a : m; /* a NaN wins */
    }
  }
  return m;
}

/* The controller's verdict on a trial of error err and size (largest
 * translation) at most `size`. */
static int verdict(flapfe_integrator *it, double err, double size) {
  if (it->ctl_on) {
    const double scale = fmax(size, it->run_size);
    const double ratio = err / (it->ctl_atol + it->ctl_rtol * scale);
    it->chk_ratio = ratio;
    if (!(ratio <= 1.0)) return FLAPFE__REJECT;
  }
  return FLAPFE_OK;
}

/* Whether a trial of largest translation `size` is beyond the bound. */
static int beyond(double size, double bound, double span) {
  return bound > 0.0 && size > bound * span;
}

static int diverged(const char *fn, double t, double size, double span, double bound,
                    double t_good) {
  return flapfe__fail(FLAPFE_EDIVERGED, "%s: diverged at t = %g: a displacement of %.4g m is "
                      "%.3g times the span %.4g m (bound: divergence_ratio = %g); the last "
                      "good state, t = %g, is kept", fn, t, size, size / span, span, bound,
                      t_good);
}

int flapfe__integ_check_trial(flapfe_integrator *it, double dt) {
  static const char fn[] = "flapfe_integrator_step";
  const flapfe_model *mo = it->mo;
  const size_t len = it->cur.n;
  const flapfe_state_block *cur = &it->cur, *nw = &it->trial;
  double *ex = it->chk_e, *qx = it->chk_q;
  const double c = flapfe__scheme_error_coef(&it->sc) * dt * dt;
  /* the error vector through the step's filter, and the trial displacement,
   * full length (ex: the filtered estimate) */
  const int estimate = it->ctl_on || it->est_on || it->o.estimate_error;
  if (estimate) {
    for (size_t i = 0; i < len; ++i) it->chk_r[i] = c * (nw->a[i] - cur->a[i]);
    const int st = it->ops->filter(it, dt, it->chk_r, ex);
    if (st) return st;
    if (it->ops->expand) {
      memcpy(it->chk_r, ex, len * sizeof *ex);
      it->ops->expand(it, it->chk_r, ex);
    }
  }
  const double span = fmax(mo->mesh->bbox[1] - mo->mesh->bbox[0],
                           mo->mesh->bbox[3] - mo->mesh->bbox[2]);
  const double bound = it->o.divergence_ratio;
  /* A reduced state is measured piece by piece where it could raise a run
   * maximum or diverge (range_bound.c), the rest left as it is: the maxima,
   * the divergence test and the controller's scale are those of the
   * expanded state, exactly. */
  if (it->rb) {
    const double lim = bound > 0.0 ? bound * span : INFINITY;
    double size;
    flapfe_deflection_measures m;
    flapfe__range_bound_check(it->rb, mo, nw->q, &it->run, fmin(it->run_size, lim), &size, &m);
    const double err = estimate ? max_translation(mo, ex) : 0.0;
    if (!isfinite(size) || !isfinite(err))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: diverged: the state is not finite at t = %g "
                          "(the last good state, t = %g, is kept)", fn, cur->t + dt, cur->t);
    if (beyond(size, bound, span))
      return diverged(fn, cur->t + dt, size, span, bound, cur->t);
    it->chk_m = m, it->chk_err = err, it->chk_qsize = size;
    return verdict(it, err, size);
  }
  const double *q = nw->q;
  if (it->ops->expand) {
    it->ops->expand(it, nw->q, qx);
    q = qx;
  }
  const double err = estimate ? max_translation(mo, ex) : 0.0, size = max_translation(mo, q);
  if (!isfinite(size) || !isfinite(err))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: diverged: the state is not finite at t = %g "
                        "(the last good state, t = %g, is kept)", fn, cur->t + dt, cur->t);
  if (beyond(size, bound, span))
    return diverged(fn, cur->t + dt, size, span, bound, cur->t);
  flapfe__deflection_measures(mo, q, &it->chk_m);
  it->chk_err = err, it->chk_qsize = size;
  return verdict(it, err, size);
}

void flapfe__integ_track_range_of(flapfe_integrator *it, const flapfe_deflection_measures *m) {
  flapfe_deflection_measures *r = &it->run;
  r->max_slope = fmax(r->max_slope, m->max_slope);
  r->max_deflection = fmax(r->max_deflection, m->max_deflection);
  r->deflection_ratio = fmax(r->deflection_ratio, m->deflection_ratio);
  r->panel_ratio = fmax(r->panel_ratio, m->panel_ratio);
  r->linear_range_exceeded |= m->linear_range_exceeded;
  r->model_range_exceeded |= m->model_range_exceeded;
}

void flapfe__integ_track_range(flapfe_integrator *it) {
  const double *q = it->cur.q;
  if (it->ops->expand) { /* the measures need the full-length state */
    it->ops->expand(it, it->cur.q, it->chk_q);
    q = it->chk_q;
  }
  flapfe_deflection_measures m;
  flapfe__deflection_measures(it->mo, q, &m);
  it->run_size = fmax(it->run_size, max_translation(it->mo, q));
  flapfe__integ_track_range_of(it, &m);
}
