/*
 * The node-pair sparse pattern: every 6 x 6 DOF block of every pair of nodes
 * that share an element, in CSR over DOF rows (both triangles, columns
 * ascending). This file owns the pattern: its construction, the positions of
 * an element's entries in it (a map computed once, so assembly never
 * searches), scatters, and the one sparse product of the library.
 */
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"

void flapfe__csr_free(flapfe_csr *a) {
  flapfe__free(a->ptr);
  flapfe__free(a->col);
  flapfe__free(a->val);
  memset(a, 0, sizeof *a);
}

void flapfe__csr_gemv(const flapfe_csr *a, const double *val, double alpha, const double *x,
                     double beta, double *y) {
  for (size_t i = 0; i < a->n; ++i) {
    double s = 0.0;
    for (size_t k = a->ptr[i]; k < a->ptr[i + 1]; ++k) s += val[k] * x[a->col[k]];
    y[i] = beta == 0.0 ? alpha * s : beta * y[i] + alpha * s;
  }
}

/* The consistent mass couples u with u, v with v, and the four w DOFs among
 * themselves, never across these groups. */
static int mass_couples(int d1, int d2) {
  const int g1 = d1 < 2 ? d1 : 2, g2 = d2 < 2 ? d2 : 2;
  return g1 == g2;
}

static int all_couple(int d1, int d2) {
  (void)d1, (void)d2;
  return 1;
}

/* CSR over node pairs of the adjacency, DOF pairs chosen by `couples`. */
static int node_pair_pattern(const flapfe_model *mo, int (*couples)(int, int), int with_values,
                             flapfe_csr *a) {
  const flapfe_adjacency *g = &mo->adj;
  int per = 0;
  for (int di = 0; di < 6; ++di)
    for (int dj = 0; dj < 6; ++dj) per += couples(di, dj);
  a->n = mo->ndof;
  a->ptr = flapfe__calloc(mo->ndof + 1, sizeof(size_t));
  const size_t nnz = (size_t)per * g->ptr[g->n];
  a->col = flapfe__calloc(nnz, sizeof(size_t));
  a->val = with_values ? flapfe__calloc(nnz, sizeof(double)) : NULL;
  if (!a->ptr || !a->col || (with_values && !a->val)) {
    flapfe__csr_free(a);
    return -1;
  }
  size_t w = 0;
  for (size_t p = 0; p < g->n; ++p)
    for (int di = 0; di < 6; ++di) {
      a->ptr[6 * p + (size_t)di] = w;
      for (size_t k = g->ptr[p]; k < g->ptr[p + 1]; ++k)
        for (int dj = 0; dj < 6; ++dj)
          if (couples(di, dj)) a->col[w++] = 6 * g->idx[k] + (size_t)dj;
    }
  a->ptr[mo->ndof] = w;
  return 0;
}

int flapfe__pattern_build_mass(flapfe_model *mo) {
  return node_pair_pattern(mo, mass_couples, 1, &mo->Ms);
}

/* Offset of node position q in the adjacency row of node position p. */
static size_t adj_offset(const flapfe_adjacency *g, size_t p, size_t q) {
  size_t lo = g->ptr[p], hi = g->ptr[p + 1];
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    if (g->idx[mid] < q) lo = mid + 1;
    else hi = mid;
  }
  return lo - g->ptr[p];
}

size_t flapfe__pattern_find(const flapfe_model *mo, size_t i, size_t j) {
  size_t lo = mo->pat.ptr[i], hi = mo->pat.ptr[i + 1];
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    if (mo->pat.col[mid] < j) lo = mid + 1;
    else hi = mid;
  }
  return lo < mo->pat.ptr[i + 1] && mo->pat.col[lo] == j ? lo : (size_t)-1;
}

int flapfe__pattern_build_base(flapfe_model *mo) {
  if (mo->pat.ptr) return 0;
  const flapfe_mesh *m = mo->mesh;
  mo->emap = flapfe__calloc(m->ne, 16 * sizeof(size_t));
  if (!mo->emap || node_pair_pattern(mo, all_couple, 0, &mo->pat)) {
    flapfe__pattern_free(mo);
    return -1;
  }
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < 4; ++l)
        mo->emap[16 * e + (size_t)(k + 4 * l)] = adj_offset(&mo->adj, mo->pos[c[k]], mo->pos[c[l]]);
  }
  return 0;
}

