// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The remap pipeline under mpiexec with 1 to 4 ranks: for every model and static distribution
// each frame is bit for bit the sequential image, the bytes migrated are the bytes the model
// predicted, no rank lacks a cell it needs, and an unchanged view is not remapped. Also, without
// MPI traffic: clusters packed, sent through a byte buffer and glued back render the sequential
// image, and a volume lacking a cluster its rays cross reports the missing cells.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

#include "parallel/cluster_packet.h"
#include "parallel/local_volume.h"
#include "parallel/remap_pipeline.h"
#include "parallel/chunk_exchange.h"
#include "remap/chunks.h"
#include "remap/simulate.h"
#include "renderer/generators.h"
#include "renderer/render.h"
#include "renderer/traversal.h"
#include "renderer/visibility.h"
#include "mpi_test_util.h"

namespace {

using pvr::test::worldRank;

pvr::Image sequentialImage(const pvr::TetMesh& mesh, const pvr::ViewAngles& view, int width, int height,
                           const pvr::TransferFunction& tf) {
  const pvr::Camera camera = pvr::Camera::fitted(mesh.bounds(), width, height, view);
  return pvr::render(mesh, camera, tf, pvr::RenderOptions{}, pvr::PixelSet::fullFrame(width, height)).image;
}

// Three frames of 40°, 100x90, about 80 screen cells, 25 clusters a chunk: what the pipeline
// tests compare with the one-process simulation.
remap::SimulationOptions smallSimulation(int k, bool keep_replicas, std::vector<remap::Model> models) {
  remap::SimulationOptions sim;
  sim.k = k;
  sim.keep_replicas = keep_replicas;
  sim.frames = 3;
  sim.rotate_deg = 40.0;
  sim.view = {20, 10, 1.0};
  sim.width = 100;
  sim.height = 90;
  sim.models = std::move(models);
  sim.true_load = false;
  sim.clusters.clusters_per_chunk = 25;
  sim.plan.target_cells = 80;
  return sim;
}

// Transparent below 45% of the range: most of the default scene.
pvr::TransferFunction hidingTf() {
  return pvr::TransferFunction({{0.0, 0, 0, 1, 0.0}, {0.45, 0, 0, 1, 0.0}, {0.6, 0, 1, 0, 2.0}, {1.0, 1, 0, 0, 8.0}});
}

}  // namespace

TEST_CASE("Clusters packed, sent as bytes and glued back render the sequential image") {
  const pvr::TetMesh mesh = pvr::makeDefaultScene();
  const pvr::TransferFunction tf = pvr::TransferFunction::load("scene");
  remap::ClusterOptions options;
  options.clusters_per_chunk = 12;
  const remap::Clustering clustering = remap::buildClusters(mesh, remap::Chunks(mesh.numCells(), 3), options);
  const std::vector<par::PackedCluster> packed = par::packClusters(mesh, clustering);
  REQUIRE(packed.size() == clustering.clusters.size());

  std::vector<std::byte> wire;
  std::int64_t bytes = 0, expected = 0;
  for (const par::PackedCluster& p : packed) {
    bytes += par::appendPacket(wire, p) - par::kPacketHeaderBytes;
    expected += clustering.clusters[p.id].bytes;
  }
  CHECK(bytes == expected);  // what travels is what the model charges
  std::vector<par::PackedCluster> received;
  for (size_t offset = 0; offset < wire.size();) received.push_back(par::readPacket(wire, offset));
  REQUIRE(received.size() == packed.size());

  std::vector<const par::PackedCluster*> all;
  for (const auto& p : received) all.push_back(&p);
  const par::LocalVolume volume = par::assembleVolume(all, clustering.numClusters(), mesh.scalarName());
  CHECK(volume.mesh.numCells() == mesh.numCells());
  CHECK(std::count(volume.cut_faces.begin(), volume.cut_faces.end(), 0) == static_cast<std::ptrdiff_t>(volume.cut_faces.size()));
  // The volume takes its cells as oriented (TetMesh::CheckedCells): they must come so.
  pvr::CellId negative = 0;
  for (pvr::CellId c = 0; c < volume.mesh.numCells(); ++c) negative += volume.mesh.signedVolume(c) < 0.0;
  CHECK(negative == 0);

  const int width = 90, height = 70;
  const pvr::ViewAngles view{25, 15, 1.0};
  const pvr::Camera camera = pvr::Camera::fitted(mesh.bounds(), width, height, view);
  pvr::RenderOptions ro;
  ro.range = mesh.valueRange();
  ro.inverted = std::span<const std::uint8_t>(volume.inverted);
  ro.cut_faces = volume.cut_faces;
  const pvr::RenderResult glued = pvr::render(volume.mesh, camera, tf, ro, pvr::PixelSet::fullFrame(width, height));
  CHECK(pvr::test::sameBits(glued.image, sequentialImage(mesh, view, width, height, tf)));
  CHECK(glued.cut_crossings.empty());

  // Without the clusters of chunk 1, rays that cross them report the cells they lacked.
  std::vector<const par::PackedCluster*> some;
  for (const auto& p : received)
    if (clustering.clusters[p.id].chunk != 1) some.push_back(&p);
  const par::LocalVolume partial = par::assembleVolume(some, clustering.numClusters(), mesh.scalarName());
  ro.inverted = std::span<const std::uint8_t>(partial.inverted);
  ro.cut_faces = partial.cut_faces;
  const pvr::RenderResult holed = pvr::render(partial.mesh, camera, tf, ro, pvr::PixelSet::fullFrame(width, height));
  CHECK(par::missingCells(partial, holed.cut_crossings) > 0);
}

