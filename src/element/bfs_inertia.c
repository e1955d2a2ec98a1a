/* Element blocks of the rotating-frame inertia terms (doc/theory.md, section 4):
 * the component mass blocks behind G, K_omegadot, K_omegaomega, and the load
 * integrals behind the centrifugal, Euler and base-acceleration loads. */
#include <string.h>

#include "element.h"

void flapfe__bfs_inertia_blocks(double a, double b, double x0, double y0, double rho_h,
                               const flapfe_gauss *rule, flapfe_bfs_inertia *o) {
  memset(o, 0, sizeof *o);
  const double jac = 0.25 * a * b;
  for (unsigned gi = 0; gi < rule->n; ++gi)
    for (unsigned gj = 0; gj < rule->n; ++gj) {
      const double s = 0.5 * (rule->x[gi] + 1.0), t = 0.5 * (rule->x[gj] + 1.0);
      flapfe_bfs_point p;
      flapfe__bfs_eval(a, b, s, t, &p);
      const double wt = rule->w[gi] * rule->w[gj] * jac * rho_h;
      const double f[3] = {1.0, x0 + s * a, y0 + t * b};
      for (int k = 0; k < 4; ++k) {
        for (int l = 0; l < 4; ++l) o->muu[k + 4 * l] += wt * (p.nu[k] * p.nu[l]); /* symmetric bit for bit */
        for (int g = 0; g < 16; ++g) o->muw[k + 4 * g] += wt * p.nu[k] * p.nw[g];
        for (int c = 0; c < 3; ++c) o->fu[c][k] += wt * p.nu[k] * f[c];
      }
      for (int e = 0; e < 16; ++e) {
        for (int g = 0; g < 16; ++g) o->mww[e + 16 * g] += wt * (p.nw[e] * p.nw[g]);
        for (int c = 0; c < 3; ++c) o->fw[c][e] += wt * p.nw[e] * f[c];
      }
    }
}
