/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* aniso_run.c: Python samplers (a name, a callable, a mapping N -> arrays)
 * as library samplers; verify(), variance() and report() (aniso_py.h). */
#include "aniso_py.h"

#include <math.h>
#include <stdarg.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif


/* ---- a Python callable as a callback sampler ------------------------------ */

/* What the callback needs, and the first failure.  Written only with the
 * interpreter's lock held, which serialises every call. */
typedef struct {
    PyObject *fn;          /* the callable (a reference held) */
    int failed;            /* a call failed: every later call fails at once */
    int status;
    char msg[768];
    PyObject *exc_type, *exc_value, *exc_tb; /* the first exception raised (or NULL) */
} callback_ctx;

/* Record the first failure (formatted) and return its status. */
static int
callback_fail(callback_ctx *c, int st, const char *fmt, ...)
{
    va_list ap;
    if (!c->failed) {
        c->failed = 1;
        c->status = st;
        va_start(ap, fmt);
        vsnprintf(c->msg, sizeof c->msg, fmt, ap);
        va_end(ap);
    }
    return aniso_error(c->status, "%s", c->msg);
}

/* Keep the pending Python exception (the first one) and return its text. */
static void
callback_keep_exception(callback_ctx *c, char *text, size_t size)
{
    PyObject *t, *v, *tb, *s;
    PyErr_Fetch(&t, &v, &tb);
    PyErr_NormalizeException(&t, &v, &tb);
    s = v ? PyObject_Str(v) : NULL;
    snprintf(text, size, "%s: %s", t ? ((PyTypeObject *) t)->tp_name : "exception",
             s && PyUnicode_Check(s) ? PyUnicode_AsUTF8(s) : "");
    if (!s)
        PyErr_Clear();
    Py_XDECREF(s);
    if (!c->exc_type) {
        c->exc_type = t;
        c->exc_value = v;
        c->exc_tb = tb;
    } else {
        Py_XDECREF(t);
        Py_XDECREF(v);
        Py_XDECREF(tb);
    }
}

/* The call itself, the lock held: f(n, seed, realization) into out. */
static int
callback_call(callback_ctx *c, size_t n, size_t d, uint64_t seed, size_t r, double *out)
{
    PyObject *res;
    PyArrayObject *a;
    char text[512];
    if (PyErr_CheckSignals() < 0) {
        callback_keep_exception(c, text, sizeof text);
        return callback_fail(c, ANISO_ECHILD, "interrupted (%s)", text);
    }
    res = PyObject_CallFunction(c->fn, "nKn", (Py_ssize_t) n, (unsigned long long) seed,
                                (Py_ssize_t) r);
    if (!res) {
        callback_keep_exception(c, text, sizeof text);
        return callback_fail(c, ANISO_ECHILD, "the callable raised %s (n = %zu, seed = %llu, "
                             "realization = %zu)", text, n, (unsigned long long) seed, r);
    }
    a = (PyArrayObject *) PyArray_FROMANY(res, NPY_DOUBLE, 0, 0, NPY_ARRAY_IN_ARRAY);
    if (!a)
        PyErr_Clear();
    if (!a || PyArray_NDIM(a) == 0) {
        Py_XDECREF(a);
        snprintf(text, sizeof text, "%s", Py_TYPE(res)->tp_name);
        Py_DECREF(res);
        return callback_fail(c, ANISO_EFORMAT, "the callable returned a %s, not an array of "
                             "points (n = %zu, realization = %zu; expected shape (%zu, %zu))",
                             text, n, r, n, d);
    }
    Py_DECREF(res);
    if (PyArray_NDIM(a) != 2 || (size_t) PyArray_DIM(a, 0) != n || (size_t) PyArray_DIM(a, 1) != d) {
        char shape[96] = "(";
        int k, few = PyArray_NDIM(a) == 2 && (size_t) PyArray_DIM(a, 0) < n;
        for (k = 0; k < PyArray_NDIM(a) && k < 4; k++)
            snprintf(shape + strlen(shape), sizeof shape - strlen(shape), "%s%zd", k ? ", " : "",
                     (Py_ssize_t) PyArray_DIM(a, k));
        strcat(shape, PyArray_NDIM(a) == 1 ? ",)" : ")");
        Py_DECREF(a);
        return callback_fail(c, ANISO_EFORMAT, "the callable returned an array of shape %s for "
                             "n = %zu (realization %zu): expected (%zu, %zu)%s", shape, n, r, n,
                             d, few ? ": too few points" : "");
    }
    memcpy(out, PyArray_DATA(a), n * d * sizeof(double));
    Py_DECREF(a);
    return ANISO_SUCCESS;
}

/* The sampler callback: from any library thread; takes the lock. */
static int
callback_generate(size_t n, size_t d, uint64_t seed, size_t r, double *out, void *user)
{
    callback_ctx *c = user;
    PyGILState_STATE g = PyGILState_Ensure();
    int st = c->failed ? aniso_error(c->status, "%s", c->msg)
                       : callback_call(c, n, d, seed, r, out);
    PyGILState_Release(g);
    return st;
}

/* ---- samplers from Python objects ------------------------------------------ */

