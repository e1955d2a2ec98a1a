/* Mesh handle: construction, queries, sections and clamps. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "flapfe/abi.h"
#include "assembly.h"

static flapfe_mesh *mesh_alloc(size_t nn, size_t ne) {
  flapfe_mesh *m = flapfe__calloc(1, sizeof *m);
  if (!m) return NULL;
  size_t n2, n4;
  if (flapfe__mul_size(nn, 2, &n2) || flapfe__mul_size(ne, 4, &n4)) {
    flapfe__free(m);
    return NULL;
  }
  m->nn = nn, m->ne = ne;
  m->xy = flapfe__calloc(n2, sizeof(double));
  m->conn = flapfe__calloc(n4, sizeof(size_t));
  m->sec = flapfe__calloc(ne, sizeof(size_t));
  m->clamped = flapfe__calloc(nn, 1);
  if (!m->xy || !m->conn || !m->sec || !m->clamped) {
    flapfe_mesh_free(m);
    return NULL;
  }
  for (size_t e = 0; e < ne; ++e) m->sec[e] = FLAPFE_NO_SECTION;
  return m;
}

static void mesh_bbox(flapfe_mesh *m) {
  m->bbox[0] = m->bbox[2] = INFINITY;
  m->bbox[1] = m->bbox[3] = -INFINITY;
  for (size_t i = 0; i < m->nn; ++i) {
    const double x = m->xy[2 * i], y = m->xy[2 * i + 1];
    if (x < m->bbox[0]) m->bbox[0] = x;
    if (x > m->bbox[1]) m->bbox[1] = x;
    if (y < m->bbox[2]) m->bbox[2] = y;
    if (y > m->bbox[3]) m->bbox[3] = y;
  }
}

void flapfe_mesh_free(flapfe_mesh *m) {
  if (!m) return;
  flapfe__free(m->xy);
  flapfe__free(m->conn);
  flapfe__free(m->sec);
  flapfe__free(m->secs);
  flapfe__free(m->clamped);
  flapfe__free(m);
}

flapfe_mesh *flapfe__mesh_clone(const flapfe_mesh *s) {
  flapfe_mesh *m = mesh_alloc(s->nn, s->ne);
  if (!m) return NULL;
  memcpy(m->xy, s->xy, 2 * s->nn * sizeof(double));
  memcpy(m->conn, s->conn, 4 * s->ne * sizeof(size_t));
  memcpy(m->sec, s->sec, s->ne * sizeof(size_t));
  memcpy(m->clamped, s->clamped, s->nn);
  m->nclamped = s->nclamped;
  memcpy(m->bbox, s->bbox, sizeof m->bbox);
  if (s->nsec) {
    m->secs = flapfe__calloc(s->nsec, sizeof(flapfe_section));
    if (!m->secs) {
      flapfe_mesh_free(m);
      return NULL;
    }
    memcpy(m->secs, s->secs, s->nsec * sizeof(flapfe_section));
    m->nsec = m->capsec = s->nsec;
  }
  return m;
}

/* ---- tensor grid ------------------------------------------------------- */

static int check_axis(const char *fn, const char *name, const double *c,
                      size_t n) {
  if (!c) return flapfe__fail(FLAPFE_EINVAL, "%s: argument '%s' is NULL", fn, name);
  if (n < 2)
    return flapfe__fail(FLAPFE_EMESH, "%s: %s needs at least 2 coordinates, got %zu",
                       fn, name, n);
  for (size_t i = 0; i < n; ++i) {
    if (!isfinite(c[i]))
      return flapfe__fail(FLAPFE_EMESH, "%s: %s[%zu] = %g is not finite", fn, name,
                         i, c[i]);
    if (i > 0 && !(c[i] > c[i - 1]))
      return flapfe__fail(FLAPFE_EMESH,
                         "%s: %s is not strictly increasing at index %zu "
                         "(%g after %g)",
                         fn, name, i, c[i], c[i - 1]);
  }
  return FLAPFE_OK;
}

