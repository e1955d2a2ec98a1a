/*
 * flapfe_sweep_run: independent cases on threads give results in order and
 * bit-identical to a serial run (each case builds its own handles on a shared
 * mesh); the lowest failing case is reported with its detail; bad arguments
 * are refused.
 */
#include "test_util.h"

typedef struct res {
  double f1, tip, Fz;
} res;

static const flapfe_mesh *MESH;

/* Case k: the plate flapping at 5 + 3k Hz for 60 steps; its first frequency
 * and the state after. Case 3 fails on purpose when asked. */
static int one_case(size_t k, void *result, void *user) {
  const int fail3 = *(const int *)user;
  res *r = result;
  if (fail3 && k == 3) {
    flapfe_material *m = NULL;
    return flapfe_material_create_isotropic(-1.0, 0.3, 1.0, &m); /* EMATERIAL with a detail */
  }
  flapfe_model *mo = NULL;
  flapfe_modal *md = NULL;
  flapfe_kinematics *kin = NULL;
  flapfe_integrator *it = NULL;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 5.0 + 3.0 * (double)k, 0.5, 0.0, 0.0, 0.3, 1.57, 0.0};
  int st = flapfe_model_create(MESH, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_modal_create(mo, NULL, &md);
  if (!st) st = flapfe_modal_solve(md);
  if (!st) st = flapfe_modal_frequency(md, 0, &r->f1);
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
  if (!st) st = flapfe_kinematics_create_harmonic(&h, &kin);
  if (!st) st = flapfe_integrator_create(mo, kin, NULL, NULL, &it);
  for (int s = 0; s < 60 && !st; ++s) st = flapfe_integrator_step(it, 5e-4);
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  if (!st) st = flapfe_integrator_root_loads(it, NULL, &L);
  if (!st) r->Fz = L.total[2];
  double *q = st ? NULL : calloc(flapfe_model_dof_count(mo), sizeof *q), d[3];
  if (q && !flapfe_integrator_state(it, q, NULL, NULL, flapfe_model_dof_count(mo)) &&
      !flapfe_model_probe(mo, q, 0.1, 0.02, d))
    r->tip = d[2];
  free(q);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(kin);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  return st;
}

static int returns_42(size_t k, void *result, void *user) {
  (void)result, (void)user;
  return k == 1 ? 42 : 0;
}

static void threads_match_serial(void **state) {
  (void)state;
  flapfe_mesh *me = test_plate(0.1, 0.04, 10, 4, 0.5e-3, 70e9, 0.3, 2700, 1);
  MESH = me;
  enum { N = 6 };
  res a[N], b[N];
  int fail3 = 0;
  size_t failed;
  assert_ok(flapfe_sweep_run(N, 1, one_case, a, sizeof(res), &fail3, &failed));
  assert_int_equal(failed, N);
  assert_ok(flapfe_sweep_run(N, 2, one_case, b, sizeof(res), &fail3, NULL));
  assert_memory_equal(a, b, sizeof a); /* bit for bit, in order */
  for (size_t k = 1; k < N; ++k) assert_true(fabs(a[k].tip - a[0].tip) > 0); /* cases differ */
  /* a failing case: the others still run, the lowest failure is reported */
  fail3 = 1;
  assert_fails(flapfe_sweep_run(N, 2, one_case, b, sizeof(res), &fail3, &failed),
               FLAPFE_EMATERIAL, "case 3: flapfe_material_create_isotropic");
  assert_int_equal(failed, 3);
  assert_memory_equal(&a[5], &b[5], sizeof(res));
  assert_fails(flapfe_sweep_run(0, 2, one_case, b, sizeof(res), &fail3, NULL), FLAPFE_EINVAL,
               "nothing to run");
  assert_fails(flapfe_sweep_run(N, 2, NULL, b, sizeof(res), &fail3, NULL), FLAPFE_EINVAL, "fn");
  /* a case returning a value that is no flapfe status: ECALLBACK saying what
   * it returned (was: an empty or a stale detail) */
  assert_fails(flapfe_sweep_run(3, 2, returns_42, NULL, 0, NULL, &failed), FLAPFE_ECALLBACK,
               "case 1: the case returned 42 (not a flapfe status)");
  assert_int_equal(failed, 1);
  flapfe_mesh_free(me);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(threads_match_serial)};
  return cmocka_run_group_tests_name("sweep", tests, NULL, NULL);
}
