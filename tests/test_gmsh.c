/*
 * Gmsh MSH 2.2 / 4.1 import (flapfe/gmsh.h).
 *  - Meshes made by the real gmsh (the .geo files of tests/gmsh, the ctest fixture
 *    gmsh_files; skipped without gmsh): the Table 1 plate as an 8 x 4
 *    transfinite recombined surface gives the same first six eigenvalues as
 *    the same grid built with flapfe_mesh_create_grid (the same matrices in
 *    another node order: within the solver's round-off, 100 eps lambda_max;
 *    seen 3e-10 relative on lambda_1 with the band path), in both
 *    format versions; a plate in two materials (a spar surface and a
 *    membrane surface, the clamped root curve over both) likewise against the
 *    grid API with per-element sections; the unrecombined surface is refused
 *    naming its first triangle's tag.
 *  - Hand-written files: sparse node tags, every group kind, and the bad
 *    files (truncated, wrong counts, NaN, unknown type, duplicate tags, a
 *    rotated quadrangle, a hanging node, a quadrangle in two surfaces, off the
 *    plane, binary, version 3) each refused with its status and a word of its
 *    message.
 */
#include "test_util.h"

/* The k lowest eigenvalues of the mesh's model, and in *tol the absolute
 * error a full-spectrum LAPACK solve may have: 100 eps lambda_max (as in
 * test_modal; ARPACK's shift-invert is better, the band path is not). */
static double *modes_of(flapfe_mesh *m, size_t k, double *tol) {
  flapfe_model *mo = test_model(m);
  flapfe_modal *md = test_modes(mo, k, FLAPFE_EIG_AUTO);
  double *lam = malloc(k * sizeof *lam);
  for (size_t i = 0; i < k; ++i) assert_ok(flapfe_modal_eigenvalue(md, i, &lam[i]));
  *tol = 100 * 2.2e-16 * test_lambda_max(mo);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  return lam;
}

#ifdef FLAPFE_GMSH_DIR
static flapfe_gmsh *read_generated(const char *name) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", FLAPFE_GMSH_DIR, name);
  flapfe_gmsh *g = NULL;
  assert_ok(flapfe_gmsh_read(path, &g));
  return g;
}
#endif

static void test_plate_from_gmsh(void **state) {
  (void)state;
#ifndef FLAPFE_GMSH_DIR
  skip();
#else
  flapfe_material *mat = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000, &mat));
  flapfe_mesh *grid = test_plate(1.0, 0.5, 8, 4, 0.0025, 70e9, 0.3, 3000, 1);
  double tol = 0.0, tol2 = 0.0;
  double *ref = modes_of(grid, 6, &tol);
  const char *files[2] = {"plate_22.msh", "plate_41.msh"};
  for (int v = 0; v < 2; ++v) {
    flapfe_gmsh *g = read_generated(files[v]);
    assert_near(flapfe_gmsh_version(g), v ? 4.1 : 2.2, 0.0);
    assert_int_equal(flapfe_gmsh_element_count(g), 32);
    assert_int_equal(flapfe_gmsh_node_count(g), 45);
    const flapfe_gmsh_section sec = {"plate", mat, 0.0025, 0.0};
    const char *clamp[1] = {"root"};
    flapfe_mesh *m = NULL;
    assert_ok(flapfe_gmsh_mesh(g, &sec, 1, clamp, 1, &m));
    assert_int_equal(flapfe_mesh_clamped_count(m), 5);
    double *f = modes_of(m, 6, &tol2);
    for (int i = 0; i < 6; ++i) assert_near(f[i], ref[i], fmax(tol, tol2));
    /* the point group and the tags */
    int found = 0;
    for (size_t i = 0; i < flapfe_gmsh_group_count(g); ++i) {
      const char *name;
      int dim;
      size_t size;
      assert_ok(flapfe_gmsh_group(g, i, &name, &dim, &size));
      if (!strcmp(name, "tip_corner")) found = dim == 0 && size == 1;
    }
    assert_true(found);
    size_t tag;
    assert_ok(flapfe_gmsh_element_tag(g, 0, &tag));
    assert_true(tag >= 1);
    free(f);
    flapfe_mesh_free(m);
    flapfe_gmsh_free(g);
  }
  free(ref);
  flapfe_mesh_free(grid);
  flapfe_material_free(mat);
