// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/paraview_transfer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "renderer/mesh/reader_util.h"

namespace pvr {
namespace {

// Colour map files are small; anything this large is not one.
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;
// Pieces per interval where the colour space or the opacity curve is not linear.
constexpr int kPiecesPerInterval = 16;

std::string slurp(const std::filesystem::path& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw TransferFunctionError(path.string() + ": cannot open transfer function file");
  if (size > kMaxFileBytes)
    throw TransferFunctionError(path.string() + ": " + std::to_string(size) + " bytes is not a colour map file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TransferFunctionError(path.string() + ": cannot open transfer function file");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// ---- colour spaces ----
using Rgb = std::array<double, 3>;

double toLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double toSrgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

// CIELAB with the D65 white, from and to sRGB.
constexpr Rgb kWhite{0.9505, 1.0, 1.089};
double labF(double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; }
double labFInverse(double f) { return f * f * f > 0.008856 ? f * f * f : (f - 16.0 / 116.0) / 7.787; }

Rgb rgbToLab(const Rgb& c) {
  const double r = toLinear(c[0]), g = toLinear(c[1]), b = toLinear(c[2]);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / kWhite[0];
  const double y = (0.2126 * r + 0.7152 * g + 0.0722 * b) / kWhite[1];
  const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / kWhite[2];
  return {116.0 * labF(y) - 16.0, 500.0 * (labF(x) - labF(y)), 200.0 * (labF(y) - labF(z))};
}

Rgb labToRgb(const Rgb& lab) {
  const double fy = (lab[0] + 16.0) / 116.0, fx = lab[1] / 500.0 + fy, fz = fy - lab[2] / 200.0;
  const double x = kWhite[0] * labFInverse(fx), y = kWhite[1] * labFInverse(fy), z = kWhite[2] * labFInverse(fz);
  const Rgb linear{3.2406 * x - 1.5372 * y - 0.4986 * z, -0.9689 * x + 1.8758 * y + 0.0415 * z,
                   0.0557 * x - 0.2040 * y + 1.0570 * z};
  Rgb out;
  for (int i = 0; i < 3; ++i) out[i] = std::clamp(toSrgb(std::max(0.0, linear[i])), 0.0, 1.0);
  return out;
}

// Moreland's diverging interpolation ("Diverging Color Maps for Scientific Visualization", 2009):
// through Msh (magnitude, saturation, hue of Lab); between two saturated colours of distant hue it
// passes through an unsaturated middle.
Rgb labToMsh(const Rgb& lab) {
  const double m = std::sqrt(lab[0] * lab[0] + lab[1] * lab[1] + lab[2] * lab[2]);
  return {m, m > 0.0 ? std::acos(std::clamp(lab[0] / m, -1.0, 1.0)) : 0.0, std::atan2(lab[2], lab[1])};
}
Rgb mshToLab(const Rgb& msh) {
  return {msh[0] * std::cos(msh[1]), msh[0] * std::sin(msh[1]) * std::cos(msh[2]),
          msh[0] * std::sin(msh[1]) * std::sin(msh[2])};
}
double adjustHue(const Rgb& saturated, double unsaturated_m) {
  if (saturated[0] >= unsaturated_m - 0.1) return saturated[2];
  const double spin = saturated[1] * std::sqrt(unsaturated_m * unsaturated_m - saturated[0] * saturated[0]) /
                      (saturated[0] * std::sin(saturated[1]));
  return saturated[2] > -std::numbers::pi / 3.0 ? saturated[2] + spin : saturated[2] - spin;
}
Rgb divergingMix(const Rgb& c0, const Rgb& c1, double u) {
  Rgb a = labToMsh(rgbToLab(c0)), b = labToMsh(rgbToLab(c1));
  double hue_gap = std::abs(a[2] - b[2]);
  if (hue_gap > std::numbers::pi) hue_gap = 2.0 * std::numbers::pi - hue_gap;
  if (a[1] > 0.05 && b[1] > 0.05 && hue_gap > std::numbers::pi / 3.0) {
    const double middle = std::max({a[0], b[0], 88.0});
    if (u < 0.5) {
      b = {middle, 0.0, 0.0};
      u *= 2.0;
    } else {
      a = {middle, 0.0, 0.0};
      u = 2.0 * u - 1.0;
    }
  }
  if (a[1] < 0.05 && b[1] > 0.05) a[2] = adjustHue(b, a[0]);
  else if (b[1] < 0.05 && a[1] > 0.05) b[2] = adjustHue(a, b[0]);
  const Rgb msh{a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])};
  return labToRgb(mshToLab(msh));
}

Rgb rgbToHsv(const Rgb& c) {
  const double hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]}), d = hi - lo;
  double h = 0.0;
  if (d > 0.0) {
    if (hi == c[0]) h = std::fmod((c[1] - c[2]) / d + 6.0, 6.0);
    else if (hi == c[1]) h = (c[2] - c[0]) / d + 2.0;
    else h = (c[0] - c[1]) / d + 4.0;
  }
  return {h / 6.0, hi > 0.0 ? d / hi : 0.0, hi};
}
Rgb hsvToRgb(const Rgb& hsv) {
  const double h = std::fmod(hsv[0], 1.0) * 6.0, s = hsv[1], v = hsv[2];
  const int i = static_cast<int>(std::floor(h)) % 6;
  const double f = h - std::floor(h), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

enum class Space { kRgb, kLab, kDiverging, kHsv, kStep };

Space parseSpace(const std::string& name, const std::string& where) {
  if (name == "RGB") return Space::kRgb;
  if (name == "Lab" || name == "CIELAB") return Space::kLab;
  if (name == "Diverging") return Space::kDiverging;
  if (name == "HSV") return Space::kHsv;
  if (name == "Step") return Space::kStep;
  throw TransferFunctionError(where + ": ColorSpace '" + name + "' (expected RGB, Lab, CIELAB, Diverging, HSV or Step)");
}

Rgb mix(Space space, const Rgb& a, const Rgb& b, double u) {
  switch (space) {
    case Space::kRgb: return {a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])};
    case Space::kStep: return a;
    case Space::kLab: {
      const Rgb p = rgbToLab(a), q = rgbToLab(b);
      return labToRgb({p[0] + u * (q[0] - p[0]), p[1] + u * (q[1] - p[1]), p[2] + u * (q[2] - p[2])});
    }
    case Space::kDiverging: return divergingMix(a, b, u);
    case Space::kHsv: {
      const Rgb p = rgbToHsv(a), q = rgbToHsv(b);
      return hsvToRgb({p[0] + u * (q[0] - p[0]), p[1] + u * (q[1] - p[1]), p[2] + u * (q[2] - p[2])});
    }
  }
  return a;
}

