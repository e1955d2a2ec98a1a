/* Modal solver handle: workspace, dispatch to a back end, results. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "solver.h"

/* Problems this small go to dsbgvx even when ARPACK is available. */
#define FLAPFE_ARPACK_MIN_DOF 400
/* The band and dense paths need an nf x nf workspace: refuse beyond this. */
#define FLAPFE_DENSE_WORKSPACE_MAX_DOF 20000

void flapfe_modal_options_init(flapfe_modal_options *o) {
  if (!o) return;
  const flapfe_modal_options d = FLAPFE_MODAL_OPTIONS_INIT;
  *o = d;
}

void flapfe_modal_free(flapfe_modal *md) {
  if (!md) return;
  free(md->free_idx);
  free(md->lambda);
  free(md->phi);
  free(md->t1);
  free(md->t2);
  flapfe_band_free(&md->Kr);
  flapfe_band_free(&md->Mr);
  free(md->q);
  free(md->z);
  free(md->w);
  free(md->work);
  free(md->Kd);
  free(md->Md);
  free(md->iwork);
  free(md->ifail);
  flapfe_band_free(&md->A);
  free(md->v);
  free(md->workd);
  free(md->workl);
  free(md->resid);
  free(md->d);
  free(md->select);
  free(md);
}

static int alloc_lapack(flapfe_modal *md, int dense) {
  const size_t nf = md->nf;
  if (flapfe_band_alloc(&md->Kr, nf, md->model->kd) ||
      flapfe_band_alloc(&md->Mr, nf, md->model->kd))
    return -1;
  md->w = flapfe_calloc(nf, sizeof(double));
  md->iwork = flapfe_calloc(nf, 5 * sizeof(int));
  md->ifail = flapfe_calloc(nf, sizeof(int));
  if (!md->w || !md->iwork || !md->ifail) return -1;
  if (dense) {
    md->Kd = flapfe_calloc(nf, nf * sizeof(double));
    md->Md = flapfe_calloc(nf, nf * sizeof(double));
    md->lwork = 8 * nf + 64 * nf; /* >= 8n; extra for blocked reductions */
    md->work = flapfe_calloc(md->lwork, sizeof(double));
    return (!md->Kd || !md->Md || !md->work) ? -1 : 0;
  }
  md->q = flapfe_calloc(nf, nf * sizeof(double));
  md->work = flapfe_calloc(nf, 7 * sizeof(double));
  return (!md->q || !md->work) ? -1 : 0;
}

