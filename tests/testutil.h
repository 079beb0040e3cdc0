/* testutil.h: small helpers shared by the test suites. */
#ifndef ANISO_TESTUTIL_H
#define ANISO_TESTUTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Write `text` to a fresh temporary file; return its path (malloc'd). */
static inline char *
testutil_write_temp(const char *text)
{
    char *path = strdup("/tmp/aniso-test-XXXXXX");
    int fd = mkstemp(path);
    FILE *fp;
    if (fd < 0)
        return NULL;
    fp = fdopen(fd, "w");
    fputs(text, fp);
    fclose(fp);
    return path;
}

/* Remove and free a path from testutil_write_temp(). */
static inline void
testutil_remove(char *path)
{
    if (path) {
        unlink(path);
        free(path);
    }
}

#endif
