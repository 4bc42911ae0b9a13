// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// What the browser viewer of `pvr --serve` asks for: the view, preview or full size, the
// transfer function (a colour map, an opacity curve and the scalar range) and the integrator.
// The viewer sends JSON objects that change some of these fields:
//     {"seq": 12, "view": [30, 20, 1.5], "preview": true}
//     {"seq": 13, "colormap": "Jet", "opacity": [[0, 0], [0.4, 0.1], [1, 0.8]], "range": [0.2, 0.9]}
//     {"seq": 14, "integrator": "exact", "regions": true}
// and every field is checked before any is taken: a message with one bad field changes nothing.
// "range": null goes back to the data's range, "opacity": [] and "colormap": "" to the transfer
// function pvr started with. The same text format carries the whole state from rank 0 to the
// other ranks (encode() writes every field, applyMessage() reads it back), so every rank renders the
// same frame.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/camera.h"
#include "renderer/integrator.h"
#include "renderer/transfer_function.h"

namespace pvr_app {

class ViewerMessageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ViewerState {
  static constexpr std::size_t kMaxOpacityPoints = 64;
  static constexpr double kMaxZoom = 1000.0;

  std::int64_t seq = 0;  // the viewer's number of the request this state answers
  pvr::ViewAngles view;
  bool preview = false;  // a reduced frame while the mouse moves
  std::string colormap;  // a ParaView preset name; "" = the transfer function pvr started with
  std::vector<std::array<double, 2>> opacity;  // (x, opacity), x increasing in [0, 1]; empty = as started
  std::optional<pvr::ValueRange> range;        // empty = the data's
  std::string integrator = "midpoint";         // as --integrator takes it
  bool regions = false;                        // send the ranks' regions with each frame
};

// Changes `state` by one message; throws ViewerMessageError (and leaves `state` as it was) when
// the text is not a JSON object of known, valid fields.
void applyMessage(ViewerState& state, std::string_view message);
// Every field, in the message format.
std::string encode(const ViewerState& state);

// The colour maps a viewer may choose ("" first: as started).
std::vector<std::string> viewerColormaps();
// The state's transfer function: the colours of its colour map (or of `start`), its opacity curve
// (or that of `start`) with ParaView's meaning for a slab `unit_distance` thick.
pvr::TransferFunction viewerTransfer(const ViewerState& state, const pvr::TransferFunction& start,
                                     double unit_distance);
// The opacity curve of `start` as the viewer edits it: (t, 1 - exp(-sigma * unit_distance)) at
// its control points.
std::vector<std::array<double, 2>> opacityCurve(const pvr::TransferFunction& start, double unit_distance);

}  // namespace pvr_app
