/* report.c: per-sampler convergence reports and the comparison page (see
 * report.h).
 *
 * Flow of one report: resolve the sizes, make a temporary folder, then
 *   sampler facts -> point-set pictures -> spectra (+ radial mean,
 *   anisotropy) -> directional profiles and fits over an N sweep (b_k,
 *   rho_k, N_k, c_k) -> angular scan -> variance sweeps per integrand ->
 *   predicted rates and verdicts -> `aniso prove` status,
 * each piece adding its numbers to one JSON document and its figure scripts
 * to the folder; then gnuplot draws every figure in one run, index.html is
 * rendered from the JSON, and the folder is renamed into place.
 */
#include <config.h>

#ifndef _GNU_SOURCE
#define _GNU_SOURCE 1
#endif

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <jansson.h>

#include "../core/error.h"
#include "../spectrum/fit.h"
#include "../verify/integrand.h"
#include "../core/outfile.h"
#include "plot.h"
#include "../core/pointset.h"
#include "../spectrum/profile.h"
#include "../theory/prove.h"
#include "../theory/rate.h"
#include "report.h"
#include "../core/rng.h"
#include "../samplers/sampler.h"
#include "../spectrum/spectrum.h"
#include "../verify/variance.h"
#include "../verify/verify.h"

#define MAX_N 64            /* N values in a profile sweep */
#define MAX_DIRS 16         /* table directions */
#define MAX_PROJ 4          /* 2-D projections shown */
#define CONFIDENCE 0.95
#define MODEL_TOLERANCE 0.1
#define INCONCLUSIVE_HALF_WIDTH 0.1

/* ---- small helpers --------------------------------------------------------------- */

static double
wall_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static char *
path_join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s/%s", a, b);
    return s;
}

static json_t *
jnum(double x)
{
    return isfinite(x) ? json_real(x) : json_null();
}

static json_t *
jpair(const double v[2])
{
    json_t *a = json_array();
    json_array_append_new(a, jnum(v[0]));
    json_array_append_new(a, jnum(v[1]));
    return a;
}

static json_t *
jpair2(double lo, double hi)
{
    double v[2];
    v[0] = lo;
    v[1] = hi;
    return jpair(v);
}

static json_t *
jstr(const char *s)
{
    return s ? json_string(s) : json_null();
}

static json_t *
jarray_d(const double *v, size_t n)
{
    json_t *a = json_array();
    size_t i;
    for (i = 0; i < n; i++)
        json_array_append_new(a, jnum(v[i]));
    return a;
}

static double
get_d(const json_t *o, const char *key)
{
    json_t *v = json_object_get(o, key);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

static const char *
get_s(const json_t *o, const char *key)
{
    json_t *v = json_object_get(o, key);
    return json_is_string(v) ? json_string_value(v) : NULL;
}

static double
get_ci(const json_t *o, const char *key, int i)
{
    json_t *v = json_object_get(o, key);
    json_t *e = json_is_array(v) ? json_array_get(v, (size_t) i) : NULL;
    return json_is_number(e) ? json_number_value(e) : NAN;
}

/* Remove a folder tree (no symbolic link is followed). */
static int
remove_tree(const char *path)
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
        p = path_join(path, e->d_name);
        if (!p || remove_tree(p) != 0)
            st = -1;
        free(p);
    }
    closedir(d);
    if (rmdir(path) != 0)
        st = -1;
    return st;
}

/* mkdir -p. */
static int
make_dirs(const char *path)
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
static int
split_dir(const char *dir, char **parent, char **base)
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

/* A fresh hidden folder beside dir: PARENT/.BASE.tmp-XXXXXX. */
/* Remove the temporary folders of earlier runs for parent/base that were
 * interrupted (".BASE.tmp-XXXXXX" and its ".old"): a folder is stale when
 * no process holds its lock (see make_temp_dir). */
static void
remove_stale_temps(const char *parent, const char *base)
{
    DIR *d = opendir(parent);
    struct dirent *e;
    size_t np = strlen(base) + 6;
    char *prefix = malloc(np + 1);
    if (!d || !prefix) {
        if (d)
            closedir(d);
        free(prefix);
        return;
    }
    snprintf(prefix, np + 1, ".%s.tmp-", base);
    while ((e = readdir(d))) {
        const char *rest;
        char *p;
        int fd;
        if (strncmp(e->d_name, prefix, np) != 0)
            continue;
        rest = e->d_name + np;
        if (strlen(rest) != 6 && !(strlen(rest) == 10 && strcmp(rest + 6, ".old") == 0))
            continue;
        if (!(p = path_join(parent, e->d_name)))
            continue;
        fd = open(p, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (fd >= 0) {
            if (flock(fd, LOCK_EX | LOCK_NB) == 0)
                remove_tree(p);
            close(fd);
        }
        free(p);
    }
    closedir(d);
    free(prefix);
}

/* A new temporary folder beside dir for building it, locked (*lock: its
 * descriptor, or -1) while this run lives. */
static int
make_temp_dir(const char *dir, char **tmp, int *lock)
{
    char *parent = NULL, *base = NULL, *t;
    size_t n;
    mode_t um;
    int st = split_dir(dir, &parent, &base);
    if (st)
        return st;
    if ((st = make_dirs(parent))) {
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
    /* Held until the run ends (the kernel drops it if the process dies), so
     * that a later run can tell a live temporary folder from a stale one. */
    *lock = open(t, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (*lock >= 0 && flock(*lock, LOCK_EX | LOCK_NB) != 0) {
        close(*lock);
        *lock = -1;
    }
    *tmp = t;
    return ANISO_SUCCESS;
}

/* Move the finished folder tmp to dir, replacing an older dir. */
static int
install_dir(const char *tmp, const char *dir)
{
    struct stat sb;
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
        remove_tree(tmp); /* now the old report */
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
        remove_tree(old);
        free(old);
    }
    return ANISO_SUCCESS;
}

/* ---- HTML output helpers --------------------------------------------------------------- */

static void
html_esc(FILE *fp, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", fp); break;
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '"': fputs("&quot;", fp); break;
        case '\'': fputs("&#39;", fp); break;
        default: fputc(*s, fp);
        }
    }
}

/* A number for the page: 4 significant digits, "–" when undefined. */
static const char *
fmt(char *buf, size_t size, double x)
{
    if (!isfinite(x))
        snprintf(buf, size, "&ndash;");
    else if (x == 0.0)
        snprintf(buf, size, "0");
    else if (fabs(x) >= 1e-3 && fabs(x) < 1e5)
        snprintf(buf, size, "%.4g", x);
    else
        snprintf(buf, size, "%.3e", x);
    /* A minus sign that reads as one. */
    if (buf[0] == '-') {
        memmove(buf + 7, buf + 1, strlen(buf));
        memcpy(buf, "&minus;", 7);
    }
    return buf;
}

static void
put_num(FILE *fp, double x)
{
    char b[64];
    fputs(fmt(b, sizeof b, x), fp);
}

static void
put_ci(FILE *fp, double x, double lo, double hi)
{
    char a[64], b[64], c[64];
    if (!isfinite(x)) {
        fputs("&ndash;", fp);
        return;
    }
    fputs(fmt(a, sizeof a, x), fp);
    if (isfinite(lo) && isfinite(hi))
        fprintf(fp, " <span class=\"ci\">[%s, %s]</span>", fmt(b, sizeof b, lo),
                fmt(c, sizeof c, hi));
}

/* A fitted exponent that must be >= 0 (b_k, c_k): a negative fit is a
 * failure of the fit, not a measurement, and is flagged as one. */
static void
put_fitted(FILE *fp, const char *name, double x, double lo, double hi)
{
    if (!(isfinite(x) && x < 0)) {
        put_ci(fp, x, lo, hi);
        return;
    }
    fprintf(fp, "<span class=\"unphysical\">outside its range (%s &ge; 0): the fit gave ",
            name);
    put_ci(fp, x, lo, hi);
    fputs("</span>", fp);
}

/* s with & < > " escaped for HTML, into buf (truncated to size). */
static const char *
esc(char *buf, size_t size, const char *s)
{
    size_t k = 0;
    for (; s && *s && k + 7 < size; s++) {
        const char *r = NULL;
        switch (*s) {
        case '&': r = "&amp;"; break;
        case '<': r = "&lt;"; break;
        case '>': r = "&gt;"; break;
        case '"': r = "&quot;"; break;
        default: break;
        }
        if (r) {
            memcpy(buf + k, r, strlen(r));
            k += strlen(r);
        } else {
            buf[k++] = *s;
        }
    }
    buf[k] = '\0';
    return buf;
}

/* A rate as gnuplot enhanced text: "N^-3/2 log N" -> "N^{-3/2} log N". */
static void
gp_rate(char *buf, size_t size, const char *s)
{
    size_t k = 0;
    for (; s && *s && k + 4 < size; s++) {
        if (*s == '^' && s[1] && s[1] != '{') {
            buf[k++] = '^';
            buf[k++] = '{';
            for (s++; *s && *s != ' ' && *s != ')' && k + 3 < size; s++)
                buf[k++] = *s;
            buf[k++] = '}';
            if (!*s)
                break;
            s--;
            continue;
        }
        if (*s == '_' || *s == '@' || *s == '&' || *s == '~') {
            buf[k++] = '\\';
        }
        buf[k++] = *s;
    }
    buf[k] = '\0';
}

/* ---- the report's state ------------------------------------------------------------------ */

typedef struct {
    long vec[ANISO_MAX_DIM];
    char label[64];       /* "0° (x axis)" */
    char plain[64];       /* for file names: "x", "xy-diag" */
    double angle;         /* in the XY plane, degrees (NaN off it) */
    aniso_profile_fit fit[MAX_N];  /* per profile N */
    int have[MAX_N];
    aniso_growth growth;
    int have_growth;
} direction;

/* What the variance JSON of one sweep says about its integrand. */
typedef struct {
    char id[96];           /* file-name part, e.g. "disk", "lightfield-sheared" */
    char spec[256];
    aniso_integrand_class cls;
    int sheared;
    double shear;
    char shear_note[64];
} sweep_spec;

typedef struct {
    aniso_report_options o;
    aniso_report_options given;   /* as the caller gave them (for "reproduce") */
    char name[256];
    char kind[16];                /* builtin, exec, input */
    char *dir, *tmp;
    json_t *doc, *figures, *problems;
    char **fig;                   /* figure names, drawing order */
    size_t nfig, capfig;
    aniso_report_result *res;
    double base, span;            /* progress range of this report */
    aniso_sampler *smp;
    const aniso_sampler_type *type;
    aniso_pointset **inputs;      /* input sets by increasing N */
    size_t ninputs;
    char **input_names;
    aniso_pointset **cache;       /* exec: sets by N */
    size_t ncache, capcache;
    size_t d;
    int deterministic;
    char spectrum_path[32];
    int gnuplot_ok;
    char gnuplot_msg[512], gnuplot_version[128];
    const json_t *prove;
    aniso_sampler *vsmp;          /* point files as a sampler, for verify (owns copies) */
    int tmp_lock;                 /* lock on tmp (see make_temp_dir), -1 or 0: none */
    /* profile sweep */
    size_t pn[MAX_N], npn, ispec;  /* N values, index of the spectrum N */
    direction dirs[MAX_DIRS];
    size_t ndirs;
} rctx;

static void
progress(rctx *c, const char *step, double frac)
{
    if (c->o.progress)
        c->o.progress(c->o.progress_ctx, c->name, step, c->base + c->span * frac);
}

static void problem(rctx *c, const char *section, const char *fmtstr, ...)
    __attribute__((format(printf, 3, 4)));

static void
problem(rctx *c, const char *section, const char *fmtstr, ...)
{
    char msg[1200];
    json_t *p;
    va_list ap;
    char **m;
    va_start(ap, fmtstr);
    vsnprintf(msg, sizeof msg, fmtstr, ap);
    va_end(ap);
    p = json_object();
    json_object_set_new(p, "section", json_string(section));
    json_object_set_new(p, "message", json_string(msg));
    json_array_append_new(c->problems, p);
    m = realloc(c->res->messages, (c->res->problems + 1) * sizeof *m);
    if (m) {
        size_t n = strlen(section) + strlen(msg) + 3;
        c->res->messages = m;
        m[c->res->problems] = malloc(n);
        if (m[c->res->problems]) {
            snprintf(m[c->res->problems], n, "%s: %s", section, msg);
            c->res->problems++;
        }
    }
}

/* Record the library's last error as a problem of section. */
static void
problem_lib(rctx *c, const char *section, const char *what, int status)
{
    const char *m = aniso_error_message();
    problem(c, section, "%s: %s", what, m[0] ? m : aniso_strerror(status));
    aniso_error_clear();
}

/* Write a figure's CSV and script and register it for drawing; the plot is
 * freed.  Returns the figure name in the document (NULL if not written). */
static const char *
figure(rctx *c, aniso_plot *p, const char *name, const char *title, const char *caption)
{
    json_t *f;
    char buf[300];
    int st;
    if (!p) {
        problem_lib(c, "figures", name, ANISO_ENOMEM);
        return NULL;
    }
    st = aniso_plot_write_script(p, c->tmp, name);
    aniso_plot_free(p);
    if (st) {
        problem_lib(c, "figures", name, st);
        return NULL;
    }
    if (c->nfig == c->capfig) {
        size_t cap = c->capfig ? 2 * c->capfig : 32;
        char **n = realloc(c->fig, cap * sizeof *n);
        if (!n) {
            problem(c, "figures", "%s: out of memory", name);
            return NULL;
        }
        c->fig = n;
        c->capfig = cap;
    }
    c->fig[c->nfig] = strdup(name);
    if (!c->fig[c->nfig])
        return NULL;
    c->nfig++;
    f = json_object();
    json_object_set_new(f, "title", json_string(title));
    json_object_set_new(f, "caption", json_string(caption ? caption : ""));
    snprintf(buf, sizeof buf, "%s.png", name);
    json_object_set_new(f, "png", json_string(buf));
    snprintf(buf, sizeof buf, "%s.svg", name);
    json_object_set_new(f, "svg", json_string(buf));
    snprintf(buf, sizeof buf, "%s.csv", name);
    json_object_set_new(f, "csv", json_string(buf));
    snprintf(buf, sizeof buf, "%s.gp", name);
    json_object_set_new(f, "gp", json_string(buf));
    json_object_set_new(f, "drawn", json_false());
    json_object_set_new(f, "error", json_null());
    json_object_set_new(c->figures, name, f);
    return c->fig[c->nfig - 1];
}

/* ---- options ---------------------------------------------------------------------------- */

void
aniso_report_options_default(aniso_report_options *o)
{
    memset(o, 0, sizeof *o);
    o->seed = 1;
}

static void
resolve(aniso_report_options *o)
{
    int t = o->thorough;
#define DEF(f, q, th) if (!o->f) o->f = t ? (th) : (q)
    if (o->tiny && !t) {
        DEF(picture_n, 64, 64);
        DEF(spectrum_n, 64, 64);
        DEF(spectrum_realizations, 4, 4);
        DEF(spectrum_freq, 16, 16);
        DEF(scan_angles, 8, 8);
        DEF(profile_n_min, 16, 16);
        DEF(profile_n_max, 256, 256);
        DEF(bootstrap, 20, 20);
        DEF(variance_n_min, 16, 16);
        DEF(variance_n_max, 256, 256);
        DEF(variance_realizations, 16, 16);
        DEF(predict_max_n, 64, 64);
        DEF(predict_realizations, 2, 2);
        DEF(exec_realizations, 4, 4);
    }
    DEF(picture_n, 256, 1024);
    DEF(spectrum_n, 1024, 4096);
    DEF(spectrum_realizations, 16, 64);
    DEF(spectrum_freq, 64, 128);
    DEF(scan_angles, 36, 90);
    DEF(profile_n_min, 64, 64);
    DEF(profile_n_max, 4096, 16384);
    DEF(bootstrap, 100, 200);
    DEF(variance_n_min, 16, 16);
    DEF(variance_n_max, 4096, 65536);
    DEF(variance_realizations, 128, 1000);
    DEF(predict_max_n, 256, 4096);
    DEF(predict_realizations, 4, 16);
    DEF(exec_realizations, 16, 64);
#undef DEF
    if (!(o->profile_ratio >= 1.1))
        o->profile_ratio = t ? 2.0 : 4.0;
    if (!(o->variance_ratio >= 1.1))
        o->variance_ratio = 2.0;
    if (!(o->plot_timeout > 0))
        o->plot_timeout = 60;
    if (!(o->exec_timeout > 0))
        o->exec_timeout = 60;
    if (o->variance_realizations < 2)
        o->variance_realizations = 2;
}

