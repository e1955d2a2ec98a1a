/*
 * The full-order stepper: Newmark and generalized-alpha time integration of
 *   (M + Ma) q'' + (C + Ca) q' + (K + P + K_rot + Ka) q = F(t, q, q')
 * on all n DOFs, one step per call (doc/theory.md, "Time integration"), by
 * the scheme of scheme.c.
 *
 * With q_{n+1} the unknown, a_{n+1} = c0 q_{n+1} + abar and
 * v_{n+1} = c1 q_{n+1} + vbar (c0 = 1/(beta dt^2), c1 = gamma/(beta dt)); the
 * balance at t* = t_n + (1 - af) dt of generalized-alpha (af = am = 0 gives
 * Newmark) is A q_{n+1} = r with
 *   A = (1-am) c0 M + (1-af) c1 C + (1-af) K  (effective.c),
 *   r = F(t*) - M [(1-am) abar + am a_n] - C [(1-af) vbar + af v_n] - af K q_n,
 * M, C, K here including the load terms' constant matrices. Loads that depend
 * on the state are evaluated at q* = (1-af) q_{n+1} + af q_n (v* likewise)
 * and iterated to a fixed point, each pass one linear solve with the kept
 * factorisation (linsolve_*.c), until the pass changes them by less than
 * load_tol relative (the residual of the balance at the accepted iterate).
 * The iterate is the trial state's q; a step that succeeds swaps the trial
 * state in.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

typedef struct full_order {
  size_t n;
  double *abar, *vbar, *ma, *cv;  /* the step's predictor and its mixes */
  double *qs, *vs;                /* the balance point of an iterate */
  double *rhs, *rlin, *res, *dq;  /* right-hand sides, residual, correction */
  double *fnl, *fnew;             /* state-dependent load: last, newest */
  double *w1, *w2;                /* products (acceleration, root loads) */
  double *xt, *ft;                /* Newton's line search: trial iterate, its load */
  double *rig;                    /* 6 rigid-body modes (root loads) */
  int fnl_valid;                  /* fnl holds the last step's load */
  flapfe_effective eff;
} full_order;

static void destroy(void *impl) {
  full_order *F = impl;
  if (!F) return;
  double **vecs[] = {&F->abar, &F->vbar, &F->ma, &F->cv, &F->qs, &F->vs, &F->rhs, &F->rlin,
                     &F->res, &F->dq, &F->fnl, &F->fnew, &F->w1, &F->w2, &F->xt, &F->ft,
                     &F->rig, &F->eff.S, &F->eff.D, &F->eff.T, &F->eff.gb};
  for (size_t k = 0; k < sizeof vecs / sizeof vecs[0]; ++k) flapfe__free(*vecs[k]);
  flapfe__band_free(&F->eff.A0);
  flapfe__free(F->eff.ipiv);
  flapfe__free(F);
}

/* Evaluates the motion at t and combines the integrator's operators for it. */
static int set_kinematics(flapfe_integrator *it, double t, const char *fn) {
  if (!flapfe__integ_rotating(it)) return FLAPFE_OK;
  flapfe_rigid_state s;
  int st = flapfe_kinematics_eval(it->kin, t, &s);
  if (st) return st;
  if ((st = flapfe__rot_op_combine(it->mo, &it->rop, &s, 0, fn))) return st;
  it->state = s;
  return FLAPFE_OK;
}

static void restore_kinematics(flapfe_integrator *it, const flapfe_rigid_state *saved) {
  if (!flapfe__integ_rotating(it)) return;
  flapfe__rot_op_combine(it->mo, &it->rop, saved, 0, "flapfe_integrator_step");
  it->state = *saved;
}

/* a = (M + Ma)^-1 (F(t, q, v) - C v - K q) at the model's current state (the
 * factor's band as scratch). */
