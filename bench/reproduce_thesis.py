#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
"""Reproduce the thesis's chapter-7 experiments with the remap simulation (issue 4).

Runs the remap for K virtual processors with build/bench/remap_simulate (the experiment driver:
`pvr --simulate` with the knobs a user does not need, such as the clustering graph's weighting
schemes of table 7.4 and the partitioner's; the invocation lives in run_simulation() only) on Blunt Fin (mesh=bluntfin) and Combustion
chamber (mesh=comb) and prints text tables in the spirit of the thesis's

  table 7.3   clusters per processor C in {50, 100, 200} against K: LI and normalised T_pre
  table 7.4   the six weighting schemes of the clusterization graph (K = 8, 400x400): p, TVoC, T_pre
  table 7.5   the four work-load schemes (K = 16, 400x400): c, p, LI, TVoC, T_wlc, T_hp
  table 7.6   LI and TVoC for K = 4, 12, 20 at 400x400 and 800x800
  fig. 7.1-3  one-phase HP (hp1) against jagged partitioning (JP) for K = 4 ... 24 (800x800):
              LI (true), preprocessing time t_wlc + t_hf + t_hp, TVoC
  supplement  (not in the thesis) where TVoC comes from: visible, local and replicated bytes
  oracle      (not in the thesis) the lowest TVoC found for any partition: simulated annealing
              after hp1 and from its own multilevel partition, and hp1 without a balance bound

with the thesis's numbers beside ours where they are comparable. Absolute bytes and seconds are not
comparable (different byte model, a 1999 Parsytec CC-24 against one shared 2-core VM, a
sequential simulation without the cluster-migration time T_cm), so the tables compare ratios
(TVoC against a reference row, HP/JP) and LI values (both in percent).

Usage:  python3 bench/reproduce_thesis.py [--quick] [--sim PATH] [--tables 7.3,7.4,7.5,7.6,fig,supp,oracle,bands]
Standard library only.
"""

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SIM = os.path.join(HERE, "..", "build", "bench", "remap_simulate")
MESHES = [("bluntfin", "BF", "Blunt Fin"), ("comb", "CC", "Combustion chamber")]

# ---------------------------------------------------------------------------------------------
# REFERENCE DATA transcribed from the thesis (/work/shared/seed/000_a7c274e79f867784.txt, OCR
# text of chapter 7, "Experimental Results"). These are published numbers, not outputs of this
# script. Units as in the thesis: LI in percent (max/avg samplings - 1), TVoC in KBytes, times in
# seconds on a Parsytec CC-24 (133 MHz PowerPC 604 nodes). OCR glitches are corrected only where
# the intended digits are obvious; comments say where.
# ---------------------------------------------------------------------------------------------

# Table 7.3 (section 7.2, seed lines ~912-929): C clusters per processor, averaged over all three
# data sets (BF, CC, OP) at 400x400, 3 view points x 4 seeds. Per K: C -> (LI %, T_pre normalised
# to the lowest T_pre in the table).
THESIS_T73 = {
    4: {50: (3.367, 1.742), 100: (1.940, 1.947), 200: (1.345, 2.360)},
    8: {50: (4.589, 1.158), 100: (3.689, 1.327), 200: (3.201, 1.567)},
    12: {50: (5.891, 1.027), 100: (4.258, 1.271), 200: (4.299, 1.417)},
    16: {50: (6.255, 1.009), 100: (5.291, 1.243), 200: (5.260, 1.404)},
    20: {50: (8.738, 1.005), 100: (7.938, 1.150), 200: (7.203, 1.395)},
    24: {50: (10.220, 1.000), 100: (9.590, 1.144), 200: (9.116, 1.391)},
}

