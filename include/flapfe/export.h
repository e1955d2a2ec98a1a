/**
 * @file
 * flapfe/export.h - symbol export macro.
 *
 * Every public function carries FLAPFE_API. The library is built with hidden
 * visibility, so only these symbols are exported from the shared object.
 */
#ifndef FLAPFE_EXPORT_H
#define FLAPFE_EXPORT_H

#if defined(_WIN32) && defined(FLAPFE_SHARED)
#  if defined(FLAPFE_BUILDING)
#    define FLAPFE_API __declspec(dllexport)
#  else
#    define FLAPFE_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define FLAPFE_API __attribute__((visibility("default")))
#else
#  define FLAPFE_API
#endif

#endif /* FLAPFE_EXPORT_H */
