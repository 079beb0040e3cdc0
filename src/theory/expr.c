/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr.c: parser and MPFR evaluator of the claim expression language (see
 * expr.h).
 *
 * Parsing builds a tree of nodes that still carry names; resolve() then
 * binds every variable to a slot (the free-variable table, the variable of
 * an enclosing int/sum/prod, or a parameter of a defined function) and
 * expands each call of a defined function into a private copy of its body,
 * so that the tree stays a tree and every node can own its scratch value:
 * evaluation allocates nothing except the quadrature workspaces of int().
 */
#include <config.h>

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../core/error.h"
#include "expr.h"
#include "quad.h"
#include "certify.h"

typedef enum {
    N_NUM, N_PI, N_INF, N_VAR, N_NEG, N_ADD, N_SUB, N_MUL, N_DIV, N_POW,
    N_FUNC, N_INT, N_SUM, N_PROD, N_CALL, N_CFUNC
} ntype;

enum {
    F_SIN, F_COS, F_TAN, F_ATAN, F_SINH, F_COSH, F_TANH, F_ASINH, F_EXP, F_LOG,
    F_SQRT, F_ABS, F_FLOOR, F_SINC, F_GAMMA, F_LNGAMMA, F_BESSELJ, F_BESSELY,
    F_BESSELJZERO, F_MIN, F_MAX, F_BJ2INT, F_INT, F_SUM, F_PROD
};

typedef struct {
    const char *name;
    int id;
    int min_args, max_args;  /* max -1: unlimited */
} builtin;

static const builtin builtins[] = {
    { "sin", F_SIN, 1, 1 }, { "cos", F_COS, 1, 1 }, { "tan", F_TAN, 1, 1 },
    { "atan", F_ATAN, 1, 1 }, { "sinh", F_SINH, 1, 1 }, { "cosh", F_COSH, 1, 1 },
    { "tanh", F_TANH, 1, 1 }, { "asinh", F_ASINH, 1, 1 }, { "exp", F_EXP, 1, 1 },
    { "log", F_LOG, 1, 1 }, { "ln", F_LOG, 1, 1 }, { "sqrt", F_SQRT, 1, 1 },
    { "abs", F_ABS, 1, 1 }, { "floor", F_FLOOR, 1, 1 }, { "sinc", F_SINC, 1, 1 },
    { "gamma", F_GAMMA, 1, 1 }, { "lngamma", F_LNGAMMA, 1, 1 },
    { "besselj", F_BESSELJ, 2, 2 }, { "bessely", F_BESSELY, 2, 2 },
    { "besseljzero", F_BESSELJZERO, 2, 2 }, { "min", F_MIN, 1, -1 },
    { "max", F_MAX, 1, -1 }, { "besselj2int", F_BJ2INT, 4, 4 },
    { "int", F_INT, 4, -1 }, { "sum", F_SUM, 4, 4 }, { "prod", F_PROD, 4, 4 },
    { NULL, 0, 0, 0 }
};

typedef struct node node;

/* A defined function: parameter names and the unresolved body. */
typedef struct {
    char *name;
    char **params;
    size_t nparams;
    node *body;
    char *text;
} udef;

typedef struct {
    char *name;
    int nargs;
    aniso_expr_cfunc fn;
    void *data;
} cfunc;

struct aniso_expr_defs {
    udef **defs;
    size_t ndefs;
    cfunc *cfuncs;
    size_t ncfuncs;
};

struct node {
    ntype type;
    size_t col;              /* 1-based column of the node's first character */
    size_t start, end;       /* span in the text (byte offsets) */
    char *name;              /* NUM: text; VAR: name; FUNC/CALL/CFUNC: name; INT/SUM/PROD: variable */
    int fid;
    node **kids;
    size_t nkids;
    mpfr_t val;
    mpfr_prec_t cprec;       /* NUM, N_PI: precision of the cached value */
    mpfr_srcptr *slot;       /* VAR: where its value pointer lives */
    mpfr_srcptr bind;        /* INT/SUM/PROD: current value of the bound variable */
    mpfr_t loopv;            /* SUM/PROD: the loop variable */
    mpfr_srcptr *args;       /* CALL: parameter values; CFUNC: argument pointers */
    node *body;              /* CALL: the resolved copy of the body */
    const udef *def;
    const cfunc *cf;
    aniso_quad_workspace *qw;
};

typedef struct {
    char *name;
    size_t col;
    mpfr_srcptr value;
} freevar;

struct aniso_expr {
    char *text;
    node *root;
    freevar **vars;
    size_t nvars;
    const aniso_expr_defs *defs;
    aniso_expr_stats stats;
    size_t nresolved;        /* nodes visited by resolve (the expanded size) */
    double deadline;         /* CPU seconds (clock()) after which eval stops; 0: none */
    unsigned tick;           /* evaluations since the last look at the clock */
    int timed_out;           /* the last evaluation stopped at the deadline */
};

/* ---- Nodes ------------------------------------------------------------- */

static node *
node_new(ntype type, size_t start)
{
    node *n = calloc(1, sizeof *n);
    if (!n)
        return NULL;
    n->type = type;
    n->start = start;
    n->col = start + 1;
    mpfr_init2(n->val, 64);
    mpfr_init2(n->loopv, 64);
    return n;
}

static void
node_free(node *n)
{
    size_t i;
    if (!n)
        return;
    for (i = 0; i < n->nkids; i++)
        node_free(n->kids[i]);
    free(n->kids);
    node_free(n->body);
    free(n->name);
    free(n->args);
    mpfr_clear(n->val);
    mpfr_clear(n->loopv);
    aniso_quad_free(n->qw);
    free(n);
}

static int
node_add_kid(node *n, node *k)
{
    node **nk = realloc(n->kids, (n->nkids + 1) * sizeof *nk);
    if (!nk)
        return ANISO_ENOMEM;
    n->kids = nk;
    n->kids[n->nkids++] = k;
    return ANISO_SUCCESS;
}

/* Deep copy of an unresolved tree. */
static node *
node_clone(const node *s)
{
    node *n;
    size_t i;
    if (!s)
        return NULL;
    n = node_new(s->type, s->start);
    if (!n)
        return NULL;
    n->col = s->col;
    n->end = s->end;
    n->fid = s->fid;
    n->def = s->def;
    n->cf = s->cf;
    if (s->name && !(n->name = strdup(s->name))) {
        node_free(n);
        return NULL;
    }
    for (i = 0; i < s->nkids; i++) {
        node *k = node_clone(s->kids[i]);
        if (!k || node_add_kid(n, k)) {
            node_free(k);
            node_free(n);
            return NULL;
        }
    }
    return n;
}

/* ---- Parser ------------------------------------------------------------ */

typedef struct {
    const char *s;
    size_t pos;
    size_t base;         /* column offset of s within the caller's text */
    const aniso_expr_defs *defs;
    const char *const *locals;  /* names that are not functions (def params) */
    size_t nlocals;
    int status;
    size_t errcol;
    unsigned depth;      /* current recursion depth of parse_expr/parse_unary */
    size_t nodes;        /* operator nodes made so far */
} parser;

