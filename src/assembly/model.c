/* Model handle: numbering, storage, assembly of M and K, penalty clamps. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "flapfe/abi.h"
#include "assembly.h"

void flapfe_model_options_init(flapfe_model_options *o, size_t size) {
  const flapfe_model_options d = FLAPFE_MODEL_OPTIONS_INIT;
  flapfe__options_init(o, size, &d, sizeof d);
}

/* Elements sorted so that equal (a, b, section) are adjacent: their element
 * matrices are computed once per run of equal keys. Sizes are compared after
 * rounding to 1e-12 of the mesh extent, so that a uniform grid whose spacings
 * differ in the last bits (x_i = i L / n) still shares one element matrix; the
 * matrices then differ from the exact ones by ~1e-12 relative at most. */
typedef struct elemkey {
  double a, b;
  size_t sec, e;
} elemkey;

static double size_key(double a, double unit) { return nearbyint(a / unit); }

static int cmp_elemkey(const void *p, const void *q) {
  const elemkey *u = p, *v = q;
  if (u->sec != v->sec) return u->sec < v->sec ? -1 : 1;
  if (u->a != v->a) return u->a < v->a ? -1 : 1;
  if (u->b != v->b) return u->b < v->b ? -1 : 1;
  return u->e < v->e ? -1 : u->e > v->e;
}

void flapfe_model_free(flapfe_model *mo) {
  if (!mo) return;
  flapfe_mesh_free(mo->mesh);
  flapfe__free(mo->pos);
  flapfe__free(mo->elem_order);
  flapfe__free(mo->dof_clamped);
  flapfe__adjacency_free(&mo->adj);
  flapfe__free(mo->Kv);
  flapfe__csr_free(&mo->Ms);
  flapfe__pattern_free(mo);
  flapfe__rotating_free(&mo->rot);
  flapfe__panels_free(&mo->panels);
  flapfe__free(mo);
}

