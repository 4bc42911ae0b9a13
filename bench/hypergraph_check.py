#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# The one checker of bench/hypergraph_suite.py: km1, cut, imbalance and feasibility of a partition
# file recomputed from the .hgr file, the same way for every tool (hgpart, Zoltan PHG), so that no
# tool's own report is trusted. Standard library only; pins are kept in arrays so that the
# 10^6-vertex instance fits in a few hundred MB.
#
#   km1  = sum over nets e of c(e) * (lambda(e) - 1),  lambda(e) = parts that e has pins in
#   cut  = sum over nets e with lambda(e) > 1 of c(e)
#   imbalance = max part weight / ceil(W / k) - 1
#   feasible  = max part weight <= (1 + eps) * ceil(W / k)   (hgpart's rule, metrics.cpp)
#
#   bench/hypergraph_check.py FILE.hgr FILE.part -k K [-e EPS] [-f FILE.fix]   # prints one JSON line
import argparse
import json
import math
import sys
from array import array


class CheckError(Exception):
    pass


class Hgr:
    """An hMETIS hypergraph: pins of net e are pins[offsets[e]:offsets[e + 1]], 1-based."""

    def __init__(self, path):
        self.path = path
        with open(path) as f:
            lines = (line for line in f if not line.startswith("%"))
            header = next(lines, "").split()
            if len(header) not in (2, 3):
                raise CheckError(f"{path}: bad header {' '.join(header)!r}")
            self.num_nets, self.num_vertices = int(header[0]), int(header[1])
            fmt = int(header[2]) if len(header) == 3 else 0
            if fmt not in (0, 1, 10, 11):
                raise CheckError(f"{path}: fmt {fmt} is not 0, 1, 10 or 11")
            self.offsets = array("q", [0])
            self.pins = array("i")
            self.costs = array("q") if fmt % 10 == 1 else None
            for e in range(self.num_nets):
                tokens = next(lines, None)
                if tokens is None:
                    raise CheckError(f"{path}: {e} nets, header says {self.num_nets}")
                values = [int(t) for t in tokens.split()]
                if self.costs is not None:
                    self.costs.append(values[0])
                    values = values[1:]
                self.pins.extend(values)
                self.offsets.append(len(self.pins))
            self.weights = None
            if fmt >= 10:
                self.weights = array("q", (int(next(lines)) for _ in range(self.num_vertices)))
        if self.pins and (min(self.pins) < 1 or max(self.pins) > self.num_vertices):
            raise CheckError(f"{path}: a pin outside 1..{self.num_vertices}")

    def total_weight(self):
        return sum(self.weights) if self.weights is not None else self.num_vertices


def read_parts(path, num_vertices, k):
    """One part in [0, k) per line, exactly num_vertices lines."""
    with open(path) as f:
        parts = [int(line) for line in f if line.strip()]
    if len(parts) != num_vertices:
        raise CheckError(f"{path}: {len(parts)} parts for {num_vertices} vertices")
    if parts and (min(parts) < 0 or max(parts) >= k):
        raise CheckError(f"{path}: a part outside [0, {k})")
    return parts


def read_fixed(path, num_vertices):
    with open(path) as f:
        fixed = [int(line) for line in f if line.strip()]
    if len(fixed) != num_vertices:
        raise CheckError(f"{path}: {len(fixed)} entries for {num_vertices} vertices")
    return fixed


def max_part_weight(total, k, eps):
    # As hgp::maxPartWeight: floor((1 + eps) * ceil(W / k)), with the same 1e-9 guard.
    return math.floor((1.0 + eps) * -(-total // k) + 1e-9)


def evaluate(hg, parts, k, eps, fixed=None):
    """{km1, cut, imbalance, max_part, feasible, fixed_ok} of `parts` (0-based, one per vertex)."""
    part_of = [0] + list(parts)  # indexed by the 1-based pins
    km1 = cut = 0
    offsets, pins, costs = hg.offsets, hg.pins, hg.costs
    for e in range(hg.num_nets):
        a, b = offsets[e], offsets[e + 1]
        first = part_of[pins[a]]
        # Most nets lie in one part: test that before building a set.
        if all(part_of[v] == first for v in pins[a + 1:b]):
            continue
        lam = len(set(map(part_of.__getitem__, pins[a:b])))
        c = costs[e] if costs is not None else 1
        km1 += c * (lam - 1)
        cut += c
    weights = [0] * k
    if hg.weights is None:
        for p in parts:
            weights[p] += 1
    else:
        for p, w in zip(parts, hg.weights):
            weights[p] += w
    total = hg.total_weight()
    perfect = -(-total // k)
    heaviest = max(weights)
    result = {"km1": km1, "cut": cut, "imbalance": heaviest / perfect - 1.0 if perfect else 0.0,
              "max_part": heaviest, "feasible": heaviest <= max_part_weight(total, k, eps), "fixed_ok": True}
    if fixed is not None:
        result["fixed_ok"] = all(f < 0 or f == p for f, p in zip(fixed, parts))
    return result


def main():
    p = argparse.ArgumentParser(description="km1, cut and balance of a partition file, recomputed.")
    p.add_argument("hgr")
    p.add_argument("partition")
    p.add_argument("-k", type=int, required=True)
    p.add_argument("-e", "--epsilon", type=float, default=0.03)
    p.add_argument("-f", "--fixed")
    args = p.parse_args()
    try:
        hg = Hgr(args.hgr)
        parts = read_parts(args.partition, hg.num_vertices, args.k)
        fixed = read_fixed(args.fixed, hg.num_vertices) if args.fixed else None
    except (OSError, ValueError, CheckError) as e:
        print(f"hypergraph_check: {e}", file=sys.stderr)
        return 1
    print(json.dumps(evaluate(hg, parts, args.k, args.epsilon, fixed)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
