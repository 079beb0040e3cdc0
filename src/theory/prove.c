/* prove.c: the claim-file checker (see prove.h for the format).
 *
 * Two phases: parse the whole file (directives, steps, clauses, every
 * expression, every name) so that a malformed file is rejected with its
 * line and column before anything runs; then run the steps in order.
 * Random parameter points come from aniso_rng streams (seed, step index),
 * so a run is reproducible.
 */
#include <config.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_rng.h>
#include <mpfr.h>

#include "../core/error.h"
#include "expr.h"
#include "../core/pointset.h"
#include "prove.h"
#include "rate.h"
#include "../core/rng.h"
#include "../samplers/sampler.h"

/* ---- The result table ------------------------------------------------------- */

struct aniso_prove_table {
    aniso_prove_row *rows;
    size_t n, cap;
};

aniso_prove_table *
aniso_prove_table_alloc(void)
{
    aniso_prove_table *t = calloc(1, sizeof *t);
    if (!t)
        aniso_error(ANISO_ENOMEM, "aniso_prove_table_alloc: out of memory");
    return t;
}

static void
row_clear(aniso_prove_row *r)
{
    free((char *) r->file);
    free((char *) r->step);
    free((char *) r->method);
    free((char *) r->measured);
    free((char *) r->expected);
    free((char *) r->margin);
    free((char *) r->note);
}

void
aniso_prove_table_free(aniso_prove_table *t)
{
    size_t i;
    if (!t)
        return;
    for (i = 0; i < t->n; i++)
        row_clear(&t->rows[i]);
    free(t->rows);
    free(t);
}

size_t
aniso_prove_table_size(const aniso_prove_table *t)
{
    return t->n;
}

const aniso_prove_row *
aniso_prove_table_row(const aniso_prove_table *t, size_t i)
{
    return i < t->n ? &t->rows[i] : NULL;
}

size_t
aniso_prove_table_failures(const aniso_prove_table *t)
{
    size_t i, f = 0;
    for (i = 0; i < t->n; i++)
        f += !t->rows[i].pass;
    return f;
}

static char *
fmt(const char *f, ...) __attribute__((format(printf, 1, 2)));

static char *
fmt(const char *f, ...)
{
    va_list ap;
    char *s;
    int n;
    va_start(ap, f);
    n = vsnprintf(NULL, 0, f, ap);
    va_end(ap);
    if (n < 0 || !(s = malloc((size_t) n + 1)))
        return NULL;
    va_start(ap, f);
    vsnprintf(s, (size_t) n + 1, f, ap);
    va_end(ap);
    return s;
}

/* ---- Logical lines -------------------------------------------------------------- */

typedef struct {
    size_t off;     /* logical offset where this physical piece starts */
    unsigned line;  /* its physical line */
    size_t col;     /* its 1-based column there */
} seg;

typedef struct {
    char *text;
    seg *segs;
    size_t nsegs;
    int indented;
} lline;

static void
loc(const lline *L, size_t off, unsigned *line, size_t *col)
{
    size_t i = 0;
    while (i + 1 < L->nsegs && L->segs[i + 1].off <= off)
        i++;
    *line = L->segs[i].line;
    *col = L->segs[i].col + (off - L->segs[i].off);
}

/* ---- Parsed file ---------------------------------------------------------------- */

enum { K_IDENTITY, K_INTEGRAL, K_INEQUALITY, K_LIMIT, K_ASYMPTOTIC, K_MC };
enum { CMP_LE, CMP_LT, CMP_GE, CMP_GT };
enum { R_LIN, R_LOG, R_INT };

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
    int bound_o;
    double ctol;
    /* mc */
    size_t samples;
    double z;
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
    aniso_pointset *ps;
    mpfr_t idx;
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
} claimfile;

static void
step_free(step *s)
{
    size_t i;
    free(s->name);
    aniso_expr_free(s->lhs);
    aniso_expr_free(s->rhs);
    for (i = 0; i < s->nparams; i++) {
        free(s->params[i].var);
        aniso_expr_free(s->params[i].lo);
        aniso_expr_free(s->params[i].hi);
    }
    free(s->params);
    free(s->var);
    aniso_expr_free(s->over_lo);
    aniso_expr_free(s->over_hi);
    aniso_expr_free(s->coef);
    aniso_expr_free(s->expo);
}

static void
claimfile_free(claimfile *cf)
{
    size_t i;
    for (i = 0; i < cf->nsteps; i++)
        step_free(&cf->steps[i]);
    free(cf->steps);
    for (i = 0; i < cf->nlets; i++) {
        free(cf->lets[i].name);
        aniso_expr_free(cf->lets[i].expr);
        mpfr_clear(cf->lets[i].val);
    }
    free(cf->lets);
    for (i = 0; i < cf->npsets; i++) {
        free(cf->psets[i].name);
        aniso_pointset_free(cf->psets[i].ps);
        mpfr_clear(cf->psets[i].idx);
    }
    free(cf->psets);
    aniso_expr_defs_free(cf->defs);
}

/* ---- Parse helpers ---------------------------------------------------------------- */

typedef struct {
    claimfile *cf;
    const lline *L;
} pctx;

static int
perr(const pctx *P, size_t off, const char *f, ...) __attribute__((format(printf, 3, 4)));

static int
perr(const pctx *P, size_t off, const char *f, ...)
{
    char msg[768];
    va_list ap;
    unsigned line;
    size_t col;
    va_start(ap, f);
    vsnprintf(msg, sizeof msg, f, ap);
    va_end(ap);
    loc(P->L, off, &line, &col);
    return aniso_error(ANISO_EFORMAT, "%s:%u:%zu: %s", P->cf->file, line, col, msg);
}

static size_t
skipws(const char *s, size_t i)
{
    while (s[i] == ' ' || s[i] == '\t')
        i++;
    return i;
}

static size_t
word_end(const char *s, size_t i)
{
    while (isalnum((unsigned char) s[i]) || s[i] == '_')
        i++;
    return i;
}

/* Trim [a, b) of spaces. */
static void
trim(const char *s, size_t *a, size_t *b)
{
    while (*a < *b && (s[*a] == ' ' || s[*a] == '\t'))
        (*a)++;
    while (*b > *a && (s[*b - 1] == ' ' || s[*b - 1] == '\t'))
        (*b)--;
}

/* First position in [a, b) at bracket depth 0 where one of the strings in
 * ops starts; *which gets its index.  Returns b if none. */
static size_t
find_top(const char *s, size_t a, size_t b, const char *const *ops, size_t nops,
         size_t *which)
{
    int depth = 0;
    size_t i, k;
    for (i = a; i < b; i++) {
        char c = s[i];
        if (c == '(' || c == '[')
            depth++;
        else if (c == ')' || c == ']')
            depth--;
        else if (depth == 0)
            for (k = 0; k < nops; k++) {
                size_t n = strlen(ops[k]);
                if (i + n <= b && strncmp(s + i, ops[k], n) == 0) {
                    *which = k;
                    return i;
                }
            }
    }
    return b;
}

/* Parse s[a, b) as an expression; errors located in the file. */
static int
parse_expr_at(const pctx *P, size_t a, size_t b, aniso_expr **out)
{
    char *sub;
    size_t col = 0;
    int st;
    trim(P->L->text, &a, &b);
    if (a >= b)
        return perr(P, a, "expected an expression");
    sub = strndup(P->L->text + a, b - a);
    if (!sub)
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    st = aniso_expr_parse(sub, P->cf->defs, out, &col);
    free(sub);
    if (st == ANISO_EFORMAT) {
        const char *m = aniso_error_message(), *p = m;
        char msg[768];
        /* drop the parser's "column C: " prefix: we give file:line:col */
        if (strncmp(p, "column ", 7) == 0 && (p = strstr(p, ": ")))
            p += 2;
        else
            p = m;
        snprintf(msg, sizeof msg, "%s", p);
        return perr(P, a + (col ? col - 1 : 0), "%s", msg);
    }
    return st;
}

static int
is_known_name(const claimfile *cf, const char *name)
{
    size_t i;
    for (i = 0; i < cf->nlets; i++)
        if (strcmp(cf->lets[i].name, name) == 0)
            return 1;
    for (i = 0; i < cf->npsets; i++)
        if (strcmp(cf->psets[i].name, name) == 0)
            return 1;
    return 0;
}

/* Every free variable of e is a let, a point set, or in extra[]. */
static int
check_vars(const pctx *P, size_t off, const aniso_expr *e, const char *const *extra,
           size_t nextra)
{
    size_t i, k;
    if (!e)
        return ANISO_SUCCESS;
    for (i = 0; i < aniso_expr_nvars(e); i++) {
        const char *v = aniso_expr_var_name(e, i);
        int ok = is_known_name(P->cf, v);
        for (k = 0; k < nextra && !ok; k++)
            ok = extra[k] && strcmp(extra[k], v) == 0;
        if (!ok)
            return perr(P, off + aniso_expr_var_column(e, i) - 1,
                        "unknown variable '%s' (not a 'for' variable, a let or a point set)",
                        v);
    }
    return ANISO_SUCCESS;
}

/* Offset of an expression's text within the line (for column reports):
 * the position where parse_expr_at started after trimming. */
static size_t
trimmed_start(const char *s, size_t a, size_t b)
{
    trim(s, &a, &b);
    return a;
}

