# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# tests/lib.sh: the prelude every shell suite shares.  Source it after
# `set -u` with
#     . "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"
# It sets ANISO (the built program, or $ANISO_BIN), a scratch folder $tmp
# removed on exit, the pass/fail counters, and the checks below.  A suite
# that needs its own trap or its own expect() defines it after this.
ANISO=${ANISO_BIN:-../src/aniso}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# check DESCRIPTION CMD...: the command succeeds (its output is dropped).
check() { what=$1; shift; if "$@" >/dev/null 2>&1; then ok; else bad "$what"; fi; }

# expect STATUS DESCRIPTION CMD...: the command exits with STATUS; its
# output is left in $tmp/out and $tmp/err.
expect() {
    want=$1; what=$2; shift 2
    "$@" >"$tmp/out" 2>"$tmp/err"
    got=$?
    if [ "$got" -eq "$want" ]; then ok; else
        bad "$what: exit $got, expected $want"; sed 's/^/  stderr: /' "$tmp/err" | head -5
    fi
}

# expect_msg STATUS PATTERN DESCRIPTION CMD...: also one stderr line matching PATTERN.
expect_msg() {
    want=$1; pat=$2; what=$3; shift 3
    expect "$want" "$what" "$@"
    if grep -q -- "$pat" "$tmp/err" && [ "$(wc -l <"$tmp/err")" -eq 1 ]; then ok; else
        bad "$what: stderr lacks '$pat' or is not one line:"; sed 's/^/  /' "$tmp/err" | head -5
    fi
}
