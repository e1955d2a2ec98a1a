/*
 * The plate's geometric non-linearity as a load term of the integrator
 * (doc/theory.md, "Large deflections", dynamics): for a von Karman model
 * the left side keeps the linear K q and this term adds
 *   F_nl(q) = -(f_int(q) - K q)
 * to the right side, evaluated at the step's balance point like every
 * state-dependent load, with its tangent -dF_nl/dq = K_t(q) - K for the
 * Newton factor. Its resultants belong to the deformation's part of the root
 * loads (FLAPFE_PART_STRUCTURE).
 */
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

typedef struct internal_term {
  const flapfe_model *mo;
  double *f;  /* n: f_int */
  double *kt; /* pattern: K_t */
} internal_term;

static int internal_residual(void *inst, const flapfe_load_ctx *c, double *f) {
  internal_term *t = inst;
  const flapfe_model *mo = t->mo;
  const size_t n = mo->ndof;
  int st = flapfe__model_internal_nl(mo, c->q, t->f, NULL, NULL); /* f_int - K q */
  if (st) return st;
  for (size_t i = 0; i < n; ++i) f[i] -= t->f[i];
  return FLAPFE_OK;
}

static int internal_tangent(void *inst, const flapfe_load_ctx *c, double *kt) {
  internal_term *t = inst;
  const flapfe_model *mo = t->mo;
  int st = flapfe__model_internal_nl(mo, c->q, NULL, t->kt, NULL); /* K_t - K */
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
