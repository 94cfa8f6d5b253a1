#include "dustagg/neighbor/verlet_list.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "dustagg/core/prefix_sum.hpp"

namespace dustagg {

VerletList::VerletList(double cutoff_m, double skin_m) : cutoff_(cutoff_m), skin_(skin_m), next_skin_(skin_m) {
  if (!(cutoff_m > 0.0) || !(skin_m > 0.0))
    throw std::invalid_argument("neighbour cutoff and skin must be positive");
}

namespace {
constexpr std::size_t kMaxCellsPerParticle = 32;
}  // namespace

void VerletList::set_reach(std::vector<double> reach_m, double margin_m) {
  reach_ = std::move(reach_m);
  reach_margin_ = margin_m;
  double r_max = 0.0;
  for (double r : reach_) r_max = std::max(r_max, r);
  if (!reach_.empty() && 2.0 * r_max + margin_m > cutoff_ * (1.0 + 1e-12))
    throw std::invalid_argument("neighbour reach: two of the largest radii and the margin exceed the cutoff");
}

void VerletList::set_skin_for_next_build(double skin_m) {
  if (!(skin_m > 0.0)) throw std::invalid_argument("neighbour skin must be positive");
  next_skin_ = skin_m;
}

void VerletList::build(const std::vector<Vec3>& x, const PeriodicBox& box, int threads, ThreadTeam* team) {
  skin_ = next_skin_;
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
    return (static_cast<std::uint32_t>(cz) * static_cast<std::uint32_t>(nc[1]) + static_cast<std::uint32_t>(cy)) *
               static_cast<std::uint32_t>(nc[0]) +
           static_cast<std::uint32_t>(cx);
  };
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) cell_of_[i] = cell_index(cell_coord(x[i].x, 0), cell_coord(x[i].y, 1), cell_coord(x[i].z, 2));

  // The particles sorted by cell index (a counting sort; each cell's members in increasing
  // order), with their positions copied into that order: a row of cells along x is then one
  // contiguous range of candidates, read in sequence. Cell c's count goes to c + 2, so that
  // after the sums entry c + 1 is where c starts, and after the placement (which advances it)
  // where c + 1 starts: cell_start_[c] is then where cell c begins.
  cell_start_.assign(ncells + 2, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 2];
  prefix_sum(cell_start_);
  sorted_id_.resize(n);
  sorted_x_.resize(n);
  const bool per_pair = !reach_.empty();
  if (per_pair && reach_.size() != n) throw std::invalid_argument("neighbour reach: one radius per particle");
  sorted_reach_.resize(per_pair ? n : 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t m = cell_start_[cell_of_[i] + 1]++;
    sorted_id_[m] = static_cast<std::uint32_t>(i);
    sorted_x_[m] = x[i];
    if (per_pair) sorted_reach_[m] = reach_[i];
  }
  const double extra = reach_margin_ + skin_;  // a pair's own range: reach_i + reach_j + extra

  // The distinct cells within one cell of a particle's own: 3 per axis when the axis has
  // three cells or more, else all of the axis's 1 or 2. The wrap is a comparison, not a
  // modulo. Each pair of cells is searched once, from the one with the smaller index (the
  // relation "within one cell" is symmetric), and a cell with itself once per particle, for
  // the partners after it: every pair is found once.
  auto axis_cells = [&](int c, int a, std::array<int, 3>& out) {
    if (nc[a] >= 3) {
      out = {c == 0 ? nc[a] - 1 : c - 1, c, c + 1 == nc[a] ? 0 : c + 1};
      return 3;
    }
    out = {0, 1, 0};
    return nc[a];
  };
  // Along x the cells of a row are consecutive in the sorted order: the cells of a row above
  // one's own (a larger index) in one range, or two where the row wraps; in one's own row the
  // cells after one's own.
  auto row_ranges = [&](int cx, bool own_row, std::array<std::array<int, 2>, 2>& out) {  // x-cell ranges [first, last)
    std::array<int, 3> cells;
    const int k = axis_cells(cx, 0, cells);
    int ranges = 0;
    for (int c = 0; c < k; ++c) {
      if (own_row && cells[c] <= cx) continue;
      if (ranges > 0 && out[ranges - 1][1] == cells[c]) {
        ++out[ranges - 1][1];
        continue;
      }
      out[ranges++] = {cells[c], cells[c] + 1};
    }
    if (ranges == 2 && out[1][1] == out[0][0]) {  // the wrapped cell comes first in memory: join
      out[0][0] = out[1][0];
      ranges = 1;
    }
    return ranges;
  };
  // The particles in the sorted order, in chunks that the threads take as they come free
  // (the work per particle varies with the local density), each thread with the pairs it
  // finds as (smaller index, larger index) in any order; then all are sorted into (i, j)
  // order by a counting sort on i: the same list on any number of threads. In the sorted
  // order the members of a cell come one after the other: they share the ranges they
  // search, and the ranges stay in the cache from one cell to the next.
  // An interior cell (no neighbour across a face) searches the rows of larger index at fixed
  // offsets from its own: (y + 1, z), then (y - 1, z + 1), (y, z + 1), (y + 1, z + 1). Next
  // to a face a larger index can lie across the wrap: those cells take the general path.
  const std::uint32_t row_x = static_cast<std::uint32_t>(nc[0]), layer = row_x * static_cast<std::uint32_t>(nc[1]);
  const std::array<std::uint32_t, 4> upper_rows = {row_x, layer - row_x, layer, layer + row_x};
  threads = std::max(1, threads);
  thread_pairs_.resize(static_cast<std::size_t>(threads));
  for (auto& part : thread_pairs_) part.clear();  // the team may come smaller than asked
  constexpr std::size_t kChunk = 512;
  const std::int64_t chunks = static_cast<std::int64_t>((n + kChunk - 1) / kChunk);
  std::atomic<std::int64_t> next_chunk{0};  // the next chunk a thread takes
  auto find_pairs = [&](int member, int) {
    // A vector of this thread's own while it grows (its capacity kept from build to build):
    // the vectors' headers in thread_pairs_ share a cache line, which each push_back would
    // pull from the other core.
    std::vector<NeighborPair> out;
    out.swap(thread_pairs_[static_cast<std::size_t>(member)]);
    for (std::int64_t chunk = next_chunk.fetch_add(1, std::memory_order_relaxed); chunk < chunks;
         chunk = next_chunk.fetch_add(1, std::memory_order_relaxed)) {
      const std::size_t m_begin = static_cast<std::size_t>(chunk) * kChunk;
      const std::size_t m_end = std::min(m_begin + kChunk, n);
      std::array<std::array<std::uint32_t, 2>, 18> ranges;  // the cell's ranges of sorted places
      int nranges = 0;
      bool interior = false;
      std::uint32_t cell_end = 0;
      for (std::size_t m = m_begin; m < m_end; ++m) {
        const std::uint32_t i = sorted_id_[m];
        if (m == m_begin || m >= cell_end) {  // the first member of a cell (in this chunk)
          const std::uint32_t cell = cell_of_[i];
          cell_end = cell_start_[cell + 1];
          nranges = 0;
          // The cell's coordinates again from the position (as cell_of_ has them: cheaper than
          // dividing the index). Interior: no neighbour lies across a face.
          const int cx = cell_coord(sorted_x_[m].x, 0), cy = cell_coord(sorted_x_[m].y, 1), cz = cell_coord(sorted_x_[m].z, 2);
          interior = cx >= 1 && cx + 1 < nc[0] && cy >= 1 && cy + 1 < nc[1] && cz >= 1 && cz + 1 < nc[2];
          if (interior) {
            // Nothing wraps: the cell after one's own, the row above (y + 1), and the three
            // rows of the layer above (z + 1), each three cells from x - 1 to x + 1.
            ranges[nranges++] = {cell_start_[cell + 1], cell_start_[cell + 2]};
            for (const std::uint32_t row_offset : upper_rows)
              ranges[nranges++] = {cell_start_[cell + row_offset - 1], cell_start_[cell + row_offset + 2]};
          } else {
            std::array<int, 3> ys, zs;
            const int ny = axis_cells(cy, 1, ys), nz = axis_cells(cz, 2, zs);
            const std::uint32_t own_row = cell_index(0, cy, cz);
            for (int a = 0; a < nz; ++a)
              for (int b = 0; b < ny; ++b) {
                const std::uint32_t row = cell_index(0, ys[b], zs[a]);
                if (row < own_row) continue;
                std::array<std::array<int, 2>, 2> xr;
                const int nr = row_ranges(cx, row == own_row, xr);
                for (int r = 0; r < nr; ++r) ranges[nranges++] = {cell_start_[row + xr[r][0]], cell_start_[row + xr[r][1]]};
              }
          }
        }
        const Vec3 xi = sorted_x_[m];
        const double reach_i = per_pair ? sorted_reach_[m] + extra : 0.0;
        // Between cells that do not wrap the plain difference is the minimum image wherever
        // the distance is below the range (each component is then under a third of the box),
        // and further apart neither image is in range: the same pairs without the image test.
        auto search = [&](std::uint32_t k_first, std::uint32_t k_last, auto wraps, auto own_range) {
          for (std::uint32_t k = k_first; k < k_last; ++k) {
            const Vec3 d = wraps ? box.minimum_image(xi - sorted_x_[k]).dr : xi - sorted_x_[k];
            double lim2 = range2;
            if constexpr (decltype(own_range)::value) {
              const double lim = reach_i + sorted_reach_[k];
              lim2 = lim * lim;
            }
            if (norm2(d) < lim2) {
              const std::uint32_t j = sorted_id_[k];
              out.push_back({std::min(i, j), std::max(i, j)});
            }
          }
        };
        auto search_all = [&](auto wraps, auto own_range) {
          search(static_cast<std::uint32_t>(m) + 1, cell_end, wraps, own_range);  // the partners after it in its own cell
          for (int r = 0; r < nranges; ++r) search(ranges[r][0], ranges[r][1], wraps, own_range);
        };
        if (per_pair) {
          if (interior) search_all(std::false_type{}, std::true_type{});
          else search_all(std::true_type{}, std::true_type{});
        } else {
          if (interior) search_all(std::false_type{}, std::false_type{});
          else search_all(std::true_type{}, std::false_type{});
        }
      }
    }
    out.swap(thread_pairs_[static_cast<std::size_t>(member)]);
  };
  (team ? *team : ThreadTeam::shared()).run(threads, find_pairs);
  // The counting sort: rows by i, then each row's few partners by j.
  std::vector<std::uint32_t>& row_start = row_start_;
  row_start.assign(n + 1, 0);
  for (const auto& part : thread_pairs_)
    for (const NeighborPair& pr : part) ++row_start[pr.i + 1];
  prefix_sum(row_start);
  previous_pairs_.swap(pairs_);
  pairs_.resize(row_start[n]);
  for (const auto& part : thread_pairs_)
    for (const NeighborPair& pr : part) pairs_[row_start[pr.i]++] = pr;
  // row_start[i] is now where row i + 1 begins. A row holds a few pairs (1.3 on average in
  // an aggregate): an insertion sort, without std::sort's set-up per call.
  for (std::size_t i = 0, begin = 0; i < n; begin = row_start[i++])
    for (std::size_t k = begin + 1; k < row_start[i]; ++k) {
      const NeighborPair pr = pairs_[k];
      std::size_t slot = k;
      for (; slot > begin && pr.j < pairs_[slot - 1].j; --slot) pairs_[slot] = pairs_[slot - 1];
      pairs_[slot] = pr;
    }
  x_at_build_ = x;
  length_at_build_ = L;
  ++builds_;
}

double VerletList::closing_since_build(double max_displacement2, const PeriodicBox& box) const {
  return 2.0 * std::sqrt(max_displacement2) + norm(box.length() - length_at_build_);
}

bool VerletList::exceeds_skin(double max_displacement2, const PeriodicBox& box) const {
  return closing_since_build(max_displacement2, box) >= skin_;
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

std::vector<NeighborPair> all_pairs_within(const std::vector<Vec3>& x, const PeriodicBox& box,
                                           const std::vector<double>& reach, double extra) {
  std::vector<NeighborPair> out;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if (norm(box.minimum_image(x[i] - x[j]).dr) < reach[i] + reach[j] + extra)
        out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
  return out;
}

}  // namespace dustagg