static int
parse_number_at(const pctx *P, size_t a, size_t b, double *out)
{
    char buf[64], *end;
    trim(P->L->text, &a, &b);
    if (b - a == 0 || b - a >= sizeof buf)
        return perr(P, a, "expected a number");
    memcpy(buf, P->L->text + a, b - a);
    buf[b - a] = '\0';
    *out = strtod(buf, &end);
    if (*end || !isfinite(*out))
        return perr(P, a, "'%s' is not a number", buf);
    return ANISO_SUCCESS;
}

/* "[lo, hi]" starting at i (after spaces); sets *next past ']'. */
static int
parse_range(const pctx *P, size_t i, size_t b, aniso_expr **lo, aniso_expr **hi,
            size_t *next, size_t *lo_off, size_t *hi_off)
{
    const char *s = P->L->text;
    static const char *const comma[] = { "," };
    size_t k, c, close;
    int depth = 0, st;
    i = skipws(s, i);
    if (s[i] != '[')
        return perr(P, i, "expected '[lo, hi]'");
    for (close = i; close < b; close++) {
        if (s[close] == '[' || s[close] == '(')
            depth++;
        else if (s[close] == ']' || s[close] == ')') {
            if (--depth == 0)
                break;
        }
    }
    if (close >= b || s[close] != ']')
        return perr(P, i, "unclosed '['");
    c = find_top(s, i + 1, close, comma, 1, &k);
    if (c >= close)
        return perr(P, i, "expected '[lo, hi]' with a comma");
    *lo_off = trimmed_start(s, i + 1, c);
    *hi_off = trimmed_start(s, c + 1, close);
    if ((st = parse_expr_at(P, i + 1, c, lo)))
        return st;
    if ((st = parse_expr_at(P, c + 1, close, hi)))
        return st;
    *next = close + 1;
    return ANISO_SUCCESS;
}

/* ---- Clauses -------------------------------------------------------------------------- */

static int
parse_for(const pctx *P, step *S, size_t i, size_t b)
{
    const char *s = P->L->text;
    int st;
    for (;;) {
        size_t we, lo_off, hi_off;
        param *np;
        char *v;
        aniso_expr *lo = NULL, *hi = NULL;
        int mode = R_LIN;
        i = skipws(s, i);
        we = word_end(s, i);
        if (we == i || isdigit((unsigned char) s[i]))
            return perr(P, i, "expected a variable name after 'for'");
        v = strndup(s + i, we - i);
        if (!v)
            return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        if (is_known_name(P->cf, v) || aniso_expr_defs_has(P->cf->defs, v)) {
            st = perr(P, i, "'%s' is already a let, a point set or a function", v);
            free(v);
            return st;
        }
        i = skipws(s, we);
        if (strncmp(s + i, "in", 2) != 0 || isalnum((unsigned char) s[i + 2])) {
            free(v);
            return perr(P, i, "expected 'in' after the variable");
        }
        if ((st = parse_range(P, i + 2, b, &lo, &hi, &i, &lo_off, &hi_off))) {
            free(v);
            return st;
        }
        i = skipws(s, i);
        we = word_end(s, i);
        if (we > i) {
            if (we - i == 3 && strncmp(s + i, "log", 3) == 0)
                mode = R_LOG;
            else if (we - i == 3 && strncmp(s + i, "int", 3) == 0)
                mode = R_INT;
            else if (we - i == 3 && strncmp(s + i, "lin", 3) == 0)
                mode = R_LIN;
            else {
                free(v);
                aniso_expr_free(lo);
                aniso_expr_free(hi);
                return perr(P, i, "expected 'log', 'int' or 'lin' after the range, or ','");
            }
            i = skipws(s, we);
        }
        if ((st = check_vars(P, lo_off, lo, NULL, 0)) || (st = check_vars(P, hi_off, hi, NULL, 0))) {
            free(v);
            aniso_expr_free(lo);
            aniso_expr_free(hi);
            return st;
        }
        np = realloc(S->params, (S->nparams + 1) * sizeof *np);
        if (!np) {
            free(v);
            aniso_expr_free(lo);
            aniso_expr_free(hi);
            return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        }
        S->params = np;
        np[S->nparams].var = v;
        np[S->nparams].lo = lo;
        np[S->nparams].hi = hi;
        np[S->nparams].mode = mode;
        np[S->nparams].elo = 0;
        np[S->nparams].ecount = 0;
        S->nparams++;
        if (i < b && s[i] == ',') {
            i++;
            continue;
        }
        if (i < b)
            return perr(P, i, "unexpected text after the range");
        return ANISO_SUCCESS;
    }
}

static int
parse_clause(const pctx *P, step *S, size_t a, size_t b)
{
    const char *s = P->L->text;
    size_t i = skipws(s, a), we = word_end(s, i);
    size_t kw = i;
    double v;
    int st;
#define KW(w) (we - i == strlen(w) && strncmp(s + i, w, strlen(w)) == 0)
    if (KW("for"))
        return parse_for(P, S, we, b);
    if (KW("tol")) {
        size_t e = skipws(s, we), ne = e;
        while (ne < b && s[ne] != ' ' && s[ne] != '\t')
            ne++;
        if ((st = parse_number_at(P, e, ne, &v)))
            return st;
        if (!(v > 0))
            return perr(P, e, "tol must be > 0");
        S->tol = v;
        S->tol_set = 1;
        e = skipws(s, ne);
        if (e < b) {
            size_t w2 = word_end(s, e);
            if (w2 - e == 3 && strncmp(s + e, "rel", 3) == 0)
                S->rel = 1;
            else if (w2 - e == 3 && strncmp(s + e, "abs", 3) == 0)
                S->rel = 0;
            else
                return perr(P, e, "expected 'rel' or 'abs' after the tolerance");
            if (skipws(s, w2) < b)
                return perr(P, skipws(s, w2), "unexpected text after the tolerance");
        }
        return ANISO_SUCCESS;
    }
    if (KW("precision") || KW("points") || KW("seed") || KW("samples") || KW("z")
        || KW("ctol")) {
        if ((st = parse_number_at(P, we, b, &v)))
            return st;
        if (KW("precision")) {
            if (v < 32 || v > 65536 || v != floor(v))
                return perr(P, we, "precision must be a whole number of bits in 32..65536");
            S->prec = (mpfr_prec_t) v;
        } else if (KW("points")) {
            if (v < 1 || v > 100000 || v != floor(v))
                return perr(P, we, "points must be a whole number in 1..100000");
            S->points = (size_t) v;
        } else if (KW("seed")) {
            if (v < 0 || v != floor(v))
                return perr(P, we, "seed must be a non-negative integer");
            S->seed = (unsigned long) v;
        } else if (KW("samples")) {
            if (v < 10 || v > 1e8 || v != floor(v))
                return perr(P, we, "samples must be a whole number in 10..1e8");
            S->samples = (size_t) v;
        } else if (KW("z")) {
            if (!(v > 0))
                return perr(P, we, "z must be > 0");
            S->z = v;
        } else {
            if (!(v > 0))
                return perr(P, we, "ctol must be > 0");
            S->ctol = v;
        }
        return ANISO_SUCCESS;
    }
    if (KW("as")) {
        size_t e = skipws(s, we), w2 = word_end(s, e), t;
        if (w2 == e)
            return perr(P, e, "expected 'as VAR -> 0' or 'as VAR -> inf'");
        free(S->var);
        S->var = strndup(s + e, w2 - e);
        if (!S->var)
            return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        t = skipws(s, w2);
        if (strncmp(s + t, "->", 2) != 0)
            return perr(P, t, "expected '->' after the variable");
        t = skipws(s, t + 2);
        w2 = word_end(s, t);
        if (w2 - t == 3 && strncmp(s + t, "inf", 3) == 0)
            S->to_zero = 0;
        else if (w2 - t == 1 && s[t] == '0')
            S->to_zero = 1;
        else
            return perr(P, t, "the limit point must be 0 or inf");
        if (skipws(s, w2) < b)
            return perr(P, skipws(s, w2), "unexpected text after the limit");
        return ANISO_SUCCESS;
    }
    if (KW("over")) {
        size_t next, lo_off, hi_off;
        aniso_expr_free(S->over_lo);
        aniso_expr_free(S->over_hi);
        S->over_lo = S->over_hi = NULL;
        if ((st = parse_range(P, we, b, &S->over_lo, &S->over_hi, &next, &lo_off, &hi_off)))
            return st;
        if ((st = check_vars(P, lo_off, S->over_lo, NULL, 0))
            || (st = check_vars(P, hi_off, S->over_hi, NULL, 0)))
            return st;
        if (skipws(s, next) < b)
            return perr(P, skipws(s, next), "unexpected text after the range");
        return ANISO_SUCCESS;
    }
    if (KW("bound")) {
        size_t e = skipws(s, we), w2 = word_end(s, e);
        if (w2 - e == 1 && s[e] == 'O')
            S->bound_o = 1;
        else if (w2 - e == 5 && strncmp(s + e, "Theta", 5) == 0)
            S->bound_o = 0;
        else
            return perr(P, e, "bound must be 'O' (upper bound) or 'Theta' (tight)");
        return ANISO_SUCCESS;
    }
#undef KW
    return perr(P, kw, "unknown clause (expected for, tol, precision, points, seed, as, "
                "over, bound, ctol, samples or z)");
}

/* ---- Directives ---------------------------------------------------------------------------- */

