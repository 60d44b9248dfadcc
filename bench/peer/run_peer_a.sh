#!/usr/bin/env bash
# Problem A of shared/peers for icedem: builds bench/peer_granular.cpp standalone and runs serial
# and omp with OMP_NUM_THREADS=2 (OMP_WAIT_POLICY=passive), N = 4000 (REPEATS_SMALL runs, median)
# and N = 32000 (REPEATS_LARGE runs). Prints every RESULT line with the 1-minute load average
# before and after the run, then a table beside the peers' rows of shared/peers/results/results.tsv.
# usage: bench/peer/run_peer_a.sh [out_dir=/tmp/icedem-peer-a]     (from the repository root)
# knobs: REPEATS_SMALL (3), REPEATS_LARGE (1), SIZES ("4000 32000"), CONFIGS ("serial:1 omp:2"),
#        CXX (g++), BIN (prebuilt binary), PEERS_TSV (../shared/peers/results/results.tsv)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-/tmp/icedem-peer-a}
mkdir -p "$out"
bin=${BIN:-$out/peer_granular}
if [[ -z "${BIN:-}" ]]; then
  ${CXX:-g++} -std=c++20 -O3 -fopenmp -DICEDEM_HAVE_OMP=1 -I"$root/include" \
    -DTHRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_CPP "$root/bench/peer_granular.cpp" -o "$bin"
fi
tsv=${PEERS_TSV:-$root/../shared/peers/results/results.tsv}
echo "# $(date -u +%FT%TZ) $(uname -n) $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-)"
echo "# binary $bin${BIN:+ (prebuilt)}; repository HEAD $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?'); load $(cut -d' ' -f1-3 /proc/loadavg)"
log=$out/results.log
: > "$log"
for n in ${SIZES:-4000 32000}; do
  reps=${REPEATS_SMALL:-3}
  (( n > 4000 )) && reps=${REPEATS_LARGE:-1}
  for cfg in ${CONFIGS:-serial:1 omp:2}; do
    be=${cfg%%:*} th=${cfg##*:}
    for ((k = 1; k <= reps; ++k)); do
      l0=$(cut -d' ' -f1 /proc/loadavg)
      res=$(OMP_NUM_THREADS=$th OMP_WAIT_POLICY=passive "$bin" "$n" 2000 "$be")
      l1=$(cut -d' ' -f1 /proc/loadavg)
      line=$(grep '^RESULT' <<< "$res")
      cpu=$(grep '^DETAIL' <<< "$res" | tr ' ' '\n' | grep '^step_cpu_s=')
      echo "$line $cpu load_before=$l0 load_after=$l1" | tee -a "$log"
    done
  done
done
echo
python3 - "$log" "$tsv" <<'PY'
import os, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    f = dict(kv.split("=", 1) for kv in line.split()[1:] if "=" in kv)
    rows.setdefault((int(f["N"]), f["backend"], int(f["threads"])), []).append(f)
peers = {}
if os.path.exists(sys.argv[2]):
    for line in open(sys.argv[2]).read().splitlines()[1:]:
        c = line.split("\t")
        if len(c) > 6 and c[1] == "granular" and c[6] != "-":
            peers[(c[0], int(c[2]), int(c[3]))] = (float(c[5]), float(c[6]), c[7])
lammps1 = {n: r for (p, n, t), (_, r, _) in peers.items() if p == "lammps" and t == 1}
print("| code | backend / threads | N | wall s (median) | min | max | particle-steps/s | per core | x LAMMPS per core (1 rank) | x LAMMPS same cores | cpu s | contacts / sphere | KE J | runs | 1-min load |")
print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |")
sizes = sorted({n for n, _, _ in rows})
for n in sizes:
    for (nn, be, th), fs in sorted(rows.items(), key=lambda kv: (kv[0][2], kv[0][1])):
        if nn != n:
            continue
        t = [float(f["step_s"]) for f in fs]
        m = statistics.median(t)
        med = fs[t.index(m)] if m in t else fs[0]
        rate = n * int(med["steps"]) / m
        l1 = lammps1.get(n)
        same = peers.get(("lammps", n, th))
        x1 = f"{rate / th / l1:.2f}" if l1 else "-"
        xs = f"{rate / same[1]:.2f}" if same else "-"
        loads = " / ".join(f'{f["load_before"]}-{f["load_after"]}' for f in fs)
        label = f"{be}" if be == "serial" else f"{be}, {th} (passive)"
        print(f"| icedem | {label} | {n} | {m:.3g} | {min(t):.3g} | {max(t):.3g} | {rate:.3g} | {rate / th:.3g} | {x1} | {xs} | "
              f'{float(med["step_cpu_s"]):.3g} | {float(med["contacts_per_sphere"]):.3f} | {float(med["ke_J"]):.4g} | {len(t)} | {loads} |')
    for p in ("lammps", "liggghts", "yade", "esys"):
        for th in (1, 2):
            r = peers.get((p, n, th))
            if r:
                l1 = lammps1.get(n)
                x1 = f"{r[1] / th / l1:.2f}" if l1 else "-"
                print(f"| {p} | {th} | {n} | {r[0]:.3g} | | | {r[1]:.3g} | {r[1] / th:.3g} | {x1} | | | | | {r[2].split()[0] if r[2] else ''} | peers' record |")
PY
