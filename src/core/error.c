/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* error.c: per-thread error messages (see error.h). */
#include <config.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "error.h"
#include "numeric.h"

#define MSG_SIZE 1024

/* Per thread, so that concurrent realisations cannot garble each other's
 * messages. */
static _Thread_local char last_message[MSG_SIZE];

size_t
aniso_numeric_escape(const char *s, char *dst, size_t size, int keep_backslash)
{
    size_t i, o = 0;
    for (i = 0; s[i]; i++) {
        unsigned char c = (unsigned char) s[i];
        const char *esc = c == '\n' ? "\\n" : c == '\r' ? "\\r" : c == '\t' ? "\\t"
                          : c == '\\' && !keep_backslash ? "\\\\" : NULL;
        char hex[5];
        size_t w = 1;
        if (esc)
            w = 2;
        else if (c < 0x20 || c == 0x7f) {
            snprintf(hex, sizeof hex, "\\x%02x", c);
            esc = hex;
            w = 4;
        }
        if (dst && o + w < size)
            memcpy(dst + o, esc ? esc : (const char *) &s[i], w);
        else if (dst && o < size) {
            dst[o] = '\0';
            dst = NULL; /* full: only count from here */
        }
        o += w;
    }
    if (dst)
        dst[o < size ? o : size - 1] = '\0';
    return o;
}

/* A message is one line whatever it quotes: a file name or an exec:
 * string with a newline cannot add a line to standard error, a log or a
 * report (issue 23).  Formatted, then escaped into last_message. */
int
aniso_verror(int status, const char *fmt, va_list ap)
{
    char raw[MSG_SIZE];
    vsnprintf(raw, sizeof raw, fmt, ap);
    aniso_numeric_escape(raw, last_message, sizeof last_message, 1);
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

    char raw[MSG_SIZE];
    va_start(ap, fmt);
    vsnprintf(raw, sizeof raw, fmt, ap);
    va_end(ap);
    aniso_numeric_escape(raw, prefix, sizeof prefix, 1); /* the old message is escaped */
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

int
aniso_layout_check(uint64_t stamp, uint64_t own, const char *header, const char *where)
{
    if (stamp == own)
        return ANISO_SUCCESS;
    return aniso_error(ANISO_EINVAL, "%s: options for another layout of %s (stamp %016llx, this "
                       "libaniso's %016llx): rebuild the program against the installed "
                       "headers, and fill the options with its options_default",
                       where, header, (unsigned long long) stamp, (unsigned long long) own);
}

/* ---- initialisation -------------------------------------------------------- */

static pthread_once_t init_once = PTHREAD_ONCE_INIT;
static _Thread_local int thread_ready;

static void
init_process(void)
{
    /* GSL's handler is one global; NULL is its default, which aborts. */
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    if (old)
        gsl_set_error_handler(old);
}

void
aniso_init(void)
{
    pthread_once(&init_once, init_process);
    if (!thread_ready) {
        thread_ready = 1;
        aniso_numeric_clamp_threads();
    }
}

int
aniso_thread_cap(void)
{
    return aniso_numeric_thread_cap();
}

/* ---- the output limit -------------------------------------------------------- */

static size_t output_limit; /* 0: the default */

void
aniso_output_set_limit(size_t bytes)
{
    output_limit = bytes;
}

size_t
aniso_output_limit(void)
{
    return output_limit ? output_limit : ANISO_OUTPUT_LIMIT_DEFAULT;
}

/* bytes as "N.NN KiB/MiB/GiB" */
static void
human_size(double bytes, char *buf, size_t size)
{
    static const char *unit[] = { "bytes", "KiB", "MiB", "GiB", "TiB", "PiB" };
    size_t u = 0;
    while (bytes >= 1024.0 && u + 1 < sizeof unit / sizeof unit[0]) {
        bytes /= 1024.0;
        u++;
    }
    snprintf(buf, size, u ? "%.3g %s" : "%.0f %s", bytes, unit[u]);
}

int
aniso_output_check(double bytes, const char *what)
{
    const double lim = (double) aniso_output_limit();
    char need[32], have[32];
    if (!(bytes <= lim)) {
        human_size(bytes, need, sizeof need);
        human_size(lim, have, sizeof have);
        return aniso_error(ANISO_ENOMEM, "%s would be up to %s, more than the output limit "
                           "of %s (lower the size, or raise the limit with --max-output)",
                           what, need, have);
    }
    return ANISO_SUCCESS;
}

/* ---- the memory limit ------------------------------------------------------ */

static size_t memory_limit; /* 0: not yet decided */
static void (*memory_notice)(const char *line);

static size_t
physical_memory(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0)
        return (size_t) 16 << 30;
    if ((unsigned long) pages > SIZE_MAX / (unsigned long) page)
        return SIZE_MAX;
    return (size_t) pages * (size_t) page;
}

