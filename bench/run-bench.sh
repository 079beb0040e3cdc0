#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# Run the benchmark programs (or .sh scripts) given after the output file
# and put each one's Markdown section into that file between the markers
#   <!-- bench:NAME -->  ...  <!-- /bench:NAME -->
# with the machine and date of that run.  Sections of benchmarks not run
# this time and any text outside the markers (hand-written notes) are kept,
# so `make bench BENCH=bench_threads` refreshes one table and loses nothing.
set -eu
out=$1
shift
cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //' || echo unknown)
mem=$(free -g 2>/dev/null | awk '/Mem:/{print $2" GiB"}')
machine="$cpu, $(nproc) cores, $mem; $(${CC:-cc} --version 2>/dev/null | head -n1); $(../src/aniso --version 2>/dev/null || echo aniso unknown)"
dir=$(mktemp -d "${TMPDIR:-/tmp}/aniso-bench.XXXXXX")
trap 'rm -rf "$dir"' EXIT
status=0
for prog in "$@"; do
    name=$(basename "$prog" .sh)
    echo "running $name" >&2
    case $prog in
    *.sh) run="$SHELL $prog" ;;
    *) run="./$prog" ;;
    esac
    if $run > "$dir/$name.md"; then
        {
            echo "<!-- bench:$name -->"
            echo "_Measured $(date -u '+%Y-%m-%d %H:%M UTC') on $machine._"
            echo
            cat "$dir/$name.md"
            echo "<!-- /bench:$name -->"
        } > "$dir/$name.sec"
        printf '%s\n' "$name" >> "$dir/order"
    else
        echo "$name failed; its old section (if any) is kept" >&2
        status=1
    fi
done
[ -f "$dir/order" ] || { echo "no benchmark succeeded; $out unchanged" >&2; exit 1; }
[ -f "$out" ] || printf '%s\n\n%s\n%s\n' "# aniso benchmarks" \
    "Written by \`make bench\` (all) or \`make bench BENCH='bench_x ...'\` (some)." \
    "Times are CPU seconds unless marked wall-clock." > "$out"
# Replace each run section in place; append the new ones at the end.
awk -v dir="$dir" '
    BEGIN { while ((getline n < (dir "/order")) > 0) fresh[n] = 1 }
    function emit(n,   line, f) { f = dir "/" n ".sec"; while ((getline line < f) > 0) print line; close(f); done[n] = 1 }
    /^<!-- bench:[^ ]+ -->$/ { n = $2; sub(/^bench:/, "", n)
        if (n in fresh) { emit(n); skip = 1; next } }
    skip && /^<!-- \/bench:/ { skip = 0; next }
    !skip { print }
    END { for (n in fresh) if (!(n in done)) { print ""; emit(n) } }
' "$out" > "$dir/new"
cp "$dir/new" "$out.tmp.$$" && mv "$out.tmp.$$" "$out"
echo "wrote $out" >&2
exit $status
