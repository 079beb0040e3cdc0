#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_exec_batch.sh: a user's sampler as users run it (issues 22 and 23):
# the {count} batch protocol and its errors, --jobs, no sampler outliving
# aniso whatever kills it, --input folders and globs, too few realisations
# in files, and user strings escaped in every header written.  Each case is
# a row of doc/robustness.md.
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"
src=${TEST_SRCDIR:-$(dirname "$0")}
count="$src/counting-sampler.sh"

# A batch printed by `printf FORMAT`, for the protocol's error cases.
# pts FILE: its points (the header names the command, which differs)
pts() { grep -v '^#' "$1"; }
batch() { printf '%s' "exec:sh -c 'printf \"$1\"' {count}"; }

## X1 a batch gives the same points as one run per realisation
expect 0 "batch: single runs" $ANISO generate -s "exec:$count {n} {seed} {realization} $tmp/l1" -n 16 -r 7 --seed 3 -o "$tmp/single.txt"
expect 0 "batch: {count}" $ANISO generate -s "exec:$count {n} {seed} {realization} $tmp/l2 {count}" -n 16 -r 7 --seed 3 -o "$tmp/batch.txt"
pts "$tmp/single.txt" >"$tmp/single.pts"
pts "$tmp/batch.txt" >"$tmp/batch.pts"
cmp -s "$tmp/single.pts" "$tmp/batch.pts" && ok || bad "batch: points differ from single runs"
# 7 realisations without a hint: two batches of ceil(7/2) = 4
[ "$(wc -l <"$tmp/l2")" -eq 2 ] && ok || bad "batch: $(wc -l <"$tmp/l2") runs for 7 realisations, expected 2"
expect 0 "batch: --jobs 1" $ANISO generate -s "exec:$count {n} {seed} {realization} $tmp/l3 {count}" -n 16 -r 7 --seed 3 --jobs 1 -o "$tmp/batch1.txt"
pts "$tmp/batch1.txt" | cmp -s - "$tmp/batch.pts" && ok || bad "batch: --jobs 1 and 2 differ"
expect 0 "single: --jobs 3" $ANISO generate -s "exec:$count {n} {seed} {realization} $tmp/l4" -n 16 -r 7 --seed 3 --jobs 3 -o "$tmp/single3.txt"
pts "$tmp/single3.txt" | cmp -s - "$tmp/single.pts" && ok || bad "single runs: --jobs 1 and 3 differ"

## X2 the batch protocol's errors: one line naming the command, the batch,
## the realisation and the line
expect 0 "batch: comments and blank lines" $ANISO generate -s "$(batch '# mine\n0.1 0.2\n\n0.3 0.4\n#\n')" -n 2 -o -
expect_msg 3 "batch of realisations 0-0: realisation 0, line 2: the output ended without the line holding only '#'" \
    "batch: missing #" $ANISO generate -s "$(batch '0.1 0.2\n0.3 0.4\n')" -n 2 -o -
expect_msg 3 "realisation 0, line 3: more than 2 points" \
    "batch: extra point" $ANISO generate -s "$(batch '0.1 0.2\n0.3 0.4\n0.5 0.5\n#\n')" -n 2 -o -
expect_msg 3 "realisation 0, line 2: '#' after 1 points, expected 2" \
    "batch: short set" $ANISO generate -s "$(batch '0.1 0.2\n#\n')" -n 2 -o -
expect_msg 3 "line 4: more than the 1 sets asked for" \
    "batch: extra set" $ANISO generate -s "$(batch '0.1 0.2\n0.3 0.4\n#\n0.1 0.1\n')" -n 2 -o -
expect_msg 3 "realisation 0, line 1: field 2 is NaN" \
    "batch: NaN" $ANISO generate -s "$(batch '0.1 nan\n0.3 0.4\n#\n')" -n 2 -o -
expect_msg 3 "realisation 0, line 2: coordinate 1 is outside \[0,1)" \
    "batch: 1.0" $ANISO generate -s "$(batch '0.1 0.2\n1 0.4\n#\n')" -n 2 -o -
expect_msg 3 "realisation 0, line 1: 1 coordinates, expected 2" \
    "batch: wrong dimension" $ANISO generate -s "$(batch '0.1\n0.3 0.4\n#\n')" -n 2 -o -
