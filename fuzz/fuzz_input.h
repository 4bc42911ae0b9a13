// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// What every harness shares. The readers take paths, as users give them, so a harness writes its
// input to a file in memory-backed /dev/shm (or $TMPDIR) and calls the real entry point; what a
// reader may throw for bad input is caught, anything else (another exception, a crash, a
// sanitizer report, a hang) is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

namespace fuzz {

// A file of this process holding the given bytes; removed with the object.
class InputFile {
 public:
  InputFile(std::string_view bytes, const char* extension) {
    const char* shm = "/dev/shm";
    const std::filesystem::path dir = std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    _path = dir / ("pvr-fuzz-" + std::to_string(getpid()) + "-" + std::to_string(_count++) + extension);
    std::FILE* f = std::fopen(_path.c_str(), "wb");
    if (!f) std::abort();
    if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) std::abort();
    std::fclose(f);
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove(_path, ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::filesystem::path& path() const { return _path; }

 private:
  static inline int _count = 0;
  std::filesystem::path _path;
};

inline std::string_view bytesOf(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Splits the input at the first occurrence of `separator` (two files from one input, e.g. a
// PLOT3D grid and its solution); without it, the second part is empty.
inline std::pair<std::string_view, std::string_view> splitAt(std::string_view bytes, std::string_view separator) {
  const size_t at = bytes.find(separator);
  if (at == std::string_view::npos) return {bytes, {}};
  return {bytes.substr(0, at), bytes.substr(at + separator.size())};
}

}  // namespace fuzz
