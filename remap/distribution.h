// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Static cluster → owner maps (thesis §5.2, §6.1). The owner of a cluster never changes; remapping
// only replicates clusters onto other processors for one frame.
//  * NCA (neighbour cluster assignment): a cluster stays on the processor of its chunk.
//  * SCA (scattered cluster assignment): clusters sorted by decreasing face-area sum, each given to
//    the processor with the smallest face-area sum so far among those holding fewer than
//    cap = ⌈cap_slack · clusters / K⌉ clusters (ties to the lower rank), which scatters cell sizes
//    and keeps the cluster (and so cell) counts per processor balanced.
#pragma once

#include <string>
#include <vector>

#include "remap/clusters.h"

namespace remap {

enum class Distribution { kNca, kSca };

Distribution parseDistribution(const std::string& name);  // "nca" / "sca"; throws std::invalid_argument
const char* distributionName(Distribution d);

// owner[cluster] in [0, k). For NCA, k must equal the number of chunks. cap_slack >= 1.
std::vector<Rank> distributeClusters(const Clustering& clustering, Rank k, Distribution distribution,
                                     double cap_slack = 1.0);

}  // namespace remap