# Table 7.4 (section 7.2, seed lines ~931-941): weighting schemes (W_V, W_E) of the
# clusterization graph, K = 8, 400x400. Per data set: (pins p, TVoC KB, T_pre s).
# OCR: the CC T_pre of (CV, FA) reads "1.977", out of line with the other CC rows (1.19-1.26);
# kept as printed.
THESIS_T74 = {
    ("1", "1"): {"BF": (9609, 17261, 1.216), "CC": (9083, 21022, 1.260), "OP": (7939, 42102, 1.855)},
    ("1", "FA"): {"BF": (6929, 15969, 1.070), "CC": (8278, 20775, 1.196), "OP": (5279, 38244, 1.604)},
    ("CA", "1"): {"BF": (11827, 17382, 1.473), "CC": (9079, 20789, 1.254), "OP": (10213, 43484, 2.197)},
    ("CA", "FA"): {"BF": (8653, 16344, 1.171), "CC": (8273, 20363, 1.198), "OP": (6651, 39547, 1.858)},
    ("CV", "1"): {"BF": (11526, 17131, 1.363), "CC": (9099, 20601, 1.248), "OP": (9166, 42254, 2.046)},
    ("CV", "FA"): {"BF": (8120, 16037, 1.126), "CC": (8290, 20907, 1.977), "OP": (6228, 38314, 1.731)},
}

# Table 7.5 (section 7.3, seed lines ~945-952 and 978): work-load schemes, Oxygen Post only
# (not available here), K = 16, 400x400, SCA, fixed granularity 20 pixels per screen cell.
# Per scheme: (c screen cells, p pins, LI %, TVoC KB, T_wlc s, T_hp s).
THESIS_T75 = {
    "inside-outside": (342, 7837, 6.181, 45036, 0.615, 0.345),
    "cell-box": (354, 8648, 8.353, 47888, 0.410, 0.376),
    "cluster-box": (384, 10323, 10.150, 51339, 0.256, 0.448),
    "exact": (342, 7837, 5.521, 44969, 2.612, 0.340),
}

# Table 7.6 (section 7.3, seed lines ~963-976): one-phase HP, LI % and TVoC KB.
# Per (data set, K): (LI 400, TVoC 400, LI 800, TVoC 800). (OP K=12 800 TVoC reads "14468" in the
# OCR, almost certainly 44468; OP is not used here.)
THESIS_T76 = {
    ("BF", 4): (3.427, 13506, 1.646, 12947),
    ("BF", 12): (6.205, 21337, 7.626, 21606),
    ("BF", 20): (12.825, 24811, 9.904, 25370),
    ("CC", 4): (1.005, 17002, 1.383, 17141),
    ("CC", 12): (5.441, 28314, 5.739, 29562),
    ("CC", 20): (11.447, 35142, 11.678, 34568),
}

# Figures 7.1-7.3 (section 7.5, seed lines ~1042-1065): HP vs JP, Oxygen Post, 1200x1200,
# K = 4..24. The plots themselves are images and carry no numbers in the OCR text; only the text's
# claims are available:
THESIS_FIG_CLAIMS = [
    "fig 7.1: HP has good LI at low K but its LI grows quickly with K; JP's LI grows more slowly",
    "fig 7.2: HP incurs slightly less preprocessing overhead than JP",
    "fig 7.3: HP needs much less TVoC, increasingly so with K; ~30% less than JP at K = 24 "
    "(HP/JP ~ 0.70)",
    "sec 7.5: small data sets / images: HP ~10% less TVoC than JP on average (HP/JP ~ 0.90)",
    "sec 6 (seed line ~791): at similar LI, HP TVoC ~25% less than JP on average (HP/JP ~ 0.75)",
]
THESIS_HP_JP_TVOC_K24 = 0.70  # section 7.5, "approximately 30% less ... at 24 processors"
THESIS_HP_JP_TVOC_AVG = 0.75  # section 6 summary, "25% less ... on the average"


# ---------------------------------------------------------------------------------------------
# The one place that knows how to invoke the simulator.
# ---------------------------------------------------------------------------------------------
_CACHE = {}


