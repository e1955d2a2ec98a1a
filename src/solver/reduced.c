/*
 * The reduced-order integrator (doc/theory.md, section 11): the integrated
 * equations of newmark.c, Galerkin-projected on the basis V of
 * reduced_basis.c, q = V x:
 *   V^T (M + Ma) V x'' + V^T (C + G + Ca) V x' + V^T (K + P + K_rot + Ka) V x
 *     = V^T F(t, V x, V x'),
 * stepped by the same Newmark / generalized-alpha scheme with the reduced
 * matrix factorised directly (r x r LU) and the state-dependent loads
 * iterated to a fixed point. Every time-varying matrix is a combination of
 * fifteen projected bases with the weights of flapfe_model_combine
 * (flapfe_rotating_weights); the loads of the built-in terms are projected
 * vectors with the coefficients of the full-order terms, and the blade-
 * element model is evaluated on projected strip reads (src/aero/reduced.c).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "reduced_impl.h"

void flapfe_reduced_options_init(flapfe_reduced_options *o, size_t size) {
  const flapfe_reduced_options d = FLAPFE_REDUCED_OPTIONS_INIT;
  flapfe_options_init(o, size, &d, sizeof d);
}

void flapfe_reduced_free(flapfe_reduced *R) {
  if (!R) return;
  double **arr[] = {&R->W, &R->M, &R->Ma, &R->C, &R->Ca, &R->K, &R->Ka, &R->Mt, &R->Ct,
                    &R->Kt, &R->Rp, &R->x, &R->xd, &R->xa, &R->xs, &R->vs, &R->as, &R->A,
                    &R->Gc, &R->Kv, &R->rlin, &R->fnl, &R->fnew, &R->fprev, &R->fprev2, &R->fk, &R->rprev, &R->xn, &R->abar, &R->vbar,
                    &R->tmp, &R->fr, &R->qf, &R->vf, &R->af, &R->ff};
  for (size_t k = 0; k < sizeof arr / sizeof arr[0]; ++k) free(*arr[k]);
  for (int k = 0; k < FLAPFE_NRB; ++k) free(R->B[k]);
  for (int k = 0; k < FLAPFE_NLOAD; ++k) free(R->L[k]);
  free(R->ipiv);
  flapfe_aero_reduced_free(R->ra);
  free(R);
}

void flapfe_reduced_project(const flapfe_reduced *R, size_t n, const double *f, double *y) {
  for (size_t j = 0; j < R->m; ++j) {
    const double *w = R->W + j * n;
    double s = 0.0;
    for (size_t i = 0; i < n; ++i) s += w[i] * f[i];
    y[j] = s;
  }
}

void flapfe_reduced_expand(const flapfe_reduced *R, size_t n, const double *x, double *f) {
  memset(f, 0, n * sizeof *f);
  for (size_t j = 0; j < R->r; ++j) {
    const double *w = R->W + j * n, c = x[j];
    if (c != 0.0)
      for (size_t i = 0; i < n; ++i) f[i] += c * w[i];
  }
}

void flapfe_reduced_sync(flapfe_integrator *it) {
  flapfe_reduced *R = it->rom;
  if (!R || !R->stale) return;
  flapfe_reduced_expand(R, it->n, R->x, it->q);
  flapfe_reduced_expand(R, it->n, R->xd, it->v);
  flapfe_reduced_expand(R, it->n, R->xa, it->a);
  R->stale = 0;
}

/* ---- projections made once ---- */

typedef void (*op_fn)(const flapfe_integrator *it, const double *vals, const double *x, double *y);

static void op_mass(const flapfe_integrator *it, const double *vals, const double *x, double *y) {
  (void)vals;
  flapfe_csr_matvec(&it->mo->Ms, x, y);
}
static void op_pattern(const flapfe_integrator *it, const double *vals, const double *x,
                       double *y) {
  flapfe_csr_gemv(&it->mo->pat, vals, 1.0, x, 0.0, y);
}
static void op_stiffness(const flapfe_integrator *it, const double *vals, const double *x,
                         double *y) {
  (void)vals;
  flapfe_model_stiffness_mv(it->mo, x, y);
}
static void op_rayleigh(const flapfe_integrator *it, const double *vals, const double *x,
                        double *y) {
  (void)vals;
  const flapfe_model *mo = it->mo;
  flapfe_model_k_mv(mo, x, it->w4); /* the free K: the penalty is no material */
  flapfe_csr_gemv(&mo->Ms, mo->Ms.val, it->o.rayleigh_mass, x, 0.0, y);
  for (size_t i = 0; i < it->n; ++i) y[i] += it->o.rayleigh_stiff * it->w4[i];
}

