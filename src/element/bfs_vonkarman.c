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
 */
#include <string.h>

#include "element.h"

/* The projection spaces as Legendre functions of the rule's local
 * coordinates (xi along x, et along y): component c has nb[c] functions. */
static const int NB[3] = {2, 2, 3};
static double basis(int c, int k, double xi, double et) {
  if (k == 0) return 1.0;
  if (c == 0) return et;
  if (c == 1) return xi;
  return k == 1 ? xi : et;
}

typedef struct vk_point {
  flapfe_bfs_point p;
  double wx, wy;   /* slopes */
  double eta[3];   /* quadratic strain parts */
  double G[3][16]; /* d eta / d q on the w functions */
} vk_point;

static void vk_eval(double a, double b, const flapfe_gauss *rule, unsigned gi, unsigned gj,
                    const double q[24], vk_point *o) {
  flapfe__bfs_eval(a, b, 0.5 * (rule->x[gi] + 1.0), 0.5 * (rule->x[gj] + 1.0), &o->p);
  double wx = 0.0, wy = 0.0;
  for (int f = 0; f < 16; ++f) {
    const double qf = q[flapfe__bfs_wdof(f)];
    wx += o->p.nw_x[f] * qf;
    wy += o->p.nw_y[f] * qf;
  }
  o->wx = wx, o->wy = wy;
  o->eta[0] = 0.5 * wx * wx;
  o->eta[1] = 0.5 * wy * wy;
  o->eta[2] = wx * wy;
  for (int f = 0; f < 16; ++f) {
    o->G[0][f] = wx * o->p.nw_x[f];
    o->G[1][f] = wy * o->p.nw_y[f];
    o->G[2][f] = wy * o->p.nw_x[f] + wx * o->p.nw_y[f];
  }
}

