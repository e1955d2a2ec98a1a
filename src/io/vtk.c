/* Legacy-VTK output of the mesh with displacement fields, for ParaView. */
#include <stdio.h>
#include <stdlib.h>

#include "../core/core.h"
#include "../assembly/assembly.h"
#include "flapfe/integrator.h"
#include "flapfe/aero.h"
#include "flapfe/vtk.h"

int flapfe_model_write_vtk(const flapfe_model *mo, size_t n_fields, const char *const *names,
                           const double *const *fields, const char *path) {
  static const char fn[] = "flapfe_model_write_vtk";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(path, "path");
  if (n_fields > 0 && (!names || !fields))
    return flapfe__fail(FLAPFE_EINVAL, "%s: names and fields must be given", fn);
  for (size_t f = 0; f < n_fields; ++f) {
    if (!names[f] || !fields[f] || !names[f][0])
      return flapfe__fail(FLAPFE_EINVAL, "%s: field %zu has no name or data", fn, f);
    for (const char *c = names[f]; *c; ++c)
      if (*c == ' ' || *c == '\t' || *c == '\n')
        return flapfe__fail(FLAPFE_EINVAL, "%s: field name '%s' contains white space",
                           fn, names[f]);
    if (!flapfe__all_finite(fields[f], flapfe_model_dof_count(mo)))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: field '%s' is not finite", fn, names[f]);
  }
  const flapfe_mesh *m = mo->mesh;
  FILE *fp = fopen(path, "w");
  if (!fp) return flapfe__fail(FLAPFE_EIO, "%s: cannot open '%s' for writing", fn, path);
  fprintf(fp, "# vtk DataFile Version 3.0\nlibflapfe mesh\nASCII\n"
              "DATASET UNSTRUCTURED_GRID\nPOINTS %zu double\n", m->nn);
  for (size_t i = 0; i < m->nn; ++i)
    fprintf(fp, "%.17g %.17g 0\n", m->xy[2 * i], m->xy[2 * i + 1]);
  fprintf(fp, "CELLS %zu %zu\n", m->ne, 5 * m->ne);
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    fprintf(fp, "4 %zu %zu %zu %zu\n", c[0], c[1], c[2], c[3]);
  }
  fprintf(fp, "CELL_TYPES %zu\n", m->ne);
  for (size_t e = 0; e < m->ne; ++e) fputs("9\n", fp); /* VTK_QUAD */
  /* each element's section (0, 1, ...: the material map of a multi-material
   * wing) as cell data */
  fprintf(fp, "CELL_DATA %zu\nSCALARS section int 1\nLOOKUP_TABLE default\n", m->ne);
  for (size_t e = 0; e < m->ne; ++e) fprintf(fp, "%zu\n", m->sec[e]);
  if (n_fields > 0) fprintf(fp, "POINT_DATA %zu\n", m->nn);
  for (size_t f = 0; f < n_fields; ++f) {
    fprintf(fp, "VECTORS %s double\n", names[f]);
    for (size_t i = 0; i < m->nn; ++i) {
      const double *q = fields[f] + flapfe__model_gdof(mo, i, 0);
      fprintf(fp, "%.9g %.9g %.9g\n", q[0], q[1], q[2]);
    }
  }
  const int bad = ferror(fp);
  if (fclose(fp) != 0 || bad)
    return flapfe__fail(FLAPFE_EIO, "%s: writing '%s' failed", fn, path);
  return FLAPFE_OK;
}

int flapfe_integrator_write_vtk(const flapfe_integrator *it, const char *path) {
  static const char fn[] = "flapfe_integrator_write_vtk";
  FLAPFE_CHECK_NULL(it, "integrator");
  const flapfe_model *mo = flapfe_integrator_model(it);
  const flapfe_aero *aero = flapfe_integrator_aero(it);
  const flapfe_mesh *m = mo->mesh;
  const size_t n = flapfe_model_dof_count(mo);
  const char *names[3] = {"displacement", "velocity", "aero_pressure"};
  /* q, v of the state, then the load and the pressure of the air */
  double *q = flapfe__calloc(2 * n, sizeof(double));
  double *f = aero ? flapfe__calloc(n, sizeof(double)) : NULL;
  double *p = aero ? flapfe__calloc(n, sizeof(double)) : NULL;
  double *area = aero ? flapfe__calloc(m->nn, sizeof(double)) : NULL;
  int st = (!q || (aero && (!f || !p || !area)))
               ? flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn)
               : FLAPFE_OK;
  if (!st) st = flapfe_integrator_state(it, q, q + n, NULL, n);
  const double *fields[3] = {q, q + n, NULL};
  if (!st && !aero) st = flapfe_model_write_vtk(mo, 2, names, fields, path);
  /* the aerodynamic pressure, lumped at the nodes: the consistent normal
   * load over the node's share of the area (exact for a uniform pressure),
   * written as the w component of a third field */
  flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
  if (!st && aero && !(st = flapfe_integrator_aero_loads(it, f, n, NULL, &al))) {
    for (size_t e = 0; e < m->ne; ++e) {
      double a, b;
      flapfe__mesh_elem_size(m, e, &a, &b);
      for (int k = 0; k < 4; ++k) area[m->conn[4 * e + (size_t)k]] += 0.25 * a * b;
    }
    for (size_t k = 0; k < m->nn; ++k) {
      const size_t g = flapfe__model_gdof(mo, k, 0);
      p[g + 2] = f[g + 2] / area[k];
    }
    fields[2] = p;
    st = flapfe_model_write_vtk(mo, 3, names, fields, path);
  }
  flapfe__free(q), flapfe__free(f), flapfe__free(p), flapfe__free(area);
  return st;
}
