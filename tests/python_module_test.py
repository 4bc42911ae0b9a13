#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# The Python module end to end: partition() in both net forms, against a recount of km1 and cut
# in Python, with fixed (also zero-weight) vertices; render() against the PFM that pvr writes for
# the same scene; and every kind of bad argument raising ValueError.
#   python_module_test.py MODULE_DIR PVR_BINARY
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, sys.argv[1])
import numpy as np  # noqa: E402
import pvr  # noqa: E402

PVR = sys.argv[2]
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def raises_value_error(what, call, needle):
    try:
        call()
    except ValueError as e:
        check(needle in str(e), f"{what}: ValueError naming '{needle}' ({e})")
        return
    except Exception as e:  # noqa: BLE001
        check(False, f"{what}: expected ValueError, got {type(e).__name__}: {e}")
        return
    check(False, f"{what}: expected ValueError, nothing raised")


def km1_and_cut(nets, costs, parts):
    km1 = cut = 0
    for net, c in zip(nets, costs):
        lam = len({int(parts[v]) for v in net})
        km1 += c * (lam - 1)
        cut += c * (lam > 1)
    return km1, cut


# Two 6-cliques joined by one net: the only good bisection cuts that net.
clique_a, clique_b = range(0, 6), range(6, 12)
nets = [[u, v] for block in (clique_a, clique_b) for u in block for v in block if u < v] + [[5, 6]]
r = pvr.partition(12, nets, k=2, eps=0.0)
check(isinstance(r.parts, np.ndarray) and r.parts.dtype == np.int32 and r.parts.shape == (12,), "parts: int32 array of |V|")
check(r.km1 == 1 and r.cut == 1 and r.feasible, f"two cliques: km1 1, cut 1, feasible ({r})")
check(len(set(r.parts[:6])) == 1 and len(set(r.parts[6:])) == 1, "each clique in one part")

# A random hypergraph: figures recomputed here, CSR form gives the same partition, seed determinism.
rng = np.random.default_rng(7)
n, m = 400, 600
rand_nets = [sorted(set(rng.integers(0, n, size=int(rng.integers(2, 7))).tolist())) for _ in range(m)]
rand_nets = [net for net in rand_nets if len(net) > 1]
costs = rng.integers(1, 10, size=len(rand_nets)).tolist()
weights = rng.integers(0, 5, size=n).tolist()
r = pvr.partition(n, rand_nets, k=5, eps=0.05, vertex_weights=weights, net_costs=costs, seed=3)
check((r.km1, r.cut) == km1_and_cut(rand_nets, costs, r.parts), f"km1 and cut equal a recount ({r.km1}, {r.cut})")
bound = (1 + 0.05) * math.ceil(sum(weights) / 5)
part_weights = [sum(w for w, p in zip(weights, r.parts) if p == q) for q in range(5)]
check(r.feasible and max(part_weights) <= bound, f"balance within eps: {part_weights} <= {bound:.1f}")
offsets = np.cumsum([0] + [len(net) for net in rand_nets])
pins = np.concatenate([np.array(net) for net in rand_nets])
r_csr = pvr.partition(n, (offsets, pins), k=5, eps=0.05, vertex_weights=weights, net_costs=costs, seed=3)
check(np.array_equal(r.parts, r_csr.parts), "CSR nets give the same partition as the list")
r_threads = pvr.partition(n, rand_nets, k=5, eps=0.05, vertex_weights=weights, net_costs=costs, seed=3, threads=2)
check(np.array_equal(r.parts, r_threads.parts), "the same partition with two threads")
r_cut = pvr.partition(n, rand_nets, k=5, eps=0.05, net_costs=costs, objective="cut", preset="fast", mode="direct")
check(r_cut.feasible and (r_cut.km1, r_cut.cut) == km1_and_cut(rand_nets, costs, r_cut.parts), "objective cut, fast, direct")

# Fixed vertices, the last three weighing zero (processor vertices of the remap model).
fixed = [-1] * n
zero_weights = list(weights)
for p in range(3):
    fixed[n - 1 - p] = p
    zero_weights[n - 1 - p] = 0
r = pvr.partition(n, rand_nets, k=3, vertex_weights=zero_weights, fixed=fixed)
check(all(r.parts[n - 1 - p] == p for p in range(3)), "fixed vertices (zero weight) stay in their parts")

