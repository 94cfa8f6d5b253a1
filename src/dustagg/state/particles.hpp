// Particle state, structure of arrays. SI units: positions [m], velocities [m/s],
// angular velocities [rad/s], forces [N], torques [N m].
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dustagg/core/vec3.hpp"

namespace dustagg {

struct Particles {
  std::vector<Vec3> x, v, omega;   // dynamical state
  std::vector<Vec3> force, torque; // from the last force evaluation
  std::vector<double> radius;      // [m]
  std::vector<double> mass;        // [kg]
  std::vector<double> inertia;     // moment of inertia 2/5 m r^2 [kg m^2]
  std::vector<std::uint16_t> species;  // index into the pair-constant table
  std::vector<std::uint8_t> material;  // which material of the run (0: the run's [material])

  std::size_t size() const { return x.size(); }

  // Appends a monomer with zero force and torque; mass and inertia from radius and density.
  void add(const Vec3& pos, const Vec3& vel, const Vec3& ang_vel, double radius_m,
           double density_kg_m3, std::uint8_t material_index = 0);
};

}  // namespace dustagg
