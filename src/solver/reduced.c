/*
 * The reduced-order integrator (doc/theory.md, section 11): the integrated
 * equations of full_order.c, Galerkin-projected on the basis V of
 * reduced_basis.c, q = V x:
 *   V^T (M + Ma) V x'' + V^T (C + G + Ca) V x' + V^T (K + P + K_rot + Ka) V x
 *     = V^T F(t, V x, V x'),
 * stepped by the same Newmark / generalized-alpha scheme with the reduced
 * matrix factorised directly (r x r LU) and the state-dependent loads
 * iterated to a fixed point. Every time-varying matrix is a combination of
 * fifteen projected bases with the weights of flapfe__model_combine
 * (flapfe__rotating_weights); the loads of the built-in terms are projected
 * vectors with the coefficients of the full-order terms, and the blade-
 * element model is evaluated on projected strip reads (src/aero/reduced.c).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "reduced_impl.h"

static const flapfe_stepper_ops reduced_ops;

/* The reduced stepper of an integrator, or NULL. */
static flapfe_reduced *rom_of(const flapfe_integrator *it) {
  return it->ops == &reduced_ops ? it->impl : NULL;
}

void flapfe_reduced_options_init(flapfe_reduced_options *o, size_t size) {
  const flapfe_reduced_options d = FLAPFE_REDUCED_OPTIONS_INIT;
  flapfe__options_init(o, size, &d, sizeof d);
}

static void reduced_free(void *impl) {
  flapfe_reduced *R = impl;
  if (!R) return;
  double **arr[] = {&R->W, &R->M, &R->Ma, &R->C, &R->Ca, &R->K, &R->Ka, &R->Mt, &R->Ct,
                    &R->Kt, &R->Rp, &R->xs, &R->vs, &R->as, &R->A,
                    &R->Gc, &R->Kv, &R->Gr, &R->Kr, &R->Ps, &R->Pa, &R->psum, &R->A0, &R->rlin, &R->fnl, &R->fnew, &R->fprev, &R->fprev2, &R->fk, &R->rprev, &R->abar, &R->vbar,
                    &R->tmp, &R->tmp2, &R->fr, &R->qf, &R->vf, &R->af, &R->ff, &R->e, &R->y};
  for (size_t k = 0; k < sizeof arr / sizeof arr[0]; ++k) flapfe__free(*arr[k]);
  for (int k = 0; k < FLAPFE_NRB; ++k) flapfe__free(R->B[k]);
  for (size_t k = 0; k < R->nrl; ++k)
    if (R->rl[k].destroy) R->rl[k].destroy(R->rl[k].self);
  flapfe__free(R->ipiv);
  flapfe__band_free(&R->Kf);
  flapfe__free(R);
}

void flapfe__reduced_project(const flapfe_reduced *R, size_t n, const double *f, double *y) {
  flapfe__project_columns(R->W, n, R->m, f, y);
}

void flapfe__reduced_expand(const flapfe_reduced *R, size_t n, const double *x, double *f) {
  flapfe__expand_columns(R->W, n, R->r, x, f);
}

/* The full-length q, v, a of the current reduced state. */
static void state(const flapfe_integrator *it, double *q, double *v, double *a) {
  const flapfe_reduced *R = it->impl;
  if (q) flapfe__reduced_expand(R, it->n, it->cur.q, q);
  if (v) flapfe__reduced_expand(R, it->n, it->cur.v, v);
  if (a) flapfe__reduced_expand(R, it->n, it->cur.a, a);
}

/* ---- projections made once ---- */

typedef void (*op_fn)(const flapfe_integrator *it, const double *vals, const double *x, double *y);

static void op_mass(const flapfe_integrator *it, const double *vals, const double *x, double *y) {
  (void)vals;
  flapfe__csr_matvec(&it->mo->Ms, x, y);
}
static void op_pattern(const flapfe_integrator *it, const double *vals, const double *x,
                       double *y) {
  flapfe__csr_gemv(&it->mo->pat, vals, 1.0, x, 0.0, y);
}
static void op_stiffness(const flapfe_integrator *it, const double *vals, const double *x,
                         double *y) {
  (void)vals;
  flapfe__model_stiffness_mv(it->mo, x, y);
}
static void op_rayleigh(const flapfe_integrator *it, const double *vals, const double *x,
                        double *y) {
  (void)vals;
  const flapfe_model *mo = it->mo;
  flapfe__model_k_mv(mo, x, it->opw); /* the free K: the penalty is no material */
  flapfe__csr_gemv(&mo->Ms, mo->Ms.val, it->o.rayleigh_mass, x, 0.0, y);
  for (size_t i = 0; i < it->n; ++i) y[i] += it->o.rayleigh_stiff * it->opw[i];
}

/* *out (m x r) = W^T op(V). */
static int project_op(const flapfe_integrator *it, flapfe_reduced *R, op_fn op,
                      const double *vals, double **out) {
  const size_t n = it->n;
  if (!(*out = flapfe__calloc(R->m, R->r * sizeof(double)))) return -1;
  for (size_t j = 0; j < R->r; ++j) {
    op(it, vals, R->W + j * n, R->ff);
    flapfe__reduced_project(R, n, R->ff, *out + j * R->m);
  }
  return 0;
}