/* Shared by both grid constructors: keep[c] already decided per cell. */
static int grid_build(const char *fn, const double *x, size_t nx, const double *y,
                      size_t ny, unsigned char *keep, flapfe_mesh **out) {
  const size_t cx = nx - 1, cy = ny - 1;
  size_t ngrid;
  if (flapfe__mul_size(nx, ny, &ngrid))
    return flapfe__fail(FLAPFE_ENOMEM, "%s: grid %zu x %zu overflows", fn, nx, ny);
  size_t *id = flapfe__calloc(ngrid, sizeof(size_t));
  if (!id) return flapfe__fail(FLAPFE_ENOMEM, "%s: grid %zu x %zu too large", fn, nx, ny);
  size_t ne = 0;
  for (size_t j = 0; j < cy; ++j)
    for (size_t i = 0; i < cx; ++i)
      if (keep[i + j * cx]) {
        ++ne;
        id[i + j * nx] = id[i + 1 + j * nx] = id[i + 1 + (j + 1) * nx] =
            id[i + (j + 1) * nx] = 1;
      }
  if (ne == 0) {
    flapfe__free(id);
    return flapfe__fail(FLAPFE_EMESH, "%s: the mask leaves no cell present", fn);
  }
  size_t nn = 0;
  for (size_t g = 0; g < ngrid; ++g) id[g] = id[g] ? nn++ : (size_t)-1;
  flapfe_mesh *m = mesh_alloc(nn, ne);
  if (!m) {
    flapfe__free(id);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  for (size_t j = 0; j < ny; ++j)
    for (size_t i = 0; i < nx; ++i) {
      const size_t k = id[i + j * nx];
      if (k != (size_t)-1) m->xy[2 * k] = x[i], m->xy[2 * k + 1] = y[j];
    }
  size_t e = 0;
  for (size_t j = 0; j < cy; ++j)
    for (size_t i = 0; i < cx; ++i)
      if (keep[i + j * cx]) {
        size_t *c = m->conn + 4 * e++;
        c[0] = id[i + j * nx];
        c[1] = id[i + 1 + j * nx];
        c[2] = id[i + 1 + (j + 1) * nx];
        c[3] = id[i + (j + 1) * nx];
      }
  flapfe__free(id);
  mesh_bbox(m);
  *out = m;
  return FLAPFE_OK;
}

static int grid_common(const char *fn, const double *x, size_t nx,
                       const double *y, size_t ny, const unsigned char *mask,
                       flapfe_cell_fn keepfn, void *user, flapfe_mesh **out) {
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  int st;
  if ((st = check_axis(fn, "x", x, nx)) || (st = check_axis(fn, "y", y, ny)))
    return st;
  size_t ncell;
  if (flapfe__mul_size(nx - 1, ny - 1, &ncell))
    return flapfe__fail(FLAPFE_ENOMEM, "%s: grid %zu x %zu overflows", fn, nx, ny);
  unsigned char *keep = flapfe__calloc(ncell, 1);
  if (!keep) return flapfe__fail(FLAPFE_ENOMEM, "%s: grid %zu x %zu too large", fn, nx, ny);
  for (size_t j = 0; j < ny - 1; ++j)
    for (size_t i = 0; i < nx - 1; ++i) {
      const size_t c = i + j * (nx - 1);
      if (keepfn) {
        int r = keepfn(i, j, x[i], x[i + 1], y[j], y[j + 1], user);
        if (r < 0) {
          flapfe__free(keep);
          return flapfe__fail(FLAPFE_ECALLBACK,
                             "%s: cell predicate returned %d for cell (%zu, %zu)",
                             fn, r, i, j);
        }
        keep[c] = r != 0;
      } else {
        keep[c] = mask ? mask[c] != 0 : 1;
      }
    }
  st = grid_build(fn, x, nx, y, ny, keep, out);
  flapfe__free(keep);
  return st;
}

int flapfe_mesh_create_grid(const double *x, size_t nx, const double *y,
                            size_t ny, const unsigned char *mask, size_t mask_len,
                            flapfe_mesh **out) {
  static const char fn[] = "flapfe_mesh_create_grid";
  if (out) *out = NULL;
  /* the mask is per cell: a mask of another size would scramble the planform */
  if (!mask && mask_len)
    return flapfe__fail(FLAPFE_EINVAL, "%s: mask is NULL but mask_len = %zu", fn, mask_len);
  if (mask && nx >= 2 && ny >= 2 && mask_len != (nx - 1) * (ny - 1))
    return flapfe__fail(FLAPFE_EINVAL,
                       "%s: mask_len = %zu, but a grid of %zu x %zu lines has %zu x %zu = %zu "
                       "cells (the mask is per cell, i fastest)", fn, mask_len, nx, ny,
                       nx - 1, ny - 1, (nx - 1) * (ny - 1));
  return grid_common(fn, x, nx, y, ny, mask, NULL, NULL, out);
}

int flapfe_mesh_create_grid_where(const double *x, size_t nx, const double *y,
                                  size_t ny, flapfe_cell_fn keep, void *user,
                                  flapfe_mesh **out) {
  static const char fn[] = "flapfe_mesh_create_grid_where";
  if (!keep) {
    if (out) *out = NULL;
    return flapfe__fail(FLAPFE_EINVAL, "%s: argument 'keep' is NULL", fn);
  }
  return grid_common(fn, x, nx, y, ny, NULL, keep, user, out);
}

/* ---- queries ----------------------------------------------------------- */

size_t flapfe_mesh_node_count(const flapfe_mesh *m) { return m ? m->nn : 0; }
size_t flapfe_mesh_element_count(const flapfe_mesh *m) { return m ? m->ne : 0; }
size_t flapfe_mesh_clamped_count(const flapfe_mesh *m) {
  return m ? m->nclamped : 0;
}

int flapfe_mesh_node_xy(const flapfe_mesh *m, size_t node, double xy[2]) {
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(xy, "xy");
  if (node >= m->nn)
    return flapfe__fail(FLAPFE_ERANGE, "flapfe_mesh_node_xy: node %zu >= %zu nodes",
                       node, m->nn);
  xy[0] = m->xy[2 * node], xy[1] = m->xy[2 * node + 1];
  return FLAPFE_OK;
}

int flapfe_mesh_nodes_xy(const flapfe_mesh *m, double *xy, size_t len) {
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(xy, "xy");
  if (len / 2 < m->nn)
    return flapfe__fail(FLAPFE_EINVAL, "flapfe_mesh_nodes_xy: len = %zu < 2 x %zu nodes", len,
                        m->nn);
  memcpy(xy, m->xy, 2 * m->nn * sizeof *xy);
  return FLAPFE_OK;
}

int flapfe_mesh_element_nodes(const flapfe_mesh *m, size_t e, size_t nodes[4]) {
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(nodes, "nodes");
  if (e >= m->ne)
    return flapfe__fail(FLAPFE_ERANGE,
                       "flapfe_mesh_element_nodes: element %zu >= %zu elements", e,
                       m->ne);
  memcpy(nodes, m->conn + 4 * e, 4 * sizeof(size_t));
  return FLAPFE_OK;
}

int flapfe_mesh_bbox(const flapfe_mesh *m, double bbox[4]) {
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(bbox, "bbox");
  memcpy(bbox, m->bbox, sizeof m->bbox);
  return FLAPFE_OK;
}

int flapfe_mesh_node_clamped(const flapfe_mesh *m, size_t node, int *clamped) {
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(clamped, "clamped");
  if (node >= m->nn)
    return flapfe__fail(FLAPFE_ERANGE,
                       "flapfe_mesh_node_clamped: node %zu >= %zu nodes", node,
                       m->nn);
  *clamped = m->clamped[node];
  return FLAPFE_OK;
}

/* ---- sections ---------------------------------------------------------- */

static size_t section_intern(flapfe_mesh *m, const flapfe_section *s) {
  for (size_t k = 0; k < m->nsec; ++k)
    if (memcmp(&m->secs[k].mat, &s->mat, sizeof s->mat) == 0 &&
        m->secs[k].h == s->h && m->secs[k].z0 == s->z0)
      return k;
  if (m->nsec == m->capsec) {
    size_t cap = m->capsec ? 2 * m->capsec : 4;
    flapfe_section *p = flapfe__calloc(cap, sizeof *p);
    if (!p) return FLAPFE_NO_SECTION;
    if (m->nsec) memcpy(p, m->secs, m->nsec * sizeof *p);
    flapfe__free(m->secs);
    m->secs = p, m->capsec = cap;
  }
  m->secs[m->nsec] = *s;
  return m->nsec++;
}

int flapfe_mesh_set_section(flapfe_mesh *m, size_t elem,
                            const flapfe_material *mat, double h, double offset) {
  static const char fn[] = "flapfe_mesh_set_section";
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(mat, "mat");
  if (elem != FLAPFE_ALL_ELEMENTS && elem >= m->ne)
    return flapfe__fail(FLAPFE_ERANGE, "%s: element %zu >= %zu elements", fn, elem,
                       m->ne);
  if (!isfinite(h) || h <= 0.0)
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: thickness h = %g must be finite and > 0",
                       fn, h);
  if (!isfinite(offset))
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: offset = %g is not finite", fn,
                       offset);
  flapfe_section s;
  memset(&s, 0, sizeof s);
  s.mat = *mat, s.h = h, s.z0 = offset;
  flapfe__section_from_q(mat->q, h, offset, s.A, s.B, s.D);
  s.rho_h = mat->rho * h;
  if (!flapfe__all_finite(s.A, 9) || !flapfe__all_finite(s.B, 9) || !flapfe__all_finite(s.D, 9) ||
      !isfinite(s.rho_h))
    return flapfe__fail(FLAPFE_EMATERIAL, "%s: the section overflows (h = %g, offset = %g: "
                       "A, B, D or rho h is not finite)", fn, h, offset);
  const size_t k = section_intern(m, &s);
  if (k == FLAPFE_NO_SECTION)
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  if (elem == FLAPFE_ALL_ELEMENTS)
    for (size_t e = 0; e < m->ne; ++e) m->sec[e] = k;
  else
    m->sec[elem] = k;
  return FLAPFE_OK;
}

