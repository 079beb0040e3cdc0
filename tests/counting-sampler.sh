#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# counting-sampler.sh N SEED REALIZATION LOG: a user's 2-D random sampler
# that appends "N REALIZATION" to LOG on every run, so that a test can
# count how often verify asks for each set (test_verify_sets.sh).
# Realisation r of seed s is the same for the same (s, r).
echo "$1 $3" >>"$4"
exec awk -v n="$1" -v seed="$2" -v r="$3" 'BEGIN {
    srand(seed * 100003 + r * 7919 + n)
    for (i = 0; i < n; i++)
        printf "%.17g %.17g\n", rand(), rand()
}'
