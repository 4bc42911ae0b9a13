// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The hMETIS readers and writers: every shared instance loads with the counts of the README
// table, every malformed fixture in tests/data/ fails with its line number and a message naming
// the defect, and written files read back identical.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "partitioner/generators.h"
#include "partitioner/hmetis_io.h"

namespace fs = std::filesystem;
using namespace hgp;

namespace {

std::string shared(const std::string& name) { return std::string(PVR_SHARED_DIR) + "/hypergraphs/" + name; }
std::string fixture(const std::string& name) { return std::string(PVR_TEST_DATA_DIR) + "/" + name; }

bool haveShared() {
  if (fs::is_directory(std::string(PVR_SHARED_DIR) + "/hypergraphs")) return true;
  MESSAGE("skipped: shared instances not found in " << PVR_SHARED_DIR << "/hypergraphs");
  return false;
}

// A scratch directory removed at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("hmetis_io_test-" + std::to_string(std::random_device{}()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }
};

template <typename Read>
void checkParseError(Read&& read, const std::string& path, std::int64_t line, const std::string& phrase) {
  CAPTURE(path);
  try {
    read();
    FAIL("no ParseError");
  } catch (const ParseError& e) {
    CAPTURE(e.what());
    CHECK(e.file() == path);
    CHECK(e.line() == line);
    CHECK(e.reason().find(phrase) != std::string::npos);
  }
}

std::vector<std::vector<VertexId>> netsOf(const Hypergraph& hg) {
  std::vector<std::vector<VertexId>> nets;
  for (NetId n = 0; n < hg.numNets(); ++n) nets.emplace_back(hg.pins(n).begin(), hg.pins(n).end());
  return nets;
}

std::vector<Weight> toVector(std::span<const Weight> s) { return {s.begin(), s.end()}; }

const std::vector<std::vector<VertexId>> kExampleNets = {{0, 2}, {0, 1, 3, 4}, {3, 4, 6}, {2, 5, 6}};
const std::vector<Weight> kExampleNetWeights = {4, 2, 3, 8};
const std::vector<Weight> kExampleVertexWeights = {5, 8, 2, 3, 4, 9, 8};

}  // namespace

TEST_CASE("Every valid shared instance loads with exactly the counts of the README table") {
  if (!haveShared()) return;
  struct Row {
    const char* file;
    VertexId vertices;
    NetId nets;
    std::int64_t pins;
    int fmt;
    VertexId max_net;
    VertexId isolated;
  };
  const Row rows[] = {
      {"ISPD98_ibm01.hgr", 12752, 14111, 50566, 0, 42, -1},
      {"delaunay_n15.graph.hgr", 32768, 98274, 196548, 0, 2, -1},
      {"test_instance.hgr", 100, 100, 953, 11, 19, -1},
      {"twocenters.hgr", 20, 12, 32, 0, 3, -1},
      {"karate_club.graph.hgr", 34, 78, 156, 0, 2, -1},
      {"unweighted_hypergraph.hgr", 7, 4, 12, 0, 4, -1},
      {"hypergraph_with_edge_weights.hgr", 7, 4, 12, 1, 4, -1},
      {"hypergraph_with_node_weights.hgr", 7, 4, 12, 10, 4, -1},
      {"hypergraph_with_node_and_edge_weights.hgr", 7, 4, 12, 11, 4, -1},
      {"bad_for_ec.hgr", 10, 15, 38, 0, 5, -1},
      {"isolated_hns.hgr", 9, 4, 8, 0, 3, 3},
      {"star_like_structure.hgr", 22, 11, 32, 0, 3, -1},
      {"yaim13_example.hgr", 20, 11, 46, 0, 7, -1},
  };
  for (const Row& row : rows) {
    CAPTURE(row.file);
    const HgrFile file = readHgr(shared(row.file));
    const Hypergraph& hg = file.hypergraph;
    CHECK(file.vertices_in_file == row.vertices);
    CHECK(file.nets_in_file == row.nets);
    CHECK(file.pins_in_file == row.pins);
    CHECK(file.fmt == row.fmt);
    CHECK(hg.numVertices() == row.vertices);
    CHECK(file.stats.duplicate_pins == 0);
    CHECK(hg.numNets() + file.stats.single_pin_nets == row.nets);
    VertexId max_net = 0;
    for (NetId n = 0; n < hg.numNets(); ++n) max_net = std::max(max_net, hg.netSize(n));
    CHECK(max_net == row.max_net);
    if (row.isolated >= 0) {
      VertexId isolated = 0;
      for (VertexId v = 0; v < hg.numVertices(); ++v) isolated += hg.degree(v) == 0;
      CHECK(isolated == row.isolated);
    }
    if (file.stats.single_pin_nets == 0) {
      CHECK(hg.numNets() == row.nets);
      CHECK(hg.numPins() == row.pins);
      CHECK(file.warnings.empty());
    }
  }
}