static int consistent_acceleration(flapfe_integrator *it, full_order *F, double t,
                                   const double *q, const double *v, int mode, double *a) {
  const flapfe_load_ctx c = {t, flapfe__integ_rotating(it) ? &it->state : NULL, q, v, mode,
                             it->sc.af, 0.0};
  int st = flapfe__loads_eval(it, &c, FLAPFE_TERMS_ALL, a);
  if (st) return st;
  flapfe__integ_damping_mv(it, v, F->w1, 1);
  flapfe__integ_stiffness_mv(it, q, F->w2, 1);
  for (size_t i = 0; i < it->n; ++i) a[i] -= F->w1[i] + F->w2[i];
  const flapfe_step_coef mass_only = {1.0, 0.0, 0.0, 0.0};
  flapfe_band *A0 = &F->eff.A0;
  flapfe__effective_symmetric(it, &mass_only, NULL, A0);
  F->eff.A0_valid = 0;
  lapack_int info = LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)it->n,
                                        (lapack_int)A0->kd, A0->ab, (lapack_int)A0->ld);
  if (!info)
    info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)it->n, (lapack_int)A0->kd, 1,
                               A0->ab, (lapack_int)A0->ld, a, (lapack_int)it->n);
  if (info)
    return flapfe__fail(FLAPFE_ELAPACK, "integrator: mass factorisation failed (info %d)",
                       (int)info);
  return flapfe__all_finite(a, it->n)
             ? FLAPFE_OK
             : flapfe__fail(FLAPFE_ENONFINITE, "integrator: initial acceleration not finite");
}

/* The state (t, q, v) with its consistent acceleration; the terms' own
 * states settled at it (mode FLAPFE_LOAD_SETTLED) or carried on from their
 * committed values (FLAPFE_LOAD_STEP, at the same time). */
static int put_state(flapfe_integrator *it, double t, const double *q, const double *v,
                     int mode) {
  static const char fn[] = "flapfe_integrator_set_state";
  full_order *F = it->impl;
  const size_t bytes = it->n * sizeof(double);
  /* the new state in the trial block: a failure changes nothing */
  flapfe_state_block *nw = &it->trial;
  F->fnl_valid = 0;
  if (q) memcpy(nw->q, q, bytes);
  else memset(nw->q, 0, bytes);
  if (v) memcpy(nw->v, v, bytes);
  else memset(nw->v, 0, bytes);
  const flapfe_rigid_state saved = it->state;
  int st = set_kinematics(it, t, fn);
  if (!st) st = consistent_acceleration(it, F, t, nw->q, nw->v, mode, nw->a);
  if (st) {
    restore_kinematics(it, &saved);
    return st;
  }
  nw->t = t;
  flapfe__state_swap(&it->cur, &it->trial);
  flapfe__loads_commit(it);
  return FLAPFE_OK;
}

static int set_state(flapfe_integrator *it, double t, const double *q, const double *v) {
  return put_state(it, t, q, v, FLAPFE_LOAD_SETTLED);
}

/* the same state again (the operators changed): lag states carried on */
static int refresh_state(flapfe_integrator *it) {
  return put_state(it, it->cur.t, it->cur.q, it->cur.v, FLAPFE_LOAD_STEP);
}

/* State-dependent loads at the iterate x (NULL: at the current state). */
static int eval_nonlinear(flapfe_integrator *it, full_order *F, const flapfe_scheme_step *sc,
                          const double *x, double *f) {
  const double *qs = it->cur.q, *vs = it->cur.v;
  if (x) {
    flapfe__scheme_midpoint(&it->sc, sc, it->n, x, F->vbar, it->cur.q, it->cur.v, F->qs, F->vs);
    qs = F->qs, vs = F->vs;
  }
  const flapfe_load_ctx c = {sc->tstar, flapfe__integ_rotating(it) ? &it->state : NULL, qs, vs, FLAPFE_LOAD_STEP, it->sc.af, 0.0};
  ++it->last_load_iter;
  return flapfe__loads_eval(it, &c, FLAPFE_TERMS_STATE, f);
}

/* The step's iteration on A x = rlin + F_nl(x), A = A0 + D, as passes of
 * iterate.c on x: pass k > 0 updates the residual of the last correction,
 *   res <- -D dq + (F_nl(x) - F_nl(previous x)),
 * and says x is converged when the residual is below tol of the right-hand
 * side and the loads changed by less than load_tol, or stalls when the
 * residual grows (after three passes); then the correction dq = A0^-1 res.
 * One back-substitution, one sparse product and (with state-dependent loads)
 * one load evaluation per pass. */
