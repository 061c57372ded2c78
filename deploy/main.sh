#!/usr/bin/env bash
# The main job: installs what is missing and builds, prints the stability report of the default
# robot configuration over its whole envelope (paper section 3.3, corrected), then runs the
# paper's eight setups a-h (../shared/paper-setups.md, deploy/scenarios/paper) one after the
# other, each as separate processes (simulator, per robot a robot node and a perception service,
# a supervisor per team) over DDS on loopback in lockstep, prints one summary table and writes the
# Figure-10-style panel and per-setup plots to the output folder it names.
#
# Extra arguments go to `swarmcare paper` (e.g. --setups a,d or --out DIR); the default output
# folder is out/paper-<UTC time>. Exit status: that of the stability report or of `swarmcare
# paper` (0 every setup passed its criteria and the ripple target; 1 a run failed; 3 a setup
# failed a criterion), the first non-zero one.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/deploy/build.sh" swarmcare swarmcare-simulator swarmcare-robot-node swarmcare-perception \
  swarmcare-supervisor
build="${SWARMCARE_BUILD_DIR:-$root/build}"
cli="$build/services/cli/swarmcare"
status=0
"$cli" stability --config "$root/deploy/config/robot_default.pbtxt" || status=$?
echo
echo "== the paper's eight setups as multi-process lockstep simulations =="
has_out=0
for arg in "$@"; do
  case "$arg" in --out|--out=*) has_out=1 ;; esac
done
if [ "$has_out" -eq 0 ]; then
  set -- --out "$root/out/paper-$(date -u +%Y%m%dT%H%M%SZ)" "$@"
fi
start=$(date +%s)
paper_status=0
"$cli" paper "$@" || paper_status=$?
echo "main job: the eight setups took $(( $(date +%s) - start )) s"
[ "$status" -ne 0 ] || status=$paper_status
exit "$status"
