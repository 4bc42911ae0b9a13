// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// hp1, hp2 and jagged. All three end in a pixel → rank image so that one metrics code measures
// them alike.
#include "remap/models.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "partitioner/metrics.h"
#include "partitioner/refinement.h"
#include "remap/load_sums.h"
#include "remap/matching.h"
#include "remap/metrics.h"

namespace remap {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

hgp::Options partitionerOptions(Rank k, const ModelOptions& options) {
  hgp::Options o;
  o.k = k;
  o.epsilon = options.epsilon;
  o.seed = options.seed;
  o.preset = options.preset;
  o.initial_tries = options.initial_tries;
  o.fm_passes = options.bisection_fm_passes;
  o.kway_passes = options.kway_passes;
  o.threads = options.threads;
  return o;
}

// W(i, j) = Σ bytes of clusters held by i that cover part j, from per-cluster part lists.
std::vector<std::vector<std::int64_t>> matchingWeights(const ClusterRanks& parts_of, std::span<const ClusterId> clusters,
                                                       std::span<const std::int64_t> bytes,
                                                       const ClusterRanks& holders, Rank k) {
  std::vector<std::vector<std::int64_t>> w(k, std::vector<std::int64_t>(k, 0));
  for (size_t i = 0; i < clusters.size(); ++i)
    for (Rank holder : holders.of(clusters[i]))
      for (Rank part : parts_of.of(static_cast<ClusterId>(i))) w[holder][part] += bytes[i];
  return w;
}

// A screen-cell → rank map as parts of the one-phase hypergraph: screen vertices from cell_rank,
// processor vertex p in part p.
std::vector<hgp::PartId> onePhaseParts(const RemapHypergraph& rh, std::span<const Rank> cell_rank, Rank k) {
  const hgp::VertexId v0 = rh.numScreenVertices();
  std::vector<hgp::PartId> parts(static_cast<size_t>(v0) + k);
  for (hgp::VertexId v = 0; v < v0; ++v) parts[v] = cell_rank[rh.vertex_cell[v]];
  for (Rank p = 0; p < k; ++p) parts[v0 + p] = p;
  return parts;
}

}  // namespace

Model parseModel(const std::string& name) {
  if (name == "hp1") return Model::kHp1;
  if (name == "hp2") return Model::kHp2;
  if (name == "jagged") return Model::kJagged;
  if (name == "jagged-grid") return Model::kJaggedGrid;
  if (name == "bands") return Model::kBands;
  if (name == "auto") return Model::kAuto;
  throw std::invalid_argument("unknown model '" + name + "' (expected auto, hp1, hp2, jagged, jagged-grid or bands)");
}

const char* modelName(Model m) {
  switch (m) {
    case Model::kHp1: return "hp1";
    case Model::kHp2: return "hp2";
    case Model::kJagged: return "jagged";
    case Model::kJaggedGrid: return "jagged-grid";
    case Model::kBands: return "bands";
    case Model::kAuto: return "auto";
  }
  return "?";
}

