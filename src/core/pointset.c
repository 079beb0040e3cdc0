/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* pointset.c: the point-set container, validation, text I/O and atomic
 * output files (see pointset.h). */
#include <config.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "numeric.h"
#include "pointset.h"

struct aniso_pointset {
    size_t n, d, r;
    double *data;
    char *sampler;
    uint64_t seed;
};

aniso_pointset *
aniso_pointset_alloc(size_t n, size_t d, size_t realizations)
{
    aniso_pointset *ps;

    if (n == 0 || d == 0 || realizations == 0) {
        aniso_error(ANISO_EINVAL, "point set size must be positive (n=%zu, d=%zu, R=%zu)",
                    n, d, realizations);
        return NULL;
    }
    if (d > ANISO_MAX_DIM) {
        aniso_error(ANISO_EINVAL, "dimension %zu exceeds the maximum %d", d, ANISO_MAX_DIM);
        return NULL;
    }
    /* Compare by division so that the product cannot overflow. */
    if (n > ANISO_POINTSET_MAX_VALUES / d / realizations) {
        aniso_error(ANISO_ENOMEM, "point set of n=%zu, d=%zu, R=%zu is too large "
                    "(at most %zu coordinates)", n, d, realizations,
                    (size_t) ANISO_POINTSET_MAX_VALUES);
        return NULL;
    }
    if (aniso_memory_check(n * d * realizations, sizeof(double), "the point set") != 0)
        return NULL;
    ps = calloc(1, sizeof *ps);
    if (!ps) {
        aniso_error(ANISO_ENOMEM, "out of memory allocating a point set");
        return NULL;
    }
    ps->data = calloc(n * d * realizations, sizeof(double));
    if (!ps->data) {
        free(ps);
        aniso_error(ANISO_ENOMEM, "out of memory allocating %zu x %zu x %zu points",
                    n, d, realizations);
        return NULL;
    }
    ps->n = n;
    ps->d = d;
    ps->r = realizations;
    return ps;
}

void
aniso_pointset_free(aniso_pointset *ps)
{
    if (!ps)
        return;
    free(ps->data);
    free(ps->sampler);
    free(ps);
}

size_t aniso_pointset_n(const aniso_pointset *ps) { return ps->n; }
size_t aniso_pointset_dim(const aniso_pointset *ps) { return ps->d; }
size_t aniso_pointset_realizations(const aniso_pointset *ps) { return ps->r; }

double *
aniso_pointset_data(aniso_pointset *ps, size_t r)
{
    return ps->data + r * ps->n * ps->d;
}

const double *
aniso_pointset_const_data(const aniso_pointset *ps, size_t r)
{
    return ps->data + r * ps->n * ps->d;
}

void
aniso_pointset_set_source(aniso_pointset *ps, const char *sampler, uint64_t seed)
{
    free(ps->sampler);
    ps->sampler = sampler ? strdup(sampler) : NULL;
    ps->seed = seed;
}

const char *
aniso_pointset_sampler(const aniso_pointset *ps)
{
    return ps->sampler;
}

uint64_t
aniso_pointset_seed(const aniso_pointset *ps)
{
    return ps->seed;
}

int
aniso_pointset_project(const aniso_pointset *ps, const size_t *dims, size_t k,
                       aniso_pointset **out)
{
    aniso_pointset *p;
    size_t i, j;

    for (j = 0; j < k; j++)
        if (dims[j] >= ps->d)
            return aniso_error(ANISO_EINVAL, "projection dimension %zu does not exist "
                               "(the points have %zu dimensions, numbered from 0)",
                               dims[j], ps->d);
    p = aniso_pointset_alloc(ps->n, k, ps->r);
    if (!p)
        return ANISO_ENOMEM;
    for (i = 0; i < ps->n * ps->r; i++)
        for (j = 0; j < k; j++)
            p->data[i * k + j] = ps->data[i * ps->d + dims[j]];
    aniso_pointset_set_source(p, ps->sampler, ps->seed);
    *out = p;
    return ANISO_SUCCESS;
}

