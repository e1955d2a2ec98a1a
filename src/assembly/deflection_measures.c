/*
 * How far a state is from the linear plate's range (flapfe/model.h,
 * flapfe_model_deflection_measures): the largest slope, the largest
 * deflection against the span, and the largest bulge of an edge-supported
 * panel against its thickness.
 *
 * Panels are found once, at model creation: a panel is a connected set of
 * elements of one section (elements sharing a node) whose support nodes -
 * its clamped nodes and its nodes on elements of a stiffer section (D11
 * larger by half), its frame - do not all lie on one line. Its bulge is
 * its nodes' largest |w - plane| for the least-squares plane through the
 * support nodes' w, measured over the panel's thickness. A wing of one
 * section clamped along its root has no panel; a plate clamped all round
 * is one; the insect wing's Mylar cells bounded by aluminium veins are
 * panels, its aluminium frame is not.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"

void flapfe__panels_free(flapfe_panels *p) {
  flapfe__free(p->ptr), flapfe__free(p->nodes), flapfe__free(p->sptr), flapfe__free(p->snodes), flapfe__free(p->h);
  memset(p, 0, sizeof *p);
}

static size_t find(size_t *parent, size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/* Whether the support nodes span a plane (not all on one line), by the
 * smallest eigenvalue of their centred 2 x 2 position covariance against
 * the largest. */
static int spans_plane(const flapfe_mesh *m, const size_t *s, size_t ns) {
  if (ns < 3) return 0;
  double cx = 0, cy = 0, sxx = 0, syy = 0, sxy = 0;
  for (size_t k = 0; k < ns; ++k) cx += m->xy[2 * s[k]], cy += m->xy[2 * s[k] + 1];
  cx /= (double)ns, cy /= (double)ns;
  for (size_t k = 0; k < ns; ++k) {
    const double dx = m->xy[2 * s[k]] - cx, dy = m->xy[2 * s[k] + 1] - cy;
    sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
  }
  const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
  const double lmin = 0.5 * (tr - sqrt(fmax(tr * tr - 4.0 * det, 0.0)));
  return tr > 0.0 && lmin > 1e-6 * tr;
}

/* Visits region r's distinct nodes: appends them to nodes (if not NULL)
 * and its support nodes to sup (if not NULL); counts both. */
static void region_nodes(const flapfe_mesh *m, const size_t *rel, size_t e0, size_t e1,
                         const double *dmax, unsigned char *seen, size_t *nodes, size_t *nn,
                         size_t *sup, size_t *ns) {
  const double d = m->secs[m->sec[rel[e0]]].D[0];
  *nn = *ns = 0;
  for (size_t a = e0; a < e1; ++a)
    for (int k = 0; k < 4; ++k) {
      const size_t v = m->conn[4 * rel[a] + (size_t)k];
      if (seen[v]) continue;
      seen[v] = 1;
      if (nodes) nodes[*nn] = v;
      ++*nn;
      if (m->clamped[v] || dmax[v] > 1.5 * d) {
        if (sup) sup[*ns] = v;
        ++*ns;
      }
    }
  for (size_t a = e0; a < e1; ++a) /* clear the marks */
    for (int k = 0; k < 4; ++k) seen[m->conn[4 * rel[a] + (size_t)k]] = 0;
}

