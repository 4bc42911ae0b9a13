// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "parallel/pixel_sharing.h"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>

namespace par {
namespace {

constexpr int kProgressTag = 7401;  // never sent: MPI_Iprobe on it only lets MPI make progress

// A unit being filled: its spans and estimated load.
struct OpenUnit {
  std::vector<pvr::PixelSpan> spans;
  double load = 0.0;
};

void appendPixel(std::vector<pvr::PixelSpan>& spans, int x, int y) {
  if (!spans.empty() && spans.back().y == y && spans.back().x1 == x) {
    ++spans.back().x1;
  } else {
    spans.push_back({y, x, x + 1});
  }
}

}  // namespace

pvr::PixelSet SharePlan::drawable() const {
  std::vector<pvr::PixelSpan> out = exclusive;
  for (remap::Rank other = 0; other < ranks; ++other) {
    if (other == me) continue;
    for (remap::Rank owner : {me, other}) {
      const remap::Rank helper = owner == me ? other : me;
      const std::int64_t first = firstUnit(owner, helper);
      for (std::int64_t u = first; u < first + numUnits(owner, helper); ++u)
        out.insert(out.end(), unit(u).begin(), unit(u).end());
    }
  }
  return pvr::PixelSet::fromSpans(std::move(out));
}

std::int64_t SharePlan::sharedPixels() const {
  std::int64_t n = 0;
  for (const pvr::PixelSpan& s : spans) n += s.x1 - s.x0;
  return n;
}

namespace {

// Per pixel the ranks (bit r) that hold every cluster whose footprint comes within `margin`
// pixels; 0 where no cluster's footprint lies (nothing to share). Mask is wide enough for k bits.
template <class Mask>
void ableMasks(const remap::Workload& workload, const remap::ClusterRanks& volume_holders, remap::Rank k, int margin,
               std::vector<Mask>& able, std::vector<Mask>& scratch) {
  const int width = workload.width, height = workload.height;
  const size_t n = static_cast<size_t>(width) * height;
  const Mask all = static_cast<Mask>(k >= static_cast<int>(8 * sizeof(Mask)) ? ~Mask{0} : (Mask{1} << k) - 1);
  able.assign(n, all);
  for (remap::ClusterId c = 0; c < workload.numClusters(); ++c) {
    Mask mask = 0;
    for (remap::Rank r : volume_holders.of(c)) mask |= static_cast<Mask>(Mask{1} << r);
    if (mask == all) continue;  // every rank holds it: it excludes nobody
    for (const pvr::PixelSpan& s : workload.footprint(c)) {
      Mask* row = able.data() + static_cast<size_t>(s.y) * width;
      for (int x = s.x0; x < s.x1; ++x) row[x] &= mask;
    }
  }
  // The footprints come from floating-point scan conversion, the renderer's walk from exact
  // predicates: a ray grazing a cluster's outline may cross it though its footprint ends a pixel
  // short. So a pixel is shared only when the pixels around it are too (each footprint grown by
  // `margin`: the masks eroded, rows then columns). What still slips through goes back to the
  // owner (RemapPipeline::settleShared).
  if (margin > 0) {
    scratch.resize(n);
    for (int y = 0; y < height; ++y) {
      const Mask* in = able.data() + static_cast<size_t>(y) * width;
      Mask* out = scratch.data() + static_cast<size_t>(y) * width;
      for (int x = 0; x < width; ++x) {
        Mask m = in[x];
        for (int d = std::max(0, x - margin); d <= std::min(width - 1, x + margin); ++d) m &= in[d];
        out[x] = m;
      }
    }
    for (int y = 0; y < height; ++y) {
      Mask* out = able.data() + static_cast<size_t>(y) * width;
      std::copy_n(scratch.data() + static_cast<size_t>(y) * width, width, out);
      for (int d = std::max(0, y - margin); d <= std::min(height - 1, y + margin); ++d) {
        const Mask* in = scratch.data() + static_cast<size_t>(d) * width;
        for (int x = 0; x < width; ++x) out[x] &= in[x];
      }
    }
  }
  // Footprint pixels carry load (workload.h): elsewhere nothing is shared.
  for (size_t p = 0; p < n; ++p)
    if (!(workload.pixel_load[p] > 0.0)) able[p] = 0;
}

template <class Mask>
SharePlan planWith(const remap::Workload& workload, std::span<const remap::Rank> pixel_rank,
                   const remap::ClusterRanks& volume_holders, remap::Rank k, remap::Rank me, int margin,
                   int units_per_rank, std::vector<Mask>& able, std::vector<Mask>& scratch) {
  const int width = workload.width, height = workload.height;
  SharePlan plan;
  plan.ranks = k;
  plan.me = me;
  plan.list_first.assign(static_cast<size_t>(k) * k + 1, 0);
  const bool share = k > 1;
  if (share) ableMasks(workload, volume_holders, k, margin, able, scratch);
  double total = 0.0;
  for (double v : workload.pixel_load) total += v;
  const double unit_load = total / (static_cast<double>(k) * std::max(1, units_per_rank));
  std::vector<std::vector<OpenUnit>> lists(static_cast<size_t>(k) * k);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t p = static_cast<size_t>(y) * width + x;
      const remap::Rank owner = pixel_rank[p];
      if (owner == remap::kNoRank) continue;
      remap::Rank helper = -1;
      if (share) {
        const Mask others = static_cast<Mask>(able[p] & ~(Mask{1} << owner));
        for (remap::Rank step = 1; others != 0 && step < k; ++step) {
          const remap::Rank h = (owner + step) % k;  // the next rank after the owner: spreads the helpers
          if (others >> h & 1) {
            helper = h;
            break;
          }
        }
      }
      if (helper < 0) {
        if (owner == me) appendPixel(plan.exclusive, x, y);
        continue;
      }
      std::vector<OpenUnit>& list = lists[static_cast<size_t>(owner) * k + helper];
      if (list.empty() || list.back().load >= unit_load) list.emplace_back();
      appendPixel(list.back().spans, x, y);
      list.back().load += workload.pixel_load[p];
    }
  }
  for (size_t l = 0; l < lists.size(); ++l) {
    for (const OpenUnit& u : lists[l]) {
      plan.spans.insert(plan.spans.end(), u.spans.begin(), u.spans.end());
      plan.unit_first.push_back(static_cast<std::int64_t>(plan.spans.size()));
    }
    plan.list_first[l + 1] = plan.list_first[l] + static_cast<std::int64_t>(lists[l].size());
  }
  return plan;
}

}  // namespace

