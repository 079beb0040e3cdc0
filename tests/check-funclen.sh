#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# No function in src/ longer than LIMIT lines (default 150), so that each
# one can be read, reviewed and tested as one thing.  A function is what
# lies between a "{" and a "}" at the start of a line (the project's
# style: the return type, the name and the braces of a definition each
# start a line); its name is the last line at column 0 with a "(" before
# the "{".  Tables and data (initialisers) are not functions and are not
# counted: their braces are not at column 0.
srcdir=${TEST_SRCDIR:-$(dirname "$0")}/../src
limit=${FUNCLEN_LIMIT:-150}
out=$(awk -v lim="$limit" '
    FNR == 1 { start = 0; name = "" }
    /^[A-Za-z_].*\(/ && !/;[ \t]*$/ { cand = $0; candline = FNR }
    /^\{/ { start = FNR; name = cand; where = FILENAME ":" candline; next }
    /^\}/ && start {
        n++; len = FNR - start + 1
        if (len > lim) { printf "FAIL: %s: %s is %d lines (limit %d)\n", where, name, len, lim; bad++ }
        start = 0
    }
    END { printf "%d passed, %d failed (functions of at most %d lines)\n", n - bad, bad + 0, lim
          exit bad > 0 }
' "$srcdir"/*/*.c)
st=$?
echo "$out"
[ $st -eq 0 ] && [ -n "$out" ]