int flapfe__panels_build(const flapfe_mesh *m, flapfe_panels *out) {
  memset(out, 0, sizeof *out);
  const size_t ne = m->ne, nn = m->nn;
  size_t *parent = flapfe__calloc(ne + 1, sizeof(size_t));
  size_t *cnt = flapfe__calloc(nn + 2, sizeof(size_t)), *lst = flapfe__calloc(4 * ne + 1, sizeof(size_t));
  size_t *reg = flapfe__calloc(ne + 1, sizeof(size_t)), *rptr = NULL, *rel = NULL, *tmp = NULL;
  unsigned char *seen = flapfe__calloc(nn + 1, 1), *keep = NULL;
  double *dmax = flapfe__calloc(nn + 1, sizeof(double)); /* stiffest D11 at each node */
  size_t nr = 0;
  int st = -1;
  if (!parent || !cnt || !lst || !reg || !seen || !dmax) goto done;
  /* node -> elements (CSR) and the stiffest section at each node */
  for (size_t e = 0; e < ne; ++e)
    for (int k = 0; k < 4; ++k) {
      const size_t v = m->conn[4 * e + (size_t)k];
      ++cnt[v + 1];
      dmax[v] = fmax(dmax[v], m->secs[m->sec[e]].D[0]);
    }
  for (size_t i = 0; i < nn; ++i) cnt[i + 1] += cnt[i];
  for (size_t e = 0; e < ne; ++e)
    for (int k = 0; k < 4; ++k) lst[cnt[m->conn[4 * e + (size_t)k]]++] = e;
  for (size_t i = nn; i > 0; --i) cnt[i] = cnt[i - 1]; /* back to the starts */
  cnt[0] = 0;
  /* regions: elements of one section sharing a node (union-find) */
  for (size_t e = 0; e < ne; ++e) parent[e] = e;
  for (size_t i = 0; i < nn; ++i)
    for (size_t x = cnt[i]; x < cnt[i + 1]; ++x)
      for (size_t y = x + 1; y < cnt[i + 1]; ++y)
        if (m->sec[lst[x]] == m->sec[lst[y]]) {
          const size_t ra = find(parent, lst[x]), rb = find(parent, lst[y]);
          if (ra != rb) parent[ra] = rb;
        }
  for (size_t e = 0; e < ne; ++e) reg[e] = ne;
  for (size_t e = 0; e < ne; ++e) {
    const size_t r = find(parent, e);
    if (reg[r] == ne) reg[r] = nr++;
    reg[e] = reg[r];
  }
  /* the elements of each region (counting sort) */
  if (!(rptr = flapfe__calloc(nr + 2, sizeof(size_t))) || !(rel = flapfe__calloc(ne + 1, sizeof(size_t))) ||
      !(keep = flapfe__calloc(nr + 1, 1)) || !(tmp = flapfe__calloc(nn + 1, sizeof(size_t))))
    goto done;
  for (size_t e = 0; e < ne; ++e) ++rptr[reg[e] + 1];
  for (size_t r = 0; r < nr; ++r) rptr[r + 1] += rptr[r];
  for (size_t e = 0; e < ne; ++e) rel[rptr[reg[e]]++] = e;
  for (size_t r = nr; r > 0; --r) rptr[r] = rptr[r - 1];
  rptr[0] = 0;
  /* pass 1: which regions are panels (their supports span a plane), sizes */
  size_t np = 0, tn = 0, ts = 0;
  for (size_t r = 0; r < nr; ++r) {
    size_t a, b;
    region_nodes(m, rel, rptr[r], rptr[r + 1], dmax, seen, NULL, &a, tmp, &b);
    if ((keep[r] = (unsigned char)spans_plane(m, tmp, b))) ++np, tn += a, ts += b;
  }
  /* pass 2: fill */
  if (!(out->ptr = flapfe__calloc(np + 1, sizeof(size_t))) ||
      !(out->sptr = flapfe__calloc(np + 1, sizeof(size_t))) ||
      !(out->h = flapfe__calloc(np + 1, sizeof(double))) ||
      !(out->nodes = flapfe__calloc(tn + 1, sizeof(size_t))) ||
      !(out->snodes = flapfe__calloc(ts + 1, sizeof(size_t))))
    goto done;
  for (size_t r = 0, p = 0; r < nr; ++r) {
    if (!keep[r]) continue;
    size_t a, b;
    region_nodes(m, rel, rptr[r], rptr[r + 1], dmax, seen, out->nodes + out->ptr[p], &a,
                 out->snodes + out->sptr[p], &b);
    out->h[p] = m->secs[m->sec[rel[rptr[r]]]].h;
    out->ptr[p + 1] = out->ptr[p] + a, out->sptr[p + 1] = out->sptr[p] + b;
    ++p;
  }
  out->n = np;
  st = 0;
done:
  flapfe__free(parent), flapfe__free(cnt), flapfe__free(lst), flapfe__free(reg), flapfe__free(rptr), flapfe__free(rel), flapfe__free(tmp), flapfe__free(seen);
  flapfe__free(keep), flapfe__free(dmax);
  if (st) flapfe__panels_free(out);
  return st;
}

int flapfe_model_deflection_measures(const flapfe_model *mo, const double *q,
                                     flapfe_deflection_measures *out) {
  static const char fn[] = "flapfe_model_deflection_measures";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(q, "q");
  int st = flapfe__output_check(out, sizeof(size_t) + 4 * sizeof(double), fn, "out");
  if (st) return st;
  for (size_t i = 0; i < mo->ndof; ++i)
    if (!isfinite(q[i]))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: q[%zu] = %g is not finite", fn, i, q[i]);
  flapfe_deflection_measures r;
  flapfe__deflection_measures(mo, q, &r);
  flapfe__output_put(out, &r, sizeof r);
  return FLAPFE_OK;
}

/* NaN wins: the measures of a non-finite state are not finite. */
static double max_nan(double m, double a) { return a > m || a != a ? a : m; }

void flapfe__node_measures(const double *q, size_t p0, size_t p1, double out[3]) {
  double t = 0.0, wmax = 0.0, s2 = 0.0; /* the largest squared slope (one root at the end) */
  for (size_t p = p0; p < p1; ++p) {
    const double *d = q + 6 * p;
    const double wx = d[FLAPFE_DOF_WX], wy = d[FLAPFE_DOF_WY], w = fabs(d[FLAPFE_DOF_W]);
    t = max_nan(max_nan(max_nan(t, fabs(d[FLAPFE_DOF_U])), fabs(d[FLAPFE_DOF_V])), w);
    wmax = max_nan(wmax, w), s2 = max_nan(s2, wx * wx + wy * wy);
  }
  out[0] = t, out[1] = wmax, out[2] = sqrt(s2);
}

