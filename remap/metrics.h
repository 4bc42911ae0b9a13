// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// What a screen assignment costs, computed from scratch from the pixels (the reference the
// hypergraph's km1 is tested against):
//   covers(C)   = the ranks of the pixels under C's footprint (kNoRank pixels ignored)
//   holders(C)  = the ranks that hold C when the frame starts: its static owner, and with
//                 replicas kept (nextHolders) also the ranks that rendered it in the last frame
//   receivers(C) = covers(C) \ holders(C): the migration plan, where C must be sent
//   TVoC        = Σ_C bytes(C) · |receivers(C)|
//   LI          = max_p L(p) / mean_p L(p) − 1, L(p) = Σ load over the pixels of rank p
// LI is "estimated" on the scheme's load image and "true" on the renderer's intersection counts.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "remap/workload.h"

namespace remap {

// Distinct ranks per cluster, sorted: CSR.
struct ClusterRanks {
  std::vector<std::int64_t> offsets{0};
  std::vector<Rank> ranks;
  std::span<const Rank> of(ClusterId c) const {
    return {ranks.data() + offsets[c], static_cast<size_t>(offsets[c + 1] - offsets[c])};
  }
};

// pixel_rank: width × height, values in [0, k) or kNoRank.
ClusterRanks clusterCoverage(const Workload& workload, std::span<const Rank> pixel_rank, Rank k);
// One holder per cluster, its static owner.
ClusterRanks holdersFromOwners(std::span<const Rank> owner);
// Who holds each cluster after a frame that needed `coverage`, when every rank keeps the replicas
// it received for that frame and drops the older ones: owner ∪ coverage.
ClusterRanks nextHolders(std::span<const Rank> owner, const ClusterRanks& coverage);
// Per cluster the union of a's and b's ranks (both over the same clusters).
ClusterRanks mergeRanks(const ClusterRanks& a, const ClusterRanks& b);
// covers minus the holders.
ClusterRanks migrationPlan(const ClusterRanks& coverage, const ClusterRanks& holders);
std::int64_t totalVolumeOfCommunication(const ClusterRanks& plan, const Clustering& clustering);

// Σ load per rank; load on kNoRank pixels is added to *unassigned when given.
std::vector<double> rankLoads(std::span<const double> pixel_load, std::span<const Rank> pixel_rank, Rank k,
                              double* unassigned = nullptr);
std::vector<double> rankLoads(std::span<const std::uint32_t> pixel_load, std::span<const Rank> pixel_rank, Rank k,
                              double* unassigned = nullptr);
double loadImbalance(std::span<const double> loads);

}  // namespace remap
