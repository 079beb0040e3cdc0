/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report/report.c: per-sampler convergence reports and the comparison page
 * (see report.h): the public entry points and the flow of one report. */
#include <config.h>

#ifndef _GNU_SOURCE
#define _GNU_SOURCE 1
#endif

#include <unistd.h>

#include "../core/sched.h"
#include "../core/lock.h"
#include "internal.h"

void
aniso_rpt_progress(rctx *c, const char *step, double frac)
{
    if (c->o.progress)
        c->o.progress(c->o.progress_ctx, c->name, step, c->base + c->span * frac);
}

void
aniso_rpt_problem(rctx *c, const char *section, const char *fmtstr, ...)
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
void
aniso_rpt_problem_lib(rctx *c, const char *section, const char *what, int status)
{
    const char *m = aniso_error_message();
    aniso_rpt_problem(c, section, "%s: %s", what, m[0] ? m : aniso_strerror(status));
    aniso_error_clear();
}

const char *
aniso_rpt_sizes_label(const aniso_report_options *o)
{
    if (o->thorough)
        return "thorough";
    if (o->tiny)
        return "tiny";
    return aniso_variance_sizes_name((aniso_sizes) o->sizes);
}

void
aniso_rpt_record_run(rctx *c)
{
    json_t *ver = json_object_get(c->doc, "verdicts"), *sorted = json_array(), *x;
    json_t *run = json_object(), *counts;
    aniso_report_result *r = c->res;
    size_t i, k, nuser = 0;
    int pass;

    /* The user's claims first (the page and report.json keep this order). */
    for (pass = 0; pass < 2; pass++)
        json_array_foreach(ver, i, x) {
            const char *src = get_s(x, "source");
            int user = src && strcmp(src, "verify: user") == 0;
            if (user == !pass) {
                json_array_append(sorted, x);
                nuser += user;
            }
        }
    if (json_is_array(ver))
        json_object_set(c->doc, "verdicts", sorted);
    r->verdicts = r->pass = r->fail = r->inconclusive = r->findings = 0;
    r->theory = r->nomodel = r->preasymptotic = 0;
    json_array_foreach(sorted, i, x) {
        const char *v = get_s(x, "verdict");
        r->verdicts++;
        if (v && strcmp(v, "PASS") == 0)
            r->pass++;
        else if (v && strcmp(v, "FAIL") == 0)
            r->fail++;
        else if (v && strcmp(v, "THEORY") == 0)
            r->theory++;
        else if (v && strcmp(v, "NOMODEL") == 0)
            r->nomodel++;
        else if (v && strcmp(v, "PREASYMPTOTIC") == 0)
            r->preasymptotic++;
        else
            r->inconclusive++;
    }
    json_decref(sorted);
    r->findings = r->theory + r->nomodel + r->preasymptotic;
    k = (size_t) snprintf(r->summary, sizeof r->summary, "%zu PASS, %zu FAIL, %zu INCONCLUSIVE",
                          r->pass, r->fail, r->inconclusive);
    if (r->theory && k < sizeof r->summary)
        k += (size_t) snprintf(r->summary + k, sizeof r->summary - k, ", %zu THEORY", r->theory);
    if (r->nomodel && k < sizeof r->summary)
        k += (size_t) snprintf(r->summary + k, sizeof r->summary - k, ", %zu NOMODEL",
                               r->nomodel);
    if (r->preasymptotic && k < sizeof r->summary)
        snprintf(r->summary + k, sizeof r->summary - k, ", %zu PREASYMPTOTIC",
                 r->preasymptotic);
    counts = json_pack("{sI sI sI sI sI sI sI}", "claims", (json_int_t) r->verdicts, "pass",
                       (json_int_t) r->pass, "fail", (json_int_t) r->fail, "inconclusive",
                       (json_int_t) r->inconclusive, "theory", (json_int_t) r->theory,
                       "nomodel", (json_int_t) r->nomodel, "preasymptotic",
                       (json_int_t) r->preasymptotic);
    json_object_set_new(run, "sizes", json_string(aniso_rpt_sizes_label(&c->o)));
    json_object_set(run, "reproduce",
                    json_object_get(json_object_get(c->doc, "provenance"), "reproduce"));
    json_object_set_new(run, "counts", counts);
    json_object_set_new(run, "summary", json_string(r->summary));
    json_object_set_new(run, "user_claims", json_integer((json_int_t) nuser));
    json_object_set_new(c->doc, "run", run);
}

