// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// .vtu reader: a hand-written ASCII fixture, every binary flavour (inline base64, appended raw
// and base64, UInt32/UInt64 headers, zlib in several blocks, big-endian) written by the test, and
// one fixture per malformed input.
#include <lz4.h>
#include <lzma.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "renderer/camera.h"
#include "renderer/generators.h"
#include "renderer/mesh/mesh_io.h"
#include "renderer/mesh/vtk_binary.h"
#include "renderer/mesh/vtu_reader.h"
#include "renderer/mesh/vtu_writer.h"
#include "renderer/render.h"
#include "renderer/transfer_function.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

using test::fixture;

using test::meshErrorOf;

struct VtuOptions {
  std::string format = "ascii";  // ascii, binary, appended
  std::string encoding = "raw";  // appended data: raw or base64
  bool uint64_header = false;
  std::string compressor;  // "", "zlib", "lz4" or "lzma"
  size_t block_size = 64;  // small, so arrays span several compressed blocks
  bool big_endian = false;
};

struct Array {
  std::string name;
  std::string type;  // Float32, Float64, Int32, Int64, UInt8
  int components = 1;
  std::vector<double> values;
};

std::string typedBytes(const Array& a, bool big) {
  test::Bytes b{{}, big};
  for (double v : a.values) {
    if (a.type == "Float32") b.put<float>(static_cast<float>(v));
    else if (a.type == "Float64") b.put<double>(v);
    else if (a.type == "Int32") b.put<std::int32_t>(static_cast<std::int32_t>(v));
    else if (a.type == "Int64") b.put<std::int64_t>(static_cast<std::int64_t>(v));
    else b.put<std::uint8_t>(static_cast<std::uint8_t>(v));
  }
  return b.data;
}

// Header + data as VTK writes them; `two_streams` base64-encodes header and data separately.
// One block as VTK's compressor of that name writes it: a zlib stream, a raw LZ4 block, an .xz
// stream with a CRC32 check.
std::string compressBlock(const std::string& chunk, const std::string& compressor) {
  std::string out;
  if (compressor == "zlib") {
    uLongf size = compressBound(static_cast<uLong>(chunk.size()));
    out.resize(size);
    compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(chunk.data()), static_cast<uLong>(chunk.size()), 6);
    out.resize(size);
  } else if (compressor == "lz4") {
    out.resize(static_cast<size_t>(LZ4_compressBound(static_cast<int>(chunk.size()))));
    out.resize(static_cast<size_t>(LZ4_compress_default(chunk.data(), out.data(), static_cast<int>(chunk.size()), static_cast<int>(out.size()))));
  } else {
    out.resize(chunk.size() + chunk.size() / 4 + 128);
    size_t used = 0;
    REQUIRE(lzma_easy_buffer_encode(5, LZMA_CHECK_CRC32, nullptr, reinterpret_cast<const std::uint8_t*>(chunk.data()), chunk.size(),
                                    reinterpret_cast<std::uint8_t*>(out.data()), &used, out.size()) == LZMA_OK);
    out.resize(used);
  }
  return out;
}

const char* compressorName(const std::string& compressor) {
  return compressor == "zlib" ? "vtkZLibDataCompressor" : compressor == "lz4" ? "vtkLZ4DataCompressor" : "vtkLZMADataCompressor";
}

std::string encodedArray(const Array& a, const VtuOptions& o, bool base64) {
  const std::string data = typedBytes(a, o.big_endian);
  test::Bytes header{{}, o.big_endian};
  auto put = [&](std::uint64_t v) {
    if (o.uint64_header) header.put<std::uint64_t>(v);
    else header.put<std::uint32_t>(static_cast<std::uint32_t>(v));
  };
  std::string body;
  if (o.compressor.empty()) {
    put(data.size());
    return base64 ? io::encodeBase64(header.data + data) : header.data + data;
  }
  const size_t blocks = (data.size() + o.block_size - 1) / o.block_size;
  std::vector<std::string> compressed;
  for (size_t b = 0; b < blocks; ++b) {
    const std::string chunk = data.substr(b * o.block_size, o.block_size);
    compressed.push_back(compressBlock(chunk, o.compressor));
  }
  put(blocks);
  put(o.block_size);
  put(data.size() % o.block_size);
  for (const auto& c : compressed) put(c.size());
  for (const auto& c : compressed) body += c;
  return base64 ? io::encodeBase64(header.data) + io::encodeBase64(body) : header.data + body;
}

