/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* report.h: one sampler's convergence report (a folder with index.html,
 * report.json and the figures), and a page comparing all built-in samplers.
 *
 * The report holds no mathematics and makes no judgement: it runs the
 * library (sampler, spectrum, profile, fit, prove) with the sizes of
 * aniso_report_options, takes every verdict from aniso_verify_sampler()
 * (built-in and exec: samplers, and point files, which verify takes as a
 * sampler of fixed sets, exactly as `aniso verify --input` does), collects
 * every number into one JSON document
 * (report.json, schema doc/report-schema.json) and renders index.html from
 * that document, so every number on the page is in the JSON.
 *
 * A report folder DIR holds
 *   index.html    self-contained (inline CSS, no script, no network), images
 *                 by relative path, opens from disk;
 *   report.json   the numbers and their provenance;
 *   NAME.png, NAME.svg, NAME.csv, NAME.gp for every figure (plot.h): the
 *                 data and the gnuplot script that drew it.
 * It is built under a temporary name beside DIR and renamed into place when
 * complete, replacing an older DIR only then; an interrupted run leaves no
 * half-written DIR (only, at worst, the hidden temporary folder).
 *
 * Failures.  A piece that fails (a sampler that cannot make some N, an
 * integrand that does not apply, gnuplot missing) is recorded as a problem:
 * said on the page where the piece would be and in report.json's
 * `problems`, and the rest is still computed and written.  The call then
 * returns ANISO_SUCCESS with result->problems > 0; it fails only when
 * nothing useful can be written (bad arguments, the folder cannot be
 * written).
 */
#ifndef ANISO_REPORT_H
#define ANISO_REPORT_H

#include <stddef.h>
#include <stdint.h>

#include "../verify/verify.h"   /* aniso_verdict */

