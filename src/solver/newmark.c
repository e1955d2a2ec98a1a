/*
 * Newmark and generalized-alpha time integration of
 *   (M + Ma) q'' + (C + Ca) q' + (K + P + K_rot + Ka) q = F(t, q, q'),
 * host-driven, one step per call (doc/theory.md, "Time integration").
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
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "reduced_impl.h"

static double norm2(const double *x, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += x[i] * x[i];
  return sqrt(s);
}

/* State-dependent loads at the iterate x: q* = (1-af) x + af q_n, v* likewise. */
static int eval_nonlinear(flapfe_integrator *it, double tstar, const double *vbar,
                          const double *x, double *f) {
  const size_t n = it->n;
  const double af = it->af, c1 = it->coef.c1;
  double *qs = it->w3, *vs = it->w5;
  for (size_t i = 0; i < n; ++i) {
    qs[i] = x ? (1.0 - af) * x[i] + af * it->q[i] : it->q[i];
    vs[i] = x ? (1.0 - af) * (c1 * x[i] + vbar[i]) + af * it->v[i] : it->v[i];
  }
  const flapfe_load_ctx c = {tstar, flapfe_integ_rotating(it) ? &it->state : NULL, qs, vs};
  ++it->last_load_iter;
  return flapfe_loads_eval(it, &c, 1, f);
}

/* The step's fixed-point iteration on A x = rlin + F_nl(x), A = A0 + D:
 *   dq = A0^-1 res, x += dq, res <- -D dq + (F_nl(x) - F_nl(previous x)),
 * one back-substitution, one sparse product and (with state-dependent loads)
 * one load evaluation per pass; converged when the residual is below tol of
 * the right-hand side and the loads changed by less than load_tol. */
static int solve_step(flapfe_integrator *it, double tstar, const double *vbar) {
  const size_t n = it->n;
  const int nl = it->nonlinear;
  const size_t max_it = nl && it->o.max_load_iter > it->o.max_iter ? it->o.max_load_iter
                                                                   : it->o.max_iter;
  it->last_iter = 0, it->last_load_iter = 0;
  int st = FLAPFE_OK;
  /* first estimate of the state-dependent load: the last step's, else its
   * value at the last state */
  if (nl && !it->fnl_valid) st = eval_nonlinear(it, tstar, vbar, NULL, it->fnl);
  else if (!nl) memset(it->fnl, 0, n * sizeof(double));
  it->fnl_valid = 0;
  for (int attempt = 0; !st && attempt < 2; ++attempt) {
    memset(it->x, 0, n * sizeof(double));
    for (size_t i = 0; i < n; ++i) it->res[i] = it->rhs[i] = it->rlin[i] + it->fnl[i];
    const double rn = norm2(it->rhs, n);
    double prev = INFINITY;
    for (size_t k = 0; k < max_it; ++k) {
      if ((st = it->ls->apply(it, it->res, it->dq))) return st;
      for (size_t i = 0; i < n; ++i) it->x[i] += it->dq[i];
      ++it->last_iter;
      if (it->ls->rest && it->nnz) {
        it->ls->rest(it, it->dq, it->res);
        for (size_t i = 0; i < n; ++i) it->res[i] = -it->res[i];
      } else {
        memset(it->res, 0, n * sizeof(double));
      }
      double change = 0.0;
      if (nl) {
        double *fnew = it->xprev;
        if ((st = eval_nonlinear(it, tstar, vbar, it->x, fnew))) return st;
        for (size_t i = 0; i < n; ++i) {
          const double d = fnew[i] - it->fnl[i];
          it->res[i] += d, change += d * d;
          it->fnl[i] = fnew[i];
        }
        change = sqrt(change);
      }
      const double r = norm2(it->res, n);
      if (!(r <= prev) && k > 2) break; /* diverging */
      prev = r;
      if ((r <= it->o.tol * rn || rn == 0.0) &&
          (change <= it->o.load_tol * norm2(it->fnl, n) || change == 0.0)) {
        it->fnl_valid = nl;
        return FLAPFE_OK;
      }
    }
    if (!it->ls->refresh) break;
    st = it->ls->refresh(it); /* renew A0 with the current state and start again */
  }
  if (st) return st;
  return flapfe_fail(FLAPFE_ENOCONV,
                     "flapfe_integrator_step: the iteration did not converge in %zu "
                     "iterations at t = %g (reduce dt, raise max_iter or max_load_iter, or use "
                     "the direct solve)", max_it, it->t + it->coef.dt);
}

