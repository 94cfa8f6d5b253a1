#include "dustagg/physics/jkr.hpp"

#include <algorithm>
#include <cmath>

namespace dustagg::physics::jkr {

namespace {
const double kCbrt6 = std::cbrt(6.0);
}

double force_over_Fc(double x) { return 4.0 * (x * x * x - x * std::sqrt(x)); }

double overlap_over_deltac(double x) { return kCbrt6 * (2.0 * x * x - 4.0 / 3.0 * std::sqrt(x)); }

double energy_over_Fc_deltac(double x) {
  const double x2 = x * x;
  return 4.0 * kCbrt6 * (0.8 * x2 * x2 * x - 4.0 / 3.0 * x2 * x * std::sqrt(x) + x2 / 3.0);
}

double stiffness_over_Fc_per_deltac(double x) {
  const double sx = std::sqrt(x);
  return 4.0 * (3.0 * x * x - 1.5 * sx) / (kCbrt6 * (4.0 * x - 2.0 / (3.0 * sx)));
}

double contact_radius_ratio(double d, double guess) {
  const double y_break = std::sqrt(kXBreak);
  if (d <= -1.0) return kXBreak;  // at (or past) the breaking point: the branch ends there
  // f(y) = 2 y^4 - 4/3 y - c = 0, with c = d / 6^(1/3); f is convex for y > 0.
  const double c = d / kCbrt6;
  // Start: an upper bound of the root. For y >= 1, 2 y^4 - 4/3 y >= 2/3 y^4, so y0 =
  // max(1, (3/2 |c|)^(1/4)) has f(y0) >= 0 when c >= 0; for c < 0 the root is below 1.
  // A warm start that lies at or above the root is used as it is (the usual case, one or two
  // Newton steps); otherwise the bound.
  double y = 0.0;
  if (guess > 0.0) {
    const double yg = std::sqrt(guess);
    const double fg = 2.0 * yg * yg * yg * yg - 4.0 / 3.0 * yg - c;
    if (yg > y_break && fg >= 0.0) y = yg;
  }
  if (y == 0.0) y = std::max(1.0, std::sqrt(std::sqrt(1.5 * std::abs(c))));
  for (int it = 0; it < 100; ++it) {
    const double y3 = y * y * y;
    const double f = 2.0 * y3 * y - 4.0 / 3.0 * y - c;
    const double fp = 8.0 * y3 - 4.0 / 3.0;
    if (fp <= 0.0) break;  // reached the fold at the breaking point
    const double step = f / fp;
    y -= step;
    if (std::abs(step) <= 1e-15 * y) break;
  }
  y = std::max(y, y_break);
  return y * y;
}

double break_energy_over_Fc_deltac() {
  return energy_over_Fc_deltac(kXBreak) - energy_over_Fc_deltac(1.0);
}

}  // namespace dustagg::physics::jkr
