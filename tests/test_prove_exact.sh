#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_prove_exact.sh: the exact certificates of issue 21 (proofs/README.md
# "Exact polynomial certificates", "Certified Bessel integrals",
# "Touching inequalities"): true claims PROVED, and false ones of the same
# shapes rejected (tests/false-claims/adv-11-exact.claim holds more, run
# by test_false_claims.sh).  Every expected verdict follows from the
# mathematics stated with the claim.
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"

# max / min of parameters: C1 p + C2 q <= (C1 + C2) max(p, q) <= 2 max(C) max(p, q),
# with equality along p = q (and C1 = C2): PROVED only by the exact cases
cat >"$tmp/poly.claim" <<'CLAIM'
precision 256
inequality lin: a*x + b*y <= (a + b)*max(x, y)
    for a in [0, 5], b in [0, 5], x in [0, 3], y in [0, 3]
inequality three: C1*p + C2*q + C3*r <= 3*max(C1, C2, C3)*max(p, q, r)
    for C1 in [1e-3, 1e3] log, C2 in [1e-3, 1e3] log, C3 in [1e-3, 1e3] log, \
        p in [1e-3, 1e3] log, q in [1e-3, 1e3] log, r in [1e-3, 1e3] log
inequality min-side: min(p, q)*(C1 + C2) <= C1*p + C2*q
    for C1 in [1e-6, 1e6] log, C2 in [1e-6, 1e6] log, p in [1e-12, 1e12] log, q in [1e-12, 1e12] log
inequality ge-form: max(C1, C2)*max(p, q) >= (C1*p + C2*q)/2
    for C1 in [1e-6, 1e6] log, C2 in [1e-6, 1e6] log, p in [1e-12, 1e12] log, q in [1e-12, 1e12] log
inequality strict: x*y < max(x, y)^2 + 1
    for x in [0, 1], y in [0, 1]
# shifted: x >= 2 on its box, so x - 2 is a slack and x^2 >= 4 holds
inequality shifted: 4*max(x, y) <= max(x, y)^2*2
    for x in [2, 7], y in [2, 9]
CLAIM
expect 0 "exact polynomials" "$ANISO" prove --require proved "$tmp/poly.claim"
n=$(grep -c "certified (exact polynomial, [0-9]* cases\{0,1\}) *PROVED$" "$tmp/out")
[ "$n" -eq 6 ] && ok || { bad "$n of 6 exact-polynomial steps PROVED"; cat "$tmp/out"; }
grep -q "three .*36 cases" "$tmp/out" && ok || bad "three terms: not the 3! x 3! = 36 orderings"

# the same shapes with the constant too small or a box below 0: never
# PROVED (a certified counterexample here)
cat >"$tmp/polyfalse.claim" <<'CLAIM'
precision 256
inequality c19: C1*p + C2*q <= 1.99*max(C1, C2)*max(p, q)
    for C1 in [1e-2, 1e4] log, C2 in [1e-2, 1e4] log, p in [1e-2, 1e4] log, q in [1e-2, 1e4] log
inequality below0: a*x + b*y <= (a + b)*max(x, y)
    for a in [-1, 5], b in [0, 5], x in [0, 3], y in [0, 3]
CLAIM
expect 1 "exact polynomials, false" "$ANISO" prove "$tmp/polyfalse.claim"
n=$(grep -c "FAILED$" "$tmp/out")
[ "$n" -eq 2 ] && ok || { bad "$n of 2 false polynomial steps FAILED"; cat "$tmp/out"; }

# besselj2int in Arb, against closed forms that are not the
# Weber-Schafheitlin formula the enclosure uses: int_0^inf J_n^2/x = 1/(2n),
# int_0^inf J_n^2/x^2 = 4/(pi (4n^2 - 1)), int_a^inf J_1^2/x =
# (J_0(a)^2 + J_1(a)^2)/2 (d/dx (J_0^2 + J_1^2) = -2 J_1^2/x), and
# int_0^X x J_1^2 = X^2/2 (J_1(X)^2 - J_0(X) J_2(X)) (DLMF 10.22.5)
cat >"$tmp/bessel.claim" <<'CLAIM'
precision 192
integral n-over-x: besselj2int(n, -1, 0, inf) = 1/(2*n)
    for n in [1, 5] int
integral over-x2: besselj2int(n, -2, 0, inf) = 4/(pi*(4*n^2 - 1))
    for n in [1, 3] int
integral tail: besselj2int(1, -1, a, inf) = (besselj(0, a)^2 + besselj(1, a)^2)/2
    for a in [1, 12] int
integral finite: besselj2int(1, 1, 0, X) = X^2/2*(besselj(1, X)^2 - besselj(0, X)*besselj(2, X))
    for X in [1, 20] int
CLAIM
expect 0 "Bessel integrals" "$ANISO" prove --require proved "$tmp/bessel.claim"
n=$(grep -c "integral, certified .*PROVED$" "$tmp/out")
[ "$n" -eq 4 ] && ok || { bad "$n of 4 Bessel integrals PROVED"; cat "$tmp/out"; }

# touching inequalities: true ones are never FAILED (PROVED at 0 by the
# exact expansion; CHECKED where the touching point is not an expansion
# point), a slope off by 1e-10 is FAILED with its counterexample
cat >"$tmp/touch.claim" <<'CLAIM'
precision 256
inequality at0: 1 + t <= exp(t)
    for t in [-1, 1]
inequality inside: 1 + (t - 1/3) <= exp(t - 1/3)
    for t in [0, 1]
inequality inside-2d: 1 + (x - 0.3) <= exp(x - 0.3) + 1e-2*(y - 0.45)^2
    for x in [0, 1], y in [0, 1]
# true at the integers only ((n - 2.5)^2 >= 1/4), touching at x = 1/3: the
# search for a counterexample must keep n an integer (n = 2.5 is not one)
inequality int-touch: (n - 2.5)^2 + exp(x - 1/3) - (x - 1/3) - 1 >= 0.25
    for n in [0, 5] int, x in [0, 1]
# false for 0 < n < 2e-10, true at every integer: no counterexample
# between the integers
inequality int-slope: 1 + 1.0000000001*n <= exp(n)
    for n in [0, 5] int
CLAIM
expect 0 "touching, true" "$ANISO" prove "$tmp/touch.claim"
grep -q "at0 .*PROVED$" "$tmp/out" && ok || { bad "1 + t <= exp(t) not PROVED"; cat "$tmp/out"; }
if grep -q "FAILED$" "$tmp/out"; then bad "a true touching claim FAILED"; cat "$tmp/out"; else ok; fi
sed 's/1 + t <=/1 + 1.0000000001*t <=/; s/1 + (t - 1\/3)/1 + 1.0000000001*(t - 1\/3)/;
     s/1 + (x - 0.3)/1 + 1.00000001*(x - 0.3)/' "$tmp/touch.claim" >"$tmp/touchf.claim"
expect 1 "touching, false" "$ANISO" prove "$tmp/touchf.claim"
n=$(grep -c "certified counterexample" "$tmp/out")
[ "$n" -eq 3 ] && ok || { bad "$n of 3 false touching steps with a counterexample"; cat "$tmp/out"; }

echo "test_prove_exact.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