def run_simulation(sim, mesh, k, frames, rotate, size, models="hp1,hp2,jagged",
                   scheme="inside-outside", clusters=100, vw="1", ew="FA", dist="sca", extra=None):
    """Runs one simulation; returns (records, info). records: list of the JSON objects the driver
    prints per frame and model; info: wall time and the clustering line of stderr.
    The driver is build/bench/remap_simulate key=value ... (its header lists the keys)."""
    args = {"mesh": mesh, "k": k, "frames": frames, "rotate": rotate, "size": size,
            "models": models, "scheme": scheme, "clusters": clusters, "vw": vw, "ew": ew,
            "dist": dist}
    args.update(extra or {})
    key = tuple(sorted((a, str(b)) for a, b in args.items()))
    if key in _CACHE:
        return _CACHE[key]
    if REPLAY is not None:
        if repr(key) not in REPLAY:
            sys.exit("reproduce_thesis: --replay file has no run %s" % (key,))
        _CACHE[key] = tuple(REPLAY[repr(key)])
        return _CACHE[key]
    cmd = [sim] + ["%s=%s" % (a, b) for a, b in args.items()]
    t0 = time.monotonic()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    if proc.returncode != 0:
        sys.exit("reproduce_thesis: %s failed (%d):\n%s" % (" ".join(cmd), proc.returncode, proc.stderr))
    records = [json.loads(line) for line in proc.stdout.splitlines() if line.startswith("{")]
    info = {"wall": wall, "cmd": " ".join(cmd[1:])}
    m = re.search(r"(\d+) clusters \((\d+) disconnected, (\d+) gathered\) in ([0-9.e+-]+) s", proc.stderr)
    if m:
        info.update(clusters=int(m.group(1)), t_cluster=float(m.group(4)))
    _CACHE[key] = (records, info)
    global TOTAL_SIM_TIME, RUNS
    TOTAL_SIM_TIME += wall
    RUNS += 1
    if VERBOSE:
        print("  [%5.1fs] %s" % (wall, info["cmd"]), file=sys.stderr)
    return records, info


TOTAL_SIM_TIME = 0.0
RUNS = 0
VERBOSE = False
REPLAY = None  # {repr(key): [records, info]} from --replay


def avg(records, model, scheme=None, field=None, fn=None):
    rs = [r for r in records if r["model"] == model and (scheme is None or r["scheme"] == scheme)]
    if not rs:
        return float("nan")
    vals = [fn(r) if fn else r[field] for r in rs]
    return sum(vals) / len(vals)


def li_pct(records, model, scheme=None):
    return 100.0 * avg(records, model, scheme, fn=lambda r: r["li_true"] if r["li_true"] is not None else float("nan"))


def tpre(records, model, scheme=None):
    return avg(records, model, scheme, fn=lambda r: r["t_wlc"] + r["t_hf"] + r["t_hp"])


def mb(records, model, field="tvoc_bytes", scheme=None):
    return avg(records, model, scheme, field) / 1e6


def table(title, header, rows, note=None):
    print()
    print(title)
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(header)]
    line = "  ".join(str(h).rjust(w) for h, w in zip(header, widths))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join(str(c).rjust(w) for c, w in zip(r, widths)))
    if note:
        for n in note if isinstance(note, list) else [note]:
            print("  " + n)
    sys.stdout.flush()


def f(x, d=2):
    return "-" if x is None or x != x else ("%.*f" % (d, x))


