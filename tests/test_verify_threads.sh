#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_verify_threads.sh: verify's work items give the same bits whatever
# the thread count (issue 14): the JSON of a small run of a 2-D and a 4-D
# sampler is identical, apart from the timing fields, for
# OMP_NUM_THREADS=1 and 2.  Every value is computed by one item from
# (seed, item) alone and reduced in item order, so equality is exact, not
# within a tolerance.
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"

run() { # NAME THREADS ARGS...: the JSON without timing fields into $tmp/NAME.THREADS
    name=$1
    t=$2
    shift 2
    OMP_NUM_THREADS=$t "$ANISO" verify --json --quiet "$@" >"$tmp/raw" 2>"$tmp/err"
    rc=$?
    [ $rc -le 1 ] || bad "$name with $t threads: exit $rc ($(cat "$tmp/err"))"
    grep -v '"seconds"' "$tmp/raw" >"$tmp/$name.$t"
}
for t in 1 2; do
    run jitter $t --sampler jitter --sizes quick --n 16,36,64,144 -r 16 --profile-range 256:1024
    run stratified2d $t --sampler stratified2d --sizes quick --n 16,64,256 -r 16 \
        --profile-range 64:256
done
for name in jitter stratified2d; do
    [ -s "$tmp/$name.1" ] || bad "$name: no JSON"
    cmp -s "$tmp/$name.1" "$tmp/$name.2" && ok || {
        bad "$name: the JSON differs between 1 and 2 threads"
        diff "$tmp/$name.1" "$tmp/$name.2" | head -10
    }
done

echo "test_verify_threads: $pass passed, $fail failed"
[ $fail -eq 0 ]
