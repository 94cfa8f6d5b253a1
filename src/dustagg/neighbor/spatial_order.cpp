#include "dustagg/neighbor/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dustagg {

namespace {

constexpr int kBitsPerAxis = 21;  // 3 x 21 = 63 bits: one 64-bit key

// Spreads the low 21 bits of v so that bit b lands on bit 3b.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// The cell index along one axis, 0 .. 2^21 - 1.
std::uint64_t cell(double x, double lo, double extent) {
  constexpr double cells = static_cast<double>(1u << kBitsPerAxis);
  if (!(extent > 0.0)) return 0;
  const double u = std::floor((x - lo) / extent * cells);
  return static_cast<std::uint64_t>(std::clamp(u, 0.0, cells - 1.0));
}

}  // namespace

std::uint64_t morton_key(const Vec3& x, const Vec3& lo, const Vec3& extent) {
  return spread_bits(cell(x.x, lo.x, extent.x)) | spread_bits(cell(x.y, lo.y, extent.y)) << 1 |
         spread_bits(cell(x.z, lo.z, extent.z)) << 2;
}

std::vector<std::uint32_t> morton_order(const std::vector<Vec3>& x) {
  Vec3 lo, hi;
  if (!x.empty()) lo = hi = x[0];
  for (const Vec3& p : x)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  const Vec3 extent = hi - lo;  // the largest coordinate is clamped into the last cell
  std::vector<std::uint64_t> key(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) key[i] = morton_key(x[i], lo, extent);
  std::vector<std::uint32_t> order(x.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

}  // namespace dustagg
