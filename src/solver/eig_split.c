/*
 * The block-diagonal split of the shift-invert eigen-solve (doc/theory.md,
 * section 5). A flat plate whose sections lie on their mid-planes (B = 0)
 * has no stiffness coupling its in-plane DOFs (u, v) with its bending DOFs
 * (w, w_x, w_y, w_xy), and the consistent mass never couples them: K and M
 * are block diagonal in that partition, so the pencil's eigenpairs are the
 * union of the two blocks' and each block can be solved alone. The blocks'
 * factors are much cheaper than the whole one: a banded factor costs
 * n kd^2, and the bending block keeps 4 of each node's 6 DOFs in n and in
 * kd, the in-plane block 2, so (2/3)^3 + (1/3)^3 = 1/3 of the work; a
 * sparse factor gains alike. The bending block gives its k lowest modes;
 * the in-plane block's lowest usually lie far above them, which one
 * Cholesky factor of K - lambda_k M on that block proves (it exists only if
 * no eigenvalue lies below lambda_k: Sylvester's law of inertia). Where it
 * fails, the in-plane block gives its k lowest too and the k lowest of the
 * 2k are kept.
 *
 * Used only when the operator of the solve has no entry coupling the two
 * sets, checked entry by entry (the model's K at rest; the rotating or
 * tangent band otherwise: a deflected von Karman plate or an offset section
 * couples them, and the whole pencil is solved as before).
 */
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "solver.h"

/* 1: a bending DOF (w, w_x, w_y, w_xy); 0: in-plane (u, v). */
static inline int bending(size_t i) { return i % 6 >= 2; }

static int coupled(const flapfe_modal *md, const flapfe_band *Kfull) {
  const flapfe_model *mo = md->model;
  const size_t n = md->n;
  const unsigned char *cl = mo->dof_clamped;
  const flapfe_csr *ms = &mo->Ms;
  for (size_t i = 0; i < n; ++i) {
    if (cl[i]) continue;
    for (size_t p = ms->ptr[i]; p < ms->ptr[i + 1]; ++p) {
      const size_t j = ms->col[p];
      if (!cl[j] && bending(i) != bending(j) && ms->val[p] != 0.0) return 1;
    }
    if (!Kfull)
      for (size_t p = mo->pat.ptr[i]; p < mo->pat.ptr[i + 1]; ++p) {
        const size_t j = mo->pat.col[p];
        if (!cl[j] && bending(i) != bending(j) && mo->Kv[p] != 0.0) return 1;
      }
  }
  if (Kfull)
    for (size_t j = 0; j < n; ++j) {
      if (cl[j]) continue;
      for (size_t i = j + 1; i < n && i <= j + Kfull->kd; ++i)
        if (!cl[i] && bending(i) != bending(j) && *flapfe__band_at(Kfull, i, j) != 0.0) return 1;
    }
  return 0;
}

/* The two blocks' handles, made once per modal handle. */
static int make_parts(flapfe_modal *md) {
  const size_t n = md->n;
  unsigned char *mask = flapfe__calloc(n, 1);
  if (!mask) return -1;
  flapfe_modal_options o = md->opts;
  o.method = FLAPFE_EIG_ARPACK;
  int bad = 0;
  for (int p = 0; p < 2 && !bad; ++p) {
    for (size_t i = 0; i < n; ++i) mask[i] = (unsigned char)(bending(i) == (p == 0));
    bad = flapfe__modal_build(md->model, &o, mask, &md->part[p]);
  }
  flapfe__free(mask);
  if (bad) {
    flapfe_modal_free(md->part[0]), flapfe_modal_free(md->part[1]);
    md->part[0] = md->part[1] = NULL;
  }
  return bad;
}

int flapfe__eig_arpack_split(flapfe_modal *md, const flapfe_band *Kfull, double sigma0,
                             int retry, int *done) {
  *done = 0;
  const size_t k = md->k, nf = md->nf;
  /* each block must hold k modes and ARPACK's basis for them */
  size_t nb = 0;
  for (size_t r = 0; r < nf; ++r) nb += bending(md->free_idx[r]);
  const size_t need = 2 * k + 22;
  if (nb < need || nf - nb < need || coupled(md, Kfull)) return FLAPFE_OK;
  if (!md->part[0] && make_parts(md))
    return flapfe__fail(FLAPFE_ENOMEM, "flapfe_modal_solve: cannot allocate the workspace of "
                        "the in-plane and bending blocks (%zu DOF)", nf);
  /* the bending block's k lowest; the in-plane block's only if one of its
   * eigenvalues lies below the k-th of those, which one factor of
   * K - lambda_k M on it tells (positive definite: none does) */
  md->n_op = 0;
  int st = flapfe__eig_arpack(md->part[0], Kfull, sigma0, retry);
  md->n_op += md->part[0]->n_op;
  if (st) return st;
  const int above = flapfe__eig_arpack_above(md->part[1], Kfull, md->part[0]->lambda[k - 1]);
  if (above < 0) return above;
  md->inplane_solved = !above;
  if (!above) {
    st = flapfe__eig_arpack(md->part[1], Kfull, sigma0, retry);
    md->n_op += md->part[1]->n_op;
    if (st) return st;
  }
  /* the k lowest of the two ascending lists, into the whole's reduced DOFs */
  const flapfe_modal *b = md->part[0], *m = md->part[1];
  size_t ib = 0, im = 0;
  memset(md->z, 0, nf * k * sizeof(double));
  for (size_t a = 0; a < k; ++a) {
    const int take_b = !md->inplane_solved || im >= k || (ib < k && b->lambda[ib] <= m->lambda[im]);
    const flapfe_modal *src = take_b ? b : m;
    const size_t c = take_b ? ib++ : im++;
    md->lambda[a] = src->lambda[c];
    for (size_t r = 0; r < src->nf; ++r)
      md->z[md->red_idx[src->free_idx[r]] + a * nf] = src->z[r + c * src->nf];
  }
  md->factor_used = b->factor_used;
  *done = 1;
  return FLAPFE_OK;
}
