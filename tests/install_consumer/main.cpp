// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Partitions a 4-cycle of 2-pin nets into two parts through the installed headers and library;
// prints km1 (2 for any balanced bisection of a cycle) and exits non-zero if anything is off.
#include <cstdio>

#include "partitioner/partitioner.h"

int main() {
  hgp::Hypergraph hg(4, {0, 2, 4, 6, 8}, {0, 1, 1, 2, 2, 3, 3, 0});
  hgp::Options options;
  options.k = 2;
  const hgp::Result r = hgp::partition(hg, options);
  std::printf("km1 %lld feasible %d\n", static_cast<long long>(r.km1), r.feasible ? 1 : 0);
  return r.km1 == 2 && r.feasible ? 0 : 1;
}
