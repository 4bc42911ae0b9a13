#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# Render benchmark for the targets (python3 standard library only): runs `pvr --json`
# several times per setting on Blunt Fin and Combustion chamber at 800x800 and 1200x1200, one core
# (or --threads 2: both cores, against VTK's and ParaView's two-thread / two-process figures),
# and prints per setting the median render time, samples (sum of I_xy) and steps per second, and
# the ratio to the reference times of datasets/REFERENCE.md, which is parsed at run time. Views
# follow that file: VTK's time is the median over three views (along +z, along +y, an oblique one,
# here 0,0; 0,90; 30,30 by default), ParaView's is of the +z view alone:
#   * vtk: VTK's software ray caster, 1 thread, same data set and image size (target for exact: <= 1/3)
#   * pv:  ParaView's projected tetra at 800x800 (target for midpoint: < 1)
# Several binaries (--pvr A --pvr B) are run interleaved, run by run, so that a before/after
# comparison sees the same machine load. Timing on a shared machine is noisy: take the medians.
# The two vCPUs of this machine do not run at the same speed (up to 1.5x apart, and which one is
# slow changes over the day): --cores 0,1 pins every run to each core in turn (taskset) and reports
# each core as its own row, so a figure says which core it was measured on.
#
#   bench/render_bench.py [--pvr BUILD/apps/pvr ...] [--cores 0,1] [--runs 5] [--sizes 800x800,1200x1200] [--threads 1|2]
#                         [--integrators midpoint,exact] [--datasets bluntfin,comb] [--views "0,0;0,90;30,30"] [--csv FILE]
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys

from markdown_tables import table_rows

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DEFAULT_SHARED = os.path.join(os.path.dirname(ROOT), "shared")

DATASETS = {  # key: (REFERENCE.md name, grid file, Q file)
    "bluntfin": ("Blunt Fin", "bluntfinxyz.bin", "bluntfinq.bin"),
    "comb": ("Combustion chamber", "combxyz.bin", "combq.bin"),
}


def parse_reference(path, threads=1):
    """Returns ({(dataset, 'WxH'): vtk seconds}, {dataset: ParaView projected tetra seconds}): with one
    thread VTK's 1-thread column and ParaView's default (one process), with two VTK's 2-thread column
    and ParaView's 2 MPI processes; nothing for other counts."""
    vtk, paraview = {}, {}
    vtk_column = {1: "1 thread [s]", 2: "2 threads [s]"}.get(threads)
    for row in table_rows(path):
        name = row.get("data set")
        if name is None:
            continue
        if "image" in row and vtk_column in row:
            size = row["image"].replace("×", "x").replace(" ", "")
            vtk[(name, size)] = float(row[vtk_column])
        for key, value in row.items():
            two = "2 mpi processes" in key
            if key.startswith("projected tetra") and (threads == 1 and key.startswith("projected tetra (paraview") or
                                                      threads == 2 and two):
                paraview[name] = float(value)
    return vtk, paraview


