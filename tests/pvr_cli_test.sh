#!/usr/bin/env bash
# End-to-end tests of pvr: the image under mpiexec equals the sequential one bit for bit, a
# failure on a rank ends the run with a message, --simulate prints one record per frame and model
# with km1 = TVoC for the one-phase model, and usage errors exit 2.
# Usage: pvr_cli_test.sh PVR MPIEXEC
set -u
pvr=$1
mpiexec=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
ok() { echo "ok    $1"; passed=$((passed + 1)); }
bad() { echo "FAIL  $1"; failed=$((failed + 1)); }
# Usage: usage_error LABEL ARGS...: pvr ARGS... must exit 2 (a usage error).
usage_error() {
  local label=$1
  shift
  "$pvr" "$@" >/dev/null 2>&1
  local rc=$?
  if [ "$rc" -eq 2 ]; then ok "$label exits 2"; else bad "$label exits $rc"; fi
}

"$pvr" --size 160x120 --view 30,20 --out "$work/seq.pfm" >/dev/null 2>&1 || bad "sequential render"
for np in 2 3 4; do
  if timeout 120 "$mpiexec" -n "$np" "$pvr" --size 160x120 --view 30,20 --out "$work/np$np.pfm" >/dev/null 2>&1 &&
     cmp -s "$work/seq.pfm" "$work/np$np.pfm"; then
    ok "mpiexec -n $np gives the sequential image bit for bit"
  else
    bad "mpiexec -n $np gives the sequential image bit for bit"
  fi
done

"$pvr" --size 160x120 --view 30,20 --integrator adaptive:1e-5 --out "$work/seq_adaptive.pfm" >/dev/null 2>&1 || bad "sequential adaptive render"
for np in 2 3; do
  if timeout 120 "$mpiexec" -n "$np" "$pvr" --size 160x120 --view 30,20 --integrator adaptive:1e-5 --out "$work/np${np}_adaptive.pfm" \
       >/dev/null 2>&1 && cmp -s "$work/seq_adaptive.pfm" "$work/np${np}_adaptive.pfm"; then
    ok "adaptive integration under mpiexec -n $np gives the sequential image bit for bit"
  else
    bad "adaptive integration under mpiexec -n $np gives the sequential image bit for bit"
  fi
done
version=$("$pvr" --version 2>&1)
if [ $? -eq 0 ] && grep -qE '^pvr [0-9]+\.[0-9]+(\.[0-9]+)?$' <<<"$version"; then ok "--version prints 'pvr X.Y.Z' and exits 0"
else bad "--version prints 'pvr X.Y.Z' and exits 0 (got: $version)"; fi
usage_error "--background pink" --background pink --out "$work/bg.png"
usage_error "--background without --out" --background white
# A transparent background: an RGBA PNG, the same under mpiexec as without.
"$pvr" --size 96x80 --view 30,20 --background transparent --out "$work/bg_s.png" >/dev/null 2>&1
if timeout 120 "$mpiexec" -n 2 "$pvr" --size 96x80 --view 30,20 --background transparent --out "$work/bg_p.png" >/dev/null 2>&1 &&
   cmp -s "$work/bg_s.png" "$work/bg_p.png" &&
   python3 -c "import sys; d=open(sys.argv[1],'rb').read(); sys.exit(0 if d[1:4]==b'PNG' and d[25]==6 else 1)" "$work/bg_s.png"; then
  ok "--background transparent writes an RGBA PNG, the same under mpiexec -n 2"
else
  bad "--background transparent writes an RGBA PNG, the same under mpiexec -n 2"
fi
usage_error "--tolerance without --integrator adaptive" --tolerance 1e-3
usage_error "--tolerance 0" --integrator adaptive --tolerance 0

timeout 60 "$mpiexec" -n 2 "$pvr" --mesh "$work/missing.vtk" >"$work/out" 2>"$work/err"
rc=$?
if [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] && grep -q "pvr: rank [01]: .*missing.vtk" "$work/err"; then
  ok "a missing mesh under mpiexec ends every rank with the message (exit $rc)"
else
  bad "a missing mesh under mpiexec ends every rank with the message (exit $rc)"
fi

# The remap pipeline from the command line: a rotation, images and region maps by pattern, one
# JSON record per frame with migrated bytes equal to the predicted TVoC and no missing cells.
check_frames() {  # JSON-FILE FRAMES
  python3 - "$1" "$2" <<'PY'
import json, sys
records = [json.loads(line) for line in open(sys.argv[1]) if line.startswith("{")]
assert len(records) == int(sys.argv[2]), len(records)
for r in records:
    assert r["migrated_bytes"] == r["tvoc_bytes"], r
    assert r["missing_cells"] == 0 and r["lost_rays"] == 0, r
    assert r["remapped"] and r["li_true"] < 0.5, r
    assert r["helped_px"] <= r["shared_px"] and r["redrawn_px"] <= r["helped_px"], r
    for key in ("t_wlc", "t_hf", "t_hp", "t_cm", "t_share", "t_lr", "t_frame", "li_est", "K", "model"):
        assert key in r, key
    # glibc's heap: at least the frame's own image, 16 bytes a pixel (null without glibc, 0
    # under a sanitizer, whose allocator is not glibc's heap).
    heap = r["heap_mb_max"]
    assert heap is None or heap == 0 or heap * 2**20 >= 16 * r["width"] * r["height"], r
PY
}
same_images() {  # PREFIX-A PREFIX-B FRAMES
  for f in $(seq 0 $(($3 - 1))); do
    cmp -s "$(printf "$1" "$f")" "$(printf "$2" "$f")" || return 1
  done
}
"$pvr" --size 160x120 --view 30,20 --frames 3 --rotate 50 --out "$work/rs_%02d.pfm" >/dev/null 2>&1 || bad "sequential rotation"
for model in auto hp1 jagged; do
  if timeout 120 "$mpiexec" -n 2 "$pvr" --size 160x120 --view 30,20 --frames 3 --rotate 50 --model "$model" \
       --out "$work/rp_${model}_%02d.pfm" --regions "$work/map_%02d.png" --json >"$work/rp.json" 2>"$work/rp.err" &&
     check_frames "$work/rp.json" 3 && same_images "$work/rs_%02d.pfm" "$work/rp_${model}_%02d.pfm" 3 &&
     [ -s "$work/map_02.png" ]; then
    ok "mpiexec -n 2 --model $model: 3 frames bit for bit, migrated = TVoC, region maps written"
  else
    bad "mpiexec -n 2 --model $model: 3 frames bit for bit, migrated = TVoC, region maps written"
    cat "$work/rp.err"
  fi
