// SPDX-License-Identifier: MIT
// Counting sort into CSR, shared by the system pattern (pattern.cpp) and the supernodal
// plan (supernodal_factor.cpp); internal to libdda.
#pragma once

#include <utility>
#include <vector>

namespace dda {

// Counting sort of (key, value) pairs by key in [0, buckets), stable: the values of key k are
// items[begin[k] .. begin[k + 1]), in input order.
// `at` is scratch (its memory kept by a caller that groups at every step).
inline void group_by_key(int buckets, const std::vector<std::pair<int, int>>& key_value, std::vector<int>& begin,
                         std::vector<int>& items, std::vector<int>& at) {
  begin.assign(static_cast<size_t>(buckets) + 1, 0);
  for (const auto& kv : key_value) ++begin[kv.first + 1];
  for (int k = 0; k < buckets; ++k) begin[k + 1] += begin[k];
  items.resize(key_value.size());
  at.assign(begin.begin(), begin.end() - 1);
  for (const auto& kv : key_value) items[at[kv.first]++] = kv.second;
}
inline void group_by_key(int buckets, const std::vector<std::pair<int, int>>& key_value, std::vector<int>& begin,
                         std::vector<int>& items) {
  std::vector<int> at;
  group_by_key(buckets, key_value, begin, items, at);
}

}  // namespace dda
