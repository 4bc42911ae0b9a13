// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// hgpart: the standalone partitioner CLI. Reads an hMETIS `.hgr` (optionally a `.fix`), or builds
// the remap demo hypergraph with --demo, partitions it with hgp::partition for km1 or cut and
// reports both, and balance, recomputed from scratch rather than trusted from the partitioner.
// Output is a short human summary, or with --json exactly one JSON object on stdout (for scripts
// such as bench/partitioner_bench.py); warnings and errors always go to stderr. The flags are
// KaHyPar's where it has them (-h FILE, -k, -e, -o km1|cut, -m, -f, --seed, -t, -w, --preset-type
// as Mt-KaHyPar spells it), so that its users' command lines work; -h is therefore the input and
// --help the help.
//
// Exit codes: 0 feasible partition, 3 partition produced but not within ε, 2 bad flag, bad input
// or out of memory (one line naming file, line and reason), 1 internal error (the partitioner misbehaved).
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
  cli::Parser parser("hgpart", {"-h FILE.hgr -k K [-e EPS] [-o km1|cut] [options]",
                                "FILE.hgr -k K [-e EPS] [-o km1|cut] [options]",
                                "--demo [-k K] [options]          (a built-in remap hypergraph, no file needed)",
                                "--help | --version"});
  parser.addValue("h", "hypergraph", "FILE.hgr", "input hypergraph in hMETIS format (or give it as the first argument)");
  parser.setMissingValueHint("hypergraph", "-h takes the hypergraph file, as in KaHyPar; --help prints the help");
  parser.addValue("k", "blocks", "K", "number of parts (required with an input file)", "8 with --demo");
  parser.addValue("e", "epsilon", "EPS", "allowed imbalance: every part weighs at most (1+EPS)*ceil(W/K)", "0.03");
  parser.addValue("o", "objective", "km1|cut",
                  "objective to minimize: km1 = sum of c(n)*(lambda(n)-1), cut = sum of c(n) over cut nets", "km1");
  parser.addValue("m", "mode", "recursive|direct",
                  "recursive: bisect the input, then each half; direct: coarsen the input once, partition the coarsest level, refine K-way on the way up (faster for large K on large inputs); both end with K-way refinement", "recursive");
  parser.addValue("f", "fixed", "FILE.fix", "fixed vertices: |V| lines of -1 (free) or a part in [0, K)");
  parser.addAlias("fixed", "fix");
  parser.addAlias("fixed", "fixed-vertices");
  parser.addValue("", "seed", "S", "random seed; the same seed gives the same partition", "1");
  parser.addValue("t", "threads", "N", "threads for the runs and halves of each bisection (the partition is the same for any N)", "1");
  parser.addValue("", "preset-type", "P", "fast, default or quality", "default");
  parser.addAlias("preset-type", "preset");
  parser.addBoolean("w", "write-partition",
                    "write the partition to FILE.hgr.part<K>.epsilon<EPS>.seed<S>.hgpart (-w, -w 1 or -w true)");
  parser.addAlias("write-partition", "write-partition-file");
  parser.addValue("", "partition-file", "PATH", "write the partition to PATH, one 0-based part per line");
  parser.addAlias("partition-file", "output");
  parser.addSwitch("", "json", "print exactly one JSON object on stdout instead of the summary");
  parser.addSwitch("", "demo",
                   "partition a built-in " + std::to_string(kDemoWidth) + "x" + std::to_string(kDemoHeight) +
                       " remap hypergraph (screen cells, clusters, fixed processors); needs no file");
  parser.addSwitch("", "version", "print the version and exit");
  parser.addSwitch("", "help", "print this help and exit");
  return parser;
}

struct Settings {
  std::optional<std::string> input;  // empty with --demo
  std::optional<std::string> fix_file;
  std::vector<std::string> partition_files;  // --partition-file, then -w's name
  hgp::Options options;
  bool json = false;
};

// KaHyPar's name for the partition of -w, with our suffix: EPS as the user wrote it.
std::string writtenPartitionName(const std::string& input, const hgp::Options& options, const std::string& epsilon_text) {
  return input + ".part" + std::to_string(options.k) + ".epsilon" + epsilon_text + ".seed" + std::to_string(options.seed) +
         ".hgpart";
}

