/*
 * Element layer: Gauss-Legendre rules, Bogner-Fox-Schmit shape functions and
 * element matrices. Pure functions of the element's size, section and rule:
 * no handles, no globals, no allocation.
 *
 * Element frame: the rectangle [0, a] x [0, b] with corners numbered
 * counter-clockwise from the origin, node k at (ix_k a, iy_k b) with
 * (ix, iy) = (0,0), (1,0), (1,1), (0,1). Element DOF 6k + d, d in
 * {u, v, w, w_x, w_y, w_xy}.
 */
#ifndef FLAPFE_ELEMENT_H
#define FLAPFE_ELEMENT_H

#define FLAPFE_GAUSS_MAX 16
#define FLAPFE_EDOF 24

/* Gauss-Legendre rule on [-1, 1]. */
typedef struct flapfe_gauss {
  unsigned n;
  double x[FLAPFE_GAUSS_MAX];
  double w[FLAPFE_GAUSS_MAX];
} flapfe_gauss;

/* Fills an n-point rule, 1 <= n <= FLAPFE_GAUSS_MAX; returns 0, or -1. */
int flapfe__gauss_legendre(unsigned n, flapfe_gauss *rule);

/* Shape functions at one point. nu*: the 4 bilinear functions (u and v);
 * nw*: the 16 Hermite functions of w, index 4k + j for node k and nodal
 * quantity j in {w, w_x, w_y, w_xy}. Derivatives are in physical x, y. */
typedef struct flapfe_bfs_point {
  double nu[4], nu_x[4], nu_y[4];
  double nw[16], nw_x[16], nw_y[16], nw_xx[16], nw_yy[16], nw_xy[16];
} flapfe_bfs_point;

/* 1-D cubic Hermite functions on [0, L] at x = s L, in the order h0, g0, h1,
 * g1: the value functions h_i (1 at end i) and the slope functions g_i
 * (scaled by L, so they carry dw/dx at end i); v the values, d1 and d2 the
 * first and second derivatives in x. The BFS w function of node k (ends
 * (i, j) = (IX, IY)) and kind j (w, w_x, w_y, w_xy) is the product of the
 * x function 2 i + (j & 1) and the y function 2 j' + (j >> 1). */
void flapfe__hermite_1d(double L, double s, double v[4], double d1[4], double d2[4]);

/* Evaluates at (x, y) = (s a, t b), s, t in [0, 1]. */
void flapfe__bfs_eval(double a, double b, double s, double t,
                     flapfe_bfs_point *p);

/* Element DOF index of w-function 4k + j. */
static inline int flapfe__bfs_wdof(int f) { return 6 * (f / 4) + 2 + f % 4; }

/* Section from a plane-stress Q (column-major 3x3), thickness h and mid-plane
 * offset z0: A = Q h, B = Q h z0, D = Q (h^3/12 + h z0^2). */
void flapfe__section_from_q(const double q[9], double h, double z0,
                           double A[9], double B[9], double D[9]);

/* The generalised strain operator at a point: row r of the 6 x 24 matrix
 * for r in (eps_xx, eps_yy, gamma_xy, kappa_xx, kappa_yy, kappa_xy), the
 * linear strains; and the section matrix C = [[A, B], [B, D]] (6 x 6). */
void flapfe__bfs_strain_operator(const flapfe_bfs_point *p, double Bm[6][24]);
void flapfe__bfs_abd(const double A[9], const double B[9], const double D[9], double C[6][6]);

/* Element stiffness (24x24, column-major) of the ABD section
 * C = [[A, B], [B, D]] acting on (eps_xx, eps_yy, gamma_xy, kappa_xx,
 * kappa_yy, kappa_xy), kappa = (-w_xx, -w_yy, -2 w_xy). */
void flapfe__bfs_stiffness(double a, double b, const double A[9],
                          const double B[9], const double D[9],
                          const flapfe_gauss *rule, double K[576]);

/* Consistent mass (24x24) for mass per area rho_h: int rho_h N^T N dA. */
void flapfe__bfs_mass(double a, double b, double rho_h, const flapfe_gauss *rule,
                     double M[576]);

/* Inertia blocks of the rotating-frame terms for one element at origin
 * (x0, y0) of the body frame, mass per area rho_h:
 *   muu = int rho_h nu nu^T (4x4), mww = int rho_h nw nw^T (16x16),
 *   muw = int rho_h nu nw^T (4x16), all column-major;
 *   fu[3][4] = int rho_h nu {1, x, y}, fw[3][16] = int rho_h nw {1, x, y}
 * with x, y body coordinates. u and v share the bilinear functions, so
 * S_xx = S_yy = S_xy = muu on their DOFs and S_xz = S_yz = muw. */
