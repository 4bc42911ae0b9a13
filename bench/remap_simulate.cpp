// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The experiment driver of remap::simulate: what `pvr --simulate K` runs, with the knobs a user does
// not need (the clustering graph's weighting schemes, partitioner settings, warm starts), on the
// default scene or a PLOT3D dataset; one JSON line per frame and model, then the per-model
// averages on stderr. bench/reproduce_thesis.py drives it. Arguments are key=value:
//   mesh=default|comb|bluntfin  k=4  frames=12  rotate=30  az=0  el=0  size=800
//   models=hp1,hp2,jagged,jagged-grid,bands  scheme=inside-outside  cells=450  clusters=100  dist=sca  eps=0.05
//   truth=1  refine=1  vw=1  ew=FA  preset=default|fast|quality  seed=1  fm=0  lp=4  warm=1
//   tries=4 kp=2 bfm=1 (partitioner knobs, 0 = preset)  jstart=1 (hp1's jagged warm start) keep=0 (ranks keep the last frame's replicas) align=0 (jagged's cuts added to the screen grid) hp2start=1 (hp1 also starts from hp2) stries=2 (initial tries of that start) anneal=0 (simulated-annealing moves after hp1's polish) bstart=0 (hp1 starts from the bands model, bands.h, and the grid takes their cuts) beps=0 (those bands' bound, 0 = eps) jp=0 (jagged's stripes p, 0 = the largest divisor of K not above sqrt K; K = horizontal bands) threads=1 (of the recursive bisection)
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "remap/simulate.h"
#include "renderer/generators.h"
#include "renderer/mesh/mesh_io.h"

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  return out;
}

// Parsers for number(): std::stoi and kin as plain functions.
int asInt(const std::string& v, size_t* end) { return std::stoi(v, end); }
double asReal(const std::string& v, size_t* end) { return std::stod(v, end); }
long long asLong(const std::string& v, size_t* end) { return std::stoll(v, end); }
unsigned long long asUnsigned(const std::string& v, size_t* end) {
  if (v.find('-') != std::string::npos) throw std::out_of_range(v);  // std::stoull would wrap it
  return std::stoull(v, end);
}

