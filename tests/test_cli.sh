#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_cli.sh: run the built `aniso` as a user would: help, version, the
# sampler table, generate for every sampler, user programs, and every
# bad-input path (one-line message naming file and line, non-zero exit,
# no partial output).
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"

expect 0 "--help" "$ANISO" --help
grep -q "generate" "$tmp/out" && ok || bad "--help lists no commands"
expect 0 "--version" "$ANISO" --version
grep -q "^aniso [0-9]" "$tmp/out" && ok || bad "--version prints no version"
expect 2 "no command" "$ANISO"
expect 2 "unknown command" "$ANISO" frobnicate
expect 0 "samplers" "$ANISO" samplers
for s in random regular jitter nrooks multijitter cmj sobol sobol-owen halton \
         halton-scrambled stratified4d stratified2d multijitter-shuffled cmj-shuffled; do
    grep -q "^$s " "$tmp/out" && ok || bad "samplers does not list $s"
done
expect 0 "samplers --json" "$ANISO" samplers --json
if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d) >= 14' "$tmp/out" \
        && ok || bad "samplers --json is not a JSON array of 14+ samplers"
fi

# Every sampler writes valid points that aniso reads back.
for s in random regular jitter nrooks multijitter cmj sobol sobol-owen halton \
         halton-scrambled stratified4d stratified2d multijitter-shuffled cmj-shuffled; do
    case $s in
        stratified4d) n=256 ;;
        *) n=64 ;;
    esac
    expect 0 "generate $s" "$ANISO" generate --sampler "$s" -n $n --realizations 2 -o "$tmp/$s.txt"
    expect 0 "read back $s" "$ANISO" generate --input "$tmp/$s.txt" -o "$tmp/$s.copy"
    lines=$(grep -cv '^#' "$tmp/$s.txt")
    [ "$lines" -eq $((2 * n)) ] && ok || bad "$s wrote $lines point lines, expected $((2 * n))"
done

# Other tools' formats: PSA (count line first) and UTK ('#' between realisations).
data=${TEST_SRCDIR:-.}/data
expect 0 "read PSA file" "$ANISO" generate --input "$data/psa-jitter16.txt"
[ "$(grep -cv '^#' "$tmp/out")" -eq 16 ] && ok || bad "PSA file did not give 16 points"
expect 0 "read UTK file" "$ANISO" generate --input "$data/utk-two.txt"
grep -q '^# realizations 2$' "$tmp/out" && ok || bad "UTK file did not give 2 realisations"

# Same seed, same bytes; another seed, other bytes.
"$ANISO" generate --sampler jitter -n 256 --seed 7 -o "$tmp/a.txt"
"$ANISO" generate --sampler jitter -n 256 --seed 7 -o "$tmp/b.txt"
"$ANISO" generate --sampler jitter -n 256 --seed 8 -o "$tmp/c.txt"
cmp -s "$tmp/a.txt" "$tmp/b.txt" && ok || bad "same seed gave different files"
cmp -s "$tmp/a.txt" "$tmp/c.txt" && bad "different seeds gave the same file" || ok
OMP_NUM_THREADS=1 "$ANISO" generate --sampler cmj -n 100 --realizations 8 -o "$tmp/t1.txt"
OMP_NUM_THREADS=2 "$ANISO" generate --sampler cmj -n 100 --realizations 8 -o "$tmp/t2.txt"
cmp -s "$tmp/t1.txt" "$tmp/t2.txt" && ok || bad "thread count changed the output"

# N the sampler cannot do; --round.
expect_msg 3 "nearest" "jitter N=10" "$ANISO" generate --sampler jitter -n 10
expect 0 "jitter --round" "$ANISO" generate --sampler jitter -n 10 --round
[ "$(grep -cv '^#' "$tmp/out")" -eq 9 ] && ok || bad "--round did not give N = 9"
expect_msg 2 "unknown sampler" "unknown sampler" "$ANISO" generate --sampler nope -n 4
expect_msg 3 "4-dimensional" "stratified4d in 2-D" "$ANISO" generate --sampler stratified4d -n 16 -d 2
expect_msg 2 "needs an integer in 1..1073741824" "bad -n" "$ANISO" generate --sampler random -n abc
expect_msg 2 "exactly one" "no sampler" "$ANISO" generate -n 4
expect_msg 2 "must be in 1..1073741824" "absurd N" "$ANISO" generate --sampler random -n 99999999999