/* Panel p's least-squares plane w = cw + b (x - cx) + c (y - cy) through its
 * supports' w. */
static void panel_plane(const flapfe_model *mo, size_t p, const double *q, double pl[5]) {
  const flapfe_mesh *m = mo->mesh;
  const flapfe_panels *P = &mo->panels;
  double cx = 0, cy = 0, cw = 0, sxx = 0, syy = 0, sxy = 0, sxw = 0, syw = 0;
  const size_t s0 = P->sptr[p], s1 = P->sptr[p + 1];
  for (size_t k = s0; k < s1; ++k) {
    const size_t v = P->snodes[k];
    cx += m->xy[2 * v], cy += m->xy[2 * v + 1], cw += q[6 * mo->pos[v] + FLAPFE_DOF_W];
  }
  const double ns = (double)(s1 - s0);
  cx /= ns, cy /= ns, cw /= ns;
  for (size_t k = s0; k < s1; ++k) {
    const size_t v = P->snodes[k];
    const double dx = m->xy[2 * v] - cx, dy = m->xy[2 * v + 1] - cy;
    const double dw = q[6 * mo->pos[v] + FLAPFE_DOF_W] - cw;
    sxx += dx * dx, syy += dy * dy, sxy += dx * dy, sxw += dx * dw, syw += dy * dw;
  }
  const double det = sxx * syy - sxy * sxy;
  pl[0] = cw, pl[1] = cx, pl[2] = cy;
  pl[3] = (syy * sxw - sxy * syw) / det, pl[4] = (sxx * syw - sxy * sxw) / det;
}

void flapfe__panel_bulges(const flapfe_model *mo, size_t p, const double *q, double *out) {
  const flapfe_mesh *m = mo->mesh;
  const flapfe_panels *P = &mo->panels;
  double pl[5];
  panel_plane(mo, p, q, pl);
  for (size_t k = P->ptr[p]; k < P->ptr[p + 1]; ++k) {
    const size_t v = P->nodes[k];
    const double w = q[6 * mo->pos[v] + FLAPFE_DOF_W];
    out[k - P->ptr[p]] =
        (w - (pl[0] + pl[3] * (m->xy[2 * v] - pl[1]) + pl[4] * (m->xy[2 * v + 1] - pl[2]))) /
        P->h[p];
  }
}

double flapfe__panel_ratio(const flapfe_model *mo, size_t p, const double *q) {
  const flapfe_mesh *m = mo->mesh;
  const flapfe_panels *P = &mo->panels;
  double pl[5], bulge = 0.0;
  panel_plane(mo, p, q, pl);
  for (size_t k = P->ptr[p]; k < P->ptr[p + 1]; ++k) {
    const size_t v = P->nodes[k];
    const double w = q[6 * mo->pos[v] + FLAPFE_DOF_W];
    bulge = fmax(bulge, fabs(w - (pl[0] + pl[3] * (m->xy[2 * v] - pl[1]) +
                                  pl[4] * (m->xy[2 * v + 1] - pl[2]))));
  }
  return bulge / P->h[p];
}

void flapfe__deflection_finish(const flapfe_model *mo, double wmax, double slope, double pr,
                               flapfe_deflection_measures *r) {
  const flapfe_mesh *m = mo->mesh;
  const double span = fmax(m->bbox[1] - m->bbox[0], m->bbox[3] - m->bbox[2]);
  memset(r, 0, sizeof *r);
  r->struct_size = sizeof *r;
  r->max_slope = slope;
  r->max_deflection = wmax;
  r->deflection_ratio = wmax / span;
  r->panel_ratio = pr;
  r->linear_range_exceeded = slope > FLAPFE_LINEAR_SLOPE || pr > FLAPFE_LINEAR_PANEL;
  r->model_range_exceeded = mo->opts.geometry == FLAPFE_GEOMETRY_LINEAR
                                ? r->linear_range_exceeded
                                : slope > FLAPFE_VONKARMAN_SLOPE;
}

void flapfe__deflection_measures(const flapfe_model *mo, const double *q,
                                 flapfe_deflection_measures *r) {
  double nm[3];
  flapfe__node_measures(q, 0, mo->mesh->nn, nm);
  double pr = 0.0;
  for (size_t p = 0; p < mo->panels.n; ++p) pr = fmax(pr, flapfe__panel_ratio(mo, p, q));
  flapfe__deflection_finish(mo, nm[1], nm[2], pr, r);
}
