/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report/internal.h: what the files of the report layer share (not
 * installed): the state of one report (rctx), its directions, and the
 * helpers the files call in each other.  Everything here is internal to
 * libaniso (hidden, prefixed aniso_rpt_). */
#ifndef ANISO_REPORT_INTERNAL_H
#define ANISO_REPORT_INTERNAL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <jansson.h>

#include "../core/error.h"
#include "../core/numeric.h"
#include "../spectrum/fit.h"
#include "../core/outfile.h"
#include "plot.h"
#include "../core/pointset.h"
#include "../spectrum/profile.h"
#include "../theory/prove.h"
#include "report.h"
#include "../core/rng.h"
#include "../samplers/sampler.h"
#include "../spectrum/spectrum.h"
#include "../verify/verify.h"


#define MAX_N 64            /* N values in a profile sweep */
#define MAX_DIRS 16         /* table directions */
#define MAX_PROJ 4          /* 2-D projections shown */
#define CONFIDENCE 0.95

#define ANISO_RPT_PRINTF(a, b) __attribute__((format(printf, a, b)))

/* The body of report.h's opaque aniso_report_result (read through its
 * accessors outside this layer). */
struct aniso_report_result {
    char name[256];           /* sampler spec or input name */
    char *dir;                /* the report folder written */
    char *index;              /* its index.html */
    size_t problems;          /* pieces that failed (described in messages) */
    char **messages;          /* problems messages */
    /* The verdict counts, from the same record as the page's header:
     * inconclusive counts INCONCLUSIVE alone, findings THEORY, NOMODEL and
     * PREASYMPTOTIC (explained discrepancies, neither PASS nor FAIL). */
    size_t verdicts, pass, fail, inconclusive, findings;
    size_t theory, nomodel, preasymptotic;
    char summary[160];        /* "2 PASS, 0 FAIL, 1 INCONCLUSIVE, 1 NOMODEL": as on the page */
    double seconds;
};

/* One claim and its verdict: the row of the verdict table.  This is what
 * the verify module's result is converted to (collect_verify.c). */
typedef struct {
    char claim[256];          /* e.g. "Var[disk] = O(N^-3/2)" */
    char integrand[64];       /* integrand name */
    char integrand_class[16]; /* best, worst, line */
    int sheared;
    double shear;             /* NaN without shear */
    double expected_slope;    /* -p of the predicted rate N^-p (log N)^q */
    double log_power;         /* q */
    char expected_text[64];   /* "N^-3/2 log N" */
    char basis[768];          /* what the prediction used (directions, b_k, c_k) */
    double measured_slope, measured_ci[2];
    double n_min, n_max;      /* N range of the measured slope */
    double tolerance;         /* model tolerance added to the interval */
    double threshold;         /* half-width above which the verdict is INCONCLUSIVE */
    aniso_verdict verdict;
    char reason[640];
    char source[64];          /* who decided: "verify: spectrum" or "verify: theory" (the
                               * rate published for the sampler) */
} aniso_report_verdict;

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

typedef struct {
    aniso_report_options o;
    aniso_report_options given;   /* as the caller gave them (for "reproduce") */
    char name[256];               /* the title (--name, or aniso_report_default_name) */
    char source[1024];            /* the spec, or the input files joined by spaces: whose
                                   * report this is (aniso_report_folder_free_for) */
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
    /* 1: built in a private folder (aniso_rpt_make_private_dir) that the
     * caller packs and rank 0 writes into place (report/ship.c), not
     * installed at dir by this report. */
    int ship;
    /* profile sweep */
    size_t pn[MAX_N], npn, ispec;  /* N values, index of the spectrum N */
    direction dirs[MAX_DIRS];
    size_t ndirs;
} rctx;

/* ---- small helpers ---- */

static inline json_t *
jnum(double x)
{
    return isfinite(x) ? json_real(x) : json_null();
}

static inline json_t *
jpair(const double v[2])
{
    json_t *a = json_array();
    json_array_append_new(a, jnum(v[0]));
    json_array_append_new(a, jnum(v[1]));
    return a;
}

static inline json_t *
jpair2(double lo, double hi)
{
    double v[2];
    v[0] = lo;
    v[1] = hi;
    return jpair(v);
}

static inline json_t *
jstr(const char *s)
{
    return s ? json_string(s) : json_null();
}

static inline json_t *
jarray_d(const double *v, size_t n)
{
    json_t *a = json_array();
    size_t i;
    for (i = 0; i < n; i++)
        json_array_append_new(a, jnum(v[i]));
    return a;
}

