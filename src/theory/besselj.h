/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* besselj.h: the Hankel-series integral of x^mu J_n(x)^2 over [X, Y],
 * X >= 30, with a rigorous error bound.  quad.h includes this header, so
 * code that found aniso_quad_besselj2_power there still does. */
#ifndef ANISO_BESSELJ_H
#define ANISO_BESSELJ_H

#include <mpfr.h>

#ifdef __cplusplus
extern "C" {
#endif

/* int_X^Y x^mu J_n(x)^2 dx for 0 <= n, 30 <= X < Y <= +inf (Y = inf needs
 * mu < 0), from the Hankel expansion J_n^2 = (1/(pi x)) [(P^2+Q^2) +
 * (P^2-Q^2) cos 2chi - 2PQ sin 2chi], term-wise integrals (the oscillating
 * ones by repeated integration by parts), and rigorous bounds for the
 * truncated P, Q series (DLMF 10.17(iii)) and the integration-by-parts
 * remainders.  abserr receives the bound.  Returns ANISO_SUCCESS,
 * ANISO_EINVAL (X too small, Y <= X, divergent), or ANISO_ENOCONV when the
 * series cannot reach value's precision at this X (the bound is still
 * valid). */
int aniso_quad_besselj2_power(mpfr_t value, mpfr_t abserr, long n, const mpfr_t mu,
                              const mpfr_t X, const mpfr_t Y);

#ifdef __cplusplus
}
#endif

#endif
