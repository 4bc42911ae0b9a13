// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Face connectivity of a TetMesh and the diagnostics that come with it. Faces are matched by
// their key, the three node ids sorted; a key seen once is a boundary face, twice an interior
// face, three or more times a non-manifold face (all its copies are left as boundary faces and
// counted). The pass also looks for the ways a mesh can look fine face by face but not be a
// conforming tetrahedralisation: cells overlapping across a face, boundary edges that are not
// shared by exactly two boundary faces (holes, hanging nodes), and boundary faces folded flat
// onto each other (the signature of a quad face split along different diagonals by its two cells).
//
// Nothing here warns or fails: buildFaceAdjacency returns a MeshReport, and the caller (a reader's
// caller, the CLI) decides. buildFaceAdjacencySimple is the slow, obviously correct twin (a
// std::map of face keys) that tests compare against.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "renderer/mesh/tet_mesh.h"

namespace pvr {

struct MeshReport {
  // Filled by the readers.
  std::int64_t skipped_cells = 0;            // vertices, lines, triangles, quads, ...: no volume
  std::int64_t linearized_cells = 0;         // quadratic cells reduced to their corner nodes
  std::int64_t dropped_degenerate_tets = 0;  // tets of a split cell that repeat a node id
  std::int64_t unused_nodes = 0;             // nodes no cell refers to
  std::vector<std::string> warnings;         // one line each, e.g. trailing bytes after the data

  // Filled by buildFaceAdjacency.
  CellId cells = 0;
  CellId flipped_cells = 0;              // negatively oriented in the input (TetMesh fixed them)
  CellId zero_volume_cells = 0;          // |det| <= 1e-12 * (longest edge)^3: flat, rays cross in zero length
  std::int64_t interior_faces = 0;       // each counted once
  std::int64_t boundary_faces = 0;       // includes the copies of non-manifold faces
  std::int64_t non_manifold_faces = 0;   // face keys shared by three or more cells
  std::int64_t duplicate_cells = 0;      // cells with the same four nodes as another cell
  std::int64_t overlapping_faces = 0;    // interior faces with both cells on the same side (TetMesh::foldFaces)
  std::int64_t unpaired_boundary_edges = 0;  // boundary edges in 1 or 3+ boundary faces
  std::int64_t folded_boundary_edges = 0;    // boundary edges whose two faces fold back (< ~8 degrees)

  // A conforming, manifold tetrahedralisation: every problem counter above is zero.
  bool conforming() const {
    return non_manifold_faces == 0 && duplicate_cells == 0 && overlapping_faces == 0 && unpaired_boundary_edges == 0 &&
           folded_boundary_edges == 0;
  }
  // One line: counts, then every non-zero problem counter.
  std::string summary() const;
};

// Fills mesh's neighbour table and boundary face list and returns the diagnostics (the reader
// fields are left at zero). Linear in the number of cells: faces are bucketed by their smallest
// node id and only the small buckets are sorted.
MeshReport buildFaceAdjacency(TetMesh& mesh);

// Same result (neighbours, neighbour faces, boundary faces in the same order) from a std::map;
// only for tests and small meshes.
void buildFaceAdjacencySimple(TetMesh& mesh);

// From-scratch check of the neighbour table: every neighbour points back through the matching
// face, over the same three nodes, and boundaryFaces() lists exactly the faces without one.
// Returns an empty string when consistent, else the first problem found.
std::string checkFaceAdjacency(const TetMesh& mesh);

}  // namespace pvr