#endif
}

static void test_two_materials_from_gmsh(void **state) {
  (void)state;
#ifndef FLAPFE_GMSH_DIR
  skip();
#else
  flapfe_material *al = NULL, *my = NULL;
  assert_ok(flapfe_material_create_isotropic(60e9, 0.33, 2400, &al));
  assert_ok(flapfe_material_create_isotropic(7e9, 0.25, 1250, &my));
  /* the same grid: x 10 cells of 0.01, y 0 .. 0.01 in 2, 0.01 .. 0.05 in 4 */
  double x[11], y[7] = {0, 0.005, 0.01, 0.02, 0.03, 0.04, 0.05};
  for (int i = 0; i <= 10; ++i) x[i] = 0.01 * i;
  flapfe_mesh *grid = NULL;
  assert_ok(flapfe_mesh_create_grid(x, 11, y, 7, NULL, 0, &grid));
  for (size_t e = 0; e < flapfe_mesh_element_count(grid); ++e) {
    size_t nodes[4];
    double p[2];
    assert_ok(flapfe_mesh_element_nodes(grid, e, nodes));
    assert_ok(flapfe_mesh_node_xy(grid, nodes[0], p));
    const int spar = p[1] < 0.0099;
    assert_ok(flapfe_mesh_set_section(grid, e, spar ? al : my, spar ? 0.5e-3 : 0.1e-3, 0.0));
  }
  assert_ok(flapfe_mesh_clamp_line(grid, FLAPFE_AXIS_X, 0.0, 1e-12, NULL));
  double tol = 0.0, tol2 = 0.0;
  double *ref = modes_of(grid, 6, &tol);
  const char *files[2] = {"split_22.msh", "split_41.msh"};
  for (int v = 0; v < 2; ++v) {
    flapfe_gmsh *g = read_generated(files[v]);
    assert_int_equal(flapfe_gmsh_element_count(g), 60);
    const flapfe_gmsh_section sec[2] = {{"spar", al, 0.5e-3, 0.0}, {"membrane", my, 0.1e-3, 0.0}};
    const char *clamp[1] = {"root"};
    flapfe_mesh *m = NULL;
    /* a surface left unbound is named with an element's tag */
    assert_fails(flapfe_gmsh_mesh(g, sec, 1, clamp, 1, &m), FLAPFE_EINVAL, "no bound physical surface");
    assert_null(m);
    const char *bad[1] = {"membrane"};
    assert_fails(flapfe_gmsh_mesh(g, sec, 2, bad, 1, &m), FLAPFE_EINVAL, "not a curve or point");
    const flapfe_gmsh_section wrong = {"root", al, 1e-3, 0.0};
    assert_fails(flapfe_gmsh_mesh(g, &wrong, 1, clamp, 1, &m), FLAPFE_EINVAL, "not a physical surface");
    /* a surface bound twice is refused (was: the last binding silently won) */
    const flapfe_gmsh_section twice[3] = {sec[0], sec[1], {"spar", my, 0.1e-3, 0.0}};
    assert_fails(flapfe_gmsh_mesh(g, twice, 3, clamp, 1, &m), FLAPFE_EINVAL,
                 "sections[0] and sections[2] bind the same surface 'spar'");
    assert_null(m);
    assert_ok(flapfe_gmsh_mesh(g, sec, 2, clamp, 1, &m));
    assert_int_equal(flapfe_mesh_clamped_count(m), 7);
    double *f = modes_of(m, 6, &tol2);
    for (int i = 0; i < 6; ++i) assert_near(f[i], ref[i], fmax(tol, tol2));
    free(f);
    flapfe_mesh_free(m);
    flapfe_gmsh_free(g);
  }
  free(ref);
  flapfe_mesh_free(grid);
  flapfe_material_free(al), flapfe_material_free(my);
#endif
}

