/*
 * The sparse factor of the shift-invert eigen-solve (eig_arpack.c): A =
 * K - sigma M on the free DOFs as a CHOLMOD sparse matrix (lower triangle,
 * columns = the node-pair pattern's rows), its fill-reducing ordering and
 * symbolic analysis made once per modal handle, a numerical factorisation per
 * shift, and solves that reuse their workspace. Each handle owns its own
 * cholmod_common: no state is shared between handles or threads. CHOLMOD
 * prints nothing (print level 0, no error handler); its status becomes a
 * flapfe status.
 */
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "solver.h"

#ifdef FLAPFE_HAVE_CHOLMOD
#include <cholmod.h>

struct flapfe_sparse_factor {
  cholmod_common c;
  cholmod_sparse *A;
  cholmod_factor *L;
  cholmod_dense *B, *X, *Y, *E;
  size_t *kpos; /* per entry of A: its position in the node-pair pattern */
  size_t *mpos; /* and in the mass pattern, or (size_t)-1 */
};

int flapfe_modal_cholmod_available(void) { return 1; }

void flapfe__sparse_factor_free(flapfe_modal *md) {
  struct flapfe_sparse_factor *f = md->sf;
  if (!f) return;
  cholmod_l_free_factor(&f->L, &f->c);
  cholmod_l_free_sparse(&f->A, &f->c);
  cholmod_l_free_dense(&f->B, &f->c);
  cholmod_l_free_dense(&f->X, &f->c);
  cholmod_l_free_dense(&f->Y, &f->c);
  cholmod_l_free_dense(&f->E, &f->c);
  cholmod_l_finish(&f->c);
  flapfe__free(f->kpos), flapfe__free(f->mpos);
  flapfe__free(f);
  md->sf = NULL;
}

int flapfe__sparse_factor_alloc(flapfe_modal *md) {
  const flapfe_model *mo = md->model;
  const flapfe_csr *pat = &mo->pat, *ms = &mo->Ms;
  const size_t nf = md->nf;
  struct flapfe_sparse_factor *f = flapfe__calloc(1, sizeof *f);
  if (!f) return -1;
  md->sf = f;
  cholmod_l_start(&f->c);
  f->c.print = 0;
  f->c.error_handler = NULL;
  /* one ordering, AMD: on these plate meshes METIS and nested dissection give
   * the same fill (measured 2.39e7 against 2.39e7 - 2.47e7 entries at 200 x
   * 100) and take longer to compute */
  f->c.nmethods = 1;
  f->c.method[0].ordering = CHOLMOD_AMD;
  /* entries: for free DOF i (column red(i)), pattern columns j >= i, free */
  size_t nnz = 0;
  for (size_t r = 0; r < nf; ++r) {
    const size_t i = md->free_idx[r];
    for (size_t p = pat->ptr[i]; p < pat->ptr[i + 1]; ++p)
      nnz += pat->col[p] >= i && md->red_idx[pat->col[p]] != (size_t)-1;
  }
  f->kpos = flapfe__calloc(nnz ? nnz : 1, sizeof(size_t));
  f->mpos = flapfe__calloc(nnz ? nnz : 1, sizeof(size_t));
  f->A = cholmod_l_allocate_sparse(nf, nf, nnz, 1, 1, -1, CHOLMOD_REAL, &f->c);
  f->B = cholmod_l_allocate_dense(nf, 1, nf, CHOLMOD_REAL, &f->c);
  if (!f->kpos || !f->mpos || !f->A || !f->B) return -1;
  SuiteSparse_long *cp = f->A->p, *ri = f->A->i;
  size_t w = 0;
  for (size_t r = 0; r < nf; ++r) {
    const size_t i = md->free_idx[r];
    cp[r] = (SuiteSparse_long)w;
    size_t q = ms->ptr[i];
    for (size_t p = pat->ptr[i]; p < pat->ptr[i + 1]; ++p) {
      const size_t j = pat->col[p];
      while (q < ms->ptr[i + 1] && ms->col[q] < j) ++q; /* both rows ascend */
      if (j < i || md->red_idx[j] == (size_t)-1) continue;
      ri[w] = (SuiteSparse_long)md->red_idx[j];
      f->kpos[w] = p;
      f->mpos[w] = (q < ms->ptr[i + 1] && ms->col[q] == j) ? q : (size_t)-1;
      ++w;
    }
  }
  cp[nf] = (SuiteSparse_long)w;
  f->L = cholmod_l_analyze(f->A, &f->c);
  return f->L && f->c.status >= CHOLMOD_OK ? 0 : -1;
}

int flapfe__sparse_factor_factor(flapfe_modal *md, const flapfe_band *Kfull, double sigma) {
  struct flapfe_sparse_factor *f = md->sf;
  const flapfe_model *mo = md->model;
  double *ax = f->A->x;
  const SuiteSparse_long *cp = f->A->p, *ri = f->A->i;
  for (size_t r = 0; r < md->nf; ++r) {
    const size_t i = md->free_idx[r];
    for (SuiteSparse_long w = cp[r]; w < cp[r + 1]; ++w) {
      const size_t j = md->free_idx[ri[w]];
      const double k = Kfull ? *flapfe__band_at(Kfull, j, i) : mo->Kv[f->kpos[w]];
      ax[w] = k - (f->mpos[w] != (size_t)-1 ? sigma * mo->Ms.val[f->mpos[w]] : 0.0);
    }
  }
  cholmod_l_factorize(f->A, f->L, &f->c);
  if (f->c.status == CHOLMOD_NOT_POSDEF) return 1;
  if (f->c.status == CHOLMOD_OUT_OF_MEMORY)
    return flapfe__fail(FLAPFE_ENOMEM, "flapfe_modal_solve: CHOLMOD ran out of memory");
  if (f->c.status < CHOLMOD_OK)
    return flapfe__fail(FLAPFE_ELAPACK, "flapfe_modal_solve: CHOLMOD factorisation failed "
                       "(status %d)", f->c.status);
  return 0;
}

int flapfe__sparse_factor_solve(flapfe_modal *md, const double *b, double *y) {
  struct flapfe_sparse_factor *f = md->sf;
  memcpy(f->B->x, b, md->nf * sizeof(double));
  if (!cholmod_l_solve2(CHOLMOD_A, f->L, f->B, NULL, &f->X, NULL, &f->Y, &f->E, &f->c))
    return flapfe__fail(FLAPFE_ELAPACK, "flapfe_modal_solve: CHOLMOD solve failed (status %d)",
                       f->c.status);
  memcpy(y, f->X->x, md->nf * sizeof(double));
  return FLAPFE_OK;
}

#else /* no CHOLMOD in this build */

int flapfe_modal_cholmod_available(void) { return 0; }
void flapfe__sparse_factor_free(flapfe_modal *md) { (void)md; }
int flapfe__sparse_factor_alloc(flapfe_modal *md) {
  (void)md;
  return -1;
}
int flapfe__sparse_factor_factor(flapfe_modal *md, const flapfe_band *Kfull, double sigma) {
  (void)md, (void)Kfull, (void)sigma;
  return flapfe__fail(FLAPFE_EUNSUPPORTED, "flapfe_modal_solve: built without CHOLMOD");
}
int flapfe__sparse_factor_solve(flapfe_modal *md, const double *b, double *y) {
  (void)md, (void)b, (void)y;
  return flapfe__fail(FLAPFE_EUNSUPPORTED, "flapfe_modal_solve: built without CHOLMOD");
}

#endif
