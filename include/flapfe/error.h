/**
 * @file
 * flapfe/error.h - status codes and error messages.
 *
 * Every fallible call returns an int status: FLAPFE_OK (0) on success, a
 * negative FLAPFE_E* value on failure. The numeric values are pinned forever;
 * new codes are only ever appended.
 *
 * flapfe_strerror() gives a static, generic text for a code.
 * flapfe_last_error() gives the detail of the last failure on the calling
 * thread (which argument, which element, which value). It is thread-local,
 * stays valid until the next failing call on the same thread, and is not
 * cleared by successful calls.
 *
 * The library never aborts, exits or prints.
 */
#ifndef FLAPFE_ERROR_H
#define FLAPFE_ERROR_H

#include "flapfe/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** X(name, value, generic message): one list generates the enum and the texts. */
#define FLAPFE_STATUS_LIST(X)                                                  \
  X(FLAPFE_OK, 0, "success")                                                   \
  X(FLAPFE_EINVAL, -1, "invalid argument")                                     \
  X(FLAPFE_ENOMEM, -2, "out of memory or size overflow")                       \
  X(FLAPFE_EMESH, -3, "invalid mesh")                                          \
  X(FLAPFE_EMATERIAL, -4, "invalid material or section")                       \
  X(FLAPFE_ELAPACK, -5, "linear algebra routine failed")                       \
  X(FLAPFE_ENOCONV, -6, "did not converge (an iteration, or not yet periodic)")\
  X(FLAPFE_ECALLBACK, -7, "user callback failed")                              \
  X(FLAPFE_ENONFINITE, -8, "non-finite value")                                 \
  X(FLAPFE_ESTATE, -9, "call not valid in the object's current state")         \
  X(FLAPFE_EIO, -10, "input/output error")                                     \
  X(FLAPFE_EUNSUPPORTED, -11, "not supported by this build or configuration")  \
  X(FLAPFE_ERANGE, -12, "index out of range")                                 \
  X(FLAPFE_EPARSE, -13, "malformed input file")                               \
  X(FLAPFE_EDIVERGED, -14, "the solution diverged")

/** (internal: one enum entry of the list) */
#define FLAPFE_STATUS_ENUM_ENTRY_(name, value, text) name = value,
/** Status codes. */
typedef enum flapfe_status {
  FLAPFE_STATUS_LIST(FLAPFE_STATUS_ENUM_ENTRY_)
  FLAPFE_STATUS_END_ = -15 /* one below the last code; not a status */
} flapfe_status;
#undef FLAPFE_STATUS_ENUM_ENTRY_

/** Generic static text for a status code ("unknown status" for others). */
FLAPFE_API const char *flapfe_strerror(int status);

/** Detail message of the last failure on this thread; "" if none yet. */
FLAPFE_API const char *flapfe_last_error(void);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_ERROR_H */
