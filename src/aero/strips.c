/*
 * Spanwise strips of the blade-element model. A strip holds the elements
 * whose centroid lies between two strip edges (by default the distinct
 * element x-intervals: one strip per grid column). Per strip the library
 * keeps, element by element, phi_k = int N_w m_k dA / int m_k^2 dA for the
 * fields m = {1, y - yc, x - xc}: phi_0 and phi_1 read a DOF vector's
 * section heave and pitch (the best-fit plane of w over the strip), and the
 * same vectors turn a section force and moments into the load of a linear
 * pressure with exactly those resultants.
 *
 * Added mass (Sedov's thin section, per unit span, b = c/2): m_hh = pi rho
 * b^2 about mid-chord in heave, m_pp = pi rho b^4 / 8 in pitch, uncoupled. It
 * is spread over the strip as a density mu(y) = u + v (y - yc)^2 / c^2 whose
 * heave and pitch moments equal m_hh and m_pp for the strip's own shape, so
 * the mass matrix int mu N_w^T N_w dA reproduces Sedov's section for rigid
 * section motions and stays on the element pattern.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "aero_impl.h"

static int cmp_double(const void *p, const void *q) {
  const double a = *(const double *)p, b = *(const double *)q;
  return (a > b) - (a < b);
}

/* Strip index of coordinate x among edges e[0..ne-1], or (size_t)-1. */
static size_t strip_of(const double *e, size_t ne, double x) {
  if (x < e[0] || x > e[ne - 1]) return (size_t)-1;
  size_t lo = 0, hi = ne - 1;
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (x < e[mid]) hi = mid;
    else lo = mid;
  }
  return lo;
}

/* Calls fn(e, x, y, w * dA, N_w) at every Gauss point of element e. */
typedef void (*gp_fn)(void *ctx, size_t e, double x, double y, double wt,
                      const flapfe_bfs_point *p);
static void for_gauss(const flapfe_model *mo, size_t e, gp_fn fn, void *ctx) {
  const flapfe_mesh *m = mo->mesh;
  const size_t *c = m->conn + 4 * e;
  const double x0 = m->xy[2 * c[0]], y0 = m->xy[2 * c[0] + 1];
  double a, b;
  flapfe__mesh_elem_size(m, e, &a, &b);
  for (unsigned i = 0; i < mo->rule.n; ++i)
    for (unsigned j = 0; j < mo->rule.n; ++j) {
      const double s = 0.5 * (mo->rule.x[i] + 1.0), t = 0.5 * (mo->rule.x[j] + 1.0);
      flapfe_bfs_point p;
      flapfe__bfs_eval(a, b, s, t, &p);
      fn(ctx, e, x0 + s * a, y0 + t * b, 0.25 * a * b * mo->rule.w[i] * mo->rule.w[j], &p);
    }
}

typedef struct moments {
  double m[6]; /* A, int x, int y, int (y-yc)^2, int (x-xc)^2, int (y-yc)^4 */
  double xc, yc;
  int pass;
} moments;

static void gp_moments(void *ctx, size_t e, double x, double y, double wt,
                       const flapfe_bfs_point *p) {
  moments *mm = ctx;
  (void)e, (void)p;
  if (mm->pass == 0) {
    mm->m[0] += wt, mm->m[1] += wt * x, mm->m[2] += wt * y;
  } else {
    const double dy = y - mm->yc, dx = x - mm->xc;
    mm->m[3] += wt * dy * dy, mm->m[4] += wt * dx * dx, mm->m[5] += wt * dy * dy * dy * dy;
  }
}

typedef struct phictx {
  const flapfe_strip *s;
  double *phi; /* 48 for this element */
  double mu_u, mu_v; /* added-mass density */
  double mww[256], gl[3][16];
} phictx;

