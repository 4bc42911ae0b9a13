// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Face matching by bucketed face keys, the conformity diagnostics, the std::map twin and the
// from-scratch check. See face_adjacency.h for what each counter means.
#include "renderer/mesh/face_adjacency.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "renderer/thread_ranges.h"

namespace pvr {
namespace {

// Sorted node ids of a face without the smallest one, packed; the smallest is the bucket.
struct FaceEntry {
  std::uint64_t key;
  std::int32_t cell_face;  // 4 * cell + face
};

std::array<NodeId, 3> sortedFace(const std::array<NodeId, 4>& nodes, int f) {
  std::array<NodeId, 3> k = {nodes[kFaceNodes[f][0]], nodes[kFaceNodes[f][1]], nodes[kFaceNodes[f][2]]};
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  if (k[1] > k[2]) std::swap(k[1], k[2]);
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  return k;
}

void insertionSort(FaceEntry* begin, FaceEntry* end) {
  for (FaceEntry* i = begin + 1; i < end; ++i) {
    const FaceEntry e = *i;
    FaceEntry* j = i;
    while (j > begin && (j - 1)->key > e.key) {
      *j = *(j - 1);
      --j;
    }
    *j = e;
  }
}

// A cell is flat when |det| is tiny against its longest edge cubed (scale-free, so it flags the
// Blunt Fin's collapsed cells whatever the units).
CellId countFlatCells(const TetMesh& mesh) {
  CellId flat = 0;
  for (CellId c = 0; c < mesh.numCells(); ++c) {
    const auto& n = mesh.cellNodes(c);
    const Vec3 p[4] = {mesh.position(n[0]), mesh.position(n[1]), mesh.position(n[2]), mesh.position(n[3])};
    double longest2 = 0.0;
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) longest2 = std::max(longest2, dot(p[i] - p[j], p[i] - p[j]));
    }
    const double det = orient3d(p[0], p[1], p[2], p[3]);
    flat += std::abs(det) <= 1e-12 * longest2 * std::sqrt(longest2);
  }
  return flat;
}

std::vector<CellFace> collectBoundary(const std::vector<std::array<CellId, 4>>& neighbors) {
  std::vector<CellFace> boundary;
  for (size_t c = 0; c < neighbors.size(); ++c) {
    for (int f = 0; f < 4; ++f) {
      if (neighbors[c][f] == kNoCell) boundary.push_back({static_cast<CellId>(c), static_cast<FaceId>(f)});
    }
  }
  return boundary;
}

// Boundary edges must each be shared by exactly two boundary faces (a closed surface), and those
// two faces must not fold back onto each other.
void checkBoundarySurface(const TetMesh& mesh, MeshReport& report) {
  const auto boundary = mesh.boundaryFaces();
  std::vector<std::pair<std::uint64_t, std::int32_t>> edges;
  edges.reserve(3 * boundary.size());
  for (size_t i = 0; i < boundary.size(); ++i) {
    const auto v = mesh.faceNodes(boundary[i].cell, boundary[i].face);
    for (int e = 0; e < 3; ++e) {
      const auto a = static_cast<std::uint64_t>(std::min(v[e], v[(e + 1) % 3]));
      const auto b = static_cast<std::uint64_t>(std::max(v[e], v[(e + 1) % 3]));
      edges.push_back({(a << 32) | b, static_cast<std::int32_t>(i)});
    }
  }
  std::sort(edges.begin(), edges.end());
  auto unitNormal = [&](std::int32_t i, bool& ok) {
    const auto v = mesh.faceNodes(boundary[i].cell, boundary[i].face);
    const Vec3 n = cross(mesh.position(v[1]) - mesh.position(v[0]), mesh.position(v[2]) - mesh.position(v[0]));
    const double len = length(n);
    ok = len > 0.0;
    return ok ? (1.0 / len) * n : n;
  };
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i != 2) {
      ++report.unpaired_boundary_edges;
    } else {
      bool ok_a = false;
      bool ok_b = false;
      const Vec3 na = unitNormal(edges[i].second, ok_a);
      const Vec3 nb = unitNormal(edges[i + 1].second, ok_b);
      if (ok_a && ok_b && dot(na, nb) < -0.99) ++report.folded_boundary_edges;
    }
    i = j;
  }
}

}  // namespace

