/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report/render.c: index.html of a report and of a collection, rendered from
 * report.json alone (one function per section), so every number on a page is
 * in the JSON. */
#include <config.h>

#ifndef _GNU_SOURCE
#define _GNU_SOURCE 1
#endif

#include "internal.h"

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
const char *
aniso_rpt_esc(char *buf, size_t size, const char *s)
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
    ".CHECKED{background:#2e86c1}"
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

/* The page head and the banner with the verdict counts. */
static void
html_head(FILE *fp, const json_t *doc)
{
    const json_t *sm = json_object_get(doc, "sampler");
    const json_t *pv = json_object_get(doc, "provenance");
    const json_t *pb = json_object_get(doc, "problems");
    const json_t *ver = json_object_get(doc, "verdicts");
    const char *name = get_s(json_object_get(doc, "sampler"), "name");
    const json_t *x;
    size_t i;
    size_t npass = 0, nfail = 0, ninc = 0, nfind = 0;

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
    /* The counts of the run record (report.json's `run`), the same that
     * `aniso report` prints: findings by name, never folded into
     * INCONCLUSIVE. */
    {
        const json_t *cn = json_object_get(json_object_get(doc, "run"), "counts");
        static const char *const fk[3] = { "theory", "nomodel", "preasymptotic" };
        static const char *const fn[3] = { "THEORY", "NOMODEL", "PREASYMPTOTIC" };
        size_t f;
        if (!cn) {
            /* a report.json of an older aniso: count the table */
            json_array_foreach(ver, i, x) {
                const char *v = get_s(x, "verdict");
                if (v && strcmp(v, "PASS") == 0)
                    npass++;
                else if (v && strcmp(v, "FAIL") == 0)
                    nfail++;
                else if (!v || strcmp(v, "INCONCLUSIVE") == 0)
                    ninc++;
                else
                    nfind++;
            }
        } else {
            npass = (size_t) get_d(cn, "pass");
            nfail = (size_t) get_d(cn, "fail");
            ninc = (size_t) get_d(cn, "inconclusive");
        }
        fprintf(fp, "Verdicts: <span class=\"badge PASS\">%zu PASS</span> <span class=\"badge "
                    "FAIL\">%zu FAIL</span> <span class=\"badge INCONCLUSIVE\">%zu INCONCLUSIVE"
                    "</span>", npass, nfail, ninc);
        for (f = 0; cn && f < 3; f++) {
            double nf = get_d(cn, fk[f]);
            if (nf > 0)
                fprintf(fp, " <span class=\"badge INCONCLUSIVE\">%.0f %s</span>", nf, fn[f]);
        }
        if (nfind)
            fprintf(fp, " <span class=\"badge INCONCLUSIVE\">%zu finding%s (THEORY, NOMODEL, "
                        "PREASYMPTOTIC)</span>", nfind, nfind == 1 ? "" : "s");
    }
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
}

static void put_floor(FILE *fp, const json_t *doc);

/* verify --budget's looks, one line: what the verdicts above rest on. */
static void
put_looks(FILE *fp, const json_t *lk)
{
    const json_t *looks = json_object_get(lk, "looks"), *x;
    size_t i;
    if (!json_array_size(looks))
        return;
    fprintf(fp, "<p class=\"muted\">--budget %g s: %zu look%s (", get_d(lk, "budget_seconds"),
            json_array_size(looks), json_array_size(looks) == 1 ? "" : "s");
    json_array_foreach(looks, i, x) {
        const json_t *nr = json_object_get(x, "n_range");
        fprintf(fp, "%s%zu: N %.0f..%.0f, R %.0f, %.1f s", i ? "; " : "", i + 1,
                json_real_value(json_array_get(nr, 0)), json_real_value(json_array_get(nr, 1)),
                get_d(x, "realizations"), get_d(x, "seconds"));
    }
    fputs("); each look tested at the level over the number of looks.</p>\n", fp);
}

/* At a glance: the first pictures and every verdict, with the reason of each one that is not a PASS. */
static void
html_glance(FILE *fp, const json_t *doc)
{
    const json_t *ver = json_object_get(doc, "verdicts");
    const json_t *x;
    size_t i;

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
            if (get_s(x, "source") && strcmp(get_s(x, "source"), "verify: user") == 0)
                fputs("<b>your claim</b>", fp);
            else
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
        fputs("</table></div>", fp);
        put_looks(fp, json_object_get(doc, "verify_looks"));
        put_floor(fp, doc);
        fputs("<p class=\"muted\">Slopes of log variance against log N: a "
              "rate N<sup>−p</sup> has slope −p. Details in <a href=\"#verdicts\">Verdicts"
              "</a>.</p></section>\n", fp);
    }
}

