/*
 * The host allocator (flapfe/alloc.h) and allocation failures, through the
 * public hook in the normal build: a typical run (wing file, model, modal
 * solves with the band and ARPACK paths, rotation, blade-element
 * aerodynamics, integrator steps, root loads, recorder, VTK) goes through a
 * counting allocator of the test's own, which
 *  - sees every allocation: after each run nothing the library took is still
 *    held (the allocator counts what is live, so a leak fails here, not only
 *    under the sanitizer);
 *  - fails the n-th allocation, for every n: each run must end in a clean
 *    FLAPFE_ENOMEM (LAPACK's work arrays are the library's: LAPACKE neither
 *    allocates nor prints), with nothing printed and nothing held.
 * calloc and realloc are left NULL, so the library's malloc + memset and
 * malloc + copy paths run too.
 */
#include <fcntl.h>
#include <unistd.h>

#include "test_util.h"

typedef struct counting {
  long countdown; /* the allocation to fail (-1: none) */
  long count;     /* allocations asked for */
  long live;      /* blocks held */
} counting;

static counting pool = {-1, 0, 0};

/* Blocks carry their size in front (16 bytes keep malloc's alignment). */
static void *count_malloc(void *user, size_t n) {
  counting *c = user;
  ++c->count;
  if (c->countdown >= 0 && c->countdown-- == 0) return NULL;
  unsigned char *p = malloc(n + 16);
  if (!p) return NULL;
  memcpy(p, &n, sizeof n);
  ++c->live;
  return p + 16;
}

static void count_free(void *user, void *p) {
  counting *c = user;
  assert_non_null(p); /* the library never frees NULL through the hook */
  --c->live;
  free((unsigned char *)p - 16);
}

static void fail_allocation(long n) { pool.countdown = n, pool.count = 0; }

