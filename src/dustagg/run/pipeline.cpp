#include "dustagg/run/pipeline.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>

#include <nlohmann/json.hpp>

#include "dustagg/io/checkpoint.hpp"
#include "dustagg/io/checksum.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/io/extxyz.hpp"
#include "dustagg/io/state_file.hpp"
#include "dustagg/io/table_writer.hpp"
#include "dustagg/io/thermo_writer.hpp"
#include "dustagg/measure/vibration.hpp"
#include "dustagg/run/config_file.hpp"
#include "dustagg/run/run_folder.hpp"
#include "dustagg/run/run_report.hpp"
#include "dustagg/run/start.hpp"
#include "dustagg/run/pipeline_impl.hpp"

namespace dustagg {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using measure::stability_bound;
using measure::StabilityBound;

namespace {
std::atomic<int> g_stop_signal{0};
}  // namespace

namespace detail {

namespace {

std::string file_checksum(const std::string& path, const char* what) {
  const std::string text = read_text_file(path, what);
  char buf[40];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(fnv1a(text.data(), text.size())));
  return buf;
}

// The species symbol of each material index of a run (for a mix's particle files).
std::vector<std::string> material_species(const SimulationSettings& s) {
  std::vector<std::string> out{species_symbol(s.material.name)};
  for (const auto& m : s.other_materials) out.push_back(species_symbol(m.name));
  return out;
}

}  // namespace

void write_snapshot(const std::string& path, const Simulation& sim) {
  const Particles& p = sim.particles();
  char extra[128];
  std::snprintf(extra, sizeof extra, "Time=%.17g step=%llu units=SI", sim.time(), static_cast<unsigned long long>(sim.step_count()));
  // A mix writes its material column; one material writes what it always did.
  const bool mixed = !sim.settings().other_materials.empty();
  write_file_atomically(path, format_extxyz(sim.box().length(), p.x, p.v, p.omega, p.radius, extra,
                                            species_symbol(sim.settings().material.name), p.mass,
                                            mixed ? p.material : std::vector<std::uint8_t>{}, material_species(sim.settings())));
}

// A stretch at or above the bound: its highest mode grows by a factor > 1 per step, and the
// run blows up or, where the clamps catch the mode first, gives a wrong strength (the bound
// told which of 179 stretches would fail, docs/validation.md). Refused before any step.
void refuse_unstable_stretch(const StabilityBound& b, double dt_tc, bool own_dt, const std::string& config_path,
                             const std::string& hint) {
  if (b.stable_dt_tc <= 0 || dt_tc < b.stable_dt_tc) return;
  char buf[768];
  std::snprintf(buf, sizeof buf,
                ": %s dt_tc = %g is at or above the largest stable time step of this aggregate's contacts, %.4g t_c "
                "(their highest frequency omega_max t_c = %.4g and the dashpots' damping rate lambda_max t_c = %.3g; "
                "velocity Verlet needs omega^2 dt^2 + 2 lambda dt < 4): the stretch would blow up. Use a dt_tc below "
                "%.4g (docs/physics.md, \"Time step\")",
                own_dt ? "[stretch]" : "[integrator]", dt_tc, b.stable_dt_tc, b.omega_tc, b.damping_rate_tc, b.stable_dt_tc);
  throw InputError(config_path + buf + hint);
}

// The steps a compression from the current box to its target is expected to take, by the
// speed law (for the run's ETA): the shrink, its settling and each snapshot's settling.
double expected_compression_steps(const CompressConfig& cc, const Simulation& sim, double dt) {
  const physics::MaterialInputs& m = sim.settings().protocol_material();
  const double K = physics::effective_sound_speed(m, 1.0), v_break = physics::breaking_speed(m);
  const double phi0 = sim.filling_factor(), L0 = sim.box().length().x;
  const double L1 = L0 * std::cbrt(phi0 / cc.target_filling_factor);
  double t = 0.0;
  constexpr int kParts = 2000;
  for (int k = 0; k < kParts; ++k) {
    const double La = L0 + (L1 - L0) * k / kParts, Lb = L0 + (L1 - L0) * (k + 1) / kParts;
    const double phi = phi0 * std::pow(L0 / (0.5 * (La + Lb)), 3);
    t += (La - Lb) / (2.0 * compression_face_speed(cc, K, v_break, phi));
  }
  return t / dt + static_cast<double>(cc.settle_steps) * static_cast<double>(1 + cc.snapshot_filling_factors.size());
}

// The steps a stretch of a box of length Lx0 from phi_init takes to end_phi_fraction phi_init
// (stop_phi_fraction, where most end, or extend_phi_fraction once it has gone past that).
double expected_stretch_steps(const StretchConfig& sc, const physics::MaterialInputs& m, double phi_init, double Lx0, double dt,
                              double end_phi_fraction) {
  const double v_b = stretch_boundary_speed(sc, m, phi_init);
  return std::min(static_cast<double>(sc.max_steps), (Lx0 / end_phi_fraction - Lx0) / (2.0 * v_b * dt));
}

std::string RunPipeline::resolved_config() const {
  RunConfig c = cfg_;
  const std::string& input = !c.state_file.empty() ? c.state_file : c.particles_file;
  if (!input.empty()) {
    const std::string sum = file_checksum(input, c.state_file.empty() ? "particle file" : "state file");
    if (!c.input_checksum.empty() && c.input_checksum != sum)
      throw InputError(cfg_.source + ": [particles] checksum = \"" + c.input_checksum + "\", but " + input + " has " + sum +
                       ": the file is not the one the configuration names");
    c.input_checksum = sum;
  }
  return to_toml(c);
}

// Whether a run's summary (summary.json, or a checkpoint's) holds no finished stretch, or one
// that did not stop with the stress still at its maximum: where such a run went, a stretch
// with extend_phi_fraction would have gone too.
namespace {
bool stretch_ended_where_extension_would(const json& summary) {
  if (!summary.contains("stretch")) return true;
  const json& s = summary["stretch"];
  return s.contains("maximum_at_stop") && !s["maximum_at_stop"].get<bool>();
}

// The filling factor the run's stretch starts from: the compression's target, or the input's.
double stretch_start_filling_factor(const RunConfig& cfg) {
  if (cfg.compress) return cfg.compress->target_filling_factor;
  std::vector<double> radius;
  Vec3 box;
  if (!cfg.state_file.empty()) {
    SimulationState s = read_state_file(cfg.state_file);
    radius = std::move(s.radius);
    box = s.box_length;
  } else {
    Start s = load_start(cfg);
    radius = std::move(s.radius);
    box = s.box;
  }
  double solid = 0.0;
  for (double r : radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return solid / (box.x * box.y * box.z);
}

// Whether a finished run's stretch stopped where a floor of `floor_Fc` pull-off forces over
// the box's section would have stretched on: by the stress's fall from a maximum under it, or
// at stop_phi_fraction phi_init with its maximum under it and an extension configured. The
// section is its final state's (the y and z faces do not move); without that file, any such stop.
bool stretch_stopped_under_floor(const std::string& dir, const nlohmann::json& summary, const RunConfig& cfg, double floor_Fc) {
  if (!summary.contains("stretch") || !summary.contains("tensile_strength_Pa") || floor_Fc <= 0 || !cfg.stretch) return false;
  const nlohmann::json& st = summary["stretch"];
  if (!st.contains("stop_reason")) return false;
  const std::string reason = st["stop_reason"].get<std::string>();
  const bool extends = cfg.stretch->extend_phi_fraction > 0 && cfg.stretch->extend_phi_fraction < cfg.stretch->stop_phi_fraction;
  if (reason.rfind("stress stayed below", 0) != 0 && !(extends && reason.rfind("phi fell to stop_phi_fraction", 0) == 0))
    return false;
  const fs::path final_state = fs::path(dir) / "final.state";
  if (!fs::exists(final_state)) return true;
  const Vec3 box = read_state_file(final_state.string()).box_length;
  const physics::MaterialInputs& m = cfg.protocol_material();
  const double F_c = physics::derive_pair_constants(m, m).F_c;
  return summary["tensile_strength_Pa"].get<double>() <= floor_Fc * F_c / (box.y * box.z);
}

// What the keys a folder's run was begun without (keys_added_later) would change of it, "" if
// nothing: the extension, where its stretch stopped with the stress still at its maximum; a
// speed cap, where it lies below a speed the run's faces take; the stress floor, where its
// stretch stopped with a maximum below it (stretch_stopped_under_floor). (A checkpoint's
// stretch has not stopped: from it on, the floor stops it where it would have stopped with the
// floor from the start.)
std::string what_added_keys_change(const RunConfig& cfg, const std::vector<std::string>& keys, bool stretch_stopped_at_max,
                                   bool stretch_stopped_under_floor = false) {
  const physics::MaterialInputs& m = cfg.protocol_material();
  const double v_break = physics::breaking_speed(m);
  // "" where the run's fastest face speed stays within the cap `section` now sets.
  auto slowed = [&](const char* faces, double fastest_m_s, const char* section, double fraction) -> std::string {
    const double cap = fraction * v_break;
    if (fastest_m_s <= cap) return "";
    char buf[320];
    std::snprintf(buf, sizeof buf, "%s %.3g m/s, where this configuration holds them to %s max_speed_over_v_break v_break = %.3g m/s",
                  faces, fastest_m_s, section, cap);
    return buf;
  };
  for (const std::string& k : keys) {
    std::string change;
    if (k == "[stretch] extend_phi_fraction" && stretch_stopped_at_max)
      change = "its stretch stopped at stop_phi_fraction with the stress still at its maximum, where this configuration "
               "stretches on (extend_phi_fraction)";
    if (k == "[compress] max_speed_over_v_break") {
      CompressConfig uncapped = *cfg.compress;
      uncapped.max_speed_over_v_break = 0.0;
      // The speed law grows with phi, so its fastest is at the target.
      change = slowed("its compression's faces moved at up to",
                      compression_face_speed(uncapped, physics::effective_sound_speed(m, 1.0), v_break, uncapped.target_filling_factor),
                      "[compress]", cfg.compress->max_speed_over_v_break);
    }
    if (k == "[stretch] max_speed_over_v_break") {
      StretchConfig uncapped = *cfg.stretch;
      uncapped.max_speed_over_v_break = 0.0;
      change = slowed("its stretch moved the faces at v_b =", stretch_boundary_speed(uncapped, m, stretch_start_filling_factor(cfg)),
                      "[stretch]", cfg.stretch->max_speed_over_v_break);
    }
    if (k == "[stretch] stop_stress_floor_Fc" && stretch_stopped_under_floor)
      change = "its stretch stopped with a maximum below stop_stress_floor_Fc pull-off forces over the box's section, "
               "before any load, where this configuration stretches on";
    if (!change.empty()) return change;
  }
  return "";
}
}  // namespace

// The folder's rules (run/run_folder.hpp). Sets ckpt_ when the run continues from one.
bool RunPipeline::prepare_folder() {
  const std::string& dir = req_.out_dir;
  if (dir.empty()) throw InputError("-o: the output folder's name is empty");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw InputError(dir + ": is a file, not an output folder");
  if (req_.resume && req_.overwrite) throw InputError("--resume and --overwrite exclude each other");
  const FolderContents f = inspect_run_folder(dir);
  if (f.kind == FolderKind::Foreign && !req_.overwrite) {
    std::string names = join(std::vector<std::string>(f.foreign.begin(), f.foreign.begin() + std::min<std::size_t>(f.foreign.size(), 5)));
    if (f.foreign.size() > 5) names += ", ...";
    throw InputError(dir + ": the output folder holds files that dustagg does not write (" + names +
                     "): choose an empty or new folder, or pass --overwrite to write the run's files beside them");
  }
  const fs::path config_there = out_ / "config.toml";
  const std::string there = fs::exists(config_there) ? read_text_file(config_there.string(), "config") : "";
  if (req_.overwrite || f.kind == FolderKind::Empty) return true;
  std::string differs = there.empty() ? "" : run_difference(there, config_text_);
  // A run begun before some keys existed (keys_added_later): the same run if they change
  // nothing of it; an unfinished one is judged again by its checkpoint below.
  const std::optional<std::vector<std::string>> added = differs.empty() ? std::nullopt
                                                        : differs_only_by_keys_added_later(there, config_text_);
  if (added) {
    const nlohmann::json summary = f.kind == FolderKind::Finished
                                       ? nlohmann::json::parse(read_text_file((out_ / "summary.json").string(), "summary"))
                                       : nlohmann::json{};
    const bool under_floor = f.kind == FolderKind::Finished && cfg_.stretch &&
                             stretch_stopped_under_floor(dir, summary, cfg_, cfg_.stretch->stop_stress_floor_Fc);
    const bool at_max = f.kind == FolderKind::Finished && stretch_stopped_at_maximum(dir, summary);
    const std::string change = what_added_keys_change(cfg_, *added, at_max, under_floor);
    if (change.empty())
      differs.clear();
    else
      differs += "; " + change + ": pass --overwrite to run it again";
  }
  if (!req_.resume) {
    if (f.kind == FolderKind::Finished)
      throw InputError(dir + ": the output folder holds a finished run (summary.json); choose another folder or pass --overwrite");
    throw InputError(dir + ": the output folder holds an unfinished run" +
                     std::string(f.checkpoints.empty() ? " (no checkpoint)" : " with checkpoints") +
                     ": pass --resume to continue it, or --overwrite to start again");
  }
  if (!differs.empty())
    throw InputError(dir + "/config.toml: the folder holds a " + (f.kind == FolderKind::Finished ? "finished" : "different") +
                     " run of another configuration (" + differs +
                     "); resume with the configuration that started it, or choose another folder");
  if (f.kind == FolderKind::Finished) {
    // Finished: whatever a kill right after summary.json left behind goes now.
    for (const std::string& c : f.checkpoints) fs::remove(c);
    fs::remove(out_ / "interrupted.state");
    log_ << dir << ": the run is complete (summary.json): nothing to resume"
         << (f.checkpoints.empty() ? "" : "; removed its stale checkpoints") << "\n";
    return false;
  }
  std::vector<std::string> skipped;
  ckpt_ = load_latest_checkpoint(dir, skipped);
  for (const std::string& s : skipped) log_ << "resume: passing over a damaged checkpoint: " << s << "\n";
  if (ckpt_) {
    const std::string d = run_difference(ckpt_->config_toml, config_text_);
    if (!d.empty()) {
      // A run begun before some keys existed continues as this one where they change nothing
      // of it (an extension its stretch has not passed, a cap above its faces' speeds).
      const std::optional<std::vector<std::string>> later = differs_only_by_keys_added_later(ckpt_->config_toml, config_text_);
      if (!later) throw InputError(dir + ": the checkpoint belongs to a different run (" + d + ")");
      const std::string change = what_added_keys_change(cfg_, *later, !stretch_ended_where_extension_would(ckpt_->summary));
      if (!change.empty())
        throw InputError(dir + ": the checkpoint belongs to a different run (" + d + "; " + change +
                         "): pass --overwrite to run it again");
      std::string names;
      for (const std::string& k : *later) names += (names.empty() ? "" : ", ") + k;
      log_ << "resume: the run was begun before " << names << " existed, which change nothing of it: continuing it with them\n";
      write_file_atomically((out_ / "config.toml").string(), config_text_);
    }
  } else if (!there.empty()) {
    log_ << "resume: the run in " << dir << " stopped before its first checkpoint: starting it again\n";
  }
  return true;
}

void RunPipeline::make_simulation() {
  SimulationSettings settings;
  settings.material = cfg_.material;
  settings.other_materials = cfg_.other_materials();
  settings.twisting = cfg_.twisting;
  settings.dt_over_tc = cfg_.dt_tc;
  settings.damping_kn = cfg_.damping_kn;
  settings.tuning.skin_over_radius = cfg_.skin_r0;
  if (ckpt_) {
    sim_ = std::make_unique<Simulation>(ckpt_->state, settings);
    start_.source = ckpt_->summary.value("source", std::string("checkpoint"));
    return;
  }
  if (!cfg_.state_file.empty()) {
    sim_ = std::make_unique<Simulation>(read_state_file(cfg_.state_file), settings);
    start_.source = cfg_.state_file;
    return;
  }
  start_ = load_start(cfg_);
  if (cfg_.compress) {
    placement_ = place_in_spanning_box(start_.x, start_.radius, cfg_.compress->initial_box_side_rg);
    start_.box = placement_->box.length();
  }
  Particles particles;
  for (std::size_t i = 0; i < start_.x.size(); ++i)
    particles.add(start_.x[i], start_.v[i], start_.omega[i], start_.radius[i],
                  settings.material_of(start_.material.empty() ? 0 : start_.material[i]).density_kg_m3,
                  start_.material.empty() ? 0 : start_.material[i]);
  sim_ = std::make_unique<Simulation>(std::move(particles), PeriodicBox(start_.box), settings);
}

// What can be refused from the config and the starting state alone is refused here, before
// the folder is touched.
void RunPipeline::check_before_writing() {
  if (!cfg_.stretch || ckpt_) return;
  // The stretch starts at the compression's target or at the file's filling factor.
  const double phi = cfg_.compress ? cfg_.compress->target_filling_factor : sim_->filling_factor();
  const double cs = physics::effective_sound_speed(cfg_.protocol_material(), phi);
  const double v_b = stretch_boundary_speed(*cfg_.stretch, cfg_.protocol_material(), phi);
  if (v_b >= cs) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  ": [stretch] boundary_speed = %.3g m/s is not below the effective sound speed c_s,eff = %.3g m/s "
                  "at phi = %.3g: the stretch would not be static (use well under %.3g m/s)",
                  v_b, cs, phi, 0.3 * cs);
    throw InputError(req_.config_path + buf);
  }
  // A stretch of the input state itself: its time step is checked now (and the stretch, which
  // starts from this very state, takes the bound found here).
  if (!cfg_.compress) {
    input_bound_ = stability_bound(*sim_);
    refuse_unstable_stretch(*input_bound_, cfg_.stretch->dt_tc > 0 ? cfg_.stretch->dt_tc : cfg_.dt_tc,
                            cfg_.stretch->dt_tc > 0, req_.config_path);
  }
}