/* *out (m x r) = W^T op(V). */
static int project_op(const flapfe_integrator *it, flapfe_reduced *R, op_fn op,
                      const double *vals, double **out) {
  const size_t n = it->n;
  if (!(*out = flapfe_calloc(R->m, R->r * sizeof(double)))) return -1;
  for (size_t j = 0; j < R->r; ++j) {
    op(it, vals, R->W + j * n, R->ff);
    flapfe_reduced_project(R, n, R->ff, *out + j * R->m);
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
    bad = !(R->Mt = flapfe_calloc(m, r * sizeof(double))) ||
          !(R->Ct = flapfe_calloc(m, r * sizeof(double))) ||
          !(R->Kt = flapfe_calloc(m, r * sizeof(double))) ||
          !(R->Rp = flapfe_calloc(6, r * sizeof(double)));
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
  double *t = flapfe_calloc(nnz, sizeof(double));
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
  free(t);
  for (int k = 0; k < FLAPFE_NLOAD && !bad; ++k) {
    if (!(R->L[k] = flapfe_calloc(m, sizeof(double)))) bad = 1;
    else flapfe_reduced_project(R, n, mo->rot.load[k], R->L[k]);
  }
  return bad ? -1 : 0;
}

/* ---- reduced operators of a state ---- */

/* y[0 .. r-1] (+)= P[0 .. r-1, :] x for P m x r (P NULL: nothing). */
static void mv_top(const flapfe_reduced *R, const double *P, const double *x, double *y,
                   int add) {
  const size_t r = R->r, m = R->m;
  if (!add) memset(y, 0, r * sizeof *y);
  if (!P) return;
  for (size_t j = 0; j < r; ++j) {
    const double c = x[j];
    const double *col = P + j * m;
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

/* Rows [i0, i1) of G and K_G + K_ww + K_wd for the state s, into Gc, Kv. */
static void combine(const flapfe_integrator *it, flapfe_reduced *R, const flapfe_rigid_state *s,
                    size_t i0, size_t i1) {
  const size_t r = R->r, m = R->m;
  for (size_t j = 0; j < r; ++j)
    for (size_t i = i0; i < i1; ++i) R->Gc[i + j * m] = R->Kv[i + j * m] = 0.0;
  if (!it->kin) return;
  double wG[FLAPFE_NRB], wK[FLAPFE_NRB];
  flapfe_rotating_weights(s, it->o.gyroscopic, wG, wK);
  for (int k = 0; k < FLAPFE_NRB; ++k) {
    const double *b = R->B[k], g = wG[k], c = wK[k];
    for (size_t j = 0; j < r; ++j) {
      const double *bc = b + j * m;
      double *gc = R->Gc + j * m, *kc = R->Kv + j * m;
      if (g != 0.0)
        for (size_t i = i0; i < i1; ++i) gc[i] += g * bc[i];
      if (c != 0.0)
        for (size_t i = i0; i < i1; ++i) kc[i] += c * bc[i];
    }
  }
}

/* fr[0 .. m-1] = the projected loads of the terms at (t, s, x, xd): which = 0
 * state-independent, 1 state-dependent, -1 all; part < 0 all parts. */
static int reduced_loads(const flapfe_integrator *it, flapfe_reduced *R, double t,
                         const flapfe_rigid_state *s, const double *x, const double *xd,
                         int which, int part, double *fr) {
  const size_t n = it->n, m = R->m;
  memset(fr, 0, m * sizeof *fr);
  int expanded = 0;
  for (size_t k = 0; k < it->nterms; ++k) {
    const flapfe_load_term *tm = &it->terms[k];
    if (part >= 0 && tm->part != part) continue;
    if (tm->part == FLAPFE_PART_AERO && R->ra) continue; /* below */
    if (which >= 0 && tm->nonlinear != which) continue;
    if (tm->part == FLAPFE_PART_INERTIAL) {
      double c[FLAPFE_NLOAD];
      flapfe_inertial_coefficients(s, c);
      for (int q = 0; q < FLAPFE_NLOAD; ++q)
        for (size_t i = 0; i < m; ++i) fr[i] += c[q] * R->L[q][i];
      continue;
    }
    /* any other term: on the expanded state, projected */
    if (!expanded) {
      flapfe_reduced_expand(R, n, x, R->qf);
      flapfe_reduced_expand(R, n, xd, R->vf);
      expanded = 1;
    }
    memset(R->ff, 0, n * sizeof(double));
    const flapfe_load_ctx c = {t, it->kin ? s : NULL, R->qf, R->vf};
    const int st = tm->eval(tm->self, &c, R->ff);
    if (st) return st;
    flapfe_reduced_project(R, n, R->ff, R->tmp);
    for (size_t i = 0; i < m; ++i) fr[i] += R->tmp[i];
  }
  if (R->ra && (part < 0 || part == FLAPFE_PART_AERO)) {
    const flapfe_rigid_state *sa = it->kin ? s : NULL;
    if (which != 1) flapfe_aero_reduced_linear(R->ra, sa, fr);
    if (which != 0) {
      const int st = flapfe_aero_reduced_nonlinear(R->ra, sa, x, xd, fr);
      if (st) return st;
    }
  }
  return flapfe_all_finite(fr, m)
             ? FLAPFE_OK
             : flapfe_fail(FLAPFE_ENONFINITE, "reduced integrator: a load is not finite at t = %g", t);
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
      return flapfe_fail(FLAPFE_ELAPACK, "reduced integrator: the reduced matrix is singular "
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

static int motion_at(const flapfe_integrator *it, double t, flapfe_rigid_state *s) {
  if (!it->kin) {
    *s = it->state;
    return FLAPFE_OK;
  }
  const int st = flapfe_kinematics_eval(it->kin, t, s);
  if (st) return st;
  if (!flapfe_all_finite(s->omega, 3) || !flapfe_all_finite(s->omega_dot, 3) ||
      !flapfe_all_finite(s->a0, 3))
    return flapfe_fail(FLAPFE_ENONFINITE, "reduced integrator: the motion is not finite at "
                       "t = %g", t);
  return FLAPFE_OK;
}

int flapfe_reduced_set_state(flapfe_integrator *it, double t, const double *q, const double *v) {
  flapfe_reduced *R = it->rom;
  const size_t n = it->n, r = R->r, m = R->m;
  flapfe_rigid_state s;
  int st = motion_at(it, t, &s);
  if (st) return st;
  double *x = R->xn, *xd = R->abar, *a = R->vbar; /* scratch until committed */
  /* x = V^T (M + Ma) q: the mass-orthogonal projection (V is mass-orthonormal) */
  for (int k = 0; k < 2; ++k) {
    const double *src = k ? v : q;
    double *dst = k ? xd : x;
    if (!src) {
      memset(dst, 0, r * sizeof *dst);
      continue;
    }
    flapfe_integ_mass_mv(it, src, R->ff, 1);
    flapfe_reduced_project(R, n, R->ff, R->fr);
    memcpy(dst, R->fr, r * sizeof *dst);
  }
  combine(it, R, &s, 0, r);
  if ((st = reduced_loads(it, R, t, &s, x, xd, -1, -1, R->fr))) return st;
  memcpy(a, R->fr, r * sizeof *a);
  for (size_t j = 0; j < r; ++j)
    for (size_t i = 0; i < r; ++i)
      a[i] -= (R->Ct[i + j * m] + R->Gc[i + j * m]) * xd[j] + (R->Kt[i + j * m] + R->Kv[i + j * m]) * x[j];
  for (size_t j = 0; j < r; ++j)
    for (size_t i = 0; i < r; ++i) R->A[i + j * r] = R->Mt[i + j * m];
  if ((st = lu_factor(R))) return st;
  lu_solve(R, a);
  if (!flapfe_all_finite(a, r))
    return flapfe_fail(FLAPFE_ENONFINITE, "flapfe_integrator_set_state: the acceleration is "
                       "not finite");
  memcpy(R->x, x, r * sizeof *x), memcpy(R->xd, xd, r * sizeof *x), memcpy(R->xa, a, r * sizeof *x);
  it->t = t, it->state = s;
  R->stale = 1, R->nfnl = 0, R->have_balance = 0;
  return FLAPFE_OK;
}

/* ---- the error control ---- */

static int sample_residual(flapfe_integrator *it, double *eta_out) {
  flapfe_reduced *R = it->rom;
  flapfe_model *mo = it->mo;
  const size_t n = it->n;
  const double *xs = R->have_balance ? R->xs : R->x, *vs = R->have_balance ? R->vs : R->xd,
               *as = R->have_balance ? R->as : R->xa;
  const double ts = R->have_balance ? R->ts : it->t;
  const flapfe_rigid_state *ss = R->have_balance ? &R->ss : &it->state;
  int st = FLAPFE_OK;
  if (it->kin && (st = flapfe_model_combine(mo, ss, 0, "flapfe_integrator_reduced_residual")))
    return st;
  flapfe_reduced_expand(R, n, xs, R->qf);
  flapfe_reduced_expand(R, n, vs, R->vf);
  flapfe_reduced_expand(R, n, as, R->af);
  const flapfe_load_ctx c = {ts, it->kin ? ss : NULL, R->qf, R->vf};
  if ((st = flapfe_loads_eval(it, &c, -1, R->ff))) return st;
  double *res = R->ff, *e = it->w3, *y = it->w2;
  flapfe_integ_mass_mv(it, R->af, y, 1);
  for (size_t i = 0; i < n; ++i) res[i] -= y[i];
  flapfe_integ_damping_mv(it, R->vf, y, 1);
  for (size_t i = 0; i < n; ++i) res[i] -= y[i];
  flapfe_integ_stiffness_mv(it, R->qf, y, 1);
  for (size_t i = 0; i < n; ++i) res[i] -= y[i];
  memcpy(e, res, n * sizeof *e);
  LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, (lapack_int)it->A0.kd, 1, it->A0.ab,
                      (lapack_int)it->A0.ld, e, (lapack_int)n);
  double en = 0.0, qn = 0.0;
  for (size_t i = 0; i < n; ++i) en += res[i] * e[i];
  flapfe_model_stiffness_mv(mo, R->qf, y);
  for (size_t i = 0; i < n; ++i) qn += R->qf[i] * y[i];
  en = sqrt(fmax(en, 0.0)), qn = sqrt(fmax(qn, 0.0));
  if (!isfinite(en) || !isfinite(qn))
    return flapfe_fail(FLAPFE_ENONFINITE, "reduced integrator: the residual is not finite at "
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
  if (!it->rom) return flapfe_fail(FLAPFE_ESTATE, "%s: not a reduced-order integrator", fn);
  if (res && len < it->n)
    return flapfe_fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, it->n);
  const int st = sample_residual(it, eta);
  if (!st && res) memcpy(res, it->rom->ff, it->n * sizeof(double));
  return st;
}

int flapfe_integrator_reduced_basis(const flapfe_integrator *it, size_t j, double *v,
                                    size_t len) {
  static const char fn[] = "flapfe_integrator_reduced_basis";
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(v, "v");
  if (!it->rom) return flapfe_fail(FLAPFE_ESTATE, "%s: not a reduced-order integrator", fn);
  if (j >= it->rom->r)
    return flapfe_fail(FLAPFE_ERANGE, "%s: shape %zu of %zu", fn, j, it->rom->r);
  if (len < it->n) return flapfe_fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, it->n);
  memcpy(v, it->rom->W + j * it->n, it->n * sizeof(double));
  return FLAPFE_OK;
}

/* ---- the step ---- */

int flapfe_reduced_step(flapfe_integrator *it, double dt) {
  static const char fn[] = "flapfe_integrator_step";
  flapfe_reduced *R = it->rom;
  const size_t r = R->r, m = R->m;
  const double am = it->am, af = it->af, be = it->bet, ga = it->gam;
  const double c0 = 1.0 / (be * dt * dt), c1 = ga / (be * dt);
  const double cm = (1.0 - am) * c0, cf = 1.0 - af;
  const double tstar = it->t + (1.0 - af) * dt;
  flapfe_rigid_state s, s1;
  int st = motion_at(it, tstar, &s);
  if (st) return st;
  s1 = s;
  if (af != 0.0 && (st = motion_at(it, it->t + dt, &s1))) return st;
  combine(it, R, &s, 0, r);
  double *abar = R->abar, *vbar = R->vbar, *tmp = R->tmp, *x = R->xn;
  for (size_t i = 0; i < r; ++i) {
    abar[i] = -c0 * (R->x[i] + dt * R->xd[i]) - (0.5 / be - 1.0) * R->xa[i];
    vbar[i] = R->xd[i] + dt * (1.0 - ga) * R->xa[i] + ga * dt * abar[i];
  }
  /* rlin = F_lin(t*) - Mt[(1-am) abar + am a] - (Ct + G)[(1-af) vbar + af v] - af (Kt + Kv) q */
  if ((st = reduced_loads(it, R, tstar, &s, R->x, R->xd, 0, -1, R->fr))) return st;
  memcpy(R->rlin, R->fr, r * sizeof(double));
  for (size_t i = 0; i < r; ++i) tmp[i] = (1.0 - am) * abar[i] + am * R->xa[i];
  mv_top(R, R->Mt, tmp, R->fnew, 0);
  for (size_t i = 0; i < r; ++i) R->rlin[i] -= R->fnew[i];
  for (size_t i = 0; i < r; ++i) tmp[i] = (1.0 - af) * vbar[i] + af * R->xd[i];
  mv_top(R, R->Ct, tmp, R->fnew, 0);
  mv_top(R, R->Gc, tmp, R->fnew, 1);
  for (size_t i = 0; i < r; ++i) R->rlin[i] -= R->fnew[i];
  if (af != 0.0) {
    mv_top(R, R->Kt, R->x, R->fnew, 0);
    mv_top(R, R->Kv, R->x, R->fnew, 1);
    for (size_t i = 0; i < r; ++i) R->rlin[i] -= af * R->fnew[i];
  }
  /* A = cm Mt + cf [Kt + Kv + c1 (Ct + G)] */
  for (size_t j = 0; j < r; ++j)
    for (size_t i = 0; i < r; ++i) {
      const size_t p = i + j * m;
      R->A[i + j * r] = cm * R->Mt[p] + cf * (R->Kt[p] + R->Kv[p] + c1 * (R->Ct[p] + R->Gc[p]));
    }
  if ((st = lu_factor(R))) return st;
  /* the state-dependent loads to a fixed point, each pass one r x r solve:
   * started from the last two steps' loads extrapolated in time, relaxed
   * with Aitken's factor (Irons & Tuck 1969) */
  const int nl = it->nonlinear;
  double *f = R->fk, *g = R->fr, *rp = R->rprev;
  if (!nl) {
    memset(f, 0, r * sizeof(double));
  } else if (R->nfnl >= 3) {
    for (size_t i = 0; i < r; ++i) f[i] = 3.0 * (R->fnl[i] - R->fprev[i]) + R->fprev2[i];
  } else if (R->nfnl == 2) {
    for (size_t i = 0; i < r; ++i) f[i] = 2.0 * R->fnl[i] - R->fprev[i];
  } else if (R->nfnl == 1) {
    memcpy(f, R->fnl, r * sizeof(double));
  } else if ((st = reduced_loads(it, R, tstar, &s, R->x, R->xd, 1, -1, f))) {
    return st;
  }
  R->have_balance = 0; /* xs, vs are scratch below */
  it->last_iter = 0, it->last_load_iter = 0;
  int converged = 0, have_rp = 0;
  double omega = 1.0;
  for (size_t k = 0; k < it->o.max_load_iter && !converged; ++k) {
    for (size_t i = 0; i < r; ++i) x[i] = R->rlin[i] + f[i];
    lu_solve(R, x);
    ++it->last_iter;
    if (!nl) {
      converged = 1;
      break;
    }
    double *qs = R->xs, *vs = R->vs;
    for (size_t i = 0; i < r; ++i) {
      qs[i] = (1.0 - af) * x[i] + af * R->x[i];
      vs[i] = (1.0 - af) * (c1 * x[i] + vbar[i]) + af * R->xd[i];
    }
    ++it->last_load_iter;
    if ((st = reduced_loads(it, R, tstar, &s, qs, vs, 1, -1, g))) return st;
    double change = 0.0, size = 0.0, num = 0.0, den = 0.0;
    for (size_t i = 0; i < r; ++i) {
      const double d = g[i] - f[i];
      change += d * d, size += g[i] * g[i];
      if (have_rp) num += rp[i] * (d - rp[i]), den += (d - rp[i]) * (d - rp[i]);
    }
    converged = sqrt(change) <= R->o.load_tol * sqrt(size) || change == 0.0;
    if (converged) break;
    if (have_rp && den > 0.0) {
      omega = -omega * num / den;
      if (!(omega > 0.0 && omega < 4.0)) omega = 1.0; /* keep the plain pass */
    }
    for (size_t i = 0; i < r; ++i) {
      rp[i] = g[i] - f[i];
      f[i] += omega * rp[i];
    }
    have_rp = 1;
  }
  if (!converged)
    return flapfe_fail(FLAPFE_ENOCONV, "%s: the state-dependent loads did not converge in %zu "
                       "passes at t = %g (reduce dt or raise max_load_iter)", fn,
                       it->o.max_load_iter, it->t + dt);
  if (!flapfe_all_finite(x, r))
    return flapfe_fail(FLAPFE_ENONFINITE, "%s: the solution is not finite at t = %g", fn,
                       it->t + dt);
  /* the balance point (for the error control), sampled before anything is
   * committed so that a failing sample leaves the last good state */
  for (size_t i = 0; i < r; ++i) {
    const double a1 = c0 * x[i] + abar[i], v1 = c1 * x[i] + vbar[i];
    R->xs[i] = (1.0 - af) * x[i] + af * R->x[i];
    R->vs[i] = (1.0 - af) * v1 + af * R->xd[i];
    R->as[i] = (1.0 - am) * a1 + am * R->xa[i];
  }
  R->ts = tstar, R->ss = s, R->have_balance = 1;
  if (R->o.residual_every && (R->steps + 1) % R->o.residual_every == 0 &&
      (st = sample_residual(it, NULL))) {
    R->have_balance = 0;
    return st;
  }
  ++R->steps;
  if (nl) {
    memcpy(R->fprev2, R->fprev, r * sizeof(double));
    memcpy(R->fprev, R->fnl, r * sizeof(double));
    memcpy(R->fnl, g, r * sizeof(double));
    R->nfnl = R->nfnl < 3 ? R->nfnl + 1 : 3;
  }
  for (size_t i = 0; i < r; ++i) {
    const double a1 = c0 * x[i] + abar[i], v1 = c1 * x[i] + vbar[i];
    R->x[i] = x[i], R->xd[i] = v1, R->xa[i] = a1;
  }
  it->t += dt;
  it->state = s1;
  R->stale = 1;
  return FLAPFE_OK;
}

/* ---- root loads ---- */

int flapfe_reduced_root_loads(const flapfe_integrator *cit, const double r0[3],
                              flapfe_root_loads *L) {
  flapfe_integrator *it = (flapfe_integrator *)cit; /* scratch only */
  flapfe_reduced *R = it->rom;
  const size_t r = R->r;
  flapfe_root_loads out;
  memset(&out, 0, sizeof out);
  combine(it, R, &it->state, r, R->m);
  mv_bottom(R, R->M, -1.0, R->xa, out.elastic);
  mv_bottom(R, R->C, -1.0, R->xd, out.elastic);
  mv_bottom(R, R->Gc, -1.0, R->xd, out.elastic);
  mv_bottom(R, R->Kv, -1.0, R->x, out.elastic);
  for (size_t j = 0; j < r; ++j)
    for (int k = 0; k < 6; ++k) out.total[k] += R->Rp[(size_t)k + 6 * j] * R->x[j];
  const int parts[3] = {FLAPFE_PART_INERTIAL, FLAPFE_PART_AERO, FLAPFE_PART_EXTERNAL};
  double *dst[3] = {out.inertial, out.aero, out.external};
  for (int p = 0; p < 3; ++p) {
    const int st = reduced_loads(it, R, it->t, &it->state, R->x, R->xd, -1, parts[p], R->fr);
    if (st) return st;
    for (int k = 0; k < 6; ++k) dst[p][k] = R->fr[r + (size_t)k];
  }
  mv_bottom(R, R->Ma, -1.0, R->xa, out.aero);
  mv_bottom(R, R->Ca, -1.0, R->xd, out.aero);
  mv_bottom(R, R->Ka, -1.0, R->x, out.aero);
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

/* ---- creation ---- */

static int check_reduced_options(const flapfe_reduced_options *in, flapfe_reduced_options *o,
                                 const char *fn) {
  const flapfe_reduced_options d = FLAPFE_REDUCED_OPTIONS_INIT;
  *o = d;
  int st0 = flapfe_options_take(o, sizeof *o, in, 2 * sizeof(size_t), fn, "ropts");
  if (st0) return st0;
  if (o->modes < 1) return flapfe_fail(FLAPFE_EINVAL, "%s: modes = 0: need at least one", fn);
  if (o->corrections & ~(unsigned)(FLAPFE_CORRECT_INERTIAL | FLAPFE_CORRECT_AERO))
    return flapfe_fail(FLAPFE_EINVAL, "%s: unknown correction flags 0x%x", fn, o->corrections);
  if (!(o->correction_tol >= 0.0 && o->correction_tol < 1.0))
    return flapfe_fail(FLAPFE_EINVAL, "%s: correction_tol = %g outside [0, 1)", fn,
                       o->correction_tol);
  if (!(o->load_tol > 0.0 && o->load_tol < 1.0))
    return flapfe_fail(FLAPFE_EINVAL, "%s: need 0 < load_tol < 1 (got %g)", fn, o->load_tol);
  if (!(o->residual_warn > 0.0) || !isfinite(o->residual_warn))
    return flapfe_fail(FLAPFE_EINVAL, "%s: residual_warn = %g must be finite and > 0", fn,
                       o->residual_warn);
  return FLAPFE_OK;
}

int flapfe_integrator_create_reduced(flapfe_model *mo, const flapfe_kinematics *kin,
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
  flapfe_integrator *it = NULL;
  if ((st = flapfe_integrator_create(mo, kin, aero, opts, &it))) return st;
  flapfe_reduced *R = flapfe_calloc(1, sizeof *R);
  if (!R) {
    flapfe_integrator_free(it);
    return flapfe_fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  R->o = ro;
  const size_t n = it->n;
  /* scratch the basis and the projections need first */
  int bad = !(R->ff = flapfe_calloc(n, sizeof(double)));
  if (!bad && !(st = flapfe_reduced_basis(it, R))) {
    const size_t r = R->r, m = R->m;
    double **rv[] = {&R->x, &R->xd, &R->xa, &R->xs, &R->vs, &R->as, &R->xn, &R->abar,
                     &R->vbar};
    double **mv[] = {&R->tmp, &R->fr, &R->rlin, &R->fnl, &R->fnew, &R->fprev, &R->fk,
                     &R->rprev, &R->fprev2};
    double **nv[] = {&R->qf, &R->vf, &R->af};
    for (size_t k = 0; k < sizeof rv / sizeof rv[0] && !bad; ++k)
      bad = !(*rv[k] = flapfe_calloc(r, sizeof(double)));
    for (size_t k = 0; k < sizeof mv / sizeof mv[0] && !bad; ++k)
      bad = !(*mv[k] = flapfe_calloc(m, sizeof(double)));
    for (size_t k = 0; k < sizeof nv / sizeof nv[0] && !bad; ++k)
      bad = !(*nv[k] = flapfe_calloc(n, sizeof(double)));
    if (!bad)
      bad = !(R->A = flapfe_calloc(r, r * sizeof(double))) ||
            !(R->Gc = flapfe_calloc(m, r * sizeof(double))) ||
            !(R->Kv = flapfe_calloc(m, r * sizeof(double))) ||
            !(R->ipiv = flapfe_calloc(r, sizeof(lapack_int)));
    if (!bad) bad = make_projections(it, R) != 0;
    if (!bad && aero && flapfe_aero_reduced_supported(aero))
      st = flapfe_aero_reduce(aero, R->W, r, m, &R->ra);
  }
  if (!st && bad) st = flapfe_fail(FLAPFE_ENOMEM, "%s: cannot allocate the reduced model", fn);
  if (!st) {
    it->rom = R;
    st = flapfe_reduced_set_state(it, 0.0, NULL, NULL);
  } else {
    flapfe_reduced_free(R);
  }
  if (st) {
    flapfe_integrator_free(it);
    return st;
  }
  *out = it;
  return FLAPFE_OK;
}

int flapfe_integrator_is_reduced(const flapfe_integrator *it) { return it && it->rom ? 1 : 0; }

int flapfe_integrator_reduced_report(const flapfe_integrator *it, flapfe_reduced_report *rep) {
  static const char fn[] = "flapfe_integrator_reduced_report";
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(rep, "report");
  if (!it->rom) return flapfe_fail(FLAPFE_ESTATE, "%s: not a reduced-order integrator", fn);
  const flapfe_reduced *R = it->rom;
  rep->size = R->r, rep->modes = R->nmodes, rep->corrections = R->ncorr;
  rep->max_hz = R->max_hz, rep->samples = R->samples, rep->last_eta = R->last_eta;
  rep->max_eta = R->max_eta, rep->max_eta_time = R->max_eta_time, rep->warning = R->warning;
  return FLAPFE_OK;
}
