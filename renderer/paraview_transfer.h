// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Transfer functions as ParaView keeps them, turned into pvr's (transfer_function.h):
//  - its colormap JSON, what the Color Map Editor exports and ParaView's presets are: an array of
//    presets (the first is taken) or one object with "RGBPoints" (x r g b, repeated), optionally
//    "Points" (the scalar opacity: x opacity midpoint sharpness, repeated), "ColorSpace" (RGB, Lab
//    or CIELAB, Diverging, HSV, Step), "NanColor" and "Name";
//  - its XML presets: <ColorMap space="..."><Point x= o= r= g= b=/>...</ColorMap>, in a
//    <ColorMaps> list or alone (the first map is taken).
// Positions are relative: x runs from the first colour point to the last, and pvr maps that span
// over the scalar range it renders (--range, or the data's), as ParaView rescales a preset to its
// data. Opacity has ParaView's meaning, that of a slab `unit_distance` thick (the Scalar Opacity
// Unit Distance), so the extinction is σ = −ln(1 − opacity) / unit_distance (opacity 1 gives
// TransferFunction::kMaxSigma). Without opacity points the opacity ramps from 0 to 1 over the
// span, ParaView's default. Colours between points follow the colour space, opacities ParaView's
// midpoint and sharpness curve: where either is not linear in RGB and σ, the interval is cut into
// 16 linear pieces. NanColor is read and not used (the readers refuse NaN scalars).
// Errors throw TransferFunctionError naming the file and, for JSON, the line.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "renderer/transfer_function.h"

namespace pvr {

// One ParaView colour map: positions and values as the files hold them.
struct ParaViewColorMap {
  std::string name;
  std::string color_space = "RGB";
  std::vector<double> rgb_points;      // x r g b, ...
  std::vector<double> opacity_points;  // x opacity midpoint sharpness, ...; may be empty
};

ParaViewColorMap readParaViewJson(const std::filesystem::path& path);
ParaViewColorMap readParaViewXml(const std::filesystem::path& path);
// `where` names the source in errors. Throws TransferFunctionError.
TransferFunction fromParaView(const ParaViewColorMap& map, double unit_distance, const std::string& where);

// pvr's transfer function as ParaView holds one: its colours as RGB points, its extinction as the
// opacity of a slab `unit_distance` thick (1 - exp(-sigma * unit_distance)) at its control points
// (exact there; between them ParaView's curve is linear in opacity, pvr's in sigma).
ParaViewColorMap toParaView(const TransferFunction& tf, double unit_distance);

// ParaView's presets by name ("Cool to Warm", "Viridis (matplotlib)", "Grayscale", "Jet"), or null.
const ParaViewColorMap* paraViewPreset(const std::string& name);
std::vector<std::string> paraViewPresetNames();

}  // namespace pvr
