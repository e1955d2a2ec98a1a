/*
 * Unsteady circulation: Wagner's indicial lift in R. T. Jones'
 * two-exponential approximation (doc/theory.md, section 10.4),
 *   phi(s) = 1 - A1 exp(-b1 s) - A2 exp(-b2 s),
 *   A1 = 0.165, b1 = 0.0455, A2 = 0.335, b2 = 0.3,
 * s the distance travelled in semichords (s = integral |U| dt / b). A
 * channel filters a quasi-steady input u (a circulatory force) into
 *   (1 - A1 - A2) u + z1 + z2,  dz_i/ds = b_i (A_i u - z_i),
 * whose response to a step of u is u phi(s). Over a step the input is taken
 * linear in s (first-order hold) and the states integrated exactly, so the
 * step response is exact at any step and the harmonic response is second
 * order in the step. A vanishing speed stops s and holds the states (no
 * division by the speed anywhere). A generalized-alpha step evaluates its
 * loads at t* = t_n + (1 - af) dt as the mix (1 - af) F_{n+1} + af F_n; the
 * channel reads its input at t_{n+1} out of that mix, advances its states
 * over the whole step and returns the same mix of its outputs.
 */
#include <math.h>
#include <string.h>

#include "../core/core.h"
#include "aero_impl.h"

/* R. T. Jones' coefficients: the one copy (aero_impl.h; the stability
 * module's lag states use them too) */
const double flapfe__jones_a[2] = {0.165, 0.335}, flapfe__jones_b[2] = {0.0455, 0.3};
#define JONES_A flapfe__jones_a
#define JONES_B flapfe__jones_b

int flapfe__lag_alloc(flapfe_lag *l, size_t m) {
  memset(l, 0, sizeof *l);
  l->m = m;
  if (!(l->z = flapfe__calloc(4 * m, sizeof(double))) ||
      !(l->u = flapfe__calloc(4 * m, sizeof(double)))) {
    flapfe__lag_free(l);
    return -1;
  }
  l->zt = l->z + 2 * m, l->ut = l->u + m, l->sp = l->u + 2 * m, l->spt = l->u + 3 * m;
  return 0;
}

void flapfe__lag_free(flapfe_lag *l) {
  flapfe__free(l->z), flapfe__free(l->u);
  memset(l, 0, sizeof *l);
}

/* The states after the reduced-time step ds from z0 for the input going
 * linearly from u0 to u1: z1_i = e z0_i + A_i (u1 (1 - g) + u0 (g - e)),
 * e = exp(-x), g = (1 - e) / x, x = b_i ds. */
static void lag_advance(const double z0[2], double u0, double u1, double ds, double z1[2]) {
  for (int i = 0; i < 2; ++i) {
    const double x = JONES_B[i] * ds;
    const double e = exp(-x), g = x > 1e-8 ? -expm1(-x) / x : 1.0 - 0.5 * x;
    z1[i] = e * z0[i] + JONES_A[i] * (u1 * (1.0 - g) + u0 * (g - e));
  }
}

double flapfe__lag_value(const flapfe_lag *l, size_t k, double t, double u, double speed,
                        double b, int mode, double af, double out[5]) {
  const double A = JONES_A[0] + JONES_A[1];
  double z[2], u1 = u, sp1 = speed, t1 = t;
  if (mode == FLAPFE_LOAD_SETTLED) {
    z[0] = JONES_A[0] * u, z[1] = JONES_A[1] * u;
  } else if (!(t > l->t)) { /* at the committed time: the states as they are */
    z[0] = l->z[2 * k], z[1] = l->z[2 * k + 1];
  } else {
    /* the balance at t* = t_n + (1 - af) dt sees (1 - af) y_{n+1} + af y_n:
     * the step's end from the mix, u_{n+1} = (u* - af u_n) / (1 - af) */
    const double w = 1.0 / (1.0 - af), u0 = l->u[k], sp0 = l->sp[k];
    t1 = l->t + w * (t - l->t), u1 = w * (u - af * u0), sp1 = w * (speed - af * sp0);
    const double ds = (t1 - l->t) * 0.5 * (fabs(sp0) + fabs(sp1)) / b;
    lag_advance(l->z + 2 * k, u0, u1, ds, z);
    if (out) out[0] = z[0], out[1] = z[1], out[2] = u1, out[3] = sp1, out[4] = t1;
    const double y0 = (1.0 - A) * u0 + l->z[2 * k] + l->z[2 * k + 1];
    return (1.0 - af) * ((1.0 - A) * u1 + z[0] + z[1]) + af * y0;
  }
  if (out) out[0] = z[0], out[1] = z[1], out[2] = u1, out[3] = sp1, out[4] = t1;
  return (1.0 - A) * u1 + z[0] + z[1];
}

double flapfe__lag_channel(flapfe_lag *l, size_t k, double t, double u, double speed, double b,
                          int mode, double af) {
  double o[5];
  const double y = flapfe__lag_value(l, k, t, u, speed, b, mode, af, o);
  l->zt[2 * k] = o[0], l->zt[2 * k + 1] = o[1], l->ut[k] = o[2], l->spt[k] = o[3];
  l->tt = o[4];
  return y;
}

void flapfe__lag_commit(flapfe_lag *l) {
  memcpy(l->z, l->zt, 2 * l->m * sizeof(double));
  memcpy(l->u, l->ut, l->m * sizeof(double));
  memcpy(l->sp, l->spt, l->m * sizeof(double));
  l->t = l->tt;
}

double flapfe__jones_phi(double s) {
  return 1.0 - JONES_A[0] * exp(-JONES_B[0] * s) - JONES_A[1] * exp(-JONES_B[1] * s);
}
