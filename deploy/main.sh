#!/usr/bin/env bash
# The main job: installs what is missing, builds, and prints the stability report of the default
# robot configuration over its whole operating envelope (paper section 3.3, corrected).
# Later: runs the paper's scenarios as a multi-process simulation.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/deploy/build.sh" swarmcare
build="${SWARMCARE_BUILD_DIR:-$root/build}"
exec "$build/services/cli/swarmcare" stability --config "$root/deploy/config/robot_default.pbtxt" "$@"
