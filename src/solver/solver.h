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
  size_t *red_idx;  /* full -> reduced, (size_t)-1 for clamped DOFs */
  /* results */
  size_t count;
  int used;
  int rotating;     /* the held modes come from a rotating solve */
  int tangent;      /* the held modes are about an operating point (solve_tangent) */
  flapfe_band Kt;   /* solve_tangent: the tangent's band (full length) */
  double *kt;       /* solve_tangent: the tangent's values on the pattern */
  flapfe_rot_op own;        /* the solver's own instant (solve_rotating_at), once used */
  const flapfe_rot_op *rop; /* the instant of the held rotating modes */
  double *lambda; /* k */
  double *phi;    /* n * k, column-major */
  /* shared scratch: full-length vectors */
  double *t1, *t2;
  /* band (dsbgvx) and dense (dsygvx) workspace */
  flapfe_band Kr, Mr;
  double *q, *z, *w, *work, *Kd, *Md;
  int *iwork, *ifail;
  size_t lwork;
  /* ARPACK workspace: the shifted matrix's factor, banded (A) or sparse */
  int sparse;       /* the CHOLMOD factor (eig_cholmod.c) */
  int factor_ready; /* its workspace (or the band A) is allocated */
  struct flapfe_modal *part[2]; /* eig_split.c: the bending and in-plane blocks */
  int inplane_solved;           /* the last split solve needed the in-plane block's modes */
  int factor_used;
  struct flapfe_sparse_factor *sf;
  flapfe_band A;
  int ncv;
  int n_op; /* operator applications in the last ARPACK solve */
  double *v, *workd, *workl, *resid, *d;
  int *select;
};

/* Back ends: fill modal->lambda[0..k-1] (ascending) and the reduced
 * eigenvectors in modal->z (nf x k), from the stiffness band Kfull (full
 * size, penalty ignored on clamped DOFs; NULL: the model's sparse K) and the
 * model's M. */
int flapfe__eig_band(flapfe_modal *md, const flapfe_band *Kfull);
int flapfe__eig_dense(flapfe_modal *md, const flapfe_band *Kfull);
int flapfe__eig_arpack(flapfe_modal *md, const flapfe_band *Kfull, double sigma0,
                      int retry);
int flapfe__eig_arpack_alloc(flapfe_modal *md);
/* 1 when K - sigma M (Kfull as above) is positive definite on md's DOFs,
 * i.e. every eigenvalue of the pencil lies above sigma (Sylvester's law of
 * inertia: the Cholesky factor exists); 0 when not; a negative status. */
int flapfe__eig_arpack_above(flapfe_modal *md, const flapfe_band *Kfull, double sigma);
/* eig_split.c: the ARPACK solve block by block when the operator does not
 * couple in-plane and bending DOFs; *done = 0 (status OK) when it does and
 * the caller solves the whole. */
int flapfe__eig_arpack_split(flapfe_modal *md, const flapfe_band *Kfull, double sigma0,
                             int retry, int *done);
/* modal.c: a handle for the DOFs with mask[i] != 0 (NULL: all) that are not
 * clamped, opts already checked and method resolved; -1 without memory. */
int flapfe__modal_build(const flapfe_model *mo, const flapfe_modal_options *opts,
                        const unsigned char *mask, flapfe_modal **out);

/* eig_cholmod.c: A = K - sigma M on the free DOFs (Kfull band, or NULL: the
 * model's sparse K) as a sparse matrix, factorised by CHOLMOD. alloc makes
 * the pattern and its symbolic analysis (-1 without memory); factor returns 0,
 * a positive value when A is not positive definite (as dpbtrf's info), or
 * a negative flapfe status; solve: y = A^-1 b on the free DOFs (b, y of
 * length nf, may alias). */
int flapfe__sparse_factor_alloc(flapfe_modal *md);
int flapfe__sparse_factor_factor(flapfe_modal *md, const flapfe_band *Kfull, double sigma);
int flapfe__sparse_factor_solve(flapfe_modal *md, const double *b, double *y);
void flapfe__sparse_factor_free(flapfe_modal *md);

/* band_ldlt.c: A = L D L^T in place (no pivoting; a symmetric indefinite
 * band, the effective matrix of a buckling plate). Returns 0 and the number
 * of negative pivots (= negative eigenvalues, by Sylvester's inertia), or -1
 * for a pivot too small to trust (A is then overwritten). solve: x = A^-1 x
 * with the factor. */
int flapfe__band_ldlt(flapfe_band *A, size_t *negative);
void flapfe__band_ldlt_solve(const flapfe_band *A, double *x);

#endif /* FLAPFE_SOLVER_H */