static int
perr(parser *P, size_t pos, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static int
perr(parser *P, size_t pos, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    if (P->status)
        return P->status;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    P->errcol = P->base + pos + 1;
    P->status = aniso_error(ANISO_EFORMAT, "column %zu: %s", P->errcol, msg);
    return P->status;
}

static void
skip_ws(parser *P)
{
    while (P->s[P->pos] == ' ' || P->s[P->pos] == '\t')
        P->pos++;
}

static int
is_ident_start(int c)
{
    return isalpha(c) || c == '_';
}

static int
is_ident(int c)
{
    return isalnum(c) || c == '_';
}

static const builtin *
find_builtin(const char *name)
{
    const builtin *b;
    for (b = builtins; b->name; b++)
        if (strcmp(b->name, name) == 0)
            return b;
    return NULL;
}

static const udef *
find_def(const aniso_expr_defs *d, const char *name)
{
    size_t i;
    if (!d)
        return NULL;
    for (i = 0; i < d->ndefs; i++)
        if (strcmp(d->defs[i]->name, name) == 0)
            return d->defs[i];
    return NULL;
}

static const cfunc *
find_cfunc(const aniso_expr_defs *d, const char *name)
{
    size_t i;
    if (!d)
        return NULL;
    for (i = 0; i < d->ncfuncs; i++)
        if (strcmp(d->cfuncs[i].name, name) == 0)
            return &d->cfuncs[i];
    return NULL;
}

static node *parse_expr(parser *P);

/* A short description of what is at pos, for messages. */
static void
describe(const parser *P, size_t pos, char *buf, size_t size)
{
    const char *p = P->s + pos;
    size_t n = 0;
    if (!*p) {
        snprintf(buf, size, "end of expression");
        return;
    }
    if (is_ident(*p)) {
        while (is_ident(p[n]) && n < 24)
            n++;
    } else
        n = 1;
    snprintf(buf, size, "'%.*s'", (int) n, p);
}

static node *
parse_number(parser *P)
{
    size_t st = P->pos, i = P->pos;
    node *n;
    while (isdigit((unsigned char) P->s[i]))
        i++;
    if (P->s[i] == '.') {
        i++;
        while (isdigit((unsigned char) P->s[i]))
            i++;
    }
    if (i == st + 1 && P->s[st] == '.') {
        perr(P, st, "a number needs digits");
        return NULL;
    }
    if (P->s[i] == 'e' || P->s[i] == 'E') {
        size_t j = i + 1;
        if (P->s[j] == '+' || P->s[j] == '-')
            j++;
        if (isdigit((unsigned char) P->s[j])) {
            while (isdigit((unsigned char) P->s[j]))
                j++;
            i = j;
        } else {
            perr(P, i, "malformed exponent in number");
            return NULL;
        }
    }
    if (is_ident_start((unsigned char) P->s[i])) {
        perr(P, i, "unexpected '%c' after a number (missing operator?)", P->s[i]);
        return NULL;
    }
    n = node_new(N_NUM, st);
    if (!n || !(n->name = strndup(P->s + st, i - st))) {
        node_free(n);
        perr(P, st, "out of memory");
        return NULL;
    }
    n->col = P->base + st + 1;
    P->pos = i;
    n->end = i;
    return n;
}

static node *
parse_call(parser *P, char *name, size_t st)
{
    const builtin *b = find_builtin(name);
    const udef *d = b ? NULL : find_def(P->defs, name);
    const cfunc *c = (b || d) ? NULL : find_cfunc(P->defs, name);
    node *n;
    size_t open = P->pos;

    if (!b && !d && !c) {
        perr(P, st, "unknown function '%s'", name);
        free(name);
        return NULL;
    }
    n = node_new(b ? (b->id == F_INT ? N_INT : b->id == F_SUM ? N_SUM
                      : b->id == F_PROD ? N_PROD : N_FUNC)
                 : d ? N_CALL : N_CFUNC, st);
    if (!n) {
        free(name);
        perr(P, st, "out of memory");
        return NULL;
    }
    n->col = P->base + st + 1;
    n->name = name;
    n->fid = b ? b->id : -1;
    n->def = d;
    n->cf = c;
    P->pos++; /* '(' */
    skip_ws(P);
    if (P->s[P->pos] != ')') {
        for (;;) {
            node *k = parse_expr(P);
            if (!k) {
                node_free(n);
                return NULL;
            }
            if (node_add_kid(n, k)) {
                node_free(k);
                node_free(n);
                perr(P, st, "out of memory");
                return NULL;
            }
            skip_ws(P);
            if (P->s[P->pos] == ',') {
                P->pos++;
                continue;
            }
            if (P->s[P->pos] == ')')
                break;
            {
                char what[48];
                describe(P, P->pos, what, sizeof what);
                perr(P, P->pos, "expected ',' or ')' in the call of '%s' opened at column "
                     "%zu, found %s", n->name, P->base + open + 1, what);
            }
            node_free(n);
            return NULL;
        }
    }
    P->pos++; /* ')' */
    n->end = P->pos;
    /* Argument counts. */
    if (b) {
        if ((int) n->nkids < b->min_args || (b->max_args >= 0 && (int) n->nkids > b->max_args)) {
            if (b->min_args == b->max_args)
                perr(P, st, "'%s' takes %d argument%s, not %zu", name, b->min_args,
                     b->min_args == 1 ? "" : "s", n->nkids);
            else
                perr(P, st, "'%s' takes at least %d arguments, not %zu", name, b->min_args,
                     n->nkids);
            node_free(n);
            return NULL;
        }
        if (n->type == N_INT || n->type == N_SUM || n->type == N_PROD) {
            node *v = n->kids[1];
            if (v->type != N_VAR) {
                perr(P, v->start, "the second argument of '%s' must be a variable name",
                     name);
                node_free(n);
                return NULL;
            }
            n->bind = NULL;
        }
        if (b->id == F_BESSELJ || b->id == F_BESSELY || b->id == F_BESSELJZERO
            || b->id == F_BJ2INT) {
            /* a literal order that is not an integer is a typo, not a value
             * to find out about at run time */
            node *o = n->kids[0];
            if (o->type == N_NEG)
                o = o->kids[0];
            if (o->type == N_NUM) {
                mpfr_t t;
                int whole;
                mpfr_init2(t, 128);
                mpfr_set_str(t, o->name, 10, MPFR_RNDN);
                whole = mpfr_integer_p(t);
                mpfr_clear(t);
                if (!whole) {
                    perr(P, o->start, "the order of '%s' must be an integer, not %s", name,
                         o->name);
                    node_free(n);
                    return NULL;
                }
            }
        }
    } else if (d) {
        if (n->nkids != d->nparams) {
            perr(P, st, "'%s' takes %zu argument%s, not %zu", name, d->nparams,
                 d->nparams == 1 ? "" : "s", n->nkids);
            node_free(n);
            return NULL;
        }
    } else if (c->nargs >= 0 ? n->nkids != (size_t) c->nargs : n->nkids < 1) {
        perr(P, st, "'%s' takes %d argument%s, not %zu", name, c->nargs < 0 ? 1 : c->nargs,
             c->nargs == 1 ? "" : "s", n->nkids);
        node_free(n);
        return NULL;
    }
    return n;
}

static node *
parse_primary(parser *P)
{
    size_t st;
    skip_ws(P);
    st = P->pos;
    if (isdigit((unsigned char) P->s[st]) || (P->s[st] == '.' && isdigit((unsigned char) P->s[st + 1])))
        return parse_number(P);
    if (is_ident_start((unsigned char) P->s[st])) {
        size_t i = st;
        char *name;
        node *n;
        while (is_ident((unsigned char) P->s[i]))
            i++;
        name = strndup(P->s + st, i - st);
        if (!name) {
            perr(P, st, "out of memory");
            return NULL;
        }
        P->pos = i;
        skip_ws(P);
        if (P->s[P->pos] == '(')
            return parse_call(P, name, st);
        if (find_builtin(name) || find_def(P->defs, name) || find_cfunc(P->defs, name)) {
            size_t k;
            int local = 0;
            for (k = 0; k < P->nlocals; k++)
                if (strcmp(P->locals[k], name) == 0)
                    local = 1;
            if (!local) {
                perr(P, st, "'%s' is a function: write %s(...)", name, name);
                free(name);
                return NULL;
            }
        }
        if (strcmp(name, "pi") == 0 || strcmp(name, "inf") == 0) {
            n = node_new(name[0] == 'p' ? N_PI : N_INF, st);
            free(name);
            if (!n) {
                perr(P, st, "out of memory");
                return NULL;
            }
        } else {
            n = node_new(N_VAR, st);
            if (!n) {
                free(name);
                perr(P, st, "out of memory");
                return NULL;
            }
            n->name = name;
        }
        n->col = P->base + st + 1;
        n->end = i;
        return n;
    }
    if (P->s[st] == '(') {
        node *n;
        P->pos++;
        n = parse_expr(P);
        if (!n)
            return NULL;
        skip_ws(P);
        if (P->s[P->pos] != ')') {
            char what[48];
            describe(P, P->pos, what, sizeof what);
            perr(P, P->pos, "expected ')' to close the '(' at column %zu, found %s",
                 P->base + st + 1, what);
            node_free(n);
            return NULL;
        }
        P->pos++;
        n->start = st;
        n->end = P->pos;
        return n;
    }
    {
        char what[48];
        describe(P, st, what, sizeof what);
        perr(P, st, "expected a number, a name or '(', found %s", what);
    }
    return NULL;
}

static node *parse_unary(parser *P);

static node *
binary(parser *P, ntype t, node *l, node *r, size_t opcol)
{
    node *n;
    /* a chain a + b + c ... is a left-leaning tree as deep as it is long:
     * bounding the operators bounds every recursion over the tree */
    if (++P->nodes > ANISO_EXPR_MAX_TERMS) {
        node_free(l);
        node_free(r);
        perr(P, opcol, "more than %d operators in one expression", ANISO_EXPR_MAX_TERMS);
        return NULL;
    }
    n = node_new(t, l->start);
    if (!n || node_add_kid(n, l) || node_add_kid(n, r)) {
        if (n && n->nkids == 1) {
            n->nkids = 0;
        }
        node_free(n);
        node_free(l);
        node_free(r);
        perr(P, opcol, "out of memory");
        return NULL;
    }
    n->col = P->base + opcol + 1;
    n->end = r->end;
    return n;
}

static node *
parse_power(parser *P)
{
    node *b = parse_primary(P), *e;
    size_t op;
    if (!b)
        return NULL;
    skip_ws(P);
    if (P->s[P->pos] != '^')
        return b;
    op = P->pos++;
    e = parse_unary(P);
    if (!e) {
        node_free(b);
        return NULL;
    }
    return binary(P, N_POW, b, e, op);
}

static node *parse_unary_at(parser *P);

/* The recursion guard: every path that nests ('(', a call's arguments, a
 * unary sign, the exponent of '^') passes through parse_unary or
 * parse_expr, so counting there bounds the C stack before it overflows. */
static node *
parse_unary(parser *P)
{
    node *n;
    if (P->depth >= ANISO_EXPR_MAX_DEPTH) {
        perr(P, P->pos, "expression nested more than %d deep (parentheses, signs, powers)",
             ANISO_EXPR_MAX_DEPTH);
        return NULL;
    }
    P->depth++;
    n = parse_unary_at(P);
    P->depth--;
    return n;
}

static node *
parse_unary_at(parser *P)
{
    size_t st;
    skip_ws(P);
    st = P->pos;
    if (P->s[st] == '-' || P->s[st] == '+') {
        node *k, *n;
        P->pos++;
        k = parse_unary(P);
        if (!k)
            return NULL;
        if (P->s[st] == '+')
            return k;
        n = node_new(N_NEG, st);
        if (!n || node_add_kid(n, k)) {
            node_free(n);
            node_free(k);
            perr(P, st, "out of memory");
            return NULL;
        }
        n->col = P->base + st + 1;
        n->end = k->end;
        return n;
    }
    return parse_power(P);
}

static node *
parse_term(parser *P)
{
    node *l = parse_unary(P);
    while (l) {
        size_t op;
        char c;
        node *r;
        skip_ws(P);
        c = P->s[P->pos];
        if (c != '*' && c != '/')
            break;
        op = P->pos++;
        r = parse_unary(P);
        if (!r) {
            node_free(l);
            return NULL;
        }
        l = binary(P, c == '*' ? N_MUL : N_DIV, l, r, op);
    }
    return l;
}

static node *
parse_expr(parser *P)
{
    node *l = parse_term(P);
    while (l) {
        size_t op;
        char c;
        node *r;
        skip_ws(P);
        c = P->s[P->pos];
        if (c != '+' && c != '-')
            break;
        op = P->pos++;
        r = parse_term(P);
        if (!r) {
            node_free(l);
            return NULL;
        }
        l = binary(P, c == '+' ? N_ADD : N_SUB, l, r, op);
    }
    return l;
}


/* Parse all of s (from offset 0) to an unresolved tree. */
static int
parse_all(const char *s, const aniso_expr_defs *defs, const char *const *locals,
          size_t nlocals, size_t base, node **out, size_t *errcol)
{
    parser P;
    node *n;
    memset(&P, 0, sizeof P);
    P.s = s;
    P.base = base;
    P.defs = defs;
    P.locals = locals;
    P.nlocals = nlocals;
    n = parse_expr(&P);
    if (n) {
        skip_ws(&P);
        if (P.s[P.pos]) {
            char what[48];
            describe(&P, P.pos, what, sizeof what);
            if (P.s[P.pos] == ')')
                perr(&P, P.pos, "unmatched ')'");
            else
                perr(&P, P.pos, "unexpected %s after a complete expression (missing "
                     "operator?)", what);
            node_free(n);
            n = NULL;
        }
    }
    if (!n && !P.status) {
        P.errcol = base + 1;
        P.status = aniso_error(ANISO_EFORMAT, "column %zu: empty expression", P.errcol);
    }
    if (errcol)
        *errcol = n ? 0 : P.errcol;
    *out = n;
    return n ? ANISO_SUCCESS : P.status;
}

/* ---- Resolution ----------------------------------------------------------- */

typedef struct scope {
    const char *name;
    mpfr_srcptr *slot;
    const struct scope *up;
} scope;

static int
freevar_slot(aniso_expr *e, const char *name, size_t col, mpfr_srcptr **slot)
{
    size_t i;
    freevar **nv, *v;
    for (i = 0; i < e->nvars; i++)
        if (strcmp(e->vars[i]->name, name) == 0) {
            *slot = &e->vars[i]->value;
            return ANISO_SUCCESS;
        }
    nv = realloc(e->vars, (e->nvars + 1) * sizeof *nv);
    if (!nv)
        return ANISO_ENOMEM;
    e->vars = nv;
    v = calloc(1, sizeof *v);
    if (!v || !(v->name = strdup(name))) {
        free(v);
        return ANISO_ENOMEM;
    }
    v->col = col;
    e->vars[e->nvars++] = v;
    *slot = &v->value;
    return ANISO_SUCCESS;
}

static int
resolve(aniso_expr *e, node *n, const scope *sc, int depth)
{
    size_t i;
    int st;
    /* the parser bounds one expression; calls of defined functions expand
     * their bodies here, so bound the expanded depth and size as well */
    if (depth > 2 * ANISO_EXPR_MAX_TERMS + ANISO_EXPR_MAX_DEPTH)
        return aniso_error(ANISO_EFORMAT, "column %zu: expression nested too deeply once "
                           "its functions are expanded (more than %d levels)", n->col,
                           2 * ANISO_EXPR_MAX_TERMS + ANISO_EXPR_MAX_DEPTH);
    if (++e->nresolved > ANISO_EXPR_MAX_EXPANDED)
        return aniso_error(ANISO_EFORMAT, "column %zu: expression larger than %d nodes once "
                           "its functions are expanded", n->col, ANISO_EXPR_MAX_EXPANDED);
    switch (n->type) {
    case N_VAR: {
        const scope *s;
        for (s = sc; s; s = s->up)
            if (strcmp(s->name, n->name) == 0) {
                n->slot = s->slot;
                return ANISO_SUCCESS;
            }
        if (freevar_slot(e, n->name, n->col, &n->slot))
            return aniso_error(ANISO_ENOMEM, "aniso_expr: out of memory");
        return ANISO_SUCCESS;
    }
    case N_INT: case N_SUM: case N_PROD: {
        scope inner;
        /* kids: body, var, lo, hi, [breakpoints] */
        free(n->name);
        n->name = strdup(n->kids[1]->name);
        if (!n->name)
            return aniso_error(ANISO_ENOMEM, "aniso_expr: out of memory");
        for (i = 2; i < n->nkids; i++)
            if ((st = resolve(e, n->kids[i], sc, depth + 1)))
                return st;
        inner.name = n->name;
        inner.slot = &n->bind;
        inner.up = sc;
        return resolve(e, n->kids[0], &inner, depth + 1);
    }
    case N_CALL: {
        const udef *d = n->def;
        scope *ps = NULL;
        for (i = 0; i < n->nkids; i++)
            if ((st = resolve(e, n->kids[i], sc, depth + 1)))
                return st;
        n->args = calloc(d->nparams ? d->nparams : 1, sizeof *n->args);
        ps = calloc(d->nparams ? d->nparams : 1, sizeof *ps);
        n->body = node_clone(d->body);
        if (!n->args || !ps || !n->body) {
            free(ps);
            return aniso_error(ANISO_ENOMEM, "aniso_expr: out of memory");
        }
        /* The body sees only its parameters (and free variables). */
        for (i = 0; i < d->nparams; i++) {
            ps[i].name = d->params[i];
            ps[i].slot = &n->args[i];
            ps[i].up = i ? &ps[i - 1] : NULL;
        }
        st = resolve(e, n->body, d->nparams ? &ps[d->nparams - 1] : NULL, depth + 1);
        free(ps);
        return st;
    }
    case N_CFUNC:
        n->args = calloc(n->nkids ? n->nkids : 1, sizeof *n->args);
        if (!n->args)
            return aniso_error(ANISO_ENOMEM, "aniso_expr: out of memory");
        /* fall through */
    default:
        for (i = 0; i < n->nkids; i++)
            if ((st = resolve(e, n->kids[i], sc, depth + 1)))
                return st;
        return ANISO_SUCCESS;
    }
}

/* ---- Definitions ---------------------------------------------------------- */

aniso_expr_defs *
aniso_expr_defs_alloc(void)
{
    aniso_expr_defs *d = calloc(1, sizeof *d);
    if (!d)
        aniso_error(ANISO_ENOMEM, "aniso_expr_defs_alloc: out of memory");
    return d;
}

static void
udef_free(udef *u)
{
    size_t i;
    if (!u)
        return;
    for (i = 0; i < u->nparams; i++)
        free(u->params[i]);
    free(u->params);
    free(u->name);
    free(u->text);
    node_free(u->body);
    free(u);
}

void
aniso_expr_defs_free(aniso_expr_defs *d)
{
    size_t i;
    if (!d)
        return;
    for (i = 0; i < d->ndefs; i++)
        udef_free(d->defs[i]);
    for (i = 0; i < d->ncfuncs; i++)
        free(d->cfuncs[i].name);
    free(d->defs);
    free(d->cfuncs);
    free(d);
}

int
aniso_expr_defs_has(const aniso_expr_defs *d, const char *name)
{
    return find_builtin(name) || find_def(d, name) || find_cfunc(d, name)
        || strcmp(name, "pi") == 0 || strcmp(name, "inf") == 0;
}

int
aniso_expr_defs_define(aniso_expr_defs *d, const char *text, size_t *errcol)
{
    const char *p = text, *q;
    udef *u;
    udef **nd;
    int st;
    size_t col;

    if (errcol)
        *errcol = 0;
    while (*p == ' ' || *p == '\t')
        p++;
    if (!is_ident_start((unsigned char) *p)) {
        if (errcol)
            *errcol = (size_t) (p - text) + 1;
        return aniso_error(ANISO_EFORMAT, "column %zu: expected a function name",
                           (size_t) (p - text) + 1);
    }
    q = p;
    while (is_ident((unsigned char) *q))
        q++;
    u = calloc(1, sizeof *u);
    if (!u || !(u->name = strndup(p, (size_t) (q - p))) || !(u->text = strdup(text))) {
        udef_free(u);
        return aniso_error(ANISO_ENOMEM, "aniso_expr_defs_define: out of memory");
    }
    col = (size_t) (p - text) + 1;
    if (aniso_expr_defs_has(d, u->name)) {
        if (errcol)
            *errcol = col;
        st = aniso_error(ANISO_EFORMAT, "column %zu: '%s' is already defined", col, u->name);
        udef_free(u);
        return st;
    }
    p = q;
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p != '(') {
        if (errcol)
            *errcol = (size_t) (p - text) + 1;
        st = aniso_error(ANISO_EFORMAT, "column %zu: expected '(' after the function name",
                         (size_t) (p - text) + 1);
        udef_free(u);
        return st;
    }
    p++;
    for (;;) {
        char **np;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == ')' && u->nparams == 0) {
            p++;
            break;
        }
        if (!is_ident_start((unsigned char) *p)) {
            if (errcol)
                *errcol = (size_t) (p - text) + 1;
            st = aniso_error(ANISO_EFORMAT, "column %zu: expected a parameter name",
                             (size_t) (p - text) + 1);
            udef_free(u);
            return st;
        }
        q = p;
        while (is_ident((unsigned char) *q))
            q++;
        np = realloc(u->params, (u->nparams + 1) * sizeof *np);
        if (!np || !(np[u->nparams] = strndup(p, (size_t) (q - p)))) {
            if (np)
                u->params = np;
            udef_free(u);
            return aniso_error(ANISO_ENOMEM, "aniso_expr_defs_define: out of memory");
        }
        u->params = np;
        u->nparams++;
        p = q;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == ',') {
            p++;
            continue;
        }
        if (*p == ')') {
            p++;
            break;
        }
        if (errcol)
            *errcol = (size_t) (p - text) + 1;
        st = aniso_error(ANISO_EFORMAT, "column %zu: expected ',' or ')' in the parameter list",
                         (size_t) (p - text) + 1);
        udef_free(u);
        return st;
    }
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p != '=') {
        if (errcol)
            *errcol = (size_t) (p - text) + 1;
        st = aniso_error(ANISO_EFORMAT, "column %zu: expected '=' after the parameter list",
                         (size_t) (p - text) + 1);
        udef_free(u);
        return st;
    }
    p++;
    st = parse_all(p, d, (const char *const *) u->params, u->nparams, (size_t) (p - text),
                   &u->body, errcol);
    if (st) {
        udef_free(u);
        return st;
    }
    nd = realloc(d->defs, (d->ndefs + 1) * sizeof *nd);
    if (!nd) {
        udef_free(u);
        return aniso_error(ANISO_ENOMEM, "aniso_expr_defs_define: out of memory");
    }
    d->defs = nd;
    d->defs[d->ndefs++] = u;
    return ANISO_SUCCESS;
}

