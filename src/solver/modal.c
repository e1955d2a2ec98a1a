/* Modal solver handle: workspace, dispatch to a back end, results. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "../core/core.h"
#include "flapfe/vtk.h"
#include "solver.h"


static int check_mode(const flapfe_modal *md, size_t i, const char *fn);

/* Problems this small go to dsbgvx even when ARPACK is available. */
#define FLAPFE_ARPACK_MIN_DOF 400
/* The band and dense paths need an nf x nf workspace: refuse beyond this. */
#define FLAPFE_DENSE_WORKSPACE_MAX_DOF 20000

void flapfe_modal_options_init(flapfe_modal_options *o, size_t size) {
  const flapfe_modal_options d = FLAPFE_MODAL_OPTIONS_INIT;
  flapfe__options_init(o, size, &d, sizeof d);
}

int flapfe_modal_create(const flapfe_model *mo, const flapfe_modal_options *opts,
                        flapfe_modal **out) {
  static const char fn[] = "flapfe_modal_create";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(mo, "model");
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  int st0 = flapfe__options_take(&o, sizeof o, opts, 2 * sizeof(size_t), fn, "opts");
  if (st0) return st0;
  if (o.method < FLAPFE_EIG_AUTO || o.method > FLAPFE_EIG_LAPACK_DENSE)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown method %d", fn, o.method);
  if (o.use_shift && !isfinite(o.shift))
    return flapfe__fail(FLAPFE_EINVAL, "%s: shift = %g is not finite", fn, o.shift);
  if (!isfinite(o.tol) || o.tol < 0.0)
    return flapfe__fail(FLAPFE_EINVAL, "%s: tol = %g must be finite and >= 0", fn,
                       o.tol);
  if (o.max_iter < 1 || o.max_iter > 1000000)
    return flapfe__fail(FLAPFE_EINVAL, "%s: max_iter = %zu outside 1..1e6", fn,
                       o.max_iter);
  size_t nf = 0;
  for (size_t i = 0; i < mo->ndof; ++i) nf += !mo->dof_clamped[i];
  if (o.n_modes < 1 || o.n_modes > nf)
    return flapfe__fail(FLAPFE_EINVAL, "%s: n_modes = %zu outside 1..%zu (free DOFs)",
                       fn, o.n_modes, nf);
  int method = o.method;
  if (method == FLAPFE_EIG_AUTO)
    method = (flapfe_modal_arpack_available() && nf >= FLAPFE_ARPACK_MIN_DOF &&
              nf > 2 * o.n_modes + 20)
                 ? FLAPFE_EIG_ARPACK
                 : FLAPFE_EIG_LAPACK_BAND;
  if (method == FLAPFE_EIG_ARPACK && !flapfe_modal_arpack_available())
    return flapfe__fail(FLAPFE_EUNSUPPORTED,
                       "%s: this build has no ARPACK (FLAPFE_EIG_ARPACK)", fn);
  if (o.factor < FLAPFE_FACTOR_AUTO || o.factor > FLAPFE_FACTOR_CHOLMOD)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown factor %d", fn, o.factor);
  if (o.factor == FLAPFE_FACTOR_CHOLMOD && !flapfe_modal_cholmod_available())
    return flapfe__fail(FLAPFE_EUNSUPPORTED,
                       "%s: this build has no CHOLMOD (FLAPFE_FACTOR_CHOLMOD)", fn);
  if (method == FLAPFE_EIG_ARPACK && o.n_modes + 1 >= nf)
    return flapfe__fail(FLAPFE_EINVAL,
                       "%s: ARPACK needs n_modes < free DOFs - 1 (%zu, %zu)", fn,
                       o.n_modes, nf);
  if (method != FLAPFE_EIG_ARPACK && nf > FLAPFE_DENSE_WORKSPACE_MAX_DOF)
    return flapfe__fail(FLAPFE_EUNSUPPORTED,
                       "%s: %zu free DOFs need an n x n workspace (%.1f GB) on the "
                       "LAPACK path; use FLAPFE_EIG_ARPACK",
                       fn, nf, 8e-9 * (double)nf * (double)nf);
  o.method = method;
  return flapfe__modal_build(mo, &o, NULL, out) ? flapfe__fail(FLAPFE_ENOMEM,
                         "%s: cannot allocate the workspace for %zu DOF", fn, nf)
                                                : FLAPFE_OK;
}