static int make_projections(flapfe_integrator *it, flapfe_reduced *R) {
  const flapfe_model *mo = it->mo;
  const size_t n = it->n, m = R->m, r = R->r;
  int bad = project_op(it, R, op_mass, NULL, &R->M) || project_op(it, R, op_stiffness, NULL, &R->K);
  if (!bad && (it->o.rayleigh_mass != 0.0 || it->o.rayleigh_stiff != 0.0))
    bad = project_op(it, R, op_rayleigh, NULL, &R->C);
  if (!bad && it->Ma) bad = project_op(it, R, op_pattern, it->Ma, &R->Ma);
  if (!bad && it->Ca) bad = project_op(it, R, op_pattern, it->Ca, &R->Ca);
  if (!bad && it->Ka) bad = project_op(it, R, op_pattern, it->Ka, &R->Ka);
  if (!bad)
    bad = !(R->Mt = flapfe__calloc(m, r * sizeof(double))) ||
          !(R->Ct = flapfe__calloc(m, r * sizeof(double))) ||
          !(R->Kt = flapfe__calloc(m, r * sizeof(double))) ||
          !(R->Rp = flapfe__calloc(6, r * sizeof(double)));
  if (bad) return -1;
  for (size_t p = 0; p < m * r; ++p) {
    R->Mt[p] = R->M[p] + (R->Ma ? R->Ma[p] : 0.0);
    R->Ct[p] = (R->C ? R->C[p] : 0.0) + (R->Ca ? R->Ca[p] : 0.0);
    R->Kt[p] = R->K[p] + (R->Ka ? R->Ka[p] : 0.0);
  }
  /* resultants of the penalty reactions P V */
  const double *rig = R->W + r * n;
  for (size_t j = 0; j < r; ++j)
    for (int k = 0; k < 6; ++k) {
      double s = 0.0;
      for (size_t i = 0; i < n; ++i)
        if (mo->dof_clamped[i]) s += mo->penalty * R->W[j * n + i] * rig[(size_t)k * n + i];
      R->Rp[(size_t)k + 6 * j] = s;
    }
  if (!it->kin) return 0;
  /* the fifteen rotating-frame bases: S_aa, S_ab and S_ab^T, the K_G patterns */
  const size_t nnz = it->nnz, *tr = mo->pat_tr;
  double *t = flapfe__calloc(nnz, sizeof(double));
  if (!t) return -1;
  static const int src[FLAPFE_NRB] = {FLAPFE_S_XX, FLAPFE_S_YY, FLAPFE_S_ZZ, FLAPFE_S_XY,
                                      FLAPFE_S_XY, FLAPFE_S_XZ, FLAPFE_S_XZ, FLAPFE_S_YZ,
                                      FLAPFE_S_YZ, FLAPFE_KG_P1, FLAPFE_KG_P2, FLAPFE_KG_P3,
                                      FLAPFE_KG_P4, FLAPFE_KG_P5, FLAPFE_KG_P6};
  for (int k = 0; k < FLAPFE_NRB && !bad; ++k) {
    const double *b = mo->rot.basis[src[k]];
    const int transposed = k == FLAPFE_RB_YX || k == FLAPFE_RB_ZX || k == FLAPFE_RB_ZY;
    if (transposed) {
      for (size_t p = 0; p < nnz; ++p) t[p] = b[tr[p]];
      b = t;
    }
    bad = project_op(it, R, op_pattern, b, &R->B[k]);
  }
  flapfe__free(t);
  return bad || flapfe__reduced_rotating_make(R) ? -1 : 0;
}

/* Each load term's own projection, where it has one. */
static int project_terms(const flapfe_integrator *it, flapfe_reduced *R) {
  for (size_t k = 0; k < it->nterms; ++k) {
    const flapfe_load_term *t = &it->terms[k];
    R->nrl = k + 1;
    if (!t->ops->project) continue;
    const int st = t->ops->project(t->inst, R->W, it->n, R->r, R->m, &R->rl[k]);
    if (st) return st;
  }
  return FLAPFE_OK;
}

/* ---- reduced operators of a state ---- */

/* y[0 .. r-1] (+)= P[0 .. r-1, :] x for P with r columns of leading
 * dimension ld (m: a projection; r: a compact top block; NULL: nothing). */
static void mv_top(const flapfe_reduced *R, const double *P, size_t ld, const double *x,
                   double *y, int add) {
  const size_t r = R->r;
  if (!add) memset(y, 0, r * sizeof *y);
  if (!P) return;
  for (size_t j = 0; j < r; ++j) {
    const double c = x[j];
    const double *col = P + j * ld;
    for (size_t i = 0; i < r; ++i) y[i] += col[i] * c;
  }
}

/* out[0..5] += rows r .. r+5 of P times x, scaled. */
static void mv_bottom(const flapfe_reduced *R, const double *P, double scale, const double *x,
                      double out[6]) {
  if (!P) return;
  for (size_t j = 0; j < R->r; ++j)
    for (int k = 0; k < 6; ++k) out[k] += scale * P[R->r + (size_t)k + j * R->m] * x[j];
}

/* fr[0 .. m-1] += one term's projected load at (t, s, x, xd): its own
 * projection, or its load on the expanded state projected. */
static int term_load(const flapfe_integrator *it, flapfe_reduced *R, size_t k, double t,
                     const flapfe_rigid_state *s, const double *x, const double *xd,
                     int *expanded, double *fr) {
  const size_t n = it->n, m = R->m;
  const flapfe_load_term *tm = &it->terms[k];
  if (k < R->nrl && R->rl[k].residual) return R->rl[k].residual(R->rl[k].self, t, s, x, xd, fr);
  if (!*expanded) {
    flapfe__reduced_expand(R, n, x, R->qf);
    flapfe__reduced_expand(R, n, xd, R->vf);
    *expanded = 1;
  }
  memset(R->ff, 0, n * sizeof(double));
  const flapfe_load_ctx c = {t, s, R->qf, R->vf, FLAPFE_LOAD_STEP, it->sc.af, 0.0};
  const int st = tm->ops->residual(tm->inst, &c, R->ff);
  if (st) return st;
  flapfe__reduced_project(R, n, R->ff, R->tmp);
  for (size_t i = 0; i < m; ++i) fr[i] += R->tmp[i];
  return FLAPFE_OK;
}

