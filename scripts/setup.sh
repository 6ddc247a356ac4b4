#!/usr/bin/env bash
# Installs the Debian 12 packages Meridian builds with, if any is missing.
# clang-14 and libclang-rt-14-dev build the libFuzzer harnesses (fuzz/, ./dev fuzz).
# As root it runs apt-get; otherwise it prints the exact command to run. Never downloads anything else.
set -euo pipefail
packages=(cmake g++ make pkg-config libeigen3-dev liberfa-dev libgeographiclib-dev libcli11-dev
          libtomlplusplus-dev nlohmann-json3-dev libfmt-dev libgtest-dev libbenchmark-dev
          gnuplot-nox python3-numpy pybind11-dev python3-pybind11 python3-pytest python3-matplotlib
          clang-14 libclang-rt-14-dev zlib1g-dev libfast-float-dev)
missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [[ $(id -u) -eq 0 ]]; then
  echo "setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq </dev/null
  $cmd </dev/null
else
  echo "setup: missing Debian packages: ${missing[*]}" >&2
  echo "setup: run as root:  apt-get update && $cmd" >&2
  exit 1
fi
