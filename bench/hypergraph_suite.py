#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# The hypergraph suite of issue 20 in one command: hgpart (presets default and quality) and Zoltan
# PHG (bench/zoltan_phg, built by bench/setup_peers.sh) on the same instances, k, eps and seeds,
# every partition file checked by bench/hypergraph_check.py (km1, cut, balance recomputed the same
# way for both tools). Three blocks of rows:
#
#   published  k = 2, eps 0.04 on suite/ and ibm01, against the best published cut of
#              suite/REFERENCE.md (KaHyPar's k = 2 figure of REFERENCE.md for ibm01, at eps 0.03);
#   peer       k = 2, 8, 32, 128, eps 0.03 on ibm01, delaunay_n15, suite/ and the generated
#              instances (bench/generate_hypergraphs.py, run first), against Zoltan PHG's best of
#              the seeds in this run, and KaHyPar's REFERENCE.md figure where it has one;
#   fixed      the remap instances at their own K with the processors fixed (their .fix), eps 0.05
#              as in pvr, against Zoltan PHG with the same fixed vertices.
#
# Each row: best km1 of the feasible runs and the median time (the tool's own partitioning time,
# no file I/O) per tool, and our best over the reference. Then the geometric means of those ratios
# per block, k and preset, and the targets of issue 20, met or not. Both reference files are
# parsed at run time, never copied here. Standard library only.
#
#   bench/hypergraph_suite.py                      # everything (hours: the main engineer's run)
#   bench/hypergraph_suite.py --quick              # seed 1, k = 2, a few instances
#   bench/hypergraph_suite.py --instances 'ISPD98_*,sat_*' --ks 2,8 --seeds 1 --markdown out.md
#   bench/hypergraph_suite.py --blocks peer --instances stencil7_big --ks 128 --mode direct --no-peer
import argparse
import csv
import fnmatch
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import hypergraph_check
from markdown_tables import headed_table_rows
from partitioner_bench import parse_reference

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
QUICK_INSTANCES = ["ISPD98_ibm01", "ISPD98_ibm05", "neuron", "sat_primal", "dense_rows_rownet", "remap_comb_k24"]
BLOCKS = ["published", "peer", "fixed"]
# The bounds, with the names the summary prints.
TARGETS = {"published_default": (1.02, 1.08), "published_quality": (1.00, 1.05), "kahypar_k8": 1.05,
           "generated_k8_default": 1.03, "generated_k8_quality": 1.00, "suite_k2_seconds": 3.0,
           "big_k128_seconds": 60.0, "big_k128_gb": 4.0, "kahypar_time_ratio": 0.2}
BIG_INSTANCE = "stencil7_big"


def str_list(text):
    return [x.strip() for x in text.split(",") if x.strip()]


def int_list(text):
    try:
        return [int(x) for x in str_list(text)]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got '{text}'")


def parse_args():
    p = argparse.ArgumentParser(description="hgpart and Zoltan PHG on the hypergraph suite (issue 20).")
    p.add_argument("--quick", action="store_true", help="seed 1, k = 2, instances " + ",".join(QUICK_INSTANCES))
    p.add_argument("--instances", type=str_list, help="comma-separated names or shell patterns (default: all)")
    p.add_argument("--ks", type=int_list, help="k of the peer block (default: 2,8,32,128)")
    p.add_argument("--seeds", type=int_list, help="default: 1,2,3")
    p.add_argument("--presets", type=str_list, default=["default", "quality"], help="default: default,quality")
    p.add_argument("--mode", choices=["recursive", "direct"], default="recursive",
                   help="hgpart -m for every hgpart run (default: %(default)s)")
    p.add_argument("--blocks", type=str_list, default=BLOCKS, help="default: " + ",".join(BLOCKS))
    p.add_argument("--no-peer", action="store_true", help="do not run Zoltan PHG")
    p.add_argument("--timeout", type=float, default=600.0, help="seconds per run (default: %(default)s)")
    p.add_argument("--hgpart", default=os.path.join(REPO, "build", "apps", "hgpart"))
    p.add_argument("--zoltan", default=os.path.join(REPO, "build", "bench", "zoltan_phg"))
    p.add_argument("--shared", default=os.path.normpath(os.path.join(REPO, "..", "shared")))
    p.add_argument("--generated", default="/tmp/hgp_instances", help="generated instances (default: %(default)s)")
    p.add_argument("--no-generate", action="store_true", help="use the generated folder as it is")
    p.add_argument("--csv", help="write one row per run to this file")
    p.add_argument("--markdown", help="write the tables, means and targets as markdown (for bench/results/)")
    args = p.parse_args()
    if args.quick:
        args.seeds = args.seeds or [1]
        args.ks = args.ks or [2]
        args.instances = args.instances or QUICK_INSTANCES
        if args.blocks == BLOCKS:
            args.blocks = ["published", "peer"]
    args.seeds = args.seeds or [1, 2, 3]
    args.ks = args.ks or [2, 8, 32, 128]
    for b in args.blocks:
        if b not in BLOCKS:
            p.error(f"--blocks: unknown block '{b}' (known: {', '.join(BLOCKS)})")
    return args


