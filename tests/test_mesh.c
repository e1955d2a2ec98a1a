/* Mesh handle: grid and explicit construction, validation refusals, node
 * sets, clamps, sections. */
#include "test_util.h"

static const double X3[3] = {0.0, 0.4, 1.0}, Y2[2] = {0.0, 0.5};

static void grid_counts_and_coordinates(void **state) {
  (void)state;
  const double x[4] = {0.0, 0.1, 0.3, 0.6}, y[3] = {0.0, 0.2, 0.25};
  flapfe_mesh *m = NULL;
  assert_ok(flapfe_mesh_create_grid(x, 4, y, 3, NULL, 0, &m));
  assert_int_equal(flapfe_mesh_node_count(m), 12);
  assert_int_equal(flapfe_mesh_element_count(m), 6);
  double xy[2], bb[4];
  assert_ok(flapfe_mesh_node_xy(m, 5, xy)); /* x index fastest: (1, 1) */
  assert_true(xy[0] == 0.1 && xy[1] == 0.2);
  assert_ok(flapfe_mesh_bbox(m, bb));
  assert_true(bb[0] == 0.0 && bb[1] == 0.6 && bb[2] == 0.0 && bb[3] == 0.25);
  size_t c[4];
  assert_ok(flapfe_mesh_element_nodes(m, 4, c)); /* cell (1, 1) */
  assert_int_equal(c[0], 5);
  assert_int_equal(c[1], 6);
  assert_int_equal(c[2], 10);
  assert_int_equal(c[3], 9);
  flapfe_mesh_free(m);
}

static void grid_mask_drops_cells_and_unused_nodes(void **state) {
  (void)state;
  const double x[4] = {0, 1, 2, 3}, y[3] = {0, 1, 2};
  /* 3 x 2 cells; keep an L shape: bottom row and the first top cell. */
  const unsigned char mask[6] = {1, 1, 1, 1, 0, 0};
  flapfe_mesh *m = NULL;
  assert_ok(flapfe_mesh_create_grid(x, 4, y, 3, mask, sizeof mask, &m));
  assert_int_equal(flapfe_mesh_element_count(m), 4);
  assert_int_equal(flapfe_mesh_node_count(m), 10); /* (2,2), (3,2) dropped */
  flapfe_mesh_free(m);
}

static int keep_lower_triangle(size_t i, size_t j, double x0, double x1,
                               double y0, double y1, void *user) {
  (void)i, (void)j, (void)user;
  return 0.5 * (y0 + y1) < 1.0 - 0.5 * (x0 + x1);
}
static int fail_cell(size_t i, size_t j, double x0, double x1, double y0,
                     double y1, void *user) {
  (void)j, (void)x0, (void)x1, (void)y0, (void)y1, (void)user;
  return i == 2 ? -5 : 1;
}

static void grid_predicate(void **state) {
  (void)state;
  double x[5] = {0, 0.25, 0.5, 0.75, 1}, y[5] = {0, 0.25, 0.5, 0.75, 1};
  flapfe_mesh *m = NULL;
  assert_ok(flapfe_mesh_create_grid_where(x, 5, y, 5, keep_lower_triangle, NULL, &m));
  assert_int_equal(flapfe_mesh_element_count(m), 6); /* 4 + 2 + 0 centroids */
  flapfe_mesh_free(m);
  assert_fails(flapfe_mesh_create_grid_where(x, 5, y, 5, fail_cell, NULL, &m),
               FLAPFE_ECALLBACK, "returned -5 for cell (2, 0)");
  assert_null(m);
}

