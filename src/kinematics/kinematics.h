/* Kinematics, private: the handle and rotation helpers. Beside assembly. */
#ifndef FLAPFE_KINEMATICS_PRIV_H
#define FLAPFE_KINEMATICS_PRIV_H

#include "flapfe/kinematics.h"

struct flapfe_kinematics {
  flapfe_flap_pitch_fn fp;
  flapfe_rigid_fn rigid;
  void *user;
  flapfe_destroy_fn destroy;
};

int flapfe_kinematics_make(flapfe_flap_pitch_fn fp, flapfe_rigid_fn rigid,
                           void *user, flapfe_destroy_fn destroy,
                           flapfe_kinematics **out);

/* R = exp(angle [axis x]) for a unit axis (Rodrigues), column-major. */
void flapfe_rotation_axis_angle(const double axis[3], double angle, double R[9]);

#endif
