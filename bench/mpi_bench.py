#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# The MPI pipeline's benchmark (issue 5), in one script run so that every ratio compares runs made
# under the same machine load:
#   1. frame time of `mpiexec -n K pvr` against `-n 1` (the sequential renderer) on Blunt Fin and
#      the Combustion chamber, a rotation of FRAMES views 30 degrees apart starting at 0,0; runs
#      alternate between the rank counts; medians over all frames of all runs (the first frame of a
#      run, which pays the page faults of a fresh process, is left out); ParaView's 2-process
#      figure from ../shared/datasets/REFERENCE.md (parsed at run time) beside the 800x800 rows;
#  1c. the same ratio inside one mpiexec (--serial-baseline): before each pipeline frame each rank
#      renders the frame alone as the sequential renderer does, so the baseline is seconds, not
#      minutes, from the frame it is compared with, on both cores;
#   2. the thesis-style dissection (table 7.7): mean time per phase of the -n K runs (maximum over
#      ranks; t_idle is the wait for the slowest renderer before the gather), and the
#      share of the view-dependent preprocessing plus migration (t_wlc + t_hf + t_hp + t_cm) in
#      the frame;
#   3. speedup and efficiency (table 7.8) for the rank counts given;
#   4. accuracy: the -n K image against the -n 1 image (bitwise?) and the midpoint image against
#      a converged exact-integrator reference (RMSE over RGBA);
#  4b. frame times with a transfer function that makes cells transparent (they are left out)
#   5. LI and TVoC for larger K, simulated in one process (`pvr --simulate K`), with replicas kept
#      (the default) and dropped (the thesis's model).
# Before part 1 the two cores' speeds are measured (the shared VM's vCPUs have differed by up to
# 1.5x), and after it the frame time at ParaView's own view (+z), each frame after a full remap.
# Standard library only.
#
#   bench/mpi_bench.py [--ranks 1,1@0,1@1,2,2s,2a] [--sizes 800,1200] [--runs 3] [--frames 6] [--simulate 8,16,24]
# "1@C" is -n 1 pinned to core C (taskset); with 1@0 and 1@1 the ratios are also given against both
# cores' mean throughput, where perfect parallelism gives 0.50 however far apart the cores run.
# A rank count with an "a" (2a) runs the pipeline with --adapt-speed (load split by measured speed),
# one with an "s" (2s) with --no-sharing (each rank draws its own region only, the thesis's system).
import argparse
import json
import math
import os
import re
import shutil
import statistics
import struct
import subprocess
import tempfile

from markdown_tables import table_rows

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = {"Blunt Fin": "bluntfin", "Combustion chamber": "comb"}
PHASES = ["t_wlc", "t_hf", "t_hp", "t_cm", "t_share", "t_lr", "t_idle", "t_gather", "t_frame"]


def paraview_two_process(shared):
    """{data set: seconds} from the 'Projected tetra, 2 MPI processes' column of REFERENCE.md."""
    figures = {}
    for row in table_rows(os.path.join(shared, "datasets", "REFERENCE.md")):
        for key, value in row.items():
            match = re.match(r"[0-9.]+", value)
            if "2 mpi processes" in key and row.get("data set") in DATA and match:
                figures[row["data set"]] = float(match.group())
    return figures


def mesh_args(shared, data):
    plot3d = os.path.join(shared, "datasets", "plot3d")
    return ["--mesh", os.path.join(plot3d, data + "xyz.bin"), "--q", os.path.join(plot3d, data + "q.bin")]


def rank_count(spec):
    return int(str(spec).split("@")[0].rstrip("as"))


def pinned_core(spec):
    """The core of a pinned one-rank spec ("1@0": -n 1 on core 0), or None."""
    parts = str(spec).split("@")
    return int(parts[1]) if len(parts) == 2 else None