done
# The same rotation under mpiexec -n 2 with extra flags: frames bit for bit, migrated = TVoC.
# Usage: same_rotation TAG FLAGS...; leaves the records in $work/TAG.json.
same_rotation() {
  local tag=$1
  shift
  if timeout 120 "$mpiexec" -n 2 "$pvr" --size 160x120 --view 30,20 --frames 3 --rotate 50 "$@" \
       --out "$work/${tag}_%02d.pfm" --json >"$work/$tag.json" 2>"$work/$tag.err" &&
     check_frames "$work/$tag.json" 3 && same_images "$work/rs_%02d.pfm" "$work/${tag}_%02d.pfm" 3; then
    ok "mpiexec -n 2 $*: 3 frames bit for bit, migrated = TVoC"
  else
    bad "mpiexec -n 2 $*: 3 frames bit for bit, migrated = TVoC"
    cat "$work/$tag.err"
    return 1
  fi
}
if same_rotation rn --no-sharing &&
   python3 -c "import json,sys; assert all(json.loads(l)['shared_px'] == 0 for l in open(sys.argv[1]))" "$work/rn.json"; then
  ok "mpiexec -n 2 --no-sharing: no pixel shared"
else
  bad "mpiexec -n 2 --no-sharing: no pixel shared"
fi
usage_error "--no-sharing without mpirun" --no-sharing
# auto (the default under mpirun) says which candidate it took; the portfolio and speed fitting
# need a partition of the hypergraph and refuse it.
if python3 -c "
import json, sys
records = [json.loads(l) for l in open(sys.argv[1]) if l.startswith('{')]
assert len(records) == 3 and all(r['model'] == 'auto' and r['chosen'] in ('jagged', 'hp1', 'hp1-last', 'kept') for r in records)
assert all(r['li_est'] <= r['li_bound'] + 1e-12 for r in records)
" "$work/rn.json"; then
  ok "mpiexec -n 2 (auto): each frame names the candidate taken, within its balance bound"
else
  bad "mpiexec -n 2 (auto): each frame names the candidate taken, within its balance bound"
fi
for flag in --portfolio --adapt-speed; do
  timeout 60 "$mpiexec" -n 2 "$pvr" --size 64x48 --frames 2 "$flag" >/dev/null 2>"$work/auto_flag.err"
  rc=$?
  if [ "$rc" -eq 2 ] && grep -q "needs --model hp1 or hp2" "$work/auto_flag.err"; then ok "mpiexec $flag with auto exits 2 naming the model"
  else bad "mpiexec $flag with auto exits $rc"; fi
done
# View paths: a seeded walk renders the same frames under mpiexec as without it.
"$pvr" --size 160x120 --view 30,20 --frames 3 --rotate 50 --path walk:2 --out "$work/ws_%02d.pfm" >/dev/null 2>&1 ||
  bad "sequential --path walk:2"
if timeout 120 "$mpiexec" -n 2 "$pvr" --size 160x120 --view 30,20 --frames 3 --rotate 50 --path walk:2 \
     --out "$work/wp_%02d.pfm" --json >"$work/wp.json" 2>"$work/wp.err" &&
   check_frames "$work/wp.json" 3 && same_images "$work/ws_%02d.pfm" "$work/wp_%02d.pfm" 3 &&
   ! same_images "$work/rs_%02d.pfm" "$work/ws_%02d.pfm" 3; then
  ok "mpiexec -n 2 --path walk:2: 3 frames bit for bit, not the turntable's"
else
  bad "mpiexec -n 2 --path walk:2: 3 frames bit for bit, not the turntable's"
  cat "$work/wp.err"
fi
# --range: the data's own range gives the image without it; another range another image, the
# same under mpiexec as without it; ParaView's colour maps by preset name and as a JSON file.
"$pvr" --size 120x90 --view 30,20 --json --out "$work/range_none.pfm" >"$work/range.json" 2>/dev/null
data_range=$(python3 -c "import json,sys; r=json.loads(open(sys.argv[1]).readline())['range']; print('%r,%r' % (r[0], r[1]))" "$work/range.json")
"$pvr" --size 120x90 --view 30,20 --range "$data_range" --out "$work/range_same.pfm" >/dev/null 2>&1
"$pvr" --size 120x90 --view 30,20 --range 0.2,0.5 --out "$work/range_other.pfm" >/dev/null 2>&1
timeout 120 "$mpiexec" -n 2 "$pvr" --size 120x90 --view 30,20 --range 0.2,0.5 --out "$work/range_mpi.pfm" >/dev/null 2>&1
if cmp -s "$work/range_none.pfm" "$work/range_same.pfm" && ! cmp -s "$work/range_none.pfm" "$work/range_other.pfm" &&
   cmp -s "$work/range_other.pfm" "$work/range_mpi.pfm"; then
  ok "--range: the data's range changes nothing, another changes the image, mpiexec -n 2 the same"
else
  bad "--range: the data's range changes nothing, another changes the image, mpiexec -n 2 the same"
fi
usage_error "--range 3,1" --range 3,1
usage_error "--range without a comma" --range 3
cat >"$work/cool.json" <<'JSON'
[{"Name": "Cool to Warm", "ColorSpace": "Diverging",
  "RGBPoints": [0, 0.231373, 0.298039, 0.752941, 0.5, 0.865003, 0.865003, 0.865003, 1, 0.705882, 0.0156863, 0.14902]}]
