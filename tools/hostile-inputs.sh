#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Hostile-input sweep (issue 15): runs the scenario programs on bad and hostile inputs, sorted
# into the issue's classes, and counts per class how many were refused clearly, crashed or were
# silently accepted.
#   usage: tools/hostile-inputs.sh [BUILD_DIR] [OUT_DIR]
# (defaults: build, out/hostile). Builds the programs (Release, -j1) where BUILD_DIR has none.
# Writes OUT_DIR/cases.tsv (a line per case: class, label, outcome, exit code, seconds, the
# first line of its message, how it was judged) and OUT_DIR/summary.md (a table per class and
# every case not refused clearly); each case's folder OUT_DIR/cases/NNNN holds its log and files.
# ICEDEM_HOSTILE_ONLY=REGEX runs only the cases whose class:label matches (awk's ERE), and
# ICEDEM_HOSTILE_SOAK=0 skips the kill soak. Exits 1 if any case crashed, was silently accepted
# or was refused without naming what is wrong.
#
# A case is a class, a label, a time limit (s), an expectation, a pattern (grep -E) and a bash
# command run in its own folder $W (its runs write to $W/run). Outcomes:
#   refused clearly: exit 2 with the pattern in its "error:" line (the key, the file or the cause); for
#     expectation "any" (an input to be handled rather than refused: a damped contact that
#     shortens the step, a stale checkpoint removed) exit 0-2 with the pattern and sound records;
#     a case still running at its limit counts here only if it printed the pattern (a warning);
#   refused, message not naming it: exit 2 without the pattern;
#   crashed: killed by a signal, an exit code above 2, a sanitizer or std::terminate message;
#   silently accepted: exit 0 or 1 without the pattern, still running at its limit without the
#     pattern, or records that are wrong (NaN or inf, a blown-up kinetic energy, a hole in the
#     time axis, an empty summary.txt: tools/hostile-inputs.py records).
# The cases' commands are single-quoted on purpose (they expand in the case's own bash), and the
# programs' argument lists are split on purpose.
# shellcheck disable=SC2016,SC2086
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath -m "${1:-$here/build}")
out=$(realpath -m "${2:-out/hostile}")
only=${ICEDEM_HOSTILE_ONLY:-}
py=$here/tools/hostile-inputs.py

programs=(level_ice_cone ship_level_ice ship_broken_ice broken_ice_cone)
present=()
for p in "${programs[@]}"; do [ -f "$here/examples/$p/main.cpp" ] && present+=("$p"); done
missing=0
for p in "${present[@]}"; do [ -x "$build/examples/$p" ] || missing=1; done
if [ $missing = 1 ]; then
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" -j1 --target "${present[@]}"
fi

rm -rf "$out"
mkdir -p "$out/cases" "$out/fixtures"
# Exported for the cases' commands, which run in a bash of their own.
export CONE=$build/examples/level_ice_cone SHIP=$build/examples/ship_level_ice
export SBROKEN=$build/examples/ship_broken_ice BCONE=$build/examples/broken_ice_cone
export PY=$py FIX=$out/fixtures
# The small cases: an input accepted by mistake finishes in seconds.
export CONE_S="sheet_length=0.2 sheet_width=0.2 t_end=0.05 diameter=0.1 neck_diameter=0.06 ramp_time=0.05 frame_every=0"
# tools/soak.sh's case: bonds break by t = 0.08 s (a checkpoint with broken bonds to corrupt).
export CONE_K="sheet_length=0.3 sheet_width=0.25 diameter=0.2 neck_diameter=0.1 gap=0.005 ramp_time=0.05 frame_every=0"
export SHIP_S="thickness=0.11 field_length=0.4 field_width=0.5 hull.length=1 hull.beam=0.2 hull.draft=0.1 hull.depth=0.2
  hull.bow_length=0.2 hull.parallel_length=0.5 hull.bow_segments=6 gap=0.02 ramp_time=0.05 t_end=0.1"
export SBROKEN_S="field_length=0.5 field_width=0.4 hull.length=1 hull.beam=0.2 hull.draft=0.1 hull.depth=0.2
  hull.bow_length=0.2 hull.parallel_length=0.5 hull.bow_segments=6 gap=0.02 ramp_time=0.05 t_end=0.52"
export BCONE_S="field_length=0.5 field_width=0.3 floe_size=0.15 diameter=0.2 neck_diameter=0.1 gap=0.01 t_end=0.1"
# Oversubscribed OpenMP barriers crawl on a busy 2-core host (tests/CMakeLists.txt does the same).
export OMP_WAIT_POLICY=passive

# Set-ups the commands share.
# from_base NAME: $W/run becomes a copy of fixture NAME (a finished run with its checkpoint).
from_base() { cp -r "$FIX/$1" "$W/run"; }
# ckpt EDIT...: the base cone checkpoint, edited (tools/hostile-inputs.py ckpt), as $W/run's.
ckpt() { from_base cone && python3 "$PY" ckpt "$FIX/cone/checkpoint.bin" "$W/run/checkpoint.bin" "$@"; }
# resume_cone: continues $W/run past the base checkpoint (t = 0.08 s).
resume_cone() { $CONE $CONE_K t_end=0.1 resume=1 output_dir="$W/run" "$@"; }
export -f from_base ckpt resume_cone

