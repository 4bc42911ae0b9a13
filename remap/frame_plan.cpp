// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "remap/frame_plan.h"

#include <chrono>
#include <stdexcept>

#include "remap/bands.h"
#include "remap/screen_grid.h"

namespace remap {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The model's screen assignment on the formed hypergraph. `cuts`: the jagged cuts the grid was
// aligned to (empty without alignment); `bands`: hp1's band start, already made.
ScreenAssignment runModel(const FrameInputs& in, const PlanOptions& options, const RemapHypergraph& rh,
                          const JaggedCuts& cuts, const ScreenAssignment* bands) {
  const ModelOptions& m = options.partition;
  const JaggedCuts* grid_cuts = cuts.rows.empty() ? nullptr : &cuts;
  switch (options.model) {
    case Model::kHp1: {
      if (!options.warm_starts) return runHp1(rh, in.holders, in.k, m);
      const ScreenAssignment none;
      const ScreenAssignment two = m.two_phase_start ? runTwoPhaseStart(rh, in.holders, in.k, m) : none;
      // Jagged as screen cells of this grid (exactly what snapping its pixel map would give).
      const ScreenAssignment jagged =
          !m.jagged_start ? none
          : bands         ? *bands
                          : runJagged(in.workload, in.clustering, in.holders, in.k, 1, &rh.grid, grid_cuts, m.jagged_stripes);
      return runHp1Warm(rh, in.workload, in.holders, in.k, m, two, jagged);
    }
    case Model::kHp2: return runHp2(rh, in.holders, in.k, m);
    case Model::kJagged:
      return runJagged(in.workload, in.clustering, in.holders, in.k, 1, nullptr, grid_cuts, m.jagged_stripes);
    case Model::kJaggedGrid:
      return runJagged(in.workload, in.clustering, in.holders, in.k, rh.grid.g, nullptr, nullptr, m.jagged_stripes);
    case Model::kBands: return runBands(in.workload, in.clustering, in.holders, in.k, m.epsilon);
    case Model::kAuto: break;
  }
  throw std::logic_error("planFrame: not a single model");
}

// An assignment with what it implies: coverage, migration, TVoC and LI.
struct Evaluated {
  ScreenAssignment assignment;
  ClusterRanks coverage, migration;
  std::int64_t tvoc_bytes = 0;
  double li_est = 0.0;
};

Evaluated evaluate(ScreenAssignment a, const FrameInputs& in) {
  Evaluated e;
  e.coverage = clusterCoverage(in.workload, a.pixel_rank, in.k);
  e.migration = migrationPlan(e.coverage, in.holders);
  e.tvoc_bytes = totalVolumeOfCommunication(e.migration, in.clustering);
  e.li_est = loadImbalance(rankLoads(in.workload.pixel_load, a.pixel_rank, in.k));
  e.assignment = std::move(a);
  return e;
}

void take(FramePlan& plan, Evaluated e) {
  plan.assignment = std::move(e.assignment);
  plan.coverage = std::move(e.coverage);
  plan.migration = std::move(e.migration);
  plan.tvoc_bytes = e.tvoc_bytes;
  plan.li_est = e.li_est;
}

// auto (see the header): the candidates on the plan's hypergraph, the least TVoC within the bound.
void chooseCandidate(FramePlan& plan, const FrameInputs& in, const PlanOptions& options, const JaggedCuts& cuts) {
  const RemapHypergraph& rh = plan.hypergraph;
  const JaggedCuts* grid_cuts = cuts.rows.empty() ? nullptr : &cuts;
  ModelOptions m = options.partition;
  std::vector<Evaluated> evaluated;
  auto add = [&](const char* name, ScreenAssignment a) {
    evaluated.push_back(evaluate(std::move(a), in));
    plan.candidates.push_back({name, evaluated.back().tvoc_bytes, evaluated.back().li_est, false});
  };
  add("jagged", runJagged(in.workload, in.clustering, in.holders, in.k, 1, nullptr, grid_cuts, m.jagged_stripes));
  plan.li_bound = evaluated.front().li_est + options.auto_li_slack;
  // hp1 balanced to the frame's bound, from its usual starts and from the last regions.
  m.epsilon = plan.li_bound;
  const ScreenAssignment jagged_cells =
      runJagged(in.workload, in.clustering, in.holders, in.k, 1, &rh.grid, grid_cuts, m.jagged_stripes);
  add("hp1", runHp1Warm(rh, in.workload, in.holders, in.k, m, runTwoPhaseStart(rh, in.holders, in.k, m), jagged_cells));
  const bool has_last = in.last_pixel_rank.size() == in.workload.pixel_load.size();
  if (has_last) {
    // The last regions on this grid; a cell nobody rendered last time takes jagged's rank.
    std::vector<std::vector<Rank>> last_cells{snapToGrid(rh.grid, in.last_pixel_rank, in.workload.pixel_load, in.k)};
    for (size_t c = 0; c < last_cells.front().size(); ++c)
      if (last_cells.front()[c] == kNoRank) last_cells.front()[c] = jagged_cells.cell_rank[c];
    add("hp1-last", runHp1(rh, in.holders, in.k, m, last_cells));
    ScreenAssignment kept;
    kept.model = Model::kAuto;
    kept.k = in.k;
    kept.pixel_rank.assign(in.last_pixel_rank.begin(), in.last_pixel_rank.end());
    add("kept", std::move(kept));
  }
  // The best of the others within the bound; it replaces jagged only when it saves the margin.
  plan.candidates.front().qualifies = true;
  int best = -1;
  for (size_t c = 1; c < evaluated.size(); ++c) {
    FramePlan::Candidate& candidate = plan.candidates[c];
    candidate.qualifies = candidate.li_est <= plan.li_bound;
    if (!candidate.qualifies) continue;
    if (best < 0 || candidate.tvoc_bytes < plan.candidates[best].tvoc_bytes ||
        (candidate.tvoc_bytes == plan.candidates[best].tvoc_bytes && candidate.li_est < plan.candidates[best].li_est))
      best = static_cast<int>(c);
  }
  bool switches = false;
  if (best > 0) {
    const FramePlan::Candidate &other = plan.candidates[best], &jagged = plan.candidates.front();
    const double cost = static_cast<double>(other.tvoc_bytes) * (1.0 + options.auto_switch_margin);
    const double jagged_cost = static_cast<double>(jagged.tvoc_bytes);
    switches = cost < jagged_cost || (cost == jagged_cost && other.li_est < jagged.li_est);
  }
  plan.chosen = switches ? best : 0;
  take(plan, std::move(evaluated[plan.chosen]));
  plan.assignment.model = Model::kAuto;
  if (plan.assignment.cell_rank.empty()) plan.assignment.km1 = -1;
}

}  // namespace