ScreenAssignment runHp1(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k, const ModelOptions& options,
                        std::span<const std::vector<Rank>> warm_starts) {
  ScreenAssignment a;
  a.model = Model::kHp1;
  a.k = k;
  const auto start = std::chrono::steady_clock::now();
  const hgp::Hypergraph hg = toOnePhaseHypergraph(rh, holders, k);
  const hgp::VertexId v0 = rh.numScreenVertices();
  // Without warm starts the multilevel partitioner partitions the one-phase hypergraph itself.
  const bool own = warm_starts.empty();
  hgp::Result result;
  if (own) result = hgp::partition(hg, partitionerOptions(k, options));
  std::vector<hgp::PartId> best = result.parts;
  hgp::Weight best_km1 = own ? result.km1 : -1;
  // ---- polish the partitioner's result and every warm start under the one-phase objective ----
  if (options.lp_passes > 0 || options.fm_passes > 0 || options.anneal_moves > 0 || !own) {
    std::vector<std::vector<hgp::PartId>> candidates;
    if (own) candidates.push_back(result.parts);
    for (const std::vector<Rank>& cell_rank : warm_starts) candidates.push_back(onePhaseParts(rh, cell_rank, k));
    hgp::RefinementOptions polish;
    polish.max_part_weight = {hgp::maxPartWeight(hg.totalVertexWeight(), k, options.epsilon)};
    polish.seed = options.seed;
    // One label-propagation pass on every candidate, the remaining passes on the best of them only:
    // the passes were most of hp1's time, and polishing the losers further did not change the
    // winner's TVoC (docs/reproducing-the-thesis.md).
    polish.start_passes = std::min(1, options.lp_passes);
    polish.best_passes = options.lp_passes - polish.start_passes;
    polish.fm_passes = options.fm_passes;
    polish.anneal_moves = options.anneal_moves;
    const std::optional<hgp::Incumbent> bar =
        own ? std::optional<hgp::Incumbent>(hgp::Incumbent{result.km1, result.feasible}) : std::nullopt;
    hgp::Refinement refined = hgp::refine(hg, k, candidates, polish, bar);
    if (!refined.parts.empty()) {
      best = std::move(refined.parts);
      best_km1 = refined.km1;
    }
  }
  a.t_hp = secondsSince(start);
  a.km1 = best_km1 - holderOffset(rh, holders);
  a.cell_rank.assign(rh.grid.numCells(), kNoRank);
  for (hgp::VertexId v = 0; v < v0; ++v) a.cell_rank[rh.vertex_cell[v]] = best[v];
  a.pixel_rank = pixelsFromCells(rh.grid, a.cell_rank);
  return a;
}

namespace {

// Per screen cell, the rank with the most load in it (ties: the most pixels), from per (cell,
// rank) load and pixel counts; kNoRank where no rank has a pixel.
std::vector<Rank> heaviestRanks(std::span<const double> load, std::span<const std::int32_t> pixels, ScreenCellId cells,
                                Rank k) {
  std::vector<Rank> cell_rank(cells, kNoRank);
  for (ScreenCellId s = 0; s < cells; ++s) {
    for (Rank r = 0; r < k; ++r) {
      const size_t slot = static_cast<size_t>(s) * k + r;
      if (pixels[slot] == 0) continue;
      const Rank b = cell_rank[s];
      const size_t bs = static_cast<size_t>(s) * k + b;
      if (b == kNoRank || load[slot] > load[bs] || (load[slot] == load[bs] && pixels[slot] > pixels[bs]))
        cell_rank[s] = r;
    }
  }
  return cell_rank;
}

// snapToGrid of jagged's pixel map, from its cuts: a cell's row run meets the parts of its
// stripe whose columns it overlaps, and since the matching gives every part its own rank, the
// runs of one rank snapToGrid sums are exactly those pieces. Same sums in the same order, so the
// same cells.
std::vector<Rank> snapJaggedToGrid(const ScreenGrid& grid, const JaggedCuts& cuts, std::span<const Rank> processor_of_part,
                                   std::span<const double> pixel_load, Rank k) {
  const Rank p = static_cast<Rank>(cuts.rows.size()) - 1, q = static_cast<Rank>(cuts.cols.front().size()) - 1;
  std::vector<Rank> stripe_of_row(static_cast<size_t>(grid.height));
  for (Rank s = 0; s < p; ++s)
    std::fill(stripe_of_row.begin() + cuts.rows[s], stripe_of_row.begin() + cuts.rows[s + 1], s);
  std::vector<double> load(static_cast<size_t>(grid.numCells()) * k, 0.0);
  std::vector<std::int32_t> pixels(load.size(), 0);
  forEachCellRun(grid, [&](int y, int x0, int x1, ScreenCellId cell) {
    const size_t row = static_cast<size_t>(y) * grid.width;
    const Rank s = stripe_of_row[y];
    const std::vector<int>& col_cuts = cuts.cols[s];
    Rank j = static_cast<Rank>(std::upper_bound(col_cuts.begin() + 1, col_cuts.end() - 1, x0) - col_cuts.begin()) - 1;
    for (int x = x0; x < x1; ++j) {
      const int end = std::min(x1, col_cuts[j + 1]);
      if (end <= x) continue;  // an empty part
      const size_t slot = static_cast<size_t>(cell) * k + processor_of_part[s * q + j];
      load[slot] += runSum(pixel_load.data() + row + x, static_cast<size_t>(end - x));
      pixels[slot] += end - x;
      x = end;
    }
  });
  return heaviestRanks(load, pixels, grid.numCells(), k);
}

}  // namespace

