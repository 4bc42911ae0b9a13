// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The two JSON spellings the CLIs need for their one-object-per-line output, written by
// nlohmann-json (the one JSON writer of the project): a number that reads back as the same double
// (null for NaN and infinities, which JSON lacks) and a quoted, escaped string.
#pragma once

#include <string>

namespace cli {

std::string jsonNumber(double x);
std::string jsonString(const std::string& text);

}  // namespace cli
