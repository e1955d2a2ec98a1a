/* The aerodynamic model handle: creation, evaluation, and its load terms. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "aero_impl.h"

int flapfe_qs_build(flapfe_aero *a);

void flapfe_blade_element_options_init(flapfe_blade_element_options *o, size_t size) {
  const flapfe_blade_element_options d = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  flapfe_options_init(o, size, &d, sizeof d);
}

void flapfe_aero_free(flapfe_aero *a) {
  if (!a) return;
  if (a->pdestroy) a->pdestroy(a->puser);
  free(a->strips), free(a->selem), free(a->phi), free(a->wdof), free(a->Ma), free(a->Ca), free(a->Ka);
  for (int k = 0; k < 3; ++k) free(a->g[k]);
  free(a);
}

size_t flapfe_aero_strip_count(const flapfe_aero *a) { return a ? a->ns : 0; }

void flapfe_aero_body_stream(const flapfe_aero *a, const flapfe_rigid_state *s, double ub[3]) {
  for (int i = 0; i < 3; ++i) {
    ub[i] = 0.0;
    for (int k = 0; k < 3; ++k) /* R^T U: R column-major, R(k, i) = R[k + 3 i] */
      ub[i] += (s ? s->R[k + 3 * i] : (double)(k == i)) * a->Uinf[k];
    if (s) ub[i] -= s->v0[i]; /* relative to the body origin, which may move */
  }
}

