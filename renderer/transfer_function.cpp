// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Transfer function evaluation, presets and the text reader.
#include "renderer/transfer_function.h"

#include "renderer/paraview_transfer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace pvr {
namespace {

// A value for a message: short and exact enough to find in the file.
std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// Point i (0-based) against the rules of the text format; `previous` is point i - 1 (null for
// the first). "" when it is fine, else what is wrong, prefixed with "point N: ".
std::string checkPoint(size_t i, const TfPoint& p, const TfPoint* previous) {
  const std::string at = "point " + std::to_string(i + 1) + ": ";
  if (!(p.t >= 0.0 && p.t <= 1.0)) return at + "t must be in [0, 1], got " + number(p.t);
  for (double c : {p.r, p.g, p.b}) {
    if (!(c >= 0.0 && c <= 1.0)) return at + "colour components must be in [0, 1], got " + number(c);
  }
  if (!(p.sigma >= 0.0 && p.sigma <= TransferFunction::kMaxSigma)) {
    return at + "sigma must be in [0, 1e15], got " + number(p.sigma);
  }
  if (previous && !(p.t > previous->t)) return at + "t must increase strictly (previous " + number(previous->t) + ")";
  return "";
}

std::string checkPoints(const std::vector<TfPoint>& points) {
  if (points.empty()) return "no control points";
  for (size_t i = 0; i < points.size(); ++i) {
    if (std::string problem = checkPoint(i, points[i], i > 0 ? &points[i - 1] : nullptr); !problem.empty()) return problem;
  }
  return "";
}

// First point at or after t among points [from, last], t inside the points' span.
size_t pointAtOrAfter(const TfPoint* p, size_t from, size_t last, double t) {
  return static_cast<size_t>(std::lower_bound(p + from, p + last, t, [](const TfPoint& q, double x) { return q.t < x; }) - p);
}

// Piecewise-linear ramps given separately for colour and opacity, merged on the union of their knots.
struct Knot {
  double t, a, b, c;
};
double rampAt(const std::vector<Knot>& ramp, double t, int channel) {
  auto value = [channel](const Knot& k) { return channel == 0 ? k.a : (channel == 1 ? k.b : k.c); };
  if (t <= ramp.front().t) return value(ramp.front());
  for (size_t i = 1; i < ramp.size(); ++i) {
    if (t <= ramp[i].t) {
      const double w = (t - ramp[i - 1].t) / (ramp[i].t - ramp[i - 1].t);
      return (1.0 - w) * value(ramp[i - 1]) + w * value(ramp[i]);
    }
  }
  return value(ramp.back());
}

TransferFunction merged(const std::vector<Knot>& colour, const std::vector<Knot>& opacity) {
  std::set<double> ts;
  for (const Knot& k : colour) ts.insert(k.t);
  for (const Knot& k : opacity) ts.insert(k.t);
  std::vector<TfPoint> points;
  for (double t : ts) {
    points.push_back({t, rampAt(colour, t, 0), rampAt(colour, t, 1), rampAt(colour, t, 2), rampAt(opacity, t, 0)});
  }
  return TransferFunction(std::move(points));
}

}  // namespace

TransferFunction::TransferFunction(std::vector<TfPoint> points) : _points(std::move(points)) {
  const std::string problem = checkPoints(_points);
  if (!problem.empty()) throw std::invalid_argument("TransferFunction: " + problem);
}

std::vector<std::string> TransferFunction::presetNames() { return {"default", "scene"}; }

TransferFunction TransferFunction::preset(const std::string& name) {
  if (name == "default") {
    const std::vector<Knot> colour = {{0.0, 0, 0, 1}, {0.25, 0, 1, 1}, {0.5, 0, 1, 0}, {0.75, 1, 1, 0}, {1.0, 1, 0, 0}};
    const std::vector<Knot> opacity = {{0.0, 0, 0, 0}, {0.05, 0.02, 0, 0}, {0.25, 0.10, 0, 0}, {1.0, 0.60, 0, 0}};
    return merged(colour, opacity);
  }
  if (name == "scene") {
    // The same colours, ten times denser: the reference ramp is made for the CFD data sets, whose
    // rays run tens of units through the mesh; the built-in scene is one unit across.
    return preset("default").scaledExtinction(10.0);
  }
  throw TransferFunctionError("unknown transfer function preset '" + name + "' (known: default, scene)");
}