static int
parse_step_header(const pctx *P, int kind, size_t i, size_t *lhs_out, size_t *rhs_out)
{
    claimfile *cf = P->cf;
    const char *s = P->L->text;
    size_t b = strlen(s), ne, colon, which, sep, lhs_off, rhs_off;
    step S, *ns;
    int st;
    static const char *const eq[] = { "=" };
    static const char *const ineq[] = { "<=", ">=", "<", ">" };
    static const char *const tilde[] = { "~" };

    memset(&S, 0, sizeof S);
    S.kind = kind;
    S.rel = 1;
    S.tol = kind == K_ASYMPTOTIC ? 0.01 : 1e-40;
    S.points = kind == K_ASYMPTOTIC ? 13 : kind == K_LIMIT ? 8 : cf->points;
    S.prec = cf->prec;
    S.seed = cf->seed;
    S.samples = 4000;
    S.z = 4;
    S.ctol = 1e-3;
    S.to_zero = -1;
    i = skipws(s, i);
    ne = i;
    while (isalnum((unsigned char) s[ne]) || s[ne] == '_' || s[ne] == '-' || s[ne] == '.')
        ne++;
    if (ne == i)
        return perr(P, i, "expected the step's name");
    colon = skipws(s, ne);
    if (s[colon] != ':')
        return perr(P, colon, "expected ':' after the step's name");
    S.name = strndup(s + i, ne - i);
    if (!S.name)
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    {
        size_t k;
        for (k = 0; k < cf->nsteps; k++)
            if (strcmp(cf->steps[k].name, S.name) == 0) {
                st = perr(P, i, "a step named '%s' already exists (line %u)", S.name,
                          cf->steps[k].line);
                free(S.name);
                return st;
            }
    }
    {
        size_t col;
        loc(P->L, 0, &S.line, &col);
    }
    i = colon + 1;
    if (kind == K_INEQUALITY) {
        sep = find_top(s, i, b, ineq, 4, &which);
        if (sep >= b) {
            st = perr(P, i, "an inequality needs <=, <, >= or >");
            goto fail;
        }
        {
            /* ineq[] order: <=, >=, <, > */
            static const int cmp_of[] = { CMP_LE, CMP_GE, CMP_LT, CMP_GT };
            S.cmp = cmp_of[which];
        }
        rhs_off = sep + strlen(ineq[which]);
    } else if (kind == K_ASYMPTOTIC) {
        sep = find_top(s, i, b, tilde, 1, &which);
        if (sep >= b) {
            st = perr(P, i, "an asymptotic claim needs '~' (EXPR ~ C * N^p * log(N)^q)");
            goto fail;
        }
        rhs_off = sep + 1;
    } else {
        /* '=' not part of <=, >=, == */
        size_t k = i;
        for (;;) {
            sep = find_top(s, k, b, eq, 1, &which);
            if (sep >= b)
                break;
            if ((sep > 0 && strchr("<>=!", s[sep - 1])) || s[sep + 1] == '=') {
                k = sep + 1;
                continue;
            }
            break;
        }
        if (sep >= b) {
            st = perr(P, i, "expected 'LHS = RHS'");
            goto fail;
        }
        rhs_off = sep + 1;
    }
    lhs_off = i;
    if ((st = parse_expr_at(P, lhs_off, sep, &S.lhs)) || (st = parse_expr_at(P, rhs_off, b, &S.rhs)))
        goto fail;
    *lhs_out = trimmed_start(s, lhs_off, sep);
    *rhs_out = trimmed_start(s, rhs_off, b);
    ns = realloc(cf->steps, (cf->nsteps + 1) * sizeof *ns);
    if (!ns) {
        st = aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        goto fail;
    }
    cf->steps = ns;
    ns[cf->nsteps++] = S;
    return ANISO_SUCCESS;
fail:
    step_free(&S);
    return st;
}

/* After a step's clauses: the checks that need them. */
static int
finish_step(const pctx *P, step *S, size_t lhs_off, size_t rhs_off)
{
    const char **names;
    size_t n = 0, i;
    int st;
    names = calloc(S->nparams + 2, sizeof *names);
    if (!names)
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    for (i = 0; i < S->nparams; i++)
        names[n++] = S->params[i].var;
    if (S->kind == K_LIMIT || S->kind == K_ASYMPTOTIC) {
        if (!S->var) {
            free(names);
            return perr(P, 0, "step '%s' needs an 'as VAR -> 0|inf' clause", S->name);
        }
        if (S->nparams) {
            free(names);
            return perr(P, 0, "step '%s': limits and asymptotic claims take no 'for' "
                        "ranges (use let)", S->name);
        }
        names[n++] = S->var;
    } else if (S->var) {
        free(names);
        return perr(P, 0, "step '%s': 'as' is for limit and asymptotic steps", S->name);
    }
    if (S->kind == K_MC && S->nparams == 0) {
        free(names);
        return perr(P, 0, "mc step '%s' needs 'for' ranges for its random variables", S->name);
    }
    st = check_vars(P, lhs_off, S->lhs, names, n);
    if (!st) {
        if (S->kind == K_MC || S->kind == K_ASYMPTOTIC)
            st = check_vars(P, rhs_off, S->rhs,
                            S->kind == K_ASYMPTOTIC ? (const char *const *) &S->var : NULL,
                            S->kind == K_ASYMPTOTIC ? 1 : 0);
        else
            st = check_vars(P, rhs_off, S->rhs, names, n);
    }
    free(names);
    if (st)
        return st;
    if (S->kind == K_ASYMPTOTIC) {
        size_t col = 0;
        st = aniso_expr_power_law(S->rhs, S->var, &S->coef, &S->expo, &S->q, &col);
        if (st) {
            const char *m = aniso_error_message(), *p = m;
            char msg[512];
            if (strncmp(p, "column ", 7) == 0 && (p = strstr(p, ": ")))
                p += 2;
            else
                p = m;
            snprintf(msg, sizeof msg, "%s", p);
            return perr(P, rhs_off + (col ? col - 1 : 0), "%s", msg);
        }
        /* C given when the text has a factor besides V^p and log(V)^q */
        S->has_coef = strcmp(aniso_expr_text(S->coef), "1") != 0;
    }
    return ANISO_SUCCESS;
}

