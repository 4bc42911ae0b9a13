// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Byte-level encodings of VTK XML data arrays: base64 and the block header VTK puts in front of
// binary data. Uncompressed data is [N][N bytes]; compressed data is [blocks][block size][last
// block size][compressed size of each block][compressed blocks], each header integer UInt32 or
// UInt64 (header_type) in the file's byte order, each block a zlib stream, a raw LZ4 block or an
// .xz stream (vtkZLibDataCompressor, vtkLZ4DataCompressor, vtkLZMADataCompressor).
//
// VTK base64-encodes the header and the data either in one stream or (compressed) as two streams,
// each padded. The decoder here accepts padding at any quad boundary, so both layouts decode to
// the same byte sequence and the block logic never needs to know which one it got.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace pvr::io {

// Source of bytes for one array, positioned at the start of its header.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Appends exactly n bytes to out, or returns false if the input ends first.
  virtual bool read(size_t n, std::string& out) = 0;
};

class RawSource final : public ByteSource {
 public:
  RawSource(std::string_view bytes, size_t offset) : _bytes(bytes), _pos(offset) {}
  bool read(size_t n, std::string& out) override;

 private:
  std::string_view _bytes;
  size_t _pos;
};

// Decodes on demand; skips whitespace; throws std::runtime_error on a non-base64 character.
class Base64Source final : public ByteSource {
 public:
  Base64Source(std::string_view text, size_t offset) : _text(text), _pos(offset) {}
  bool read(size_t n, std::string& out) override;

 private:
  bool decodeQuad();  // appends 1..3 bytes to _pending; false at the end of the text
  std::string_view _text;
  size_t _pos;
  std::string _pending;
};

// VTK XML's compressors: vtkZLibDataCompressor, vtkLZ4DataCompressor, vtkLZMADataCompressor.
enum class Compressor { kNone, kZlib, kLz4, kLzma };

struct BlockHeader {
  int header_bytes = 4;  // 4: UInt32, 8: UInt64
  bool little_endian = true;
  Compressor compressor = Compressor::kNone;
};

// The payload of one array (after its header, decompressed), which must be exactly
// `expected_bytes` long (what the array's count and type need). Throws std::runtime_error naming
// what was short or corrupt. The sizes the headers declare are compared with `expected_bytes`
// before anything is read or decompressed; zlib and LZMA output grows only as the decoder
// produces it, and an LZ4 block may claim at most 255 times its size: a lying header costs no
// more memory than a small multiple of the bytes behind it.
std::string readArrayPayload(ByteSource& source, const BlockHeader& header, std::uint64_t expected_bytes);

std::string encodeBase64(std::string_view bytes);  // for writers and tests

}  // namespace pvr::io