expect_msg 3 "realisation 0, line 1: field 1 'x' is not a number" \
    "batch: not a number" $ANISO generate -s "$(batch 'x 0.1\n0.3 0.4\n#\n')" -n 2 -o -
# one set for every request: -r 8 makes batches of four (a half), so
# realisation 1 of the first is missing
expect_msg 3 "batch of realisations 0-3: realisation 1, line 3: the output ended after 1 of 4 sets" \
    "batch: too few sets" $ANISO generate -s "$(batch '0.1 0.2\n0.3 0.4\n#\n')" -n 2 -r 8 --jobs 1 -o -
expect_msg 4 "exited with status 5 (batch of realisations 0-0)" \
    "batch: exit status" $ANISO generate -s "exec:sh -c 'exit 5' {count}" -n 2 -o -
# one set, then silence: the limit is per set (1 s here, the program
# sleeps 600 s: machine speed cannot matter)
expect_msg 4 "timed out: no complete set within 1 s (batch of realisations 0-3, realisation 1)" \
    "batch: timeout per set" $ANISO generate -s "exec:sh -c 'printf \"0.1 0.2\\\\n#\\\\n\"; exec sleep 600' {count}" -n 1 -r 8 --jobs 1 --timeout 1 -o -

## X3 verify through {count}: a few runs per N, the same verdicts for any
## --jobs (the JSON without its times), and the same as one run per set
v="verify --sizes quick -r 16 --json -q"
expect 0 "verify --jobs 1" $ANISO $v --jobs 1 -s "exec:$count {n} {seed} {realization} $tmp/v1 {count}"
grep -v '"seconds"\|"sampler"\|"command"' "$tmp/out" >"$tmp/v1.json"
expect 0 "verify --jobs 2" $ANISO $v --jobs 2 -s "exec:$count {n} {seed} {realization} $tmp/v2 {count}"
grep -v '"seconds"\|"sampler"\|"command"' "$tmp/out" >"$tmp/v2.json"
cmp -s "$tmp/v1.json" "$tmp/v2.json" && ok || bad "verify: --jobs 1 and 2 differ"
grep -q '"verdict"' "$tmp/v1.json" && ok || bad "verify: no verdicts in the JSON"
# The plan (aniso_sampler_plan, before the sweeps) gives every request at
# an N one run for what the requests before it there did not cover.  At
# quick sizes the profile sweep asks for 8 sets at 4096, 1024 and 256
# (256 x 4^k up to 4096), then the variance sweep for 16 (-r) at each of
# 16 x 2^k up to 1024: 10 runs, [8,16) at the two N both sweeps visit, and
# not one more for --jobs 2 (the runs' order may differ, so sorted)
plan='1024 0 8;1024 8 8;128 0 16;16 0 16;256 0 8;256 8 8;32 0 16;4096 0 8;512 0 16;64 0 16;'
for j in 1 2; do
    got=$(LC_ALL=C sort "$tmp/v$j" | tr '\n' ';')
    [ "$got" = "$plan" ] && ok || bad "verify --jobs $j: the runs are not the plan's: $got"
done

