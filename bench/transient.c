/*
 * bench/transient - cost of a Newmark step under flapping kinematics.
 *
 * Table 1 plate material (and the wing-like 0.5 m chord), meshes 20 x 10 and
 * 100 x 50, harmonic flapping (theta = 0.5 sin(2 pi 2 t), beta = 0.2
 * cos(2 pi 2 t)), membrane stiffening, dt = 1 ms; and the insect wing
 * (data/wings, 2094 DOF) with the main job's motion (30 deg flap and pitch at
 * 11.6 Hz, 400 steps per cycle). In one run it measures:
 *  - the default step (reference Cholesky kept, iteration on the
 *    rotating-frame terms), steps per second;
 *  - the plain step (re-combine and LU-factorise the effective matrix every
 *    step, FLAPFE_SOLVE_DIRECT) and the ratio of the two;
 *  - one banded factorisation and one back-substitution of the same effective
 *    matrix (exported by flapfe_integrator_export_effective): dgbtrf/dgbtrs
 *    (general, as the plain step needs) and dpbtrf/dpbtrs (its symmetric part);
 *  - each step's cost in back-substitutions (dpbtrs) of that matrix;
 *  - the agreement of the two steps (tip w and root loads, relative);
 *  - the default step with blade-element aerodynamics coupled in (iterated on
 *    the state-dependent loads), its iterations and its cost against the
 *    default step without air, in per cent;
 *  - the insect wing's step with air, linear (membrane prestress) against von
 *    Karman (Newton on the plate's non-linear force), in one run: seconds per
 *    step over the third cycle of a run ramped in over two, their ratio, the
 *    load passes and the tangent renewals per step.
 * Usage: bench_transient [max_nx]  (default 100)
 */
#define _POSIX_C_SOURCE 200809L
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <flapfe/flapfe.h>

#include "bench_util.h"


