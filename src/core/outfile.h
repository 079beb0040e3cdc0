/* outfile.h: output files that appear whole or not at all.
 *
 * Every file libaniso writes goes through a temporary file in the same
 * folder that is renamed into place on success, so an error or a full disk
 * never leaves a truncated output behind.
 */
#ifndef ANISO_OUTFILE_H
#define ANISO_OUTFILE_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct aniso_outfile aniso_outfile;

/* Open `path` for writing through a temporary file in the same folder
 * ("-" means standard output, written directly). */
/* *out is owned by the caller until aniso_outfile_commit or
 * aniso_outfile_abort frees it. */
/* The stream is owned by f: do not fclose it (commit or abort does). */
int aniso_outfile_open(const char *path, aniso_outfile **out);
FILE *aniso_outfile_stream(aniso_outfile *f);
/* Flush, close and rename into place; on any failure remove the temporary
 * file and return an error.  Frees f. */
int aniso_outfile_commit(aniso_outfile *f);
/* Abandon: remove the temporary file.  Frees f. */
void aniso_outfile_abort(aniso_outfile *f);

#ifdef __cplusplus
}
#endif

#endif
