/*
 * Node numbering for a small band: the best of the x-major and y-major
 * coordinate orders (optimal on tensor grids) and reverse Cuthill-McKee
 * (George & Liu's pseudo-peripheral start) for irregular meshes.
 */
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"

typedef struct sortkey {
  double a, b;
  size_t i;
} sortkey;

static int cmp_sortkey(const void *p, const void *q) {
  const sortkey *u = p, *v = q;
  if (u->a != v->a) return u->a < v->a ? -1 : 1;
  if (u->b != v->b) return u->b < v->b ? -1 : 1;
  return u->i < v->i ? -1 : u->i > v->i;
}

static size_t node_bandwidth(const flapfe_mesh *m, const size_t *pos) {
  size_t bw = 0;
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    size_t lo = pos[c[0]], hi = pos[c[0]];
    for (int k = 1; k < 4; ++k) {
      if (pos[c[k]] < lo) lo = pos[c[k]];
      if (pos[c[k]] > hi) hi = pos[c[k]];
    }
    if (hi - lo > bw) bw = hi - lo;
  }
  return bw;
}

static size_t bfs_levels(const flapfe_adjacency *g, size_t root, size_t *level,
                         size_t *queue, size_t *last_begin, size_t *end) {
  for (size_t i = 0; i < g->n; ++i) level[i] = (size_t)-1;
  size_t head = 0, tail = 0, depth = 0;
  level[root] = 0;
  queue[tail++] = root;
  *last_begin = 0;
  while (head < tail) {
    const size_t v = queue[head++];
    if (level[v] > depth) depth = level[v], *last_begin = head - 1;
    for (size_t k = g->ptr[v]; k < g->ptr[v + 1]; ++k) {
      const size_t w = g->idx[k];
      if (level[w] == (size_t)-1) level[w] = level[v] + 1, queue[tail++] = w;
    }
  }
  *end = tail;
  return depth;
}

static int rcm(const flapfe_mesh *m, size_t *pos) {
  const size_t n = m->nn;
  size_t *ident = flapfe__calloc(n, sizeof(size_t));
  size_t *level = flapfe__calloc(n, sizeof(size_t));
  size_t *queue = flapfe__calloc(n, sizeof(size_t));
  size_t *order = flapfe__calloc(n, sizeof(size_t));
  unsigned char *done = flapfe__calloc(n, 1);
  flapfe_adjacency g;
  memset(&g, 0, sizeof g);
  int st = FLAPFE_OK;
  if (!ident || !level || !queue || !order || !done) {
    st = flapfe__fail(FLAPFE_ENOMEM, "node numbering: allocation failed");
    goto out;
  }
  for (size_t i = 0; i < n; ++i) ident[i] = i;
  /* the node graph in the original numbering (identity positions) */
  if ((st = flapfe__adjacency_build(m, ident, &g))) goto out;
  size_t count = 0;
  for (size_t seed = 0; seed < n; ++seed) {
    if (done[seed]) continue;
    /* Pseudo-peripheral node of seed's component. */
    size_t root = seed, lb, end;
    size_t depth = bfs_levels(&g, root, level, queue, &lb, &end);
    for (int it = 0; it < 8; ++it) {
      size_t best = queue[lb], bestdeg = (size_t)-1;
      for (size_t q = lb; q < end; ++q) {
        const size_t v = queue[q], deg = g.ptr[v + 1] - g.ptr[v];
        if (deg < bestdeg) bestdeg = deg, best = v;
      }
      size_t lb2, end2;
      size_t d2 = bfs_levels(&g, best, level, queue, &lb2, &end2);
      root = best;
      if (d2 <= depth) break;
      depth = d2, lb = lb2, end = end2;
    }
    /* Cuthill-McKee from root: neighbours by ascending degree. */
    size_t head = count;
    order[count++] = root;
    done[root] = 1;
    while (head < count) {
      const size_t v = order[head++];
      const size_t first = count;
      for (size_t k = g.ptr[v]; k < g.ptr[v + 1]; ++k) {
        const size_t w = g.idx[k];
        if (!done[w]) done[w] = 1, order[count++] = w;
      }
      for (size_t a = first + 1; a < count; ++a) { /* insertion sort by degree */
        const size_t w = order[a], dw = g.ptr[w + 1] - g.ptr[w];
        size_t b = a;
        while (b > first && g.ptr[order[b - 1] + 1] - g.ptr[order[b - 1]] > dw)
          order[b] = order[b - 1], --b;
        order[b] = w;
      }
    }
  }
  for (size_t k = 0; k < n; ++k) pos[order[k]] = n - 1 - k;
out:
  flapfe__free(ident);
  flapfe__free(level);
  flapfe__free(queue);
  flapfe__free(order);
  flapfe__free(done);
  flapfe__adjacency_free(&g);
  return st;
}