# Bad arguments.
raises_value_error("pin out of range", lambda: pvr.partition(3, [[0, 3]], k=2), "pin 1 of net 0")
raises_value_error("negative pin", lambda: pvr.partition(3, [[0, -1]], k=2), "pin 1 of net 0")
raises_value_error("empty net", lambda: pvr.partition(3, [[0, 1], []], k=2), "net 1 has no pins")
raises_value_error("k = 0", lambda: pvr.partition(3, [[0, 1]], k=0), "k = 0")
raises_value_error("negative eps", lambda: pvr.partition(3, [[0, 1]], k=2, eps=-1.0), "epsilon")
raises_value_error("negative weight", lambda: pvr.partition(3, [[0, 1]], k=2, vertex_weights=[1, -2, 1]), "vertex 1")
raises_value_error("weights of the wrong length", lambda: pvr.partition(3, [[0, 1]], k=2, vertex_weights=[1]), "vertex_weights")
raises_value_error("negative cost", lambda: pvr.partition(3, [[0, 1]], k=2, net_costs=[-1]), "net 0 costs")
raises_value_error("fixed part beyond k", lambda: pvr.partition(3, [[0, 1]], k=2, fixed=[0, 5, -1]), "fixed to part 5")
raises_value_error("fixed below -1", lambda: pvr.partition(3, [[0, 1]], k=2, fixed=[0, -2, -1]), "fixed[1]")
raises_value_error("nets not a list", lambda: pvr.partition(3, 5, k=2), "nets")
raises_value_error("a net of strings", lambda: pvr.partition(3, [["a", "b"]], k=2), "nets (a net)")
raises_value_error("CSR offsets too short", lambda: pvr.partition(3, (np.array([0, 1]), np.array([0, 1])), k=2), "CSR offsets")
raises_value_error("unknown preset", lambda: pvr.partition(3, [[0, 1]], k=2, preset="best"), "preset")
raises_value_error("unknown objective", lambda: pvr.partition(3, [[0, 1]], k=2, objective="soed"), "objective")
raises_value_error("unknown mode", lambda: pvr.partition(3, [[0, 1]], k=2, mode="kway"), "mode")
raises_value_error("negative vertex count", lambda: pvr.partition(-1, [], k=2), "num_vertices")

# render(): the embedded default scene equals pvr's PFM of the same view, bit for bit (the
# PFM is the premultiplied colour over black, bottom row first).
image = pvr.render(view=(30, 20), size=(96, 64))
check(image.shape == (64, 96, 4) and image.dtype == np.float32, "render: (height, width, 4) float32")
check(float(image[..., 3].max()) > 0.05, "render: something is drawn")
with tempfile.TemporaryDirectory() as tmp:
    pfm = os.path.join(tmp, "scene.pfm")
    subprocess.run([PVR, "--view", "30,20", "--size", "96x64", "--out", pfm], check=True, capture_output=True)
    with open(pfm, "rb") as f:
        data = f.read()
    header_end = 0
    for _ in range(3):
        header_end = data.index(b"\n", header_end) + 1
    pfm_rgb = np.frombuffer(data[header_end:], dtype="<f4").reshape(64, 96, 3)[::-1]
    check(np.array_equal(pfm_rgb, image[..., :3]), "render equals pvr's PFM bit for bit")
    cam_pfm = os.path.join(tmp, "camera.pfm")
    subprocess.run([PVR, "--camera", "0,0,8;0,0,0;0,1,0;30", "--size", "96x64", "--out", cam_pfm], check=True,
                   capture_output=True)
    with open(cam_pfm, "rb") as f:
        data = f.read()
    cam_rgb = np.frombuffer(data[header_end:], dtype="<f4").reshape(64, 96, 3)[::-1]
    cam_image = pvr.render(camera="0,0,8;0,0,0;0,1,0;30", size=(96, 64))
    check(np.array_equal(cam_rgb, cam_image[..., :3]), "render with ParaView's camera equals pvr --camera")
    # arrays=True: the figures of pvr's .vti, the same image.
    image2, figures = pvr.render(view=(30, 20), size=(96, 64), arrays=True)
    check(np.array_equal(image2, image), "render(arrays=True) gives the same image")
    hits, depth = figures["intersections"], figures["entry_depth"]
    check(hits.shape == (64, 96) and hits.dtype == np.uint32 and depth.shape == (64, 96), "arrays: (height, width) each")
    check(bool(np.all(np.isnan(depth) == (hits == 0))) and bool(np.all(depth[hits > 0] > 0)),
          "entry_depth is NaN exactly where no ray enters, positive elsewhere")
    check(bool(np.all(image[..., 3][hits == 0] == 0)), "no colour where no cell is crossed")
exact = pvr.render(size=(48, 32), integrator="exact", tf="Viridis (matplotlib)", range=(0.0, 1.0), threads=2)
check(exact.shape == (32, 48, 4), "render: exact integrator, a ParaView preset, an absolute range")

raises_value_error("missing mesh file", lambda: pvr.render("/nonexistent/mesh.vtu"), "/nonexistent/mesh.vtu")
raises_value_error("unknown integrator", lambda: pvr.render(integrator="simpson"), "simpson")
raises_value_error("unknown transfer function", lambda: pvr.render(tf="/nonexistent/tf.json"), "tf.json")
raises_value_error("zero size", lambda: pvr.render(size=(0, 10)), "size")
raises_value_error("empty range", lambda: pvr.render(range=(1.0, 1.0)), "range")
raises_value_error("camera inside the mesh", lambda: pvr.render(camera="0,0,0;0,0,-1;0,1,0"), "in front of the eye")
raises_value_error("malformed camera", lambda: pvr.render(camera="0,0,8"), "POSITION;FOCAL_POINT")
raises_value_error("q without a mesh", lambda: pvr.render(q="combq.bin"), "need a mesh path")

shared = os.environ.get("PVR_SHARED_DIR", "")
comb = os.path.join(shared, "datasets", "plot3d")
if os.path.exists(os.path.join(comb, "combxyz.bin")):
    img = pvr.render(os.path.join(comb, "combxyz.bin"), q=os.path.join(comb, "combq.bin"), size=(64, 64))
    check(float(img[..., 3].max()) > 0.01, "render: the Combustion chamber from its PLOT3D pair")
else:
    print(f"skip: the Combustion chamber is not at {comb} (../shared absent)")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
