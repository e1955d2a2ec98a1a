/*
 * Newmark and generalized-alpha time integration of
 *   M q'' + (G + C) q' + (K + K_G + K_ww + K_wd) q = F_in,
 * host-driven, one step per call (DESIGN.md section 6).
 *
 * With q_{n+1} the unknown, a_{n+1} = c0 q_{n+1} + abar and
 * v_{n+1} = c1 q_{n+1} + vbar (c0 = 1/(beta dt^2), c1 = gamma/(beta dt)); the
 * balance at t* = t_n + (1 - af) dt of generalized-alpha (af = am = 0 gives
 * Newmark) is A q_{n+1} = r with
 *   A = (1-am) c0 M + (1-af) c1 C(t*) + (1-af) Ktot(t*),
 *   r = F(t*) - M [(1-am) abar + am a_n] - C [(1-af) vbar + af v_n] - af Ktot q_n.
 * The iterative solve splits A = A0 + dA with A0 the symmetric part fixed at
 * factorisation (M, K with penalty, Rayleigh and a snapshot S of K_G + K_ww)
 * and iterates dq = A0^-1 res, res <- -dA dq (so each iteration costs one
 * back-substitution and one sparse product with the rotating-frame terms).
 */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "flapfe/integrator.h"
#include "solver.h"

#define M_PI_LOCAL 3.14159265358979323846

struct flapfe_integrator {
  flapfe_model *mo;
  const flapfe_kinematics *kin;
  flapfe_integrator_options o;
  double am, af, gam, bet;
  size_t n;
  double t;
  double *q, *v, *a;           /* state at t */
  double *w1, *w2, *w3, *w4;   /* work vectors */
  double *rhs, *x, *res, *dq;
  double *S;                   /* K_G + K_ww snapshot inside A0 (pattern values) */
  double *D;                   /* dA of the current step (pattern values) */
  double *rig;                 /* 6 rigid-body modes (scratch for root loads) */
  flapfe_band A0;
  double A0_dt;
  int A0_valid;
  double *gb;                  /* general band for the direct solve */
  size_t gb_ld;
  lapack_int *ipiv;
  flapfe_rigid_state state;    /* kinematic state the model holds */
  size_t last_iter;
  int last_refactor;
};

void flapfe_integrator_options_init(flapfe_integrator_options *o) {
  if (!o) return;
  const flapfe_integrator_options d = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  *o = d;
}

int flapfe_rayleigh_from_ratios(double f1, double z1, double f2, double z2, double *a,
                                double *b) {
  static const char fn[] = "flapfe_rayleigh_from_ratios";
  FLAPFE_CHECK_NULL(a, "a");
  FLAPFE_CHECK_NULL(b, "b");
  if (!(f1 > 0) || !(f2 > 0) || f1 == f2 || !isfinite(f1) || !isfinite(f2) ||
      !isfinite(z1) || !isfinite(z2))
    return flapfe_fail(FLAPFE_EINVAL, "%s: need finite f1 != f2 > 0 (got %g, %g)", fn, f1, f2);
  /* zeta = a/(2 w) + b w/2, w = 2 pi f: two equations in a, b. */
  const double w1 = 2 * M_PI_LOCAL * f1, w2 = 2 * M_PI_LOCAL * f2;
  *b = 2.0 * (z2 * w2 - z1 * w1) / (w2 * w2 - w1 * w1);
  *a = 2.0 * z1 * w1 - *b * w1 * w1;
  return FLAPFE_OK;
}

void flapfe_integrator_free(flapfe_integrator *it) {
  if (!it) return;
  free(it->q), free(it->v), free(it->a);
  free(it->w1), free(it->w2), free(it->w3), free(it->w4);
  free(it->rhs), free(it->x), free(it->res), free(it->dq), free(it->S), free(it->D);
  free(it->rig);
  flapfe_band_free(&it->A0);
  free(it->gb);
  free(it->ipiv);
  free(it);
}

/* ---- operators ---------------------------------------------------------- */

static int rotating(const flapfe_integrator *it) { return it->kin != NULL; }