static void grid_refusals(void **state) {
  (void)state;
  flapfe_mesh *m = NULL;
  const double bad[3] = {0.0, 0.5, 0.5}, nanx[3] = {0.0, NAN, 1.0};
  assert_fails(flapfe_mesh_create_grid(bad, 3, Y2, 2, NULL, 0, &m), FLAPFE_EMESH,
               "x is not strictly increasing at index 2");
  assert_fails(flapfe_mesh_create_grid(nanx, 3, Y2, 2, NULL, 0, &m), FLAPFE_EMESH,
               "x[1] = nan is not finite");
  assert_fails(flapfe_mesh_create_grid(X3, 1, Y2, 2, NULL, 0, &m), FLAPFE_EMESH,
               "at least 2");
  const unsigned char none[2] = {0, 0};
  assert_fails(flapfe_mesh_create_grid(X3, 3, Y2, 2, none, sizeof none, &m), FLAPFE_EMESH,
               "no cell");
  /* a mask per grid line instead of per cell is refused, not reinterpreted */
  const unsigned char lines[6] = {1, 1, 1, 1, 1, 1};
  assert_fails(flapfe_mesh_create_grid(X3, 3, Y2, 2, lines, sizeof lines, &m), FLAPFE_EINVAL,
               "2 cells");
  assert_fails(flapfe_mesh_create_grid(X3, 3, Y2, 2, NULL, 2, &m), FLAPFE_EINVAL, "NULL");
  assert_fails(flapfe_mesh_create_grid(NULL, 3, Y2, 2, NULL, 0, &m), FLAPFE_EINVAL, "'x'");
  assert_fails(flapfe_mesh_create_grid(X3, 3, Y2, 2, NULL, 0, NULL), FLAPFE_EINVAL, "out");
  assert_null(m);
}

/* Two unit squares side by side, corners given in scrambled order. */
static const double XY6[12] = {0, 0, 1, 0, 2, 0, 0, 1, 1, 1, 2, 1};

static void explicit_mesh_normalises_corner_order(void **state) {
  (void)state;
  const size_t conn[8] = {4, 0, 1, 3, /* scrambled */ 5, 2, 1, 4 /* clockwise */};
  flapfe_mesh *m = NULL;
  assert_ok(flapfe_mesh_create(XY6, 6, conn, 2, &m));
  size_t c[4];
  assert_ok(flapfe_mesh_element_nodes(m, 0, c));
  assert_true(c[0] == 0 && c[1] == 1 && c[2] == 4 && c[3] == 3);
  assert_ok(flapfe_mesh_element_nodes(m, 1, c));
  assert_true(c[0] == 1 && c[1] == 2 && c[2] == 5 && c[3] == 4);
  flapfe_mesh_free(m);
}

