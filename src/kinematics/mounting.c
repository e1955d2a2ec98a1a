/*
 * Flap and pitch axes off the mesh's origin (doc/theory.md, section 15).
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
#include <string.h>

#include "../core/core.h"
#include "kinematics.h"

/* Axes farther than this from the mesh's origin are refused (kinematics.h). */
#define FLAPFE_MOUNT_MAX_OFFSET 1e3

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

static int passthrough(double t, flapfe_flap_pitch *o, void *user) {
  return flapfe_kinematics_angles(user, t, o) ? 1 : 0;
}

int flapfe_kinematics_create_mounted(const flapfe_kinematics *base, const flapfe_mounting *m,
                                     flapfe_kinematics **out) {
  static const char fn[] = "flapfe_kinematics_create_mounted";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(base, "base");
  FLAPFE_CHECK_NULL(m, "mounting");
  flapfe_mounting mm = FLAPFE_MOUNTING_INIT;
  int st = flapfe__options_take(&mm, sizeof mm, m, sizeof mm, fn, "mounting");
  if (st) return st;
  m = &mm;
  if (!base->fp)
    return flapfe__fail(FLAPFE_EUNSUPPORTED, "%s: only flap/pitch motions can be mounted (the base "
                       "is a general rigid motion: give it its origin's motion itself)", fn);
  if (base->mounted) return flapfe__fail(FLAPFE_EINVAL, "%s: the base is mounted already", fn);
  if (!flapfe__all_finite(m->flap_axis, 2) || !isfinite(m->pitch_axis_y))
    return flapfe__fail(FLAPFE_EINVAL, "%s: the axes' positions must be finite", fn);
  /* a hinge kilometres off the wing is a units mistake, not a wing */
  const double far = fmax(fabs(m->flap_axis[0]), fmax(fabs(m->flap_axis[1]), fabs(m->pitch_axis_y)));
  if (far > FLAPFE_MOUNT_MAX_OFFSET)
    return flapfe__fail(FLAPFE_EINVAL, "%s: an axis %g m from the mesh's origin (more than %g m: "
                        "coordinates are in metres)", fn, far, FLAPFE_MOUNT_MAX_OFFSET);
  st = flapfe__kinematics_make(passthrough, NULL, (void *)base, NULL, out);
  if (st) return st;
  (*out)->mounted = 1;
  (*out)->mount = *m;
  return FLAPFE_OK;
}

int flapfe_kinematics_hinge_point(const flapfe_kinematics *k, double t, double point[3]) {
  FLAPFE_CHECK_NULL(k, "kinematics");
  FLAPFE_CHECK_NULL(point, "point");
  if (!isfinite(t))
    return flapfe__fail(FLAPFE_EINVAL, "flapfe_kinematics_hinge_point: t = %g is not finite", t);
  if (!k->mounted) {
    point[0] = point[1] = point[2] = 0.0;
    return FLAPFE_OK;
  }
  flapfe_flap_pitch a;
  const int st = flapfe_kinematics_angles(k, t, &a);
  if (st) return st;
  flapfe__mount_hinge(&k->mount, &a, point);
  return FLAPFE_OK;
}

void flapfe_mounting_init(flapfe_mounting *m, size_t size) {
  const flapfe_mounting d = FLAPFE_MOUNTING_INIT;
  flapfe__options_init(m, size, &d, sizeof d);
}

int flapfe_kinematics_mounting(const flapfe_kinematics *k, flapfe_mounting *m) {
  static const char fn[] = "flapfe_kinematics_mounting";
  FLAPFE_CHECK_NULL(k, "kinematics");
  const int st = flapfe__output_check(m, sizeof *m, fn, "mounting");
  if (st) return st;
  if (!k->mounted) return flapfe__fail(FLAPFE_ESTATE, "%s: the motion is not mounted", fn);
  flapfe__output_put(m, &k->mount, sizeof k->mount);
  return FLAPFE_OK;
}