int flapfe_model_create(const flapfe_mesh *mesh, const flapfe_model_options *opts,
                        flapfe_model **out) {
  static const char fn[] = "flapfe_model_create";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(mesh, "mesh");
  flapfe_model_options o = FLAPFE_MODEL_OPTIONS_INIT;
  int st0 = flapfe__options_take(&o, sizeof o, opts, sizeof(size_t) + sizeof(unsigned), fn, "opts");
  if (st0) return st0;
  /* the bicubic w needs 3 points a direction for a non-singular mass matrix
   * (1 and 2 leave zero-energy mass modes) */
  if (o.quadrature_order < 3 || o.quadrature_order > FLAPFE_GAUSS_MAX)
    return flapfe__fail(FLAPFE_EINVAL, "%s: quadrature_order = %u outside 3..%d (fewer points "
                       "make the BFS mass matrix singular)", fn, o.quadrature_order,
                       FLAPFE_GAUSS_MAX);
  if (o.geometry != FLAPFE_GEOMETRY_LINEAR && o.geometry != FLAPFE_GEOMETRY_VON_KARMAN)
    return flapfe__fail(FLAPFE_EINVAL, "%s: geometry = %d is neither FLAPFE_GEOMETRY_LINEAR (0) "
                       "nor FLAPFE_GEOMETRY_VON_KARMAN (1)", fn, (int)o.geometry);
  if (!isfinite(o.penalty_factor) || o.penalty_factor <= 0.0)
    return flapfe__fail(FLAPFE_EINVAL, "%s: penalty_factor = %g must be finite and > 0",
                       fn, o.penalty_factor);
  for (size_t e = 0; e < mesh->ne; ++e)
    if (mesh->sec[e] == FLAPFE_NO_SECTION)
      return flapfe__fail(FLAPFE_ESTATE,
                         "%s: element %zu has no section (flapfe_mesh_set_section)",
                         fn, e);
  flapfe_model *mo = flapfe__calloc(1, sizeof *mo);
  if (!mo) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  mo->rot.method = -1;
  int st = FLAPFE_OK;
  mo->opts = o;
  flapfe__gauss_legendre(o.quadrature_order, &mo->rule);
  mo->mesh = flapfe__mesh_clone(mesh);
  mo->pos = flapfe__calloc(mesh->nn, sizeof(size_t));
  mo->elem_order = flapfe__calloc(mesh->ne, sizeof(size_t));
  elemkey *keys = flapfe__calloc(mesh->ne, sizeof(elemkey));
  if (!mo->mesh || !mo->pos || !mo->elem_order || !keys ||
      flapfe__mul_size(mesh->nn, 6, &mo->ndof)) {
    flapfe__free(keys);
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
    goto fail;
  }
  size_t nbw = 0;
  if ((st = flapfe__number_nodes(mo->mesh, mo->pos, &nbw))) {
    flapfe__free(keys);
    goto fail;
  }
  mo->kd = 6 * nbw + 5;
  if (mo->kd >= mo->ndof) mo->kd = mo->ndof - 1;
  mo->size_unit = 1e-12 * fmax(mesh->bbox[1] - mesh->bbox[0],
                                mesh->bbox[3] - mesh->bbox[2]);
  for (size_t e = 0; e < mesh->ne; ++e) {
    double a, b;
    flapfe__mesh_elem_size(mo->mesh, e, &a, &b);
    keys[e].a = size_key(a, mo->size_unit), keys[e].b = size_key(b, mo->size_unit);
    keys[e].sec = mesh->sec[e];
    keys[e].e = e;
  }
  qsort(keys, mesh->ne, sizeof *keys, cmp_elemkey);
  for (size_t e = 0; e < mesh->ne; ++e) mo->elem_order[e] = keys[e].e;
  flapfe__free(keys);
  mo->dof_clamped = flapfe__calloc(mo->ndof, 1);
  if (!mo->dof_clamped ||
      (st = flapfe__adjacency_build(mo->mesh, mo->pos, &mo->adj)) ||
      flapfe__pattern_build_base(mo) || flapfe__pattern_build_mass(mo) ||
      !(mo->Kv = flapfe__calloc(mo->pat.ptr[mo->ndof], sizeof(double))) ||
      /* a von Karman model's integrators step on the full pattern (the
       * tangent): built here, where the model may still change */
      (o.geometry == FLAPFE_GEOMETRY_VON_KARMAN && flapfe__pattern_build_full(mo))) {
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: cannot allocate the sparse K and M of %zu DOF", fn,
                     mo->ndof);
    goto fail;
  }
  for (size_t i = 0; i < mesh->nn; ++i)
    if (mesh->clamped[i])
      for (int d = 0; d < 6; ++d) mo->dof_clamped[flapfe__model_gdof(mo, i, d)] = 1;
  {
    /* Bending eigenvalue scale D/(rho h L^4) of the most flexible section:
     * a length- and material-aware unit for thresholds and shifts. */
    const double L = fmax(mesh->bbox[1] - mesh->bbox[0],
                          mesh->bbox[3] - mesh->bbox[2]);
    double s = INFINITY;
    for (size_t k = 0; k < mesh->nsec; ++k) {
      const flapfe_section *sc = &mesh->secs[k];
      const double d = fmin(sc->D[0], sc->D[4]) / sc->rho_h;
      if (d < s) s = d;
    }
    mo->lambda_scale = s / (L * L * L * L);
  }
  if (flapfe__panels_build(mo->mesh, &mo->panels)) {
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: cannot allocate the panel map", fn);
    goto fail;
  }
  *out = mo;
  return FLAPFE_OK;
fail:
  flapfe_model_free(mo);
  return st;
}

