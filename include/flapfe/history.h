/**
 * @file
 * flapfe/history.h - time-history recorder: a CSV file with one row per
 * flapfe_history_record() call: t, then (u, v, w) at each probe point, then
 * the six root loads (total, from the reactions) about ref. The header names
 * every column. Units: SI.
 */
#ifndef FLAPFE_HISTORY_H
#define FLAPFE_HISTORY_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/integrator.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque recorder. */
typedef struct flapfe_history flapfe_history;

/**
 * Creates (truncates) the CSV file `path` and writes its header. probes_xy
 * holds n_probes points (x, y) pairs (each must lie on the wing); ref may be
 * NULL (the body origin). The integrator is borrowed: it must outlive the
 * recorder. FLAPFE_EIO if the file cannot be written.
 */
FLAPFE_API int flapfe_history_create(const flapfe_integrator *integ, size_t n_probes,
                                     const double *probes_xy, const double ref[3], const char *path,
                                     flapfe_history **out);

/** Appends the row of the integrator's current state. */
FLAPFE_API int flapfe_history_record(flapfe_history *h);

/** Flushes and closes the file and frees the recorder; NULL is accepted.
 * FLAPFE_EIO if the last rows could not be written (the recorder is freed
 * either way). */
FLAPFE_API int flapfe_history_close(flapfe_history *h);

/** As flapfe_history_close, ignoring the status. */
FLAPFE_API void flapfe_history_free(flapfe_history *h);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_HISTORY_H */
