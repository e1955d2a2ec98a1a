/*
 * Static equilibrium (flapfe/static.h): load increments, Newton on the
 * consistent tangent, a backtracking line search on the residual norm,
 * halving of failed increments. Works on private copies: a failed solve
 * leaves the host's q and statistics untouched.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flapfe/static.h"
#include "../core/core.h"
#include "../assembly/assembly.h"

void flapfe_static_options_init(flapfe_static_options *o, size_t size) {
  const flapfe_static_options d = FLAPFE_STATIC_OPTIONS_INIT;
  flapfe__options_init(o, size, &d, sizeof d);
}

typedef struct st_work {
  const flapfe_model *mo;
  const double *fref;
  flapfe_static_load_fn load;
  void *user;
  size_t n;
  double *r, *dq, *qt, *fi, *fl, *kt;
  flapfe_band T;
  flapfe_static_stats s;
  double last_res; /* the last increment's relative residual, for messages */
  int spd_lost;    /* the last failure was a non-positive-definite tangent */
  int nonfinite;   /* the last failure was a state whose forces are not finite */
  int have_factor; /* T holds the factor at the last converged state */
  int constant_tangent; /* LINEAR geometry: T never changes */
} st_work;

/* A trial state whose internal force or residual is not finite (a plate
 * driven past buckling or a limit point by the load): the increment fails
 * and is halved, so the solve ends with FLAPFE_ENOCONV naming the load
 * factor (static.h), not with the non-finite status of one trial. */
enum { STATE_NONFINITE = 2 };

/* r = load(lam, q) - f_int(q) - P q; *rn = |r|, *ref = max(|load|, |f_int + P q|).
 * STATE_NONFINITE: the state's internal force or the residual is not finite. */
static int residual(st_work *w, double lam, const double *q, double *rn, double *ref,
                    double *energy) {
  const flapfe_model *mo = w->mo;
  const size_t n = w->n;
  int st = flapfe__model_internal(mo, q, w->fi, NULL, energy);
  if (st == FLAPFE_ENONFINITE) return STATE_NONFINITE;
  if (st) return st;
  for (size_t i = 0; i < n; ++i) {
    if (mo->dof_clamped[i]) w->fi[i] += mo->penalty * q[i];
    w->fl[i] = w->fref ? lam * w->fref[i] : 0.0;
  }
  if (w->load) {
    memset(w->r, 0, n * sizeof(double));
    if (w->load(lam, q, n, w->r, w->user))
      return flapfe__fail(FLAPFE_ECALLBACK, "flapfe_static_solve: the host load callback failed "
                          "at load factor %g", lam);
    for (size_t i = 0; i < n; ++i) {
      if (!isfinite(w->r[i]))
        return flapfe__fail(FLAPFE_ENONFINITE, "flapfe_static_solve: the host load is not "
                            "finite (f[%zu] = %g) at load factor %g", i, w->r[i], lam);
      w->fl[i] += w->r[i];
    }
  }
  for (size_t i = 0; i < n; ++i) w->r[i] = w->fl[i] - w->fi[i];
  *rn = flapfe__norm2(w->r, n);
  *ref = fmax(flapfe__norm2(w->fl, n), flapfe__norm2(w->fi, n));
  return isfinite(*rn) ? FLAPFE_OK : STATE_NONFINITE;
}

/* Factorises T = K_t(q) + P; 1 if it is not positive definite,
 * STATE_NONFINITE if the tangent at q is not finite. */
static int tangent(st_work *w, const double *q) {
  const flapfe_model *mo = w->mo;
  int st = flapfe__model_internal(mo, q, NULL, w->kt, NULL);
  if (st == FLAPFE_ENONFINITE) return STATE_NONFINITE;
  if (st) return st;
  flapfe__band_zero(&w->T);
  flapfe__model_band_add_values(mo, w->kt, 1.0, NULL, &w->T);
  for (size_t i = 0; i < w->n; ++i)
    if (mo->dof_clamped[i]) *flapfe__band_at(&w->T, i, i) += mo->penalty;
  const lapack_int info = LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)w->n,
                                              (lapack_int)w->T.kd, w->T.ab, (lapack_int)w->T.ld);
  return info ? 1 : 0;
}

