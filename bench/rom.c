/*
 * bench/rom - the reduced-order integrator against the full-order one on the
 * insect wing (data/wings/insect_wing.txt, 2094 DOF) with blade-element air,
 * the main job's motion (flap 30 deg sin, pitch 30 deg leading by 90 deg,
 * ramped over two cycles, 2 % Rayleigh damping at the first two modes,
 * membrane stiffening), each at the coarsest setting of the step controller
 * that meets a peak-load tolerance at every frequency, against a converged
 * reference:
 *  - reference: the full order at ref_spc fixed steps per cycle (1600, four
 *    times the main job's 400), periodic to 1e-4;
 *  - for the full and the reduced order in turn, the controller settings
 *    step_rtol = rtols (coarsest first) are tried until one gives the peak
 *    root shear and bending moment (reactions, body axes) of the periodic
 *    cycle (run_periodic, 1e-3) within tol of the reference at every
 *    frequency: that is the integrator's setting, one for all frequencies;
 *  - full_s, rom_s: wall time of 1 s of flapping from rest at the steps per
 *    cycle that setting chose at that frequency; realtime_factor = simulated
 *    seconds per wall second of the reduced run;
 *  - peak_Fz_err_pct, peak_My_err_pct: the reduced run's peaks against the
 *    reference (the reduction's and the time step's errors together).
 * A second table: the steps per cycle each chose, the full order's errors,
 * and the full order at the main job's 400 fixed steps (time, errors) for
 * comparison.
 * With --geometry von-karman the same for the full order alone (the reduced
 * order is linear: its columns are nan): the step controller on the non-linear
 * plate against its own 1600-step reference; --damping mass puts the 2 % at
 * mode 1 in the mass-proportional part alone.
 * Usage: bench_rom [--tol T] [--freqs f1,f2,...] [--rtols r1,r2,...] [--ref-spc N]
 *                  [--geometry linear|von-karman] [--damping rayleigh|mass]
 *   (defaults 0.01; 3,4,5,7,9.07,11.6,13; 3e-3,1e-3,3e-4,1e-4,3e-5; 1600; linear;
 *   rayleigh)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <flapfe/flapfe.h>

#include "bench_util.h"

#define PI 3.14159265358979323846
#define MAXF 16

typedef struct setting {
  double rtol;  /* step_rtol, 0: fixed steps */
  size_t spc;   /* fixed steps per cycle, or the controller's start */
} setting;

typedef struct result {
  double peaks[2]; /* periodic Fz, My */
  size_t spc;      /* steps per cycle of the periodic cycle */
  double run_s;    /* 1 s of flapping from rest at spc */
} result;

typedef struct bench {
  const flapfe_mesh *mesh;
  double f1, f2;
  flapfe_geometry geometry; /* von Karman: the full order only (reduced.h refuses it) */
  int mass_damping;         /* 1: 2 % at mode 1 from the mass-proportional part alone */
} bench;

/* One integrator at one frequency: the periodic peaks with the setting, and
 * (timed != 0) 1 s of flapping from rest at the steps per cycle it chose. */
static int one(const bench *b, double f, int reduced, setting s, double ptol, int timed,
               result *out) {
  flapfe_model *mo = NULL;
  flapfe_aero *ae = NULL;
  flapfe_kinematics *base = NULL, *kin = NULL;
  flapfe_integrator *it = NULL;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), f, 30.0 * PI / 180.0, 0.0, 0.0,
                             30.0 * PI / 180.0, PI / 2, 0.0};
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  flapfe_model_options mopt = FLAPFE_MODEL_OPTIONS_INIT;
  mopt.geometry = b->geometry;
  memset(out, 0, sizeof *out);
  int st = flapfe_model_create(b->mesh, &mopt, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st)
    st = flapfe_model_setup_rotation(mo, b->geometry == FLAPFE_GEOMETRY_LINEAR
                                             ? FLAPFE_STIFFENING_MEMBRANE
                                             : FLAPFE_STIFFENING_NONE);
  if (!st) st = flapfe_aero_create_blade_element(mo, NULL, &ae);
  if (!st) st = flapfe_kinematics_create_harmonic(&h, &base);
  if (!st) st = flapfe_kinematics_create_ramped(base, 2.0 / f, &kin);
  if (!st)
    st = flapfe_rayleigh_from_ratios(b->f1, 0.02, b->f2, 0.02, &io.rayleigh_mass,
                                     &io.rayleigh_stiff);
  if (!st && b->mass_damping) io.rayleigh_mass = 4.0 * PI * b->f1 * 0.02, io.rayleigh_stiff = 0.0;
  if (!st)
    st = reduced ? flapfe_integrator_create_reduced(mo, kin, ae, &io, NULL, &it)
                 : flapfe_integrator_create(mo, kin, ae, &io, &it);
  if (!st) {
    flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
    flapfe_cycle_peaks pk = FLAPFE_CYCLE_PEAKS_INIT;
    po.period = 1.0 / f, po.steps_per_cycle = s.spc, po.tol = ptol, po.min_cycles = 4;
    po.max_cycles = 60, po.step_rtol = s.rtol;
    st = flapfe_integrator_run_periodic(it, &po, NULL, NULL, &pk);
    out->peaks[0] = pk.total[2], out->peaks[1] = pk.total[4], out->spc = pk.steps_per_cycle;
  }
  if (!st && timed) {
    flapfe_integrator_free(it);
    it = NULL;
    st = reduced ? flapfe_integrator_create_reduced(mo, kin, ae, &io, NULL, &it)
                 : flapfe_integrator_create(mo, kin, ae, &io, &it);
    const double t0 = bench_now();
    if (!st) st = flapfe_integrator_advance(it, 1.0, 1.0 / (f * (double)out->spc), NULL);
    out->run_s = bench_now() - t0;
  }
  flapfe_integrator_free(it);
  flapfe_kinematics_free(kin);
  flapfe_kinematics_free(base);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  return st;
}

