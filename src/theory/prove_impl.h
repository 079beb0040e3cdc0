/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* prove_impl.h: what the claim-file parser (prove_parse.c) hands to the
 * runner (prove.c).  Internal to the library; not installed. */
#ifndef ANISO_PROVE_IMPL_H
#define ANISO_PROVE_IMPL_H

#include <stddef.h>

#include <mpfr.h>

#include "../core/pointset.h"
#include "../samplers/sampler.h"
#include "expr.h"

enum { K_IDENTITY, K_INTEGRAL, K_INEQUALITY, K_LIMIT, K_ASYMPTOTIC, K_MC };
enum { CMP_LE, CMP_LT, CMP_GE, CMP_GT };
enum { R_LIN, R_LOG, R_INT };
/* identity / inequality: try a certificate and fall back to sampling
 * (auto), require one (UNDECIDED without), or sample only (off) */
enum { CERT_AUTO, CERT_REQUIRE, CERT_OFF };

typedef struct {
    char *var;
    aniso_expr *lo, *hi;
    int mode;
    double elo;       /* mc enumeration: first integer and count */
    size_t ecount;
} param;

typedef struct {
    int kind;
    char *name;
    unsigned line;
    aniso_expr *lhs, *rhs;
    int cmp;
    int rel;
    double tol;
    int tol_set;
    param *params;
    size_t nparams;
    size_t points;
    mpfr_prec_t prec;
    unsigned long seed;
    /* limit / asymptotic */
    char *var;
    int to_zero;
    aniso_expr *over_lo, *over_hi;
    aniso_expr *coef, *expo;
    int has_coef;
    int q;
    double sweep_scale;  /* the sweep's log range multiplied by this (moved out) */
    int ctol_set;
    int bound_o;
    double ctol;
    /* identity / inequality: certification mode and box budget */
    int certify;
    size_t boxes;
    /* sampled points enclosed in Arb so far: decided, and not (after two
     * misses and no hit the rest of the points go to MPFR at once: an
     * integrand Arb cannot integrate costs its whole budget each time) */
    size_t arb_hits, arb_misses;
    /* mc */
    size_t samples;
    double z;
    double detect;   /* required power: UNDECIDED when the detectable relative
                      * deviation exceeds it (0: not required) */
} step;

typedef struct {
    char *name;
    aniso_expr *expr;
    mpfr_t val;
    mpfr_prec_t vprec;
    int needed;       /* used by the step being run */
} let_entry;

typedef struct {
    char *name;
    aniso_pointset *ps;      /* made when a step first uses it (NULL before) */
    mpfr_t idx;
    aniso_sampler *smp;      /* the sampler, checked at parse time, run later */
    size_t n, R;
    unsigned long long seed;
    int is_exec;             /* runs a program: only with allow_exec */
    unsigned line;
} pset_entry;

typedef struct {
    const char *file;
    aniso_expr_defs *defs;
    let_entry *lets;
    size_t nlets;
    pset_entry *psets;
    size_t npsets;
    step *steps;
    size_t nsteps;
    /* current defaults */
    mpfr_prec_t prec;
    size_t points;
    unsigned long seed;
    /* set by the runner */
    double deadline;         /* CPU seconds (clock()) by which parsing must end; 0: none */
    int allow_exec;
    char *pset_error;        /* why a point set could not be made (UNDECIDED) */
    void *arbcache;          /* certify.c: the integrals enclosed so far (aniso_arb_cache) */
} claimfile;

/* Parse the whole claim text into cf (cf->file, defaults and defs set by
 * the caller); ANISO_EFORMAT with "file:line:column: message". */
int aniso_prove_parse(claimfile *cf, const char *text);

/* Free everything cf holds (not cf itself). */
void aniso_prove_claimfile_free(claimfile *cf);

/* ---- Shared by the runner (prove.c) and the sweeps (prove_asy.c) ---- */

/* What one step showed.  pass with certified: PROVED (a certified
 * enclosure, an exact identity); pass without: CHECKED (numerical
 * evidence of the kind `kind` says); undecided: UNDECIDED; else FAILED. */
typedef struct {
    char *measured, *expected, *margin, *note, *method;
    char *kind;        /* CHECKED: "sampled at 32 points", "fitted over N = 2^4..2^40", ... */
    double margin_value;
    int pass;
    int certified;     /* the pass rests on a certificate (PROVED, not CHECKED) */
    int undecided;     /* neither shown nor refuted (budget, precision, consent) */
    double deadline;   /* CPU seconds at which the step's time runs out; 0: none */
} verdict;

/* A malloc'd printf; NULL when out of memory. */
char *prv_fmt(const char *f, ...) __attribute__((format(printf, 1, 2)));
/* Free v's strings, keeping its deadline. */
void prv_vclear(verdict *v);
/* v becomes FAILED with note why. */
void prv_vfail(verdict *v, const char *why);
/* Whether v's CPU deadline has passed. */
int prv_out_of_time(const verdict *v);
/* A step whose evaluation stopped with status st (see prove.c). */
int prv_verror(verdict *v, int st, const char *why);
/* x as a double (nearest). */
double prv_to_d(mpfr_srcptr x);
/* log2 of x, finite for x beyond double range. */
double prv_log2_of(mpfr_srcptr x);
/* Bind the lets and point sets of cf into e. */
void prv_bind_globals(claimfile *cf, aniso_expr *e);
/* Evaluate the needed lets at precision p. */
int prv_eval_lets(claimfile *cf, mpfr_prec_t p);
/* The limit and asymptotic steps (prove_asy.c). */
int prv_run_limit(claimfile *cf, step *S, verdict *v);
int prv_run_asymptotic(claimfile *cf, step *S, verdict *v);

#endif