int
aniso_pointset_slice(const aniso_pointset *ps, size_t first, size_t count,
                     aniso_pointset **out)
{
    aniso_pointset *p;

    if (count == 0 || first + count > ps->r || first + count < first)
        return aniso_error(ANISO_EINVAL, "realisations %zu..%zu do not exist (the set has %zu)",
                           first, first + count, ps->r);
    p = aniso_pointset_alloc(ps->n, ps->d, count);
    if (!p)
        return ANISO_ENOMEM;
    memcpy(p->data, aniso_pointset_const_data(ps, first),
           count * ps->n * ps->d * sizeof(double));
    aniso_pointset_set_source(p, ps->sampler, ps->seed);
    *out = p;
    return ANISO_SUCCESS;
}

int
aniso_pointset_validate(const aniso_pointset *ps)
{
    size_t i, total = ps->n * ps->d * ps->r;

    for (i = 0; i < total; i++) {
        double x = ps->data[i];
        if (!(x >= 0.0 && x < 1.0)) {
            size_t j = i % ps->d, k = (i / ps->d) % ps->n, r = i / ps->d / ps->n;
            return aniso_error(ANISO_EDOM,
                               "realisation %zu, point %zu, coordinate %zu is %.17g, "
                               "not in [0,1)", r, k, j, x);
        }
    }
    return ANISO_SUCCESS;
}

/* ---- reading ------------------------------------------------------------ */

typedef struct {
    const char *name;
    const aniso_read_options *opt;
    double *v;          /* all coordinates read so far */
    size_t nv, cap;
    size_t d;           /* dimension, 0 until the first point */
    size_t d_line;      /* line that fixed d */
    size_t *sizes;      /* points per finished realisation */
    size_t nreal, capreal;
    size_t cur;         /* points in the current realisation */
    size_t cur_start;   /* line of its first point */
    long count;         /* expected size from a PSA count line, -1 if none */
    size_t count_line;
    int seen_data;      /* any non-comment line yet (for CSV header detection) */
} reader;

/* Quote up to 40 bytes of a token for a message: printable ASCII as is,
 * anything else as \xHH, so binary input never reaches a terminal raw. */
static const char *
quoted(const char *t, char *buf, size_t size)
{
    size_t o = 0, i;
    for (i = 0; t[i] && o + 8 < size; i++) {
        unsigned char c = (unsigned char) t[i];
        if (i == 40) {
            memcpy(buf + o, "...", 3);
            o += 3;
            break;
        }
        if (c >= 0x20 && c < 0x7f)
            buf[o++] = (char) c;
        else
            o += (size_t) snprintf(buf + o, size - o, "\\x%02x", c);
    }
    buf[o] = '\0';
    return buf;
}

static int
push_value(reader *rd, double x)
{
    if (rd->nv == rd->cap) {
        size_t ncap = rd->cap ? 2 * rd->cap : 4096;
        double *nv;
        if (rd->cap >= ANISO_POINTSET_MAX_VALUES)
            return aniso_error(ANISO_ENOMEM, "%s: too many coordinates (the limit is %zu)",
                               rd->name, (size_t) ANISO_POINTSET_MAX_VALUES);
        if (ncap > ANISO_POINTSET_MAX_VALUES)
            ncap = ANISO_POINTSET_MAX_VALUES;
        if (aniso_memory_check(ncap, sizeof *nv, "reading the points") != 0)
            return aniso_error_prefix(ANISO_ENOMEM, "%s", rd->name);
        nv = realloc(rd->v, ncap * sizeof *nv);
        if (!nv)
            return aniso_error(ANISO_ENOMEM, "%s: out of memory reading points", rd->name);
        rd->v = nv;
        rd->cap = ncap;
    }
    rd->v[rd->nv++] = x;
    return ANISO_SUCCESS;
}

/* Close the current realisation; `line` is where it ended (for messages). */
static int
end_realisation(reader *rd, size_t line)
{
    if (rd->count >= 0 && (size_t) rd->count != rd->cur)
        return aniso_error(ANISO_EFORMAT, "%s:%zu: count line says %ld points but %zu follow",
                           rd->name, rd->count_line, rd->count, rd->cur);
    rd->count = -1;
    if (rd->cur == 0)
        return ANISO_SUCCESS;
    if (rd->nreal > 0 && rd->sizes[0] != rd->cur)
        return aniso_error(ANISO_EFORMAT, "%s:%zu: realisation %zu (lines %zu-%zu) has %zu "
                           "points but realisation 1 has %zu", rd->name, line, rd->nreal + 1,
                           rd->cur_start, line, rd->cur, rd->sizes[0]);
    if (rd->nreal == rd->capreal) {
        size_t ncap = rd->capreal ? 2 * rd->capreal : 16;
        size_t *ns = realloc(rd->sizes, ncap * sizeof *ns);
        if (!ns)
            return aniso_error(ANISO_ENOMEM, "%s: out of memory", rd->name);
        rd->sizes = ns;
        rd->capreal = ncap;
    }
    rd->sizes[rd->nreal++] = rd->cur;
    rd->cur = 0;
    return ANISO_SUCCESS;
}

