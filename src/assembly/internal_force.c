/*
 * The plate's elastic internal force for the model's geometry
 * (doc/theory.md, "Large deflections"): linear, f = K q; von Karman,
 * f = K q + f_nl(q), the assembled K's product and the sum of the element
 * kernels' non-linear parts (src/element/bfs_vonkarman.c) at the elements'
 * DOFs, with the consistent tangent K + K_nl on the node-pair pattern.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"

int flapfe__model_internal_nl(const flapfe_model *mo, const double *q, double *f, double *kt,
                              double *energy) {
  return flapfe__model_internal_nlv(mo, q, NULL, 0.0, 1.0, f, kt, energy);
}

int flapfe__model_internal_nlv(const flapfe_model *mo, const double *q, const double *v,
                               double bdamp, double mscale, double *f, double *kt,
                               double *energy) {
  const size_t n = mo->ndof, nk = mo->pat.ptr[n];
  if (f) memset(f, 0, n * sizeof(double));
  if (kt) memset(kt, 0, nk * sizeof(double));
  if (energy) *energy = 0.0;
  if (mo->opts.geometry == FLAPFE_GEOMETRY_LINEAR) return FLAPFE_OK;
  const flapfe_mesh *m = mo->mesh;
  const int damped = v && bdamp != 0.0;
  double U = 0.0;
  for (size_t e = 0; e < m->ne; ++e) {
    double a, b, qe[24], fe[24], ke[576], ve[24], ue = 0.0;
    size_t dof[24];
    flapfe__mesh_elem_size(m, e, &a, &b);
    flapfe__model_elem_dofs(mo, e, dof);
    for (int i = 0; i < 24; ++i) qe[i] = q[dof[i]];
    const flapfe_section *s = &m->secs[m->sec[e]];
    if (f && damped)
      for (int i = 0; i < 24; ++i) ve[i] = v[dof[i]];
    flapfe__bfs_vonkarman_nlv(a, b, s->A, s->B, s->D, &mo->rule, 1, qe, damped ? ve : NULL,
                              bdamp, mscale, &ue, f ? fe : NULL, kt ? ke : NULL);
    U += ue;
    if (f)
      for (int i = 0; i < 24; ++i) f[dof[i]] += fe[i];
    if (kt)
      for (int j = 0; j < 24; ++j)
        for (int i = 0; i < 24; ++i) kt[flapfe__pattern_at(mo, e, i, j)] += ke[i + 24 * j];
  }
  if (energy) *energy = U;
  if (!isfinite(U))
    return flapfe__fail(FLAPFE_ENONFINITE, "internal force: the strain energy %g is not "
                        "finite (a displacement is not finite or too large)", U);
  return FLAPFE_OK;
}

int flapfe__model_viscous_nl(const flapfe_model *mo, const double *q, const double *v,
                             double *f) {
  const size_t n = mo->ndof;
  memset(f, 0, n * sizeof(double));
  if (mo->opts.geometry == FLAPFE_GEOMETRY_LINEAR) return FLAPFE_OK;
  const flapfe_mesh *m = mo->mesh;
  for (size_t e = 0; e < m->ne; ++e) {
    double a, b, qe[24], ve[24], fv[24];
    size_t dof[24];
    flapfe__mesh_elem_size(m, e, &a, &b);
    flapfe__model_elem_dofs(mo, e, dof);
    for (int i = 0; i < 24; ++i) qe[i] = q[dof[i]], ve[i] = v[dof[i]];
    const flapfe_section *s = &m->secs[m->sec[e]];
    flapfe__bfs_vonkarman_viscous_nl(a, b, s->A, s->B, &mo->rule, 1, qe, ve, fv);
    for (int i = 0; i < 24; ++i) f[dof[i]] += fv[i];
  }
  return FLAPFE_OK;
}

int flapfe__model_internal(const flapfe_model *mo, const double *q, double *f, double *kt,
                           double *energy) {
  const size_t n = mo->ndof, nk = mo->pat.ptr[n];
  double U = 0.0;
  /* the linear part is the assembled K, the rest the element kernels' */
  int st = flapfe__model_internal_nl(mo, q, f, kt, energy ? &U : NULL);
  if (st) return st;
  if (f) flapfe__csr_gemv(&mo->pat, mo->Kv, 1.0, q, 1.0, f); /* f_nl + K q */
  if (energy) { /* 1/2 q.K q + U_nl */
    double *kq = flapfe__calloc(n, sizeof(double));
    if (!kq) return flapfe__fail(FLAPFE_ENOMEM, "internal force: allocation failed");
    flapfe__model_k_mv(mo, q, kq);
    *energy = 0.5 * flapfe__dot(q, kq, n) + U;
    flapfe__free(kq);
  }
  if (kt)
    for (size_t p = 0; p < nk; ++p) kt[p] += mo->Kv[p];
  if (energy && !isfinite(*energy))
    return flapfe__fail(FLAPFE_ENONFINITE, "internal force: the strain energy %g is not "
                        "finite (a displacement is not finite or too large)", *energy);
  return FLAPFE_OK;
}

