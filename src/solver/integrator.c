/*
 * The integrator's public calls: options, creation of the equations (model,
 * motion, air, load terms) for the steppers' create calls
 * (flapfe_integrator_create in full_order.c, _create_reduced in reduced.c),
 * and the calls that reach the stepper through its interface (stepper.h):
 * state, step, queries. Nothing here calls into a stepper's file.
 */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "../aero/aero_impl.h"
#include "../kinematics/kinematics.h"
#include "integrator_impl.h"

void flapfe_integrator_options_init(flapfe_integrator_options *o, size_t size) {
  const flapfe_integrator_options d = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  flapfe__options_init(o, size, &d, sizeof d);
}

void flapfe_integrator_free(flapfe_integrator *it) {
  if (!it) return;
  if (it->ops && it->impl) it->ops->destroy(it->impl);
  flapfe__loads_free(it);
  flapfe__state_free(&it->cur), flapfe__state_free(&it->trial);
  flapfe__rot_op_free(&it->rop);
  flapfe__free(it->opw), flapfe__free(it->chk_e), flapfe__free(it->chk_q), flapfe__free(it->chk_r);
  flapfe__range_bound_free(it->rb);
  flapfe__free(it);
}

int flapfe__integ_motion_at(const flapfe_integrator *it, double t, flapfe_rigid_state *s) {
  if (!it->kin) {
    *s = it->state;
    return FLAPFE_OK;
  }
  const int st = flapfe_kinematics_eval(it->kin, t, s);
  if (st) return st;
  if (!flapfe__all_finite(s->omega, 3) || !flapfe__all_finite(s->omega_dot, 3) ||
      !flapfe__all_finite(s->a0, 3))
    return flapfe__fail(FLAPFE_ENONFINITE, "integrator: the motion is not finite at t = %g", t);
  return FLAPFE_OK;
}

