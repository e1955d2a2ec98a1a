/* Downstream consumer: builds against an installed libflapfe only. */
#include <stdio.h>
#include <string.h>
#include <flapfe/flapfe.h>

int main(void) {
  if (flapfe_version_number() != FLAPFE_VERSION_NUMBER) return 1;
  double x[3] = {0, 0.5, 1}, y[2] = {0, 0.5};
  flapfe_material *m = NULL;
  flapfe_mesh *mesh = NULL;
  flapfe_model *mo = NULL;
  int st = flapfe_material_create_isotropic(70e9, 0.3, 3000, &m);
  if (!st) st = flapfe_mesh_create_grid(x, 3, y, 2, NULL, 0, &mesh);
  if (!st) st = flapfe_mesh_set_section(mesh, FLAPFE_ALL_ELEMENTS, m, 0.0025, 0);
  if (!st) st = flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0, 1e-9, NULL);
  if (!st) st = flapfe_model_create(mesh, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  printf("consumer: flapfe %s, %zu DOF, status %d\n", flapfe_version_string(),
         flapfe_model_dof_count(mo), st);
#ifdef FLAPFE_WINGS
  /* the installed wing data, found through the package (pkg-config's
   * wingsdir, CMake's flapfe_WINGS_DIR) */
  flapfe_mesh *wing = NULL;
  if (!st) st = flapfe_wing_read(FLAPFE_WINGS "/insect_wing.txt", 1, NULL, 0, &wing, NULL);
  printf("consumer: %s/insect_wing.txt: %zu nodes, status %d\n", FLAPFE_WINGS,
         wing ? flapfe_mesh_node_count(wing) : 0u, st);
  flapfe_mesh_free(wing);
#endif
  flapfe_model_free(mo);
  flapfe_mesh_free(mesh);
  flapfe_material_free(m);
  return st != 0;
}
