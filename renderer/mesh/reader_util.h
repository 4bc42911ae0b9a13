// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// What the three mesh readers share: reading a file into memory, endian-aware loads, number
// parsing without locale surprises, choosing the point scalar by name, and turning VTK-style
// cells (CSR offsets, node ids, type ids) into a checked TetMesh with its MeshReport.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/mesh/cell_data.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/mesh/mesh_error.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr::io {

// Whole file; MeshError(file, 0, "file", ...) when it cannot be opened or read.
std::string readFileBytes(const std::filesystem::path& file);

// A file read piece by piece, for readers that need only part of a large file (each MPI rank its
// own chunk of a PLOT3D grid). The same MeshError as readFileBytes when it cannot be opened.
class FileRange {
 public:
  explicit FileRange(const std::filesystem::path& file);
  std::uint64_t size() const { return _size; }
  // Bytes [offset, offset + count); MeshError when they are not all there.
  std::string read(std::uint64_t offset, std::uint64_t count) const;

 private:
  std::filesystem::path _file;
  std::uint64_t _size = 0;
};

template <class T>
T loadBytes(const char* p, bool big_endian) {
  static_assert(std::is_trivially_copyable_v<T>);
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// The rule every reader applies to a count it reads: the range first (the caller: non-negative,
// within what the format allows), then every product of counts without overflow (here), then
// the result against the bytes the file can still hold (the caller knows how many bytes a value
// takes) -- all before anything is allocated. Returns a * b for counts a, b >= 0, or throws
// MeshError(file, line, field, ...) naming both when the product exceeds 2^62 values.
std::int64_t countProduct(const std::filesystem::path& file, int line, const std::string& field, std::int64_t a,
                          std::int64_t b);

// More components than any attribute a solver writes (tensors have 9); the bound keeps a
// component count an int.
constexpr std::int64_t kMaxComponents = 1 << 16;

// Full-token parses: false unless the whole token is a number. Accepts a leading '+', "nan",
// "inf" (the caller decides whether non-finite values are allowed).
bool parseDouble(std::string_view token, double& value);
bool parseInt64(std::string_view token, std::int64_t& value);

// A point array as a reader found it; data holds tuples * components values.
struct ArrayInfo {
  std::string name;
  int components = 1;
  bool floating = true;
};

// Which array (and how) becomes the mesh scalar.
struct ScalarPick {
  bool found = false;   // false: the file has no point or cell arrays; use zeros
  bool cell = false;    // true: `array` indexes the cell arrays
  size_t array = 0;     // index into the arrays given to pickScalar
  int component = -1;   // -1: the value (1 component) or the magnitude (more)
  std::string name;     // "Pressure", "|VEL|", "VEL:1"
};

// request: "" (default), "NAME", "NAME:magnitude" or "NAME:k" (0-based component). Names match
// exactly, else case-insensitively when unambiguous; point arrays first, then cell arrays. The
// default is a point array: `preferred` if given and present, else the first floating-point
// array, else the first array; in a file without point arrays the same among its cell arrays.
// A request that matches nothing throws MeshError(file, 0, "point data", ...) listing every name.
ScalarPick pickScalar(const std::filesystem::path& file, std::span<const ArrayInfo> arrays, std::string_view request,
                      std::span<const ArrayInfo> cell_arrays = {}, std::string_view preferred = {});

// tuples values from interleaved data per pick (component or magnitude).
std::vector<double> extractScalar(std::span<const double> data, int components, int component, size_t tuples);
// One tuple's scalar, as extractScalar takes it: `component` (>= 0), the only one, or the
// magnitude; value(c) reads component c.
template <class Value>
double tupleScalar(Value value, int components, int component) {
  if (component >= 0) return value(component);
  if (components == 1) return value(0);
  double s = 0.0;
  for (int c = 0; c < components; ++c) s += value(c) * value(c);
  return std::sqrt(s);
}

// Cells as VTK stores them: cell c uses connectivity[offsets[c] .. offsets[c+1]).
struct RawCells {
  std::vector<std::int64_t> offsets;  // size cells + 1, offsets[0] == 0
  std::vector<std::int64_t> connectivity;
  std::vector<std::int64_t> types;
};

// Where each part came from, for error messages.
struct SourceLocation {
  std::filesystem::path file;
  int points_line = 0;
  int cells_line = 0;
  int types_line = 0;
  std::string points_field = "POINTS";
  std::string cells_field = "CELLS";
  std::string types_field = "CELL_TYPES";
};

// The checks every VTK reader makes of one cell (number `cell`): its type, MeshError for an
// unknown one or a volume cell without a split, and its node count. Returns the corners to split
// (with the type to split them as in `linear_type`), 0 for a cell without volume, which is skipped.
int checkVtkCell(const SourceLocation& where, std::int64_t cell, std::int64_t type, std::int64_t count, int& linear_type);

// The cells' structure: one type per cell, offsets from 0 to the connectivity's size, never
// decreasing. MeshError naming the field otherwise. (assembleVtkMesh checks it first.)
void checkCellStructure(const SourceLocation& where, const RawCells& cells);

// The scalar as one value per file cell, and how the mesh takes it (cell_data.h).
struct CellScalar {
  std::vector<double> values;
  CellData mode = CellData::kConstant;
};

// Checks points (finite), cells (structure, ids in range, known types), splits volume cells
// into tets, builds the TetMesh and its face adjacency. `report` receives the reader counts and
// the adjacency diagnostics; reader warnings already in it are kept. With `cell_scalar` the
// scalar is cell data (one finite value per file cell; `scalar` is then ignored): constant per
// tetrahedron of each cell (TetMesh::cellValues), or averaged to the points.
TetMesh assembleVtkMesh(const SourceLocation& where, std::vector<Vec3> points, const RawCells& cells,
                        std::vector<double> scalar, std::string scalar_name, MeshReport& report,
                        const CellScalar* cell_scalar = nullptr);

// Builds adjacency and merges its diagnostics into `report`, keeping the reader fields.
void finishMesh(TetMesh& mesh, MeshReport& report);

// "%20" and friends, as VTK legacy writers escape names.
std::string percentDecode(std::string_view name);

}  // namespace pvr::io