typedef struct step_pass {
  flapfe_integrator *it;
  full_order *F;
  const flapfe_scheme_step *sc;
  size_t max_it; /* corrections allowed */
  double rn, prev;
} step_pass;

static int step_pass_fn(void *ctx, size_t k, const double *x, double *dq, int *done,
                        int *stalled) {
  step_pass *p = ctx;
  flapfe_integrator *it = p->it;
  full_order *F = p->F;
  flapfe_effective *e = &F->eff;
  const size_t n = it->n;
  if (k > 0) { /* the residual at x after the correction dq (the last pass's) */
    if (e->ls->rest && it->nnz) {
      e->ls->rest(it, e, dq, F->res);
      for (size_t i = 0; i < n; ++i) F->res[i] = -F->res[i];
    } else {
      memset(F->res, 0, n * sizeof(double));
    }
    double change = 0.0;
    if (it->nonlinear) {
      const int st = eval_nonlinear(it, F, p->sc, x, F->fnew);
      if (st) return st;
      for (size_t i = 0; i < n; ++i) {
        const double d = F->fnew[i] - F->fnl[i];
        F->res[i] += d, change += d * d;
        F->fnl[i] = F->fnew[i];
      }
      change = sqrt(change);
    }
    const double r = flapfe__norm2(F->res, n);
    if (!(r <= p->prev) && k - 1 > 2) { /* diverging */
      *stalled = 1;
      return FLAPFE_OK;
    }
    p->prev = r;
    if ((r <= it->o.tol * p->rn || p->rn == 0.0) &&
        (change <= it->o.load_tol * flapfe__norm2(F->fnl, n) || change == 0.0)) {
      *done = 1;
      return FLAPFE_OK;
    }
  }
  if (k == p->max_it) { /* no corrections left */
    *stalled = 1;
    return FLAPFE_OK;
  }
  const int st = e->ls->apply(it, e, F->res, dq);
  if (!st) ++it->last_iter;
  return st;
}

/* Newton's passes, when a load term brings its tangent T (the von Karman
 * plate): A0 then holds A + cf T at some state and each pass is a Newton
 * step on G(x) = rlin + F(x) - A x, the residual carried exactly as above
 * (whatever A0 is, A = A0 + D). Two additions make it robust for a plate
 * whose membrane force is cubic in the deflection and far stiffer than its
 * bending:
 *  - tangent policy: the factor is kept while a pass cuts the residual by
 *    more than 1 / SLOW; otherwise T is renewed at the iterate (at most
 *    MAX_RENEWALS times a step) and the iteration goes on from x (only D
 *    changes with the factor, so the carried residual stays exact);
 *  - a backtracking line search on |G|: the correction alpha dq with
 *    alpha = 1, 1/2, ... (MAX_CUTS halvings) is accepted when it lowers
 *    |G| by the Armijo fraction 1e-4 alpha (the first pass, whose residual
 *    rests on an estimate of F, always takes the full step). The residual at
 *    the accepted point, G(x + alpha dq) = (1 - alpha) G(x) - alpha D dq
 *    + F(x + alpha dq) - F(x), is the next pass's, so the line search costs
 *    one load evaluation per trial and nothing when the full step is taken.
 * Measured on the clamped plate at w / h = 1.8 and a flapping cantilever:
 * the residual's quadratic region is small against the inertia-dominated
 * right-hand side (|G| / |rhs| ~ 1e-4), so a first iterate outside it
 * would otherwise diverge. */
typedef struct newton_pass {
  flapfe_integrator *it;
  full_order *F;
  const flapfe_scheme_step *sc;
  size_t max_it;
  double rn;     /* |rhs|, the scale of the residual */
  double prev;   /* |G| of the last pass */
  double change; /* |F(x) - F(previous x)| of the accepted step */
  int renewals;
  double hist[8]; /* |G| of the last passes, by k mod 8 */
} newton_pass;

enum { SLOW_PERCENT = 10, MAX_RENEWALS = 10, MAX_CUTS = 8, FLOOR = 1000 };
/* Stagnation: from pass STAG_FROM on, a residual that did not halve over
 * the last STAG_SPAN passes stops the iteration (the step is then cut back
 * by the caller) rather than spending max_load_iter passes. Measured on the
 * insect wing's main job (consistent damping, 400 steps a cycle): 7 passes
 * a step on average, at most 26, and converging steps halve their residual
 * every pass or two; an undamped run's failing steps crawl at 2-3 % a pass
 * with the line search at 1/16 (a panel snapping within the step). */
