// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// XmlScanner: tags, attributes, entities.
#include "renderer/mesh/xml_scanner.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <stdexcept>

namespace pvr::io {
namespace {

bool isNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' || c == '.';
}

}  // namespace

std::string decodeXmlEntities(std::string_view raw) {
  std::string out;
  out.reserve(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '&') {
      out += raw[i];
      continue;
    }
    const size_t semi = raw.find(';', i);
    if (semi == std::string_view::npos) {
      out += raw[i];
      continue;
    }
    const std::string_view e = raw.substr(i + 1, semi - i - 1);
    if (e == "lt") out += '<';
    else if (e == "gt") out += '>';
    else if (e == "amp") out += '&';
    else if (e == "quot") out += '"';
    else if (e == "apos") out += '\'';
    else if (e.size() > 1 && e[0] == '#') {
      const bool hex = e[1] == 'x' || e[1] == 'X';
      const std::string_view digits = e.substr(hex ? 2 : 1);
      unsigned long code = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), code, hex ? 16 : 10);
      // Names in VTK files are ASCII; anything else (or malformed) stays escaped.
      if (ec == std::errc() && end == digits.data() + digits.size() && code > 0 && code < 0x80) out += static_cast<char>(code);
      else out.append("&").append(e).append(";");
    } else {
      out.append("&").append(e).append(";");
    }
    i = semi;
  }
  return out;
}

int XmlScanner::lineOf(size_t offset) const {
  offset = std::min(offset, _text.size());
  if (offset < _counted_to) {
    _counted_to = 0;
    _lines_before = 0;
  }
  _lines_before += static_cast<int>(std::count(_text.begin() + static_cast<std::ptrdiff_t>(_counted_to),
                                               _text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
  _counted_to = offset;
  return 1 + _lines_before;
}

std::optional<XmlTag> XmlScanner::next(std::string* text) {
  auto fail = [&](const std::string& what, size_t at) {
    throw std::runtime_error("line " + std::to_string(lineOf(at)) + ": " + what);
  };
  while (true) {
    const size_t lt = _text.find('<', _pos);
    if (text) text->append(_text.substr(_pos, (lt == std::string_view::npos ? _text.size() : lt) - _pos));
    if (lt == std::string_view::npos) {
      _pos = _text.size();
      return std::nullopt;
    }
    _pos = lt;
    const std::string_view rest = _text.substr(lt);
    // Things that are not elements.
    auto skipPast = [&](std::string_view close) {
      const size_t e = _text.find(close, _pos);
      if (e == std::string_view::npos) fail("unterminated markup", _pos);
      _pos = e + close.size();
    };
    if (rest.starts_with("<!--")) { skipPast("-->"); continue; }
    if (rest.starts_with("<?")) { skipPast("?>"); continue; }
    if (rest.starts_with("<![CDATA[")) {
      const size_t e = _text.find("]]>", _pos);
      if (e == std::string_view::npos) fail("unterminated CDATA", _pos);
      if (text) text->append(_text.substr(_pos + 9, e - _pos - 9));
      _pos = e + 3;
      continue;
    }
    if (rest.starts_with("<!")) { skipPast(">"); continue; }

    // An element tag.
    XmlTag tag;
    tag.begin = lt;
    size_t p = lt + 1;
    if (p < _text.size() && _text[p] == '/') {
      tag.kind = XmlTag::Kind::kEnd;
      ++p;
    }
    const size_t name_begin = p;
    while (p < _text.size() && isNameChar(_text[p])) ++p;
    if (p == name_begin) fail("expected a tag name after '<'", lt);
    tag.name = _text.substr(name_begin, p - name_begin);
    while (true) {
      while (p < _text.size() && std::isspace(static_cast<unsigned char>(_text[p]))) ++p;
      if (p >= _text.size()) fail("unterminated tag <" + std::string(tag.name), lt);
      if (_text[p] == '>') {
        ++p;
        break;
      }
      if (_text[p] == '/' && p + 1 < _text.size() && _text[p + 1] == '>') {
        tag.kind = XmlTag::Kind::kEmpty;
        p += 2;
        break;
      }
      const size_t key_begin = p;
      while (p < _text.size() && isNameChar(_text[p])) ++p;
      if (p == key_begin) fail("bad character in tag <" + std::string(tag.name) + ">", p);
      const std::string_view key = _text.substr(key_begin, p - key_begin);
      while (p < _text.size() && std::isspace(static_cast<unsigned char>(_text[p]))) ++p;
      if (p >= _text.size() || _text[p] != '=') fail("attribute " + std::string(key) + " has no value", p);
      ++p;
      while (p < _text.size() && std::isspace(static_cast<unsigned char>(_text[p]))) ++p;
      if (p >= _text.size() || (_text[p] != '"' && _text[p] != '\'')) fail("attribute " + std::string(key) + " is not quoted", p);
      const char quote = _text[p++];
      const size_t close = _text.find(quote, p);
      if (close == std::string_view::npos) fail("unterminated value of attribute " + std::string(key), p);
      tag.attributes.emplace_back(key, decodeXmlEntities(_text.substr(p, close - p)));
      p = close + 1;
    }
    tag.end = p;
    _pos = p;
    return tag;
  }
}

}  // namespace pvr::io
