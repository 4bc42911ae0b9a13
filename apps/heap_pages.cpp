// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "apps/heap_pages.h"

#include <cstdint>
#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace pvr_app {
namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
// Address space the heap takes from the kernel each time it grows: untouched, it costs nothing,
// and one advice covers it.
constexpr int kHeapStep = 256 << 20;

std::uintptr_t g_advised_from = 0;  // the heap in [from, to) is advised
std::uintptr_t g_advised_to = 0;

}  // namespace

void adviseHeapGrowth() {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  if (g_advised_from == 0) return;  // configureHeap was not called, or found no heap to advise
  void* brk_now = sbrk(0);
  if (brk_now == reinterpret_cast<void*>(-1)) return;
  // Only whole huge pages: the kernel backs an aligned 2 MiB range with one page, nothing less.
  const std::uintptr_t from = (g_advised_to + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t to = reinterpret_cast<std::uintptr_t>(brk_now) & ~(kHugePage - 1);
  if (to <= from) return;
  // A kernel without transparent huge pages says EINVAL: the heap then works as before.
  if (madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE) == 0) g_advised_to = to;
#endif
}

long long heapExtent() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || __GLIBC_MINOR__ >= 33)
  const struct mallinfo2 info = mallinfo2();
  return static_cast<long long>(info.arena - info.keepcost);
#else
  return -1;
#endif
}

void configureHeap() {
#if defined(__GLIBC__)
  // Freed blocks stay in the heap (a block of up to 256 MiB never gets its own mapping, which
  // free would unmap), and the heap is never trimmed below 1 GiB of free memory.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, kHeapStep);
#if defined(MADV_HUGEPAGE)
  // The switch for measuring what the advice buys (docs/development.md).
  if (const char* off = std::getenv("PVR_PLAIN_HEAP"); off && *off && *off != '0') return;
  void* before = sbrk(0);
  if (before == reinterpret_cast<void*>(-1)) return;
  // Grow the heap now, by a block larger than what is left at its top, so that the step of
  // address space that comes with it can be advised before anything touches it.
  void* volatile probe = std::malloc(std::size_t{1} << 20);  // volatile: the pair must not be optimised away
  std::free(probe);
  // Under a sanitizer or another allocator the break does not move: nothing to advise.
  g_advised_from = g_advised_to = reinterpret_cast<std::uintptr_t>(before);
  adviseHeapGrowth();
  if (g_advised_to == g_advised_from) g_advised_from = g_advised_to = 0;
#endif
#endif
}

}  // namespace pvr_app
