/*
 * The six prestress patterns of the dynamic stiffening, in one table used by
 * the combination (rotating.c), the strip method and the membrane method
 * (stiffening.c) alike.
 *
 * The in-plane body force b = -rho h (a0 + w' x X + w x (w x X)), X = (x, y, 0),
 * is linear in six kinematic coefficients c_k. Per unit coefficient and per
 * unit rho h its components are b_x = cx0 + cx1 x + cx2 y, b_y = cy0 + cy1 x +
 * cy2 y:
 *   k   c_k                 b_x     b_y
 *   1   a0_x                -1      0
 *   2   a0_y                0       -1
 *   3   w'_z                y       -x
 *   4   w_y^2 + w_z^2       x       0
 *   5   w_x^2 + w_z^2       0       y
 *   6   w_x w_y             -y      -x
 * (the terms of w x (w x X) = w (w . X) - |w|^2 X and of w' x X in the plane).
 */
#include "assembly.h"

const flapfe_prestress_pattern flapfe_prestress[FLAPFE_NPRESTRESS] = {
    {{-1, 0, 0}, {0, 0, 0}},  {{0, 0, 0}, {-1, 0, 0}}, {{0, 0, 1}, {0, -1, 0}},
    {{0, 1, 0}, {0, 0, 0}},   {{0, 0, 0}, {0, 0, 1}},  {{0, 0, -1}, {0, -1, 0}}};

void flapfe__prestress_coefficients(const flapfe_rigid_state *s, double c[FLAPFE_NPRESTRESS]) {
  const double *w = s->omega;
  c[0] = s->a0[0];
  c[1] = s->a0[1];
  c[2] = s->omega_dot[2];
  c[3] = w[1] * w[1] + w[2] * w[2];
  c[4] = w[0] * w[0] + w[2] * w[2];
  c[5] = w[0] * w[1];
}