TEST_CASE("A corrupted cluster packet is rejected, not read past its end") {
  const pvr::TetMesh mesh = pvr::makeDefaultScene();
  remap::ClusterOptions options;
  options.clusters_per_chunk = 4;
  const remap::Clustering clustering = remap::buildClusters(mesh, remap::Chunks(mesh.numCells(), 1), options);
  const auto packed = par::packClusters(mesh, clustering);
  std::vector<std::byte> wire;
  par::appendPacket(wire, packed.front());
  std::vector<std::byte> cut(wire.begin(), wire.end() - 1);
  size_t offset = 0;
  CHECK_THROWS_AS(par::readPacket(cut, offset), std::runtime_error);
  std::vector<std::byte> bad = wire;
  const std::int32_t huge = 1 << 30;
  std::memcpy(bad.data() + 4, &huge, sizeof huge);  // node count
  offset = 0;
  CHECK_THROWS_AS(par::readPacket(bad, offset), std::runtime_error);
}

TEST_CASE("Every model and distribution renders each frame bit for bit, migrating exactly the predicted bytes") {
  const pvr::TetMesh mesh = pvr::makeDefaultScene();
  const pvr::TransferFunction tf = pvr::TransferFunction::load("scene");
  const int width = 96, height = 80;
  // The third view repeats the second: no remap, nothing moves, the same image.
  const std::vector<pvr::ViewAngles> views = {{30, 20, 1.0}, {75, 20, 1.0}, {75, 20, 1.0}};
  std::vector<pvr::Image> expected;
  if (worldRank() == 0)
    for (const auto& v : views) expected.push_back(sequentialImage(mesh, v, width, height, tf));
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  struct Case {
    remap::Model model;
    remap::Distribution distribution;
    bool portfolio;
    bool adapt_speed = false;
    bool keep_replicas = true;
  };
  const std::vector<Case> cases = {{remap::Model::kHp1, remap::Distribution::kSca, false},
                                   {remap::Model::kHp1, remap::Distribution::kNca, false},
                                   {remap::Model::kHp2, remap::Distribution::kSca, false},
                                   {remap::Model::kHp2, remap::Distribution::kNca, false},
                                   {remap::Model::kJagged, remap::Distribution::kSca, false},
                                   {remap::Model::kJagged, remap::Distribution::kNca, false},
                                   {remap::Model::kHp1, remap::Distribution::kSca, true},
                                   {remap::Model::kHp1, remap::Distribution::kSca, false, true},
                                   {remap::Model::kHp1, remap::Distribution::kSca, false, false, false},
                                   {remap::Model::kJagged, remap::Distribution::kNca, false, false, false}};
  for (const Case& c : cases) {
    CAPTURE(remap::modelName(c.model));
    CAPTURE(remap::distributionName(c.distribution));
    CAPTURE(c.portfolio);
    CAPTURE(c.adapt_speed);
    CAPTURE(c.keep_replicas);
    par::PipelineOptions options;
    options.keep_replicas = c.keep_replicas;
    options.plan.model = c.model;
    options.distribution = c.distribution;
    options.portfolio = c.portfolio;
    options.adapt_speed = c.adapt_speed;
    options.clusters.clusters_per_chunk = 30;
    options.plan.target_cells = 60;
    par::RemapPipeline pipeline(MPI_COMM_WORLD, worldRank() == 0 ? &mesh : nullptr, options);
    for (size_t f = 0; f < views.size(); ++f) {
      CAPTURE(f);
      const par::PipelineFrame frame = pipeline.frame(views[f], width, height, tf, pvr::RenderOptions{});
      if (worldRank() != 0) continue;
      pvr::test::checkMatchesSequential(frame, expected[f]);
      CHECK(frame.remapped == (size > 1 && f < 2));
      if (f == 2) CHECK(frame.migrated_bytes == 0);
      if (c.adapt_speed && size > 1 && f == 1) CHECK(frame.speeds.size() == static_cast<size_t>(size));  // frame 0 measured them
      if (size > 1 && f < 2) {
        // A balanced split, not everything on one rank (with adapt_speed the split follows the
        // measured speeds, which oversubscribed ranks make unequal on purpose).
        if (!c.adapt_speed) CHECK(frame.li_true < 0.5);
        if (c.model == remap::Model::kHp1) CHECK(frame.km1 == frame.tvoc_bytes);  // one-phase: km1 is the volume
      }
    }
  }
}