void RunPipeline::open_outputs() {
  fs::create_directories(out_);
  lock_run_folder(req_.out_dir);
  if (ckpt_) return;
  clear_run_outputs(req_.out_dir);
  write_file_atomically((out_ / "config.toml").string(), config_text_);
  if (start_.generated)
    write_file_atomically((out_ / "initial.xyz").string(),
                          format_aggregate_xyz(*start_.generated, species_symbol(cfg_.material.name), material_species(sim_->settings())));
  if (!start_.input_index.empty()) write_file_atomically((out_ / "input_order.tsv").string(), format_input_order(start_));
}

void RunPipeline::begin_summary() {
  Simulation& sim = *sim_;
  if (ckpt_) {
    summary_ = ckpt_->summary;
    thermo_ = std::make_unique<ThermoWriter>((out_ / "thermo.tsv").string(), &log_, ckpt_->table_bytes.at("thermo.tsv"));
    first_total_ = ckpt_->first_total_J;
    first_scale_ = ckpt_->first_energy_scale_J;
    wall_before_ = ckpt_->wall_time_before_s;
    rebuilds_before_ = ckpt_->neighbor_rebuilds_before;
    compress_progress_ = ckpt_->compress;
    if (cfg_.trajectory()) {
      trajectory_ = std::make_unique<TrajectoryWriter>(
          TrajectoryWriter::resume((out_ / "trajectory.gsd").string(), ckpt_->trajectory_frames, cfg_.trajectory_contacts));
      trajectory_last_phi_ = ckpt_->trajectory_last_phi;
      trajectory_last_step_ = ckpt_->trajectory_last_step;
    }
    stretch_progress_ = ckpt_->stretch;
    dynamics_steps_ = ckpt_->dynamics_steps;
  } else {
    summary_["dustagg_version"] = DUSTAGG_VERSION;
    summary_["units"] = "SI";
    summary_["material"] = cfg_.material.name;
    summary_["N"] = sim.particles().size();
    summary_["source"] = start_.source;
    if (!start_.input_index.empty()) summary_["particle_order"] = "spatial (Morton curve; input_order.tsv maps back)";
    if (cfg_.generate) summary_["seed"] = cfg_.generate->seed;
    summary_["dt_s"] = sim.dt();
    summary_["k_n"] = cfg_.damping_kn;
    summary_["r0_m"] = cfg_.material.radius_m;
    summary_["gamma_J_m2"] = cfg_.material.surface_energy_J_m2;
    summary_["xi_crit_m"] = cfg_.material.rolling_critical_m;
    if (cfg_.mix) {
      const auto& mp = sim.particles().material;
      const auto n1 = std::count(mp.begin(), mp.end(), std::uint8_t{1});
      summary_["mix"] = {{"material", cfg_.mix->name}, {"r0_m", cfg_.mix->radius_m}, {"gamma_J_m2", cfg_.mix->surface_energy_J_m2},
                         {"xi_crit_m", cfg_.mix->rolling_critical_m}, {"monomers", n1},
                         {"number_fraction", static_cast<double>(n1) / static_cast<double>(mp.size())},
                         {"protocol_material", cfg_.protocol_material().name}};
    }
    if (placement_)
      summary_["compress"] = {{"initial_box_side_rg", placement_->side_rg},
                              {"initial_box_side_m", start_.box.x},
                              {"radius_of_gyration_m", placement_->radius_of_gyration_m}};
    thermo_ = std::make_unique<ThermoWriter>((out_ / "thermo.tsv").string(), &log_);
    const ThermoSample first = sample_thermo(sim);
    thermo_->write(first);
    summary_["initial"] = energies_json(first);
    if (cfg_.trajectory()) {
      trajectory_ = std::make_unique<TrajectoryWriter>((out_ / "trajectory.gsd").string(), cfg_.trajectory_contacts);
      trajectory_frame();
    }
    first_total_ = first.total_J;
    first_scale_ = std::max({std::abs(first.total_J), first.kinetic_J + std::abs(first.elastic_J), 1e-300});
    // The energy guard's reference: the balance kinetic + elastic + dissipated - boundary work.
    summary_["initial_energy_balance_J"] = sim.energy_balance();
  }
  balance0_ = summary_["initial_energy_balance_J"].get<double>();
}