void
aniso_report_result_free(aniso_report_result *r)
{
    size_t i;
    if (!r)
        return;
    for (i = 0; i < r->problems; i++)
        free(r->messages[i]);
    free(r->messages);
    free(r->dir);
    free(r->index);
    free(r);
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

/* ---- point sets ---------------------------------------------------------------------------- */

/* N values the report can use in [lo, hi], about `ratio` apart. */
static size_t
n_sweep(rctx *c, size_t lo, size_t hi, double ratio, size_t *out, size_t max)
{
    size_t i, k = 0;
    if (c->smp)
        return aniso_sampler_n_sweep(c->smp, lo, hi, ratio, out, max);
    for (i = 0; i < c->ninputs && k < max; i++)
        out[k++] = aniso_pointset_n(c->inputs[i]);
    return k;
}

/* The usable N nearest to n (in ratio). */
static size_t
nearest_n(rctx *c, size_t n)
{
    size_t i, best = 0;
    double bd = INFINITY;
    if (c->smp)
        return aniso_sampler_round_n(c->smp, n);
    for (i = 0; i < c->ninputs; i++) {
        double dd = fabs(log((double) aniso_pointset_n(c->inputs[i]) / (double) n));
        if (dd < bd) {
            bd = dd;
            best = aniso_pointset_n(c->inputs[i]);
        }
    }
    return best;
}

/* R realisations (fewer if the source has fewer; 1 for deterministic
 * samplers) of n points into a new set. */
static int
get_set(rctx *c, size_t n, size_t R, aniso_pointset **out)
{
    size_t i, have;
    const aniso_pointset *src = NULL;
    *out = NULL;
    if (c->deterministic)
        R = 1;
    if (c->smp && c->type) {
        int st = aniso_sampler_generate(c->smp, n, R, c->o.seed, out);
        if (!st)
            aniso_pointset_set_source(*out, c->name, c->o.seed);
        return st;
    }
    if (c->smp) {
        /* exec: each run is a process; generate once per N and keep. */
        for (i = 0; i < c->ncache; i++)
            if (aniso_pointset_n(c->cache[i]) == n)
                src = c->cache[i];
        if (!src) {
            aniso_pointset *ps = NULL;
            size_t Rx = c->deterministic ? 1 : c->o.exec_realizations;
            int st;
            if (c->ncache == c->capcache) {
                size_t cap = c->capcache ? 2 * c->capcache : 16;
                aniso_pointset **nc = realloc(c->cache, cap * sizeof *nc);
                if (!nc)
                    return aniso_error(ANISO_ENOMEM, "out of memory");
                c->cache = nc;
                c->capcache = cap;
            }
            if ((st = aniso_sampler_generate(c->smp, n, Rx, c->o.seed, &ps)))
                return st;
            aniso_pointset_set_source(ps, c->name, c->o.seed);
            c->cache[c->ncache++] = ps;
            src = ps;
        }
    } else {
        for (i = 0; i < c->ninputs; i++)
            if (aniso_pointset_n(c->inputs[i]) == n)
                src = c->inputs[i];
        if (!src)
            return aniso_error(ANISO_EINVAL, "no input point set has N = %zu", n);
    }
    have = aniso_pointset_realizations(src);
    return aniso_pointset_slice(src, 0, R < have ? R : have, out);
}

/* Projection planes shown for a d-dimensional set. */
typedef struct {
    size_t dims[2];
    char label[16];      /* "XY" */
    char ax[2][8];       /* axis names "x", "y" */
} projection;

static size_t
projections(size_t d, projection *p)
{
    static const char *const names4 = "xyuv";
    static const char *const names3 = "xyz";
    size_t n = 0, i;
    static const size_t pairs4[4][2] = { { 0, 1 }, { 2, 3 }, { 0, 2 }, { 1, 3 } };
    static const size_t pairs3[3][2] = { { 0, 1 }, { 0, 2 }, { 1, 2 } };
    if (d == 2 || d > 4) {
        p[0].dims[0] = 0;
        p[0].dims[1] = 1;
        n = 1;
        if (d > 4) {
            p[1].dims[0] = 2;
            p[1].dims[1] = 3;
            n = 2;
        }
        for (i = 0; i < n; i++) {
            if (d == 2) {
                snprintf(p[i].ax[0], sizeof p[i].ax[0], "%c", "xy"[p[i].dims[0]]);
                snprintf(p[i].ax[1], sizeof p[i].ax[1], "%c", "xy"[p[i].dims[1]]);
                snprintf(p[i].label, sizeof p[i].label, "XY");
            } else {
                snprintf(p[i].ax[0], sizeof p[i].ax[0], "x%zu", p[i].dims[0]);
                snprintf(p[i].ax[1], sizeof p[i].ax[1], "x%zu", p[i].dims[1]);
                snprintf(p[i].label, sizeof p[i].label, "X%zuX%zu", p[i].dims[0], p[i].dims[1]);
            }
        }
        return n;
    }
    if (d == 3 || d == 4) {
        n = d == 4 ? 4 : 3;
        for (i = 0; i < n; i++) {
            const size_t *pr = d == 4 ? pairs4[i] : pairs3[i];
            const char *nm = d == 4 ? names4 : names3;
            p[i].dims[0] = pr[0];
            p[i].dims[1] = pr[1];
            snprintf(p[i].ax[0], sizeof p[i].ax[0], "%c", nm[pr[0]]);
            snprintf(p[i].ax[1], sizeof p[i].ax[1], "%c", nm[pr[1]]);
            snprintf(p[i].label, sizeof p[i].label, "%c%c", nm[pr[0]] - 32, nm[pr[1]] - 32);
        }
        return n;
    }
    return 0;
}

/* The sampler's name for figure text (escaped for gnuplot). */
static char *
gp_name(rctx *c)
{
    return aniso_plot_escape(c->name);
}

/* ---- point-set pictures ----------------------------------------------------------------- */

static void
section_pointset(rctx *c)
{
    projection pr[MAX_PROJ];
    size_t np = projections(c->d, pr), n = nearest_n(c, c->o.picture_n), i, k;
    aniso_pointset *ps = NULL;
    json_t *sec = json_object(), *arr = json_array();
    char *nm = gp_name(c);
    int st;

    json_object_set_new(sec, "n", json_integer((json_int_t) n));
    json_object_set_new(sec, "realization", json_integer(0));
    json_object_set_new(sec, "projections", arr);
    json_object_set_new(c->doc, "pointset", sec);
    if (!n || (st = get_set(c, n, 1, &ps))) {
        problem_lib(c, "point set", "the points for the picture", n ? st : ANISO_EINVAL);
        free(nm);
        return;
    }
    if (c->d == 1) {
        pr[0].dims[0] = 0;
        pr[0].dims[1] = 0;
        snprintf(pr[0].label, sizeof pr[0].label, "X");
        np = 1;
    }
    for (i = 0; i < np; i++) {
        const double *x = aniso_pointset_const_data(ps, 0);
        double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
        char title[400], name[64], cap[600];
        aniso_plot *p;
        aniso_plot_series s;
        const char *fig;
        json_t *e;
        if (!a || !b) {
            free(a);
            free(b);
            problem(c, "point set", "out of memory");
            break;
        }
        for (k = 0; k < n; k++) {
            a[k] = x[k * c->d + pr[i].dims[0]];
            b[k] = c->d == 1 ? ((double) k + 0.5) / (double) n : x[k * c->d + pr[i].dims[1]];
        }
        snprintf(title, sizeof title, "%s: N = %zu points, projection %s", nm ? nm : "", n,
                 pr[i].label);
        snprintf(name, sizeof name, "points-%s", pr[i].label);
        p = aniso_plot_alloc(title);
        if (p) {
            if (c->d == 1)
                aniso_plot_axes(p, "x", 0, "index (k + 1/2) / N", 0);
            else
                aniso_plot_axes(p, pr[i].ax[0], 0, pr[i].ax[1], 0);
            aniso_plot_xrange(p, 0, 1);
            aniso_plot_yrange(p, 0, 1);
            aniso_plot_square(p, 1);
            aniso_plot_size(p, 520, 520);
            aniso_plot_column(p, "a", a, n);
            aniso_plot_column(p, "b", b, n);
            memset(&s, 0, sizeof s);
            s.style = ANISO_PLOT_DOTS;
            s.x = "a";
            s.y = "b";
            s.color = "#1a1a1a";
            s.size = n > 2000 ? 0.6 : 1.0;
            aniso_plot_add(p, &s);
            aniso_plot_note(p, "realisation 0, as generated (no random shift); unit torus [0,1)^2");
        }
        snprintf(cap, sizeof cap, "Realisation 0 of %zu points, coordinates %s (dimensions %zu "
                 "and %zu of %zu), as generated.", n, pr[i].label, pr[i].dims[0] + 1,
                 pr[i].dims[1] + 1, c->d);
        fig = figure(c, p, name, title, cap);
        e = json_object();
        json_object_set_new(e, "label", json_string(pr[i].label));
        json_object_set_new(e, "dims", json_pack("[II]", (json_int_t) pr[i].dims[0],
                                                 (json_int_t) pr[i].dims[1]));
        json_object_set_new(e, "figure", jstr(fig));
        json_array_append_new(arr, e);
        free(a);
        free(b);
    }
    aniso_pointset_free(ps);
    free(nm);
}

/* ---- spectra ---------------------------------------------------------------------------- */

static void
section_spectra(rctx *c)
{
    projection pr[MAX_PROJ];
    size_t np = projections(c->d, pr), i, n, R;
    json_t *arr = json_array();
    aniso_pointset *ps = NULL;
    char *nm = gp_name(c);
    int st;

    json_object_set_new(c->doc, "spectra", arr);
    n = c->npn ? c->pn[c->ispec] : nearest_n(c, c->o.spectrum_n);
    if (!np) {
        free(nm);
        return;
    }
    if (!n || (st = get_set(c, n, c->o.spectrum_realizations, &ps))) {
        problem_lib(c, "spectrum", "the points for the spectra", n ? st : ANISO_EINVAL);
        free(nm);
        return;
    }
    R = aniso_pointset_realizations(ps);
    for (i = 0; i < np; i++) {
        aniso_spectrum_options so = aniso_spectrum_options_default(c->o.spectrum_freq);
        aniso_spectrum *s = NULL;
        aniso_radial *rad = NULL;
        json_t *e = json_object(), *rj;
        char title[400], name[64], cap[900], lab[96];
        const char *fig;
        size_t K = c->o.spectrum_freq, W = 2 * K + 1, j, cnt = W * W;
        double *u, *v, *pw, *po;
        aniso_plot *p;
        aniso_plot_series se;

        progress(c, "spectrum", 0.05 + 0.08 * (double) i / (double) np);
        so.dims[0] = pr[i].dims[0];
        so.dims[1] = pr[i].dims[1];
        json_array_append_new(arr, e);
        json_object_set_new(e, "label", json_string(pr[i].label));
        json_object_set_new(e, "dims", json_pack("[II]", (json_int_t) pr[i].dims[0],
                                                 (json_int_t) pr[i].dims[1]));
        json_object_set_new(e, "n", json_integer((json_int_t) n));
        json_object_set_new(e, "realizations", json_integer((json_int_t) R));
        json_object_set_new(e, "freq", json_integer((json_int_t) K));
        if ((st = aniso_spectrum_compute(ps, &so, &s))) {
            problem_lib(c, "spectrum", pr[i].label, st);
            continue;
        }
        snprintf(c->spectrum_path, sizeof c->spectrum_path, "%s",
                 aniso_spectrum_path_name(aniso_spectrum_path_used(s)));
        json_object_set_new(e, "path", json_string(c->spectrum_path));
        json_object_set_new(e, "error_bound", jnum(aniso_spectrum_error_bound(s)));

        /* The image. */
        u = malloc(cnt * sizeof *u);
        v = malloc(cnt * sizeof *v);
        pw = malloc(cnt * sizeof *pw);
        po = malloc(cnt * sizeof *po);
        if (u && v && pw && po) {
            const double *val = aniso_spectrum_values(s);
            long a, b;
            for (a = -(long) K, j = 0; a <= (long) K; a++)
                for (b = -(long) K; b <= (long) K; b++, j++) {
                    u[j] = (double) a;
                    v[j] = (double) b;
                    pw[j] = val[j];
                    po[j] = (a == 0 && b == 0) ? NAN : val[j];
                }
            snprintf(title, sizeof title, "%s (%s): expected periodogram\nN = %zu, mean of %zu "
                     "realisation%s", nm ? nm : "", pr[i].label, n, R, R == 1 ? "" : "s");
            snprintf(name, sizeof name, "spectrum-%s", pr[i].label);
            p = aniso_plot_alloc(title);
            if (p) {
                char xl[64], yl[64];
                snprintf(xl, sizeof xl, "frequency ν_%s (integer lattice)", pr[i].ax[0]);
                snprintf(yl, sizeof yl, "frequency ν_%s", pr[i].ax[1]);
                aniso_plot_axes(p, xl, 0, yl, 0);
                aniso_plot_xrange(p, -(double) K - 0.5, (double) K + 0.5);
                aniso_plot_yrange(p, -(double) K - 0.5, (double) K + 0.5);
                aniso_plot_square(p, 1);
                aniso_plot_size(p, 600, 540);
                aniso_plot_colorbar(p, "P(ν)  (log scale; random sampling = 1)", 1);
                aniso_plot_cbrange(p, 1e-3, 1e1);
                aniso_plot_column(p, "nu_x", u, cnt);
                aniso_plot_column(p, "nu_y", v, cnt);
                aniso_plot_column(p, "power", pw, cnt);
                aniso_plot_column(p, "power_off_dc", po, cnt);
                memset(&se, 0, sizeof se);
                se.style = ANISO_PLOT_IMAGE;
                se.x = "nu_x";
                se.y = "nu_y";
                se.z = "power_off_dc";
                aniso_plot_add(p, &se);
                aniso_plot_note(p, "P = |Σ_k exp(-2πi ν·x_k)|^2 / N; DC (P = N) left blank; "
                                   "colours fixed at 10^{-3} .. 10^{1} for every sampler");
            }
            snprintf(cap, sizeof cap, "Mean periodogram P(ν) = |Σ exp(−2πi ν·x<sub>k</sub>)|² / N "
                     "over %zu realisation%s at every integer frequency |ν<sub>%s</sub>|, "
                     "|ν<sub>%s</sub>| ≤ %zu, log colour scale fixed for all samplers (random "
                     "sampling is 1 everywhere; dark = little energy). DC, where P = N, is "
                     "blank. Path: %s.", R, R == 1 ? "" : "s", pr[i].ax[0], pr[i].ax[1], K,
                     c->spectrum_path);
            fig = figure(c, p, name, title, cap);
            json_object_set_new(e, "figure", jstr(fig));
            snprintf(lab, sizeof lab, "%s.csv", name);
            json_object_set_new(e, "csv", json_string(lab));
        } else {
            problem(c, "spectrum", "out of memory");
        }
        free(u);
        free(v);
        free(pw);
        free(po);

        /* Radial mean and anisotropy. */
        if ((st = aniso_radial_compute(s, 1.0, &rad))) {
            problem_lib(c, "spectrum", "radial mean", st);
        } else {
            double *cntd = malloc((rad->nshells ? rad->nshells : 1) * sizeof *cntd);
            double floor_db = 10.0 * log10(1.0 / (double) R);
            rj = json_object();
            json_object_set_new(rj, "width", jnum(rad->width));
            json_object_set_new(rj, "rho", jarray_d(rad->rho, rad->nshells));
            json_object_set_new(rj, "mean", jarray_d(rad->mean, rad->nshells));
            json_object_set_new(rj, "variance", jarray_d(rad->variance, rad->nshells));
            json_object_set_new(rj, "anisotropy_db", jarray_d(rad->anisotropy_db, rad->nshells));
            if (cntd) {
                for (j = 0; j < rad->nshells; j++)
                    cntd[j] = (double) rad->count[j];
                json_object_set_new(rj, "count", jarray_d(cntd, rad->nshells));
            }
            json_object_set_new(rj, "noise_floor_db", jnum(floor_db));
            json_object_set_new(e, "radial", rj);

            snprintf(title, sizeof title, "%s (%s): radial mean of the expected periodogram\n"
                     "N = %zu", nm ? nm : "", pr[i].label, n);
            snprintf(name, sizeof name, "radial-%s", pr[i].label);
            p = aniso_plot_alloc(title);
            if (p) {
                aniso_plot_axes(p, "|ν| (shell centre, width 1)", 0,
                                "mean of P over the shell (log)", 1);
                aniso_plot_column(p, "rho", rad->rho, rad->nshells);
                aniso_plot_column(p, "mean", rad->mean, rad->nshells);
                if (cntd)
                    aniso_plot_column(p, "count", cntd, rad->nshells);
                aniso_plot_size(p, 600, 420);
                aniso_plot_key(p, "bottom right");
                memset(&se, 0, sizeof se);
                se.style = ANISO_PLOT_LINESPOINTS;
                se.x = "rho";
                se.y = "mean";
                se.title = "radial mean";
                se.size = 0.8;
                aniso_plot_add(p, &se);
                memset(&se, 0, sizeof se);
                se.style = ANISO_PLOT_HLINE;
                se.value = 1.0;
                se.dashed = 1;
                se.color = "#7F7F7F";
                se.title = "random sampling (P = 1)";
                aniso_plot_add(p, &se);
                aniso_plot_note(p, "periodogram normalisation: random = 1; DC excluded");
            }
            snprintf(cap, sizeof cap, "Mean of P(ν) over shells k ≤ |ν| < k+1 (PSA's radial "
                     "mean) of the %s spectrum. Below the dashed line the sampler puts less "
                     "energy than random sampling; the rise from 0 to 1 is where its "
                     "stratification acts.", pr[i].label);
            fig = figure(c, p, name, title, cap);
            json_object_set_new(e, "radial_figure", jstr(fig));

            snprintf(title, sizeof title, "%s (%s): anisotropy of the expected periodogram\n"
                     "N = %zu", nm ? nm : "", pr[i].label, n);
            snprintf(name, sizeof name, "anisotropy-%s", pr[i].label);
            p = aniso_plot_alloc(title);
            if (p) {
                char hl[96];
                aniso_plot_axes(p, "|ν| (shell centre, width 1)", 0,
                                "anisotropy  10 log_{10}(variance / mean^2)  [dB]", 0);
                aniso_plot_column(p, "rho", rad->rho, rad->nshells);
                aniso_plot_column(p, "anisotropy_db", rad->anisotropy_db, rad->nshells);
                aniso_plot_size(p, 600, 440);
                aniso_plot_key(p, "below");
                memset(&se, 0, sizeof se);
                se.style = ANISO_PLOT_LINESPOINTS;
                se.x = "rho";
                se.y = "anisotropy_db";
                se.title = "anisotropy";
                se.color = "#D55E00";
                se.size = 0.8;
                aniso_plot_add(p, &se);
                memset(&se, 0, sizeof se);
                se.style = ANISO_PLOT_HLINE;
                se.value = floor_db;
                se.dashed = 1;
                se.color = "#7F7F7F";
                snprintf(hl, sizeof hl, "isotropic level for R = %zu: 10 log_{10}(1/R) dB", R);
                se.title = hl;
                aniso_plot_add(p, &se);
                aniso_plot_note(p, "PSA's definition: radial variance / radial mean^2 over each "
                                   "shell, in dB");
            }
            snprintf(cap, sizeof cap, "PSA's anisotropy: the variance of P(ν) over each shell "
                     "divided by the squared mean, in dB. An isotropic spectrum averaged over R "
                     "= %zu realisations sits near 10 log<sub>10</sub>(1/R) = %.1f dB (dashed); "
                     "peaks above it are directions where the spectrum differs.", R, floor_db);
            fig = figure(c, p, name, title, cap);
            json_object_set_new(e, "anisotropy_figure", jstr(fig));
            free(cntd);
            aniso_radial_free(rad);
        }
        aniso_spectrum_free(s);
    }
    aniso_pointset_free(ps);
    free(nm);
}

/* ---- directional profiles and fits --------------------------------------------------------- */

static void
add_dir(rctx *c, const long *v, const char *label, const char *plain)
{
    direction *d;
    size_t i;
    if (c->ndirs >= MAX_DIRS)
        return;
    d = &c->dirs[c->ndirs++];
    memset(d, 0, sizeof *d);
    for (i = 0; i < c->d; i++)
        d->vec[i] = v[i];
    snprintf(d->label, sizeof d->label, "%s", label);
    snprintf(d->plain, sizeof d->plain, "%s", plain);
    /* The angle in the XY plane when the direction lies in it. */
    d->angle = NAN;
    if (c->d >= 2) {
        int in_plane = 1;
        for (i = 2; i < c->d; i++)
            if (v[i])
                in_plane = 0;
        if (in_plane) {
            double a = atan2((double) v[1], (double) v[0]) * 180.0 / M_PI;
            if (a < 0)
                a += 180.0;
            d->angle = a;
        }
    }
}

static void
choose_directions(rctx *c)
{
    long v[ANISO_MAX_DIM];
    size_t d = c->d;
    memset(v, 0, sizeof v);
    c->ndirs = 0;
    if (d == 1) {
        v[0] = 1;
        add_dir(c, v, "x axis", "x");
        return;
    }
    if (d == 2) {
        v[0] = 1, v[1] = 0;
        add_dir(c, v, "0° (x axis)", "x");
        v[0] = 1, v[1] = 1;
        add_dir(c, v, "45° (diagonal)", "diag");
        v[0] = 0, v[1] = 1;
        add_dir(c, v, "90° (y axis)", "y");
        v[0] = 1, v[1] = -1;
        add_dir(c, v, "135° (anti-diagonal)", "antidiag");
        return;
    }
    if (d == 4) {
        static const long dirs[8][4] = { { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 },
                                         { 0, 0, 0, 1 }, { 1, 1, 0, 0 }, { 0, 0, 1, 1 },
                                         { 1, 0, 1, 0 }, { 0, 1, 0, 1 } };
        static const char *const lab[8] = { "x axis", "y axis", "u axis", "v axis",
                                            "XY diagonal (1,1,0,0)", "UV diagonal (0,0,1,1)",
                                            "XU diagonal (1,0,1,0)", "YV diagonal (0,1,0,1)" };
        static const char *const pl[8] = { "x", "y", "u", "v", "xy-diag", "uv-diag",
                                           "xu-diag", "yv-diag" };
        size_t i;
        for (i = 0; i < 8; i++)
            add_dir(c, dirs[i], lab[i], pl[i]);
        return;
    }
    if (d == 3) {
        static const long dirs[5][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 0 },
                                         { 1, 1, 1 } };
        static const char *const lab[5] = { "x axis", "y axis", "z axis",
                                            "XY diagonal (1,1,0)", "main diagonal (1,1,1)" };
        static const char *const pl[5] = { "x", "y", "z", "xy-diag", "xyz-diag" };
        size_t i;
        for (i = 0; i < 5; i++)
            add_dir(c, dirs[i], lab[i], pl[i]);
        return;
    }
    v[0] = 1;
    add_dir(c, v, "x0 axis", "x0");
    v[0] = 0, v[1] = 1;
    add_dir(c, v, "x1 axis", "x1");
    v[0] = 1, v[1] = 1;
    add_dir(c, v, "x0x1 diagonal", "x0x1-diag");
}

static void
vec_text(const long *v, size_t d, char *buf, size_t size)
{
    size_t i, k = 0;
    k += (size_t) snprintf(buf + k, size - k, "(");
    for (i = 0; i < d && k < size; i++)
        k += (size_t) snprintf(buf + k, size - k, "%s%ld", i ? "," : "", v[i]);
    if (k < size)
        snprintf(buf + k, size - k, ")");
}

/* gamma min(1, (rho/rho_k)^b): the fitted monomial drawn over a profile. */
static double
monomial_at(const aniso_profile_fit *f, double rho)
{
    if (f->flat || !isfinite(f->rho_k))
        return f->gamma_k;
    return rho < f->rho_k ? f->gamma_k * pow(rho / f->rho_k, f->b_k) : f->gamma_k;
}

