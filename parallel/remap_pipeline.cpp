// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Every collective here is entered by all ranks in the same order; a rank that throws is ended by
// the caller's MpiSession::abort, which takes the others down with it (no deadlock).
#include "parallel/remap_pipeline.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <stdexcept>
#include <string>

#include "parallel/image_exchange.h"
#include "remap/metrics.h"

namespace par {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

int checkedCount(std::int64_t bytes, const char* what) {
  if (bytes > INT_MAX)
    throw std::runtime_error(std::string(what) + ": " + std::to_string(bytes) +
                             " bytes in one message exceed MPI's int counts (use more ranks)");
  return static_cast<int>(bytes);
}

std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> displs(counts.size(), 0);
  std::int64_t sum = 0;
  for (size_t i = 0; i < counts.size(); ++i) {
    displs[i] = checkedCount(sum, "message offsets");
    sum += counts[i];
  }
  checkedCount(sum, "message total");
  return displs;
}

// FNV-1a over the assignment, which ranks compare to prove they computed the same one; in four
// interleaved lanes, because one chain of dependent multiplies was a visible part of the frame
// over a million pixels.
std::uint64_t hashOf(std::span<const remap::Rank> values) {
  constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t lane[4] = {1469598103934665603ull, 1469598103934665603ull ^ 1, 1469598103934665603ull ^ 2,
                           1469598103934665603ull ^ 3};
  size_t i = 0;
  for (; i + 4 <= values.size(); i += 4)
    for (int l = 0; l < 4; ++l) lane[l] = (lane[l] ^ static_cast<std::uint32_t>(values[i + l])) * kPrime;
  for (; i < values.size(); ++i) lane[0] = (lane[0] ^ static_cast<std::uint32_t>(values[i])) * kPrime;
  std::uint64_t h = values.size();
  for (std::uint64_t v : lane) h = (h ^ v) * kPrime;
  return h;
}

// The spans of the pixels assigned to `rank`, row by row.
pvr::PixelSet pixelsOf(std::span<const remap::Rank> pixel_rank, remap::Rank rank, int width, int height) {
  std::vector<pvr::PixelSpan> spans;
  for (int y = 0; y < height; ++y) {
    const remap::Rank* row = pixel_rank.data() + static_cast<size_t>(y) * width;
    for (int x = 0; x < width;) {
      if (row[x] != rank) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < width && row[x] == rank) ++x;
      spans.push_back({y, x0, x});
    }
  }
  return pvr::PixelSet::fromSpans(std::move(spans));
}

bool sameView(const pvr::ViewAngles& a, const pvr::ViewAngles& b) {
  return a.azimuth == b.azimuth && a.elevation == b.elevation && a.zoom == b.zoom && a.fov == b.fov;
}

static_assert(sizeof(pvr::PixelSpan) == 3 * sizeof(int));

}  // namespace

std::int64_t RemapPipeline::ownedCells() const {
  std::int64_t cells = 0;
  for (const PackedCluster& p : _own) cells += p.numCells();
  return cells;
}

