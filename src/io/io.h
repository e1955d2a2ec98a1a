/* I/O layer, private helpers shared by the file readers. */
#ifndef FLAPFE_IO_H
#define FLAPFE_IO_H

#include <stddef.h>

/* Reads the file `path` whole into *text (flapfe__free()), its length into *len;
 * fn names the public call for errors (FLAPFE_EIO, FLAPFE_ENOMEM). */
int flapfe__read_file(const char *path, const char *fn, char **text, size_t *len);

/* lexer.c: a position in a text with its line (from 1) and the public call
 * that reads it (for errors). */
typedef struct flapfe_lexer {
  const char *s, *end;
  size_t line;
  const char *fn;
} flapfe_lexer;

/* Skips white space, counting lines. */
void flapfe__lex_skip_space(flapfe_lexer *lx);
/* The run of non-space bytes at lx->s into buf (cap bytes with the NUL):
 * FLAPFE_EPARSE with the line if it is empty (the file ends: what names the
 * token expected), too long, or holds a NUL byte. */
int flapfe__lex_word(flapfe_lexer *lx, char *buf, size_t cap, const char *what);
/* A whole token as a finite real (underflow to a subnormal or 0 accepted,
 * overflow refused) / as an integer in lo..hi: 1 and *v set, or 0. */
int flapfe__parse_real(const char *text, double *v);
int flapfe__parse_long(const char *text, long lo, long hi, long *v);

#endif /* FLAPFE_IO_H */
