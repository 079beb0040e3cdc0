#!/bin/sh
# test_prove_cli.sh: `aniso prove` passes on every claim file in proofs/,
# fails (exit 1, a FAIL line) on every deliberately false claim in
# tests/data/false-*.claim, rejects a malformed file (exit 3, file:line:col);
# `aniso predict` agrees with THEORY.md's rate table row by row.
set -u
ANISO=${ANISO_BIN:-../src/aniso}
PROOFS=${PROOFS_DIR:-../proofs}
DATA=${TEST_SRCDIR:-.}/data
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect STATUS DESCRIPTION CMD...
expect() {
    want=$1; what=$2; shift 2
    "$@" >"$tmp/out" 2>"$tmp/err"
    got=$?
    if [ "$got" -eq "$want" ]; then ok; else
        bad "$what: exit $got, expected $want"
        sed 's/^/  stdout: /' "$tmp/out" | grep -v PASS | head -20
        sed 's/^/  stderr: /' "$tmp/err" | head -5
    fi
}

# --- every proof holds -------------------------------------------------------
expect 0 "prove --help" "$ANISO" prove --help
grep -q "claim" "$tmp/out" && ok || bad "prove --help says nothing of claim files"
ANISO_PROOFS_DIR=$PROOFS expect 0 "prove on all of $PROOFS" "$ANISO" prove
nclaims=$(ls "$PROOFS"/*.claim | wc -l)
[ "$nclaims" -ge 9 ] && ok || bad "only $nclaims claim files in $PROOFS"
grep -q "^[0-9]* steps in $nclaims files: [0-9]* passed, 0 failed" "$tmp/out" && ok \
    || bad "prove summary: $(tail -n 1 "$tmp/out")"
if grep -q "FAIL$" "$tmp/out"; then bad "a FAIL line on the true proofs"; else ok; fi
# every file contributes rows
for f in "$PROOFS"/*.claim; do
    b=$(basename "$f")
    grep -q "^$b " "$tmp/out" && ok || bad "no rows for $b"
done

# --- JSON ----------------------------------------------------------------------
expect 0 "prove --json" "$ANISO" prove --json "$PROOFS/bigO-sum.claim"
grep -q '"failed": 0' "$tmp/out" && grep -q '"method": "inequality"' "$tmp/out" && ok \
    || bad "prove --json lacks failed/method fields"
if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert d["steps"]' \
        "$tmp/out" && ok || bad "prove --json is not valid JSON"
fi

# --- every false claim fails -----------------------------------------------------
nfalse=0
for f in "$DATA"/false-*.claim; do
    nfalse=$((nfalse + 1))
    expect 1 "prove $(basename "$f")" "$ANISO" prove "$f"
    grep -q "FAIL$" "$tmp/out" && ok || bad "$(basename "$f"): no FAIL line"
done
[ "$nfalse" -ge 4 ] && ok || bad "only $nfalse false claim files"
# a true and a false file together: exit 1, both reported
expect 1 "prove true + false" "$ANISO" prove "$PROOFS/bigO-sum.claim" "$DATA/false-identity.claim"
grep -q "PASS$" "$tmp/out" && grep -q "FAIL$" "$tmp/out" && ok || bad "mixed run lacks PASS or FAIL"

# --- malformed files: exit 3 with file:line:column ----------------------------------
printf '# a claim with a typo\nidentity a: sin(x = 1\n    for x in [0, 1]\n' >"$tmp/bad.claim"
expect 3 "malformed claim" "$ANISO" prove "$tmp/bad.claim"
grep -q "bad.claim:2:[0-9]*: " "$tmp/err" && ok || bad "malformed: no file:line:col in '$(cat "$tmp/err")'"
printf 'identity a: q + 1 = 1\n' >"$tmp/unknown.claim"
expect 3 "unknown variable" "$ANISO" prove "$tmp/unknown.claim"
grep -q "unknown.claim:1:13: unknown variable 'q'" "$tmp/err" && ok || bad "unknown variable message: $(cat "$tmp/err")"
expect 4 "missing file" "$ANISO" prove "$tmp/no-such.claim"
expect 2 "prove bad option" "$ANISO" prove --frobnicate

# --- predict: THEORY.md's table ----------------------------------------------------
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
