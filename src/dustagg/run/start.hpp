// Where a run's monomers come from: a generated aggregate ([generate]) or an extended XYZ
// file ([particles] file), checked before anything is written. (A saved state, [particles]
// state, is read by the pipeline itself: it continues a simulation, not a placement.)
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dustagg/core/vec3.hpp"
#include "dustagg/generate/aggregate.hpp"
#include "dustagg/run/run_config.hpp"

namespace dustagg {

struct Start {
  std::vector<Vec3> x, v, omega;
  std::vector<double> radius;
  std::vector<std::uint8_t> material;  // a mix: each monomer's material index; empty: all 0
  Vec3 box;
  std::string source;                 // for messages and summary.json
  std::optional<Aggregate> generated; // with [generate]: written to initial.xyz
  // With [particles] order = "spatial": input_index[k] is the file's index of monomer k.
  std::vector<std::uint32_t> input_index;
};

// Throws InputError naming the file and line for a file whose monomers lie outside its box
// (when no compression places them) or overlap far beyond the contact range.
Start load_start(const RunConfig& cfg);

// input_order.tsv: which monomer of the particle file each monomer of the run's files is.
std::string format_input_order(const Start& s);

}  // namespace dustagg
