// Static isotropic compression in a periodic box (Kataoka et al. 2013; docs/physics.md, "The protocol").
//
// The aggregate is placed in a periodic cube it spans (side initial_box_side_rg * r_g,
// 2 sqrt(5/3) r_g by default), and all three sides shrink; monomers crossing a face are
// remapped with the face velocity, so the aggregate is pressed by its own images.
//
// Speed law: each face moves at v_face = speed_factor * c_s,eff(phi), with the Kataoka et al.
// sound speed c_s,eff = sqrt(E_roll/(rho0 r0^3)) phi. The time the aggregate needs to respond
// across the box is ~L/c_s,eff, the time the faces need to change L appreciably is ~L/v_face,
// so speed_factor << 1 keeps the compression quasi-static at every phi. Since c_s,eff grows
// as phi ~ L^-3, the box shrinks slowly while sparse and fast when dense: from L0 to L the
// cost is t = (L0^4 - L^4)/(8 speed_factor K N V0) with K = sqrt(E_roll/(rho0 r0^3)) and
// N V0 the solid volume, i.e. dominated by the start, ~L0^4.
//
// What is static at which speed (docs/validation.md, "The protocol"): the structure built (contacts,
// coordination, the tensile strength of the result) is the same from speed_factor 0.25 to
// 1.0, but the pressure read while shrinking is not. Above about 0.1 it is mostly dynamic:
// when the faces stop, the aggregate springs back into tension. Only at about 0.03 and below
// does it keep its pressure when the faces stop. So the static pressure curve comes from slow
// reloads of settled snapshots (scripts/static_pressure.sh), which is why a compression
// can start from a saved cubic state.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dustagg/engine/simulation.hpp"

