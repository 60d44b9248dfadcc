#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what is missing, builds the library's tests (host backends; CUDA targets are
# compiled too when nvcc is present) and runs the whole doctest suite through ctest; then the
# unit tests and a physics subset under AddressSanitizer and UBSan (tools/sanitize.sh) and each
# fuzz target for ICEDEM_FUZZ_SECONDS (default 60; 0 skips them: tools/fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/install-deps.sh
build=${ICEDEM_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
# Serially: the OpenMP tests use every core, and oversubscribed OpenMP barriers crawl.
ctest --test-dir "$build" --output-on-failure
./tools/sanitize.sh
fuzz_seconds=${ICEDEM_FUZZ_SECONDS:-60}
if [ "$fuzz_seconds" != 0 ]; then ./tools/fuzz.sh "$fuzz_seconds"; fi
