// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// `mpirun -np K pvr`: the remap pipeline (parallel/remap_pipeline.h) over a frame sequence, with
// the remap flags --simulate also reads (--model, --scheme, --cells, --clusters, --distribution,
// --eps) plus --portfolio and --adapt-speed. Rank 0 writes the images and region maps and prints
// the per-frame table or JSON. --serial-baseline times the sequential render of every frame on
// each rank in turn, just before the pipeline's frame, so that benchmarks compare the two under
// the same machine load, core by core.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "parallel/mpi_session.h"
#include "parallel/remap_pipeline.h"
#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/integrator.h"
#include "renderer/mesh/plot3d_reader.h"
#include "renderer/mesh/vtk_legacy_reader.h"
#include "renderer/mesh/tet_mesh.h"
#include "renderer/transfer_function.h"

namespace pipeline_command {

// What the frames look like and where they go (the sequential renderer's settings).
struct Frames {
  std::vector<pvr::ViewAngles> views;
  int width = 800, height = 800;
  pvr::IntegratorSpec integrator;
  double ert = 1.0;
  std::optional<std::string> out, regions;  // name patterns (frame_names.h)
  bool json = false;
  std::optional<pvr::ValueRange> range;  // --range; default the data's
  pvr::Background background;            // --background: what the images are written over
  // --serve PORT [--bind ADDR]: frames as a browser viewer asks for them (serve_command.h)
  // instead of `views`, with ParaView colour maps whose opacity is that of this thickness.
  std::optional<int> serve_port;
  std::string serve_bind = "127.0.0.1";
  double opacity_unit_distance = 1.0;
};

// What a frame's JSON record says about the frame besides the pipeline's figures.
struct FrameLabel {
  size_t frame = 0;
  pvr::ViewAngles view;
  int width = 0, height = 0;
  std::string integrator;
  std::string mesh_name;
  long long heap_max = -1;  // bytes; -1 unknown
};

// The per-frame figures as JSON fields without the braces: what --json prints for each frame and
// what the viewer of --serve shows.
std::string frameFields(const FrameLabel& label, const par::PipelineFrame& f, const par::PipelineOptions& o,
                        const par::RemapPipeline& pipeline);

// A file every rank reads its own chunk of: a PLOT3D pair or a binary legacy VTK file (one set).
struct OwnChunks {
  const pvr::Plot3dPair* plot3d = nullptr;
  const pvr::VtkLegacyParts* vtk = nullptr;
  bool any() const { return plot3d || vtk; }
};

// Collective. Either `chunks` on every rank (each rank reads its own chunk) or `mesh`, the mesh as
// read on rank 0 (emptied once every rank holds its clusters).
// `whole_mesh` reads the whole mesh again, on every rank; called only with --serial-baseline.
int run(const Frames& frames, const cli::Args& args, const par::MpiSession& session, pvr::TetMesh* mesh,
        OwnChunks chunks, const std::string& mesh_name, const pvr::TransferFunction& tf,
        const std::function<pvr::TetMesh()>& whole_mesh);

}  // namespace pipeline_command
