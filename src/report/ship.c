/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report/ship.c: a finished report folder and its result as one byte
 * buffer, and back into place.  Under MPI, aniso_report_many makes each
 * sampler's whole report an item of aniso_sched_run_bytes: the rank that
 * takes it builds the folder in a private place (aniso_rpt_make_private_dir),
 * packs it here and drops it; rank 0, the only writer, unpacks every
 * report into a temporary folder beside its final place and renames it
 * there, as a report made in one process is.
 *
 * Layout: a magic and a version; the report's status and message (a
 * sampler that could not be reported travels as that, without files);
 * then the result's fields, and the folder's plain files in name order,
 * each a name and its bytes.  Every count is checked against the bytes
 * left, and a name must be a plain file name (no '/', not "." or ".."),
 * so a damaged buffer is an ANISO_EFORMAT error and never writes outside
 * the report's folder. */
#include <config.h>

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../core/bytes.h"
#include "../core/sched.h"
#include "internal.h"

#define SHIP_MAGIC "aniso-rf"
#define SHIP_VERSION 1u

/* ---- packing ------------------------------------------------------------------------- */

static int
cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *) a, *(char *const *) b);
}

/* The names of folder's entries (malloc'ed, sorted), *n of them. */
static int
list_folder(const char *folder, char ***names, size_t *n)
{
    DIR *d = opendir(folder);
    struct dirent *e;
    char **v = NULL, **nv;
    size_t cap = 0;
    int st = ANISO_SUCCESS;

    *names = NULL;
    *n = 0;
    if (!d)
        return aniso_error(ANISO_EIO, "cannot read folder '%s': %s", folder, strerror(errno));
    while (!st && (e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        if (*n == cap) {
            cap = cap ? 2 * cap : 64;
            if (!(nv = realloc(v, cap * sizeof *v))) {
                st = aniso_error(ANISO_ENOMEM, "out of memory");
                break;
            }
            v = nv;
        }
        if (!(v[*n] = strdup(e->d_name)))
            st = aniso_error(ANISO_ENOMEM, "out of memory");
        else
            (*n)++;
    }
    closedir(d);
    if (*n)
        qsort(v, *n, sizeof *v, cmp_names);
    *names = v;
    return st;
}

/* File folder/name, a plain file, appended as its name and bytes. */
static int
put_file(aniso_bytes_out *w, const char *folder, const char *name)
{
    char *path = aniso_rpt_path_join(folder, name), chunk[65536];
    struct stat sb;
    size_t got, total = 0;
    FILE *f;
    int st = ANISO_SUCCESS;

    if (!path)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if (lstat(path, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        st = aniso_error(ANISO_EINTERNAL, "report folder entry '%s' is not a plain file", path);
        goto done;
    }
    if (!(f = fopen(path, "rb"))) {
        st = aniso_error(ANISO_EIO, "cannot read '%s': %s", path, strerror(errno));
        goto done;
    }
    aniso_bytes_put_text(w, name);
    aniso_bytes_put_u64(w, (uint64_t) sb.st_size);
    while ((got = fread(chunk, 1, sizeof chunk, f)) > 0) {
        aniso_bytes_put(w, chunk, got);
        total += got;
    }
    if (ferror(f) || total != (size_t) sb.st_size)
        st = aniso_error(ANISO_EIO, "cannot read '%s': %s", path,
                         ferror(f) ? strerror(errno) : "it changed while being read");
    fclose(f);
done:
    free(path);
    return st;
}

static void
put_result(aniso_bytes_out *w, const aniso_report_result *r)
{
    size_t i;

    aniso_bytes_put_text(w, r->name);
    aniso_bytes_put_u64(w, r->problems);
    for (i = 0; i < r->problems; i++)
        aniso_bytes_put_text(w, r->messages[i]);
    aniso_bytes_put_u64(w, r->verdicts);
    aniso_bytes_put_u64(w, r->pass);
    aniso_bytes_put_u64(w, r->fail);
    aniso_bytes_put_u64(w, r->inconclusive);
    aniso_bytes_put(w, &r->seconds, sizeof r->seconds);
}

int
aniso_rpt_ship_pack(int status, const char *msg, const char *folder,
                    const aniso_report_result *r, void **buf, size_t *len)
{
    aniso_bytes_out w = { NULL, 0, 0, 0 };
    char **names = NULL;
    size_t n = 0, i;
    int st = ANISO_SUCCESS;

    *buf = NULL;
    *len = 0;
    aniso_bytes_put(&w, SHIP_MAGIC, 8);
    aniso_bytes_put_u64(&w, SHIP_VERSION);
    aniso_bytes_put_u64(&w, (uint64_t) (int64_t) status);
    aniso_bytes_put_text(&w, status ? (msg ? msg : aniso_strerror(status)) : NULL);
    if (!status) {
        if (!folder || !r) {
            free(w.p);
            return aniso_error(ANISO_EINVAL, "aniso_rpt_ship_pack: no folder or no result");
        }
        put_result(&w, r);
        st = list_folder(folder, &names, &n);
        aniso_bytes_put_u64(&w, n);
        for (i = 0; i < n && !st; i++)
            st = put_file(&w, folder, names[i]);
        for (i = 0; i < n; i++)
            free(names[i]);
        free(names);
    }
    if (!st && w.oom)
        st = aniso_error(ANISO_ENOMEM, "out of memory packing the report of %s (%zu bytes so "
                                       "far)", r ? r->name : "a sampler", w.len);
    if (st) {
        free(w.p);
        return st;
    }
    *buf = w.p;
    *len = w.len;
    return ANISO_SUCCESS;
}

/* ---- unpacking ----------------------------------------------------------------------- */

static int
get_result(aniso_bytes_in *b, aniso_report_result *r)
{
    char *name = NULL;
    uint64_t np;
    size_t i;

    if (aniso_bytes_get_text(b, &name, "result name") || !name)
        return b->st ? b->st : aniso_bytes_bad(b, ANISO_EFORMAT, "result name missing");
    snprintf(r->name, sizeof r->name, "%s", name);
    free(name);
    np = aniso_bytes_get_u64(b, "problem count");
    /* each message takes at least its 8-byte presence flag */
    if (!b->st && np > (b->len - b->pos) / 8)
        return aniso_bytes_bad(b, ANISO_EFORMAT, "problem count beyond the buffer");
    if (np && !(r->messages = calloc((size_t) np, sizeof *r->messages)))
        return aniso_bytes_bad(b, ANISO_ENOMEM, "out of memory");
    for (i = 0; i < np && !b->st; i++)
        if (!aniso_bytes_get_text(b, &r->messages[i], "problem message") && !r->messages[i])
            aniso_bytes_bad(b, ANISO_EFORMAT, "problem message missing");
    r->problems = i;
    r->verdicts = (size_t) aniso_bytes_get_u64(b, "verdict count");
    r->pass = (size_t) aniso_bytes_get_u64(b, "pass count");
    r->fail = (size_t) aniso_bytes_get_u64(b, "fail count");
    r->inconclusive = (size_t) aniso_bytes_get_u64(b, "inconclusive count");
    aniso_bytes_get(b, &r->seconds, sizeof r->seconds, "seconds");
    return b->st;
}

/* A file name that stays inside its folder. */
static int
plain_name(const char *s)
{
    return *s && strcmp(s, ".") && strcmp(s, "..") && !strchr(s, '/');
}

/* data[0..size-1] as file tmp/name, checked to the close. */
static int
write_file(const char *tmp, const char *name, const unsigned char *data, size_t size)
{
    char *path = aniso_rpt_path_join(tmp, name);
    FILE *f;
    int st = ANISO_SUCCESS;

    if (!path)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if (!(f = fopen(path, "wb")))
        st = aniso_error(ANISO_EIO, "cannot create '%s': %s", path, strerror(errno));
    else {
        if (size && fwrite(data, 1, size, f) != size)
            st = aniso_error(ANISO_EIO, "cannot write '%s': %s", path, strerror(errno));
        if (fclose(f) != 0 && !st)
            st = aniso_error(ANISO_EIO, "cannot write '%s': %s", path, strerror(errno));
    }
    free(path);
    return st;
}

/* The files that follow in b, each checked, written into tmp when tmp is
 * not NULL (the root) and skipped otherwise. */
static int
get_files(aniso_bytes_in *b, const char *tmp)
{
    uint64_t n = aniso_bytes_get_u64(b, "file count"), size, i;
    char *name;
    int st = ANISO_SUCCESS;

    for (i = 0; i < n && !b->st && !st; i++) {
        if (aniso_bytes_get_text(b, &name, "file name"))
            break;
        if (!name || !plain_name(name)) {
            free(name);
            return aniso_bytes_bad(b, ANISO_EFORMAT, "a file name that is not a plain name");
        }
        size = aniso_bytes_get_u64(b, "file size");
        if (!b->st && size > (uint64_t) (b->len - b->pos))
            aniso_bytes_bad(b, ANISO_EFORMAT, "a file beyond the buffer");
        if (!b->st && tmp)
            st = write_file(tmp, name, b->p + b->pos, (size_t) size);
        if (!b->st)
            b->pos += (size_t) size;
        free(name);
    }
    return b->st ? b->st : st;
}

/* The header, status and message of a shipped report. */
static int
get_head(aniso_bytes_in *b, int *status, char **msg)
{
    char magic[8];
    int64_t s;

    aniso_bytes_get(b, magic, sizeof magic, "header");
    if (!b->st && memcmp(magic, SHIP_MAGIC, 8))
        return aniso_bytes_bad(b, ANISO_EFORMAT, "not a packed report (bad magic)");
    if (aniso_bytes_get_u64(b, "header") != SHIP_VERSION && !b->st)
        return aniso_bytes_bad(b, ANISO_EFORMAT, "packed by another version of aniso");
    s = (int64_t) aniso_bytes_get_u64(b, "status");
    if (!b->st && (s < INT_MIN || s > INT_MAX))
        return aniso_bytes_bad(b, ANISO_EFORMAT, "status out of range");
    *status = (int) s;
    if (!aniso_bytes_get_text(b, msg, "message") && *status && !*msg)
        aniso_bytes_bad(b, ANISO_EFORMAT, "a failed report without its message");
    return b->st;
}

int
aniso_rpt_ship_unpack(const void *buf, size_t len, const char *dir, int *status, char **msg,
                      aniso_report_result **out)
{
    aniso_bytes_in b;
    aniso_report_result *r = NULL;
    char *tmp = NULL;
    int lock = -1, st;

    *status = ANISO_SUCCESS;
    *msg = NULL;
    *out = NULL;
    aniso_bytes_in_init(&b, buf, len, "aniso_rpt_ship_unpack");
    if ((st = get_head(&b, status, msg)) || *status)
        return st;
    if (!(r = calloc(1, sizeof *r)))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if ((st = get_result(&b, r)))
        goto fail;
    if (aniso_sched_is_root() && (st = aniso_rpt_make_temp_dir(dir, &tmp, &lock)))
        goto fail;
    if ((st = get_files(&b, tmp)))
        goto fail;
    if (b.pos != b.len) {
        st = aniso_bytes_bad(&b, ANISO_EFORMAT, "bytes left over after the report");
        goto fail;
    }
    if (tmp && (st = aniso_rpt_install_dir(tmp, dir)))
        goto fail;
    free(tmp);
    tmp = NULL;
    r->dir = strdup(dir);
    r->index = aniso_rpt_path_join(dir, "index.html");
    if (!r->dir || !r->index) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto fail;
    }
    if (lock > 0)
        close(lock);
    *out = r;
    return ANISO_SUCCESS;
fail:
    if (tmp) {
        aniso_rpt_remove_tree(tmp);
        free(tmp);
    }
    if (lock > 0)
        close(lock);
    aniso_report_result_free(r);
    free(*msg);
    *msg = NULL;
    *status = ANISO_SUCCESS;
    return st;
}
