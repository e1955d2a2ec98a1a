/*
 * Loads on the wing root (doc/theory.md, "Root loads"): the force and moment
 * the wing exerts on its clamped nodes, from the penalty reactions P q, and
 * the same from the force summation on the free wing, split into the
 * rigid-body inertia F_in, the part due to the deformation, the aerodynamic
 * and the host's external loads. Resultants are projections on the mesh's
 * six rigid-body modes about a reference point (virtual work), so slope DOFs
 * contribute their moments consistently.
 */
#include <string.h>

#include "../core/core.h"
#include "flapfe/aero.h"
#include "reduced_impl.h"

static void project(const flapfe_integrator *it, const double *f, double out[6]) {
  for (int k = 0; k < 6; ++k) {
    double s = 0.0;
    const double *r = it->rig + (size_t)k * it->n;
    for (size_t i = 0; i < it->n; ++i) s += f[i] * r[i];
    out[k] = s;
  }
}

int flapfe_integrator_root_loads(const flapfe_integrator *it, const double ref[3],
                                 flapfe_root_loads *L) {
  static const char fn[] = "flapfe_integrator_root_loads";
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(L, "loads");
  double hinge[3] = {0, 0, 0}; /* NULL: the flap hinge (the origin unless mounted) */
  if (!ref && it->kin) {
    const int sth = flapfe_kinematics_hinge_point(it->kin, it->t, hinge);
    if (sth) return sth;
  }
  const double *r0 = ref ? ref : hinge;
  if (!flapfe_all_finite(r0, 3)) return flapfe_fail(FLAPFE_EINVAL, "%s: ref not finite", fn);
  if (it->rom) return flapfe_reduced_root_loads(it, r0, L);
  const flapfe_model *mo = it->mo;
  const size_t n = it->n;
  flapfe_root_loads out;
  memset(&out, 0, sizeof out);
  flapfe_model_rigid_modes(it->mo, r0, it->rig);
  /* reactions: the wing pushes on its supports with P q */
  double *f = it->w3;
  for (size_t i = 0; i < n; ++i) f[i] = mo->dof_clamped[i] ? mo->penalty * it->q[i] : 0.0;
  project(it, f, out.total);
  const int parts[3] = {FLAPFE_PART_INERTIAL, FLAPFE_PART_AERO, FLAPFE_PART_EXTERNAL};
  double *dst[3] = {out.inertial, out.aero, out.external};
  for (int k = 0; k < 3; ++k) {
    const int st = flapfe_loads_part(it, parts[k], f);
    if (st) return st;
    project(it, f, dst[k]);
  }
  /* the part due to the deformation: -(M a + C v + (K_G + K_ww + K_wd) q) */
  flapfe_integ_mass_mv(it, it->a, f, 0);
  flapfe_integ_damping_mv(it, it->v, it->w1, 0);
  for (size_t i = 0; i < n; ++i) f[i] += it->w1[i];
  flapfe_integ_rotating_mv(it, it->q, it->w1);
  for (size_t i = 0; i < n; ++i) f[i] = -(f[i] + it->w1[i]);
  project(it, f, out.elastic);
  for (int k = 0; k < 6; ++k)
    out.summed[k] = out.inertial[k] + out.elastic[k] + out.aero[k] + out.external[k];
  *L = out;
  return FLAPFE_OK;
}

int flapfe_integrator_aero_loads(const flapfe_integrator *it, double *f, size_t len,
                                 double *strips, flapfe_aero_loads *out) {
  FLAPFE_CHECK_NULL(it, "integrator");
  if (!it->aero)
    return flapfe_fail(FLAPFE_ESTATE, "flapfe_integrator_aero_loads: the integrator has no "
                       "aerodynamic model");
  flapfe_reduced_sync((flapfe_integrator *)it); /* expands a reduced state (a cache) */
  return flapfe_aero_evaluate(it->aero, it->t, flapfe_integ_rotating(it) ? &it->state : NULL,
                              it->q, it->v, it->a, f, len, strips, out);
}
