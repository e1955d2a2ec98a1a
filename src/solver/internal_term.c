/*
 * The plate's geometric non-linearity as a load term of the integrator
 * (doc/theory.md, "Large deflections", dynamics): for a von Karman model
 * the left side keeps the linear K q and this term adds
 *   F_nl(q) = -(f_int(q) - K q)
 * to the right side, evaluated at the step's balance point like every
 * state-dependent load, with its tangent -dF_nl/dq = K_t(q) - K for the
 * Newton factor. With stiffness-proportional damping b (the integrator's
 * rayleigh_stiff) the linear b K v stays on the left and this term adds the
 * rest of the consistent viscous force, -b (K_mat(q) - K) v (theory,
 * section 16, "Damping"), so the damping acts on the von Karman strain
 * rates; its tangent takes the velocity derivative through the scheme's c1
 * (the material part scaled by 1 + c1 b; the viscous stresses' own geometric
 * term, of order b |v| against c1 b |q|, is left to the iteration). Its
 * resultants belong to the deformation's part of the root loads
 * (FLAPFE_PART_STRUCTURE).
 */
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

typedef struct internal_term {
  const flapfe_model *mo;
  double b;   /* stiffness-proportional damping [s] */
  double *f;  /* n: f_int */
  double *kt; /* pattern: K_t */
} internal_term;

static int internal_residual(void *inst, const flapfe_load_ctx *c, double *f) {
  internal_term *t = inst;
  const flapfe_model *mo = t->mo;
  const size_t n = mo->ndof;
  /* f_int - K q + b (K_mat - K) v */
  int st = flapfe__model_internal_nlv(mo, c->q, c->v, t->b, 1.0, t->f, NULL, NULL);
  if (st) return st;
  for (size_t i = 0; i < n; ++i) f[i] -= t->f[i];
  return FLAPFE_OK;
}

static int internal_tangent(void *inst, const flapfe_load_ctx *c, double *kt) {
  internal_term *t = inst;
  const flapfe_model *mo = t->mo;
  /* K_t - K, the material part with the damping's c1 b */
  int st = flapfe__model_internal_nlv(mo, c->q, NULL, 0.0, 1.0 + c->c1 * t->b, NULL, t->kt, NULL);
  if (st) return st;
  const size_t nk = mo->pat.ptr[mo->ndof];
  for (size_t p = 0; p < nk; ++p) kt[p] += t->kt[p];
  return FLAPFE_OK;
}

static void internal_destroy(void *inst) {
  internal_term *t = inst;
  if (!t) return;
  flapfe__free(t->f), flapfe__free(t->kt), flapfe__free(t);
}

static const flapfe_load_ops internal_ops = {internal_residual, NULL, internal_destroy,
                                             internal_tangent, NULL};

int flapfe__loads_add_internal(flapfe_integrator *it) {
  const flapfe_model *mo = it->mo;
  internal_term *t = flapfe__calloc(1, sizeof *t);
  if (t) {
    t->mo = mo;
    t->b = it->o.rayleigh_stiff;
    t->f = flapfe__calloc(mo->ndof, sizeof(double));
    t->kt = flapfe__calloc(mo->pat.ptr[mo->ndof], sizeof(double));
  }
  if (!t || !t->f || !t->kt) {
    internal_destroy(t);
    return flapfe__fail(FLAPFE_ENOMEM, "cannot allocate the non-linear plate's load term");
  }
  const flapfe_load_term term = {&internal_ops, t, FLAPFE_PART_STRUCTURE, 1, NULL, NULL, NULL};
  return flapfe__loads_add(it, &term);
}

int flapfe__loads_tangent(const flapfe_integrator *it, const flapfe_load_ctx *c, double *kt) {
  for (size_t k = 0; k < it->nterms; ++k) {
    const flapfe_load_term *t = &it->terms[k];
    if (!t->ops->tangent) continue;
    const int st = t->ops->tangent(t->inst, c, kt);
    if (st) return st;
  }
  return FLAPFE_OK;
}

int flapfe__loads_have_tangent(const flapfe_integrator *it) {
  for (size_t k = 0; k < it->nterms; ++k)
    if (it->terms[k].ops->tangent) return 1;
  return 0;
}
