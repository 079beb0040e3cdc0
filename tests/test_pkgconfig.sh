#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# test_pkgconfig.sh: what a packager checks.  Install libaniso, its headers
# and aniso.pc into a scratch DESTDIR, then compile and link a program that
# uses rng.h (which hands out a gsl_rng *) with nothing but
#     cc x.c $(pkg-config --cflags --libs aniso)
# and again with --static, and run both.  Also: the shared library exports
# no internal symbols (aniso_smp_*, aniso_exec_*).
set -u
. "${TEST_SRCDIR:-$(dirname "$0")}/lib.sh"
top=$(cd "$(dirname "$ANISO")/.." && pwd)
command -v pkg-config >/dev/null 2>&1 || { echo "skip: no pkg-config"; exit 77; }

dest=$tmp/root
MAKE=${MAKE:-make}
if ! $MAKE -s -C "$top/src" install DESTDIR="$dest" >"$tmp/install.log" 2>&1 \
   || ! $MAKE -s -C "$top" install-pkgconfigDATA DESTDIR="$dest" >>"$tmp/install.log" 2>&1; then
    tail -n 20 "$tmp/install.log"; echo "0 passed, 1 failed"; exit 1
fi
pc=$(find "$dest" -name aniso.pc | head -n 1)
[ -n "$pc" ] && ok || { bad "aniso.pc not installed"; echo "$pass passed, $fail failed"; exit 1; }
PKG_CONFIG_PATH=$(dirname "$pc")${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}
PKG_CONFIG_SYSROOT_DIR=$dest
export PKG_CONFIG_PATH PKG_CONFIG_SYSROOT_DIR

cat >"$tmp/x.c" <<'C'
#include <stdio.h>
#include <aniso/aniso.h>
int main(void)
{
    gsl_rng *r = aniso_rng_alloc(1, 0);
    double u;
    if (!r)
        return 1;
    u = gsl_rng_uniform(r);
    gsl_rng_free(r);
    printf("%d %d\n", aniso_rng_name() != NULL, u >= 0.0 && u < 1.0);
    return 0;
}
C
CC=${CC:-${ANISO_BUILD_CC:-cc}}
# A sanitizer build's library needs the sanitizer's runtime: the user's
# program is then compiled with the build's flags, and the static link is
# skipped (a sanitizer runtime cannot be linked with -static).
san_flags=
case "${ANISO_BUILD_CFLAGS:-} ${ANISO_BUILD_LDFLAGS:-}" in
    *-fsanitize=*) san_flags="${ANISO_BUILD_CFLAGS:-} ${ANISO_BUILD_LDFLAGS:-}" ;;
esac
libdir=$(dirname "$(find "$dest" -name 'libaniso.so*' | head -n 1)")
# shellcheck disable=SC2046
if $CC $san_flags "$tmp/x.c" -o "$tmp/x" $(pkg-config --cflags --libs aniso) 2>"$tmp/cc.err"; then
    ok
    out=$(LD_LIBRARY_PATH="$libdir" "$tmp/x")
    [ "$out" = "1 1" ] && ok || bad "shared: program printed '$out'"
else
    bad "cc x.c \$(pkg-config --cflags --libs aniso) does not link:"; head -n 5 "$tmp/cc.err"
fi
# shellcheck disable=SC2046
if [ -n "$san_flags" ]; then
    echo "note: sanitizer build: the -static link is not checked"
elif $CC "$tmp/x.c" -o "$tmp/xs" -static $(pkg-config --static --cflags --libs aniso) \
       2>"$tmp/ccs.err"; then
    ok
    out=$("$tmp/xs")
    [ "$out" = "1 1" ] && ok || bad "static: program printed '$out'"
else
    bad "cc -static x.c \$(pkg-config --static --cflags --libs aniso) does not link:"
    grep -v 'warning: Using' "$tmp/ccs.err" | head -n 5
fi

so=$(ls "$libdir"/libaniso.so.* 2>/dev/null | head -n 1)
if [ -n "$so" ] && command -v nm >/dev/null 2>&1; then
    if nm -D --defined-only "$so" | grep -E ' (aniso_smp_|aniso_exec_)' >"$tmp/leak"; then
        bad "internal symbols exported: $(head -n 3 "$tmp/leak" | tr '\n' ' ')"
    else ok; fi
    nm -D --defined-only "$so" | grep -q ' aniso_rng_alloc$' && ok || bad "aniso_rng_alloc not exported"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
