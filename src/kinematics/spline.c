/*
 * Cubic splines on non-uniform knots (doc/theory.md, section 12). With
 * h_i = t_{i+1} - t_i, the second derivatives m_i solve
 *   h_{i-1} m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_i m_{i+1}
 *     = 6 [(y_{i+1} - y_i) / h_i - (y_i - y_{i-1}) / h_{i-1}],
 * closed by m_0 = m_{n-1} = 0 (natural), by zero end slopes (rest:
 * 2 h_0 m_0 + h_0 m_1 = 6 (y_1 - y_0) / h_0 and its mirror), or cyclically
 * with h_{n-1} = t_0 + period - t_{n-1} (periodic, solved by Sherman-Morrison
 * on a tridiagonal system). On [t_i, t_{i+1}], s = (t - t_i) / h_i, r = 1 - s:
 *   y = r y_i + s y_{i+1} + h^2/6 [(r^3 - r) m_i + (s^3 - s) m_{i+1}],
 * whose derivatives are analytic.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "spline.h"

void flapfe__spline_free(flapfe_spline *s) {
  flapfe__free(s->t), flapfe__free(s->y), flapfe__free(s->m);
  memset(s, 0, sizeof *s);
}

/* The tridiagonal (or cyclic) system for one series, solved in place into m. */
static int solve_series(const flapfe_spline *s, const double *y, double *m, double *w) {
  const size_t n = s->n;
  const int per = s->ends == FLAPFE_TABLE_PERIODIC;
  double *dl = w, *d = w + n, *du = w + 2 * n, *z = w + 3 * n;
#define H(i) (per ? ((i) + 1 < n ? s->t[(i) + 1] - s->t[(i)] : s->t[0] + s->period - s->t[n - 1]) \
                  : s->t[(i) + 1] - s->t[(i)])
  for (size_t i = 0; i < n; ++i) {
    if (!per && (i == 0 || i == n - 1)) {
      if (s->ends == FLAPFE_TABLE_NATURAL) {
        d[i] = 1.0, m[i] = 0.0;
        if (i == 0) du[0] = 0.0;
        else dl[n - 2] = 0.0;
      } else { /* rest: zero slope */
        const double h = i == 0 ? H(0) : H(n - 2);
        d[i] = 2.0 * h;
        if (i == 0) du[0] = h, m[0] = 6.0 * (y[1] - y[0]) / h;
        else dl[n - 2] = h, m[n - 1] = -6.0 * (y[n - 1] - y[n - 2]) / h;
      }
      continue;
    }
    const size_t ip = (i + 1) % n, im = (i + n - 1) % n;
    const double hm = H(im), hp = H(i);
    d[i] = 2.0 * (hm + hp);
    if (i > 0) dl[i - 1] = hm;
    if (i + 1 < n) du[i] = hp;
    m[i] = 6.0 * ((y[ip] - y[i]) / hp - (y[i] - y[im]) / hm);
  }
  if (!per)
    return LAPACKE_dgtsv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, dl, d, du, m, (lapack_int)n)
               ? -1 : 0;
  /* cyclic: corners A(0, n-1) = A(n-1, 0) = h_{n-1} =: c; A = T + u v^T with
   * u = (g, 0 .. 0, c), v = (1, 0 .. 0, c / g), T's corners corrected */
  const double c = H(n - 1), g = -d[0];
  double *d2 = w + 4 * n, *dl2 = w + 5 * n, *du2 = w + 6 * n;
  d[0] -= g, d[n - 1] -= c * c / g;
  memcpy(d2, d, n * sizeof *d), memcpy(dl2, dl, n * sizeof *dl), memcpy(du2, du, n * sizeof *du);
  if (LAPACKE_dgtsv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, dl, d, du, m, (lapack_int)n)) return -1;
  memset(z, 0, n * sizeof *z);
  z[0] = g, z[n - 1] = c;
  if (LAPACKE_dgtsv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, dl2, d2, du2, z, (lapack_int)n))
    return -1;
  const double vy = m[0] + c * m[n - 1] / g, vz = z[0] + c * z[n - 1] / g;
  const double f = vy / (1.0 + vz);
  for (size_t i = 0; i < n; ++i) m[i] -= f * z[i];
#undef H
  return 0;
}