/* fr[0 .. m-1] = the projected loads of the terms at (t, s, x, xd): which
 * FLAPFE_TERMS_*, part < 0 all parts. The projected air is summed last (the
 * order of the sums the reduced model was verified with). */
static int reduced_loads(const flapfe_integrator *it, flapfe_reduced *R, double t,
                         const flapfe_rigid_state *s, const double *x, const double *xd,
                         int which, int part, double *fr) {
  const flapfe_rigid_state *sa = it->kin ? s : NULL;
  memset(fr, 0, R->m * sizeof *fr);
  int expanded = 0;
  for (int pass = 0; pass < 2; ++pass)
    for (size_t k = 0; k < it->nterms; ++k) {
      const flapfe_load_term *tm = &it->terms[k];
      const int late = tm->part == FLAPFE_PART_AERO && k < R->nrl && R->rl[k].residual;
      if (late != pass || (part >= 0 && tm->part != part)) continue;
      if (which >= 0 && tm->nonlinear != which) continue;
      const int st = term_load(it, R, k, t, sa, x, xd, &expanded, fr);
      if (st) return st;
    }
  return flapfe__all_finite(fr, R->m)
             ? FLAPFE_OK
             : flapfe__fail(FLAPFE_ENONFINITE, "reduced integrator: a load is not finite at t = %g", t);
}

/* LU with partial pivoting of the r x r matrix R->A in place (r is small:
 * a plain loop beats the library call's overhead); lu_solve: b <- A^-1 b. */
static int lu_factor(flapfe_reduced *R) {
  const size_t r = R->r;
  double *A = R->A;
  for (size_t k = 0; k < r; ++k) {
    size_t p = k;
    double big = fabs(A[k + k * r]);
    for (size_t i = k + 1; i < r; ++i)
      if (fabs(A[i + k * r]) > big) big = fabs(A[i + k * r]), p = i;
    R->ipiv[k] = (lapack_int)p;
    if (!(big > 0.0) || !isfinite(big))
      return flapfe__fail(FLAPFE_ELAPACK, "reduced integrator: the reduced matrix is singular "
                         "(pivot %zu is %g)", k, big);
    if (p != k)
      for (size_t j = 0; j < r; ++j) {
        const double t = A[k + j * r];
        A[k + j * r] = A[p + j * r], A[p + j * r] = t;
      }
    const double inv = 1.0 / A[k + k * r];
    for (size_t i = k + 1; i < r; ++i) A[i + k * r] *= inv;
    for (size_t j = k + 1; j < r; ++j) {
      const double c = A[k + j * r];
      if (c == 0.0) continue;
      double *aj = A + j * r;
      const double *ak = A + k * r;
      for (size_t i = k + 1; i < r; ++i) aj[i] -= ak[i] * c;
    }
  }
  return FLAPFE_OK;
}
static void lu_solve(const flapfe_reduced *R, double *b) {
  const size_t r = R->r;
  const double *A = R->A;
  for (size_t k = 0; k < r; ++k) {
    const size_t p = (size_t)R->ipiv[k];
    if (p != k) {
      const double t = b[k];
      b[k] = b[p], b[p] = t;
    }
  }
  for (size_t j = 0; j < r; ++j) { /* L y = b, unit diagonal */
    const double c = b[j];
    if (c != 0.0)
      for (size_t i = j + 1; i < r; ++i) b[i] -= A[i + j * r] * c;
  }
  for (size_t j = r; j-- > 0;) { /* U x = y */
    b[j] /= A[j + j * r];
    const double c = b[j];
    if (c != 0.0)
      for (size_t i = 0; i < j; ++i) b[i] -= A[i + j * r] * c;
  }
}

/* The state at t from full-length q, v: x = V^T (M + Ma) q (the mass-
 * orthogonal projection: V is mass-orthonormal), x'' from the reduced
 * balance; into the trial block, swapped in on success. */
static int set_state(flapfe_integrator *it, double t, const double *q, const double *v) {
  static const char fn[] = "flapfe_integrator_set_state";
  flapfe_reduced *R = it->impl;
  const size_t n = it->n, r = R->r, m = R->m;
  flapfe_rigid_state s;
  int st = flapfe__integ_motion_at(it, t, &s);
  if (st) return st;
  double *x = it->trial.q, *xd = it->trial.v, *a = it->trial.a;
  for (int k = 0; k < 2; ++k) {
    const double *src = k ? v : q;
    double *dst = k ? xd : x;
    if (!src) {
      memset(dst, 0, r * sizeof *dst);
      continue;
    }
    flapfe__integ_mass_mv(it, src, R->ff, 1);
    flapfe__reduced_project(R, n, R->ff, R->fr);
    memcpy(dst, R->fr, r * sizeof *dst);
  }
  flapfe__reduced_rotating_state(it, R, &s);
  if ((st = reduced_loads(it, R, t, &s, x, xd, FLAPFE_TERMS_ALL, -1, R->fr))) return st;
  memcpy(a, R->fr, r * sizeof *a);
  for (size_t j = 0; j < r; ++j)
    for (size_t i = 0; i < r; ++i)
      a[i] -= (R->Ct[i + j * m] + R->Gr[i + j * r]) * xd[j] + (R->Kt[i + j * m] + R->Kr[i + j * r]) * x[j];
  for (size_t j = 0; j < r; ++j)
    for (size_t i = 0; i < r; ++i) R->A[i + j * r] = R->Mt[i + j * m];
  if ((st = lu_factor(R))) return st;
  lu_solve(R, a);
  if (!flapfe__all_finite(a, r))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the acceleration is not finite", fn);
  it->trial.t = t;
  flapfe__state_swap(&it->cur, &it->trial);
  it->state = s;
  R->nfnl = 0, R->have_balance = 0;
  R->nrho = 0, R->rho_next = 0, R->since_check = 0, R->gmax = 0.0;
  return FLAPFE_OK;
}