std::vector<Rank> snapToGrid(const ScreenGrid& grid, std::span<const Rank> pixel_rank,
                             std::span<const double> pixel_load, Rank k) {
  // Per cell and rank: (load, pixels); k is small next to the pixel count of a cell.
  std::vector<double> load(static_cast<size_t>(grid.numCells()) * k, 0.0);
  std::vector<std::int32_t> pixels(load.size(), 0);
  forEachCellRun(grid, [&](int y, int x0, int x1, ScreenCellId cell) {
    const size_t row = static_cast<size_t>(y) * grid.width;
    // A run of one rank's pixels is summed before it is added to the cell's slot: jagged's regions
    // are rectangles, so a run rarely changes rank (a slot update per pixel was most of the cost).
    for (int x = x0; x < x1;) {
      const Rank r = pixel_rank[row + x];
      int end = x + 1;
      while (end < x1 && pixel_rank[row + end] == r) ++end;
      const double sum = runSum(pixel_load.data() + row + x, static_cast<size_t>(end - x));
      if (r != kNoRank) {
        const size_t slot = static_cast<size_t>(cell) * k + r;
        load[slot] += sum;
        pixels[slot] += end - x;
      }
      x = end;
    }
  });
  return heaviestRanks(load, pixels, grid.numCells(), k);
}

namespace {

// hp2 up to the screen cells' ranks (no pixel map: a warm start does not need one).
ScreenAssignment hp2Cells(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k, const ModelOptions& options) {
  ScreenAssignment a;
  a.model = Model::kHp2;
  a.k = k;
  const auto start = std::chrono::steady_clock::now();
  const hgp::Hypergraph hg = toHypergraph(rh);
  const hgp::Result result = hgp::partition(hg, partitionerOptions(k, options));
  a.km1 = result.km1;
  // ---- parts each net covers → W → matching ----
  ClusterRanks parts_of;
  std::vector<ClusterId> stamp(k, kNoCluster);
  for (hgp::NetId n = 0; n < rh.numNets(); ++n) {
    for (hgp::VertexId v : rh.netPins(n)) {
      const Rank part = result.parts[v];
      if (stamp[part] != n) {
        stamp[part] = n;
        parts_of.ranks.push_back(part);
      }
    }
    parts_of.offsets.push_back(static_cast<std::int64_t>(parts_of.ranks.size()));
  }
  const auto w = matchingWeights(parts_of, rh.net_cluster, rh.net_costs, holders, k);
  const std::vector<Rank> processor_of_part = maxWeightMatching(w);
  a.t_hp = secondsSince(start);
  a.cell_rank.assign(rh.grid.numCells(), kNoRank);
  for (hgp::VertexId v = 0; v < rh.numScreenVertices(); ++v)
    a.cell_rank[rh.vertex_cell[v]] = processor_of_part[result.parts[v]];
  return a;
}

}  // namespace

ScreenAssignment runHp2(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k, const ModelOptions& options) {
  ScreenAssignment a = hp2Cells(rh, holders, k, options);
  a.pixel_rank = pixelsFromCells(rh.grid, a.cell_rank);
  return a;
}

ScreenAssignment runTwoPhaseStart(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k,
                                  const ModelOptions& options) {
  ModelOptions start = options;
  if (options.start_initial_tries > 0) start.initial_tries = options.start_initial_tries;
  return hp2Cells(rh, holders, k, start);
}

Rank jaggedStripes(Rank k) {
  Rank p = 1;
  for (Rank d = 1; static_cast<std::int64_t>(d) * d <= k; ++d)
    if (k % d == 0) p = d;
  return p;
}

