// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// A small seeded generator (splitmix64 seeding a xoshiro256**) with our own bounded-integer and
// shuffle routines, so that a seed gives the same partition with any standard library.
#pragma once

#include <cstdint>
#include <span>
#include <utility>

namespace hgp {

class Random {
 public:
  explicit Random(std::uint64_t seed) {
    for (auto& s : _state) s = splitmix(seed);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(_state[1] * 5, 7) * 9;
    const std::uint64_t t = _state[1] << 17;
    _state[2] ^= _state[0];
    _state[3] ^= _state[1];
    _state[1] ^= _state[2];
    _state[0] ^= _state[3];
    _state[2] ^= t;
    _state[3] = rotl(_state[3], 45);
    return result;
  }
  // Uniform in [0, bound); bound > 0. Multiply-shift (Lemire) without the rejection step: the
  // bias is below 2^-32 for every bound we use and keeps the sequence identical everywhere.
  std::uint64_t below(std::uint64_t bound) {
    __extension__ using Wide = unsigned __int128;
    return static_cast<std::uint64_t>((static_cast<Wide>(next()) * bound) >> 64);
  }
  bool flip() { return (next() >> 63) != 0; }
  template <typename T>
  void shuffle(std::span<T> items) {
    for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[below(i)]);
  }
  // A fresh, independent generator derived from this one (for sub-problems).
  Random split() { return Random(next()); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t _state[4];
};

}  // namespace hgp
