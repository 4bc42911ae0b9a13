// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Uses the installed headers and library only: partitions a 4-cycle of 2-pin nets into two parts
// (km1 2 for any balanced bisection of a cycle), then refines a bad bisection of it with the
// public refinement entry point (which must bring it down to 2), and exits non-zero if anything
// is off.
#include <cstdio>
#include <vector>

#include "partitioner/metrics.h"
#include "partitioner/partitioner.h"
#include "partitioner/refinement.h"

int main() {
  hgp::Hypergraph hg(4, {0, 2, 4, 6, 8}, {0, 1, 1, 2, 2, 3, 3, 0});
  hgp::Options options;
  options.k = 2;
  const hgp::Result r = hgp::partition(hg, options);
  std::printf("km1 %lld feasible %d\n", static_cast<long long>(r.km1), r.feasible ? 1 : 0);
  hgp::RefinementOptions refinement;
  refinement.max_part_weight = {3};  // room to move one vertex: label propagation does not swap
  refinement.start_passes = 4;
  const std::vector<std::vector<hgp::PartId>> starts{{0, 1, 0, 1}};  // every net cut: km1 4
  const hgp::Refinement refined = hgp::refine(hg, 2, starts, refinement);
  std::printf("refined km1 %lld (checked %lld)\n", static_cast<long long>(refined.km1),
              static_cast<long long>(hgp::km1(hg, refined.parts)));
  return r.km1 == 2 && r.feasible && refined.km1 == 2 && hgp::km1(hg, refined.parts) == 2 ? 0 : 1;
}
