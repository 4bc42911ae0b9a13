// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// .vtu reading: scan the XML up to <AppendedData>, describe each DataArray, then decode the few
// that matter (io::readVtuContent, which the .pvtu reader calls per piece). Assembly into tets is
// shared with the legacy reader (reader_util).
#include "renderer/mesh/vtu_reader.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <stdexcept>

#include "renderer/mesh/reader_util.h"
#include "renderer/mesh/vtk_binary.h"
#include "renderer/mesh/vtu_content.h"
#include "renderer/mesh/xml_scanner.h"

namespace pvr {
namespace {

enum class Place { kPoints, kCells, kPointData, kCellData, kOther };

struct ArrayDesc {
  std::string name;
  std::string type;
  int components = 1;
  std::string format;
  std::int64_t offset = -1;
  std::string text;  // inline content, without child elements
  int line = 0;
  Place place = Place::kOther;
};

struct VtuFile {
  io::BlockHeader header;
  std::int64_t points = -1;
  std::int64_t cells = -1;
  std::vector<ArrayDesc> arrays;
  std::string active_scalars;
  std::string appended_encoding;
  size_t appended_base = std::string::npos;  // offset just past the '_' marker
};

size_t typeSize(std::string_view t) {
  if (t == "Int8" || t == "UInt8") return 1;
  if (t == "Int16" || t == "UInt16") return 2;
  if (t == "Int32" || t == "UInt32" || t == "Float32") return 4;
  if (t == "Int64" || t == "UInt64" || t == "Float64") return 8;
  return 0;
}

class Decoder {
 public:
  Decoder(const std::filesystem::path& file, std::string_view bytes, const VtuFile& vtu) : _file(file), _bytes(bytes), _vtu(vtu) {}

  [[noreturn]] void fail(const ArrayDesc& a, const std::string& what) const {
    throw MeshError(_file, a.line, "DataArray '" + a.name + "'", what);
  }
  // a * b for two counts that size array `a` (io::countProduct's rule).
  size_t product(const ArrayDesc& a, std::int64_t x, std::int64_t y) const {
    return static_cast<size_t>(io::countProduct(_file, a.line, "DataArray '" + a.name + "'", x, y));
  }

  // count values (tuples * components), as doubles; integers are converted exactly up to 2^53.
  std::vector<double> reals(const ArrayDesc& a, size_t count) const {
    std::vector<double> out;
    if (a.format == "ascii") {
      checkAsciiRoom(a, count);
      out.resize(count);
      asciiValues(a, count, [&](size_t i, std::string_view t) { return io::parseDouble(t, out[i]); });
      return out;
    }
    const std::string payload = binaryPayload(a, count);
    const size_t w = typeSize(a.type);
    out.resize(count);
    for (size_t i = 0; i < count; ++i) out[i] = load(a.type, payload.data() + i * w);
    return out;
  }

  std::vector<std::int64_t> ints(const ArrayDesc& a, size_t count) const {
    if (a.type == "Float32" || a.type == "Float64") fail(a, "expected an integer type, found " + a.type);
    std::vector<std::int64_t> out;
    if (a.format == "ascii") {
      checkAsciiRoom(a, count);
      out.resize(count);
      asciiValues(a, count, [&](size_t i, std::string_view t) { return io::parseInt64(t, out[i]); });
      return out;
    }
    const std::string payload = binaryPayload(a, count);
    const size_t w = typeSize(a.type);
    out.resize(count);
    for (size_t i = 0; i < count; ++i) out[i] = static_cast<std::int64_t>(load(a.type, payload.data() + i * w));
    return out;
  }

 private:
  // Each ASCII value takes at least one character: more values than that cannot be there.
  void checkAsciiRoom(const ArrayDesc& a, size_t count) const {
    if (count > a.text.size()) {
      fail(a, "expected " + std::to_string(count) + " values, the element holds only " + std::to_string(a.text.size()) + " characters");
    }
  }

