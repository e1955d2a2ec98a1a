/*
 * bench/rom - the reduced-order integrator against the full-order one on the
 * insect wing (data/wings/insect_wing.txt, 2094 DOF) with blade-element air,
 * the main job's motion (flap 30 deg sin, pitch 30 deg leading by 90 deg,
 * ramped over two cycles, 2 % Rayleigh damping at the first two modes,
 * membrane stiffening), in the same run:
 *  - full_s, rom_s: wall time of 1 s of flapping (f cycles) from rest;
 *  - realtime_factor: simulated seconds per wall second of the reduced run;
 *  - peak_Fz_err_pct, peak_My_err_pct: the peak root shear and bending moment
 *    (reactions, body axes) of the periodic cycle (run_periodic, 0.5 %),
 *    reduced against full, in percent of the full-order peak.
 * The full-order run takes 400 steps per cycle (the main job's); the reduced
 * one rom_spc (default 50: its basis holds no stiff shape that would need
 * more). A second table gives the reduced run at 400 steps too (its error
 * then is the reduction's alone), the basis, the set-up times, the load
 * passes per step and the error control's largest eta.
 * Usage: bench_rom [rom_spc] [freq ...]   (default 50 9.07 11.6)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <flapfe/flapfe.h>

#include "bench_util.h"

#define PI 3.14159265358979323846

typedef struct run {
  double setup_s, run_s, peaks[2];
  size_t passes;
  flapfe_reduced_report rep;
} run;

static int one(const flapfe_mesh *mesh, double f, size_t spc, int reduced, double f1, double f2,
               run *out) {
  flapfe_model *mo = NULL;
  flapfe_aero *ae = NULL;
  flapfe_kinematics *base = NULL, *kin = NULL;
  flapfe_integrator *it = NULL;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), f, 30.0 * PI / 180.0, 0.0, 0.0, 30.0 * PI / 180.0, PI / 2, 0.0};
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  memset(out, 0, sizeof *out);
  int st = flapfe_model_create(mesh, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
  if (!st) st = flapfe_aero_create_blade_element(mo, NULL, &ae);
  if (!st) st = flapfe_kinematics_create_harmonic(&h, &base);
  if (!st) st = flapfe_kinematics_create_ramped(base, 2.0 / f, &kin);
  if (!st) st = flapfe_rayleigh_from_ratios(f1, 0.02, f2, 0.02, &io.rayleigh_mass, &io.rayleigh_stiff);
  for (int pass = 0; pass < 2 && !st; ++pass) {
    /* pass 0: 1 s of flapping from rest, timed; pass 1: the periodic cycle */
    double t0 = bench_now();
    st = reduced ? flapfe_integrator_create_reduced(mo, kin, ae, &io, NULL, &it)
                 : flapfe_integrator_create(mo, kin, ae, &io, &it);
    if (pass == 0) out->setup_s = bench_now() - t0;
    if (!st && pass == 0) {
      const long steps = lround(f * (double)spc);
      t0 = bench_now();
      for (long s = 0; s < steps && !st; ++s) {
        st = flapfe_integrator_step(it, 1.0 / (f * (double)spc));
        flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
        if (!st) st = flapfe_integrator_step_stats(it, &ss);
        out->passes += ss.load_passes;
      }
      out->run_s = bench_now() - t0;
      out->passes = (size_t)lround((double)out->passes / (double)steps);
    }
    if (!st && pass == 1) {
      flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
      flapfe_cycle_peaks pk = FLAPFE_CYCLE_PEAKS_INIT;
      po.period = 1.0 / f, po.steps_per_cycle = spc, po.tol = 5e-3, po.min_cycles = 4;
      st = flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk);
      out->peaks[0] = pk.total[2], out->peaks[1] = pk.total[4];
      if (!st && reduced) st = flapfe_integrator_reduced_residual(it, NULL, NULL, 0);
      if (!st && reduced) st = flapfe_integrator_reduced_report(it, &out->rep);
    }
    flapfe_integrator_free(it);
    it = NULL;
  }
  flapfe_kinematics_free(kin);
  flapfe_kinematics_free(base);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  return st;
}