static int
is_separator_line(const char *s)
{
    /* A line holding only '#' (UTK's and aniso's realisation separator). */
    while (isspace((unsigned char) *s))
        s++;
    if (*s != '#')
        return 0;
    s++;
    while (isspace((unsigned char) *s))
        s++;
    return *s == '\0';
}

static int
is_count_token(const char *tok, size_t len)
{
    size_t i;
    if (len == 0 || len > 12)
        return 0;
    for (i = 0; i < len; i++)
        if (!isdigit((unsigned char) tok[i]))
            return 0;
    return 1;
}

/* Split a line into tokens in place; separators are whitespace and commas.
 * An empty field between two commas is an error. */
static int
tokenize(reader *rd, size_t line, char *s, char **tok, size_t *ntok, size_t max)
{
    size_t n = 0;
    int after_comma = 0;

    for (;;) {
        while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n')
            s++;
        if (*s == '\0')
            break;
        if (*s == ',') {
            if (after_comma || n == 0)
                return aniso_error(ANISO_EFORMAT, "%s:%zu: empty field", rd->name, line);
            after_comma = 1;
            s++;
            continue;
        }
        if (n == max)
            return aniso_error(ANISO_EFORMAT, "%s:%zu: more than %zu coordinates on a line",
                               rd->name, line, max);
        tok[n++] = s;
        after_comma = 0;
        while (*s && *s != ',' && *s != ' ' && *s != '\t' && *s != '\r' && *s != '\n')
            s++;
        if (*s == ',') {
            *s++ = '\0';
            after_comma = 1;
            continue;
        }
        if (*s)
            *s++ = '\0';
    }
    if (after_comma)
        return aniso_error(ANISO_EFORMAT, "%s:%zu: empty field at the end of the line",
                           rd->name, line);
    *ntok = n;
    return ANISO_SUCCESS;
}

