/*
 * Mesh from explicit nodes and connectivity, validated for what the BFS
 * element needs: axis-aligned rectangles of positive area that meet on whole
 * edges (no hanging nodes, no overlaps), distinct nodes, all nodes used.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"

static const char FN[] = "flapfe_mesh_create";

typedef struct key2 {
  double a, b;
  size_t i;
} key2;

static int cmp_key2(const void *p, const void *q) {
  const key2 *u = p, *v = q;
  if (u->a != v->a) return u->a < v->a ? -1 : 1;
  if (u->b != v->b) return u->b < v->b ? -1 : 1;
  return 0;
}

/* Normalises element e's corners; *why gets a reason on failure. */
static int normalise_element(const double *xy, size_t *c, double tol,
                             const char **why) {
  double xs[4], ys[4];
  for (int k = 0; k < 4; ++k) xs[k] = xy[2 * c[k]], ys[k] = xy[2 * c[k] + 1];
  double x0 = xs[0], x1 = xs[0], y0 = ys[0], y1 = ys[0];
  for (int k = 1; k < 4; ++k) {
    x0 = fmin(x0, xs[k]), x1 = fmax(x1, xs[k]);
    y0 = fmin(y0, ys[k]), y1 = fmax(y1, ys[k]);
  }
  if (x1 - x0 <= tol || y1 - y0 <= tol) {
    *why = "has zero area";
    return -1;
  }
  size_t out[4] = {(size_t)-1, (size_t)-1, (size_t)-1, (size_t)-1};
  for (int k = 0; k < 4; ++k) {
    const int ix = fabs(xs[k] - x0) <= tol ? 0 : fabs(xs[k] - x1) <= tol ? 1 : -1;
    const int iy = fabs(ys[k] - y0) <= tol ? 0 : fabs(ys[k] - y1) <= tol ? 1 : -1;
    if (ix < 0 || iy < 0) {
      *why = "is not an axis-aligned rectangle";
      return -1;
    }
    const int slot = iy == 0 ? ix : 3 - ix; /* (0,0) (1,0) (1,1) (0,1) */
    if (out[slot] != (size_t)-1) {
      *why = "is not an axis-aligned rectangle (two corners coincide)";
      return -1;
    }
    out[slot] = c[k];
  }
  memcpy(c, out, sizeof out);
  return 0;
}

/* Uniform bucket grid over element bounding boxes (CSR). */
typedef struct buckets {
  size_t gx, gy;
  double x0, y0, dx, dy;
  size_t *ptr, *idx;
} buckets;

static void bucket_range(const buckets *B, double lo, double hi, int axis,
                         size_t *a, size_t *b) {
  const double o = axis ? B->y0 : B->x0, d = axis ? B->dy : B->dx;
  const size_t g = axis ? B->gy : B->gx;
  double fa = floor((lo - o) / d), fb = floor((hi - o) / d);
  if (fa < 0) fa = 0;
  if (fb < 0) fb = 0;
  *a = fa >= (double)g ? g - 1 : (size_t)fa;
  *b = fb >= (double)g ? g - 1 : (size_t)fb;
}

static int buckets_build(buckets *B, const flapfe_mesh *m) {
  const double W = m->bbox[1] - m->bbox[0], H = m->bbox[3] - m->bbox[2];
  double g = sqrt((double)m->ne);
  if (g > 2048) g = 2048;
  B->gx = B->gy = (size_t)ceil(g);
  if (B->gx < 1) B->gx = B->gy = 1;
  B->x0 = m->bbox[0], B->y0 = m->bbox[2];
  B->dx = W / (double)B->gx, B->dy = H / (double)B->gy;
  const size_t nb = B->gx * B->gy;
  B->ptr = flapfe__calloc(nb + 1, sizeof(size_t));
  if (!B->ptr) return -1;
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t e = 0; e < m->ne; ++e) {
      const size_t *c = m->conn + 4 * e;
      size_t i0, i1, j0, j1;
      bucket_range(B, m->xy[2 * c[0]], m->xy[2 * c[1]], 0, &i0, &i1);
      bucket_range(B, m->xy[2 * c[0] + 1], m->xy[2 * c[3] + 1], 1, &j0, &j1);
      for (size_t j = j0; j <= j1; ++j)
        for (size_t i = i0; i <= i1; ++i) {
          if (pass == 0)
            ++B->ptr[i + j * B->gx + 1];
          else
            B->idx[B->ptr[i + j * B->gx]++] = e;
        }
    }
    if (pass == 0) {
      for (size_t k = 0; k < nb; ++k) B->ptr[k + 1] += B->ptr[k];
      B->idx = flapfe__calloc(B->ptr[nb] ? B->ptr[nb] : 1, sizeof(size_t));
      if (!B->idx) return -1;
    } else {
      for (size_t k = nb; k > 0; --k) B->ptr[k] = B->ptr[k - 1];
      B->ptr[0] = 0;
    }
  }
  return 0;
}

