/*
 * Quasi-steady coefficient fits of flapping-wing aerodynamics (alpha in
 * degrees inside the fits, as published):
 *  - Dickinson, Lehmann & Sane, Science 284 (1999):
 *    C_L = 0.225 + 1.58 sin(2.13 alpha - 7.20), C_D = 1.92 - 1.55 cos(2.04 alpha - 9.82);
 *  - Wang, Birch & Dickinson, J. Exp. Biol. 207 (2004):
 *    C_L = 1.2 sin 2 alpha, C_D = 1.4 - cos 2 alpha.
 */
#include <math.h>

#include "../core/core.h"
#include "aero_impl.h"

static int fit_eval(int fit, double alpha, double *cl, double *cd) {
  const double deg = alpha * 180.0 / FLAPFE_PI, rad = FLAPFE_PI / 180.0;
  switch (fit) {
  case FLAPFE_FIT_DICKINSON:
    *cl = 0.225 + 1.58 * sin((2.13 * deg - 7.20) * rad);
    *cd = 1.92 - 1.55 * cos((2.04 * deg - 9.82) * rad);
    return FLAPFE_OK;
  case FLAPFE_FIT_WANG:
    *cl = 1.2 * sin(2.0 * alpha);
    *cd = 1.4 - cos(2.0 * alpha);
    return FLAPFE_OK;
  default:
    return FLAPFE_EINVAL;
  }
}

int flapfe_aero_fit_coefficients(flapfe_aero_fit fit, double alpha, double *cl, double *cd) {
  static const char fn[] = "flapfe_aero_fit_coefficients";
  FLAPFE_CHECK_NULL(cl, "cl");
  FLAPFE_CHECK_NULL(cd, "cd");
  if (!isfinite(alpha)) return flapfe__fail(FLAPFE_EINVAL, "%s: alpha = %g", fn, alpha);
  if (fit_eval(fit, alpha, cl, cd))
    return flapfe__fail(FLAPFE_EINVAL, "%s: fit %d is not a built-in fit", fn, fit);
  return FLAPFE_OK;
}

int flapfe__aero_coefficients(const flapfe_aero *a, double alpha, double *cl, double *cd) {
  if (a->be.fit != FLAPFE_FIT_HOST) return fit_eval(a->be.fit, alpha, cl, cd);
  if (a->be.cl(alpha, cl, a->be.fit_user) || a->be.cd(alpha, cd, a->be.fit_user))
    return flapfe__fail(FLAPFE_ECALLBACK, "the host coefficient callback failed at alpha = %g",
                       alpha);
  if (!isfinite(*cl) || !isfinite(*cd))
    return flapfe__fail(FLAPFE_ENONFINITE,
                       "the host coefficient callback returned a non-finite value at alpha = %g",
                       alpha);
  return FLAPFE_OK;
}
