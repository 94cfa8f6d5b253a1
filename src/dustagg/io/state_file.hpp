// The state file: a text format that round-trips a SimulationState bit for bit (every double
// as a C99 hexadecimal float), ending in a checksum line so that a truncated or corrupted
// file is detected. Layout:
//   dustagg-state 3 (4: a mix of materials, see below)
//   step S / time T / box Lx Ly Lz Ldx Ldy Ldz / elastic ... / virial ...
//   ledger normal sliding rolling twisting damping normal_breaking formed broken (the last
//     three absent in versions 1 and 2, read as 0)
//   boundary W P   (work of the moving faces and its rate; absent in version 1, read as 0)
//   particles N, then N lines: x y z vx vy vz wx wy wz fx fy fz tx ty tz r [material index, version 4]
//   contacts M, then M lines: i j n1x n1y n1z n2x n2y n2z twist x_jkr
//   checksum <FNV-1a 64 of everything above, hex>
#pragma once

#include <string>

#include "dustagg/state/simulation_state.hpp"

namespace dustagg {

std::string format_state(const SimulationState& s);
// Throws InputError naming the file and line on malformed, truncated or corrupted input.
SimulationState parse_state(const std::string& text, const std::string& source_name);
SimulationState read_state_file(const std::string& path);

}  // namespace dustagg
