/* Shared by the benchmarks: a monotonic wall clock. */
#ifndef FLAPFE_BENCH_UTIL_H
#define FLAPFE_BENCH_UTIL_H

#include <time.h>

static inline double bench_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#endif
