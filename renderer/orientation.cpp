// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/orientation.h"

#include <algorithm>
#include <cmath>

namespace pvr {

bool orientationInDoubt(const TetMesh& mesh, CellId c) {
  // Only (nearly) flat cells can be misoriented; a solid cell's volume sign is reliable.
  const auto& n = mesh.cellNodes(c);
  // sqrt is monotone and correctly rounded: the root of the largest square is the longest length.
  double longest2 = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      const Vec3 e = mesh.position(n[i]) - mesh.position(n[j]);
      longest2 = std::max(longest2, dot(e, e));
    }
  }
  const double longest = std::sqrt(longest2);
  return 6.0 * std::abs(mesh.signedVolume(c)) <= 1e-9 * longest * longest * longest;
}

int faceOrientationVote(const std::array<NodeId, 3>& mine, const std::array<NodeId, 3>& theirs) {
  // Opposite direction: theirs is a rotation of (mine[0], mine[2], mine[1]).
  const int i = theirs[0] == mine[0] ? 0 : (theirs[1] == mine[0] ? 1 : 2);
  return theirs[(i + 1) % 3] == mine[2] ? 1 : -1;
}

OrientationRounds::OrientationRounds(const TetMesh& mesh)
    : _mesh(mesh), _state(static_cast<size_t>(mesh.numCells()), kKept), _queued(static_cast<size_t>(mesh.numCells()), 0) {
  for (CellId c = 0; c < mesh.numCells(); ++c)
    if (orientationInDoubt(mesh, c)) _state[c] = kUndecided, _doubt.push_back(c);
  for (CellId c : _doubt)
    for (int f = 0; f < 4; ++f)
      if (const CellId d = mesh.neighbor(c, f); d != kNoCell && _state[d] != kUndecided) enqueue(_frontier, c);
}

void OrientationRounds::enqueue(std::vector<CellId>& into, CellId c) {
  if (_state[c] != kUndecided || _queued[c]) return;
  _queued[c] = 1;
  into.push_back(c);
}

void OrientationRounds::outsideVote(CellId c, int f, int vote) {
  if (_outside_vote.empty()) {
    _outside_vote.assign(static_cast<size_t>(_mesh.numCells()) * 4, 0);
    _outside_state.assign(_outside_vote.size(), kUndecided);
  }
  _outside_vote[static_cast<size_t>(c) * 4 + f] = static_cast<std::int8_t>(vote);
}

void OrientationRounds::outsideDecided(CellId c, int f, State s) {
  if (_outside_vote.empty()) return;  // no face of this mesh has a neighbour elsewhere
  _outside_state[static_cast<size_t>(c) * 4 + f] = s;
  enqueue(_frontier, c);
}

int OrientationRounds::votes(CellId c, bool decided_only) const {
  int sum = 0;
  for (int f = 0; f < 4; ++f) {
    const CellId d = _mesh.neighbor(c, f);
    int vote = 0;
    std::uint8_t other = kKept;  // as listed
    if (d != kNoCell) {
      other = decided_only ? _state[d] : std::uint8_t{kKept};
      if (other != kUndecided) vote = faceOrientationVote(_mesh.faceNodes(c, f), _mesh.faceNodes(d, _mesh.neighborFace(c, f)));
    } else if (!_outside_vote.empty()) {
      const size_t at = static_cast<size_t>(c) * 4 + f;
      vote = _outside_vote[at];
      if (decided_only) other = _outside_state[at];
    }
    if (other != kUndecided) sum += other == kFlipped ? -vote : vote;
  }
  return sum;
}

std::span<const std::pair<CellId, OrientationRounds::State>> OrientationRounds::round() {
  _decided.clear();
  for (CellId c : _frontier) _decided.emplace_back(c, votes(c, true) < 0 ? kFlipped : kKept);
  for (const auto& [c, s] : _decided) _state[c] = s;
  _next.clear();
  for (const auto& [c, s] : _decided)
    for (int f = 0; f < 4; ++f)
      if (const CellId d = _mesh.neighbor(c, f); d != kNoCell) enqueue(_next, d);
  _frontier.swap(_next);
  return _decided;
}

std::vector<std::uint8_t> OrientationRounds::finish() {
  for (CellId c : _doubt)
    if (_state[c] == kUndecided) _state[c] = votes(c, false) < 0 ? kFlipped : kKept;
  std::vector<std::uint8_t> inverted;
  for (CellId c : _doubt) {
    if (_state[c] != kFlipped) continue;
    if (inverted.empty()) inverted.assign(static_cast<size_t>(_mesh.numCells()), 0);
    inverted[c] = 1;
  }
  return inverted;
}

}  // namespace pvr