enum { STAG_FROM = 12, STAG_SPAN = 6 };

static int newton_pass_fn(void *ctx, size_t k, const double *x, double *dz, int *done,
                          int *stalled) {
  newton_pass *p = ctx;
  flapfe_integrator *it = p->it;
  full_order *F = p->F;
  flapfe_effective *e = &F->eff;
  const flapfe_scheme_step *sc = p->sc;
  const size_t n = it->n;
  const double r = flapfe__norm2(F->res, n); /* G at x (pass 0: with F's estimate) */
  /* the load's change is measured against the larger of the load and the
   * right-hand side: a non-linear force at round-off size (a plate barely
   * deflected) changes by its own size from pass to pass */
  if (k > 0 && (r <= it->o.tol * p->rn || p->rn == 0.0) &&
      p->change <= it->o.load_tol * fmax(flapfe__norm2(F->fnl, n), p->rn)) {
    *done = 1;
    return FLAPFE_OK;
  }
  /* Round-off floor: the plate's force is a difference of membrane terms
   * far larger than the balance (f_int - K q with |K q| up to 1e4 |rhs|
   * measured), so its residual may stall near 1e-12 |rhs|, at the default
   * tol. Within FLOOR tol of it and no longer halving, the iterate is as
   * converged as the arithmetic allows (measured: the insect wing's
   * residual wanders between 1e-11 and 3e-11 there); so is one that no
   * step can lower (below). */
  const int at_floor = k > 1 && r <= FLOOR * it->o.tol * p->rn;
  if (at_floor && r > 0.5 * p->prev) {
    *done = 1;
    return FLAPFE_OK;
  }
  if (k == p->max_it || !isfinite(r) ||
      (k >= STAG_FROM && r > 0.5 * p->hist[(k - STAG_SPAN) % 8])) {
    *stalled = 1;
    return FLAPFE_OK;
  }
  p->hist[k % 8] = r;
  if (k > 0 && r > SLOW_PERCENT / 100.0 * p->prev && p->renewals < MAX_RENEWALS) {
    flapfe__scheme_midpoint(&it->sc, sc, n, x, F->vbar, it->cur.q, it->cur.v, F->qs, F->vs);
    e->tctx = (flapfe_load_ctx){sc->tstar, flapfe__integ_rotating(it) ? &it->state : NULL,
                                F->qs, F->vs, FLAPFE_LOAD_STEP, it->sc.af, sc->c1};
    int st = e->ls->refresh(it, e);
    if (st == FLAPFE_ELAPACK) {
      /* the iterate's tangent is indefinite (an iterate far out, or a
       * buckling state): fall back to the last state's, which factorised */
      e->tctx = (flapfe_load_ctx){sc->tstar, flapfe__integ_rotating(it) ? &it->state : NULL,
                                  it->cur.q, it->cur.v, FLAPFE_LOAD_STEP, it->sc.af, sc->c1};
      st = e->ls->refresh(it, e);
      p->renewals = MAX_RENEWALS; /* and keep it for this step */
    }
    if (st) return st;
    ++p->renewals;
  }
  int st = e->ls->apply(it, e, F->res, dz);
  if (st) return st;
  ++it->last_iter;
  double *Ddq = F->w2;
  if (e->ls->rest && it->nnz) e->ls->rest(it, e, dz, Ddq);
  else memset(Ddq, 0, n * sizeof(double));
  for (int j = 0; j <= MAX_CUTS; ++j) {
    const double alpha = ldexp(1.0, -j);
    for (size_t i = 0; i < n; ++i) F->xt[i] = x[i] + alpha * dz[i];
    flapfe__scheme_midpoint(&it->sc, sc, n, F->xt, F->vbar, it->cur.q, it->cur.v, F->qs, F->vs);
    const flapfe_load_ctx c = {sc->tstar, flapfe__integ_rotating(it) ? &it->state : NULL, F->qs,
                               F->vs, FLAPFE_LOAD_STEP, it->sc.af, 0.0};
    ++it->last_load_iter;
    st = flapfe__loads_eval(it, &c, FLAPFE_TERMS_STATE, F->ft);
    if (st == FLAPFE_ENONFINITE) continue; /* too far: a shorter step */
    if (st) return st;
    double rt = 0.0, ch = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double d = F->ft[i] - F->fnl[i];
      const double g = (1.0 - alpha) * F->res[i] - alpha * Ddq[i] + d;
      F->fnew[i] = g, rt += g * g, ch += d * d;
    }
    rt = sqrt(rt);
    if (k == 0 || rt <= (1.0 - 1e-4 * alpha) * r) {
      for (size_t i = 0; i < n; ++i) dz[i] *= alpha;
      memcpy(F->res, F->fnew, n * sizeof(double));
      memcpy(F->fnl, F->ft, n * sizeof(double));
      p->prev = r, p->change = sqrt(ch);
      return FLAPFE_OK;
    }
  }
  if (at_floor) *done = 1; /* at the round-off floor: nothing lowers it */
  else *stalled = 1;       /* no step lowers the residual: renew and start again */
  return FLAPFE_OK;
}

