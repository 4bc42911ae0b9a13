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
#include "remap/bands.h"
#include "remap/metrics.h"
#include "remap/remap_hypergraph.h"
#include "remap/screen_grid.h"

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
// interleaved lanes, because one chain of dependent multiplies took 3 ms a frame over the 1.44 M
// pixels of a 1200x1200 image.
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

RemapPipeline::Assignment RemapPipeline::assign(const remap::Workload& workload, const remap::RemapHypergraph& rh,
                                                const remap::JaggedCuts* cuts, const remap::ScreenAssignment* bands) {
  const auto start = Clock::now();
  remap::ModelOptions options = _options.partition;
  const bool hypergraph_model = _options.model == remap::Model::kHp1 || _options.model == remap::Model::kHp2;
  const bool portfolio = _options.portfolio && hypergraph_model && _size > 1;
  if (portfolio) options.seed += static_cast<std::uint64_t>(_rank);
  remap::ScreenAssignment a;
  switch (_options.model) {
    case remap::Model::kHp1:
      if (_options.warm_starts) {
        const remap::ScreenAssignment none;
        const remap::ScreenAssignment two = options.two_phase_start ? remap::runTwoPhaseStart(rh, _holders, _size, options) : none;
        const remap::ScreenAssignment jag =
            !options.jagged_start ? none
            : bands               ? *bands
                                  : remap::runJagged(workload, _clustering, _holders, _size, 1, &rh.grid, cuts,
                                                     options.jagged_stripes);
        a = remap::runHp1Warm(rh, workload, _holders, _size, options, two, jag);
      } else {
        a = remap::runHp1(rh, _holders, _size, options);
      }
      break;
    case remap::Model::kHp2: a = remap::runHp2(rh, _holders, _size, options); break;
    case remap::Model::kJagged:
      a = remap::runJagged(workload, _clustering, _holders, _size, 1, nullptr, cuts, options.jagged_stripes);
      break;
    case remap::Model::kBands: a = remap::runBands(workload, _clustering, _holders, _size, options.epsilon); break;
    case remap::Model::kJaggedGrid:
      a = remap::runJagged(workload, _clustering, _holders, _size, rh.grid.g, nullptr, nullptr, options.jagged_stripes);
      break;
  }
  _used_speeds.clear();
  if (_options.adapt_speed && hypergraph_model && _speeds.size() == static_cast<size_t>(_size)) {
    a = remap::fitToSpeeds(rh, _holders, _size, a, _speeds, options);
    _used_speeds = _speeds;
  }
  Assignment out;
  out.km1 = a.km1;
  if (portfolio) {
    // Each rank's TVoC; the lowest wins (ties: the lower rank), and the winner broadcasts its cells.
    const std::int64_t tvoc = remap::totalVolumeOfCommunication(
        remap::migrationPlan(remap::clusterCoverage(workload, a.pixel_rank, _size), _holders), _clustering);
    std::vector<std::int64_t> all(_size);
    MPI_Allgather(&tvoc, 1, MPI_INT64_T, all.data(), 1, MPI_INT64_T, _comm);
    const int winner = static_cast<int>(std::min_element(all.begin(), all.end()) - all.begin());
    std::vector<remap::Rank> cells = a.cell_rank;
    cells.resize(rh.grid.numCells());
    MPI_Bcast(cells.data(), static_cast<int>(cells.size()), MPI_INT32_T, winner, _comm);
    MPI_Bcast(&out.km1, 1, MPI_INT64_T, winner, _comm);
    out.pixel_rank = remap::pixelsFromCells(rh.grid, cells);
  } else {
    out.pixel_rank = std::move(a.pixel_rank);
    // Same inputs and seed on every rank must give the same assignment; prove it (cheaply). A
    // pixel map made from screen cells is a function of the cells and the grid's lines, which
    // are 10^3 numbers where the map is 10^6.
    std::uint64_t h = 0;
    if (!a.cell_rank.empty()) {
      constexpr std::uint64_t kPrime = 1099511628211ull;
      h = hashOf(a.cell_rank);
      h = (h ^ hashOf(rh.grid.col_start)) * kPrime;
      h = (h ^ hashOf(rh.grid.row_start)) * kPrime;
    } else {
      h = hashOf(out.pixel_rank);
    }
    const std::uint64_t mine[2] = {h, ~h};
    std::uint64_t least[2] = {0, 0};  // the smallest hash and the complement of the largest
    MPI_Allreduce(mine, least, 2, MPI_UINT64_T, MPI_MIN, _comm);
    if (least[0] != ~least[1]) throw std::runtime_error("remap: the ranks computed different screen assignments");
  }
  out.t_hp = secondsSince(start);
  return out;
}

