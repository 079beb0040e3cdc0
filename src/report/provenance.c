/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report/provenance.c: where a report comes from: the header of report.json
 * (version, seed, sizes, the command that reproduces it) and the `aniso
 * prove` status. */
#include <config.h>

#ifndef _GNU_SOURCE
#define _GNU_SOURCE 1
#endif

#include <dirent.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "internal.h"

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
json_t *
aniso_rpt_prove_status(const char *dir)
{
    json_t *o = json_object(), *rows = json_array();
    DIR *d;
    struct dirent *e;
    char **files = NULL;
    size_t nf = 0, cap = 0, i, steps = 0, failed = 0, errors = 0, proved = 0;
    aniso_prove_table *t = NULL;
    double t0 = aniso_numeric_seconds();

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
        files[nf] = aniso_rpt_path_join(dir, e->d_name);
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
            json_object_set_new(r, "verdict", jstr(aniso_prove_verdict_name(pr->verdict)));
            json_object_set_new(r, "kind", jstr(pr->kind));
            json_object_set_new(r, "note", jstr(pr->note));
            json_array_append_new(rows, r);
            steps++;
            failed += !pr->pass;
            proved += pr->verdict == ANISO_PROVE_PROVED;
        }
    }
    json_object_set_new(o, "files", json_integer((json_int_t) nf));
    json_object_set_new(o, "steps", json_integer((json_int_t) steps));
    json_object_set_new(o, "failed", json_integer((json_int_t) failed));
    json_object_set_new(o, "errors", json_integer((json_int_t) errors));
    json_object_set_new(o, "seconds", jnum(aniso_numeric_seconds() - t0));
    if (!nf) {
        json_object_set_new(o, "status", json_string("unavailable"));
        json_object_set_new(o, "message", json_string("no .claim files in the proofs folder"));
    } else {
        char m[200];
        json_object_set_new(o, "status", json_string(failed || errors ? "fail" : "pass"));
        snprintf(m, sizeof m, "%zu step%s in %zu file%s: %zu PROVED (certified), %zu CHECKED "
                 "(numerical evidence), %zu failed or undecided, %zu file%s malformed",
                 steps, steps == 1 ? "" : "s", nf, nf == 1 ? "" : "s", proved,
                 steps - proved - failed, failed, errors, errors == 1 ? "" : "s");
        json_object_set_new(o, "message", json_string(m));
    }
out:
    aniso_prove_table_free(t);
    for (i = 0; i < nf; i++)
        free(files[i]);
    free(files);
    return o;
}

const char *
aniso_rpt_default_proofs_dir(void)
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

/* 'word' quoted for a POSIX shell when it needs it. */
void
aniso_rpt_shell_quote(char *buf, size_t size, const char *s)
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

void
aniso_rpt_iso_time(char *buf, size_t size)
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

/* Every option of the run record beyond the source, as `aniso report`
 * options, appended to cmd: the title, dimension, seed, sizes (the
 * preset too: a --sizes quick page must say so), the N rule, the user's
 * claims and the proofs' choice. */
static void
append_run_flags(const rctx *c, char *cmd, size_t size)
{
    char q[1024];
    size_t k = strlen(cmd), i;
#define ADD(...) do { if (k < size) k += (size_t) snprintf(cmd + k, size - k, __VA_ARGS__); } while (0)
    if (c->given.name && c->given.name[0]) {
        aniso_rpt_shell_quote(q, sizeof q, c->given.name);
        ADD(" --name %s", q);
    }
    if (c->o.dim)
        ADD(" --dim %zu", c->o.dim);
    ADD(" --seed %llu", (unsigned long long) c->o.seed);
    if (c->o.thorough || c->o.tiny)
        ADD(" --%s", aniso_rpt_sizes_label(&c->o));
    else if (c->o.sizes != ANISO_SIZES_DEFAULT)
        ADD(" --sizes %s", aniso_rpt_sizes_label(&c->o));
    if (c->given.n_rule_text) {
        aniso_rpt_shell_quote(q, sizeof q, c->given.n_rule_text);
        ADD(" --n-rule %s", q);
        for (i = 0; i < c->given.n_count; i++)
            ADD("%s%zu", i ? "," : " --n ", c->given.n_list[i]);
    }
    for (i = 0; i < c->given.nuser_claims; i++) {
        aniso_rpt_shell_quote(q, sizeof q, c->given.user_claims[i].text);
        ADD(" --claim %s", q);
    }
    if (c->given.budget > 0.0)
        ADD(" --budget %g", c->given.budget);
    if (c->given.no_prove)
        ADD(" --no-prove");
    else if (c->given.proofs_dir) {
        aniso_rpt_shell_quote(q, sizeof q, c->given.proofs_dir);
        ADD(" --proofs %s", q);
    }
#undef ADD
}

void
aniso_rpt_build_header(rctx *c)
{
    json_t *pv = json_object(), *sm = json_object(), *st = json_object(), *in = json_array();
    char cmd[4096], q[1024], when[32], qd[1024];
    size_t i;

    aniso_rpt_iso_time(when, sizeof when);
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
        aniso_rpt_shell_quote(q, sizeof q, c->source);
    else if (c->smp)
        aniso_rpt_shell_quote(q, sizeof q, aniso_sampler_name(c->smp));
    {
        char *parent = NULL, *base = NULL;
        if (aniso_rpt_split_dir(c->dir, &parent, &base) == ANISO_SUCCESS) {
            aniso_rpt_shell_quote(qd, sizeof qd, parent);
            free(parent);
            free(base);
        } else {
            aniso_error_clear();
            snprintf(qd, sizeof qd, ".");
        }
    }
    if (c->smp) {
        snprintf(cmd, sizeof cmd, "aniso report --sampler %s", q);
    } else {
        size_t k = (size_t) snprintf(cmd, sizeof cmd, "aniso report");
        for (i = 0; i < c->ninputs && k < sizeof cmd; i++) {
            aniso_rpt_shell_quote(q, sizeof q, c->input_names[i]);
            k += (size_t) snprintf(cmd + k, sizeof cmd - k, " --input %s", q);
        }
    }
    append_run_flags(c, cmd, sizeof cmd);
    {
        size_t k = strlen(cmd);
        if (k < sizeof cmd)
            snprintf(cmd + k, sizeof cmd - k, " -o %s", qd);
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
    json_object_set_new(pv, "mode", json_string(aniso_rpt_sizes_label(&c->o)));
    json_object_set_new(pv, "normalisation", json_string(ANISO_SPECTRUM_NORMALISATION));
    json_object_set_new(pv, "seconds", json_null());

    json_object_set_new(sm, "name", json_string(c->name));
    json_object_set_new(sm, "source", json_string(c->source));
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
    {
        /* The verdicts' thresholds are verify's rules (the report runs
         * verify with aniso_verdict_rules_default): stated from there. */
        aniso_verdict_rules rules;
        aniso_verdict_rules_default(&rules);
        json_object_set_new(st, "confidence", jnum(rules.confidence));
        json_object_set_new(st, "model_tolerance", jnum(rules.margin));
        json_object_set_new(st, "inconclusive_half_width", jnum(rules.max_halfwidth));
    }
}
