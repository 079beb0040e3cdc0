/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* test_report.c: gnuplot figures (plot.h) and convergence reports
 * (report.h): files written, figures drawn or honestly not drawn,
 * report.json valid against doc/report-schema.json, every file the page
 * refers to present, a user's point file (judged by verify, the one
 * verdict engine), and folder replacement.  Sizes are tiny so the suite stays fast. */
#include <config.h>

#include <check.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

#include "core/error.h"
#include "report/plot.h"
#include "core/pointset.h"
#include "report/report.h"
#include "report/internal.h"
#include "samplers/sampler.h"

#ifndef TEST_SRCDIR
#define TEST_SRCDIR "."
#endif

/* ---- helpers ------------------------------------------------------------------ */

static char *
tmpdir(void)
{
    const char *base = getenv("TMPDIR");
    char *t = malloc(512);
    snprintf(t, 512, "%.480s/aniso-report-XXXXXX", base && *base ? base : "/tmp");
    ck_assert_ptr_nonnull(mkdtemp(t));
    return t;
}

static int
rm_rf(const char *path)
{
    struct stat sb;
    DIR *d;
    struct dirent *e;
    if (lstat(path, &sb) != 0)
        return 0;
    if (!S_ISDIR(sb.st_mode))
        return unlink(path);
    d = opendir(path);
    if (!d)
        return -1;
    while ((e = readdir(d))) {
        char p[4096];
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        snprintf(p, sizeof p, "%s/%s", path, e->d_name);
        rm_rf(p);
    }
    closedir(d);
    return rmdir(path);
}

static int
exists(const char *dir, const char *name)
{
    char p[8192];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return stat(p, &sb) == 0 && sb.st_size > 0;
}

static char *
slurp(const char *dir, const char *name)
{
    char p[8192];
    FILE *fp;
    long n;
    char *s;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    fp = fopen(p, "rb");
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    n = ftell(fp);
    rewind(fp);
    s = malloc((size_t) n + 1);
    if (fread(s, 1, (size_t) n, fp) != (size_t) n) {
        fclose(fp);
        free(s);
        return NULL;
    }
    s[n] = '\0';
    fclose(fp);
    return s;
}

/* No leftover hidden temporary folders in dir. */
static int
no_temp_left(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int ok = 1;
    if (!d)
        return 0;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp-"))
            ok = 0;
    closedir(d);
    return ok;
}

static void
tiny_options(aniso_report_options *o)
{
    aniso_report_options_default(o);
    o->tiny = 1;
    o->no_prove = 1;
    o->command_line = "test_report";
}

/* ---- a small JSON Schema validator ------------------------------------------------
 * The subset doc/report-schema.json uses: type (a name or a list), const,
 * enum, properties, required, additionalProperties (false or a schema),
 * items, minItems, maxItems, minimum, $ref to "#/$defs/NAME".  Keywords
 * apply only to instances of their type, as in JSON Schema. */

static json_t *schema_root;
static char verr[2400];

static int
type_ok(const json_t *v, const char *t)
{
    if (!strcmp(t, "object")) return json_is_object(v);
    if (!strcmp(t, "array")) return json_is_array(v);
    if (!strcmp(t, "string")) return json_is_string(v);
    if (!strcmp(t, "integer")) return json_is_integer(v);
    if (!strcmp(t, "number")) return json_is_number(v);
    if (!strcmp(t, "boolean")) return json_is_boolean(v);
    if (!strcmp(t, "null")) return json_is_null(v);
    return 0;
}

static int validate(const json_t *v, const json_t *s, const char *path);

static int
vfail(const char *path, const char *msg)
{
    if (!verr[0])
        snprintf(verr, sizeof verr, "%s: %s", path, msg);
    return 0;
}

static int
validate(const json_t *v, const json_t *s, const char *path)
{
    const json_t *k;
    char sub[1024];
    if (!json_is_object(s))
        return vfail(path, "schema is not an object");
    if ((k = json_object_get(s, "$ref"))) {
        const char *ref = json_string_value(k);
        const json_t *target;
        if (!ref || strncmp(ref, "#/$defs/", 8) != 0)
            return vfail(path, "unsupported $ref");
        target = json_object_get(json_object_get(schema_root, "$defs"), ref + 8);
        if (!target)
            return vfail(path, "dangling $ref");
        if (!validate(v, target, path))
            return 0;
    }
    if ((k = json_object_get(s, "type"))) {
        int ok = 0;
        if (json_is_string(k))
            ok = type_ok(v, json_string_value(k));
        else {
            size_t i;
            const json_t *t;
            json_array_foreach(k, i, t)
                ok |= type_ok(v, json_string_value(t));
        }
        if (!ok)
            return vfail(path, "wrong type");
    }
    if ((k = json_object_get(s, "const")) && !json_equal(v, k))
        return vfail(path, "not the constant");
    if ((k = json_object_get(s, "enum"))) {
        size_t i;
        const json_t *e;
        int ok = 0;
        json_array_foreach(k, i, e)
            ok |= json_equal(v, e);
        if (!ok)
            return vfail(path, "not in enum");
    }
    if ((k = json_object_get(s, "minimum")) && json_is_number(v)
        && json_number_value(v) < json_number_value(k))
        return vfail(path, "below minimum");
    if (json_is_object(v)) {
        const json_t *props = json_object_get(s, "properties");
        const json_t *addl = json_object_get(s, "additionalProperties");
        const char *key;
        const json_t *val;
        size_t i;
        const json_t *r;
        json_array_foreach(json_object_get(s, "required"), i, r)
            if (!json_object_get(v, json_string_value(r))) {
                snprintf(sub, sizeof sub, "missing required '%s'", json_string_value(r));
                return vfail(path, sub);
            }
        json_object_foreach((json_t *) v, key, val) {
            const json_t *ps = props ? json_object_get(props, key) : NULL;
            snprintf(sub, sizeof sub, "%s.%s", path, key);
            if (ps) {
                if (!validate(val, ps, sub))
                    return 0;
            } else if (addl) {
                if (json_is_false(addl))
                    return vfail(sub, "property not in the schema");
                if (json_is_object(addl) && !validate(val, addl, sub))
                    return 0;
            }
        }
    }
    if (json_is_array(v)) {
        const json_t *items = json_object_get(s, "items"), *e;
        size_t i;
        if ((k = json_object_get(s, "minItems")) && json_array_size(v) < (size_t) json_integer_value(k))
            return vfail(path, "too few items");
        if ((k = json_object_get(s, "maxItems")) && json_array_size(v) > (size_t) json_integer_value(k))
            return vfail(path, "too many items");
        if (items)
            json_array_foreach(v, i, e) {
                snprintf(sub, sizeof sub, "%s[%zu]", path, i);
                if (!validate(e, items, sub))
                    return 0;
            }
    }
    return 1;
}