TransferFunction TransferFunction::load(const std::string& preset_or_path, double opacity_unit_distance) {
  const auto names = presetNames();
  if (std::find(names.begin(), names.end(), preset_or_path) != names.end()) return preset(preset_or_path);
  if (const ParaViewColorMap* map = paraViewPreset(preset_or_path))
    return fromParaView(*map, opacity_unit_distance, "preset '" + preset_or_path + "'");
  std::error_code ec;
  if (!std::filesystem::exists(preset_or_path, ec)) {
    std::string known;
    for (const std::string& n : names) known += n + ", ";
    for (const std::string& n : paraViewPresetNames()) known += "'" + n + "', ";
    throw TransferFunctionError(preset_or_path + ": neither a transfer function preset (" + known.substr(0, known.size() - 2) +
                                ") nor an existing file");
  }
  std::string extension = std::filesystem::path(preset_or_path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (extension == ".json") return fromParaView(readParaViewJson(preset_or_path), opacity_unit_distance, preset_or_path);
  if (extension == ".xml") return fromParaView(readParaViewXml(preset_or_path), opacity_unit_distance, preset_or_path);
  return readFile(preset_or_path);
}

TransferFunction TransferFunction::readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TransferFunctionError(path.string() + ": cannot open transfer function file");
  std::vector<TfPoint> points;
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    throw TransferFunctionError(path.string() + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    for (std::string token; fields >> token;) tokens.push_back(token);  // '\r' of CRLF counts as space
    if (tokens.empty()) continue;
    if (tokens.size() != 5)
      fail("expected 5 numbers 't r g b sigma', found " + std::to_string(tokens.size()) + " fields");
    double v[5];
    for (int i = 0; i < 5; ++i) {
      size_t used = 0;
      try {
        v[i] = std::stod(tokens[i], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != tokens[i].size() || !std::isfinite(v[i]))
        fail("field " + std::to_string(i + 1) + ": not a finite number: '" + tokens[i] + "'");
    }
    const TfPoint p{v[0], v[1], v[2], v[3], v[4]};
    // Checked against its predecessor here, so the message names its line.
    const std::string problem = checkPoint(points.size(), p, points.empty() ? nullptr : &points.back());
    if (!problem.empty()) fail(problem.substr(problem.find(": ") + 2));
    points.push_back(p);
  }
  if (points.empty()) throw TransferFunctionError(path.string() + ": no control points (lines 't r g b sigma')");
  return TransferFunction(std::move(points));
}

TfSample TransferFunction::atNormalized(double t) const {
  const TfPoint* p = _points.data();
  const size_t n = _points.size();
  if (t <= p[0].t) return {p[0].r, p[0].g, p[0].b, p[0].sigma};
  if (t >= p[n - 1].t) return {p[n - 1].r, p[n - 1].g, p[n - 1].b, p[n - 1].sigma};
  const size_t i = pointAtOrAfter(p, 1, n - 1, t);
  const TfPoint& a = p[i - 1];
  const TfPoint& b = p[i];
  const double w = (t - a.t) / (b.t - a.t);
  const double u = 1.0 - w;
  return {u * a.r + w * b.r, u * a.g + w * b.g, u * a.b + w * b.b, u * a.sigma + w * b.sigma};
}

TransferFunction TransferFunction::scaledExtinction(double factor) const {
  std::vector<TfPoint> points = _points;
  for (TfPoint& p : points) {
    p.sigma *= factor;
    if (!(p.sigma >= 0.0 && p.sigma <= kMaxSigma)) {
      throw TransferFunctionError("scaling the extinction by " + number(factor) + " gives sigma " + number(p.sigma) +
                                  ", outside [0, 1e15]");
    }
  }
  return TransferFunction(std::move(points));
}

ScalarTransfer::ScalarTransfer(const TransferFunction& tf, ValueRange range)
    : _points(tf.points().begin(), tf.points().end()), _range(range) {
  const double span = range.max - range.min;
  _scale = span > 0.0 ? 1.0 / span : 0.0;
  // Bucket b covers t in [b / kBuckets, (b + 1) / kBuckets): start the scan at the first point
  // with t >= b / kBuckets (never index 0, the caller has handled t <= p[0].t).
  _lines.assign(_points.size(), PieceLine{});
  for (size_t i = 1; i < _points.size(); ++i) {
    const TfPoint& a = _points[i - 1];
    const TfPoint& b = _points[i];
    const double inv = 1.0 / (b.t - a.t);  // points are strictly increasing in t
    _lines[i] = {a.t, a.r, a.g, a.b, a.sigma, (b.r - a.r) * inv, (b.g - a.g) * inv, (b.b - a.b) * inv, (b.sigma - a.sigma) * inv};
  }
  _bucket.resize(kBuckets + 1);
  for (size_t b = 0, i = 1; b <= kBuckets; ++b) {
    const double t0 = static_cast<double>(b) / kBuckets;
    while (i + 1 < _points.size() && _points[i].t < t0) ++i;
    _bucket[b] = i;
  }
  _breakpoints.push_back(range.min);
  if (span > 0.0) {
    for (const TfPoint& p : tf.points()) {
      const double s = range.min + p.t * span;
      if (s > _breakpoints.back() && s < range.max) _breakpoints.push_back(s);
    }
    _breakpoints.push_back(range.max);
  }
  // Fine buckets: clean when no control point (nor range end) lies in the bucket or within a
  // margin of it, which absorbs the rounding of s -> t.
  _fine_piece.assign(kFineBuckets, 0);
  _fine_breaks.assign(kFineBuckets, -1);
  if (span > 0.0 && _points.size() < 100) {
    constexpr double kMargin = 1e-9;
    for (int k = 1; k + 1 < kFineBuckets; ++k) {
      const double t0 = static_cast<double>(k) / kFineBuckets, t1 = static_cast<double>(k + 1) / kFineBuckets;
      bool clean = t0 > _points.front().t + kMargin && t1 < _points.back().t - kMargin;
      for (const TfPoint& p : _points) clean &= !(p.t >= t0 - kMargin && p.t <= t1 + kMargin);
      if (!clean) continue;
      size_t i = 1;
      while (_points[i].t < t0) ++i;
      _fine_piece[k] = static_cast<std::int16_t>(i);
      int below = 0;
      for (double b : _breakpoints) below += (b - range.min) * _scale < t0;
      _fine_breaks[k] = static_cast<std::int8_t>(below);
    }
  }
}

}  // namespace pvr
