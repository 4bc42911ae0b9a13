// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "parallel/pixel_sharing.h"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>

#include "remap/load_sums.h"

namespace par {
namespace {

constexpr int kProgressTag = 7401;  // never sent: MPI_Iprobe on it only lets MPI make progress

// A unit being filled: its spans and estimated load.
struct OpenUnit {
  std::vector<pvr::PixelSpan> spans;
  double load = 0.0;
};

// Appends pixels [x0, x1) of row y, merging with the last span when they touch.
void appendRun(std::vector<pvr::PixelSpan>& spans, int y, int x0, int x1) {
  if (!spans.empty() && spans.back().y == y && spans.back().x1 == x0) {
    spans.back().x1 = x1;
  } else {
    spans.push_back({y, x0, x1});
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
    // A box of radius `margin` is `margin` boxes of radius 1, each clamped at the image's edges
    // like the wide one; radius 1 passes are plain three-way ANDs the compiler vectorises.
    scratch.resize(n);
    for (int pass = 0; pass < margin; ++pass) {
      for (int y = 0; y < height; ++y) {
        const Mask* in = able.data() + static_cast<size_t>(y) * width;
        Mask* out = scratch.data() + static_cast<size_t>(y) * width;
        if (width == 1) {
          out[0] = in[0];
          continue;
        }
        out[0] = static_cast<Mask>(in[0] & in[1]);
        for (int x = 1; x + 1 < width; ++x) out[x] = static_cast<Mask>(in[x - 1] & in[x] & in[x + 1]);
        out[width - 1] = static_cast<Mask>(in[width - 2] & in[width - 1]);
      }
      for (int y = 0; y < height; ++y) {
        Mask* out = able.data() + static_cast<size_t>(y) * width;
        const Mask* mid = scratch.data() + static_cast<size_t>(y) * width;
        const Mask* up = y > 0 ? mid - width : mid;
        const Mask* down = y + 1 < height ? mid + width : mid;
        for (int x = 0; x < width; ++x) out[x] = static_cast<Mask>(up[x] & mid[x] & down[x]);
      }
    }
  }
  // Footprint pixels carry load (workload.h): elsewhere nothing is shared.
  for (size_t p = 0; p < n; ++p) able[p] = workload.pixel_load[p] > 0.0 ? able[p] : Mask{0};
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
  // Only the units' size depends on it (not the partition, the migration or the image).
  const double total = remap::runSum(workload.pixel_load.data(), workload.pixel_load.size());
  const double unit_load = total / (static_cast<double>(k) * std::max(1, units_per_rank));
  std::vector<std::vector<OpenUnit>> lists(static_cast<size_t>(k) * k);
  // Run by run: a run of pixels with one owner and one mask has one helper.
  for (int y = 0; y < height; ++y) {
    const size_t row = static_cast<size_t>(y) * width;
    const remap::Rank* rank_row = pixel_rank.data() + row;
    const double* load_row = workload.pixel_load.data() + row;
    const Mask* able_row = share ? able.data() + row : nullptr;
    for (int x = 0; x < width;) {
      const remap::Rank owner = rank_row[x];
      if (owner == remap::kNoRank) {
        ++x;
        continue;
      }
      int end = x + 1;
      remap::Rank helper = -1;
      if (share) {
        const Mask mask = able_row[x];
        while (end < width && rank_row[end] == owner && able_row[end] == mask) ++end;
        const Mask others = static_cast<Mask>(mask & ~(Mask{1} << owner));
        for (remap::Rank step = 1; others != 0 && step < k; ++step) {
          const remap::Rank h = (owner + step) % k;  // the next rank after the owner: spreads the helpers
          if (others >> h & 1) {
            helper = h;
            break;
          }
        }
      } else {
        while (end < width && rank_row[end] == owner) ++end;
      }
      plan.assigned_pixels += end - x;
      if (helper < 0) {
        if (owner == me) appendRun(plan.exclusive, y, x, end);
        x = end;
        continue;
      }
      // A unit takes pixels while its load is below unit_load, so it ends at the pixel that
      // reaches it; the next pixel opens a new unit.
      std::vector<OpenUnit>& list = lists[static_cast<size_t>(owner) * k + helper];
      while (x < end) {
        if (list.empty() || list.back().load >= unit_load) list.emplace_back();
        OpenUnit& unit = list.back();
        const int first = x;
        do {
          unit.load += load_row[x];
          ++x;
        } while (x < end && unit.load < unit_load);
        appendRun(unit.spans, y, first, x);
      }
    }
  }
  // Drawn tile by tile, as the render draws a frame of its own (pvr::kTilePixels).
  plan.exclusive = pvr::inTileOrder(plan.exclusive);
  for (size_t l = 0; l < lists.size(); ++l) {
    for (const OpenUnit& u : lists[l]) {
      const std::vector<pvr::PixelSpan> tiled = pvr::inTileOrder(u.spans);
      plan.spans.insert(plan.spans.end(), tiled.begin(), tiled.end());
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

ShareCounters::ShareCounters(MPI_Comm comm) {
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

bool SharingSource::handTile(std::vector<pvr::PixelSpan>& batch) {
  if (_pending.empty()) return false;
  size_t end = 1;
  while (end < _pending.size() && pvr::sameTile(_pending[end], _pending[0])) ++end;
  // Between tiles MPI may serve the other ranks' claims on this rank's counters.
  if (_plan.ranks > 1) {
    int flag = 0;
    MPI_Iprobe(MPI_ANY_SOURCE, kProgressTag, _comm, &flag, MPI_STATUS_IGNORE);
  }
  hand(_pending.first(end), _pending_owner, batch);
  _pending = _pending.subspan(end);
  return true;
}

bool SharingSource::next(std::int64_t samples, std::vector<pvr::PixelSpan>& batch) {
  if (_last_owner >= 0) _samples_for[_last_owner] += samples - _last_samples;
  _last_samples = samples;
  _last_owner = -1;
  const remap::Rank k = _plan.ranks, me = _plan.me;
  // Everything goes out a tile at a time (a claimed unit too), so that a rank claiming from this
  // one's lists waits at most about a tile, not a unit.
  if (handTile(batch)) return true;
  if (_phase == Phase::kExclusive) {
    _phase = _owner_claims ? Phase::kOwnUnits : Phase::kHelp;
    _step = 1;
    _pending = _plan.exclusive;
    _pending_owner = me;
    if (handTile(batch)) return true;
  }
  // The owner's own lists from the front, then the lists it may help with from the back; the
  // list being worked is that of rank me + _step.
  auto claimNext = [&](bool own) {
    for (; _step < k; ++_step) {
      const remap::Rank other = (me + _step) % k, owner = own ? me : other, helper = own ? other : me;
      const std::int64_t u = _counters.claim(owner, helper, _plan.numUnits(owner, helper), own);
      if (u >= 0) {
        _pending = _plan.unit(_plan.firstUnit(owner, helper) + u);
        _pending_owner = owner;
        if (handTile(batch)) return true;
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
