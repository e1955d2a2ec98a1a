/*
 * Aeroelastic stability of the wing at rest in a free stream (flapfe/
 * stability.h, doc/theory.md, section 10.5): the thin-aerofoil model's
 * damping C_a and stiffness K_a projected on the modes at rest, the first-
 * order system with or without Wagner's lag states, its eigenvalues by
 * LAPACK's dgeev, and a speed sweep that follows each mode at rest by the
 * modal assurance criterion of the eigenvectors' modal participations.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../aero/aero_impl.h"
#include "../core/core.h"
#include "flapfe/stability.h"
#include "solver.h"

#define JA flapfe__jones_a /* Jones' coefficients, aero_impl.h's one copy */
#define JB flapfe__jones_b

void flapfe_stability_options_init(flapfe_stability_options *o, size_t size) {
  const flapfe_stability_options d = FLAPFE_STABILITY_OPTIONS_INIT;
  flapfe__options_init(o, size, &d, sizeof d);
}

/* m x m projection P = Phi^T X Phi of a pattern matrix X (w: n scratch). */
static void project(const flapfe_model *mo, const double *phi, size_t n, size_t m,
                    const double *X, double *w, double *P) {
  for (size_t j = 0; j < m; ++j) {
    flapfe__csr_gemv(&mo->pat, X, 1.0, phi + j * n, 0.0, w);
    flapfe__project_columns(phi, n, m, w, P + m * j);
  }
}

typedef struct eig_work {
  size_t m, N;           /* basis, system size */
  double *A, *wr, *wi, *vr, *work, *Ch, *Kh, *w;
  lapack_int lwork;
} eig_work;

static void work_free(eig_work *e) {
  flapfe__free(e->A), flapfe__free(e->wr), flapfe__free(e->wi), flapfe__free(e->vr);
  flapfe__free(e->work), flapfe__free(e->Ch), flapfe__free(e->Kh), flapfe__free(e->w);
  memset(e, 0, sizeof *e);
}

static int work_alloc(eig_work *e, size_t m, size_t N, size_t n) {
  memset(e, 0, sizeof *e);
  e->m = m, e->N = N;
  if (!(e->A = flapfe__calloc(N * N, sizeof(double))) || !(e->wr = flapfe__calloc(N, sizeof(double))) ||
      !(e->wi = flapfe__calloc(N, sizeof(double))) || !(e->vr = flapfe__calloc(N * N, sizeof(double))) ||
      !(e->Ch = flapfe__calloc(m * m, sizeof(double))) || !(e->Kh = flapfe__calloc(m * m, sizeof(double))) ||
      !(e->w = flapfe__calloc(n, sizeof(double))))
    return -1;
  double q;
  if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)N, e->A, (lapack_int)N, e->wr,
                         e->wi, NULL, 1, e->vr, (lapack_int)N, &q, -1))
    return -1;
  e->lwork = (lapack_int)q;
  return (e->work = flapfe__calloc((size_t)e->lwork, sizeof(double))) ? 0 : -1;
}

/* The system matrix of the aero handle a (thin-aerofoil) on the modes, and
 * its eigen-decomposition into e. */