TEST_CASE("A mesh that folds over itself renders bit for bit when glued from clusters and chunks") {
  // A box whose middle node is pushed up through the layer above it: the cells there overlap and
  // faces between them are fold faces, some inside a cluster, some between clusters, and (with
  // two or more ranks) some between chunks, which the packer cannot decide alone.
  const pvr::TetMesh raw = pvr::makeBoxMesh(pvr::BoxMeshOptions{});
  std::vector<pvr::Vec3> positions(raw.positions().begin(), raw.positions().end());
  std::vector<double> values(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    pvr::Vec3& q = positions[i];
    if (std::fabs(q.x - 0.5) < 1e-9 && std::fabs(q.y - 0.5) < 1e-9 && std::fabs(q.z - 0.5) < 1e-9) q.z = 0.9;
    values[i] = q.x + 2.0 * q.y + 3.0 * q.z;
  }
  pvr::TetMesh mesh(positions, {raw.cells().begin(), raw.cells().end()}, values, "s");
  pvr::buildFaceAdjacency(mesh);
  REQUIRE(!mesh.foldFaces().empty());
  const pvr::TransferFunction tf({{0.0, 0, 0, 1, 2.0}, {0.5, 0, 1, 0, 4.0}, {1.0, 1, 0, 0, 6.0}});

  // Glued in one process from every cluster: the same fold faces as the mesh.
  remap::ClusterOptions cluster_options;
  cluster_options.clusters_per_chunk = 9;
  const remap::Clustering clustering = remap::buildClusters(mesh, remap::Chunks(mesh.numCells(), 2), cluster_options);
  const std::vector<par::PackedCluster> packed = par::packClusters(mesh, clustering);
  std::vector<const par::PackedCluster*> all;
  for (const auto& p : packed) all.push_back(&p);
  const par::LocalVolume volume = par::assembleVolume(all, clustering.numClusters(), mesh.scalarName());
  CHECK(volume.mesh.foldFaces().size() == mesh.foldFaces().size());

  // Under the pipeline, every rank's volume glued from its own and received clusters.
  const std::vector<pvr::ViewAngles> views = {{10, 5, 1.0}, {30, 20, 1.0}, {70, 35, 1.0}};
  const int width = 48, height = 48;
  par::PipelineOptions options;
  options.clusters.clusters_per_chunk = 8;
  options.plan.target_cells = 40;
  par::RemapPipeline pipeline(MPI_COMM_WORLD, worldRank() == 0 ? &mesh : nullptr, options);
  for (const auto& view : views) {
    CAPTURE(view.azimuth);
    const par::PipelineFrame frame = pipeline.frame(view, width, height, tf, pvr::RenderOptions{});
    if (worldRank() != 0) continue;
    pvr::test::checkMatchesSequential(frame, sequentialImage(mesh, view, width, height, tf));
    CHECK(frame.totals.recast_rays > 0);
  }
}