static int refresh_state(flapfe_integrator *it) {
  flapfe_reduced *R = it->impl;
  state(it, R->qf, R->af, NULL);
  return set_state(it, it->cur.t, R->qf, R->af);
}

/* ---- the error control ---- */

static int sample_residual(flapfe_integrator *it, flapfe_reduced *R, double *eta_out) {
  const flapfe_model *mo = it->mo;
  const size_t n = it->n;
  const double *xs = R->have_balance ? R->xs : it->cur.q,
               *vs = R->have_balance ? R->vs : it->cur.v,
               *as = R->have_balance ? R->as : it->cur.a;
  const double ts = R->have_balance ? R->ts : it->cur.t;
  const flapfe_rigid_state *ss = R->have_balance ? &R->ss : &it->state;
  int st = FLAPFE_OK;
  if (it->kin && (st = flapfe__rot_op_combine(mo, &it->rop, ss, 0,
                                             "flapfe_integrator_reduced_residual")))
    return st;
  flapfe__reduced_expand(R, n, xs, R->qf);
  flapfe__reduced_expand(R, n, vs, R->vf);
  flapfe__reduced_expand(R, n, as, R->af);
  const flapfe_load_ctx c = {ts, it->kin ? ss : NULL, R->qf, R->vf, FLAPFE_LOAD_STEP, it->sc.af, 0.0};
  if ((st = flapfe__loads_eval(it, &c, FLAPFE_TERMS_ALL, R->ff))) return st;
  double *res = R->ff, *e = R->e, *y = R->y;
  flapfe__integ_mass_mv(it, R->af, y, 1);
  for (size_t i = 0; i < n; ++i) res[i] -= y[i];
  flapfe__integ_damping_mv(it, R->vf, y, 1);
  for (size_t i = 0; i < n; ++i) res[i] -= y[i];
  flapfe__integ_stiffness_mv(it, R->qf, y, 1);
  for (size_t i = 0; i < n; ++i) res[i] -= y[i];
  memcpy(e, res, n * sizeof *e);
  const lapack_int info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n,
                                              (lapack_int)R->Kf.kd, 1, R->Kf.ab,
                                              (lapack_int)R->Kf.ld, e, (lapack_int)n);
  if (info)
    return flapfe__fail(FLAPFE_ELAPACK, "reduced integrator: the residual's solve failed "
                       "(dpbtrs info %d)", (int)info);
  double en = 0.0, qn = 0.0;
  for (size_t i = 0; i < n; ++i) en += res[i] * e[i];
  flapfe__model_stiffness_mv(mo, R->qf, y);
  for (size_t i = 0; i < n; ++i) qn += R->qf[i] * y[i];
  en = sqrt(fmax(en, 0.0)), qn = sqrt(fmax(qn, 0.0));
  if (!isfinite(en) || !isfinite(qn))
    return flapfe__fail(FLAPFE_ENONFINITE, "reduced integrator: the residual is not finite at "
                       "t = %g", ts);
  R->qmax = fmax(R->qmax, qn);
  const double den = fmax(R->qmax, en);
  const double eta = den > 0.0 ? en / den : 0.0;
  ++R->samples;
  R->last_eta = eta;
  if (eta > R->max_eta) R->max_eta = eta, R->max_eta_time = ts;
  if (eta > R->o.residual_warn) R->warning = 1;
  if (eta_out) *eta_out = eta;
  return FLAPFE_OK;
}

int flapfe_integrator_reduced_residual(flapfe_integrator *it, double *eta, double *res,
                                       size_t len) {
  static const char fn[] = "flapfe_integrator_reduced_residual";
  FLAPFE_CHECK_NULL(it, "integrator");
  flapfe_reduced *R = rom_of(it);
  if (!R) return flapfe__fail(FLAPFE_ESTATE, "%s: not a reduced-order integrator", fn);
  if (res && len < it->n)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, it->n);
  const int st = sample_residual(it, R, eta);
  if (!st && res) memcpy(res, R->ff, it->n * sizeof(double));
  return st;
}

int flapfe_integrator_reduced_basis(const flapfe_integrator *it, size_t j, double *v,
                                    size_t len) {
  static const char fn[] = "flapfe_integrator_reduced_basis";
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(v, "v");
  const flapfe_reduced *R = rom_of(it);
  if (!R) return flapfe__fail(FLAPFE_ESTATE, "%s: not a reduced-order integrator", fn);
  if (j >= R->r) return flapfe__fail(FLAPFE_ERANGE, "%s: shape %zu of %zu", fn, j, R->r);
  if (len < it->n) return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, it->n);
  memcpy(v, R->W + j * it->n, it->n * sizeof(double));
  return FLAPFE_OK;
}

/* ---- the step ---- */

/* The first estimate of the step's state-dependent load f (r entries): the
 * last three steps' loads extrapolated in time to the new balance point, by
 * the Lagrange polynomial through their balance points (steps h0, h1, h2 of
 * the loads fnl, fprev, fprev2; balance points af h_k + (1-af) h_{k-1}
 * apart). Equal steps give the weights 3, -3, 1 (and 2, -1) and use them
 * exactly, so a run at a fixed step is unchanged by the step history. */
