/*
 * The aerodynamic model handle: what every kind shares (storage, the free
 * stream, the load terms' instances, evaluation for the host) and the
 * calls that reach a kind through its table (aero_impl.h). The kinds and
 * their create calls are in quasi_steady.c, blade_element.c, pressure.c.
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "aero_impl.h"

void flapfe_aero_free(flapfe_aero *a) {
  if (!a) return;
  if (a->pdestroy) a->pdestroy(a->puser);
  flapfe__free(a->strips), flapfe__free(a->selem), flapfe__free(a->phi), flapfe__free(a->wdof), flapfe__free(a->Ma), flapfe__free(a->Ca), flapfe__free(a->Ka);
  for (int k = 0; k < 3; ++k) flapfe__free(a->g[k]);
  flapfe__free(a);
}

size_t flapfe_aero_strip_count(const flapfe_aero *a) { return a ? a->ns : 0; }

void flapfe__aero_body_stream(const flapfe_aero *a, const flapfe_rigid_state *s, double ub[3]) {
  flapfe__rotate3(s ? s->R : NULL, 1, a->Uinf, ub); /* R^T U */
  for (int i = 0; i < 3 && s; ++i) ub[i] -= s->v0[i]; /* relative to the moving origin */
}

int flapfe__aero_set_directions(flapfe_aero *a, const double up[3], const double fwd[3],
                               const char *fn) {
  if (!flapfe__all_finite(up, 3) || !flapfe__all_finite(fwd, 3))
    return flapfe__fail(FLAPFE_EINVAL, "%s: the up or forward direction is not finite", fn);
  const double nu = sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
  const double nf = sqrt(fwd[0] * fwd[0] + fwd[1] * fwd[1] + fwd[2] * fwd[2]);
  if (!(nu > 1e-12 * fmax(nf, 1.0)) || !isfinite(nu) || !isfinite(nf))
    return flapfe__fail(FLAPFE_EINVAL, "%s: the up direction (%g, %g, %g) must be a non-zero "
                       "vector", fn, up[0], up[1], up[2]);
  for (int k = 0; k < 3; ++k) a->up[k] = up[k] / nu;
  if (nf > 0.0)
    for (int k = 0; k < 3; ++k) a->fwd[k] = fwd[k] / nf;
  else
    for (int k = 0; k < 3; ++k) a->fwd[k] = a->Umag > 0.0 ? -a->Uinf[k] / a->Umag : 0.0;
  return FLAPFE_OK;
}

