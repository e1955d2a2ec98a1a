/*
 * Stiffness-proportional damping of the von Karman plate, consistent with
 * its strains (doc/theory.md, section 16, "Damping"): the viscous
 * resultants act on the rate of the model's own strains,
 *   N_v = b (A eps~' + B kappa'),  M_v = b (B eps~' + D kappa'),
 *   eps~' = d/dt eps~(q) = B~(q) q',  B~ = B_lin + (P G(q), 0),
 * so the force is b K_mat(q) q' with the material tangent
 * K_mat = int B~^T C B~ dA (the tangent less its geometric part), and its
 * power q'.f = b int [eps~'; kappa'] . C [eps~'; kappa'] dA >= 0. It
 * vanishes whenever the von Karman strain rate does: a bending plate's
 * inward in-plane relief, a rigid translation, a small rigid rotation (to
 * the strains' own order), which the linear b K q' does not.
 *
 * Returned per unit b and, as the elastic kernel, only the part beyond the
 * linear element (the model adds b K q'): with s_lin' = B_lin q' and
 * s' = (P G(q) q', 0),
 *   f_v,nl = int B_lin^T C s' + G(q)^T P N_v' dA,
 *   N_v' = A (eps_lin' + P G(q) q') + B kappa',
 * where G(q) q' = (w_x w'_x, w_y w'_y, w_x w'_y + w_y w'_x) is the strain
 * quadratic's polarisation: the elastic force's structure with the strains
 * of q replaced by their rates (flapfe__vk_force). The force is linear in the
 * resultants at fixed slopes, so the elastic kernel adds b times these
 * resultants to its own and assembles one force (flapfe__vk_viscous_add).
 */
#include <string.h>

#include "vonkarman_tab.h"

void flapfe__vk_viscous_add(vk_tab *t, const double A[9], const double B[9], int coupled,
                            int assumed, double wx[GM][GM], double wy[GM][GM],
                            const double qd[24], double bd, double Rn[3][GM][GM],
                            double Rm[3][GM][GM], double Nt[3][GM][GM]) {
  const unsigned n = t->n;
  double Qd[4][4];
  for (int fw = 0; fw < 16; ++fw)
    Qd[flapfe__vk_fmx(fw)][flapfe__vk_fmy(fw)] = qd[flapfe__bfs_wdof(fw)];
  /* the rates' slopes and curvatures */
  double wxd[GM][GM], wyd[GM][GM], kx[GM][GM], ky[GM][GM], kxy[GM][GM];
  flapfe__vk_field(n, t->X[1], Qd, t->Y[0], wxd);
  flapfe__vk_field(n, t->X[0], Qd, t->Y[1], wyd);
  if (coupled) {
    flapfe__vk_field(n, t->X[2], Qd, t->Y[0], kx);
    flapfe__vk_field(n, t->X[0], Qd, t->Y[2], ky);
    flapfe__vk_field(n, t->X[1], Qd, t->Y[1], kxy);
  }
  double el[3][GM][GM], eta[3][GM][GM], et[3][GM][GM];
  flapfe__vk_membrane_strains(t, qd, el);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      eta[0][i][j] = wx[i][j] * wxd[i][j];
      eta[1][i][j] = wy[i][j] * wyd[i][j];
      eta[2][i][j] = wx[i][j] * wyd[i][j] + wy[i][j] * wxd[i][j];
    }
  double m[3];
  for (int c = 0; c < 3; ++c) {
    if (assumed) flapfe__vk_project(t, c, eta[c], m, et[c]);
    else memcpy(et[c], eta[c], sizeof et[c]);
  }
  /* b A s', b B s', and N_v' (total, projected) */
  double Nv[3][GM][GM], Pv[GM][GM];
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      const double e3[3] = {et[0][i][j], et[1][i][j], et[2][i][j]};
      const double k3[3] = {coupled ? -kx[i][j] : 0.0, coupled ? -ky[i][j] : 0.0,
                            coupled ? -2.0 * kxy[i][j] : 0.0};
      for (int r = 0; r < 3; ++r) {
        double an = 0.0, bn = 0.0, nn = 0.0;
        for (int c = 0; c < 3; ++c) {
          an += A[r + 3 * c] * e3[c];
          bn += B[r + 3 * c] * e3[c];
          nn += A[r + 3 * c] * el[c][i][j] + B[r + 3 * c] * k3[c];
        }
        Rn[r][i][j] += bd * an, Rm[r][i][j] += bd * bn, Nv[r][i][j] = nn + an;
      }
    }
  for (int c = 0; c < 3; ++c) {
    if (assumed) {
      flapfe__vk_project(t, c, Nv[c], m, Pv);
      for (unsigned i = 0; i < n; ++i)
        for (unsigned j = 0; j < n; ++j) Nt[c][i][j] += bd * Pv[i][j];
    } else {
      for (unsigned i = 0; i < n; ++i)
        for (unsigned j = 0; j < n; ++j) Nt[c][i][j] += bd * Nv[c][i][j];
    }
  }
}

void flapfe__bfs_vonkarman_viscous_nl(double a, double b, const double A[9], const double B[9],
                                      const flapfe_gauss *rule, int assumed, const double q[24],
                                      const double qd[24], double f[24]) {
  vk_tab t;
  flapfe__vk_tables(a, b, rule, &t);
  const unsigned n = t.n;
  int coupled = 0;
  for (int k = 0; k < 9; ++k) coupled |= B[k] != 0.0;
  double Q[4][4];
  for (int fw = 0; fw < 16; ++fw) Q[flapfe__vk_fmx(fw)][flapfe__vk_fmy(fw)] = q[flapfe__bfs_wdof(fw)];
  double wx[GM][GM], wy[GM][GM];
  flapfe__vk_field(n, t.X[1], Q, t.Y[0], wx);
  flapfe__vk_field(n, t.X[0], Q, t.Y[1], wy);
  double Rn[3][GM][GM], Rm[3][GM][GM], Nt[3][GM][GM];
  memset(Rn, 0, sizeof Rn), memset(Rm, 0, sizeof Rm), memset(Nt, 0, sizeof Nt);
  flapfe__vk_viscous_add(&t, A, B, coupled, assumed, wx, wy, qd, 1.0, Rn, Rm, Nt);
  flapfe__vk_force(&t, coupled, wx, wy, Rn, Rm, Nt, 0.25 * a * b, f);
}
