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
 * mode. A bad option prints usage to standard error and exits with status 2.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <flapfe/flapfe.h>

typedef struct args {
  double L, B, H, E, nu, rho;
  long nx, ny, modes;
  int clamp, csv;
  const char *out;
} args;

static void usage(void) {
  fputs("usage: plate_modes [--length L] [--width B] [--thickness H] [--E E]\n"
        "                   [--nu NU] [--rho RHO] [--nx NX] [--ny NY]\n"
        "                   [--modes K] [--clamp x0|none] [--out DIR] [--csv]\n",
        stderr);
}

static int num(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return errno == 0 && end != s && *end == '\0' && isfinite(*v);
}

static int parse(int argc, char **argv, args *a) {
  for (int i = 1; i < argc; ++i) {
    const char *o = argv[i];
    if (!strcmp(o, "--csv")) {
      a->csv = 1;
      continue;
    }
    if (i + 1 >= argc) return 0;
    const char *v = argv[++i];
    double d;
    if (!strcmp(o, "--clamp")) {
      if (!strcmp(v, "x0")) a->clamp = 1;
      else if (!strcmp(v, "none")) a->clamp = 0;
      else return 0;
    } else if (!strcmp(o, "--out")) {
      a->out = v;
    } else if (!num(v, &d)) {
      return 0;
    } else if (!strcmp(o, "--length")) a->L = d;
    else if (!strcmp(o, "--width")) a->B = d;
    else if (!strcmp(o, "--thickness")) a->H = d;
    else if (!strcmp(o, "--E")) a->E = d;
    else if (!strcmp(o, "--nu")) a->nu = d;
    else if (!strcmp(o, "--rho")) a->rho = d;
    else if (!strcmp(o, "--nx") || !strcmp(o, "--ny") || !strcmp(o, "--modes")) {
      if (d != floor(d) || d < 1 || d > 100000) return 0;
      if (!strcmp(o, "--nx")) a->nx = (long)d;
      else if (!strcmp(o, "--ny")) a->ny = (long)d;
      else a->modes = (long)d;
    } else return 0;
  }
  return a->L > 0 && a->B > 0 && a->H > 0 && a->E > 0 && a->rho > 0;
}

static int mkdirs(const char *path) {
  char buf[1024];
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof buf) return -1;
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; ++i)
    if (buf[i] == '/' || buf[i] == '\0') {
      const char c = buf[i];
      buf[i] = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
      buf[i] = c;
    }
  return 0;
}

int main(int argc, char **argv) {
  args a = {1.0, 0.5, 0.0025, 70e9, 0.3, 3000.0, 16, 8, 5, 1, 0,
            "results/plate_modes"};
  const int defaults = argc == 1;
  if (!parse(argc, argv, &a)) {
    usage();
    return 2;
  }
  double *x = malloc((size_t)(a.nx + 1) * sizeof *x);
  double *y = malloc((size_t)(a.ny + 1) * sizeof *y);
  if (!x || !y) return 1;
  for (long i = 0; i <= a.nx; ++i) x[i] = a.L * (double)i / (double)a.nx;
  for (long j = 0; j <= a.ny; ++j) y[j] = a.B * (double)j / (double)a.ny;
  flapfe_material *mat = NULL;
  flapfe_mesh *mesh = NULL;
  flapfe_model *model = NULL;
  flapfe_modal *modal = NULL;
  flapfe_modal_options mo = FLAPFE_MODAL_OPTIONS_INIT;
  mo.n_modes = (size_t)a.modes;
  int st = flapfe_material_create_isotropic(a.E, a.nu, a.rho, &mat);
  if (!st) st = flapfe_mesh_create_grid(x, (size_t)a.nx + 1, y, (size_t)a.ny + 1, NULL, &mesh);
  if (!st) st = flapfe_mesh_set_section(mesh, FLAPFE_ALL_ELEMENTS, mat, a.H, 0.0);
  if (!st && a.clamp) st = flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0.0, 1e-9 * a.L, NULL);
  if (!st) st = flapfe_model_create(mesh, NULL, &model);
  if (!st) st = flapfe_model_assemble(model);
  if (!st) st = flapfe_modal_create(model, &mo, &modal);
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
      flapfe_modal_kind(modal, 4, &k5, NULL);
      printf("\nThe paper's fifth row (4.584 Hz) matches no mode of this plate: no\n"
             "frequency lies between the 1st bending (%.3f Hz) and 1st torsion "
             "(%.3f Hz).\nThe real fifth mode is the %s mode at %.3f Hz "
             "(thin-plate reference 34.983 Hz).\n",
             paper[0], paper[1], flapfe_mode_kind_name(k5), f5);
    }
    char path[1100];
    if (mkdirs(a.out) == 0 &&
        snprintf(path, sizeof path, "%s/modes.vtk", a.out) < (int)sizeof path &&
        flapfe_modal_write_vtk(modal, path) == FLAPFE_OK)
      printf("\nMode shapes written to %s\n", path);
    else
      fprintf(stderr, "plate_modes: could not write VTK to %s: %s\n", a.out,
              flapfe_last_error());
  }
  flapfe_modal_free(modal);
  flapfe_model_free(model);
  flapfe_mesh_free(mesh);
  flapfe_material_free(mat);
  free(x);
  free(y);
  return 0;
}
