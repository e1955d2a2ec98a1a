/*
 * large_deflection - the static check of the von Karman plate: a clamped
 * square plate under uniform pressure, or a cantilever plate under an end
 * force, loaded step by step; the deflection and in-plane displacement at a
 * watch point for each load, beside the linear plate's.
 *
 *   large_deflection --case clamped|cantilever --loads v1,v2,... [options]
 *
 * clamped: the square [0, a]^2 with all four edges clamped (every DOF, so
 * the edges are immovable in-plane), a uniform pressure p [Pa] along +z;
 * watch point the centre. cantilever: [0, L] x [0, B] clamped on x = 0, a
 * total force P [N] along +z (fixed direction) spread evenly along the edge
 * x = L; watch point the middle of that edge. The loads are applied in
 * turn, each solve starting from the previous equilibrium. The default
 * meshes are converged to 0.5 % on w: clamped 16 x 16, 0.05 % from
 * CalculiX at w / h = 1.8 (tests/test_static.c); cantilever 16 x 24, within
 * 0.35 % of a 32 x 64 mesh up to P = 2 N (w / h = 34) for the default plate;
 * the width needs the elements: at large deflection the free edges carry a
 * boundary layer of the anticlastic curvature (16 x 4 is 1.5 % off at
 * P = 0.5 N). Run time on 2 cores: about 2 s and 9 s for the two defaults
 * at six loads.
 *
 * --csv prints exactly the header "load,w,u" and one row per load: w the
 * deflection [m] and u the x-displacement [m] at the watch point. Exit status
 * 0, 1 when a solve fails (the message says why), 2 for a bad command line.
 */
#define _POSIX_C_SOURCE 200809L
#include "example_util.h"

static void usage(FILE *f) {
  fputs("usage: large_deflection --case clamped|cantilever --loads v1,v2,... [options]\n"
        "\n"
        "  --case clamped     square plate [0,a]^2, all edges clamped, pressure p [Pa] on +z\n"
        "  --case cantilever  plate [0,L]x[0,B] clamped on x = 0, end force P [N] on +z\n"
        "  --loads v1,v2,...  the loads in turn (p or P), each from the last equilibrium\n"
        "  --a A              clamped: side [m] (0.1)\n"
        "  --L L --B B        cantilever: length and width [m] (0.1, 0.05)\n"
        "  --h H              thickness [m] (5e-4)\n"
        "  --E E --nu NU      Young's modulus [Pa] and Poisson's ratio (70e9, 0.3)\n"
        "  --nx N --ny N      elements along x and y (clamped 16 x 16, cantilever 16 x 24;\n"
        "                     converged to 0.5 % on w, see the source's header)\n"
        "  --linear           the linear plate only (default: von Karman beside linear)\n"
        "  --csv              standard output exactly \"load,w,u\" and a row per load:\n"
        "                     w, u [m] at the watch point (centre / middle of the loaded edge)\n"
        "  --help             this text\n",
        f);
}

typedef struct opts {
  int clamped, linear, csv;
  double a, L, B, h, E, nu;
  long nx, ny;
  double loads[256];
  size_t nloads;
} opts;

static int bad(const char *what, const char *value) {
  fprintf(stderr, "large_deflection: bad %s '%s' (--help for the options)\n", what, value);
  return 2;
}