static void pattern_mv(const flapfe_model *mo, const double *val, const double *x, double *y,
                       int accumulate, double scale) {
  const flapfe_csr *p = &mo->pat;
  for (size_t i = 0; i < p->n; ++i) {
    double s = 0.0;
    for (size_t k = p->ptr[i]; k < p->ptr[i + 1]; ++k) s += val[k] * x[p->col[k]];
    y[i] = accumulate ? y[i] + scale * s : scale * s;
  }
}

/* y = K_free x (without the penalty). */
static void kfree_mv(const flapfe_integrator *it, const double *x, double *y) {
  const flapfe_model *mo = it->mo;
  flapfe_band_matvec(&mo->K, x, y);
  for (size_t i = 0; i < it->n; ++i)
    if (mo->dof_clamped[i]) y[i] -= mo->penalty * x[i];
}

/* y = C x = a M x + b K_free x + G x (G if gyroscopic and rotating). */
static void damp_mv(const flapfe_integrator *it, const double *x, double *y) {
  const flapfe_model *mo = it->mo;
  memset(y, 0, it->n * sizeof *y);
  if (it->o.rayleigh_mass != 0.0) {
    flapfe_csr_matvec(&mo->Ms, x, it->w4);
    for (size_t i = 0; i < it->n; ++i) y[i] += it->o.rayleigh_mass * it->w4[i];
  }
  if (it->o.rayleigh_stiff != 0.0) {
    kfree_mv(it, x, it->w4);
    for (size_t i = 0; i < it->n; ++i) y[i] += it->o.rayleigh_stiff * it->w4[i];
  }
  if (rotating(it) && it->o.gyroscopic) pattern_mv(mo, mo->rot.G, x, y, 1, 1.0);
}

/* y = (K_G + K_ww + K_wd) x */
static void rot_mv(const flapfe_integrator *it, const double *x, double *y, int accumulate,
                   double scale) {
  const flapfe_model *mo = it->mo;
  const flapfe_csr *p = &mo->pat;
  const double *g = mo->rot.Kg, *w = mo->rot.Kww, *d = mo->rot.Kwd;
  for (size_t i = 0; i < p->n; ++i) {
    double s = 0.0;
    for (size_t k = p->ptr[i]; k < p->ptr[i + 1]; ++k) s += (g[k] + w[k] + d[k]) * x[p->col[k]];
    y[i] = accumulate ? y[i] + scale * s : scale * s;
  }
}

/* y = Ktot x = K (with penalty) x + rotating terms */
static void ktot_mv(const flapfe_integrator *it, const double *x, double *y) {
  flapfe_band_matvec(&it->mo->K, x, y);
  if (rotating(it)) rot_mv(it, x, y, 1, 1.0);
}

/* Evaluates the motion at t and combines the model for it. */
static int set_kinematics(flapfe_integrator *it, double t) {
  if (!rotating(it)) return FLAPFE_OK;
  flapfe_rigid_state s;
  int st = flapfe_kinematics_eval(it->kin, t, &s);
  if (st) return st;
  if ((st = flapfe_model_combine(it->mo, &s, 0))) return st;
  it->state = s;
  return FLAPFE_OK;
}

static void force(const flapfe_integrator *it, double *f) {
  if (rotating(it))
    memcpy(f, it->mo->rot.F, it->n * sizeof *f);
  else
    memset(f, 0, it->n * sizeof *f);
}

/* a = M^-1 (F - C v - Ktot q) at the model's current state (A0 as scratch). */
static int consistent_acceleration(flapfe_integrator *it) {
  const flapfe_model *mo = it->mo;
  force(it, it->a);
  damp_mv(it, it->v, it->w1);
  ktot_mv(it, it->q, it->w2);
  for (size_t i = 0; i < it->n; ++i) it->a[i] -= it->w1[i] + it->w2[i];
  memcpy(it->A0.ab, mo->M.ab, mo->M.ld * mo->M.n * sizeof(double));
  it->A0_valid = 0;
  lapack_int info = LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)it->n,
                                        (lapack_int)it->A0.kd, it->A0.ab, (lapack_int)it->A0.ld);
  if (!info)
    info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)it->n, (lapack_int)it->A0.kd, 1,
                               it->A0.ab, (lapack_int)it->A0.ld, it->a, (lapack_int)it->n);
  if (info)
    return flapfe_fail(FLAPFE_ELAPACK, "integrator: mass factorisation failed (info %d)",
                       (int)info);
  return flapfe_all_finite(it->a, it->n)
             ? FLAPFE_OK
             : flapfe_fail(FLAPFE_ENONFINITE, "integrator: initial acceleration not finite");
}