static void predict_load(const flapfe_integrator *it, const flapfe_reduced *R, double dt,
                         double *f) {
  const size_t r = R->r;
  const double af = it->sc.af, *h = R->tfnl;
  if (R->nfnl >= 3 && h[0] == dt && h[1] == dt && h[2] == dt) {
    for (size_t i = 0; i < r; ++i) f[i] = 3.0 * (R->fnl[i] - R->fprev[i]) + R->fprev2[i];
  } else if (R->nfnl == 2 && h[0] == dt && h[1] == dt) {
    for (size_t i = 0; i < r; ++i) f[i] = 2.0 * R->fnl[i] - R->fprev[i];
  } else if (R->nfnl >= 2) {
    /* balance points relative to fnl's: T1 (fprev), T2 (fprev2), tau (new) */
    const double T1 = -(af * h[1] + (1.0 - af) * h[0]);
    const double T2 = T1 - (af * h[2] + (1.0 - af) * h[1]);
    const double tau = af * h[0] + (1.0 - af) * dt;
    if (R->nfnl >= 3) {
      const double l0 = (tau - T1) * (tau - T2) / (T1 * T2);
      const double l1 = tau * (tau - T2) / (T1 * (T1 - T2));
      const double l2 = tau * (tau - T1) / (T2 * (T2 - T1));
      for (size_t i = 0; i < r; ++i) f[i] = l0 * R->fnl[i] + l1 * R->fprev[i] + l2 * R->fprev2[i];
    } else {
      const double l1 = tau / T1;
      for (size_t i = 0; i < r; ++i) f[i] = (1.0 - l1) * R->fnl[i] + l1 * R->fprev[i];
    }
  } else {
    memcpy(f, R->fnl, r * sizeof(double));
  }
}

/* One pass on the state-dependent load estimate f: x = A^-1 (rlin + f) (the
 * step's solution for it), g = F_nl at x's balance point; f is converged
 * when g - f is below load_tol of g, else the correction is g - f.
 *
 * The checking evaluation of the second pass may be skipped (theory 11,
 * "One evaluation a step"). Its f is the first pass's g, and the change it
 * would find is the first change seen through the fixed-point map's
 * derivative, |J A^-1 d0| <= rho |d0|, rho the map's contraction in that
 * direction; so x is taken as converged without evaluating g again when
 * rho_hat |d0| <= load_tol |g0|, rho_hat = FLAPFE__RHO_SAFETY times the
 * largest |d1| / |d0| of the last FLAPFE__RHO_SEEN steps that did evaluate
 * it. A step checks at least every FLAPFE__CHECK_EVERY steps, and always
 * until a ratio has been seen, so rho_hat follows the stroke. */
typedef struct load_pass {
  flapfe_integrator *it;
  flapfe_reduced *R;
  const flapfe_scheme_step *sc;
  const flapfe_rigid_state *s;
  double *x, *g;
  double d0;     /* the first pass's change |g0 - f0| */
  int may_skip;  /* the second pass may skip its evaluation */
  int skipped;   /* it did */
  double rho;    /* |d1| / |d0| seen by the second pass, or -1 */
  double size;   /* |g| of the last evaluation */
} load_pass;

static double rho_hat(const flapfe_reduced *R) {
  double m = 0.0;
  for (int k = 0; k < R->nrho; ++k) m = fmax(m, R->rho[k]);
  return FLAPFE__RHO_SAFETY * m;
}

static int load_pass_fn(void *ctx, size_t k, const double *f, double *df, int *done,
                        int *stalled) {
  load_pass *p = ctx;
  flapfe_integrator *it = p->it;
  flapfe_reduced *R = p->R;
  const size_t r = R->r;
  double *x = p->x, *g = p->g;
  (void)stalled;
  for (size_t i = 0; i < r; ++i) x[i] = R->rlin[i] + f[i];
  lu_solve(R, x);
  ++it->last_iter;
  if (!it->nonlinear) {
    *done = 1;
    return FLAPFE_OK;
  }
  if (k == 1 && p->may_skip) { /* f is g0: the load of this x within the estimate */
    memcpy(g, f, r * sizeof *g);
    p->skipped = 1, *done = 1;
    return FLAPFE_OK;
  }
  flapfe__scheme_midpoint(&it->sc, p->sc, r, x, R->vbar, it->cur.q, it->cur.v, R->xs, R->vs);
  ++it->last_load_iter;
  const int st = reduced_loads(it, R, p->sc->tstar, p->s, R->xs, R->vs, FLAPFE_TERMS_STATE, -1, g);
  if (st) return st;
  double change = 0.0, size = 0.0;
  for (size_t i = 0; i < r; ++i) {
    const double d = g[i] - f[i];
    change += d * d, size += g[i] * g[i];
    df[i] = d;
  }
  change = sqrt(change), size = sqrt(size);
  const double scale = fmax(size, R->gmax); /* the run's largest load so far */
  p->size = size;
  *done = change <= R->o.load_tol * scale || change == 0.0;
  if (k == 0) {
    p->d0 = change;
    p->may_skip = R->nrho > 0 && R->since_check + 1 < FLAPFE__CHECK_EVERY &&
                  rho_hat(R) * change <= R->o.load_tol * scale;
  } else if (k == 1 && p->d0 > 0.0) {
    p->rho = change / p->d0;
  }
  return FLAPFE_OK;
}

static int filter(flapfe_integrator *it, double dt, const double *x, double *y);

