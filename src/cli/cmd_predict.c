/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/cmd_predict.c: `aniso predict`: the symbolic variance rate for one
 * direction (b, d, c, class) and its numeric confirmation. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>
#include <mpfr.h>

#include "../core/error.h"
#include "../theory/rate.h"
#include "cli.h"
#include "commands.h"

/* What both outputs print. */
typedef struct {
    aniso_rate_class cls;
    const char *bs;
    double b, cc;
    size_t d;
    int confirm;
    const char *rtext, *ctext;
    aniso_rate rate;
    aniso_rate_confirmation cf;
} prediction;

static int
print_json(const prediction *pr)
{
    aniso_rate_class cls = pr->cls;
    const char *bs = pr->bs, *rtext = pr->rtext, *ctext = pr->ctext;
    double b = pr->b, cc = pr->cc;
    size_t d = pr->d;
    int confirm = pr->confirm;
    const aniso_rate rate = pr->rate;
    const aniso_rate_confirmation cf = pr->cf;
    json_t *o = json_pack("{s:s, s:s, s:f, s:I, s:s, s:f, s:i, s:f, s:s, s:f, s:b, s:s}",
                          "class", aniso_rate_class_name(cls), "b", bs, "b_value", b,
                          "d", (json_int_t) d, "c", ctext, "c_value", cc,
                          "q", rate.q, "p", rate.p, "rate", rtext,
                          "variance_slope", -rate.p, "exact", rate.exact,
                          "regime", rate.regime);
    char *text;
    json_object_set_new(o, "p_fraction", json_pack("{s:I, s:I}", "num",
                                                    (json_int_t) rate.p_num, "den",
                                                    (json_int_t) rate.p_den));
    json_object_set_new(o, "bound", json_string("O (the paper's upper bound); Theta for "
                                               "the model integrand"));
    if (confirm)
        json_object_set_new(o, "confirmation",
                            json_pack("{s:b, s:f, s:i, s:f, s:[f,f,f], s:[f,f,f], s:f, "
                                      "s:f, s:I, s:s}", "pass", cf.pass,
                                      "p_fit", cf.p_fit[rate.q < 3 ? rate.q : 2],
                                      "q_fit", cf.q_fit, "p_error", cf.p_err,
                                      "p_fit_by_q", cf.p_fit[0], cf.p_fit[1], cf.p_fit[2],
                                      "rms_by_q", cf.rms[0], cf.rms[1], cf.rms[2],
                                      "log2_n_lo", cf.log2n_lo, "log2_n_hi", cf.log2n_hi,
                                      "points", (json_int_t) cf.npoints,
                                      "model", cf.model ? cf.model : ""));
    text = json_dumps(o, JSON_INDENT(2));
    json_decref(o);
    if (!text)
        return ANISO_EXIT_RUNTIME;
    puts(text);
    free(text);
    return ANISO_EXIT_OK;
}

static void
print_text(const prediction *pr)
{
    aniso_rate_class cls = pr->cls;
    const char *bs = pr->bs, *rtext = pr->rtext, *ctext = pr->ctext;
    size_t d = pr->d;
    int confirm = pr->confirm;
    const aniso_rate rate = pr->rate;
    const aniso_rate_confirmation cf = pr->cf;
    char ptext[64];
    if (rate.p_den == 1)
        snprintf(ptext, sizeof ptext, "%ld", rate.p_num);
    else
        snprintf(ptext, sizeof ptext, "%ld/%ld", rate.p_num, rate.p_den);
    printf("class %s, b = %s, d = %zu, c = %s (rho_k ~ N^%s)\n", aniso_rate_class_name(cls),
           bs, d, ctext, ctext);
    printf("rate: Var = O(%s)   [%s; tight (Theta) when the integrand's energy in the "
           "cone is bounded below]\n", rtext, rate.regime);
    if (rate.exact && rate.p_den == 1)
        printf("p = %s%s\n", ptext, rate.q ? ", times log N" : "");
    else if (rate.exact)
        printf("p = %s = %.6g%s\n", ptext, rate.p, rate.q ? ", times log N" : "");
    else
        printf("p = %.6g (near %s)%s\n", rate.p, ptext, rate.q ? ", times log N" : "");
    printf("variance slope (d log Var / d log N): %.6g%s\n", -rate.p,
           rate.q ? " (plus the log factor)" : "");
    if (confirm) {
        int q = rate.q < 3 ? rate.q : 2;
        printf("numeric confirmation: %s: fitted p = %.5f (error %.2g, needs <= 0.01), "
               "best log power q = %d (needs %d); residuals q=0 %.2g, q=1 %.2g, q=2 %.2g\n",
               cf.pass ? "PASS" : "FAIL", cf.p_fit[q], cf.p_err, cf.q_fit, rate.q,
               cf.rms[0], cf.rms[1], cf.rms[2]);
        printf("  N range: 2^%.6g .. 2^%.6g (%zu points)\n", cf.log2n_lo, cf.log2n_hi,
               cf.npoints);
        printf("  model: %s\n", cf.model ? cf.model : "");
    }
}

