/*
 * The thread promise of flapfe.h: distinct handles in distinct threads at
 * once give the same results as one thread alone (bit for bit: the library
 * has no shared mutable state, and ARPACK calls are serialised), and a shared
 * immutable mesh may be read by all threads. And integrators on several
 * threads may share one assembled, set-up model and one aerodynamic model:
 * the integrators only read them (run under ThreadSanitizer in CI), and each
 * thread gets the result of the same run alone.
 */
#include <pthread.h>

#include "test_util.h"

enum { NT = 4 };

typedef struct job {
  const flapfe_mesh *mesh; /* shared, read-only */
  double f[6];
  double tip;
  int status;
} job;

static void *work(void *arg) {
  job *j = arg;
  flapfe_model *mo = NULL;
  flapfe_modal *md = NULL;
  flapfe_kinematics *k = NULL;
  flapfe_integrator *it = NULL;
  flapfe_modal_options o = FLAPFE_MODAL_OPTIONS_INIT;
  o.n_modes = 6;
  o.method = FLAPFE_EIG_ARPACK;
  if (!flapfe_modal_arpack_available()) o.method = FLAPFE_EIG_LAPACK_BAND;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), 5.0, 0.4, 0.0, 0.0, 0.2, 0.0, 0.0};
  int st = flapfe_model_create(j->mesh, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_modal_create(mo, &o, &md);
  if (!st) st = flapfe_modal_solve(md);
  for (size_t i = 0; !st && i < 6; ++i) st = flapfe_modal_frequency(md, i, &j->f[i]);
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_STRIP);
  if (!st) st = flapfe_kinematics_create_harmonic(&h, &k);
  if (!st) st = flapfe_integrator_create(mo, k, NULL, NULL, &it);
  for (int s = 0; !st && s < 50; ++s) st = flapfe_integrator_step(it, 1e-3);
  if (!st) {
    const size_t n = flapfe_model_dof_count(mo);
    double *q = malloc(n * sizeof *q), d[3];
    flapfe_integrator_state(it, q, NULL, NULL, n);
    st = flapfe_model_probe(mo, q, 1.0, 0.25, d);
    j->tip = d[2];
    free(q);
  }
  j->status = st;
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  return NULL;
}

static void concurrent_handles_match_serial(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(1.0, 0.5, 20, 10, 0.0025, 70e9, 0.3, 3000, 1);
  job serial = {m, {0}, 0, 0};
  work(&serial);
  assert_ok(serial.status);
  job jobs[NT];
  pthread_t th[NT];
  for (int t = 0; t < NT; ++t) {
    jobs[t] = (job){m, {0}, 0, -1};
    assert_int_equal(pthread_create(&th[t], NULL, work, &jobs[t]), 0);
  }
  for (int t = 0; t < NT; ++t) pthread_join(th[t], NULL);
  for (int t = 0; t < NT; ++t) {
    assert_ok(jobs[t].status);
    assert_memory_equal(jobs[t].f, serial.f, sizeof serial.f);
    assert_true(jobs[t].tip == serial.tip);
  }
  flapfe_mesh_free(m);
}

typedef struct shared_job {
  const flapfe_model *mo; /* shared, read-only */
  const flapfe_aero *ae;
  double f;               /* this thread's flapping frequency */
  double peak;            /* peak |root moment My| */
  int status;
} shared_job;

static void *step_shared(void *arg) {
  shared_job *j = arg;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), j->f, 0.4, 0.0, 0.0, 0.3, 1.5708, 0.0};
  flapfe_kinematics *k = NULL;
  flapfe_integrator *it = NULL;
  int st = flapfe_kinematics_create_harmonic(&h, &k);
  if (!st) st = flapfe_integrator_create(j->mo, k, j->ae, NULL, &it);
  for (int s = 0; !st && s < 40; ++s) {
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    st = flapfe_integrator_step(it, 1.0 / (j->f * 100));
    if (!st) st = flapfe_integrator_root_loads(it, NULL, &L);
    if (!st) j->peak = fmax(j->peak, fabs(L.total[4]));
  }
  j->status = st;
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  return NULL;
}

static void integrators_share_one_model(void **state) {
  (void)state;
  flapfe_mesh *m = test_plate(0.1, 0.04, 10, 4, 5e-4, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(m);
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  assert_ok(flapfe_aero_create_blade_element(mo, NULL, &ae));
  shared_job serial[NT], jobs[NT];
  pthread_t th[NT];
  for (int t = 0; t < NT; ++t) {
    serial[t] = (shared_job){mo, ae, 5.0 + 2.0 * t, 0.0, -1};
    step_shared(&serial[t]);
    assert_ok(serial[t].status);
  }
  for (int t = 0; t < NT; ++t) {
    jobs[t] = (shared_job){mo, ae, 5.0 + 2.0 * t, 0.0, -1};
    assert_int_equal(pthread_create(&th[t], NULL, step_shared, &jobs[t]), 0);
  }
  for (int t = 0; t < NT; ++t) pthread_join(th[t], NULL);
  for (int t = 0; t < NT; ++t) {
    assert_ok(jobs[t].status);
    assert_true(jobs[t].peak == serial[t].peak && jobs[t].peak > 0.0);
  }
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(m);
}

static void *fail_in_thread(void *arg) {
  (void)arg;
  flapfe_material *mat = NULL;
  flapfe_material_create_isotropic(-1.0, 0.3, 1.0, &mat);
  return (void *)flapfe_last_error();
}

/* Error details are per thread: a failure elsewhere does not overwrite ours. */
static void error_detail_is_thread_local(void **state) {
  (void)state;
  flapfe_material *mat = NULL;
  assert_fails(flapfe_material_create_isotropic(1.0, 0.9, 1.0, &mat), FLAPFE_EMATERIAL,
               "nu = 0.9");
  pthread_t th;
  void *other = NULL;
  assert_int_equal(pthread_create(&th, NULL, fail_in_thread, NULL), 0);
  pthread_join(th, &other);
  assert_non_null(strstr(flapfe_last_error(), "nu = 0.9"));
  assert_true((const char *)other != flapfe_last_error());
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(concurrent_handles_match_serial),
      cmocka_unit_test(integrators_share_one_model),
      cmocka_unit_test(error_detail_is_thread_local),
  };
  return cmocka_run_group_tests_name("threads", tests, NULL, NULL);
}
