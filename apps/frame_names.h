// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Output names of a frame sequence: a name pattern with one integer field (out/frame_%04d.pfm)
// gives every frame its own file; a plain name is used as is for one frame and gets ".<frame>"
// before its extension for several.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace frame_names {

// Throws cli::UsageError naming `flag` when the pattern holds more than one field or one printf
// would read as something other than an integer.
void checkPattern(const std::string& pattern, const std::string& flag);

std::filesystem::path frameName(const std::string& out, std::size_t frame, std::size_t frames);

}  // namespace frame_names
