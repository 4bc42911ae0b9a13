// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/output_file.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <system_error>

namespace pvr {

std::filesystem::path temporaryPath(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp" + std::to_string(::getpid());
  return tmp;
}

void renameIntoPlace(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw OutputError(path.string() + ": cannot rename the temporary file into place");
  }
}

void writeAtomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& fill) {
  const std::filesystem::path tmp = temporaryPath(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw OutputError(path.string() + ": cannot open for writing");
    fill(out);
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw OutputError(path.string() + ": write failed");
    }
  }
  renameIntoPlace(tmp, path);
}

// RFC 4648, with padding, as VTK's inline binary arrays take it.
std::string base64(std::span<const unsigned char> bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    std::uint32_t v = static_cast<std::uint32_t>(bytes[i]) << 16;
    if (n > 1) v |= static_cast<std::uint32_t>(bytes[i + 1]) << 8;
    if (n > 2) v |= bytes[i + 2];
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += n > 1 ? kDigits[(v >> 6) & 63] : '=';
    out += n > 2 ? kDigits[v & 63] : '=';
  }
  return out;
}

}  // namespace pvr
