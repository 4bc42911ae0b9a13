// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/max_flow.h"

#include <algorithm>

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
  _level.assign(_nodes, 0);
  _next_arc.assign(_nodes, 0);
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

Weight MaxFlow::solve(Node s, Node t, Weight limit) {
  if (_first_arc.empty()) layOut();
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

}  // namespace hgp
