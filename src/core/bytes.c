/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Copyright (C) 2026 the aniso authors; see COPYING. */
/* core/bytes.c: flat byte buffers (see bytes.h). */
#include <config.h>

#include <stdlib.h>
#include <string.h>

#include "bytes.h"
#include "error.h"

void
aniso_bytes_put(aniso_bytes_out *w, const void *x, size_t n)
{
    if (w->oom || n == 0)
        return;
    if (n > w->cap - w->len) {
        size_t cap = w->cap ? w->cap : 4096;
        unsigned char *np;
        while (cap - w->len < n) {
            if (cap > SIZE_MAX / 2) {
                w->oom = 1;
                return;
            }
            cap *= 2;
        }
        if (!(np = realloc(w->p, cap))) {
            w->oom = 1;
            return;
        }
        w->p = np;
        w->cap = cap;
    }
    memcpy(w->p + w->len, x, n);
    w->len += n;
}

void
aniso_bytes_put_u64(aniso_bytes_out *w, uint64_t v)
{
    aniso_bytes_put(w, &v, sizeof v);
}

void
aniso_bytes_put_array(aniso_bytes_out *w, const void *x, size_t n, size_t size)
{
    aniso_bytes_put_u64(w, x != NULL);
    if (!x)
        return;
    aniso_bytes_put_u64(w, n);
    aniso_bytes_put(w, x, n * size);
}

void
aniso_bytes_put_text(aniso_bytes_out *w, const char *s)
{
    aniso_bytes_put_array(w, s, s ? strlen(s) : 0, 1);
}

void
aniso_bytes_in_init(aniso_bytes_in *b, const void *p, size_t len, const char *who)
{
    b->p = p;
    b->len = p ? len : 0;
    b->pos = 0;
    b->st = ANISO_SUCCESS;
    b->who = who;
}

int
aniso_bytes_bad(aniso_bytes_in *b, int status, const char *what)
{
    if (!b->st)
        b->st = aniso_error(status, "%s: %s at byte %zu of %zu", b->who, what, b->pos, b->len);
    return b->st;
}

int
aniso_bytes_get(aniso_bytes_in *b, void *x, size_t n, const char *what)
{
    if (b->st) {
        memset(x, 0, n);
        return b->st;
    }
    if (n > b->len - b->pos) {
        memset(x, 0, n);
        return aniso_bytes_bad(b, ANISO_EFORMAT, what);
    }
    if (n)
        memcpy(x, b->p + b->pos, n);
    b->pos += n;
    return ANISO_SUCCESS;
}

uint64_t
aniso_bytes_get_u64(aniso_bytes_in *b, const char *what)
{
    uint64_t v = 0;
    aniso_bytes_get(b, &v, sizeof v, what);
    return v;
}

int
aniso_bytes_get_array(aniso_bytes_in *b, void **out, size_t *n, size_t want, size_t size,
                      size_t extra, const char *what)
{
    uint64_t present = aniso_bytes_get_u64(b, what), count;

    *out = NULL;
    if (n)
        *n = 0;
    if (b->st || present == 0)
        return b->st;
    count = aniso_bytes_get_u64(b, what);
    if (b->st)
        return b->st;
    if (present != 1 || count > (uint64_t) ((b->len - b->pos) / size)
        || (!n && count != (uint64_t) want))
        return aniso_bytes_bad(b, ANISO_EFORMAT, what);
    if (!(*out = malloc((count ? (size_t) count * size : size) + extra)))
        return aniso_bytes_bad(b, ANISO_ENOMEM, "out of memory");
    aniso_bytes_get(b, *out, (size_t) count * size, what);
    if (n)
        *n = (size_t) count;
    return b->st;
}

int
aniso_bytes_get_text(aniso_bytes_in *b, char **out, const char *what)
{
    size_t n;
    char *s;

    *out = NULL;
    if (aniso_bytes_get_array(b, (void **) &s, &n, 0, 1, 1, what))
        return b->st;
    if (!s)
        return ANISO_SUCCESS;
    s[n] = '\0';
    if (memchr(s, '\0', n)) {
        free(s);
        return aniso_bytes_bad(b, ANISO_EFORMAT, what);
    }
    *out = s;
    return ANISO_SUCCESS;
}