# ---------------------------------------------------------------------------------------------
def table_7_3(cfg):
    ks, cs = cfg["t73_k"], [50, 100, 200]
    ours = {}
    for k in ks:
        for c in cs:
            lis, tps = [], []
            for mesh, _, _ in MESHES:
                recs, _ = run_simulation(cfg["sim"], mesh, k, cfg["t73_frames"], 360.0 / cfg["t73_frames"],
                                         400, models="hp1", clusters=c)
                lis.append(li_pct(recs, "hp1"))
                tps.append(tpre(recs, "hp1"))
            ours[(k, c)] = (sum(lis) / len(lis), sum(tps) / len(tps))
    tmin = min(v[1] for v in ours.values())
    header = ["K"]
    for c in cs:
        header += ["C=%d LI%% th" % c, "ours", "Tp th", "ours", "Tp/C50 th", "ours"]
    rows = []
    for k in ks:
        row = [k]
        for c in cs:
            th = THESIS_T73[k][c]
            row += [f(th[0]), f(ours[(k, c)][0]), f(th[1], 3), f(ours[(k, c)][1] / tmin, 3),
                    f(th[1] / THESIS_T73[k][50][1]), f(ours[(k, c)][1] / ours[(k, 50)][1])]
        rows.append(row)
    table("Table 7.3 - clusters per processor C (hp1, 400x400, %d views 360/%d deg apart, mean of BF and CC; "
          "thesis: mean of BF, CC, OP)" % (cfg["t73_frames"], cfg["t73_frames"]), header, rows,
          ["LI = true load imbalance in %; Tp = T_pre normalised to the lowest in the table "
           "(ours: t_wlc+t_hf+t_hp, no migration; thesis includes T_cm);",
           "Tp/C50 = T_pre against C=50 at the same K (the thesis's T_wlc is split over K processors, ours is "
           "sequential, so only the within-row ratio is comparable)"])


def table_7_4(cfg):
    schemes = [("1", "1"), ("1", "FA"), ("CA", "1"), ("CA", "FA"), ("CV", "1"), ("CV", "FA")]
    for mesh, tag, name in MESHES:
        rows, ref = [], None
        for vw, ew in schemes:
            recs, info = run_simulation(cfg["sim"], mesh, 8, cfg["t74_frames"], 360.0 / cfg["t74_frames"], 400,
                                        models="hp1", vw=vw, ew=ew)
            p, tv, tp = avg(recs, "hp1", field="pins"), mb(recs, "hp1"), tpre(recs, "hp1")
            th = THESIS_T74[(vw, ew)][tag]
            if ref is None:
                ref = (p, tv, th)
            rows.append([vw, ew, th[0], "%.0f" % p, f(th[0] / ref[2][0]), f(p / ref[0]),
                         th[1], f(tv), f(th[1] / ref[2][1], 3), f(tv / ref[1], 3), f(th[2], 3), f(tp, 3),
                         f(li_pct(recs, "hp1"))])
        table("Table 7.4 - weighting schemes, %s (hp1, K=8, 400x400, %d views)" % (name, cfg["t74_frames"]),
              ["W_V", "W_E", "p th", "ours", "p/p11 th", "ours", "TVoC KB th", "ours MB", "TVoC/11 th", "ours",
               "Tpre th", "ours", "LI% ours"], rows,
              "ratios are against the (1,1) row; ours Tpre = t_wlc+t_hf+t_hp in s on this VM")


def table_7_5(cfg):
    schemes = ["inside-outside", "cell-box", "cluster-box", "exact"]
    names = {"inside-outside": "I.O. test", "cell-box": "Cell B.B.", "cluster-box": "Cluster B.B.", "exact": "Exact"}
    for mesh, tag, name in MESHES:
        recs, _ = run_simulation(cfg["sim"], mesh, 16, cfg["t75_frames"], 360.0 / cfg["t75_frames"], 400,
                                 models="hp1", scheme=",".join(schemes))
        rows = []
        io_tv = mb(recs, "hp1", scheme="inside-outside")
        for s in schemes:
            th = THESIS_T75[s]
            tv = mb(recs, "hp1", scheme=s)
            rows.append([names[s], th[0], "%.0f" % avg(recs, "hp1", s, "screen_cells"), th[1],
                         "%.0f" % avg(recs, "hp1", s, "pins"), f(th[2]), f(li_pct(recs, "hp1", s)),
                         f(th[3] / THESIS_T75["inside-outside"][3], 3), f(tv / io_tv, 3),
                         f(th[4], 3), f(avg(recs, "hp1", s, "t_wlc"), 3), f(th[5], 3), f(avg(recs, "hp1", s, "t_hp"), 3)])
        table("Table 7.5 - work-load schemes, %s (hp1, K=16, 400x400, %d views; thesis: Oxygen Post, g = 20 px fixed; "
              "ours: adaptive grid)" % (name, cfg["t75_frames"]),
              ["scheme", "c th", "ours", "p th", "ours", "LI% th", "ours", "TVoC/IO th", "ours", "Twlc th", "ours",
               "Thp th", "ours"], rows)