std::vector<Array> pointArrays() {
  std::vector<double> stress, vel, ids;
  for (int n = 0; n < 11; ++n) {
    stress.push_back(100.0 + n);
    vel.insert(vel.end(), {3.0 * n, 4.0 * n, 0.5});
    ids.push_back(n);
  }
  return {{"Nodal Stress", "Float64", 1, stress}, {"VEL", "Float32", 3, vel}, {"id&lt;1&gt;", "Int32", 1, ids}};
}

// The hex + wedge roof + pyramid + quad mesh of hex_wedge_pyramid_v51_ascii.vtk as a .vtu.
std::string makeVtu(const VtuOptions& o) {
  const Array points{"Points", "Float32", 3, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 0, 0.5, 1.5, 1, 0.5, 1.5, 1.5, 0.5, 0.5}};
  const Array conn{"connectivity", "Int64", 1, {0, 1, 2, 3, 4, 5, 6, 7, 4, 7, 8, 5, 6, 9, 1, 2, 6, 5, 10, 0, 1, 2, 3}};
  const Array offsets{"offsets", "Int64", 1, {8, 14, 19, 23}};
  const Array types{"types", "UInt8", 1, {12, 13, 14, 9}};
  const Array eqps{"EQPS", "Float64", 1, {0.1, 0.2, 0.3, 0.4}};
  std::string appended;
  auto element = [&](const Array& a) {
    std::string s = "<DataArray type=\"" + a.type + "\" Name=\"" + a.name + "\" NumberOfComponents=\"" + std::to_string(a.components) +
                    "\" format=\"" + o.format + "\"";
    if (o.format == "appended") {
      s += " offset=\"" + std::to_string(appended.size()) + "\"/>\n";
      appended += encodedArray(a, o, o.encoding == "base64");
      return s;
    }
    s += ">\n<InformationKey name=\"RANGE\" location=\"vtkDataArray\" length=\"1\"><Value index=\"0\">7</Value></InformationKey>\n";
    if (o.format == "ascii") {
      for (double v : a.values) {
        char number[32];
        std::snprintf(number, sizeof number, "%.17g ", v);
        s += number;
      }
    } else {
      s += encodedArray(a, o, true);
    }
    return s + "\n</DataArray>\n";
  };
  std::string x = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"" +
                  std::string(o.big_endian ? "BigEndian" : "LittleEndian") + "\" header_type=\"" + (o.uint64_header ? "UInt64" : "UInt32") + "\"" +
                  (o.compressor.empty() ? "" : " compressor=\"" + std::string(compressorName(o.compressor)) + "\"") +
                  ">\n<UnstructuredGrid>\n";
  x += "<FieldData><Array type=\"String\" Name=\"Title\" NumberOfTuples=\"1\" format=\"ascii\">116 0</Array>"
       "<DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">0.5</DataArray></FieldData>\n";
  x += "<Piece NumberOfPoints=\"11\" NumberOfCells=\"4\">\n<PointData>\n";
  for (const Array& a : pointArrays()) x += element(a);
  // One element per statement: the appended data must come in this order.
  x += "</PointData>\n<CellData>\n";
  x += element(eqps);
  x += "</CellData>\n<Points>\n";
  x += element(points);
  x += "</Points>\n<Cells>\n";
  x += element(conn);
  x += element(offsets);
  x += element(types);
  x += "</Cells>\n</Piece>\n</UnstructuredGrid>\n";
  if (o.format == "appended") x += "<AppendedData encoding=\"" + o.encoding + "\">\n   _" + appended + "\n</AppendedData>\n";
  return x + "</VTKFile>\n";
}