static int
parse_let(const pctx *P, size_t i)
{
    claimfile *cf = P->cf;
    const char *s = P->L->text;
    size_t we, eq, b = strlen(s);
    let_entry *nl;
    aniso_expr *e;
    char *name;
    int st;
    i = skipws(s, i);
    we = word_end(s, i);
    if (we == i || isdigit((unsigned char) s[i]))
        return perr(P, i, "expected a name after 'let'");
    name = strndup(s + i, we - i);
    if (!name)
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    if (is_known_name(cf, name) || aniso_expr_defs_has(cf->defs, name)) {
        st = perr(P, i, "'%s' is already defined", name);
        free(name);
        return st;
    }
    eq = skipws(s, we);
    if (s[eq] != '=') {
        free(name);
        return perr(P, eq, "expected '=' after the name");
    }
    if ((st = parse_expr_at(P, eq + 1, b, &e))) {
        free(name);
        return st;
    }
    if ((st = check_vars(P, trimmed_start(s, eq + 1, b), e, NULL, 0))) {
        free(name);
        aniso_expr_free(e);
        return st;
    }
    nl = realloc(cf->lets, (cf->nlets + 1) * sizeof *nl);
    if (!nl) {
        free(name);
        aniso_expr_free(e);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    cf->lets = nl;
    nl[cf->nlets].name = name;
    nl[cf->nlets].expr = e;
    mpfr_init2(nl[cf->nlets].val, 64);
    nl[cf->nlets].vprec = 0;
    nl[cf->nlets].needed = 0;
    cf->nlets++;
    return ANISO_SUCCESS;
}

static int
parse_def(const pctx *P, size_t i)
{
    size_t col = 0;
    int st = aniso_expr_defs_define(P->cf->defs, P->L->text + i, &col);
    if (st == ANISO_EFORMAT) {
        const char *m = aniso_error_message(), *p = m;
        char msg[768];
        if (strncmp(p, "column ", 7) == 0 && (p = strstr(p, ": ")))
            p += 2;
        else
            p = m;
        snprintf(msg, sizeof msg, "%s", p);
        return perr(P, i + (col ? col - 1 : 0), "%s", msg);
    }
    return st;
}

/* ---- Point sets as functions ------------------------------------------------------------ */

static const pset_entry *
pset_arg(const claimfile *cf, mpfr_srcptr v)
{
    long k;
    if (!mpfr_integer_p(v) || !mpfr_fits_slong_p(v, MPFR_RNDN))
        return NULL;
    k = mpfr_get_si(v, MPFR_RNDN);
    if (k < 0 || (size_t) k >= cf->npsets)
        return NULL;
    return &cf->psets[k];
}

static int
get_index(mpfr_srcptr v, size_t max, size_t *out)
{
    long k;
    if (!mpfr_integer_p(v) || !mpfr_fits_slong_p(v, MPFR_RNDN))
        return ANISO_EDOM;
    k = mpfr_get_si(v, MPFR_RNDN);
    if (k < 0 || (size_t) k >= max)
        return ANISO_EDOM;
    *out = (size_t) k;
    return ANISO_SUCCESS;
}

static int
cf_coord(mpfr_t y, size_t nargs, mpfr_srcptr *args, void *data)
{
    const claimfile *cf = data;
    const pset_entry *e = pset_arg(cf, args[0]);
    size_t r, k, j;
    (void) nargs;
    if (!e)
        return aniso_error(ANISO_EDOM, "the first argument must be a point set");
    if (get_index(args[1], aniso_pointset_realizations(e->ps), &r)
        || get_index(args[2], aniso_pointset_n(e->ps), &k)
        || get_index(args[3], aniso_pointset_dim(e->ps), &j))
        return aniso_error(ANISO_EDOM, "coord(%s, r, k, j): index out of range", e->name);
    mpfr_set_d(y, aniso_pointset_const_data(e->ps, r)[k * aniso_pointset_dim(e->ps) + j],
               MPFR_RNDN);
    return ANISO_SUCCESS;
}

static int
cf_npoints(mpfr_t y, size_t nargs, mpfr_srcptr *args, void *data)
{
    const pset_entry *e = pset_arg(data, args[0]);
    (void) nargs;
    if (!e)
        return aniso_error(ANISO_EDOM, "the argument must be a point set");
    mpfr_set_ui(y, (unsigned long) aniso_pointset_n(e->ps), MPFR_RNDN);
    return ANISO_SUCCESS;
}

/* P_X(nu) = (1/N) |sum_k exp(-2 pi i nu . x_k)|^2 of realisation r. */
static int
cf_periodogram(mpfr_t y, size_t nargs, mpfr_srcptr *args, void *data)
{
    const pset_entry *e = pset_arg(data, args[0]);
    size_t r, n, d, k, j;
    const double *x;
    mpfr_t sc, ss, arg, s, c, twopi;
    mpfr_prec_t p = mpfr_get_prec(y) + 32;
    if (!e)
        return aniso_error(ANISO_EDOM, "the first argument must be a point set");
    n = aniso_pointset_n(e->ps);
    d = aniso_pointset_dim(e->ps);
    if (nargs != d + 2)
        return aniso_error(ANISO_EDOM, "periodogram(%s, r, nu_1..nu_%zu) takes %zu arguments",
                           e->name, d, d + 2);
    if (get_index(args[1], aniso_pointset_realizations(e->ps), &r))
        return aniso_error(ANISO_EDOM, "periodogram(%s, r, ...): no realisation r", e->name);
    x = aniso_pointset_const_data(e->ps, r);
    mpfr_inits2(p, sc, ss, arg, s, c, twopi, (mpfr_ptr) 0);
    mpfr_const_pi(twopi, MPFR_RNDN);
    mpfr_mul_2ui(twopi, twopi, 1, MPFR_RNDN);
    mpfr_set_zero(sc, 1);
    mpfr_set_zero(ss, 1);
    for (k = 0; k < n; k++) {
        mpfr_set_zero(arg, 1);
        for (j = 0; j < d; j++) {
            mpfr_set_d(s, x[k * d + j], MPFR_RNDN);
            mpfr_mul(s, s, args[2 + j], MPFR_RNDN);
            mpfr_add(arg, arg, s, MPFR_RNDN);
        }
        mpfr_mul(arg, arg, twopi, MPFR_RNDN);
        mpfr_sin_cos(s, c, arg, MPFR_RNDN);
        mpfr_add(sc, sc, c, MPFR_RNDN);
        mpfr_add(ss, ss, s, MPFR_RNDN);
    }
    mpfr_sqr(sc, sc, MPFR_RNDN);
    mpfr_sqr(ss, ss, MPFR_RNDN);
    mpfr_add(sc, sc, ss, MPFR_RNDN);
    mpfr_div_ui(y, sc, (unsigned long) n, MPFR_RNDN);
    mpfr_clears(sc, ss, arg, s, c, twopi, (mpfr_ptr) 0);
    return ANISO_SUCCESS;
}

static int
parse_pointset(const pctx *P, size_t i)
{
    claimfile *cf = P->cf;
    const char *s = P->L->text;
    size_t we, b = strlen(s), d = 0, n = 0, R = 1, nameoff, sampoff;
    unsigned long long seed = 1;
    char *name = NULL, *sampler = NULL;
    aniso_sampler *smp = NULL;
    aniso_pointset *ps = NULL;
    pset_entry *np;
    int st;

    i = skipws(s, i);
    nameoff = i;
    we = word_end(s, i);
    if (we == i || isdigit((unsigned char) s[i]))
        return perr(P, i, "expected a name after 'pointset'");
    name = strndup(s + i, we - i);
    if (!name)
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    if (is_known_name(cf, name) || aniso_expr_defs_has(cf->defs, name)) {
        st = perr(P, nameoff, "'%s' is already defined", name);
        goto fail;
    }
    i = skipws(s, we);
    sampoff = i;
    we = i;
    while (we < b && s[we] != ' ' && s[we] != '\t')
        we++;
    if (we == i) {
        st = perr(P, i, "expected a sampler name");
        goto fail;
    }
    sampler = strndup(s + i, we - i);
    if (!sampler) {
        st = aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        goto fail;
    }
    i = skipws(s, we);
    while (i < b) {
        size_t ke = word_end(s, i), ve;
        char key[16], val[32], *end;
        unsigned long long v;
        if (ke == i || ke - i >= sizeof key || s[ke] != '=') {
            st = perr(P, i, "expected d=, n=, realizations= or seed=");
            goto fail;
        }
        memcpy(key, s + i, ke - i);
        key[ke - i] = '\0';
        ve = ke + 1;
        while (ve < b && s[ve] != ' ' && s[ve] != '\t')
            ve++;
        if (ve - ke - 1 == 0 || ve - ke - 1 >= sizeof val) {
            st = perr(P, ke + 1, "expected a value");
            goto fail;
        }
        memcpy(val, s + ke + 1, ve - ke - 1);
        val[ve - ke - 1] = '\0';
        v = strtoull(val, &end, 10);
        if (*end || val[0] == '-') {
            st = perr(P, ke + 1, "'%s' is not a non-negative integer", val);
            goto fail;
        }
        if (strcmp(key, "d") == 0)
            d = (size_t) v;
        else if (strcmp(key, "n") == 0)
            n = (size_t) v;
        else if (strcmp(key, "realizations") == 0)
            R = (size_t) v;
        else if (strcmp(key, "seed") == 0)
            seed = v;
        else {
            st = perr(P, i, "unknown key '%s' (d, n, realizations, seed)", key);
            goto fail;
        }
        i = skipws(s, ve);
    }
    if (!n || !R) {
        st = perr(P, sampoff, "a point set needs n >= 1 and realizations >= 1");
        goto fail;
    }
    if ((st = aniso_sampler_alloc(sampler, d, &smp))
        || (st = aniso_sampler_generate(smp, n, R, seed, &ps))) {
        char msg[512];
        snprintf(msg, sizeof msg, "%s", aniso_error_message());
        st = perr(P, sampoff, "cannot make the point set: %s", msg);
        goto fail;
    }
    aniso_sampler_free(smp);
    smp = NULL;
    np = realloc(cf->psets, (cf->npsets + 1) * sizeof *np);
    if (!np) {
        st = aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        goto fail;
    }
    cf->psets = np;
    np[cf->npsets].name = name;
    np[cf->npsets].ps = ps;
    mpfr_init2(np[cf->npsets].idx, 64);
    mpfr_set_ui(np[cf->npsets].idx, (unsigned long) cf->npsets, MPFR_RNDN);
    cf->npsets++;
    free(sampler);
    return ANISO_SUCCESS;
fail:
    free(name);
    free(sampler);
    aniso_sampler_free(smp);
    aniso_pointset_free(ps);
    return st;
}

/* ---- Reading the file ---------------------------------------------------------------------- */

static void
lline_free(lline *L)
{
    free(L->text);
    free(L->segs);
}

/* Split text into logical lines (continuations joined). */
static int
split_lines(const char *text, lline **out, size_t *nout)
{
    lline *v = NULL, cur;
    size_t n = 0, cap = 0;
    const char *p = text;
    unsigned lineno = 0;
    int in_cont = 0;
    memset(&cur, 0, sizeof cur);
    while (*p || in_cont) {
        const char *e = strchr(p, '\n');
        size_t len = e ? (size_t) (e - p) : strlen(p);
        size_t tl, oldlen;
        int cont;
        seg *ns;
        char *nt;
        lineno++;
        tl = len;
        if (tl && p[tl - 1] == '\r')
            tl--;
        {
            size_t k = tl;
            while (k && (p[k - 1] == ' ' || p[k - 1] == '\t'))
                k--;
            cont = k && p[k - 1] == '\\' && p[0] != '#';
            if (cont)
                tl = k - 1;
        }
        oldlen = cur.text ? strlen(cur.text) : 0;
        if (!in_cont)
            cur.indented = len > 0 && (p[0] == ' ' || p[0] == '\t');
        nt = realloc(cur.text, oldlen + tl + 2);
        ns = realloc(cur.segs, (cur.nsegs + 1) * sizeof *ns);
        if (!nt || !ns) {
            free(nt ? nt : cur.text);
            free(ns ? ns : cur.segs);
            goto nomem;
        }
        cur.text = nt;
        cur.segs = ns;
        if (in_cont) {
            cur.text[oldlen++] = ' ';
        }
        memcpy(cur.text + oldlen, p, tl);
        cur.text[oldlen + tl] = '\0';
        cur.segs[cur.nsegs].off = oldlen;
        cur.segs[cur.nsegs].line = lineno;
        cur.segs[cur.nsegs].col = 1;
        cur.nsegs++;
        if (!cont || !e) {
            if (n == cap) {
                lline *nv;
                cap = cap ? 2 * cap : 64;
                nv = realloc(v, cap * sizeof *v);
                if (!nv) {
                    lline_free(&cur);
                    goto nomem;
                }
                v = nv;
            }
            v[n++] = cur;
            memset(&cur, 0, sizeof cur);
            in_cont = 0;
        } else
            in_cont = 1;
        if (!e)
            break;
        p = e + 1;
    }
    *out = v;
    *nout = n;
    return ANISO_SUCCESS;
nomem:
    {
        size_t i;
        for (i = 0; i < n; i++)
            lline_free(&v[i]);
        free(v);
    }
    return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
}

typedef struct {
    size_t lhs_off, rhs_off;
    lline *L;
} step_src;

static int
register_cfuncs(claimfile *cf)
{
    int st;
    if ((st = aniso_expr_defs_add_cfunc(cf->defs, "coord", 4, cf_coord, cf))
        || (st = aniso_expr_defs_add_cfunc(cf->defs, "npoints", 1, cf_npoints, cf))
        || (st = aniso_expr_defs_add_cfunc(cf->defs, "periodogram", -1, cf_periodogram, cf)))
        return st;
    return ANISO_SUCCESS;
}

static int
parse_file(claimfile *cf, const char *text)
{
    lline *L = NULL;
    size_t nl = 0, i;
    step_src *src = NULL;
    int st;
    pctx P;

    if ((st = split_lines(text, &L, &nl)))
        return st;
    src = calloc(nl + 1, sizeof *src);
    if (!src) {
        st = aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        goto out;
    }
    P.cf = cf;
    for (i = 0; i < nl && !st; i++) {
        const char *s = L[i].text;
        size_t a = skipws(s, 0), we;
        P.L = &L[i];
        if (!s[a] || s[a] == '#')
            continue;
        if (L[i].indented) {
            /* a clause line; ';' separates several */
            static const char *const semi[] = { ";" };
            size_t b = strlen(s), c, w;
            if (!cf->nsteps || !src[cf->nsteps - 1].L) {
                st = perr(&P, a, "an indented clause must follow a step");
                break;
            }
            while (a < b && !st) {
                c = find_top(s, a, b, semi, 1, &w);
                st = parse_clause(&P, &cf->steps[cf->nsteps - 1], a, c);
                a = c + 1;
            }
            continue;
        }
        /* a directive ends the previous step's clause block */
        if (cf->nsteps && src[cf->nsteps - 1].L) {
            pctx Q = { cf, src[cf->nsteps - 1].L };
            st = finish_step(&Q, &cf->steps[cf->nsteps - 1], src[cf->nsteps - 1].lhs_off,
                             src[cf->nsteps - 1].rhs_off);
            src[cf->nsteps - 1].L = NULL;
            if (st)
                break;
        }
        we = word_end(s, a);
#define DIR(w) (we - a == strlen(w) && strncmp(s + a, w, strlen(w)) == 0)
        if (DIR("identity") || DIR("integral") || DIR("inequality") || DIR("limit")
            || DIR("asymptotic") || DIR("mc")) {
            int kind = DIR("identity") ? K_IDENTITY : DIR("integral") ? K_INTEGRAL
                     : DIR("inequality") ? K_INEQUALITY : DIR("limit") ? K_LIMIT
                     : DIR("asymptotic") ? K_ASYMPTOTIC : K_MC;
            size_t before = cf->nsteps, lo = 0, ro = 0;
            st = parse_step_header(&P, kind, we, &lo, &ro);
            if (!st && cf->nsteps > before) {
                src[cf->nsteps - 1].L = &L[i];
                src[cf->nsteps - 1].lhs_off = lo;
                src[cf->nsteps - 1].rhs_off = ro;
            }
        } else if (DIR("let"))
            st = parse_let(&P, we);
        else if (DIR("def"))
            st = parse_def(&P, we);
        else if (DIR("pointset"))
            st = parse_pointset(&P, we);
        else if (DIR("precision") || DIR("points") || DIR("seed")) {
            double v;
            if ((st = parse_number_at(&P, we, strlen(s), &v)))
                break;
            if (DIR("precision")) {
                if (v < 32 || v > 65536 || v != floor(v)) {
                    st = perr(&P, we, "precision must be a whole number of bits in 32..65536");
                    break;
                }
                cf->prec = (mpfr_prec_t) v;
            } else if (DIR("points")) {
                if (v < 1 || v > 100000 || v != floor(v)) {
                    st = perr(&P, we, "points must be a whole number in 1..100000");
                    break;
                }
                cf->points = (size_t) v;
            } else {
                if (v < 0 || v != floor(v)) {
                    st = perr(&P, we, "seed must be a non-negative integer");
                    break;
                }
                cf->seed = (unsigned long) v;
            }
        } else {
            st = perr(&P, a, "unknown directive (expected a step: identity, integral, "
                      "inequality, limit, asymptotic, mc; or precision, points, seed, let, "
                      "def, pointset)");
        }
#undef DIR
    }
    if (!st && cf->nsteps && src[cf->nsteps - 1].L) {
        pctx Q = { cf, src[cf->nsteps - 1].L };
        st = finish_step(&Q, &cf->steps[cf->nsteps - 1], src[cf->nsteps - 1].lhs_off,
                         src[cf->nsteps - 1].rhs_off);
    }
    if (!st && cf->nsteps == 0)
        st = aniso_error(ANISO_EFORMAT, "%s:1:1: no steps in the file", cf->file);
out:
    for (i = 0; i < nl; i++)
        lline_free(&L[i]);
    free(L);
    free(src);
    return st;
}

/* ---- Running ---------------------------------------------------------------------------------- */

/* Bind lets and point sets of cf into e. */
static void
bind_globals(claimfile *cf, aniso_expr *e)
{
    size_t i;
    if (!e)
        return;
    for (i = 0; i < cf->nlets; i++)
        aniso_expr_set_var(e, cf->lets[i].name, cf->lets[i].val);
    for (i = 0; i < cf->npsets; i++)
        aniso_expr_set_var(e, cf->psets[i].name, cf->psets[i].idx);
}

/* Mark the lets e uses. */
static void
mark_lets(claimfile *cf, const aniso_expr *e)
{
    size_t i;
    if (!e)
        return;
    for (i = 0; i < cf->nlets; i++)
        if (aniso_expr_uses_var(e, cf->lets[i].name))
            cf->lets[i].needed = 1;
}

/* Mark the lets a step needs, directly or through other lets. */
static void
mark_step_lets(claimfile *cf, const step *S)
{
    size_t i, k;
    for (i = 0; i < cf->nlets; i++)
        cf->lets[i].needed = 0;
    mark_lets(cf, S->lhs);
    mark_lets(cf, S->rhs);
    mark_lets(cf, S->over_lo);
    mark_lets(cf, S->over_hi);
    mark_lets(cf, S->coef);
    mark_lets(cf, S->expo);
    for (k = 0; k < S->nparams; k++) {
        mark_lets(cf, S->params[k].lo);
        mark_lets(cf, S->params[k].hi);
    }
    /* a let only uses earlier ones: one backward pass closes the set */
    for (i = cf->nlets; i-- > 0;)
        if (cf->lets[i].needed)
            mark_lets(cf, cf->lets[i].expr);
}

/* Evaluate the needed lets (in order) at precision p, if not already. */
static int
eval_lets(claimfile *cf, mpfr_prec_t p)
{
    size_t i;
    int st;
    for (i = 0; i < cf->nlets; i++) {
        let_entry *le = &cf->lets[i];
        if (le->vprec == p || !le->needed)
            continue;
        bind_globals(cf, le->expr);
        mpfr_set_prec(le->val, p);
        if ((st = aniso_expr_eval(le->expr, le->val)))
            return aniso_error_prefix(st, "let %s", le->name);
        le->vprec = p;
    }
    return ANISO_SUCCESS;
}

typedef struct {
    char *measured, *expected, *margin, *note, *method;
    double margin_value;
    int pass;
} verdict;

static void
vclear(verdict *v)
{
    free(v->measured);
    free(v->expected);
    free(v->margin);
    free(v->note);
    free(v->method);
    memset(v, 0, sizeof *v);
}

static void
vfail(verdict *v, const char *why)
{
    vclear(v);
    v->measured = fmt("error");
    v->expected = fmt("-");
    v->margin = fmt("-");
    v->note = fmt("%s", why);
    v->margin_value = -INFINITY;
    v->pass = 0;
}

static double
to_d(mpfr_srcptr x)
{
    return mpfr_get_d(x, MPFR_RNDN);
}

/* Draw the step's parameters (point i) into vals; returns a status. */
static int
draw_params(claimfile *cf, step *S, gsl_rng *r, mpfr_t *vals, mpfr_prec_t p)
{
    size_t k;
    int st;
    mpfr_t lo, hi;
    mpfr_inits2(p, lo, hi, (mpfr_ptr) 0);
    for (k = 0; k < S->nparams; k++) {
        param *pa = &S->params[k];
        double u = gsl_rng_uniform(r), a, b;
        bind_globals(cf, pa->lo);
        bind_globals(cf, pa->hi);
        if ((st = aniso_expr_eval(pa->lo, lo)) || (st = aniso_expr_eval(pa->hi, hi))) {
            mpfr_clears(lo, hi, (mpfr_ptr) 0);
            return aniso_error_prefix(st, "range of %s", pa->var);
        }
        a = to_d(lo);
        b = to_d(hi);
        mpfr_set_prec(vals[k], p);
        if (pa->mode == R_INT) {
            double fa = ceil(a), fb = floor(b);
            double m = fa + floor(u * (fb - fa + 1));
            if (fb < fa) {
                mpfr_clears(lo, hi, (mpfr_ptr) 0);
                return aniso_error(ANISO_EDOM, "range of %s holds no integer", pa->var);
            }
            if (m > fb)
                m = fb;
            mpfr_set_d(vals[k], m, MPFR_RNDN);
        } else if (pa->mode == R_LOG) {
            if (!(a > 0) || !(b > 0)) {
                mpfr_clears(lo, hi, (mpfr_ptr) 0);
                return aniso_error(ANISO_EDOM, "a log range of %s needs lo, hi > 0", pa->var);
            }
            mpfr_set_d(vals[k], exp(log(a) + u * (log(b) - log(a))), MPFR_RNDN);
        } else
            mpfr_set_d(vals[k], a + u * (b - a), MPFR_RNDN);
    }
    mpfr_clears(lo, hi, (mpfr_ptr) 0);
    return ANISO_SUCCESS;
}

static void
bind_params(step *S, aniso_expr *e, mpfr_t *vals)
{
    size_t k;
    if (!e)
        return;
    for (k = 0; k < S->nparams; k++)
        aniso_expr_set_var(e, S->params[k].var, vals[k]);
}

static char *
point_text(step *S, mpfr_t *vals)
{
    char buf[512];
    size_t k, len = 0;
    buf[0] = '\0';
    for (k = 0; k < S->nparams && len + 40 < sizeof buf; k++)
        len += (size_t) snprintf(buf + len, sizeof buf - len, "%s%s=%.10g", k ? ", " : "",
                                 S->params[k].var, to_d(vals[k]));
    return fmt("%s", buf);
}

static const char *
method_name(const step *S)
{
    switch (S->kind) {
    case K_IDENTITY: return "identity";
    case K_INTEGRAL: return "integral";
    case K_INEQUALITY: return "inequality";
    case K_LIMIT: return "limit";
    case K_MC: return "mc";
    default: return S->bound_o ? "asymptotic(O)" : "asymptotic(Theta)";
    }
}

/* identity, integral, inequality: random points. */
static int
run_points(claimfile *cf, step *S, size_t index, verdict *v)
{
    mpfr_prec_t p = S->prec;
    size_t npts = S->nparams ? S->points : 1, i;
    mpfr_t *vals, L, R, d, sc;
    gsl_rng *r = aniso_rng_alloc(S->seed, index);
    double worst = S->kind == K_INEQUALITY ? INFINITY : 0, qerr = 0;
    char *worst_pt = NULL;
    int st = ANISO_SUCCESS, nan = 0;
    static const char *const cmps[] = { "<=", "<", ">=", ">" };

    vals = calloc(S->nparams + 1, sizeof *vals);
    if (!r || !vals) {
        gsl_rng_free(r);
        free(vals);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    for (i = 0; i < S->nparams; i++)
        mpfr_init2(vals[i], p);
    mpfr_inits2(p, L, R, d, sc, (mpfr_ptr) 0);
    bind_globals(cf, S->lhs);
    bind_globals(cf, S->rhs);
    bind_params(S, S->lhs, vals);
    bind_params(S, S->rhs, vals);
    for (i = 0; i < npts && !st; i++) {
        double m;
        aniso_expr_stats es;
        if ((st = draw_params(cf, S, r, vals, p)))
            break;
        if ((st = aniso_expr_eval(S->lhs, L)))
            break;
        aniso_expr_get_stats(S->lhs, &es);
        if (es.max_relerr > qerr || isnan(es.max_relerr))
            qerr = es.max_relerr;
        if ((st = aniso_expr_eval(S->rhs, R)))
            break;
        aniso_expr_get_stats(S->rhs, &es);
        if (es.max_relerr > qerr || isnan(es.max_relerr))
            qerr = es.max_relerr;
        if (mpfr_nan_p(L) || mpfr_nan_p(R)) {
            nan = 1;
            free(worst_pt);
            worst_pt = point_text(S, vals);
            break;
        }
        /* scale: max(|L|, |R|) */
        mpfr_abs(sc, L, MPFR_RNDN);
        mpfr_abs(d, R, MPFR_RNDN);
        mpfr_max(sc, sc, d, MPFR_RNDN);
        if (S->kind == K_INEQUALITY) {
            /* slack = (R - L) for <=, < ; (L - R) for >=, > ; over the scale */
            if (S->cmp <= CMP_LT)
                mpfr_sub(d, R, L, MPFR_RNDN);
            else
                mpfr_sub(d, L, R, MPFR_RNDN);
            if (!mpfr_zero_p(sc))
                mpfr_div(d, d, sc, MPFR_RNDN);
            m = to_d(d);
            if (m < worst) {
                worst = m;
                free(worst_pt);
                worst_pt = point_text(S, vals);
            }
        } else {
            mpfr_sub(d, L, R, MPFR_RNDN);
            mpfr_abs(d, d, MPFR_RNDN);
            if (S->rel && !mpfr_zero_p(sc))
                mpfr_div(d, d, sc, MPFR_RNDN);
            m = to_d(d);
            if (m > worst || i == 0) {
                worst = m;
                free(worst_pt);
                worst_pt = point_text(S, vals);
            }
        }
    }
    if (st) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s%s%s", aniso_error_message(), worst_pt ? " at " : "",
                 worst_pt ? worst_pt : "");
        vfail(v, msg);
        st = ANISO_SUCCESS;
    } else if (nan) {
        char msg[600];
        snprintf(msg, sizeof msg, "a side is NaN at %s", worst_pt ? worst_pt : "the point");
        vfail(v, msg);
    } else if (S->kind == K_INEQUALITY) {
        int strict = S->cmp == CMP_LT || S->cmp == CMP_GT;
        v->pass = strict ? worst > 0 : worst >= 0;
        v->margin_value = worst;
        v->measured = fmt("min slack %.3g", worst);
        v->expected = fmt("LHS %s RHS at %zu point%s", cmps[S->cmp], npts, npts == 1 ? "" : "s");
        v->margin = fmt("%.3g", worst);
        v->note = fmt("worst point %s; slack = (RHS - LHS) / max(|LHS|, |RHS|)",
                      worst_pt && *worst_pt ? worst_pt : "(no parameters)");
    } else {
        double dig = worst > 0 ? log10(S->tol / worst) : INFINITY;
        v->pass = worst <= S->tol;
        if (S->kind == K_INTEGRAL && qerr > S->tol) {
            v->pass = 0;
            dig = fmin(dig, log10(S->tol / qerr));
        }
        v->margin_value = dig;
        v->measured = fmt("%.3g", worst);
        v->expected = fmt("<= %.3g %s at %zu point%s", S->tol, S->rel ? "rel" : "abs", npts,
                          npts == 1 ? "" : "s");
        v->margin = isinf(dig) ? fmt("exact") : fmt("%.1f digits", dig);
        v->note = fmt("worst point %s; largest integral error estimate %.3g (relative)",
                      worst_pt && *worst_pt ? worst_pt : "(no parameters)", qerr);
    }
    for (i = 0; i < S->nparams; i++)
        mpfr_clear(vals[i]);
    free(vals);
    free(worst_pt);
    mpfr_clears(L, R, d, sc, (mpfr_ptr) 0);
    gsl_rng_free(r);
    return st;
}

