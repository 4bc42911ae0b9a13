// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Legacy .vtk parsing: a token scanner that knows lines, typed ASCII/binary arrays, and the
// keyword loop. Assembly into tets is shared with the .vtu reader (reader_util).
#include "renderer/mesh/vtk_legacy_reader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <optional>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "renderer/mesh/cell_split.h"
#include "renderer/mesh/mesh_error.h"
#include "renderer/mesh/reader_util.h"

namespace pvr {
namespace {

enum class Scalar { kU8, kI8, kU16, kI16, kU32, kI32, kU64, kI64, kF32, kF64, kUnsupported };

Scalar scalarType(std::string_view name) {
  std::string t(name);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "unsigned_char" || t == "vtktypeuint8") return Scalar::kU8;
  if (t == "char" || t == "signed_char" || t == "vtktypeint8") return Scalar::kI8;
  if (t == "unsigned_short" || t == "vtktypeuint16") return Scalar::kU16;
  if (t == "short" || t == "vtktypeint16") return Scalar::kI16;
  if (t == "unsigned_int" || t == "vtktypeuint32") return Scalar::kU32;
  // The legacy writer stores vtkIdType arrays as 32-bit ints.
  if (t == "int" || t == "vtktypeint32" || t == "vtkidtype") return Scalar::kI32;
  if (t == "unsigned_long" || t == "vtktypeuint64") return Scalar::kU64;
  if (t == "long" || t == "vtktypeint64") return Scalar::kI64;
  if (t == "float" || t == "vtktypefloat32") return Scalar::kF32;
  if (t == "double" || t == "vtktypefloat64") return Scalar::kF64;
  return Scalar::kUnsupported;
}

size_t scalarSize(Scalar s) {
  switch (s) {
    case Scalar::kU8: case Scalar::kI8: return 1;
    case Scalar::kU16: case Scalar::kI16: return 2;
    case Scalar::kU32: case Scalar::kI32: case Scalar::kF32: return 4;
    default: return 8;
  }
}

bool isFloating(Scalar s) { return s == Scalar::kF32 || s == Scalar::kF64; }

struct PointArray {
  io::ArrayInfo info;
  std::vector<double> data;
};

class Parser {
 public:
  Parser(const std::filesystem::path& file, std::string_view data) : _file(file), _data(data) {}

  const std::filesystem::path& file() const { return _file; }
  int line() const { return _line; }
  bool binary = false;
  int keyword_line = 0;  // line of the keyword whose data is being read
  // Locate mode (binary files only): arrays are not decoded, only found; reals() and ints() then
  // return nothing and leave where the data lies in `last_block`.
  bool locate = false;
  VtkBlock last_block;

  [[noreturn]] void fail(const std::string& field, const std::string& what, int at_line = -1) const {
    throw MeshError(_file, at_line < 0 ? _line : at_line, field, what);
  }

  // One raw line (for the fixed header), without its end of line.
  std::string_view rawLine() {
    const size_t end = _data.find('\n', _pos);
    const size_t stop = end == std::string_view::npos ? _data.size() : end;
    std::string_view l = _data.substr(_pos, stop - _pos);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    _pos = end == std::string_view::npos ? _data.size() : end + 1;
    if (end != std::string_view::npos) ++_line;
    return l;
  }

  // Next token anywhere (crossing lines); "" at the end of the file.
  std::string_view next() {
    skipSpace(true);
    return token();
  }
  // Next token on the current line; "" at the end of the line.
  std::string_view nextOnLine() {
    skipSpace(false);
    return token();
  }
  bool peekIs(std::string_view word) {
    const size_t save_pos = _pos;
    const int save_line = _line;
    const bool match = next() == word;
    _pos = save_pos;
    _line = save_line;
    return match;
  }

  std::int64_t count(const std::string& field, std::string_view what) {
    const std::string_view t = nextOnLine();
    std::int64_t v = 0;
    if (!io::parseInt64(t, v) || v < 0) {
      fail(field, "expected the " + std::string(what) + " (a non-negative integer), found " + quoted(t));
    }
    return v;
  }
  std::string_view word(const std::string& field, std::string_view what) {
    const std::string_view t = nextOnLine();
    if (t.empty()) fail(field, "expected the " + std::string(what) + " on the same line");
    return t;
  }
  Scalar type(const std::string& field) {
    const std::string_view t = word(field, "data type");
    const Scalar s = scalarType(t);
    if (s == Scalar::kUnsupported) fail(field, "unsupported data type " + quoted(t));
    return s;
  }

