#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_spectrum_cli.sh: `aniso spectrum` and `aniso profile` as a user runs
# them: every built-in 2-D sampler and a user's point file, the file names,
# CSV headers and JSON keys of issue 3, provenance, and bad input.
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"

# spectrum on every built-in sampler (2-D projection of the 4-D ones)
for s in random regular jitter nrooks multijitter cmj sobol sobol-owen halton halton-scrambled \
         stratified4d stratified2d multijitter-shuffled cmj-shuffled; do
    if "$ANISO" spectrum --sampler "$s" -n 256 --round -r 2 --freq 16 -o "$tmp/$s" --json \
        >"$tmp/$s.json" 2>"$tmp/$s.err"; then ok; else bad "spectrum $s: $(cat "$tmp/$s.err")"; continue; fi
    check "$s: csv header" grep -qx 'u,v,power' "$tmp/$s.csv"
    check "$s: csv rows" test "$(grep -vc '^#' "$tmp/$s.csv")" -eq $((33 * 33 + 1))
    check "$s: radial header" grep -qx 'rho,mean,variance,anisotropy_db,count' "$tmp/$s-radial.csv"
    check "$s: png" sh -c "head -c 8 '$tmp/$s.png' | od -An -c | grep -q 'P   N   G'"
    check "$s: provenance" grep -q '^# blas: ' "$tmp/$s.csv"
    check "$s: json" grep -q '"normalisation"' "$tmp/$s.json"
done

# a user's point file (PSA format), and the exact/nufft paths agree
printf '4\n0.1 0.2\n0.6 0.3\n0.35 0.8\n0.9 0.55\n' >"$tmp/pts.txt"
check "spectrum --input" "$ANISO" spectrum --input "$tmp/pts.txt" --freq 8 --path exact -o "$tmp/in"
check "input dc" grep -q '^0,0,4$' "$tmp/in.csv"
check "profile --input" "$ANISO" profile --input "$tmp/pts.txt" --directions 0,30 -o "$tmp/pin"

# profile: JSON keys per direction, c_k with --n-range
if "$ANISO" profile --sampler jitter -n 1024 -r 8 --directions 0,45,90 --bootstrap 20 --json \
    -o "$tmp/pj" >"$tmp/pj.json" 2>"$tmp/pj.err"; then ok; else bad "profile jitter: $(cat "$tmp/pj.err")"; fi
for key in angle b_k b_k_ci gamma_k rho_k rho_k_ci N_k N_k_ci; do
    check "profile key $key" grep -q "\"$key\"" "$tmp/pj.json"
done
check "profiles csv" grep -qx 'n,angle,lattice,rho,power,count' "$tmp/pj-profiles.csv"
check "fits txt" grep -q 'b_k' "$tmp/pj-fits.txt"
if "$ANISO" profile --sampler multijitter --n-range 64:1024 -r 8 --directions 0,45 --bootstrap 20 \
    --json -o "$tmp/pm" >"$tmp/pm.json" 2>"$tmp/pm.err"; then ok; else bad "profile sweep: $(cat "$tmp/pm.err")"; fi
check "c_k key" grep -q '"c_k_ci"' "$tmp/pm.json"
check "deterministic sweep" "$ANISO" profile --sampler halton --n-range 256:4096 --directions 0 -o "$tmp/ph"
check "deterministic flagged" grep -q 'deterministic sampler' "$tmp/ph-fits.txt"
check "scan" "$ANISO" profile --sampler cmj -n 1024 -r 4 --scan 12 --bootstrap 10 -o "$tmp/ps"

# bad input: usage errors exit 2, bad N exits 3, no partial outputs
"$ANISO" spectrum --sampler jitter -n 1000 -o "$tmp/bad" >/dev/null 2>"$tmp/err"
check "bad N exit 3" test $? -eq 3
check "no partial output" test ! -e "$tmp/bad.csv"
"$ANISO" spectrum --sampler jitter >/dev/null 2>&1
check "missing -n exit 2" test $? -eq 2
"$ANISO" spectrum --sampler jitter -n 256 --dims 0,5 -o "$tmp/bad2" >/dev/null 2>&1
check "bad dims exit 3" test $? -eq 3
"$ANISO" profile --sampler jitter --directions 0 --scan 4 >/dev/null 2>&1
check "directions and scan exit 2" test $? -eq 2
check "spectrum --help" "$ANISO" spectrum --help
check "profile --help" "$ANISO" profile --help

# Option values out of range exit 2 and name the range (issue 13).
usage2() { what=$1; pat=$2; shift 2
    "$@" >/dev/null 2>"$tmp/err"; st=$?
    if [ "$st" -eq 2 ] && grep -q -- "$pat" "$tmp/err"; then ok; else bad "$what: exit $st, $(cat "$tmp/err")"; fi; }