def table_7_6(cfg):
    rows = []
    for mesh, tag, name in MESHES:
        base = {}
        for k in (4, 12, 20):
            vals = []
            for size in (400, 800):
                recs, _ = run_simulation(cfg["sim"], mesh, k, cfg["frames"], cfg["rotate"], size)
                vals.append((li_pct(recs, "hp1"), mb(recs, "hp1")))
            th = THESIS_T76[(tag, k)]
            if k == 4:
                base = {"th400": th[1], "th800": th[3], "o400": vals[0][1], "o800": vals[1][1]}
            rows.append([tag, k, f(th[0]), f(vals[0][0]), f(th[1] / base["th400"]), f(vals[0][1] / base["o400"]),
                         f(vals[0][1]), f(th[2]), f(vals[1][0]), f(th[3] / base["th800"]), f(vals[1][1] / base["o800"]),
                         f(vals[1][1]), f(th[3] / th[1], 3), f(vals[1][1] / vals[0][1], 3)])
    table("Table 7.6 - LI and TVoC of one-phase HP (hp1, %d frames x %g deg)" % (cfg["frames"], cfg["rotate"]),
          ["set", "K", "400 LI% th", "ours", "TVoC/K4 th", "ours", "ours MB", "800 LI% th", "ours", "TVoC/K4 th",
           "ours", "ours MB", "TVoC800/400 th", "ours"], rows)


def figures(cfg):
    summary = []
    for mesh, tag, name in MESHES:
        rows = []
        for k in cfg["fig_k"]:
            recs, _ = run_simulation(cfg["sim"], mesh, k, cfg["frames"], cfg["rotate"], cfg["fig_size"])
            hp, hp2, jp = mb(recs, "hp1"), mb(recs, "hp2"), mb(recs, "jagged")
            rows.append([k, f(li_pct(recs, "hp1")), f(li_pct(recs, "jagged")),
                         f(tpre(recs, "hp1"), 3), f(tpre(recs, "jagged"), 3),
                         f(hp), f(jp), f(hp / jp, 3), f(hp2 / jp, 3),
                         f(mb(recs, "hp1", "visible_bytes")), f(mb(recs, "hp1", "local_bytes")),
                         f(mb(recs, "jagged", "local_bytes"))])
            summary.append((tag, k, hp / jp))
        table("Figures 7.1-7.3 - HP (hp1) vs JP (jagged), %s, %dx%d, %d frames x %g deg" %
              (name, cfg["fig_size"], cfg["fig_size"], cfg["frames"], cfg["rotate"]),
              ["K", "LI% HP", "LI% JP", "Tpre HP", "Tpre JP", "TVoC MB HP", "JP", "HP/JP", "hp2/JP",
               "visible MB", "local MB HP", "local MB JP"], rows,
              ["Tpre = t_wlc+t_hf+t_hp in s (hp1's t_hp includes its warm starts from hp2 and jagged); "
               "visible = bytes of all clusters some processor needs; local = of those, bytes already on a processor "
               "that renders them"])
    ratios = [r for _, _, r in summary]
    k24 = [r for _, k, r in summary if k == 24]
    print()
    print("HP/JP TVoC ratio: ours mean %.3f over %d (set, K) points%s; thesis ~%.2f at K=24 (OP 1200^2), "
          "~%.2f on average, ~0.90 for small problems" %
          (sum(ratios) / len(ratios), len(ratios),
           (", K=24: " + ", ".join("%.3f" % r for r in k24)) if k24 else "",
           THESIS_HP_JP_TVOC_K24, THESIS_HP_JP_TVOC_AVG))
    print("Thesis claims for figures 7.1-7.3 (the plots carry no numbers in the OCR):")
    for c in THESIS_FIG_CLAIMS:
        print("  - " + c)


