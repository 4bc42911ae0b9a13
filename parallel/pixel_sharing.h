// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Sharing a frame's rendering between ranks while it runs. The partition balances the estimated
// load, but ranks do not run at the same speed (shared cores drift apart from minute to minute:
// docs/mpi-pipeline.md), and the rank that finishes first would wait at the
// image gather. Many pixels can be drawn by more than one rank: a pixel whose every covering
// cluster (work-load footprint) is in rank h's volume too gives the same colour there bit for bit,
// as a pixel is a function of the cells its ray crosses. So each rank's pixels that another rank
// can draw are cut into units of about equal estimated load, one list per (owner, helper) pair.
// The owner draws the pixels only it can draw first, then claims its units from the front of its
// lists; a helper that has finished its own work claims units from the back. A claim is one
// MPI_Fetch_and_op on a counter in the owner's memory (front and back counts in one 64-bit word),
// so every unit is drawn exactly once. The partition, the migration and the image do not change;
// only who draws a shared pixel depends on timing.
//
// MPI's passive-target atomics need the target to enter the library now and then; every rank does
// (MPI_Iprobe) after every tile it draws, so a claim waits at most about one tile.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

#include "remap/metrics.h"
#include "remap/workload.h"
#include "renderer/render.h"

namespace par {

struct SharePlan {
  remap::Rank ranks = 0, me = 0;
  std::vector<pvr::PixelSpan> exclusive;  // me's pixels no other rank can draw, in tile order (pvr::inTileOrder)
  // Units of the list (owner, helper): [list_first[owner * ranks + helper], list_first[... + 1]);
  // unit u is the spans [unit_first[u], unit_first[u + 1]), in tile order.
  std::vector<std::int64_t> list_first{0}, unit_first{0};
  std::vector<pvr::PixelSpan> spans;
  std::int64_t assigned_pixels = 0;  // pixels of the partition with an owner (any rank's)

  std::int64_t firstUnit(remap::Rank owner, remap::Rank helper) const { return list_first[owner * ranks + helper]; }
  std::int64_t numUnits(remap::Rank owner, remap::Rank helper) const {
    return list_first[owner * ranks + helper + 1] - firstUnit(owner, helper);
  }
  std::span<const pvr::PixelSpan> unit(std::int64_t u) const {
    return {spans.data() + unit_first[u], static_cast<size_t>(unit_first[u + 1] - unit_first[u])};
  }
  // Every pixel me may draw: its own and the units other ranks share with it.
  pvr::PixelSet drawable() const;
  std::int64_t sharedPixels() const;  // in all lists
};

inline constexpr int kMaxSharingRanks = 64;  // the per-pixel rank masks are 64 bits

// Plans frame after frame, keeping its image-sized buffers (fresh ones would cost page faults).
class SharePlanner {
 public:
  // `volume_holders`: per cluster, the ranks whose volume holds it this frame. A pixel is shared
  // with a rank that holds every cluster whose footprint comes within `margin` pixels of it; a
  // pixel without load stays with its rank. Units carry about Σ pixel_load / (k · units_per_rank).
  // k <= kMaxSharingRanks.
  SharePlan plan(const remap::Workload& workload, std::span<const remap::Rank> pixel_rank,
                 const remap::ClusterRanks& volume_holders, remap::Rank k, remap::Rank me, int margin = 1,
                 int units_per_rank = 128);

 private:
  std::vector<std::uint8_t> _able8, _scratch8;
  std::vector<std::uint64_t> _able64, _scratch64;
};

// One counter per (owner, helper) pair, in the owner's memory. Collective to make and to free.
class ShareCounters {
 public:
  explicit ShareCounters(MPI_Comm comm);
  ~ShareCounters();
  ShareCounters(const ShareCounters&) = delete;
  ShareCounters& operator=(const ShareCounters&) = delete;
  // Zeroes this rank's counters. Nobody may claim until every rank has reset (the caller's barrier).
  void reset();
  // The list's next unit, counted from the front (the owner) or from the back (the helper);
  // -1 when the list is used up.
  std::int64_t claim(remap::Rank owner, remap::Rank helper, std::int64_t units, bool front);

 private:
  int _ranks = 0, _rank = 0;
  MPI_Win _window = MPI_WIN_NULL;
  std::int64_t* _counters = nullptr;
};

// The render's pixel source under sharing (pvr::RenderOptions::source).
class SharingSource final : public pvr::PixelSource {
 public:
  // owner_claims = false leaves every shared unit to the helpers (for tests: it makes sharing
  // happen whatever the timing).
  SharingSource(const SharePlan& plan, ShareCounters& counters, MPI_Comm comm, bool owner_claims = true);
  bool next(std::int64_t samples, std::vector<pvr::PixelSpan>& batch) override;

  const std::vector<pvr::PixelSpan>& drawn() const { return _drawn; }  // every span handed out
  // Ray-cell intersections drawn for each owner's pixels (the partition's true load).
  const std::vector<std::int64_t>& samplesFor() const { return _samples_for; }
  std::int64_t helpedPixels() const { return _helped_pixels; }  // drawn for other owners

 private:
  void hand(std::span<const pvr::PixelSpan> spans, remap::Rank owner, std::vector<pvr::PixelSpan>& batch);
  // Hands out the spans of _pending's first tile; false when nothing is pending.
  bool handTile(std::vector<pvr::PixelSpan>& batch);

  const SharePlan& _plan;
  ShareCounters& _counters;
  MPI_Comm _comm;
  bool _owner_claims;
  enum class Phase { kExclusive, kOwnUnits, kHelp, kDone } _phase = Phase::kExclusive;
  std::span<const pvr::PixelSpan> _pending;  // what is left of the exclusive pixels or of a claimed unit
  remap::Rank _pending_owner = -1;
  remap::Rank _step = 1;  // the list being worked: helper or owner me + _step (mod ranks)
  remap::Rank _last_owner = -1;
  std::int64_t _last_samples = 0;
  std::vector<pvr::PixelSpan> _drawn;
  std::vector<std::int64_t> _samples_for;
  std::int64_t _helped_pixels = 0;
};

}  // namespace par
