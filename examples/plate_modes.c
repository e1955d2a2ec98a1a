/*
 * plate_modes - natural frequencies of a cantilever plate (paper, first test
 * case, Tables 1-2).
 *
 * With no arguments: the Table 1 plate (1 m x 0.5 m x 2.5 mm, E 70 GPa,
 * nu 0.3, rho 3000 kg/m^3, clamped on x = 0) on a 16 x 8 mesh; prints mode,
 * character, frequency, the paper's Table 2 ("present", ANSYS) and the
 * thin-plate reference, and writes the VTK mode shapes to
 * results/plate_modes/modes.vtk (--out DIR to change).
 *
 * Options: --length L --width B --thickness H --E E --nu NU --rho RHO
 *          --nx NX --ny NY --modes K --clamp x0|none --out DIR --csv
 * With --csv, standard output is exactly "mode,freq_hz,kind" and one row per
 * mode. --help prints the options; a bad option is named on standard error,
 * status 2.
 */
#define _POSIX_C_SOURCE 200809L
#include "example_util.h"

static void usage(FILE *f, const plate_args *d) {
  fputs("usage: plate_modes [plate options]\n"
        "Natural frequencies and mode shapes of a rectangular plate; with no options the\n"
        "paper's Table 1 plate, against the published tables, with VTK and plots.\n", f);
  ex_plate_help(f, d);
}

int main(int argc, char **argv) {
  plate_args a = plate_args_default(16, 8, 5, "results/plate_modes");
  if (ex_wants_help(argc, argv)) {
    usage(stdout, &a);
    return 0;
  }
  /* The paper's run is the default; --out alone keeps it. */
  const int defaults = argc == 1 || (argc == 3 && !strcmp(argv[1], "--out"));
  for (int i = 1; i < argc; ++i)
    if (plate_arg(argc, argv, &i, &a) != 1) return ex_bad("plate_modes", argc, argv, i);
  flapfe_model *model = plate_model(&a);
  if (!model) return 1;
  flapfe_modal *modal = NULL;
  flapfe_modal_options mo = FLAPFE_MODAL_OPTIONS_INIT;
  mo.n_modes = (size_t)a.modes;
  int st = flapfe_modal_create(model, &mo, &modal);
  if (!st) st = flapfe_modal_solve(modal);
  if (st) {
    fprintf(stderr, "plate_modes: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
    return 1;
  }
  /* Paper Table 2 and the thin-plate reference (shared/reference/README.md
   * section 1), listed for the Table 1 plate only. */
  static const double paper[5] = {2.004, 8.641, 12.517, 28.142, 4.584};
  static const double ansys[5] = {2.0034, 8.6267, 12.781, 28.494, 4.5811};
  static const double thin[5] = {2.0003, 8.6088, 12.4659, 28.0202, 34.9831};
  if (a.csv) puts("mode,freq_hz,kind");
  else
    printf("Cantilever plate %g x %g x %g m, E %g Pa, nu %g, rho %g kg/m^3, "
           "mesh %ld x %ld, %zu DOF\n\n%-4s %-22s %11s %9s %9s %10s %8s\n",
           a.L, a.B, a.H, a.E, a.nu, a.rho, a.nx, a.ny,
           flapfe_model_dof_count(model), "mode", "character", "f [Hz]",
           "paper", "ANSYS", "thin-plate", "err %");
  for (size_t i = 0; i < flapfe_modal_count(modal); ++i) {
    double f;
    flapfe_mode_kind k;
    size_t order = 0;
    flapfe_modal_frequency(modal, i, &f);
    flapfe_modal_kind(modal, i, &k, &order);
    if (a.csv) {
      printf("%zu,%.10g,%s\n", i + 1, f, flapfe_mode_kind_name(k));
      continue;
    }
    char ch[64];
    snprintf(ch, sizeof ch, "%zu%s %s", order,
             order == 1 ? "st" : order == 2 ? "nd" : order == 3 ? "rd" : "th",
             flapfe_mode_kind_name(k));
    if (defaults && i < 5)
      printf("%-4zu %-22s %11.5f %9.4f %9.4f %10.4f %+8.3f\n", i + 1, ch, f,
             paper[i], ansys[i], thin[i], 100.0 * (f / thin[i] - 1.0));
    else
      printf("%-4zu %-22s %11.5f\n", i + 1, ch, f);
  }
  if (!a.csv) {
    if (defaults) {
      double f5 = 0.0;
      flapfe_mode_kind k5;
      flapfe_modal_frequency(modal, 4, &f5);
      size_t o5 = 0;
      flapfe_modal_kind(modal, 4, &k5, &o5);
      printf("\nThe paper's fifth row (4.584 Hz) matches no mode of this plate: no\n"
             "frequency lies between the 1st bending (%.3f Hz) and 1st torsion "
             "(%.3f Hz).\nThe real fifth mode is mode %zu of its kind, %s, at %.3f Hz "
             "(thin-plate reference: 3rd spanwise bending, 34.983 Hz).\n",
             paper[0], paper[1], o5, flapfe_mode_kind_name(k5), f5);
    }
    char path[1100];
    if (ex_mkdirs(a.out) == 0 &&
        snprintf(path, sizeof path, "%s/modes.vtk", a.out) < (int)sizeof path &&
        flapfe_modal_write_vtk(modal, path) == FLAPFE_OK) {
      printf("\nMode shapes written to %s\n", path);
    } else {
      fprintf(stderr, "plate_modes: could not write VTK to %s: %s\n", a.out,
              flapfe_last_error());
      st = FLAPFE_EIO; /* an example that cannot write its results fails */
    }
  }
  flapfe_modal_free(modal);
  flapfe_model_free(model);
  return st ? 1 : 0;
}