static const char *
profile_figure(rctx *c, const direction *dr, const aniso_profile *p, const aniso_profile_fit *f,
               size_t n)
{
    char title[400], name[80], cap[900], vt[64], kl[128], bl[128], xl[256];
    char b1[32], b2[32], b3[32], b4[32], b5[32], b6[32];
    double *model = malloc((p->nbins ? p->nbins : 1) * sizeof *model);
    aniso_plot *pl;
    aniso_plot_series s;
    size_t i;
    char *nm = gp_name(c);

    if (!model) {
        free(nm);
        return NULL;
    }
    for (i = 0; i < p->nbins; i++)
        model[i] = monomial_at(f, p->rho[i]);
    vec_text(dr->vec, c->d, vt, sizeof vt);
#define G(b, x) (snprintf(b, sizeof b, "%.3g", x), b)
    if (f->flat)
        snprintf(title, sizeof title, "%s: profile along %s, N = %zu: flat, b_k = %s", nm ? nm : "",
                 dr->label, n, G(b1, f->b_k));
    else
        snprintf(title, sizeof title, "%s: profile along %s, N = %zu\nb_k = %s [%s, %s], "
                 "knee ρ_k = %s [%s, %s]", nm ? nm : "", dr->label, n, G(b1, f->b_k),
                 G(b2, f->b_k_ci[0]), G(b3, f->b_k_ci[1]), G(b4, f->rho_k),
                 G(b5, f->rho_k_ci[0]), G(b6, f->rho_k_ci[1]));
    snprintf(name, sizeof name, "profile-%s", dr->plain);
    pl = aniso_plot_alloc(title);
    if (pl) {
        snprintf(xl, sizeof xl, "ρ = |ν| along %s (lattice points j·%s)", dr->label, vt);
        aniso_plot_axes(pl, xl, 1, "expected periodogram P_S(ρ n)", 1);
        aniso_plot_size(pl, 640, 480);
        aniso_plot_key(pl, "top left");
        {
            /* Room above the data for the key: 1.5 decades over the highest value. */
            double lo = INFINITY, hi = 0;
            for (i = 0; i < p->nbins; i++)
                if (isfinite(p->mean[i]) && p->mean[i] > 0) {
                    if (p->mean[i] < lo)
                        lo = p->mean[i];
                    if (p->mean[i] > hi)
                        hi = p->mean[i];
                }
            if (hi > 0 && hi < 1.0)
                hi = 1.0;
            if (hi > 0)
                aniso_plot_yrange(pl, lo / 3, hi * 30);
        }
        aniso_plot_column(pl, "rho", p->rho, p->nbins);
        aniso_plot_column(pl, "power", p->mean, p->nbins);
        aniso_plot_column(pl, "count", p->count, p->nbins);
        aniso_plot_column(pl, "model", model, p->nbins);
        memset(&s, 0, sizeof s);
        s.style = ANISO_PLOT_POINTS;
        s.x = "rho";
        s.y = "power";
        s.title = "measured (bin means)";
        s.size = 0.6;
        aniso_plot_add(pl, &s);
        memset(&s, 0, sizeof s);
        s.style = ANISO_PLOT_LINES;
        s.x = "rho";
        s.y = "model";
        snprintf(bl, sizeof bl, f->flat ? "fit: flat at γ_k = %.3g" :
                 "fit: γ_k min(1, (ρ/ρ_k)^{b_k}), b_k = %.3g", f->flat ? f->gamma_k : f->b_k);
        s.title = bl;
        s.color = "#D55E00";
        aniso_plot_add(pl, &s);
        if (!f->flat && isfinite(f->rho_k) && f->rho_k > 0) {
            memset(&s, 0, sizeof s);
            s.style = ANISO_PLOT_VLINE;
            s.value = f->rho_k;
            snprintf(kl, sizeof kl, "knee ρ_k = %.3g (N_k = %.3g)", f->rho_k, f->N_k);
            s.title = kl;
            s.color = "#009E73";
            aniso_plot_add(pl, &s);
        }
        if (isfinite(f->band_rho_max) && f->band_rho_max > 0) {
            char band[128];
            memset(&s, 0, sizeof s);
            s.style = ANISO_PLOT_VLINE;
            s.value = f->band_rho_max;
            s.dashed = 1;
            snprintf(band, sizeof band, "end of the low band fitted for b_k (%zu bins)", f->band);
            s.title = band;
            s.color = "#7F7F7F";
            aniso_plot_add(pl, &s);
        }
        memset(&s, 0, sizeof s);
        s.style = ANISO_PLOT_HLINE;
        s.value = 1.0;
        s.dashed = 1;
        s.color = "#CC79A7";
        s.title = "random sampling (P = 1)";
        aniso_plot_add(pl, &s);
        aniso_plot_note(pl, "periodogram normalisation (random = 1); mean over realisations; "
                            "N_k = ρ_k / α, α = √3/π");
    }
#undef G
    snprintf(cap, sizeof cap, "The expected periodogram along the lattice direction %s (exact 1-D "
             "spectrum of the projection t = frac(%s·x)), binned in ρ, with the monomial model "
             "of THEORY.md §4 fitted to it: P ≈ γ<sub>k</sub>(ρ/ρ<sub>k</sub>)<sup>b<sub>k</sub>"
             "</sup> below the knee ρ<sub>k</sub>, γ<sub>k</sub> above. b<sub>k</sub> is fitted on "
             "the low band (grey dashed line); %s.", vt, vt,
             f->flat ? "this direction is flat (|b_k| below the threshold): no knee"
                     : "the green line is the knee");
    free(model);
    free(nm);
    return figure(c, pl, name, title, cap);
}

static json_t *
fit_json(const aniso_profile_fit *f, size_t n)
{
    json_t *o = json_object();
    json_object_set_new(o, "n", json_integer((json_int_t) n));
    json_object_set_new(o, "b_k", jnum(f->b_k));
    json_object_set_new(o, "b_k_ci", jpair(f->b_k_ci));
    json_object_set_new(o, "gamma_k", jnum(f->gamma_k));
    json_object_set_new(o, "gamma_k_ci", jpair(f->gamma_k_ci));
    json_object_set_new(o, "rho_k", jnum(f->rho_k));
    json_object_set_new(o, "rho_k_ci", jpair(f->rho_k_ci));
    json_object_set_new(o, "N_k", jnum(f->N_k));
    json_object_set_new(o, "N_k_ci", jpair(f->N_k_ci));
    json_object_set_new(o, "band_rho_max", jnum(f->band_rho_max));
    json_object_set_new(o, "flat", json_boolean(f->flat));
    json_object_set_new(o, "converged", json_boolean(f->converged));
    json_object_set_new(o, "intervals", json_string(aniso_fit_ci_name(f->intervals)));
    return o;
}