/* Validate dir/report.json against the schema; returns 1 and leaves verr
 * empty when valid. */
static int
report_valid(const char *dir)
{
    json_error_t je;
    char path[4096];
    json_t *doc;
    int ok;
    snprintf(path, sizeof path, "%s/../doc/report-schema.json", TEST_SRCDIR);
    schema_root = json_load_file(path, 0, &je);
    ck_assert_msg(schema_root != NULL, "cannot read the schema %s: %s", path, je.text);
    snprintf(path, sizeof path, "%s/report.json", dir);
    doc = json_load_file(path, 0, &je);
    ck_assert_msg(doc != NULL, "report.json does not parse: %s (line %d)", je.text, je.line);
    verr[0] = '\0';
    ok = validate(doc, schema_root, "report");
    json_decref(doc);
    json_decref(schema_root);
    schema_root = NULL;
    return ok;
}

/* Every src="..." and href="..." of dir/page that is a relative file
 * exists (fragments, absolute URLs and data: are not files).  Returns the
 * number checked; *missing gets the first missing one. */
static size_t
check_refs(const char *dir, const char *page, char *missing, size_t size)
{
    char *html = slurp(dir, page), *p;
    size_t n = 0;
    missing[0] = '\0';
    ck_assert_ptr_nonnull(html);
    for (p = html; (p = strstr(p, "=\"")); p += 2) {
        char ref[2048], full[4096];
        const char *attr = p - 3;
        char *end;
        size_t len;
        struct stat sb;
        if (p - html < 4 || !(strncmp(attr, "src", 3) == 0 || strncmp(p - 4, "href", 4) == 0))
            continue;
        end = strchr(p + 2, '"');
        if (!end)
            break;
        len = (size_t) (end - (p + 2));
        if (len == 0 || len >= sizeof ref)
            continue;
        memcpy(ref, p + 2, len);
        ref[len] = '\0';
        if (ref[0] == '#' || strstr(ref, "://") || strncmp(ref, "data:", 5) == 0
            || strncmp(ref, "mailto:", 7) == 0)
            continue;
        ck_assert_msg(strstr(ref, "http") != ref, "the page refers to the network: %s", ref);
        snprintf(full, sizeof full, "%s/%s", dir, ref);
        n++;
        if (stat(full, &sb) != 0 && !missing[0])
            snprintf(missing, size, "%s", ref);
    }
    free(html);
    return n;
}

/* ---- plot ------------------------------------------------------------------------ */

static aniso_plot *
sample_plot(void)
{
    double x[8], y[8], lo[8], hi[8];
    aniso_plot *p = aniso_plot_alloc("A test: N^{-3/2}");
    aniso_plot_series s;
    int i;
    ck_assert_ptr_nonnull(p);
    for (i = 0; i < 8; i++) {
        x[i] = 16.0 * (1 << i);
        y[i] = pow(x[i], -1.5);
        lo[i] = 0.8 * y[i];
        hi[i] = 1.25 * y[i];
    }
    ck_assert_int_eq(aniso_plot_axes(p, "N", 1, "variance", 1), ANISO_SUCCESS);
    ck_assert_int_eq(aniso_plot_column(p, "n", x, 8), ANISO_SUCCESS);
    ck_assert_int_eq(aniso_plot_column(p, "v", y, 8), ANISO_SUCCESS);
    ck_assert_int_eq(aniso_plot_column(p, "lo", lo, 8), ANISO_SUCCESS);
    ck_assert_int_eq(aniso_plot_column(p, "hi", hi, 5), ANISO_SUCCESS);  /* padded with nan */
    memset(&s, 0, sizeof s);
    s.style = ANISO_PLOT_ERRORBARS;
    s.x = "n";
    s.y = "v";
    s.ylow = "lo";
    s.yhigh = "hi";
    s.title = "measured";
    ck_assert_int_eq(aniso_plot_add(p, &s), ANISO_SUCCESS);
    memset(&s, 0, sizeof s);
    s.style = ANISO_PLOT_POWER;
    s.x = "n";
    s.y = "ref";
    s.coef = 2.0;
    s.power = -1.5;
    s.title = "2 N^{-3/2}";
    ck_assert_int_eq(aniso_plot_add(p, &s), ANISO_SUCCESS);
    memset(&s, 0, sizeof s);
    s.style = ANISO_PLOT_VLINE;
    s.value = 100;
    s.title = "knee";
    ck_assert_int_eq(aniso_plot_add(p, &s), ANISO_SUCCESS);
    return p;
}

