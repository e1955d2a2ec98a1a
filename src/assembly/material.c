/* Material handles and per-layer A, B, D sections. */
#include <math.h>
#include <string.h>
#include <stdlib.h>

#include "../core/core.h"
#include "assembly.h"

static int check_positive(const char *fn, const char *name, double v) {
  if (!isfinite(v))
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: %s = %g is not finite", fn, name,
                       v);
  if (v <= 0.0)
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: %s = %g must be > 0", fn, name,
                       v);
  return FLAPFE_OK;
}

static int make(const char *fn, double E1, double E2, double nu12, double G12, double rho,
                flapfe_material **out) {
  const double nu21 = nu12 * E2 / E1, den = 1.0 - nu12 * nu21;
  const double q[9] = {E1 / den, nu12 * E2 / den, 0, nu12 * E2 / den, E2 / den, 0, 0, 0, G12};
  /* derived stiffness must be finite too (E near DBL_MAX overflows Q) */
  if (!flapfe__all_finite(q, 9))
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: the plane-stress stiffness Q overflows "
                       "(E1 = %g, E2 = %g, nu12 = %g)", fn, E1, E2, nu12);
  flapfe_material *m = flapfe__calloc(1, sizeof *m);
  if (!m) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  m->E1 = E1, m->E2 = E2, m->nu12 = nu12, m->G12 = G12, m->rho = rho;
  memcpy(m->q, q, sizeof q);
  *out = m;
  return FLAPFE_OK;
}

int flapfe_material_create_isotropic(double E, double nu, double rho,
                                     flapfe_material **out) {
  static const char fn[] = "flapfe_material_create_isotropic";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  int st;
  if ((st = check_positive(fn, "E", E)) || (st = check_positive(fn, "rho", rho)))
    return st;
  if (!isfinite(nu))
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: nu = %g is not finite", fn, nu);
  if (!(nu > -1.0 && nu < 0.5))
    return flapfe__fail(FLAPFE_EMATERIAL,
                       "%s: nu = %g outside the admissible range (-1, 0.5)", fn,
                       nu);
  return make(fn, E, E, nu, E / (2.0 * (1.0 + nu)), rho, out);
}

int flapfe_material_create_orthotropic(double E1, double E2, double nu12,
                                       double G12, double rho,
                                       flapfe_material **out) {
  static const char fn[] = "flapfe_material_create_orthotropic";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  int st;
  if ((st = check_positive(fn, "E1", E1)) || (st = check_positive(fn, "E2", E2)) ||
      (st = check_positive(fn, "G12", G12)) ||
      (st = check_positive(fn, "rho", rho)))
    return st;
  if (!isfinite(nu12))
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: nu12 = %g is not finite", fn,
                       nu12);
  /* Q is positive definite iff E1, E2, G12 > 0 and nu12 nu21 < 1. */
  if (!(nu12 * nu12 * E2 / E1 < 1.0))
    return flapfe__fail(FLAPFE_EMATERIAL,
                       "%s: nu12 = %g gives nu12*nu21 = %g >= 1: Q is not "
                       "positive definite (need |nu12| < sqrt(E1/E2) = %g)",
                       fn, nu12, nu12 * nu12 * E2 / E1, sqrt(E1 / E2));
  return make(fn, E1, E2, nu12, G12, rho, out);
}

void flapfe_material_free(flapfe_material *mat) { flapfe__free(mat); }

int flapfe_material_q(const flapfe_material *mat, double q[9]) {
  FLAPFE_CHECK_NULL(mat, "mat");
  FLAPFE_CHECK_NULL(q, "q");
  for (int i = 0; i < 9; ++i) q[i] = mat->q[i];
  return FLAPFE_OK;
}

int flapfe_material_density(const flapfe_material *mat, double *rho) {
  FLAPFE_CHECK_NULL(mat, "mat");
  FLAPFE_CHECK_NULL(rho, "rho");
  *rho = mat->rho;
  return FLAPFE_OK;
}

int flapfe_section_abd(const flapfe_material *mat, double h, double offset,
                       double A[9], double B[9], double D[9], double *rho_h) {
  static const char fn[] = "flapfe_section_abd";
  FLAPFE_CHECK_NULL(mat, "mat");
  int st = check_positive(fn, "h", h);
  if (st) return st;
  if (!isfinite(offset))
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: offset = %g is not finite", fn,
                       offset);
  double a[9], b[9], d[9];
  flapfe__section_from_q(mat->q, h, offset, a, b, d);
  if (!flapfe__all_finite(a, 9) || !flapfe__all_finite(b, 9) || !flapfe__all_finite(d, 9) ||
      !isfinite(mat->rho * h))
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: the section overflows (h = %g, offset = %g)", fn,
                       h, offset);
  memcpy(A, a, sizeof a), memcpy(B, b, sizeof b), memcpy(D, d, sizeof d);
  if (rho_h) *rho_h = mat->rho * h;
  return FLAPFE_OK;
}