static int solve_step(flapfe_integrator *it, full_order *F, const flapfe_scheme_step *sc,
                      double *x) {
  const size_t n = it->n;
  const int nl = it->nonlinear;
  flapfe_effective *e = &F->eff;
  const size_t max_it = nl && it->o.max_load_iter > it->o.max_iter ? it->o.max_load_iter
                                                                   : it->o.max_iter;
  it->last_iter = 0, it->last_load_iter = 0;
  int st = FLAPFE_OK;
  /* first estimate of the state-dependent load: the last step's, else its
   * value at the last state */
  const int newton = nl && e->T && e->ls->refresh;
  if (nl && !F->fnl_valid && !newton) st = eval_nonlinear(it, F, sc, NULL, F->fnl);
  else if (!nl) memset(F->fnl, 0, n * sizeof(double));
  F->fnl_valid = 0;
  if (newton) {
    /* The first pass is Newton's step from the prediction q_p = q_n + dt v_n
     * if F is linearised there, F(x) ~ F(q_p) - cf T (x - q_p), which at the
     * iteration's start x = 0 is F(q_p) + cf T q_p. (The acceleration is
     * left out of q_p: it carries the unresolved in-plane modes'
     * oscillation.) */
    double *qp = F->xt;
    for (size_t i = 0; i < n; ++i) qp[i] = it->cur.q[i] + sc->dt * it->cur.v[i];
    st = eval_nonlinear(it, F, sc, qp, F->fnl);
    if (!st) flapfe__csr_gemv(&it->mo->pat, e->T, sc->cf, qp, 1.0, F->fnl);
  }
  const flapfe__iteration o = {n, max_it + 1, 0, NULL};
  for (int attempt = 0; !st && attempt < 2; ++attempt) {
    memset(x, 0, n * sizeof(double));
    for (size_t i = 0; i < n; ++i) F->res[i] = F->rhs[i] = F->rlin[i] + F->fnl[i];
    size_t passes = 0;
    if (newton) {
      newton_pass p = {it, F, sc, max_it, flapfe__norm2(F->rhs, n), INFINITY, 0.0, 0, {0}};
      st = flapfe__iterate(&o, x, F->dq, newton_pass_fn, &p, &passes);
    } else {
      step_pass p = {it, F, sc, max_it, flapfe__norm2(F->rhs, n), INFINITY};
      st = flapfe__iterate(&o, x, F->dq, step_pass_fn, &p, &passes);
    }
    if (!st) {
      F->fnl_valid = nl;
      return FLAPFE_OK;
    }
    if (st != FLAPFE_ENOCONV) return st;
    st = FLAPFE_OK;
    if (!e->ls->refresh) break;
    /* renew A0 with the current instant (and the terms' tangents at the
     * last iterate's balance point) and start again */
    if (newton)
      e->tctx = (flapfe_load_ctx){sc->tstar, flapfe__integ_rotating(it) ? &it->state : NULL,
                                  F->qs, F->vs, FLAPFE_LOAD_STEP, it->sc.af, sc->c1};
    st = e->ls->refresh(it, e);
    if (!st && newton) { /* the estimate again, for the renewed tangent */
      double *qp = F->xt;
      for (size_t i = 0; i < n; ++i) qp[i] = it->cur.q[i] + sc->dt * it->cur.v[i];
      st = eval_nonlinear(it, F, sc, qp, F->fnl);
      if (!st) flapfe__csr_gemv(&it->mo->pat, e->T, sc->cf, qp, 1.0, F->fnl);
    }
  }
  if (st) return st;
  if (it->mo->opts.geometry == FLAPFE_GEOMETRY_VON_KARMAN) /* Newton: no direct solve */
    return flapfe__fail(FLAPFE_ENOCONV,
                        "flapfe_integrator_step: Newton did not converge in %zu iterations at "
                        "t = %g (reduce dt, raise max_load_iter or max_cut_backs, or add damping)",
                        max_it, it->cur.t + sc->dt);
  return flapfe__fail(FLAPFE_ENOCONV,
                      "flapfe_integrator_step: the iteration did not converge in %zu "
                      "iterations at t = %g (reduce dt, raise max_iter or max_load_iter, or use "
                      "the direct solve)", max_it, it->cur.t + sc->dt);
}