static int check_options(const flapfe_integrator_options *opts, flapfe_integrator_options *o,
                         const char *fn) {
  const flapfe_integrator_options d = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  *o = d;
  int st0 = flapfe__options_take(o, sizeof *o, opts, 2 * sizeof(size_t), fn, "opts");
  if (st0) return st0;
  if (o->scheme != FLAPFE_SCHEME_NEWMARK && o->scheme != FLAPFE_SCHEME_GENERALIZED_ALPHA)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown scheme %d", fn, o->scheme);
  if (o->scheme == FLAPFE_SCHEME_NEWMARK &&
      (!(o->gamma >= 0.5) || !(o->beta >= 0.25 * (o->gamma + 0.5) * (o->gamma + 0.5) - 1e-12) ||
       !isfinite(o->gamma) || !isfinite(o->beta)))
    return flapfe__fail(FLAPFE_EINVAL,
                       "%s: gamma = %g, beta = %g is not unconditionally stable (need "
                       "gamma >= 1/2, beta >= (gamma + 1/2)^2 / 4)", fn, o->gamma, o->beta);
  if (o->scheme == FLAPFE_SCHEME_GENERALIZED_ALPHA && !(o->rho_inf >= 0.0 && o->rho_inf <= 1.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: rho_inf = %g outside [0, 1]", fn, o->rho_inf);
  if (!isfinite(o->rayleigh_mass) || !isfinite(o->rayleigh_stiff) || o->rayleigh_mass < 0 ||
      o->rayleigh_stiff < 0)
    return flapfe__fail(FLAPFE_EINVAL, "%s: Rayleigh coefficients must be finite and >= 0", fn);
  if (o->linear_solve != FLAPFE_SOLVE_ITERATIVE && o->linear_solve != FLAPFE_SOLVE_DIRECT)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown linear_solve %d", fn, o->linear_solve);
  if (!(o->tol > 0.0 && o->tol < 1.0) || o->max_iter < 1)
    return flapfe__fail(FLAPFE_EINVAL, "%s: need 0 < tol < 1 and max_iter >= 1", fn);
  if (!(o->load_tol > 0.0 && o->load_tol < 1.0) || o->max_load_iter < 1)
    return flapfe__fail(FLAPFE_EINVAL, "%s: need 0 < load_tol < 1 and max_load_iter >= 1", fn);
  if (o->estimate_error != 0 && o->estimate_error != 1)
    return flapfe__fail(FLAPFE_EINVAL, "%s: estimate_error = %d must be 0 or 1", fn,
                        o->estimate_error);
  if (o->max_cut_backs > 20)
    return flapfe__fail(FLAPFE_EINVAL, "%s: max_cut_backs = %zu must be at most 20", fn,
                        o->max_cut_backs);
  if (!(o->divergence_ratio >= 0.0) || !isfinite(o->divergence_ratio))
    return flapfe__fail(FLAPFE_EINVAL, "%s: divergence_ratio = %g must be finite and >= 0 (0: "
                        "no bound)", fn, o->divergence_ratio);
  return FLAPFE_OK;
}


int flapfe__integ_create_equations(const flapfe_model *mo, const flapfe_kinematics *kin,
                                  const flapfe_aero *aero, const flapfe_integrator_options *opts,
                                  const char *fn, flapfe_integrator **out) {
  *out = NULL;
  FLAPFE_CHECK_NULL(mo, "model");
  if (!mo->assembled) return flapfe__fail(FLAPFE_ESTATE, "%s: the model is not assembled", fn);
  if (kin && mo->rot.method < 0)
    return flapfe__fail(FLAPFE_ESTATE,
                       "%s: a moving wing needs flapfe_model_setup_rotation first", fn);
  flapfe_integrator_options o;
  int st = check_options(opts, &o, fn);
  if (st) return st;
  if (aero && (st = flapfe__aero_check_model(aero, mo, fn))) return st;
  /* (the mounting read without flapfe_kinematics_mounting, which would leave
   * its "not mounted" in last_error on a successful create) */
  const flapfe_mounting *mount = flapfe__kinematics_mount_of(kin);
  double pitch_y = 0.0;
  if (mount && aero && flapfe__aero_pitch_axis(aero, &pitch_y) && pitch_y != mount->pitch_axis_y)
    return flapfe__fail(FLAPFE_EINVAL, "%s: the blade-element pitch axis y = %g is not the "
                       "mounting's pitch axis y = %g (set flapfe_blade_element_options.pitch_axis)",
                       fn, pitch_y, mount->pitch_axis_y);
  const int vk = mo->opts.geometry == FLAPFE_GEOMETRY_VON_KARMAN;
  if (vk && o.linear_solve == FLAPFE_SOLVE_DIRECT)
    return flapfe__fail(FLAPFE_EINVAL, "%s: a von Karman model is stepped by Newton on the "
                        "iterative solve; FLAPFE_SOLVE_DIRECT is for linear models", fn);
  if (vk && kin && mo->rot.method != FLAPFE_STIFFENING_NONE)
    return flapfe__fail(FLAPFE_EINVAL, "%s: a von Karman model makes its centrifugal stiffening "
                        "from its own in-plane field; set the rotation up with "
                        "FLAPFE_STIFFENING_NONE (STRIP and MEMBRANE are the linear plate's)", fn);
  flapfe_integrator *it = flapfe__calloc(1, sizeof *it);
  if (!it) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  it->mo = mo, it->kin = kin, it->aero = aero, it->o = o, it->n = mo->ndof;
  flapfe__scheme_from_options(&o, &it->sc);
  const size_t n = it->n;
  int bad = !(it->opw = flapfe__calloc(n, sizeof(double))) ||
            !(it->chk_e = flapfe__calloc(n, sizeof(double))) ||
            !(it->chk_q = flapfe__calloc(n, sizeof(double))) ||
            !(it->chk_r = flapfe__calloc(n, sizeof(double)));
  /* the pattern part: rotating-frame terms, aerodynamic matrices; built by
   * their owners (flapfe_model_setup_rotation, the aerodynamic model), never
   * here: the model is only read */
  if (!bad && (kin || vk || (aero && flapfe__aero_has_matrices(aero)))) {
    if (!mo->pat_row) {
      flapfe_integrator_free(it);
      return flapfe__fail(FLAPFE_ESTATE, "%s: the model has no node-pair pattern", fn);
    }
    it->nnz = mo->pat.ptr[n];
  }
  if (!bad && kin) bad = flapfe__rot_op_alloc(mo, &it->rop, 0) != 0;
  if (bad) {
    flapfe_integrator_free(it);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: cannot allocate the workspace for %zu DOF", fn, n);
  }
  if (kin) st = flapfe__loads_add_inertial(it);
  if (!st && vk) st = flapfe__loads_add_internal(it);
  if (!st && aero) {
    flapfe_load_term t[2];
    size_t nt = 0;
    st = flapfe__aero_terms(aero, t, 2, &nt);
    for (size_t k = 0; !st && k < nt; ++k) st = flapfe__loads_add(it, &t[k]);
  }
  if (!st) st = flapfe__loads_finalise(it);
  if (st) {
    flapfe_integrator_free(it);
    return st;
  }
  *out = it;
  return FLAPFE_OK;
}

int flapfe_integrator_set_state(flapfe_integrator *it, double t, const double *q,
                                const double *v) {
  static const char fn[] = "flapfe_integrator_set_state";
  FLAPFE_CHECK_NULL(it, "integrator");
  if (!isfinite(t)) return flapfe__fail(FLAPFE_EINVAL, "%s: t = %g", fn, t);
  if ((q && !flapfe__all_finite(q, it->n)) || (v && !flapfe__all_finite(v, it->n)))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: q or v not finite", fn);
  const int st = it->ops->set_state(it, t, q, v);
  if (!st) {
    it->nsteps = 0, it->last_dt = 0.0, it->rejected = 0, it->indefinite_steps = 0;
    it->cut_backs = 0, it->cut_level = 0, it->cut_good = 0;
    it->min_dt = it->max_dt = it->last_err = it->err_sum = it->run_size = it->dt_next = 0.0;
    memset(&it->run, 0, sizeof it->run);
    flapfe__integ_track_range(it);
  }
  return st;
}

void flapfe__integ_committed(flapfe_integrator *it, double dt) {
  ++it->nsteps, it->last_dt = dt;
  if (it->last_negative) ++it->indefinite_steps;
  it->min_dt = it->nsteps == 1 ? dt : fmin(it->min_dt, dt);
  it->max_dt = fmax(it->max_dt, dt);
  it->last_err = it->chk_err, it->err_sum += it->chk_err;
  it->run_size = fmax(it->run_size, it->chk_qsize);
  flapfe__integ_track_range_of(it, &it->chk_m);
}

/* A step that does not converge, taken in halves (options.max_cut_backs),
 * as CalculiX and the non-linear codes do: the shorter step's mass term
 * c0 M = M / (beta dt^2) grows fourfold a halving, so a balance whose
 * tangent is near singular (a Mylar panel buckling in the step) becomes
 * well conditioned again and the predictor lies closer to it. The state
 * before the call is kept (the integrator's scalars, the state block, the
 * load terms' own states, the motion's operators) and put back if a part
 * fails, so a failed call changes nothing.
 *
 * The cut is remembered (it->cut_level): the next calls start in
 * 2^cut_level parts, deeper if a part still needs it, and the level comes
 * back one after CUT_RELAX calls that needed no deeper cut. Measured on the
 * insect wing undamped at 11.6 Hz: without the memory every step of the
 * later cycles first failed whole (a failure costs a dozen passes). */
enum { CUT_RELAX = 8 };

typedef struct step_snapshot {
  flapfe_integrator it;
  double *q, *v, *a, *z;
} step_snapshot;

static int cut_back_ok(const flapfe_integrator *it, int st) {
  return (st == FLAPFE_ENOCONV || st == FLAPFE_ELAPACK) && !it->ctl_on && !it->ops->reduced &&
         it->o.max_cut_backs > 0;
}

/* One part of dt at cut depth `level`, split further while it fails. */
static int step_part(flapfe_integrator *it, double dt, size_t level, size_t *deepest) {
  int st = it->ops->step(it, dt);
  if (!st) {
    flapfe__integ_committed(it, dt);
    return FLAPFE_OK;
  }
  if (!cut_back_ok(it, st) || level >= it->o.max_cut_backs) return st;
  ++it->cut_backs;
  if (level + 1 > *deepest) *deepest = level + 1;
  st = step_part(it, 0.5 * dt, level + 1, deepest);
  if (!st) st = step_part(it, 0.5 * dt, level + 1, deepest);
  return st;
}

/* The call in parts: from `level` (the remembered cut, or 1 after the whole
 * step failed with st0 and the message `first`). */
static int step_in_parts(flapfe_integrator *it, double dt, size_t level, int st0,
                         const char *first) {
  static const char fn[] = "flapfe_integrator_step";
  const size_t n = it->n, nz = flapfe__loads_state_count(it);
  step_snapshot s;
  s.q = flapfe__malloc(3 * n * sizeof(double) + (nz + 1) * sizeof(double));
  if (!s.q) /* as if no cut-back were allowed */
    return st0 ? flapfe__fail(st0, "%s", first)
               : flapfe__fail(FLAPFE_ENOMEM, "%s: cannot keep the state for a cut-back", fn);
  s.v = s.q + n, s.a = s.v + n, s.z = s.a + n;
  s.it = *it;
  memcpy(s.q, it->cur.q, n * sizeof(double));
  memcpy(s.v, it->cur.v, n * sizeof(double));
  memcpy(s.a, it->cur.a, n * sizeof(double));
  if (nz) flapfe__loads_state_get(it, s.z);
  const double t0 = it->cur.t;
  const size_t parts = (size_t)1 << level;
  it->cut_backs += parts - 1;
  size_t deepest = level;
  int st = FLAPFE_OK;
  for (size_t k = 0; k < parts && !st; ++k) st = step_part(it, dt / (double)parts, level, &deepest);
  if (st) {
    char last[512];
    snprintf(last, sizeof last, "%s", flapfe_last_error());
    *it = s.it; /* the scalars and the state block's buffers as they were */
    memcpy(it->cur.q, s.q, n * sizeof(double));
    memcpy(it->cur.v, s.v, n * sizeof(double));
    memcpy(it->cur.a, s.a, n * sizeof(double));
    if (nz) flapfe__loads_state_set(it, s.z);
    if (flapfe__integ_rotating(it)) flapfe__rot_op_combine(it->mo, &it->rop, &it->state, 0, fn);
    if (it->ops->discard) it->ops->discard(it);
    flapfe__free(s.q);
    return flapfe__fail(st, "%s: the step from t = %g did not converge, nor in parts down to "
                        "dt / %g (options.max_cut_backs = %zu); the state stays at t = %g. %s%s"
                        "The last part: %s", fn, t0, ldexp(1.0, (int)it->o.max_cut_backs),
                        it->o.max_cut_backs, t0, first[0] ? "The whole step: " : "",
                        first[0] ? first : "", last);
  }
  flapfe__free(s.q);
  if (deepest > it->cut_level) { /* it needed more: start there next time */
    it->cut_level = deepest, it->cut_good = 0;
  } else if (++it->cut_good >= CUT_RELAX) {
    --it->cut_level, it->cut_good = 0; /* cut_level >= level >= 1 here */
  }
  return FLAPFE_OK;
}

static int integrator_step_call(flapfe_integrator *it, double dt) {
  static const char fn[] = "flapfe_integrator_step";
  FLAPFE_CHECK_NULL(it, "integrator");
  if (!(dt > 0.0) || !isfinite(dt))
    return flapfe__fail(FLAPFE_EINVAL, "%s: dt = %g must be finite and > 0", fn, dt);
  if (!isfinite(1.0 / (it->sc.bet * dt * dt)))
    return flapfe__fail(FLAPFE_EINVAL, "%s: dt = %g is too small (the scheme's 1/dt^2 "
                        "overflows)", fn, dt);
  if (it->cut_level && !it->ctl_on && !it->ops->reduced && it->o.max_cut_backs > 0)
    return step_in_parts(it, dt, it->cut_level, FLAPFE_OK, "");
  const int st = it->ops->step(it, dt);
  if (!st) {
    flapfe__integ_committed(it, dt);
  } else if (cut_back_ok(it, st)) {
    char first[512];
    snprintf(first, sizeof first, "%s. ", flapfe_last_error());
    return step_in_parts(it, dt, 1, st, first);
  }
  return st;
}

/* The public call: success leaves flapfe_last_error() as it was (a failure
 * inside that the call recovered from is not reported); a failure names it. */
int flapfe_integrator_step(flapfe_integrator *it, double dt) {
  flapfe__error_saved saved;
  flapfe__error_save(&saved);
  const int st = integrator_step_call(it, dt);
  if (st == FLAPFE_OK) flapfe__error_restore(&saved);
  return flapfe__named("flapfe_integrator_step", st);
}

void flapfe__integ_stats_of(const flapfe_integrator *it, flapfe_step_stats *s) {
  memset(s, 0, sizeof *s);
  s->iterations = it->last_iter, s->load_passes = it->last_load_iter;
  s->refactored = it->last_refactor, s->steps = it->nsteps, s->last_dt = it->last_dt;
  s->max_slope = it->run.max_slope, s->max_deflection_ratio = it->run.deflection_ratio;
  s->max_panel_ratio = it->run.panel_ratio;
  s->linear_range_exceeded = it->run.linear_range_exceeded;
  s->model_range_exceeded = it->run.model_range_exceeded;
  s->error_estimate = it->last_err, s->rejected = it->rejected;
  s->min_dt = it->min_dt, s->max_dt = it->max_dt, s->error_sum = it->err_sum;
  s->negative_pivots = it->last_negative, s->indefinite_steps = it->indefinite_steps;
  s->cut_backs = it->cut_backs;
}


int flapfe_integrator_step_stats(const flapfe_integrator *it, flapfe_step_stats *stats) {
  static const char fn[] = "flapfe_integrator_step_stats";
  FLAPFE_CHECK_NULL(it, "integrator");
  const int st = flapfe__output_check(stats, STEP_STATS_V1, fn, "stats");
  if (st) return st;
  flapfe_step_stats s;
  flapfe__integ_stats_of(it, &s);
  flapfe__output_put(stats, &s, sizeof s);
  return FLAPFE_OK;
}

static int integrator_advance_call(flapfe_integrator *it, double t_out, double dt_max,
                              flapfe_step_stats *stats) {
  static const char fn[] = "flapfe_integrator_advance";
  FLAPFE_CHECK_NULL(it, "integrator");
  int st = stats ? flapfe__output_check(stats, STEP_STATS_V1, fn, "stats") : FLAPFE_OK;
  if (st) return st;
  const double t0 = it->cur.t, span = t_out - t0;
  if (!isfinite(t_out) || !(span > 0.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: t_out = %g must be finite and after the current "
                       "time %g", fn, t_out, t0);
  if (!(dt_max > 0.0) || !isfinite(dt_max))
    return flapfe__fail(FLAPFE_EINVAL, "%s: dt_max = %g must be finite and > 0", fn, dt_max);
  const double steps = ceil(span / dt_max * (1.0 - 4.0 * DBL_EPSILON));
  if (!(steps <= 1e12))
    return flapfe__fail(FLAPFE_ERANGE, "%s: %g steps of at most %g s to reach t = %g", fn, steps,
                       dt_max, t_out);
  const size_t n = steps < 1.0 ? 1 : (size_t)steps;
  const double h = span / (double)n;
  const size_t before = it->nsteps;
  const double sum0 = it->err_sum;
  const size_t ind0 = it->indefinite_steps, cut0 = it->cut_backs;
  for (size_t k = 0; k < n && !st; ++k) st = flapfe_integrator_step(it, h);
  if (stats) {
    flapfe_step_stats s;
    flapfe__integ_stats_of(it, &s);
    s.steps = it->nsteps - before, s.rejected = 0;
    s.min_dt = s.max_dt = s.steps ? h : 0.0;
    s.error_sum = it->err_sum - sum0;
    s.indefinite_steps = it->indefinite_steps - ind0, s.cut_backs = it->cut_backs - cut0;
    flapfe__output_put(stats, &s, sizeof s);
  }
  return st;
}

/* The public call: success leaves flapfe_last_error() as it was (a failure
 * inside that the call recovered from is not reported); a failure names it. */
int flapfe_integrator_advance(flapfe_integrator *it, double t_out, double dt_max,
                              flapfe_step_stats *stats) {
  flapfe__error_saved saved;
  flapfe__error_save(&saved);
  const int st = integrator_advance_call(it, t_out, dt_max, stats);
  if (st == FLAPFE_OK) flapfe__error_restore(&saved);
  return flapfe__named("flapfe_integrator_advance", st);
}

double flapfe_integrator_time(const flapfe_integrator *it) { return it ? it->cur.t : NAN; }

const flapfe_model *flapfe_integrator_model(const flapfe_integrator *it) {
  return it ? it->mo : NULL;
}

const flapfe_aero *flapfe_integrator_aero(const flapfe_integrator *it) {
  return it ? it->aero : NULL;
}

size_t flapfe_integrator_lag_count(const flapfe_integrator *it) {
  return it ? flapfe__loads_state_count(it) : 0;
}

int flapfe_integrator_lag_state(const flapfe_integrator *it, double *z, size_t len) {
  static const char fn[] = "flapfe_integrator_lag_state";
  FLAPFE_CHECK_NULL(it, "integrator");
  const size_t n = flapfe__loads_state_count(it);
  if (n && !z) return flapfe__fail(FLAPFE_EINVAL, "%s: argument 'z' is NULL", fn);
  if (len < n) return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu lag states", fn, len, n);
  if (n) flapfe__loads_state_get(it, z);
  return FLAPFE_OK;
}

int flapfe_integrator_set_lag_state(flapfe_integrator *it, const double *z, size_t len) {
  static const char fn[] = "flapfe_integrator_set_lag_state";
  FLAPFE_CHECK_NULL(it, "integrator");
  const size_t n = flapfe__loads_state_count(it);
  if (len != n)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu, the integrator has %zu lag states", fn,
                        len, n);
  if (!n) return FLAPFE_OK;
  FLAPFE_CHECK_NULL(z, "z");
  if (!flapfe__all_finite(z, n))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the lag states are not finite", fn);
  flapfe__loads_state_set(it, z);
  return FLAPFE_OK;
}

int flapfe_integrator_state(const flapfe_integrator *it, double *q, double *v, double *a,
                            size_t len) {
  FLAPFE_CHECK_NULL(it, "integrator");
  if (len < it->n)
    return flapfe__fail(FLAPFE_EINVAL, "flapfe_integrator_state: len = %zu < %zu DOFs", len,
                       it->n);
  it->ops->state(it, q, v, a);
  return FLAPFE_OK;
}
