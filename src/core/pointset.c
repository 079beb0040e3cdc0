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

static int
push_value(reader *rd, double x)
{
    if (rd->nv == rd->cap) {
        size_t ncap = rd->cap ? 2 * rd->cap : 4096;
        double *nv;
        if (ncap > ANISO_POINTSET_MAX_VALUES)
            return aniso_error(ANISO_ENOMEM, "%s: too many coordinates (more than %zu)",
                               rd->name, (size_t) ANISO_POINTSET_MAX_VALUES);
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
    char *tok[ANISO_MAX_DIM + 1];
    size_t ntok = 0, j;
    double x[ANISO_MAX_DIM];
    int status;

    status = tokenize(rd, line, s, tok, &ntok, ANISO_MAX_DIM + 1);
    if (status)
        return status;
    if (ntok == 0)
        return ANISO_SUCCESS;
    if (ntok > ANISO_MAX_DIM)
        return aniso_error(ANISO_EFORMAT, "%s:%zu: more than %d coordinates on a line",
                           rd->name, line, ANISO_MAX_DIM);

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
                               rd->name, line, j + 1, tok[j]);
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
                                   tok[j]);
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

int
aniso_pointset_read_stream(FILE *fp, const char *name, const aniso_read_options *opt,
                           aniso_pointset **out)
{
    static const aniso_read_options defaults = { 0, 0 };
    reader rd;
    char *buf = NULL;
    size_t bufcap = 0, line = 0;
    ssize_t len;
    int status = ANISO_SUCCESS;

    memset(&rd, 0, sizeof rd);
    rd.name = name;
    rd.opt = opt ? opt : &defaults;
    rd.count = -1;

    while ((len = getline(&buf, &bufcap, fp)) >= 0) {
        line++;
        if ((size_t) len != strlen(buf)) {
            status = aniso_error(ANISO_EFORMAT, "%s:%zu: NUL byte in a text file", name, line);
            break;
        }
        if (is_separator_line(buf)) {
            if ((status = end_realisation(&rd, line)))
                break;
            continue;
        }
        {
            char *s = buf;
            while (isspace((unsigned char) *s))
                s++;
            if (*s == '#' || *s == '%')
                continue; /* header or comment */
        }
        if ((status = parse_line(&rd, line, buf)))
            break;
    }
    if (!status && ferror(fp))
        status = aniso_error(ANISO_EIO, "%s: read error: %s", name, strerror(errno));
    if (!status)
        status = end_realisation(&rd, line);
    if (!status && rd.nreal == 0)
        status = aniso_error(ANISO_EFORMAT, "%s: no points in the file", name);
    if (!status) {
        aniso_pointset *ps = aniso_pointset_alloc(rd.sizes[0], rd.d, rd.nreal);
        if (!ps) {
            status = aniso_error_prefix(ANISO_ENOMEM, "%s", name);
        } else {
            memcpy(ps->data, rd.v, rd.nv * sizeof(double));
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

int
aniso_pointset_write_stream(const aniso_pointset *ps, FILE *fp, const char *name)
{
    size_t r, k, j;

    fprintf(fp, "# sampler %s\n# n %zu\n# d %zu\n# realizations %zu\n# seed %llu\n",
            ps->sampler ? ps->sampler : "unknown", ps->n, ps->d, ps->r,
            (unsigned long long) ps->seed);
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