# A progress line whose projected wall time is a minute or more (io/progress.hpp's H:MM:SS), or
# beyond its range ("?"): a run that says how long it will take, beyond these cases' limits.
ETA_RE='left ~ ([1-9][0-9]*:[0-9]{2}|0:([1-9][0-9]|0[1-9])):[0-9]{2}|left ~ \?'
table=$out/table.tsv
: > "$table"
# c CLASS LABEL LIMIT EXPECT PATTERN COMMAND: one case (EXPECT: refuse or any, see above).
# A command written over several lines becomes one (the table has a line per case).
c() { printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" "$5" "${6//$'\n'/ }" >> "$table"; }

# ---- fixtures: files the cases read (the runs whose checkpoints they corrupt or continue are
# made below, once the cases to run are known)
mkfifo "$FIX/fifo"
python3 "$py" stl "$FIX" good huge open inward nan millimetres degenerate empty solid-only garbled binary-count binary-random

# ---- blow-ups: a run that goes wrong must say so (the run guard) or not go wrong
c blow-up "ice_restitution=1e-4, 0.2 m sheet" 60 any "run guard|damping ratio [0-9.]+ from its restitution" \
  '$CONE $CONE_S ice_restitution=1e-4 t_end=0.2 output_dir=$W/run'
c blow-up "ice_restitution=1e-4, soak sheet" 60 any "run guard|damping ratio [0-9.]+ from its restitution" \
  '$CONE $CONE_K ice_restitution=1e-4 t_end=0.1 output_dir=$W/run'
c blow-up "ship ice_restitution=1e-4" 60 any "run guard|damping ratio [0-9.]+ from its restitution" \
  '$SHIP $SHIP_S ice_restitution=1e-4 output_dir=$W/run'
c blow-up "drag_coefficient=1e308" 30 refuse "drag_coefficient.*out of range" \
  '$CONE $CONE_S drag_coefficient=1e308 t_end=0.2 output_dir=$W/run'
c blow-up "ship drag_coefficient=1e308" 30 refuse "drag_coefficient.*out of range" \
  '$SHIP $SHIP_S drag_coefficient=1e308 t_end=0.3 output_dir=$W/run'
c blow-up "broken ice drag_coefficient=1e308" 30 refuse "drag_coefficient.*out of range" \
  '$BCONE $BCONE_S drag_coefficient=1e308 output_dir=$W/run'
c blow-up "sponge_rate=1e300" 30 any "run guard|sponge.rate" \
  '$CONE $CONE_S sponge_width=0.05 sponge_rate=1e300 t_end=0.2 output_dir=$W/run'
c blow-up "dt = 3 x critical" 30 any "run guard|dt = 0.00012 s is above the critical" \
  '$CONE $CONE_S dt=0.00012 t_end=0.2 output_dir=$W/run'
c blow-up "ship dt = 3 x critical" 30 any "run guard|dt = 0.00012 s is above the critical" \
  '$SHIP $SHIP_S dt=0.00012 output_dir=$W/run'
c blow-up "broken ice dt = 4 x critical" 30 any "run guard|dt = 0.0006 s is above the critical" \
  '$BCONE $BCONE_S dt=0.0006 output_dir=$W/run'
c blow-up "broken ice contact_stiffness=1e12" 30 any "run guard|contact_stiffness|$ETA_RE" \
  '$BCONE $BCONE_S contact_stiffness=1e12 output_dir=$W/run'
c blow-up "water_density=1e300" 30 any "run guard|water_density" \
  '$CONE $CONE_S water_density=1e300 t_end=0.2 output_dir=$W/run'

# ---- stale and foreign checkpoints: never continued under another run's records or parameters
c stale "fresh run B beside run A's checkpoint" 30 any "removed .*checkpoint\.bin of an earlier run" \
  'from_base cone && $CONE $CONE_K drift_speed=0.6 t_end=0.05 output_dir=$W/run'
c stale "resume of run B after a fresh B in A's folder" 30 refuse "checkpoint\.bin does not exist" \
  'from_base cone && $CONE $CONE_K drift_speed=0.6 t_end=0.05 output_dir=$W/run > $W/setup.log 2>&1;
   $CONE $CONE_K drift_speed=0.6 t_end=0.1 resume=1 output_dir=$W/run'
c stale "resume with another drift_speed" 30 refuse "drift_speed \(0\.5 -> 0\.6\)" 'from_base cone && resume_cone drift_speed=0.6'
c stale "resume with another ramp_time" 30 refuse "ramp_time \(0\.05 -> 0\.04\)" 'from_base cone && resume_cone ramp_time=0.04'
c stale "resume with another sample_every" 30 refuse "sample_every" 'from_base cone && resume_cone sample_every=0.002'
c stale "resume with another structure_friction" 30 refuse "structure_friction" \
  'from_base cone && resume_cone structure_friction=0.2'
c stale "resume with another bond_modulus" 30 refuse "bond_modulus" 'from_base cone && resume_cone bond_modulus=1.3e8'
c stale "resume with another packing.seed" 30 refuse "packing\.seed" 'from_base cone && resume_cone packing.seed=2'
c stale "resume with another sheet_width (another model)" 30 refuse "sheet_width" \
  'from_base cone && resume_cone sheet_width=0.3'
c stale "resume with another dt_safety" 30 refuse "dt_safety" 'from_base cone && resume_cone dt_safety=0.3'
c stale "resume, params.cfg edited to the new drift_speed" 30 refuse "checkpoint\.bin.*drift_speed" \
  'from_base cone && sed -i "s/^drift_speed = 0.5$/drift_speed = 0.6/" $W/run/params.cfg && resume_cone drift_speed=0.6'
c stale "resume, params.cfg removed, another drift_speed" 30 refuse "drift_speed|params\.cfg" \
  'from_base cone && rm $W/run/params.cfg && resume_cone drift_speed=0.6'
c stale "resume, params.cfg empty" 30 refuse "params\.cfg" 'from_base cone && : > $W/run/params.cfg && resume_cone'
c stale "resume, params.cfg a folder" 30 refuse "params\.cfg" \
  'from_base cone && rm $W/run/params.cfg && mkdir $W/run/params.cfg && resume_cone'
c stale "resume, params.cfg a FIFO" 20 refuse "params\.cfg" \
  'from_base cone && rm $W/run/params.cfg && mkfifo $W/run/params.cfg && resume_cone'
c stale "shorter second run resumed (t_end below the checkpoint)" 30 refuse "t_end" \
  'from_base cone && $CONE $CONE_K t_end=0.05 resume=1 output_dir=$W/run'
c stale "shorter fresh run, A's checkpoint copied back, resumed" 30 refuse "loads\.csv" \
  'from_base cone && $CONE $CONE_K t_end=0.05 output_dir=$W/run > $W/setup.log 2>&1;
   cp $FIX/cone/checkpoint.bin $W/run/ && resume_cone'
c stale "resume, loads.csv cut to its header" 30 refuse "loads\.csv" \
  'from_base cone && head -1 $FIX/cone/loads.csv > $W/run/loads.csv && resume_cone'
c stale "resume, loads.csv cut to half" 30 refuse "loads\.csv" \
  'from_base cone && head -40 $FIX/cone/loads.csv > $W/run/loads.csv && resume_cone'
c stale "resume, loads.csv removed" 30 refuse "loads\.csv" 'from_base cone && rm $W/run/loads.csv && resume_cone'
c stale "resume, breaks.csv removed" 30 refuse "breaks\.csv" 'from_base cone && rm $W/run/breaks.csv && resume_cone'
c stale "resume, breaks.csv cut to half" 30 refuse "breaks\.csv" \
  'from_base cone && head -60 $FIX/cone/breaks.csv > $W/run/breaks.csv && resume_cone'
c stale "resume, loads.csv a folder" 30 refuse "loads\.csv" \
  'from_base cone && rm $W/run/loads.csv && mkdir $W/run/loads.csv && resume_cone'
c stale "resume, loads.csv with a garbage row" 30 refuse "loads\.csv" \
  'from_base cone && sed -i "5s/.*/garbage,row/" $W/run/loads.csv && resume_cone'
c stale "resume in an empty folder" 30 refuse "checkpoint\.bin does not exist" \
  'mkdir $W/run && $CONE $CONE_K t_end=0.1 resume=1 output_dir=$W/run'
c stale "resume with frame_every > 0" 30 refuse "frame_every" 'from_base cone && resume_cone frame_every=0.01'
c stale "the ship's checkpoint in the cone's folder" 30 refuse "checkpoint\.bin" \
  'from_base cone && cp $FIX/ship/checkpoint.bin $W/run/ && resume_cone'
c stale "the cone's checkpoint in the ship's folder" 30 refuse "checkpoint\.bin" \
  'from_base ship && cp $FIX/cone/checkpoint.bin $W/run/ && $SHIP $SHIP_S t_end=0.12 resume=1 output_dir=$W/run'
c stale "another cone run's checkpoint (smaller sheet)" 30 refuse "checkpoint\.bin" \
  'from_base cone && cp $FIX/cone_small/checkpoint.bin $W/run/ && resume_cone'
c stale "ship resume with another speed" 30 refuse "speed \(0\.5 -> 0\.6\)" \
  'from_base ship && $SHIP $SHIP_S t_end=0.12 speed=0.6 resume=1 output_dir=$W/run'
c stale "ship resume with another ramp_time" 30 refuse "ramp_time" \
  'from_base ship && $SHIP $SHIP_S t_end=0.12 ramp_time=0.06 resume=1 output_dir=$W/run'
c stale "ship fresh run beside an earlier checkpoint" 30 any "removed .*checkpoint\.bin of an earlier run" \
  'from_base ship && $SHIP $SHIP_S speed=0.6 output_dir=$W/run'
c stale "ship resume, resistance.csv cut to its header" 30 refuse "resistance\.csv" \
  'from_base ship && head -1 $FIX/ship/resistance.csv > $W/run/resistance.csv &&
   $SHIP $SHIP_S t_end=0.12 resume=1 output_dir=$W/run'

# ---- checkpoint contents: every damaged or edited checkpoint refused, naming the file
c contents "one bit flipped in the positions" 30 refuse "checkpoint\.bin is damaged: its checksum" 'ckpt --raw flip:x:1000 && resume_cone'
c contents "one bit flipped in the step" 30 refuse "checkpoint\.bin is damaged: its checksum" 'ckpt --raw flip:step:0 && resume_cone'
c contents "one bit flipped in the stored checksum" 30 refuse "checkpoint\.bin is damaged: its checksum" 'ckpt --raw flip:@:-1 && resume_cone'
c contents "one bit flipped in the parameters" 30 refuse "checkpoint\.bin is damaged: its checksum" 'ckpt --raw flip:run:100 && resume_cone'
c contents "truncated by 5 bytes" 30 refuse "checkpoint\.bin is truncated" 'ckpt cut:-5 && resume_cone'
c contents "truncated to half" 30 refuse "checkpoint\.bin is truncated" 'ckpt cut:100000 && resume_cone'
c contents "truncated to 10 bytes" 30 refuse "checkpoint\.bin" 'ckpt cut:10 && resume_cone'
c contents "empty file" 30 refuse "checkpoint\.bin" 'from_base cone && : > $W/run/checkpoint.bin && resume_cone'
c contents "a folder" 30 refuse "checkpoint\.bin" \
  'from_base cone && rm $W/run/checkpoint.bin && mkdir $W/run/checkpoint.bin && resume_cone'
c contents "a FIFO" 20 refuse "checkpoint\.bin" \
  'from_base cone && rm $W/run/checkpoint.bin && mkfifo $W/run/checkpoint.bin && resume_cone'
c contents "a link to /dev/zero" 20 refuse "checkpoint\.bin" \
  'from_base cone && ln -sf /dev/zero $W/run/checkpoint.bin && resume_cone'
c contents "a link to /dev/urandom" 20 refuse "checkpoint\.bin" \
  'from_base cone && ln -sf /dev/urandom $W/run/checkpoint.bin && resume_cone'
c contents "a dangling link" 20 refuse "checkpoint\.bin" \
  'from_base cone && ln -sf $W/nowhere $W/run/checkpoint.bin && resume_cone'
c contents "random bytes" 30 refuse "checkpoint\.bin" \
  'from_base cone && python3 $PY noise 211389 1 $W/run/checkpoint.bin && resume_cone'
c contents "another magic (resealed)" 30 refuse "checkpoint\.bin is not an icedem archive" 'ckpt set:@:0:\<B:0x41 && resume_cone'
c contents "another format version" 30 refuse "checkpoint\.bin: archive version 3" 'ckpt set:@:16:\<I:3 && resume_cone'
c contents "step + 1 (resealed)" 30 refuse "checkpoint\.bin is damaged: its time .* is not its step" 'ckpt set:step:0:\<Q:old+1 && resume_cone'
c contents "step - 1000 (resealed)" 30 refuse "checkpoint\.bin is damaged" 'ckpt set:step:0:\<Q:old-1000 && resume_cone'
c contents "step 2^40 (resealed)" 30 refuse "checkpoint\.bin is damaged: its step" 'ckpt set:step:0:\<Q:1\<\<40 && resume_cone'
c contents "step 0 (resealed)" 30 refuse "checkpoint\.bin is damaged" 'ckpt set:step:0:\<Q:0 && resume_cone'
c contents "time x 1.5 (resealed)" 30 refuse "checkpoint\.bin is damaged: its time" 'ckpt set:time:0:\<d:old*1.5 && resume_cone'
c contents "negative time (resealed)" 30 refuse "checkpoint\.bin is damaged: its time .* negative" 'ckpt set:time:0:\<d:-old && resume_cone'
c contents "NaN time (resealed)" 30 refuse "checkpoint\.bin is damaged: its time" 'ckpt set:time:0:\<d:nan && resume_cone'
c contents "NaN position of element 7 (resealed)" 30 refuse "checkpoint\.bin is damaged: the position of element 7" \
  'ckpt set:x:176:\<d:nan && resume_cone'
c contents "inf velocity of element 3 (resealed)" 30 refuse "checkpoint\.bin is damaged: the velocity of element 3" \
  'ckpt set:v:72:\<d:inf && resume_cone'
c contents "NaN spin of element 0 (resealed)" 30 refuse "checkpoint\.bin is damaged: the angular velocity" \
  'ckpt set:w:0:\<d:nan && resume_cone'
c contents "NaN force of element 0 (resealed)" 30 refuse "checkpoint\.bin is damaged: the force" \
  'ckpt set:f:0:\<d:nan && resume_cone'
c contents "NaN reference position (resealed)" 30 refuse "checkpoint\.bin is damaged: the reference position" \
  'ckpt set:x_ref:0:\<d:nan && resume_cone'
c contents "position 1e300 (resealed)" 30 refuse "checkpoint\.bin|run guard" 'ckpt set:x:0:\<d:1e300 && resume_cone'
c contents "NaN water current (resealed)" 30 refuse "checkpoint\.bin is damaged: its water current" \
  'ckpt set:current:0:\<d:nan && resume_cone'
c contents "viscous band scale 0 (resealed)" 30 refuse "checkpoint\.bin is damaged: its viscous band" \
  'ckpt set:boundary_scale:0:\<d:0 && resume_cone'
c contents "NaN bond force (resealed)" 30 refuse "checkpoint\.bin is damaged: the force of bond" \
  'ckpt set:bond_force:0:\<d:nan && resume_cone'
c contents "NaN bond state (resealed)" 30 refuse "checkpoint\.bin" 'ckpt set:bond_state:0:\<d:nan && resume_cone'
c contents "NaN bond history (resealed)" 30 refuse "checkpoint\.bin" \
  'ckpt set:bond_history:0:\<d:nan && resume_cone'
c contents "NaN pair history (resealed)" 30 refuse "checkpoint\.bin" \
  'ckpt set:pair_history:0:\<d:nan && resume_cone'
c contents "NaN wall history (resealed)" 30 refuse "checkpoint\.bin" \
  'ckpt set:wall_history:0:\<d:nan && resume_cone'
c contents "a broken bond healed (break step cleared, resealed)" 30 refuse "checkpoint\.bin is damaged: bond [0-9]+ is broken without a break step" \
  'ckpt heal && resume_cone'
c contents "an intact bond with a break step (resealed)" 30 refuse "checkpoint\.bin is damaged: bond 0" \
  'ckpt set:break_step:0:\<I:5 && resume_cone'
c contents "a break step after the checkpoint's step (resealed)" 30 refuse "checkpoint\.bin is damaged: bond" \
  'ckpt heal set:break_step:0:\<I:4000000000 && resume_cone'
c contents "element flags 0xff (resealed)" 30 refuse "checkpoint\.bin is damaged: element 0 has flags" 'ckpt set:flags:0:\<B:0xff && resume_cone'
c contents "a pair naming element 10^9 (resealed)" 30 refuse "checkpoint\.bin is damaged: pair 0" 'ckpt set:pair_i:0:\<I:1000000000 && resume_cone'
c contents "a wall contact naming triangle 10^9 (resealed)" 30 refuse "checkpoint\.bin is damaged: wall contact 0" \
  'ckpt set:wall_triangle:0:\<I:1000000000 && resume_cone'
c contents "pair rows out of order (resealed)" 30 refuse "checkpoint\.bin is damaged" 'ckpt set:pair_offset:4:\<I:1000000 && resume_cone'
c contents "a record renamed (resealed)" 30 refuse "checkpoint\.bin: record" 'ckpt set:@:24:\<B:0x5a && resume_cone'
c contents "a record name 4 GB long (resealed)" 30 refuse "checkpoint\.bin is truncated" 'ckpt meta:step:namelen:0xffffffff && resume_cone'
c contents "a record count of 2^60 (resealed)" 30 refuse "checkpoint\.bin" 'ckpt meta:pair_i:count:1\<\<60 && resume_cone'
c contents "a record count of 2^64 - 1 (resealed)" 30 refuse "checkpoint\.bin" 'ckpt meta:wall_triangle:count:18446744073709551615 && resume_cone'
c contents "an element size of 0 (resealed)" 30 refuse "checkpoint\.bin" 'ckpt meta:x:size:0 && resume_cone'
c contents "8 bytes appended before the trailer (resealed)" 30 refuse "checkpoint\.bin: 8 bytes of records after" \
  'ckpt pad:8 && resume_cone'
c contents "ship: one bit flipped" 30 refuse "checkpoint\.bin is damaged: its checksum" \
  'from_base ship && python3 $PY ckpt $FIX/ship/checkpoint.bin $W/run/checkpoint.bin --raw flip:x:100 &&
   $SHIP $SHIP_S t_end=0.12 resume=1 output_dir=$W/run'
c contents "ship: NaN position (resealed)" 30 refuse "checkpoint\.bin is damaged: the position" \
  "from_base ship && python3 \$PY ckpt \$FIX/ship/checkpoint.bin \$W/run/checkpoint.bin set:x:0:\\<d:nan &&
   \$SHIP \$SHIP_S t_end=0.12 resume=1 output_dir=\$W/run"

# ---- validation before work (the default, full-size sheet: a check made after its build or its
# run would pass the time limit)
c validation "structure_friction=0.6 (ISO 19906)" 20 refuse "structure_friction" '$CONE structure_friction=0.6 output_dir=$W/run'
c validation "cone_angle=85 (ISO 19906)" 20 refuse "cone_angle" '$CONE cone_angle=85 output_dir=$W/run'
c validation "cone_angle=89.9" 20 refuse "cone_angle" '$CONE cone_angle=89.9 output_dir=$W/run'
c validation "cone_angle=0.01" 20 refuse "cone_angle" '$CONE cone_angle=0.01 output_dir=$W/run'
c validation "structure_friction=10" 20 refuse "structure_friction" '$CONE structure_friction=10 output_dir=$W/run'
c validation "dt=1e-300" 20 refuse "dt = 1e-300" '$CONE dt=1e-300 output_dir=$W/run'
c validation "dt=1e-12" 20 refuse "dt = 1e-12" '$CONE dt=1e-12 output_dir=$W/run'
c validation "dt=1e-9 (1e-4 of the critical step)" 60 refuse "dt = 1e-09" '$CONE $CONE_S dt=1e-9 output_dir=$W/run'
c validation "sample_every = t_end" 20 refuse "sample_every" '$CONE sample_every=2 output_dir=$W/run'
c validation "sample_every > t_end" 20 refuse "sample_every" '$CONE sample_every=3 output_dir=$W/run'
c validation "frame_every > t_end" 20 refuse "frame_every" '$CONE frame_every=3 output_dir=$W/run'
c validation "bond_modulus=1e20" 30 refuse "bond_modulus|$ETA_RE" \
  '$CONE $CONE_S bond_modulus=1e20 output_dir=$W/run'
c validation "sheet_width=1e6" 20 refuse "sheet_width|memory" '$CONE sheet_width=1e6 output_dir=$W/run'
c validation "sheet_length=1e6" 20 refuse "sheet_length|memory" '$CONE sheet_length=1e6 output_dir=$W/run'
c validation "radius=1e-4" 20 refuse "radius|memory" '$CONE radius=1e-4 output_dir=$W/run'
c validation "sheet_width=1e300" 20 refuse "sheet_width|memory" '$CONE sheet_width=1e300 sheet_length=1e300 output_dir=$W/run'
c validation "sheet narrower than the cone" 20 refuse "sheet_width" '$CONE sheet_width=0.3 output_dir=$W/run'
c validation "neck_diameter above diameter" 20 refuse "neck_diameter" '$CONE neck_diameter=0.6 output_dir=$W/run'
c validation "t_end too short to reach the cone" 20 refuse "does not reach the structure" \
  '$CONE t_end=0.01 frame_every=0 output_dir=$W/run'
c validation "gap=1e6" 20 refuse "gap" '$CONE gap=1e6 output_dir=$W/run'
c validation "sheet_length below 8 radii" 20 refuse "sheet_length" '$CONE sheet_length=0.1 output_dir=$W/run'
c validation "feed_length too short" 20 refuse "feed_length" '$CONE feed_length=0.1 output_dir=$W/run'
c validation "drive=1 with feed" 20 refuse "drive" '$CONE drive=1 feed_length=3 output_dir=$W/run'
c validation "sponge_width covering the sheet" 20 refuse "sponge_width" '$CONE sponge_width=0.6 output_dir=$W/run'
c validation "sink_distance inside the cone" 20 refuse "sink_distance" '$CONE sink_distance=0.1 output_dir=$W/run'
c validation "ice_density above water_density" 20 refuse "ice_density" '$CONE ice_density=2000 output_dir=$W/run'
c validation "radius above thickness" 20 refuse "radius|thickness" '$CONE radius=0.5 output_dir=$W/run'
c validation "t_end=1e300" 20 refuse "t_end" '$CONE t_end=1e300 output_dir=$W/run'
c validation "ship structure_friction=2 (Lindqvist)" 20 refuse "structure_friction" '$SHIP structure_friction=2 output_dir=$W/run'
c validation "ship ice_density above water_density" 20 refuse "ice_density" '$SHIP ice_density=1100 output_dir=$W/run'
c validation "ship field narrower than the beam" 20 refuse "field_width" '$SHIP field_width=0.4 output_dir=$W/run'
c validation "ship hull above the ice" 20 refuse "hull\.draft|hull\.depth" '$SHIP hull.draft=0.5 output_dir=$W/run'
c validation "ship dt=1e-300" 20 refuse "dt = 1e-300" '$SHIP dt=1e-300 output_dir=$W/run'
c validation "ship t_end too short" 20 refuse "t_end" '$SHIP t_end=0.01 output_dir=$W/run'
c validation "ship field_width=1e6" 20 refuse "field_width|memory" '$SHIP field_width=1e6 output_dir=$W/run'
c validation "ship sample_every above its end time" 20 refuse "sample_every" '$SHIP sample_every=100 output_dir=$W/run'
c validation "ship hull.bow_length above hull.length" 20 refuse "hull\.bow_length|hull\.length" \
  '$SHIP hull.bow_length=3 output_dir=$W/run'
c validation "broken ice concentration=1.5" 20 refuse "concentration" '$BCONE concentration=1.5 output_dir=$W/run'
c validation "broken ice floe_size=1e-6" 20 refuse "floe_size" '$BCONE floe_size=1e-6 output_dir=$W/run'
c validation "broken ice floe_size=1e6" 20 refuse "floe_size" '$BCONE floe_size=1e6 output_dir=$W/run'
c validation "broken ice field_width=1e6" 20 refuse "field_width|floe_size|memory" '$BCONE field_width=1e6 output_dir=$W/run'
c validation "broken ice dt=1e-300" 20 refuse "dt" '$BCONE dt=1e-300 output_dir=$W/run'
c validation "ship broken ice field_width=0.3" 20 refuse "field_width" '$SBROKEN field_width=0.3 output_dir=$W/run'
c validation "ship broken ice t_end before the steady window" 20 refuse "t_end" '$SBROKEN t_end=0.1 output_dir=$W/run'
# the readers: --config and STL files
c validation "--config a folder" 10 refuse "config file .* is not a regular file" '$CONE --config=$FIX output_dir=$W/run'
c validation "--config /dev/zero" 10 refuse "config file \"/dev/zero\"" '$CONE --config=/dev/zero output_dir=$W/run'
c validation "--config a FIFO" 10 refuse "config file .*fifo" '$CONE --config=$FIX/fifo output_dir=$W/run'
c validation "--config missing" 10 refuse "config file .*missing\.cfg" '$CONE --config=$W/missing.cfg output_dir=$W/run'
c validation "--config empty name" 10 refuse "--config needs a file name" '$CONE --config= output_dir=$W/run'
c validation "--config without its file" 10 refuse "--config needs a file name" '$CONE --config'
c validation "--config random bytes" 10 refuse "bad\.cfg" 'python3 $PY noise 4096 2 $W/bad.cfg; $CONE --config=$W/bad.cfg'
c validation "--config a line without =" 10 refuse "bad\.cfg:2" 'printf "thickness = 0.1\njust text\n" > $W/bad.cfg; $CONE --config=$W/bad.cfg'
c validation "--config a key set twice" 10 refuse "bad\.cfg:2.*thickness" 'printf "thickness = 0.1\nthickness = 0.2\n" > $W/bad.cfg; $CONE --config=$W/bad.cfg'
c validation "--config unterminated quote" 10 refuse "bad\.cfg:1" "printf 'output_dir = \"out\n' > \$W/bad.cfg; \$CONE --config=\$W/bad.cfg"
c validation "--config includes a config" 10 refuse "bad\.cfg:1.*config" 'printf "config = x.cfg\n" > $W/bad.cfg; $CONE --config=$W/bad.cfg'
c validation "--config an unknown key" 10 refuse "bad\.cfg:1.*thicknes" 'printf "thicknes = 0.1\n" > $W/bad.cfg; $CONE --config=$W/bad.cfg'
c validation "--config a NUL byte in a value" 10 refuse "thickness.*bad\.cfg:1" 'printf "thickness = 0.1\0x\n" > $W/bad.cfg; $CONE --config=$W/bad.cfg'
c validation "--config a 10 MB line" 20 refuse "bad\.cfg:1" 'head -c 10000000 /dev/zero | tr "\0" "a" > $W/bad.cfg; $CONE --config=$W/bad.cfg'
c validation "--config an empty key" 10 refuse "bad\.cfg:1.*missing key" 'printf " = 0.1\n" > $W/bad.cfg; $CONE --config=$W/bad.cfg'
c validation "an option with one dash" 10 refuse "-thickness" '$CONE -thickness=0.1'
c validation "a key without value" 10 refuse "thickness needs a value" '$CONE thickness'
c validation "a value with its unit" 10 refuse "thickness.*without its unit" '$CONE "thickness=0.1 m"'
c validation "a number 1e400 (overflows double)" 10 refuse "thickness.*does not fit" '$CONE thickness=1e400'
c validation "an integer 2^63 (overflows int)" 10 refuse "segments.*does not fit" '$CONE segments=9223372036854775808'
c validation "a hex number" 10 refuse "thickness" '$CONE thickness=0x1p-3'
c validation "a number with a trailing comma" 10 refuse "thickness" '$CONE thickness=0.1,'
c validation "a number with a comma decimal" 10 refuse "thickness" '$CONE thickness=0,1'
c validation "hull.stl a named pipe" 20 refuse "hull\.stl.*fifo" '$SHIP $SHIP_S hull.stl=$FIX/fifo output_dir=$W/run'
c validation "hull.stl /dev/zero" 20 refuse "hull\.stl.*/dev/zero" '$SHIP $SHIP_S hull.stl=/dev/zero output_dir=$W/run'
c validation "hull.stl /dev/urandom" 20 refuse "hull\.stl.*/dev/urandom" '$SHIP $SHIP_S hull.stl=/dev/urandom output_dir=$W/run'
c validation "hull.stl a folder" 20 refuse "hull\.stl.*fixtures" '$SHIP $SHIP_S hull.stl=$FIX output_dir=$W/run'
c validation "hull.stl missing" 20 refuse "hull\.stl.*missing\.stl" '$SHIP $SHIP_S hull.stl=$W/missing.stl output_dir=$W/run'
c validation "hull.stl coordinates of 1e300" 20 refuse "hull\.stl.*huge\.stl.*1e\+07 m" '$SHIP $SHIP_S hull.stl=$FIX/huge.stl output_dir=$W/run'
c validation "hull.stl open" 20 refuse "hull\.stl.*open\.stl.*not closed" '$SHIP $SHIP_S hull.stl=$FIX/open.stl output_dir=$W/run'
c validation "hull.stl inward" 20 refuse "hull\.stl.*inward\.stl.*inward" '$SHIP $SHIP_S hull.stl=$FIX/inward.stl output_dir=$W/run'
c validation "hull.stl a NaN coordinate" 20 refuse "hull\.stl.*nan\.stl" '$SHIP $SHIP_S hull.stl=$FIX/nan.stl output_dir=$W/run'
c validation "hull.stl in millimetres" 20 refuse "field_width|hull" '$SHIP $SHIP_S hull.stl=$FIX/millimetres.stl output_dir=$W/run'
c validation "hull.stl degenerate triangles" 20 refuse "hull\.stl.*degenerate\.stl" '$SHIP $SHIP_S hull.stl=$FIX/degenerate.stl output_dir=$W/run'
c validation "hull.stl empty" 20 refuse "hull\.stl.*empty\.stl" '$SHIP $SHIP_S hull.stl=$FIX/empty.stl output_dir=$W/run'
c validation "hull.stl no facets" 20 refuse "hull\.stl.*solid-only\.stl" '$SHIP $SHIP_S hull.stl=$FIX/solid-only.stl output_dir=$W/run'
c validation "hull.stl cut in a facet" 20 refuse "hull\.stl.*garbled\.stl" '$SHIP $SHIP_S hull.stl=$FIX/garbled.stl output_dir=$W/run'
c validation "hull.stl binary, 10^9 triangles announced" 20 refuse "hull\.stl.*binary-count\.stl" \
  '$SHIP $SHIP_S hull.stl=$FIX/binary-count.stl output_dir=$W/run'
c validation "hull.stl random bytes" 20 refuse "hull\.stl.*binary-random\.stl" '$SHIP $SHIP_S hull.stl=$FIX/binary-random.stl output_dir=$W/run'
c validation "ship broken ice hull.stl a named pipe" 20 refuse "hull\.stl.*fifo" '$SBROKEN $SBROKEN_S hull.stl=$FIX/fifo output_dir=$W/run'
c validation "ship broken ice hull.stl inward" 20 refuse "hull\.stl.*inward" '$SBROKEN $SBROKEN_S hull.stl=$FIX/inward.stl output_dir=$W/run'
c validation "ship broken ice hull.stl 1e300" 20 refuse "hull\.stl.*huge\.stl" '$SBROKEN $SBROKEN_S hull.stl=$FIX/huge.stl output_dir=$W/run'

# ---- output failures: a write that fails stops the run, naming the file and the reason
c output "output_dir a regular file" 20 refuse "afile" 'touch $W/afile; $CONE $CONE_S output_dir=$W/afile'
c output "output_dir inside a regular file" 20 refuse "afile/sub" 'touch $W/afile; $CONE $CONE_S output_dir=$W/afile/sub'
c output "output_dir /dev/full" 20 refuse "output_dir.*/dev/full" '$CONE $CONE_S output_dir=/dev/full'
c output "output_dir inside /dev/full" 20 refuse "output_dir.*/dev/full/x" '$CONE $CONE_S output_dir=/dev/full/x'
c output "output_dir in /proc" 20 refuse "output_dir.*/proc/icedem" '$CONE $CONE_S output_dir=/proc/icedem'
c output "output_dir empty" 20 refuse "output_dir" '$CONE $CONE_S output_dir='
c output "output_dir a dangling link" 20 refuse "output_dir" 'ln -s $W/nowhere/x $W/link; $CONE $CONE_S output_dir=$W/link'
c output "output_dir name of 5000 characters" 20 refuse "output_dir" '$CONE $CONE_S output_dir=$W/$(head -c 5000 /dev/zero | tr "\0" a)'
c output "ship output_dir a regular file" 20 refuse "afile" 'touch $W/afile; $SHIP $SHIP_S output_dir=$W/afile'
c output "ship broken ice output_dir a regular file" 20 refuse "afile" 'touch $W/afile; $SBROKEN $SBROKEN_S output_dir=$W/afile'
c output "broken ice output_dir a regular file" 20 refuse "afile" 'touch $W/afile; $BCONE $BCONE_S output_dir=$W/afile'
c output "psd.csv on /dev/full" 30 refuse "psd\.csv.*No space left" 'mkdir $W/run; ln -s /dev/full $W/run/psd.csv; $CONE $CONE_S t_end=0.2 output_dir=$W/run'
c output "ship hull.stl output on /dev/full" 30 refuse "hull\.stl.*No space left" \
  'mkdir $W/run; ln -s /dev/full $W/run/hull.stl; $SHIP $SHIP_S output_dir=$W/run'
# A full disk late in the run: a file size limit (ulimit -f, KiB) with SIGXFSZ ignored makes
# every write past it fail with EFBIG, as a full disk fails with ENOSPC.
c output "disk full late in the run (records)" 30 refuse "\.csv.*File too large" \
  'trap "" XFSZ; ulimit -f 16; $CONE $CONE_S t_end=0.2 output_dir=$W/run'
c output "disk full at a checkpoint" 30 refuse "checkpoint\.bin.*File too large" \
  'trap "" XFSZ; ulimit -f 40; $CONE $CONE_S t_end=0.2 checkpoint_every=0.02 output_dir=$W/run'
c output "disk full writing VTK frames" 30 refuse "(\.vtu|\.vtp|\.pvd) failed \(File too large\)" \
  'trap "" XFSZ; ulimit -f 30; $CONE $CONE_S t_end=0.2 frame_every=0.01 output_dir=$W/run'
c output "disk full, ship records" 30 refuse "\.csv.*File too large" \
  'trap "" XFSZ; ulimit -f 6; $SHIP $SHIP_S output_dir=$W/run'
c output "disk full, broken ice records" 30 refuse "File too large" \
  'trap "" XFSZ; ulimit -f 4; $BCONE $BCONE_S t_end=1 sample_every=0.002 output_dir=$W/run'
c output "disk full on resume (records rewrite)" 30 refuse "\.csv.*File too large|File too large" \
  'from_base cone && trap "" XFSZ && ulimit -f 6 && resume_cone'

# ---- the systematic sweep: every key of every program's --help, just outside its range, NaN,
# +-inf, empty, text, with its unit, NaN through a config file, and an unknown key one edit away
for p in "${present[@]}"; do
  var=$(case $p in level_ice_cone) echo CONE ;; ship_level_ice) echo SHIP ;; ship_broken_ice) echo SBROKEN ;;
    broken_ice_cone) echo BCONE ;; esac)
  "$build/examples/$p" --help > "$FIX/$p.help"
  python3 "$py" sweep "$var" "$FIX/$p.help" "\$${var}_S output_dir=\$W/run" >> "$table"