/* Position of the diagonal entry of row i in a CSR (columns ascending). */
static size_t diag_pos(const flapfe_csr *a, size_t i) {
  size_t lo = a->ptr[i], hi = a->ptr[i + 1];
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    if (a->col[mid] < i) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

int flapfe_model_assemble(flapfe_model *mo) {
  FLAPFE_CHECK_NULL(mo, "model");
  const flapfe_mesh *m = mo->mesh;
  double ke[576], me[576];
  mo->assembled = 0;
  const size_t nk = mo->pat.ptr[mo->ndof], nm = mo->Ms.ptr[mo->ndof];
  memset(mo->Kv, 0, nk * sizeof(double));
  memset(mo->Ms.val, 0, nm * sizeof(double));
  double pa = NAN, pb = NAN;
  size_t psec = FLAPFE_NO_SECTION;
  for (size_t r = 0; r < m->ne; ++r) {
    const size_t e = mo->elem_order[r];
    double a, b;
    flapfe__mesh_elem_size(m, e, &a, &b);
    const double ka = size_key(a, mo->size_unit), kb = size_key(b, mo->size_unit);
    if (ka != pa || kb != pb || m->sec[e] != psec) {
      const flapfe_section *s = &m->secs[m->sec[e]];
      flapfe__bfs_stiffness(a, b, s->A, s->B, s->D, &mo->rule, ke);
      flapfe__bfs_mass(a, b, s->rho_h, &mo->rule, me);
      pa = ka, pb = kb, psec = m->sec[e];
    }
    /* (a + b) / 2 is the same sum both ways round: K and M stay exactly
     * symmetric whatever the element matrices' round-off */
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) {
        mo->Kv[flapfe__pattern_at(mo, e, i, j)] += 0.5 * (ke[i + 24 * j] + ke[j + 24 * i]);
        const int di = i % 6, dj = j % 6;
        if ((di < 2 ? di : 2) == (dj < 2 ? dj : 2)) /* the couplings M has */
          mo->Ms.val[flapfe__pattern_mass_at(mo, e, i, j)] += 0.5 * (me[i + 24 * j] + me[j + 24 * i]);
      }
  }
  /* every entry checked: a NaN diagonal would be skipped by a max, and a
   * zero or overflowed scale would give a penalty of 0 or infinity */
  for (int w = 0; w < 2; ++w) {
    const flapfe_csr *a = w ? &mo->Ms : &mo->pat;
    const double *v = w ? mo->Ms.val : mo->Kv;
    for (size_t i = 0; i < mo->ndof; ++i)
      for (size_t p = a->ptr[i]; p < a->ptr[i + 1]; ++p)
        if (!isfinite(v[p]))
          return flapfe__fail(FLAPFE_ENONFINITE, "flapfe_model_assemble: %s(%zu, %zu) = %g is "
                             "not finite (node %zu; check thicknesses, moduli and element "
                             "sizes)", w ? "M" : "K", i, a->col[p], v[p], i / 6);
  }
  double kmax = 0.0;
  for (size_t i = 0; i < mo->ndof; ++i) {
    const double d = mo->Kv[diag_pos(&mo->pat, i)], md = mo->Ms.val[diag_pos(&mo->Ms, i)];
    if (d > kmax) kmax = d;
    if (!(md > 0.0))
      return flapfe__fail(FLAPFE_ENONFINITE, "flapfe_model_assemble: M(%zu, %zu) = %g is not "
                         "positive", i, i, md);
  }
  mo->penalty = mo->opts.penalty_factor * kmax;
  if (!(mo->penalty > 0.0) || !isfinite(mo->penalty))
    return flapfe__fail(FLAPFE_ENONFINITE, "flapfe_model_assemble: the penalty %g (factor %g x "
                       "largest stiffness %g) is not finite and positive", mo->penalty,
                       mo->opts.penalty_factor, kmax);
  mo->assembled = 1;
  return FLAPFE_OK;
}

void flapfe__model_stiffness_mv(const flapfe_model *mo, const double *x, double *y) {
  flapfe__model_k_mv(mo, x, y);
  for (size_t i = 0; i < mo->ndof; ++i)
    if (mo->dof_clamped[i]) y[i] += mo->penalty * x[i];
}

/* The penalty belongs on the diagonal of the stiffness matrices the host sees. */
static int with_penalty(flapfe_matrix which) {
  return which == FLAPFE_MATRIX_STIFFNESS || which == FLAPFE_MATRIX_ROTATING;
}

flapfe_geometry flapfe_model_geometry(const flapfe_model *mo) {
  return mo ? mo->opts.geometry : FLAPFE_GEOMETRY_LINEAR;
}

int flapfe_model_is_assembled(const flapfe_model *mo) {
  return mo ? mo->assembled : 0;
}
const flapfe_mesh *flapfe_model_mesh(const flapfe_model *mo) {
  return mo ? mo->mesh : NULL;
}
size_t flapfe_model_dof_count(const flapfe_model *mo) { return mo ? mo->ndof : 0; }
size_t flapfe_model_bandwidth(const flapfe_model *mo) { return mo ? mo->kd : 0; }

int flapfe_model_dof_index(const flapfe_model *mo, size_t node, flapfe_dof dof,
                           size_t *index) {
  static const char fn[] = "flapfe_model_dof_index";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(index, "index");
  if (node >= mo->mesh->nn)
    return flapfe__fail(FLAPFE_ERANGE, "%s: node %zu >= %zu nodes", fn, node,
                       mo->mesh->nn);
  if ((int)dof < 0 || (int)dof > 5)
    return flapfe__fail(FLAPFE_EINVAL, "%s: dof %d outside 0..5", fn, (int)dof);
  *index = flapfe__model_gdof(mo, node, (int)dof);
  return FLAPFE_OK;
}

