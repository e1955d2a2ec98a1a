/**
 * @file
 * flapfe/sweep.h - running independent cases (a design sweep over flapping
 * frequency, amplitude, pitch phase, materials...) on several threads.
 *
 * Each case builds and frees its own handles (distinct handles may be used
 * from distinct threads; shared objects such as a mesh may be read by all),
 * so the results are independent of the thread count and of the order the
 * cases run in: bit-identical to a serial run.
 */
#ifndef FLAPFE_SWEEP_H
#define FLAPFE_SWEEP_H

#include <stddef.h>

#include "flapfe/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * One case: compute case `index` into `result` (result_size bytes of the
 * caller's array, zeroed before the call). Return FLAPFE_OK or a library
 * status (any other non-zero value counts as FLAPFE_ECALLBACK).
 */
typedef int (*flapfe_case_fn)(size_t index, void *result, void *user);

/**
 * Runs cases 0 .. n_cases-1 on n_threads threads (1: in the calling thread;
 * 0: two), writing case i's result at results + i * result_size. All cases
 * run even if some fail; the call returns the status of the lowest failing
 * case, its index in *failed (may be NULL; n_cases if none) and its detail
 * message, prefixed with the case, in flapfe_last_error().
 *
 * BLAS threads: the library never changes the BLAS's threading. A sweep that
 * fills the cores should run with the BLAS on one thread (OpenBLAS:
 * OPENBLAS_NUM_THREADS=1): OpenBLAS's pthread build otherwise starts its own
 * threads inside the cases' factorisations, which spin against the sweep's
 * (measured on 2 cores, the von Karman insect-wing job: 2 min 44 s against
 * 55 s).
 */
FLAPFE_API int flapfe_sweep_run(size_t n_cases, size_t n_threads, flapfe_case_fn fn,
                                void *results, size_t result_size, void *user,
                                size_t *failed);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_SWEEP_H */
