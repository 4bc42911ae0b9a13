// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Addressable binary max-heap of vertices keyed by gain: insert, remove, change a key and read
// the maximum, all in O(log n), with an O(1) "contains". Positions are stored per vertex so that
// the FM delta-gain updates can find a vertex in the heap. Ties are broken by insertion order of
// the heap layout only, which is deterministic.
#pragma once

#include <cassert>
#include <vector>

#include "partitioner/types.h"

namespace hgp {

class GainQueue {
 public:
  explicit GainQueue(VertexId capacity = 0) { resize(capacity); }
  void resize(VertexId capacity) {
    _position.assign(static_cast<size_t>(capacity), kAbsent);
    _heap.clear();
  }
  bool empty() const { return _heap.empty(); }
  std::size_t size() const { return _heap.size(); }
  bool contains(VertexId v) const { return _position[v] != kAbsent; }
  VertexId top() const { return _heap.front().vertex; }
  Weight topKey() const { return _heap.front().key; }
  Weight key(VertexId v) const { return _heap[_position[v]].key; }

  void insert(VertexId v, Weight key) {
    assert(!contains(v));
    _position[v] = static_cast<std::int32_t>(_heap.size());
    _heap.push_back({key, v});
    siftUp(_heap.size() - 1);
  }
  void remove(VertexId v) {
    const std::size_t i = _position[v];
    _position[v] = kAbsent;
    if (i + 1 == _heap.size()) {
      _heap.pop_back();
      return;
    }
    _heap[i] = _heap.back();
    _heap.pop_back();
    _position[_heap[i].vertex] = static_cast<std::int32_t>(i);
    siftDown(siftUp(i));
  }
  void changeKey(VertexId v, Weight key) {
    const std::size_t i = _position[v];
    const Weight old = _heap[i].key;
    _heap[i].key = key;
    if (key > old) siftUp(i);
    else siftDown(i);
  }
  void addToKey(VertexId v, Weight delta) { changeKey(v, key(v) + delta); }
  void clear() {
    for (const auto& e : _heap) _position[e.vertex] = kAbsent;
    _heap.clear();
  }

 private:
  static constexpr std::int32_t kAbsent = -1;
  struct Entry {
    Weight key;
    VertexId vertex;
  };
  std::size_t siftUp(std::size_t i) {
    const Entry e = _heap[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (_heap[parent].key >= e.key) break;
      _heap[i] = _heap[parent];
      _position[_heap[i].vertex] = static_cast<std::int32_t>(i);
      i = parent;
    }
    _heap[i] = e;
    _position[e.vertex] = static_cast<std::int32_t>(i);
    return i;
  }
  void siftDown(std::size_t i) {
    const Entry e = _heap[i];
    const std::size_t n = _heap.size();
    while (true) {
      std::size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && _heap[child + 1].key > _heap[child].key) ++child;
      if (_heap[child].key <= e.key) break;
      _heap[i] = _heap[child];
      _position[_heap[i].vertex] = static_cast<std::int32_t>(i);
      i = child;
    }
    _heap[i] = e;
    _position[e.vertex] = static_cast<std::int32_t>(i);
  }
  std::vector<Entry> _heap;
  std::vector<std::int32_t> _position;
};

}  // namespace hgp
