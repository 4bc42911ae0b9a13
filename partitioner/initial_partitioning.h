// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Initial bisection of the coarsest hypergraph: several greedy-growing starts, alternating the
// side that grows, each refined by FM; the best ones are kept.
#pragma once

#include <vector>

#include "partitioner/fm_refiner.h"

namespace hgp {

// `target0` is the ideal weight of side 0; tries ≥ 1. The `keep` best distinct bisections, best
// first; the first is the best of all tries (the first found among equals).
std::vector<std::vector<Side>> initialBisections(const Hypergraph& hg, const BisectionBounds& bounds, Weight target0,
                                                 int tries, int keep, const FmOptions& fm, Random& rng);

}  // namespace hgp
