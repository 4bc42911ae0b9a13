#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# The remap a user gets by default (--model auto) against jagged partitioning over a grid of
# data sets, K, view steps and view paths, with `pvr --simulate K --model auto,jagged --json`: one
# row per cell of the grid with the TVoC ratio (mean over frames 1.. of auto / jagged, frame 0
# sends every visible cluster from its owner whatever the model), the frames in which auto
# migrated more than jagged, the true load imbalance of both (mean over frames), the frames in
# which auto's was more than jagged's + 1 point, what auto took, and its planning time (t_hf +
# t_hp, mean and max over frames); then the geometric mean of the TVoC ratios over the grid. Each
# model keeps its own replicas (the default), so each frame's jagged figure is jagged's own run's.
#
#   python3 bench/remap_grid.py [--quick] [--pvr build/apps/pvr] [--ks 8,24,64] [--steps 1,5,30]
#                               [--paths el0,el20,el45,walk] [--frames 12] [--size 800] [--li-slack S]
#                               [--markdown FILE]
# --quick: K = 24, steps 5 and 30, paths el0 and walk, 6 frames, 400x400 (about two minutes).
# Standard library only.
import argparse
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.path.join(HERE, "..", "..", "shared", "datasets", "plot3d")
DATASETS = {"bluntfin": ("bluntfinxyz.bin", "bluntfinq.bin"), "comb": ("combxyz.bin", "combq.bin")}
PATHS = {"el0": ("turntable", 0), "el20": ("turntable", 20), "el45": ("turntable", 45), "walk": ("walk:1", 20)}


def run_grid_cell(pvr, data, k, step, path, frames, size, threads, extra):
    xyz, q = DATASETS[data]
    kind, elevation = PATHS[path]
    cmd = [pvr, "--mesh", os.path.join(SHARED, xyz), "--q", os.path.join(SHARED, q), "--simulate", str(k),
           "--model", "auto,jagged", "--frames", str(frames), "--rotate", str(step), "--path", kind,
           "--view", "0,%d" % elevation, "--size", "%dx%d" % (size, size), "--threads", str(threads), "--json"] + extra
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("remap_grid: %s failed (%d): %s" % (" ".join(cmd), out.returncode, out.stderr.strip()))
    records = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
    by = {}
    for r in records:
        by[(r["model"], r["frame"])] = r
    return cmd, by


def summarize(by, frames):
    later = range(1, frames)
    tv_auto = sum(by[("auto", f)]["tvoc_bytes"] for f in later)
    tv_jag = sum(by[("jagged", f)]["tvoc_bytes"] for f in later)
    more = sum(1 for f in later if by[("auto", f)]["tvoc_bytes"] > by[("jagged", f)]["tvoc_bytes"])
    li_a = [by[("auto", f)]["li_true"] for f in range(frames)]
    li_j = [by[("jagged", f)]["li_true"] for f in range(frames)]
    li_over = sum(1 for a, j in zip(li_a, li_j) if a > j + 0.01)
    chosen = {}
    for f in range(frames):
        c = by[("auto", f)]["chosen"]
        chosen[c] = chosen.get(c, 0) + 1
    plan = [by[("auto", f)]["t_hf"] + by[("auto", f)]["t_hp"] for f in range(frames)]
    ratio = tv_auto / tv_jag if tv_jag > 0 else (1.0 if tv_auto == 0 else float("inf"))
    return {"ratio": ratio, "more": more, "li_auto": sum(li_a) / frames, "li_jagged": sum(li_j) / frames,
            "li_over": li_over, "chosen": chosen, "plan_mean": sum(plan) / frames, "plan_max": max(plan),
            "mb_auto": tv_auto / 1e6 / max(1, frames - 1), "mb_jagged": tv_jag / 1e6 / max(1, frames - 1)}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--pvr", default=os.path.join(HERE, "..", "build", "apps", "pvr"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--data", default="bluntfin,comb")
    ap.add_argument("--ks", default="8,24,64")
    ap.add_argument("--steps", default="1,5,30")
    ap.add_argument("--paths", default="el0,el20,el45,walk")
    ap.add_argument("--frames", type=int, default=12)
    ap.add_argument("--size", type=int, default=800)
    ap.add_argument("--threads", type=int, default=2, help="of the per-frame truth render and the partitioner")
    ap.add_argument("--markdown", help="also write the table to this file")
    ap.add_argument("--li-slack", help="passed to pvr (auto's balance slack over jagged's)")
    a = ap.parse_args()
    if a.quick:
        a.ks, a.steps, a.paths, a.frames, a.size = "24", "5,30", "el0,walk", 6, 400
    if not os.path.exists(a.pvr):
        sys.exit("remap_grid: %s not found (build first: scripts/setup.sh)" % a.pvr)
    if not os.path.isdir(SHARED):
        sys.exit("remap_grid: the data sets are not in %s" % SHARED)
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    head = ["data", "K", "step", "path", "TVoC auto/jagged", "MB/frame auto", "MB/frame jagged", "frames auto > jagged",
            "LI% true auto", "LI% true jagged", "frames LI > jagged+1", "auto took", "plan ms mean", "plan ms max"]
    rows, ratios, more_total, li_over_total, frame_total, plan_max = [], [], 0, 0, 0, {}
    for data in a.data.split(","):
        for k in [int(x) for x in a.ks.split(",")]:
            for step in [float(x) for x in a.steps.split(",")]:
                for path in a.paths.split(","):
                    extra = ["--li-slack", a.li_slack] if a.li_slack else []
                    cmd, by = run_grid_cell(a.pvr, data, k, step, path, a.frames, a.size, a.threads, extra)
                    s = summarize(by, a.frames)
                    ratios.append(s["ratio"])
                    more_total += s["more"]
                    li_over_total += s["li_over"]
                    frame_total += a.frames
                    plan_max[k] = max(plan_max.get(k, 0.0), s["plan_max"])
                    took = " ".join("%s %d" % (c, n) for c, n in sorted(s["chosen"].items()))
                    rows.append([data, str(k), "%g" % step, path, "%.3f" % s["ratio"], "%.2f" % s["mb_auto"],
                                 "%.2f" % s["mb_jagged"], str(s["more"]), "%.2f" % (100 * s["li_auto"]),
                                 "%.2f" % (100 * s["li_jagged"]), str(s["li_over"]), took,
                                 "%.1f" % (1e3 * s["plan_mean"]), "%.1f" % (1e3 * s["plan_max"])])
                    print(" | ".join(rows[-1]), flush=True)
    geo = math.exp(sum(math.log(max(r, 1e-12)) for r in ratios) / len(ratios))
    lines = ["`bench/remap_grid.py %s`, %s, %d frames, %dx%d, SCA, inside-outside, replicas kept, --threads %d"
             % (" ".join(sys.argv[1:]), started, a.frames, a.size, a.size, a.threads), "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    lines += ["", "```",
              "geometric mean of TVoC auto / jagged over %d cells: %.3f (target <= 0.85)" % (len(ratios), geo),
              "frames in which auto migrated more than jagged: %d of %d (target 0)" % (more_total, frame_total),
              "frames in which auto's true LI exceeded jagged's + 1 point: %d of %d (target 0)" % (li_over_total, frame_total)]
    for k in sorted(plan_max):
        lines.append("planning time (t_hf + t_hp) at K = %d: max %.1f ms over the frames" % (k, 1e3 * plan_max[k]))
    lines.append("```")
    text = "\n".join(lines)
    print("\n" + text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