START_TEST(test_plot_files)
{
    char *d = tmpdir(), *csv, *gp;
    aniso_plot *p = sample_plot();
    aniso_plot_series s;
    ck_assert_int_eq(aniso_plot_write_script(p, d, "fig"), ANISO_SUCCESS);
    csv = slurp(d, "fig.csv");
    gp = slurp(d, "fig.gp");
    ck_assert_ptr_nonnull(csv);
    ck_assert_ptr_nonnull(gp);
    /* header, the reference column with 2 * 16^-1.5, padding */
    ck_assert_msg(strncmp(csv, "n,v,lo,hi,ref\n", 14) == 0, "header: %.40s", csv);
    ck_assert_ptr_nonnull(strstr(csv, ",0.03125\n"));
    ck_assert_ptr_nonnull(strstr(csv, ",nan,"));
    /* the script reads its CSV by relative name, draws both files, starts clean */
    ck_assert_ptr_nonnull(strstr(gp, "\"fig.csv\" using \"n\":\"v\":\"lo\":\"hi\""));
    ck_assert_ptr_nonnull(strstr(gp, "set output \"fig.png\""));
    ck_assert_ptr_nonnull(strstr(gp, "set output \"fig.svg\""));
    ck_assert_ptr_nonnull(strstr(gp, "pngcairo"));
    ck_assert_ptr_nonnull(strstr(gp, "\nreset\n"));
    ck_assert_ptr_nonnull(strstr(gp, "set logscale y 10"));
    free(csv);
    free(gp);
    /* bad inputs are refused with a message */
    ck_assert_int_eq(aniso_plot_column(p, "n", NULL, 0), ANISO_EINVAL);
    ck_assert_int_eq(aniso_plot_column(p, "bad name", NULL, 0), ANISO_EINVAL);
    memset(&s, 0, sizeof s);
    s.style = ANISO_PLOT_LINES;
    s.x = "n";
    s.y = "nothere";
    ck_assert_int_eq(aniso_plot_add(p, &s), ANISO_EINVAL);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "nothere"));
    ck_assert_int_eq(aniso_plot_write_script(p, d, "../escape"), ANISO_EINVAL);
    aniso_plot_free(p);
    rm_rf(d);
    free(d);
}
END_TEST

START_TEST(test_plot_escape)
{
    char *e = aniso_plot_escape("exec:./a_b^c{d}");
    ck_assert_str_eq(e, "exec:./a\\_b\\^c\\{d\\}");
    free(e);
}
END_TEST

START_TEST(test_plot_render)
{
    char *d = tmpdir();
    aniso_plot *p = sample_plot();
    char ver[128];
    if (aniso_plot_gnuplot_check(ver, sizeof ver, 20) != ANISO_SUCCESS) {
        fprintf(stderr, "test_plot_render: gnuplot not available, skipped: %s\n",
                aniso_error_message());
        aniso_plot_free(p);
        rm_rf(d);
        free(d);
        return;
    }
    ck_assert_int_eq(aniso_plot_render(p, d, "fig", 60), ANISO_SUCCESS);
    ck_assert(exists(d, "fig.png"));
    ck_assert(exists(d, "fig.svg"));
    aniso_plot_free(p);
    rm_rf(d);
    free(d);
}
END_TEST

START_TEST(test_plot_batch_failure)
{
    char *d = tmpdir(), path[4096];
    const char *names[3] = { "a", "broken", "c" };
    int ok[3];
    char *msgs[3];
    FILE *fp;
    aniso_plot *p;
    int i;
    if (aniso_plot_gnuplot_check(NULL, 0, 20) != ANISO_SUCCESS) {
        fprintf(stderr, "test_plot_batch_failure: gnuplot not available, skipped\n");
        rm_rf(d);
        free(d);
        return;
    }
    for (i = 0; i < 3; i += 2) {
        p = sample_plot();
        ck_assert_int_eq(aniso_plot_write_script(p, d, names[i]), ANISO_SUCCESS);
        aniso_plot_free(p);
    }
    snprintf(path, sizeof path, "%s/broken.gp", d);
    fp = fopen(path, "w");
    fputs("reset\nset output \"broken.png\"\nplot undefined_function_xyz(x)\n", fp);
    fclose(fp);
    ck_assert_int_eq(aniso_plot_render_batch(d, names, 3, 60, ok, msgs), ANISO_ECHILD);
    ck_assert_int_eq(ok[0], 1);
    ck_assert_int_eq(ok[1], 0);
    ck_assert_int_eq(ok[2], 1);   /* drawn after the failing one */
    ck_assert_ptr_nonnull(msgs[1]);
    ck_assert_ptr_nonnull(strstr(msgs[1], "broken.gp"));
    ck_assert(!exists(d, "broken.png"));
    ck_assert(exists(d, "c.svg"));
    for (i = 0; i < 3; i++)
        free(msgs[i]);
    rm_rf(d);
    free(d);
}
END_TEST

START_TEST(test_plot_no_gnuplot)
{
    char *d = tmpdir();
    aniso_plot *p = sample_plot();
    char *old = getenv("ANISO_GNUPLOT") ? strdup(getenv("ANISO_GNUPLOT")) : NULL;
    setenv("ANISO_GNUPLOT", "/nonexistent/gnuplot", 1);
    ck_assert_int_eq(aniso_plot_render(p, d, "fig", 10), ANISO_ECHILD);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "not found"));
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "gnuplot-nox"));
    ck_assert(exists(d, "fig.csv"));   /* the data and script stay */
    ck_assert(exists(d, "fig.gp"));
    ck_assert(!exists(d, "fig.png"));
    ck_assert_int_eq(aniso_plot_gnuplot_check(NULL, 0, 10), ANISO_ECHILD);
    if (old) {
        setenv("ANISO_GNUPLOT", old, 1);
        free(old);
    } else {
        unsetenv("ANISO_GNUPLOT");
    }
    aniso_plot_free(p);
    rm_rf(d);
    free(d);
}
END_TEST

