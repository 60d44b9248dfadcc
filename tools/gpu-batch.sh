#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# On a GPU machine: builds the CUDA programs for sm_90 once, then runs the named jobs in order,
# each under its own time limit, logging to $OUT (or out/gpu) and packing every output folder
# into one results.tar.gz. A job that runs out of time is cut off, the next one still runs.
#   usage: tools/gpu-batch.sh JOB[:SECONDS] ...
# Jobs (TARGETS=... builds only those): cone-full (JZ20-2-like case, bench/cases/cone_jz20_fullscale.cfg, t_end from $CONE_T),
#       cone-model-default, cone-model-calibrated, cone-model-calibrated-fine (half dt),
#       cone-study (examples/cone_parameter_study on bench/cases/cone_study.cfg; cone-study-rest: the
#       cases h = 0.15 m at 1.4 m/s and h = 0.2 m, when the first call ran out of time),
#       profile (ncu per-kernel times of a few full-scale steps),
#       study-compression, study-bending (size-effect study, the docs' D/L lists), slab,
#       cuda-tests (CUDA backend against the Serial oracle; needs icedem_cuda_tests in TARGETS),
#       cuda-physics (every physics test body on the Cuda backend; needs icedem_cuda_physics in TARGETS),
#       cone-window-SEED (bench/cases/cone_model_window.cfg, packing seed SEED), cone-full-SEED
#       (bench/cases/cone_jz20_fullscale.cfg, packing read from .packing-cache/ when carried): both
#       stop at a checkpoint before their limit and continue from it when run again on the machine,
#       cone-study-hH (the study's thickness H alone, into cone_study_hH), ship-default
#       (ship_level_ice_cuda on its defaults), ship-study (ship_level_ice_study_cuda on its defaults),
#       ship-broken-default (ship_broken_ice_cuda on its defaults),
#       ship-full (bench/cases/ship_xuelong_fullscale.cfg, packing from .packing-cache, continued
#       from its checkpoint like cone-full-SEED).
# PREBUILT=1 uses the programs already in build-gpu (see below) instead of building them.
# DEADLINE=S cuts every job's limit to end S s after the script's start (a device call's length).
# PARALLEL=1 runs the jobs at once, each logging to its own file (small cases leave most of the
# GPU idle; with MPS, when the machine has it, their kernels overlap).
set -uo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out/gpu}
# Run folders stay outside $OUT (only 8 files come back from a device call): one tarball of them does.
runs=out/gpu-runs
mkdir -p "$out" "$runs"
build=build-gpu
log() { echo "== $*" | tee -a "$out/batch.log"; }
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee -a "$out/batch.log"
# The device copy's .git can lag its tree (seen: the session's base commit); "-dirty" flags that.
git describe --always --dirty 2>/dev/null | sed "s/^/commit /" | tee -a "$out/batch.log"
targets=${TARGETS:-"level_ice_cone_cuda size_effect_study_cuda bonded_slab_cuda"}
t0=$(date +%s)
# PREBUILT=1: the programs were built for sm_90 elsewhere (the CI host has nvcc) and carried in
# $build, so a short device call spends nothing on compiling; missing ones are still built.
prebuilt() {
  local t b
  for t in $targets; do
    b=$(find $build -name "$t" -type f -perm -u+x 2> /dev/null | head -1)
    # Built against another machine's libraries: each must be found here (libcudart, libstdc++).
    [ -n "$b" ] && ! ldd "$b" | grep -q "not found" || return 1
  done
}
if [ "${PREBUILT:-0}" = 1 ] && prebuilt; then
  log "prebuilt: $targets"
else
  cmake -S . -B $build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 -DICEDEM_BUILD_TESTS=ON \
    -DICEDEM_BUILD_EXAMPLES=ON > "$out/configure.log" 2>&1
  cmake --build $build -j "$(nproc)" --target $targets > "$out/build.log" 2>&1 || { tail -40 "$out/build.log"; exit 1; }
fi
if [ -z "${TARGETS:-}" ] && [ -f examples/cone_parameter_study/main_cuda.cu ]; then
  cmake --build $build -j "$(nproc)" --target cone_parameter_study_cuda >> "$out/build.log" 2>&1 || log "cone_parameter_study_cuda did not build"
fi
log "build $(( $(date +%s) - t0 )) s: $targets"
ex=$build/examples
cone_t=${CONE_T:-0.6}  # with the 0.5 s ramp from 5 mm, contact at 0.1 s

if [ "${PARALLEL:-0}" = 1 ] && command -v nvidia-cuda-mps-control > /dev/null; then
  nvidia-cuda-mps-control -d 2> /dev/null && log "MPS daemon started" || log "MPS not started"
fi

