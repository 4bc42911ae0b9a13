// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The system of thesis chapter 6 on MPI: image-space parallel ray casting with a remap per frame.
//
// Once (the constructor, collective): rank 0 holds the mesh as read and sends every rank one
// chunk (chunk_exchange.h), or, for PLOT3D, every rank reads its own chunk; each rank completes its chunk's faces with its neighbours, clusters
// its chunk with METIS and eliminates disconnected clusters (remap::buildClusters on the chunk:
// the same clusters, with the same ids, as `pvr --simulate` makes over the whole mesh); the
// clusters' sizes are allgathered, every rank computes the same static distribution (NCA or SCA)
// and each cluster moves to its owner once, as a packet (cluster_packet.h). After that no rank
// needs the whole mesh; rank 0 may drop it.
//
// Per frame (frame(), collective), in the order of the code:
//  1. work load (t_wlc): every rank measures the clusters it owns (remap::clusterWorkload) and the
//     shares are allgathered, so every rank assembles the same remap::Workload;
//  2. plan (t_hf, t_hp): remap::planFrame on every rank, the decision `pvr --simulate` makes
//     (screen grid, hypergraph, model, coverage, migration plan), from the holders of the replica
//     window; then agreement: with the same seed every rank must have planned the same (a hash
//     is compared, so a disagreement fails loudly), or with `portfolio` each rank plans with its
//     own seed and the lowest TVoC is broadcast;
//  3. pixel sharing's plan (t_share): which pixels of other ranks each rank's volume can draw;
//  4. cluster migration (t_cm): the plan, exactly, by one MPI_Alltoallv of packets from the static
//     owners; the replica window moves on; each rank glues what it holds into a LocalVolume. With
//     keep_replicas (default) a rank keeps the copies the last remap sent it, so the plan leaves
//     out what a rank already has, and drops the copies its new region no longer covers;
//  5. local rendering (t_lr) of the rank's pixels from that volume; with sharing (default) a rank
//     that finishes early draws the pixels of other ranks it holds every cluster for
//     (pixel_sharing.h), which leaves the image and the partition as they were;
//  6. report: the counters summed and the times maximized at rank 0, the image gathered there.
// Steps 1-4 are skipped when K = 1 (one rank renders everything from its clusters) and when the
// view equals the previous frame's (the plan and the replicas stay).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "parallel/chunk_exchange.h"
#include "parallel/cluster_packet.h"
#include "parallel/image_exchange.h"
#include "parallel/local_volume.h"
#include "parallel/mpi_session.h"
#include "parallel/pixel_sharing.h"
#include "remap/distribution.h"
#include "remap/frame_plan.h"
#include "remap/metrics.h"
#include "remap/replica_window.h"
#include "remap/workload.h"
#include "renderer/camera.h"
#include "renderer/render.h"

