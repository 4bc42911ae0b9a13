// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The one exception every mesh reader throws on bad input. Its message is a single line,
// "file:line: field: what" (or "file: field: what" for formats without useful line numbers), and
// the parts stay available so that tests and the CLI can check them separately.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace pvr {

class MeshError : public std::runtime_error {
 public:
  MeshError(const std::filesystem::path& file, int line, std::string field, const std::string& what)
      : std::runtime_error(format(file, line, field, what)), _file(file.string()), _line(line), _field(std::move(field)) {}

  const std::string& file() const { return _file; }
  int line() const { return _line; }  // 0 when the format has no line to point at
  const std::string& field() const { return _field; }

 private:
  static std::string format(const std::filesystem::path& file, int line, const std::string& field, const std::string& what) {
    std::string s = file.string();
    if (line > 0) {
      s.push_back(':');
      s.append(std::to_string(line));
    }
    s.append(": ").append(field).append(": ").append(what);
    // One line, even when the input contained newlines (e.g. a quoted token).
    for (char& c : s) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    return s;
  }

  std::string _file;
  int _line = 0;
  std::string _field;
};

}  // namespace pvr
