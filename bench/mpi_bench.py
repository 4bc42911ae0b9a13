#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# Frame time of `mpiexec -n K pvr` against `-n 1` in one script run: for each data set and image
# size, runs alternate between the rank counts (so both see the same machine load), every run
# renders the same sequence of views, and the median frame time per rank count and the ratio to
# -n 1 are printed, beside ParaView's 2-process figure from ../shared/datasets/REFERENCE.md
# (parsed at run time). Standard library only.
#
#   bench/mpi_bench.py [--ranks 1,2] [--sizes 800,1200] [--runs 3] [--integrator midpoint]
import argparse
import json
import os
import re
import statistics
import subprocess

from markdown_tables import table_rows

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = {"Blunt Fin": "bluntfin", "Combustion chamber": "comb"}
VIEWS = "0,0;30,0;60,0;90,0;120,0"


def paraview_two_process(shared):
    """{data set: seconds} from the 'Projected tetra, 2 MPI processes' column of REFERENCE.md."""
    figures = {}
    for row in table_rows(os.path.join(shared, "datasets", "REFERENCE.md")):
        for key, value in row.items():
            match = re.match(r"[0-9.]+", value)
            if "2 mpi processes" in key and row.get("data set") in DATA and match:
                figures[row["data set"]] = float(match.group())
    return figures


def frame_times(pvr, mpiexec, ranks, data, size, integrator, shared):
    plot3d = os.path.join(shared, "datasets", "plot3d")
    cmd = [mpiexec, "-n", str(ranks), pvr, "--mesh", os.path.join(plot3d, data + "xyz.bin"), "--q",
           os.path.join(plot3d, data + "q.bin"), "--size", f"{size}x{size}", "--view", VIEWS,
           "--integrator", integrator, "--json"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return [json.loads(line)["time_s"] for line in out.splitlines() if line.startswith("{")]


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--pvr", default=os.path.join(REPO, "build", "apps", "pvr"))
    p.add_argument("--mpiexec", default="mpiexec")
    p.add_argument("--shared", default=os.path.normpath(os.path.join(REPO, "..", "shared")))
    p.add_argument("--ranks", default="1,2")
    p.add_argument("--sizes", default="800,1200")
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--integrator", default="midpoint")
    a = p.parse_args()
    ranks = [int(r) for r in a.ranks.split(",")]
    sizes = [int(s) for s in a.sizes.split(",")]
    reference = paraview_two_process(a.shared)
    print(f"pvr under mpiexec, {a.integrator}, views {VIEWS}, {a.runs} runs per rank count (interleaved); "
          "median frame time [s]")
    print(f"{'data set':<20} {'image':>9} " + " ".join(f"{'-n ' + str(r):>8}" for r in ranks) +
          " " + " ".join(f"{'ratio ' + str(r):>9}" for r in ranks[1:]) + f" {'ParaView 2p':>12}")
    for name, data in DATA.items():
        for size in sizes:
            times = {r: [] for r in ranks}
            for _ in range(a.runs):
                for r in ranks:
                    times[r] += frame_times(a.pvr, a.mpiexec, r, data, size, a.integrator, a.shared)
            med = {r: statistics.median(times[r]) for r in ranks}
            ratios = " ".join(f"{med[r] / med[ranks[0]]:>9.2f}" for r in ranks[1:])
            pv = f"{reference[name]:.2f}" if size == 800 and name in reference else "-"
            print(f"{name:<20} {size:>4}x{size:<4} " + " ".join(f"{med[r]:>8.3f}" for r in ranks) + f" {ratios} {pv:>12}")


if __name__ == "__main__":
    main()
