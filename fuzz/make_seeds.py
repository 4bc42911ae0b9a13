#!/usr/bin/env python3
"""Writes the seed corpus of every harness into OUT/<harness>/: small valid files in each
encoding a reader knows (generated here, so binary layouts are covered without committing binary
files) and the hand-made inputs of tests/data.  Usage: make_seeds.py OUT"""
import base64
import lzma
import pathlib
import shutil
import struct
import sys
import zlib

root = pathlib.Path(__file__).resolve().parent.parent
out = pathlib.Path(sys.argv[1])

# Two tets sharing a face, a scalar per point.
POINTS = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]
TETS = [(0, 1, 2, 3), (1, 2, 3, 4)]
SCALAR = [0.0, 0.25, 0.5, 0.75, 1.0]


def put(harness, name, data):
    d = out / harness
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def legacy(binary, version):
    head = f"# vtk DataFile Version {version}\nseed\n{'BINARY' if binary else 'ASCII'}\nDATASET UNSTRUCTURED_GRID\n"
    body = bytearray(head.encode())
    flat = [c for p in POINTS for c in p]

    def block(fmt, values):
        if binary:
            return struct.pack(">" + fmt * len(values), *values) + b"\n"
        return (" ".join(str(v) for v in values) + "\n").encode()

    body += f"POINTS {len(POINTS)} float\n".encode() + block("f", flat)
    if version >= 5:
        offsets = [4 * i for i in range(len(TETS) + 1)]
        conn = [i for t in TETS for i in t]
        body += f"CELLS {len(offsets)} {len(conn)}\nOFFSETS vtktypeint64\n".encode() + block("q", offsets)
        body += b"CONNECTIVITY vtktypeint64\n" + block("q", conn)
    else:
        lst = [x for t in TETS for x in (4, *t)]
        body += f"CELLS {len(TETS)} {len(lst)}\n".encode() + block("i", lst)
    body += f"CELL_TYPES {len(TETS)}\n".encode() + block("i", [10] * len(TETS))
    body += f"POINT_DATA {len(POINTS)}\nSCALARS density float 1\nLOOKUP_TABLE default\n".encode() + block("f", SCALAR)
    body += b"VECTORS velocity double\n" + block("d", flat)
    body += f"CELL_DATA {len(TETS)}\nSCALARS id int 1\nLOOKUP_TABLE default\n".encode() + block("i", list(range(len(TETS))))
    return bytes(body)


# VTK's compressors by the name the file gives them: zlib streams, and LZMA as .xz with a CRC32
# check (vtkLZMADataCompressor). LZ4 has no module in Python's standard library; the unit tests
# write LZ4 files.
COMPRESSORS = {"zlib": ("vtkZLibDataCompressor", zlib.compress),
               "lzma": ("vtkLZMADataCompressor", lambda raw: lzma.compress(raw, format=lzma.FORMAT_XZ, check=lzma.CHECK_CRC32))}


def vtu(fmt, header="UInt32", order="LittleEndian", compress=None):
    e = "<" if order == "LittleEndian" else ">"
    hfmt = "I" if header == "UInt32" else "Q"
    arrays = [
        ("Points", "", "Float32", 3, struct.pack(e + "f" * 15, *[c for p in POINTS for c in p])),
        ("PointData", "density", "Float64", 1, struct.pack(e + "d" * 5, *SCALAR)),
        ("Cells", "connectivity", "Int64", 1, struct.pack(e + "q" * 8, *[i for t in TETS for i in t])),
        ("Cells", "offsets", "Int64", 1, struct.pack(e + "q" * 2, 4, 8)),
        ("Cells", "types", "UInt8", 1, bytes([10, 10])),
    ]

    def payload(raw):
        if not compress:
            return struct.pack(e + hfmt, len(raw)) + raw
        c = COMPRESSORS[compress][1](raw)
        return struct.pack(e + hfmt * 4, 1, len(raw), len(raw), len(c)) + c

    appended = b""
    xml = {"Points": "", "PointData": "", "Cells": ""}
    for place, name, typ, comps, raw in arrays:
        attrs = f'type="{typ}" Name="{name}" NumberOfComponents="{comps}"'
        if fmt == "ascii":
            count = len(raw) // {"Float32": 4, "Float64": 8, "Int64": 8, "UInt8": 1}[typ]
            unpack = {"Float32": "f", "Float64": "d", "Int64": "q", "UInt8": "B"}[typ]
            values = struct.unpack(e + unpack * count, raw)
            xml[place] += f'<DataArray {attrs} format="ascii">{" ".join(str(v) for v in values)}</DataArray>\n'
        elif fmt == "binary":
            xml[place] += f'<DataArray {attrs} format="binary">{base64.b64encode(payload(raw)).decode()}</DataArray>\n'
        else:
            xml[place] += f'<DataArray {attrs} format="appended" offset="{len(appended)}"/>\n'
            p = payload(raw)
            appended += base64.b64encode(p) if fmt == "appended-base64" else p
    comp = f' compressor="{COMPRESSORS[compress][0]}"' if compress else ""
    text = (f'<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="{order}" '
            f'header_type="{header}"{comp}>\n<UnstructuredGrid>\n'
            f'<Piece NumberOfPoints="{len(POINTS)}" NumberOfCells="{len(TETS)}">\n'
            f'<PointData Scalars="density">\n{xml["PointData"]}</PointData>\n<Points>\n{xml["Points"]}</Points>\n'
            f'<Cells>\n{xml["Cells"]}</Cells>\n</Piece>\n</UnstructuredGrid>\n').encode()
    if appended:
        enc = "base64" if fmt == "appended-base64" else "raw"
        text += f'<AppendedData encoding="{enc}">\n_'.encode() + appended + b"\n</AppendedData>\n"
    return text + b"</VTKFile>\n"