# Bad point files: file, line and problem in one line, exit 3.
printf '0.1 0.2\n0.3 zz\n' >"$tmp/nan.txt"
expect_msg 3 "nan.txt:2: field 2 'zz' is not a number" "non-number" "$ANISO" generate --input "$tmp/nan.txt"
printf '0.1 0.2\n0.3 NaN\n' >"$tmp/nan2.txt"
expect_msg 3 "nan2.txt:2: field 2 is NaN" "NaN" "$ANISO" generate --input "$tmp/nan2.txt"
printf '0.1 0.2\n1.5 0.3\n' >"$tmp/out1.txt"
expect_msg 3 "out1.txt:2: coordinate 1.5 is outside" "outside" "$ANISO" generate --input "$tmp/out1.txt"
expect 0 "--wrap" "$ANISO" generate --input "$tmp/out1.txt" --wrap
grep -q "^0.5 0.29999" "$tmp/out" && ok || bad "--wrap did not fold 1.5 to 0.5"
printf '0.1 0.2\n0.3\n' >"$tmp/rag.txt"
expect_msg 3 "rag.txt:2: ragged" "ragged" "$ANISO" generate --input "$tmp/rag.txt"
: >"$tmp/empty.txt"
expect_msg 3 "empty.txt: no points" "empty" "$ANISO" generate --input "$tmp/empty.txt"
printf '4\n0.1 0.2\n0.3 0.4\n' >"$tmp/count.txt"
expect_msg 3 "count.txt:1: count line says 4" "count" "$ANISO" generate --input "$tmp/count.txt"
printf '0.1 0.2\n#\n0.3 0.4\n0.5 0.6\n' >"$tmp/size.txt"
expect_msg 3 "size.txt:4: realisation 2" "realisation size" "$ANISO" generate --input "$tmp/size.txt"
expect_msg 3 "points have 2 coordinates, expected 3" "wrong dimension" "$ANISO" generate --input "$tmp/size.txt" -d 3
expect_msg 4 "cannot open" "missing file" "$ANISO" generate --input "$tmp/none.txt"

# A failed run leaves an existing output untouched and no temporary file.
echo keep >"$tmp/keep.txt"
expect 3 "failed generate" "$ANISO" generate --sampler jitter -n 10 -o "$tmp/keep.txt"
[ "$(cat "$tmp/keep.txt")" = keep ] && ok || bad "failed run replaced the output"
ls "$tmp" | grep -q '\.tmp\.' && bad "temporary file left behind" || ok
expect 4 "unwritable output" "$ANISO" generate --sampler random -n 4 -o "$tmp/no/such/dir.txt"

# Shear, shift, projection.
expect 0 "shear" "$ANISO" generate --sampler stratified4d -n 256 --shear 0.5 -o "$tmp/sh.txt"
expect 0 "shear read back" "$ANISO" generate --input "$tmp/sh.txt"
expect_msg 3 "4-D" "shear on 2-D" "$ANISO" generate --sampler jitter -n 16 --shear 0.5
expect_msg 3 "measure-preserving" "bad shear matrix" "$ANISO" generate --sampler jitter -n 16 --shear-matrix 2,0,0,1
expect 0 "shear matrix" "$ANISO" generate --sampler jitter -n 16 --shear-matrix 1,1,0,1 --shift
expect 0 "project" "$ANISO" generate --sampler stratified4d -n 16 --project 0,2
[ "$(grep -v '^#' "$tmp/out" | head -n1 | wc -w)" -eq 2 ] && ok || bad "--project kept the wrong number of coordinates"

# exec: a user's program (no shell unless written).
cat >"$tmp/mysampler.sh" <<'EOS'
#!/bin/sh
# prints n points of the 1-D lattice {k/n} paired with a constant
n=$1; i=0
while [ $i -lt "$n" ]; do echo "$i $n" | awk '{printf "%.17g 0.5\n", $1/$2}'; i=$((i+1)); done
EOS
chmod +x "$tmp/mysampler.sh"
expect 0 "exec sampler" "$ANISO" generate --sampler "exec:$tmp/mysampler.sh {n} {seed} {realization}" -n 8 --realizations 2
[ "$(grep -cv '^#' "$tmp/out")" -eq 16 ] && ok || bad "exec sampler gave the wrong number of points"
expect_msg 3 "printed 1 realisation(s) of 8 points, expected one of 9" "exec wrong N" \
    "$ANISO" generate --sampler "exec:sh -c 'n=8; i=0; while [ \$i -lt \$n ]; do echo 0.5 0.5; i=\$((i+1)); done'" -n 9
expect_msg 4 "exited with status 3" "exec failing" "$ANISO" generate --sampler "exec:sh -c 'exit 3'" -n 4
expect_msg 4 "cannot run" "exec missing program" "$ANISO" generate --sampler "exec:/no/such/program" -n 4
expect_msg 4 "timed out" "exec timeout" "$ANISO" generate --sampler "exec:sleep 5" -n 4 --timeout 0.3
expect_msg 3 "is not a number" "exec bad points" "$ANISO" generate --sampler "exec:echo 0.5 abc" -n 1

