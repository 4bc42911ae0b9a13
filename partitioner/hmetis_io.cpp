// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// hMETIS readers and writers. A reader loads the whole file into memory once and walks it line
// by line with std::from_chars: no stream extraction per token, so a megabyte reads in
// milliseconds. The `.hgr` reader checks each line (syntax, pins against |V|, overflow) and
// streams the net into HypergraphBuilder, which removes duplicate pins and single-pin nets; its
// counts become warnings naming the first offending line. Everything is checked before the
// hypergraph exists, so a caller never sees a half-valid one.
#include "partitioner/hmetis_io.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <string_view>
#include <system_error>

namespace hgp {

ParseError::ParseError(std::string file, std::int64_t line, std::string reason)
    : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ": " + reason : file + ": " + reason),
      _file(std::move(file)),
      _line(line),
      _reason(std::move(reason)) {}

namespace {

// ---------------------------------------------------------------------------------------------
// Low-level scanning
// ---------------------------------------------------------------------------------------------

// The whole file, in a buffer that is not zero-filled first (on a busy VM, touching fresh pages
// twice costs more than parsing the megabyte).
struct FileText {
  std::unique_ptr<char[]> data;
  size_t size = 0;
  std::string_view view() const { return {data.get(), size}; }
};

FileText readWholeFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ParseError(path, 0, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw ParseError(path, 0, "cannot determine the file size");
  in.seekg(0, std::ios::beg);
  FileText text{std::make_unique_for_overwrite<char[]>(static_cast<size_t>(size)), static_cast<size_t>(size)};
  if (size > 0 && !in.read(text.data.get(), size)) throw ParseError(path, 0, "cannot read file");
  return text;
}

// Yields the lines of a buffer without their "\n" or "\r\n"; a last line without a newline is
// still a line.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : _text(text) {}

  bool next(std::string_view& line) {
    if (_pos >= _text.size()) return false;
    const char* begin = _text.data() + _pos;
    const void* nl = std::memchr(begin, '\n', _text.size() - _pos);
    const size_t len = nl ? static_cast<size_t>(static_cast<const char*>(nl) - begin) : _text.size() - _pos;
    _pos += len + (nl ? 1 : 0);
    line = std::string_view(begin, len);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++_line;
    return true;
  }
  // Number of the line returned last (1-based); 0 before the first.
  std::int64_t lineNumber() const { return _line; }

 private:
  std::string_view _text;
  size_t _pos = 0;
  std::int64_t _line = 0;
};

bool isBlank(char c) { return c == ' ' || c == '\t'; }

bool isBlankLine(std::string_view line) {
  for (char c : line)
    if (!isBlank(c)) return false;
  return true;
}

bool isComment(std::string_view line) { return !line.empty() && line.front() == '%'; }

// Whitespace-separated tokens of one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : _rest(line) {}

  bool next(std::string_view& token) {
    size_t i = 0;
    while (i < _rest.size() && isBlank(_rest[i])) ++i;
    if (i == _rest.size()) return false;
    size_t j = i;
    while (j < _rest.size() && !isBlank(_rest[j])) ++j;
    token = _rest.substr(i, j - i);
    _rest.remove_prefix(j);
    return true;
  }

 private:
  std::string_view _rest;
};

enum class IntStatus { Ok, NotInteger, Overflow };

IntStatus parseInt(std::string_view token, std::int64_t& value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec == std::errc::result_out_of_range) return IntStatus::Overflow;
  if (ec != std::errc() || ptr != end) return IntStatus::NotInteger;
  return IntStatus::Ok;
}

// A token quoted for a message, shortened so that a garbage line cannot flood the terminal.
std::string quoted(std::string_view token) {
  constexpr size_t kMax = 40;
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "'" + std::string(...).
  std::string out = "'";
  out.append(token.substr(0, kMax));
  if (token.size() > kMax) out.append("...");
  out.push_back('\'');
  return out;
}

std::string plural(std::int64_t count, const char* one, const char* many) {
  return std::to_string(count) + " " + (count == 1 ? one : many);
}

// Bytes this process can hold: physical memory, or less when an address-space or data limit is
// set (ulimit -v / -d).
std::uint64_t memoryLimitBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  std::uint64_t limit = pages > 0 && page_size > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_size)
                                                   : std::numeric_limits<std::uint64_t>::max();
  for (int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit r{};
    if (getrlimit(resource, &r) == 0 && r.rlim_cur != RLIM_INFINITY) limit = std::min<std::uint64_t>(limit, r.rlim_cur);
  }
  return limit;
}

