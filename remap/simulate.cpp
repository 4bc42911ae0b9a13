// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The simulation loop, in the order of thesis chapter 6: view-independent preprocessing once,
// then per frame work load, hypergraph, partition, and the metrics of the resulting plan.
#include "remap/simulate.h"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <stdexcept>

#include "remap/chunks.h"
#include "remap/metrics.h"
#include "remap/remap_hypergraph.h"
#include "remap/replica_window.h"
#include "renderer/render.h"
#include "renderer/transfer_function.h"
#include "renderer/traversal.h"

namespace remap {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A plan's record: what the model saw, the balance it reached (on the estimate, and on the true
// intersections when measured) and what its regions make each cluster cost.
SimulationRecord recordOf(const FramePlan& plan, const ClusterRanks& holders, const Clustering& clustering,
                          std::span<const std::uint32_t> intersections, Rank k) {
  SimulationRecord r;
  r.k = k;
  const RemapHypergraph& rh = plan.hypergraph;
  r.g = rh.grid.g;
  r.screen_cells = rh.numScreenVertices();
  r.nets = rh.numNets();
  r.pins = static_cast<std::int64_t>(rh.pins.size());
  r.li_est = plan.li_est;
  if (!intersections.empty()) {
    double lost = 0.0;
    r.li_true = loadImbalance(rankLoads(intersections, plan.assignment.pixel_rank, k, &lost));
    r.lost_samples = static_cast<std::int64_t>(lost);
  }
  r.tvoc_bytes = plan.tvoc_bytes;
  for (ClusterId c = 0; c < clustering.numClusters(); ++c) {
    const auto covered = plan.coverage.of(c);
    if (covered.empty()) continue;
    const std::int64_t bytes = clustering.clusters[c].bytes;
    r.visible_bytes += bytes;
    r.visible_bytes_by_regions[std::min<size_t>(covered.size(), 5) - 1] += bytes;
    const auto held = holders.of(c);
    if (std::any_of(held.begin(), held.end(),
                    [&](Rank h) { return std::find(covered.begin(), covered.end(), h) != covered.end(); }))
      r.local_bytes += bytes;
  }
  r.km1 = plan.assignment.km1;
  r.t_hf = plan.t_hf;
  r.t_hp = plan.t_hp;
  return r;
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
  for (const pvr::ViewAngles& v : pvr::viewSequence(options.path, options.view, options.frames, options.rotate_deg))
    cameras.push_back(pvr::Camera::fitted(bounds, options.width, options.height, v));
  return cameras;
}

std::vector<SimulationRecord> simulate(const pvr::TetMesh& mesh, const SimulationOptions& options) {
  return simulate(mesh, options, prepareSimulation(mesh, options));
}

std::vector<SimulationRecord> simulate(const pvr::TetMesh& mesh, const SimulationOptions& options,
                                       const SimulationSetup& setup) {
  if (options.frames < 1) throw std::invalid_argument("simulate: frames must be >= 1");
  const Rank k = options.k;
  std::vector<SimulationRecord> records;
  bool need_render = options.true_load;
  for (WorkloadScheme s : options.schemes) need_render |= s == WorkloadScheme::kExact;
  const pvr::TransferFunction tf = pvr::TransferFunction::preset("default");
  // The truth render's view-independent inputs, decided once rather than in every frame's render.
  pvr::RenderOptions truth_options;
  truth_options.count_intersections = true;
  truth_options.threads = options.plan.partition.threads;  // the same counts on any number of threads
  // The work load reads the cells as the renderer does, so it needs the flags too.
  const std::vector<std::uint8_t> inverted = pvr::invertedCells(mesh);
  if (need_render) {
    truth_options.convex = pvr::boundaryIsConvex(mesh);
    truth_options.inverted = std::span<const std::uint8_t>(inverted);
  }
  // Each model's frames leave their own replicas: one window per model.
  const ReplicaPolicy policy{options.keep_replicas, options.replica_frames, 0, options.release_owned};
  std::vector<ReplicaWindow> windows(options.models.size(), ReplicaWindow(setup.owner, policy));
  std::vector<std::vector<Rank>> last_regions(options.models.size());  // each model's last pixel map
  const std::vector<pvr::ViewAngles> views = pvr::viewSequence(options.path, options.view, options.frames, options.rotate_deg);
  const std::vector<pvr::Camera> cameras = sequenceCameras(options, options.camera_bounds.value_or(mesh.bounds()));

  for (int f = 0; f < options.frames; ++f) {
    const pvr::Camera& camera = cameras[f];
    std::vector<std::uint32_t> intersections;
    if (need_render) {
      intersections =
          pvr::render(mesh, camera, tf, truth_options, pvr::PixelSet::fullFrame(options.width, options.height))
              .intersections;
    }
    for (WorkloadScheme scheme : options.schemes) {
      const auto start = std::chrono::steady_clock::now();
      const Workload workload = computeWorkload(mesh, setup.clustering, camera, scheme, intersections, inverted);
      const double t_wlc = secondsSince(start);
      for (size_t m = 0; m < options.models.size(); ++m) {
        PlanOptions plan_options = options.plan;
        plan_options.model = options.models[m];
        HypergraphObserver observe;
        if (options.on_hp1_hypergraph && plan_options.model == Model::kHp1)
          observe = [&](const RemapHypergraph& rh, const ClusterRanks& holders) {
            options.on_hp1_hypergraph(f, scheme, toOnePhaseHypergraph(rh, holders, k));
          };
        const ClusterRanks& holders = windows[m].holders();
        FrameInputs in{workload, setup.clustering, holders, k};
        in.last_pixel_rank = last_regions[m];
        FramePlan plan = planFrame(in, plan_options, observe);
        SimulationRecord r = recordOf(plan, holders, setup.clustering, intersections, k);
        r.model = plan_options.model;
        r.frame = f;
        r.scheme = scheme;
        r.azimuth = views[f].azimuth;
        r.elevation = views[f].elevation;
        r.zoom = views[f].zoom;
        if (plan.chosen >= 0) r.chosen = plan.candidates[plan.chosen].name;
        r.li_bound = plan.chosen >= 0 ? plan.li_bound : -1.0;
        r.t_wlc = t_wlc;
        const ClusterRanks after = windows[m].volumesAfter(plan.coverage);
        r.held_bytes.assign(static_cast<size_t>(k), 0);
        for (ClusterId c = 0; c < setup.clustering.numClusters(); ++c) {
          r.mesh_bytes += setup.clustering.clusters[c].bytes;
          for (Rank h : after.of(c)) r.held_bytes[h] += setup.clustering.clusters[c].bytes;
        }
        if (options.keep_regions) r.pixel_rank = plan.assignment.pixel_rank;
        records.push_back(std::move(r));
        // With several schemes each is measured from the same holders; the last one's regions are
        // what the next frame holds.
        if (scheme == options.schemes.back()) {
          windows[m].advance(std::move(plan.coverage));
          last_regions[m] = std::move(plan.assignment.pixel_rank);
        }
      }
    }
  }
  return records;
}

void printJson(std::ostream& out, const SimulationRecord& r) {
  const auto flags = out.flags();
  const auto precision = out.precision();
  out << std::setprecision(6);
  out << "{\"frame\":" << r.frame << ",\"K\":" << r.k << ",\"model\":\"" << modelName(r.model) << "\",\"scheme\":\""
      << workloadSchemeName(r.scheme) << "\",\"azimuth\":" << r.azimuth << ",\"elevation\":" << r.elevation << ",\"zoom\":" << r.zoom << ",\"g\":" << r.g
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
  out << ",\"chosen\":";
  if (!r.chosen.empty()) out << "\"" << r.chosen << "\"";
  else out << "null";
  out << ",\"mesh_bytes\":" << r.mesh_bytes << ",\"held_bytes\":[";
  for (size_t i = 0; i < r.held_bytes.size(); ++i) out << (i ? "," : "") << r.held_bytes[i];
  out << "]";
  out << ",\"li_bound\":";
  if (r.li_bound >= 0.0) out << r.li_bound;
  else out << "null";
  out << ",\"t_wlc\":" << r.t_wlc << ",\"t_hf\":" << r.t_hf << ",\"t_hp\":" << r.t_hp << "}\n";
  out.flags(flags);
  out.precision(precision);
}

}  // namespace remap
