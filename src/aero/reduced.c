/*
 * The rigid-motion loads of the aerodynamic models projected on a reduced
 * basis W (n x m column-major, its first r columns the basis V, q = V x):
 * a load sum_j c_j(s) g_j of fixed vectors g_j becomes sum_j c_j(s) W^T g_j,
 * made once. The quasi-steady load and the blade element's added-mass load
 * have this form (their coefficient functions are passed in); the blade
 * element's strip loads project themselves (blade_element.c).
 */
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "aero_reduced.h"

typedef struct rigid_proj {
  const flapfe_aero *a;
  flapfe_aero_coef_fn coef;
  size_t m;
  double *g[3]; /* W^T g_j, m each */
} rigid_proj;

static void rigid_free(void *self) {
  rigid_proj *p = self;
  if (!p) return;
  for (int j = 0; j < 3; ++j) flapfe__free(p->g[j]);
  flapfe__free(p);
}

static int rigid_residual(const void *self, double t, const flapfe_rigid_state *s,
                          const double *x, const double *xd, double *fr) {
  const rigid_proj *p = self;
  (void)t, (void)x, (void)xd;
  double c[3];
  if (!p->coef(p->a, s, c)) return FLAPFE_OK;
  for (size_t i = 0; i < p->m; ++i)
    fr[i] += c[0] * p->g[0][i] + c[1] * p->g[1][i] + c[2] * p->g[2][i];
  return FLAPFE_OK;
}

int flapfe__aero_project_rigid(const flapfe_aero *a, flapfe_aero_coef_fn coef, const double *W,
                              size_t n, size_t m, flapfe_reduced_load *out) {
  rigid_proj *p = flapfe__calloc(1, sizeof *p);
  int bad = !p;
  for (int j = 0; j < 3 && !bad; ++j)
    if (!(bad = !(p->g[j] = flapfe__calloc(m, sizeof(double)))))
      flapfe__project_columns(W, n, m, a->g[j], p->g[j]);
  if (bad) {
    rigid_free(p);
    return flapfe__fail(FLAPFE_ENOMEM, "cannot allocate the reduced aerodynamic model");
  }
  p->a = a, p->coef = coef, p->m = m;
  *out = (flapfe_reduced_load){rigid_residual, rigid_free, p};
  return FLAPFE_OK;
}