int
aniso_expr_defs_add_cfunc(aniso_expr_defs *d, const char *name, int nargs,
                          aniso_expr_cfunc fn, void *data)
{
    cfunc *nc;
    if (aniso_expr_defs_has(d, name))
        return aniso_error(ANISO_EINVAL, "aniso_expr_defs_add_cfunc: '%s' is already defined",
                           name);
    nc = realloc(d->cfuncs, (d->ncfuncs + 1) * sizeof *nc);
    if (!nc)
        return aniso_error(ANISO_ENOMEM, "aniso_expr_defs_add_cfunc: out of memory");
    d->cfuncs = nc;
    nc[d->ncfuncs].name = strdup(name);
    if (!nc[d->ncfuncs].name)
        return aniso_error(ANISO_ENOMEM, "aniso_expr_defs_add_cfunc: out of memory");
    nc[d->ncfuncs].nargs = nargs;
    nc[d->ncfuncs].fn = fn;
    nc[d->ncfuncs].data = data;
    d->ncfuncs++;
    return ANISO_SUCCESS;
}

/* ---- Expressions ------------------------------------------------------------ */

int
aniso_expr_parse(const char *text, const aniso_expr_defs *defs, aniso_expr **out,
                 size_t *errcol)
{
    aniso_expr *e;
    int st;
    *out = NULL;
    if (errcol)
        *errcol = 0;
    e = calloc(1, sizeof *e);
    if (!e || !(e->text = strdup(text))) {
        free(e);
        return aniso_error(ANISO_ENOMEM, "aniso_expr_parse: out of memory");
    }
    e->defs = defs;
    st = parse_all(e->text, defs, NULL, 0, 0, &e->root, errcol);
    if (!st)
        st = resolve(e, e->root, NULL, 0);
    if (st) {
        aniso_expr_free(e);
        return st;
    }
    *out = e;
    return ANISO_SUCCESS;
}