enum { LS_AFTER = 4, FLOOR = 1000 }; /* iterations before the line search guards; floor */

/* Newton from w->qt (the last converged state) at load factor lam. Returns
 * FLAPFE_OK, 1 when this increment failed (non-convergence, an indefinite
 * tangent, a residual the line search cannot reduce), or an error status. */
static int newton(st_work *w, double lam, double rtol, unsigned maxit) {
  const size_t n = w->n;
  double rn, ref, U = 0.0;
  w->spd_lost = w->nonfinite = 0;
  int st = residual(w, lam, w->qt, &rn, &ref, &U);
  if (st == STATE_NONFINITE) {
    w->nonfinite = 1;
    return 1;
  }
  if (st) return st;
  double rn_prev = INFINITY;
  for (unsigned it = 0;; ++it) {
    w->last_res = ref > 0.0 ? rn / ref : 0.0;
    /* converged; or at the round-off floor: the membrane terms of the
     * internal force are far larger than the load (the floor rises with the
     * mesh: 1e-9 measured on a 64 x 16 cantilever at w / h = 33), so a
     * residual within FLOOR rtol that no longer halves is as converged as
     * the arithmetic allows */
    if (rn <= rtol * ref || rn == 0.0 ||
        (it > 1 && rn <= FLOOR * rtol * ref && rn > 0.5 * rn_prev)) {
      /* an equilibrium is a solution only if it is stable: its tangent
       * must be positive definite (a compressed flat plate beyond its
       * buckling load is in equilibrium, and unstable). The factor is kept
       * for the next increment's first iteration. */
      if (!w->constant_tangent) {
        st = tangent(w, w->qt);
        if (st < 0) return st;
        w->have_factor = st == 0;
        if (st > 0) {
          w->spd_lost = st == 1, w->nonfinite = st == STATE_NONFINITE;
          return 1;
        }
      }
      w->s.residual = w->last_res, w->s.energy = U;
      return FLAPFE_OK;
    }
    if (it == maxit) return 1;
    rn_prev = rn; /* the next iterate's is compared with this one's */
    if (!(it == 0 && w->have_factor)) {
      w->have_factor = 0;
      st = tangent(w, w->qt);
      if (st < 0) return st;
      if (st > 0) {
        w->spd_lost = st == 1, w->nonfinite = st == STATE_NONFINITE;
        return 1;
      }
      w->have_factor = w->constant_tangent;
    }
    memcpy(w->dq, w->r, n * sizeof(double));
    const lapack_int info =
        LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, (lapack_int)w->T.kd, 1,
                            w->T.ab, (lapack_int)w->T.ld, w->dq, (lapack_int)n);
    if (info) return flapfe__fail(FLAPFE_ELAPACK, "flapfe_static_solve: dpbtrs info %d", (int)info);
    ++w->s.iterations;
    /* The full Newton step first. The membrane residual of a von Karman
     * plate typically rises by orders of magnitude on an increment's first
     * step (the deflection moves before the in-plane field follows) and
     * then falls quadratically, so a monotone rule from the start would
     * crawl: measured, 13 000 iterations instead of 2 on the end-loaded
     * cantilever. The backtracking line search (accept the first
     * alpha = 2^-k that lowers |r| by the Armijo fraction 1e-4 alpha) guards
     * the steps from the increment's LS_AFTER-th iteration on, and any step
     * whose residual is not finite. */
    const int guarded = it >= LS_AFTER;
    double alpha = 1.0;
    int accepted = 0;
    for (int k = 0; k < 10 && !accepted; ++k) {
      for (size_t i = 0; i < n; ++i) w->dq[i] *= k ? 0.5 : 1.0;
      /* dq holds alpha dq; qt + alpha dq in place, undone on rejection */
      for (size_t i = 0; i < n; ++i) w->qt[i] += w->dq[i];
      double rn2, ref2, U2 = 0.0;
      st = residual(w, lam, w->qt, &rn2, &ref2, &U2);
      if (st == STATE_NONFINITE || st == FLAPFE_ENONFINITE) st = FLAPFE_OK, rn2 = INFINITY;
      if (st) return st;
      if (guarded ? rn2 < (1.0 - 1e-4 * alpha) * rn : isfinite(rn2)) {
        accepted = 1, rn = rn2, ref = ref2, U = U2;
      } else {
        for (size_t i = 0; i < n; ++i) w->qt[i] -= w->dq[i];
        alpha *= 0.5;
        ++w->s.line_search;
      }
    }
    if (!accepted) return 1; /* qt is back where it was; the increment failed */
  }
}

