/* Kinematics, private: the handle and rotation helpers. Beside assembly. */
#ifndef FLAPFE_KINEMATICS_PRIV_H
#define FLAPFE_KINEMATICS_PRIV_H

#include "flapfe/kinematics.h"

struct flapfe_kinematics {
  flapfe_flap_pitch_fn fp;
  flapfe_rigid_fn rigid;
  void *user;
  flapfe_destroy_fn destroy;
  int mounted;            /* mounting.c: fp is the base's, mount applies */
  flapfe_mounting mount;
};

/* mounting.c: the origin's motion of a mounted flap/pitch motion, added to
 * the state made from the angles (v0, a0), and the hinge point in body axes. */
void flapfe__mount_apply(const flapfe_mounting *m, const flapfe_flap_pitch *a,
                        flapfe_rigid_state *s);
void flapfe__mount_hinge(const flapfe_mounting *m, const flapfe_flap_pitch *a, double point[3]);

/* mounting.c: the mounting of k, NULL if it is not mounted (a query that
 * sets no error, for the layers above) */
const flapfe_mounting *flapfe__kinematics_mount_of(const flapfe_kinematics *k);

int flapfe__kinematics_make(flapfe_flap_pitch_fn fp, flapfe_rigid_fn rigid,
                           void *user, flapfe_destroy_fn destroy,
                           flapfe_kinematics **out);

/* R = exp(angle [axis x]) for a unit axis (Rodrigues), column-major. */
void flapfe__rotation_axis_angle(const double axis[3], double angle, double R[9]);

#endif