/* The API equivalent of ANISO_GNUPLOT wins over the variable, and NULL
 * gives the choice back to it. */
START_TEST(test_plot_set_gnuplot)
{
    char *d = tmpdir();
    aniso_plot *p = sample_plot();
    char *old = getenv("ANISO_GNUPLOT") ? strdup(getenv("ANISO_GNUPLOT")) : NULL;
    setenv("ANISO_GNUPLOT", "/nonexistent/from-the-environment", 1);
    aniso_plot_set_gnuplot_program("/nonexistent/set-by-the-program");
    ck_assert_str_eq(aniso_plot_gnuplot_program(), "/nonexistent/set-by-the-program");
    ck_assert_int_eq(aniso_plot_render(p, d, "fig", 10), ANISO_ECHILD);
    ck_assert_int_eq(aniso_plot_gnuplot_check(NULL, 0, 10), ANISO_ECHILD);
    aniso_plot_set_gnuplot_program(NULL);
    ck_assert_str_eq(aniso_plot_gnuplot_program(), "/nonexistent/from-the-environment");
    aniso_plot_set_gnuplot_program("");
    ck_assert_str_eq(aniso_plot_gnuplot_program(), "/nonexistent/from-the-environment");
    if (old) {
        setenv("ANISO_GNUPLOT", old, 1);
        free(old);
    } else {
        unsetenv("ANISO_GNUPLOT");
    }
    aniso_plot_free(p);
    rm_rf(d);
    free(d);
}
END_TEST

/* ---- reports ------------------------------------------------------------------------ */

START_TEST(test_report_sampler)
{
    char *base = tmpdir(), dir[1024], missing[2048];
    aniso_report_options o;
    aniso_report_result *r = NULL;
    json_error_t je;
    json_t *doc;
    char path[4096];
    size_t nref;
    tiny_options(&o);
    snprintf(dir, sizeof dir, "%s/jitter", base);
    ck_assert_msg(aniso_report_sampler("jitter", dir, &o, &r) == ANISO_SUCCESS, "%s",
                  aniso_error_message());
    ck_assert_ptr_nonnull(r);
    ck_assert(exists(dir, "index.html"));
    ck_assert(exists(dir, "report.json"));
    ck_assert_msg(report_valid(dir), "report.json is not valid: %s", verr);
    nref = check_refs(dir, "index.html", missing, sizeof missing);
    ck_assert_msg(!missing[0], "index.html refers to a missing file: %s", missing);
    ck_assert_uint_gt(nref, 20);
    ck_assert(no_temp_left(base));
    /* through the accessors, as a program outside libaniso reads it */
    ck_assert_uint_gt(aniso_report_result_verdicts(r), 0);
    ck_assert_uint_eq(aniso_report_result_verdicts(r),
                      aniso_report_result_count(r, ANISO_VERDICT_PASS)
                          + aniso_report_result_count(r, ANISO_VERDICT_FAIL)
                          + aniso_report_result_count(r, ANISO_VERDICT_INCONCLUSIVE)
                          + aniso_report_result_findings(r));
    ck_assert_uint_eq(aniso_report_result_findings(r),
                      aniso_report_result_count(r, ANISO_VERDICT_THEORY)
                          + aniso_report_result_count(r, ANISO_VERDICT_NOMODEL)
                          + aniso_report_result_count(r, ANISO_VERDICT_PREASYMPTOTIC));
    ck_assert_str_eq(aniso_report_result_name(r), "jitter");
    ck_assert_str_eq(aniso_report_result_dir(r), dir);
    ck_assert_ptr_null(aniso_report_result_problem(r, aniso_report_result_problems(r)));
    /* the numbers are the library's: the spectrum's N and the sweep are there */
    snprintf(path, sizeof path, "%s/report.json", dir);
    doc = json_load_file(path, 0, &je);
    ck_assert_ptr_nonnull(doc);
    ck_assert_str_eq(json_string_value(json_object_get(json_object_get(doc, "sampler"), "name")),
                     "jitter");
    ck_assert_uint_gt(json_array_size(json_object_get(doc, "variance")), 0);
    ck_assert_uint_gt(json_array_size(json_object_get(doc, "directions")), 0);
    ck_assert_str_eq(json_string_value(json_object_get(json_object_get(doc, "provenance"),
                                                       "command")), "test_report");
    /* one run record: the summary the caller prints is report.json's */
    ck_assert_str_eq(json_string_value(json_object_get(json_object_get(doc, "run"), "summary")),
                     aniso_report_result_summary(r));
    ck_assert_str_eq(json_string_value(json_object_get(json_object_get(doc, "run"), "sizes")),
                     "tiny");
    if (aniso_plot_gnuplot_check(NULL, 0, 20) == ANISO_SUCCESS) {
        ck_assert_msg(aniso_report_result_problems(r) == 0, "problems: %s",
                      aniso_report_result_problems(r) ? aniso_report_result_problem(r, 0) : "");
        ck_assert_str_eq(json_string_value(json_object_get(doc, "status")), "complete");
        ck_assert(exists(dir, "spectrum-XY.png"));
        ck_assert(exists(dir, "spectrum-XY.svg"));
    }
    ck_assert(exists(dir, "spectrum-XY.csv"));
    ck_assert(exists(dir, "spectrum-XY.gp"));
    json_decref(doc);
    aniso_report_result_free(r);

    /* A second run replaces the folder (an old file does not survive). */
    {
        char marker[4096];
        FILE *fp;
        snprintf(marker, sizeof marker, "%s/stale-file", dir);
        fp = fopen(marker, "w");
        fputs("x", fp);
        fclose(fp);
        o.no_prove = 1;
        ck_assert_int_eq(aniso_report_sampler("jitter", dir, &o, &r), ANISO_SUCCESS);
        ck_assert(!exists(dir, "stale-file"));
        ck_assert(exists(dir, "index.html"));
        ck_assert(no_temp_left(base));
        aniso_report_result_free(r);
    }
    /* Another sampler may not replace it: refused before anything runs. */
    {
        char owner[256];
        r = NULL;
        ck_assert_int_eq(aniso_report_folder_free_for(dir, "jitter", owner, sizeof owner), 1);
        ck_assert_int_eq(aniso_report_folder_free_for(dir, "random", owner, sizeof owner), 0);
        ck_assert_str_eq(owner, "jitter");
        ck_assert_int_eq(aniso_report_sampler("random", dir, &o, &r), ANISO_EINVAL);
        ck_assert_ptr_null(r);
        ck_assert(strstr(aniso_error_message(), "jitter") != NULL);
        aniso_error_clear();
        ck_assert(exists(dir, "index.html"));
    }
    rm_rf(base);
    free(base);
}
END_TEST

