// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "apps/frame_names.h"

#include <cctype>
#include <cstdio>

#include "apps/cli.h"

namespace frame_names {

// An output pattern may hold one integer field (%d, %4d, %04d) and nothing else printf reads.
void checkPattern(const std::string& pattern, const std::string& flag) {
  int fields = 0;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    size_t j = i + 1;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
    if (j >= pattern.size() || pattern[j] != 'd' || j - i > 6)
      throw cli::UsageError(flag + ": a pattern takes one integer field like %04d, got '" + pattern + "'");
    ++fields;
    i = j;
  }
  if (fields > 1) throw cli::UsageError(flag + ": a pattern takes one integer field, got '" + pattern + "'");
  if (pattern.size() > 3000) throw cli::UsageError(flag + ": name too long");
}

std::filesystem::path frameName(const std::string& out, std::size_t frame, std::size_t frames) {
  if (out.find('%') != std::string::npos) {
    char name[4096];
    std::snprintf(name, sizeof name, out.c_str(), static_cast<int>(frame));
    return name;
  }
  if (frames == 1) return out;
  const std::filesystem::path p(out);
  std::filesystem::path name = p.parent_path() / p.stem();
  name += ".";  // appended apart: GCC 12 warns (-Wrestrict, falsely) on std::string(".") + ...
  name += std::to_string(frame);
  name += p.extension();
  return name;
}

}  // namespace frame_names