// ParaView's scalar-opacity curve between two points (vtkPiecewiseFunction's midpoint and
// sharpness): the midpoint moves where the value is halfway, sharpness 0 is linear, 1 a step, and
// in between a Hermite curve that flattens towards the ends.
double opacityCurve(double v0, double v1, double midpoint, double sharpness, double u) {
  u = u < midpoint ? 0.5 * u / midpoint : 0.5 + 0.5 * (u - midpoint) / (1.0 - midpoint);
  if (sharpness > 0.99) return u < 0.5 ? v0 : v1;
  if (sharpness < 0.01) return v0 + u * (v1 - v0);
  if (u < 0.5) u = 0.5 * std::pow(2.0 * u, 1.0 + 10.0 * sharpness);
  else if (u > 0.5) u = 1.0 - 0.5 * std::pow(2.0 * (1.0 - u), 1.0 + 10.0 * sharpness);
  const double uu = u * u, uuu = uu * u;
  const double h1 = 2 * uuu - 3 * uu + 1, h2 = -2 * uuu + 3 * uu, h3 = uuu - 2 * uu + u, h4 = uuu - uu;
  const double slope = (v1 - v0) * (1.0 - sharpness);
  return std::clamp(h1 * v0 + h2 * v1 + h3 * slope + h4 * slope, std::min(v0, v1), std::max(v0, v1));
}

struct ColorPoint {
  double t;
  Rgb c;
};
struct OpacityPoint {
  double t, alpha, midpoint, sharpness;
};

Rgb colorAt(Space space, const std::vector<ColorPoint>& p, double t) {
  if (t <= p.front().t) return p.front().c;
  if (t >= p.back().t) return p.back().c;
  const auto it = std::upper_bound(p.begin(), p.end(), t, [](double x, const ColorPoint& q) { return x < q.t; });
  const ColorPoint &a = *(it - 1), &b = *it;
  return mix(space, a.c, b.c, (t - a.t) / (b.t - a.t));
}