int flapfe_integrator_create(flapfe_model *mo, const flapfe_kinematics *kin,
                             const flapfe_aero *aero, const flapfe_integrator_options *opts,
                             flapfe_integrator **out) {
  static const char fn[] = "flapfe_integrator_create";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(mo, "model");
  if (aero)
    return flapfe_fail(FLAPFE_EUNSUPPORTED, "%s: aerodynamic models are not available yet",
                       fn);
  if (!mo->assembled) return flapfe_fail(FLAPFE_ESTATE, "%s: the model is not assembled", fn);
  if (kin && mo->rot.method < 0)
    return flapfe_fail(FLAPFE_ESTATE,
                       "%s: a moving wing needs flapfe_model_setup_rotation first", fn);
  flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  if (opts) {
    if (opts->struct_size < 2 * sizeof(size_t) || opts->struct_size > sizeof o)
      return flapfe_fail(FLAPFE_EINVAL, "%s: opts->struct_size = %zu is not a known size", fn,
                         opts->struct_size);
    memcpy(&o, opts, opts->struct_size);
    o.struct_size = sizeof o;
  }
  if (o.scheme != FLAPFE_SCHEME_NEWMARK && o.scheme != FLAPFE_SCHEME_GENERALIZED_ALPHA)
    return flapfe_fail(FLAPFE_EINVAL, "%s: unknown scheme %d", fn, o.scheme);
  if (o.scheme == FLAPFE_SCHEME_NEWMARK &&
      (!(o.gamma >= 0.5) || !(o.beta >= 0.25 * (o.gamma + 0.5) * (o.gamma + 0.5) - 1e-12) ||
       !isfinite(o.gamma) || !isfinite(o.beta)))
    return flapfe_fail(FLAPFE_EINVAL,
                       "%s: gamma = %g, beta = %g is not unconditionally stable (need "
                       "gamma >= 1/2, beta >= (gamma + 1/2)^2 / 4)", fn, o.gamma, o.beta);
  if (o.scheme == FLAPFE_SCHEME_GENERALIZED_ALPHA && !(o.rho_inf >= 0.0 && o.rho_inf <= 1.0))
    return flapfe_fail(FLAPFE_EINVAL, "%s: rho_inf = %g outside [0, 1]", fn, o.rho_inf);
  if (!isfinite(o.rayleigh_mass) || !isfinite(o.rayleigh_stiff) || o.rayleigh_mass < 0 ||
      o.rayleigh_stiff < 0)
    return flapfe_fail(FLAPFE_EINVAL, "%s: Rayleigh coefficients must be finite and >= 0", fn);
  if (o.linear_solve != FLAPFE_SOLVE_ITERATIVE && o.linear_solve != FLAPFE_SOLVE_DIRECT)
    return flapfe_fail(FLAPFE_EINVAL, "%s: unknown linear_solve %d", fn, o.linear_solve);
  if (!(o.tol > 0.0 && o.tol < 1.0) || o.max_iter < 1)
    return flapfe_fail(FLAPFE_EINVAL, "%s: need 0 < tol < 1 and max_iter >= 1", fn);
  flapfe_integrator *it = flapfe_calloc(1, sizeof *it);
  if (!it) return flapfe_fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  it->mo = mo, it->kin = kin, it->o = o, it->n = mo->ndof;
  if (o.scheme == FLAPFE_SCHEME_GENERALIZED_ALPHA) {
    const double r = o.rho_inf;
    it->am = (2.0 * r - 1.0) / (r + 1.0), it->af = r / (r + 1.0);
    it->gam = 0.5 - it->am + it->af;
    it->bet = 0.25 * (1.0 - it->am + it->af) * (1.0 - it->am + it->af);
  } else {
    it->am = it->af = 0.0, it->gam = o.gamma, it->bet = o.beta;
  }
  const size_t n = it->n;
  double **vecs[] = {&it->q, &it->v, &it->a, &it->w1, &it->w2, &it->w3, &it->w4,
                     &it->rhs, &it->x, &it->res, &it->dq};
  int bad = 0;
  for (size_t k = 0; k < sizeof vecs / sizeof vecs[0] && !bad; ++k)
    bad = !(*vecs[k] = flapfe_calloc(n, sizeof(double)));
  if (!bad) bad = !(it->rig = flapfe_calloc(n, 6 * sizeof(double)));
  if (!bad && rotating(it))
    bad = !(it->S = flapfe_calloc(mo->pat.ptr[n], sizeof(double))) ||
          !(it->D = flapfe_calloc(mo->pat.ptr[n], sizeof(double)));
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
  int st = flapfe_integrator_set_state(it, 0.0, NULL, NULL);
  if (st) {
    flapfe_integrator_free(it);
    return st;
  }
  *out = it;
  return FLAPFE_OK;
}

