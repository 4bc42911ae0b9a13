// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The command-line parser both apps share (apps/cli.h). The input is an argument vector, the
// arguments separated by NUL bytes; the parser knows flags of every kind, as pvr and hgpart
// declare them (short and long names, aliases, values, switches, booleans). Every typed getter
// is asked for every flag: malformed values must be UsageErrors, never another exception.
#include <string>
#include <vector>

#include "apps/cli.h"
#include "fuzz/fuzz_input.h"

namespace {

cli::Parser makeParser() {
  cli::Parser p("fuzz", {"FILE -k K [options]"});
  p.addValue("k", "blocks", "K", "parts");
  p.addValue("e", "epsilon", "EPS", "imbalance", "0.03");
  p.addValue("", "seed", "S", "seed");
  p.addValue("", "size", "WxH", "image size");
  p.addSwitch("", "json", "json output");
  p.addBoolean("w", "write-partition", "write the partition");
  p.addAlias("write-partition", "write-partition-file");
  p.addValue("h", "hypergraph", "FILE", "input");
  p.setMissingValueHint("hypergraph", "(-h is the input; --help is the help)");
  p.addSwitch("", "help", "help");
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cli::Parser parser = makeParser();
  std::vector<std::string> args{"fuzz"};
  std::string current;
  for (char c : fuzz::bytesOf(data, size)) {
    if (c == '\0') {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  args.push_back(current);
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  try {
    const cli::Args parsed = parser.parse(static_cast<int>(argv.size()), argv.data());
    for (const char* name : {"blocks", "epsilon", "seed", "size", "json", "write-partition", "hypergraph", "help"}) {
      try {
        parsed.has(name);
        parsed.string(name, "");
        parsed.integer(name, 0);
        parsed.unsignedInteger(name, 0);
        parsed.real(name, 0.0);
        parsed.enabled(name);
      } catch (const cli::UsageError&) {
      }
    }
  } catch (const cli::UsageError&) {
  }
  parser.usage();
  return 0;
}