/* Geometric checks: no two elements overlap with positive area; no node
 * lies on an element's boundary without being one of its corners. */
static int check_geometry(const flapfe_mesh *m, double tol) {
  buckets B;
  memset(&B, 0, sizeof B);
  int st = FLAPFE_OK;
  if (buckets_build(&B, m)) {
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", FN);
    goto done;
  }
  for (size_t e = 0; e < m->ne && !st; ++e) {
    const size_t *c = m->conn + 4 * e;
    const double ex0 = m->xy[2 * c[0]], ex1 = m->xy[2 * c[1]];
    const double ey0 = m->xy[2 * c[0] + 1], ey1 = m->xy[2 * c[3] + 1];
    size_t i0, i1, j0, j1;
    bucket_range(&B, ex0, ex1, 0, &i0, &i1);
    bucket_range(&B, ey0, ey1, 1, &j0, &j1);
    for (size_t j = j0; j <= j1 && !st; ++j)
      for (size_t i = i0; i <= i1 && !st; ++i) {
        const size_t b = i + j * B.gx;
        for (size_t k = B.ptr[b]; k < B.ptr[b + 1]; ++k) {
          const size_t f = B.idx[k];
          if (f <= e) continue;
          const size_t *d = m->conn + 4 * f;
          const double fx0 = m->xy[2 * d[0]], fx1 = m->xy[2 * d[1]];
          const double fy0 = m->xy[2 * d[0] + 1], fy1 = m->xy[2 * d[3] + 1];
          if (fmin(ex1, fx1) - fmax(ex0, fx0) > tol &&
              fmin(ey1, fy1) - fmax(ey0, fy0) > tol) {
            st = flapfe__fail(FLAPFE_EMESH, "%s: elements %zu and %zu overlap", FN,
                             e, f);
            break;
          }
        }
      }
  }
  for (size_t n = 0; n < m->nn && !st; ++n) {
    const double x = m->xy[2 * n], y = m->xy[2 * n + 1];
    size_t i0, i1, j0, j1;
    bucket_range(&B, x - tol, x + tol, 0, &i0, &i1);
    bucket_range(&B, y - tol, y + tol, 1, &j0, &j1);
    for (size_t j = j0; j <= j1 && !st; ++j)
      for (size_t i = i0; i <= i1 && !st; ++i) {
        const size_t b = i + j * B.gx;
        for (size_t k = B.ptr[b]; k < B.ptr[b + 1]; ++k) {
          const size_t f = B.idx[k];
          const size_t *d = m->conn + 4 * f;
          if (d[0] == n || d[1] == n || d[2] == n || d[3] == n) continue;
          const double fx0 = m->xy[2 * d[0]], fx1 = m->xy[2 * d[1]];
          const double fy0 = m->xy[2 * d[0] + 1], fy1 = m->xy[2 * d[3] + 1];
          if (x >= fx0 - tol && x <= fx1 + tol && y >= fy0 - tol &&
              y <= fy1 + tol) {
            const int inside = x > fx0 + tol && x < fx1 - tol && y > fy0 + tol &&
                               y < fy1 - tol;
            st = flapfe__fail(FLAPFE_EMESH,
                             inside ? "%s: node %zu lies inside element %zu"
                                    : "%s: node %zu is a hanging node on an edge "
                                      "of element %zu (elements must meet on "
                                      "whole edges)",
                             FN, n, f);
            break;
          }
        }
      }
  }
done:
  flapfe__free(B.ptr);
  flapfe__free(B.idx);
  return st;
}

