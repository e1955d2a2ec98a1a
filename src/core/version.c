/* Run-time version: compiled from the same generated header as hosts use. */
#include "flapfe/version.h"

const char *flapfe_version_string(void) { return FLAPFE_VERSION_STRING; }
int flapfe_version_number(void) { return FLAPFE_VERSION_NUMBER; }