def supplement(cfg):
    """Not in the thesis: where TVoC comes from. TVoC = sum over visible clusters of cost x (processors
    that render it, minus 1 if its owner is one of them) = replicated - local."""
    k = cfg["fig_k"][-1]
    for mesh, tag, name in MESHES:
        rows = []
        for dist in ("sca", "nca"):
            recs, _ = run_simulation(cfg["sim"], mesh, k, cfg["frames"], cfg["rotate"], cfg["fig_size"],
                                     models="hp1,hp2,jagged,jagged-grid", dist=dist)
            jp = mb(recs, "jagged")
            for model in ("hp1", "hp2", "jagged", "jagged-grid"):
                tv, vis, loc = mb(recs, model), mb(recs, model, "visible_bytes"), mb(recs, model, "local_bytes")
                # Share of the visible bytes in 1, 2, 3, 4, 5+ regions (older --replay files lack it).
                by = "-"
                if all("visible_bytes_by_regions" in r for r in recs):
                    by = "/".join("%.0f" % (100 * avg(recs, model, fn=lambda r, i=i: r["visible_bytes_by_regions"][i])
                                            / (vis * 1e6)) for i in range(5))
                rows.append([dist, model, f(li_pct(recs, model)), f(100 * avg(recs, model, field="li_est")), f(tv),
                             f(tv / jp, 3), f(vis), f(loc), f((tv + loc) / vis, 3), by])
        table("Supplement - where TVoC comes from, %s, K=%d, %dx%d, %d frames (not in the thesis)" %
              (name, k, cfg["fig_size"], cfg["fig_size"], cfg["frames"]),
              ["dist", "model", "LI% true", "LI% est", "TVoC MB", "/jagged", "visible MB", "local MB",
               "copies/visible", "in 1/2/3/4/5+ regions %"], rows,
              ["copies/visible = (TVoC + local) / visible: processors each visible byte is rendered on; "
               "jagged-grid = jagged with cuts on the screen grid the hypergraph sees; in r regions = the "
               "visible bytes of clusters whose footprint falls in r processors' regions (rendered r times)"])


def oracle(cfg):
    """Not in the thesis: how low can any partition of the screen cells go? hp1, then simulated
    annealing after hp1's polish and from hp1's own multilevel partition (hgp::anneal,
    remap_simulate anneal=N), and hp1 with the balance bound all but dropped (eps=1), against
    jagged; K = 24, aligned grid, replicas kept (pvr's default) and dropped (the thesis's model)."""
    k, moves = cfg["fig_k"][-1], cfg["anneal_moves"]
    for mesh, _, name in MESHES:
        rows = []
        for keep in (1, 0):
            base = {"keep": keep, "align": 1}
            runs = [("jagged", "jagged", {}), ("hp1", "hp1", {}),
                    ("hp1 + annealing", "hp1", {"anneal": moves}),
                    ("annealing from own partition", "hp1", {"anneal": moves, "jstart": 0, "hp2start": 0}),
                    ("hp1, eps = 1", "hp1", {"eps": 1.0})]
            jp = None
            for label, model, extra in runs:
                recs, _ = run_simulation(cfg["sim"], mesh, k, cfg["frames"], cfg["rotate"], cfg["fig_size"],
                                         models=model, extra=dict(base, **extra))
                tv = mb(recs, model)
                jp = tv if jp is None else jp
                rows.append(["kept" if keep else "dropped", label, f(tv), f(tv / jp, 3) if jp else "-", f(li_pct(recs, model)),
                             f(100 * avg(recs, model, field="li_est"))])
        table("Oracle - the lowest TVoC found for any partition, %s, K=%d, %dx%d, %d frames, aligned grid "
              "(not in the thesis)" % (name, k, cfg["fig_size"], cfg["fig_size"], cfg["frames"]),
              ["replicas", "partition", "TVoC MB", "/jagged", "LI% true", "LI% est"], rows,
              ["annealing: %d simulated-annealing moves per frame (hgp::anneal); own partition: hp1's multilevel "
               "partition of the one-phase hypergraph, without its warm starts; target of issue 4: hp1 <= 0.65 x "
               "jagged at true LI <= 5%%" % moves])


