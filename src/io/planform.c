/*
 * Planforms from outlines (flapfe/planform.h): an outline polygon and
 * material regions turned into a wing grid of axis-aligned cells, with the
 * staircase's area error measured by clipping the outline against each cell.
 */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "flapfe/planform.h"

#define MAX_GRID_CELLS 4000000u
#define MAX_POINTS 1000000u
#define MAX_REGIONS 256u

typedef struct region {
  double *xy;
  size_t n;
  double width;
  char code;
  unsigned across;
  double box[4]; /* x0 x1 y0 y1 */
} region;

struct flapfe_planform {
  double *xy;
  size_t n;
  char base;
  double box[4];
  double area;
  region *reg;
  size_t nreg;
};

void flapfe_planform_grid_options_init(flapfe_planform_grid_options *o, size_t size) {
  const flapfe_planform_grid_options d = FLAPFE_PLANFORM_GRID_OPTIONS_INIT;
  flapfe__options_init(o, size, &d, sizeof d);
}

static double shoelace(const double *xy, size_t n) {
  double a = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const size_t l = (k + 1) % n;
    a += xy[2 * k] * xy[2 * l + 1] - xy[2 * l] * xy[2 * k + 1];
  }
  return 0.5 * a;
}

static double orient(const double *a, const double *b, const double *c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* Do segments ab and cd cross or touch? */
static int segments_meet(const double *a, const double *b, const double *c, const double *d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
               o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return 1;
  /* collinear overlaps */
  const double *p[4] = {c, d, a, b}, *s0[4] = {a, a, c, c}, *s1[4] = {b, b, d, d};
  const double o[4] = {o1, o2, o3, o4};
  for (int k = 0; k < 4; ++k)
    if (o[k] == 0.0 && fmin(s0[k][0], s1[k][0]) <= p[k][0] && p[k][0] <= fmax(s0[k][0], s1[k][0]) &&
        fmin(s0[k][1], s1[k][1]) <= p[k][1] && p[k][1] <= fmax(s0[k][1], s1[k][1]))
      return 1;
  return 0;
}

/* Copies points, drops a repeated closing point, checks finiteness and, for
 * polygons, area and simplicity. */
static int take_points(const double *xy, size_t n, int polygon, const char *fn, const char *what,
                       double **out, size_t *nout, double box[4]) {
  if (!xy) return flapfe__fail(FLAPFE_EINVAL, "%s: the %s's points are NULL", fn, what);
  if (n > MAX_POINTS) return flapfe__fail(FLAPFE_EINVAL, "%s: %zu points is too many", fn, n);
  for (size_t k = 0; k < 2 * n; ++k)
    if (!isfinite(xy[k]))
      return flapfe__fail(FLAPFE_EINVAL, "%s: the %s's point %zu is not finite", fn, what, k / 2);
  if (polygon && n > 3 && xy[0] == xy[2 * n - 2] && xy[1] == xy[2 * n - 1]) --n;
  const size_t need = polygon ? 3 : 2;
  if (n < need)
    return flapfe__fail(FLAPFE_EINVAL, "%s: the %s needs at least %zu points (has %zu)", fn, what,
                       need, n);
  for (size_t k = 0; k + 1 < n + (polygon ? 1 : 0); ++k) {
    const size_t l = (k + 1) % n;
    if (xy[2 * k] == xy[2 * l] && xy[2 * k + 1] == xy[2 * l + 1])
      return flapfe__fail(FLAPFE_EINVAL, "%s: the %s's points %zu and %zu coincide", fn, what, k, l);
  }
  if (polygon) {
    if (n <= 20000) /* O(n^2): checked up to 20 000 points */
      for (size_t a = 0; a < n; ++a)
        for (size_t b = a + 2; b < n; ++b) {
          if (a == 0 && b == n - 1) continue; /* adjacent through the closure */
          const size_t a1 = a + 1, b1 = (b + 1) % n;
          if (segments_meet(xy + 2 * a, xy + 2 * a1, xy + 2 * b, xy + 2 * b1))
            return flapfe__fail(FLAPFE_EINVAL, "%s: the %s is not simple: edges %zu and %zu cross",
                               fn, what, a, b);
        }
    const double area = fabs(shoelace(xy, n));
    if (!(area > 0.0))
      return flapfe__fail(FLAPFE_EINVAL, "%s: the %s has no area", fn, what);
    if (!isfinite(area))
      return flapfe__fail(FLAPFE_EINVAL, "%s: the %s's area overflows: its coordinates are too "
                          "large", fn, what);
  }
  double *c = flapfe__calloc(2 * n, sizeof(double));
  if (!c) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  memcpy(c, xy, 2 * n * sizeof(double));
  box[0] = box[1] = c[0], box[2] = box[3] = c[1];
  for (size_t k = 1; k < n; ++k) {
    box[0] = fmin(box[0], c[2 * k]), box[1] = fmax(box[1], c[2 * k]);
    box[2] = fmin(box[2], c[2 * k + 1]), box[3] = fmax(box[3], c[2 * k + 1]);
  }
  if (!isfinite(box[1] - box[0]) || !isfinite(box[3] - box[2])) {
    flapfe__free(c);
    return flapfe__fail(FLAPFE_EINVAL, "%s: the %s's extent overflows", fn, what);
  }
  *out = c, *nout = n;
  return FLAPFE_OK;
}

static int valid_code(char c) { return isgraph((unsigned char)c) && c != '.' && c != '#'; }

int flapfe_planform_create(const double *xy, size_t n, char base_code, flapfe_planform **out) {
  static const char fn[] = "flapfe_planform_create";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  if (!valid_code(base_code))
    return flapfe__fail(FLAPFE_EINVAL, "%s: base_code 0x%02x must be printable, not '.' or '#'",
                       fn, (unsigned)(unsigned char)base_code);
  flapfe_planform *pf = flapfe__calloc(1, sizeof *pf);
  if (!pf) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  const int st = take_points(xy, n, 1, fn, "outline", &pf->xy, &pf->n, pf->box);
  if (st) {
    flapfe__free(pf);
    return st;
  }
  pf->base = base_code;
  pf->area = fabs(shoelace(pf->xy, pf->n));
  *out = pf;
  return FLAPFE_OK;
}

void flapfe_planform_free(flapfe_planform *pf) {
  if (!pf) return;
  for (size_t k = 0; k < pf->nreg; ++k) flapfe__free(pf->reg[k].xy);
  flapfe__free(pf->reg);
  flapfe__free(pf->xy);
  flapfe__free(pf);
}

int flapfe_planform_add_region(flapfe_planform *pf, const flapfe_region *host) {
  static const char fn[] = "flapfe_planform_add_region";
  FLAPFE_CHECK_NULL(pf, "planform");
  FLAPFE_CHECK_NULL(host, "region");
  flapfe_region rr = {sizeof rr, NULL, 0, 0.0, 0, 1}; /* an older struct: one cell across */
  int st = flapfe__options_take(&rr, sizeof rr, host, offsetof(flapfe_region, cells_across), fn,
                               "region");
  if (st) return st;
  const flapfe_region *r = &rr;
  const unsigned across = r->cells_across ? r->cells_across : 1;
  if (!valid_code(r->code))
    return flapfe__fail(FLAPFE_EINVAL, "%s: code 0x%02x must be printable, not '.' or '#'", fn,
                       (unsigned)(unsigned char)r->code);
  if (!(r->width >= 0.0) || !isfinite(r->width))
    return flapfe__fail(FLAPFE_EINVAL, "%s: width = %g must be finite and >= 0", fn, r->width);
  if (across > 10000)
    return flapfe__fail(FLAPFE_EINVAL, "%s: cells_across = %u is more than 10000", fn, across);
  if (pf->nreg == MAX_REGIONS)
    return flapfe__fail(FLAPFE_ERANGE, "%s: at most %u regions", fn, MAX_REGIONS);
  region g;
  memset(&g, 0, sizeof g);
  const int polygon = r->width == 0.0;
  st = take_points(r->xy, r->n, polygon, fn, polygon ? "polygon" : "polyline", &g.xy, &g.n,
                       g.box);
  if (st) return st;
  g.width = r->width, g.code = r->code, g.across = across;
  if (!polygon) {
    g.box[0] -= 0.5 * g.width, g.box[1] += 0.5 * g.width;
    g.box[2] -= 0.5 * g.width, g.box[3] += 0.5 * g.width;
  }
  region *nr = flapfe__calloc(pf->nreg + 1, sizeof *nr);
  if (!nr) {
    flapfe__free(g.xy);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  if (pf->nreg) memcpy(nr, pf->reg, pf->nreg * sizeof *nr);
  flapfe__free(pf->reg);
  pf->reg = nr;
  pf->reg[pf->nreg++] = g;
  return FLAPFE_OK;
}

/* Even-odd rule. */
static int in_polygon(const double *xy, size_t n, double x, double y) {
  int in = 0;
  for (size_t k = 0, l = n - 1; k < n; l = k++) {
    const double xk = xy[2 * k], yk = xy[2 * k + 1], xl = xy[2 * l], yl = xy[2 * l + 1];
    if ((yk > y) != (yl > y) && x < xl + (y - yl) * (xk - xl) / (yk - yl)) in = !in;
  }
  return in;
}

/* The outline's edges by grid row: row j lists the edges (k, k+1 mod n)
 * whose y-range meets [y_j, y_j+1], so a cell's centroid test and its
 * clipping look at the few edges near it, not at the whole outline. */
typedef struct row_edges {
  size_t *ptr, *idx;
} row_edges;

static size_t row_of(const double *y, size_t ny, double v) { /* last j with y_j <= v */
  size_t lo = 0, hi = ny;
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (y[mid] <= v) lo = mid;
    else hi = mid;
  }
  return lo;
}

static int build_row_edges(const flapfe_planform *pf, const flapfe_wing_grid *g, row_edges *re) {
  re->ptr = flapfe__calloc(g->ny + 1, sizeof(size_t));
  if (!re->ptr) return -1;
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t k = 0; k < pf->n; ++k) {
      const size_t l = (k + 1) % pf->n;
      const double a = fmin(pf->xy[2 * k + 1], pf->xy[2 * l + 1]);
      const double b = fmax(pf->xy[2 * k + 1], pf->xy[2 * l + 1]);
      size_t j0 = row_of(g->y, g->ny, a), j1 = row_of(g->y, g->ny, b);
      if (j0 > 0 && g->y[j0] == a) --j0; /* touching the row below too */
      for (size_t j = j0; j <= j1 && j < g->ny; ++j) {
        if (pass == 0) ++re->ptr[j + 1];
        else re->idx[re->ptr[j]++] = k;
      }
    }
    if (pass == 0) {
      for (size_t j = 0; j < g->ny; ++j) re->ptr[j + 1] += re->ptr[j];
      if (!(re->idx = flapfe__calloc(re->ptr[g->ny] ? re->ptr[g->ny] : 1, sizeof(size_t))))
        return -1;
    }
  }
  for (size_t j = g->ny; j > 0; --j) re->ptr[j] = re->ptr[j - 1]; /* undo the fill's shift */
  re->ptr[0] = 0;
  return 0;
}

