// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The view-independent phase of the pipeline (remap_pipeline.h, "Once"): chunks, faces across
// chunks, clusters per chunk with their global ids, the static distribution, one move per cluster.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "parallel/chunk_exchange.h"
#include "parallel/remap_pipeline.h"
#include "remap/chunks.h"
#include "renderer/visibility.h"

namespace par {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What a rank tells the rank across a cut face about its own side.
struct CutReply {
  pvr::CellId cell;  // the receiver's local cell
  std::int32_t face;
  remap::ClusterId cluster;  // the sender's side
  std::int32_t index;
  std::int32_t face_there;
};

// One cluster's sizes, for everyone.
struct ClusterSizes {
  remap::ClusterId id;
  remap::Rank chunk;
  std::int64_t nodes, cells, bytes;
  double face_area_sum;
};

}  // namespace

void RemapPipeline::joinRanks() {
  MPI_Comm_rank(_comm, &_rank);
  MPI_Comm_size(_comm, &_size);
  if (_options.scheme == remap::WorkloadScheme::kExact)
    throw std::invalid_argument("the exact work-load scheme needs a full render per frame: use it with --simulate");
}

RemapPipeline::RemapPipeline(MPI_Comm comm, const pvr::TetMesh* mesh, const PipelineOptions& options)
    : _comm(comm), _options(options) {
  const auto start = std::chrono::steady_clock::now();
  joinRanks();

  // ---- the whole mesh's bounds and value range, which the camera and the colours use ----
  double header[8] = {};
  if (_rank == 0) {
    if (mesh == nullptr || !mesh->hasAdjacency() || mesh->numCells() == 0)
      throw std::invalid_argument("RemapPipeline: rank 0 needs a non-empty mesh with face adjacency");
    const pvr::Bounds& b = mesh->bounds();
    const double h[8] = {b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z, mesh->valueRange().min, mesh->valueRange().max};
    std::copy(h, h + 8, header);
  }
  MPI_Bcast(header, 8, MPI_DOUBLE, 0, comm);
  _bounds.lo = {header[0], header[1], header[2]};
  _bounds.hi = {header[3], header[4], header[5]};
  _value_range = _options.range.value_or(pvr::ValueRange{header[6], header[7]});

  // Transparent cells leave before the chunks do, so that the chunks are those `pvr --simulate`
  // makes of the visible cells (the same clusters, the same TVoC).
  std::optional<pvr::SubMesh> visible_part;
  std::int64_t total_cells = 0;
  if (_rank == 0) {
    total_cells = mesh->numCells();
    if (_options.visible_under)
      visible_part = pvr::visiblePart(*mesh, *_options.visible_under, _value_range, static_cast<size_t>(_size));
    if (visible_part) mesh = &visible_part->mesh;
  }
  MPI_Bcast(&total_cells, 1, MPI_INT64_T, 0, comm);
  LocalChunk chunk = scatterChunks(comm, mesh);
  std::vector<CutFace> cuts = matchChunkFaces(comm, chunk);
  setUp(std::move(chunk), std::move(cuts));
  _total_cells = total_cells;
  _t_setup = secondsSince(start);
}

RemapPipeline::RemapPipeline(MPI_Comm comm, const pvr::Plot3dPair& pair, const PipelineOptions& options)
    : _comm(comm), _options(options) {
  const auto start = std::chrono::steady_clock::now();
  joinRanks();
  LocalChunk chunk = readChunk(comm, pair);
  // ---- bounds and value range over the chunks: every node of a PLOT3D grid is in some cell ----
  const pvr::Bounds bounds = chunk.mesh.bounds();
  const pvr::ValueRange range = chunk.mesh.valueRange();
  setUpRead(std::move(chunk), bounds, range);
  _t_setup = secondsSince(start);
}

RemapPipeline::RemapPipeline(MPI_Comm comm, const pvr::VtkLegacyParts& parts, const PipelineOptions& options)
    : _comm(comm), _options(options) {
  const auto start = std::chrono::steady_clock::now();
  joinRanks();
  LocalChunk chunk = readChunk(comm, parts);
  // ---- bounds and value range over every point (a VTK file may have points no cell uses, and
  // the whole-file reader's mesh counts them), a slice per rank ----
  const std::int64_t points = parts.numPoints();
  const pvr::VtkLegacyParts::Points slice = parts.readPoints(points * _rank / _size, points * (_rank + 1) / _size);
  setUpRead(std::move(chunk), slice.bounds, slice.range);
  _t_setup = secondsSince(start);
}