void RunPipeline::write_checkpoint_now() {
  RunCheckpoint c;
  c.config_toml = config_text_;
  c.stage = stage_;
  c.compress = compress_progress_;
  c.stretch = stretch_progress_;
  c.dynamics_steps = dynamics_steps_;
  c.table_bytes["thermo.tsv"] = thermo_->flushed_size();
  if (stage_table_) c.table_bytes[stage_table_name_] = stage_table_->flushed_size();
  c.summary = summary_;
  c.first_total_J = first_total_;
  c.first_energy_scale_J = first_scale_;
  c.wall_time_before_s = wall_so_far();
  c.neighbor_rebuilds_before = rebuilds_before_ + sim_->neighbor_list().build_count();
  c.trajectory_frames = trajectory_ ? trajectory_->frames() : 0;
  c.trajectory_last_phi = trajectory_last_phi_;
  c.trajectory_last_step = trajectory_last_step_;
  c.state = sim_->capture();
  write_checkpoint(req_.out_dir, c, static_cast<int>(cfg_.checkpoints_kept));
}

// The energy guard: the balance kinetic + elastic + dissipated - boundary work, against the
// largest energy that has flowed (the initial energies, the dissipation, the boundary work).
// A resumed run keeps its first process's reference, from the checkpoint's summary.
RunPipeline::EnergyDrift RunPipeline::energy_drift(const ThermoSample& s) const {
  EnergyDrift d;
  d.scale_J = std::max({first_scale_, s.dissipated.total(), std::abs(s.boundary_work_J)});
  d.relative = std::abs(s.total_J - s.boundary_work_J - balance0_) / d.scale_J;
  return d;
}