# A run folder with a checkpoint (an earlier call on this machine, stopped at its wall_limit)
# is continued.
resume() { [ -f "$runs/$1/checkpoint.bin" ] && echo resume=1; }
run_job() {
  local spec=$1 job limit s
  job=${spec%%:*}
  limit=${spec#*:}; [ "$limit" = "$spec" ] && limit=600
  # DEADLINE (s after the script's start): no job runs past it, whatever the build took.
  [ -n "${DEADLINE:-}" ] && limit=$(( limit < DEADLINE - ($(date +%s) - t0) ? limit : DEADLINE - ($(date +%s) - t0) ))
  log "$job (limit $limit s)"
  s=$(date +%s)
  case $job in
    cone-window-*) timeout "$limit" $ex/level_ice_cone_cuda --config=bench/cases/cone_model_window.cfg \
                 packing.seed=${job#cone-window-} wall_limit=$(( limit - 40 )) output_dir=$runs/$job $(resume $job) ;;
    cone-full-*) timeout "$limit" $ex/level_ice_cone_cuda --config=bench/cases/cone_jz20_fullscale.cfg \
                 packing.seed=${job#cone-full-} wall_limit=$(( limit - 40 )) checkpoint_every=2 \
                 packing.cache=.packing-cache output_dir=$runs/$job $(resume $job) ;;
    cone-study-h*) timeout "$limit" $ex/cone_parameter_study_cuda --config=bench/cases/cone_study.cfg \
                 thicknesses=${job#cone-study-h} output_dir=$runs/cone_study_h${job#cone-study-h} ;;
    cone-full) timeout "$limit" $ex/level_ice_cone_cuda --config=bench/cases/cone_jz20_fullscale.cfg t_end=$cone_t \
                 output_dir=$runs/cone_full ;;
    cone-model-default) timeout "$limit" $ex/level_ice_cone_cuda frame_every=0 output_dir=$runs/cone_model_default ;;
    cone-model-calibrated) timeout "$limit" $ex/level_ice_cone_cuda --config=bench/cases/cone_model_calibrated.cfg \
                 output_dir=$runs/cone_model_calibrated ;;
    cone-model-calibrated-fine) timeout "$limit" $ex/level_ice_cone_cuda --config=bench/cases/cone_model_calibrated.cfg \
                 dt_safety=0.2 output_dir=$runs/cone_model_calibrated_fine ;;
    cone-model-calibrated-small) timeout "$limit" $ex/level_ice_cone_cuda --config=bench/cases/cone_model_calibrated.cfg \
                 sheet_length=1.2 sheet_width=1.0 t_end=2 output_dir=$runs/cone_model_calibrated_small ;;
    cone-study-rest) timeout "$limit" $ex/cone_parameter_study_cuda --config=bench/cases/cone_study.cfg thicknesses=0.15 \
                 speeds=1.4 output_dir=$runs/cone_study_h0.15_v1.4
             timeout "$limit" $ex/cone_parameter_study_cuda --config=bench/cases/cone_study.cfg thicknesses=0.2 \
                 output_dir=$runs/cone_study_h0.2 ;;
    cone-study) timeout "$limit" $ex/cone_parameter_study_cuda --config=bench/cases/cone_study.cfg output_dir=$runs/cone_study ;;
    profile) timeout "$limit" ncu --launch-skip 400 --launch-count 28 --section SpeedOfLight --section LaunchStats \
                 --section Occupancy $ex/level_ice_cone_cuda --config=bench/cases/cone_jz20_fullscale.cfg t_end=0.3 ramp_time=0.2 \
                 sample_every=0.01 output_dir=$runs/profile > "$out/ncu.txt" 2>&1
             grep -E "^  [A-Za-z_].*\(|Duration|DRAM Throughput|Memory Throughput|Registers Per|Achieved Occupancy" "$out/ncu.txt" | head -150 ;;
    study-compression) timeout "$limit" $ex/size_effect_study_cuda compression_d_over_l=0.25,0.2,0.1666666667,0.125,0.1 \
                 bending_specimens=none output_dir=$runs/study_compression ;;
    study-bending) timeout "$limit" $ex/size_effect_study_cuda compression_specimens=none \
                 bending_d_over_l=0.3333333333,0.25,0.2,0.1666666667,0.125 output_dir=$runs/study_bending ;;
    ship-full) timeout "$limit" $ex/ship_level_ice_cuda --config=bench/cases/ship_xuelong_fullscale.cfg \
                 packing.cache=.packing-cache wall_limit=$(( limit - 40 )) checkpoint_every=2 output_dir=$runs/$job \
                 $(resume $job) ;;
    ship-default) timeout "$limit" $ex/ship_level_ice_cuda output_dir=$runs/ship_default ;;
    ship-broken-default) timeout "$limit" $ex/ship_broken_ice_cuda output_dir=$runs/ship_broken_default ;;
    ship-study) timeout "$limit" $ex/ship_level_ice_study_cuda output_dir=$runs/ship_study ;;
    cuda-tests) timeout "$limit" $build/tests/cuda/icedem_cuda_tests --duration=true | tail -25 ;;
    cuda-physics) timeout "$limit" $build/tests/cuda/icedem_cuda_physics --duration=true > "$runs/cuda-physics.txt" 2>&1;
                  grep -E "^\[doctest\]|ERROR|FAILED|TEST CASE" "$runs/cuda-physics.txt" | tail -60 ;;
    slab) timeout "$limit" $build/bench/bonded_slab_cuda 10000000 100 ;;
    *) echo "unknown job $job" ;;
  esac
  log "$job: rc $? in $(( $(date +%s) - s )) s"
}
pack() { tar -czf "$out/results.tar.gz" -C out gpu-runs --exclude='*.vtu' --exclude='*.vtp' --exclude='checkpoint.bin*' 2>/dev/null; }

for spec in "$@"; do
  if [ "${PARALLEL:-0}" = 1 ]; then
    run_job "$spec" > "$runs/${spec%%:*}.log" 2>&1 &
  else
    run_job "$spec"
    pack  # after every job: a call cut off at its limit still brings back what finished
  fi
done
wait
pack
ls -la "$out"
