// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Initial bisection of the coarsest hypergraph: several greedy-growing starts, alternating the
// side that grows, each refined by FM; the best one is kept.
#pragma once

#include <vector>

#include "partitioner/fm_refiner.h"

namespace hgp {

// `target0` is the ideal weight of side 0; tries ≥ 1.
std::vector<Side> initialBisection(const Hypergraph& hg, const BisectionBounds& bounds, Weight target0, int tries,
                                   const FmOptions& fm, Random& rng);

}  // namespace hgp
