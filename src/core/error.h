/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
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
#include <stddef.h>
#include <stdint.h>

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
/* A per-thread buffer owned by the library, valid until this thread's next
 * error; do not free. */
const char *aniso_error_message(void);

/* Forget the calling thread's last message. */
void aniso_error_clear(void);

/* A short fixed description of a status code. */
/* A static string; do not free. */
const char *aniso_strerror(int status);

/* ---- initialisation -----------------------------------------------------
 *
 * aniso_init() makes the process and the calling thread safe for libaniso;
 * every entry point that allocates or starts threads (each large allocation
 * passes aniso_memory_check; plans, the scheduler, the samplers) calls it,
 * so a program need not, but may (it is cheap after the first call).  Once
 * per process (pthread_once, thread-safe): GSL's default error handler,
 * which prints and calls abort() on any error GSL reports (a special
 * function's underflow, an allocation), is switched off, since libaniso
 * checks every status GSL returns; a handler the program installed itself
 * before is left in place.  Once per thread: the OpenMP thread count is
 * clamped to a small multiple of the processors (OMP_NUM_THREADS=65535
 * crashed libgomp; see aniso_thread_cap). */
void aniso_init(void);

/* The most threads libaniso runs in one parallel region: 4 x the
 * processors this process may run on (at least 4).  OMP_NUM_THREADS and
 * omp_set_num_threads above it are lowered to it. */
int aniso_thread_cap(void);

/* ---- the memory limit ----------------------------------------------------
 *
 * Every large allocation (point sets, sampler output, spectra) is checked
 * against one process-wide limit before it is made, so an absurd request
 * fails at once with a message naming the limit instead of swapping or
 * being killed.  The default is half the machine's physical memory; the
 * environment variable ANISO_MAX_MEMORY (bytes, or with a K/M/G/T suffix)
 * and aniso_memory_set_limit() lower or raise it. */

/* Set the limit in bytes (0 restores the default). */
void aniso_memory_set_limit(size_t bytes);

/* The limit in bytes. */
size_t aniso_memory_limit(void);

/* Parse a size such as "4G", "512M", "1e9" or "1048576" (K/M/G/T are
 * binary: 1K = 1024); ANISO_EINVAL with a message for anything else. */
int aniso_memory_parse(const char *s, size_t *bytes);

/* ANISO_SUCCESS if `count` items of `size` bytes fit the limit, else
 * ANISO_ENOMEM with "WHAT needs N GiB, more than the memory limit of M GiB
 * (lower the size, or raise it with --max-memory or ANISO_MAX_MEMORY)";
 * `what` names the allocation.  Overflow-safe.  When the request is above
 * ANISO_MEMORY_NOTICE bytes and a notice function is set, it is called
 * with a one-line estimate first. */
int aniso_memory_check(size_t count, size_t size, const char *what);

/* Requests above this many bytes are announced to the notice function. */
#define ANISO_MEMORY_NOTICE ((size_t) 2 << 30)

/* ---- the output limit ----------------------------------------------------
 *
 * Outputs whose size the user's options set (a spectrum's CSV has
 * (2K+1)^2 rows: 2.5 GB at K = 4096) are checked before they are computed
 * against one process-wide cap, 1 GiB by default (the CLI's --max-output
 * SIZE sets it).  There is no environment variable. */
#define ANISO_OUTPUT_LIMIT_DEFAULT ((size_t) 1 << 30)

/* Set the cap in bytes (0 restores the default). */
void aniso_output_set_limit(size_t bytes);

/* The cap in bytes. */
size_t aniso_output_limit(void);

/* ANISO_SUCCESS if an output of at most `bytes` bytes fits the cap, else
 * ANISO_ENOMEM with "WHAT would be up to N GiB, more than the output limit
 * of M GiB (raise it with --max-output)". */
int aniso_output_check(double bytes, const char *what);

/* ---- layout stamps (doc/api.md, "ABI") -----------------------------------
 *
 * A public struct whose body a caller sees and that holds a fixed-size
 * text buffer belongs to a versioned layout: its module's header defines
 * ANISO_<MODULE>_LAYOUT (bumped by hand whenever one of those structs
 * changes in a way their sizes might not show) and a static inline
 * aniso_<module>_layout() that mixes it with the sizes of the structs, as
 * the caller's compiler sees them.  The module's options_default (static
 * inline too) stores the caller's stamp in the options' `layout` field and
 * every function taking those options compares it with the library's own:
 * another layout is refused with ANISO_EINVAL before anything is read or
 * written, so a program built against other headers gets a message, not
 * a corrupted result. */

/* One step of the stamp's mixing (FNV-1a over the sizes): h, mixed with v.
 * Static inline, so a stamp is computed by the caller's compiler. */
static inline uint64_t
aniso_layout_mix(uint64_t h, uint64_t v)
{
    return (h ^ v) * UINT64_C(1099511628211);
}


/* ANISO_SUCCESS when stamp (from the caller's options) is the library's
 * own, else ANISO_EINVAL with "WHERE: options for another layout of
 * HEADER (stamp ..., this libaniso's ...): rebuild the program against
 * the installed headers, and fill the options with
 * aniso_MODULE_options_default". */
int aniso_layout_check(uint64_t stamp, uint64_t own, const char *header, const char *where);

/* Install a function that receives one-line notices ("WHAT will use about
 * N GiB of memory"); the library itself never prints.  NULL removes it. */
void aniso_memory_set_notice(void (*notice)(const char *line));

#ifdef __cplusplus
}
#endif

#endif