namespace par {

struct PipelineOptions {
  // The frame planner's settings (remap/frame_plan.h): the model, the grid, the partitioner.
  remap::PlanOptions plan;
  remap::Distribution distribution = remap::Distribution::kSca;
  remap::WorkloadScheme scheme = remap::WorkloadScheme::kInsideOutside;
  remap::ClusterOptions clusters;
  bool portfolio = false;
  // Give each rank a share of the load proportional to its speed measured over the last frames
  // (samples per second of local rendering), for ranks on unequal or shared processors. The image
  // does not change, but the partition then depends on timing: off by default (determinism).
  bool adapt_speed = false;
  // A rank keeps the replicas a frame sent it until the next frame, which then sends only what a
  // rank lacks; with replica_frames, what the last that many remaps sent (remap/replica_window.h).
  // Off: the thesis's model, every frame sends each needed cluster from its static owner again.
  bool keep_replicas = true;
  int replica_frames = 1;
  // With keep_replicas: a cluster passes from its owner to a rank whose region needs it when the
  // owner's no longer does (remap/replica_window.h), so what a rank holds follows its regions.
  bool release_owned = false;
  // Ranks that finish their pixels early draw other ranks' pixels whose clusters they hold too
  // (pixel_sharing.h); the image, partition and migration do not change. kHelpersOnly leaves
  // every shared pixel to a helper (tests). Not with more than kMaxSharingRanks ranks.
  enum class Sharing { kOff, kOn, kHelpersOnly } sharing = Sharing::kOn;
  int share_margin = 1;  // pixels (planSharing); 0 lets tests make helpers draw pixels they cannot
  // Replicas stay this many remaps after their region stopped needing them, for helping only (the
  // models do not count them as held).
  int share_history = 1;
  // Leave out the cells this transfer function makes fully transparent (renderer/visibility.h),
  // before clustering: they are neither rendered nor migrated. The frames must use the same
  // transfer function (the caller keeps it alive); the image does not change. Null: keep all.
  const pvr::TransferFunction* visible_under = nullptr;
  // The transfer function's scalar range; default the data's (over every rank's part).
  std::optional<pvr::ValueRange> range;
  // Rank 0 returns each frame's pixel owners (PipelineFrame::pixel_rank, for region maps): an
  // image-sized copy, left out when nobody draws the map.
  bool pixel_owners = true;
};

// Per frame, on rank 0 (other ranks get timings of their own only).
struct PipelineFrame {
  int k = 1;
  bool remapped = false;            // steps 1-4 ran
  std::int64_t screen_cells = 0, nets = 0;
  std::int64_t km1 = -1;            // of the winning partition; -1 for jagged or without remap
  std::string chosen;               // auto: the candidate taken (remap/frame_plan.h)
  double li_bound = -1.0;           // auto: the frame's balance bound
  double li_est = 0.0;              // on the scheme's load estimate
  double li_true = 0.0;             // on the ray-cell intersections each rank counted
  std::int64_t tvoc_bytes = 0;      // predicted by the plan
  std::int64_t migrated_bytes = 0;  // cluster payload bytes actually sent this frame (headers not counted)
  std::int64_t missing_cells = 0;   // cells some rank's rays needed but it did not hold
  std::int64_t held_cells_max = 0;  // the largest local volume, in cells
  // Maximum over ranks, in seconds; t_idle is the longest wait for the slowest renderer.
  double t_wlc = 0.0, t_hf = 0.0, t_hp = 0.0, t_cm = 0.0, t_lr = 0.0, t_idle = 0.0, t_gather = 0.0, t_frame = 0.0;
  pvr::RenderStats totals;          // summed over ranks
  std::vector<std::int64_t> rank_samples, rank_segments, rank_cells;  // per rank: the load it rendered, cells held
  std::vector<std::int64_t> rank_held_bytes;  // per rank: the payload bytes of the cluster packets it keeps
  std::vector<double> rank_t_lr;     // per rank: the local render
  std::vector<double> rank_t_setup;  // per rank: of t_lr, the render's set-up (RenderStats::setup_s)
  std::vector<double> speeds;       // the relative speeds the frame's split used (adapt_speed), else empty
  std::vector<remap::Rank> pixel_rank;  // the partition's owner of each pixel (kNoRank: nobody); with pixel_owners
  std::int64_t shared_pixels = 0;   // pixels a rank other than their owner could draw
  std::int64_t helped_pixels = 0;   // of those, drawn by another rank this frame
  std::int64_t redrawn_pixels = 0;  // drawn by a helper that lacked a cell after all, then by their owner
  double t_share = 0.0;             // planning which pixels can be shared (part of the remap)
  pvr::Image image;                 // the full frame
};

class RemapPipeline {
 public:
  // Collective. `mesh` (with face adjacency) is read on rank 0 only; other ranks pass nullptr.
  RemapPipeline(MPI_Comm comm, const pvr::TetMesh* mesh, const PipelineOptions& options);
  // Collective: every rank reads its own chunk of the PLOT3D pair (par::readChunk). The same
  // clusters, distribution and frames as rank 0 reading the whole pair and passing the mesh.
  RemapPipeline(MPI_Comm comm, const pvr::Plot3dPair& pair, const PipelineOptions& options);
  // Collective: every rank reads its own part of a binary legacy VTK file (par::readChunk); bounds
  // and value range over every point of the file, each rank reading a slice, as the whole-file
  // reader's mesh has them.
  RemapPipeline(MPI_Comm comm, const pvr::VtkLegacyParts& parts, const PipelineOptions& options);

