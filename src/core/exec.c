/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* exec.c: user sampler programs (see exec.h). */
/* fopencookie: the sampler's output is parsed as it arrives, through a
 * stream that enforces the time limit and the size cap. */
#define _GNU_SOURCE
#include <config.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/select.h>
#include <sys/stat.h>
#ifdef __linux__
#include <sys/prctl.h>
#include <sys/syscall.h>
#endif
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
    char *cmd;          /* the command, escaped (aniso_pointset_escape) for messages */
    char **words;
    size_t nwords;
    double timeout;
    int batched;        /* a word holds {count} */
    int cancelled;      /* aniso_exec_cancel: runs stop (atomic access) */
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
            return aniso_error(ANISO_EINVAL, "exec:%s: unbalanced %c quote", e->cmd, quote);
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
    {
        size_t i;
        for (i = 0; i < e->nwords; i++)
            if (strstr(e->words[i], "{count}"))
                e->batched = 1;
    }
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
    /* For messages only, escaped: a newline in the command must not split
     * an error line (the words are split from `cmd` itself). */
    e->cmd = aniso_pointset_escape(cmd);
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

int
aniso_exec_batched(const aniso_exec *e)
{
    return e->batched;
}

void
aniso_exec_cancel(aniso_exec *e)
{
    __atomic_store_n(&e->cancelled, 1, __ATOMIC_SEQ_CST);
}

static int
cancelled(const aniso_exec *e)
{
    return __atomic_load_n(&e->cancelled, __ATOMIC_SEQ_CST);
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

/* Substitute {n}, {d}, {seed}, {realization}, {count} in one word. */
static char *
substitute(const char *w, size_t n, size_t d, uint64_t seed, size_t realization,
           size_t count)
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
            else if (!strncmp(w, "{count}", 7)) { key = "c"; klen = 7; snprintf(val, sizeof val, "%zu", count); }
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


/* ---- starting the program under a watcher ------------------------------ */

/* The program's path as execvp would find it, resolved before fork so
 * that the child needs no allocation (only async-signal-safe calls may
 * follow fork in a threaded process).  0, or an errno value. */
static int
resolve_program(const char *prog, char *path, size_t size)
{
    const char *dirs = getenv("PATH"), *p;
    int err = ENOENT;
    if (strchr(prog, '/')) {
        if (strlen(prog) >= size)
            return ENAMETOOLONG;
        strcpy(path, prog);
        return access(path, X_OK) == 0 ? 0 : errno;
    }
    if (!*prog)
        return ENOENT;
    if (!dirs)
        dirs = "/bin:/usr/bin";
    for (p = dirs;; p++) {
        const char *end = strchr(p, ':');
        size_t len = end ? (size_t) (end - p) : strlen(p);
        struct stat st;
        if (len == 0)
            snprintf(path, size, "%s", prog); /* an empty entry is "." */
        else if (len + strlen(prog) + 2 <= size)
            snprintf(path, size, "%.*s/%s", (int) len, p, prog);
        else
            path[0] = '\0';
        if (path[0] && stat(path, &st) == 0 && S_ISREG(st.st_mode)) {
            if (access(path, X_OK) == 0)
                return 0;
            err = errno;
        }
        if (!end)
            break;
        p = end;
    }
    return err;
}

static void
on_child(int sig)
{
    (void) sig; /* only interrupts pselect */
}

/* Close every descriptor from `from` up (the watcher must hold no other
 * run's pipe, or that run's end of file would wait for this one). */
static void
close_from(int from, long maxfd)
{
    long fd;
#if defined(__linux__) && defined(SYS_close_range)
    if (syscall(SYS_close_range, (unsigned) from, ~0U, 0) == 0)
        return;
#endif
    for (fd = from; fd < maxfd; fd++)
        close((int) fd);
}

/* fork() for the watcher and for the program under it.  aniso is
 * threaded, and glibc's fork() runs the pthread_atfork handlers in the
 * child: a library's handler may take a lock another thread held at the
 * fork (OpenBLAS's blas_thread_shutdown_, seen with --jobs 2) or allocate
 * (LLVM's libomp, whose malloc under AddressSanitizer waits for ever on the
 * allocator's lock), and the child hangs.  The raw system call runs no
 * handler; both children only make async-signal-safe calls and execute the
 * program.  Elsewhere plain fork(), with that risk. */
static pid_t
watcher_fork(void)
{
#if defined(__linux__) && defined(SYS_fork)
    return (pid_t) syscall(SYS_fork);
#elif defined(__linux__) && defined(SYS_clone) && (defined(__aarch64__) || defined(__riscv))
    return (pid_t) syscall(SYS_clone, SIGCHLD, 0, 0, 0, 0);
#else
    return fork();
#endif
}

/* In the forked watcher: fds 3 = life (read end), 4 = exec error report,
 * 5 = the program's standard output.  Never returns. */
static void
watcher(const char *path, char *const argv[], long maxfd)
{
    sigset_t block, old;
    struct sigaction sa;
    pid_t me = getpid(), child;
    int ws, devnull;

    setpgid(0, 0);
    close_from(6, maxfd);
    devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0 && devnull != STDIN_FILENO) {
        dup2(devnull, STDIN_FILENO);
        close(devnull);
    }
    sigemptyset(&block);
    sigaddset(&block, SIGCHLD);
    sigprocmask(SIG_BLOCK, &block, &old);
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_child;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGCHLD, &sa, NULL);
    child = watcher_fork();
    if (child < 0) {
        int err = errno;
        if (write(4, &err, sizeof err) < 0)
            _exit(127);
        _exit(127);
    }
    if (child == 0) {
        sigset_t none;
        int err;
        signal(SIGCHLD, SIG_DFL);
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, NULL);
#ifdef __linux__
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != me)
            _exit(127); /* the watcher is already gone */
