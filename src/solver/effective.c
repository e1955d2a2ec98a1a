/*
 * The effective matrix of a time step, built here and nowhere else:
 *   A = cm (M + Ma) + cf [K + P + K_rot + Ka + c1 (a M + b K + Ca + G)],
 * K the free elastic stiffness, P the clamp penalty (on clamped diagonals),
 * K_rot = K_G + K_ww + K_wd and G of the model's current kinematic state, and
 * Ma, Ca, Ka the constant matrices of the load terms (added mass,
 * aerodynamic damping and stiffness).
 *
 * It is returned in two parts: a symmetric part in lower band storage (for a
 * Cholesky factorisation) holding everything constant and symmetric plus a
 * snapshot S of the symmetric rotating part, and the rest on the node-pair
 * pattern. The two always sum to A.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

/* X = cm Ma + cf c1 Ca + cf Ka at pattern entry p. */
static double added(const flapfe_integrator *it, const flapfe_step_coef *c, size_t p) {
  double x = 0.0;
  if (it->Ma) x += c->cm * it->Ma[p];
  if (it->Ca) x += c->cf * c->c1 * it->Ca[p];
  if (it->Ka) x += c->cf * it->Ka[p];
  return x;
}

void flapfe__effective_symmetric(const flapfe_integrator *it, const flapfe_step_coef *c,
                                const double *S, flapfe_band *out) {
  const flapfe_model *mo = it->mo;
  const size_t n = it->n;
  const double ra = it->o.rayleigh_mass, rb = it->o.rayleigh_stiff;
  const double cm = c->cm, cf = c->cf, c1 = c->c1;
  flapfe__band_zero(out);
  flapfe__model_band_scatter(mo, NULL, cf * (1.0 + c1 * rb), cm + cf * c1 * ra, NULL, out);
  for (size_t j = 0; j < n; ++j)
    if (mo->dof_clamped[j]) *flapfe__band_at(out, j, j) += cf * mo->penalty;
  if (!it->nnz) return;
  const int has_added = it->Ma || it->Ca || it->Ka;
  if (!S && !has_added) return;
  const size_t *row = mo->pat_row, *col = mo->pat.col, *tr = mo->pat_tr;
  for (size_t p = 0; p < it->nnz; ++p) {
    const size_t i = row[p], j = col[p];
    if (i < j) continue;
    double v = S ? cf * S[p] : 0.0;
    if (has_added) v += 0.5 * (added(it, c, p) + added(it, c, tr[p]));
    *flapfe__band_at(out, i, j) += v;
  }
}

void flapfe__effective_rest(const flapfe_integrator *it, const flapfe_step_coef *c,
                           const double *S, double *D) {
  const size_t nnz = it->nnz;
  const double cf = c->cf;
  if (flapfe__integ_rotating(it)) {
    const double *g = it->rop.Kg, *w = it->rop.Kww, *d = it->rop.Kwd, *G = it->rop.G;
    const double cg = it->o.gyroscopic ? c->c1 : 0.0;
    for (size_t p = 0; p < nnz; ++p)
      D[p] = cf * (g[p] + w[p] + d[p] - (S ? S[p] : 0.0) + cg * G[p]);
  } else if (S) { /* only the terms' tangents: A0 holds them, A does not */
    for (size_t p = 0; p < nnz; ++p) D[p] = -cf * S[p];
  } else {
    memset(D, 0, nnz * sizeof *D);
  }
  /* the skew part of the constant matrices (precomputed, usually none) */
  const double ck[3] = {c->cm, c->cf * c->c1, c->cf};
  for (int k = 0; k < 3; ++k)
    if (it->skew[k])
      for (size_t p = 0; p < nnz; ++p) D[p] += ck[k] * it->skew[k][p];
}

