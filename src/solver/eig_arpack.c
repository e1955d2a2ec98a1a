/*
 * Shift-invert Lanczos through ARPACK-ng (dsaupd/dseupd, mode 3) on the
 * reduced (clamped DOFs removed) pencil, with a Cholesky factor of
 * K - sigma M: banded (LAPACK) or sparse (CHOLMOD, eig_cholmod.c). ARPACK keeps SAVE'd state inside, so every use of it is
 * serialised by one process-wide lock (the library's only global object).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "solver.h"

#ifdef FLAPFE_HAVE_ARPACK
#include <lapacke.h>
#include <pthread.h>

/* ARPACK's Fortran entry points, called directly with the library's own
 * workspaces: the ISO-C wrappers (dsaupd_c, dseupd_c) allocate inside
 * (dseupd_c converts the logical select array) and crash when that fails.
 * gfortran's convention: arguments by reference, LOGICAL as int, the
 * lengths of the character arguments appended as size_t. */
void dsaupd_(int *ido, const char *bmat, const int *n, const char *which, const int *nev,
             const double *tol, double *resid, const int *ncv, double *v, const int *ldv,
             int *iparam, int *ipntr, double *workd, double *workl, const int *lworkl, int *info,
             size_t bmat_len, size_t which_len);
void dseupd_(const int *rvec, const char *howmny, int *select, double *d, double *z,
             const int *ldz, const double *sigma, const char *bmat, const int *n,
             const char *which, const int *nev, const double *tol, double *resid, const int *ncv,
             double *v, const int *ldv, int *iparam, int *ipntr, double *workd, double *workl,
             const int *lworkl, int *info, size_t howmny_len, size_t bmat_len, size_t which_len);

/* AUTO's threshold on n kd^2 for the sparse factor (see below). */
#define FLAPFE_SPARSE_FACTOR_WORK 3e10

static pthread_mutex_t arpack_lock = PTHREAD_MUTEX_INITIALIZER;

int flapfe_modal_arpack_available(void) { return 1; }

/* The band of A on the problem's DOFs in their reduced order: the largest
 * r - r' of two reduced DOFs within the model's band (every entry the band
 * scatter may write, not only the pattern's). */
static size_t reduced_kd(const flapfe_modal *md) {
  const size_t kd = md->model->kd;
  size_t out = 0, lo = 0;
  for (size_t r = 0; r < md->nf; ++r) {
    const size_t i = md->free_idx[r], first = i > kd ? i - kd : 0;
    while (md->free_idx[lo] < first) ++lo; /* the lowest reduced DOF in reach */
    if (r - lo > out) out = r - lo;
  }
  return out;
}

int flapfe__eig_arpack_alloc(flapfe_modal *md) {
  const size_t nf = md->nf, k = md->k;
  size_t ncv = 2 * k + 1;
  if (ncv < k + 20) ncv = k + 20;
  if (ncv > nf) ncv = nf;
  md->ncv = (int)ncv;
  /* AUTO: the sparse factor where the band's factorisation work n kd^2
   * exceeds 3e10 (bench/modal, 0.7.1: the 200 x 100 plate's bending block,
   * 81 204 DOF at kd 411, 1.4e10: band 2.27 s against CHOLMOD 2.63 s for the
   * eigen-solve; the whole 121 806-DOF pencil at kd 617, 4.6e10: CHOLMOD
   * 4.09 s against band 4.47 s, 0.6) */
  const double kd = (double)reduced_kd(md), work = (double)nf * kd * kd;
  md->sparse = md->opts.factor == FLAPFE_FACTOR_CHOLMOD ||
               (md->opts.factor == FLAPFE_FACTOR_AUTO && flapfe_modal_cholmod_available() &&
                work >= FLAPFE_SPARSE_FACTOR_WORK && !flapfe__host_allocator());
  /* (a host that set its allocator manages memory: AUTO keeps to the band,
   * whose allocations reach it, rather than CHOLMOD and libgomp's, which do
   * not and which exit the process when they fail) */
  /* (the factor's own workspace is made by the first solve that needs it:
   * a split solve, eig_split.c, never does) */
  md->v = flapfe__calloc(nf, ncv * sizeof(double));
  md->workd = flapfe__calloc(nf, 3 * sizeof(double));
  md->workl = flapfe__calloc(ncv, (ncv + 8) * sizeof(double));
  md->resid = flapfe__calloc(nf, sizeof(double));
  md->d = flapfe__calloc(ncv, sizeof(double));
  md->select = flapfe__calloc(ncv, sizeof(int));
  if (!md->v || !md->workd || !md->workl || !md->resid || !md->d ||
      !md->select)
    return -1;
  return 0;
}

/* y_r = M x_r on the reduced space, through full-length scratch. */
static void apply_m(flapfe_modal *md, const double *xr, double *yr) {
  memset(md->t1, 0, md->n * sizeof(double));
  for (size_t r = 0; r < md->nf; ++r) md->t1[md->free_idx[r]] = xr[r];
  flapfe__csr_matvec(&md->model->Ms, md->t1, md->t2);
  for (size_t r = 0; r < md->nf; ++r) yr[r] = md->t2[md->free_idx[r]];
}

/* y_r = (K - sigma M)^-1 b_r (b_r, y_r may alias). */
static int apply_inv(flapfe_modal *md, const double *br, double *yr) {
  if (md->sparse) return flapfe__sparse_factor_solve(md, br, yr) ? 1 : 0;
  if (yr != br) memcpy(yr, br, md->nf * sizeof(double));
  return (int)LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)md->nf,
                                  (lapack_int)md->A.kd, 1, md->A.ab, (lapack_int)md->A.ld, yr,
                                  (lapack_int)md->nf);
}

/* A = K - sigma M on the problem's DOFs (reduced order) and its Cholesky
 * factor. */
static lapack_int factor_shifted(flapfe_modal *md, const flapfe_band *Kfull, double sigma) {
  if (md->sparse) return flapfe__sparse_factor_factor(md, Kfull, sigma);
  flapfe__band_zero(&md->A);
  flapfe__model_band_scatter(md->model, Kfull, 1.0, -sigma, md->red_idx, &md->A);
  return LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)md->nf, (lapack_int)md->A.kd,
                             md->A.ab, (lapack_int)md->A.ld);
}

/* The shifted matrix's workspace, made by its first use. */
static int ensure_factor(flapfe_modal *md) {
  if (md->factor_ready) return FLAPFE_OK;
  if (md->sparse ? flapfe__sparse_factor_alloc(md)
                 : flapfe__band_alloc(&md->A, md->nf, reduced_kd(md))) {
    flapfe__sparse_factor_free(md), flapfe__band_free(&md->A);
    return flapfe__fail(FLAPFE_ENOMEM, "flapfe_modal_solve: cannot allocate the shifted "
                        "matrix's factor (%zu DOF)", md->nf);
  }
  md->factor_ready = 1;
  return FLAPFE_OK;
}

int flapfe__eig_arpack_above(flapfe_modal *md, const flapfe_band *Kfull, double sigma) {
  int st = ensure_factor(md);
  if (st) return st;
  const lapack_int info = factor_shifted(md, Kfull, sigma);
  if (info < 0 && md->sparse) return (int)info; /* a CHOLMOD failure, already described */
  if (info < 0)
    return flapfe__fail(FLAPFE_ELAPACK, "flapfe_modal_solve: LAPACK dpbtrf info = %d", (int)info);
  return info == 0 ? 1 : 0;
}

