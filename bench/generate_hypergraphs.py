#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# Writes the generated instances of the hypergraph suite (issue 20) as hMETIS .hgr files into a
# scratch folder (default /tmp/hgp_instances; never committed), one or more per class the shared
# instances do not cover, and prints what it wrote. Standard library only; the same seed and
# scale give the same files (on the same Python: random.Random is stable across runs).
#
#   sparse matrices   mesh_nodenode: the node-node matrix of the tetrahedral mesh
#                     datasets/unstructured/lbracket_holes_tet.vtk (a row per node, a nonzero per
#                     pair of nodes sharing a tet); symmetric, so its row-net and column-net
#                     hypergraphs are the same file. dense_rows_rownet / _colnet: that pattern made
#                     unsymmetric (each off-diagonal entry kept with probability 0.6, apart from its
#                     mirror) plus a few dense rows of 10^4 nonzeros, in both models (row-net: a net
#                     per row over column vertices; column-net: a net per column over row vertices).
#   SAT formulas      sat_primal (vertex = variable, net = clause), sat_dual (vertex = clause, net =
#                     variable), sat_literal (vertex = literal, net = clause) of one CNF from the
#                     community attachment model (Giraldez-Cru and Levy): most clauses draw their
#                     variables from one of c communities, with a Zipf popularity inside each, so a
#                     few variables have degrees in the thousands, as in industrial formulas.
#   weighted          weighted_geometric: local nets over a jittered 2-D grid, vertex weights
#                     log-uniform in 1..10^4, net costs uniform in 1..100 (fmt 11).
#   giant nets        netlist_giant_nets: small local nets (Rent-like sizes) over a 2-D placement
#                     plus clock/reset-like nets of 10^4..10^5 pins, like the Titan23 netlists.
#   remap             remap_*: the one-phase hypergraph hp1 partitions in `pvr --simulate K`, frame
#                     0, dumped by `pvr --dump-hypergraph` (with the .fix file of the K processor
#                     vertices) for K = 24 and 256 on the Combustion chamber and Blunt Fin grids.
#   big               stencil7_big: the row-net hypergraph of a 3-D 7-point stencil on 100^3 nodes
#                     (10^6 vertices, 6.9 * 10^6 pins).
#
# Beside the files it writes instances.tsv (name, file, class, counts, fix file and its K), which
# bench/hypergraph_suite.py reads. An instance whose file exists from a run of this same script
# with the same seed and scale is kept, not written again (--force rewrites; the remap dumps depend
# on the pvr build too).
#
#   bench/generate_hypergraphs.py                      # everything into /tmp/hgp_instances
#   bench/generate_hypergraphs.py --tiny --out DIR     # scale 0.01, for the ctest
#   bench/generate_hypergraphs.py --only sat_primal,remap_comb_k24
import argparse
import bisect
import hashlib
import itertools
import math
import os
import random
import struct
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MANIFEST = "instances.tsv"
MANIFEST_FIELDS = ["name", "file", "class", "vertices", "nets", "pins", "max_net", "max_degree", "fix", "fix_k",
                   "seed", "scale", "generator"]


# ---------------------------------------------------------------------------------------------
# Writing .hgr files
# ---------------------------------------------------------------------------------------------

