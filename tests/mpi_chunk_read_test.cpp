// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Every rank reading its own chunk of a PLOT3D pair (par::readChunk) gives the chunk rank 0 would
// have sent from the whole mesh (par::scatterChunks): the same global nodes, positions, values,
// cells and inverted-cell flags, the flags voted across chunk boundaries. And the pipeline built
// that way renders the sequential image bit for bit. The grid of the test is left-handed with a
// collapsed layer, so TetMesh flips every solid tet but cannot orient the flat ones, which the
// vote then marks as inverted (the case par::chunkInvertedCells exists for).
#include <doctest/doctest.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "parallel/chunk_exchange.h"
#include "parallel/remap_pipeline.h"
#include "renderer/mesh/mesh_io.h"
#include "renderer/mesh/plot3d_reader.h"
#include "renderer/render.h"
#include "renderer/traversal.h"
#include "renderer/mesh/vtk_legacy_reader.h"
#include "mpi_test_util.h"
#include "renderer_test_util.h"

namespace {

using pvr::test::worldRank;

// A PLOT3D pair written by rank 0 into a folder every rank reads; removed after the last rank is done.
class SharedPair {
 public:
  SharedPair() {
    std::string folder;
    if (worldRank() == 0) {
      _dir.emplace();
      writeGrid();
      folder = _dir->file("").string();
    }
    int size = static_cast<int>(folder.size());
    MPI_Bcast(&size, 1, MPI_INT, 0, MPI_COMM_WORLD);
    folder.resize(static_cast<size_t>(size));
    MPI_Bcast(folder.data(), size, MPI_CHAR, 0, MPI_COMM_WORLD);
    xyz = std::filesystem::path(folder) / "gridxyz.bin";
    q = std::filesystem::path(folder) / "gridq.bin";
  }
  ~SharedPair() { MPI_Barrier(MPI_COMM_WORLD); }
  SharedPair(const SharedPair&) = delete;
  SharedPair& operator=(const SharedPair&) = delete;

  std::filesystem::path xyz, q;

 private:
  static constexpr int kNi = 6, kNj = 5, kNk = 7;
  void writeGrid() const {
    auto point = [](int i, int j, int k) {
      // z runs downwards: a left-handed grid. Planes k = 3 and 4 coincide, so the hexes between
      // them are flat, and so are their tets.
      const double depth = k <= 3 ? k : k - 1.0;
      const double shift = k == 4 ? 0.3 : 0.0;
      return pvr::Vec3{i + 0.15 * j + shift, 1.1 * j + 0.05 * i * i, -0.8 * depth};
    };
    pvr::test::Bytes xyz_bytes;
    xyz_bytes.put<std::int32_t>(kNi).put<std::int32_t>(kNj).put<std::int32_t>(kNk);
    for (int axis = 0; axis < 3; ++axis)
      for (int k = 0; k < kNk; ++k)
        for (int j = 0; j < kNj; ++j)
          for (int i = 0; i < kNi; ++i) xyz_bytes.put<float>(static_cast<float>(point(i, j, k)[axis]));
    pvr::test::Bytes q_bytes;
    q_bytes.put<std::int32_t>(kNi).put<std::int32_t>(kNj).put<std::int32_t>(kNk);
    q_bytes.put<float>(0.5f).put<float>(0.0f).put<float>(1e6f).put<float>(1.0f);
    const int n = kNi * kNj * kNk;
    for (int var = 0; var < 5; ++var)
      for (int p = 0; p < n; ++p) q_bytes.put<float>(static_cast<float>(var == 0 ? 0.2 + 0.8 * ((p * 37) % n) / n : 0.1 * var));
    pvr::test::writeFile(_dir->file("gridxyz.bin"), xyz_bytes.data);
    pvr::test::writeFile(_dir->file("gridq.bin"), q_bytes.data);
  }
  std::optional<pvr::test::TempDir> _dir;
};

// The chunk a rank reads equals the one scatterChunks gives, node for node and cell for cell.
void checkSameChunk(const par::LocalChunk& read, const par::LocalChunk& sent) {
  CHECK(read.first_cell == sent.first_cell);
  REQUIRE(read.global_nodes == sent.global_nodes);
  REQUIRE(read.mesh.numCells() == sent.mesh.numCells());
  int wrong = 0;
  for (pvr::NodeId n = 0; n < read.mesh.numNodes(); ++n) {
    wrong += std::memcmp(&read.mesh.position(n), &sent.mesh.position(n), sizeof(pvr::Vec3)) != 0;
    wrong += read.mesh.value(n) != sent.mesh.value(n);
  }
  for (pvr::CellId c = 0; c < read.mesh.numCells(); ++c) wrong += read.mesh.cellNodes(c) != sent.mesh.cellNodes(c);
  CHECK(wrong == 0);
  auto flags = [](const par::LocalChunk& chunk) {
    return chunk.inverted.empty() ? std::vector<std::uint8_t>(static_cast<size_t>(chunk.mesh.numCells()), 0) : chunk.inverted;
  };
  CHECK(flags(read) == flags(sent));
}

template <class Parts>
par::LocalChunk readWithFlags(const Parts& pair) {
  par::LocalChunk chunk = par::readChunk(MPI_COMM_WORLD, pair);
  chunk.inverted = par::chunkInvertedCells(MPI_COMM_WORLD, chunk, par::matchChunkFaces(MPI_COMM_WORLD, chunk));
  return chunk;
}

}  // namespace