remap::Workload RemapPipeline::gatherWorkload(const pvr::Camera& camera) {
  // This rank's shares.
  std::vector<std::int32_t> ids, span_counts;
  std::vector<double> loads;
  std::vector<pvr::PixelSpan> spans;
  for (size_t i = 0; i < _own.size(); ++i) {
    const PackedCluster& p = _own[i];
    const remap::ClusterWorkload share =
        remap::clusterWorkload(p.id, p.positions, p.cells, p.neighbor_cluster, _own_folds[i], _own_inverted[i], camera,
                               _options.scheme);
    ids.push_back(p.id);
    span_counts.push_back(static_cast<std::int32_t>(share.footprint.size()));
    loads.push_back(share.load);
    spans.insert(spans.end(), share.footprint.begin(), share.footprint.end());
  }
  // Everyone's shares.
  const int my_counts[2] = {static_cast<int>(ids.size()), checkedCount(static_cast<std::int64_t>(spans.size()) * 3, "footprints")};
  std::vector<int> all_counts(2 * _size);
  MPI_Allgather(my_counts, 2, MPI_INT, all_counts.data(), 2, MPI_INT, _comm);
  std::vector<int> cluster_counts(_size), span_ints(_size);
  for (int r = 0; r < _size; ++r) cluster_counts[r] = all_counts[2 * r], span_ints[r] = all_counts[2 * r + 1];
  const std::vector<int> cluster_displs = displacements(cluster_counts), span_displs = displacements(span_ints);
  const remap::ClusterId n = numClusters();
  std::vector<std::int32_t> all_ids(n), all_span_counts(n);
  std::vector<double> all_loads(n);
  std::vector<pvr::PixelSpan> all_spans(static_cast<size_t>(span_displs.back() + span_ints.back()) / 3);
  MPI_Allgatherv(ids.data(), my_counts[0], MPI_INT32_T, all_ids.data(), cluster_counts.data(), cluster_displs.data(),
                 MPI_INT32_T, _comm);
  MPI_Allgatherv(span_counts.data(), my_counts[0], MPI_INT32_T, all_span_counts.data(), cluster_counts.data(),
                 cluster_displs.data(), MPI_INT32_T, _comm);
  MPI_Allgatherv(loads.data(), my_counts[0], MPI_DOUBLE, all_loads.data(), cluster_counts.data(),
                 cluster_displs.data(), MPI_DOUBLE, _comm);
  MPI_Allgatherv(spans.data(), my_counts[1], MPI_INT, all_spans.data(), span_ints.data(), span_displs.data(), MPI_INT,
                 _comm);

  // In cluster order, as computeWorkload lays them out.
  std::vector<double> cluster_load(n, 0.0);
  std::vector<std::int64_t> first(static_cast<size_t>(n) + 1, 0);  // first span of each gathered record
  std::vector<std::int64_t> offsets(static_cast<size_t>(n) + 1, 0);
  std::vector<std::int32_t> record_of(n, -1);
  std::int64_t at = 0;
  for (remap::ClusterId i = 0; i < n; ++i) {
    const remap::ClusterId c = all_ids[i];
    if (c < 0 || c >= n || record_of[c] >= 0) throw std::runtime_error("work load: cluster shares do not match the clustering");
    record_of[c] = i;
    first[i] = at;
    at += all_span_counts[i];
  }
  for (remap::ClusterId c = 0; c < n; ++c) {
    cluster_load[c] = all_loads[record_of[c]];
    offsets[c + 1] = offsets[c] + all_span_counts[record_of[c]];
  }
  std::vector<pvr::PixelSpan> ordered(all_spans.size());
  for (remap::ClusterId c = 0; c < n; ++c) {
    const std::int64_t from = first[record_of[c]];
    std::copy(all_spans.begin() + from, all_spans.begin() + from + all_span_counts[record_of[c]],
              ordered.begin() + offsets[c]);
  }
  return remap::assembleWorkload(camera.width(), camera.height(), _options.scheme, std::move(cluster_load),
                                 std::move(offsets), std::move(ordered), {}, std::move(_spare_load));
}

remap::FramePlan RemapPipeline::planAndAgree(const remap::Workload& workload,
                                             std::span<const remap::Rank> last_pixel_rank) {
  remap::PlanOptions options = _options.plan;
  const bool hypergraph_model = remap::partitionsHypergraph(options.model);
  const bool portfolio = _options.portfolio && hypergraph_model && _size > 1;
  if (portfolio) options.partition.seed += static_cast<std::uint64_t>(_rank);
  _used_speeds.clear();
  if (_options.adapt_speed && hypergraph_model && _speeds.size() == static_cast<size_t>(_size)) _used_speeds = _speeds;
  remap::FrameInputs in{workload, _clustering, _window->holders(), _size, _used_speeds};
  in.last_pixel_rank = last_pixel_rank;
  remap::FramePlan plan = remap::planFrame(in, options);
  const auto start = Clock::now();
  if (portfolio) {
    // Each rank's TVoC; the lowest wins (ties: the lower rank), and the winner broadcasts its cells.
    std::vector<std::int64_t> all(_size);
    MPI_Allgather(&plan.tvoc_bytes, 1, MPI_INT64_T, all.data(), 1, MPI_INT64_T, _comm);
    const int winner = static_cast<int>(std::min_element(all.begin(), all.end()) - all.begin());
    std::vector<remap::Rank> cells = plan.assignment.cell_rank;
    cells.resize(plan.hypergraph.grid.numCells());
    std::int64_t km1 = plan.assignment.km1;
    MPI_Bcast(cells.data(), static_cast<int>(cells.size()), MPI_INT32_T, winner, _comm);
    MPI_Bcast(&km1, 1, MPI_INT64_T, winner, _comm);
    remap::adoptCells(plan, in, std::move(cells), km1);
  } else {
    // Same inputs and seed on every rank must give the same assignment; prove it (cheaply). A
    // pixel map made from screen cells is a function of the cells and the grid's lines, which
    // are 10^3 numbers where the map is 10^6.
    const remap::ScreenAssignment& a = plan.assignment;
    std::uint64_t h = 0;
    if (!a.cell_rank.empty()) {
      constexpr std::uint64_t kPrime = 1099511628211ull;
      h = hashOf(a.cell_rank);
      h = (h ^ hashOf(plan.hypergraph.grid.col_start)) * kPrime;
      h = (h ^ hashOf(plan.hypergraph.grid.row_start)) * kPrime;
    } else {
      h = hashOf(a.pixel_rank);
    }
    const std::uint64_t mine[2] = {h, ~h};
    std::uint64_t least[2] = {0, 0};  // the smallest hash and the complement of the largest
    MPI_Allreduce(mine, least, 2, MPI_UINT64_T, MPI_MIN, _comm);
    if (least[0] != ~least[1]) throw std::runtime_error("remap: the ranks computed different screen assignments");
  }
  plan.t_hp += secondsSince(start);
  return plan;
}