TEST_CASE("The single-pin net of isolated_hns.hgr is dropped with a warning that says |E| = 3") {
  if (!haveShared()) return;
  const HgrFile file = readHgr(shared("isolated_hns.hgr"));
  CHECK(file.nets_in_file == 4);
  CHECK(file.hypergraph.numNets() == 3);
  CHECK(file.hypergraph.numPins() == 7);
  CHECK(file.stats.single_pin_nets == 1);
  REQUIRE(file.warnings.size() == 1);
  CHECK(file.warnings[0].find("1 single-pin net") != std::string::npos);
  CHECK(file.warnings[0].find("line 4") != std::string::npos);
  CHECK(file.warnings[0].find("|E| = 3") != std::string::npos);
}

TEST_CASE("The small weighted shared files carry the README's net and vertex weights") {
  if (!haveShared()) return;
  const HgrFile unweighted = readHgr(shared("unweighted_hypergraph.hgr"));
  CHECK(netsOf(unweighted.hypergraph) == kExampleNets);
  CHECK(unweighted.hypergraph.totalVertexWeight() == 7);
  CHECK(unweighted.hypergraph.totalNetCost() == 4);

  const HgrFile edges = readHgr(shared("hypergraph_with_edge_weights.hgr"));
  CHECK(netsOf(edges.hypergraph) == kExampleNets);
  CHECK(toVector(edges.hypergraph.netCosts()) == kExampleNetWeights);
  CHECK(edges.hypergraph.totalVertexWeight() == 7);

  const HgrFile nodes = readHgr(shared("hypergraph_with_node_weights.hgr"));
  CHECK(netsOf(nodes.hypergraph) == kExampleNets);
  CHECK(toVector(nodes.hypergraph.vertexWeights()) == kExampleVertexWeights);
  CHECK(nodes.hypergraph.totalVertexWeight() == 39);
  CHECK(nodes.hypergraph.totalNetCost() == 4);

  const HgrFile both = readHgr(shared("hypergraph_with_node_and_edge_weights.hgr"));
  CHECK(netsOf(both.hypergraph) == kExampleNets);
  CHECK(toVector(both.hypergraph.netCosts()) == kExampleNetWeights);
  CHECK(toVector(both.hypergraph.vertexWeights()) == kExampleVertexWeights);

  const HgrFile test_instance = readHgr(shared("test_instance.hgr"));
  CHECK(test_instance.hypergraph.totalVertexWeight() == 100);
  CHECK(test_instance.hypergraph.totalNetCost() == 100);
}

TEST_CASE("The shared corrupted files are rejected at the README's line") {
  if (!haveShared()) return;
  const std::string empty = shared("corrupted_hypergraph_with_empty_hyperedges.hgr");
  checkParseError([&] { readHgr(empty); }, empty, 3, "empty net");
  const std::string pin = shared("corrupted_hypergraph_with_invalid_pin.hgr");
  checkParseError([&] { readHgr(pin); }, pin, 3, "pin 11 > |V| = 2");
}

