/*
 * Cubic splines through samples (spline.c), private: C2 interpolation of
 * several series on one set of knots, with natural, rest (zero slope) or
 * periodic ends, and analytic first and second derivatives. For the
 * measured-kinematics tables.
 */
#ifndef FLAPFE_SPLINE_H
#define FLAPFE_SPLINE_H

#include <stddef.h>

#include "flapfe/kinematics.h" /* flapfe_table_ends */

typedef struct flapfe_spline {
  size_t n, ns;   /* knots, series */
  int ends;       /* a flapfe_table_ends */
  double period;  /* periodic: the knots cover [t0, t0 + period) */
  double *t;      /* n knots, increasing */
  double *y, *m;  /* ns x n values and second derivatives */
} flapfe_spline;

/* Builds the spline (copies t and y, ns series of n values each, series k at
 * y + k n); returns a flapfe status (the caller's fn names errors). */
int flapfe__spline_build(flapfe_spline *s, size_t n, const double *t, size_t ns, const double *y,
                        int ends, double period, const char *fn);
void flapfe__spline_free(flapfe_spline *s);
/* Values, first and second derivatives of every series at t into v, d, dd
 * (ns each, any may be NULL); -1 if t lies outside a non-periodic table. */
int flapfe__spline_eval(const flapfe_spline *s, double t, double *v, double *d, double *dd);

#endif /* FLAPFE_SPLINE_H */