void RemapPipeline::migrate(const remap::ClusterRanks& plan, const remap::ClusterRanks& coverage,
                            std::int64_t* sent_bytes) {
  const remap::ClusterId n = numClusters();
  const std::vector<remap::Rank>& owner = _window->owners();
  std::vector<std::int32_t> own_index(n, -1);
  for (size_t i = 0; i < _own.size(); ++i) own_index[_own[i].id] = static_cast<std::int32_t>(i);
  std::vector<std::vector<remap::ClusterId>> outgoing(_size);
  std::vector<std::int64_t> send_bytes(_size, 0), recv_bytes(_size, 0);
  remap::ClusterId incoming = 0;
  for (remap::ClusterId c = 0; c < n; ++c) {
    const std::int64_t wire = kPacketHeaderBytes + _clustering.clusters[c].bytes;
    for (remap::Rank r : plan.of(c)) {
      if (owner[c] == _rank) {
        outgoing[r].push_back(c);
        send_bytes[r] += wire;
      } else if (r == _rank) {
        recv_bytes[owner[c]] += wire;
        ++incoming;
      }
    }
  }
  std::vector<int> send_counts(_size), recv_counts(_size);
  for (int r = 0; r < _size; ++r) {
    send_counts[r] = checkedCount(send_bytes[r], "cluster migration");
    recv_counts[r] = checkedCount(recv_bytes[r], "cluster migration");
  }
  const std::vector<int> send_displs = displacements(send_counts), recv_displs = displacements(recv_counts);
  // The buffers live across frames: a fresh multi-megabyte buffer per frame costs more in first-touch
  // page faults on the machines we measure on than the copy itself.
  std::vector<std::byte>& send = _send_buffer;
  send.clear();
  *sent_bytes = 0;
  for (int r = 0; r < _size; ++r) {
    for (remap::ClusterId c : outgoing[r]) {
      const PackedCluster& p = _own[own_index[c]];
      if (appendPacket(send, p) != kPacketHeaderBytes + _clustering.clusters[c].bytes)
        throw std::runtime_error("cluster migration: cluster " + std::to_string(c) + " does not have the size the model charged");
      *sent_bytes += p.payloadBytes();
    }
  }
  std::vector<std::byte>& received = _recv_buffer;
  received.resize(static_cast<size_t>(recv_displs.back() + recv_counts.back()));
  MPI_Alltoallv(send.data(), send_counts.data(), send_displs.data(), MPI_BYTE, received.data(), recv_counts.data(),
                recv_displs.data(), MPI_BYTE, _comm);
  // What this rank keeps (H_i: the coverage of the remap i frames back, V = replica_frames, S =
  // share_history with sharing, else 0): replicas this frame's region needs; copies the models
  // count as held (me in H_1 .. H_{V-1}); for helping only, copies me in H_V .. H_{V+S-1}. The plan
  // did not send again what the models knew this rank held (me in H_1 .. H_V).
  const int visible = _window->keptFrames(), helping = _window->helpingFrames();
  auto in_window = [&](remap::ClusterId c, int from, int to) { return _window->covered(c, _rank, from, to); };
  std::vector<PackedCluster> pool = std::move(_replicas);
  for (PackedCluster& p : _stale) pool.push_back(std::move(p));
  _replicas.clear();
  _stale.clear();
  std::vector<std::uint8_t> held(n, 0);  // the plan counted this rank as holding it
  if (_window->keepsReplicas())
    for (const PackedCluster& p : pool) held[p.id] = in_window(p.id, 1, visible);
  std::vector<PackedCluster> arrived;
  arrived.reserve(static_cast<size_t>(incoming));
  for (size_t offset = 0; offset < received.size();) {
    PackedCluster p = readPacket(received, offset);
    if (p.id >= n || owner[p.id] == _rank || held[p.id])
      throw std::runtime_error("cluster migration: received an unexpected cluster");
    held[p.id] = 2;  // a fresh copy replaces one the models did not know of
    arrived.push_back(std::move(p));
  }
  if (static_cast<remap::ClusterId>(arrived.size()) != incoming)
    throw std::runtime_error("cluster migration: received " + std::to_string(arrived.size()) + " clusters, expected " +
                             std::to_string(incoming));
  auto keep = [&](PackedCluster&& p) {
    const auto covers = coverage.of(p.id);
    if (std::binary_search(covers.begin(), covers.end(), _rank)) {
      _replicas.push_back(std::move(p));
    } else if ((_window->keepsReplicas() && in_window(p.id, 1, visible - 1)) ||
               (helping > 0 && in_window(p.id, visible, visible + helping - 1))) {
      _stale.push_back(std::move(p));
    }
  };
  for (PackedCluster& p : pool)
    if (held[p.id] != 2) keep(std::move(p));
  for (PackedCluster& p : arrived) keep(std::move(p));
  // Ownership after the remap (remap::ReplicaWindow::ownersAfter): a cluster this rank's region no
  // longer needs is kept only as a copy would be; one it now owns comes from its replicas, where
  // the coverage put it.
  const std::vector<remap::Rank> next_owner = _window->ownersAfter(coverage);
  if (next_owner == owner) return;
  std::vector<PackedCluster> own;
  for (PackedCluster& p : _own) {
    if (next_owner[p.id] == _rank) own.push_back(std::move(p));
    else keep(std::move(p));
  }
  std::vector<PackedCluster> replicas;
  for (PackedCluster& p : _replicas) {
    if (next_owner[p.id] == _rank) own.push_back(std::move(p));
    else replicas.push_back(std::move(p));
  }
  std::sort(own.begin(), own.end(), [](const PackedCluster& a, const PackedCluster& b) { return a.id < b.id; });
  _own = std::move(own);
  _replicas = std::move(replicas);
  _own_folds.clear();
  _own_inverted.clear();
  for (const PackedCluster& p : _own) {
    _own_folds.push_back(p.foldFaces());
    _own_inverted.push_back(p.invertedFlags());
  }
}