#endif
        dup2(5, STDOUT_FILENO);
        close(5);
        close(3);
        fcntl(4, F_SETFD, FD_CLOEXEC);
        execv(path, argv);
        err = errno;
        if (write(4, &err, sizeof err) < 0)
            _exit(127);
        _exit(127);
    }
    close(4);
    close(5);
    close(STDOUT_FILENO);
    for (;;) {
        fd_set rd;
        pid_t w = waitpid(child, &ws, WNOHANG);
        if (w == child)
            break;
        FD_ZERO(&rd);
        FD_SET(3, &rd);
        /* SIGCHLD is unblocked only inside pselect: no lost wake-up. */
        if (pselect(4, &rd, NULL, NULL, NULL, &old) > 0 && FD_ISSET(3, &rd)) {
            char b;
            if (read(3, &b, 1) <= 0)
                kill(0, SIGKILL); /* aniso is gone: so is the group */
        }
    }
    if (WIFSIGNALED(ws)) {
        struct rlimit none = { 0, 0 };
        int sig = WTERMSIG(ws);
        sigset_t one;
        setrlimit(RLIMIT_CORE, &none);
        signal(sig, SIG_DFL);
        sigemptyset(&one);
        sigaddset(&one, sig);
        sigprocmask(SIG_UNBLOCK, &one, NULL);
        kill(me, sig);
        _exit(128 + sig);
    }
    _exit(WIFEXITED(ws) ? WEXITSTATUS(ws) : 127);
}

/* Move fd to `target` in the child (via a high number so that the three
 * moves cannot overwrite each other). */
static int
high_fd(int fd)
{
    return fcntl(fd, F_DUPFD, 10);
}

typedef struct {
    pid_t pid;      /* the watcher: leader of the group */
    int out_fd;     /* the program's standard output (read end) */
    int life_fd;    /* write end of the life pipe: closing it kills the group */
} spawned;

/* Start argv under a watcher (see exec.h).  On failure the message names
 * the command. */