  // Ends a keyword line: nothing else may follow on it; binary data starts after its newline.
  void endLine(const std::string& field) {
    const std::string_view extra = nextOnLine();
    if (!extra.empty()) fail(field, "unexpected " + quoted(extra) + " at the end of the line");
    if (_pos < _data.size() && _data[_pos] == '\n') {
      ++_pos;
      ++_line;
    }
  }

  // a * b for two counts of the keyword being read (io::countProduct's rule).
  std::int64_t product(const std::string& field, std::int64_t a, std::int64_t b) const {
    return io::countProduct(_file, keyword_line > 0 ? keyword_line : _line, field, a, b);
  }

  std::vector<double> reals(Scalar type, std::int64_t n, const std::string& field) {
    checkRoom(type, n, field);
    if (binary && locate) {
      skipBlock(type, n, field);
      return {};
    }
    std::vector<double> out(static_cast<size_t>(n));
    if (binary) {
      const char* p = binaryBlock(type, n, field);
      const size_t w = scalarSize(type);
      for (size_t i = 0; i < out.size(); ++i) out[i] = loadAsDouble(type, p + i * w);
    } else {
      for (size_t i = 0; i < out.size(); ++i) {
        const std::string_view t = next();
        if (t.empty()) fail(field, "file ends after " + std::to_string(i) + " of " + std::to_string(n) + " values");
        if (!io::parseDouble(t, out[i])) fail(field, "expected a number, found " + quoted(t));
      }
    }
    return out;
  }

  std::vector<std::int64_t> ints(Scalar type, std::int64_t n, const std::string& field) {
    if (isFloating(type)) fail(field, "expected an integer data type");
    checkRoom(type, n, field);
    if (binary && locate) {
      skipBlock(type, n, field);
      return {};
    }
    std::vector<std::int64_t> out(static_cast<size_t>(n));
    if (binary) {
      const char* p = binaryBlock(type, n, field);
      const size_t w = scalarSize(type);
      for (size_t i = 0; i < out.size(); ++i) out[i] = loadAsInt(type, p + i * w);
    } else {
      for (size_t i = 0; i < out.size(); ++i) {
        const std::string_view t = next();
        if (t.empty()) fail(field, "file ends after " + std::to_string(i) + " of " + std::to_string(n) + " values");
        if (!io::parseInt64(t, out[i])) fail(field, "expected an integer, found " + quoted(t));
      }
    }
    return out;
  }

  // Attribute payloads that are bytes in binary files and floats in ASCII ones (colour scalars, lookup tables).
  void skipColors(std::int64_t n, const std::string& field) {
    if (binary) {
      binaryBlock(Scalar::kU8, n, field);
    } else {
      reals(Scalar::kF32, n, field);
    }
  }

  // METADATA ... up to the first empty line (VTK 5.x writes it after arrays).
  void skipMetadata() {
    rawLine();  // rest of the METADATA line
    while (_pos < _data.size()) {
      const std::string_view l = rawLine();
      if (l.find_first_not_of(" \t\r") == std::string_view::npos) return;
    }
  }

  static std::string quoted(std::string_view t) {
    if (t.empty()) return "nothing";
    std::string q(1, '\'');
    q.append(t.substr(0, 40)).append(t.size() > 40 ? "...'" : "'");
    return q;
  }

