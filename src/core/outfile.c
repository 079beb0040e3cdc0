/* outfile.c: write-to-temporary-then-rename output files (see outfile.h). */
#include <config.h>

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "outfile.h"

struct aniso_outfile {
    FILE *fp;
    char *path;
    char *tmp;   /* NULL for standard output */
};

int
aniso_outfile_open(const char *path, aniso_outfile **out)
{
    aniso_outfile *f = calloc(1, sizeof *f);
    int fd;

    if (!f)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if (strcmp(path, "-") == 0) {
        f->fp = stdout;
        *out = f;
        return ANISO_SUCCESS;
    }
    f->path = strdup(path);
    f->tmp = malloc(strlen(path) + 16);
    if (!f->path || !f->tmp) {
        free(f->path);
        free(f->tmp);
        free(f);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    sprintf(f->tmp, "%s.tmp.XXXXXX", path);
    fd = mkstemp(f->tmp);
    if (fd < 0) {
        int e = errno;
        free(f->path);
        free(f->tmp);
        free(f);
        return aniso_error(ANISO_EIO, "%s: cannot create: %s", path, strerror(e));
    }
    /* mkstemp makes the file private; outputs are ordinary files. */
    {
        mode_t mask = umask(0);
        umask(mask);
        fchmod(fd, 0666 & ~mask);
    }
    f->fp = fdopen(fd, "w");
    if (!f->fp) {
        close(fd);
        unlink(f->tmp);
        free(f->path);
        free(f->tmp);
        free(f);
        return aniso_error(ANISO_EIO, "%s: cannot open: %s", path, strerror(errno));
    }
    *out = f;
    return ANISO_SUCCESS;
}

FILE *
aniso_outfile_stream(aniso_outfile *f)
{
    return f->fp;
}

void
aniso_outfile_abort(aniso_outfile *f)
{
    if (!f)
        return;
    if (f->tmp) {
        fclose(f->fp);
        unlink(f->tmp);
    } else {
        fflush(f->fp);
    }
    free(f->path);
    free(f->tmp);
    free(f);
}

int
aniso_outfile_commit(aniso_outfile *f)
{
    int status = ANISO_SUCCESS;

    if (!f->tmp) {
        if (fflush(f->fp) != 0 || ferror(f->fp))
            status = aniso_error(ANISO_EIO, "<stdout>: write error: %s", strerror(errno));
        free(f);
        return status;
    }
    if (fflush(f->fp) != 0 || ferror(f->fp)) {
        status = aniso_error(ANISO_EIO, "%s: write error: %s", f->path, strerror(errno));
        fclose(f->fp);
    } else if (fclose(f->fp) != 0) {
        status = aniso_error(ANISO_EIO, "%s: write error: %s", f->path, strerror(errno));
    } else if (rename(f->tmp, f->path) != 0) {
        status = aniso_error(ANISO_EIO, "%s: cannot rename into place: %s", f->path,
                             strerror(errno));
    }
    if (status)
        unlink(f->tmp);
    free(f->path);
    free(f->tmp);
    free(f);
    return status;
}