def write_hgr(path, num_vertices, nets, num_nets, vertex_weights=None, net_costs=None):
    """Writes nets (an iterable of 0-based pin lists, num_nets of them, none empty) as hMETIS.

    fmt 0, 1, 10 or 11 after which weights are given. Goes through a temporary file and a rename,
    so a reader never sees half a file. Returns {vertices, nets, pins, max_net, max_degree}.
    """
    fmt = (10 if vertex_weights is not None else 0) + (1 if net_costs is not None else 0)
    degree = [0] * num_vertices
    pins = max_net = written = 0
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp_", suffix=".hgr")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(f"{num_nets} {num_vertices}" + (f" {fmt}" if fmt else "") + "\n")
            lines = []
            for n, net in enumerate(nets):
                if not net:
                    raise ValueError(f"{path}: net {n + 1} is empty")
                for v in net:
                    degree[v] += 1
                pins += len(net)
                max_net = max(max_net, len(net))
                text = " ".join(str(v + 1) for v in net)
                lines.append(f"{net_costs[n]} {text}" if net_costs is not None else text)
                written += 1
                if len(lines) >= 65536:
                    f.write("\n".join(lines) + "\n")
                    lines = []
            if lines:
                f.write("\n".join(lines) + "\n")
            if written != num_nets:
                raise ValueError(f"{path}: {written} nets written, header says {num_nets}")
            if vertex_weights is not None:
                f.write("\n".join(str(w) for w in vertex_weights) + "\n")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return {"vertices": num_vertices, "nets": num_nets, "pins": pins, "max_net": max_net,
            "max_degree": max(degree) if degree else 0}


def hgr_stats(path):
    """The counts write_hgr returns, read back from a file (for the files pvr writes)."""
    with open(path) as f:
        header = f.readline().split()
        num_nets, num_vertices = int(header[0]), int(header[1])
        fmt = int(header[2]) if len(header) > 2 else 0
        degree = [0] * num_vertices
        pins = max_net = 0
        for _ in range(num_nets):
            tokens = f.readline().split()[1 if fmt % 10 == 1 else 0:]
            pins += len(tokens)
            max_net = max(max_net, len(tokens))
            for t in tokens:
                degree[int(t) - 1] += 1
    return {"vertices": num_vertices, "nets": num_nets, "pins": pins, "max_net": max_net,
            "max_degree": max(degree) if degree else 0}


def transpose(nets, num_vertices):
    """The nets of the dual hypergraph: one per vertex, over the nets that hold it."""
    dual = [[] for _ in range(num_vertices)]
    for n, net in enumerate(nets):
        for v in net:
            dual[v].append(n)
    return dual


# ---------------------------------------------------------------------------------------------
# Sparse matrices from a tetrahedral mesh
# ---------------------------------------------------------------------------------------------

def read_vtk_tets(path):
    """(number of nodes, tets as 4-tuples) of a binary legacy VTK file with classic CELLS of tets."""
    with open(path, "rb") as f:
        data = f.read()
    at = data.find(b"\nPOINTS ")
    if at < 0:
        raise ValueError(f"{path}: no POINTS section")
    end = data.index(b"\n", at + 1)
    _, count, kind = data[at + 1:end].split()
    num_points = int(count)
    size = {b"float": 4, b"double": 8}[kind]
    at = data.find(b"CELLS ", end + 1 + 3 * size * num_points)
    end = data.index(b"\n", at)
    num_cells, num_ints = (int(x) for x in data[at:end].split()[1:])
    ints = struct.unpack_from(f">{num_ints}i", data, end + 1)
    if num_ints != 5 * num_cells or any(ints[i] != 4 for i in range(0, num_ints, 5)):
        raise ValueError(f"{path}: expected tetrahedra only (4 ids per cell)")
    tets = [ints[i + 1:i + 5] for i in range(0, num_ints, 5)]
    return num_points, tets


def mesh_pattern(path, scale):
    """Rows of the node-node matrix (sorted column lists, diagonal included) of the mesh in `path`.

    With scale < 1 only the first scale * cells tets are kept (for --tiny), nodes renumbered.
    """
    num_nodes, tets = read_vtk_tets(path)
    if scale < 1.0:
        tets = tets[:max(1, int(len(tets) * scale))]
        ids = {}
        tets = [tuple(ids.setdefault(v, len(ids)) for v in t) for t in tets]
        num_nodes = len(ids)
    rows = [{i} for i in range(num_nodes)]
    for t in tets:
        for a in t:
            rows[a].update(t)
    return [sorted(r) for r in rows]


