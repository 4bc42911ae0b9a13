// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// `mpiexec -n K pvr --serve PORT`: interactive exploration from a browser. Rank 0 serves the
// viewer page and its WebSocket (web_server.h); every view the viewer asks for is a frame of the
// remap pipeline on every rank, as in the frame loop, and rank 0 sends it back as a PNG with the
// frame's figures (the --json record) and, when asked, the ranks' regions.
//
// Per request, in the order of the code:
//  1. rank 0 waits for the viewer's latest state (viewer_state.h); requests that arrived while a
//     frame was rendering are merged into one, so the viewer never waits for a backlog;
//  2. the state goes to every rank as text (par::broadcastText; the other ranks wait without
//     spinning), and every rank makes the same transfer function, size and integrator from it;
//  3. the pipeline's frame: at half the size per axis while the viewer drags (a preview), else
//     the full --size;
//  4. rank 0 sends one binary message: the frame's JSON record with its number and the request's
//     `seq`, the image as PNG and the region map as PNG (or nothing).
// Ctrl-C (SIGINT) or SIGTERM on rank 0 ends every rank after the frame in progress; the other
// ranks ignore SIGINT, which mpiexec passes to them too, and end with rank 0.
#pragma once

#include <string>

#include "apps/pipeline_command.h"

namespace serve_command {

// Collective: returns when rank 0 was told to stop.
int serve(const pipeline_command::Frames& s, const par::PipelineOptions& o, par::RemapPipeline& pipeline,
          const par::MpiSession& session, const pvr::TransferFunction& tf, const std::string& mesh_name);

}  // namespace serve_command