JSON
"$pvr" --size 120x90 --view 30,20 --tf "Cool to Warm" --opacity-unit-distance 2 --out "$work/cool_preset.pfm" >/dev/null 2>&1
"$pvr" --size 120x90 --view 30,20 --tf "$work/cool.json" --opacity-unit-distance 2 --out "$work/cool_json.pfm" >/dev/null 2>&1
timeout 120 "$mpiexec" -n 2 "$pvr" --size 120x90 --view 30,20 --tf "$work/cool.json" --opacity-unit-distance 2 \
  --out "$work/cool_mpi.pfm" >/dev/null 2>&1
if [ -s "$work/cool_preset.pfm" ] && cmp -s "$work/cool_preset.pfm" "$work/cool_json.pfm" &&
   cmp -s "$work/cool_json.pfm" "$work/cool_mpi.pfm"; then
  ok "--tf 'Cool to Warm' and its ParaView JSON give one image, under mpiexec -n 2 too"
else
  bad "--tf 'Cool to Warm' and its ParaView JSON give one image, under mpiexec -n 2 too"
fi
printf '[{"RGBPoints": [0, 0, 0, 0,\n 1, 1, 1]}]' >"$work/short.json"
"$pvr" --size 20x20 --tf "$work/short.json" >/dev/null 2>"$work/short.err"
rc=$?
if [ "$rc" -eq 1 ] && grep -q "short.json.*quadruples" "$work/short.err"; then ok "a bad ParaView JSON exits 1 naming the file"
else bad "a bad ParaView JSON exits $rc: $(cat "$work/short.err")"; fi
usage_error "--opacity-unit-distance 0" --opacity-unit-distance 0
# --out IMG.vti: VTK XML image data (ParaView opens it; python3-vtk9 would bring OpenMPI, so the
# file is read back here by its format's rules): a UInt64 byte count, then RGBA floats bottom row
# first, the PFM's colours exactly.
"$pvr" --size 48x36 --view 30,20 --out "$work/img.vti" >/dev/null 2>&1
"$pvr" --size 48x36 --view 30,20 --out "$work/img.pfm" >/dev/null 2>&1
if python3 - "$work/img.vti" "$work/img.pfm" <<'PY'
import base64, re, struct, sys
text = open(sys.argv[1]).read()
assert 'type="ImageData"' in text and 'header_type="UInt64"' in text and 'byte_order="LittleEndian"' in text
assert re.search(r'WholeExtent="0 47 0 35 0 0"', text)
payload = re.search(r'format="binary">\s*([A-Za-z0-9+/=]+)\s*</DataArray>', text).group(1)
raw = base64.b64decode(payload)
count = struct.unpack("<Q", raw[:8])[0]
assert count == 48 * 36 * 4 * 4 == len(raw) - 8, (count, len(raw))
rgba = struct.unpack("<%df" % (48 * 36 * 4), raw[8:])
pfm = open(sys.argv[2], "rb").read()
header_end = pfm.index(b"-1.0\n") + 5
rgb = struct.unpack("<%df" % (48 * 36 * 3), pfm[header_end:])
# Both store the bottom row first.
assert all(rgba[4 * i + c] == rgb[3 * i + c] for i in range(48 * 36) for c in range(3))
assert all(0.0 <= rgba[4 * i + 3] <= 1.0 for i in range(48 * 36)) and max(rgba[3::4]) > 0.0
PY
then ok "--out .vti: VTK image data with the PFM's colours and an alpha channel"; else bad "--out .vti"; fi
usage_error "--out .jpg" --out "$work/x.jpg"
usage_error "--path spiral" --frames 2 --path spiral
usage_error "--path walk: without a seed" --simulate 2 --path walk: --size 50x50
same_rotation rh --share-history 3
# --serial-baseline: every rank times the sequential render of each frame; its image is the
# pipeline's bit for bit, and a time per rank comes with each record.
if same_rotation rb --serial-baseline &&
   python3 -c "
import json, sys
records = [json.loads(l) for l in open(sys.argv[1]) if l.startswith('{')]
assert records and all(r['serial_same'] is True and len(r['t_serial']) == 2 and min(r['t_serial']) > 0 for r in records)
" "$work/rb.json"; then
  ok "mpiexec -n 2 --serial-baseline: a sequential time per rank, the same image"
else
  bad "mpiexec -n 2 --serial-baseline: a sequential time per rank, the same image"
fi
usage_error "--serial-baseline without mpirun" --serial-baseline
same_rotation rr --replica-frames 3
usage_error "--replica-frames with --drop-replicas" --simulate 2 --replica-frames 2 --drop-replicas
timeout 60 "$mpiexec" -n 2 "$pvr" --size 64x48 --share-history -1 >/dev/null 2>&1
rc=$?
if [ "$rc" -eq 2 ]; then ok "--share-history -1 exits 2"; else bad "--share-history -1 exits $rc"; fi
"$pvr" --size 160x120 --view 30,20 --fov 35 --frames 2 --rotate 70 --out "$work/ps_%d.pfm" >/dev/null 2>&1 || bad "sequential perspective"
if timeout 120 "$mpiexec" -n 3 "$pvr" --size 160x120 --view 30,20 --fov 35 --frames 2 --rotate 70 --model hp2 \
     --distribution nca --out "$work/pp_%d.pfm" --json >"$work/pp.json" 2>"$work/pp.err" &&
   check_frames "$work/pp.json" 2 && same_images "$work/ps_%d.pfm" "$work/pp_%d.pfm" 2; then
  ok "perspective (--fov 35) under mpiexec -n 3: frames bit for bit, migrated = TVoC"
else
  bad "perspective (--fov 35) under mpiexec -n 3: frames bit for bit, migrated = TVoC"
  cat "$work/pp.err"
