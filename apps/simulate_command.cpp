// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "apps/simulate_command.h"

#include "apps/frame_names.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "partitioner/hmetis_io.h"
#include "remap/region_map.h"
#include "remap/simulate.h"
#include "renderer/mesh/vtu_writer.h"
#include "renderer/visibility.h"

namespace simulate_command {

namespace {

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// The remap parsers throw std::invalid_argument on unknown names; say which flag was wrong.
template <typename F>
auto parseFlag(const std::string& flag, const std::string& text, F&& parse) {
  try {
    return parse(text);
  } catch (const std::exception& e) {
    throw cli::UsageError("--" + flag + ": " + e.what());
  }
}

}  // namespace

void addFlags(cli::Parser& parser) {
  parser.addValue("", "simulate", "K", "run the remap for K virtual processors in one process (no MPI)");
  parser.addValue("", "frames", "F", "frames of the view sequence", "12");
  parser.addValue("", "rotate", "DEG", "the view path's step per frame (degrees; zoom: percent)", "30");
  parser.addValue("", "path", "P",
                  "view path of the frames: turntable (the azimuth turns by --rotate), orbit (and the elevation swings "
                  "+-30 deg once a turn), zoom (the zoom grows --rotate percent a frame) or walk[:SEED] (a seeded random "
                  "walk of azimuth, elevation and zoom steps up to --rotate, as a dragged mouse makes)", "turntable");
  parser.addValue("", "model", "LIST",
                  "remap models: auto (the least migration among jagged, hp1 and the last regions within jagged's "
                  "balance + --li-slack), hp1, hp2, jagged, jagged-grid, bands (--simulate: a list; mpirun: one, "
                  "default auto)", "auto,hp1,hp2,jagged");
  parser.addValue("", "li-slack", "S",
                  "--model auto: how much more estimated load imbalance than jagged's a candidate may have "
                  "(--simulate, mpirun)", "0.005");
  parser.addValue("", "scheme", "LIST",
                  "work-load schemes: cluster-box, cell-box, inside-outside, exact (--simulate, mpirun)", "inside-outside");
  parser.addValue("", "cells", "N", "target number of loaded screen cells (--simulate, mpirun)", "450");
  parser.addValue("", "clusters", "C",
                  "clusters per processor, or one per 4096 cells of its chunk where that is more (--simulate, mpirun)",
                  "100");
  parser.addValue("", "distribution", "nca|sca", "static cluster distribution (--simulate, mpirun)", "sca");
  parser.addValue("", "eps", "E", "allowed load imbalance of the partition (--simulate, mpirun)", "0.05");
  parser.addSwitch("", "drop-replicas",
                   "ranks drop the clusters a frame sent them, so the next frame sends again what it needs (the "
                   "thesis's model; default: a rank keeps the last frame's replicas and receives only what it lacks) "
                   "(--simulate, mpirun)");
  parser.addValue("", "replica-frames", "N",
                  "a rank keeps what the last N frames sent it and the models count it as held: less migration, "
                  "more memory (--simulate, mpirun)", "1");
  parser.addSwitch("", "release-owned",
                   "a rank passes a cluster it owns to a rank whose region needs it when its own region no longer "
                   "does, so what each rank holds follows its regions, not its first chunk: less memory a rank, "
                   "more migration when a region comes back (--simulate, mpirun; not with --drop-replicas)");
  parser.addSwitch("", "uniform-grid",
                   "screen cells of g x g pixels only (the thesis's grid; default: jagged's cut lines are added, so "
                   "that hp1 can start from jagged itself) (--simulate, mpirun)");
  parser.addValue("", "jagged-stripes", "P",
                  "p of jagged's p x q regions, for jagged, hp1's jagged start and the aligned grid; K makes K "
                  "horizontal bands, which a turntable (--rotate) at elevation 0 barely moves (default 0: the largest "
                  "divisor of K not above sqrt K) (--simulate, mpirun)", "0");
  parser.addSwitch("", "band-start",
                   "hp1 starts from K horizontal bands cut where they migrate least (as --model bands does) and its "
                   "grid takes their cuts; for a turntable at elevation 0; needs hp1 and the aligned grid "
                   "(--simulate, mpirun)");
  parser.addValue("", "band-eps", "E",
                  "with --band-start: balance bound of those bands (default: --eps); looser lets the cuts stay where "
                  "the data is while hp1 still meets --eps; --model bands itself uses --eps (--simulate, mpirun)");
  parser.addSwitch("", "no-two-phase-start",
                   "hp1 starts from jagged alone, not also from the two-phase solution (with --jagged-stripes K: "
                   "keeps the bands) (--simulate, mpirun)");
  parser.addSwitch("", "no-true-load", "skip the per-frame render that measures li_true (--simulate)");
  parser.addValue("", "dump-hypergraph", "PATTERN.hgr",
                  "--simulate: write each frame's hypergraph hp1 partitions (hMETIS fmt 11, processor vertices of "
                  "weight 0 last) and beside it PATTERN.fix fixing them; a pattern with one integer field for the "
                  "frame (with several schemes _SCHEME is added to the name)");
  parser.addValue("", "threads", "N",
                  "threads of the partitioner's recursive bisection and of --simulate's per-frame render (the "
                  "partition and the image are the same for any N; --simulate: default the machine's cores; mpirun: "
                  "per rank, default 1); without mpirun or --simulate, threads rendering the frame (default the "
                  "machine's cores; --error-report renders on one)");
}

bool requested(const cli::Args& args) { return args.has("simulate"); }

pvr::ViewPath viewPathFlag(const cli::Args& args) {
  return parseFlag("path", args.string("path", "turntable"), pvr::parseViewPath);
}

RemapFlags remapFlags(const cli::Args& args, const std::string& default_models, int default_threads, remap::Rank k) {
  RemapFlags f;
  for (const auto& m : splitList(args.string("model", default_models)))
    f.models.push_back(parseFlag("model", m, remap::parseModel));
  for (const auto& s : splitList(args.string("scheme", "inside-outside")))
    f.schemes.push_back(parseFlag("scheme", s, remap::parseWorkloadScheme));
  if (f.models.empty()) throw cli::UsageError("--model: no model given");
  if (f.schemes.empty()) throw cli::UsageError("--scheme: no scheme given");
  const std::int64_t cells = args.integer("cells", 450);
  if (cells < 3 || cells > 1 << 24) throw cli::UsageError("--cells: N must be in [3, 16777216]");
  f.plan.target_cells = static_cast<int>(cells);
  const std::int64_t clusters = args.integer("clusters", 100);
  if (clusters < 1 || clusters > 1 << 24) throw cli::UsageError("--clusters: C must be in [1, 16777216]");
  f.clusters.clusters_per_chunk = static_cast<int>(clusters);
  f.distribution = parseFlag("distribution", args.string("distribution", "sca"), remap::parseDistribution);
  f.keep_replicas = !args.has("drop-replicas");
  const std::int64_t replica_frames = args.integer("replica-frames", 1);
  if (replica_frames < 1 || replica_frames > 64)
    throw cli::UsageError("--replica-frames: N must be in 1..64, got " + std::to_string(replica_frames));
  if (replica_frames > 1 && !f.keep_replicas) throw cli::UsageError("--replica-frames: not with --drop-replicas");
  f.replica_frames = static_cast<int>(replica_frames);
  f.release_owned = args.has("release-owned");
  if (f.release_owned && !f.keep_replicas) throw cli::UsageError("--release-owned: not with --drop-replicas");
  f.plan.align_grid = !args.has("uniform-grid");
  f.plan.auto_li_slack = args.real("li-slack", 0.005);
  if (!(f.plan.auto_li_slack >= 0.0 && f.plan.auto_li_slack < 10.0))
    throw cli::UsageError("--li-slack: S must be in [0, 10)");
  f.plan.partition.epsilon = args.real("eps", 0.05);
  if (!(f.plan.partition.epsilon >= 0.0 && f.plan.partition.epsilon < 10.0)) throw cli::UsageError("--eps: E must be in [0, 10)");
  const std::int64_t threads = args.integer("threads", default_threads);
  if (threads < 1 || threads > 1024) throw cli::UsageError("--threads: N must be in [1, 1024]");
  f.plan.partition.threads = static_cast<int>(threads);
  const std::int64_t stripes = args.integer("jagged-stripes", 0);
  if (stripes < 0 || (stripes > 0 && k % stripes != 0))
    throw cli::UsageError("--jagged-stripes: P must be 0 or divide K = " + std::to_string(k) + ", got " +
                          std::to_string(stripes));
  f.plan.partition.jagged_stripes = static_cast<remap::Rank>(stripes);
  f.plan.partition.two_phase_start = !args.has("no-two-phase-start");
  f.plan.partition.band_start = args.has("band-start");
  if (args.has("band-eps")) {
    if (!f.plan.partition.band_start) throw cli::UsageError("--band-eps: only with --band-start");
    f.plan.partition.band_epsilon = args.real("band-eps", 0.0);
    if (!(f.plan.partition.band_epsilon > 0.0 && f.plan.partition.band_epsilon < 10.0))
      throw cli::UsageError("--band-eps: E must be in (0, 10)");
  }
  if (f.plan.partition.band_start) {
    if (std::find(f.models.begin(), f.models.end(), remap::Model::kHp1) == f.models.end())
      throw cli::UsageError("--band-start: starts hp1, which --model does not include");
    if (!f.plan.align_grid) throw cli::UsageError("--band-start: aligns hp1's grid to the bands, not with --uniform-grid");
  }
  return f;
}

int run(const cli::Args& args, const pvr::TetMesh& whole, const pvr::ViewAngles& view, int width, int height,
        bool json, const std::string& regions, const pvr::TransferFunction* tf, std::optional<pvr::ValueRange> range) {
  remap::SimulationOptions o;
  const std::int64_t k = args.integer("simulate", 0);
  if (k < 1 || k > 1 << 20) throw cli::UsageError("--simulate: K must be in [1, 1048576], got " + std::to_string(k));
  o.k = static_cast<remap::Rank>(k);
  o.frames = static_cast<int>(args.integer("frames", 12));
  if (o.frames < 1) throw cli::UsageError("--frames: F must be at least 1");
  o.rotate_deg = args.real("rotate", 30.0);
  o.path = viewPathFlag(args);
  o.view = view;
  o.width = width;
  o.height = height;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const RemapFlags flags = remapFlags(args, "auto,hp1,hp2,jagged", cores, o.k);
  o.models = flags.models;
  o.schemes = flags.schemes;
  o.clusters = flags.clusters;
  o.distribution = flags.distribution;
  o.plan = flags.plan;
  o.true_load = !args.has("no-true-load");
  if (args.has("dump-hypergraph")) {
    const std::string pattern = args.string("dump-hypergraph", "");
    if (std::filesystem::path(pattern).extension() != ".hgr")
      throw cli::UsageError("--dump-hypergraph: expected a .hgr name or pattern, got '" + pattern + "'");
    frame_names::checkPattern(pattern, "--dump-hypergraph");
    if (std::find(o.models.begin(), o.models.end(), remap::Model::kHp1) == o.models.end())
      throw cli::UsageError("--dump-hypergraph: writes hp1's hypergraph, which --model does not include");
    const bool several_schemes = o.schemes.size() > 1;
    o.on_hp1_hypergraph = [pattern, several_schemes, frames = o.frames](int frame, remap::WorkloadScheme scheme,
                                                                       const hgp::Hypergraph& hg) {
      std::filesystem::path hgr = frame_names::frameName(pattern, static_cast<size_t>(frame), frames);
      if (several_schemes) {
        hgr = hgr.parent_path() / hgr.stem();
        hgr += std::string("_") + remap::workloadSchemeName(scheme) + ".hgr";
      }
      hgp::writeHgr(hg, hgr.string());  // both through a temporary file and a rename
      hgp::writePartition(std::filesystem::path(hgr).replace_extension(".fix").string(), hg.fixedParts());
    };
  }

  o.keep_regions = !regions.empty();
  o.keep_replicas = flags.keep_replicas;
  o.replica_frames = flags.replica_frames;
  o.release_owned = flags.release_owned;
  // As under mpirun, the cells the transfer function makes fully transparent are not simulated
  // (no rank would render or migrate them); the camera keeps the whole mesh's box.
  std::optional<pvr::SubMesh> visible_part;
  if (tf) visible_part = pvr::visiblePart(whole, *tf, range.value_or(whole.valueRange()), static_cast<size_t>(o.k));
  if (visible_part) o.camera_bounds = whole.bounds();
  const pvr::TetMesh* volume = visible_part ? &visible_part->mesh : &whole;
  const pvr::TetMesh& mesh = *volume;
  const remap::SimulationSetup setup = remap::prepareSimulation(mesh, o);
  if (args.has("write-mesh")) {
    // The simulated cells with their cluster and the rank whose chunk holds the cluster.
    std::vector<double> cluster(setup.clustering.cluster_of_cell.begin(), setup.clustering.cluster_of_cell.end());
    std::vector<double> owner(cluster.size());
    for (size_t c = 0; c < cluster.size(); ++c) owner[c] = setup.owner[setup.clustering.cluster_of_cell[c]];
    const pvr::CellArray arrays[] = {{"cluster", std::move(cluster)}, {"owner", std::move(owner)}};
    pvr::writeVtu(args.string("write-mesh", ""), mesh, arrays);
  }
  auto records = remap::simulate(mesh, o, setup);
  for (remap::SimulationRecord& r : records) {
    if (r.pixel_rank.empty()) continue;
    const std::filesystem::path path = frame_names::frameName(regions, static_cast<size_t>(r.frame), o.frames);
    std::filesystem::path with_model = path.parent_path() / path.stem();
    with_model += std::string("_") + remap::modelName(r.model) + "_" + remap::workloadSchemeName(r.scheme) +
                  path.extension().string();
    remap::writeRegionMap(with_model, r.pixel_rank, width, height, pvr::Image());
    r.pixel_rank = {};
  }
  if (json) {
    for (const auto& r : records) remap::printJson(std::cout, r);
    return cli::kExitOk;
  }
  std::cout << "simulate: K = " << o.k << ", ";
  if (volume != &whole) std::cout << mesh.numCells() << " of " << whole.numCells() << " cells visible, ";
  std::cout << setup.clustering.numClusters() << " clusters ("
            << setup.t_cluster << " s), " << o.frames << " frames of " << o.rotate_deg << " deg\n";
  // held: the mean over ranks of the share of the mesh's cluster bytes a rank holds after the remap.
  std::cout << "frame  model        scheme          cells   nets  li_est  li_true  tvoc_MB   held   t_wlc    t_hf    t_hp\n";
  for (const auto& r : records) {
    double held = 0.0;
    for (std::int64_t b : r.held_bytes) held += static_cast<double>(b);
    held = r.mesh_bytes > 0 && !r.held_bytes.empty() ? held / static_cast<double>(r.held_bytes.size()) / r.mesh_bytes : 0.0;
    char line[256];
    std::snprintf(line, sizeof line, "%5d  %-11s  %-14s %6lld %6lld  %6.3f  %7.3f  %7.2f  %5.3f  %6.3f  %6.3f  %6.3f\n",
                  r.frame, remap::modelName(r.model), remap::workloadSchemeName(r.scheme),
                  static_cast<long long>(r.screen_cells), static_cast<long long>(r.nets), r.li_est, r.li_true,
                  r.tvoc_bytes / 1e6, held, r.t_wlc, r.t_hf, r.t_hp);
    std::cout << line;
  }
  return cli::kExitOk;
}

}  // namespace simulate_command