static int typical_run(const char *dir) {
  const char *text = "#! material A al E 60e9 nu 0.33 rho 2400 t 0.5e-3\n#! clamp x0\n"
                     "4 2\n0 0.02 0.04 0.06 0.08\n0 0.01 0.02\nAAAA\nAAA.\n";
  flapfe_mesh *me = NULL;
  flapfe_model *mo = NULL;
  flapfe_modal *band = NULL, *arp = NULL;
  flapfe_kinematics *k = NULL;
  flapfe_aero *ae = NULL;
  flapfe_integrator *it = NULL;
  flapfe_history *h = NULL;
  const flapfe_harmonic hm = {sizeof(flapfe_harmonic), 10.0, 0.5, 0.0, 0.0, 0.3, 1.57, 0.0};
  flapfe_modal_options mo1 = FLAPFE_MODAL_OPTIONS_INIT, mo2 = FLAPFE_MODAL_OPTIONS_INIT;
  mo1.n_modes = 3, mo1.method = FLAPFE_EIG_LAPACK_BAND;
  mo2.n_modes = 3, mo2.method = FLAPFE_EIG_ARPACK;
  char path[512];
  const double tip[2] = {0.06, 0.01};
  int st = flapfe_wing_parse(text, strlen(text), 2, NULL, 0, &me, NULL);
  if (!st) st = flapfe_model_create(me, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_modal_create(mo, &mo1, &band);
  if (!st) st = flapfe_modal_solve(band);
  if (!st && flapfe_modal_arpack_available()) {
    st = flapfe_modal_create(mo, &mo2, &arp);
    if (!st) st = flapfe_modal_solve(arp);
  }
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
  if (!st) st = flapfe_modal_solve_rotating(band);
  if (!st) st = flapfe_kinematics_create_harmonic(&hm, &k);
  flapfe_blade_element_options beo = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  beo.wagner = 1; /* the lag states too */
  if (!st) st = flapfe_aero_create_blade_element(mo, &beo, &ae);
  if (!st) st = flapfe_integrator_create(mo, k, ae, NULL, &it);
  snprintf(path, sizeof path, "%s/h.csv", dir);
  if (!st) st = flapfe_history_create(it, 1, tip, NULL, path, &h);
  for (int s = 0; s < 3 && !st; ++s) {
    st = flapfe_integrator_step(it, 1e-4);
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    if (!st) st = flapfe_integrator_root_loads(it, NULL, &L);
    if (!st) st = flapfe_history_record(h);
  }
  snprintf(path, sizeof path, "%s/w.vtk", dir);
  if (!st) st = flapfe_integrator_write_vtk(it, path);
  /* the forward-flight model with its lag, and its stability at rest */
  flapfe_thin_aerofoil_options tao = FLAPFE_THIN_AEROFOIL_OPTIONS_INIT;
  tao.free_stream[1] = 5.0, tao.wagner = 1;
  flapfe_aero *ta = NULL;
  flapfe_aeroelastic_mode am[12];
  size_t na = 0;
  const double speeds[2] = {5.0, 10.0};
  double *zero = st ? NULL : calloc(flapfe_model_dof_count(mo), sizeof *zero);
  if (!st && zero) /* modes about an operating point (here the rest state) */
    st = flapfe_modal_solve_tangent(band, zero, flapfe_model_dof_count(mo), NULL);
  free(zero);
  if (!st) st = flapfe_modal_solve(band); /* the modes at rest again */
  if (!st) st = flapfe_aero_create_thin_aerofoil(mo, &tao, &ta);
  if (!st) st = flapfe_aeroelastic_eigen(ta, band, NULL, am, NULL, 12, &na);
  if (!st) st = flapfe_aeroelastic_sweep(mo, band, &tao, speeds, 2, NULL, NULL, NULL);
  flapfe_aero_free(ta);
  flapfe_history_free(h);
  flapfe_integrator_free(it);
  flapfe_aero_free(ae);
  flapfe_kinematics_free(k);
  flapfe_modal_free(arp);
  flapfe_modal_free(band);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
  return st;
}

static void every_allocation_fails_cleanly(void **state) {
  (void)state;
  char dir[] = "/tmp/flapfe_faultsXXXXXX";
  assert_non_null(mkdtemp(dir));
  fail_allocation(-1);
  assert_ok(typical_run(dir));
  const long sites = pool.count;
  assert_true(sites > 50);
  assert_int_equal(pool.live, 0); /* everything given back */
  /* the library must not print: its stdout and stderr go to a file */
  char out[600];
  snprintf(out, sizeof out, "%s/printed", dir);
  fflush(stdout), fflush(stderr);
  const int saved_out = dup(1), saved_err = dup(2), fd = open(out, O_CREAT | O_TRUNC | O_WRONLY, 0600);
  assert_true(saved_out >= 0 && saved_err >= 0 && fd >= 0);
  long clean = 0, other = 0;
  char first_other[256] = "";
  dup2(fd, 1), dup2(fd, 2);
  long held = 0;
  for (long n = 0; n < sites; ++n) {
    fail_allocation(n);
    const int st = typical_run(dir);
    if (st == FLAPFE_ENOMEM) ++clean;
    else if (!other++) snprintf(first_other, sizeof first_other, "n = %ld: status %d: %s", n, st,
                                flapfe_last_error());
    if (pool.live) held = n + 1, pool.live = 0;
  }
  fail_allocation(-1);
  fflush(stdout), fflush(stderr);
  dup2(saved_out, 1), dup2(saved_err, 2);
  close(fd), close(saved_out), close(saved_err);
  FILE *fp = fopen(out, "r");
  assert_non_null(fp);
  fseek(fp, 0, SEEK_END);
  const long printed = ftell(fp);
  fclose(fp);
  print_message("allocation sites walked: %ld; clean ENOMEM: %ld; other: %ld %s; printed %ld bytes; "
                "a block held after failing allocation number %ld (0: none)\n",
                sites, clean, other, first_other, printed, held);
  assert_int_equal(other, 0);
  assert_int_equal(held, 0);
  assert_int_equal(printed, 0);
  char cmd[700];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
}

/* The hook's own refusals, then the allocator set (before the library's
 * first allocation: this runs first), then refused once anything is held. */
static void set_allocator_rules(void **state) {
  (void)state;
  flapfe_allocator a = {sizeof a, count_malloc, NULL, NULL, NULL, &pool};
  assert_fails(flapfe_set_allocator(&a), FLAPFE_EINVAL, "malloc and free are required");
  a.free = count_free, a.struct_size = 8;
  assert_fails(flapfe_set_allocator(&a), FLAPFE_EINVAL, "struct_size");
  a.struct_size = sizeof a;
  assert_ok(flapfe_set_allocator(&a));
  flapfe_material *m = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 2700, &m));
  assert_int_equal(pool.live, 1);
  assert_fails(flapfe_set_allocator(NULL), FLAPFE_ESTATE, "allocated already");
  flapfe_material_free(m);
  assert_int_equal(pool.live, 0);
}

/* With the host's allocator set (set_allocator_rules, run first), the modal
 * solver's AUTO factor keeps to the band above the size where it would pick
 * CHOLMOD (test_util.h), whose and libgomp's allocations bypass the host. */
static void auto_factor_keeps_to_the_band(void **state) {
  (void)state;
  if (test_sanitized() || !flapfe_modal_cholmod_available() || !flapfe_modal_arpack_available())
    skip();
  assert_int_equal(test_auto_factor_of_large_plate(), FLAPFE_FACTOR_BAND);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(set_allocator_rules),
                                     cmocka_unit_test(every_allocation_fails_cleanly),
                                     cmocka_unit_test(auto_factor_keeps_to_the_band)};
  return cmocka_run_group_tests_name("alloc_faults", tests, NULL, NULL);
}