int flapfe_mesh_element_section(const flapfe_mesh *m, size_t e, double *h,
                                double *offset, double *rho_h) {
  static const char fn[] = "flapfe_mesh_element_section";
  FLAPFE_CHECK_NULL(m, "mesh");
  if (e >= m->ne)
    return flapfe__fail(FLAPFE_ERANGE, "%s: element %zu >= %zu elements", fn, e,
                       m->ne);
  if (m->sec[e] == FLAPFE_NO_SECTION)
    return flapfe__fail(FLAPFE_ESTATE, "%s: element %zu has no section", fn, e);
  const flapfe_section *s = &m->secs[m->sec[e]];
  if (h) *h = s->h;
  if (offset) *offset = s->z0;
  if (rho_h) *rho_h = s->rho_h;
  return FLAPFE_OK;
}

/* ---- node sets and clamps --------------------------------------------- */

int flapfe_mesh_find_nodes_on_line(const flapfe_mesh *m, flapfe_axis axis,
                                   double value, double tol, size_t *idx,
                                   size_t cap, size_t *count) {
  static const char fn[] = "flapfe_mesh_find_nodes_on_line";
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(count, "count");
  if (axis != FLAPFE_AXIS_X && axis != FLAPFE_AXIS_Y)
    return flapfe__fail(FLAPFE_EINVAL, "%s: axis %d is neither x (0) nor y (1)", fn,
                       (int)axis);
  if (!isfinite(value) || !isfinite(tol) || tol < 0.0)
    return flapfe__fail(FLAPFE_EINVAL,
                       "%s: value = %g and tol = %g must be finite, tol >= 0", fn,
                       value, tol);
  if (cap > 0 && !idx)
    return flapfe__fail(FLAPFE_EINVAL, "%s: idx is NULL but cap = %zu", fn, cap);
  size_t n = 0;
  for (size_t i = 0; i < m->nn; ++i)
    if (fabs(m->xy[2 * i + (size_t)axis] - value) <= tol) {
      if (n < cap) idx[n] = i;
      ++n;
    }
  *count = n;
  return FLAPFE_OK;
}