def plot3d(ni, nj, nk, big=True):
    e = ">" if big else "<"
    n = ni * nj * nk
    xyz = struct.pack(e + "3i", ni, nj, nk)
    for axis in range(3):
        for k in range(nk):
            for j in range(nj):
                for i in range(ni):
                    xyz += struct.pack(e + "f", float((i, j, k)[axis]))
    q = struct.pack(e + "3i", ni, nj, nk) + struct.pack(e + "4f", 0.5, 10.0, 0.0, 0.0)
    for v in range(5):
        q += struct.pack(e + f"{n}f", *[(1.0 + 0.1 * p if v == 0 else 0.2 * v) for p in range(n)])
    return xyz + b"PLOT3DQ!" + q


for binary in (False, True):
    for version in (3.0, 5.1):
        put("fuzz_vtk_legacy", f"two_tets_{'binary' if binary else 'ascii'}_v{version}.vtk", legacy(binary, version))
for fmt in ("ascii", "binary", "appended", "appended-base64"):
    for header in ("UInt32", "UInt64"):
        put("fuzz_vtu", f"two_tets_{fmt}_{header}.vtu", vtu(fmt, header))
        if fmt != "ascii":
            for name in COMPRESSORS:
                put("fuzz_vtu", f"two_tets_{fmt}_{header}_{name}.vtu", vtu(fmt, header, compress=name))
put("fuzz_vtu", "two_tets_appended_big_endian.vtu", vtu("appended", order="BigEndian"))
put("fuzz_plot3d", "grid_2x2x2_big.bin", plot3d(2, 2, 2))
put("fuzz_plot3d", "grid_3x2x2_little.bin", plot3d(3, 2, 2, big=False))
put("fuzz_hgr", "fmt11.hgr", "3 4 11\n2 1 2\n1 2 3 4\n5 1 4\n1\n2\n0\n10000\n")
put("fuzz_hgr", "fmt1.hgr", "% comment\n2 3 1\n7 1 2 3\n0 2 3\n")
put("fuzz_hgr", "fmt10.hgr", "2 3 10\n1 2\n2 3\n5\n0\n1\n")
put("fuzz_part_files", "fix.bin", bytes([4, 3]) + b"-1\n0\n2\n-1\n")
put("fuzz_part_files", "part.bin", bytes([3, 2]) + b"0\n1\n1\n")
put("fuzz_cli", "hgpart.bin", b"\0".join([b"-h", b"ibm01.hgr", b"-k", b"8", b"-e", b"0.03", b"--seed=3", b"-w", b"1", b"--json"]))
put("fuzz_cli", "pvr.bin", b"\0".join([b"--size", b"800x600", b"--write-partition-file=false", b"--", b"-k"]))
put("fuzz_transfer_function", "ramp.tf", "# t r g b sigma\n0 0 0 1 0\n0.5 0 1 0 0.1\n1 1 0 0 0.6\n")
# ParaView colour maps: the first byte picks JSON (even) or XML (odd).
put("fuzz_paraview_colormap", "cool.json", b"\0" + b'[{"Name": "c", "ColorSpace": "Diverging", "NanColor": [1, 1, 0], '
    b'"RGBPoints": [0, 0.23, 0.3, 0.75, 0.5, 0.86, 0.86, 0.86, 1, 0.7, 0.02, 0.15], '
    b'"Points": [0, 0, 0.5, 0, 0.6, 0.4, 0.3, 0.5, 1, 1, 0.5, 0]}]')