static int
parse_line(reader *rd, size_t line, char *s)
{
    char *all[ANISO_POINTSET_MAX_FIELDS + 1], *tok[ANISO_MAX_DIM + 1];
    size_t nall = 0, ntok = 0, j;
    double x[ANISO_MAX_DIM];
    char qb[200];
    int status;
    const size_t *cols = rd->opt->columns;
    size_t ncols = rd->opt->ncolumns;

    status = tokenize(rd, line, s, all, &nall,
                      ncols ? ANISO_POINTSET_MAX_FIELDS : ANISO_MAX_DIM + 1);
    if (status)
        return status;
    if (nall == 0)
        return ANISO_SUCCESS;
    if (nall > ANISO_MAX_DIM && !ncols)
        return aniso_error(ANISO_EFORMAT, "%s:%zu: more than %d coordinates on a line",
                           rd->name, line, ANISO_MAX_DIM);
    if (ncols && !(nall == 1 && is_count_token(all[0], strlen(all[0])) && rd->cur == 0)) {
        /* Selected columns (numbered from 1), in the order asked. */
        for (j = 0; j < ncols; j++) {
            if (cols[j] == 0 || cols[j] > nall)
                return aniso_error(ANISO_EFORMAT, "%s:%zu: column %zu selected but the line "
                                   "has %zu fields", rd->name, line, cols[j], nall);
            tok[j] = all[cols[j] - 1];
        }
        ntok = ncols;
    } else {
        for (j = 0; j < nall; j++)
            tok[j] = all[j];
        ntok = nall;
    }

    /* PSA's count line: one bare non-negative integer where a block may
     * start.  A 1-D point is in [0,1), so only "0" could be confused, and a
     * count of zero is no block: treat "0" as a point. */
    if (ntok == 1 && is_count_token(tok[0], strlen(tok[0])) && strcmp(tok[0], "0") != 0
        && (rd->cur == 0 || rd->count >= 0)) {
        if (rd->count >= 0 || rd->cur > 0) {
            status = end_realisation(rd, line - 1);
            if (status)
                return status;
        }
        errno = 0;
        rd->count = strtol(tok[0], NULL, 10);
        if (errno)
            return aniso_error(ANISO_EFORMAT, "%s:%zu: count %s out of range", rd->name, line,
                               tok[0]);
        rd->count_line = line;
        rd->seen_data = 1;
        return ANISO_SUCCESS;
    }

    for (j = 0; j < ntok; j++) {
        char *end;
        errno = 0;
        x[j] = strtod(tok[j], &end);
        if (end == tok[j] || *end != '\0') {
            /* A CSV header row: the first data line, all fields names. */
            if (!rd->seen_data && rd->nv == 0) {
                size_t i;
                int all_names = 1;
                for (i = 0; i < ntok; i++)
                    if (!isalpha((unsigned char) tok[i][0]) && tok[i][0] != '_'
                        && tok[i][0] != '"')
                        all_names = 0;
                if (all_names) {
                    rd->seen_data = 1;
                    return ANISO_SUCCESS;
                }
            }
            return aniso_error(ANISO_EFORMAT, "%s:%zu: field %zu '%s' is not a number",
                               rd->name, line, ncols ? cols[j] : j + 1,
                               quoted(tok[j], qb, sizeof qb));
        }
        if (isnan(x[j]))
            return aniso_error(ANISO_EDOM, "%s:%zu: field %zu is NaN", rd->name, line, j + 1);
        if (isinf(x[j]))
            return aniso_error(ANISO_EDOM, "%s:%zu: field %zu is infinite", rd->name, line,
                               j + 1);
        if (!(x[j] >= 0.0 && x[j] < 1.0)) {
            if (!rd->opt->wrap)
                return aniso_error(ANISO_EDOM, "%s:%zu: coordinate %s is outside [0,1) "
                                   "(use --wrap to fold it onto the torus)", rd->name, line,
                                   quoted(tok[j], qb, sizeof qb));
            x[j] -= floor(x[j]);
            if (x[j] >= 1.0) /* -1e-20 - floor() rounds to 1 */
                x[j] = 0.0;
        }
    }
    rd->seen_data = 1;

    if (rd->d == 0) {
        if (rd->opt->expect_dim && ntok != rd->opt->expect_dim)
            return aniso_error(ANISO_EFORMAT, "%s:%zu: points have %zu coordinates, expected %zu",
                               rd->name, line, ntok, rd->opt->expect_dim);
        rd->d = ntok;
        rd->d_line = line;
    } else if (ntok != rd->d) {
        return aniso_error(ANISO_EFORMAT, "%s:%zu: ragged row: %zu coordinates, but line %zu has %zu",
                           rd->name, line, ntok, rd->d_line, rd->d);
    }
    if (rd->cur == 0)
        rd->cur_start = line;
    for (j = 0; j < ntok; j++)
        if ((status = push_value(rd, x[j])))
            return status;
    rd->cur++;
    /* A PSA block ends when its count is reached. */
    if (rd->count >= 0 && rd->cur == (size_t) rd->count)
        return end_realisation(rd, line);
    return ANISO_SUCCESS;
}

/* Read one line of at most ANISO_POINTSET_MAX_LINE bytes into *buf (NUL
 * terminated, without its end-of-line).  Returns 1 for a line, 0 at end of
 * file, or a negative value after recording an error: binary data (a NUL
 * or other control byte), a bare CR line ending, or an over-long line.
 * Reading byte by byte is what lets an endless /dev/zero fail at its first
 * byte instead of after gigabytes. */