void checkMixedMesh(const TetMesh& m, const MeshReport& report) {
  CHECK(m.numNodes() == 11);
  CHECK(report.skipped_cells == 1);
  CHECK(report.conforming());
  CHECK(report.boundary_faces == 18);
  CHECK(test::totalVolume(m) == doctest::Approx(1.0 + 0.25 + 1.0 / 6.0));
  CHECK(m.scalarName() == "Nodal Stress");
  CHECK(m.value(4) == 104.0);
  CHECK(m.position(10) == Vec3{1.5, 0.5, 0.5});
}

}  // namespace

TEST_CASE("A hand-written ASCII .vtu loads while skipping child elements and lower-dimensional cells") {
  MeshReport report;
  const TetMesh m = readMesh({fixture("two_tets_ascii.vtu"), "", ""}, &report);
  CHECK(m.numNodes() == 5);
  CHECK(m.numCells() == 2);
  CHECK(report.skipped_cells == 1);
  CHECK(report.interior_faces == 1);
  CHECK(m.scalarName() == "temperature");  // the active Scalars, not the first array
  CHECK(m.value(2) == 12.0);
  CHECK(readVtu(fixture("two_tets_ascii.vtu"), "velocity").value(3) == doctest::Approx(5.0));
  CHECK(readVtu(fixture("two_tets_ascii.vtu"), "velocity:1").value(1) == 2.0);
}

TEST_CASE("Every .vtu encoding reads the same mesh") {
  test::TempDir dir;
  std::vector<VtuOptions> variants;
  for (bool u64 : {false, true}) {
    for (const char* compressor : {"", "zlib", "lz4", "lzma"}) {
      for (const char* fmt : {"binary", "appended"}) {
        for (const char* enc : {"raw", "base64"}) {
          if (std::string(fmt) == "binary" && std::string(enc) == "base64") continue;  // inline is always base64
          VtuOptions o;
          o.format = fmt;
          o.encoding = enc;
          o.uint64_header = u64;
          o.compressor = compressor;
          variants.push_back(o);
        }
      }
    }
  }
  variants.push_back({});  // ascii
  VtuOptions big;
  big.format = "appended";
  big.big_endian = true;
  big.compressor = "zlib";
  variants.push_back(big);
  big.compressor = "lzma";
  variants.push_back(big);
  for (const VtuOptions& o : variants) {
    CAPTURE(o.format);
    CAPTURE(o.encoding);
    CAPTURE(o.uint64_header);
    CAPTURE(o.compressor);
    CAPTURE(o.big_endian);
    const auto path = dir.file("mixed.vtu");
    test::writeFile(path, makeVtu(o));
    MeshReport report;
    const TetMesh m = readVtu(path, {}, &report);
    checkMixedMesh(m, report);
    CHECK(readVtu(path, "VEL").value(2) == doctest::Approx(std::sqrt(100.25)));
    CHECK(readVtu(path, "VEL:2").value(7) == 0.5);
    CHECK(readVtu(path, "id<1>").value(9) == 9.0);
  }
}

TEST_CASE("A missing .vtu array is an error that lists point and cell arrays") {
  test::TempDir dir;
  const auto path = dir.file("mixed.vtu");
  test::writeFile(path, makeVtu({}));
  const MeshError e = meshErrorOf([&] { readVtu(path, "EQPX"); });
  const std::string what = e.what();
  CHECK(e.field() == "point data");
  CHECK(what.find("'Nodal Stress', 'VEL' (3 components") != std::string::npos);
  CHECK(what.find("cell arrays (--cell-data constant|to-points): 'EQPS'") != std::string::npos);
}