void
aniso_expr_free(aniso_expr *e)
{
    size_t i;
    if (!e)
        return;
    node_free(e->root);
    for (i = 0; i < e->nvars; i++) {
        free(e->vars[i]->name);
        free(e->vars[i]);
    }
    free(e->vars);
    free(e->text);
    free(e);
}

const char *
aniso_expr_text(const aniso_expr *e)
{
    return e->text;
}

size_t
aniso_expr_nvars(const aniso_expr *e)
{
    return e->nvars;
}

const char *
aniso_expr_var_name(const aniso_expr *e, size_t i)
{
    return i < e->nvars ? e->vars[i]->name : NULL;
}

size_t
aniso_expr_var_column(const aniso_expr *e, size_t i)
{
    return i < e->nvars ? e->vars[i]->col : 0;
}

int
aniso_expr_uses_var(const aniso_expr *e, const char *name)
{
    size_t i;
    for (i = 0; i < e->nvars; i++)
        if (strcmp(e->vars[i]->name, name) == 0)
            return 1;
    return 0;
}

void
aniso_expr_set_var(aniso_expr *e, const char *name, mpfr_srcptr value)
{
    size_t i;
    for (i = 0; i < e->nvars; i++)
        if (strcmp(e->vars[i]->name, name) == 0)
            e->vars[i]->value = value;
}

void
aniso_expr_get_stats(const aniso_expr *e, aniso_expr_stats *st)
{
    *st = e->stats;
}

/* ---- Evaluation ------------------------------------------------------------- */

/* Give v precision p (its value is then undefined); a no-op when it has it
 * already, which is the common case inside integrals and sums. */
