#include "dustagg/protocol/stretch.hpp"

#include "dustagg/measure/window_mean.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dustagg {

std::vector<double> window_means(const std::vector<double>& series, std::size_t window, bool keep_partial) {
  std::vector<double> out;
  WindowMean w(window);
  for (double v : series) {
    w.add(v);
    if (w.full()) {
      out.push_back(w.mean());
      w.reset();
    }
  }
  if (keep_partial && w.count() > 0) out.push_back(w.mean());
  return out;
}

double stretch_boundary_speed(const StretchConfig& cfg, const physics::MaterialInputs& m, double phi_init) {
  if (cfg.boundary_speed_factor <= 0) return cfg.boundary_speed_m_s;
  const double v_b = cfg.boundary_speed_factor * physics::effective_sound_speed(m, phi_init);
  if (cfg.max_speed_over_v_break > 0) return std::min(v_b, cfg.max_speed_over_v_break * physics::breaking_speed(m));
  return v_b;
}

StretchResult run_stretch(Simulation& sim, const StretchConfig& cfg,
                          const std::function<void(const StretchWindow&)>& on_window,
                          const std::function<void(double)>& on_snapshot,
                          const std::function<void(const std::string&)>& warn,
                          const std::function<void(double)>& after_step) {
  StretchProgress fresh;
  return run_stretch(sim, cfg, on_window, on_snapshot, warn, after_step, fresh);
}