/* The sweep of a limit or asymptotic step: V_i geometric from the near
 * end to the far end. */
static int
sweep_values(claimfile *cf, step *S, mpfr_prec_t p, mpfr_t lo, mpfr_t hi)
{
    int st;
    if (S->over_lo) {
        bind_globals(cf, S->over_lo);
        bind_globals(cf, S->over_hi);
        if ((st = aniso_expr_eval(S->over_lo, lo)) || (st = aniso_expr_eval(S->over_hi, hi)))
            return aniso_error_prefix(st, "sweep range");
    } else {
        /* defaults: asymptotic 2^100..2^400 (or the inverses); limits
         * 2^50..2^200 */
        long a = S->kind == K_ASYMPTOTIC ? 100 : 50, b = S->kind == K_ASYMPTOTIC ? 400 : 200;
        mpfr_set_ui(lo, 1, MPFR_RNDN);
        mpfr_set_ui(hi, 1, MPFR_RNDN);
        mpfr_mul_2si(lo, lo, S->to_zero ? -a : a, MPFR_RNDN);
        mpfr_mul_2si(hi, hi, S->to_zero ? -b : b, MPFR_RNDN);
    }
    (void) p;
    if (mpfr_sgn(lo) <= 0 || mpfr_sgn(hi) <= 0 || !mpfr_number_p(lo) || !mpfr_number_p(hi))
        return aniso_error(ANISO_EDOM, "the sweep range must be positive and finite");
    return ANISO_SUCCESS;
}

