// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// `pvr --simulate K`: the whole remap for K virtual processors in one process (no MPI) over a view
// sequence, for each model and work-load scheme, one JSON object per frame and model (or a
// table). The flags live here so that pvr.cpp only registers and dispatches them.
#pragma once

#include <optional>
#include <vector>

#include "apps/cli.h"
#include "remap/clusters.h"
#include "remap/distribution.h"
#include "remap/frame_plan.h"
#include "remap/models.h"
#include "remap/workload.h"
#include "renderer/camera.h"
#include "renderer/view_path.h"
#include "renderer/mesh/tet_mesh.h"
#include "renderer/transfer_function.h"

namespace simulate_command {

void addFlags(cli::Parser& parser);

// The remap knobs --simulate and the MPI pipeline share: --model, --scheme, --cells, --clusters,
// --distribution, --eps, --jagged-stripes, --no-two-phase-start. Throws cli::UsageError naming the flag.
struct RemapFlags {
  std::vector<remap::Model> models;
  std::vector<remap::WorkloadScheme> schemes;
  remap::PlanOptions plan;  // its model: the first of `models`
  remap::ClusterOptions clusters;
  remap::Distribution distribution = remap::Distribution::kSca;
  bool keep_replicas = true;  // --drop-replicas turns it off
  int replica_frames = 1;     // --replica-frames
  bool release_owned = false; // --release-owned
};
// default_threads: of the partitioner (--threads), when the flag is absent; k: the number of
// processors, which --jagged-stripes must divide.
RemapFlags remapFlags(const cli::Args& args, const std::string& default_models, int default_threads, remap::Rank k);
bool requested(const cli::Args& args);
// --path (turntable by default); throws cli::UsageError naming the flag.
pvr::ViewPath viewPathFlag(const cli::Args& args);
// `view` is frame 0 (azimuth, elevation, zoom); frame f looks from azimuth AZ + f·DEG.
// regions: a PNG name pattern with one integer field for the frame (or empty); each frame and
// model gets PATTERN(frame) with "_MODEL" before the extension.
// tf: the cells it makes fully transparent are left out, as the renderer leaves them (null: none).
int run(const cli::Args& args, const pvr::TetMesh& mesh, const pvr::ViewAngles& view, int width, int height,
        bool json, const std::string& regions = {}, const pvr::TransferFunction* tf = nullptr,
        std::optional<pvr::ValueRange> range = {});

}  // namespace simulate_command
