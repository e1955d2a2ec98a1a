/*
 * BFS element stiffness and mass (paper Eqs. 27, 29 without the aerodynamic
 * term), integrated with a tensor Gauss-Legendre rule.
 */
#include <string.h>

#include "element.h"

void flapfe__bfs_strain_operator(const flapfe_bfs_point *p, double Bm[6][24]) {
  memset(Bm, 0, sizeof(double) * 6 * 24);
  for (int k = 0; k < 4; ++k) {
    Bm[0][6 * k + 0] = p->nu_x[k];
    Bm[1][6 * k + 1] = p->nu_y[k];
    Bm[2][6 * k + 0] = p->nu_y[k];
    Bm[2][6 * k + 1] = p->nu_x[k];
  }
  for (int f = 0; f < 16; ++f) {
    const int d = flapfe__bfs_wdof(f);
    Bm[3][d] = -p->nw_xx[f];
    Bm[4][d] = -p->nw_yy[f];
    Bm[5][d] = -2.0 * p->nw_xy[f];
  }
}

void flapfe__bfs_abd(const double A[9], const double B[9], const double D[9], double C[6][6]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      C[i][j] = A[i + 3 * j];
      C[i][j + 3] = B[i + 3 * j];
      C[i + 3][j] = B[i + 3 * j];
      C[i + 3][j + 3] = D[i + 3 * j];
    }
}

void flapfe__bfs_stiffness(double a, double b, const double A[9],
                          const double B[9], const double D[9],
                          const flapfe_gauss *rule, double K[576]) {
  double C[6][6];
  flapfe__bfs_abd(A, B, D, C);
  memset(K, 0, sizeof(double) * 576);
  const double jac = 0.25 * a * b; /* dA = (a/2)(b/2) dxi deta */
  for (unsigned gi = 0; gi < rule->n; ++gi)
    for (unsigned gj = 0; gj < rule->n; ++gj) {
      flapfe_bfs_point p;
      flapfe__bfs_eval(a, b, 0.5 * (rule->x[gi] + 1.0), 0.5 * (rule->x[gj] + 1.0),
                      &p);
      double Bm[6][24], CB[6][24];
      flapfe__bfs_strain_operator(&p, Bm);
      const double wt = rule->w[gi] * rule->w[gj] * jac;
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 24; ++c) {
          double s = 0.0;
          for (int q = 0; q < 6; ++q) s += C[r][q] * Bm[q][c];
          CB[r][c] = wt * s;
        }
      for (int j = 0; j < 24; ++j)
        for (int i = 0; i < 24; ++i) {
          double s = 0.0;
          for (int r = 0; r < 6; ++r) s += Bm[r][i] * CB[r][j];
          K[i + 24 * j] += s;
        }
    }
  /* Exact symmetry: average out round-off between the two triangles. */
  for (int j = 0; j < 24; ++j)
    for (int i = j + 1; i < 24; ++i) {
      const double s = 0.5 * (K[i + 24 * j] + K[j + 24 * i]);
      K[i + 24 * j] = K[j + 24 * i] = s;
    }
}

void flapfe__bfs_mass(double a, double b, double rho_h, const flapfe_gauss *rule,
                     double M[576]) {
  memset(M, 0, sizeof(double) * 576);
  const double jac = 0.25 * a * b;
  for (unsigned gi = 0; gi < rule->n; ++gi)
    for (unsigned gj = 0; gj < rule->n; ++gj) {
      flapfe_bfs_point p;
      flapfe__bfs_eval(a, b, 0.5 * (rule->x[gi] + 1.0), 0.5 * (rule->x[gj] + 1.0),
                      &p);
      const double wt = rule->w[gi] * rule->w[gj] * jac * rho_h;
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l < 4; ++l) {
          const double m = wt * p.nu[k] * p.nu[l];
          M[(6 * k + 0) + 24 * (6 * l + 0)] += m;
          M[(6 * k + 1) + 24 * (6 * l + 1)] += m;
        }
      for (int f = 0; f < 16; ++f)
        for (int g = 0; g < 16; ++g)
          M[flapfe__bfs_wdof(f) + 24 * flapfe__bfs_wdof(g)] +=
              wt * p.nw[f] * p.nw[g];
    }
}
