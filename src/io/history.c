/* CSV time histories of an integrator: probe displacements and root loads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "../assembly/assembly.h"
#include "flapfe/integrator.h"
#include "flapfe/history.h"
#include "flapfe/probe.h"

struct flapfe_history {
  FILE *fp;
  const flapfe_integrator *it;
  const flapfe_model *mo; /* not exposed by the integrator: kept from create */
  size_t np;
  double *xy, ref[3], *q;
  size_t n;
};

int flapfe_history_close(flapfe_history *h) {
  if (!h) return FLAPFE_OK;
  int st = FLAPFE_OK;
  if (h->fp && (ferror(h->fp) | fclose(h->fp)))
    st = flapfe__fail(FLAPFE_EIO, "flapfe_history_close: flushing the history file failed");
  h->fp = NULL;
  flapfe__free(h->xy);
  flapfe__free(h->q);
  flapfe__free(h);
  return st;
}

void flapfe_history_free(flapfe_history *h) { (void)flapfe_history_close(h); }

int flapfe_history_create(const flapfe_integrator *it, size_t np, const double *xy,
                          const double ref[3], const char *path, flapfe_history **out) {
  static const char fn[] = "flapfe_history_create";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(path, "path");
  FLAPFE_CHECK_NULL(it, "integ");
  if (np > 0 && !xy) return flapfe__fail(FLAPFE_EINVAL, "%s: probes_xy is NULL", fn);
  if (np > 10000) return flapfe__fail(FLAPFE_EINVAL, "%s: %zu probes is too many", fn, np);
  if ((np && !flapfe__all_finite(xy, 2 * np)) || (ref && !flapfe__all_finite(ref, 3)))
    return flapfe__fail(FLAPFE_EINVAL, "%s: a probe or the reference point is not finite", fn);
  const flapfe_model *mo = flapfe_integrator_model(it);
  flapfe_history *h = flapfe__calloc(1, sizeof *h);
  if (!h) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  h->it = it, h->mo = mo, h->np = np, h->n = flapfe_model_dof_count(mo);
  h->xy = flapfe__calloc(2 * np + 1, sizeof(double));
  h->q = flapfe__calloc(h->n, sizeof(double));
  if (!h->xy || !h->q) {
    flapfe_history_free(h);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  if (np) memcpy(h->xy, xy, 2 * np * sizeof(double));
  if (ref) memcpy(h->ref, ref, sizeof h->ref);
  /* every probe must lie on the wing: check now, not at the first record */
  for (size_t k = 0; k < np; ++k) {
    double d[3];
    const int st = flapfe_model_probe(mo, h->q, xy[2 * k], xy[2 * k + 1], d);
    if (st) {
      flapfe_history_free(h);
      return st;
    }
  }
  h->fp = fopen(path, "w");
  if (!h->fp) {
    flapfe_history_free(h);
    return flapfe__fail(FLAPFE_EIO, "%s: cannot open '%s' for writing", fn, path);
  }
  fputs("t", h->fp);
  for (size_t k = 0; k < np; ++k)
    fprintf(h->fp, ",u%zu,v%zu,w%zu", k + 1, k + 1, k + 1);
  fputs(",root_Fx,root_Fy,root_Fz,root_Mx,root_My,root_Mz\n", h->fp);
  if (ferror(h->fp)) {
    flapfe_history_free(h);
    return flapfe__fail(FLAPFE_EIO, "%s: writing '%s' failed", fn, path);
  }
  *out = h;
  return FLAPFE_OK;
}

int flapfe_history_record(flapfe_history *h) {
  static const char fn[] = "flapfe_history_record";
  FLAPFE_CHECK_NULL(h, "history");
  int st = flapfe_integrator_state(h->it, h->q, NULL, NULL, h->n);
  if (st) return st;
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  if ((st = flapfe_integrator_root_loads(h->it, h->ref, &L))) return st;
  fprintf(h->fp, "%.10g", flapfe_integrator_time(h->it));
  for (size_t k = 0; k < h->np; ++k) {
    double d[3];
    if ((st = flapfe_model_probe(h->mo, h->q, h->xy[2 * k], h->xy[2 * k + 1], d))) return st;
    fprintf(h->fp, ",%.10g,%.10g,%.10g", d[0], d[1], d[2]);
  }
  for (int c = 0; c < 6; ++c) fprintf(h->fp, ",%.10g", L.total[c]);
  fputc('\n', h->fp);
  if (ferror(h->fp)) return flapfe__fail(FLAPFE_EIO, "%s: writing the history failed", fn);
  return FLAPFE_OK;
}