/* A handle with its shared storage; matrices on the pattern if wanted. */
static int make(flapfe_model *mo, int kind, double rho, const double *uinf, int mats,
                const char *fn, flapfe_aero **out) {
  if (!mo->assembled)
    return flapfe_fail(FLAPFE_ESTATE, "%s: the model is not assembled (flapfe_model_assemble)", fn);
  if (!(rho > 0.0) || !isfinite(rho))
    return flapfe_fail(FLAPFE_EINVAL, "%s: air density %g must be finite and > 0", fn, rho);
  if (uinf && !flapfe_all_finite(uinf, 3))
    return flapfe_fail(FLAPFE_EINVAL, "%s: free stream is not finite", fn);
  flapfe_aero *a = flapfe_calloc(1, sizeof *a);
  if (!a) return flapfe_fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  a->kind = kind, a->mo = mo, a->rho = rho;
  if (uinf) memcpy(a->Uinf, uinf, sizeof a->Uinf);
  a->Umag = sqrt(a->Uinf[0] * a->Uinf[0] + a->Uinf[1] * a->Uinf[1] + a->Uinf[2] * a->Uinf[2]);
  int bad = 0;
  for (int k = 0; k < 3 && !bad; ++k) bad = !(a->g[k] = flapfe_calloc(mo->ndof, sizeof(double)));
  if (!bad && mats) {
    bad = flapfe_pattern_build_full(mo) != 0;
    const size_t nnz = bad ? 0 : mo->pat.ptr[mo->ndof];
    if (!bad && (mats & 1)) bad = !(a->Ma = flapfe_calloc(nnz, sizeof(double)));
    if (!bad && (mats & 2)) bad = !(a->Ca = flapfe_calloc(nnz, sizeof(double))) ||
                                  !(a->Ka = flapfe_calloc(nnz, sizeof(double)));
  }
  if (bad) {
    flapfe_aero_free(a);
    return flapfe_fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  *out = a;
  return FLAPFE_OK;
}

int flapfe_aero_create_quasi_steady(flapfe_model *mo, double rho, const double uinf[3],
                                    flapfe_aero **out) {
  static const char fn[] = "flapfe_aero_create_quasi_steady";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(uinf, "free_stream");
  if (flapfe_all_finite(uinf, 3) && uinf[0] == 0.0 && uinf[1] == 0.0 && uinf[2] == 0.0)
    return flapfe_fail(FLAPFE_EINVAL,
                       "%s: the free stream is zero: the paper's quasi-steady model is "
                       "proportional to U and says nothing in hover; use the blade-element "
                       "model (flapfe_aero_create_blade_element)", fn);
  flapfe_aero *a = NULL;
  int st = make(mo, FLAPFE_AERO_KIND_QS, rho, uinf, 2, fn, &a);
  if (!st) st = flapfe_qs_build(a);
  if (st) {
    flapfe_aero_free(a);
    return st;
  }
  *out = a;
  return FLAPFE_OK;
}

int flapfe_aero_create_blade_element(flapfe_model *mo, const flapfe_blade_element_options *opts,
                                     flapfe_aero **out) {
  static const char fn[] = "flapfe_aero_create_blade_element";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(mo, "model");
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  int st0 = flapfe_options_take(&o, sizeof o, opts,
                                offsetof(flapfe_blade_element_options, pitch_axis), fn, "opts");
  if (st0) return st0;
  if (o.fit != FLAPFE_FIT_DICKINSON && o.fit != FLAPFE_FIT_WANG && o.fit != FLAPFE_FIT_HOST)
    return flapfe_fail(FLAPFE_EINVAL, "%s: unknown fit %d", fn, o.fit);
  if (o.fit == FLAPFE_FIT_HOST && (!o.cl || !o.cd))
    return flapfe_fail(FLAPFE_EINVAL, "%s: FLAPFE_FIT_HOST needs both cl and cd callbacks", fn);
  if (o.terms == 0 || (o.terms & ~(unsigned)FLAPFE_AERO_ALL))
    return flapfe_fail(FLAPFE_EINVAL, "%s: terms = %u is not a non-empty set of "
                       "FLAPFE_AERO_* flags", fn, o.terms);
  if (!isfinite(o.pitch_axis) || !isfinite(o.cop) || o.cop >= 1.0)
    return flapfe_fail(FLAPFE_EINVAL, "%s: pitch_axis = %g, cop = %g (need finite, cop < 1)", fn,
                       o.pitch_axis, o.cop);
  if (o.n_edges == 1 || (o.n_edges && !o.edges))
    return flapfe_fail(FLAPFE_EINVAL, "%s: strip edges need n_edges >= 2 and an array", fn);
  for (size_t k = 0; k < o.n_edges; ++k)
    if (!isfinite(o.edges[k]) || (k && !(o.edges[k] > o.edges[k - 1])))
      return flapfe_fail(FLAPFE_EINVAL, "%s: strip edge %zu (%g) is not finite and ascending", fn,
                         k, o.edges[k]);
  flapfe_aero *a = NULL;
  int st = make(mo, FLAPFE_AERO_KIND_BE, o.rho_air, o.free_stream,
                (o.terms & FLAPFE_AERO_ADDED_MASS) ? 1 : 0, fn, &a);
  if (st) return st;
  a->be = o;
  st = flapfe_aero_build_strips(a, fn);
  a->be.edges = NULL, a->be.n_edges = 0; /* read once: the host's array is not kept */
  if (st) {
    flapfe_aero_free(a);
    return st;
  }
  *out = a;
  return FLAPFE_OK;
}

int flapfe_aero_create_pressure(flapfe_model *mo, const double uinf[3], flapfe_pressure_fn fn_p,
                                void *user, flapfe_destroy_fn destroy, flapfe_aero **out) {
  static const char fn[] = "flapfe_aero_create_pressure";
  int st = FLAPFE_OK;
  if (!out || !mo || !fn_p) {
    st = flapfe_fail(FLAPFE_EINVAL, "%s: argument '%s' is NULL", fn,
                     !out ? "out" : !mo ? "model" : "fn");
  } else {
    *out = NULL;
    st = make(mo, FLAPFE_AERO_KIND_PRESSURE, 1.0, uinf, 0, fn, out);
  }
  if (st) {
    if (destroy) destroy(user);
    return st;
  }
  (*out)->pfn = fn_p, (*out)->puser = user, (*out)->pdestroy = destroy;
  return FLAPFE_OK;
}

/* ---- load terms for the integrator ---- */

static int term_qs(void *self, const flapfe_load_ctx *c, double *f) {
  return flapfe_qs_eval(self, c->state, f);
}
static int term_be(void *self, const flapfe_load_ctx *c, double *f) {
  return flapfe_be_eval(self, c->state, c->q, c->v, f, NULL, NULL);
}
static int term_am(void *self, const flapfe_load_ctx *c, double *f) {
  return flapfe_be_added_mass_eval(self, c->state, f);
}
static int term_pressure(void *self, const flapfe_load_ctx *c, double *f) {
  return flapfe_pressure_eval(self, c->t, c->state, c->q, c->v, f);
}

int flapfe_aero_check_model(const flapfe_aero *a, const flapfe_model *mo, const char *fn) {
  if (a->mo != mo)
    return flapfe_fail(FLAPFE_EINVAL, "%s: the aerodynamic model was made for another model", fn);
  return FLAPFE_OK;
}

int flapfe_aero_terms(const flapfe_aero *a, flapfe_load_term *t, size_t cap, size_t *count) {
  void *self = (void *)a; /* the terms only read the handle */
  size_t n = 0;
  const flapfe_load_term none = {FLAPFE_PART_AERO, 0, NULL, self, NULL, NULL, NULL, NULL};
  if (cap < 2) return flapfe_fail(FLAPFE_ERANGE, "too many load terms");
  if (a->kind == FLAPFE_AERO_KIND_QS) {
    t[n] = none, t[n].eval = term_qs, t[n].C = a->Ca, t[n].K = a->Ka, ++n;
  } else if (a->kind == FLAPFE_AERO_KIND_PRESSURE) {
    t[n] = none, t[n].eval = term_pressure, t[n].nonlinear = 1, ++n;
  } else {
    if (a->be.terms & FLAPFE_AERO_ADDED_MASS) t[n] = none, t[n].eval = term_am, t[n].M = a->Ma, ++n;
    if (a->be.terms & (FLAPFE_AERO_TRANSLATIONAL | FLAPFE_AERO_ROTATIONAL))
      t[n] = none, t[n].eval = term_be, t[n].nonlinear = 1, ++n;
  }
  *count = n;
  return FLAPFE_OK;
}

int flapfe_aero_has_matrices(const flapfe_aero *a) { return a->Ma || a->Ca || a->Ka; }

/* ---- evaluation without time stepping ---- */

/* Force and moments about the origin of a plate load (w DOFs only), by the
 * rigid-body modes: translation in z, rotations about x (w = y, w_y = 1) and
 * y (w = -x, w_x = -1). */
static void resultants(const flapfe_model *mo, const double *f, double F[3], double M[3]) {
  const flapfe_mesh *m = mo->mesh;
  F[0] = F[1] = M[2] = 0.0, F[2] = M[0] = M[1] = 0.0;
  for (size_t k = 0; k < m->nn; ++k) {
    const double *fk = f + flapfe_model_gdof(mo, k, 0);
    const double x = m->xy[2 * k], y = m->xy[2 * k + 1];
    F[2] += fk[2];
    M[0] += y * fk[2] + fk[4];
    M[1] -= x * fk[2] + fk[3];
  }
}

int flapfe_aero_evaluate(const flapfe_aero *a, double t, const flapfe_rigid_state *s,
                         const double *q, const double *v, const double *acc, double *f,
                         size_t len, double *strips, flapfe_aero_loads *out) {
  static const char fn[] = "flapfe_aero_evaluate";
  FLAPFE_CHECK_NULL(a, "aero");
  FLAPFE_CHECK_NULL(out, "out");
  const flapfe_model *mo = a->mo;
  const size_t n = mo->ndof;
  if (f && len < n) return flapfe_fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, n);
  if (!isfinite(t)) return flapfe_fail(FLAPFE_EINVAL, "%s: t = %g", fn, t);
  if ((q && !flapfe_all_finite(q, n)) || (v && !flapfe_all_finite(v, n)) ||
      (acc && !flapfe_all_finite(acc, n)))
    return flapfe_fail(FLAPFE_ENONFINITE, "%s: q, v or a is not finite", fn);
  if (s && (!flapfe_all_finite(s->R, 9) || !flapfe_all_finite(s->omega, 3) ||
            !flapfe_all_finite(s->omega_dot, 3) || !flapfe_all_finite(s->a0, 3)))
    return flapfe_fail(FLAPFE_ENONFINITE, "%s: the rigid state is not finite", fn);
  double *fa = flapfe_calloc(n, sizeof(double)), *fm = flapfe_calloc(n, sizeof(double));
  if (!fa || !fm) {
    free(fa), free(fm);
    return flapfe_fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  flapfe_aero_loads L;
  memset(&L, 0, sizeof L);
  int st = FLAPFE_OK;
  double F[3], M[3];
  if (a->kind == FLAPFE_AERO_KIND_QS) {
    st = flapfe_qs_eval(a, s, fm);
    if (q) flapfe_csr_gemv(&mo->pat, a->Ka, -1.0, q, 1.0, fm);
    if (v) flapfe_csr_gemv(&mo->pat, a->Ca, -1.0, v, 1.0, fm);
  } else if (a->kind == FLAPFE_AERO_KIND_PRESSURE) {
    st = flapfe_pressure_eval(a, t, s, q, v, fm);
  } else {
    if (a->be.terms & (FLAPFE_AERO_TRANSLATIONAL | FLAPFE_AERO_ROTATIONAL))
      st = flapfe_be_eval(a, s, q, v, fa, strips, &L);
    if (!st && (a->be.terms & FLAPFE_AERO_ADDED_MASS)) {
      flapfe_be_added_mass_eval(a, s, fm);
      if (acc) flapfe_csr_gemv(&mo->pat, a->Ma, -1.0, acc, 1.0, fm);
    }
  }
  if (!st) {
    /* power of the nodal part: f . (rigid velocity field + v), the rigid
     * field w = omega_x y - omega_y x, w_x = -omega_y, w_y = omega_x */
    const flapfe_mesh *me = mo->mesh;
    const double wx = s ? s->omega[0] : 0.0, wy = s ? s->omega[1] : 0.0;
    for (size_t k = 0; k < me->nn; ++k) {
      const size_t g = flapfe_model_gdof(mo, k, 0);
      const double x = me->xy[2 * k], y = me->xy[2 * k + 1];
      L.power += fm[g + 2] * (wx * y - wy * x) - fm[g + 3] * wy + fm[g + 4] * wx;
    }
    if (v)
      for (size_t i = 0; i < n; ++i) L.power += fm[i] * v[i];
    resultants(mo, fm, F, M);
    const int slot = a->kind == FLAPFE_AERO_KIND_BE ? 2 : 0;
    for (int k = 0; k < 3; ++k) L.force[k] += F[k], L.moment[k] += M[k], L.term_force[slot][k] += F[k];
    for (int k = 0; k < 3; ++k) {
      L.force_inertial[k] = 0.0;
      for (int j = 0; j < 3; ++j) L.force_inertial[k] += (s ? s->R[k + 3 * j] : (double)(k == j)) * L.force[j];
    }
    if (f)
      for (size_t i = 0; i < n; ++i) f[i] = fa[i] + fm[i];
    *out = L;
  }
  free(fa), free(fm);
  return st;
}
