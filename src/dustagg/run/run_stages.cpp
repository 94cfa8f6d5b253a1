// The stages of a run (compress, stretch, dynamics) and the files a finished run leaves.
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "dustagg/io/error.hpp"
#include "dustagg/io/state_file.hpp"
#include "dustagg/run/pipeline_impl.hpp"
#include "dustagg/run/run_report.hpp"

namespace dustagg::detail {

namespace fs = std::filesystem;
using measure::stability_bound;
using measure::StabilityBound;

void RunPipeline::compress_stage() {
  Simulation& sim = *sim_;
  stage_ = "compress";
  const CompressConfig& cc = *cfg_.compress;
  if (cc.dt_tc > 0) sim.set_dt_over_tc(cc.dt_tc);  // its own step, also when resumed within it
  // For the run's ETA: this stage, then a stretch of the box at the target, then dynamics.
  const double L_target = sim.box().length().x * std::cbrt(sim.filling_factor() / cc.target_filling_factor);
  expected_steps_ = expected_compression_steps(cc, sim, sim.dt()) - static_cast<double>(compress_progress_.result.compress_steps) +
                    (cfg_.stretch ? expected_stretch_steps(*cfg_.stretch, cfg_.protocol_material(), cc.target_filling_factor, L_target,
                                                           stage_dt(cfg_.stretch->dt_tc), cfg_.stretch->stop_phi_fraction)
                                  : 0.0) +
                    (cfg_.dynamics ? static_cast<double>(cfg_.dynamics->steps) : 0.0);
  steps_at_estimate_ = static_cast<double>(sim.step_count());
  const auto& cs = summary_["compress"];
  if (cs.contains("initial_box_side_rg"))
    log_ << "compress: box side " << cs["initial_box_side_rg"].get<double>() << " r_g = " << cs["initial_box_side_m"].get<double>()
         << " m (r_g = " << cs["radius_of_gyration_m"].get<double>() << " m), ";
  else  // from a saved state: its own box
    log_ << "compress: from the saved state's box, side " << sim.box().length().x << " m, ";
  log_ << "phi " << sim.filling_factor() << " -> " << cc.target_filling_factor << ", face speed " << cc.speed_factor
       << " c_s,eff(phi)";
  if (cc.speed_phi_min > 0 || cc.speed_phi_max > 0)
    log_ << " with phi held within [" << cc.speed_phi_min << ", " << (cc.speed_phi_max > 0 ? cc.speed_phi_max : 1.0) << "]";
  if (cc.dt_tc > 0) log_ << ", dt = " << cc.dt_tc << " t_c";
  if (cc.min_face_speed_m_s > 0) log_ << ", at least " << cc.min_face_speed_m_s << " m/s";
  if (cc.max_face_speed_m_s > 0) log_ << ", at most " << cc.max_face_speed_m_s << " m/s";
  if (cc.max_speed_over_v_break > 0) {
    const double v_break = physics::breaking_speed(cfg_.protocol_material());
    log_ << ", at most " << cc.max_speed_over_v_break << " v_break = " << cc.max_speed_over_v_break * v_break << " m/s";
  }
  log_ << "\n";
  TableWriter table = open_stage_table("compress.tsv", {"step", "time_s", "box_side_m", "phi", "compressive_pressure_Pa",
                                                        "compressive_pressure_virial_Pa", "face_speed_m_s", "contacts", "coordination",
                                                        "settling"},
                                       '\t');
  stage_table_ = &table;
  const auto tc = std::chrono::steady_clock::now();
  const StepTimings timing_before = sim.timings();
  const CompressResult r = run_compression(
      sim, cc,
      [&](const CompressWindow& w) {
        table.write({static_cast<double>(w.step), w.time_s, w.box_side_m, w.filling_factor, w.pressure_Pa, w.pressure_virial_Pa,
                     w.face_speed_m_s, static_cast<double>(w.contacts), w.coordination, w.settling ? 1.0 : 0.0});
      },
      [&](double f) { after_step("compress", f); }, compress_progress_,
      [&](const Simulation& settled, double phi) {
        const std::string name = compression_snapshot_file(phi);
        write_file_atomically((out_ / name).string(), format_state(settled.capture()));
        log_ << "compress: settled snapshot at phi = " << phi << ": " << name << "\n";
      });
  table.close();
  stage_table_ = nullptr;
  write_file_atomically((out_ / "compressed.state").string(), format_state(sim.capture()));
  write_snapshot((out_ / "compressed.xyz").string(), sim);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
  auto& sc = summary_["compress"];
  sc["phi_init"] = r.filling_factor;
  sc["reached_target"] = r.reached_target;
  sc["speed_factor"] = cc.speed_factor;
  sc["relax_steps"] = r.relax_steps;
  sc["compress_steps"] = r.compress_steps;
  sc["settle_steps"] = r.settle_steps;
  sc["contacts"] = sim.contact_count();
  sc["coordination"] = 2.0 * static_cast<double>(sim.contact_count()) / static_cast<double>(sim.particles().size());
  sc["wall_time_s"] = wall;
  sc["timing"] = timing_json(sim.timings() - timing_before, wall);
  json snaps = json::array();
  for (double phi : cc.snapshot_filling_factors) snaps.push_back({{"phi", phi}, {"state", compression_snapshot_file(phi)}});
  if (!snaps.empty()) sc["snapshots"] = snaps;
  log_ << "compress: phi = " << r.filling_factor << " after " << r.relax_steps << " + " << r.compress_steps << " + "
       << r.settle_steps << " steps, coordination " << sc["coordination"].get<double>() << ", " << wall << " s\n";
  // The compressed state's stability bound (measure/vibration.hpp): what a stretch of it may
  // use, and whether this compression's own step was below it at the end, where the
  // aggregate is stiffest.
  const StabilityBound bound = stability_bound(sim);
  if (bound.stable_dt_tc > 0) {
    sc["stable_dt_tc"] = bound.stable_dt_tc;
    log_ << "compress: the compressed state's contacts are stable below dt = " << bound.stable_dt_tc << " t_c\n";
    if (sim.settings().dt_over_tc >= bound.stable_dt_tc)
      log_ << "compress: warning: dt_tc = " << sim.settings().dt_over_tc
           << " is at or above that bound: the compression's end was integrated unstably; lower it\n";
  }
  if (!r.reached_target) log_ << "compress: warning: stopped at max_steps before the target filling factor\n";
  if (cc.dt_tc > 0) sim.set_dt_over_tc(cfg_.dt_tc);
}

void RunPipeline::stretch_stage() {
  Simulation& sim = *sim_;
  stage_ = "stretch";
  const StretchConfig& sc = *cfg_.stretch;
  // The stretch's own time step, if it has one (also when resuming within the stretch: the
  // checkpoint's simulation starts with [integrator] dt_tc); later stages get the integrator's back.
  if (sc.dt_tc > 0) sim.set_dt_over_tc(sc.dt_tc);
  const double phi_start = stretch_progress_.begun ? stretch_progress_.result.phi_init : sim.filling_factor();
  const double v_b = stretch_boundary_speed(sc, cfg_.protocol_material(), phi_start);
  // The stretch's box length at its start, from the one now: phi L_x is constant.
  const double Lx0 = sim.box().length().x * sim.filling_factor() / phi_start;
  // The run's ETA: the rest of the stretch to end_phi_fraction phi_init (its steps so far are
  // the progress's), then the dynamics.
  auto estimate_to = [&](double end_phi_fraction) {
    expected_steps_ = expected_stretch_steps(sc, cfg_.protocol_material(), phi_start, Lx0, sim.dt(), end_phi_fraction) -
                      static_cast<double>(stretch_progress_.result.steps) +
                      (cfg_.dynamics ? static_cast<double>(cfg_.dynamics->steps) : 0.0);
    steps_at_estimate_ = static_cast<double>(sim.step_count());
  };
  // Resumed past stop_phi_fraction phi_init, the stretch is going on to extend_phi_fraction.
  const bool extending = stretch_progress_.begun && sc.extend_phi_fraction > 0 &&
                         sim.filling_factor() <= sc.stop_phi_fraction * phi_start;
  estimate_to(extending ? sc.extend_phi_fraction : sc.stop_phi_fraction);
  log_ << "stretch: v_b = " << v_b << " m/s";
  if (sc.boundary_speed_factor > 0) {
    const double law = sc.boundary_speed_factor * physics::effective_sound_speed(cfg_.protocol_material(), phi_start);
    if (v_b < law)  // held to the cap
      log_ << " (" << sc.max_speed_over_v_break << " v_break, under " << sc.boundary_speed_factor << " c_s,eff = " << law << " m/s)";
    else
      log_ << " (" << sc.boundary_speed_factor << " c_s,eff)";
  }
  log_ << " from phi = " << phi_start;
  if (sc.dt_tc > 0) log_ << ", dt = " << sc.dt_tc << " t_c";
  log_ << ", windows of ";
  if (sc.average_strain > 0) log_ << sc.average_strain << " of strain\n";
  else log_ << sc.average_steps << " steps\n";
  // The bound at the start (the bound at the end is in the summary too: contacts formed on
  // the way may lower it). Continued from a checkpoint, the stretch checks the state it
  // continues from, and keeps its start's bound for the summary.
  const StabilityBound bound = input_bound_ ? *input_bound_ : stability_bound(sim);
  log_ << "stretch: highest contact frequency omega t_c = " << bound.omega_tc << ", damping rate lambda t_c = "
       << bound.damping_rate_tc << ": stable below dt = " << bound.stable_dt_tc
       << " t_c (" << bound.hf.iterations << " Lanczos steps)\n";
  if (!stretch_progress_.begun || stretch_progress_.omega_max_tc_at_start == 0.0) {
    stretch_progress_.omega_max_tc_at_start = bound.omega_tc;
    stretch_progress_.damping_rate_tc_at_start = bound.damping_rate_tc;
  }
  refuse_unstable_stretch(bound, sim.dt() / sim.base_constants().t_c, sc.dt_tc > 0, req_.config_path,
                          cfg_.compress ? "; the compressed state is in " + (out_ / "compressed.state").string() +
                                              ", to stretch with [particles] state = \"...\""
                                        : std::string());
  if (sim.dt() / sim.base_constants().t_c > 0.9 * bound.stable_dt_tc)
    log_ << "stretch: warning: dt is within 10% of the stability bound, which contacts formed on the way "
            "can lower (by up to 8% at phi_init = 0.1)\n";
  TableWriter table = open_stage_table("stress.csv", {"step", "stretch_time_s", "Lx_m", "phi", "tensile_stress_x_Pa", "diss_normal_J",
                                                      "diss_sliding_J", "diss_rolling_J", "diss_twisting_J", "diss_damping_J",
                                                      "contacts", "diss_normal_breaking_J", "contacts_formed", "contacts_broken"},
                                       ',');
  stage_table_ = &table;
  const auto ts = std::chrono::steady_clock::now();
  const StepTimings timing_before = sim.timings();
  const StretchResult r = run_stretch(
      sim, sc,
      [&](const StretchWindow& w) {
        table.write({static_cast<double>(w.step), w.time_s, w.Lx_m, w.filling_factor, w.Px_Pa, w.dissipated.normal,
                     w.dissipated.sliding, w.dissipated.rolling, w.dissipated.twisting, w.dissipated.damping,
                     static_cast<double>(w.contacts), w.dissipated.normal_breaking, w.dissipated.contacts_formed,
                     w.dissipated.contacts_broken});
      },
      [&](double phi) {
        char name[64];
        std::snprintf(name, sizeof name, "snapshot_phi%.4f.xyz", phi);
        write_snapshot((out_ / name).string(), sim);
      },
      [&](const std::string& w) { log_ << "stretch: warning: " << w << "\n"; },
      [&](double f) { after_step("stretch", f); }, stretch_progress_,
      [&](double phi_end) {
        log_ << "stretch: the stress is still at its maximum at phi = " << sc.stop_phi_fraction
             << " phi_init: going on until the maximum lies " << sc.stop_windows_below << " windows back, at most to phi = "
             << phi_end << " (extend_phi_fraction = " << sc.extend_phi_fraction << ")\n";
        estimate_to(sc.extend_phi_fraction);
      });
  table.close();
  stage_table_ = nullptr;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
  // The bound again at the end: contacts that formed on the way may have lowered it.
  const StabilityBound bound_final = stability_bound(sim);
  summary_["tensile_strength_Pa"] = r.tensile_strength_Pa;
  summary_["phi_init"] = r.phi_init;
  summary_["phi_at_max"] = r.phi_at_max;
  const double omega0 = stretch_progress_.omega_max_tc_at_start;
  summary_["stretch"] = {{"boundary_speed_m_s", v_b},
                         {"average_steps", r.window_steps},
                         {"steps", r.steps},
                         {"phi_final", r.phi_final},
                         {"stop_reason", r.stop_reason},
                         {"window_at_max", r.window_at_max},
                         {"maximum_may_be_unresolved", maximum_may_be_unresolved(r)},
                         {"maximum_at_stop", r.maximum_at_stop},
                         {"stop_stress_floor_Pa", r.stress_floor_Pa},
                         {"strain_at_max", r.strain_at_max},
                         {"window_strain", r.window_strain},
                         {"dt_s", sim.dt()},
                         {"omega_max_tc", omega0},
                         {"damping_rate_tc", stretch_progress_.damping_rate_tc_at_start},
                         {"stable_dt_tc", omega0 > 0 ? measure::verlet_stable_dt(omega0, stretch_progress_.damping_rate_tc_at_start) : 0.0},
                         {"stable_dt_tc_final", bound_final.stable_dt_tc},
                         {"wall_time_s", wall}};
  if (sc.average_strain > 0) summary_["stretch"]["average_strain"] = sc.average_strain;
  if (sc.boundary_speed_factor > 0) summary_["stretch"]["boundary_speed_factor"] = sc.boundary_speed_factor;
  summary_["stretch"]["timing"] = timing_json(sim.timings() - timing_before, wall);
  log_ << "stretch: tensile strength " << r.tensile_strength_Pa << " Pa at phi = " << r.phi_at_max << " (phi_init = " << r.phi_init
       << "), " << r.steps << " steps, " << wall << " s; stopped: " << r.stop_reason << "\n";
  if (sc.dt_tc > 0) sim.set_dt_over_tc(cfg_.dt_tc);
}

void RunPipeline::dynamics_stage() {
  stage_ = "dynamics";
  expected_steps_ = static_cast<double>(cfg_.dynamics->steps - dynamics_steps_);
  steps_at_estimate_ = static_cast<double>(sim_->step_count());
  run_dynamics(*sim_, *cfg_.dynamics, [&](double f) { after_step("dynamics", f); }, dynamics_steps_);
}

void RunPipeline::finish() {
  Simulation& sim = *sim_;
  const ThermoSample last = sample_thermo(sim);
  if (sim.step_count() % cfg_.thermo_every != 0 || sim.step_count() == 0) thermo_->write(last);
  thermo_->close();
  if (trajectory_) {  // the final state too, unless the last step wrote it
    if (trajectory_last_step_ != sim.step_count()) trajectory_frame();
    trajectory_->close();
  }
  const double wall = wall_so_far();
  write_snapshot((out_ / "final.xyz").string(), sim);
  write_file_atomically((out_ / "final.state").string(), format_state(sim.capture()));
  summary_["steps"] = sim.step_count();
  summary_["time_s"] = sim.time();
  summary_["contacts"] = sim.contact_count();
  summary_["filling_factor"] = sim.filling_factor();
  summary_["final"] = energies_json(last);
  // Energy bookkeeping in words that say what they are: the work the moving faces did, and
  // how far kinetic + elastic + dissipated - that work has drifted (the integration error,
  // relative to the largest energy that flowed: the guard's quantity, max_energy_drift).
  summary_["boundary_work_J"] = last.boundary_work_J;
  summary_["energy_balance_drift"] = energy_drift(last).relative;
  // Over the whole run, resumed or not; this process's part with the timings below.
  summary_["neighbor_rebuilds"] = rebuilds_before_ + sim.neighbor_list().build_count();
  summary_["wall_time_s"] = wall;
  summary_["particle_steps_per_s"] = wall > 0 ? static_cast<double>(sim.particles().size() * sim.step_count()) / wall : 0.0;
  // This process's part only: a resumed run's earlier steps were timed by another.
  const double wall_here = wall - wall_before_;
  summary_["timing"] = timing_json(sim.timings(), wall_here);
  summary_["timing"]["neighbor_rebuilds"] = sim.neighbor_list().build_count();
  if (ckpt_) summary_["resumed_from_step"] = ckpt_->state.step;
  write_file_atomically((out_ / "summary.json").string(), summary_.dump(2) + "\n");
  // The run is complete: its checkpoints, and the mid-run state an interruption left, are no
  // longer needed (and the latter would now mislead).
  for (const std::string& c : checkpoint_files(req_.out_dir)) fs::remove(c);
  fs::remove(out_ / "interrupted.state");
  log_ << "wrote " << req_.out_dir << "/ (config.toml, thermo.tsv, final.xyz, final.state, summary.json"
       << (cfg_.compress ? ", compress.tsv, compressed.state, compressed.xyz" : "") << (cfg_.stretch ? ", stress.csv" : "")
       << "); wall time " << wall << " s\n";
  log_ << timing_line(sim.timings(), wall_here) << "\n";
}

}  // namespace dustagg::detail
