/*
 * Bogner-Fox-Schmit shape functions: bilinear u, v; w as the tensor product
 * of 1-D cubic Hermite polynomials (16 terms, complete bicubic), so that w,
 * w_x, w_y and w_xy are nodal and w is C1 across shared rectangle edges.
 */
#include "element.h"

void flapfe__hermite_1d(double L, double s, double v[4], double d1[4], double d2[4]) {
  const double s2 = s * s, s3 = s2 * s;
  v[0] = 1.0 - 3.0 * s2 + 2.0 * s3;
  v[1] = L * (s - 2.0 * s2 + s3);
  v[2] = 3.0 * s2 - 2.0 * s3;
  v[3] = L * (-s2 + s3);
  d1[0] = (-6.0 * s + 6.0 * s2) / L;
  d1[1] = 1.0 - 4.0 * s + 3.0 * s2;
  d1[2] = (6.0 * s - 6.0 * s2) / L;
  d1[3] = -2.0 * s + 3.0 * s2;
  d2[0] = (-6.0 + 12.0 * s) / (L * L);
  d2[1] = (-4.0 + 6.0 * s) / L;
  d2[2] = (6.0 - 12.0 * s) / (L * L);
  d2[3] = (-2.0 + 6.0 * s) / L;
}

/* The two ends' value (h) and slope (g) functions, as flapfe__hermite_1d. */
typedef struct herm1d {
  double h[2], g[2];    /* values */
  double hd[2], gd[2];  /* d/dx */
  double hdd[2], gdd[2];/* d2/dx2 */
} herm1d;

static void hermite(double L, double s, herm1d *o) {
  double v[4], d1[4], d2[4];
  flapfe__hermite_1d(L, s, v, d1, d2);
  for (int i = 0; i < 2; ++i) {
    o->h[i] = v[2 * i], o->g[i] = v[2 * i + 1];
    o->hd[i] = d1[2 * i], o->gd[i] = d1[2 * i + 1];
    o->hdd[i] = d2[2 * i], o->gdd[i] = d2[2 * i + 1];
  }
}

static const int IX[4] = {0, 1, 1, 0};
static const int IY[4] = {0, 0, 1, 1};

void flapfe__bfs_eval(double a, double b, double s, double t,
                     flapfe_bfs_point *p) {
  herm1d X, Y;
  hermite(a, s, &X);
  hermite(b, t, &Y);
  const double lx[2] = {1.0 - s, s}, ly[2] = {1.0 - t, t};
  const double dlx[2] = {-1.0 / a, 1.0 / a}, dly[2] = {-1.0 / b, 1.0 / b};
  for (int k = 0; k < 4; ++k) {
    const int i = IX[k], j = IY[k];
    p->nu[k] = lx[i] * ly[j];
    p->nu_x[k] = dlx[i] * ly[j];
    p->nu_y[k] = lx[i] * dly[j];
    /* x-factor and y-factor of the four w functions of node k:
     * w: h h, w_x: g h, w_y: h g, w_xy: g g */
    const double fx[4] = {X.h[i], X.g[i], X.h[i], X.g[i]};
    const double fxd[4] = {X.hd[i], X.gd[i], X.hd[i], X.gd[i]};
    const double fxdd[4] = {X.hdd[i], X.gdd[i], X.hdd[i], X.gdd[i]};
    const double fy[4] = {Y.h[j], Y.h[j], Y.g[j], Y.g[j]};
    const double fyd[4] = {Y.hd[j], Y.hd[j], Y.gd[j], Y.gd[j]};
    const double fydd[4] = {Y.hdd[j], Y.hdd[j], Y.gdd[j], Y.gdd[j]};
    for (int q = 0; q < 4; ++q) {
      const int f = 4 * k + q;
      p->nw[f] = fx[q] * fy[q];
      p->nw_x[f] = fxd[q] * fy[q];
      p->nw_y[f] = fx[q] * fyd[q];
      p->nw_xx[f] = fxdd[q] * fy[q];
      p->nw_yy[f] = fx[q] * fydd[q];
      p->nw_xy[f] = fxd[q] * fyd[q];
    }
  }
}