namespace dustagg {

struct CompressConfig {
  double target_filling_factor = 0.1;
  double speed_factor = 0.5;
  // A floor under the face speed [m/s], 0 for none. The L0^4 cost is the sparse start, where
  // c_s,eff and so speed_factor c_s,eff are smallest; a floor shortens it. Whether a floor
  // leaves the aggregate (and its tensile strength) unchanged must be shown per use.
  double min_face_speed_m_s = 0.0;
  // A cap on the face speed [m/s], 0 for none. speed_factor c_s,eff grows with phi: at
  // speed_factor 1.0 the faces move at 6.5 m/s at phi = 0.3, and the aggregates built that
  // way are 0.6x as strong in tension at phi_init 0.3 as those built at 0.25 (studies/protocol).
  // The dense end costs almost nothing (steps ~ L^4), so a cap there is nearly free.
  double max_face_speed_m_s = 0.0;
  // A cap on the face speed as a fraction of the breaking speed v_break = sqrt(2 E_break/m0)
  // (physics/material.hpp), 0 for none. Faces near v_break knock contacts apart as they press:
  // silicate compressed at 0.79 v_break loses contacts above phi = 0.37 (coordination 3.57 ->
  // 2.78) and keeps no pressure when the faces stop; at 0.2 v_break it keeps 5.2 kPa
  // (studies/static_stretch).
  double max_speed_over_v_break = 0.0;
  // The speed law in the material's own terms: c_s,eff is evaluated at the filling factor
  // clamped to [speed_phi_min, speed_phi_max] (0: no bound), so that the faces never move
  // slower than speed_factor c_s,eff(speed_phi_min) nor faster than speed_factor
  // c_s,eff(speed_phi_max), for any material. A floor shortens the sparse start (steps ~ L0^4
  // without it); a cap keeps the dense end static, where c_s,eff overstates the aggregate's
  // response (studies/protocol). The m/s bounds above apply after these.
  double speed_phi_min = 0.0;
  double speed_phi_max = 0.0;
  // If > 0, the compression's own time step in units of t_c, in place of [integrator] dt_tc.
  double dt_tc = 0.0;
  double initial_box_side_rg = 2.5819888974716112;  // 2 sqrt(5/3)
  std::uint64_t relax_steps = 0;        // fixed box before shrinking, with relax_damping_kn: lets
  double relax_damping_kn = 1.0;        // bonds made at touching distance settle to equilibrium
  std::uint64_t settle_steps = 20000;   // fixed box after the target is reached
  std::uint64_t average_steps = 1000;   // window of the pressure average
  std::uint64_t max_steps = 1ull << 40;
  // Below the target, ascending: the shrink lands on each exactly, as a compression to it would,
  // and a copy of the simulation settles there (settle_steps) and is handed to on_snapshot, while
  // the compression goes on. The lowest one equals a compression to it, bit for bit; the later
  // ones differ from their own compressions only by the shortened landing steps before them.
  std::vector<double> snapshot_filling_factors;
};

// One averaging window of the compression record.
struct CompressWindow {
  std::uint64_t step = 0;      // last step of the window
  double time_s = 0.0;
  double box_side_m = 0.0;     // at the window's end
  double filling_factor = 0.0; // at the window's end
  double pressure_Pa = 0.0;    // isotropic, virial + kinetic, window mean (compression positive)
  double pressure_virial_Pa = 0.0;
  double face_speed_m_s = 0.0;
  std::size_t contacts = 0;
  double coordination = 0.0;   // 2 contacts / N
  bool settling = false;       // after the target was reached
};

struct Placement {
  PeriodicBox box;
  double side_rg = 0.0;        // the side used, in r_g (larger than asked if wrapping overlapped)
  double radius_of_gyration_m = 0.0;
};

// The smallest cube of side >= side_rg r_g (in 2% steps) in which the wrapped aggregate has
// no overlapping monomers; positions are centred on the centre of mass and wrapped.
Placement place_in_spanning_box(std::vector<Vec3>& x, const std::vector<double>& radii_m, double side_rg);

// The filling factor at which the speed law evaluates c_s,eff: phi clamped to the config's
// [speed_phi_min, speed_phi_max].
double speed_law_filling_factor(const CompressConfig& cfg, double phi);

// The face speed of the shrink at filling factor phi [m/s]: speed_factor c_s,eff at the clamped
// phi, within [min_face_speed, max_face_speed], at most max_speed_over_v_break v_break. K =
// c_s,eff(1) and v_break are the protocol material's.
double compression_face_speed(const CompressConfig& cfg, double K, double v_break, double phi);

// Isotropic pressure, compression positive, from the tension-positive stress.
double isotropic_pressure(const Sym3& stress);

struct CompressResult {
  std::uint64_t relax_steps = 0, compress_steps = 0, settle_steps = 0;
  double filling_factor = 0.0;
  bool reached_target = false;
};

// Where a compression stands: everything its loop carries from one step to the next, so that
// a checkpoint taken after any step continues it exactly.
struct CompressProgress {
  enum class Phase { Relax = 0, Shrink = 1, Settle = 2, Done = 3 };
  Phase phase = Phase::Relax;
  CompressResult result;              // steps so far per phase; reached_target once known
  double initial_side_m = 0.0;        // box side when the compression began (0: not begun)
  double face_speed_m_s = 0.0;        // of the last shrinking step
  double pressure_sum = 0.0, pressure_virial_sum = 0.0;  // the window in progress
  std::uint64_t window_count = 0;
  std::size_t snapshots_done = 0;     // of cfg.snapshot_filling_factors
};

// Shrinks the box to the target and settles. `on_window` gets every window; `after_step`
// (may be empty) is called after every step, with `progress` up to date, and the fraction of
// the time done (0.9 for the shrink, by the L0^4 - L^4 law, the rest for settling). A
// compression continued from a checkpoint passes the progress the checkpoint recorded.
// The file a run writes a snapshot's state to: "compressed_phi0.05.state" (%g of phi).
std::string compression_snapshot_file(double phi);

// `on_snapshot` gets each settled snapshot (see snapshot_filling_factors) and its filling factor.
using SnapshotSink = std::function<void(const Simulation&, double)>;
CompressResult run_compression(Simulation& sim, const CompressConfig& cfg,
                               const std::function<void(const CompressWindow&)>& on_window,
                               const std::function<void(double)>& after_step, CompressProgress& progress,
                               const SnapshotSink& on_snapshot = {});
CompressResult run_compression(Simulation& sim, const CompressConfig& cfg,
                               const std::function<void(const CompressWindow&)>& on_window,
                               const std::function<void(double)>& after_step = {});

}  // namespace dustagg