TEST_CASE("Each rank reading its own PLOT3D chunk gets the chunk rank 0 would have sent") {
  const SharedPair files;
  const pvr::Plot3dPair pair(files.xyz, files.q);
  const pvr::TetMesh whole = pvr::readPlot3d(files.xyz, files.q);
  const std::vector<std::uint8_t> inverted = pvr::invertedCells(whole);
  REQUIRE(!inverted.empty());  // the collapsed layer must give the vote something to do
  checkSameChunk(readWithFlags(pair), par::scatterChunks(MPI_COMM_WORLD, worldRank() == 0 ? &whole : nullptr));
}

TEST_CASE("The pipeline over PLOT3D chunks read by every rank renders the sequential image") {
  const SharedPair files;
  const pvr::Plot3dPair pair(files.xyz, files.q);
  const pvr::TetMesh whole = pvr::readPlot3d(files.xyz, files.q);
  const pvr::TransferFunction tf = pvr::TransferFunction::load("default");
  // Sharing as by default, and with every shared pixel left to a helper, with the footprints
  // grown by a pixel (default) and not at all. Rays enter this grid through flat cells of the
  // collapsed layer, which only the inverted-cell vote orients: footprints that misjudged their
  // faces left such rays to helpers lacking the cluster (remap/workload.h).
  struct Case {
    par::PipelineOptions::Sharing sharing;
    int margin;
  };
  for (const Case c : {Case{par::PipelineOptions::Sharing::kOn, 1}, Case{par::PipelineOptions::Sharing::kHelpersOnly, 1},
                       Case{par::PipelineOptions::Sharing::kHelpersOnly, 0}}) {
    CAPTURE(static_cast<int>(c.sharing));
    CAPTURE(c.margin);
    par::PipelineOptions options;
    options.clusters.clusters_per_chunk = 8;
    options.plan.target_cells = 40;
    options.sharing = c.sharing;
    options.share_margin = c.margin;
    par::RemapPipeline pipeline(MPI_COMM_WORLD, pair, options);
    CHECK(pipeline.bounds().lo.z == whole.bounds().lo.z);
    CHECK(pipeline.bounds().hi.x == whole.bounds().hi.x);
    CHECK(pipeline.valueRange().min == whole.valueRange().min);
    CHECK(pipeline.valueRange().max == whole.valueRange().max);
    pvr::RenderOptions render_options;
    const std::vector<std::uint8_t> inverted = pvr::invertedCells(whole);
    for (const pvr::ViewAngles& view : {pvr::ViewAngles{25, 15, 1.0}, pvr::ViewAngles{110, -30, 1.0}}) {
      CAPTURE(view.azimuth);
      const par::PipelineFrame frame = pipeline.frame(view, 64, 48, tf, render_options);
      if (worldRank() != 0) continue;
      const pvr::Camera camera = pvr::Camera::fitted(whole.bounds(), 64, 48, view);
      pvr::RenderOptions sequential;
      sequential.inverted = inverted;
      const pvr::RenderResult expected = pvr::render(whole, camera, tf, sequential, pvr::PixelSet::fullFrame(64, 48));
      pvr::test::checkMatchesSequential(frame, expected.image);
      CHECK(expected.stats.lost_rays == 0);
    }
  }
}