static int
spawn_watched(const aniso_exec *e, char **argv, spawned *sp)
{
    char path[4096];
    int outp[2] = { -1, -1 }, life[2] = { -1, -1 }, errp[2] = { -1, -1 };
    int err = resolve_program(argv[0], path, sizeof path), got = 0;
    long maxfd = sysconf(_SC_OPEN_MAX);
    pid_t pid;
    ssize_t r;

    if (err)
        return aniso_error(ANISO_ECHILD, "exec:%s: cannot run '%s': %s", e->cmd, argv[0],
                           strerror(err));
    if (maxfd < 0 || maxfd > 65536)
        maxfd = 65536;
    /* Close-on-exec everywhere: a program started by another thread must
     * not inherit these pipes. */
    if (pipe2(outp, O_CLOEXEC) || pipe2(life, O_CLOEXEC) || pipe2(errp, O_CLOEXEC)) {
        err = errno;
        goto fail_pipes;
    }
    pid = watcher_fork();
    if (pid < 0) {
        err = errno;
        goto fail_pipes;
    }
    if (pid == 0) {
        int a = high_fd(life[0]), b = high_fd(errp[1]), c = high_fd(outp[1]);
        if (a < 0 || b < 0 || c < 0 || dup2(a, 3) < 0 || dup2(b, 4) < 0 || dup2(c, 5) < 0)
            _exit(127);
        watcher(path, argv, maxfd);
    }
    /* Also from the parent, so that kill(-pid) works at once. */
    setpgid(pid, pid);
    close(outp[1]);
    close(life[0]);
    close(errp[1]);
    /* End of file: the program was executed; an int: why it was not. */
    while ((r = read(errp[0], (char *) &err + got, sizeof err - (size_t) got)) != 0) {
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            break;
        got += (int) r;
        if ((size_t) got == sizeof err)
            break;
    }
    close(errp[0]);
    if ((size_t) got == sizeof err) {
        int ws;
        kill(-pid, SIGKILL);
        while (waitpid(pid, &ws, 0) < 0 && errno == EINTR)
            ;
        close(outp[0]);
        close(life[1]);
        return aniso_error(ANISO_ECHILD, "exec:%s: cannot run '%s': %s", e->cmd, argv[0],
                           strerror(err));
    }
    sp->pid = pid;
    sp->out_fd = outp[0];
    sp->life_fd = life[1];
    return ANISO_SUCCESS;
fail_pipes:
    {
        int i, *fds[] = { outp, life, errp };
        for (i = 0; i < 3; i++) {
            if (fds[i][0] >= 0)
                close(fds[i][0]);
            if (fds[i][1] >= 0)
                close(fds[i][1]);
        }
    }
    return aniso_error(ANISO_ECHILD, "exec:%s: cannot start: %s", e->cmd, strerror(err));
}

/* ---- reading the output -------------------------------------------------- */

