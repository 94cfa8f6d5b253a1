#include "dustagg/protocol/presets.hpp"

#include <algorithm>
#include <stdexcept>

namespace dustagg {

const std::vector<std::string>& protocol_preset_names() {
  static const std::vector<std::string> names = {"converged", "paper-2019"};
  return names;
}

double compression_speed_floor(double phi_low, double cap_phi) { return std::min(cap_phi, 0.5 * phi_low); }

ProtocolPreset protocol_preset(const std::string& name) {
  ProtocolPreset p;
  p.name = name;
  if (name == "converged") {
    p.compress.speed_factor = 1.0;
    p.compress.speed_phi_max = kCompressionSpeedCapPhi;
    p.compress.dt_tc = 0.2;
    p.compress.max_speed_over_v_break = kStaticCompressionSpeedOverVBreak;
    p.compress.settle_steps = 10000;  // the same time as 20,000 steps of 0.1 t_c
    p.compress.average_steps = 1000;
    p.floor_from_lowest_target = true;
    p.stretch.boundary_speed_factor = kStaticBoundarySpeedFactor;
    p.stretch.max_speed_over_v_break = kStaticStretchSpeedOverVBreak;
    p.stretch.dt_tc = 0.4;
    p.stretch.average_strain = 0.001;
    // Stop on a collapse, not a fluctuation: below stop_stress_fraction of the maximum for
    // 10% of strain (100 windows of 0.1%).
    p.stretch.stop_windows_below = 100;
    // A loose aggregate still unfolding at 0.4 phi_init (N = 16384 at phi_init 0.01-0.02) is
    // stretched on until its maximum lies those 100 windows back.
    p.stretch.extend_phi_fraction = 0.1;
  } else if (name == "paper-2019") {
    p.compress.speed_factor = 1.0;
    p.compress.settle_steps = 20000;
    p.compress.average_steps = 2000;
    p.stretch.boundary_speed_m_s = 0.1;
    p.stretch.average_steps = 10000;
  } else {
    throw std::invalid_argument("unknown protocol '" + name + "'");
  }
  return p;
}

}  // namespace dustagg