/* The pieces that could not be completed. */
static void
html_problems(FILE *fp, const json_t *doc)
{
    const json_t *pb = json_object_get(doc, "problems");
    const json_t *x;
    size_t i;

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
}

/* The sampler, the sizes and how to reproduce the page. */
static void
html_about(FILE *fp, const json_t *doc)
{
    const json_t *sm = json_object_get(doc, "sampler");
    const json_t *pv = json_object_get(doc, "provenance");
    const json_t *st = json_object_get(doc, "settings");
    const char *name = get_s(json_object_get(doc, "sampler"), "name");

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
}

/* The point-set pictures. */
static void
html_points(FILE *fp, const json_t *doc)
{
    const json_t *x, *y;
    size_t i;

    /* Point set. */
    fputs("<section id=\"points\"><h2>Point set</h2>\n<div class=\"grid\">", fp);
    x = json_object_get(json_object_get(doc, "pointset"), "projections");
    json_array_foreach(x, i, y)
        put_figure(fp, doc, get_s(y, "figure"), json_array_size(x) > 2 ? "w4" : "w3");
    fputs("</div></section>\n", fp);
}

/* The expected power spectra with their radial mean and anisotropy. */
static void
html_spectra(FILE *fp, const json_t *doc)
{
    const json_t *x, *y;
    size_t i;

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
}

/* The low-frequency floor in words (report.json's `floor`), when found. */
static void
put_floor(FILE *fp, const json_t *doc)
{
    const json_t *fl = json_object_get(doc, "floor");
    if (!json_is_true(json_object_get(fl, "found")))
        return;
    fputs("<p class=\"floor\"><b>Blue-noise floor:</b> ", fp);
    html_esc(fp, get_s(fl, "text"));
    fputs(". <span class=\"muted\">Below ρ<sub>f</sub> the spectrum stops falling: its "
          "part of the variance tends to F times the integrand's energy over N, the rate "
          "N<sup>−1</sup>, once ρ<sub>f</sub> has grown past the integrand's energy; before that "
          "the power law above the floor sets the rate (doc/theory.md, \"A low-frequency "
          "floor\"; Pilleboue et al. 2015).</span></p>\n", fp);
}

/* The directional profiles, their fits and the per-direction table. */
static void
html_profiles(FILE *fp, const json_t *doc)
{
    const json_t *x, *y;
    size_t i, j;

    /* Profiles. */
    fputs("<section id=\"profiles\"><h2>Directional profiles and fits</h2>\n<p class=\"lead\">"
          "Along each direction n<sub>k</sub> the expected periodogram is fitted by the "
          "monomial model P<sub>S</sub>(ρ n<sub>k</sub>) ≈ γ<sub>k</sub> (ρ/ρ<sub>k</sub>)"
          "<sup>b<sub>k</sub></sup> below the knee ρ<sub>k</sub> (doc/theory.md §4). N<sub>k</sub> = "
          "ρ<sub>k</sub>/α with α = √3/π counts the strata along the direction (N<sub>k</sub> = m "
          "for jitter with m strata per axis), and c<sub>k</sub> is the growth ρ<sub>k</sub> ∝ "
          "N<sup>c<sub>k</sub></sup> across the N sweep. These drive the predicted rates.</p>\n",
          fp);
    put_floor(fp, doc);
    fputs("<div class=\"grid\">", fp);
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
}

/* The variance sweeps with their predicted rates. */
static void
html_variance(FILE *fp, const json_t *doc)
{
    const json_t *x, *y;
    size_t i, j;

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
}