/* A library sampler and what it borrows from Python. */
typedef struct {
    aniso_sampler *s;
    callback_ctx cb;
    int is_callback;
} py_sampler;

static void
py_sampler_clear(py_sampler *p)
{
    aniso_sampler_free(p->s);
    p->s = NULL;
    Py_CLEAR(p->cb.fn);
    Py_CLEAR(p->cb.exc_type);
    Py_CLEAR(p->cb.exc_value);
    Py_CLEAR(p->cb.exc_tb);
}

/* Sets from a mapping N -> list of (N, d) arrays. */
static int
sampler_from_mapping(PyObject *map, const char *name, py_sampler *p)
{
    PyObject *items = PyMapping_Items(map);
    Py_ssize_t k, count;
    aniso_pointset **sets;
    int st;
    if (!items)
        return -1;
    count = PyList_GET_SIZE(items);
    sets = PyMem_Calloc((size_t) count + 1, sizeof *sets);
    if (!sets) {
        Py_DECREF(items);
        PyErr_NoMemory();
        return -1;
    }
    for (k = 0; k < count; k++) {
        PyObject *kv = PyList_GET_ITEM(items, k);
        Py_ssize_t nkey = PyNumber_AsSsize_t(PyTuple_GET_ITEM(kv, 0), PyExc_OverflowError);
        char what[96];
        if (nkey == -1 && PyErr_Occurred())
            goto fail;
        snprintf(what, sizeof what, "%s: N = %zd", name, nkey);
        if (!(sets[k] = aniso_py_pointset(PyTuple_GET_ITEM(kv, 1), what)))
            goto fail;
        if ((Py_ssize_t) aniso_pointset_n(sets[k]) != nkey) {
            aniso_py_usage("%s: the key is %zd but its sets have %zu points", what, nkey,
                           aniso_pointset_n(sets[k]));
            goto fail;
        }
    }
    if ((st = aniso_sampler_alloc_sets(name, sets, (size_t) count, &p->s))) {
        aniso_py_raise(st, NULL);
        goto fail;
    }
    PyMem_Free(sets);
    Py_DECREF(items);
    return 0;
fail:
    for (k = 0; k < count; k++)
        aniso_pointset_free(sets[k]);
    PyMem_Free(sets);
    Py_DECREF(items);
    return -1;
}

/* A name for a callable in messages and results: its __qualname__. */
static void
callable_name(PyObject *fn, char *buf, size_t size)
{
    PyObject *q = PyObject_GetAttrString(fn, "__qualname__");
    if (!q || !PyUnicode_Check(q)) {
        PyErr_Clear();
        snprintf(buf, size, "callable");
    } else {
        snprintf(buf, size, "%s", PyUnicode_AsUTF8(q));
    }
    Py_XDECREF(q);
}

/* The sampler of obj (a name, a callable, a mapping) in dimension dim (0:
 * the default), called name (NULL: its own), held to n_rule (None, a rule
 * name, or a list of N); -1 with an exception. */
static int
py_sampler_make(PyObject *obj, size_t dim, const char *name, PyObject *n_rule, py_sampler *p)
{
    char own[256];
    int st = ANISO_SUCCESS;
    memset(p, 0, sizeof *p);
    if (PyUnicode_Check(obj)) {
        const char *spec = PyUnicode_AsUTF8(obj);
        if (name)
            return aniso_py_usage("name= names a callable or a mapping; '%s' keeps its own "
                                  "name", spec), -1;
        if ((st = aniso_sampler_alloc(spec, dim, &p->s)))
            return aniso_py_raise(st, NULL), -1;
    } else if (PyCallable_Check(obj)) {
        if (!name)
            callable_name(obj, own, sizeof own);
        Py_INCREF(obj);
        p->cb.fn = obj;
        p->is_callback = 1;
        if ((st = aniso_sampler_alloc_callback(name ? name : own, dim ? dim : 2,
                                               callback_generate, &p->cb, &p->s))) {
            py_sampler_clear(p);
            return aniso_py_raise(st, NULL), -1;
        }
    } else if (PyMapping_Check(obj)) {
        if (sampler_from_mapping(obj, name ? name : "points", p) < 0)
            return -1;
        if (dim && dim != aniso_sampler_dim(p->s)) {
            py_sampler_clear(p);
            return aniso_py_usage("dim = %zu but the point sets are %zu-D", dim,
                                  aniso_sampler_dim(p->s)), -1;
        }
    } else {
        return aniso_py_usage("sampler: a built-in name, a callable f(n, seed, realization) "
                              "-> (n, d) array, or a mapping N -> list of (N, d) arrays; not "
                              "a %s", Py_TYPE(obj)->tp_name), -1;
    }
    if (n_rule && n_rule != Py_None) {
        if (PyUnicode_Check(n_rule)) {
            aniso_n_rule rule;
            if (aniso_sampler_n_rule_parse(PyUnicode_AsUTF8(n_rule), &rule) ||
                (rule == ANISO_N_LIST && (aniso_error(ANISO_EINVAL, "n_rule='list': give the "
                                                      "list of N itself"), 1))) {
                py_sampler_clear(p);
                return aniso_py_usage("n_rule: %s", aniso_error_message()), -1;
            }
            st = aniso_sampler_set_n_rule(p->s, rule);
        } else {
            PyObject *seq = PySequence_Fast(n_rule, "n_rule: a rule name or a list of N");
            size_t ns[ANISO_VARIANCE_MAX_POINTS];
            Py_ssize_t k, len = seq ? PySequence_Fast_GET_SIZE(seq) : 0;
            if (!seq || len > ANISO_VARIANCE_MAX_POINTS) {
                Py_XDECREF(seq);
                py_sampler_clear(p);
                return seq ? (aniso_py_usage("n_rule: at most %d N", ANISO_VARIANCE_MAX_POINTS),
                              -1) : -1;
            }
            for (k = 0; k < len; k++)
                ns[k] = PyLong_AsSize_t(PySequence_Fast_GET_ITEM(seq, k));
            Py_DECREF(seq);
            if (PyErr_Occurred()) {
                py_sampler_clear(p);
                return -1;
            }
            st = aniso_sampler_set_n_list(p->s, ns, (size_t) len);
        }
        if (st) {
            py_sampler_clear(p);
            return aniso_py_usage("n_rule: %s", aniso_error_message()), -1;
        }
    }
    return 0;
}

