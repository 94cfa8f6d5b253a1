// Uniaxial stretch by moving periodic boundaries (Tatsuuma et al. 2019, section 2.4;
// docs/physics.md, "Box and boundaries" and "The protocol"): L_x = L0 + 2 v_b t, L_y and L_z fixed; crossing an x face remaps
// x by L_x and v_x by 2 v_b. The tensile stress is
//   P_x = -2 K_x/V - (1/V) sum_{i<j} (x_i - x_j) f_x,ij     (tension positive; lab-frame v)
// averaged over windows of average_steps; the tensile strength is the largest window mean.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dustagg/engine/simulation.hpp"

namespace dustagg {

struct StretchConfig {
  double boundary_speed_m_s = 0.1;      // v_b, speed of each x face
  // If > 0, v_b = boundary_speed_factor c_s,eff(phi_init) instead: a stretch as static for
  // every material and filling factor as the others at the same factor.
  double boundary_speed_factor = 0.0;
  // If > 0, a v_b from boundary_speed_factor is at most this fraction of the breaking speed
  // v_break = sqrt(2 E_break/m0) (physics/material.hpp): where c_s,eff is high against
  // v_break (silicate, whose E_roll/E_break is 15 times ice's), a stretch at 0.1 c_s,eff(0.5)
  // = 0.79 v_break gives half the strength of one at 0.079 v_break (studies/static_stretch).
  // A v_b given in m/s is not capped.
  double max_speed_over_v_break = 0.0;
  std::uint64_t average_steps = 10000;  // window of the stress average
  // If > 0, the window instead spans this strain at the start: average_steps =
  // round(average_strain L_x0 / (2 v_b dt)). A dense aggregate's peak is narrow in strain
  // (0.3-1% wide at phi_init = 0.5), whatever v_b and the box: a window must be short in strain.
  double average_strain = 0.0;
  double stop_phi_fraction = 0.4;       // stop once phi <= this * phi_init
  double stop_stress_fraction = 0.05;   // ... or once stop_windows_below windows in a row after the
                                        // maximum fall below this * P_max (0 disables this test)
  std::uint64_t stop_windows_below = 3;
  // The fall counts only once P_max has exceeded this many pull-off forces F_c over the box's
  // y-z section (F_c of identical monomers of the protocol's material, physics/material.hpp;
  // the extension below also goes on from a maximum under it). Before any strand carries a
  // load the stress is the contacts' noise, and a fluctuation of it is no peak: at phi_init =
  // 0.01 and N = 16384 the noise is 0.2-0.7 Pa, 0.005 F_c/(L_y L_z), and the weakest strand
  // that held 1.1 (studies/fig05_phi_init). 0: from the first window.
  double stop_stress_floor_Fc = 0.05;
  // If > 0: a stretch that reaches stop_phi_fraction phi_init with its maximum still among
  // its last stop_windows_below windows (a stress still rising, as for loose aggregates that
  // are still unfolding), or with its maximum not yet above the floor (no load yet), goes on
  // until the maximum lies that many windows back, or down to this fraction of phi_init.
  // 0: stop at stop_phi_fraction whatever the stress does. Up to stop_phi_fraction phi_init
  // the stretch is the same either way.
  double extend_phi_fraction = 0.0;
  std::uint64_t max_steps = 1ull << 40;
  std::vector<double> snapshot_phi;     // write a snapshot when phi first falls to each value
  // If > 0, the stretch's own time step in units of t_c, in place of [integrator] dt_tc (which
  // the compression before it and any stage after it keep). At phi_init = 0.1 a stretch at 0.2
  // to 0.4 t_c gives the strength of one at 0.1 t_c to about 2% in a half to a quarter of the
  // steps (also at 0.3 and 0.5), and a dt at or above the aggregate's stability bound
  // 2/omega_max (measure/vibration.hpp, 0.47-0.59 t_c) blows up (docs/physics.md, "Integration and the time step");
  // average_steps counts steps of this dt.
  double dt_tc = 0.0;
};

// The face speed v_b of a stretch that starts at phi_init [m/s].
double stretch_boundary_speed(const StretchConfig& cfg, const physics::MaterialInputs& m, double phi_init);

// One window of the stress record.
struct StretchWindow {
  std::uint64_t step = 0;       // last step of the window
  double time_s = 0.0;          // since the stretch began
  double Lx_m = 0.0;            // at the window's end
  double filling_factor = 0.0;  // at the window's end
  double Px_Pa = 0.0;           // window mean of the tensile stress
  EnergyLedger dissipated;      // cumulative since the stretch began, at the window's end
  std::size_t contacts = 0;
};

// The running maximum over windows, and where it happened.
struct StrengthTracker {
  double max_Pa = -1e300;
  double phi_at_max = 0.0;
  std::uint64_t window_at_max = 0;
  std::uint64_t windows = 0;
  void add(const StretchWindow& w) {
    if (w.Px_Pa > max_Pa) {
      max_Pa = w.Px_Pa;
      phi_at_max = w.filling_factor;
      window_at_max = windows;
    }
    ++windows;
  }
};

// Window means of a per-step series: the mean of each complete block of `window` values,
// plus the mean of a trailing partial block when `keep_partial`.
std::vector<double> window_means(const std::vector<double>& series, std::size_t window, bool keep_partial);

struct StretchResult {
  double tensile_strength_Pa = 0.0;
  double phi_init = 0.0, phi_at_max = 0.0, phi_final = 0.0;
  std::uint64_t window_at_max = 0;  // 0: the first window
  std::uint64_t steps = 0;
  std::string stop_reason;
  double strain_at_max = 0.0;  // (L_x - L_x0) / L_x0 = phi_init / phi_at_max - 1
  // The strain one window spans at the start, 2 v_b average_steps dt / L_x0: a peak narrower
  // in strain than a few windows is averaged down (a dense aggregate peaks within 0.6-4% of
  // strain; 10,000 steps at 0.1 m/s are 1.2% at N = 4096 and phi 0.5, studies/protocol).
  double window_strain = 0.0;
  std::uint64_t window_steps = 0;  // the window used: average_steps, or from average_strain
  bool maximum_at_stop = false;    // see maximum_at_stop() below
  double stress_floor_Pa = 0.0;    // stop_stress_floor_Fc F_c/(L_y L_z): the stop by a fall waits for a maximum above it
};

// Whether the maximum came so early (window 0 or 1) that the stress may have risen and fallen
// within about one window, so that the window mean lies below the peak: dense aggregates
// (phi_init >= 0.3) peak within 1% of strain, inside the paper's 10,000-step windows.
inline bool maximum_may_be_unresolved(const StretchResult& r) { return r.window_at_max <= 1; }

// Whether the maximum so far lies among the last stop_windows_below windows. At the end of a
// stretch: it stopped at its last filling factor (or max_steps) while the stress was still at
// or near its maximum, so that the tensile strength is a lower bound. The stress-based stop
// always lies further from the maximum.
inline bool maximum_at_stop(const StrengthTracker& t, std::uint64_t stop_windows_below) {
  return t.windows > 0 && t.windows - 1 - t.window_at_max < stop_windows_below;
}

// Where a stretch stands: everything its loop carries from one step to the next, so that a
// checkpoint taken after any step continues it exactly.
struct StretchProgress {
  bool begun = false;
  StretchResult result;          // phi_init and steps so far
  EnergyLedger ledger_at_start;  // the dissipation is recorded from the stretch's start
  double time_at_start_s = 0.0;
  std::size_t next_snapshot = 0; // index into the snapshot filling factors below phi_init, descending
  StrengthTracker tracker;
  std::uint64_t windows_below = 0;
  double px_sum = 0.0;           // the window in progress
  std::uint64_t px_count = 0;
  std::uint64_t window_steps = 0;  // fixed at the start
  // The highest contact frequency of the start state, in 1/t_c, whose 2/omega is the stretch's
  // stability bound (set by the caller).
  double omega_max_tc_at_start = 0.0;
  double damping_rate_tc_at_start = 0.0;  // the dashpots' lambda_max t_c (the bound's other term)
};

// The largest v_b / c_s,eff(phi_init) measured to give a static stretch for ice and silicate
// (studies/static_stretch): the converged protocol's v_b, and the limit above which a stretch
// warns.
inline constexpr double kStaticBoundarySpeedFactor = 0.1;
// The face speeds, as fractions of v_break, that the converged protocol holds the
// compression's faces and v_b to (studies/static_stretch, "Dense silicate": silicate at
// phi_init 0.5 loses 7-21% of its strength between v_b = 0.079 and 0.24 v_break, and a
// compression at 0.79 v_break loses contacts). The compression's cap leaves ice at 0.1 um
// alone (its faces stay below 0.20 v_break); the stretch's holds ice's v_b from phi_init
// 0.248 on, where ice is static from 0.02 to 0.2 v_break. A stretch above its cap warns.
inline constexpr double kStaticCompressionSpeedOverVBreak = 0.25;
inline constexpr double kStaticStretchSpeedOverVBreak = 0.1;

// Warns (through `warn`) when v_b is above kStaticBoundarySpeedFactor c_s,eff(phi_init) or
// kStaticStretchSpeedOverVBreak v_break. `after_step`
// is called after every step with `progress` up to date and the stage's fraction (of the strain
// to stop_phi_fraction phi_init, or once the stretch goes on past it, to extend_phi_fraction
// phi_init); `on_extend` once, as it goes on past stop_phi_fraction phi_init, with the filling
// factor it may go on to. A stretch continued from a checkpoint passes the progress the
// checkpoint recorded.
StretchResult run_stretch(Simulation& sim, const StretchConfig& cfg,
                          const std::function<void(const StretchWindow&)>& on_window,
                          const std::function<void(double phi_reached)>& on_snapshot,
                          const std::function<void(const std::string&)>& warn,
                          const std::function<void(double)>& after_step, StretchProgress& progress,
                          const std::function<void(double phi_end)>& on_extend = {});
StretchResult run_stretch(Simulation& sim, const StretchConfig& cfg,
                          const std::function<void(const StretchWindow&)>& on_window,
                          const std::function<void(double phi_reached)>& on_snapshot,
                          const std::function<void(const std::string&)>& warn,
                          const std::function<void(double)>& after_step = {});

}  // namespace dustagg
