/* Shared by the benchmarks: a monotonic wall clock. */
#ifndef FLAPFE_BENCH_UTIL_H
#define FLAPFE_BENCH_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <flapfe/flapfe.h>

static inline double bench_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The Table 1 plate (1 m x 0.5 m x 2.5 mm, E 70 GPa, nu 0.3, rho 3000) on an
 * nx x ny grid, clamped on x = 0; NULL and a message on failure. */
static inline flapfe_mesh *bench_table1_mesh(size_t nx, size_t ny) {
  double *x = malloc((nx + 1) * sizeof *x), *y = malloc((ny + 1) * sizeof *y);
  flapfe_material *mat = NULL;
  flapfe_mesh *mesh = NULL;
  int st = (!x || !y) ? FLAPFE_ENOMEM : FLAPFE_OK;
  for (size_t i = 0; !st && i <= nx; ++i) x[i] = (double)i / (double)nx;
  for (size_t j = 0; !st && j <= ny; ++j) y[j] = 0.5 * (double)j / (double)ny;
  if (!st) st = flapfe_material_create_isotropic(70e9, 0.3, 3000, &mat);
  if (!st) st = flapfe_mesh_create_grid(x, nx + 1, y, ny + 1, NULL, 0, &mesh);
  if (!st) st = flapfe_mesh_set_section(mesh, FLAPFE_ALL_ELEMENTS, mat, 0.0025, 0);
  if (!st) st = flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0, 1e-12, NULL);
  if (st) {
    fprintf(stderr, "bench: %s\n", flapfe_last_error());
    flapfe_mesh_free(mesh);
    mesh = NULL;
  }
  flapfe_material_free(mat);
  free(x);
  free(y);
  return mesh;
}

#endif