void RemapPipeline::migrate(const remap::ClusterRanks& plan, const remap::ClusterRanks& coverage,
                            std::int64_t* sent_bytes) {
  const remap::ClusterId n = numClusters();
  std::vector<std::int32_t> own_index(n, -1);
  for (size_t i = 0; i < _own.size(); ++i) own_index[_own[i].id] = static_cast<std::int32_t>(i);
  std::vector<std::vector<remap::ClusterId>> outgoing(_size);
  std::vector<std::int64_t> send_bytes(_size, 0), recv_bytes(_size, 0);
  remap::ClusterId incoming = 0;
  for (remap::ClusterId c = 0; c < n; ++c) {
    const std::int64_t wire = kPacketHeaderBytes + _clustering.clusters[c].bytes;
    for (remap::Rank r : plan.of(c)) {
      if (_owner[c] == _rank) {
        outgoing[r].push_back(c);
        send_bytes[r] += wire;
      } else if (r == _rank) {
        recv_bytes[_owner[c]] += wire;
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
  const int visible = visibleFrames(), helping = helpingFrames();
  auto in_window = [&](remap::ClusterId c, int from, int to) {  // me in H_from .. H_to
    for (int i = from; i <= to && i <= static_cast<int>(_coverage_history.size()); ++i) {
      const auto covers = _coverage_history[i - 1].of(c);
      if (std::binary_search(covers.begin(), covers.end(), _rank)) return true;
    }
    return false;
  };
  std::vector<PackedCluster> pool = std::move(_replicas);
  for (PackedCluster& p : _stale) pool.push_back(std::move(p));
  _replicas.clear();
  _stale.clear();
  std::vector<std::uint8_t> held(n, 0);  // the plan counted this rank as holding it
  if (_options.keep_replicas)
    for (const PackedCluster& p : pool) held[p.id] = in_window(p.id, 1, visible);
  std::vector<PackedCluster> arrived;
  arrived.reserve(static_cast<size_t>(incoming));
  for (size_t offset = 0; offset < received.size();) {
    PackedCluster p = readPacket(received, offset);
    if (p.id >= n || _owner[p.id] == _rank || held[p.id])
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
    } else if ((_options.keep_replicas && in_window(p.id, 1, visible - 1)) ||
               (helping > 0 && in_window(p.id, visible, visible + helping - 1))) {
      _stale.push_back(std::move(p));
    }
  };
  for (PackedCluster& p : pool)
    if (held[p.id] != 2) keep(std::move(p));
  for (PackedCluster& p : arrived) keep(std::move(p));
}

remap::ClusterRanks RemapPipeline::holdersAfter(const remap::ClusterRanks& coverage, int frames_back) const {
  remap::ClusterRanks out = remap::nextHolders(_owner, coverage);
  for (int i = 0; i < frames_back && i < static_cast<int>(_coverage_history.size()); ++i)
    out = remap::mergeRanks(out, _coverage_history[i]);
  return out;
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
    const remap::Rank owner = _last.pixel_rank[p];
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
  const bool same_view = _last_view && sameView(*_last_view, view) && _last_width == width && _last_height == height;
  std::vector<const PackedCluster*> held;
  // The ids the volume was glued from, read now: migration replaces the replica packets the
  // volume's pointers refer to.
  std::vector<remap::ClusterId> volume_ids;
  if (_volume)
    for (const PackedCluster* p : _volume->held) volume_ids.push_back(p->id);
  double t_wlc = 0.0, t_hf = 0.0, t_cm = 0.0;
  std::int64_t sent = 0;
  bool rebuild = false;
  if (_size == 1) {
    // One rank holds every cluster and renders every pixel: nothing to remap.
    if (!_volume || !same_view) _last.pixel_rank.assign(static_cast<size_t>(width) * height, 0);
    if (!_volume) {
      for (const PackedCluster& p : _own) held.push_back(&p);
      rebuild = true;
    }
  } else if (!same_view) {
    out.remapped = true;
    // Set again when the frame is done: a frame that throws half-way (after freeing the last pixel
    // map or volume below) leaves the next call to remap from scratch.
    _last_view.reset();
    auto start = Clock::now();
    remap::Workload workload = gatherWorkload(camera);
    t_wlc = secondsSince(start);
    // The grid's jagged cuts serve hp1's jagged start and jagged itself: computed once.
    remap::JaggedCuts cuts, band_cuts;
    // With band_start, hp1's bands come first: the grid takes their cuts (remap/bands.h). Their
    // time is hp1's (runHp1Warm charges them as its jagged start), not the grid's.
    const bool bands_first =
        _options.model == remap::Model::kHp1 && _options.partition.bandsStartHp1(_options.warm_starts);
    const remap::ScreenAssignment bands =
        bands_first ? remap::runBands(workload, _clustering, _holders, _size, _options.partition.bandBound(), &band_cuts)
                    : remap::ScreenAssignment{};
    start = Clock::now();
    const remap::ScreenGrid grid =
        remap::remapGrid(workload, _size, _options.target_cells, _options.refine_grid, _options.align_grid, &cuts,
                         _options.partition.jagged_stripes, bands_first ? &band_cuts : nullptr);
    const remap::RemapHypergraph rh = remap::buildRemapHypergraph(workload, grid, _clustering);
    t_hf = secondsSince(start);
    // The last partition's pixel map goes before the new one is made, whose storage can then take
    // its pages: made while it lived, each frame's map grew the heap by its 4 bytes a pixel.
    _last.pixel_rank = std::vector<remap::Rank>();  // (= {} would keep its capacity)
    _last = assign(workload, rh, cuts.rows.empty() ? nullptr : &cuts, bands_first ? &bands : nullptr);
    _last_screen_cells = rh.numScreenVertices();
    _last_nets = rh.numNets();
    _last_li_est = remap::loadImbalance(remap::rankLoads(workload.pixel_load, _last.pixel_rank, _size));
    const remap::ClusterRanks coverage = remap::clusterCoverage(workload, _last.pixel_rank, _size);
    const remap::ClusterRanks plan = remap::migrationPlan(coverage, _holders);
    out.tvoc_bytes = remap::totalVolumeOfCommunication(plan, _clustering);
    if (sharing()) {
      // Who can draw what: a rank's volume holds its own clusters, the replicas this frame's
      // region needs and, stale, those the regions of the last share_history remaps needed
      // (migrate).
      start = Clock::now();
      const remap::ClusterRanks volumes = holdersAfter(coverage, visibleFrames() - 1 + helpingFrames());
      _share = _share_planner.plan(workload, _last.pixel_rank, volumes, _size, _rank, _options.share_margin);
      _share_volume_size = 0;
      for (remap::ClusterId c = 0; c < numClusters(); ++c) {
        const auto in = volumes.of(c);
        _share_volume_size += std::binary_search(in.begin(), in.end(), _rank);
      }
      out.t_share = secondsSince(start);
    }

    start = Clock::now();
    migrate(plan, coverage, &sent);
    if (_options.keep_replicas) _holders = holdersAfter(coverage, visibleFrames() - 1);
    // The volume: own clusters this rank's region needs (with sharing: all of them), the replicas
    // and the stale copies.
    for (const PackedCluster& p : _own) {
      const auto covers = coverage.of(p.id);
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
    _coverage_history.push_front(coverage);
    while (static_cast<int>(_coverage_history.size()) > visibleFrames() + helpingFrames()) _coverage_history.pop_back();
    rebuild = true;
    t_cm = secondsSince(start);
    _spare_load = std::move(workload.pixel_load);  // the next remap's load image, without zeroing it
  }
  if (rebuild) {
    const auto start = Clock::now();
    std::sort(held.begin(), held.end(), [](const PackedCluster* a, const PackedCluster* b) { return a->id < b->id; });
    const bool same_clusters =
        _volume && std::equal(held.begin(), held.end(), volume_ids.begin(), volume_ids.end(),
                              [](const PackedCluster* a, remap::ClusterId id) { return a->id == id; });
    // The same clusters as last frame: the volume stays (the replicas' contents are static), but
    // it must point at this frame's packets, as the old replicas are gone.
    if (same_clusters) {
      _volume->held = std::move(held);
    } else {
      // The new volume is glued from the packets alone: the old one goes first, and the new one's
      // arrays take its pages instead of growing the heap into fresh ones (a fault each).
      _volume.reset();
      _volume = assembleVolume(std::move(held), numClusters(), _scalar_name);
    }
    t_cm += secondsSince(start);
  }
  // ---- local rendering ----
  const bool share_now = sharing() && _share;
  const pvr::PixelSet mine = _size == 1  ? pvr::PixelSet::fullFrame(width, height)
                             : share_now ? _share->drawable()
                                         : pixelsOf(_last.pixel_rank, _rank, width, height);
  std::optional<SharingSource> source;
  if (share_now) {
    source.emplace(*_share, *_share_counters, _comm, _options.sharing == PipelineOptions::Sharing::kOn);
    render_options.source = &*source;
  }
  render_options.range = _value_range;
  render_options.convex = false;  // a cut-out is not convex in general; the entry table copes either way
  render_options.inverted = std::span<const std::uint8_t>(_volume->inverted);
  render_options.cut_faces = _volume->cut_faces;
  const auto lr_start = Clock::now();
  pvr::RenderResult local;
  if (_volume->mesh.numCells() > 0) {
    local = pvr::render(_volume->mesh, camera, tf, render_options, mine, std::move(_gather_buffers.canvas));
  } else {
    local.image = std::move(_gather_buffers.canvas);
    local.image.reset(width, height);
  }
  const double t_lr = secondsSince(lr_start);

  // Waiting for the slowest renderer is idle time, measured here, before any other collective
  // would absorb it.
  const auto idle_start = Clock::now();
  MPI_Barrier(_comm);
  const double t_idle = secondsSince(idle_start);
  std::int64_t missing = 0, redrawn = 0;
  std::vector<pvr::PixelSpan> drawn;
  std::vector<std::int64_t> samples_for;  // with sharing: the samples drawn for each owner's pixels
  if (source) {
    drawn = _volume->mesh.numCells() > 0 ? source->drawn() : _share->exclusive;  // nothing to draw from: empty pixels
    samples_for = source->samplesFor();
    missing = settleShared(camera, tf, render_options, local, drawn, samples_for, &redrawn);
  } else if (!local.cut_crossings.empty()) {
    missing = missingCells(*_volume, local.cut_crossings);
  }

  // ---- totals at rank 0 ----
  const pvr::RenderStats& st = local.stats;
  const std::int64_t helped = source ? source->helpedPixels() : 0;
  // Under sharing the render's set is every pixel this rank could draw; count those it drew.
  const std::int64_t pixels = source ? pvr::PixelSet::fromSpans(drawn).size() : st.pixels;
  const std::int64_t counters[12] = {pixels, st.rays, st.samples, st.segments, st.steps, st.lost_rays,
                                     st.terminated_rays, missing, sent, st.recast_rays, helped, redrawn};
  std::int64_t sums[12] = {};
  MPI_Reduce(counters, sums, 12, MPI_INT64_T, MPI_SUM, 0, _comm);
  // The partition's true load: every pixel's samples charged to its owner, whoever drew it.
  std::vector<std::int64_t> owner_samples(_size, 0);
  if (source) {
    MPI_Reduce(samples_for.data(), owner_samples.data(), _size, MPI_INT64_T, MPI_SUM, 0, _comm);
  }
  // Per rank, for the dissection: samples, segments, cells held, render time.
  constexpr int kPerRank = 5;
  const double per_rank[kPerRank] = {static_cast<double>(st.samples), static_cast<double>(st.segments),
                                     static_cast<double>(_volume->mesh.numCells()), t_lr, st.setup_s};
  std::vector<double> ranks_table(static_cast<size_t>(_size) * kPerRank, 0.0);
  MPI_Allgather(per_rank, kPerRank, MPI_DOUBLE, ranks_table.data(), kPerRank, MPI_DOUBLE, _comm);
  if (_options.adapt_speed && _size > 1) {
    // Samples per second of each rank, averaged with the earlier frames (half weight each
    // frame); a rank with too little work to time keeps its old figure.
    if (_speeds.size() != static_cast<size_t>(_size)) _speeds.assign(_size, 0.0);
    for (int r = 0; r < _size; ++r) {
      const double samples = ranks_table[kPerRank * r], seconds = ranks_table[kPerRank * r + 3];
      if (samples < 1e4 || !(seconds > 0.0)) continue;
      const double speed = samples / seconds;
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
  std::vector<double> loads(_size, 0.0);
  if (_rank == 0) {
    for (int r = 0; r < _size; ++r) {
      const double* row = ranks_table.data() + kPerRank * r;
      loads[r] = source ? static_cast<double>(owner_samples[r]) : row[0];
      out.rank_samples.push_back(static_cast<std::int64_t>(row[0]));
      out.rank_segments.push_back(static_cast<std::int64_t>(row[1]));
      out.rank_cells.push_back(static_cast<std::int64_t>(row[2]));
      out.rank_t_lr.push_back(row[3]);
      out.rank_t_setup.push_back(row[4]);
    }
  }
  const auto gather_start = Clock::now();
  out.image = gatherImage(_comm, std::move(local.image), source ? pvr::PixelSet::fromSpans(std::move(drawn)) : mine,
                          &_gather_buffers);
  const double t_gather = secondsSince(gather_start);
  const double t_frame = secondsSince(frame_start);
  const double times[9] = {t_wlc, t_hf, out.remapped ? _last.t_hp : 0.0, t_cm, t_lr, t_gather, t_frame,
                           static_cast<double>(_volume->mesh.numCells()), t_idle};
  double maxima[9] = {};
  MPI_Reduce(times, maxima, 9, MPI_DOUBLE, MPI_MAX, 0, _comm);
  out.t_idle = maxima[8];

  out.t_wlc = maxima[0], out.t_hf = maxima[1], out.t_hp = maxima[2], out.t_cm = maxima[3], out.t_lr = maxima[4];
  out.t_gather = maxima[5], out.t_frame = maxima[6];
  out.held_cells_max = static_cast<std::int64_t>(maxima[7]);
  out.totals = st;
  out.totals.pixels = sums[0], out.totals.rays = sums[1], out.totals.samples = sums[2], out.totals.segments = sums[3];
  out.totals.steps = sums[4], out.totals.lost_rays = sums[5], out.totals.terminated_rays = sums[6];
  out.totals.recast_rays = sums[9];
  out.helped_pixels = sums[10];
  out.redrawn_pixels = sums[11];
  if (source && _rank == 0) {
    // Every pixel of the partition drawn exactly once, or the claims went wrong.
    const std::int64_t expected = _share->assigned_pixels;  // counted as the plan read the pixel map
    if (sums[0] != expected)
      throw std::runtime_error("pixel sharing: the ranks drew " + std::to_string(sums[0]) + " pixels, the partition has " +
                               std::to_string(expected));
  }
  out.shared_pixels = share_now ? _share->sharedPixels() : 0;
  out.missing_cells = sums[7];
  out.migrated_bytes = sums[8];
  if (!out.remapped) out.tvoc_bytes = 0;  // nothing moved: the replicas of the last remap stay
  out.km1 = out.remapped ? _last.km1 : -1;
  out.screen_cells = _size == 1 ? 0 : _last_screen_cells;
  out.nets = _size == 1 ? 0 : _last_nets;
  out.li_est = _size == 1 ? 0.0 : _last_li_est;
  out.li_true = _rank == 0 ? remap::loadImbalance(loads) : 0.0;
  if (_rank == 0 && _options.pixel_owners) out.pixel_rank = _last.pixel_rank;
  if (out.remapped) out.speeds = _used_speeds;
  _last_view = view;
  _last_width = width;
  _last_height = height;
  return out;
}

}  // namespace par