std::int64_t RemapPipeline::settleShared(const pvr::Camera& camera, const pvr::TransferFunction& tf,
                                        pvr::RenderOptions options, pvr::RenderResult& local,
                                        std::vector<pvr::PixelSpan>& drawn, std::vector<std::int64_t>& samples_for,
                                        std::int64_t* redrawn) {
  const int width = camera.width();
  // The cut pixels: the ray crossed a face whose cell this volume lacks. Drawn for another owner,
  // the footprints missed a cluster there: the owner draws it again. Its own: a missing cell.
  std::vector<std::vector<std::int64_t>> back(_size);
  bool own_cut = false;
  for (std::int64_t p : local.cut_pixels) {
    const remap::Rank owner = _plan->assignment.pixel_rank[p];
    if (owner == _rank) own_cut = true;
    else back[owner].push_back(p);
  }
  std::vector<int> send_counts(_size), recv_counts(_size);
  for (int r = 0; r < _size; ++r) send_counts[r] = checkedCount(static_cast<std::int64_t>(back[r].size()), "pixel sharing");
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, _comm);
  // (The crossings are not kept per pixel: when this rank also has cut pixels of its own, the
  // count includes the faces its handed-back pixels crossed. Those pixels' partial walks also stay
  // in the counters. Both happen only in frames that already report missing cells or redraws.)
  const std::int64_t missing = own_cut ? missingCells(*_volume, local.cut_crossings) : 0;
  const bool any_back = std::any_of(send_counts.begin(), send_counts.end(), [](int n) { return n > 0; });
  const bool any_in = std::any_of(recv_counts.begin(), recv_counts.end(), [](int n) { return n > 0; });
  int everyone = any_back || any_in;
  MPI_Allreduce(MPI_IN_PLACE, &everyone, 1, MPI_INT, MPI_LOR, _comm);
  *redrawn = 0;
  if (!everyone) return missing;  // the usual case: one small collective
  std::vector<std::int64_t> send, received;
  for (const auto& b : back) send.insert(send.end(), b.begin(), b.end());
  const std::vector<int> send_displs = displacements(send_counts), recv_displs = displacements(recv_counts);
  received.resize(static_cast<size_t>(recv_displs.back() + recv_counts.back()));
  MPI_Alltoallv(send.data(), send_counts.data(), send_displs.data(), MPI_INT64_T, received.data(), recv_counts.data(),
                recv_displs.data(), MPI_INT64_T, _comm);
  if (any_back) {
    // Leave the returned pixels out of what this rank sends to the image.
    std::sort(send.begin(), send.end());
    std::vector<pvr::PixelSpan> kept;
    for (const pvr::PixelSpan& span : drawn) {
      int x0 = span.x0;
      const std::int64_t row = static_cast<std::int64_t>(span.y) * width;
      for (auto it = std::lower_bound(send.begin(), send.end(), row + span.x0);
           it != send.end() && *it < row + span.x1; ++it) {
        const int x = static_cast<int>(*it - row);
        if (x > x0) kept.push_back({span.y, x0, x});
        x0 = x + 1;
      }
      if (span.x1 > x0) kept.push_back({span.y, x0, span.x1});
    }
    drawn = std::move(kept);
  }
  std::int64_t extra_missing = 0;
  if (any_in) {
    std::sort(received.begin(), received.end());
    received.erase(std::unique(received.begin(), received.end()), received.end());
    std::vector<pvr::PixelSpan> spans;
    for (std::int64_t p : received) {
      const int y = static_cast<int>(p / width), x = static_cast<int>(p % width);
      if (!spans.empty() && spans.back().y == y && spans.back().x1 == x) ++spans.back().x1;
      else spans.push_back({y, x, x + 1});
    }
    options.source = nullptr;
    const pvr::RenderResult again = pvr::render(_volume->mesh, camera, tf, options, pvr::PixelSet::fromSpans(spans));
    for (const pvr::PixelSpan& span : spans)
      std::copy_n(again.image.pixel(span.x0, span.y), 4 * static_cast<size_t>(span.x1 - span.x0),
                  local.image.pixel(span.x0, span.y));
    drawn.insert(drawn.end(), spans.begin(), spans.end());  // the gather takes spans in any order
    local.stats.addRays(again.stats);
    samples_for[_rank] += again.stats.samples;
    if (!again.cut_crossings.empty()) extra_missing = missingCells(*_volume, again.cut_crossings);
    *redrawn = static_cast<std::int64_t>(received.size());
  }
  return missing + extra_missing;
}
void RemapPipeline::glueVolume(std::vector<const PackedCluster*> held, const std::vector<remap::ClusterId>& volume_ids) {
  std::sort(held.begin(), held.end(), [](const PackedCluster* a, const PackedCluster* b) { return a->id < b->id; });
  const bool same_clusters =
      _volume && std::equal(held.begin(), held.end(), volume_ids.begin(), volume_ids.end(),
                            [](const PackedCluster* a, remap::ClusterId id) { return a->id == id; });
  // The same clusters as last frame: the volume stays (the replicas' contents are static), but
  // it must point at this frame's packets, as the old replicas are gone.
  if (same_clusters) {
    _volume->held = std::move(held);
    return;
  }
  // The new volume is glued from the packets alone: the old one goes first, and the new one's
  // arrays take its pages instead of growing the heap into fresh ones (a fault each).
  _volume.reset();
  _volume = assembleVolume(std::move(held), numClusters(), _scalar_name);
}

