// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Renders the settings, measures their error, writes table, CSV and plot.
#include "apps/error_report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "renderer/render.h"

namespace pvr {
namespace {

struct Timed {
  RenderResult result;
  double time_s;
};

Timed renderTimed(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf, const ErrorSetting& setting,
                  int repeats, bool convex, std::optional<ValueRange> range) {
  RenderOptions options;
  options.range = range;
  options.integrator = setting.integrator;
  options.ert = setting.ert;
  options.convex = convex;
  std::vector<double> times;
  Timed out{};
  for (int k = 0; k < std::max(1, repeats); ++k) {
    const auto start = std::chrono::steady_clock::now();
    RenderResult r = render(mesh, camera, tf, options, PixelSet::fullFrame(camera.width(), camera.height()));
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (k == 0) out.result = std::move(r);
  }
  std::sort(times.begin(), times.end());
  const size_t n = times.size();
  out.time_s = n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
  return out;
}

std::string format(const char* fmt, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, x);
  return buffer;
}

ErrorRow rowOf(const ErrorSetting& setting, const Timed& timed, const Image& reference) {
  const RenderResult& r = timed.result;
  ErrorRow row{setting, timed.time_s, r.stats.samples, r.stats.terminated_rays, imageErrors(r.image, reference)};
  if (!r.error_bounds.empty()) {
    double sum = 0.0;
    for (size_t i = 0; i < r.image.data().size(); ++i) {
      const double error = std::abs(static_cast<double>(r.image.data()[i]) - reference.data()[i]);
      row.over_bound += error > r.error_bounds[i / 4] + 2e-7;
    }
    for (float b : r.error_bounds) sum += b;
    row.bound_max = r.stats.error_bound_max;
    row.bound_mean = r.stats.rays > 0 ? sum / static_cast<double>(r.stats.rays) : 0.0;
    row.exact_share = r.stats.samples > 0 ? static_cast<double>(r.stats.exact_segments) / r.stats.samples : 0.0;
    row.corrected_share = r.stats.samples > 0 ? static_cast<double>(r.stats.corrected_segments) / r.stats.samples : 0.0;
  }
  return row;
}

}  // namespace

std::string ErrorSetting::name() const {
  return integrator.name() + (ert < 1.0 ? " ert=" + format("%g", ert) : std::string(" ert=1"));
}

std::vector<ErrorSetting> defaultErrorSettings(double ert_on) {
  std::vector<IntegratorSpec> specs{IntegratorSpec::parse("midpoint")};
  for (int n : {1, 2, 4, 8, 16}) specs.push_back(IntegratorSpec::parse("samples:" + std::to_string(n)));
  specs.push_back(IntegratorSpec::parse("exact"));
  std::vector<ErrorSetting> settings;
  for (const IntegratorSpec& spec : specs) {
    settings.push_back({spec, 1.0});
    settings.push_back({spec, ert_on});
  }
  for (double tolerance : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
    IntegratorSpec adaptive = IntegratorSpec::parse("adaptive");
    adaptive.tolerance = tolerance;
    settings.push_back({adaptive, 1.0});
  }
  return settings;
}

ErrorSetting referenceSetting() { return {IntegratorSpec::parse("exact-reference"), 1.0}; }

ChannelErrors imageErrors(const Image& image, const Image& reference) {
  if (image.width() != reference.width() || image.height() != reference.height())
    throw std::invalid_argument("imageErrors: images of different sizes");
  ChannelErrors e;
  std::array<double, 4> sum{};
  const auto& a = image.data();
  const auto& b = reference.data();
  for (size_t i = 0; i < a.size(); i += 4) {
    for (int c = 0; c < 4; ++c) {
      const double d = static_cast<double>(a[i + c]) - static_cast<double>(b[i + c]);
      sum[c] += d * d;
      e.max_abs[c] = std::max(e.max_abs[c], std::abs(d));
    }
  }
  const double pixels = std::max<double>(1.0, static_cast<double>(a.size() / 4));
  for (int c = 0; c < 4; ++c) e.rmse[c] = std::sqrt(sum[c] / pixels);
  return e;
}

ErrorReport runErrorReport(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf,
                           std::span<const ErrorSetting> settings, int repeats, bool convex,
                           std::optional<ValueRange> range) {
  ErrorReport report;
  report.width = camera.width();
  report.height = camera.height();
  // The reference is rendered once for the comparisons and timed over `repeats` more renders;
  // its own row compares a second render with the first (zero unless rendering is not deterministic).
  const ErrorSetting ref = referenceSetting();
  const Timed first = renderTimed(mesh, camera, tf, ref, 1, convex, range);
  const Timed again = renderTimed(mesh, camera, tf, ref, repeats, convex, range);
  report.reference = rowOf(ref, again, first.result.image);
  for (const ErrorSetting& s : settings)
    report.rows.push_back(rowOf(s, renderTimed(mesh, camera, tf, s, repeats, convex, range), first.result.image));
  return report;
}

std::string errorReportTable(const ErrorReport& report) {
  std::string out = "setting                             time_s    samples     rmse_r    rmse_g    rmse_b    rmse_a"
                    "     max_r     max_g     max_b     max_a  bound_max corrected   exact over_bound\n";
  auto line = [&](const ErrorRow& row, const std::string& name) {
    char buffer[400];
    std::snprintf(buffer, sizeof buffer, "%-34s %7.3f %10lld  %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e",
                  name.c_str(), row.time_s, static_cast<long long>(row.samples), row.errors.rmse[0],
                  row.errors.rmse[1], row.errors.rmse[2], row.errors.rmse[3], row.errors.max_abs[0],
                  row.errors.max_abs[1], row.errors.max_abs[2], row.errors.max_abs[3]);
    out += buffer;
    if (row.setting.integrator.kind == IntegratorSpec::Kind::kAdaptive) {
      std::snprintf(buffer, sizeof buffer, "  %9.2e %8.1f%% %6.1f%% %10lld", row.bound_max, 100.0 * row.corrected_share,
                    100.0 * row.exact_share, static_cast<long long>(row.over_bound));
      out += buffer;
    }
    out += '\n';
  };
  line(report.reference, "reference (" + report.reference.setting.name() + ")");
  for (const ErrorRow& row : report.rows) line(row, row.setting.name());
  return out;
}

std::string errorReportCsv(const ErrorReport& report) {
  std::string out =
      "setting,integrator,ert,width,height,time_s,samples,terminated_rays,rmse_r,rmse_g,rmse_b,rmse_a,max_r,max_g,"
      "max_b,max_a,bound_max,bound_mean,corrected_share,exact_share,over_bound\n";
  auto line = [&](const ErrorRow& row, const std::string& name) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, "%s,%s,%.17g,%d,%d,%.6f,%lld,%lld", name.c_str(),
                  row.setting.integrator.name().c_str(), row.setting.ert, report.width, report.height, row.time_s,
                  static_cast<long long>(row.samples), static_cast<long long>(row.terminated_rays));
    out += buffer;
    for (const auto* values : {&row.errors.rmse, &row.errors.max_abs}) {
      for (double v : *values) {
        std::snprintf(buffer, sizeof buffer, ",%.6e", v);
        out += buffer;
      }
    }
    std::snprintf(buffer, sizeof buffer, ",%.6e,%.6e,%.6f,%.6f,%lld", row.bound_max, row.bound_mean, row.corrected_share,
                  row.exact_share, static_cast<long long>(row.over_bound));
    out += buffer;
    out += '\n';
  };
  line(report.reference, "reference");
  for (const ErrorRow& row : report.rows) line(row, row.setting.name());
  return out;
}

}  // namespace pvr
