#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# On a GPU machine: builds level_ice_cone_cuda once per register cap of the heavy passes
# (ICEDEM_CUDA_PASS_BLOCKS, core/kernels.hpp; the builds run side by side), then runs the
# full-scale cone (bench/cases/cone_jz20_fullscale.cfg) for each and prints steps/s.
#   usage: tools/gpu-pass-blocks.sh "1 3 4" [t_end]   (CUDA_TESTS=1 also builds and runs icedem_cuda_tests)
set -uo pipefail
cd "$(dirname "$0")/.."
variants=${1:-"1 3 4"}
t_end=${2:-0.15}
out=${OUT:-out/gpu}
mkdir -p "$out"
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/variants.log"
git rev-parse --short HEAD 2>/dev/null | sed 's/^/commit /' | tee -a "$out/variants.log"
t0=$(date +%s)
for b in $variants; do
  (
    cmake -S . -B build-gpu-b$b -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 -DICEDEM_BUILD_TESTS=ON \
      -DICEDEM_BUILD_EXAMPLES=ON -DCMAKE_CUDA_FLAGS="-DICEDEM_CUDA_PASS_BLOCKS=$b" > "$out/configure-b$b.log" 2>&1
    targets=level_ice_cone_cuda
    [ -n "${CUDA_TESTS:-}" ] && [ "$b" = "${variants%% *}" ] && targets="$targets icedem_cuda_tests"
    cmake --build build-gpu-b$b -j 8 --target $targets > "$out/build-b$b.log" 2>&1 || tail -30 "$out/build-b$b.log"
  ) &
done
wait
echo "build $(( $(date +%s) - t0 )) s" | tee -a "$out/variants.log"
first=${variants%% *}
if [ -n "${CUDA_TESTS:-}" ]; then
  build-gpu-b$first/tests/cuda/icedem_cuda_tests --duration=true > "$out/cuda-tests.log" 2>&1
  echo "icedem_cuda_tests rc $?: $(grep -E '^\[doctest\] (test cases|assertions)' "$out/cuda-tests.log" | tr '\n' ' ')" | tee -a "$out/variants.log"
fi
for b in $variants; do
  build-gpu-b$b/examples/level_ice_cone_cuda --config=bench/cases/cone_jz20_fullscale.cfg t_end=$t_end \
    output_dir="$out/cone_b$b" > "$out/cone-b$b.log" 2>&1
  echo "blocks $b: rc $? $(grep -E '^done' "$out/cone-b$b.log")" | tee -a "$out/variants.log"
done
for b in $variants; do
  [ "$b" = "$first" ] && continue
  cmp -s "$out/cone_b$first/loads.csv" "$out/cone_b$b/loads.csv" && same=identical || same=DIFFERENT
  echo "loads.csv blocks $b vs $first: $same" | tee -a "$out/variants.log"
done
