/*
 * bench/sweep - a design sweep on threads: the insect wing (data/wings) with
 * blade-element air at N flapping frequencies, run with flapfe_sweep_run on
 * 1 and on 2 threads in the same run, two ways: each case building its own
 * model and aerodynamics on the shared mesh (as before 0.4), and every case
 * sharing one assembled model and aerodynamic model (integrators only read
 * them), so a case makes only its motion and integrator; prints the wall
 * times, the scaling and whether all four runs agree bit for bit.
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
  const flapfe_model *mo; /* shared, or NULL: each case builds its own */
  const flapfe_aero *ae;
} ctx;

static int one_case(size_t k, void *result, void *user) {
  const ctx *c = user;
  res *r = result;
  const double f = 4.0 + 2.0 * (double)k;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), f, 0.52, 0.0, 0.0, 0.52, 1.5708, 0.0};
  flapfe_model *mo = NULL;
  flapfe_aero *ae = NULL;
  flapfe_kinematics *kin = NULL;
  flapfe_integrator *it = NULL;
  int st = FLAPFE_OK;
  if (!c->mo) {
    st = flapfe_model_create(c->mesh, NULL, &mo);
    if (!st) st = flapfe_model_assemble(mo);
    if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
    if (!st) st = flapfe_aero_create_blade_element(mo, NULL, &ae);
  }
  if (!st) st = flapfe_kinematics_create_harmonic(&h, &kin);
  if (!st) st = flapfe_integrator_create(c->mo ? c->mo : mo, kin, c->ae ? c->ae : ae, NULL, &it);
  const long steps = (long)(c->cycles * 200);
  for (long s = 0; s < steps && !st; ++s) {
    st = flapfe_integrator_step(it, 1.0 / (200 * f));
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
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
  flapfe_model *mo = NULL;
  flapfe_aero *ae = NULL;
  if (flapfe_model_create(mesh, NULL, &mo) || flapfe_model_assemble(mo) ||
      flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE) ||
      flapfe_aero_create_blade_element(mo, NULL, &ae)) {
    fprintf(stderr, "bench_sweep: %s\n", flapfe_last_error());
    return 1;
  }
  res *r[4];
  double t[4];
  for (int k = 0; k < 4; ++k) {
    const int shared = k >= 2, threads = k % 2 ? 2 : 1;
    ctx c = {mesh, cycles, shared ? mo : NULL, shared ? ae : NULL};
    if (!(r[k] = calloc(n, sizeof *r[k]))) return 1;
    const double t0 = bench_now();
    if (flapfe_sweep_run(n, (size_t)threads, one_case, r[k], sizeof *r[k], &c, NULL)) {
      fprintf(stderr, "bench_sweep: %s\n", flapfe_last_error());
      return 1;
    }
    t[k] = bench_now() - t0;
  }
  int same = 1;
  for (int k = 1; k < 4; ++k) same = same && !memcmp(r[0], r[k], n * sizeof *r[0]);
  printf("libflapfe %s sweep benchmark: insect wing, blade-element air, %zu frequencies x %g "
         "cycle(s) x 200 steps\n", flapfe_version_string(), n, cycles);
  printf("%-22s %10s %11s %8s\n", "model", "1 thread s", "2 threads s", "scaling");
  printf("%-22s %10.3f %11.3f %8.2f\n", "built by each case", t[0], t[1], t[0] / t[1]);
  printf("%-22s %10.3f %11.3f %8.2f\n", "shared by all cases", t[2], t[3], t[2] / t[3]);
  printf("shared / per-case (1 thread): %.2f; all four runs bit-identical: %s\n", t[2] / t[0],
         same ? "yes" : "NO");
  for (int k = 0; k < 4; ++k) free(r[k]);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  return same ? 0 : 1;
}