def dense_row_matrix(pattern, rng, scale):
    """The mesh pattern made unsymmetric, plus a few dense rows: the rows as column lists."""
    n = len(pattern)
    rows = [[j for j in r if j == i or rng.random() < 0.6] for i, r in enumerate(pattern)]
    dense_nnz = min(n, max(2, round(10_000 * scale)))
    for i in rng.sample(range(n), min(n, 6)):
        rows[i] = sorted(set(rows[i]) | set(rng.sample(range(n), dense_nnz)))
    return rows


# ---------------------------------------------------------------------------------------------
# SAT: community attachment with Zipf popularity
# ---------------------------------------------------------------------------------------------

def community_cnf(rng, num_vars, num_clauses, communities, modularity=0.8, zipf=0.75):
    """Clauses as lists of non-zero ints (DIMACS literals) over variables 1..num_vars.

    A clause is local with probability P = modularity + 1/c (all its variables from one community),
    otherwise its variables come from distinct communities. Inside a community a variable is drawn
    with probability proportional to rank^-zipf, ranks a random permutation of 1..n.
    """
    ranks = list(range(1, num_vars + 1))
    rng.shuffle(ranks)
    members = [[] for _ in range(communities)]
    for v in range(num_vars):
        members[v % communities].append(v)
    cumulative = []
    for group in members:
        cumulative.append(list(itertools.accumulate(ranks[v] ** -zipf for v in group)))
    local = modularity + 1.0 / communities

    def draw(c):
        weights = cumulative[c]
        return members[c][bisect.bisect_right(weights, rng.random() * weights[-1])]

    lengths = [2] * 30 + [3] * 45 + [4] * 12 + [5] * 5 + [6, 7, 8, 9, 10, 12, 14, 16]
    clauses = []
    while len(clauses) < num_clauses:
        length = rng.choice(lengths)
        if rng.random() < local:
            c = rng.randrange(communities)
            length = min(length, len(members[c]))
            chosen = set()
            while len(chosen) < length:
                chosen.add(draw(c))
        else:
            chosen = {draw(c) for c in rng.sample(range(communities), min(length, communities))}
        if len(chosen) < 2:
            continue
        clauses.append([(v + 1) * (1 if rng.random() < 0.5 else -1) for v in sorted(chosen)])
    return clauses


# ---------------------------------------------------------------------------------------------
# Geometric netlists: local nets on a 2-D placement
# ---------------------------------------------------------------------------------------------

def local_net(rng, side, size):
    """`size` distinct vertices of a side x side grid near a random centre (window grows with size)."""
    cx, cy = rng.randrange(side), rng.randrange(side)
    radius = max(1, math.ceil(math.sqrt(size)))
    pins = {cy * side + cx}
    while len(pins) < size:
        x = rng.randint(max(0, cx - radius), min(side - 1, cx + radius))
        y = rng.randint(max(0, cy - radius), min(side - 1, cy + radius))
        pins.add(y * side + x)
        if len(pins) < size and rng.random() < 0.02:
            radius += 1  # a crowded window (cut by the border) widens
    return sorted(pins)


def rent_size(rng):
    """Net sizes of a netlist: many 2- and 3-pin nets, a heavy tail up to 60 pins."""
    r = rng.random()
    if r < 0.5:
        return 2
    if r < 0.7:
        return 3
    return min(60, 3 + int(rng.paretovariate(1.4)))


def geometric_nets(rng, side, num_nets, far_fraction=0.05):
    n = side * side
    nets = []
    for _ in range(num_nets):
        size = rent_size(rng)
        if rng.random() < far_fraction:
            nets.append(sorted(rng.sample(range(n), size)))
        else:
            nets.append(local_net(rng, side, size))
    return nets


# ---------------------------------------------------------------------------------------------
# The big instance: a 3-D 7-point stencil, row-net model
# ---------------------------------------------------------------------------------------------