void flapfe__effective_general(const flapfe_integrator *it, const flapfe_step_coef *c,
                              flapfe_band *sym, double *D, double *gb, size_t ld) {
  const size_t n = it->n, kd = it->mo->kd, bl = sym->ld;
  flapfe__effective_symmetric(it, c, NULL, sym);
  memset(gb, 0, ld * n * sizeof(double));
  /* LAPACK general band: A(i,j) at gb[2 kd + i - j + j ld] (kl = ku = kd). */
#define GB(i, j) gb[(2 * kd + (i) - (j)) + (j) * ld]
  for (size_t j = 0; j < n; ++j)
    for (size_t r = 0; r < bl && j + r < n; ++r) {
      const double v = sym->ab[r + j * bl];
      GB(j + r, j) += v;
      if (r) GB(j, j + r) += v;
    }
  if (it->nnz) {
    flapfe__effective_rest(it, c, NULL, D);
    const size_t *row = it->mo->pat_row, *col = it->mo->pat.col;
    for (size_t p = 0; p < it->nnz; ++p) GB(row[p], col[p]) += D[p];
  }
#undef GB
}

int flapfe_integrator_export_effective(const flapfe_integrator *it, double dt,
                                       flapfe_effective_part part, double *ab, size_t ldab) {
  static const char fn[] = "flapfe_integrator_export_effective";
  FLAPFE_CHECK_NULL(it, "integrator");
  FLAPFE_CHECK_NULL(ab, "ab");
  if (it->ops->reduced)
    return flapfe__fail(FLAPFE_ESTATE, "%s: a reduced-order integrator has no full-order "
                       "effective matrix", fn);
  if (!(dt > 0.0) || !isfinite(dt))
    return flapfe__fail(FLAPFE_EINVAL, "%s: dt = %g must be finite and > 0", fn, dt);
  if (part != FLAPFE_EFFECTIVE_FULL && part != FLAPFE_EFFECTIVE_SYMMETRIC)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown part %d", fn, part);
  const size_t n = it->n, kd = it->mo->kd, need = part == FLAPFE_EFFECTIVE_FULL ? 3 * kd + 1 : kd + 1;
  if (ldab < need)
    return flapfe__fail(FLAPFE_EINVAL, "%s: ldab = %zu < %zu", fn, ldab, need);
  flapfe_scheme_step sc;
  flapfe__scheme_step_init(&it->sc, 0.0, dt, &sc);
  const flapfe_step_coef c = {sc.cm, sc.cf, sc.c1, dt};
  flapfe_band sym;
  double *S = NULL, *D = NULL, *gb = NULL;
  int bad = flapfe__band_alloc(&sym, n, kd);
  if (!bad && it->nnz)
    bad = !(S = flapfe__calloc(it->nnz, sizeof(double))) || !(D = flapfe__calloc(it->nnz, sizeof(double)));
  if (!bad && part == FLAPFE_EFFECTIVE_FULL) bad = !(gb = flapfe__calloc(n, (3 * kd + 1) * sizeof(double)));
  if (bad) {
    flapfe__band_free(&sym), flapfe__free(S), flapfe__free(D), flapfe__free(gb);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  if (part == FLAPFE_EFFECTIVE_FULL) {
    flapfe__effective_general(it, &c, &sym, D, gb, 3 * kd + 1);
    for (size_t j = 0; j < n; ++j)
      for (size_t r = 0; r < ldab; ++r) ab[r + j * ldab] = r < 3 * kd + 1 ? gb[r + j * (3 * kd + 1)] : 0.0;
  } else {
    const int rot = flapfe__integ_rotating(it);
    if (rot)
      for (size_t p = 0; p < it->nnz; ++p) S[p] = it->rop.Kg[p] + it->rop.Kww[p];
    flapfe__effective_symmetric(it, &c, rot ? S : NULL, &sym);
    for (size_t j = 0; j < n; ++j)
      for (size_t r = 0; r < ldab; ++r) ab[r + j * ldab] = r < kd + 1 ? sym.ab[r + j * (kd + 1)] : 0.0;
  }
  flapfe__band_free(&sym), flapfe__free(S), flapfe__free(D), flapfe__free(gb);
  return FLAPFE_OK;
}
