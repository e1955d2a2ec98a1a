/*
 * Damping of the integrated equations: Rayleigh structural damping
 * C_s = a M + b K (K the free elastic stiffness: the clamp penalty is not a
 * material), the gyroscopic (Coriolis) matrix G of the rotating frame, and
 * the load terms' constant damping Ca (aerodynamic damping).
 */
#include <math.h>
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

int flapfe_rayleigh_from_ratios(double f1, double z1, double f2, double z2, double *a,
                                double *b) {
  static const char fn[] = "flapfe_rayleigh_from_ratios";
  FLAPFE_CHECK_NULL(a, "a");
  FLAPFE_CHECK_NULL(b, "b");
  if (!(f1 > 0) || !(f2 > 0) || f1 == f2 || !isfinite(f1) || !isfinite(f2))
    return flapfe__fail(FLAPFE_EINVAL, "%s: need finite f1 != f2 > 0 (got %g, %g)", fn, f1, f2);
  if (!isfinite(z1) || !isfinite(z2))
    return flapfe__fail(FLAPFE_EINVAL, "%s: the damping ratios must be finite (got %g, %g)", fn,
                        z1, z2);
  /* zeta = a/(2 w) + b w/2, w = 2 pi f: two equations in a, b. */
  const double w1 = 2 * FLAPFE_PI * f1, w2 = 2 * FLAPFE_PI * f2;
  *b = 2.0 * (z2 * w2 - z1 * w1) / (w2 * w2 - w1 * w1);
  *a = 2.0 * z1 * w1 - *b * w1 * w1;
  return FLAPFE_OK;
}

/* y = (a M + b K + G [+ Ca]) x; scratch w4. */
void flapfe__integ_damping_mv(const flapfe_integrator *it, const double *x, double *y,
                             int added) {
  const flapfe_model *mo = it->mo;
  memset(y, 0, it->n * sizeof *y);
  if (it->o.rayleigh_mass != 0.0) flapfe__csr_gemv(&mo->Ms, mo->Ms.val, it->o.rayleigh_mass, x, 1.0, y);
  if (it->o.rayleigh_stiff != 0.0) {
    flapfe__model_k_mv(mo, x, it->opw);
    for (size_t i = 0; i < it->n; ++i) y[i] += it->o.rayleigh_stiff * it->opw[i];
  }
  if (flapfe__integ_rotating(it) && it->o.gyroscopic)
    flapfe__csr_gemv(&mo->pat, it->rop.G, 1.0, x, 1.0, y);
  if (added && it->Ca) flapfe__csr_gemv(&mo->pat, it->Ca, 1.0, x, 1.0, y);
}