static void gp_phi(void *ctx, size_t e, double x, double y, double wt,
                   const flapfe_bfs_point *p) {
  phictx *c = ctx;
  (void)e;
  const double dy = y - c->s->yc, dx = x - c->s->xc;
  const double mu = c->mu_u + c->mu_v * dy * dy / (c->s->c * c->s->c);
  const double f[3] = {1.0, x, y};
  for (int g = 0; g < 16; ++g) {
    c->phi[g] += wt * p->nw[g] / c->s->area;
    c->phi[16 + g] += wt * p->nw[g] * dy / c->s->Iy;
    c->phi[32 + g] += wt * p->nw[g] * dx / c->s->Ix;
    for (int k = 0; k < 3; ++k) c->gl[k][g] += wt * mu * p->nw[g] * f[k];
    for (int h = 0; h < 16; ++h) c->mww[h + 16 * g] += wt * mu * p->nw[h] * p->nw[g];
  }
}

int flapfe__aero_build_strips(flapfe_aero *a, const char *fn) {
  const flapfe_model *mo = a->mo;
  const flapfe_mesh *m = mo->mesh;
  const size_t ne = m->ne;
  double *edges = NULL;
  size_t nedge = 0;
  if (a->be.n_edges) {
    nedge = a->be.n_edges;
    edges = flapfe__calloc(nedge, sizeof(double));
    if (!edges) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
    memcpy(edges, a->be.edges, nedge * sizeof(double));
  } else {
    edges = flapfe__calloc(2 * ne, sizeof(double));
    if (!edges) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
    for (size_t e = 0; e < ne; ++e) {
      double w, h;
      flapfe__mesh_elem_size(m, e, &w, &h);
      edges[2 * e] = m->xy[2 * m->conn[4 * e]];
      edges[2 * e + 1] = edges[2 * e] + w;
    }
    qsort(edges, 2 * ne, sizeof(double), cmp_double);
    const double tol = 1e-12 * (m->bbox[1] - m->bbox[0]);
    for (size_t k = 0; k < 2 * ne; ++k)
      if (nedge == 0 || edges[k] - edges[nedge - 1] > tol) edges[nedge++] = edges[k];
  }
  size_t *of = flapfe__calloc(ne, sizeof(size_t)), *cnt = flapfe__calloc(nedge, sizeof(size_t));
  a->selem = flapfe__calloc(ne, sizeof(size_t));
  a->phi = flapfe__calloc(ne, 48 * sizeof(double));
  a->wdof = flapfe__calloc(ne, 16 * sizeof(size_t));
  a->strips = flapfe__calloc(nedge, sizeof(flapfe_strip));
  int st = FLAPFE_OK;
  if (!of || !cnt || !a->selem || !a->phi || !a->wdof || !a->strips) {
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
    goto done;
  }
  for (size_t e = 0; e < ne; ++e) {
    double w, h;
    flapfe__mesh_elem_size(m, e, &w, &h);
    of[e] = strip_of(edges, nedge, m->xy[2 * m->conn[4 * e]] + 0.5 * w);
    if (of[e] == (size_t)-1 || of[e] >= nedge - 1) {
      st = flapfe__fail(FLAPFE_EINVAL, "%s: element %zu lies outside the strip edges [%g, %g]",
                       fn, e, edges[0], edges[nedge - 1]);
      goto done;
    }
    ++cnt[of[e]];
    size_t dof[24];
    flapfe__model_elem_dofs(mo, e, dof);
    for (int g = 0; g < 16; ++g) a->wdof[16 * e + (size_t)g] = dof[flapfe__bfs_wdof(g)];
  }
  /* non-empty strips in order, their elements grouped */
  a->ns = 0;
  size_t pos = 0;
  for (size_t k = 0; k + 1 < nedge; ++k) {
    if (!cnt[k]) continue;
    flapfe_strip *s = &a->strips[a->ns];
    s->x0 = edges[k], s->x1 = edges[k + 1], s->first = pos, s->count = 0;
    for (size_t e = 0; e < ne; ++e)
      if (of[e] == k) a->selem[pos + s->count++] = e;
    pos += s->count;
    cnt[k] = a->ns++; /* now: strip index */
  }
  for (size_t s = 0; s < a->ns; ++s) {
    flapfe_strip *sp = &a->strips[s];
    moments mm;
    memset(&mm, 0, sizeof mm);
    sp->yle = INFINITY;
    for (size_t k = 0; k < sp->count; ++k) {
      const size_t e = a->selem[sp->first + k];
      for_gauss(mo, e, gp_moments, &mm);
      sp->yle = fmin(sp->yle, m->xy[2 * m->conn[4 * e] + 1]);
    }
    mm.xc = mm.m[1] / mm.m[0], mm.yc = mm.m[2] / mm.m[0], mm.pass = 1;
    for (size_t k = 0; k < sp->count; ++k) for_gauss(mo, a->selem[sp->first + k], gp_moments, &mm);
    sp->area = mm.m[0], sp->xc = mm.xc, sp->yc = mm.yc, sp->Iy = mm.m[3], sp->Ix = mm.m[4];
    sp->c = sp->area / (sp->x1 - sp->x0);
    /* Sedov's heave and pitch added mass over the strip's width */
    const double w = sp->x1 - sp->x0, b = 0.5 * sp->c;
    const double mhh = FLAPFE_PI * a->rho * b * b * w, mpp = FLAPFE_PI * a->rho * b * b * b * b / 8 * w;
    const double c2 = sp->c * sp->c, det = sp->area * mm.m[5] / c2 - sp->Iy * sp->Iy / c2;
    phictx pc;
    memset(&pc, 0, sizeof pc);
    pc.s = sp;
    const int am = (a->be.terms & FLAPFE_AERO_ADDED_MASS) != 0; /* blade element only */
    if (am && det > 0) {
      pc.mu_u = (mhh * mm.m[5] / c2 - mpp * sp->Iy / c2) / det;
      pc.mu_v = (sp->area * mpp - sp->Iy * mhh) / det;
    }
    size_t dof[24];
    for (size_t k = 0; k < sp->count; ++k) {
      const size_t e = a->selem[sp->first + k];
      pc.phi = a->phi + 48 * e;
      memset(pc.mww, 0, sizeof pc.mww), memset(pc.gl, 0, sizeof pc.gl);
      for_gauss(mo, e, gp_phi, &pc);
      if (am) {
        flapfe__pattern_add_wblock(mo, e, a->Ma, pc.mww);
        flapfe__model_elem_dofs(mo, e, dof);
        for (int g = 0; g < 16; ++g)
          for (int j = 0; j < 3; ++j) a->g[j][dof[flapfe__bfs_wdof(g)]] += pc.gl[j][g];
      }
    }
  }
done:
  flapfe__free(edges), flapfe__free(of), flapfe__free(cnt);
  return st;
}

void flapfe__strip_state(const flapfe_aero *a, size_t s, const double *q, double *h,
                        double *phi) {
  *h = *phi = 0.0;
  if (!q) return;
  const flapfe_strip *sp = &a->strips[s];
  for (size_t k = 0; k < sp->count; ++k) {
    const size_t e = a->selem[sp->first + k];
    const double *p = a->phi + 48 * e;
    const size_t *wd = a->wdof + 16 * e;
    /* h = int w dA / A, phi = int w (y - yc) dA / Iy: the best-fit plane */
    for (int g = 0; g < 16; ++g) {
      const double qg = q[wd[g]];
      *h += p[g] * qg;
      *phi += p[16 + g] * qg;
    }
  }
}

void flapfe__strip_load(const flapfe_aero *a, size_t s, double F, double My, double Mx,
                       double *f) {
  const flapfe_strip *sp = &a->strips[s];
  for (size_t k = 0; k < sp->count; ++k) {
    const size_t e = a->selem[sp->first + k];
    const double *p = a->phi + 48 * e;
    const size_t *wd = a->wdof + 16 * e;
    for (int g = 0; g < 16; ++g) f[wd[g]] += F * p[g] + My * p[16 + g] + Mx * p[32 + g];
  }
}
