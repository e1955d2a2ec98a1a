/*
 * Private helpers shared by every layer: error reporting and checked
 * allocation. Nothing here knows a handle.
 */
#ifndef FLAPFE_CORE_H
#define FLAPFE_CORE_H

#include <stddef.h>

#include "flapfe/error.h"
#include "flapfe/export.h"

#if defined(__GNUC__) || defined(__clang__)
#define FLAPFE_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define FLAPFE_PRINTF(f, a)
#endif

/* The library's one pi. */
#define FLAPFE_PI 3.14159265358979323846

/* Records a printf-style detail message for this thread; returns status. */
int flapfe__fail(int status, const char *fmt, ...) FLAPFE_PRINTF(2, 3);

/* The detail message kept across a call that may fail inside and still
 * succeed (a cut-back step, a line search, a retried shift): a public call
 * saves it on entry and restores it when it returns FLAPFE_OK, so success
 * leaves flapfe_last_error() as the host last saw it. */
typedef struct flapfe__error_saved {
  char msg[512];
} flapfe__error_saved;
void flapfe__error_save(flapfe__error_saved *s);
void flapfe__error_restore(const flapfe__error_saved *s);
/* status, with "fn: " put before the detail message when status is a failure
 * whose message does not name a public function (an internal helper's). */
int flapfe__named(const char *fn, int status);

/* Every allocation of the library, through the host's allocator
 * (flapfe/alloc.h) or the C library's. */
/* Checked allocation: n * size bytes, zeroed; NULL on overflow or failure. */
void *flapfe__calloc(size_t n, size_t size);
/* size bytes, not zeroed; NULL on failure (size 0: 1 byte). */
void *flapfe__malloc(size_t size);
/* p (from flapfe__malloc / flapfe__calloc, old bytes long) resized to size
 * bytes; NULL on failure, p then unchanged. */
void *flapfe__realloc(void *p, size_t old, size_t size);
/* Frees what the three above gave; NULL is accepted. */
void flapfe__free(void *p);
/* 1 if the host set its allocator (flapfe_set_allocator): it manages the
 * memory, so allocations that cannot be routed to it are avoided. */
int flapfe__host_allocator(void);

/* a * b without overflow; returns 0 and sets *out, or -1 on overflow. */
int flapfe__mul_size(size_t a, size_t b, size_t *out);

/* An _options_init: copies the first min(size, dsize) bytes of the defaults
 * into dst (whose first member is size_t struct_size) and sets struct_size
 * to that; nothing if dst is NULL or size cannot hold struct_size. */
void flapfe__options_init(void *dst, size_t size, const void *defaults, size_t dsize);

/* Reads a host's struct (options, regions ...) over the defaults already in
 * dst (dsize bytes): src NULL keeps them; else src's struct_size (its first
 * member) must lie in [min, dsize] and that many bytes are copied, and dst's
 * struct_size becomes dsize. what names the argument in the error. */
int flapfe__options_take(void *dst, size_t dsize, const void *src, size_t min, const char *fn,
                        const char *what);

/* Output structs (root loads, aero loads, cycle peaks, step statistics):
 * their first member struct_size is the host's sizeof. check: dst is not
 * NULL and its struct_size is at least min (the first versioned layout);
 * put: copies src's members into dst up to min(dst's struct_size, dsize)
 * bytes, keeping dst's struct_size (call check first). */
int flapfe__output_check(const void *dst, size_t min, const char *fn, const char *what);
void flapfe__output_put(void *dst, const void *src, size_t dsize);

/* Dense vectors (vecops.c): x . y; the 2-norm; y[0 .. m-1] = W^T f for W
 * n x m column-major; f = W[:, 0 .. r-1] x. */
double flapfe__dot(const double *x, const double *y, size_t n);
double flapfe__norm2(const double *x, size_t n);
void flapfe__project_columns(const double *W, size_t n, size_t m, const double *f, double *y);
void flapfe__expand_columns(const double *W, size_t n, size_t r, const double *x, double *f);
/* y = R x (transpose 0) or R^T x (1) for R 3 x 3 column-major, NULL: the
 * identity (each y_i a sum over k from 0, as written out by hand); y must
 * not alias x. */
void flapfe__rotate3(const double *R, int transpose, const double x[3], double y[3]);
/* How far a 3 x 3 column-major R is from a rotation: *err = max |R^T R - I|,
 * *det = det R (a rotation: err ~ 0, det = 1). */
void flapfe__rotation_check(const double R[9], double *err, double *det);

/* 1 if every value in x[0..n-1] is finite. */
int flapfe__all_finite(const double *x, size_t n);

#define FLAPFE_CHECK_NULL(p, name)                                             \
  do {                                                                         \
    if ((p) == NULL)                                                           \
      return flapfe__fail(FLAPFE_EINVAL, "%s: argument '%s' is NULL",         \
                         __func__, name);                                      \
  } while (0)

#endif /* FLAPFE_CORE_H */
