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
  }
  throw std::logic_error("planFrame: unknown model");
}

// Coverage, migration, TVoC and LI of the plan's pixel map.
void derive(FramePlan& plan, const FrameInputs& in) {
  const std::vector<Rank>& pixels = plan.assignment.pixel_rank;
  plan.coverage = clusterCoverage(in.workload, pixels, in.k);
  plan.migration = migrationPlan(plan.coverage, in.holders);
  plan.tvoc_bytes = totalVolumeOfCommunication(plan.migration, in.clustering);
  plan.li_est = loadImbalance(rankLoads(in.workload.pixel_load, pixels, in.k));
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
  // ---- 2. the model ----
  if (observe && partitionsHypergraph(options.model)) observe(plan.hypergraph, in.holders);
  // Each model reports its own time: hp1's counts its warm starts (the bands too), a fit to the
  // speeds adds its own.
  plan.assignment = runModel(in, options, plan.hypergraph, cuts, bands_first ? &bands : nullptr);
  if (!in.speeds.empty() && partitionsHypergraph(options.model))
    plan.assignment = fitToSpeeds(plan.hypergraph, in.holders, in.k, plan.assignment, in.speeds, m);
  plan.t_hp = plan.assignment.t_hp;
  // ---- 3. what it implies ----
  derive(plan, in);
  return plan;
}

void adoptCells(FramePlan& plan, const FrameInputs& in, std::vector<Rank> cell_rank, hgp::Weight km1) {
  cell_rank.resize(plan.hypergraph.grid.numCells(), kNoRank);
  plan.assignment.pixel_rank = pixelsFromCells(plan.hypergraph.grid, cell_rank);
  plan.assignment.cell_rank = std::move(cell_rank);
  plan.assignment.km1 = km1;
  derive(plan, in);
}

}  // namespace remap