std::string gigabytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GB", static_cast<double>(bytes) / 1e9);
  return text;
}

// ---------------------------------------------------------------------------------------------
// .hgr reader
// ---------------------------------------------------------------------------------------------

// What a hypergraph costs per vertex, from reading to the written partition (builder, CSR
// offsets, weights, parts of the search and of the result).
constexpr std::uint64_t kBytesPerVertex = 32;

class HgrReader {
 public:
  HgrReader(const std::string& path, std::string_view text) : _path(path), _text(text), _lines(text) {}

  HgrFile read() {
    readHeader();
    // The builder allocates per vertex, and a header may claim up to 2^31 - 1 vertices. When |V|
    // is out of all proportion to the file (only possible without vertex weights, which need a
    // line per vertex), validate the whole file first so that a lying header fails cheaply.
    if (static_cast<std::uint64_t>(_num_vertices) > 8 * _text.size() + (1u << 20)) {
      HgrReader(_path, _text).validate();
      // The file is valid; |V| may still be more than the machine holds (isolated vertices need
      // no line of their own). Say so before the builder tries.
      const std::uint64_t needed = kBytesPerVertex * static_cast<std::uint64_t>(_num_vertices);
      if (needed > memoryLimitBytes()) {
        fail(_header_line, "out of memory: |V| = " + std::to_string(_num_vertices) + " vertices need about " + gigabytes(needed) +
                               ", more than the " + gigabytes(memoryLimitBytes()) + " this process may use");
      }
    }
    HypergraphBuilder builder(_num_vertices);
    // Every pin takes at least a digit and a separator, and so does every net line.
    const auto bound = static_cast<std::int64_t>(_text.size() / 2 + 1);
    builder.reserve(static_cast<NetId>(std::min<std::int64_t>(_num_nets, bound)), bound);
    _builder = &builder;
    readBody();
    return finish(std::move(builder));
  }

 private:
  void validate() {
    readHeader();
    readBody();
  }

  void readBody() {
    readNets();
    if (_has_vertex_weights) readVertexWeights();
    readTrailer();
  }

  [[noreturn]] void fail(std::int64_t line, const std::string& reason) const { throw ParseError(_path, line, reason); }

  // The next line that is not a comment; false at the end of the file.
  bool nextContentLine(std::string_view& line) {
    while (_lines.next(line))
      if (!isComment(line)) return true;
    return false;
  }

  // Parses a token that must be an integer; `what` names it in messages.
  std::int64_t integer(std::string_view token, const std::string& what) const {
    std::int64_t value = 0;
    switch (parseInt(token, value)) {
      case IntStatus::Ok:
        return value;
      case IntStatus::Overflow:
        fail(_lines.lineNumber(), what + " " + quoted(token) + " does not fit in 64 bits (integer overflow)");
      case IntStatus::NotInteger:
        break;
    }
    fail(_lines.lineNumber(), what + " " + quoted(token) + " is not an integer");
  }

  Weight weight(std::string_view token, const char* what) const {
    const std::int64_t w = integer(token, what);
    if (w < 0) fail(_lines.lineNumber(), std::string("negative ") + what + " " + std::to_string(w));
    return w;
  }

  void readHeader() {
    std::string_view line;
    do {
      if (!nextContentLine(line))
        fail(0, _lines.lineNumber() == 0 ? "bad header: the file is empty"
                                         : "bad header: no header line (only comments and blank lines)");
    } while (isBlankLine(line));  // blank lines before the header carry no meaning

    _header_line = _lines.lineNumber();
    Tokens tokens(line);
    std::string_view token[3];
    int count = 0;
    std::string_view extra;
    while (count < 3 && tokens.next(token[count])) ++count;
    if (tokens.next(extra))
      fail(_lines.lineNumber(), "bad header: unexpected token " + quoted(extra) + " after '|E| |V| fmt'");
    if (count < 2)
      fail(_lines.lineNumber(), "bad header: expected '|E| |V| [fmt]', found " + plural(count, "number", "numbers"));

    const auto count_of = [&](std::string_view t, const std::string& name) {
      const std::int64_t value = integer(t, "bad header: " + name);
      if (value < 0) fail(_lines.lineNumber(), "bad header: " + name + " = " + std::to_string(value) + " is negative");
      if (value > std::numeric_limits<std::int32_t>::max())
        fail(_lines.lineNumber(),
             "bad header: " + name + " = " + std::to_string(value) + " exceeds the supported maximum 2147483647");
      return static_cast<std::int32_t>(value);
    };
    _num_nets = count_of(token[0], "|E|");
    _num_vertices = count_of(token[1], "|V|");
    if (count == 3) {
      std::int64_t fmt = 0;
      if (parseInt(token[2], fmt) != IntStatus::Ok || (fmt != 0 && fmt != 1 && fmt != 10 && fmt != 11))
        fail(_lines.lineNumber(), "bad header: unknown fmt " + quoted(token[2]) +
                                      " (expected 0, 1, 10 or 11: tens digit vertex weights, units digit net weights)");
      _fmt = static_cast<int>(fmt);
    }
    _has_net_weights = _fmt % 10 == 1;
    _has_vertex_weights = _fmt / 10 == 1;
  }

