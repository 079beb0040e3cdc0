#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# bench_mpi.sh: strong scaling over MPI ranks on this machine, as a
# Markdown section for doc/benchmarks.md (run by `make bench` in a build
# configured --with-mpi).  Wall-clock seconds of `mpirun -np 1` and
# `mpirun -np 2 --oversubscribe` of `aniso verify --all --json` and
# `aniso report --all`, one OpenMP thread per rank, whether the outputs
# are the same bytes apart from their timing fields (verify's JSON; each
# report.json without provenance and "seconds", and every CSV), and the
# machine's load average before and after (it is shared).
#   ANISO, MPIRUN          the program and the launcher (default: ../src/aniso, mpirun)
#   BENCH_MPI_RANKS        rank counts to time (default "1 2")
#   BENCH_MPI_VERIFY       verify's arguments (default "--all")
#   BENCH_MPI_REPORT       report's arguments (default "--all"; empty: no report row)
set -u
ANISO=${ANISO:-../src/aniso}
MPIRUN=${MPIRUN:-mpirun}
ranks=${BENCH_MPI_RANKS:-1 2}
vargs=${BENCH_MPI_VERIFY:---all}
rargs=${BENCH_MPI_REPORT---all}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
OMP_NUM_THREADS=1
export OMP_NUM_THREADS

now() { date +%s.%N; }
# run NP OUT CMD...: wall-clock seconds of CMD under mpirun -np NP (stdout
# to OUT); "failed (exit S)" when it fails.
run() {
    np=$1; out=$2; shift 2
    t0=$(now)
    "$MPIRUN" -np "$np" --oversubscribe --allow-run-as-root "$@" >"$out" 2>"$tmp/err"
    st=$?
    t1=$(now)
    # exit 1 is a verdict (a claim failed), not a failed run
    if [ "$st" -gt 1 ]; then echo "failed (exit $st)"; return; fi
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }'
}
strip() { grep -v '"seconds":' "$1"; }
# same_report A B: every sampler's report.json (without its provenance and
# timing) and every CSV file of report folder A equal B's.
same_report() {
    command -v jq >/dev/null 2>&1 || return 2
    for j in "$1"/*/report.json; do
        [ -f "$j" ] || return 1
        s=${j#"$1"/}
        f='del(.provenance) | walk(if type == "object" then del(.seconds) else . end)'
        jq -S "$f" "$j" >"$tmp/ra" 2>/dev/null && jq -S "$f" "$2/$s" >"$tmp/rb" 2>/dev/null \
            && cmp -s "$tmp/ra" "$tmp/rb" || return 1
    done
    for c in "$1"/*/*.csv; do
        [ -f "$c" ] || continue
        cmp -s "$c" "$2/${c#"$1"/}" || return 1
    done
    return 0
}
load() { awk '{ print $1 ", " $2 ", " $3 }' /proc/loadavg 2>/dev/null || echo unknown; }
load0=$(load)

echo "## MPI strong scaling (wall-clock, 1 OpenMP thread per rank)"
echo
echo "\`mpirun -np K --oversubscribe\` on this machine; speed-up is the 1-rank time"
echo "over the K-rank time.  Same bits: the K-rank \`verify --json\` equals the"
echo "1-rank one apart from its \"seconds\" fields; the K-rank report's"
echo "report.json files (without provenance and \"seconds\") and CSV files equal"
echo "the 1-rank ones."
echo
printf '| command |'
for k in $ranks; do printf ' %s rank(s) (s) |' "$k"; done
printf ' speed-up | same bits |\n| --- |'
for k in $ranks; do printf ' ---: |'; done
printf ' ---: | --- |\n'

row() {
    label=$1; kind=$2; shift 2
    printf '| `%s` |' "$label"
    first=""; last=""; same=yes
    for k in $ranks; do
        if [ "$kind" = report ]; then
            t=$(run "$k" "$tmp/out.$k" "$ANISO" "$@" -o "$tmp/rep.$k")
        else
            t=$(run "$k" "$tmp/out.$k" "$ANISO" "$@")
        fi
        printf ' %s |' "$t"
        [ -z "$first" ] && first=$t
        last=$t
        if [ "$kind" = verify ] && [ "$k" != "${ranks%% *}" ]; then
            strip "$tmp/out.$k" >"$tmp/a"; strip "$tmp/out.${ranks%% *}" >"$tmp/b"
            cmp -s "$tmp/a" "$tmp/b" || same=no
        fi
        if [ "$kind" = report ] && [ "$k" != "${ranks%% *}" ]; then
            same_report "$tmp/rep.${ranks%% *}" "$tmp/rep.$k"
            case $? in 0) ;; 2) same="(no jq)" ;; *) same=no ;; esac
        fi
    done
    sp=$(awk -v a="$first" -v b="$last" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.2fx", a / b; else print "-" }')
    printf ' %s | %s |\n' "$sp" "$same"
}

# shellcheck disable=SC2086
row "aniso verify $vargs --json" verify verify $vargs --json -q
# shellcheck disable=SC2086
[ -n "$rargs" ] && row "aniso report $rargs" report report $rargs -q
echo
echo "Load average (1, 5, 15 min) before: $load0; after: $(load)."
if [ -x ./bench_sched_mpi ]; then
    echo
    echo "### The scheduler's cost per aniso_sched_run call"
    echo
    echo "Items that only fill their block: the time is the collectives'"
    echo "(agreement, statuses, the gather of every block on every rank); the"
    echo "gather term G of doc/scaling.md."
    echo
    echo "| ranks | items | block bytes | microseconds per call |"
    echo "| ---: | ---: | ---: | ---: |"
    for k in $ranks; do
        "$MPIRUN" -np "$k" --oversubscribe --allow-run-as-root ./bench_sched_mpi 2>"$tmp/err" \
            || echo "| $k | failed | | |"
    done
    echo
fi
exit 0
