// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Error against run time (pvr --error-report): one view rendered with every integrator setting
// and compared, pixel by pixel and channel by channel (R, G, B, A, premultiplied), with a converged
// reference: exact integration with the tight-tolerance quadrature of "exact-reference", in double
// precision, without early ray termination. For each setting the report keeps the median render
// time of a few renders, the RMSE and the maximum absolute error per channel. Writers give a text
// table and CSV (scripts/plot_error_report.py draws the chart of error against time from it).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/integrator.h"
#include "renderer/mesh/tet_mesh.h"
#include "renderer/transfer_function.h"

namespace pvr {

struct ErrorSetting {
  IntegratorSpec integrator;
  double ert = 1.0;
  std::string name() const;  // e.g. "samples:4 ert=0.99"
};

// midpoint, samples:1, 2, 4, 8, 16 and exact, each with ert = 1 (off) and ert = `ert_on`, then
// adaptive for tolerances 1e-2 ... 1e-6 (ert = 1).
std::vector<ErrorSetting> defaultErrorSettings(double ert_on = 0.99);

// The converged reference: exact-reference, ert 1.
ErrorSetting referenceSetting();

struct ChannelErrors {
  std::array<double, 4> rmse{};     // R, G, B, A
  std::array<double, 4> max_abs{};  // R, G, B, A
  double worstRmse() const { return *std::max_element(rmse.begin(), rmse.end()); }
};

// Over all pixels; throws std::invalid_argument when the sizes differ.
ChannelErrors imageErrors(const Image& image, const Image& reference);

struct ErrorRow {
  ErrorSetting setting;
  double time_s = 0.0;  // median of the renders
  std::int64_t samples = 0;
  std::int64_t terminated_rays = 0;
  ChannelErrors errors;
  // adaptive only (else zero): the largest and the mean of the pixels' reported error bounds, the
  // shares of segments that took the corrected and the exact rule, and the pixel channels whose measured error
  // exceeds their reported bound by more than float rounding (2e-7): zero when the bound holds.
  double bound_max = 0.0, bound_mean = 0.0, corrected_share = 0.0, exact_share = 0.0;
  std::int64_t over_bound = 0;
};

struct ErrorReport {
  int width = 0, height = 0;
  ErrorRow reference;  // compared with itself (zero error) from a second render
  std::vector<ErrorRow> rows;
};

// Renders the reference, then every setting `repeats` (>= 1) times, full frame.
// range: the transfer function's scalar range (default the mesh's; give the whole mesh's when
// `mesh` is the part of it the transfer function can see).
ErrorReport runErrorReport(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf,
                           std::span<const ErrorSetting> settings, int repeats, bool convex,
                           std::optional<ValueRange> range = std::nullopt);

std::string errorReportTable(const ErrorReport& report);
std::string errorReportCsv(const ErrorReport& report);

}  // namespace pvr
