/*
 * The von Karman kernels' shared machinery (vonkarman_tab.h): the 1-D
 * Hermite and Lagrange tables at the Gauss points, the bicubic w's fields by
 * sum factorisation, the assumed-strain projection on 1, xi, eta, and the
 * element force of a set of resultants. Used by the elastic kernel
 * (bfs_vonkarman.c) and the viscous one (bfs_vonkarman_viscous.c).
 */
#include <string.h>

#include "vonkarman_tab.h"

/* The projection spaces: component c has NB[c] functions, each one of the
 * rule's orthogonal functions 1 (id 0), xi (1), eta (2). */
static const int NB[3] = {2, 2, 3};
static const int BID[3][3] = {{0, 2, -1}, {0, 1, -1}, {0, 1, 2}};

/* the nodes' ends (bfs_shape.c's order) */
static const int IX[4] = {0, 1, 1, 0};
static const int IY[4] = {0, 0, 1, 1};

void flapfe__vk_tables(double a, double b, const flapfe_gauss *rule, vk_tab *t) {
  const unsigned n = rule->n;
  t->n = n;
  for (unsigned g = 0; g < n; ++g) {
    const double s = 0.5 * (rule->x[g] + 1.0);
    double v[4], d1[4], d2[4];
    flapfe__hermite_1d(a, s, v, d1, d2);
    for (int m = 0; m < 4; ++m) t->X[0][m][g] = v[m], t->X[1][m][g] = d1[m], t->X[2][m][g] = d2[m];
    flapfe__hermite_1d(b, s, v, d1, d2);
    for (int m = 0; m < 4; ++m) t->Y[0][m][g] = v[m], t->Y[1][m][g] = d1[m], t->Y[2][m][g] = d2[m];
    t->lx[0][g] = t->ly[0][g] = 1.0 - s;
    t->lx[1][g] = t->ly[1][g] = s;
  }
  t->dlx[0] = -1.0 / a, t->dlx[1] = 1.0 / a;
  t->dly[0] = -1.0 / b, t->dly[1] = 1.0 / b;
  t->S[0] = t->S[1] = t->S[2] = 0.0;
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      const double W = rule->w[i] * rule->w[j];
      t->W[i][j] = W;
      t->ph[0][i][j] = 1.0, t->ph[1][i][j] = rule->x[i], t->ph[2][i][j] = rule->x[j];
      t->w1[i] = rule->w[i], t->x1[i] = rule->x[i];
      for (int k = 0; k < 3; ++k) t->S[k] += W * t->ph[k][i][j] * t->ph[k][i][j];
    }
}


/* out[i][j] = sum_mx sum_my Xt[mx][i] Q[mx][my] Yt[my][j] */
void flapfe__vk_field(unsigned n, double Xt[4][GM], double Q[4][4], double Yt[4][GM],
                      double out[GM][GM]) {
  double T[4][GM];
  for (int mx = 0; mx < 4; ++mx)
    for (unsigned j = 0; j < n; ++j) {
      double s = 0.0;
      for (int my = 0; my < 4; ++my) s += Q[mx][my] * Yt[my][j];
      T[mx][j] = s;
    }
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      double s = 0.0;
      for (int mx = 0; mx < 4; ++mx) s += Xt[mx][i] * T[mx][j];
      out[i][j] = s;
    }
}

/* The projection on component c's space: coefficients m[k] of the field F,
 * and its projection at the points (into P). */
void flapfe__vk_project(const vk_tab *t, int c, double F[GM][GM], double m[3], double P[GM][GM]) {
  /* the basis is 1, xi (x1[i]) and eta (x1[j]) on the product rule: all
   * three moments from one pass of row sums */
  const unsigned n = t->n;
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  for (unsigned i = 0; i < n; ++i) {
    double r = 0.0, rx = 0.0;
    for (unsigned j = 0; j < n; ++j) {
      const double wf = t->w1[j] * F[i][j];
      r += wf, rx += wf * t->x1[j];
    }
    const double wi = t->w1[i];
    s0 += wi * r, s1 += wi * t->x1[i] * r, s2 += wi * rx;
  }
  const double mom[3] = {s0 / t->S[0], s1 / t->S[1], s2 / t->S[2]};
  double mm[3] = {0.0, 0.0, 0.0}; /* by id */
  for (int k = 0; k < NB[c]; ++k) m[k] = mm[BID[c][k]] = mom[BID[c][k]];
  if (P)
    for (unsigned i = 0; i < n; ++i) {
      const double a = mm[0] + mm[1] * t->x1[i];
      for (unsigned j = 0; j < n; ++j) P[i][j] = a + mm[2] * t->x1[j];
    }
}