/* Raise for a failed run of p: the callable's own exception when it was
 * KeyboardInterrupt (Ctrl-C), else an aniso.Error whose __cause__ is the
 * callable's exception. */
static PyObject *
py_sampler_raise(py_sampler *p, int st)
{
    if (p->is_callback && p->cb.failed) {
        PyObject *t = p->cb.exc_type, *v = p->cb.exc_value, *tb = p->cb.exc_tb;
        if (t && PyErr_GivenExceptionMatches(t, PyExc_KeyboardInterrupt)) {
            p->cb.exc_type = p->cb.exc_value = p->cb.exc_tb = NULL;
            PyErr_Restore(t, v, tb);
            return NULL;
        }
        aniso_py_raise(p->cb.status, aniso_error_message()[0] ? NULL : p->cb.msg);
        if (v) {
            PyObject *et, *ev, *etb;
            PyErr_Fetch(&et, &ev, &etb);
            PyErr_NormalizeException(&et, &ev, &etb);
            Py_INCREF(v);
            PyException_SetCause(ev, v);
            PyErr_Restore(et, ev, etb);
        }
        return NULL;
    }
    return aniso_py_raise(st, NULL);
}

/* ---- shared argument handling ------------------------------------------- */

/* A dimension argument (None: 0). */
static int
dim_arg(PyObject *o, size_t *d)
{
    Py_ssize_t v;
    *d = 0;
    if (!o || o == Py_None)
        return 0;
    v = PyLong_AsSsize_t(o);
    if (v == -1 && PyErr_Occurred())
        return -1;
    if (v < 1 || v > ANISO_MAX_DIM)
        return aniso_py_usage("dim must be in 1 .. %d", ANISO_MAX_DIM), -1;
    *d = (size_t) v;
    return 0;
}

/* Threads for the run (None: leave); the old count into *old. */
static int
threads_arg(PyObject *o, int *old)
{
    long t;
    *old = 0;
    if (!o || o == Py_None)
        return 0;
    t = PyLong_AsLong(o);
    if (t == -1 && PyErr_Occurred())
        return -1;
    if (t < 1 || t > 4096)
        return aniso_py_usage("threads must be in 1 .. 4096"), -1;
#ifdef _OPENMP
    *old = omp_get_max_threads();
    omp_set_num_threads((int) t);
#endif
    return 0;
}

static void
threads_restore(int old)
{
#ifdef _OPENMP
    if (old > 0)
        omp_set_num_threads(old);
#else
    (void) old;
#endif
}

/* A sizes preset name. */
static int
sizes_arg(const char *name, aniso_sizes *s)
{
    if (aniso_variance_sizes_parse(name, s))
        return aniso_py_usage("sizes: %s", aniso_error_message()), -1;
    return 0;
}

/* A JSON text as Python objects (json.loads); steals nothing. */
static PyObject *
json_loads(const char *text)
{
    PyObject *mod = PyImport_ImportModule("json"), *res;
    if (!mod)
        return NULL;
    res = PyObject_CallMethod(mod, "loads", "s", text);
    Py_DECREF(mod);
    return res;
}

/* ---- verify --------------------------------------------------------------- */

/* claims (None or a sequence of 'KEY: RATE') into c[0..*n-1]. */
static int
claims_arg(PyObject *claims, aniso_verify_user_claim *c, size_t *n, size_t max)
{
    PyObject *seq;
    Py_ssize_t k, len;
    *n = 0;
    if (!claims || claims == Py_None)
        return 0;
    if (PyUnicode_Check(claims))
        return aniso_py_usage("claims: a list of 'KEY: RATE' strings, not one string"), -1;
    if (!(seq = PySequence_Fast(claims, "claims: a list of 'KEY: RATE' strings")))
        return -1;
    len = PySequence_Fast_GET_SIZE(seq);
    if ((size_t) len > max) {
        Py_DECREF(seq);
        return aniso_py_usage("claims: at most %zu", max), -1;
    }
    for (k = 0; k < len; k++) {
        PyObject *it = PySequence_Fast_GET_ITEM(seq, k);
        if (!PyUnicode_Check(it) || aniso_verify_claim_parse(PyUnicode_AsUTF8(it), &c[k])) {
            Py_DECREF(seq);
            return aniso_py_usage("claims[%zd]: %s", k, PyUnicode_Check(it)
                                  ? aniso_error_message() : "not a string"), -1;
        }
    }
    *n = (size_t) len;
    Py_DECREF(seq);
    return 0;
}

