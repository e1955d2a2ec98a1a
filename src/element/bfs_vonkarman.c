/*
 * Von Karman plate strains on the BFS element (doc/theory.md, section
 * "Large deflections"): total Lagrangian in the floating frame,
 *   eps_x = u_x + w_x^2 / 2, eps_y = v_y + w_y^2 / 2, gamma = u_y + v_x + w_x w_y,
 * bending as in the linear element, the section's A, B, D.
 *
 * Locking. With bilinear u, v the linear membrane strains of an element lie
 * in E_x = span{1, y}, E_y = span{1, x}, E_xy = span{1, x, y}; the quadratic
 * parts of a bicubic w do not, so a bent element cannot stay unstretched
 * (u_x + w_x^2/2 = 0 has no solution) and the plate locks. The assumed
 * membrane strain replaces each quadratic part by its L2 projection on its
 * component's space, element by element:
 *   eps~_c = eps_lin,c + P_c eta_c,   eta = (w_x^2/2, w_y^2/2, w_x w_y).
 * The energy U = 1/2 int [eps~; kappa] . C [eps~; kappa] is still a function
 * of the DOFs, so the force and tangent below are its exact derivatives, and
 * P_c eta_c -> eta_c as the mesh is refined. The projections are taken with
 * the element's own Gauss rule, on which 1, xi and eta are orthogonal.
 *
 * What is computed: the part beyond the linear element K_e (the linear part
 * is the assembled K, applied by the model as a sparse product). With
 * s_lin = B q the linear generalised strains and s_nl = (eta~, 0):
 *   U_nl = int s_lin . C s_nl + 1/2 s_nl . C s_nl,
 *   f_nl = int B^T C s_nl + G~^T N,           N = A eps~ + B kappa (total),
 *   K_nl = int B^T C B2 + B2^T C B + B2^T C B2 + geometric(N),
 * B2 = [G~; 0] the derivative of s_nl, G the derivative of eta (on the w
 * DOFs). Three things make it cheap:
 *  - w and its derivatives at all the rule's points by sum factorisation
 *    (the bicubic w is a 4 x 4 table of 1-D Hermite products), and the
 *    w forces back the same way;
 *  - G~^T N = G^T (P N) (the projection is symmetric in the rule's inner
 *    product), so the force needs no projected operator, only P N;
 *  - the projected operators of the tangent, G~ and the linear membrane
 *    strains (which lie in the spaces already), are sums of 1, xi, eta times
 *    coefficient vectors, so their products integrate in closed form (the
 *    rule's Gram matrix of 1, xi, eta is diagonal).
 * The coupling B (a section off its mid-plane) and the pointwise strains
 * (assumed = 0) take the direct point-by-point products instead.
 */
#include <string.h>

#include "vonkarman_tab.h"

/* The projection spaces: component c has NB[c] functions, each one of the
 * rule's orthogonal functions 1 (id 0), xi (1), eta (2). */
static const int NB[3] = {2, 2, 3};
static const int BID[3][3] = {{0, 2, -1}, {0, 1, -1}, {0, 1, 2}};
/* component c's function of id i, or -1 */
static const int KOF[3][3] = {{0, -1, 1}, {0, 1, -1}, {0, 1, 2}};

static const int IX[4] = {0, 1, 1, 0};
static const int IY[4] = {0, 0, 1, 1};

/* The 8 in-plane DOFs of the element vector: 2 per node (u, v). */
static inline int uvdof(int r) { return 6 * (r / 2) + r % 2; }

/* The membrane operator rows at point (i, j) on the 8 in-plane DOFs. */
static void membrane_rows(const vk_tab *t, unsigned i, unsigned j, double bm[3][8]) {
  for (int k = 0; k < 4; ++k) {
    const double nx = t->dlx[IX[k]] * t->ly[IY[k]][j], ny = t->lx[IX[k]][i] * t->dly[IY[k]];
    bm[0][2 * k] = nx, bm[0][2 * k + 1] = 0.0;
    bm[1][2 * k] = 0.0, bm[1][2 * k + 1] = ny;
    bm[2][2 * k] = ny, bm[2][2 * k + 1] = nx;
  }
}

void flapfe__bfs_vonkarman_nl(double a, double b, const double A[9], const double B[9],
                              const double D[9], const flapfe_gauss *rule, int assumed,
                              const double q[24], double *energy, double f[24], double K[576]) {
  flapfe__bfs_vonkarman_nl_scaled(a, b, A, B, D, rule, assumed, q, 1.0, energy, f, K);
}

