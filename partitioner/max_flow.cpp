// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/max_flow.h"

#include <algorithm>
#include <limits>

namespace hgp {

void MaxFlow::addArc(Node from, Node to, Weight capacity) { _added.push_back({from, to, capacity}); }

void MaxFlow::layOut() {
  // Arc 2i is the i-th added arc, 2i + 1 its reverse; a node lists its arcs newest first.
  const std::size_t arcs = 2 * _added.size();
  _first_arc.assign(static_cast<std::size_t>(_nodes) + 1, 0);
  for (const AddedArc& a : _added) {
    ++_first_arc[a.from + 1];
    ++_first_arc[a.to + 1];
  }
  for (Node v = 0; v < _nodes; ++v) _first_arc[v + 1] += _first_arc[v];
  std::vector<std::int32_t> fill(_first_arc.begin(), _first_arc.end() - 1);
  std::vector<std::int32_t> position(arcs);
  for (std::size_t id = arcs; id-- > 0;) {
    const AddedArc& a = _added[id / 2];
    position[id] = fill[id % 2 == 0 ? a.from : a.to]++;
  }
  _arcs.resize(arcs);
  for (std::size_t i = 0; i < _added.size(); ++i) {
    const AddedArc& a = _added[i];
    const std::int32_t forward = position[2 * i], reverse = position[2 * i + 1];
    _arcs[forward] = {a.to, reverse, a.capacity};
    _arcs[reverse] = {a.from, forward, 0};
  }
  _added = {};
}

bool MaxFlow::buildLevels(Node s, Node t) {
  std::fill(_level.begin(), _level.end(), -1);
  _queue.clear();
  _queue.push_back(s);
  _level[s] = 0;
  for (std::size_t head = 0; head < _queue.size(); ++head) {
    const Node v = _queue[head];
    if (_level[t] >= 0 && _level[v] >= _level[t]) break;  // deeper nodes cannot be on a shortest path
    for (std::int32_t a = _first_arc[v]; a < _first_arc[v + 1]; ++a)
      if (_arcs[a].residual > 0 && _level[_arcs[a].to] < 0) {
        _level[_arcs[a].to] = _level[v] + 1;
        _queue.push_back(_arcs[a].to);
      }
  }
  return _level[t] >= 0;
}

// Pushes up to `limit` along level-increasing arcs, many paths per call (a blocking flow from
// the source in one descent). Recursion depth is the BFS distance of t, a few hundred at most
// for region networks. A node that cannot pass anything on is cut off for the rest of the phase.
Weight MaxFlow::push(Node v, Node t, Weight limit) {
  if (v == t) return limit;
  Weight total = 0;
  for (std::int32_t& a = _next_arc[v]; a < _first_arc[v + 1]; ++a) {
    Arc& arc = _arcs[a];
    if (arc.residual <= 0 || _level[arc.to] != _level[v] + 1) continue;
    const Weight pushed = push(arc.to, t, std::min(limit - total, arc.residual));
    if (pushed > 0) {
      arc.residual -= pushed;
      _arcs[arc.partner].residual += pushed;
      total += pushed;
      if (total == limit) return total;  // this arc may still carry more: keep it current
    }
  }
  _level[v] = -1;
  return total;
}

// Dinic's phases from the current flow (any feasible flow is a valid start).
Weight MaxFlow::solveByPhases(Node s, Node t, Weight limit) {
  _level.assign(_nodes, 0);
  _next_arc.assign(_nodes, 0);
  Weight flow = 0;
  while (flow < limit && buildLevels(s, t)) {
    std::copy(_first_arc.begin(), _first_arc.end() - 1, _next_arc.begin());
    flow += push(s, t, kInfinity);
  }
  return flow;
}

std::vector<std::uint8_t> MaxFlow::reachableFromSource(Node s) const {
  std::vector<std::uint8_t> seen(nodes(), 0);
  std::vector<Node> stack{s};
  seen[s] = 1;
  while (!stack.empty()) {
    const Node v = stack.back();
    stack.pop_back();
    for (std::int32_t a = _first_arc[v]; a < _first_arc[v + 1]; ++a)
      if (_arcs[a].residual > 0 && !seen[_arcs[a].to]) {
        seen[_arcs[a].to] = 1;
        stack.push_back(_arcs[a].to);
      }
  }
  return seen;
}

std::vector<std::uint8_t> MaxFlow::reachingSink(Node t) const {
  // u can reach t iff some arc u→w with residual > 0 has w reaching t; walk reverse arcs: the
  // partner of an arc v→u is u→v, whose residual says whether u reaches v.
  std::vector<std::uint8_t> seen(nodes(), 0);
  std::vector<Node> stack{t};
  seen[t] = 1;
  while (!stack.empty()) {
    const Node v = stack.back();
    stack.pop_back();
    for (std::int32_t a = _first_arc[v]; a < _first_arc[v + 1]; ++a) {
      const Node u = _arcs[a].to;
      if (!seen[u] && _arcs[_arcs[a].partner].residual > 0) {
        seen[u] = 1;
        stack.push_back(u);
      }
    }
  }
  return seen;
}

std::vector<std::int32_t> MaxFlow::residualComponents() const {
  // Iterative Tarjan: `index` is the DFS discovery number, `low` the smallest index reachable.
  const Node n = nodes();
  std::vector<std::int32_t> index(n, -1), low(n, 0), component(n, -1);
  std::vector<std::int32_t> arc(n);
  std::vector<Node> stack, call;
  std::vector<std::uint8_t> on_stack(n, 0);
  std::int32_t next_index = 0, next_component = 0;
  for (Node root = 0; root < n; ++root) {
    if (index[root] >= 0) continue;
    call.push_back(root);
    index[root] = low[root] = next_index++;
    arc[root] = _first_arc[root];
    stack.push_back(root);
    on_stack[root] = 1;
    while (!call.empty()) {
      const Node v = call.back();
      bool descended = false;
      for (; arc[v] < _first_arc[v + 1]; ++arc[v]) {
        const Arc& a = _arcs[arc[v]];
        if (a.residual <= 0) continue;
        const Node w = a.to;
        if (index[w] < 0) {
          index[w] = low[w] = next_index++;
          arc[w] = _first_arc[w];
          stack.push_back(w);
          on_stack[w] = 1;
          call.push_back(w);
          descended = true;
          break;
        }
        if (on_stack[w]) low[v] = std::min(low[v], index[w]);
      }
      if (descended) continue;
      call.pop_back();
      if (!call.empty()) low[call.back()] = std::min(low[call.back()], low[v]);
      if (low[v] == index[v]) {
        Node w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          component[w] = next_component;
        } while (w != v);
        ++next_component;
      }
    }
  }
  return component;
}

