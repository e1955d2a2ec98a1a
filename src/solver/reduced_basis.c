/*
 * The reduced basis (doc/theory.md, section 11): the lowest modes of the wing
 * at rest plus the static corrections of the load patterns the motion and
 * the air apply, re-orthogonalised.
 *
 *  1. Phi: the `modes` lowest modes of (K + P, M), mass-orthonormal.
 *  2. U = (K + P)^-1 F for the load patterns F (columns), minus their modal
 *     part Phi Phi^T M U: the residual flexibility the truncated modes miss
 *     (Phi^T M (K + P)^-1 = Lambda^-1 Phi^T).
 *  3. Each column scaled to unit strain energy; the Gram matrix U^T (K + P) U
 *     eigen-decomposed, and the directions with singular value above
 *     correction_tol of the largest kept (at most max_corrections): the
 *     corrections, compressed without losing what any pattern needs.
 *  4. V = [Phi, corrections], then the eigenvectors of the reduced pair
 *     (V^T (K + P) V, V^T (M + Ma) V): V becomes mass-orthonormal (added mass
 *     included) and stiffness-diagonal, and its largest eigenvalue tells the
 *     stiffest shape the basis holds.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "../aero/aero_impl.h"
#include "reduced_impl.h"

/* The load patterns to correct for, as columns of F (n x *p). */
static int load_patterns(const flapfe_integrator *it, unsigned which, double **F, size_t *p) {
  const flapfe_model *mo = it->mo;
  const flapfe_aero *a = it->aero;
  const size_t n = it->n;
  size_t cnt = 0;
  const int inertial = it->kin && (which & FLAPFE_CORRECT_INERTIAL);
  const size_t nair = a && (which & FLAPFE_CORRECT_AERO) ? flapfe__aero_corrections(a, NULL) : 0;
  if (inertial) cnt += FLAPFE_NLOAD;
  cnt += nair;
  *p = cnt;
  *F = NULL;
  if (!cnt) return FLAPFE_OK;
  double *f = flapfe__calloc(n, cnt * sizeof(double));
  if (!f) return flapfe__fail(FLAPFE_ENOMEM, "reduced basis: allocation failed");
  size_t c = 0;
  for (int k = 0; inertial && k < FLAPFE_NLOAD; ++k, ++c)
    memcpy(f + c * n, mo->rot.load[k], n * sizeof(double));
  if (nair) flapfe__aero_corrections(a, f + c * n);
  *F = f;
  return FLAPFE_OK;
}

/* K + P (lower band) into R->Kf, factorised. */
static int factor_stiffness(const flapfe_integrator *it, flapfe_reduced *R) {
  flapfe_band *b = &R->Kf;
  int st = flapfe_model_export_band(it->mo, FLAPFE_MATRIX_STIFFNESS, b->ab, b->ld);
  if (st) return st;
  const lapack_int info = LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)b->n,
                                              (lapack_int)b->kd, b->ab, (lapack_int)b->ld);
  if (info)
    return flapfe__fail(FLAPFE_ELAPACK, "reduced basis: K + P is not positive definite (dpbtrf "
                       "info %d): is the wing clamped?", (int)info);
  return FLAPFE_OK;
}