static void test_triangles_refused(void **state) {
  (void)state;
#ifndef FLAPFE_GMSH_DIR
  skip();
#else
  const char *files[2] = {"triangles_22.msh", "triangles_41.msh"};
  for (int v = 0; v < 2; ++v) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", FLAPFE_GMSH_DIR, files[v]);
    flapfe_gmsh *g = NULL;
    assert_fails(flapfe_gmsh_read(path, &g), FLAPFE_EMESH, "is a 3-node triangle");
    assert_null(g);
  }
#endif
}

/* Two unit squares side by side, sparse node tags, in MSH 2.2. */
static const char OK22[] =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$PhysicalNames\n2\n1 7 \"root edge\"\n2 3 \"skin\"\n$EndPhysicalNames\n"
    "$Nodes\n6\n10 0 0 0\n20 1 0 0\n30 2 0 0\n40 0 1 0\n50 1 1 0\n60 2 1 0\n$EndNodes\n"
    "$Elements\n3\n5 1 2 7 1 10 40\n8 3 2 3 1 10 20 50 40\n9 3 2 3 1 20 30 60 50\n$EndElements\n";

static void expect(const char *text, int code, const char *needle) {
  flapfe_gmsh *g = (flapfe_gmsh *)&g;
  assert_fails(flapfe_gmsh_parse(text, strlen(text), &g), code, needle);
  assert_null(g);
}

/* OK22 with `from` replaced by `to` (once). */
static char *variant(const char *from, const char *to) {
  static char buf[4096];
  const char *p = strstr(OK22, from);
  assert_non_null(p);
  snprintf(buf, sizeof buf, "%.*s%s%s", (int)(p - OK22), OK22, to, p + strlen(from));
  return buf;
}

