// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The partitioner's experiment driver: hgp::partition on an hMETIS file with every knob of
// hgp::Options settable (the ones hgpart keeps to its presets), printing one line
// "km1 imbalance seconds feasible". bench/seed_spread.py drives it. Not a test.
//   partitioner_knobs FILE.hgr K EPS [key=value ...]
//   keys: seed, preset (fast|default|quality), mode (recursive|direct), tries, fm, stop, vcycles, runs, kpasses, kvcycles,
//         limit (contraction), communities, flows, kflows, recombine (0 = the preset's value, < 0 = off)
#include <chrono>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>

#include "partitioner/hmetis_io.h"
#include "partitioner/partitioner.h"

namespace {

long parseLong(const std::string& key, const std::string& text) {
  std::size_t used = 0;
  const long value = std::stol(text, &used);
  if (used != text.size()) throw std::invalid_argument(key + "=" + text + " is not a whole number");
  return value;
}

void set(hgp::Options& o, const std::string& key, const std::string& value) {
  if (key == "preset") {
    const auto preset = hgp::parsePreset(value);
    if (!preset) throw std::invalid_argument("preset=" + value + ": expected fast, default or quality");
    o.preset = *preset;
    return;
  }
  if (key == "mode") {
    const auto mode = hgp::parseMode(value);
    if (!mode) throw std::invalid_argument("mode=" + value + ": expected recursive or direct");
    o.mode = *mode;
    return;
  }
  const long v = parseLong(key, value);
  const std::map<std::string, int*> knobs = {
      {"tries", &o.initial_tries},   {"candidates", &o.initial_candidates},   {"fm", &o.fm_passes},          {"stop", &o.fm_stop_moves},
      {"vcycles", &o.vcycles},       {"runs", &o.bisection_runs},   {"kpasses", &o.kway_passes},
      {"kvcycles", &o.kway_vcycles}, {"communities", &o.communities}, {"flows", &o.flow_rounds},
      {"kflows", &o.kway_flow_rounds}, {"recombine", &o.recombinations}};
  if (key == "seed") o.seed = static_cast<std::uint64_t>(v);
  else if (key == "limit") o.contraction_limit = static_cast<hgp::VertexId>(v);
  else if (auto it = knobs.find(key); it != knobs.end()) *it->second = static_cast<int>(v);
  else throw std::invalid_argument("unknown key '" + key + "'");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 4) throw std::invalid_argument("usage: partitioner_knobs FILE.hgr K EPS [key=value ...]");
    const hgp::HgrFile file = hgp::readHgr(argv[1]);
    hgp::Options options;
    options.k = static_cast<hgp::PartId>(parseLong("K", argv[2]));
    options.epsilon = std::stod(argv[3]);
    for (int i = 4; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto eq = arg.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("expected key=value, got '" + arg + "'");
      set(options, arg.substr(0, eq), arg.substr(eq + 1));
    }
    const auto start = std::chrono::steady_clock::now();
    const hgp::Result r = hgp::partition(file.hypergraph, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%lld %.4f %.3f %d\n", static_cast<long long>(r.km1), r.imbalance, seconds, r.feasible ? 1 : 0);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "partitioner_knobs: %s\n", e.what());
    return 2;
  }
}