  template <class Parse>
  void asciiValues(const ArrayDesc& a, size_t count, Parse parse) const {
    size_t i = 0;
    size_t p = 0;
    const std::string& t = a.text;
    while (true) {
      while (p < t.size() && std::isspace(static_cast<unsigned char>(t[p]))) ++p;
      if (p >= t.size()) break;
      size_t e = p;
      while (e < t.size() && !std::isspace(static_cast<unsigned char>(t[e]))) ++e;
      const std::string_view token(t.data() + p, e - p);
      if (i >= count) fail(a, "more than the expected " + std::to_string(count) + " values");
      if (!parse(i, token)) fail(a, "expected a number, found '" + std::string(token.substr(0, 40)) + "'");
      ++i;
      p = e;
    }
    if (i != count) fail(a, "holds " + std::to_string(i) + " values, expected " + std::to_string(count));
  }

  std::string binaryPayload(const ArrayDesc& a, size_t count) const {
    const size_t w = typeSize(a.type);
    if (w == 0) fail(a, "unsupported type '" + a.type + "'");
    const auto bytes = static_cast<std::uint64_t>(product(a, static_cast<std::int64_t>(count), static_cast<std::int64_t>(w)));
    std::string payload;
    try {
      if (a.format == "binary") {
        io::Base64Source source(a.text, 0);
        payload = io::readArrayPayload(source, _vtu.header, bytes);
      } else if (a.format == "appended") {
        if (_vtu.appended_base == std::string::npos) fail(a, "format is appended but the file has no <AppendedData> block");
        if (a.offset < 0) fail(a, "appended array without an offset attribute");
        const size_t at = _vtu.appended_base + static_cast<size_t>(a.offset);
        if (at > _bytes.size()) fail(a, "offset " + std::to_string(a.offset) + " lies past the end of the file");
        if (_vtu.appended_encoding == "base64") {
          io::Base64Source source(_bytes, at);
          payload = io::readArrayPayload(source, _vtu.header, bytes);
        } else {
          io::RawSource source(_bytes, at);
          payload = io::readArrayPayload(source, _vtu.header, bytes);
        }
      } else {
        fail(a, "unknown format '" + a.format + "'");
      }
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const MeshError*>(&e)) throw;
      fail(a, e.what());
    }
    if (payload.size() / w != count || payload.size() % w != 0) {
      fail(a, "holds " + std::to_string(payload.size()) + " bytes, expected " + std::to_string(count) + " values of " +
                  std::to_string(w) + " bytes");
    }
    return payload;
  }

  double load(const std::string& t, const char* p) const {
    const bool big = !_vtu.header.little_endian;
    if (t == "Float32") return io::loadBytes<float>(p, big);
    if (t == "Float64") return io::loadBytes<double>(p, big);
    if (t == "Int8") return io::loadBytes<std::int8_t>(p, big);
    if (t == "UInt8") return io::loadBytes<std::uint8_t>(p, big);
    if (t == "Int16") return io::loadBytes<std::int16_t>(p, big);
    if (t == "UInt16") return io::loadBytes<std::uint16_t>(p, big);
    if (t == "Int32") return io::loadBytes<std::int32_t>(p, big);
    if (t == "UInt32") return io::loadBytes<std::uint32_t>(p, big);
    if (t == "Int64") return static_cast<double>(io::loadBytes<std::int64_t>(p, big));
    return static_cast<double>(io::loadBytes<std::uint64_t>(p, big));
  }

