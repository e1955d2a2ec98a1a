/*
 * rotating_plate - frequencies of a cantilever plate rotating about an axis
 * through its root (paper Figs. 4-5).
 *
 * With no arguments: the Table 1 plate (16 x 8 mesh) rotating about its
 * chordwise axis y (the paper's flapping axis), 0..30 rad/s; first and second
 * frequency with dynamic stiffening (the paper's strip foreshortening, and
 * the consistent membrane prestress) and without. Writes
 * results/rotating_plate/rotating_plate.csv and, with gnuplot, figs4_5.png.
 * Without stiffening the first mode softens to zero frequency (divergence)
 * near Omega = 12.6 rad/s, the plate's first frequency; with it, both rise.
 *
 * Options: the plate options of plate_modes (--length --width --thickness --E
 * --nu --rho --nx --ny --modes --clamp --out) and --axis y|z,
 * --stiffening none|strip|membrane, --omega W1,W2,..., --csv. With --csv,
 * standard output is exactly "omega_rad_s,mode,freq_hz" and one row per
 * speed and mode, modes ascending at each speed. --help prints the options;
 * a bad option is named on standard error, status 2.
 */
#define _POSIX_C_SOURCE 200809L
#include "example_util.h"

static void usage(FILE *f, const plate_args *d) {
  fputs("usage: rotating_plate [plate options] [--axis y|z]\n"
        "                      [--stiffening none|strip|membrane] [--omega W1,W2,...]\n"
        "Frequencies of the plate spinning about an axis through its root; with no\n"
        "options the paper's Table 2 and the rotating-beam tables.\n"
        "  --axis y|z         spin axis: y (chordwise, bending in the plane of rotation)\n"
        "                     or z (normal to the plate) (y)\n"
        "  --stiffening S     none, strip (the paper's) or membrane (strip)\n"
        "  --omega W1,...     spin rates [rad/s] (0, 1, ..., 30)\n", f);
  ex_plate_help(f, d);
}

enum { MAXW = 1024 };

static int parse_list(const char *s, double *w, size_t *n) {
  char buf[8192];
  if (strlen(s) >= sizeof buf) return 0;
  strcpy(buf, s);
  *n = 0;
  /* strict: no empty item ("1,,2", a trailing comma) is skipped silently */
  const size_t len = strlen(buf);
  if (len == 0 || buf[0] == ',' || buf[len - 1] == ',' || strstr(buf, ",,")) return 0;
  for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
    if (*n >= MAXW || !ex_number(tok, &w[*n]) || w[*n] < 0) return 0;
    ++*n;
  }
  return *n > 0;
}

