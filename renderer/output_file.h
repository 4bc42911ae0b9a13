// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// What every file pvr writes shares: it goes to a temporary file beside the target, renamed into
// place once every byte is out (a reader never sees half a file, and a failed write leaves the
// old file); and VTK XML's inline binary blocks (a UInt64 byte count, then the values
// little-endian, base64-encoded), which the .vti images and the .vtu meshes use.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace pvr {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The temporary name beside `path` (suffix .tmp<pid>), and its rename onto `path` (OutputError if
// that fails; the temporary file is removed then), for writers that open files themselves.
std::filesystem::path temporaryPath(const std::filesystem::path& path);
void renameIntoPlace(const std::filesystem::path& tmp, const std::filesystem::path& path);

// Writes `path` through a temporary file that `fill` writes to. Throws OutputError naming the
// path when it cannot be opened, written or renamed.
void writeAtomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& fill);

std::string base64(std::span<const unsigned char> bytes);

// One inline binary DataArray body of VTK XML with header_type="UInt64".
template <typename T>
std::string vtkBinaryBlock(std::span<const T> values) {
  static_assert(std::is_trivially_copyable_v<T> && (sizeof(T) == 1 || sizeof(T) == 4 || sizeof(T) == 8));
  const std::uint64_t count = static_cast<std::uint64_t>(values.size()) * sizeof(T);
  std::vector<unsigned char> block(sizeof(count) + count);
  for (int b = 0; b < 8; ++b) block[b] = static_cast<unsigned char>(count >> (8 * b));
  unsigned char* out = block.data() + sizeof(count);
  for (const T& v : values) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    for (size_t b = 0; b < sizeof(T); ++b) *out++ = bytes[std::endian::native == std::endian::little ? b : sizeof(T) - 1 - b];
  }
  return base64(block);
}

}  // namespace pvr
