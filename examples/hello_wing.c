/*
 * hello_wing - the shortest useful host (doc/guide.md): the paper's insect
 * wing as a von Karman plate (large deflections, the main job's plate), its
 * first four modes, and four cycles of flapping at 10 Hz in air with the peak
 * root shear force and bending moment of the last cycle and whether the run
 * stayed in the plate model's range.
 *
 * Usage: hello_wing [--wing FILE]
 *   --wing FILE  a wing grid file (default: the insect wing of the source tree;
 *                installed: $(pkg-config --variable=wingsdir flapfe)/insect_wing.txt);
 *                a bare FILE (the 0.8 form) is taken too
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <flapfe/flapfe.h>

#ifndef FLAPFE_DATA_DIR
#define FLAPFE_DATA_DIR "."
#endif

int main(int argc, char **argv) {
  if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    printf("usage: hello_wing [--wing FILE]\n"
           "  --wing FILE  a wing grid file (%s/wings/insect_wing.txt)\n", FLAPFE_DATA_DIR);
    return 0;
  }
  const char *path = FLAPFE_DATA_DIR "/wings/insect_wing.txt";
  if (argc == 3 && !strcmp(argv[1], "--wing")) path = argv[2];
  else if (argc == 2 && strncmp(argv[1], "--", 2)) path = argv[1];
  else if (argc != 1) {
    fprintf(stderr, "hello_wing: bad argument %s (--help for the options)\n", argv[1]);
    return 2;
  }
  const double f = 10.0, pi = 3.14159265358979323846;
  flapfe_mesh *mesh = NULL;
  flapfe_model *model = NULL;
  flapfe_modal *modal = NULL;
  flapfe_kinematics *flap = NULL, *ramped = NULL;
  flapfe_aero *air = NULL;
  flapfe_integrator *integ = NULL;
  flapfe_modal_options mopt = FLAPFE_MODAL_OPTIONS_INIT;
  mopt.n_modes = 4;
  /* flap +-30 deg, pitch +-30 deg a quarter cycle ahead, eased in over two cycles */
  flapfe_harmonic h = FLAPFE_HARMONIC_INIT;
  h.frequency = f, h.theta_amp = 30 * pi / 180, h.beta_amp = 30 * pi / 180, h.beta_phase = pi / 2;
  flapfe_integrator_options iopt = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  flapfe_model_options mo = FLAPFE_MODEL_OPTIONS_INIT;
  mo.geometry = FLAPFE_GEOMETRY_VON_KARMAN; /* FLAPFE_GEOMETRY_LINEAR: small deflections */
  int st = flapfe_wing_read(path, 1, NULL, 0, &mesh, NULL);
  if (!st) st = flapfe_model_create(mesh, &mo, &model);
  if (!st) st = flapfe_model_assemble(model);
  if (!st) st = flapfe_modal_create(model, &mopt, &modal);
  if (!st) st = flapfe_modal_solve(modal);
  for (size_t k = 0; k < 4 && !st; ++k) {
    double hz;
    st = flapfe_modal_frequency(modal, k, &hz);
    if (!st) printf("mode %zu: %8.2f Hz\n", k + 1, hz);
  }
  double f1 = 0, f2 = 0; /* 2 % damping at the first two modes */
  if (!st) st = flapfe_modal_frequency(modal, 0, &f1);
  if (!st) st = flapfe_modal_frequency(modal, 1, &f2);
  if (!st) st = flapfe_rayleigh_from_ratios(f1, 0.02, f2, 0.02, &iopt.rayleigh_mass, &iopt.rayleigh_stiff);
  /* von Karman: the stiffening comes from the plate's own in-plane field */
  if (!st) st = flapfe_model_setup_rotation(model, FLAPFE_STIFFENING_NONE);
  if (!st) st = flapfe_kinematics_create_harmonic(&h, &flap);
  if (!st) st = flapfe_kinematics_create_ramped(flap, 2.0 / f, &ramped);
  if (!st) st = flapfe_aero_create_blade_element(model, NULL, &air); /* air at 1.225 kg/m^3 */
  if (!st) st = flapfe_integrator_create(model, ramped, air, &iopt, &integ);
  double peak_fz = 0, peak_my = 0; /* over the fourth cycle, 200 steps a cycle */
  for (int s = 1; s <= 4 * 200 && !st; ++s) {
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    st = flapfe_integrator_step(integ, 1.0 / (200 * f));
    if (!st) st = flapfe_integrator_root_loads(integ, NULL, &L); /* about the flap hinge */
    if (!st && s > 3 * 200)
      peak_fz = fmax(peak_fz, fabs(L.total[2])), peak_my = fmax(peak_my, fabs(L.total[4]));
  }
  flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT; /* the run's range of validity */
  if (!st) st = flapfe_integrator_step_stats(integ, &ss);
  if (!st) printf("cycle 4 at %g Hz: peak root shear Fz %.4f N, bending moment My %.5f N m\n"
                  "largest slope %.3f rad: %s the von Karman plate's 1 %% range (%.2f rad)\n", f,
                  peak_fz, peak_my, ss.max_slope, ss.model_range_exceeded ? "beyond" : "within",
                  FLAPFE_VONKARMAN_SLOPE);
  else fprintf(stderr, "hello_wing: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
  flapfe_integrator_free(integ);
  flapfe_aero_free(air);
  flapfe_kinematics_free(ramped);
  flapfe_kinematics_free(flap);
  flapfe_modal_free(modal);
  flapfe_model_free(model);
  flapfe_mesh_free(mesh);
  return st ? 1 : 0;
}