static void explicit_mesh_refusals(void **state) {
  (void)state;
  flapfe_mesh *m = NULL;
  { /* not a rectangle: a parallelogram */
    const double xy[8] = {0, 0, 1, 0, 1.5, 1, 0.5, 1};
    const size_t c[4] = {0, 1, 2, 3};
    assert_fails(flapfe_mesh_create(xy, 4, c, 1, &m), FLAPFE_EMESH,
                 "element 0 is not an axis-aligned rectangle");
  }
  { /* zero area */
    const double xy[8] = {0, 0, 1, 0, 1, 0, 0, 0};
    const size_t c[4] = {0, 1, 2, 3};
    assert_fails(flapfe_mesh_create(xy, 4, c, 1, &m), FLAPFE_EMESH, "zero area");
  }
  { /* index out of range */
    const size_t c[4] = {0, 1, 4, 9};
    assert_fails(flapfe_mesh_create(XY6, 6, c, 1, &m), FLAPFE_EMESH,
                 "element 0 refers to node 9, but there are 6 nodes");
  }
  { /* node used twice in one element */
    const size_t c[4] = {0, 1, 1, 3};
    assert_fails(flapfe_mesh_create(XY6, 6, c, 1, &m), FLAPFE_EMESH,
                 "element 0 uses node 1 twice");
  }
  { /* unused node */
    const size_t c[4] = {0, 1, 4, 3};
    assert_fails(flapfe_mesh_create(XY6, 6, c, 1, &m), FLAPFE_EMESH,
                 "node 2 is used by no element");
  }
  { /* duplicate nodes: the second square has its own copy of the shared edge */
    const double xy[16] = {0, 0, 1, 0, 1, 1, 0, 1, 1, 0, 2, 0, 2, 1, 1, 1};
    const size_t c[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    assert_fails(flapfe_mesh_create(xy, 8, c, 2, &m), FLAPFE_EMESH,
                 "nodes 1 and 4 coincide");
  }
  { /* hanging node: nodes (0,0) (1,0) (1,1) (1,2) (0,2) (2,0) (2,1) (2,2);
     * left [0,1]x[0,2] = 0,1,3,4; right-bottom [1,2]x[0,1] = 1,5,6,2;
     * right-top [1,2]x[1,2] = 2,6,7,3: node 2 hangs on the left element. */
    const double xy[16] = {0, 0, 1, 0, 1, 1, 1, 2, 0, 2, 2, 0, 2, 1, 2, 2};
    const size_t c[12] = {0, 1, 3, 4, 1, 5, 6, 2, 2, 6, 7, 3};
    assert_fails(flapfe_mesh_create(xy, 8, c, 3, &m), FLAPFE_EMESH,
                 "node 2 is a hanging node on an edge of element 0");
  }
  { /* overlap in a cross: no corner of one lies in the other */
    const double xy[16] = {0, 1, 3, 1, 3, 2, 0, 2, 1, 0, 2, 0, 2, 3, 1, 3};
    const size_t c[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    assert_fails(flapfe_mesh_create(xy, 8, c, 2, &m), FLAPFE_EMESH,
                 "elements 0 and 1 overlap");
  }
  { /* non-finite coordinate */
    const double xy[8] = {0, 0, 1, 0, 1, INFINITY, 0, 1};
    const size_t c[4] = {0, 1, 2, 3};
    assert_fails(flapfe_mesh_create(xy, 4, c, 1, &m), FLAPFE_EMESH,
                 "coordinate y of node 2 is not finite");
  }
  assert_fails(flapfe_mesh_create(XY6, 6, NULL, 1, &m), FLAPFE_EINVAL, "conn");
  assert_fails(flapfe_mesh_create(XY6, 6, (size_t[4]){0, 1, 4, 3}, 0, &m),
               FLAPFE_EMESH, "no elements");
  assert_null(m);
}

static int near_tip(size_t node, double x, double y, void *user) {
  (void)node, (void)y;
  return x >= *(const double *)user;
}
static int bad_pred(size_t node, double x, double y, void *user) {
  (void)x, (void)y, (void)user;
  return node == 3 ? -1 : 0;
}

static void node_sets_and_clamps(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 4, 2, 0.01, 70e9, 0.3, 3000, 0);
  size_t idx[8], n = 0;
  assert_ok(flapfe_mesh_find_nodes_on_line(m, FLAPFE_AXIS_X, 0.0, 1e-9, idx, 8, &n));
  assert_int_equal(n, 3);
  assert_ok(flapfe_mesh_find_nodes_on_line(m, FLAPFE_AXIS_Y, 0.5, 1e-9, NULL, 0, &n));
  assert_int_equal(n, 5);
  /* cap smaller than the set: count is the total, only cap written */
  idx[1] = 999;
  assert_ok(flapfe_mesh_find_nodes_on_line(m, FLAPFE_AXIS_Y, 0.5, 1e-9, idx, 1, &n));
  assert_int_equal(n, 5);
  assert_int_equal(idx[1], 999);
  double xt = 0.9;
  assert_ok(flapfe_mesh_find_nodes_where(m, near_tip, &xt, idx, 8, &n));
  assert_int_equal(n, 3);
  assert_fails(flapfe_mesh_find_nodes_where(m, bad_pred, NULL, idx, 8, &n),
               FLAPFE_ECALLBACK, "node 3");
  size_t found = 0;
  assert_ok(flapfe_mesh_clamp_line(m, FLAPFE_AXIS_X, 0.0, 1e-9, &found));
  assert_int_equal(found, 3);
  assert_int_equal(flapfe_mesh_clamped_count(m), 3);
  assert_ok(flapfe_mesh_clamp_nodes(m, idx, n)); /* the tip nodes */
  assert_ok(flapfe_mesh_clamp_nodes(m, idx, n)); /* idempotent */
  assert_int_equal(flapfe_mesh_clamped_count(m), 6);
  int c = 0;
  assert_ok(flapfe_mesh_node_clamped(m, idx[0], &c));
  assert_int_equal(c, 1);
  assert_fails(flapfe_mesh_clamp_line(m, FLAPFE_AXIS_X, 0.33, 1e-9, NULL),
               FLAPFE_EINVAL, "no node on x = 0.33");
  assert_fails(flapfe_mesh_clamp_nodes(m, (size_t[1]){15}, 1), FLAPFE_ERANGE,
               "idx[0] = 15 >= 15 nodes");
  assert_fails(flapfe_mesh_find_nodes_on_line(m, (flapfe_axis)7, 0, 0, NULL, 0, &n),
               FLAPFE_EINVAL, "axis 7");
  assert_fails(flapfe_mesh_find_nodes_on_line(m, FLAPFE_AXIS_X, 0, -1, NULL, 0, &n),
               FLAPFE_EINVAL, "tol = -1");
  assert_fails(flapfe_mesh_node_xy(m, 15, (double[2]){0}), FLAPFE_ERANGE, "node 15");
  flapfe_mesh_free(m);
  flapfe_mesh_free(NULL);
  assert_int_equal(flapfe_mesh_node_count(NULL), 0);
}

static void sections_per_element(void **state) {
  (void)state;
  flapfe_material *al = NULL, *my = NULL;
  assert_ok(flapfe_material_create_isotropic(60e9, 0.33, 2400, &al));
  assert_ok(flapfe_material_create_isotropic(7e9, 0.25, 1250, &my));
  flapfe_mesh *m = NULL;
  assert_ok(flapfe_mesh_create_grid(X3, 3, Y2, 2, NULL, 0, &m));
  double h, z, rh;
  assert_fails(flapfe_mesh_element_section(m, 0, &h, &z, &rh), FLAPFE_ESTATE,
               "element 0 has no section");
  assert_ok(flapfe_mesh_set_section(m, FLAPFE_ALL_ELEMENTS, my, 0.104e-3, 0.0));
  assert_ok(flapfe_mesh_set_section(m, 1, al, 0.508e-3, 0.0));
  flapfe_material_free(al); /* the mesh holds copies */
  flapfe_material_free(my);
  assert_ok(flapfe_mesh_element_section(m, 0, &h, &z, &rh));
  assert_rel(rh, 1250 * 0.104e-3, 1e-15);
  assert_ok(flapfe_mesh_element_section(m, 1, &h, &z, &rh));
  assert_rel(rh, 2400 * 0.508e-3, 1e-15);
  assert_true(h == 0.508e-3 && z == 0.0);
  flapfe_material *m2 = NULL;
  assert_ok(flapfe_material_create_isotropic(1e9, 0.3, 1, &m2));
  assert_fails(flapfe_mesh_set_section(m, 2, m2, 1e-3, 0.0), FLAPFE_ERANGE,
               "element 2 >= 2");
  assert_fails(flapfe_mesh_set_section(m, 0, m2, -1e-3, 0.0), FLAPFE_EMATERIAL,
               "h = -0.001");
  assert_fails(flapfe_mesh_set_section(m, 0, m2, 1e-3, NAN), FLAPFE_EMATERIAL,
               "offset");
  assert_fails(flapfe_mesh_set_section(m, 0, NULL, 1e-3, 0.0), FLAPFE_EINVAL, "mat");
  flapfe_material_free(m2);
  flapfe_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(grid_counts_and_coordinates),
      cmocka_unit_test(grid_mask_drops_cells_and_unused_nodes),
      cmocka_unit_test(grid_predicate),
      cmocka_unit_test(grid_refusals),
      cmocka_unit_test(explicit_mesh_normalises_corner_order),
      cmocka_unit_test(explicit_mesh_refusals),
      cmocka_unit_test(node_sets_and_clamps),
      cmocka_unit_test(sections_per_element),
  };
  return cmocka_run_group_tests_name("mesh", tests, NULL, NULL);
}