  void readNets() {
    std::string_view line, token;
    for (NetId n = 0; n < _num_nets; ++n) {
      if (!nextContentLine(line))
        fail(_lines.lineNumber() + 1, "too few net lines: the header promises |E| = " + std::to_string(_num_nets) +
                                          " but the file ends after " + std::to_string(n));
      Tokens tokens(line);
      Weight cost = 1;
      if (_has_net_weights) {
        if (!tokens.next(token)) fail(_lines.lineNumber(), emptyNetReason(n, "a blank line"));
        cost = weight(token, "net weight");
        if (cost > kMaxTotalWeight - _total_net_cost)
          fail(_lines.lineNumber(), "total net weight overflows the supported maximum 2^60");
        _total_net_cost += cost;
      }
      _net.clear();
      while (tokens.next(token)) {
        std::int64_t pin = 0;
        const IntStatus status = parseInt(token, pin);
        if (status == IntStatus::NotInteger) fail(_lines.lineNumber(), "pin " + quoted(token) + " is not an integer");
        if (status == IntStatus::Overflow || pin > _num_vertices)
          fail(_lines.lineNumber(), "pin " + std::string(token) + " > |V| = " + std::to_string(_num_vertices));
        if (pin < 1) fail(_lines.lineNumber(), "pin " + std::to_string(pin) + " is invalid: pins are 1-based");
        _net.push_back(static_cast<VertexId>(pin - 1));
      }
      if (_net.empty())
        fail(_lines.lineNumber(), emptyNetReason(n, _has_net_weights ? "a net weight but no pins" : "a blank line"));
      _pins_in_file += static_cast<std::int64_t>(_net.size());
      if (_builder) addNet(cost);
    }
  }

  // Hands the net to the builder, remembering the first line whose net lost pins or was dropped.
  void addNet(Weight cost) {
    const std::int64_t duplicates_before = _builder->stats().duplicate_pins;
    const NetId kept = _builder->addNet(_net, cost);
    if (_first_duplicate_line == 0 && _builder->stats().duplicate_pins > duplicates_before)
      _first_duplicate_line = _lines.lineNumber();
    if (_first_single_pin_line == 0 && kept == kInvalidNet) _first_single_pin_line = _lines.lineNumber();
  }

  std::string emptyNetReason(NetId n, const char* found) const {
    return "empty net: net " + std::to_string(n + 1) + " of " + std::to_string(_num_nets) + " has no pins (found " +
           found + ")";
  }

  void readVertexWeights() {
    _vertex_weights.reserve(std::min<size_t>(static_cast<size_t>(_num_vertices), _text.size() / 2 + 1));
    std::string_view line, token;
    for (VertexId v = 0; v < _num_vertices; ++v) {
      if (!nextContentLine(line))
        fail(_lines.lineNumber() + 1, "too few vertex weight lines: fmt " + std::to_string(_fmt) + " needs |V| = " +
                                          std::to_string(_num_vertices) + " but the file ends after " +
                                          std::to_string(v));
      Tokens tokens(line);
      if (!tokens.next(token))
        fail(_lines.lineNumber(), "missing weight of vertex " + std::to_string(v + 1) + " (blank line)");
      const Weight w = weight(token, "vertex weight");
      if (tokens.next(token))
        fail(_lines.lineNumber(),
             "unexpected token " + quoted(token) + " after the weight of vertex " + std::to_string(v + 1));
      if (w > kMaxTotalWeight - _total_vertex_weight)
        fail(_lines.lineNumber(), "total vertex weight overflows the supported maximum 2^60");
      _total_vertex_weight += w;
      _vertex_weights.push_back(w);
    }
  }

