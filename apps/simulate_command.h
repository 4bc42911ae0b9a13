// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// `pvr --simulate K`: the whole remap for K virtual processors in one process (no MPI) over a view
// sequence, for each model and work-load scheme, one JSON object per frame and model (or a
// table). The flags live here so that pvr.cpp only registers and dispatches them.
#pragma once

#include "apps/cli.h"
#include "renderer/camera.h"
#include "renderer/tet_mesh.h"

namespace simulate_command {

void addFlags(cli::Parser& parser);
bool requested(const cli::Args& args);
// `view` is frame 0 (azimuth, elevation, zoom); frame f looks from azimuth AZ + f·DEG.
int run(const cli::Args& args, const pvr::TetMesh& mesh, const pvr::ViewAngles& view, int width, int height,
        bool json);

}  // namespace simulate_command
