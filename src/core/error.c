/* error.c: per-thread error messages (see error.h). */
#include <config.h>

#include <stdio.h>
#include <string.h>

#include "error.h"

#define MSG_SIZE 1024

/* Per thread, so that concurrent realisations cannot garble each other's
 * messages. */
static _Thread_local char last_message[MSG_SIZE];

int
aniso_verror(int status, const char *fmt, va_list ap)
{
    vsnprintf(last_message, sizeof last_message, fmt, ap);
    return status;
}

int
aniso_error(int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    aniso_verror(status, fmt, ap);
    va_end(ap);
    return status;
}

int
aniso_error_prefix(int status, const char *fmt, ...)
{
    char prefix[MSG_SIZE];
    char old[MSG_SIZE];
    va_list ap;

    va_start(ap, fmt);
    vsnprintf(prefix, sizeof prefix, fmt, ap);
    va_end(ap);
    memcpy(old, last_message, sizeof old);
    {
        /* Joined in a buffer large enough for both, then cut to size. */
        char joined[2 * MSG_SIZE + 2];
        snprintf(joined, sizeof joined, "%s: %s", prefix, old);
        memcpy(last_message, joined, MSG_SIZE - 1);
        last_message[MSG_SIZE - 1] = '\0';
    }
    return status;
}

const char *
aniso_error_message(void)
{
    return last_message;
}

void
aniso_error_clear(void)
{
    last_message[0] = '\0';
}

const char *
aniso_strerror(int status)
{
    switch (status) {
    case ANISO_SUCCESS: return "success";
    case ANISO_EINVAL: return "invalid argument";
    case ANISO_ENOMEM: return "out of memory";
    case ANISO_EIO: return "input/output error";
    case ANISO_EFORMAT: return "malformed input";
    case ANISO_EDOM: return "value out of domain";
    case ANISO_ENOTSUP: return "not supported";
    case ANISO_ECHILD: return "user command failed";
    case ANISO_ENOCONV: return "no convergence";
    case ANISO_EFAILED: return "check failed";
    case ANISO_EINTERNAL: return "internal error";
    default: return "unknown error";
    }
}
