/*
 * planform - the insect wing's stand-in built from its outline instead of
 * its grid file: the planform of data/wings/insect_wing.txt as its header
 * describes it (span L = 0.1102 m, root chord c = 0.0784 m, straight leading
 * edge y = 0, super-ellipse trailing edge y = c (1 - (x/L)^6)^(1/6)), an
 * aluminium leading-edge spar (y = 0 .. 0.0034, two cells across), root rib
 * (x = 0 .. 0.003) and vein (y = 0.0695 .. 0.0715, a polyline of width
 * 0.002), Mylar elsewhere; gridded with cells of about 4.9 x 7 mm snapped
 * to the spar, rib and vein edges.
 *
 * Prints first "cells N aluminium A mylar M" (the stand-in has 311, 77,
 * 234), then the planform's area, the mesh's area and mass, the staircase's
 * gain and loss, whether the grid equals the file's (cells exactly, lines to
 * the file's 6 digits) and the first modes; writes the grid as a wing file
 * (--out DIR, default results/planform) and reads it back, checking the
 * mesh is the same bit for bit. Exits non-zero on any failure.
 *
 * Usage: planform [--out DIR] [--points n]
 */
#define _POSIX_C_SOURCE 200809L

#include "example_util.h"

#define PI 3.14159265358979323846
#define L_SPAN 0.1102
#define CHORD 0.0784

static int fail(const char *what) {
  fprintf(stderr, "planform: %s\n", what);
  return 1;
}

static int same_mesh(const flapfe_mesh *a, const flapfe_mesh *b) {
  const size_t nn = flapfe_mesh_node_count(a), ne = flapfe_mesh_element_count(a);
  if (nn != flapfe_mesh_node_count(b) || ne != flapfe_mesh_element_count(b)) return 0;
  for (size_t k = 0; k < nn; ++k) {
    double p[2], q[2];
    if (flapfe_mesh_node_xy(a, k, p) || flapfe_mesh_node_xy(b, k, q) ||
        p[0] != q[0] || p[1] != q[1])
      return 0;
  }
  for (size_t e = 0; e < ne; ++e) {
    double h1, o1, r1, h2, o2, r2;
    if (flapfe_mesh_element_section(a, e, &h1, &o1, &r1) ||
        flapfe_mesh_element_section(b, e, &h2, &o2, &r2) || h1 != h2 || o1 != o2 || r1 != r2)
      return 0;
  }
  return 1;
}