 private:
  void skipSpace(bool cross_lines) {
    while (_pos < _data.size()) {
      const char c = _data[_pos];
      if (c == '\n') {
        if (!cross_lines) return;
        ++_line;
      } else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
        return;
      }
      ++_pos;
    }
  }
  std::string_view token() {
    const size_t begin = _pos;
    while (_pos < _data.size() && !std::isspace(static_cast<unsigned char>(_data[_pos]))) ++_pos;
    return _data.substr(begin, _pos - begin);
  }
  // A count larger than the rest of the file could hold is an error before anything is
  // allocated (a corrupt header must not become a bad_alloc).
  void checkRoom(Scalar type, std::int64_t n, const std::string& field) const {
    const auto left = static_cast<std::int64_t>(_data.size() - _pos);
    const std::int64_t width = binary ? static_cast<std::int64_t>(scalarSize(type)) : 1;
    if (n > left / width) {
      failAt(field, (binary ? "binary data truncated: needs " + std::to_string(n) + " values of " + std::to_string(width) + " bytes, "
                          : "file ends before " + std::to_string(n) + " values: ") +
                      std::to_string(left) + " bytes left in the file");
    }
  }
  [[noreturn]] void failAt(const std::string& field, const std::string& what) const {
    fail(field, what, keyword_line > 0 ? keyword_line : _line);
  }
  const char* binaryBlock(Scalar type, std::int64_t n, const std::string& field) {
    checkRoom(type, n, field);
    const size_t bytes = static_cast<size_t>(n) * scalarSize(type);
    if (_data.size() - _pos < bytes) {
      failAt(field, "binary data truncated: needs " + std::to_string(bytes) + " bytes, " + std::to_string(_data.size() - _pos) +
                      " left in the file");
    }
    const char* p = _data.data() + _pos;
    _pos += bytes;
    return p;
  }
  void skipBlock(Scalar type, std::int64_t n, const std::string& field) {
    last_block = {_pos, static_cast<int>(type), n, keyword_line};
    binaryBlock(type, n, field);
  }

 public:
  static double loadAsDouble(Scalar t, const char* p) {
    if (t == Scalar::kF32) return io::loadBytes<float>(p, true);
    if (t == Scalar::kF64) return io::loadBytes<double>(p, true);
    return static_cast<double>(loadAsInt(t, p));
  }
  static std::int64_t loadAsInt(Scalar t, const char* p) {
    switch (t) {
      case Scalar::kU8: return io::loadBytes<std::uint8_t>(p, true);
      case Scalar::kI8: return io::loadBytes<std::int8_t>(p, true);
      case Scalar::kU16: return io::loadBytes<std::uint16_t>(p, true);
      case Scalar::kI16: return io::loadBytes<std::int16_t>(p, true);
      case Scalar::kU32: return io::loadBytes<std::uint32_t>(p, true);
      case Scalar::kI32: return io::loadBytes<std::int32_t>(p, true);
      case Scalar::kU64: return static_cast<std::int64_t>(io::loadBytes<std::uint64_t>(p, true));
      case Scalar::kI64: return io::loadBytes<std::int64_t>(p, true);
      default: return 0;
    }
  }

 private:
  const std::filesystem::path& _file;
  std::string_view _data;
  size_t _pos = 0;
  int _line = 1;
};

std::string upper(std::string_view s) {
  std::string u(s);
  std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::toupper(c); });
  return u;
}

// Classic cell list "n id0 .. id(n-1)" per cell into CSR offsets + connectivity.
void classicCells(Parser& in, const std::vector<std::int64_t>& list, std::int64_t cells, io::RawCells& out, int line) {
  out.offsets.assign(1, 0);
  out.connectivity.clear();
  out.connectivity.reserve(list.size());
  size_t i = 0;
  for (std::int64_t c = 0; c < cells; ++c) {
    if (i >= list.size()) in.fail("CELLS", "the list ends after " + std::to_string(c) + " of " + std::to_string(cells) + " cells", line);
    const std::int64_t n = list[i++];
    if (n < 0 || static_cast<std::int64_t>(list.size() - i) < n) {
      in.fail("CELLS", "cell " + std::to_string(c) + " claims " + std::to_string(n) + " nodes, more than the list holds", line);
    }
    out.connectivity.insert(out.connectivity.end(), list.begin() + static_cast<std::ptrdiff_t>(i),
                            list.begin() + static_cast<std::ptrdiff_t>(i + n));
    i += static_cast<size_t>(n);
    out.offsets.push_back(static_cast<std::int64_t>(out.connectivity.size()));
  }
  if (i != list.size()) {
    in.fail("CELLS", "the size says " + std::to_string(list.size()) + " values, the cells use " + std::to_string(i), line);
  }
}


