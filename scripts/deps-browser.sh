#!/usr/bin/env bash
# Installs what the report's browser test needs (tests/report: label "report"): Debian's
# chromium for the headless screenshot and python3 for checking it. Does nothing when present.
set -euo pipefail
pkgs=(chromium python3)
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -eq 0 ]] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
