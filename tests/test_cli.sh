#!/bin/sh
# test_cli.sh: run the built `aniso` as a user would: help, version, the
# sampler table, generate for every sampler, user programs, and every
# bad-input path (one-line message naming file and line, non-zero exit,
# no partial output).
set -u
ANISO=${ANISO_BIN:-../src/aniso}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect STATUS DESCRIPTION CMD...: the command exits with STATUS.
expect() {
    want=$1; what=$2; shift 2
    "$@" >"$tmp/out" 2>"$tmp/err"
    got=$?
    if [ "$got" -eq "$want" ]; then ok; else
        bad "$what: exit $got, expected $want"; sed 's/^/  stderr: /' "$tmp/err" | head -5
    fi
}

# expect_msg STATUS PATTERN DESCRIPTION CMD...: also one stderr line matching PATTERN.
expect_msg() {
    want=$1; pat=$2; what=$3; shift 3
    expect "$want" "$what" "$@"
    if grep -q -- "$pat" "$tmp/err" && [ "$(wc -l <"$tmp/err")" -eq 1 ]; then ok; else
        bad "$what: stderr lacks '$pat' or is not one line:"; sed 's/^/  /' "$tmp/err" | head -5
    fi
}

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
expect_msg 3 "two point sets have N = 64" "verify duplicate N" \
    "$ANISO" verify --input "$tmp/v64.txt" --input "$tmp/v64.txt"
expect 0 "verify --input" "$ANISO" verify --input "$tmp/v16.txt" --input "$tmp/v64.txt" \
    --input "$tmp/v256.txt" --input "$tmp/v1024.txt" --n-range 16:1024 --realizations 16 \
    --profile-range 64:1024 --max-halfwidth 1 --json
if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); r=d["results"][0]; assert r["dim"]==2 and len(r["claims"])==3' "$tmp/out" \
        && ok || bad "verify --input JSON lacks its three claims"
fi
expect_msg 2 "exactly one of" "verify two sources" "$ANISO" verify --sampler jitter --all

echo "test_cli.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