/* The element force of resultants at the rule's points: the in-plane rows
 * B_m^T Rn, the w rows G^T Nt through the slopes (wx, wy) and, coupled, the
 * curvature rows' -B_b^T Rm. The von Karman force takes Rn = A eta~,
 * Rm = B eta~ and Nt = P N; the viscous force (bfs_vonkarman_viscous.c) the
 * same of the strain rates. */
void flapfe__vk_force(const vk_tab *t, int coupled, double wx[GM][GM], double wy[GM][GM],
                      double Rn[3][GM][GM], double Rm[3][GM][GM], double Nt[3][GM][GM],
                      double jac, double f[24]) {
  const unsigned n = t->n;
  memset(f, 0, 24 * sizeof(double));
  /* in-plane: B_m^T Rn */
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      const double wt = t->W[i][j] * jac;
      for (int k = 0; k < 4; ++k) {
        const double nx = t->dlx[IX[k]] * t->ly[IY[k]][j], ny = t->lx[IX[k]][i] * t->dly[IY[k]];
        f[6 * k] += wt * (nx * Rn[0][i][j] + ny * Rn[2][i][j]);
        f[6 * k + 1] += wt * (ny * Rn[1][i][j] + nx * Rn[2][i][j]);
      }
    }
  /* w: G^T Nt through the slopes, and the curvatures' Rm */
  double F0[GM][GM], F1[GM][GM];
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      const double wt = t->W[i][j] * jac;
      F0[i][j] = wt * (wx[i][j] * Nt[0][i][j] + wy[i][j] * Nt[2][i][j]);
      F1[i][j] = wt * (wy[i][j] * Nt[1][i][j] + wx[i][j] * Nt[2][i][j]);
    }
  /* fQ[mx][my] = sum_ij X1 Y0 F0 + X0 Y1 F1, and with the coupling
   * - wt (X2 Y0 Rm_0 + X0 Y2 Rm_1 + 2 X1 Y1 Rm_2) (the curvature rows) */
  double fQ[4][4] = {{0}};
  for (int mx = 0; mx < 4; ++mx)
    for (unsigned j = 0; j < n; ++j) {
      double z0 = 0.0, z1 = 0.0, z2 = 0.0; /* against Y0, Y1, Y2 */
      for (unsigned i = 0; i < n; ++i) {
        z0 += t->X[1][mx][i] * F0[i][j];
        z1 += t->X[0][mx][i] * F1[i][j];
        if (coupled) {
          const double wt = t->W[i][j] * jac;
          z0 -= t->X[2][mx][i] * wt * Rm[0][i][j];
          z1 -= 2.0 * t->X[1][mx][i] * wt * Rm[2][i][j];
          z2 -= t->X[0][mx][i] * wt * Rm[1][i][j];
        }
      }
      for (int my = 0; my < 4; ++my)
        fQ[mx][my] += t->Y[0][my][j] * z0 + t->Y[1][my][j] * z1 + t->Y[2][my][j] * z2;
    }
  for (int fw = 0; fw < 16; ++fw) f[flapfe__bfs_wdof(fw)] = fQ[flapfe__vk_fmx(fw)][flapfe__vk_fmy(fw)];
}


void flapfe__vk_membrane_strains(const vk_tab *t, const double q[24], double el[3][GM][GM]) {
  double U[2][2], V[2][2];
  for (int k = 0; k < 4; ++k) U[IX[k]][IY[k]] = q[6 * k], V[IX[k]][IY[k]] = q[6 * k + 1];
  for (unsigned i = 0; i < t->n; ++i)
    for (unsigned j = 0; j < t->n; ++j) {
      double ux = 0.0, uy = 0.0, vx = 0.0, vy = 0.0;
      for (int e = 0; e < 2; ++e)
        for (int g = 0; g < 2; ++g) {
          const double cx = t->dlx[e] * t->ly[g][j], cy = t->lx[e][i] * t->dly[g];
          ux += cx * U[e][g], uy += cy * U[e][g];
          vx += cx * V[e][g], vy += cy * V[e][g];
        }
      el[0][i][j] = ux, el[1][i][j] = vy, el[2][i][j] = uy + vx;
    }
}