/* Even-odd rule over the edges of the centroid's row. */
static int in_polygon_row(const flapfe_planform *pf, const row_edges *re, size_t j, double x,
                          double y) {
  int in = 0;
  for (size_t e = re->ptr[j]; e < re->ptr[j + 1]; ++e) {
    const size_t k = re->idx[e], l = (k + 1) % pf->n;
    const double xk = pf->xy[2 * k], yk = pf->xy[2 * k + 1], xl = pf->xy[2 * l], yl = pf->xy[2 * l + 1];
    if ((yk > y) != (yl > y) && x < xl + (y - yl) * (xk - xl) / (yk - yl)) in = !in;
  }
  return in;
}

/* Does an edge of the row reach into the cell [x0, x1] (of that row)? */
static int edge_in_cell(const flapfe_planform *pf, const row_edges *re, size_t j, double x0,
                        double x1) {
  for (size_t e = re->ptr[j]; e < re->ptr[j + 1]; ++e) {
    const size_t k = re->idx[e], l = (k + 1) % pf->n;
    if (fmax(pf->xy[2 * k], pf->xy[2 * l]) >= x0 && fmin(pf->xy[2 * k], pf->xy[2 * l]) <= x1)
      return 1;
  }
  return 0;
}

static int in_region(const region *g, double x, double y) {
  if (x < g->box[0] || x > g->box[1] || y < g->box[2] || y > g->box[3]) return 0;
  if (g->width == 0.0) return in_polygon(g->xy, g->n, x, y);
  for (size_t k = 0; k + 1 < g->n; ++k) { /* a rectangle per segment, butt ends */
    const double ax = g->xy[2 * k], ay = g->xy[2 * k + 1];
    const double dx = g->xy[2 * k + 2] - ax, dy = g->xy[2 * k + 3] - ay, L2 = dx * dx + dy * dy;
    const double t = ((x - ax) * dx + (y - ay) * dy) / L2;
    const double cx = (x - ax) * dy - (y - ay) * dx; /* L times the signed distance */
    if (t >= 0.0 && t <= 1.0 && cx * cx <= 0.25 * g->width * g->width * L2) return 1;
  }
  return 0;
}

