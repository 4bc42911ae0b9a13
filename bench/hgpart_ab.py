#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# A/B timing of two hgpart builds on the same inputs: the runs alternate (A, B, A, B, ...) so that
# both see the same load of a shared machine, and each row gives km1 of both (which must agree
# when the change is meant to keep the partition) and the median partitioning time (`time_s`
# of --json) of each with their ratio. Standard library only.
#
#   git worktree add /tmp/old REV && cmake -S /tmp/old -B /tmp/old/build -DCMAKE_BUILD_TYPE=Release \
#     && cmake --build /tmp/old/build --target hgpart
#   bench/hgpart_ab.py --a /tmp/old/build/apps/hgpart --b build/apps/hgpart -k 2 -e 0.04 \
#     ../shared/hypergraphs/suite/*.hgr
import argparse
import json
import math
import os
import statistics
import subprocess
import sys


def run(binary, path, args):
    cmd = [binary, "-h", path, "-k", str(args.k), "-e", str(args.e), "--seed", str(args.seed), "--json"] + args.extra
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
    if proc.returncode not in (0, 3):
        sys.exit(f"hgpart_ab: {' '.join(cmd)} failed ({proc.returncode}): {proc.stderr.strip()}")
    out = json.loads(proc.stdout)
    return out["km1"], out["time_s"]


def main():
    p = argparse.ArgumentParser(description="Alternating A/B timing of two hgpart binaries.")
    p.add_argument("--a", required=True, help="hgpart binary A (the baseline)")
    p.add_argument("--b", required=True, help="hgpart binary B")
    p.add_argument("-k", type=int, default=2)
    p.add_argument("-e", type=float, default=0.03)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--runs", type=int, default=3, help="runs of each binary per input (default: %(default)s)")
    p.add_argument("--timeout", type=float, default=1800.0)
    p.add_argument("--extra", nargs=argparse.REMAINDER, default=[], help="further hgpart arguments, for both")
    p.add_argument("inputs", nargs="+")
    args = p.parse_args()
    print(f"k = {args.k}, eps = {args.e}, seed = {args.seed}, {args.runs} alternating runs each; "
          f"A = {args.a}, B = {args.b}")
    print(f"{'instance':<28} {'km1 A':>10} {'km1 B':>10} {'t A [s]':>9} {'t B [s]':>9} {'B/A':>6}")
    ratios = []
    for path in args.inputs:
        times = {"a": [], "b": []}
        km1 = {}
        for _ in range(args.runs):
            for key, binary in (("a", args.a), ("b", args.b)):
                cut, seconds = run(binary, path, args)
                km1[key] = cut
                times[key].append(seconds)
        ta, tb = statistics.median(times["a"]), statistics.median(times["b"])
        ratios.append(tb / ta)
        name = os.path.basename(path).removesuffix(".hgr")
        print(f"{name:<28} {km1['a']:>10} {km1['b']:>10} {ta:>9.3f} {tb:>9.3f} {tb / ta:>6.3f}", flush=True)
    print(f"geometric mean of B/A over {len(ratios)}: {math.exp(statistics.mean(math.log(r) for r in ratios)):.3f}")


if __name__ == "__main__":
    main()
