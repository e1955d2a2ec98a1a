/*
 * Dynamic stiffening: the geometric stiffness K_G of the membrane prestress
 * that the in-plane body force b = -rho h (a0 + w' x X + w x (w x X)) builds
 * in the plate (the paper's foreshortening terms, Eqs. 10 and 30, after
 * exchanging the order of integration; doc/theory.md, section 4).
 *
 * b is linear in six kinematic coefficients (the prestress patterns of
 * prestress.c) and K_G = sum_k c_k K_G^(k). Each pattern's resultants come
 * from strip integrals (STRIP) or from the in-plane static solution
 * (MEMBRANE).
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"

/* One direction of strips: neighbour in +dir and -dir, suffix sums of
 * rho h * length and rho h * (s1^2 - s0^2)/2 beyond each element, and
 * whether the chain's ends are clamped. */
typedef struct strips {
  size_t *next, *prev;
  double *s0p, *s1p, *s0m, *s1m;
  unsigned char *clamp_p, *clamp_m;
} strips;

typedef struct edgekey {
  size_t a, b, e;
} edgekey;

static int cmp_edge(const void *p, const void *q) {
  const edgekey *u = p, *v = q;
  if (u->a != v->a) return u->a < v->a ? -1 : 1;
  if (u->b != v->b) return u->b < v->b ? -1 : 1;
  return 0;
}

static void strips_free(strips *s) {
  flapfe__free(s->next), flapfe__free(s->prev), flapfe__free(s->s0p), flapfe__free(s->s1p), flapfe__free(s->s0m), flapfe__free(s->s1m);
  flapfe__free(s->clamp_p), flapfe__free(s->clamp_m);
}

/* Sums of rho h (s1 - s0) and rho h (s1^2 - s0^2)/2 over the elements of a
 * chain from `first` on, following `link` (s the coordinate along dir). */
static void chain_sums(const flapfe_mesh *m, int dir, const size_t *link, size_t first,
                       double *a0, double *a1) {
  *a0 = *a1 = 0.0;
  for (size_t f = first; f != (size_t)-1; f = link[f]) {
    const size_t *c = m->conn + 4 * f;
    const double lo = m->xy[2 * c[0] + dir], hi = m->xy[2 * c[dir ? 3 : 1] + dir];
    const double rh = m->secs[m->sec[f]].rho_h;
    *a0 += rh * (hi - lo), *a1 += rh * 0.5 * (hi * hi - lo * lo);
  }
}

/* dir 0: along x (the +x edge is corners 1, 2; the -x edge 0, 3);
 * dir 1: along y (the +y edge is corners 3, 2; the -y edge 0, 1). */
static int strips_build(const flapfe_mesh *m, int dir, strips *s) {
  const size_t ne = m->ne;
  memset(s, 0, sizeof *s);
  s->next = flapfe__calloc(ne, sizeof(size_t));
  s->prev = flapfe__calloc(ne, sizeof(size_t));
  s->s0p = flapfe__calloc(ne, sizeof(double)), s->s1p = flapfe__calloc(ne, sizeof(double));
  s->s0m = flapfe__calloc(ne, sizeof(double)), s->s1m = flapfe__calloc(ne, sizeof(double));
  s->clamp_p = flapfe__calloc(ne, 1), s->clamp_m = flapfe__calloc(ne, 1);
  edgekey *k = flapfe__calloc(ne, sizeof *k);
  if (!s->next || !s->prev || !s->s0p || !s->s1p || !s->s0m || !s->s1m || !s->clamp_p ||
      !s->clamp_m || !k) {
    flapfe__free(k);
    return -1;
  }
  const int lo0 = 0, lo1 = dir ? 1 : 3, hi0 = dir ? 3 : 1, hi1 = 2;
  for (size_t e = 0; e < ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    k[e].a = c[lo0], k[e].b = c[lo1], k[e].e = e; /* the element's -dir edge */
    s->next[e] = s->prev[e] = (size_t)-1;
  }
  qsort(k, ne, sizeof *k, cmp_edge);
  for (size_t e = 0; e < ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    edgekey q = {c[hi0], c[hi1], 0};
    const edgekey *f = bsearch(&q, k, ne, sizeof *k, cmp_edge);
    if (f) s->next[e] = f->e, s->prev[f->e] = e;
  }
  flapfe__free(k);
  for (size_t e = 0; e < ne; ++e) {
    chain_sums(m, dir, s->next, s->next[e], &s->s0p[e], &s->s1p[e]);
    chain_sums(m, dir, s->prev, s->prev[e], &s->s0m[e], &s->s1m[e]);
    size_t last = e, first = e;
    while (s->next[last] != (size_t)-1) last = s->next[last];
    while (s->prev[first] != (size_t)-1) first = s->prev[first];
    const size_t *cl = m->conn + 4 * last, *cf = m->conn + 4 * first;
    s->clamp_p[e] = m->clamped[cl[hi0]] && m->clamped[cl[hi1]];
    s->clamp_m[e] = m->clamped[cf[lo0]] && m->clamped[cf[lo1]];
  }
  return 0;
}

