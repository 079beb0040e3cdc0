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
    int allow_exec;
    char *pset_error;        /* why a point set could not be made (UNDECIDED) */
} claimfile;

/* Parse the whole claim text into cf (cf->file, defaults and defs set by
 * the caller); ANISO_EFORMAT with "file:line:column: message". */
int aniso_prove_parse(claimfile *cf, const char *text);

/* Free everything cf holds (not cf itself). */
void aniso_prove_claimfile_free(claimfile *cf);

#endif
