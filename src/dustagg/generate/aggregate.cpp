#include "dustagg/generate/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dustagg/core/random.hpp"

namespace dustagg {

namespace {

Vec3 rotate_by_quaternion(const Vec3& v, const std::array<double, 4>& q) {
  // v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
  const Vec3 u{q[1], q[2], q[3]};
  const Vec3 t = 2.0 * cross(u, v);
  return v + q[0] * t + cross(u, t);
}

double bounding_radius(const std::vector<Vec3>& x) {
  double r2 = 0.0;
  for (const auto& p : x) r2 = std::max(r2, norm2(p));
  return std::sqrt(r2);
}

void recenter(std::vector<Vec3>& x) {
  const Vec3 c = center_of_mass(x);
  for (auto& p : x) p -= c;
}

// One shot: a random direction d and a start, b's centre far upstream with an impact offset
// uniform over the disk of radius `reach` normal to d.
struct Shot {
  Vec3 d, start;
};
Shot draw_shot(double reach, RandomGenerator& rng) {
  const Vec3 d = rng.unit_vector();
  // Orthonormal basis of the plane normal to d.
  const Vec3 helper = std::abs(d.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 e1 = normalized(cross(d, helper));
  const Vec3 e2 = cross(d, e1);
  double u, v;
  do {
    u = rng.uniform(-1.0, 1.0);
    v = rng.uniform(-1.0, 1.0);
  } while (u * u + v * v > 1.0);
  return {d, reach * (u * e1 + v * e2) - (2.0 * reach) * d};
}

// Shoots cluster b at cluster a (both centred on their centres of mass) until it hits,
// then appends the moved b to a. Both are randomly rotated first.
void shoot_and_stick(std::vector<Vec3>& a, std::vector<Vec3> b, double r, RandomGenerator& rng) {
  const auto qa = rng.rotation_quaternion();
  const auto qb = rng.rotation_quaternion();
  for (auto& p : a) p = rotate_by_quaternion(p, qa);
  for (auto& p : b) p = rotate_by_quaternion(p, qb);
  const double reach = bounding_radius(a) + bounding_radius(b) + 2.0 * r;  // R_1 + R_2 (with monomer radii)
  const double contact2 = 4.0 * r * r;
  for (;;) {
    const auto [d, start] = draw_shot(reach, rng);
    // First touch along +d: smallest s with |a_i - (b_j + start + s d)| = 2r.
    double s_min = std::numeric_limits<double>::infinity();
    for (const Vec3& bj : b) {
      const Vec3 bs = bj + start;
      for (const Vec3& ai : a) {
        const Vec3 w = ai - bs;
        const double wd = dot(w, d);
        if (wd <= 0.0) continue;  // behind b_j: never met moving forward
        const double disc = wd * wd - (norm2(w) - contact2);
        if (disc < 0.0) continue;
        const double s = wd - std::sqrt(disc);
        if (s < s_min) s_min = s;
      }
    }
    if (!std::isfinite(s_min)) continue;  // a miss: draw a new shot
    const Vec3 shift = start + s_min * d;
    for (const Vec3& bj : b) a.push_back(bj + shift);
    recenter(a);
    return;
  }
}

// A cluster of unequal monomers.
struct Cluster {
  std::vector<Vec3> x;
  std::vector<double> r;
};

// Its centre of mass (weights r^3) moved to the origin.
void recenter_weighted(Cluster& c) {
  Vec3 s;
  double w = 0.0;
  for (std::size_t k = 0; k < c.x.size(); ++k) {
    const double m = c.r[k] * c.r[k] * c.r[k];
    s += m * c.x[k];
    w += m;
  }
  const Vec3 center = s / w;
  for (auto& p : c.x) p -= center;
}

double bounding_radius(const Cluster& c) {
  double b = 0.0;
  for (std::size_t k = 0; k < c.x.size(); ++k) b = std::max(b, norm(c.x[k]) + c.r[k]);
  return b;
}

// shoot_and_stick for unequal monomers: first touch at |a_i - b_j| = r_i + r_j.
void shoot_and_stick(Cluster& a, Cluster b, RandomGenerator& rng) {
  const auto qa = rng.rotation_quaternion();
  const auto qb = rng.rotation_quaternion();
  for (auto& p : a.x) p = rotate_by_quaternion(p, qa);
  for (auto& p : b.x) p = rotate_by_quaternion(p, qb);
  const double reach = bounding_radius(a) + bounding_radius(b);
  for (;;) {
    const auto [d, start] = draw_shot(reach, rng);
    double s_min = std::numeric_limits<double>::infinity();
    for (std::size_t jb = 0; jb < b.x.size(); ++jb) {
      const Vec3 bs = b.x[jb] + start;
      for (std::size_t ia = 0; ia < a.x.size(); ++ia) {
        const Vec3 w = a.x[ia] - bs;
        const double wd = dot(w, d);
        if (wd <= 0.0) continue;
        const double touch = a.r[ia] + b.r[jb];
        const double disc = wd * wd - (norm2(w) - touch * touch);
        if (disc < 0.0) continue;
        const double s = wd - std::sqrt(disc);
        if (s < s_min) s_min = s;
      }
    }
    if (!std::isfinite(s_min)) continue;
    const Vec3 shift = start + s_min * d;
    for (std::size_t jb = 0; jb < b.x.size(); ++jb) {
      a.x.push_back(b.x[jb] + shift);
      a.r.push_back(b.r[jb]);
    }
    recenter_weighted(a);
    return;
  }
}

double mean_of(const std::vector<double>& r) {
  double s = 0.0;
  for (double x : r) s += x;
  return s / static_cast<double>(r.size());
}

}  // namespace

Vec3 center_of_mass(const std::vector<Vec3>& x) {
  Vec3 c;
  for (const auto& p : x) c += p;
  return c / static_cast<double>(x.size());
}

double radius_of_gyration(const std::vector<Vec3>& x) {
  const Vec3 c = center_of_mass(x);
  double s = 0.0;
  for (const auto& p : x) s += norm2(p - c);
  return std::sqrt(s / static_cast<double>(x.size()));
}

Aggregate generate_bcca(std::size_t n, double r, std::uint64_t seed) {
  if (n == 0 || (n & (n - 1)) != 0)
    throw std::invalid_argument("BCCA needs N to be a power of two (2^k), got " + std::to_string(n));
  RandomGenerator rng(seed, RandomStream::Bcca);
  std::vector<std::vector<Vec3>> clusters(n, std::vector<Vec3>{Vec3{}});
  while (clusters.size() > 1) {
    std::vector<std::vector<Vec3>> next;
    next.reserve(clusters.size() / 2);
    for (std::size_t k = 0; k + 1 < clusters.size(); k += 2) {
      shoot_and_stick(clusters[k], std::move(clusters[k + 1]), r, rng);
      next.push_back(std::move(clusters[k]));
    }
    clusters = std::move(next);
  }
  return {std::move(clusters[0]), r, {}, "bcca", seed};
}

Aggregate generate_bpca(std::size_t n, double r, std::uint64_t seed) {
  if (n == 0) throw std::invalid_argument("BPCA needs N >= 1");
  RandomGenerator rng(seed, RandomStream::Bpca);
  std::vector<Vec3> cluster{Vec3{}};
  while (cluster.size() < n) shoot_and_stick(cluster, std::vector<Vec3>{Vec3{}}, r, rng);
  return {std::move(cluster), r, {}, "bpca", seed};
}

Aggregate generate_bcca(const std::vector<double>& radii, std::uint64_t seed) {
  const std::size_t n = radii.size();
  if (n == 0 || (n & (n - 1)) != 0)
    throw std::invalid_argument("BCCA needs N to be a power of two (2^k), got " + std::to_string(n));
  RandomGenerator rng(seed, RandomStream::Bcca);
  std::vector<Cluster> clusters(n);
  for (std::size_t k = 0; k < n; ++k) clusters[k] = {{Vec3{}}, {radii[k]}};
  while (clusters.size() > 1) {
    std::vector<Cluster> next;
    next.reserve(clusters.size() / 2);
    for (std::size_t k = 0; k + 1 < clusters.size(); k += 2) {
      shoot_and_stick(clusters[k], std::move(clusters[k + 1]), rng);
      next.push_back(std::move(clusters[k]));
    }
    clusters = std::move(next);
  }
  Aggregate a{std::move(clusters[0].x), mean_of(radii), std::move(clusters[0].r), "bcca", seed};
  return a;
}

Aggregate generate_bpca(const std::vector<double>& radii, std::uint64_t seed) {
  if (radii.empty()) throw std::invalid_argument("BPCA needs N >= 1");
  RandomGenerator rng(seed, RandomStream::Bpca);
  Cluster cluster{{Vec3{}}, {radii[0]}};
  for (std::size_t k = 1; k < radii.size(); ++k) shoot_and_stick(cluster, Cluster{{Vec3{}}, {radii[k]}}, rng);
  return {std::move(cluster.x), mean_of(radii), std::move(cluster.r), "bpca", seed};
}

double mix_number_fraction_of_mass(double w, double m0_kg, double m1_kg) {
  return w >= 1.0 ? 1.0 : (w / m1_kg) / (w / m1_kg + (1.0 - w) / m0_kg);
}

std::vector<std::uint8_t> draw_mix(std::size_t n, double fraction, std::uint64_t seed) {
  if (!(fraction >= 0.0 && fraction <= 1.0)) throw std::invalid_argument("a mix's number fraction lies in [0, 1]");
  const auto n1 = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n)));
  // The first n1 of a random permutation (Fisher-Yates from the end, one draw per place).
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  RandomGenerator rng(seed, RandomStream::Mix);
  for (std::size_t k = 0; k < n1; ++k) {
    const std::size_t pick = k + std::min(n - k - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n - k)));
    std::swap(order[k], order[pick]);
  }
  std::vector<std::uint8_t> material(n, 0);
  for (std::size_t k = 0; k < n1; ++k) material[order[k]] = 1;
  return material;
}