/* The verdict table, with the directions verify measured. */
static void
html_verdicts(FILE *fp, const json_t *doc)
{
    const json_t *ver = json_object_get(doc, "verdicts");
    const json_t *x, *y;
    size_t i;

    /* Verdicts. */
    fputs("<section id=\"verdicts\"><h2>Verdicts</h2>\n<p class=\"lead\">Each claim: the rate "
          "predicted from the measured b<sub>k</sub> and c<sub>k</sub> by the symbolic rules of "
          "doc/theory.md §4, against the fitted slope of the measured variance. PASS when the "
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
}

/* The status of `aniso prove`. */
static void
html_proofs(FILE *fp, const json_t *doc)
{
    const json_t *y;
    size_t i, j;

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
            fputs("<details><summary>Every step</summary><p class=\"muted\">PROVED: a "
                  "certificate (Arb enclosures over the whole box, a symbolic identity, a "
                  "certified integral). CHECKED: numerical evidence of the kind shown "
                  "(sampled, fitted, Monte Carlo), not a proof.</p><table><tr><th>file</th>"
                  "<th>step</th><th>method</th><th>measured</th><th>expected</th>"
                  "<th>margin</th><th>result</th></tr>\n", fp);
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
                {
                    /* PROVED and CHECKED (with its kind) apart: a sample
                     * or a fit is not shown as a proof */
                    const char *vw = get_s(y, "verdict"), *kd = get_s(y, "kind");
                    int passed = json_is_true(json_object_get(y, "pass"));
                    if (!vw)
                        put_badge(fp, passed ? "PASS" : "FAIL");
                    else {
                        fprintf(fp, "<span class=\"badge %s\">", strcmp(vw, "PROVED") == 0
                                ? "PASS" : strcmp(vw, "CHECKED") == 0 ? "CHECKED"
                                : strcmp(vw, "FAILED") == 0 ? "FAIL" : "INCONCLUSIVE");
                        html_esc(fp, vw);
                        fputs("</span>", fp);
                        if (passed && kd) {
                            fputs(" <span class=\"muted\">", fp);
                            html_esc(fp, kd);
                            fputs("</span>", fp);
                        }
                    }
                }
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
}

/* The files of the folder, and the end of the page. */
static void
html_files(FILE *fp, const json_t *doc)
{
    const json_t *pv = json_object_get(doc, "provenance");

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

/* index.html of one report, from its report.json. */
void
aniso_rpt_html_sampler(FILE *fp, const json_t *doc)
{
    html_head(fp, doc);
    html_glance(fp, doc);
    html_problems(fp, doc);
    html_about(fp, doc);
    html_points(fp, doc);
    html_spectra(fp, doc);
    html_profiles(fp, doc);
    aniso_rpt_html_measures(fp, doc, put_figure);
    html_variance(fp, doc);
    html_verdicts(fp, doc);
    html_proofs(fp, doc);
    html_files(fp, doc);
}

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

/* One sampler's row of the comparison page: its pictures, fits, variance
 * slopes and verdicts (with the reason of each that is not a PASS). */
static void
html_index_row(FILE *fp, const json_t *r)
{
    size_t j;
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
        return;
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

/* The comparison figures: per integrand every sampler's variance, and the
 * radial spectra on one axis. */
static void
html_index_comparison(FILE *fp, const json_t *sum)
{
    const json_t *cmp = json_object_get(sum, "comparison"), *x;
    const char *rad = get_s(sum, "radial_figure");
    size_t i;
    if (!json_array_size(cmp) && !rad)
        return;
    fputs("<section id=\"comparison\"><h2>Every sampler on one figure</h2>\n<p class=\"lead\">"
          "Per integrand, the measured variance of every sampler of this run against N with "
          "its intervals, and its predicted rate dashed in the same colour; then the radial "
          "mean spectra on one axis. Each figure's CSV and gnuplot script are beside this "
          "page.</p>\n<div class=\"grid\">", fp);
    json_array_foreach(cmp, i, x)
        put_figure(fp, sum, get_s(x, "figure"), "w2");
    if (rad)
        put_figure(fp, sum, rad, "w2");
    fputs("</div></section>\n", fp);
}

void
aniso_rpt_html_index(FILE *fp, const json_t *sum)
{
    const json_t *rows = json_object_get(sum, "samplers"), *r, *pr = json_object_get(sum, "prove");
    size_t i;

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
          "measured b<sub>k</sub>, c<sub>k</sub> through the rules of doc/theory.md §4.</p>\n", fp);
    fputs("<table><tr><th>sampler</th><th>point set</th><th>spectrum</th>"
          "<th>directional fits (b<sub>k</sub>, c<sub>k</sub>)</th>"
          "<th>variance slopes: measured [95%] vs predicted, and verdict (of the claim from "
          "the measured spectrum)</th></tr>\n", fp);
    json_array_foreach(rows, i, r)
        html_index_row(fp, r);
    fputs("</table>\n", fp);
    html_index_comparison(fp, sum);
    fputs("<footer>Made by aniso ", fp);
    html_esc(fp, get_s(sum, "aniso_version"));
    fputs(". Each sampler's folder holds its page, report.json, and every figure as PNG, SVG, "
          "CSV data and gnuplot script.</footer>\n</main>\n</body>\n</html>\n", fp);
}