TEST_CASE("Chunks completed across ranks know the whole mesh's neighbours") {
  const pvr::TetMesh mesh = pvr::makeDefaultScene();  // every rank builds it, to check against
  const par::LocalChunk chunk = par::scatterChunks(MPI_COMM_WORLD, worldRank() == 0 ? &mesh : nullptr);
  const std::vector<par::CutFace> cuts = par::matchChunkFaces(MPI_COMM_WORLD, chunk);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const remap::Chunks chunks(mesh.numCells(), size);
  REQUIRE(chunk.first_cell == chunks.begin(worldRank()));
  REQUIRE(chunk.mesh.numCells() == chunks.size(worldRank()));
  size_t next_cut = 0;
  int wrong = 0, cut_faces = 0;
  for (pvr::CellId c = 0; c < chunk.mesh.numCells(); ++c) {
    const pvr::CellId global = chunk.first_cell + c;
    for (int f = 0; f < 4; ++f) {
      pvr::CellId across = pvr::kNoCell;
      if (chunk.mesh.neighbor(c, f) != pvr::kNoCell) {
        across = chunk.first_cell + chunk.mesh.neighbor(c, f);
      } else if (next_cut < cuts.size() && cuts[next_cut].cell == c && cuts[next_cut].face == f) {
        across = chunks.begin(cuts[next_cut].rank) + cuts[next_cut].other_cell;
        wrong += cuts[next_cut].other_face != mesh.neighborFace(global, f);
        ++next_cut;
        ++cut_faces;
      }
      wrong += across != mesh.neighbor(global, f);
    }
  }
  CHECK(next_cut == cuts.size());
  CHECK(wrong == 0);
  if (size > 1) CHECK(cut_faces > 0);
}

TEST_CASE("The pipeline's clusters and migration volume are those of the one-process simulation, replicas kept 1 or 3 frames or dropped, owners released, hp1 from bands, auto") {
  const pvr::TetMesh mesh = pvr::makeDefaultScene();
  const pvr::TransferFunction tf = pvr::TransferFunction::load("scene");
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size == 1) return;  // no remap with one rank
  struct Case {
    bool keep;
    int replica_frames;
    bool bands;  // hp1 starts from the bands model (band_start), which runs as a model too
    bool release = false;
  };
  for (const Case c : {Case{true, 1, false}, Case{false, 1, false}, Case{true, 3, false}, Case{true, 1, true},
                       Case{true, 1, false, true}, Case{true, 2, false, true}}) {
    const bool keep = c.keep;
    CAPTURE(keep);
    CAPTURE(c.replica_frames);
    CAPTURE(c.bands);
    CAPTURE(c.release);
    std::vector<remap::Model> models{remap::Model::kHp1, c.bands ? remap::Model::kBands : remap::Model::kJagged};
    if (!c.bands && c.replica_frames == 1) models.push_back(remap::Model::kAuto);  // with replicas kept and dropped
    remap::SimulationOptions sim = smallSimulation(size, keep, models);
    sim.replica_frames = c.replica_frames;
    sim.release_owned = c.release;
    sim.plan.partition.band_start = c.bands;
    sim.plan.partition.band_epsilon = c.bands ? 0.2 : 0.0;
    const remap::SimulationSetup setup = remap::prepareSimulation(mesh, sim);
    const auto records = remap::simulate(mesh, sim, setup);
    for (remap::Model model : sim.models) {
      par::PipelineOptions options;
      options.plan.model = model;
      options.clusters = sim.clusters;
      options.plan.target_cells = sim.plan.target_cells;
      options.keep_replicas = keep;
      options.replica_frames = c.replica_frames;
      options.release_owned = c.release;
      options.plan.partition.band_start = sim.plan.partition.band_start;
      options.plan.partition.band_epsilon = sim.plan.partition.band_epsilon;
      par::RemapPipeline pipeline(MPI_COMM_WORLD, worldRank() == 0 ? &mesh : nullptr, options);
      // Clustered chunk by chunk on the ranks, the clusters are those of the whole-mesh clustering,
      // id for id, and so is the static distribution.
      const remap::Clustering& sizes = pipeline.clusterSizes();
      REQUIRE(sizes.numClusters() == setup.clustering.numClusters());
      int differ = 0;
      for (remap::ClusterId c = 0; c < sizes.numClusters(); ++c) {
        const remap::Cluster &a = sizes.clusters[c], &b = setup.clustering.clusters[c];
        differ += a.chunk != b.chunk || a.nodes != b.nodes || a.bytes != b.bytes || a.face_area_sum != b.face_area_sum;
        differ += pipeline.owners()[c] != setup.owner[c];
      }
      CHECK(differ == 0);
      for (int f = 0; f < sim.frames; ++f) {
        pvr::ViewAngles view = sim.view;
        view.azimuth += f * sim.rotate_deg;
        const par::PipelineFrame frame = pipeline.frame(view, sim.width, sim.height, tf, pvr::RenderOptions{});
        if (worldRank() != 0) continue;
        pvr::test::checkMatchesSequential(frame, sequentialImage(mesh, view, sim.width, sim.height, tf));
        // Every cluster is kept somewhere, and a rank keeps at least what the models say it holds.
        std::int64_t all_bytes = 0, kept_bytes = 0;
        for (const remap::Cluster& cl : sizes.clusters) all_bytes += cl.bytes;
        for (std::int64_t b : frame.rank_held_bytes) kept_bytes += b;
        CHECK(static_cast<int>(frame.rank_held_bytes.size()) == size);
        CHECK(kept_bytes >= all_bytes);
        for (const auto& r : records) {
          if (r.frame != f || r.model != model) continue;
          CAPTURE(remap::modelName(model));
          if (c.keep) {
            int less = 0;
            for (int rank = 0; rank < size; ++rank) less += frame.rank_held_bytes[rank] < r.held_bytes[rank];
            CHECK(less == 0);
          }
          CHECK(frame.tvoc_bytes == r.tvoc_bytes);
          CHECK(frame.screen_cells == r.screen_cells);
          CHECK(frame.li_est == doctest::Approx(r.li_est));
          CHECK(frame.chosen == r.chosen);
        }
      }
      // Released owners: clusters changed hands, the same on every rank.
      int moved = 0;
      for (remap::ClusterId cl = 0; cl < sizes.numClusters(); ++cl) moved += pipeline.owners()[cl] != setup.owner[cl];
      if (c.release) CHECK(moved > 0);
      else CHECK(moved == 0);
    }
  }
}