put("fuzz_paraview_colormap", "step.json", b"\0" + b'{"ColorSpace": "Step", "RGBPoints": [-1, 1, 0, 0, 0, 0, 1, 0, 2, 0, 0, 1]}')
put("fuzz_paraview_colormap", "lab.xml", b"\1" + b'<ColorMaps><ColorMap name="l" space="Lab">\n<Point x="0" o="0" r="0" g="0" b="0"/>\n'
    b'<Point x="1" o="1" r="1" g="1" b="1"/>\n</ColorMap></ColorMaps>')

# ParaView cameras: the first byte picks the --camera text (even) or a .pvcc file (odd).
put("fuzz_camera", "text.txt", b"\0" + b"0,0,8;0,0,0;0,1,0;30")
put("fuzz_camera", "text_no_angle.txt", b"\0" + b"1.5,-2,3e1;0,0,0;0,0,1")
put("fuzz_camera", "view.pvcc", b"\1" + b'<?xml version="1.0"?>\n<PVCameraConfiguration description="ParaView camera configuration" '
    b'version="1.0">\n<Proxy group="views" type="RenderView" id="1" servers="21">\n'
    b'<Property name="CameraPosition" id="1.CameraPosition" number_of_elements="3">\n'
    b'<Element index="0" value="0"/>\n<Element index="1" value="0"/>\n<Element index="2" value="8"/>\n</Property>\n'
    b'<Property name="CameraFocalPoint" id="1.CameraFocalPoint" number_of_elements="3">\n'
    b'<Element index="0" value="0"/>\n<Element index="1" value="0"/>\n<Element index="2" value="0"/>\n</Property>\n'
    b'<Property name="CameraViewUp" id="1.CameraViewUp" number_of_elements="3">\n'
    b'<Element index="0" value="0"/>\n<Element index="1" value="1"/>\n<Element index="2" value="0"/>\n</Property>\n'
    b'<Property name="CameraViewAngle" id="1.CameraViewAngle" number_of_elements="1">\n<Element index="0" value="30"/>\n'
    b'</Property>\n<Property name="CameraParallelScale" id="1.CameraParallelScale" number_of_elements="1">\n'
    b'<Element index="0" value="2.5"/>\n</Property>\n'
    b'<Property name="CameraParallelProjection" id="1.CameraParallelProjection" number_of_elements="1">\n'
    b'<Element index="0" value="1"/>\n</Property>\n</Proxy>\n</PVCameraConfiguration>\n')

# The viewer's messages (apps/viewer_state.h), as the page sends them.
put("fuzz_viewer_message", "drag.json", b'{"seq": 3, "view": [30.5, -12, 1.25], "preview": true}')
put("fuzz_viewer_message", "transfer.json",
    b'{"seq": 4, "colormap": "Jet", "opacity": [[0, 0], [0.4, 0.1], [1, 0.8]], "range": [0.2, 0.9]}')
put("fuzz_viewer_message", "reset.json", b'{"seq": 5, "range": null, "opacity": [], "colormap": "", "integrator": "adaptive:1e-3", "regions": true}')

data = root / "tests" / "data"
for f in sorted(data.glob("*.hgr")):
    shutil.copy(f, out / "fuzz_hgr" / f.name)
for f in sorted(list(data.glob("*.fix")) + list(data.glob("*.part"))):
    put("fuzz_part_files", f.name, bytes([8, 4]) + f.read_bytes())
for f in sorted((data / "mesh").glob("*")):
    shutil.copy(f, out / ("fuzz_vtu" if f.suffix == ".vtu" else "fuzz_vtk_legacy") / f.name)
for f in sorted((data / "tf").glob("*")):
    shutil.copy(f, out / "fuzz_transfer_function" / f.name)
for f in sorted((data / "regressions").glob("*")):
    if f.suffix in (".json", ".xml"):  # the colour map harness reads a format byte first
        put("fuzz_paraview_colormap", f.name, (b"\0" if f.suffix == ".json" else b"\1") + f.read_bytes())
        continue
    harness = {".vtk": "fuzz_vtk_legacy", ".vtu": "fuzz_vtu", ".hgr": "fuzz_hgr", ".txt": "fuzz_transfer_function"}[f.suffix]
    shutil.copy(f, out / harness / f.name)
