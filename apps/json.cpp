// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "apps/json.h"

#include <nlohmann/json.hpp>

namespace cli {

namespace {

// Bytes that are not UTF-8 (a file name can hold any) become U+FFFD rather than an exception.
std::string dumped(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

// nlohmann-json writes the shortest text that reads back as the same double, and null for NaN
// and infinities.
std::string jsonNumber(double x) { return dumped(x); }

std::string jsonString(const std::string& text) { return dumped(text); }

}  // namespace cli