SharePlan SharePlanner::plan(const remap::Workload& workload, std::span<const remap::Rank> pixel_rank,
                             const remap::ClusterRanks& volume_holders, remap::Rank k, remap::Rank me, int margin,
                             int units_per_rank) {
  const size_t n = static_cast<size_t>(workload.width) * workload.height;
  if (pixel_rank.size() != n || workload.pixel_load.size() != n)
    throw std::invalid_argument("planSharing: the rank image or the load image has the wrong size");
  if (k < 1 || me < 0 || me >= k) throw std::invalid_argument("planSharing: bad rank");
  if (volume_holders.offsets.size() != static_cast<size_t>(workload.numClusters()) + 1)
    throw std::invalid_argument("planSharing: holders of the wrong number of clusters");
  // Narrow masks for few ranks: the passes over the image are most of the time.
  if (k > kMaxSharingRanks) throw std::invalid_argument("planSharing: more than 64 ranks");
  if (k <= 8) return planWith(workload, pixel_rank, volume_holders, k, me, margin, units_per_rank, _able8, _scratch8);
  return planWith(workload, pixel_rank, volume_holders, k, me, margin, units_per_rank, _able64, _scratch64);
}

// ---- counters ----

ShareCounters::ShareCounters(MPI_Comm comm) : _comm(comm) {
  MPI_Comm_size(comm, &_ranks);
  MPI_Comm_rank(comm, &_rank);
  void* base = nullptr;
  // A whole number of cache lines per rank: with 3 ranks' 24 bytes, MPICH 4.0.2 (ch4:ucx, shared
  // memory) let other ranks address one rank's counters 8 bytes off from where it reads them
  // (tests/mpi_sharing_test.cpp caught it).
  const MPI_Aint bytes = (static_cast<MPI_Aint>(sizeof(std::int64_t)) * _ranks + 63) / 64 * 64;
  if (MPI_Win_allocate(bytes, sizeof(std::int64_t), MPI_INFO_NULL, comm, &base, &_window) != MPI_SUCCESS)
    throw std::runtime_error("pixel sharing: MPI_Win_allocate failed");
  _counters = static_cast<std::int64_t*>(base);
  std::fill(_counters, _counters + _ranks, 0);
  MPI_Win_lock_all(0, _window);
}

