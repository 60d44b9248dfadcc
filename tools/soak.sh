#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Kill soak: runs the small cone case under kill -9 at random moments (of fresh runs and of
# resumes, the records' rewrite included), resumes from whatever checkpoint is left until the run
# completes, and compares its loads.csv and breaks.csv with an uncut run byte for byte.
#   usage: tools/soak.sh [LEVEL_ICE_CONE] [TRIALS] [FOLDER]
# (defaults: build/examples/level_ice_cone, 10 trials, out/soak). Exits nonzero if any trial's
# records differ from the uncut run's or a run fails otherwise than by the kill.
set -uo pipefail
bin=${1:-$(dirname "$0")/../build/examples/level_ice_cone}
trials=${2:-10}
root=${3:-out/soak}
case_args="sheet_length=0.3 sheet_width=0.25 diameter=0.2 neck_diameter=0.1 gap=0.005 ramp_time=0.05 t_end=0.08
           frame_every=0"
rm -rf "$root"
mkdir -p "$root"
t0=$(date +%s.%N)
# shellcheck disable=SC2086
"$bin" $case_args output_dir="$root/uncut" > "$root/uncut.log" 2>&1
rc=$?
# Kills fall uniformly in [0.05, 1.2] x the uncut run's wall time: early ones (the build, the
# rewrite of a resume) as often as late ones, whatever the machine's speed.
span=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')
[ $rc -le 1 ] || { echo "soak: the uncut run failed (exit $rc)"; tail -5 "$root/uncut.log"; exit 2; }
kills=0
bad=0
RANDOM=${ICEDEM_SOAK_SEED:-12345}
for t in $(seq 1 "$trials"); do
  dir=$root/t$t
  resume=""
  parts=0
  while true; do
    # shellcheck disable=SC2086
    "$bin" $case_args checkpoint_every=0.01 output_dir="$dir" $resume > "$dir.log.$parts" 2>&1 &
    pid=$!
    sleep "$(awk -v s=$RANDOM -v T="$span" 'BEGIN { srand(s); printf "%.3f", T * (0.05 + rand() * 1.15) }')"
    kill -9 $pid 2> /dev/null
    wait $pid 2> /dev/null
    rc=$?
    parts=$((parts + 1))
    if [ $rc -eq 137 ]; then
      kills=$((kills + 1))
    elif [ $rc -le 1 ]; then
      break
    elif grep -q "resume = 1 with t_end" "$dir.log.$((parts - 1))"; then
      # Killed after its last checkpoint (while it summarised): the checkpoint is at t_end and
      # the records are complete; a resume is refused for want of time to run.
      break
    else
      echo "trial $t: a part exited $rc"
      tail -3 "$dir.log.$((parts - 1))"
      bad=$((bad + 1))
      continue 2
    fi
    [ -f "$dir/checkpoint.bin" ] && resume="resume=1" || resume=""
  done
  if cmp -s "$dir/loads.csv" "$root/uncut/loads.csv" && cmp -s "$dir/breaks.csv" "$root/uncut/breaks.csv"; then
    echo "trial $t: $parts parts, records identical to the uncut run"
  else
    echo "trial $t: $parts parts, records DIFFER from the uncut run"
    bad=$((bad + 1))
  fi
done
echo "soak: $trials trials, $kills kills (uncut run $span s), $bad failed"
[ $bad -eq 0 ]
