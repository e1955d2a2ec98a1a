/* Mass properties of the undeformed wing, by the model's quadrature. */
#include <math.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"
#include "flapfe/wing.h"

int flapfe_model_mass_properties(const flapfe_model *mo, const double ref[3],
                                 flapfe_mass_properties *out) {
  static const char fn[] = "flapfe_model_mass_properties";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(out, "out");
  const double zero[3] = {0, 0, 0};
  const double *r0 = ref ? ref : zero;
  if (!flapfe__all_finite(r0, 3)) return flapfe__fail(FLAPFE_EINVAL, "%s: ref is not finite", fn);
  const flapfe_mesh *m = mo->mesh;
  double mass = 0.0, s[3] = {0, 0, 0}, J[9] = {0};
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    const double x0 = m->xy[2 * c[0]], y0 = m->xy[2 * c[0] + 1], rh = m->secs[m->sec[e]].rho_h;
    double a, b;
    flapfe__mesh_elem_size(m, e, &a, &b);
    for (unsigned i = 0; i < mo->rule.n; ++i)
      for (unsigned j = 0; j < mo->rule.n; ++j) {
        const double wt = 0.25 * a * b * mo->rule.w[i] * mo->rule.w[j] * rh;
        const double X[3] = {x0 + 0.5 * (mo->rule.x[i] + 1.0) * a,
                             y0 + 0.5 * (mo->rule.x[j] + 1.0) * b, 0.0};
        const double r[3] = {X[0] - r0[0], X[1] - r0[1], X[2] - r0[2]};
        const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        mass += wt;
        for (int k = 0; k < 3; ++k) s[k] += wt * X[k];
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) J[p + 3 * q] += wt * ((p == q ? r2 : 0.0) - r[p] * r[q]);
      }
  }
  if (!(mass > 0.0) || !isfinite(mass))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the mass %g is not positive and finite", fn, mass);
  out->mass = mass;
  for (int k = 0; k < 3; ++k) out->com[k] = s[k] / mass;
  memcpy(out->inertia, J, sizeof J);
  return FLAPFE_OK;
}