int main(int argc, char **argv) {
  const size_t spc = 400;
  size_t rspc = 50;
  double freqs[16] = {9.07, 11.6};
  size_t nf = 2;
  if (argc > 1) {
    rspc = (size_t)atol(argv[1]);
    if (rspc < 20 || rspc > 4000) {
      fputs("usage: bench_rom [rom_spc 20..4000] [freq ...]\n", stderr);
      return 2;
    }
  }
  if (argc > 2) {
    nf = 0;
    for (int k = 2; k < argc && nf < 16; ++k) {
      freqs[nf] = atof(argv[k]);
      if (!(freqs[nf] > 0.0 && freqs[nf] < 100.0)) {
        fputs("bench_rom: a frequency must be in (0, 100) Hz\n", stderr);
        return 2;
      }
      ++nf;
    }
  }
  flapfe_mesh *mesh = NULL;
  flapfe_model *mo = NULL;
  flapfe_modal *md = NULL;
  double f1 = 0, f2 = 0;
  int st = flapfe_wing_read(FLAPFE_DATA_DIR "/wings/insect_wing.txt", 1, NULL, 0, &mesh, NULL);
  if (!st) st = flapfe_model_create(mesh, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_modal_create(mo, NULL, &md);
  if (!st) st = flapfe_modal_solve(md);
  if (!st) st = flapfe_modal_frequency(md, 0, &f1);
  if (!st) st = flapfe_modal_frequency(md, 1, &f2);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  if (st) {
    fprintf(stderr, "bench_rom: %s\n", flapfe_last_error());
    return 1;
  }
  run full[16], rom[16], same[16];
  for (size_t k = 0; k < nf; ++k) {
    if (one(mesh, freqs[k], spc, 0, f1, f2, &full[k]) ||
        one(mesh, freqs[k], rspc, 1, f1, f2, &rom[k]) ||
        one(mesh, freqs[k], spc, 1, f1, f2, &same[k])) {
      fprintf(stderr, "bench_rom: %s\n", flapfe_last_error());
      flapfe_mesh_free(mesh);
      return 1;
    }
  }
#define ERR(a, b) (100.0 * ((a) - (b)) / (b))
  printf("freq_hz,full_s,rom_s,realtime_factor,peak_Fz_err_pct,peak_My_err_pct\n");
  for (size_t k = 0; k < nf; ++k)
    printf("%g,%.4f,%.5f,%.1f,%.3f,%.3f\n", freqs[k], full[k].run_s, rom[k].run_s,
           1.0 / rom[k].run_s, ERR(rom[k].peaks[0], full[k].peaks[0]),
           ERR(rom[k].peaks[1], full[k].peaks[1]));
  printf("\n# libflapfe %s, insect wing (2094 DOF), blade-element air, 1 s of flapping from "
         "rest; full order %zu steps per cycle, reduced %zu\n", flapfe_version_string(), spc, rspc);
  printf("freq_hz,speedup,rom400_s,rom400_Fz_err_pct,rom400_My_err_pct,basis,modes,corrections,"
         "basis_max_hz,full_setup_s,rom_setup_s,full_passes,rom_passes,full_peak_Fz,"
         "full_peak_My,max_eta\n");
  for (size_t k = 0; k < nf; ++k)
    printf("%g,%.1f,%.4f,%.4f,%.4f,%zu,%zu,%zu,%.0f,%.3f,%.3f,%zu,%zu,%.6g,%.6g,%.2e\n",
           freqs[k], full[k].run_s / rom[k].run_s, same[k].run_s,
           ERR(same[k].peaks[0], full[k].peaks[0]), ERR(same[k].peaks[1], full[k].peaks[1]),
           rom[k].rep.size, rom[k].rep.modes, rom[k].rep.corrections, rom[k].rep.max_hz,
           full[k].setup_s, rom[k].setup_s, full[k].passes, rom[k].passes, full[k].peaks[0],
           full[k].peaks[1], rom[k].rep.max_eta);
  flapfe_mesh_free(mesh);
  return 0;
}
