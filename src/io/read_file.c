/*
 * Whole-file reads for the file parsers (wing grids, motion tables, Gmsh):
 * each parser works on text in memory (so it can be fuzzed), and this is
 * where files become that text.
 */
#include <stdio.h>
#include <stdlib.h>

#include "../core/core.h"
#include "io.h"

int flapfe__read_file(const char *path, const char *fn, char **text, size_t *len) {
  *text = NULL, *len = 0;
  FILE *fp = fopen(path, "rb");
  if (!fp) return flapfe__fail(FLAPFE_EIO, "%s: cannot open '%s'", fn, path);
  size_t cap = 1 << 16, n = 0;
  char *buf = flapfe__calloc(cap, 1);
  int st = buf ? FLAPFE_OK : flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  while (!st) {
    if (n == cap) {
      if (cap > ((size_t)1 << 30)) {
        st = flapfe__fail(FLAPFE_EIO, "%s: '%s' is larger than 1 GiB", fn, path);
        break;
      }
      char *nb = flapfe__realloc(buf, cap, 2 * cap);
      if (!nb) {
        st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
        break;
      }
      buf = nb, cap *= 2;
    }
    const size_t got = fread(buf + n, 1, cap - n, fp);
    n += got;
    if (got == 0) {
      if (ferror(fp)) st = flapfe__fail(FLAPFE_EIO, "%s: reading '%s' failed", fn, path);
      break;
    }
  }
  fclose(fp);
  if (st) {
    flapfe__free(buf);
    return st;
  }
  *text = buf, *len = n;
  return FLAPFE_OK;
}