static int parse(int argc, char **argv, opts *o) {
  int have_case = 0;
  for (int i = 1; i < argc; ++i) {
    const char *k = argv[i];
    if (!strcmp(k, "--help")) {
      usage(stdout);
      return -1;
    }
    if (!strcmp(k, "--linear")) {
      o->linear = 1;
      continue;
    }
    if (!strcmp(k, "--csv")) {
      o->csv = 1;
      continue;
    }
    if (i + 1 >= argc) return bad("option (no value)", k);
    const char *v = argv[++i];
    double d = 0.0;
    if (!strcmp(k, "--case")) {
      if (!strcmp(v, "clamped")) o->clamped = 1;
      else if (!strcmp(v, "cantilever")) o->clamped = 0;
      else return bad("--case", v);
      have_case = 1;
    } else if (!strcmp(k, "--loads")) {
      char buf[4096];
      if (strlen(v) >= sizeof buf) return bad("--loads (too long)", v);
      strcpy(buf, v);
      o->nloads = 0;
      for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
        if (o->nloads == sizeof o->loads / sizeof o->loads[0]) return bad("--loads (too many)", v);
        if (!ex_number(t, &d)) return bad("--loads value", t);
        o->loads[o->nloads++] = d;
      }
      if (!o->nloads) return bad("--loads", v);
    } else if (!strcmp(k, "--nx") || !strcmp(k, "--ny")) {
      if (!ex_number(v, &d) || d != floor(d) || d < 1 || d > 2000) return bad(k, v);
      *(k[3] == 'x' ? &o->nx : &o->ny) = (long)d;
    } else {
      static const char *const names[] = {"--a", "--L", "--B", "--h", "--E", "--nu"};
      double *dst[] = {&o->a, &o->L, &o->B, &o->h, &o->E, &o->nu};
      int j = -1;
      for (int m = 0; m < 6; ++m)
        if (!strcmp(k, names[m])) j = m;
      if (j < 0) return bad("option", k);
      if (!ex_number(v, &d) || (j < 5 && !(d > 0.0)) || (j == 5 && !(d > -1.0 && d < 0.5)))
        return bad(k, v);
      *dst[j] = d;
    }
  }
  if (!have_case) return bad("command line (no --case)", argc > 1 ? argv[1] : "");
  if (!o->nloads) return bad("command line (no --loads)", argc > 1 ? argv[1] : "");
  if (o->nx < 0) o->nx = 16;
  if (o->ny < 0) o->ny = o->clamped ? 16 : 24;
  if (o->ny % 2 || (o->clamped && o->nx % 2))
    return bad("mesh (the watch point needs an even number of elements across)", "");
  return 0;
}

typedef struct problem {
  flapfe_mesh *mesh;
  flapfe_model *model;
  double *unit; /* the nodal load of a unit load (p = 1 Pa or P = 1 N) */
  size_t n, iw, iu;
} problem;

static void problem_free(problem *p) {
  free(p->unit);
  flapfe_model_free(p->model);
  flapfe_mesh_free(p->mesh);
}