void RemapPipeline::holdEverything(int width, int height, bool same_view, RankMaxima& times) {
  if (!_plan || !same_view) {
    _plan.emplace();
    _plan->assignment.pixel_rank.assign(static_cast<size_t>(width) * height, 0);
  }
  if (_volume) return;
  const auto start = Clock::now();
  std::vector<const PackedCluster*> held;
  for (const PackedCluster& p : _own) held.push_back(&p);
  glueVolume(std::move(held), {});
  times.t_cm = secondsSince(start);
}

void RemapPipeline::remapFrame(const pvr::Camera& camera, RankMaxima& times, std::int64_t* sent, PipelineFrame& out) {
  out.remapped = true;
  // Set again when the frame is done: a frame that throws half-way (after freeing the last plan
  // or volume below) leaves the next call to remap from scratch.
  _last_view.reset();
  // ---- 1. work load ----
  auto start = Clock::now();
  remap::Workload workload = gatherWorkload(camera);
  times.t_wlc = secondsSince(start);
  // ---- 2. plan ----
  // The last plan's pixel map goes before the new one is made, whose storage can then take its
  // pages: made while it lived, each frame's map grew the heap by its 4 bytes a pixel.
  std::vector<remap::Rank> last_regions;  // auto's candidates start from them
  if (_plan) last_regions = std::move(_plan->assignment.pixel_rank);
  _plan.reset();
  _plan = planAndAgree(workload, last_regions);
  last_regions = std::vector<remap::Rank>();
  const remap::FramePlan& plan = *_plan;
  times.t_hf = plan.t_hf;
  times.t_hp = plan.t_hp;
  // ---- 3. who can draw what: a rank's volume holds its own clusters, the replicas this
  // frame's region needs and, stale, those of the window's earlier remaps (migrate) ----
  if (sharing()) {
    start = Clock::now();
    const remap::ClusterRanks volumes = _window->volumesAfter(plan.coverage);
    _share = _share_planner.plan(workload, plan.assignment.pixel_rank, volumes, _size, _rank, _options.share_margin);
    _share_volume_size = 0;
    for (remap::ClusterId c = 0; c < numClusters(); ++c) {
      const auto in = volumes.of(c);
      _share_volume_size += std::binary_search(in.begin(), in.end(), _rank);
    }
    out.t_share = secondsSince(start);
  }
  // ---- 4. migration ----
  start = Clock::now();
  // The ids the volume was glued from, read now: migration replaces the replica packets the
  // volume's pointers refer to.
  std::vector<remap::ClusterId> volume_ids;
  if (_volume)
    for (const PackedCluster* p : _volume->held) volume_ids.push_back(p->id);
  migrate(plan.migration, plan.coverage, sent);
  _window->advance(plan.coverage);
  // The volume: own clusters this rank's region needs (with sharing: all of them), the replicas
  // and the stale copies.
  std::vector<const PackedCluster*> held;
  for (const PackedCluster& p : _own) {
    const auto covers = plan.coverage.of(p.id);
    if (sharing() || std::binary_search(covers.begin(), covers.end(), _rank)) held.push_back(&p);
  }
  for (const PackedCluster& p : _replicas) held.push_back(&p);
  if (sharing())
    for (const PackedCluster& p : _stale) held.push_back(&p);
  // The plan must know this rank's volume exactly, or a helper could draw from a volume that
  // lacks a cell.
  if (sharing() && static_cast<std::int64_t>(held.size()) != _share_volume_size)
    throw std::runtime_error("pixel sharing: this rank holds " + std::to_string(held.size()) +
                             " clusters, the plan assumed " + std::to_string(_share_volume_size));
  glueVolume(std::move(held), volume_ids);
  times.t_cm = secondsSince(start);
  _spare_load = std::move(workload.pixel_load);  // the next remap's load image, without zeroing it
}

