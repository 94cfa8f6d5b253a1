// Counter-based random numbers (Philox4x64-10, Random123): the value drawn depends only on
// (seed, stream, counter), never on thread count or call order elsewhere, and is the same
// with every compiler. The distributions are written here because std::*_distribution
// differ between standard libraries.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <Random123/philox.h>

#include "dustagg/core/vec3.hpp"

namespace dustagg {

// Every stream the code draws from is named here, so that no two uses collide.
enum class RandomStream : std::uint64_t {
  TestCluster = 1,  // small clusters for the demo and the tests
  Jostle = 2,       // initial velocities of jostled clusters
  Bcca = 3,         // ballistic cluster-cluster aggregation
  Bpca = 4,         // ballistic particle-cluster aggregation
  Radii = 5,        // monomer radii drawn from a size distribution
  Mix = 6,          // which monomers of a two-material mix are of the second material
};

class RandomGenerator {
 public:
  RandomGenerator(std::uint64_t seed, RandomStream stream) : key_{{seed, static_cast<std::uint64_t>(stream)}} {}

  std::uint64_t counter() const { return counter_; }
  void set_counter(std::uint64_t c) { counter_ = c; }

  // Uniform on [0, 1) with 53 random bits.
  double uniform() {
    r123::Philox4x64::ctr_type ctr{{counter_++, 0, 0, 0}};
    const auto out = r123::Philox4x64()(ctr, key_);
    return static_cast<double>(out[0] >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Uniform on the unit sphere, by rejection from the cube: only +, *, / and sqrt, which
  // IEEE 754 rounds exactly, so the result is the same on every machine (unlike sin/cos).
  Vec3 unit_vector() {
    for (;;) {
      const Vec3 p{uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-1.0, 1.0)};
      const double r2 = norm2(p);
      if (r2 > 1e-6 && r2 <= 1.0) return p / std::sqrt(r2);
    }
  }

  // Uniform random rotation, as a unit quaternion (w, x, y, z) drawn uniformly from the
  // 3-sphere by rejection (same exactness argument as unit_vector).
  std::array<double, 4> rotation_quaternion() {
    for (;;) {
      const std::array<double, 4> q{uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-1.0, 1.0)};
      const double r2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
      if (r2 > 1e-6 && r2 <= 1.0) {
        const double s = 1.0 / std::sqrt(r2);
        return {q[0] * s, q[1] * s, q[2] * s, q[3] * s};
      }
    }
  }

 private:
  r123::Philox4x64::key_type key_;
  std::uint64_t counter_ = 0;
};

}  // namespace dustagg
