// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Reader of legacy VTK unstructured grids (.vtk), ASCII and BINARY (big-endian), file versions up
// to 5.1: classic "CELLS n size" lists before 5.0, OFFSETS/CONNECTIVITY arrays from 5.0 on. Point
// data may come as SCALARS (with or without LOOKUP_TABLE), VECTORS or FIELD arrays; every other
// attribute (normals, tensors, texture coordinates, colour scalars, lookup tables, METADATA) is
// parsed and skipped so that the arrays after it are found. Line numbers in errors count a binary
// block as one line, the way a person reads the file's keyword lines.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/mesh/cell_data.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr {

// Where one binary array of a legacy file lies: byte offset of its first value, value type (the
// reader's own numbering), value count, and the line of its keyword (for errors).
struct VtkBlock {
  size_t offset = 0;
  int type = -1;
  std::int64_t count = 0;
  int line = 0;
};

// scalar: "" for the first point array (the first cell array in a file without point data), else
// a name as io::pickScalar takes it ("Pressure", "VEL:magnitude", "VEL:2"; point arrays first,
// then cell arrays). Names are matched after decoding VTK's %XX escapes. A cell array becomes the
// scalar as `cell_data` says (cell_data.h). Throws MeshError on any bad input. `report`
// (optional) receives counts and diagnostics.
TetMesh readVtkLegacy(const std::filesystem::path& file, std::string_view scalar = {}, MeshReport* report = nullptr,
                      CellData cell_data = CellData::kConstant);

// What the reader's locate mode finds in a binary file: where each array lies, the scalar it would
// pick, the keyword lines for errors. (VtkLegacyParts's state; the reader fills it.)
struct VtkLegacyLayout {
  bool readable_in_parts = false;
  VtkBlock classic_list;  // before version 5: the CELLS list of "n id0 .. id(n-1)" records
  std::int64_t classic_cells = -1;
  VtkBlock points, offsets, connectivity, types, scalar;
  int scalar_components = 1, scalar_component = -1;  // scalar_component: as io::ScalarPick::component
  std::string scalar_name;
  int points_line = 0, cells_line = 0, types_line = 0;
};

// A BINARY legacy file (OFFSETS / CONNECTIVITY arrays, or a classic CELLS list of tets) with its sections
// found and its data not yet read, so that each MPI rank can read only its own part: the cells
// [begin, end) of the file and the points they use (readCells), or a range of points for the
// bounds and the value range (readPoints). The file is mapped, not read: a part touches only its
// own pages. Cells and scalar are exactly those readVtkLegacy gives, and the same errors (a bad
// value is found by the part that reads it).
class VtkLegacyParts {
 public:
  // nullopt for a file this cannot read in parts (ASCII, or a classic CELLS list before version
  // 5 with other cells than tets, whose records are found only by reading them all): read it
  // whole. Throws
  // MeshError for what readVtkLegacy would reject in the file's structure.
  static std::optional<VtkLegacyParts> open(const std::filesystem::path& file, std::string_view scalar = {});

  std::int64_t numFileCells() const { return _layout.types.count; }
  std::int64_t numPoints() const { return _layout.points.count / 3; }
  const std::string& scalarName() const { return _layout.scalar_name; }
  const std::filesystem::path& file() const { return _file; }

  struct Cells {
    TetMesh mesh;                      // the tets of the cells, over the points they use; no adjacency
    std::vector<NodeId> global_nodes;  // local node -> point of the file, increasing
  };
  // The tets of the file's cells [begin, end), in readVtkLegacy's order (cells without volume
  // skipped, degenerate tets dropped).
  Cells readCells(std::int64_t begin, std::int64_t end) const;

  struct Points {
    Bounds bounds;
    ValueRange range;  // of the scalar (zero when the file has no point data; [+inf, -inf] for no points)
  };
  // Bounds and scalar range of the points [begin, end); MeshError for a non-finite one.
  Points readPoints(std::int64_t begin, std::int64_t end) const;

 private:
  // Point p and its scalar, MeshError when not finite (the whole-file reader's messages).
  Vec3 pointAt(std::int64_t p) const;
  double valueAt(std::int64_t p) const;

  std::filesystem::path _file;
  std::shared_ptr<const void> _map;  // the mapped file
  std::string_view _data;
  VtkLegacyLayout _layout;
};

}  // namespace pvr
