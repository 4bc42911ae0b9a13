#!/usr/bin/env python3
"""Meshes a hundred times larger than the shared ones: per size, read+build time, peak memory and
bytes per tetrahedron, the walk's steps per second on one core for midpoint and exact, and with
--mpi the frame time under `mpiexec -n 2` against `-n 1` (from the second frame on; -n 1 is the
sequential renderer) and the largest share of the cells a rank holds.

  python3 bench/big_mesh_bench.py [--build build] [--pvr A --pvr B] [--scratch /tmp/pvr_big] [--factors 1,2,4]
                                  [--tet-levels 1,2] [--runs 3] [--size 1200x1200] [--mpi]
                                  [--markdown FILE]

The meshes are refined copies of the shared data, written by build/bench/refine_mesh into the
scratch folder (never into the repository) when missing: the Combustion chamber's PLOT3D pair
refined trilinearly FACTOR times per axis (factor 1 is the shared file itself; 2, 4, 6 give 1.7 M,
13.8 M and 46 M tets) and its tetrahedral VTK file with every tet split into 8, LEVELS times.
Every run is `pvr --json --threads 1` at view 30,20; a figure is the median over --runs runs.
Peak memory is the largest resident set of the process (of any rank under mpiexec), measured by
the operating system (wait4). Steps per second are the walk's: ray-cell steps over the walk time.
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--build", default="build")
ap.add_argument("--pvr", action="append", help="pvr binaries to compare, run interleaved (default: BUILD/apps/pvr)")
ap.add_argument("--scratch", default="/tmp/pvr_big")
ap.add_argument("--shared", default=str(pathlib.Path(__file__).resolve().parent.parent.parent / "shared"))
ap.add_argument("--factors", default="1,2,4", help="PLOT3D refinement factors per axis (1: the shared pair)")
ap.add_argument("--tet-levels", default="1,2", help="8-way splits of the tetrahedral VTK file (empty: none)")
ap.add_argument("--runs", type=int, default=3)
ap.add_argument("--size", default="1200x1200")
ap.add_argument("--integrators", default="midpoint,exact")
ap.add_argument("--mpi", action="store_true", help="also time mpiexec -n 1 and -n 2 (3 frames of 20 deg)")
ap.add_argument("--frames", type=int, default=3)
ap.add_argument("--mpi-flags", default="", help="more pvr flags for the mpiexec runs, e.g. '--release-owned --clusters 2000'")
ap.add_argument("--markdown", help="write the table to this file too")
args = ap.parse_args()

build = pathlib.Path(args.build)
binaries = args.pvr or [str(build / "apps" / "pvr")]
refine = str(build / "bench" / "refine_mesh")
scratch = pathlib.Path(args.scratch)
scratch.mkdir(parents=True, exist_ok=True)
datasets = pathlib.Path(args.shared) / "datasets"
if not datasets.is_dir():
    sys.exit(f"big_mesh_bench: {datasets} not found (give --shared)")


def meshes():
    """(label, pvr mesh flags) per size, generating what is missing."""
    xyz, q = datasets / "plot3d" / "combxyz.bin", datasets / "plot3d" / "combq.bin"
    for f in [int(x) for x in args.factors.split(",") if x]:
        if f == 1:
            yield "Combustion PLOT3D", ["--mesh", str(xyz), "--q", str(q)]
            continue
        prefix = scratch / f"comb{f}"
        if not (scratch / f"comb{f}q.bin").exists():
            subprocess.run([refine, "plot3d", str(xyz), str(q), str(f), str(prefix)], check=True, stdout=subprocess.DEVNULL)
        yield f"Combustion PLOT3D x{f}", ["--mesh", f"{prefix}xyz.bin", "--q", f"{prefix}q.bin"]
    vtk = datasets / "tet" / "comb_density.vtk"
    for level in [int(x) for x in args.tet_levels.split(",") if x]:
        out = scratch / f"comb_tet{8 ** level}.vtk"
        if not out.exists():
            subprocess.run([refine, "tets", str(vtk), str(level), str(out)], check=True, stdout=subprocess.DEVNULL)
        yield f"Combustion VTK tets x{8 ** level}", ["--mesh", str(out)]


def peak_mb(cmd):
    """Runs cmd and returns (JSON lines, peak resident MB of the largest process it waited for)."""
    pid = os.fork()
    if pid == 0:
        fd = os.open(str(scratch / "run.out"), os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(fd, 1)
        err = os.open(str(scratch / "run.err"), os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(err, 2)
        os.execvp(cmd[0], cmd)
    _, status, usage = os.wait4(pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"big_mesh_bench: {' '.join(cmd)} failed:\n{(scratch / 'run.err').read_text()}")
    lines = [json.loads(line) for line in (scratch / "run.out").read_text().splitlines() if line.startswith("{")]
    return lines, usage.ru_maxrss / 1024.0


def median(values):
    return statistics.median(values) if values else float("nan")


rows = []
for label, flags in meshes():
    samples = {b: {"read": [], "peak": [], "rates": {}} for b in binaries}
    cells = nodes = 0
    for integrator in args.integrators.split(","):
        for _ in range(args.runs):
            for pvr in binaries:  # interleaved, so that every binary sees the same machine load
                lines, mb = peak_mb([pvr, *flags, "--size", args.size, "--view", "30,20", "--threads", "1", "--json",
                                     "--integrator", integrator])
                frame = lines[0]
                cells, nodes = frame["cells"], frame["nodes"]
                samples[pvr]["read"].append(frame["read_s"])
                samples[pvr]["peak"].append(mb)
                samples[pvr]["rates"].setdefault(integrator, []).append(frame["steps"] / frame["walk_s"] / 1e6)
    for pvr in binaries:
        got = samples[pvr]
        row = {"mesh": label + (f" ({pvr})" if len(binaries) > 1 else ""), "tets": cells, "nodes": nodes,
               "read_s": median(got["read"]), "peak_mb": max(got["peak"]), "bytes_per_tet": max(got["peak"]) * 2 ** 20 / cells}
        for integrator, r in got["rates"].items():
            row[f"{integrator}_msteps"] = median(r)
        if args.mpi:
            mpi = [*flags, "--size", args.size, "--view", "30,20", "--threads", "1", "--json", "--frames", str(args.frames),
                   "--rotate", "20", *args.mpi_flags.split()]
            times, held, mpi_peak = {}, [], {}
            for _ in range(args.runs):
                for k in (1, 2):
                    lines, mb = peak_mb(["mpiexec", "-n", str(k), pvr, *mpi])
                    # From the second frame on: the first one distributes the mesh.
                    times.setdefault(k, []).append(sum(f["t_frame"] for f in lines[1:]))
                    mpi_peak[k] = max(mpi_peak.get(k, 0), mb)
                    if k == 2:
                        held.append(max(max(f["rank_cells"]) for f in lines[1:]) / cells)
            row["n2_over_n1"] = median(times[2]) / median(times[1])
            row["held_share"] = max(held)
            row["rank_peak_mb"] = mpi_peak[2]
        rows.append(row)
        print(json.dumps(row), flush=True)

header = ["mesh", "tets", "nodes", "read+build [s]", "peak [MB]", "B/tet"] + \
         [f"{i} [Msteps/s]" for i in args.integrators.split(",")]
if args.mpi:
    header += ["-n 2 / -n 1 frame", "held by a rank", "rank peak [MB]"]
lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
for r in rows:
    cols = [r["mesh"], f"{r['tets']:,}", f"{r['nodes']:,}", f"{r['read_s']:.2f}", f"{r['peak_mb']:.0f}",
            f"{r['bytes_per_tet']:.0f}"] + [f"{r[f'{i}_msteps']:.1f}" for i in args.integrators.split(",")]
    if args.mpi:
        cols += [f"{r['n2_over_n1']:.2f}", f"{r['held_share']:.2f}", f"{r['rank_peak_mb']:.0f}"]
    lines.append("| " + " | ".join(cols) + " |")
table = "\n".join(lines)
print(f"\n{args.size}, view 30,20, one thread, median of {args.runs} runs\n")
print(table)
if args.markdown:
    pathlib.Path(args.markdown).write_text(table + "\n")
