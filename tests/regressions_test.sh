#!/usr/bin/env bash
# The inputs fuzzing found, each in tests/data/regressions (and two generated here because they
# are large): every one must end with a clean one-line error naming the file and field and the
# documented exit code -- never "internal error", a crash or a huge allocation. Peak memory is
# checked with /usr/bin/time: no more than max(64 MB, 64 x the file's size) above the tool's
# footprint on a trivial input.
# Usage: regressions_test.sh PVR HGPART PYTHON
set -u
pvr=$1
hgpart=$2
python=$3
data=$(cd "$(dirname "$0")/data/regressions" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
ok() { echo "ok    $1"; passed=$((passed + 1)); }
bad() { echo "FAIL  $1"; failed=$((failed + 1)); }

peak_kb() {  # peak resident set of the command, in KB; its stderr goes to $work/err
  /usr/bin/time -f "%M" -o "$work/rss" "$@" >/dev/null 2>"$work/err"
  echo $? >"$work/rc"
  tail -n 1 "$work/rss"
}
base_pvr=$(peak_kb "$pvr" --version)
base_hgpart=$(peak_kb "$hgpart" --version)

# Usage: expect LABEL EXIT PATTERN FILE BASE_KB COMMAND...
expect() {
  local label=$1 want=$2 pattern=$3 file=$4 base=$5
  shift 5
  local kb rc lines bytes limit
  kb=$(peak_kb "$@")
  rc=$(cat "$work/rc")
  lines=$(wc -l <"$work/err")
  bytes=$(stat -c %s "$file")
  limit=$((bytes * 64 / 1024))
  [ "$limit" -lt 65536 ] && limit=65536
  if [ "$rc" != "$want" ]; then
    bad "$label: exit $rc, expected $want ($(head -c 300 "$work/err"))"
  elif [ "$lines" -ne 1 ] || ! grep -q -- "$pattern" "$work/err" || grep -q "internal error" "$work/err"; then
    bad "$label: expected one line matching '$pattern', got: $(head -c 300 "$work/err")"
  elif [ $((kb - base)) -gt "$limit" ]; then
    bad "$label: peak memory $((kb - base)) KB above the footprint, limit $limit KB"
  else
    ok "$label (exit $rc, $((kb - base)) KB above the footprint): $(cat "$work/err")"
  fi
}

for f in "$data"/*.vtk "$data"/*.vtu; do
  name=$(basename "$f")
  expect "$name" 1 "$name:[0-9]*: " "$f" "$base_pvr" "$pvr" --mesh "$f" --size 8x8 --out "$work/out.png"
done
expect "tf_sigma_too_large.txt" 1 "tf_sigma_too_large.txt:2: sigma must be in" "$data/tf_sigma_too_large.txt" "$base_pvr" \
  "$pvr" --tf "$data/tf_sigma_too_large.txt" --size 8x8 --out "$work/out.png"
expect "tf_paraview_number_overflow.json" 1 "tf_paraview_number_overflow.json: not a colour map" \
  "$data/tf_paraview_number_overflow.json" "$base_pvr" \
  "$pvr" --tf "$data/tf_paraview_number_overflow.json" --size 8x8 --out "$work/out.png"
expect "hgr_isolated_vertices_beyond_memory.hgr" 2 "out of memory" "$data/hgr_isolated_vertices_beyond_memory.hgr" "$base_hgpart" \
  "$hgpart" -h "$data/hgr_isolated_vertices_beyond_memory.hgr" -k 2

# A zlib VTU whose one block claims 540 MB (within zlib's 1032:1 ratio of its 540 KB) but inflates to 1 KB:
# the reader must fail without allocating the claim.
"$python" - "$work/zlib_claim.vtu" <<'PY'
import struct, sys, zlib
points = 45_000_000
need = points * 3 * 4
stream = zlib.compress(b"\0" * 1024)
block = stream + b"\x01" * (need // 1000 - len(stream))   # garbage after the stream's end
header = struct.pack("<IIII", 1, need, need, len(block))
xml = f'''<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" compressor="vtkZLibDataCompressor">
 <UnstructuredGrid><Piece NumberOfPoints="{points}" NumberOfCells="0">
  <Points><DataArray type="Float32" NumberOfComponents="3" format="appended" offset="0"/></Points>
  <Cells><DataArray type="Int32" Name="connectivity" format="ascii"></DataArray>
   <DataArray type="Int32" Name="offsets" format="ascii"></DataArray>
   <DataArray type="UInt8" Name="types" format="ascii"></DataArray></Cells>
 </Piece></UnstructuredGrid>
 <AppendedData encoding="raw">
_'''.encode()
open(sys.argv[1], "wb").write(xml + header + block + b"\n </AppendedData>\n</VTKFile>\n")
PY
expect "zlib block claiming 540 MB" 1 "zlib_claim.vtu:[0-9]*: DataArray '': zlib block 0 does not decompress" "$work/zlib_claim.vtu" \
  "$base_pvr" "$pvr" --mesh "$work/zlib_claim.vtu" --size 8x8 --out "$work/out.png"

# A transfer function of 70,000 points reads (it took over 20 s when each line re-checked all
# earlier ones) and renders.
"$python" -c "
import sys
n = 70000
with open(sys.argv[1], 'w') as f:
    for i in range(n):
        f.write(f'{i / (n - 1):.9f} 0.5 0.5 0.5 {0.1 + 0.1 * (i % 7)}\n')
" "$work/long_tf.txt"
if timeout 60 "$pvr" --tf "$work/long_tf.txt" --size 32x32 --out "$work/long_tf.png" >/dev/null 2>"$work/err"; then
  ok "a 70,000-point transfer function reads and renders"
else
  bad "a 70,000-point transfer function: $(head -c 300 "$work/err")"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
