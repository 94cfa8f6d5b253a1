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

namespace {
constexpr std::size_t kMaxCellsPerParticle = 32;
}  // namespace

void VerletList::build(const std::vector<Vec3>& x, const PeriodicBox& box, int threads) {
  const double range = cutoff_ + skin_;
  const double range2 = range * range;
  const Vec3& L = box.length();
  const std::size_t n = x.size();
  // Cells of side `range` or more. In a sparse box (an aggregate in its spanning box has
  // hundreds of such cells per monomer) the cells grow until there are at most
  // kMaxCellsPerParticle per monomer: the grid's memory stays O(N), for a few more candidates.
  std::array<int, 3> nc{};
  for (int a = 0; a < 3; ++a) nc[a] = std::max(1, static_cast<int>(std::floor(L[a] / range)));
  auto count_cells = [&] { return static_cast<double>(nc[0]) * nc[1] * nc[2]; };
  const double max_cells = static_cast<double>(kMaxCellsPerParticle) * static_cast<double>(std::max<std::size_t>(n, 1));
  if (count_cells() > max_cells) {
    const double shrink = std::cbrt(count_cells() / max_cells);
    for (int a = 0; a < 3; ++a) nc[a] = std::max(1, static_cast<int>(std::floor(nc[a] / shrink)));
  }
  const std::size_t ncells = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];

  auto cell_coord = [&](double xa, int a) {
    int c = static_cast<int>(std::floor((xa + 0.5 * L[a]) / L[a] * nc[a]));
    return std::clamp(c, 0, nc[a] - 1);
  };
  auto cell_index = [&](int cx, int cy, int cz) {
    return (static_cast<std::size_t>(cz) * nc[1] + cy) * nc[0] + cx;
  };
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) cell_of_[i] = {cell_coord(x[i].x, 0), cell_coord(x[i].y, 1), cell_coord(x[i].z, 2)};
  auto cell_of = [&](std::size_t i) { return cell_index(cell_of_[i][0], cell_of_[i][1], cell_of_[i][2]); };

  // Particles grouped by cell, each cell's members in increasing order, in O(N): a sparse
  // box has up to kMaxCellsPerParticle cells per monomer, so nothing here runs over all cells.
  // cells_ is all zeros between builds (only the occupied cells are set, and reset at the
  // end), so it is cleared only when it grows or when a build did not finish.
  if (cells_.size() < ncells || !cells_clean_) cells_.assign(std::max(ncells, cells_.size()), CellRange{});
  cells_clean_ = false;
  for (std::size_t i = 0; i < n; ++i) ++cells_[cell_of(i)].end;  // the counts
  // Each cell gets its range where its first member comes, from its count; `end` then fills
  // it. Ranges are 1-based (begin 0 is an empty cell).
  cell_members_.resize(n);
  std::uint32_t next = 1;
  for (std::size_t i = 0; i < n; ++i) {
    CellRange& c = cells_[cell_of(i)];
    if (c.begin == 0) {
      c.begin = next;
      next += c.end;
      c.end = c.begin;
    }
    cell_members_[c.end++ - 1] = static_cast<std::uint32_t>(i);
  }

  // Each particle looks at the distinct cells within one cell of its own: 3 per axis when the
  // axis has three cells or more, else all of the axis's 1 or 2 (so no pair is seen twice
  // from one side). The wrap is a comparison, not a modulo.
  auto axis_cells = [&](int c, int a, std::array<int, 3>& out) {
    if (nc[a] >= 3) {
      out = {c == 0 ? nc[a] - 1 : c - 1, c, c + 1 == nc[a] ? 0 : c + 1};
      return 3;
    }
    out = {0, 1, 0};
    return nc[a];
  };
  // The particles in contiguous ranges, one per thread. Each particle's partners are sorted
  // on their own, so the ranges joined in order are sorted by (i, j): the same list on any
  // number of threads.
  threads = std::max(1, threads);
  thread_pairs_.resize(static_cast<std::size_t>(threads));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int t = 0; t < threads; ++t) {
    std::vector<NeighborPair>& out = thread_pairs_[static_cast<std::size_t>(t)];
    out.clear();
    const std::size_t i_first = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
    const std::size_t i_last = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads);
    for (std::size_t i = i_first; i < i_last; ++i) {
      std::array<int, 3> cx, cy, cz;
      const int nx = axis_cells(cell_of_[i][0], 0, cx), ny = axis_cells(cell_of_[i][1], 1, cy), nz = axis_cells(cell_of_[i][2], 2, cz);
      const std::size_t first = out.size();
      for (int a = 0; a < nz; ++a)
        for (int b = 0; b < ny; ++b)
          for (int c = 0; c < nx; ++c) {
            const CellRange cell = cells_[cell_index(cx[c], cy[b], cz[a])];
            for (std::uint32_t m = cell.begin; m < cell.end; ++m) {
              const std::uint32_t j = cell_members_[m - 1];
              if (j <= i) continue;
              if (norm2(box.minimum_image(x[i] - x[j]).dr) < range2) out.push_back({static_cast<std::uint32_t>(i), j});
            }
          }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());  // a handful (std::sort takes so few by insertion)
    }
  }
  for (std::size_t i = 0; i < n; ++i) cells_[cell_of(i)] = CellRange{};
  cells_clean_ = true;
  pairs_.clear();
  for (const auto& part : thread_pairs_) pairs_.insert(pairs_.end(), part.begin(), part.end());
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
