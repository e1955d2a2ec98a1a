/*
 * The integrator's life cycle: options, creation with its workspace and load
 * terms, the state (set with a consistent acceleration, all or nothing) and
 * the queries. The time scheme itself is in newmark.c.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "../aero/aero_impl.h"
#include "reduced_impl.h"

void flapfe_integrator_options_init(flapfe_integrator_options *o, size_t size) {
  const flapfe_integrator_options d = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  flapfe_options_init(o, size, &d, sizeof d);
}

void flapfe_integrator_free(flapfe_integrator *it) {
  if (!it) return;
  flapfe_loads_free(it);
  flapfe_reduced_free(it->rom);
  double **vecs[] = {&it->q, &it->v, &it->a, &it->w1, &it->w2, &it->w3, &it->w4, &it->w5,
                     &it->rhs, &it->rlin, &it->x, &it->xprev, &it->res, &it->dq, &it->fnl,
                     &it->rig, &it->S, &it->D, &it->gb};
  for (size_t k = 0; k < sizeof vecs / sizeof vecs[0]; ++k) free(*vecs[k]);
  flapfe_band_free(&it->A0);
  free(it->ipiv);
  free(it);
}

/* Evaluates the motion at t and combines the model for it. */
int flapfe_integ_set_kinematics(flapfe_integrator *it, double t, const char *fn) {
  if (!flapfe_integ_rotating(it)) return FLAPFE_OK;
  flapfe_rigid_state s;
  int st = flapfe_kinematics_eval(it->kin, t, &s);
  if (st) return st;
  if ((st = flapfe_model_combine(it->mo, &s, 0, fn))) return st;
  it->state = s;
  return FLAPFE_OK;
}

void flapfe_integ_restore_kinematics(flapfe_integrator *it, const flapfe_rigid_state *saved) {
  if (!flapfe_integ_rotating(it)) return;
  flapfe_model_combine(it->mo, saved, 0, "flapfe_integrator_step");
  it->state = *saved;
}

/* a = (M + Ma)^-1 (F(t, q, v) - C v - K q) at the model's current state (A0
 * as scratch). */
static int consistent_acceleration(flapfe_integrator *it, double t, const double *q,
                                   const double *v, double *a) {
  const flapfe_load_ctx c = {t, flapfe_integ_rotating(it) ? &it->state : NULL, q, v};
  int st = flapfe_loads_eval(it, &c, -1, a);
  if (st) return st;
  flapfe_integ_damping_mv(it, v, it->w1, 1);
  flapfe_integ_stiffness_mv(it, q, it->w2, 1);
  for (size_t i = 0; i < it->n; ++i) a[i] -= it->w1[i] + it->w2[i];
  const flapfe_step_coef mass_only = {1.0, 0.0, 0.0, 0.0};
  flapfe_effective_symmetric(it, &mass_only, NULL, &it->A0);
  it->A0_valid = 0;
  lapack_int info = LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)it->n,
                                        (lapack_int)it->A0.kd, it->A0.ab, (lapack_int)it->A0.ld);
  if (!info)
    info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)it->n, (lapack_int)it->A0.kd, 1,
                               it->A0.ab, (lapack_int)it->A0.ld, a, (lapack_int)it->n);
  if (info)
    return flapfe_fail(FLAPFE_ELAPACK, "integrator: mass factorisation failed (info %d)",
                       (int)info);
  return flapfe_all_finite(a, it->n)
             ? FLAPFE_OK
             : flapfe_fail(FLAPFE_ENONFINITE, "integrator: initial acceleration not finite");
}

