// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Sequences of views for a series of frames, from a start view and a step:
//   turntable  the azimuth turns by `step` degrees a frame (the thesis's sequences);
//   orbit      the azimuth turns by `step` and the elevation swings ±30° about the start's
//              once a turn, a tilted orbit that also moves points up and down the screen;
//   zoom       the view stays and the zoom grows by `step` percent a frame;
//   walk:SEED  a seeded random walk, as a user dragging the mouse makes: each frame the azimuth
//              moves by up to ±step, the elevation by up to ±step/2 (kept within ±85°) and the
//              zoom by a factor up to e^(±step/100) (kept within 0.5 … 4 × the start's).
// The same path, start, step and seed give the same views on every platform (no std::
// distributions).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "renderer/camera.h"

namespace pvr {

struct ViewPath {
  enum class Kind { kTurntable, kOrbit, kZoom, kWalk } kind = Kind::kTurntable;
  std::uint64_t seed = 1;  // walk only
};

// "turntable", "orbit", "zoom", "walk" (seed 1) or "walk:SEED"; throws std::invalid_argument.
ViewPath parseViewPath(const std::string& text);
std::string viewPathName(const ViewPath& path);

// Frame f's view, f = 0 … frames − 1 (frame 0 is `start`). Throws std::invalid_argument for
// frames < 1 or a step that is not finite.
std::vector<ViewAngles> viewSequence(const ViewPath& path, const ViewAngles& start, int frames, double step);

}  // namespace pvr