int flapfe_integrator_set_state(flapfe_integrator *it, double t, const double *q,
                                const double *v) {
  FLAPFE_CHECK_NULL(it, "integrator");
  if (!isfinite(t))
    return flapfe_fail(FLAPFE_EINVAL, "flapfe_integrator_set_state: t = %g", t);
  if ((q && !flapfe_all_finite(q, it->n)) || (v && !flapfe_all_finite(v, it->n)))
    return flapfe_fail(FLAPFE_ENONFINITE, "flapfe_integrator_set_state: q or v not finite");
  int st = set_kinematics(it, t);
  if (st) return st;
  it->t = t;
  if (q) memcpy(it->q, q, it->n * sizeof(double));
  else memset(it->q, 0, it->n * sizeof(double));
  if (v) memcpy(it->v, v, it->n * sizeof(double));
  else memset(it->v, 0, it->n * sizeof(double));
  return consistent_acceleration(it);
}

/* A0 = cm M + cf (K + c1 (a M + b K_free)) + cf S, S = K_G + K_ww now. */
static int factor_reference(flapfe_integrator *it, double cm, double cf, double c1,
                            int with_sym) {
  const flapfe_model *mo = it->mo;
  const size_t n = it->n, ld = mo->K.ld;
  const double a = it->o.rayleigh_mass, b = it->o.rayleigh_stiff;
  for (size_t j = 0; j < n; ++j)
    for (size_t r = 0; r < ld && j + r < n; ++r) {
      const size_t i = j + r;
      double kf = mo->K.ab[r + j * ld];
      if (r == 0 && mo->dof_clamped[i]) kf -= mo->penalty;
      it->A0.ab[r + j * ld] = cm * mo->M.ab[r + j * ld] +
                              cf * (mo->K.ab[r + j * ld] + c1 * (a * mo->M.ab[r + j * ld] + b * kf));
    }
  if (rotating(it)) {
    const size_t nnz = mo->pat.ptr[n];
    for (size_t p = 0; p < nnz; ++p) it->S[p] = with_sym ? mo->rot.Kg[p] + mo->rot.Kww[p] : 0.0;
    if (with_sym)
      for (size_t p = 0; p < nnz; ++p) {
        const size_t i = mo->rot.row[p], j = mo->pat.col[p];
        if (i >= j) *flapfe_band_at(&it->A0, i, j) += cf * it->S[p];
      }
  }
  lapack_int info = LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n,
                                        (lapack_int)it->A0.kd, it->A0.ab, (lapack_int)it->A0.ld);
  if (info) {
    it->A0_valid = 0;
    return flapfe_fail(FLAPFE_ELAPACK,
                       "flapfe_integrator_step: effective matrix not positive definite "
                       "(dpbtrf info %d); reduce dt", (int)info);
  }
  it->A0_valid = 1;
  return FLAPFE_OK;
}

/* D = dA = cf [(K_G + K_ww + K_wd) - S] + cf c1 G, once per step, so that each
 * iteration is a single sparse product. */
static void delta_combine(flapfe_integrator *it, double cf, double c1) {
  if (!rotating(it)) return;
  const flapfe_model *mo = it->mo;
  const size_t nnz = mo->pat.ptr[it->n];
  const double *g = mo->rot.Kg, *w = mo->rot.Kww, *d = mo->rot.Kwd, *G = mo->rot.G;
  const double cg = it->o.gyroscopic ? c1 : 0.0;
  for (size_t k = 0; k < nnz; ++k) it->D[k] = cf * (g[k] + w[k] + d[k] - it->S[k] + cg * G[k]);
}

