// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "parallel/chunk_exchange.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "remap/chunks.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/orientation.h"
#include "renderer/traversal.h"

namespace par {
namespace {

// One chunk on the wire: counts, then global node ids, positions, values, cells (local node ids),
// inverted flags, and cell values where the mesh has them.
std::vector<std::byte> packChunk(const pvr::TetMesh& mesh, const std::vector<std::uint8_t>& inverted,
                                 pvr::CellId begin, pvr::CellId end) {
  std::vector<pvr::NodeId> nodes;
  for (pvr::CellId c = begin; c < end; ++c)
    for (pvr::NodeId n : mesh.cellNodes(c)) nodes.push_back(n);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  const bool cell_values = !mesh.cellValues().empty();
  const std::int64_t header[4] = {begin, static_cast<std::int64_t>(nodes.size()), end - begin, cell_values ? 1 : 0};
  std::vector<std::byte> out;
  auto put = [&out](const void* data, size_t bytes) {
    const size_t at = out.size();
    out.resize(at + bytes);
    if (bytes) std::memcpy(out.data() + at, data, bytes);
  };
  put(header, sizeof header);
  put(nodes.data(), nodes.size() * sizeof(pvr::NodeId));
  for (pvr::NodeId n : nodes) put(&mesh.position(n), sizeof(pvr::Vec3));
  for (pvr::NodeId n : nodes) {
    const double v = mesh.value(n);
    put(&v, sizeof v);
  }
  for (pvr::CellId c = begin; c < end; ++c) {
    std::array<pvr::NodeId, 4> local;
    for (int k = 0; k < 4; ++k)
      local[k] = static_cast<pvr::NodeId>(std::lower_bound(nodes.begin(), nodes.end(), mesh.cellNodes(c)[k]) - nodes.begin());
    put(local.data(), sizeof local);
  }
  for (pvr::CellId c = begin; c < end; ++c) {
    const std::uint8_t flag = inverted.empty() ? 0 : inverted[c];
    put(&flag, 1);
  }
  if (cell_values) put(mesh.cellValues().data() + begin, static_cast<size_t>(end - begin) * sizeof(double));
  return out;
}

LocalChunk unpackChunk(const std::vector<std::byte>& in, const std::string& scalar_name) {
  size_t at = 0;
  auto get = [&](void* data, size_t bytes) {
    if (at + bytes > in.size()) throw std::runtime_error("chunk distribution: message ends early");
    if (bytes) std::memcpy(data, in.data() + at, bytes);
    at += bytes;
  };
  std::int64_t header[4];
  get(header, sizeof header);
  if (header[1] < 0 || header[2] < 0 || header[1] > INT32_MAX || header[2] > INT32_MAX || (header[3] != 0 && header[3] != 1))
    throw std::runtime_error("chunk distribution: bad sizes");
  LocalChunk chunk;
  chunk.first_cell = static_cast<pvr::CellId>(header[0]);
  const auto nodes = static_cast<size_t>(header[1]), cells = static_cast<size_t>(header[2]);
  chunk.global_nodes.resize(nodes);
  get(chunk.global_nodes.data(), nodes * sizeof(pvr::NodeId));
  std::vector<pvr::Vec3> positions(nodes);
  get(positions.data(), nodes * sizeof(pvr::Vec3));
  std::vector<double> values(nodes);
  get(values.data(), nodes * sizeof(double));
  std::vector<std::array<pvr::NodeId, 4>> cell_nodes(cells);
  get(cell_nodes.data(), cells * sizeof(cell_nodes[0]));
  std::vector<std::uint8_t> inverted(cells);
  get(inverted.data(), cells);
  if (std::any_of(inverted.begin(), inverted.end(), [](std::uint8_t f) { return f != 0; }))
    chunk.inverted = std::move(inverted);
  chunk.mesh = pvr::TetMesh(std::move(positions), std::move(cell_nodes), std::move(values), scalar_name);
  if (header[3] != 0) {
    std::vector<double> cell_values(cells);
    get(cell_values.data(), cells * sizeof(double));
    chunk.mesh.setCellValues(std::move(cell_values));
  }
  if (cells > 0) pvr::buildFaceAdjacency(chunk.mesh);  // the faces inside the chunk
  return chunk;
}

// A chunk-boundary face on its way to the rank that pairs it.
struct FaceRecord {
  std::array<pvr::NodeId, 3> key;  // sorted global node ids
  Rank rank;
  pvr::CellId cell;                // local in `rank`'s chunk
  std::int32_t face;
};

}  // namespace

LocalChunk scatterChunks(MPI_Comm comm, const pvr::TetMesh* mesh) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::vector<std::vector<std::byte>> send(size);
  std::string name;
  if (rank == 0) {
    if (mesh == nullptr || !mesh->hasAdjacency()) throw std::invalid_argument("scatterChunks: rank 0 needs the mesh with adjacency");
    if (mesh->numCells() < size)
      throw std::invalid_argument("the mesh has " + std::to_string(mesh->numCells()) + " cells, fewer than the " +
                                  std::to_string(size) + " ranks");
    const std::vector<std::uint8_t> inverted = pvr::invertedCells(*mesh);
    const remap::Chunks chunks(mesh->numCells(), size);
    for (int p = 0; p < size; ++p) send[p] = packChunk(*mesh, inverted, chunks.begin(p), chunks.end(p));
    name = mesh->scalarName();
  }
  int name_size = static_cast<int>(name.size());
  MPI_Bcast(&name_size, 1, MPI_INT, 0, comm);
  name.resize(static_cast<size_t>(name_size));
  MPI_Bcast(name.data(), name_size, MPI_CHAR, 0, comm);
  std::vector<std::vector<std::byte>> to_each(size);
  if (rank == 0) to_each = std::move(send);
  const std::vector<std::byte> mine = exchangeAll(comm, to_each);
  return unpackChunk(mine, name);
}