static inline void
setp(mpfr_ptr v, mpfr_prec_t p)
{
    if (mpfr_get_prec(v) != p)
        mpfr_set_prec(v, p);
}

static int ev(aniso_expr *e, node *n, mpfr_prec_t p, mpfr_srcptr *res);

/* Evaluate child k and return its value pointer. */
#define EVK(k, ptr)                                      \
    do {                                                 \
        int st_ = ev(e, n->kids[k], p, &(ptr));          \
        if (st_)                                         \
            return st_;                                  \
    } while (0)

static int
get_long(const node *n, mpfr_srcptr v, const char *what, long *out)
{
    if (!mpfr_integer_p(v) || !mpfr_fits_slong_p(v, MPFR_RNDN))
        return aniso_error(ANISO_EFORMAT, "column %zu: %s must be an integer", n->col, what);
    *out = mpfr_get_si(v, MPFR_RNDN);
    return ANISO_SUCCESS;
}

typedef struct {
    aniso_expr *e;
    node *n;
} int_ctx;

static int
int_integrand(mpfr_t y, const mpfr_t x, void *params)
{
    int_ctx *c = params;
    mpfr_srcptr r;
    int st;
    c->n->bind = x;
    st = ev(c->e, c->n->kids[0], mpfr_get_prec(y), &r);
    if (st)
        return st;
    mpfr_set(y, r, MPFR_RNDN);
    return ANISO_SUCCESS;
}

/* Tolerance an integral inside an expression evaluated at p bits aims for:
 * 3/4 of the bits, relative to int |f| (so that integrals that cancel to
 * zero converge), which leaves a margin of p/4 bits for the checks.  Each
 * value is confirmed at a second precision (1.5 p): an integrand that
 * loses digits inside (1 - cos(2^-60 x)) gives passes that disagree, and
 * the reported error is at least their difference, so the estimate the
 * checker prints bounds the error instead of the rule's noise. */
static void
int_options(aniso_quad_options *o, mpfr_prec_t p)
{
    aniso_quad_options_default(o);
    o->confirm = 1;
    o->epsrel = ldexp(1.0, -(int) (p * 3 / 4));
    o->rel_to_l1 = 1;
    o->prec = p;
    o->log_map = 1;
}

static void
note_integral(aniso_expr *e, const aniso_quad_result *r)
{
    double v = fabs(aniso_quad_result_get_d(r)), er = aniso_quad_result_err_d(r), rel;
    e->stats.integrals++;
    rel = v > 0 ? er / v : er;
    if (rel > e->stats.max_relerr || isnan(rel))
        e->stats.max_relerr = rel;
    if (r->prec > e->stats.max_prec)
        e->stats.max_prec = r->prec;
}

static int
ev_int(aniso_expr *e, node *n, mpfr_prec_t p)
{
    aniso_quad_options o;
    aniso_quad_result r;
    mpfr_t *lims;
    mpfr_srcptr *pts = NULL, v;
    size_t nl = n->nkids - 2, i;
    int_ctx c;
    int st = ANISO_SUCCESS;

    lims = malloc(nl * sizeof *lims);
    if (nl > 2)
        pts = malloc((nl - 2) * sizeof *pts);
    if (!lims || (nl > 2 && !pts)) {
        free(lims);
        free(pts);
        return aniso_error(ANISO_ENOMEM, "aniso_expr: out of memory");
    }
    for (i = 0; i < nl; i++)
        mpfr_init2(lims[i], p);
    for (i = 0; i < nl && !st; i++) {
        st = ev(e, n->kids[2 + i], p, &v);
        if (!st)
            mpfr_set(lims[i], v, MPFR_RNDN);
    }
    if (!n->qw && !st && !(n->qw = aniso_quad_alloc()))
        st = ANISO_ENOMEM;
    if (!st) {
        int sign = 1;
        int cmp = mpfr_cmp(lims[0], lims[1]);
        if (mpfr_nan_p(lims[0]) || mpfr_nan_p(lims[1]))
            st = aniso_error(ANISO_EDOM, "column %zu: int limits are NaN", n->col);
        else if (cmp == 0) {
            setp(n->val, p);
            mpfr_set_zero(n->val, 1);
        } else {
            mpfr_srcptr lo = lims[0], hi = lims[1];
            if (cmp > 0) {
                lo = lims[1];
                hi = lims[0];
                sign = -1;
            }
            for (i = 2; i < nl; i++)
                pts[i - 2] = lims[i];
            /* keep only breakpoints strictly inside, sorted (insertion sort) */
            {
                size_t m = 0, j, k;
                for (j = 0; j + 2 < nl; j++)
                    if (mpfr_cmp(pts[j], lo) > 0 && mpfr_cmp(pts[j], hi) < 0)
                        pts[m++] = pts[j];
                for (j = 1; j < m; j++)
                    for (k = j; k > 0 && mpfr_cmp(pts[k - 1], pts[k]) > 0; k--) {
                        mpfr_srcptr t = pts[k];
                        pts[k] = pts[k - 1];
                        pts[k - 1] = t;
                    }
                for (j = 1, k = m ? 1 : 0; j < m; j++)
                    if (mpfr_cmp(pts[j], pts[k - 1]) != 0)
                        pts[k++] = pts[j];
                m = k;
                int_options(&o, p);
                c.e = e;
                c.n = n;
                aniso_quad_result_init(&r);
                st = aniso_quad_integrate(int_integrand, &c, lo, hi, m, pts, &o, n->qw, &r);
                if (st == ANISO_SUCCESS) {
                    note_integral(e, &r);
                    setp(n->val, p);
                    mpfr_set(n->val, r.value, MPFR_RNDN);
                    if (sign < 0)
                        mpfr_neg(n->val, n->val, MPFR_RNDN);
                } else if (st == ANISO_ENOCONV || st == ANISO_EDOM) {
                    aniso_error_prefix(st, "column %zu: int over %s", n->col, n->name);
                }
                aniso_quad_result_clear(&r);
            }
        }
    }
    n->bind = NULL;
    for (i = 0; i < nl; i++)
        mpfr_clear(lims[i]);
    free(lims);
    free(pts);
    return st;
}

static int
ev_sum(aniso_expr *e, node *n, mpfr_prec_t p)
{
    mpfr_srcptr lo, hi, b;
    long a = 0, z = -1, k;
    int st, prod = n->type == N_PROD;
    mpfr_t acc;
    if ((st = ev(e, n->kids[2], p, &lo)))
        return st;
    if ((st = get_long(n, lo, "the lower bound of sum/prod", &a)))
        return st;
    if ((st = ev(e, n->kids[3], p, &hi)))
        return st;
    if ((st = get_long(n, hi, "the upper bound of sum/prod", &z)))
        return st;
    if (z >= a && (unsigned long) (z - a) >= (unsigned long) ANISO_EXPR_MAX_SUM_TERMS)
        return aniso_error(ANISO_EFORMAT, "column %zu: sum/prod over %.0f terms (the limit "
                           "is %d)", n->col, (double) z - (double) a + 1,
                           ANISO_EXPR_MAX_SUM_TERMS);
    mpfr_init2(acc, p);
    mpfr_set_ui(acc, prod ? 1 : 0, MPFR_RNDN);
    mpfr_set_prec(n->loopv, 64);
    n->bind = n->loopv;
    for (k = a; k <= z; k++) {
        mpfr_set_si(n->loopv, k, MPFR_RNDN);
        if ((st = ev(e, n->kids[0], p, &b)))
            break;
        if (prod)
            mpfr_mul(acc, acc, b, MPFR_RNDN);
        else
            mpfr_add(acc, acc, b, MPFR_RNDN);
    }
    n->bind = NULL;
    setp(n->val, p);
    mpfr_set(n->val, acc, MPFR_RNDN);
    mpfr_clear(acc);
    return st;
}