int flapfe_model_dof_indices(const flapfe_model *mo, flapfe_dof dof, size_t *index, size_t len) {
  static const char fn[] = "flapfe_model_dof_indices";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(index, "index");
  if ((int)dof < 0 || (int)dof > 5)
    return flapfe__fail(FLAPFE_EINVAL, "%s: dof %d outside 0..5", fn, (int)dof);
  if (len < mo->mesh->nn)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu nodes", fn, len, mo->mesh->nn);
  for (size_t k = 0; k < mo->mesh->nn; ++k) index[k] = flapfe__model_gdof(mo, k, (int)dof);
  return FLAPFE_OK;
}

int flapfe_model_dof_clamped(const flapfe_model *mo, size_t index, int *clamped) {
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(clamped, "clamped");
  if (index >= mo->ndof)
    return flapfe__fail(FLAPFE_ERANGE, "flapfe_model_dof_clamped: DOF %zu >= %zu",
                       index, mo->ndof);
  *clamped = mo->dof_clamped[index];
  return FLAPFE_OK;
}

static int need_assembled(const flapfe_model *mo, const char *fn) {
  if (!mo) return flapfe__fail(FLAPFE_EINVAL, "%s: argument 'model' is NULL", fn);
  if (!mo->assembled)
    return flapfe__fail(FLAPFE_ESTATE,
                       "%s: the model is not assembled (flapfe_model_assemble)", fn);
  return FLAPFE_OK;
}

/* A matrix is held as a band (K + K_G + K_ww), as values on the node-pair
 * pattern (K and the rotating-frame terms) or as the mass CSR (mass). */
typedef struct mview {
  const flapfe_band *band;
  const double *pv;
  int symmetric, mass;
} mview;

static int pick(const flapfe_model *mo, flapfe_matrix which, const char *fn, mview *v) {
  v->band = NULL, v->pv = NULL, v->symmetric = 1, v->mass = 0;
  switch (which) {
  case FLAPFE_MATRIX_MASS: v->mass = 1; return FLAPFE_OK;
  case FLAPFE_MATRIX_STIFFNESS: v->pv = mo->Kv; return FLAPFE_OK; /* + penalty */
  default: break;
  }
  if ((int)which < 0 || (int)which > FLAPFE_MATRIX_ROTATING)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown matrix %d", fn, (int)which);
  if (mo->rot.method < 0)
    return flapfe__fail(FLAPFE_ESTATE,
                       "%s: matrix %d needs flapfe_model_setup_rotation first", fn, (int)which);
  switch (which) {
  case FLAPFE_MATRIX_GYROSCOPIC: v->pv = mo->rot.op.G, v->symmetric = 0; break;
  case FLAPFE_MATRIX_EULER: v->pv = mo->rot.op.Kwd, v->symmetric = 0; break;
  case FLAPFE_MATRIX_SPIN_SOFTENING: v->pv = mo->rot.op.Kww; break;
  case FLAPFE_MATRIX_GEOMETRIC: v->pv = mo->rot.op.Kg; break;
  default:
    if (!mo->rot.op.band_valid)
      return flapfe__fail(FLAPFE_ESTATE,
                         "%s: K + K_G + K_ww is not formed for the current state "
                         "(call flapfe_model_set_state)", fn);
    v->band = &mo->rot.op.Krot;
    break;
  }
  return FLAPFE_OK;
}

int flapfe_model_penalty(const flapfe_model *mo, double *p) {
  int st = need_assembled(mo, "flapfe_model_penalty");
  if (st) return st;
  FLAPFE_CHECK_NULL(p, "penalty");
  *p = mo->penalty;
  return FLAPFE_OK;
}