ShareCounters::~ShareCounters() {
  // MPI_Win_free is collective: a rank unwinding from a failure of its own would wait in it for
  // ranks that never come, instead of reaching the MPI_Abort that ends them all.
  if (std::uncaught_exceptions() > 0) return;
  MPI_Win_unlock_all(_window);
  MPI_Win_free(&_window);
}

void ShareCounters::reset() {
  // Through MPI, not a plain store, so that the write is ordered with the atomics in any memory model.
  const std::vector<std::int64_t> zeros(static_cast<size_t>(_ranks), 0);
  MPI_Accumulate(zeros.data(), _ranks, MPI_INT64_T, _rank, 0, _ranks, MPI_INT64_T, MPI_REPLACE, _window);
  MPI_Win_flush(_rank, _window);
}

std::int64_t ShareCounters::claim(remap::Rank owner, remap::Rank helper, std::int64_t units, bool front) {
  if (units <= 0) return -1;
  // Low 32 bits: units taken from the front; high 32: from the back. One atomic add takes one.
  const std::int64_t add = front ? 1 : (std::int64_t{1} << 32);
  std::int64_t old_value = 0;
  MPI_Fetch_and_op(&add, &old_value, MPI_INT64_T, owner, helper, MPI_SUM, _window);
  MPI_Win_flush(owner, _window);
  const std::int64_t taken_front = old_value & 0xffffffff, taken_back = old_value >> 32;
  if (taken_front + taken_back >= units) return -1;
  return front ? taken_front : units - 1 - taken_back;
}

// ---- the render's source ----

SharingSource::SharingSource(const SharePlan& plan, ShareCounters& counters, MPI_Comm comm, bool owner_claims)
    : _plan(plan), _counters(counters), _comm(comm), _owner_claims(owner_claims), _samples_for(plan.ranks, 0) {}

void SharingSource::hand(std::span<const pvr::PixelSpan> spans, remap::Rank owner, std::vector<pvr::PixelSpan>& batch) {
  batch.assign(spans.begin(), spans.end());
  _drawn.insert(_drawn.end(), spans.begin(), spans.end());
  if (owner != _plan.me)
    for (const pvr::PixelSpan& s : spans) _helped_pixels += s.x1 - s.x0;
  _last_owner = owner;
}

bool SharingSource::next(std::int64_t samples, std::vector<pvr::PixelSpan>& batch) {
  if (_last_owner >= 0) _samples_for[_last_owner] += samples - _last_samples;
  _last_samples = samples;
  _last_owner = -1;
  const remap::Rank k = _plan.ranks, me = _plan.me;
  if (_phase == Phase::kExclusive) {
    // One row at a time, letting MPI serve the helpers' claims in between.
    const auto& ex = _plan.exclusive;
    if (_next_exclusive < ex.size()) {
      size_t end = _next_exclusive + 1;
      while (end < ex.size() && ex[end].y == ex[_next_exclusive].y) ++end;
      if (k > 1) {
        int flag = 0;
        MPI_Iprobe(MPI_ANY_SOURCE, kProgressTag, _comm, &flag, MPI_STATUS_IGNORE);
      }
      hand({ex.data() + _next_exclusive, end - _next_exclusive}, me, batch);
      _next_exclusive = end;
      return true;
    }
    _phase = _owner_claims ? Phase::kOwnUnits : Phase::kHelp;
    _step = 1;
  }
  // The owner's own lists from the front, then the lists it may help with from the back; the
  // list being worked is that of rank me + _step.
  auto claimNext = [&](bool own) {
    for (; _step < k; ++_step) {
      const remap::Rank other = (me + _step) % k, owner = own ? me : other, helper = own ? other : me;
      const std::int64_t u = _counters.claim(owner, helper, _plan.numUnits(owner, helper), own);
      if (u >= 0) {
        hand(_plan.unit(_plan.firstUnit(owner, helper) + u), owner, batch);
        return true;
      }
    }
    _step = 1;
    return false;
  };
  if (_phase == Phase::kOwnUnits) {
    if (claimNext(true)) return true;
    _phase = Phase::kHelp;
  }
  if (_phase == Phase::kHelp) {
    if (claimNext(false)) return true;
    _phase = Phase::kDone;
  }
  batch.clear();
  return false;
}

}  // namespace par
