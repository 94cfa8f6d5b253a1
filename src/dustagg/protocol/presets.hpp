// The protocol presets: the defaults a run config starts from before its own keys.
//
//   "converged" (the default): every choice measured to give the static, converged strength
//     (docs/validation.md, "The protocol"): the compression's faces at c_s,eff(phi) held
//     within [phi_low/2, 0.05] (phi_low the lowest target it passes) at 0.2 t_c; the stretch
//     at v_b = kStaticBoundarySpeedFactor c_s,eff(phi_init), 0.4 t_c, windows of 0.1% strain;
//     the compression's faces at most kStaticCompressionSpeedOverVBreak v_break and v_b at
//     most kStaticStretchSpeedOverVBreak v_break.
//   "paper-2019": Tatsuuma et al. 2019 as printed: the compression at c_s,eff(phi), v_b =
//     0.1 m/s, windows of 10,000 steps, 0.1 t_c throughout.
#pragma once

#include <string>
#include <vector>

#include "dustagg/protocol/compress.hpp"
#include "dustagg/protocol/stretch.hpp"

namespace dustagg {

// The converged compression's cap: c_s,eff is evaluated at phi <= this.
inline constexpr double kCompressionSpeedCapPhi = 0.05;

struct ProtocolPreset {
  std::string name;
  CompressConfig compress;
  StretchConfig stretch;
  // The compression's floor follows its lowest target (speed_phi_min = min(cap, phi_low/2))
  // unless the config sets it.
  bool floor_from_lowest_target = false;
};

const std::vector<std::string>& protocol_preset_names();
// Throws std::invalid_argument for an unknown name.
ProtocolPreset protocol_preset(const std::string& name);

// The converged compression's floor for a compression whose lowest target (the lowest
// snapshot, or the target) is phi_low.
double compression_speed_floor(double phi_low, double cap_phi);

}  // namespace dustagg