int flapfe__eig_arpack(flapfe_modal *md, const flapfe_band *Kfull, double sigma0,
                      int retry) {
  static const char fn[] = "flapfe_modal_solve";
  const size_t nf = md->nf, k = md->k;
  int st0 = ensure_factor(md);
  if (st0) return st0;
  double sigma = sigma0;
  lapack_int info = factor_shifted(md, Kfull, sigma);
  /* K + K_G + K_ww may be indefinite: lower the shift until it factorises. */
  for (int tries = 0; info > 0 && retry && tries < 12; ++tries) {
    sigma = 4.0 * sigma - md->model->lambda_scale;
    info = factor_shifted(md, Kfull, sigma);
  }
  if (info < 0) return (int)info; /* a CHOLMOD failure, already described */
  if (info != 0)
    return flapfe__fail(FLAPFE_ELAPACK,
                       "%s: K - sigma M is not positive definite (%s info = %d, sigma = "
                       "%g); choose a shift below the lowest eigenvalue",
                       fn, md->sparse ? "CHOLMOD" : "LAPACK dpbtrf", (int)info, sigma);
  md->factor_used = md->sparse ? FLAPFE_FACTOR_CHOLMOD : FLAPFE_FACTOR_BAND;
  /* Deterministic, generic start vector (ARPACK's own random start would
   * depend on its internal seed). */
  for (size_t r = 0; r < nf; ++r)
    md->resid[r] = 1.0 + 0.5 * sin(0.7 * (double)r) + 0.25 * cos(1.3 * (double)r);
  int iparam[11] = {0}, ipntr[14] = {0};
  iparam[0] = 1;
  iparam[2] = (int)md->opts.max_iter;
  iparam[6] = 3;
  int ido = 0, ainfo = 1, st = FLAPFE_OK;
  const int lworkl = md->ncv * (md->ncv + 8), n_i = (int)nf, k_i = (int)k;
  pthread_mutex_lock(&arpack_lock);
  for (;;) {
    dsaupd_(&ido, "G", &n_i, "LM", &k_i, &md->opts.tol, md->resid, &md->ncv, md->v, &n_i, iparam,
            ipntr, md->workd, md->workl, &lworkl, &ainfo, 1, 2);
    double *x = md->workd + ipntr[0] - 1, *y = md->workd + ipntr[1] - 1;
    if (ido == -1) {
      apply_m(md, x, y);
      if (apply_inv(md, y, y)) {
        st = flapfe__fail(FLAPFE_ELAPACK, "%s: the shifted solve failed", fn);
        break;
      }
    } else if (ido == 1) {
      const double *bx = md->workd + ipntr[2] - 1;
      if (apply_inv(md, bx, y)) {
        st = flapfe__fail(FLAPFE_ELAPACK, "%s: the shifted solve failed", fn);
        break;
      }
    } else if (ido == 2) {
      apply_m(md, x, y);
    } else {
      break;
    }
  }
  md->n_op = iparam[8];
  if (!st && ainfo < 0)
    st = flapfe__fail(FLAPFE_ELAPACK, "%s: ARPACK dsaupd info = %d", fn, ainfo);
  else if (!st && (ainfo == 1 || iparam[4] < (int)k))
    st = flapfe__fail(FLAPFE_ENOCONV,
                     "%s: ARPACK converged %d of %zu modes in %d restarts "
                     "(raise max_iter or check the shift)",
                     fn, iparam[4], k, iparam[2]);
  else if (!st && ainfo != 0)
    st = flapfe__fail(FLAPFE_ENOCONV, "%s: ARPACK dsaupd info = %d", fn, ainfo);
  if (!st) {
    int einfo = 0;
    const int rvec = 1;
    dseupd_(&rvec, "A", md->select, md->d, md->z, &n_i, &sigma, "G", &n_i, "LM", &k_i,
            &md->opts.tol, md->resid, &md->ncv, md->v, &n_i, iparam, ipntr, md->workd, md->workl,
            &lworkl, &einfo, 1, 1, 2);
    if (einfo != 0)
      st = flapfe__fail(FLAPFE_ELAPACK, "%s: ARPACK dseupd info = %d", fn, einfo);
  }
  pthread_mutex_unlock(&arpack_lock);
  if (st) return st;
  /* Ascending order with vectors (dseupd's order is not promised). */
  for (size_t a = 0; a < k; ++a) md->lambda[a] = md->d[a];
  for (size_t a = 0; a < k; ++a) {
    size_t best = a;
    for (size_t b = a + 1; b < k; ++b)
      if (md->lambda[b] < md->lambda[best]) best = b;
    if (best != a) {
      double t = md->lambda[a];
      md->lambda[a] = md->lambda[best], md->lambda[best] = t;
      for (size_t r = 0; r < nf; ++r) {
        t = md->z[r + a * nf];
        md->z[r + a * nf] = md->z[r + best * nf], md->z[r + best * nf] = t;
      }
    }
  }
  return FLAPFE_OK;
}

#else /* no ARPACK in this build */

int flapfe_modal_arpack_available(void) { return 0; }
int flapfe__eig_arpack_alloc(flapfe_modal *md) {
  (void)md;
  return -1;
}
int flapfe__eig_arpack(flapfe_modal *md, const flapfe_band *Kfull, double sigma0,
                      int retry) {
  (void)md, (void)Kfull, (void)sigma0, (void)retry;
  return flapfe__fail(FLAPFE_EUNSUPPORTED, "flapfe_modal_solve: built without ARPACK");
}
int flapfe__eig_arpack_above(flapfe_modal *md, const flapfe_band *Kfull, double sigma) {
  (void)md, (void)Kfull, (void)sigma;
  return flapfe__fail(FLAPFE_EUNSUPPORTED, "flapfe_modal_solve: built without ARPACK");
}

#endif
