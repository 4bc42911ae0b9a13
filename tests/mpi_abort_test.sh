#!/usr/bin/env bash
# A failure on one rank must end every rank quickly with a non-zero code and the message, never a
# deadlock. Usage: mpi_abort_test.sh MPIEXEC PROBE
set -u
mpiexec=$1
probe=$2
err=$(mktemp)
trap 'rm -f "$err"' EXIT
passed=0
for mode in plain mid-frame; do
  start=$(date +%s)
  timeout 60 "$mpiexec" -n 2 "$probe" "$mode" 2>"$err"
  rc=$?
  elapsed=$(( $(date +%s) - start ))
  if [ "$rc" -eq 124 ]; then echo "FAIL ($mode): the run hung (killed by timeout after 60 s)"; exit 1; fi
  if [ "$rc" -eq 0 ]; then echo "FAIL ($mode): exit code 0 after a failure on rank 1"; exit 1; fi
  if ! grep -q "mpi_abort_probe: rank 1: simulated failure reading mesh.vtk" "$err"; then
    echo "FAIL ($mode): the message with the rank is missing; stderr was:"; cat "$err"; exit 1
  fi
  echo "ok ($mode): all ranks ended with exit code $rc after ${elapsed} s, message: $(grep -m1 'rank 1' "$err")"
  passed=$((passed + 1))
done
echo "$passed passed, 0 failed"
