/* Status texts and the thread-local detail message. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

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

void flapfe__error_save(flapfe__error_saved *s) { memcpy(s->msg, last_error, sizeof s->msg); }

void flapfe__error_restore(const flapfe__error_saved *s) {
  memcpy(last_error, s->msg, sizeof last_error);
}

int flapfe__named(const char *fn, int status) {
  if (status == 0 || !strncmp(last_error, "flapfe_", 7)) return status;
  char tmp[sizeof last_error];
  memcpy(tmp, last_error, sizeof tmp);
  const size_t k = strlen(fn);
  if (k + 2 >= sizeof last_error) return status;
  memcpy(last_error, fn, k); /* "fn: " then the old message, cut to fit */
  last_error[k] = ':', last_error[k + 1] = ' ';
  const size_t room = sizeof last_error - k - 3, m0 = strlen(tmp), m = m0 < room ? m0 : room;
  memcpy(last_error + k + 2, tmp, m);
  last_error[k + 2 + m] = '\0';
  return status;
}