const char aniso_py_verify_doc[] =
    "verify(sampler, claims=None, sizes='default', seed=1, n_rule=None, budget=None,\n"
    "       threads=None, dim=None, name=None, realizations=None) -> dict\n\n"
    "`aniso verify`: a verdict (PASS, FAIL, INCONCLUSIVE, THEORY, NOMODEL,\n"
    "PREASYMPTOTIC) for every claim about one sampler; returns the dict of\n"
    "`aniso verify --json` (keys results, summary, rules, multiple_testing,\n"
    "provenance), the same numbers for the same seed.\n\n"
    "sampler: a built-in name (samplers()); a callable f(n, seed, realization)\n"
    "  returning an (n, d) array in [0, 1)^d (d = dim, default 2), called\n"
    "  in-process: realisation r must depend only on (seed, r); or a mapping\n"
    "  N -> list of (N, d) arrays (as `aniso verify --input`).\n"
    "claims: your claims, e.g. ['disk: N^-1.5', 'gaussian: O(N^-2)'], checked\n"
    "  with the spectrum's and the published ones in one Holm family.\n"
    "sizes: 'quick', 'default' or 'paper' (as --sizes).  realizations: the\n"
    "  variance sweep's R per N (as -r).  n_rule: the N the sampler can make\n"
    "  ('any', 'square', 'pow2', 'pow4', or a list of N).  threads: OpenMP\n"
    "  threads for this call.  name: the sampler's name in the result.\n"
    "budget: seconds for extending the evidence look by look until every claim\n"
    "  is PASS or FAIL (as `aniso verify --budget`); None: one look.\n\n"
    "A callable that raises, returns NaN, values outside [0, 1), the wrong\n"
    "shape or too few points stops the run with an aniso.Error naming the\n"
    "problem (its exception as __cause__); Ctrl-C stops it with\n"
    "KeyboardInterrupt at the callable's next call.";

/* The options of verify() beyond the sampler; -1 with an exception. */
static int
verify_options(PyObject *sizes, unsigned long long seed, PyObject *realizations,
               aniso_verify_options *vo)
{
    aniso_sizes preset = ANISO_SIZES_DEFAULT;
    aniso_verify_options_default(vo);
    if (sizes && sizes != Py_None) {
        if (!PyUnicode_Check(sizes))
            return aniso_py_usage("sizes: 'quick', 'default' or 'paper'"), -1;
        if (sizes_arg(PyUnicode_AsUTF8(sizes), &preset) < 0)
            return -1;
        aniso_verify_options_sizes(vo, preset);
    }
    vo->seed = seed;
    if (realizations && realizations != Py_None) {
        long r = PyLong_AsLong(realizations);
        if (r == -1 && PyErr_Occurred())
            return -1;
        if (r < 8)
            return aniso_py_usage("realizations must be at least 8"), -1;
        vo->realizations = (size_t) r;
    }
    return 0;
}

/* What `aniso verify` does with R (cmd_verify.c's sampler_realizations):
 * point sets holding fewer realisations than asked make R theirs, or are
 * refused when R was given (have_r) or when they hold fewer than 8; an
 * exec: sampler gets R as its batching hint.  -1 with an exception. */
static int
verify_realizations(aniso_sampler *s, int have_r, aniso_verify_options *vo)
{
    size_t R = aniso_sampler_max_realizations(s);
    aniso_sampler_set_realizations_hint(s, vo->realizations);
    if (R <= 1 || R >= vo->realizations)
        return 0;
    if (have_r)
        return aniso_py_usage("realizations=%zu: the point sets hold only %zu realisations at "
                              "some N: give %zu or fewer, or more sets", vo->realizations, R,
                              R), -1;
    if (R < 8)
        return aniso_py_raise(ANISO_EFORMAT, "the point sets hold only a few realisations at "
                              "some N; verify needs at least 8 per N (or one: a deterministic "
                              "set)"), -1;
    vo->realizations = R;
    return 0;
}