// Whether `arc` (from a node of `tree` to a neighbour) can carry flow in the tree's direction:
// away from the source in the source tree, toward the sink in the sink tree.
bool MaxFlow::residualToward(std::int32_t arc, Tree tree) const {
  return tree == kSourceTree ? _arcs[arc].residual > 0 : _arcs[_arcs[arc].partner].residual > 0;
}

// Whether the neighbour at the end of `arc` (an arc of v) may be v's parent in `tree`: it can pass
// flow to v in the source tree, take flow from v in the sink tree.
bool MaxFlow::residualFromNeighbour(std::int32_t arc, Tree tree) const {
  return tree == kSourceTree ? _arcs[_arcs[arc].partner].residual > 0 : _arcs[arc].residual > 0;
}

Weight MaxFlow::augment(std::int32_t middle, std::vector<Node>& orphans) {
  const Node x = _arcs[_arcs[middle].partner].to, y = _arcs[middle].to;  // x in S, y in T
  Weight bottleneck = _arcs[middle].residual;
  for (Node v = x; _parent[v] != kRoot; v = _arcs[_parent[v]].to)
    bottleneck = std::min(bottleneck, _arcs[_arcs[_parent[v]].partner].residual);
  for (Node v = y; _parent[v] != kRoot; v = _arcs[_parent[v]].to)
    bottleneck = std::min(bottleneck, _arcs[_parent[v]].residual);
  auto send = [&](std::int32_t a) {
    _arcs[a].residual -= bottleneck;
    _arcs[_arcs[a].partner].residual += bottleneck;
  };
  send(middle);
  for (Node v = x; _parent[v] != kRoot;) {
    const std::int32_t up = _parent[v];
    const Node parent = _arcs[up].to;
    send(_arcs[up].partner);  // parent → v
    if (_arcs[_arcs[up].partner].residual == 0) {
      _parent[v] = kOrphan;
      orphans.push_back(v);
    }
    v = parent;
  }
  for (Node v = y; _parent[v] != kRoot;) {
    const std::int32_t up = _parent[v];
    const Node parent = _arcs[up].to;
    send(up);  // v → parent
    if (_arcs[up].residual == 0) {
      _parent[v] = kOrphan;
      orphans.push_back(v);
    }
    v = parent;
  }
  return bottleneck;
}

