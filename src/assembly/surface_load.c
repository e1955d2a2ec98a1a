/*
 * Consistent nodal loads of a uniform traction or a uniform acceleration
 * field: f = int N^T p dA (p in N/m^2) or f = int rho h N^T g dA (g in m/s^2,
 * e.g. gravity), for hosts that add their own loads to the integrator; and
 * the rigid-body modes that take the resultants of such loads.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"

int flapfe_model_uniform_load(const flapfe_model *mo, const double p[3], int per_mass,
                              double *f, size_t len) {
  static const char fn[] = "flapfe_model_uniform_load";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(p, "p");
  FLAPFE_CHECK_NULL(f, "f");
  if (len < mo->ndof)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, mo->ndof);
  if (per_mass != 0 && per_mass != 1)
    return flapfe__fail(FLAPFE_EINVAL, "%s: per_mass = %d must be 0 or 1", fn, per_mass);
  if (!flapfe__all_finite(p, 3))
    return flapfe__fail(FLAPFE_EINVAL, "%s: p = (%g, %g, %g) is not finite", fn, p[0], p[1], p[2]);
  const flapfe_mesh *m = mo->mesh;
  const flapfe_gauss *rule = &mo->rule;
  memset(f, 0, mo->ndof * sizeof *f);
  size_t dof[24];
  for (size_t e = 0; e < m->ne; ++e) {
    double a, b;
    flapfe__mesh_elem_size(m, e, &a, &b);
    const double scale = 0.25 * a * b * (per_mass ? m->secs[m->sec[e]].rho_h : 1.0);
    flapfe__model_elem_dofs(mo, e, dof);
    for (unsigned gi = 0; gi < rule->n; ++gi)
      for (unsigned gj = 0; gj < rule->n; ++gj) {
        flapfe_bfs_point pt;
        flapfe__bfs_eval(a, b, 0.5 * (rule->x[gi] + 1.0), 0.5 * (rule->x[gj] + 1.0), &pt);
        const double wt = rule->w[gi] * rule->w[gj] * scale;
        for (int k = 0; k < 4; ++k) {
          f[dof[6 * k]] += wt * pt.nu[k] * p[0];
          f[dof[6 * k + 1]] += wt * pt.nu[k] * p[1];
        }
        for (int g = 0; g < 16; ++g) f[dof[flapfe__bfs_wdof(g)]] += wt * pt.nw[g] * p[2];
      }
  }
  return FLAPFE_OK;
}

/* Node k's position relative to the reference point r0 (the mid-plane is z = 0). */
static void node_offset(const flapfe_mesh *m, size_t k, const double r0[3], double d[3]) {
  d[0] = m->xy[2 * k] - r0[0], d[1] = m->xy[2 * k + 1] - r0[1], d[2] = -r0[2];
}

/* Unit translations along x, y, z and small rotations about x, y, z through
 * r0, as DOF vectors (column k at rig + k n). */
void flapfe__model_rigid_modes(const flapfe_model *mo, const double r0[3], double *rig) {
  const size_t n = mo->ndof;
  const flapfe_mesh *m = mo->mesh;
  memset(rig, 0, 6 * n * sizeof(double));
  for (size_t k = 0; k < m->nn; ++k) {
    double off[3];
    node_offset(m, k, r0, off);
    const double dx = off[0], dy = off[1], dz = off[2];
    const size_t g = flapfe__model_gdof(mo, k, 0);
    double *t;
    for (int d = 0; d < 3; ++d) rig[d * n + g + (size_t)d] = 1.0; /* translations */
    t = rig + 3 * n + g; /* about x: (0, -dz, dy), w_y = 1 */
    t[1] = -dz, t[2] = dy, t[4] = 1.0;
    t = rig + 4 * n + g; /* about y: (dz, 0, -dx), w_x = -1 */
    t[0] = dz, t[2] = -dx, t[3] = -1.0;
    t = rig + 5 * n + g; /* about z: (-dy, dx, 0) */
    t[0] = -dy, t[1] = dx;
  }
}


