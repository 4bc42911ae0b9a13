// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Flag parsing and usage text. Numbers are parsed with std::from_chars over the whole value, so
// "4x", "1e" or "" are errors rather than silently truncated.
#include "apps/cli.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace cli {

namespace {
bool isBooleanWord(const std::string& word) { return word == "true" || word == "false" || word == "1" || word == "0"; }
}  // namespace

Parser::Parser(std::string program, std::vector<std::string> synopsis)
    : _program(std::move(program)), _synopsis(std::move(synopsis)) {}

void Parser::addValue(std::string short_name, std::string long_name, std::string value_name, std::string help,
                      std::string default_text) {
  _flags.push_back({std::move(short_name), std::move(long_name), std::move(value_name), std::move(help),
                    std::move(default_text), Kind::Value, {}, {}});
}

void Parser::addSwitch(std::string short_name, std::string long_name, std::string help) {
  _flags.push_back({std::move(short_name), std::move(long_name), "", std::move(help), "", Kind::Switch, {}, {}});
}

void Parser::addBoolean(std::string short_name, std::string long_name, std::string help) {
  _flags.push_back({std::move(short_name), std::move(long_name), "", std::move(help), "", Kind::Boolean, {}, {}});
}

Parser::Flag& Parser::flagNamed(const std::string& name) {
  for (Flag& f : _flags)
    if (key(f) == name) return f;
  throw std::logic_error("cli: no flag named '" + name + "'");
}

void Parser::addAlias(const std::string& name, std::string long_alias) {
  flagNamed(name).aliases.push_back(std::move(long_alias));
}

void Parser::setMissingValueHint(const std::string& name, std::string hint) { flagNamed(name).missing_hint = std::move(hint); }

const Parser::Flag* Parser::find(const std::string& arg) const {
  for (const Flag& f : _flags) {
    if (!f.long_name.empty() && arg == "--" + f.long_name) return &f;
    if (!f.short_name.empty() && arg == "-" + f.short_name) return &f;
    for (const std::string& alias : f.aliases)
      if (arg == "--" + alias) return &f;
  }
  return nullptr;
}

Args Parser::parse(int argc, const char* const* argv) const {
  Args args;
  bool flags_done = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (flags_done || arg.size() < 2 || arg[0] != '-') {  // "-" alone is a positional (stdin by convention)
      args._positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      flags_done = true;
      continue;
    }
    std::string name = arg;
    std::optional<std::string> inline_value;
    if (arg.rfind("--", 0) == 0) {
      if (const size_t eq = arg.find('='); eq != std::string::npos) {
        name = arg.substr(0, eq);
        inline_value = arg.substr(eq + 1);
      }
    }
    const Flag* flag = find(name);
    if (!flag) throw UsageError("unknown flag '" + name + "'");
    const std::string k = key(*flag);
    if (args._values.count(k)) throw UsageError("flag " + name + " given twice");
    args._spelling[k] = name;
    if (flag->kind == Kind::Switch) {
      if (inline_value) throw UsageError("flag " + name + " takes no value");
      args._values[k] = "";
      continue;
    }
    if (flag->kind == Kind::Boolean) {
      std::string word = "true";
      if (inline_value) word = *inline_value;
      else if (i + 1 < argc && isBooleanWord(argv[i + 1])) word = argv[++i];
      if (!isBooleanWord(word)) throw UsageError("flag " + name + " takes true, false, 1 or 0, got '" + word + "'");
      args._values[k] = word == "true" || word == "1" ? "true" : "false";
      continue;
    }
    if (inline_value) {
      args._values[k] = *inline_value;
      continue;
    }
    // The next argument is the value, even when it starts with '-' (as in "-e -1"), unless it is
    // another flag: "-o --json" or "-h -k 2" almost certainly forgot the value.
    if (i + 1 >= argc || find(argv[i + 1])) {
      std::string message = "flag " + name + " needs a value (" + flag->value_name + ")";
      if (!flag->missing_hint.empty()) message += "; " + flag->missing_hint;
      throw UsageError(message);
    }
    args._values[k] = argv[++i];
  }
  return args;
}

std::string Parser::usage() const {
  std::string text;
  for (size_t i = 0; i < _synopsis.size(); ++i)
    text += (i == 0 ? "usage: " : "       ") + _program + " " + _synopsis[i] + "\n";
  if (_flags.empty()) return text;
  text += "\noptions:\n";
  std::vector<std::string> lefts;
  size_t width = 0;
  for (const Flag& f : _flags) {
    std::string left = "  ";
    if (!f.short_name.empty()) left += "-" + f.short_name;
    if (!f.short_name.empty() && !f.long_name.empty()) left += ", ";
    if (!f.long_name.empty()) left += "--" + f.long_name;
    if (f.kind == Kind::Value) left += " " + f.value_name;
    width = std::max(width, left.size());
    lefts.push_back(std::move(left));
  }
  for (size_t i = 0; i < _flags.size(); ++i) {
    text += lefts[i] + std::string(width - lefts[i].size() + 2, ' ') + _flags[i].help;
    if (!_flags[i].default_text.empty()) text += " (default: " + _flags[i].default_text + ")";
    for (size_t j = 0; j < _flags[i].aliases.size(); ++j) text += (j == 0 ? "; also --" : ", --") + _flags[i].aliases[j];
    text += "\n";
  }
  return text;
}

std::optional<std::string> Args::value(const std::string& name) const {
  const auto it = _values.find(name);
  if (it == _values.end()) return std::nullopt;
  return it->second;
}

bool Args::enabled(const std::string& name) const { return value(name) == std::optional<std::string>("true"); }

std::string Args::spelling(const std::string& name) const {
  const auto it = _spelling.find(name);
  return it != _spelling.end() ? it->second : name;
}

std::string Args::string(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

namespace {
template <typename T>
bool parseWhole(const std::string& text, T& out) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return !text.empty() && ec == std::errc() && ptr == end;
}
}  // namespace

std::int64_t Args::integer(const std::string& name, std::int64_t fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  std::int64_t out = 0;
  if (!parseWhole(*v, out)) throw UsageError(spelling(name) + ": expected an integer, got '" + *v + "'");
  return out;
}

std::uint64_t Args::unsignedInteger(const std::string& name, std::uint64_t fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  std::uint64_t out = 0;
  if (!parseWhole(*v, out))
    throw UsageError(spelling(name) + ": expected a non-negative integer, got '" + *v + "'");
  return out;
}

double Args::real(const std::string& name, double fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  double out = 0;
  if (!parseWhole(*v, out) || !std::isfinite(out))
    throw UsageError(spelling(name) + ": expected a number, got '" + *v + "'");
  return out;
}

}  // namespace cli
