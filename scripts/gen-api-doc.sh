#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# gen-api-doc.sh: write doc/api.md, the reference of libaniso's C API, from
# the doc comments of the installed headers (those src/aniso.h includes, in
# its order).  POSIX sh and awk only, so a fresh machine needs nothing more.
#
#   scripts/gen-api-doc.sh [SRCDIR] > doc/api.md
#   scripts/gen-api-doc.sh --check [SRCDIR]
#
# A header is read as groups: a doc comment and the declarations that follow
# it up to a blank line or the next comment.  Every function that hands
# memory to its caller (returns a non-const pointer, or fills a `**out`
# argument) or returns a pointer into other memory must say in its group's
# comment who frees it (a sentence with "free", "owns", "owned",
# "borrowed" or "static"); --check exits 1 naming each one that does not,
# and also when doc/api.md differs from what this script writes.
set -eu

check=0
if [ "${1:-}" = "--check" ]; then
    check=1
    shift
fi
srcdir=${1:-$(dirname "$0")/..}
src=$srcdir/src

headers=$(sed -n 's/^#include "\([^"]*\.h\)".*/\1/p' "$src/aniso.h")
[ -n "$headers" ] || { echo "gen-api-doc.sh: no headers in $src/aniso.h" >&2; exit 4; }

# The per-header formatter (below) is kept in a variable so that awk reads
# it as its program text, the most portable way.
prog=$(cat <<'AWK'
function trim(s) { sub(/^[ \t]+/, "", s); sub(/[ \t]+$/, "", s); return s }
# The text of a comment line without its markers.
function uncomment(s) {
    sub(/^[ \t]*\/\*+ ?/, "", s)
    sub(/^[ \t]*\*\/[ \t]*$/, "", s)
    sub(/[ \t]*\*+\/[ \t]*$/, "", s)
    sub(/^[ \t]*\* ?/, "", s)
    return s
}
# The name a declaration declares.
function declname(d,    s, m) {
    s = d
    gsub(/\/\*[^*]*\*+([^\/*][^*]*\*+)*\//, "", s)  # comments
    if (s ~ /^[ \t]*#[ \t]*define/) {
        sub(/^[ \t]*#[ \t]*define[ \t]+/, "", s)
        match(s, /^[A-Za-z_][A-Za-z0-9_]*/)
        return substr(s, 1, RLENGTH)
    }
    if (s ~ /^[ \t]*typedef/ && s ~ /\{/) {                    # struct, enum
        while (gsub(/\{[^{}]*\}/, "", s)) {}
        sub(/[ \t]*;.*$/, "", s)
        match(s, /[A-Za-z_][A-Za-z0-9_]*[ \t]*$/)
        return trim(substr(s, RSTART, RLENGTH))
    }
    if (match(s, /\(\*[ \t]*[A-Za-z_][A-Za-z0-9_]*\)/)) {       # function pointer type
        m = substr(s, RSTART + 2, RLENGTH - 3)
        return trim(m)
    }
    if (s ~ /^[ \t]*typedef/ || s !~ /\(/) {
        while (gsub(/\{[^{}]*\}/, "", s)) {}
        sub(/[ \t]*;.*$/, "", s)
        sub(/\[[^]]*\][ \t]*$/, "", s)
        match(s, /[A-Za-z_][A-Za-z0-9_]*[ \t]*$/)
        m = trim(substr(s, RSTART, RLENGTH))
        return (m ~ /^(enum|struct|union)$/) ? "" : m
    }
    sub(/\(.*/, "", s)
    match(s, /[A-Za-z_][A-Za-z0-9_]*[ \t]*$/)
    return trim(substr(s, RSTART, RLENGTH))
}
# 1 when a function declaration hands memory or a pointer to its caller.
function gives_pointer(d,    s, ret) {
    s = d
    gsub(/\/\*[^*]*\*+([^\/*][^*]*\*+)*\//, "", s)
    if (s ~ /^[ \t]*(#|typedef)/ || s !~ /\(/)
        return 0
    ret = s
    sub(/[A-Za-z_][A-Za-z0-9_]*[ \t]*\(.*/, "", ret)
    if (ret ~ /\*/)
        return 1
    if (s ~ /\*\*[ \t]*[A-Za-z_]/)
        return 1
    return 0
}
function flush(    i, names, sep, text, owner) {
    if (ndecl == 0) {
        if (ndoc > 0) {
            # a comment with no declaration: a section heading or a note
            text = ""
            for (i = 1; i <= ndoc; i++) text = text doc[i] "\n"
            sub(/\n+$/, "", text)
            text = trim(text)
            if (text ~ /^-+ .* -+$/) {
                gsub(/^-+ | -+$/, "", text)
                out = out "\n### " text "\n"
            } else if (text != "") {
                out = out "\n" text "\n"
            }
        }
        ndoc = 0
        return
    }
    names = ""; sep = ""
    for (i = 1; i <= ndecl; i++) {
        if (dname[i] != "") { names = names sep "`" dname[i] "`"; sep = ", " }
    }
    if (names == "") names = "constants"
    out = out "\n#### " names "\n\n```c\n"
    for (i = 1; i <= ndecl; i++) out = out decl[i] "\n"
    out = out "```\n"
    text = ""
    for (i = 1; i <= ndoc; i++) text = text doc[i] "\n"
    if (trim(text) != "") out = out "\n" text
    owner = (text ~ /[Ff]ree|[Oo]wns|[Oo]wned|[Bb]orrowed|[Ss]tatic/)
    for (i = 1; i <= ndecl; i++)
        if (gives_pointer(decl[i]) && !owner)
            printf("%s: %s: no ownership sentence (who frees what it returns)\n",
                   hdr, dname[i]) > "/dev/stderr"
    ndecl = 0; ndoc = 0
}
BEGIN { state = "top"; ndoc = 0; ndecl = 0; out = ""; overview = "" }
# The header's own leading comment: the module overview.
# The licence notice (an SPDX comment) comes first and is not the overview.
state == "top" && /SPDX-License-Identifier/ { state = ($0 ~ /\*\//) ? "top" : "licence"; next }
state == "licence" { if ($0 ~ /\*\//) state = "top"; next }
state == "top" {
    if ($0 ~ /^\/\*/) { state = "overview" }
    else next
}
state == "overview" {
    overview = overview uncomment($0) "\n"
    if ($0 ~ /\*\//) state = "body"
    next
}
state == "decl" {
    line = $0
    decl[ndecl] = decl[ndecl] "\n" line
    tmp = line
    gsub(/\/\*[^*]*\*+([^\/*][^*]*\*+)*\//, "", tmp)
    if (incomment) { if (tmp ~ /\*\//) { incomment = 0; sub(/^.*\*\//, "", tmp) } else next }
    if (tmp ~ /\/\*/) { incomment = 1; sub(/\/\*.*/, "", tmp) }
    if (isdefine) { if (line !~ /\\$/) { state = "body"; dname[ndecl] = declname(decl[ndecl]) } ; next }
    depth += gsub(/\{/, "{", tmp) - gsub(/\}/, "}", tmp)
    if (depth > 0) opened = 1
    # a declaration ends at its ";", a static inline function at its "}"
    if (depth == 0 && (tmp ~ /;/ || opened) && !incomment) { state = "body"; dname[ndecl] = declname(decl[ndecl]) }
    next
}
state == "incomment" {
    doc[++ndoc] = uncomment($0)
    if ($0 ~ /\*\//) state = "body"
    next
}
# body
/^[ \t]*$/ { flush(); next }
/^[ \t]*\/\*/ {
    if (ndecl > 0) flush()
    doc[++ndoc] = uncomment($0)
    if ($0 !~ /\*\//) state = "incomment"
    next
}
/^#[ \t]*(ifndef|ifdef|if|endif|else|include|undef)/ { next }
/^#[ \t]*define[ \t]+ANISO_[A-Z0-9_]*_H[ \t]*$/ { next }
/^extern "C"|^}[ \t]*$/ { next }
{
    ndecl++
    decl[ndecl] = $0
    depth = 0; incomment = 0; opened = 0
    isdefine = ($0 ~ /^#[ \t]*define/)
    tmp = $0
    gsub(/\/\*[^*]*\*+([^\/*][^*]*\*+)*\//, "", tmp)
    if (tmp ~ /\/\*/) { incomment = 1; sub(/\/\*.*/, "", tmp) }
    if (isdefine) {
        if ($0 !~ /\\$/) dname[ndecl] = declname(decl[ndecl])
        else state = "decl"
        next
    }
    depth = gsub(/\{/, "{", tmp) - gsub(/\}/, "}", tmp)
    if (depth == 0 && tmp ~ /;/ && !incomment) dname[ndecl] = declname(decl[ndecl])
    else state = "decl"
}
END {
    flush()
    printf("## `%s`\n\n", hdr)
    gsub(/\n+$/, "", overview)
    if (overview != "") printf("```text\n%s\n```\n", overview)
    printf("%s\n", out)
}
AWK
)

generate() {
    cat <<'EOF'
# libaniso: the C API

This page is generated from the doc comments of the installed headers by
`scripts/gen-api-doc.sh` (`make api-doc`); edit the headers, not this
page.  `#include <aniso/aniso.h>` includes every header below, and
`pkg-config --cflags --libs aniso` gives the flags to build against the
library.  The mathematics behind the names is doc/theory.md, the layout of
the library doc/architecture.md.

Conventions, as in GSL, MPFR and FFTW:

- **Status codes.**  Functions that can fail return `int`: `ANISO_SUCCESS`
  (0) or one of the `ANISO_E*` codes of core/error.h, and set a per-thread
  message (`aniso_error_message()`) saying what went wrong and where.  The
  library never exits and never prints.
- **Ownership.**  A result handed back through `TYPE **out` or returned as
  a non-const pointer belongs to the caller, who releases it with the
  matching `_free` (or `_clear` for structures the caller allocated); on
  failure nothing is handed back and `*out` is left untouched or NULL.  A
  `const` pointer returned by an accessor points into the object it was
  read from: valid while that object lives, never freed by the caller.
  Each entry says which applies.
- **Defaults.**  Option structures are filled with their defaults by
  `aniso_MODULE_options_default()` before the caller changes fields.
- **ABI.**  Every public struct is one of three kinds (doc/architecture.md,
  "The ABI"; `tests/check-abi.sh` keeps the headers to it).  *Opaque*: a
  result that is mostly text (`aniso_report_result`) is declared
  `typedef struct aniso_X aniso_X;` and read with `aniso_X_*` accessors.
  *Numbers only*: a visible value struct holds numbers, its fixed arrays
  of a length the mathematics fixes ([2], [3], `ANISO_MAX_DIM`); a text
  it needs is a `char *` it owns (freed by its `_clear` or `_free`) or
  written on demand into the caller's buffer.  *Versioned layout*: the
  verify result tree (`aniso_verify_result`, its claims, directions and
  `aniso_variance_result` sweeps, `aniso_verify_user_claim`) keeps its
  visible body and text buffers as part of a layout stamped by
  `ANISO_VERIFY_LAYOUT` (`ANISO_VARIANCE_LAYOUT`, `ANISO_REPORT_LAYOUT`)
  and the structs' sizes: the static inline `options_default` hands the
  caller's stamp to the library, which refuses another layout with
  `ANISO_EINVAL`.  So options must be filled by `options_default`.
  The library's version is libtool's `-version-info` by the rule in
  doc/architecture.md (4:0:0, `libaniso.so.4`).
- **Determinism.**  Results depend on the inputs and the seed only, never
  on the number of threads.
- **Environment.**  Every environment variable that configures the
  library has a function that does the same and wins over it:
  `ANISO_MAX_MEMORY` `aniso_memory_set_limit` (core/error.h);
  `ANISO_MPI`, `ANISO_SCHED_DEAL`, `ANISO_SCHED_PIECE`, `ANISO_SCHED_TRACE`
  `aniso_sched_set_mpi`, `_deal`, `_piece`, `_trace` (core/sched.h);
  `ANISO_GNUPLOT` `aniso_plot_set_gnuplot_program` (report/plot.h);
  `ANISO_PROOFS_DIR` the `proofs_dir` field of `aniso_report_options`
  (report/report.h; `aniso prove` reads the variable itself, the library's
  prove functions take their claim files).  The system's own are read as
  any program reads them: `TMPDIR` (the report's private temporary
  folder), `PATH` (an `exec:` program's name), `OMP_NUM_THREADS` (OpenMP;
  `omp_set_num_threads`, clamped by `aniso_init`).

EOF
    printf '## Headers\n\n'
    for h in $headers; do
        anchor=$(printf '%s' "$h" | tr -d './')
        printf -- '- [`%s`](#%s)\n' "$h" "$anchor"
    done
    printf '\n'
    for h in $headers; do
        awk -v hdr="$h" "$prog" "$src/$h"
    done
}

if [ "$check" -eq 1 ]; then
    tmp=${TMPDIR:-/tmp}/gen-api-doc.$$
    trap 'rm -f "$tmp" "$tmp.err"' EXIT
    generate > "$tmp" 2> "$tmp.err"
    status=0
    if [ -s "$tmp.err" ]; then
        cat "$tmp.err" >&2
        status=1
    fi
    if ! cmp -s "$tmp" "$srcdir/doc/api.md"; then
        echo "gen-api-doc.sh: doc/api.md is out of date: run make api-doc" >&2
        status=1
    fi
    exit $status
fi
generate