static int check_options(const flapfe_integrator_options *opts, flapfe_integrator_options *o,
                         const char *fn) {
  const flapfe_integrator_options d = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  *o = d;
  int st0 = flapfe_options_take(o, sizeof *o, opts, 2 * sizeof(size_t), fn, "opts");
  if (st0) return st0;
  if (o->scheme != FLAPFE_SCHEME_NEWMARK && o->scheme != FLAPFE_SCHEME_GENERALIZED_ALPHA)
    return flapfe_fail(FLAPFE_EINVAL, "%s: unknown scheme %d", fn, o->scheme);
  if (o->scheme == FLAPFE_SCHEME_NEWMARK &&
      (!(o->gamma >= 0.5) || !(o->beta >= 0.25 * (o->gamma + 0.5) * (o->gamma + 0.5) - 1e-12) ||
       !isfinite(o->gamma) || !isfinite(o->beta)))
    return flapfe_fail(FLAPFE_EINVAL,
                       "%s: gamma = %g, beta = %g is not unconditionally stable (need "
                       "gamma >= 1/2, beta >= (gamma + 1/2)^2 / 4)", fn, o->gamma, o->beta);
  if (o->scheme == FLAPFE_SCHEME_GENERALIZED_ALPHA && !(o->rho_inf >= 0.0 && o->rho_inf <= 1.0))
    return flapfe_fail(FLAPFE_EINVAL, "%s: rho_inf = %g outside [0, 1]", fn, o->rho_inf);
  if (!isfinite(o->rayleigh_mass) || !isfinite(o->rayleigh_stiff) || o->rayleigh_mass < 0 ||
      o->rayleigh_stiff < 0)
    return flapfe_fail(FLAPFE_EINVAL, "%s: Rayleigh coefficients must be finite and >= 0", fn);
  if (o->linear_solve != FLAPFE_SOLVE_ITERATIVE && o->linear_solve != FLAPFE_SOLVE_DIRECT)
    return flapfe_fail(FLAPFE_EINVAL, "%s: unknown linear_solve %d", fn, o->linear_solve);
  if (!(o->tol > 0.0 && o->tol < 1.0) || o->max_iter < 1)
    return flapfe_fail(FLAPFE_EINVAL, "%s: need 0 < tol < 1 and max_iter >= 1", fn);
  if (!(o->load_tol > 0.0 && o->load_tol < 1.0) || o->max_load_iter < 1)
    return flapfe_fail(FLAPFE_EINVAL, "%s: need 0 < load_tol < 1 and max_load_iter >= 1", fn);
  return FLAPFE_OK;
}

