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
  double *A, *Gc, *Kv, *rlin, *fnew, *abar, *vbar, *tmp, *tmp2, *fr;
  double *fnl, *fprev, *fprev2; /* the last three steps' state-dependent loads */
  double tfnl[3];       /* and the times of their balance points */
  int nfnl;             /* how many of them are valid */
  double *fk, *rprev;   /* the fixed-point iterate and its last residual */
  lapack_int *ipiv;
  /* expanded-evaluation scratch (host loads, pressure laws, residual) */
  double *qf, *vf, *af, *ff, *e, *y;
  /* error control */
  size_t steps, samples;
  double last_eta, max_eta, max_eta_time, qmax;
  /* the time step's share: each step's local error estimate over the
   * largest state, both in the mass norm (|x|: V is mass-orthonormal) */
  double last_dte, max_dte, max_dte_time, xmax;
  double *sn;           /* 4 x r: the range seminorms of each basis shape */
  int warning;
} flapfe_reduced;

/* reduced_basis.c: the basis V (n x r, columns into W) and its sizes; R->Kf
 * (allocated) receives the factor of K + P. */
int flapfe__reduced_basis(const struct flapfe_integrator *it, flapfe_reduced *R);

/* reduced.c: y = W^T f (m entries) / f = V x (n entries). */
void flapfe__reduced_project(const flapfe_reduced *R, size_t n, const double *f, double *y);
void flapfe__reduced_expand(const flapfe_reduced *R, size_t n, const double *x, double *f);

#endif /* FLAPFE_REDUCED_IMPL_H */
