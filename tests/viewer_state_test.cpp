// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The viewer's messages (apps/viewer_state.h): what they change, what they refuse, and that the
// state survives its own encoding (how rank 0 hands it to the other ranks).
#include <doctest/doctest.h>

#include <string>

#include "apps/viewer_state.h"
#include "renderer/paraview_transfer.h"

namespace {

using pvr_app::applyMessage;
using pvr_app::encode;
using pvr_app::ViewerMessageError;
using pvr_app::ViewerState;

bool samePoints(const pvr::TransferFunction& a, const pvr::TransferFunction& b) {
  if (a.points().size() != b.points().size()) return false;
  for (size_t i = 0; i < a.points().size(); ++i) {
    const pvr::TfPoint &p = a.points()[i], &q = b.points()[i];
    if (p.t != q.t || p.r != q.r || p.g != q.g || p.b != q.b || p.sigma != q.sigma) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("A viewer message changes the fields it names and nothing else") {
  ViewerState state;
  applyMessage(state, R"({"seq": 7, "view": [30, -20, 2.5], "preview": true})");
  CHECK(state.seq == 7);
  CHECK(state.view.azimuth == 30.0);
  CHECK(state.view.elevation == -20.0);
  CHECK(state.view.zoom == 2.5);
  CHECK(state.preview);
  applyMessage(state, R"({"colormap": "Jet", "opacity": [[0, 0], [0.5, 0.25], [1, 1]], "range": [-1, 3], "integrator": "exact"})");
  CHECK(state.view.azimuth == 30.0);
  CHECK(state.colormap == "Jet");
  REQUIRE(state.opacity.size() == 3);
  CHECK(state.opacity[1][1] == 0.25);
  REQUIRE(state.range);
  CHECK(state.range->max == 3.0);
  CHECK(state.integrator == "exact");
  applyMessage(state, R"({"range": null, "opacity": [], "colormap": ""})");
  CHECK_FALSE(state.range);
  CHECK(state.opacity.empty());
  CHECK(state.colormap.empty());
}

TEST_CASE("A viewer message with one bad field changes nothing") {
  ViewerState state;
  applyMessage(state, R"({"seq": 1, "view": [10, 10]})");
  const std::string before = encode(state);
  for (const char* bad : {
           "", "not json", "[1, 2]", "42", "{\"view\": [1]}", "{\"view\": [1, 2, 3, 4]}", "{\"view\": [0, 91]}",
           "{\"view\": [0, 0, 0]}", "{\"view\": [0, 0, -1]}", "{\"view\": [0, 0, 1e9]}", "{\"view\": [\"a\", 0]}",
           "{\"view\": [1e300, 0]}", "{\"seq\": -1}", "{\"seq\": 1.5}", "{\"preview\": 1}",
           "{\"colormap\": \"no such map\"}", "{\"colormap\": 3}", "{\"opacity\": [[0.5, 0], [0.2, 1]]}",
           "{\"opacity\": [[0, 2]]}", "{\"opacity\": [[0, 0, 0]]}", "{\"opacity\": {}}", "{\"range\": [2, 1]}",
           "{\"range\": [0, 1e999]}", "{\"integrator\": \"simpson\"}", "{\"integrator\": \"samples:0\"}",
           "{\"seq\": 2, \"view\": [5, 5], \"unknown\": true}", "{\"view\": [5, 5], \"zoom\": 2}"}) {
    CAPTURE(bad);
    CHECK_THROWS_AS(applyMessage(state, bad), ViewerMessageError);
    CHECK(encode(state) == before);
  }
  std::string many = "{\"opacity\": [";
  for (int i = 0; i <= 64; ++i) many += (i ? ", [" : "[") + std::to_string(i / 64.0) + ", 0.5]";
  CHECK_THROWS_AS(applyMessage(state, many + "]}"), ViewerMessageError);
}

TEST_CASE("The viewer state survives its encoding, as every rank receives it") {
  ViewerState state;
  applyMessage(state, R"({"seq": 12, "view": [33.25, 12.5, 1.75], "preview": true, "regions": true, "colormap": "Cool to Warm",
                   "opacity": [[0, 0.1], [0.3, 0.7], [1, 0.2]], "range": [0.125, 0.875], "integrator": "adaptive:0.001"})");
  ViewerState copy;
  applyMessage(copy, encode(state));
  CHECK(encode(copy) == encode(state));
  CHECK(copy.view.zoom == 1.75);
  CHECK(copy.regions);
  CHECK(copy.integrator == "adaptive:0.001");
}

TEST_CASE("The viewer's transfer function: as started until edited, then the map's colours with the curve") {
  const pvr::TransferFunction start = pvr::TransferFunction::preset("default");
  ViewerState state;
  CHECK(samePoints(pvr_app::viewerTransfer(state, start, 1.0), start));
  // The curve the viewer is shown gives back the start's extinction at its points.
  state.opacity = pvr_app::opacityCurve(start, 0.5);
  const pvr::TransferFunction same = pvr_app::viewerTransfer(state, start, 0.5);
  for (const pvr::TfPoint& p : start.points()) {
    CAPTURE(p.t);
    CHECK(same.atNormalized(p.t).sigma == doctest::Approx(p.sigma).epsilon(1e-9));
    CHECK(same.atNormalized(p.t).r == doctest::Approx(p.r));
  }
  // A ParaView map with a flat curve: its colours, and the extinction of that opacity everywhere.
  state.colormap = "Grayscale";
  state.opacity = {{{0.0, 0.5}}, {{1.0, 0.5}}};
  const pvr::TransferFunction grey = pvr_app::viewerTransfer(state, start, 2.0);
  for (double t : {0.0, 0.3, 1.0}) {
    CAPTURE(t);
    CHECK(grey.atNormalized(t).sigma == doctest::Approx(-std::log(0.5) / 2.0));
    CHECK(grey.atNormalized(t).r == doctest::Approx(grey.atNormalized(t).g));
  }
  CHECK(grey.atNormalized(1.0).r > grey.atNormalized(0.0).r);
  // Every colour map the viewer offers makes a transfer function.
  for (const std::string& name : pvr_app::viewerColormaps()) {
    state.colormap = name;
    CHECK_NOTHROW(pvr_app::viewerTransfer(state, start, 1.0));
  }
}
