#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The full-scale cone (bench/cases/cone_jz20_fullscale.cfg) in parts of at most one device call
# each: `start` builds (and, when the call carries it, the tree of an earlier commit in
# .gpu-baseline/ as a same-card baseline of the bonded slab), runs the CUDA tests, the
# bonded-slab benchmark of each build, ncu of a few steps when NCU=1, then the cone until the
# call's time is nearly spent, saving a checkpoint in out/fullscale (kept on the machine while
# it stays warm); `resume` continues from it. Both pack the records (no checkpoint, no frames)
# into $OUT. The sheet's random packing is read from .packing-cache/ when the call carries it
# (make it here first: a run of the case with packing.cache=.packing-cache writes it).
#   usage: tools/gpu-fullscale.sh start|resume [t_end] [call_seconds]
#   baseline: git archive COMMIT CMakeLists.txt cmake include bench examples tests | tar -x -C .gpu-baseline
set -uo pipefail
cd "$(dirname "$0")/.."
phase=${1:-start}
t_end=${2:-16}
budget=${3:-585}
t0=$(date +%s)
out=${OUT:-out/gpu}
run=out/fullscale
logs=out/fullscale-logs  # packed into the tarball: only 8 files come back from $OUT
mkdir -p "$out" "$logs"
cache=""
[ -d .packing-cache ] && cache="packing.cache=.packing-cache"
log() { echo "== $*" | tee -a "$out/fullscale.log"; }
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee -a "$out/fullscale.log"
# The device copy's .git can lag its tree (seen: the session's base commit); "-dirty" flags that.
git describe --always --dirty 2>/dev/null | sed "s/^/commit /" | tee -a "$out/fullscale.log"
if [ "$phase" = start ]; then
  build() {  # build <dir> <source> <blocks> <targets...>
    local dir=$1 src=$2 b=$3; shift 3
    cmake -S "$src" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 -DICEDEM_BUILD_TESTS=ON \
      -DICEDEM_BUILD_EXAMPLES=ON -DCMAKE_CUDA_FLAGS="-DICEDEM_CUDA_PASS_BLOCKS=$b" > "$logs/configure-$(basename "$dir").log" 2>&1
    cmake --build "$dir" -j 6 --target "$@" > "$logs/build-$(basename "$dir").log" 2>&1 || tail -30 "$logs/build-$(basename "$dir").log"
  }
  build build-gpu-b3 . 3 bonded_slab_cuda level_ice_cone_cuda icedem_cuda_tests &
  [ -d .gpu-baseline ] && build "$PWD/build-gpu-base" .gpu-baseline 3 bonded_slab_cuda &
  wait
  log "build $(( $(date +%s) - t0 )) s"
  build-gpu-b3/tests/cuda/icedem_cuda_tests --duration=true > "$logs/cuda-tests.log" 2>&1
  log "icedem_cuda_tests rc $?: $(grep -E '^\[doctest\] (test cases|assertions)' "$logs/cuda-tests.log" | tr '\n' ' ')"
  for b in b3 base; do
    [ -x build-gpu-$b/bench/bonded_slab_cuda ] || continue
    log "bonded slab, build $b"
    timeout 60 build-gpu-$b/bench/bonded_slab_cuda 1000000 500 2>&1 | tee -a "$out/fullscale.log" | tail -5
  done
  if [ "${NCU:-0}" = 1 ] && command -v ncu > /dev/null; then
    log "ncu, a few full-scale steps"
    timeout 100 ncu --launch-skip 400 --launch-count 28 --section SpeedOfLight --section LaunchStats --section Occupancy \
      build-gpu-b3/examples/level_ice_cone_cuda --config=bench/cases/cone_jz20_fullscale.cfg t_end=0.3 ramp_time=0.2 \
      sample_every=0.01 $cache output_dir=out/profile > "$logs/ncu.txt" 2>&1
    grep -E "^  [A-Za-z_].*\(|Duration|DRAM Throughput|Registers Per|Achieved Occupancy" "$logs/ncu.txt" | head -120 >> "$out/fullscale.log"
  fi
  rm -rf "$run"
  extra=""
else
  [ -x build-gpu-b3/examples/level_ice_cone_cuda ] && [ -f "$run/checkpoint.bin" ] || { log "nothing to resume (a fresh machine)"; exit 3; }
  extra="resume=1"
fi
# Leave ~45 s for the set-up of the sheet (host side) and ~15 s for packing.
limit=$(( budget - ($(date +%s) - t0) - 60 ))
log "cone $phase: t_end $t_end, wall_limit $limit s"
build-gpu-b3/examples/level_ice_cone_cuda --config=bench/cases/cone_jz20_fullscale.cfg t_end=$t_end checkpoint_every=2 \
  wall_limit=$limit output_dir=$run $cache $extra > "$logs/cone-$phase.log" 2>&1
log "cone rc $?"
grep -E "spheres|resumed|^done|horizontal|ISO|window|dominant|cracks|tensile|broken|stopped" "$logs/cone-$phase.log" | tee -a "$out/fullscale.log"
tar -czf "$out/fullscale-$phase.tar.gz" --exclude=checkpoint.bin --exclude=checkpoint.bin.tmp --exclude=vtk -C out fullscale fullscale-logs
ls -la "$out" "$run"
