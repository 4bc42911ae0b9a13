#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# Benchmarks hgpart against the reference figures in the shared REFERENCE.md. Runs
# `hgpart FILE -k K -e EPS --seed S --preset P --json` over instances x k x seeds x presets (plus
# the fixed-vertex run of ibm01 with ibm01.k4.p1.fix at k = 4), then prints one table per preset:
# best and mean km1, worst imbalance, whether every run was feasible, the median partitioning
# time, and, where REFERENCE.md has a KaHyPar row, our best km1 and median time relative to
# KaHyPar's. The reference table is parsed at run time, never copied here, so updating the
# markdown updates the comparison. Standard library only.
#
#   bench/partitioner_bench.py                           # everything (takes a while)
#   bench/partitioner_bench.py --presets default --ks 2,4 --seeds 1
#   bench/partitioner_bench.py --presets default --mode direct
#   bench/partitioner_bench.py --csv results.csv --runs-csv runs.csv
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import time

from markdown_tables import table_rows

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_INSTANCES = ["ISPD98_ibm01.hgr", "delaunay_n15.graph.hgr"]
FIXED_INSTANCE = "ISPD98_ibm01.hgr"
FIXED_FILE = "ibm01.k4.p1.fix"
FIXED_K = 4


def int_list(text):
    try:
        return [int(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got '{text}'")


def str_list(text):
    return [x.strip() for x in text.split(",") if x.strip()]


def parse_args():
    p = argparse.ArgumentParser(description="Benchmark hgpart --json against the KaHyPar figures of REFERENCE.md.")
    p.add_argument("--hgpart", default=os.path.join(REPO, "build", "apps", "hgpart"),
                   help="hgpart binary (default: %(default)s)")
    p.add_argument("--shared", default=os.path.normpath(os.path.join(REPO, "..", "shared")),
                   help="shared data directory holding hypergraphs/ (default: %(default)s)")
    p.add_argument("--instances", type=str_list, default=DEFAULT_INSTANCES,
                   help="comma-separated .hgr names in SHARED/hypergraphs (default: %(default)s)")
    p.add_argument("--ks", type=int_list, default=[2, 4, 8, 16, 32, 64], help="default: 2,4,8,16,32,64")
    p.add_argument("--seeds", type=int_list, default=[1, 2, 3], help="default: 1,2,3")
    p.add_argument("--presets", type=str_list, default=["fast", "default", "quality"],
                   help="default: fast,default,quality")
    p.add_argument("--eps", type=float, default=0.03, help="default: %(default)s")
    p.add_argument("--mode", choices=["recursive", "direct"], default="recursive",
                   help="hgpart -m (default: %(default)s)")
    p.add_argument("--no-fixed", action="store_true", help=f"skip the {FIXED_FILE} run")
    p.add_argument("--timeout", type=float, default=1800.0, help="seconds per run (default: %(default)s)")
    p.add_argument("--csv", help="write one row per preset, instance and k to this file")
    p.add_argument("--runs-csv", help="write one row per single run to this file")
    return p.parse_args()


# ---------------------------------------------------------------------------------------------
# REFERENCE.md
# ---------------------------------------------------------------------------------------------

def parse_reference(path):
    """Maps (instance label, k) to {'best': int, 'mean': float, 'time': float} for KaHyPar.

    The label is the first column as written, e.g. "ISPD98_ibm01.hgr" or
    "ISPD98_ibm01.hgr with ibm01.k4.p1.fix". Columns are found by their header names.
    """
    reference = {}
    for row in table_rows(path):
        def cell(*words):
            for name, value in row.items():
                if all(w in name for w in words) and "mt-kahypar" not in name:
                    return value
            return None

        instance, k, best = cell("instance"), row.get("k"), cell("kahypar", "best")
        if None in (instance, k, best):
            continue
        try:
            entry = {"best": int(best.replace(",", ""))}
            for key, words in (("mean", ("kahypar", "mean")), ("time", ("kahypar", "t [s]"))):
                value = cell(*words)
                if value is not None:
                    entry[key] = float(value.replace(",", ""))
            reference[(instance, int(k))] = entry
        except ValueError:
            continue
    return reference


# ---------------------------------------------------------------------------------------------
# Running hgpart
# ---------------------------------------------------------------------------------------------

def run_one(args, instance_path, k, seed, preset, fix_path=None):
    cmd = [args.hgpart, instance_path, "-k", str(k), "-e", str(args.eps), "--seed", str(seed),
           "--preset", preset, "-m", args.mode, "--json"]
    if fix_path:
        cmd += ["-f", fix_path]
    start = time.monotonic()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
    except subprocess.TimeoutExpired:
        return {"error": f"timeout after {args.timeout:.0f} s"}
    wall = time.monotonic() - start
    if proc.returncode not in (0, 3):
        message = proc.stderr.strip().splitlines()[0] if proc.stderr.strip() else ""
        return {"error": f"exit {proc.returncode}: {message}"}
    try:
        result = json.loads(proc.stdout)
    except json.JSONDecodeError as e:
        return {"error": f"bad JSON ({e}): {proc.stdout[:200]!r}"}
    result["exit"] = proc.returncode
    result["wall_s"] = wall
    return result


def geometric_mean(values):
    values = [v for v in values if v > 0]
    return math.exp(sum(math.log(v) for v in values) / len(values)) if values else float("nan")


def fmt_ratio(x):
    return "-" if x is None or math.isnan(x) else f"{x:.3f}"


def print_table(preset, groups):
    print(f"\n== preset {preset} ==")
    head = ["instance", "k", "km1 best", "km1 mean", "max imb", "feasible", "median t [s]",
            "km1/KaHyPar", "t/KaHyPar"]
    rows = []
    for g in groups:
        rows.append([g["label"], str(g["k"]), str(g["best"]) if g["best"] is not None else "-",
                     f"{g['mean']:.1f}" if g["mean"] is not None else "-",
                     f"{g['max_imbalance']:.4f}" if g["max_imbalance"] is not None else "-",
                     ("yes" if g["all_feasible"] else "NO") + (f" ({g['errors']} errors)" if g["errors"] else ""),
                     f"{g['median_time']:.3f}" if g["median_time"] is not None else "-",
                     fmt_ratio(g["km1_ratio"]), fmt_ratio(g["time_ratio"])])
    widths = [max(len(r[i]) for r in rows + [head]) for i in range(len(head))]
    print("  ".join(h.ljust(w) if i == 0 else h.rjust(w) for i, (h, w) in enumerate(zip(head, widths))))
    for r in rows:
        print("  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths))))
    km1_ratios = [g["km1_ratio"] for g in groups if g["km1_ratio"] is not None]
    time_ratios = [g["time_ratio"] for g in groups if g["time_ratio"] is not None]
    if not km1_ratios:
        print("summary: no row has a KaHyPar reference")
        return
    median_time = f"{statistics.median(time_ratios):.3f}" if time_ratios else "-"
    print(f"summary vs KaHyPar over {len(km1_ratios)} rows: geometric mean km1 ratio "
          f"{geometric_mean(km1_ratios):.3f}, max km1 ratio {max(km1_ratios):.3f}, median time ratio {median_time}")


def main():
    args = parse_args()
    hypergraphs = os.path.join(args.shared, "hypergraphs")
    if not os.access(args.hgpart, os.X_OK):
        sys.exit(f"partitioner_bench: hgpart not found or not executable: {args.hgpart} (use --hgpart)")
    if not os.path.isdir(hypergraphs):
        sys.exit(f"partitioner_bench: {hypergraphs} not found (use --shared)")
    reference = parse_reference(os.path.join(hypergraphs, "REFERENCE.md"))
    if not reference:
        print("partitioner_bench: no KaHyPar figures found in REFERENCE.md; ratios are left out", file=sys.stderr)

    # (label, instance path, k, fix path)
    jobs = [(name, os.path.join(hypergraphs, name), k, None) for name in args.instances for k in args.ks]
    if not args.no_fixed:
        jobs.append((f"{FIXED_INSTANCE} with {FIXED_FILE}", os.path.join(hypergraphs, FIXED_INSTANCE), FIXED_K,
                     os.path.join(hypergraphs, FIXED_FILE)))
    for _, path, _, fix in jobs:
        for p in (path, fix):
            if p and not os.path.exists(p):
                sys.exit(f"partitioner_bench: {p} not found")

    all_runs, all_groups, failures = [], [], 0
    total = len(jobs) * len(args.seeds) * len(args.presets)
    done = 0
    for preset in args.presets:
        groups = []
        for label, path, k, fix in jobs:
            runs = []
            for seed in args.seeds:
                done += 1
                print(f"[{done}/{total}] {preset} {label} k={k} seed={seed}", file=sys.stderr, flush=True)
                r = run_one(args, path, k, seed, preset, fix)
                r.update({"preset": preset, "label": label, "k": k, "seed": seed})
                if "error" in r:
                    failures += 1
                    print(f"  error: {r['error']}", file=sys.stderr)
                runs.append(r)
            all_runs += runs
            ok = [r for r in runs if "error" not in r]
            ref = reference.get((label, k))
            g = {"preset": preset, "label": label, "k": k, "errors": len(runs) - len(ok),
                 "best": min(r["km1"] for r in ok) if ok else None,
                 "mean": statistics.mean(r["km1"] for r in ok) if ok else None,
                 "max_imbalance": max(r["imbalance"] for r in ok) if ok else None,
                 "all_feasible": bool(ok) and len(ok) == len(runs) and all(r["feasible"] for r in ok),
                 "median_time": statistics.median(r["time_s"] for r in ok) if ok else None,
                 "ref_best": ref["best"] if ref else None, "ref_time": ref.get("time") if ref else None,
                 "km1_ratio": None, "time_ratio": None}
            if ok and ref:
                g["km1_ratio"] = g["best"] / ref["best"] if ref["best"] > 0 else None
                g["time_ratio"] = g["median_time"] / ref["time"] if ref.get("time") else None
            groups.append(g)
        print_table(preset, groups)
        all_groups += groups

    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["preset", "instance", "k", "km1_best", "km1_mean", "max_imbalance", "all_feasible",
                        "median_time_s", "kahypar_best", "kahypar_time_s", "km1_ratio", "time_ratio", "errors"])
            for g in all_groups:
                w.writerow([g["preset"], g["label"], g["k"], g["best"], g["mean"], g["max_imbalance"],
                            g["all_feasible"], g["median_time"], g["ref_best"], g["ref_time"], g["km1_ratio"],
                            g["time_ratio"], g["errors"]])
    if args.runs_csv:
        with open(args.runs_csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["preset", "instance", "k", "seed", "km1", "cut", "imbalance", "feasible", "time_s",
                        "read_s", "exit", "error"])
            for r in all_runs:
                w.writerow([r["preset"], r["label"], r["k"], r["seed"], r.get("km1"), r.get("cut"),
                            r.get("imbalance"), r.get("feasible"), r.get("time_s"), r.get("read_s"),
                            r.get("exit"), r.get("error", "")])
    if failures:
        print(f"\npartitioner_bench: {failures} of {total} runs failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
