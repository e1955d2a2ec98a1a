/*
 * libFuzzer target for the Gmsh MSH reader (flapfe_gmsh_parse): any input
 * must end in a status, never a crash, a leak or undefined behaviour; a file
 * that parses is turned into a mesh with its first surface group bound.
 * Built and run by scripts/fuzz.sh.
 */
#include <stddef.h>
#include <stdint.h>

#include <flapfe/flapfe.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  flapfe_gmsh *g = NULL;
  if (flapfe_gmsh_parse((const char *)data, size, &g) != FLAPFE_OK) return 0;
  flapfe_material *mat = NULL;
  if (flapfe_material_create_isotropic(70e9, 0.3, 3000, &mat) == FLAPFE_OK) {
    for (size_t i = 0; i < flapfe_gmsh_group_count(g); ++i) {
      const char *name;
      int dim;
      if (flapfe_gmsh_group(g, i, &name, &dim, NULL) || dim != 2) continue;
      const flapfe_gmsh_section s = {name, mat, 0.001, 0.0};
      flapfe_mesh *m = NULL;
      if (flapfe_gmsh_mesh(g, &s, 1, NULL, 0, &m) == FLAPFE_OK) flapfe_mesh_free(m);
      break;
    }
    flapfe_material_free(mat);
  }
  flapfe_gmsh_free(g);
  return 0;
}
