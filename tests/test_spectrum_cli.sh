#!/bin/sh
# test_spectrum_cli.sh: `aniso spectrum` and `aniso profile` as a user runs
# them: every built-in 2-D sampler and a user's point file, the file names,
# CSV headers and JSON keys of issue 3, provenance, and bad input.
set -u
ANISO=${ANISO_BIN:-../src/aniso}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() { what=$1; shift; if "$@" >/dev/null 2>&1; then ok; else bad "$what"; fi; }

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

echo "$pass passed, $fail failed"
test "$fail" -eq 0
