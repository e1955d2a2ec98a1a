/* Gauss-Legendre nodes and weights by Newton's method on P_n. */
#include <math.h>

#include "../core/core.h"
#include "element.h"

int flapfe__gauss_legendre(unsigned n, flapfe_gauss *rule) {
  if (n < 1 || n > FLAPFE_GAUSS_MAX || rule == 0) return -1;
  const double pi = FLAPFE_PI;
  rule->n = n;
  for (unsigned i = 0; i < n; ++i) {
    /* Tricomi's initial guess is within the basin of the i-th root. */
    double x = cos(pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (unsigned k = 2; k <= n; ++k) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      double dx = p1 / dp;
      x -= dx;
      if (fabs(dx) < 1e-16) break;
    }
    {
      /* Recompute the derivative at the converged root for the weight. */
      double p0 = 1.0, p1 = x;
      for (unsigned k = 2; k <= n; ++k) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
    }
    rule->x[n - 1 - i] = x;
    rule->w[n - 1 - i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return 0;
}