START_TEST(test_report_4d)
{
    char *base = tmpdir(), dir[1024], missing[2048];
    aniso_report_options o;
    aniso_report_result *r = NULL;
    char *html;
    tiny_options(&o);
    snprintf(dir, sizeof dir, "%s/stratified2d", base);
    ck_assert_msg(aniso_report_sampler("stratified2d", dir, &o, &r) == ANISO_SUCCESS, "%s",
                  aniso_error_message());
    ck_assert_msg(report_valid(dir), "report.json is not valid: %s", verr);
    check_refs(dir, "index.html", missing, sizeof missing);
    ck_assert_msg(!missing[0], "index.html refers to a missing file: %s", missing);
    /* the four projections of the supplementary's Fig. 4 */
    ck_assert(exists(dir, "points-XY.csv"));
    ck_assert(exists(dir, "points-UV.csv"));
    ck_assert(exists(dir, "points-XU.csv"));
    ck_assert(exists(dir, "points-YV.csv"));
    html = slurp(dir, "index.html");
    ck_assert_ptr_nonnull(strstr(html, "sheared"));
    free(html);
    aniso_report_result_free(r);
    rm_rf(base);
    free(base);
}
END_TEST

START_TEST(test_report_input)
{
    char *base = tmpdir(), dir[1024], missing[2048], f1[1024], f2[1024];
    const char *files[2];
    aniso_sampler *s;
    aniso_pointset *ps;
    aniso_report_options o;
    aniso_report_result *r = NULL;
    json_error_t je;
    json_t *doc, *v;
    char path[4096];
    size_t i;

    /* A user's point files: 4 realisations of jitter at N = 64 and 256. */
    ck_assert_int_eq(aniso_sampler_alloc("jitter", 2, &s), ANISO_SUCCESS);
    snprintf(f1, sizeof f1, "%s/mine-64.txt", base);
    snprintf(f2, sizeof f2, "%s/mine-256.txt", base);
    ck_assert_int_eq(aniso_sampler_generate(s, 256, 4, 7, &ps), ANISO_SUCCESS);
    ck_assert_int_eq(aniso_pointset_write(ps, f2), ANISO_SUCCESS);
    aniso_pointset_free(ps);
    ck_assert_int_eq(aniso_sampler_generate(s, 64, 4, 7, &ps), ANISO_SUCCESS);
    ck_assert_int_eq(aniso_pointset_write(ps, f1), ANISO_SUCCESS);
    aniso_pointset_free(ps);
    aniso_sampler_free(s);
    files[0] = f2;  /* any order */
    files[1] = f1;

    tiny_options(&o);
    snprintf(dir, sizeof dir, "%s/report-mine", base);
    ck_assert_msg(aniso_report_input(files, 2, dir, &o, &r) == ANISO_SUCCESS, "%s",
                  aniso_error_message());
    ck_assert_msg(report_valid(dir), "report.json is not valid: %s", verr);
    check_refs(dir, "index.html", missing, sizeof missing);
    ck_assert_msg(!missing[0], "index.html refers to a missing file: %s", missing);
    snprintf(path, sizeof path, "%s/report.json", dir);
    doc = json_load_file(path, 0, &je);
    ck_assert_ptr_nonnull(doc);
    ck_assert_str_eq(json_string_value(json_object_get(json_object_get(doc, "sampler"), "kind")),
                     "input");
    ck_assert_uint_eq(json_array_size(json_object_get(json_object_get(doc, "sampler"),
                                                      "inputs")), 2);
    /* the sweep has exactly the files' N values */
    v = json_array_get(json_object_get(doc, "variance"), 0);
    ck_assert_ptr_nonnull(v);
    ck_assert_uint_eq(json_array_size(json_object_get(v, "points")), 2);
    ck_assert_int_eq(json_integer_value(json_object_get(json_array_get(json_object_get(v, "points"),
                                                                       0), "n")), 64);
    for (i = 0; i < json_array_size(json_object_get(doc, "verdicts")); i++) {
        json_t *row = json_array_get(json_object_get(doc, "verdicts"), i);
        /* one verdict engine: point files are judged by verify too */
        ck_assert_int_eq(strncmp(json_string_value(json_object_get(row, "source")),
                                 "verify: ", 8), 0);
    }
    json_decref(doc);
    aniso_report_result_free(r);

    /* A file that cannot be read is an error, and leaves no folder. */
    files[0] = "/nonexistent/points.txt";
    snprintf(dir, sizeof dir, "%s/report-none", base);
    ck_assert_int_ne(aniso_report_input(files, 1, dir, &o, &r), ANISO_SUCCESS);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "/nonexistent/points.txt"));
    ck_assert(access(dir, F_OK) != 0);
    ck_assert(no_temp_left(base));
    rm_rf(base);
    free(base);
}
END_TEST