/* f at the sweep's points into vals[]; at precision p. */
static int
eval_sweep(claimfile *cf, step *S, mpfr_prec_t p, size_t n, mpfr_t *xs, mpfr_t *fs)
{
    mpfr_t lo, hi, ratio;
    size_t i;
    int st;
    mpfr_inits2(p, lo, hi, ratio, (mpfr_ptr) 0);
    if ((st = sweep_values(cf, S, p, lo, hi)))
        goto out;
    mpfr_div(ratio, hi, lo, MPFR_RNDN);
    mpfr_log(ratio, ratio, MPFR_RNDN);
    mpfr_div_ui(ratio, ratio, (unsigned long) (n - 1), MPFR_RNDN);
    bind_globals(cf, S->lhs);
    for (i = 0; i < n; i++) {
        mpfr_set_prec(xs[i], p);
        mpfr_set_prec(fs[i], p);
        mpfr_mul_ui(xs[i], ratio, (unsigned long) i, MPFR_RNDN);
        mpfr_exp(xs[i], xs[i], MPFR_RNDN);
        mpfr_mul(xs[i], xs[i], lo, MPFR_RNDN);
        aniso_expr_set_var(S->lhs, S->var, xs[i]);
        if ((st = aniso_expr_eval(S->lhs, fs[i]))) {
            aniso_error_prefix(st, "at %s = %.6g", S->var, to_d(xs[i]));
            goto out;
        }
    }
out:
    mpfr_clears(lo, hi, ratio, (mpfr_ptr) 0);
    return st;
}

