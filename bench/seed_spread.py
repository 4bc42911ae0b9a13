#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# How much a bisection's outcome depends on the seed: runs tests/partitioner_knobs (every
# hgp::Options knob) at k = 2, -e 0.04 on the suite's instances for many seeds and prints, per
# instance, the mean and best cut over the seeds relative to the best published cut
# (suite/REFERENCE.md, parsed at run time; ibm01 takes KaHyPar's k = 2 figure from
# hypergraphs/REFERENCE.md), then the geometric means of both. A knob change that helps only the
# best of three seeds is luck; one that lowers the mean over a dozen is not. Knobs are passed on:
#
#   bench/seed_spread.py                          # the default preset, one run per bisection, seeds 1-6
#   bench/seed_spread.py --seeds 1-12 communities=1
#   bench/seed_spread.py --instances neuron,cholesky_mc runs=2
import argparse
import math
import os
import subprocess
import sys

from markdown_tables import table_rows

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_INSTANCES = ("ISPD98_ibm01,ISPD98_ibm03,ISPD98_ibm06,ISPD98_ibm07,ISPD98_ibm09,ISPD98_ibm10,"
                     "ISPD98_ibm11,cholesky_mc,neuron,stereo_vision")


def seed_range(text):
    if "-" in text:
        lo, hi = text.split("-", 1)
        return list(range(int(lo), int(hi) + 1))
    return [int(x) for x in text.split(",") if x]


def published_cuts(shared):
    """Best published k = 2 cut per instance name (without .hgr)."""
    best = {}
    suite_ref = os.path.join(shared, "hypergraphs", "suite", "REFERENCE.md")
    for row in table_rows(suite_ref):
        name = row.get("instance", "").removesuffix(".hgr")
        if "best" in row and name.startswith("ISPD98") and name not in best:
            best[name] = int(row["best"])  # the first table: UBfactor 2 (-e 0.04)
        if row.get("k") == "2" and "cut" in row:
            best[name] = int(row["cut"])
    for row in table_rows(os.path.join(shared, "hypergraphs", "REFERENCE.md")):
        if row.get("instance") == "ISPD98_ibm01.hgr" and row.get("k") == "2":
            best["ISPD98_ibm01"] = int(row["kahypar best km1"])
    return best


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--knobs-bin", default=os.path.join(REPO, "build", "tests", "partitioner_knobs"))
    p.add_argument("--shared", default=os.path.normpath(os.path.join(REPO, "..", "shared")))
    p.add_argument("--instances", default=DEFAULT_INSTANCES)
    p.add_argument("--seeds", type=seed_range, default=seed_range("1-6"), help="e.g. 1-12 or 1,5,9 (default 1-6)")
    p.add_argument("knobs", nargs="*", help="key=value passed to partitioner_knobs (default: runs=1)")
    args = p.parse_args()
    knobs = args.knobs if any(k.startswith("runs=") for k in args.knobs) else ["runs=1"] + args.knobs
    best = published_cuts(args.shared)
    log_mean, log_best, seconds = [], [], 0.0
    print(f"k = 2, eps 0.04, seeds {args.seeds[0]}..{args.seeds[-1]}, knobs {' '.join(knobs)}")
    for name in args.instances.split(","):
        folder = "hypergraphs" if name == "ISPD98_ibm01" else os.path.join("hypergraphs", "suite")
        path = os.path.join(args.shared, folder, name + ".hgr")
        if not os.path.exists(path) or name not in best:
            print(f"{name}: skipped (no file or no published cut)")
            continue
        cuts = []
        for seed in args.seeds:
            out = subprocess.run([args.knobs_bin, path, "2", "0.04", f"seed={seed}"] + knobs,
                                 capture_output=True, text=True, check=True).stdout.split()
            cuts.append(int(out[0]))
            seconds += float(out[2])
        mean = sum(cuts) / len(cuts)
        log_mean.append(math.log(mean / best[name]))
        log_best.append(math.log(min(cuts) / best[name]))
        print(f"{name:16s} mean {mean / best[name]:.3f}  best {min(cuts) / best[name]:.3f}  cuts {' '.join(map(str, cuts))}",
              flush=True)
    if log_mean:
        gm = lambda logs: math.exp(sum(logs) / len(logs))
        print(f"geometric mean over {len(log_mean)}: mean/published {gm(log_mean):.4f}, best/published {gm(log_best):.4f}"
              f"  ({seconds:.1f} s partitioning)")


if __name__ == "__main__":
    sys.exit(main())