void RunPipeline::check_energy(const ThermoSample& s) {
  if (cfg_.max_energy_drift <= 0) return;
  const EnergyDrift d = energy_drift(s);
  const double drift = d.relative, scale = d.scale_J;
  if (drift > cfg_.max_energy_drift) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "numerical fault at step %llu: the energy balance (kinetic + elastic + dissipated - boundary work) "
                  "has drifted by %.3g of the energy scale %.3g J (limit [integrator] max_energy_drift = %.3g): the "
                  "time step is too large for the forces, or the state blew up",
                  static_cast<unsigned long long>(s.step), drift, scale, cfg_.max_energy_drift);
    throw NumericalFault(buf);
  }
}

void RunPipeline::trajectory_frame() {
  trajectory_->write_frame(*sim_);
  trajectory_last_phi_ = sim_->filling_factor();
  trajectory_last_step_ = sim_->step_count();
}

// After every step: the kill hook of the tests, thermo rows and the energy guard,
// checkpoints, and a stop request.
void RunPipeline::thermo_tick() {
  Simulation& sim = *sim_;
  // DUSTAGG_KILL_AT_STEP=S kills the process (SIGKILL, no clean-up) right after step S,
  // before anything of that step is written: the kill-and-resume tests.
  if (kill_at_step_ && sim.step_count() == kill_at_step_) std::raise(SIGKILL);
  if (trajectory_) {
    const bool by_steps = cfg_.trajectory_every_steps > 0 && sim.step_count() % cfg_.trajectory_every_steps == 0;
    const bool by_phi = cfg_.trajectory_every_phi > 0 &&
                        std::abs(sim.filling_factor() / trajectory_last_phi_ - 1.0) >= cfg_.trajectory_every_phi;
    if (by_steps || by_phi) trajectory_frame();
  }
  if (sim.step_count() % cfg_.thermo_every == 0) {
    const ThermoSample s = sample_thermo(sim);
    thermo_->write(s);
    check_energy(s);
    last_good_ = sim.capture();
  }
  const auto now = std::chrono::steady_clock::now();
  const bool by_steps = cfg_.checkpoint_every_steps > 0 && sim.step_count() % cfg_.checkpoint_every_steps == 0;
  const bool by_time = cfg_.checkpoint_every_minutes > 0 &&
                       std::chrono::duration<double>(now - last_checkpoint_time_).count() >= 60.0 * cfg_.checkpoint_every_minutes;
  if (by_steps || by_time) {
    write_checkpoint_now();
    last_checkpoint_time_ = now;
  }
  // Last, so that everything this step owes the files is written before stopping; the
  // checkpoint is written here, while the stage and its open table still exist.
  if (const int sig = g_stop_signal.load()) {
    write_checkpoint_now();
    throw Interrupted{sig};
  }
}

