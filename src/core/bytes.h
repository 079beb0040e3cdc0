/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Copyright (C) 2026 the aniso authors; see COPYING. */
/* core/bytes.h: flat byte buffers for results that travel between MPI
 * ranks (aniso_sched_run_bytes): a growing writer and a bounds-checked
 * reader of plain data, 64-bit counts and arrays.  Internal to libaniso
 * (not installed); verify/pack.c and report/ship.c are written with it.
 *
 * The writer records running out of memory instead of failing each call,
 * so a packer writes everything and checks `oom` once.  The reader keeps
 * its first error (a message naming the reader's `who`, what was being
 * read and the byte offset) and every later call does nothing, so an
 * unpacker reads on and checks `st` where it must. */
#ifndef ANISO_BYTES_H
#define ANISO_BYTES_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    unsigned char *p;   /* malloc'ed; the caller takes it or frees it */
    size_t len, cap;
    int oom;            /* 1 once an allocation failed */
} aniso_bytes_out;

typedef struct {
    const unsigned char *p;
    size_t len, pos;
    int st;             /* the first error, or 0 */
    const char *who;    /* the function named in messages */
} aniso_bytes_in;

/* Append n bytes of x. */
void aniso_bytes_put(aniso_bytes_out *w, const void *x, size_t n);

/* Append v as 8 bytes (this machine's order: the buffers are for
 * processes of one build). */
void aniso_bytes_put_u64(aniso_bytes_out *w, uint64_t v);

/* An array of n elements of size bytes, or its absence (x NULL): a
 * presence flag, the count, the bytes. */
void aniso_bytes_put_array(aniso_bytes_out *w, const void *x, size_t n, size_t size);

/* A text (without its NUL) as an array of chars; NULL is absent. */
void aniso_bytes_put_text(aniso_bytes_out *w, const char *s);

/* A reader of len bytes at p for function `who`. */
void aniso_bytes_in_init(aniso_bytes_in *b, const void *p, size_t len, const char *who);

/* Record an error (status, "WHO: WHAT at byte POS of LEN") unless one is
 * recorded; returns the recorded status. */
int aniso_bytes_bad(aniso_bytes_in *b, int status, const char *what);

/* The next n bytes into x (zeroed when they are not there: ANISO_EFORMAT). */
int aniso_bytes_get(aniso_bytes_in *b, void *x, size_t n, const char *what);

/* The next 8-byte integer (0 after an error). */
uint64_t aniso_bytes_get_u64(aniso_bytes_in *b, const char *what);

/* An array written by aniso_bytes_put_array into *out (malloc'ed, room
 * for at least one element, so that a present empty array is not NULL;
 * NULL when absent), its count into *n, or, with n NULL, a count that
 * must equal want.  The count is checked against the bytes left before
 * anything is allocated; extra: bytes allocated beyond the data (a
 * text's NUL, which the caller stores). */
int aniso_bytes_get_array(aniso_bytes_in *b, void **out, size_t *n, size_t want, size_t size,
                          size_t extra, const char *what);

/* A text written by aniso_bytes_put_text, NUL-terminated, into *out
 * (malloc'ed; NULL when absent).  A text holding a NUL is ANISO_EFORMAT. */
int aniso_bytes_get_text(aniso_bytes_in *b, char **out, const char *what);

#endif /* ANISO_BYTES_H */