def run_pvr(a, ranks, data, size, extra, view="0,0"):
    if str(ranks).endswith("a"):
        extra = extra + ["--adapt-speed"]
    if str(ranks).endswith("s"):
        extra = extra + ["--no-sharing"]
    # Ranks of a pipeline are bound one per core, so that the speed --adapt-speed learns of a rank
    # stays the speed of its core; -n 1 is left to the scheduler, as a user would run it.
    bind = ["-bind-to", a.bind] if rank_count(ranks) > 1 and a.bind != "none" else []
    # "1@C": one rank pinned to core C (the scheduler keeps it there; mpiexec passes the mask on).
    pin = ["taskset", "-c", str(pinned_core(ranks))] if pinned_core(ranks) is not None else []
    cmd = pin + [a.mpiexec] + bind + ["-n", str(rank_count(ranks)), a.pvr] + mesh_args(a.shared, data) + [
        "--size", f"{size}x{size}", "--view", view, "--integrator", a.integrator, "--json", "--threads", "1"] + extra
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.startswith("{")]


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        width, height = map(int, f.readline().split())
        scale = float(f.readline())
        channels = 4 if kind == b"P4" else (3 if kind == b"PF" else 1)
        raw = f.read()
    fmt = ("<" if scale < 0 else ">") + "f" * (len(raw) // 4)
    return width, height, channels, struct.unpack(fmt, raw)


def rmse(a, b):
    va, vb = read_pfm(a)[3], read_pfm(b)[3]
    if len(va) != len(vb):
        return float("nan")
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(va, vb)) / len(va))


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def probe_cores(a):
    """How fast each core renders alone and with the other core busy too: the ceiling of -n 2."""
    def command(core):
        return ["taskset", "-c", str(core), a.pvr] + mesh_args(a.shared, "bluntfin") + [
            "--size", "800x800", "--view", "0,0", "--integrator", a.integrator, "--json", "--threads", "1"]

    def time_of(out):
        return json.loads(out.splitlines()[0])["time_s"]

    alone, together = {}, {}
    for _ in range(a.runs):
        for core in (0, 1):
            out = subprocess.run(command(core), check=True, capture_output=True, text=True).stdout
            alone.setdefault(core, []).append(time_of(out))
        both = [subprocess.Popen(command(core), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
                for core in (0, 1)]
        for core, proc in zip((0, 1), both):
            out, _ = proc.communicate()
            if proc.returncode != 0:
                raise subprocess.CalledProcessError(proc.returncode, command(core))
            together.setdefault(core, []).append(time_of(out))
    solo = {c: statistics.median(v) for c, v in alone.items()}
    pair = {c: statistics.median(v) for c, v in together.items()}
    fast = min(solo.values())
    # Two ranks splitting by speed finish together after 1 / (1/t0 + 1/t1); against one rank on
    # the fast core that is this ratio (0.5 on equal, uncontended cores), before any remap or gather.
    def best(t):
        return (1.0 / (1.0 / t[0] + 1.0 / t[1])) / fast
    print(f"alone:    core 0: {solo[0]:.3f}  core 1: {solo[1]:.3f}  slow/fast {max(solo.values()) / fast:.2f}; "
          f"the best -n 2 / -n 1 ratio these cores allow: {best(solo):.2f} (vs -n 1 on the fast core)")
    print(f"together: core 0: {pair[0]:.3f}  core 1: {pair[1]:.3f}  slowdown {pair[0] / solo[0]:.2f} / "
          f"{pair[1] / solo[1]:.2f}; the best ratio with both cores busy: {best(pair):.2f}\n")


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--pvr", default=os.path.join(REPO, "build", "apps", "pvr"))
    # MPICH's launcher by name where it is installed (another MPI may own the mpiexec alternative).
    p.add_argument("--mpiexec", default="mpiexec.mpich" if shutil.which("mpiexec.mpich") else "mpiexec")
    p.add_argument("--shared", default=os.path.normpath(os.path.join(REPO, "..", "shared")))
    p.add_argument("--ranks", default="1,1@0,1@1,2,2s,2a")
    p.add_argument("--sizes", default="800,1200")
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--frames", type=int, default=6)
    p.add_argument("--integrator", default="midpoint")
    p.add_argument("--model", default="hp1")
    p.add_argument("--simulate", default="8,16,24", help="K values for part 5; empty to skip")
    p.add_argument("--bind", default="core", help="mpiexec -bind-to for the pipeline runs (none: no binding)")
    a = p.parse_args()
    if not os.path.exists(os.path.join(a.shared, "datasets", "plot3d")):
        print(f"skip: no data sets under {a.shared}/datasets/plot3d")
        return
    ranks = a.ranks.split(",")
    sizes = [int(s) for s in a.sizes.split(",")]
    reference = paraview_two_process(a.shared)
    rotation = ["--frames", str(a.frames), "--rotate", "30", "--model", a.model]

    print("## 0. The cores: the sequential renderer pinned to each (taskset), Blunt Fin 800x800, view 0,0, "
          f"{a.runs} alternated runs, median render time [s]; alone, then both cores rendering at once")
    probe_cores(a)

    results = {}  # (name, size, ranks) -> list of frame records (first frame of each run dropped)
    run_medians = {}  # (name, size, ranks) -> median t_frame of each run, in run order
    for name, data in DATA.items():
        for size in sizes:
            for _ in range(a.runs):
                for r in ranks:
                    extra = ["--frames", str(a.frames), "--rotate", "30"]
                    if rank_count(r) > 1:
                        extra = rotation
                    records = run_pvr(a, r, data, size, extra)
                    results.setdefault((name, size, r), []).extend(records[1:])
                    run_medians.setdefault((name, size, r), []).append(
                        statistics.median(rec["t_frame"] for rec in records[1:]))

    print("## 0b. The cores again, after the frame-time runs (the machine's speed drifts)")
    probe_cores(a)

    single = [r for r in ranks if rank_count(r) == 1]
    multi = [r for r in ranks if rank_count(r) > 1]
    base_spec = single[0]
    both_cores = "1@0" in ranks and "1@1" in ranks
    print(f"## 1. Frame time, {a.integrator}, rotation of {a.frames} views from 0,0 by 30 deg, {a.runs} runs per "
          f"rank count (interleaved), median over frames 1..{a.frames - 1} [s]; -n 1 is the sequential renderer "
          f"(1@C: pinned to core C), -n K > 1 the remap pipeline with --model {a.model}")
    print(f"{'data set':<20} {'image':>9} " + " ".join(f"{'-n ' + str(r):>8}" for r in ranks) + f" {'ParaView 2p':>12}")
    for name in DATA:
        for size in sizes:
            med = {r: statistics.median(rec["t_frame"] for rec in results[(name, size, r)]) for r in ranks}
            pv = f"{reference[name]:.2f}" if size == 800 and name in reference else "-"
            print(f"{name:<20} {size:>4}x{size:<4} " + " ".join(f"{med[r]:>8.3f}" for r in ranks) + f" {pv:>12}")

    # One rank's time depends on the core it lands on, and this VM's two vCPUs differ by up to 1.5x
    # from minute to minute. Against the harmonic mean of one rank's times on core 0 and on core 1
    # (the mean of the two cores' throughputs), two ranks that split the work perfectly score 0.50
    # whatever the two speeds; against the faster core alone no program can reach 0.50 then.
    def harmonic(x, y):
        return 2.0 / (1.0 / x + 1.0 / y)

    print(f"\n## 1a. Ratios -n K / -n 1 (median frame times): against -n {base_spec} as placed"
          + (", against -n 1 on each core, and against both cores (harmonic mean of 1@0 and 1@1, where perfect"
             " two-rank parallelism gives 0.50 whatever the cores' speeds)" if both_cores else "")
          + "; paired = median over runs of the ratio of a run to the -n 1 run(s) of the same round")
    header = f"{'data set':<20} {'image':>9} {'-n K':>5} {'vs ' + base_spec:>8} {'paired':>7}"
    if both_cores:
        header += f" {'vs 1@0':>7} {'vs 1@1':>7} {'vs cores':>9} {'paired':>7}"
    print(header)
    verdicts = {}  # (data set, size, ranks) -> {measure: ratio}, for the target line after 1c
    for name in DATA:
        for size in sizes:
            med = {r: statistics.median(rec["t_frame"] for rec in results[(name, size, r)]) for r in ranks}
            runs_of = {r: run_medians[(name, size, r)] for r in ranks}
            for r in multi:
                # Three decimals: the target (at most 0.55) must not be decided by rounding.
                line = (f"{name:<20} {size:>4}x{size:<4} {r:>5} {med[r] / med[base_spec]:>8.3f} "
                        f"{statistics.median(x / b for x, b in zip(runs_of[r], runs_of[base_spec])):>7.3f}")
                verdicts[(name, size, r)] = {f"vs {base_spec}": med[r] / med[base_spec]}
                if both_cores:
                    cores = harmonic(med["1@0"], med["1@1"])
                    paired = statistics.median(x / harmonic(c0, c1)
                                               for x, c0, c1 in zip(runs_of[r], runs_of["1@0"], runs_of["1@1"]))
                    line += (f" {med[r] / med['1@0']:>7.3f} {med[r] / med['1@1']:>7.3f} {med[r] / cores:>9.3f}"
                             f" {paired:>7.3f}")
                    verdicts[(name, size, r)]["vs cores"] = med[r] / cores
                print(line)

    # The same comparison inside one mpiexec (--serial-baseline): before each pipeline frame every
    # rank renders the frame alone as pvr without mpirun does, so the two are seconds apart on the
    # same cores, whatever the machine does between runs.
    print(f"\n## 1c. In one process (--serial-baseline, -n 2, {a.runs} runs of {a.frames} frames): per frame, t_frame "
          f"of the pipeline against the harmonic mean of the two ranks' sequential times of the same frame just "
          f"before it; medians over frames 1..{a.frames - 1} [s]; images = frames where the sequential image equals "
          f"the pipeline's bit for bit")
    print(f"{'data set':<20} {'image':>9} {'serial r0':>10} {'serial r1':>10} {'-n 2':>8} {'ratio':>6} {'min':>6} "
          f"{'max':>6} {'images':>7}")
    for name, data in DATA.items():
        for size in sizes:
            recs = []
            for _ in range(a.runs):
                recs.extend(run_pvr(a, 2, data, size, rotation + ["--serial-baseline"])[1:])
            ratios = [r["t_frame"] / harmonic(*r["t_serial"][:2]) for r in recs]
            same = sum(1 for r in recs if r["serial_same"])
            print(f"{name:<20} {size:>4}x{size:<4} {statistics.median(r['t_serial'][0] for r in recs):>10.3f} "
                  f"{statistics.median(r['t_serial'][1] for r in recs):>10.3f} "
                  f"{statistics.median(r['t_frame'] for r in recs):>8.3f} {statistics.median(ratios):>6.3f} "
                  f"{min(ratios):>6.3f} {max(ratios):>6.3f} {same:>3}/{len(recs):<3}")
            verdicts.setdefault((name, size, "2"), {})["in one process"] = statistics.median(ratios)
    # Issue 5's target: -n 2 at most 0.55 x -n 1 on the Combustion chamber at 1200x1200 (midpoint).
    for (name, size, r), measures in verdicts.items():
        if name != "Combustion chamber" or size != 1200 or r != "2" or not measures:
            continue
        print(f"target -n 2 <= 0.55 x -n 1, {name} {size}x{size}: " + ", ".join(
            f"{m} {v:.3f} ({'met' if v <= 0.55 else 'not met'})" for m, v in measures.items()))

    # ParaView's figure is of one view along +z (REFERENCE.md). Here every +z frame follows a 90-degree
    # turn, so each one pays a full remap and migration; medians over the +z frames after the first.
    turns = ";".join(["0,0", "90,0"] * 3 + ["0,0"])
    pv_view = {}
    for name, data in DATA.items():
        for _ in range(a.runs):
            for r in [base_spec] + multi:
                if rank_count(r) == 1:
                    records = run_pvr(a, r, data, 800, [], view=";".join(["0,0"] * 4))
                else:
                    records = run_pvr(a, r, data, 800, ["--model", a.model], view=turns)
                pv_view.setdefault((name, r), []).extend(rec for rec in records[1:] if rec["view"][0] == 0)
    print(f"\n## 1b. ParaView's view (along +z, 800x800), each -n K frame after a 90-degree turn (full remap), "
          f"{a.runs} runs, median t_frame [s]")
    print(f"{'data set':<20} " + " ".join(f"{'-n ' + str(r):>8}" for r in [base_spec] + multi) + f" {'ParaView 2p':>12}")
    for name in DATA:
        pv = f"{reference[name]:.2f}" if name in reference else "-"
        print(f"{name:<20} " + " ".join(f"{statistics.median(x['t_frame'] for x in pv_view[(name, r)]):>8.3f}"
                                        for r in [base_spec] + multi) + f" {pv:>12}")

    print("\n## 2. Dissection (thesis table 7.7): mean over frames [s]; prep = (t_wlc + t_hf + t_hp + t_cm + t_share) / "
          "t_frame; shared = pixels another rank could draw, helped = of those drawn by another rank, a frame")
    print(f"{'data set':<20} {'image':>9} {'K':>3} " + " ".join(f"{ph:>8}" for ph in PHASES) + f" {'prep':>6}"
          f" {'li_true':>8} {'TVoC MB':>8} {'migr MB':>8} {'missing':>8} {'shared':>8} {'helped':>8}")
    for name in DATA:
        for size in sizes:
            for r in ranks:
                if rank_count(r) == 1:
                    continue
                recs = results[(name, size, r)]
                mean = {ph: statistics.mean(rec[ph] for rec in recs) for ph in PHASES}
                prep = statistics.median((rec["t_wlc"] + rec["t_hf"] + rec["t_hp"] + rec["t_cm"] + rec["t_share"]) /
                                         rec["t_frame"] for rec in recs)
                shared = statistics.mean(rec["shared_px"] for rec in recs)
                helped = statistics.mean(rec["helped_px"] for rec in recs)
                li = statistics.mean(rec["li_true"] for rec in recs)
                tvoc = statistics.mean(rec["tvoc_bytes"] for rec in recs) / 1e6
                migr = statistics.mean(rec["migrated_bytes"] for rec in recs) / 1e6
                missing = sum(rec["missing_cells"] for rec in recs)
                print(f"{name:<20} {size:>4}x{size:<4} {r:>3} " + " ".join(f"{mean[ph]:>8.4f}" for ph in PHASES) +
                      f" {100 * prep:>5.1f}% {li:>8.3f} {tvoc:>8.2f} {migr:>8.2f} {missing:>8} {shared:>8.0f} {helped:>8.0f}")

    print(f"\n## 3. Speedup (thesis table 7.8): S = median t_frame(-n {base_spec}) / median t_frame(-n K), E = S / K"
          + ("; S cores against the harmonic mean of 1@0 and 1@1" if both_cores else ""))
    print(f"{'data set':<20} {'image':>9} " + " ".join(f"{'S ' + str(r):>7} {'E ' + str(r):>6}" for r in multi)
          + ("".join(f" {'S cores ' + str(r):>10}" for r in multi) if both_cores else ""))
    for name in DATA:
        for size in sizes:
            def med(r):
                return statistics.median(rec["t_frame"] for rec in results[(name, size, r)])
            base = med(base_spec)
            cells = []
            for r in multi:
                s = base / statistics.median(rec["t_frame"] for rec in results[(name, size, r)])
                cells.append(f"{s:>7.2f} {s / rank_count(r):>6.2f}")
            if both_cores:
                cells += [f"{harmonic(med('1@0'), med('1@1')) / med(r):>10.2f}" for r in multi]
            print(f"{name:<20} {size:>4}x{size:<4} " + " ".join(cells))

    print("\n## 4. Accuracy at 800x800, view 0,0 (RMSE over the PFM channels, values in [0, 1])")
    with tempfile.TemporaryDirectory() as tmp:
        for name, data in DATA.items():
            seq = os.path.join(tmp, data + "_seq.pfm")
            ref = os.path.join(tmp, data + "_ref.pfm")
            run_pvr(a, 1, data, 800, ["--out", seq])
            subprocess.run([a.pvr] + mesh_args(a.shared, data) + ["--size", "800x800", "--view", "0,0",
                           "--integrator", "exact", "--ert", "1", "--out", ref], check=True, capture_output=True)
            for r in multi:
                par = os.path.join(tmp, f"{data}_np{r}.pfm")
                run_pvr(a, r, data, 800, ["--out", par, "--model", a.model])
                print(f"{name:<20} -n {r} vs -n 1: {'bitwise identical' if same_bytes(par, seq) else 'RMSE %.3g' % rmse(par, seq)}"
                      f"; {a.integrator} vs exact reference: RMSE {rmse(seq, ref):.3g}")

    # ---- 4b. cells the transfer function makes transparent, left out (renderer/visibility.h) ----
    tf = os.path.join(REPO, "bench", "tf_transparent_below_0.3.txt")
    print(f"\n## 4b. Transfer function {os.path.relpath(tf, REPO)} (transparent below 30% of the range), 800x800, "
          f"{a.frames} views, {a.runs} runs: median t_frame [s], cells walked, MB migrated a frame (-n 2)")
    print(f"{'data set':<20} {'-n 1':>8} {'-n 2':>8} {'ratio':>6} {'visible cells':>14} {'migrated MB':>12}")
    for name, data in DATA.items():
        times = {1: [], 2: []}
        visible, migrated = 0, []
        for _ in range(a.runs):
            for r in (1, 2):
                records = run_pvr(a, r, data, 800, ["--tf", tf, "--frames", str(a.frames), "--rotate", "30"] +
                                  (["--model", a.model] if r > 1 else []))
                times[r].extend(rec["t_frame"] for rec in records[1:])
                if r == 1:
                    visible = records[0]["visible_cells"]
                else:
                    migrated.extend(rec["migrated_bytes"] / 1e6 for rec in records[1:])
        t1, t2 = statistics.median(times[1]), statistics.median(times[2])
        print(f"{name:<20} {t1:>8.3f} {t2:>8.3f} {t2 / t1:>6.2f} {visible:>14} {statistics.mean(migrated):>12.2f}")

    ks = [int(k) for k in a.simulate.split(",") if k]
    if ks:
        print(f"\n## 5. Simulated in one process (pvr --simulate K, 800x800, 4 frames of 30 deg, SCA, inside-outside):"
              " mean li_true and TVoC [MB]")
        print("  replicas: kept = the default (a rank keeps the last frame's copies), dropped = --drop-replicas "
              "(the thesis's model, every frame sends from the static owners)")
        print(f"{'data set':<20} {'K':>4} {'replicas':>8} {'hp1 LI':>7} {'hp1 MB':>7} {'jag LI':>7} {'jag MB':>7}"
              f" {'hp1/jag':>8}")
        for name, data in DATA.items():
            for k in ks:
                for mode, flag in (("kept", []), ("dropped", ["--drop-replicas"])):
                    cmd = [a.pvr] + mesh_args(a.shared, data) + ["--simulate", str(k), "--frames", "4", "--rotate",
                                                                 "30", "--model", "hp1,jagged", "--json"] + flag
                    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
                    recs = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
                    by = {m: [r for r in recs if r["model"] == m] for m in ("hp1", "jagged")}
                    li = {m: statistics.mean(r["li_true"] for r in by[m]) for m in by}
                    mb = {m: statistics.mean(r["tvoc_bytes"] for r in by[m]) / 1e6 for m in by}
                    print(f"{name:<20} {k:>4} {mode:>8} {li['hp1']:>7.3f} {mb['hp1']:>7.2f} {li['jagged']:>7.3f}"
                          f" {mb['jagged']:>7.2f} {mb['hp1'] / mb['jagged']:>8.2f}")


if __name__ == "__main__":
    main()