PyObject *
aniso_py_verify(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = { "sampler", "claims", "sizes", "seed", "n_rule", "budget",
                              "threads", "dim", "name", "realizations", NULL };
    PyObject *sampler, *claims = Py_None, *sizes = Py_None, *n_rule = Py_None;
    PyObject *budget = Py_None, *threads = Py_None, *dim_o = Py_None, *real = Py_None, *res;
    const char *name = NULL;
    unsigned long long seed = 1;
    aniso_verify_user_claim uc[64];
    aniso_verify_options vo;
    aniso_verify_result *r = NULL;
    py_sampler p;
    size_t nuc, dim;
    char *text = NULL;
    int st, old;
    (void) self;

    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|OOKOOOOzO:verify", kwlist, &sampler, &claims,
                                     &sizes, &seed, &n_rule, &budget, &threads, &dim_o, &name,
                                     &real))
        return NULL;
    if (dim_arg(dim_o, &dim) < 0 || claims_arg(claims, uc, &nuc, 64) < 0
        || verify_options(sizes, seed, real, &vo) < 0)
        return NULL;
    if (budget != Py_None) {
        double b = PyFloat_AsDouble(budget);
        if (b == -1.0 && PyErr_Occurred())
            return NULL;
        if (!(b > 0.0) || !isfinite(b))
            return aniso_py_usage("verify: budget= must be a positive number of seconds");
        vo.budget = b;
    }
    vo.user_claims = uc;
    vo.nuser_claims = nuc;
    if (py_sampler_make(sampler, dim, name, n_rule, &p) < 0)
        return NULL;
    if (verify_realizations(p.s, real != Py_None, &vo) < 0 || threads_arg(threads, &old) < 0) {
        py_sampler_clear(&p);
        return NULL;
    }
    Py_BEGIN_ALLOW_THREADS
    st = aniso_verify_run(&p.s, 1, &vo, &r);
    Py_END_ALLOW_THREADS
    threads_restore(old);
    if (st || (p.is_callback && p.cb.failed)) {
        aniso_verify_result_free(r);
        res = py_sampler_raise(&p, st ? st : p.cb.status);
        py_sampler_clear(&p);
        return res;
    }
    py_sampler_clear(&p);
    /* aniso_verify_run decided the claims as `aniso verify` does (Holm over
     * the run, the looks of a budget); then the library's one writer of a
     * verify result (the same text as --json). */
    st = aniso_verify_json(&r, 1, &vo, "python: aniso.verify", &text);
    aniso_verify_result_free(r);
    if (st)
        return aniso_py_raise(st, NULL);
    res = json_loads(text);
    free(text);
    return res;
}

/* ---- variance ----------------------------------------------------------- */

/* One fit as a dict (the keys of `aniso variance --json`). */
static PyObject *
fit_dict(const aniso_variance_fit *f)
{
    return Py_BuildValue("{s:d, s:(dd), s:d, s:n, s:O, s:d, s:d, s:O, s:(dd)}", "slope",
                         f->slope, "slope_ci", f->slope_lo, f->slope_hi, "slope_se", f->slope_se,
                         "points_used", (Py_ssize_t) f->points_used, "weighted",
                         f->weighted ? Py_True : Py_False, "chi2_reduced", f->chi2_red,
                         "lack_of_fit_p", f->lof_p, "lack_of_fit",
                         f->lack_of_fit ? Py_True : Py_False, "n_range", f->n_min, f->n_max);
}

/* The sweep's points as a dict of arrays (n, variance, lower, upper, ...). */
static PyObject *
points_dict(const aniso_variance_result *r)
{
    static const char *keys[] = { "variance", "lower", "upper", "predicted", "predicted_se",
                                  "mean", "bias", "bias_se", "dof", "identity_z", "identity_p" };
    const size_t nk = sizeof keys / sizeof keys[0];
    PyObject *d = PyDict_New(), *nv;
    npy_intp cnt = (npy_intp) r->count;
    size_t k, i;
    if (!d)
        return NULL;
    nv = PyArray_SimpleNew(1, &cnt, NPY_INT64);
    if (!nv || PyDict_SetItemString(d, "n", nv) < 0)
        goto fail;
    Py_DECREF(nv);
    nv = NULL;
    for (i = 0; i < r->count; i++)
        ((npy_int64 *) PyArray_DATA((PyArrayObject *) PyDict_GetItemString(d, "n")))[i]
            = (npy_int64) r->points[i].n;
    for (k = 0; k < nk; k++) {
        PyObject *a = PyArray_SimpleNew(1, &cnt, NPY_DOUBLE);
        double *v;
        if (!a)
            goto fail;
        v = PyArray_DATA((PyArrayObject *) a);
        for (i = 0; i < r->count; i++) {
            const aniso_variance_point *q = &r->points[i];
            const double all[] = { q->variance, q->lower, q->upper, q->predicted,
                                   q->predicted_se, q->mean, q->bias, q->bias_se, q->dof,
                                   q->identity_z, q->identity_p };
            v[i] = all[k];
        }
        if (PyDict_SetItemString(d, keys[k], a) < 0) {
            Py_DECREF(a);
            goto fail;
        }
        Py_DECREF(a);
    }
    return d;
fail:
    Py_XDECREF(nv);
    Py_DECREF(d);
    return NULL;
}

