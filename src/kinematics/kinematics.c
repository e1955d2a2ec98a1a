/*
 * Kinematics handle: evaluation of host callbacks, conversion of flap/pitch
 * angles to body-axis rates, quaternions, and the finite-difference check.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "kinematics.h"

int flapfe__kinematics_make(flapfe_flap_pitch_fn fp, flapfe_rigid_fn rigid,
                           void *user, flapfe_destroy_fn destroy,
                           flapfe_kinematics **out) {
  flapfe_kinematics *k = flapfe__calloc(1, sizeof *k);
  if (!k) {
    if (destroy) destroy(user);
    return flapfe__fail(FLAPFE_ENOMEM, "kinematics: allocation failed");
  }
  k->fp = fp, k->rigid = rigid, k->user = user, k->destroy = destroy;
  *out = k;
  return FLAPFE_OK;
}

int flapfe_kinematics_create_flap_pitch(flapfe_flap_pitch_fn fn, void *user,
                                        flapfe_destroy_fn destroy,
                                        flapfe_kinematics **out) {
  if (!out || !fn) {
    if (out) *out = NULL;
    if (destroy) destroy(user);
    return flapfe__fail(FLAPFE_EINVAL, "flapfe_kinematics_create_flap_pitch: %s is NULL",
                       out ? "fn" : "out");
  }
  *out = NULL;
  return flapfe__kinematics_make(fn, NULL, user, destroy, out);
}

int flapfe_kinematics_create_rigid(flapfe_rigid_fn fn, void *user,
                                   flapfe_destroy_fn destroy, flapfe_kinematics **out) {
  if (!out || !fn) {
    if (out) *out = NULL;
    if (destroy) destroy(user);
    return flapfe__fail(FLAPFE_EINVAL, "flapfe_kinematics_create_rigid: %s is NULL",
                       out ? "fn" : "out");
  }
  *out = NULL;
  return flapfe__kinematics_make(NULL, fn, user, destroy, out);
}

void flapfe_kinematics_free(flapfe_kinematics *k) {
  if (!k) return;
  if (k->destroy) k->destroy(k->user);
  flapfe__free(k);
}

void flapfe__rotation_axis_angle(const double n[3], double a, double R[9]) {
  const double c = cos(a), s = sin(a), v = 1.0 - c;
  R[0] = c + n[0] * n[0] * v;
  R[1] = n[1] * n[0] * v + n[2] * s;
  R[2] = n[2] * n[0] * v - n[1] * s;
  R[3] = n[0] * n[1] * v - n[2] * s;
  R[4] = c + n[1] * n[1] * v;
  R[5] = n[2] * n[1] * v + n[0] * s;
  R[6] = n[0] * n[2] * v + n[1] * s;
  R[7] = n[1] * n[2] * v - n[0] * s;
  R[8] = c + n[2] * n[2] * v;
}

static void quat_to_matrix(const double q[4], double R[9]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0] = 1 - 2 * (y * y + z * z), R[3] = 2 * (x * y - w * z), R[6] = 2 * (x * z + w * y);
  R[1] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[7] = 2 * (y * z - w * x);
  R[2] = 2 * (x * z - w * y), R[5] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}

/* R = R_Y(theta) R_X(beta) and the body rates that follow from it. */
static void from_angles(const flapfe_flap_pitch *a, flapfe_rigid_state *s) {
  const double ct = cos(a->theta), st = sin(a->theta);
  const double cb = cos(a->beta), sb = sin(a->beta);
  /* R_Y = [ct 0 st; 0 1 0; -st 0 ct], R_X = [1 0 0; 0 cb -sb; 0 sb cb] */
  s->R[0] = ct, s->R[1] = 0, s->R[2] = -st;
  s->R[3] = st * sb, s->R[4] = cb, s->R[5] = ct * sb;
  s->R[6] = st * cb, s->R[7] = -sb, s->R[8] = ct * cb;
  /* omega_B = R_X^T (theta' e_Y) + beta' e_X */
  s->omega[0] = a->beta_dot;
  s->omega[1] = a->theta_dot * cb;
  s->omega[2] = -a->theta_dot * sb;
  s->omega_dot[0] = a->beta_ddot;
  s->omega_dot[1] = a->theta_ddot * cb - a->theta_dot * a->beta_dot * sb;
  s->omega_dot[2] = -a->theta_ddot * sb - a->theta_dot * a->beta_dot * cb;
  s->a0[0] = s->a0[1] = s->a0[2] = 0.0;
  s->v0[0] = s->v0[1] = s->v0[2] = 0.0;
  s->use_quat = 0;
}