/* Area of the outline inside the rectangle (Sutherland-Hodgman against the
 * four sides; the signed area of the clipped polygon stays exact for a
 * non-convex outline). */
static double clipped_area(const double *xy, size_t n, const double r[4], double *w1, double *w2) {
  const double *in = xy;
  size_t m = n;
  double *bufs[2] = {w1, w2};
  for (int side = 0; side < 4; ++side) {
    double *o = bufs[side & 1];
    size_t k2 = 0;
    const int axis = side < 2 ? 0 : 1, upper = side & 1;
    const double lim = r[side];
    for (size_t k = 0; k < m; ++k) {
      const double *p = in + 2 * k, *q = in + 2 * ((k + 1) % m);
      const int pin = upper ? p[axis] <= lim : p[axis] >= lim;
      const int qin = upper ? q[axis] <= lim : q[axis] >= lim;
      if (pin) o[2 * k2] = p[0], o[2 * k2 + 1] = p[1], ++k2;
      if (pin != qin) {
        const double t = (lim - p[axis]) / (q[axis] - p[axis]);
        o[2 * k2] = p[0] + t * (q[0] - p[0]), o[2 * k2 + 1] = p[1] + t * (q[1] - p[1]);
        if (axis == 0) o[2 * k2] = lim;
        else o[2 * k2 + 1] = lim;
        ++k2;
      }
    }
    in = o, m = k2;
    if (!m) return 0.0;
  }
  return fabs(shoelace(in, m));
}

