// Inclusive prefix sum in place: counts become running totals. Counting sorts use it with
// the count of bucket b stored at b + 1 (entry 0 zero), which makes entry b where bucket b
// begins. The running sum lives in a register: summed through memory (a[k + 1] += a[k]),
// each addition would wait for the store before it.
#pragma once

#include <cstdint>
#include <vector>

namespace dustagg {

inline void prefix_sum(std::vector<std::uint32_t>& a) {
  std::uint32_t sum = 0;
  for (std::uint32_t& e : a) {
    sum += e;
    e = sum;
  }
}

}  // namespace dustagg