TEST_CASE("A .vtu cell array renders constant over the tetrahedra of each cell, or averaged to the points") {
  test::TempDir dir;
  const auto path = dir.file("mixed.vtu");
  test::writeFile(path, makeVtu({}));
  // EQPS: hexahedron 0.1, wedge 0.2, pyramid 0.3, quad 0.4 (skipped, no volume).
  const TetMesh m = readVtu(path, "EQPS");
  REQUIRE(m.cellValues().size() == static_cast<size_t>(m.numCells()));
  double volume[3] = {0, 0, 0};
  for (CellId c = 0; c < m.numCells(); ++c) {
    const double v = m.cellValues()[c];
    REQUIRE((v == 0.1 || v == 0.2 || v == 0.3));
    volume[v == 0.1 ? 0 : v == 0.2 ? 1 : 2] += m.signedVolume(c);
  }
  CHECK(volume[0] == doctest::Approx(1.0));
  CHECK(volume[1] == doctest::Approx(0.25));
  CHECK(volume[2] == doctest::Approx(1.0 / 6.0));
  CHECK(m.valueRange().min == 0.1);
  CHECK(m.valueRange().max == 0.3);
  const TetMesh a = readVtu(path, "EQPS", nullptr, CellData::kToPoints);
  CHECK(a.cellValues().empty());
  CHECK(a.value(0) == doctest::Approx(0.25));        // hexahedron and quad
  CHECK(a.value(5) == doctest::Approx(0.2));         // hexahedron, wedge and pyramid
  CHECK(a.value(8) == doctest::Approx(0.2));         // the wedge's roof only
  CHECK(a.value(10) == doctest::Approx(0.3));        // the pyramid's apex only
  CHECK(a.scalarName() == "EQPS");
}

TEST_CASE("Corrupt binary .vtu data gives a MeshError naming the array") {
  test::TempDir dir;
  const auto path = dir.file("bad.vtu");
  VtuOptions o;
  o.format = "appended";
  o.compressor = "zlib";
  std::string text = makeVtu(o);

  SUBCASE("a damaged compressed block, for each compressor") {
    for (const char* compressor : {"zlib", "lz4", "lzma"}) {
      CAPTURE(compressor);
      VtuOptions c = o;
      c.compressor = compressor;
      std::string t = makeVtu(c);
      const size_t tail = t.find("\n</AppendedData>");
      // Flip bytes inside the last array's last block (types, the last one appended).
      t[tail - 3] = static_cast<char>(t[tail - 3] ^ 0x5a);
      t[tail - 4] = static_cast<char>(t[tail - 4] ^ 0x5a);
      test::writeFile(path, t);
      const MeshError e = meshErrorOf([&] { readVtu(path); });
      if (std::string(compressor) == "lz4") {
        // LZ4 blocks carry no checksum: a flipped literal may decode to wrong cell types.
        CHECK((e.field() == "DataArray 'types'" || e.field() == "Cells types"));
      } else {
        CHECK(e.field() == "DataArray 'types'");
        CHECK(std::string(e.what()).find("does not decompress") != std::string::npos);
      }
    }
  }
  SUBCASE("an unknown compressor is named") {
    std::string t = text;
    t.replace(t.find("vtkZLibDataCompressor"), 21, "vtkZstdDataCompressor");
    test::writeFile(path, t);
    const MeshError e = meshErrorOf([&] { readVtu(path); });
    CHECK(e.field() == "VTKFile");
    CHECK(std::string(e.what()).find("'vtkZstdDataCompressor' is not supported") != std::string::npos);
  }
  SUBCASE("a damaged zlib block") {
    const size_t base = text.find('_', text.find("<AppendedData")) + 1;
    const size_t tail = text.find("\n</AppendedData>");
    // Flip bytes in the last array's compressed data (types, the last one appended).
    text[tail - 3] = static_cast<char>(text[tail - 3] ^ 0x5a);
    text[tail - 4] = static_cast<char>(text[tail - 4] ^ 0x5a);
    CHECK(base < tail);
    test::writeFile(path, text);
    const MeshError e = meshErrorOf([&] { readVtu(path); });
    CHECK(e.field() == "DataArray 'types'");
    CHECK(e.file() == path.string());
  }
  SUBCASE("appended data cut short") {
    test::writeFile(path, text.substr(0, text.find('_', text.find("<AppendedData")) + 40));
    const MeshError e = meshErrorOf([&] { readVtu(path); });
    CHECK(e.field().find("DataArray") == 0);
  }
  SUBCASE("an offset past the end of the file") {
    const size_t at = text.find("offset=\"", text.find("Name=\"Points\"")) + 8;
    text.replace(at, text.find('"', at) - at, "999999");
    test::writeFile(path, text);
    const MeshError e = meshErrorOf([&] { readVtu(path); });
    CHECK(e.field() == "DataArray 'Points'");
    CHECK(std::string(e.what()).find("past the end") != std::string::npos);
  }
  SUBCASE("a base64 character that is not base64") {
    VtuOptions inline_binary;
    inline_binary.format = "binary";
    std::string t = makeVtu(inline_binary);
    const size_t at = t.find("</InformationKey>", t.find("Name=\"Points\"")) + 20;
    t[at] = '*';
    test::writeFile(path, t);
    const MeshError e = meshErrorOf([&] { readVtu(path); });
    CHECK(e.field() == "DataArray 'Points'");
    CHECK(std::string(e.what()).find("invalid base64") != std::string::npos);
  }
}

