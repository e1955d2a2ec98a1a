/* Status texts and the thread-local detail message. */
#include <stdarg.h>
#include <stdio.h>

#include "core.h"

/* The only per-thread state of the library: the last failure's detail. */
static _Thread_local char last_error[512];

const char *flapfe_strerror(int status) {
  switch (status) {
#define FLAPFE_STATUS_CASE_(name, value, text) \
  case value:                                  \
    return text;
    FLAPFE_STATUS_LIST(FLAPFE_STATUS_CASE_)
#undef FLAPFE_STATUS_CASE_
  default:
    return "unknown status";
  }
}

const char *flapfe_last_error(void) { return last_error; }

int flapfe__fail(int status, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(last_error, sizeof last_error, fmt, ap);
  va_end(ap);
  return status;
}