def stencil_rows(nx, ny, nz):
    for z in range(nz):
        for y in range(ny):
            for x in range(nx):
                i = x + nx * (y + ny * z)
                row = [i]
                if x > 0: row.append(i - 1)
                if x + 1 < nx: row.append(i + 1)
                if y > 0: row.append(i - nx)
                if y + 1 < ny: row.append(i + nx)
                if z > 0: row.append(i - nx * ny)
                if z + 1 < nz: row.append(i + nx * ny)
                yield sorted(row)


# ---------------------------------------------------------------------------------------------
# The instances
# ---------------------------------------------------------------------------------------------

class Generator:
    def __init__(self, args):
        self.args = args
        self.scale = args.scale
        self.out = args.out
        self._cache = {}

    def rng(self, name):
        # One stream per instance, so that --only gives the same file as a full run.
        return random.Random(f"{self.args.seed}:{name}")

    def scaled(self, value, minimum=2):
        return max(minimum, round(value * self.scale))

    def path(self, name):
        return os.path.join(self.out, name + ".hgr")

    # -- sparse matrices --
    def pattern(self):
        if "pattern" not in self._cache:
            mesh = os.path.join(self.args.shared, "datasets", "unstructured", "lbracket_holes_tet.vtk")
            if not os.path.exists(mesh):
                raise Skip(f"{mesh} not found")
            self._cache["pattern"] = mesh_pattern(mesh, self.scale)
        return self._cache["pattern"]

    def dense_rows(self):
        if "dense" not in self._cache:
            self._cache["dense"] = dense_row_matrix(self.pattern(), self.rng("dense_rows"), self.scale)
        return self._cache["dense"]

    def mesh_nodenode(self, name):
        rows = self.pattern()
        return write_hgr(self.path(name), len(rows), rows, len(rows))

    def dense_rows_rownet(self, name):
        rows = self.dense_rows()
        return write_hgr(self.path(name), len(rows), rows, len(rows))

    def dense_rows_colnet(self, name):
        rows = self.dense_rows()
        columns = transpose(rows, len(rows))
        return write_hgr(self.path(name), len(rows), columns, len(columns))

    # -- SAT --
    def cnf(self):
        if "cnf" not in self._cache:
            num_vars = self.scaled(20_000, 40)
            self._cache["cnf"] = (num_vars, community_cnf(self.rng("cnf"), num_vars, self.scaled(80_000, 100),
                                                          max(2, round(40 * math.sqrt(self.scale)))))
        return self._cache["cnf"]

    def sat_primal(self, name):
        num_vars, clauses = self.cnf()
        nets = [[abs(l) - 1 for l in c] for c in clauses]
        return write_hgr(self.path(name), num_vars, nets, len(nets))

    def sat_dual(self, name):
        num_vars, clauses = self.cnf()
        nets = [vs for vs in transpose([[abs(l) - 1 for l in c] for c in clauses], num_vars) if len(vs) >= 2]
        return write_hgr(self.path(name), len(clauses), nets, len(nets))

    def sat_literal(self, name):
        num_vars, clauses = self.cnf()
        # Literal x is vertex 2(x-1), its negation 2(x-1)+1.
        nets = [sorted(2 * (abs(l) - 1) + (l < 0) for l in c) for c in clauses]
        return write_hgr(self.path(name), 2 * num_vars, nets, len(nets))

    # -- weighted and giant nets --
    def weighted_geometric(self, name):
        rng = self.rng(name)
        side = self.scaled(224, 8)
        nets = geometric_nets(rng, side, self.scaled(60_000, 50))
        weights = [min(10_000, max(1, round(10 ** (4 * rng.random())))) for _ in range(side * side)]
        costs = [rng.randint(1, 100) for _ in nets]
        return write_hgr(self.path(name), side * side, nets, len(nets), weights, costs)

    def netlist_giant_nets(self, name):
        rng = self.rng(name)
        side = self.scaled(317, 10)
        n = side * side
        nets = geometric_nets(rng, side, self.scaled(120_000, 80))
        for size in (10_000, 20_000, 50_000, 100_000):
            nets.append(sorted(rng.sample(range(n), min(n, self.scaled(size)))))
        rng.shuffle(nets)
        return write_hgr(self.path(name), n, nets, len(nets))

    # -- remap (pvr) --
    def remap(self, name, grid, k, cells=None):
        pvr = self.args.pvr
        if not os.access(pvr, os.X_OK):
            raise Skip(f"{pvr} not built")
        prefix = os.path.join(self.args.shared, "datasets", "plot3d", grid)
        if not os.path.exists(prefix + "xyz.bin"):
            raise Skip(f"{prefix}xyz.bin not found")
        tiny = self.scale < 0.1
        if tiny:
            k = 4 if k <= 24 else 8
        cmd = [pvr, "--mesh", prefix + "xyz.bin", "--q", prefix + "q.bin", "--simulate", str(k),
               "--frames", "1", "--model", "hp1", "--no-true-load", "--dump-hypergraph", self.path(name)]
        if tiny:
            cmd += ["--size", "120x120"]
        elif cells:
            cmd += ["--cells", str(cells)]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}: {proc.stderr.strip()}")
        stats = hgr_stats(self.path(name))
        stats["fix"] = name + ".fix"
        stats["fix_k"] = k
        return stats

    # -- big --
    def stencil7_big(self, name):
        side = max(4, round(100 * self.scale ** (1 / 3)))
        n = side ** 3
        return write_hgr(self.path(name), n, stencil_rows(side, side, side), n)