void RunPipeline::after_step(const char* stage, double stage_fraction) {
  thermo_tick();
  if (!hooks_.on_step) return;
  RunProgress p;
  p.stage = stage;
  p.stage_fraction = stage_fraction;
  p.step = sim_->step_count();
  const double done = static_cast<double>(p.step) - steps_at_estimate_;
  p.run_fraction = expected_steps_ > 0 ? std::clamp(done / expected_steps_, 0.0, 1.0) : stage_fraction;
  hooks_.on_step(p);
}

// The current stage's table: continued where the checkpoint left it, or begun afresh.
TableWriter RunPipeline::open_stage_table(const std::string& name, const std::vector<std::string>& columns, char separator) {
  stage_table_name_ = name;
  const std::string path = (out_ / name).string();
  const bool resuming = ckpt_ && stage_ == ckpt_->stage;
  return resuming ? TableWriter::resume(path, columns.size(), ckpt_->table_bytes.at(name), separator)
                  : TableWriter(path, columns, separator);
}

// A stage resumes if the checkpoint is in it, and is skipped if the checkpoint is past it.
bool RunPipeline::skip_stage(const std::string& s) const {
  static const std::vector<std::string> order = {"compress", "stretch", "dynamics"};
  auto rank = [&](const std::string& x) { return std::find(order.begin(), order.end(), x) - order.begin(); };
  return ckpt_ && rank(s) < rank(ckpt_->stage);
}