  // `render_options.range`, when set, is the transfer function's range for this frame (else the
  // pipeline's: PipelineOptions::range or the data's).
  PipelineFrame frame(const pvr::ViewAngles& view, int width, int height, const pvr::TransferFunction& tf,
                      pvr::RenderOptions render_options);
  // Rank 0: hands a frame's image back when done with it, for the next frame to draw in (its
  // pages stay faulted in; other ranks keep theirs themselves). Not needed for correctness.
  void recycleImage(pvr::Image image) { _gather_buffers.canvas = std::move(image); }

  remap::ClusterId numClusters() const { return _clustering.numClusters(); }
  // Every cluster's sizes (cells lists empty) and static owner, the same on every rank.
  const remap::Clustering& clusterSizes() const { return _clustering; }
  const std::vector<remap::Rank>& owners() const { return _window->owners(); }
  std::int64_t ownedCells() const;  // this rank's
  double setupSeconds() const { return _t_setup; }
  const pvr::Bounds& bounds() const { return _bounds; }
  const pvr::ValueRange& valueRange() const { return _value_range; }
  const std::string& scalarName() const { return _scalar_name; }
  // Cells left after visible_under over all ranks (the mesh's cells without it).
  std::int64_t visibleCells() const { return _visible_cells; }
  std::int64_t totalCells() const { return _total_cells; }

 private:
  // What every rank counts in a frame, summed at rank 0 (one reduction, field by field).
  struct RankCounts {
    std::int64_t pixels = 0, rays = 0, samples = 0, segments = 0, steps = 0, lost_rays = 0, terminated_rays = 0,
                 recast_rays = 0, missing_cells = 0, sent_bytes = 0, helped_pixels = 0, redrawn_pixels = 0;
  };
  // Every rank's phase times and volume size, maximized at rank 0.
  struct RankMaxima {
    double t_wlc = 0.0, t_hf = 0.0, t_hp = 0.0, t_cm = 0.0, t_lr = 0.0, t_idle = 0.0, t_gather = 0.0, t_frame = 0.0;
    double held_cells = 0.0;
  };
  // One rank's row of the per-rank table every rank receives.
  struct RankRow {
    double samples = 0.0, segments = 0.0, cells = 0.0, t_lr = 0.0, t_setup = 0.0;
    double held_bytes = 0.0;  // the packets it keeps: own, replicas and stale copies (payload bytes)
  };
  // This rank's render of its region (step 5), settled with the helpers.
  struct LocalRender {
    pvr::RenderResult result;
    pvr::PixelSet drawn = pvr::PixelSet::fromSpans({});  // the pixels this rank's image holds
    std::vector<std::int64_t> samples_for;  // with sharing: the samples drawn for each owner's pixels
    std::int64_t missing_cells = 0, helped_pixels = 0, redrawn_pixels = 0;
    bool shared = false;
  };

  // Both constructors' start: this rank's number, the ranks, the options that cannot work.
  void joinRanks();
  // The rest of the view-independent phase, once every rank has its chunk and its cut faces.
  void setUp(LocalChunk chunk, std::vector<CutFace> cuts);
  // The rest of the two constructors that read chunks: faces across chunks, inverted flags, the
  // bounds and value range over every rank's (empty ones: +inf lows, -inf highs), setUp.
  void setUpRead(LocalChunk chunk, const pvr::Bounds& bounds, const pvr::ValueRange& range);

