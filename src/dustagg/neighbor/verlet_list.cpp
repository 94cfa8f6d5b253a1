#include "dustagg/neighbor/verlet_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace dustagg {

VerletList::VerletList(double cutoff_m, double skin_m) : cutoff_(cutoff_m), skin_(skin_m) {
  if (!(cutoff_m > 0.0) || !(skin_m > 0.0))
    throw std::invalid_argument("neighbour cutoff and skin must be positive");
}

void VerletList::build(const std::vector<Vec3>& x, const PeriodicBox& box) {
  const double range = cutoff_ + skin_;
  const double range2 = range * range;
  const Vec3& L = box.length();
  std::array<int, 3> nc{};
  for (int a = 0; a < 3; ++a) nc[a] = std::max(1, static_cast<int>(std::floor(L[a] / range)));
  const std::size_t ncells = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];

  auto cell_coord = [&](double xa, int a) {
    int c = static_cast<int>(std::floor((xa + 0.5 * L[a]) / L[a] * nc[a]));
    return std::clamp(c, 0, nc[a] - 1);
  };
  auto cell_index = [&](int cx, int cy, int cz) {
    return (static_cast<std::size_t>(cz) * nc[1] + cy) * nc[0] + cx;
  };

  // Counting sort of particles into cells. Cell c's members end up at
  // cell_members_[cell_start_[c + 1] .. cell_start_[c + 2]): the counts summed into each
  // cell's end at c + 1, filling from the last particle down turns that end into the cell's
  // start, with no second array over the cells (a sparse aggregate's box has millions).
  const std::size_t n = x.size();
  std::vector<std::uint32_t> cell_of(n);
  cell_start_.assign(ncells + 2, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of[i] = static_cast<std::uint32_t>(
        cell_index(cell_coord(x[i].x, 0), cell_coord(x[i].y, 1), cell_coord(x[i].z, 2)));
    ++cell_start_[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < ncells + 2; ++c) cell_start_[c] += cell_start_[c - 1];
  cell_members_.resize(n);
  for (std::size_t i = n; i-- > 0;) cell_members_[--cell_start_[cell_of[i] + 1]] = static_cast<std::uint32_t>(i);

  // Each particle looks at the distinct cells within one cell of its own: 27 when every axis
  // has three cells or more, fewer otherwise (deduplicated, so no pair is seen twice from one
  // side). The order of the cells does not matter: the pairs are sorted at the end.
  const bool all_distinct = nc[0] >= 3 && nc[1] >= 3 && nc[2] >= 3;
  pairs_.clear();
  std::vector<std::size_t> neighbor_cells;
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = cell_coord(x[i].x, 0), cy = cell_coord(x[i].y, 1), cz = cell_coord(x[i].z, 2);
    neighbor_cells.clear();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          neighbor_cells.push_back(cell_index((cx + dx + nc[0]) % nc[0], (cy + dy + nc[1]) % nc[1],
                                              (cz + dz + nc[2]) % nc[2]));
    if (!all_distinct) {
      std::sort(neighbor_cells.begin(), neighbor_cells.end());
      neighbor_cells.erase(std::unique(neighbor_cells.begin(), neighbor_cells.end()), neighbor_cells.end());
    }
    for (std::size_t c : neighbor_cells) {
      for (std::uint32_t m = cell_start_[c + 1]; m < cell_start_[c + 2]; ++m) {
        const std::uint32_t j = cell_members_[m];
        if (j <= i) continue;
        if (norm2(box.minimum_image(x[i] - x[j]).dr) < range2)
          pairs_.push_back({static_cast<std::uint32_t>(i), j});
      }
    }
  }
  std::sort(pairs_.begin(), pairs_.end());
  x_at_build_ = x;
  length_at_build_ = L;
  ++builds_;
}

bool VerletList::exceeds_skin(double max_displacement2, const PeriodicBox& box) const {
  const double box_change = norm(box.length() - length_at_build_);
  return 2.0 * std::sqrt(max_displacement2) + box_change >= skin_;
}

std::vector<NeighborPair> all_pairs_within(const std::vector<Vec3>& x, const PeriodicBox& box,
                                           double range) {
  std::vector<NeighborPair> out;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if (norm(box.minimum_image(x[i] - x[j]).dr) < range)
        out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
  return out;
}

}  // namespace dustagg