// The whole reader over the file's bytes; with `located`, the sections of a binary file are only
// found (their data is not decoded) and the mesh returned is empty.
TetMesh parseLegacy(const std::filesystem::path& file, std::string_view bytes, std::string_view scalar, CellData cell_data,
                    MeshReport* report_out, VtkLegacyLayout* located) {
  Parser in(file, bytes);

  // ---- fixed header: version line, title, ASCII|BINARY, DATASET ----
  const std::string_view version_line = in.rawLine();
  const std::string prefix = "# vtk DataFile Version ";
  if (version_line.size() < prefix.size() || upper(version_line.substr(0, prefix.size())) != upper(prefix)) {
    in.fail("header", "expected '# vtk DataFile Version x.y', found " + Parser::quoted(version_line), 1);
  }
  double version = 0.0;
  std::string_view version_text = version_line.substr(prefix.size());
  while (!version_text.empty() && std::isspace(static_cast<unsigned char>(version_text.back()))) version_text.remove_suffix(1);
  if (!io::parseDouble(version_text, version)) in.fail("header", "bad version " + Parser::quoted(version_text), 1);
  const bool new_cells = version >= 5.0;
  MeshReport report;
  if (version > 5.1 + 1e-9) {
    report.warnings.push_back(file.string() + ": legacy VTK version " + std::string(version_text) +
                              " is newer than 5.1; read with the 5.1 layout");
  }
  in.rawLine();  // title
  const std::string mode = upper(in.next());
  if (mode != "ASCII" && mode != "BINARY") in.fail("header", "expected ASCII or BINARY, found " + Parser::quoted(mode));
  in.binary = mode == "BINARY";
  if (located && !in.binary) return TetMesh();  // not readable in parts
  in.locate = located != nullptr;
  std::vector<VtkBlock> array_blocks;  // locate mode: per point array of `arrays`
  std::int64_t num_points = 0;
  if (upper(in.next()) != "DATASET") in.fail("DATASET", "expected the DATASET line");
  const std::string kind = upper(in.word("DATASET", "data set type"));
  if (kind != "UNSTRUCTURED_GRID") in.fail("DATASET", "only UNSTRUCTURED_GRID is supported, found " + Parser::quoted(kind));
  in.endLine("DATASET");

  // ---- keyword sections ----
  io::SourceLocation where;
  where.file = file;
  std::vector<Vec3> points;
  bool have_points = false;
  bool have_cells = false;
  bool have_types = false;
  io::RawCells cells;
  std::vector<PointArray> arrays;
  std::vector<PointArray> cell_arrays;
  std::vector<std::int64_t> cell_array_tuples;  // the tuple count each cell array claims
  enum class Section { kDataset, kPoint, kCell } section = Section::kDataset;
  std::int64_t section_size = 0;

  auto keep = [&](const std::string& name, int components, Scalar type, std::vector<double> data) {
    if (section == Section::kPoint) {
      arrays.push_back({{io::percentDecode(name), components, isFloating(type)}, std::move(data)});
      array_blocks.push_back(in.last_block);
    } else if (section == Section::kCell) {
      const std::int64_t tuples = static_cast<std::int64_t>(data.size()) / components;
      cell_arrays.push_back({{io::percentDecode(name), components, isFloating(type)}, std::move(data)});
      cell_array_tuples.push_back(tuples);
    }
  };
  auto needSection = [&](const std::string& kw) {
    if (section == Section::kDataset) in.fail(kw, "attribute data before POINT_DATA or CELL_DATA");
  };

  for (std::string_view token = in.next(); !token.empty(); token = in.next()) {
    const std::string kw = upper(token);
    const int line = in.line();
    in.keyword_line = line;
    if (kw == "POINTS") {
      const std::int64_t n = in.count(kw, "point count");
      const Scalar t = in.type(kw);
      in.endLine(kw);
      const std::vector<double> xyz = in.reals(t, in.product(kw, 3, n), kw);
      if (located) {
        located->points = in.last_block;
      } else {
        points.resize(static_cast<size_t>(n));
        for (size_t p = 0; p < points.size(); ++p) points[p] = {xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]};
      }
      num_points = n;
      have_points = true;
      where.points_line = line;
    } else if (kw == "CELLS") {
      const std::int64_t a = in.count(kw, new_cells ? "offset count" : "cell count");
      const std::int64_t b = in.count(kw, new_cells ? "connectivity size" : "list size");
      in.endLine(kw);
      if (new_cells) {
        if (upper(in.next()) != "OFFSETS") in.fail(kw, "expected OFFSETS after CELLS in a version 5 file");
        const Scalar to = in.type("OFFSETS");
        in.endLine("OFFSETS");
        cells.offsets = in.ints(to, a, "OFFSETS");
        if (located) located->offsets = in.last_block;
        if (upper(in.next()) != "CONNECTIVITY") in.fail(kw, "expected CONNECTIVITY after OFFSETS");
        const Scalar tc = in.type("CONNECTIVITY");
        in.endLine("CONNECTIVITY");
        cells.connectivity = in.ints(tc, b, "CONNECTIVITY");
        if (located) located->connectivity = in.last_block;
        if (a == 0) in.fail("OFFSETS", "needs at least one offset", line);
      } else if (located) {
        in.ints(Scalar::kI32, b, kw);
        located->classic_list = in.last_block;
        located->classic_cells = a;
      } else {
        classicCells(in, in.ints(Scalar::kI32, b, kw), a, cells, line);
      }
      have_cells = true;
      where.cells_line = line;
    } else if (kw == "CELL_TYPES") {
      const std::int64_t n = in.count(kw, "cell count");
      in.endLine(kw);
      cells.types = in.ints(Scalar::kI32, n, kw);
      if (located) located->types = in.last_block;
      have_types = true;
      where.types_line = line;
    } else if (kw == "POINT_DATA" || kw == "CELL_DATA") {
      section_size = in.count(kw, "tuple count");
      in.endLine(kw);
      section = kw == "POINT_DATA" ? Section::kPoint : Section::kCell;
      if (section == Section::kPoint && (!have_points || section_size != num_points)) {
        in.fail(kw, std::to_string(section_size) + " tuples, but the file has " + std::to_string(num_points) + " points", line);
      }
    } else if (kw == "SCALARS") {
      needSection(kw);
      const std::string name(in.word(kw, "array name"));
      const Scalar t = in.type(kw);
      std::int64_t components = 1;
      if (const std::string_view c = in.nextOnLine(); !c.empty()) {
        if (!io::parseInt64(c, components) || components < 1 || components > 4) {
          in.fail(kw, "expected 1 to 4 components, found " + Parser::quoted(c));
        }
      }
      in.endLine(kw);
      if (in.peekIs("LOOKUP_TABLE")) {
        in.next();
        in.word("LOOKUP_TABLE", "table name");
        in.endLine("LOOKUP_TABLE");
      }
      keep(name, static_cast<int>(components), t, in.reals(t, in.product(kw, section_size, components), kw));
    } else if (kw == "VECTORS" || kw == "NORMALS" || kw == "TENSORS" || kw == "TENSORS6") {
      needSection(kw);
      const std::string name(in.word(kw, "array name"));
      const Scalar t = in.type(kw);
      in.endLine(kw);
      const int components = kw == "TENSORS" ? 9 : kw == "TENSORS6" ? 6 : 3;
      std::vector<double> data = in.reals(t, in.product(kw, section_size, components), kw);
      if (kw == "VECTORS") keep(name, components, t, std::move(data));
    } else if (kw == "TEXTURE_COORDINATES") {
      needSection(kw);
      in.word(kw, "array name");
      const std::int64_t dim = in.count(kw, "dimension");
      const Scalar t = in.type(kw);
      in.endLine(kw);
      in.reals(t, in.product(kw, section_size, dim), kw);
    } else if (kw == "GLOBAL_IDS" || kw == "PEDIGREE_IDS") {
      needSection(kw);
      in.word(kw, "array name");
      const Scalar t = in.type(kw);
      in.endLine(kw);
      in.reals(t, section_size, kw);
    } else if (kw == "COLOR_SCALARS") {
      needSection(kw);
      in.word(kw, "array name");
      const std::int64_t n = in.count(kw, "component count");
      in.endLine(kw);
      in.skipColors(in.product(kw, section_size, n), kw);
    } else if (kw == "LOOKUP_TABLE") {
      in.word(kw, "table name");
      const std::int64_t n = in.count(kw, "table size");
      in.endLine(kw);
      in.skipColors(in.product(kw, 4, n), kw);
    } else if (kw == "FIELD") {
      in.word(kw, "field name");
      const std::int64_t n = in.count(kw, "array count");
      in.endLine(kw);
      for (std::int64_t a = 0; a < n; ++a) {
        const std::string name(in.next());
        if (name.empty()) in.fail(kw, "file ends after " + std::to_string(a) + " of " + std::to_string(n) + " arrays");
        if (name == "NULL_ARRAY") continue;
        const std::string field = "FIELD array '" + io::percentDecode(name) + "'";
        const std::int64_t components = in.count(field, "component count");
        if (components < 1 || components > io::kMaxComponents) {
          in.fail(field, "component count " + std::to_string(components) + " is not in [1, " + std::to_string(io::kMaxComponents) + "]");
        }
        const std::int64_t tuples = in.count(field, "tuple count");
        const Scalar t = in.type(field);
        in.endLine(field);
        std::vector<double> data = in.reals(t, in.product(field, components, tuples), field);
        if (section != Section::kPoint || tuples == section_size) keep(name, static_cast<int>(components), t, std::move(data));
        if (in.peekIs("METADATA")) {
          in.next();
          in.skipMetadata();
        }
      }
    } else if (kw == "METADATA") {
      in.skipMetadata();
    } else {
      in.fail("keyword", "unknown or misplaced keyword " + Parser::quoted(token));
    }
  }
  if (!have_points) in.fail("POINTS", "the file has no POINTS section");
  if (!have_cells) in.fail("CELLS", "the file has no CELLS section");
  if (!have_types) in.fail("CELL_TYPES", "the file has no CELL_TYPES section");

  // ---- scalar, then cells to tets ----
  std::vector<io::ArrayInfo> infos, cell_infos;
  for (const auto& a : arrays) infos.push_back(a.info);
  for (const auto& a : cell_arrays) cell_infos.push_back(a.info);
  const io::ScalarPick pick = io::pickScalar(file, infos, scalar, cell_infos);
  if (located) {
    located->readable_in_parts = !pick.cell;  // cell data: read whole (the average needs every cell)
    if (pick.found && !pick.cell) {
      located->scalar = array_blocks[pick.array];
      located->scalar_components = arrays[pick.array].info.components;
      located->scalar_component = pick.component;
    }
    located->scalar_name = pick.name;
    located->points_line = where.points_line;
    located->cells_line = where.cells_line;
    located->types_line = where.types_line;
    return TetMesh();
  }
  std::vector<double> values;
  std::optional<io::CellScalar> cell_scalar;
  if (pick.found && pick.cell) {
    const PointArray& a = cell_arrays[pick.array];
    const std::int64_t tuples = cell_array_tuples[pick.array];
    if (tuples != static_cast<std::int64_t>(cells.types.size()))
      throw MeshError(file, 0, "CELL_DATA",
                      "cell array '" + a.info.name + "' has " + std::to_string(tuples) + " tuples, but the file has " +
                          std::to_string(cells.types.size()) + " cells");
    cell_scalar = io::CellScalar{io::extractScalar(a.data, a.info.components, pick.component, static_cast<size_t>(tuples)), cell_data};
  } else if (pick.found) {
    const PointArray& a = arrays[pick.array];
    values = io::extractScalar(a.data, a.info.components, pick.component, points.size());
  } else {
    report.warnings.push_back(file.string() + ": no point data; the scalar is zero everywhere");
  }
  TetMesh mesh = io::assembleVtkMesh(where, std::move(points), cells, std::move(values), pick.name, report,
                                     cell_scalar ? &*cell_scalar : nullptr);
  if (report_out) *report_out = std::move(report);
  return mesh;
}

}  // namespace

