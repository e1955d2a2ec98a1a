/* I/O layer, private helpers shared by the file readers. */
#ifndef FLAPFE_IO_H
#define FLAPFE_IO_H

#include <stddef.h>

/* Reads the file `path` whole into *text (free()), its length into *len;
 * fn names the public call for errors (FLAPFE_EIO, FLAPFE_ENOMEM). */
int flapfe_read_file(const char *path, const char *fn, char **text, size_t *len);

#endif /* FLAPFE_IO_H */