RemapPipeline::LocalRender RemapPipeline::renderRegion(const pvr::Camera& camera, const pvr::TransferFunction& tf,
                                                       pvr::RenderOptions options, RankMaxima& times) {
  const int width = camera.width(), height = camera.height();
  const bool share_now = sharing() && _share;
  const pvr::PixelSet mine = _size == 1  ? pvr::PixelSet::fullFrame(width, height)
                             : share_now ? _share->drawable()
                                         : pixelsOf(_plan->assignment.pixel_rank, _rank, width, height);
  std::optional<SharingSource> source;
  if (share_now) {
    source.emplace(*_share, *_share_counters, _comm, _options.sharing == PipelineOptions::Sharing::kOn);
    options.source = &*source;
  }
  if (!options.range) options.range = _value_range;  // a frame may map the colours over another range
  options.convex = false;  // a cut-out is not convex in general; the entry table copes either way
  options.inverted = std::span<const std::uint8_t>(_volume->inverted);
  options.cut_faces = _volume->cut_faces;
  const auto start = Clock::now();
  LocalRender local;
  if (_volume->mesh.numCells() > 0) {
    local.result = pvr::render(_volume->mesh, camera, tf, options, mine, std::move(_gather_buffers.canvas));
  } else {
    local.result.image = std::move(_gather_buffers.canvas);
    local.result.image.reset(width, height);
  }
  times.t_lr = secondsSince(start);
  // Waiting for the slowest renderer is idle time, measured here, before any other collective
  // would absorb it.
  const auto idle_start = Clock::now();
  MPI_Barrier(_comm);
  times.t_idle = secondsSince(idle_start);
  if (!source) {
    if (!local.result.cut_crossings.empty()) local.missing_cells = missingCells(*_volume, local.result.cut_crossings);
    local.drawn = mine;
    return local;
  }
  // Nothing to draw from: the exclusive pixels stay empty.
  std::vector<pvr::PixelSpan> drawn = _volume->mesh.numCells() > 0 ? source->drawn() : _share->exclusive;
  local.samples_for = source->samplesFor();
  local.missing_cells =
      settleShared(camera, tf, options, local.result, drawn, local.samples_for, &local.redrawn_pixels);
  local.helped_pixels = source->helpedPixels();
  local.drawn = pvr::PixelSet::fromSpans(std::move(drawn));
  local.shared = true;
  return local;
}