usage2 "--bootstrap 1e12" "must be in 0..100000" "$ANISO" profile --sampler jitter -n 64 --bootstrap 1e12
usage2 "--jmax 1e15" "must be in 1..33554432" "$ANISO" profile --sampler jitter -n 64 --jmax 1e15
usage2 "--cone 0" "must be in (0, 90]" "$ANISO" profile --sampler jitter -n 64 --cone 0
usage2 "--cone 91" "must be in (0, 90]" "$ANISO" profile --sampler jitter -n 64 --cone 91
usage2 "--freq 5000" "must be in 1..4096" "$ANISO" spectrum --sampler jitter -n 64 --freq 5000
usage2 "--tol 1" "must be in \[0, 1)" "$ANISO" spectrum --sampler jitter -n 64 --tol 1
usage2 "--shell 0" "must be in (0, 4096]" "$ANISO" spectrum --sampler jitter -n 64 --shell 0
usage2 "--ratio 1" "must be in \[1.1" "$ANISO" profile --sampler jitter --n-range 64:256 --ratio 1
usage2 "--scan 0" "must be in 1..3600" "$ANISO" profile --sampler jitter -n 64 --scan 0
usage2 "spectrum unknown sampler" "unknown sampler" "$ANISO" spectrum --sampler nope -n 64
usage2 "spectrum -n LIST" "takes one value" "$ANISO" spectrum --sampler jitter --n 64,256
usage2 "profile --n and --n-range" "not both" "$ANISO" profile --sampler jitter --n 64,256 --n-range 64:256
usage2 "spectrum -r with --input" "does not apply to --input" "$ANISO" spectrum --input "$tmp/pts.txt" -r 4
usage2 "profile option typo" "did you mean '--directions'" "$ANISO" profile --sampler jitter --directons 0

# Sweeps: --n LIST, --n-ratio (old spelling of --ratio), and --input files
# of several N all give c_k.
if "$ANISO" profile --sampler jitter --n 64,256,1024 -r 4 --directions 0 --bootstrap 10 --json \
    -o "$tmp/pl" >"$tmp/pl.json" 2>"$tmp/pl.err"; then ok; else bad "profile --n LIST: $(cat "$tmp/pl.err")"; fi
check "--n LIST c_k" grep -q '"c_k_ci"' "$tmp/pl.json"
check "--n LIST three N" test "$(grep -c '^N = ' "$tmp/pl-fits.txt")" -eq 3
check "--n-ratio alias" "$ANISO" profile --sampler jitter --n-range 64:1024 --n-ratio 4 -r 4 --directions 0 --bootstrap 10 -o "$tmp/pr"
check "--n-ratio 4 gives 3 N" test "$(grep -c '^N = ' "$tmp/pr-fits.txt")" -eq 3
for n in 64 256 1024; do "$ANISO" generate --sampler jitter -n $n -r 4 --seed 2 -o "$tmp/in$n.txt"; done
if "$ANISO" profile --input "$tmp/in64.txt" --input "$tmp/in256.txt" --input "$tmp/in1024.txt" \
    --seed 2 --directions 0 --bootstrap 10 --json -o "$tmp/pi" >"$tmp/pi.json" 2>"$tmp/pi.err"; then ok; else bad "profile inputs sweep: $(cat "$tmp/pi.err")"; fi
check "inputs sweep c_k" grep -q '"c_k_ci"' "$tmp/pi.json"
# The same points through --input and through the sampler give the same fits
# (--seed 2 for both: with --input it seeds the bootstrap).
"$ANISO" profile --sampler jitter --n 64,256,1024 -r 4 --seed 2 --directions 0 --bootstrap 10 -o "$tmp/ps2" >/dev/null 2>&1
grep -v '^#' "$tmp/ps2-fits.txt" >"$tmp/ps2-fits.txt.body"
check "inputs sweep = sampler sweep" sh -c "grep -v '^#' '$tmp/pi-fits.txt' | cmp -s - '$tmp/ps2-fits.txt.body'"
# Two files of one N are two realisations.
"$ANISO" generate --sampler jitter -n 256 --seed 9 -o "$tmp/r1.txt"
"$ANISO" generate --sampler jitter -n 256 --seed 10 -o "$tmp/r2.txt"
"$ANISO" spectrum --input "$tmp/r1.txt" --input "$tmp/r2.txt" --freq 8 --no-png --json -o "$tmp/two" >"$tmp/two.json" 2>&1
check "two files, R = 2" grep -q '"realizations": 2' "$tmp/two.json"

# A newline in an argument does not reach the CSV as a line of its own.
nl='x
0,0,999'
"$ANISO" spectrum --sampler jitter -n 64 --freq 4 --no-png -o "$tmp/$nl" >/dev/null 2>&1
check "escaped newline" test "$(grep -c '^0,0,999' "$tmp/$nl.csv")" -eq 0
check "escaped newline in header" grep -q "^# command: .*\\\\n0,0,999" "$tmp/$nl.csv"

# Output to a full device exits 4.
if [ -w /dev/full ]; then
    "$ANISO" spectrum --sampler jitter -n 64 --freq 4 --no-png --json -o "$tmp/full" >/dev/full 2>"$tmp/err"
    check "spectrum --json > /dev/full" test $? -eq 4
    "$ANISO" profile --sampler jitter -n 64 -r 2 --directions 0 --bootstrap 5 -o "$tmp/full" >/dev/full 2>"$tmp/err"
    check "profile > /dev/full" test $? -eq 4
fi

echo "$pass passed, $fail failed"
test "$fail" -eq 0