int flapfe_model_internal_force(const flapfe_model *mo, const double *q, double *f, size_t len,
                                double *energy) {
  static const char fn[] = "flapfe_model_internal_force";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(q, "q");
  FLAPFE_CHECK_NULL(f, "f");
  if (!mo->assembled)
    return flapfe__fail(FLAPFE_ESTATE, "%s: the model is not assembled (flapfe_model_assemble)",
                        fn);
  if (len < mo->ndof)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu is less than the %zu DOFs", fn, len,
                        mo->ndof);
  for (size_t i = 0; i < mo->ndof; ++i)
    if (!isfinite(q[i]))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: q[%zu] = %g is not finite", fn, i, q[i]);
  double *y = flapfe__calloc(mo->ndof, sizeof(double));
  if (!y) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  double U = 0.0;
  const int st = flapfe__model_internal(mo, q, y, NULL, &U);
  if (st == FLAPFE_OK) {
    memcpy(f, y, mo->ndof * sizeof(double));
    if (energy) *energy = U;
  }
  flapfe__free(y);
  return st;
}

int flapfe_model_damping_force(const flapfe_model *mo, double a, double b, const double *q,
                               const double *v, double *f, size_t len) {
  static const char fn[] = "flapfe_model_damping_force";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(q, "q");
  FLAPFE_CHECK_NULL(v, "v");
  FLAPFE_CHECK_NULL(f, "f");
  if (!mo->assembled)
    return flapfe__fail(FLAPFE_ESTATE, "%s: the model is not assembled (flapfe_model_assemble)",
                        fn);
  if (len < mo->ndof)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu is less than the %zu DOFs", fn, len,
                        mo->ndof);
  if (!(a >= 0.0) || !(b >= 0.0) || !isfinite(a) || !isfinite(b))
    return flapfe__fail(FLAPFE_EINVAL, "%s: the Rayleigh coefficients must be finite and >= 0 "
                        "(got %g, %g)", fn, a, b);
  for (size_t i = 0; i < mo->ndof; ++i)
    if (!isfinite(q[i]) || !isfinite(v[i]))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: q[%zu] = %g or v[%zu] = %g is not finite", fn,
                          i, q[i], i, v[i]);
  const size_t n = mo->ndof;
  double *y = flapfe__calloc(2 * n, sizeof(double));
  if (!y) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  double *w = y + n;
  int st = flapfe__model_viscous_nl(mo, q, v, y); /* (K_mat(q) - K) v */
  if (!st) {
    for (size_t i = 0; i < n; ++i) y[i] *= b;
    flapfe__model_k_mv(mo, v, w);
    for (size_t i = 0; i < n; ++i) y[i] += b * w[i];
    flapfe__csr_gemv(&mo->Ms, mo->Ms.val, a, v, 1.0, y);
    if (!flapfe__all_finite(y, n))
      st = flapfe__fail(FLAPFE_ENONFINITE, "%s: the force is not finite", fn);
  }
  if (!st) memcpy(f, y, n * sizeof(double));
  flapfe__free(y);
  return st;
}
