// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The two objectives the partitioner minimizes, with c(n) the cost and λ(n) the connectivity of
// net n:
//   km1 = Σ_n c(n)·(λ(n) − 1)   (what a remap migrates; the default)
//   cut = Σ_{n: λ(n) > 1} c(n)  (the cut-net metric of the VLSI literature)
// For k = 2 they are the same number. For k > 2 they differ only after the first bisection: under
// cut, recursive bisection drops a cut net from both halves (it is paid for once, whatever later
// bisections do), and the direct K-way refinement uses the cut gain (kway_refiner.cpp) and flows
// between two parts only on nets that live in those two parts (kway_flows.cpp).
#pragma once

#include <optional>
#include <string>

namespace hgp {

enum class Objective { Km1, Cut };

// Parses "km1" or "cut"; std::nullopt otherwise.
std::optional<Objective> parseObjective(const std::string& name);
const char* objectiveName(Objective objective);

}  // namespace hgp