StretchResult run_stretch(Simulation& sim, const StretchConfig& cfg,
                          const std::function<void(const StretchWindow&)>& on_window,
                          const std::function<void(double)>& on_snapshot,
                          const std::function<void(const std::string&)>& warn,
                          const std::function<void(double)>& after_step, StretchProgress& pr,
                          const std::function<void(double phi_end)>& on_extend) {
  StretchResult& res = pr.result;
  if (!pr.begun) res.phi_init = sim.filling_factor();
  // From phi_init, which a checkpoint keeps: the same v_b after a resume.
  const double v_b = stretch_boundary_speed(cfg, sim.settings().protocol_material(), res.phi_init);
  if (!pr.begun) {
    const double cs = physics::effective_sound_speed(sim.settings().protocol_material(), res.phi_init);
    if (v_b > kStaticBoundarySpeedFactor * cs * (1.0 + 1e-9)) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "v_b = %.3g m/s is %.2g c_s,eff(phi_init = %.3g) = %.3g m/s, above the %.2g c_s,eff measured to be static: "
                    "the strength may be too low (boundary_speed_factor = %.2g is static)",
                    v_b, v_b / cs, res.phi_init, cs, kStaticBoundarySpeedFactor, kStaticBoundarySpeedFactor);
      warn(buf);
    }
    const double v_break = physics::breaking_speed(sim.settings().protocol_material());
    if (v_b > kStaticStretchSpeedOverVBreak * v_break * (1.0 + 1e-9)) {
      char buf[260];
      std::snprintf(buf, sizeof buf,
                    "v_b = %.3g m/s is %.2g of the breaking speed v_break = sqrt(2 E_break/m0) = %.3g m/s, above the %.2g "
                    "v_break measured to be static: the faces break contacts by their speed, the strength may be too low",
                    v_b, v_b / v_break, v_break, kStaticStretchSpeedOverVBreak);
      warn(buf);
    }
    pr.ledger_at_start = sim.ledger();
    pr.time_at_start_s = sim.time();
    pr.window_steps = cfg.average_steps;
    if (cfg.average_strain > 0) {
      const double steps = cfg.average_strain * sim.box().length().x / (2.0 * v_b * sim.dt());
      pr.window_steps = static_cast<std::uint64_t>(std::max(1.0, std::round(steps)));
    }
    pr.begun = true;
  }
  if (pr.window_steps == 0) pr.window_steps = cfg.average_steps;  // a checkpoint from before average_strain
  const std::uint64_t window = pr.window_steps;
  sim.set_length_rate({2.0 * v_b, 0.0, 0.0});
  const double phi_stop = cfg.stop_phi_fraction * res.phi_init;
  // F_c of the protocol's material, as for v_b; the section is fixed (the y and z faces do not move).
  const physics::MaterialInputs& pm = sim.settings().protocol_material();
  const double floor_Pa =
      cfg.stop_stress_floor_Fc * physics::derive_pair_constants(pm, pm).F_c / (sim.box().length().y * sim.box().length().z);
  const bool extends = cfg.extend_phi_fraction > 0 && cfg.extend_phi_fraction < cfg.stop_phi_fraction;
  const double phi_extended_stop = extends ? cfg.extend_phi_fraction * res.phi_init : 0.0;
  // The progress shown, in strain (so in steps: the faces move at v_b), runs to
  // stop_phi_fraction phi_init, where most stretches end, and past it to extend_phi_fraction.
  auto strain_fraction = [&](double phi, double phi_end) {
    return std::clamp((res.phi_init / phi - 1.0) / (res.phi_init / phi_end - 1.0), 0.0, 1.0);
  };
  bool extending = extends && sim.filling_factor() <= phi_stop;  // already, when resumed past the stop
  // Snapshots at filling factors the stretch passes through (not those above phi_init).
  std::vector<double> snaps;
  for (double p : cfg.snapshot_phi)
    if (p < res.phi_init) snaps.push_back(p);
  std::sort(snaps.begin(), snaps.end(), std::greater<>());
  WindowMean px(window);
  px.restore(pr.px_sum, pr.px_count);
  auto close_window = [&](bool counts) {
    StretchWindow w;
    w.step = sim.step_count();
    w.time_s = sim.time() - pr.time_at_start_s;
    w.Lx_m = sim.box().length().x;
    w.filling_factor = sim.filling_factor();
    w.Px_Pa = px.mean();
    w.dissipated = minus(sim.ledger(), pr.ledger_at_start);
    w.contacts = sim.contact_count();
    if (counts) pr.tracker.add(w);
    on_window(w);
    px.reset();
    return w;
  };
  while (res.stop_reason.empty() && res.steps < cfg.max_steps) {
    sim.step();
    ++res.steps;
    px.add(sim.stress()[0]);
    const double phi = sim.filling_factor();
    while (pr.next_snapshot < snaps.size() && phi <= snaps[pr.next_snapshot]) on_snapshot(snaps[pr.next_snapshot++]);
    if (px.full()) {
      const StretchWindow w = close_window(true);
      const bool maximum_recent = maximum_at_stop(pr.tracker, cfg.stop_windows_below);
      // A stress still at its noise has not begun to rise: goes on as one still rising.
      const bool unloaded = floor_Pa > 0 && pr.tracker.max_Pa <= floor_Pa;
      if (phi <= phi_extended_stop) {
        res.stop_reason = "phi fell to extend_phi_fraction * phi_init";
      } else if (phi <= phi_stop && !(extends && (maximum_recent || unloaded))) {
        res.stop_reason = extends ? "phi fell to stop_phi_fraction * phi_init with the maximum stop_windows_below windows back"
                                  : "phi fell to stop_phi_fraction * phi_init";
      } else {
        if (phi <= phi_stop && !extending) {
          extending = true;
          if (on_extend) on_extend(phi_extended_stop);
        }
        const bool low = cfg.stop_stress_fraction > 0 && pr.tracker.max_Pa > floor_Pa &&  // (floor_Pa >= 0)
                         w.Px_Pa < cfg.stop_stress_fraction * pr.tracker.max_Pa;
        pr.windows_below = low ? pr.windows_below + 1 : 0;
        if (pr.windows_below >= cfg.stop_windows_below) res.stop_reason = "stress stayed below stop_stress_fraction * maximum";
      }
    }
    pr.px_sum = px.sum();
    pr.px_count = px.count();
    if (after_step) after_step(strain_fraction(phi, extending ? phi_extended_stop : phi_stop));
  }
  if (res.stop_reason.empty()) res.stop_reason = "max_steps";
  // A trailing partial window is recorded; it competes for the maximum only if it holds at
  // least half a window of steps (a short one is too noisy).
  if (px.count() > 0) close_window(2 * px.count() >= window);
  sim.set_length_rate({0, 0, 0});
  res.tensile_strength_Pa = pr.tracker.max_Pa;
  res.phi_at_max = pr.tracker.phi_at_max;
  res.window_at_max = pr.tracker.window_at_max;
  res.phi_final = sim.filling_factor();
  res.strain_at_max = res.phi_at_max > 0 ? res.phi_init / res.phi_at_max - 1.0 : 0.0;  // 0: no window counted
  // phi L_x is constant (y and z are fixed), which gives L_x0 without recording it.
  const double lx0 = sim.box().length().x * res.phi_final / res.phi_init;
  res.window_steps = window;
  res.window_strain = 2.0 * v_b * static_cast<double>(window) * sim.dt() / lx0;
  res.maximum_at_stop = maximum_at_stop(pr.tracker, cfg.stop_windows_below);
  res.stress_floor_Pa = floor_Pa;
  if (floor_Pa > 0 && pr.tracker.windows > 0 && pr.tracker.max_Pa <= floor_Pa && warn) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "the stress never rose above %.3g Pa, stop_stress_floor_Fc = %.3g pull-off forces over the box's section: "
                  "no strand of contacts carried a load, and the largest window (%.3g Pa) is the contacts' noise, not a "
                  "tensile strength",
                  floor_Pa, cfg.stop_stress_floor_Fc, pr.tracker.max_Pa);
    warn(buf);
  }
  if (res.maximum_at_stop && warn) {
    char where[96];
    std::snprintf(where, sizeof where, "window %llu of %llu, phi = %.3g phi_init",
                  static_cast<unsigned long long>(res.window_at_max + 1), static_cast<unsigned long long>(pr.tracker.windows),
                  res.phi_at_max / res.phi_init);
    warn(std::string("the stress was still at its maximum when the stretch stopped (") + where + ", stop: " + res.stop_reason +
         "): the tensile strength is a lower bound; a smaller " + (extends ? "extend_phi_fraction" : "stop_phi_fraction") +
         " stretches further");
  }
  if (maximum_may_be_unresolved(res) && warn) {
    char strain[32];
    std::snprintf(strain, sizeof strain, "%.2g%%", res.window_strain * 100.0);
    warn("the maximum is in window " + std::to_string(res.window_at_max + 1) + " of the stretch: the stress rose and " +
         "fell within about one window of " + std::to_string(window) + " steps (" + strain +
         " of strain), so the tensile strength may be below the peak; shorter windows resolve it (average_strain = 0.001)");
  }
  return res;
}

}  // namespace dustagg
