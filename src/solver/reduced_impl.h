/*
 * Solver layer, private: the reduced-order integrator (reduced.c, with its
 * basis in reduced_basis.c). It lives inside a full integrator (the terms,
 * options, full-length state vectors and the rigid state are the
 * integrator's) and replaces its step.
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
#include "../aero/aero_reduced.h"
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
  double *L[FLAPFE_NLOAD]; /* W^T of the inertial load vectors, m each */
  flapfe_aero_reduced *ra; /* the aerodynamic model, or NULL (evaluated expanded) */
  /* state at the integrator's t */
  double *x, *xd, *xa;
  int stale;           /* the integrator's q, v, a lag x, xd, xa */
  /* the last step's balance point, for the error control */
  double *xs, *vs, *as, ts;
  flapfe_rigid_state ss;
  int have_balance;
  /* step workspace */
  double *A, *Gc, *Kv, *rlin, *fnew, *xn, *abar, *vbar, *tmp, *fr;
  double *fnl, *fprev, *fprev2; /* the last three steps' state-dependent loads */
  int nfnl;             /* how many of them are valid */
  double *fk, *rprev;   /* the fixed-point iterate and its last residual */
  lapack_int *ipiv;
  /* expanded-evaluation scratch (host loads, pressure laws, residual) */
  double *qf, *vf, *af, *ff;
  /* error control */
  size_t steps, samples;
  double last_eta, max_eta, max_eta_time, qmax;
  int warning;
} flapfe_reduced;

/* reduced_basis.c: the basis V (n x r, columns into W) and its sizes; it->A0
 * receives the factor of K + P. */
int flapfe_reduced_basis(struct flapfe_integrator *it, flapfe_reduced *R);

/* reduced.c, for the integrator's public calls */
void flapfe_reduced_free(flapfe_reduced *R);
int flapfe_reduced_set_state(struct flapfe_integrator *it, double t, const double *q,
                             const double *v);
int flapfe_reduced_step(struct flapfe_integrator *it, double dt);
int flapfe_reduced_root_loads(const struct flapfe_integrator *it, const double r0[3],
                              flapfe_root_loads *L);
/* Expands x, x', x'' into the integrator's q, v, a if they lag. */
void flapfe_reduced_sync(struct flapfe_integrator *it);
/* y = W^T f (m entries) / f = V x (n entries). */
void flapfe_reduced_project(const flapfe_reduced *R, size_t n, const double *f, double *y);
void flapfe_reduced_expand(const flapfe_reduced *R, size_t n, const double *x, double *f);

#endif /* FLAPFE_REDUCED_IMPL_H */