START_TEST(test_report_without_gnuplot)
{
    char *base = tmpdir(), dir[1024], missing[2048];
    aniso_report_options o;
    aniso_report_result *r = NULL;
    char *html, *old = getenv("ANISO_GNUPLOT") ? strdup(getenv("ANISO_GNUPLOT")) : NULL;
    json_error_t je;
    json_t *doc;
    char path[4096];

    setenv("ANISO_GNUPLOT", "/nonexistent/gnuplot", 1);
    tiny_options(&o);
    snprintf(dir, sizeof dir, "%s/random", base);
    ck_assert_int_eq(aniso_report_sampler("random", dir, &o, &r), ANISO_SUCCESS);
    /* said in the result, in the JSON and on the page; everything else written */
    ck_assert_uint_gt(aniso_report_result_problems(r), 0);
    ck_assert_ptr_nonnull(
        strstr(aniso_report_result_problem(r, aniso_report_result_problems(r) - 1), "gnuplot"));
    ck_assert_msg(report_valid(dir), "report.json is not valid: %s", verr);
    snprintf(path, sizeof path, "%s/report.json", dir);
    doc = json_load_file(path, 0, &je);
    ck_assert_str_eq(json_string_value(json_object_get(doc, "status")), "incomplete");
    ck_assert(json_is_null(json_object_get(json_object_get(doc, "provenance"), "gnuplot")));
    ck_assert_uint_gt(json_array_size(json_object_get(doc, "verdicts")), 0);
    html = slurp(dir, "index.html");
    {
        /* At a glance, every verdict that is not a PASS says why: its
         * reason appears once there and once in the Verdicts table. */
        size_t i, nonpass = 0;
        for (i = 0; i < json_array_size(json_object_get(doc, "verdicts")); i++) {
            json_t *row = json_array_get(json_object_get(doc, "verdicts"), i);
            const char *why = json_string_value(json_object_get(row, "reason"));
            const char *p;
            size_t seen = 0;
            if (strcmp(json_string_value(json_object_get(row, "verdict")), "PASS") == 0
                || strpbrk(why, "<>&\""))
                continue;
            nonpass++;
            for (p = html; (p = strstr(p, why)); p++)
                seen++;
            ck_assert_msg(seen >= 2, "reason '%s' shown %zu times", why, seen);
        }
        /* tiny sizes: the intervals are too wide for a PASS */
        ck_assert_uint_gt(nonpass, 0);
    }
    {
        /* A fitted b_k or c_k below 0 is outside its physical range: each
         * one in the direction tables is flagged, none shown as a plain
         * measurement (so the flags on the page match the JSON's count). */
        static const char *const tables[2] = { "directions", "verify_directions" };
        static const char *const keys[2] = { "b_k", "c_k" };
        size_t t, i, k, negative = 0, flagged = 0;
        const char *p;
        for (t = 0; t < 2; t++)
            for (i = 0; i < json_array_size(json_object_get(doc, tables[t])); i++)
                for (k = 0; k < 2; k++) {
                    json_t *x = json_object_get(json_array_get(json_object_get(doc, tables[t]),
                                                               i), keys[k]);
                    negative += json_is_number(x) && json_number_value(x) < 0;
                }
        for (p = html; (p = strstr(p, "outside its range")); p++)
            flagged++;
        ck_assert_uint_eq(flagged, negative);
    }
    json_decref(doc);
    ck_assert_ptr_nonnull(strstr(html, "Figure not drawn"));
    ck_assert_ptr_nonnull(strstr(html, "gnuplot-nox"));
    ck_assert_ptr_null(strstr(html, "<img"));   /* no broken pictures */
    free(html);
    check_refs(dir, "index.html", missing, sizeof missing);
    ck_assert_msg(!missing[0], "index.html refers to a missing file: %s", missing);
    ck_assert(exists(dir, "spectrum-XY.gp"));
    if (old) {
        setenv("ANISO_GNUPLOT", old, 1);
        free(old);
    } else {
        unsetenv("ANISO_GNUPLOT");
    }
    aniso_report_result_free(r);
    rm_rf(base);
    free(base);
}
END_TEST

START_TEST(test_report_bad_sampler)
{
    char *base = tmpdir(), dir[1024];
    aniso_report_options o;
    aniso_report_result *r = NULL;
    tiny_options(&o);
    snprintf(dir, sizeof dir, "%s/nosuch", base);
    ck_assert_int_eq(aniso_report_sampler("no-such-sampler", dir, &o, &r), ANISO_EINVAL);
    ck_assert_ptr_null(r);
    ck_assert(access(dir, F_OK) != 0);
    ck_assert(no_temp_left(base));
    rm_rf(base);
    free(base);
}
END_TEST