done

# ---- the cases to run, and the fixture runs they continue or corrupt
selected=$out/selected.tsv
if [ -n "$only" ]; then
  awk -F'\t' -v re="$only" '($1 ":" $2) ~ re' "$table" > "$selected"
else
  cp "$table" "$selected"
fi
# fixture NAME USES COMMAND...: runs COMMAND (output_dir $FIX/NAME) if a selected case uses NAME
# (from_base NAME, $FIX/NAME/, or the regex USES); it must leave a checkpoint (its exit code, 1
# where its physical check failed, does not matter here).
fixture() {
  local name=$1 uses=$2
  shift 2
  grep -qE "from_base $name( |$)|FIX/$name/${uses:+|$uses}" "$selected" || return 0
  "$@" output_dir="$FIX/$name" > "$FIX/$name.log" 2>&1 || true
  if [ ! -f "$FIX/$name/checkpoint.bin" ]; then
    echo "hostile-inputs: the fixture run $name left no checkpoint (see $FIX/$name.log)"
    exit 2
  fi
}
fixture cone "(^|[ ;&])ckpt " $CONE $CONE_K t_end=0.08 checkpoint_every=0.04
fixture ship "" $SHIP $SHIP_S checkpoint_every=0.05
fixture cone_small "" $CONE $CONE_S checkpoint_every=0.01