static int
ev_func(aniso_expr *e, node *n, mpfr_prec_t p)
{
    mpfr_srcptr a = NULL, b = NULL;
    mpfr_ptr y = n->val;
    long k = 0;
    int st;
    size_t i;

    if (n->fid != F_MIN && n->fid != F_MAX && n->fid != F_BJ2INT) {
        EVK(0, a);
        if (n->nkids > 1)
            EVK(1, b);
    }
    setp(y, p);
    switch (n->fid) {
    case F_SIN: mpfr_sin(y, a, MPFR_RNDN); break;
    case F_COS: mpfr_cos(y, a, MPFR_RNDN); break;
    case F_TAN: mpfr_tan(y, a, MPFR_RNDN); break;
    case F_ATAN: mpfr_atan(y, a, MPFR_RNDN); break;
    case F_SINH: mpfr_sinh(y, a, MPFR_RNDN); break;
    case F_COSH: mpfr_cosh(y, a, MPFR_RNDN); break;
    case F_TANH: mpfr_tanh(y, a, MPFR_RNDN); break;
    case F_ASINH: mpfr_asinh(y, a, MPFR_RNDN); break;
    case F_EXP: mpfr_exp(y, a, MPFR_RNDN); break;
    case F_LOG: mpfr_log(y, a, MPFR_RNDN); break;
    case F_SQRT: mpfr_sqrt(y, a, MPFR_RNDN); break;
    case F_ABS: mpfr_abs(y, a, MPFR_RNDN); break;
    case F_FLOOR: mpfr_floor(y, a); break;
    case F_GAMMA: mpfr_gamma(y, a, MPFR_RNDN); break;
    case F_LNGAMMA: mpfr_lngamma(y, a, MPFR_RNDN); break;
    case F_SINC:
        if (mpfr_zero_p(a))
            mpfr_set_ui(y, 1, MPFR_RNDN);
        else {
            mpfr_t t;
            mpfr_init2(t, p + 8);
            mpfr_sin(t, a, MPFR_RNDN);
            mpfr_div(y, t, a, MPFR_RNDN);
            mpfr_clear(t);
        }
        break;
    case F_BESSELJ:
    case F_BESSELY:
        if ((st = get_long(n, a, "the order of besselj/bessely", &k)))
            return st;
        /* mpfr_jn's cost grows with the order: beyond this it runs for minutes */
        if (k > ANISO_EXPR_MAX_BESSEL_ORDER || k < -ANISO_EXPR_MAX_BESSEL_ORDER)
            return aniso_error(ANISO_EFORMAT, "column %zu: Bessel order %ld beyond the "
                               "limit %d", n->col, k, ANISO_EXPR_MAX_BESSEL_ORDER);
        if (n->fid == F_BESSELJ)
            mpfr_jn(y, k, b, MPFR_RNDN);
        else
            mpfr_yn(y, k, b, MPFR_RNDN);
        break;
    case F_BESSELJZERO: {
        long kk = 0;
        if ((st = get_long(n, a, "the order of besseljzero", &k)))
            return st;
        if ((st = get_long(n, b, "the index of besseljzero", &kk)))
            return st;
        if (k < 0 || kk < 1)
            return aniso_error(ANISO_EDOM, "column %zu: besseljzero(n, k) needs n >= 0, "
                               "k >= 1", n->col);
        if ((st = aniso_quad_besselj_zero(y, k, (unsigned long) kk)))
            return aniso_error_prefix(st, "column %zu", n->col);
        break;
    }
    case F_MIN:
    case F_MAX:
        /* y is this node's own value: no child writes it */
        for (i = 0; i < n->nkids; i++) {
            mpfr_srcptr v;
            if ((st = ev(e, n->kids[i], p, &v)))
                return st;
            if (i == 0)
                mpfr_set(y, v, MPFR_RNDN);
            else if (n->fid == F_MIN)
                mpfr_min(y, y, v, MPFR_RNDN);
            else
                mpfr_max(y, y, v, MPFR_RNDN);
        }
        break;
    case F_BJ2INT: {
        mpfr_t lim[4];
        aniso_quad_options o;
        aniso_quad_result r;
        for (i = 0; i < 4; i++)
            mpfr_init2(lim[i], p);
        st = ANISO_SUCCESS;
        for (i = 0; i < 4 && !st; i++) {
            mpfr_srcptr v;
            st = ev(e, n->kids[i], p, &v);
            if (!st)
                mpfr_set(lim[i], v, MPFR_RNDN);
        }
        if (!st)
            st = get_long(n, lim[0], "the order of besselj2int", &k);
        if (!st) {
            if (!n->qw && !(n->qw = aniso_quad_alloc()))
                st = ANISO_ENOMEM;
        }
        if (!st) {
            int_options(&o, p);
            o.rel_to_l1 = 0;
            aniso_quad_result_init(&r);
            st = aniso_quad_besselj2_integral(k, lim[1], lim[2], lim[3], &o, n->qw, &r);
            if (!st) {
                note_integral(e, &r);
                setp(y, p);
                mpfr_set(y, r.value, MPFR_RNDN);
            } else
                aniso_error_prefix(st, "column %zu", n->col);
            aniso_quad_result_clear(&r);
        }
        for (i = 0; i < 4; i++)
            mpfr_clear(lim[i]);
        return st;
    }
    default:
        return aniso_error(ANISO_EINVAL, "column %zu: internal: unknown function", n->col);
    }
    return ANISO_SUCCESS;
}

static int
ev(aniso_expr *e, node *n, mpfr_prec_t p, mpfr_srcptr *res)
{
    mpfr_srcptr a, b;
    size_t i;
    int st;

    /* the clock costs a system call: look at it every 4096 nodes */
    if (e->deadline > 0 && ++e->tick >= 4096) {
        e->tick = 0;
        if ((double) clock() / CLOCKS_PER_SEC > e->deadline) {
            e->timed_out = 1;
            return aniso_error(ANISO_ENOCONV, "the time limit ran out");
        }
    }

    switch (n->type) {
    case N_NUM:
        if (n->cprec != p) {
            setp(n->val, p);
            mpfr_set_str(n->val, n->name, 10, MPFR_RNDN);
            n->cprec = p;
        }
        *res = n->val;
        return ANISO_SUCCESS;
    case N_PI:
        if (n->cprec != p) {
            setp(n->val, p);
            mpfr_const_pi(n->val, MPFR_RNDN);
            n->cprec = p;
        }
        *res = n->val;
        return ANISO_SUCCESS;
    case N_INF:
        mpfr_set_inf(n->val, 1);
        *res = n->val;
        return ANISO_SUCCESS;
    case N_VAR:
        if (!*n->slot)
            return aniso_error(ANISO_EINVAL, "column %zu: variable '%s' has no value", n->col,
                               n->name);
        *res = *n->slot;
        return ANISO_SUCCESS;
    case N_NEG:
        EVK(0, a);
        setp(n->val, p);
        mpfr_neg(n->val, a, MPFR_RNDN);
        break;
    case N_ADD: case N_SUB: case N_MUL: case N_DIV: case N_POW:
        EVK(0, a);
        EVK(1, b);
        setp(n->val, p);
        switch (n->type) {
        case N_ADD: mpfr_add(n->val, a, b, MPFR_RNDN); break;
        case N_SUB: mpfr_sub(n->val, a, b, MPFR_RNDN); break;
        case N_MUL: mpfr_mul(n->val, a, b, MPFR_RNDN); break;
        case N_DIV: mpfr_div(n->val, a, b, MPFR_RNDN); break;
        default: mpfr_pow(n->val, a, b, MPFR_RNDN); break;
        }
        break;
    case N_FUNC:
        if ((st = ev_func(e, n, p)))
            return st;
        break;
    case N_INT:
        if ((st = ev_int(e, n, p)))
            return st;
        break;
    case N_SUM: case N_PROD:
        if ((st = ev_sum(e, n, p)))
            return st;
        break;
    case N_CALL:
        for (i = 0; i < n->nkids; i++) {
            mpfr_srcptr v;
            if ((st = ev(e, n->kids[i], p, &v)))
                return st;
            n->args[i] = v;
        }
        st = ev(e, n->body, p, &a);
        for (i = 0; i < n->nkids; i++)
            n->args[i] = NULL;
        if (st)
            return st;
        *res = a;
        return ANISO_SUCCESS;
    case N_CFUNC:
        for (i = 0; i < n->nkids; i++) {
            mpfr_srcptr v;
            if ((st = ev(e, n->kids[i], p, &v)))
                return st;
            n->args[i] = v;
        }
        setp(n->val, p);
        st = n->cf->fn(n->val, n->nkids, n->args, n->cf->data);
        if (st)
            return aniso_error_prefix(st, "column %zu: %s", n->col, n->name);
        break;
    }
    *res = n->val;
    return ANISO_SUCCESS;
}

#undef EVK

void
aniso_expr_set_deadline(aniso_expr *e, double cpu_seconds)
{
    e->deadline = cpu_seconds;
    e->tick = 0;
}

int
aniso_expr_timed_out(const aniso_expr *e)
{
    return e->timed_out;
}

