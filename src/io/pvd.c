/* ParaView collections (.pvd): a time series of VTK files. */
#include <math.h>
#include <stdio.h>

#include "../core/core.h"
#include "flapfe/vtk.h"

int flapfe_write_pvd(size_t n, const double *times, const char *const *files, const char *path) {
  static const char fn[] = "flapfe_write_pvd";
  FLAPFE_CHECK_NULL(path, "path");
  if (n > 0 && (!times || !files))
    return flapfe__fail(FLAPFE_EINVAL, "%s: times and files must be given", fn);
  for (size_t k = 0; k < n; ++k) {
    if (!isfinite(times[k]))
      return flapfe__fail(FLAPFE_EINVAL, "%s: time %zu (%g) is not finite", fn, k, times[k]);
    if (!files[k] || !files[k][0])
      return flapfe__fail(FLAPFE_EINVAL, "%s: file %zu has no name", fn, k);
  }
  FILE *fp = fopen(path, "w");
  if (!fp) return flapfe__fail(FLAPFE_EIO, "%s: cannot open '%s' for writing", fn, path);
  fputs("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
        "  <Collection>\n", fp);
  for (size_t k = 0; k < n; ++k) {
    fprintf(fp, "    <DataSet timestep=\"%.9g\" part=\"0\" file=\"", times[k]);
    for (const char *c = files[k]; *c; ++c) /* an XML attribute: escape its markup */
      switch (*c) {
      case '"': fputs("&quot;", fp); break;
      case '&': fputs("&amp;", fp); break;
      case '<': fputs("&lt;", fp); break;
      case '>': fputs("&gt;", fp); break;
      default: fputc(*c, fp);
      }
    fputs("\"/>\n", fp);
  }
  fputs("  </Collection>\n</VTKFile>\n", fp);
  const int bad = ferror(fp);
  if (fclose(fp) != 0 || bad) return flapfe__fail(FLAPFE_EIO, "%s: writing '%s' failed", fn, path);
  return FLAPFE_OK;
}