static int
read_line(FILE *fp, const char *name, size_t line, char **buf, size_t *cap, int *status)
{
    size_t len = 0;
    int c, any = 0;

    for (;;) {
        c = getc_unlocked(fp);
        if (c == EOF)
            break;
        any = 1;
        if (c == '\n')
            break;
        if (c == '\r') {
            int next = getc_unlocked(fp);
            if (next == '\n' || next == EOF)
                break;
            *status = aniso_error(ANISO_EFORMAT, "%s:%zu: bare CR (carriage return) line "
                                  "endings are not supported: convert them to LF, e.g. "
                                  "tr '\\r' '\\n'", name, line);
            return -1;
        }
        if ((c < 0x20 && c != '\t' && c != '\f' && c != '\v') || c == 0x7f) {
            *status = aniso_error(ANISO_EFORMAT, "%s:%zu: binary byte \\x%02x at column %zu: "
                                  "not a text point file (binary formats such as UTK's .bin "
                                  "and PSA's .rps are not supported; export the points as "
                                  "text)", name, line, c, len + 1);
            return -1;
        }
        if (len >= ANISO_POINTSET_MAX_LINE) {
            *status = aniso_error(ANISO_EFORMAT, "%s:%zu: line longer than the limit of "
                                  "%zu bytes", name, line, (size_t) ANISO_POINTSET_MAX_LINE);
            return -1;
        }
        if (len + 2 > *cap) {
            size_t ncap = *cap ? 2 * *cap : 256;
            char *nb = realloc(*buf, ncap);
            if (!nb) {
                *status = aniso_error(ANISO_ENOMEM, "%s: out of memory", name);
                return -1;
            }
            *buf = nb;
            *cap = ncap;
        }
        (*buf)[len++] = (char) c;
    }
    if (!any)
        return 0;
    if (!*buf) {
        if (!(*buf = malloc(*cap = 256))) {
            *status = aniso_error(ANISO_ENOMEM, "%s: out of memory", name);
            return -1;
        }
    }
    (*buf)[len] = '\0';
    return 1;
}

/* A file that is not text at all gets a message naming its format. */
static int
reject_known_binary(const char *name)
{
    size_t n = strlen(name);
    if (n >= 4 && strcmp(name + n - 4, ".rps") == 0)
        return aniso_error(ANISO_ENOTSUP, "%s: PSA's .rps format is not supported: export "
                           "the points as text (one point per line)", name);
    return ANISO_SUCCESS;
}

int
aniso_pointset_read_stream(FILE *fp, const char *name, const aniso_read_options *opt,
                           aniso_pointset **out)
{
    static const aniso_read_options defaults;
    reader rd;
    char *buf = NULL;
    size_t bufcap = 0, line = 0;
    int status = ANISO_SUCCESS, got;

    memset(&rd, 0, sizeof rd);
    rd.name = name;
    rd.opt = opt ? opt : &defaults;
    rd.count = -1;
    if (rd.opt->ncolumns > ANISO_MAX_DIM)
        return aniso_error(ANISO_EINVAL, "%s: %zu columns selected, at most %d", name,
                           rd.opt->ncolumns, ANISO_MAX_DIM);
    if ((status = reject_known_binary(name)))
        return status;

    flockfile(fp);
    while ((got = read_line(fp, name, line + 1, &buf, &bufcap, &status)) > 0) {
        char *s = buf;
        line++;
        /* A UTF-8 byte-order mark (spreadsheet exports) is not data. */
        if (line == 1 && (unsigned char) s[0] == 0xef && (unsigned char) s[1] == 0xbb
            && (unsigned char) s[2] == 0xbf)
            s += 3;
        if (is_separator_line(s)) {
            if ((status = end_realisation(&rd, line)))
                break;
            continue;
        }
        {
            char *t = s;
            while (isspace((unsigned char) *t))
                t++;
            if (*t == '#' || *t == '%')
                continue; /* header or comment */
        }
        if ((status = parse_line(&rd, line, s)))
            break;
    }
    funlockfile(fp);
    if (got < 0 && !status)
        status = ANISO_EFORMAT;
    if (!status && ferror(fp))
        status = aniso_error(ANISO_EIO, "%s: read error: %s", name, strerror(errno));
    if (!status)
        status = end_realisation(&rd, line);
    if (!status && rd.nreal == 0)
        status = aniso_error(ANISO_EFORMAT, "%s: no points in the file", name);
    if (!status) {
        /* The set adopts the values read (no second copy). */
        aniso_pointset *ps = calloc(1, sizeof *ps);
        double *v = rd.v;
        if (ps && rd.nv < rd.cap && (v = realloc(rd.v, rd.nv * sizeof *v)) == NULL)
            v = rd.v;
        if (!ps) {
            status = aniso_error(ANISO_ENOMEM, "%s: out of memory", name);
        } else {
            ps->n = rd.sizes[0];
            ps->d = rd.d;
            ps->r = rd.nreal;
            ps->data = v;
            rd.v = NULL;
            aniso_pointset_set_source(ps, name, 0);
            *out = ps;
        }
    }
    free(buf);
    free(rd.v);
    free(rd.sizes);
    return status;
}