# verify on a user's point files, one per N.
for n in 16 64 256 1024; do
    "$ANISO" generate --sampler jitter -n $n --realizations 16 --seed 3 -o "$tmp/v$n.txt"
done
# Two files of one N are realisations of that N (as in every command), so
# this is one N: too few for a sweep.
expect_msg 3 "fewer than 2 valid N" "verify duplicate N" \
    "$ANISO" verify --input "$tmp/v64.txt" --input "$tmp/v64.txt"
expect 0 "verify --input" "$ANISO" verify --input "$tmp/v16.txt" --input "$tmp/v64.txt" \
    --input "$tmp/v256.txt" --input "$tmp/v1024.txt" --n-range 16:1024 --realizations 16 \
    --profile-range 64:1024 --max-halfwidth 1 --json
if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); r=d["results"][0]; assert r["dim"]==2 and len(r["claims"])==3' "$tmp/out" \
        && ok || bad "verify --input JSON lacks its three claims"
fi
expect_msg 2 "exactly one of" "verify two sources" "$ANISO" verify --sampler jitter --all

# Bad option values exit 2 and state the valid range (issue 13).
expect_msg 2 "must be in 1..64" "-d 65" "$ANISO" generate --sampler jitter -n 16 -d 65
expect_msg 2 "must be in 1..2147483648" "-r 2^40" "$ANISO" generate --sampler random -n 16 -r 1099511627776
expect_msg 2 "must be in 1..1073741824" "-n 2^40" "$ANISO" generate --sampler random -n 1099511627776
expect_msg 2 "above the limit of 2147483648 coordinates" "N x d x R" "$ANISO" generate --sampler random -n 100000 -r 100000
expect_msg 2 "did you mean 'jitter'" "sampler typo" "$ANISO" generate --sampler jiter -n 16
expect_msg 2 "exec: needs a command" "empty exec:" "$ANISO" generate --sampler exec: -n 4
expect_msg 2 "exec: needs a command" "blank exec:" "$ANISO" generate --sampler "exec:  " -n 4
expect_msg 2 "must be in (0, 1e+06]" "--timeout -1" "$ANISO" generate --sampler "exec:true" -n 4 --timeout -1
expect_msg 2 "must be in (0, 1e+06]" "--timeout 1e9" "$ANISO" generate --sampler "exec:true" -n 4 --timeout 1e9
expect_msg 2 "must be in \[-1e+06, 1e+06\]" "--shear 1e300" "$ANISO" generate --sampler stratified4d -n 16 --shear 1e300
expect_msg 2 "takes one value" "-n LIST in generate" "$ANISO" generate --sampler jitter -n 16,25
expect_msg 2 "needs a value" "missing value" "$ANISO" generate --sampler jitter -n
expect_msg 2 "must be in 1..64" "predict -d 65" "$ANISO" predict --b 2 -d 65 --class worst

# Typos get a suggestion; 'aniso help CMD' is the command's --help.
expect_msg 2 "did you mean 'generate'" "command typo" "$ANISO" genrate
expect_msg 2 "did you mean '--sampler'" "option typo" "$ANISO" generate --smapler jitter -n 4
expect_msg 2 "did you mean '--json'" "samplers option typo" "$ANISO" samplers --jsn
expect 0 "help generate" "$ANISO" help generate
grep -q "^Usage: aniso generate" "$tmp/out" && ok || bad "aniso help generate prints no usage"
"$ANISO" generate --help | cmp -s - "$tmp/out" && ok || bad "help generate differs from generate --help"
expect_msg 2 "did you mean 'profile'" "help typo" "$ANISO" help profle
for c in samplers generate spectrum profile predict; do
    "$ANISO" help $c | grep -q -- "--help" && ok || bad "help $c does not list --help"
done
"$ANISO" help spectrum | grep -q -- "--quiet" && ok || bad "spectrum help does not document --quiet"

# Output to a full device is an I/O failure (exit 4) with the reason, for
# every command (the check is in main.c, after the command returns).
if [ -w /dev/full ]; then
    for args in "samplers" "samplers --json" "predict --b 2 -d 2 --class worst --no-confirm" \
                "generate --sampler jitter -n 16" "help verify" "verify --help" \
                "variance --help" "report --help" "prove --help" "--help" "--version"; do
        # shellcheck disable=SC2086
        "$ANISO" $args >/dev/full 2>"$tmp/err"
        st=$?
        [ "$st" -eq 4 ] && grep -q "No space left on device" "$tmp/err" && ok \
            || bad "'$args' > /dev/full: exit $st, $(cat "$tmp/err")"
    done