MeshReport buildFaceAdjacency(TetMesh& mesh) {
  MeshReport report;
  const CellId num_cells = mesh.numCells();
  const NodeId num_nodes = mesh.numNodes();
  report.cells = num_cells;
  report.flipped_cells = mesh.flippedCells();
  const auto cells = mesh.cells();

  // Step 1: counting sort of the 4 * cells faces by their smallest node id; only 4 * cell + face
  // is stored (4 bytes a face), the rest of the key is read back from the cell per bucket.
  std::vector<std::int32_t> bucket_start(static_cast<size_t>(num_nodes) + 1, 0);
  for (const auto& nodes : cells) {
    for (int f = 0; f < 4; ++f) ++bucket_start[sortedFace(nodes, f)[0] + 1];
  }
  for (NodeId n = 0; n < num_nodes; ++n) bucket_start[n + 1] += bucket_start[n];
  std::vector<std::int32_t> bucketed(4 * static_cast<size_t>(num_cells));
  {
    std::vector<std::int32_t> cursor(bucket_start.begin(), bucket_start.end() - 1);
    for (CellId c = 0; c < num_cells; ++c) {
      for (int f = 0; f < 4; ++f) bucketed[cursor[sortedFace(cells[c], f)[0]]++] = 4 * c + f;
    }
  }

  // Step 2: sort each bucket (a node is the smallest of ~20 faces) by the other two node ids and
  // pair equal keys.
  report.zero_volume_cells = countFlatCells(mesh);
  mesh.clearLinks();
  // Every face is in the bucket of its smallest node and both faces of a pair in the same one, so
  // threads that take node ranges write disjoint links. Ranges of about equal face counts.
  const int threads = threadsFor(4 * static_cast<std::int64_t>(num_cells));
  std::vector<std::int64_t> node_bounds(static_cast<size_t>(threads) + 1, num_nodes);
  node_bounds[0] = 0;
  for (int t = 1, n = 0; t < threads; ++t) {
    const std::int64_t faces = 4 * static_cast<std::int64_t>(num_cells) * t / threads;
    while (n < num_nodes && bucket_start[n] < faces) ++n;
    node_bounds[t] = n;
  }
  struct Counts {
    std::int64_t interior = 0, non_manifold = 0, duplicate = 0;
  };
  std::vector<Counts> counts(static_cast<size_t>(threads));
  runRanges(node_bounds, [&](int t, std::int64_t first_node, std::int64_t end_node) {
    Counts& count = counts[t];
    std::vector<FaceEntry> bucket;
    for (auto n = static_cast<NodeId>(first_node); n < end_node; ++n) {
      bucket.clear();
      for (std::int32_t i = bucket_start[n]; i < bucket_start[n + 1]; ++i) {
        const std::int32_t cell_face = bucketed[i];
        const auto k = sortedFace(cells[cell_face >> 2], cell_face & 3);
        bucket.push_back({(static_cast<std::uint64_t>(k[1]) << 32) | static_cast<std::uint32_t>(k[2]), cell_face});
      }
      if (bucket.size() < 2) continue;  // no face to pair (and an empty bucket's data() may be null)
      FaceEntry* begin = bucket.data();
      FaceEntry* end = begin + bucket.size();
      if (end - begin <= 32) {
        insertionSort(begin, end);
      } else {
        std::sort(begin, end, [](const FaceEntry& a, const FaceEntry& b) { return a.key < b.key; });
      }
      for (FaceEntry* run = begin; run < end;) {
        FaceEntry* stop = run + 1;
        while (stop < end && stop->key == run->key) ++stop;
        if (stop - run == 2) {
          const CellId c = run[0].cell_face >> 2;
          const int f = run[0].cell_face & 3;
          const CellId d = run[1].cell_face >> 2;
          const int g = run[1].cell_face & 3;
          mesh.setLink(c, f, d, g);
          mesh.setLink(d, g, c, f);
          ++count.interior;
          // (Cells on the same side of the shared triangle are the mesh's fold faces, which
          // finishLinks finds below.)
          if (cells[c][f] == cells[d][g]) ++count.duplicate;  // counted per shared face, divided by 4 below
        } else if (stop - run > 2) {
          ++count.non_manifold;
        }
        run = stop;
      }
    }
  });
  for (const Counts& count : counts) {
    report.interior_faces += count.interior;
    report.non_manifold_faces += count.non_manifold;
    report.duplicate_cells += count.duplicate;
  }
  bucketed = {};
  bucket_start = {};
  report.duplicate_cells /= 4;

  // Step 3: boundary list in cell order and the fold faces, then the surface checks.
  mesh.finishLinks();
  report.boundary_faces = static_cast<std::int64_t>(mesh.boundaryFaces().size());
  report.overlapping_faces = static_cast<std::int64_t>(mesh.foldFaces().size());
  checkBoundarySurface(mesh, report);
#ifdef PVR_HEAVY_ASSERTIONS
  if (const std::string problem = checkFaceAdjacency(mesh); !problem.empty()) {
    throw std::logic_error("buildFaceAdjacency produced an inconsistent table: " + problem);
  }
#endif
  return report;
}