int flapfe_mesh_find_nodes_where(const flapfe_mesh *m, flapfe_node_fn pred,
                                 void *user, size_t *idx, size_t cap,
                                 size_t *count) {
  static const char fn[] = "flapfe_mesh_find_nodes_where";
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(pred, "pred");
  FLAPFE_CHECK_NULL(count, "count");
  if (cap > 0 && !idx)
    return flapfe__fail(FLAPFE_EINVAL, "%s: idx is NULL but cap = %zu", fn, cap);
  size_t n = 0;
  for (size_t i = 0; i < m->nn; ++i) {
    int r = pred(i, m->xy[2 * i], m->xy[2 * i + 1], user);
    if (r < 0)
      return flapfe__fail(FLAPFE_ECALLBACK, "%s: predicate returned %d at node %zu",
                         fn, r, i);
    if (r) {
      if (n < cap) idx[n] = i;
      ++n;
    }
  }
  *count = n;
  return FLAPFE_OK;
}

int flapfe_mesh_clamp_nodes(flapfe_mesh *m, const size_t *idx, size_t n) {
  static const char fn[] = "flapfe_mesh_clamp_nodes";
  FLAPFE_CHECK_NULL(m, "mesh");
  if (n > 0 && !idx)
    return flapfe__fail(FLAPFE_EINVAL, "%s: idx is NULL but n = %zu", fn, n);
  for (size_t k = 0; k < n; ++k)
    if (idx[k] >= m->nn)
      return flapfe__fail(FLAPFE_ERANGE, "%s: idx[%zu] = %zu >= %zu nodes", fn, k,
                         idx[k], m->nn);
  for (size_t k = 0; k < n; ++k)
    if (!m->clamped[idx[k]]) m->clamped[idx[k]] = 1, ++m->nclamped;
  return FLAPFE_OK;
}

