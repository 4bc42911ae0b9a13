// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// hgpart: the standalone partitioner CLI. Reads an hMETIS `.hgr` (optionally a `.fix`), or builds
// the remap demo hypergraph with --demo, partitions it with hgp::partition and reports km1, cut
// and balance, recomputed from scratch rather than trusted from the partitioner. Output is a
// short human summary, or with --json exactly one JSON object on stdout (for scripts such as
// bench/partitioner_bench.py); warnings and errors always go to stderr.
//
// Exit codes: 0 feasible partition, 3 partition produced but not within ε, 2 bad flag or bad input
// (one line naming file, line and reason), 1 internal error (the partitioner misbehaved).
// Exceptions are caught only in main.
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "apps/json.h"
#include "partitioner/generators.h"
#include "partitioner/hmetis_io.h"
#include "partitioner/metrics.h"
#include "partitioner/partitioner.h"

namespace {

constexpr int kExitInfeasible = 3;
constexpr int kDemoWidth = 48;
constexpr int kDemoHeight = 32;
constexpr hgp::PartId kDemoK = 8;
constexpr std::uint64_t kDemoInstanceSeed = 2026;  // the instance is fixed; --seed varies the partitioner

cli::Parser makeParser() {
  cli::Parser parser("hgpart", {"FILE.hgr -k K [-e EPS] [-f FILE.fix] [--seed S] [--preset P] [--threads N] [-o OUT.part] [--json]",
                                "--demo [-k K] [-e EPS] [--seed S] [--preset P] [-o OUT.part] [--json]",
                                "--help"});
  parser.addValue("k", "", "K", "number of parts (required with FILE.hgr)", "8 with --demo");
  parser.addValue("e", "epsilon", "EPS", "allowed imbalance: every part weighs at most (1+EPS)*ceil(W/K)", "0.03");
  parser.addValue("f", "fix", "FILE.fix", "fixed vertices: |V| lines of -1 (free) or a part in [0, K)");
  parser.addValue("", "seed", "S", "random seed; the same seed gives the same partition", "1");
  parser.addValue("", "preset", "P", "fast, default or quality", "default");
  parser.addValue("", "threads", "N", "threads of the recursive bisection (the partition is the same for any N)", "1");
  parser.addValue("o", "output", "OUT.part", "write the partition, one 0-based part per line (default: no file)");
  parser.addSwitch("", "json", "print exactly one JSON object on stdout instead of the summary");
  parser.addSwitch("", "demo",
                   "partition a built-in " + std::to_string(kDemoWidth) + "x" + std::to_string(kDemoHeight) +
                       " remap hypergraph (screen cells, clusters, fixed processors); needs no file");
  parser.addSwitch("h", "help", "print this help and exit");
  return parser;
}

struct Settings {
  std::optional<std::string> input;  // empty with --demo
  std::optional<std::string> fix_file;
  std::optional<std::string> output;
  hgp::Options options;
  bool json = false;
};

Settings settingsFrom(const cli::Args& args) {
  Settings s;
  const bool demo = args.has("demo");
  const auto& positional = args.positional();
  if (demo && !positional.empty()) throw cli::UsageError("--demo takes no input file, got '" + positional[0] + "'");
  if (!demo && positional.empty()) throw cli::UsageError("no input file (give FILE.hgr, or --demo)");
  if (positional.size() > 1) throw cli::UsageError("unexpected argument '" + positional[1] + "'");
  if (!demo) s.input = positional[0];
  if (!demo && !args.has("k")) throw cli::UsageError("-k K is required with an input file");
  if (demo && args.has("fix")) throw cli::UsageError("-f cannot be used with --demo: the demo fixes its processors itself");

  const std::int64_t k = args.integer("k", kDemoK);
  if (k < 1 || k > hgp::kMaxParts)
    throw cli::UsageError("-k: K must be in [1, " + std::to_string(hgp::kMaxParts) + "], got " + std::to_string(k));
  s.options.k = static_cast<hgp::PartId>(k);
  s.options.epsilon = args.real("epsilon", 0.03);
  if (s.options.epsilon < 0) throw cli::UsageError("-e: EPS must be >= 0, got " + *args.value("epsilon"));
  s.options.seed = args.unsignedInteger("seed", 1);
  const std::string preset = args.string("preset", "default");
  const auto parsed = hgp::parsePreset(preset);
  if (!parsed) throw cli::UsageError("--preset: unknown preset '" + preset + "' (expected fast, default or quality)");
  s.options.preset = *parsed;
  const std::int64_t threads = args.integer("threads", 1);
  if (threads < 1 || threads > 1024) throw cli::UsageError("--threads: N must be in [1, 1024], got " + std::to_string(threads));
  s.options.threads = static_cast<int>(threads);
  s.fix_file = args.value("fix");
  s.output = args.value("output");
  s.json = args.has("json");
  return s;
}

struct Instance {
  std::string name;
  hgp::Hypergraph hg;
  std::vector<std::string> warnings;
};

Instance load(const Settings& s) {
  Instance inst;
  if (!s.input) {
    inst.name = "remap-demo-" + std::to_string(kDemoWidth) + "x" + std::to_string(kDemoHeight) + "-k" +
                std::to_string(s.options.k);
    inst.hg = hgp::remapDemoHypergraph(kDemoWidth, kDemoHeight, s.options.k, kDemoInstanceSeed);
    return inst;
  }
  hgp::HgrFile file = hgp::readHgr(*s.input);
  inst.name = std::filesystem::path(*s.input).filename().string();
  inst.hg = std::move(file.hypergraph);
  for (std::string& w : file.warnings) inst.warnings.push_back(*s.input + ": " + w);
  if (s.fix_file) inst.hg.setFixedParts(hgp::readFixFile(*s.fix_file, inst.hg.numVertices(), s.options.k));
  return inst;
}



struct Report {
  hgp::Weight km1 = 0, cut = 0;
  double imbalance = 0;
  bool feasible = false;
  std::string infeasible_reason;
  double read_s = 0, time_s = 0;
};

void printJson(const Settings& s, const Instance& inst, const Report& r) {
  const hgp::Hypergraph& hg = inst.hg;
  std::string out = "{";
  out += "\"instance\": " + cli::jsonString(inst.name);
  out += ", \"vertices\": " + std::to_string(hg.numVertices());
  out += ", \"nets\": " + std::to_string(hg.numNets());
  out += ", \"pins\": " + std::to_string(hg.numPins());
  out += ", \"k\": " + std::to_string(s.options.k);
  out += ", \"eps\": " + cli::jsonNumber(s.options.epsilon);
  out += ", \"seed\": " + std::to_string(s.options.seed);
  out += ", \"preset\": " + cli::jsonString(hgp::presetName(s.options.preset));
  out += ", \"km1\": " + std::to_string(r.km1);
  out += ", \"cut\": " + std::to_string(r.cut);
  out += ", \"imbalance\": " + cli::jsonNumber(r.imbalance);
  out += std::string(", \"feasible\": ") + (r.feasible ? "true" : "false");
  out += ", \"infeasible_reason\": " + cli::jsonString(r.infeasible_reason);
  out += ", \"time_s\": " + cli::jsonNumber(r.time_s);
  out += ", \"read_s\": " + cli::jsonNumber(r.read_s);
  out += ", \"fixed_vertices\": " + std::to_string(hg.numFixedVertices());
  out += ", \"warnings\": [";
  for (size_t i = 0; i < inst.warnings.size(); ++i) out += (i ? ", " : "") + cli::jsonString(inst.warnings[i]);
  out += "]}\n";
  std::fputs(out.c_str(), stdout);
}

void printSummary(const Settings& s, const Instance& inst, const Report& r) {
  const hgp::Hypergraph& hg = inst.hg;
  std::printf("instance   %s: |V| = %d, |E| = %d, pins = %lld, fixed vertices = %d\n", inst.name.c_str(),
              hg.numVertices(), hg.numNets(), static_cast<long long>(hg.numPins()), hg.numFixedVertices());
  std::printf("options    k = %d, eps = %s, seed = %llu, preset = %s\n", s.options.k, cli::jsonNumber(s.options.epsilon).c_str(),
              static_cast<unsigned long long>(s.options.seed), hgp::presetName(s.options.preset));
  std::printf("km1        %lld\ncut        %lld\n", static_cast<long long>(r.km1), static_cast<long long>(r.cut));
  std::printf("imbalance  %.4f (%s)\n", r.imbalance, r.feasible ? "feasible" : "INFEASIBLE");
  std::printf("time       read %.3f s, partitioning %.3f s\n", r.read_s, r.time_s);
  if (s.output) std::printf("written    %s\n", s.output->c_str());
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run(int argc, const char* const* argv) {
  const cli::Parser parser = makeParser();
  const cli::Args args = parser.parse(argc, argv);
  if (args.has("help")) {
    std::fputs(parser.usage().c_str(), stdout);
    return cli::kExitOk;
  }
  const Settings s = settingsFrom(args);

  Report report;
  const auto read_start = std::chrono::steady_clock::now();
  const Instance inst = load(s);
  report.read_s = secondsSince(read_start);
  for (const std::string& w : inst.warnings) std::fprintf(stderr, "hgpart: warning: %s\n", w.c_str());

  const auto start = std::chrono::steady_clock::now();
  const hgp::Result result = hgp::partition(inst.hg, s.options);
  report.time_s = secondsSince(start);

  // Trust nothing the partitioner says about its own result: recompute every figure.
  const hgp::PartId k = s.options.k;
  if (const std::string problem = hgp::validatePartition(inst.hg, result.parts, k); !problem.empty())
    throw std::logic_error("the partitioner returned an invalid partition: " + problem);
  report.km1 = hgp::km1(inst.hg, result.parts);
  report.cut = hgp::cutNets(inst.hg, result.parts);
  report.imbalance = hgp::imbalance(inst.hg, result.parts, k);
  report.feasible = hgp::isFeasible(inst.hg, result.parts, k, s.options.epsilon);
  bool consistent = report.km1 == result.km1 && report.cut == result.cut && report.feasible == result.feasible;
  if (!report.feasible) {
    report.infeasible_reason = result.infeasible_reason;
    if (report.infeasible_reason.empty())
      report.infeasible_reason = "imbalance " + cli::jsonNumber(report.imbalance) + " exceeds eps = " + cli::jsonNumber(s.options.epsilon);
  }

  if (s.output) hgp::writePartition(*s.output, result.parts);
  if (s.json)
    printJson(s, inst, report);
  else
    printSummary(s, inst, report);
  std::fflush(stdout);

  if (!consistent) {
    std::fprintf(stderr,
                 "hgpart: internal error: the partitioner reported km1 = %lld, cut = %lld, feasible = %d but the "
                 "partition has km1 = %lld, cut = %lld, feasible = %d\n",
                 static_cast<long long>(result.km1), static_cast<long long>(result.cut), result.feasible ? 1 : 0,
                 static_cast<long long>(report.km1), static_cast<long long>(report.cut), report.feasible ? 1 : 0);
    return cli::kExitFailure;
  }
  if (!report.feasible) {
    std::fprintf(stderr, "hgpart: infeasible: %s\n", report.infeasible_reason.c_str());
    return kExitInfeasible;
  }
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "hgpart: error: %s\n\n%s", e.what(), makeParser().usage().c_str());
    return cli::kExitUsage;
  } catch (const hgp::ParseError& e) {
    std::fprintf(stderr, "hgpart: error: %s\n", e.what());
    return cli::kExitUsage;
  } catch (const hgp::WriteError& e) {
    std::fprintf(stderr, "hgpart: error: %s\n", e.what());
    return cli::kExitUsage;
  } catch (const std::invalid_argument& e) {  // options or fixed parts the partitioner rejects
    std::fprintf(stderr, "hgpart: error: %s\n", e.what());
    return cli::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hgpart: internal error: %s\n", e.what());
    return cli::kExitFailure;
  }
}