TetMesh readVtkLegacy(const std::filesystem::path& file, std::string_view scalar, MeshReport* report_out,
                      CellData cell_data) {
  const std::string bytes = io::readFileBytes(file);
  return parseLegacy(file, bytes, scalar, cell_data, report_out, nullptr);
}

}  // namespace pvr

// ---- in parts ------------------------------------------------------------------------------

namespace pvr {
namespace {

std::int64_t intAt(std::string_view data, const VtkBlock& block, std::int64_t i) {
  const auto type = static_cast<Scalar>(block.type);
  return Parser::loadAsInt(type, data.data() + block.offset + static_cast<size_t>(i) * scalarSize(type));
}
double realAt(std::string_view data, const VtkBlock& block, std::int64_t i) {
  const auto type = static_cast<Scalar>(block.type);
  return Parser::loadAsDouble(type, data.data() + block.offset + static_cast<size_t>(i) * scalarSize(type));
}

}  // namespace

std::optional<VtkLegacyParts> VtkLegacyParts::open(const std::filesystem::path& file, std::string_view scalar) {
  const io::FileRange range(file);  // the readers' message for a file that cannot be opened
  const auto size = static_cast<size_t>(range.size());
  std::shared_ptr<const void> map;
  std::string_view data;
  if (size > 0) {
    const int fd = ::open(file.c_str(), O_RDONLY);
    if (fd < 0) throw MeshError(file, 0, "file", std::string("cannot open: ") + std::strerror(errno));
    void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    const int map_errno = errno;
    ::close(fd);
    if (p == MAP_FAILED) throw MeshError(file, 0, "file", std::string("cannot map: ") + std::strerror(map_errno));
    map = std::shared_ptr<const void>(p, [size](const void* q) { ::munmap(const_cast<void*>(q), size); });
    data = std::string_view(static_cast<const char*>(p), size);
  }
  VtkLegacyParts parts;
  VtkLegacyLayout& layout = parts._layout;
  parseLegacy(file, data, scalar, CellData::kConstant, nullptr, &layout);
  if (!layout.readable_in_parts) return std::nullopt;
  parts._file = file;
  parts._map = std::move(map);
  parts._data = data;
  if (layout.classic_cells >= 0) {
    // A classic list is read in parts only when every record is a tet ("4 a b c d"): record c is
    // then at 5c, which each part checks as it reads.
    if (layout.classic_cells != layout.types.count || layout.classic_list.count != 5 * layout.classic_cells) return std::nullopt;
    for (std::int64_t c = 0; c < layout.types.count; ++c)
      if (intAt(data, layout.types, c) != 10) return std::nullopt;
    return parts;
  }
  if (layout.offsets.count != layout.types.count + 1)
    throw MeshError(file, layout.types_line, "CELL_TYPES",
                    std::to_string(layout.types.count) + " cell types for " + std::to_string(layout.offsets.count - 1) + " cells");
  return parts;
}

VtkLegacyParts::Cells VtkLegacyParts::readCells(std::int64_t begin, std::int64_t end) const {
  if (begin < 0 || end < begin || end > numFileCells()) throw std::invalid_argument("VtkLegacyParts::readCells: bad cell range");
  const std::int64_t points = numPoints(), size = _layout.classic_list.type >= 0 ? _layout.classic_list.count : _layout.connectivity.count;
  io::SourceLocation where;
  where.file = _file;
  where.points_line = _layout.points_line;
  where.cells_line = _layout.cells_line;
  where.types_line = _layout.types_line;
  auto cellsError = [&](const std::string& what) { return MeshError(_file, _layout.cells_line, "CELLS", what); };
  // Step 1: the cells' node lists, checked as assembleVtkMesh checks them.
  struct Cell {
    int type;
    std::int64_t first;  // into `ids`
    int corners;
  };
  std::vector<Cell> cells;
  std::vector<NodeId> ids;
  const bool classic = _layout.classic_list.type >= 0;
  // Where cell c's nodes start in the connectivity (classic: after the count of its record).
  auto offset = [&](std::int64_t c) { return classic ? 5 * c + 1 : intAt(_data, _layout.offsets, c); };
  const VtkBlock& connectivity = classic ? _layout.classic_list : _layout.connectivity;
  if (!classic && begin == 0 && offset(0) != 0)
    throw cellsError("offsets run from " + std::to_string(offset(0)) + ", expected 0");
  if (!classic && end == numFileCells() && offset(end) != size)
    throw cellsError("offsets run to " + std::to_string(offset(end)) + ", expected the connectivity size " + std::to_string(size));
  for (std::int64_t c = begin; c < end; ++c) {
    const std::int64_t from = offset(c), to = classic ? from + 4 : offset(c + 1);
    if (classic && intAt(_data, connectivity, from - 1) != 4)
      throw cellsError("cell " + std::to_string(c) + " claims " + std::to_string(intAt(_data, connectivity, from - 1)) +
                       " nodes, but its type says tetra");
    if (to < from) throw cellsError("offsets decrease at cell " + std::to_string(c));
    if (from < 0 || to > size) throw cellsError("cell " + std::to_string(c) + " reaches past the connectivity");
    int linear_type = 0;
    const std::int64_t type = intAt(_data, _layout.types, c);
    const int corners = io::checkVtkCell(where, c, type, to - from, linear_type);
    if (corners == 0) continue;  // no volume
    cells.push_back({linear_type, static_cast<std::int64_t>(ids.size()), corners});
    for (int k = 0; k < corners; ++k) {
      const std::int64_t id = intAt(_data, connectivity, from + k);
      if (id < 0 || id >= points)
        throw cellsError("cell " + std::to_string(c) + " (" + std::string(vtkCellInfo(static_cast<int>(type)).name) +
                         ") refers to node " + std::to_string(id) + ", but there are " + std::to_string(points) + " points");
      ids.push_back(static_cast<NodeId>(id));
    }
  }
  // Step 2: the points they use, in increasing order, so that local ids keep the global order
  // the split's smallest-id diagonals go by.
  Cells out;
  out.global_nodes = ids;
  std::sort(out.global_nodes.begin(), out.global_nodes.end());
  out.global_nodes.erase(std::unique(out.global_nodes.begin(), out.global_nodes.end()), out.global_nodes.end());
  std::vector<Vec3> positions(out.global_nodes.size());
  std::vector<double> values(out.global_nodes.size());
  for (size_t i = 0; i < out.global_nodes.size(); ++i) {
    positions[i] = pointAt(out.global_nodes[i]);
    values[i] = valueAt(out.global_nodes[i]);
  }
  for (NodeId& id : ids)
    id = static_cast<NodeId>(std::lower_bound(out.global_nodes.begin(), out.global_nodes.end(), id) - out.global_nodes.begin());
  // Step 3: split, as the whole-file reader does.
  std::vector<std::array<NodeId, 4>> tets;
  for (const Cell& c : cells)
    splitVtkCell(c.type, std::span<const NodeId>(ids.data() + c.first, static_cast<size_t>(c.corners)), positions, tets);
  out.mesh = TetMesh(std::move(positions), std::move(tets), std::move(values), _layout.scalar_name);
  return out;
}

VtkLegacyParts::Points VtkLegacyParts::readPoints(std::int64_t begin, std::int64_t end) const {
  if (begin < 0 || end < begin || end > numPoints()) throw std::invalid_argument("VtkLegacyParts::readPoints: bad point range");
  Points out;
  out.range = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (std::int64_t p = begin; p < end; ++p) {
    out.bounds.extend(pointAt(p));
    const double v = valueAt(p);
    out.range.min = std::min(out.range.min, v);
    out.range.max = std::max(out.range.max, v);
  }
  return out;
}

Vec3 VtkLegacyParts::pointAt(std::int64_t p) const {
  const Vec3 x{realAt(_data, _layout.points, 3 * p), realAt(_data, _layout.points, 3 * p + 1),
               realAt(_data, _layout.points, 3 * p + 2)};
  if (!isMeshPosition(x)) {
    std::ostringstream s;
    s << "point " << p << " is (" << x.x << ", " << x.y << ", " << x.z << "), " << (isFinite(x) ? "beyond +-1e50" : "not finite");
    throw MeshError(_file, _layout.points_line, "POINTS", s.str());
  }
  return x;
}

double VtkLegacyParts::valueAt(std::int64_t p) const {
  if (_layout.scalar.type < 0) return 0.0;  // no point data: zero, as the whole-file reader has it
  const int components = _layout.scalar_components;
  const double v = io::tupleScalar([&](int c) { return realAt(_data, _layout.scalar, p * components + c); }, components,
                                   _layout.scalar_component);
  if (!std::isfinite(v))
    throw MeshError(_file, 0, "point data", "scalar '" + _layout.scalar_name + "' is not finite at point " + std::to_string(p));
  return v;
}

}  // namespace pvr