void RemapPipeline::setUpRead(LocalChunk chunk, const pvr::Bounds& bounds, const pvr::ValueRange& range) {
  std::vector<CutFace> cuts = matchChunkFaces(_comm, chunk);
  chunk.inverted = chunkInvertedCells(_comm, chunk, cuts);
  double lo[4] = {bounds.lo.x, bounds.lo.y, bounds.lo.z, range.min};
  double hi[4] = {bounds.hi.x, bounds.hi.y, bounds.hi.z, range.max};
  MPI_Allreduce(MPI_IN_PLACE, lo, 4, MPI_DOUBLE, MPI_MIN, _comm);
  MPI_Allreduce(MPI_IN_PLACE, hi, 4, MPI_DOUBLE, MPI_MAX, _comm);
  _bounds.lo = {lo[0], lo[1], lo[2]};
  _bounds.hi = {hi[0], hi[1], hi[2]};
  _value_range = _options.range.value_or(pvr::ValueRange{lo[3], hi[3]});
  setUp(std::move(chunk), std::move(cuts));
}

void RemapPipeline::setUp(LocalChunk chunk, std::vector<CutFace> cuts) {
  _scalar_name = chunk.mesh.scalarName();
  // ---- cells the transfer function makes fully transparent leave here: nothing walks them,
  // nothing clusters or migrates them (unless no cell anywhere is visible: then nothing changes) ----
  {
    std::vector<pvr::CellId> visible;
    if (_options.visible_under) visible = pvr::visibleCells(chunk.mesh, *_options.visible_under, _value_range);
    std::int64_t counts[2] = {_options.visible_under ? static_cast<std::int64_t>(visible.size()) : chunk.mesh.numCells(),
                              chunk.mesh.numCells()};
    MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_INT64_T, MPI_SUM, _comm);
    _visible_cells = counts[0] > 0 ? counts[0] : counts[1];
    _total_cells = counts[1];
    if (counts[0] > 0 && counts[0] < counts[1]) {
      pvr::SubMesh part = pvr::extractSubMesh(chunk.mesh, visible);
      LocalChunk reduced;
      reduced.first_cell = chunk.first_cell;
      reduced.mesh = std::move(part.mesh);
      reduced.global_nodes.reserve(part.global_nodes.size());
      for (pvr::NodeId n : part.global_nodes) reduced.global_nodes.push_back(chunk.global_nodes[n]);
      chunk = std::move(reduced);
      cuts = matchChunkFaces(_comm, chunk);
      chunk.inverted = chunkInvertedCells(_comm, chunk, cuts);
    }
  }

  // ---- each chunk clustered locally ----
  const remap::Clustering local = chunk.mesh.numCells() > 0
                                      ? remap::buildClusters(chunk.mesh, remap::Chunks(chunk.mesh.numCells(), 1), _options.clusters)
                                      : remap::Clustering{};

  // Global cluster ids as remap::buildClusters numbers them over the whole mesh: the METIS
  // clusters chunk by chunk, then the gathered components' clusters in chunk order.
  const int mine[2] = {local.numClusters() - local.gathered_clusters, local.gathered_clusters};
  std::vector<int> counts(2 * _size);
  MPI_Allgather(mine, 2, MPI_INT, counts.data(), 2, MPI_INT, _comm);
  remap::ClusterId metis_before = 0, metis_total = 0, gathered_before = 0, gathered_total = 0;
  for (int r = 0; r < _size; ++r) {
    if (r < _rank) metis_before += counts[2 * r], gathered_before += counts[2 * r + 1];
    metis_total += counts[2 * r];
    gathered_total += counts[2 * r + 1];
  }
  const remap::ClusterId n = metis_total + gathered_total;
  std::vector<remap::ClusterId> ids(local.clusters.size());
  for (remap::ClusterId k = 0; k < local.numClusters(); ++k)
    ids[k] = k < mine[0] ? metis_before + k : metis_total + gathered_before + (k - mine[0]);

  // Across every cut face, the cluster and index of the cell on the other side.
  std::vector<std::int32_t> index_in_cluster(static_cast<size_t>(chunk.mesh.numCells()), -1);
  for (const remap::Cluster& cl : local.clusters)
    for (size_t i = 0; i < cl.cells.size(); ++i) index_in_cluster[cl.cells[i]] = static_cast<std::int32_t>(i);
  std::vector<std::vector<CutReply>> tell(_size);
  for (const CutFace& cut : cuts)
    tell[cut.rank].push_back({cut.other_cell, cut.other_face, ids[local.cluster_of_cell[cut.cell]],
                              index_in_cluster[cut.cell], cut.face});
  std::vector<NeighborRef> outside(static_cast<size_t>(chunk.mesh.numCells()) * 4);
  for (const CutReply& r : exchangeAll(_comm, tell)) {
    if (r.cell < 0 || r.cell >= chunk.mesh.numCells() || r.face < 0 || r.face > 3)
      throw std::runtime_error("chunk faces: a neighbour named a cell this chunk does not have");
    outside[static_cast<size_t>(r.cell) * 4 + r.face] = {r.cluster, r.index, static_cast<std::uint8_t>(r.face_there)};
  }
  std::vector<PackedCluster> packets = packChunkClusters(chunk.mesh, local, ids, chunk.inverted, outside);

  // ---- every cluster's sizes to everyone, then the static distribution, the same on every rank ----
  std::vector<ClusterSizes> sizes;
  for (remap::ClusterId k = 0; k < local.numClusters(); ++k) {
    const remap::Cluster& cl = local.clusters[k];
    sizes.push_back({ids[k], _rank, cl.nodes, static_cast<std::int64_t>(cl.cells.size()), cl.bytes, cl.face_area_sum});
  }
  std::vector<std::vector<ClusterSizes>> to_all(_size, sizes);
  _clustering.clusters.resize(n);
  remap::ClusterId seen = 0;
  for (const ClusterSizes& z : exchangeAll(_comm, to_all)) {
    if (z.id < 0 || z.id >= n) throw std::runtime_error("clustering: a cluster id outside the numbering");
    remap::Cluster& cl = _clustering.clusters[z.id];
    cl.chunk = z.chunk;
    cl.nodes = z.nodes;
    cl.bytes = z.bytes;
    cl.face_area_sum = z.face_area_sum;
    ++seen;
  }
  if (seen != n) throw std::runtime_error("clustering: " + std::to_string(seen) + " cluster sizes for " + std::to_string(n) + " clusters");
  const remap::ReplicaPolicy policy{_options.keep_replicas, _options.replica_frames,
                                    sharing() ? std::max(0, _options.share_history) : 0, _options.release_owned};
  _window.emplace(remap::distributeClusters(_clustering, _size, _options.distribution), policy);
  const std::vector<remap::Rank>& owner = _window->owners();  // each cluster's static owner

  // ---- each cluster to its owner, once ----
  std::vector<std::vector<std::byte>> moving(_size);
  for (PackedCluster& p : packets) {
    if (owner[p.id] == _rank) {
      _own.push_back(std::move(p));
    } else {
      appendPacket(moving[owner[p.id]], p);
    }
  }
  const std::vector<std::byte> arrived = exchangeAll(_comm, moving);
  for (size_t offset = 0; offset < arrived.size();) _own.push_back(readPacket(arrived, offset));
  std::sort(_own.begin(), _own.end(), [](const PackedCluster& a, const PackedCluster& b) { return a.id < b.id; });
  _own_folds.clear();
  _own_inverted.clear();
  for (const PackedCluster& p : _own) {
    _own_folds.push_back(p.foldFaces());
    _own_inverted.push_back(p.invertedFlags());
  }
  remap::ClusterId expected = 0;
  for (remap::ClusterId c = 0; c < n; ++c) expected += owner[c] == _rank;
  if (static_cast<remap::ClusterId>(_own.size()) != expected)
    throw std::runtime_error("cluster distribution: rank " + std::to_string(_rank) + " holds " +
                             std::to_string(_own.size()) + " clusters, expected " + std::to_string(expected));
}

}  // namespace par
