/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* expr_bj2int.h: the ball enclosure of besselj2int(n, mu, a, b) =
 * int_a^b x^mu J_n(x)^2 dx (expr_bj2int.c; proofs/README.md, "Certified
 * Bessel integrals").  Internal to the library; not installed. */
#ifndef ANISO_EXPR_BJ2INT_H
#define ANISO_EXPR_BJ2INT_H

#include <arb.h>

#ifdef __cplusplus
extern "C" {
#endif

/* out encloses int_a^b x^mu J_n(x)^2 dx (b = +inf when binf), for
 * 0 <= a <= b: finite ranges by Arb's rigorous integration of the entire
 * (or, for mu + 2n not a nonnegative integer, holomorphic for Re x > 0)
 * integrand, the piece next to 0 of a non-integer power bounded by
 * |J_n(x)| <= (x/2)^n / n!; to +inf (needs -2n - 1 < mu < 0) by the
 * Weber-Schafheitlin integral over (0, inf) less the part over (0, a).
 * Ends that are wide balls are enclosed at their midpoints plus the
 * radius times sup |x^mu| (|J_n| <= 1 on the real line).  ANISO_ENOTSUP
 * (with the reason) outside these conditions, ANISO_ENOCONV when mu is
 * not an exact ball or an end's ball reaches 0 with mu < 0 (split it). */
int aniso_bj2int_enclose(arb_t out, long n, const arb_t mu, const arb_t a, const arb_t b,
                         int binf, slong prec);

#ifdef __cplusplus
}
#endif

#endif