static int problem_make(const opts *o, flapfe_geometry g, problem *p) {
  const double Lx = o->clamped ? o->a : o->L, Ly = o->clamped ? o->a : o->B;
  double *x = malloc((size_t)(o->nx + 1) * sizeof *x), *y = malloc((size_t)(o->ny + 1) * sizeof *y);
  flapfe_material *mat = NULL;
  int st = (!x || !y) ? FLAPFE_ENOMEM : FLAPFE_OK;
  for (long i = 0; !st && i <= o->nx; ++i) x[i] = Lx * (double)i / (double)o->nx;
  for (long j = 0; !st && j <= o->ny; ++j) y[j] = Ly * (double)j / (double)o->ny;
  if (!st) st = flapfe_material_create_isotropic(o->E, o->nu, 2700.0, &mat);
  if (!st) st = flapfe_mesh_create_grid(x, (size_t)o->nx + 1, y, (size_t)o->ny + 1, NULL, 0, &p->mesh);
  if (!st) st = flapfe_mesh_set_section(p->mesh, FLAPFE_ALL_ELEMENTS, mat, o->h, 0.0);
  const double tol = 1e-9 * fmax(Lx, Ly);
  if (!st) st = flapfe_mesh_clamp_line(p->mesh, FLAPFE_AXIS_X, 0.0, tol, NULL);
  if (!st && o->clamped) st = flapfe_mesh_clamp_line(p->mesh, FLAPFE_AXIS_X, Lx, tol, NULL);
  if (!st && o->clamped) st = flapfe_mesh_clamp_line(p->mesh, FLAPFE_AXIS_Y, 0.0, tol, NULL);
  if (!st && o->clamped) st = flapfe_mesh_clamp_line(p->mesh, FLAPFE_AXIS_Y, Ly, tol, NULL);
  flapfe_model_options mo = FLAPFE_MODEL_OPTIONS_INIT;
  mo.geometry = g;
  if (!st) st = flapfe_model_create(p->mesh, &mo, &p->model);
  if (!st) st = flapfe_model_assemble(p->model);
  if (!st) {
    p->n = flapfe_model_dof_count(p->model);
    if (!(p->unit = calloc(p->n, sizeof *p->unit))) st = FLAPFE_ENOMEM;
  }
  if (!st && o->clamped) {
    const double pz[3] = {0.0, 0.0, 1.0};
    st = flapfe_model_uniform_load(p->model, pz, 0, p->unit, p->n);
  } else if (!st) {
    const double pz[3] = {0.0, 0.0, 1.0 / Ly};
    st = flapfe_model_edge_load(p->model, FLAPFE_AXIS_X, Lx, tol, pz, p->unit, p->n);
  }
  /* the watch node: the centre, or the middle of the loaded edge */
  const size_t node = (size_t)(o->ny / 2) * (size_t)(o->nx + 1) +
                      (size_t)(o->clamped ? o->nx / 2 : o->nx);
  if (!st) st = flapfe_model_dof_index(p->model, node, FLAPFE_DOF_W, &p->iw);
  if (!st) st = flapfe_model_dof_index(p->model, node, FLAPFE_DOF_U, &p->iu);
  flapfe_material_free(mat);
  free(x), free(y);
  if (st) fprintf(stderr, "large_deflection: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
  return st;
}

/* The load between two equilibria: (from + lambda (to - from)) times the
 * unit load, so that lambda = 0 is the last equilibrium whatever the loads'
 * order or sign. */
typedef struct between {
  const double *unit;
  double from, to;
} between;

static int load_between(double lambda, const double *q, size_t n, double *f, void *user) {
  (void)q;
  const between *b = user;
  const double s = b->from + lambda * (b->to - b->from);
  for (size_t i = 0; i < n; ++i) f[i] = s * b->unit[i];
  return 0;
}

/* Solves every load in turn, each from the last equilibrium; w, u per load
 * into out[2 k], out[2 k + 1]. */
static int solve_all(const opts *o, problem *p, double *out, unsigned *iterations) {
  double *q = calloc(p->n, sizeof *q);
  int st = q ? FLAPFE_OK : FLAPFE_ENOMEM;
  between b = {p->unit, 0.0, 0.0};
  *iterations = 0;
  for (size_t k = 0; !st && k < o->nloads; ++k) {
    b.to = o->loads[k];
    flapfe_static_stats s = FLAPFE_STATIC_STATS_INIT;
    st = flapfe_static_solve(p->model, NULL, load_between, &b, NULL, q, &s);
    if (st) {
      fprintf(stderr, "large_deflection: load %g: %s: %s\n", b.to, flapfe_strerror(st),
              flapfe_last_error());
      break;
    }
    *iterations += s.iterations;
    out[2 * k] = q[p->iw], out[2 * k + 1] = q[p->iu];
    b.from = b.to;
  }
  free(q);
  return st;
}

int main(int argc, char **argv) {
  opts o = {0, 0, 0, 0.1, 0.1, 0.05, 5e-4, 70e9, 0.3, -1, -1, {0}, 0};
  const int pr = parse(argc, argv, &o);
  if (pr < 0) return 0; /* --help */
  if (pr) return pr;
  double *lin = calloc(2 * o.nloads, sizeof *lin), *vk = calloc(2 * o.nloads, sizeof *vk);
  if (!lin || !vk) return 1;
  problem pl = {0}, pv = {0};
  unsigned it_lin = 0, it_vk = 0;
  int st = problem_make(&o, FLAPFE_GEOMETRY_LINEAR, &pl);
  if (!st) st = solve_all(&o, &pl, lin, &it_lin);
  if (!st && !o.linear) st = problem_make(&o, FLAPFE_GEOMETRY_VON_KARMAN, &pv);
  if (!st && !o.linear) st = solve_all(&o, &pv, vk, &it_vk);
  if (!st && o.csv) {
    puts("load,w,u");
    const double *r = o.linear ? lin : vk;
    for (size_t k = 0; k < o.nloads; ++k)
      printf("%.10g,%.10g,%.10g\n", o.loads[k], r[2 * k], r[2 * k + 1]);
  } else if (!st) {
    printf("%s plate, %ld x %ld elements, h = %g m; watch point: %s\n",
           o.clamped ? "clamped square" : "cantilever", o.nx, o.ny, o.h,
           o.clamped ? "centre" : "middle of the loaded edge");
    printf("%12s %14s %14s %10s %14s\n", o.clamped ? "p [Pa]" : "P [N]", "w [m]", "u [m]",
           "w / h", "linear w [m]");
    for (size_t k = 0; k < o.nloads; ++k) {
      const double *r = o.linear ? lin : vk;
      printf("%12g %14.6e %14.6e %10.4f %14.6e\n", o.loads[k], r[2 * k], r[2 * k + 1],
             r[2 * k] / o.h, lin[2 * k]);
    }
    printf("Newton iterations: %u%s\n", o.linear ? it_lin : it_vk,
           o.linear ? " (linear)" : " (von Karman)");
  }
  problem_free(&pl), problem_free(&pv);
  free(lin), free(vk);
  return st ? 1 : 0;
}