fi
usage_error "--fov 180" --fov 180
shared=${PVR_SHARED_DIR:-}
if [ -n "$shared" ] && [ -f "$shared/datasets/plot3d/combxyz.bin" ]; then
  for set in "combxyz.bin combq.bin 2 hp1 sca" "bluntfinxyz.bin bluntfinq.bin 3 hp2 nca"; do
    read -r xyz q np model dist <<<"$set"
    "$pvr" --mesh "$shared/datasets/plot3d/$xyz" --q "$shared/datasets/plot3d/$q" --size 200x200 --view 20,10 \
      --frames 2 --rotate 60 --out "$work/real_s_%d.pfm" >/dev/null 2>&1
    if timeout 200 "$mpiexec" -n "$np" "$pvr" --mesh "$shared/datasets/plot3d/$xyz" --q "$shared/datasets/plot3d/$q" \
         --size 200x200 --view 20,10 --frames 2 --rotate 60 --model "$model" --distribution "$dist" \
         --out "$work/real_p_%d.pfm" --json >"$work/real.json" 2>"$work/real.err" &&
       check_frames "$work/real.json" 2 && same_images "$work/real_s_%d.pfm" "$work/real_p_%d.pfm" 2; then
      ok "$xyz: mpiexec -n $np --model $model --distribution $dist matches the sequential frames, migrated = TVoC"
    else
      bad "$xyz: mpiexec -n $np --model $model --distribution $dist matches the sequential frames, migrated = TVoC"
      cat "$work/real.err"
    fi
  done
else
  echo "skip  real-data pipeline runs: no datasets under PVR_SHARED_DIR='$shared'"
fi
# Cell data (can.vtu's EQPS): constant per cell and averaged to the points, under mpiexec as in
# one process; the clusters carry their cells' values when they migrate (migrated = TVoC).
if [ -n "$shared" ] && [ -f "$shared/datasets/unstructured/can.vtu" ]; then
  for mode in constant to-points; do
    "$pvr" --mesh "$shared/datasets/unstructured/can.vtu" --scalar EQPS --cell-data "$mode" --size 160x160 --view 30,20 \
      --frames 2 --rotate 40 --out "$work/cell_s_%d.pfm" --json >"$work/cell_s.json" 2>/dev/null
    if timeout 200 "$mpiexec" -n 2 "$pvr" --mesh "$shared/datasets/unstructured/can.vtu" --scalar EQPS --cell-data "$mode" \
         --size 160x160 --view 30,20 --frames 2 --rotate 40 --out "$work/cell_p_%d.pfm" --json >"$work/cell.json" 2>"$work/cell.err" &&
       check_frames "$work/cell.json" 2 && same_images "$work/cell_s_%d.pfm" "$work/cell_p_%d.pfm" 2 &&
       python3 -c "import json,sys; r=json.loads(open(sys.argv[1]).readline()); assert r['constant_per_cell'] == (sys.argv[2] == 'constant'), r" \
         "$work/cell_s.json" "$mode"; then
      ok "cell data --cell-data $mode: mpiexec -n 2 matches the sequential frames, migrated = TVoC"
    else
      bad "cell data --cell-data $mode: mpiexec -n 2 matches the sequential frames, migrated = TVoC"
      cat "$work/cell.err"
    fi
  done
  # (cell_s_0.pfm is the last mode's, to-points; without --cell-data the cells are constant.)
  "$pvr" --mesh "$shared/datasets/unstructured/can.vtu" --scalar EQPS --size 160x160 --view 30,20 \
    --out "$work/cell_c.pfm" >/dev/null 2>&1
  if [ -s "$work/cell_c.pfm" ] && ! cmp -s "$work/cell_s_0.pfm" "$work/cell_c.pfm"; then
    ok "constant and to-points cell data give different images"
  else
    bad "constant and to-points cell data give different images"
  fi
  # A .pvtu naming can.vtu as its one piece renders as can.vtu, under mpiexec too (rank 0 reads it).
  printf '<?xml version="1.0"?>\n<VTKFile type="PUnstructuredGrid" version="1.0"><PUnstructuredGrid>\n<Piece Source="%s"/>\n</PUnstructuredGrid></VTKFile>\n' \
    "$shared/datasets/unstructured/can.vtu" >"$work/can.pvtu"
  "$pvr" --mesh "$work/can.pvtu" --scalar EQPS --size 160x160 --view 30,20 --out "$work/pvtu_s.pfm" >/dev/null 2>&1
  if timeout 200 "$mpiexec" -n 2 "$pvr" --mesh "$work/can.pvtu" --scalar EQPS --size 160x160 --view 30,20 \
       --out "$work/pvtu_p.pfm" >/dev/null 2>&1 && cmp -s "$work/pvtu_s.pfm" "$work/cell_c.pfm" && cmp -s "$work/pvtu_s.pfm" "$work/pvtu_p.pfm"; then
    ok ".pvtu of one piece renders as its .vtu, under mpiexec -n 2 too"
  else
    bad ".pvtu of one piece renders as its .vtu, under mpiexec -n 2 too"
  fi
else
  echo "skip  cell-data runs: no can.vtu under PVR_SHARED_DIR='$shared'"
fi
usage_error "--cell-data bogus" --mesh "$work/x.vtu" --cell-data bogus
usage_error "--cell-data without --mesh" --cell-data constant
# PLOT3D under mpiexec: every rank reads its own chunk. A NaN in the last rank's part is reported
# by that rank and ends every rank; a truncated Q file is reported once, by rank 0.
if [ -n "$shared" ] && [ -f "$shared/datasets/plot3d/combxyz.bin" ]; then
  python3 - "$shared/datasets/plot3d/combxyz.bin" "$work/nanxyz.bin" <<'PY'
import struct, sys
data = bytearray(open(sys.argv[1], "rb").read())
ni, nj, nk = struct.unpack(">3i", data[:12])
p = ni * nj * nk - 10  # a node of the last k-plane: in the last rank's chunk
data[12 + 4 * p:16 + 4 * p] = struct.pack(">f", float("nan"))
open(sys.argv[2], "wb").write(data)
PY
  timeout 60 "$mpiexec" -n 2 "$pvr" --mesh "$work/nanxyz.bin" --q "$shared/datasets/plot3d/combq.bin" --size 64x64 \
    >"$work/out" 2>"$work/err"
  rc=$?
  if [ "$rc" -eq 1 ] && grep -q "pvr: rank 1: .*nanxyz.bin: XYZ data: node (i,j,k) = (.*) is not finite" "$work/err"; then
    ok "a NaN in rank 1's own PLOT3D chunk ends every rank with rank 1's message (exit 1)"
  else
    bad "a NaN in rank 1's own PLOT3D chunk: exit $rc"
  fi
  # A binary legacy VTK file is read in parts too: a NaN in the last point, which only rank 1's
  # cells use, is rank 1's to report; the frames equal the sequential ones bit for bit.
  python3 - "$shared/datasets/tet/comb_density.vtk" "$work/nan.vtk" <<'PY'