static double err(const double a[2], const double ref[2], int k) {
  return (a[k] - ref[k]) / ref[k];
}

static int parse_list(const char *s, double *out, size_t max, size_t *n) {
  *n = 0;
  while (*s && *n < max) {
    char *end = NULL;
    out[*n] = strtod(s, &end);
    if (end == s || !(out[*n] > 0.0)) return -1;
    ++*n;
    s = end;
    if (*s == ',') ++s;
    else if (*s) return -1;
  }
  return *s ? -1 : 0;
}

static void usage(FILE *to) {
  fputs("usage: bench_rom [--tol T] [--freqs f1,f2,...] [--rtols r1,r2,...] [--ref-spc N]\n"
        "                 [--geometry linear|von-karman] [--damping rayleigh|mass]\n"
        "  --geometry   the plate (linear); von-karman: the full order only (the reduced\n"
        "               columns are nan: the reduced order is linear)\n"
        "  --damping    rayleigh (2 % at modes 1 and 2) or mass (2 % at mode 1) (rayleigh)\n"
        "  --tol T      peak root-load error allowed against the reference, a fraction (0.01)\n"
        "  --freqs      flapping frequencies [Hz] (3,4,5,7,9.07,11.6,13)\n"
        "  --rtols      step controller settings tried, coarsest first\n"
        "               (3e-3,1e-3,3e-4,1e-4,3e-5)\n"
        "  --ref-spc N  fixed steps per cycle of the full-order reference (1600)\n", to);
}

