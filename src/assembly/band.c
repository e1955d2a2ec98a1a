/* Lower symmetric band storage (LAPACK 'L' layout) and its kernels. */
#define _DEFAULT_SOURCE /* madvise */
#include <cblas.h>
#include <stdint.h>
#include <sys/mman.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"

int flapfe__band_alloc(flapfe_band *b, size_t n, size_t kd) {
  memset(b, 0, sizeof *b);
  size_t cnt;
  if (kd >= n) kd = n ? n - 1 : 0;
  if (flapfe__mul_size(kd + 1, n, &cnt) || cnt > SIZE_MAX / 16) return -1;
  const size_t bytes = cnt * sizeof(double), huge = (size_t)2 << 20;
  if (bytes >= 8 * huge) {
    /* Large bands: 2 MiB-aligned and advised for transparent huge pages,
     * which cuts the first-touch page-fault cost by a factor of ~500. */
    const size_t rounded = (bytes + huge - 1) / huge * huge;
    /* through the library's allocator (flapfe/alloc.h), aligned by hand */
    b->raw = rounded <= SIZE_MAX - huge ? flapfe__malloc(rounded + huge) : NULL;
    if (b->raw) {
      const uintptr_t p = ((uintptr_t)b->raw + huge - 1) / huge * huge;
      b->ab = (double *)p;
#ifdef MADV_HUGEPAGE
      madvise(b->ab, rounded, MADV_HUGEPAGE);
#endif
      memset(b->ab, 0, bytes);
    }
  } else {
    b->ab = b->raw = flapfe__calloc(cnt, sizeof(double));
  }
  if (!b->ab) return -1;
  b->n = n, b->kd = kd, b->ld = kd + 1;
  return 0;
}

void flapfe__band_free(flapfe_band *b) {
  flapfe__free(b->raw);
  memset(b, 0, sizeof *b);
}

void flapfe__band_zero(flapfe_band *b) {
  memset(b->ab, 0, b->ld * b->n * sizeof(double));
}

void flapfe__band_add_element(flapfe_band *b, const size_t dof[24],
                             const double ke[576]) {
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < 24; ++i) {
      const size_t gi = dof[i], gj = dof[j];
      if (gi >= gj) *flapfe__band_at(b, gi, gj) += ke[i + 24 * j];
    }
}

void flapfe__band_matvec(const flapfe_band *b, const double *x, double *y) {
  cblas_dsbmv(CblasColMajor, CblasLower, (int)b->n, (int)b->kd, 1.0, b->ab,
              (int)b->ld, x, 1, 0.0, y, 1);
}
