// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Image writers. stb_image_write's implementation is compiled once, in stb_image_write_impl.cpp.
#include "renderer/image.h"

#include <stb/stb_image_write.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

namespace pvr {
namespace {

std::uint8_t toByte(float v) {
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return 255;
  return static_cast<std::uint8_t>(std::lround(v * 255.0f));
}

}  // namespace

std::optional<Background> parseBackground(std::string_view text) {
  if (text == "black") return Background{};
  if (text == "white") return Background{false, {1.0f, 1.0f, 1.0f}};
  if (text == "transparent") return Background{true, {0.0f, 0.0f, 0.0f}};
  Background b;
  for (int c = 0; c < 3; ++c) {
    const size_t comma = text.find(',');
    if ((c < 2) != (comma != std::string_view::npos)) return std::nullopt;
    const std::string_view part = text.substr(0, comma);
    float v = 0.0f;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (ec != std::errc() || end != part.data() + part.size() || !(v >= 0.0f && v <= 1.0f)) return std::nullopt;
    b.rgb[c] = v;
    text = comma == std::string_view::npos ? std::string_view() : text.substr(comma + 1);
  }
  return b;
}

namespace {

// A pixel's colour over the background, premultiplied colour plus what shows through.
float over(const float* rgba, int c, const Background& background) {
  return background.rgb[c] == 0.0f ? rgba[c] : rgba[c] + (1.0f - rgba[3]) * background.rgb[c];
}

}  // namespace

std::vector<std::uint8_t> Image::encodePng(const Background& background) const {
  if (_width < 1 || _height < 1) throw ImageError("cannot encode an empty image as PNG");
  const int channels = background.transparent ? 4 : 3;
  std::vector<std::uint8_t> bytes(static_cast<size_t>(_width) * _height * channels);
  for (size_t i = 0, n = static_cast<size_t>(_width) * _height; i < n; ++i) {
    const float* p = &_rgba[i * 4];
    std::uint8_t* out = &bytes[i * channels];
    if (background.transparent) {  // PNG's alpha is not premultiplied
      for (int c = 0; c < 3; ++c) out[c] = p[3] > 0.0f ? toByte(p[c] / p[3]) : 0;
      out[3] = toByte(p[3]);
    } else {
      for (int c = 0; c < 3; ++c) out[c] = toByte(over(p, c, background));
    }
  }
  std::vector<std::uint8_t> png;
  const auto append = [](void* context, void* data, int size) {
    auto* to = static_cast<std::vector<std::uint8_t>*>(context);
    to->insert(to->end(), static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + size);
  };
  if (!stbi_write_png_to_func(append, &png, _width, _height, channels, bytes.data(), _width * channels))
    throw ImageError("cannot encode the image as PNG");
  return png;
}

void Image::writePng(const std::filesystem::path& path, const Background& background) const {
  if (_width < 1 || _height < 1) throw ImageError(path.string() + ": empty image");
  const std::vector<std::uint8_t> png = encodePng(background);
  writeAtomically(path, [&](std::ostream& out) { out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size())); });
}

void Image::writePfm(const std::filesystem::path& path, const Background& background) const {
  if (_width < 1 || _height < 1) throw ImageError(path.string() + ": empty image");
  writeAtomically(path, [&](std::ostream& out) {
    // Negative scale = little-endian samples.
    out << "PF\n" << _width << " " << _height << "\n-1.0\n";
    std::vector<float> row(static_cast<size_t>(_width) * 3);
    for (int y = _height - 1; y >= 0; --y) {
      for (int x = 0; x < _width; ++x) {
        for (int c = 0; c < 3; ++c) row[x * 3 + c] = background.transparent ? pixel(x, y)[c] : over(pixel(x, y), c, background);
      }
      if constexpr (std::endian::native == std::endian::big) {
        for (float& f : row) {
          const std::uint32_t u = std::bit_cast<std::uint32_t>(f);
          f = std::bit_cast<float>((u >> 24) | ((u >> 8) & 0xff00u) | ((u << 8) & 0xff0000u) | (u << 24));
        }
      }
      out.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size() * sizeof(float)));
    }
  });
}

bool sameBits(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() && a.data().size() == b.data().size() &&
         std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(float)) == 0;
}

namespace {

}  // namespace

namespace {

// The values of a width x height image (rows top to bottom, `components` floats a pixel) in VTK's
// row order, bottom row first.
std::vector<float> bottomRowFirst(const float* values, int width, int height, int components) {
  const size_t row = static_cast<size_t>(width) * components;
  std::vector<float> out;
  out.reserve(row * height);
  for (int y = height - 1; y >= 0; --y) out.insert(out.end(), values + static_cast<size_t>(y) * row, values + (y + 1) * row);
  return out;
}

}  // namespace

void Image::writeVti(const std::filesystem::path& path, std::span<const PixelArray> arrays) const {
  if (_width < 1 || _height < 1) throw ImageError(path.string() + ": empty image");
  for (const PixelArray& a : arrays)
    if (a.values.size() != static_cast<size_t>(_width) * _height)
      throw ImageError(path.string() + ": array '" + a.name + "' has " + std::to_string(a.values.size()) +
                       " values for " + std::to_string(static_cast<size_t>(_width) * _height) + " pixels");
  const std::string extent = "0 " + std::to_string(_width - 1) + " 0 " + std::to_string(_height - 1) + " 0 0";
  writeAtomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "  <ImageData WholeExtent=\"" << extent << "\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
        << "    <Piece Extent=\"" << extent << "\">\n"
        << "      <PointData Scalars=\"RGBA\">\n"
        << "        <DataArray type=\"Float32\" Name=\"RGBA\" NumberOfComponents=\"4\" format=\"binary\">\n"
        << vtkBinaryBlock<float>(bottomRowFirst(_rgba.data(), _width, _height, 4)) << "\n"
        << "        </DataArray>\n";
    for (const PixelArray& a : arrays)
      out << "        <DataArray type=\"Float32\" Name=\"" << a.name << "\" NumberOfComponents=\"1\" format=\"binary\">\n"
          << vtkBinaryBlock<float>(bottomRowFirst(a.values.data(), _width, _height, 1)) << "\n"
          << "        </DataArray>\n";
    out << "      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
  });
}

std::string imageExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void Image::write(const std::filesystem::path& path, const Background& background) const {
  const std::string ext = imageExtension(path);
  if (ext == ".png") return writePng(path, background);
  if (ext == ".pfm") return writePfm(path, background);
  if (ext == ".vti") return writeVti(path);
  throw ImageError(path.string() + ": unknown image format '" + ext + "' (expected .png, .pfm or .vti)");
}

double maxDifference(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (size_t i = 0; i < a.data().size(); ++i)
    worst = std::max(worst, std::abs(static_cast<double>(a.data()[i]) - b.data()[i]));
  return worst;
}

}  // namespace pvr
