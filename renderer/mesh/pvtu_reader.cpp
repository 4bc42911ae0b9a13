// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/mesh/pvtu_reader.h"

#include <array>
#include <bit>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "renderer/mesh/mesh_error.h"
#include "renderer/mesh/reader_util.h"
#include "renderer/mesh/vtu_content.h"
#include "renderer/mesh/xml_scanner.h"

namespace pvr {
namespace {

struct PieceSource {
  std::filesystem::path path;
  int line = 0;
};

// The pieces a .pvtu names, in order.
std::vector<PieceSource> pieceSources(const std::filesystem::path& file, std::string_view bytes) {
  std::vector<PieceSource> pieces;
  bool saw_root = false;
  io::XmlScanner xml(bytes);
  try {
    while (auto tag = xml.next()) {
      if (tag->kind == io::XmlTag::Kind::kEnd) continue;
      const int line = xml.lineOf(tag->begin);
      if (tag->name == "VTKFile") {
        saw_root = true;
        const std::string* type = tag->attribute("type");
        if (!type || *type != "PUnstructuredGrid")
          throw MeshError(file, line, "VTKFile", "type is '" + (type ? *type : std::string()) + "', a .pvtu is a PUnstructuredGrid");
      } else if (tag->name == "Piece") {
        const std::string* source = tag->attribute("Source");
        if (!source || source->empty()) throw MeshError(file, line, "Piece", "a Piece without a Source");
        const std::filesystem::path path(*source);
        pieces.push_back({path.is_absolute() ? path : file.parent_path() / path, line});
      }
    }
  } catch (const MeshError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw MeshError(file, 0, "XML", e.what());
  }
  if (!saw_root) throw MeshError(file, 0, "VTKFile", "no <VTKFile> element (not a VTK XML file?)");
  if (pieces.empty()) throw MeshError(file, 0, "Piece", "no <Piece Source=...> element");
  return pieces;
}

// A point's exact coordinates as a key (-0 and +0 are one point).
struct PointKey {
  std::array<std::uint64_t, 3> bits;
  bool operator==(const PointKey&) const = default;
};
PointKey keyOf(const Vec3& p) {
  return {{std::bit_cast<std::uint64_t>(p.x + 0.0), std::bit_cast<std::uint64_t>(p.y + 0.0), std::bit_cast<std::uint64_t>(p.z + 0.0)}};
}
struct PointKeyHash {
  size_t operator()(const PointKey& k) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (std::uint64_t b : k.bits) h = (h ^ b) * 0x100000001b3ULL;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

std::string scalarKind(const io::VtuContent& c) {
  if (!c.has_scalar) return "no scalar";
  return (c.cell_scalar ? "cell array '" : "point array '") + c.scalar_name + "'";
}

}  // namespace

TetMesh readPvtu(const std::filesystem::path& file, std::string_view scalar, MeshReport* report_out, CellData cell_data) {
  const std::vector<PieceSource> sources = pieceSources(file, io::readFileBytes(file));
  io::VtuContent merged;
  std::vector<double> cell_values;
  std::unordered_map<PointKey, NodeId, PointKeyHash> earlier;  // points of the pieces before
  merged.cells.offsets.push_back(0);
  std::string kind;  // what the first piece renders; every piece must agree
  bool on_cells = false;
  for (size_t i = 0; i < sources.size(); ++i) {
    io::VtuContent piece = io::readVtuContent(sources[i].path, scalar, cell_data);
    io::dropDuplicateCells(piece);
    if (i == 0) {
      kind = scalarKind(piece);
      on_cells = piece.cell_scalar.has_value();
      merged.has_scalar = piece.has_scalar;
      merged.scalar_name = piece.scalar_name;
      merged.where = piece.where;
      merged.where.file = file;
    } else if (scalarKind(piece) != kind) {
      throw MeshError(file, sources[i].line, "Piece",
                      "piece '" + sources[i].path.string() + "' renders " + scalarKind(piece) + ", the first piece " + kind);
    }
    // Points: those an earlier piece has are its points; the rest are new.
    std::vector<NodeId> node_of(piece.points.size());
    for (size_t p = 0; p < piece.points.size(); ++p) {
      const auto it = earlier.find(keyOf(piece.points[p]));
      if (it != earlier.end()) {
        node_of[p] = it->second;
        continue;
      }
      if (merged.points.size() >= static_cast<size_t>(std::numeric_limits<NodeId>::max()))
        throw MeshError(file, sources[i].line, "Piece", "the pieces have more points than 32-bit node ids");
      node_of[p] = static_cast<NodeId>(merged.points.size());
      merged.points.push_back(piece.points[p]);
      if (!piece.point_scalar.empty()) merged.point_scalar.push_back(piece.point_scalar[p]);
    }
    for (size_t p = 0; p < piece.points.size(); ++p) earlier.emplace(keyOf(piece.points[p]), node_of[p]);
    // Cells, with the merged point ids.
    const io::RawCells& cells = piece.cells;
    for (size_t c = 0; c + 1 < cells.offsets.size(); ++c) {
      for (std::int64_t k = cells.offsets[c]; k < cells.offsets[c + 1]; ++k) {
        const std::int64_t id = cells.connectivity[static_cast<size_t>(k)];
        if (id < 0 || id >= static_cast<std::int64_t>(node_of.size()))
          throw MeshError(piece.where.file, piece.where.cells_line, piece.where.cells_field,
                          "cell " + std::to_string(c) + " refers to node " + std::to_string(id) + ", but there are " +
                              std::to_string(node_of.size()) + " points");
        merged.cells.connectivity.push_back(node_of[static_cast<size_t>(id)]);
      }
      merged.cells.offsets.push_back(static_cast<std::int64_t>(merged.cells.connectivity.size()));
      merged.cells.types.push_back(cells.types[c]);
      if (piece.cell_scalar) cell_values.push_back(piece.cell_scalar->values[c]);
    }
  }
  if (on_cells) merged.cell_scalar = io::CellScalar{std::move(cell_values), cell_data};
  return io::assembleContent(std::move(merged), report_out);
}

}  // namespace pvr
