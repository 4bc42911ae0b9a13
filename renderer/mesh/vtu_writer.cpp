// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/mesh/vtu_writer.h"

#include <cstdint>
#include <ostream>

#include "renderer/output_file.h"

namespace pvr {

namespace {

void dataArray(std::ostream& out, const char* type, const std::string& name, int components, const std::string& block) {
  out << "        <DataArray type=\"" << type << "\"";
  if (!name.empty()) out << " Name=\"" << name << "\"";
  if (components > 1) out << " NumberOfComponents=\"" << components << "\"";
  out << " format=\"binary\">\n" << block << "\n        </DataArray>\n";
}

// Names go into an attribute: keep them to characters that need no escaping.
std::string attributeSafe(const std::string& name) {
  std::string out;
  for (char c : name) out += (c == '"' || c == '<' || c == '>' || c == '&') ? '_' : c;
  return out.empty() ? "scalar" : out;
}

}  // namespace

void writeVtu(const std::filesystem::path& path, const TetMesh& mesh, std::span<const CellArray> cell_arrays) {
  const auto cells = static_cast<size_t>(mesh.numCells());
  for (const CellArray& a : cell_arrays)
    if (a.values.size() != cells)
      throw OutputError(path.string() + ": cell array '" + a.name + "' has " + std::to_string(a.values.size()) +
                        " values for " + std::to_string(cells) + " cells");
  std::vector<double> points;
  points.reserve(3 * static_cast<size_t>(mesh.numNodes()));
  for (const Vec3& p : mesh.positions()) points.insert(points.end(), {p.x, p.y, p.z});
  std::vector<std::int64_t> connectivity, offsets;
  connectivity.reserve(4 * cells);
  offsets.reserve(cells);
  for (CellId c = 0; c < mesh.numCells(); ++c) {
    for (NodeId n : mesh.cellNodes(c)) connectivity.push_back(n);
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  constexpr std::uint8_t kVtkTetra = 10;
  const std::vector<std::uint8_t> types(cells, kVtkTetra);
  const std::string scalar = attributeSafe(mesh.scalarName());
  writeAtomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "  <UnstructuredGrid>\n"
        << "    <Piece NumberOfPoints=\"" << mesh.numNodes() << "\" NumberOfCells=\"" << cells << "\">\n"
        << "      <PointData Scalars=\"" << scalar << "\">\n";
    dataArray(out, "Float64", scalar, 1, vtkBinaryBlock<double>(mesh.values()));
    out << "      </PointData>\n      <CellData>\n";
    if (!mesh.cellValues().empty()) dataArray(out, "Float64", scalar, 1, vtkBinaryBlock<double>(mesh.cellValues()));
    for (const CellArray& a : cell_arrays) dataArray(out, "Float64", attributeSafe(a.name), 1, vtkBinaryBlock<double>(a.values));
    out << "      </CellData>\n      <Points>\n";
    dataArray(out, "Float64", "", 3, vtkBinaryBlock<double>(points));
    out << "      </Points>\n      <Cells>\n";
    dataArray(out, "Int64", "connectivity", 1, vtkBinaryBlock<std::int64_t>(connectivity));
    dataArray(out, "Int64", "offsets", 1, vtkBinaryBlock<std::int64_t>(offsets));
    dataArray(out, "UInt8", "types", 1, vtkBinaryBlock<std::uint8_t>(types));
    out << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  });
}

}  // namespace pvr