int flapfe_mesh_create(const double *xy, size_t nn, const size_t *conn,
                       size_t ne, flapfe_mesh **out) {
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(xy, "xy");
  FLAPFE_CHECK_NULL(conn, "conn");
  if (ne == 0) return flapfe__fail(FLAPFE_EMESH, "%s: no elements", FN);
  if (nn < 4) return flapfe__fail(FLAPFE_EMESH, "%s: %zu nodes, need at least 4", FN, nn);
  for (size_t i = 0; i < 2 * nn; ++i)
    if (!isfinite(xy[i]))
      return flapfe__fail(FLAPFE_EMESH, "%s: coordinate %c of node %zu is not finite",
                         FN, i % 2 ? 'y' : 'x', i / 2);
  for (size_t e = 0; e < ne; ++e)
    for (int k = 0; k < 4; ++k)
      if (conn[4 * e + k] >= nn)
        return flapfe__fail(FLAPFE_EMESH,
                           "%s: element %zu refers to node %zu, but there are %zu "
                           "nodes",
                           FN, e, conn[4 * e + k], nn);
  flapfe_mesh *m = flapfe__calloc(1, sizeof *m);
  if (!m) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", FN);
  m->nn = nn, m->ne = ne;
  m->xy = flapfe__calloc(nn, 2 * sizeof(double));
  m->conn = flapfe__calloc(ne, 4 * sizeof(size_t));
  m->sec = flapfe__calloc(ne, sizeof(size_t));
  m->clamped = flapfe__calloc(nn, 1);
  key2 *keys = flapfe__calloc(nn, sizeof(key2));
  unsigned char *used = flapfe__calloc(nn, 1);
  int st = FLAPFE_OK;
  if (!m->xy || !m->conn || !m->sec || !m->clamped || !keys || !used) {
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", FN);
    goto fail;
  }
  memcpy(m->xy, xy, 2 * nn * sizeof(double));
  memcpy(m->conn, conn, 4 * ne * sizeof(size_t));
  for (size_t e = 0; e < ne; ++e) m->sec[e] = FLAPFE_NO_SECTION;
  {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (size_t i = 0; i < nn; ++i) {
      x0 = fmin(x0, xy[2 * i]), x1 = fmax(x1, xy[2 * i]);
      y0 = fmin(y0, xy[2 * i + 1]), y1 = fmax(y1, xy[2 * i + 1]);
    }
    m->bbox[0] = x0, m->bbox[1] = x1, m->bbox[2] = y0, m->bbox[3] = y1;
  }
  const double ext = fmax(m->bbox[1] - m->bbox[0], m->bbox[3] - m->bbox[2]);
  const double tol = 1e-9 * (ext > 0 ? ext : 1.0);
  for (size_t e = 0; e < ne; ++e) {
    size_t *c = m->conn + 4 * e;
    for (int k = 0; k < 4; ++k)
      for (int l = k + 1; l < 4; ++l)
        if (c[k] == c[l]) {
          st = flapfe__fail(FLAPFE_EMESH, "%s: element %zu uses node %zu twice", FN,
                           e, c[k]);
          goto fail;
        }
    const char *why = "";
    if (normalise_element(m->xy, c, tol, &why)) {
      st = flapfe__fail(FLAPFE_EMESH, "%s: element %zu %s", FN, e, why);
      goto fail;
    }
    for (int k = 0; k < 4; ++k) used[c[k]] = 1;
  }
  for (size_t i = 0; i < nn; ++i)
    if (!used[i]) {
      st = flapfe__fail(FLAPFE_EMESH, "%s: node %zu is used by no element", FN, i);
      goto fail;
    }
  /* Coincident nodes: sort by rounded coordinates and compare neighbours. */
  for (size_t i = 0; i < nn; ++i) {
    keys[i].a = nearbyint(xy[2 * i] / tol);
    keys[i].b = nearbyint(xy[2 * i + 1] / tol);
    keys[i].i = i;
  }
  qsort(keys, nn, sizeof *keys, cmp_key2);
  for (size_t i = 1; i < nn; ++i)
    if (fabs(keys[i].a - keys[i - 1].a) <= 1.0 &&
        fabs(keys[i].b - keys[i - 1].b) <= 1.0) {
      size_t p = keys[i - 1].i, q = keys[i].i;
      st = flapfe__fail(FLAPFE_EMESH, "%s: nodes %zu and %zu coincide", FN,
                       p < q ? p : q, p < q ? q : p);
      goto fail;
    }
  st = check_geometry(m, tol);
  if (st) goto fail;
  flapfe__free(keys);
  flapfe__free(used);
  *out = m;
  return FLAPFE_OK;
fail:
  flapfe__free(keys);
  flapfe__free(used);
  flapfe_mesh_free(m);
  return st;
}
