// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "parallel/image_exchange.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace par {

pvr::PixelSet rowBlock(Rank rank, int ranks, int width, int height) {
  const int y0 = static_cast<int>(static_cast<long long>(height) * rank / ranks);
  const int y1 = static_cast<int>(static_cast<long long>(height) * (rank + 1) / ranks);
  return pvr::PixelSet::rectangle(0, y0, width, y1);
}

pvr::PixelSet interleavedRows(Rank rank, int ranks, int width, int height) {
  std::vector<pvr::PixelSpan> spans;
  for (int y = rank; y < height; y += ranks) spans.push_back({y, 0, width});
  return pvr::PixelSet::fromSpans(std::move(spans));
}

namespace {

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI error in ") + what);
}

}  // namespace

pvr::Image gatherImage(MPI_Comm comm, pvr::Image local, const pvr::PixelSet& mine, GatherBuffers* buffers) {
  GatherBuffers scratch;
  GatherBuffers& b = buffers ? *buffers : scratch;
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const bool root = rank == 0;
  // Pack: 3 ints per span, 4 floats per pixel. Rank 0's own pixels are already in place in its
  // image, which becomes the result: it sends nothing (no packing and copying back of its half
  // of the frame, no fresh image).
  std::vector<int>& spans = b.spans;
  std::vector<float>& pixels = b.pixels;
  spans.clear();
  pixels.clear();
  // A frame that needs more room than any before would grow the heap, and fresh pages fault
  // (15-40 us each on the machines we measure on): grow the kept buffers with headroom, touched.
  auto make_room = [&](std::vector<float>& v, size_t need) {
    if (!buffers || v.capacity() >= need) return;
    const size_t whole = 4 * static_cast<size_t>(local.width()) * local.height();
    v.resize(std::min(whole, need + need / 2));  // touches the new pages once
  };
  if (!root) {
    make_room(pixels, 4 * static_cast<size_t>(mine.size()));
    pixels.clear();
    for (const pvr::PixelSpan& s : mine.spans()) {
      if (s.x1 <= s.x0) continue;
      spans.insert(spans.end(), {s.y, s.x0, s.x1});
      const float* first = local.pixel(s.x0, s.y);
      pixels.insert(pixels.end(), first, first + 4 * static_cast<size_t>(s.x1 - s.x0));
    }
  }
  const int counts[2] = {static_cast<int>(spans.size()), static_cast<int>(pixels.size())};
  std::vector<int> all_counts(root ? 2 * ranks : 0);
  check(MPI_Gather(counts, 2, MPI_INT, all_counts.data(), 2, MPI_INT, 0, comm), "MPI_Gather");

  std::vector<int> span_counts, span_offsets, pixel_counts, pixel_offsets;
  std::vector<int>& all_spans = b.all_spans;
  std::vector<float>& all_pixels = b.all_pixels;
  if (root) {
    int span_total = 0, pixel_total = 0;
    for (int r = 0; r < ranks; ++r) {
      span_counts.push_back(all_counts[2 * r]);
      span_offsets.push_back(span_total);
      span_total += all_counts[2 * r];
      pixel_counts.push_back(all_counts[2 * r + 1]);
      pixel_offsets.push_back(pixel_total);
      pixel_total += all_counts[2 * r + 1];
    }
    all_spans.resize(span_total);
    make_room(all_pixels, static_cast<size_t>(pixel_total));
    all_pixels.resize(pixel_total);
  }
  check(MPI_Gatherv(spans.data(), counts[0], MPI_INT, all_spans.data(), span_counts.data(), span_offsets.data(),
                    MPI_INT, 0, comm),
        "MPI_Gatherv (spans)");
  check(MPI_Gatherv(pixels.data(), counts[1], MPI_FLOAT, all_pixels.data(), pixel_counts.data(), pixel_offsets.data(),
                    MPI_FLOAT, 0, comm),
        "MPI_Gatherv (pixels)");
  if (!root) {
    if (buffers) buffers->canvas = std::move(local);
    return {};
  }

  std::size_t p = 0;
  for (std::size_t i = 0; i + 2 < all_spans.size(); i += 3) {
    const int y = all_spans[i], x0 = all_spans[i + 1], x1 = all_spans[i + 2];
    std::memcpy(local.pixel(x0, y), all_pixels.data() + p, sizeof(float) * 4 * static_cast<size_t>(x1 - x0));
    p += 4 * static_cast<size_t>(x1 - x0);
  }
  return local;
}

}  // namespace par