import struct, sys
data = bytearray(open(sys.argv[1], "rb").read())
head = b"POINTS 47025 float\n"
at = data.index(head) + len(head) + 47024 * 12 + 4
data[at:at + 4] = struct.pack(">f", float("nan"))
open(sys.argv[2], "wb").write(data)
PY
  timeout 60 "$mpiexec" -n 2 "$pvr" --mesh "$work/nan.vtk" --size 64x64 --frames 1 >"$work/out" 2>"$work/err"
  rc=$?
  if [ "$rc" -eq 1 ] && grep -q "pvr: rank 1: .*nan.vtk:5: POINTS: point 47024 is (.*), not finite" "$work/err"; then
    ok "a NaN in rank 1's part of a binary VTK file ends every rank with rank 1's message (exit 1)"
  else
    bad "a NaN in rank 1's part of a binary VTK file: exit $rc"
  fi
  "$pvr" --mesh "$shared/datasets/tet/comb_density.vtk" --size 120x120 --view "30,20;70,20" --out "$work/vseq.pfm" >"$work/out" 2>&1
  if timeout 120 "$mpiexec" -n 2 "$pvr" --mesh "$shared/datasets/tet/comb_density.vtk" --size 120x120 --view 30,20 \
       --frames 2 --rotate 40 --out "$work/vpar_%d.pfm" >"$work/out" 2>&1 &&
     cmp -s "$work/vseq.0.pfm" "$work/vpar_0.pfm" && cmp -s "$work/vseq.1.pfm" "$work/vpar_1.pfm"; then
    ok "mpiexec -n 2 over a binary VTK file read in parts: frames equal the sequential ones bit for bit"
  else
    bad "mpiexec -n 2 over a binary VTK file read in parts differs from the sequential frames"
  fi
  # Cells the transfer function makes transparent are dropped by every rank from its own chunk.
  tf="$(dirname "$0")/../bench/tf_transparent_below_0.3.txt"
  "$pvr" --mesh "$shared/datasets/plot3d/combxyz.bin" --q "$shared/datasets/plot3d/combq.bin" --tf "$tf" --size 160x160 \
    --view 30,20 --frames 2 --rotate 40 --out "$work/tseq_%d.pfm" >"$work/out" 2>&1
  if timeout 120 "$mpiexec" -n 2 "$pvr" --mesh "$shared/datasets/plot3d/combxyz.bin" --q "$shared/datasets/plot3d/combq.bin" \
       --tf "$tf" --size 160x160 --view 30,20 --frames 2 --rotate 40 --out "$work/tpar_%d.pfm" >"$work/out" 2>&1 &&
     grep -q "of 215040 cells visible" "$work/out" && grep -q " 0 missing cells" "$work/out" &&
     cmp -s "$work/tseq_0.pfm" "$work/tpar_0.pfm" && cmp -s "$work/tseq_1.pfm" "$work/tpar_1.pfm"; then
    ok "transparent cells left out under mpiexec -n 2 (PLOT3D read per rank): frames bit for bit"
  else
    bad "transparent cells left out under mpiexec -n 2 (PLOT3D read per rank)"
  fi
  head -c 100000 "$shared/datasets/plot3d/combq.bin" >"$work/shortq.bin"
  timeout 60 "$mpiexec" -n 2 "$pvr" --mesh "$shared/datasets/plot3d/combxyz.bin" --q "$work/shortq.bin" --size 64x64 \
    >"$work/out" 2>"$work/err"
  rc=$?
  if [ "$rc" -eq 1 ] && [ "$(grep -c "shortq.bin: Q data" "$work/err")" -eq 1 ] && grep -q "pvr: rank 0: " "$work/err"; then
    ok "a truncated PLOT3D Q file under mpiexec is reported once, by rank 0 (exit 1)"
  else
    bad "a truncated PLOT3D Q file under mpiexec: exit $rc"
  fi
fi
timeout 60 "$mpiexec" -n 2 "$pvr" --mesh "$(dirname "$0")/data/mesh/node_id_out_of_range.vtk" >"$work/out" 2>"$work/err"
rc=$?
if [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] && grep -q "pvr: rank 0: .*node_id_out_of_range.vtk" "$work/err"; then
  ok "a bad mesh on rank 0 ends every rank with the message (exit $rc)"
else
  bad "a bad mesh on rank 0 ends every rank with the message (exit $rc)"
fi
start=$(date +%s)
timeout 60 "$mpiexec" -n 2 "$pvr" --size 32768x32768 >"$work/out" 2>"$work/err"
rc=$?
if [ "$rc" -eq 2 ] && grep -q "GiB" "$work/err" && [ $(( $(date +%s) - start )) -lt 30 ]; then
  ok "an image too large for the machine ends every rank at once with the reason (exit 2)"
else
  bad "an image too large for the machine: exit $rc"
fi
timeout 60 "$mpiexec" -n 3 "$pvr" --mesh "$(dirname "$0")/data/mesh/two_tets_ascii.vtu" --size 32x32 >"$work/out" 2>"$work/err"
rc=$?
if [ "$rc" -eq 2 ] && grep -q "fewer than the ranks" "$work/err"; then
  ok "more ranks than cells exits 2 with the reason"
else
  bad "more ranks than cells: exit $rc"
fi
timeout 60 "$mpiexec" -n 2 "$pvr" --model hp1,hp2 >"$work/out" 2>"$work/err"
rc=$?
if [ "$rc" -eq 2 ] && grep -q "one of each" "$work/err"; then ok "two models under mpirun exit 2"; else bad "two models under mpirun exit $rc"; fi
usage_error "an --out pattern with two fields" --out "$work/x_%d_%d.png" --frames 2