/* y = dA x */
static void delta_mv(const flapfe_integrator *it, const double *x, double *y) {
  if (!rotating(it)) {
    memset(y, 0, it->n * sizeof *y);
    return;
  }
  pattern_mv(it->mo, it->D, x, y, 0, 1.0);
}

static double norm2(const double *x, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += x[i] * x[i];
  return sqrt(s);
}

static int solve_iterative(flapfe_integrator *it, double cm, double cf, double c1, double dt) {
  const size_t n = it->n;
  const lapack_int N = (lapack_int)n, KD = (lapack_int)it->A0.kd, LD = (lapack_int)it->A0.ld;
  it->last_refactor = 0;
  if (!it->A0_valid || it->A0_dt != dt) {
    int st = factor_reference(it, cm, cf, c1, 1);
    if (st) return st;
    it->A0_dt = dt;
    it->last_refactor = 1;
  }
  const double rn = norm2(it->rhs, n);
  for (int attempt = 0; attempt < 2; ++attempt) {
    delta_combine(it, cf, c1); /* after any refactorisation: S may have changed */
    memset(it->x, 0, n * sizeof(double));
    memcpy(it->res, it->rhs, n * sizeof(double));
    double prev = INFINITY;
    for (size_t k = 0; k < it->o.max_iter; ++k) {
      memcpy(it->dq, it->res, n * sizeof(double));
      LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', N, KD, 1, it->A0.ab, LD, it->dq, N);
      for (size_t i = 0; i < n; ++i) it->x[i] += it->dq[i];
      /* res_{k+1} = res_k - A dq = -dA dq, since A0 dq = res_k */
      delta_mv(it, it->dq, it->res);
      for (size_t i = 0; i < n; ++i) it->res[i] = -it->res[i];
      const double r = norm2(it->res, n);
      it->last_iter = k + 1;
      if (!(r <= prev) && k > 2) break; /* diverging */
      prev = r;
      if (r <= it->o.tol * rn || rn == 0.0) return FLAPFE_OK;
    }
    /* Not converged: put the current symmetric rotating part into A0. */
    int st = factor_reference(it, cm, cf, c1, 1);
    if (st) return st;
    it->last_refactor = 1;
  }
  return flapfe_fail(FLAPFE_ENOCONV,
                     "flapfe_integrator_step: the iteration did not converge in %zu "
                     "iterations at t = %g (reduce dt, raise max_iter, or use the direct "
                     "solve)", it->o.max_iter, it->t + dt);
}

static int solve_direct(flapfe_integrator *it, double cm, double cf, double c1) {
  const flapfe_model *mo = it->mo;
  const size_t n = it->n, kd = mo->kd, ld = it->gb_ld;
  memset(it->gb, 0, ld * n * sizeof(double));
  /* LAPACK general band: A(i,j) at gb[kd + kd + i - j + j ld] (kl = ku = kd). */
#define GB(i, j) it->gb[(2 * kd + (i) - (j)) + (j) * ld]
  const double a = it->o.rayleigh_mass, b = it->o.rayleigh_stiff;
  for (size_t j = 0; j < n; ++j)
    for (size_t r = 0; r <= kd && j + r < n; ++r) {
      const size_t i = j + r;
      double kf = mo->K.ab[r + j * mo->K.ld];
      if (r == 0 && mo->dof_clamped[i]) kf -= mo->penalty;
      const double m = mo->M.ab[r + j * mo->M.ld];
      const double val = cm * m + cf * (mo->K.ab[r + j * mo->K.ld] + c1 * (a * m + b * kf));
      GB(i, j) += val;
      if (r) GB(j, i) += val;
    }
  if (rotating(it)) {
    const double cg = it->o.gyroscopic ? c1 : 0.0;
    for (size_t p = 0; p < mo->pat.ptr[n]; ++p) {
      const size_t i = mo->rot.row[p], j = mo->pat.col[p];
      GB(i, j) += cf * (mo->rot.Kg[p] + mo->rot.Kww[p] + mo->rot.Kwd[p] + cg * mo->rot.G[p]);
    }
  }
#undef GB
  lapack_int info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n,
                                        (lapack_int)kd, (lapack_int)kd, it->gb, (lapack_int)ld,
                                        it->ipiv);
  memcpy(it->x, it->rhs, n * sizeof(double));
  if (!info)
    info = LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)kd,
                               (lapack_int)kd, 1, it->gb, (lapack_int)ld, it->ipiv, it->x,
                               (lapack_int)n);
  it->last_iter = 1, it->last_refactor = 1;
  if (info)
    return flapfe_fail(FLAPFE_ELAPACK, "flapfe_integrator_step: dgbtrf/dgbtrs info %d",
                       (int)info);
  return FLAPFE_OK;
}