/* Resultant of the body force c + be u + ga v (per unit rho h) at coordinate
 * u along the strip, other coordinate v, inside an element spanning [u0, u1]. */
static double strip_resultant(const strips *s, size_t e, double rh, double u0, double u1,
                              double u, double v, double c, double be, double ga) {
  const double A = c + ga * v;
  if (A == 0.0 && be == 0.0) return 0.0;
  const double plus = rh * (A * (u1 - u) + be * 0.5 * (u1 * u1 - u * u)) + A * s->s0p[e] +
                      be * s->s1p[e];
  const double minus = -(rh * (A * (u - u0) + be * 0.5 * (u * u - u0 * u0)) +
                         A * s->s0m[e] + be * s->s1m[e]);
  if (s->clamp_m[e] && !s->clamp_p[e]) return plus;  /* held at the -end */
  if (s->clamp_p[e] && !s->clamp_m[e]) return minus; /* held at the +end */
  return A + be * u >= 0.0 ? plus : minus; /* towards where the force points */
}

static int assemble_strip(flapfe_model *mo) {
  const flapfe_mesh *m = mo->mesh;
  strips sx, sy;
  memset(&sx, 0, sizeof sx);
  memset(&sy, 0, sizeof sy);
  if (strips_build(m, 0, &sx) || strips_build(m, 1, &sy)) {
    strips_free(&sx), strips_free(&sy);
    return flapfe__fail(FLAPFE_ENOMEM, "flapfe_model_setup_rotation: allocation failed");
  }
  const unsigned n = mo->rule.n;
  double nres[3 * FLAPFE_GAUSS_MAX * FLAPFE_GAUSS_MAX], kg[256];
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    const double x0 = m->xy[2 * c[0]], y0 = m->xy[2 * c[0] + 1];
    double a, b;
    flapfe__mesh_elem_size(m, e, &a, &b);
    const double rh = m->secs[m->sec[e]].rho_h;
    for (int k = 0; k < FLAPFE_NPRESTRESS; ++k) {
      const double *bx = flapfe_prestress[k].bx, *by = flapfe_prestress[k].by;
      for (unsigned gi = 0; gi < n; ++gi)
        for (unsigned gj = 0; gj < n; ++gj) {
          const double x = x0 + 0.5 * (mo->rule.x[gi] + 1.0) * a;
          const double y = y0 + 0.5 * (mo->rule.x[gj] + 1.0) * b;
          double *N = nres + 3 * (gi + n * gj);
          N[0] = strip_resultant(&sx, e, rh, x0, x0 + a, x, y, bx[0], bx[1], bx[2]);
          N[1] = strip_resultant(&sy, e, rh, y0, y0 + b, y, x, by[0], by[2], by[1]);
          N[2] = 0.0;
        }
      flapfe__bfs_geometric(a, b, &mo->rule, nres, kg);
      flapfe__pattern_add_wblock(mo, e, mo->rot.basis[FLAPFE_KG_P1 + k], kg);
    }
  }
  strips_free(&sx), strips_free(&sy);
  return FLAPFE_OK;
}

