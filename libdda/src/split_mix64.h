// SPDX-License-Identifier: MIT
// SplitMix64 (Steele, Lea & Flood 2014): a fixed, portable generator, so that a seed gives
// the same specimen on every platform and standard library.
#pragma once
#include <cstdint>

namespace dda {

struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double symmetric() { return 2 * uniform() - 1; }                                            // [-1, 1)
};

}  // namespace dda