# ---------------------------------------------------------------------------------------------
# Instances and references
# ---------------------------------------------------------------------------------------------

class Instance:
    def __init__(self, path, klass, origin, fix=None, fix_k=None):
        self.path, self.klass, self.origin, self.fix, self.fix_k = path, klass, origin, fix, fix_k
        self.file = os.path.basename(path)
        self.name = self.file[:-4] if self.file.endswith(".hgr") else self.file


def find_instances(args, notes):
    found = []
    hypergraphs = os.path.join(args.shared, "hypergraphs")
    for file, klass in (("ISPD98_ibm01.hgr", "VLSI (ISPD98)"), ("delaunay_n15.graph.hgr", "graph (Delaunay)")):
        path = os.path.join(hypergraphs, file)
        if os.path.exists(path):
            found.append(Instance(path, klass, "shared"))
        else:
            notes.append(f"skipped {file}: {path} not found")
    suite = os.path.join(hypergraphs, "suite")
    if os.path.isdir(suite):
        for file in sorted(f for f in os.listdir(suite) if f.endswith(".hgr")):
            klass = "VLSI (ISPD98)" if file.startswith("ISPD98") else "FPGA netlist (Titan23)"
            found.append(Instance(os.path.join(suite, file), klass, "suite"))
    else:
        notes.append(f"skipped suite/: {suite} not found")
    if not args.no_generate:
        cmd = [sys.executable, os.path.join(REPO, "bench", "generate_hypergraphs.py"), "--out", args.generated,
               "--shared", args.shared, "--pvr", os.path.join(REPO, "build", "apps", "pvr")]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        notes += [line for line in proc.stderr.splitlines() if "skipped" in line]
        if proc.returncode != 0:
            notes.append(f"generate_hypergraphs.py exited {proc.returncode}: {proc.stderr.strip()[-300:]}")
    manifest = os.path.join(args.generated, "instances.tsv")
    if os.path.exists(manifest):
        with open(manifest) as f:
            rows = list(csv.DictReader(f, delimiter="\t"))
        for r in rows:
            path = os.path.join(args.generated, r["file"])
            if not os.path.exists(path):
                notes.append(f"skipped {r['name']}: {path} not found")
                continue
            fix = os.path.join(args.generated, r["fix"]) if r["fix"] else None
            found.append(Instance(path, r["class"], "generated", fix, int(r["fix_k"]) if r["fix_k"] else None))
    else:
        notes.append(f"skipped the generated instances: no {manifest} (run bench/generate_hypergraphs.py)")
    if args.instances:
        chosen = [i for i in found if any(fnmatch.fnmatch(i.name, p) or fnmatch.fnmatch(i.file, p)
                                          for p in args.instances)]
        for p in args.instances:
            if not any(fnmatch.fnmatch(i.name, p) or fnmatch.fnmatch(i.file, p) for i in found):
                notes.append(f"skipped {p}: no such instance")
        found = chosen
    return found


def published_cuts(path):
    """{(file, k, eps): best published cut} of suite/REFERENCE.md.

    A section's balance comes from its heading: hMETIS's UBfactor b (ub_factor b) lets a part of a
    bipartition weigh (50 + b)% of W, i.e. eps = 2b / 100 for k = 2. Tables with a 'best' column
    give it; tables with k and km1 columns give their k = 2 rows (k > 2 rows used looser balance).
    """
    cuts = {}
    for heading, row in headed_table_rows(path):
        m = re.search(r"ub_?factor\s*(\d+)", heading, re.IGNORECASE)
        if not m or "instance" not in row:
            continue
        eps = round(2 * int(m.group(1)) / 100, 4)
        try:
            if "best" in row:
                cuts[(row["instance"], 2, eps)] = int(row["best"].replace(",", ""))
            elif row.get("k") == "2" and "km1" in row:
                cuts[(row["instance"], 2, eps)] = int(row["km1"].replace(",", ""))
        except ValueError:
            continue
    return cuts