int flapfe_integrator_step(flapfe_integrator *it, double dt) {
  static const char fn[] = "flapfe_integrator_step";
  FLAPFE_CHECK_NULL(it, "integrator");
  if (!(dt > 0.0) || !isfinite(dt))
    return flapfe_fail(FLAPFE_EINVAL, "%s: dt = %g must be finite and > 0", fn, dt);
  if (it->rom) return flapfe_reduced_step(it, dt);
  const size_t n = it->n;
  const double am = it->am, af = it->af, be = it->bet, ga = it->gam;
  const double c0 = 1.0 / (be * dt * dt), c1 = ga / (be * dt);
  const double tstar = it->t + (1.0 - af) * dt;
  const flapfe_rigid_state saved = it->state;
  int st = flapfe_integ_set_kinematics(it, tstar, fn);
  if (st) return st;
  double *abar = it->w1, *vbar = it->w2, *tmp = it->w3, *prod = it->res;
  for (size_t i = 0; i < n; ++i) {
    abar[i] = -c0 * (it->q[i] + dt * it->v[i]) - (0.5 / be - 1.0) * it->a[i];
    vbar[i] = it->v[i] + dt * (1.0 - ga) * it->a[i] + ga * dt * abar[i];
  }
  /* rlin = F_lin(t*) - M[(1-am) abar + am a] - C[(1-af) vbar + af v] - af K q */
  const flapfe_load_ctx c = {tstar, flapfe_integ_rotating(it) ? &it->state : NULL, it->q, it->v};
  st = flapfe_loads_eval(it, &c, 0, it->rlin);
  if (!st) {
    for (size_t i = 0; i < n; ++i) tmp[i] = (1.0 - am) * abar[i] + am * it->a[i];
    flapfe_integ_mass_mv(it, tmp, prod, 1);
    for (size_t i = 0; i < n; ++i) it->rlin[i] -= prod[i];
    for (size_t i = 0; i < n; ++i) tmp[i] = (1.0 - af) * vbar[i] + af * it->v[i];
    flapfe_integ_damping_mv(it, tmp, prod, 1);
    for (size_t i = 0; i < n; ++i) it->rlin[i] -= prod[i];
    if (af != 0.0) {
      flapfe_integ_stiffness_mv(it, it->q, prod, 1);
      for (size_t i = 0; i < n; ++i) it->rlin[i] -= af * prod[i];
    }
    it->coef = (flapfe_step_coef){(1.0 - am) * c0, 1.0 - af, c1, dt};
    st = it->ls->setup(it);
  }
  if (!st) st = solve_step(it, tstar, vbar);
  if (!st && !flapfe_all_finite(it->x, n))
    st = flapfe_fail(FLAPFE_ENONFINITE, "%s: the solution is not finite at t = %g", fn,
                     it->t + dt);
  /* generalized-alpha: the model must hold the motion at t_{n+1} for root
   * loads; evaluate it before anything is committed */
  flapfe_rigid_state s1 = saved;
  if (!st && af != 0.0 && flapfe_integ_rotating(it))
    st = flapfe_kinematics_eval(it->kin, it->t + dt, &s1);
  if (st) {
    flapfe_integ_restore_kinematics(it, &saved); /* the state stays at the last good step */
    return st;
  }
  for (size_t i = 0; i < n; ++i) {
    it->q[i] = it->x[i];
    it->a[i] = c0 * it->x[i] + abar[i];
    it->v[i] = c1 * it->x[i] + vbar[i];
  }
  it->t += dt;
  if (af != 0.0 && flapfe_integ_rotating(it)) {
    flapfe_model_combine(it->mo, &s1, 0, fn); /* s1 is finite: cannot fail */
    it->state = s1;
  }
  return FLAPFE_OK;
}

