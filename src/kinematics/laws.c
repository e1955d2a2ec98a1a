/*
 * Built-in motion laws, each a callback of the public types with
 * library-owned data: constant rate, spin-up, harmonic, Fourier series and
 * periodic cubic-spline table.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "kinematics.h"

static const double TWO_PI = 6.28318530717958647692;

static int unit_axis(const char *fn, const double a[3], double n[3]) {
  if (!a) return flapfe__fail(FLAPFE_EINVAL, "%s: argument 'axis' is NULL", fn);
  if (!flapfe__all_finite(a, 3))
    return flapfe__fail(FLAPFE_EINVAL, "%s: axis is not finite", fn);
  /* scaled, so that a tiny but valid axis does not underflow to zero */
  const double m = fmax(fabs(a[0]), fmax(fabs(a[1]), fabs(a[2])));
  if (!(m > 0.0)) return flapfe__fail(FLAPFE_EINVAL, "%s: axis is the zero vector", fn);
  const double b[3] = {a[0] / m, a[1] / m, a[2] / m};
  const double l = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  for (int i = 0; i < 3; ++i) n[i] = b[i] / l;
  return FLAPFE_OK;
}

/* ---- rotation about a fixed body axis: constant rate and spin-up -------- */

typedef struct axis_law {
  double n[3];
  double rate;          /* constant rate, or omega_s for spin-up */
  double t_s;           /* 0 for constant rate */
} axis_law;

/* Angle, rate and acceleration of the spin-up law (paper Eq. 36 corrected). */
static void spin_up(const axis_law *p, double t, double *phi, double *w, double *wd) {
  const double ws = p->rate, ts = p->t_s;
  if (t <= 0.0) {
    *phi = *w = *wd = 0.0;
  } else if (t <= ts) {
    const double a = TWO_PI * t / ts;
    *w = ws * (t / ts - sin(a) / TWO_PI);
    *wd = ws / ts * (1.0 - cos(a));
    *phi = ws * (t * t / (2.0 * ts) + ts / (TWO_PI * TWO_PI) * (cos(a) - 1.0));
  } else {
    *w = ws, *wd = 0.0;
    *phi = ws * (ts / 2.0 + (t - ts));
  }
}

static int axis_fn(double t, flapfe_rigid_state *s, void *user) {
  const axis_law *p = user;
  double phi, w, wd;
  if (p->t_s > 0.0)
    spin_up(p, t, &phi, &w, &wd);
  else
    phi = p->rate * t, w = p->rate, wd = 0.0;
  flapfe__rotation_axis_angle(p->n, phi, s->R);
  for (int i = 0; i < 3; ++i) {
    s->omega[i] = w * p->n[i];
    s->omega_dot[i] = wd * p->n[i];
    s->a0[i] = 0.0;
  }
  s->use_quat = 0;
  return 0;
}

static int make_axis(const char *fn, const double axis[3], double rate, double ts,
                     flapfe_kinematics **out) {
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  axis_law p;
  int st = unit_axis(fn, axis, p.n);
  if (st) return st;
  if (!isfinite(rate)) return flapfe__fail(FLAPFE_EINVAL, "%s: rate %g is not finite", fn, rate);
  p.rate = rate, p.t_s = ts;
  axis_law *u = flapfe__calloc(1, sizeof *u);
  if (!u) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  *u = p;
  return flapfe__kinematics_make(NULL, axis_fn, u, free, out);
}

int flapfe_kinematics_create_constant_rate(const double axis[3], double rate,
                                           flapfe_kinematics **out) {
  return make_axis("flapfe_kinematics_create_constant_rate", axis, rate, 0.0, out);
}

int flapfe_kinematics_create_spin_up(const double axis[3], double omega_s, double t_s,
                                     flapfe_kinematics **out) {
  static const char fn[] = "flapfe_kinematics_create_spin_up";
  if (!(t_s > 0.0) || !isfinite(t_s)) {
    if (out) *out = NULL;
    return flapfe__fail(FLAPFE_EINVAL, "%s: t_s = %g must be finite and > 0", fn, t_s);
  }
  return make_axis(fn, axis, omega_s, t_s, out);
}

/* ---- harmonic and Fourier flap/pitch ------------------------------------ */

typedef struct fourier_law {
  double w;      /* 2 pi f */
  size_t n;
  double *c;     /* 4 n: theta_a, theta_b, beta_a, beta_b */
} fourier_law;

static void fourier_free(void *user) {
  fourier_law *p = user;
  if (p) flapfe__free(p->c);
  flapfe__free(p);
}

