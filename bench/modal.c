/*
 * bench/modal - cost of assembly and of the first 10 modes, Table 1 plate
 * material, meshes from 8 x 4 to 200 x 100 (about 122 000 DOF).
 *
 * Each case runs in a child process so that its peak memory (ru_maxrss) is
 * its own. Where a dense solve fits (<= 5000 free DOF) the same matrices are
 * also solved by LAPACK dsygvx (dense) and the ratio dense / auto is printed.
 * For context, the time of one banded Cholesky factorisation (dpbtrf) and of
 * one solve (dpbtrs) of K is printed too, and the eigen-solve in those units.
 * Meshes on the ARPACK path run twice when the build has CHOLMOD: with the
 * banded factor of K - sigma M (LAPACK, always there) and with the sparse one
 * (CHOLMOD), each in its own process.
 *
 * Usage: bench_modal [max_nx]   (default 200)
 */
#define _POSIX_C_SOURCE 200809L
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <flapfe/flapfe.h>

#include "bench_util.h"


typedef struct result {
  size_t ndof, kd;
  double t_create, t_asm, t_eig, t_dense, t_fact, t_solve, peak_mb, f1;
  int method, factor, ok;
  size_t nsolve;
} result;

static int run_case(size_t nx, size_t ny, int factor, result *r) {
  memset(r, 0, sizeof *r);
  flapfe_mesh *mesh = bench_table1_mesh(nx, ny);
  if (!mesh) return 1;
  flapfe_model *mo = NULL;
  flapfe_modal *md = NULL;
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  o.n_modes = 10;
  o.factor = factor;
  int st = FLAPFE_OK;
  double t0 = bench_now();
  if (!st) st = flapfe_model_create(mesh, NULL, &mo);
  double t1 = bench_now();
  if (!st) st = flapfe_model_assemble(mo);
  double t2 = bench_now();
  if (!st) st = flapfe_modal_create(mo, &o, &md);
  if (!st) st = flapfe_modal_solve(md);
  double t3 = bench_now();
  if (st) {
    fprintf(stderr, "bench_modal: %s\n", flapfe_last_error());
    return 1;
  }
  r->ndof = flapfe_model_dof_count(mo), r->kd = flapfe_model_bandwidth(mo);
  r->t_create = t1 - t0, r->t_asm = t2 - t1, r->t_eig = t3 - t2;
  r->method = flapfe_modal_method_used(md);
  r->factor = flapfe_modal_factor_used(md);
  r->nsolve = flapfe_modal_solve_count(md);
  flapfe_modal_frequency(md, 0, &r->f1);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  r->peak_mb = (double)ru.ru_maxrss / 1024.0;
  flapfe_modal_free(md);
  md = NULL;
  if (r->ndof <= 5000) {
    o.method = FLAPFE_EIG_LAPACK_DENSE;
    double a = bench_now();
    if (flapfe_modal_create(mo, &o, &md) || flapfe_modal_solve(md)) return 1;
    r->t_dense = bench_now() - a;
    flapfe_modal_free(md);
  }
  /* One banded Cholesky and one solve of K (penalised, SPD). */
  const size_t n = r->ndof, ld = r->kd + 1;
  double *ab = malloc(ld * n * sizeof *ab), *b = malloc(n * sizeof *b);
  if (ab && b && !flapfe_model_export_band(mo, FLAPFE_MATRIX_STIFFNESS, ab, ld)) {
    for (size_t i = 0; i < n; ++i) b[i] = 1.0;
    double a = bench_now();
    LAPACKE_dpbtrf(LAPACK_COL_MAJOR, 'L', (int)n, (int)r->kd, ab, (int)ld);
    double c = bench_now();
    LAPACKE_dpbtrs(LAPACK_COL_MAJOR, 'L', (int)n, (int)r->kd, 1, ab, (int)ld, b, (int)n);
    r->t_fact = c - a, r->t_solve = bench_now() - c;
  }
  free(ab);
  free(b);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  r->ok = 1;
  return 0;
}

int main(int argc, char **argv) {
  const size_t maxnx = argc > 1 ? (size_t)atol(argv[1]) : 200;
  const size_t sizes[][2] = {{8, 4}, {16, 8}, {20, 10}, {50, 25}, {100, 50}, {200, 100}};
  printf("libflapfe %s modal benchmark: Table 1 plate, first 10 modes, clamped root\n",
         flapfe_version_string());
  printf("%9s %7s %5s %9s %9s %9s %8s %9s %8s %8s %9s %9s %8s\n", "mesh", "DOF", "kd",
         "create s", "assem s", "eigen s", "method", "total s", "peak MB", "f1 Hz",
         "dense s", "dense/x", "eig/fact");
  const int nfac = flapfe_modal_cholmod_available() ? 2 : 1;
  for (size_t cc = 0; cc < nfac * (sizeof sizes / sizeof sizes[0]); ++cc) {
    const size_t c = cc / (size_t)nfac;
    const int factor = cc % (size_t)nfac ? FLAPFE_FACTOR_CHOLMOD : FLAPFE_FACTOR_BAND;
    if (sizes[c][0] > maxnx) break;
    if (factor == FLAPFE_FACTOR_CHOLMOD && sizes[c][0] < 16) continue; /* band path */
    int fd[2];
    if (pipe(fd)) return 1;
    pid_t pid = fork();
    if (pid == 0) {
      close(fd[0]);
      result r;
      run_case(sizes[c][0], sizes[c][1], factor, &r);
      if (write(fd[1], &r, sizeof r) != (ssize_t)sizeof r) _exit(1);
      _exit(0);
    }
    close(fd[1]);
    result r;
    memset(&r, 0, sizeof r);
    const ssize_t got = read(fd[0], &r, sizeof r);
    close(fd[0]);
    waitpid(pid, NULL, 0);
    if (got != (ssize_t)sizeof r || !r.ok) {
      printf("%4zux%-4zu failed\n", sizes[c][0], sizes[c][1]);
      continue;
    }
    char mesh[32], dense[16] = "-", ratio[16] = "-";
    snprintf(mesh, sizeof mesh, "%zux%zu", sizes[c][0], sizes[c][1]);
    if (r.t_dense > 0) {
      snprintf(dense, sizeof dense, "%.3f", r.t_dense);
      snprintf(ratio, sizeof ratio, "%.1f", r.t_dense / r.t_eig);
    }
    const char *meth = r.method == 2 ? (r.factor == FLAPFE_FACTOR_CHOLMOD ? "arp+chol" : "arp+band")
                       : r.method == 1 ? "band" : "dense";
    printf("%9s %7zu %5zu %9.4f %9.4f %9.4f %8s %9.4f %8.1f %8.4f %9s %9s %8.1f\n", mesh,
           r.ndof, r.kd, r.t_create, r.t_asm, r.t_eig, meth,
           r.t_create + r.t_asm + r.t_eig, r.peak_mb, r.f1, dense, ratio,
           r.t_fact > 0 ? r.t_eig / r.t_fact : 0.0);
    if (r.t_fact > 0)
      printf("%9s one dpbtrf %.4f s, one dpbtrs %.4f s; eigen-solve made %zu solves\n",
             "", r.t_fact, r.t_solve, r.nsolve);
    fflush(stdout);
  }
  return 0;
}