int
aniso_memory_parse(const char *s, size_t *bytes)
{
    char *end;
    double v, mult = 1.0;

    errno = 0;
    v = strtod(s, &end);
    if (end == s || errno || !(v > 0) || !isfinite(v))
        return aniso_error(ANISO_EINVAL, "memory size '%s' is not a positive number of bytes "
                           "(e.g. 4G, 512M)", s);
    switch (toupper((unsigned char) *end)) {
    case 'K': mult = 1024.0; end++; break;
    case 'M': mult = 1024.0 * 1024.0; end++; break;
    case 'G': mult = 1024.0 * 1024.0 * 1024.0; end++; break;
    case 'T': mult = 1024.0 * 1024.0 * 1024.0 * 1024.0; end++; break;
    default: break;
    }
    if (toupper((unsigned char) *end) == 'B' || (*end == 'i' && toupper((unsigned char) end[1]) == 'B'))
        end += *end == 'i' ? 2 : 1;
    if (*end)
        return aniso_error(ANISO_EINVAL, "memory size '%s': unknown suffix '%s' (use K, M, G "
                           "or T)", s, end);
    v *= mult;
    if (v < 1.0 || v >= 18446744073709551615.0)
        return aniso_error(ANISO_EINVAL, "memory size '%s' is out of range", s);
    *bytes = (size_t) v;
    return ANISO_SUCCESS;
}

void
aniso_memory_set_limit(size_t bytes)
{
    memory_limit = bytes;
}

size_t
aniso_memory_limit(void)
{
    size_t lim = memory_limit;
    if (lim == 0) {
        const char *env = getenv("ANISO_MAX_MEMORY");
        /* Half the machine by default: the other half is for the system,
         * temporary copies and other jobs; a user with a dedicated machine
         * raises it. */
        if (!env || !*env || aniso_memory_parse(env, &lim) != ANISO_SUCCESS)
            lim = physical_memory() / 2;
    }
    return lim;
}

void
aniso_memory_set_notice(void (*notice)(const char *line))
{
    memory_notice = notice;
}

int
aniso_memory_check(size_t count, size_t size, const char *what)
{
    size_t lim;
    double need = (double) count * (double) size;

    aniso_init(); /* every large allocation passes here first */
    lim = aniso_memory_limit();
    const double gib = 1024.0 * 1024.0 * 1024.0;

    if (size != 0 && (count > SIZE_MAX / size || count * size > lim))
        return aniso_error(ANISO_ENOMEM, "%s needs %.3g GiB, more than the memory limit of "
                           "%.3g GiB (lower the size, or raise the limit with --max-memory "
                           "or ANISO_MAX_MEMORY)", what, need / gib, (double) lim / gib);
    if (memory_notice && count * size > ANISO_MEMORY_NOTICE) {
        char line[300];
        snprintf(line, sizeof line, "%s will use about %.3g GiB of memory (limit %.3g GiB)",
                 what, need / gib, (double) lim / gib);
        memory_notice(line);
    }
    return ANISO_SUCCESS;
}
