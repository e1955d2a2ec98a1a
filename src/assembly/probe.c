/* Point probes: the displacement field at any (x, y) from the shape functions. */
#include <math.h>

#include "../core/core.h"
#include "assembly.h"
#include "flapfe/probe.h"

int flapfe_model_probe(const flapfe_model *mo, const double *q, double x, double y,
                       double out[3]) {
  static const char fn[] = "flapfe_model_probe";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(q, "q");
  FLAPFE_CHECK_NULL(out, "out");
  if (!isfinite(x) || !isfinite(y))
    return flapfe__fail(FLAPFE_EINVAL, "%s: point (%g, %g) is not finite", fn, x, y);
  const flapfe_mesh *m = mo->mesh;
  const double tol = 1e-9 * fmax(m->bbox[1] - m->bbox[0], m->bbox[3] - m->bbox[2]);
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    const double x0 = m->xy[2 * c[0]], y0 = m->xy[2 * c[0] + 1];
    double a, b;
    flapfe__mesh_elem_size(m, e, &a, &b);
    if (x < x0 - tol || x > x0 + a + tol || y < y0 - tol || y > y0 + b + tol) continue;
    const double s = fmin(fmax((x - x0) / a, 0.0), 1.0), t = fmin(fmax((y - y0) / b, 0.0), 1.0);
    flapfe_bfs_point p;
    flapfe__bfs_eval(a, b, s, t, &p);
    size_t dof[24];
    flapfe__model_elem_dofs(mo, e, dof);
    out[0] = out[1] = out[2] = 0.0;
    for (int k = 0; k < 4; ++k) {
      out[0] += p.nu[k] * q[dof[6 * k]];
      out[1] += p.nu[k] * q[dof[6 * k + 1]];
    }
    for (int f = 0; f < 16; ++f) out[2] += p.nw[f] * q[dof[flapfe__bfs_wdof(f)]];
    return FLAPFE_OK;
  }
  return flapfe__fail(FLAPFE_ERANGE, "%s: point (%g, %g) lies on no element", fn, x, y);
}