START_TEST(test_report_prove_status)
{
    char *base = tmpdir(), dir[1024], proofs[1024], path[4096];
    aniso_report_options o;
    aniso_report_result *r = NULL;
    json_error_t je;
    json_t *doc, *pr;
    FILE *fp;
    snprintf(proofs, sizeof proofs, "%s/proofs", base);
    mkdir(proofs, 0777);
    snprintf(path, sizeof path, "%s/square.claim", proofs);
    fp = fopen(path, "w");
    /* min(x, 2) = x on [0, 1]: min has no Taylor model (expr_tmodel.c
     * would certify the plain polynomial identity), so the step is
     * sampled */
    fputs("# (x + 1)^2 expanded\nidentity square: (x + 1)^2 = x^2 + 2*min(x, 2) + 1\n"
          "    for x in [0, 1]\n", fp);
    fclose(fp);
    tiny_options(&o);
    o.no_prove = 0;
    o.proofs_dir = proofs;
    snprintf(dir, sizeof dir, "%s/random", base);
    ck_assert_int_eq(aniso_report_sampler("random", dir, &o, &r), ANISO_SUCCESS);
    ck_assert_msg(report_valid(dir), "report.json is not valid: %s", verr);
    snprintf(path, sizeof path, "%s/report.json", dir);
    doc = json_load_file(path, 0, &je);
    pr = json_object_get(doc, "prove");
    ck_assert_str_eq(json_string_value(json_object_get(pr, "status")), "pass");
    ck_assert_int_eq(json_integer_value(json_object_get(pr, "steps")), 1);
    /* the row carries its verdict word and kind: an identity over a real
     * range with min in it (no Taylor model) is sampled, CHECKED, never shown as PROVED */
    {
        const json_t *row = json_array_get(json_object_get(pr, "results"), 0);
        ck_assert_str_eq(json_string_value(json_object_get(row, "verdict")), "CHECKED");
        ck_assert_msg(strstr(json_string_value(json_object_get(row, "kind")), "sampled"),
                      "kind %s", json_string_value(json_object_get(row, "kind")));
    }
    json_decref(doc);
    aniso_report_result_free(r);
    rm_rf(base);
    free(base);
}
END_TEST

START_TEST(test_folder_name)
{
    ck_assert_str_eq(aniso_report_folder_name("jitter"), "jitter");
    ck_assert_str_eq(aniso_report_folder_name("exec:./my sampler {n}"), "exec-.-my-sampler-n");
    ck_assert_str_eq(aniso_report_folder_name("../../etc"), "etc");
    ck_assert_str_eq(aniso_report_folder_name(""), "report");
}
END_TEST

/* The default titles (report.h): an exec: program's base name, the
 * script's behind an interpreter; point files' common stem, their folder's
 * name when the stem is too short. */
START_TEST(test_default_name)
{
    char b[256];
    const char *mine[] = { "d/mine-16.txt", "d/mine-64.txt", "d/mine-1024.txt" };
    const char *nn[] = { "data/sobol/n00016.txt", "data/sobol/n00064.txt" };
    const char *one[] = { "a/pts.csv" };
    aniso_report_default_name("jitter", NULL, 0, b, sizeof b);
    ck_assert_str_eq(b, "jitter");
    aniso_report_default_name("exec:./bin/my-sampler {n} {seed}", NULL, 0, b, sizeof b);
    ck_assert_str_eq(b, "my-sampler");
    aniso_report_default_name("exec:python3 -u dir/mine.py {n} {seed} {realization}", NULL, 0,
                              b, sizeof b);
    ck_assert_str_eq(b, "mine");
    aniso_report_default_name("exec:env PYTHONHASHSEED=0 python3 'a b/x.py' {n}", NULL, 0, b,
                              sizeof b);
    ck_assert_str_eq(b, "x");
    aniso_report_default_name("exec:sh", NULL, 0, b, sizeof b);
    ck_assert_str_eq(b, "sh");
    aniso_report_default_name(NULL, mine, 3, b, sizeof b);
    ck_assert_str_eq(b, "mine");
    aniso_report_default_name(NULL, nn, 2, b, sizeof b);
    ck_assert_str_eq(b, "sobol");
    aniso_report_default_name(NULL, one, 1, b, sizeof b);
    ck_assert_str_eq(b, "pts");
}
END_TEST


/* ---- a report as bytes (report/ship.c, used under MPI) ----------------------------- */

static void
put_file(const char *dir, const char *name, const char *text, size_t n)
{
    char p[8192];
    FILE *f;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    ck_assert_ptr_nonnull(f = fopen(p, "wb"));
    ck_assert_uint_eq(fwrite(text, 1, n, f), n);
    ck_assert_int_eq(fclose(f), 0);
}

/* Entries of dir (0 when it does not exist). */
static size_t
count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    size_t n = 0;
    if (!d)
        return 0;
    while ((e = readdir(d)))
        n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    closedir(d);
    return n;
}

/* Report options with another layout stamp (doc/api.md, ABI) are refused
 * before anything is made: no folder, no result. */
START_TEST(test_report_layout_stamp)
{
    aniso_report_options o;
    aniso_report_result *r = NULL, **all = NULL;
    size_t n = 0;
    char *base = tmpdir(), dir[1024];
    const char *files[1] = { "none.txt" };
    aniso_report_options_default(&o);
    ck_assert(o.layout == aniso_report_layout());
    o.layout ^= 2;
    snprintf(dir, sizeof dir, "%s/refused", base);
    ck_assert_int_eq(aniso_report_sampler("jitter", dir, &o, &r), ANISO_EINVAL);
    ck_assert_ptr_nonnull(strstr(aniso_error_message(), "another layout of report/report.h"));
    ck_assert_int_eq(aniso_report_input(files, 1, dir, &o, &r), ANISO_EINVAL);
    ck_assert_int_eq(aniso_report_all(dir, &o, &all, &n), ANISO_EINVAL);
    ck_assert_ptr_null(r);
    ck_assert_ptr_null(all);
    ck_assert_uint_eq(count_entries(base), 0);
    rm_rf(base);
    free(base);
}
END_TEST