  const std::filesystem::path& _file;
  std::string_view _bytes;
  const VtuFile& _vtu;
};

std::int64_t intAttribute(const std::filesystem::path& file, int line, const io::XmlTag& tag, std::string_view key, std::int64_t fallback) {
  const std::string* v = tag.attribute(key);
  if (!v) return fallback;
  std::int64_t n = 0;
  if (!io::parseInt64(*v, n) || n < 0) {
    throw MeshError(file, line, std::string(tag.name), std::string(key) + "=\"" + *v + "\" is not a non-negative integer");
  }
  return n;
}

// Pass 1: the XML structure, up to the appended data.
VtuFile scan(const std::filesystem::path& file, std::string_view bytes) {
  VtuFile vtu;
  io::XmlScanner xml(bytes);
  std::vector<std::string_view> stack;
  int pieces = 0;
  bool saw_root = false;
  try {
    while (auto tag = xml.next()) {
      const int line = xml.lineOf(tag->begin);
      if (tag->kind == io::XmlTag::Kind::kEnd) {
        if (!stack.empty()) stack.pop_back();
        continue;
      }
      const std::string_view name = tag->name;
      if (name == "VTKFile") {
        saw_root = true;
        const std::string* type = tag->attribute("type");
        if (!type || *type != "UnstructuredGrid") {
          throw MeshError(file, line, "VTKFile", "type is '" + (type ? *type : std::string()) + "', only UnstructuredGrid is supported");
        }
        const std::string* order = tag->attribute("byte_order");
        vtu.header.little_endian = !order || *order != "BigEndian";
        const std::string* header = tag->attribute("header_type");
        if (header && *header != "UInt32" && *header != "UInt64") {
          throw MeshError(file, line, "VTKFile", "header_type '" + *header + "' is not UInt32 or UInt64");
        }
        vtu.header.header_bytes = header && *header == "UInt64" ? 8 : 4;
        if (const std::string* c = tag->attribute("compressor"); c && !c->empty()) {
          if (*c == "vtkZLibDataCompressor") vtu.header.compressor = io::Compressor::kZlib;
          else if (*c == "vtkLZ4DataCompressor") vtu.header.compressor = io::Compressor::kLz4;
          else if (*c == "vtkLZMADataCompressor") vtu.header.compressor = io::Compressor::kLzma;
          else
            throw MeshError(file, line, "VTKFile", "compressor '" + *c +
                                                       "' is not supported (vtkZLibDataCompressor, vtkLZ4DataCompressor or "
                                                       "vtkLZMADataCompressor)");
        }
      } else if (name == "Piece") {
        if (++pieces > 1) throw MeshError(file, line, "Piece", "files with more than one Piece are not supported");
        vtu.points = intAttribute(file, line, *tag, "NumberOfPoints", -1);
        vtu.cells = intAttribute(file, line, *tag, "NumberOfCells", -1);
      } else if (name == "PointData") {
        if (const std::string* s = tag->attribute("Scalars")) vtu.active_scalars = *s;
      } else if (name == "AppendedData") {
        const std::string* enc = tag->attribute("encoding");
        vtu.appended_encoding = enc ? *enc : "raw";
        if (vtu.appended_encoding != "raw" && vtu.appended_encoding != "base64") {
          throw MeshError(file, line, "AppendedData", "encoding '" + vtu.appended_encoding + "' is not raw or base64");
        }
        size_t p = tag->end;
        while (p < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[p]))) ++p;
        if (p >= bytes.size() || bytes[p] != '_') throw MeshError(file, line, "AppendedData", "missing the '_' that starts the data");
        vtu.appended_base = p + 1;
        break;  // binary from here on
      } else if (name == "DataArray") {
        ArrayDesc a;
        a.line = line;
        a.name = tag->attribute("Name") ? *tag->attribute("Name") : std::string();
        a.type = tag->attribute("type") ? *tag->attribute("type") : std::string();
        a.format = tag->attribute("format") ? *tag->attribute("format") : std::string("ascii");
        const std::int64_t components = intAttribute(file, line, *tag, "NumberOfComponents", 1);
        if (components < 1 || components > io::kMaxComponents) {
          throw MeshError(file, line, "DataArray '" + a.name + "'",
                          "NumberOfComponents = " + std::to_string(components) + " is not in [1, " + std::to_string(io::kMaxComponents) + "]");
        }
        a.components = static_cast<int>(components);
        a.offset = intAttribute(file, line, *tag, "offset", -1);
        const std::string_view parent = stack.empty() ? std::string_view() : stack.back();
        a.place = parent == "Points" ? Place::kPoints : parent == "Cells" ? Place::kCells : parent == "PointData" ? Place::kPointData
                  : parent == "CellData" ? Place::kCellData : Place::kOther;
        if (tag->kind == io::XmlTag::Kind::kStart) {
          // Own text only: children such as <InformationKey> are skipped.
          int depth = 0;
          while (true) {
            auto inner = xml.next(depth == 0 ? &a.text : nullptr);
            if (!inner) throw MeshError(file, line, "DataArray '" + a.name + "'", "no closing </DataArray>");
            if (inner->kind == io::XmlTag::Kind::kStart) ++depth;
            if (inner->kind == io::XmlTag::Kind::kEnd && depth-- == 0) break;
          }
        }
        vtu.arrays.push_back(std::move(a));
        continue;
      }
      if (tag->kind == io::XmlTag::Kind::kStart) stack.push_back(name);
    }
  } catch (const MeshError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw MeshError(file, 0, "XML", e.what());
  }
  if (!saw_root) throw MeshError(file, 0, "VTKFile", "no <VTKFile> element (not a VTK XML file?)");
  if (pieces == 0) throw MeshError(file, 0, "Piece", "no <Piece> element");
  if (vtu.points < 0 || vtu.cells < 0) throw MeshError(file, 0, "Piece", "NumberOfPoints and NumberOfCells are required");
  return vtu;
}

