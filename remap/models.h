// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The three remapping models; each turns one frame's work load into a screen → processor map.
//  * hp1 (one-phase, §5.1.2): the partition of the hypergraph with the K fixed processor vertices;
//    the part of a screen cell is its processor, and km1 is the migration volume. Solved from
//    warm starts: the caller hands in other screen-cell → processor maps (the two-phase and the
//    jagged solutions, jagged snapped to the grid, which is exact on remapGrid's aligned grid);
//    each is rebalanced to ε and improved by K-way label
//    propagation (and optionally K-way FM) on the one-phase hypergraph, and the lowest km1 wins.
//    Without warm starts the one-phase hypergraph is partitioned by the multilevel partitioner
//    (docs/remap-model.md says why the starts win).
//    `holders` (metrics.h) says who holds each cluster when the frame starts: the static owners,
//    or with replicas kept also the ranks the last frame sent it to; processor p is pinned to the
//    nets of every cluster it holds, and km1 is reported less the constant the extra holders add
//    (remap_hypergraph.h holderOffset), so that it still equals TVoC. The two-phase matching and
//    jagged's weigh W(i, j) over every cluster i holds.
//  * hp2 (two-phase, §5.1.1): partition the screen vertices alone, then match parts to processors
//    by maximum-weight bipartite matching (matching.h).
//  * jagged (§5.3): K = p × q with p the largest divisor of K not above √K; p horizontal stripes of
//    equal load at pixel-row granularity, then each stripe cut into q pieces of equal load at
//    pixel-column granularity; then the same matching. Cuts sit where the running load sum is
//    closest to t/p (t/q) of the total.
//  * jagged-grid: the same with cuts only on screen-grid lines (rows and columns of g pixels),
//    i.e. jagged partitioning of the screen cells the hypergraph models see.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "partitioner/partitioner.h"
#include "remap/remap_hypergraph.h"

namespace remap {

// kAuto: the frame planner's choice among candidates (frame_plan.h), not a model of its own.
enum class Model { kHp1, kHp2, kJagged, kJaggedGrid, kBands, kAuto };

// "hp1", "hp2", "jagged", "jagged-grid", "bands" (bands.h), "auto" (frame_plan.h); throws
// std::invalid_argument.
Model parseModel(const std::string& name);
const char* modelName(Model m);

struct ModelOptions {
  double epsilon = 0.05;
  std::uint64_t seed = 1;
  // The partitioner's settings for the small remap hypergraphs (a few hundred screen cells): the
  // fast preset, with the three knobs below overriding it (0 = the preset's value). Stronger
  // presets cost many times more for no lower km1 there (docs/remap-model.md).
  hgp::Preset preset = hgp::Preset::Fast;
  int initial_tries = 4;
  int bisection_fm_passes = 1;
  int kway_passes = 2;
  int lp_passes = 4;  // K-way label-propagation passes of hp1's polish (one on every start, the rest on the best)
  int fm_passes = 0;  // K-way FM passes after them
  // hp1's warm starts (runHp1Warm): jagged snapped to the grid, and the two-phase solution, made
  // with start_initial_tries initial bisections (its own preset's when 0): hp1's result hardly
  // depends on how good that start is, so it is made cheaply (hp2 as a model keeps initial_tries).
  bool jagged_start = true;
  bool two_phase_start = true;
  int start_initial_tries = 2;
  // Simulated-annealing proposals after hp1's polish (hgp::anneal; 0 = none): a probe of how far
  // the polish's local optimum is from better partitions (bench/reproduce_thesis.py), not a setting.
  std::int64_t anneal_moves = 0;
  // Threads of the partitioner's recursive bisection (the same partition for any number).
  int threads = 1;
  // p of jagged's p × q decomposition, for jagged, hp1's jagged start and the aligned grid (0: the
  // largest divisor of K not above √K, the thesis's). K makes K horizontal bands, which a view
  // turning about its up axis barely moves.
  Rank jagged_stripes = 0;
  // hp1's jagged start is runBands's bands (bands.h) and the aligned grid takes their cuts: for a
  // turntable at elevation 0.
  bool band_start = false;
  // The balance bound of those bands (0: epsilon). Looser than epsilon, the cuts can stay where the
  // data is and hp1's rebalancing and polish then meet epsilon cell by cell.
  double band_epsilon = 0.0;