"$pvr" --simulate 3 --frames 2 --size 200x200 --json >"$work/sim" 2>"$work/sim.err"
lines=$(grep -c '"model"' "$work/sim")
if [ "$lines" -eq 8 ]; then ok "--simulate prints one record per frame and model (auto, hp1, hp2, jagged)"; else bad "--simulate printed $lines records, expected 8"; fi
if command -v python3 >/dev/null; then
  if python3 - "$work/sim" <<'PY'
import json, sys
records = [json.loads(line) for line in open(sys.argv[1])]
hp1 = [r for r in records if r["model"] == "hp1"]
assert hp1 and all(r["km1"] == r["tvoc_bytes"] for r in hp1), hp1
auto = [r for r in records if r["model"] == "auto"]
assert auto and all(r["chosen"] and r["li_est"] <= r["li_bound"] + 1e-12 for r in auto), auto
assert all(r["chosen"] is None and r["li_bound"] is None for r in records if r["model"] != "auto")
PY
  then ok "--simulate: one-phase km1 equals TVoC, auto names its choice within its bound"; else bad "--simulate: one-phase km1 equals TVoC, auto's choice"; fi
fi

# --drop-replicas and --uniform-grid reach the simulation: kept replicas move less after the first
# frame, and on the aligned grid hp1 (same holders: replicas dropped) moves no more than jagged,
# whose regions do not depend on the grid.
for mode in kept dropped uniform; do
  case $mode in kept) flags="" ;; dropped) flags="--drop-replicas" ;; uniform) flags="--drop-replicas --uniform-grid" ;; esac
  "$pvr" --simulate 4 --frames 3 --size 160x160 --model hp1,jagged --no-true-load --json $flags >"$work/sim_$mode" 2>/dev/null
done
if command -v python3 >/dev/null; then
  if python3 - "$work/sim_kept" "$work/sim_dropped" "$work/sim_uniform" <<'PY'
import json, sys
kept, dropped, uniform = ([json.loads(line) for line in open(f)] for f in sys.argv[1:4])
def tvoc(records, model, first=0):
    return sum(r["tvoc_bytes"] for r in records if r["model"] == model and r["frame"] >= first)
assert tvoc(kept, "hp1", 1) < tvoc(dropped, "hp1", 1), "kept replicas"
for a, b in zip([r for r in dropped if r["model"] == "jagged"], [r for r in uniform if r["model"] == "jagged"]):
    assert a["tvoc_bytes"] == b["tvoc_bytes"], "jagged depends on the grid"
for h, j in zip([r for r in dropped if r["model"] == "hp1"], [r for r in dropped if r["model"] == "jagged"]):
    assert h["tvoc_bytes"] <= j["tvoc_bytes"], (h, j)
PY
  then ok "--simulate: --drop-replicas and --uniform-grid change what they should"; else bad "--simulate: --drop-replicas / --uniform-grid"; fi
fi

# --jagged-stripes K makes jagged's regions K horizontal bands (remap_tests checks their shape);
# here: the flags reach the models, and hp1's km1 stays its TVoC.
"$pvr" --simulate 4 --frames 2 --size 120x120 --model hp1,jagged --no-true-load --json >"$work/sim_p0" 2>/dev/null
"$pvr" --simulate 4 --frames 2 --size 120x120 --model hp1,jagged --no-true-load --json --jagged-stripes 4 \
  >"$work/sim_p4" 2>/dev/null
"$pvr" --simulate 4 --frames 2 --size 120x120 --model hp1,jagged --no-true-load --json --jagged-stripes 4 \
  --no-two-phase-start >"$work/sim_p4_jagged_only" 2>/dev/null
if command -v python3 >/dev/null; then
  if python3 - "$work/sim_p0" "$work/sim_p4" "$work/sim_p4_jagged_only" <<'PY'
import json, sys
p0, p4, p4j = ([json.loads(line) for line in open(f)] for f in sys.argv[1:4])
assert len(p0) == len(p4) == len(p4j) == 4
def of(records, model, field="tvoc_bytes"):
    return [r[field] for r in records if r["model"] == model]
assert of(p0, "jagged") != of(p4, "jagged"), "--jagged-stripes did not change jagged"
assert of(p4, "jagged") == of(p4j, "jagged"), "--no-two-phase-start changed jagged"
assert of(p4, "hp1") != of(p4j, "hp1"), "--no-two-phase-start did not change hp1"
assert of(p4j, "hp1") == of(p4j, "hp1", "km1"), "hp1's km1 is not its TVoC"
PY
  then ok "--simulate: --jagged-stripes and --no-two-phase-start reach the models"; else bad "--simulate: --jagged-stripes / --no-two-phase-start"; fi
fi
# --band-start: hp1 starts from the bands model's bands (and --band-eps loosens their bound); the
# bands model itself runs as --model bands.
"$pvr" --simulate 4 --frames 2 --size 120x120 --model hp1,bands --no-true-load --json --no-two-phase-start \
  >"$work/sim_b0" 2>/dev/null
"$pvr" --simulate 4 --frames 2 --size 120x120 --model hp1,bands --no-true-load --json --no-two-phase-start \
  --band-start --band-eps 0.2 >"$work/sim_b1" 2>/dev/null
if command -v python3 >/dev/null; then
  if python3 - "$work/sim_b0" "$work/sim_b1" <<'PY'
import json, sys
b0, b1 = ([json.loads(line) for line in open(f)] for f in sys.argv[1:3])
assert len(b0) == len(b1) == 4
of = lambda records, model, field="tvoc_bytes": [r[field] for r in records if r["model"] == model]
assert of(b0, "bands") == of(b1, "bands"), "--band-start changed the bands model"
assert of(b0, "hp1") != of(b1, "hp1"), "--band-start did not change hp1"
assert of(b1, "hp1") == of(b1, "hp1", "km1"), "hp1's km1 is not its TVoC"
PY
  then ok "--simulate: --band-start and --band-eps reach hp1, --model bands runs"; else bad "--simulate: --band-start / --model bands"; fi