LocalChunk readChunk(MPI_Comm comm, const pvr::Plot3dPair& pair) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  if (pair.numCells() < size)
    throw std::invalid_argument("the mesh has " + std::to_string(pair.numCells()) + " cells, fewer than the " +
                                std::to_string(size) + " ranks");
  const remap::Chunks chunks(pair.numCells(), size);
  pvr::Plot3dPair::Cells cells = pair.readCells(chunks.begin(rank), chunks.end(rank));
  int seen = cells.energy_seen ? 1 : 0, seen_anywhere = 0;
  MPI_Allreduce(&seen, &seen_anywhere, 1, MPI_INT, MPI_LOR, comm);
  if (rank == 0) pair.requireEnergy(seen_anywhere != 0);
  LocalChunk chunk;
  chunk.first_cell = chunks.begin(rank);
  chunk.mesh = std::move(cells.mesh);
  chunk.global_nodes = std::move(cells.global_nodes);
  pvr::buildFaceAdjacency(chunk.mesh);  // the faces inside the chunk
  return chunk;
}

LocalChunk readChunk(MPI_Comm comm, const pvr::VtkLegacyParts& parts) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  if (parts.numFileCells() < size) {
    if (rank == 0)
      throw std::invalid_argument("the mesh has " + std::to_string(parts.numFileCells()) + " cells, fewer than the " +
                                  std::to_string(size) + " ranks");
    MPI_Barrier(comm);  // rank 0 ends every rank with its message
  }
  const remap::Chunks chunks(static_cast<pvr::CellId>(parts.numFileCells()), size);
  pvr::VtkLegacyParts::Cells cells = parts.readCells(chunks.begin(rank), chunks.end(rank));
  std::int64_t mine = cells.mesh.numCells(), before = 0, fewest = mine;
  MPI_Exscan(&mine, &before, 1, MPI_INT64_T, MPI_SUM, comm);
  if (rank == 0) before = 0;  // MPI_Exscan leaves rank 0's result undefined
  MPI_Allreduce(MPI_IN_PLACE, &fewest, 1, MPI_INT64_T, MPI_MIN, comm);
  if (fewest == 0) {
    if (rank == 0)
      throw std::invalid_argument(parts.file().string() + ": a rank's share of the cells holds no volume cell; start fewer ranks");
    MPI_Barrier(comm);
  }
  LocalChunk chunk;
  chunk.first_cell = static_cast<pvr::CellId>(before);
  chunk.mesh = std::move(cells.mesh);
  chunk.global_nodes = std::move(cells.global_nodes);
  pvr::buildFaceAdjacency(chunk.mesh);  // the faces inside the chunk
  return chunk;
}