int flapfe_model_resultants(const flapfe_model *mo, const double *f, const double ref[3],
                            double out[6]) {
  static const char fn[] = "flapfe_model_resultants";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(f, "f");
  FLAPFE_CHECK_NULL(out, "out");
  const double zero[3] = {0, 0, 0};
  const double *r0 = ref ? ref : zero;
  if (!flapfe__all_finite(r0, 3)) return flapfe__fail(FLAPFE_EINVAL, "%s: ref is not finite", fn);
  if (!flapfe__all_finite(f, mo->ndof))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: f is not finite", fn);
  const flapfe_mesh *m = mo->mesh;
  double r[6] = {0, 0, 0, 0, 0, 0};
  /* the rigid modes of flapfe__model_rigid_modes, node by node */
  for (size_t k = 0; k < m->nn; ++k) {
    const double *q = f + flapfe__model_gdof(mo, k, 0);
    double off[3];
    node_offset(m, k, r0, off);
    const double dx = off[0], dy = off[1], dz = off[2];
    r[0] += q[0], r[1] += q[1], r[2] += q[2];
    r[3] += -dz * q[1] + dy * q[2] + q[4];
    r[4] += dz * q[0] - dx * q[2] - q[3];
    r[5] += -dy * q[0] + dx * q[1];
  }
  memcpy(out, r, sizeof r);
  return FLAPFE_OK;
}

static int cmp_pair(const void *p, const void *q) {
  const size_t *a = p, *b = q;
  if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
  return (a[1] > b[1]) - (a[1] < b[1]);
}

int flapfe_model_edge_load(const flapfe_model *mo, flapfe_axis axis, double value, double tol,
                           const double p[3], double *f, size_t len) {
  static const char fn[] = "flapfe_model_edge_load";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(p, "p");
  FLAPFE_CHECK_NULL(f, "f");
  if (axis != FLAPFE_AXIS_X && axis != FLAPFE_AXIS_Y)
    return flapfe__fail(FLAPFE_EINVAL, "%s: axis %d is neither x (0) nor y (1)", fn, (int)axis);
  if (!isfinite(value) || !isfinite(tol) || tol < 0.0)
    return flapfe__fail(FLAPFE_EINVAL, "%s: value = %g and tol = %g must be finite, tol >= 0",
                        fn, value, tol);
  if (len < mo->ndof)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, mo->ndof);
  if (!flapfe__all_finite(p, 3))
    return flapfe__fail(FLAPFE_EINVAL, "%s: p = (%g, %g, %g) is not finite", fn, p[0], p[1], p[2]);
  const flapfe_mesh *m = mo->mesh;
  const int c = (int)axis; /* the coordinate fixed on the line */
  /* the element edges on the line, each once: node pairs, the node with the
   * smaller running coordinate first, sorted and made unique */
  size_t *pairs = flapfe__calloc(4 * m->ne + 1, 2 * sizeof(size_t)), np = 0;
  if (!pairs) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  /* the four edges in the direction of increasing running coordinate
   * (normalised corner order: 0 at the element's lower left, counter-clockwise) */
  static const int E[4][2] = {{0, 1}, {1, 2}, {3, 2}, {0, 3}};
  for (size_t e = 0; e < m->ne; ++e)
    for (int k = 0; k < 4; ++k) {
      const size_t i = m->conn[4 * e + (size_t)E[k][0]], j = m->conn[4 * e + (size_t)E[k][1]];
      if (fabs(m->xy[2 * i + (size_t)c] - value) <= tol &&
          fabs(m->xy[2 * j + (size_t)c] - value) <= tol) {
        pairs[2 * np] = i, pairs[2 * np + 1] = j;
        ++np;
      }
    }
  if (np == 0) {
    flapfe__free(pairs);
    return flapfe__fail(FLAPFE_EINVAL, "%s: no element edge lies on %c = %g within tolerance %g",
                        fn, axis == FLAPFE_AXIS_X ? 'x' : 'y', value, tol);
  }
  qsort(pairs, np, 2 * sizeof(size_t), cmp_pair);
  memset(f, 0, mo->ndof * sizeof *f);
  /* the slope DOF along the edge: w_y on a line x = value, w_x on y = value */
  const int slope = axis == FLAPFE_AXIS_X ? 4 : 3;
  for (size_t k = 0; k < np; ++k) {
    if (k && pairs[2 * k] == pairs[2 * k - 2] && pairs[2 * k + 1] == pairs[2 * k - 1]) continue;
    const size_t i = pairs[2 * k], j = pairs[2 * k + 1];
    const double l = m->xy[2 * j + (size_t)!c] - m->xy[2 * i + (size_t)!c];
    /* u, v linear along the edge; w cubic Hermite in the running
     * coordinate s: int H = l/2 at each end, int G = +l^2/12 at the start
     * and -l^2/12 at the end */
    for (int d = 0; d < 3; ++d) {
      f[flapfe__model_gdof(mo, i, d)] += 0.5 * l * p[d];
      f[flapfe__model_gdof(mo, j, d)] += 0.5 * l * p[d];
    }
    f[flapfe__model_gdof(mo, i, slope)] += l * l / 12.0 * p[2];
    f[flapfe__model_gdof(mo, j, slope)] -= l * l / 12.0 * p[2];
  }
  flapfe__free(pairs);
  return FLAPFE_OK;
}