static flapfe_model *plate(size_t nx, size_t ny) {
  flapfe_mesh *me = bench_table1_mesh(nx, ny);
  flapfe_model *mo = NULL;
  int st = me ? FLAPFE_OK : FLAPFE_EMESH;
  if (!st) st = flapfe_model_create(me, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
  if (st && me) fprintf(stderr, "bench_transient: %s\n", flapfe_last_error());
  flapfe_mesh_free(me);
  if (st) flapfe_model_free(mo);
  return st ? NULL : mo;
}

static flapfe_model *insect_wing(void) {
  flapfe_mesh *me = NULL;
  flapfe_model *mo = NULL;
  int st = flapfe_wing_read(FLAPFE_DATA_DIR "/wings/insect_wing.txt", 1, NULL, 0, &me, NULL);
  if (!st) st = flapfe_model_create(me, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
  if (st) fprintf(stderr, "bench_transient: %s\n", flapfe_last_error());
  flapfe_mesh_free(me);
  if (st) flapfe_model_free(mo);
  return st ? NULL : mo;
}

static void tip_and_loads(const flapfe_model *mo, const flapfe_integrator *it, const double tip[2],
                          double out[7]) {
  const size_t n = flapfe_model_dof_count(mo);
  double *q = malloc(n * sizeof *q), d[3];
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  flapfe_integrator_state(it, q, NULL, NULL, n);
  flapfe_model_probe(mo, q, tip[0], tip[1], d);
  flapfe_integrator_root_loads(it, NULL, &L);
  out[0] = d[2];
  memcpy(out + 1, L.total, sizeof L.total);
  free(q);
}

int main(int argc, char **argv) {
  const size_t maxnx = argc > 1 ? (size_t)atol(argv[1]) : 100;
  const size_t sizes[3][2] = {{20, 10}, {100, 50}, {0, 0}};
  const flapfe_harmonic hp = {sizeof(flapfe_harmonic), 2.0, 0.5, 0.0, 0.0, 0.2, 1.5707963267948966, 0.0};
  const flapfe_harmonic hw = {sizeof(flapfe_harmonic), 11.6, 0.5235987755982988, 0.0, 0.0, 0.5235987755982988,
                              1.5707963267948966, 0.0};
  printf("libflapfe %s transient benchmark: Newmark (average acceleration), dt = 1 ms,\n"
         "harmonic flap/pitch, membrane stiffening, Table 1 plate material; 'wing': the insect\n"
         "wing at 11.6 Hz, 400 steps per cycle\n\n",
         flapfe_version_string());
  printf("%8s %6s %4s | %10s %8s %6s | %10s %8s | %8s %8s %8s %8s | %9s %9s | %9s | %10s %6s %7s %8s\n",
         "mesh", "DOF", "kd", "fast s/st", "steps/s", "iters", "plain s/st", "speedup", "dgbtrf",
         "dgbtrs", "dpbtrf", "dpbtrs", "fast/bs", "plain/bs", "max rel", "aero s/st", "iters",
         "aero/bs", "+aero %");
  for (int c = 0; c < 3; ++c) {
    const size_t nx = sizes[c][0], ny = sizes[c][1];
    const int wing = c == 2;
    if (nx > maxnx) continue;
    flapfe_model *mo = wing ? insect_wing() : plate(nx, ny);
    flapfe_kinematics *k = NULL;
    const double dt = wing ? 1.0 / (400 * 11.6) : 1e-3;
    const double tip[2] = {wing ? 0.105 : 1.0, wing ? 0.01 : 0.25};
    if (!mo || flapfe_kinematics_create_harmonic(wing ? &hw : &hp, &k)) return 1;
    const size_t n = flapfe_model_dof_count(mo), kd = flapfe_model_bandwidth(mo);
    const int nfast = c == 1 ? 60 : 400, nplain = c == 1 ? 3 : 40;
    flapfe_integrator_options o = FLAPFE_INTEGRATOR_OPTIONS_INIT;
    flapfe_integrator *fast = NULL, *plain = NULL;
    if (flapfe_integrator_create(mo, k, NULL, &o, &fast)) return 1;
    o.linear_solve = FLAPFE_SOLVE_DIRECT;
    if (flapfe_integrator_create(mo, k, NULL, &o, &plain)) return 1;
    /* the same steps with both: compare after nplain steps */
    double a[7], b[7];
    for (int s = 0; s < nplain; ++s) flapfe_integrator_step(plain, dt);
    tip_and_loads(mo, plain, tip, b);
    double t0 = bench_now();
    for (int s = 0; s < nplain; ++s) flapfe_integrator_step(plain, dt);
    const double t_plain = (bench_now() - t0) / nplain;
    for (int s = 0; s < nplain; ++s) flapfe_integrator_step(fast, dt);
    tip_and_loads(mo, fast, tip, a);
    size_t iters = 0, maxit = 0;
    t0 = bench_now();
    for (int s = 0; s < nfast; ++s) {
      flapfe_integrator_step(fast, dt);
      flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
      flapfe_integrator_step_stats(fast, &ss);
      iters = ss.iterations;
      if (iters > maxit) maxit = iters;
    }
    const double t_fast = (bench_now() - t0) / nfast;
    double lm = 0.0, rel = fabs(a[0] - b[0]) / fabs(b[0]);
    for (int q = 1; q < 7; ++q) lm = fmax(lm, fabs(b[q]));
    for (int q = 1; q < 7; ++q) rel = fmax(rel, fabs(a[q] - b[q]) / lm);
    /* one factorisation and one back-substitution of the effective matrix */
    const size_t ldg = 3 * kd + 1, ld = kd + 1;
    double *gb = malloc(ldg * n * sizeof *gb), *sb = malloc(ld * n * sizeof *sb);
    double *rhs = malloc(n * sizeof *rhs);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    if (!gb || !sb || !rhs || !ipiv ||
        flapfe_integrator_export_effective(fast, dt, FLAPFE_EFFECTIVE_FULL, gb, ldg) ||
        flapfe_integrator_export_effective(fast, dt, FLAPFE_EFFECTIVE_SYMMETRIC, sb, ld))
      return 1;
    for (size_t i = 0; i < n; ++i) rhs[i] = 1.0;
    t0 = bench_now();
    LAPACKE_dgbtrf(LAPACK_COL_MAJOR, (int)n, (int)n, (int)kd, (int)kd, gb, (int)ldg, ipiv);
    const double t_gbf = bench_now() - t0;
    t0 = bench_now();
    LAPACKE_dgbtrs(LAPACK_COL_MAJOR, 'N', (int)n, (int)kd, (int)kd, 1, gb, (int)ldg, ipiv, rhs,
                   (int)n);
    const double t_gbs = bench_now() - t0;
    t0 = bench_now();
    LAPACKE_dpbtrf(LAPACK_COL_MAJOR, 'L', (int)n, (int)kd, sb, (int)ld);
    const double t_pbf = bench_now() - t0;
    t0 = bench_now();
    for (int r = 0; r < 10; ++r)
      LAPACKE_dpbtrs(LAPACK_COL_MAJOR, 'L', (int)n, (int)kd, 1, sb, (int)ld, rhs, (int)n);
    const double t_pbs = (bench_now() - t0) / 10;
    /* the same default step with blade-element air */
    flapfe_aero *ae = NULL;
    flapfe_integrator *air = NULL;
    if (flapfe_aero_create_blade_element(mo, NULL, &ae) ||
        flapfe_integrator_create(mo, k, ae, NULL, &air))
      return 1;
    for (int st = 0; st < nplain; ++st) flapfe_integrator_step(air, dt);
    size_t amax = 0;
    t0 = bench_now();
    for (int st = 0; st < nfast; ++st) {
      if (flapfe_integrator_step(air, dt)) return 1;
      flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
      flapfe_integrator_step_stats(air, &ss);
      iters = ss.iterations;
      if (iters > amax) amax = iters;
    }
    const double t_air = (bench_now() - t0) / nfast;
    flapfe_integrator_free(air);
    flapfe_aero_free(ae);
    char mesh[48];
    if (wing) snprintf(mesh, sizeof mesh, "wing");
    else snprintf(mesh, sizeof mesh, "%zux%zu", nx, ny);
    printf("%8s %6zu %4zu | %10.5f %8.1f %6zu | %10.5f %8.1f | %8.4f %8.4f %8.4f %8.5f | %9.1f %9.1f | %9.2e | %10.5f %6zu %7.1f %8.1f\n",
           mesh, n, kd, t_fast, 1.0 / t_fast, maxit, t_plain, t_plain / t_fast, t_gbf, t_gbs,
           t_pbf, t_pbs, t_fast / t_pbs, t_plain / t_pbs, rel, t_air, amax, t_air / t_pbs,
           100.0 * (t_air / t_fast - 1.0));
    fflush(stdout);
    free(gb), free(sb), free(rhs), free(ipiv);
    flapfe_integrator_free(fast);
    flapfe_integrator_free(plain);
    flapfe_kinematics_free(k);
    flapfe_model_free(mo);
  }
  /* the main job's step with air: linear against von Karman */
  printf("\ninsect wing with air, 11.6 Hz, 400 steps per cycle, 2 %% damping, third cycle after a\n"
         "2-cycle ramp:\n");
  printf("%12s | %10s %8s %10s %10s\n", "geometry", "s/step", "ratio", "passes/st", "renew/st");
  double t_lin = 0.0;
  for (int g = 0; g < 2; ++g) {
    flapfe_mesh *me = NULL;
    flapfe_model *mo = NULL;
    flapfe_model_options mopt = FLAPFE_MODEL_OPTIONS_INIT;
    mopt.geometry = g ? FLAPFE_GEOMETRY_VON_KARMAN : FLAPFE_GEOMETRY_LINEAR;
    int st = flapfe_wing_read(FLAPFE_DATA_DIR "/wings/insect_wing.txt", 1, NULL, 0, &me, NULL);
    if (!st) st = flapfe_model_create(me, &mopt, &mo);
    if (!st) st = flapfe_model_assemble(mo);
    if (!st) st = flapfe_model_setup_rotation(mo, g ? FLAPFE_STIFFENING_NONE : FLAPFE_STIFFENING_MEMBRANE);
    flapfe_kinematics *base = NULL, *kin = NULL;
    flapfe_aero *ae = NULL;
    flapfe_integrator *it = NULL;
    if (!st) st = flapfe_kinematics_create_harmonic(&hw, &base);
    if (!st) st = flapfe_kinematics_create_ramped(base, 2.0 / 11.6, &kin);
    if (!st) st = flapfe_aero_create_blade_element(mo, NULL, &ae);
    /* the main job's damping: 2 % at its first two modes (22.93, 34.21 Hz) */
    flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
    if (!st) st = flapfe_rayleigh_from_ratios(22.93, 0.02, 34.21, 0.02, &io.rayleigh_mass,
                                              &io.rayleigh_stiff);
    if (!st) st = flapfe_integrator_create(mo, kin, ae, &io, &it);
    const double dt = 1.0 / (400 * 11.6);
    for (int k = 0; !st && k < 800; ++k) st = flapfe_integrator_step(it, dt);
    size_t passes = 0, renew = 0;
    double t0 = bench_now();
    for (int k = 0; !st && k < 400; ++k) {
      st = flapfe_integrator_step(it, dt);
      flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
      flapfe_integrator_step_stats(it, &ss);
      passes += ss.load_passes, renew += (size_t)ss.refactored;
    }
    const double ts = (bench_now() - t0) / 400;
    if (st) {
      fprintf(stderr, "bench_transient: %s\n", flapfe_last_error());
      return 1;
    }
    if (!g) t_lin = ts;
    printf("%12s | %10.5f %8.2f %10.2f %10.2f\n", g ? "von Karman" : "linear", ts, ts / t_lin,
           passes / 400.0, renew / 400.0);
    flapfe_integrator_free(it);
    flapfe_aero_free(ae);
    flapfe_kinematics_free(kin), flapfe_kinematics_free(base);
    flapfe_model_free(mo);
    flapfe_mesh_free(me);
  }
  printf("\nfast = default step, plain = re-combine + LU every step; bs = one dpbtrs of the\n"
         "effective matrix; max rel = tip w and root loads of fast vs plain after the same steps;\n"
         "aero = the fast step with blade-element aerodynamics (Dickinson fit, all terms).\n");
  return 0;
}