std::vector<CutFace> matchChunkFaces(MPI_Comm comm, const LocalChunk& chunk) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  // Round 1: every chunk-boundary face to the rank its key hashes to.
  std::vector<std::vector<FaceRecord>> to_matcher(size);
  for (const pvr::CellFace& bf : chunk.mesh.boundaryFaces()) {
    const auto local = chunk.mesh.faceNodes(bf.cell, bf.face);
    FaceRecord r{{chunk.global_nodes[local[0]], chunk.global_nodes[local[1]], chunk.global_nodes[local[2]]},
                 rank, bf.cell, bf.face};
    std::sort(r.key.begin(), r.key.end());
    const std::uint64_t h = (static_cast<std::uint64_t>(r.key[0]) * 0x9E3779B97F4A7C15ull) ^
                            (static_cast<std::uint64_t>(r.key[1]) * 0xC2B2AE3D27D4EB4Full) ^
                            (static_cast<std::uint64_t>(r.key[2]) * 0x165667B19E3779F9ull);
    to_matcher[static_cast<size_t>((h >> 17) % static_cast<std::uint64_t>(size))].push_back(r);
  }
  std::vector<FaceRecord> faces = exchangeAll(comm, to_matcher);
  std::sort(faces.begin(), faces.end(), [](const FaceRecord& a, const FaceRecord& b) {
    return a.key != b.key ? a.key < b.key : (a.rank != b.rank ? a.rank < b.rank : a.cell < b.cell);
  });
  // Round 2: a key seen exactly twice (in two chunks) is a cut face; tell both sides.
  std::vector<std::vector<CutFace>> replies(size);
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i == 2 && faces[i].rank != faces[i + 1].rank) {
      const FaceRecord &a = faces[i], &b = faces[i + 1];
      replies[a.rank].push_back({a.cell, a.face, b.rank, b.cell, b.face});
      replies[b.rank].push_back({b.cell, b.face, a.rank, a.cell, a.face});
    }
    i = j;
  }
  std::vector<CutFace> cuts = exchangeAll(comm, replies);
  std::sort(cuts.begin(), cuts.end(), [](const CutFace& a, const CutFace& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.face < b.face;
  });
  return cuts;
}

std::vector<std::uint8_t> chunkInvertedCells(MPI_Comm comm, const LocalChunk& chunk, const std::vector<CutFace>& cuts) {
  // pvr::OrientationRounds on this chunk, the neighbour across each cut face voting from its chunk:
  // its listing of the face once, then every round the decisions made in the round before (in the
  // first, every certain cell's state).
  int size = 1;
  MPI_Comm_size(comm, &size);
  const pvr::TetMesh& mesh = chunk.mesh;
  pvr::OrientationRounds rounds(mesh);
  int any = rounds.anyInDoubt() ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_INT, MPI_LOR, comm);
  if (!any) return {};

  auto global_face = [&](pvr::CellId c, int f) {
    std::array<pvr::NodeId, 3> nodes = mesh.faceNodes(c, f);
    for (pvr::NodeId& n : nodes) n = chunk.global_nodes[n];
    return nodes;
  };
  std::vector<std::int32_t> cut_at(static_cast<size_t>(mesh.numCells()) * 4, -1);  // (cell, face) -> index in cuts
  for (size_t i = 0; i < cuts.size(); ++i) cut_at[static_cast<size_t>(cuts[i].cell) * 4 + cuts[i].face] = static_cast<std::int32_t>(i);
  auto check = [&](pvr::CellId cell, std::int32_t face) {
    if (cell < 0 || cell >= mesh.numCells() || face < 0 || face > 3 || cut_at[static_cast<size_t>(cell) * 4 + face] < 0)
      throw std::runtime_error("inverted cells: a neighbour named a cut face this chunk does not have");
  };

  struct Listing {
    pvr::CellId cell;  // the receiver's side
    std::int32_t face;
    std::array<pvr::NodeId, 3> nodes;  // global
  };
  std::vector<std::vector<Listing>> listings(size);
  for (const CutFace& cut : cuts) listings[cut.rank].push_back({cut.other_cell, cut.other_face, global_face(cut.cell, cut.face)});
  for (const Listing& l : exchangeAll(comm, listings)) {
    check(l.cell, l.face);
    rounds.outsideVote(l.cell, l.face, pvr::faceOrientationVote(global_face(l.cell, l.face), l.nodes));
  }

  struct State {
    pvr::CellId cell;  // the receiver's side
    std::int32_t face;
    std::uint8_t state;
  };
  std::vector<std::vector<State>> states(size);
  for (const CutFace& cut : cuts)
    if (rounds.state(cut.cell) != pvr::OrientationRounds::kUndecided)
      states[cut.rank].push_back({cut.other_cell, cut.other_face, rounds.state(cut.cell)});
  for (int progress = 1; progress;) {
    for (const State& st : exchangeAll(comm, states)) {
      check(st.cell, st.face);
      rounds.outsideDecided(st.cell, st.face, static_cast<pvr::OrientationRounds::State>(st.state));
    }
    for (auto& list : states) list.clear();
    const auto decided = rounds.round();
    for (const auto& [c, st] : decided)
      for (int f = 0; f < 4; ++f)
        if (const std::int32_t i = cut_at[static_cast<size_t>(c) * 4 + f]; i >= 0)
          states[cuts[i].rank].push_back({cuts[i].other_cell, cuts[i].other_face, st});
    progress = decided.empty() ? 0 : 1;
    MPI_Allreduce(MPI_IN_PLACE, &progress, 1, MPI_INT, MPI_LOR, comm);
  }
  return rounds.finish();
}

}  // namespace par
