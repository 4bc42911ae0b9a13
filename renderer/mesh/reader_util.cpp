// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Shared reader helpers: file bytes, number parsing, scalar choice, VTK cell assembly.
#include "renderer/mesh/reader_util.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "renderer/mesh/cell_split.h"

namespace pvr::io {

namespace {

std::ifstream openBinary(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec)) {
    throw MeshError(file, 0, "file", "not a regular file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MeshError(file, 0, "file", std::string("cannot open: ") + std::strerror(errno));
  return in;
}

std::streamoff sizeOf(const std::filesystem::path& file, std::ifstream& in) {
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw MeshError(file, 0, "file", "cannot determine the size (not a regular file?)");
  in.seekg(0, std::ios::beg);
  return size;
}

}  // namespace

std::int64_t countProduct(const std::filesystem::path& file, int line, const std::string& field, std::int64_t a,
                          std::int64_t b) {
  constexpr std::int64_t kMost = std::int64_t{1} << 62;
  if (a < 0 || b < 0 || (b != 0 && a > kMost / b)) {
    throw MeshError(file, line, field, "the counts " + std::to_string(a) + " x " + std::to_string(b) +
                                           " give more values than any file can hold");
  }
  return a * b;
}

std::string readFileBytes(const std::filesystem::path& file) {
  std::ifstream in = openBinary(file);
  const std::streamoff size = sizeOf(file, in);
  std::string bytes(static_cast<size_t>(size), '\0');
  in.read(bytes.data(), size);
  if (in.gcount() != size) throw MeshError(file, 0, "file", "read error after " + std::to_string(in.gcount()) + " bytes");
  return bytes;
}

FileRange::FileRange(const std::filesystem::path& file) : _file(file) {
  std::ifstream in = openBinary(file);
  _size = static_cast<std::uint64_t>(sizeOf(file, in));
}

std::string FileRange::read(std::uint64_t offset, std::uint64_t count) const {
  if (offset > _size || count > _size - offset)
    throw MeshError(_file, 0, "file", "needs bytes " + std::to_string(offset) + " to " + std::to_string(offset + count) +
                                          ", the file has " + std::to_string(_size));
  std::ifstream in = openBinary(_file);
  std::string bytes(static_cast<size_t>(count), '\0');
  in.seekg(static_cast<std::streamoff>(offset), std::ios::beg);
  in.read(bytes.data(), static_cast<std::streamsize>(count));
  if (static_cast<std::uint64_t>(in.gcount()) != count)
    throw MeshError(_file, 0, "file", "read error after " + std::to_string(offset + in.gcount()) + " bytes");
  return bytes;
}

bool parseDouble(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

bool parseInt64(std::string_view token, std::int64_t& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

namespace {

bool equalNoCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

std::optional<size_t> findArray(std::span<const ArrayInfo> arrays, std::string_view name) {
  for (size_t i = 0; i < arrays.size(); ++i) {
    if (arrays[i].name == name) return i;
  }
  std::optional<size_t> match;
  for (size_t i = 0; i < arrays.size(); ++i) {
    if (!equalNoCase(arrays[i].name, name)) continue;
    if (match) return std::nullopt;  // ambiguous
    match = i;
  }
  return match;
}

ScalarPick wholeArray(std::span<const ArrayInfo> arrays, size_t i) {
  const ArrayInfo& a = arrays[i];
  return {true, false, i, -1, a.components == 1 ? a.name : "|" + a.name + "|"};
}

std::string listArrays(std::span<const ArrayInfo> arrays, std::span<const ArrayInfo> cell_arrays) {
  std::ostringstream s;
  auto list = [&s](std::span<const ArrayInfo> of) {
    for (size_t i = 0; i < of.size(); ++i) {
      s << (i == 0 ? "" : ", ") << "'" << of[i].name << "'";
      if (of[i].components != 1) s << " (" << of[i].components << " components: NAME, NAME:magnitude or NAME:k)";
    }
  };
  if (arrays.empty()) s << "the file has no point arrays";
  else s << "point arrays: ";
  list(arrays);
  if (!cell_arrays.empty()) s << "; cell arrays (--cell-data constant|to-points): ";
  list(cell_arrays);
  return s.str();
}

// The default array of one kind: `preferred`, else the first floating-point one, else the first.
ScalarPick defaultPick(std::span<const ArrayInfo> arrays, std::string_view preferred) {
  if (!preferred.empty()) {
    if (auto i = findArray(arrays, preferred)) return wholeArray(arrays, *i);
  }
  for (size_t i = 0; i < arrays.size(); ++i) {
    if (arrays[i].floating) return wholeArray(arrays, i);
  }
  return wholeArray(arrays, 0);
}

// "NAME", "NAME:magnitude" or "NAME:k" among arrays of one kind; nullopt when no name matches.
std::optional<ScalarPick> requestedPick(const std::filesystem::path& file, std::span<const ArrayInfo> arrays,
                                        std::string_view request, const char* field) {
  if (auto i = findArray(arrays, request)) return wholeArray(arrays, *i);
  const size_t colon = request.rfind(':');
  if (colon == std::string_view::npos) return std::nullopt;
  const std::string_view base = request.substr(0, colon);
  const std::string_view suffix = request.substr(colon + 1);
  const auto i = findArray(arrays, base);
  if (!i) return std::nullopt;
  const ArrayInfo& a = arrays[*i];
  if (equalNoCase(suffix, "magnitude") || equalNoCase(suffix, "mag")) return ScalarPick{true, false, *i, -1, "|" + a.name + "|"};
  std::int64_t k = -1;
  if (parseInt64(suffix, k) && k >= 0 && k < a.components) {
    return ScalarPick{true, false, *i, static_cast<int>(k), a.name + ":" + std::to_string(k)};
  }
  throw MeshError(file, 0, field,
                  "array '" + a.name + "' has " + std::to_string(a.components) + " components; '" + std::string(suffix) +
                      "' is not 'magnitude' or a component in [0, " + std::to_string(a.components) + ")");
}

ScalarPick onCells(ScalarPick pick) {
  pick.cell = true;
  return pick;
}

}  // namespace

ScalarPick pickScalar(const std::filesystem::path& file, std::span<const ArrayInfo> arrays, std::string_view request,
                      std::span<const ArrayInfo> cell_arrays, std::string_view preferred) {
  if (request.empty()) {
    if (!arrays.empty()) return defaultPick(arrays, preferred);
    if (!cell_arrays.empty()) return onCells(defaultPick(cell_arrays, {}));
    return {};
  }
  if (auto pick = requestedPick(file, arrays, request, "point data")) return *pick;
  if (auto pick = requestedPick(file, cell_arrays, request, "cell data")) return onCells(*pick);
  throw MeshError(file, 0, "point data", "no array named '" + std::string(request) + "'; " + listArrays(arrays, cell_arrays));
}

std::vector<double> extractScalar(std::span<const double> data, int components, int component, size_t tuples) {
  std::vector<double> out(tuples);
  for (size_t t = 0; t < tuples; ++t) {
    const double* v = data.data() + t * static_cast<size_t>(components);
    out[t] = tupleScalar([v](int c) { return v[c]; }, components, component);
  }
  return out;
}

void finishMesh(TetMesh& mesh, MeshReport& report) {
  MeshReport adjacency = buildFaceAdjacency(mesh);
  adjacency.skipped_cells = report.skipped_cells;
  adjacency.linearized_cells = report.linearized_cells;
  adjacency.dropped_degenerate_tets = report.dropped_degenerate_tets;
  adjacency.unused_nodes = report.unused_nodes;
  adjacency.warnings = std::move(report.warnings);
  report = std::move(adjacency);
}

int checkVtkCell(const SourceLocation& where, std::int64_t cell, std::int64_t type, std::int64_t count, int& linear_type) {
  const VtkCellInfo info = vtkCellInfo(type < 0 || type > 255 ? -1 : static_cast<int>(type));
  const std::string name = "cell " + std::to_string(cell);
  switch (info.kind) {
    case VtkCellKind::kUnknown:
      throw MeshError(where.file, where.types_line, where.types_field, name + " has unknown cell type id " + std::to_string(type));
    case VtkCellKind::kUnsupported:
      throw MeshError(where.file, where.types_line, where.types_field,
                      name + " is a " + std::string(info.name) + " (type " + std::to_string(type) +
                          "), a volume cell this reader cannot split into tetrahedra");
    case VtkCellKind::kSkipped:
      return 0;
    case VtkCellKind::kLinear:
    case VtkCellKind::kQuadratic:
      break;
  }
  const int corners = vtkCellInfo(info.linear_type).nodes;
  if ((info.nodes != 0 && count != info.nodes) || count < corners) {
    throw MeshError(where.file, where.cells_line, where.cells_field,
                    name + " (" + std::string(info.name) + ") has " + std::to_string(count) + " nodes, expected " +
                        std::to_string(info.nodes != 0 ? info.nodes : corners) + (info.nodes != 0 ? "" : " or more"));
  }
  linear_type = info.linear_type;
  return corners;
}

void checkCellStructure(const SourceLocation& where, const RawCells& cells) {
  const size_t num_cells = cells.types.size();
  if (cells.offsets.size() != num_cells + 1) {
    throw MeshError(where.file, where.types_line, where.types_field,
                    std::to_string(num_cells) + " cell types for " + std::to_string(cells.offsets.size() - 1) + " cells");
  }
  if (cells.offsets.front() != 0 || cells.offsets.back() != static_cast<std::int64_t>(cells.connectivity.size())) {
    throw MeshError(where.file, where.cells_line, where.cells_field,
                    "offsets run from " + std::to_string(cells.offsets.front()) + " to " + std::to_string(cells.offsets.back()) +
                        ", expected 0 to the connectivity size " + std::to_string(cells.connectivity.size()));
  }
  for (size_t c = 0; c < num_cells; ++c) {
    if (cells.offsets[c + 1] < cells.offsets[c])
      throw MeshError(where.file, where.cells_line, where.cells_field, "offsets decrease at cell " + std::to_string(c));
  }
}

TetMesh assembleVtkMesh(const SourceLocation& where, std::vector<Vec3> points, const RawCells& cells,
                        std::vector<double> scalar, std::string scalar_name, MeshReport& report,
                        const CellScalar* cell_scalar) {
  const auto& file = where.file;
  if (points.size() > static_cast<size_t>(std::numeric_limits<NodeId>::max())) {
    throw MeshError(file, where.points_line, where.points_field, std::to_string(points.size()) + " points exceed 32-bit node ids");
  }
  const auto num_points = static_cast<std::int64_t>(points.size());
  for (size_t p = 0; p < points.size(); ++p) {
    if (!isMeshPosition(points[p])) {
      std::ostringstream s;
      s << "point " << p << " is (" << points[p].x << ", " << points[p].y << ", " << points[p].z << "), "
        << (isFinite(points[p]) ? "beyond +-1e50" : "not finite");
      throw MeshError(file, where.points_line, where.points_field, s.str());
    }
  }

  checkCellStructure(where, cells);
  const size_t num_cells = cells.types.size();

  // Split every volume cell; everything else is counted.
  std::vector<std::array<NodeId, 4>> tets;
  tets.reserve(num_cells * 2);
  std::vector<double> tet_values;  // cell data rendered constant: the file cell's value per tet
  const bool constant_cells = cell_scalar && cell_scalar->mode == CellData::kConstant;
  if (cell_scalar) {
    if (cell_scalar->values.size() != num_cells) {
      throw MeshError(file, 0, "cell data",
                      "scalar '" + scalar_name + "' has " + std::to_string(cell_scalar->values.size()) + " values for " +
                          std::to_string(num_cells) + " cells");
    }
    for (size_t c = 0; c < num_cells; ++c) {
      if (!std::isfinite(cell_scalar->values[c]))
        throw MeshError(file, 0, "cell data", "scalar '" + scalar_name + "' is not finite at cell " + std::to_string(c));
    }
    if (constant_cells) tet_values.reserve(num_cells * 2);
  }
  std::vector<NodeId> ids;
  for (size_t c = 0; c < num_cells; ++c) {
    const std::int64_t begin = cells.offsets[c];
    const std::int64_t end = cells.offsets[c + 1];
    const std::int64_t type = cells.types[c];
    int linear_type = 0;
    const int corners = checkVtkCell(where, static_cast<std::int64_t>(c), type, end - begin, linear_type);
    if (corners == 0) {
      ++report.skipped_cells;
      continue;
    }
    if (linear_type != type) ++report.linearized_cells;
    ids.clear();
    for (int k = 0; k < corners; ++k) {
      const std::int64_t id = cells.connectivity[static_cast<size_t>(begin + k)];
      if (id < 0 || id >= num_points) {
        throw MeshError(file, where.cells_line, where.cells_field,
                        "cell " + std::to_string(c) + " (" + std::string(vtkCellInfo(static_cast<int>(type)).name) +
                            ") refers to node " + std::to_string(id) + ", but there are " + std::to_string(num_points) +
                            " points");
      }
      ids.push_back(static_cast<NodeId>(id));
    }
    report.dropped_degenerate_tets += splitVtkCell(linear_type, ids, points, tets);
    if (constant_cells) tet_values.resize(tets.size(), cell_scalar->values[c]);
  }
  // Cell data: averaged to the points (to-points; and for constant too, so that whatever reads
  // node values sees the same field).
  if (cell_scalar) scalar = cellDataToPoints(cells.offsets, cells.connectivity, cell_scalar->values, points.size());
  if (tets.empty()) {
    throw MeshError(file, where.cells_line, where.cells_field,
                    "no volume cells (" + std::to_string(report.skipped_cells) + " cells without volume skipped)");
  }

  for (size_t p = 0; p < scalar.size(); ++p) {
    if (!std::isfinite(scalar[p])) {
      throw MeshError(file, 0, "point data", "scalar '" + scalar_name + "' is not finite at point " + std::to_string(p));
    }
  }
  if (!scalar.empty() && scalar.size() != points.size()) {
    throw MeshError(file, 0, "point data",
                    "scalar '" + scalar_name + "' has " + std::to_string(scalar.size()) + " values for " +
                        std::to_string(points.size()) + " points");
  }
  std::vector<char> used(points.size(), 0);
  for (const auto& t : tets) {
    for (NodeId n : t) used[n] = 1;
  }
  report.unused_nodes = std::count(used.begin(), used.end(), 0);
  if (scalar.empty()) scalar.assign(points.size(), 0.0);
  TetMesh mesh(std::move(points), std::move(tets), std::move(scalar), std::move(scalar_name));
  if (constant_cells) mesh.setCellValues(std::move(tet_values));
  finishMesh(mesh, report);
  return mesh;
}

std::string percentDecode(std::string_view name) {
  std::string out;
  for (size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '%' && i + 2 < name.size() && std::isxdigit(static_cast<unsigned char>(name[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(name[i + 2]))) {
      out += static_cast<char>(std::stoi(std::string(name.substr(i + 1, 2)), nullptr, 16));
      i += 2;
    } else {
      out += name[i];
    }
  }
  return out;
}

}  // namespace pvr::io
