/*
 * The aerodynamic models in a reduced basis (the reduced-order integrator,
 * src/solver/reduced.c). The blade-element model depends on the structure
 * only through each strip's heave, pitch and their rates, which are linear
 * reads of the DOF vector, and it loads the structure only through three
 * fixed vectors per strip (flapfe_strip_load with unit F, My, Mx); the
 * rigid-motion loads (added mass, the paper's quasi-steady load) are
 * combinations of three fixed vectors g_j. So with the structural state
 * q = V x, every read becomes a length-r row (read . V) and every load
 * vector its projection W^T l, computed once: one evaluation then costs
 * O(strips x r) and runs exactly the physics of blade_element.c.
 */
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "aero_reduced.h"

void flapfe_aero_reduced_free(flapfe_aero_reduced *ra) {
  if (!ra) return;
  free(ra->rd), free(ra->ld3);
  for (int j = 0; j < 3; ++j) free(ra->g[j]);
  free(ra);
}

int flapfe_aero_reduced_supported(const flapfe_aero *a) {
  return a->kind == FLAPFE_AERO_KIND_BE || a->kind == FLAPFE_AERO_KIND_QS;
}


int flapfe_aero_reduce(const flapfe_aero *a, const double *W, size_t r, size_t m,
                       flapfe_aero_reduced **out) {
  *out = NULL;
  const size_t n = a->mo->ndof, ns = a->kind == FLAPFE_AERO_KIND_BE ? a->ns : 0;
  flapfe_aero_reduced *ra = flapfe_calloc(1, sizeof *ra);
  double *f = flapfe_calloc(n, sizeof(double));
  int bad = !ra || !f;
  if (!bad) {
    ra->a = a, ra->r = r, ra->m = m, ra->ns = ns;
    const int has_g = a->kind == FLAPFE_AERO_KIND_QS ||
                      (a->kind == FLAPFE_AERO_KIND_BE && (a->be.terms & FLAPFE_AERO_ADDED_MASS));
    for (int j = 0; j < 3 && has_g && !bad; ++j)
      if (!(bad = !(ra->g[j] = flapfe_calloc(m, sizeof(double))))) flapfe_project_columns(W, n, m, a->g[j], ra->g[j]);
    ra->be = a->kind == FLAPFE_AERO_KIND_BE &&
             (a->be.terms & (FLAPFE_AERO_TRANSLATIONAL | FLAPFE_AERO_ROTATIONAL));
    if (!bad && ra->be)
      bad = !(ra->rd = flapfe_calloc(ns, 2 * r * sizeof(double))) ||
            !(ra->ld3 = flapfe_calloc(ns, 3 * m * sizeof(double)));
  }
  if (bad) {
    free(f);
    flapfe_aero_reduced_free(ra);
    return flapfe_fail(FLAPFE_ENOMEM, "cannot allocate the reduced aerodynamic model");
  }
  for (size_t k = 0; ra->be && k < ns; ++k) {
    /* reads: heave and pitch of each basis vector */
    for (size_t j = 0; j < r; ++j)
      flapfe_strip_state(a, k, W + j * n, &ra->rd[2 * r * k + j], &ra->rd[2 * r * k + r + j]);
    /* loads of unit F, My, Mx */
    for (int c = 0; c < 3; ++c) {
      memset(f, 0, n * sizeof *f);
      flapfe_strip_load(a, k, c == 0, c == 1, c == 2, f);
      flapfe_project_columns(W, n, m, f, ra->ld3 + (3 * k + (size_t)c) * m);
    }
  }
  free(f);
  *out = ra;
  return FLAPFE_OK;
}

void flapfe_aero_reduced_linear(const flapfe_aero_reduced *ra, const flapfe_rigid_state *s,
                                double *fr) {
  if (!ra->g[0] || !s) return;
  double c[3];
  if (ra->a->kind == FLAPFE_AERO_KIND_QS) flapfe_qs_coefficients(ra->a, s, c);
  else flapfe_be_added_mass_coefficients(s, c);
  for (size_t i = 0; i < ra->m; ++i)
    fr[i] += c[0] * ra->g[0][i] + c[1] * ra->g[1][i] + c[2] * ra->g[2][i];
}

int flapfe_aero_reduced_nonlinear(const flapfe_aero_reduced *ra, const flapfe_rigid_state *s,
                                  const double *x, const double *xd, double *fr) {
  if (!ra->be) return FLAPFE_OK;
  const size_t r = ra->r, m = ra->m;
  double ub[3];
  flapfe_aero_body_stream(ra->a, s, ub);
  for (size_t k = 0; k < ra->ns; ++k) {
    const double *rh = ra->rd + 2 * r * k, *rp = rh + r;
    double hs[4] = {0, 0, 0, 0}, out[3];
    for (size_t j = 0; j < r; ++j) {
      hs[0] += rh[j] * x[j], hs[1] += rp[j] * x[j];
      hs[2] += rh[j] * xd[j], hs[3] += rp[j] * xd[j];
    }
    const int st = flapfe_be_strip(ra->a, s, ub, k, hs, out, NULL, NULL);
    if (st) return st;
    const double *l0 = ra->ld3 + 3 * k * m, *l1 = l0 + m, *l2 = l1 + m;
    for (size_t i = 0; i < m; ++i) fr[i] += out[0] * l0[i] + out[1] * l1[i] + out[2] * l2[i];
  }
  return FLAPFE_OK;
}