# ---------------------------------------------------------------------------------------------
# Running the tools
# ---------------------------------------------------------------------------------------------

def run_process(cmd, timeout):
    """(exit code or None on timeout, stdout, stderr, max RSS in MB) of one child process."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(cmd, stdout=out, stderr=err)
        start, pause = time.monotonic(), 0.001
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                code = os.waitstatus_to_exitcode(status)
                break
            if time.monotonic() - start > timeout:
                proc.kill()
                _, status, usage = os.wait4(proc.pid, 0)
                code = None
                break
            time.sleep(pause)
            pause = min(0.05, pause * 2)
        proc.returncode = code if code is not None else -9
        out.seek(0)
        err.seek(0)
        return code, out.read().decode(errors="replace"), err.read().decode(errors="replace"), usage.ru_maxrss / 1024


class Tools:
    def __init__(self, args, notes):
        self.args = args
        self.hgpart = args.hgpart
        if not os.access(self.hgpart, os.X_OK):
            raise SystemExit(f"hypergraph_suite: {self.hgpart} not built (scripts/setup.sh)")
        self.partition_flag = "--partition-file"
        self.preset_flag = "--preset-type"
        self.zoltan = None
        if not args.no_peer:
            if os.access(args.zoltan, os.X_OK):
                self.zoltan = args.zoltan
            else:
                notes.append(f"no peer runs: {args.zoltan} not built (bench/setup_peers.sh)")

    def configs(self):
        """(tool, preset) pairs, the peer last."""
        return [("hgpart", p) for p in self.args.presets] + ([("zoltan", "phg")] if self.zoltan else [])

    def run(self, tool, preset, inst, k, eps, seed, fixed, hg, fixed_parts):
        with tempfile.TemporaryDirectory(prefix="hgp_suite_") as tmp:
            part = os.path.join(tmp, "out.part")
            if tool == "hgpart":
                cmd = [self.hgpart, inst.path, "-k", str(k), "-e", str(eps), "--seed", str(seed),
                       self.preset_flag, preset, "-m", self.args.mode, "--json", self.partition_flag, part]
            else:
                cmd = [self.zoltan, inst.path, "-k", str(k), "-e", str(eps), "--seed", str(seed),
                       "--partition-file", part]
            if fixed:
                cmd += ["-f", inst.fix]
            code, out, err, rss = run_process(cmd, self.args.timeout)
            run = {"tool": tool, "preset": preset, "seed": seed, "rss_mb": rss}
            if code is None:
                return {**run, "status": "timeout", "error": f"timeout after {self.args.timeout:.0f} s"}
            if code not in (0, 3):
                first = err.strip().splitlines()[0] if err.strip() else ""
                return {**run, "status": "error", "error": f"exit {code}: {first}"}
            try:
                run["time_s"] = float(json.loads(out.strip().splitlines()[-1])["time_s"])
                run.update(hypergraph_check.evaluate(hg, hypergraph_check.read_parts(part, hg.num_vertices, k),
                                                     k, eps, fixed_parts))
            except (OSError, ValueError, KeyError, IndexError, hypergraph_check.CheckError) as e:
                return {**run, "status": "error", "error": f"unreadable result: {e}"}
            run["status"] = "ok" if run["feasible"] and run["fixed_ok"] else "infeasible"
            return run


# ---------------------------------------------------------------------------------------------
# Rows: one per block, instance and k
# ---------------------------------------------------------------------------------------------

def summarize(runs):
    """best feasible km1, median time, and a note on the runs that did not count."""
    good = [r for r in runs if r["status"] == "ok"]
    timed = [r["time_s"] for r in runs if "time_s" in r]
    note = []
    for status in ("infeasible", "timeout", "error"):
        bad = [r for r in runs if r["status"] == status]
        if bad:
            note.append(f"{len(bad)} {status}" + (f" ({bad[0]['error']})" if status == "error" else ""))
    return {"best": min(r["km1"] for r in good) if good else None,
            "time": statistics.median(timed) if timed else None,
            "rss_mb": max(r["rss_mb"] for r in runs) if runs else None, "note": ", ".join(note)}


def ratio(a, b):
    if a is None or b is None:
        return None
    if b == 0:  # both zero: as good; the reference zero and ours not: infinitely worse
        return 1.0 if a == 0 else math.inf
    return a / b


def fmt(x, digits=3):
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.{digits}f}"
    return f"{x:,}" if isinstance(x, int) else str(x)


class Table:
    """Prints rows as they come (a full run takes hours) and keeps them for the markdown file."""

    def __init__(self, configs):
        self.configs = configs
        self.head = ["instance", "k", "eps"]
        for tool, preset in configs:
            label = preset if tool == "hgpart" else "zoltan"
            self.head += [f"{label} best", f"{label} t [s]"]
        self.head += ["reference"] + [f"{p}/ref" for t, p in configs if t == "hgpart"] + ["def/KaHyPar", "notes"]
        self.widths = [24, 4, 5] + [max(9, len(h)) for h in self.head[3:-1]] + [0]
        self.lines = []

    def start(self, title):
        print(f"\n== {title} ==")
        print(self._line(self.head))
        self.lines.append((title, []))

    def add(self, cells):
        print(self._line(cells), flush=True)
        self.lines[-1][1].append(cells)

    def _line(self, cells):
        return "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(cells, self.widths)))

    def markdown(self):
        out = []
        for title, rows in self.lines:
            out += [f"### {title}", "", "| " + " | ".join(self.head) + " |",
                    "|---|" + "---:|" * (len(self.head) - 2) + "---|"]
            out += ["| " + " | ".join(c.replace("|", "/") for c in r) + " |" for r in rows] + [""]
        return out


def run_row(tools, table, block, inst, k, eps, fixed, hg, reference, kahypar, runs_out, ref_note=""):
    fixed_parts = hypergraph_check.read_fixed(inst.fix, hg.num_vertices) if fixed else None
    per = {}
    for tool, preset in tools.configs():
        runs = [tools.run(tool, preset, inst, k, eps, s, fixed, hg, fixed_parts) for s in tools.args.seeds]
        for r in runs:
            runs_out.append({"block": block, "instance": inst.name, "class": inst.klass, "k": k, "eps": eps, **r})
        per[(tool, preset)] = summarize(runs)
    peer = per.get(("zoltan", "phg"))
    ref = reference if block == "published" else (peer["best"] if peer else None)
    row = {"block": block, "instance": inst, "k": k, "eps": eps, "per": per, "reference": ref,
           "ratios": {p: ratio(per[(t, p)]["best"], ref) for t, p in tools.configs() if t == "hgpart"},
           "kahypar": kahypar}
    default = per.get(("hgpart", "default"))
    row["kahypar_ratio"] = ratio(default["best"], kahypar["best"]) if kahypar and default else None
    row["kahypar_time_ratio"] = (ratio(default["time"], kahypar.get("time")) if kahypar and default else None)
    cells = [inst.name, str(k), f"{eps:g}"]
    for (tool, preset), s in per.items():
        cells += [fmt(s["best"]), fmt(s["time"], 2)]
    cells += [fmt(ref)] + [fmt(x) for x in row["ratios"].values()] + [fmt(row["kahypar_ratio"])]
    notes = ([ref_note] if ref_note else []) + \
        [f"{'zoltan' if t == 'zoltan' else p}: {s['note']}" for (t, p), s in per.items() if s["note"]]
    cells.append("; ".join(notes))
    table.add(cells)
    return row


def run_suite(args, tools, instances, table, notes):
    suite_ref = published_cuts(os.path.join(args.shared, "hypergraphs", "suite", "REFERENCE.md"))
    kahypar = parse_reference(os.path.join(args.shared, "hypergraphs", "REFERENCE.md"))
    plan = []  # (block, instance, k, eps, fixed, reference, note on the reference)
    for block in args.blocks:
        for inst in instances:
            if block == "published" and (inst.origin == "suite" or inst.file == "ISPD98_ibm01.hgr"):
                ref, note = suite_ref.get((inst.file, 2, 0.04)), ""
                if ref is None and (inst.file, 2) in kahypar:
                    # KaHyPar's best at eps 0.03, a stricter balance than 0.04: a fair bound.
                    ref, note = kahypar[(inst.file, 2)]["best"], "reference: KaHyPar at eps 0.03 (REFERENCE.md)"
                if ref is None:
                    notes.append(f"published: no reference for {inst.file}")
                plan.append((block, inst, 2, 0.04, False, ref, note))
            elif block == "peer":
                plan += [(block, inst, k, 0.03, False, None, "") for k in args.ks]
            elif block == "fixed" and inst.fix:
                plan.append((block, inst, inst.fix_k, 0.05, True, None, ""))
    rows, runs, current, hg = [], [], None, None
    titles = {"published": "k = 2, eps 0.04: best published cut (suite/REFERENCE.md)",
              "peer": "eps 0.03: Zoltan PHG's best in this run (KaHyPar: REFERENCE.md)",
              "fixed": "remap hypergraphs at their K, processors fixed, eps 0.05: Zoltan PHG's best"}
    block_now = None
    for block, inst, k, eps, fixed, ref, ref_note in plan:
        if block != block_now:
            table.start(titles[block])
            block_now = block
        if inst.path != current:
            hg, current = hypergraph_check.Hgr(inst.path), inst.path  # read once per instance and block
        if k > hg.num_vertices:
            notes.append(f"skipped {inst.name} at k = {k}: only {hg.num_vertices} vertices")
            continue
        # REFERENCE.md's KaHyPar figures are at eps 0.03: the peer block's.
        kahypar_row = kahypar.get((inst.file, k)) if block == "peer" else None
        rows.append(run_row(tools, table, block, inst, k, eps, fixed, hg, ref, kahypar_row, runs, ref_note))
    return rows, runs


# ---------------------------------------------------------------------------------------------
# Geometric means and the targets of issue 20
# ---------------------------------------------------------------------------------------------

def geomean(values):
    values = [v for v in values if v is not None and v > 0]
    return (math.exp(sum(math.log(v) for v in values) / len(values)), len(values)) if values else (None, 0)


def summary_lines(args, rows):
    lines = ["geometric means of best km1 / reference (instances with both):"]
    for block in BLOCKS:
        for k in sorted({r["k"] for r in rows if r["block"] == block}):
            for preset in args.presets:
                sel = [r["ratios"].get(preset) for r in rows if r["block"] == block and r["k"] == k]
                g, n = geomean(sel)
                if not n:
                    continue
                line = f"  {block:9s} k = {k:<4d} {preset:8s} {fmt(g)} over {n} (max {fmt(max(x for x in sel if x))})"
                gen = [r["ratios"].get(preset) for r in rows
                       if r["block"] == block and r["k"] == k and r["instance"].origin == "generated"]
                g, n = geomean(gen)
                lines.append(line + (f"; generated {fmt(g)} over {n}" if n and block == "peer" else ""))
    return lines


def target_lines(args, rows):
    lines = ["targets of issue 20 (benchmark figures):"]
    if args.mode != "recursive":
        lines.append(f"  (hgpart -m {args.mode} in every hgpart row)")
    if args.instances or args.seeds != [1, 2, 3] or args.ks != [2, 8, 32, 128] or set(args.blocks) != set(BLOCKS):
        lines.append("  (a partial run: --quick, --instances, --seeds, --ks or --blocks; verdicts cover its rows only)")

    def verdict(name, ok, detail):
        status = "not measured" if ok is None else "met" if ok else "NOT MET"
        lines.append(f"  [{status}] {name}: {detail}")

    pub = [r for r in rows if r["block"] == "published"]
    for preset, key in (("default", "published_default"), ("quality", "published_quality")):
        mean_bound, max_bound = TARGETS[key]
        sel = [r["ratios"].get(preset) for r in pub]
        g, n = geomean(sel)
        if not n or preset not in args.presets:
            verdict(f"k = 2, eps 0.04, {preset}", None, "no rows")
            continue
        worst = max(x for x in sel if x is not None)
        missing = len(sel) - n
        verdict(f"k = 2, eps 0.04, {preset}: geomean <= {mean_bound}, none above {max_bound}",
                g <= mean_bound and worst <= max_bound and not missing,
                f"geomean {fmt(g)} over {n}, max {fmt(worst)}" + (f", {missing} without a result" if missing else ""))
    times = [r["per"][("hgpart", "default")]["time"] for r in pub if ("hgpart", "default") in r["per"]]
    if times and all(t is not None for t in times):
        verdict(f"suite k = 2 default, every median time <= {TARGETS['suite_k2_seconds']} s",
                max(times) <= TARGETS["suite_k2_seconds"], f"max {max(times):.2f} s")
    else:
        verdict("suite k = 2 time", None, "no rows")
    k8 = [r for r in rows if r["block"] == "peer" and r["k"] == 8]
    kah = [r["kahypar_ratio"] for r in k8 if r["kahypar"]]
    verdict(f"k = 8 ibm01 / delaunay_n15 default <= {TARGETS['kahypar_k8']} x KaHyPar",
            None if not kah or None in kah else max(kah) <= TARGETS["kahypar_k8"],
            ", ".join(f"{r['instance'].name} {fmt(r['kahypar_ratio'])}" for r in k8 if r["kahypar"]) or "no rows")
    for preset, key in (("default", "generated_k8_default"), ("quality", "generated_k8_quality")):
        sel = [r["ratios"].get(preset) for r in k8 if r["instance"].origin == "generated"]
        g, n = geomean(sel)
        verdict(f"k = 8 generated, {preset} <= {TARGETS[key]} x Zoltan on each",
                None if not n else max(x for x in sel if x is not None) <= TARGETS[key] and n == len(sel),
                f"max {fmt(max(x for x in sel if x is not None))}, geomean {fmt(g)} over {n} of {len(sel)}"
                if n else "no rows (Zoltan not run or k = 8 not in --ks)")
    pairs = [(r["per"][("hgpart", "default")]["best"], r["per"][("hgpart", "quality")]["best"], r) for r in rows
             if ("hgpart", "default") in r["per"] and ("hgpart", "quality") in r["per"]]
    pairs = [(d, q, r) for d, q, r in pairs if d is not None and q is not None]
    worse = [f"{r['instance'].name} k={r['k']}" for d, q, r in pairs if q > d]
    verdict("quality no worse than default anywhere", None if not pairs else not worse,
            f"{len(worse)} of {len(pairs)} rows worse" + (f": {', '.join(worse[:6])}" if worse else ""))
    tr = [r["kahypar_time_ratio"] for r in rows if r["block"] == "peer" and r["kahypar_time_ratio"] is not None]
    verdict(f"default time <= {TARGETS['kahypar_time_ratio']} x KaHyPar's on REFERENCE.md rows",
            max(tr) <= TARGETS["kahypar_time_ratio"] if tr else None, f"max {fmt(max(tr))}" if tr else "no rows")
    big = [r for r in rows if r["instance"].name == BIG_INSTANCE and r["k"] == 128 and r["block"] == "peer"]
    if big and ("hgpart", "default") in big[0]["per"] and big[0]["per"][("hgpart", "default")]["time"] is not None:
        s = big[0]["per"][("hgpart", "default")]
        verdict(f"{BIG_INSTANCE} k = 128 default <= {TARGETS['big_k128_seconds']:.0f} s and "
                f"<= {TARGETS['big_k128_gb']:.0f} GB", s["time"] <= TARGETS["big_k128_seconds"] and
                s["rss_mb"] / 1024 <= TARGETS["big_k128_gb"], f"{s['time']:.1f} s, {s['rss_mb'] / 1024:.2f} GB max RSS")
    else:
        verdict(f"{BIG_INSTANCE} k = 128 time and memory", None, "not run")
    verdict("remap: hp1 km1 and time under pvr --simulate 24; determinism; fixed vertices; malformed input", None,
            "checked by pvr --simulate and the tests, not by this suite")
    return lines


def main():
    args = parse_args()
    notes = []
    tools = Tools(args, notes)
    instances = find_instances(args, notes)
    for n in notes:
        print(f"hypergraph_suite: {n}", file=sys.stderr)
    notes.clear()
    print(f"hypergraph_suite: {len(instances)} instances, seeds {args.seeds}, presets {args.presets}, "
          f"peer {'zoltan_phg' if tools.zoltan else 'none'}; hgpart writes with {tools.partition_flag}")
    table = Table(tools.configs())
    rows, runs = run_suite(args, tools, instances, table, notes)
    summary = summary_lines(args, rows) + [""] + target_lines(args, rows)
    print()
    print("\n".join(summary))
    for n in notes:
        print(f"hypergraph_suite: {n}", file=sys.stderr)
    if args.csv:
        fields = ["block", "instance", "class", "k", "eps", "tool", "preset", "seed", "status", "km1", "cut",
                  "imbalance", "feasible", "fixed_ok", "time_s", "rss_mb", "error"]
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
            w.writeheader()
            w.writerows(runs)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(f"# Hypergraph suite\n\n`{' '.join(['bench/hypergraph_suite.py'] + sys.argv[1:])}`, "
                    f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, seeds {args.seeds}\n\n")
            f.write("\n".join(table.markdown()) + "\n```\n" + "\n".join(summary) + "\n```\n")
    failed = sum(r["status"] == "error" for r in runs)
    if failed:
        print(f"hypergraph_suite: {failed} of {len(runs)} runs failed", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