void buildFaceAdjacencySimple(TetMesh& mesh) {
  std::map<std::array<NodeId, 3>, std::vector<CellFace>> faces;
  for (CellId c = 0; c < mesh.numCells(); ++c) {
    for (int f = 0; f < 4; ++f) faces[sortedFace(mesh.cellNodes(c), f)].push_back({c, static_cast<FaceId>(f)});
  }
  std::vector<std::array<CellId, 4>> neighbors(static_cast<size_t>(mesh.numCells()), {kNoCell, kNoCell, kNoCell, kNoCell});
  std::vector<std::array<FaceId, 4>> neighbor_faces(static_cast<size_t>(mesh.numCells()), {kNoFace, kNoFace, kNoFace, kNoFace});
  for (const auto& [key, users] : faces) {
    if (users.size() != 2) continue;
    neighbors[users[0].cell][users[0].face] = users[1].cell;
    neighbor_faces[users[0].cell][users[0].face] = users[1].face;
    neighbors[users[1].cell][users[1].face] = users[0].cell;
    neighbor_faces[users[1].cell][users[1].face] = users[0].face;
  }
  std::vector<CellFace> boundary = collectBoundary(neighbors);
  mesh.setAdjacency(std::move(neighbors), std::move(neighbor_faces), std::move(boundary));
}

std::string checkFaceAdjacency(const TetMesh& mesh) {
  if (!mesh.hasAdjacency()) return mesh.numCells() == 0 ? "" : "mesh has no face adjacency";
  std::ostringstream problem;
  std::int64_t without_neighbor = 0;
  for (CellId c = 0; c < mesh.numCells(); ++c) {
    for (int f = 0; f < 4; ++f) {
      const CellId d = mesh.neighbor(c, f);
      const int g = mesh.neighborFace(c, f);
      if (d == kNoCell) {
        ++without_neighbor;
        continue;
      }
      if (d < 0 || d >= mesh.numCells() || g < 0 || g > 3) {
        problem << "cell " << c << " face " << f << ": neighbour " << d << " face " << g << " out of range";
        return problem.str();
      }
      if (mesh.neighbor(d, g) != c || mesh.neighborFace(d, g) != f) {
        problem << "cell " << c << " face " << f << " -> cell " << d << " face " << g << ", which points to cell "
                << mesh.neighbor(d, g) << " face " << int(mesh.neighborFace(d, g));
        return problem.str();
      }
      if (sortedFace(mesh.cellNodes(c), f) != sortedFace(mesh.cellNodes(d), g)) {
        problem << "cell " << c << " face " << f << " and cell " << d << " face " << g << " have different nodes";
        return problem.str();
      }
    }
  }
  const auto boundary = mesh.boundaryFaces();
  if (static_cast<std::int64_t>(boundary.size()) != without_neighbor) {
    problem << boundary.size() << " boundary faces listed, " << without_neighbor << " faces without neighbour";
    return problem.str();
  }
  for (const CellFace& b : boundary) {
    if (b.cell < 0 || b.cell >= mesh.numCells() || b.face < 0 || b.face > 3 || mesh.neighbor(b.cell, b.face) != kNoCell) {
      problem << "boundary face (" << b.cell << ", " << int(b.face) << ") has a neighbour or is out of range";
      return problem.str();
    }
  }
  return {};
}

std::string MeshReport::summary() const {
  std::ostringstream s;
  s << cells << " cells, " << interior_faces << " interior faces, " << boundary_faces << " boundary faces";
  auto add = [&](std::int64_t n, const char* what) {
    if (n != 0) s << "; " << n << ' ' << what;
  };
  add(skipped_cells, "non-volume cells skipped");
  add(linearized_cells, "quadratic cells linearised");
  add(dropped_degenerate_tets, "degenerate tets dropped");
  add(unused_nodes, "unused nodes");
  add(flipped_cells, "cells reoriented");
  add(zero_volume_cells, "zero-volume cells");
  add(non_manifold_faces, "non-manifold faces");
  add(duplicate_cells, "duplicate cells");
  add(overlapping_faces, "overlapping faces");
  add(unpaired_boundary_edges, "unpaired boundary edges");
  add(folded_boundary_edges, "folded boundary edges");
  return s.str();
}

}  // namespace pvr
