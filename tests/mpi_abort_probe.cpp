// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Failure-propagation probe for mpi_abort_test.sh: the last rank throws while every other rank
// waits in a collective it will never leave on its own. runOnAllRanks must abort them all.
// `mid-frame`: the failure comes after a pipeline frame, with the pipeline (and its MPI window for
// pixel sharing, freed collectively) alive while the failing rank unwinds.
#include <cstring>
#include <stdexcept>

#include "parallel/mpi_session.h"
#include "parallel/remap_pipeline.h"
#include "renderer/generators.h"

int main(int argc, char** argv) {
  par::MpiSession session(&argc, &argv);
  const bool mid_frame = argc > 1 && std::strcmp(argv[1], "mid-frame") == 0;
  return par::runOnAllRanks(
      session, "mpi_abort_probe",
      [&] {
        const bool last = session.rank() == session.size() - 1;
        if (!mid_frame) {
          if (last) throw std::runtime_error("simulated failure reading mesh.vtk");
          MPI_Barrier(session.comm());
          return 0;
        }
        pvr::DefaultSceneOptions scene;
        scene.resolution = 6;
        const pvr::TetMesh mesh = pvr::makeDefaultScene(scene);
        const pvr::TransferFunction tf = pvr::TransferFunction::load("default");
        par::PipelineOptions options;
        options.clusters.clusters_per_chunk = 10;
        options.plan.target_cells = 40;
        par::RemapPipeline pipeline(session.comm(), session.isRoot() ? &mesh : nullptr, options);
        pipeline.frame({20, 10, 1.0}, 64, 48, tf, pvr::RenderOptions{});
        if (last) throw std::runtime_error("simulated failure reading mesh.vtk");
        pipeline.frame({50, 10, 1.0}, 64, 48, tf, pvr::RenderOptions{});
        return 0;
      },
      [](const std::exception&) { return 3; });
}