void
aniso_report_options_init(aniso_report_options *o, uint64_t layout)
{
    memset(o, 0, sizeof *o);
    o->layout = layout;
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
    if (!o->tiny && !t) {
        /* The verdicts at verify's own sizes (no weaker sizes for the
         * report): the preset fills what the user did not give. */
        aniso_verify_options vs;
        aniso_verify_options_default(&vs);
        aniso_verify_options_sizes(&vs, (aniso_sizes) o->sizes);
        if (o->profile_n_min && o->profile_n_max && !o->verify_profile_n_min) {
            o->verify_profile_n_min = o->profile_n_min;
            o->verify_profile_n_max = o->profile_n_max;
        }
        DEF(variance_n_min, vs.n_min, vs.n_min);
        DEF(variance_n_max, vs.n_max, vs.n_max);
        DEF(variance_realizations, vs.realizations, vs.realizations);
        DEF(predict_max_n, vs.predict_max_n, vs.predict_max_n);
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

/* The accessors of the opaque result (report.h): a NULL r reads as an
 * empty result, so a caller's error path needs no test. */
const char *
aniso_report_result_name(const aniso_report_result *r)
{
    return r ? r->name : "";
}

const char *
aniso_report_result_dir(const aniso_report_result *r)
{
    return r && r->dir ? r->dir : "";
}

const char *
aniso_report_result_index(const aniso_report_result *r)
{
    return r && r->index ? r->index : "";
}

size_t
aniso_report_result_problems(const aniso_report_result *r)
{
    return r ? r->problems : 0;
}

const char *
aniso_report_result_problem(const aniso_report_result *r, size_t i)
{
    return r && i < r->problems ? r->messages[i] : NULL;
}

size_t
aniso_report_result_count(const aniso_report_result *r, aniso_verdict v)
{
    if (!r)
        return 0;
    switch (v) {
    case ANISO_VERDICT_PASS: return r->pass;
    case ANISO_VERDICT_FAIL: return r->fail;
    case ANISO_VERDICT_INCONCLUSIVE: return r->inconclusive;
    case ANISO_VERDICT_THEORY: return r->theory;
    case ANISO_VERDICT_NOMODEL: return r->nomodel;
    case ANISO_VERDICT_PREASYMPTOTIC: return r->preasymptotic;
    }
    return 0;
}

size_t
aniso_report_result_verdicts(const aniso_report_result *r)
{
    return r ? r->verdicts : 0;
}

size_t
aniso_report_result_findings(const aniso_report_result *r)
{
    return r ? r->findings : 0;
}

const char *
aniso_report_result_summary(const aniso_report_result *r)
{
    return r ? r->summary : "";
}

double
aniso_report_result_seconds(const aniso_report_result *r)
{
    return r ? r->seconds : 0.0;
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
        aniso_rpt_remove_tree(c->tmp);
        free(c->tmp);
    }
    if (c->tmp_lock > 0)
        close(c->tmp_lock);
    free(c->dir);
    json_decref(c->doc);
}

/* The whole report of one source into c->dir.  c has its source, name,
 * kind, dir, resolved options, result and progress range set. */
static int
run_report(rctx *c, const json_t *prove, int in_collection)
{
    double t0 = aniso_numeric_seconds();
    size_t i;
    int st;

    c->doc = json_object();
    c->figures = json_object();
    c->problems = json_array();
    if (!c->doc || !c->figures || !c->problems)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    if ((st = c->ship ? aniso_rpt_make_private_dir(&c->tmp, &c->tmp_lock)
                      : aniso_rpt_make_temp_dir(c->dir, &c->tmp, &c->tmp_lock)))
        return st;
    aniso_rpt_progress(c, "starting", 0.0);

    /* The N values of the fits; the spectra and the scan use the one nearest
     * spectrum_n so that profiles and pictures agree. */
    c->npn = aniso_rpt_n_sweep(c, c->o.profile_n_min, c->o.profile_n_max, c->o.profile_ratio, c->pn, MAX_N);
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
    aniso_rpt_build_header(c);
    if (in_collection)
        json_object_set_new(c->doc, "in_collection", json_true());
    if (!c->npn)
        aniso_rpt_problem(c, "profiles", "no valid N in %zu..%zu", c->o.profile_n_min, c->o.profile_n_max);

    aniso_rpt_choose_directions(c);
    aniso_rpt_progress(c, "point set", 0.01);
    aniso_rpt_section_pointset(c);
    aniso_rpt_section_spectra(c);
    aniso_rpt_section_profiles(c);
    aniso_rpt_section_floor(c);
    aniso_rpt_section_scan(c);
    aniso_rpt_section_measures(c);
    aniso_rpt_section_variance(c);
    aniso_rpt_record_run(c);
    json_object_set_new(c->doc, "prove", prove ? json_deep_copy(prove) : json_null());
    aniso_rpt_progress(c, "figures", 0.92);
    aniso_rpt_draw_figures(c);
    json_object_set_new(json_object_get(c->doc, "provenance"), "spectrum_path",
                        c->spectrum_path[0] ? json_string(c->spectrum_path) : json_null());
    if (c->res->problems)
        json_object_set_new(c->doc, "status", json_string("incomplete"));
    json_object_set_new(json_object_get(c->doc, "provenance"), "seconds",
                        jnum(aniso_numeric_seconds() - t0));
    aniso_rpt_progress(c, "page", 0.98);
    if ((st = aniso_rpt_write_json_file(c->tmp, "report.json", c->doc))
        || (st = aniso_rpt_write_html_file(c->tmp, "index.html", aniso_rpt_html_sampler, c->doc)))
        return st;
    if (c->ship) { /* packed by report_sampler, then removed with c */
        c->res->seconds = aniso_numeric_seconds() - t0;
        return ANISO_SUCCESS;
    }
    if ((st = aniso_rpt_install_dir(c->tmp, c->dir)))
        return st;
    free(c->tmp);
    c->tmp = NULL;
    c->res->dir = strdup(c->dir);
    c->res->index = aniso_rpt_path_join(c->dir, "index.html");
    c->res->seconds = aniso_numeric_seconds() - t0;
    aniso_rpt_progress(c, "done", 1.0);
    return ANISO_SUCCESS;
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

/* The user's N rule (o->n_rule_text, with o->n_list for "list") on s. */
static int
apply_n_rule(aniso_sampler *s, const aniso_report_options *o)
{
    aniso_n_rule rule;
    int st;
    if (!o->n_rule_text)
        return ANISO_SUCCESS;
    if ((st = aniso_sampler_n_rule_parse(o->n_rule_text, &rule)))
        return st;
    if (rule == ANISO_N_LIST)
        return o->n_count ? aniso_sampler_set_n_list(s, o->n_list, o->n_count)
                          : aniso_error(ANISO_EINVAL, "--n-rule list needs the N list");
    return aniso_sampler_set_n_rule(s, rule);
}

/* One sampler's report with the given gnuplot state and prove status,
 * installed at dir, its result to *out; or, with packed, built in a
 * private folder (locked while it lives) and packed with its result into
 * *packed, *packed_len (report/ship.c) for rank 0 to install at dir, and
 * the folder removed (out unused). */
static int
report_sampler(const char *spec, const char *dir, const aniso_report_options *o,
               const rctx *shared, const json_t *prove, int in_collection, double base,
               double span, void **packed, size_t *packed_len, aniso_report_result **out)
{
    rctx *c = calloc(1, sizeof *c);
    int st;
    if (out)
        *out = NULL;
    if (!c)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    c->o = *o;
    c->given = *o;
    resolve(&c->o);
    c->base = base;
    c->span = span;
    c->ship = packed != NULL;
    c->gnuplot_ok = shared->gnuplot_ok;
    snprintf(c->gnuplot_msg, sizeof c->gnuplot_msg, "%s", shared->gnuplot_msg);
    snprintf(c->gnuplot_version, sizeof c->gnuplot_version, "%s", shared->gnuplot_version);
    if (o->name && o->name[0])
        snprintf(c->name, sizeof c->name, "%s", o->name);
    else
        aniso_report_default_name(spec, NULL, 0, c->name, sizeof c->name);
    snprintf(c->source, sizeof c->source, "%s", spec);
    if ((st = new_result(c, c->name)))
        goto fail;
    if ((st = aniso_sampler_alloc(spec, c->o.dim, &c->smp)))
        goto fail;
    if ((st = apply_n_rule(c->smp, o)))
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
    if (!st && packed)
        st = aniso_rpt_ship_pack(0, NULL, c->tmp, c->res, packed, packed_len);
fail:
    if (st || packed) {
        if (st)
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
    return aniso_rpt_prove_status(o->proofs_dir ? o->proofs_dir : aniso_rpt_default_proofs_dir());
}

int
aniso_report_sampler(const char *spec, const char *dir, const aniso_report_options *o,
                     aniso_report_result **out)
{
    aniso_report_options def;
    rctx shared;
    json_t *prove;
    char owner[1024];
    int st;
    if (!o) {
        aniso_report_options_default(&def);
        o = &def;
    }
    if (aniso_layout_check(o->layout, aniso_report_layout(), "report/report.h", "report"))
        return ANISO_EINVAL;
    if (!spec || !dir || !out)
        return aniso_error(ANISO_EINVAL, "report: missing argument");
    if (!aniso_report_folder_free_for(dir, spec, owner, sizeof owner))
        return aniso_error(ANISO_EINVAL, "%s holds the report of %s, not of %s: give --name "
                           "or another -o", dir, owner, spec);
    memset(&shared, 0, sizeof shared);
    aniso_rpt_check_gnuplot(&shared);
    if (o->progress)
        o->progress(o->progress_ctx, spec, "proofs", 0.0);
    prove = maybe_prove(o);
    st = report_sampler(spec, dir, o, &shared, prove, 0, 0.0, 1.0, NULL, NULL, out);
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
    char owner[1024];

    if (!o) {
        aniso_report_options_default(&def);
        o = &def;
    }
    if (aniso_layout_check(o->layout, aniso_report_layout(), "report/report.h", "report"))
        return ANISO_EINVAL;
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
    aniso_rpt_check_gnuplot(c);
    base = strrchr(files[0], '/');
    base = base ? base + 1 : files[0];
    if (o->name && o->name[0])
        snprintf(c->name, sizeof c->name, "%s", o->name);
    else
        aniso_report_default_name(NULL, files, count, c->name, sizeof c->name);
    {
        size_t k = 0;
        for (i = 0; i < count && k < sizeof c->source; i++)
            k += (size_t) snprintf(c->source + k, sizeof c->source - k, "%s%s", i ? " " : "",
                                   files[i]);
    }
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
    if (!aniso_report_folder_free_for(dir, c->source, owner, sizeof owner)) {
        st = aniso_error(ANISO_EINVAL, "%s holds the report of %s, not of %s: give --name or "
                         "another -o", dir, owner, c->source);
        goto fail;
    }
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
    if ((st = input_sampler(c, files[0])) || (st = apply_n_rule(c->vsmp, o)))
        goto fail;
    {
        /* The files hold what they hold (as for `aniso verify --input`):
         * without -r the variance takes the fewest realisations any N has;
         * -r asking for more is refused with the count. */
        size_t R = aniso_sampler_max_realizations(c->vsmp);
        if (R > 1 && R < c->o.variance_realizations) {
            if (o->variance_realizations) {
                st = aniso_error(ANISO_EINVAL, "-r %zu: the point files hold only %zu "
                                 "realisations at some N: give -r %zu or fewer, or more files",
                                 o->variance_realizations, R, R);
                goto fail;
            }
            c->o.variance_realizations = R;
        }
        /* the spectra and profiles use every set the files hold (the
         * report's own sections read them all; verify's profile sweep too) */
        if (R > 1)
            c->o.spectrum_realizations = R;
    }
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

/* The samplers of one aniso_report_many call, reported on the threads. */
typedef struct {
    const char *dir;
    const char *const *names;
    char (*titles)[256];          /* each sampler's title; its folder is named after it */
    const aniso_report_options *o;
    const rctx *shared;
    const json_t *prove;
    size_t n;
    aniso_report_result **res;
    aniso_report_progress_fn progress; /* the caller's, called one at a time */
    void *progress_ctx;
} many_ctx;

/* One sampler's status block: plain data, as the scheduler wants. */
typedef struct {
    int status;
    char msg[1024];
} sampler_status;

/* The caller's progress callback need not be thread-safe: the reports
 * running side by side take turns calling it. */
static void
serial_progress(void *ctx, const char *sampler, const char *step, double fraction)
{
    /* A mutex, not `omp critical`: it must lock without OpenMP too.  The
     * one lock held across a caller's function, on purpose: the callback
     * must not start a report itself. */
    static aniso_lock progress_lock = ANISO_LOCK_INIT;
    const many_ctx *m = ctx;
    aniso_lock_acquire(&progress_lock);
    m->progress(m->progress_ctx, sampler, step, fraction);
    aniso_lock_release(&progress_lock);
}

static int
sampler_item(void *ctx, size_t i, void *result)
{
    const many_ctx *m = ctx;
    sampler_status *b = result;
    aniso_report_options o = *m->o;
    char *sub = aniso_rpt_path_join(m->dir, aniso_report_folder_name(m->titles[i]));

    o.name = m->titles[i];
    if (o.progress) {
        o.progress = serial_progress;
        o.progress_ctx = (void *) m;
    }
    if (!sub)
        b->status = aniso_error(ANISO_ENOMEM, "out of memory");
    else
        b->status = report_sampler(m->names[i], sub, &o, m->shared, m->prove, 1,
                                   (double) i / (double) m->n, 1.0 / (double) m->n, NULL,
                                   NULL, &m->res[i]);
    if (b->status)
        snprintf(b->msg, sizeof b->msg, "%s", aniso_error_message());
    free(sub);
    /* A sampler that cannot be reported is said on the page, not a failed item. */
    return ANISO_SUCCESS;
}

/* Under MPI, sampler i's whole report as one item of
 * aniso_sched_run_bytes: built by whichever rank takes it in a private
 * folder, packed with its result (report/ship.c) and the folder removed.
 * A sampler that cannot be reported travels as its status and message,
 * as sampler_item's block does. */
static int
report_bytes_item(void *ctx, size_t i, void **buf, size_t *len)
{
    const many_ctx *m = ctx;
    aniso_report_options o = *m->o;
    char *sub = aniso_rpt_path_join(m->dir, aniso_report_folder_name(m->titles[i]));
    int st;

    o.name = m->titles[i];
    if (o.progress) {
        o.progress = serial_progress;
        o.progress_ctx = (void *) m;
    }
    /* sub: where the folder lands, which its page's provenance names */
    aniso_sched_write_private(1);
    st = !sub ? aniso_error(ANISO_ENOMEM, "out of memory")
              : report_sampler(m->names[i], sub, &o, m->shared, m->prove, 1,
                               (double) i / (double) m->n, 1.0 / (double) m->n, buf, len, NULL);
    aniso_sched_write_private(0);
    free(sub);
    return st ? aniso_rpt_ship_pack(st, aniso_error_message(), NULL, NULL, buf, len)
              : ANISO_SUCCESS;
}

/* Estimated costs of the reports for the scheduler, which hands the
 * costliest out first: higher dimensions first, then the random samplers
 * (several realisations per N) before the deterministic ones, as verify
 * orders whole samplers.  A sampler that cannot be made costs nothing
 * (its report fails at once). */
static double *
report_costs(const many_ctx *m)
{
    double *cost = calloc(m->n, sizeof *cost);
    aniso_report_options o = *m->o;
    aniso_sampler *s;
    size_t i;

    if (!cost)
        return NULL;
    resolve(&o);
    for (i = 0; i < m->n; i++)
        if (!aniso_sampler_alloc(m->names[i], o.dim, &s)) {
            cost[i] = 2.0 * (double) aniso_sampler_dim(s) + !aniso_sampler_is_deterministic(s);
            aniso_sampler_free(s);
        }
    aniso_error_clear();
    return cost;
}

/* The reports over the ranks (report_bytes_item), then each written into
 * place by rank 0 and its result unpacked on every rank, in order.  The
 * same bits as one process: each report is the one its own item makes,
 * whoever runs it. */
static int
run_samplers_over_ranks(many_ctx *m, int *status, char **msgs)
{
    void **bufs = calloc(m->n, sizeof *bufs);
    size_t *lens = calloc(m->n, sizeof *lens), i;
    double *cost = report_costs(m);
    int st, rst;

    /* A rank short of these few bytes returns before the collectives; its
     * ENOMEM is its own, and aniso_sched_finalize ends the others. */
    if (!bufs || !lens || !cost) {
        free(bufs);
        free(lens);
        free(cost);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    st = aniso_sched_run_bytes(m->n, report_bytes_item, m, cost, bufs, lens);
    for (i = 0; i < m->n && !st; i++) {
        char *sub = aniso_rpt_path_join(m->dir, aniso_report_folder_name(m->titles[i]));
        if (!sub)
            st = aniso_error(ANISO_ENOMEM, "out of memory");
        else if ((rst = aniso_rpt_ship_unpack(bufs[i], lens[i], sub, &status[i], &msgs[i],
                                              &m->res[i]))) {
            /* the root's disk: said on the summary page, as a report of
             * one process that cannot write its folder */
            aniso_error_prefix(rst, "report of %s", m->names[i]);
            status[i] = rst;
            if (!(msgs[i] = strdup(aniso_error_message())))
                st = aniso_error(ANISO_ENOMEM, "out of memory");
        }
        free(sub);
    }
    for (i = 0; i < m->n; i++)
        free(bufs[i]);
    free(bufs);
    free(lens);
    free(cost);
    return st;
}

/* Report every sampler, each in its own folder; (*status)[i] and
 * (*msgs)[i] (malloc'ed, NULL on success) say how sampler i went.  The
 * samplers run side by side on the threads, each report's own work
 * serially inside it: a whole report is the natural unit (its verify,
 * spectra and figures), and the reports do not share state.  Under MPI
 * the whole reports are the ranks' items too (run_samplers_over_ranks):
 * a report's result holds pointers and its files are the root's, so each
 * travels packed as bytes. */
static int
run_samplers(many_ctx *m, int **status, char ***msgs)
{
    sampler_status *blocks = NULL;
    size_t i;
    int st = ANISO_SUCCESS;

    *status = calloc(m->n, sizeof **status);
    *msgs = calloc(m->n, sizeof **msgs);
    if (!*status || !*msgs)
        return aniso_error(ANISO_ENOMEM, "out of memory");
    m->progress = m->o->progress;
    m->progress_ctx = m->o->progress_ctx;
    if (m->n > 1 && aniso_sched_size() == 1 && !aniso_sched_in_item()) {
        if (!(blocks = calloc(m->n, sizeof *blocks)))
            return aniso_error(ANISO_ENOMEM, "out of memory");
        st = aniso_sched_run(m->n, sizeof *blocks, sampler_item, m, blocks);
        for (i = 0; i < m->n && !st; i++) {
            (*status)[i] = blocks[i].status;
            if (blocks[i].status && !((*msgs)[i] = strdup(blocks[i].msg)))
                st = aniso_error(ANISO_ENOMEM, "out of memory");
        }
        free(blocks);
        return st;
    }
    if (m->n > 1 && aniso_sched_size() > 1 && !aniso_sched_in_item())
        return run_samplers_over_ranks(m, *status, *msgs);
    for (i = 0; i < m->n && !st; i++) {
        sampler_status b;
        memset(&b, 0, sizeof b);
        st = sampler_item(m, i, &b);
        (*status)[i] = b.status;
        if (b.status && !((*msgs)[i] = strdup(b.msg)))
            st = aniso_error(ANISO_ENOMEM, "out of memory");
    }
    return st;
}

/* The summary page's header fields: version, seed, mode, date, the
 * command that reproduces the run, the proofs; rows are added later. */
static void
summary_header(json_t *sum, const char *dir, const char *const *specs, size_t n, int all,
               const aniso_report_options *o, const json_t *prove, json_t *rows)
{
    char when[32], cmd[4096], qd[1024];
    size_t i, k;

    aniso_rpt_iso_time(when, sizeof when);
    aniso_rpt_shell_quote(qd, sizeof qd, dir);
    if (all) {
        snprintf(cmd, sizeof cmd, "aniso report --all");
    } else {
        k = (size_t) snprintf(cmd, sizeof cmd, "aniso report");
        for (i = 0; i < n && k < sizeof cmd; i++) {
            char q[1024];
            aniso_rpt_shell_quote(q, sizeof q, specs[i]);
            k += (size_t) snprintf(cmd + k, sizeof cmd - k, " --sampler %s", q);
        }
    }
    k = strlen(cmd);
    for (i = 0; !all && o->names && i < n && k < sizeof cmd; i++) {
        char q[1024];
        aniso_rpt_shell_quote(q, sizeof q, o->names[i] ? o->names[i] : "");
        k += (size_t) snprintf(cmd + k, sizeof cmd - k, " --name %s", q);
    }
    if (k < sizeof cmd)
        snprintf(cmd + k, sizeof cmd - k, " --seed %llu%s%s -o %s", (unsigned long long) o->seed,
                 o->thorough || o->tiny || o->sizes ? (o->thorough || o->tiny ? " --" : " --sizes ")
                                                    : "",
                 o->thorough || o->tiny || o->sizes ? aniso_rpt_sizes_label(o) : "", qd);
    json_object_set_new(sum, "aniso_version", json_string(PACKAGE_VERSION));
    json_object_set_new(sum, "seed", json_integer((json_int_t) o->seed));
    json_object_set_new(sum, "mode", json_string(aniso_rpt_sizes_label(o)));
    json_object_set_new(sum, "generated", json_string(when));
    json_object_set_new(sum, "reproduce", json_string(cmd));
    json_object_set_new(sum, "prove", prove ? json_incref((json_t *) prove) : json_null());
    json_object_set_new(sum, "samplers", rows);
    json_object_set_new(sum, "all", json_boolean(all));
}

/* Sampler name's row of the summary: its report.json, or the error that
 * stopped it (status st, message msg), in which case res[i] becomes a
 * result that says so. */
static int
summary_row(json_t *rows, const char *dir, const char *name, const char *title, int st,
            const char *msg, aniso_report_result **res)
{
    char *sub = aniso_rpt_path_join(dir, aniso_report_folder_name(title));
    json_t *row = json_object();

    json_object_set_new(row, "name", json_string(title));
    json_object_set_new(row, "source", json_string(name));
    json_object_set_new(row, "folder", json_string(aniso_report_folder_name(title)));
    if (!sub) {
        json_decref(row);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    if (st) {
        /* A sampler that cannot be reported is said on the page; the others go on. */
        aniso_report_result *r = calloc(1, sizeof *r);
        const char *m = msg && msg[0] ? msg : aniso_strerror(st);
        json_object_set_new(row, "error", json_string(m));
        if (r) {
            snprintf(r->name, sizeof r->name, "%s", title);
            r->problems = 1;
            r->messages = malloc(sizeof *r->messages);
            if (r->messages && !(r->messages[0] = strdup(m)))
                r->problems = 0;
            if (!r->messages)
                r->problems = 0;
        }
        *res = r;
    } else {
        char *jp = aniso_rpt_path_join(sub, "report.json");
        json_error_t je;
        json_t *doc = jp ? json_load_file(jp, 0, &je) : NULL;
        json_object_set_new(row, "report", doc ? doc : json_null());
        if (!doc)
            json_object_set_new(row, "error", json_string("report.json could not be read"));
        free(jp);
    }
    json_array_append_new(rows, row);
    free(sub);
    return ANISO_SUCCESS;
}

/* Each sampler's title (o->names, or its default name) into titles; two
 * samplers whose folders would be one are refused, naming both, and so is
 * a folder holding another source's report: nothing is overwritten. */
static int
many_titles(const char *dir, const char *const *names, size_t n, const aniso_report_options *o,
            char (*titles)[256])
{
    size_t i, j;
    char folder[80], owner[1024];
    for (i = 0; i < n; i++) {
        if (o->names && o->names[i] && o->names[i][0])
            snprintf(titles[i], sizeof titles[i], "%s", o->names[i]);
        else
            aniso_report_default_name(names[i], NULL, 0, titles[i], sizeof titles[i]);
    }
    for (i = 0; i < n; i++) {
        snprintf(folder, sizeof folder, "%s", aniso_report_folder_name(titles[i]));
        for (j = 0; j < i; j++)
            if (strcmp(folder, aniso_report_folder_name(titles[j])) == 0)
                return aniso_error(ANISO_EINVAL, "%s and %s would both be reported in folder "
                                   "%s/: give each its own --name", names[j], names[i], folder);
        {
            char *sub = aniso_rpt_path_join(dir, folder);
            int ok = sub && aniso_report_folder_free_for(sub, names[i], owner, sizeof owner);
            free(sub);
            if (!ok)
                return aniso_error(ANISO_EINVAL, "%s/%s holds the report of %s, not of %s: "
                                   "give --name or another -o", dir, folder, owner, names[i]);
        }
    }
    return ANISO_SUCCESS;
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
    double t0 = aniso_numeric_seconds();
    int st, all = specs == NULL, *status = NULL;
    const aniso_sampler_type *const *types = aniso_sampler_types();
    const char **names = NULL;
    char **msgs = NULL, (*titles)[256] = NULL;
    many_ctx many;

    if (!o) {
        aniso_report_options_default(&def);
        o = &def;
    }
    if (aniso_layout_check(o->layout, aniso_report_layout(), "report/report.h", "report"))
        return ANISO_EINVAL;
    if (!dir || !results || !count)
        return aniso_error(ANISO_EINVAL, "report: missing argument");
    *results = NULL;
    *count = 0;
    if (all)
        for (n = 0; types[n]; n++)
            ;
    if (!n)
        return aniso_error(ANISO_EINVAL, "report: no sampler given");
    if ((st = aniso_rpt_make_dirs(dir)))
        return st;
    res = calloc(n ? n : 1, sizeof *res);
    names = calloc(n, sizeof *names);
    titles = calloc(n, sizeof *titles);
    if (!res || !names || !titles) {
        free(res);
        free(names);
        free(titles);
        return aniso_error(ANISO_ENOMEM, "out of memory");
    }
    memset(&shared, 0, sizeof shared);
    aniso_rpt_check_gnuplot(&shared);
    if (o->progress)
        o->progress(o->progress_ctx, "all samplers", "proofs", 0.0);
    prove = maybe_prove(o);
    sum = json_object();
    rows = json_array();
    summary_header(sum, dir, specs, n, all, o, prove, rows);

    memset(&many, 0, sizeof many);
    many.dir = dir;
    many.names = names;
    many.o = o;
    many.shared = &shared;
    many.prove = prove;
    many.n = n;
    many.res = res;
    for (i = 0; i < n; i++)
        names[i] = all ? types[i]->name : specs[i];
    many.titles = titles;
    if ((st = many_titles(dir, names, n, o, titles)))
        goto fail;
    if ((st = run_samplers(&many, &status, &msgs)))
        goto fail;
    for (i = 0; i < n && !st; i++)
        st = summary_row(rows, dir, names[i], titles[i], status[i], msgs[i], &res[i]);
    if (!st)
        aniso_rpt_comparison(sum, dir, &shared, o);
    json_object_set_new(sum, "seconds", jnum(aniso_numeric_seconds() - t0));
    if (!st)
        st = aniso_rpt_write_html_file(dir, "index.html", aniso_rpt_html_index, sum);
fail:
    json_decref(sum);
    json_decref(prove);
    if (msgs)
        for (i = 0; i < n; i++)
            free(msgs[i]);
    free(msgs);
    free(status);
    free(names);
    free(titles);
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