  // The bound the bands of band_start are cut to.
  double bandBound() const { return band_epsilon > 0.0 ? band_epsilon : epsilon; }
  // Whether hp1 starts from the bands: band_start, and the jagged start they stand in for, with
  // warm starts on (the caller's; the pipeline's and the simulation's own option).
  bool bandsStartHp1(bool warm_starts) const { return band_start && jagged_start && warm_starts; }
};

struct ScreenAssignment {
  Model model = Model::kHp1;
  Rank k = 0;
  std::vector<Rank> cell_rank;   // screen cell → rank (hp models; kNoRank for unloaded cells)
  std::vector<Rank> pixel_rank;  // width × height → rank, kNoRank where nobody renders
  hgp::Weight km1 = -1;          // hp1: of the one-phase partition; hp2: of the screen partition; jagged: -1
  double t_hp = 0.0;             // seconds: partitioning or stripe cutting, plus matching
};

ScreenAssignment runHp1(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k, const ModelOptions& options,
                        std::span<const std::vector<Rank>> warm_starts = {});
ScreenAssignment runHp2(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k, const ModelOptions& options);
// hp2 as hp1's warm start: with options.start_initial_tries, and cell_rank only (no pixel_rank).
ScreenAssignment runTwoPhaseStart(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k,
                                  const ModelOptions& options);
// The cut lines of jagged partitioning at `granularity`: p + 1 row offsets (rows), and per stripe
// q + 1 column offsets, in pixels.
struct JaggedCuts {
  std::vector<int> rows;
  std::vector<std::vector<int>> cols;
};
// stripes: p, a divisor of k (0: jaggedStripes(k)); k stripes and no column cuts make the
// screen k horizontal bands.
JaggedCuts jaggedCuts(const Workload& workload, Rank k, int granularity = 1, Rank stripes = 0);
// granularity: cuts on multiples of this many pixels (1 = jagged, grid.g = jagged-grid).
// With `cells_of`, the assignment comes as that grid's screen cells (cell_rank, exactly what
// snapToGrid makes of the pixel map) and no pixel map is built: hp1's jagged start. `cuts`, when
// the caller has them, must be jaggedCuts(workload, k, granularity) (remapGrid's, for one): they
// are not computed again, and t_hp does not count them.
ScreenAssignment runJagged(const Workload& workload, const Clustering& clustering, const ClusterRanks& holders,
                           Rank k, int granularity = 1, const ScreenGrid* cells_of = nullptr,
                           const JaggedCuts* cuts = nullptr, Rank stripes = 0);

// hp1 as --simulate and the MPI pipeline run it: warm-started from the two-phase solution and the
// jagged one snapped to the grid (computed by the caller with the same options and holders, as a
// pixel map or already as cells; either may be left empty when its start is off in `options`),
// charged their time and the snapping's.
// (The last frame's regions as a further start never won and were dropped:
// docs/reproducing-the-thesis.md.)
ScreenAssignment runHp1Warm(const RemapHypergraph& rh, const Workload& workload, const ClusterRanks& holders, Rank k,
                            const ModelOptions& options, const ScreenAssignment& two_phase,
                            const ScreenAssignment& jagged);

// For processors of different speeds (measured, e.g. samples per second of the last frame): moves
// screen cells of a hypergraph model's assignment until rank p holds at most (1 + ε)·W·speed_p/Σspeed
// of the load W, cheapest moves in migration volume first, then refines by K-way label propagation
// under those bounds on the one-phase hypergraph. km1 (hp1) is recomputed; jagged assignments
// are not cell-based and are not accepted.
ScreenAssignment fitToSpeeds(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k, const ScreenAssignment& a,
                             std::span<const double> speeds, const ModelOptions& options);

// Pixel → rank from screen cell → rank (kNoRank stays kNoRank).
std::vector<Rank> pixelsFromCells(const ScreenGrid& grid, std::span<const Rank> cell_rank);

// Screen cell → the rank holding most of its load (ties and load-free cells: most pixels), for
// turning a pixel-level assignment (jagged) into a warm start of hp1.
std::vector<Rank> snapToGrid(const ScreenGrid& grid, std::span<const Rank> pixel_rank,
                             std::span<const double> pixel_load, Rank k);

// The adaptive grid (screen_grid.h) of about target_cells loaded cells: the one screen subdivision
// --simulate and the MPI pipeline both use. With `align` (and k > 1) jagged's cut lines are part of
// it (about K more columns and √K more rows, counted in the target): jagged's regions are then
// unions of screen cells, so hp1's jagged warm start is jagged itself, not snapped to the grid,
// and polishing it under the one-phase objective can only lower the migration volume.
// `cuts`, if given, receives the jagged cuts the grid is aligned to (empty without alignment).
// `given`: align to these cuts instead (e.g. bands.h's), not jagged's.
ScreenGrid remapGrid(const Workload& workload, Rank k, int target_cells, bool refine, bool align,
                     JaggedCuts* cuts = nullptr, Rank stripes = 0, const JaggedCuts* given = nullptr);

// p of the p × q jagged decomposition.
Rank jaggedStripes(Rank k);
// Cut positions of `load` into `parts` contiguous pieces: returns parts + 1 offsets, first 0, last n.
std::vector<int> cutByLoad(std::span<const double> load, int parts);

}  // namespace remap