Aggregate generate_aggregate(const GenerateConfig& g, double radius_m) {
  if (g.mixed()) {
    const std::vector<std::uint8_t> material = draw_mix(g.n, g.mix_number_fraction, g.seed);
    std::vector<double> radii = g.radii.identical() ? std::vector<double>(g.n, 1.0) : draw_radii(g.radii, 1.0, g.n, g.seed);
    for (std::size_t k = 0; k < g.n; ++k) radii[k] *= material[k] ? g.mix_radius_m : radius_m;
    Aggregate a = g.kind == "bcca" ? generate_bcca(radii, g.seed) : generate_bpca(radii, g.seed);
    a.radius_distribution = g.radii.describe();
    a.material = material;
    return a;
  }
  if (g.radii.identical()) return g.kind == "bcca" ? generate_bcca(g.n, radius_m, g.seed) : generate_bpca(g.n, radius_m, g.seed);
  const std::vector<double> radii = draw_radii(g.radii, radius_m, g.n, g.seed);
  Aggregate a = g.kind == "bcca" ? generate_bcca(radii, g.seed) : generate_bpca(radii, g.seed);
  a.radius_distribution = g.radii.describe();
  return a;
}

std::size_t count_overlaps(const std::vector<Vec3>& x, const std::vector<double>& radii, double tol) {
  std::size_t c = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double lim = (radii[i] + radii[j]) * (1.0 - tol);
      if (norm2(x[i] - x[j]) < lim * lim) ++c;
    }
  return c;
}