fi

# One vocabulary: aliases kept, --round says when it changes N.
expect 0 "predict --dim" "$ANISO" predict --b 2 --dim 2 --class worst --no-confirm
expect 0 "predict --d (old spelling)" "$ANISO" predict --b 2 --d 2 --class worst --no-confirm
expect 0 "--realisations" "$ANISO" generate --sampler random -n 4 --realisations 3
[ "$(grep -c '^#$' "$tmp/out")" -eq 2 ] && ok || bad "--realisations 3 did not give 3 realisations"
expect_msg 0 "--round: N = 10 -> 9" "--round note" "$ANISO" generate --sampler jitter -n 10 --round
expect 0 "--round quiet" "$ANISO" generate --sampler jitter -n 10 --round --quiet
[ ! -s "$tmp/err" ] && ok || bad "--quiet still printed the --round note"

# Several --input files are realisations of one N; -r with --input is an
# error and --seed a warning (never silently ignored).
expect 0 "two PSA files" "$ANISO" generate --input "$data/psa-jitter16.txt" --input "$data/psa-jitter16.txt"
grep -q '^# realizations 2$' "$tmp/out" && ok || bad "two PSA files did not give 2 realisations"
[ "$(grep -cv '^#' "$tmp/out")" -eq 32 ] && ok || bad "two PSA files did not give 2 x 16 points"
expect_msg 2 "does not apply to --input" "-r with --input" "$ANISO" generate --input "$data/psa-jitter16.txt" -r 4
expect_msg 2 "does not apply to --input" "-n with --input" "$ANISO" generate --input "$data/psa-jitter16.txt" -n 16
expect_msg 0 "no effect with --input" "--seed with --input" "$ANISO" generate --input "$data/psa-jitter16.txt" --seed 5
expect_msg 2 "2 different N" "inputs of two N" "$ANISO" generate --input "$data/psa-jitter16.txt" --input "$tmp/v64.txt"

# --columns picks the point out of a CSV with other fields (here an index
# column first); the 3 rows hold 3 known points, so the read-back is exact.
printf 'i,x,y\n1,0.25,0.5\n2,0.75,0.125\n3,0.5,0.875\n' >"$tmp/indexed.csv"
expect 0 "--columns 2,3" "$ANISO" generate --input "$tmp/indexed.csv" --columns 2,3
[ "$(grep -v '^#' "$tmp/out" | awk '{printf "%s,%s;", $1+0, $2+0}')" = "0.25,0.5;0.75,0.125;0.5,0.875;" ] \
    && ok || bad "--columns 2,3 did not read columns 2 and 3"
expect 3 "index column without --columns" "$ANISO" generate --input "$tmp/indexed.csv" --dim 2
expect_msg 2 "columns" "bad --columns" "$ANISO" generate --input "$tmp/indexed.csv" --columns 0,2
# --max-memory: 100000 2-D points need 1.6 MB, far above 1K, so the
# generate must fail before allocating, naming the limit.
"$ANISO" generate --sampler random -n 100000 --max-memory 1K >"$tmp/out" 2>"$tmp/err"
got=$?
if [ "$got" -eq 3 ] || [ "$got" -eq 4 ]; then ok; else bad "--max-memory 1K: exit $got, expected 3 or 4"; fi
grep -q "memory limit" "$tmp/err" && ok || { bad "--max-memory 1K does not name the limit"; cat "$tmp/err"; }
expect_msg 2 "max-memory" "bad --max-memory" "$ANISO" generate --sampler random -n 4 --max-memory 12Q
expect 0 "--max-memory 1G" "$ANISO" generate --sampler random -n 4 --max-memory 1G

# variance on the shared parser: names checked before anything runs, values
# out of range name the range, and the old spellings still work.
expect_msg 2 "did you mean 'disk'" "variance unknown integrand" "$ANISO" variance -s jitter -f disc
expect_msg 2 "(0, 0.25]" "variance --radius range" "$ANISO" variance -s jitter -f disk --radius 0.5
expect_msg 2 "(0, 1)" "variance --confidence range" "$ANISO" variance -s jitter -f disk --confidence 1
expect 0 "variance -n LIST --realisations" "$ANISO" variance -s jitter -f disk -n 16,64 --realisations 20 -o "$tmp/var"
[ "$(grep -cv '^#' "$tmp/var.csv")" -eq 3 ] && ok || bad "variance -n 16,64 did not give a header and 2 rows"

echo "test_cli.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