int main(int argc, char **argv) {
  double tol = 0.01, freqs[MAXF] = {3, 4, 5, 7, 9.07, 11.6, 13}, rtols[MAXF] = {3e-3, 1e-3, 3e-4,
                                                                                 1e-4, 3e-5};
  size_t nf = 7, nr = 5, ref_spc = 1600;
  flapfe_geometry geometry = FLAPFE_GEOMETRY_LINEAR;
  int mass_damping = 0;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--help")) {
      usage(stdout);
      return 0;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "bench_rom: %s needs a value\n", argv[i]);
      usage(stderr);
      return 2;
    }
    const char *o = argv[i], *v = argv[++i];
    int bad = 0;
    if (!strcmp(o, "--tol")) bad = !((tol = atof(v)) > 0.0 && tol < 1.0);
    else if (!strcmp(o, "--freqs")) bad = parse_list(v, freqs, MAXF, &nf) || !nf;
    else if (!strcmp(o, "--rtols")) bad = parse_list(v, rtols, MAXF, &nr) || !nr;
    else if (!strcmp(o, "--ref-spc")) bad = !((ref_spc = (size_t)atol(v)) >= 100);
    else if (!strcmp(o, "--geometry")) {
      if (!strcmp(v, "linear")) geometry = FLAPFE_GEOMETRY_LINEAR;
      else if (!strcmp(v, "von-karman")) geometry = FLAPFE_GEOMETRY_VON_KARMAN;
      else bad = 1;
    } else if (!strcmp(o, "--damping")) {
      if (!strcmp(v, "rayleigh")) mass_damping = 0;
      else if (!strcmp(v, "mass")) mass_damping = 1;
      else bad = 1;
    }
    else bad = 1;
    if (bad) {
      fprintf(stderr, "bench_rom: bad option %s %s\n", o, v);
      usage(stderr);
      return 2;
    }
  }
  flapfe_mesh *mesh = NULL;
  flapfe_model *mo = NULL;
  flapfe_modal *md = NULL;
  bench b = {NULL, 0, 0, geometry, mass_damping};
  int st = flapfe_wing_read(FLAPFE_DATA_DIR "/wings/insect_wing.txt", 1, NULL, 0, &mesh, NULL);
  if (!st) st = flapfe_model_create(mesh, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_modal_create(mo, NULL, &md);
  if (!st) st = flapfe_modal_solve(md);
  if (!st) st = flapfe_modal_frequency(md, 0, &b.f1);
  if (!st) st = flapfe_modal_frequency(md, 1, &b.f2);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  b.mesh = mesh;
  result ref[MAXF], full[MAXF], rom[MAXF], f400[MAXF];
  for (size_t k = 0; k < nf && !st; ++k) {
    st = one(&b, freqs[k], 0, (setting){0.0, ref_spc}, 1e-4, 0, &ref[k]);
    if (!st) st = one(&b, freqs[k], 0, (setting){0.0, 400}, 1e-3, 1, &f400[k]);
  }
  /* each integrator's coarsest setting meeting tol at every frequency */
  double chosen[2] = {0, 0};
  const int orders = geometry == FLAPFE_GEOMETRY_LINEAR ? 2 : 1;
  for (size_t k = 0; k < nf; ++k) rom[k] = (result){{NAN, NAN}, 0, NAN};
  for (int red = 0; red < orders && !st; ++red) {
    result *res = red ? rom : full;
    for (size_t j = 0; j < nr && !st && chosen[red] == 0.0; ++j) {
      double worst = 0.0;
      for (size_t k = 0; k < nf && !st; ++k) {
        st = one(&b, freqs[k], red, (setting){rtols[j], 50}, 1e-3, 0, &res[k]);
        for (int c = 0; c < 2 && !st; ++c) worst = fmax(worst, fabs(err(res[k].peaks, ref[k].peaks, c)));
      }
      fprintf(stderr, "bench_rom: %s, step_rtol %g: worst peak error %.3f %%\n",
              red ? "reduced" : "full", rtols[j], 100 * worst);
      if (!st && worst <= tol) chosen[red] = rtols[j];
    }
    if (!st && chosen[red] == 0.0) {
      fprintf(stderr, "bench_rom: the %s order meets tol %g at none of the settings\n",
              red ? "reduced" : "full", tol);
      flapfe_mesh_free(mesh);
      return 1;
    }
    for (size_t k = 0; k < nf && !st; ++k) { /* timed at the chosen setting */
      st = one(&b, freqs[k], red, (setting){chosen[red], 50}, 1e-3, 1, &res[k]);
      if (st)
        fprintf(stderr, "bench_rom: %s, step_rtol %g, %g Hz, timed run: %s\n",
                red ? "reduced" : "full", chosen[red], freqs[k], flapfe_last_error());
    }
  }
  if (st) {
    fprintf(stderr, "bench_rom: %s\n", flapfe_last_error());
    flapfe_mesh_free(mesh);
    return 1;
  }
  printf("freq_hz,full_s,rom_s,realtime_factor,peak_Fz_err_pct,peak_My_err_pct\n");
  for (size_t k = 0; k < nf; ++k)
    printf("%g,%.4f,%.5f,%.1f,%.3f,%.3f\n", freqs[k], full[k].run_s, rom[k].run_s,
           1.0 / rom[k].run_s, 100 * err(rom[k].peaks, ref[k].peaks, 0),
           100 * err(rom[k].peaks, ref[k].peaks, 1));
  printf("\n# libflapfe %s, insect wing (2094 DOF), %s plate, %s damping, blade-element air, "
         "1 s of flapping from rest; tol %g against the full order at %zu steps per cycle; "
         "step_rtol: full %g, reduced %g\n", flapfe_version_string(),
         geometry == FLAPFE_GEOMETRY_LINEAR ? "linear" : "von Karman",
         mass_damping ? "mass-proportional" : "Rayleigh", tol, ref_spc, chosen[0], chosen[1]);
  printf("freq_hz,full_spc,rom_spc,full_Fz_err_pct,full_My_err_pct,full400_s,full400_Fz_err_pct,"
         "full400_My_err_pct,ref_peak_Fz,ref_peak_My\n");
  for (size_t k = 0; k < nf; ++k)
    printf("%g,%zu,%zu,%.3f,%.3f,%.4f,%.3f,%.3f,%.6g,%.6g\n", freqs[k], full[k].spc, rom[k].spc,
           100 * err(full[k].peaks, ref[k].peaks, 0), 100 * err(full[k].peaks, ref[k].peaks, 1),
           f400[k].run_s, 100 * err(f400[k].peaks, ref[k].peaks, 0),
           100 * err(f400[k].peaks, ref[k].peaks, 1), ref[k].peaks[0], ref[k].peaks[1]);
  flapfe_mesh_free(mesh);
  return 0;
}
