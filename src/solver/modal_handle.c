/*
 * The modal handle's life: its workspace for the back end chosen (ARPACK's,
 * or the LAPACK band and dense solvers'), on all free DOFs or on a subset
 * (the blocks of eig_split.c), and its release.
 */
#include <stdlib.h>

#include "../core/core.h"
#include "solver.h"

void flapfe_modal_free(flapfe_modal *md) {
  if (!md) return;
  flapfe__rot_op_free(&md->own);
  flapfe__free(md->free_idx);
  flapfe__free(md->red_idx);
  flapfe__free(md->lambda);
  flapfe__free(md->phi);
  flapfe__free(md->t1);
  flapfe__free(md->t2);
  flapfe__band_free(&md->Kr);
  flapfe__band_free(&md->Mr);
  flapfe__free(md->q);
  flapfe__free(md->z);
  flapfe__free(md->w);
  flapfe__free(md->work);
  flapfe__free(md->Kd);
  flapfe__free(md->Md);
  flapfe__free(md->iwork);
  flapfe__free(md->ifail);
  flapfe__band_free(&md->A);
  flapfe__band_free(&md->Kt);
  flapfe__free(md->kt);
  flapfe__sparse_factor_free(md);
  flapfe_modal_free(md->part[0]);
  flapfe_modal_free(md->part[1]);
  flapfe__free(md->v);
  flapfe__free(md->workd);
  flapfe__free(md->workl);
  flapfe__free(md->resid);
  flapfe__free(md->d);
  flapfe__free(md->select);
  flapfe__free(md);
}

static int alloc_lapack(flapfe_modal *md, int dense) {
  const size_t nf = md->nf;
  if (flapfe__band_alloc(&md->Kr, nf, md->model->kd) ||
      flapfe__band_alloc(&md->Mr, nf, md->model->kd))
    return -1;
  md->w = flapfe__calloc(nf, sizeof(double));
  md->iwork = flapfe__calloc(nf, 5 * sizeof(int));
  md->ifail = flapfe__calloc(nf, sizeof(int));
  if (!md->w || !md->iwork || !md->ifail) return -1;
  if (dense) {
    md->Kd = flapfe__calloc(nf, nf * sizeof(double));
    md->Md = flapfe__calloc(nf, nf * sizeof(double));
    md->lwork = 8 * nf + 64 * nf; /* >= 8n; extra for blocked reductions */
    md->work = flapfe__calloc(md->lwork, sizeof(double));
    return (!md->Kd || !md->Md || !md->work) ? -1 : 0;
  }
  md->q = flapfe__calloc(nf, nf * sizeof(double));
  md->work = flapfe__calloc(nf, 7 * sizeof(double));
  return (!md->q || !md->work) ? -1 : 0;
}

int flapfe__modal_build(const flapfe_model *mo, const flapfe_modal_options *opts,
                        const unsigned char *mask, flapfe_modal **out) {
  const flapfe_modal_options o = *opts;
  const int method = o.method;
  size_t nf = 0;
  for (size_t i = 0; i < mo->ndof; ++i) nf += !mo->dof_clamped[i] && (!mask || mask[i]);
  *out = NULL;
  flapfe_modal *md = flapfe__calloc(1, sizeof *md);
  if (!md) return -1;
  md->model = mo, md->opts = o, md->method = method;
  md->n = mo->ndof, md->nf = nf, md->k = o.n_modes;
  md->free_idx = flapfe__calloc(nf, sizeof(size_t));
  md->red_idx = flapfe__calloc(md->n, sizeof(size_t));
  md->lambda = flapfe__calloc(md->k, sizeof(double));
  md->phi = flapfe__calloc(md->n, md->k * sizeof(double));
  md->t1 = flapfe__calloc(md->n, sizeof(double));
  md->t2 = flapfe__calloc(md->n, sizeof(double));
  md->z = flapfe__calloc(nf, md->k * sizeof(double));
  int bad = !md->free_idx || !md->red_idx || !md->lambda || !md->phi || !md->t1 || !md->t2 || !md->z;
  if (!bad) {
    size_t r = 0;
    for (size_t i = 0; i < mo->ndof; ++i)
      if (!mo->dof_clamped[i] && (!mask || mask[i])) md->free_idx[r] = i, md->red_idx[i] = r++;
      else md->red_idx[i] = (size_t)-1;
    bad = method == FLAPFE_EIG_ARPACK ? flapfe__eig_arpack_alloc(md)
                                      : alloc_lapack(md, method == FLAPFE_EIG_LAPACK_DENSE);
  }
  if (bad) {
    flapfe_modal_free(md);
    return -1;
  }
  *out = md;
  return 0;
}

