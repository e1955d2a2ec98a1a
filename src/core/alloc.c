/* Checked allocation and small numeric guards. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core.h"

int flapfe_mul_size(size_t a, size_t b, size_t *out) {
  if (a != 0 && b > SIZE_MAX / a) return -1;
  *out = a * b;
  return 0;
}

void *flapfe_calloc(size_t n, size_t size) {
  size_t total;
  if (flapfe_mul_size(n, size, &total) != 0) return NULL;
  if (total == 0) total = 1;
  /* Refuse absurd requests early rather than rely on overcommit. */
  if (total > (SIZE_MAX >> 2)) return NULL;
  return calloc(1, total);
}

int flapfe_all_finite(const double *x, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(x[i])) return 0;
  return 1;
}

void flapfe_options_init(void *dst, size_t size, const void *defaults, size_t dsize) {
  if (!dst || size < sizeof(size_t)) return;
  if (size > dsize) size = dsize;
  memcpy(dst, defaults, size);
  memcpy(dst, &size, sizeof size); /* struct_size is the first member */
}
