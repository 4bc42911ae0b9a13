#!/usr/bin/env python3
"""Adaptive integration against midpoint and exact: per data set and view, the measured RMSE and
maximum error against the exact reference (RGB of the PFM images), the bound pvr reports, the
shares of segments per rule, and the frame time (median of --runs renders, one thread, the
settings interleaved so that they see the same machine load), with each time's ratio to midpoint's.

  python3 bench/adaptive_bench.py [--build build] [--size 800x800] [--runs 3] [--tolerances 1e-3,1e-4,1e-5,1e-6]

Targets (the adaptive-integration issue): RMSE <= T and max <= 10 T for T = 1e-3, 1e-4, 1e-5;
at T = 1e-4 no more than 1.1 x midpoint's time, at T = 1e-6 no more than exact's."""
import argparse
import json
import pathlib
import statistics
import struct
import subprocess
import tempfile

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--build", default="build")
ap.add_argument("--shared", default="../shared")
ap.add_argument("--size", default="800x800")
ap.add_argument("--runs", type=int, default=3)
ap.add_argument("--tolerances", default="1e-3,1e-4,1e-5,1e-6")
ap.add_argument("--views", default="0,0;30,20;90,45")
args = ap.parse_args()
pvr = str(pathlib.Path(args.build) / "apps" / "pvr")
data = pathlib.Path(args.shared) / "datasets" / "plot3d"
sets = {"Combustion chamber": ["--mesh", str(data / "combxyz.bin"), "--q", str(data / "combq.bin")],
        "Blunt Fin": ["--mesh", str(data / "bluntfinxyz.bin"), "--q", str(data / "bluntfinq.bin")]}
tolerances = [float(t) for t in args.tolerances.split(",")]
scratch = pathlib.Path(tempfile.mkdtemp(prefix="pvr_adaptive_"))


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        f.readline()
        return struct.unpack(f"<{3 * w * h}f", f.read(12 * w * h))


def run(mesh, view, integrator, out):
    cmd = [pvr, *mesh, "--size", args.size, "--view", view, "--integrator", integrator, "--threads", "1", "--json",
           "--out", str(out)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()[0])


settings = ["midpoint", "exact"] + [f"adaptive:{t:g}" for t in tolerances]
print(f"{'data set':20} {'view':6} {'setting':15} {'time s':>7} {'x mid':>6} {'rmse':>9} {'max':>9} {'bound':>9}"
      f" {'corr %':>6} {'exact %':>7}  target")
for name, mesh in sets.items():
    for view in args.views.split(";"):
        ref_path = scratch / "ref.pfm"
        run(mesh, view, "exact-reference", ref_path)
        ref = read_pfm(ref_path)
        times = {s: [] for s in settings}
        last = {}
        for _ in range(args.runs):
            for s in settings:
                out = scratch / f"{s.replace(':', '_')}.pfm"
                d = run(mesh, view, s, out)
                times[s].append(d["walk_s"] + d["setup_s"])
                last[s] = (d, out)
        mid = statistics.median(times["midpoint"])
        ext = statistics.median(times["exact"])
        for s in settings:
            d, out = last[s]
            img = read_pfm(out)
            diffs = [abs(a - b) for a, b in zip(img, ref)]
            rmse = (sum(x * x for x in diffs) / len(diffs)) ** 0.5
            worst = max(diffs)
            t = statistics.median(times[s])
            target = ""
            if s.startswith("adaptive:"):
                tol = float(s.split(":")[1])
                ok = rmse <= tol and worst <= 10 * tol
                target = "error " + ("met" if ok else "NOT MET")
                if abs(tol - 1e-4) < 1e-12:
                    target += ", time " + ("met" if t <= 1.1 * mid else "NOT MET") + " (<= 1.1 x midpoint)"
                if abs(tol - 1e-6) < 1e-15:
                    target += ", time " + ("met" if t <= ext else "NOT MET") + " (<= exact)"
            print(f"{name:20} {view:6} {s:15} {t:7.3f} {t / mid:6.2f} {rmse:9.2e} {worst:9.2e} "
                  f"{d.get('error_bound_max', float('nan')):9.2e} {100 * d.get('corrected_share', 0):6.1f} "
                  f"{100 * d.get('exact_share', 0):7.1f}  {target}", flush=True)
