#include "dustagg/state/particles.hpp"

#include <numbers>

namespace dustagg {

void Particles::add(const Vec3& pos, const Vec3& vel, const Vec3& ang_vel, double radius_m,
                    double density_kg_m3, std::uint8_t material_index) {
  const double m = 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m * density_kg_m3;
  x.push_back(pos);
  v.push_back(vel);
  omega.push_back(ang_vel);
  force.push_back({});
  torque.push_back({});
  radius.push_back(radius_m);
  mass.push_back(m);
  inertia.push_back(0.4 * m * radius_m * radius_m);
  species.push_back(0);
  material.push_back(material_index);
}

}  // namespace dustagg