static void
section_profiles(rctx *c)
{
    aniso_profile_options po = aniso_profile_options_default();
    aniso_fit_options fo = aniso_fit_options_default();
    json_t *arr = json_array(), *pn = json_array();
    const char *figs[MAX_DIRS];
    size_t k, i;
    int st;

    memset(figs, 0, sizeof figs);
    fo.bootstrap = c->o.bootstrap;
    fo.seed = c->o.seed;
    fo.deterministic = c->deterministic;
    fo.level = CONFIDENCE;
    json_object_set_new(c->doc, "directions", arr);
    for (k = 0; k < c->npn; k++)
        json_array_append_new(pn, json_integer((json_int_t) c->pn[k]));
    json_object_set_new(json_object_get(c->doc, "settings"), "profile_n", pn);

    for (k = 0; k < c->npn; k++) {
        aniso_pointset *ps = NULL;
        char what[64];
        snprintf(what, sizeof what, "profiles, N = %zu", c->pn[k]);
        progress(c, what, 0.13 + 0.25 * (double) k / (double) c->npn);
        /* The figures' N gets the full realisations; the others, used for c_k
         * only, half of them. */
        if ((st = get_set(c, c->pn[k], k == c->ispec ? c->o.spectrum_realizations
                          : (c->o.spectrum_realizations / 2 > 4 ? c->o.spectrum_realizations / 2 : 4),
                          &ps))) {
            problem_lib(c, "profiles", what, st);
            continue;
        }
        for (i = 0; i < c->ndirs; i++) {
            direction *dr = &c->dirs[i];
            aniso_profile *p = NULL;
            if ((st = aniso_profile_line(ps, dr->vec, &po, &p))) {
                char w2[160];
                snprintf(w2, sizeof w2, "profile along %s at N = %zu", dr->label, c->pn[k]);
                problem_lib(c, "profiles", w2, st);
                continue;
            }
            if ((st = aniso_fit_profile(p, &fo, &dr->fit[k]))) {
                char w2[160];
                snprintf(w2, sizeof w2, "fit along %s at N = %zu", dr->label, c->pn[k]);
                problem_lib(c, "profiles", w2, st);
                aniso_profile_free(p);
                continue;
            }
            dr->have[k] = 1;
            if (k == c->ispec)
                figs[i] = profile_figure(c, dr, p, &dr->fit[k], c->pn[k]);
            aniso_profile_free(p);
        }
        aniso_pointset_free(ps);
    }

    /* c_k across the sweep, and the JSON rows. */
    for (i = 0; i < c->ndirs; i++) {
        direction *dr = &c->dirs[i];
        json_t *o, *sw = json_array(), *vec = json_array();
        double nv[MAX_N];
        aniso_profile_fit col[MAX_N];
        size_t m = 0, j;
        for (k = 0; k < c->npn; k++)
            if (dr->have[k]) {
                nv[m] = (double) c->pn[k];
                col[m++] = dr->fit[k];
            }
        dr->growth.c_k = dr->growth.c_k_ci[0] = dr->growth.c_k_ci[1] = NAN;
        if (m >= 2) {
            if (aniso_fit_growth(nv, col, m, CONFIDENCE, &dr->growth) == ANISO_SUCCESS)
                dr->have_growth = 1;
            else {
                /* A flat direction has no knee, so no growth: c_k stays undefined. */
                aniso_error_clear();
                dr->growth.c_k = dr->growth.c_k_ci[0] = dr->growth.c_k_ci[1] = NAN;
            }
        }
        if (dr->have[c->ispec])
            o = fit_json(&dr->fit[c->ispec], c->pn[c->ispec]);
        else
            o = json_object(), json_object_set_new(o, "n", json_integer((json_int_t)
                                                                          c->pn[c->ispec]));
        json_object_set_new(o, "label", json_string(dr->label));
        for (j = 0; j < c->d; j++)
            json_array_append_new(vec, json_integer(dr->vec[j]));
        json_object_set_new(o, "vector", vec);
        json_object_set_new(o, "angle", jnum(dr->angle));
        json_object_set_new(o, "fitted", json_boolean(dr->have[c->ispec]));
        json_object_set_new(o, "figure", jstr(figs[i]));
        json_object_set_new(o, "c_k", jnum(dr->growth.c_k));
        json_object_set_new(o, "c_k_ci", jpair(dr->growth.c_k_ci));
        json_object_set_new(o, "c_k_intervals",
                            dr->have_growth ? json_string(aniso_fit_ci_name(dr->growth.intervals))
                                            : json_null());
        json_object_set_new(o, "c_k_points", json_integer((json_int_t)
                                                          (dr->have_growth ? dr->growth.npoints
                                                                           : 0)));
        for (k = 0; k < c->npn; k++)
            if (dr->have[k])
                json_array_append_new(sw, fit_json(&dr->fit[k], c->pn[k]));
        json_object_set_new(o, "sweep", sw);
        json_array_append_new(arr, o);
    }

    /* The growth of rho_k with N: one figure, all directions. */
    if (c->npn >= 2) {
        aniso_plot *pl;
        aniso_plot_series s;
        double nv[MAX_N], y[MAX_N], lo[MAX_N], hi[MAX_N];
        char title[300], cn[4][32], leg[MAX_DIRS][160], cap[600];
        char *nm = gp_name(c);
        const char *fig;
        int any = 0;
        snprintf(title, sizeof title, "%s: growth of the knee ρ_k with N, per direction",
                 nm ? nm : "");
        pl = aniso_plot_alloc(title);
        if (pl) {
            for (k = 0; k < c->npn; k++)
                nv[k] = (double) c->pn[k];
            aniso_plot_axes(pl, "number of samples N", 1, "knee ρ_k (fitted)", 1);
            aniso_plot_size(pl, 640, 520);
            aniso_plot_key(pl, "top left");
            aniso_plot_column(pl, "n", nv, c->npn);
            for (i = 0; i < c->ndirs; i++) {
                direction *dr = &c->dirs[i];
                const char *col = NULL;
                static const char *const pal[8] = { "#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                    "#E69F00", "#56B4E9", "#000000", "#7F7F7F" };
                int have = 0;
                for (k = 0; k < c->npn; k++) {
                    int ok = dr->have[k] && isfinite(dr->fit[k].rho_k);
                    y[k] = ok ? dr->fit[k].rho_k : NAN;
                    lo[k] = ok ? dr->fit[k].rho_k_ci[0] : NAN;
                    hi[k] = ok ? dr->fit[k].rho_k_ci[1] : NAN;
                    if (ok && !isfinite(lo[k]))
                        lo[k] = hi[k] = y[k];
                    have |= ok;
                }
                if (!have)
                    continue;
                any = 1;
                col = pal[i % 8];
                snprintf(cn[0], sizeof cn[0], "rho_%zu", i);
                snprintf(cn[1], sizeof cn[1], "lo_%zu", i);
                snprintf(cn[2], sizeof cn[2], "hi_%zu", i);
                snprintf(cn[3], sizeof cn[3], "fit_%zu", i);
                aniso_plot_column(pl, cn[0], y, c->npn);
                aniso_plot_column(pl, cn[1], lo, c->npn);
                aniso_plot_column(pl, cn[2], hi, c->npn);
                memset(&s, 0, sizeof s);
                s.style = ANISO_PLOT_ERRORBARS;
                s.x = "n";
                s.y = cn[0];
                s.ylow = cn[1];
                s.yhigh = cn[2];
                s.color = col;
                if (dr->have_growth)
                    snprintf(leg[i], sizeof leg[i], "%s: c_k = %.3g [%.3g, %.3g]", dr->label,
                             dr->growth.c_k, dr->growth.c_k_ci[0], dr->growth.c_k_ci[1]);
                else
                    snprintf(leg[i], sizeof leg[i], "%s: c_k undefined", dr->label);
                s.title = leg[i];
                aniso_plot_add(pl, &s);
                if (dr->have_growth && isfinite(dr->growth.fit.intercept)
                    && isfinite(dr->growth.fit.slope)) {
                    memset(&s, 0, sizeof s);
                    s.style = ANISO_PLOT_POWER;
                    s.x = "n";
                    s.y = cn[3];
                    s.coef = exp(dr->growth.fit.intercept);
                    s.power = dr->growth.fit.slope;
                    s.color = col;
                    s.size = 0.6;
                    aniso_plot_add(pl, &s);
                }
            }
            aniso_plot_note(pl, "lines: fitted ρ_k ∝ N^{c_k}; bars: 95% intervals of ρ_k");
        }
        snprintf(cap, sizeof cap, "The fitted knee ρ<sub>k</sub> of each direction against N "
                 "(log-log), with its interval, and the fitted law ρ<sub>k</sub> ∝ "
                 "N<sup>c<sub>k</sub></sup>. An isotropic stratified sampler has c<sub>k</sub> "
                 "= 1/d in every direction; c<sub>k</sub> = 1 means N strata along that "
                 "direction.");
        free(nm);
        if (any)
            fig = figure(c, pl, "growth", title, cap);
        else {
            aniso_plot_free(pl);
            fig = NULL;
        }
        json_object_set_new(c->doc, "growth_figure", jstr(fig));
    } else {
        json_object_set_new(c->doc, "growth_figure", json_null());
    }
}

/* ---- angular scan ---------------------------------------------------------------------------- */

static void
section_scan(rctx *c)
{
    aniso_profile_options po = aniso_profile_options_default();
    aniso_fit_options fo = aniso_fit_options_default();
    size_t na = c->o.scan_angles, i, n;
    double *ang = NULL, *b = NULL, *blo = NULL, *bhi = NULL, *nk = NULL, *nlo = NULL, *nhi = NULL;
    double *bout = NULL, *nout = NULL;
    aniso_profile **pr = NULL;
    aniso_profile_fit *fits = NULL;
    int *flags = NULL, *ok = NULL, st;
    aniso_pointset *ps = NULL;
    json_t *sec, *arr;
    char *nm = NULL;
    double cone_half = NAN;

    if (c->d < 2 || na < 4 || !c->npn) {
        json_object_set_new(c->doc, "scan", json_null());
        return;
    }
    n = c->pn[c->ispec];
    progress(c, "angular scan", 0.38);
    sec = json_object();
    arr = json_array();
    json_object_set_new(sec, "n", json_integer((json_int_t) n));
    json_object_set_new(sec, "plane", json_pack("[II]", (json_int_t) 0, (json_int_t) 1));
    json_object_set_new(sec, "directions", arr);
    json_object_set_new(c->doc, "scan", sec);
    ang = calloc(na, sizeof *ang);
    pr = calloc(na, sizeof *pr);
    fits = calloc(na, sizeof *fits);
    flags = calloc(na, sizeof *flags);
    ok = calloc(na, sizeof *ok);
    b = calloc(na, sizeof *b), blo = calloc(na, sizeof *b), bhi = calloc(na, sizeof *b);
    nk = calloc(na, sizeof *b), nlo = calloc(na, sizeof *b), nhi = calloc(na, sizeof *b);
    bout = calloc(na, sizeof *b), nout = calloc(na, sizeof *b);
    if (!ang || !pr || !fits || !flags || !ok || !b || !blo || !bhi || !nk || !nlo || !nhi
        || !bout || !nout) {
        problem(c, "angular scan", "out of memory");
        goto out;
    }
    aniso_profile_scan_angles(na, ang);
    if ((st = get_set(c, n, c->o.spectrum_realizations, &ps))) {
        problem_lib(c, "angular scan", "points", st);
        goto out;
    }
    if ((st = aniso_profile_directions(ps, ang, na, &po, pr))) {
        problem_lib(c, "angular scan", "profiles", st);
        goto out;
    }
    fo.bootstrap = c->o.bootstrap;
    fo.seed = c->o.seed;
    fo.deterministic = c->deterministic;
    fo.level = CONFIDENCE;
    for (i = 0; i < na; i++) {
        if (aniso_fit_profile(pr[i], &fo, &fits[i]) == ANISO_SUCCESS)
            ok[i] = 1;
        else {
            char w[64];
            snprintf(w, sizeof w, "fit at %.4g°", ang[i]);
            problem_lib(c, "angular scan", w, ANISO_ENOCONV);
        }
    }
    {
        /* Outliers relative to the fitted directions only. */
        aniso_profile_fit *good = calloc(na, sizeof *good);
        int *gf = calloc(na, sizeof *gf);
        size_t m = 0, j = 0;
        if (good && gf) {
            for (i = 0; i < na; i++)
                if (ok[i])
                    good[m++] = fits[i];
            if (m && aniso_fit_outliers(good, m, gf) != ANISO_SUCCESS)
                aniso_error_clear();
            for (i = 0; i < na; i++)
                if (ok[i])
                    flags[i] = gf[j++];
        }
        free(good);
        free(gf);
    }
    for (i = 0; i < na; i++) {
        json_t *o = ok[i] ? fit_json(&fits[i], n) : json_object(), *so = json_array();
        json_object_set_new(o, "angle", jnum(ang[i]));
        json_object_set_new(o, "lattice", json_boolean(pr[i] && pr[i]->lattice));
        json_object_set_new(o, "fitted", json_boolean(ok[i]));
        if (flags[i] & ANISO_FIT_STANDS_B)
            json_array_append_new(so, json_string("b_k"));
        if (flags[i] & ANISO_FIT_STANDS_N)
            json_array_append_new(so, json_string("N_k"));
        json_object_set_new(o, "stands_out", so);
        json_array_append_new(arr, o);
        b[i] = ok[i] ? fits[i].b_k : NAN;
        blo[i] = ok[i] ? fits[i].b_k_ci[0] : NAN;
        bhi[i] = ok[i] ? fits[i].b_k_ci[1] : NAN;
        nk[i] = ok[i] ? fits[i].N_k : NAN;
        nlo[i] = ok[i] ? fits[i].N_k_ci[0] : NAN;
        nhi[i] = ok[i] ? fits[i].N_k_ci[1] : NAN;
        if (!isfinite(blo[i]) || !isfinite(bhi[i]))
            blo[i] = bhi[i] = b[i];
        if (!isfinite(nlo[i]) || !isfinite(nhi[i]))
            nlo[i] = nhi[i] = nk[i];
        bout[i] = (flags[i] & ANISO_FIT_STANDS_B) ? b[i] : NAN;
        nout[i] = (flags[i] & ANISO_FIT_STANDS_N) ? nk[i] : NAN;
    }
    {
        double ha = NAN;
        for (i = 0; i < na; i++)
            if (pr[i] && !pr[i]->lattice) {
                ha = pr[i]->half_angle;
                break;
            }
        json_object_set_new(sec, "cone_half_angle", jnum(ha));
        cone_half = ha;
    }
    nm = gp_name(c);
    {
        int w;
        for (w = 0; w < 2; w++) {
            char title[300], cap[700];
            aniso_plot *pl;
            aniso_plot_series s;
            const char *fig;
            snprintf(title, sizeof title, "%s: %s against direction\nXY plane, N = %zu",
                     nm ? nm : "", w ? "N_k (strata along the direction)" : "exponent b_k", n);
            pl = aniso_plot_alloc(title);
            if (pl) {
                aniso_plot_axes(pl, "direction angle in the XY plane (degrees)", 0,
                                w ? "N_k = ρ_k / α (log)" : "b_k (low-frequency exponent)", w);
                aniso_plot_xrange(pl, -2, 182);
                aniso_plot_size(pl, 640, 400);
                aniso_plot_column(pl, "angle", ang, na);
                aniso_plot_column(pl, "b_k", b, na);
                aniso_plot_column(pl, "b_lo", blo, na);
                aniso_plot_column(pl, "b_hi", bhi, na);
                aniso_plot_column(pl, "N_k", nk, na);
                aniso_plot_column(pl, "N_lo", nlo, na);
                aniso_plot_column(pl, "N_hi", nhi, na);
                aniso_plot_column(pl, "b_out", bout, na);
                aniso_plot_column(pl, "N_out", nout, na);
                memset(&s, 0, sizeof s);
                s.style = ANISO_PLOT_ERRORBARS;
                s.x = "angle";
                s.y = w ? "N_k" : "b_k";
                s.ylow = w ? "N_lo" : "b_lo";
                s.yhigh = w ? "N_hi" : "b_hi";
                s.title = w ? "N_k with 95% interval" : "b_k with 95% interval";
                aniso_plot_add(pl, &s);
                memset(&s, 0, sizeof s);
                s.style = ANISO_PLOT_POINTS;
                s.x = "angle";
                s.y = w ? "N_out" : "b_out";
                s.title = "stands out from the median direction";
                s.color = "#D55E00";
                s.size = 1.8;
                aniso_plot_add(pl, &s);
                aniso_plot_note(pl, "lattice directions (0°, 45°, 90°, ...) from exact 1-D "
                                    "spectra; others from cone means of the 2-D periodogram");
            }
            snprintf(cap, sizeof cap, "The monomial fit repeated over %zu directions in the XY "
                     "plane (lattice directions exactly, the others as the mean over a cone of "
                     "half-angle %.3g°). Red marks directions whose %s stands out from the "
                     "median over all directions: the hairline anisotropy of multi-jitter and "
                     "N-rooks shows here without knowing where to look.", na,
                     cone_half, w ? "N<sub>k</sub>" : "b<sub>k</sub>");
            fig = figure(c, pl, w ? "scan-N" : "scan-b", title, cap);
            json_object_set_new(sec, w ? "figure_n" : "figure_b", jstr(fig));
        }
    }
out:
    if (pr)
        for (i = 0; i < na; i++)
            aniso_profile_free(pr[i]);
    if (fits)
        for (i = 0; i < na; i++)
            if (ok && ok[i])
                aniso_profile_fit_clear(&fits[i]);
    aniso_pointset_free(ps);
    free(nm);
    free(ang);
    free(pr);
    free(fits);
    free(flags);
    free(ok);
    free(b);
    free(blo);
    free(bhi);
    free(nk);
    free(nlo);
    free(nhi);
    free(bout);
    free(nout);
}

/* ---- variance sweeps ------------------------------------------------------------------------ */

static void section_variance(rctx *c);
static void pretty_rate(char *buf, size_t size, const char *text, double slope, double q);

/* A reference rate drawn over a variance plot. */
typedef struct {
    double slope, q;
    char text[64];     /* "N^-3/2" */
    char who[48];      /* "spectrum", "published" */
} theory_line;

static const char *
variance_figure(rctx *c, const char *id, const char *label, const char *cls_text,
                const aniso_variance_result *r, const theory_line *th, size_t nth)
{
    static const char *const thcol[3] = { "#D55E00", "#CC79A7", "#E69F00" };
    size_t i, k, m = r->count;
    double *n = malloc((m ? m : 1) * sizeof *n), *t = malloc((m ? m : 1) * sizeof *t);
    double *var = malloc((m ? m : 1) * sizeof *var), *lo = malloc((m ? m : 1) * sizeof *lo);
    double *hi = malloc((m ? m : 1) * sizeof *hi), *pr = malloc((m ? m : 1) * sizeof *pr);
    char title[400], cap[2400], lfit[200], lth[3][200], lme[200], name[128], extra[300];
    char cextra[300], thtext[400], e1[1200], e2[200], e3[1200], e4[1200];
    aniso_plot *pl = NULL;
    aniso_plot_series s;
    int anypred = 0;
    char *nm = gp_name(c), *lab = aniso_plot_escape(label);
    const char *fig = NULL;

    if (!n || !t || !var || !lo || !hi || !pr || !lab) {
        problem(c, "variance", "out of memory");
        goto out;
    }
    for (i = 0; i < m; i++) {
        const aniso_variance_point *p = &r->points[i];
        n[i] = (double) p->n;
        var[i] = p->variance;
        lo[i] = isfinite(p->lower) ? p->lower : p->variance;
        hi[i] = isfinite(p->upper) ? p->upper : p->variance;
        pr[i] = p->predicted;
        anypred |= isfinite(p->predicted);
    }
    if (r->sheared) {
        snprintf(extra, sizeof extra, ", samples sheared by s = %.3g", r->shear);
        snprintf(cextra, sizeof cextra, ", samples sheared by s = %.3g (x' = x + s u, "
                 "y' = y + s v)", r->shear);
    } else {
        extra[0] = cextra[0] = '\0';
    }
    snprintf(title, sizeof title, "%s: variance of the estimate of ∫f\nf = %s%s", nm ? nm : "",
             lab, extra);
    snprintf(name, sizeof name, "variance-%s", id);
    pl = aniso_plot_alloc(title);
    if (!pl)
        goto out;
    aniso_plot_axes(pl, "number of samples N", 1, "variance of the estimate", 1);
    aniso_plot_size(pl, 640, 480);
    aniso_plot_key(pl, "bottom left");
    aniso_plot_column(pl, "n", n, m);
    aniso_plot_column(pl, "variance", var, m);
    aniso_plot_column(pl, "lower", lo, m);
    aniso_plot_column(pl, "upper", hi, m);
    aniso_plot_column(pl, "predicted", pr, m);
    memset(&s, 0, sizeof s);
    s.style = ANISO_PLOT_ERRORBARS;
    s.x = "n";
    s.y = "variance";
    s.ylow = "lower";
    s.yhigh = "upper";
    snprintf(lme, sizeof lme, "measured, %zu shifted realisations (%.0f%% interval)",
             r->realizations, 100 * r->confidence);
    s.title = lme;
    aniso_plot_add(pl, &s);
    if (anypred) {
        memset(&s, 0, sizeof s);
        s.style = ANISO_PLOT_LINESPOINTS;
        s.x = "n";
        s.y = "predicted";
        s.title = "predicted from the point sets' spectra (exact identity)";
        s.color = "#009E73";
        s.size = 0.7;
        s.dashed = 1;
        aniso_plot_add(pl, &s);
    }
    if (isfinite(r->fit.slope) && isfinite(r->fit.intercept)) {
        memset(&s, 0, sizeof s);
        s.style = ANISO_PLOT_POWER;
        s.x = "n";
        s.y = "fit";
        s.coef = exp(r->fit.intercept);
        s.power = r->fit.slope;
        if (isfinite(r->fit.slope_lo))
            snprintf(lfit, sizeof lfit, "fitted slope %.3f [%.3f, %.3f]", r->fit.slope,
                     r->fit.slope_lo, r->fit.slope_hi);
        else
            snprintf(lfit, sizeof lfit, "fitted slope %.3f", r->fit.slope);
        s.title = lfit;
        s.color = "#0072B2";
        s.size = 0.7;
        aniso_plot_add(pl, &s);
    }
    thtext[0] = '\0';
    for (k = 0; k < nth && k < 3 && isfinite(r->fit.slope) && m; k++) {
        /* The predicted rate through the fitted line's value at the middle N: only its
         * slope is predicted. */
        double lm = 0.5 * (log(n[0]) + log(n[m - 1]));
        double yfit = r->fit.intercept + r->fit.slope * lm;
        double q = isfinite(th[k].q) ? th[k].q : 0.0;
        double c0 = yfit - th[k].slope * lm - q * log(lm);
        char col[16];
        size_t used = strlen(thtext);
        if (!isfinite(th[k].slope))
            continue;
        for (i = 0; i < m; i++)
            t[i] = exp(c0 + th[k].slope * log(n[i]) + q * log(log(n[i])));
        snprintf(col, sizeof col, "theory_%zu", k);
        aniso_plot_column(pl, col, t, m);
        memset(&s, 0, sizeof s);
        s.style = ANISO_PLOT_LINES;
        s.x = "n";
        s.y = col;
        {
            char gr[128];
            gp_rate(gr, sizeof gr, th[k].text);
            snprintf(lth[k], sizeof lth[k], "%s rate %s (slope %.3g)", th[k].who, gr,
                     th[k].slope);
        }
        s.title = lth[k];
        s.color = thcol[k];
        s.dashed = 1;
        aniso_plot_add(pl, &s);
        snprintf(thtext + used, sizeof thtext - used, "%s%s rate %s", used ? "; " : "",
                 th[k].who, th[k].text);
    }
    {
        int anypos = 0;
        for (i = 0; i < m; i++)
            anypos |= var[i] > 0 && isfinite(var[i]);
        aniso_plot_note(pl, anypos ? "a random shift per realisation; rate lines go through "
                                     "the fit at the middle N: only slopes are predicted"
                                   : "the measured variance is zero at every N: exact "
                                     "integration, nothing to draw on a log axis");
    }
    snprintf(cap, sizeof cap, "Variance of the estimate (1/N) Σ f(x<sub>k</sub> + s) of ∫f for "
             "%s (%s%s) against N, over %zu realisations each with its own uniform random "
             "shift s, with %.0f%% chi-square intervals. %s Blue: the weighted least-squares "
             "fit of log variance on log N%s%s.", esc(e1, sizeof e1, r->integrand_description),
             esc(e2, sizeof e2, cls_text), cextra, r->realizations, 100 * r->confidence,
             anypred ? "Green: the variance predicted from the same point sets by the exact "
                       "identity Var = N<sup>−2</sup> Σ<sub>j,k</sub> A(x<sub>j</sub> − "
                       "x<sub>k</sub>) − I² (THEORY.md §2); it must agree with the "
                       "measurement within the interval."
                     : esc(e3, sizeof e3, r->prediction_note),
             thtext[0] ? "; dashed: the predicted rates, " : "", esc(e4, sizeof e4, thtext));
    fig = figure(c, pl, name, title, cap);
    pl = NULL;
out:
    aniso_plot_free(pl);
    free(nm);
    free(lab);
    free(n);
    free(t);
    free(var);
    free(lo);
    free(hi);
    free(pr);
    return fig;
}

static json_t *
variance_json(const sweep_spec *sw, const aniso_integrand *f, const aniso_variance_result *r)
{
    json_t *o = json_object(), *pts = json_array();
    size_t i;
    char ref[64];
    json_object_set_new(o, "id", json_string(sw->id));
    json_object_set_new(o, "integrand", json_string(f ? aniso_integrand_name(f)
                                                     : r ? r->integrand : sw->spec));
    json_object_set_new(o, "label", json_string(f ? aniso_integrand_name(f)
                                                 : r ? r->integrand : sw->spec));
    json_object_set_new(o, "description", jstr(f ? aniso_integrand_description(f)
                                                : r ? r->integrand_description : NULL));
    json_object_set_new(o, "class", json_string(aniso_integrand_class_name(sw->cls)));
    json_object_set_new(o, "sheared", json_boolean(sw->sheared != 0));
    json_object_set_new(o, "shear", jnum(sw->shear));
    json_object_set_new(o, "shear_note", sw->sheared && sw->shear_note[0]
                                             ? json_string(sw->shear_note) : json_null());
    if (!r)
        return json_object_set_new(o, "points", pts), o;
    snprintf(ref, sizeof ref, "%.17g", r->reference);
    json_object_set_new(o, "reference", jnum(r->reference));
    json_object_set_new(o, "reference_text", json_string(f ? aniso_integrand_integral_text(f)
                                                          : ref));
    json_object_set_new(o, "reference_method", jstr(f ? aniso_integrand_integral_method(f)
                                                     : "the integrand's reference integral"));
    json_object_set_new(o, "realizations", json_integer((json_int_t) r->realizations));
    json_object_set_new(o, "confidence", jnum(r->confidence));
    json_object_set_new(o, "deterministic", json_boolean(r->deterministic));
    json_object_set_new(o, "prediction_note", json_string(r->prediction_note));
    json_object_set_new(o, "slope", jnum(r->fit.slope));
    json_object_set_new(o, "slope_ci", jpair2(r->fit.slope_lo, r->fit.slope_hi));
    json_object_set_new(o, "intercept", jnum(r->fit.intercept));
    json_object_set_new(o, "fit_n_range", jpair2(r->fit.n_min, r->fit.n_max));
    json_object_set_new(o, "chi2_red", jnum(r->fit.chi2_red));
    json_object_set_new(o, "predicted_slope", r->predicted_fit.points_used
                                                  ? jnum(r->predicted_fit.slope) : json_null());
    json_object_set_new(o, "predicted_slope_ci",
                        r->predicted_fit.points_used
                            ? jpair2(r->predicted_fit.slope_lo, r->predicted_fit.slope_hi)
                            : jpair2(NAN, NAN));
    json_object_set_new(o, "seconds", jnum(r->seconds));
    for (i = 0; i < r->count; i++) {
        const aniso_variance_point *p = &r->points[i];
        json_t *e = json_object();
        json_object_set_new(e, "n", json_integer((json_int_t) p->n));
        json_object_set_new(e, "realizations", json_integer((json_int_t) p->realizations));
        json_object_set_new(e, "mean", jnum(p->mean));
        json_object_set_new(e, "bias", jnum(p->bias));
        json_object_set_new(e, "variance", jnum(p->variance));
        json_object_set_new(e, "lower", jnum(p->lower));
        json_object_set_new(e, "upper", jnum(p->upper));
        json_object_set_new(e, "predicted", jnum(p->predicted));
        json_object_set_new(e, "predicted_se", jnum(p->predicted_se));
        json_array_append_new(pts, e);
    }
    json_object_set_new(o, "points", pts);
    return o;
}

static void
verdict_json_add(json_t *arr, const aniso_report_verdict *v)
{
    json_t *o = json_object();
    json_object_set_new(o, "claim", json_string(v->claim));
    json_object_set_new(o, "integrand", json_string(v->integrand));
    json_object_set_new(o, "class", json_string(v->integrand_class));
    json_object_set_new(o, "sheared", json_boolean(v->sheared != 0));
    json_object_set_new(o, "shear", jnum(v->shear));
    json_object_set_new(o, "expected_slope", jnum(v->expected_slope));
    json_object_set_new(o, "log_power", jnum(v->log_power));
    json_object_set_new(o, "expected_text", json_string(v->expected_text));
    json_object_set_new(o, "basis", json_string(v->basis));
    json_object_set_new(o, "measured_slope", jnum(v->measured_slope));
    json_object_set_new(o, "measured_ci", jpair(v->measured_ci));
    json_object_set_new(o, "n_range", jpair2(v->n_min, v->n_max));
    json_object_set_new(o, "tolerance", jnum(v->tolerance));
    json_object_set_new(o, "threshold", jnum(v->threshold));
    json_object_set_new(o, "verdict", json_string(aniso_verdict_name(v->verdict)));
    json_object_set_new(o, "reason", json_string(v->reason));
    json_object_set_new(o, "source", json_string(v->source));
    json_array_append_new(arr, o);
}

/* ---- `aniso prove` status ------------------------------------------------------------------- */

static int
claim_file(const char *name)
{
    size_t n = strlen(name);
    return n > 6 && strcmp(name + n - 6, ".claim") == 0;
}

static int
cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *) a, *(const char *const *) b);
}

/* Run every claim file of dir (sorted) and summarise. */
static json_t *
prove_status(const char *dir)
{
    json_t *o = json_object(), *rows = json_array();
    DIR *d;
    struct dirent *e;
    char **files = NULL;
    size_t nf = 0, cap = 0, i, steps = 0, failed = 0, errors = 0;
    aniso_prove_table *t = NULL;
    double t0 = wall_time();

    json_object_set_new(o, "dir", jstr(dir));
    json_object_set_new(o, "results", rows);
    if (!dir || !(d = opendir(dir))) {
        json_object_set_new(o, "status", json_string("unavailable"));
        json_object_set_new(o, "message", json_string(dir ? "the proofs folder cannot be read"
                                                          : "no proofs folder"));
        return o;
    }
    while ((e = readdir(d))) {
        if (!claim_file(e->d_name))
            continue;
        if (nf == cap) {
            char **nfp = realloc(files, (cap = cap ? 2 * cap : 16) * sizeof *nfp);
            if (!nfp)
                break;
            files = nfp;
        }
        files[nf] = path_join(dir, e->d_name);
        if (files[nf])
            nf++;
    }
    closedir(d);
    if (nf)
        qsort(files, nf, sizeof *files, cmp_str);
    t = aniso_prove_table_alloc();
    if (!t) {
        json_object_set_new(o, "status", json_string("error"));
        json_object_set_new(o, "message", json_string("out of memory"));
        goto out;
    }
    for (i = 0; i < nf; i++) {
        size_t before = aniso_prove_table_size(t);
        int st = aniso_prove_file(t, files[i]);
        if (st) {
            json_t *r = json_object();
            const char *slash = strrchr(files[i], '/');
            json_object_set_new(r, "file", json_string(slash ? slash + 1 : files[i]));
            json_object_set_new(r, "step", json_null());
            json_object_set_new(r, "method", json_null());
            json_object_set_new(r, "measured", json_null());
            json_object_set_new(r, "expected", json_null());
            json_object_set_new(r, "margin", json_null());
            json_object_set_new(r, "pass", json_false());
            json_object_set_new(r, "note", json_string(aniso_error_message()));
            json_array_append_new(rows, r);
            aniso_error_clear();
            errors++;
            continue;
        }
        for (; before < aniso_prove_table_size(t); before++) {
            const aniso_prove_row *pr = aniso_prove_table_row(t, before);
            json_t *r = json_object();
            const char *slash = pr->file ? strrchr(pr->file, '/') : NULL;
            json_object_set_new(r, "file", jstr(slash ? slash + 1 : pr->file));
            json_object_set_new(r, "step", jstr(pr->step));
            json_object_set_new(r, "method", jstr(pr->method));
            json_object_set_new(r, "measured", jstr(pr->measured));
            json_object_set_new(r, "expected", jstr(pr->expected));
            json_object_set_new(r, "margin", jstr(pr->margin));
            json_object_set_new(r, "pass", json_boolean(pr->pass));
            json_object_set_new(r, "note", jstr(pr->note));
            json_array_append_new(rows, r);
            steps++;
            failed += !pr->pass;
        }
    }
    json_object_set_new(o, "files", json_integer((json_int_t) nf));
    json_object_set_new(o, "steps", json_integer((json_int_t) steps));
    json_object_set_new(o, "failed", json_integer((json_int_t) failed));
    json_object_set_new(o, "errors", json_integer((json_int_t) errors));
    json_object_set_new(o, "seconds", jnum(wall_time() - t0));
    if (!nf) {
        json_object_set_new(o, "status", json_string("unavailable"));
        json_object_set_new(o, "message", json_string("no .claim files in the proofs folder"));
    } else {
        char m[200];
        json_object_set_new(o, "status", json_string(failed || errors ? "fail" : "pass"));
        snprintf(m, sizeof m, "%zu step%s in %zu file%s: %zu failed, %zu file%s malformed",
                 steps, steps == 1 ? "" : "s", nf, nf == 1 ? "" : "s", failed, errors,
                 errors == 1 ? "" : "s");
        json_object_set_new(o, "message", json_string(m));
    }
out:
    aniso_prove_table_free(t);
    for (i = 0; i < nf; i++)
        free(files[i]);
    free(files);
    return o;
}

static const char *
default_proofs_dir(void)
{
    const char *e = getenv("ANISO_PROOFS_DIR");
    if (e && *e)
        return e;
#ifdef ANISO_PKGDATADIR
    return ANISO_PKGDATADIR "/proofs";
#else
    return NULL;
#endif
}

/* ---- the page ------------------------------------------------------------------------------ */