TEST_CASE("Each malformed .vtu fixture gives a MeshError naming the file and field") {
  struct Case {
    std::string file;
    const char* field;
    const char* says;
  };
  const Case cases[] = {
      {"vtu_unterminated_tag.vtu", "XML", "bad character in tag <Points>"},
      {"vtu_polydata_type.vtu", "VTKFile", "only UnstructuredGrid"},
      {"vtu_offsets_too_few.vtu", "DataArray 'offsets'", "holds 2 values, expected 3"},
      {"vtu_connectivity_too_short.vtu", "DataArray 'connectivity'", "holds 10 values, expected 11"},
      {"vtu_nan_point.vtu", "Points", "point 3 is"},
      {"vtu_missing_points.vtu", "Points", "missing"},
      {"vtu_node_id_out_of_range.vtu", "Cells", "refers to node 5, but there are 5 points"},
      {"vtu_unknown_cell_type.vtu", "Cells types", "unknown cell type id 99"},
      {"vtu_bad_number.vtu", "DataArray 'temperature'", "found 'twelve'"},
      {"vtu_unsupported_compressor.vtu", "VTKFile", "vtkZstdDataCompressor"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.file);
    const auto path = test::testDataDir() / c.file;
    const MeshError e = meshErrorOf([&] { readMesh({path, "", ""}); });
    CHECK(e.file() == path.string());
    CHECK(e.field() == c.field);
    CHECK(std::string(e.what()).find(c.says) != std::string::npos);
    CHECK(std::string(e.what()).find(c.file) != std::string::npos);
  }
}

TEST_CASE("Base64 decoding accepts padding between separately encoded streams") {
  const std::string a = "header";  // 6 bytes: no padding
  const std::string b = "da";      // 2 bytes: one '='
  const std::string c = "tablock";
  const std::string text = io::encodeBase64(b) + "\n  " + io::encodeBase64(a) + io::encodeBase64(c);
  io::Base64Source source(text, 0);
  std::string out;
  REQUIRE(source.read(b.size() + a.size() + c.size(), out));
  CHECK(out == b + a + c);
  std::string more;
  CHECK_FALSE(source.read(1, more));
}

TEST_CASE("A compressed block that claims more than it holds fails before the claim is allocated") {
  // One block of 2^30 bytes from 16 bytes of data: the array header agrees (expected_bytes), the
  // block cannot. LZ4 refuses the ratio outright; zlib refuses it too; LZMA starts decoding into a
  // small buffer and fails on the data.
  test::Bytes header{{}, false};
  const std::uint64_t claim = std::uint64_t{1} << 30;
  for (std::uint64_t v : {std::uint64_t{1}, claim, claim, std::uint64_t{16}}) header.put<std::uint32_t>(static_cast<std::uint32_t>(v));
  const std::string bytes = header.data + std::string(16, '\x5a');
  for (io::Compressor c : {io::Compressor::kZlib, io::Compressor::kLz4, io::Compressor::kLzma}) {
    CAPTURE(static_cast<int>(c));
    io::RawSource source(bytes, 0);
    io::BlockHeader h;
    h.compressor = c;
    CHECK_THROWS_AS(io::readArrayPayload(source, h, claim), std::runtime_error);
  }
}

