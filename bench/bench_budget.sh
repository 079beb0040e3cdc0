#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# bench_budget.sh: how often `verify --budget` decides, and decides right
# (issue 20, item 5), as a Markdown section for doc/benchmarks.md (run by
# `make bench`).  Two parts, seeds FIRST..FIRST+SEEDS-1 (seeds no test uses):
#  - with --budget SECONDS on THREADS threads, one run per (seed, pair):
#    each run holds a true claim and the same integrand's claim off by 0.25
#    (one Holm family of two, --family user): random disk N^-1 and N^-5/4,
#    jitter disk N^-3/2 and N^-5/4, jitter gaussian N^-2 and N^-7/4, nrooks
#    step N^-2 and N^-7/4 (the true rates are theorems: THEORY in the
#    verify output, doc/theory.md);
#  - at --sizes quick (no budget), claims off by 0.5: jitter disk N^-1,
#    jitter gaussian N^-5/2, random disk N^-3/2, random gaussian N^-3/2,
#    nrooks step N^-3/2.
# Counted per claim: PASS, INCONCLUSIVE, FAIL; the looks taken and the
# run's CPU seconds.  The rates' lower and upper bounds are exact one-sided
# 95 % Clopper-Pearson bounds.
#   ANISO           the program (default: ../src/aniso)
#   BUDGET_SEEDS    seeds per pair (default 50)
#   BUDGET_FIRST    the first seed (default 301)
#   BUDGET_SECONDS  verify's --budget (default 60)
#   BUDGET_THREADS  OMP_NUM_THREADS of the budget runs (default 2)
#   BUDGET_PARTS    "budget quick" (default both)
#   PYTHON          an interpreter with json (python3)
set -u
ANISO=${ANISO:-../src/aniso}
PY=${PYTHON:-python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export ANISO
"$PY" - "$tmp" <<'EOF'
import json, os, subprocess, sys, time

tmp = sys.argv[1]
aniso = os.environ["ANISO"]
seeds = int(os.environ.get("BUDGET_SEEDS", "50"))
first = int(os.environ.get("BUDGET_FIRST", "301"))
budget = os.environ.get("BUDGET_SECONDS", "60")
threads = os.environ.get("BUDGET_THREADS", "2")
parts = os.environ.get("BUDGET_PARTS", "budget quick").split()

# (sampler, integrand, [(claim, truth)]): truth is the off-by, 0 for true.
BUDGET = [
    ("random", [("disk: N^-1", 0.0), ("disk: N^-1.25", 0.25)]),
    ("jitter", [("disk: N^-1.5", 0.0), ("disk: N^-1.25", 0.25)]),
    ("jitter", [("gaussian: N^-2", 0.0), ("gaussian: N^-1.75", 0.25)]),
    ("nrooks", [("step: N^-2", 0.0), ("step: N^-1.75", 0.25)]),
]
QUICK = [
    ("jitter", [("disk: N^-1", 0.5), ("gaussian: N^-2.5", 0.5)]),
    ("random", [("disk: N^-1.5", 0.5), ("gaussian: N^-1.5", 0.5)]),
    ("nrooks", [("step: N^-1.5", 0.5)]),
]


def binom_tail_ge(k, n, p):
    """P(X >= k) for X ~ Binomial(n, p), summed exactly."""
    from math import comb
    return sum(comb(n, i) * p ** i * (1.0 - p) ** (n - i) for i in range(k, n + 1))


def lower95(k, n):
    """Clopper-Pearson one-sided 95 % lower bound: P(X >= k; p) = 0.05."""
    if k == 0:
        return 0.0
    lo, hi = 0.0, 1.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if binom_tail_ge(k, n, mid) < 0.05:
            lo = mid
        else:
            hi = mid
    return lo


def upper95(k, n):
    """The upper bound, by symmetry: one minus the lower bound of the rest."""
    return 1.0 - lower95(n - k, n)


def run(args, nthreads):
    env = dict(os.environ, OMP_NUM_THREADS=nthreads)
    out = os.path.join(tmp, "out.json")
    with open(out, "w") as fo, open(os.path.join(tmp, "err"), "w") as fe:
        p = subprocess.Popen([aniso] + args + ["--json"], stdout=fo, stderr=fe, env=env)
        _, status, ru = os.wait4(p.pid, 0)
    rc = os.waitstatus_to_exitcode(status)
    cpu = ru.ru_utime + ru.ru_stime
    if rc not in (0, 1):
        sys.stderr.write("bench_budget: %s: exit %d: %s\n"
                         % (" ".join(args), rc, open(os.path.join(tmp, "err")).read()[:300]))
        return None, cpu
    return json.load(open(out)), cpu


def user_claims(d):
    return [c for r in d["results"] for c in r["claims"] if c.get("source") == "user"]


def part(name, pairs, extra, nthreads):
    rows = {}
    order = []
    errors = 0
    cpu_all = 0.0
    t0 = time.time()
    for sampler, claims in pairs:
        for s in range(first, first + seeds):
            args = ["verify", "--sampler", sampler, "--seed", str(s)] + extra
            for c, _ in claims:
                args += ["--claim", c]
            d, cpu = run(args, nthreads)
            cpu_all += cpu
            if d is None:
                errors += 1
                continue
            looks = len(d["results"][0].get("looks") or [])
            uc = user_claims(d)
            for c, off in claims:
                # the claim's own record: its rule quotes the claim as given
                got = [x for x in uc if "'%s'" % c in x.get("rule", "")]
                if len(got) != 1:
                    sys.stderr.write("bench_budget: %s seed %d: no single record for %s\n"
                                     % (sampler, s, c))
                    errors += 1
                    continue
                got = got[0]
                key = (sampler, c, off)
                if key not in rows:
                    rows[key] = {"PASS": 0, "INCONCLUSIVE": 0, "FAIL": 0, "other": 0,
                                 "looks": 0, "cpu": 0.0, "runs": 0}
                    order.append(key)
                v = got["verdict"]
                rows[key][v if v in ("PASS", "INCONCLUSIVE", "FAIL") else "other"] += 1
                rows[key]["looks"] += looks
                rows[key]["cpu"] += cpu
                rows[key]["runs"] += 1
        sys.stderr.write("bench_budget: %s %s done, %.0f s\n" % (name, sampler, time.time() - t0))
    return rows, order, errors, cpu_all, time.time() - t0


def table(rows, order, with_looks):
    print("| sampler | claim | truth | runs | PASS | INCONCLUSIVE | FAIL | PASS rate (95 % bound) "
          "| FAIL rate (95 % bound) |" + (" mean looks | mean CPU s |" if with_looks else ""))
    print("|---|---|---|---|---|---|---|---|---|" + ("---|---|" if with_looks else ""))
    for key in order:
        sampler, c, off = key
        r = rows[key]
        n = r["runs"]
        truth = "true" if off == 0 else "off by %g" % off
        pr = "%.2f (>= %.2f)" % (r["PASS"] / n, lower95(r["PASS"], n)) if off == 0 else "-"
        if off == 0:
            fr = "%.2f (<= %.2f)" % (r["FAIL"] / n, upper95(r["FAIL"], n))
        else:
            fr = "%.2f (>= %.2f)" % (r["FAIL"] / n, lower95(r["FAIL"], n))
        line = "| %s | %s | %s | %d | %d | %d | %d | %s | %s |" % (
            sampler, c, truth, n, r["PASS"], r["INCONCLUSIVE"], r["FAIL"], pr, fr)
        if with_looks:
            line += " %.1f | %.1f |" % (r["looks"] / n, r["cpu"] / n)
        print(line)


def totals(rows, order):
    t = {}
    for key in order:
        grp = "true" if key[2] == 0 else "off"
        a = t.setdefault(grp, [0, 0, 0])
        a[0] += rows[key]["runs"]
        a[1] += rows[key]["PASS"]
        a[2] += rows[key]["FAIL"]
    return t


load = open("/proc/loadavg").read().split()[0] if os.path.exists("/proc/loadavg") else "?"
print("## Verdicts with --budget and at --sizes quick")
print()
print("`bench_budget.sh` (BUDGET_SEEDS=%d, seeds %d..%d): `aniso verify --sampler S --seed s"
      % (seeds, first, first + seeds - 1))
print("--claim TRUE --claim OFF --json`, one Holm family of two user claims per run;")
print("the true rates are theorems (random N^-1; jitter disk N^-3/2 and Gaussian N^-2;")
print("N-rooks on a step along an axis N^-2).  Rate bounds: exact one-sided 95 %")
print("Clopper-Pearson.  Load average at the start: %s." % load)
print()
if "budget" in parts:
    rows, order, err, cpu, wall = part("budget", BUDGET, ["--budget", budget], threads)
    print("**`--budget %s`, %s threads** (%.0f s wall, %.0f s CPU in all%s):"
          % (budget, threads, wall, cpu, ", %d runs failed to run" % err if err else ""))
    print()
    table(rows, order, True)
    t = totals(rows, order)
    if "true" in t and "off" in t:
        n, p, f = t["true"]
        n2, _, f2 = t["off"]
        print()
        print("True claims: %d of %d PASS (%.3f, >= %.3f), %d FAIL (<= %.3f); claims off by 0.25: "
              "%d of %d FAIL (%.3f, >= %.3f).  Targets (issue 20): PASS >= 0.90, FAIL <= 0.05, "
              "off by 0.25 FAIL >= 0.95." % (p, n, p / n, lower95(p, n), f, upper95(f, n),
                                               f2, n2, f2 / n2, lower95(f2, n2)))
    print()
if "quick" in parts:
    rows, order, err, cpu, wall = part("quick", QUICK, ["--sizes", "quick"], "1")
    print("**`--sizes quick`, 1 thread** (%.0f s wall, %.0f s CPU in all%s):"
          % (wall, cpu, ", %d runs failed to run" % err if err else ""))
    print()
    table(rows, order, False)
    t = totals(rows, order)
    if "off" in t:
        n2, _, f2 = t["off"]
        print()
        print("Claims off by 0.5: %d of %d FAIL (%.3f, >= %.3f); target FAIL >= 0.90."
              % (f2, n2, f2 / n2, lower95(f2, n2)))
    print()
EOF