static inline double
get_d(const json_t *o, const char *key)
{
    json_t *v = json_object_get(o, key);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

static inline const char *
get_s(const json_t *o, const char *key)
{
    json_t *v = json_object_get(o, key);
    return json_is_string(v) ? json_string_value(v) : NULL;
}

static inline double
get_ci(const json_t *o, const char *key, int i)
{
    json_t *v = json_object_get(o, key);
    json_t *e = json_is_array(v) ? json_array_get(v, (size_t) i) : NULL;
    return json_is_number(e) ? json_number_value(e) : NAN;
}

/* ---- ship.c ---- (outside the hidden block: tests/test_report.c checks
 * the packing of damaged buffers directly) */

/* A report as bytes: its status and message (status non-zero: the
 * sampler could not be reported, and nothing else travels), or its result
 * r and every plain file of its built folder.  *buf is malloc'ed. */
int
aniso_rpt_ship_pack(int status, const char *msg, const char *folder,
                    const aniso_report_result *r, void **buf, size_t *len);

/* A report packed by aniso_rpt_ship_pack: a failed one gives *status and
 * *msg (malloc'ed); a finished one is written into place at dir on the
 * root rank (built beside it and renamed, as report folders are) and
 * checked without writing elsewhere, and gives *out (dir and index set,
 * the caller frees it).  Returns 0, or an error (a damaged buffer,
 * ANISO_EFORMAT; the root's disk, ANISO_EIO) with nothing left behind. */
int
aniso_rpt_ship_unpack(const void *buf, size_t len, const char *dir, int *status, char **msg,
                      aniso_report_result **out);

/* Not part of libaniso's interface. */
#pragma GCC visibility push(hidden)

/* ---- report.c ---- */

void
aniso_rpt_progress(rctx *c, const char *step, double frac);

void
aniso_rpt_problem(rctx *c, const char *section, const char *fmtstr, ...) ANISO_RPT_PRINTF(3, 4);

/* Record the library's last error as a problem of section. */
void
aniso_rpt_problem_lib(rctx *c, const char *section, const char *what, int status);

/* The record of the run that the page's header, the reproduce command,
 * report.json's `run` and the caller's summary line all read (issue 22):
 * the sizes label ("default", "quick", "paper", "tiny", "thorough"). */
const char *
aniso_rpt_sizes_label(const aniso_report_options *o);

/* The verdict counts of c->doc's `verdicts` into c->res (and the summary
 * text), and report.json's `run` record; the user's claims first. */
void
aniso_rpt_record_run(rctx *c);

/* ---- folder.c ---- */

char *
aniso_rpt_path_join(const char *a, const char *b);

/* Remove a folder tree (no symbolic link is followed). */
int
aniso_rpt_remove_tree(const char *path);

/* mkdir -p. */
int
aniso_rpt_make_dirs(const char *path);

/* Split dir into its parent and last component (malloc'ed). */
int
aniso_rpt_split_dir(const char *dir, char **parent, char **base);

/* A new temporary folder beside dir for building it, locked (*lock: its
 * descriptor, or -1) while this run lives. */
int
aniso_rpt_make_temp_dir(const char *dir, char **tmp, int *lock);

/* A new private folder under $TMPDIR (or /tmp), *tmp malloc'ed, locked
 * as aniso_rpt_make_temp_dir's (*lock): where a report is built that
 * rank 0 writes into place (under MPI, report/ship.c).  Unlocked private
 * folders of this user that killed runs left there are removed first. */
int
aniso_rpt_make_private_dir(char **tmp, int *lock);

/* Move the finished folder tmp to dir, replacing an older dir. */
int
aniso_rpt_install_dir(const char *tmp, const char *dir);

int
aniso_rpt_write_json_file(const char *dir, const char *name, const json_t *doc);

int
aniso_rpt_write_html_file(const char *dir, const char *name, void (*fn)(FILE *, const json_t *),
                const json_t *doc);

/* ---- figure.c ---- */

/* A rate as gnuplot enhanced text: "N^-3/2 log N" -> "N^{-3/2} log N". */
void
aniso_rpt_gp_rate(char *buf, size_t size, const char *s);

/* Write a figure's CSV and script and register it for drawing; the plot is
 * freed.  Returns the figure name in the document (NULL if not written). */
const char *
aniso_rpt_figure(rctx *c, aniso_plot *p, const char *name, const char *title, const char *caption);

/* The sampler's name for figure text (escaped for gnuplot). */
char *
aniso_rpt_gp_name(rctx *c);

/* Draw every figure in one gnuplot run and note the outcome in the JSON. */
void
aniso_rpt_draw_figures(rctx *c);

void
aniso_rpt_check_gnuplot(rctx *c);

/* The figure builder.  A new figure with its axes, size and legend position
 * (key NULL: gnuplot's default); NULL when out of memory. */
aniso_plot *aniso_rpt_figure_new(const char *title, const char *xlabel, int xlog,
                                 const char *ylabel, int ylog, int width, int height,
                                 const char *key);

/* One series of columns x, y (POINTS, LINES, LINESPOINTS, DOTS): title and
 * color NULL for none / the palette's next, size 0 for 1.  The series
 * helpers do nothing but return ANISO_EINVAL on a NULL plot, so a figure
 * whose allocation failed needs no test at each call. */
int aniso_rpt_series(aniso_plot *p, aniso_plot_style style, const char *x, const char *y,
                     const char *title, const char *color, double size, int dashed);

/* Markers at (x, y) with bars ylow .. yhigh. */
int aniso_rpt_errorbars(aniso_plot *p, const char *x, const char *y, const char *ylow,
                        const char *yhigh, const char *title, const char *color, double size);

/* A horizontal (HLINE) or vertical (VLINE) reference line at value. */
int aniso_rpt_refline(aniso_plot *p, aniso_plot_style style, double value, const char *title,
                      const char *color, int dashed);

/* The reference line y = coef x^power at column x's values (CSV column y). */
int aniso_rpt_power(aniso_plot *p, const char *x, const char *y, double coef, double power,
                    const char *title, const char *color, int dashed, double size);

/* A heat map of column z at the lattice (x, y). */
int aniso_rpt_image(aniso_plot *p, const char *x, const char *y, const char *z);

/* ---- collect_spectra.c ---- */

/* N values the report can use in [lo, hi], about `ratio` apart. */
size_t
aniso_rpt_n_sweep(rctx *c, size_t lo, size_t hi, double ratio, size_t *out, size_t max);

void
aniso_rpt_section_pointset(rctx *c);

void
aniso_rpt_section_spectra(rctx *c);

void
aniso_rpt_choose_directions(rctx *c);

void
aniso_rpt_section_profiles(rctx *c);

void
aniso_rpt_section_scan(rctx *c);

/* ---- collect_floor.c ---- */

/* A low-frequency floor of the profiles (the fits' floor fields) and its
 * rates (theory/floor.h) into report.json's `floor`. */
void
aniso_rpt_section_floor(rctx *c);

/* R realisations of n points from the report's source (get_set). */
int
aniso_rpt_points(rctx *c, size_t n, size_t R, aniso_pointset **out);

/* ---- collect_measures.c ---- */

/* The L2-star discrepancy over the variance sweep and g(r) at the
 * spectrum's N into report.json's `measures`, with their figures. */
void
aniso_rpt_section_measures(rctx *c);

/* Their section of the page; figure draws one figure (render.c's). */
void
aniso_rpt_html_measures(FILE *fp, const json_t *doc,
                        void (*figure)(FILE *, const json_t *, const char *, const char *));

/* ---- compare.c ---- */

/* The comparison figures of a page of several samplers (per integrand the
 * variance of every sampler against N, an overlay of radial spectra) from
 * the rows of sum (their report.json documents), written into dir; sum
 * gets `comparison`, `radial_figure` and `figures`. */
void
aniso_rpt_comparison(json_t *sum, const char *dir, const rctx *shared,
                     const aniso_report_options *o);

/* ---- collect_verify.c ---- */

/* The options of the report's verify of c's sampler (c->o resolved,
 * c->smp and c->type set), without progress. */
void
aniso_rpt_verify_options(const rctx *c, aniso_verify_options *vo);

/* Every verdict comes from verify (one engine for built-in samplers,
 * exec: samplers and point files); when verify cannot run, the page says
 * why and shows no verdicts rather than a second opinion. */
void
aniso_rpt_section_variance(rctx *c);

/* ---- provenance.c ---- */

/* Run every claim file of dir (sorted) and summarise. */
json_t *
aniso_rpt_prove_status(const char *dir);

const char *
aniso_rpt_default_proofs_dir(void);

/* 'word' quoted for a POSIX shell when it needs it. */
void
aniso_rpt_shell_quote(char *buf, size_t size, const char *s);

void
aniso_rpt_iso_time(char *buf, size_t size);

void
aniso_rpt_build_header(rctx *c);

/* ---- render.c ---- */

/* s with & < > " escaped for HTML, into buf (truncated to size). */
const char *
aniso_rpt_esc(char *buf, size_t size, const char *s);

void
aniso_rpt_html_sampler(FILE *fp, const json_t *doc);

void
aniso_rpt_html_index(FILE *fp, const json_t *sum);

#pragma GCC visibility pop

#endif