def run_once(pvr, core, shared, dataset, size, integrator, views, threads=1):
    """One process (pinned to `core` unless None): a warm-up frame at the first view, then one frame per
    view; {view: frame record}."""
    _, xyz, q = DATASETS[dataset]
    d = os.path.join(shared, "datasets", "plot3d")
    pin = ["taskset", "-c", str(core)] if core is not None else []
    cmd = pin + [pvr, "--mesh", os.path.join(d, xyz), "--q", os.path.join(d, q), "--size", size,
           "--integrator", integrator, "--view", ";".join([views[0]] + views), "--json", "--threads", str(threads)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    frames = [json.loads(line) for line in out.strip().splitlines() if line.startswith("{")]
    return dict(zip(views, frames[1:]))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--pvr", action="append", help="pvr binary (repeat to compare several)")
    ap.add_argument("--shared", default=DEFAULT_SHARED)
    ap.add_argument("--cores", help="comma-separated cores: pin each run to each of them in turn (taskset)")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--sizes", default="800x800,1200x1200")
    ap.add_argument("--integrators", default="midpoint,exact")
    ap.add_argument("--datasets", default="bluntfin,comb")
    ap.add_argument("--views", default="0,0;0,90;30,30",
                    help="views as REFERENCE.md measures VTK (along +z, along +y, an oblique one); the first is "
                         "ParaView's view (its ratio uses that view alone), the VTK ratio the median over all")
    ap.add_argument("--csv", help="also write the table as CSV")
    ap.add_argument("--threads", type=int, default=1,
                    help="pvr --threads (default 1, against VTK with 1 thread and ParaView with 1 process; with 2, "
                         "against VTK with 2 threads and ParaView with 2 MPI processes)")
    args = ap.parse_args()
    binaries = args.pvr or [os.path.join(ROOT, "build", "apps", "pvr")]
    cores = [int(c) for c in args.cores.split(",")] if args.cores else [None]
    pvrs = [(b, c) for b in binaries for c in cores]  # one configuration per binary and core
    views = [v for v in args.views.split(";") if v]
    vtk, paraview = parse_reference(os.path.join(args.shared, "datasets", "REFERENCE.md"), args.threads)

    rows = []
    for dataset in args.datasets.split(","):
        name = DATASETS[dataset][0]
        for size in args.sizes.split(","):
            for integrator in args.integrators.split(","):
                runs = {p: [] for p in pvrs}
                for _ in range(args.runs):
                    for p in pvrs:  # interleaved: every binary sees the same load
                        runs[p].append(run_once(p[0], p[1], args.shared, dataset, size, integrator, views, args.threads))
                for p in pvrs:
                    # per view the median over runs, then (as REFERENCE.md) the median over the views
                    per_view = {v: statistics.median(r[v]["time_s"] for r in runs[p]) for v in views}
                    t = statistics.median(per_view.values())
                    t_first = per_view[views[0]]
                    fs = [r[views[0]] for r in runs[p]]
                    samples = fs[0]["samples"]
                    steps = fs[0]["steps"]
                    ref_vtk = vtk.get((name, size))
                    ref_pv = paraview.get(name) if size == "800x800" else None
                    rows.append({
                        "pvr": p[0], "core": "" if p[1] is None else p[1], "dataset": name, "size": size, "integrator": integrator, "runs": len(fs),
                        "median_s": t, "first_view_s": t_first,
                        "per_view_s": " ".join(f"{v}:{per_view[v]:.3f}" for v in views),
                        "setup_s": statistics.median(f["setup_s"] for f in fs),
                        "samples": samples, "samples_per_s": samples / t_first, "steps_per_s": steps / t_first,
                        "lost_rays": max(r[v]["lost_rays"] for r in runs[p] for v in views),
                        "vs_vtk": t / ref_vtk if ref_vtk else None,
                        "vs_paraview": t_first / ref_pv if ref_pv else None,
                    })
                    print_row(rows[-1], len(binaries) > 1, args.cores is not None)
                    sys.stdout.flush()
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)


HEADER_PRINTED = []


def print_row(r, show_binary, show_core):
    if not HEADER_PRINTED:
        print("median s: median over the views of each view's median over runs (VTK's protocol); view 1 s: the "
              "first view alone (ParaView's); samples and rates at the first view")
        print(f"{'data set':19s} {'size':9s} {'integrator':10s} {'median s':>8s} {'view 1 s':>8s} {'setup s':>7s} "
              f"{'samples':>10s} {'Msamples/s':>10s} {'Msteps/s':>8s} {'/VTK':>6s} {'/PV':>6s} lost  per view"
              + ("  core" if show_core else "") + ("  binary" if show_binary else ""))
        HEADER_PRINTED.append(True)
    fmt = lambda x: f"{x:6.2f}" if x is not None else "     -"
    print(f"{r['dataset']:19s} {r['size']:9s} {r['integrator']:10s} {r['median_s']:8.3f} {r['first_view_s']:8.3f} "
          f"{r['setup_s']:7.3f} {r['samples']:10d} {r['samples_per_s'] / 1e6:10.2f} {r['steps_per_s'] / 1e6:8.2f} "
          f"{fmt(r['vs_vtk'])} {fmt(r['vs_paraview'])} {r['lost_rays']:4d}  {r['per_view_s']}"
          + (f"  {r['core']:4}" if show_core else "") + (f"  {r['pvr']}" if show_binary else ""))


if __name__ == "__main__":
    main()
