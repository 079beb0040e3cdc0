/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* verify.h: a verdict for every convergence claim about a sampler.
 *
 * For a sampler, verify
 *  1. measures its directional profiles over an N sweep and fits b_k and
 *     c_k per direction (fit.h): positive-measure cones for generic
 *     integrands, lattice lines for integrands whose energy lies on a line;
 *  2. predicts the rate symbolically (rate.h): a flat direction gives
 *     N^-1, otherwise the infimum over directions of the per-direction
 *     rates, with the log at b = 1;
 *  3. integrates the measured profiles times the integrand's spectrum
 *     (model.h, or the exact lattice-line sum for a step) over the sweep and
 *     fits the slope of that model variance;
 *  4. measures the variance over an N sweep with Cranley-Patterson rotation
 *     (variance.h) and fits its log-log slope with an interval;
 *  5. gives each claim a verdict.  Every claim has an equivalence margin m
 *     (the option `tolerance`, default 0.1) and a p-value for "the true slope
 *     lies within m of -p" (tight claims, two-sided) or "the true slope is
 *     at most -p + m" (upper bounds); the p-values of every claim of the run
 *     form one Holm-Bonferroni family at level alpha.
 *       FAIL          the claim is rejected by Holm (family-wise error <= alpha);
 *       PASS          tight claim N^-p: the whole confidence interval lies in
 *                     [-p - m, -p + m] (two one-sided tests, TOST); upper
 *                     bound O(N^-p): the interval's upper end is <= -p + m;
 *       INCONCLUSIVE  neither, with the reason.  It may replace a PASS (the
 *                     half-width exceeds max_halfwidth, or the slope over the
 *                     upper half of the sweep differs from the whole sweep's,
 *                     in either direction: not yet asymptotic), never a FAIL;
 *       THEORY        a FAIL of a spectrum-derived claim where the measurement
 *                     agrees with the model integral of the measured profiles
 *                     over the same N while the symbolic rate does not: the
 *                     symbolic step (the monomial law), not the sampler, is
 *                     what the measurement refutes.  A finding about the
 *                     theory, counted apart from FAIL.
 *       NOMODEL       "model does not apply": a spectrum-derived claim whose
 *                     fitted monomial model does not describe the sampler's
 *                     variance over the sweep (model_applies = 0: the model
 *                     against the exact identity, or the measurement, per N;
 *                     aniso_modelcheck_verify_shape).  The symbolic rate is
 *                     then not the sampler's, whatever the measurement says:
 *                     no PASS and no FAIL of an invented rate.  The reason
 *                     gives the per-N numbers and what the measurement alone
 *                     would have decided (a Holm rejection stays visible).
 *                     A spectrum claim without a symbolic rate whose model
 *                     does not apply is NOMODEL too ("no symbolic rate").
 *       PREASYMPTOTIC a claim rejected by Holm whose rate holds far out in the
 *                     fitted model (asymptotic_holds, asymptotic_pre: N up to
 *                     2^40) while the model is tested to agree with the
 *                     measurement at the measured N (model_applies = 1, and
 *                     the model integral's slope within the measured interval
 *                     +- m over the common N where both exist): "holds
 *                     asymptotically in the model; the measured range is
 *                     pre-asymptotic (local slope X at N = Y)".  Never a PASS.
 *     Lack of fit (the sweep's ln variance is not a line, lack_of_fit): a
 *     PASS becomes INCONCLUSIVE ("lack of fit: compare per N"); a FAIL stays
 *     a FAIL (the slope-based demotions THEORY and PREASYMPTOTIC are not
 *     made on a slope that does not describe the sweep; NOMODEL, decided
 *     per N, still is).  Order: NOMODEL, then PREASYMPTOTIC, then THEORY.
 *     Only FAIL makes `aniso verify` exit 1.
 *
 * Exponents: b_k and c_k enter the symbolic rate snapped to the single
 * simple value (b: an integer; c: 0, 1/4, 1/3, 1/2, 2/3, 3/4, 1) that their
 * unwidened interval contains, when it contains exactly one; otherwise as
 * the fitted value (and the rate is printed as a fitted number with three
 * significant digits).  b's interval decides flatness (b = 0) and the log
 * regime (b = 1).  An interval that holds three or more c candidates
 * leaves c undetermined: no symbolic rate.
 *
 * Two sources of claims: "spectrum" (the rate the measured spectrum
 * implies, the paper's reasoning applied to this sampler) and "theory"
 * (the rate published for this sampler and integrand class, where one is
 * known).  The paper proves upper bounds; a claim is checked as the
 * asymptotic slope, i.e. as a tight rate, which is only justified where the
 * integrand's energy in the dominant cone is bounded below (true for the
 * disk, ball and Gaussian; for a step it lies on one lattice line, and the
 * claim is about that line alone).
 */
#ifndef ANISO_VERIFY_H
#define ANISO_VERIFY_H

#include <stddef.h>
#include <stdint.h>

#include "../theory/rate.h"
#include "../samplers/sampler.h"
#include "variance.h"
#include "verdict.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The most looks of aniso_verify_run. */
#define ANISO_VERIFY_MAX_LOOKS 8

typedef struct {
    uint64_t layout;             /* the caller's aniso_verify_layout(): set by
                                  * aniso_verify_options_default, checked */
    size_t n_min, n_max;         /* variance sweep (default 16 .. 4096) */
    size_t n_max_4d;             /* its upper end for 4-D samplers (0: n_max) */
    double n_ratio;              /* its spacing (default 2) */
    const size_t *n_list;        /* if set (n_count > 0), the variance sweep's N exactly */
    size_t n_count;
    size_t realizations;         /* variance realisations per N (default 256) */
    size_t profile_n_min, profile_n_max;  /* profile sweep (default 256 .. 16384; x4 in 4-D) */
    double profile_ratio;        /* default 4 */
    size_t profile_realizations; /* default 32 */
    size_t predict_max_n;        /* dual-form prediction up to this N (default 1024) */
    uint64_t seed;               /* default 1 */
    /* Every threshold of the verdicts: margin, max_halfwidth, alpha,
     * confidence, ... (aniso_verdict_rules_default) */
    aniso_verdict_rules rules;
    double shear;                /* light-field plane shear (2) */
    int theory_claims;           /* include the published-rate claims (1) */
    /* The user's claims (aniso_verify_claim_parse), checked beside the
     * spectrum's and the published ones, in the same Holm family. */
    const struct aniso_verify_user_claim *user_claims;
    size_t nuser_claims;
    /* aniso_verify_run: seconds of wall time for extending the evidence of
     * claims neither PASS nor FAIL (0: one look, as aniso_verify_samplers),
     * and the most looks K; with a budget alpha and tost_level are split
     * evenly over the K looks (Bonferroni), whatever the looks taken. */
    double budget;
    size_t max_looks;            /* default 4, at most ANISO_VERIFY_MAX_LOOKS */
    /* Progress (may be NULL): step text and fraction of this sampler done. */
    void (*progress)(void *ctx, const char *sampler, const char *step, double fraction);
    void *progress_ctx;
} aniso_verify_options;

/* aniso_verify_options_default(o) is at the end of this header, after the
 * structs its layout stamp covers. */

/* Set o's sizes (both sweeps' N, realisations, prediction range) to a
 * preset: QUICK (variance N 16..1024, R 64; profiles 256..4096, 8 sets;
 * predictions to N 256), DEFAULT (aniso_verify_options_default's), PAPER
 * (variance N 16..2^20, 2^16 in 4-D, R 1024; profiles 256..65536, 64 sets;
 * predictions to N 4096).  Other fields are left alone. */
void aniso_verify_options_sizes(aniso_verify_options *o, aniso_sizes s);

/* One measured direction. */
typedef struct aniso_verify_direction {
    char label[48];             /* "0 deg cone", "(1,0) line", "(1,0,-2,0) line" */
    int lattice;                /* 1: a lattice line (measure zero); 0: a cone */
    long *dir;                  /* integer direction of a line (dir_len entries;
                                 * NULL for a cone) */
    size_t dir_len;
    double angle, half_angle;   /* cones, degrees */
    double measure;             /* solid angle of the cone (0 for a line) */
    size_t nsweep;              /* N of the profile sweep: the count of n, nbins, rho,
                                 * mean, line and jmax below */
    size_t nalloc;              /* entries allocated in those arrays (>= nsweep) */
    size_t *n;                  /* profile N sweep */
    double b_k, b_k_ci[2];      /* at the largest N */
    double rho_k, N_k;          /* at the largest N (NaN when flat) */
    int flat;
    int zero_region;            /* the profile vanishes below its first peak (a
                                 * lattice, a net): no monomial law applies */
    double c_k, c_k_ci[2];      /* growth over the sweep (NaN when flat) */
    double b_used, c_used;      /* the values the symbolic rate used (snapped) */
    int b_snapped, c_snapped;   /* 1: b_used / c_used is the snapped simple value;
                                 * 0: the fitted value (the interval holds none
                                 * or several candidates) */
    int c_undetermined;         /* c's interval holds >= 3 candidates: no rate */
    /* issue 11 (model): the level gamma_k at the largest N and its growth
     * gamma_k ~ N^g_k over the sweep (modelcheck.h); g_used in the rate. */
    double gamma_k, g_k, g_k_ci[2], g_used;
    /* Mean profile at each N of the sweep (for the model and the report):
     * rho[k] and mean[k] hold nbins[k] values. */
    size_t *nbins;
    double **rho, **mean;
    double **line;              /* line spectra j = 0..jmax[k] (lines only; else NULL) */
    size_t *jmax;
} aniso_verify_direction;

typedef struct aniso_verify_claim {
    char integrand[64];          /* integrand name */
    char label[96];              /* e.g. "disk R=1/4", "step (1,0)", "lightfield s=2, sheared" */
    char integrand_class[16];    /* best, worst, line */
    char source[16];             /* "spectrum" or "theory" */
    int sheared;
    double shear;
    /* prediction */
    aniso_rate rate;
    char rate_text[48];          /* "N^-3/2" */
    double expected_slope;       /* -p */
    char rule[400];              /* how the prediction was made */
    double tolerance;
    int upper_bound;             /* 1: checked as an upper bound O(N^-p) (published
                                  * rates); 0: as a tight rate (spectrum claims) */
    /* model: the measured profiles integrated against the integrand spectrum */
    double model_slope;          /* NaN when not computed */
    int model_disagrees;         /* the model slope is beyond the tolerance of the
                                  * symbolic rate: the monomial law is inadequate */
    char model_note[160];
    /* issue 11 (model): the claim checked far out in the fitted model
     * (aniso_modelcheck_verify_claim): local slope at N = 2^40 and at the
     * measured range's end; holds; holds but pre-asymptotic; the sentence. */
    double asymptotic_slope, asymptotic_local;
    int asymptotic_holds, asymptotic_pre;
    char asymptotic_note[320];
    /* issue 11 (model): whether the fitted model describes the measured
     * sweep (aniso_modelcheck_verify_shape): 1 applies, 0 does not (the
     * symbolic rate is then not the sampler's), -1 not tested. */
    int model_applies;
    char model_applies_note[240];
    /* measurement */
    double slope, slope_ci[2];
    double slope_upper;          /* slope over the upper half of the sweep */
    /* The slopes' standard errors and degrees of freedom (the fit's t
     * family: the interval is slope +- t_nu se), the upper half's too. */
    double slope_se, slope_nu, slope_upper_se, slope_upper_nu;
    double upper_n[2];           /* the upper half's N range */
    /* The local slope at the sweep's top: the fit over its last three N
     * (top_n), NaN when the sweep has fewer. */
    double slope_top, top_n[2];
    double n_lo, n_hi;
    size_t points;
    size_t realizations;         /* the sweep's realisations per N */
    /* Neither PASS nor FAIL: what would decide it (aniso_verdict_needed):
     * realisations over need_n (NaN: a longer sweep is what is needed; all
     * NaN when decided, when nothing is known, or when a NOMODEL, THEORY or
     * PREASYMPTOTIC already has the precision and another rule holds it). */
    double need_realizations, need_n[2];
    int look;                    /* aniso_verify_run: the look whose evidence decided
                                  * the verdict (1-based; 0: not run that way) */
    int sweep;                   /* index into the result's sweeps */
    /* verdict */
    double p_value, p_holm;
    aniso_verdict verdict;
    char reason[640];            /* the rule, its numbers, and any earlier rule's */
    /* The model and the measurement over the N both sweeps share (for the
     * THEORY verdict; NaN when they share fewer than 2 N). */
    double model_slope_common, slope_common, slope_common_ci[2];
    double common_n[2];
    /* The sweep's lack-of-fit test (aniso_variance_fit): 1 when ln variance
     * is not a line over the sweep; its p-value and reduced chi^2. */
    int lack_of_fit;
    double lof_p, chi2_red;
} aniso_verify_claim;

typedef struct {
    char sampler[256];
    size_t dim;
    int deterministic;
    uint64_t seed;
    size_t ndirections;
    aniso_verify_direction *directions;
    size_t nclaims;
    aniso_verify_claim *claims;
    size_t nsweeps;
    aniso_variance_result **sweeps;  /* the measured sweeps the claims use */
    char (*sweep_label)[96];         /* sweep i's label (nsweeps of them) */
    double seconds;
    double sweep_seconds;            /* of them, in the variance sweeps (their share
                                      * prices a larger sweep in aniso_verify_run) */
    /* --budget (aniso_verify_run): the looks taken at the evidence, their
     * sweeps and seconds (look_seconds: wall time, machine-dependent). */
    size_t looks;
    double look_n[ANISO_VERIFY_MAX_LOOKS][2], look_r[ANISO_VERIFY_MAX_LOOKS];
    double look_seconds[ANISO_VERIFY_MAX_LOOKS];
} aniso_verify_result;

/* Verify every claim about one sampler.  d = the sampler's dimension
 * decides which integrands apply: 2-D: disk, gaussian, step along (1,0);
 * 3-D: ball; 4-D: the light field with and without the matching shear, the
 * occluder pixel sheared by its nearest and farthest depth, and a 4-D
 * Gaussian.  Claims get verdicts from this run alone (Holm over its own
 * claims); call aniso_verify_holm() over several results to control the
 * family-wise error across them. */
/* The caller frees *out with aniso_verify_result_free. */
int aniso_verify_sampler(aniso_sampler *s, const aniso_verify_options *o,
                         aniso_verify_result **out);

/* aniso_verify_sampler for count samplers, out[i] the result of s[i]
 * (the same bits as one call each).  Without MPI the samplers are work
 * items on the threads (whole samplers, the 4-D ones first).  Under MPI,
 * with at least one sampler per rank, whole samplers are the items of
 * aniso_sched_run_bytes, handed out costliest first (4-D, then random
 * before deterministic samplers) by its dynamic deal; each result is packed
 * (aniso_verify_result_pack), gathered and unpacked on every rank, so
 * every rank returns every result.  With fewer samplers (or inside an
 * item) they run in turn and their own items are distributed.  On
 * failure, the first failing sampler's status and message (in the order
 * of s), and every out[i] NULL.  Verdicts are per sampler: call
 * aniso_verify_holm() over the results for one family. */
/* The caller frees each out[i] with aniso_verify_result_free. */
int aniso_verify_samplers(aniso_sampler *const *s, size_t count, const aniso_verify_options *o,
                          aniso_verify_result **out);

/* Verify count samplers and decide their claims as verify's command
 * does: aniso_verify_samplers, then Holm over all results
 * (aniso_verify_holm_rules).  With o->budget > 0 the evidence of claims
 * that are neither PASS nor FAIL is extended look by look, in this order:
 * when lack of fit or the transient rule fires on such a claim, the
 * sweep's low N are dropped (it starts at the upper half's start) and its
 * top N raised 4 times; otherwise the top N is raised 4 times and the
 * realisations doubled (an explicit N list keeps its N).  A claim keeps
 * the verdict of the first look that makes it PASS or FAIL.  Every look
 * tests at alpha / K and tost_level / K (K = o->max_looks), so the
 * family-wise error over all looks stays at alpha whatever the looks
 * taken.  The looks are a deterministic function of the data; the budget
 * only decides how many are attempted: the next look runs when the
 * seconds spent plus its estimate (the first look's wall time scaled by
 * the sweeps' work, realisations times the sum of N) fit the budget, so
 * machines differ only in how many looks they take (r->looks).  The caller
 * frees each out[i] with aniso_verify_result_free. */
int aniso_verify_run(aniso_sampler *const *s, size_t count, const aniso_verify_options *o,
                     aniso_verify_result **out);

/* aniso_verify_samplers with options o[i] for sampler s[i]. */
/* The caller frees each out[i] with aniso_verify_result_free. */
int aniso_verify_samplers_each(aniso_sampler *const *s, size_t count,
                               const aniso_verify_options *const *o, aniso_verify_result **out);

/* The whole of r (directions with their profile arrays, claims, sweeps
 * with their points, sweep labels) as one byte buffer: *buf (malloc'ed,
 * the caller frees it with free()) of *len bytes, for another process of
 * the same build (an MPI rank).  Numbers travel as their bytes, so the
 * unpacked result has the same bits. */
int aniso_verify_result_pack(const aniso_verify_result *r, void **buf, size_t *len);

/* A result from aniso_verify_result_pack's buffer (len bytes) into *out,
 * which the caller frees with aniso_verify_result_free.  ANISO_EFORMAT,
 * with *out NULL, for a buffer that is truncated, damaged, or packed by
 * another version or build of aniso. */
int aniso_verify_result_unpack(const void *buf, size_t len, aniso_verify_result **out);

/* How the claims of a run came out (numbers only: the first hidden
 * discrepancy's text is aniso_verify_hidden_discrepancies'). */
typedef struct {
    size_t claims, pass, fail, inconclusive, theory, nomodel, preasymptotic;
    size_t hidden;               /* aniso_verify_hidden_discrepancies over the run */
} aniso_verify_counts;

/* The verdicts of results[0..nres-1] counted into *n. */
void aniso_verify_count(aniso_verify_result *const *results, size_t nres,
                        aniso_verify_counts *n);

/* The run (results[0..nres-1] verified with options o, Holm over all of
 * them already done) as one JSON document: results (directions and claims
 * with their verdicts and reasons), summary counts, the rules with their
 * thresholds, the multiple-testing family and provenance (command: the
 * command line, may be NULL).  *text is malloc'ed; the caller frees it
 * with free().  The one writer of a verify result: `aniso verify --json`
 * prints it. */
int aniso_verify_json(aniso_verify_result *const *results, size_t nres,
                      const aniso_verify_options *o, const char *command, char **text);

/* Frees every claim, sweep and direction with its arrays. */
void aniso_verify_result_free(aniso_verify_result *r);

/* Redo the verdicts of all claims of results[0..count-1] as one family:
 * Holm-Bonferroni at level alpha over all their claims.  Returns the
 * number of claims. */
size_t aniso_verify_holm(aniso_verify_result *const *results, size_t count, double alpha,
                         double max_halfwidth);

/* The verdict logic alone, for one claim (exposed for tests): expected and
 * measured slopes, the measured interval, the slope over the upper half of
 * the sweep (NaN: not checked), the tolerance, the INCONCLUSIVE half-width,
 * and whether the family-wise test rejects the claim.  Writes the reason. */
aniso_verdict aniso_verify_decide(double expected, double slope, const double ci[2],
                                  double slope_upper, double tolerance,
                                  double max_halfwidth, int rejected, int upper_bound,
                                  char *reason, size_t reason_size);

/* The evidence record of claim c for the verdict rules (verdict.h): its
 * fields point into c (rate_text, model_applies_note), so e lives no
 * longer than c. */
void aniso_verify_claim_evidence(const aniso_verify_claim *c, aniso_verdict_evidence *e);

/* Claim c's p-value under rules (the margin is the claim's tolerance). */
double aniso_verify_claim_p_value(const aniso_verify_claim *c, const aniso_verdict_rules *rules);

/* Redo the verdicts of all claims of results[0..count-1] with every rule
 * from rules (alpha, max_halfwidth, ...; the margin stays each claim's
 * tolerance): Holm-Bonferroni at rules->alpha over each family of
 * rules->family (USER: the user's claims form one family, the spectrum and
 * published claims another; ALL: one family).  Returns the number of
 * claims. */
size_t aniso_verify_holm_rules(aniso_verify_result *const *results, size_t count,
                               const aniso_verdict_rules *rules);

/* The whole verdict of one claim from its fields (what aniso_verify_holm
 * does per claim; exposed for tests): aniso_verify_decide, then the
 * NOMODEL, PREASYMPTOTIC, THEORY and lack-of-fit rules of the header
 * comment.  rejected: the family-wise test rejects the claim.  Writes
 * c->verdict and c->reason and returns the verdict. */
aniso_verdict aniso_verify_decide_claim(aniso_verify_claim *c, int rejected,
                                        double max_halfwidth);

/* issue 20 (item 4): what the sampler achieves on the integrand of claim
 * k of r, when that claim is a spectrum claim (the rate its measured
 * directions imply, growing lattice lines included): one line, "disk R=1/4
 * (worst): predicted N^-3/2 (slope -1.500), measured -1.482 [-1.51,
 * -1.45] over N = 16..4096: PASS", or "no symbolic rate (...)" in place of
 * the prediction, into buf of size bytes.  Returns 1 when claim k is a
 * spectrum claim (and writes buf), 0 otherwise.  `verify` prints one per
 * integrand, and the JSON carries the same under "achieves". */
int aniso_verify_achievement(const aniso_verify_result *r, size_t k, char *buf, size_t size);

/* Issue 11's consistency rule over a result: a claim is "hidden" when its
 * prediction and measurement differ by more than twice the half-width
 * and more than 0.25 while its verdict is PASS or INCONCLUSIVE (FAIL and
 * NOMODEL say so; THEORY and PREASYMPTOTIC are explained discrepancies,
 * shown as such).  For an upper bound O(N^-p) only a measured slope
 * shallower than -p counts (a faster rate satisfies the bound).  Returns
 * the number of hidden claims; if text is not
 * NULL it gets the first one's description. */
size_t aniso_verify_hidden_discrepancies(const aniso_verify_result *r, char *text,
                                         size_t text_size);

/* The p-value of "the true slope lies within tolerance of expected"
 * (two-sided), or with upper_bound of "the true slope is at most expected +
 * tolerance" (one-sided), from the slope and its interval (normal
 * approximation). */
double aniso_verify_p_value(double expected, double slope, const double ci[2],
                            double tolerance, double confidence, int upper_bound);

/* A user's claim: `INTEGRAND: RATE` with RATE `N^-P`, `O(N^-P)` or
 * `Theta(N^-P)`, P a decimal or a fraction ("3/2"), optionally followed
 * by `log N` or `(log N)^Q`.  INTEGRAND is a claim key: disk, gaussian,
 * step, ball, lf, lf-sheared, gaussian4, occ-near, occ-far. */
typedef struct aniso_verify_user_claim {
    char key[32];
    aniso_rate rate;
    int upper_bound;
    char text[96];               /* as the user wrote it */
} aniso_verify_user_claim;

/* The versioned layout of this header's structs (core/error.h, "layout
 * stamps"; doc/api.md, "ABI"): the result tree a caller reads field by
 * field (aniso_verify_result, its claims and directions, the variance
 * sweeps under it) and the user's claims, with their text buffers
 * (sampler[256], label[96], reason[640], ...), which are part of the
 * layout: a longer buffer is a new layout.  Bump ANISO_VERIFY_LAYOUT with
 * any change to aniso_verify_options, _direction, _claim, _result, _counts
 * or _user_claim (or to aniso_verdict_rules, which the options hold). */
#define ANISO_VERIFY_LAYOUT 1
static inline uint64_t
aniso_verify_layout(void)
{
    uint64_t h = aniso_layout_mix(aniso_variance_layout(), ANISO_VERIFY_LAYOUT);
    h = aniso_layout_mix(h, sizeof(aniso_verify_options));
    h = aniso_layout_mix(h, sizeof(aniso_verdict_rules));
    h = aniso_layout_mix(h, sizeof(aniso_verify_direction));
    h = aniso_layout_mix(h, sizeof(aniso_verify_claim));
    h = aniso_layout_mix(h, sizeof(aniso_verify_result));
    h = aniso_layout_mix(h, sizeof(aniso_verify_counts));
    return aniso_layout_mix(h, sizeof(aniso_verify_user_claim));
}

/* Fill o with the defaults and the caller's layout stamp, which every
 * function taking the options checks (call it through
 * aniso_verify_options_default). */
void aniso_verify_options_init(aniso_verify_options *o, uint64_t layout);
static inline void
aniso_verify_options_default(aniso_verify_options *o)
{
    aniso_verify_options_init(o, aniso_verify_layout());
}

/* aniso_verify_claim_parse with the caller's layout stamp: ANISO_EINVAL,
 * c untouched, for another layout (c's size is the caller's). */
int aniso_verify_claim_parse_checked(const char *text, aniso_verify_user_claim *c,
                                     uint64_t layout);

/* Parse one `--claim` string into c.  ANISO_EINVAL with a message naming
 * the problem. */
static inline int
aniso_verify_claim_parse(const char *text, aniso_verify_user_claim *c)
{
    return aniso_verify_claim_parse_checked(text, c, aniso_verify_layout());
}

/* Snapping (exposed for tests).  x is the fitted value, ci its unwidened
 * interval; *snapped (may be NULL) says whether a simple value was taken.
 * snap_b: the one integer >= 0 inside ci, else x (NaN when x < 0 and ci
 * excludes 0).  snap_c: the one candidate of 0, 1/4, 1/3, 1/2, 2/3, 3/4, 1
 * inside ci, else x (NaN when ci holds three or more candidates). */
double aniso_verify_snap_b(double x, const double ci[2], int *snapped);
double aniso_verify_snap_c(double x, const double ci[2], int *snapped);

/* Holm-Bonferroni: rejected[i] = 1 for the hypotheses rejected at
 * family-wise level alpha; adjusted[i] gets the Holm-adjusted p-values
 * (may be NULL). */
int aniso_verify_holm_reject(const double *p, size_t m, double alpha, int *rejected,
                             double *adjusted);

#ifdef __cplusplus
}
#endif

#endif
