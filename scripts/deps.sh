#!/usr/bin/env bash
# Installs the Debian packages walkcompass builds and fuzzes with (root or sudo). Does nothing when present.
set -euo pipefail
# clang + libclang-rt-14-dev: the libFuzzer targets (libFuzzer, ASan and UBSan runtimes).
# libzip-dev: zipped phyphox / Sensor Logger exports (optional at build time: without it zips are
# refused with "unzip first").
pkgs=(build-essential cmake libeigen3-dev libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
      clang libclang-rt-14-dev libzip-dev)
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -eq 0 ]] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
