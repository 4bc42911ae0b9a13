// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "apps/viewer_state.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "renderer/paraview_transfer.h"

namespace pvr_app {
namespace {

using Json = nlohmann::json;

[[noreturn]] void fail(const std::string& what) { throw ViewerMessageError(what); }

double number(const Json& value, const char* field) {
  if (!value.is_number() || !std::isfinite(value.get<double>())) fail(std::string("\"") + field + "\" must hold finite numbers");
  return value.get<double>();
}

bool flag(const Json& value, const char* field) {
  if (!value.is_boolean()) fail(std::string("\"") + field + "\" must be true or false");
  return value.get<bool>();
}

// A key as it may appear in an error: printable, short.
std::string shown(const std::string& key) {
  std::string text;
  for (char c : key.substr(0, 32)) text += (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') ? c : '?';
  return text;
}

pvr::ViewAngles parseView(const Json& value) {
  if (!value.is_array() || value.size() < 2 || value.size() > 3) fail("\"view\" must be [azimuth, elevation] or [azimuth, elevation, zoom]");
  pvr::ViewAngles view;
  view.azimuth = number(value[0], "view");
  view.elevation = number(value[1], "view");
  if (value.size() == 3) view.zoom = number(value[2], "view");
  if (std::abs(view.azimuth) > 1e6) fail("\"view\": the azimuth must be within +-1e6 degrees");
  if (std::abs(view.elevation) > 90.0) fail("\"view\": the elevation must be in [-90, 90] degrees");
  if (!(view.zoom > 0.0 && view.zoom <= ViewerState::kMaxZoom)) fail("\"view\": the zoom must be in (0, 1000]");
  return view;
}

std::vector<std::array<double, 2>> parseOpacity(const Json& value) {
  if (!value.is_array()) fail("\"opacity\" must be an array of [x, opacity] pairs");
  if (value.size() > ViewerState::kMaxOpacityPoints) fail("\"opacity\" has more than 64 points");
  std::vector<std::array<double, 2>> points;
  for (const Json& point : value) {
    if (!point.is_array() || point.size() != 2) fail("\"opacity\" must be an array of [x, opacity] pairs");
    const double x = number(point[0], "opacity"), o = number(point[1], "opacity");
    if (!(x >= 0.0 && x <= 1.0 && o >= 0.0 && o <= 1.0)) fail("\"opacity\": x and opacity must be in [0, 1]");
    if (!points.empty() && !(x > points.back()[0])) fail("\"opacity\": x must increase from point to point");
    points.push_back({x, o});
  }
  return points;
}

std::optional<pvr::ValueRange> parseRange(const Json& value) {
  if (value.is_null()) return std::nullopt;
  if (!value.is_array() || value.size() != 2) fail("\"range\" must be [min, max] or null");
  const double lo = number(value[0], "range"), hi = number(value[1], "range");
  if (!(lo < hi)) fail("\"range\": min must be below max");
  return pvr::ValueRange{lo, hi};
}

std::string parseColormap(const Json& value) {
  if (!value.is_string()) fail("\"colormap\" must be a string");
  const auto name = value.get<std::string>();
  for (const std::string& known : viewerColormaps())
    if (name == known) return name;
  fail("\"colormap\": unknown colour map '" + shown(name) + "'");
}

std::string parseIntegrator(const Json& value) {
  if (!value.is_string() || value.get<std::string>().size() > 64) fail("\"integrator\" must be a short string");
  const auto name = value.get<std::string>();
  try {
    (void)pvr::IntegratorSpec::parse(name);
  } catch (const std::invalid_argument&) {
    fail("\"integrator\": unknown integrator '" + shown(name) + "'");
  }
  return name;
}

}  // namespace

void applyMessage(ViewerState& state, std::string_view message) {
  const Json json = Json::parse(message.begin(), message.end(), nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) fail("not JSON");
  if (!json.is_object()) fail("not a JSON object");
  ViewerState next = state;
  for (const auto& [key, value] : json.items()) {
    if (key == "seq") {
      if (!value.is_number_integer() || value.get<std::int64_t>() < 0) fail("\"seq\" must be a whole number >= 0");
      next.seq = value.get<std::int64_t>();
    } else if (key == "view") {
      next.view = parseView(value);
    } else if (key == "preview") {
      next.preview = flag(value, "preview");
    } else if (key == "regions") {
      next.regions = flag(value, "regions");
    } else if (key == "colormap") {
      next.colormap = parseColormap(value);
    } else if (key == "opacity") {
      next.opacity = parseOpacity(value);
    } else if (key == "range") {
      next.range = parseRange(value);
    } else if (key == "integrator") {
      next.integrator = parseIntegrator(value);
    } else {
      fail("unknown field '" + shown(key) + "'");
    }
  }
  state = std::move(next);
}

std::string encode(const ViewerState& state) {
  Json json;
  json["seq"] = state.seq;
  json["view"] = {state.view.azimuth, state.view.elevation, state.view.zoom};
  json["preview"] = state.preview;
  json["regions"] = state.regions;
  json["colormap"] = state.colormap;
  json["opacity"] = Json::array();
  for (const auto& p : state.opacity) json["opacity"].push_back({p[0], p[1]});
  json["range"] = state.range ? Json{state.range->min, state.range->max} : Json(nullptr);
  json["integrator"] = state.integrator;
  return json.dump();
}

std::vector<std::string> viewerColormaps() {
  std::vector<std::string> names{""};
  for (const std::string& name : pvr::paraViewPresetNames()) names.push_back(name);
  return names;
}

pvr::TransferFunction viewerTransfer(const ViewerState& state, const pvr::TransferFunction& start,
                                     double unit_distance) {
  if (state.colormap.empty() && state.opacity.empty()) return start;
  pvr::ParaViewColorMap map = state.colormap.empty() ? pvr::toParaView(start, unit_distance)
                                                     : *pvr::paraViewPreset(state.colormap);
  const std::vector<std::array<double, 2>> curve =
      state.opacity.empty() ? opacityCurve(start, unit_distance) : state.opacity;
  // The map's positions span its first to last colour point; the curve's x runs over [0, 1].
  const double x0 = map.rgb_points.front(), span = map.rgb_points[map.rgb_points.size() - 4] - x0;
  map.opacity_points.clear();
  for (const auto& [x, o] : curve) map.opacity_points.insert(map.opacity_points.end(), {x0 + x * span, o, 0.5, 0.0});
  return pvr::fromParaView(map, unit_distance, "the viewer's transfer function");
}

std::vector<std::array<double, 2>> opacityCurve(const pvr::TransferFunction& start, double unit_distance) {
  const pvr::ParaViewColorMap map = pvr::toParaView(start, unit_distance);
  std::vector<std::array<double, 2>> curve;
  for (size_t i = 0; i < map.opacity_points.size(); i += 4) curve.push_back({map.opacity_points[i], map.opacity_points[i + 1]});
  return curve;
}

}  // namespace pvr_app
