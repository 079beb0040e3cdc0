#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# bench_exec.sh: a user's Python sampler (bench/jitter_sampler.py: pure
# Python jitter with a 0.3 s start-up standing in for importing scipy)
# verified at default sizes through exec: with {count}, against the same
# point sets given as files and against the built-in jitter (issue 22).
# Prints a Markdown section for doc/benchmarks.md (run by `make bench`).
# Times are wall-clock (what a user waits), with the CPU time of aniso and
# its samplers beside them.  Checks, printed under the table:
#   exec with --jobs 1 and --jobs 2 give the same JSON (times removed);
#   the files give the same verdicts as exec;
#   exec (--jobs default) <= 2 x files, and <= built-in jitter + 20 s.
#   ANISO        the program (default: ../src/aniso)
#   BENCH_EXEC   "quick" runs at --sizes quick (for trying the script)
#   BENCH_EXEC_REPEAT  runs of exec (--jobs default) and of the files,
#                taken in turn, the fastest wall time of each kept
#                (default 3: on a shared machine one run's wall time says
#                more about the other jobs than about aniso)
#   BENCH_EXEC_BASE  another aniso (e.g. the build before a change): its
#                exec route is run in the same turns, and its runs counted
#   ANISO_BENCH_STARTUP=cpu  the sampler's 0.3 s start-up is CPU time (as
#                a real import is) instead of a sleep
set -u
ANISO=${ANISO:-../src/aniso}
# the source folder (the copy `make bench` runs has it filled in)
srcdir_default=
py="${srcdir_default:-$(cd "$(dirname "$0")" && pwd)}/jitter_sampler.py"
[ -f "$py" ] || { echo "bench_exec: $py is missing" >&2; exit 1; }
command -v python3 >/dev/null || { echo "python3 is missing: bench_exec skipped" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sizes=""
[ "${BENCH_EXEC:-}" = quick ] && sizes="--sizes quick"
cmd="exec:python3 $py {n} {seed} {realization} {count}"

# run LABEL OUT CMD...: wall and CPU seconds of CMD into $tmp/LABEL.t
run() {
    label=$1; out=$2; shift 2
    t0=$(date +%s.%N)
    /usr/bin/env time -f "%U %S" -o "$tmp/$label.cpu" "$@" >"$out" 2>"$tmp/$label.err"
    st=$?
    t1=$(date +%s.%N)
    if [ "$st" -gt 1 ]; then echo "$label failed (exit $st):" >&2; cat "$tmp/$label.err" >&2; exit 1; fi
    awk -v a="$t0" -v b="$t1" '{ printf "%.1f %.1f\n", b - a, $1 + $2 }' "$tmp/$label.cpu" >"$tmp/$label.t"
}
# verdicts FILE: claim and verdict per line, from verify --json
verdicts() { grep '"verdict"\|"claim"' "$1"; }
strip() { grep -v '"seconds"\|"sampler"\|"command"' "$1"; }

# keep_min LABEL: LABEL.t becomes the faster of LABEL.t and LABEL.t2
keep_min() {
    if [ -f "$tmp/$1.t2" ]; then
        cat "$tmp/$1.t" "$tmp/$1.t2" | sort -n | head -n 1 >"$tmp/$1.t3"
        mv "$tmp/$1.t3" "$tmp/$1.t"
    fi
}
reps=${BENCH_EXEC_REPEAT:-3}
base=${BENCH_EXEC_BASE:-}
load0=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || uptime)
v="verify $sizes --n-rule square --json -q"
run builtin "$tmp/builtin.json" $ANISO verify $sizes --json -q -s jitter
ANISO_BENCH_LOG="$tmp/log" run exec "$tmp/exec.json" $ANISO $v -s "$cmd"
run exec1 "$tmp/exec1.json" $ANISO $v --jobs 1 -s "$cmd"
run exec2 "$tmp/exec2.json" $ANISO $v --jobs 2 -s "$cmd"
# The same point sets as files (not timed): every N the run asked for,
# each with as many realisations as the run's largest request anywhere.
# verify --input takes its R from the file that holds fewest, so a file
# of the profile sweep's few sets (N = 16384 only has 32) would make the
# files' verify a smaller experiment (R = 32 instead of 256: it did, when
# the profile sweep still made half-used batches of 64).  The price: the
# files route reads 224 sets at its largest N that it does not use
# (doc/benchmarks.md says how much that costs).
mkdir "$tmp/sets"
awk '{ e = $2 + $3; if (e > top[$1]) top[$1] = e; if (e > all) all = e }
     END { for (n in top) print n, all }' "$tmp/log" |
