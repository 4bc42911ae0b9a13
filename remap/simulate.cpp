// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The simulation loop, in the order of thesis chapter 6: view-independent preprocessing once,
// then per frame work load, hypergraph, partition, and the metrics of the resulting plan.
#include "remap/simulate.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <iomanip>
#include <map>
#include <optional>
#include <stdexcept>

#include "remap/bands.h"
#include "remap/chunks.h"
#include "remap/metrics.h"
#include "remap/remap_hypergraph.h"
#include "remap/screen_grid.h"
#include "renderer/render.h"
#include "renderer/transfer_function.h"
#include "renderer/traversal.h"

namespace remap {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

SimulationSetup prepareSimulation(const pvr::TetMesh& mesh, const SimulationOptions& options) {
  if (options.k < 1) throw std::invalid_argument("simulate: K must be >= 1");
  const auto start = std::chrono::steady_clock::now();
  SimulationSetup setup;
  const Chunks chunks(mesh.numCells(), options.k);
  setup.clustering = buildClusters(mesh, chunks, options.clusters);
  setup.owner = distributeClusters(setup.clustering, options.k, options.distribution);
  setup.t_cluster = secondsSince(start);
  return setup;
}

std::vector<pvr::Camera> sequenceCameras(const SimulationOptions& options, const pvr::Bounds& bounds) {
  std::vector<pvr::Camera> cameras;
  for (int g = 0; g < options.frames; ++g) {
    pvr::ViewAngles v = options.view;
    v.azimuth += g * options.rotate_deg;
    cameras.push_back(pvr::Camera::fitted(bounds, options.width, options.height, v));
  }
  if (options.fixed_zoom && !cameras.empty()) {
    double u = 0.0, v = 0.0;
    for (const pvr::Camera& c : cameras) u = std::max(u, c.halfWidth()), v = std::max(v, c.halfHeight());
    for (pvr::Camera& c : cameras) c = c.withWindow(u, v);
  }
  return cameras;
}

std::vector<SimulationRecord> simulate(const pvr::TetMesh& mesh, const SimulationOptions& options) {
  return simulate(mesh, options, prepareSimulation(mesh, options));
}

std::vector<SimulationRecord> simulate(const pvr::TetMesh& mesh, const SimulationOptions& options,
                                       const SimulationSetup& setup) {
  if (options.frames < 1) throw std::invalid_argument("simulate: frames must be >= 1");
  if (options.look_ahead < 0) throw std::invalid_argument("simulate: look_ahead must be >= 0");
  const Rank k = options.k;
  std::vector<SimulationRecord> records;
  bool need_render = options.true_load;
  for (WorkloadScheme s : options.schemes) need_render |= s == WorkloadScheme::kExact;
  const pvr::TransferFunction tf = pvr::TransferFunction::preset("default");
  // The truth render's view-independent inputs, decided once rather than in every frame's render.
  pvr::RenderOptions truth_options;
  truth_options.count_intersections = true;
  truth_options.threads = options.model.threads;  // the same counts on any number of threads
  // The work load reads the cells as the renderer does, so it needs the flags too.
  const std::vector<std::uint8_t> inverted = pvr::invertedCells(mesh);
  if (need_render) {
    truth_options.convex = pvr::boundaryIsConvex(mesh);
    truth_options.inverted = std::span<const std::uint8_t>(inverted);
  }
  // Who holds which cluster when a frame starts: the static owners, or with keep_replicas per
  // model also what that model's last frame sent where.
  const ClusterRanks owners = holdersFromOwners(setup.owner);
  std::map<Model, ClusterRanks> holders_now, next_holders;
  std::map<Model, std::deque<ClusterRanks>> earlier;  // each model's last coverages, newest first
  auto holdersOf = [&](Model m) -> const ClusterRanks& {
    const auto it = holders_now.find(m);
    return it == holders_now.end() ? owners : it->second;
  };

  const std::vector<pvr::Camera> cameras = sequenceCameras(options, options.camera_bounds.value_or(mesh.bounds()));

  for (int f = 0; f < options.frames; ++f) {
    pvr::ViewAngles view = options.view;
    view.azimuth += f * options.rotate_deg;
    const pvr::Camera& camera = cameras[f];
    std::vector<std::uint32_t> intersections;
    if (need_render) {
      intersections =
          pvr::render(mesh, camera, tf, truth_options, pvr::PixelSet::fullFrame(options.width, options.height))
              .intersections;
    }
    for (WorkloadScheme scheme : options.schemes) {
      // ---- work load ----
      auto start = std::chrono::steady_clock::now();
      const Workload workload = computeWorkload(mesh, setup.clustering, camera, scheme, intersections, inverted);
      const double t_wlc = secondsSince(start);
      // ---- screen grid and remapping hypergraph ----
      start = std::chrono::steady_clock::now();
      const ScreenGrid grid = remapGrid(workload, k, options.target_cells, options.refine_grid, options.align_grid,
                                        nullptr, options.model.jagged_stripes);
      const RemapHypergraph rh = buildRemapHypergraph(workload, grid, setup.clustering);
      const double t_hf = secondsSince(start);
      // hp1's own hypergraph, where it differs from the others': with band_start its grid takes the
      // cuts of the bands it starts from (their time is charged with them, as its jagged start's);
      // with look-ahead its nets also cover the cells under the clusters' footprints in the next
      // views. Its time is charged to hp1's t_hf alone.
      const bool want_hp1 = std::find(options.models.begin(), options.models.end(), Model::kHp1) != options.models.end();
      ScreenAssignment hp1_bands;
      std::optional<ScreenGrid> band_grid;
      std::optional<RemapHypergraph> rh_hp1;
      double t_hf_hp1 = 0.0;
      const bool band_start = options.model.bandsStartHp1(options.warm_starts);
      if (want_hp1 && (band_start || options.look_ahead > 0)) {
        JaggedCuts band_cuts;
        if (band_start)
          hp1_bands = runBands(workload, setup.clustering, holdersOf(Model::kHp1), k, options.model.bandBound(), &band_cuts);
        start = std::chrono::steady_clock::now();
        if (band_start)
          band_grid.emplace(remapGrid(workload, k, options.target_cells, options.refine_grid, options.align_grid,
                                      nullptr, 0, &band_cuts));
        std::vector<Workload> later;
        for (int g = f + 1; g < std::min(options.frames, f + 1 + options.look_ahead); ++g) {
          // (The exact scheme's footprints are the inside-outside ones: no later truth render.)
          later.push_back(computeWorkload(mesh, setup.clustering, cameras[g],
                                          scheme == WorkloadScheme::kExact ? WorkloadScheme::kInsideOutside : scheme,
                                          {}, inverted));
        }
        rh_hp1.emplace(buildRemapHypergraph(workload, band_grid ? *band_grid : grid, setup.clustering, later));
        t_hf_hp1 = secondsSince(start);
      }
      const RemapHypergraph& rh1 = rh_hp1 ? *rh_hp1 : rh;

      // ---- the models: hp2 and jagged first, since with warm starts they seed hp1 ----
      // hp1's warm starts are always hp2 (with fewer initial tries: runTwoPhaseStart) and jagged
      // (snapped to the grid; exact on an aligned one), whether or not those are requested, so that
      // hp1's result does not depend on the model list; hp1 is charged their time.
      // With replicas kept each model has its own holders (what its last frame left where), and
      // hp1's warm starts are computed on hp1's.
      std::map<std::pair<Model, const ClusterRanks*>, ScreenAssignment> done;
      auto get = [&](Model m, const ClusterRanks& h) -> const ScreenAssignment& {
        auto it = done.find({m, &h});
        if (it != done.end()) return it->second;
        ScreenAssignment a;
        switch (m) {
          case Model::kHp2: a = runHp2(rh, h, k, options.model); break;
          // Jagged cuts again what remapGrid cut the grid by: its t_hp is then its own whole cost.
          case Model::kJagged:
            a = runJagged(workload, setup.clustering, h, k, 1, nullptr, nullptr, options.model.jagged_stripes);
            break;
          case Model::kBands: a = runBands(workload, setup.clustering, h, k, options.model.epsilon); break;
          case Model::kJaggedGrid:
            a = runJagged(workload, setup.clustering, h, k, grid.g, nullptr, nullptr, options.model.jagged_stripes);
            break;
          case Model::kHp1: break;
        }
        return done.emplace(std::make_pair(m, &h), std::move(a)).first->second;
      };
      if (want_hp1) {
        const ClusterRanks& h = holdersOf(Model::kHp1);
        if (options.on_hp1_hypergraph) options.on_hp1_hypergraph(f, scheme, toOnePhaseHypergraph(rh1, h, k));
        const ScreenAssignment none;
        const ScreenAssignment two = options.warm_starts && options.model.two_phase_start
                                         ? runTwoPhaseStart(rh1, h, k, options.model)
                                         : none;
        done.emplace(std::make_pair(Model::kHp1, &h),
                     options.warm_starts
                         ? runHp1Warm(rh1, workload, h, k, options.model, two,
                                      !options.model.jagged_start ? none
                                      : band_start                ? hp1_bands
                                                                  : get(Model::kJagged, h))
                         : runHp1(rh1, h, k, options.model));
      }
      for (size_t m = 0; m < options.models.size(); ++m) {
        const Model model = options.models[m];
        const ClusterRanks& holders = holdersOf(model);
        const ScreenAssignment& a = get(model, holders);
        // ---- metrics from scratch ----
        const ClusterRanks coverage = clusterCoverage(workload, a.pixel_rank, k);
        const ClusterRanks plan = migrationPlan(coverage, holders);
        SimulationRecord r;
        r.frame = f;
        r.k = k;
        r.model = model;
        r.scheme = scheme;
        r.azimuth = view.azimuth;
        const RemapHypergraph& partitioned = model == Model::kHp1 ? rh1 : rh;  // the hypergraph the model saw
        r.g = partitioned.grid.g;
        r.screen_cells = partitioned.numScreenVertices();
        r.nets = partitioned.numNets();
        r.pins = static_cast<std::int64_t>(partitioned.pins.size());
        r.li_est = loadImbalance(rankLoads(workload.pixel_load, a.pixel_rank, k));
        if (!intersections.empty()) {
          double lost = 0.0;
          r.li_true = loadImbalance(rankLoads(intersections, a.pixel_rank, k, &lost));
          r.lost_samples = static_cast<std::int64_t>(lost);
        }
        r.tvoc_bytes = totalVolumeOfCommunication(plan, setup.clustering);
        for (ClusterId c = 0; c < setup.clustering.numClusters(); ++c) {
          const auto covered = coverage.of(c);
          if (covered.empty()) continue;
          r.visible_bytes += setup.clustering.clusters[c].bytes;
          r.visible_bytes_by_regions[std::min<size_t>(covered.size(), 5) - 1] += setup.clustering.clusters[c].bytes;
          const auto held = holders.of(c);
          if (std::any_of(held.begin(), held.end(),
                          [&](Rank h) { return std::find(covered.begin(), covered.end(), h) != covered.end(); }))
            r.local_bytes += setup.clustering.clusters[c].bytes;
        }
        // With several schemes each is measured from the same holders; the last one's regions are
        // what the next frame holds.
        if (options.keep_replicas && scheme == options.schemes.back()) {
          ClusterRanks next = nextHolders(setup.owner, coverage);
          std::deque<ClusterRanks>& past = earlier[model];
          for (const ClusterRanks& cov : past) next = mergeRanks(next, cov);
          past.push_front(coverage);
          while (static_cast<int>(past.size()) >= std::max(1, options.replica_frames)) past.pop_back();
          next_holders[model] = std::move(next);
        }
        r.km1 = a.km1;
        r.t_wlc = t_wlc;
        // Pixel models form no hypergraph; hp1 on a grid of its own is charged that one only.
        const bool pixel_model = model == Model::kJagged || model == Model::kJaggedGrid || model == Model::kBands;
        r.t_hf = pixel_model ? 0.0 : model == Model::kHp1 ? (band_grid ? 0.0 : t_hf) + t_hf_hp1 : t_hf;
        r.t_hp = a.t_hp;
        if (options.keep_regions) r.pixel_rank = a.pixel_rank;
        records.push_back(r);
      }
    }
    for (auto& [model, h] : next_holders) holders_now[model] = std::move(h);
    next_holders.clear();
  }
  return records;
}

void printJson(std::ostream& out, const SimulationRecord& r) {
  const auto flags = out.flags();
  const auto precision = out.precision();
  out << std::setprecision(6);
  out << "{\"frame\":" << r.frame << ",\"K\":" << r.k << ",\"model\":\"" << modelName(r.model) << "\",\"scheme\":\""
      << workloadSchemeName(r.scheme) << "\",\"azimuth\":" << r.azimuth << ",\"g\":" << r.g
      << ",\"screen_cells\":" << r.screen_cells << ",\"nets\":" << r.nets << ",\"pins\":" << r.pins
      << ",\"li_est\":" << r.li_est << ",\"li_true\":";
  if (r.li_true >= 0.0) out << r.li_true;
  else out << "null";
  out << ",\"lost_samples\":" << r.lost_samples << ",\"tvoc_bytes\":" << r.tvoc_bytes << ",\"visible_bytes\":" << r.visible_bytes
      << ",\"local_bytes\":" << r.local_bytes << ",\"visible_bytes_by_regions\":[";
  for (size_t i = 0; i < r.visible_bytes_by_regions.size(); ++i) out << (i ? "," : "") << r.visible_bytes_by_regions[i];
  out << "],\"km1\":";
  if (r.km1 >= 0) out << r.km1;
  else out << "null";
  out << ",\"t_wlc\":" << r.t_wlc << ",\"t_hf\":" << r.t_hf << ",\"t_hp\":" << r.t_hp << "}\n";
  out.flags(flags);
  out.precision(precision);
}

}  // namespace remap