int flapfe__spline_build(flapfe_spline *s, size_t n, const double *t, size_t ns, const double *y,
                        int ends, double period, const char *fn) {
  memset(s, 0, sizeof *s);
  const size_t need = ends == FLAPFE_TABLE_PERIODIC ? 3 : 2;
  if (n < need)
    return flapfe__fail(FLAPFE_EINVAL, "%s: %zu samples; the spline needs at least %zu", fn, n,
                       need);
  for (size_t i = 1; i < n; ++i) {
    if (!(t[i] > t[i - 1]))
      return flapfe__fail(FLAPFE_EINVAL, "%s: times must increase (t_%zu = %.17g after %.17g)", fn,
                         i, t[i], t[i - 1]);
    /* a step whose inverse overflows (a subnormal step) makes every rate of
     * the spline infinite: refused here, not at every later evaluation */
    if (!isfinite(1.0 / (t[i] - t[i - 1])))
      return flapfe__fail(FLAPFE_EINVAL, "%s: the time step t_%zu - t_%zu = %g s is too small "
                          "(its inverse overflows)", fn, i, i - 1, t[i] - t[i - 1]);
  }
  if (ends == FLAPFE_TABLE_PERIODIC && !(t[0] + period > t[n - 1]))
    return flapfe__fail(FLAPFE_EINVAL, "%s: the samples span more than the period %g", fn, period);
  s->n = n, s->ns = ns, s->ends = ends, s->period = period;
  s->t = flapfe__calloc(n, sizeof(double));
  s->y = flapfe__calloc(n, ns * sizeof(double));
  s->m = flapfe__calloc(n, ns * sizeof(double));
  double *w = flapfe__calloc(n, 7 * sizeof(double));
  if (!s->t || !s->y || !s->m || !w) {
    flapfe__free(w);
    flapfe__spline_free(s);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  memcpy(s->t, t, n * sizeof(double));
  memcpy(s->y, y, n * ns * sizeof(double));
  for (size_t k = 0; k < ns; ++k)
    if (solve_series(s, s->y + k * n, s->m + k * n, w)) {
      flapfe__free(w);
      flapfe__spline_free(s);
      return flapfe__fail(FLAPFE_ELAPACK, "%s: the spline system is singular", fn);
    }
  flapfe__free(w);
  for (size_t k = 0; k < n * ns; ++k)
    if (!isfinite(s->m[k])) { /* steps small against the samples' changes */
      flapfe__spline_free(s);
      return flapfe__fail(FLAPFE_EINVAL, "%s: the spline's second derivatives overflow (sample "
                          "%zu of series %zu): time steps too small for the changes between "
                          "samples", fn, k % n, k / n);
    }
  return FLAPFE_OK;
}

int flapfe__spline_eval(const flapfe_spline *s, double t, double *v, double *d, double *dd) {
  const size_t n = s->n;
  double u = t;
  size_t i, j;
  double h;
  if (s->ends == FLAPFE_TABLE_PERIODIC) {
    u = s->t[0] + fmod(t - s->t[0], s->period);
    if (u < s->t[0]) u += s->period;
  } else if (!(t >= s->t[0] && t <= s->t[n - 1])) {
    return -1;
  }
  if (u >= s->t[n - 1]) {
    i = n - 1;
  } else {
    size_t lo = 0, hi = n - 1; /* t[lo] <= u < t[hi] */
    while (hi - lo > 1) {
      const size_t mid = lo + (hi - lo) / 2;
      if (s->t[mid] <= u) lo = mid;
      else hi = mid;
    }
    i = lo;
  }
  if (i == n - 1 && s->ends != FLAPFE_TABLE_PERIODIC) i = n - 2; /* t = the last knot */
  if (i == n - 1) j = 0, h = s->t[0] + s->period - s->t[n - 1];
  else j = i + 1, h = s->t[j] - s->t[i];
  const double sp = (u - s->t[i]) / h, r = 1.0 - sp;
  for (size_t k = 0; k < s->ns; ++k) {
    const double *y = s->y + k * n, *m = s->m + k * n;
    if (v) v[k] = r * y[i] + sp * y[j] + h * h / 6.0 * ((r * r * r - r) * m[i] + (sp * sp * sp - sp) * m[j]);
    if (d) d[k] = (y[j] - y[i]) / h + h / 6.0 * ((1.0 - 3.0 * r * r) * m[i] + (3.0 * sp * sp - 1.0) * m[j]);
    if (dd) dd[k] = r * m[i] + sp * m[j];
  }
  return 0;
}
