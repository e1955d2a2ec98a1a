/*
 * Shared by the examples (not part of the library): command-line parsing of
 * the plate options, the rectangular plate, output folders and plots.
 */
#ifndef FLAPFE_EXAMPLE_UTIL_H
#define FLAPFE_EXAMPLE_UTIL_H

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <flapfe/flapfe.h>

/* The plate options every example takes (defaults: paper Table 1). */
typedef struct plate_args {
  double L, B, H, E, nu, rho;
  long nx, ny, modes;
  int clamp, csv;
  const char *out;
  flapfe_geometry geometry; /* the model's kinematics (linear by default) */
} plate_args;

static inline plate_args plate_args_default(long nx, long ny, long modes, const char *out) {
  plate_args a = {1.0, 0.5, 0.0025, 70e9, 0.3, 3000.0, nx, ny, modes, 1, 0, out,
                  FLAPFE_GEOMETRY_LINEAR};
  return a;
}

static inline int ex_number(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return errno == 0 && end != s && *end == '\0' && isfinite(*v);
}

/* The command-line conventions of every example: --help (or -h) prints the
 * usage with each option's meaning, unit and default to standard output and
 * exits 0; a bad argument is named with its value on standard error, exit 2. */
static inline int ex_wants_help(int argc, char **argv) {
  for (int i = 1; i < argc; ++i)
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) return 1;
  return 0;
}

/* Names the bad argument argv[i] (and the value after it, if any): exit 2. */
static inline int ex_bad(const char *ex, int argc, char **argv, int i) {
  if (i + 1 < argc && strncmp(argv[i + 1], "--", 2) != 0)
    fprintf(stderr, "%s: bad argument %s %s (--help for the options)\n", ex, argv[i], argv[i + 1]);
  else if (i < argc && !strncmp(argv[i], "--", 2))
    fprintf(stderr, "%s: unknown option or missing value: %s (--help for the options)\n", ex,
            argv[i]);
  else
    fprintf(stderr, "%s: bad argument %s (--help for the options)\n", ex, i < argc ? argv[i] : "");
  return 2;
}

/* A value outside its range: says the range (exit status 2). */
static inline int ex_bad_range(const char *ex, const char *opt, const char *val, const char *range) {
  fprintf(stderr, "%s: %s %s: expected %s (--help for the options)\n", ex, opt, val, range);
  return 2;
}

/* The plate options' help, with the defaults of d. */
static inline void ex_plate_help(FILE *f, const plate_args *d) {
  fprintf(f,
          "plate options:\n"
          "  --length L         span along x [m] (%g)\n"
          "  --width B          chord along y [m] (%g)\n"
          "  --thickness H      plate thickness [m] (%g)\n"
          "  --E E              Young's modulus [Pa] (%g)\n"
          "  --nu NU            Poisson's ratio [-] (%g)\n"
          "  --rho RHO          density [kg/m^3] (%g)\n"
          "  --nx NX            elements along x (%ld)\n"
          "  --ny NY            elements along y (%ld)\n"
          "  --modes K          modes to compute (%ld)\n"
          "  --clamp x0|none    root x = 0 clamped, or free (x0)\n"
          "  --out DIR          output folder (%s)\n"
          "  --csv              machine-readable output on standard output only\n",
          d->L, d->B, d->H, d->E, d->nu, d->rho, d->nx, d->ny, d->modes, d->out);
}

/* Consumes argv[*i] (and its value) if it is a plate option: returns 1 if
 * taken, 0 if not a plate option, -1 if malformed (*i then still at the
 * option, for ex_bad). */
static inline int plate_arg(int argc, char **argv, int *i, plate_args *a) {
  const char *o = argv[*i];
  if (!strcmp(o, "--csv")) {
    a->csv = 1;
    return 1;
  }
  static const char *const names[] = {"--length", "--width", "--thickness", "--E", "--nu",
                                      "--rho", "--nx", "--ny", "--modes", "--clamp", "--out"};
  int k = -1;
  for (int j = 0; j < 11; ++j)
    if (!strcmp(o, names[j])) k = j;
  if (k < 0) return 0;
  if (*i + 1 >= argc) return -1;
  const char *v = argv[++*i];
  if (k == 9) {
    if (!strcmp(v, "x0")) a->clamp = 1;
    else if (!strcmp(v, "none")) a->clamp = 0;
    else return --*i, -1;
    return 1;
  }
  if (k == 10) {
    a->out = v;
    return 1;
  }
  double d;
  if (!ex_number(v, &d)) return --*i, -1;
  double *dst[6] = {&a->L, &a->B, &a->H, &a->E, &a->nu, &a->rho};
  if (k < 6) {
    if (k != 4 && d <= 0) return --*i, -1;
    *dst[k] = d;
    return 1;
  }
  if (d != floor(d) || d < 1 || d > 100000) return --*i, -1;
  if (k == 6) a->nx = (long)d;
  else if (k == 7) a->ny = (long)d;
  else a->modes = (long)d;
  return 1;
}

/* The clamped (or free) rectangular plate as a model; NULL and a message on
 * failure. */
static inline flapfe_model *plate_model(const plate_args *a) {
  double *x = malloc((size_t)(a->nx + 1) * sizeof *x);
  double *y = malloc((size_t)(a->ny + 1) * sizeof *y);
  flapfe_material *mat = NULL;
  flapfe_mesh *mesh = NULL;
  flapfe_model *model = NULL;
  int st = (!x || !y) ? FLAPFE_ENOMEM : FLAPFE_OK;
  for (long i = 0; !st && i <= a->nx; ++i) x[i] = a->L * (double)i / (double)a->nx;
  for (long j = 0; !st && j <= a->ny; ++j) y[j] = a->B * (double)j / (double)a->ny;
  if (!st) st = flapfe_material_create_isotropic(a->E, a->nu, a->rho, &mat);
  if (!st) st = flapfe_mesh_create_grid(x, (size_t)a->nx + 1, y, (size_t)a->ny + 1, NULL, 0, &mesh);
  if (!st) st = flapfe_mesh_set_section(mesh, FLAPFE_ALL_ELEMENTS, mat, a->H, 0.0);
  if (!st && a->clamp) st = flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0.0, 1e-9 * a->L, NULL);
  flapfe_model_options mo = FLAPFE_MODEL_OPTIONS_INIT;
  mo.geometry = a->geometry;
  if (!st) st = flapfe_model_create(mesh, &mo, &model);
  if (!st) st = flapfe_model_assemble(model);
  if (st) {
    fprintf(stderr, "error: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
    flapfe_model_free(model);
    model = NULL;
  }
  flapfe_mesh_free(mesh);
  flapfe_material_free(mat);
  free(x);
  free(y);
  return model;
}

/* mkdir -p */
static inline int ex_mkdirs(const char *path) {
  char buf[1024];
  const size_t n = strlen(path);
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

/* Runs a gnuplot script; returns 0 on success (gnuplot may be absent). */
static inline int ex_gnuplot(const char *script) {
  FILE *p = popen("gnuplot 2>/dev/null", "w");
  if (!p) return -1;
  fputs(script, p);
  return pclose(p) == 0 ? 0 : -1;
}

#endif