typedef struct {
    int fd;
    pid_t pid;
    double deadline;     /* the time limit */
    double grace_end;    /* after the child exited: when to stop waiting for EOF */
    size_t cap, total;
    size_t sets_done;    /* complete sets of a batch so far */
    const aniso_exec *e; /* its cancel flag (aniso_exec_cancel) */
    int exited, wstatus;
    int eof, timed_out, too_big, abandoned, cancelled;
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
        if (cancelled(c->e)) {
            c->cancelled = 1;
            errno = ECANCELED;
            return -1;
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
 * ANISO_EXEC_BYTES_PER_VALUE per coordinate, a "#" line per set of a batch
 * and a fixed allowance for headers and comments; saturates instead of overflowing. */
static size_t
output_cap(size_t n, size_t d, size_t count)
{
    size_t per_point = d * ANISO_EXEC_BYTES_PER_VALUE + 2, per_set;
    if (n > (SIZE_MAX - ANISO_EXEC_HEADER_BYTES) / per_point)
        return SIZE_MAX;
    per_set = n * per_point + 4; /* and its "#" line */
    if (count > (SIZE_MAX - ANISO_EXEC_HEADER_BYTES) / per_set)
        return SIZE_MAX;
    return count * per_set + ANISO_EXEC_HEADER_BYTES;
}

/* ---- the batch protocol ------------------------------------------------- */

typedef struct {
    FILE *fp;
    pipe_reader *c;
    double timeout;
    size_t n, d, first, count;
    double *out;
    const char *where;   /* "exec:CMD: batch of realisations F-L" */
    char *buf;
    size_t bufcap;
} batch_parse;

/* One line into bp->buf without its end of line: 1, 0 at the end, or an
 * error status (negative return) after recording the message. */
static int
batch_line(batch_parse *bp, size_t line, size_t real, int *status)
{
    size_t len = 0;
    int c, any = 0;
    for (;;) {
        c = getc_unlocked(bp->fp);
        if (c == EOF || c == '\n')
            break;
        any = 1;
        if (c == '\r')
            continue; /* CRLF line endings: the CR is not data */
        if ((c < 0x20 && c != '\t') || c == 0x7f) {
            *status = aniso_error(ANISO_EFORMAT, "%s: realisation %zu, line %zu: binary byte "
                                  "\\x%02x: the program must print text", bp->where, real,
                                  line, c);
            return -1;
        }
        if (len + 2 > bp->bufcap) {
            size_t ncap = bp->bufcap ? 2 * bp->bufcap : 256;
            char *nb;
            if (ncap > ANISO_POINTSET_MAX_LINE + 2) {
                *status = aniso_error(ANISO_EFORMAT, "%s: realisation %zu, line %zu: longer "
                                      "than %zu bytes", bp->where, real, line,
                                      (size_t) ANISO_POINTSET_MAX_LINE);
                return -1;
            }
            if (!(nb = realloc(bp->buf, ncap))) {
                *status = aniso_error(ANISO_ENOMEM, "out of memory");
                return -1;
            }
            bp->buf = nb;
            bp->bufcap = ncap;
        }
        bp->buf[len++] = (char) c;
    }
    if (!any && c == EOF)
        return 0;
    if (!bp->buf && !(bp->buf = malloc(bp->bufcap = 256))) {
        *status = aniso_error(ANISO_ENOMEM, "out of memory");
        return -1;
    }
    bp->buf[len] = '\0';
    return 1;
}

/* The d coordinates of one point line into x. */
static int
batch_point(const batch_parse *bp, size_t line, size_t real, char *s, double *x)
{
    size_t j = 0;
    for (;;) {
        char *end, save;
        double v;
        while (*s == ' ' || *s == '\t' || *s == ',')
            s++;
        if (!*s)
            break;
        end = s;
        while (*end && *end != ' ' && *end != '\t' && *end != ',')
            end++;
        save = *end;
        *end = '\0';
        if (j == bp->d)
            return aniso_error(ANISO_EFORMAT, "%s: realisation %zu, line %zu: more than %zu "
                               "coordinates", bp->where, real, line, bp->d);
        {
            char *e2;
            errno = 0;
            v = strtod(s, &e2);
            if (e2 == s || *e2)
                return aniso_error(ANISO_EFORMAT, "%s: realisation %zu, line %zu: field %zu "
                                   "'%.40s' is not a number", bp->where, real, line, j + 1, s);
        }
        if (isnan(v))
            return aniso_error(ANISO_EDOM, "%s: realisation %zu, line %zu: field %zu is NaN",
                               bp->where, real, line, j + 1);
        if (!(v >= 0.0 && v < 1.0))
            return aniso_error(ANISO_EDOM, "%s: realisation %zu, line %zu: coordinate %.40s "
                               "is outside [0,1)", bp->where, real, line, s);
        x[j++] = v;
        *end = save;
        s = end;
    }
    if (j != bp->d)
        return aniso_error(ANISO_EFORMAT, "%s: realisation %zu, line %zu: %zu coordinates, "
                           "expected %zu", bp->where, real, line, j, bp->d);
    return ANISO_SUCCESS;
}

/* Parse a batch: `count` sets of n points, each followed by a line holding
 * only '#'.  Each complete set restarts the time limit. */
static int
batch_read(batch_parse *bp)
{
    size_t line = 0, k = 0, m = 0;
    int status = ANISO_SUCCESS, got;

    flockfile(bp->fp);
    while ((got = batch_line(bp, line + 1, bp->first + k, &status)) > 0) {
        char *s = bp->buf;
        size_t real = bp->first + k;
        line++;
        while (*s == ' ' || *s == '\t')
            s++;
        if (!*s)
            continue;
        if (s[0] == '#' && s[1 + strspn(s + 1, " \t")] == '\0') {
            if (m != bp->n) {
                status = aniso_error(ANISO_EFORMAT, "%s: realisation %zu, line %zu: '#' after "
                                     "%zu points, expected %zu", bp->where, real, line, m,
                                     bp->n);
                break;
            }
            k++;
            m = 0;
            bp->c->sets_done = bp->first + k;
            bp->c->deadline = aniso_numeric_seconds() + bp->timeout;
            continue;
        }
        if (*s == '#' || *s == '%')
            continue; /* a comment */
        if (k == bp->count) {
            status = aniso_error(ANISO_EFORMAT, "%s: line %zu: more than the %zu sets asked "
                                 "for", bp->where, line, bp->count);
            break;
        }
        if (m == bp->n) {
            status = aniso_error(ANISO_EFORMAT, "%s: realisation %zu, line %zu: more than %zu "
                                 "points (a line holding only '#' must follow each set)",
                                 bp->where, real, line, bp->n);
            break;
        }
        if ((status = batch_point(bp, line, real, s, bp->out + (k * bp->n + m) * bp->d)))
            break;
        m++;
    }
    funlockfile(bp->fp);
    if (got < 0 || status)
        return status ? status : ANISO_EFORMAT;
    if (ferror(bp->fp))
        return aniso_error(ANISO_EIO, "%s: read error", bp->where);
    if (k < bp->count && m == bp->n)
        return aniso_error(ANISO_EFORMAT, "%s: realisation %zu, line %zu: the output ended "
                           "without the line holding only '#' that must follow each set",
                           bp->where, bp->first + k, line);
    if (k < bp->count)
        return aniso_error(ANISO_EFORMAT, "%s: realisation %zu, line %zu: the output ended "
                           "after %zu of %zu sets (this one has %zu of %zu points)",
                           bp->where, bp->first + k, line, k, bp->count, m, bp->n);
    return ANISO_SUCCESS;
}

/* ---- one run ------------------------------------------------------------- */

/* Output finished (EOF, error or limit).  After a failure mid-stream, kill
 * the group at once; after EOF, wait for the exit status (within the time
 * limit, or the grace period when the output was already bad: a program
 * that printed nothing and exited 3 is reported as "exited with status 3",
 * not as "no points").  Returns 1 when the group was killed. */
static int
finish_child(pipe_reader *c, int status, int parse_status)
{
    double patience = c->deadline;
    int killed = 0;
    if (status || c->timed_out || c->too_big || c->cancelled
        || (parse_status && !c->eof && !c->exited)) {
        kill(-c->pid, SIGKILL);
        killed = 1;
    }
    if (parse_status && aniso_numeric_seconds() + ANISO_EXEC_GRACE < patience)
        patience = aniso_numeric_seconds() + ANISO_EXEC_GRACE;
    while (!c->exited) {
        check_child(c);
        if (c->exited)
            break;
        if (killed) {
            while (waitpid(c->pid, &c->wstatus, 0) < 0 && errno == EINTR)
                ;
            c->exited = 1;
            break;
        }
        if (aniso_numeric_seconds() >= patience) {
            if (!parse_status)
                c->timed_out = 1;
            kill(-c->pid, SIGKILL);
            killed = 1;
            continue;
        }
        poll(NULL, 0, poll_ms(patience - aniso_numeric_seconds(), 20));
    }
    return killed;
}

/* The run's outcome from how it ended, in order of what explains most. */
static int
run_status(const aniso_exec *e, const pipe_reader *c, int killed, int parse_status,
           const char *what, size_t n, size_t d)
{
    if (c->cancelled)
        return aniso_error(ANISO_ECHILD, "exec:%s: stopped: its output is no longer needed "
                           "(%s)", e->cmd, what);
    if (c->timed_out) {
        if (e->batched)
            return aniso_error(ANISO_ECHILD, "exec:%s: timed out: no complete set within "
                               "%g s (%s, realisation %zu)", e->cmd, e->timeout, what,
                               c->sets_done);
        return aniso_error(ANISO_ECHILD, "exec:%s: timed out after %g s (%s)", e->cmd,
                           e->timeout, what);
    }
    if (c->too_big)
        return aniso_error(ANISO_ECHILD, "exec:%s: printed more than %zu bytes, the limit for "
                           "%zu points in %zu dimensions (%d bytes per coordinate) (%s)",
                           e->cmd, c->cap, n, d, ANISO_EXEC_BYTES_PER_VALUE, what);
    if (!killed && WIFSIGNALED(c->wstatus))
        return aniso_error(ANISO_ECHILD, "exec:%s: killed by signal %d (%s)", e->cmd,
                           WTERMSIG(c->wstatus), what);
    if (!killed && WIFEXITED(c->wstatus) && WEXITSTATUS(c->wstatus) != 0)
        return aniso_error(ANISO_ECHILD, "exec:%s: exited with status %d (%s)", e->cmd,
                           WEXITSTATUS(c->wstatus), what);
    return parse_status; /* the reader's message names the line */
}

/* Read the output: a batch, or one point set copied into out. */
static int
read_output(const aniso_exec *e, pipe_reader *c, size_t n, size_t d, size_t first,
            size_t count, double *out, const char *where)
{
    static const cookie_io_functions_t io = { pipe_read, NULL, NULL, pipe_close };
    FILE *fp = fopencookie(c, "r", io);
    int st;
    if (!fp)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if (e->batched) {
        batch_parse bp;
        memset(&bp, 0, sizeof bp);
        bp.fp = fp;
        bp.c = c;
        bp.timeout = e->timeout;
        bp.n = n;
        bp.d = d;
        bp.first = first;
        bp.count = count;
        bp.out = out;
        bp.where = where;
        st = batch_read(&bp);
        free(bp.buf);
    } else {
        aniso_read_options opt;
        aniso_pointset *ps = NULL;
        memset(&opt, 0, sizeof opt);
        opt.expect_dim = d;
        st = aniso_pointset_read_stream(fp, where, &opt, &ps);
        if (!st && (aniso_pointset_n(ps) != n || aniso_pointset_realizations(ps) != 1))
            st = aniso_error(ANISO_EFORMAT, "%s: printed %zu realisation(s) of %zu points, "
                             "expected one of %zu", where, aniso_pointset_realizations(ps),
                             aniso_pointset_n(ps), n);
        if (!st)
            memcpy(out, aniso_pointset_const_data(ps, 0), n * d * sizeof(double));
        aniso_pointset_free(ps);
    }
    fclose(fp);
    return st;
}

/* One run of the program for realisations first..first+count-1. */
static int
run_once(aniso_exec *e, size_t n, size_t d, uint64_t seed, size_t first, size_t count,
         double *out)
{
    char **argv, where[300], what[80];
    pipe_reader c;
    spawned sp;
    int status = ANISO_SUCCESS, parse_status, killed, slot;
    size_t i;

    if (!e->batched && count != 1)
        return aniso_error(ANISO_EINVAL, "exec:%s: without {count} a run makes one "
                           "realisation", e->cmd);
    argv = calloc(e->nwords + 1, sizeof *argv);
    if (!argv)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < e->nwords; i++)
        if (!(argv[i] = substitute(e->words[i], n, d, seed, first, count))) {
            status = aniso_error(ANISO_ENOMEM, "out of memory");
            goto done;
        }
    if (e->batched) {
        snprintf(what, sizeof what, "batch of realisations %zu-%zu", first, first + count - 1);
        snprintf(where, sizeof where, "exec:%.200s: %s", e->cmd, what);
    } else {
        snprintf(what, sizeof what, "realisation %zu", first);
        snprintf(where, sizeof where, "exec:%.200s (realisation %zu) output", e->cmd, first);
    }
    memset(&sp, 0, sizeof sp);
    if (cancelled(e)) {
        status = aniso_error(ANISO_ECHILD, "exec:%s: not started: its output is no longer "
                             "needed (%s)", e->cmd, what);
        goto done;
    }
    if ((status = spawn_watched(e, argv, &sp)))
        goto done;
    slot = register_group(sp.pid);
    memset(&c, 0, sizeof c);
    c.fd = sp.out_fd;
    c.pid = sp.pid;
    c.e = e;
    c.deadline = aniso_numeric_seconds() + e->timeout;
    c.cap = output_cap(n, d, count);
    c.sets_done = first;
    parse_status = read_output(e, &c, n, d, first, count, out, where);
    if (parse_status == ANISO_ENOMEM && !c.timed_out && !c.too_big)
        status = parse_status;
    close(sp.out_fd);
    killed = finish_child(&c, status, parse_status);
    /* Whatever the sampler left behind in its group goes with it. */
    kill(-sp.pid, SIGKILL);
    unregister_group(slot);
    close(sp.life_fd);
    if (!status)
        status = run_status(e, &c, killed, parse_status, what, n, d);
done:
    for (i = 0; i < e->nwords; i++)
        free(argv[i]);
    free(argv);
    return status;
}

int
aniso_exec_run(aniso_exec *e, size_t n, size_t d, uint64_t seed, size_t realization,
               double *out)
{
    return run_once(e, n, d, seed, realization, 1, out);
}

/* ---- several runs at once ------------------------------------------------ */

typedef struct {
    aniso_exec *e;
    size_t n, d;
    uint64_t seed;
    const aniso_exec_job *jobs;
    size_t njobs, next;
    int *status;           /* per job */
    char (*msg)[1024];     /* per job, on failure */
    int failed;
    pthread_mutex_t lock;
} job_pool;

static void *
job_worker(void *arg)
{
    job_pool *p = arg;
    for (;;) {
        size_t k;
        int st;
        pthread_mutex_lock(&p->lock);
        k = p->failed ? p->njobs : p->next++;
        pthread_mutex_unlock(&p->lock);
        if (k >= p->njobs)
            break;
        st = run_once(p->e, p->n, p->d, p->seed, p->jobs[k].first, p->jobs[k].count,
                      p->jobs[k].out);
        if (st) {
            snprintf(p->msg[k], sizeof p->msg[k], "%s", aniso_error_message());
            pthread_mutex_lock(&p->lock);
            p->status[k] = st;
            p->failed = 1;
            pthread_mutex_unlock(&p->lock);
        }
    }
    return NULL;
}

int
aniso_exec_run_jobs(aniso_exec *e, size_t n, size_t d, uint64_t seed,
                    const aniso_exec_job *jobs, size_t njobs, size_t parallel)
{
    pthread_t th[ANISO_EXEC_MAX_JOBS];
    size_t nth = 0, k;
    job_pool p;
    int st = ANISO_SUCCESS;

    if (parallel > ANISO_EXEC_MAX_JOBS)
        parallel = ANISO_EXEC_MAX_JOBS;
    if (parallel > njobs)
        parallel = njobs;
    if (parallel <= 1) {
        for (k = 0; k < njobs && !st; k++)
            st = run_once(e, n, d, seed, jobs[k].first, jobs[k].count, jobs[k].out);
        return st;
    }
    memset(&p, 0, sizeof p);
    p.e = e;
    p.n = n;
    p.d = d;
    p.seed = seed;
    p.jobs = jobs;
    p.njobs = njobs;
    p.status = calloc(njobs, sizeof *p.status);
    p.msg = calloc(njobs, sizeof *p.msg);
    if (!p.status || !p.msg) {
        free(p.status);
        free(p.msg);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    pthread_mutex_init(&p.lock, NULL);
    /* The caller's thread is a worker too: a thread that cannot be made
     * only lowers the parallelism. */
    for (nth = 0; nth + 1 < parallel; nth++)
        if (pthread_create(&th[nth], NULL, job_worker, &p) != 0)
            break;
    job_worker(&p);
    for (k = 0; k < nth; k++)
        pthread_join(th[k], NULL);
    pthread_mutex_destroy(&p.lock);
    /* The first failing job in the list, whatever finished first. */
    for (k = 0; k < njobs && !st; k++)
        if (p.status[k])
            st = aniso_error(p.status[k], "%s", p.msg[k]);
    free(p.status);
    free(p.msg);
    return st;
}