## X4 no sampler outlives aniso, whatever signal kills it (the watcher's
## pipe; poll up to 30 s, pass as soon as both processes are gone).  A
## background job of sh ignores SIGINT and SIGQUIT: env gives them back
## their default where it can (coreutils >= 8.31), else QUIT is skipped.
sigs="KILL HUP TERM"
dflt=
if env --default-signal=QUIT true 2>/dev/null; then sigs="$sigs QUIT INT"; dflt="env --default-signal=INT,QUIT"; fi
# gone PID...: 0 once none of them runs, polling up to 30 s
gone() {
    i=0
    while [ $i -lt 300 ]; do
        alive=0
        for p in "$@"; do kill -0 "$p" 2>/dev/null && alive=1; done
        [ $alive -eq 0 ] && return 0
        sleep 0.1; i=$((i + 1))
    done
    return 1
}
for sig in $sigs; do
    rm -f "$tmp/pids"
    $dflt $ANISO generate -s "exec:$src/sleeping-sampler.sh $tmp/pids" -n 4 --timeout 600 -o - >/dev/null 2>&1 &
    ap=$!
    i=0
    while [ ! -s "$tmp/pids" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done
    if [ ! -s "$tmp/pids" ]; then bad "orphans: the sampler did not start"; kill -KILL $ap; continue; fi
    kill -$sig $ap
    if ! gone $ap; then bad "orphans: SIG$sig did not end aniso"; kill -KILL $ap; fi
    wait $ap 2>/dev/null
    if gone $(cat "$tmp/pids"); then ok; else
        bad "orphans: SIG$sig of aniso left the sampler ($(cat "$tmp/pids")) running after 30 s"
        kill -KILL $(cat "$tmp/pids") 2>/dev/null
    fi
done

## X5 --input FOLDER and a quoted glob; realisations in natural name order
mkdir "$tmp/sets" "$tmp/sets16"
for n in 16 64; do
    for r in 1 2 10; do
        $ANISO generate -s jitter -n $n --seed $r -o "$tmp/sets/j$n-r$r.txt" || bad "generate sets"
    done
done
cp "$tmp/sets"/j16-* "$tmp/sets16/"
expect 0 "--input folder" $ANISO generate -i "$tmp/sets16" -o "$tmp/folder.txt"
cat "$tmp/sets/j16-r1.txt" "$tmp/sets/j16-r2.txt" "$tmp/sets/j16-r10.txt" | grep -v '^#' >"$tmp/want.pts"
grep -v '^#' "$tmp/folder.txt" >"$tmp/folder.pts"
cmp -s "$tmp/want.pts" "$tmp/folder.pts" && ok || bad "--input folder: realisations not in name order (r2 before r10)"
expect 0 "--input glob" $ANISO generate -i "$tmp/sets/j16-*.txt" -o "$tmp/glob.txt"
pts "$tmp/glob.txt" | cmp -s - "$tmp/folder.pts" && ok || bad "--input glob differs from the folder"
expect_msg 3 "no file matches" "--input glob without a match" $ANISO generate -i "$tmp/sets/*.none" -o -
mkdir "$tmp/empty"
expect_msg 3 "holds no files" "--input empty folder" $ANISO generate -i "$tmp/empty" -o -

## X6 files with fewer realisations than -r: an error with the count
expect_msg 2 "hold only 3 realisations at some N: give -r 3 or fewer" \
    "verify: -r above the files" $ANISO verify -i "$tmp/sets" -r 8 -q
expect_msg 3 "only 3 realisations at some N; verify needs at least 8" \
    "verify: files below 8 realisations" $ANISO verify -i "$tmp/sets" -q

## X7 a newline in a user's string is escaped in every header written
nl='
'
name="x${nl}0.1 0.1"
expect 0 "escape: make the file" $ANISO generate -s jitter -n 16 -o "$tmp/$name"
expect 0 "escape: generate" $ANISO generate -i "$tmp/$name" -o "$tmp/g.txt"
expect 0 "escape: read back" $ANISO generate -i "$tmp/g.txt" -o "$tmp/g2.txt"
[ "$(grep -c -v '^#' "$tmp/g2.txt")" -eq 16 ] && ok || bad "escape: point file gained points"
grep -q '^# sampler .*x\\n0.1 0.1$' "$tmp/g.txt" && ok || bad "escape: # sampler not escaped"
expect 0 "escape: spectrum" $ANISO spectrum -i "$tmp/$name" -o "$tmp/sp"
grep -q '^# input: .*x\\n0.1 0.1$' "$tmp/sp.csv" && ok || bad "escape: spectrum # input not escaped"
grep -q '^0.1 0.1' "$tmp/sp.csv" && bad "escape: spectrum CSV has the name as a row" || ok
expect 0 "escape: variance" $ANISO variance -i "$tmp/$name" --integrand disk -o "$tmp/va"
grep -q '^# input: .*x\\n0.1 0.1$' "$tmp/va.csv" && ok || bad "escape: variance # input not escaped"
grep -q '^0.1 0.1' "$tmp/va.csv" && bad "escape: variance CSV has the name as a row" || ok
# profile, pcf and discrepancy write the name into their headers too; a
# data row of theirs never starts with "0.1 0.1" (profile's rows start with
# N, pcf's with r < 0.5, discrepancy's with a right-aligned N)
expect 0 "escape: profile" $ANISO profile -i "$tmp/$name" -o "$tmp/pr"
for f in "$tmp/pr-profiles.csv" "$tmp/pr-fits.txt"; do
    grep -q '^# input: .*x\\n0.1 0.1$' "$f" && ok || bad "escape: profile $f # input not escaped"
    grep -q '^0.1 0.1' "$f" && bad "escape: profile $f has the name as a row" || ok
done
expect 0 "escape: pcf" $ANISO pcf -i "$tmp/$name" -o "$tmp/pcf.txt"
grep -q '^# aniso pcf: .*x\\n0.1 0.1, N = 16' "$tmp/pcf.txt" && ok || bad "escape: pcf header not escaped"
grep -q '^0.1 0.1' "$tmp/pcf.txt" && bad "escape: pcf has the name as a row" || ok
expect 0 "escape: discrepancy" $ANISO discrepancy -i "$tmp/$name" -o "$tmp/disc.txt"
grep -q '^# aniso discrepancy: .*x\\n0.1 0.1, d = 2' "$tmp/disc.txt" && ok || bad "escape: discrepancy header not escaped"
grep -q '^0.1 0.1' "$tmp/disc.txt" && bad "escape: discrepancy has the name as a row" || ok
# the command line is recorded shell-quoted with the same escapes, once
# (no doubled backslash), so it stays one line and can be pasted back
grep -q "^# command: .* -i \$'$tmp/x\\\\n0.1 0.1' " "$tmp/sp.csv" && ok \
    || { bad "escape: # command: not the \$'...' form"; grep '^# command' "$tmp/sp.csv"; }
s2="exec:$src/square-sampler.sh {n} {seed} {realization} '#${nl}0.2 0.2'"
expect 0 "escape: exec sampler name" $ANISO generate -s "$s2" -n 16 -o "$tmp/e.txt"
[ "$(grep -c -v '^#' "$tmp/e.txt")" -eq 16 ] && ok || bad "escape: exec: name added a row"
expect 0 "escape: exec variance" $ANISO variance -s "$s2" -n 16,64 --integrand disk -r 8 -o "$tmp/ve"
grep -q '^# sampler: exec:.*#\\n0.2 0.2' "$tmp/ve.csv" && ok || bad "escape: variance # sampler not escaped"
grep -q '^0.2 0.2' "$tmp/ve.csv" && bad "escape: variance # sampler added a row" || ok
expect 0 "escape: exec spectrum" $ANISO spectrum -s "$s2" -n 16 -o "$tmp/se"
grep -q '^0.2 0.2' "$tmp/se.csv" && bad "escape: spectrum # sampler added a row" || ok
grep -q '^# sampler: exec:.*#\\n0.2 0.2' "$tmp/se.csv" && ok || bad "escape: spectrum # sampler not escaped"
expect 4 "escape: exec error" $ANISO generate -s "$s2" -n 15 -o -
[ "$(grep -c '^aniso generate:.*#\\n0.2 0.2.*exited with status 3' "$tmp/err")" -eq 1 ] \
    && [ "$(grep -c -v '^square-sampler:' "$tmp/err")" -eq 1 ] && ok \
    || { bad "escape: the exec: error is not one escaped line"; cat "$tmp/err"; }

## X8 the guide's standard-library Python example speaks the protocol
## (skipped without python3)
guide="$src/../doc/guide.md"
if command -v python3 >/dev/null && [ -f "$guide" ]; then
    awk '/^```python$/ { k++; on = (k == 2); next } /^```$/ { on = 0 } on' "$guide" >"$tmp/mine.py"
    expect 0 "guide's Python example" $ANISO generate -s "exec:python3 $tmp/mine.py {n} {seed} {realization} {count}" -n 16 -r 8 -o "$tmp/py.txt"
    grep -q '^# realizations 8$' "$tmp/py.txt" && ok || bad "guide's Python example: not 8 sets"
    expect 0 "guide's Python example, --jobs 1" $ANISO generate -s "exec:python3 $tmp/mine.py {n} {seed} {realization} {count}" -n 16 -r 8 --jobs 1 -o "$tmp/py1.txt"
    cmp -s "$tmp/py.txt" "$tmp/py1.txt" && ok || bad "guide's Python example: --jobs changes the points"
else
    echo "note: python3 or doc/guide.md missing: the guide's example is not run"
fi

echo "test_exec_batch.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