static const char *const page_css =
    "body{font-family:system-ui,-apple-system,'Segoe UI',Helvetica,Arial,sans-serif;"
    "margin:0;color:#1b1b1b;background:#fafafa;line-height:1.45}"
    "main{max-width:1320px;margin:0 auto;padding:0 24px 48px}"
    "header{background:#15324f;color:#fff;padding:18px 24px}"
    "header h1{margin:0;font-size:1.7em}header p{margin:4px 0 0;color:#d6e2ee}"
    "header a{color:#fff}"
    "nav{background:#e8eef4;padding:6px 24px;font-size:.95em;position:sticky;top:0;z-index:2}"
    "nav a{margin-right:14px;color:#15324f;text-decoration:none}nav a:hover{text-decoration:underline}"
    "h2{border-bottom:2px solid #15324f;padding-bottom:4px;margin-top:36px}"
    "h3{margin:22px 0 8px}"
    "p.lead{max-width:980px}"
    ".grid{display:flex;flex-wrap:wrap;gap:16px;align-items:flex-start}"
    "figure{margin:0;background:#fff;border:1px solid #d5d9de;border-radius:6px;padding:8px;"
    "box-sizing:border-box}"
    "figure img{display:block;max-width:100%;height:auto}"
    "figure.w1{width:100%}figure.w2{width:calc(50% - 8px)}figure.w3{width:calc(33.33% - 11px)}"
    "figure.w4{width:calc(25% - 12px)}"
    "figcaption{font-size:.86em;color:#333;margin-top:6px}"
    "figcaption .files{display:block;color:#666;margin-top:4px}"
    ".missing{background:#fff3f0;border:1px dashed #c0392b;color:#7b241c;padding:18px;"
    "font-size:.9em;border-radius:4px}"
    "table{border-collapse:collapse;background:#fff;font-size:.9em;margin:8px 0}"
    "th,td{border:1px solid #d5d9de;padding:4px 8px;text-align:left;vertical-align:top}"
    "th{background:#eef2f6}td.num{text-align:right;font-variant-numeric:tabular-nums;"
    "white-space:nowrap}"
    ".ci{color:#555;font-size:.92em}"
    "code,pre{font-family:ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;font-size:.9em}"
    "pre{background:#fff;border:1px solid #d5d9de;padding:8px;overflow-x:auto;white-space:pre-wrap}"
    ".badge{display:inline-block;padding:1px 8px;border-radius:10px;font-weight:600;"
    "font-size:.85em;color:#fff}"
    ".PASS{background:#1e8449}.FAIL{background:#c0392b}.INCONCLUSIVE{background:#b9770e}"
    ".problems{background:#fff3f0;border:1px solid #c0392b;border-radius:6px;padding:8px 16px}"
    ".muted{color:#666}.unphysical{color:#c0392b}"
    "details{margin:6px 0}summary{cursor:pointer;color:#15324f}"
    "td img{display:block}"
    "table.mini{margin:0;font-size:.85em;background:transparent}"
    "table.mini th,table.mini td{border:none;border-bottom:1px solid #e5e8eb;padding:1px 6px}"
    "table.mini th{background:transparent;color:#555;font-weight:600}"
    "img.thumb{width:300px;height:auto;border:1px solid #d5d9de;border-radius:6px;"
    "background:#fff}"
    "footer{color:#666;font-size:.85em;margin-top:40px}";

static void
put_badge(FILE *fp, const char *verdict)
{
    const char *v = verdict ? verdict : "INCONCLUSIVE";
    fprintf(fp, "<span class=\"badge %s\">%s</span>",
            strcmp(v, "PASS") == 0 ? "PASS" : strcmp(v, "FAIL") == 0 ? "FAIL" : "INCONCLUSIVE", v);
}

/* A figure by name: the picture with its caption and files, or what went
 * wrong.  prefix is prepended to file names (for the comparison page). */
static void
put_figure(FILE *fp, const json_t *doc, const char *name, const char *cls)
{
    const json_t *f = name ? json_object_get(json_object_get(doc, "figures"), name) : NULL;
    const char *title, *cap, *png, *svg, *csv, *gp;
    if (!f) {
        if (name)
            fprintf(fp, "<div class=\"missing\">Figure %s was not made.</div>\n", name);
        return;
    }
    title = get_s(f, "title");
    cap = get_s(f, "caption");
    png = get_s(f, "png");
    svg = get_s(f, "svg");
    csv = get_s(f, "csv");
    gp = get_s(f, "gp");
    fprintf(fp, "<figure class=\"%s\">", cls);
    if (json_is_true(json_object_get(f, "drawn"))) {
        fputs("<a href=\"", fp);
        html_esc(fp, svg);
        fputs("\"><img src=\"", fp);
        html_esc(fp, png);
        fputs("\" alt=\"", fp);
        html_esc(fp, title);
        fputs("\"></a>", fp);
    } else {
        fputs("<div class=\"missing\"><b>Figure not drawn.</b> ", fp);
        html_esc(fp, get_s(f, "error") ? get_s(f, "error") : "gnuplot did not run");
        fputs(" Its data and gnuplot script are below: run <code>gnuplot ", fp);
        html_esc(fp, gp);
        fputs("</code> in this folder to draw it.</div>", fp);
    }
    fputs("<figcaption>", fp);
    /* Captions are written by report.c with simple markup (sub, sup). */
    if (cap)
        fputs(cap, fp);
    fputs("<span class=\"files\">", fp);
    fputs("data <a href=\"", fp);
    html_esc(fp, csv);
    fputs("\">CSV</a> &middot; <a href=\"", fp);
    html_esc(fp, gp);
    fputs("\">gnuplot script</a>", fp);
    if (json_is_true(json_object_get(f, "drawn"))) {
        fputs(" &middot; <a href=\"", fp);
        html_esc(fp, svg);
        fputs("\">SVG</a> &middot; <a href=\"", fp);
        html_esc(fp, png);
        fputs("\">PNG</a>", fp);
    }
    fputs("</span></figcaption></figure>\n", fp);
}

static void
put_kv(FILE *fp, const char *k, const char *v)
{
    fputs("<tr><th>", fp);
    html_esc(fp, k);
    fputs("</th><td>", fp);
    html_esc(fp, v ? v : "–");
    fputs("</td></tr>\n", fp);
}

static void
put_kv_num(FILE *fp, const char *k, double v)
{
    fputs("<tr><th>", fp);
    html_esc(fp, k);
    fputs("</th><td class=\"num\">", fp);
    put_num(fp, v);
    fputs("</td></tr>\n", fp);
}

static void
put_kv_json(FILE *fp, const char *k, const json_t *v)
{
    char *s = v ? json_dumps(v, JSON_COMPACT | JSON_ENCODE_ANY) : NULL;
    put_kv(fp, k, s ? s : "–");
    free(s);
}

static void
html_sampler(FILE *fp, const json_t *doc)
{
    const json_t *sm = json_object_get(doc, "sampler"), *pv = json_object_get(doc, "provenance");
    const json_t *st = json_object_get(doc, "settings"), *pb = json_object_get(doc, "problems");
    const json_t *ver = json_object_get(doc, "verdicts"), *x, *y;
    const char *name = get_s(sm, "name");
    size_t i, j, npass = 0, nfail = 0, ninc = 0;

    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>",
          fp);
    fputs("aniso report: ", fp);
    html_esc(fp, name);
    fprintf(fp, "</title>\n<style>%s</style>\n</head>\n<body>\n<header>\n<h1>", page_css);
    fputs("Convergence report: ", fp);
    html_esc(fp, name);
    fputs("</h1>\n<p>", fp);
    html_esc(fp, get_s(sm, "description") ? get_s(sm, "description") : "a user's point set");
    fputs("</p>\n<p>", fp);
    json_array_foreach(ver, i, x) {
        const char *v = get_s(x, "verdict");
        if (v && strcmp(v, "PASS") == 0)
            npass++;
        else if (v && strcmp(v, "FAIL") == 0)
            nfail++;
        else
            ninc++;
    }
    fprintf(fp, "Verdicts: <span class=\"badge PASS\">%zu PASS</span> <span class=\"badge FAIL\">"
                "%zu FAIL</span> <span class=\"badge INCONCLUSIVE\">%zu INCONCLUSIVE</span>",
            npass, nfail, ninc);
    if (json_array_size(pb))
        fprintf(fp, " &nbsp; <a href=\"#problems\">%zu problem%s while reporting</a>",
                json_array_size(pb), json_array_size(pb) == 1 ? "" : "s");
    fputs(" &nbsp; <span class=\"muted\" style=\"color:#d6e2ee\">aniso ", fp);
    html_esc(fp, get_s(pv, "aniso_version"));
    fputs(", seed ", fp);
    put_num(fp, get_d(pv, "seed"));
    fputs(", ", fp);
    html_esc(fp, get_s(pv, "mode"));
    fputs(" sizes</span></p>\n</header>\n", fp);
    fputs("<nav><a href=\"#about\">Sampler</a><a href=\"#points\">Point set</a>"
          "<a href=\"#spectra\">Spectra</a><a href=\"#profiles\">Profiles and fits</a>"
          "<a href=\"#variance\">Variance</a><a href=\"#verdicts\">Verdicts</a>"
          "<a href=\"#prove\">Proofs</a><a href=\"#files\">Files</a>", fp);
    if (json_is_true(json_object_get(doc, "in_collection")))
        fputs("<a href=\"../index.html\">&uarr; all samplers</a>", fp);
    fputs("</nav>\n<main>\n", fp);

    /* At a glance: the pictures and the verdicts. */
    {
        const json_t *pj = json_array_get(json_object_get(json_object_get(doc, "pointset"),
                                                          "projections"), 0);
        const json_t *sj = json_array_get(json_object_get(doc, "spectra"), 0);
        const char *figs[2];
        const char *links[2] = { "#points", "#spectra" };
        size_t f;
        figs[0] = pj ? get_s(pj, "figure") : NULL;
        figs[1] = sj ? get_s(sj, "figure") : NULL;
        fputs("<section id=\"glance\"><h2>At a glance</h2><div class=\"grid\">", fp);
        for (f = 0; f < 2; f++) {
            const json_t *fo = figs[f] ? json_object_get(json_object_get(doc, "figures"), figs[f])
                                       : NULL;
            if (!fo || !json_is_true(json_object_get(fo, "drawn")))
                continue;
            fprintf(fp, "<a href=\"%s\"><img class=\"thumb\" src=\"", links[f]);
            html_esc(fp, get_s(fo, "png"));
            fputs("\" alt=\"", fp);
            html_esc(fp, get_s(fo, "title"));
            fputs("\"></a>", fp);
        }
        fputs("<table><tr><th>claim</th><th>measured slope [95%]</th><th>predicted</th>"
              "<th>verdict</th></tr>\n", fp);
        json_array_foreach(ver, i, x) {
            fputs("<tr><td>", fp);
            html_esc(fp, get_s(x, "claim"));
            fputs(" <span class=\"muted\">(", fp);
            html_esc(fp, get_s(x, "source"));
            fputs(")</span></td><td class=\"num\">", fp);
            put_ci(fp, get_d(x, "measured_slope"), get_ci(x, "measured_ci", 0),
                   get_ci(x, "measured_ci", 1));
            fputs("</td><td class=\"num\">", fp);
            put_num(fp, get_d(x, "expected_slope"));
            fputs("</td><td>", fp);
            put_badge(fp, get_s(x, "verdict"));
            /* Only a PASS needs no explanation at a glance. */
            if (get_s(x, "verdict") && strcmp(get_s(x, "verdict"), "PASS") != 0) {
                fputs("<br><span class=\"muted\">", fp);
                html_esc(fp, get_s(x, "reason"));
                fputs("</span>", fp);
            }
            fputs("</td></tr>\n", fp);
        }
        if (!json_array_size(ver))
            fputs("<tr><td colspan=\"4\">no claim checked</td></tr>", fp);
        fputs("</table></div><p class=\"muted\">Slopes of log variance against log N: a "
              "rate N<sup>−p</sup> has slope −p. Details in <a href=\"#verdicts\">Verdicts"
              "</a>.</p></section>\n", fp);
    }

    if (json_array_size(pb)) {
        fputs("<section id=\"problems\"><h2>Problems while reporting</h2><div class=\"problems\">"
              "<p>These pieces could not be completed; everything else on the page was.</p><ul>",
              fp);
        json_array_foreach(pb, i, x) {
            fputs("<li><b>", fp);
            html_esc(fp, get_s(x, "section"));
            fputs(":</b> ", fp);
            html_esc(fp, get_s(x, "message"));
            fputs("</li>\n", fp);
        }
        fputs("</ul></div></section>\n", fp);
    }

    /* About. */
    fputs("<section id=\"about\"><h2>Sampler, parameters and reproduction</h2>\n"
          "<div class=\"grid\"><table>\n", fp);
    put_kv(fp, "sampler", name);
    put_kv(fp, "kind", get_s(sm, "kind"));
    put_kv(fp, "description", get_s(sm, "description"));
    put_kv_num(fp, "dimension d", get_d(sm, "dim"));
    put_kv(fp, "randomised", json_is_true(json_object_get(sm, "deterministic"))
                                 ? "no (deterministic: one set per N; variance over random "
                                   "shifts only; intervals of fits from residuals)"
                                 : "yes");
    put_kv(fp, "valid N", get_s(sm, "n_rule"));
    put_kv(fp, "algorithm", get_s(sm, "reference"));
    if (json_array_size(json_object_get(sm, "inputs")))
        put_kv_json(fp, "input files", json_object_get(sm, "inputs"));
    put_kv_num(fp, "seed", get_d(pv, "seed"));
    put_kv(fp, "random numbers", get_s(pv, "rng"));
    fputs("</table>\n<table>\n", fp);
    put_kv(fp, "sizes", get_s(pv, "mode"));
    put_kv_num(fp, "points in the picture", get_d(st, "picture_n"));
    put_kv_num(fp, "spectra: N", get_d(st, "spectrum_n"));
    put_kv_num(fp, "spectra and profiles: realisations", get_d(st, "spectrum_realizations"));
    put_kv_num(fp, "fits at the other N: realisations", get_d(st, "sweep_realizations"));
    put_kv_num(fp, "spectra: window K", get_d(st, "spectrum_freq"));
    put_kv_json(fp, "profile fits: N", json_object_get(st, "profile_n"));
    put_kv_num(fp, "bootstrap replicates", get_d(st, "bootstrap"));
    put_kv_num(fp, "angular scan: directions", get_d(st, "scan_angles"));
    put_kv_json(fp, "variance: N range", json_object_get(st, "variance_n_range"));
    put_kv_num(fp, "variance: realisations", get_d(st, "variance_realizations"));
    put_kv_num(fp, "prediction: largest N", get_d(st, "predict_max_n"));
    put_kv_num(fp, "prediction: point sets", get_d(st, "predict_realizations"));
    put_kv_num(fp, "confidence level", get_d(st, "confidence"));
    fputs("</table>\n<table>\n", fp);
    put_kv(fp, "aniso version", get_s(pv, "aniso_version"));
    put_kv(fp, "spectrum path", get_s(pv, "spectrum_path"));
    put_kv(fp, "BLAS", get_s(pv, "blas"));
    put_kv(fp, "FFT", get_s(pv, "fft"));
    put_kv(fp, "gnuplot", get_s(pv, "gnuplot"));
    put_kv_num(fp, "threads", get_d(pv, "threads"));
    put_kv(fp, "generated (UTC)", get_s(pv, "generated"));
    put_kv_num(fp, "time taken (s)", get_d(pv, "seconds"));
    fputs("</table></div>\n<p>To reproduce this page:</p><pre>", fp);
    html_esc(fp, get_s(pv, "reproduce"));
    fputs("</pre>\n<p class=\"muted\">Command that produced it: <code>", fp);
    html_esc(fp, get_s(pv, "command"));
    fputs("</code>. Spectra use the periodogram normalisation ", fp);
    html_esc(fp, get_s(pv, "normalisation"));
    fputs(".</p></section>\n", fp);

    /* Point set. */
    fputs("<section id=\"points\"><h2>Point set</h2>\n<div class=\"grid\">", fp);
    x = json_object_get(json_object_get(doc, "pointset"), "projections");
    json_array_foreach(x, i, y)
        put_figure(fp, doc, get_s(y, "figure"), json_array_size(x) > 2 ? "w4" : "w3");
    fputs("</div></section>\n", fp);

    /* Spectra. */
    fputs("<section id=\"spectra\"><h2>Expected power spectra</h2>\n<p class=\"lead\">"
          "The mean periodogram over realisations on the integer lattice of each 2-D "
          "projection, its radial mean, and PSA's anisotropy. Random sampling has P = 1 "
          "everywhere; a good stratified sampler has little energy (dark) near the origin.</p>\n",
          fp);
    x = json_object_get(doc, "spectra");
    json_array_foreach(x, i, y) {
        fputs("<h3>Projection ", fp);
        html_esc(fp, get_s(y, "label"));
        fputs("</h3><div class=\"grid\">", fp);
        if (!get_s(y, "figure") && !get_s(y, "radial_figure"))
            fputs("<div class=\"missing\">This spectrum could not be computed (see the "
                  "problems above).</div>", fp);
        put_figure(fp, doc, get_s(y, "figure"), "w3");
        put_figure(fp, doc, get_s(y, "radial_figure"), "w3");
        put_figure(fp, doc, get_s(y, "anisotropy_figure"), "w3");
        fputs("</div>\n", fp);
    }
    if (!json_array_size(x))
        fputs("<p class=\"muted\">No 2-D projection: the set is 1-D.</p>", fp);
    fputs("</section>\n", fp);

    /* Profiles. */
    fputs("<section id=\"profiles\"><h2>Directional profiles and fits</h2>\n<p class=\"lead\">"
          "Along each direction n<sub>k</sub> the expected periodogram is fitted by the "
          "monomial model P<sub>S</sub>(ρ n<sub>k</sub>) ≈ γ<sub>k</sub> (ρ/ρ<sub>k</sub>)"
          "<sup>b<sub>k</sub></sup> below the knee ρ<sub>k</sub> (THEORY.md §4). N<sub>k</sub> = "
          "ρ<sub>k</sub>/α with α = √3/π counts the strata along the direction (N<sub>k</sub> = m "
          "for jitter with m strata per axis), and c<sub>k</sub> is the growth ρ<sub>k</sub> ∝ "
          "N<sup>c<sub>k</sub></sup> across the N sweep. These drive the predicted rates.</p>\n"
          "<div class=\"grid\">", fp);
    x = json_object_get(doc, "directions");
    json_array_foreach(x, i, y)
        if (get_s(y, "figure"))
            put_figure(fp, doc, get_s(y, "figure"), "w2");
    fputs("</div>\n<h3>Per-direction fits</h3>\n<table><tr><th>direction</th><th>vector</th>"
          "<th>N</th><th>b<sub>k</sub> [95%]</th><th>γ<sub>k</sub></th><th>ρ<sub>k</sub> [95%]"
          "</th><th>N<sub>k</sub> [95%]</th><th>c<sub>k</sub> [95%]</th><th>notes</th></tr>\n",
          fp);
    json_array_foreach(x, i, y) {
        char *vec = json_dumps(json_object_get(y, "vector"), JSON_COMPACT);
        fputs("<tr><td>", fp);
        html_esc(fp, get_s(y, "label"));
        fputs("</td><td><code>", fp);
        html_esc(fp, vec);
        fputs("</code></td><td class=\"num\">", fp);
        free(vec);
        put_num(fp, get_d(y, "n"));
        fputs("</td><td class=\"num\">", fp);
        put_fitted(fp, "b<sub>k</sub>", get_d(y, "b_k"), get_ci(y, "b_k_ci", 0),
                   get_ci(y, "b_k_ci", 1));
        fputs("</td><td class=\"num\">", fp);
        put_num(fp, get_d(y, "gamma_k"));
        fputs("</td><td class=\"num\">", fp);
        put_ci(fp, get_d(y, "rho_k"), get_ci(y, "rho_k_ci", 0), get_ci(y, "rho_k_ci", 1));
        fputs("</td><td class=\"num\">", fp);
        put_ci(fp, get_d(y, "N_k"), get_ci(y, "N_k_ci", 0), get_ci(y, "N_k_ci", 1));
        fputs("</td><td class=\"num\">", fp);
        put_fitted(fp, "c<sub>k</sub>", get_d(y, "c_k"), get_ci(y, "c_k_ci", 0),
                   get_ci(y, "c_k_ci", 1));
        fputs("</td><td>", fp);
        if (!json_is_true(json_object_get(y, "fitted")))
            fputs("no fit (see problems)", fp);
        else {
            if (json_is_true(json_object_get(y, "flat")))
                fputs("flat (b<sub>k</sub> ≈ 0): no knee; ", fp);
            fputs("intervals: ", fp);
            html_esc(fp, get_s(y, "intervals"));
            if (get_s(y, "c_k_intervals")) {
                fputs("; c<sub>k</sub>: ", fp);
                html_esc(fp, get_s(y, "c_k_intervals"));
            }
        }
        fputs("</td></tr>\n", fp);
    }
    fputs("</table>\n<div class=\"grid\">", fp);
    put_figure(fp, doc, get_s(doc, "growth_figure"), "w2");
    {
        const json_t *sc = json_object_get(doc, "scan");
        if (json_is_object(sc)) {
            put_figure(fp, doc, get_s(sc, "figure_b"), "w2");
            put_figure(fp, doc, get_s(sc, "figure_n"), "w2");
        }
    }
    fputs("</div>\n", fp);
    {
        const json_t *sc = json_object_get(doc, "scan"), *dl = json_object_get(sc, "directions");
        size_t nout = 0;
        if (json_is_object(sc)) {
            fputs("<p>Angular scan: directions that stand out from the median: ", fp);
            json_array_foreach(dl, i, y) {
                const json_t *so = json_object_get(y, "stands_out");
                if (json_array_size(so)) {
                    fprintf(fp, "%s%.4g° (", nout ? ", " : "", get_d(y, "angle"));
                    for (j = 0; j < json_array_size(so); j++) {
                        fputs(j ? ", " : "", fp);
                        html_esc(fp, json_string_value(json_array_get(so, j)));
                    }
                    fputs(")", fp);
                    nout++;
                }
            }
            if (!nout)
                fputs("none", fp);
            fputs(".</p>\n", fp);
        }
    }
    fputs("</section>\n", fp);

    /* Variance. */
    fputs("<section id=\"variance\"><h2>Variance convergence</h2>\n<p class=\"lead\">For each "
          "integrand class, the variance of the Monte Carlo estimate over randomly shifted "
          "realisations against N (log-log): measured with its interval, predicted from the "
          "same point sets by the exact spectral identity, the fitted slope, and the rate the "
          "theory predicts from the measured directional fits (a variance ∝ N<sup>−p</sup> has "
          "slope −p).</p>\n<div class=\"grid\">", fp);
    x = json_object_get(doc, "variance");
    json_array_foreach(x, i, y) {
        if (get_s(y, "figure"))
            put_figure(fp, doc, get_s(y, "figure"), "w2");
        else {
            fputs("<div class=\"missing\" style=\"width:calc(50% - 8px)\"><b>", fp);
            html_esc(fp, get_s(y, "id"));
            fputs(":</b> ", fp);
            html_esc(fp, get_s(y, "error") ? get_s(y, "error") : "no figure");
            fputs("</div>", fp);
        }
    }
    fputs("</div>\n<table><tr><th>integrand</th><th>class</th><th>shear</th>"
          "<th>measured slope [95%]</th><th>slope of the predicted variance</th>"
          "<th>theory</th><th>verdict</th></tr>\n", fp);
    json_array_foreach(x, i, y) {
        const json_t *th = json_object_get(y, "theory");
        fputs("<tr><td>", fp);
        html_esc(fp, get_s(y, "integrand"));
        fputs("</td><td>", fp);
        html_esc(fp, get_s(y, "class"));
        fputs("</td><td>", fp);
        if (json_is_true(json_object_get(y, "sheared"))) {
            put_num(fp, get_d(y, "shear"));
            fputs(" (", fp);
            html_esc(fp, get_s(y, "shear_note"));
            fputs(")", fp);
        } else
            fputs("none", fp);
        fputs("</td><td class=\"num\">", fp);
        put_ci(fp, get_d(y, "slope"), get_ci(y, "slope_ci", 0), get_ci(y, "slope_ci", 1));
        fputs("</td><td class=\"num\">", fp);
        put_ci(fp, get_d(y, "predicted_slope"), get_ci(y, "predicted_slope_ci", 0),
               get_ci(y, "predicted_slope_ci", 1));
        fputs("</td><td>", fp);
        if (json_is_true(json_object_get(th, "available"))) {
            html_esc(fp, get_s(th, "text"));
            fputs(" (slope ", fp);
            put_num(fp, get_d(th, "slope"));
            fputs(")", fp);
        } else
            html_esc(fp, get_s(th, "text") ? get_s(th, "text") : "–");
        fputs("</td><td>", fp);
        if (get_s(y, "verdict"))
            put_badge(fp, get_s(y, "verdict"));
        else
            fputs("–", fp);
        fputs("</td></tr>\n", fp);
    }
    fputs("</table>\n", fp);
    json_array_foreach(x, i, y) {
        const json_t *pts = json_object_get(y, "points"), *p;
        if (!json_array_size(pts))
            continue;
        fputs("<details><summary>Numbers: ", fp);
        html_esc(fp, get_s(y, "id"));
        fputs(" (", fp);
        html_esc(fp, get_s(y, "description"));
        fputs(")</summary><p class=\"muted\">Reference integral ", fp);
        html_esc(fp, get_s(y, "reference_text"));
        fputs(" (", fp);
        html_esc(fp, get_s(y, "reference_method"));
        fputs("). Prediction: ", fp);
        html_esc(fp, get_s(y, "prediction_note"));
        fputs("</p><table><tr><th>N</th><th>realisations</th><th>variance</th><th>95% interval"
              "</th><th>predicted</th><th>bias of the mean</th></tr>", fp);
        json_array_foreach(pts, j, p) {
            fputs("<tr><td class=\"num\">", fp);
            put_num(fp, get_d(p, "n"));
            fputs("</td><td class=\"num\">", fp);
            put_num(fp, get_d(p, "realizations"));
            fputs("</td><td class=\"num\">", fp);
            put_num(fp, get_d(p, "variance"));
            fputs("</td><td class=\"num\">[", fp);
            put_num(fp, get_d(p, "lower"));
            fputs(", ", fp);
            put_num(fp, get_d(p, "upper"));
            fputs("]</td><td class=\"num\">", fp);
            put_num(fp, get_d(p, "predicted"));
            fputs("</td><td class=\"num\">", fp);
            put_num(fp, get_d(p, "bias"));
            fputs("</td></tr>", fp);
        }
        fputs("</table></details>\n", fp);
    }
    fputs("</section>\n", fp);

    /* Verdicts. */
    fputs("<section id=\"verdicts\"><h2>Verdicts</h2>\n<p class=\"lead\">Each claim: the rate "
          "predicted from the measured b<sub>k</sub> and c<sub>k</sub> by the symbolic rules of "
          "THEORY.md §4, against the fitted slope of the measured variance. PASS when the "
          "slope's interval widened by the model tolerance contains the prediction, FAIL when "
          "not, INCONCLUSIVE when the interval is wider than the threshold or there is no "
          "prediction.</p>\n<table><tr><th>claim</th><th>measured slope [95%]</th>"
          "<th>N range</th><th>predicted slope</th><th>tolerance</th><th>verdict</th>"
          "<th>reason</th><th>basis</th><th>decided by</th></tr>\n", fp);
    json_array_foreach(ver, i, y) {
        fputs("<tr><td>", fp);
        html_esc(fp, get_s(y, "claim"));
        fputs("</td><td class=\"num\">", fp);
        put_ci(fp, get_d(y, "measured_slope"), get_ci(y, "measured_ci", 0),
               get_ci(y, "measured_ci", 1));
        fputs("</td><td class=\"num\">", fp);
        put_num(fp, get_ci(y, "n_range", 0));
        fputs("&ndash;", fp);
        put_num(fp, get_ci(y, "n_range", 1));
        fputs("</td><td class=\"num\">", fp);
        put_num(fp, get_d(y, "expected_slope"));
        fputs("</td><td class=\"num\">&plusmn;", fp);
        put_num(fp, get_d(y, "tolerance"));
        fputs("</td><td>", fp);
        put_badge(fp, get_s(y, "verdict"));
        fputs("</td><td>", fp);
        html_esc(fp, get_s(y, "reason"));
        fputs("</td><td class=\"muted\">", fp);
        html_esc(fp, get_s(y, "basis"));
        fputs("</td><td class=\"muted\">", fp);
        html_esc(fp, get_s(y, "source"));
        fputs("</td></tr>\n", fp);
    }
    if (!json_array_size(ver))
        fputs("<tr><td colspan=\"9\">No claim could be checked (see the problems).</td></tr>",
              fp);
    fputs("</table>\n", fp);
    x = json_object_get(doc, "verify_directions");
    if (json_array_size(x)) {
        fputs("<h3>Directions behind the predictions</h3>\n<p class=\"muted\">Measured by "
              "<code>aniso verify</code> over its own N sweep: cones of positive measure for "
              "generic integrands, lattice lines for integrands whose energy lies on a line. "
              "<i>used</i> is the (b<sub>k</sub>, c<sub>k</sub>) the symbolic rate took (the "
              "simple fraction nearest the measurement).</p>\n<table><tr><th>direction</th>"
              "<th>kind</th><th>b<sub>k</sub> [95%]</th><th>N<sub>k</sub></th>"
              "<th>c<sub>k</sub> [95%]</th><th>used (b, c)</th></tr>\n", fp);
        json_array_foreach(x, i, y) {
            fputs("<tr><td>", fp);
            html_esc(fp, get_s(y, "label"));
            fputs("</td><td>", fp);
            fputs(json_is_true(json_object_get(y, "lattice")) ? "lattice line" : "cone", fp);
            if (json_is_true(json_object_get(y, "flat")))
                fputs(", flat", fp);
            fputs("</td><td class=\"num\">", fp);
            put_fitted(fp, "b<sub>k</sub>", get_d(y, "b_k"), get_ci(y, "b_k_ci", 0),
                   get_ci(y, "b_k_ci", 1));
            fputs("</td><td class=\"num\">", fp);
            put_num(fp, get_d(y, "N_k"));
            fputs("</td><td class=\"num\">", fp);
            put_fitted(fp, "c<sub>k</sub>", get_d(y, "c_k"), get_ci(y, "c_k_ci", 0),
                   get_ci(y, "c_k_ci", 1));
            fputs("</td><td class=\"num\">(", fp);
            put_num(fp, get_d(y, "b_used"));
            fputs(", ", fp);
            put_num(fp, get_d(y, "c_used"));
            fputs(")</td></tr>\n", fp);
        }
        fputs("</table>\n", fp);
    }
    fputs("</section>\n", fp);

    /* Proofs. */
    {
        const json_t *pr = json_object_get(doc, "prove"), *rows = json_object_get(pr, "results");
        fputs("<section id=\"prove\"><h2>Proofs (<code>aniso prove</code>)</h2>\n<p>", fp);
        if (!json_is_object(pr))
            fputs("Not run for this report.", fp);
        else {
            const char *s = get_s(pr, "status");
            if (s && strcmp(s, "pass") == 0)
                put_badge(fp, "PASS");
            else if (s && strcmp(s, "fail") == 0)
                put_badge(fp, "FAIL");
            else
                put_badge(fp, "INCONCLUSIVE");
            fputs(" ", fp);
            html_esc(fp, get_s(pr, "message"));
            fputs(" <span class=\"muted\">(folder ", fp);
            html_esc(fp, get_s(pr, "dir"));
            fputs(")</span>", fp);
        }
        fputs("</p>\n", fp);
        if (json_array_size(rows)) {
            fputs("<details><summary>Every step</summary><table><tr><th>file</th><th>step</th>"
                  "<th>method</th><th>measured</th><th>expected</th><th>margin</th>"
                  "<th>result</th></tr>\n", fp);
            json_array_foreach(rows, i, y) {
                const char *cols[6] = { "file", "step", "method", "measured", "expected",
                                        "margin" };
                fputs("<tr>", fp);
                for (j = 0; j < 6; j++) {
                    fputs("<td>", fp);
                    html_esc(fp, get_s(y, cols[j]) ? get_s(y, cols[j]) : "–");
                    fputs("</td>", fp);
                }
                fputs("<td>", fp);
                put_badge(fp, json_is_true(json_object_get(y, "pass")) ? "PASS" : "FAIL");
                if (!json_is_true(json_object_get(y, "pass")) && get_s(y, "note")) {
                    fputs(" ", fp);
                    html_esc(fp, get_s(y, "note"));
                }
                fputs("</td></tr>\n", fp);
            }
            fputs("</table></details>\n", fp);
        }
        fputs("</section>\n", fp);
    }

    /* Files. */
    fputs("<section id=\"files\"><h2>Files</h2>\n<p>Every number on this page is in <a "
          "href=\"report.json\">report.json</a> (schema: doc/report-schema.json of the aniso "
          "sources). Each figure has its data (CSV) and the gnuplot script that drew it beside "
          "it; run <code>gnuplot NAME.gp</code> in this folder to redraw or restyle it.</p>\n"
          "<table><tr><th>figure</th><th>files</th></tr>\n", fp);
    {
        const char *k;
        const json_t *f;
        json_object_foreach((json_t *) json_object_get(doc, "figures"), k, f) {
            fputs("<tr><td>", fp);
            html_esc(fp, get_s(f, "title"));
            fputs("</td><td>", fp);
            if (json_is_true(json_object_get(f, "drawn"))) {
                fputs("<a href=\"", fp);
                html_esc(fp, get_s(f, "png"));
                fputs("\">PNG</a> <a href=\"", fp);
                html_esc(fp, get_s(f, "svg"));
                fputs("\">SVG</a> ", fp);
            }
            fputs("<a href=\"", fp);
            html_esc(fp, get_s(f, "csv"));
            fputs("\">CSV</a> <a href=\"", fp);
            html_esc(fp, get_s(f, "gp"));
            fputs("\">gnuplot</a></td></tr>\n", fp);
        }
    }
    fputs("</table></section>\n<footer>Made by aniso ", fp);
    html_esc(fp, get_s(pv, "aniso_version"));
    fputs(" (Singh &amp; Jarosz 2017, <i>Convergence Analysis for Anisotropic Monte Carlo "
          "Sampling Spectra</i>). ", fp);
    html_esc(fp, get_s(pv, "generated"));
    fputs(".</footer>\n</main>\n</body>\n</html>\n", fp);
}