static int step(flapfe_integrator *it, double dt) {
  static const char fn[] = "flapfe_integrator_step";
  full_order *F = it->impl;
  const size_t n = it->n;
  const double af = it->sc.af;
  flapfe_scheme_step sc;
  flapfe__scheme_step_init(&it->sc, it->cur.t, dt, &sc);
  const flapfe_rigid_state saved = it->state;
  int st = set_kinematics(it, sc.tstar, fn);
  if (st) return st;
  flapfe_state_block *cur = &it->cur, *nw = &it->trial;
  double *prod = F->res;
  flapfe__scheme_predict(&it->sc, &sc, n, cur->q, cur->v, cur->a, F->abar, F->vbar);
  /* rlin = F_lin(t*) - M[(1-am) abar + am a] - C[(1-af) vbar + af v] - af K q */
  const flapfe_load_ctx c = {sc.tstar, flapfe__integ_rotating(it) ? &it->state : NULL, cur->q,
                             cur->v, FLAPFE_LOAD_STEP, it->sc.af, 0.0};
  st = flapfe__loads_eval(it, &c, FLAPFE_TERMS_LINEAR, F->rlin);
  if (!st) {
    flapfe__scheme_rhs_mix(&it->sc, n, F->abar, F->vbar, cur->a, cur->v, F->ma, F->cv);
    flapfe__integ_mass_mv(it, F->ma, prod, 1);
    for (size_t i = 0; i < n; ++i) F->rlin[i] -= prod[i];
    flapfe__integ_damping_mv(it, F->cv, prod, 1);
    for (size_t i = 0; i < n; ++i) F->rlin[i] -= prod[i];
    if (af != 0.0) {
      flapfe__integ_stiffness_mv(it, cur->q, prod, 1);
      for (size_t i = 0; i < n; ++i) F->rlin[i] -= af * prod[i];
    }
    F->eff.coef = (flapfe_step_coef){sc.cm, sc.cf, sc.c1, dt};
    F->eff.tctx = c; /* a new factor takes the terms' tangents at the last state */
    F->eff.tctx.c1 = sc.c1;
    st = F->eff.ls->setup(it, &F->eff);
    it->last_refactor = F->eff.refactored;
  }
  if (!st) st = solve_step(it, F, &sc, nw->q);
  it->last_refactor = F->eff.refactored; /* the iteration may have renewed it */
  it->last_negative = F->eff.ldlt ? F->eff.negative : 0;
  if (!st && !flapfe__all_finite(nw->q, n))
    st = flapfe__fail(FLAPFE_ENONFINITE, "%s: the solution is not finite at t = %g", fn,
                     cur->t + dt);
  if (!st) { /* the trial state, checked before anything is committed */
    flapfe__scheme_correct(&sc, n, nw->q, F->abar, F->vbar, nw->q, nw->v, nw->a);
    st = flapfe__integ_check_trial(it, dt);
    /* a rejected or failed trial leaves no trace: the next attempt starts its
     * load iteration from the last state, as after set_state */
    if (st) F->fnl_valid = 0;
  }
  /* generalized-alpha: the model must hold the motion at t_{n+1} for root
   * loads; evaluate it before anything is committed */
  flapfe_rigid_state s1 = saved;
  if (!st && af != 0.0 && flapfe__integ_rotating(it))
    st = flapfe_kinematics_eval(it->kin, cur->t + dt, &s1);
  if (st) {
    restore_kinematics(it, &saved); /* the state stays at the last good step */
    return st;
  }
  nw->t = cur->t + dt;
  flapfe__state_swap(cur, nw);
  flapfe__loads_commit(it); /* the terms' own states: the trial of the converged iterate */
  if (af != 0.0 && flapfe__integ_rotating(it)) {
    flapfe__rot_op_combine(it->mo, &it->rop, &s1, 0, fn); /* s1 is finite: cannot fail */
    it->state = s1;
  }
  return FLAPFE_OK;
}

