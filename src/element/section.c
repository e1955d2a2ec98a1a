/* A, B, D of one homogeneous layer (paper Eq. 6, integrated in closed form). */
#include "element.h"

void flapfe__section_from_q(const double q[9], double h, double z0,
                           double A[9], double B[9], double D[9]) {
  /* z from z0 - h/2 to z0 + h/2: int dz = h, int z dz = h z0,
   * int z^2 dz = h^3/12 + h z0^2. */
  const double a = h, b = h * z0, d = h * h * h / 12.0 + h * z0 * z0;
  for (int i = 0; i < 9; ++i) {
    if (A) A[i] = a * q[i];
    if (B) B[i] = b * q[i];
    if (D) D[i] = d * q[i];
  }
}