int flapfe_mesh_clamp_line(flapfe_mesh *m, flapfe_axis axis, double value,
                           double tol, size_t *n_found) {
  static const char fn[] = "flapfe_mesh_clamp_line";
  FLAPFE_CHECK_NULL(m, "mesh");
  if (!isfinite(value) || !isfinite(tol) || tol < 0)
    return flapfe__fail(FLAPFE_EINVAL, "%s: value = %g and tol = %g must be finite, tol >= 0", fn,
                       value, tol);
  if ((int)axis != FLAPFE_AXIS_X && (int)axis != FLAPFE_AXIS_Y)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown axis %d", fn, (int)axis);
  size_t n = 0;
  int st = flapfe_mesh_find_nodes_on_line(m, axis, value, tol, NULL, 0, &n);
  if (st) return st;
  if (n == 0)
    return flapfe__fail(FLAPFE_EINVAL, "%s: no node on %c = %g within tolerance %g",
                       fn, axis == FLAPFE_AXIS_X ? 'x' : 'y', value, tol);
  for (size_t i = 0; i < m->nn; ++i)
    if (fabs(m->xy[2 * i + (size_t)axis] - value) <= tol && !m->clamped[i])
      m->clamped[i] = 1, ++m->nclamped;
  if (n_found) *n_found = n;
  return FLAPFE_OK;
}