/* ---- writing the folder ------------------------------------------------------------------- */

static int
write_json_file(const char *dir, const char *name, const json_t *doc)
{
    char *path = path_join(dir, name);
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

static int
write_html_file(const char *dir, const char *name, void (*fn)(FILE *, const json_t *),
                const json_t *doc)
{
    char *path = path_join(dir, name);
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

/* 'word' quoted for a POSIX shell when it needs it. */
static void
shell_quote(char *buf, size_t size, const char *s)
{
    size_t k = 0;
    const char *p;
    int plain = *s != '\0';
    for (p = s; *p; p++)
        if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9')
              || strchr("-_./:=,+", *p)))
            plain = 0;
    if (plain) {
        snprintf(buf, size, "%s", s);
        return;
    }
    if (k + 1 < size)
        buf[k++] = '\'';
    for (p = s; *p && k + 5 < size; p++) {
        if (*p == '\'') {
            memcpy(buf + k, "'\\''", 4);
            k += 4;
        } else
            buf[k++] = *p;
    }
    if (k + 1 < size)
        buf[k++] = '\'';
    buf[k] = '\0';
}

static void
iso_time(char *buf, size_t size)
{
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, size, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

static int
omp_threads(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

static void
rctx_free(rctx *c)
{
    size_t i, k;
    for (i = 0; i < c->nfig; i++)
        free(c->fig[i]);
    free(c->fig);
    for (i = 0; i < c->ndirs; i++)
        for (k = 0; k < MAX_N; k++)
            if (c->dirs[i].have[k])
                aniso_profile_fit_clear(&c->dirs[i].fit[k]);
    aniso_sampler_free(c->vsmp);
    for (i = 0; i < c->ncache; i++)
        aniso_pointset_free(c->cache[i]);
    free(c->cache);
    if (c->tmp) {
        remove_tree(c->tmp);
        free(c->tmp);
    }
    if (c->tmp_lock > 0)
        close(c->tmp_lock);
    free(c->dir);
    json_decref(c->doc);
}

/* Draw every figure in one gnuplot run and note the outcome in the JSON. */
static void
draw_figures(rctx *c)
{
    int *ok = calloc(c->nfig ? c->nfig : 1, sizeof *ok);
    char **msgs = calloc(c->nfig ? c->nfig : 1, sizeof *msgs);
    size_t i, failed = 0;
    if (!ok || !msgs) {
        problem(c, "figures", "out of memory");
        free(ok);
        free(msgs);
        return;
    }
    if (c->nfig && c->gnuplot_ok)
        aniso_plot_render_batch(c->tmp, (const char *const *) c->fig, c->nfig,
                                c->o.plot_timeout, ok, msgs);
    aniso_error_clear();
    for (i = 0; i < c->nfig; i++) {
        json_t *f = json_object_get(c->figures, c->fig[i]);
        json_object_set_new(f, "drawn", json_boolean(ok[i]));
        if (!ok[i]) {
            const char *m = c->gnuplot_ok ? (msgs[i] ? msgs[i] : "gnuplot drew nothing")
                                          : c->gnuplot_msg;
            json_object_set_new(f, "error", json_string(m));
            if (c->gnuplot_ok)
                problem(c, "figures", "%s: %s", c->fig[i], m);
            failed++;
        }
        free(msgs[i]);
    }
    if (failed && !c->gnuplot_ok)
        problem(c, "figures", "%zu figures were not drawn: %s (their data and gnuplot scripts "
                "are written)", failed, c->gnuplot_msg);
    free(ok);
    free(msgs);
}

/* The sizes the caller set beyond the mode's (g: as given, r: resolved),
 * as `aniso report` options, before the "-o DIR" that ends cmd. */
static void
append_size_flags(const aniso_report_options *g, const aniso_report_options *r, char *cmd,
                  size_t size)
{
    char flags[256] = "", *o = strstr(cmd, " -o ");
    size_t k = 0;
    if (g->variance_n_min || g->variance_n_max)
        k += (size_t) snprintf(flags + k, sizeof flags - k, " --n-range %zu:%zu",
                               r->variance_n_min, r->variance_n_max);
    if (g->variance_realizations && k < sizeof flags)
        k += (size_t) snprintf(flags + k, sizeof flags - k, " -r %zu",
                               r->variance_realizations);
    if ((g->profile_n_min || g->profile_n_max) && k < sizeof flags)
        snprintf(flags + k, sizeof flags - k, " --profile-range %zu:%zu", r->profile_n_min,
                 r->profile_n_max);
    if (flags[0] && o && strlen(cmd) + strlen(flags) < size) {
        memmove(o + strlen(flags), o, strlen(o) + 1);
        memcpy(o, flags, strlen(flags));
    }
}

static void
build_header(rctx *c)
{
    json_t *pv = json_object(), *sm = json_object(), *st = json_object(), *in = json_array();
    char cmd[4096], q[1024], when[32], qd[1024];
    size_t i;

    iso_time(when, sizeof when);
    json_object_set_new(c->doc, "schema_version", json_integer(1));
    json_object_set_new(c->doc, "kind", json_string("aniso-report"));
    json_object_set_new(c->doc, "status", json_string("complete"));
    json_object_set_new(c->doc, "provenance", pv);
    json_object_set_new(c->doc, "sampler", sm);
    json_object_set_new(c->doc, "settings", st);
    json_object_set_new(c->doc, "figures", c->figures);
    json_object_set_new(c->doc, "problems", c->problems);

    json_object_set_new(pv, "aniso_version", json_string(PACKAGE_VERSION));
    if (c->smp && c->type)
        shell_quote(q, sizeof q, c->name);
    else if (c->smp)
        shell_quote(q, sizeof q, aniso_sampler_name(c->smp));
    {
        char *parent = NULL, *base = NULL;
        if (split_dir(c->dir, &parent, &base) == ANISO_SUCCESS) {
            shell_quote(qd, sizeof qd, parent);
            free(parent);
            free(base);
        } else {
            aniso_error_clear();
            snprintf(qd, sizeof qd, ".");
        }
    }
    if (c->smp) {
        char dim[32] = "";
        if (c->o.dim)
            snprintf(dim, sizeof dim, " --dim %zu", c->o.dim);
        snprintf(cmd, sizeof cmd, "aniso report --sampler %s%s --seed %llu%s -o %s", q, dim,
                 (unsigned long long) c->o.seed,
                 c->o.thorough ? " --thorough" : c->o.tiny ? " --tiny" : "", qd);
    } else {
        size_t k = (size_t) snprintf(cmd, sizeof cmd, "aniso report");
        for (i = 0; i < c->ninputs && k < sizeof cmd; i++) {
            shell_quote(q, sizeof q, c->input_names[i]);
            k += (size_t) snprintf(cmd + k, sizeof cmd - k, " --input %s", q);
        }
        if (k < sizeof cmd)
            snprintf(cmd + k, sizeof cmd - k, " --seed %llu%s -o %s",
                     (unsigned long long) c->o.seed,
                     c->o.thorough ? " --thorough" : c->o.tiny ? " --tiny" : "", qd);
    }
    append_size_flags(&c->given, &c->o, cmd, sizeof cmd);
    json_object_set_new(pv, "command", json_string(c->o.command_line ? c->o.command_line : cmd));
    json_object_set_new(pv, "reproduce", json_string(cmd));
    json_object_set_new(pv, "seed", json_integer((json_int_t) c->o.seed));
    json_object_set_new(pv, "rng", json_string(aniso_rng_name()));
    json_object_set_new(pv, "spectrum_path", json_null());
    json_object_set_new(pv, "blas", json_string(aniso_spectrum_blas_name()));
    json_object_set_new(pv, "fft", json_string(aniso_spectrum_fft_name()));
    json_object_set_new(pv, "gnuplot", c->gnuplot_ok ? json_string(c->gnuplot_version)
                                                     : json_null());
    json_object_set_new(pv, "threads", json_integer(omp_threads()));
    json_object_set_new(pv, "generated", json_string(when));
    json_object_set_new(pv, "mode", json_string(c->o.thorough ? "thorough"
                                                : c->o.tiny ? "tiny" : "quick"));
    json_object_set_new(pv, "normalisation", json_string(ANISO_SPECTRUM_NORMALISATION));
    json_object_set_new(pv, "seconds", json_null());

    json_object_set_new(sm, "name", json_string(c->name));
    json_object_set_new(sm, "kind", json_string(c->kind));
    json_object_set_new(sm, "description", jstr(c->type ? c->type->description : NULL));
    json_object_set_new(sm, "dim", json_integer((json_int_t) c->d));
    json_object_set_new(sm, "deterministic", json_boolean(c->deterministic));
    json_object_set_new(sm, "n_rule", jstr(c->type ? c->type->n_rule : NULL));
    json_object_set_new(sm, "reference", jstr(c->type ? c->type->reference : NULL));
    for (i = 0; i < c->ninputs; i++)
        json_array_append_new(in, json_string(c->input_names[i]));
    json_object_set_new(sm, "inputs", in);

    json_object_set_new(st, "picture_n", json_integer((json_int_t) c->o.picture_n));
    json_object_set_new(st, "spectrum_n", json_integer((json_int_t) (c->npn ? c->pn[c->ispec]
                                                                           : 0)));
    json_object_set_new(st, "spectrum_realizations",
                        json_integer((json_int_t) c->o.spectrum_realizations));
    json_object_set_new(st, "sweep_realizations",
                        json_integer((json_int_t) (c->o.spectrum_realizations / 2 > 4
                                                       ? c->o.spectrum_realizations / 2 : 4)));
    json_object_set_new(st, "spectrum_freq", json_integer((json_int_t) c->o.spectrum_freq));
    json_object_set_new(st, "scan_angles", json_integer((json_int_t) c->o.scan_angles));
    json_object_set_new(st, "bootstrap", json_integer((json_int_t) c->o.bootstrap));
    json_object_set_new(st, "variance_n_range",
                        json_pack("[II]", (json_int_t) c->o.variance_n_min,
                                  (json_int_t) c->o.variance_n_max));
    json_object_set_new(st, "variance_ratio", jnum(c->o.variance_ratio));
    json_object_set_new(st, "variance_realizations",
                        json_integer((json_int_t) (c->smp && !c->type ? c->o.exec_realizations
                                                                      : c->o.variance_realizations)));
    json_object_set_new(st, "predict_max_n", json_integer((json_int_t) c->o.predict_max_n));
    json_object_set_new(st, "predict_realizations",
                        json_integer((json_int_t) c->o.predict_realizations));
    json_object_set_new(st, "confidence", jnum(CONFIDENCE));
    json_object_set_new(st, "model_tolerance", jnum(MODEL_TOLERANCE));
    json_object_set_new(st, "inconclusive_half_width", jnum(INCONCLUSIVE_HALF_WIDTH));
}

/* The whole report of one source into c->dir.  c has its source, name,
 * kind, dir, resolved options, result and progress range set. */
static int
run_report(rctx *c, const json_t *prove, int in_collection)
{
    double t0 = wall_time();
    size_t i;
    int st;

    c->doc = json_object();
    c->figures = json_object();
    c->problems = json_array();
    if (!c->doc || !c->figures || !c->problems)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if ((st = make_temp_dir(c->dir, &c->tmp, &c->tmp_lock)))
        return st;
    progress(c, "starting", 0.0);

    /* The N values of the fits; the spectra and the scan use the one nearest
     * spectrum_n so that profiles and pictures agree. */
    c->npn = n_sweep(c, c->o.profile_n_min, c->o.profile_n_max, c->o.profile_ratio, c->pn, MAX_N);
    c->ispec = 0;
    {
        double best = INFINITY;
        for (i = 0; i < c->npn; i++) {
            double dd = fabs(log((double) c->pn[i] / (double) c->o.spectrum_n));
            if (dd < best) {
                best = dd;
                c->ispec = i;
            }
        }
    }
    build_header(c);
    if (in_collection)
        json_object_set_new(c->doc, "in_collection", json_true());
    if (!c->npn)
        problem(c, "profiles", "no valid N in %zu..%zu", c->o.profile_n_min, c->o.profile_n_max);

    choose_directions(c);
    progress(c, "point set", 0.01);
    section_pointset(c);
    section_spectra(c);
    section_profiles(c);
    section_scan(c);
    section_variance(c);
    json_object_set_new(c->doc, "prove", prove ? json_deep_copy(prove) : json_null());
    progress(c, "figures", 0.92);
    draw_figures(c);
    json_object_set_new(json_object_get(c->doc, "provenance"), "spectrum_path",
                        c->spectrum_path[0] ? json_string(c->spectrum_path) : json_null());
    if (c->res->problems)
        json_object_set_new(c->doc, "status", json_string("incomplete"));
    json_object_set_new(json_object_get(c->doc, "provenance"), "seconds",
                        jnum(wall_time() - t0));
    progress(c, "page", 0.98);
    if ((st = write_json_file(c->tmp, "report.json", c->doc))
        || (st = write_html_file(c->tmp, "index.html", html_sampler, c->doc)))
        return st;
    if ((st = install_dir(c->tmp, c->dir)))
        return st;
    free(c->tmp);
    c->tmp = NULL;
    c->res->dir = strdup(c->dir);
    c->res->index = path_join(c->dir, "index.html");
    c->res->seconds = wall_time() - t0;
    progress(c, "done", 1.0);
    return ANISO_SUCCESS;
}

static void
check_gnuplot(rctx *c)
{
    if (aniso_plot_gnuplot_check(c->gnuplot_version, sizeof c->gnuplot_version, 20)
        == ANISO_SUCCESS) {
        c->gnuplot_ok = 1;
    } else {
        c->gnuplot_ok = 0;
        snprintf(c->gnuplot_msg, sizeof c->gnuplot_msg, "%s", aniso_error_message());
        aniso_error_clear();
    }
}

static int
new_result(rctx *c, const char *name)
{
    c->res = calloc(1, sizeof *c->res);
    if (!c->res)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    snprintf(c->res->name, sizeof c->res->name, "%s", name);
    return ANISO_SUCCESS;
}

/* One sampler's report with the given gnuplot state and prove status. */
static int
report_sampler(const char *spec, const char *dir, const aniso_report_options *o,
               const rctx *shared, const json_t *prove, int in_collection, double base,
               double span, aniso_report_result **out)
{
    rctx *c = calloc(1, sizeof *c);
    int st;
    *out = NULL;
    if (!c)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    c->o = *o;
    c->given = *o;
    resolve(&c->o);
    c->base = base;
    c->span = span;
    c->gnuplot_ok = shared->gnuplot_ok;
    snprintf(c->gnuplot_msg, sizeof c->gnuplot_msg, "%s", shared->gnuplot_msg);
    snprintf(c->gnuplot_version, sizeof c->gnuplot_version, "%s", shared->gnuplot_version);
    snprintf(c->name, sizeof c->name, "%s", spec);
    if ((st = new_result(c, spec)))
        goto fail;
    if ((st = aniso_sampler_alloc(spec, c->o.dim, &c->smp)))
        goto fail;
    c->type = aniso_sampler_get_type(c->smp);
    snprintf(c->kind, sizeof c->kind, "%s", c->type ? "builtin" : "exec");
    if (!c->type)
        aniso_sampler_set_timeout(c->smp, c->o.exec_timeout);
    c->d = aniso_sampler_dim(c->smp);
    c->deterministic = aniso_sampler_is_deterministic(c->smp);
    if (!(c->dir = strdup(dir))) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto fail;
    }
    st = run_report(c, prove, in_collection);
fail:
    if (st) {
        aniso_error_prefix(st, "report of %s", spec);
        aniso_report_result_free(c->res);
        c->res = NULL;
    } else {
        *out = c->res;
    }
    aniso_sampler_free(c->smp);
    rctx_free(c);
    free(c);
    return st;
}

static json_t *
maybe_prove(const aniso_report_options *o)
{
    if (o->no_prove)
        return NULL;
    return prove_status(o->proofs_dir ? o->proofs_dir : default_proofs_dir());
}

int
aniso_report_sampler(const char *spec, const char *dir, const aniso_report_options *o,
                     aniso_report_result **out)
{
    aniso_report_options def;
    rctx shared;
    json_t *prove;
    int st;
    if (!o) {
        aniso_report_options_default(&def);
        o = &def;
    }
    if (!spec || !dir || !out)
        return aniso_error(ANISO_EINVAL, "report: missing argument");
    memset(&shared, 0, sizeof shared);
    check_gnuplot(&shared);
    if (o->progress)
        o->progress(o->progress_ctx, spec, "proofs", 0.0);
    prove = maybe_prove(o);
    st = report_sampler(spec, dir, o, &shared, prove, 0, 0.0, 1.0, out);
    json_decref(prove);
    return st;
}

static int
cmp_sets(const void *a, const void *b)
{
    size_t x = aniso_pointset_n(*(aniso_pointset *const *) a);
    size_t y = aniso_pointset_n(*(aniso_pointset *const *) b);
    return x < y ? -1 : x > y;
}

/* The point files as a sampler for verify, which then judges them by the
 * same rules as `aniso verify --input` (named, as there, by the first
 * file).  The sampler owns copies: the report keeps its own sets. */
static int
input_sampler(rctx *c, const char *name)
{
    aniso_pointset **copies = calloc(c->ninputs, sizeof *copies);
    size_t i, ncopy = 0;
    int st = ANISO_SUCCESS;
    if (!copies)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    for (i = 0; i < c->ninputs && !st; i++)
        if (!(st = aniso_pointset_slice(c->inputs[i], 0,
                                        aniso_pointset_realizations(c->inputs[i]), &copies[i])))
            ncopy++;
    if (!st)
        st = aniso_sampler_alloc_sets(name, copies, ncopy, &c->vsmp);
    if (st)
        for (i = 0; i < ncopy; i++)
            aniso_pointset_free(copies[i]);
    free(copies);
    return st;
}

int
aniso_report_input(const char *const *files, size_t count, const char *dir,
                   const aniso_report_options *o, aniso_report_result **out)
{
    aniso_report_options def;
    rctx *c;
    json_t *prove = NULL;
    size_t i;
    int st = ANISO_SUCCESS;
    const char *base;

    if (!o) {
        aniso_report_options_default(&def);
        o = &def;
    }
    if (!files || !count || !dir || !out)
        return aniso_error(ANISO_EINVAL, "report: give at least one point file");
    *out = NULL;
    c = calloc(1, sizeof *c);
    if (!c)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    c->o = *o;
    c->given = *o;
    resolve(&c->o);
    c->span = 1.0;
    check_gnuplot(c);
    base = strrchr(files[0], '/');
    base = base ? base + 1 : files[0];
    snprintf(c->name, sizeof c->name, "%s%s", base, count > 1 ? " (and more N)" : "");
    snprintf(c->kind, sizeof c->kind, "input");
    if ((st = new_result(c, c->name)))
        goto fail;
    c->inputs = calloc(count, sizeof *c->inputs);
    c->input_names = calloc(count, sizeof *c->input_names);
    if (!c->inputs || !c->input_names) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto fail;
    }
    for (i = 0; i < count; i++) {
        aniso_read_options ro;
        memset(&ro, 0, sizeof ro);
        c->input_names[i] = (char *) files[i];
        if ((st = aniso_pointset_read(files[i], &ro, &c->inputs[c->ninputs])))
            goto fail;
        aniso_pointset_set_source(c->inputs[c->ninputs], base, o->seed);
        c->ninputs++;
    }
    qsort(c->inputs, c->ninputs, sizeof *c->inputs, cmp_sets);
    c->d = aniso_pointset_dim(c->inputs[0]);
    c->deterministic = 1;
    for (i = 0; i < c->ninputs; i++) {
        if (aniso_pointset_dim(c->inputs[i]) != c->d) {
            st = aniso_error(ANISO_EFORMAT, "%s is %zu-D but %s is %zu-D", files[0], c->d,
                             files[i], aniso_pointset_dim(c->inputs[i]));
            goto fail;
        }
        if (i && aniso_pointset_n(c->inputs[i]) == aniso_pointset_n(c->inputs[i - 1])) {
            st = aniso_error(ANISO_EINVAL, "two input files have N = %zu: give one file per N",
                             aniso_pointset_n(c->inputs[i]));
            goto fail;
        }
        if (aniso_pointset_realizations(c->inputs[i]) > 1)
            c->deterministic = 0;
    }
    if ((st = input_sampler(c, files[0])))
        goto fail;
    if (!(c->dir = strdup(dir))) {
        st = aniso_error(ANISO_ENOMEM, "out of memory");
        goto fail;
    }
    if (o->progress)
        o->progress(o->progress_ctx, c->name, "proofs", 0.0);
    prove = maybe_prove(o);
    st = run_report(c, prove, 0);
fail:
    json_decref(prove);
    if (st) {
        aniso_error_prefix(st, "report of %s", c->name);
        aniso_report_result_free(c->res);
    } else {
        *out = c->res;
    }
    for (i = 0; i < c->ninputs; i++)
        aniso_pointset_free(c->inputs[i]);
    free(c->inputs);
    free(c->input_names);
    rctx_free(c);
    free(c);
    return st;
}