Settings settingsFrom(const cli::Args& args) {
  Settings s;
  const bool demo = args.has("demo");
  const auto& positional = args.positional();
  std::optional<std::string> input = args.value("hypergraph");
  if (input && !positional.empty())
    throw cli::UsageError("the input is given twice: -h " + *input + " and '" + positional[0] + "'");
  if (!input && !positional.empty()) input = positional[0];
  if (positional.size() > 1) throw cli::UsageError("unexpected argument '" + positional[1] + "'");
  if (demo && input) throw cli::UsageError("--demo takes no input file, got '" + *input + "'");
  if (!demo && !input) throw cli::UsageError("no input file (give -h FILE.hgr, or --demo)");
  s.input = input;
  if (!demo && !args.has("blocks")) throw cli::UsageError("-k K is required with an input file");
  if (demo && args.has("fixed")) throw cli::UsageError("-f cannot be used with --demo: the demo fixes its processors itself");
  if (demo && args.enabled("write-partition"))
    throw cli::UsageError("-w writes next to the input file and --demo has none: use --partition-file PATH");

  const std::int64_t k = args.integer("blocks", kDemoK);
  if (k < 1 || k > hgp::kMaxParts)
    throw cli::UsageError("-k: K must be in [1, " + std::to_string(hgp::kMaxParts) + "], got " + std::to_string(k));
  s.options.k = static_cast<hgp::PartId>(k);
  s.options.epsilon = args.real("epsilon", 0.03);
  if (s.options.epsilon < 0) throw cli::UsageError("-e: EPS must be >= 0, got " + *args.value("epsilon"));
  s.options.seed = args.unsignedInteger("seed", 1);
  const std::string objective = args.string("objective", "km1");
  const auto parsed_objective = hgp::parseObjective(objective);
  if (!parsed_objective)
    throw cli::UsageError("-o: unknown objective '" + objective +
                          "' (expected km1 or cut; -o no longer names the output file: use --partition-file PATH)");
  s.options.objective = *parsed_objective;
  const std::string mode = args.string("mode", "recursive");
  const auto parsed_mode = hgp::parseMode(mode);
  if (!parsed_mode) throw cli::UsageError("-m: unknown mode '" + mode + "' (expected recursive or direct)");
  s.options.mode = *parsed_mode;
  const std::string preset = args.string("preset-type", "default");
  const auto parsed = hgp::parsePreset(preset);
  if (!parsed) throw cli::UsageError("--preset-type: unknown preset '" + preset + "' (expected fast, default or quality)");
  s.options.preset = *parsed;
  const std::int64_t threads = args.integer("threads", 1);
  if (threads < 1 || threads > 1024) throw cli::UsageError("--threads: N must be in [1, 1024], got " + std::to_string(threads));
  s.options.threads = static_cast<int>(threads);
  s.fix_file = args.value("fixed");
  if (const auto path = args.value("partition-file")) s.partition_files.push_back(*path);
  if (args.enabled("write-partition"))
    s.partition_files.push_back(writtenPartitionName(*s.input, s.options, args.string("epsilon", "0.03")));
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
  out += ", \"objective\": " + cli::jsonString(hgp::objectiveName(s.options.objective));
  out += ", \"mode\": " + cli::jsonString(hgp::modeName(s.options.mode));
  out += ", \"km1\": " + std::to_string(r.km1);
  out += ", \"cut\": " + std::to_string(r.cut);
  out += ", \"imbalance\": " + cli::jsonNumber(r.imbalance);
  out += std::string(", \"feasible\": ") + (r.feasible ? "true" : "false");
  out += ", \"infeasible_reason\": " + cli::jsonString(r.infeasible_reason);
  out += ", \"time_s\": " + cli::jsonNumber(r.time_s);
  out += ", \"read_s\": " + cli::jsonNumber(r.read_s);
  out += ", \"fixed_vertices\": " + std::to_string(hg.numFixedVertices());
  out += ", \"partition_files\": [";
  for (size_t i = 0; i < s.partition_files.size(); ++i) out += (i ? ", " : "") + cli::jsonString(s.partition_files[i]);
  out += "], \"warnings\": [";
  for (size_t i = 0; i < inst.warnings.size(); ++i) out += (i ? ", " : "") + cli::jsonString(inst.warnings[i]);
  out += "]}\n";
  std::fputs(out.c_str(), stdout);
}

void printSummary(const Settings& s, const Instance& inst, const Report& r) {
  const hgp::Hypergraph& hg = inst.hg;
  std::printf("instance   %s: |V| = %d, |E| = %d, pins = %lld, fixed vertices = %d\n", inst.name.c_str(),
              hg.numVertices(), hg.numNets(), static_cast<long long>(hg.numPins()), hg.numFixedVertices());
  std::printf("options    k = %d, eps = %s, seed = %llu, preset = %s, objective = %s, mode = %s\n", s.options.k,
              cli::jsonNumber(s.options.epsilon).c_str(), static_cast<unsigned long long>(s.options.seed),
              hgp::presetName(s.options.preset), hgp::objectiveName(s.options.objective), hgp::modeName(s.options.mode));
  std::printf("km1        %lld\ncut        %lld\n", static_cast<long long>(r.km1), static_cast<long long>(r.cut));
  std::printf("imbalance  %.4f (%s)\n", r.imbalance, r.feasible ? "feasible" : "INFEASIBLE");
  std::printf("time       read %.3f s, partitioning %.3f s\n", r.read_s, r.time_s);
  for (const std::string& path : s.partition_files) std::printf("written    %s\n", path.c_str());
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
  if (args.has("version")) {
    std::printf("hgpart %s\n", PVR_VERSION);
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

  for (const std::string& path : s.partition_files) hgp::writePartition(path, result.parts);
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
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "hgpart: error: out of memory (the hypergraph or K is larger than this machine holds)\n");
    return cli::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hgpart: internal error: %s\n", e.what());
    return cli::kExitFailure;
  }
}
