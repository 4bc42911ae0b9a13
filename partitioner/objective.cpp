// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The objectives' names, as KaHyPar spells them on its command line (`-o km1`, `-o cut`).
#include "partitioner/objective.h"

namespace hgp {

std::optional<Objective> parseObjective(const std::string& name) {
  if (name == "km1") return Objective::Km1;
  if (name == "cut") return Objective::Cut;
  return std::nullopt;
}

const char* objectiveName(Objective objective) {
  switch (objective) {
    case Objective::Km1: return "km1";
    case Objective::Cut: return "cut";
  }
  return "?";
}

}  // namespace hgp
