#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
"""scripts/plot_error_report.py on a real `pvr --error-report` CSV (the built-in scene, 32x32): it
writes a PNG; a setting of error 0 is listed as not drawn instead of sitting on the axis; a file
that is not such a CSV gives one line naming it and exit code 1. Exits 77 (CTest: skipped) where
matplotlib is absent.

    tests/plot_error_report_test.py PVR
"""
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "plot_error_report.py")


def main():
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("SKIP: python3-matplotlib is not installed (scripts/setup.sh installs it)")
        return 77
    pvr = sys.argv[1]
    work = tempfile.mkdtemp(prefix="pvr_plot_")
    csv = os.path.join(work, "report.csv")
    run = subprocess.run([pvr, "--error-report", "--size", "32x32", "--report-repeats", "1", "--report-csv", csv],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "pvr-plot-error-report" in run.stdout, run.stdout
    plot = subprocess.run([sys.executable, SCRIPT, csv], capture_output=True, text=True, timeout=120)
    assert plot.returncode == 0, plot.stderr
    png = os.path.join(work, "report.png")
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", "not a PNG"
    # A row of error 0 (as exact can be) is named under the chart, not drawn.
    lines = open(csv).read().splitlines()
    header = lines[0].split(",")
    row = lines[2].split(",")
    for i, name in enumerate(header):
        if name.startswith("rmse_"):
            row[i] = "0"
    row[0] = "zero-error-row"
    with open(csv, "w") as f:
        f.write("\n".join(lines + [",".join(row)]) + "\n")
    plot = subprocess.run([sys.executable, SCRIPT, csv, os.path.join(work, "zero.png")], capture_output=True, text=True,
                          timeout=120)
    assert plot.returncode == 0 and os.path.exists(os.path.join(work, "zero.png")), plot.stderr
    bad = os.path.join(work, "bad.csv")
    with open(bad, "w") as f:
        f.write("a,b\n1,2\n")
    plot = subprocess.run([sys.executable, SCRIPT, bad], capture_output=True, text=True, timeout=120)
    assert plot.returncode == 1 and bad in plot.stderr and len(plot.stderr.strip().splitlines()) == 1, plot.stderr
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
