/* Geometric stiffness of a membrane prestress acting on the BFS w field:
 * the dynamic stiffening of a rotating plate (doc/theory.md, section 4, the
 * paper's foreshortening terms after exchanging the order of integration). */
#include <string.h>

#include "element.h"

void flapfe__bfs_geometric(double a, double b, const flapfe_gauss *rule,
                          const double *nres, double kg[256]) {
  memset(kg, 0, 256 * sizeof(double));
  const double jac = 0.25 * a * b;
  const unsigned n = rule->n;
  for (unsigned gi = 0; gi < n; ++gi)
    for (unsigned gj = 0; gj < n; ++gj) {
      const double *N = nres + 3 * (gi + n * gj);
      if (N[0] == 0.0 && N[1] == 0.0 && N[2] == 0.0) continue;
      flapfe_bfs_point p;
      flapfe__bfs_eval(a, b, 0.5 * (rule->x[gi] + 1.0), 0.5 * (rule->x[gj] + 1.0), &p);
      const double wt = rule->w[gi] * rule->w[gj] * jac;
      for (int g = 0; g < 16; ++g) {
        const double tx = wt * (N[0] * p.nw_x[g] + N[2] * p.nw_y[g]);
        const double ty = wt * (N[2] * p.nw_x[g] + N[1] * p.nw_y[g]);
        for (int e = 0; e < 16; ++e) kg[e + 16 * g] += p.nw_x[e] * tx + p.nw_y[e] * ty;
      }
    }
  /* Exact symmetry: average out round-off between the two triangles. */
  for (int g = 0; g < 16; ++g)
    for (int e = g + 1; e < 16; ++e) {
      const double s = 0.5 * (kg[e + 16 * g] + kg[g + 16 * e]);
      kg[e + 16 * g] = kg[g + 16 * e] = s;
    }
}

void flapfe__bfs_membrane_strain(double a, double b, double s, double t,
                                const double uv[8], double eps[3]) {
  flapfe_bfs_point p;
  flapfe__bfs_eval(a, b, s, t, &p);
  eps[0] = eps[1] = eps[2] = 0.0;
  for (int k = 0; k < 4; ++k) {
    eps[0] += p.nu_x[k] * uv[2 * k];
    eps[1] += p.nu_y[k] * uv[2 * k + 1];
    eps[2] += p.nu_y[k] * uv[2 * k] + p.nu_x[k] * uv[2 * k + 1];
  }
}
