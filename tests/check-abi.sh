#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# check-abi.sh: the installed headers keep the ABI policy (doc/api.md,
# "ABI"; issue 23).  A struct whose body an installed header shows may hold
#   - a fixed-size numeric array only of a length the mathematics fixes:
#     [2] (an interval, a range, a plane), [3] (q = 0, 1, 2),
#     [ANISO_MAX_DIM], [ANISO_VERIFY_MAX_LOOKS];
#   - a fixed-size text buffer (char x[N], char (*x)[N]) only when the
#     struct is part of a versioned layout: the header's static inline
#     aniso_MODULE_layout() mixes sizeof(THE_STRUCT) into its stamp, and
#     the header's options_default passes that stamp to the library, which
#     refuses another (core/error.h, "layout stamps").
# Anything else (a result with a char name[64] outside a stamp, a double
# x[4]) fails, naming the header, the struct and the field.  Results with
# text are opaque instead (report.h's aniso_report_result): their body is
# not in an installed header, so there is nothing here to check.
# The checker is run first on a header made to break both rules, so a
# parser that sees nothing cannot pass.
set -u
src=${TEST_SRCDIR:-$(dirname "$0")}/../src
tmp=$(mktemp -d "${TMPDIR:-/tmp}/check-abi.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT

# The installed headers: aniso.h and what it includes.
headers=$(sed -n 's/^#include "\(.*\)"/\1/p' "$src/aniso.h")

# check FILE...: one line per violation on stdout; the count of structs
# seen on stderr as "structs N".
check() {
    awk '
    function flush(   i, f, n, why) {
        for (i = 1; i <= nf; i++) {
            f = field[i]; n = size[i]
            why = ""
            if (kind[i] == "char" && !(sname in stamped))
                why = "a text buffer outside a versioned layout (no sizeof(" sname ") in an aniso_*_layout stamp)"
            else if (kind[i] != "char" && n != "2" && n != "3" && n != "ANISO_MAX_DIM" \
                     && n != "ANISO_VERIFY_MAX_LOOKS" && !(sname in stamped))
                why = "a fixed array of " n " outside the allowed lengths and outside a versioned layout"
            if (why != "") { printf "%s: %s.%s[%s]: %s\n", file[i], sname, f, n, why; bad++ }
        }
        nf = 0
    }
    FNR == 1 { infn = 0 }
    # the stamps: sizeof(X) inside a static inline aniso_*_layout
    /^aniso_[a-z0-9_]*_layout\(void\)/ { inlayout = 1 }
    inlayout && /sizeof\(/ {
        s = $0
        while (match(s, /sizeof\([A-Za-z0-9_]+\)/)) {
            stamped[substr(s, RSTART + 7, RLENGTH - 8)] = 1
            s = substr(s, RSTART + RLENGTH)
        }
    }
    inlayout && /^}/ { inlayout = 0 }
    # struct bodies: from "typedef struct ... {" or "struct NAME {" at column 0
    /^(typedef )?struct[ A-Za-z0-9_]*\{[ \t]*$/ {
        depth = 1; nbody++; nf = 0; tag = $0
        sub(/^(typedef )?struct[ ]*/, "", tag); sub(/[ ]*\{.*/, "", tag)
        bodyfile = FILENAME; next
    }
    depth > 0 {
        line = $0
        # comments, also those over several lines, are not fields
        if (incomment) {
            if (line !~ /\*\//) next
            sub(/^.*\*\//, "", line); incomment = 0
        }
        gsub(/\/\*([^*]|\*+[^*\/])*\*+\//, "", line)
        if (line ~ /\/\*/) { sub(/\/\*.*/, "", line); incomment = 1 }
        if (line ~ /\{/) depth++
        if (line ~ /^\}/) {
            depth = 0
            name = line; sub(/^\}[ ]*/, "", name); sub(/;.*/, "", name)
            sname = name != "" ? name : tag
            pending[++np] = sname; pend_nf[np] = nf
            for (i = 1; i <= nf; i++) {
                pf[np, i] = field[i]; ps[np, i] = size[i]; pk[np, i] = kind[i]; pfile[np, i] = file[i]
            }
            nf = 0
            next
        }
        if (line ~ /\}/) depth--
        # fields with a fixed dimension: TYPE NAME[DIM] or TYPE (*NAME)[DIM]
        while (match(line, /[A-Za-z_][A-Za-z0-9_]*\)?\[[A-Za-z0-9_ +*]+\]/)) {
            m = substr(line, RSTART, RLENGTH)
            f = m; sub(/\)?\[.*/, "", f)
            n = m; sub(/^[^[]*\[/, "", n); sub(/\].*/, "", n)
            k = line ~ /^[ \t]*(const )?(unsigned )?char[ \t(*]/ ? "char" : "num"
            field[++nf] = f; size[nf] = n; kind[nf] = k; file[nf] = FILENAME
            line = substr(line, RSTART + RLENGTH)
        }
    }
    END {
        # structs are judged after every stamp is known
        for (j = 1; j <= np; j++) {
            sname = pending[j]; nf = pend_nf[j]
            for (i = 1; i <= nf; i++) {
                field[i] = pf[j, i]; size[i] = ps[j, i]; kind[i] = pk[j, i]; file[i] = pfile[j, i]
            }
            flush()
        }
        printf "structs %d\n", nbody > "/dev/stderr"
        exit bad > 0
    }' "$@"
}

pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# 1. the checker catches what it is for
cat >"$tmp/bad.h" <<'H'
typedef struct {
    char name[64];      /* a text buffer, no stamp */
    double x[4];        /* a length the mathematics does not fix */
    double ci[2];       /* allowed */
} aniso_bad_result;
typedef struct {
    char label[48];     /* stamped below: allowed */
} aniso_good_result;
static inline uint64_t
aniso_good_layout(void)
{
    return aniso_layout_mix(1, sizeof(aniso_good_result));
}
H
check "$tmp/bad.h" >"$tmp/bad.out" 2>"$tmp/bad.err"
if grep -q 'aniso_bad_result.name\[64\]' "$tmp/bad.out" && grep -q 'aniso_bad_result.x\[4\]' "$tmp/bad.out" \
   && ! grep -q 'ci\|aniso_good_result' "$tmp/bad.out"; then ok
else bad "the checker misjudged its own example:"; cat "$tmp/bad.out"; fi

# 2. the installed headers
(cd "$src" && check $headers) >"$tmp/out" 2>"$tmp/err"
st=$?
n=$(sed -n 's/^structs //p' "$tmp/err")
if [ "${n:-0}" -lt 40 ]; then
    bad "only ${n:-0} struct bodies found in the installed headers (the parser is broken)"
elif [ $st -ne 0 ]; then
    bad "public structs outside the ABI policy (doc/api.md, ABI):"; sed 's/^/  /' "$tmp/out"
else ok; fi

# 3. every stamped header hands its stamp to the library through a static
#    inline options_default (otherwise the library would stamp the options
#    with its own layout and the check would compare the library with itself)
for h in $headers; do
    grep -q '^aniso_[a-z0-9_]*_layout(void)' "$src/$h" || continue
    if grep -A3 '^aniso_[a-z0-9_]*_options_default(' "$src/$h" | grep -q '_options_init(o, aniso_[a-z0-9_]*_layout())' \
       && grep -B1 '^aniso_[a-z0-9_]*_options_default(' "$src/$h" | grep -q 'static inline'; then ok
    else bad "$h: a layout stamp without a static inline options_default passing it"; fi
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
