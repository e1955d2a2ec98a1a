/* The paper's Table 1 plate as a host would build it: a 20 x 10 grid,
 * 1 m x 0.5 m, h = 2.5 mm, aluminium-like, clamped on x = 0. */
#include <stdio.h>
#include <string.h>
#include <flapfe/flapfe.h>

int main(int argc, char **argv) {
  if (argc > 1) { /* it takes no options: say so rather than ignore them */
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
      puts("usage: plate_mesh   (no options; prints the mesh of the Table 1 plate)");
      return 0;
    }
    fprintf(stderr, "plate_mesh: takes no arguments (got %s)\n", argv[1]);
    return 2;
  }
  double x[21], y[11];
  for (int i = 0; i <= 20; ++i) x[i] = 1.0 * i / 20;
  for (int j = 0; j <= 10; ++j) y[j] = 0.5 * j / 10;
  flapfe_material *al = NULL;
  flapfe_mesh *mesh = NULL;
  size_t clamped = 0;
  int st = flapfe_material_create_isotropic(70e9, 0.3, 3000.0, &al);
  if (!st) st = flapfe_mesh_create_grid(x, 21, y, 11, NULL, 0, &mesh);
  if (!st) st = flapfe_mesh_set_section(mesh, FLAPFE_ALL_ELEMENTS, al, 0.0025, 0.0);
  if (!st) st = flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0.0, 1e-9, &clamped);
  if (!st)
    printf("nodes %zu elements %zu clamped %zu\n", flapfe_mesh_node_count(mesh),
           flapfe_mesh_element_count(mesh), flapfe_mesh_clamped_count(mesh));
  else
    fprintf(stderr, "error: %s (%s)\n", flapfe_strerror(st), flapfe_last_error());
  flapfe_mesh_free(mesh);
  flapfe_material_free(al);
  return st ? 1 : 0;
}
