#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# The main job on built-in defaults: a convergence report of every built-in
# sampler in reports/ (reports/index.html compares them; reports/NAME/ holds
# each sampler's page, report.json and figures).  36 s on 2 idle cores, 68 s
# on one (doc/benchmarks.md, bench_all).
# --builddir DIR: where aniso was built (default: the source tree).
set -eu
cd "$(dirname "$0")/.."
builddir=.
if [ "${1:-}" = --builddir ]; then builddir=$2; fi
aniso="$builddir/src/aniso"
status=0
"$aniso" report --all -o reports --proofs "$(pwd)/proofs" || status=$?
if [ -f reports/index.html ]; then
    echo "main job: the report is $(pwd)/reports/index.html (open it in a browser)"
fi
exit "$status"
