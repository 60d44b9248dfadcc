#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the unit tests and a subset of the physics tests (tests/CMakeLists.txt,
# icedem_physics_sanitize) with AddressSanitizer and UndefinedBehaviorSanitizer and runs
# them with clang; a report fails the run. Thrust's headers are exempt from UBSan by an
# ignorelist (tests/sanitizer-ignore.txt), which g++ has no counterpart of. OpenMP is off in this
# build: the sanitizers check the Serial backend's functors, the same functors the OpenMP and
# CUDA backends run.
#   usage: tools/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=${ICEDEM_SANITIZE_BUILD_DIR:-build-sanitize}
command -v clang++ > /dev/null || { echo "sanitize: clang++ not found (Debian: apt-get install clang)"; exit 2; }
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DICEDEM_SANITIZE=ON -DICEDEM_ENABLE_OPENMP=OFF \
  -DICEDEM_ENABLE_CUDA=OFF -DICEDEM_BUILD_EXAMPLES=OFF -DICEDEM_BUILD_BENCH=OFF -DICEDEM_INSTALL=OFF > /dev/null
cmake --build "$build" -j "$(nproc)" --target icedem_unit icedem_physics_sanitize
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$build/tests"
./icedem_unit
./icedem_physics_sanitize --duration=true | tail -3
