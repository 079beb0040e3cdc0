/* exec.c: user sampler programs (see exec.h). */
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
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
    e->timeout = seconds > 0 ? seconds : 60.0;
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

static double
now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

int
aniso_exec_run(aniso_exec *e, size_t n, size_t d, uint64_t seed, size_t realization,
               double *out)
{
    char **argv;
    int pfd[2];
    posix_spawn_file_actions_t fa;
    pid_t pid;
    char *buf = NULL;
    size_t len = 0, cap = 0;
    int status = ANISO_SUCCESS, wstatus = 0, timed_out = 0, rc;
    size_t i;
    double deadline;
    char name[300];

    argv = calloc(e->nwords + 1, sizeof *argv);
    if (!argv)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < e->nwords; i++)
        if (!(argv[i] = substitute(e->words[i], n, d, seed, realization))) {
            status = aniso_error(ANISO_ENOMEM, "out of memory");
            goto done_argv;
        }
    if (pipe(pfd) != 0) {
        status = aniso_error(ANISO_EIO, "exec:%s: cannot create a pipe: %s", e->cmd, strerror(errno));
        goto done_argv;
    }
    fcntl(pfd[0], F_SETFD, FD_CLOEXEC);
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, pfd[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, pfd[1]);
    posix_spawn_file_actions_addclose(&fa, pfd[0]);
    rc = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    close(pfd[1]);
    if (rc != 0) {
        close(pfd[0]);
        status = aniso_error(ANISO_ECHILD, "exec:%s: cannot run '%s': %s", e->cmd, argv[0],
                             strerror(rc));
        goto done_argv;
    }

    deadline = now_seconds() + e->timeout;
    for (;;) {
        struct pollfd p = { pfd[0], POLLIN, 0 };
        double left = deadline - now_seconds();
        ssize_t got;
        if (left <= 0) {
            timed_out = 1;
            break;
        }
        rc = poll(&p, 1, (int) (left * 1000) + 1);
        if (rc < 0 && errno == EINTR)
            continue;
        if (rc <= 0) {
            if (rc == 0)
                timed_out = 1;
            break;
        }
        if (cap - len < 65536) {
            char *nb;
            if (cap > ((size_t) 1 << 34)) {
                status = aniso_error(ANISO_ECHILD, "exec:%s: output larger than 16 GiB", e->cmd);
                break;
            }
            nb = realloc(buf, cap = cap ? 2 * cap : 1 << 16);
            if (!nb) {
                status = aniso_error(ANISO_ENOMEM, "out of memory reading exec:%s", e->cmd);
                break;
            }
            buf = nb;
        }
        got = read(pfd[0], buf + len, cap - len - 1);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            break;
        len += (size_t) got;
    }
    close(pfd[0]);
    if (timed_out || status)
        kill(pid, SIGKILL);
    while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR)
        ;
    if (status)
        goto done_buf;
    if (timed_out) {
        status = aniso_error(ANISO_ECHILD, "exec:%s: timed out after %g s (realisation %zu)",
                             e->cmd, e->timeout, realization);
        goto done_buf;
    }
    if (WIFSIGNALED(wstatus)) {
        status = aniso_error(ANISO_ECHILD, "exec:%s: killed by signal %d (realisation %zu)",
                             e->cmd, WTERMSIG(wstatus), realization);
        goto done_buf;
    }
    if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) != 0) {
        status = aniso_error(ANISO_ECHILD, "exec:%s: exited with status %d (realisation %zu)",
                             e->cmd, WEXITSTATUS(wstatus), realization);
        goto done_buf;
    }
    snprintf(name, sizeof name, "exec:%.200s (realisation %zu) output", e->cmd, realization);
    {
        FILE *fp = fmemopen(buf ? buf : (char *) "", len, "r");
        aniso_pointset *ps = NULL;
        aniso_read_options opt = { 0, d };
        if (!fp) {
            status = aniso_error(ANISO_ENOMEM, "out of memory");
            goto done_buf;
        }
        status = aniso_pointset_read_stream(fp, name, &opt, &ps);
        fclose(fp);
        if (status)
            goto done_buf;
        if (aniso_pointset_n(ps) != n || aniso_pointset_realizations(ps) != 1) {
            status = aniso_error(ANISO_EFORMAT, "%s: printed %zu realisation(s) of %zu points, "
                                 "expected one of %zu", name, aniso_pointset_realizations(ps),
                                 aniso_pointset_n(ps), n);
        } else {
            memcpy(out, aniso_pointset_const_data(ps, 0), n * d * sizeof(double));
        }
        aniso_pointset_free(ps);
    }
done_buf:
    free(buf);
done_argv:
    for (i = 0; i < e->nwords; i++)
        free(argv[i]);
    free(argv);
    return status;
}
