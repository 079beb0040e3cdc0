/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report/figure.c: the report's figures: each is a plot (plot.h) whose
 * script and data go into the folder; aniso_rpt_figure_new and the series
 * helpers hold the set-up every figure shares, and all of them are drawn in
 * one gnuplot run. */
#include <config.h>

#ifndef _GNU_SOURCE
#define _GNU_SOURCE 1
#endif

#include "../core/sched.h"
#include "internal.h"

/* A rate as gnuplot enhanced text: "N^-3/2 log N" -> "N^{-3/2} log N". */
void
aniso_rpt_gp_rate(char *buf, size_t size, const char *s)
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

/* Write a figure's CSV and script and register it for drawing; the plot is
 * freed.  Returns the figure name in the document (NULL if not written). */
const char *
aniso_rpt_figure(rctx *c, aniso_plot *p, const char *name, const char *title, const char *caption)
{
    json_t *f;
    char buf[300];
    int st;
    if (!p) {
        aniso_rpt_problem_lib(c, "figures", name, ANISO_ENOMEM);
        return NULL;
    }
    st = aniso_plot_write_script(p, c->tmp, name);
    aniso_plot_free(p);
    if (st) {
        aniso_rpt_problem_lib(c, "figures", name, st);
        return NULL;
    }
    if (c->nfig == c->capfig) {
        size_t cap = c->capfig ? 2 * c->capfig : 32;
        char **n = realloc(c->fig, cap * sizeof *n);
        if (!n) {
            aniso_rpt_problem(c, "figures", "%s: out of memory", name);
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

/* The sampler's name for figure text (escaped for gnuplot). */
char *
aniso_rpt_gp_name(rctx *c)
{
    return aniso_plot_escape(c->name);
}

/* Draw every figure in one gnuplot run and note the outcome in the JSON. */
void
aniso_rpt_draw_figures(rctx *c)
{
    int *ok = calloc(c->nfig ? c->nfig : 1, sizeof *ok);
    char **msgs = calloc(c->nfig ? c->nfig : 1, sizeof *msgs);
    size_t i, failed = 0;
    /* Under MPI only the root draws (or a rank building a report in its
     * private folder for the root): another rank's files went nowhere
     * (core/outfile.h), and its pages are dropped. */
    if (!aniso_sched_writes()) {
        free(ok);
        free(msgs);
        return;
    }
    if (!ok || !msgs) {
        aniso_rpt_problem(c, "figures", "out of memory");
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
                aniso_rpt_problem(c, "figures", "%s: %s", c->fig[i], m);
            failed++;
        }
        free(msgs[i]);
    }
    if (failed && !c->gnuplot_ok)
        aniso_rpt_problem(c, "figures", "%zu figures were not drawn: %s (their data and gnuplot scripts "
                "are written)", failed, c->gnuplot_msg);
    free(ok);
    free(msgs);
}

void
aniso_rpt_check_gnuplot(rctx *c)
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

/* ---- the figure builder: the set-up every figure repeats ---- */

aniso_plot *
aniso_rpt_figure_new(const char *title, const char *xlabel, int xlog, const char *ylabel,
                     int ylog, int width, int height, const char *key)
{
    aniso_plot *p = aniso_plot_alloc(title);
    if (!p)
        return NULL;
    aniso_plot_axes(p, xlabel, xlog, ylabel, ylog);
    aniso_plot_size(p, width, height);
    if (key)
        aniso_plot_key(p, key);
    return p;
}

int
aniso_rpt_series(aniso_plot *p, aniso_plot_style style, const char *x, const char *y,
                 const char *title, const char *color, double size, int dashed)
{
    aniso_plot_series s;
    if (!p)
        return ANISO_EINVAL;
    memset(&s, 0, sizeof s);
    s.style = style;
    s.x = x;
    s.y = y;
    s.title = title;
    s.color = color;
    s.size = size;
    s.dashed = dashed;
    return aniso_plot_add(p, &s);
}

int
aniso_rpt_errorbars(aniso_plot *p, const char *x, const char *y, const char *ylow,
                    const char *yhigh, const char *title, const char *color, double size)
{
    aniso_plot_series s;
    if (!p)
        return ANISO_EINVAL;
    memset(&s, 0, sizeof s);
    s.style = ANISO_PLOT_ERRORBARS;
    s.x = x;
    s.y = y;
    s.ylow = ylow;
    s.yhigh = yhigh;
    s.title = title;
    s.color = color;
    s.size = size;
    return aniso_plot_add(p, &s);
}

int
aniso_rpt_refline(aniso_plot *p, aniso_plot_style style, double value, const char *title,
                  const char *color, int dashed)
{
    aniso_plot_series s;
    if (!p)
        return ANISO_EINVAL;
    memset(&s, 0, sizeof s);
    s.style = style;
    s.value = value;
    s.title = title;
    s.color = color;
    s.dashed = dashed;
    return aniso_plot_add(p, &s);
}

int
aniso_rpt_power(aniso_plot *p, const char *x, const char *y, double coef, double power,
                const char *title, const char *color, int dashed, double size)
{
    aniso_plot_series s;
    if (!p)
        return ANISO_EINVAL;
    memset(&s, 0, sizeof s);
    s.style = ANISO_PLOT_POWER;
    s.x = x;
    s.y = y;
    s.coef = coef;
    s.power = power;
    s.title = title;
    s.color = color;
    s.dashed = dashed;
    s.size = size;
    return aniso_plot_add(p, &s);
}

int
aniso_rpt_image(aniso_plot *p, const char *x, const char *y, const char *z)
{
    aniso_plot_series s;
    if (!p)
        return ANISO_EINVAL;
    memset(&s, 0, sizeof s);
    s.style = ANISO_PLOT_IMAGE;
    s.x = x;
    s.y = y;
    s.z = z;
    return aniso_plot_add(p, &s);
}
