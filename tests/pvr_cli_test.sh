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

"$pvr" --size 160x120 --view 30,20 --out "$work/seq.pfm" >/dev/null 2>&1 || bad "sequential render"
for np in 2 3 4; do
  if timeout 120 "$mpiexec" -n "$np" "$pvr" --size 160x120 --view 30,20 --out "$work/np$np.pfm" >/dev/null 2>&1 &&
     cmp -s "$work/seq.pfm" "$work/np$np.pfm"; then
    ok "mpiexec -n $np gives the sequential image bit for bit"
  else
    bad "mpiexec -n $np gives the sequential image bit for bit"
  fi
done

timeout 60 "$mpiexec" -n 2 "$pvr" --mesh "$work/missing.vtk" >"$work/out" 2>"$work/err"
rc=$?
if [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] && grep -q "pvr: rank [01]: .*missing.vtk" "$work/err"; then
  ok "a missing mesh under mpiexec ends every rank with the message (exit $rc)"
else
  bad "a missing mesh under mpiexec ends every rank with the message (exit $rc)"
fi

"$pvr" --simulate 3 --frames 2 --size 200x200 --json >"$work/sim" 2>"$work/sim.err"
lines=$(grep -c '"model"' "$work/sim")
if [ "$lines" -eq 6 ]; then ok "--simulate prints one record per frame and model"; else bad "--simulate printed $lines records, expected 6"; fi
if command -v python3 >/dev/null; then
  if python3 - "$work/sim" <<'PY'
import json, sys
records = [json.loads(line) for line in open(sys.argv[1])]
hp1 = [r for r in records if r["model"] == "hp1"]
assert hp1 and all(r["km1"] == r["tvoc_bytes"] for r in hp1), hp1
PY
  then ok "--simulate: one-phase km1 equals TVoC"; else bad "--simulate: one-phase km1 equals TVoC"; fi
fi

"$pvr" --bogus >/dev/null 2>&1
rc=$?
if [ "$rc" -eq 2 ]; then ok "an unknown flag exits 2"; else bad "an unknown flag exits $rc"; fi
"$pvr" --simulate 0 >/dev/null 2>&1
rc=$?
if [ "$rc" -eq 2 ]; then ok "--simulate 0 exits 2"; else bad "--simulate 0 exits $rc"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
