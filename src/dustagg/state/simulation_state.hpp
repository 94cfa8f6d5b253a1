// Everything needed to continue a run bit for bit: particles with their last forces, box and
// face speeds, every contact's state, the energy ledger, step and time.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dustagg/core/vec3.hpp"
#include "dustagg/physics/contact_law.hpp"
#include "dustagg/state/energy_ledger.hpp"

namespace dustagg {

struct SavedContact {
  std::uint32_t i = 0, j = 0;  // i < j
  physics::ContactState state;
};

struct SimulationState {
  std::uint64_t step = 0;
  double time_s = 0.0;
  Vec3 box_length, box_length_rate;
  EnergyLedger ledger;
  physics::ContactEnergy elastic;     // from the last force evaluation
  std::array<double, 6> virial{};     // from the last force evaluation
  double boundary_work_J = 0.0;       // work the moving faces have done on the system
  double boundary_power_W = 0.0;      // its rate at the last force evaluation
  std::vector<Vec3> x, v, omega, force, torque;
  std::vector<double> radius;
  std::vector<std::uint8_t> material;  // each monomer's material index; empty: all material 0
  std::vector<SavedContact> contacts;  // sorted by (i, j)
};

}  // namespace dustagg
