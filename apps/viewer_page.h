// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The viewer page of `pvr --serve` (apps/viewer.html), built into the binary so that the server
// needs no file on disk.
#pragma once

#include <string_view>

namespace pvr_app {

std::string_view viewerPage();

}  // namespace pvr_app