const ArrayDesc& findArray(const std::filesystem::path& file, const VtuFile& vtu, Place place, std::string_view name, const char* field) {
  for (const ArrayDesc& a : vtu.arrays) {
    if (a.place == place && (name.empty() || a.name == name)) return a;
  }
  throw MeshError(file, 0, field, name.empty() ? "missing" : "no DataArray named '" + std::string(name) + "'");
}

}  // namespace

namespace io {

VtuContent readVtuContent(const std::filesystem::path& file, std::string_view scalar, CellData cell_data) {
  const std::string bytes = readFileBytes(file);
  const VtuFile vtu = scan(file, bytes);
  const Decoder decode(file, bytes, vtu);
  const auto num_points = static_cast<size_t>(vtu.points);
  const auto num_cells = static_cast<size_t>(vtu.cells);
  VtuContent out;

  // ---- points ----
  const ArrayDesc& pts = findArray(file, vtu, Place::kPoints, {}, "Points");
  if (pts.components != 3) decode.fail(pts, "points need 3 components, found " + std::to_string(pts.components));
  const std::vector<double> xyz = decode.reals(pts, decode.product(pts, 3, vtu.points));
  out.points.resize(num_points);
  for (size_t p = 0; p < num_points; ++p) out.points[p] = {xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]};

  // ---- cells: XML offsets are the end of each cell ----
  const ArrayDesc& off = findArray(file, vtu, Place::kCells, "offsets", "Cells");
  const ArrayDesc& con = findArray(file, vtu, Place::kCells, "connectivity", "Cells");
  const ArrayDesc& typ = findArray(file, vtu, Place::kCells, "types", "Cells");
  RawCells& cells = out.cells;
  const std::vector<std::int64_t> ends = decode.ints(off, num_cells);
  cells.offsets.reserve(num_cells + 1);
  cells.offsets.push_back(0);
  cells.offsets.insert(cells.offsets.end(), ends.begin(), ends.end());
  const std::int64_t total = ends.empty() ? 0 : ends.back();
  if (total < 0 || total > (std::int64_t{1} << 40)) decode.fail(off, "last offset " + std::to_string(total) + " is implausible");
  cells.connectivity = decode.ints(con, static_cast<size_t>(total));
  cells.types = decode.ints(typ, num_cells);

