#!/usr/bin/env bash
# Installs missing packages, then configures and builds swarmcare into build/ (incremental).
# Usage: deploy/build.sh [cmake targets...]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/deploy/install-deps.sh"
build="${SWARMCARE_BUILD_DIR:-$root/build}"
jobs="${SWARMCARE_JOBS:-$(nproc)}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >&2
fi
if [ $# -gt 0 ]; then
  cmake --build "$build" -j "$jobs" --target "$@" >&2
else
  cmake --build "$build" -j "$jobs" >&2
fi