class Skip(Exception):
    pass


# name, class, how to make it
INSTANCES = [
    ("mesh_nodenode", "sparse matrix (mesh node-node, symmetric: row-net = column-net)", Generator.mesh_nodenode),
    ("dense_rows_rownet", "sparse matrix with dense rows, row-net", Generator.dense_rows_rownet),
    ("dense_rows_colnet", "sparse matrix with dense rows, column-net", Generator.dense_rows_colnet),
    ("sat_primal", "SAT primal (vertex = variable)", Generator.sat_primal),
    ("sat_dual", "SAT dual (vertex = clause)", Generator.sat_dual),
    ("sat_literal", "SAT literal (vertex = literal)", Generator.sat_literal),
    ("weighted_geometric", "weighted (vertices 1..1e4, nets 1..100)", Generator.weighted_geometric),
    ("netlist_giant_nets", "netlist with nets of 1e4..1e5 pins", Generator.netlist_giant_nets),
    ("remap_comb_k24", "remap hypergraph (pvr --simulate 24, Combustion)",
     lambda g, name: g.remap(name, "comb", 24)),
    ("remap_comb_k256", "remap hypergraph (pvr --simulate 256, Combustion)",
     lambda g, name: g.remap(name, "comb", 256)),
    ("remap_bluntfin_k24", "remap hypergraph (pvr --simulate 24, Blunt Fin)",
     lambda g, name: g.remap(name, "bluntfin", 24)),
    ("remap_bluntfin_k256_fine", "remap hypergraph (pvr --simulate 256 --cells 20000, Blunt Fin)",
     lambda g, name: g.remap(name, "bluntfin", 256, cells=20_000)),
    ("stencil7_big", "big: 3-D 7-point stencil, row-net", Generator.stencil7_big),
]


def generator_version():
    """A digest of this script: files written by another version of it are written again."""
    with open(os.path.abspath(__file__), "rb") as f:
        return hashlib.sha1(f.read()).hexdigest()[:12]


def read_manifest(directory):
    path = os.path.join(directory, MANIFEST)
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        lines = f.read().splitlines()
    if not lines or lines[0].split("\t") != MANIFEST_FIELDS:
        return {}
    return {row["name"]: row for row in (dict(zip(MANIFEST_FIELDS, line.split("\t"))) for line in lines[1:])}