static void state(const flapfe_integrator *it, double *q, double *v, double *a) {
  const size_t bytes = it->n * sizeof(double);
  if (q) memcpy(q, it->cur.q, bytes);
  if (v) memcpy(v, it->cur.v, bytes);
  if (a) memcpy(a, it->cur.a, bytes);
}

/* The resultants of f: its projections on the six rigid-body modes. */
static void project(const full_order *F, const double *f, double out[6]) {
  flapfe__project_columns(F->rig, F->n, 6, f, out);
}

/* Root loads (doc/theory.md, "Root loads"): the penalty reactions P q, and
 * the force summation split into the terms' parts and the deformation's. */
static int root_loads(const flapfe_integrator *it, const double r0[3], flapfe_root_loads *L) {
  full_order *F = it->impl;
  const flapfe_model *mo = it->mo;
  const flapfe_state_block *cur = &it->cur;
  const size_t n = it->n;
  flapfe_root_loads out;
  memset(&out, 0, sizeof out);
  flapfe__model_rigid_modes(mo, r0, F->rig);
  /* reactions: the wing pushes on its supports with P q */
  double *f = F->w2;
  for (size_t i = 0; i < n; ++i) f[i] = mo->dof_clamped[i] ? mo->penalty * cur->q[i] : 0.0;
  project(F, f, out.total);
  const int parts[3] = {FLAPFE_PART_INERTIAL, FLAPFE_PART_AERO, FLAPFE_PART_EXTERNAL};
  double *dst[3] = {out.inertial, out.aero, out.external};
  const flapfe_load_ctx c = {cur->t, flapfe__integ_rotating(it) ? &it->state : NULL, cur->q,
                             cur->v, FLAPFE_LOAD_STEP, it->sc.af, 0.0};
  for (int k = 0; k < 3; ++k) {
    const int st = flapfe__loads_part(it, &c, cur->a, parts[k], f);
    if (st) return st;
    project(F, f, dst[k]);
  }
  /* the part due to the deformation: -(M a + C v + (K_G + K_ww + K_wd) q) */
  flapfe__integ_mass_mv(it, cur->a, f, 0);
  flapfe__integ_damping_mv(it, cur->v, F->w1, 0);
  for (size_t i = 0; i < n; ++i) f[i] += F->w1[i];
  flapfe__integ_rotating_mv(it, cur->q, F->w1);
  for (size_t i = 0; i < n; ++i) f[i] = -(f[i] + F->w1[i]);
  /* and the von Karman plate's non-linear elastic force (its moments do not
   * vanish: membrane forces act on the deflected shape) */
  if (mo->opts.geometry != FLAPFE_GEOMETRY_LINEAR) {
    const int st = flapfe__loads_part(it, &c, cur->a, FLAPFE_PART_STRUCTURE, F->w1);
    if (st) return st;
    for (size_t i = 0; i < n; ++i) f[i] += F->w1[i];
  }
  project(F, f, out.elastic);
  for (int k = 0; k < 6; ++k)
    out.summed[k] = out.inertial[k] + out.elastic[k] + out.aero[k] + out.external[k];
  *L = out;
  return FLAPFE_OK;
}

/* The error filter with the step's factor (w1 as scratch: free after the
 * step's iteration). */
