#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_names.sh: a name cannot add a line to what aniso prints (issue 23).
# A sampler, input, claim or report name holding a newline (an --input
# file called $'x\nFAKE LINE', an exec: string with one) is shown escaped
# ("x\nFAKE LINE" on one line) on standard output and standard error by
# every command, in the CLI's own lines (aniso_cli_shown) and in the
# library's messages (aniso_error escapes what it formats).  Each case
# runs a command that prints the name, on its success path or its error
# path, and fails if any output line starts with the injected text.
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"
nl='
'
fake="FAKE LINE"

# injected CASE: no line of $tmp/out or $tmp/err starts with the injected
# text, and the escaped name (the backslash-n form) is there instead when
# the command printed the name at all.
injected() {
    if grep -q "^$fake" "$tmp/out" "$tmp/err"; then
        bad "$1: a name added a line:"; grep -n "^$fake" "$tmp/out" "$tmp/err" | head -3
    else ok; fi
}
# shown CASE: the name appears escaped on one line of stdout or stderr.
shown() {
    if grep -q "\\\\n$fake" "$tmp/out" "$tmp/err"; then ok; else
        bad "$1: the escaped name is not shown:"; head -3 "$tmp/out" "$tmp/err"
    fi
}
run() { "$@" >"$tmp/out" 2>"$tmp/err"; }

# Point files whose names hold a newline, one per N (jitter, so verify's
# fits have something to fit).
mkdir "$tmp/in"
for n in 16 64 256 1024; do
    "$ANISO" generate --sampler jitter -n $n --realizations 16 --seed 3 \
        -o "$tmp/in/x${nl}$fake-n$n.txt" >/dev/null 2>&1
done
[ "$(ls "$tmp/in" | grep -c "^$fake")" -eq 4 ] && ok || bad "generate did not write the 4 files"
set -- "$tmp/in/x${nl}$fake-n16.txt" "$tmp/in/x${nl}$fake-n64.txt" \
       "$tmp/in/x${nl}$fake-n256.txt" "$tmp/in/x${nl}$fake-n1024.txt"
missing="$tmp/in/none${nl}$fake.txt"
bad_exec="exec:/no/such/program${nl}$fake"

## generate: reading a named input back, a missing one, an exec: string
run "$ANISO" generate --input "$1" -o "$tmp/copy.txt"
injected "generate --input NAME"
grep -q "^$fake" "$tmp/copy.txt" && bad "generate: the name started a row of the file" || ok
run "$ANISO" generate --input "$missing" -o "$tmp/copy.txt"
injected "generate --input MISSING"; shown "generate --input MISSING"
run "$ANISO" generate --sampler "$bad_exec" -n 4
injected "generate exec:"; shown "generate exec:"
run "$ANISO" generate --sampler "random${nl}$fake" -n 4
injected "generate --sampler BAD"; shown "generate --sampler BAD"

## spectrum
run "$ANISO" spectrum --input "$2" --freq 4 -o "$tmp/spec"
injected "spectrum --input NAME"   # (the name is not printed on success)
run "$ANISO" spectrum --input "$missing" --freq 4 -o "$tmp/spec2"
injected "spectrum --input MISSING"; shown "spectrum --input MISSING"
run "$ANISO" spectrum --sampler "$bad_exec" -n 4 --freq 4 -o "$tmp/spec3"
injected "spectrum exec:"; shown "spectrum exec:"

## variance: the name on stdout ("NAME on disk: slope ...") and in errors
run "$ANISO" variance "$@" --integrand disk -o "$tmp/var"
injected "variance --input NAME"; shown "variance --input NAME"
run "$ANISO" variance --sampler "$bad_exec" --integrand disk -o "$tmp/var2"
injected "variance exec:"; shown "variance exec:"

## verify: the name in the result's header, "NAME achieves:", the claims
run "$ANISO" verify "$@" --n-range 16:1024 --realizations 16 --profile-range 64:1024 \
    --max-halfwidth 1
injected "verify --input NAME"; shown "verify --input NAME"
run "$ANISO" verify --input "$1" --input "$1"
injected "verify --input NAME (too few N)"; shown "verify --input NAME (too few N)"
run "$ANISO" verify --sampler "$bad_exec"
injected "verify exec:"; shown "verify exec:"
run "$ANISO" verify --sampler jitter --claim "disk${nl}$fake: N^-3/2"
injected "verify --claim"; shown "verify --claim"

## report: an exec: string that cannot run (every piece fails, each
## problem names the sampler), and a --name with a newline
run "$ANISO" report --sampler "$bad_exec" -o "$tmp/rep" --tiny
injected "report exec:"; shown "report exec:"
run "$ANISO" report --sampler jitter --name "r${nl}$fake" --claim "disk${nl}$fake: N^-1" \
    -o "$tmp/rep2" --tiny
injected "report --name/--claim"; shown "report --name/--claim"

## prove: a claim file whose name holds a newline; the table's columns are
## as wide as the escaped name, so the step column starts where its header does
printf 'identity two: 1 + 1 = 2\n' > "$tmp/x${nl}$fake.claim"
run "$ANISO" prove "$tmp/x${nl}$fake.claim"
injected "prove NAME"; shown "prove NAME"
h=$(head -1 "$tmp/out" | awk '{ print index($0, "step") }')
r=$(sed -n 2p "$tmp/out" | awk '{ print index($0, "two") }')
[ "$h" -gt 0 ] && [ "$h" = "$r" ] && ok || bad "prove NAME: step column at $r, header at $h"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
