/*
 * Solver layer, private: the modal solver's structure and the eigen-solver
 * back ends. Uses src/assembly and LAPACKE (and ARPACK-ng when built in).
 */
#ifndef FLAPFE_SOLVER_H
#define FLAPFE_SOLVER_H

#include <stddef.h>

#include "flapfe/modal.h"
#include "../assembly/assembly.h"

struct flapfe_modal {
  const flapfe_model *model;
  flapfe_modal_options opts;
  int method;       /* resolved back end */
  size_t n, nf, k;  /* all DOFs, free DOFs, modes wanted */
  size_t *free_idx; /* reduced -> full */
  /* results */
  size_t count;
  int used;
  int rotating;     /* the held modes come from flapfe_modal_solve_rotating */
  double *lambda; /* k */
  double *phi;    /* n * k, column-major */
  /* shared scratch: full-length vectors */
  double *t1, *t2;
  /* band (dsbgvx) and dense (dsygvx) workspace */
  flapfe_band Kr, Mr;
  double *q, *z, *w, *work, *Kd, *Md;
  int *iwork, *ifail;
  size_t lwork;
  /* ARPACK workspace */
  flapfe_band A;
  int ncv;
  int n_op; /* operator applications in the last ARPACK solve */
  double *v, *workd, *workl, *resid, *d;
  int *select;
};

/* Back ends: fill modal->lambda[0..k-1] (ascending) and the reduced
 * eigenvectors in modal->z (nf x k), from the stiffness band Kfull (full
 * size, penalty ignored on clamped DOFs) and the model's M. */
int flapfe_eig_band(flapfe_modal *md, const flapfe_band *Kfull);
int flapfe_eig_dense(flapfe_modal *md, const flapfe_band *Kfull);
int flapfe_eig_arpack(flapfe_modal *md, const flapfe_band *Kfull, double sigma0,
                      int retry);
int flapfe_eig_arpack_alloc(flapfe_modal *md);

/* The model an integrator steps (newmark.c), for its recorder (history.c). */
struct flapfe_integrator;
const flapfe_model *flapfe_integrator_model(const struct flapfe_integrator *it);

/* Reduced band copy of a full band: rows/columns of clamped DOFs removed. */
void flapfe_band_reduce(const flapfe_band *full, const size_t *free_idx,
                        size_t nf, flapfe_band *red);

#endif /* FLAPFE_SOLVER_H */