static int step(flapfe_integrator *it, double dt) {
  static const char fn[] = "flapfe_integrator_step";
  flapfe_reduced *R = it->impl;
  const size_t r = R->r;
  const double am = it->sc.am, af = it->sc.af;
  flapfe_scheme_step sc;
  flapfe__scheme_step_init(&it->sc, it->cur.t, dt, &sc);
  const double c1 = sc.c1, cm = sc.cm, cf = sc.cf, tstar = sc.tstar;
  const flapfe_state_block *cur = &it->cur;
  flapfe_rigid_state s, s1;
  int st = flapfe__integ_motion_at(it, tstar, &s);
  if (st) return st;
  s1 = s;
  if (af != 0.0 && (st = flapfe__integ_motion_at(it, cur->t + dt, &s1))) return st;
  /* A = cm Mt + cf [Kt + c1 Ct] (kept while the step's coefficients stay)
   * + cf [K_rot + c1 G] of this state; Gr (and Kr for the generalized-alpha
   * balance point) for the right-hand side */
  if (R->a0key[0] != cm || R->a0key[1] != cf || R->a0key[2] != c1) {
    for (size_t j = 0; j < r; ++j)
      for (size_t i = 0; i < r; ++i) {
        const size_t p = i + j * R->m;
        R->A0[i + j * r] = cm * R->Mt[p] + cf * (R->Kt[p] + c1 * R->Ct[p]);
      }
    R->a0key[0] = cm, R->a0key[1] = cf, R->a0key[2] = c1;
  }
  flapfe__reduced_rotating_step(it, R, &s, cf, c1, R->A0, af != 0.0);
  double *abar = R->abar, *vbar = R->vbar, *x = it->trial.q;
  flapfe__scheme_predict(&it->sc, &sc, r, cur->q, cur->v, cur->a, abar, vbar);
  /* rlin = F_lin(t*) - Mt[(1-am) abar + am a] - (Ct + G)[(1-af) vbar + af v] - af (Kt + Kv) q */
  if ((st = reduced_loads(it, R, tstar, &s, cur->q, cur->v, FLAPFE_TERMS_LINEAR, -1, R->fr)))
    return st;
  memcpy(R->rlin, R->fr, r * sizeof(double));
  flapfe__scheme_rhs_mix(&it->sc, r, abar, vbar, cur->a, cur->v, R->tmp, R->tmp2);
  mv_top(R, R->Mt, R->m, R->tmp, R->fnew, 0);
  for (size_t i = 0; i < r; ++i) R->rlin[i] -= R->fnew[i];
  mv_top(R, R->Ct, R->m, R->tmp2, R->fnew, 0);
  mv_top(R, R->Gr, r, R->tmp2, R->fnew, 1);
  for (size_t i = 0; i < r; ++i) R->rlin[i] -= R->fnew[i];
  if (af != 0.0) {
    mv_top(R, R->Kt, R->m, cur->q, R->fnew, 0);
    mv_top(R, R->Kr, r, cur->q, R->fnew, 1);
    for (size_t i = 0; i < r; ++i) R->rlin[i] -= af * R->fnew[i];
  }
  if ((st = lu_factor(R))) return st;
  /* the state-dependent loads to a fixed point (iterate.c), each pass one
   * r x r solve: started from the last steps' loads extrapolated in time,
   * relaxed with Aitken's factor */
  const int nl = it->nonlinear;
  double *f = R->fk, *g = R->fr;
  if (!nl) memset(f, 0, r * sizeof(double));
  else if (R->nfnl >= 1) predict_load(it, R, dt, f);
  else if ((st = reduced_loads(it, R, tstar, &s, cur->q, cur->v, FLAPFE_TERMS_STATE, -1, f)))
    return st;
  R->have_balance = 0; /* xs, vs are scratch below */
  it->last_iter = 0, it->last_load_iter = 0;
  load_pass p = {it, R, &sc, &s, x, g, 0.0, 0, 0, -1.0, 0.0};
  const flapfe__iteration o = {r, it->o.max_load_iter, 1, R->rprev};
  size_t passes = 0;
  st = flapfe__iterate(&o, f, R->fnew, load_pass_fn, &p, &passes);
  if (st == FLAPFE_ENOCONV)
    return flapfe__fail(FLAPFE_ENOCONV, "%s: the state-dependent loads did not converge in %zu "
                        "passes at t = %g (reduce dt or raise max_load_iter)", fn,
                        it->o.max_load_iter, cur->t + dt);
  if (st) return st;
  if (!flapfe__all_finite(x, r))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the solution is not finite at t = %g", fn,
                       cur->t + dt);
  /* the new state, and the balance point (for the error control), made
   * before anything is committed so that a failing sample leaves the last
   * good state */
  flapfe_state_block *nw = &it->trial;
  flapfe__scheme_correct(&sc, r, x, abar, vbar, nw->q, nw->v, nw->a);
  if ((st = flapfe__integ_check_trial(it, dt))) return st;
  for (size_t i = 0; i < r; ++i) {
    R->xs[i] = (1.0 - af) * nw->q[i] + af * cur->q[i];
    R->vs[i] = (1.0 - af) * nw->v[i] + af * cur->v[i];
    R->as[i] = (1.0 - am) * nw->a[i] + am * cur->a[i];
  }
  R->ts = tstar, R->ss = s, R->have_balance = 1;
  if (R->o.residual_every && (R->steps + 1) % R->o.residual_every == 0 &&
      (st = sample_residual(it, R, NULL))) {
    R->have_balance = 0;
    return st;
  }
  /* the time step's share of the error, for the report: the local error
   * estimate through the step's factor (filter), relative to the largest
   * state so far, both in the mass norm (O(r^2)) */
  {
    const double c = flapfe__scheme_error_coef(&it->sc) * dt * dt;
    for (size_t i = 0; i < r; ++i) R->tmp[i] = c * (nw->a[i] - cur->a[i]);
    filter(it, dt, R->tmp, R->tmp2);
    const double en = flapfe__norm2(R->tmp2, r);
    R->xmax = fmax(R->xmax, flapfe__norm2(nw->q, r));
    R->last_dte = en; /* absolute here; relative to xmax when reported */
    if (en > R->max_dte) R->max_dte = en, R->max_dte_time = cur->t + dt;
  }
  ++R->steps;
  if (nl) {
    memcpy(R->fprev2, R->fprev, r * sizeof(double));
    memcpy(R->fprev, R->fnl, r * sizeof(double));
    memcpy(R->fnl, g, r * sizeof(double));
    R->tfnl[2] = R->tfnl[1], R->tfnl[1] = R->tfnl[0], R->tfnl[0] = dt;
    R->nfnl = R->nfnl < 3 ? R->nfnl + 1 : 3;
    /* the contraction seen, kept only by a committed step (a rejected
     * trial leaves no trace) */
    R->gmax = fmax(R->gmax, p.size);
    if (p.rho >= 0.0) {
      R->rho[R->rho_next] = p.rho;
      R->rho_next = (R->rho_next + 1) % FLAPFE__RHO_SEEN;
      R->nrho = R->nrho < FLAPFE__RHO_SEEN ? R->nrho + 1 : FLAPFE__RHO_SEEN;
      R->since_check = 0;
    } else if (p.skipped) {
      ++R->since_check;
    }
  }
  nw->t = cur->t + dt;
  flapfe__state_swap(&it->cur, nw);
  it->state = s1;
  return FLAPFE_OK;
}