int flapfe_modal_create(const flapfe_model *mo, const flapfe_modal_options *opts,
                        flapfe_modal **out) {
  static const char fn[] = "flapfe_modal_create";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(mo, "model");
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  if (opts) {
    if (opts->struct_size < 2 * sizeof(size_t) || opts->struct_size > sizeof o)
      return flapfe_fail(FLAPFE_EINVAL,
                         "%s: opts->struct_size = %zu is not a known size "
                         "(expected %zu)",
                         fn, opts->struct_size, sizeof o);
    memcpy(&o, opts, opts->struct_size);
    o.struct_size = sizeof o;
  }
  if (o.method < FLAPFE_EIG_AUTO || o.method > FLAPFE_EIG_LAPACK_DENSE)
    return flapfe_fail(FLAPFE_EINVAL, "%s: unknown method %d", fn, o.method);
  if (o.use_shift && !isfinite(o.shift))
    return flapfe_fail(FLAPFE_EINVAL, "%s: shift = %g is not finite", fn, o.shift);
  if (!isfinite(o.tol) || o.tol < 0.0)
    return flapfe_fail(FLAPFE_EINVAL, "%s: tol = %g must be finite and >= 0", fn,
                       o.tol);
  if (o.max_iter < 1 || o.max_iter > 1000000)
    return flapfe_fail(FLAPFE_EINVAL, "%s: max_iter = %zu outside 1..1e6", fn,
                       o.max_iter);
  size_t nf = 0;
  for (size_t i = 0; i < mo->ndof; ++i) nf += !mo->dof_clamped[i];
  if (o.n_modes < 1 || o.n_modes > nf)
    return flapfe_fail(FLAPFE_EINVAL, "%s: n_modes = %zu outside 1..%zu (free DOFs)",
                       fn, o.n_modes, nf);
  int method = o.method;
  if (method == FLAPFE_EIG_AUTO)
    method = (flapfe_modal_arpack_available() && nf >= FLAPFE_ARPACK_MIN_DOF &&
              nf > 2 * o.n_modes + 20)
                 ? FLAPFE_EIG_ARPACK
                 : FLAPFE_EIG_LAPACK_BAND;
  if (method == FLAPFE_EIG_ARPACK && !flapfe_modal_arpack_available())
    return flapfe_fail(FLAPFE_EUNSUPPORTED,
                       "%s: this build has no ARPACK (FLAPFE_EIG_ARPACK)", fn);
  if (method == FLAPFE_EIG_ARPACK && o.n_modes + 1 >= nf)
    return flapfe_fail(FLAPFE_EINVAL,
                       "%s: ARPACK needs n_modes < free DOFs - 1 (%zu, %zu)", fn,
                       o.n_modes, nf);
  if (method != FLAPFE_EIG_ARPACK && nf > FLAPFE_DENSE_WORKSPACE_MAX_DOF)
    return flapfe_fail(FLAPFE_EUNSUPPORTED,
                       "%s: %zu free DOFs need an n x n workspace (%.1f GB) on the "
                       "LAPACK path; use FLAPFE_EIG_ARPACK",
                       fn, nf, 8e-9 * (double)nf * (double)nf);
  flapfe_modal *md = flapfe_calloc(1, sizeof *md);
  if (!md) return flapfe_fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  md->model = mo, md->opts = o, md->method = method;
  md->n = mo->ndof, md->nf = nf, md->k = o.n_modes;
  md->free_idx = flapfe_calloc(nf, sizeof(size_t));
  md->lambda = flapfe_calloc(md->k, sizeof(double));
  md->phi = flapfe_calloc(md->n, md->k * sizeof(double));
  md->t1 = flapfe_calloc(md->n, sizeof(double));
  md->t2 = flapfe_calloc(md->n, sizeof(double));
  md->z = flapfe_calloc(nf, md->k * sizeof(double));
  int bad = !md->free_idx || !md->lambda || !md->phi || !md->t1 || !md->t2 || !md->z;
  if (!bad) {
    size_t r = 0;
    for (size_t i = 0; i < mo->ndof; ++i)
      if (!mo->dof_clamped[i]) md->free_idx[r++] = i;
    bad = method == FLAPFE_EIG_ARPACK ? flapfe_eig_arpack_alloc(md)
                                      : alloc_lapack(md, method == FLAPFE_EIG_LAPACK_DENSE);
  }
  if (bad) {
    flapfe_modal_free(md);
    return flapfe_fail(FLAPFE_ENOMEM, "%s: cannot allocate the workspace for %zu DOF",
                       fn, nf);
  }
  *out = md;
  return FLAPFE_OK;
}

