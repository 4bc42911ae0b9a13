// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Presets trade time for quality. `fast`: one plain multilevel run per bisection (FM only) and
// K-way label propagation at the end. `default`: two multilevel runs per bisection, each with a
// hundred initial tries and FM plus max-flow refinement at every level, the first coarsening
// freely and the second inside Louvain communities (circuits do better one way, SAT formulas
// and meshes the other), then one multilevel K-way refinement cycle. The bisection's outcome
// varies far more between runs than between knob settings, so `quality` keeps default's knobs
// and adds runs (six, alternating the same way), a V-cycle each, a second K-way cycle and
// pairwise K-way flows, carries the four best initial bisections of each run up through the
// levels (the best of them is the one default would have kept), and recombines the best run's
// bisection with each of the five others (a V-cycle coarsening only where both agree): it never
// does worse on a bisection.
#include <cmath>
#include <stdexcept>
#include <string>

#include "partitioner/partitioner.h"

namespace hgp {

std::optional<Preset> parsePreset(const std::string& name) {
  if (name == "fast") return Preset::Fast;
  if (name == "default") return Preset::Default;
  if (name == "quality") return Preset::Quality;
  return std::nullopt;
}

const char* presetName(Preset preset) {
  switch (preset) {
    case Preset::Fast: return "fast";
    case Preset::Default: return "default";
    case Preset::Quality: return "quality";
  }
  return "?";
}

std::optional<Mode> parseMode(const std::string& name) {
  if (name == "recursive") return Mode::Recursive;
  if (name == "direct") return Mode::Direct;
  return std::nullopt;
}

const char* modeName(Mode mode) { return mode == Mode::Direct ? "direct" : "recursive"; }

void Options::applyPreset() {
  struct Knobs {
    int initial_tries, initial_candidates, fm_passes, fm_stop_moves, vcycles, bisection_runs, kway_passes, kway_vcycles,
        flow_rounds, communities, kway_flow_rounds, relabel_start, recombinations;
    VertexId contraction_limit;
  };
  const Knobs knobs = preset == Preset::Fast      ? Knobs{8, 1, 2, 100, -1, 1, 2, -1, -1, -1, -1, -1, -1, 200}
                      : preset == Preset::Default ? Knobs{100, 1, 4, 250, -1, 2, 4, 1, 2, 2, -1, 1, -1, 320}
                                                  : Knobs{100, 4, 4, 250, 1, 6, 4, 2, 2, 2, 2, 1, 5, 320};
  auto fill = [](auto& knob, auto value) {
    if (knob == 0) knob = value;
  };
  fill(initial_tries, knobs.initial_tries);
  fill(initial_candidates, knobs.initial_candidates);
  fill(fm_passes, knobs.fm_passes);
  fill(fm_stop_moves, knobs.fm_stop_moves);
  fill(vcycles, knobs.vcycles);
  fill(bisection_runs, knobs.bisection_runs);
  fill(kway_passes, knobs.kway_passes);
  fill(kway_vcycles, knobs.kway_vcycles);
  fill(contraction_limit, knobs.contraction_limit);
  fill(flow_rounds, knobs.flow_rounds);
  fill(communities, knobs.communities);
  fill(kway_flow_rounds, knobs.kway_flow_rounds);
  fill(relabel_start, knobs.relabel_start);
  fill(recombinations, knobs.recombinations);
}

void Options::validate() const {
  if (k < 1 || k > kMaxParts)
    throw std::invalid_argument("k must be in [1, " + std::to_string(kMaxParts) + "] (got " + std::to_string(k) + ")");
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon))
    throw std::invalid_argument("epsilon must be a finite number >= 0 (got " + std::to_string(epsilon) + ")");
  if (initial_tries < 0 || initial_candidates < 0 || fm_passes < 0 || fm_stop_moves < 0 || bisection_runs < 0 || kway_passes < 0 ||
      contraction_limit < 0)
    throw std::invalid_argument("partitioner knobs must not be negative");
  if (threads < 1 || threads > 1024) throw std::invalid_argument("threads must be in [1, 1024] (got " + std::to_string(threads) + ")");
}

}  // namespace hgp