  // ---- scalar, and the ghost flags of cells other pieces own ----
  std::vector<ArrayInfo> infos, cell_infos;
  std::vector<const ArrayDesc*> point_arrays, cell_arrays;
  for (const ArrayDesc& a : vtu.arrays) {
    const ArrayInfo info{a.name, a.components, a.type == "Float32" || a.type == "Float64"};
    if (a.place == Place::kPointData) {
      infos.push_back(info);
      point_arrays.push_back(&a);
    } else if (a.place == Place::kCellData && a.name == "vtkGhostType") {
      const std::vector<std::int64_t> flags = decode.ints(a, num_cells);
      out.ghost_cells.assign(flags.begin(), flags.end());
    } else if (a.place == Place::kCellData) {
      cell_infos.push_back(info);
      cell_arrays.push_back(&a);
    }
  }
  const ScalarPick pick = pickScalar(file, infos, scalar, cell_infos, vtu.active_scalars);
  out.has_scalar = pick.found;
  out.scalar_name = pick.name;
  if (pick.found && pick.cell) {
    const ArrayDesc& a = *cell_arrays[pick.array];
    out.cell_scalar = CellScalar{
        extractScalar(decode.reals(a, decode.product(a, vtu.cells, a.components)), a.components, pick.component, num_cells),
        cell_data};
  } else if (pick.found) {
    const ArrayDesc& a = *point_arrays[pick.array];
    out.point_scalar = extractScalar(decode.reals(a, decode.product(a, vtu.points, a.components)), a.components, pick.component, num_points);
  }

  out.where.file = file;
  out.where.points_line = pts.line;
  out.where.points_field = "Points";
  out.where.cells_line = con.line;
  out.where.cells_field = "Cells";
  out.where.types_line = typ.line;
  out.where.types_field = "Cells types";
  checkCellStructure(out.where, out.cells);
  return out;
}

void dropDuplicateCells(VtuContent& content) {
  const std::vector<std::uint8_t>& ghost = content.ghost_cells;
  if (std::none_of(ghost.begin(), ghost.end(), [](std::uint8_t g) { return (g & kDuplicateCell) != 0; })) {
    content.ghost_cells.clear();
    return;
  }
  RawCells kept;
  std::vector<double> values;
  kept.offsets.push_back(0);
  const RawCells& cells = content.cells;
  for (size_t c = 0; c + 1 < cells.offsets.size(); ++c) {
    if (ghost[c] & kDuplicateCell) continue;
    kept.connectivity.insert(kept.connectivity.end(), cells.connectivity.begin() + cells.offsets[c],
                             cells.connectivity.begin() + cells.offsets[c + 1]);
    kept.offsets.push_back(static_cast<std::int64_t>(kept.connectivity.size()));
    kept.types.push_back(cells.types[c]);
    if (content.cell_scalar) values.push_back(content.cell_scalar->values[c]);
  }
  content.cells = std::move(kept);
  if (content.cell_scalar) content.cell_scalar->values = std::move(values);
  content.ghost_cells.clear();
}

TetMesh assembleContent(VtuContent content, MeshReport* report_out) {
  MeshReport report;
  if (!content.has_scalar)
    report.warnings.push_back(content.where.file.string() + ": no point data; the scalar is zero everywhere");
  TetMesh mesh = assembleVtkMesh(content.where, std::move(content.points), content.cells, std::move(content.point_scalar),
                                 content.scalar_name, report, content.cell_scalar ? &*content.cell_scalar : nullptr);
  if (report_out) *report_out = std::move(report);
  return mesh;
}

}  // namespace io

TetMesh readVtu(const std::filesystem::path& file, std::string_view scalar, MeshReport* report_out, CellData cell_data) {
  io::VtuContent content = io::readVtuContent(file, scalar, cell_data);
  io::dropDuplicateCells(content);
  return io::assembleContent(std::move(content), report_out);
}

}  // namespace pvr