fi
usage_error "--band-eps below 0" --simulate 4 --band-start --band-eps -0.1 --size 50x50
usage_error "--band-eps without --band-start" --simulate 4 --band-eps 0.1 --size 50x50
usage_error "--band-start without hp1" --simulate 4 --band-start --model jagged --size 50x50
usage_error "--band-start with --uniform-grid" --simulate 4 --band-start --uniform-grid --size 50x50
usage_error "--jagged-stripes that does not divide K" --simulate 4 --jagged-stripes 3 --size 50x50
usage_error "--jagged-stripes below 0" --simulate 4 --jagged-stripes -1 --size 50x50

"$pvr" --simulate 5 --frames 2 --size 120x100 --model hp1,jagged --no-true-load --regions "$work/sim_%d.png" >/dev/null 2>&1
if [ -s "$work/sim_0_hp1_inside-outside.png" ] && [ -s "$work/sim_1_jagged_inside-outside.png" ]; then
  ok "--simulate --regions writes a region map per frame and model"
else
  bad "--simulate --regions writes a region map per frame and model"
fi
usage_error "--regions without mpirun or --simulate" --regions "$work/x.png"

# --dump-hypergraph writes the hypergraph hp1 partitions per frame: |V| = screen cells + K, |E| =
# nets of the record, fmt 11, and a .fix file with the K processor vertices (last) fixed to 0..K-1.
"$pvr" --simulate 3 --frames 2 --size 120x100 --model hp1 --no-true-load --json \
  --dump-hypergraph "$work/dump_%d.hgr" >"$work/dump.json" 2>/dev/null
if python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
for r in (json.loads(line) for line in open(work + "/dump.json")):
    name = f"{work}/dump_{r['frame']}"
    nets, vertices, fmt = open(name + ".hgr").readline().split()
    fix = [int(x) for x in open(name + ".fix")]
    v = r["screen_cells"] + 3
    assert (int(nets), int(vertices), fmt) == (r["nets"], v, "11"), (nets, vertices, fmt, r)
    assert fix == [-1] * r["screen_cells"] + [0, 1, 2], fix[-5:]
PY
then ok "--simulate --dump-hypergraph writes hp1's hypergraph and its fixed processors per frame"
else bad "--simulate --dump-hypergraph writes hp1's hypergraph and its fixed processors per frame"
fi
usage_error "--dump-hypergraph without --simulate" --dump-hypergraph "$work/x.hgr"
usage_error "--dump-hypergraph without hp1" --simulate 3 --model jagged --dump-hypergraph "$work/x.hgr" --size 50x50
usage_error "--dump-hypergraph without .hgr" --simulate 3 --dump-hypergraph "$work/x.txt" --size 50x50

usage_error "an unknown flag" --bogus

# A .vti carries RGBA (the PFM's colour), intersections (the --counts PFM) and entry_depth (NaN
# exactly where no ray enters) as point arrays.
"$pvr" --size 48x40 --view 30,20 --out "$work/arrays.vti" >/dev/null 2>&1 &&
  "$pvr" --size 48x40 --view 30,20 --out "$work/arrays.pfm" --counts "$work/arrays_counts.pfm" >/dev/null 2>&1