TEST_CASE("A binary .vtu cut at any byte gives a MeshError and never a crash") {
  test::TempDir dir;
  const auto p = dir.file("cut.vtu");
  VtuOptions appended;
  appended.format = "appended";
  appended.compressor = "zlib";
  VtuOptions lz4 = appended, lzma = appended;
  lz4.compressor = "lz4";
  lzma.compressor = "lzma";
  VtuOptions inline_binary;
  inline_binary.format = "binary";
  inline_binary.uint64_header = true;
  for (const VtuOptions& o : {appended, lz4, lzma, inline_binary}) {
    CAPTURE(o.compressor);
    const std::string full = makeVtu(o);
    // Everything before the end of the last array's data must be there.
    const size_t needed = o.format == "appended" ? full.find("\n</AppendedData>") : full.rfind("</DataArray>");
    for (size_t n = 0; n < needed; n += (n < 2000 ? 1 : 7)) {
      CAPTURE(n);
      test::writeFile(p, full.substr(0, n));
      CHECK_THROWS_AS(readVtu(p), MeshError);
    }
  }
}

// ---- .pvtu ----

namespace {

// An ASCII .vtu of the given cells of `mesh`, with only the points they use (numbered in
// increasing global order, as a parallel writer gives each piece its own points), the node scalar
// "s", a cell array "c" (the global cell id) and vtkGhostType (1 on the cells listed in `ghosts`).
void writePiece(const std::filesystem::path& path, const TetMesh& mesh, const std::vector<CellId>& cells,
                const std::vector<CellId>& ghosts = {}) {
  std::vector<NodeId> local(static_cast<size_t>(mesh.numNodes()), -1);
  std::vector<NodeId> used;
  for (CellId c : cells)
    for (NodeId n : mesh.cellNodes(c)) local[n] = 0;
  for (NodeId n = 0; n < mesh.numNodes(); ++n)
    if (local[n] == 0) {
      local[n] = static_cast<NodeId>(used.size());
      used.push_back(n);
    }
  auto numbers = [](auto&& values) {
    std::string s;
    char buffer[40];
    for (double v : values) {
      std::snprintf(buffer, sizeof buffer, "%.17g ", v);
      s += buffer;
    }
    return s;
  };
  std::vector<double> xyz, scalar, ids, ghost, connectivity, offsets, types;
  for (NodeId n : used) {
    const Vec3& p = mesh.position(n);
    xyz.insert(xyz.end(), {p.x, p.y, p.z});
    scalar.push_back(mesh.value(n));
  }
  for (CellId c : cells) {
    for (NodeId n : mesh.cellNodes(c)) connectivity.push_back(local[n]);
    offsets.push_back(static_cast<double>(connectivity.size()));
    types.push_back(10);
    ids.push_back(c);
    ghost.push_back(std::find(ghosts.begin(), ghosts.end(), c) != ghosts.end() ? 1 : 0);
  }
  std::string x = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n<UnstructuredGrid>\n";
  x += "<Piece NumberOfPoints=\"" + std::to_string(used.size()) + "\" NumberOfCells=\"" + std::to_string(cells.size()) + "\">\n";
  x += "<PointData Scalars=\"s\"><DataArray type=\"Float64\" Name=\"s\" format=\"ascii\">" + numbers(scalar) + "</DataArray></PointData>\n";
  x += "<CellData><DataArray type=\"Float64\" Name=\"c\" format=\"ascii\">" + numbers(ids) + "</DataArray>\n";
  x += "<DataArray type=\"UInt8\" Name=\"vtkGhostType\" format=\"ascii\">" + numbers(ghost) + "</DataArray></CellData>\n";
  x += "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" + numbers(xyz) + "</DataArray></Points>\n";
  x += "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" + numbers(connectivity) + "</DataArray>\n";
  x += "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">" + numbers(offsets) + "</DataArray>\n";
  x += "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">" + numbers(types) + "</DataArray></Cells>\n";
  x += "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  test::writeFile(path, x);
}

void writePvtu(const std::filesystem::path& path, const std::vector<std::string>& sources) {
  std::string x = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\">\n<PUnstructuredGrid GhostLevel=\"1\">\n";
  x += "<PPointData Scalars=\"s\"><PDataArray type=\"Float64\" Name=\"s\"/></PPointData>\n";
  x += "<PPoints><PDataArray type=\"Float64\" NumberOfComponents=\"3\"/></PPoints>\n";
  for (const std::string& s : sources) x += "<Piece Source=\"" + s + "\"/>\n";
  x += "</PUnstructuredGrid>\n</VTKFile>\n";
  test::writeFile(path, x);
}

}  // namespace

