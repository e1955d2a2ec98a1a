/*
 * Products with the matrices of the integrated equations
 *   (M + Ma) q'' + (C + Ca) q' + (K + P + K_rot + Ka) q = F,
 * with or without the load terms' constant matrices (Ma, Ca, Ka: `added`).
 * C = a M + b K + G is the structural and gyroscopic damping (damping.c).
 */
#include "integrator_impl.h"

void flapfe__integ_mass_mv(const flapfe_integrator *it, const double *x, double *y,
                          int added) {
  if (added && it->Mt) { /* M + Ma folded on the mass pattern */
    flapfe__csr_gemv(&it->mo->Ms, it->Mt, 1.0, x, 0.0, y);
    return;
  }
  flapfe__csr_matvec(&it->mo->Ms, x, y);
  if (added && it->Ma) flapfe__csr_gemv(&it->mo->pat, it->Ma, 1.0, x, 1.0, y);
}

void flapfe__integ_rotating_mv(const flapfe_integrator *it, const double *x, double *y) {
  const flapfe_model *mo = it->mo;
  if (!flapfe__integ_rotating(it)) {
    for (size_t i = 0; i < it->n; ++i) y[i] = 0.0;
    return;
  }
  flapfe__csr_gemv(&mo->pat, it->rop.Kg, 1.0, x, 0.0, y);
  flapfe__csr_gemv(&mo->pat, it->rop.Kww, 1.0, x, 1.0, y);
  flapfe__csr_gemv(&mo->pat, it->rop.Kwd, 1.0, x, 1.0, y);
}

void flapfe__integ_stiffness_mv(const flapfe_integrator *it, const double *x, double *y,
                               int added) {
  const flapfe_model *mo = it->mo;
  flapfe__model_stiffness_mv(mo, x, y);
  if (flapfe__integ_rotating(it)) {
    flapfe__csr_gemv(&mo->pat, it->rop.Kg, 1.0, x, 1.0, y);
    flapfe__csr_gemv(&mo->pat, it->rop.Kww, 1.0, x, 1.0, y);
    flapfe__csr_gemv(&mo->pat, it->rop.Kwd, 1.0, x, 1.0, y);
  }
  if (added && it->Ka) flapfe__csr_gemv(&mo->pat, it->Ka, 1.0, x, 1.0, y);
}
