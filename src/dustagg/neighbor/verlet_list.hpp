// Verlet neighbour list with a skin, built through a cell grid: O(N) per build and O(N)
// memory, also in a sparse box (cells grow beyond cutoff + skin where there would be more
// than 32 per particle), valid in a box whose faces move. The build sorts the particles by
// cell and searches each pair of neighbouring cells once, a row of cells along x as one range
// (2.6x faster than a build that searched each cell's 27 neighbours). A pair (i < j) is listed when its minimum-image distance is below
// cutoff + skin at build time; the list stays valid while
//     2 max_i |displacement_i| + |L - L_build| < skin,
// since no pair distance can then have shrunk by more than the skin (a box change moves an
// image by at most |Delta L|). Unlike monomers (set_reach): a pair is listed when its
// distance is below reach_i + reach_j + margin + skin instead, the pair's own range (the cells
// keep the side of cutoff + skin, the largest): a polydisperse list then holds the pairs
// that can touch, not every pair within the largest monomers' range.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "dustagg/box/periodic_box.hpp"
#include "dustagg/core/thread_team.hpp"
#include "dustagg/core/vec3.hpp"

namespace dustagg {

struct NeighborPair {
  std::uint32_t i, j;  // i < j
  friend bool operator==(const NeighborPair&, const NeighborPair&) = default;
  friend auto operator<=>(const NeighborPair&, const NeighborPair&) = default;
};

class VerletList {
 public:
  VerletList() = default;
  VerletList(double cutoff_m, double skin_m);

  // Rebuilds the list; pairs come sorted by (i, j), whatever the cell layout, and the same
  // on any number of threads (the particles in chunks that the threads take as they come
  // free). `team`: the threads to use; none: the program's (ThreadTeam::shared()).
  void build(const std::vector<Vec3>& x, const PeriodicBox& box, int threads = 1, ThreadTeam* team = nullptr);
  // Per-particle reach (the radii) and the margin beyond contact (the largest delta_c) of the
  // pairs' own ranges; reach_i + reach_j + margin must not exceed the cutoff. Empty: the
  // cutoff for every pair.
  void set_reach(std::vector<double> reach_m, double margin_m);
  // The validity test above, in two parts, so that the integrator takes the largest squared
  // displacement since the build (minimum image) inside its own loop over the monomers.
  bool valid_for(std::size_t n_particles) const { return n_particles == x_at_build_.size(); }
  const std::vector<Vec3>& positions_at_build() const { return x_at_build_; }
  bool exceeds_skin(double max_displacement2, const PeriodicBox& box) const;
  // At most how far two monomers of a pair can have closed since the build, where none has
  // moved by more than sqrt(max_displacement2) (minimum image) and the box changed as it did:
  // twice the displacement and the change of the box's sides [m].
  double closing_since_build(double max_displacement2, const PeriodicBox& box) const;

  const std::vector<NeighborPair>& pairs() const { return pairs_; }
  // The list before the last build (empty before the second): what per-pair state is carried
  // over from.
  const std::vector<NeighborPair>& previous_pairs() const { return previous_pairs_; }
  double cutoff() const { return cutoff_; }
  double skin() const { return skin_; }  // the skin of the list as built
  // The skin of the next build on (the validity test keeps the built list's own until then).
  void set_skin_for_next_build(double skin_m);
  std::uint64_t build_count() const { return builds_; }

 private:
  double cutoff_ = 0.0, skin_ = 0.0, next_skin_ = 0.0;
  std::vector<NeighborPair> pairs_, previous_pairs_;
  std::vector<Vec3> x_at_build_;
  Vec3 length_at_build_;
  std::uint64_t builds_ = 0;
  // Scratch for the cell grid, kept to avoid reallocation.
  std::vector<std::uint32_t> cell_start_;    // by cell index: its members are sorted_*[start[c], start[c + 1])
  std::vector<std::uint32_t> row_start_;     // the pairs' counting sort: where each particle's row begins
  std::vector<std::uint32_t> sorted_id_;     // the particles sorted by cell (each cell's in increasing order)
  std::vector<Vec3> sorted_x_;               // their positions, in that order
  std::vector<double> reach_, sorted_reach_;  // set_reach's radii, and in the sorted order
  double reach_margin_ = 0.0;
  std::vector<std::uint32_t> cell_of_;       // each particle's cell index
  std::vector<std::vector<NeighborPair>> thread_pairs_;  // each thread's range of the list
};

// Plain O(N^2) reference: every pair i < j closer than `range` in minimum image, sorted.
std::vector<NeighborPair> all_pairs_within(const std::vector<Vec3>& x, const PeriodicBox& box,
                                           double range);
// The same for pairs' own ranges: closer than reach_i + reach_j + extra.
std::vector<NeighborPair> all_pairs_within(const std::vector<Vec3>& x, const PeriodicBox& box,
                                           const std::vector<double>& reach, double extra);

}  // namespace dustagg