#ifdef __cplusplus
extern "C" {
#endif

/* Progress: the sampler being reported, the current step ("spectrum",
 * "variance: disk", ...), and the fraction of the whole run done (0..1;
 * over all samplers for aniso_report_all). */
typedef void (*aniso_report_progress_fn)(void *ctx, const char *sampler, const char *step,
                                         double fraction);

/* ---- options ----------------------------------------------------------------- */

typedef struct {
    uint64_t layout;             /* the caller's aniso_report_layout(): set by
                                  * aniso_report_options_default, checked */
    uint64_t seed;               /* default 1 */
    int thorough;                /* the larger sizes a paper needs (see below) */
    int tiny;                    /* very small sizes for testing the pipeline: seconds per
                                  * sampler, numbers not meaningful */
    size_t dim;                  /* sampler dimension (0: the sampler's default) */
    const char *command_line;    /* for provenance and "reproduce" (NULL: rebuilt) */
    double plot_timeout;         /* seconds per gnuplot run (0: 60) */
    size_t exec_realizations;    /* realisations for exec: samplers (0: 16) */
    double exec_timeout;         /* seconds per run of an exec: sampler (0: 60) */
    const char *proofs_dir;      /* proofs for the `aniso prove` status (NULL: $ANISO_PROOFS_DIR,
                                  * else the installed ones) */
    int no_prove;                /* leave out the `aniso prove` status */
    /* Sizes; 0 takes the default of the mode (quick / thorough). */
    size_t picture_n;            /* points in the point-set picture (256 / 1024) */
    size_t spectrum_n;           /* N of the spectra and the angular scan (1024 / 4096) */
    size_t spectrum_realizations;/* R of spectra and profiles (16 / 64) */
    size_t spectrum_freq;        /* window K (64 / 128) */
    size_t scan_angles;          /* 2-D angular scan (36 / 90) */
    size_t profile_n_min, profile_n_max; /* N sweep of the fits (64..4096 / 64..16384) */
    double profile_ratio;        /* its spacing (4 / 2) */
    size_t bootstrap;            /* replicates of the fits (100 / 200) */
    size_t variance_n_min, variance_n_max; /* variance sweep (16..4096 / 16..65536) */
    double variance_ratio;       /* its spacing (2 / 2) */
    size_t variance_realizations;/* R (128 / 1000) */
    size_t predict_max_n;        /* largest N of the dual-form prediction (256 / 4096) */
    size_t predict_realizations; /* sets in the prediction (4 / 16) */
    /* The verdicts' sizes (an aniso_sizes, verify's --sizes): outside tiny and
     * thorough, the verify section runs at `aniso verify --sizes` of this
     * preset (default: verify's defaults), the variance range and R above
     * overriding it when given. */
    int sizes;
    /* verify --budget for the verdicts: seconds per sampler in which the
     * undecided claims' evidence is extended look by look
     * (aniso_verify_run); 0 (the default): one look. */
    double budget;
    /* The verdicts' profile sweep outside tiny and thorough: 0 takes
     * verify's (from sizes); the library sets it to profile_n_min/max when
     * those are given, so that report and verify at the same
     * --profile-range agree. */
    size_t verify_profile_n_min, verify_profile_n_max;
    /* The user's side of one sampler (aniso_report_sampler / _input; for
     * aniso_report_many, names only):
     * user_claims: claims parsed by aniso_verify_claim_parse, checked by
     * verify in the same Holm family as the others and shown first on the
     * page with their verdicts;
     * n_rule_text: the N rule the sampler is held to (aniso_sampler_n_rule_parse;
     * NULL: its own), with n_list / n_count for "list";
     * name: the report's title (NULL: aniso_report_default_name of the source);
     * names: for aniso_report_many, one title and folder per spec (NULL: defaults). */
    const aniso_verify_user_claim *user_claims;
    size_t nuser_claims;
    const char *n_rule_text;
    const size_t *n_list;
    size_t n_count;
    const char *name;
    const char *const *names;
    aniso_report_progress_fn progress;
    void *progress_ctx;
} aniso_report_options;

/* The versioned layout of the options (core/error.h, "layout stamps"):
 * they carry the user's claims (verify.h's layout) by pointer.  Bump
 * ANISO_REPORT_LAYOUT with any change to aniso_report_options. */
#define ANISO_REPORT_LAYOUT 1
static inline uint64_t
aniso_report_layout(void)
{
    return aniso_layout_mix(aniso_layout_mix(aniso_verify_layout(), ANISO_REPORT_LAYOUT),
                            sizeof(aniso_report_options));
}

/* Fill o with the defaults and the caller's layout stamp, which every
 * report function checks (call it through aniso_report_options_default). */
void aniso_report_options_init(aniso_report_options *o, uint64_t layout);
static inline void
aniso_report_options_default(aniso_report_options *o)
{
    aniso_report_options_init(o, aniso_report_layout());
}

/* ---- results ------------------------------------------------------------------ */

/* A report's outcome, opaque (doc/api.md, "ABI"): read it with the
 * accessors below; the strings they return live as long as r. */
typedef struct aniso_report_result aniso_report_result;

/* The report's title: the sampler spec, input name or the name asked for
 * (owned by r, as every string below: never freed by the caller). */
const char *aniso_report_result_name(const aniso_report_result *r);
/* The report folder written, and its index.html (owned by r). */
const char *aniso_report_result_dir(const aniso_report_result *r);
const char *aniso_report_result_index(const aniso_report_result *r);
/* The pieces that failed (0: the report is complete) and the message of
 * problem i (i < aniso_report_result_problems(r); NULL beyond; owned by r). */
size_t aniso_report_result_problems(const aniso_report_result *r);
const char *aniso_report_result_problem(const aniso_report_result *r, size_t i);
/* The claims with verdict v, from the same record as the page's header. */
size_t aniso_report_result_count(const aniso_report_result *r, aniso_verdict v);
/* All claims with a verdict, and of them the findings: THEORY, NOMODEL and
 * PREASYMPTOTIC (explained discrepancies, neither PASS nor FAIL). */
size_t aniso_report_result_verdicts(const aniso_report_result *r);
size_t aniso_report_result_findings(const aniso_report_result *r);
/* "2 PASS, 0 FAIL, 1 INCONCLUSIVE, 1 NOMODEL": as on the page (owned by r). */
const char *aniso_report_result_summary(const aniso_report_result *r);
/* Wall seconds the report took. */
double aniso_report_result_seconds(const aniso_report_result *r);

void aniso_report_result_free(aniso_report_result *r);

/* The report of a sampler (built-in name or "exec:CMD") in folder dir
 * (replaced when complete). */
/* The caller frees *out with aniso_report_result_free. */
int aniso_report_sampler(const char *spec, const char *dir, const aniso_report_options *o,
                         aniso_report_result **out);

/* The report of a user's point files, one file per N (any order; each may
 * hold several realisations), in folder dir. */
/* The caller frees *out with aniso_report_result_free. */
int aniso_report_input(const char *const *files, size_t count, const char *dir,
                       const aniso_report_options *o, aniso_report_result **out);

/* Reports of every built-in sampler in dir/NAME/ and dir/index.html
 * comparing them.  results gets one entry per sampler (*count of them). */
/* The caller frees each (*results)[i] with aniso_report_result_free and the
 * array with free(). */
int aniso_report_all(const char *dir, const aniso_report_options *o,
                     aniso_report_result ***results, size_t *count);

/* Reports of the samplers specs[0..n-1] in dir/NAME/ and dir/index.html
 * comparing them. */
/* The caller frees each (*results)[i] with aniso_report_result_free and the
 * array with free(). */
int aniso_report_many(const char *dir, const char *const *specs, size_t n,
                      const aniso_report_options *o, aniso_report_result ***results,
                      size_t *count);

/* The folder name used for a sampler spec (exec: and file names are made
 * safe); static storage per thread. */
const char *aniso_report_folder_name(const char *spec);

/* The default title (and, through aniso_report_folder_name, folder) of a
 * source: a built-in sampler's spec as it is; for "exec:CMD" the base name
 * of its program without extension, the script's when the program is an
 * interpreter (python3, sh, awk, ...) ("exec:python3 dir/mine.py {n}" ->
 * "mine"); for point files (spec NULL, files[0..count-1]) their common
 * stem ("mine-n16.txt", "mine-n64.txt" -> "mine"), or their common
 * folder's name when the stem is shorter than two characters.  Into buf. */
void aniso_report_default_name(const char *spec, const char *const *files, size_t count,
                               char *buf, size_t size);

/* Whether folder dir may hold the report of `source` (a sampler spec, or
 * the point files' names joined by spaces): 1 when dir does not exist or
 * holds no report.json; 1 when its report.json was written for the same
 * source; 0 otherwise, with the other source's text in owner (a report
 * with an unreadable report.json counts as another's). */
int aniso_report_folder_free_for(const char *dir, const char *source, char *owner,
                                 size_t owner_size);

#ifdef __cplusplus
}
#endif

#endif