TEST_CASE("Cells the transfer function makes transparent are neither migrated nor rendered, and the image stays") {
  const pvr::TetMesh mesh = pvr::makeDefaultScene();
  const pvr::TransferFunction tf = hidingTf();
  const int width = 90, height = 70;
  const std::vector<pvr::ViewAngles> views = {{30, 20, 1.0}, {100, -30, 1.0}};
  std::vector<pvr::Image> expected;
  if (worldRank() == 0)
    for (const auto& v : views) expected.push_back(sequentialImage(mesh, v, width, height, tf));
  std::int64_t held[2] = {0, 0};
  for (bool drop : {false, true}) {
    CAPTURE(drop);
    par::PipelineOptions options;
    options.clusters.clusters_per_chunk = 20;
    options.plan.target_cells = 60;
    if (drop) options.visible_under = &tf;
    par::RemapPipeline pipeline(MPI_COMM_WORLD, worldRank() == 0 ? &mesh : nullptr, options);
    if (drop) CHECK(pipeline.visibleCells() < pipeline.totalCells() / 2);
    else CHECK(pipeline.visibleCells() == pipeline.totalCells());
    for (size_t f = 0; f < views.size(); ++f) {
      const par::PipelineFrame frame = pipeline.frame(views[f], width, height, tf, pvr::RenderOptions{});
      if (worldRank() != 0) continue;
      pvr::test::checkMatchesSequential(frame, expected[f]);
      for (std::int64_t cells : frame.rank_cells) held[drop] += cells;
    }
  }
  if (worldRank() == 0) CHECK(held[1] < held[0]);
}

TEST_CASE("With transparent cells left out, the pipeline migrates what the simulation of the visible cells predicts") {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size == 1) return;  // no remap with one rank
  const pvr::TetMesh mesh = pvr::makeDefaultScene();
  const pvr::TransferFunction tf = hidingTf();
  const std::optional<pvr::SubMesh> part = pvr::visiblePart(mesh, tf, mesh.valueRange());
  REQUIRE(part.has_value());
  remap::SimulationOptions sim = smallSimulation(size, true, {remap::Model::kHp1});
  sim.camera_bounds = mesh.bounds();  // the whole mesh's box, as the renderer keeps it
  const auto records = remap::simulate(part->mesh, sim);
  par::PipelineOptions options;
  options.clusters = sim.clusters;
  options.plan.target_cells = sim.plan.target_cells;
  options.visible_under = &tf;
  par::RemapPipeline pipeline(MPI_COMM_WORLD, worldRank() == 0 ? &mesh : nullptr, options);
  CHECK(pipeline.visibleCells() == part->mesh.numCells());
  for (int f = 0; f < sim.frames; ++f) {
    pvr::ViewAngles view = sim.view;
    view.azimuth += f * sim.rotate_deg;
    const par::PipelineFrame frame = pipeline.frame(view, sim.width, sim.height, tf, pvr::RenderOptions{});
    if (worldRank() != 0) continue;
    CAPTURE(f);
    CHECK(frame.tvoc_bytes == records[f].tvoc_bytes);
    CHECK(frame.migrated_bytes == frame.tvoc_bytes);
    CHECK(frame.screen_cells == records[f].screen_cells);
  }
}