double opacityAt(const std::vector<OpacityPoint>& p, double t) {
  if (t <= p.front().t) return p.front().alpha;
  if (t >= p.back().t) return p.back().alpha;
  const auto it = std::upper_bound(p.begin(), p.end(), t, [](double x, const OpacityPoint& q) { return x < q.t; });
  const OpacityPoint &a = *(it - 1), &b = *it;
  return opacityCurve(a.alpha, b.alpha, a.midpoint, a.sharpness, (t - a.t) / (b.t - a.t));
}

double extinction(double alpha, double unit_distance) {
  if (alpha >= 1.0) return TransferFunction::kMaxSigma;
  return std::min(TransferFunction::kMaxSigma, -std::log1p(-alpha) / unit_distance);
}

void checkUnit(double v, const std::string& where, const char* what, size_t index) {
  if (!(v >= 0.0 && v <= 1.0))
    throw TransferFunctionError(where + ": " + what + " of point " + std::to_string(index) + " is " +
                                std::to_string(v) + ", not in [0, 1]");
}

// ---- the XML presets: a small attribute scanner (the files are a flat list of elements) ----
std::string attribute(const std::string& element, const std::string& name) {
  for (size_t at = 0; (at = element.find(name, at)) != std::string::npos; at += name.size()) {
    const bool starts = at > 0 && std::isspace(static_cast<unsigned char>(element[at - 1]));
    size_t p = at + name.size();
    while (p < element.size() && std::isspace(static_cast<unsigned char>(element[p]))) ++p;
    if (!starts || p >= element.size() || element[p] != '=') continue;
    ++p;
    while (p < element.size() && std::isspace(static_cast<unsigned char>(element[p]))) ++p;
    if (p >= element.size() || (element[p] != '"' && element[p] != '\'')) return {};
    const size_t end = element.find(element[p], p + 1);
    if (end == std::string::npos) return {};
    return element.substr(p + 1, end - p - 1);
  }
  return {};
}

double xmlNumber(const std::string& element, const char* name, const std::string& where, int line) {
  const std::string text = attribute(element, name);
  double v = 0.0;
  if (!io::parseDouble(text, v) || !std::isfinite(v))
    throw TransferFunctionError(where + ":" + std::to_string(line) + ": Point attribute " + name + " is '" + text +
                                "', not a number");
  return v;
}

}  // namespace

ParaViewColorMap readParaViewJson(const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::string text = slurp(path);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(std::min(e.byte, text.size())), '\n');
    std::string what = e.what();
    if (const size_t colon = what.rfind(": "); colon != std::string::npos) what = what.substr(colon + 2);
    throw TransferFunctionError(where + ":" + std::to_string(line) + ": not JSON (" + what + ")");
  } catch (const nlohmann::json::exception& e) {  // e.g. a number beyond double's range
    throw TransferFunctionError(where + ": not a colour map (" + std::string(e.what()) + ")");
  }
  if (doc.is_array()) {
    if (doc.empty()) throw TransferFunctionError(where + ": an empty list of colour maps");
    doc = doc.front();
  }
  if (!doc.is_object()) throw TransferFunctionError(where + ": expected a ParaView colour map object or a list of them");
  auto numbers = [&](const char* key) {
    std::vector<double> out;
    if (!doc.contains(key)) return out;
    const nlohmann::json& a = doc[key];
    if (!a.is_array()) throw TransferFunctionError(where + ": \"" + key + "\" is not a list of numbers");
    for (size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_number() || !std::isfinite(a[i].get<double>()))
        throw TransferFunctionError(where + ": \"" + key + "\"[" + std::to_string(i) + "] is not a finite number");
      out.push_back(a[i].get<double>());
    }
    return out;
  };
  ParaViewColorMap map;
  map.rgb_points = numbers("RGBPoints");
  map.opacity_points = numbers("Points");
  if (map.rgb_points.empty()) throw TransferFunctionError(where + ": no \"RGBPoints\" (x r g b, repeated)");
  if (doc.contains("ColorSpace")) {
    if (!doc["ColorSpace"].is_string()) throw TransferFunctionError(where + ": \"ColorSpace\" is not a string");
    map.color_space = doc["ColorSpace"].get<std::string>();
  }
  if (doc.contains("Name") && doc["Name"].is_string()) map.name = doc["Name"].get<std::string>();
  return map;
}