static int filter(flapfe_integrator *it, double dt, const double *x, double *y) {
  (void)dt; /* the factor's coefficients are the step's */
  full_order *F = it->impl;
  flapfe__integ_mass_mv(it, x, F->w1, 1);
  const double cm = F->eff.coef.cm;
  for (size_t i = 0; i < it->n; ++i) F->w1[i] *= cm;
  return F->eff.ls->apply(it, &F->eff, F->w1, y);
}

static void discard(flapfe_integrator *it) {
  full_order *F = it->impl;
  F->fnl_valid = 0;
}

static const flapfe_stepper_ops full_order_ops = {0,          set_state, refresh_state, step,
                                                  state,      root_loads, destroy,      NULL,
                                                  filter,     discard};

static int full_order_attach(flapfe_integrator *it) {
  static const char fn[] = "flapfe_integrator_create";
  const flapfe_model *mo = it->mo;
  const size_t n = it->n;
  full_order *F = flapfe__calloc(1, sizeof *F);
  int bad = !F;
  if (!bad) {
    F->n = n;
    F->eff.ls = it->o.linear_solve == FLAPFE_SOLVE_DIRECT ? &flapfe_linsolve_lu
                                                           : &flapfe_linsolve_cholesky;
    double **vecs[] = {&F->abar, &F->vbar, &F->ma, &F->cv, &F->qs, &F->vs, &F->rhs,
                       &F->rlin, &F->res, &F->dq, &F->fnl, &F->fnew, &F->w1, &F->w2, &F->xt,
                       &F->ft};
    for (size_t k = 0; k < sizeof vecs / sizeof vecs[0] && !bad; ++k)
      bad = !(*vecs[k] = flapfe__calloc(n, sizeof(double)));
  }
  if (!bad) bad = !(F->rig = flapfe__calloc(n, 6 * sizeof(double)));
  if (!bad && it->nnz)
    bad = !(F->eff.S = flapfe__calloc(it->nnz, sizeof(double))) ||
          (flapfe__loads_have_tangent(it) && !(F->eff.T = flapfe__calloc(it->nnz, sizeof(double)))) ||
          !(F->eff.D = flapfe__calloc(it->nnz, sizeof(double)));
  if (!bad) bad = flapfe__band_alloc(&F->eff.A0, n, mo->kd);
  if (!bad && it->o.linear_solve == FLAPFE_SOLVE_DIRECT) {
    F->eff.gb_ld = 3 * mo->kd + 1;
    F->eff.gb = flapfe__calloc(n, F->eff.gb_ld * sizeof(double));
    F->eff.ipiv = flapfe__calloc(n, sizeof(lapack_int));
    bad = !F->eff.gb || !F->eff.ipiv;
  }
  if (!bad) bad = flapfe__state_alloc(&it->cur, n) || flapfe__state_alloc(&it->trial, n);
  if (bad) {
    destroy(F);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: cannot allocate the workspace for %zu DOF", fn, n);
  }
  it->ops = &full_order_ops, it->impl = F;
  return set_state(it, 0.0, NULL, NULL);
}

/* The public create of a full-order integrator: the common part
 * (integrator.c: the equations) and this file's stepper, so the common part
 * never calls into a stepper (as reduced.c creates the reduced one). */
static int integrator_create_call(const flapfe_model *mo, const flapfe_kinematics *kin,
                             const flapfe_aero *aero, const flapfe_integrator_options *opts,
                             flapfe_integrator **out) {
  static const char fn[] = "flapfe_integrator_create";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(mo, "model");
  flapfe_integrator *it = NULL;
  int st = flapfe__integ_create_equations(mo, kin, aero, opts, fn, &it);
  if (!st && (st = full_order_attach(it))) flapfe_integrator_free(it);
  if (!st) *out = it;
  return st;
}

/* The public call: success leaves flapfe_last_error() as it was (a failure
 * inside that the call recovered from is not reported); a failure names it. */
int flapfe_integrator_create(const flapfe_model *mo, const flapfe_kinematics *kin,
                             const flapfe_aero *aero, const flapfe_integrator_options *opts,
                             flapfe_integrator **out) {
  flapfe__error_saved saved;
  flapfe__error_save(&saved);
  const int st = integrator_create_call(mo, kin, aero, opts, out);
  if (st == FLAPFE_OK) flapfe__error_restore(&saved);
  return flapfe__named("flapfe_integrator_create", st);
}