std::vector<int> cutByLoad(std::span<const double> load, int parts) {
  const int n = static_cast<int>(load.size());
  std::vector<double> prefix(static_cast<size_t>(n) + 1, 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + load[i];
  std::vector<int> cuts(static_cast<size_t>(parts) + 1, 0);
  cuts[parts] = n;
  int i = 0;
  for (int t = 1; t < parts; ++t) {
    const double target = prefix[n] * t / parts;
    while (i < n && prefix[i + 1] < target) ++i;
    // prefix[i] < target <= prefix[i + 1]: cut at whichever boundary is closer.
    int cut = (i < n && prefix[i + 1] - target < target - prefix[i]) ? i + 1 : i;
    cuts[t] = std::max(cut, cuts[t - 1]);
  }
  return cuts;
}

JaggedCuts jaggedCuts(const Workload& workload, Rank k, int granularity, Rank stripes) {
  if (granularity < 1) throw std::invalid_argument("jaggedCuts: granularity must be >= 1");
  if (stripes < 0 || (stripes > 0 && k % stripes != 0))
    throw std::invalid_argument("jaggedCuts: " + std::to_string(stripes) + " stripes do not divide K = " + std::to_string(k));
  const int width = workload.width, height = workload.height;
  const Rank p = stripes > 0 ? stripes : jaggedStripes(k), q = k / p;
  // ---- p stripes of rows, then q pieces of columns per stripe ----
  // Loads of bands of `granularity` rows (columns); cuts are made in bands, then scaled to pixels.
  const int bands_y = (height + granularity - 1) / granularity, bands_x = (width + granularity - 1) / granularity;
  auto toPixels = [&](std::vector<int> cuts, int limit) {
    for (int& c : cuts) c = std::min(limit, c * granularity);
    return cuts;
  };
  std::vector<double> row_load(bands_y, 0.0);
  for (int y = 0; y < height; ++y)
    row_load[y / granularity] += runSum(workload.pixel_load.data() + static_cast<size_t>(y) * width, width);
  JaggedCuts cuts;
  cuts.rows = toPixels(cutByLoad(row_load, p), height);
  std::vector<double> col_load(bands_x);
  for (Rank s = 0; s < p; ++s) {
    std::fill(col_load.begin(), col_load.end(), 0.0);
    for (int y = cuts.rows[s]; y < cuts.rows[s + 1]; ++y) {
      const double* row = workload.pixel_load.data() + static_cast<size_t>(y) * width;
      if (granularity == 1) {
        for (int x = 0; x < width; ++x) col_load[x] += row[x];
      } else {  // band by band: no division per pixel
        for (int b = 0, x = 0; b < bands_x; ++b) {
          double sum = 0.0;
          for (const int end = std::min(width, x + granularity); x < end; ++x) sum += row[x];
          col_load[b] += sum;
        }
      }
    }
    cuts.cols.push_back(toPixels(cutByLoad(col_load, q), width));
  }
  return cuts;
}

ScreenGrid remapGrid(const Workload& workload, Rank k, int target_cells, bool refine, bool align, JaggedCuts* cuts_out,
                     Rank stripes, const JaggedCuts* given) {
  if (cuts_out) *cuts_out = {};
  if (!align || k < 2) return adaptiveGrid(workload.width, workload.height, workload.pixel_load, target_cells, refine);
  JaggedCuts cuts = given ? *given : jaggedCuts(workload, k, 1, stripes);
  std::vector<int> xs;
  for (const std::vector<int>& stripe : cuts.cols) xs.insert(xs.end(), stripe.begin(), stripe.end());
  ScreenGrid grid = adaptiveGrid(workload.width, workload.height, workload.pixel_load, target_cells, refine, xs, cuts.rows);
  if (cuts_out) *cuts_out = std::move(cuts);
  return grid;
}

ScreenAssignment runJagged(const Workload& workload, const Clustering& clustering, const ClusterRanks& holders,
                           Rank k, int granularity, const ScreenGrid* cells_of, const JaggedCuts* given_cuts,
                           Rank stripes) {
  if (granularity < 1) throw std::invalid_argument("runJagged: granularity must be >= 1");
  ScreenAssignment a;
  a.model = granularity == 1 ? Model::kJagged : Model::kJaggedGrid;
  a.k = k;
  const int width = workload.width, height = workload.height;
  const auto start = std::chrono::steady_clock::now();
  const JaggedCuts computed = given_cuts ? JaggedCuts{} : jaggedCuts(workload, k, granularity, stripes);
  const JaggedCuts& cuts = given_cuts ? *given_cuts : computed;
  const Rank p = static_cast<Rank>(cuts.rows.size()) - 1;
  const Rank q = cuts.cols.empty() ? 0 : static_cast<Rank>(cuts.cols.front().size()) - 1;
  bool well_formed = p >= 1 && q >= 1 && static_cast<std::int64_t>(p) * q == k && static_cast<Rank>(cuts.cols.size()) == p;
  for (size_t s = 0; well_formed && s < cuts.cols.size(); ++s) well_formed = static_cast<Rank>(cuts.cols[s].size()) == q + 1;
  if (!well_formed) throw std::invalid_argument("runJagged: the cuts do not make " + std::to_string(k) + " parts");
  // ---- matching on the parts each cluster covers ----
  // The parts tile the image in rectangles, so a footprint span meets the parts of its row's
  // stripe whose columns it overlaps: found from the cuts, span by span, not pixel by pixel.
  std::vector<Rank> stripe_of_row(static_cast<size_t>(height));
  for (Rank s = 0; s < p; ++s)
    std::fill(stripe_of_row.begin() + cuts.rows[s], stripe_of_row.begin() + cuts.rows[s + 1], s);
  ClusterRanks parts_of;
  std::vector<ClusterId> stamp(k, kNoCluster);
  for (ClusterId c = 0; c < workload.numClusters(); ++c) {
    const size_t first = parts_of.ranks.size();
    for (const pvr::PixelSpan& span : workload.footprint(c)) {
      const Rank s = stripe_of_row[span.y];
      const std::vector<int>& col_cuts = cuts.cols[s];
      // The last part starting at or before x0, then every part starting before x1.
      Rank j = static_cast<Rank>(std::upper_bound(col_cuts.begin() + 1, col_cuts.end() - 1, span.x0) - col_cuts.begin()) - 1;
      for (; j < q && col_cuts[j] < span.x1; ++j) {
        if (std::max(col_cuts[j], span.x0) >= std::min(col_cuts[j + 1], span.x1)) continue;  // no pixel in common
        const Rank part = s * q + j;
        if (stamp[part] != c) {
          stamp[part] = c;
          parts_of.ranks.push_back(part);
        }
      }
    }
    std::sort(parts_of.ranks.begin() + static_cast<std::ptrdiff_t>(first), parts_of.ranks.end());
    parts_of.offsets.push_back(static_cast<std::int64_t>(parts_of.ranks.size()));
  }
  std::vector<ClusterId> all(clustering.numClusters());
  std::vector<std::int64_t> bytes(clustering.numClusters());
  for (ClusterId c = 0; c < clustering.numClusters(); ++c) all[c] = c, bytes[c] = clustering.clusters[c].bytes;
  const std::vector<Rank> processor_of_part = maxWeightMatching(matchingWeights(parts_of, all, bytes, holders, k));
  if (cells_of) {
    a.cell_rank = snapJaggedToGrid(*cells_of, cuts, processor_of_part, workload.pixel_load, k);
    a.t_hp = secondsSince(start);
    return a;
  }
  a.pixel_rank.resize(static_cast<size_t>(width) * height);
  for (Rank s = 0; s < p; ++s) {
    const std::vector<int>& col_cuts = cuts.cols[s];
    for (int y = cuts.rows[s]; y < cuts.rows[s + 1]; ++y) {
      Rank* row = a.pixel_rank.data() + static_cast<size_t>(y) * width;
      for (Rank j = 0; j < q; ++j) std::fill(row + col_cuts[j], row + col_cuts[j + 1], processor_of_part[s * q + j]);
    }
  }
  a.t_hp = secondsSince(start);
  return a;
}

std::vector<Rank> pixelsFromCells(const ScreenGrid& grid, std::span<const Rank> cell_rank) {
  if (cell_rank.size() != static_cast<size_t>(grid.numCells()))
    throw std::invalid_argument("pixelsFromCells: " + std::to_string(cell_rank.size()) + " ranks for " +
                                std::to_string(grid.numCells()) + " screen cells");
  // The cell runs cover every pixel once, in pixel order: appended, the map is written once
  // instead of being filled with kNoRank first.
  std::vector<Rank> pixel_rank;
  pixel_rank.reserve(static_cast<size_t>(grid.width) * grid.height);
  forEachCellRun(grid, [&](int, int x0, int x1, ScreenCellId cell) {
    pixel_rank.insert(pixel_rank.end(), static_cast<size_t>(x1 - x0), cell_rank[cell]);
  });
  return pixel_rank;
}

ScreenAssignment runHp1Warm(const RemapHypergraph& rh, const Workload& workload, const ClusterRanks& holders, Rank k,
                            const ModelOptions& options, const ScreenAssignment& two_phase,
                            const ScreenAssignment& jagged) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::vector<Rank>> starts;
  if (options.two_phase_start) starts.push_back(two_phase.cell_rank);
  if (options.jagged_start)
    starts.push_back(!jagged.cell_rank.empty() ? jagged.cell_rank
                                                : snapToGrid(rh.grid, jagged.pixel_rank, workload.pixel_load, k));
  const double t_snap = secondsSince(start);
  ScreenAssignment one = runHp1(rh, holders, k, options, starts);
  one.t_hp += t_snap + (options.two_phase_start ? two_phase.t_hp : 0.0) + (options.jagged_start ? jagged.t_hp : 0.0);
  return one;
}

