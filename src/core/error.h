/* error.h: status codes and the library's error reporting.
 *
 * Every libaniso function that can fail returns an int status: ANISO_SUCCESS
 * (0) or one of the codes below.  On failure it also records a one-line
 * message saying what went wrong and where (a file and line for user input,
 * the function otherwise), which aniso_error_message() returns.  The message
 * is per thread.  The library never prints and never exits.
 */
#ifndef ANISO_ERROR_H
#define ANISO_ERROR_H

#include <stdarg.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
    ANISO_SUCCESS = 0,
    ANISO_EINVAL = 1,   /* invalid argument (bad option value, bad N for a sampler) */
    ANISO_ENOMEM = 2,   /* allocation failed or size absurd */
    ANISO_EIO = 3,      /* file could not be opened, read or written */
    ANISO_EFORMAT = 4,  /* malformed input data */
    ANISO_EDOM = 5,     /* value outside its domain (NaN, outside [0,1)) */
    ANISO_ENOTSUP = 6,  /* combination not supported (dimension, sampler) */
    ANISO_ECHILD = 7,   /* a user command failed or timed out */
    ANISO_ENOCONV = 8,  /* a numerical method did not converge */
    ANISO_EFAILED = 9,  /* a checked claim failed */
    ANISO_EINTERNAL = 10 /* aniso contradicts itself (a self-check failed): a bug */
};

/* Record a formatted message for status and return status, so that a
 * failing function can write `return aniso_error(ANISO_EINVAL, ...)`. */
int aniso_error(int status, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Same with a va_list. */
int aniso_verror(int status, const char *fmt, va_list ap);

/* Prefix the current message with "prefix: ", keeping the status; used to
 * add context (a file name, a sampler) as an error travels up. */
int aniso_error_prefix(int status, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* The calling thread's last message ("" if none). */
const char *aniso_error_message(void);

/* Forget the calling thread's last message. */
void aniso_error_clear(void);

/* A short fixed description of a status code. */
const char *aniso_strerror(int status);

#ifdef __cplusplus
}
#endif

#endif