/* ---- root loads ---- */

static int root_loads(const flapfe_integrator *it, const double r0[3], flapfe_root_loads *L) {
  flapfe_reduced *R = it->impl; /* scratch: Gc, Kv, fr */
  const flapfe_state_block *cur = &it->cur;
  const size_t r = R->r;
  flapfe_root_loads out;
  memset(&out, 0, sizeof out);
  flapfe__reduced_rotating_bottom(it, R, &it->state);
  mv_bottom(R, R->M, -1.0, cur->a, out.elastic);
  mv_bottom(R, R->C, -1.0, cur->v, out.elastic);
  mv_bottom(R, R->Gc, -1.0, cur->v, out.elastic);
  mv_bottom(R, R->Kv, -1.0, cur->q, out.elastic);
  for (size_t j = 0; j < r; ++j)
    for (int k = 0; k < 6; ++k) out.total[k] += R->Rp[(size_t)k + 6 * j] * cur->q[j];
  const int parts[3] = {FLAPFE_PART_INERTIAL, FLAPFE_PART_AERO, FLAPFE_PART_EXTERNAL};
  double *dst[3] = {out.inertial, out.aero, out.external};
  for (int p = 0; p < 3; ++p) {
    const int st = reduced_loads(it, R, cur->t, &it->state, cur->q, cur->v, FLAPFE_TERMS_ALL,
                                 parts[p], R->fr);
    if (st) return st;
    for (int k = 0; k < 6; ++k) dst[p][k] = R->fr[r + (size_t)k];
  }
  mv_bottom(R, R->Ma, -1.0, cur->a, out.aero);
  mv_bottom(R, R->Ca, -1.0, cur->v, out.aero);
  mv_bottom(R, R->Ka, -1.0, cur->q, out.aero);
  /* about r0: M(r0) = M(0) - r0 x F */
  double *all[5] = {out.total, out.inertial, out.elastic, out.aero, out.external};
  for (int p = 0; p < 5; ++p) {
    double *v = all[p];
    const double F[3] = {v[0], v[1], v[2]};
    v[3] -= r0[1] * F[2] - r0[2] * F[1];
    v[4] -= r0[2] * F[0] - r0[0] * F[2];
    v[5] -= r0[0] * F[1] - r0[1] * F[0];
  }
  for (int k = 0; k < 6; ++k)
    out.summed[k] = out.inertial[k] + out.elastic[k] + out.aero[k] + out.external[k];
  /* a truncated basis gets the penalty reactions P V x only as the mode-
   * displacement estimate; the force summation converges with the modes */
  memcpy(out.total, out.summed, sizeof out.total);
  *L = out;
  return FLAPFE_OK;
}

static void expand(const flapfe_integrator *it, const double *x, double *y) {
  flapfe__reduced_expand(it->impl, it->n, x, y);
}

/* The error filter with the step's LU factor of A (held in R->A during the step). */
static int filter(flapfe_integrator *it, double dt, const double *x, double *y) {
  flapfe_reduced *R = it->impl;
  mv_top(R, R->Mt, R->m, x, y, 0);
  const double cm = (1.0 - it->sc.am) / (it->sc.bet * dt * dt);
  for (size_t i = 0; i < R->r; ++i) y[i] *= cm;
  lu_solve(R, y);
  return FLAPFE_OK;
}

static const flapfe_stepper_ops reduced_ops = {1,      set_state,  refresh_state, step,
                                               state,  root_loads, reduced_free,  expand,
                                               filter, NULL};

/* ---- creation ---- */