void flapfe__bfs_vonkarman(double a, double b, const double A[9], const double B[9],
                           const double D[9], const flapfe_gauss *rule, int assumed,
                           const double q[24], double *energy, double f[24], double K[576]) {
  const unsigned n = rule->n;
  const double jac = 0.25 * a * b;
  double C[6][6];
  flapfe__bfs_abd(A, B, D, C);
  /* Pass 1 (assumed strain): projection coefficients of eta and of G,
   * c_k = sum_h W_h phi_k(h) x_h / sum_h W_h phi_k(h)^2. */
  double me[3][3] = {{0}}, mg[3][3][16], nrm[3][3] = {{0}};
  memset(mg, 0, sizeof mg);
  vk_point pt;
  if (assumed) {
    for (unsigned gj = 0; gj < n; ++gj)
      for (unsigned gi = 0; gi < n; ++gi) {
        vk_eval(a, b, rule, gi, gj, q, &pt);
        const double W = rule->w[gi] * rule->w[gj];
        for (int c = 0; c < 3; ++c)
          for (int k = 0; k < NB[c]; ++k) {
            const double ph = basis(c, k, rule->x[gi], rule->x[gj]);
            nrm[c][k] += W * ph * ph;
            me[c][k] += W * ph * pt.eta[c];
            for (int g = 0; g < 16; ++g) mg[c][k][g] += W * ph * pt.G[c][g];
          }
      }
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < NB[c]; ++k) {
        me[c][k] /= nrm[c][k];
        for (int g = 0; g < 16; ++g) mg[c][k][g] /= nrm[c][k];
      }
  }
  if (energy) *energy = 0.0;
  if (f) memset(f, 0, 24 * sizeof(double));
  if (K) memset(K, 0, 576 * sizeof(double));
  double mn[3][3] = {{0}}; /* projection coefficients of N (pass 3) */
  /* Pass 2: strains, resultants, force and material tangent. */
  for (unsigned gj = 0; gj < n; ++gj)
    for (unsigned gi = 0; gi < n; ++gi) {
      vk_eval(a, b, rule, gi, gj, q, &pt);
      const flapfe_bfs_point *p = &pt.p;
      const double W = rule->w[gi] * rule->w[gj], wt = W * jac;
      double eb[3], Gb[3][16];
      if (assumed) {
        for (int c = 0; c < 3; ++c) {
          eb[c] = 0.0;
          for (int g = 0; g < 16; ++g) Gb[c][g] = 0.0;
          for (int k = 0; k < NB[c]; ++k) {
            const double ph = basis(c, k, rule->x[gi], rule->x[gj]);
            eb[c] += ph * me[c][k];
            for (int g = 0; g < 16; ++g) Gb[c][g] += ph * mg[c][k][g];
          }
        }
      } else {
        memcpy(eb, pt.eta, sizeof eb);
        memcpy(Gb, pt.G, sizeof Gb);
      }
      /* B~: the linear strain operator plus the projected G on the w DOFs */
      double Bm[6][24];
      flapfe__bfs_strain_operator(p, Bm);
      for (int g = 0; g < 16; ++g) {
        const int d = flapfe__bfs_wdof(g);
        Bm[0][d] = Gb[0][g];
        Bm[1][d] = Gb[1][g];
        Bm[2][d] = Gb[2][g];
      }
      /* generalised strains: the linear part B_lin q (rows 0..2 of Bm minus
       * the G terms: G q = 2 eta, so subtract) plus eta~ */
      double s[6] = {0};
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 24; ++c) s[r] += Bm[r][c] * q[c];
      for (int c = 0; c < 3; ++c) {
        double gq = 0.0; /* G~ q = 2 eta~ (eta is quadratic in q) */
        for (int g = 0; g < 16; ++g) gq += Gb[c][g] * q[flapfe__bfs_wdof(g)];
        s[c] += eb[c] - gq;
      }
      double res[6]; /* (N; M) */
      for (int r = 0; r < 6; ++r) {
        res[r] = 0.0;
        for (int c = 0; c < 6; ++c) res[r] += C[r][c] * s[c];
      }
      if (energy)
        for (int r = 0; r < 6; ++r) *energy += 0.5 * wt * s[r] * res[r];
      if (f)
        for (int c = 0; c < 24; ++c) {
          double t = 0.0;
          for (int r = 0; r < 6; ++r) t += Bm[r][c] * res[r];
          f[c] += wt * t;
        }
      if (K) {
        double CB[6][24];
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 24; ++c) {
            double t = 0.0;
            for (int k = 0; k < 6; ++k) t += C[r][k] * Bm[k][c];
            CB[r][c] = wt * t;
          }
        for (int j = 0; j < 24; ++j)
          for (int i = 0; i <= j; ++i) {
            double t = 0.0;
            for (int r = 0; r < 6; ++r) t += Bm[r][i] * CB[r][j];
            K[i + 24 * j] += t;
          }
        if (assumed) {
          for (int c = 0; c < 3; ++c)
            for (int k = 0; k < NB[c]; ++k)
              mn[c][k] += W * basis(c, k, rule->x[gi], rule->x[gj]) * res[c];
        } else {
          double Nr[3] = {res[0], res[1], res[2]};
          for (int g = 0; g < 16; ++g) {
            const double tx = wt * (Nr[0] * p->nw_x[g] + Nr[2] * p->nw_y[g]);
            const double ty = wt * (Nr[2] * p->nw_x[g] + Nr[1] * p->nw_y[g]);
            const int dg = flapfe__bfs_wdof(g);
            for (int e = 0; e < 16; ++e) {
              const int de = flapfe__bfs_wdof(e);
              if (de <= dg) K[de + 24 * dg] += p->nw_x[e] * tx + p->nw_y[e] * ty;
            }
          }
        }
      }
    }
  if (K && assumed) {
    /* Pass 3: the geometric tangent with the projected resultants P N. */
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < NB[c]; ++k) mn[c][k] /= nrm[c][k];
    for (unsigned gj = 0; gj < n; ++gj)
      for (unsigned gi = 0; gi < n; ++gi) {
        flapfe_bfs_point p;
        flapfe__bfs_eval(a, b, 0.5 * (rule->x[gi] + 1.0), 0.5 * (rule->x[gj] + 1.0), &p);
        const double wt = rule->w[gi] * rule->w[gj] * jac;
        double Nr[3];
        for (int c = 0; c < 3; ++c) {
          Nr[c] = 0.0;
          for (int k = 0; k < NB[c]; ++k) Nr[c] += basis(c, k, rule->x[gi], rule->x[gj]) * mn[c][k];
        }
        for (int g = 0; g < 16; ++g) {
          const double tx = wt * (Nr[0] * p.nw_x[g] + Nr[2] * p.nw_y[g]);
          const double ty = wt * (Nr[2] * p.nw_x[g] + Nr[1] * p.nw_y[g]);
          const int dg = flapfe__bfs_wdof(g);
          for (int e = 0; e < 16; ++e) {
            const int de = flapfe__bfs_wdof(e);
            if (de <= dg) K[de + 24 * dg] += p.nw_x[e] * tx + p.nw_y[e] * ty;
          }
        }
      }
  }
  if (K) /* the upper triangle was built; mirror it */
    for (int j = 0; j < 24; ++j)
      for (int i = j + 1; i < 24; ++i) K[i + 24 * j] = K[j + 24 * i];
}
