/*
 * The non-linear iteration of a step, written once for the full-order step,
 * the reduced-order step and (next) the static solve: a loop of passes on an
 * iterate z, each pass saying whether z is converged or giving a correction
 * dz, z <- z + omega dz, with omega = 1 or Aitken's dynamic relaxation
 * (Irons & Tuck 1969; Kuettler & Wall 2008):
 *   omega_k = -omega_{k-1} (dz_{k-1} . (dz_k - dz_{k-1})) / |dz_k - dz_{k-1}|^2,
 * kept in (0, 4) (else the last omega stays). What a pass computes is the
 * method: a fixed point gives T(z) - z, a preconditioned residual iteration
 * P^-1 r(z), a Newton pass the solution of its tangent system.
 */
#include "../core/core.h"
#include "stepper.h"

int flapfe__iterate(const flapfe__iteration *o, double *z, double *dz, flapfe__pass_fn pass,
                    void *ctx, size_t *passes) {
  double omega = 1.0;
  int have_prev = 0;
  *passes = 0;
  for (size_t k = 0; k < o->max_pass; ++k) {
    int done = 0, stalled = 0;
    const int st = pass(ctx, k, z, dz, &done, &stalled);
    ++*passes;
    if (st) return st;
    if (done) return FLAPFE_OK;
    if (stalled) break;
    if (o->aitken) {
      if (have_prev) {
        double num = 0.0, den = 0.0;
        for (size_t i = 0; i < o->n; ++i) {
          const double d = dz[i] - o->prev[i];
          num += o->prev[i] * d, den += d * d;
        }
        if (den > 0.0) {
          omega = -omega * num / den;
          if (!(omega > 0.0 && omega < 4.0)) omega = 1.0; /* keep the plain pass */
        }
      }
      for (size_t i = 0; i < o->n; ++i) o->prev[i] = dz[i], z[i] += omega * dz[i];
      have_prev = 1;
    } else {
      for (size_t i = 0; i < o->n; ++i) z[i] += dz[i];
    }
  }
  return FLAPFE_ENOCONV;
}