static void series(const fourier_law *p, const double *a, const double *b, double t,
                   double *y, double *yd, double *ydd) {
  *y = a[0], *yd = 0.0, *ydd = 0.0;
  for (size_t k = 1; k < p->n; ++k) {
    const double wk = p->w * (double)k, c = cos(wk * t), s = sin(wk * t);
    *y += a[k] * c + b[k] * s;
    *yd += wk * (-a[k] * s + b[k] * c);
    *ydd -= wk * wk * (a[k] * c + b[k] * s);
  }
}

static int fourier_fn(double t, flapfe_flap_pitch *o, void *user) {
  const fourier_law *p = user;
  const size_t n = p->n;
  series(p, p->c, p->c + n, t, &o->theta, &o->theta_dot, &o->theta_ddot);
  series(p, p->c + 2 * n, p->c + 3 * n, t, &o->beta, &o->beta_dot, &o->beta_ddot);
  return 0;
}

int flapfe_kinematics_create_fourier(double f, size_t n, const double *ta,
                                     const double *tb, const double *ba,
                                     const double *bb, flapfe_kinematics **out) {
  static const char fn[] = "flapfe_kinematics_create_fourier";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  if (!(f > 0.0) || !isfinite(f))
    return flapfe__fail(FLAPFE_EINVAL, "%s: frequency = %g must be finite and > 0", fn, f);
  if (n < 1) return flapfe__fail(FLAPFE_EINVAL, "%s: n = 0 coefficients", fn);
  if (!ta || !tb || !ba || !bb)
    return flapfe__fail(FLAPFE_EINVAL, "%s: a coefficient array is NULL", fn);
  fourier_law *p = flapfe__calloc(1, sizeof *p);
  if (p) p->c = flapfe__calloc(n, 4 * sizeof(double));
  if (!p || !p->c) {
    fourier_free(p);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  p->w = TWO_PI * f, p->n = n;
  memcpy(p->c, ta, n * sizeof(double));
  memcpy(p->c + n, tb, n * sizeof(double));
  memcpy(p->c + 2 * n, ba, n * sizeof(double));
  memcpy(p->c + 3 * n, bb, n * sizeof(double));
  p->c[n] = p->c[3 * n] = 0.0;
  if (!flapfe__all_finite(p->c, 4 * n)) {
    fourier_free(p);
    return flapfe__fail(FLAPFE_EINVAL, "%s: a coefficient is not finite", fn);
  }
  return flapfe__kinematics_make(fourier_fn, NULL, p, fourier_free, out);
}

void flapfe_harmonic_init(flapfe_harmonic *h, size_t size) {
  const flapfe_harmonic d = FLAPFE_HARMONIC_INIT;
  flapfe__options_init(h, size, &d, sizeof d);
}

int flapfe_kinematics_create_harmonic(const flapfe_harmonic *h, flapfe_kinematics **out) {
  static const char fn[] = "flapfe_kinematics_create_harmonic";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(h, "h");
  flapfe_harmonic hh = FLAPFE_HARMONIC_INIT;
  const int st = flapfe__options_take(&hh, sizeof hh, h, sizeof hh, fn, "h");
  if (st) return st;
  h = &hh;
  static const char *const names[7] = {"frequency",  "theta_amp",  "theta_phase", "theta_mean",
                                       "beta_amp",   "beta_phase", "beta_mean"};
  const double *par = &h->frequency;
  for (int k = 0; k < 7; ++k)
    if (!isfinite(par[k]))
      return flapfe__fail(FLAPFE_EINVAL, "%s: %s = %g is not finite", fn, names[k], par[k]);
  /* mean + amp sin(w t + phase) = mean + amp sin(phase) cos(w t) + amp cos(phase) sin(w t) */
  const double ta[2] = {h->theta_mean, h->theta_amp * sin(h->theta_phase)};
  const double tb[2] = {0.0, h->theta_amp * cos(h->theta_phase)};
  const double ba[2] = {h->beta_mean, h->beta_amp * sin(h->beta_phase)};
  const double bb[2] = {0.0, h->beta_amp * cos(h->beta_phase)};
  if (!(h->frequency > 0.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: frequency = %g must be > 0", fn, h->frequency);
  return flapfe_kinematics_create_fourier(h->frequency, 2, ta, tb, ba, bb, out);
}

/* ---- periodic cubic-spline table ---------------------------------------- */

typedef struct table_law {
  double T, h;
  size_t n;
  double *y, *m; /* 2 n each: theta then beta; m = second derivatives */
} table_law;

static void table_free(void *user) {
  table_law *p = user;
  if (p) flapfe__free(p->y), flapfe__free(p->m);
  flapfe__free(p);
}

/* Second derivatives of the periodic spline through y[0..n-1] (spacing h):
 * m_{i-1} + 4 m_i + m_{i+1} = 6 (y_{i+1} - 2 y_i + y_{i-1}) / h^2, cyclic.
 * Sherman-Morrison on top of LAPACK's tridiagonal solver. */
static int periodic_spline(size_t n, double h, const double *y, double *m, double *work) {
  double *dl = work, *d = work + n, *du = work + 2 * n, *z = work + 3 * n;
  const double gamma = -4.0;
  for (size_t i = 0; i < n; ++i) {
    const double yp = y[(i + 1) % n], ym = y[(i + n - 1) % n];
    m[i] = 6.0 * (yp - 2.0 * y[i] + ym) / (h * h);
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < n; ++i) dl[i] = du[i] = 1.0, d[i] = 4.0;
    d[0] = 4.0 - gamma;
    d[n - 1] = 4.0 - 1.0 / gamma;
    double *rhs = pass == 0 ? m : z;
    if (pass == 1) {
      memset(z, 0, n * sizeof *z);
      z[0] = gamma, z[n - 1] = 1.0;
    }
    if (LAPACKE_dgtsv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, dl, d, du, rhs,
                           (lapack_int)n) != 0)
      return -1;
  }
  const double vy = m[0] + m[n - 1] / gamma, vz = z[0] + z[n - 1] / gamma;
  const double f = vy / (1.0 + vz);
  for (size_t i = 0; i < n; ++i) m[i] -= f * z[i];
  return 0;
}

static void table_eval(const table_law *p, const double *y, const double *m, double t,
                       double *v, double *vd, double *vdd) {
  double u = fmod(t, p->T);
  if (u < 0) u += p->T;
  size_t i = (size_t)(u / p->h);
  if (i >= p->n) i = p->n - 1;
  const size_t j = (i + 1) % p->n;
  const double h = p->h, s = u / h - (double)i, r = 1.0 - s;
  *v = r * y[i] + s * y[j] + h * h / 6.0 * ((r * r * r - r) * m[i] + (s * s * s - s) * m[j]);
  *vd = (y[j] - y[i]) / h + h / 6.0 * ((1.0 - 3.0 * r * r) * m[i] + (3.0 * s * s - 1.0) * m[j]);
  *vdd = r * m[i] + s * m[j];
}

static int table_fn(double t, flapfe_flap_pitch *o, void *user) {
  const table_law *p = user;
  table_eval(p, p->y, p->m, t, &o->theta, &o->theta_dot, &o->theta_ddot);
  table_eval(p, p->y + p->n, p->m + p->n, t, &o->beta, &o->beta_dot, &o->beta_ddot);
  return 0;
}

int flapfe_kinematics_create_table(double period, size_t n, const double *theta,
                                   const double *beta, flapfe_kinematics **out) {
  static const char fn[] = "flapfe_kinematics_create_table";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(theta, "theta");
  FLAPFE_CHECK_NULL(beta, "beta");
  if (!(period > 0.0) || !isfinite(period))
    return flapfe__fail(FLAPFE_EINVAL, "%s: period = %g must be finite and > 0", fn, period);
  if (n < 4) return flapfe__fail(FLAPFE_EINVAL, "%s: n = %zu samples, need at least 4", fn, n);
  if (!flapfe__all_finite(theta, n) || !flapfe__all_finite(beta, n))
    return flapfe__fail(FLAPFE_EINVAL, "%s: a sample is not finite", fn);
  table_law *p = flapfe__calloc(1, sizeof *p);
  double *work = flapfe__calloc(n, 4 * sizeof(double));
  if (p) p->y = flapfe__calloc(n, 2 * sizeof(double)), p->m = flapfe__calloc(n, 2 * sizeof(double));
  if (!p || !work || !p->y || !p->m) {
    flapfe__free(work);
    table_free(p);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  p->T = period, p->n = n, p->h = period / (double)n;
  memcpy(p->y, theta, n * sizeof(double));
  memcpy(p->y + n, beta, n * sizeof(double));
  const int bad = periodic_spline(n, p->h, p->y, p->m, work) ||
                  periodic_spline(n, p->h, p->y + n, p->m + n, work);
  flapfe__free(work);
  if (bad) {
    table_free(p);
    return flapfe__fail(FLAPFE_ELAPACK, "%s: spline system is singular", fn);
  }
  return flapfe__kinematics_make(table_fn, NULL, p, table_free, out);
}