typedef struct flapfe_bfs_inertia {
  double muu[16], mww[256], muw[64];
  double fu[3][4], fw[3][16];
} flapfe_bfs_inertia;

void flapfe__bfs_inertia_blocks(double a, double b, double x0, double y0, double rho_h,
                               const flapfe_gauss *rule, flapfe_bfs_inertia *out);

/* Geometric (prestress) stiffness on the 16 w functions,
 *   int [w_x w_y] [[Nxx, Nxy], [Nxy, Nyy]] [w_x w_y]^T dA,
 * with the resultants given at the rule's n x n points, point (gi, gj) at
 * index gi + n gj: nres[3 * p + {0, 1, 2}] = (Nxx, Nyy, Nxy) [N/m]. */
void flapfe__bfs_geometric(double a, double b, const flapfe_gauss *rule,
                          const double *nres, double kg[256]);

/* Membrane strains (eps_xx, eps_yy, gamma_xy) at (s a, t b) from the 8
 * in-plane nodal values uv[2k + {0,1}] = (u_k, v_k). */
void flapfe__bfs_membrane_strain(double a, double b, double s, double t,
                                const double uv[8], double eps[3]);

/* Von Karman plate (bfs_vonkarman.c): strain energy U(q), internal force
 * f = dU/dq (24) and consistent tangent K = d2U/dq2 (24 x 24, column-major,
 * material + geometric, symmetric) of one element at element DOFs q, for
 * the ABD section as flapfe__bfs_stiffness. assumed = 1: the non-locking
 * assumed membrane strain (each quadratic strain part projected element by
 * element on the space of its bilinear-u, v linear part); 0: the strains
 * taken pointwise (locks in bending-stretching; kept to show it). Any of
 * energy, f, K may be NULL. At q = 0 K equals flapfe__bfs_stiffness. */
/* The same kernel's part beyond the linear element K_e (what the model adds
 * to its assembled K): U - q.K_e q / 2, f - K_e q and K - K_e, computed
 * directly (no difference of the two). */
void flapfe__bfs_vonkarman_nl(double a, double b, const double A[9], const double B[9],
                              const double D[9], const flapfe_gauss *rule, int assumed,
                              const double q[24], double *energy, double f[24], double K[576]);
void flapfe__bfs_vonkarman(double a, double b, const double A[9], const double B[9],
                           const double D[9], const flapfe_gauss *rule, int assumed,
                           const double q[24], double *energy, double f[24], double K[576]);
/* The same with the tangent's material part (int B~^T C B~ - K_e) scaled by
 * mscale and its geometric part (the resultants' int grad w^T N grad w)
 * not: the step's tangent of the elastic and the viscous force together,
 * mscale = 1 + c1 b (the viscous force's velocity derivative b K_mat, c1 the
 * scheme's dv/dq). mscale = 1 is flapfe__bfs_vonkarman_nl. */
void flapfe__bfs_vonkarman_nl_scaled(double a, double b, const double A[9], const double B[9],
                                     const double D[9], const flapfe_gauss *rule, int assumed,
                                     const double q[24], double mscale, double *energy,
                                     double f[24], double K[576]);
/* Both at once, as the integrator's load term needs them: f gets the elastic
 * force beyond K_e q plus bd (K_mat(q) - K_e) qd (qd NULL or bd = 0: the
 * elastic one alone), one force assembly for both; energy and K as
 * flapfe__bfs_vonkarman_nl_scaled (elastic only). */
void flapfe__bfs_vonkarman_nlv(double a, double b, const double A[9], const double B[9],
                               const double D[9], const flapfe_gauss *rule, int assumed,
                               const double q[24], const double qd[24], double bd,
                               double mscale, double *energy, double f[24], double K[576]);
/* Stiffness-proportional damping consistent with the von Karman strains
 * (bfs_vonkarman_viscous.c): per unit b, the viscous force's part beyond
 * K_e qd at state q, velocity qd: (K_mat(q) - K_e) qd with
 * K_mat = int B~(q)^T C B~(q) the tangent less its geometric part. */
void flapfe__bfs_vonkarman_viscous_nl(double a, double b, const double A[9], const double B[9],
                                      const flapfe_gauss *rule, int assumed, const double q[24],
                                      const double qd[24], double f[24]);

#endif /* FLAPFE_ELEMENT_H */