int flapfe_kinematics_angles(const flapfe_kinematics *k, double t,
                             flapfe_flap_pitch *out) {
  static const char fn[] = "flapfe_kinematics_angles";
  FLAPFE_CHECK_NULL(k, "kinematics");
  FLAPFE_CHECK_NULL(out, "out");
  if (!k->fp)
    return flapfe__fail(FLAPFE_ESTATE, "%s: not a flap/pitch motion", fn);
  flapfe_flap_pitch a;
  memset(&a, 0, sizeof a);
  const int r = k->fp(t, &a, k->user);
  if (r != 0)
    return flapfe__fail(FLAPFE_ECALLBACK, "%s: callback returned %d at t = %g", fn, r, t);
  if (!flapfe__all_finite(&a.theta, 6))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the motion law (a host callback, a table or "
                       "a built-in law) gave a non-finite angle or rate at t = %g", fn, t);
  *out = a;
  return FLAPFE_OK;
}

int flapfe_kinematics_eval(const flapfe_kinematics *k, double t,
                           flapfe_rigid_state *out) {
  static const char fn[] = "flapfe_kinematics_eval";
  FLAPFE_CHECK_NULL(k, "kinematics");
  FLAPFE_CHECK_NULL(out, "out");
  if (!isfinite(t)) return flapfe__fail(FLAPFE_EINVAL, "%s: t = %g is not finite", fn, t);
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  if (k->fp) {
    flapfe_flap_pitch a;
    const int st = flapfe_kinematics_angles(k, t, &a);
    if (st) return st;
    from_angles(&a, &s);
    if (k->mounted) flapfe__mount_apply(&k->mount, &a, &s);
  } else {
    s.R[0] = s.R[4] = s.R[8] = 1.0;
    const int r = k->rigid(t, &s, k->user);
    if (r != 0)
      return flapfe__fail(FLAPFE_ECALLBACK, "%s: callback returned %d at t = %g", fn, r, t);
    if (s.use_quat) {
      if (!flapfe__all_finite(s.quat, 4))
        return flapfe__fail(FLAPFE_ENONFINITE, "%s: non-finite quaternion at t = %g", fn, t);
      const double nq = sqrt(s.quat[0] * s.quat[0] + s.quat[1] * s.quat[1] +
                             s.quat[2] * s.quat[2] + s.quat[3] * s.quat[3]);
      if (fabs(nq - 1.0) > 1e-6)
        return flapfe__fail(FLAPFE_ECALLBACK, "%s: the callback gave a quaternion of norm %.9g "
                           "(not 1) at t = %g", fn, nq, t);
      quat_to_matrix(s.quat, s.R);
    } else if (flapfe__all_finite(s.R, 9)) { /* a matrix: it must be a rotation */
      double err, det;
      flapfe__rotation_check(s.R, &err, &det);
      if (!(err <= 1e-6) || !(det > 0.0))
        return flapfe__fail(FLAPFE_ECALLBACK, "%s: the callback gave an R that is not a "
                            "rotation at t = %g (|R^T R - I| = %.3g, det %.6g)", fn, t, err, det);
    }
  }
  if (!flapfe__all_finite(s.R, 9) || !flapfe__all_finite(s.omega, 3) ||
      !flapfe__all_finite(s.omega_dot, 3) || !flapfe__all_finite(s.a0, 3) ||
      !flapfe__all_finite(s.v0, 3))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the motion is not finite at t = %g", fn, t);
  *out = s;
  return FLAPFE_OK;
}

int flapfe_kinematics_check(const flapfe_kinematics *k, double t, double h,
                            double *omega_err, double *omega_dot_err) {
  static const char fn[] = "flapfe_kinematics_check";
  FLAPFE_CHECK_NULL(k, "kinematics");
  if (!(h > 0.0) || !isfinite(h))
    return flapfe__fail(FLAPFE_EINVAL, "%s: step h = %g must be finite and > 0", fn, h);
  flapfe_rigid_state s0, sp, sm;
  int st;
  if ((st = flapfe_kinematics_eval(k, t, &s0)) || (st = flapfe_kinematics_eval(k, t + h, &sp)) ||
      (st = flapfe_kinematics_eval(k, t - h, &sm)))
    return st;
  /* W = R^T dR/dt is skew with axial vector omega (body axes). */
  double W[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int l = 0; l < 3; ++l) s += s0.R[l + 3 * i] * (sp.R[l + 3 * j] - sm.R[l + 3 * j]);
      W[i + 3 * j] = s / (2.0 * h);
    }
  const double wfd[3] = {0.5 * (W[2 + 3 * 1] - W[1 + 3 * 2]), 0.5 * (W[0 + 3 * 2] - W[2 + 3 * 0]),
                         0.5 * (W[1 + 3 * 0] - W[0 + 3 * 1])};
  double ew = 0.0, ed = 0.0, nw = 0.0, nd = 0.0;
  for (int i = 0; i < 3; ++i) {
    ew = fmax(ew, fabs(wfd[i] - s0.omega[i]));
    ed = fmax(ed, fabs((sp.omega[i] - sm.omega[i]) / (2.0 * h) - s0.omega_dot[i]));
    nw = fmax(nw, fabs(s0.omega[i]));
    nd = fmax(nd, fabs(s0.omega_dot[i]));
  }
  if (omega_err) *omega_err = ew / fmax(nw, 1e-12);
  if (omega_dot_err) *omega_dot_err = ed / fmax(nd, 1e-12);
  return FLAPFE_OK;
}
