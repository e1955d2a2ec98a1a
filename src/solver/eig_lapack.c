/* Eigen-solves through LAPACK: dsbgvx on band matrices, dsygvx on dense. */
#include <lapacke.h>
#include <string.h>

#include "../core/core.h"
#include "solver.h"

/* The reduced K (the band Kfull or, if NULL, the model's sparse K) and M
 * into md->Kr, md->Mr: clamped rows and columns removed (reduced indices
 * keep their order, so |ri - rj| <= |i - j| <= kd). */
static void reduce_pair(flapfe_modal *md, const flapfe_band *Kfull) {
  flapfe__band_zero(&md->Kr);
  flapfe__band_zero(&md->Mr);
  flapfe__model_band_scatter(md->model, Kfull, 1.0, 0.0, md->red_idx, &md->Kr);
  flapfe__model_band_scatter(md->model, NULL, 0.0, 1.0, md->red_idx, &md->Mr);
}

int flapfe__eig_band(flapfe_modal *md, const flapfe_band *Kfull) {
  const size_t nf = md->nf;
  reduce_pair(md, Kfull);
  lapack_int m = 0;
  const lapack_int n = (lapack_int)nf, kd = (lapack_int)md->Kr.kd;
  lapack_int info = LAPACKE_dsbgvx_work(
      LAPACK_COL_MAJOR, 'V', 'I', 'L', n, kd, kd, md->Kr.ab,
      (lapack_int)md->Kr.ld, md->Mr.ab, (lapack_int)md->Mr.ld, md->q, n, 0.0,
      0.0, 1, (lapack_int)md->k, 0.0, &m, md->w, md->z, n, md->work, md->iwork,
      md->ifail);
  if (info != 0)
    return flapfe__fail(info > n ? FLAPFE_ELAPACK : info > 0 ? FLAPFE_ENOCONV
                                                           : FLAPFE_ELAPACK,
                       "flapfe_modal_solve: LAPACK dsbgvx failed, info = %d%s",
                       (int)info,
                       info > n ? " (mass matrix not positive definite)" : "");
  if ((size_t)m != md->k)
    return flapfe__fail(FLAPFE_ENOCONV, "flapfe_modal_solve: dsbgvx found %d of %zu",
                       (int)m, md->k);
  memcpy(md->lambda, md->w, md->k * sizeof(double));
  return FLAPFE_OK;
}

static void band_to_dense(const flapfe_band *b, double *a) {
  const size_t n = b->n;
  memset(a, 0, n * n * sizeof(double));
  for (size_t j = 0; j < n; ++j)
    for (size_t i = j; i < n && i <= j + b->kd; ++i)
      a[i + j * n] = *flapfe__band_at(b, i, j);
}

int flapfe__eig_dense(flapfe_modal *md, const flapfe_band *Kfull) {
  const size_t nf = md->nf;
  reduce_pair(md, Kfull);
  band_to_dense(&md->Kr, md->Kd);
  band_to_dense(&md->Mr, md->Md);
  lapack_int m = 0;
  const lapack_int n = (lapack_int)nf;
  lapack_int info = LAPACKE_dsygvx_work(
      LAPACK_COL_MAJOR, 1, 'V', 'I', 'L', n, md->Kd, n, md->Md, n, 0.0, 0.0, 1,
      (lapack_int)md->k, 0.0, &m, md->w, md->z, n, md->work,
      (lapack_int)md->lwork, md->iwork, md->ifail);
  if (info != 0)
    return flapfe__fail(info > 0 ? FLAPFE_ENOCONV : FLAPFE_ELAPACK,
                       "flapfe_modal_solve: LAPACK dsygvx failed, info = %d",
                       (int)info);
  if ((size_t)m != md->k)
    return flapfe__fail(FLAPFE_ENOCONV, "flapfe_modal_solve: dsygvx found %d of %zu",
                       (int)m, md->k);
  memcpy(md->lambda, md->w, md->k * sizeof(double));
  return FLAPFE_OK;
}
