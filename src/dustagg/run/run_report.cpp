#include "dustagg/run/run_report.hpp"

#include <algorithm>
#include <cstdio>

namespace dustagg {

nlohmann::ordered_json energies_json(const ThermoSample& s) {
  nlohmann::ordered_json j;
  j["kinetic_J"] = s.kinetic_J;
  j["elastic_J"] = s.elastic_J;
  j["dissipated_J"] = {{"normal", s.dissipated.normal},   {"sliding", s.dissipated.sliding},
                       {"rolling", s.dissipated.rolling}, {"twisting", s.dissipated.twisting},
                       {"damping", s.dissipated.damping}, {"total", s.dissipated.total()}};
  // The normal channel's two parts, and the events behind them.
  j["normal_dissipated_J"] = {{"snap_in", s.dissipated.normal_snap_in()}, {"breaking", s.dissipated.normal_breaking}};
  j["contact_events"] = {{"formed", s.dissipated.contacts_formed}, {"broken", s.dissipated.contacts_broken}};
  j["total_J"] = s.total_J;
  return j;
}

nlohmann::ordered_json timing_json(const StepTimings& t, double wall_s) {
  nlohmann::ordered_json j;
  j["wall_s"] = wall_s;
  j["steps"] = t.steps;
  j["contact_pass_s"] = t.contact_pass_s;
  j["drift_s"] = t.drift_s;
  j["neighbor_s"] = t.neighbor_s;
  j["shared_gather_s"] = t.shared_gather_s;
  j["other_s"] = t.other_s(wall_s);
  j["thread_busy_s"] = t.thread_busy_s;
  j["slowest_thread_busy_s"] = t.slowest_thread_busy_s;
  j["thread_imbalance"] = t.thread_imbalance();
  j["steps_after_own_drift"] = t.steps_after_own_drift;
  return j;
}

std::string timing_line(const StepTimings& t, double wall_s) {
  const double w = wall_s > 0.0 ? wall_s : 1.0;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "timing: contact pass %.1f%%, drift %.1f%%, neighbour rebuilds %.1f%%, shared-monomer gather %.1f%%, other %.1f%% "
                "of %.3g s (%llu steps)",
                100.0 * t.contact_pass_s / w, 100.0 * t.drift_s / w, 100.0 * t.neighbor_s / w, 100.0 * t.shared_gather_s / w,
                100.0 * t.other_s(wall_s) / w, wall_s, static_cast<unsigned long long>(t.steps));
  std::string line = buf;
  if (t.thread_busy_s.size() > 1) {
    // Of the contact pass: the waits for the slowest thread, and the team's start and end.
    const double pass = t.contact_pass_s > 0.0 ? t.contact_pass_s : 1.0;
    std::snprintf(buf, sizeof buf, "; %zu threads: of the contact pass, %.1f%% waiting for the slowest thread, %.1f%% starting and ending",
                  t.thread_busy_s.size(), 100.0 * (t.slowest_thread_busy_s - t.mean_thread_busy_s()) / pass,
                  100.0 * std::max(0.0, t.contact_pass_s - t.slowest_thread_busy_s) / pass);
    line += buf;
  }
  return line;
}

}  // namespace dustagg