  // Anything after the last expected line is ignored but reported: it often means a wrong header.
  void readTrailer() {
    std::string_view line;
    std::int64_t extra = 0, first = 0;
    while (nextContentLine(line)) {
      if (isBlankLine(line)) continue;
      if (extra++ == 0) first = _lines.lineNumber();
    }
    if (extra > 0)
      _warnings.push_back("ignored " + plural(extra, "line", "lines") + " after the last expected line (first at line " +
                          std::to_string(first) + "); is the header right?");
  }

  HgrFile finish(HypergraphBuilder&& builder) {
    if (_has_vertex_weights) builder.setVertexWeights(std::move(_vertex_weights));
    HgrFile file;
    file.stats = builder.stats();
    file.nets_in_file = _num_nets;
    file.vertices_in_file = _num_vertices;
    file.pins_in_file = _pins_in_file;
    file.fmt = _fmt;
    if (file.stats.duplicate_pins > 0)
      file.warnings.push_back("removed " + plural(file.stats.duplicate_pins, "duplicate pin", "duplicate pins") +
                              " (first in the net at line " + std::to_string(_first_duplicate_line) + ")");
    if (file.stats.single_pin_nets > 0)
      file.warnings.push_back("dropped " + plural(file.stats.single_pin_nets, "single-pin net", "single-pin nets") +
                              " (first at line " + std::to_string(_first_single_pin_line) + "): |E| = " +
                              std::to_string(_num_nets - file.stats.single_pin_nets) + " instead of " +
                              std::to_string(_num_nets) + " in the file");
    for (std::string& w : _warnings) file.warnings.push_back(std::move(w));
    file.hypergraph = std::move(builder).build();
    return file;
  }

  const std::string& _path;
  std::string_view _text;
  LineReader _lines;
  HypergraphBuilder* _builder = nullptr;  // null while only validating
  std::int64_t _header_line = 0;
  NetId _num_nets = 0;
  VertexId _num_vertices = 0;
  int _fmt = 0;
  bool _has_net_weights = false;
  bool _has_vertex_weights = false;
  std::vector<VertexId> _net;  // pins of the current line, reused
  std::int64_t _pins_in_file = 0;
  std::int64_t _first_duplicate_line = 0;
  std::int64_t _first_single_pin_line = 0;
  std::vector<Weight> _vertex_weights;
  Weight _total_net_cost = 0;
  Weight _total_vertex_weight = 0;
  std::vector<std::string> _warnings;
};

// ---------------------------------------------------------------------------------------------
// Part-per-line files (.fix and partitions)
// ---------------------------------------------------------------------------------------------

// Reads exactly `n` lines of one part id each. `lowest` is -1 for .fix files (free vertex) and 0
// for partitions. Trailing blank lines are tolerated, blank lines in between are not.
std::vector<PartId> readPartLines(const std::string& path, VertexId n, PartId k, PartId lowest) {
  if (n < 0) throw std::invalid_argument("readPartLines: negative vertex count");
  if (k < 1) throw std::invalid_argument("readPartLines: k = " + std::to_string(k) + " < 1");
  const FileText text = readWholeFile(path);
  LineReader lines(text.view());
  std::vector<PartId> parts;
  parts.reserve(static_cast<size_t>(n));
  std::string_view line, token;
  std::int64_t first_blank = 0;  // start of the current run of blank lines
  while (lines.next(line)) {
    const std::int64_t at = lines.lineNumber();
    if (isBlankLine(line)) {
      if (first_blank == 0) first_blank = at;
      continue;
    }
    if (first_blank != 0) throw ParseError(path, first_blank, "empty line: expected the part of vertex " + std::to_string(parts.size() + 1));
    if (static_cast<VertexId>(parts.size()) == n) {
      std::int64_t total = n + 1;
      while (lines.next(line))
        if (!isBlankLine(line)) ++total;
      throw ParseError(path, at, "too many lines: expected |V| = " + std::to_string(n) + " parts, found " +
                                     std::to_string(total));
    }
    Tokens tokens(line);
    tokens.next(token);
    std::int64_t part = 0;
    const IntStatus status = parseInt(token, part);
    if (status == IntStatus::NotInteger) throw ParseError(path, at, "part " + quoted(token) + " is not an integer");
    if (status == IntStatus::Overflow || part >= k)
      throw ParseError(path, at, "part " + std::string(token) + " >= k = " + std::to_string(k));
    if (part < lowest)
      throw ParseError(path, at, "part " + std::to_string(part) + " < " + std::to_string(lowest) +
                                     (lowest == -1 ? " (-1 marks a free vertex)" : " (parts are 0-based)"));
    if (tokens.next(token)) throw ParseError(path, at, "unexpected token " + quoted(token) + " after the part id");
    parts.push_back(static_cast<PartId>(part));
  }
  if (static_cast<VertexId>(parts.size()) < n) {
    const std::int64_t at = first_blank != 0 ? first_blank : lines.lineNumber() + 1;
    throw ParseError(path, at, "too few lines: expected |V| = " + std::to_string(n) + " parts, found " +
                                   std::to_string(parts.size()));
  }
  return parts;
}

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

