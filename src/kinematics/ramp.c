/*
 * A smooth start for any flap/pitch motion: the angles blended from zero by
 * the quintic s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = t / t_ramp in
 * [0, 1] (s, s' and s'' vanish at 0, s = 1 and s' = s'' = 0 at 1), so the
 * ramped motion and its first two derivatives are continuous and start from
 * rest. theta_r = s theta, theta_r' = s' theta + s theta', theta_r'' = s''
 * theta + 2 s' theta' + s theta''; beta likewise.
 */
#include <math.h>
#include <stdlib.h>

#include "../core/core.h"
#include "kinematics.h"

typedef struct ramp {
  const flapfe_kinematics *base;
  double tr;
} ramp;

static int ramp_fp(double t, flapfe_flap_pitch *o, void *user) {
  const ramp *r = user;
  flapfe_flap_pitch b;
  if (flapfe_kinematics_angles(r->base, t, &b)) return 1;
  double s = 1.0, sd = 0.0, sdd = 0.0;
  if (t <= 0.0) {
    s = 0.0;
  } else if (t < r->tr) {
    const double u = t / r->tr;
    s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
    sd = 30.0 * u * u * (1.0 - u) * (1.0 - u) / r->tr;
    sdd = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (r->tr * r->tr);
  }
  o->theta = s * b.theta;
  o->theta_dot = sd * b.theta + s * b.theta_dot;
  o->theta_ddot = sdd * b.theta + 2.0 * sd * b.theta_dot + s * b.theta_ddot;
  o->beta = s * b.beta;
  o->beta_dot = sd * b.beta + s * b.beta_dot;
  o->beta_ddot = sdd * b.beta + 2.0 * sd * b.beta_dot + s * b.beta_ddot;
  return 0;
}

int flapfe_kinematics_create_ramped(const flapfe_kinematics *base, double t_ramp,
                                    flapfe_kinematics **out) {
  static const char fn[] = "flapfe_kinematics_create_ramped";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(base, "base");
  if (!base->fp)
    return flapfe__fail(FLAPFE_EUNSUPPORTED, "%s: only flap/pitch motions can be ramped (the "
                       "base is a general rigid motion)", fn);
  if (base->mounted)
    return flapfe__fail(FLAPFE_EUNSUPPORTED, "%s: ramp the angles first, then mount the ramped "
                       "motion (the base is mounted)", fn);
  if (!(t_ramp > 0.0) || !isfinite(t_ramp))
    return flapfe__fail(FLAPFE_EINVAL, "%s: t_ramp = %g must be finite and > 0", fn, t_ramp);
  ramp *r = flapfe__calloc(1, sizeof *r);
  if (!r) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  r->base = base, r->tr = t_ramp;
  return flapfe__kinematics_make(ramp_fp, NULL, r, free, out);
}