/* In-plane static problem of the clamped plate, one solve per pattern. */
static int assemble_membrane(flapfe_model *mo) {
  static const char fn[] = "flapfe_model_setup_rotation";
  const flapfe_mesh *m = mo->mesh;
  if (m->nclamped == 0)
    return flapfe__fail(FLAPFE_ESTATE,
                       "%s: MEMBRANE stiffening needs a clamped node (the in-plane "
                       "problem of a free plate is singular)", fn);
  const size_t nn = m->nn, n2 = 2 * nn, kd = 2 * ((mo->kd - 5) / 6) + 1;
  flapfe_band Km;
  double *rhs = flapfe__calloc(n2, 6 * sizeof(double));
  if (flapfe__band_alloc(&Km, n2, kd) || !rhs) {
    flapfe__band_free(&Km);
    flapfe__free(rhs);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  static const double ZERO[9] = {0};
  double ke[576], kuv[64];
  size_t id[8];
  flapfe_bfs_inertia in;
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    const flapfe_section *sc = &m->secs[m->sec[e]];
    double a, b;
    flapfe__mesh_elem_size(m, e, &a, &b);
    flapfe__bfs_stiffness(a, b, sc->A, ZERO, ZERO, &mo->rule, ke);
    flapfe__bfs_inertia_blocks(a, b, m->xy[2 * c[0]], m->xy[2 * c[0] + 1], sc->rho_h,
                              &mo->rule, &in);
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 2; ++d) id[2 * k + d] = 2 * mo->pos[c[k]] + (size_t)d;
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j) kuv[i + 8 * j] = ke[(6 * (i / 2) + i % 2) + 24 * (6 * (j / 2) + j % 2)];
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i)
        if (id[i] >= id[j]) *flapfe__band_at(&Km, id[i], id[j]) += kuv[i + 8 * j];
    /* per pattern: f_u = int rho h N_u b_x, f_v = int rho h N_v b_y, with
     * in.fu[c] = int rho h N_u {1, x, y}_c */
    for (int p = 0; p < FLAPFE_NPRESTRESS; ++p)
      for (int k = 0; k < 4; ++k)
        for (int d = 0; d < 3; ++d) {
          rhs[(size_t)p * n2 + id[2 * k]] += flapfe_prestress[p].bx[d] * in.fu[d][k];
          rhs[(size_t)p * n2 + id[2 * k + 1]] += flapfe_prestress[p].by[d] * in.fu[d][k];
        }
  }
  double kmax = 0.0;
  for (size_t i = 0; i < n2; ++i) kmax = fmax(kmax, *flapfe__band_at(&Km, i, i));
  const double pen = mo->opts.penalty_factor * kmax;
  for (size_t i = 0; i < nn; ++i)
    if (m->clamped[i])
      for (int d = 0; d < 2; ++d) *flapfe__band_at(&Km, 2 * mo->pos[i] + d, 2 * mo->pos[i] + d) += pen;
  lapack_int info = LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n2, (lapack_int)kd,
                                        Km.ab, (lapack_int)Km.ld);
  if (!info)
    info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n2, (lapack_int)kd, 6, Km.ab,
                               (lapack_int)Km.ld, rhs, (lapack_int)n2);
  flapfe__band_free(&Km);
  if (info) {
    flapfe__free(rhs);
    return flapfe__fail(FLAPFE_ELAPACK,
                       "%s: in-plane stiffness factorisation failed (LAPACK info = %d)", fn,
                       (int)info);
  }
  const unsigned n = mo->rule.n;
  double nres[3 * FLAPFE_GAUSS_MAX * FLAPFE_GAUSS_MAX], kg[256], uv[8];
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    const flapfe_section *sc = &m->secs[m->sec[e]];
    double a, b;
    flapfe__mesh_elem_size(m, e, &a, &b);
    for (int k = 0; k < FLAPFE_NPRESTRESS; ++k) {
      for (int q = 0; q < 4; ++q)
        for (int d = 0; d < 2; ++d) uv[2 * q + d] = rhs[k * n2 + 2 * mo->pos[c[q]] + (size_t)d];
      for (unsigned gi = 0; gi < n; ++gi)
        for (unsigned gj = 0; gj < n; ++gj) {
          double eps[3];
          flapfe__bfs_membrane_strain(a, b, 0.5 * (mo->rule.x[gi] + 1.0),
                                     0.5 * (mo->rule.x[gj] + 1.0), uv, eps);
          double *N = nres + 3 * (gi + n * gj);
          for (int r = 0; r < 3; ++r)
            N[r] = sc->A[r] * eps[0] + sc->A[r + 3] * eps[1] + sc->A[r + 6] * eps[2];
        }
      /* nres holds (Nxx, Nyy, Nxy) = A eps in Voigt order. */
      flapfe__bfs_geometric(a, b, &mo->rule, nres, kg);
      flapfe__pattern_add_wblock(mo, e, mo->rot.basis[FLAPFE_KG_P1 + k], kg);
    }
  }
  flapfe__free(rhs);
  return FLAPFE_OK;
}

int flapfe__stiffening_assemble(flapfe_model *mo, int method) {
  for (int k = 0; k < FLAPFE_NPRESTRESS; ++k) memset(mo->rot.basis[FLAPFE_KG_P1 + k], 0, mo->rot.nnz * sizeof(double));
  if (method == FLAPFE_STIFFENING_STRIP) return assemble_strip(mo);
  if (method == FLAPFE_STIFFENING_MEMBRANE) return assemble_membrane(mo);
  return FLAPFE_OK;
}