# ---- run every case
crash_re='AddressSanitizer|UndefinedBehaviorSanitizer|runtime error:|terminate called|Segmentation fault|core dumped|stack smashing|double free'
cases=$out/cases.tsv
printf 'class\tcase\toutcome\texit\ts\tmessage\thow\n' > "$cases"
t_start=$(date +%s)
n=0
while IFS=$'\t' read -r cls label limit expect pattern cmd <&3; do
  n=$((n + 1))
  W=$(printf '%s/cases/%04d' "$out" $n)
  mkdir -p "$W"
  printf '%s\n' "$cls: $label" "$cmd" > "$W/case.txt"
  t0=$(date +%s.%N)
  set +e
  (cd "$W" && W=$W timeout -k 5 "$limit" bash -c "$cmd" < /dev/null > "$W/log" 2>&1)
  rc=$?
  set -e
  secs=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  ran_on=0
  { [ $rc = 124 ] || { [ $rc = 137 ] && awk -v s="$secs" -v l="$limit" 'BEGIN { exit !(s >= l) }'; }; } && ran_on=1
  # The records of a run that went on (finished, stopped by its guard or still running): a
  # refused case's folder holds what its set-up put there.
  wrong=""
  if [ -d "$W/run" ] && { [ $rc -le 1 ] || [ $ran_on = 1 ] || grep -aq "run guard" "$W/log"; }; then
    wrong=$(python3 "$py" records "$W/run" 2>&1 || echo "records unreadable")
  fi
  # named: the pattern anywhere (a warning, a line saying what was done); in_error: in an
  # "error:" line, as a refusal must have it.
  named=0 in_error=0
  grep -aqE -- "$pattern" "$W/log" && named=1
  grep -a "error:" "$W/log" | grep -aqE -- "$pattern" && in_error=1
  if grep -aqE -- "$crash_re" "$W/log"; then
    outcome="crashed" how="a sanitizer or terminate message"
  elif [ $ran_on = 0 ] && [ $rc -gt 2 ]; then
    outcome="crashed" how="$([ $rc -gt 128 ] && echo "signal $((rc - 128))" || echo "exit $rc")"
  elif [ $ran_on = 1 ]; then
    if [ $named = 1 ]; then outcome="refused clearly" how="warned and ran on past ${limit} s"
    else outcome="silently accepted" how="ran on past ${limit} s without a word"; fi
  elif [ -n "$wrong" ]; then
    outcome="silently accepted" how="$wrong"
  elif [ $rc = 2 ] && [ $in_error = 1 ]; then
    outcome="refused clearly" how="refused"
    grep -aq "run guard" "$W/log" && how="run guard"
  elif [ $rc = 2 ]; then
    outcome="refused, message not naming it" how="exit 2 without /$pattern/ in its error"
  elif [ "$expect" = any ] && [ $named = 1 ]; then
    outcome="refused clearly" how="handled and said so (exit $rc)"
  else
    outcome="silently accepted" how="exit $rc without /$pattern/"
  fi
  # Its first line, printable characters only (a config of random bytes is echoed back).
  msg=$( { grep -am1 -E "error:|Sanitizer|terminate" "$W/log" || grep -am1 -E -- "$pattern" "$W/log" ||
    grep -av '^ *$' "$W/log" | tail -1 || true; } | tr -c '[:print:]' ' ' | cut -c1-200)
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$cls" "$label" "$outcome" "$rc" "$secs" "$msg" "$how" >> "$cases"
  [ "$outcome" = "refused clearly" ] || printf '%s: %s: %s (%s)\n' "$cls" "$label" "$outcome" "$how"
