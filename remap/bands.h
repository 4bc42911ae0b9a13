// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Horizontal bands placed to keep data where it is. A view sequence that turns about the view-up
// axis at elevation 0 (a turntable) keeps every point on its screen row, so K horizontal bands,
// one per rank, need almost the same clusters in every frame; what still moves data is where the
// cuts between the bands go. Jagged with K stripes (models.h, jagged_stripes = K) puts them where
// the load is split evenly, and so moves them with every change of the row loads. runBands keeps
// the bands' order of ranks (from that jagged solution's matching) and chooses the cuts by dynamic
// programming over the pixel rows: among all cuts whose every band's load is at most (1 + ε) of
// the mean, the ones with the least migration volume: a cluster must go to the rank of every band
// its rows meet unless that rank holds it, its rows taken as its footprint's first to last (exact
// unless a footprint skips rows).
#pragma once

#include "remap/clusters.h"
#include "remap/metrics.h"
#include "remap/models.h"
#include "remap/workload.h"

namespace remap {

// A pixel map of k horizontal bands (model kBands; t_hp includes the jagged start's matching).
// The bound is raised to the heaviest of jagged's K stripes where that is more: rows are coarse
// steps, those stripes always fit, so the bands are never less balanced than they are.
// cuts_out: the bands as jagged cuts (k + 1 rows, each stripe's columns {0, width}).
ScreenAssignment runBands(const Workload& workload, const Clustering& clustering, const ClusterRanks& holders, Rank k,
                          double epsilon, JaggedCuts* cuts_out = nullptr);

}  // namespace remap