int
aniso_pointset_parse_columns(const char *spec, size_t *cols, size_t max, size_t *ncols)
{
    const char *p = spec;
    size_t n = 0;

    for (;;) {
        char *end;
        unsigned long v;
        if (!isdigit((unsigned char) *p))
            return aniso_error(ANISO_EINVAL, "columns '%s': expected column numbers from 1, "
                               "separated by commas (e.g. 2,3)", spec);
        errno = 0;
        v = strtoul(p, &end, 10);
        if (errno || v == 0 || v > ANISO_POINTSET_MAX_FIELDS)
            return aniso_error(ANISO_EINVAL, "columns '%s': column %.20s is not in 1..%d",
                               spec, p, ANISO_POINTSET_MAX_FIELDS);
        if (n == max)
            return aniso_error(ANISO_EINVAL, "columns '%s': more than %zu columns", spec, max);
        cols[n++] = (size_t) v;
        p = end;
        if (*p == '\0')
            break;
        if (*p != ',')
            return aniso_error(ANISO_EINVAL, "columns '%s': expected column numbers from 1, "
                               "separated by commas (e.g. 2,3)", spec);
        p++;
    }
    *ncols = n;
    return ANISO_SUCCESS;
}

int
aniso_pointset_read(const char *path, const aniso_read_options *opt, aniso_pointset **out)
{
    FILE *fp;
    int status;
    struct stat st;

    if (strcmp(path, "-") == 0)
        return aniso_pointset_read_stream(stdin, "<stdin>", opt, out);
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return aniso_error(ANISO_EIO, "%s: is a directory, not a point file", path);
    fp = fopen(path, "r");
    if (!fp)
        return aniso_error(ANISO_EIO, "%s: cannot open: %s", path, strerror(errno));
    status = aniso_pointset_read_stream(fp, path, opt, out);
    fclose(fp);
    return status;
}

/* ---- writing ------------------------------------------------------------ */

char *
aniso_pointset_escape(const char *s)
{
    size_t len;
    char *out;
    if (!s)
        s = "unknown";
    len = aniso_numeric_escape(s, NULL, 0, 0);
    if (!(out = malloc(len + 1))) {
        aniso_error(ANISO_ENOMEM, "out of memory");
        return NULL;
    }
    aniso_numeric_escape(s, out, len + 1, 0);
    return out;
}

int
aniso_pointset_write_stream(const aniso_pointset *ps, FILE *fp, const char *name)
{
    size_t r, k, j;
    char *sampler = aniso_pointset_escape(ps->sampler);

    if (!sampler)
        return ANISO_ENOMEM;
    fprintf(fp, "# sampler %s\n# n %zu\n# d %zu\n# realizations %zu\n# seed %llu\n",
            sampler, ps->n, ps->d, ps->r, (unsigned long long) ps->seed);
    free(sampler);
    for (r = 0; r < ps->r; r++) {
        const double *p = aniso_pointset_const_data(ps, r);
        if (r > 0)
            fputs("#\n", fp);
        for (k = 0; k < ps->n; k++) {
            for (j = 0; j < ps->d; j++)
                fprintf(fp, j ? " %.17g" : "%.17g", p[k * ps->d + j]);
            fputc('\n', fp);
        }
    }
    if (ferror(fp))
        return aniso_error(ANISO_EIO, "%s: write error: %s", name, strerror(errno));
    return ANISO_SUCCESS;
}

int
aniso_pointset_write(const aniso_pointset *ps, const char *path)
{
    aniso_outfile *f;
    int status = aniso_outfile_open(path, &f);
    if (status)
        return status;
    status = aniso_pointset_write_stream(ps, aniso_outfile_stream(f), path);
    if (status) {
        aniso_outfile_abort(f);
        return status;
    }
    return aniso_outfile_commit(f);
}
