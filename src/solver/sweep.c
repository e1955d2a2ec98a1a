/*
 * Independent cases on a few threads: a shared counter hands out case
 * indices; each case's status and detail message are kept per case (the
 * detail is thread-local), so the report does not depend on the schedule.
 */
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "flapfe/sweep.h"

#define DETAIL 256

typedef struct pool {
  size_t n, next, size;
  flapfe_case_fn fn;
  void *user;
  unsigned char *results;
  int *status;
  char *detail; /* DETAIL per case */
  pthread_mutex_t lock;
} pool;

static void run_case(pool *p, size_t k) {
  void *res = p->results ? p->results + k * p->size : NULL;
  if (res) memset(res, 0, p->size); /* no results (size 0) may come as NULL */
  const int ret = p->fn(k, res, p->user);
  char *d = p->detail + k * DETAIL;
  if (ret > 0 || ret < FLAPFE_EPARSE) { /* not a library status: say what it was */
    p->status[k] = FLAPFE_ECALLBACK;
    snprintf(d, DETAIL, "the case returned %d (not a flapfe status)", ret);
  } else {
    p->status[k] = ret;
    if (ret) snprintf(d, DETAIL, "%s", flapfe_last_error());
  }
}

static void *worker(void *arg) {
  pool *p = arg;
  for (;;) {
    pthread_mutex_lock(&p->lock);
    const size_t k = p->next++;
    pthread_mutex_unlock(&p->lock);
    if (k >= p->n) return NULL;
    run_case(p, k);
  }
}

int flapfe_sweep_run(size_t n_cases, size_t n_threads, flapfe_case_fn fn, void *results,
                     size_t result_size, void *user, size_t *failed) {
  static const char fn_name[] = "flapfe_sweep_run";
  if (failed) *failed = n_cases;
  if (!fn) return flapfe__fail(FLAPFE_EINVAL, "%s: argument 'fn' is NULL", fn_name);
  if (n_cases == 0) return flapfe__fail(FLAPFE_EINVAL, "%s: n_cases = 0: nothing to run", fn_name);
  if (result_size && !results)
    return flapfe__fail(FLAPFE_EINVAL, "%s: results is NULL with result_size %zu", fn_name,
                       result_size);
  if (result_size && n_cases > SIZE_MAX / result_size)
    return flapfe__fail(FLAPFE_EINVAL, "%s: %zu results of %zu bytes overflow", fn_name, n_cases,
                       result_size);
  if (n_threads == 0) n_threads = 2;
  if (n_threads > 256) n_threads = 256;
  if (n_threads > n_cases) n_threads = n_cases;
  pool p;
  memset(&p, 0, sizeof p);
  p.n = n_cases, p.size = result_size, p.fn = fn, p.user = user, p.results = results;
  p.status = flapfe__calloc(n_cases, sizeof(int));
  p.detail = flapfe__calloc(n_cases, DETAIL);
  pthread_t *th = flapfe__calloc(n_threads, sizeof(pthread_t));
  if (!p.status || !p.detail || !th || pthread_mutex_init(&p.lock, NULL)) {
    flapfe__free(p.status), flapfe__free(p.detail), flapfe__free(th);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn_name);
  }
  size_t started = 0;
  for (size_t t = 1; t < n_threads; ++t) /* the calling thread is one of them */
    if (pthread_create(&th[started], NULL, worker, &p) == 0) ++started;
  worker(&p);
  for (size_t t = 0; t < started; ++t) pthread_join(th[t], NULL);
  pthread_mutex_destroy(&p.lock);
  int st = FLAPFE_OK;
  for (size_t k = 0; k < n_cases; ++k)
    if (p.status[k]) {
      if (failed) *failed = k;
      st = flapfe__fail(p.status[k], "%s: case %zu: %s", fn_name, k, p.detail + k * DETAIL);
      break;
    }
  flapfe__free(p.status), flapfe__free(p.detail), flapfe__free(th);
  return st;
}