TEST_CASE("The largest shared instance reads quickly") {
  if (!haveShared()) return;
  const auto start = std::chrono::steady_clock::now();
  const HgrFile file = readHgr(shared("delaunay_n15.graph.hgr"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  MESSAGE("delaunay_n15.graph.hgr read in " << seconds * 1e3 << " ms");
  CHECK(file.hypergraph.numPins() == 196548);
  CHECK(seconds < 1.0);  // ~15 ms in Release; generous for Debug, sanitizers and a loaded machine
}

TEST_CASE("Each malformed fixture fails with its line number and the name of its defect") {
  struct Case {
    const char* file;
    std::int64_t line;
    const char* phrase;
  };
  const Case cases[] = {
      {"pin_zero.hgr", 4, "pin 0 is invalid"},
      {"pin_out_of_range.hgr", 4, "pin 4 > |V| = 3"},
      {"negative_pin.hgr", 2, "pin -2 is invalid"},
      {"non_integer_pin.hgr", 2, "pin '2x' is not an integer"},
      {"pin_overflow.hgr", 2, "pin 99999999999999999999 > |V| = 3"},
      {"empty_net.hgr", 3, "empty net"},
      {"whitespace_only_net.hgr", 3, "empty net"},
      {"net_weight_without_pins.hgr", 3, "empty net"},
      {"bad_header.hgr", 1, "bad header: |V| 'seven' is not an integer"},
      {"header_missing_vertex_count.hgr", 2, "bad header: expected '|E| |V| [fmt]', found 1 number"},
      {"header_negative_count.hgr", 1, "bad header: |E| = -1 is negative"},
      {"header_extra_token.hgr", 1, "bad header: unexpected token '7'"},
      {"header_count_overflow.hgr", 1, "exceeds the supported maximum"},
      {"empty_file.hgr", 0, "the file is empty"},
      {"only_comments.hgr", 0, "no header line"},
      {"unknown_fmt.hgr", 1, "unknown fmt '2'"},
      {"unknown_fmt_non_integer.hgr", 1, "unknown fmt 'x1'"},
      {"negative_vertex_weight.hgr", 4, "negative vertex weight -2"},
      {"negative_net_weight.hgr", 3, "negative net weight -5"},
      {"non_integer_weight.hgr", 4, "vertex weight '2.5' is not an integer"},
      {"non_integer_net_weight.hgr", 2, "net weight 'abc' is not an integer"},
      {"too_few_nets.hgr", 4, "too few net lines"},
      {"too_few_vertex_weights.hgr", 5, "too few vertex weight lines"},
      {"missing_vertex_weight.hgr", 4, "missing weight of vertex 2"},
      {"vertex_weight_extra_token.hgr", 3, "unexpected token '1' after the weight of vertex 1"},
      {"overflow_weight.hgr", 4, "integer overflow"},
      {"overflow_total_vertex_weight.hgr", 4, "total vertex weight overflows"},
      {"overflow_total_net_weight.hgr", 3, "total net weight overflows"},
      {"crlf_pin_out_of_range.hgr", 3, "pin 3 > |V| = 2"},
  };
  for (const Case& c : cases) {
    const std::string path = fixture(c.file);
    REQUIRE_MESSAGE(fs::exists(path), path);
    checkParseError([&] { readHgr(path); }, path, c.line, c.phrase);
  }
}

TEST_CASE("A ParseError reads FILE:LINE: reason, or FILE: reason when no line applies") {
  CHECK(std::string(ParseError("a.hgr", 3, "pin 11 > |V| = 2").what()) == "a.hgr:3: pin 11 > |V| = 2");
  CHECK(std::string(ParseError("a.hgr", 0, "cannot open file").what()) == "a.hgr: cannot open file");
}

TEST_CASE("A missing file or a directory is a ParseError without a line") {
  const std::string missing = fixture("no_such_file.hgr");
  checkParseError([&] { readHgr(missing); }, missing, 0, "cannot open file");
  checkParseError([&] { readFixFile(missing, 7, 4); }, missing, 0, "cannot open file");
  const std::string dir = std::string(PVR_TEST_DATA_DIR);
  checkParseError([&] { readHgr(dir); }, dir, 0, "is a directory");
}

TEST_CASE("CRLF line endings and a missing final newline read like plain files") {
  const HgrFile crlf = readHgr(fixture("crlf_line_endings.hgr"));
  CHECK(crlf.fmt == 11);
  CHECK(netsOf(crlf.hypergraph) == kExampleNets);
  CHECK(toVector(crlf.hypergraph.netCosts()) == kExampleNetWeights);
  CHECK(toVector(crlf.hypergraph.vertexWeights()) == kExampleVertexWeights);
  CHECK(crlf.warnings.empty());

  const HgrFile no_eol = readHgr(fixture("no_final_newline.hgr"));
  CHECK(no_eol.fmt == 10);
  CHECK(netsOf(no_eol.hypergraph) == kExampleNets);
  CHECK(toVector(no_eol.hypergraph.vertexWeights()) == kExampleVertexWeights);
  CHECK(no_eol.warnings.empty());

  if (!haveShared()) return;
  for (const char* name : {"bad_for_ec.hgr", "star_like_structure.hgr"}) {  // both lack a final newline
    CAPTURE(name);
    const HgrFile file = readHgr(shared(name));
    CHECK(file.hypergraph.numNets() == file.nets_in_file);
  }
}

TEST_CASE("Comment lines between nets are skipped but still counted as lines") {
  const HgrFile file = readHgr(fixture("comment_between_nets.hgr"));
  CHECK(netsOf(file.hypergraph) == kExampleNets);
  CHECK(file.warnings.empty());
  TempDir dir;
  const std::string path = dir.write("bad.hgr", "% c\n2 3\n% c\n1 2\n% c\n1 4\n");
  checkParseError([&] { readHgr(path); }, path, 6, "pin 4 > |V| = 3");
}

TEST_CASE("Tabs and trailing blanks separate tokens like spaces") {
  const HgrFile file = readHgr(fixture("tabs_and_trailing_spaces.hgr"));
  CHECK(netsOf(file.hypergraph) == std::vector<std::vector<VertexId>>{{0, 1}, {1, 2}});
}

TEST_CASE("Duplicate pins are removed and counted in a warning") {
  const HgrFile file = readHgr(fixture("duplicate_pins.hgr"));
  CHECK(file.stats.duplicate_pins == 2);
  CHECK(netsOf(file.hypergraph) == std::vector<std::vector<VertexId>>{{0, 1, 2}, {2, 3}});
  CHECK(file.pins_in_file == 7);
  REQUIRE(file.warnings.size() == 1);
  CHECK(file.warnings[0].find("removed 2 duplicate pins (first in the net at line 2)") != std::string::npos);
}

TEST_CASE("Single-pin nets, also those made single by duplicates, are dropped with a warning") {
  const HgrFile file = readHgr(fixture("single_pin_nets.hgr"));
  CHECK(file.nets_in_file == 4);
  CHECK(file.stats.single_pin_nets == 2);
  CHECK(file.stats.duplicate_pins == 1);
  CHECK(netsOf(file.hypergraph) == std::vector<std::vector<VertexId>>{{0, 1}, {2, 3}});
  bool said = false;
  for (const std::string& w : file.warnings)
    said = said || w.find("dropped 2 single-pin nets (first at line 3): |E| = 2 instead of 4") != std::string::npos;
  CHECK(said);
}

TEST_CASE("Content after the last expected line is a warning, not an error") {
  const HgrFile file = readHgr(fixture("trailing_content.hgr"));
  CHECK(file.hypergraph.numNets() == 1);
  REQUIRE(file.warnings.size() == 1);
  CHECK(file.warnings[0].find("ignored 1 line after the last expected line (first at line 4)") != std::string::npos);
}

TEST_CASE("Weight 0 is allowed for vertices and nets") {
  const HgrFile file = readHgr(fixture("zero_weights.hgr"));
  CHECK(toVector(file.hypergraph.netCosts()) == std::vector<Weight>{0, 5});
  CHECK(toVector(file.hypergraph.vertexWeights()) == std::vector<Weight>{0, 3, 0, 3});
  CHECK(file.hypergraph.totalVertexWeight() == 6);
}

TEST_CASE("Every spelling of fmt is read as a decimal number") {
  const HgrFile two_digit = readHgr(fixture("two_digit_fmt.hgr"));
  CHECK(two_digit.fmt == 1);
  CHECK(toVector(two_digit.hypergraph.netCosts()) == std::vector<Weight>{3, 4});

  TempDir dir;
  const struct {
    const char* fmt;
    int value;
    const char* body;
  } spellings[] = {{"", 0, "1 2\n"}, {" 0", 0, "1 2\n"}, {" 00", 0, "1 2\n"}, {" 1", 1, "7 1 2\n"},
                   {" 01", 1, "7 1 2\n"}, {" 10", 10, "1 2\n3\n4\n"}, {" 11", 11, "7 1 2\n3\n4\n"}};
  for (const auto& s : spellings) {
    CAPTURE(s.fmt);
    const HgrFile file = readHgr(dir.write("fmt.hgr", std::string("1 2") + s.fmt + "\n" + s.body));
    CHECK(file.fmt == s.value);
    CHECK(file.hypergraph.netCost(0) == (s.value % 10 ? 7 : 1));
    CHECK(file.hypergraph.vertexWeight(1) == (s.value / 10 ? 4 : 1));
  }
  for (const char* bad : {"2", "12", "100", "-1", "1a", "+1"}) {
    CAPTURE(bad);
    const std::string path = dir.write("bad.hgr", std::string("1 2 ") + bad + "\n1 2\n");
    checkParseError([&] { readHgr(path); }, path, 1, "unknown fmt");
  }
}

TEST_CASE("Written hypergraphs read back identical, in the narrowest fmt") {
  TempDir dir;
  const struct {
    Hypergraph hg;
    int fmt;
  } cases[] = {
      {randomHypergraph(50, 80, 6, 1), 0},
      {randomHypergraph(50, 80, 6, 2, 1, 9), 1},
      {randomHypergraph(50, 80, 6, 3, 9, 1), 10},
      {randomHypergraph(50, 80, 6, 4, 9, 9), 11},
      {Hypergraph(3, {0}, {}), 0},  // no nets at all
  };
  for (const auto& c : cases) {
    CAPTURE(c.fmt);
    const std::string path = dir.file("round_trip.hgr");
    writeHgr(c.hg, path);
    const HgrFile back = readHgr(path);
    CHECK(back.fmt == c.fmt);
    CHECK(back.warnings.empty());
    CHECK(back.hypergraph.numVertices() == c.hg.numVertices());
    CHECK(netsOf(back.hypergraph) == netsOf(c.hg));
    CHECK(toVector(back.hypergraph.netCosts()) == toVector(c.hg.netCosts()));
    CHECK(toVector(back.hypergraph.vertexWeights()) == toVector(c.hg.vertexWeights()));
  }
  // The temporary file was renamed, not left behind.
  CHECK(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()) == 1);
}

TEST_CASE("The shared instances survive a write/read round trip") {
  if (!haveShared()) return;
  TempDir dir;
  for (const char* name : {"ISPD98_ibm01.hgr", "test_instance.hgr", "hypergraph_with_node_and_edge_weights.hgr"}) {
    CAPTURE(name);
    const HgrFile file = readHgr(shared(name));
    writeHgr(file.hypergraph, dir.file(name));
    const HgrFile back = readHgr(dir.file(name));
    CHECK(netsOf(back.hypergraph) == netsOf(file.hypergraph));
    CHECK(toVector(back.hypergraph.netCosts()) == toVector(file.hypergraph.netCosts()));
    CHECK(toVector(back.hypergraph.vertexWeights()) == toVector(file.hypergraph.vertexWeights()));
  }
}

TEST_CASE("Writing into a missing directory is a WriteError") {
  const Hypergraph hg = randomHypergraph(5, 3, 3, 1);
  CHECK_THROWS_AS(writeHgr(hg, fixture("no_such_dir/x.hgr")), WriteError);
  const std::vector<PartId> parts(5, 0);
  CHECK_THROWS_AS(writePartition(fixture("no_such_dir/x.part"), parts), WriteError);
}

TEST_CASE("A valid fix file gives one entry per vertex, -1 for free ones") {
  CHECK(readFixFile(fixture("fix_valid.fix"), 7, 4) == std::vector<PartId>{-1, 0, -1, 3, -1, -1, 1});
  if (!haveShared()) return;
  const std::vector<PartId> fixed = readFixFile(shared("ibm01.k4.p1.fix"), 12752, 4);
  std::vector<int> per_part(4, 0);
  int free = 0;
  for (PartId p : fixed) (p == -1 ? free : per_part[p]) += 1;
  CHECK(free == 12625);
  CHECK(per_part == std::vector<int>{28, 30, 37, 32});
}

TEST_CASE("Each malformed fix file fails with its line number and the name of its defect") {
  struct Case {
    const char* file;
    std::int64_t line;
    const char* phrase;
  };
  const Case cases[] = {
      {"fix_too_short.fix", 7, "too few lines: expected |V| = 7 parts, found 6"},
      {"fix_too_long.fix", 8, "too many lines: expected |V| = 7 parts, found 8"},
      {"fix_part_too_large.fix", 4, "part 4 >= k = 4"},
      {"fix_part_below_minus_one.fix", 2, "part -2 < -1"},
      {"fix_non_integer.fix", 5, "part 'one' is not an integer"},
      {"fix_empty_line.fix", 3, "empty line"},
      {"fix_extra_token.fix", 2, "unexpected token '1'"},
  };
  for (const Case& c : cases) {
    const std::string path = fixture(c.file);
    REQUIRE_MESSAGE(fs::exists(path), path);
    checkParseError([&] { readFixFile(path, 7, 4); }, path, c.line, c.phrase);
  }
  // The same file is fine when it matches a smaller or larger hypergraph.
  const std::string long_file = fixture("fix_too_long.fix");
  CHECK(readFixFile(long_file, 8, 4).size() == 8);
  checkParseError([&] { readFixFile(long_file, 8, 3); }, long_file, 4, "part 3 >= k = 3");
}

TEST_CASE("Partition files round-trip and are validated like fix files, without free vertices") {
  CHECK(readPartition(fixture("partition_valid.part"), 7, 4) == std::vector<PartId>{0, 1, 2, 3, 0, 1, 2});
  const std::string free = fixture("partition_free_vertex.part");
  checkParseError([&] { readPartition(free, 7, 4); }, free, 3, "part -1 < 0");
  const std::string short_file = fixture("partition_too_short.part");
  checkParseError([&] { readPartition(short_file, 7, 4); }, short_file, 4, "too few lines");
  const std::string valid = fixture("partition_valid.part");
  checkParseError([&] { readPartition(valid, 7, 3); }, valid, 4, "part 3 >= k = 3");

  TempDir dir;
  const std::vector<PartId> parts = {3, 0, 2, 2, 1, 0, 3, 1};
  writePartition(dir.file("p.part"), parts);
  CHECK(readPartition(dir.file("p.part"), 8, 4) == parts);
  std::ifstream in(dir.file("p.part"), std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text == "3\n0\n2\n2\n1\n0\n3\n1\n");
}
