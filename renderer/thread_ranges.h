// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Work split over threads whose results do not depend on their number: runOnThreads runs one
// task per thread (the render's walkers); the passes that build a mesh (face matching, fold
// faces, cell order) touch every cell once and write each cell's result into its own slot, so
// they split into contiguous ranges (runRanges). Passes of fewer than kMinItemsPerThread items a
// thread stay on the caller's thread.
#pragma once

#include <algorithm>
#include <cstdint>
#include <exception>
#include <thread>
#include <vector>

namespace pvr {

inline constexpr std::int64_t kMinItemsPerThread = 1 << 18;

// Threads for a pass over `items`: the machine's cores, fewer for small passes, at least 1.
inline int threadsFor(std::int64_t items) {
  const auto cores = static_cast<std::int64_t>(std::max(1u, std::thread::hardware_concurrency()));
  return static_cast<int>(std::clamp<std::int64_t>(items / kMinItemsPerThread, 1, std::min<std::int64_t>(cores, 16)));
}

// Calls task(t) for t in [0, threads), all but t = 0 on new threads, and waits for all; rethrows
// the first failure (by t).
template <class Task>
void runOnThreads(int threads, Task&& task) {
  std::vector<std::exception_ptr> failures(static_cast<size_t>(std::max(threads, 1)));
  auto guarded = [&](int t) {
    try {
      task(t);
    } catch (...) {
      failures[t] = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> helpers;
    for (int t = 1; t < threads; ++t) helpers.emplace_back(guarded, t);
    guarded(0);
  }  // joined
  for (const std::exception_ptr& f : failures)
    if (f) std::rethrow_exception(f);
}

// Calls part(t, begin, end) for the contiguous ranges [bounds[t], bounds[t + 1]) of
// [0, bounds.back()), one thread each (runOnThreads).
template <class Part>
void runRanges(const std::vector<std::int64_t>& bounds, Part&& part) {
  runOnThreads(static_cast<int>(bounds.size()) - 1, [&](int t) { part(t, bounds[t], bounds[t + 1]); });
}

// Equal ranges of [0, count) for `threads` threads.
inline std::vector<std::int64_t> evenRanges(std::int64_t count, int threads) {
  std::vector<std::int64_t> bounds(static_cast<size_t>(threads) + 1);
  for (int t = 0; t <= threads; ++t) bounds[t] = count * t / threads;
  return bounds;
}

}  // namespace pvr