int flapfe_integrator_create(flapfe_model *mo, const flapfe_kinematics *kin,
                             const flapfe_aero *aero, const flapfe_integrator_options *opts,
                             flapfe_integrator **out) {
  static const char fn[] = "flapfe_integrator_create";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(mo, "model");
  if (!mo->assembled) return flapfe_fail(FLAPFE_ESTATE, "%s: the model is not assembled", fn);
  if (kin && mo->rot.method < 0)
    return flapfe_fail(FLAPFE_ESTATE,
                       "%s: a moving wing needs flapfe_model_setup_rotation first", fn);
  flapfe_integrator_options o;
  int st = check_options(opts, &o, fn);
  if (st) return st;
  if (aero && (st = flapfe_aero_check_model(aero, mo, fn))) return st;
  flapfe_mounting mount;
  if (kin && aero && aero->kind == FLAPFE_AERO_KIND_BE &&
      flapfe_kinematics_mounting(kin, &mount) == FLAPFE_OK &&
      aero->be.pitch_axis != mount.pitch_axis_y)
    return flapfe_fail(FLAPFE_EINVAL, "%s: the blade-element pitch axis y = %g is not the "
                       "mounting's pitch axis y = %g (set flapfe_blade_element_options.pitch_axis)",
                       fn, aero->be.pitch_axis, mount.pitch_axis_y);
  flapfe_integrator *it = flapfe_calloc(1, sizeof *it);
  if (!it) return flapfe_fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  it->mo = mo, it->kin = kin, it->aero = aero, it->o = o, it->n = mo->ndof;
  it->ls = o.linear_solve == FLAPFE_SOLVE_DIRECT ? &flapfe_linsolve_lu : &flapfe_linsolve_cholesky;
  if (o.scheme == FLAPFE_SCHEME_GENERALIZED_ALPHA) {
    const double r = o.rho_inf;
    it->am = (2.0 * r - 1.0) / (r + 1.0), it->af = r / (r + 1.0);
    it->gam = 0.5 - it->am + it->af;
    it->bet = 0.25 * (1.0 - it->am + it->af) * (1.0 - it->am + it->af);
  } else {
    it->am = it->af = 0.0, it->gam = o.gamma, it->bet = o.beta;
  }
  const size_t n = it->n;
  double **vecs[] = {&it->q, &it->v, &it->a, &it->w1, &it->w2, &it->w3, &it->w4, &it->w5,
                     &it->rhs, &it->rlin, &it->x, &it->xprev, &it->res, &it->dq, &it->fnl};
  int bad = 0;
  for (size_t k = 0; k < sizeof vecs / sizeof vecs[0] && !bad; ++k)
    bad = !(*vecs[k] = flapfe_calloc(n, sizeof(double)));
  if (!bad) bad = !(it->rig = flapfe_calloc(n, 6 * sizeof(double)));
  /* the pattern part: rotating-frame terms, aerodynamic matrices */
  if (!bad && (kin || (aero && flapfe_aero_has_matrices(aero)))) {
    bad = flapfe_pattern_build_full(mo) != 0;
    if (!bad) it->nnz = mo->pat.ptr[n];
  }
  if (!bad && it->nnz)
    bad = !(it->S = flapfe_calloc(it->nnz, sizeof(double))) ||
          !(it->D = flapfe_calloc(it->nnz, sizeof(double)));
  if (!bad) bad = flapfe_band_alloc(&it->A0, n, mo->kd);
  if (!bad && o.linear_solve == FLAPFE_SOLVE_DIRECT) {
    it->gb_ld = 3 * mo->kd + 1;
    it->gb = flapfe_calloc(n, it->gb_ld * sizeof(double));
    it->ipiv = flapfe_calloc(n, sizeof(lapack_int));
    bad = !it->gb || !it->ipiv;
  }
  if (bad) {
    flapfe_integrator_free(it);
    return flapfe_fail(FLAPFE_ENOMEM, "%s: cannot allocate the workspace for %zu DOF", fn, n);
  }
  if (kin) st = flapfe_loads_add_inertial(it);
  if (!st && aero) {
    flapfe_load_term t[2];
    size_t nt = 0;
    st = flapfe_aero_terms(aero, t, 2, &nt);
    for (size_t k = 0; !st && k < nt; ++k) st = flapfe_loads_add(it, &t[k]);
  }
  if (!st) st = flapfe_loads_finalise(it);
  if (!st) st = flapfe_integrator_set_state(it, 0.0, NULL, NULL);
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
  if (!isfinite(t)) return flapfe_fail(FLAPFE_EINVAL, "%s: t = %g", fn, t);
  if ((q && !flapfe_all_finite(q, it->n)) || (v && !flapfe_all_finite(v, it->n)))
    return flapfe_fail(FLAPFE_ENONFINITE, "%s: q or v not finite", fn);
  if (it->rom) return flapfe_reduced_set_state(it, t, q, v);
  const size_t bytes = it->n * sizeof(double);
  /* the new state in scratch first: a failure changes nothing */
  double *nq = it->x, *nv = it->xprev, *na = it->fnl;
  it->fnl_valid = 0; /* fnl is scratch here */
  if (q) memcpy(nq, q, bytes);
  else memset(nq, 0, bytes);
  if (v) memcpy(nv, v, bytes);
  else memset(nv, 0, bytes);
  const flapfe_rigid_state saved = it->state;
  int st = flapfe_integ_set_kinematics(it, t, fn);
  if (!st) st = consistent_acceleration(it, t, nq, nv, na);
  if (st) {
    flapfe_integ_restore_kinematics(it, &saved);
    return st;
  }
  it->t = t;
  memcpy(it->q, nq, bytes), memcpy(it->v, nv, bytes), memcpy(it->a, na, bytes);
  return FLAPFE_OK;
}

double flapfe_integrator_time(const flapfe_integrator *it) { return it ? it->t : NAN; }

const flapfe_model *flapfe_integrator_model(const flapfe_integrator *it) { return it->mo; }

int flapfe_integrator_state(const flapfe_integrator *it, double *q, double *v, double *a,
                            size_t len) {
  FLAPFE_CHECK_NULL(it, "integrator");
  if (len < it->n)
    return flapfe_fail(FLAPFE_EINVAL, "flapfe_integrator_state: len = %zu < %zu DOFs", len,
                       it->n);
  flapfe_reduced_sync((flapfe_integrator *)it); /* expands a reduced state (a cache) */
  if (q) memcpy(q, it->q, it->n * sizeof(double));
  if (v) memcpy(v, it->v, it->n * sizeof(double));
  if (a) memcpy(a, it->a, it->n * sizeof(double));
  return FLAPFE_OK;
}

int flapfe_integrator_last_step_stats(const flapfe_integrator *it, size_t *iterations,
                                      int *refactored) {
  FLAPFE_CHECK_NULL(it, "integrator");
  if (iterations) *iterations = it->last_iter;
  if (refactored) *refactored = it->last_refactor;
  return FLAPFE_OK;
}

int flapfe_integrator_last_load_iterations(const flapfe_integrator *it, size_t *iterations) {
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(iterations, "iterations");
  *iterations = it->last_load_iter;
  return FLAPFE_OK;
}