static int solve(const flapfe_aero *a, const flapfe_modal *md, size_t m,
                 const flapfe_stability_options *o, eig_work *e, const char *fn) {
  const flapfe_model *mo = md->model;
  const size_t n = md->n, N = e->N;
  project(mo, md->phi, n, m, a->Ca, e->w, e->Ch);
  project(mo, md->phi, n, m, a->Ka, e->w, e->Kh);
  double *A = e->A;
  memset(A, 0, N * N * sizeof *A);
#define AT(i, j) A[(i) + N * (j)]
  const double share = a->wagner ? 1.0 - JA[0] - JA[1] : 1.0;
  for (size_t i = 0; i < m; ++i) {
    AT(i, m + i) = 1.0; /* eta' */
    const double lam = md->lambda[i];
    AT(m + i, i) -= lam;
    AT(m + i, m + i) -= o->rayleigh_mass + o->rayleigh_stiff * lam;
    for (size_t j = 0; j < m; ++j) {
      AT(m + i, j) -= share * e->Kh[i + m * j];
      AT(m + i, m + j) -= share * e->Ch[i + m * j];
    }
  }
  if (a->wagner) { /* the lag states zeta_1, zeta_2 (m each) */
    for (int s = 0; s < 2; ++s) {
      const size_t z0 = 2 * m + (size_t)s * m;
      const double rate = JB[s] * a->Umag / a->bref;
      for (size_t i = 0; i < m; ++i) {
        AT(m + i, z0 + i) = 1.0;
        AT(z0 + i, z0 + i) = -rate;
        for (size_t j = 0; j < m; ++j) {
          AT(z0 + i, j) = -rate * JA[s] * e->Kh[i + m * j];
          AT(z0 + i, m + j) = -rate * JA[s] * e->Ch[i + m * j];
        }
      }
    }
  }
#undef AT
  /* LAPACK prints through xerbla on a non-finite matrix: refuse it first
   * (an air stiffness that overflows at an absurd speed) */
  for (size_t k = 0; k < N * N; ++k)
    if (!isfinite(A[k]))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: the system matrix at speed %g m/s is not finite "
                          "(the air's stiffness and damping overflow)", fn, a->Umag);
  const lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)N, A,
                                             (lapack_int)N, e->wr, e->wi, NULL, 1, e->vr,
                                             (lapack_int)N, e->work, e->lwork);
  if (info) return flapfe__fail(FLAPFE_ELAPACK, "%s: LAPACK dgeev info = %d", fn, (int)info);
  for (size_t k = 0; k < N; ++k)
    if (!isfinite(e->wr[k]) || !isfinite(e->wi[k]))
      return flapfe__fail(FLAPFE_ENONFINITE, "%s: an eigenvalue is not finite", fn);
  return FLAPFE_OK;
}

typedef struct eig_item {
  double re, im, mag;
  size_t col; /* eigenvector column (the real part's for a pair) */
} eig_item;

static int by_mag(const void *p, const void *q) {
  const eig_item *a = p, *b = q;
  return (a->mag > b->mag) - (a->mag < b->mag);
}

/* The eigenvalues with im >= 0, ascending in |mu|, and their participations
 * |eta_j| / max (shapes: cnt * m), into items (N entries). */
static size_t collect(const eig_work *e, eig_item *items, double *shapes) {
  const size_t N = e->N, m = e->m;
  size_t c = 0;
  for (size_t k = 0; k < N; ++k) {
    if (e->wi[k] < 0.0) continue; /* the conjugate, after its partner */
    items[c].re = e->wr[k], items[c].im = e->wi[k];
    items[c].mag = hypot(e->wr[k], e->wi[k]), items[c].col = k;
    ++c;
  }
  qsort(items, c, sizeof *items, by_mag);
  for (size_t k = 0; shapes && k < c; ++k) {
    const size_t col = items[k].col;
    const double *vre = e->vr + col * N, *vim = items[k].im > 0.0 ? e->vr + (col + 1) * N : NULL;
    double mx = 0.0;
    for (size_t j = 0; j < m; ++j) {
      const double v = vim ? hypot(vre[j], vim[j]) : fabs(vre[j]);
      shapes[k * m + j] = v, mx = fmax(mx, v);
    }
    for (size_t j = 0; j < m && mx > 0.0; ++j) shapes[k * m + j] /= mx;
  }
  return c;
}

static void to_mode(const eig_item *it, flapfe_aeroelastic_mode *o) {
  o->re = it->re, o->im = it->im, o->freq_hz = it->im / (2.0 * FLAPFE_PI);
  o->damping_ratio = it->mag > 0.0 ? -it->re / it->mag : 0.0;
}