static int static_solve_call(const flapfe_model *mo, const double *f_ref, flapfe_static_load_fn load,
                        void *user, const flapfe_static_options *opts, double *q,
                        flapfe_static_stats *stats) {
  static const char fn[] = "flapfe_static_solve";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(q, "q");
  if (!f_ref && !load)
    return flapfe__fail(FLAPFE_EINVAL, "%s: no load (f_ref and load are both NULL)", fn);
  if (!mo->assembled)
    return flapfe__fail(FLAPFE_ESTATE, "%s: the model is not assembled (flapfe_model_assemble)",
                        fn);
  flapfe_static_options o = FLAPFE_STATIC_OPTIONS_INIT;
  int st = flapfe__options_take(&o, sizeof o, opts, sizeof(size_t) + 3 * sizeof(unsigned), fn,
                                "opts");
  if (st) return st;
  if (o.increments < 1 || o.increments > 1000000u)
    return flapfe__fail(FLAPFE_EINVAL, "%s: increments = %u outside 1..1000000", fn, o.increments);
  if (o.max_iterations < 1 || o.max_iterations > 10000u)
    return flapfe__fail(FLAPFE_EINVAL, "%s: max_iterations = %u outside 1..10000", fn,
                        o.max_iterations);
  if (o.max_halvings > 60u)
    return flapfe__fail(FLAPFE_EINVAL, "%s: max_halvings = %u is more than 60", fn,
                        o.max_halvings);
  if (!(o.rtol > 0.0 && o.rtol < 0.1))
    return flapfe__fail(FLAPFE_EINVAL, "%s: rtol = %g outside (0, 0.1)", fn, o.rtol);
  if (!(o.lambda0 >= 0.0 && o.lambda0 < 1.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: lambda0 = %g outside [0, 1)", fn, o.lambda0);
  if (stats && (st = flapfe__output_check(stats, sizeof(size_t) + 4 * sizeof(unsigned) +
                                                     2 * sizeof(double), fn, "stats")))
    return st;
  const size_t n = mo->ndof;
  for (size_t i = 0; i < n; ++i) {
    if (!isfinite(q[i]))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: q[%zu] = %g is not finite", fn, i, q[i]);
    if (f_ref && !isfinite(f_ref[i]))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: f_ref[%zu] = %g is not finite", fn, i,
                          f_ref[i]);
  }
  st_work w = {.mo = mo, .fref = f_ref, .load = load, .user = user, .n = n,
               .constant_tangent = mo->opts.geometry == FLAPFE_GEOMETRY_LINEAR};
  w.s = (flapfe_static_stats)FLAPFE_STATIC_STATS_INIT;
  double *qc = NULL, *qp = NULL, dl_prev = 0.0;
  int have_prev = 0;
  if (!(w.r = flapfe__calloc(n, sizeof(double))) || !(w.dq = flapfe__calloc(n, sizeof(double))) ||
      !(w.qt = flapfe__calloc(n, sizeof(double))) || !(w.fi = flapfe__calloc(n, sizeof(double))) ||
      !(w.fl = flapfe__calloc(n, sizeof(double))) || !(qc = flapfe__calloc(n, sizeof(double))) ||
      !(qp = flapfe__calloc(n, sizeof(double))) ||
      !(w.kt = flapfe__calloc(mo->pat.ptr[n], sizeof(double))) ||
      flapfe__band_alloc(&w.T, n, mo->kd)) {
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
    goto done;
  }
  memcpy(qc, q, n * sizeof(double));
  double lam_c = o.lambda0, dl = (1.0 - o.lambda0) / o.increments;
  while (lam_c < 1.0) {
    double lam = lam_c + dl;
    if (lam > 1.0 || 1.0 - lam < 1e-9 * dl) lam = 1.0;
    /* secant predictor from the last two converged states */
    for (size_t i = 0; i < n; ++i)
      w.qt[i] = qc[i] + (have_prev ? (qc[i] - qp[i]) * (lam - lam_c) / dl_prev : 0.0);
    st = newton(&w, lam, o.rtol, o.max_iterations);
    if (st < 0) goto done;
    if (st == FLAPFE_OK) {
      memcpy(qp, qc, n * sizeof(double));
      memcpy(qc, w.qt, n * sizeof(double));
      dl_prev = lam - lam_c, have_prev = 1;
      lam_c = lam, ++w.s.increments;
      continue;
    }
    /* the increment is never grown back, so w.s.halvings is its depth below
     * the first: a path that needs smaller ones (a limit point, the flat
     * post-buckling path of a compressed plate under load control) ends here
     * rather than crawling on (measured: a cantilever square at 1.5 times its
     * buckling load took 24 000 iterations to 0.45 spans and went on) */
    if (w.s.halvings == o.max_halvings) {
      if (w.spd_lost)
        st = flapfe__fail(FLAPFE_ENOCONV, "%s: the tangent stopped being positive definite "
                          "between load factors %g and %g (a limit or bifurcation point: the "
                          "plate is unstable under this load)", fn, lam_c, lam);
      else if (w.nonfinite)
        st = flapfe__fail(FLAPFE_ENOCONV, "%s: no equilibrium found beyond load factor %g: "
                          "the states towards %g have forces that are not finite (the plate "
                          "driven past buckling or a limit point; the increment halved %u times)",
                          fn, lam_c, lam, w.s.halvings);
      else
        st = flapfe__fail(FLAPFE_ENOCONV, "%s: no equilibrium found beyond load factor %g "
                          "(the increment to %g failed, halved %u times in all, to %.3g; "
                          "relative residual %.3g)", fn, lam_c, lam, w.s.halvings, dl,
                          w.last_res);
      goto done;
    }
    dl *= 0.5, ++w.s.halvings;
  }
  memcpy(q, qc, n * sizeof(double));
  if (stats) flapfe__output_put(stats, &w.s, sizeof w.s);
  st = FLAPFE_OK;
done:
  flapfe__free(w.r), flapfe__free(w.dq), flapfe__free(w.qt), flapfe__free(w.fi), flapfe__free(w.fl), flapfe__free(w.kt), flapfe__free(qc), flapfe__free(qp);
  flapfe__band_free(&w.T);
  return st;
}

/* The public call: success leaves flapfe_last_error() as it was (a failure
 * inside that the call recovered from is not reported); a failure names it. */
int flapfe_static_solve(const flapfe_model *mo, const double *f_ref, flapfe_static_load_fn load,
                        void *user, const flapfe_static_options *opts, double *q,
                        flapfe_static_stats *stats) {
  flapfe__error_saved saved;
  flapfe__error_save(&saved);
  const int st = static_solve_call(mo, f_ref, load, user, opts, q, stats);
  if (st == FLAPFE_OK) flapfe__error_restore(&saved);
  return flapfe__named("flapfe_static_solve", st);
}
