// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// hMETIS .hgr files. What reads is written back and read again (the same hypergraph must come
// back), and a small one is partitioned: a valid partition with the reported metrics must come
// out whatever the weights (zero, huge) and net sizes.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "fuzz/fuzz_input.h"
#include "partitioner/hmetis_io.h"
#include "partitioner/metrics.h"
#include "partitioner/partitioner.h"

namespace {

bool same(const hgp::Hypergraph& a, const hgp::Hypergraph& b) {
  const auto eq = [](auto x, auto y) { return std::equal(x.begin(), x.end(), y.begin(), y.end()); };
  return a.numVertices() == b.numVertices() && eq(a.netOffsets(), b.netOffsets()) && eq(a.pinArray(), b.pinArray()) &&
         eq(a.vertexWeights(), b.vertexWeights()) && eq(a.netCosts(), b.netCosts());
}

}  // namespace

namespace {

// |V| of the header line, roughly parsed: 0 when there is none.
long long headerVertices(std::string_view text) {
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line[0] == '%' || line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    long long nets = 0, vertices = 0;
    return std::sscanf(std::string(line).c_str(), "%lld %lld", &nets, &vertices) == 2 ? vertices : 0;
  }
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A valid header may imply millions of isolated vertices, which then legitimately take memory
  // (tests/regressions_test.sh checks the case beyond the machine's memory); the fuzzer's malloc
  // limit would call that a finding.
  if (headerVertices(fuzz::bytesOf(data, size)) > 1000000) return 0;
  const fuzz::InputFile file(fuzz::bytesOf(data, size), ".hgr");
  hgp::HgrFile hgr;
  try {
    hgr = hgp::readHgr(file.path());
  } catch (const hgp::ParseError&) {
    return 0;
  }
  const hgp::Hypergraph& hg = hgr.hypergraph;
  if (hg.numVertices() > 100000) return 0;
  const fuzz::InputFile copy("", ".hgr");
  hgp::writeHgr(hg, copy.path());
  if (!same(hg, hgp::readHgr(copy.path()).hypergraph)) std::abort();

  if (hg.numVertices() > 400 || hg.numPins() > 4000) return 0;
  hgp::Options options;
  options.k = 2 + static_cast<hgp::PartId>(size % 4);
  options.preset = hgp::Preset::Fast;
  options.objective = size % 2 ? hgp::Objective::Km1 : hgp::Objective::Cut;
  const hgp::Result r = hgp::partition(hg, options);
  if (!hgp::validatePartition(hg, r.parts, options.k).empty() || r.km1 != hgp::km1(hg, r.parts) ||
      r.cut != hgp::cutNets(hg, r.parts))
    std::abort();
  return 0;
}