// The value of `key` as a number through `parse` (std::stoi and kin), or a one-line error naming
// the key when it is not one from its first character to its last.
template <typename Parse>
auto number(std::map<std::string, std::string>& a, const std::string& key, Parse parse) {
  size_t end = 0;
  try {
    const auto value = parse(a[key], &end);
    if (end == a[key].size()) return value;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(key + "=" + a[key] + ": not a number in range");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::map<std::string, std::string> a{{"mesh", "default"}, {"k", "4"}, {"frames", "12"}, {"rotate", "30"},
                                         {"az", "0"}, {"el", "0"}, {"size", "800"}, {"models", "hp1,hp2,jagged"},
                                         {"scheme", "inside-outside"}, {"cells", "450"}, {"clusters", "100"},
                                         {"dist", "sca"}, {"eps", "0.05"}, {"truth", "1"}, {"refine", "1"},
                                         {"vw", "1"}, {"ew", "FA"}, {"preset", "fast"}, {"seed", "1"}, {"fm", "0"}, {"lp", "4"}, {"tries", "4"}, {"kp", "2"}, {"bfm", "1"}, {"warm", "1"}, {"jstart", "1"}, {"keep", "0"}, {"align", "0"}, {"hp2start", "1"}, {"stries", "2"}, {"threads", "1"}, {"rframes", "1"}, {"jp", "0"}, {"bstart", "0"}, {"beps", "0"}, {"anneal", "0"}};
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto eq = arg.find('=');
      if (eq == std::string::npos || !a.count(arg.substr(0, eq))) {
        std::cerr << "remap_simulate: bad argument '" << arg << "' (key=value, keys as in the source header)\n";
        return 2;
      }
      a[arg.substr(0, eq)] = arg.substr(eq + 1);
    }
    const auto start = std::chrono::steady_clock::now();
    pvr::TetMesh mesh;
    const std::filesystem::path dir = std::filesystem::path(PVR_SHARED_DIR) / "datasets" / "plot3d";
    if (a["mesh"] == "default") mesh = pvr::makeDefaultScene();
    else if (a["mesh"] == "comb") mesh = pvr::readMesh({dir / "combxyz.bin", dir / "combq.bin", ""});
    else if (a["mesh"] == "bluntfin") mesh = pvr::readMesh({dir / "bluntfinxyz.bin", dir / "bluntfinq.bin", ""});
    else mesh = pvr::readMesh({a["mesh"], "", ""});
    remap::SimulationOptions o;
    o.k = number(a, "k", asInt);
    o.frames = number(a, "frames", asInt);
    o.rotate_deg = number(a, "rotate", asReal);
    o.view.azimuth = number(a, "az", asReal);
    o.view.elevation = number(a, "el", asReal);
    o.width = o.height = number(a, "size", asInt);
    o.models.clear();
    for (const auto& m : split(a["models"])) o.models.push_back(remap::parseModel(m));
    o.schemes.clear();
    for (const auto& s : split(a["scheme"])) o.schemes.push_back(remap::parseWorkloadScheme(s));
    o.plan.target_cells = number(a, "cells", asInt);
    o.clusters.clusters_per_chunk = number(a, "clusters", asInt);
    o.clusters.vertex = remap::parseVertexWeighting(a["vw"]);
    o.clusters.edge = remap::parseEdgeWeighting(a["ew"]);
    o.distribution = remap::parseDistribution(a["dist"]);
    o.plan.partition.epsilon = number(a, "eps", asReal);
    o.true_load = a["truth"] != "0";
    o.plan.partition.preset = hgp::parsePreset(a["preset"]).value_or(hgp::Preset::Default);
    o.plan.partition.seed = number(a, "seed", asUnsigned);
    o.plan.partition.fm_passes = number(a, "fm", asInt);
    o.plan.partition.lp_passes = number(a, "lp", asInt);
    o.plan.partition.initial_tries = number(a, "tries", asInt);
    o.plan.partition.threads = number(a, "threads", asInt);
    o.plan.partition.start_initial_tries = number(a, "stries", asInt);
    o.plan.partition.kway_passes = number(a, "kp", asInt);
    o.plan.partition.bisection_fm_passes = number(a, "bfm", asInt);
    o.plan.warm_starts = a["warm"] != "0";
    o.plan.partition.jagged_start = a["jstart"] != "0";
    o.keep_replicas = a["keep"] != "0";
    o.plan.align_grid = a["align"] != "0";
    o.plan.partition.two_phase_start = a["hp2start"] != "0";
    o.plan.partition.jagged_stripes = number(a, "jp", asInt);
    o.plan.partition.band_start = a["bstart"] != "0";
    o.plan.partition.band_epsilon = number(a, "beps", asReal);
    o.plan.partition.anneal_moves = number(a, "anneal", asLong);
    o.replica_frames = number(a, "rframes", asInt);
    o.plan.refine_grid = a["refine"] != "0";
    const double t_load = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const remap::SimulationSetup setup = remap::prepareSimulation(mesh, o);
    std::cerr << "mesh " << mesh.numCells() << " cells (load " << t_load << " s), " << setup.clustering.numClusters()
              << " clusters (" << setup.clustering.disconnected_found << " disconnected, "
              << setup.clustering.gathered_clusters << " gathered) in " << setup.t_cluster << " s\n";
    const auto records = remap::simulate(mesh, o, setup);
    struct Sum { double li_est = 0, li_true = 0, tvoc = 0, vis = 0, local = 0, t_hp = 0, t_wlc = 0, t_hf = 0, cells = 0, nets = 0; int n = 0; };
    std::map<std::string, Sum> sums;
    for (const auto& r : records) {
      remap::printJson(std::cout, r);
      Sum& s = sums[std::string(remap::modelName(r.model)) + "/" + remap::workloadSchemeName(r.scheme)];
      s.vis += r.visible_bytes, s.local += r.local_bytes, s.li_est += r.li_est, s.li_true += r.li_true, s.tvoc += r.tvoc_bytes, s.t_hp += r.t_hp;
      s.t_wlc += r.t_wlc, s.t_hf += r.t_hf, s.cells += r.screen_cells, s.nets += r.nets, ++s.n;
    }
    for (const auto& [name, s] : sums) {
      std::cerr << name << " K=" << o.k << ": li_est " << s.li_est / s.n << " li_true " << s.li_true / s.n
                << " tvoc_MB " << s.tvoc / s.n / 1e6 << " visible_MB " << s.vis / s.n / 1e6
                << " local_MB " << s.local / s.n / 1e6 << " t_wlc " << s.t_wlc / s.n << " t_hf " << s.t_hf / s.n
                << " t_hp " << s.t_hp / s.n << " cells " << s.cells / s.n << " nets " << s.nets / s.n << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "remap_simulate: " << e.what() << "\n";
    return 1;
  }
}