void flapfe__bfs_vonkarman_nl_scaled(double a, double b, const double A[9], const double B[9],
                                     const double D[9], const flapfe_gauss *rule, int assumed,
                                     const double q[24], double mscale, double *energy,
                                     double f[24], double K[576]) {
  flapfe__bfs_vonkarman_nlv(a, b, A, B, D, rule, assumed, q, NULL, 0.0, mscale, energy, f, K);
}

void flapfe__bfs_vonkarman_nlv(double a, double b, const double A[9], const double B[9],
                               const double D[9], const flapfe_gauss *rule, int assumed,
                               const double q[24], const double qd[24], double bd,
                               double mscale, double *energy, double f[24], double K[576]) {
  (void)D; /* bending is linear: all of it is in K_e */
  vk_tab t;
  flapfe__vk_tables(a, b, rule, &t);
  const unsigned n = t.n;
  const double jac = 0.25 * a * b;
  int coupled = 0;
  for (int k = 0; k < 9; ++k) coupled |= B[k] != 0.0;
  /* w's 4 x 4 table and the in-plane nodal values by ends */
  double Q[4][4];
  for (int fw = 0; fw < 16; ++fw) Q[flapfe__vk_fmx(fw)][flapfe__vk_fmy(fw)] = q[flapfe__bfs_wdof(fw)];
  /* fields at the points */
  double wx[GM][GM], wy[GM][GM], kx[GM][GM], ky[GM][GM], kxy[GM][GM];
  flapfe__vk_field(n, t.X[1], Q, t.Y[0], wx);
  flapfe__vk_field(n, t.X[0], Q, t.Y[1], wy);
  if (coupled) {
    flapfe__vk_field(n, t.X[2], Q, t.Y[0], kx);
    flapfe__vk_field(n, t.X[0], Q, t.Y[2], ky);
    flapfe__vk_field(n, t.X[1], Q, t.Y[1], kxy);
  }
  double el[3][GM][GM], eta[3][GM][GM], et[3][GM][GM];
  flapfe__vk_membrane_strains(&t, q, el);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      eta[0][i][j] = 0.5 * wx[i][j] * wx[i][j];
      eta[1][i][j] = 0.5 * wy[i][j] * wy[i][j];
      eta[2][i][j] = wx[i][j] * wy[i][j];
    }
  double me[3][3];
  for (int c = 0; c < 3; ++c) {
    if (assumed) flapfe__vk_project(&t, c, eta[c], me[c], et[c]);
    else memcpy(et[c], eta[c], sizeof et[c]);
  }
  /* resultants: N (total), Rn = A eta~ and Rm = B eta~ (of C s_nl) */
  double N[3][GM][GM], Nt[3][GM][GM], Rn[3][GM][GM], Rm[3][GM][GM];
  double U_nl = 0.0;
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      const double e3[3] = {et[0][i][j], et[1][i][j], et[2][i][j]};
      const double k3[3] = {coupled ? -kx[i][j] : 0.0, coupled ? -ky[i][j] : 0.0,
                            coupled ? -2.0 * kxy[i][j] : 0.0};
      double u = 0.0;
      for (int r = 0; r < 3; ++r) {
        double an = 0.0, bn = 0.0, nn = 0.0;
        for (int c = 0; c < 3; ++c) {
          an += A[r + 3 * c] * e3[c];
          bn += B[r + 3 * c] * e3[c];
          nn += A[r + 3 * c] * el[c][i][j] + B[r + 3 * c] * k3[c];
        }
        Rn[r][i][j] = an, Rm[r][i][j] = bn, N[r][i][j] = nn + an;
        u += (el[r][i][j] + 0.5 * e3[r]) * an + k3[r] * bn;
      }
      U_nl += t.W[i][j] * jac * u;
    }
  double mn[3][3];
  for (int c = 0; c < 3; ++c) {
    if (assumed) flapfe__vk_project(&t, c, N[c], mn[c], Nt[c]);
    else memcpy(Nt[c], N[c], sizeof Nt[c]);
  }
  if (energy) *energy = U_nl;
  if (f && qd && bd != 0.0) { /* the viscous force b (K_mat - K_e) qd with it */
    double Nf[3][GM][GM];
    memcpy(Nf, Nt, sizeof Nf); /* the tangent below takes the elastic resultants */
    flapfe__vk_viscous_add(&t, A, B, coupled, assumed, wx, wy, qd, bd, Rn, Rm, Nf);
    flapfe__vk_force(&t, coupled, wx, wy, Rn, Rm, Nf, jac, f);
  } else if (f) {
    flapfe__vk_force(&t, coupled, wx, wy, Rn, Rm, Nt, jac, f);
  }
  if (!K) return;
  /* tangent: K_ww (16 x 16 on the w functions, upper triangle e <= g),
   * K_uw (8 in-plane rows x 16 w columns) */
  double Kww[16][16], Kuw[8][16], Kgw[16][16]; /* material parts; the geometric */
  memset(Kww, 0, sizeof Kww), memset(Kuw, 0, sizeof Kuw), memset(Kgw, 0, sizeof Kgw);
  double mg[3][3][16], bmc[3][3][8];
  if (assumed) {
    memset(mg, 0, sizeof mg), memset(bmc, 0, sizeof bmc);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) {
        double nx[16], ny[16], bm[3][8];
        for (int fw = 0; fw < 16; ++fw) {
          nx[fw] = t.X[1][flapfe__vk_fmx(fw)][i] * t.Y[0][flapfe__vk_fmy(fw)][j];
          ny[fw] = t.X[0][flapfe__vk_fmx(fw)][i] * t.Y[1][flapfe__vk_fmy(fw)][j];
        }
        membrane_rows(&t, i, j, bm);
        for (int c = 0; c < 3; ++c)
          for (int k = 0; k < NB[c]; ++k) {
            const double w = t.W[i][j] * t.ph[BID[c][k]][i][j] / t.S[BID[c][k]];
            for (int fw = 0; fw < 16; ++fw) {
              const double G = c == 0   ? wx[i][j] * nx[fw]
                               : c == 1 ? wy[i][j] * ny[fw]
                                        : wy[i][j] * nx[fw] + wx[i][j] * ny[fw];
              mg[c][k][fw] += w * G;
            }
            for (int r = 0; r < 8; ++r) bmc[c][k][r] += w * bm[c][r];
          }
      }
    /* int G~^T A G~ and int B_m^T A G~ by the rule's orthogonality */
    for (int id = 0; id < 3; ++id) {
      const double s = jac * t.S[id];
      for (int d = 0; d < 3; ++d) {
        const int kd = KOF[d][id];
        if (kd < 0) continue;
        double h[16], hb[8];
        memset(h, 0, sizeof h), memset(hb, 0, sizeof hb);
        for (int c = 0; c < 3; ++c) {
          const int kc = KOF[c][id];
          if (kc < 0) continue;
          const double acd = s * A[c + 3 * d];
          for (int fw = 0; fw < 16; ++fw) h[fw] += acd * mg[c][kc][fw];
          for (int r = 0; r < 8; ++r) hb[r] += acd * bmc[c][kc][r];
        }
        for (int g = 0; g < 16; ++g) {
          const double m = mg[d][kd][g];
          for (int e = 0; e <= g; ++e) Kww[e][g] += h[e] * m;
          for (int r = 0; r < 8; ++r) Kuw[r][g] += hb[r] * m;
        }
      }
    }
  }
  /* point by point: the geometric part, the pointwise strains' material
   * part and the coupling's */
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      const double wt = t.W[i][j] * jac;
      double nx[16], ny[16];
      for (int fw = 0; fw < 16; ++fw) {
        nx[fw] = t.X[1][flapfe__vk_fmx(fw)][i] * t.Y[0][flapfe__vk_fmy(fw)][j];
        ny[fw] = t.X[0][flapfe__vk_fmx(fw)][i] * t.Y[1][flapfe__vk_fmy(fw)][j];
      }
      double tx[16], ty[16];
      for (int g = 0; g < 16; ++g) {
        tx[g] = wt * (Nt[0][i][j] * nx[g] + Nt[2][i][j] * ny[g]);
        ty[g] = wt * (Nt[2][i][j] * nx[g] + Nt[1][i][j] * ny[g]);
      }
      for (int g = 0; g < 16; ++g)
        for (int e = 0; e <= g; ++e) Kgw[e][g] += nx[e] * tx[g] + ny[e] * ty[g];
      if (assumed && !coupled) continue;
      /* G~ at the point: the projection's sum, or G itself */
      double Gt[3][16];
      for (int fw = 0; fw < 16; ++fw) {
        if (assumed) {
          for (int c = 0; c < 3; ++c) {
            double s = 0.0;
            for (int k = 0; k < NB[c]; ++k) s += t.ph[BID[c][k]][i][j] * mg[c][k][fw];
            Gt[c][fw] = s;
          }
        } else {
          Gt[0][fw] = wx[i][j] * nx[fw];
          Gt[1][fw] = wy[i][j] * ny[fw];
          Gt[2][fw] = wy[i][j] * nx[fw] + wx[i][j] * ny[fw];
        }
      }
      if (!assumed) {
        double bm[3][8], AG[3][16];
        membrane_rows(&t, i, j, bm);
        for (int r = 0; r < 3; ++r)
          for (int fw = 0; fw < 16; ++fw)
            AG[r][fw] = wt * (A[r] * Gt[0][fw] + A[r + 3] * Gt[1][fw] + A[r + 6] * Gt[2][fw]);
        for (int g = 0; g < 16; ++g) {
          for (int e = 0; e <= g; ++e)
            Kww[e][g] += Gt[0][e] * AG[0][g] + Gt[1][e] * AG[1][g] + Gt[2][e] * AG[2][g];
          for (int r = 0; r < 8; ++r)
            Kuw[r][g] += bm[0][r] * AG[0][g] + bm[1][r] * AG[1][g] + bm[2][r] * AG[2][g];
        }
      }
      if (coupled) { /* kappa^T B G~ + G~^T B kappa, kappa = -(w_xx, w_yy, 2 w_xy) */
        double kb[3][16], BG[3][16];
        for (int fw = 0; fw < 16; ++fw) {
          const int mx = flapfe__vk_fmx(fw), my = flapfe__vk_fmy(fw);
          kb[0][fw] = -t.X[2][mx][i] * t.Y[0][my][j];
          kb[1][fw] = -t.X[0][mx][i] * t.Y[2][my][j];
          kb[2][fw] = -2.0 * t.X[1][mx][i] * t.Y[1][my][j];
        }
        for (int r = 0; r < 3; ++r)
          for (int fw = 0; fw < 16; ++fw)
            BG[r][fw] = wt * (B[r] * Gt[0][fw] + B[r + 3] * Gt[1][fw] + B[r + 6] * Gt[2][fw]);
        for (int g = 0; g < 16; ++g)
          for (int e = 0; e <= g; ++e)
            for (int r = 0; r < 3; ++r) Kww[e][g] += kb[r][e] * BG[r][g] + BG[r][e] * kb[r][g];
      }
    }
  memset(K, 0, 576 * sizeof(double));
  for (int g = 0; g < 16; ++g) {
    const int dg = flapfe__bfs_wdof(g);
    for (int e = 0; e <= g; ++e) {
      const int de = flapfe__bfs_wdof(e);
      K[de + 24 * dg] = K[dg + 24 * de] = mscale * Kww[e][g] + Kgw[e][g];
    }
    for (int r = 0; r < 8; ++r) {
      const int dr = uvdof(r);
      K[dr + 24 * dg] = K[dg + 24 * dr] = mscale * Kuw[r][g];
    }
  }
}

void flapfe__bfs_vonkarman(double a, double b, const double A[9], const double B[9],
                           const double D[9], const flapfe_gauss *rule, int assumed,
                           const double q[24], double *energy, double f[24], double K[576]) {
  double Ke[576], Kn[576], fn[24], Un = 0.0;
  flapfe__bfs_stiffness(a, b, A, B, D, rule, Ke);
  flapfe__bfs_vonkarman_nl(a, b, A, B, D, rule, assumed, q, energy ? &Un : NULL, f ? fn : NULL,
                           K ? Kn : NULL);
  double Kq[24], qKq = 0.0;
  for (int i = 0; i < 24; ++i) {
    double s = 0.0;
    for (int j = 0; j < 24; ++j) s += Ke[i + 24 * j] * q[j];
    Kq[i] = s, qKq += q[i] * s;
  }
  if (energy) *energy = 0.5 * qKq + Un;
  if (f)
    for (int i = 0; i < 24; ++i) f[i] = Kq[i] + fn[i];
  if (K)
    for (int i = 0; i < 576; ++i) K[i] = Ke[i] + Kn[i];
}