int flapfe_integrator_step(flapfe_integrator *it, double dt) {
  static const char fn[] = "flapfe_integrator_step";
  FLAPFE_CHECK_NULL(it, "integrator");
  if (!(dt > 0.0) || !isfinite(dt))
    return flapfe_fail(FLAPFE_EINVAL, "%s: dt = %g must be finite and > 0", fn, dt);
  const size_t n = it->n;
  const double am = it->am, af = it->af, be = it->bet, ga = it->gam;
  const double c0 = 1.0 / (be * dt * dt), c1 = ga / (be * dt);
  const double tstar = it->t + (1.0 - af) * dt;
  const flapfe_rigid_state saved = it->state;
  int st = set_kinematics(it, tstar);
  if (st) return st;
  /* abar (w1), vbar (w2) */
  double *abar = it->w1, *vbar = it->w2;
  for (size_t i = 0; i < n; ++i) {
    abar[i] = -c0 * (it->q[i] + dt * it->v[i]) - (0.5 / be - 1.0) * it->a[i];
    vbar[i] = it->v[i] + dt * (1.0 - ga) * it->a[i] + ga * dt * abar[i];
  }
  /* r = F - M[(1-am) abar + am a] - C[(1-af) vbar + af v] - af Ktot q */
  force(it, it->rhs);
  for (size_t i = 0; i < n; ++i) it->w3[i] = (1.0 - am) * abar[i] + am * it->a[i];
  flapfe_csr_matvec(&it->mo->Ms, it->w3, it->res);
  for (size_t i = 0; i < n; ++i) it->rhs[i] -= it->res[i];
  for (size_t i = 0; i < n; ++i) it->w3[i] = (1.0 - af) * vbar[i] + af * it->v[i];
  damp_mv(it, it->w3, it->res);
  for (size_t i = 0; i < n; ++i) it->rhs[i] -= it->res[i];
  if (af != 0.0) {
    ktot_mv(it, it->q, it->res);
    for (size_t i = 0; i < n; ++i) it->rhs[i] -= af * it->res[i];
  }
  const double cm = (1.0 - am) * c0, cf = 1.0 - af;
  st = it->o.linear_solve == FLAPFE_SOLVE_DIRECT ? solve_direct(it, cm, cf, c1)
                                                 : solve_iterative(it, cm, cf, c1, dt);
  if (!st && !flapfe_all_finite(it->x, n))
    st = flapfe_fail(FLAPFE_ENONFINITE, "%s: the solution is not finite at t = %g", fn,
                     it->t + dt);
  if (st) {
    /* leave the state (and the model's kinematic state) at the last good step */
    if (rotating(it)) flapfe_model_combine(it->mo, &saved, 0), it->state = saved;
    return st;
  }
  for (size_t i = 0; i < n; ++i) {
    it->q[i] = it->x[i];
    it->a[i] = c0 * it->x[i] + abar[i];
    it->v[i] = c1 * it->x[i] + vbar[i];
  }
  it->t += dt;
  if (af != 0.0) { /* the model holds the state at t_{n+1} for root loads */
    st = set_kinematics(it, it->t);
    if (st) return st;
  }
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

/* ---- root loads ----------------------------------------------------------- */

static void rigid_modes(const flapfe_integrator *it, const double r0[3], double *rig) {
  const flapfe_model *mo = it->mo;
  const flapfe_mesh *m = mo->mesh;
  memset(rig, 0, 6 * it->n * sizeof(double));
  for (size_t k = 0; k < m->nn; ++k) {
    const double dx = m->xy[2 * k] - r0[0], dy = m->xy[2 * k + 1] - r0[1], dz = -r0[2];
    const size_t g = flapfe_model_gdof(mo, k, 0);
    double *t;
    for (int d = 0; d < 3; ++d) rig[d * it->n + g + (size_t)d] = 1.0; /* translations */
    t = rig + 3 * it->n + g; /* about x: (0, -dz, dy), w_y = 1 */
    t[1] = -dz, t[2] = dy, t[4] = 1.0;
    t = rig + 4 * it->n + g; /* about y: (dz, 0, -dx), w_x = -1 */
    t[0] = dz, t[2] = -dx, t[3] = -1.0;
    t = rig + 5 * it->n + g; /* about z: (-dy, dx, 0) */
    t[0] = -dy, t[1] = dx;
  }
}

static void project(const flapfe_integrator *it, const double *f, const double *rig, double out[6]) {
  for (int k = 0; k < 6; ++k) {
    double s = 0.0;
    for (size_t i = 0; i < it->n; ++i) s += f[i] * rig[k * it->n + i];
    out[k] = s;
  }
}

int flapfe_integrator_root_loads(const flapfe_integrator *it, const double ref[3],
                                 flapfe_root_loads *L) {
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(L, "loads");
  const double zero[3] = {0, 0, 0};
  const double *r0 = ref ? ref : zero;
  if (!flapfe_all_finite(r0, 3))
    return flapfe_fail(FLAPFE_EINVAL, "flapfe_integrator_root_loads: ref not finite");
  const flapfe_model *mo = it->mo;
  const size_t n = it->n;
  memset(L, 0, sizeof *L);
  rigid_modes(it, r0, it->rig);
  /* reactions: the wing pushes on its supports with P q */
  double *f = it->w3;
  for (size_t i = 0; i < n; ++i) f[i] = mo->dof_clamped[i] ? mo->penalty * it->q[i] : 0.0;
  project(it, f, it->rig, L->total);
  force(it, f);
  project(it, f, it->rig, L->inertial);
  /* elastic part: -(M a + C v + (K_G + K_ww + K_wd) q) */
  flapfe_csr_matvec(&mo->Ms, it->a, f);
  damp_mv(it, it->v, it->w1);
  for (size_t i = 0; i < n; ++i) f[i] += it->w1[i];
  if (rotating(it)) rot_mv(it, it->q, f, 1, 1.0);
  for (size_t i = 0; i < n; ++i) f[i] = -f[i];
  project(it, f, it->rig, L->elastic);
  for (int k = 0; k < 6; ++k) L->summed[k] = L->inertial[k] + L->elastic[k] + L->aero[k];
  return FLAPFE_OK;
}

/* ---- output ---------------------------------------------------------------- */

int flapfe_integrator_write_vtk(const flapfe_integrator *it, const char *path) {
  FLAPFE_CHECK_NULL(it, "integrator");
  const char *names[2] = {"displacement", "velocity"};
  const double *fields[2] = {it->q, it->v};
  return flapfe_model_write_vtk(it->mo, path, 2, names, fields);
}

int flapfe_write_pvd(const char *path, size_t n, const double *times, const char *const *files) {
  static const char fn[] = "flapfe_write_pvd";
  FLAPFE_CHECK_NULL(path, "path");
  if (n > 0 && (!times || !files))
    return flapfe_fail(FLAPFE_EINVAL, "%s: times and files must be given", fn);
  FILE *fp = fopen(path, "w");
  if (!fp) return flapfe_fail(FLAPFE_EIO, "%s: cannot open '%s' for writing", fn, path);
  fputs("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
        "  <Collection>\n", fp);
  for (size_t k = 0; k < n; ++k)
    fprintf(fp, "    <DataSet timestep=\"%.9g\" part=\"0\" file=\"%s\"/>\n", times[k],
            files[k] ? files[k] : "");
  fputs("  </Collection>\n</VTKFile>\n", fp);
  const int bad = ferror(fp);
  if (fclose(fp) != 0 || bad) return flapfe_fail(FLAPFE_EIO, "%s: writing '%s' failed", fn, path);
  return FLAPFE_OK;
}
