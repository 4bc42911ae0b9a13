// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/view_path.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pvr {
namespace {

// splitmix64: a uniform value in [-1, 1] for (seed, frame, coordinate), the same everywhere.
double uniform(std::uint64_t seed, std::uint64_t frame, std::uint64_t coordinate) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + frame * 0xBF58476D1CE4E5B9ull + coordinate * 0x94D049BB133111EBull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;  // 53 bits: [0, 2) − 1
}

}  // namespace

ViewPath parseViewPath(const std::string& text) {
  ViewPath path;
  if (text == "turntable") path.kind = ViewPath::Kind::kTurntable;
  else if (text == "orbit") path.kind = ViewPath::Kind::kOrbit;
  else if (text == "zoom") path.kind = ViewPath::Kind::kZoom;
  else if (text == "walk") path.kind = ViewPath::Kind::kWalk;
  else if (text.rfind("walk:", 0) == 0) {
    const std::string digits = text.substr(5);
    if (digits.empty() || digits.size() > 19 || digits.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("view path '" + text + "': walk:SEED needs a seed of up to 19 digits");
    path.kind = ViewPath::Kind::kWalk;
    path.seed = std::stoull(digits);
  } else {
    throw std::invalid_argument("unknown view path '" + text + "' (expected turntable, orbit, zoom, walk or walk:SEED)");
  }
  return path;
}

std::string viewPathName(const ViewPath& path) {
  switch (path.kind) {
    case ViewPath::Kind::kTurntable: return "turntable";
    case ViewPath::Kind::kOrbit: return "orbit";
    case ViewPath::Kind::kZoom: return "zoom";
    case ViewPath::Kind::kWalk: return "walk:" + std::to_string(path.seed);
  }
  return "?";
}

std::vector<ViewAngles> viewSequence(const ViewPath& path, const ViewAngles& start, int frames, double step) {
  if (frames < 1) throw std::invalid_argument("view sequence: frames must be >= 1");
  if (!std::isfinite(step)) throw std::invalid_argument("view sequence: the step must be finite");
  std::vector<ViewAngles> views{start};
  for (int f = 1; f < frames; ++f) {
    ViewAngles v = start;
    switch (path.kind) {
      case ViewPath::Kind::kTurntable: v.azimuth += f * step; break;
      case ViewPath::Kind::kOrbit:
        v.azimuth += f * step;
        v.elevation = std::clamp(start.elevation + 30.0 * std::sin(f * step * std::numbers::pi / 180.0), -85.0, 85.0);
        break;
      case ViewPath::Kind::kZoom: v.zoom = start.zoom * std::pow(1.0 + step / 100.0, f); break;
      case ViewPath::Kind::kWalk: {
        const ViewAngles& last = views.back();
        const auto s = static_cast<std::uint64_t>(f);
        v.azimuth = last.azimuth + step * uniform(path.seed, s, 0);
        v.elevation = std::clamp(last.elevation + 0.5 * step * uniform(path.seed, s, 1), -85.0, 85.0);
        v.zoom = std::clamp(last.zoom * std::exp(step / 100.0 * uniform(path.seed, s, 2)), 0.5 * start.zoom, 4.0 * start.zoom);
        break;
      }
    }
    if (!(v.zoom > 0.0) || !std::isfinite(v.zoom))
      throw std::invalid_argument("view sequence: frame " + std::to_string(f) + "'s zoom is not a positive number");
    views.push_back(v);
  }
  return views;
}

}  // namespace pvr
