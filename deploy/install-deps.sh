#!/usr/bin/env bash
# Installs every Debian 12 package swarmcare needs to build, test and run. Idempotent: when all
# packages are present it changes nothing and asks no registry. Run as root (or via sudo).
set -euo pipefail

PACKAGES=(
  # toolchain
  cmake g++ make pkg-config
  # middleware: Cyclone DDS C library, idlc, and its tools (ddsperf, for the latency baseline)
  cyclonedds-dev cyclonedds-tools
  # math, perception, logging, configuration, command lines, JSON
  libeigen3-dev libopencv-dev libspdlog-dev libprotobuf-dev protobuf-compiler
  libcli11-dev nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # network namespaces for the LAN-configuration tests
  iproute2
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
echo "swarmcare: installing missing packages: ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