int main(int argc, char **argv) {
  plate_args a = plate_args_default(16, 8, 2, "results/rotating_plate");
  double axis[3] = {0, 1, 0}, w[MAXW];
  size_t nw = 0;
  int stiff = FLAPFE_STIFFENING_STRIP;
  /* The paper's run is the default; --out alone keeps it. */
  if (ex_wants_help(argc, argv)) {
    usage(stdout, &a);
    return 0;
  }
  const int defaults = argc == 1 || (argc == 3 && !strcmp(argv[1], "--out"));
  for (int i = 1; i < argc; ++i) {
    const int r = plate_arg(argc, argv, &i, &a);
    if (r == 1) continue;
    if (r < 0 || i + 1 >= argc) return ex_bad("rotating_plate", argc, argv, i);
    const char *o = argv[i], *v = argv[++i];
    if (!strcmp(o, "--axis") && !strcmp(v, "y")) axis[1] = 1, axis[2] = 0;
    else if (!strcmp(o, "--axis") && !strcmp(v, "z")) axis[1] = 0, axis[2] = 1;
    else if (!strcmp(o, "--stiffening") && !strcmp(v, "none")) stiff = FLAPFE_STIFFENING_NONE;
    else if (!strcmp(o, "--stiffening") && !strcmp(v, "strip")) stiff = FLAPFE_STIFFENING_STRIP;
    else if (!strcmp(o, "--stiffening") && !strcmp(v, "membrane")) stiff = FLAPFE_STIFFENING_MEMBRANE;
    else if (!strcmp(o, "--omega") && parse_list(v, w, &nw)) continue;
    else return ex_bad("rotating_plate", argc, argv, i - 1);
  }
  if (nw == 0)
    for (nw = 0; nw <= 30; ++nw) w[nw] = (double)nw;
  flapfe_model *model = plate_model(&a);
  if (!model) return 1;
  flapfe_modal_options mo = FLAPFE_MODAL_OPTIONS_INIT;
  mo.n_modes = (size_t)a.modes;
  flapfe_modal *md = NULL;
  int st = flapfe_modal_create(model, &mo, &md);
  const size_t k = (size_t)a.modes;
  if (!defaults) {
    /* Script mode: one stiffening method, modes ascending at each speed. */
    if (!st) st = flapfe_model_setup_rotation(model, (flapfe_stiffening)stiff);
    if (a.csv && !st) puts("omega_rad_s,mode,freq_hz");
    for (size_t s = 0; s < nw && !st; ++s) {
      flapfe_rigid_state state;
      memset(&state, 0, sizeof state);
      for (int d = 0; d < 3; ++d) state.omega[d] = w[s] * axis[d];
      if ((st = flapfe_modal_solve_rotating_at(md, &state))) break; /* the model is only read */
      for (size_t i = 0; i < k; ++i) {
        double f;
        flapfe_modal_frequency(md, i, &f);
        if (a.csv) printf("%.10g,%zu,%.10g\n", w[s], i + 1, f);
        else printf("omega %8.3f rad/s  mode %zu  %10.5f Hz\n", w[s], i + 1, f);
      }
    }
  } else {
    /* Figs. 4-5: tracked first and second frequency, three methods. */
    static const int method[3] = {FLAPFE_STIFFENING_STRIP, FLAPFE_STIFFENING_MEMBRANE,
                                  FLAPFE_STIFFENING_NONE};
    double *f = malloc(3 * nw * k * sizeof *f);
    if (!f) return 1;
    for (int m = 0; m < 3 && !st; ++m)
      if (!(st = flapfe_model_setup_rotation(model, (flapfe_stiffening)method[m])))
        st = flapfe_modal_sweep(md, model, axis, w, nw, f + (size_t)m * nw * k);
    char path[1200];
    FILE *csv = NULL;
    if (!st && ex_mkdirs(a.out) == 0) {
      snprintf(path, sizeof path, "%s/rotating_plate.csv", a.out);
      csv = fopen(path, "w");
    }
    if (!st && csv) {
      fputs("omega_rad_s,mode,freq_strip_hz,freq_membrane_hz,freq_none_hz\n", csv);
      for (size_t s = 0; s < nw; ++s)
        for (size_t i = 0; i < k; ++i)
          fprintf(csv, "%.10g,%zu,%.10g,%.10g,%.10g\n", w[s], i + 1, f[s * k + i],
                  f[nw * k + s * k + i], f[2 * nw * k + s * k + i]);
      fclose(csv);
      /* Wide table for the plot: omega, then f_i for strip, membrane, none. */
      char dat[1200];
      snprintf(dat, sizeof dat, "%s/figs4_5.dat", a.out);
      FILE *fd = fopen(dat, "w");
      for (size_t s = 0; fd && s < nw; ++s) {
        fprintf(fd, "%.10g", w[s]);
        for (size_t i = 0; i < 2 && i < k; ++i)
          for (int m = 0; m < 3; ++m) fprintf(fd, " %.10g", f[(size_t)m * nw * k + s * k + i]);
        fputc('\n', fd);
      }
      if (fd) fclose(fd);
      printf("Table 1 plate rotating about y (paper Figs. 4-5), tracked modes [Hz]\n"
             "%8s  %10s %10s %10s   %10s %10s %10s\n", "omega", "f1 strip", "membrane",
             "none", "f2 strip", "membrane", "none");
      for (size_t s = 0; s < nw; s += 5) {
        printf("%8.2f ", w[s]);
        for (size_t i = 0; i < 2 && i < k; ++i)
          for (int m = 0; m < 3; ++m) printf(" %10.4f", f[(size_t)m * nw * k + s * k + i]);
        printf("\n");
      }
      printf("\nCSV written to %s\n", path);
      char script[4096];
      snprintf(script, sizeof script,
               "set terminal png size 1100,450\nset output '%s/figs4_5.png'\n"
               "set multiplot layout 1,2\nset grid\n"
               "set xlabel 'rotation speed about y [rad/s]'\nset ylabel 'frequency [Hz]'\n"
               "set key left bottom\nset title 'First frequency (paper Fig. 4)'\n"
               "plot '%s' u 1:2 w lp pt 7 ps 0.6 t 'strip (paper)', '' u 1:3 w l lw 2 t "
               "'membrane', '' u 1:4 w lp pt 5 ps 0.6 t 'no stiffening'\n"
               "set title 'Second frequency (paper Fig. 5)'\n"
               "plot '%s' u 1:5 w lp pt 7 ps 0.6 t 'strip (paper)', '' u 1:6 w l lw 2 t "
               "'membrane', '' u 1:7 w lp pt 5 ps 0.6 t 'no stiffening'\n"
               "unset multiplot\n",
               a.out, dat, dat);
      if (ex_gnuplot(script) == 0) printf("Plot written to %s/figs4_5.png\n", a.out);
      else fprintf(stderr, "rotating_plate: gnuplot not available, no plot\n");
    } else if (!st) {
      fprintf(stderr, "rotating_plate: cannot write to %s\n", a.out);
      st = FLAPFE_EIO; /* an example that cannot write its results fails */
    }
    free(f);
  }
  if (st) fprintf(stderr, "rotating_plate: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
  flapfe_modal_free(md);
  flapfe_model_free(model);
  return st ? 1 : 0;
}
