// SPDX-License-Identifier: MIT
// FNV-1a over bytes (Fowler, Noll, Vo): the one byte-mixing step of the checkpoints' checksum
// and the World's state hash.
#pragma once
#include <cstddef>
#include <cstdint>

namespace dda {

struct Fnv1a64 {
  std::uint64_t h;  // the running hash; its start is the caller's offset basis
  void add(const void* p, std::size_t len) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < len; ++k) h = (h ^ c[k]) * 1099511628211ull;
  }
};

}  // namespace dda