/* The result of a sweep as a dict. */
static PyObject *
variance_dict(const aniso_variance_result *r)
{
    return Py_BuildValue("{s:s, s:s, s:s, s:n, s:K, s:n, s:s, s:O, s:d, s:d, s:N, s:N, "
                         "s:N, s:s, s:n, s:d, s:d}", "sampler", r->sampler, "integrand",
                         r->integrand, "integrand_description", r->integrand_description, "dim",
                         (Py_ssize_t) r->dim, "seed", (unsigned long long) r->seed,
                         "realizations", (Py_ssize_t) r->realizations, "statistic",
                         r->no_shift ? "mean squared error" : "variance", "deterministic",
                         r->deterministic ? Py_True : Py_False, "reference", r->reference,
                         "confidence", r->confidence, "fit", fit_dict(&r->fit), "predicted_fit",
                         fit_dict(&r->predicted_fit), "points", points_dict(r),
                         "prediction_note", r->prediction_note, "identity_points",
                         (Py_ssize_t) r->identity_points, "identity_p", r->identity_p_family,
                         "seconds", r->seconds);
}

/* The sweep options of variance(); -1 with an exception. */
static int
variance_options(const char *sizes, unsigned long long seed, PyObject *n, PyObject *real,
                 size_t dim, size_t *nl, aniso_variance_options *o)
{
    aniso_sizes preset;
    aniso_variance_options_default(o);
    if (sizes_arg(sizes, &preset) < 0)
        return -1;
    aniso_variance_options_sizes(o, preset, dim);
    o->seed = seed;
    if (real && real != Py_None) {
        long r = PyLong_AsLong(real);
        if (r == -1 && PyErr_Occurred())
            return -1;
        if (r < 2)
            return aniso_py_usage("realizations must be at least 2"), -1;
        o->realizations = (size_t) r;
    }
    if (n && n != Py_None) {
        PyObject *seq = PySequence_Fast(n, "n: a list of N");
        Py_ssize_t k, len = seq ? PySequence_Fast_GET_SIZE(seq) : 0;
        if (!seq)
            return -1;
        if (len < 1 || len > ANISO_VARIANCE_MAX_POINTS) {
            Py_DECREF(seq);
            return aniso_py_usage("n: 1 .. %d values of N", ANISO_VARIANCE_MAX_POINTS), -1;
        }
        for (k = 0; k < len; k++)
            nl[k] = PyLong_AsSize_t(PySequence_Fast_GET_ITEM(seq, k));
        Py_DECREF(seq);
        if (PyErr_Occurred())
            return -1;
        o->n_list = nl;
        o->n_count = (size_t) len;
    }
    return 0;
}

const char aniso_py_variance_doc[] =
    "variance(sampler, integrand='disk', sizes='default', seed=1, n=None,\n"
    "         realizations=None, dim=None, name=None, n_rule=None, threads=None) -> dict\n\n"
    "`aniso variance`: the Monte Carlo variance of integrand (a built-in name:\n"
    "disk, gaussian, step, ball, lightfield, ...) under Cranley-Patterson\n"
    "rotation over an N sweep (the sizes preset, or the N of n), with\n"
    "chi-square intervals, the exact dual-form prediction where it exists,\n"
    "and the log-log slope.  sampler as for verify().  Returns a dict:\n"
    "sampler, integrand, dim, seed, realizations, reference, fit (slope,\n"
    "slope_ci, ...), predicted_fit, points (arrays n, variance, lower,\n"
    "upper, predicted, ...), prediction_note, identity_p, seconds.";

PyObject *
aniso_py_variance(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = { "sampler", "integrand", "sizes", "seed", "n", "realizations",
                              "dim", "name", "n_rule", "threads", NULL };
    PyObject *sampler, *n = Py_None, *real = Py_None, *dim_o = Py_None, *n_rule = Py_None;
    PyObject *threads = Py_None, *res;
    const char *integrand = "disk", *sizes = "default", *name = NULL;
    unsigned long long seed = 1;
    size_t dim, nl[ANISO_VARIANCE_MAX_POINTS];
    aniso_integrand_params ip;
    aniso_integrand *f = NULL;
    aniso_variance_options o;
    aniso_variance_result *r = NULL;
    py_sampler p;
    int st, old;
    (void) self;

    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|ssKOOOzOO:variance", kwlist, &sampler,
                                     &integrand, &sizes, &seed, &n, &real, &dim_o, &name,
                                     &n_rule, &threads))
        return NULL;
    if (dim_arg(dim_o, &dim) < 0 || py_sampler_make(sampler, dim, name, n_rule, &p) < 0)
        return NULL;
    aniso_integrand_params_default(&ip);
    ip.dim = aniso_sampler_dim(p.s);
    if ((st = aniso_integrand_alloc(integrand, &ip, &f))) {
        py_sampler_clear(&p);
        return aniso_py_raise(st, NULL);
    }
    if (variance_options(sizes, seed, n, real, aniso_sampler_dim(p.s), nl, &o) < 0
        || threads_arg(threads, &old) < 0) {
        aniso_integrand_free(f);
        py_sampler_clear(&p);
        return NULL;
    }
    Py_BEGIN_ALLOW_THREADS
    st = aniso_variance_sweep(p.s, f, &o, &r);
    Py_END_ALLOW_THREADS
    threads_restore(old);
    aniso_integrand_free(f);
    if (st || (p.is_callback && p.cb.failed)) {
        aniso_variance_result_free(r);
        res = py_sampler_raise(&p, st ? st : p.cb.status);
    } else {
        res = variance_dict(r);
        aniso_variance_result_free(r);
    }
    py_sampler_clear(&p);
    return res;
}

