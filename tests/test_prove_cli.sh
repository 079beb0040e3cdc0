#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_prove_cli.sh: `aniso prove` passes on every claim file in proofs/,
# fails (exit 1, a FAILED line) on every deliberately false claim in
# tests/data/false-*.claim, rejects a malformed file (exit 3, file:line:col);
# `aniso predict` agrees with doc/theory.md's rate table row by row.
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"
PROOFS=${PROOFS_DIR:-../proofs}
DATA=${TEST_SRCDIR:-.}/data

# expect STATUS DESCRIPTION CMD...
expect() {
    want=$1; what=$2; shift 2
    "$@" >"$tmp/out" 2>"$tmp/err"
    got=$?
    if [ "$got" -eq "$want" ]; then ok; else
        bad "$what: exit $got, expected $want"
        sed 's/^/  stdout: /' "$tmp/out" | grep -v PROVED | head -20
        sed 's/^/  stderr: /' "$tmp/err" | head -5
    fi
}

# --- every proof holds -------------------------------------------------------
expect 0 "prove --help" "$ANISO" prove --help
grep -q "claim" "$tmp/out" && ok || bad "prove --help says nothing of claim files"
ANISO_PROOFS_DIR=$PROOFS expect 0 "prove on all of $PROOFS" "$ANISO" prove
nclaims=$(ls "$PROOFS"/*.claim | wc -l)
[ "$nclaims" -ge 10 ] && ok || bad "only $nclaims claim files in $PROOFS"
grep -q "^[0-9]* steps in $nclaims files: [0-9]* proved, [0-9]* checked, 0 failed, 0 undecided; 0 malformed files" "$tmp/out" && ok \
    || bad "prove summary: $(tail -n 1 "$tmp/out")"
if grep -q "FAILED$" "$tmp/out"; then bad "a FAILED line on the true proofs"; else ok; fi
# every file contributes rows
for f in "$PROOFS"/*.claim; do
    b=$(basename "$f")
    grep -q "^$b " "$tmp/out" && ok || bad "no rows for $b"
done

# --- JSON ----------------------------------------------------------------------
expect 0 "prove --json" "$ANISO" prove --json "$PROOFS/bigO-sum.claim"
grep -q '"failed": 0' "$tmp/out" && grep -q '"method": "inequality, certified"' "$tmp/out" && ok \
    || bad "prove --json lacks failed/method fields"
if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert d["steps"]' \
        "$tmp/out" && ok || bad "prove --json is not valid JSON"
fi

# --- verdict words (issue 21) -------------------------------------------------------
# a sampled step is CHECKED with its kind; --require proved refuses it; a
# certified one is PROVED either way
printf 'inequality cert: x^2 + 1 > x\n    for x in [-3, 3]\ninequality samp: x^2 + 1 > x\n    for x in [-3, 3]; certify off\n' >"$tmp/words.claim"
expect 0 "prove CHECKED exits 0" "$ANISO" prove "$tmp/words.claim"
grep -q "^words.claim  *cert .*certified.*PROVED$" "$tmp/out" && grep -q "^words.claim  *samp .*sampled at 32 points.*CHECKED$" "$tmp/out" \
    && grep -q "1 proved, 1 checked, 0 failed" "$tmp/out" && ok || bad "verdict words: $(cat "$tmp/out")"
expect 1 "prove --require proved with a CHECKED step" "$ANISO" prove --require proved "$tmp/words.claim"
expect 0 "prove --require proved, certified only" "$ANISO" prove --require proved --step cert "$tmp/words.claim"
expect 2 "prove --require nonsense" "$ANISO" prove --require nonsense "$tmp/words.claim"
expect 0 "prove --json kind" "$ANISO" prove --json "$tmp/words.claim"
grep -q '"kind": "sampled at 32 points, 2 precisions"' "$tmp/out" && grep -q '"checked": 1' "$tmp/out" && ok \
    || bad "prove --json lacks kind/checked"
# --step lists what it skipped
expect 0 "prove --step lists skipped" "$ANISO" prove --step cert "$tmp/words.claim"
grep -q "skipped (--step cert): 1 step" "$tmp/out" && grep -q "words.claim:3: samp" "$tmp/out" && ok \
    || bad "--step does not list the skipped step: $(cat "$tmp/out")"
# N^-1/2 is refused with a hint (not read as (N^-1)/2)
printf 'identity amb: N^-1/2 = N^(-1/2)\n    for N in [1, 2]\n' >"$tmp/amb.claim"
expect 3 "prove N^-1/2" "$ANISO" prove "$tmp/amb.claim"
grep -q "amb.claim:1:.*ambiguous: write N^(-1/" "$tmp/err" && ok || bad "N^-1/2 hint: $(cat "$tmp/err")"

# --- claim files are read in linear time (issue 23 item 5) ---------------------------
# 8 times the continuation lines must cost well under 64 times (quadratic)
# the CPU time: the summary's CPU seconds of a 0.4 MB and a 3.2 MB file
# (about 0.03 and 0.08 s here; the quadratic reader took 0.07 and 5.8 s).
# The bound 20 x + 0.5 s holds for a linear reader under any load (CPU
# time, not wall time) and fails a quadratic one by a factor of 4.
mk_long() {
    { printf 'identity a: 1 = 1\n    tol 1e-30; \\\n'
      awk -v n="$1" 'BEGIN { for (i = 0; i < n; i++) print "    points 3; \\" }'
      printf '    points 3\n'; } >"$2"
}
mk_long 25000 "$tmp/long1.claim"
mk_long 200000 "$tmp/long8.claim"
expect 0 "prove a 0.4 MB continued line" "$ANISO" prove "$tmp/long1.claim"
t1=$(sed -n 's/.*(\([0-9.]*\) s CPU)$/\1/p' "$tmp/out")
expect 0 "prove a 3.2 MB continued line" "$ANISO" prove "$tmp/long8.claim"
t8=$(sed -n 's/.*(\([0-9.]*\) s CPU)$/\1/p' "$tmp/out")
awk -v a="$t1" -v b="$t8" 'BEGIN { exit !(b <= 20 * a + 0.5) }' && ok \
    || bad "reading is not linear: $t1 s for 0.4 MB, $t8 s for 3.2 MB"

# --- every false claim fails -----------------------------------------------------
nfalse=0
for f in "$DATA"/false-*.claim; do
    nfalse=$((nfalse + 1))
    expect 1 "prove $(basename "$f")" "$ANISO" prove "$f"
    grep -q "FAILED$" "$tmp/out" && ok || bad "$(basename "$f"): no FAILED line"
done
[ "$nfalse" -ge 4 ] && ok || bad "only $nfalse false claim files"
# a true and a false file together: exit 1, both reported
expect 1 "prove true + false" "$ANISO" prove "$PROOFS/bigO-sum.claim" "$DATA/false-identity.claim"
grep -qE "(PROVED|CHECKED)$" "$tmp/out" && grep -q "FAILED$" "$tmp/out" && ok || bad "mixed run lacks PROVED/CHECKED or FAILED"

# --step: only the named step is checked (one row), a name found nowhere is
# a usage error (exit 2)
printf 'identity a: 1 = 1\nidentity b: 1 = 2\nidentity c: 2 = 2\n' >"$tmp/steps.claim"
expect 0 "prove --step a" "$ANISO" prove --step a "$tmp/steps.claim"
grep -q "^steps.claim  *a  " "$tmp/out" && ! grep -q "^steps.claim  *[bc] " "$tmp/out" \
    && ok || bad "--step a: $(cat "$tmp/out")"
expect 1 "prove --step b" "$ANISO" prove --step b "$tmp/steps.claim"
expect 2 "prove --step nosuch" "$ANISO" prove --step nosuch "$tmp/steps.claim"
grep -q "no step named 'nosuch'" "$tmp/err" && ok || bad "--step nosuch: $(cat "$tmp/err")"

# --- malformed files: exit 3 with file:line:column ----------------------------------
printf '# a claim with a typo\nidentity a: sin(x = 1\n    for x in [0, 1]\n' >"$tmp/bad.claim"
expect 3 "malformed claim" "$ANISO" prove "$tmp/bad.claim"
grep -q "bad.claim:2:[0-9]*: " "$tmp/err" && ok || bad "malformed: no file:line:col in '$(cat "$tmp/err")'"
printf 'identity a: q + 1 = 1\n' >"$tmp/unknown.claim"
expect 3 "unknown variable" "$ANISO" prove "$tmp/unknown.claim"
grep -q "unknown.claim:1:13: unknown variable 'q'" "$tmp/err" && ok || bad "unknown variable message: $(cat "$tmp/err")"
# a step that cannot be evaluated as written is malformed (exit 3, file:line)
printf 'identity a: log(x) = log(x)\n    for x in [-1, 1] log\n' >"$tmp/m1.claim"
printf 'identity a: x = x\n    for x in [1, 0]\n' >"$tmp/m2.claim"
printf 'pointset P jitter d=2 n=4\nidentity a: coord(P, 0, 9, 0) = 0\n' >"$tmp/m3.claim"
printf 'identity a: sum(1, k, 1, 1e8) = 1e8\n' >"$tmp/m4.claim"
printf 'seed 1e300\nidentity a: 1 = 1\n' >"$tmp/m5.claim"
printf 'identity a: besselj(1.5, 2) = 0\n' >"$tmp/m6.claim"
for m in m1 m2 m3 m4 m5 m6; do
    expect 3 "malformed $m" "$ANISO" prove "$tmp/$m.claim"
    grep -q "$m.claim:[12]:" "$tmp/err" && ok || bad "$m: no file:line in '$(cat "$tmp/err")'"
done
# a malformed file among good ones: counted in the summary, exit 3
expect 3 "malformed among good" "$ANISO" prove "$PROOFS/bigO-sum.claim" "$tmp/m1.claim"
grep -q "; 1 malformed file" "$tmp/out" && ok || bad "summary does not count the malformed file"
# 50,000 nested parentheses: a clean error, not a crash
awk 'BEGIN { s = ""; for (i = 0; i < 50000; i++) s = s "("; printf "identity a: %s1", s;
             s = ""; for (i = 0; i < 50000; i++) s = s ")"; print s " = 1" }' >"$tmp/deep.claim"
expect 3 "deep nesting" "$ANISO" prove "$tmp/deep.claim"
grep -q "nested more than" "$tmp/err" && ok || bad "deep nesting: $(cat "$tmp/err")"
# an exec: point set runs nothing at parse time, nor without --allow-exec
printf '#!/bin/sh\ntouch "$0.ran"\nprintf "0.1 0.1\\n0.6 0.6\\n"\n' >"$tmp/prog.sh"
chmod +x "$tmp/prog.sh"
printf 'pointset P exec:%s d=2 n=2\nidentity a: npoints(P) = 2\n' "$tmp/prog.sh" >"$tmp/exec.claim"
expect 1 "exec point set without consent" "$ANISO" prove "$tmp/exec.claim"
[ ! -e "$tmp/prog.sh.ran" ] && ok || bad "prove ran an exec: sampler without --allow-exec"
grep -q "UNDECIDED$" "$tmp/out" && ok || bad "exec without consent is not UNDECIDED"
expect 0 "exec point set with --allow-exec" "$ANISO" prove --allow-exec "$tmp/exec.claim"
[ -e "$tmp/prog.sh.ran" ] && ok || bad "--allow-exec did not run the sampler"
# inf or NaN on a side is a failure, never skipped
printf 'identity a: exp(x) - exp(x) = 0\n    for x in [1e19, 1e20]; tol 1 abs\n' >"$tmp/inf.claim"
expect 1 "identity with an overflow" "$ANISO" prove "$tmp/inf.claim"
grep -q "FAILED$" "$tmp/out" && ok || bad "overflowing identity not FAILED"
expect 2 "bad --time-limit" "$ANISO" prove --time-limit -1 "$PROOFS/bigO-sum.claim"
expect 4 "missing file" "$ANISO" prove "$tmp/no-such.claim"
expect 2 "prove bad option" "$ANISO" prove --frobnicate

# --- predict: doc/theory.md's table ----------------------------------------------------
# predict_row CLASS B D C RATE: the printed rate and a passing confirmation.
predict_row() {
    expect 0 "predict $1 b=$2 d=$3 c=$4" "$ANISO" predict --class "$1" --b "$2" --d "$3" --c "$4"
    grep -q "O($5)" "$tmp/out" && ok || bad "predict $1 b=$2 d=$3 c=$4: expected $5, got: $(grep rate: "$tmp/out")"
    grep -q "numeric confirmation: PASS" "$tmp/out" && ok || bad "predict $1 b=$2: confirmation did not pass"
}
# one direction (N_k = N^c): worst b > 1, b = 1, 0 < b < 1, b = 0; best
predict_row worst 2 2 1/2 "N^-3/2"
predict_row worst 1 2 1/2 "N^-3/2 log N"
predict_row worst 1/2 2 1/2 "N^-5/4"
predict_row worst 0 2 1/2 "N^-1"
predict_row best 2 2 1/2 "N^-2"
predict_row best 0 2 1/2 "N^-1"
predict_row worst 3 2 1 "N^-2"
predict_row best 3/4 2 1 "N^-7/4"
# isotropic (Pilleboue), c = 1/d by default: d = 3
expect 0 "predict default c" "$ANISO" predict --class worst --b 2 --d 3
grep -q "O(N^-4/3)" "$tmp/out" && ok || bad "predict worst b=2 d=3: $(grep rate: "$tmp/out")"
grep -q "p = 4/3 = 1.33333" "$tmp/out" && ok || bad "predict: p as fraction and decimal"
grep -q "variance slope (d log Var / d log N): -1.33333" "$tmp/out" && ok || bad "predict: variance slope"
grep -q "N range: 2^100 .. 2^400" "$tmp/out" && ok || bad "predict: N range missing"
predict_row worst 1 3 1/3 "N^-4/3 log N"
predict_row worst 0.5 3 1/3 "N^-7/6"
predict_row best 2 3 1/3 "N^-5/3"
expect 0 "predict --json" "$ANISO" predict --class best --b 2 --d 2 --json
grep -q '"rate": "N^-2"' "$tmp/out" && grep -q '"pass": true' "$tmp/out" && ok || bad "predict --json"
expect 0 "predict --help" "$ANISO" predict --help
expect 2 "predict without --b" "$ANISO" predict --d 2 --class worst
expect 2 "predict bad class" "$ANISO" predict --b 2 --d 2 --class typical
expect 2 "predict negative b" "$ANISO" predict --b -1 --d 2 --class worst

echo "test_prove_cli.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
