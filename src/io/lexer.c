/*
 * The file parsers' tokens and numbers, written once (io.h): the wing grid
 * format, Gmsh's MSH and the motion CSV read their words and numbers here,
 * so they agree on what a number is and refuse the same bytes.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "../core/core.h"
#include "io.h"

void flapfe__lex_skip_space(flapfe_lexer *lx) {
  while (lx->s < lx->end && isspace((unsigned char)*lx->s)) {
    if (*lx->s == '\n') ++lx->line;
    ++lx->s;
  }
}

int flapfe__lex_word(flapfe_lexer *lx, char *buf, size_t cap, const char *what) {
  size_t k = 0;
  while (lx->s < lx->end && !isspace((unsigned char)*lx->s)) {
    if (*lx->s == '\0')
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a NUL byte", lx->fn, lx->line);
    if (k + 1 >= cap)
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: %s is too long", lx->fn, lx->line, what);
    buf[k++] = *lx->s++;
  }
  buf[k] = '\0';
  if (!k)
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: the file ends where %s was expected", lx->fn,
                       lx->line, what);
  return FLAPFE_OK;
}

int flapfe__parse_real(const char *text, double *v) {
  char *e = NULL;
  errno = 0;
  const double x = strtod(text, &e);
  /* ERANGE with a finite result is an underflow (a subnormal or zero: a
   * number all the same); an overflow gives inf and is refused below */
  if (e == text || *e || (errno && errno != ERANGE) || !isfinite(x)) return 0;
  *v = x;
  return 1;
}

int flapfe__parse_long(const char *text, long lo, long hi, long *v) {
  char *e = NULL;
  errno = 0;
  const long x = strtol(text, &e, 10);
  if (e == text || *e || errno || x < lo || x > hi) return 0;
  *v = x;
  return 1;
}