/* Solves K phi = lambda M phi for the stiffness band K (NULL: the model's
 * K); rop (may be NULL) the rotating instant, whose spin sets the ARPACK
 * path's first shift. */
static int solve_with_band(flapfe_modal *md, const flapfe_band *K, const flapfe_rot_op *rop) {
  static const char fn[] = "flapfe_modal_solve";
  const flapfe_model *mo = md->model;
  const int rotating = rop != NULL;
  const double sigma0 = md->opts.use_shift ? md->opts.shift
                        : rotating ? -(mo->lambda_scale + rop->w2)
                                   : -mo->lambda_scale;
  int st = FLAPFE_OK, done = 0;
  if (md->method == FLAPFE_EIG_ARPACK) {
    st = flapfe__eig_arpack_split(md, K, sigma0, !md->opts.use_shift, &done);
    if (!st && !done) st = flapfe__eig_arpack(md, K, sigma0, !md->opts.use_shift);
  } else {
    st = md->method == FLAPFE_EIG_LAPACK_DENSE ? flapfe__eig_dense(md, K) : flapfe__eig_band(md, K);
  }
  if (st) return st;
  /* Expand to full length and mass-normalise. */
  for (size_t a = 0; a < md->k; ++a) {
    double *p = md->phi + a * md->n;
    memset(p, 0, md->n * sizeof(double));
    for (size_t r = 0; r < md->nf; ++r) p[md->free_idx[r]] = md->z[r + a * md->nf];
    flapfe__csr_matvec(&mo->Ms, p, md->t1);
    double mm = 0.0;
    for (size_t i = 0; i < md->n; ++i) mm += p[i] * md->t1[i];
    if (!(mm > 0.0) || !isfinite(mm) || !isfinite(md->lambda[a]))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: mode %zu is not finite", fn, a);
    const double s = 1.0 / sqrt(mm);
    for (size_t i = 0; i < md->n; ++i) p[i] *= s;
  }
  md->count = md->k;
  md->used = md->method;
  md->rotating = rotating, md->rop = rop, md->tangent = 0;
  return FLAPFE_OK;
}

static int solve_with(flapfe_modal *md, const flapfe_rot_op *rop) {
  flapfe__error_saved saved; /* a shift retried inside: success reports nothing */
  flapfe__error_save(&saved);
  const int st = solve_with_band(md, rop ? &rop->Krot : NULL, rop);
  if (st == FLAPFE_OK) flapfe__error_restore(&saved);
  return st;
}

int flapfe_modal_solve(flapfe_modal *md) {
  FLAPFE_CHECK_NULL(md, "modal");
  if (!md->model->assembled) /* a refused call keeps the modes held */
    return flapfe__fail(FLAPFE_ESTATE, "flapfe_modal_solve: the model is not assembled");
  md->count = 0; /* a solve that fails midway leaves no half-written modes */
  return solve_with(md, NULL);
}

int flapfe_modal_solve_rotating(flapfe_modal *md) {
  FLAPFE_CHECK_NULL(md, "modal");
  if (md->model->rot.method < 0)
    return flapfe__fail(FLAPFE_ESTATE,
                       "flapfe_modal_solve_rotating: call flapfe_model_setup_rotation "
                       "and flapfe_model_set_state first");
  if (!md->model->rot.op.band_valid)
    return flapfe__fail(FLAPFE_ESTATE,
                       "flapfe_modal_solve_rotating: the state was combined without its "
                       "band (call flapfe_model_set_state)");
  md->count = 0;
  return solve_with(md, &md->model->rot.op);
}

