/*
 * The geometry of a mounted motion (doc/theory.md, section 15), pure
 * functions for kinematics.c (the state) and mounting.c (the hinge point).
 * With P = (0, y_p, 0) on the pitch axis and F = (x_f, y_f, 0) on the flap
 * axis, a material point X goes to F + R_Y(theta) [P - F + R_X(beta) (X - P)]
 * = R X + o, o = F + R_Y u, u = (P - F) - R_X P. With R_X P = y_p (0, cb, sb):
 *   u   = (-x_f, y_p - y_f - y_p cb, -y_p sb),
 *   u'  = y_p beta' (0, sb, -cb),
 *   u'' = y_p (0, cb beta'^2 + sb beta'', sb beta'^2 - cb beta''),
 *   o'  = R_Y' u + R_Y u',  o'' = R_Y'' u + 2 R_Y' u' + R_Y u'',
 * and the state's v0 = R^T o', a0 = R^T o''. The hinge point F in body axes
 * is R^T (F - o) = -R_X^T u.
 */
#include <math.h>

#include "kinematics.h"

/* y = A x for a column-major 3 x 3 A; yt = A^T x */
static void mv(const double A[9], const double x[3], double y[3]) {
  for (int i = 0; i < 3; ++i) y[i] = A[i] * x[0] + A[i + 3] * x[1] + A[i + 6] * x[2];
}
static void mtv(const double A[9], const double x[3], double y[3]) {
  for (int i = 0; i < 3; ++i) y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
}

static void u_of(const flapfe_mounting *m, const flapfe_flap_pitch *a, double u[3], double ud[3],
                 double udd[3]) {
  const double yp = m->pitch_axis_y, cb = cos(a->beta), sb = sin(a->beta);
  const double bd = a->beta_dot, bdd = a->beta_ddot;
  u[0] = -m->flap_axis[0], u[1] = yp - m->flap_axis[1] - yp * cb, u[2] = -yp * sb;
  ud[0] = 0.0, ud[1] = yp * bd * sb, ud[2] = -yp * bd * cb;
  udd[0] = 0.0, udd[1] = yp * (cb * bd * bd + sb * bdd), udd[2] = yp * (sb * bd * bd - cb * bdd);
}

void flapfe__mount_apply(const flapfe_mounting *m, const flapfe_flap_pitch *a,
                        flapfe_rigid_state *s) {
  double u[3], ud[3], udd[3];
  u_of(m, a, u, ud, udd);
  const double ct = cos(a->theta), st = sin(a->theta), td = a->theta_dot, tdd = a->theta_ddot;
  /* R_Y and its derivatives, column-major */
  const double RY[9] = {ct, 0, -st, 0, 1, 0, st, 0, ct};
  const double D1[9] = {-st, 0, -ct, 0, 0, 0, ct, 0, -st};  /* dR_Y/dtheta */
  const double D2[9] = {-ct, 0, st, 0, 0, 0, -st, 0, -ct};  /* d2R_Y/dtheta2 */
  double a1[3], a2[3], a3[3], b1[3], b2[3], b3[3], od[3], odd[3];
  mv(D1, u, a1), mv(RY, ud, a2);
  for (int i = 0; i < 3; ++i) od[i] = td * a1[i] + a2[i];
  mv(D2, u, b1), mv(D1, ud, b2), mv(RY, udd, b3);
  mv(D1, u, a3);
  for (int i = 0; i < 3; ++i)
    odd[i] = td * td * b1[i] + tdd * a3[i] + 2.0 * td * b2[i] + b3[i];
  mtv(s->R, od, s->v0);
  mtv(s->R, odd, s->a0);
}

void flapfe__mount_hinge(const flapfe_mounting *m, const flapfe_flap_pitch *a, double point[3]) {
  double u[3], ud[3], udd[3];
  u_of(m, a, u, ud, udd);
  const double cb = cos(a->beta), sb = sin(a->beta);
  /* -R_X^T u, R_X = [1 0 0; 0 cb -sb; 0 sb cb] */
  point[0] = -u[0];
  point[1] = -(cb * u[1] + sb * u[2]);
  point[2] = -(-sb * u[1] + cb * u[2]);
}

