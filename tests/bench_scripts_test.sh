#!/usr/bin/env bash
# Keeps the hypergraph suite's scripts from rotting: bench/generate_hypergraphs.py --tiny writes
# every class into a temporary folder and hgpart partitions each file (k = 2, exit 0); the checker
# (bench/hypergraph_check.py) gives the hand-computed figures of two small partitions and the
# figures hgpart reports for its own; bench/hypergraph_suite.py runs one row of each block.
# Usage: bench_scripts_test.sh PYTHON HGPART PVR SHARED_DIR
set -u
python=$1
hgpart=$2
pvr=$3
shared=$4
bench=$(cd "$(dirname "$0")/../bench" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
ok() { echo "ok    $1"; passed=$((passed + 1)); }
bad() { echo "FAIL  $1"; failed=$((failed + 1)); }

if "$python" "$bench/generate_hypergraphs.py" --tiny --out "$work/gen" --shared "$shared" --pvr "$pvr" \
     >"$work/gen.out" 2>"$work/gen.err"; then
  ok "generate_hypergraphs.py --tiny exits 0"
else
  bad "generate_hypergraphs.py --tiny exits 0: $(tail -3 "$work/gen.err")"
fi
grep "skipped" "$work/gen.err"  # without the shared datasets the mesh and remap classes are skipped
count=0
for f in "$work"/gen/*.hgr; do
  [ -e "$f" ] || continue
  count=$((count + 1))
  if "$hgpart" "$f" -k 2 --json >"$work/one.json" 2>"$work/one.err"; then :; else
    bad "hgpart parses and bisects $(basename "$f") (exit $?: $(head -c 200 "$work/one.err"))"
  fi
done
if [ "$count" -ge 6 ] && [ "$(($(wc -l <"$work/gen/instances.tsv") - 1))" -eq "$count" ]; then
  ok "the generator wrote $count instances, each in its manifest, and hgpart bisects every one"
else
  bad "the generator wrote $count instances (manifest: $(wc -l <"$work/gen/instances.tsv") lines)"
fi

# Two hand-computed cases: unit weights (km1 = cut), and fmt 11 with a net in three parts.
printf '3 4 1\n2 1 2\n3 2 3 4\n1 1 4\n' >"$work/a.hgr"
printf '0\n0\n1\n1\n' >"$work/a.part"
printf '2 5 11\n5 1 2 3\n1 4 5\n1\n2\n3\n4\n5\n' >"$work/b.hgr"
printf '0\n1\n2\n2\n0\n' >"$work/b.part"
if "$python" - "$bench" "$work" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
import hypergraph_check as h
work = sys.argv[2]
a = h.Hgr(work + "/a.hgr")
r = h.evaluate(a, h.read_parts(work + "/a.part", 4, 2), 2, 0.0)
assert (r["km1"], r["cut"], r["max_part"], r["feasible"]) == (4, 4, 2, True), r
b = h.Hgr(work + "/b.hgr")
parts = h.read_parts(work + "/b.part", 5, 3)
r = h.evaluate(b, parts, 3, 0.03)
assert (r["km1"], r["cut"], r["max_part"], r["feasible"]) == (11, 6, 7, False), r
assert abs(r["imbalance"] - 0.4) < 1e-12, r
assert h.evaluate(b, parts, 3, 0.4)["feasible"]  # 7 <= floor(1.4 * 5): the rounding guard
assert not h.evaluate(b, parts, 3, 0.4, fixed=[-1, 0, -1, -1, -1])["fixed_ok"]
try:
    h.read_parts(work + "/a.part", 5, 2)
    raise AssertionError("a short partition file was accepted")
except h.CheckError:
    pass
PY
then ok "the checker gives the hand-computed km1, cut, balance and fixed-vertex verdicts"
else bad "the checker gives the hand-computed km1, cut, balance and fixed-vertex verdicts"
fi

# The checker agrees with hgpart's own figures on a generated weighted instance at k = 4. (-o
# writes the partition until hgpart's KaHyPar-style CLI makes it the objective.)
inst="$work/gen/weighted_geometric.hgr"
partition_flag=-o
"$hgpart" --help 2>&1 | grep -q -- "--partition-file" && partition_flag=--partition-file
"$hgpart" "$inst" -k 4 -e 0.03 --json "$partition_flag" "$work/w.part" >"$work/w.json" 2>/dev/null
if "$python" - "$bench" "$inst" "$work/w.part" "$work/w.json" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[1])
import hypergraph_check as h
hg = h.Hgr(sys.argv[2])
mine = h.evaluate(hg, h.read_parts(sys.argv[3], hg.num_vertices, 4), 4, 0.03)
theirs = json.load(open(sys.argv[4]))
assert (mine["km1"], mine["cut"], mine["feasible"]) == (theirs["km1"], theirs["cut"], theirs["feasible"]), (mine, theirs)
assert abs(mine["imbalance"] - theirs["imbalance"]) < 1e-9, (mine, theirs)
PY
then ok "the checker agrees with hgpart's km1, cut, imbalance and feasibility"
else bad "the checker agrees with hgpart's km1, cut, imbalance and feasibility"
fi

# The suite driver: one row per block on the tiny instances, without the peer.
fixed=$(ls "$work"/gen/remap_*k24.hgr 2>/dev/null | head -1)
names=sat_primal${fixed:+,$(basename "$fixed" .hgr)}
if "$python" "$bench/hypergraph_suite.py" --hgpart "$hgpart" --shared "$shared" --generated "$work/gen" --no-generate \
     --no-peer --instances "$names" --ks 2 --seeds 1 --presets default --csv "$work/runs.csv" \
     --markdown "$work/suite.md" >"$work/suite.out" 2>"$work/suite.err" &&
   grep -q "^sat_primal  *2 " "$work/suite.out" && grep -q "targets of issue 20" "$work/suite.out" &&
   grep -q "^| sat_primal |" "$work/suite.md" && [ "$(grep -c ",ok," "$work/runs.csv")" -ge 1 ] &&
   { [ -z "$fixed" ] || grep -q "^fixed,remap_" "$work/runs.csv"; }; then
  ok "hypergraph_suite.py prints the rows, the targets, the CSV and the markdown"
else
  bad "hypergraph_suite.py: $(tail -5 "$work/suite.err") $(tail -5 "$work/suite.out")"
fi

# The big-mesh generator and benchmark: a PLOT3D pair refined by 1 is the input byte for byte;
# tets split into 8 give 8 times the cells and one node per edge more; the benchmark prints its
# table on the shared pair.
refine=$(dirname "$pvr")/../bench/refine_mesh
if [ -x "$refine" ] && [ -f "$shared/datasets/plot3d/combxyz.bin" ]; then
  p3d=$shared/datasets/plot3d
  if "$refine" plot3d "$p3d/combxyz.bin" "$p3d/combq.bin" 1 "$work/same" >/dev/null &&
     cmp -s "$p3d/combxyz.bin" "$work/samexyz.bin" && cmp -s "$p3d/combq.bin" "$work/sameq.bin"; then
    ok "refine_mesh plot3d with factor 1 writes the input pair byte for byte"
  else
    bad "refine_mesh plot3d with factor 1 writes the input pair byte for byte"
  fi
  "$refine" plot3d "$p3d/combxyz.bin" "$p3d/combq.bin" 2 "$work/two" >/dev/null
  if [ "$("$pvr" --mesh "$work/twoxyz.bin" --q "$work/twoq.bin" --size 8x8 --json 2>/dev/null | grep -o '"cells": [0-9]*')" = '"cells": 1720320' ]; then
    ok "refine_mesh plot3d with factor 2 gives 8 times the hexahedra"
  else
    bad "refine_mesh plot3d with factor 2 gives 8 times the hexahedra"
  fi
  printf '# vtk DataFile Version 3.0\ntwo tets\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\nCELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\nCELL_TYPES 2\n10 10\nPOINT_DATA 5\nSCALARS s float 1\nLOOKUP_TABLE default\n0 1 2 3 4\n' >"$work/two.vtk"
  # 2 tets, 5 nodes and 9 edges: 16 tets and 14 nodes, conforming (no warning).
  if "$refine" tets "$work/two.vtk" 1 "$work/split.vtk" >/dev/null &&
     out=$("$pvr" --mesh "$work/split.vtk" --size 8x8 --json 2>"$work/split.err") &&
     echo "$out" | grep -q '"cells": 16' && echo "$out" | grep -q '"nodes": 14' && [ ! -s "$work/split.err" ]; then
    ok "refine_mesh tets splits each tet into 8 conforming tets with one node per edge"
  else
    bad "refine_mesh tets splits each tet into 8 conforming tets with one node per edge: $(cat "$work/split.err")"
  fi
  if "$python" "$bench/big_mesh_bench.py" --pvr "$pvr" --build "$(dirname "$pvr")/.." --shared "$shared" \
       --scratch "$work/big" --factors 1 --tet-levels "" --runs 1 --size 40x40 >"$work/big.out" 2>&1 &&
     grep -q "^| Combustion PLOT3D | 215,040 | 47,025 |" "$work/big.out"; then
    ok "big_mesh_bench.py prints its table"
  else
    bad "big_mesh_bench.py prints its table: $(tail -3 "$work/big.out")"
  fi
else
  echo "skip  refine_mesh and big_mesh_bench.py: $refine or $shared/datasets not found"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
