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

/* Dickinson's sin(2.13 alpha - 7.20 deg) and cos(2.04 alpha - 9.82 deg) as
 * their Taylor series about alpha = pi/4 to s^23, s = alpha - pi/4, for
 * alpha in [0, pi/2] (where the strips' alpha = atan2(|U_n|, |U_c|) lies):
 * c_n = a^n / n! sin(phi + n pi / 2) (cos for the second), a = 2.13, phi =
 * 2.13 pi/4 - 7.20 deg (2.04, 9.82 deg); the first term left out is below
 * 2e-18 there, the evaluation's rounding below 1e-15 (tests/test_air.c
 * checks the fits against the trigonometric forms). Evaluated by Estrin's
 * scheme, whose products are independent: the strip loop spent a quarter of
 * the reduced step in the two library calls this replaces. */
static const double dickinson_sin[24] = {
    0.9997224302180006, 0.05018229909559055, -2.267820346828023,
    -0.03794534546113099, 0.8574061776270048, 0.008607711891129978,
    -0.1296655362425319, -0.0009298173352111381, 0.010504992346048982,
    5.8590114834992135e-05, -0.0005295566641643291, -2.4165226544990653e-06,
    1.820110325490261e-05, 7.027898481535393e-08, -4.537175019624596e-07,
    -1.5183272676610903e-09, 8.576962227722845e-09, 2.532536389945072e-11,
    -1.2716607820573782e-10, -3.3596094583460783e-13, 1.5182625795042415e-12,
    3.629098131326287e-15, -1.4909535707690026e-14, -3.253923974706876e-17,
};
static const double dickinson_cos[24] = {
    0.1395187612396737, -2.0200476327836805, -0.2903106383875137,
    1.4011050380987609, 0.10067972939278985, -0.2915419363275901,
    -0.01396629206136782, 0.028887641005259496, 0.0010378950186176496,
    -0.0016697056501039991, -4.799226566087956e-05, 6.316951848611639e-05,
    1.5130652482902768e-06, -1.6851683854603982e-06, -3.459765020486165e-08,
    3.339522263300948e-08, 5.999232545523018e-10, -5.109469062850453e-10,
    -8.158956261911311e-12, 6.217417091215916e-12, 8.935345363044774e-14,
    -6.160572134953374e-14, -8.048773433516906e-16, 5.066766204905523e-16,
};

static double estrin24(const double c[24], double s) {
  const double s2 = s * s, s4 = s2 * s2, s8 = s4 * s4, s16 = s8 * s8;
  double q[12], r[6], t[3];
  for (int j = 0; j < 12; ++j) q[j] = c[2 * j] + c[2 * j + 1] * s;
  for (int j = 0; j < 6; ++j) r[j] = q[2 * j] + q[2 * j + 1] * s2;
  for (int j = 0; j < 3; ++j) t[j] = r[2 * j] + r[2 * j + 1] * s4;
  return (t[0] + t[1] * s8) + t[2] * s16;
}

static int fit_eval(int fit, double alpha, double *cl, double *cd) {
  const double deg = alpha * 180.0 / FLAPFE_PI, rad = FLAPFE_PI / 180.0;
  switch (fit) {
  case FLAPFE_FIT_DICKINSON:
    if (alpha >= 0.0 && alpha <= 0.5 * FLAPFE_PI) {
      const double s = alpha - 0.25 * FLAPFE_PI;
      *cl = 0.225 + 1.58 * estrin24(dickinson_sin, s);
      *cd = 1.92 - 1.55 * estrin24(dickinson_cos, s);
      return FLAPFE_OK;
    }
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