static void test_hand_written(void **state) {
  (void)state;
  flapfe_gmsh *g = NULL;
  assert_ok(flapfe_gmsh_parse(OK22, strlen(OK22), &g));
  assert_int_equal(flapfe_gmsh_element_count(g), 2);
  assert_int_equal(flapfe_gmsh_node_count(g), 6);
  size_t tag;
  assert_ok(flapfe_gmsh_node_tag(g, 5, &tag));
  assert_int_equal(tag, 60);
  assert_ok(flapfe_gmsh_element_tag(g, 1, &tag));
  assert_int_equal(tag, 9);
  assert_fails(flapfe_gmsh_element_tag(g, 2, &tag), FLAPFE_ERANGE, "element 2");
  flapfe_material *mat = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000, &mat));
  const flapfe_gmsh_section sec = {"skin", mat, 0.01, 0.0};
  const char *clamp[1] = {"root edge"};
  flapfe_mesh *m = NULL;
  assert_ok(flapfe_gmsh_mesh(g, &sec, 1, clamp, 1, &m));
  assert_int_equal(flapfe_mesh_clamped_count(m), 2);
  double p[2];
  assert_ok(flapfe_mesh_node_xy(m, 2, p)); /* node tag 30: (2, 0) */
  assert_true(p[0] == 2.0 && p[1] == 0.0);
  const char *none[1] = {"tip"};
  flapfe_mesh *m_bad = (flapfe_mesh *)&m_bad;
  assert_fails(flapfe_gmsh_mesh(g, &sec, 1, none, 1, &m_bad), FLAPFE_EINVAL, "'tip'");
  assert_null(m_bad);
  flapfe_mesh_free(m);
  flapfe_gmsh_free(g);
  flapfe_material_free(mat);
  /* the same in MSH 4.1, with entities carrying the groups */
  const char ok41[] =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$PhysicalNames\n1\n2 3 \"skin\"\n$EndPhysicalNames\n"
      "$Entities\n0 0 1 0\n1 0 0 0 2 1 0 1 3 0\n$EndEntities\n"
      "$Nodes\n1 6 10 60\n2 1 0 6\n10\n20\n30\n40\n50\n60\n"
      "0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n$EndNodes\n"
      "$Elements\n1 2 8 9\n2 1 3 2\n8 10 20 50 40\n9 20 30 60 50\n$EndElements\n";
  assert_ok(flapfe_gmsh_parse(ok41, strlen(ok41), &g));
  assert_int_equal(flapfe_gmsh_element_count(g), 2);
  flapfe_gmsh_free(g);
  /* Gmsh 4.1 corners (issue 22): an entity's physical tag written negative
   * (Gmsh's mark of a reversed orientation; the group is its absolute value),
   * and a node block with parametric coordinates (surface nodes carry u v
   * after x y z): both give the same mesh as the plain file, node for node */
  {
    const char neg[] =
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
        "$PhysicalNames\n1\n2 3 \"skin\"\n$EndPhysicalNames\n"
        "$Entities\n0 0 1 0\n1 0 0 0 2 1 0 1 -3 0\n$EndEntities\n"
        "$Nodes\n1 6 10 60\n2 1 1 6\n10\n20\n30\n40\n50\n60\n"
        "0 0 0 0 0\n1 0 0 0.5 0\n2 0 0 1 0\n0 1 0 0 1\n1 1 0 0.5 1\n2 1 0 1 1\n$EndNodes\n"
        "$Elements\n1 2 8 9\n2 1 3 2\n8 10 20 50 40\n9 20 30 60 50\n$EndElements\n";
    flapfe_gmsh *a = NULL, *b = NULL;
    assert_ok(flapfe_gmsh_parse(ok41, strlen(ok41), &a));
    assert_ok(flapfe_gmsh_parse(neg, strlen(neg), &b));
    assert_int_equal(flapfe_gmsh_node_count(b), flapfe_gmsh_node_count(a));
    size_t gs = 0;
    const char *gname = NULL;
    assert_int_equal(flapfe_gmsh_group_count(b), 1);
    assert_ok(flapfe_gmsh_group(b, 0, &gname, NULL, &gs));
    assert_string_equal(gname, "skin");
    assert_int_equal(gs, 2);
    flapfe_material *mt = NULL;
    assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000, &mt));
    const flapfe_gmsh_section sk = {"skin", mt, 0.01, 0.0};
    flapfe_mesh *ma = NULL, *mb = NULL;
    assert_ok(flapfe_gmsh_mesh(a, &sk, 1, NULL, 0, &ma));
    assert_ok(flapfe_gmsh_mesh(b, &sk, 1, NULL, 0, &mb));
    for (size_t k = 0; k < flapfe_mesh_node_count(ma); ++k) {
      double pa[2], pb[2];
      assert_ok(flapfe_mesh_node_xy(ma, k, pa));
      assert_ok(flapfe_mesh_node_xy(mb, k, pb));
      assert_true(pa[0] == pb[0] && pa[1] == pb[1]);
    }
    flapfe_mesh_free(ma), flapfe_mesh_free(mb);
    flapfe_material_free(mt);
    flapfe_gmsh_free(a), flapfe_gmsh_free(b);
  }
  /* bad files */
  expect("", FLAPFE_EPARSE, "no $MeshFormat");
  expect(variant("$EndElements\n", ""), FLAPFE_EPARSE, "ends where");
  expect(variant("$Nodes\n6\n", "$Nodes\n7\n"), FLAPFE_EPARSE, "an integer");
  expect(variant("30 2 0 0", "30 nan 0 0"), FLAPFE_EPARSE, "not a finite number");
  expect(variant("9 3 2 3 1 20", "9 99 2 3 1 20"), FLAPFE_EPARSE, "unknown type 99");
  expect(variant("9 3 2 3 1 20 30 60 50", "9 2 2 3 1 20 30 60"), FLAPFE_EMESH,
         "element 9 is a 3-node triangle");
  expect(variant("9 3 2 3 1 20 30 60 50", "9 10 2 3 1 20 30 60 50 10 10 10 10 10"), FLAPFE_EMESH,
         "9-node quadrangle");
  /* with the line of each (were without one) */
  expect(variant("20 1 0 0\n", "10 1 0 0\n"), FLAPFE_EPARSE, "line 12: node tag 10 appears twice (also on line 11)");
  expect(variant("9 3 2 3 1", "8 3 2 3 1"), FLAPFE_EPARSE, "line 22: element tag 8 appears twice (also on line 21)");
  expect(variant("60 2 1 0", "60 2.5 1 0"), FLAPFE_EMESH, "element 9 is not an axis-aligned");
  expect(variant("50 1 1 0", "50 1 1 0.5"), FLAPFE_EMESH, "off the plane");
  expect(variant("9 3 2 3 1 20 30 60 50", "9 3 2 3 1 20 30 70 50"), FLAPFE_EPARSE,
         "line 22: element 9 uses node 70, which $Nodes lacks");
  expect(variant("2.2 0 8", "2.2 1 8"), FLAPFE_EUNSUPPORTED, "binary");
  expect(variant("2.2 0 8", "3 0 8"), FLAPFE_EUNSUPPORTED, "only 2.2 and 4.1");
  expect(variant("$EndPhysicalNames", "$EndPhysicalName"), FLAPFE_EPARSE, "'$EndPhysicalNames' expected");
  expect(variant("\"skin\"", "\"skin"), FLAPFE_EPARSE, "unterminated");
  expect(variant("$Nodes", "Nodes"), FLAPFE_EPARSE, "a section ($Name) expected");
  /* repeated sections (two fuzzer finds: the second one leaked the first's arrays) */
  expect(variant("$Nodes\n6\n", "$Nodes\n0\n$EndNodes\n$Nodes\n6\n"), FLAPFE_EPARSE,
         "a second $Nodes");
  expect(variant("$EndMeshFormat\n", "$EndMeshFormat\n$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"),
         FLAPFE_EPARSE, "a second $MeshFormat");
  /* a hanging node: a 2 x 1 rectangle beside two unit squares */
  const char hang[] =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n8\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n"
      "5 1 2 0\n6 0 2 0\n7 2 0 0\n8 2 2 0\n$EndNodes\n"
      "$Elements\n3\n11 3 2 1 1 1 2 3 4\n12 3 2 1 1 4 3 5 6\n13 3 2 1 1 2 7 8 5\n$EndElements\n";
  flapfe_gmsh *hg = NULL;
  assert_ok(flapfe_gmsh_parse(hang, strlen(hang), &hg)); /* the file is well formed */
  flapfe_material *m2 = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000, &m2));
  const flapfe_gmsh_section s1 = {"#1", m2, 0.01, 0.0};
  assert_fails(flapfe_gmsh_mesh(hg, &s1, 1, NULL, 0, &m), FLAPFE_EMESH, "element 1");
  flapfe_gmsh_free(hg);
  flapfe_material_free(m2);
  /* a quadrangle whose entity is in two physical surfaces (4.1) */
  const char two[] =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Entities\n0 0 1 0\n1 0 0 0 1 1 0 2 3 4 0\n$EndEntities\n"
      "$Nodes\n1 4 1 4\n2 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 1 3 1\n1 1 2 3 4\n$EndElements\n";
  expect(two, FLAPFE_EMESH, "two physical surfaces");
  assert_fails(flapfe_gmsh_read("/nonexistent.msh", &g), FLAPFE_EIO, "cannot open");
  /* a named group without elements (found by the fuzzer: it reached qsort
   * with a NULL array) is kept, empty */
  const char *empty = variant("5 1 2 7 1 10 40\n8 3", "5 1 2 8 1 10 40\n8 3");
  assert_ok(flapfe_gmsh_parse(empty, strlen(empty), &g));
  size_t n_root = 99;
  for (size_t i = 0; i < flapfe_gmsh_group_count(g); ++i) {
    const char *name;
    size_t size;
    assert_ok(flapfe_gmsh_group(g, i, &name, NULL, &size));
    if (!strcmp(name, "root edge")) n_root = size;
  }
  assert_int_equal(n_root, 0);
  flapfe_gmsh_free(g);
}

