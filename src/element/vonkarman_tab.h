/*
 * Element layer, private to the von Karman kernels (bfs_vonkarman.c, the
 * elastic force and tangent; bfs_vonkarman_viscous.c, the strain-rate
 * damping): the 1-D Hermite and Lagrange tables at the Gauss points, the
 * sum-factorised fields, the assumed-strain projection and the force of a
 * set of resultants.
 */
#ifndef FLAPFE_VONKARMAN_TAB_H
#define FLAPFE_VONKARMAN_TAB_H

#include "element.h"

enum { GM = FLAPFE_GAUSS_MAX };

/* 1-D tables at the rule's points and the projection basis. */
typedef struct vk_tab {
  unsigned n;
  double X[3][4][GM], Y[3][4][GM]; /* [derivative][1-D function][point] */
  double lx[2][GM], ly[2][GM], dlx[2], dly[2];
  double W[GM][GM];
  double ph[3][GM][GM]; /* the basis functions 1, xi, eta at the points */
  double S[3];          /* their squared norms in the rule */
  double w1[GM], x1[GM]; /* the 1-D rule: W[i][j] = w1[i] w1[j], xi = x1[i], eta = x1[j] */
} vk_tab;

/* The element's tables for sides a, b and the rule. */
void flapfe__vk_tables(double a, double b, const flapfe_gauss *rule, vk_tab *t);
/* out[i][j] = sum_mx sum_my Xt[mx][i] Q[mx][my] Yt[my][j] (a field of the
 * bicubic w with 4 x 4 table Q, by sum factorisation). */
void flapfe__vk_field(unsigned n, double Xt[4][GM], double Q[4][4], double Yt[4][GM],
                      double out[GM][GM]);
/* The L2 projection of F on strain component c's space: coefficients m and
 * (P non-NULL) its values at the points. */
void flapfe__vk_project(const vk_tab *t, int c, double F[GM][GM], double m[3], double P[GM][GM]);
/* The bilinear membrane strains (u_x, v_y, u_y + v_x) of the element vector
 * q (its u, v DOFs) at the points. */
void flapfe__vk_membrane_strains(const vk_tab *t, const double q[24], double el[3][GM][GM]);
/* The element force of resultants at the points (bfs_vonkarman_tab.c). */
void flapfe__vk_force(const vk_tab *t, int coupled, double wx[GM][GM], double wy[GM][GM],
                      double Rn[3][GM][GM], double Rm[3][GM][GM], double Nt[3][GM][GM],
                      double jac, double f[24]);

/* Adds bd times the viscous resultants of the velocity qd at the state with
 * slopes (wx, wy) to the force's resultants Rn, Rm, Nt
 * (bfs_vonkarman_viscous.c). */
void flapfe__vk_viscous_add(vk_tab *t, const double A[9], const double B[9], int coupled,
                            int assumed, double wx[GM][GM], double wy[GM][GM],
                            const double qd[24], double bd, double Rn[3][GM][GM],
                            double Rm[3][GM][GM], double Nt[3][GM][GM]);

/* The nodes' ends (bfs_shape.c's order) and the 1-D indices of w function
 * f = 4 k + j. */
static inline int flapfe__vk_fmx(int f) {
  static const int ix[4] = {0, 1, 1, 0};
  return 2 * ix[f / 4] + ((f % 4) & 1);
}
static inline int flapfe__vk_fmy(int f) {
  static const int iy[4] = {0, 0, 1, 1};
  return 2 * iy[f / 4] + ((f % 4) >> 1);
}

#endif /* FLAPFE_VONKARMAN_TAB_H */
