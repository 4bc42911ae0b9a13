// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The start of the view-independent phase (thesis §6.1): every rank gets one chunk of cells, as
// a parallel simulation would leave them, and completes its face connectivity with its
// neighbours. Rank 0 has read the mesh; it sends rank p the cells [p·N/K, (p+1)·N/K) with their
// nodes (remap::Chunks). Each rank builds the faces inside its chunk itself; a face left on the
// chunk's boundary is either on the mesh's boundary or shared with another chunk. To tell, every
// chunk-boundary face goes, keyed by its three global node ids, to the rank the key hashes to;
// that rank pairs keys seen exactly twice and tells both sides who is across (a key seen three
// or more times is a non-manifold face and stays boundary on every side, as in
// pvr::buildFaceAdjacency, except when two of its copies lie in one chunk, which pairs them).
// Two all-to-all exchanges, each rank's volume proportional to its chunk's surface.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "parallel/mpi_session.h"
#include "renderer/mesh/plot3d_reader.h"
#include "renderer/mesh/tet_mesh.h"
#include "renderer/mesh/vtk_legacy_reader.h"

namespace par {

struct LocalChunk {
  pvr::CellId first_cell = 0;           // global id of local cell 0 (chunks are contiguous)
  pvr::TetMesh mesh;                    // local nodes and cells, adjacency inside the chunk
  std::vector<pvr::NodeId> global_nodes;  // local node -> global node, increasing
  std::vector<std::uint8_t> inverted;   // pvr::invertedCells of the whole mesh, per local cell (empty: none)
};

// Collective. Rank 0 passes the whole mesh (with adjacency, which it uses for the inverted-cell
// flags only), the others nullptr. Throws std::invalid_argument when the mesh has fewer cells than ranks.
LocalChunk scatterChunks(MPI_Comm comm, const pvr::TetMesh* mesh);

// Collective, instead of scatterChunks where the format lets every rank read its own part (PLOT3D):
// rank p reads the cells [p·N/K, (p+1)·N/K) and the node planes they touch, so no rank holds the
// whole mesh. The same chunk as scatterChunks would give, except `inverted`, which needs the faces
// across chunks: chunkInvertedCells. Throws the reader's MeshError (the energy check on rank 0 only,
// since it is about the whole grid) and std::invalid_argument when the mesh has fewer cells than ranks.
LocalChunk readChunk(MPI_Comm comm, const pvr::Plot3dPair& pair);
// The same for a binary legacy VTK file: rank p reads the file's cells [p·M/K, (p+1)·M/K) (M file
// cells, each split into tets as the whole-file reader splits it) and the points they use;
// first_cell counts the tets of the ranks before. Throws the reader's MeshError, and (rank 0)
// std::invalid_argument when the file has fewer cells than ranks or a rank's share holds no
// volume cell.
LocalChunk readChunk(MPI_Comm comm, const pvr::VtkLegacyParts& parts);

// A face of a local cell whose neighbour lives in another chunk.
struct CutFace {
  pvr::CellId cell = pvr::kNoCell;  // local
  std::int32_t face = 0;
  Rank rank = 0;                     // the neighbour's chunk
  pvr::CellId other_cell = pvr::kNoCell;  // local in that chunk
  std::int32_t other_face = 0;
};

// Collective: the cross-chunk faces of this rank's chunk, sorted by (cell, face).
std::vector<CutFace> matchChunkFaces(MPI_Comm comm, const LocalChunk& chunk);

// Collective: pvr::invertedCells of the whole mesh, for this chunk's cells. Its rounds run across
// chunks: the neighbour across a cut face sends its listing of the face (global node ids) once and
// its decision every round; the rounds end when no rank decided a cell (an allreduce).
std::vector<std::uint8_t> chunkInvertedCells(MPI_Comm comm, const LocalChunk& chunk, const std::vector<CutFace>& cuts);

// Helpers for the other exchanges of the setup: every rank sends `send[r]` to rank r (any
// trivially copyable T) and gets what each rank sent it, concatenated in rank order.
template <typename T>
std::vector<T> exchangeAll(MPI_Comm comm, const std::vector<std::vector<T>>& send);

}  // namespace par

#include "parallel/chunk_exchange_impl.h"
