#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every test through ctest.
# Failing tests print their full output (ctest --output-on-failure) and are listed at the end.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/deploy/build.sh"
build="${SWARMCARE_BUILD_DIR:-$root/build}"
cd "$build"
ctest --output-on-failure -j "${SWARMCARE_TEST_JOBS:-2}" --timeout 900 "$@"