int flapfe__pattern_build_full(flapfe_model *mo) {
  if (mo->pat_row) return 0;
  if (flapfe__pattern_build_base(mo)) return -1;
  const size_t nnz = mo->pat.ptr[mo->ndof];
  mo->pat_row = flapfe__calloc(nnz, sizeof(size_t));
  mo->pat_tr = flapfe__calloc(nnz, sizeof(size_t));
  if (!mo->pat_row || !mo->pat_tr) {
    flapfe__pattern_free(mo);
    return -1;
  }
  for (size_t i = 0; i < mo->ndof; ++i)
    for (size_t p = mo->pat.ptr[i]; p < mo->pat.ptr[i + 1]; ++p) mo->pat_row[p] = i;
  for (size_t p = 0; p < nnz; ++p)
    mo->pat_tr[p] = flapfe__pattern_find(mo, mo->pat.col[p], mo->pat_row[p]);
  return 0;
}

void flapfe__pattern_free(flapfe_model *mo) {
  flapfe__csr_free(&mo->pat);
  flapfe__free(mo->emap), flapfe__free(mo->pat_row), flapfe__free(mo->pat_tr);
  mo->emap = mo->pat_row = mo->pat_tr = NULL;
}

size_t flapfe__pattern_mass_at(const flapfe_model *mo, size_t e, int i, int j) {
  /* the mass pattern keeps, per node pair, 1 (u), 1 (v) or 4 (w) columns */
  const int k = i / 6, di = i % 6, l = j / 6, dj = j % 6;
  const size_t p = mo->pos[mo->mesh->conn[4 * e + (size_t)k]];
  const size_t per = di < 2 ? 1 : 4, within = di < 2 ? 0 : (size_t)(dj - 2);
  return mo->Ms.ptr[6 * p + (size_t)di] + per * mo->emap[16 * e + (size_t)(k + 4 * l)] + within;
}

void flapfe__model_band_add_values(const flapfe_model *mo, const double *vals, double c,
                                   const size_t *map, flapfe_band *out) {
  const size_t n = mo->ndof, none = (size_t)-1;
  for (size_t i = 0; i < n; ++i) {
    const size_t ri = map ? map[i] : i;
    if (ri == none) continue;
    for (size_t p = mo->pat.ptr[i]; p < mo->pat.ptr[i + 1]; ++p) {
      const size_t j = mo->pat.col[p], rj = map ? map[j] : j;
      if (j <= i && rj != none) *flapfe__band_at(out, ri, rj) += c * vals[p];
    }
  }
}

void flapfe__model_band_scatter(const flapfe_model *mo, const flapfe_band *Kb, double ck,
                               double cm, const size_t *map, flapfe_band *out) {
  const size_t n = mo->ndof, none = (size_t)-1;
  if (ck != 0.0 && Kb) {
    for (size_t j = 0; j < n; ++j) {
      const size_t rj = map ? map[j] : j;
      if (rj == none) continue;
      for (size_t i = j; i < n && i <= j + Kb->kd; ++i) {
        const size_t ri = map ? map[i] : i;
        if (ri != none) *flapfe__band_at(out, ri, rj) += ck * *flapfe__band_at(Kb, i, j);
      }
    }
  } else if (ck != 0.0) {
    flapfe__model_band_add_values(mo, mo->Kv, ck, map, out);
  }
  if (cm == 0.0) return;
  const flapfe_csr *a = &mo->Ms;
  for (size_t i = 0; i < n; ++i) {
    const size_t ri = map ? map[i] : i;
    if (ri == none) continue;
    for (size_t p = a->ptr[i]; p < a->ptr[i + 1]; ++p) {
      const size_t j = a->col[p], rj = map ? map[j] : j;
      if (j <= i && rj != none) *flapfe__band_at(out, ri, rj) += cm * a->val[p];
    }
  }
}

size_t flapfe__pattern_at(const flapfe_model *mo, size_t e, int i, int j) {
  const int k = i / 6, di = i % 6, l = j / 6, dj = j % 6;
  const size_t p = mo->pos[mo->mesh->conn[4 * e + (size_t)k]];
  return mo->pat.ptr[6 * p + (size_t)di] + 6 * mo->emap[16 * e + (size_t)(k + 4 * l)] +
         (size_t)dj;
}

void flapfe__pattern_add_wblock(const flapfe_model *mo, size_t e, double *dst,
                               const double kw[256]) {
  for (int g = 0; g < 16; ++g) {
    const int j = flapfe__bfs_wdof(g);
    for (int f = 0; f < 16; ++f) dst[flapfe__pattern_at(mo, e, flapfe__bfs_wdof(f), j)] += kw[f + 16 * g];
  }
}