  // One rank: it holds every cluster and draws every pixel, nothing to remap.
  void holdEverything(int width, int height, bool same_view, RankMaxima& times);
  // Steps 1-4 of a frame whose view changed; the plan becomes _plan.
  void remapFrame(const pvr::Camera& camera, RankMaxima& times, std::int64_t* sent_bytes, PipelineFrame& out);
  // Step 1: every rank's share of the work load, assembled alike on every rank.
  remap::Workload gatherWorkload(const pvr::Camera& camera);
  // Step 2: the frame planner on every rank, then the agreement: with the portfolio the lowest
  // TVoC over the ranks' seeds wins, else every rank must have planned the same.
  remap::FramePlan planAndAgree(const remap::Workload& workload, std::span<const remap::Rank> last_pixel_rank);
  // Step 4: sends the plan; with replicas kept drops those `coverage` and the window no longer give this rank.
  void migrate(const remap::ClusterRanks& plan, const remap::ClusterRanks& coverage, std::int64_t* sent_bytes);
  // The volume this rank draws from, glued from `held` (kept when its clusters, `volume_ids`, stay).
  void glueVolume(std::vector<const PackedCluster*> held, const std::vector<remap::ClusterId>& volume_ids);
  // Step 5.
  LocalRender renderRegion(const pvr::Camera& camera, const pvr::TransferFunction& tf, pvr::RenderOptions options,
                           RankMaxima& times);
  // After a shared render: pixels a helper drew from a volume that lacked a cell go back to their
  // owners, who draw them again. `drawn` becomes the spans this rank's image holds; returns the
  // rank's missing cells (in pixels it owns).
  std::int64_t settleShared(const pvr::Camera& camera, const pvr::TransferFunction& tf, pvr::RenderOptions options,
                            pvr::RenderResult& local, std::vector<pvr::PixelSpan>& drawn,
                            std::vector<std::int64_t>& samples_for, std::int64_t* redrawn);
  // The relative speeds of the ranks from this frame's table (adapt_speed).
  void updateSpeeds(const std::vector<RankRow>& rows);
  // Step 6: the frame's figures at rank 0, and the image gathered there.
  void report(LocalRender local, RankMaxima times, std::int64_t sent_bytes,
              std::chrono::steady_clock::time_point frame_start, PipelineFrame& out);

  bool sharing() const {
    return _options.sharing != PipelineOptions::Sharing::kOff && _size > 1 && _size <= kMaxSharingRanks;
  }

  MPI_Comm _comm;
  int _rank = 0, _size = 1;
  PipelineOptions _options;
  remap::Clustering _clustering;  // sizes only: the cells lists stay empty off rank 0's setup
  std::optional<remap::ReplicaWindow> _window;  // who holds what as a frame starts; the last remaps' coverages
  std::vector<PackedCluster> _own;       // the clusters this rank owns (by id; static unless release_owned)
  std::vector<std::vector<std::uint8_t>> _own_folds;  // their fold-face flags (PackedCluster::foldFaces)
  std::vector<std::vector<std::uint8_t>> _own_inverted;  // their inverted-cell flags (PackedCluster::invertedFlags)
  std::vector<PackedCluster> _replicas;  // copies of other ranks' clusters this frame needs
  // Copies of other ranks' clusters this frame's region does not need: kept while the window
  // counts them as held and, with sharing, share_history more remaps (for helping only).
  std::vector<PackedCluster> _stale;
  std::vector<std::byte> _send_buffer, _recv_buffer;
  GatherBuffers _gather_buffers;
  std::optional<LocalVolume> _volume;
  pvr::Bounds _bounds;
  pvr::ValueRange _value_range;
  std::string _scalar_name;
  double _t_setup = 0.0;
  std::int64_t _visible_cells = 0, _total_cells = 0;
  // The last remap's plan (with one rank: every pixel rank 0's), kept while the view stays.
  std::optional<remap::FramePlan> _plan;
  std::optional<pvr::ViewAngles> _last_view;
  int _last_width = 0, _last_height = 0;
  SharePlanner _share_planner;
  std::optional<SharePlan> _share;             // this assignment's shared pixels
  std::int64_t _share_volume_size = 0;         // clusters the plan assumes this rank holds
  std::unique_ptr<ShareCounters> _share_counters;
  std::vector<double> _speeds;  // samples per second per rank, smoothed over frames (adapt_speed)
  std::vector<double> _used_speeds;
  std::vector<double> _spare_load;  // the last remap's load image, overwritten by the next one
};

}  // namespace par