void MaxFlow::adopt(Node v, std::vector<Node>& orphans, std::vector<Node>& active) {
  const Tree tree = static_cast<Tree>(_tree[v]);
  std::int32_t best_arc = kOrphan, best_distance = std::numeric_limits<std::int32_t>::max();
  _work += 2 * (_first_arc[v + 1] - _first_arc[v]);
  for (std::int32_t a = _first_arc[v]; a < _first_arc[v + 1]; ++a) {
    const Node u = _arcs[a].to;
    if (_tree[u] != tree || !residualFromNeighbour(a, tree)) continue;
    // Is u still rooted? Walk up until a node stamped in this round, the root or an orphan.
    std::int32_t d = 0;
    Node j = u;
    bool rooted = true;
    while (true) {
      if (_stamp[j] == _time) {
        d += _distance[j];
        break;
      }
      if (_parent[j] == kRoot) {
        _stamp[j] = _time;
        _distance[j] = 0;
        break;
      }
      if (_parent[j] == kOrphan) {
        rooted = false;
        break;
      }
      ++d;
      ++_work;
      j = _arcs[_parent[j]].to;
    }
    if (!rooted) continue;
    if (d < best_distance) {
      best_distance = d;
      best_arc = a;
    }
    for (j = u; _stamp[j] != _time; j = _arcs[_parent[j]].to) {
      _stamp[j] = _time;
      _distance[j] = d--;
    }
  }
  if (best_arc != kOrphan) {
    _parent[v] = best_arc;
    _stamp[v] = _time;
    _distance[v] = best_distance + 1;
    return;
  }
  // No rooted neighbour: v leaves its tree; its children become orphans, and its tree's
  // neighbours that could reach it become active again to claim it later.
  for (std::int32_t a = _first_arc[v]; a < _first_arc[v + 1]; ++a) {
    const Node u = _arcs[a].to;
    if (_tree[u] != tree) continue;
    if (residualFromNeighbour(a, tree) && !_is_active[u]) {
      _is_active[u] = 1;
      active.push_back(u);
    }
    if (_parent[u] >= 0 && _arcs[_parent[u]].to == v) {
      _parent[u] = kOrphan;
      orphans.push_back(u);
    }
  }
  _tree[v] = kFree;
}

// Boykov and Kolmogorov's algorithm: a search tree grows from s and one from t; where they
// touch, the path is augmented; nodes cut off by saturated arcs look for a new parent in their
// tree. The trees persist between augmentations, so no phase rescans the whole network.
Weight MaxFlow::solveByTrees(Node s, Node t, Weight limit, bool& finished) {
  finished = false;
  _tree.assign(_nodes, kFree);
  _parent.assign(_nodes, kOrphan);
  _distance.assign(_nodes, 0);
  _stamp.assign(_nodes, 0);
  _is_active.assign(_nodes, 0);
  _time = 0;
  _tree[s] = kSourceTree;
  _tree[t] = kSinkTree;
  _parent[s] = _parent[t] = kRoot;
  std::vector<Node> active{s, t}, orphans;
  _is_active[s] = _is_active[t] = 1;
  std::size_t head = 0;
  Weight flow = 0;
  while (head < active.size() && flow < limit) {
    if (_work > _work_budget) return flow;
    const Node p = active[head];
    if (_tree[p] == kFree) {
      _is_active[p] = 0;
      ++head;
      continue;
    }
    const Tree tree = static_cast<Tree>(_tree[p]);
    std::int32_t middle = -1;
    _work += _first_arc[p + 1] - _first_arc[p];
    for (std::int32_t a = _first_arc[p]; a < _first_arc[p + 1]; ++a) {
      if (!residualToward(a, tree)) continue;
      const Node q = _arcs[a].to;
      if (_tree[q] == kFree) {
        _tree[q] = tree;
        _parent[q] = _arcs[a].partner;
        _distance[q] = _distance[p] + 1;
        _stamp[q] = _stamp[p];
        if (!_is_active[q]) {
          _is_active[q] = 1;
          active.push_back(q);
        }
      } else if (_tree[q] != tree) {
        middle = tree == kSourceTree ? a : _arcs[a].partner;
        break;
      } else if (_stamp[q] <= _stamp[p] && _distance[q] > _distance[p] && _parent[q] != kRoot) {
        // A shorter way to the root for q.
        _parent[q] = _arcs[a].partner;
        _stamp[q] = _stamp[p];
        _distance[q] = _distance[p] + 1;
      }
    }
    if (middle < 0) {
      _is_active[p] = 0;
      ++head;
      continue;
    }
    ++_time;
    const Weight sent = augment(middle, orphans);
    flow += sent;
    if (sent >= kInfinity) {  // an infinite path: no finite cut, nothing left to find
      finished = true;
      return std::max(flow, kInfinity);
    }
    while (!orphans.empty()) {
      const Node v = orphans.back();
      orphans.pop_back();
      adopt(v, orphans, active);
    }
    // p stays at the head: it may touch the other tree through another arc.
  }
  finished = true;
  return flow;
}

Weight MaxFlow::solve(Node s, Node t, Weight limit) {
  if (_first_arc.empty()) layOut();
  _work = 0;
  _work_budget = _tree_work_per_arc * static_cast<std::int64_t>(_arcs.size());
  bool finished = false;
  Weight flow = solveByTrees(s, t, limit, finished);
  if (!finished && flow < limit) flow += solveByPhases(s, t, limit - flow);
  return flow;
}

}  // namespace hgp
