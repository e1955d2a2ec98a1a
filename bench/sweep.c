/*
 * bench/sweep - a design sweep on threads: the insect wing (data/wings) with
 * blade-element air at N flapping frequencies, each case building its own
 * model, aerodynamics and integrator on the shared mesh, run with
 * flapfe_sweep_run on 1 and on 2 threads in the same run; prints the wall
 * times, the scaling and whether the two runs agree bit for bit.
 * Usage: bench_sweep [n_cases] [cycles]   (default 8, 1)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <flapfe/flapfe.h>

#include "bench_util.h"

typedef struct res {
  double peak_Fz, peak_My;
} res;

typedef struct ctx {
  const flapfe_mesh *mesh;
  double cycles;
} ctx;

static int one_case(size_t k, void *result, void *user) {
  const ctx *c = user;
  res *r = result;
  const double f = 4.0 + 2.0 * (double)k;
  const flapfe_harmonic h = {f, 0.52, 0.0, 0.0, 0.52, 1.5708, 0.0};
  flapfe_model *mo = NULL;
  flapfe_aero *ae = NULL;
  flapfe_kinematics *kin = NULL;
  flapfe_integrator *it = NULL;
  int st = flapfe_model_create(c->mesh, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
  if (!st) st = flapfe_aero_create_blade_element(mo, NULL, &ae);
  if (!st) st = flapfe_kinematics_create_harmonic(&h, &kin);
  if (!st) st = flapfe_integrator_create(mo, kin, ae, NULL, &it);
  const long steps = (long)(c->cycles * 200);
  for (long s = 0; s < steps && !st; ++s) {
    st = flapfe_integrator_step(it, 1.0 / (200 * f));
    flapfe_root_loads L;
    if (!st) st = flapfe_integrator_root_loads(it, NULL, &L);
    if (!st) r->peak_Fz = fmax(r->peak_Fz, fabs(L.total[2])), r->peak_My = fmax(r->peak_My, fabs(L.total[4]));
  }
  flapfe_integrator_free(it);
  flapfe_kinematics_free(kin);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  return st;
}

int main(int argc, char **argv) {
  const size_t n = argc > 1 ? (size_t)atol(argv[1]) : 8;
  const double cycles = argc > 2 ? atof(argv[2]) : 1.0;
  if (n < 1 || n > 64 || !(cycles > 0) || cycles > 100) {
    fputs("usage: bench_sweep [n_cases 1..64] [cycles]\n", stderr);
    return 2;
  }
  flapfe_mesh *mesh = NULL;
  if (flapfe_wing_read(FLAPFE_DATA_DIR "/wings/insect_wing.txt", 1, NULL, 0, &mesh, NULL)) {
    fprintf(stderr, "bench_sweep: %s\n", flapfe_last_error());
    return 1;
  }
  ctx c = {mesh, cycles};
  res *a = calloc(n, sizeof *a), *b = calloc(n, sizeof *b);
  if (!a || !b) return 1;
  double t0 = bench_now();
  if (flapfe_sweep_run(n, 1, one_case, a, sizeof *a, &c, NULL)) return 1;
  const double t1 = bench_now() - t0;
  t0 = bench_now();
  if (flapfe_sweep_run(n, 2, one_case, b, sizeof *b, &c, NULL)) return 1;
  const double t2 = bench_now() - t0;
  printf("libflapfe %s sweep benchmark: insect wing, blade-element air, %zu frequencies x %g "
         "cycle(s) x 200 steps\n", flapfe_version_string(), n, cycles);
  printf("%10s %10s %8s %14s\n", "1 thread s", "2 threads s", "scaling", "bit-identical");
  printf("%10.3f %10.3f %8.2f %14s\n", t1, t2, t1 / t2, memcmp(a, b, n * sizeof *a) ? "NO" : "yes");
  free(a), free(b);
  flapfe_mesh_free(mesh);
  return 0;
}
