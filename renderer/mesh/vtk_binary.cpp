// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Base64 decoding that tolerates padding between streams, VTK's block header, and the blocks of
// its three compressors (zlib, LZ4, LZMA).
#include "renderer/mesh/vtk_binary.h"

#include <lz4.h>
#include <lzma.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <vector>

#include "renderer/mesh/reader_util.h"

namespace pvr::io {
namespace {

int base64Value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

std::uint64_t headerInt(const std::string& bytes, size_t index, const BlockHeader& h) {
  const char* p = bytes.data() + index * h.header_bytes;
  return h.header_bytes == 8 ? loadBytes<std::uint64_t>(p, !h.little_endian) : loadBytes<std::uint32_t>(p, !h.little_endian);
}

// Appends `usize` bytes to `out` from a decoder, growing the output only as the decoder fills it,
// each step at most doubling what is already there, so that a block which claims more than it
// holds fails before the claim is allocated. `decode(to, room)` writes at most `room` bytes at
// `to`, returns how many, and false in `more` once the stream ended or failed. Returns the bytes
// appended.
template <class Decode>
std::uint64_t appendDecoded(std::string& out, std::uint64_t usize, Decode&& decode) {
  const size_t start = out.size();
  std::uint64_t produced = 0;
  bool more = true;
  while (produced < usize && more) {
    constexpr std::uint64_t kFirstStep = std::uint64_t{1} << 16;
    const std::uint64_t step = std::min<std::uint64_t>({usize - produced, std::max(kFirstStep, produced), std::uint64_t{1} << 30});
    out.resize(start + produced + step);
    produced += decode(out.data() + start + produced, static_cast<size_t>(step), more);
  }
  out.resize(start + produced);
  return produced;
}

[[noreturn]] void blockError(const char* codec, std::uint64_t b, std::uint64_t usize, const std::string& detail) {
  throw std::runtime_error(std::string(codec) + " block " + std::to_string(b) + " does not decompress to " +
                           std::to_string(usize) + " bytes (" + detail + ")");
}

// A zlib stream (vtkZLibDataCompressor).
void inflateBlock(const std::string& compressed, std::uint64_t usize, std::uint64_t b, std::string& out) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw std::runtime_error("zlib cannot start inflating");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  z.avail_in = static_cast<uInt>(compressed.size());
  int rc = Z_OK;
  const std::uint64_t produced = appendDecoded(out, usize, [&](char* to, size_t room, bool& more) {
    z.next_out = reinterpret_cast<Bytef*>(to);
    z.avail_out = static_cast<uInt>(room);
    rc = inflate(&z, Z_NO_FLUSH);
    more = rc == Z_OK;
    return room - z.avail_out;
  });
  // A complete block ends its stream exactly at usize bytes.
  if (rc == Z_OK && produced == usize) {
    unsigned char probe = 0;
    z.next_out = &probe;
    z.avail_out = 1;
    rc = inflate(&z, Z_FINISH);
    if (z.avail_out == 0) rc = Z_DATA_ERROR;  // more bytes than declared
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END || produced != usize)
    blockError("zlib", b, usize, "zlib code " + std::to_string(rc) + ", " + std::to_string(produced) + " bytes");
}

// An .xz stream (vtkLZMADataCompressor); the decoder may use at most 256 MiB, since a stream
// header can ask for a dictionary of gigabytes.
void lzmaBlock(const std::string& compressed, std::uint64_t usize, std::uint64_t b, std::string& out) {
  constexpr std::uint64_t kDecoderMemory = std::uint64_t{1} << 28;
  lzma_stream z = LZMA_STREAM_INIT;
  if (lzma_stream_decoder(&z, kDecoderMemory, 0) != LZMA_OK) throw std::runtime_error("liblzma cannot start decoding");
  z.next_in = reinterpret_cast<const std::uint8_t*>(compressed.data());
  z.avail_in = compressed.size();
  lzma_ret rc = LZMA_OK;
  const std::uint64_t produced = appendDecoded(out, usize, [&](char* to, size_t room, bool& more) {
    z.next_out = reinterpret_cast<std::uint8_t*>(to);
    z.avail_out = room;
    rc = lzma_code(&z, LZMA_FINISH);
    more = rc == LZMA_OK;
    return room - z.avail_out;
  });
  if (rc == LZMA_OK && produced == usize) {  // the stream must end here, not hold more bytes
    std::uint8_t probe = 0;
    z.next_out = &probe;
    z.avail_out = 1;
    rc = lzma_code(&z, LZMA_FINISH);
    if (z.avail_out == 0) rc = LZMA_DATA_ERROR;
  }
  lzma_end(&z);
  if (rc != LZMA_STREAM_END || produced != usize)
    blockError("LZMA", b, usize, "liblzma code " + std::to_string(static_cast<int>(rc)) + ", " + std::to_string(produced) + " bytes");
}

// One raw LZ4 block (vtkLZ4DataCompressor). LZ4 writes the whole output at once; a block expands
// at most 255:1, so a larger claim is refused before anything is allocated.
void lz4Block(const std::string& compressed, std::uint64_t usize, std::uint64_t b, std::string& out) {
  if (usize > 255 * static_cast<std::uint64_t>(compressed.size()) + 16 || usize > static_cast<std::uint64_t>(LZ4_MAX_INPUT_SIZE) ||
      compressed.size() > static_cast<size_t>(LZ4_MAX_INPUT_SIZE))
    blockError("LZ4", b, usize, "it claims more than " + std::to_string(compressed.size()) + " compressed bytes can hold");
  const size_t start = out.size();
  out.resize(start + usize);
  const int got = LZ4_decompress_safe(compressed.data(), out.data() + start, static_cast<int>(compressed.size()), static_cast<int>(usize));
  if (got != static_cast<int>(usize)) {
    out.resize(start);
    blockError("LZ4", b, usize, got < 0 ? "corrupt data" : std::to_string(got) + " bytes");
  }
}

void decompressBlock(Compressor compressor, const std::string& compressed, std::uint64_t usize, std::uint64_t b, std::string& out) {
  switch (compressor) {
    case Compressor::kZlib: return inflateBlock(compressed, usize, b, out);
    case Compressor::kLz4: return lz4Block(compressed, usize, b, out);
    case Compressor::kLzma: return lzmaBlock(compressed, usize, b, out);
    case Compressor::kNone: break;
  }
  throw std::logic_error("decompressBlock: data that is not compressed");
}

}  // namespace

