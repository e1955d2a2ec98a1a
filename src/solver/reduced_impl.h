/*
 * Solver layer, private: the reduced-order stepper (reduced.c, with its
 * basis in reduced_basis.c), behind the stepper interface (stepper.h). The
 * equations (terms, options, the rigid state) are the integrator's; the
 * integrator's state blocks hold the r reduced coordinates x, x', x''.
 *
 * Projections are taken with W = [V, rig] (n x m, m = r + 6): W^T X V is
 * m x r, its first r rows the reduced matrix, its last six the resultants
 * (the rigid-body modes about the origin) of X V, so the root loads of a
 * reduced state cost O(r).
 */
#ifndef FLAPFE_REDUCED_IMPL_H
#define FLAPFE_REDUCED_IMPL_H

#include <lapacke.h>
#include <stddef.h>

#include "flapfe/reduced.h"
#include "integrator_impl.h"

/* The contraction estimate of the load iteration: the last observations
 * kept, their largest times the safety factor taken as the factor, and a
 * checked step at least every FLAPFE__CHECK_EVERY steps. */
#define FLAPFE__RHO_SEEN 4
#define FLAPFE__RHO_SAFETY 1.5
#define FLAPFE__CHECK_EVERY 8

/* The packed rotating-frame bases: symmetric, antisymmetric. */
#define FLAPFE__RED_NSYM 12
#define FLAPFE__RED_NANTI 3

typedef struct flapfe_reduced {
  flapfe_reduced_options o;
  size_t r, m;         /* basis size, rows of the projections (r + 6) */
  size_t nmodes, ncorr;
  double max_hz;
  double *W;           /* n x m: V then the six rigid-body modes about the origin */
  /* constant projections, m x r column-major (NULL where zero) */
  double *M, *Ma;      /* structural mass, added mass */
  double *C, *Ca;      /* Rayleigh damping, aerodynamic damping */
  double *K, *Ka;      /* K + P, aerodynamic stiffness */
  double *Mt, *Ct, *Kt;/* their sums (top r rows used by the step) */
  double *Rp;          /* 6 x r: resultants of the penalty reactions P V */
  double *B[FLAPFE_NRB]; /* the rotating-frame bases, m x r */
  double *Ps, *Pa;     /* their top blocks packed: 12 symmetric, 3 antisymmetric
                          (reduced_rotating.c) */
  double *psum;        /* scratch of their sums */
  /* the load terms' projections (by term index; residual NULL: the term is
   * evaluated on the expanded state), made for the terms present at creation */
  flapfe_reduced_load rl[FLAPFE_MAX_LOAD_TERMS];
  size_t nrl;
  flapfe_band Kf;      /* the factor of K + P (basis, residual) */
  /* the last step's balance point, for the error control */
  double *xs, *vs, *as, ts;
  flapfe_rigid_state ss;
  int have_balance;
  /* step workspace */
  double *Gr, *Kr;     /* the step's reduced G and rotating stiffness, r x r */
  double *A0, a0key[3];/* cm Mt + cf (Kt + c1 Ct), r x r, for the coefficients (cm, cf, c1) */
  double *A, *Gc, *Kv, *rlin, *fnew, *abar, *vbar, *tmp, *tmp2, *fr;
  double *fnl, *fprev, *fprev2; /* the last three steps' state-dependent loads */
  double tfnl[3];       /* and the times of their balance points */
  int nfnl;             /* how many of them are valid */
  double *fk, *rprev;   /* the fixed-point iterate and its last residual */
  /* the fixed point's contraction seen by the last checked steps (a step's
   * checking evaluation may be skipped on it: reduced.c, load_pass_fn) */
  double rho[FLAPFE__RHO_SEEN];
  int nrho, rho_next;   /* how many are valid, where the next goes */
  int since_check;      /* committed steps that skipped it since the last check */
  double gmax;          /* the largest |F_nl| of the committed steps (the loads' scale) */
  lapack_int *ipiv;
  /* expanded-evaluation scratch (host loads, pressure laws, residual) */
  double *qf, *vf, *af, *ff, *e, *y;
  /* error control */
  size_t steps, samples;
  double last_eta, max_eta, max_eta_time, qmax;
  /* the time step's share: each step's local error estimate over the
   * largest state, both in the mass norm (|x|: V is mass-orthonormal) */
  double last_dte, max_dte, max_dte_time, xmax;
  int warning;
} flapfe_reduced;

/* reduced_basis.c: the basis V (n x r, columns into W) and its sizes; R->Kf
 * (allocated) receives the factor of K + P. */
int flapfe__reduced_basis(const struct flapfe_integrator *it, flapfe_reduced *R);

/* reduced.c: y = W^T f (m entries) / f = V x (n entries). */
void flapfe__reduced_project(const flapfe_reduced *R, size_t n, const double *f, double *y);
void flapfe__reduced_expand(const flapfe_reduced *R, size_t n, const double *x, double *f);

/* reduced_rotating.c: the packed top blocks of R->B (made once, after the
 * projections); for a rigid state s: the step's A = A0 + cf (K_rot + c1 G),
 * Gr and (want_k) Kr; the state's Gr, Kr; the last six rows of G and K_rot
 * into Gc, Kv (root loads). */
int flapfe__reduced_rotating_make(flapfe_reduced *R);
void flapfe__reduced_rotating_step(const struct flapfe_integrator *it, flapfe_reduced *R,
                                   const flapfe_rigid_state *s, double cf, double c1,
                                   const double *A0, int want_k);
void flapfe__reduced_rotating_state(const struct flapfe_integrator *it, flapfe_reduced *R,
                                    const flapfe_rigid_state *s);
void flapfe__reduced_rotating_bottom(const struct flapfe_integrator *it, flapfe_reduced *R,
                                     const flapfe_rigid_state *s);

#endif /* FLAPFE_REDUCED_IMPL_H */