/* Evaluate the sweep, checking its far end and its middle against
 * p + p/2 bits and doubling p while they disagree by more than
 * rel_needed (cancellation, or a base rounded before a large power). */
static int
stable_sweep(claimfile *cf, step *S, size_t n, mpfr_t *xs, mpfr_t *fs, double rel_needed,
             mpfr_prec_t *p_used)
{
    mpfr_prec_t p = S->prec;
    int st;
    for (;;) {
        mpfr_t f2, d;
        mpfr_prec_t p2 = p + p / 2;
        if ((st = eval_sweep(cf, S, p, n, xs, fs)))
            return st;
        mpfr_inits2(p2, f2, d, (mpfr_ptr) 0);
        if ((st = eval_lets(cf, p2)))
            goto done;
        bind_globals(cf, S->lhs);
        {
            size_t which[2], k;
            mpfr_t x2, dk;
            which[0] = n - 1;
            which[1] = n / 2;
            mpfr_init2(x2, p2);
            mpfr_init2(dk, p2);
            mpfr_set_zero(d, 1);
            for (k = 0; k < 2 && !st; k++) {
                mpfr_set(x2, xs[which[k]], MPFR_RNDN);
                aniso_expr_set_var(S->lhs, S->var, x2);
                st = aniso_expr_eval(S->lhs, f2);
                if (st)
                    break;
                mpfr_sub(dk, f2, fs[which[k]], MPFR_RNDN);
                if (!mpfr_zero_p(f2))
                    mpfr_div(dk, dk, f2, MPFR_RNDN);
                mpfr_abs(dk, dk, MPFR_RNDN);
                mpfr_max(d, d, dk, MPFR_RNDN);
            }
            aniso_expr_set_var(S->lhs, S->var, NULL);
            mpfr_clears(x2, dk, (mpfr_ptr) 0);
        }
        if (st)
            goto done;
    done:
        {
            int ok = !st && mpfr_cmp_d(d, rel_needed) <= 0;
            mpfr_clears(f2, d, (mpfr_ptr) 0);
            if (st)
                return st;
            if ((st = eval_lets(cf, p)))
                return st;
            if (ok) {
                *p_used = p;
                return ANISO_SUCCESS;
            }
        }
        if (p >= 8192)
            return aniso_error(ANISO_ENOCONV, "the value at the far end of the sweep is not "
                               "stable even at %ld bits", (long) p);
        p *= 2;
        if ((st = eval_lets(cf, p)))
            return st;
    }
}