TEST_CASE("A .pvtu reads as the one mesh its pieces were cut from: shared points merged, ghost cells left out") {
  test::TempDir dir;
  BoxMeshOptions o;
  o.nx = 3, o.ny = 2, o.nz = 2;
  o.scalar = [](const Vec3& p) { return p.x + 0.5 * p.y * p.z; };
  const TetMesh box = makeBoxMesh(o);
  const CellId half = box.numCells() / 2;
  std::vector<CellId> first, second;
  for (CellId c = 0; c < box.numCells(); ++c) (c < half ? first : second).push_back(c);
  // The second piece also carries a ghost copy of the first piece's last cells.
  std::vector<CellId> second_with_ghosts = second, ghosts = {half - 1, half - 2};
  second_with_ghosts.insert(second_with_ghosts.begin(), ghosts.begin(), ghosts.end());
  std::filesystem::create_directories(dir.file("box"));
  writePiece(dir.file("box/box_0.vtu"), box, first);
  writePiece(dir.file("box/box_1.vtu"), box, second_with_ghosts, ghosts);
  writePvtu(dir.file("box.pvtu"), {"box/box_0.vtu", "box/box_1.vtu"});

  MeshReport report;
  const TetMesh m = readMesh({dir.file("box.pvtu"), "", ""}, &report);
  CHECK(m.numCells() == box.numCells());
  CHECK(m.numNodes() == box.numNodes());
  CHECK(report.conforming());
  CHECK(report.boundary_faces == static_cast<std::int64_t>(box.boundaryFaces().size()));
  CHECK(test::totalVolume(m) == doctest::Approx(test::totalVolume(box)));
  CHECK(m.scalarName() == "s");
  CHECK(m.valueRange().min == box.valueRange().min);
  CHECK(m.valueRange().max == box.valueRange().max);
  // The same image as the mesh it was cut from.
  const Camera camera = Camera::fitted(box.bounds(), 32, 32, {30, 20, 1.0});
  RenderOptions ro;
  ro.integrator = IntegratorSpec::parse("exact");
  const TransferFunction tf = TransferFunction::load("default");
  const RenderResult a = render(box, camera, tf, ro, PixelSet::fullFrame(32, 32));
  const RenderResult b = render(m, camera, tf, ro, PixelSet::fullFrame(32, 32));
  double worst = 0.0;
  for (size_t i = 0; i < a.image.data().size(); ++i) worst = std::max(worst, std::abs(double(a.image.data()[i]) - b.image.data()[i]));
  CHECK(worst < 1e-6);
  // A cell array across the pieces: every cell once, with its own value.
  const TetMesh cells = readMesh({dir.file("box.pvtu"), "", "c"});
  REQUIRE(cells.cellValues().size() == static_cast<size_t>(box.numCells()));
  std::vector<double> seen(cells.cellValues().begin(), cells.cellValues().end());
  std::sort(seen.begin(), seen.end());
  for (CellId c = 0; c < box.numCells(); ++c) CHECK(seen[c] == c);
}

