#!/bin/sh
# The main job on built-in defaults: a sample point set of every built-in
# sampler in samples/.  --builddir DIR: where aniso was built (default: the
# source tree).
set -eu
cd "$(dirname "$0")/.."
builddir=.
if [ "${1:-}" = --builddir ]; then builddir=$2; fi
aniso="$builddir/src/aniso"
mkdir -p samples
for s in $("$aniso" samplers --json | sed -n 's/^ *"name": "\(.*\)",$/\1/p'); do
    "$aniso" generate --sampler "$s" -n 256 --round -o "samples/$s.txt"
done
echo "main job: wrote $(ls samples | wc -l) point sets to $(pwd)/samples/"
