// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// A tiny command-line parser shared by the apps. Flags are declared once (short and/or long name,
// more long names as aliases, value or switch, help text); parse() accepts `-k 4`, `--seed 3`,
// `--seed=3`, switches such as `--json`, switches that may take a boolean word (`-w`, `-w 1`,
// `--write-partition=true`, as KaHyPar's users write them), `--` to end the flags, and collects
// everything else as positional arguments. Every mistake (unknown flag, missing value, a value
// that is not a number, a flag given twice under any of its names) throws UsageError; the app's
// main prints the reason and usage() to stderr and exits with kExitUsage. The parser never exits
// by itself.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // internal error: a bug, not the user's fault
inline constexpr int kExitUsage = 2;    // bad flag or bad input

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args;

class Parser {
 public:
  // `synopsis` lines follow "usage:" in usage(), e.g. "FILE.hgr -k K [options]".
  Parser(std::string program, std::vector<std::string> synopsis);

  // A flag with a value. Either name may be empty (not both); names are given without dashes,
  // e.g. addValue("k", "", "K", "number of parts"). `default_text` is shown in usage().
  void addValue(std::string short_name, std::string long_name, std::string value_name, std::string help,
                std::string default_text = "");
  // A boolean flag.
  void addSwitch(std::string short_name, std::string long_name, std::string help);
  // A boolean flag that may be followed by true, false, 1 or 0 (`-w 1`, `--write-partition=false`);
  // read it with Args::enabled().
  void addBoolean(std::string short_name, std::string long_name, std::string help);
  // Another long name for the flag called `name` (its long name, or short name when it has none).
  void addAlias(const std::string& name, std::string long_alias);
  // Appended to the "needs a value" error of flag `name`, e.g. to say what the flag used to mean.
  void setMissingValueHint(const std::string& name, std::string hint);

  Args parse(int argc, const char* const* argv) const;
  std::string usage() const;
  const std::string& program() const { return _program; }

 private:
  enum class Kind { Value, Switch, Boolean };
  struct Flag {
    std::string short_name, long_name, value_name, help, default_text;
    Kind kind;
    std::vector<std::string> aliases;  // more long names
    std::string missing_hint;
  };
  Flag& flagNamed(const std::string& name);  // throws std::logic_error: a bug in the app
  const Flag* find(const std::string& arg) const;  // "-k" or "--seed"
  static std::string key(const Flag& flag) { return flag.long_name.empty() ? flag.short_name : flag.long_name; }

  std::string _program;
  std::vector<std::string> _synopsis;
  std::vector<Flag> _flags;

  friend class Args;
};

// The parsed command line. Flags are looked up by their long name, or their short name when they
// have no long one. Typed getters throw UsageError naming the flag on a malformed value.
class Args {
 public:
  bool has(const std::string& name) const { return _values.count(name) > 0; }
  // For a flag added with addBoolean: given, and not given as false or 0.
  bool enabled(const std::string& name) const;
  std::optional<std::string> value(const std::string& name) const;
  std::string string(const std::string& name, const std::string& fallback) const;
  std::int64_t integer(const std::string& name, std::int64_t fallback) const;
  std::uint64_t unsignedInteger(const std::string& name, std::uint64_t fallback) const;
  double real(const std::string& name, double fallback) const;
  const std::vector<std::string>& positional() const { return _positional; }

 private:
  friend class Parser;
  std::string spelling(const std::string& name) const;  // "-k" / "--seed", for messages

  std::map<std::string, std::string> _values;    // switches map to ""
  std::map<std::string, std::string> _spelling;  // how the user wrote each flag
  std::vector<std::string> _positional;
};

}  // namespace cli
