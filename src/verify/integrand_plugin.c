/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verify/integrand_plugin.c: plugin:PATH, a user's integrand in a shared
 * object loaded with dlopen (the symbols are listed in integrand.h). */
#include <config.h>

#include <dlfcn.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "integrand_impl.h"

typedef double (*plugin_fn)(const double *x, size_t d);

typedef struct {
    void *handle;
    plugin_fn eval;
    plugin_fn acf; /* NULL when the object does not export one */
} plugin_data;

static double
plugin_value(const aniso_integrand *f, const double *x)
{
    const plugin_data *q = f->data;
    return q->eval(x, f->d);
}

/* Called only when the object exports one (f->has_acf). */
static double
plugin_acf(const aniso_integrand *f, const double *t)
{
    const plugin_data *q = f->data;
    return q->acf(t, f->d);
}

static void
plugin_free(void *data)
{
    plugin_data *q = data;
    if (q->handle)
        dlclose(q->handle);
    free(q);
}

/* The dimension: the object's aniso_integrand_dim, else p->dim, else 2. */
static int
plugin_dimension(aniso_integrand *f, const plugin_data *q, const char *path,
                 const aniso_integrand_params *p)
{
    const size_t *dim = dlsym(q->handle, "aniso_integrand_dim");
    if (dim)
        f->d = *dim;
    else if (p->dim)
        f->d = p->dim;
    else
        f->d = aniso_integrand_plugin.dim_default;
    if (p->dim && f->d != p->dim)
        return aniso_error(ANISO_ENOTSUP, "integrand plugin '%s' is %zu-dimensional, not "
                           "%zu-D", path, f->d, p->dim);
    if (f->d < 1 || f->d > ANISO_MAX_DIM)
        return aniso_error(ANISO_ENOTSUP, "integrand plugin '%s': dimension %zu out of range",
                           path, f->d);
    return ANISO_SUCCESS;
}

static int
plugin_init(aniso_integrand *f, const char *path, const aniso_integrand_params *p)
{
    const double *ref;
    plugin_data *q;
    void *sym;
    const char *e;
    int st;

    if (!*path)
        return aniso_error(ANISO_EINVAL, "plugin: needs a path, as plugin:./libmyf.so");
    if (!(f->data = q = calloc(1, sizeof *q)))
        return aniso_error(ANISO_ENOMEM, "out of memory");
    q->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!q->handle) {
        e = dlerror();
        return aniso_error(ANISO_EIO, "cannot load integrand plugin '%s': %s", path,
                           e ? e : "unknown error");
    }
    sym = dlsym(q->handle, "aniso_integrand_eval");
    if (!sym)
        return aniso_error(ANISO_EFORMAT, "integrand plugin '%s' does not export "
                           "double aniso_integrand_eval(const double *x, size_t d)", path);
    /* POSIX guarantees the object-to-function pointer conversion for dlsym. */
    memcpy(&q->eval, &sym, sizeof sym);
    ref = dlsym(q->handle, "aniso_integrand_reference");
    if (!ref)
        return aniso_error(ANISO_EFORMAT, "integrand plugin '%s' does not export "
                           "const double aniso_integrand_reference (its integral)", path);
    if (!isfinite(*ref))
        return aniso_error(ANISO_EFORMAT, "integrand plugin '%s': reference is not finite",
                           path);
    if ((st = plugin_dimension(f, q, path, p)))
        return st;
    sym = dlsym(q->handle, "aniso_integrand_autocorrelation");
    if (sym)
        memcpy(&q->acf, &sym, sizeof sym);
    f->has_acf = q->acf != NULL;
    aniso_igd_set_ref_double(f, *ref, 0.5 * fabs(*ref) * DBL_EPSILON, "given by the plugin");
    snprintf(f->description, sizeof f->description, "plugin %s d=%zu%s", path, f->d,
             q->acf ? " (with autocorrelation)" : "");
    return ANISO_SUCCESS;
}

/* dim_min 0: the object decides its dimension when it is loaded. */
const aniso_integrand_type aniso_integrand_plugin = {
    "plugin:", "PATH",
    "a C plugin exporting double aniso_integrand_eval(const double *x, size_t d) and "
    "const double aniso_integrand_reference",
    ANISO_INTEGRAND_UNKNOWN, 2, 0, 0,
    NULL, plugin_init, plugin_value, NULL, plugin_acf, plugin_free
};
