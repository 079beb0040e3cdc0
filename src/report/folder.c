/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report/folder.c: the report folder: built under a hidden temporary name
 * beside its final place (locked while the run lives, so that a later run
 * can remove the stale ones), written atomically, and renamed into place. */
#include <config.h>

#ifndef _GNU_SOURCE
#define _GNU_SOURCE 1
#endif

#include <dirent.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../core/sched.h"
#include "internal.h"

char *
aniso_rpt_path_join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s/%s", a, b);
    return s;
}

/* Remove a folder tree (no symbolic link is followed). */
int
aniso_rpt_remove_tree(const char *path)
{
    struct stat sb;
    DIR *d;
    struct dirent *e;
    int st = 0;
    if (lstat(path, &sb) != 0)
        return errno == ENOENT ? 0 : -1;
    if (!S_ISDIR(sb.st_mode))
        return unlink(path);
    d = opendir(path);
    if (!d)
        return -1;
    while ((e = readdir(d))) {
        char *p;
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        p = aniso_rpt_path_join(path, e->d_name);
        if (!p || aniso_rpt_remove_tree(p) != 0)
            st = -1;
        free(p);
    }
    closedir(d);
    if (rmdir(path) != 0)
        st = -1;
    return st;
}

/* mkdir -p. */
int
aniso_rpt_make_dirs(const char *path)
{
    char *p = strdup(path), *s;
    struct stat sb;
    if (!p)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (s = p + 1; *s; s++) {
        if (*s != '/')
            continue;
        *s = '\0';
        if (mkdir(p, 0777) != 0 && errno != EEXIST) {
            int e = errno;
            free(p);
            return aniso_error(ANISO_EIO, "cannot create folder '%s': %s", path, strerror(e));
        }
        *s = '/';
    }
    if (mkdir(p, 0777) != 0 && errno != EEXIST) {
        int e = errno;
        free(p);
        return aniso_error(ANISO_EIO, "cannot create folder '%s': %s", path, strerror(e));
    }
    free(p);
    if (stat(path, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return aniso_error(ANISO_EIO, "'%s' is not a folder", path);
    return ANISO_SUCCESS;
}

/* Split dir into its parent and last component (malloc'ed). */
int
aniso_rpt_split_dir(const char *dir, char **parent, char **base)
{
    char *d = strdup(dir), *slash;
    size_t n;
    if (!d)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    n = strlen(d);
    while (n > 1 && d[n - 1] == '/')
        d[--n] = '\0';
    slash = strrchr(d, '/');
    if (!slash) {
        *parent = strdup(".");
        *base = strdup(d);
    } else if (slash == d) {
        *parent = strdup("/");
        *base = strdup(slash + 1);
    } else {
        *slash = '\0';
        *parent = strdup(d);
        *base = strdup(slash + 1);
    }
    free(d);
    if (!*parent || !*base || !**base || strcmp(*base, ".") == 0 || strcmp(*base, "..") == 0) {
        int bad = *parent && *base;
        free(*parent);
        free(*base);
        *parent = *base = NULL;
        return bad ? aniso_error(ANISO_EINVAL, "report folder '%s': give a folder name", dir)
                   : aniso_error(ANISO_ENOMEM, "out of memory");
    }
    return ANISO_SUCCESS;
}

/* Whether name is a temporary folder of an earlier run for base
 * (".BASE.tmp-XXXXXX" or its ".old"), or with base NULL a private folder
 * of a rank ("aniso-rankR-XXXXXX", aniso_rpt_make_private_dir). */
static int
temp_name(const char *name, const char *base)
{
    size_t nb, n = strlen(name);

    if (!base) {
        const char *p = name + 10;
        if (strncmp(name, "aniso-rank", 10) != 0 || !*p)
            return 0;
        while (*p >= '0' && *p <= '9')
            p++;
        return p > name + 10 && *p == '-' && strlen(p + 1) == 6;
    }
    nb = strlen(base);
    if (n < nb + 6 + 6 || name[0] != '.' || strncmp(name + 1, base, nb) != 0
        || strncmp(name + 1 + nb, ".tmp-", 5) != 0)
        return 0;
    n -= nb + 6;
    return n == 6 || (n == 10 && strcmp(name + nb + 12, ".old") == 0);
}

/* Remove the temporary folders of earlier runs in parent (temp_name with
 * base) that were interrupted: a folder is stale when no process holds
 * its lock (see make_temp_dir).  Only this user's folders are touched. */
static void
remove_stale_temps(const char *parent, const char *base)
{
    DIR *d = opendir(parent);
    struct dirent *e;
    struct stat sb;

    if (!d)
        return;
    while ((e = readdir(d))) {
        char *p;
        int fd;
        if (!temp_name(e->d_name, base) || !(p = aniso_rpt_path_join(parent, e->d_name)))
            continue;
        fd = open(p, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (fd >= 0) {
            if (fstat(fd, &sb) == 0 && sb.st_uid == geteuid() && flock(fd, LOCK_EX | LOCK_NB) == 0)
                aniso_rpt_remove_tree(p);
            close(fd);
        }
        free(p);
    }
    closedir(d);
}

/* Lock folder t while this process lives (the kernel drops the lock if it
 * dies), so that a later run can tell a live temporary folder from a stale
 * one; *lock: the descriptor, or -1 when the lock could not be taken. */
static void
lock_dir(const char *t, int *lock)
{
    *lock = open(t, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (*lock >= 0 && flock(*lock, LOCK_EX | LOCK_NB) != 0) {
        close(*lock);
        *lock = -1;
    }
}

int
aniso_rpt_make_private_dir(char **tmp, int *lock)
{
    const char *td = getenv("TMPDIR");
    size_t n;
    char *t;

    if (!td || !*td)
        td = "/tmp";
    n = strlen(td) + 32;
    if (!(t = malloc(n)))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    /* the private folders a rank killed by another's failure left */
    remove_stale_temps(td, NULL);
    snprintf(t, n, "%s/aniso-rank%d-XXXXXX", td, aniso_sched_rank());
    if (!mkdtemp(t)) {
        int e = errno;
        free(t);
        return aniso_error(ANISO_EIO, "cannot create a temporary folder in %s: %s", td,
                           strerror(e));
    }
    lock_dir(t, lock);
    *tmp = t;
    return ANISO_SUCCESS;
}

/* A new temporary folder beside dir for building it, locked (*lock: its
 * descriptor, or -1) while this run lives. */
int
aniso_rpt_make_temp_dir(const char *dir, char **tmp, int *lock)
{
    char *parent = NULL, *base = NULL, *t;
    size_t n;
    mode_t um;
    int st;

    /* Under MPI only the root writes (core/sched.h): another rank builds
     * in a private folder under $TMPDIR, never beside dir, and drops it. */
    if (!aniso_sched_is_root())
        return aniso_rpt_make_private_dir(tmp, lock);
    if ((st = aniso_rpt_split_dir(dir, &parent, &base)))
        return st;
    if ((st = aniso_rpt_make_dirs(parent))) {
        free(parent);
        free(base);
        return st;
    }
    n = strlen(parent) + strlen(base) + 16;
    t = malloc(n);
    if (!t) {
        free(parent);
        free(base);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    remove_stale_temps(parent, base);
    snprintf(t, n, "%s/.%s.tmp-XXXXXX", parent, base);
    free(parent);
    free(base);
    if (!mkdtemp(t)) {
        int e = errno;
        free(t);
        return aniso_error(ANISO_EIO, "cannot create a temporary folder beside '%s': %s", dir,
                           strerror(e));
    }
    um = umask(0);
    umask(um);
    chmod(t, 0777 & ~um);
    lock_dir(t, lock);
    *tmp = t;
    return ANISO_SUCCESS;
}

/* Move the finished folder tmp to dir, replacing an older dir. */
int
aniso_rpt_install_dir(const char *tmp, const char *dir)
{
    struct stat sb;
    if (!aniso_sched_is_root()) /* see aniso_rpt_make_temp_dir */
        return aniso_rpt_remove_tree(tmp) == 0
                   ? ANISO_SUCCESS
                   : aniso_error(ANISO_EIO, "cannot remove '%s': %s", tmp, strerror(errno));
    if (lstat(dir, &sb) != 0) {
        if (rename(tmp, dir) != 0)
            return aniso_error(ANISO_EIO, "cannot rename '%s' to '%s': %s", tmp, dir,
                               strerror(errno));
        return ANISO_SUCCESS;
    }
    if (!S_ISDIR(sb.st_mode))
        return aniso_error(ANISO_EIO, "'%s' exists and is not a folder", dir);
#if defined(RENAME_EXCHANGE)
    if (renameat2(AT_FDCWD, tmp, AT_FDCWD, dir, RENAME_EXCHANGE) == 0) {
        aniso_rpt_remove_tree(tmp); /* now the old report */
        return ANISO_SUCCESS;
    }
#endif
    {
        size_t n = strlen(tmp) + 8;
        char *old = malloc(n);
        if (!old)
            return aniso_error(ANISO_ENOMEM, "out of memory");
        snprintf(old, n, "%s.old", tmp);
        if (rename(dir, old) != 0) {
            int e = errno;
            free(old);
            return aniso_error(ANISO_EIO, "cannot move the old '%s' aside: %s", dir,
                               strerror(e));
        }
        if (rename(tmp, dir) != 0) {
            int e = errno;
            rename(old, dir);
            free(old);
            return aniso_error(ANISO_EIO, "cannot rename '%s' to '%s': %s", tmp, dir,
                               strerror(e));
        }
        aniso_rpt_remove_tree(old);
        free(old);
    }
    return ANISO_SUCCESS;
}

const char *
aniso_report_folder_name(const char *spec)
{
    static _Thread_local char buf[80];
    const char *s = spec;
    size_t k = 0;
    int dash = 0;
    if (!s || !*s)
        return "report";
    for (; *s && k < sizeof buf - 1; s++) {
        char ch = *s;
        int ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9')
                 || ch == '_' || ch == '.';
        if (ok) {
            if (ch == '.' && k == 0)
                continue;
            buf[k++] = ch;
            dash = 0;
        } else if (!dash && k) {
            buf[k++] = '-';
            dash = 1;
        }
    }
    while (k && (buf[k - 1] == '-' || buf[k - 1] == '.'))
        k--;
    buf[k] = '\0';
    return k ? buf : "report";
}

int
aniso_rpt_write_json_file(const char *dir, const char *name, const json_t *doc)
{
    char *path = aniso_rpt_path_join(dir, name);
    aniso_outfile *f;
    int st;
    if (!path)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if ((st = aniso_outfile_open(path, &f))) {
        free(path);
        return st;
    }
    errno = 0;
    if (json_dumpf(doc, aniso_outfile_stream(f), JSON_INDENT(1) | JSON_PRESERVE_ORDER
                                                     | JSON_REAL_PRECISION(17)) != 0
        || fputc('\n', aniso_outfile_stream(f)) == EOF) {
        int e = errno;
        aniso_outfile_abort(f);
        st = aniso_error(ANISO_EIO, "%s: write error: %s", path,
                         e ? strerror(e) : "the document could not be encoded");
        free(path);
        return st;
    }
    free(path);
    return aniso_outfile_commit(f);
}

int
aniso_rpt_write_html_file(const char *dir, const char *name, void (*fn)(FILE *, const json_t *),
                const json_t *doc)
{
    char *path = aniso_rpt_path_join(dir, name);
    aniso_outfile *f;
    int st;
    if (!path)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if ((st = aniso_outfile_open(path, &f))) {
        free(path);
        return st;
    }
    errno = 0;
    fn(aniso_outfile_stream(f), doc);
    if (ferror(aniso_outfile_stream(f))) {
        int e = errno;
        aniso_outfile_abort(f);
        st = aniso_error(ANISO_EIO, "%s: write error: %s", path,
                         e ? strerror(e) : "unknown cause");
        free(path);
        return st;
    }
    free(path);
    return aniso_outfile_commit(f);
}
