/*
 * Mode character for reports: in-plane when u, v carry most of the kinetic
 * energy; otherwise w is fitted chord by chord (nodes sharing an x) by
 * a + b (y - ybar): uniform part -> spanwise bending, linear part -> torsion,
 * remainder -> chordwise bending.
 */
#include <math.h>
#include <stdlib.h>

#include "../core/core.h"
#include "solver.h"

/* The frame's kinetic-energy share, relative to its mass share, below which
 * a mode is a panel mode. */
#define FLAPFE_PANEL_FRAME_SHARE 0.15

typedef struct xnode {
  double x, y, w;
} xnode;

static int cmp_x(const void *p, const void *q) {
  const xnode *a = p, *b = q;
  return a->x < b->x ? -1 : a->x > b->x;
}

/* Share of the mode's (lumped) normal kinetic energy carried by the
 * elements of the stiffest sections (the frame: bending stiffness D_11 within
 * a factor 2 of the largest), and their share of the mass. */
static int frame_shares(const flapfe_modal *md, const double *p, double *ke_share,
                        double *mass_share) {
  const flapfe_model *mo = md->model;
  const flapfe_mesh *m = mo->mesh;
  double dmax = 0.0;
  for (size_t k = 0; k < m->nsec; ++k) dmax = fmax(dmax, m->secs[k].D[0]);
  double ke = 0.0, ke_f = 0.0, ms = 0.0, ms_f = 0.0;
  for (size_t e = 0; e < m->ne; ++e) {
    const flapfe_section *sc = &m->secs[m->sec[e]];
    double a, b;
    flapfe__mesh_elem_size(m, e, &a, &b);
    const double me = sc->rho_h * a * b;
    double w2 = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double w = p[flapfe__model_gdof(mo, m->conn[4 * e + (size_t)k], 2)];
      w2 += 0.25 * w * w;
    }
    const int frame = sc->D[0] >= 0.5 * dmax;
    ke += me * w2, ms += me;
    if (frame) ke_f += me * w2, ms_f += me;
  }
  *ke_share = ke > 0.0 ? ke_f / ke : 0.0;
  *mass_share = ms_f / ms;
  return FLAPFE_OK;
}

static int classify(const flapfe_modal *md, size_t i, flapfe_mode_kind *kind) {
  const flapfe_model *mo = md->model;
  const flapfe_mesh *m = mo->mesh;
  const double *p = md->phi + i * md->n;
  if (fabs(md->lambda[i]) < 1e-2 * mo->lambda_scale) {
    *kind = FLAPFE_MODE_RIGID;
    return FLAPFE_OK;
  }
  /* M does not couple (u, v) with w: phi^T M phi splits exactly. */
  double *mp = flapfe__calloc(md->n, sizeof(double));
  if (!mp) return flapfe__fail(FLAPFE_ENOMEM, "flapfe_modal_kind: allocation failed");
  flapfe__csr_matvec(&mo->Ms, p, mp);
  double e_uv = 0.0, e_w = 0.0;
  for (size_t j = 0; j < md->n; ++j) {
    if (j % 6 < 2)
      e_uv += p[j] * mp[j];
    else
      e_w += p[j] * mp[j];
  }
  flapfe__free(mp);
  if (e_uv > e_w) {
    *kind = FLAPFE_MODE_IN_PLANE;
    return FLAPFE_OK;
  }
  /* A panel ("drum") mode: on a wing of several sections, the flexible
   * membrane moves while its frame stays nearly still. */
  double ke_f, m_f;
  frame_shares(md, p, &ke_f, &m_f);
  if (m_f < 1.0 && ke_f < FLAPFE_PANEL_FRAME_SHARE * m_f) {
    *kind = FLAPFE_MODE_PANEL;
    return FLAPFE_OK;
  }
  xnode *xs = flapfe__calloc(m->nn, sizeof *xs);
  if (!xs) return flapfe__fail(FLAPFE_ENOMEM, "flapfe_modal_kind: allocation failed");
  for (size_t k = 0; k < m->nn; ++k) {
    xs[k].x = m->xy[2 * k], xs[k].y = m->xy[2 * k + 1];
    xs[k].w = p[flapfe__model_gdof(mo, k, 2)];
  }
  qsort(xs, m->nn, sizeof *xs, cmp_x);
  const double tol = 1e-9 * (m->bbox[1] - m->bbox[0]);
  double e0 = 0.0, e1 = 0.0, er = 0.0;
  for (size_t s = 0; s < m->nn;) {
    size_t t = s;
    while (t < m->nn && xs[t].x - xs[s].x <= tol) ++t;
    const double cnt = (double)(t - s);
    double yb = 0.0, wb = 0.0;
    for (size_t k = s; k < t; ++k) yb += xs[k].y, wb += xs[k].w;
    yb /= cnt, wb /= cnt;
    double syy = 0.0, syw = 0.0;
    for (size_t k = s; k < t; ++k)
      syy += (xs[k].y - yb) * (xs[k].y - yb), syw += (xs[k].y - yb) * (xs[k].w - wb);
    const double b = syy > 0.0 ? syw / syy : 0.0;
    for (size_t k = s; k < t; ++k) {
      const double lin = b * (xs[k].y - yb), res = xs[k].w - wb - lin;
      e0 += wb * wb, e1 += lin * lin, er += res * res;
    }
    s = t;
  }
  flapfe__free(xs);
  *kind = (e0 >= e1 && e0 >= er) ? FLAPFE_MODE_SPANWISE_BENDING
          : (e1 >= er)           ? FLAPFE_MODE_TORSION
                                 : FLAPFE_MODE_CHORDWISE_BENDING;
  return FLAPFE_OK;
}

int flapfe_modal_kind(const flapfe_modal *md, size_t i, flapfe_mode_kind *kind,
                      size_t *order) {
  static const char fn[] = "flapfe_modal_kind";
  FLAPFE_CHECK_NULL(md, "modal");
  FLAPFE_CHECK_NULL(kind, "kind");
  if (md->count == 0)
    return flapfe__fail(FLAPFE_ESTATE, "%s: no modes (flapfe_modal_solve first)", fn);
  if (i >= md->count)
    return flapfe__fail(FLAPFE_ERANGE, "%s: mode %zu >= %zu modes", fn, i, md->count);
  int st = classify(md, i, kind);
  if (st || !order) return st;
  size_t same = 0;
  for (size_t j = 0; j < i; ++j) {
    flapfe_mode_kind kj;
    if ((st = classify(md, j, &kj))) return st;
    same += kj == *kind;
  }
  *order = same + 1;
  return FLAPFE_OK;
}

const char *flapfe_mode_kind_name(flapfe_mode_kind kind) {
  switch (kind) {
  case FLAPFE_MODE_RIGID: return "rigid body";
  case FLAPFE_MODE_SPANWISE_BENDING: return "spanwise bending";
  case FLAPFE_MODE_TORSION: return "torsion";
  case FLAPFE_MODE_CHORDWISE_BENDING: return "chordwise bending";
  case FLAPFE_MODE_IN_PLANE: return "in-plane";
  case FLAPFE_MODE_PANEL: return "panel (local membrane)";
  }
  return "unknown";
}
