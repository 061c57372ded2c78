#!/usr/bin/env bash
# The main job: installs what is missing and builds, prints the stability report of the default
# robot configuration over its whole envelope (paper section 3.3, corrected), then runs setup a
# of the paper (empty room, leader and follower following the person) as separate processes over
# DDS on loopback, in lockstep, and prints the run's result. Extra arguments go to `swarmcare run`
# (e.g. --duration 30, --mode realtime, --out DIR).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/deploy/build.sh" swarmcare swarmcare-simulator swarmcare-robot-node swarmcare-perception
build="${SWARMCARE_BUILD_DIR:-$root/build}"
cli="$build/services/cli/swarmcare"
status=0
"$cli" stability --config "$root/deploy/config/robot_default.pbtxt" || status=$?
echo
echo "== setup a as a multi-process simulation (simulator, 2 robot nodes, 2 perception services) =="
[ $# -gt 0 ] || set -- --duration 60
"$cli" run --out "$root/out/main-setup-a" "$@" || status=$?
exit "$status"