TEST_CASE("A .pvtu whose pieces are missing, disagree or are not pieces gives a MeshError naming the file") {
  test::TempDir dir;
  const TetMesh box = makeBoxMesh({});
  std::vector<CellId> all;
  for (CellId c = 0; c < box.numCells(); ++c) all.push_back(c);
  writePiece(dir.file("a.vtu"), box, all);
  SUBCASE("a missing piece") {
    writePvtu(dir.file("m.pvtu"), {"a.vtu", "gone.vtu"});
    const MeshError e = meshErrorOf([&] { readMesh({dir.file("m.pvtu"), "", ""}); });
    CHECK(std::string(e.what()).find("gone.vtu") != std::string::npos);
  }
  SUBCASE("no pieces") {
    writePvtu(dir.file("m.pvtu"), {});
    const MeshError e = meshErrorOf([&] { readMesh({dir.file("m.pvtu"), "", ""}); });
    CHECK(e.field() == "Piece");
  }
  SUBCASE("pieces that render different arrays") {
    // The second piece has no point array 's': its default is the cell array.
    std::string text;
    {
      std::ifstream in(dir.file("a.vtu"));
      text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const size_t at = text.find("<PointData");
    text.erase(at, text.find("</PointData>") + 12 - at);
    test::writeFile(dir.file("b.vtu"), text);
    writePvtu(dir.file("m.pvtu"), {"a.vtu", "b.vtu"});
    const MeshError e = meshErrorOf([&] { readMesh({dir.file("m.pvtu"), "", ""}); });
    CHECK(e.field() == "Piece");
    CHECK(std::string(e.what()).find("cell array 'c', the first piece point array 's'") != std::string::npos);
  }
  SUBCASE("a .vtu given as a .pvtu") {
    std::filesystem::copy_file(dir.file("a.vtu"), dir.file("x.pvtu"));
    const MeshError e = meshErrorOf([&] { readMesh({dir.file("x.pvtu"), "", ""}); });
    CHECK(e.field() == "VTKFile");
  }
}

TEST_CASE("A written .vtu reads back as the same mesh, with its cell arrays as cell data") {
  BoxMeshOptions box;
  box.nx = 3;
  box.ny = 2;
  box.nz = 2;
  box.lo = {-1.5, 0.25, 1e-3};
  box.scalar = [](const Vec3& p) { return std::sin(p.x) + p.y * p.z; };
  box.scalar_name = "pressure";
  const TetMesh mesh = makeBoxMesh(box);
  std::vector<double> ids(static_cast<size_t>(mesh.numCells()));
  for (size_t c = 0; c < ids.size(); ++c) ids[c] = static_cast<double>(c % 7);
  const CellArray arrays[] = {{"cluster", ids}};
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "pvr_vtu_writer_test.vtu";
  writeVtu(path, mesh, arrays);

  MeshSource source;
  source.path = path;
  const TetMesh back = readMesh(source);
  REQUIRE(back.numNodes() == mesh.numNodes());
  REQUIRE(back.numCells() == mesh.numCells());
  CHECK(back.scalarName() == "pressure");
  for (NodeId n = 0; n < mesh.numNodes(); ++n) {
    CHECK(back.position(n).x == mesh.position(n).x);
    CHECK(back.position(n).y == mesh.position(n).y);
    CHECK(back.position(n).z == mesh.position(n).z);
    CHECK(back.value(n) == mesh.value(n));
  }
  for (CellId c = 0; c < mesh.numCells(); ++c) {
    auto a = mesh.cellNodes(c), b = back.cellNodes(c);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    CHECK(a == b);
  }
  source.scalar = "cluster";
  const TetMesh by_cluster = readMesh(source);
  REQUIRE(by_cluster.cellValues().size() == ids.size());
  CHECK(std::equal(ids.begin(), ids.end(), by_cluster.cellValues().begin()));

  // Cell data rendered constant keeps its cell array under the scalar's name.
  TetMesh cells = makeBoxMesh(box);
  std::vector<double> per_cell(static_cast<size_t>(cells.numCells()));
  for (size_t c = 0; c < per_cell.size(); ++c) per_cell[c] = 0.5 * static_cast<double>(c);
  cells.setCellValues(per_cell);
  writeVtu(path, cells);
  const std::string text = test::readText(path);
  CHECK(text.find("<CellData>\n        <DataArray type=\"Float64\" Name=\"pressure\"") != std::string::npos);

  const CellArray wrong[] = {{"short", {1.0, 2.0}}};
  CHECK_THROWS_AS(writeVtu(path, mesh, wrong), OutputError);
  CHECK_THROWS_AS(writeVtu("/nonexistent/dir/mesh.vtu", mesh), OutputError);
  std::filesystem::remove(path);
}
