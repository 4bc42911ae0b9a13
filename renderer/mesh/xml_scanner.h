// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The smallest XML pull scanner the .vtu reader needs: start, end and empty-element tags with
// their attributes, and the text between tags, over a byte buffer it does not own. Declarations,
// processing instructions, comments and CDATA are skipped or returned as text. It does no
// validation beyond what it needs to find tags, and stops where the caller stops asking, so binary
// bytes after <AppendedData> are never scanned.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pvr::io {

struct XmlTag {
  enum class Kind { kStart, kEnd, kEmpty } kind = Kind::kStart;
  std::string_view name;
  std::vector<std::pair<std::string_view, std::string>> attributes;  // values with entities decoded
  size_t begin = 0;  // offset of '<'
  size_t end = 0;    // offset just past '>'

  const std::string* attribute(std::string_view key) const {
    for (const auto& [k, v] : attributes) {
      if (k == key) return &v;
    }
    return nullptr;
  }
};

class XmlScanner {
 public:
  explicit XmlScanner(std::string_view text) : _text(text) {}

  // The next tag; text before it is appended to `text` when given. nullopt at the end of the
  // input. Throws std::runtime_error (with the offset) on a malformed tag.
  std::optional<XmlTag> next(std::string* text = nullptr);
  size_t position() const { return _pos; }
  // 1-based line of an offset, for messages.
  int lineOf(size_t offset) const;

 private:
  std::string_view _text;
  size_t _pos = 0;
  // lineOf's last answer: the readers ask in increasing order, so counting resumes from there
  // (counting from the start each time made a file of many tags quadratic).
  mutable size_t _counted_to = 0;
  mutable int _lines_before = 0;
};

std::string decodeXmlEntities(std::string_view raw);

}  // namespace pvr::io