ParaViewColorMap readParaViewXml(const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::string text = slurp(path);
  const size_t map_at = text.find("<ColorMap");
  size_t map_start = map_at;
  // Skip a <ColorMaps> list element: the first <ColorMap followed by a space or '>'.
  while (map_start != std::string::npos && map_start + 9 < text.size() && text[map_start + 9] == 's')
    map_start = text.find("<ColorMap", map_start + 1);
  if (map_start == std::string::npos) throw TransferFunctionError(where + ": no <ColorMap> element");
  const size_t map_end = text.find('>', map_start);
  if (map_end == std::string::npos) throw TransferFunctionError(where + ": <ColorMap> is not closed");
  const std::string head = text.substr(map_start, map_end - map_start);
  ParaViewColorMap map;
  map.name = attribute(head, "name");
  if (const std::string space = attribute(head, "space"); !space.empty()) map.color_space = space;
  const size_t close = text.find("</ColorMap>", map_end);
  const size_t stop = close == std::string::npos ? text.size() : close;
  for (size_t at = text.find("<Point", map_end); at != std::string::npos && at < stop; at = text.find("<Point", at + 1)) {
    const size_t end = text.find('>', at);
    if (end == std::string::npos) throw TransferFunctionError(where + ": a <Point> is not closed");
    const std::string element = text.substr(at, end - at);
    const int line = static_cast<int>(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    const double x = xmlNumber(element, "x", where, line);
    map.rgb_points.insert(map.rgb_points.end(), {x, xmlNumber(element, "r", where, line),
                                                 xmlNumber(element, "g", where, line), xmlNumber(element, "b", where, line)});
    if (!attribute(element, "o").empty())
      map.opacity_points.insert(map.opacity_points.end(), {x, xmlNumber(element, "o", where, line), 0.5, 0.0});
  }
  if (map.rgb_points.empty()) throw TransferFunctionError(where + ": the <ColorMap> has no <Point>");
  return map;
}

TransferFunction fromParaView(const ParaViewColorMap& map, double unit_distance, const std::string& where) {
  if (!(unit_distance > 0.0) || !std::isfinite(unit_distance))
    throw TransferFunctionError(where + ": the opacity unit distance must be a positive number");
  const Space space = parseSpace(map.color_space, where);
  if (map.rgb_points.size() % 4 != 0)
    throw TransferFunctionError(where + ": \"RGBPoints\" holds " + std::to_string(map.rgb_points.size()) +
                                " numbers, not x r g b quadruples");
  if (map.opacity_points.size() % 4 != 0)
    throw TransferFunctionError(where + ": \"Points\" holds " + std::to_string(map.opacity_points.size()) +
                                " numbers, not x opacity midpoint sharpness quadruples");
  // Positions relative to the colour points' span.
  const size_t colors = map.rgb_points.size() / 4;
  const double x0 = map.rgb_points.front(), x1 = map.rgb_points[4 * (colors - 1)];
  const double span = x1 - x0;
  auto relative = [&](double x) { return span > 0.0 ? std::clamp((x - x0) / span, 0.0, 1.0) : 0.0; };
  std::vector<ColorPoint> color;
  for (size_t i = 0; i < colors; ++i) {
    const double* p = map.rgb_points.data() + 4 * i;
    if (i > 0 && !(p[0] > p[-4]))
      throw TransferFunctionError(where + ": colour point " + std::to_string(i) + " at x = " + std::to_string(p[0]) +
                                  " does not follow the one before");
    for (int c = 1; c <= 3; ++c) checkUnit(p[c], where, "a colour component", i);
    color.push_back({relative(p[0]), {p[1], p[2], p[3]}});
  }
  std::vector<OpacityPoint> opacity;
  for (size_t i = 0; i < map.opacity_points.size() / 4; ++i) {
    const double* p = map.opacity_points.data() + 4 * i;
    if (i > 0 && !(p[0] > p[-4]))
      throw TransferFunctionError(where + ": opacity point " + std::to_string(i) + " at x = " + std::to_string(p[0]) +
                                  " does not follow the one before");
    checkUnit(p[1], where, "the opacity", i);
    checkUnit(p[2], where, "the midpoint", i);
    checkUnit(p[3], where, "the sharpness", i);
    // In the colour span's units, not clamped: points beyond it still shape the curve inside it.
    const double t = span > 0.0 ? (p[0] - x0) / span : 0.0;
    opacity.push_back({t, p[1], std::clamp(p[2], 1e-6, 1.0 - 1e-6), p[3]});
  }
  if (opacity.empty()) opacity = {{0.0, 0.0, 0.5, 0.0}, {1.0, 1.0, 0.5, 0.0}};  // ParaView's default ramp
  // Where the function changes: every colour and opacity position, and within an interval that is
  // not linear, kPiecesPerInterval pieces.
  std::vector<double> knots{0.0, 1.0};
  for (const ColorPoint& p : color) knots.push_back(p.t);
  for (const OpacityPoint& p : opacity)
    if (p.t > 0.0 && p.t < 1.0) knots.push_back(p.t);
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end()), knots.end());
  const bool curved_color = space != Space::kRgb && space != Space::kStep;
  std::vector<double> ts;
  auto add = [&ts](double t) {
    if (ts.empty() || t > ts.back()) ts.push_back(t);
  };
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const double a = knots[i], b = knots[i + 1];
    add(a);
    // Within an interval the opacity curve is monotone (ParaView's curve stays between its ends),
    // so equal ends mean a constant extinction; otherwise sigma = -ln(1 - opacity) / D bends.
    const bool curved = curved_color || opacityAt(opacity, a) != opacityAt(opacity, b);
    if (curved)
      for (int k = 1; k < kPiecesPerInterval; ++k) add(a + (b - a) * k / kPiecesPerInterval);
    // A step holds the left colour up to just before the next point.
    if (space == Space::kStep && b - a > 1e-6) add(b - 1e-9);
  }
  add(knots.back());
  std::vector<TfPoint> points;
  for (double t : ts) {
    Rgb c = colorAt(space, color, t);
    if (space == Space::kStep && t < 1.0) {
      // The colour of the last point at or before t.
      const auto it = std::upper_bound(color.begin(), color.end(), t, [](double x, const ColorPoint& q) { return x < q.t; });
      c = it == color.begin() ? color.front().c : (it - 1)->c;
    }
    points.push_back({t, c[0], c[1], c[2], extinction(opacityAt(opacity, t), unit_distance)});
  }
  return TransferFunction(std::move(points));
}