done 3< "$selected"

# ---- kill -9 in runs and resumes: tools/soak.sh, 2 trials; a trial counts as refused clearly
# when its records equal the uncut run's byte for byte
soak_line=""
if [ "${ICEDEM_HOSTILE_SOAK:-1}" != 0 ] && { [ -z "$only" ] || grep -qE -- "$only" <<< "kill:soak"; }; then
  set +e
  "$here/tools/soak.sh" "$CONE" 2 "$out/soak" > "$out/soak.log" 2>&1
  set -e
  while read -r line; do
    case $line in
      "trial "*identical*) o="refused clearly" h="records identical to the uncut run" ;;
      "trial "*DIFFER*) o="silently accepted" h="records differ from the uncut run" ;;
      "trial "*exited*) o="crashed" h="a part failed otherwise than by the kill" ;;
      *) continue ;;
    esac
    printf 'kill -9\tsoak %s\t%s\t-\t-\t%s\t%s\n' "${line%%:*}" "$o" "$line" "$h" >> "$cases"
  done < "$out/soak.log"
  soak_line=$(grep '^soak:' "$out/soak.log" || tail -1 "$out/soak.log")
fi

wall=$(($(date +%s) - t_start))
commit=$(git -C "$here" rev-parse --short HEAD 2> /dev/null || echo unknown)
dirty=$(git -C "$here" status --porcelain --untracked-files=no 2> /dev/null | head -1)
{
  echo "# Hostile inputs"
  echo
  echo "\`tools/hostile-inputs.sh\` on $(date -u +%Y-%m-%d), commit $commit${dirty:+ (with uncommitted changes)}," \
    "programs of $build, $(nproc) cores: $(($(wc -l < "$cases") - 1)) cases in ${wall} s."
  [ -n "$soak_line" ] && echo "Kill soak (tools/soak.sh, 2 trials): $soak_line"
  echo
  python3 "$py" summary "$cases"
} > "$out/summary.md"
cat "$out/summary.md"
! grep -qE $'\t(crashed|silently accepted|refused, message not naming it)\t' "$cases"