static int check(const flapfe_modal *md, const flapfe_stability_options *opts,
                 flapfe_stability_options *o, size_t *m, const char *fn) {
  FLAPFE_CHECK_NULL(md, "modes");
  flapfe_stability_options d = FLAPFE_STABILITY_OPTIONS_INIT;
  const int st = flapfe__options_take(&d, sizeof d, opts, sizeof d, fn, "opts");
  if (st) return st;
  *o = d;
  if (!md->count)
    return flapfe__fail(FLAPFE_ESTATE, "%s: the modal solver holds no modes (flapfe_modal_solve)",
                        fn);
  if (md->rotating)
    return flapfe__fail(FLAPFE_ESTATE, "%s: the modes are rotating ones; the stability of the "
                        "wing at rest needs the modes at rest (flapfe_modal_solve)", fn);
  *m = o->n_modes ? o->n_modes : md->count;
  if (*m > md->count)
    return flapfe__fail(FLAPFE_EINVAL, "%s: n_modes = %zu, the solver holds %zu", fn, o->n_modes,
                        md->count);
  if (!(o->rayleigh_mass >= 0.0) || !(o->rayleigh_stiff >= 0.0) || !isfinite(o->rayleigh_mass) ||
      !isfinite(o->rayleigh_stiff))
    return flapfe__fail(FLAPFE_EINVAL, "%s: Rayleigh coefficients %g, %g must be finite and >= 0",
                        fn, o->rayleigh_mass, o->rayleigh_stiff);
  return FLAPFE_OK;
}

