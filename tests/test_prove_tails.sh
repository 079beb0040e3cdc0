#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_prove_tails.sh: integrals to inf certified with a tail majorant
# (src/theory/expr_tail.c, proofs/README.md "Certified integrals"): true
# closed forms PROVED (the values are textbook: Gaussian integrals,
# Gamma functions, int x^-p), integrands with no certified tail bound
# (decay 1/x, log, an exp that grows) never PROVED, and a claim false
# beyond its tolerance FAILED (tests/false-claims/adv-10-tails.claim
# holds more, checked by test_false_claims.sh).
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"

cat >"$tmp/true.claim" <<'CLAIM'
precision 256
integral gauss: int(exp(-x^2), x, -inf, inf) = sqrt(pi)
integral gauss-shift: int(exp(-(x - 1)^2), x, -inf, inf) = sqrt(pi)
integral half: int(exp(-x^2/2), x, 0, inf) = sqrt(pi/2)
integral moment: int(r^(d - 1)*exp(-r^2), r, 0, inf) = gamma(d/2)/2
    for d in [1, 6] int
integral expo: int(x^k*exp(-x), x, 0, inf) = gamma(k + 1)
    for k in [0, 5] int
integral power: int(x^-3, x, 2, inf) = 1/8
integral mixed: int((1 + x^2)*exp(-x^2) + x^-4, x, 1, inf) = \
    int((1 + x^2)*exp(-x^2), x, 1, 30) + 1/3
# (from 1/2: x^-3 has a pole at 0, where no enclosure of min(1, x^-3) is finite)
integral kinked: int(min(1, x^-3), x, 1/2, inf, 1) = 1
integral bessel: int(besselj(0, x)*exp(-x^2), x, 0, inf) = \
    sqrt(pi)/2*exp(-1/8)*besseli0(1/8)
CLAIM
# besseli0 is not in the language: I_0(1/8) as its series
sed -i 's|besseli0(1/8)|sum((1/16)^(2*k)/gamma(k + 1)^2, k, 0, 40)|' "$tmp/true.claim"
expect 0 "true tails" "$ANISO" prove --require proved "$tmp/true.claim"
n=$(grep -c "integral, certified .*PROVED$" "$tmp/out")
[ "$n" -eq 9 ] && ok || { bad "$n of 9 tails PROVED"; cat "$tmp/out"; }

# a branch point or pole at the lower end (r^b, b real, at r = 0;
# min(1, x^-3)): the piece [0, e] bounded directly, e f([0, e]), and a
# box [0, h] enclosed with its lower end at 0 (x^1.5 of a ball reaching
# below 0 would be NaN); a close false value FAILED
cat >"$tmp/branch.claim" <<'CLAIM'
precision 256
integral branch: int(r^1.5*exp(-r^2), r, 0, inf) = gamma(5/4)/2
integral branch-b: int(r^(d - 1 + b)*exp(-r^2), r, 0, inf) = gamma((d + b)/2)/2
    for d in [1, 4] int, b in [0.5, 0.5]
integral pole: int(min(1, x^-3), x, 0, inf, 1) = 3/2
integral scaled: int((r/100)^2.5, r, 0, 1.5) = 1.5^3.5/(3.5*100^2.5)
inequality root: r^1.5 <= 1
    for r in [0, 0.999]
inequality root-pole: r^2.5*min(1, (r/1.5)^-3) <= 1
    for r in [0, 0.001]
CLAIM
expect 0 "branch points" "$ANISO" prove --require proved "$tmp/branch.claim"
n=$(grep -c "certified .*PROVED$" "$tmp/out")
[ "$n" -eq 6 ] && ok || { bad "$n of 6 branch-point steps PROVED"; cat "$tmp/out"; }
sed 's|= gamma(5/4)/2|= gamma(5/4)/2*(1 + 1e-35)|; s|= 3/2$|= 3/2 + 1e-36|' "$tmp/branch.claim" \
    >"$tmp/branch-off.claim"
"$ANISO" prove "$tmp/branch-off.claim" >"$tmp/out" 2>"$tmp/err"
n=$(grep -cE "^branch-off.claim  *(branch|pole) .*FAILED$" "$tmp/out")
[ "$n" -eq 2 ] && ok || { bad "$n of 2 false branch-point values FAILED"; cat "$tmp/out"; }

# no certified tail: sin(x)/x^1.0001 (the envelope |sin| <= 1 leaves
# x^-1.0001, whose tail to 2^-128 needs T beyond any doubling) and a
# divergent exp(x^2/4 - x): never PROVED
cat >"$tmp/none.claim" <<'CLAIM'
precision 128
integral slow: int(sin(x)/x^1.0001, x, 1, inf) = 0.6
integral grows: int(exp(x^2/4 - x), x, 0, inf) = 1
CLAIM
"$ANISO" prove "$tmp/none.claim" >"$tmp/out" 2>"$tmp/err"
if grep -q "PROVED$" "$tmp/out"; then bad "a tail with no certified bound PROVED"; cat "$tmp/out"; else ok; fi

# close to the truth but false: FAILED with exit 1
cat >"$tmp/false.claim" <<'CLAIM'
precision 256
integral off: int(x^-2*exp(-x), x, 1, inf) + int(exp(-x^2), x, -inf, inf) = \
    int(x^-2*exp(-x), x, 1, inf) + sqrt(pi)*(1 + 1e-38)
CLAIM
expect 1 "false tail" "$ANISO" prove "$tmp/false.claim"
grep -q "FAILED$" "$tmp/out" && ok || { bad "the false tail not FAILED"; cat "$tmp/out"; }

echo "test_prove_tails.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