static int
run_limit(claimfile *cf, step *S, verdict *v)
{
    size_t n = S->points < 3 ? 3 : S->points, i;
    mpfr_t *xs = calloc(n, sizeof *xs), *fs = calloc(n, sizeof *fs), L, d;
    mpfr_prec_t pu = S->prec;
    double err_first = 0, err_last = 0;
    int st, falls = 1;
    if (!xs || !fs) {
        free(xs);
        free(fs);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    for (i = 0; i < n; i++) {
        mpfr_init2(xs[i], 64);
        mpfr_init2(fs[i], 64);
    }
    mpfr_inits2(64, L, d, (mpfr_ptr) 0);
    st = stable_sweep(cf, S, n, xs, fs, S->tol / 16, &pu);
    if (!st) {
        mpfr_set_prec(L, pu);
        mpfr_set_prec(d, pu);
        bind_globals(cf, S->rhs);
        st = aniso_expr_eval(S->rhs, L);
    }
    if (st) {
        vfail(v, aniso_error_message());
        st = ANISO_SUCCESS;
    } else {
        for (i = 0; i < n; i++) {
            double e;
            mpfr_sub(d, fs[i], L, MPFR_RNDN);
            mpfr_abs(d, d, MPFR_RNDN);
            if (S->rel && !mpfr_zero_p(L))
                mpfr_div(d, d, L, MPFR_RNDN);
            e = to_d(d);
            if (i == 0)
                err_first = e;
            else if (e > err_last * (1 + 1e-9) && err_last > S->tol * 1e-6)
                falls = 0;
            err_last = e;
        }
        v->pass = err_last <= S->tol && (falls || err_first <= S->tol) && !isnan(err_last);
        v->margin_value = err_last > 0 ? log10(S->tol / err_last) : INFINITY;
        v->measured = fmt("%.3g", err_last);
        v->expected = fmt("<= %.3g %s as %s -> %s", S->tol, S->rel ? "rel" : "abs", S->var,
                          S->to_zero ? "0" : "inf");
        v->margin = isinf(v->margin_value) ? fmt("exact") : fmt("%.1f digits", v->margin_value);
        v->note = fmt("error %.3g at %s = %.4g falling to %.3g at %s = %.4g (%zu points, %ld "
                      "bits)%s", err_first, S->var, to_d(xs[0]), err_last, S->var,
                      to_d(xs[n - 1]), n, (long) pu, falls ? "" : "; the error does not fall");
    }
    for (i = 0; i < n; i++) {
        mpfr_clear(xs[i]);
        mpfr_clear(fs[i]);
    }
    free(xs);
    free(fs);
    mpfr_clears(L, d, (mpfr_ptr) 0);
    return st;
}

static int
run_asymptotic(claimfile *cf, step *S, verdict *v)
{
    size_t n = S->points < 4 ? 4 : S->points, i;
    mpfr_t *xs = calloc(n, sizeof *xs), *fs = calloc(n, sizeof *fs), t;
    double *tt = calloc(n, sizeof *tt), *yy = calloc(n, sizeof *yy), P = 0, C = 1;
    aniso_rate_fit_result fits[3];
    mpfr_prec_t pu = S->prec;
    int st, qbest, sign = 0;
    if (!xs || !fs || !tt || !yy) {
        free(xs);
        free(fs);
        free(tt);
        free(yy);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    for (i = 0; i < n; i++) {
        mpfr_init2(xs[i], 64);
        mpfr_init2(fs[i], 64);
    }
    mpfr_init2(t, 64);
    /* the fit needs about 12 good digits */
    st = stable_sweep(cf, S, n, xs, fs, 1e-12, &pu);
    if (!st) {
        mpfr_set_prec(t, pu);
        bind_globals(cf, S->expo);
        bind_globals(cf, S->coef);
        st = aniso_expr_eval(S->expo, t);
        P = to_d(t);
        if (!st)
            st = aniso_expr_eval(S->coef, t);
        C = to_d(t);
    }
    for (i = 0; i < n && !st; i++) {
        int sg = mpfr_sgn(fs[i]);
        if (sg == 0 || !mpfr_number_p(fs[i])) {
            st = aniso_error(ANISO_EDOM, "the expression is %s at %s = %.6g",
                             mpfr_nan_p(fs[i]) ? "NaN" : "zero or infinite", S->var,
                             to_d(xs[i]));
            break;
        }
        if (sign && sg != sign) {
            st = aniso_error(ANISO_EDOM, "the expression changes sign along the sweep");
            break;
        }
        sign = sg;
        mpfr_log(t, xs[i], MPFR_RNDN);
        tt[i] = to_d(t);
        mpfr_abs(t, fs[i], MPFR_RNDN);
        mpfr_log(t, t, MPFR_RNDN);
        yy[i] = to_d(t);
    }
    if (!st)
        st = aniso_rate_fit_best(tt, yy, n, fits, &qbest);
    if (st) {
        vfail(v, aniso_error_message());
        st = ANISO_SUCCESS;
    } else {
        int q = S->q <= 2 ? S->q : 2;
        double s, perr, cfit, crel = 0;
        if (S->bound_o) {
            /* f = O(V^P (log V)^Q): the best fit decays faster than V^P
             * (exponent below P as V -> inf, above it as V -> 0), or at
             * the rate P with a log power of at most Q */
            q = qbest;
            s = fits[q].s;
            perr = S->to_zero ? P - s : s - P;
            v->pass = perr < -S->tol || (fabs(perr) <= S->tol && qbest <= S->q);
            v->margin_value = S->tol - perr;
        } else {
            /* Theta: the exponent at the claimed log power, and that log
             * power the best of q = 0, 1, 2 */
            s = fits[q].s;
            perr = s - P;
            v->pass = fabs(perr) <= S->tol && qbest == S->q;
            v->margin_value = S->tol - fabs(perr);
            if (qbest != S->q) {
                /* the log power is wrong: show the best fit, and a margin
                 * below zero whatever the exponent's agreement */
                q = qbest;
                s = fits[q].s;
                v->margin_value = -1;
            }
        }
        cfit = exp(fits[q].a) * sign;
        if (S->has_coef) {
            crel = fabs(cfit - C) / fabs(C);
            if (!(crel <= S->ctol))
                v->pass = 0;
        }
        v->measured = S->has_coef ? fmt("p=%.5f q=%d C=%.6g", s, qbest, cfit)
                                  : fmt("p=%.5f q=%d", s, qbest);
        {
            char ptxt[64];
            long num, den;
            /* show P as a fraction when it is one */
            double a = fabs(P);
            den = 1;
            for (den = 1; den <= 1000; den++) {
                num = lround(a * (double) den);
                if (fabs(a * (double) den - (double) num) < 1e-9)
                    break;
            }
            if (den <= 1000 && den > 1)
                snprintf(ptxt, sizeof ptxt, "%s%ld/%ld", P < 0 ? "-" : "", num, den);
            else
                snprintf(ptxt, sizeof ptxt, "%.6g", P);
            v->expected = S->has_coef
                ? fmt("%sp=%s q=%d C=%.6g (p +- %g, C +- %g rel)", S->bound_o ? "O: " : "",
                      ptxt, S->q, C, S->tol, S->ctol)
                : fmt("%sp=%s q=%d (p +- %g)", S->bound_o ? "O: " : "", ptxt, S->q, S->tol);
        }
        v->margin = !S->bound_o && qbest != S->q ? fmt("log power %d, not %d", qbest, S->q)
                                                  : fmt("%.4f", v->margin_value);
        v->note = fmt("fit ln|f| = a + p ln %s + q ln(|ln %s| + c0) over %s = %.4g .. %.4g "
                      "(%zu points, %ld bits): residuals q=0 %.2g, q=1 %.2g, q=2 %.2g%s%s",
                      S->var, S->var, S->var, to_d(xs[0]), to_d(xs[n - 1]), n, (long) pu,
                      fits[0].rms, fits[1].rms, fits[2].rms,
                      S->has_coef ? "; constant relative error " : "",
                      S->has_coef ? "" : "");
        if (S->has_coef) {
            char *nn = fmt("%s%.3g", v->note, crel);
            free(v->note);
            v->note = nn;
        }
    }
    for (i = 0; i < n; i++) {
        mpfr_clear(xs[i]);
        mpfr_clear(fs[i]);
    }
    free(xs);
    free(fs);
    free(tt);
    free(yy);
    mpfr_clear(t);
    return st;
}

static int
run_mc(claimfile *cf, step *S, size_t index, verdict *v)
{
    mpfr_prec_t p = S->prec;
    mpfr_t *vals, f, E;
    gsl_rng *r = aniso_rng_alloc(S->seed, index);
    double mean = 0, m2 = 0, se, zs, e;
    size_t i, nsamp = S->samples;
    int st = ANISO_SUCCESS, enumerate = 0;
    vals = calloc(S->nparams + 1, sizeof *vals);
    if (!r || !vals) {
        gsl_rng_free(r);
        free(vals);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    for (i = 0; i < S->nparams; i++)
        mpfr_init2(vals[i], p);
    mpfr_inits2(p, f, E, (mpfr_ptr) 0);
    bind_globals(cf, S->lhs);
    bind_globals(cf, S->rhs);
    bind_params(S, S->lhs, vals);
    st = aniso_expr_eval(S->rhs, E);
    /* When every variable ranges over integers and there are at most
     * `samples` combinations (realisation indices), enumerate them once
     * each instead of drawing with replacement: the standard error is then
     * that of independent realisations, not inflated by repeated draws. */
    if (!st) {
        size_t k, total = 1;
        int all_int = 1;
        mpfr_t lo, hi;
        mpfr_inits2(p, lo, hi, (mpfr_ptr) 0);
        for (k = 0; k < S->nparams && !st; k++) {
            double a, b;
            if (S->params[k].mode != R_INT) {
                all_int = 0;
                break;
            }
            bind_globals(cf, S->params[k].lo);
            bind_globals(cf, S->params[k].hi);
            if ((st = aniso_expr_eval(S->params[k].lo, lo))
                || (st = aniso_expr_eval(S->params[k].hi, hi)))
                break;
            a = ceil(to_d(lo));
            b = floor(to_d(hi));
            S->params[k].elo = a;
            S->params[k].ecount = b >= a ? (size_t) (b - a + 1) : 0;
            if (S->params[k].ecount == 0 || total > S->samples / S->params[k].ecount + 1)
                all_int = 0;
            else
                total *= S->params[k].ecount;
        }
        mpfr_clears(lo, hi, (mpfr_ptr) 0);
        if (!st && all_int && total <= S->samples) {
            enumerate = 1;
            nsamp = total;
        }
    }
    for (i = 0; i < nsamp && !st; i++) {
        double x, dlt;
        if (enumerate) {
            size_t k, rest = i;
            for (k = 0; k < S->nparams; k++) {
                mpfr_set_prec(vals[k], p);
                mpfr_set_d(vals[k], S->params[k].elo + (double) (rest % S->params[k].ecount),
                           MPFR_RNDN);
                rest /= S->params[k].ecount;
            }
        } else if ((st = draw_params(cf, S, r, vals, p)))
            break;
        if ((st = aniso_expr_eval(S->lhs, f)))
            break;
        x = to_d(f);
        dlt = x - mean;
        mean += dlt / (double) (i + 1);
        m2 += dlt * (x - mean);
    }
    if (st) {
        vfail(v, aniso_error_message());
        st = ANISO_SUCCESS;
    } else {
        e = to_d(E);
        se = sqrt(m2 / (double) (nsamp - 1) / (double) nsamp);
        zs = se > 0 ? fabs(mean - e) / se : (mean == e ? 0 : INFINITY);
        v->pass = zs <= S->z && isfinite(mean);
        v->margin_value = S->z - zs;
        v->measured = fmt("%.6g +- %.2g", mean, se);
        v->expected = fmt("%.6g (within %g SE)", e, S->z);
        v->margin = fmt("%.2f SE", v->margin_value);
        v->note = fmt("%zu %s at %ld bits, |mean - expected| = %.2f standard errors",
                      nsamp, enumerate ? "values enumerated" : "random samples", (long) p, zs);
    }
    for (i = 0; i < S->nparams; i++)
        mpfr_clear(vals[i]);
    free(vals);
    mpfr_clears(f, E, (mpfr_ptr) 0);
    gsl_rng_free(r);
    return st;
}

static int
add_row(aniso_prove_table *t, const char *file, const step *S, verdict *v, double secs)
{
    aniso_prove_row *r;
    if (t->n == t->cap) {
        size_t nc = t->cap ? 2 * t->cap : 32;
        aniso_prove_row *nr = realloc(t->rows, nc * sizeof *nr);
        if (!nr)
            return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
        t->rows = nr;
        t->cap = nc;
    }
    r = &t->rows[t->n];
    memset(r, 0, sizeof *r);
    r->file = strdup(file);
    r->step = strdup(S->name);
    r->method = strdup(method_name(S));
    r->measured = v->measured ? v->measured : strdup("");
    r->expected = v->expected ? v->expected : strdup("");
    r->margin = v->margin ? v->margin : strdup("");
    r->note = v->note ? v->note : strdup("");
    v->measured = v->expected = v->margin = v->note = NULL;
    r->margin_value = v->margin_value;
    r->pass = v->pass;
    r->line = S->line;
    r->seconds = secs;
    if (!r->file || !r->step || !r->method || !r->measured || !r->expected || !r->margin
        || !r->note) {
        row_clear(r);
        return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
    }
    t->n++;
    return ANISO_SUCCESS;
}

int
aniso_prove_text(aniso_prove_table *t, const char *name, const char *text)
{
    claimfile cf;
    size_t i;
    int st;

    memset(&cf, 0, sizeof cf);
    cf.file = name;
    cf.prec = 256;
    cf.points = 32;
    cf.seed = 1;
    if (!(cf.defs = aniso_expr_defs_alloc()))
        return ANISO_ENOMEM;
    if ((st = register_cfuncs(&cf)) || (st = parse_file(&cf, text))) {
        claimfile_free(&cf);
        return st;
    }
    for (i = 0; i < cf.nsteps && !st; i++) {
        step *S = &cf.steps[i];
        verdict v;
        clock_t c0 = clock();
        memset(&v, 0, sizeof v);
        mark_step_lets(&cf, S);
        st = eval_lets(&cf, S->prec);
        if (st) {
            vfail(&v, aniso_error_message());
            st = ANISO_SUCCESS;
        } else {
            switch (S->kind) {
            case K_IDENTITY: case K_INTEGRAL: case K_INEQUALITY:
                st = run_points(&cf, S, i, &v);
                break;
            case K_LIMIT:
                st = run_limit(&cf, S, &v);
                break;
            case K_ASYMPTOTIC:
                st = run_asymptotic(&cf, S, &v);
                break;
            default:
                st = run_mc(&cf, S, i, &v);
                break;
            }
        }
        if (!st)
            st = add_row(t, name, S, &v, (double) (clock() - c0) / CLOCKS_PER_SEC);
        vclear(&v);
    }
    claimfile_free(&cf);
    return st;
}

int
aniso_prove_file(aniso_prove_table *t, const char *path)
{
    FILE *fp = fopen(path, "rb");
    char *buf = NULL;
    size_t len = 0, cap = 0, got;
    int st;
    if (!fp)
        return aniso_error(ANISO_EIO, "%s: cannot open: %s", path, strerror(errno));
    for (;;) {
        if (len + 4096 + 1 > cap) {
            char *nb;
            cap = cap ? 2 * cap : 16384;
            if (cap > (size_t) 64 << 20) {
                free(buf);
                fclose(fp);
                return aniso_error(ANISO_EIO, "%s: file too large", path);
            }
            nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(fp);
                return aniso_error(ANISO_ENOMEM, "aniso_prove: out of memory");
            }
            buf = nb;
        }
        got = fread(buf + len, 1, 4096, fp);
        len += got;
        if (got < 4096)
            break;
    }
    if (ferror(fp)) {
        free(buf);
        fclose(fp);
        return aniso_error(ANISO_EIO, "%s: read error", path);
    }
    fclose(fp);
    buf[len] = '\0';
    if (strlen(buf) != len) {
        free(buf);
        return aniso_error(ANISO_EFORMAT, "%s:1:1: the file contains a NUL byte", path);
    }
    st = aniso_prove_text(t, path, buf);
    free(buf);
    return st;
}
