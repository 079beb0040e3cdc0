#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# The README's first command: install what aniso needs (skipping what is
# present), bootstrap, configure, build, and run the main job on its
# built-in defaults.
set -eu
cd "$(dirname "$0")/.."
sh scripts/install-deps.sh
./bootstrap
./configure --quiet
make -j"$(nproc 2>/dev/null || echo 2)" >/dev/null
echo "quickstart: built src/aniso"
sh scripts/main-job.sh