bool RawSource::read(size_t n, std::string& out) {
  if (_pos > _bytes.size() || _bytes.size() - _pos < n) return false;
  out.append(_bytes.substr(_pos, n));
  _pos += n;
  return true;
}

bool Base64Source::decodeQuad() {
  char quad[4];
  int got = 0;
  while (got < 4 && _pos < _text.size()) {
    const char c = _text[_pos++];
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (c != '=' && base64Value(c) < 0) {
      throw std::runtime_error(std::string("invalid base64 character '") + c + "' at byte " + std::to_string(_pos - 1));
    }
    quad[got++] = c;
  }
  if (got < 4) return false;
  const int pad = (quad[3] == '=') + (quad[2] == '=');
  if (quad[0] == '=' || quad[1] == '=' || (quad[2] == '=' && quad[3] != '=')) throw std::runtime_error("misplaced base64 padding");
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 6) | static_cast<std::uint32_t>(quad[i] == '=' ? 0 : base64Value(quad[i]));
  _pending += static_cast<char>((v >> 16) & 0xff);
  if (pad < 2) _pending += static_cast<char>((v >> 8) & 0xff);
  if (pad < 1) _pending += static_cast<char>(v & 0xff);
  return true;
}

bool Base64Source::read(size_t n, std::string& out) {
  // Reserve no more than the rest of the text can decode to (a corrupt header may claim more).
  const size_t most = (_text.size() - std::min(_pos, _text.size())) / 4 * 3 + 3;
  if (_pending.capacity() < std::min(n, most) + 3) _pending.reserve(std::min(n, most) + 3);
  while (_pending.size() < n) {
    if (!decodeQuad()) return false;
  }
  out.append(_pending, 0, n);
  _pending.erase(0, n);
  return true;
}

std::string readArrayPayload(ByteSource& source, const BlockHeader& h, std::uint64_t expected_bytes) {
  std::string head;
  if (h.compressor == Compressor::kNone) {
    if (!source.read(h.header_bytes, head)) throw std::runtime_error("data ends inside the byte-count header");
    const std::uint64_t n = headerInt(head, 0, h);
    if (n != expected_bytes) {
      throw std::runtime_error("header announces " + std::to_string(n) + " bytes, the array needs " + std::to_string(expected_bytes));
    }
    std::string data;
    if (!source.read(static_cast<size_t>(n), data)) {
      throw std::runtime_error("header announces " + std::to_string(n) + " bytes, the data ends before");
    }
    return data;
  }
  if (!source.read(3 * h.header_bytes, head)) throw std::runtime_error("data ends inside the compression header");
  const std::uint64_t blocks = headerInt(head, 0, h);
  const std::uint64_t block_size = headerInt(head, 1, h);
  const std::uint64_t last_size = headerInt(head, 2, h);
  if (blocks > (std::uint64_t{1} << 24) || block_size > (std::uint64_t{1} << 32) || last_size > block_size) {
    throw std::runtime_error("implausible compression header (" + std::to_string(blocks) + " blocks of " + std::to_string(block_size) +
                             " bytes, the last " + std::to_string(last_size) + ")");
  }
  const auto blockBytes = [&](std::uint64_t b) { return (b + 1 == blocks && last_size != 0) ? last_size : block_size; };
  const std::uint64_t declared = blocks == 0 ? 0 : (blocks - 1) * block_size + blockBytes(blocks - 1);
  if (declared != expected_bytes) {
    throw std::runtime_error("compression header declares " + std::to_string(declared) + " bytes, the array needs " +
                             std::to_string(expected_bytes));
  }
  std::string sizes;
  if (!source.read(static_cast<size_t>(blocks) * h.header_bytes, sizes)) throw std::runtime_error("data ends inside the block size list");
  std::string out;
  std::string compressed;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t csize = headerInt(sizes, static_cast<size_t>(b), h);
    const std::uint64_t usize = blockBytes(b);
    compressed.clear();
    if (csize > (std::uint64_t{1} << 34) || !source.read(static_cast<size_t>(csize), compressed)) {
      throw std::runtime_error("data ends inside compressed block " + std::to_string(b));
    }
    // zlib cannot expand by more than about 1032:1; a larger claim is a corrupt header. (LZ4
    // checks its own bound; LZMA's ratio has none worth stating, and its output grows only as it
    // decodes.)
    if (h.compressor == Compressor::kZlib && usize > 1100 * csize + 1024) {
      throw std::runtime_error("block " + std::to_string(b) + " claims " + std::to_string(usize) + " bytes from " +
                               std::to_string(csize) + " compressed bytes");
    }
    decompressBlock(h.compressor, compressed, usize, b, out);
  }
  return out;
}

std::string encodeBase64(std::string_view bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k) v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += n > 1 ? kDigits[(v >> 6) & 63] : '=';
    out += n > 2 ? kDigits[v & 63] : '=';
  }
  return out;
}

}  // namespace pvr::io
