// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Which cells the walk must read the other way round (pvr::invertedCells, traversal.h). TetMesh
// orients cells by the sign of their volume, which says nothing for a flat cell (det = 0) and may
// be wrong for a nearly flat one. Such cells are decided in rounds outward from the cells whose
// orientation is certain: in the first round in which a cell in doubt has decided neighbours, it
// takes the orientation most of them vote for (each vote read through that neighbour's own
// decision); all cells of a round decide together, so the result does not depend on the cell
// order, and each round looks only at the cells next to the last round's decisions. A flat region
// no certain cell reaches votes with its neighbours' listings as they are.
//
// OrientationRounds runs those rounds on one mesh, or on one chunk of a mesh split over processes
// (par::chunkInvertedCells): a face whose neighbour lives in another chunk takes that neighbour's
// vote (outsideVote) and, round by round, its decision (outsideDecided), which the caller carries
// between the chunks.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "renderer/mesh/tet_mesh.h"

namespace pvr {

// Whether a cell is flat enough for its volume's sign to say nothing about its orientation.
bool orientationInDoubt(const TetMesh& mesh, CellId c);
// One face's vote: +1 when `theirs` (the neighbour's listing of the shared face) runs opposite to
// `mine`, as it must, -1 when it runs the same way.
int faceOrientationVote(const std::array<NodeId, 3>& mine, const std::array<NodeId, 3>& theirs);

class OrientationRounds {
 public:
  enum State : std::uint8_t { kUndecided = 0, kKept = 1, kFlipped = 2 };

  // The cells in doubt and the first frontier: those next to a certain cell of `mesh`.
  explicit OrientationRounds(const TetMesh& mesh);

  bool anyInDoubt() const { return !_doubt.empty(); }
  State state(CellId c) const { return static_cast<State>(_state[c]); }
  // Face f of c has no neighbour in the mesh but one elsewhere, whose listing votes `vote`.
  void outsideVote(CellId c, int f, int vote);
  // That neighbour has decided (or is certain): it votes from the next round on.
  void outsideDecided(CellId c, int f, State s);
  // Decides the frontier; returns the cells it decided (empty: no progress).
  std::span<const std::pair<CellId, State>> round();
  // The cells still undecided vote with their neighbours' listings as they are; the flags
  // (1 = read the other way round), empty when no cell needs it.
  std::vector<std::uint8_t> finish();

 private:
  int votes(CellId c, bool decided_only) const;
  void enqueue(std::vector<CellId>& into, CellId c);

  const TetMesh& _mesh;
  std::vector<std::uint8_t> _state, _queued;
  std::vector<CellId> _doubt, _frontier, _next;
  std::vector<std::int8_t> _outside_vote;      // per cell * 4 + face, 0: none (filled on first use)
  std::vector<std::uint8_t> _outside_state;    // the same index
  std::vector<std::pair<CellId, State>> _decided;
};

}  // namespace pvr