static int check_reduced_options(const flapfe_reduced_options *in, flapfe_reduced_options *o,
                                 const char *fn) {
  const flapfe_reduced_options d = FLAPFE_REDUCED_OPTIONS_INIT;
  *o = d;
  int st0 = flapfe__options_take(o, sizeof *o, in, 2 * sizeof(size_t), fn, "ropts");
  if (st0) return st0;
  if (o->modes < 1) return flapfe__fail(FLAPFE_EINVAL, "%s: modes = 0: need at least one", fn);
  if (o->corrections & ~(unsigned)(FLAPFE_CORRECT_INERTIAL | FLAPFE_CORRECT_AERO))
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown correction flags 0x%x", fn, o->corrections);
  if (!(o->correction_tol >= 0.0 && o->correction_tol < 1.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: correction_tol = %g outside [0, 1)", fn,
                       o->correction_tol);
  if (!(o->load_tol > 0.0 && o->load_tol < 1.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: need 0 < load_tol < 1 (got %g)", fn, o->load_tol);
  if (!(o->step_warn > 0.0) || !isfinite(o->step_warn))
    return flapfe__fail(FLAPFE_EINVAL, "%s: step_warn = %g must be finite and > 0", fn,
                        o->step_warn);
  if (!(o->residual_warn > 0.0) || !isfinite(o->residual_warn))
    return flapfe__fail(FLAPFE_EINVAL, "%s: residual_warn = %g must be finite and > 0", fn,
                       o->residual_warn);
  return FLAPFE_OK;
}


int flapfe_integrator_create_reduced(const flapfe_model *mo, const flapfe_kinematics *kin,
                                     const flapfe_aero *aero,
                                     const flapfe_integrator_options *opts,
                                     const flapfe_reduced_options *ropts,
                                     flapfe_integrator **out) {
  static const char fn[] = "flapfe_integrator_create_reduced";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  flapfe_reduced_options ro;
  int st = check_reduced_options(ropts, &ro, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(mo, "model");
  if (mo->opts.geometry != FLAPFE_GEOMETRY_LINEAR)
    return flapfe__fail(FLAPFE_EINVAL, "%s: the reduced-order integrator is linear in the "
                        "deformation (a modal basis of the plate at rest); a von Karman model "
                        "needs the full-order integrator", fn);
  flapfe_integrator *it = NULL;
  if ((st = flapfe__integ_create_equations(mo, kin, aero, opts, fn, &it))) return st;
  if (flapfe__loads_state_count(it) > 0) {
    flapfe_integrator_free(it);
    return flapfe__fail(FLAPFE_EUNSUPPORTED, "%s: the aerodynamic model carries Wagner lag "
                        "states, which the reduced-order integrator does not project; use the "
                        "full-order integrator (flapfe_integrator_create) or wagner = 0", fn);
  }
  flapfe_reduced *R = flapfe__calloc(1, sizeof *R);
  if (!R) {
    flapfe_integrator_free(it);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  R->o = ro;
  const size_t n = it->n;
  /* scratch the basis and the projections need first */
  int bad = !(R->ff = flapfe__calloc(n, sizeof(double))) || flapfe__band_alloc(&R->Kf, n, mo->kd);
  if (!bad && !(st = flapfe__reduced_basis(it, R))) {
    const size_t r = R->r, m = R->m;
    double **rv[] = {&R->xs, &R->vs, &R->as, &R->abar, &R->vbar};
    double **mv[] = {&R->tmp, &R->tmp2, &R->fr, &R->rlin, &R->fnl, &R->fnew, &R->fprev,
                     &R->fk, &R->rprev, &R->fprev2};
    double **nv[] = {&R->qf, &R->vf, &R->af, &R->e, &R->y};
    for (size_t k = 0; k < sizeof rv / sizeof rv[0] && !bad; ++k)
      bad = !(*rv[k] = flapfe__calloc(r, sizeof(double)));
    for (size_t k = 0; k < sizeof mv / sizeof mv[0] && !bad; ++k)
      bad = !(*mv[k] = flapfe__calloc(m, sizeof(double)));
    for (size_t k = 0; k < sizeof nv / sizeof nv[0] && !bad; ++k)
      bad = !(*nv[k] = flapfe__calloc(n, sizeof(double)));
    if (!bad)
      bad = !(R->A = flapfe__calloc(r, r * sizeof(double))) ||
            !(R->Gc = flapfe__calloc(m, r * sizeof(double))) ||
            !(R->Kv = flapfe__calloc(m, r * sizeof(double))) ||
            !(R->Gr = flapfe__calloc(r, r * sizeof(double))) ||
            !(R->A0 = flapfe__calloc(r, r * sizeof(double))) ||
            !(R->Kr = flapfe__calloc(r, r * sizeof(double))) ||
            !(R->ipiv = flapfe__calloc(r, sizeof(lapack_int)));
    if (!bad) bad = flapfe__state_alloc(&it->cur, r) || flapfe__state_alloc(&it->trial, r);
    if (!bad) bad = flapfe__range_bound_create(mo, R->W, n, r, &it->rb) != 0;
    if (!bad) bad = make_projections(it, R) != 0;
    if (!bad) st = project_terms(it, R);
  }
  if (!st && bad) st = flapfe__fail(FLAPFE_ENOMEM, "%s: cannot allocate the reduced model", fn);
  if (!st) {
    it->ops = &reduced_ops, it->impl = R;
    st = set_state(it, 0.0, NULL, NULL);
  } else {
    reduced_free(R);
  }
  if (st) {
    flapfe_integrator_free(it);
    return st;
  }
  *out = it;
  return FLAPFE_OK;
}

int flapfe_integrator_is_reduced(const flapfe_integrator *it) {
  return it && rom_of(it) ? 1 : 0;
}

int flapfe_integrator_reduced_report(const flapfe_integrator *it, flapfe_reduced_report *rep) {
  static const char fn[] = "flapfe_integrator_reduced_report";
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(rep, "report");
  const flapfe_reduced *R = rom_of(it);
  if (!R) return flapfe__fail(FLAPFE_ESTATE, "%s: not a reduced-order integrator", fn);
  rep->size = R->r, rep->modes = R->nmodes, rep->corrections = R->ncorr;
  rep->max_hz = R->max_hz, rep->samples = R->samples, rep->last_eta = R->last_eta;
  rep->max_eta = R->max_eta, rep->max_eta_time = R->max_eta_time, rep->warning = R->warning;
  if (R->xmax > 0.0 && R->max_dte / R->xmax > R->o.step_warn) rep->warning = 1;
  return FLAPFE_OK;
}

int flapfe_integrator_reduced_step_error(const flapfe_integrator *it, double *last, double *max,
                                         double *max_time) {
  static const char fn[] = "flapfe_integrator_reduced_step_error";
  FLAPFE_CHECK_NULL(it, "integrator");
  const flapfe_reduced *R = rom_of(it);
  if (!R) return flapfe__fail(FLAPFE_ESTATE, "%s: not a reduced-order integrator", fn);
  const double x = R->xmax > 0.0 ? R->xmax : 1.0;
  if (last) *last = R->last_dte / x;
  if (max) *max = R->max_dte / x;
  if (max_time) *max_time = R->max_dte_time;
  return FLAPFE_OK;
}