while read -r n r; do
    $ANISO generate -s "exec:python3 $py {n} {seed} {realization} {count}" -n "$n" -r "$r" \
        -o "$tmp/sets/n$n.txt" || exit 1
done
run files "$tmp/files.json" $ANISO verify $sizes --json -q -i "$tmp/sets"
[ -n "$base" ] && ANISO_BENCH_LOG="$tmp/blog" run base "$tmp/base.json" $base $v -s "$cmd"
i=1
while [ "$i" -lt "$reps" ]; do
    if [ -n "$base" ]; then
        cp "$tmp/base.t" "$tmp/base.t2"
        run base "$tmp/base.json" $base $v -s "$cmd"
        keep_min base
    fi
    cp "$tmp/exec.t" "$tmp/exec.t2"
    run exec "$tmp/exec.json" $ANISO $v -s "$cmd"
    keep_min exec
    cp "$tmp/files.t" "$tmp/files.t2"
    run files "$tmp/files.json" $ANISO verify $sizes --json -q -i "$tmp/sets"
    keep_min files
    i=$((i + 1))
done

runs=$(wc -l <"$tmp/log")
nn=$(awk '{ print $1 }' "$tmp/log" | sort -u | wc -l)
read -r wb cb <"$tmp/builtin.t"; read -r we ce <"$tmp/exec.t"; read -r w1 c1 <"$tmp/exec1.t"
read -r w2 c2 <"$tmp/exec2.t"; read -r wf cf <"$tmp/files.t"
echo "### A Python sampler through exec: batches (bench_exec.sh)"
echo
load1=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || uptime)
echo "\`aniso verify ${sizes:+$sizes }--n-rule square --sampler 'exec:python3 bench/jitter_sampler.py {n} {seed} {realization} {count}'\`"
echo "(pure-Python jitter, standard library only, 0.3 s start-up per run standing in for importing scipy):"
echo "$runs runs of the program for $nn values of N; exec (--jobs default) and the files the fastest of $reps runs each, in turn."
echo "Start-up: ${ANISO_BENCH_STARTUP:-sleep} 0.3 s.  Load average (1, 5, 15 min) before: $load0; after: $load1."
echo
echo "| route | wall s | CPU s (aniso + sampler) |"
echo "| --- | ---: | ---: |"
echo "| built-in \`jitter\` | $wb | $cb |"
echo "| exec: {count}, --jobs default ($(nproc) threads) | $we | $ce |"
echo "| exec: {count}, --jobs 1 | $w1 | $c1 |"
echo "| exec: {count}, --jobs 2 | $w2 | $c2 |"
echo "| the same sets as files (--input folder) | $wf | $cf |"
if [ -n "$base" ]; then
    read -r wB cB <"$tmp/base.t"
    echo "| exec: {count}, --jobs default, BENCH_EXEC_BASE ($(wc -l <"$tmp/blog") runs) | $wB | $cB |"
fi
echo
ok=1
strip "$tmp/exec2.json" >"$tmp/e2"
if strip "$tmp/exec1.json" | cmp -s - "$tmp/e2"; then
    echo "- --jobs 1 and --jobs 2: the same JSON (times and command removed)."
else echo "- **--jobs 1 and --jobs 2 differ**"; ok=0; fi
if [ "$(verdicts "$tmp/exec.json")" = "$(verdicts "$tmp/files.json")" ]; then
    echo "- files and exec: the same claims and verdicts."
else echo "- **files and exec give different verdicts**"; ok=0; fi
awk -v we="$we" -v wf="$wf" -v wb="$wb" 'BEGIN {
    printf "- exec / files: %.2f (target <= 2); exec - built-in: %+.1f s (target <= 20 s)\n",
        we / wf, we - wb
    exit !(we <= 2 * wf && we <= wb + 20) }' || ok=0
[ $ok -eq 1 ] || echo "- **a target was missed** (see above)"
exit 0
