// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Reading and writing the hMETIS formats: `.hgr` hypergraphs, `.fix` fixed-vertex files and
// partition files (one 0-based part per line). Readers are strict about what would corrupt a run
// (bad pins, empty nets, bad counts, overflow) and throw ParseError naming file and line; they
// are lenient where nothing is lost (CRLF, no final newline, trailing blanks) and report harmless
// oddities (duplicate pins, single-pin nets, trailing content) as warnings instead. Writers go
// through a temporary file in the target directory and a rename, so a reader never sees half a
// file.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "partitioner/hypergraph.h"
#include "partitioner/hypergraph_builder.h"

namespace hgp {

// A syntax or semantic error in an input file. `line` is 1-based (the header is a line, and so is
// every comment); 0 when the problem is not tied to a line (missing file, empty file).
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, std::int64_t line, std::string reason);

  const std::string& file() const { return _file; }
  std::int64_t line() const { return _line; }
  const std::string& reason() const { return _reason; }

 private:
  std::string _file;
  std::int64_t _line;
  std::string _reason;
};

// A file could not be written (directory missing, disk full, rename failed). Kept apart from
// ParseError because nothing is wrong with any input.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HgrFile {
  Hypergraph hypergraph;           // duplicate pins and single-pin nets already removed
  BuildStats stats;
  NetId nets_in_file = 0;          // |E| of the header
  VertexId vertices_in_file = 0;   // |V| of the header
  std::int64_t pins_in_file = 0;   // pin entries as written, duplicates included
  int fmt = 0;                     // 0, 1, 10 or 11 (tens: vertex weights, units: net weights)
  std::vector<std::string> warnings;
};

HgrFile readHgr(const std::string& path);

// Writes fmt 11, 10, 1 or 0, whichever carries every non-unit weight. Fixed parts are not part of
// the format; write them with writePartition-like code into a `.fix` file if needed.
void writeHgr(const Hypergraph& hg, const std::string& path);

// Exactly `num_vertices` lines, each -1 (free) or a part in [0, k).
std::vector<PartId> readFixFile(const std::string& path, VertexId num_vertices, PartId k);

// One 0-based part per line, newline-terminated.
void writePartition(const std::string& path, std::span<const PartId> parts);
// Exactly `num_vertices` lines, each a part in [0, k).
std::vector<PartId> readPartition(const std::string& path, VertexId num_vertices, PartId k);

}  // namespace hgp
