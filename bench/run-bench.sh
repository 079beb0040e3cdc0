#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# Run the benchmark programs given as arguments and write their Markdown
# sections, with the machine and date, to the file given first.
set -eu
out=$1
shift
tmp=$(mktemp "${out}.tmp.XXXXXX")
trap 'rm -f "$tmp"' EXIT
cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //' || echo unknown)
{
    echo "# aniso benchmarks"
    echo
    echo "Written by \`make bench\`; rerun it to refresh.  Times are CPU seconds"
    echo "unless marked wall-clock."
    echo
    echo "- date: $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "- machine: $cpu, $(nproc) cores, $(free -g 2>/dev/null | awk '/Mem:/{print $2" GiB"}')"
    echo "- compiler: $(${CC:-cc} --version 2>/dev/null | head -n1)"
    echo "- aniso: $(../src/aniso --version 2>/dev/null || echo unknown)"
    echo
    for prog in "$@"; do
        echo "running $prog" >&2
        ./"$prog"
        echo
    done
} > "$tmp"
mv "$tmp" "$out"
trap - EXIT
echo "wrote $out" >&2