ScreenAssignment fitToSpeeds(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k, const ScreenAssignment& a,
                             std::span<const double> speeds, const ModelOptions& options) {
  if (speeds.size() != static_cast<size_t>(k)) throw std::invalid_argument("fitToSpeeds: one speed per rank needed");
  double sum = 0.0;
  for (double s : speeds) {
    if (!(s > 0.0) || !std::isfinite(s)) throw std::invalid_argument("fitToSpeeds: speeds must be positive");
    sum += s;
  }
  const auto start = std::chrono::steady_clock::now();
  const hgp::Hypergraph hg = toOnePhaseHypergraph(rh, holders, k);
  const hgp::VertexId v0 = rh.numScreenVertices();
  // Rank p may carry its share of the load by speed, with the same slack ε as the equal split.
  const double total = static_cast<double>(hg.totalVertexWeight());
  std::vector<hgp::Weight> capacity(k);
  for (Rank p = 0; p < k; ++p)
    capacity[p] = static_cast<hgp::Weight>(std::floor((1.0 + options.epsilon) * total * speeds[p] / sum));
  hgp::RefinementOptions fit;
  fit.max_part_weight = std::move(capacity);
  fit.seed = options.seed;
  fit.start_passes = std::max(1, options.lp_passes);
  const std::vector<std::vector<hgp::PartId>> fitted{onePhaseParts(rh, a.cell_rank, k)};
  const hgp::Refinement refined = hgp::refine(hg, k, fitted, fit);
  ScreenAssignment out;
  out.model = a.model;
  out.k = k;
  out.km1 = a.model == Model::kHp1 ? refined.km1 - holderOffset(rh, holders) : -1;
  out.cell_rank.assign(rh.grid.numCells(), kNoRank);
  for (hgp::VertexId v = 0; v < v0; ++v) out.cell_rank[rh.vertex_cell[v]] = refined.parts[v];
  out.pixel_rank = pixelsFromCells(rh.grid, out.cell_rank);
  out.t_hp = a.t_hp + secondsSince(start);
  return out;
}

}  // namespace remap