int flapfe_model_export_band(const flapfe_model *mo, flapfe_matrix which,
                             double *ab, size_t ldab) {
  static const char fn[] = "flapfe_model_export_band";
  int st = need_assembled(mo, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(ab, "ab");
  mview v;
  if ((st = pick(mo, which, fn, &v))) return st;
  if (!v.symmetric)
    return flapfe__fail(FLAPFE_EINVAL, "%s: matrix %d is not symmetric; use CSR", fn,
                       (int)which);
  const size_t ld = mo->kd + 1, n = mo->ndof;
  if (ldab < ld)
    return flapfe__fail(FLAPFE_EINVAL, "%s: ldab = %zu < kd + 1 = %zu", fn, ldab, ld);
  if (v.band) {
    for (size_t j = 0; j < n; ++j) {
      memcpy(ab + j * ldab, v.band->ab + j * ld, ld * sizeof(double));
      for (size_t r = ld; r < ldab; ++r) ab[r + j * ldab] = 0.0;
      if (with_penalty(which) && mo->dof_clamped[j]) ab[j * ldab] += mo->penalty;
    }
    return FLAPFE_OK;
  }
  memset(ab, 0, ldab * n * sizeof(double));
  if (v.mass) {
    flapfe_band out = {n, mo->kd, ldab, ab, NULL};
    flapfe__model_band_scatter(mo, NULL, 0.0, 1.0, NULL, &out);
    return FLAPFE_OK;
  }
  for (size_t i = 0; i < n; ++i)
    for (size_t p = mo->pat.ptr[i]; p < mo->pat.ptr[i + 1]; ++p) {
      const size_t j = mo->pat.col[p];
      if (i >= j) ab[(i - j) + j * ldab] = v.pv[p];
    }
  if (with_penalty(which))
    for (size_t j = 0; j < n; ++j)
      if (mo->dof_clamped[j]) ab[j * ldab] += mo->penalty;
  return FLAPFE_OK;
}

int flapfe_model_export_csr(const flapfe_model *mo, flapfe_matrix which,
                            size_t *row_ptr, size_t *col, double *val, size_t cap,
                            size_t *nnz) {
  static const char fn[] = "flapfe_model_export_csr";
  int st = need_assembled(mo, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(nnz, "nnz");
  mview v;
  if ((st = pick(mo, which, fn, &v))) return st;
  const flapfe_band *b = v.band;
  const flapfe_csr *ms = &mo->Ms;
  const flapfe_adjacency *g = &mo->adj;
  const size_t total = 36 * g->ptr[g->n];
  *nnz = total;
  if (!row_ptr && !col && !val && cap == 0) return FLAPFE_OK;
  if (!row_ptr || !col || !val)
    return flapfe__fail(FLAPFE_EINVAL, "%s: row_ptr, col and val must all be given",
                       fn);
  if (cap < total)
    return flapfe__fail(FLAPFE_EINVAL, "%s: cap = %zu < nnz = %zu", fn, cap, total);
  size_t w = 0;
  for (size_t p = 0; p < g->n; ++p)
    for (int di = 0; di < 6; ++di) {
      const size_t i = 6 * p + (size_t)di;
      row_ptr[i] = w;
      for (size_t k = g->ptr[p]; k < g->ptr[p + 1]; ++k)
        for (int dj = 0; dj < 6; ++dj) {
          const size_t j = 6 * g->idx[k] + (size_t)dj;
          col[w] = j;
          if (v.mass) { /* M couples u-u, v-v and the w DOFs among themselves */
            const int gi = di < 2 ? di : 2, gj = dj < 2 ? dj : 2;
            const size_t off = k - g->ptr[p], per = di < 2 ? 1 : 4;
            val[w] = gi != gj ? 0.0
                              : ms->val[ms->ptr[i] + per * off + (di < 2 ? 0 : (size_t)(dj - 2))];
          } else {
            val[w] = !b ? v.pv[w] : i >= j ? *flapfe__band_at(b, i, j) : *flapfe__band_at(b, j, i);
          }
          if (i == j && with_penalty(which) && mo->dof_clamped[i]) val[w] += mo->penalty;
          ++w;
        }
    }
  row_ptr[mo->ndof] = w;
  return FLAPFE_OK;
}

int flapfe_model_matvec(const flapfe_model *mo, flapfe_matrix which,
                        const double *x, double *y) {
  static const char fn[] = "flapfe_model_matvec";
  int st = need_assembled(mo, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(x, "x");
  FLAPFE_CHECK_NULL(y, "y");
  mview v;
  if ((st = pick(mo, which, fn, &v))) return st;
  if (x == y) return flapfe__fail(FLAPFE_EINVAL, "%s: x and y overlap", fn);
  if (!flapfe__all_finite(x, mo->ndof))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: x is not finite", fn);
  if (v.mass) {
    flapfe__csr_matvec(&mo->Ms, x, y);
  } else if (v.band) {
    flapfe__band_matvec(v.band, x, y);
    if (with_penalty(which))
      for (size_t i = 0; i < mo->ndof; ++i)
        if (mo->dof_clamped[i]) y[i] += mo->penalty * x[i];
  } else {
    flapfe__csr_gemv(&mo->pat, v.pv, 1.0, x, 0.0, y);
    if (with_penalty(which))
      for (size_t i = 0; i < mo->ndof; ++i)
        if (mo->dof_clamped[i]) y[i] += mo->penalty * x[i];
  }
  return FLAPFE_OK;
}