int main(int argc, char **argv) {
  const char *out = "results/planform";
  long npts = 2000;
  if (ex_wants_help(argc, argv)) {
    fputs("usage: planform [--out DIR] [--points N]\n"
          "A wing from its outline (a super-ellipse with a vein region): the grid, its wing\n"
          "file, its modes.\n"
          "  --out DIR      output folder (results/planform)\n"
          "  --points N     outline points, 16..1000000 (2000)\n", stdout);
    return 0;
  }
  for (int k = 1; k < argc; ++k) {
    double d = 0;
    if (!strcmp(argv[k], "--out") && k + 1 < argc) out = argv[++k];
    else if (!strcmp(argv[k], "--points") && k + 1 < argc && ex_number(argv[k + 1], &d) &&
             d >= 16 && d <= 1000000 && d == floor(d))
      npts = (long)d, ++k;
    else return ex_bad("planform", argc, argv, k);
  }
  if (ex_mkdirs(out)) return fail("cannot create the output directory");
  /* the outline: leading edge, then the trailing edge from the tip to the
   * root as the super-ellipse x = L cos(t)^(1/3), y = c sin(t)^(1/3) */
  double *xy = malloc((size_t)(npts + 2) * 2 * sizeof *xy);
  if (!xy) return fail("out of memory");
  size_t n = 0;
  xy[2 * n] = 0.0, xy[2 * n + 1] = 0.0, ++n;
  for (long k = 0; k <= npts; ++k) {
    const double t = 0.5 * PI * (double)k / (double)npts;
    xy[2 * n] = L_SPAN * cbrt(cos(t)), xy[2 * n + 1] = CHORD * cbrt(sin(t)), ++n;
  }
  xy[2 * (n - 1)] = 0.0; /* cos(pi/2) is not quite 0 */
  flapfe_planform *pf = NULL;
  int st = flapfe_planform_create(xy, n, 'M', &pf);
  free(xy);
  const double spar[8] = {0, 0, 0.12, 0, 0.12, 0.0034, 0, 0.0034};
  const double rib[8] = {0, 0, 0.003, 0, 0.003, 0.09, 0, 0.09};
  const double vein[4] = {0, 0.0705, 0.12, 0.0705};
  flapfe_region r = {sizeof(flapfe_region), spar, 4, 0.0, 'A', 2};
  if (!st) st = flapfe_planform_add_region(pf, &r);
  r.xy = rib, r.n = 4, r.cells_across = 1;
  if (!st) st = flapfe_planform_add_region(pf, &r);
  r.xy = vein, r.n = 2, r.width = 0.002;
  if (!st) st = flapfe_planform_add_region(pf, &r);
  flapfe_planform_grid_options go = FLAPFE_PLANFORM_GRID_OPTIONS_INIT;
  go.hx = 0.0049, go.hy = 0.007;
  flapfe_wing_grid *g = NULL;
  flapfe_planform_report rep;
  if (!st) st = flapfe_planform_grid(pf, &go, &g, &rep);
  flapfe_planform_free(pf);
  if (st) return fail(flapfe_last_error());
  size_t na = 0, nm = 0;
  for (size_t k = 0; k < rep.n_codes; ++k) {
    if (rep.codes[k] == 'A') na = rep.code_cells[k];
    if (rep.codes[k] == 'M') nm = rep.code_cells[k];
  }
  printf("cells %zu aluminium %zu mylar %zu\n", rep.cells, na, nm);

  /* materials (the file's), mesh, mass */
  flapfe_material *al = NULL, *my = NULL;
  flapfe_mesh *mesh = NULL, *back = NULL;
  flapfe_model *mo = NULL;
  flapfe_modal *md = NULL;
  flapfe_mass_properties mp;
  st = flapfe_material_create_isotropic(60e9, 0.33, 2400, &al);
  if (!st) st = flapfe_material_create_isotropic(7e9, 0.25, 1250, &my);
  const flapfe_wing_material map[2] = {{'A', al, 0.508e-3}, {'M', my, 0.104e-3}};
  const char *names[2] = {"aluminium", "mylar"};
  if (!st) st = flapfe_wing_grid_mesh(g, 1, map, 2, 1, &mesh);
  if (!st) st = flapfe_model_create(mesh, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_model_mass_properties(mo, NULL, &mp);
  if (st) return fail(flapfe_last_error());
  printf("grid %zu x %zu; planform area %.6e m^2, mesh area %.6e m^2 (%+.3f %%), mass %.4f g\n",
         rep.nx, rep.ny, rep.outline_area, rep.grid_area,
         100.0 * (rep.grid_area / rep.outline_area - 1.0), 1e3 * mp.mass);
  printf("staircase: gains %.4e m^2 (%.2f %%) outside the outline, loses %.4e m^2 (%.2f %%) of it\n",
         rep.gained, 100.0 * rep.gained / rep.outline_area, rep.lost,
         100.0 * rep.lost / rep.outline_area);

  /* against the grid file of data/wings */
  flapfe_mesh *filemesh = NULL;
  flapfe_wing_info info;
  st = flapfe_wing_read(FLAPFE_DATA_DIR "/wings/insect_wing.txt", 1, NULL, 0, &filemesh, &info);
  if (st) return fail(flapfe_last_error());
  const int same_cells = info.nx == g->nx && info.ny == g->ny && info.cells == rep.cells;
  double dmax = 0.0;
  for (size_t k = 0; same_cells && k < flapfe_mesh_node_count(filemesh); ++k) {
    double p[2], q[2];
    if (flapfe_mesh_node_xy(filemesh, k, p) || flapfe_mesh_node_xy(mesh, k, q))
      return fail(flapfe_last_error());
    dmax = fmax(dmax, fmax(fabs(p[0] - q[0]), fabs(p[1] - q[1])));
  }
  size_t diff = 0; /* every element's material (its rho h) against the file's */
  for (size_t e = 0; same_cells && e < flapfe_mesh_element_count(filemesh); ++e) {
    double h1, o1, r1, h2, o2, r2;
    if (flapfe_mesh_element_section(filemesh, e, &h1, &o1, &r1) ||
        flapfe_mesh_element_section(mesh, e, &h2, &o2, &r2))
      return fail(flapfe_last_error());
    diff += h1 != h2 || r1 != r2;
  }
  printf("the file's grid: %s, %zu elements of another material (nodes within %.1e m: the "
         "file keeps 6 digits)\n", same_cells ? "same cells" : "DIFFERENT", diff, dmax);
  if (diff) return fail("the cells' materials differ from the file's");
  flapfe_mesh_free(filemesh);
  if (!same_cells || dmax > 1e-6) return fail("the grid differs from the file's");

  /* save, read back, same mesh bit for bit */
  char path[1200];
  snprintf(path, sizeof path, "%s/insect_wing_from_planform.txt", out);
  st = flapfe_wing_grid_write(g, map, 2, names, 1, path);
  if (!st) st = flapfe_wing_read(path, 1, NULL, 0, &back, NULL);
  if (st) return fail(flapfe_last_error());
  const int same = same_mesh(mesh, back);
  printf("written %s; read back: %s\n", path, same ? "the same mesh, bit for bit" : "DIFFERENT");
  if (!same) return fail("the written grid does not read back the same");

  /* the first modes, as insect_wing reports them */
  flapfe_modal_options mopt = FLAPFE_MODAL_OPTIONS_INIT;
  mopt.n_modes = 4;
  st = flapfe_modal_create(mo, &mopt, &md);
  if (!st) st = flapfe_modal_solve(md);
  for (size_t k = 0; !st && k < 4; ++k) {
    double f;
    if (!(st = flapfe_modal_frequency(md, k, &f))) printf("mode %zu: %.3f Hz\n", k + 1, f);
  }
  if (st) return fail(flapfe_last_error());
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  flapfe_mesh_free(back);
  flapfe_material_free(al);
  flapfe_material_free(my);
  flapfe_wing_grid_free(g);
  return 0;
}