void RemapPipeline::updateSpeeds(const std::vector<RankRow>& rows) {
  if (_options.adapt_speed && _size > 1) {
    // Samples per second of each rank, averaged with the earlier frames (half weight each
    // frame); a rank with too little work to time keeps its old figure.
    if (_speeds.size() != static_cast<size_t>(_size)) _speeds.assign(_size, 0.0);
    for (int r = 0; r < _size; ++r) {
      if (rows[r].samples < 1e4 || !(rows[r].t_lr > 0.0)) continue;
      const double speed = rows[r].samples / rows[r].t_lr;
      _speeds[r] = _speeds[r] > 0.0 ? 0.5 * (_speeds[r] + speed) : speed;
    }
    if (std::any_of(_speeds.begin(), _speeds.end(), [](double v) { return !(v > 0.0); })) _speeds.clear();
  }
  if (!_speeds.empty()) {
    // One noisy frame must not starve a rank: speeds stay within a factor 4 of the median.
    std::vector<double> sorted = _speeds;
    std::nth_element(sorted.begin(), sorted.begin() + _size / 2, sorted.end());
    const double median = sorted[_size / 2];
    for (double& v : _speeds) v = std::clamp(v, 0.25 * median, 4.0 * median);
  }
}

void RemapPipeline::report(LocalRender local, RankMaxima times, std::int64_t sent_bytes, Clock::time_point frame_start,
                           PipelineFrame& out) {
  const pvr::RenderStats& st = local.result.stats;
  // Under sharing the render's set is every pixel this rank could draw; count those it drew.
  const RankCounts mine{local.shared ? local.drawn.size() : st.pixels,
                        st.rays,
                        st.samples,
                        st.segments,
                        st.steps,
                        st.lost_rays,
                        st.terminated_rays,
                        st.recast_rays,
                        local.missing_cells,
                        sent_bytes,
                        local.helped_pixels,
                        local.redrawn_pixels};
  RankCounts sum;
  constexpr int kCounts = sizeof(RankCounts) / sizeof(std::int64_t);
  static_assert(sizeof(RankCounts) == kCounts * sizeof(std::int64_t));
  MPI_Reduce(&mine, &sum, kCounts, MPI_INT64_T, MPI_SUM, 0, _comm);
  // The partition's true load: every pixel's samples charged to its owner, whoever drew it.
  std::vector<std::int64_t> owner_samples(_size, 0);
  if (local.shared)
    MPI_Reduce(local.samples_for.data(), owner_samples.data(), _size, MPI_INT64_T, MPI_SUM, 0, _comm);
  // Per rank, for the dissection (and the speeds): samples, segments, cells held, render time.
  double held_bytes = 0.0;
  for (const auto* packets : {&_own, &_replicas, &_stale})
    for (const PackedCluster& p : *packets) held_bytes += static_cast<double>(p.payloadBytes());
  const RankRow row{static_cast<double>(st.samples), static_cast<double>(st.segments),
                    static_cast<double>(_volume->mesh.numCells()), times.t_lr, st.setup_s, held_bytes};
  constexpr int kRow = sizeof(RankRow) / sizeof(double);
  static_assert(sizeof(RankRow) == kRow * sizeof(double));
  std::vector<RankRow> rows(_size);
  MPI_Allgather(&row, kRow, MPI_DOUBLE, rows.data(), kRow, MPI_DOUBLE, _comm);
  updateSpeeds(rows);
  std::vector<double> loads(_size, 0.0);
  if (_rank == 0) {
    for (int r = 0; r < _size; ++r) {
      loads[r] = local.shared ? static_cast<double>(owner_samples[r]) : rows[r].samples;
      out.rank_samples.push_back(static_cast<std::int64_t>(rows[r].samples));
      out.rank_segments.push_back(static_cast<std::int64_t>(rows[r].segments));
      out.rank_cells.push_back(static_cast<std::int64_t>(rows[r].cells));
      out.rank_held_bytes.push_back(static_cast<std::int64_t>(rows[r].held_bytes));
      out.rank_t_lr.push_back(rows[r].t_lr);
      out.rank_t_setup.push_back(rows[r].t_setup);
    }
  }
  const auto gather_start = Clock::now();
  out.image = gatherImage(_comm, std::move(local.result.image), local.drawn, &_gather_buffers);
  times.t_gather = secondsSince(gather_start);
  times.t_frame = secondsSince(frame_start);
  times.held_cells = static_cast<double>(_volume->mesh.numCells());
  RankMaxima max;
  constexpr int kTimes = sizeof(RankMaxima) / sizeof(double);
  static_assert(sizeof(RankMaxima) == kTimes * sizeof(double));
  MPI_Reduce(&times, &max, kTimes, MPI_DOUBLE, MPI_MAX, 0, _comm);

  out.t_wlc = max.t_wlc, out.t_hf = max.t_hf, out.t_hp = max.t_hp, out.t_cm = max.t_cm, out.t_lr = max.t_lr;
  out.t_idle = max.t_idle, out.t_gather = max.t_gather, out.t_frame = max.t_frame;
  out.held_cells_max = static_cast<std::int64_t>(max.held_cells);
  out.totals = st;
  out.totals.pixels = sum.pixels, out.totals.rays = sum.rays, out.totals.samples = sum.samples;
  out.totals.segments = sum.segments, out.totals.steps = sum.steps, out.totals.lost_rays = sum.lost_rays;
  out.totals.terminated_rays = sum.terminated_rays, out.totals.recast_rays = sum.recast_rays;
  out.helped_pixels = sum.helped_pixels;
  out.redrawn_pixels = sum.redrawn_pixels;
  out.missing_cells = sum.missing_cells;
  out.migrated_bytes = sum.sent_bytes;
  if (local.shared && _rank == 0 && sum.pixels != _share->assigned_pixels) {
    // Every pixel of the partition drawn exactly once (counted as the plan read the pixel map), or
    // the claims went wrong.
    throw std::runtime_error("pixel sharing: the ranks drew " + std::to_string(sum.pixels) +
                             " pixels, the partition has " + std::to_string(_share->assigned_pixels));
  }
  out.shared_pixels = local.shared ? _share->sharedPixels() : 0;
  const remap::FramePlan& plan = *_plan;
  out.tvoc_bytes = out.remapped ? plan.tvoc_bytes : 0;  // not remapped: nothing moved, the replicas stay
  out.km1 = out.remapped ? plan.assignment.km1 : -1;
  if (out.remapped && plan.chosen >= 0) {
    out.chosen = plan.chosenName();
    out.li_bound = plan.li_bound;
  }
  out.screen_cells = plan.hypergraph.numScreenVertices();
  out.nets = plan.hypergraph.numNets();
  out.li_est = plan.li_est;
  out.li_true = _rank == 0 ? remap::loadImbalance(loads) : 0.0;
  if (_rank == 0 && _options.pixel_owners) out.pixel_rank = plan.assignment.pixel_rank;
  if (out.remapped) out.speeds = _used_speeds;
}