int
aniso_expr_eval(aniso_expr *e, mpfr_t y)
{
    mpfr_srcptr r;
    size_t i;
    int st;
    memset(&e->stats, 0, sizeof e->stats);
    e->timed_out = 0;
    for (i = 0; i < e->nvars; i++)
        if (!e->vars[i]->value)
            return aniso_error(ANISO_EINVAL, "column %zu: variable '%s' has no value",
                               e->vars[i]->col, e->vars[i]->name);
    st = ev(e, e->root, mpfr_get_prec(y), &r);
    if (st)
        return st;
    mpfr_set(y, r, MPFR_RNDN);
    return ANISO_SUCCESS;
}

/* ---- Power-law split ---------------------------------------------------------- */

static int
depends(const node *n, mpfr_srcptr *slot)
{
    size_t i;
    if (n->type == N_VAR)
        return n->slot == slot;
    for (i = 0; i < n->nkids; i++)
        if (depends(n->kids[i], slot))
            return 1;
    if (n->body && depends(n->body, slot))
        return 1;
    return 0;
}

typedef struct {
    const aniso_expr *e;
    mpfr_srcptr *slot;
    char *coef, *expo;     /* growing texts */
    size_t clen, elen;
    int q;
    int status;
    size_t errcol;
} plsplit;

static int
append(char **buf, size_t *len, const char *s, size_t n)
{
    char *nb = realloc(*buf, *len + n + 1);
    if (!nb)
        return ANISO_ENOMEM;
    memcpy(nb + *len, s, n);
    *len += n;
    nb[*len] = '\0';
    *buf = nb;
    return ANISO_SUCCESS;
}

static void
add_span(plsplit *S, char **buf, size_t *len, const char *op, const node *n)
{
    if (S->status)
        return;
    if (append(buf, len, op, strlen(op)) || append(buf, len, "(", 1)
        || append(buf, len, S->e->text + n->start, n->end - n->start)
        || append(buf, len, ")", 1))
        S->status = aniso_error(ANISO_ENOMEM, "aniso_expr_power_law: out of memory");
}

static int
is_var(const node *n, mpfr_srcptr *slot)
{
    return n->type == N_VAR && n->slot == slot;
}

static void
factor(plsplit *S, const node *n, int sign)
{
    if (S->status)
        return;
    if (!depends(n, S->slot)) {
        add_span(S, &S->coef, &S->clen, sign > 0 ? "*" : "/", n);
        return;
    }
    if (is_var(n, S->slot)) {
        if (append(&S->expo, &S->elen, sign > 0 ? "+1" : "-1", 2))
            S->status = aniso_error(ANISO_ENOMEM, "aniso_expr_power_law: out of memory");
        return;
    }
    if (n->type == N_POW && is_var(n->kids[0], S->slot) && !depends(n->kids[1], S->slot)) {
        add_span(S, &S->expo, &S->elen, sign > 0 ? "+" : "-", n->kids[1]);
        return;
    }
    if (sign > 0 && n->type == N_FUNC && n->fid == F_LOG && is_var(n->kids[0], S->slot)) {
        S->q++;
        return;
    }
    if (sign > 0 && n->type == N_POW && n->kids[0]->type == N_FUNC && n->kids[0]->fid == F_LOG
        && is_var(n->kids[0]->kids[0], S->slot) && n->kids[1]->type == N_NUM) {
        char *end;
        long k = strtol(n->kids[1]->name, &end, 10);
        if (!*end && k >= 0 && k <= 16) {
            S->q += (int) k;
            return;
        }
    }
    S->errcol = n->col;
    S->status = aniso_error(ANISO_EFORMAT, "column %zu: factor '%.*s' is not of the form "
                            "C, N^p or log(N)^q", n->col, (int) (n->end - n->start),
                            S->e->text + n->start);
}

static void
flatten(plsplit *S, const node *n, int sign)
{
    if (S->status)
        return;
    if (n->type == N_MUL) {
        flatten(S, n->kids[0], sign);
        flatten(S, n->kids[1], sign);
    } else if (n->type == N_DIV) {
        flatten(S, n->kids[0], sign);
        flatten(S, n->kids[1], -sign);
    } else if (n->type == N_NEG) {
        if (append(&S->coef, &S->clen, "*(-1)", 5))
            S->status = aniso_error(ANISO_ENOMEM, "aniso_expr_power_law: out of memory");
        flatten(S, n->kids[0], sign);
    } else
        factor(S, n, sign);
}

int
aniso_expr_power_law(const aniso_expr *e, const char *var, aniso_expr **coef,
                     aniso_expr **expo, int *q, size_t *errcol)
{
    plsplit S;
    size_t i;
    int st;
    *coef = *expo = NULL;
    if (errcol)
        *errcol = 0;
    memset(&S, 0, sizeof S);
    S.e = e;
    for (i = 0; i < e->nvars; i++)
        if (strcmp(e->vars[i]->name, var) == 0)
            S.slot = &e->vars[i]->value;
    if (!S.slot) {
        if (errcol)
            *errcol = 1;
        return aniso_error(ANISO_EFORMAT, "column 1: '%s' does not appear in '%s'", var,
                           e->text);
    }
    if (append(&S.coef, &S.clen, "1", 1) || append(&S.expo, &S.elen, "0", 1)) {
        free(S.coef);
        free(S.expo);
        return aniso_error(ANISO_ENOMEM, "aniso_expr_power_law: out of memory");
    }
    flatten(&S, e->root, 1);
    st = S.status;
    if (!st)
        st = aniso_expr_parse(S.coef, e->defs, coef, NULL);
    if (!st)
        st = aniso_expr_parse(S.expo, e->defs, expo, NULL);
    if (st) {
        aniso_expr_free(*coef);
        aniso_expr_free(*expo);
        *coef = *expo = NULL;
        if (errcol)
            *errcol = S.errcol;
    }
    *q = S.q;
    free(S.coef);
    free(S.expo);
    return st;
}

/* ---- Ball enclosures (Arb) ------------------------------------------------- */

/* Bindings of the variables of enclosing sum/prod and defined-function
 * calls while enclosing: the slot the MPFR evaluator would read, and the
 * ball that stands for it. */
typedef struct abind {
    mpfr_srcptr *slot;
    arb_srcptr val;
    const struct abind *up;
} abind;

typedef struct {
    const aniso_expr *e;
    aniso_expr_ball_var var;
    void *data;
    slong prec;
    unsigned tick;
} actx;

static int aev(actx *C, const node *n, arb_t out, const abind *b);

static int
anotsup(const node *n, const char *what)
{
    return aniso_error(ANISO_ENOTSUP, "column %zu: %s has no ball enclosure", n->col, what);
}

/* The integer an exact ball holds, within [lo, hi]. */
static int
aget_long(const node *n, const arb_t x, long lo, long hi, const char *what, long *out)
{
    fmpz_t z;
    int ok;
    /* a ball over several integers: the box must be split further */
    if (!arb_is_exact(x))
        return aniso_error(ANISO_ENOCONV, "column %zu: %s spans several values", n->col, what);
    if (!arb_is_int(x))
        return anotsup(n, what);
    fmpz_init(z);
    arf_get_fmpz(z, arb_midref(x), ARF_RND_DOWN);
    ok = fmpz_fits_si(z) && fmpz_get_si(z) >= lo && fmpz_get_si(z) <= hi;
    if (ok)
        *out = fmpz_get_si(z);
    fmpz_clear(z);
    return ok ? ANISO_SUCCESS : anotsup(n, what);
}