int flapfe_modal_solve(flapfe_modal *md) {
  static const char fn[] = "flapfe_modal_solve";
  FLAPFE_CHECK_NULL(md, "modal");
  const flapfe_model *mo = md->model;
  md->count = 0;
  if (!mo->assembled)
    return flapfe_fail(FLAPFE_ESTATE, "%s: the model is not assembled", fn);
  int st = md->method == FLAPFE_EIG_ARPACK         ? flapfe_eig_arpack(md, &mo->K)
           : md->method == FLAPFE_EIG_LAPACK_DENSE ? flapfe_eig_dense(md, &mo->K)
                                                   : flapfe_eig_band(md, &mo->K);
  if (st) return st;
  /* Expand to full length and mass-normalise. */
  for (size_t a = 0; a < md->k; ++a) {
    double *p = md->phi + a * md->n;
    memset(p, 0, md->n * sizeof(double));
    for (size_t r = 0; r < md->nf; ++r) p[md->free_idx[r]] = md->z[r + a * md->nf];
    flapfe_csr_matvec(&mo->Ms, p, md->t1);
    double mm = 0.0;
    for (size_t i = 0; i < md->n; ++i) mm += p[i] * md->t1[i];
    if (!(mm > 0.0) || !isfinite(mm) || !isfinite(md->lambda[a]))
      return flapfe_fail(FLAPFE_ENONFINITE, "%s: mode %zu is not finite", fn, a);
    const double s = 1.0 / sqrt(mm);
    for (size_t i = 0; i < md->n; ++i) p[i] *= s;
  }
  md->count = md->k;
  md->used = md->method;
  return FLAPFE_OK;
}

size_t flapfe_modal_count(const flapfe_modal *md) { return md ? md->count : 0; }
int flapfe_modal_method_used(const flapfe_modal *md) { return md ? md->used : 0; }
size_t flapfe_modal_solve_count(const flapfe_modal *md) {
  return md && md->count && md->used == FLAPFE_EIG_ARPACK ? (size_t)md->n_op : 0;
}

static int check_mode(const flapfe_modal *md, size_t i, const char *fn) {
  if (!md) return flapfe_fail(FLAPFE_EINVAL, "%s: argument 'modal' is NULL", fn);
  if (md->count == 0)
    return flapfe_fail(FLAPFE_ESTATE, "%s: no modes (flapfe_modal_solve first)", fn);
  if (i >= md->count)
    return flapfe_fail(FLAPFE_ERANGE, "%s: mode %zu >= %zu modes", fn, i, md->count);
  return FLAPFE_OK;
}

int flapfe_modal_eigenvalue(const flapfe_modal *md, size_t i, double *lambda) {
  int st = check_mode(md, i, "flapfe_modal_eigenvalue");
  if (st) return st;
  FLAPFE_CHECK_NULL(lambda, "lambda");
  *lambda = md->lambda[i];
  return FLAPFE_OK;
}

int flapfe_modal_frequency(const flapfe_modal *md, size_t i, double *hz) {
  int st = check_mode(md, i, "flapfe_modal_frequency");
  if (st) return st;
  FLAPFE_CHECK_NULL(hz, "hz");
  *hz = sqrt(fmax(md->lambda[i], 0.0)) / (2.0 * 3.14159265358979323846);
  return FLAPFE_OK;
}

int flapfe_modal_shape(const flapfe_modal *md, size_t i, double *phi, size_t len) {
  static const char fn[] = "flapfe_modal_shape";
  int st = check_mode(md, i, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(phi, "phi");
  if (len < md->n)
    return flapfe_fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, md->n);
  memcpy(phi, md->phi + i * md->n, md->n * sizeof(double));
  return FLAPFE_OK;
}

int flapfe_modal_write_vtk(const flapfe_modal *md, const char *path) {
  static const char fn[] = "flapfe_modal_write_vtk";
  int st = check_mode(md, 0, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(path, "path");
  enum { MAXF = 64 };
  const size_t nf = md->count < MAXF ? md->count : MAXF;
  char names[MAXF][48];
  const char *np[MAXF];
  const double *fp[MAXF];
  for (size_t a = 0; a < nf; ++a) {
    double hz = 0.0;
    flapfe_modal_frequency(md, a, &hz);
    snprintf(names[a], sizeof names[a], "mode_%zu_%.4gHz", a + 1, hz);
    np[a] = names[a];
    fp[a] = md->phi + a * md->n;
  }
  return flapfe_model_write_vtk(md->model, path, nf, np, fp);
}
