/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* certify_search.h: a local search for a certified counterexample inside
 * the boxes a bisection left undecided (certify_search.c).  Internal to
 * the library; not installed. */
#ifndef ANISO_CERTIFY_SEARCH_H
#define ANISO_CERTIFY_SEARCH_H

#include "certify.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The slack of inequality S at the point pt (one arf per parameter), as a
 * ball: RHS - LHS (LHS - RHS for >=), enclosed in Arb (certify.c).
 * ANISO_ENOTSUP / ANISO_ENOCONV when it has no enclosure there. */
int aniso_certify_slack_at(claimfile *cf, step *S, arf_srcptr pt, arb_t d);

/* Inequality S, whose bisection left the boxes boxes[0..n) undecided
 * (each 2 nparams arf ends, lo_k, hi_k): minimise the slack from the
 * midpoints of a few of them (those of smallest slack among up to 64
 * spread over the list), by golden-section search along each real
 * coordinate in turn, its ends included, and return 1 with pt set when
 * a point's enclosure certifies the violation (a counterexample);
 * 0 otherwise.  At most boxes / 4 + 128 point enclosures (S->boxes, the
 * bisection's budget), within the deadline (CPU seconds, 0: none).
 * Nothing is concluded from a point not certified. */
int aniso_certify_search(claimfile *cf, step *S, arf_struct *const *boxes, size_t n,
                         double deadline, arf_struct *pt);

#ifdef __cplusplus
}
#endif

#endif
