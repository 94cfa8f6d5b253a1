// Numbering monomers along a space-filling curve, so that monomers close in space are close
// in index. The contact pass walks the pairs in index order and reads both monomers of each;
// with a local numbering the second monomer's cache lines are mostly already loaded. LAMMPS
// sorts its atoms spatially by itself (atom_modify sort, by bins); dustagg renumbers an input
// file once when asked to ([particles] order = "spatial"), since its own BCCAs are already local.
#pragma once

#include <cstdint>
#include <vector>

#include "dustagg/core/vec3.hpp"

namespace dustagg {

// The Z-order (Morton) key of a position in the cuboid [lo, lo + extent): 2^21 cells per axis,
// the bits of the x, y, z cell indices interleaved (x lowest). Positions outside are clamped
// to its faces; an axis of zero extent has one cell.
std::uint64_t morton_key(const Vec3& x, const Vec3& lo, const Vec3& extent);

// The permutation that sorts positions by their morton_key in the positions' bounding box
// (any origin convention of a file works): order[k] is the index, in `x`, of the monomer that
// becomes monomer k. Ties keep their input order, so the result is deterministic.
std::vector<std::uint32_t> morton_order(const std::vector<Vec3>& x);

}  // namespace dustagg