ParaViewColorMap toParaView(const TransferFunction& tf, double unit_distance) {
  ParaViewColorMap map;
  for (const TfPoint& p : tf.points()) {
    map.rgb_points.insert(map.rgb_points.end(), {p.t, p.r, p.g, p.b});
    map.opacity_points.insert(map.opacity_points.end(), {p.t, -std::expm1(-p.sigma * unit_distance), 0.5, 0.0});
  }
  return map;
}

namespace {

// The published control points: ParaView's presets (Cool to Warm, Grayscale, Jet) and
// matplotlib's viridis at every 32nd of its 256 colours (and the last), interpolated in CIELAB.
const std::vector<ParaViewColorMap>& presets() {
  static const std::vector<ParaViewColorMap> all{
      {"Cool to Warm", "Diverging",
       {0.0, 0.231373, 0.298039, 0.752941, 0.5, 0.865003, 0.865003, 0.865003, 1.0, 0.705882, 0.0156863, 0.14902},
       {}},
      {"Grayscale", "RGB", {0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0}, {}},
      {"Jet", "RGB",
       {-1.0, 0.0, 0.0, 0.5625, -0.777778, 0.0, 0.0, 1.0, -0.269841, 0.0, 1.0, 1.0, -0.015873, 0.5, 1.0, 0.5,
        0.238095, 1.0, 1.0, 0.0, 0.746032, 1.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0},
       {}},
      {"Viridis (matplotlib)", "Lab",
       {0.0 / 255, 0.267004, 0.004874, 0.329415, 32.0 / 255, 0.278826, 0.175490, 0.483397,
        64.0 / 255, 0.229739, 0.322361, 0.545706, 96.0 / 255, 0.172719, 0.448791, 0.557885,
        128.0 / 255, 0.127568, 0.566949, 0.550556, 160.0 / 255, 0.157851, 0.683765, 0.501686,
        192.0 / 255, 0.369214, 0.788888, 0.382914, 224.0 / 255, 0.678489, 0.863742, 0.189503,
        255.0 / 255, 0.993248, 0.906157, 0.143936},
       {}},
  };
  return all;
}

}  // namespace

const ParaViewColorMap* paraViewPreset(const std::string& name) {
  for (const ParaViewColorMap& m : presets())
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<std::string> paraViewPresetNames() {
  std::vector<std::string> names;
  for (const ParaViewColorMap& m : presets()) names.push_back(m.name);
  return names;
}

}  // namespace pvr