/* ---- report ------------------------------------------------------------- */

/* The report result as a dict, with report.json's document under "report". */
static PyObject *
report_dict(const aniso_report_result *r)
{
    size_t nprob = aniso_report_result_problems(r);
    PyObject *msgs = PyList_New((Py_ssize_t) nprob), *doc = Py_None, *res;
    char path[4096];
    FILE *fp;
    size_t i;
    if (!msgs)
        return NULL;
    for (i = 0; i < nprob; i++)
        PyList_SET_ITEM(msgs, (Py_ssize_t) i,
                        PyUnicode_FromString(aniso_report_result_problem(r, i)));
    snprintf(path, sizeof path, "%s/report.json", aniso_report_result_dir(r));
    Py_INCREF(doc);
    if ((fp = fopen(path, "rb"))) {
        PyObject *mod = PyImport_ImportModule("json"), *txt;
        long len;
        char *buf = NULL;
        fseek(fp, 0, SEEK_END);
        len = ftell(fp);
        rewind(fp);
        if (len > 0 && (buf = PyMem_Malloc((size_t) len + 1))
            && fread(buf, 1, (size_t) len, fp) == (size_t) len) {
            buf[len] = '\0';
            txt = mod ? PyObject_CallMethod(mod, "loads", "s", buf) : NULL;
            if (txt) {
                Py_DECREF(doc);
                doc = txt;
            } else {
                PyErr_Clear();
            }
        }
        PyMem_Free(buf);
        Py_XDECREF(mod);
        fclose(fp);
    }
    res = Py_BuildValue("{s:s, s:s, s:s, s:n, s:N, s:n, s:n, s:n, s:n, s:d, s:N}", "name",
                        aniso_report_result_name(r), "dir", aniso_report_result_dir(r),
                        "index", aniso_report_result_index(r), "problems", (Py_ssize_t) nprob,
                        "messages", msgs, "verdicts",
                        (Py_ssize_t) aniso_report_result_verdicts(r), "pass",
                        (Py_ssize_t) aniso_report_result_count(r, ANISO_VERDICT_PASS), "fail",
                        (Py_ssize_t) aniso_report_result_count(r, ANISO_VERDICT_FAIL),
                        "inconclusive",
                        (Py_ssize_t) aniso_report_result_count(r, ANISO_VERDICT_INCONCLUSIVE),
                        "seconds", aniso_report_result_seconds(r), "report", doc);
    return res;
}

const char aniso_py_report_doc[] =
    "report(sampler, out_dir, claims=None, name=None, sizes=None, seed=1, dim=None,\n"
    "       tiny=False, thorough=False, n_rule=None) -> dict\n\n"
    "`aniso report`: the convergence report of a sampler in folder out_dir\n"
    "(index.html, report.json, the figures; replaced when complete).  sampler:\n"
    "a built-in name or 'exec:CMD', or a mapping N -> list of (N, d) arrays\n"
    "(reported as `aniso report --input` reports point files).  claims: your\n"
    "claims ('KEY: RATE'), shown first with their verdicts; name: the\n"
    "report's title; n_rule: as for verify().  sizes: the verdicts' preset\n"
    "('quick', 'default', 'paper'); tiny: seconds-long smoke sizes.  Returns\n"
    "a dict: name, dir, index, problems, messages, verdicts, pass, fail,\n"
    "inconclusive, seconds, and report (report.json's document).\n"
    "A callable is not supported (aniso.UsageError): the library's report\n"
    "takes a sampler spec or point files, not a sampler object.";

/* The sets of a mapping N -> arrays as point files in a new temporary
 * folder (into dir, files[0..*count-1], which the caller removes and
 * frees with remove_files); -1 with an exception. */
static int
write_mapping(PyObject *map, char *dir, size_t dir_size, char ***files, size_t *count)
{
    PyObject *items = PyMapping_Items(map);
    Py_ssize_t k, n = items ? PyList_GET_SIZE(items) : 0;
    const char *tmp = getenv("TMPDIR");
    *files = NULL;
    *count = 0;
    if (!items)
        return -1;
    snprintf(dir, dir_size, "%s/aniso-py-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(dir) || !(*files = PyMem_Calloc((size_t) n + 1, sizeof **files))) {
        Py_DECREF(items);
        dir[0] = '\0';
        return aniso_py_raise(ANISO_EIO, "report: cannot make a temporary folder for the point "
                              "sets"), -1;
    }
    for (k = 0; k < n; k++) {
        aniso_pointset *ps = aniso_py_pointset(PyTuple_GET_ITEM(PyList_GET_ITEM(items, k), 1),
                                               "report");
        char path[4200];
        int st;
        if (!ps) {
            Py_DECREF(items);
            return -1;
        }
        snprintf(path, sizeof path, "%s/points-%zu.txt", dir, aniso_pointset_n(ps));
        st = aniso_pointset_write(ps, path);
        aniso_pointset_free(ps);
        if (st || !((*files)[k] = PyMem_Malloc(strlen(path) + 1))) {
            Py_DECREF(items);
            return aniso_py_raise(st ? st : ANISO_ENOMEM, NULL), -1;
        }
        strcpy((*files)[k], path);
        *count = (size_t) k + 1;
    }
    Py_DECREF(items);
    return 0;
}

