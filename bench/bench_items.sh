#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# bench_items.sh: the per-item times doc/scaling.md's cluster model rests
# on, as a Markdown section for doc/benchmarks.md (run by `make bench`).
# Each command runs in one process on one thread with ANISO_SCHED_TRACE,
# which makes the scheduler append a line per top-level call (rank, kind,
# items, bytes, the sum and the largest item time, the call's wall time;
# core/sched.c).  Per command: the calls, their items, the mean and the
# largest item, the bytes per call (what an MPI run gathers), and the
# serial part: the wall-clock time outside every call, which each rank
# repeats.
#   ANISO        the program (default: ../src/aniso)
#   BENCH_ITEMS  "quick" runs verify and report at --sizes quick / --tiny
#                (for trying the script; the table says so)
set -u
ANISO=${ANISO:-../src/aniso}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
OMP_NUM_THREADS=1
export OMP_NUM_THREADS
vs=""; rs=""
if [ "${BENCH_ITEMS:-}" = quick ]; then vs="--sizes quick"; rs="--tiny"; fi

now() { date +%s.%N; }
# row LABEL CMD...: one table row for CMD (exit 1, a FAIL verdict, is a run)
row() {
    label=$1; shift
    rm -f "$tmp/trace"
    t0=$(now)
    ANISO_SCHED_TRACE="$tmp/trace" "$@" >/dev/null 2>"$tmp/err"
    st=$?
    t1=$(now)
    if [ "$st" -gt 1 ] && [ "$st" -ne 4 ]; then
        echo "| \`$label\` | failed (exit $st) | | | | | |"; return
    fi
    [ -f "$tmp/trace" ] || : >"$tmp/trace"
    awk -F '\t' -v label="$label" -v wall="$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" '
        { calls++; items += $3; bytes += $4; sum += $5; if ($6 > big) big = $6; inside += $7 }
        END {
            if (!calls) { printf "| `%s` | 0 | | | | | %.1f |\n", label, wall; exit }
            printf "| `%s` | %d | %.1f | %.4f | %.3f | %.0f | %.1f |\n", label, calls,
                   items / calls, sum / items, big, bytes / calls, wall - inside
        }' "$tmp/trace"
}

echo "## Work items per command (1 process, 1 thread)"
echo
echo "The numbers doc/scaling.md's cluster model needs, from the scheduler's"
echo "trace (\`ANISO_SCHED_TRACE=FILE\`): top-level calls, mean items per call,"
echo "the mean and the largest item (wall-clock seconds on one core), the mean"
echo "bytes per call (what an MPI run gathers on every rank) and the serial"
echo "part (wall-clock seconds outside every call: parsing, set-up, the"
echo "reductions in item order and the output, which every rank repeats)."
echo "Items nested in an item run inside it and are counted in its time."
[ -n "$vs" ] && { echo; echo "(BENCH_ITEMS=quick: verify at --sizes quick, report at --tiny.)"; }
echo
echo "| command | calls | items per call | mean item (s) | largest item (s) | bytes per call | serial part (s) |"
echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"
# shellcheck disable=SC2086
row "verify --sampler jitter" "$ANISO" verify --sampler jitter $vs --json -q
# shellcheck disable=SC2086
row "verify --all" "$ANISO" verify --all $vs --json -q
# shellcheck disable=SC2086
row "report --all" "$ANISO" report --all $rs -q -o "$tmp/rep"
row "variance --sampler jitter -f disk" "$ANISO" variance --sampler jitter --integrand disk \
    -o "$tmp/var" -q
echo
echo "Load average (1, 5, 15 min) after: $(awk '{ print $1 ", " $2 ", " $3 }' /proc/loadavg 2>/dev/null || echo unknown)."
exit 0
