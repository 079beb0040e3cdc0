/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* exec.c: user sampler programs (see exec.h). */
/* fopencookie: the sampler's output is parsed as it arrives, through a
 * stream that enforces the time limit and the size cap. */
#define _GNU_SOURCE
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "error.h"
#include "exec.h"
#include "numeric.h"
#include "pointset.h"

extern char **environ;

struct aniso_exec {
    char *cmd;
    char **words;
    size_t nwords;
    double timeout;
};

static int
split_words(aniso_exec *e, const char *cmd)
{
    size_t len = strlen(cmd), cap = 8;
    char *buf = malloc(len + 1);
    const char *p = cmd;

    e->words = malloc(cap * sizeof *e->words);
    if (!buf || !e->words) {
        free(buf);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    for (;;) {
        size_t b = 0;
        int have = 0;
        char quote = 0;
        while (*p == ' ' || *p == '\t')
            p++;
        if (!*p)
            break;
        while (*p && (quote || (*p != ' ' && *p != '\t'))) {
            if (quote) {
                if (*p == quote) { quote = 0; p++; continue; }
                if (quote == '"' && *p == '\\' && p[1]) p++;
                buf[b++] = *p++;
            } else if (*p == '\'' || *p == '"') {
                quote = *p++;
                have = 1;
            } else {
                if (*p == '\\' && p[1]) p++;
                buf[b++] = *p++;
            }
            have = 1;
        }
        if (quote) {
            free(buf);
            return aniso_error(ANISO_EINVAL, "exec:%s: unbalanced %c quote", cmd, quote);
        }
        if (have) {
            if (e->nwords + 2 > cap) {
                char **nw = realloc(e->words, (cap *= 2) * sizeof *nw);
                if (!nw) { free(buf); return aniso_error(ANISO_ENOMEM, "out of memory"); }
                e->words = nw;
            }
            buf[b] = '\0';
            e->words[e->nwords] = strdup(buf);
            if (!e->words[e->nwords]) { free(buf); return aniso_error(ANISO_ENOMEM, "out of memory"); }
            e->nwords++;
        }
    }
    free(buf);
    e->words[e->nwords] = NULL;
    if (e->nwords == 0)
        return aniso_error(ANISO_EINVAL, "exec: needs a command, e.g. 'exec:./mysampler {n} {seed}'");
    return ANISO_SUCCESS;
}

int
aniso_exec_alloc(const char *cmd, aniso_exec **out)
{
    aniso_exec *e = calloc(1, sizeof *e);
    int status;
    if (!e)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    e->timeout = 60.0;
    e->cmd = strdup(cmd);
    if (!e->cmd) {
        free(e);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    status = split_words(e, cmd);
    if (status) {
        aniso_exec_free(e);
        return status;
    }
    *out = e;
    return ANISO_SUCCESS;
}

void
aniso_exec_free(aniso_exec *e)
{
    size_t i;
    if (!e)
        return;
    for (i = 0; i < e->nwords; i++)
        free(e->words[i]);
    free(e->words);
    free(e->cmd);
    free(e);
}

void
aniso_exec_set_timeout(aniso_exec *e, double seconds)
{
    /* Beyond a year is "no practical limit"; capping keeps every later
     * conversion to milliseconds inside an int. */
    if (!(seconds > 0))
        seconds = 60.0;
    if (seconds > ANISO_EXEC_MAX_TIMEOUT)
        seconds = ANISO_EXEC_MAX_TIMEOUT;
    e->timeout = seconds;
}

/* Substitute {n}, {d}, {seed}, {realization} in one word. */
static char *
substitute(const char *w, size_t n, size_t d, uint64_t seed, size_t realization)
{
    size_t cap = strlen(w) + 128, len = 0;
    char *out = malloc(cap);
    if (!out)
        return NULL;
    while (*w) {
        char val[32];
        const char *key = NULL;
        size_t klen = 0;
        if (*w == '{') {
            if (!strncmp(w, "{n}", 3)) { key = "n"; klen = 3; snprintf(val, sizeof val, "%zu", n); }
            else if (!strncmp(w, "{d}", 3)) { key = "d"; klen = 3; snprintf(val, sizeof val, "%zu", d); }
            else if (!strncmp(w, "{seed}", 6)) { key = "seed"; klen = 6; snprintf(val, sizeof val, "%llu", (unsigned long long) seed); }
            else if (!strncmp(w, "{realization}", 13)) { key = "r"; klen = 13; snprintf(val, sizeof val, "%zu", realization); }
        }
        if (key) {
            size_t vl = strlen(val);
            if (len + vl + 1 > cap) {
                char *no = realloc(out, cap = 2 * cap + vl);
                if (!no) { free(out); return NULL; }
                out = no;
            }
            memcpy(out + len, val, vl);
            len += vl;
            w += klen;
        } else {
            if (len + 2 > cap) {
                char *no = realloc(out, cap *= 2);
                if (!no) { free(out); return NULL; }
                out = no;
            }
            out[len++] = *w++;
        }
    }
    out[len] = '\0';
    return out;
}

/* Milliseconds to poll for, `left` seconds clamped to [0, max_ms]: the
 * conversion never sees a value outside int. */
static int
poll_ms(double left, int max_ms)
{
    if (!(left > 0))
        return 0;
    if (left * 1000.0 >= (double) max_ms)
        return max_ms;
    return (int) (left * 1000.0) + 1;
}

/* ---- process groups killed on SIGINT / SIGTERM ------------------------- */

/* Running samplers' process groups; the signal handler reads this table, so
 * slots are plain atomics (no lock can be taken in a handler). */
#define MAX_RUNNING 256
static volatile sig_atomic_t running[MAX_RUNNING];
static struct sigaction old_int, old_term;
static pthread_once_t handlers_once = PTHREAD_ONCE_INIT;

static void
kill_running(void)
{
    size_t i;
    for (i = 0; i < MAX_RUNNING; i++) {
        pid_t g = (pid_t) running[i];
        if (g > 0)
            kill(-g, SIGKILL);
    }
}

static void
on_signal(int sig)
{
    const struct sigaction *old = sig == SIGINT ? &old_int : &old_term;
    kill_running();
    if (!(old->sa_flags & SA_SIGINFO) && old->sa_handler != SIG_DFL
        && old->sa_handler != SIG_IGN) {
        old->sa_handler(sig);
        return;
    }
    /* Default action: terminate as the signal would have. */
    signal(sig, SIG_DFL);
    raise(sig);
}

static void
install_handlers(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    /* A signal the program ignores stays ignored. */
    if (sigaction(SIGINT, NULL, &old_int) == 0 && old_int.sa_handler != SIG_IGN)
        sigaction(SIGINT, &sa, NULL);
    if (sigaction(SIGTERM, NULL, &old_term) == 0 && old_term.sa_handler != SIG_IGN)
        sigaction(SIGTERM, &sa, NULL);
}

static int
register_group(pid_t g)
{
    size_t i;
    pthread_once(&handlers_once, install_handlers);
    for (i = 0; i < MAX_RUNNING; i++)
        if (__sync_bool_compare_and_swap(&running[i], 0, (sig_atomic_t) g))
            return (int) i;
    return -1; /* more concurrent samplers than slots: still killed on exit paths */
}

static void
unregister_group(int slot)
{
    if (slot >= 0)
        running[slot] = 0;
}

/* ---- reading the output -------------------------------------------------- */

typedef struct {
    int fd;
    pid_t pid;
    double deadline;     /* the time limit */
    double grace_end;    /* after the child exited: when to stop waiting for EOF */
    size_t cap, total;
    int exited, wstatus;
    int eof, timed_out, too_big, abandoned;
} pipe_reader;

/* Poll the child; on its exit, start the grace period. */
static void
check_child(pipe_reader *c)
{
    if (!c->exited && waitpid(c->pid, &c->wstatus, WNOHANG) == c->pid) {
        c->exited = 1;
        c->grace_end = aniso_numeric_seconds() + ANISO_EXEC_GRACE;
    }
}

static ssize_t
pipe_read(void *cookie, char *buf, size_t size)
{
    pipe_reader *c = cookie;

    for (;;) {
        struct pollfd p = { c->fd, POLLIN, 0 };
        double now = aniso_numeric_seconds(), until;
        int rc;

        check_child(c);
        if (c->exited && now >= c->grace_end) {
            /* The sampler is gone but something it started still holds the
             * pipe: what was printed is the output. */
            c->abandoned = 1;
            return 0;
        }
        if (!c->exited && now >= c->deadline) {
            c->timed_out = 1;
            errno = ETIMEDOUT;
            return -1;
        }
        until = c->exited ? c->grace_end : c->deadline;
        /* Wake at least every 100 ms to notice the child's exit. */
        rc = poll(&p, 1, poll_ms(until - now, 100));
        if (rc < 0 && errno != EINTR)
            return -1;
        if (rc > 0) {
            size_t room = c->cap - c->total + 1;
            ssize_t got = read(c->fd, buf, size < room ? size : room);
            if (got < 0 && errno == EINTR)
                continue;
            if (got < 0)
                return -1;
            if (got == 0)
                c->eof = 1;
            c->total += (size_t) got;
            if (c->total > c->cap) {
                c->too_big = 1;
                errno = EFBIG;
                return -1;
            }
            return got;
        }
    }
}

static int
pipe_close(void *cookie)
{
    (void) cookie;
    return 0;
}

/* The most bytes a correct sampler prints for n points in d dimensions:
 * ANISO_EXEC_BYTES_PER_VALUE per coordinate and a fixed allowance for
 * headers and comments; saturates instead of overflowing. */
static size_t
output_cap(size_t n, size_t d)
{
    size_t per_point = d * ANISO_EXEC_BYTES_PER_VALUE + 2;
    if (n > (SIZE_MAX - ANISO_EXEC_HEADER_BYTES) / per_point)
        return SIZE_MAX;
    return n * per_point + ANISO_EXEC_HEADER_BYTES;
}

int
aniso_exec_run(aniso_exec *e, size_t n, size_t d, uint64_t seed, size_t realization,
               double *out)
{
    static const cookie_io_functions_t io = { pipe_read, NULL, NULL, pipe_close };
    char **argv;
    int pfd[2];
    posix_spawn_file_actions_t fa;
    posix_spawnattr_t attr;
    pid_t pid;
    pipe_reader c;
    aniso_pointset *ps = NULL;
    int status = ANISO_SUCCESS, parse_status = ANISO_SUCCESS, killed = 0, rc, slot;
    size_t i;
    char name[300];
    FILE *fp;

    argv = calloc(e->nwords + 1, sizeof *argv);
    if (!argv)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < e->nwords; i++)
        if (!(argv[i] = substitute(e->words[i], n, d, seed, realization))) {
            status = aniso_error(ANISO_ENOMEM, "out of memory");
            goto done_argv;
        }
    /* Both ends close-on-exec (dup2 clears it on the child's stdout): a
     * sampler started by another thread must not inherit this pipe, or
     * our end-of-file would wait for that child as well. */
    if (pipe2(pfd, O_CLOEXEC) != 0) {
        status = aniso_error(ANISO_EIO, "exec:%s: cannot create a pipe: %s", e->cmd, strerror(errno));
        goto done_argv;
    }
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, pfd[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, pfd[1]);
    posix_spawn_file_actions_addclose(&fa, pfd[0]);
    /* A sampler that reads its input must not block on aniso's terminal. */
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    /* Its own process group, so that a timeout or a signal to aniso kills
     * everything the sampler started, not only the program itself. */
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);
    rc = posix_spawnp(&pid, argv[0], &fa, &attr, argv, environ);
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&fa);
    close(pfd[1]);
    if (rc != 0) {
        close(pfd[0]);
        status = aniso_error(ANISO_ECHILD, "exec:%s: cannot run '%s': %s", e->cmd, argv[0],
                             strerror(rc));
        goto done_argv;
    }
    slot = register_group(pid);

    memset(&c, 0, sizeof c);
    c.fd = pfd[0];
    c.pid = pid;
    c.deadline = aniso_numeric_seconds() + e->timeout;
    c.cap = output_cap(n, d);
    snprintf(name, sizeof name, "exec:%.200s (realisation %zu) output", e->cmd, realization);
    fp = fopencookie(&c, "r", io);
    if (!fp) {
        status = aniso_error(ANISO_ENOMEM, "out of memory");
    } else {
        aniso_read_options opt;
        memset(&opt, 0, sizeof opt);
        opt.expect_dim = d;
        parse_status = aniso_pointset_read_stream(fp, name, &opt, &ps);
        fclose(fp);
    }
    close(pfd[0]);

    /* Output finished (EOF, error or limit).  After a failure mid-stream,
     * kill the group at once; after EOF, wait for the exit status (within
     * the time limit, or the grace period when the output was already bad:
     * a program that printed nothing and exited 3 is reported as "exited
     * with status 3", not as "no points"). */
    if (status || c.timed_out || c.too_big || (parse_status && !c.eof && !c.exited)) {
        kill(-pid, SIGKILL);
        killed = 1;
    }
    {
        double patience = c.deadline;
        if (parse_status && aniso_numeric_seconds() + ANISO_EXEC_GRACE < patience)
            patience = aniso_numeric_seconds() + ANISO_EXEC_GRACE;
        while (!c.exited) {
            check_child(&c);
            if (c.exited)
                break;
            if (killed) {
                while (waitpid(pid, &c.wstatus, 0) < 0 && errno == EINTR)
                    ;
                c.exited = 1;
                break;
            }
            if (aniso_numeric_seconds() >= patience) {
                if (!parse_status)
                    c.timed_out = 1;
                kill(-pid, SIGKILL);
                killed = 1;
                continue;
            }
            poll(NULL, 0, poll_ms(patience - aniso_numeric_seconds(), 20));
        }
    }
    /* Whatever the sampler left behind in its group goes with it. */
    kill(-pid, SIGKILL);
    unregister_group(slot);

    if (status)
        goto done;
    if (c.timed_out) {
        status = aniso_error(ANISO_ECHILD, "exec:%s: timed out after %g s (realisation %zu)",
                             e->cmd, e->timeout, realization);
    } else if (c.too_big) {
        status = aniso_error(ANISO_ECHILD, "exec:%s: printed more than %zu bytes, the limit "
                             "for %zu points in %zu dimensions (%d bytes per coordinate) "
                             "(realisation %zu)", e->cmd, c.cap, n, d,
                             ANISO_EXEC_BYTES_PER_VALUE, realization);
    } else if (!killed && WIFSIGNALED(c.wstatus)) {
        status = aniso_error(ANISO_ECHILD, "exec:%s: killed by signal %d (realisation %zu)",
                             e->cmd, WTERMSIG(c.wstatus), realization);
    } else if (!killed && WIFEXITED(c.wstatus) && WEXITSTATUS(c.wstatus) != 0) {
        status = aniso_error(ANISO_ECHILD, "exec:%s: exited with status %d (realisation %zu)",
                             e->cmd, WEXITSTATUS(c.wstatus), realization);
    } else if (parse_status) {
        status = parse_status; /* the reader's message names the line */
    } else if (aniso_pointset_n(ps) != n || aniso_pointset_realizations(ps) != 1) {
        status = aniso_error(ANISO_EFORMAT, "%s: printed %zu realisation(s) of %zu points, "
                             "expected one of %zu", name, aniso_pointset_realizations(ps),
                             aniso_pointset_n(ps), n);
    } else {
        memcpy(out, aniso_pointset_const_data(ps, 0), n * d * sizeof(double));
    }
done:
    aniso_pointset_free(ps);
done_argv:
    for (i = 0; i < e->nwords; i++)
        free(argv[i]);
    free(argv);
    return status;
}