static void
remove_files(char *dir, char **files, size_t count)
{
    size_t i;
    for (i = 0; i < count; i++) {
        unlink(files[i]);
        PyMem_Free(files[i]);
    }
    PyMem_Free(files);
    if (dir[0])
        rmdir(dir);
}

/* The user's side of report(): claims, name, N rule into o (c, nl hold
 * them); -1 with an exception. */
static int
report_user(PyObject *claims, PyObject *name, PyObject *n_rule, aniso_verify_user_claim *c,
            size_t *nl, aniso_report_options *o)
{
    if (claims_arg(claims, c, &o->nuser_claims, 64) < 0)
        return -1;
    o->user_claims = c;
    if (name != Py_None) {
        if (!PyUnicode_Check(name))
            return aniso_py_usage("report: name must be a string"), -1;
        o->name = PyUnicode_AsUTF8(name);
    }
    if (n_rule == Py_None)
        return 0;
    if (PyUnicode_Check(n_rule)) {
        o->n_rule_text = PyUnicode_AsUTF8(n_rule);
    } else {
        PyObject *seq = PySequence_Fast(n_rule, "n_rule: a rule name or a list of N");
        Py_ssize_t k, len = seq ? PySequence_Fast_GET_SIZE(seq) : 0;
        if (!seq)
            return -1;
        if (len < 1 || len > ANISO_VARIANCE_MAX_POINTS) {
            Py_DECREF(seq);
            return aniso_py_usage("n_rule: 1 .. %d values of N", ANISO_VARIANCE_MAX_POINTS), -1;
        }
        for (k = 0; k < len; k++)
            nl[k] = PyLong_AsSize_t(PySequence_Fast_GET_ITEM(seq, k));
        Py_DECREF(seq);
        if (PyErr_Occurred())
            return -1;
        o->n_rule_text = "list";
        o->n_list = nl;
        o->n_count = (size_t) len;
    }
    return 0;
}

PyObject *
aniso_py_report(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = { "sampler", "out_dir", "claims", "name", "sizes", "seed", "dim",
                              "tiny", "thorough", "n_rule", NULL };
    PyObject *sampler, *claims = Py_None, *name = Py_None, *sizes = Py_None, *dim_o = Py_None;
    PyObject *n_rule = Py_None, *res;
    const char *dir;
    unsigned long long seed = 1;
    int tiny = 0, thorough = 0, st;
    aniso_verify_user_claim uc[64];
    size_t nl[ANISO_VARIANCE_MAX_POINTS], dim, nfiles = 0;
    aniso_report_options o;
    aniso_report_result *r = NULL;
    aniso_sizes preset;
    char tmpdir[4096] = "", **files = NULL;
    (void) self;

    if (!PyArg_ParseTupleAndKeywords(args, kw, "Os|OOOKOppO:report", kwlist, &sampler, &dir,
                                     &claims, &name, &sizes, &seed, &dim_o, &tiny, &thorough,
                                     &n_rule))
        return NULL;
    if (!PyUnicode_Check(sampler) && (PyCallable_Check(sampler) || !PyMapping_Check(sampler)))
        return aniso_py_usage("report: the sampler must be a sampler spec (a built-in name, "
                              "'exec:CMD') or a mapping N -> arrays; the library's report "
                              "takes no callable");
    if (dim_arg(dim_o, &dim) < 0)
        return NULL;
    aniso_report_options_default(&o);
    o.seed = seed;
    o.dim = dim;
    o.tiny = tiny;
    o.thorough = thorough;
    o.command_line = "python: aniso.report";
    if (sizes != Py_None) {
        if (!PyUnicode_Check(sizes) || sizes_arg(PyUnicode_AsUTF8(sizes), &preset) < 0)
            return PyErr_Occurred() ? NULL : aniso_py_usage("sizes: a preset name");
        o.sizes = (int) preset;
    }
    if (report_user(claims, name, n_rule, uc, nl, &o) < 0)
        return NULL;
    if (!PyUnicode_Check(sampler)) {
        if (write_mapping(sampler, tmpdir, sizeof tmpdir, &files, &nfiles) < 0) {
            remove_files(tmpdir, files, nfiles);
            return NULL;
        }
        if (!o.name)
            o.name = "points";
        Py_BEGIN_ALLOW_THREADS
        st = aniso_report_input((const char *const *) files, nfiles, dir, &o, &r);
        Py_END_ALLOW_THREADS
        remove_files(tmpdir, files, nfiles);
    } else {
        const char *spec = PyUnicode_AsUTF8(sampler);
        Py_BEGIN_ALLOW_THREADS
        st = aniso_report_sampler(spec, dir, &o, &r);
        Py_END_ALLOW_THREADS
    }
    if (st) {
        aniso_report_result_free(r);
        return aniso_py_raise(st, NULL);
    }
    res = report_dict(r);
    aniso_report_result_free(r);
    return res;
}