def write_manifest(directory, rows):
    path = os.path.join(directory, MANIFEST)
    with open(path + ".tmp", "w") as f:
        f.write("\t".join(MANIFEST_FIELDS) + "\n")
        for row in rows.values():
            f.write("\t".join(str(row.get(k, "")) for k in MANIFEST_FIELDS) + "\n")
    os.replace(path + ".tmp", path)


def print_table(rows):
    head = ["instance", "|V|", "|E|", "pins", "max net", "max deg", "class"]
    table = [[r["name"], f"{int(r['vertices']):,}", f"{int(r['nets']):,}", f"{int(r['pins']):,}",
              f"{int(r['max_net']):,}", f"{int(r['max_degree']):,}", r["class"] + (f"; {r['fix']} (K = {r['fix_k']})"
                                                                               if r.get("fix") else "")]
             for r in rows]
    widths = [max(len(x[i]) for x in table + [head]) for i in range(len(head))]
    for line in [head] + table:
        print("  ".join(c if i == 6 else c.ljust(w) if i == 0 else c.rjust(w)
                        for i, (c, w) in enumerate(zip(line, widths))))


def parse_args():
    p = argparse.ArgumentParser(description="Generate the hypergraph suite's instances (hMETIS .hgr).")
    p.add_argument("--out", default="/tmp/hgp_instances", help="scratch folder (default: %(default)s)")
    p.add_argument("--seed", type=int, default=1, help="default: %(default)s")
    p.add_argument("--scale", type=float, default=1.0, help="size factor of the generated classes (default: 1)")
    p.add_argument("--tiny", action="store_true", help="--scale 0.01, remap at K = 4 on a small image: for tests")
    p.add_argument("--only", help="comma-separated instance names (default: all)")
    p.add_argument("--force", action="store_true", help="rewrite instances that are up to date")
    p.add_argument("--shared", default=os.path.normpath(os.path.join(REPO, "..", "shared")),
                   help="shared data holding datasets/ (default: %(default)s)")
    p.add_argument("--pvr", default=os.path.join(REPO, "build", "apps", "pvr"), help="default: %(default)s")
    args = p.parse_args()
    if args.tiny:
        args.scale = 0.01
    if not 0.0 < args.scale <= 1.0:
        p.error("--scale must be in (0, 1]")
    return args


def main():
    args = parse_args()
    names = [name for name, _, _ in INSTANCES]
    wanted = names if not args.only else [x.strip() for x in args.only.split(",") if x.strip()]
    unknown = [x for x in wanted if x not in names]
    if unknown:
        print(f"generate_hypergraphs: unknown instance(s) {', '.join(unknown)}; known: {', '.join(names)}",
              file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    manifest = read_manifest(args.out)
    generator = Generator(args)
    version = generator_version()
    written = []
    for name, klass, make in INSTANCES:
        if name not in wanted:
            continue
        old = manifest.get(name)
        if (not args.force and old and old["seed"] == str(args.seed) and float(old["scale"]) == args.scale
                and old["generator"] == version and os.path.exists(os.path.join(args.out, old["file"]))):
            written.append(old)
            continue
        start = time.monotonic()
        try:
            stats = make(generator, name)
        except Skip as e:
            print(f"generate_hypergraphs: skipped {name}: {e}", file=sys.stderr)
            manifest.pop(name, None)
            continue
        row = {"name": name, "file": name + ".hgr", "class": klass, "fix": "", "fix_k": "",
               "seed": args.seed, "scale": args.scale, "generator": version, **stats}
        manifest[name] = row
        write_manifest(args.out, manifest)
        written.append(row)
        print(f"generate_hypergraphs: wrote {name} in {time.monotonic() - start:.1f} s", file=sys.stderr)
    print(f"instances in {args.out} (seed {args.seed}, scale {args.scale:g}):")
    print_table(written)
    return 0


if __name__ == "__main__":
    sys.exit(main())