int flapfe_modal_solve_rotating_at(flapfe_modal *md, const flapfe_rigid_state *s) {
  static const char fn[] = "flapfe_modal_solve_rotating_at";
  FLAPFE_CHECK_NULL(md, "modal");
  FLAPFE_CHECK_NULL(s, "state");
  const flapfe_model *mo = md->model;
  if (mo->rot.method < 0)
    return flapfe__fail(FLAPFE_ESTATE, "%s: call flapfe_model_setup_rotation first", fn);
  if (!md->own.F && flapfe__rot_op_alloc(mo, &md->own, 1))
    return flapfe__fail(FLAPFE_ENOMEM, "%s: cannot allocate the rotating-frame operators", fn);
  /* a refused state leaves the held modes; a failing solve leaves none */
  const int st = flapfe__rot_op_combine(mo, &md->own, s, 1, fn);
  if (st) return st;
  md->count = 0;
  return solve_with(md, &md->own);
}

int flapfe_modal_solve_tangent(flapfe_modal *md, const double *q, size_t len,
                               const flapfe_rigid_state *s) {
  static const char fn[] = "flapfe_modal_solve_tangent";
  FLAPFE_CHECK_NULL(md, "modal");
  FLAPFE_CHECK_NULL(q, "q");
  const flapfe_model *mo = md->model;
  const size_t n = md->n;
  if (!mo->assembled) return flapfe__fail(FLAPFE_ESTATE, "%s: the model is not assembled", fn);
  if (len < n) return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, n);
  if (!flapfe__all_finite(q, n))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the operating point q is not finite", fn);
  if (s && mo->rot.method < 0)
    return flapfe__fail(FLAPFE_ESTATE, "%s: a spinning operating point needs "
                        "flapfe_model_setup_rotation first", fn);
  /* an operating point deflected by more than the span is beyond any plate
   * model (the integrator's divergence bound, 1 span by default): its tangent
   * is meaningless, not a mode set to return */
  flapfe_deflection_measures dm;
  flapfe__deflection_measures(mo, q, &dm);
  if (!(dm.deflection_ratio <= 1.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: the operating point q deflects %g times the span "
                        "(at most 1: beyond any plate model)", fn, dm.deflection_ratio);
  /* the tangent's band: K_t(q), plus the rotating frame's stiffness at s
   * (K_rot - K, the spin softening, Euler and the linear options' K_G) */
  if (!md->kt && !(md->kt = flapfe__calloc(mo->pat.ptr[n], sizeof(double))))
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  if (!md->Kt.ab && flapfe__band_alloc(&md->Kt, n, mo->kd))
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  if (s) {
    if (!md->own.F && flapfe__rot_op_alloc(mo, &md->own, 1))
      return flapfe__fail(FLAPFE_ENOMEM, "%s: cannot allocate the rotating-frame operators", fn);
    const int st = flapfe__rot_op_combine(mo, &md->own, s, 1, fn);
    if (st) return st;
  }
  int st = flapfe__model_internal(mo, q, NULL, md->kt, NULL);
  if (st) return st;
  flapfe__band_zero(&md->Kt);
  flapfe__model_band_add_values(mo, md->kt, 1.0, NULL, &md->Kt);
  if (s) { /* + K_rot - K (the same band layout: n, the model's kd) */
    const double *kr = md->own.Krot.ab;
    for (size_t k = 0; k < md->Kt.ld * n; ++k) md->Kt.ab[k] += kr[k];
    flapfe__model_band_scatter(mo, NULL, -1.0, 0.0, NULL, &md->Kt);
  }
  md->count = 0;
  flapfe__error_saved saved;
  flapfe__error_save(&saved);
  st = solve_with_band(md, &md->Kt, s ? &md->own : NULL); /* own: the instant of s */
  if (st == FLAPFE_OK) flapfe__error_restore(&saved);
  if (!st) md->tangent = 1;
  return st;
}