int flapfe_aeroelastic_eigen(const flapfe_aero *a, const flapfe_modal *md,
                             const flapfe_stability_options *opts, flapfe_aeroelastic_mode *out,
                             double *shapes, size_t cap, size_t *count) {
  static const char fn[] = "flapfe_aeroelastic_eigen";
  FLAPFE_CHECK_NULL(a, "aero");
  FLAPFE_CHECK_NULL(count, "count");
  flapfe_stability_options o;
  size_t m;
  int st = check(md, opts, &o, &m, fn);
  if (st) return st;
  if (!a->Ca || !a->Ka)
    return flapfe__fail(FLAPFE_EUNSUPPORTED, "%s: the frozen-time linearisation is that of the "
                        "thin-aerofoil model (flapfe_aero_create_thin_aerofoil); this is a %s model",
                        fn, a->kind->name);
  if (a->mo != md->model)
    return flapfe__fail(FLAPFE_EINVAL, "%s: the modes and the aerodynamic model belong to "
                        "different models", fn);
  const size_t N = (a->wagner ? 4 : 2) * m;
  eig_work e;
  memset(&e, 0, sizeof e); /* freed whatever was made */
  eig_item *items = flapfe__calloc(N, sizeof *items);
  double *sh = flapfe__calloc(N, m * sizeof(double));
  if (!items || !sh || work_alloc(&e, m, N, md->n)) {
    flapfe__free(items), flapfe__free(sh), work_free(&e);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  st = solve(a, md, m, &o, &e, fn);
  if (!st) {
    const size_t c = collect(&e, items, sh);
    *count = c;
    if (c > cap || (!out && cap)) {
      st = flapfe__fail(FLAPFE_ERANGE, "%s: %zu eigenvalues, room for %zu", fn, c, cap);
    } else {
      for (size_t k = 0; k < c; ++k) to_mode(&items[k], &out[k]);
      if (shapes) memcpy(shapes, sh, c * m * sizeof(double));
    }
  }
  flapfe__free(items), flapfe__free(sh), work_free(&e);
  return st;
}

/* ---- the sweep ---- */

typedef struct sweep {
  flapfe_model *mo;
  const flapfe_modal *md;
  flapfe_thin_aerofoil_options air;
  double dir[3];
  flapfe_stability_options o;
  size_t m, N;
  eig_work e;
  eig_item *items;
  double *sh;
} sweep;

static double mac(const double *a, const double *b, size_t m) {
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (size_t j = 0; j < m; ++j) ab += a[j] * b[j], aa += a[j] * a[j], bb += b[j] * b[j];
  return aa > 0.0 && bb > 0.0 ? ab * ab / (aa * bb) : 0.0;
}

/* The eigenvalues at speed U (items, sh: *c of them). */
static int at_speed(sweep *S, double U, size_t *c, const char *fn) {
  flapfe_thin_aerofoil_options air = S->air;
  for (int k = 0; k < 3; ++k) air.free_stream[k] = U * S->dir[k];
  flapfe_aero *a = NULL;
  int st = flapfe_aero_create_thin_aerofoil(S->mo, &air, &a);
  if (!st) st = solve(a, S->md, S->m, &S->o, &S->e, fn);
  if (!st) *c = collect(&S->e, S->items, S->sh);
  flapfe_aero_free(a);
  return st;
}

/* Assigns the branches (previous participations prev, m each) to the
 * eigenvalues by the largest MAC first; pick[j] the item of branch j. */
static void assign(const sweep *S, size_t c, const double *prev, size_t *pick) {
  const size_t m = S->m;
  unsigned char *used = (unsigned char *)S->e.w; /* scratch: n >= N bytes */
  memset(used, 0, c);
  for (size_t j = 0; j < m; ++j) pick[j] = (size_t)-1;
  for (size_t round = 0; round < m; ++round) {
    double best = -1.0;
    size_t bj = 0, bk = 0;
    for (size_t j = 0; j < m; ++j) {
      if (pick[j] != (size_t)-1) continue;
      for (size_t k = 0; k < c; ++k) {
        if (used[k]) continue;
        const double v = mac(prev + j * m, S->sh + k * m, m);
        if (v > best) best = v, bj = j, bk = k;
      }
    }
    if (best < 0.0) break;
    pick[bj] = bk, used[bk] = 1;
  }
}

/* The largest real part among the real (g[0]) and the complex (g[1])
 * eigenvalues of items, and which (-inf, 0 if none), less 1e-9 of the
 * largest |mu|: the plate's in-plane modes carry no aerodynamic damping, so
 * their real parts are zero up to round-off (5e-12 1/s seen at 14 kHz), and
 * must not count as growing. */
static void largest(const sweep *S, size_t c, double g[2], size_t arg[2]) {
  double scale = 0.0;
  g[0] = g[1] = -INFINITY, arg[0] = arg[1] = 0;
  for (size_t k = 0; k < c; ++k) {
    const int kind = S->items[k].im > 0.0;
    scale = fmax(scale, S->items[k].mag);
    if (S->items[k].re > g[kind]) g[kind] = S->items[k].re, arg[kind] = k;
  }
  g[0] -= 1e-9 * scale, g[1] -= 1e-9 * scale;
}

int flapfe_aeroelastic_sweep(flapfe_model *mo, const flapfe_modal *md,
                             const flapfe_thin_aerofoil_options *air, const double *speeds,
                             size_t n, const flapfe_stability_options *opts,
                             flapfe_aeroelastic_mode *out, flapfe_stability_report *report) {
  static const char fn[] = "flapfe_aeroelastic_sweep";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(air, "air");
  FLAPFE_CHECK_NULL(speeds, "speeds");
  int st = report ? flapfe__output_check(report, sizeof *report, fn, "report") : FLAPFE_OK;
  if (st) return st;
  sweep S;
  memset(&S, 0, sizeof S);
  if ((st = check(md, opts, &S.o, &S.m, fn))) return st;
  if (md->model != mo)
    return flapfe__fail(FLAPFE_EINVAL, "%s: the modes were solved on another model", fn);
  st = flapfe__options_take(&S.air, sizeof S.air, air, sizeof S.air, fn, "air");
  if (st) return st;
  const double *u = S.air.free_stream, nu = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (!(nu > 0.0) || !isfinite(nu))
    return flapfe__fail(FLAPFE_EINVAL, "%s: air->free_stream gives the stream's direction: it "
                        "must be finite and non-zero", fn);
  for (int k = 0; k < 3; ++k) S.dir[k] = u[k] / nu;
  if (n < 1) return flapfe__fail(FLAPFE_EINVAL, "%s: no speeds", fn);
  for (size_t i = 0; i < n; ++i)
    if (!(speeds[i] >= 1e-6) || !isfinite(speeds[i]) || (i && !(speeds[i] > speeds[i - 1])))
      return flapfe__fail(FLAPFE_EINVAL, "%s: speed %zu (%g) must be finite, >= 1e-6 and "
                          "ascending", fn, i, speeds[i]);
    else if (!isfinite(S.air.rho_air * speeds[i] * speeds[i]))
      return flapfe__fail(FLAPFE_EINVAL, "%s: speed %zu (%g m/s): its dynamic pressure "
                          "overflows", fn, i, speeds[i]);
  const size_t m = S.m;
  S.md = md, S.mo = mo, S.N = (S.air.wagner ? 4 : 2) * m;
  size_t *pick = flapfe__calloc(m, sizeof *pick);
  double *prev = flapfe__calloc(m, m * sizeof(double));
  S.items = flapfe__calloc(S.N, sizeof *S.items);
  S.sh = flapfe__calloc(S.N, m * sizeof(double));
  if (!pick || !prev || !S.items || !S.sh || work_alloc(&S.e, m, S.N, md->n) ||
      md->n < S.N) {
    st = md->n < S.N ? flapfe__fail(FLAPFE_EINVAL, "%s: too many modes for the model", fn)
                     : flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
    goto done;
  }
  for (size_t j = 0; j < m; ++j) prev[j * m + j] = 1.0; /* the modes at rest */
  flapfe_stability_report rep;
  memset(&rep, 0, sizeof rep);
  rep.struct_size = sizeof rep;
  double g0[2] = {0.0, 0.0}; /* the last speed's largest real part: real, complex eigenvalues */
  for (size_t i = 0; i < n && !st; ++i) {
    size_t c = 0;
    if ((st = at_speed(&S, speeds[i], &c, fn))) break;
    assign(&S, c, prev, pick);
    for (size_t j = 0; j < m && !st; ++j) {
      if (pick[j] == (size_t)-1) {
        st = flapfe__fail(FLAPFE_ENOCONV, "%s: branch %zu lost at %g m/s", fn, j, speeds[i]);
        break;
      }
      if (out) to_mode(&S.items[pick[j]], &out[i * m + j]);
      memcpy(prev + j * m, S.sh + pick[j] * m, m * sizeof(double));
    }
    if (st) break;
    double g1[2];
    size_t arg[2];
    largest(&S, c, g1, arg);
    /* what the crossings need of this speed's eigenvalues, before a bisection
     * overwrites them */
    const double im_at[2] = {c ? S.items[arg[0]].im : 0.0, c ? S.items[arg[1]].im : 0.0};
    for (int kind = 0; kind < 2 && !st; ++kind) {
      double *found = kind ? &rep.flutter_speed : &rep.divergence_speed;
      if (*found != 0.0 || !(g1[kind] > 0.0) || (i > 0 && g0[kind] > 0.0)) continue;
      /* the branch whose eigenvalue it is */
      size_t branch = 0;
      for (size_t j = 0; j < m; ++j)
        if (pick[j] == arg[kind]) branch = j;
      double a = i > 0 ? speeds[i - 1] : 0.0, b = speeds[i], im_b = im_at[kind];
      if (i == 0) a = 0.5 * b; /* unstable from the first speed: search below it */
      for (int iter = 0; iter < 80 && b - a > 1e-7 * b && !st; ++iter) {
        const double mid = 0.5 * (a + b);
        size_t cc = 0;
        double gm[2];
        size_t am[2];
        if ((st = at_speed(&S, mid, &cc, fn))) break;
        largest(&S, cc, gm, am);
        if (gm[kind] > 0.0) b = mid, im_b = S.items[am[kind]].im;
        else a = mid;
      }
      if (st) break;
      *found = b;
      if (kind) rep.flutter_mode = branch, rep.flutter_freq_hz = im_b / (2 * FLAPFE_PI);
      else rep.divergence_mode = branch;
    }
    g0[0] = g1[0], g0[1] = g1[1];
  }
  if (!st && report) flapfe__output_put(report, &rep, sizeof rep);
done:
  flapfe__free(pick), flapfe__free(prev);
  flapfe__free(S.items), flapfe__free(S.sh);
  work_free(&S.e);
  return st;
}