int flapfe__reduced_basis(const flapfe_integrator *it, flapfe_reduced *R) {
  const flapfe_model *mo = it->mo;
  const size_t n = it->n;
  int st = FLAPFE_OK;
  flapfe_modal *md = NULL;
  double *F = NULL, *MU = NULL, *G = NULL, *ev = NULL, *V = NULL, *Kr = NULL, *Mr = NULL,
         *y = NULL, *work = NULL;
  size_t p = 0, r = 0;
  /* 1. modes at rest */
  flapfe_modal_options mopt = FLAPFE_MODAL_OPTIONS_INIT;
  mopt.n_modes = R->o.modes;
  if ((st = flapfe_modal_create(mo, &mopt, &md)) || (st = flapfe_modal_solve(md))) goto done;
  const size_t nm = md->count;
  if ((st = factor_stiffness(it, R))) goto done;
  y = flapfe__calloc(n, sizeof(double));
  if (!y) goto nomem;
  /* the modal solver's modes leave the clamped DOFs at zero; the integrated
   * model moves them against the penalty, and its root reactions are that
   * motion. One inverse iteration on the penalised pencil, phi <- lambda
   * (K + P)^-1 M phi, gives the modes of the integrated model (to lambda /
   * lambda_penalty), then mass-orthonormal again (Gram-Schmidt) */
  for (size_t k = 0; k < nm; ++k) {
    double *ph = md->phi + k * n;
    flapfe__csr_matvec(&mo->Ms, ph, y);
    for (size_t i = 0; i < n; ++i) ph[i] = md->lambda[k] * y[i];
    const lapack_int info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n,
                                                (lapack_int)R->Kf.kd, 1, R->Kf.ab,
                                                (lapack_int)R->Kf.ld, ph, (lapack_int)n);
    if (info) {
      st = flapfe__fail(FLAPFE_ELAPACK, "reduced basis: dpbtrs info %d", (int)info);
      goto done;
    }
    for (int pass = 0; pass < 2; ++pass) {
      flapfe__csr_matvec(&mo->Ms, ph, y);
      for (size_t j = 0; j < k && pass == 0; ++j) {
        const double *pj = md->phi + j * n, c = flapfe__dot(pj, y, n);
        for (size_t i = 0; i < n; ++i) ph[i] -= c * pj[i];
      }
      if (pass == 1) {
        const double nn = sqrt(flapfe__dot(ph, y, n));
        for (size_t i = 0; i < n; ++i) ph[i] /= nn;
      }
    }
  }
  /* 2. static corrections */
  if ((st = load_patterns(it, R->o.corrections, &F, &p))) goto done;
  size_t keep = 0;
  if (p) {
    MU = flapfe__calloc(n, sizeof(double));
    G = flapfe__calloc(p, p * sizeof(double));
    ev = flapfe__calloc(p, sizeof(double));
    if (!MU || !G || !ev) goto nomem;
    const lapack_int info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n,
                                                (lapack_int)R->Kf.kd, (lapack_int)p, R->Kf.ab,
                                                (lapack_int)R->Kf.ld, F, (lapack_int)n);
    if (info) {
      st = flapfe__fail(FLAPFE_ELAPACK, "reduced basis: dpbtrs info %d", (int)info);
      goto done;
    }
    for (size_t c = 0; c < p; ++c) {
      double *u = F + c * n;
      flapfe__csr_matvec(&mo->Ms, u, MU);
      for (size_t k = 0; k < nm; ++k) {
        const double *ph = md->phi + k * n, cm = flapfe__dot(ph, MU, n);
        for (size_t i = 0; i < n; ++i) u[i] -= cm * ph[i];
      }
      flapfe__model_stiffness_mv(mo, u, y);
      const double e = flapfe__dot(u, y, n);
      const double s = e > 0.0 ? 1.0 / sqrt(e) : 0.0; /* a pattern the modes hold: drop */
      for (size_t i = 0; i < n; ++i) u[i] *= s;
    }
    /* 3. compress: Gram matrix in the energy inner product */
    for (size_t c = 0; c < p; ++c) {
      flapfe__model_stiffness_mv(mo, F + c * n, y);
      for (size_t d = c; d < p; ++d) G[d + c * p] = G[c + d * p] = flapfe__dot(F + d * n, y, n);
    }
    /* LAPACK's work array from the library's allocator (the _work routine
     * allocates nothing; its minimum size, 3 p - 1, is enough here) */
    double *lw = flapfe__calloc(3 * p + 1, sizeof(double));
    if (!lw) goto nomem;
    lapack_int info2 = LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'V', 'L', (lapack_int)p, G,
                                          (lapack_int)p, ev, lw, (lapack_int)(3 * p + 1));
    flapfe__free(lw);
    if (info2) {
      st = flapfe__fail(FLAPFE_ELAPACK, "reduced basis: dsyev info %d", (int)info2);
      goto done;
    }
    const double top = ev[p - 1] > 0.0 ? ev[p - 1] : 0.0;
    while (keep < p && keep < R->o.max_corrections && ev[p - 1 - keep] > 0.0 &&
           sqrt(ev[p - 1 - keep]) > R->o.correction_tol * sqrt(top))
      ++keep;
  }
  r = nm + keep;
  R->r = r, R->m = r + 6, R->nmodes = nm, R->ncorr = keep;
  V = flapfe__calloc(n, r * sizeof(double));
  Kr = flapfe__calloc(r, r * sizeof(double));
  Mr = flapfe__calloc(r, r * sizeof(double));
  work = flapfe__calloc(r, sizeof(double));
  if (!V || !Kr || !Mr || !work) goto nomem;
  memcpy(V, md->phi, n * nm * sizeof(double));
  for (size_t k = 0; k < keep; ++k) {
    const double *z = G + (p - 1 - k) * p, s = 1.0 / sqrt(ev[p - 1 - k]);
    double *v = V + (nm + k) * n;
    for (size_t c = 0; c < p; ++c)
      for (size_t i = 0; i < n; ++i) v[i] += s * z[c] * F[c * n + i];
  }
  /* 4. the reduced pair and its eigenvectors */
  for (size_t j = 0; j < r; ++j) {
    flapfe__model_stiffness_mv(mo, V + j * n, y);
    for (size_t i = j; i < r; ++i) Kr[i + j * r] = Kr[j + i * r] = flapfe__dot(V + i * n, y, n);
    flapfe__integ_mass_mv(it, V + j * n, y, 1);
    for (size_t i = j; i < r; ++i) Mr[i + j * r] = Mr[j + i * r] = flapfe__dot(V + i * n, y, n);
  }
  double *lw = flapfe__calloc(3 * r + 1, sizeof(double)); /* dsygv: >= 3 r - 1 */
  if (!lw) goto nomem;
  lapack_int info3 = LAPACKE_dsygv_work(LAPACK_COL_MAJOR, 1, 'V', 'L', (lapack_int)r, Kr,
                                        (lapack_int)r, Mr, (lapack_int)r, work, lw,
                                        (lapack_int)(3 * r + 1));
  flapfe__free(lw);
  if (info3) {
    st = flapfe__fail(FLAPFE_ELAPACK, "reduced basis: the basis is degenerate (dsygv info %d): "
                     "lower max_corrections or raise correction_tol", (int)info3);
    goto done;
  }
  R->max_hz = sqrt(fmax(work[r - 1], 0.0)) / (2.0 * FLAPFE_PI);
  /* W = [V Z, rigid-body modes] */
  if (!(R->W = flapfe__calloc(n, R->m * sizeof(double)))) goto nomem;
  const double origin[3] = {0, 0, 0};
  flapfe__model_rigid_modes(mo, origin, R->W + r * n);
  for (size_t j = 0; j < r; ++j) {
    double *w = R->W + j * n;
    memset(w, 0, n * sizeof(double));
    for (size_t k = 0; k < r; ++k) {
      const double z = Kr[k + j * r];
      const double *v = V + k * n;
      for (size_t i = 0; i < n; ++i) w[i] += z * v[i];
    }
  }
  goto done;
nomem:
  st = flapfe__fail(FLAPFE_ENOMEM, "reduced basis: allocation failed");
done:
  flapfe_modal_free(md);
  flapfe__free(F), flapfe__free(MU), flapfe__free(G), flapfe__free(ev), flapfe__free(V), flapfe__free(Kr), flapfe__free(Mr), flapfe__free(y), flapfe__free(work);
  return st;
}
