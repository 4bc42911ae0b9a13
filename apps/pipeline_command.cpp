// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "apps/pipeline_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>

#include "apps/frame_names.h"
#include "apps/json.h"
#include "apps/heap_pages.h"
#include "apps/serial_scene.h"
#include "apps/serve_command.h"
#include "apps/simulate_command.h"
#include "parallel/remap_pipeline.h"
#include "remap/region_map.h"

namespace pipeline_command {
namespace {

// The per-frame table under mpirun (without --json).
void printHeader(const Frames& s, const par::RemapPipeline& pipeline, const std::string& mesh_name, int k,
                 const par::PipelineOptions& o) {
  std::cout << "pvr: " << mesh_name << " on " << k << " ranks, ";
  if (pipeline.visibleCells() < pipeline.totalCells())
    std::cout << pipeline.visibleCells() << " of " << pipeline.totalCells() << " cells visible, ";
  std::cout << pipeline.numClusters() << " clusters ("
            << remap::distributionName(o.distribution) << ", setup " << pipeline.setupSeconds() << " s), model "
            << remap::modelName(o.plan.model) << ", scheme " << remap::workloadSchemeName(o.scheme) << ", " << s.width << "x"
            << s.height << ", " << s.integrator.name() << "\n";
  std::cout << "frame  azimuth  li_est  li_true  tvoc_MB  migr_MB  missing   t_wlc    t_hf    t_hp    t_cm    t_lr  "
               "t_frame   helped\n";
}

// --serial-baseline: each rank in turn renders the frame alone, as pvr without mpirun does on
// one thread, while the others wait; returns the times at rank 0 (and the image rendered there),
// with the render's set-up times of each rank in *setup.
std::vector<double> serialBaseline(const pvr_app::SerialScene& scene, const Frames& s, const pvr::ViewAngles& view,
                                   const par::MpiSession& session, pvr::Image* root_image, std::vector<double>* setup) {
  const pvr::Camera camera = scene.camera(view, s.width, s.height);
  pvr::RenderOptions options = scene.options();
  options.integrator = s.integrator;
  options.ert = s.ert;
  options.threads = 1;
  double mine[2] = {0.0, 0.0};
  for (int r = 0; r < session.size(); ++r) {
    MPI_Barrier(session.comm());
    if (r != session.rank()) continue;
    const auto start = std::chrono::steady_clock::now();
    pvr::RenderResult result = scene.render(camera, options);
    mine[0] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    mine[1] = result.stats.setup_s;
    if (session.isRoot()) *root_image = std::move(result.image);
  }
  std::vector<double> both(2 * static_cast<size_t>(session.size()), 0.0);
  MPI_Gather(mine, 2, MPI_DOUBLE, both.data(), 2, MPI_DOUBLE, 0, session.comm());
  std::vector<double> times;
  setup->clear();
  for (size_t r = 0; r < both.size(); r += 2) times.push_back(both[r]), setup->push_back(both[r + 1]);
  return times;
}

template <typename T>
std::string jsonList(const std::vector<T>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + cli::jsonNumber(static_cast<double>(values[i]));
  return text + "]";
}

}  // namespace

std::string frameFields(const FrameLabel& label, const par::PipelineFrame& f, const par::PipelineOptions& o,
                        const par::RemapPipeline& pipeline) {
  const pvr::RenderStats& st = f.totals;
  std::string j = "\"frame\": " + std::to_string(label.frame) + ", \"K\": " + std::to_string(f.k);
  j += ", \"model\": " + cli::jsonString(remap::modelName(o.plan.model));
  j += ", \"scheme\": " + cli::jsonString(remap::workloadSchemeName(o.scheme));
  j += ", \"distribution\": " + cli::jsonString(remap::distributionName(o.distribution));
  j += ", \"mesh\": " + cli::jsonString(label.mesh_name) + ", \"clusters\": " + std::to_string(pipeline.numClusters());
  j += ", \"width\": " + std::to_string(label.width) + ", \"height\": " + std::to_string(label.height);
  j += ", \"view\": [" + cli::jsonNumber(label.view.azimuth) + ", " + cli::jsonNumber(label.view.elevation) + ", " +
       cli::jsonNumber(label.view.zoom) + "]";
  j += ", \"integrator\": " + cli::jsonString(label.integrator);
  j += std::string(", \"remapped\": ") + (f.remapped ? "true" : "false");
  j += ", \"screen_cells\": " + std::to_string(f.screen_cells) + ", \"nets\": " + std::to_string(f.nets);
  j += ", \"li_est\": " + cli::jsonNumber(f.li_est) + ", \"li_true\": " + cli::jsonNumber(f.li_true);
  j += ", \"km1\": " + (f.km1 < 0 ? std::string("null") : std::to_string(f.km1));
  j += ", \"chosen\": " + (f.chosen.empty() ? std::string("null") : cli::jsonString(f.chosen));
  j += ", \"li_bound\": " + (f.li_bound < 0.0 ? std::string("null") : cli::jsonNumber(f.li_bound));
  j += ", \"tvoc_bytes\": " + std::to_string(f.tvoc_bytes) + ", \"migrated_bytes\": " + std::to_string(f.migrated_bytes);
  j += ", \"missing_cells\": " + std::to_string(f.missing_cells) + ", \"held_cells_max\": " + std::to_string(f.held_cells_max);
  j += ", \"heap_mb_max\": " + (label.heap_max < 0 ? std::string("null") : cli::jsonNumber(label.heap_max / 1048576.0));
  j += ", \"samples\": " + std::to_string(st.samples) + ", \"segments\": " + std::to_string(st.segments);
  j += ", \"rank_samples\": " + jsonList(f.rank_samples) + ", \"rank_segments\": " + jsonList(f.rank_segments);
  j += ", \"rank_cells\": " + jsonList(f.rank_cells) + ", \"rank_held_bytes\": " + jsonList(f.rank_held_bytes) +
       ", \"rank_t_lr\": " + jsonList(f.rank_t_lr);
  j += ", \"rank_t_setup\": " + jsonList(f.rank_t_setup);
  j += ", \"speeds\": " + jsonList(f.speeds);
  j += ", \"lost_rays\": " + std::to_string(st.lost_rays) + ", \"recast_rays\": " + std::to_string(st.recast_rays);
  j += ", \"shared_px\": " + std::to_string(f.shared_pixels) + ", \"helped_px\": " + std::to_string(f.helped_pixels) +
       ", \"redrawn_px\": " + std::to_string(f.redrawn_pixels);
  j += ", \"t_share\": " + cli::jsonNumber(f.t_share);
  j += ", \"t_wlc\": " + cli::jsonNumber(f.t_wlc) + ", \"t_hf\": " + cli::jsonNumber(f.t_hf) +
       ", \"t_hp\": " + cli::jsonNumber(f.t_hp) + ", \"t_cm\": " + cli::jsonNumber(f.t_cm) +
       ", \"t_lr\": " + cli::jsonNumber(f.t_lr) + ", \"t_idle\": " + cli::jsonNumber(f.t_idle) +
       ", \"t_gather\": " + cli::jsonNumber(f.t_gather) + ", \"t_frame\": " + cli::jsonNumber(f.t_frame);
  return j;
}


int run(const Frames& s, const cli::Args& args, const par::MpiSession& session, pvr::TetMesh* mesh,
        OwnChunks chunks, const std::string& mesh_name, const pvr::TransferFunction& tf,
        const std::function<pvr::TetMesh()>& whole_mesh) {
  // Each rank usually has one core of its own: one partitioner thread unless --threads says more.
  const simulate_command::RemapFlags flags = simulate_command::remapFlags(args, "auto", 1, session.size());
  if (flags.models.size() != 1 || flags.schemes.size() != 1)
    throw cli::UsageError("--model and --scheme: under mpirun give one of each");
  par::PipelineOptions o;
  o.plan = flags.plan;
  o.plan.model = flags.models.front();
  o.scheme = flags.schemes.front();
  if (o.scheme == remap::WorkloadScheme::kExact)
    throw cli::UsageError("--scheme exact needs a full render per frame: use it with --simulate");
  o.clusters = flags.clusters;
  o.distribution = flags.distribution;
  if (o.plan.partition.threads > 1 && !session.threadsAllowed())
    throw cli::UsageError("--threads: this MPI library does not support threads beside MPI (MPI_THREAD_FUNNELED)");
  // The frames below use the same transfer function; a viewer may change it, so --serve keeps all cells.
  o.visible_under = s.serve_port ? nullptr : &tf;
  o.range = s.range;
  o.portfolio = args.has("portfolio");
  o.adapt_speed = args.has("adapt-speed");
  // Both act on a partition of the hypergraph, which auto's choice need not be.
  for (const char* flag : {"portfolio", "adapt-speed"})
    if (args.has(flag) && !remap::partitionsHypergraph(o.plan.model))
      throw cli::UsageError(std::string("--") + flag + ": needs --model hp1 or hp2 (the model is " +
                            remap::modelName(o.plan.model) + ")");
  o.keep_replicas = flags.keep_replicas;
  o.replica_frames = flags.replica_frames;
  o.release_owned = flags.release_owned;
  if (args.has("no-sharing")) o.sharing = par::PipelineOptions::Sharing::kOff;
  const std::int64_t history = args.integer("share-history", 1);
  if (history < 0 || history > 64) throw cli::UsageError("--share-history: N must be in 0..64, got " + std::to_string(history));
  o.share_history = static_cast<int>(history);
  o.pixel_owners = s.serve_port || s.regions.has_value() || (s.out && pvr::imageExtension(*s.out) == ".vti");
  // Rank 0 alone says so (it aborts the others, which wait), so the message comes once.
  const std::int64_t cells = chunks.plot3d ? chunks.plot3d->numCells()
                             : chunks.vtk  ? chunks.vtk->numFileCells()
                                           : (session.isRoot() ? mesh->numCells() : session.size());
  if (cells < session.size()) {
    if (session.isRoot())
      throw cli::UsageError("mpirun -np " + std::to_string(session.size()) + ": " + mesh_name + " has " +
                            std::to_string(cells) + " cells, fewer than the ranks; start fewer ranks");
    MPI_Barrier(session.comm());
  }
  par::RemapPipeline pipeline = chunks.plot3d ? par::RemapPipeline(session.comm(), *chunks.plot3d, o)
                                : chunks.vtk  ? par::RemapPipeline(session.comm(), *chunks.vtk, o)
                                              : par::RemapPipeline(session.comm(), session.isRoot() ? mesh : nullptr, o);
  if (session.isRoot() && mesh) *mesh = pvr::TetMesh();  // every rank now holds its own clusters only
  const bool root = session.isRoot();
  // --serial-baseline: the sequential renderer's scene on every rank, read after the pipeline's
  // set-up so that the pipeline is built as without it.
  std::optional<pvr::TetMesh> whole;
  std::optional<pvr_app::SerialScene> serial;
  if (args.has("serial-baseline")) {
    whole.emplace(whole_mesh());
    serial.emplace(*whole, tf, s.range);
  }
  if (s.serve_port) return serve_command::serve(s, o, pipeline, session, tf, mesh_name);
  const bool progress = root && s.views.size() > 1 && isatty(fileno(stderr)) && !isatty(fileno(stdout));
  if (root && !s.json) printHeader(s, pipeline, mesh_name, session.size(), o);
  std::vector<double> frame_times;
  double li_sum = 0.0;
  std::int64_t predicted = 0, migrated = 0, missing = 0;
  for (size_t frame = 0; frame < s.views.size(); ++frame) {
    pvr_app::adviseHeapGrowth();
    pvr::RenderOptions options;
    options.integrator = s.integrator;
    options.ert = s.ert;
    std::vector<double> serial_times, serial_setup;
    pvr::Image serial_image;
    if (serial) serial_times = serialBaseline(*serial, s, s.views[frame], session, &serial_image, &serial_setup);
    par::PipelineFrame f = pipeline.frame(s.views[frame], s.width, s.height, tf, options);
    // After the frame's clock: the largest heap extent over the ranks (heap_pages.h), for the JSON
    // only (every rank has the same flags, so all of them take part or none).
    long long heap_max = -1;
    if (s.json) {
      const long long heap = pvr_app::heapExtent();
      MPI_Reduce(&heap, &heap_max, 1, MPI_LONG_LONG, MPI_MAX, 0, session.comm());
    }
    if (!root) continue;
    std::string image_name, region_name;
    if (s.out) {
      image_name = frame_names::frameName(*s.out, frame, s.views.size()).string();
      // A .vti gets the rank that rendered each pixel beside the colour.
      if (pvr::imageExtension(image_name) == ".vti") {
        const pvr::PixelArray ranks[] = {remap::rankArray(f.pixel_rank)};
        f.image.writeVti(image_name, ranks);
      } else {
        f.image.write(image_name, s.background);
      }
    }
    if (s.regions) {
      region_name = frame_names::frameName(*s.regions, frame, s.views.size()).string();
      remap::writeRegionMap(region_name, f.pixel_rank, s.width, s.height, f.image);
    }
    if (progress) std::cerr << "\rpvr: frame " << frame + 1 << "/" << s.views.size() << std::flush;
    frame_times.push_back(f.t_frame);
    li_sum += f.li_true;
    predicted += f.tvoc_bytes;
    migrated += f.migrated_bytes;
    missing += f.missing_cells;
    if (s.json) {
      std::string j = "{" + frameFields({frame, s.views[frame], s.width, s.height, s.integrator.name(), mesh_name, heap_max}, f, o,
                                        pipeline);
      if (serial) {
        j += ", \"t_serial\": " + jsonList(serial_times) + ", \"t_serial_setup\": " + jsonList(serial_setup);
        j += std::string(", \"serial_same\": ") + (pvr::sameBits(serial_image, f.image) ? "true" : "false");
      }
      j += ", \"image\": " + (image_name.empty() ? std::string("null") : cli::jsonString(image_name));
      j += ", \"region_map\": " + (region_name.empty() ? std::string("null") : cli::jsonString(region_name)) + "}";
      std::cout << j << std::endl;
    } else {
      char line[256];
      std::snprintf(line, sizeof line,
                    "%5zu  %7.1f  %6.3f  %7.3f  %7.2f  %7.2f  %7lld  %6.3f  %6.3f  %6.3f  %6.3f  %6.3f  %7.3f  %7lld\n",
                    frame, s.views[frame].azimuth, f.li_est, f.li_true, f.tvoc_bytes / 1e6, f.migrated_bytes / 1e6,
                    static_cast<long long>(f.missing_cells), f.t_wlc, f.t_hf, f.t_hp, f.t_cm, f.t_lr, f.t_frame,
                    static_cast<long long>(f.helped_pixels));
      std::cout << line << std::flush;
    }
    pipeline.recycleImage(std::move(f.image));  // the next frame draws in its pages
  }
  if (progress) std::cerr << "\n";
  if (root && !s.json && !frame_times.empty()) {
    // The first frame pays the fresh process's page faults: the median is over the others.
    std::vector<double> later(frame_times.begin() + (frame_times.size() > 1 ? 1 : 0), frame_times.end());
    std::nth_element(later.begin(), later.begin() + later.size() / 2, later.end());
    std::printf("%zu frames: median t_frame %.3f s (frames after the first), mean li_true %.3f, migrated %.2f MB "
                "(predicted %.2f MB), %lld missing cells\n",
                frame_times.size(), later[later.size() / 2], li_sum / static_cast<double>(frame_times.size()),
                migrated / 1e6, predicted / 1e6, static_cast<long long>(missing));
  }
  return cli::kExitOk;
}

}  // namespace pipeline_command
