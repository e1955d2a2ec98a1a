/* Checked allocation and small numeric guards. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core.h"

int flapfe__mul_size(size_t a, size_t b, size_t *out) {
  if (a != 0 && b > SIZE_MAX / a) return -1;
  *out = a * b;
  return 0;
}

#ifdef FLAPFE_FAULT_INJECTION
/* Test builds only: make the n-th allocation from now fail (per thread). */
static _Thread_local long fault_countdown = -1;
static _Thread_local long fault_count = 0;

FLAPFE_API void flapfe_debug_fail_allocation(long n) { fault_countdown = n, fault_count = 0; }
FLAPFE_API long flapfe_debug_allocations(void) { return fault_count; }

int flapfe__alloc_should_fail(void) {
  ++fault_count;
  if (fault_countdown < 0) return 0;
  return fault_countdown-- == 0;
}
#endif

void *flapfe__calloc(size_t n, size_t size) {
  if (flapfe__alloc_should_fail()) return NULL;
  size_t total;
  if (flapfe__mul_size(n, size, &total) != 0) return NULL;
  if (total == 0) total = 1;
  /* Refuse absurd requests early rather than rely on overcommit. */
  if (total > (SIZE_MAX >> 2)) return NULL;
  return calloc(1, total);
}

int flapfe__all_finite(const double *x, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(x[i])) return 0;
  return 1;
}

int flapfe__options_take(void *dst, size_t dsize, const void *src, size_t min, const char *fn,
                        const char *what) {
  if (!src) return FLAPFE_OK;
  size_t size;
  memcpy(&size, src, sizeof size); /* struct_size is the first member */
  if (size < min || size > dsize)
    return flapfe__fail(FLAPFE_EINVAL, "%s: %s->struct_size = %zu is not a known size (expected "
                       "%zu)", fn, what, size, dsize);
  memcpy(dst, src, size);
  memcpy(dst, &dsize, sizeof dsize);
  return FLAPFE_OK;
}

int flapfe__output_check(const void *dst, size_t min, const char *fn, const char *what) {
  if (!dst) return flapfe__fail(FLAPFE_EINVAL, "%s: argument '%s' is NULL", fn, what);
  size_t size;
  memcpy(&size, dst, sizeof size); /* struct_size is the first member */
  if (size < min)
    return flapfe__fail(FLAPFE_EINVAL, "%s: %s->struct_size = %zu is below %zu: initialise the "
                       "struct with its _INIT macro", fn, what, size, min);
  return FLAPFE_OK;
}

void flapfe__output_put(void *dst, const void *src, size_t dsize) {
  size_t size;
  memcpy(&size, dst, sizeof size);
  if (size > dsize) size = dsize; /* a newer host: the rest is not ours */
  memcpy((char *)dst + sizeof size, (const char *)src + sizeof size, size - sizeof size);
}

void flapfe__options_init(void *dst, size_t size, const void *defaults, size_t dsize) {
  if (!dst || size < sizeof(size_t)) return;
  if (size > dsize) size = dsize;
  memcpy(dst, defaults, size);
  memcpy(dst, &size, sizeof size); /* struct_size is the first member */
}
