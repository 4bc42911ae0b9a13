// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Coverage walks each footprint span over the run-length encoding of its row of the rank image
// (runs of equal rank), so a span costs its number of rank changes, not its pixels.
#include "remap/metrics.h"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <string>

#include "remap/load_sums.h"

namespace remap {

ClusterRanks clusterCoverage(const Workload& workload, std::span<const Rank> pixel_rank, Rank k) {
  const int width = workload.width, height = workload.height;
  if (pixel_rank.size() != static_cast<size_t>(width) * height)
    throw std::invalid_argument("clusterCoverage: rank image has " + std::to_string(pixel_rank.size()) + " pixels");
  // ---- runs per row: run r of row y covers [run_start[r], run_end[r]) with rank run_rank[r] ----
  std::vector<std::int64_t> row_first(static_cast<size_t>(height) + 1, 0);
  std::vector<int> run_end;
  std::vector<Rank> run_rank;
  for (int y = 0; y < height; ++y) {
    const Rank* row = pixel_rank.data() + static_cast<size_t>(y) * width;
    for (int x = 0; x < width; ++x) {
      if (x + 1 == width || row[x + 1] != row[x]) {
        run_end.push_back(x + 1);
        run_rank.push_back(row[x]);
      }
    }
    row_first[y + 1] = static_cast<std::int64_t>(run_end.size());
  }
  ClusterRanks out;
  const ClusterId n = static_cast<ClusterId>(workload.span_offsets.size()) - 1;
  std::vector<ClusterId> stamp(k, kNoCluster);
  for (ClusterId c = 0; c < n; ++c) {
    const size_t first = out.ranks.size();
    for (const pvr::PixelSpan& s : workload.footprint(c)) {
      auto lo = run_end.begin() + row_first[s.y], hi = run_end.begin() + row_first[s.y + 1];
      for (auto it = std::upper_bound(lo, hi, s.x0); it != hi; ++it) {
        const Rank r = run_rank[it - run_end.begin()];
        if (r != kNoRank && stamp[r] != c) {
          stamp[r] = c;
          out.ranks.push_back(r);
        }
        if (*it >= s.x1) break;
      }
    }
    std::sort(out.ranks.begin() + static_cast<std::ptrdiff_t>(first), out.ranks.end());
    out.offsets.push_back(static_cast<std::int64_t>(out.ranks.size()));
  }
  return out;
}

ClusterRanks holdersFromOwners(std::span<const Rank> owner) {
  ClusterRanks out;
  out.ranks.assign(owner.begin(), owner.end());
  out.offsets.resize(owner.size() + 1);
  for (size_t c = 0; c <= owner.size(); ++c) out.offsets[c] = static_cast<std::int64_t>(c);
  return out;
}

ClusterRanks nextHolders(std::span<const Rank> owner, const ClusterRanks& coverage) {
  if (coverage.offsets.size() != owner.size() + 1)
    throw std::invalid_argument("nextHolders: coverage of " + std::to_string(coverage.offsets.size() - 1) +
                                " clusters for " + std::to_string(owner.size()) + " owners");
  return mergeRanks(coverage, holdersFromOwners(owner));
}

ClusterRanks mergeRanks(const ClusterRanks& a, const ClusterRanks& b) {
  if (a.offsets.size() != b.offsets.size())
    throw std::invalid_argument("mergeRanks: " + std::to_string(a.offsets.size() - 1) + " against " +
                                std::to_string(b.offsets.size() - 1) + " clusters");
  ClusterRanks out;
  out.ranks.reserve(a.ranks.size() + b.ranks.size());
  for (size_t c = 0; c + 1 < a.offsets.size(); ++c) {
    const auto x = a.of(static_cast<ClusterId>(c)), y = b.of(static_cast<ClusterId>(c));
    std::set_union(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(out.ranks));
    out.offsets.push_back(static_cast<std::int64_t>(out.ranks.size()));
  }
  return out;
}

ClusterRanks migrationPlan(const ClusterRanks& coverage, const ClusterRanks& holders) {
  if (coverage.offsets.size() != holders.offsets.size())
    throw std::invalid_argument("migrationPlan: coverage of " + std::to_string(coverage.offsets.size() - 1) +
                                " clusters, holders of " + std::to_string(holders.offsets.size() - 1));
  ClusterRanks plan;
  const ClusterId n = static_cast<ClusterId>(coverage.offsets.size()) - 1;
  for (ClusterId c = 0; c < n; ++c) {
    const auto held = holders.of(c);
    for (Rank r : coverage.of(c))
      if (std::find(held.begin(), held.end(), r) == held.end()) plan.ranks.push_back(r);
    plan.offsets.push_back(static_cast<std::int64_t>(plan.ranks.size()));
  }
  return plan;
}

std::int64_t totalVolumeOfCommunication(const ClusterRanks& plan, const Clustering& clustering) {
  std::int64_t sum = 0;
  for (ClusterId c = 0; c < clustering.numClusters(); ++c)
    sum += clustering.clusters[c].bytes * static_cast<std::int64_t>(plan.of(c).size());
  return sum;
}

namespace {
// Pixel maps come in long runs of one rank (regions are unions of rectangles and screen cells), so
// each run is summed on its own and added to its rank once.
template <typename T>
std::vector<double> sumByRank(std::span<const T> load, std::span<const Rank> pixel_rank, Rank k, double* unassigned) {
  if (load.size() != pixel_rank.size())
    throw std::invalid_argument("rankLoads: " + std::to_string(load.size()) + " loads for " +
                                std::to_string(pixel_rank.size()) + " pixels");
  std::vector<double> sums(k, 0.0);
  double lost = 0.0;
  for (size_t i = 0; i < load.size();) {
    const Rank r = pixel_rank[i];
    size_t end = i + 1;
    while (end < load.size() && pixel_rank[end] == r) ++end;
    const double run = runSum(load.data() + i, end - i);
    if (r == kNoRank) lost += run;
    else sums[r] += run;
    i = end;
  }
  if (unassigned) *unassigned = lost;
  return sums;
}
}  // namespace

std::vector<double> rankLoads(std::span<const double> pixel_load, std::span<const Rank> pixel_rank, Rank k,
                              double* unassigned) {
  return sumByRank(pixel_load, pixel_rank, k, unassigned);
}

std::vector<double> rankLoads(std::span<const std::uint32_t> pixel_load, std::span<const Rank> pixel_rank, Rank k,
                              double* unassigned) {
  return sumByRank(pixel_load, pixel_rank, k, unassigned);
}

double loadImbalance(std::span<const double> loads) {
  if (loads.empty()) return 0.0;
  double sum = 0.0, max = 0.0;
  for (double l : loads) sum += l, max = std::max(max, l);
  return sum > 0.0 ? max / (sum / static_cast<double>(loads.size())) - 1.0 : 0.0;
}

}  // namespace remap
