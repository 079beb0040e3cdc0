#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
"""jitter_sampler.py N SEED FIRST [COUNT]: a user's 2-D jittered sampler in
pure Python (standard library only), for `aniso verify --sampler 'exec:...'`.

With COUNT it speaks aniso's batch protocol: COUNT point sets, realisations
FIRST .. FIRST+COUNT-1, each followed by a line holding only '#'.  Without
it, one set (realisation FIRST).  Realisation r depends only on (SEED, r),
never on the batch it is printed in.  N must be a square (m x m strata).

Start-up is made realistic on purpose: a few imports and a 0.3 s sleep
(0.3 s of CPU with ANISO_BENCH_STARTUP=cpu) stand in for importing numpy
and scipy (bench/bench_exec.sh,
doc/benchmarks.md).  ANISO_BENCH_LOG, when set, names a file that gets a
line "N FIRST COUNT" per run.
"""
import math
import os
import random
import sys
import time

# what `from scipy.stats import qmc` costs on a typical machine: slept, or
# (ANISO_BENCH_STARTUP=cpu) spent computing, as a real import does
if os.environ.get("ANISO_BENCH_STARTUP") == "cpu":
    _end = time.process_time() + 0.3
    while time.process_time() < _end:
        pass
else:
    time.sleep(0.3)


def main():
    n, seed, first = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
    count = int(sys.argv[4]) if len(sys.argv) > 4 else 0
    m = math.isqrt(n)
    if m * m != n:
        sys.exit("jitter_sampler.py: N = %d is not a square" % n)
    log = os.environ.get("ANISO_BENCH_LOG")
    if log:
        with open(log, "a") as f:
            f.write("%d %d %d\n" % (n, first, count))
    top = 1.0 - 2.0 ** -53  # (i + u) / m may round up to 1.0
    out = []
    for r in range(first, first + max(count, 1)):
        rng = random.Random(seed * 1000003 + r)
        u = rng.random
        for j in range(m):
            for i in range(m):
                out.append("%r %r" % (min((i + u()) / m, top), min((j + u()) / m, top)))
        if count:
            out.append("#")
    sys.stdout.write("\n".join(out) + "\n")


main()
