#!/usr/bin/env python3
"""Read time against input size for every text format, to show that no reader is worse than
linear: per format, inputs of N, 4N and 16N records are generated in a scratch folder and read by
the real tools (median of --repeats runs); the last column is t(16N) / (16 t(N)), about 1 for a
linear reader (a quadratic one gives about 16).

  python3 bench/reader_scaling.py [--build build] [--scratch /tmp/pvr_reader_scaling] [--base 20000]

Both tools report their read time (read_s of --json: for pvr the transfer function and the
mesh, with cell splitting and face adjacency; rendering excluded)."""
import argparse
import json
import pathlib
import statistics
import subprocess

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--build", default="build")
ap.add_argument("--scratch", default="/tmp/pvr_reader_scaling")
ap.add_argument("--base", type=int, default=20000, help="N, records of the smallest input")
ap.add_argument("--repeats", type=int, default=3)
args = ap.parse_args()
build = pathlib.Path(args.build)
scratch = pathlib.Path(args.scratch)
scratch.mkdir(parents=True, exist_ok=True)
pvr = str(build / "apps" / "pvr")
hgpart = str(build / "apps" / "hgpart")


def hgr(n, path):  # a path of 3-pin nets
    with open(path, "w") as f:
        f.write(f"{n} {n + 2}\n")
        for i in range(1, n + 1):
            f.write(f"{i} {i + 1} {i + 2}\n")


def tf(n, path):
    with open(path, "w") as f:
        for i in range(n):
            f.write(f"{i / (n - 1):.9f} 0.5 0.5 0.5 {0.1 + 0.01 * (i % 7)}\n")


def tet_strip(n):  # n tets sharing faces along a strip of points
    points = [(i % 2, (i // 2) % 2, i // 4 * 0.5 + 0.1 * (i % 3)) for i in range(n + 3)]
    return points, [(i, i + 1, i + 2, i + 3) for i in range(n)]


def vtk(n, path):
    points, tets = tet_strip(n)
    with open(path, "w") as f:
        f.write("# vtk DataFile Version 3.0\nscaling\nASCII\nDATASET UNSTRUCTURED_GRID\n")
        f.write(f"POINTS {len(points)} float\n" + "\n".join(f"{x} {y} {z}" for x, y, z in points) + "\n")
        f.write(f"CELLS {n} {5 * n}\n" + "\n".join(f"4 {a} {b} {c} {d}" for a, b, c, d in tets) + "\n")
        f.write(f"CELL_TYPES {n}\n" + "10\n" * n)
        f.write(f"POINT_DATA {len(points)}\nSCALARS s float 1\nLOOKUP_TABLE default\n" +
                "\n".join(str(i % 10 / 10) for i in range(len(points))) + "\n")


def vtu_tags(n, path):  # one tet, n cell arrays: as many XML elements as records
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n')
        f.write('<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">\n<CellData>\n')
        for i in range(n):
            f.write(f'<DataArray type="Float32" Name="c{i}" format="ascii">{i}</DataArray>\n')
        f.write('</CellData>\n<Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">'
                '0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n<Cells>\n'
                '<DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n'
                '<DataArray type="Int32" Name="offsets" format="ascii">4</DataArray>\n'
                '<DataArray type="UInt8" Name="types" format="ascii">10</DataArray>\n</Cells>\n'
                '</Piece></UnstructuredGrid>\n</VTKFile>\n')


def median(f):
    return statistics.median(f() for _ in range(args.repeats))




def pvr_read(*flags):
    out = subprocess.run([pvr, *flags, "--size", "8x8", "--out", str(scratch / "x.png"), "--json"], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.splitlines()[0])["read_s"]


formats = [
    ("hgr (nets)", ".hgr", hgr, lambda p: json.loads(subprocess.run(
        [hgpart, "-h", p, "-k", "2", "--preset-type", "fast", "--json"], check=True, capture_output=True,
        text=True).stdout)["read_s"]),
    ("transfer function (points)", ".tf", tf,
     lambda p: pvr_read("--tf", p)),
    ("legacy VTK ASCII (tets)", ".vtk", vtk,
     lambda p: pvr_read("--mesh", p)),
    ("VTU (XML elements)", ".vtu", vtu_tags,
     lambda p: pvr_read("--mesh", p)),
]
print(f"{'format':28} {'records':>9} {'MB':>7} {'read s':>8}   {'records':>9} {'MB':>7} {'read s':>8}   "
      f"{'records':>9} {'MB':>7} {'read s':>8}   t(16N)/16t(N)")
for name, ext, make, read in formats:
    cells = []
    times = []
    for factor in (1, 4, 16):
        n = args.base * factor
        path = scratch / f"input_{n}{ext}"
        make(n, path)
        t = median(lambda: read(str(path)))
        times.append(t)
        cells.append(f"{n:9d} {path.stat().st_size / 1e6:7.2f} {t:8.4f}")
    ratio = times[2] / (16 * times[0]) if times[0] > 0 else float("nan")
    print(f"{name:28} " + "   ".join(cells) + f"   {ratio:.2f}")
