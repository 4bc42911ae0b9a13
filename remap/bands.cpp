// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The migration of a band [y0, y1) given to rank r is the bytes of the clusters whose rows meet
// it and that r does not hold. A cluster's rows are taken as the range from its footprint's first
// to its last row: exact for a footprint without empty rows between, an upper bound otherwise. A cluster with rows [lo, hi] meets [y0, y1) when lo < y1 and
// hi >= y0; since hi < y0 implies lo < y1, that count is (clusters with lo < y1) − (clusters with
// hi < y0): two prefix sums per rank over the rows, so each band's cost is O(1) and the dynamic
// programme is O(K · rows · rows a band can span).
#include "remap/bands.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <vector>

#include "remap/load_sums.h"

namespace remap {

ScreenAssignment runBands(const Workload& workload, const Clustering& clustering, const ClusterRanks& holders, Rank k,
                          double epsilon, JaggedCuts* cuts_out) {
  const auto start = std::chrono::steady_clock::now();
  const int width = workload.width, height = workload.height;
  // ---- the ranks' order: jagged's K stripes and their matching ----
  const JaggedCuts stripes = jaggedCuts(workload, k, 1, k);
  ScreenAssignment a = runJagged(workload, clustering, holders, k, 1, nullptr, &stripes);
  a.model = Model::kBands;
  std::vector<Rank> rank_of_band(k, kNoRank);
  std::vector<char> placed(k, 0);
  for (Rank b = 0; b < k; ++b)
    if (stripes.rows[b] < stripes.rows[b + 1]) {
      rank_of_band[b] = a.pixel_rank[static_cast<size_t>(stripes.rows[b]) * width];
      placed[rank_of_band[b]] = 1;
    }
  for (Rank b = 0, r = 0; b < k; ++b) {  // empty stripes: the ranks no stripe got, in order
    if (rank_of_band[b] != kNoRank) continue;
    while (placed[r]) ++r;
    rank_of_band[b] = r;
    placed[r] = 1;
  }

  // ---- bytes of the visible clusters by first row (lo) and last row (hi), prefix-summed ----
  // all_lo[y]: clusters with lo < y; held_lo[r · rows + y]: those of them rank r holds; likewise
  // all_hi / held_hi with hi < y. What r does not hold is the difference.
  const size_t rows = static_cast<size_t>(height) + 1;
  std::vector<std::int64_t> all_lo(rows, 0), all_hi(rows, 0);
  std::vector<std::int64_t> held_lo(static_cast<size_t>(k) * rows, 0), held_hi(held_lo.size(), 0);
  for (ClusterId c = 0; c < workload.numClusters(); ++c) {
    const auto footprint = workload.footprint(c);
    if (footprint.empty()) continue;
    int lo = height, hi = -1;
    for (const pvr::PixelSpan& s : footprint) lo = std::min(lo, s.y), hi = std::max(hi, s.y);
    const std::int64_t bytes = clustering.clusters[c].bytes;
    all_lo[lo + 1] += bytes;
    all_hi[hi + 1] += bytes;
    for (Rank r : holders.of(c)) {
      held_lo[static_cast<size_t>(r) * rows + lo + 1] += bytes;
      held_hi[static_cast<size_t>(r) * rows + hi + 1] += bytes;
    }
  }
  for (size_t y = 1; y < rows; ++y) all_lo[y] += all_lo[y - 1], all_hi[y] += all_hi[y - 1];
  for (Rank r = 0; r < k; ++r)
    for (size_t y = 1; y < rows; ++y) {
      held_lo[r * rows + y] += held_lo[r * rows + y - 1];
      held_hi[r * rows + y] += held_hi[r * rows + y - 1];
    }
  // Migration of rows [y0, y1) to rank r: not-held clusters with lo < y1, less those with hi < y0.
  auto cost = [&](Rank r, int y0, int y1) -> std::int64_t {
    if (y0 == y1) return 0;
    return (all_lo[y1] - held_lo[r * rows + y1]) - (all_hi[y0] - held_hi[r * rows + y0]);
  };

  // ---- row loads and the bound ----
  std::vector<double> prefix(rows, 0.0);
  for (int y = 0; y < height; ++y)
    prefix[y + 1] = prefix[y] + runSum(workload.pixel_load.data() + static_cast<size_t>(y) * width, width);
  // Rows are coarse steps: K bands within (1 + ε) of the mean may not exist at all. Jagged's
  // stripes do, so the bound is at least their heaviest band (computed from the same prefix sums,
  // so that their cuts pass the test below exactly), and the bands are never less balanced.
  double heaviest_stripe = 0.0;
  for (Rank b = 0; b < k; ++b)
    heaviest_stripe = std::max(heaviest_stripe, prefix[stripes.rows[b + 1]] - prefix[stripes.rows[b]]);
  const double bound = std::max(heaviest_stripe, (1.0 + epsilon) * prefix[height] / k);

  // ---- dynamic programme: best[b][y] = least migration of bands 0..b−1 covering rows [0, y) ----
  constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::max();
  std::vector<std::int64_t> best(rows, kNone), next(rows);
  std::vector<int> from(static_cast<size_t>(k) * rows, 0);
  best[0] = 0;
  for (Rank b = 0; b < k; ++b) {
    const Rank r = rank_of_band[b];
    std::fill(next.begin(), next.end(), kNone);
    int y0_min = 0;  // the first row a band ending at y1 may start at (load within the bound)
    for (int y1 = 0; y1 <= height; ++y1) {
      while (prefix[y1] - prefix[y0_min] > bound) ++y0_min;
      for (int y0 = y0_min; y0 <= y1; ++y0) {
        if (best[y0] == kNone) continue;
        const std::int64_t c = best[y0] + cost(r, y0, y1);
        if (c < next[y1]) {  // ties: the earliest start, so the same inputs give the same cuts
          next[y1] = c;
          from[static_cast<size_t>(b) * rows + y1] = y0;
        }
      }
    }
    best.swap(next);
  }
  // The stripes' cuts meet the bound, so best[height] is finite (kept as a guard all the same).
  std::vector<int> cuts = stripes.rows;
  if (best[height] != kNone) {
    cuts.back() = height;
    for (Rank b = k; b > 0; --b) cuts[b - 1] = from[static_cast<size_t>(b - 1) * rows + cuts[b]];
  }

  // ---- the pixel map ----
  for (Rank b = 0; b < k; ++b)
    std::fill(a.pixel_rank.begin() + static_cast<std::ptrdiff_t>(cuts[b]) * width,
              a.pixel_rank.begin() + static_cast<std::ptrdiff_t>(cuts[b + 1]) * width, rank_of_band[b]);
  a.t_hp = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (cuts_out) *cuts_out = {cuts, std::vector<std::vector<int>>(k, std::vector<int>{0, width})};
  return a;
}

}  // namespace remap
