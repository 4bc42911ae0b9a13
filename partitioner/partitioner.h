// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The public entry point of the partitioner: a balanced K-way partition minimizing km1
// (connectivity − 1) or the cut, as Options::objective says, by multilevel recursive bisection
// (or, with Mode::Direct, a direct multilevel K-way run) followed by direct K-way refinement.
// Fixed vertices (including zero-weight ones) always end in their part. Deterministic: the same
// hypergraph, options and seed give the same partition.
//
//   hgp::Hypergraph hg(num_vertices, net_offsets, pins, vertex_weights, net_costs, fixed_parts);
//   hgp::Options options; options.k = 8; options.epsilon = 0.03;
//   hgp::Result result = hgp::partition(hg, options);   // result.parts[v] in [0, 8)
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "partitioner/hypergraph.h"
#include "partitioner/objective.h"

namespace hgp {

enum class Preset { Fast, Default, Quality };

// How the K parts are found (KaHyPar's -m). Recursive: multilevel bisection of the input, then of
// each half, and so on; every sub-hypergraph is coarsened again, so the work grows with log₂ K.
// Direct: the input is coarsened once, to a few hundred vertices per part, the coarsest level is
// partitioned by recursive bisection and the K-way partition is refined on the way up; much
// faster when the input is far larger than that, at a slightly higher km1 on most classes (see
// docs/partitioner.md). Both end with the same K-way refinement.
enum class Mode { Recursive, Direct };

// Part weights and pin counts are kept per part, so K is bounded (a K this large is far beyond
// any rendering cluster; more parts than vertices are still fine).
inline constexpr PartId kMaxParts = PartId{1} << 24;

// Parses "fast", "default" or "quality"; std::nullopt otherwise.
std::optional<Preset> parsePreset(const std::string& name);
const char* presetName(Preset preset);
// Parses "recursive" or "direct"; std::nullopt otherwise.
std::optional<Mode> parseMode(const std::string& name);
const char* modeName(Mode mode);

struct Options {
  PartId k = 2;
  double epsilon = 0.03;
  std::uint64_t seed = 1;
  Preset preset = Preset::Default;
  Objective objective = Objective::Km1;
  Mode mode = Mode::Recursive;

  // Knobs set from the preset by applyPreset() wherever they are left at 0; set them before
  // calling partition() to tune. A negative value turns a knob off.
  int initial_tries = 0;          // greedy-growing starts per coarsest bisection
  int initial_candidates = 0;     // best distinct initial bisections refined on the way up (pruned per level)
  int fm_passes = 0;              // FM passes per level (a pass without gain ends refinement)
  int fm_stop_moves = 0;          // moves without a new best before an FM pass stops
  int vcycles = 0;                // extra V-cycles per bisection
  int bisection_runs = 0;         // independent multilevel runs per bisection, best kept
  int recombinations = 0;         // V-cycles of the best run's bisection with the next best runs' (recombination)
  int kway_passes = 0;            // passes of K-way label propagation and K-way FM per level
  int kway_vcycles = 0;           // multilevel K-way refinement cycles after recursive bisection
  VertexId contraction_limit = 0; // coarsening stops at this many vertices
  int communities = 0;            // 1: coarsen inside Louvain communities first; 2: only in odd runs
  int flow_rounds = 0;            // max-flow refinement rounds per level of each bisection
  int kway_flow_rounds = 0;       // max-flow rounds per pair of parts after recursive bisection
  int relabel_start = 0;          // > 0: with fixed vertices, also try a free partition relabelled to them
  // Threads for the recursive bisection (not a preset knob: 1 unless set). The runs of a
  // bisection, and then its two halves, run at once; the partition is the same for any number
  // of threads.
  int threads = 1;

  // Fills the knobs above from `preset`; called by partition() for every knob left at 0.
  void applyPreset();
  // Throws std::invalid_argument naming the bad option (k < 1, ε < 0, ...).
  void validate() const;
};

// Both objectives are reported, whichever was minimized.
struct Result {
  std::vector<PartId> parts;   // part of each vertex, in [0, k)
  Weight km1 = 0;
  Weight cut = 0;
  double imbalance = 0.0;
  bool feasible = false;
  // When !feasible: why no partition within ε exists (or was found), for the user.
  std::string infeasible_reason;
};

// Throws std::invalid_argument for invalid options or a fixed part outside [0, k).
Result partition(const Hypergraph& hg, Options options);

}  // namespace hgp