RunOutcome RunPipeline::run() {
  config_text_ = resolved_config();
  if (!prepare_folder()) return {true};
  make_simulation();
  check_before_writing();
  open_outputs();
  Simulation& sim = *sim_;
  log_ << "dustagg " DUSTAGG_VERSION ": " << sim.particles().size() << " monomers (" << start_.source << "), "
       << cfg_.material.name << ", dt = " << sim.dt() << " s (" << cfg_.dt_tc << " t_c)\n";
  if (ckpt_) log_ << "resume: continuing the " << ckpt_->stage << " stage from step " << sim.step_count() << "\n";
  t0_ = last_checkpoint_time_ = std::chrono::steady_clock::now();
  begin_summary();
  last_good_ = sim.capture();  // kept at every thermo row: written out if a fault stops the run
  const char* kill_env = std::getenv("DUSTAGG_KILL_AT_STEP");
  kill_at_step_ = kill_env ? std::strtoull(kill_env, nullptr, 10) : 0;
  try {
    if (cfg_.compress && !skip_stage("compress")) compress_stage();
    if (cfg_.stretch && !skip_stage("stretch")) stretch_stage();
    if (cfg_.dynamics) dynamics_stage();
  } catch (const Interrupted& stop) {
    // Between two steps: the state is consistent. The checkpoint written before the throw
    // continues the run with --resume; the state file continues it with another
    // configuration via [particles] state.
    const fs::path saved = out_ / "interrupted.state";
    write_file_atomically(saved.string(), format_state(sim.capture()));
    log_ << std::flush;
    throw StoppedBySignal(stop.signal, "stopped by signal " + std::to_string(stop.signal) + " at step " +
                                           std::to_string(sim.step_count()) + "; continue with: dustagg run " +
                                           req_.config_path + " -o " + req_.out_dir + " --resume (the state alone is in " +
                                           saved.string() + ")");
  } catch (const NumericalFault& fault) {
    const fs::path saved = out_ / "before_fault.state";
    write_file_atomically(saved.string(), format_state(last_good_));
    throw NumericalFault(std::string(fault.what()) + "; the last good state (step " + std::to_string(last_good_.step) +
                         ") is in " + saved.string());
  }
  finish();
  return {false};
}

}  // namespace detail

void request_run_stop(int signal) { g_stop_signal.store(signal); }

RunOutcome run_pipeline(const RunConfig& cfg, const RunRequest& request, const RunHooks& hooks) {
  detail::RunPipeline p(cfg, request, hooks);
  return p.run();
}

RunOutcome run_config_file(const RunRequest& request, const RunHooks& hooks) {
  const RunConfig cfg = load_run_config(request.config_path);
  return run_pipeline(cfg, request, hooks);
}

}  // namespace dustagg