/* A mesh written as MSH and read back is the same mesh, bit for bit: the
 * insect wing's grid file (two materials, the clamped root). */
static void test_writer_round_trip(void **state) {
  (void)state;
  flapfe_material *al = NULL, *my = NULL;
  assert_ok(flapfe_material_create_isotropic(60e9, 0.33, 2400, &al));
  assert_ok(flapfe_material_create_isotropic(7e9, 0.25, 1250, &my));
  const flapfe_wing_material map[2] = {{'A', al, 0.508e-3}, {'M', my, 0.104e-3}};
  flapfe_mesh *m = NULL, *back = NULL;
  assert_ok(flapfe_wing_read(FLAPFE_DATA_DIR "/wings/insect_wing.txt", 1, map, 2, &m, NULL));
  size_t ns = 0, first[4];
  assert_ok(flapfe_gmsh_section_count(m, &ns, first, 4));
  assert_int_equal(ns, 2);
  /* name each section by its material: the first element's rho h tells */
  const char *names[2];
  for (size_t k = 0; k < 2; ++k) {
    double h, off, rh;
    assert_ok(flapfe_mesh_element_section(m, first[k], &h, &off, &rh));
    names[k] = h > 0.3e-3 ? "aluminium" : "mylar";
  }
  const char *path = "test_gmsh_out.msh";
  assert_ok(flapfe_gmsh_write(m, names, 2, path));
  flapfe_gmsh *g = NULL;
  assert_ok(flapfe_gmsh_read(path, &g));
  const flapfe_gmsh_section sec[2] = {{"aluminium", al, 0.508e-3, 0.0}, {"mylar", my, 0.104e-3, 0.0}};
  const char *clamp[1] = {"clamped"};
  assert_ok(flapfe_gmsh_mesh(g, sec, 2, clamp, 1, &back));
  const size_t nn = flapfe_mesh_node_count(m), ne = flapfe_mesh_element_count(m);
  assert_int_equal(flapfe_mesh_node_count(back), nn);
  assert_int_equal(flapfe_mesh_element_count(back), ne);
  for (size_t k = 0; k < nn; ++k) {
    double p[2], q[2];
    int c1, c2;
    assert_ok(flapfe_mesh_node_xy(m, k, p));
    assert_ok(flapfe_mesh_node_xy(back, k, q));
    assert_true(p[0] == q[0] && p[1] == q[1]);
    assert_ok(flapfe_mesh_node_clamped(m, k, &c1));
    assert_ok(flapfe_mesh_node_clamped(back, k, &c2));
    assert_int_equal(c1, c2);
  }
  for (size_t e = 0; e < ne; ++e) {
    size_t a[4], b[4];
    double h1, o1, r1, h2, o2, r2;
    assert_ok(flapfe_mesh_element_nodes(m, e, a));
    assert_ok(flapfe_mesh_element_nodes(back, e, b));
    assert_memory_equal(a, b, sizeof a);
    assert_ok(flapfe_mesh_element_section(m, e, &h1, &o1, &r1));
    assert_ok(flapfe_mesh_element_section(back, e, &h2, &o2, &r2));
    assert_true(h1 == h2 && o1 == o2 && r1 == r2);
  }
  flapfe_gmsh_free(g);
  /* refusals */
  assert_fails(flapfe_gmsh_write(m, names, 1, path), FLAPFE_EINVAL, "1 names for 2 sections");
  const char *dup[2] = {"x", "x"}, *cl[2] = {"x", "clamped"};
  assert_fails(flapfe_gmsh_write(m, dup, 2, path), FLAPFE_EINVAL, "repeats");
  assert_fails(flapfe_gmsh_write(m, cl, 2, path), FLAPFE_EINVAL, "clamp group");
  assert_fails(flapfe_gmsh_write(m, NULL, 0, "/nonexistent-dir/x.msh"), FLAPFE_EIO, "cannot open");
  assert_ok(flapfe_gmsh_write(m, NULL, 0, path)); /* default names */
  assert_ok(flapfe_gmsh_read(path, &g));
  const char *gname = NULL;
  assert_ok(flapfe_gmsh_group(g, 1, &gname, NULL, NULL));
  assert_string_equal(gname, "section_0");
  flapfe_gmsh_free(g);
  remove(path);
  flapfe_mesh_free(m), flapfe_mesh_free(back);
  flapfe_material_free(al), flapfe_material_free(my);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_plate_from_gmsh),
      cmocka_unit_test(test_two_materials_from_gmsh),
      cmocka_unit_test(test_triangles_refused),
      cmocka_unit_test(test_hand_written),
      cmocka_unit_test(test_writer_round_trip),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