static int cmp_double(const void *a, const void *b) {
  const double u = *(const double *)a, v = *(const double *)b;
  return (u > v) - (u < v);
}

/* Grid lines along one axis (0: x, 1: y): the breakpoints, each interval cut
 * in ceil(len / h) cells, raised for the regions' cells_across. */
static int axis_lines(const flapfe_planform *pf, int axis, double h, int snap, const char *fn,
                      double **lines, size_t *ncells) {
  const double lo = pf->box[2 * axis], hi = pf->box[2 * axis + 1], tol = 1e-9 * (hi - lo);
  size_t cap = 2, nb = 0;
  for (size_t r = 0; snap && r < pf->nreg; ++r) cap += 2 * pf->reg[r].n + 2;
  double *b = flapfe__calloc(cap, sizeof(double));
  if (!b) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  b[nb++] = lo, b[nb++] = hi;
  for (size_t r = 0; snap && r < pf->nreg; ++r) {
    const region *g = &pf->reg[r];
    const int poly = g->width == 0.0;
    const size_t nseg = poly ? g->n : g->n - 1;
    for (size_t k = 0; k < nseg; ++k) {
      const double *p = g->xy + 2 * k, *q = g->xy + 2 * ((k + 1) % g->n);
      /* an edge along the other axis sits at a constant coordinate of ours */
      if (poly) {
        if (p[axis] == q[axis]) b[nb++] = p[axis];
      } else if (p[axis] == q[axis]) { /* the long sides of a segment along the other axis */
        b[nb++] = p[axis] - 0.5 * g->width, b[nb++] = p[axis] + 0.5 * g->width;
      } else if (p[1 - axis] == q[1 - axis]) { /* the butt ends of a segment along ours */
        b[nb++] = p[axis], b[nb++] = q[axis];
      }
    }
  }
  qsort(b, nb, sizeof *b, cmp_double);
  size_t m = 0;
  for (size_t k = 0; k < nb; ++k) {
    if (b[k] < lo - tol || b[k] > hi + tol) continue;
    const double v = fmin(fmax(b[k], lo), hi);
    if (m == 0 || v - b[m - 1] > tol) b[m++] = v;
    else if (v == hi) b[m - 1] = hi; /* keep the box's own end */
  }
  const size_t nint = m - 1;
  size_t *cnt = flapfe__calloc(nint, sizeof(size_t));
  if (!cnt) {
    flapfe__free(b);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  size_t total = 0;
  for (size_t k = 0; k < nint; ++k) {
    const double c = ceil((b[k + 1] - b[k]) / h - 1e-9);
    if (!(c <= (double)MAX_GRID_CELLS)) { /* refused, not capped to coarser cells */
      const double extent = b[nint] - b[0];
      flapfe__free(b), flapfe__free(cnt);
      return flapfe__fail(FLAPFE_EINVAL, "%s: %.3g cells along %c is more than %u (extent %g m, "
                          "cell size %g m)", fn, c, axis ? 'y' : 'x', MAX_GRID_CELLS, extent, h);
    }
    cnt[k] = c < 1.0 ? 1 : (size_t)c;
  }
  for (size_t r = 0; r < pf->nreg; ++r) {
    const region *g = &pf->reg[r];
    if (g->across <= 1) continue;
    size_t have = 0, big = (size_t)-1;
    for (size_t k = 0; k < nint; ++k)
      if (b[k] >= g->box[2 * axis] - tol && b[k + 1] <= g->box[2 * axis + 1] + tol) {
        have += cnt[k];
        if (big == (size_t)-1 || b[k + 1] - b[k] > b[big + 1] - b[big]) big = k;
      }
    if (big != (size_t)-1 && have < g->across) cnt[big] += g->across - have;
  }
  for (size_t k = 0; k < nint; ++k) total += cnt[k];
  if (total > MAX_GRID_CELLS) {
    flapfe__free(b), flapfe__free(cnt);
    return flapfe__fail(FLAPFE_EINVAL, "%s: %zu cells along %c is too many (cell size %g)", fn,
                       total, axis ? 'y' : 'x', h);
  }
  double *L = flapfe__calloc(total + 1, sizeof(double));
  if (!L) {
    flapfe__free(b), flapfe__free(cnt);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  size_t w = 0;
  for (size_t k = 0; k < nint; ++k)
    for (size_t c = 0; c < cnt[k]; ++c) L[w++] = b[k] + (b[k + 1] - b[k]) * (double)c / (double)cnt[k];
  L[w] = hi;
  flapfe__free(b), flapfe__free(cnt);
  *lines = L, *ncells = total;
  return FLAPFE_OK;
}

int flapfe_planform_grid(const flapfe_planform *pf, const flapfe_planform_grid_options *opts,
                         flapfe_wing_grid **out, flapfe_planform_report *report) {
  static const char fn[] = "flapfe_planform_grid";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(pf, "planform");
  flapfe_planform_grid_options o = FLAPFE_PLANFORM_GRID_OPTIONS_INIT;
  int st0 = flapfe__options_take(&o, sizeof o, opts, 2 * sizeof(size_t), fn, "opts");
  if (st0) return st0;
  const double ex = pf->box[1] - pf->box[0], ey = pf->box[3] - pf->box[2];
  double h[2] = {o.hx, o.hy};
  const size_t cnt[2] = {o.nx, o.ny};
  for (int a = 0; a < 2; ++a) {
    if (h[a] == 0.0) {
      if (cnt[a] < 1 || cnt[a] > MAX_GRID_CELLS)
        return flapfe__fail(FLAPFE_EINVAL, "%s: n%c = %zu outside 1..%u (with h%c = 0)", fn,
                           a ? 'y' : 'x', cnt[a], MAX_GRID_CELLS, a ? 'y' : 'x');
      h[a] = (a ? ey : ex) / (double)cnt[a];
    }
    if (!(h[a] > 0.0) || !isfinite(h[a]))
      return flapfe__fail(FLAPFE_EINVAL, "%s: h%c = %g must be finite and > 0", fn, a ? 'y' : 'x',
                         h[a]);
  }
  flapfe_wing_grid *g = flapfe__calloc(1, sizeof *g);
  if (!g) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  int st = axis_lines(pf, 0, h[0], o.snap, fn, &g->x, &g->nx);
  if (!st) st = axis_lines(pf, 1, h[1], o.snap, fn, &g->y, &g->ny);
  if (!st && g->nx * g->ny > MAX_GRID_CELLS)
    st = flapfe__fail(FLAPFE_EINVAL, "%s: a grid of %zu x %zu cells is more than %u", fn, g->nx,
                     g->ny, MAX_GRID_CELLS);
  double *w1 = NULL, *w2 = NULL;
  if (!st) {
    g->cells = flapfe__calloc(g->nx * g->ny, 1);
    /* each of the four clips adds at most half its points: 6 n bounds them */
    w1 = flapfe__calloc(6 * (pf->n + 8), 2 * sizeof(double));
    w2 = flapfe__calloc(6 * (pf->n + 8), 2 * sizeof(double));
    if (!g->cells || !w1 || !w2) st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  flapfe_planform_report rep;
  memset(&rep, 0, sizeof rep);
  row_edges re = {NULL, NULL};
  if (!st && build_row_edges(pf, g, &re)) st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  for (size_t j = 0; !st && j < g->ny; ++j) {
    const double y0 = g->y[j], y1 = g->y[j + 1], yc = 0.5 * (y0 + y1);
    for (size_t i = 0; i < g->nx; ++i) {
      const double x0 = g->x[i], x1 = g->x[i + 1], xc = 0.5 * (x0 + x1);
      char c = '.';
      const int in = in_polygon_row(pf, &re, j, xc, yc);
      if (in) {
        c = pf->base;
        for (size_t r = 0; r < pf->nreg; ++r)
          if (in_region(&pf->reg[r], xc, yc)) c = pf->reg[r].code;
      }
      g->cells[i + g->nx * j] = c;
      const double rect[4] = {x0, x1, y0, y1}, ca = (x1 - x0) * (y1 - y0);
      /* a cell no edge reaches is wholly inside or outside */
      const double inside = edge_in_cell(pf, &re, j, x0, x1)
                                ? clipped_area(pf->xy, pf->n, rect, w1, w2)
                                : in ? ca : 0.0;
      if (c == '.') {
        rep.lost += inside;
        continue;
      }
      rep.gained += ca - inside;
      rep.grid_area += ca;
      ++rep.cells;
      size_t k = 0;
      while (k < rep.n_codes && rep.codes[k] != c) ++k;
      if (k == 16) { /* a wing grid holds at most 16 codes: refused, not cut */
        st = flapfe__fail(FLAPFE_EINVAL, "%s: more than 16 codes ('%c' is the 17th)", fn, c);
        break;
      }
      if (k == rep.n_codes) rep.codes[rep.n_codes++] = c;
      ++rep.code_cells[k];
    }
  }
  flapfe__free(w1), flapfe__free(w2), flapfe__free(re.ptr), flapfe__free(re.idx);
  if (!st && rep.cells == 0)
    st = flapfe__fail(FLAPFE_EINVAL, "%s: no cell centroid lies inside the outline (cells %g x %g "
                     "too coarse?)", fn, h[0], h[1]);
  if (st) {
    flapfe_wing_grid_free(g);
    return st;
  }
  rep.nx = g->nx, rep.ny = g->ny, rep.outline_area = pf->area;
  if (report) *report = rep;
  *out = g;
  return FLAPFE_OK;
}