bool is_connected(const std::vector<Vec3>& x, const std::vector<double>& radii, double tol) {
  std::vector<char> seen(x.size(), 0);
  std::vector<std::size_t> stack{0};
  seen[0] = 1;
  std::size_t reached = 1;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double lim = (radii[i] + radii[j]) * (1.0 + tol);
      if (!seen[j] && norm2(x[i] - x[j]) <= lim * lim) {
        seen[j] = 1;
        ++reached;
        stack.push_back(j);
      }
    }
  }
  return reached == x.size();
}

std::size_t count_overlaps(const std::vector<Vec3>& x, double r, double tol) {
  std::size_t c = 0;
  const double lim2 = std::pow(2.0 * r * (1.0 - tol), 2);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if (norm2(x[i] - x[j]) < lim2) ++c;
  return c;
}

bool is_connected(const std::vector<Vec3>& x, double r, double tol) {
  const double lim2 = std::pow(2.0 * r * (1.0 + tol), 2);
  std::vector<char> seen(x.size(), 0);
  std::vector<std::size_t> stack{0};
  seen[0] = 1;
  std::size_t reached = 1;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j = 0; j < x.size(); ++j)
      if (!seen[j] && norm2(x[i] - x[j]) <= lim2) {
        seen[j] = 1;
        ++reached;
        stack.push_back(j);
      }
  }
  return reached == x.size();
}

}  // namespace dustagg