int flapfe_modal_mac(const flapfe_modal *md, size_t i, const double *ref, size_t len,
                     double *mac) {
  static const char fn[] = "flapfe_modal_mac";
  int st = check_mode(md, i, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(ref, "ref");
  FLAPFE_CHECK_NULL(mac, "mac");
  if (len < md->n)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, md->n);
  if (!flapfe__all_finite(ref, md->n))
    return flapfe__fail(FLAPFE_EINVAL, "%s: the reference is not finite", fn);
  const double *p = md->phi + i * md->n;
  double *t = md->t2;
  flapfe__csr_matvec(&md->model->Ms, ref, t);
  double rr = 0.0, rp = 0.0, pp = 0.0;
  for (size_t r = 0; r < md->n; ++r) rr += ref[r] * t[r], rp += p[r] * t[r];
  flapfe__csr_matvec(&md->model->Ms, p, t);
  for (size_t r = 0; r < md->n; ++r) pp += p[r] * t[r];
  if (!(rr > 0.0)) return flapfe__fail(FLAPFE_EINVAL, "%s: the reference has no mass", fn);
  *mac = rp * rp / (rr * pp);
  return FLAPFE_OK;
}

int flapfe_modal_gyroscopic(flapfe_modal *md, double *hz, size_t len, double *max_real) {
  static const char fn[] = "flapfe_modal_gyroscopic";
  int st = check_mode(md, 0, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(hz, "hz");
  const flapfe_model *mo = md->model;
  if (mo->rot.method < 0 || !md->rotating)
    return flapfe__fail(FLAPFE_ESTATE,
                       "%s: the held modes are not from flapfe_modal_solve_rotating", fn);
  const size_t m = md->count, m2 = 2 * m;
  if (len < m) return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu modes", fn, len, m);
  double *A = flapfe__calloc(m2 * m2 + 2 * m2, sizeof(double));
  if (!A) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  double *wr = A + m2 * m2, *wi = wr + m2;
  /* State space for q = Phi eta (Phi^T M Phi = I):
   * [eta; eta']' = [[0, I], [-Lambda, -Phi^T G Phi]] [eta; eta']. */
  const flapfe_csr G = {mo->ndof, mo->pat.ptr, mo->pat.col, md->rop->G};
  for (size_t j = 0; j < m; ++j) {
    A[j + (m + j) * m2] = 1.0;
    A[(m + j) + j * m2] = -md->lambda[j];
    flapfe__csr_matvec(&G, md->phi + j * md->n, md->t1);
    for (size_t i = 0; i < m; ++i) {
      double g = 0.0;
      for (size_t r = 0; r < md->n; ++r) g += md->phi[i * md->n + r] * md->t1[r];
      A[(m + i) + (m + j) * m2] = -g;
    }
  }
  /* the work-array variant with the library's own workspace: the plain
   * LAPACKE call allocates and prints on failure */
  double wq = 0.0;
  lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)m2, A,
                                       (lapack_int)m2, wr, wi, NULL, 1, NULL, 1, &wq, -1);
  const size_t lwork = info == 0 && wq >= 1.0 ? (size_t)wq : 4 * m2;
  double *work = flapfe__calloc(lwork, sizeof(double));
  if (!work) {
    flapfe__free(A);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)m2, A, (lapack_int)m2, wr, wi,
                            NULL, 1, NULL, 1, work, (lapack_int)lwork);
  flapfe__free(work);
  if (info != 0) {
    flapfe__free(A);
    return flapfe__fail(FLAPFE_ELAPACK, "%s: LAPACK dgeev info = %d", fn, (int)info);
  }
  /* Keep the eigenvalues with Im s >= 0 (one of each conjugate pair; a
   * divergent mode gives a real pair, counted once with frequency 0). */
  size_t c = 0;
  double worst = 0.0;
  for (size_t i = 0; i < m2 && c < m; ++i) {
    const double mod = sqrt(wr[i] * wr[i] + wi[i] * wi[i]);
    if (mod > 0.0) worst = fmax(worst, fabs(wr[i]) / mod);
    if (wi[i] > 0.0 || (wi[i] == 0.0 && wr[i] >= 0.0)) hz[c++] = wi[i] / (2.0 * FLAPFE_PI);
  }
  for (; c < m; ++c) hz[c] = 0.0;
  for (size_t a = 1; a < m; ++a) { /* ascending */
    const double v = hz[a];
    size_t b = a;
    while (b > 0 && hz[b - 1] > v) hz[b] = hz[b - 1], --b;
    hz[b] = v;
  }
  if (max_real) *max_real = worst;
  flapfe__free(A);
  return FLAPFE_OK;
}