TEST_CASE("On the real PLOT3D data every rank's own chunk is the chunk rank 0 would have sent") {
  const std::filesystem::path d = pvr::test::datasetsDir();
  if (d.empty()) {
    MESSAGE("shared/datasets not found: skipping");
    return;
  }
  for (const char* set : {"bluntfin", "comb"}) {
    CAPTURE(set);
    const std::filesystem::path xyz = d / "plot3d" / (std::string(set) + "xyz.bin"), q = d / "plot3d" / (std::string(set) + "q.bin");
    const pvr::Plot3dPair pair(xyz, q);
    std::optional<pvr::TetMesh> whole;
    if (worldRank() == 0) whole = pvr::readPlot3d(xyz, q);
    checkSameChunk(readWithFlags(pair), par::scatterChunks(MPI_COMM_WORLD, whole ? &*whole : nullptr));
  }
}

TEST_CASE("On binary legacy VTK files of tets every rank's own part is the chunk rank 0 would have sent") {
  const std::filesystem::path d = pvr::test::datasetsDir();
  if (d.empty()) {
    MESSAGE("shared/datasets not found: skipping");
    return;
  }
  for (const char* file : {"tet/comb_density.vtk", "unstructured/lbracket_holes_tet.vtk"}) {
    CAPTURE(file);
    const auto parts = pvr::VtkLegacyParts::open(d / file);
    REQUIRE(parts.has_value());
    std::optional<pvr::TetMesh> whole;
    if (worldRank() == 0) whole = pvr::readMesh({d / file, "", ""});
    checkSameChunk(readWithFlags(*parts), par::scatterChunks(MPI_COMM_WORLD, whole ? &*whole : nullptr));
  }
}

TEST_CASE("The pipeline over parts of a VTK file of hexes and wedges renders the sequential image") {
  // Parts are ranges of the file's cells, each split into 6 (hexahedron) or 3 (wedge) tets, so the
  // ranks' tet counts differ from an even split of the tets and first_cell comes from a scan.
  const std::filesystem::path d = pvr::test::datasetsDir();
  if (d.empty()) {
    MESSAGE("shared/datasets not found: skipping");
    return;
  }
  const std::filesystem::path file = d / "unstructured/notch_stress_fixed.vtk";
  const auto parts = pvr::VtkLegacyParts::open(file);
  REQUIRE(parts.has_value());
  const pvr::TetMesh whole = pvr::readMesh({file, "", ""});
  const pvr::TransferFunction tf = pvr::TransferFunction::load("default");
  par::PipelineOptions options;
  options.clusters.clusters_per_chunk = 12;
  options.plan.target_cells = 60;
  par::RemapPipeline pipeline(MPI_COMM_WORLD, *parts, options);
  CHECK(pipeline.bounds().lo.y == whole.bounds().lo.y);
  CHECK(pipeline.bounds().hi.z == whole.bounds().hi.z);
  CHECK(pipeline.valueRange().min == whole.valueRange().min);
  CHECK(pipeline.valueRange().max == whole.valueRange().max);
  for (const pvr::ViewAngles& view : {pvr::ViewAngles{25, 15, 1.0}, pvr::ViewAngles{110, -30, 1.0}}) {
    CAPTURE(view.azimuth);
    const par::PipelineFrame frame = pipeline.frame(view, 64, 48, tf, pvr::RenderOptions{});
    if (worldRank() != 0) continue;
    const pvr::Camera camera = pvr::Camera::fitted(whole.bounds(), 64, 48, view);
    const pvr::RenderResult expected = pvr::render(whole, camera, tf, pvr::RenderOptions{}, pvr::PixelSet::fullFrame(64, 48));
    pvr::test::checkMatchesSequential(frame, expected.image);
    CHECK(expected.stats.rays > 300);  // of 3,072 pixels the mesh covers 410-600
  }
}