PipelineFrame RemapPipeline::frame(const pvr::ViewAngles& view, int width, int height, const pvr::TransferFunction& tf,
                                   pvr::RenderOptions render_options) {
  if (sharing()) {
    if (!_share_counters) _share_counters = std::make_unique<ShareCounters>(_comm);  // collective
    _share_counters->reset();  // the last frame's claims all ended at its barriers
  }
  // Start together, so that a rank still busy with the last frame (rank 0 writes the images)
  // is not charged to the first collective of this one (and no claim reaches an unreset counter).
  MPI_Barrier(_comm);
  const auto frame_start = Clock::now();
  const pvr::Camera camera = pvr::Camera::fitted(_bounds, width, height, view);
  PipelineFrame out;
  out.k = _size;
  RankMaxima times;
  std::int64_t sent = 0;
  const bool same_view = _last_view && sameView(*_last_view, view) && _last_width == width && _last_height == height;
  if (_size == 1) holdEverything(width, height, same_view, times);
  else if (!same_view) remapFrame(camera, times, &sent, out);     // steps 1-4
  LocalRender local = renderRegion(camera, tf, render_options, times);  // step 5
  report(std::move(local), times, sent, frame_start, out);        // step 6
  _last_view = view;
  _last_width = width;
  _last_height = height;
  return out;
}

}  // namespace par
