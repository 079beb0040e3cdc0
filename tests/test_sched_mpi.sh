#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_sched_mpi.sh: the work-item scheduler under `mpirun -np 1` and
# `-np 2` (test_sched_mpi.c says what each rank checks).  Registered only
# in a build configured --with-mpi; skips (77) without mpirun.
set -u
MPIRUN=${MPIRUN:-$(command -v mpirun || true)}
prog=./test_sched_mpi
if [ -z "$MPIRUN" ] || [ ! -x "$prog" ]; then
    echo "test_sched_mpi.sh: no mpirun or no $prog (configure --with-mpi): skipped"
    exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
for np in 1 2; do
    mkdir -p "$tmp/$np"
    # OMP_NUM_THREADS=2 so the ranks' items also run on threads (the cases
    # set 1 and 2 threads themselves); --oversubscribe: 2 ranks may exceed
    # the cores mpirun counts on a small machine.
    if TEST_SCHED_MPI_RANKS=$np OMP_NUM_THREADS=2 timeout 300 "$MPIRUN" -np "$np" --oversubscribe \
            --allow-run-as-root "$prog" "$tmp/$np" >"$tmp/out" 2>"$tmp/err"; then
        st=0
    else
        st=$?
    fi
    cat "$tmp/out"
    line=$(grep -o '[0-9][0-9]* passed, [0-9][0-9]* failed' "$tmp/out" | tail -n1)
    if [ "$st" -eq 0 ] && [ -n "$line" ] && echo "$line" | grep -q ' 0 failed'; then
        pass=$((pass + ${line%% *}))
    else
        fail=$((fail + 1))
        echo "FAIL: -np $np: exit $st"
        sed 's/^/  stderr: /' "$tmp/err" | head -20
    fi
    # only the root's temporary file was renamed into place; no rank left one
    left=$(find "$tmp/$np" -name '*.tmp.*' | wc -l)
    if [ "$left" -eq 0 ]; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: -np $np left $left temporary files"; fi
done
echo "test_sched_mpi.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
