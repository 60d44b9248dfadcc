#!/usr/bin/env bash
# Problem A's initial state: does bench/peer_granular.cpp's port of gen.granular() give the
# peers' state? For each N: (1) `peer_granular --write-data N` against
# `python3 gen.py granular N` byte for byte (the LAMMPS/LIGGGHTS data file, 9 significant
# digits), (2) `peer_granular --dump N` (17 digits) against gen.granular(N) imported in Python
# (what Yade and ESyS read): largest difference of any coordinate or velocity, must be <= 1e-12.
# usage: bench/peer/check_gen_a.sh BIN [gen.py=../shared/peers/common/gen.py] [N...=500 4000 32000]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$1
gen=${2:-$root/../shared/peers/common/gen.py}
shift $(( $# >= 2 ? 2 : 1 ))
sizes=${*:-500 4000 32000}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for n in $sizes; do
  python3 "$gen" granular "$n" "$tmp/py.data" > /dev/null
  "$bin" --write-data "$n" "$tmp/cc.data" > /dev/null
  cmp "$tmp/py.data" "$tmp/cc.data"
  "$bin" --dump "$n" > "$tmp/cc.txt"
  python3 - "$gen" "$n" "$tmp/cc.txt" <<'PY'
import os, sys
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[1])))
import gen
pts, (lx, ly, h) = gen.granular(int(sys.argv[2]))
lines = open(sys.argv[3]).read().split("\n")
head = dict(kv.split("=") for kv in lines[0].split())
cc = [[float(t) for t in l.split()] for l in lines[1:] if l.strip()]
assert len(cc) == len(pts), (len(cc), len(pts))
worst = max(abs(a - b) for p, q in zip(pts, cc) for a, b in zip(p, q))
worst = max(worst, abs(float(head["Lx"]) - lx), abs(float(head["Ly"]) - ly), abs(float(head["H"]) - h))
same = all(tuple(q) == tuple(p) for p, q in zip(pts, cc))
print(f"N={len(pts)} data file identical, largest difference {worst:.3g} (m or m/s), bit-identical={same}")
sys.exit(0 if worst <= 1e-12 else 1)
PY
done
