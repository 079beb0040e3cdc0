#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# square-sampler.sh N SEED REALIZATION: a user's 2-D jittered sampler that
# can only make N = m^2 points (it exits 3 for any other N), for
# test_verify_cli.sh.  Realisation r of seed s is the same for the same (s, r).
exec awk -v n="$1" -v seed="$2" -v r="$3" 'BEGIN {
    m = int(sqrt(n) + 0.5)
    if (m * m != n) {
        print "square-sampler: N = " n " is not a square" > "/dev/stderr"
        exit 3
    }
    srand(seed * 100003 + r + 1)
    for (j = 0; j < m; j++)
        for (i = 0; i < m; i++)
            printf "%.17g %.17g\n", (i + rand()) / m, (j + rand()) / m
}'
