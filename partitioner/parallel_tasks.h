// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Runs tasks 0..count-1 on up to `threads` threads (the caller's among them). Each task writes
// only its own outputs, so the result does not depend on the number of threads or the order in
// which tasks finish. An exception thrown by a task is rethrown once every thread has stopped
// (the one of the lowest-numbered failing task, so that too is the same for any thread count).
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace hgp {

template <class Task>
void runTasks(int count, int threads, const Task& task) {
  std::vector<std::exception_ptr> failure(static_cast<std::size_t>(std::max(0, count)));
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next++; i < count; i = next++) {
      try {
        task(i);
      } catch (...) {
        failure[static_cast<std::size_t>(i)] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < std::min(threads, count); ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& f : failure)
    if (f) std::rethrow_exception(f);
}

}  // namespace hgp