START_TEST(test_ship)
{
    char *t = tmpdir(), src[600], dst[600], *msg = NULL, *page;
    static const char bin[] = { 'P', 'N', 'G', 0, 1, 2, (char) 255 };
    aniso_report_result r, *out = NULL;
    char *messages[2] = { "first problem", "second" };
    void *buf = NULL;
    size_t len = 0, cut;
    int status = 1, st;

    snprintf(src, sizeof src, "%s/built", t);
    snprintf(dst, sizeof dst, "%s/out/jitter", t);
    ck_assert_int_eq(mkdir(src, 0777), 0);
    put_file(src, "index.html", "<html>page</html>\n", 18);
    put_file(src, "fig.png", bin, sizeof bin);
    put_file(src, "empty.csv", "", 0);
    memset(&r, 0, sizeof r);
    snprintf(r.name, sizeof r.name, "jitter");
    r.problems = 2;
    r.messages = messages;
    r.verdicts = 7;
    r.pass = 4;
    r.fail = 1;
    r.inconclusive = 2;
    r.seconds = 1.25;
    ck_assert_int_eq(aniso_rpt_ship_pack(0, NULL, src, &r, &buf, &len), 0);

    /* every truncation is refused, and leaves nothing at dst or beside it */
    for (cut = 0; cut < len; cut++) {
        st = aniso_rpt_ship_unpack(buf, cut, dst, &status, &msg, &out);
        ck_assert_msg(st == ANISO_EFORMAT, "cut at %zu of %zu: status %d", cut, len, st);
        ck_assert_ptr_null(out);
        ck_assert_ptr_null(msg);
    }
    ck_assert_uint_eq(count_entries(dst), 0);
    {
        char parent[700];
        snprintf(parent, sizeof parent, "%s/out", t);
        ck_assert_uint_eq(count_entries(parent), 0);
    }
    /* a name that is not a plain file name: "fig.png" becomes "fig/png" */
    {
        unsigned char *bad = malloc(len);
        size_t at;
        memcpy(bad, buf, len);
        for (at = 0; at + 7 <= len && memcmp(bad + at, "fig.png", 7); at++)
            ;
        ck_assert_uint_lt(at + 7, len + 1);
        bad[at + 3] = '/';
        st = aniso_rpt_ship_unpack(bad, len, dst, &status, &msg, &out);
        ck_assert_int_eq(st, ANISO_EFORMAT);
        ck_assert_ptr_nonnull(strstr(aniso_error_message(), "plain name"));
        ck_assert_uint_eq(count_entries(dst), 0);
        free(bad);
    }
    /* the whole buffer: the same files, bytes and result */
    ck_assert_int_eq(aniso_rpt_ship_unpack(buf, len, dst, &status, &msg, &out), 0);
    ck_assert_int_eq(status, 0);
    ck_assert_ptr_nonnull(out);
    ck_assert_str_eq(out->name, "jitter");
    ck_assert_str_eq(out->dir, dst);
    ck_assert_uint_eq(out->problems, 2);
    ck_assert_str_eq(out->messages[0], "first problem");
    ck_assert_str_eq(out->messages[1], "second");
    ck_assert_uint_eq(out->verdicts, 7);
    ck_assert_uint_eq(out->pass, 4);
    ck_assert_uint_eq(out->fail, 1);
    ck_assert_uint_eq(out->inconclusive, 2);
    ck_assert(out->seconds == 1.25);
    ck_assert_uint_eq(count_entries(dst), 3);
    page = slurp(dst, "index.html");
    ck_assert_str_eq(page, "<html>page</html>\n");
    free(page);
    {
        char p[800], got[16];
        FILE *f;
        snprintf(p, sizeof p, "%s/fig.png", dst);
        ck_assert_ptr_nonnull(f = fopen(p, "rb"));
        ck_assert_uint_eq(fread(got, 1, sizeof got, f), sizeof bin);
        fclose(f);
        ck_assert(memcmp(got, bin, sizeof bin) == 0);
    }
    aniso_report_result_free(out);
    out = NULL;
    free(buf);

    /* a report that failed travels as its status and message alone */
    ck_assert_int_eq(aniso_rpt_ship_pack(ANISO_ECHILD, "exec:x: exited with status 3", NULL, NULL,
                                         &buf, &len), 0);
    ck_assert_int_eq(aniso_rpt_ship_unpack(buf, len, dst, &status, &msg, &out), 0);
    ck_assert_int_eq(status, ANISO_ECHILD);
    ck_assert_str_eq(msg, "exec:x: exited with status 3");
    ck_assert_ptr_null(out);
    free(msg);
    free(buf);
    rm_rf(t);
    free(t);
}
END_TEST

static Suite *
report_suite(void)
{
    Suite *s = suite_create("report");
    TCase *tp = tcase_create("plot"), *tr = tcase_create("report");
    tcase_add_test(tp, test_plot_files);
    tcase_add_test(tp, test_plot_escape);
    tcase_add_test(tp, test_plot_render);
    tcase_add_test(tp, test_plot_batch_failure);
    tcase_add_test(tp, test_plot_no_gnuplot);
    tcase_add_test(tp, test_plot_set_gnuplot);
    tcase_add_test(tr, test_folder_name);
    tcase_add_test(tr, test_default_name);
    tcase_add_test(tr, test_ship);
    tcase_add_test(tr, test_report_layout_stamp);
    tcase_add_test(tr, test_report_sampler);
    tcase_add_test(tr, test_report_4d);
    tcase_add_test(tr, test_report_input);
    tcase_add_test(tr, test_report_without_gnuplot);
    tcase_add_test(tr, test_report_bad_sampler);
    tcase_add_test(tr, test_report_prove_status);
    tcase_set_timeout(tr, 600);
    suite_add_tcase(s, tp);
    suite_add_tcase(s, tr);
    return s;
}

#include "testutil.h"

int
main(void)
{
    return aniso_test_run(report_suite());
}