int flapfe__aero_make(flapfe_model *mo, const flapfe_aero_kind *kind, double rho,
                     const double *uinf, int mats, const char *fn, flapfe_aero **out) {
  if (!mo->assembled)
    return flapfe__fail(FLAPFE_ESTATE, "%s: the model is not assembled (flapfe_model_assemble)", fn);
  if (!(rho > 0.0) || !isfinite(rho))
    return flapfe__fail(FLAPFE_EINVAL, "%s: air density %g must be finite and > 0", fn, rho);
  if (uinf && !flapfe__all_finite(uinf, 3))
    return flapfe__fail(FLAPFE_EINVAL, "%s: free stream is not finite", fn);
  if (uinf && !isfinite(rho * (uinf[0] * uinf[0] + uinf[1] * uinf[1] + uinf[2] * uinf[2])))
    return flapfe__fail(FLAPFE_EINVAL, "%s: free stream (%g, %g, %g) m/s: its dynamic pressure "
                        "overflows", fn, uinf[0], uinf[1], uinf[2]);
  flapfe_aero *a = flapfe__calloc(1, sizeof *a);
  if (!a) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  a->kind = kind, a->mo = mo, a->rho = rho;
  if (uinf) memcpy(a->Uinf, uinf, sizeof a->Uinf);
  a->Umag = sqrt(a->Uinf[0] * a->Uinf[0] + a->Uinf[1] * a->Uinf[1] + a->Uinf[2] * a->Uinf[2]);
  {
    const double up[3] = {0.0, -1.0, 0.0}, fwd[3] = {0.0, 0.0, 0.0};
    (void)flapfe__aero_set_directions(a, up, fwd, fn); /* cannot fail */
  }
  int bad = 0;
  for (int k = 0; k < 3 && !bad; ++k) bad = !(a->g[k] = flapfe__calloc(mo->ndof, sizeof(double)));
  if (!bad && mats) {
    bad = flapfe__pattern_build_full(mo) != 0;
    const size_t nnz = bad ? 0 : mo->pat.ptr[mo->ndof];
    if (!bad && (mats & FLAPFE_AERO_MATS_MASS))
      bad = !(a->Ma = flapfe__calloc(nnz, sizeof(double)));
    if (!bad && (mats & FLAPFE_AERO_MATS_DAMPING_STIFFNESS)) bad = !(a->Ca = flapfe__calloc(nnz, sizeof(double))) ||
                                  !(a->Ka = flapfe__calloc(nnz, sizeof(double)));
  }
  if (bad) {
    flapfe_aero_free(a);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  *out = a;
  return FLAPFE_OK;
}

/* ---- load terms for the integrator ---- */

int flapfe__aero_term_new(const flapfe_aero *a, const flapfe_load_ops *ops, int nonlinear,
                         size_t lag_channels, flapfe_load_term *t) {
  flapfe_aero_term *inst = flapfe__calloc(1, sizeof *inst);
  if (!inst || (lag_channels && (flapfe__lag_alloc(&inst->lag, lag_channels) ||
                                 !(inst->work = flapfe__calloc(lag_channels, sizeof(double)))))) {
    if (inst) flapfe__lag_free(&inst->lag);
    flapfe__free(inst);
    return flapfe__fail(FLAPFE_ENOMEM, "cannot allocate an aerodynamic load term");
  }
  inst->a = a;
  *t = (flapfe_load_term){ops, inst, FLAPFE_PART_AERO, nonlinear, NULL, NULL, NULL};
  return FLAPFE_OK;
}

void flapfe__aero_term_free(void *inst) {
  flapfe_aero_term *t = inst;
  if (!t) return;
  flapfe__lag_free(&t->lag);
  flapfe__free(t->work);
  flapfe__free(t);
}

/* ---- lag states as term states (load_term.h) ---- */

static size_t lag_count(const void *inst) { return 2 * ((const flapfe_aero_term *)inst)->lag.m; }

static void lag_get(const void *inst, double *z) {
  const flapfe_lag *l = &((const flapfe_aero_term *)inst)->lag;
  memcpy(z, l->z, 2 * l->m * sizeof(double));
}

static void lag_set(void *inst, const double *z) {
  flapfe_lag *l = &((flapfe_aero_term *)inst)->lag;
  memcpy(l->z, z, 2 * l->m * sizeof(double));
}

static void lag_commit(void *inst) { flapfe__lag_commit(&((flapfe_aero_term *)inst)->lag); }

const flapfe_term_states flapfe__aero_lag_states = {lag_count, lag_get, lag_set, lag_commit};

flapfe_lag_use flapfe__aero_term_lag_use(flapfe_aero_term *t, const flapfe_load_ctx *c) {
  const flapfe_lag_use u = {t->lag.m ? &t->lag : NULL, t->lag.m ? &t->lag : NULL, c->t, c->mode,
                            c->af};
  return u;
}

const flapfe_lag *flapfe__aero_terms_lag(const flapfe_aero *a, const flapfe_load_term *terms,
                                       size_t n) {
  for (size_t k = 0; k < n; ++k) {
    const flapfe_load_term *t = &terms[k];
    if (t->part != FLAPFE_PART_AERO || t->ops->states != &flapfe__aero_lag_states) continue;
    const flapfe_aero_term *at = t->inst;
    if (at->a == a && at->lag.m) return &at->lag;
  }
  return NULL;
}

int flapfe__aero_check_model(const flapfe_aero *a, const flapfe_model *mo, const char *fn) {
  if (a->mo != mo)
    return flapfe__fail(FLAPFE_EINVAL, "%s: the aerodynamic model was made for another model", fn);
  return FLAPFE_OK;
}

int flapfe__aero_terms(const flapfe_aero *a, flapfe_load_term *t, size_t cap, size_t *count) {
  *count = 0;
  return a->kind->terms(a, t, cap, count);
}

int flapfe__aero_has_matrices(const flapfe_aero *a) { return a->Ma || a->Ca || a->Ka; }

size_t flapfe__aero_corrections(const flapfe_aero *a, double *F) {
  return a->kind->corrections ? a->kind->corrections(a, F) : 0;
}

int flapfe__aero_pitch_axis(const flapfe_aero *a, double *y) {
  if (!a->kind->pitch_axis) return 0;
  *y = a->kind->pitch_axis(a);
  return 1;
}

/* ---- evaluation without time stepping ---- */

/* Force and moments about the origin of a plate load (w DOFs only), by the
 * rigid-body modes: translation in z, rotations about x (w = y, w_y = 1) and
 * y (w = -x, w_x = -1). */
static void resultants(const flapfe_model *mo, const double *f, double F[3], double M[3]) {
  const flapfe_mesh *m = mo->mesh;
  F[0] = F[1] = M[2] = 0.0, F[2] = M[0] = M[1] = 0.0;
  for (size_t k = 0; k < m->nn; ++k) {
    const double *fk = f + flapfe__model_gdof(mo, k, 0);
    const double x = m->xy[2 * k], y = m->xy[2 * k + 1];
    F[2] += fk[2];
    M[0] += y * fk[2] + fk[4];
    M[1] -= x * fk[2] + fk[3];
  }
}

int flapfe_aero_evaluate(const flapfe_aero *a, double t, const flapfe_rigid_state *s,
                         const double *q, const double *v, const double *acc, double *f,
                         size_t len, double *strips, flapfe_aero_loads *out) {
  FLAPFE_CHECK_NULL(a, "aero");
  return flapfe__aero_evaluate_lagged(a, NULL, t, s, q, v, acc, f, len, strips, out);
}

int flapfe__aero_evaluate_lagged(const flapfe_aero *a, const flapfe_lag *lag, double t,
                                const flapfe_rigid_state *s, const double *q, const double *v,
                                const double *acc, double *f, size_t len, double *strips,
                                flapfe_aero_loads *out) {
  static const char fn[] = "flapfe_aero_evaluate";
  const int st0 = flapfe__output_check(out, FLAPFE__AERO_LOADS_V06, fn, "out");
  if (st0) return st0;
  const flapfe_model *mo = a->mo;
  const size_t n = mo->ndof;
  if (f && len < n) return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, n);
  if (!isfinite(t)) return flapfe__fail(FLAPFE_EINVAL, "%s: t = %g", fn, t);
  if ((q && !flapfe__all_finite(q, n)) || (v && !flapfe__all_finite(v, n)) ||
      (acc && !flapfe__all_finite(acc, n)))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: q, v or a is not finite", fn);
  if (s && (!flapfe__all_finite(s->R, 9) || !flapfe__all_finite(s->omega, 3) ||
            !flapfe__all_finite(s->omega_dot, 3) || !flapfe__all_finite(s->a0, 3)))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the rigid state is not finite", fn);
  double *fa = flapfe__calloc(n, sizeof(double)), *fm = flapfe__calloc(n, sizeof(double));
  if (!fa || !fm) {
    flapfe__free(fa), flapfe__free(fm);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  flapfe_aero_loads L;
  memset(&L, 0, sizeof L);
  double F[3], M[3];
  const flapfe_lag_use lu = {lag, NULL, t, FLAPFE_LOAD_STEP, 0.0};
  int st = a->kind->evaluate(a, lag ? &lu : NULL, t, s, q, v, acc, fa, fm, strips, &L);
  if (!st) {
    /* power of the nodal part: f . (rigid velocity field + v), the rigid
     * field the plate's normal velocity relative to the air, w = -u_B,z +
     * omega_x y - omega_y x, w_x = -omega_y, w_y = omega_x */
    const flapfe_mesh *me = mo->mesh;
    const double wx = s ? s->omega[0] : 0.0, wy = s ? s->omega[1] : 0.0;
    double ub[3];
    flapfe__aero_body_stream(a, s, ub);
    for (size_t k = 0; k < me->nn; ++k) {
      const size_t g = flapfe__model_gdof(mo, k, 0);
      const double x = me->xy[2 * k], y = me->xy[2 * k + 1];
      L.power += fm[g + 2] * (wx * y - wy * x - ub[2]) - fm[g + 3] * wy + fm[g + 4] * wx;
    }
    if (v)
      for (size_t i = 0; i < n; ++i) L.power += fm[i] * v[i];
    resultants(mo, fm, F, M);
    const int slot = a->kind->nodal_slot;
    for (int k = 0; k < 3; ++k) L.force[k] += F[k], L.moment[k] += M[k], L.term_force[slot][k] += F[k];
    flapfe__rotate3(s ? s->R : NULL, 0, L.force, L.force_inertial);
    for (int k = 0; k < 3; ++k)
      L.lift += L.force_inertial[k] * a->up[k], L.thrust += L.force_inertial[k] * a->fwd[k];
    if (f)
      for (size_t i = 0; i < n; ++i) f[i] = fa[i] + fm[i];
    flapfe__output_put(out, &L, sizeof L);
  }
  flapfe__free(fa), flapfe__free(fm);
  return st;
}