void appendInt(std::string& out, std::int64_t value) {
  char buffer[24];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, end);
}

// Writes `content` to a fresh temporary file next to `path`, then renames it over `path`, so
// readers see either the old file or the complete new one.
void writeFileAtomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::random_device entropy;
  std::FILE* file = nullptr;
  fs::path temp;
  int open_errno = 0;
  for (int attempt = 0; attempt < 16 && !file; ++attempt) {
    std::string name = ".";  // built by appending: GCC 12 warns (-Wrestrict, falsely) on "." + string
    name += target.filename().string();
    name += ".tmp";
    name += std::to_string(entropy());
    temp = dir / name;
    file = std::fopen(temp.c_str(), "wbx");  // "x": never reuse a file somebody else owns
    open_errno = errno;
    if (!file && open_errno != EEXIST) break;
  }
  if (!file) throw WriteError("cannot write " + path + ": " + std::strerror(open_errno));
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const int saved_errno = errno;
  const bool closed = std::fclose(file) == 0;
  std::error_code ec;
  if (!written || !closed) {
    fs::remove(temp, ec);
    throw WriteError("cannot write " + path + ": " + std::strerror(written ? errno : saved_errno));
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw WriteError("cannot write " + path + ": " + ec.message());
  }
}

}  // namespace

HgrFile readHgr(const std::string& path) {
  const FileText text = readWholeFile(path);
  return HgrReader(path, text.view()).read();
}

void writeHgr(const Hypergraph& hg, const std::string& path) {
  bool net_weights = false, vertex_weights = false;
  for (Weight c : hg.netCosts()) net_weights = net_weights || c != 1;
  for (Weight w : hg.vertexWeights()) vertex_weights = vertex_weights || w != 1;

  std::string out;
  out.reserve(static_cast<size_t>(hg.numPins()) * 7 + static_cast<size_t>(hg.numNets()) * 4 + 32);
  appendInt(out, hg.numNets());
  out += ' ';
  appendInt(out, hg.numVertices());
  if (vertex_weights || net_weights) out += vertex_weights ? (net_weights ? " 11" : " 10") : " 1";
  out += '\n';
  for (NetId n = 0; n < hg.numNets(); ++n) {
    bool first = true;
    if (net_weights) {
      appendInt(out, hg.netCost(n));
      first = false;
    }
    for (VertexId v : hg.pins(n)) {
      if (!first) out += ' ';
      appendInt(out, static_cast<std::int64_t>(v) + 1);
      first = false;
    }
    out += '\n';
  }
  if (vertex_weights) {
    for (VertexId v = 0; v < hg.numVertices(); ++v) {
      appendInt(out, hg.vertexWeight(v));
      out += '\n';
    }
  }
  writeFileAtomically(path, out);
}

std::vector<PartId> readFixFile(const std::string& path, VertexId num_vertices, PartId k) {
  return readPartLines(path, num_vertices, k, kInvalidPart);
}

std::vector<PartId> readPartition(const std::string& path, VertexId num_vertices, PartId k) {
  return readPartLines(path, num_vertices, k, 0);
}

void writePartition(const std::string& path, std::span<const PartId> parts) {
  std::string out;
  out.reserve(parts.size() * 3);
  for (PartId p : parts) {
    appendInt(out, p);
    out += '\n';
  }
  writeFileAtomically(path, out);
}

}  // namespace hgp
