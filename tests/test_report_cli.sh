#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_report_cli.sh: `aniso report` as a user runs it (tiny sizes so that it
# takes seconds): the folder and its files, the message saying where the page
# is, no progress bar when standard error is not a terminal, a user's point
# files (with the same verdicts as `aniso verify --input`), several samplers with their comparison page, usage errors; then the
# page rendered in headless Chromium: a screenshot that is not blank, and
# every image loaded.  The Chromium part is skipped (exit 77) when Chromium
# is not installed.
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"
PNG_COLOURS=${PNG_COLOURS:-./png_colours}

# usage
check "--help" "$ANISO" report --help
"$ANISO" report >/dev/null 2>&1
check "no source: exit 2" test $? -eq 2
"$ANISO" report --sampler jitter --all >/dev/null 2>&1
check "two sources: exit 2" test $? -eq 2
"$ANISO" report --sampler no-such-sampler --tiny -o "$tmp/x" >/dev/null 2>"$tmp/err"
check "unknown sampler: exit 2 (a usage error, as in every command)" test $? -eq 2
check "unknown sampler: message" grep -q "no-such-sampler" "$tmp/err"
check "unknown sampler: no folder" test ! -e "$tmp/x/no-such-sampler"

# one sampler; an interrupted earlier run left its temporary folder, which
# this run removes (nobody holds its lock), while a live run's is kept
mkdir -p "$tmp/r/.jitter.tmp-AbC123" "$tmp/r/.jitter.tmp-LiVe00"
echo stale >"$tmp/r/.jitter.tmp-AbC123/report.json"
holder=""
if command -v flock >/dev/null 2>&1; then
    flock -x "$tmp/r/.jitter.tmp-LiVe00" sh -c 'echo $$ >"$0"; exec sleep 600' "$tmp/holder.pid" &
    holder=$!
    i=0; while [ ! -s "$tmp/holder.pid" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
fi
"$ANISO" report --sampler jitter --tiny --no-prove -o "$tmp/r" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "stale temporary folder removed" test ! -e "$tmp/r/.jitter.tmp-AbC123"
if [ -n "$holder" ]; then
    check "live temporary folder kept" test -d "$tmp/r/.jitter.tmp-LiVe00"
    kill "$(cat "$tmp/holder.pid")" 2>/dev/null
    wait "$holder" 2>/dev/null
fi
rm -rf "$tmp/r/.jitter.tmp-LiVe00"
if [ $rc -eq 0 ]; then ok; else bad "report jitter: exit $rc: $(cat "$tmp/err")"; fi
check "says where the page is" grep -q "open $tmp/r/jitter/index.html" "$tmp/out"
check "index.html" test -s "$tmp/r/jitter/index.html"
check "report.json" test -s "$tmp/r/jitter/report.json"
check "figure png" test -s "$tmp/r/jitter/spectrum-XY.png"
check "figure svg" test -s "$tmp/r/jitter/spectrum-XY.svg"
check "figure csv" test -s "$tmp/r/jitter/spectrum-XY.csv"
check "figure script" test -s "$tmp/r/jitter/spectrum-XY.gp"
check "no progress bar off a terminal" sh -c "! grep -q '\[####' '$tmp/err'"
check "no temporary folder left" sh -c "! ls -a '$tmp/r' | grep -q tmp-"
check "provenance" grep -q '"blas"' "$tmp/r/jitter/report.json"
check "reproduce command" grep -q 'aniso report --sampler jitter --seed 1 --tiny' "$tmp/r/jitter/report.json"
check "no network" sh -c "! grep -Eq '(src|href)=\"(https?:)?//' '$tmp/r/jitter/index.html'"
# every figure script redraws its figure in the folder
if command -v gnuplot >/dev/null 2>&1; then
    check "script redraws" sh -c "cd '$tmp/r/jitter' && rm -f radial-XY.png && gnuplot radial-XY.gp && test -s radial-XY.png"
fi

# a user's point files, one per N: judged by verify, the one verdict engine,
# so `report --input` and `verify --input` at the same sizes and seed give
# the same verdicts with the same reasons, claim by claim.
for n in 16 64 256 1024; do
    "$ANISO" generate --sampler jitter -n $n -r 16 --seed 3 -o "$tmp/mine-$n.txt" >/dev/null 2>&1
done
set -- --input "$tmp/mine-16.txt" --input "$tmp/mine-64.txt" --input "$tmp/mine-256.txt" \
    --input "$tmp/mine-1024.txt" --n-range 16:1024 --profile-range 16:1024 -r 16 --seed 5
"$ANISO" report "$@" --tiny --no-prove -o "$tmp/r" >"$tmp/out2" 2>"$tmp/err2"
rc=$?
if [ $rc -eq 0 ]; then ok; else bad "report --input: exit $rc: $(cat "$tmp/err2")"; fi
# named by the files' common stem ("mine-16.txt", "mine-64.txt", ... -> "mine")
check "input folder" test -s "$tmp/r/mine/index.html"
check "input kind" grep -q '"kind": "input"' "$tmp/r/mine/report.json"
check "input reproduce has the sizes" grep -q -- '--n-range 16:1024 -r 16 --profile-range 16:1024' "$tmp/r/mine/report.json"
# -r asking for more realisations than the files hold: refused with the count, as verify does
"$ANISO" report --input "$tmp/mine-16.txt" --input "$tmp/mine-64.txt" -r 32 --tiny --no-prove \
    -o "$tmp/r5" >/dev/null 2>"$tmp/err5b"
check "input -r too large: exit 3" test $? -eq 3
check "input -r too large: the count" grep -q "hold only 16 realisations" "$tmp/err5b"
"$ANISO" verify "$@" --json >"$tmp/verify.json" 2>"$tmp/err5"
check "verify --input: exit 0 or 1" test $? -le 1
if command -v jq >/dev/null 2>&1; then
    jq -r '.verdicts[] | "\(.verdict) \(.reason)"' "$tmp/r/mine/report.json" >"$tmp/v-report"
    jq -r '.results[].claims[] | "\(.verdict) \(.reason)"' "$tmp/verify.json" >"$tmp/v-verify"
    check "input: some verdicts" test -s "$tmp/v-verify"
    if cmp -s "$tmp/v-report" "$tmp/v-verify"; then ok; else
        bad "report --input and verify --input disagree: $(diff "$tmp/v-report" "$tmp/v-verify")"
    fi
else
    echo "test_report_cli: jq is not installed: the verdict comparison is skipped"
fi
# a folder and a quoted glob are expanded as verify expands them (the same
# files, so the same verdicts and reasons as the files named one by one;
# the run is deterministic for a seed, so equality is exact)
mkdir "$tmp/sets"
cp "$tmp"/mine-*.txt "$tmp/sets/"
shift 8   # keep --n-range ... --seed 5, drop the four --input FILE pairs
"$ANISO" report --input "$tmp/sets" "$@" --tiny --no-prove -o "$tmp/rf" >/dev/null 2>"$tmp/errf"
check "input folder: exit 0" test $? -eq 0
check "input folder: named by the files' stem" test -s "$tmp/rf/mine/report.json"
"$ANISO" report --input "$tmp/sets/mine-*.txt" "$@" --tiny --no-prove -o "$tmp/rg" >/dev/null 2>"$tmp/errg"
check "input glob: exit 0" test $? -eq 0
if command -v jq >/dev/null 2>&1; then
    for f in rf rg; do
        jq -r '.verdicts[] | "\(.verdict) \(.reason)"' "$tmp/$f/mine/report.json" >"$tmp/v-$f"
        check "input $f: the same verdicts as the files one by one" cmp -s "$tmp/v-$f" "$tmp/v-report"
    done
fi
"$ANISO" report --input "$tmp/sets/*.none" --tiny --no-prove -o "$tmp/rn" >/dev/null 2>"$tmp/errn"
check "input glob without a match: exit 3" test $? -eq 3
check "input glob without a match: said" grep -q "no file matches" "$tmp/errn"
check "input glob without a match: nothing written" test ! -e "$tmp/rn"
# one file is one N: verify cannot fit a rate, and the report says so
"$ANISO" report --input "$tmp/mine-64.txt" --tiny --no-prove -o "$tmp/r1" >"$tmp/out6" 2>"$tmp/err6"
check "one input file: exit 4" test $? -eq 4
check "one input file: reason" grep -q "fewer than 2 valid N" "$tmp/err6"

# an exec: sampler is judged by verify too: its report has verdicts
"$ANISO" report --sampler "exec:$ANISO generate --sampler random -n {n} --seed {seed}" --tiny \
    --no-prove -o "$tmp/e" >"$tmp/out7" 2>"$tmp/err7"
rc=$?
if [ $rc -eq 0 ]; then ok; else bad "report exec: exit $rc: $(cat "$tmp/err7")"; fi
check "exec: verdicts" sh -c "! grep -q ': 0 PASS, 0 FAIL, 0 INCONCLUSIVE' '$tmp/out7'"
check "exec: verify decided" grep -q '"source": "verify: ' "$tmp"/e/*/report.json

# the user's claims and name (issue 22): out/mine/ with the claim first,
# its verdict in report.json and on the page; the summary line is the run
# record's, as the page header's counts are
ex="exec:sh $TEST_SRCDIR/square-sampler.sh {n} {seed} {realization}"
"$ANISO" report --sampler "$ex" --n-rule square --name mine --claim 'disk: N^-1.5' --tiny \
    --no-prove -o "$tmp/u" >"$tmp/out8" 2>"$tmp/err8"
rc=$?
if [ $rc -eq 0 ]; then ok; else bad "report --name --claim: exit $rc: $(cat "$tmp/err8")"; fi
check "--name: folder" test -s "$tmp/u/mine/report.json"
check "--name: title" grep -q '"name": "mine"' "$tmp/u/mine/report.json"
check "--claim: on the page" grep -q 'your claim' "$tmp/u/mine/index.html"
check "--claim: reproduce" grep -q -- "--n-rule square --claim 'disk: N^-1.5'" "$tmp/u/mine/report.json"
if command -v jq >/dev/null 2>&1; then
    check "--claim: first, with a verdict" test "$(jq -r '.verdicts[0].source' "$tmp/u/mine/report.json")" = "verify: user"
    check "--claim: verdict named" sh -c "jq -r '.verdicts[0].verdict' '$tmp/u/mine/report.json' | grep -Eq '^(PASS|FAIL|INCONCLUSIVE|THEORY|NOMODEL|PREASYMPTOTIC)$'"
    check "--claim: counted" test "$(jq -r '.run.user_claims' "$tmp/u/mine/report.json")" = 1
    summary=$(jq -r '.run.summary' "$tmp/u/mine/report.json")
    check "summary line = run record" grep -q "aniso report: mine: $summary" "$tmp/out8"
fi
# the same name for another command: refused, exit 2, naming both, nothing overwritten
cp "$tmp/u/mine/report.json" "$tmp/mine-before.json"
"$ANISO" report --sampler "exec:sh $TEST_SRCDIR/counting-sampler.sh {n}" --name mine --tiny \
    --no-prove -o "$tmp/u" >/dev/null 2>"$tmp/err9"
check "name taken: exit 2" test $? -eq 2
check "name taken: names both" sh -c "grep -q 'square-sampler.sh' '$tmp/err9' && grep -q 'counting-sampler.sh' '$tmp/err9'"
check "name taken: nothing overwritten" cmp -s "$tmp/u/mine/report.json" "$tmp/mine-before.json"
# two samplers of one run whose folders would be one: refused before anything is written
mkdir -p "$tmp/other"
cp "$TEST_SRCDIR/square-sampler.sh" "$tmp/other/square-sampler.sh"
"$ANISO" report --sampler "$ex" --sampler "exec:sh $tmp/other/square-sampler.sh {n} {seed} {realization}" \
    --tiny --no-prove -o "$tmp/u2" >/dev/null 2>"$tmp/err10"
check "folder collision: exit 2" test $? -eq 2
check "folder collision: names both" sh -c "grep -q '$TEST_SRCDIR/square-sampler.sh' '$tmp/err10' && grep -q '$tmp/other/square-sampler.sh' '$tmp/err10'"
check "folder collision: nothing written" test ! -e "$tmp/u2/square-sampler"
"$ANISO" report --sampler jitter --name a --name b --tiny -o "$tmp/u3" >/dev/null 2>&1
check "one --name per --sampler: exit 2" test $? -eq 2

# sizes told right (issue 22): a default-size report says "default sizes"
# everywhere, a --sizes quick one says quick and its reproduce command has it
"$ANISO" report --sampler jitter --n-range 16:256 -r 8 --profile-range 64:256 --no-prove \
    -o "$tmp/s" >"$tmp/out11" 2>"$tmp/err11"
check "default sizes: exit 0" test $? -eq 0
check "default sizes: report.json" grep -q '"mode": "default"' "$tmp/s/jitter/report.json"
check "default sizes: page" grep -q 'default sizes' "$tmp/s/jitter/index.html"
check "default sizes: never quick" sh -c "! grep -q 'quick' '$tmp/s/jitter/index.html'"
"$ANISO" report --sampler jitter --sizes quick --n-range 16:256 -r 8 --profile-range 64:256 \
    --no-prove -o "$tmp/s2" >"$tmp/out12" 2>"$tmp/err12"
check "quick sizes: exit 0" test $? -eq 0
check "quick sizes: page" grep -q 'quick sizes' "$tmp/s2/jitter/index.html"
check "quick sizes: reproduce" grep -q -- '--sizes quick' "$tmp/s2/jitter/report.json"

# a blue-noise sampler (tests/poisson_disk: dart throwing at 0.65 of the
# densest packing's radius): its page names the floor and predicts N^-1;
# jitter's has no floor
"$ANISO" report --sampler "exec:./poisson_disk {n} {seed} {realization}" --tiny --no-prove \
    -o "$tmp/pd" >"$tmp/out13" 2>"$tmp/err13"
check "poisson disk: exit 0" test $? -eq 0
check "poisson disk: floor on the page" grep -q 'low-frequency floor at level' "$tmp/pd/poisson_disk/index.html"
check "poisson disk: N^-1" grep -q 'predicts N^-1 asymptotically' "$tmp/pd/poisson_disk/index.html"
check "jitter: no floor" sh -c "! grep -q 'low-frequency floor at level' '$tmp/r/jitter/index.html'"

# several samplers and their comparison page
"$ANISO" report --sampler random --sampler stratified2d \
    --sampler "exec:./poisson_disk {n} {seed} {realization}" --tiny --no-prove -o "$tmp/m" \
    >"$tmp/out3" 2>"$tmp/err3"
rc=$?
if [ $rc -eq 0 ]; then ok; else bad "report three samplers: exit $rc: $(cat "$tmp/err3")"; fi
check "comparison page" test -s "$tmp/m/index.html"
check "comparison links" grep -q 'href="stratified2d/index.html"' "$tmp/m/index.html"
check "comparison message" grep -q "open $tmp/m/index.html" "$tmp/out3"
# one comparison figure per integrand and one of the radial spectra, with
# their data and scripts; the user's exec: sampler is in them beside the
# built-ins (its columns are the third sampler's)
check "comparison: variance figure" grep -q 'compare-variance-0' "$tmp/m/index.html"
check "comparison: radial figure" grep -q 'compare-radial' "$tmp/m/index.html"
check "comparison: data and script" test -s "$tmp/m/compare-variance-0.csv" -a -s "$tmp/m/compare-variance-0.gp" -a -s "$tmp/m/compare-radial.csv"
check "comparison: the exec: sampler's columns" sh -c "head -1 '$tmp/m/compare-variance-0.csv' | grep -q variance_2 && head -1 '$tmp/m/compare-radial.csv' | grep -q mean_2"
check "comparison: the exec: sampler named" grep -q 'poisson' "$tmp/m/compare-variance-0.gp"

# Without gnuplot: said on the page and on standard error, the rest written.
ANISO_GNUPLOT=/nonexistent/gnuplot "$ANISO" report --sampler random --tiny --no-prove \
    -o "$tmp/g" >"$tmp/out4" 2>"$tmp/err4"
check "no gnuplot: exit 4" test $? -eq 4
check "no gnuplot: stderr" grep -q "gnuplot" "$tmp/err4"
check "no gnuplot: page" grep -q "Figure not drawn" "$tmp/g/random/index.html"
check "no gnuplot: data kept" test -s "$tmp/g/random/spectrum-XY.csv"

echo "test_report_cli: $pass passed, $fail failed (before the browser)"
[ "$fail" -eq 0 ] || exit 1

# --budget: the verdicts come from verify's looks, which the page, report.json
# and the reproduce line carry.  How many looks fit depends on the machine, so
# only their presence is checked: at least the first look, whose sweep is the
# tiny one (N 16..256, R 16).
"$ANISO" report --sampler jitter --tiny --no-prove --budget 5 --claim 'disk: N^-1.5' \
    -o "$tmp/bud" >/dev/null 2>"$tmp/err"
check "--budget: exit 0 (a PASS or INCONCLUSIVE, no FAIL)" test $? -eq 0
check "--budget: report.json has the looks" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
lk = d["verify_looks"]
assert lk["budget_seconds"] == 5 and 1 <= len(lk["looks"]) <= 4
assert lk["looks"][0]["n_range"] == [16, 256] and lk["looks"][0]["realizations"] == 16
assert "--budget 5" in d["provenance"]["reproduce"]
' "$tmp/bud/jitter/report.json"
check "--budget: the page says how many looks" grep -q -- "--budget 5 s: [1-4] look" "$tmp/bud/jitter/index.html"
"$ANISO" report --sampler jitter --tiny --budget -1 -o "$tmp/bud2" >/dev/null 2>&1
check "--budget -1: usage error" test $? -eq 2

# ---- the page in headless Chromium ----
browser=""
for b in chromium chromium-browser google-chrome; do
    if command -v "$b" >/dev/null 2>&1; then browser=$b; break; fi
done
if [ -z "$browser" ]; then
    echo "test_report_cli: SKIP the browser test: Chromium is not installed (Debian package chromium)"
    exit 77
fi
run_browser() {
    prof=$(mktemp -d "$tmp/profile.XXXXXX")
    timeout 120 "$browser" --headless --no-sandbox --disable-gpu --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$prof" "$@" 2>/dev/null
}
for page in "$tmp/r/jitter/index.html" "$tmp/m/stratified2d/index.html" "$tmp/m/index.html"; do
    dir=$(dirname "$page")
    name=$(basename "$(dirname "$page")")
    shot="$tmp/shot-$name.png"
    run_browser --hide-scrollbars --window-size=1280,2000 --screenshot="$shot" "file://$page" >/dev/null
    if [ -s "$shot" ]; then ok; else bad "$name: no screenshot"; continue; fi
    set -- $("$PNG_COLOURS" "$shot")
    if [ "${3:-0}" -gt 200 ]; then ok; else bad "$name: screenshot looks blank (${3:-0} colours)"; fi
    # The same page with a script that lists images that failed to load.
    sed 's|</body>|<script>window.addEventListener("load",function(){var m=document.images,b=[],i;for(i=0;i<m.length;i++)if(!m[i].complete\|\|m[i].naturalWidth===0)b.push(m[i].getAttribute("src"));var p=document.createElement("pre");p.textContent="ANISO-IMAGES "+m.length+" BROKEN "+b.length+" "+b.join(" ");document.body.appendChild(p);});</script></body>|' \
        "$page" >"$dir/check-images.html"
    run_browser --virtual-time-budget=20000 --run-all-compositor-stages-before-draw \
        --dump-dom "file://$dir/check-images.html" >"$tmp/dom-$name.html"
    line=$(grep -o 'ANISO-IMAGES [0-9]* BROKEN [0-9]*[^<]*' "$tmp/dom-$name.html" | head -1)
    case "$line" in
        "ANISO-IMAGES 0 "*) bad "$name: the page shows no image" ;;
        "ANISO-IMAGES "*" BROKEN 0"*) ok ;;
        "") bad "$name: the image check did not run" ;;
        *) bad "$name: images failed to load: $line" ;;
    esac
    rm -f "$dir/check-images.html"
done
echo "test_report_cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