# The point arrays of a .vti and the floats of a PFM, both bottom row first, for the checks below.
cat >"$work/vti_arrays.py" <<'PY'
import base64, re, struct
def arrays(path):
    out = {}
    for name, data in re.findall(r'Name="(\w+)" NumberOfComponents="\d" format="binary">\s*(\S+)\s*<', open(path).read()):
        raw = base64.b64decode(data)
        (count,) = struct.unpack("<Q", raw[:8])
        out[name] = struct.unpack("<%df" % (count // 4), raw[8:8 + count])
    return out
def pfm(path):
    d = open(path, "rb").read()
    end = 0
    for _ in range(3):
        end = d.index(b"\n", end) + 1
    return struct.unpack("<%df" % ((len(d) - end) // 4), d[end:])
PY
if PYTHONPATH="$work" python3 - "$work/arrays.vti" "$work/arrays.pfm" "$work/arrays_counts.pfm" <<'PY'
import math, sys
from vti_arrays import arrays as read_arrays, pfm
arrays = read_arrays(sys.argv[1])
rgb, counts = pfm(sys.argv[2]), pfm(sys.argv[3])
assert set(arrays) == {"RGBA", "intersections", "entry_depth"}, arrays.keys()
rgba = arrays["RGBA"]
n = 48 * 40
assert all(rgba[4 * i + c] == rgb[3 * i + c] for i in range(n) for c in range(3)), "RGBA differs from the PFM"
hits = arrays["intersections"]
assert all(hits[i] == counts[3 * i] for i in range(n)), "intersections differ from --counts"
depth = arrays["entry_depth"]
assert all(math.isnan(depth[i]) == (hits[i] == 0) for i in range(n)), "entry_depth is NaN elsewhere than where no ray enters"
assert all(d > 0 for d in depth if not math.isnan(d)), "a non-positive entry depth"
PY
then ok "a .vti carries RGBA, intersections and entry_depth"; else bad "a .vti carries RGBA, intersections and entry_depth"; fi

# Under mpiexec the .vti gets the rank that rendered each pixel; --regions and --simulate's
# --regions write the map as .vti too.
if timeout 120 "$mpiexec" -n 2 "$pvr" --size 48x40 --view 30,20 --out "$work/ranks.vti" --regions "$work/ranks_map.vti" \
     >/dev/null 2>&1 && "$pvr" --simulate 3 --frames 1 --size 48x40 --view 30,20 --regions "$work/sim_map.vti" >/dev/null 2>&1 &&
   PYTHONPATH="$work" python3 - "$work/ranks.vti" "$work/ranks_map.vti" "$work"/sim_map_hp1_*.vti <<'PY'
import sys
from vti_arrays import arrays
image, regions, sim = (arrays(p) for p in sys.argv[1:4])
rank = image["rank"]
assert set(rank) <= {-1.0, 0.0, 1.0} and {0.0, 1.0} <= set(rank), set(rank)
assert all(rank[i] >= 0 for i in range(len(rank)) if image["RGBA"][4 * i + 3] > 0), "a drawn pixel without a rank"
assert regions["rank"] == rank, "--regions and --out disagree on the ranks"
assert set(sim["rank"]) <= {-1.0, 0.0, 1.0, 2.0} and len(set(sim["rank"]) - {-1.0}) == 3, set(sim["rank"])
PY
then ok "the rank per pixel in .vti under mpiexec -n 2 and from --simulate --regions"; else bad "the rank per pixel in .vti under mpiexec -n 2 and from --simulate --regions"; fi

# --write-mesh: the mesh as read, which renders the same image when read back; with --simulate the
# visible cells with the cell arrays cluster and owner, which pvr renders as cell data.
if "$pvr" --write-mesh "$work/scene.vtu" --size 48x40 --view 30,20 --tf scene --out "$work/scene_a.pfm" >/dev/null 2>&1 &&
   "$pvr" --mesh "$work/scene.vtu" --size 48x40 --view 30,20 --tf scene --out "$work/scene_b.pfm" >/dev/null 2>&1 &&
   cmp -s "$work/scene_a.pfm" "$work/scene_b.pfm"; then
  ok "--write-mesh writes a .vtu that renders the same image"
else
  bad "--write-mesh writes a .vtu that renders the same image"
fi
if "$pvr" --simulate 3 --frames 1 --size 48x40 --write-mesh "$work/sim.vtu" >/dev/null 2>&1 &&
   grep -q 'Name="cluster"' "$work/sim.vtu" && grep -q 'Name="owner"' "$work/sim.vtu" &&
   "$pvr" --mesh "$work/sim.vtu" --scalar owner --size 16x16 --out "$work/owner.png" >/dev/null 2>&1; then
  ok "--simulate --write-mesh adds the cell arrays cluster and owner"
else
  bad "--simulate --write-mesh adds the cell arrays cluster and owner"
fi
usage_error "--write-mesh to a .vtk" --write-mesh "$work/mesh.vtk"

# ParaView's camera: the text form and a .pvcc file give the same image, under mpiexec too; a
# camera inside the mesh, a malformed one, or one beside --view exits 2 with the reason.
camera="0,0,8;0,0,0;0,1,0;30"
if "$pvr" --size 96x72 --camera "$camera" --out "$work/camera.pfm" >/dev/null 2>&1; then
  cat >"$work/camera.pvcc" <<'PVCC'
<?xml version="1.0"?>
<PVCameraConfiguration description="ParaView camera configuration" version="1.0">
  <Proxy group="views" type="RenderView" id="4545" servers="21">
    <Property name="CameraPosition" id="4545.CameraPosition" number_of_elements="3">
      <Element index="0" value="0"/>
      <Element index="1" value="0"/>
      <Element index="2" value="8"/>
    </Property>
    <Property name="CameraFocalPoint" id="4545.CameraFocalPoint" number_of_elements="3">
      <Element index="0" value="0"/>
      <Element index="1" value="0"/>
      <Element index="2" value="0"/>
    </Property>
    <Property name="CameraViewUp" id="4545.CameraViewUp" number_of_elements="3">
      <Element index="0" value="0"/>
      <Element index="1" value="1"/>
      <Element index="2" value="0"/>
    </Property>
    <Property name="CameraViewAngle" id="4545.CameraViewAngle" number_of_elements="1">
      <Element index="0" value="30"/>
    </Property>
    <Property name="CameraParallelProjection" id="4545.CameraParallelProjection" number_of_elements="1">
      <Element index="0" value="0"/>
    </Property>
  </Proxy>
</PVCameraConfiguration>
PVCC
  "$pvr" --size 96x72 --camera "$work/camera.pvcc" --out "$work/camera_file.pfm" >/dev/null 2>&1
  if cmp -s "$work/camera.pfm" "$work/camera_file.pfm"; then ok "--camera text and .pvcc give the same image"; else bad "--camera text and .pvcc give the same image"; fi
  if timeout 120 "$mpiexec" -n 2 "$pvr" --size 96x72 --camera "$camera" --out "$work/camera_np2.pfm" >/dev/null 2>&1 &&
     cmp -s "$work/camera.pfm" "$work/camera_np2.pfm"; then
    ok "--camera under mpiexec -n 2 gives the sequential image bit for bit"
  else
    bad "--camera under mpiexec -n 2 gives the sequential image bit for bit"
  fi
else
  bad "--camera renders"
fi
usage_error "--camera with --view" --camera "$camera" --view 30,20
usage_error "--camera with --simulate" --camera "$camera" --simulate 4
usage_error "--camera with three numbers missing" --camera "0,0,8;0,0,0"
usage_error "--camera inside the mesh" --camera "0,0,0;0,0,-1;0,1,0"
"$pvr" --camera "0,0,8;0,0,0;0,0,1" >/dev/null 2>"$work/camera.err"
if grep -q "parallel to the view direction" "$work/camera.err" && [ "$(wc -l <"$work/camera.err")" -ge 1 ]; then
  ok "--camera with view-up along the view direction names the problem"
else
  bad "--camera with view-up along the view direction names the problem ($(head -c 200 "$work/camera.err"))"
fi
usage_error "--simulate 0" --simulate 0

# Memory exhausted (K far beyond the mesh, in 1.5 GB of address space): one line, exit 1, no crash.
(ulimit -v 1500000; timeout 120 "$pvr" --simulate 20000 --frames 1 --no-true-load) >/dev/null 2>"$work/oom.err"
rc=$?
if [ "$rc" -eq 1 ] && [ "$(wc -l <"$work/oom.err")" -eq 1 ] && grep -q "^pvr: out of memory" "$work/oom.err"; then
  ok "running out of memory ends with one line and exit 1"
else
  bad "running out of memory ends with one line and exit 1 (exit $rc: $(head -c 200 "$work/oom.err"))"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
