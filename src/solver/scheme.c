/*
 * Newmark and generalized-alpha (Chung & Hulbert 1993), written once for any
 * vector length (doc/theory.md, "Time integration"): both steppers call
 * these, so the full and the reduced order step by the same arithmetic.
 * And the state block of stepper.h.
 */
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "stepper.h"

void flapfe__scheme_from_options(const flapfe_integrator_options *o, flapfe_time_scheme *s) {
  if (o->scheme == FLAPFE_SCHEME_GENERALIZED_ALPHA) {
    const double r = o->rho_inf;
    s->am = (2.0 * r - 1.0) / (r + 1.0), s->af = r / (r + 1.0);
    s->gam = 0.5 - s->am + s->af;
    s->bet = 0.25 * (1.0 - s->am + s->af) * (1.0 - s->am + s->af);
  } else {
    s->am = s->af = 0.0, s->gam = o->gamma, s->bet = o->beta;
  }
}

void flapfe__scheme_step_init(const flapfe_time_scheme *s, double t, double dt,
                             flapfe_scheme_step *c) {
  c->dt = dt;
  c->c0 = 1.0 / (s->bet * dt * dt), c->c1 = s->gam / (s->bet * dt);
  c->cm = (1.0 - s->am) * c->c0, c->cf = 1.0 - s->af;
  c->tstar = t + (1.0 - s->af) * dt;
}

void flapfe__scheme_predict(const flapfe_time_scheme *s, const flapfe_scheme_step *c, size_t n,
                           const double *q, const double *v, const double *a, double *abar,
                           double *vbar) {
  const double be = s->bet, ga = s->gam, dt = c->dt, c0 = c->c0;
  for (size_t i = 0; i < n; ++i) {
    abar[i] = -c0 * (q[i] + dt * v[i]) - (0.5 / be - 1.0) * a[i];
    vbar[i] = v[i] + dt * (1.0 - ga) * a[i] + ga * dt * abar[i];
  }
}

void flapfe__scheme_rhs_mix(const flapfe_time_scheme *s, size_t n, const double *abar,
                           const double *vbar, const double *a, const double *v, double *ma,
                           double *cv) {
  const double am = s->am, af = s->af;
  for (size_t i = 0; i < n; ++i) ma[i] = (1.0 - am) * abar[i] + am * a[i];
  for (size_t i = 0; i < n; ++i) cv[i] = (1.0 - af) * vbar[i] + af * v[i];
}

void flapfe__scheme_midpoint(const flapfe_time_scheme *s, const flapfe_scheme_step *c, size_t n,
                            const double *x, const double *vbar, const double *q,
                            const double *v, double *qs, double *vs) {
  const double af = s->af, c1 = c->c1;
  for (size_t i = 0; i < n; ++i) {
    qs[i] = (1.0 - af) * x[i] + af * q[i];
    vs[i] = (1.0 - af) * (c1 * x[i] + vbar[i]) + af * v[i];
  }
}

void flapfe__scheme_correct(const flapfe_scheme_step *c, size_t n, const double *x,
                           const double *abar, const double *vbar, double *q1, double *v1,
                           double *a1) {
  const double c0 = c->c0, c1 = c->c1;
  for (size_t i = 0; i < n; ++i) {
    const double xi = x[i];
    a1[i] = c0 * xi + abar[i];
    v1[i] = c1 * xi + vbar[i];
    q1[i] = xi;
  }
}

int flapfe__state_alloc(flapfe_state_block *s, size_t n) {
  memset(s, 0, sizeof *s);
  s->n = n;
  s->q = flapfe__calloc(n, sizeof(double));
  s->v = flapfe__calloc(n, sizeof(double));
  s->a = flapfe__calloc(n, sizeof(double));
  if (s->q && s->v && s->a) return 0;
  flapfe__state_free(s);
  return -1;
}

void flapfe__state_free(flapfe_state_block *s) {
  flapfe__free(s->q), flapfe__free(s->v), flapfe__free(s->a);
  s->q = s->v = s->a = NULL;
}

void flapfe__state_swap(flapfe_state_block *a, flapfe_state_block *b) {
  const flapfe_state_block t = *a;
  *a = *b, *b = t;
}
