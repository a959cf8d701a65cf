#!/usr/bin/env bash
# Installs the Debian 12 packages neurodmc builds with, when any is missing, and any further
# packages named as arguments (tools/test --style adds clang-format and clang-tidy).
# Run by tools/demo and tools/test; safe to run again.
set -euo pipefail

NEURODMC_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libsundials-dev libspdlog-dev libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev libsqlite3-dev libbenchmark-dev libgtest-dev gnuplot-nox fonts-dejavu-core
  fastddsgen libfastrtps-dev libfastcdr-dev fastdds-tools cyclonedds-dev cyclonedds-tools iproute2
  libssl-dev openssl libtinyxml2-dev libcpp-httplib-dev libjs-dygraphs
  pybind11-dev python3-dev python3-numpy python3-pytest
  "$@"
)

missing=()
for package in "${NEURODMC_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
if ((${#missing[@]})); then
  echo "neurodmc: installing ${#missing[@]} missing packages: ${missing[*]}" >&2
  sudo_prefix=()
  [[ $(id -u) -ne 0 ]] && sudo_prefix=(sudo)
  "${sudo_prefix[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_prefix[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi
