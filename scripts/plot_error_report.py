#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
"""The error-against-time chart of `pvr --error-report`, drawn with matplotlib (Debian's
python3-matplotlib) from the CSV it writes: the worst channel's RMSE against the frame time, on
log-log axes, a colour and marker per integrator, filled without early ray termination and hollow
with it; the adaptive rows (one per tolerance) joined into one curve. A setting whose error is 0
(the exact integrator can be) has no place on a log axis: it is listed under the chart instead of
being drawn on the axis.

    python3 scripts/plot_error_report.py error_report.csv [chart.png]   (default: the CSV's name with .png)
"""
import argparse
import csv
import os
import sys
import tempfile


def worst_rmse(row):
    return max(float(row[f"rmse_{c}"]) for c in "rgba")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv")
    p.add_argument("png", nargs="?")
    args = p.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_error_report: matplotlib is not installed (Debian: python3-matplotlib)", file=sys.stderr)
        return 77
    try:
        with open(args.csv, newline="") as f:
            rows = [r for r in csv.DictReader(f) if r["setting"] != "reference"]
        for r in rows:
            r["time"], r["error"], r["ert_value"] = float(r["time_s"]), worst_rmse(r), float(r["ert"])
    except (OSError, KeyError, ValueError) as e:
        print(f"plot_error_report: {args.csv}: not a CSV of pvr --error-report ({e})", file=sys.stderr)
        return 1
    if not rows:
        print(f"plot_error_report: {args.csv}: no settings", file=sys.stderr)
        return 1
    png = args.png or os.path.splitext(args.csv)[0] + ".png"

    fig, ax = plt.subplots(figsize=(7.5, 5.0), dpi=120)
    markers = "osD^vPX*"
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    kinds = []
    not_drawn = []
    for ert in sorted({r["ert_value"] for r in rows}, reverse=True):
        adaptive = [r for r in rows if r["integrator"].startswith("adaptive") and r["ert_value"] == ert]
        drawn = [r for r in adaptive if r["error"] > 0]
        if drawn:
            label = "adaptive (T = " + ", ".join(r["integrator"].split(":", 1)[-1] for r in drawn) + ")"
            label += "" if ert == 1 else f", ert {ert:g}"
            ax.plot([r["time"] for r in drawn], [r["error"] for r in drawn], "-", color="black", marker="x",
                    label=label, alpha=1.0 if ert == 1 else 0.5)
        not_drawn += [r for r in adaptive if r["error"] <= 0]
    for r in rows:
        if r["integrator"].startswith("adaptive"):
            continue
        kind = r["integrator"]
        if kind not in kinds:
            kinds.append(kind)
        i = kinds.index(kind)
        if r["error"] <= 0:
            not_drawn.append(r)
            continue
        filled = r["ert_value"] == 1
        ax.plot([r["time"]], [r["error"]], linestyle="none", marker=markers[i % len(markers)], markersize=8,
                color=colours[i % len(colours)], markerfacecolor=colours[i % len(colours)] if filled else "none",
                label=kind + ("" if filled else f", ert {r['ert_value']:g}"))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time per frame [s]")
    ax.set_ylabel("RMSE against the exact reference, worst channel")
    first = rows[0]
    ax.set_title(f"pvr --error-report, {first['width']}x{first['height']}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    if not_drawn:
        fig.text(0.01, 0.01, "error 0, not drawn: " + ", ".join(r["setting"] for r in not_drawn), fontsize=7)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    # Written beside the target and renamed, so that a reader never sees half a file.
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=os.path.dirname(os.path.abspath(png)))
    os.close(fd)
    try:
        fig.savefig(tmp)
        os.replace(tmp, png)
    except OSError as e:
        os.unlink(tmp)
        print(f"plot_error_report: {png}: cannot write ({e})", file=sys.stderr)
        return 1
    print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
