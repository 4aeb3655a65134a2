#!/usr/bin/env bash
# Installs the Debian packages walkcompass builds and fuzzes with (root or sudo). Does nothing when present.
set -euo pipefail
# clang + libclang-rt-14-dev: the libFuzzer targets (libFuzzer, ASan and UBSan runtimes).
# python3-*: the Python package (python/): pybind11 and setuptools to build it, numpy and pandas
# to run it, pytest and distributed (Dask) for its tests.
# libzip-dev: zipped phyphox / Sensor Logger exports (optional at build time: without it zips are
# refused with "unzip first"). pkgconf: the installed package's pkg-config test.
pkgs=(build-essential cmake libeigen3-dev libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
      clang libclang-rt-14-dev libzip-dev pkgconf
      python3-dev python3-venv python3-pip python3-setuptools pybind11-dev python3-pybind11
      python3-numpy python3-pandas python3-pytest python3-distributed)
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -eq 0 ]] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
# The report's browser test (tests/report): chromium.
bash "$(dirname "$0")/deps-browser.sh"