/* ---- the comparison page ------------------------------------------------------------------ */

static void
put_thumb(FILE *fp, const json_t *doc, const char *folder, const char *fig, const char *alt)
{
    const json_t *f = fig ? json_object_get(json_object_get(doc, "figures"), fig) : NULL;
    if (!f || !json_is_true(json_object_get(f, "drawn"))) {
        fputs("<span class=\"muted\">(no picture)</span>", fp);
        return;
    }
    fputs("<a href=\"", fp);
    html_esc(fp, folder);
    fputs("/index.html\"><img src=\"", fp);
    html_esc(fp, folder);
    fputs("/", fp);
    html_esc(fp, get_s(f, "png"));
    fputs("\" width=\"180\" alt=\"", fp);
    html_esc(fp, alt);
    fputs("\"></a>", fp);
}

/* Why a sweep's verdict on the comparison page is not PASS: the reason of
 * the claim it shows (same integrand and shear, same verdict, the
 * spectrum's claim first). */
static void
put_sweep_reason(FILE *fp, const json_t *doc, const json_t *sweep)
{
    const char *verdict = get_s(sweep, "verdict"), *integrand = get_s(sweep, "integrand");
    const json_t *v, *best = NULL;
    size_t i;
    if (!verdict || !integrand || strcmp(verdict, "PASS") == 0)
        return;
    json_array_foreach(json_object_get(doc, "verdicts"), i, v) {
        const char *vi = get_s(v, "integrand"), *vv = get_s(v, "verdict");
        if (!vi || !vv || strcmp(vi, integrand) || strcmp(vv, verdict)
            || json_is_true(json_object_get(v, "sheared"))
                   != json_is_true(json_object_get(sweep, "sheared")))
            continue;
        if (!best || (get_s(v, "source") && strcmp(get_s(v, "source"), "verify: spectrum") == 0))
            best = v;
    }
    if (best && get_s(best, "reason")) {
        fputs("<br><span class=\"muted\">", fp);
        html_esc(fp, get_s(best, "reason"));
        fputs("</span>", fp);
    }
}

static void
html_index(FILE *fp, const json_t *sum)
{
    const json_t *rows = json_object_get(sum, "samplers"), *r, *pr = json_object_get(sum, "prove");
    size_t i, j;

    fprintf(fp, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                "<title>aniso: convergence reports of %s</title>\n<style>%s</style>\n"
                "</head>\n<body>\n<header><h1>Convergence reports: %s</h1>\n"
                "<p>Spectra, directional fits, measured and predicted variance, and the verdict "
                "on each convergence-rate claim (Singh &amp; Jarosz 2017). One row per sampler; "
                "click a row's pictures or name for its full report.</p></header>\n<main>\n",
            json_is_true(json_object_get(sum, "all")) ? "all samplers" : "several samplers",
            page_css,
            json_is_true(json_object_get(sum, "all")) ? "all built-in samplers"
                                                      : "several samplers");
    fputs("<p>", fp);
    fputs("aniso ", fp);
    html_esc(fp, get_s(sum, "aniso_version"));
    fputs(" &middot; seed ", fp);
    put_num(fp, get_d(sum, "seed"));
    fputs(" &middot; ", fp);
    html_esc(fp, get_s(sum, "mode"));
    fputs(" sizes &middot; generated ", fp);
    html_esc(fp, get_s(sum, "generated"));
    fputs(" in ", fp);
    put_num(fp, get_d(sum, "seconds"));
    fputs(" s &middot; proofs: ", fp);
    if (json_is_object(pr)) {
        const char *s = get_s(pr, "status");
        put_badge(fp, s && strcmp(s, "pass") == 0 ? "PASS" : s && strcmp(s, "fail") == 0
                                                              ? "FAIL" : "INCONCLUSIVE");
        fputs(" ", fp);
        html_esc(fp, get_s(pr, "message"));
    } else {
        fputs("not run", fp);
    }
    fputs("</p>\n<p>To reproduce: <code>", fp);
    html_esc(fp, get_s(sum, "reproduce"));
    fputs("</code>. Slopes are of log variance against log N (a rate N<sup>−p</sup> has "
          "slope −p), with 95% intervals; the predicted slope comes from the sampler's "
          "measured b<sub>k</sub>, c<sub>k</sub> through the rules of THEORY.md §4.</p>\n", fp);
    fputs("<table><tr><th>sampler</th><th>point set</th><th>spectrum</th>"
          "<th>directional fits (b<sub>k</sub>, c<sub>k</sub>)</th>"
          "<th>variance slopes: measured [95%] vs predicted, and verdict (of the claim from "
          "the measured spectrum)</th></tr>\n", fp);
    json_array_foreach(rows, i, r) {
        const char *folder = get_s(r, "folder");
        const json_t *doc = json_object_get(r, "report"), *x, *y;
        fputs("<tr><td><b><a href=\"", fp);
        html_esc(fp, folder);
        fputs("/index.html\">", fp);
        html_esc(fp, get_s(r, "name"));
        fputs("</a></b>", fp);
        if (!json_is_object(doc)) {
            fputs("<br><span class=\"badge FAIL\">report failed</span></td><td colspan=\"4\">"
                  "<div class=\"missing\">", fp);
            html_esc(fp, get_s(r, "error"));
            fputs("</div></td></tr>\n", fp);
            continue;
        }
        fputs("<br><span class=\"muted\">", fp);
        put_num(fp, get_d(json_object_get(doc, "sampler"), "dim"));
        fputs("-D; ", fp);
        html_esc(fp, get_s(json_object_get(doc, "sampler"), "description"));
        fputs("</span>", fp);
        if (json_array_size(json_object_get(doc, "problems")))
            fprintf(fp, "<br><span class=\"badge INCONCLUSIVE\">%zu problem%s</span>",
                    json_array_size(json_object_get(doc, "problems")),
                    json_array_size(json_object_get(doc, "problems")) == 1 ? "" : "s");
        fputs("</td><td>", fp);
        x = json_object_get(json_object_get(doc, "pointset"), "projections");
        put_thumb(fp, doc, folder, get_s(json_array_get(x, 0), "figure"), "point set");
        fputs("</td><td>", fp);
        x = json_object_get(doc, "spectra");
        put_thumb(fp, doc, folder, get_s(json_array_get(x, 0), "figure"), "expected spectrum");
        fputs("</td><td><table class=\"mini\"><tr><th>direction</th><th>b<sub>k</sub></th>"
              "<th>c<sub>k</sub></th></tr>", fp);
        x = json_object_get(doc, "directions");
        json_array_foreach(x, j, y) {
            char b1[64];
            fputs("<tr><td>", fp);
            html_esc(fp, get_s(y, "label"));
            fputs("</td><td class=\"num\">", fp);
            if (isfinite(get_d(y, "b_k")) && get_d(y, "b_k") < 0) {
                fprintf(fp, "<span class=\"unphysical\" title=\"outside its range (b_k &ge; 0): "
                        "the fit gave %.2f\">n/a</span>", get_d(y, "b_k"));
            } else {
                if (isfinite(get_d(y, "b_k")))
                    snprintf(b1, sizeof b1, "%.2f", get_d(y, "b_k"));
                else
                    snprintf(b1, sizeof b1, "&ndash;");
                fputs(b1, fp);
            }
            fputs("</td><td class=\"num\">", fp);
            if (json_is_true(json_object_get(y, "flat")))
                fputs("<i>flat</i>", fp);
            else if (isfinite(get_d(y, "c_k")) && get_d(y, "c_k") < 0)
                fprintf(fp, "<span class=\"unphysical\" title=\"outside its range (c_k &ge; 0): "
                        "the fit gave %.2f\">n/a</span>", get_d(y, "c_k"));
            else if (isfinite(get_d(y, "c_k"))) {
                snprintf(b1, sizeof b1, "%.2f", get_d(y, "c_k"));
                fputs(b1, fp);
            } else
                fputs("&ndash;", fp);
            fputs("</td></tr>", fp);
        }
        fputs("</table></td><td><table class=\"mini\"><tr><th>integrand</th><th>measured "
              "[95%]</th><th>predicted</th><th></th></tr>", fp);
        x = json_object_get(doc, "variance");
        json_array_foreach(x, j, y) {
            const json_t *th = json_object_get(y, "theory");
            fputs("<tr><td>", fp);
            html_esc(fp, get_s(y, "label") ? get_s(y, "label") : get_s(y, "id"));
            fputs("</td><td class=\"num\">", fp);
            if (get_s(y, "error")) {
                fputs("failed</td><td></td><td></td></tr>", fp);
                continue;
            }
            put_ci(fp, get_d(y, "slope"), get_ci(y, "slope_ci", 0), get_ci(y, "slope_ci", 1));
            fputs("</td><td class=\"num\">", fp);
            if (json_is_true(json_object_get(th, "available"))) {
                html_esc(fp, get_s(th, "text"));
                fputs(" (", fp);
                put_num(fp, get_d(th, "slope"));
                fputs(")", fp);
            } else
                fputs("&ndash;", fp);
            fputs("</td><td>", fp);
            put_badge(fp, get_s(y, "verdict"));
            put_sweep_reason(fp, doc, y);
            fputs("</td></tr>", fp);
        }
        fputs("</table>", fp);
        fputs("</td></tr>\n", fp);
    }
    fputs("</table>\n<footer>Made by aniso ", fp);
    html_esc(fp, get_s(sum, "aniso_version"));
    fputs(". Each sampler's folder holds its page, report.json, and every figure as PNG, SVG, "
          "CSV data and gnuplot script.</footer>\n</main>\n</body>\n</html>\n", fp);
}

