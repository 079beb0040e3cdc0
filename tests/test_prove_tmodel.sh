#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_prove_tmodel.sh: identities and integrals over a real range
# certified by a Taylor model in the parameter (src/theory/expr_tmodel.c,
# proofs/README.md "Taylor models"): true identities of calculus PROVED
# (each a textbook identity, named in its comment), a false one with a
# bump too narrow for sampling never PROVED (and --require proved exits
# 1), an operation with no series (min) left to the checks as before.
# tests/false-claims/adv-11-tmodel.claim holds false claims of this kind
# that must be FAILED (test_false_claims.sh).
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"

cat >"$tmp/true.claim" <<'CLAIM'
precision 256
# sin 2p = 2 sin p cos p (sin 2p > 0 on the range, so rel is meaningful)
identity double-angle: sin(2*p) = 2*sin(p)*cos(p)
    for p in [0.1, 1.5]
# log p^2 = 2 log p for p > 1, Gamma(p + 1) = p Gamma(p), (sqrt p)^3 = p^1.5
identity log-square: log(p^2) = 2*log(p)
    for p in [2, 5]
identity gamma-step: gamma(p + 1) = p*gamma(p)
    for p in [1, 2]
identity root-power: sqrt(p)^3 + p = p^1.5 + p
    for p in [0.5, 4]
# the Dirichlet kernel |sum_a exp(2 pi i s a)|^2 = sin^2(pi s m)/sin^2(pi s),
# with the integer m enumerated (abs: both sides vanish at s = j/m)
identity dirichlet: sum(cos(2*pi*s*a), a, 0, m - 1)^2 + sum(sin(2*pi*s*a), a, 0, m - 1)^2 \
        = sin(pi*s*m)^2/sin(pi*s)^2
    for s in [0.05, 0.95], m in [2, 4] int; tol 1e-40 abs
# d/dr (-exp(-r^2)/2) = r exp(-r^2): a moving lower limit, a tail to inf
integral gauss-tail: int(r*exp(-r^2), r, a, inf) = exp(-a^2)/2
    for a in [0.5, 4]
# int_0^1 exp(-p x) dx = (1 - exp(-p))/p: an integrand that reads p
# (each of the 49 coefficients integrated: within the model's work
# allowance on [1, 1.5], which the first box and its halves certify)
integral laplace: int(exp(-p*x), x, 0, 1) = (1 - exp(-p))/p
    for p in [1, 1.5]
# int_0^p cos x dx = sin p: a moving upper limit
integral moving: int(cos(x), x, 0, p) = sin(p)
    for p in [0.2, 1.5]
CLAIM
expect 0 "true Taylor-model claims" "$ANISO" prove --require proved "$tmp/true.claim"
n=$(grep -c "certified (Arb Taylor model, .*PROVED$" "$tmp/out")
[ "$n" -eq 8 ] && ok || { bad "$n of 8 steps PROVED by a Taylor model"; cat "$tmp/out"; }

# a bump of height 1e-30 and width 1e-7 at p = 1.2345678 (false there
# by 1e-30 >> 1e-40, true to 1e-40 outside |p - c| < 1e-6): 32 random
# points miss it with probability 1 - 3e-5, so it may be CHECKED, but
# never PROVED; --require proved exits 1
cat >"$tmp/bump.claim" <<'CLAIM'
precision 256
identity bump: exp(p)*exp(-p) = 1 + 1e-30*exp(-((p - 1.2345678)/1e-7)^2)
    for p in [0, 2]; tol 1e-40 abs
CLAIM
"$ANISO" prove "$tmp/bump.claim" >"$tmp/out" 2>"$tmp/err"
if grep -q "PROVED$" "$tmp/out"; then bad "a false bump PROVED"; cat "$tmp/out"; else ok; fi
expect 1 "bump under --require proved" "$ANISO" prove --require proved "$tmp/bump.claim"

# a term below the tolerance is within it: 1e-45 sin(p) under tol 1e-40
# (|difference| <= 1e-45 everywhere) is PROVED
cat >"$tmp/within.claim" <<'CLAIM'
precision 256
identity within: exp(p)*exp(-p) + 1e-45*sin(p) = 1
    for p in [0, 2]; tol 1e-40 abs
CLAIM
expect 0 "a difference within tol" "$ANISO" prove --require proved "$tmp/within.claim"

# min has no series: the step goes to the sampled check, CHECKED at best
cat >"$tmp/min.claim" <<'CLAIM'
precision 256
identity kink: min(p, 2) + exp(p)*exp(-p) = p + 1
    for p in [0.5, 1.5]
CLAIM
"$ANISO" prove "$tmp/min.claim" >"$tmp/out" 2>"$tmp/err"
grep -q "Taylor model" "$tmp/out" && { bad "min expanded"; cat "$tmp/out"; } || ok

echo "test_prove_tmodel.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
