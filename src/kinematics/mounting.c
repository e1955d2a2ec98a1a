/*
 * Flap and pitch axes off the mesh's origin (doc/theory.md, section 15): the
 * mounted motion, its hinge point and its mounting; the geometry is in
 * mount_geometry.c.
 */
#include <math.h>
#include <string.h>

#include "../core/core.h"
#include "kinematics.h"

/* Axes farther than this from the mesh's origin are refused (kinematics.h). */
#define FLAPFE_MOUNT_MAX_OFFSET 1e3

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

const flapfe_mounting *flapfe__kinematics_mount_of(const flapfe_kinematics *k) {
  return k && k->mounted ? &k->mount : NULL;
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