def bands(cfg):
    """Not in the thesis: the target's turntable (azimuth steps at elevation 0) keeps a point on its
    screen row, so K horizontal bands barely move from frame to frame. Jagged with p = K (jp=K), hp1
    from those stripes, the bands model (remap/bands.h: the cuts that migrate least within the bound,
    by dynamic programming), and hp1 from the bands model's bands with a looser bound for them
    (bstart=1 beps=0.12) and eps = 0.01 on 2,000 screen cells, against the thesis's jagged and pvr's
    default hp1; K = 24, aligned grid, replicas kept (pvr's default)."""
    k = cfg["fig_k"][-1]
    stripe_knobs = {"jp": k, "hp2start": 0, "eps": 0.01, "cells": 2000}
    band_knobs = {"bstart": 1, "beps": 0.12, "hp2start": 0, "eps": 0.01, "cells": 2000}
    for mesh, _, name in MESHES:
        base = {"keep": 1, "align": 1}
        runs = {}
        for key, models, knobs in (("default", "hp1,jagged", {}), ("stripes", "hp1,jagged", stripe_knobs),
                                   ("bands", "hp1,hp2,bands", band_knobs)):
            runs[key], _ = run_simulation(cfg["sim"], mesh, k, cfg["frames"], cfg["rotate"], cfg["fig_size"],
                                          models=models, extra=dict(base, **knobs))
        jp, jp_li = mb(runs["default"], "jagged"), li_pct(runs["default"], "jagged")
        p = jaggedStripes(k)
        rows = []
        for label, key, model in (("jagged %d x %d (the thesis's)" % (p, k // p), "default", "jagged"),
                                  ("hp1, pvr's default", "default", "hp1"),
                                  ("jagged, %d stripes (jp=%d)" % (k, k), "stripes", "jagged"),
                                  ("hp1 from the stripes", "stripes", "hp1"),
                                  ("bands model (eps = 0.01)", "bands", "bands"),
                                  ("hp1 from the bands", "bands", "hp1"),
                                  ("hp2 at the same eps", "bands", "hp2")):
            recs = runs[key]
            rows.append([label, f(mb(recs, model)), f(mb(recs, model) / jp, 3), f(li_pct(recs, model)),
                         f(100 * avg(recs, model, field="li_est"))])
        notes = []
        for label, key, knobs in (("hp1 from the stripes", "stripes", stripe_knobs), ("hp1 from the bands", "bands", band_knobs)):
            hp, hp_li = mb(runs[key], "hp1"), li_pct(runs[key], "hp1")
            met = hp <= 0.65 * jp and hp_li <= 5.0 and jp_li >= hp_li - 1.0
            notes.append("%s: %s; issue 4's TVoC target (hp1 <= 0.65 x jagged, true LI <= 5%%, jagged's LI not lower "
                         "by more than 1 point): %s" % (label, " ".join("%s=%s" % kv for kv in knobs.items()),
                                                        "met" if met else "not met"))
        table("Turntable bands - %s, K=%d, %dx%d, %d frames x %g deg, aligned grid, replicas kept (not in the thesis)" %
              (name, k, cfg["fig_size"], cfg["fig_size"], cfg["frames"], cfg["rotate"]),
              ["partition", "TVoC MB", "/jagged", "LI% true", "LI% est"], rows, notes)


def jaggedStripes(k):
    """p of jagged's p x q at K = k: the largest divisor of k not above sqrt(k) (models.h)."""
    return max(d for d in range(1, int(k ** 0.5) + 1) if k % d == 0)


def main():
    global VERBOSE, REPLAY
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sim", default=DEFAULT_SIM, help="simulator binary (default build/bench/remap_simulate)")
    ap.add_argument("--quick", action="store_true", help="fewer frames and K (a few minutes)")
    ap.add_argument("--frames", type=int, help="frames of the rotation for table 7.6 and the figures")
    ap.add_argument("--tables", default="7.3,7.4,7.5,7.6,fig,supp,oracle,bands",
                    help="comma list of 7.3,7.4,7.5,7.6,fig,supp,oracle,bands")
    ap.add_argument("--save", help="write every run's records to this JSON file (for --replay)")
    ap.add_argument("--replay", help="print the tables from a --save file instead of running the simulator")
    ap.add_argument("-v", "--verbose", action="store_true", help="print each simulator run on stderr")
    a = ap.parse_args()
    VERBOSE = a.verbose
    if a.replay:
        with open(a.replay) as fh:
            REPLAY = json.load(fh)
    elif not os.access(a.sim, os.X_OK):
        sys.exit("reproduce_thesis: simulator %s not found (build the remap_simulate target, or pass --sim)" % a.sim)
    if a.quick:
        cfg = dict(frames=2, rotate=30.0, fig_k=[4, 12, 24], fig_size=800, t73_k=[4, 12, 24], t73_frames=2,
                   t74_frames=2, t75_frames=2, anneal_moves=1000000)
    else:
        cfg = dict(frames=12, rotate=30.0, fig_k=[4, 8, 12, 16, 20, 24], fig_size=800, t73_k=[4, 8, 12, 16, 20, 24],
                   t73_frames=3, t74_frames=4, t75_frames=4, anneal_moves=5000000)
    if a.frames:
        cfg["frames"] = a.frames
    cfg["sim"] = a.sim
    tables = a.tables.split(",")
    print("reproduce_thesis: %s run, %s, %s, %d cores" %
          ("quick" if a.quick else "full", time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
           platform.platform(), os.cpu_count() or 0))
    print("settings: simulator %s; defaults SCA, vw=1 ew=FA, inside-outside, C=100, 450 screen cells, eps=0.05;"
          " fig/7.6 frames=%d rotate=%g; figure K=%s at %d^2; 7.3 K=%s, %d views; 7.4 %d views; 7.5 %d views" %
          (os.path.relpath(a.sim), cfg["frames"], cfg["rotate"], cfg["fig_k"], cfg["fig_size"], cfg["t73_k"],
           cfg["t73_frames"], cfg["t74_frames"], cfg["t75_frames"]))
    t0 = time.monotonic()
    if "fig" in tables:
        figures(cfg)
    if "7.6" in tables:
        table_7_6(cfg)
    if "7.3" in tables:
        table_7_3(cfg)
    if "7.4" in tables:
        table_7_4(cfg)
    if "7.5" in tables:
        table_7_5(cfg)
    if "supp" in tables:
        supplement(cfg)
    if "oracle" in tables:
        if REPLAY is not None and not any("'anneal'" in key for key in REPLAY):
            print("\nOracle - not in the --replay file (saved before the table existed)")
        else:
            oracle(cfg)
    if "bands" in tables:
        if REPLAY is not None and not any("'bstart'" in key for key in REPLAY):
            print("\nTurntable bands - not in the --replay file (saved before the table existed)")
        else:
            bands(cfg)
    if a.save:
        with open(a.save, "w") as fh:
            json.dump({repr(k): v for k, v in _CACHE.items()}, fh)
    print()
    print("total %.0f s wall (%d simulator runs, %.0f s in the simulator)" % (time.monotonic() - t0, RUNS, TOTAL_SIM_TIME))


if __name__ == "__main__":
    main()