int flapfe__number_nodes(const flapfe_mesh *m, size_t *pos, size_t *node_bw) {
  const size_t n = m->nn;
  sortkey *k = flapfe__calloc(n, sizeof *k);
  size_t *cand = flapfe__calloc(n, sizeof(size_t));
  if (!k || !cand) {
    flapfe__free(k);
    flapfe__free(cand);
    return flapfe__fail(FLAPFE_ENOMEM, "node numbering: allocation failed");
  }
  size_t best = (size_t)-1;
  for (int variant = 0; variant < 3; ++variant) {
    if (variant < 2) {
      for (size_t i = 0; i < n; ++i) {
        const double x = m->xy[2 * i], y = m->xy[2 * i + 1];
        k[i].a = variant == 0 ? x : y;
        k[i].b = variant == 0 ? y : x;
        k[i].i = i;
      }
      qsort(k, n, sizeof *k, cmp_sortkey);
      for (size_t r = 0; r < n; ++r) cand[k[r].i] = r;
    } else {
      int st = rcm(m, cand);
      if (st) {
        flapfe__free(k);
        flapfe__free(cand);
        return st;
      }
    }
    const size_t bw = node_bandwidth(m, cand);
    if (bw < best) best = bw, memcpy(pos, cand, n * sizeof(size_t));
  }
  flapfe__free(k);
  flapfe__free(cand);
  *node_bw = best;
  return FLAPFE_OK;
}

int flapfe__adjacency_build(const flapfe_mesh *m, const size_t *pos,
                           flapfe_adjacency *adj) {
  const size_t n = m->nn;
  memset(adj, 0, sizeof *adj);
  size_t *cnt = flapfe__calloc(n + 1, sizeof(size_t));
  size_t *raw = flapfe__calloc(m->ne, 16 * sizeof(size_t));
  if (!cnt || !raw) goto nomem;
  /* Pass 1: upper bound of neighbours (with repeats) per position. */
  for (size_t e = 0; e < m->ne; ++e)
    for (int a = 0; a < 4; ++a) cnt[pos[m->conn[4 * e + a]] + 1] += 4;
  for (size_t i = 0; i < n; ++i) cnt[i + 1] += cnt[i];
  size_t *fill = flapfe__calloc(n, sizeof(size_t));
  if (!fill) goto nomem;
  for (size_t e = 0; e < m->ne; ++e)
    for (int a = 0; a < 4; ++a) {
      const size_t p = pos[m->conn[4 * e + a]];
      for (int b = 0; b < 4; ++b)
        raw[cnt[p] + fill[p]++] = pos[m->conn[4 * e + b]];
    }
  flapfe__free(fill);
  /* Sort and deduplicate each row. */
  adj->n = n;
  adj->ptr = flapfe__calloc(n + 1, sizeof(size_t));
  if (!adj->ptr) goto nomem;
  size_t w = 0;
  for (size_t p = 0; p < n; ++p) {
    size_t *row = raw + cnt[p];
    const size_t len = cnt[p + 1] - cnt[p];
    for (size_t a = 1; a < len; ++a) {
      const size_t v = row[a];
      size_t b = a;
      while (b > 0 && row[b - 1] > v) row[b] = row[b - 1], --b;
      row[b] = v;
    }
    adj->ptr[p] = w;
    for (size_t a = 0; a < len; ++a)
      if (a == 0 || row[a] != row[a - 1]) raw[w++] = row[a];
  }
  adj->ptr[n] = w;
  adj->idx = flapfe__calloc(w, sizeof(size_t));
  if (!adj->idx) goto nomem;
  memcpy(adj->idx, raw, w * sizeof(size_t));
  flapfe__free(raw);
  flapfe__free(cnt);
  return FLAPFE_OK;
nomem:
  flapfe__free(cnt);
  flapfe__free(raw);
  flapfe__adjacency_free(adj);
  return flapfe__fail(FLAPFE_ENOMEM, "node adjacency: allocation failed");
}

void flapfe__adjacency_free(flapfe_adjacency *adj) {
  flapfe__free(adj->ptr);
  flapfe__free(adj->idx);
  memset(adj, 0, sizeof *adj);
}