int
aniso_report_many(const char *dir, const char *const *specs, size_t n,
                  const aniso_report_options *o, aniso_report_result ***results, size_t *count)
{
    aniso_report_options def;
    size_t i;
    rctx shared;
    json_t *prove, *sum, *rows;
    aniso_report_result **res;
    double t0 = wall_time();
    char when[32], cmd[4096], qd[1024];
    int st, all = specs == NULL;
    const aniso_sampler_type *const *types = aniso_sampler_types();

    if (!o) {
        aniso_report_options_default(&def);
        o = &def;
    }
    if (!dir || !results || !count)
        return aniso_error(ANISO_EINVAL, "report: missing argument");
    *results = NULL;
    *count = 0;
    if (all)
        for (n = 0; types[n]; n++)
            ;
    if (!n)
        return aniso_error(ANISO_EINVAL, "report: no sampler given");
    if ((st = make_dirs(dir)))
        return st;
    res = calloc(n ? n : 1, sizeof *res);
    if (!res)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    memset(&shared, 0, sizeof shared);
    check_gnuplot(&shared);
    if (o->progress)
        o->progress(o->progress_ctx, "all samplers", "proofs", 0.0);
    prove = maybe_prove(o);
    sum = json_object();
    rows = json_array();
    iso_time(when, sizeof when);
    shell_quote(qd, sizeof qd, dir);
    if (all) {
        snprintf(cmd, sizeof cmd, "aniso report --all");
    } else {
        size_t k = (size_t) snprintf(cmd, sizeof cmd, "aniso report");
        for (i = 0; i < n && k < sizeof cmd; i++) {
            char q[1024];
            shell_quote(q, sizeof q, specs[i]);
            k += (size_t) snprintf(cmd + k, sizeof cmd - k, " --sampler %s", q);
        }
    }
    {
        size_t k = strlen(cmd);
        if (k < sizeof cmd)
            snprintf(cmd + k, sizeof cmd - k, " --seed %llu%s -o %s",
                     (unsigned long long) o->seed,
                     o->thorough ? " --thorough" : o->tiny ? " --tiny" : "", qd);
    }
    json_object_set_new(sum, "aniso_version", json_string(PACKAGE_VERSION));
    json_object_set_new(sum, "seed", json_integer((json_int_t) o->seed));
    json_object_set_new(sum, "mode", json_string(o->thorough ? "thorough"
                                                 : o->tiny ? "tiny" : "quick"));
    json_object_set_new(sum, "generated", json_string(when));
    json_object_set_new(sum, "reproduce", json_string(cmd));
    json_object_set_new(sum, "prove", prove ? json_incref(prove) : json_null());
    json_object_set_new(sum, "samplers", rows);
    json_object_set_new(sum, "all", json_boolean(all));

    for (i = 0; i < n; i++) {
        const char *name = all ? types[i]->name : specs[i];
        char *sub = path_join(dir, aniso_report_folder_name(name));
        json_t *row = json_object();
        json_object_set_new(row, "name", json_string(name));
        json_object_set_new(row, "folder", json_string(aniso_report_folder_name(name)));
        if (!sub) {
            json_decref(row);
            st = aniso_error(ANISO_ENOMEM, "out of memory");
            break;
        }
        st = report_sampler(name, sub, o, &shared, prove, 1, (double) i / (double) n,
                            1.0 / (double) n, &res[i]);
        if (st) {
            /* A sampler that cannot be reported is said on the page; the others go on. */
            aniso_report_result *r = calloc(1, sizeof *r);
            const char *m = aniso_error_message();
            json_object_set_new(row, "error", json_string(m[0] ? m : aniso_strerror(st)));
            if (r) {
                snprintf(r->name, sizeof r->name, "%s", name);
                r->problems = 1;
                r->messages = malloc(sizeof *r->messages);
                if (r->messages && !(r->messages[0] = strdup(m[0] ? m : aniso_strerror(st))))
                    r->problems = 0;
                if (!r->messages)
                    r->problems = 0;
            }
            res[i] = r;
            aniso_error_clear();
            st = ANISO_SUCCESS;
        } else {
            char *jp = path_join(sub, "report.json");
            json_error_t je;
            json_t *doc = jp ? json_load_file(jp, 0, &je) : NULL;
            json_object_set_new(row, "report", doc ? doc : json_null());
            if (!doc)
                json_object_set_new(row, "error", json_string("report.json could not be read"));
            free(jp);
        }
        json_array_append_new(rows, row);
        free(sub);
    }
    json_object_set_new(sum, "seconds", jnum(wall_time() - t0));
    if (!st)
        st = write_html_file(dir, "index.html", html_index, sum);
    json_decref(sum);
    json_decref(prove);
    if (st) {
        for (i = 0; i < n; i++)
            aniso_report_result_free(res[i]);
        free(res);
        return st;
    }
    if (o->progress)
        o->progress(o->progress_ctx, "all samplers", "done", 1.0);
    *results = res;
    *count = n;
    return ANISO_SUCCESS;
}

int
aniso_report_all(const char *dir, const aniso_report_options *o, aniso_report_result ***results,
                 size_t *count)
{
    return aniso_report_many(dir, NULL, 0, o, results, count);
}

/* ---- verdicts from the verify module --------------------------------------------------------- */

/* A file-name part from a label: "disk R=1/4 (worst)" -> "disk-R-1-4-worst". */
static void
safe_id(char *buf, size_t size, const char *s)
{
    size_t k = 0;
    int dash = 0;
    for (; *s && k + 1 < size; s++) {
        char ch = *s;
        if ((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || (ch >= 'A' && ch <= 'Z')) {
            buf[k++] = ch;
            dash = 0;
        } else if (ch == '-' && k && !dash) {
            buf[k++] = 'm';  /* a minus sign: keep it distinct */
        } else if (k && !dash) {
            buf[k++] = '-';
            dash = 1;
        }
    }
    while (k && buf[k - 1] == '-')
        k--;
    buf[k] = '\0';
    if (!k)
        snprintf(buf, size, "sweep");
}

static void
verify_progress(void *ctx, const char *sampler, const char *step, double fraction)
{
    rctx *c = ctx;
    char s[160];
    (void) sampler;
    snprintf(s, sizeof s, "verify: %s", step);
    progress(c, s, 0.40 + 0.50 * (fraction < 0 ? 0 : fraction > 1 ? 1 : fraction));
}

static json_t *
verify_direction_json(const aniso_verify_direction *d)
{
    json_t *o = json_object(), *v = json_array(), *ns = json_array();
    size_t i;
    json_object_set_new(o, "label", json_string(d->label));
    json_object_set_new(o, "lattice", json_boolean(d->lattice));
    for (i = 0; i < d->dir_len; i++)
        json_array_append_new(v, json_integer(d->dir[i]));
    json_object_set_new(o, "vector", d->lattice ? v : (json_decref(v), json_null()));
    json_object_set_new(o, "angle", d->lattice ? json_null() : jnum(d->angle));
    json_object_set_new(o, "half_angle", d->lattice ? json_null() : jnum(d->half_angle));
    json_object_set_new(o, "measure", jnum(d->measure));
    for (i = 0; i < d->nsweep; i++)
        json_array_append_new(ns, json_integer((json_int_t) d->n[i]));
    json_object_set_new(o, "n", ns);
    json_object_set_new(o, "b_k", jnum(d->b_k));
    json_object_set_new(o, "b_k_ci", jpair(d->b_k_ci));
    json_object_set_new(o, "rho_k", jnum(d->rho_k));
    json_object_set_new(o, "N_k", jnum(d->N_k));
    json_object_set_new(o, "flat", json_boolean(d->flat));
    json_object_set_new(o, "c_k", jnum(d->c_k));
    json_object_set_new(o, "c_k_ci", jpair(d->c_k_ci));
    json_object_set_new(o, "b_used", jnum(d->b_used));
    json_object_set_new(o, "c_used", jnum(d->c_used));
    return o;
}

/* A rate for the page: the rate module writes inexact exponents as big
 * fractions ("N^-3151013/1685889"); show those as decimals ("N^-1.869"). */
static void
pretty_rate(char *buf, size_t size, const char *text, double slope, double q)
{
    const char *slash = text ? strchr(text, '/') : NULL;
    size_t digits = 0;
    if (slash)
        while (slash[1 + digits] >= '0' && slash[1 + digits] <= '9')
            digits++;
    if (!text || !*text) {
        snprintf(buf, size, "none");
    } else if (digits >= 3 && isfinite(slope)) {
        int qi = isfinite(q) ? (int) q : 0;
        if (qi == 0)
            snprintf(buf, size, "N^%.4g", slope);
        else if (qi == 1)
            snprintf(buf, size, "N^%.4g log N", slope);
        else
            snprintf(buf, size, "N^%.4g (log N)^%d", slope, qi);
    } else {
        snprintf(buf, size, "%s", text);
    }
}

/* One claim of verify as a row of the verdict table. */
static void
verdict_from_claim(const aniso_verify_claim *cl, aniso_report_verdict *v)
{
    memset(v, 0, sizeof *v);
    pretty_rate(v->expected_text, sizeof v->expected_text, cl->rate_text, cl->expected_slope,
                cl->rate.q);
    /* Published rates are checked as upper bounds, spectrum predictions as
     * tight rates: say which. */
    if (isfinite(cl->expected_slope))
        snprintf(v->claim, sizeof v->claim, cl->upper_bound ? "Var[%s] = O(%s)"
                                                            : "Var[%s] ~ %s (tight)",
                 cl->label, v->expected_text);
    else
        snprintf(v->claim, sizeof v->claim, "Var[%s]: no rate predicted", cl->label);
    snprintf(v->integrand, sizeof v->integrand, "%s", cl->integrand);
    snprintf(v->integrand_class, sizeof v->integrand_class, "%s", cl->integrand_class);
    v->sheared = cl->sheared;
    v->shear = cl->sheared ? cl->shear : NAN;
    v->expected_slope = cl->expected_slope;
    v->log_power = cl->rate.q;
    if (isfinite(cl->model_slope))
        snprintf(v->basis, sizeof v->basis, "%s; the measured profiles integrate to slope %.3f "
                 "(%s)", cl->rule, cl->model_slope, cl->model_note);
    else
        snprintf(v->basis, sizeof v->basis, "%s", cl->rule);
    v->measured_slope = cl->slope;
    v->measured_ci[0] = cl->slope_ci[0];
    v->measured_ci[1] = cl->slope_ci[1];
    v->n_min = cl->n_lo;
    v->n_max = cl->n_hi;
    v->tolerance = cl->tolerance;
    v->threshold = INCONCLUSIVE_HALF_WIDTH;
    v->verdict = cl->verdict;
    snprintf(v->reason, sizeof v->reason, "%s", cl->reason);
    snprintf(v->source, sizeof v->source, "verify: %s", cl->source);
}

static void
count_verdict(rctx *c, aniso_verdict v)
{
    c->res->verdicts++;
    if (v == ANISO_VERDICT_PASS)
        c->res->pass++;
    else if (v == ANISO_VERDICT_FAIL)
        c->res->fail++;
    else
        c->res->inconclusive++;
}

/* Variance sweeps, predicted rates and verdicts of a sampler from
 * aniso_verify_sampler(): the verdict table is verify's. */
static int
section_variance_verify(rctx *c)
{
    aniso_verify_options vo;
    aniso_verify_result *r = NULL;
    json_t *arr, *ver, *dirs;
    size_t k, i;
    int st;
    aniso_sampler *s = c->smp ? c->smp : c->vsmp;

    if (!s) {
        problem(c, "verdicts", "no sampler and no point files to verify");
        return ANISO_EINVAL;
    }
    aniso_verify_options_default(&vo);
    vo.n_min = c->o.variance_n_min;
    vo.n_max = c->o.variance_n_max;
    vo.n_ratio = c->o.variance_ratio;
    /* Every run of an exec: sampler is a process: it gets its own (smaller)
     * realisation count; point files are rotated, which is cheap. */
    vo.realizations = c->smp && !c->type ? c->o.exec_realizations : c->o.variance_realizations;
    vo.profile_n_min = c->o.profile_n_min;
    vo.profile_n_max = c->o.profile_n_max;
    vo.profile_ratio = c->o.profile_ratio;
    /* verify's own profile sweep keeps its default realisations (32) in quick
     * mode: its snapped c_k need them; tiny and thorough use the report's. */
    if (c->o.tiny || c->o.thorough)
        vo.profile_realizations = c->o.spectrum_realizations;
    vo.predict_max_n = c->o.predict_max_n;
    vo.seed = c->o.seed;
    vo.confidence = CONFIDENCE;
    vo.tolerance = MODEL_TOLERANCE;
    vo.max_halfwidth = INCONCLUSIVE_HALF_WIDTH;
    vo.progress = verify_progress;
    vo.progress_ctx = c;
    progress(c, "verify", 0.40);
    if ((st = aniso_verify_sampler(s, &vo, &r))) {
        problem_lib(c, "verdicts", "aniso verify", st);
        return st;
    }
    arr = json_array();
    ver = json_array();
    dirs = json_array();
    json_object_set_new(c->doc, "variance", arr);
    json_object_set_new(c->doc, "verdicts", ver);
    json_object_set_new(c->doc, "verify_directions", dirs);
    for (i = 0; i < r->ndirections; i++)
        json_array_append_new(dirs, verify_direction_json(&r->directions[i]));
    for (k = 0; k < r->nsweeps; k++) {
        const aniso_variance_result *vr = r->sweeps[k];
        theory_line tl[3];
        size_t nth = 0;
        const char *cls = NULL, *verdict = NULL;
        char id[96], clsbuf[64];
        json_t *o, *th = json_array();
        for (i = 0; i < r->nclaims; i++) {
            const aniso_verify_claim *cl = &r->claims[i];
            json_t *t;
            if (cl->sweep != (int) k)
                continue;
            cls = cl->integrand_class;
            if (!verdict || strcmp(cl->source, "spectrum") == 0)
                verdict = aniso_verdict_name(cl->verdict);
            if (nth < 3) {
                memset(&tl[nth], 0, sizeof tl[nth]);
                tl[nth].slope = cl->expected_slope;
                tl[nth].q = cl->rate.q;
                pretty_rate(tl[nth].text, sizeof tl[nth].text, cl->rate_text,
                            cl->expected_slope, cl->rate.q);
                snprintf(tl[nth].who, sizeof tl[nth].who, "%s",
                         strcmp(cl->source, "theory") == 0 ? "published" : "spectrum's");
                nth++;
            }
            t = json_object();
            json_object_set_new(t, "source", json_string(cl->source));
            json_object_set_new(t, "available", json_boolean(isfinite(cl->expected_slope)));
            json_object_set_new(t, "slope", jnum(cl->expected_slope));
            json_object_set_new(t, "log_power", json_integer(cl->rate.q));
            {
                char pr[64];
                pretty_rate(pr, sizeof pr, cl->rate_text, cl->expected_slope, cl->rate.q);
                json_object_set_new(t, "text", json_string(isfinite(cl->expected_slope)
                                                               ? pr : cl->reason));
            }
            json_object_set_new(t, "basis", json_string(cl->rule));
            json_object_set_new(t, "model_slope", jnum(cl->model_slope));
            json_array_append_new(th, t);
        }
        safe_id(id, sizeof id, r->sweep_label[k]);
        {
            sweep_spec w;
            memset(&w, 0, sizeof w);
            snprintf(w.id, sizeof w.id, "%s", id);
            snprintf(w.spec, sizeof w.spec, "%s", vr->integrand);
            w.sheared = vr->sheared;
            w.shear = vr->sheared ? vr->shear : NAN;
            o = variance_json(&w, NULL, vr);
        }
        snprintf(clsbuf, sizeof clsbuf, "%s", cls ? cls : "unknown");
        json_object_set_new(o, "integrand", json_string(vr->integrand));
        json_object_set_new(o, "label", json_string(r->sweep_label[k]));
        json_object_set_new(o, "description", json_string(vr->integrand_description));
        json_object_set_new(o, "class", json_string(clsbuf));
        json_object_set_new(o, "theories", th);
        /* The spectrum's claim first: it is what the page calls "theory". */
        {
            json_t *t0 = json_object(), *first = NULL;
            size_t j;
            json_array_foreach(th, j, first)
                if (strcmp(get_s(first, "source"), "spectrum") == 0)
                    break;
            if (!first)
                first = json_array_get(th, 0);
            if (first) {
                json_object_update(t0, first);
            } else {
                json_object_set_new(t0, "available", json_false());
                json_object_set_new(t0, "text", json_string("no claim for this sweep"));
            }
            json_object_set_new(o, "theory", t0);
        }
        json_object_set_new(o, "verdict", jstr(verdict));
        {
            const char *fig = variance_figure(c, id, r->sweep_label[k],
                                              cls ? cls : "unknown class", vr, tl, nth);
            json_object_set_new(o, "figure", jstr(fig));
        }
        json_array_append_new(arr, o);
    }
    for (i = 0; i < r->nclaims; i++) {
        aniso_report_verdict v;
        verdict_from_claim(&r->claims[i], &v);
        verdict_json_add(ver, &v);
        count_verdict(c, v.verdict);
    }
    aniso_verify_result_free(r);
    return ANISO_SUCCESS;
}

/* Every verdict comes from verify (one engine for built-in samplers,
 * exec: samplers and point files); when verify cannot run, the page says
 * why and shows no verdicts rather than a second opinion. */
static void
section_variance(rctx *c)
{
    if (section_variance_verify(c) != ANISO_SUCCESS) {
        json_object_set_new(c->doc, "variance", json_array());
        json_object_set_new(c->doc, "verdicts", json_array());
    }
}