int
aniso_cmd_predict(int argc, char **argv)
{
    const char *bs = NULL, *cs = NULL, *cls_s = NULL;
    long bn = 0, bd = 1, cn = 0, cd = 1;
    size_t d = 0;
    int confirm = 1, no_confirm = 0, json, st, exit_code = ANISO_EXIT_OK;
    const aniso_cli_opt opts[] = {
        { "b", 0, ANISO_CLI_STRING, &bs, 0, 0, 0, "B", "profile exponent (2, 0.5, 3/2)",
          .seen = NULL },
        { "dim", 'd', ANISO_CLI_SIZE, &d, 1, 64, 0, "D", "dimension, 1..64 (also --d)",
          .seen = NULL },
        { "d", 0, ANISO_CLI_SIZE, &d, 1, 64, ANISO_CLI_HIDDEN, "D", NULL, .seen = NULL },
        { "c", 0, ANISO_CLI_STRING, &cs, 0, 0, 0, "C",
          "growth of the knee, rho_k ~ N^C (default 1/D)", .seen = NULL },
        { "class", 0, ANISO_CLI_STRING, &cls_s, 0, 0, 0, "CLASS", "worst or best",
          .seen = NULL },
        { "no-confirm", 0, ANISO_CLI_FLAG, &no_confirm, 0, 0, 0, NULL,
          "skip the numeric confirmation", .seen = NULL },
        { .name = NULL }
    };
    const aniso_cli_spec spec = {
        "predict", "predict --b B -d D [--c C] --class worst|best [--json] [--no-confirm]",
        "Print the asymptotic rate of the variance, Var ~ N^-p (log N)^q, for a\n"
        "sampler whose profile along a direction is monomial with exponent b\n"
        "(P_S ~ (rho/rho_k)^b below the knee rho_k) and whose knee grows as\n"
        "rho_k ~ N^c (c = 1/d for an isotropic sampler: N_k = N^(1/d)), for the\n"
        "worst-case (indicator of a smooth convex body) or best-case (smooth)\n"
        "integrand class (Singh & Jarosz 2017, supplementary Eq. 24-33):\n\n"
        "  worst, b > 1:      N^-(1+c)          worst, b = 1:  N^-(1+c) log N\n"
        "  worst, 0 < b < 1:  N^-(1+b c)        best, b > 0:   N^-(1+b c)\n"
        "  b = 0 or c = 0:    N^-1\n\n"
        "p is printed as a fraction and a decimal, with the variance slope -p of\n"
        "log Var against log N.  The rate is then confirmed by integrating the\n"
        "monomial profile times the class's model spectrum in MPFR over N = 2^100\n"
        "and beyond and fitting C N^-p (ln N + c0)^q.",
        ANISO_CLI_JSON, opts,
        "Exit status: 0 (confirmed), 1 the numeric confirmation disagrees, 2 usage.\n"
    };
    aniso_cli_common com;
    aniso_rate_class cls;
    aniso_rate rate;
    aniso_rate_confirmation cf;
    char rtext[64], ctext[64];
    double b, cc;

    aniso_cli_common_init(&com);
    if ((st = aniso_cli_parse(&spec, &com, argc, argv)) != ANISO_CLI_RUN)
        return st;
    json = com.json;
    confirm = !no_confirm;
    if (!bs || !d || !cls_s)
        return aniso_cli_usage_error("predict", "--b, -d and --class are required");
    if (aniso_rate_parse_rational(bs, &bn, &bd) || bn < 0)
        return aniso_cli_usage_error("predict", "--b needs a number >= 0 (2, 0.5, 3/2), not "
                                     "'%s'", bs);
    if (cs) {
        if (aniso_rate_parse_rational(cs, &cn, &cd) || cn < 0)
            return aniso_cli_usage_error("predict", "--c needs a number >= 0 (1/2, 0.5), not "
                                         "'%s'", cs);
    } else {
        cn = 1;
        cd = (long) d;
    }
    if (aniso_rate_class_parse(cls_s, &cls))
        return aniso_cli_usage_error("predict", "--class must be 'worst' or 'best', not '%s'",
                                     cls_s);
    if ((st = aniso_rate_predict_q(cls, bn, bd, (unsigned) d, cn, cd, &rate)))
        return aniso_cli_error("predict", st);
    aniso_rate_format(&rate, rtext, sizeof rtext);
    b = (double) bn / (double) bd;
    cc = (double) cn / (double) cd;
    if (cd == 1)
        snprintf(ctext, sizeof ctext, "%ld", cn);
    else
        snprintf(ctext, sizeof ctext, "%ld/%ld", cn, cd);
    memset(&cf, 0, sizeof cf);
    if (confirm) {
        if ((st = aniso_rate_confirm(cls, b, (unsigned) d, cc, &rate, NULL, &cf))) {
            aniso_rate_confirmation_clear(&cf);
            mpfr_free_cache();
            return aniso_cli_error("predict", st);
        }
        if (!cf.pass)
            exit_code = ANISO_EXIT_FAIL;
    }
    {
        prediction pr = { cls, bs, b, cc, d, confirm, rtext, ctext, rate, cf };
        if (json) {
            int code = print_json(&pr);
            if (code)
                exit_code = code;
        } else {
            print_text(&pr);
        }
    }
    aniso_rate_confirmation_clear(&cf);
    mpfr_free_cache();
    return exit_code;
}
