// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The passes that build a mesh (face matching, fold faces, cell order) touch every cell once and
// each cell's result lands in its own slot, so they split into contiguous ranges run on the
// machine's cores; the results do not depend on the number of threads. Meshes of fewer than
// kMinItemsPerThread items a thread stay on the caller's thread.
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

// Calls part(t, begin, end) for the `threads` contiguous ranges [bounds[t], bounds[t + 1]) of
// [0, bounds.back()), all but the first on new threads; rethrows the first failure.
template <class Part>
void runRanges(const std::vector<std::int64_t>& bounds, Part&& part) {
  const int threads = static_cast<int>(bounds.size()) - 1;
  std::vector<std::exception_ptr> failures(static_cast<size_t>(threads));
  {
    std::vector<std::jthread> helpers;
    for (int t = 1; t < threads; ++t)
      helpers.emplace_back([&, t] {
        try {
          part(t, bounds[t], bounds[t + 1]);
        } catch (...) {
          failures[t] = std::current_exception();
        }
      });
    try {
      part(0, bounds[0], bounds[1]);
    } catch (...) {
      failures[0] = std::current_exception();
    }
  }
  for (const std::exception_ptr& f : failures)
    if (f) std::rethrow_exception(f);
}

// Equal ranges of [0, count) for `threads` threads.
inline std::vector<std::int64_t> evenRanges(std::int64_t count, int threads) {
  std::vector<std::int64_t> bounds(static_cast<size_t>(threads) + 1);
  for (int t = 0; t <= threads; ++t) bounds[t] = count * t / threads;
  return bounds;
}

}  // namespace pvr