bool partitionsHypergraph(Model model) { return model == Model::kHp1 || model == Model::kHp2; }

FramePlan planFrame(const FrameInputs& in, const PlanOptions& options, const HypergraphObserver& observe) {
  const ModelOptions& m = options.partition;
  FramePlan plan;
  // ---- 1. formation ----
  const bool bands_first = options.model == Model::kHp1 && m.bandsStartHp1(options.warm_starts);
  JaggedCuts band_cuts, cuts;
  const ScreenAssignment bands =
      bands_first ? runBands(in.workload, in.clustering, in.holders, in.k, m.bandBound(), &band_cuts) : ScreenAssignment{};
  auto start = Clock::now();
  const ScreenGrid grid = remapGrid(in.workload, in.k, options.target_cells, options.refine_grid, options.align_grid,
                                    &cuts, m.jagged_stripes, bands_first ? &band_cuts : nullptr);
  plan.hypergraph = buildRemapHypergraph(in.workload, grid, in.clustering);
  plan.t_hf = secondsSince(start);
  // ---- 2. the model, and 3. what it implies ----
  if (observe && (partitionsHypergraph(options.model) || options.model == Model::kAuto))
    observe(plan.hypergraph, in.holders);
  if (options.model == Model::kAuto) {
    // Every candidate's time, their evaluation included.
    start = Clock::now();
    chooseCandidate(plan, in, options, cuts);
    plan.t_hp = secondsSince(start);
    return plan;
  }
  // Each model reports its own time: hp1's counts its warm starts (the bands too), a fit to the
  // speeds adds its own.
  ScreenAssignment a = runModel(in, options, plan.hypergraph, cuts, bands_first ? &bands : nullptr);
  if (!in.speeds.empty() && partitionsHypergraph(options.model))
    a = fitToSpeeds(plan.hypergraph, in.holders, in.k, a, in.speeds, m);
  plan.t_hp = a.t_hp;
  take(plan, evaluate(std::move(a), in));
  return plan;
}

void adoptCells(FramePlan& plan, const FrameInputs& in, std::vector<Rank> cell_rank, hgp::Weight km1) {
  cell_rank.resize(plan.hypergraph.grid.numCells(), kNoRank);
  ScreenAssignment a = std::move(plan.assignment);
  a.pixel_rank = pixelsFromCells(plan.hypergraph.grid, cell_rank);
  a.cell_rank = std::move(cell_rank);
  a.km1 = km1;
  take(plan, evaluate(std::move(a), in));
}

}  // namespace remap