int flapfe_modal_sweep(flapfe_modal *md, flapfe_model *model, const double axis[3],
                       const double *omega, size_t n_speeds, double *freq) {
  static const char fn[] = "flapfe_modal_sweep";
  FLAPFE_CHECK_NULL(md, "modal");
  FLAPFE_CHECK_NULL(axis, "axis");
  FLAPFE_CHECK_NULL(omega, "omega");
  FLAPFE_CHECK_NULL(freq, "freq_hz");
  if (model != md->model)
    return flapfe__fail(FLAPFE_EINVAL, "%s: model is not the solver's model", fn);
  const double am = fmax(fabs(axis[0]), fmax(fabs(axis[1]), fabs(axis[2])));
  if (!(am > 0.0) || !isfinite(am))
    return flapfe__fail(FLAPFE_EINVAL, "%s: axis must be a finite non-zero vector", fn);
  const double ax[3] = {axis[0] / am, axis[1] / am, axis[2] / am};
  const double l = am * sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
  if (n_speeds == 0)
    return flapfe__fail(FLAPFE_EINVAL, "%s: n_speeds = 0: nothing to sweep", fn);
  if (!flapfe__all_finite(omega, n_speeds))
    return flapfe__fail(FLAPFE_EINVAL, "%s: a speed is not finite", fn);
  const size_t k = md->k, n = md->n;
  double *prev = flapfe__calloc(n, k * sizeof(double));
  size_t *map = flapfe__calloc(k, sizeof(size_t));
  unsigned char *taken = flapfe__calloc(k, 2);
  double *macs = flapfe__calloc(k, k * sizeof(double));
  if (!prev || !map || !taken || !macs) {
    flapfe__free(prev), flapfe__free(map), flapfe__free(taken), flapfe__free(macs);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  int st = FLAPFE_OK;
  for (size_t s = 0; s < n_speeds && !st; ++s) {
    flapfe_rigid_state state;
    memset(&state, 0, sizeof state);
    for (int d = 0; d < 3; ++d) state.omega[d] = omega[s] * (ax[d] * am / l);
    if ((st = flapfe_modal_solve_rotating_at(md, &state))) break;
    if (s == 0) {
      for (size_t j = 0; j < k; ++j) map[j] = j;
    } else {
      /* Greedy matching by descending MAC of previous tracked j -> current i. */
      for (size_t j = 0; j < k; ++j)
        for (size_t i = 0; i < k; ++i)
          flapfe_modal_mac(md, i, prev + j * n, n, &macs[j + k * i]);
      memset(taken, 0, 2 * k);
      for (size_t round = 0; round < k; ++round) {
        double best = -1.0;
        size_t bj = 0, bi = 0;
        for (size_t j = 0; j < k; ++j)
          for (size_t i = 0; i < k; ++i)
            if (!taken[j] && !taken[k + i] && macs[j + k * i] > best)
              best = macs[j + k * i], bj = j, bi = i;
        taken[bj] = taken[k + bi] = 1;
        map[bj] = bi;
      }
    }
    for (size_t j = 0; j < k; ++j) {
      flapfe_modal_frequency(md, map[j], &freq[s * k + j]);
      memcpy(prev + j * n, md->phi + map[j] * n, n * sizeof(double));
    }
  }
  flapfe__free(prev), flapfe__free(map), flapfe__free(taken), flapfe__free(macs);
  return st;
}

size_t flapfe_modal_count(const flapfe_modal *md) { return md ? md->count : 0; }
int flapfe_modal_method_used(const flapfe_modal *md) { return md ? md->used : 0; }

int flapfe_modal_factor_used(const flapfe_modal *md) { return md ? md->factor_used : 0; }
size_t flapfe_modal_solve_count(const flapfe_modal *md) {
  return md && md->count && md->used == FLAPFE_EIG_ARPACK ? (size_t)md->n_op : 0;
}

static int check_mode(const flapfe_modal *md, size_t i, const char *fn) {
  if (!md) return flapfe__fail(FLAPFE_EINVAL, "%s: argument 'modal' is NULL", fn);
  if (md->count == 0)
    return flapfe__fail(FLAPFE_ESTATE, "%s: no modes (flapfe_modal_solve first)", fn);
  if (i >= md->count)
    return flapfe__fail(FLAPFE_ERANGE, "%s: mode %zu >= %zu modes", fn, i, md->count);
  return FLAPFE_OK;
}

int flapfe_modal_eigenvalue(const flapfe_modal *md, size_t i, double *lambda) {
  int st = check_mode(md, i, "flapfe_modal_eigenvalue");
  if (st) return st;
  FLAPFE_CHECK_NULL(lambda, "lambda");
  *lambda = md->lambda[i];
  return FLAPFE_OK;
}

int flapfe_modal_frequency(const flapfe_modal *md, size_t i, double *hz) {
  int st = check_mode(md, i, "flapfe_modal_frequency");
  if (st) return st;
  FLAPFE_CHECK_NULL(hz, "hz");
  *hz = sqrt(fmax(md->lambda[i], 0.0)) / (2.0 * FLAPFE_PI);
  return FLAPFE_OK;
}

int flapfe_modal_shape(const flapfe_modal *md, size_t i, double *phi, size_t len) {
  static const char fn[] = "flapfe_modal_shape";
  int st = check_mode(md, i, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(phi, "phi");
  if (len < md->n)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, md->n);
  memcpy(phi, md->phi + i * md->n, md->n * sizeof(double));
  return FLAPFE_OK;
}

int flapfe_modal_write_vtk(const flapfe_modal *md, const char *path) {
  static const char fn[] = "flapfe_modal_write_vtk";
  int st = check_mode(md, 0, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(path, "path");
  enum { MAXF = 64 };
  const size_t nf = md->count < MAXF ? md->count : MAXF;
  char names[MAXF][48];
  const char *np[MAXF];
  const double *fp[MAXF];
  for (size_t a = 0; a < nf; ++a) {
    double hz = 0.0;
    flapfe_modal_frequency(md, a, &hz);
    snprintf(names[a], sizeof names[a], "mode_%zu_%.4gHz", a + 1, hz);
    np[a] = names[a];
    fp[a] = md->phi + a * md->n;
  }
  return flapfe_model_write_vtk(md->model, nf, np, fp, path);
}

int flapfe_modal_project(const flapfe_modal *md, const double *q, size_t len, double *eta,
                         size_t k) {
  static const char fn[] = "flapfe_modal_project";
  int st = check_mode(md, 0, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(q, "q");
  FLAPFE_CHECK_NULL(eta, "eta");
  if (len < md->n) return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, md->n);
  if (k > md->count)
    return flapfe__fail(FLAPFE_ERANGE, "%s: k = %zu > %zu modes", fn, k, md->count);
  flapfe__csr_matvec(&md->model->Ms, q, md->t2);
  for (size_t i = 0; i < k; ++i) {
    double s = 0.0;
    for (size_t r = 0; r < md->n; ++r) s += md->phi[i * md->n + r] * md->t2[r];
    eta[i] = s;
  }
  return FLAPFE_OK;
}

int flapfe_modal_effective_mass(const flapfe_modal *md, size_t i, const double ref[3],
                                double out[6]) {
  static const char fn[] = "flapfe_modal_effective_mass";
  int st = check_mode(md, i, fn);
  if (st) return st;
  FLAPFE_CHECK_NULL(out, "out");
  const double zero[3] = {0, 0, 0};
  const double *r0 = ref ? ref : zero;
  if (!flapfe__all_finite(r0, 3)) return flapfe__fail(FLAPFE_EINVAL, "%s: ref is not finite", fn);
  const size_t n = md->n;
  double *rig = flapfe__calloc(n, 6 * sizeof(double));
  if (!rig) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  flapfe__model_rigid_modes(md->model, r0, rig);
  /* mass-normalised phi: m_eff = (phi^T M r)^2 */
  flapfe__csr_matvec(&md->model->Ms, md->phi + i * n, md->t2);
  for (int d = 0; d < 6; ++d) {
    double g = 0.0;
    for (size_t r = 0; r < n; ++r) g += md->t2[r] * rig[(size_t)d * n + r];
    out[d] = g * g;
  }
  flapfe__free(rig);
  return FLAPFE_OK;
}