static int
aev_func(actx *C, const node *n, arb_t y, const abind *b)
{
    slong p = C->prec;
    arb_t a, c;
    size_t i;
    long k;
    int st = ANISO_SUCCESS;
    arb_init(a);
    arb_init(c);
    switch (n->fid) {
    case F_MIN: case F_MAX:
        for (i = 0; i < n->nkids && !st; i++) {
            if ((st = aev(C, n->kids[i], a, b)))
                break;
            if (i == 0)
                arb_set(y, a);
            else if (n->fid == F_MIN)
                arb_min(y, y, a, p);
            else
                arb_max(y, y, a, p);
        }
        break;
    case F_BESSELJ: case F_BESSELY:
        if ((st = aev(C, n->kids[0], a, b)) || (st = aev(C, n->kids[1], c, b)))
            break;
        if ((st = aget_long(n, a, -ANISO_EXPR_MAX_BESSEL_ORDER, ANISO_EXPR_MAX_BESSEL_ORDER,
                            "a Bessel function of a non-integer order", &k)))
            break;
        if (n->fid == F_BESSELJ) {
            /* Arb's J of a wide ball is loose (radius 10 for x in [10,
             * 10.01]); |J_n'| = |J_{n-1} - J_{n+1}|/2 <= 1 on the real
             * line, so J_n(m) +- r encloses J_n over the ball m +- r */
            mag_t r;
            mag_init(r);
            mag_set(r, arb_radref(c));
            mag_zero(arb_radref(c));
            arb_hypgeom_bessel_j(y, a, c, p);
            arb_add_error_mag(y, r);
            mag_clear(r);
        } else
            arb_hypgeom_bessel_y(y, a, c, p);
        break;
    case F_BESSELJZERO: case F_BJ2INT: case F_FLOOR:
        st = anotsup(n, n->name);
        break;
    default:
        if ((st = aev(C, n->kids[0], a, b)))
            break;
        switch (n->fid) {
        case F_SIN: arb_sin(y, a, p); break;
        case F_COS: arb_cos(y, a, p); break;
        case F_TAN: arb_tan(y, a, p); break;
        case F_ATAN: arb_atan(y, a, p); break;
        case F_SINH: arb_sinh(y, a, p); break;
        case F_COSH: arb_cosh(y, a, p); break;
        case F_TANH: arb_tanh(y, a, p); break;
        case F_ASINH: arb_asinh(y, a, p); break;
        case F_EXP: arb_exp(y, a, p); break;
        case F_LOG: arb_log(y, a, p); break;
        case F_SQRT: arb_sqrt(y, a, p); break;
        case F_ABS:
            /* Arb's abs keeps a ball that straddles 0 as it is: clip it
             * to [0, upper] so that abs(x)^c sees a nonnegative base */
            arb_abs(y, a);
            arb_nonnegative_part(y, y);
            break;
        case F_SINC: arb_sinc(y, a, p); break;
        case F_GAMMA: arb_gamma(y, a, p); break;
        case F_LNGAMMA:
            /* log|Gamma|; Arb's lgamma is for x > 0 (indeterminate elsewhere) */
            arb_lgamma(y, a, p);
            break;
        default:
            st = anotsup(n, n->name ? n->name : "a function");
        }
    }
    arb_clear(a);
    arb_clear(c);
    return st;
}

static int
aev_sum(actx *C, const node *n, arb_t y, const abind *b)
{
    arb_t lo, hi, k, t;
    long a = 0, z = -1, i;
    int st, prod = n->type == N_PROD;
    abind inner;
    arb_init(lo);
    arb_init(hi);
    arb_init(k);
    arb_init(t);
    if ((st = aev(C, n->kids[2], lo, b)) || (st = aev(C, n->kids[3], hi, b))
        || (st = aget_long(n, lo, LONG_MIN / 2, LONG_MAX / 2,
                           "a sum bound that is not one integer", &a))
        || (st = aget_long(n, hi, LONG_MIN / 2, LONG_MAX / 2,
                           "a sum bound that is not one integer", &z)))
        goto done;
    if (z >= a && (unsigned long) (z - a) >= (unsigned long) ANISO_EXPR_MAX_SUM_TERMS) {
        st = anotsup(n, "a sum over too many terms");
        goto done;
    }
    arb_set_ui(y, prod ? 1 : 0);
    inner.slot = (mpfr_srcptr *) &n->bind;
    inner.val = k;
    inner.up = b;
    for (i = a; i <= z && !st; i++) {
        arb_set_si(k, i);
        if ((st = aev(C, n->kids[0], t, &inner)))
            break;
        if (prod)
            arb_mul(y, y, t, C->prec);
        else
            arb_add(y, y, t, C->prec);
    }
done:
    arb_clear(lo);
    arb_clear(hi);
    arb_clear(k);
    arb_clear(t);
    return st;
}

static int
aev(actx *C, const node *n, arb_t out, const abind *b)
{
    slong p = C->prec;
    arb_t a, c;
    size_t i;
    int st = ANISO_SUCCESS;
    /* the step's deadline, as in ev(): the clock every 4096 nodes */
    if (C->e->deadline > 0 && ++C->tick >= 4096) {
        C->tick = 0;
        if ((double) clock() / CLOCKS_PER_SEC > C->e->deadline)
            return aniso_error(ANISO_ENOCONV, "the time limit ran out");
    }
    switch (n->type) {
    case N_NUM:
        /* the decimal text, enclosed (0.1 is not a binary number) */
        if (arb_set_str(out, n->name, p))
            return anotsup(n, "the number");
        return ANISO_SUCCESS;
    case N_PI:
        arb_const_pi(out, p);
        return ANISO_SUCCESS;
    case N_INF:
        return anotsup(n, "inf");
    case N_VAR: {
        const abind *s;
        for (s = b; s; s = s->up)
            if (s->slot == n->slot) {
                arb_set(out, s->val);
                return ANISO_SUCCESS;
            }
        for (i = 0; i < C->e->nvars; i++)
            if (n->slot == &C->e->vars[i]->value)
                return C->var(out, C->e->vars[i]->name, p, C->data);
        return anotsup(n, "the variable");
    }
    case N_NEG:
        if ((st = aev(C, n->kids[0], out, b)))
            return st;
        arb_neg(out, out);
        return ANISO_SUCCESS;
    case N_ADD: case N_SUB: case N_MUL: case N_DIV: case N_POW:
        arb_init(a);
        arb_init(c);
        if (!(st = aev(C, n->kids[0], a, b)) && !(st = aev(C, n->kids[1], c, b))) {
            switch (n->type) {
            case N_ADD: arb_add(out, a, c, p); break;
            case N_SUB: arb_sub(out, a, c, p); break;
            case N_MUL: arb_mul(out, a, c, p); break;
            case N_DIV: arb_div(out, a, c, p); break;
            default:
                if (arb_is_exact(c) && arb_is_int(c) && arf_cmpabs_2exp_si(arb_midref(c), 30) < 0) {
                    /* an integer power is defined for every base, as in MPFR */
                    fmpz_t z;
                    fmpz_init(z);
                    arf_get_fmpz(z, arb_midref(c), ARF_RND_DOWN);
                    arb_pow_fmpz(out, a, z, p);
                    fmpz_clear(z);
                } else if (arb_is_nonnegative(a) && arb_is_positive(c) && !arb_is_positive(a)) {
                    /* a ball [0, u]: x^c rises with x for c > 0, so x^c lies
                     * in [0, max over c of u^c] (0^c = 0, as in MPFR) */
                    arb_t u;
                    arf_t hi;
                    arb_init(u);
                    arf_init(hi);
                    arb_get_ubound_arf(hi, a, p);
                    arb_set_arf(u, hi);
                    arb_pow(u, u, c, p);
                    arb_get_ubound_arf(hi, u, p);
                    arb_zero(out);
                    arb_set_interval_arf(out, arb_midref(out), hi, p);
                    arb_clear(u);
                    arf_clear(hi);
                } else
                    /* exp(c log a): indeterminate unless a > 0, where MPFR
                     * would give NaN for a < 0 */
                    arb_pow(out, a, c, p);
            }
        }
        arb_clear(a);
        arb_clear(c);
        return st;
    case N_FUNC:
        return aev_func(C, n, out, b);
    case N_SUM: case N_PROD:
        return aev_sum(C, n, out, b);
    case N_CALL: {
        arb_ptr args = _arb_vec_init(n->nkids ? (slong) n->nkids : 1);
        abind *bs = calloc(n->nkids ? n->nkids : 1, sizeof *bs);
        if (!bs) {
            _arb_vec_clear(args, n->nkids ? (slong) n->nkids : 1);
            return ANISO_ENOMEM;
        }
        for (i = 0; i < n->nkids && !st; i++) {
            st = aev(C, n->kids[i], args + i, b);
            bs[i].slot = &n->args[i];
            bs[i].val = args + i;
            bs[i].up = i ? &bs[i - 1] : b;
        }
        if (!st)
            st = aev(C, n->body, out, n->nkids ? &bs[n->nkids - 1] : b);
        free(bs);
        _arb_vec_clear(args, n->nkids ? (slong) n->nkids : 1);
        return st;
    }
    case N_INT:
        return anotsup(n, "int()");
    case N_CFUNC:
    default:
        return anotsup(n, n->name ? n->name : "the expression");
    }
}

int
aniso_expr_enclose(const aniso_expr *e, arb_t out, slong prec, aniso_expr_ball_var var,
                   void *data)
{
    actx C;
    C.e = e;
    C.var = var;
    C.data = data;
    C.prec = prec;
    C.tick = 0;
    return aev(&C, e->root, out, NULL);
}
