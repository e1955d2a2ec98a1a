/*
 * The layout queries and bulk accessors of flapfe/abi.h: every public struct
 * of the installed headers has its size (the list in src/core/abi.c is
 * checked against the headers themselves, so a new struct cannot be left
 * out), equal to sizeof as this test was compiled; the bulk accessors give
 * what the one-at-a-time calls give.
 */
#include <ctype.h>
#include <dirent.h>

#include "test_util.h"

#define SIZE_IS(T) assert_int_equal(flapfe_struct_size(#T), sizeof(T))

static void sizes_match_the_headers(void **state) {
  (void) state;
  SIZE_IS(flapfe_model_options);
  SIZE_IS(flapfe_modal_options);
  SIZE_IS(flapfe_harmonic);
  SIZE_IS(flapfe_integrator_options);
  SIZE_IS(flapfe_periodic_options);
  SIZE_IS(flapfe_cycle_peaks);
  SIZE_IS(flapfe_root_loads);
  SIZE_IS(flapfe_step_stats);
  SIZE_IS(flapfe_mass_properties);
  SIZE_IS(flapfe_blade_element_options);
  SIZE_IS(flapfe_flap_pitch);
  SIZE_IS(flapfe_aero_loads);
  SIZE_IS(flapfe_rigid_state);
  assert_int_equal(flapfe_struct_size("flapfe_no_such_struct"), 0);
  assert_int_equal(flapfe_struct_size(NULL), 0);
  assert_int_equal(flapfe_struct_size("flapfe_model_option"), 0); /* no prefix match */
  /* every "typedef struct flapfe_x {" of the public headers is listed */
  DIR *d = opendir(FLAPFE_INCLUDE_DIR "/flapfe");
  assert_non_null(d);
  size_t found = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    const size_t l = strlen(e->d_name);
    if (l < 3 || strcmp(e->d_name + l - 2, ".h")) continue;
    char path[1024], line[1024];
    snprintf(path, sizeof path, "%s/flapfe/%s", FLAPFE_INCLUDE_DIR, e->d_name);
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    while (fgets(line, sizeof line, fp)) {
      if (strncmp(line, "typedef struct flapfe_", 22)) continue;
      char name[128];
      size_t k = 0;
      for (const char *p = line + 15; (isalnum((unsigned char) *p) || *p == '_') && k < 127; ++p)
        name[k++] = *p;
      name[k] = '\0';
      if (!strstr(line, "{")) continue; /* a forward declaration of a handle */
      if (flapfe_struct_size(name) == 0) fail_msg("%s (%s) has no flapfe_struct_size", name, path);
      ++found;
    }
    fclose(fp);
  }
  closedir(d);
  assert_true(found >= 30);
}

static void bulk_accessors(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.3, 0.1, 3, 2, 1e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  const size_t nn = flapfe_mesh_node_count(me);
  double *xy = calloc(2 * nn, sizeof *xy);
  size_t *idx = calloc(nn, sizeof *idx);
  assert_ok(flapfe_mesh_nodes_xy(me, xy, 2 * nn));
  for (size_t k = 0; k < nn; ++k) {
    double p[2];
    assert_ok(flapfe_mesh_node_xy(me, k, p));
    assert_true(p[0] == xy[2 * k] && p[1] == xy[2 * k + 1]);
  }
  for (int dof = 0; dof < 6; ++dof) {
    assert_ok(flapfe_model_dof_indices(mo, (flapfe_dof) dof, idx, nn));
    for (size_t k = 0; k < nn; ++k) {
      size_t one;
      assert_ok(flapfe_model_dof_index(mo, k, (flapfe_dof) dof, &one));
      assert_int_equal(idx[k], one);
    }
  }
  /* short arrays and bad DOFs are refused, writing nothing */
  xy[0] = -7.0, idx[0] = 77;
  assert_fails(flapfe_mesh_nodes_xy(me, xy, 2 * nn - 1), FLAPFE_EINVAL, "len = 23 < 2 x 12 nodes");
  assert_fails(flapfe_model_dof_indices(mo, FLAPFE_DOF_W, idx, nn - 1), FLAPFE_EINVAL,
               "len = 11 < 12 nodes");
  assert_fails(flapfe_model_dof_indices(mo, (flapfe_dof) 6, idx, nn), FLAPFE_EINVAL, "dof 6");
  assert_true(xy[0] == -7.0 && idx[0] == 77);
  free(xy), free(idx);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(sizes_match_the_headers),
      cmocka_unit_test(bulk_accessors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
