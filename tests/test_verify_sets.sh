#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_verify_sets.sh: verify makes each (N, realisation) point set once
# per run (issue 14): a user's exec: sampler that logs every run is asked
# for each set exactly once, however many claims (three in 2-D) measure
# their variance on it.  The variance sweep (N = 16, 32, 64, R = 8) and
# the profile sweep (N = 256, 1024 with --profile-range 256:1024 at ratio
# 4, 8 sets each under --sizes quick) share no N, so the distinct sets are
# 3 x 8 + 2 x 8 = 40.  (Before, every claim regenerated the variance
# sets: 3 x 24 + 16 = 88 runs.)
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"
SRC=${TEST_SRCDIR:-.}

log="$tmp/runs"
: >"$log"
"$ANISO" verify --sampler "exec:$SRC/counting-sampler.sh {n} {seed} {realization} $log" \
    --sizes quick --n 16,32,64 -r 8 --profile-range 256:1024 --quiet >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -le 1 ] && ok || bad "verify exited $rc ($(cat "$tmp/err"))"
runs=$(wc -l <"$log" | tr -d ' ')
distinct=$(sort -u "$log" | wc -l | tr -d ' ')
[ "$distinct" -eq 40 ] && ok || bad "$distinct distinct sets asked for, want 40"
[ "$runs" -eq "$distinct" ] && ok || bad "$runs runs of the sampler for $distinct distinct sets"
# Each claim still got its sweep from those sets.
[ "$(grep -c 'identity:' "$tmp/out")" -eq 3 ] && ok || bad "not 3 variance sweeps in the output"

# --sizes takes the three preset names only.
"$ANISO" verify --sampler jitter --sizes huge >/dev/null 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] && grep -q "quick, default, paper" "$tmp/err" && ok \
    || bad "--sizes huge: exit $rc, want 2 naming the presets ($(cat "$tmp/err"))"

echo "test_verify_sets: $pass passed, $fail failed"
[ $fail -eq 0 ]
