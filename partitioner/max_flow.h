// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Maximum flow on a directed graph with 64-bit capacities by Boykov and Kolmogorov's algorithm:
// a search tree grows from s and one from t, a path is augmented where they touch, and nodes
// cut off by saturated arcs are re-attached within their tree. The trees persist from one
// augmentation to the next, so unlike Dinic's phases no step rescans the whole network; on the
// flow refiner's networks (thin regions along a cut, many augmenting paths of similar length)
// this is what keeps large regions affordable. Where the trees stall (nodes of very high degree)
// Dinic's phases finish the flow. Arcs are added as pairs (arc, reverse); the first
// solve() lays them out per tail node (CSR, each arc knowing its partner). Each node's arcs keep
// the order newest first, so the flow found does not depend on the layout.
#pragma once

#include <cstdint>
#include <vector>

#include "partitioner/types.h"

namespace hgp {

class MaxFlow {
 public:
  using Node = std::int32_t;
  static constexpr Weight kInfinity = kMaxWeight / 4;

  // Arc scans per arc after which the trees give way to Dinic's phases, which go on from the
  // flow found so far (0: phases only). On networks of small degrees the trees need a few scans
  // per arc, at most a few tens; where nets of thousands of pins make nodes of that degree,
  // re-attaching orphans rescans them again and again (the algorithm's known quadratic case)
  // and phases are faster.
  static constexpr std::int64_t kTreeWorkPerArc = 50;
  explicit MaxFlow(Node nodes, std::int64_t tree_work_per_arc = kTreeWorkPerArc)
      : _tree_work_per_arc(tree_work_per_arc), _nodes(nodes) {}
  // Nodes and arcs are added before the first solve().
  Node addNode() { return _nodes++; }
  Node nodes() const { return _nodes; }
  void addArc(Node from, Node to, Weight capacity);
  // Maximum flow from s to t; stops early (returning a value ≥ limit) once the flow reaches
  // `limit`, since a flow that large cannot improve the cut.
  Weight solve(Node s, Node t, Weight limit = kMaxWeight);
  // After solve(): nodes reachable from s in the residual graph (the source side of the
  // minimum cut closest to s), or nodes that can reach t (the sink side closest to t).
  std::vector<std::uint8_t> reachableFromSource(Node s) const;
  std::vector<std::uint8_t> reachingSink(Node t) const;
  // After solve(): strongly connected components of the residual graph, numbered in the order
  // Tarjan's algorithm completes them, which is a reverse topological order: every residual arc
  // leaving component c enters a component numbered below c. Adding components to the source
  // side in increasing number therefore keeps it closed, i.e. every such set is a minimum cut.
  std::vector<std::int32_t> residualComponents() const;

 private:
  struct AddedArc {
    Node from, to;
    Weight capacity;
  };
  struct Arc {
    Node to;
    std::int32_t partner;  // position of the reverse arc
    Weight residual;
  };
  void layOut();
  Weight solveByTrees(Node s, Node t, Weight limit, bool& finished);
  Weight solveByPhases(Node s, Node t, Weight limit);
  bool buildLevels(Node s, Node t);
  Weight push(Node v, Node t, Weight limit);
  std::int64_t _tree_work_per_arc;
  std::int64_t _work = 0, _work_budget = 0;
  std::vector<std::int32_t> _level, _next_arc;
  std::vector<Node> _queue;
  // The search trees of solveByTrees().
  enum Tree : std::uint8_t { kFree = 0, kSourceTree = 1, kSinkTree = 2 };
  static constexpr std::int32_t kRoot = -2, kOrphan = -1;
  bool residualToward(std::int32_t arc, Tree tree) const;
  bool residualFromNeighbour(std::int32_t arc, Tree tree) const;
  Weight augment(std::int32_t middle, std::vector<Node>& orphans);
  void adopt(Node v, std::vector<Node>& orphans, std::vector<Node>& active);
  std::vector<std::uint8_t> _tree;
  std::vector<std::int32_t> _parent;  // arc from v to its parent, kRoot or kOrphan
  std::vector<std::int32_t> _distance, _stamp;
  std::vector<std::uint8_t> _is_active;
  std::int32_t _time = 0;
  Node _nodes = 0;
  std::vector<AddedArc> _added;           // until layOut()
  std::vector<std::int32_t> _first_arc;   // node v's arcs are _arcs[_first_arc[v] .. _first_arc[v + 1])
  std::vector<Arc> _arcs;
};

}  // namespace hgp
