#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian 12 packages icedem needs, only those that are missing (run as root).
set -euo pipefail
pkgs=(cmake g++ make libeigen3-dev libboost-dev libthrust-dev doctest-dev libomp-dev gnuplot-nox clang-format clang)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
