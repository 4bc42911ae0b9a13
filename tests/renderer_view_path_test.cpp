// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// View paths: the turntable is the rotation the frames always had, the orbit swings the
// elevation, the zoom grows, the walk is the same for the same seed, other for another, and stays
// within its bounds; bad names and steps are refused.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "renderer/view_path.h"

using namespace pvr;

TEST_CASE("View paths: turntable, orbit, zoom and a seeded walk within its bounds") {
  const ViewAngles start{10.0, 20.0, 1.5};
  const auto turn = viewSequence(parseViewPath("turntable"), start, 4, 30.0);
  REQUIRE(turn.size() == 4);
  for (int f = 0; f < 4; ++f) {
    CHECK(turn[f].azimuth == 10.0 + 30.0 * f);
    CHECK(turn[f].elevation == 20.0);
    CHECK(turn[f].zoom == 1.5);
  }
  const auto orbit = viewSequence(parseViewPath("orbit"), start, 13, 30.0);
  CHECK(orbit[3].elevation == doctest::Approx(50.0));   // sin 90°
  CHECK(orbit[9].elevation == doctest::Approx(-10.0));  // sin 270°
  CHECK(orbit[12].azimuth == doctest::Approx(370.0));
  const auto zoom = viewSequence(parseViewPath("zoom"), start, 3, 10.0);
  CHECK(zoom[2].zoom == doctest::Approx(1.5 * 1.21));
  CHECK(zoom[2].azimuth == 10.0);
  const auto a = viewSequence(parseViewPath("walk:7"), start, 200, 30.0);
  const auto b = viewSequence(parseViewPath("walk:7"), start, 200, 30.0);
  const auto c = viewSequence(parseViewPath("walk:8"), start, 200, 30.0);
  bool differs = false;
  for (size_t f = 1; f < a.size(); ++f) {
    CHECK(a[f].azimuth == b[f].azimuth);
    CHECK(a[f].zoom == b[f].zoom);
    CHECK(std::abs(a[f].azimuth - a[f - 1].azimuth) <= 30.0);
    CHECK(std::abs(a[f].elevation - a[f - 1].elevation) <= 15.0);
    CHECK(std::abs(a[f].elevation) <= 85.0);
    CHECK(a[f].zoom >= 0.75);
    CHECK(a[f].zoom <= 6.0);
    differs |= a[f].azimuth != c[f].azimuth;
  }
  CHECK(differs);
  CHECK(viewPathName(parseViewPath("walk")) == "walk:1");
  CHECK(viewPathName(parseViewPath("walk:42")) == "walk:42");
  CHECK_THROWS_AS(parseViewPath("spiral"), std::invalid_argument);
  CHECK_THROWS_AS(parseViewPath("walk:"), std::invalid_argument);
  CHECK_THROWS_AS(parseViewPath("walk:-3"), std::invalid_argument);
  CHECK_THROWS_AS(viewSequence(parseViewPath("turntable"), start, 0, 30.0), std::invalid_argument);
  CHECK_THROWS_AS(viewSequence(parseViewPath("turntable"), start, 3, NAN), std::invalid_argument);
  CHECK_THROWS_AS(viewSequence(parseViewPath("zoom"), start, 3, -100.0), std::invalid_argument);
}
