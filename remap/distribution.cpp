// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// NCA and SCA. SCA keeps the processors in a min-heap keyed by (face-area sum, rank) and skips
// full ones, so it is O(n log K).
#include "remap/distribution.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace remap {

Distribution parseDistribution(const std::string& name) {
  if (name == "nca" || name == "NCA") return Distribution::kNca;
  if (name == "sca" || name == "SCA") return Distribution::kSca;
  throw std::invalid_argument("unknown distribution '" + name + "' (expected nca or sca)");
}

const char* distributionName(Distribution d) { return d == Distribution::kNca ? "nca" : "sca"; }

std::vector<Rank> distributeClusters(const Clustering& clustering, Rank k, Distribution distribution,
                                     double cap_slack) {
  if (k < 1) throw std::invalid_argument("distributeClusters: k must be >= 1");
  const ClusterId n = clustering.numClusters();
  std::vector<Rank> owner(n, kNoRank);
  if (distribution == Distribution::kNca) {
    for (ClusterId c = 0; c < n; ++c) {
      owner[c] = clustering.clusters[c].chunk;
      if (owner[c] < 0 || owner[c] >= k)
        throw std::invalid_argument("distributeClusters: NCA needs k = number of chunks; cluster " +
                                    std::to_string(c) + " comes from chunk " + std::to_string(owner[c]));
    }
    return owner;
  }
  if (cap_slack < 1.0) throw std::invalid_argument("distributeClusters: cap_slack must be >= 1");
  const auto cap = static_cast<std::int64_t>(std::ceil(cap_slack * static_cast<double>(n) / k - 1e-9));
  std::vector<ClusterId> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](ClusterId a, ClusterId b) {
    return clustering.clusters[a].face_area_sum > clustering.clusters[b].face_area_sum;
  });
  using Entry = std::pair<double, Rank>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> lightest;
  for (Rank p = 0; p < k; ++p) lightest.push({0.0, p});
  std::vector<std::int64_t> count(k, 0);
  for (ClusterId c : order) {
    // Full processors leave the heap for good; cap · K >= n keeps it non-empty.
    while (count[lightest.top().second] >= cap) lightest.pop();
    auto [area, p] = lightest.top();
    lightest.pop();
    owner[c] = p;
    ++count[p];
    lightest.push({area + clustering.clusters[c].face_area_sum, p});
  }
  return owner;
}

}  // namespace remap
