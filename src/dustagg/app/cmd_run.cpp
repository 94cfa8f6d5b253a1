// `dustagg run CONFIG.toml -o DIR`: validate everything, then run the stages
// generate -> compress -> dynamics and write into DIR:
//   config.toml        the resolved configuration
//   thermo.tsv         the thermo table over all stages (full precision)
//   initial.xyz        the generated aggregate ([generate])
//   compress.tsv       windows of the compression: phi, pressure, coordination ([compress])
//   compressed.state   the compressed state, bit for bit (continue a run from it)
//   compressed.xyz     the same for OVITO
//   stress.csv         windows of the stretch: step, time, L_x, phi, P_x, dissipation ([stretch])
//   snapshot_phi*.xyz  snapshots at the chosen filling factors during the stretch
//   final.state, final.xyz, summary.json
//   checkpoint_<step>.ckpt  while the run is unfinished ([output] checkpoint_every_*); `--resume`
//                      continues from the newest intact one, and the outputs come out the same
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "dustagg/app/commands.hpp"
#include "dustagg/app/progress.hpp"
#include "dustagg/io/checkpoint.hpp"
#include "dustagg/io/config.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/io/extxyz.hpp"
#include "dustagg/io/state_file.hpp"
#include "dustagg/io/table_writer.hpp"
#include "dustagg/io/thermo_writer.hpp"
#include "dustagg/measure/vibration.hpp"
#include "dustagg/neighbor/spatial_order.hpp"
#include "dustagg/protocol/compress.hpp"
#include "dustagg/protocol/dynamics.hpp"
#include "dustagg/protocol/stretch.hpp"

namespace dustagg::app {

namespace fs = std::filesystem;

namespace {

// The starting configuration: positions etc. and a box, from [particles] or [generate].
struct Start {
  std::vector<Vec3> x, v, omega;
  std::vector<double> radius;
  Vec3 box;
  std::string source;
  std::optional<Aggregate> generated;
  // With [particles] order = "spatial": input_index[k] is the file's index of monomer k.
  std::vector<std::uint32_t> input_index;
};

// Renumbers the start along a Morton curve of the positions (neighbor/spatial_order.hpp).
void renumber_spatially(Start& s) {
  s.input_index = morton_order(s.x);
  auto permuted = [&](const auto& a) {
    std::remove_cvref_t<decltype(a)> out(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) out[k] = a[s.input_index[k]];
    return out;
  };
  s.x = permuted(s.x);
  s.v = permuted(s.v);
  s.omega = permuted(s.omega);
  s.radius = permuted(s.radius);
}

// input_order.tsv: which monomer of the particle file each monomer of this run's files is.
std::string format_input_order(const Start& s) {
  std::string text = "# monomer: index in this run's files (state files, snapshots); input_index: index in " + s.source +
                     " (its line input_index + 3)\nmonomer\tinput_index\n";
  for (std::size_t k = 0; k < s.input_index.size(); ++k) text += std::to_string(k) + "\t" + std::to_string(s.input_index[k]) + "\n";
  return text;
}

Start load_start(const RunConfig& cfg) {
  Start s;
  if (cfg.generate) {
    const GenerateConfig& g = *cfg.generate;
    Aggregate a = g.kind == "bcca" ? generate_bcca(g.n, cfg.material.radius_m, g.seed)
                                   : generate_bpca(g.n, cfg.material.radius_m, g.seed);
    s.x = a.x;
    s.v.assign(a.x.size(), Vec3{});
    s.omega.assign(a.x.size(), Vec3{});
    s.radius.assign(a.x.size(), cfg.material.radius_m);
    double extent = 0.0;
    for (const auto& p : a.x) extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    const double L = 2.0 * (extent + 2.0 * cfg.material.radius_m);  // encloses it: no self-images
    s.box = {L, L, L};
    s.source = g.kind + " N=" + std::to_string(g.n) + " seed=" + std::to_string(g.seed);
    s.generated = std::move(a);
    return s;
  }
  const ParticleFile pf = read_extxyz(cfg.particles_file);
  const PeriodicBox box(pf.box_length);
  for (std::size_t i = 0; i < pf.position.size(); ++i)
    if (!cfg.compress && !box.contains(pf.position[i]))
      throw InputError(cfg.particles_file + ":" + std::to_string(i + 3) + ": monomer lies outside the Lattice box");
  s.x = pf.position;
  s.v = pf.velocity;
  s.omega = pf.angular_velocity;
  s.radius = pf.radius.empty() ? std::vector<double>(s.x.size(), cfg.material.radius_m) : pf.radius;
  // Monomers that overlap by more than a few percent of a radius are far outside the range
  // of the JKR contact (equilibrium overlaps are ~1e-3 r): a wrong unit or a duplicated line.
  const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
  VerletList close(2.0 * r_max, 1e-3 * r_max);
  close.build(s.x, box);
  for (const NeighborPair& pr : close.pairs()) {
    const double depth = s.radius[pr.i] + s.radius[pr.j] - norm(box.minimum_image(s.x[pr.i] - s.x[pr.j]).dr);
    if (depth > 0.05 * std::min(s.radius[pr.i], s.radius[pr.j])) {
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    ":%u and line %u: monomers overlap by %.3g of a radius, far beyond the JKR contact range "
                    "(equilibrium overlaps are ~0.001 r; allowed up to 0.05 r): check the units and for duplicated lines",
                    pr.i + 3, pr.j + 3, depth / std::min(s.radius[pr.i], s.radius[pr.j]));
      throw InputError(cfg.particles_file + buf);
    }
  }
  s.box = pf.box_length;
  s.source = cfg.particles_file;
  if (cfg.spatial_order) renumber_spatially(s);  // after the checks, whose messages name the file's lines
  return s;
}

nlohmann::ordered_json energies_json(const ThermoSample& s) {
  nlohmann::ordered_json j;
  j["kinetic_J"] = s.kinetic_J;
  j["elastic_J"] = s.elastic_J;
  j["dissipated_J"] = {{"normal", s.dissipated.normal},   {"sliding", s.dissipated.sliding},
                       {"rolling", s.dissipated.rolling}, {"twisting", s.dissipated.twisting},
                       {"damping", s.dissipated.damping}, {"total", s.dissipated.total()}};
  j["total_J"] = s.total_J;
  return j;
}

// Where the steps' time went (engine/step_timings.hpp), against the wall time `wall_s` of the
// same stretch of the run: what the steps did not take ("other") is output, checks and the
// protocol's own work.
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
  return j;
}

// One line, as LAMMPS ends a run with its breakdown.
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

// SIGINT and SIGTERM ask the run to stop at the end of the current step, with a state file.
std::atomic<int> g_stop_signal{0};
extern "C" void request_stop(int sig) { g_stop_signal.store(sig); }

struct Interrupted {
  int signal;
};

// Holds an exclusive lock on DIR/.dustagg.lock for the life of the process, so that two
// processes never write one output folder.
void lock_output_folder(const fs::path& out) {
  const int fd = ::open((out / ".dustagg.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(out.string() + ": cannot create the lock file (is the folder writable?)");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
    throw InputError(out.string() + ": another dustagg process is writing to this output folder");
  // The descriptor stays open (and the lock held) until the process exits.
}

void write_snapshot(const fs::path& path, const Simulation& sim) {
  const Particles& p = sim.particles();
  char extra[128];
  std::snprintf(extra, sizeof extra, "Time=%.17g step=%llu units=SI", sim.time(), static_cast<unsigned long long>(sim.step_count()));
  write_file_atomically(path.string(), format_extxyz(sim.box().length(), p.x, p.v, p.omega, p.radius, extra));
}

// The first line where two texts differ, for the "different run" message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(sa, la)), gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (!ga || !gb || la != lb) {
      std::string where = "line " + std::to_string(line) + ": \"" + (ga ? la : "") + "\" there, \"" + (gb ? lb : "") + "\" here";
      // A key the folder's run never had: most likely added by a newer dustagg than started it.
      const std::string key = gb ? lb.substr(0, lb.find(" =")) : "";
      if (gb && lb.find(" =") != std::string::npos && a.find("\n" + key + " =") == std::string::npos)
        where += "; the folder's run has no key \"" + key + "\" at all: it was started by an older dustagg, "
                 "which can finish it";
      return where;
    }
  }
}

using measure::stability_bound;
using measure::StabilityBound;

// A stretch at or above the bound: its highest mode grows by a factor > 1 per step, and the
// run blows up or, where the clamps catch the mode first, gives a wrong strength (docs/
// results.md, "Where is the stretch's time step stable?": the bound told which of 179 runs
// would fail). Refused before any step.
void refuse_unstable_stretch(const StabilityBound& b, double dt_tc, bool own_dt, const std::string& config_path,
                             const std::string& hint = "") {
  if (b.stable_dt_tc <= 0 || dt_tc < b.stable_dt_tc) return;
  char buf[640];
  std::snprintf(buf, sizeof buf,
                ": %s dt_tc = %g is at or above the largest stable time step of this aggregate's contacts, %.4g t_c "
                "(their highest frequency omega_max t_c = %.4g; velocity Verlet needs omega_max dt < 2): the stretch "
                "would blow up. Use a dt_tc below %.4g (docs/physics.md, \"Time step\")",
                own_dt ? "[stretch]" : "[integrator]", dt_tc, b.stable_dt_tc, b.omega_tc, b.stable_dt_tc);
  throw InputError(config_path + buf + hint);
}

}  // namespace

int run_config_file(const std::string& config_path, const std::string& out_dir, bool overwrite, bool resume) {
  // Everything is read and checked before the output folder is touched.
  const RunConfig cfg = load_run_config(config_path);
  const std::string config_text = to_toml(cfg);
  SimulationSettings settings;
  settings.material = cfg.material;
  settings.twisting = cfg.twisting;
  settings.dt_over_tc = cfg.dt_tc;
  settings.damping_kn = cfg.damping_kn;
  settings.skin_over_radius = cfg.skin_r0;
  const fs::path out(out_dir);

  // --resume: the newest intact checkpoint of this same run.
  std::optional<RunCheckpoint> ckpt;
  if (resume) {
    if (overwrite) throw InputError("--resume and --overwrite exclude each other");
    if (fs::exists(out / "summary.json")) {
      std::cout << out_dir << ": the run is complete (summary.json): nothing to resume\n";
      return 0;
    }
    if (fs::exists(out / "config.toml")) {
      const std::string there = read_text_file((out / "config.toml").string(), "config");
      if (there != config_text)
        throw InputError(out_dir + "/config.toml: the folder holds a different run (" + first_difference(there, config_text) +
                         "); resume with the configuration that started it, or choose another folder");
    }
    std::vector<std::string> skipped;
    ckpt = load_latest_checkpoint(out_dir, skipped);
    for (const std::string& s : skipped) std::cout << "resume: passing over a damaged checkpoint: " << s << "\n";
    if (ckpt && ckpt->config_toml != config_text)
      throw InputError(out_dir + ": the checkpoint belongs to a different run (" + first_difference(ckpt->config_toml, config_text) + ")");
    if (!ckpt) std::cout << "resume: no usable checkpoint in " << out_dir << ": starting from the beginning\n";
  } else {
    if (fs::exists(out / "summary.json") && !overwrite)
      throw InputError(out_dir + ": output folder already holds a finished run (summary.json); "
                       "choose another folder or pass --overwrite");
    if (!overwrite && fs::exists(out) && !checkpoint_files(out_dir).empty())
      throw InputError(out_dir + ": output folder holds an unfinished run with checkpoints: pass --resume to continue "
                       "it, or --overwrite to start again");
  }

  std::optional<Placement> placement;
  Start start;
  std::unique_ptr<Simulation> sim_ptr;
  if (ckpt) {
    sim_ptr = std::make_unique<Simulation>(ckpt->state, settings);
    start.source = ckpt->summary.value("source", std::string("checkpoint"));
  } else if (!cfg.state_file.empty()) {
    sim_ptr = std::make_unique<Simulation>(read_state_file(cfg.state_file), settings);
    start.source = cfg.state_file;
  } else {
    start = load_start(cfg);
    if (cfg.compress) {
      placement = place_in_spanning_box(start.x, cfg.material.radius_m, cfg.compress->initial_box_side_rg);
      start.box = placement->box.length();
    }
    Particles particles;
    for (std::size_t i = 0; i < start.x.size(); ++i)
      particles.add(start.x[i], start.v[i], start.omega[i], start.radius[i], cfg.material.density_kg_m3);
    sim_ptr = std::make_unique<Simulation>(std::move(particles), PeriodicBox(start.box), settings);
  }
  Simulation& sim = *sim_ptr;
  std::optional<StabilityBound> input_bound;  // the input state's, when the stretch starts from it
  if (cfg.stretch && !ckpt) {
    // The stretch starts at the compression's target or at the file's filling factor.
    const double phi = cfg.compress ? cfg.compress->target_filling_factor : sim.filling_factor();
    const double cs = physics::effective_sound_speed(cfg.material, phi);
    if (cfg.stretch->boundary_speed_m_s >= cs) {
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    ": [stretch] boundary_speed = %.3g m/s is not below the effective sound speed c_s,eff = %.3g m/s "
                    "at phi = %.3g: the stretch would not be static (use well under %.3g m/s)",
                    cfg.stretch->boundary_speed_m_s, cs, phi, 0.3 * cs);
      throw InputError(config_path + buf);
    }
    // A stretch of the input state itself: its time step is checked before anything is written
    // (and the stretch, which starts from this very state, takes the bound found here).
    if (!cfg.compress) {
      input_bound = stability_bound(sim);
      refuse_unstable_stretch(*input_bound, cfg.stretch->dt_tc > 0 ? cfg.stretch->dt_tc : cfg.dt_tc,
                              cfg.stretch->dt_tc > 0, config_path);
    }
  }

  fs::create_directories(out);
  lock_output_folder(out);
  if (!ckpt) {
    fs::remove(out / "summary.json");
    for (const std::string& old : checkpoint_files(out_dir)) fs::remove(old);
    write_file_atomically((out / "config.toml").string(), config_text);
    if (start.generated) write_file_atomically((out / "initial.xyz").string(), format_aggregate_xyz(*start.generated));
    if (!start.input_index.empty()) write_file_atomically((out / "input_order.tsv").string(), format_input_order(start));
  }

  std::cout << "dustagg " DUSTAGG_VERSION ": " << sim.particles().size() << " monomers (" << start.source << "), "
            << cfg.material.name << ", dt = " << sim.dt() << " s (" << cfg.dt_tc << " t_c)\n";
  if (ckpt) std::cout << "resume: continuing the " << ckpt->stage << " stage from step " << sim.step_count() << "\n";
  nlohmann::ordered_json summary;
  if (ckpt) {
    summary = ckpt->summary;
  } else {
    summary["dustagg_version"] = DUSTAGG_VERSION;
    summary["units"] = "SI";
    summary["material"] = cfg.material.name;
    summary["N"] = sim.particles().size();
    summary["source"] = start.source;
    if (!start.input_index.empty()) summary["particle_order"] = "spatial (Morton curve; input_order.tsv maps back)";
    if (cfg.generate) summary["seed"] = cfg.generate->seed;
    summary["dt_s"] = sim.dt();
    summary["k_n"] = cfg.damping_kn;
    summary["r0_m"] = cfg.material.radius_m;
    summary["gamma_J_m2"] = cfg.material.surface_energy_J_m2;
    summary["xi_crit_m"] = cfg.material.rolling_critical_m;
    if (placement)
      summary["compress"] = {{"initial_box_side_rg", placement->side_rg},
                             {"initial_box_side_m", start.box.x},
                             {"radius_of_gyration_m", placement->radius_of_gyration_m}};
  }

  const auto t0 = std::chrono::steady_clock::now();
  const double wall_before = ckpt ? ckpt->wall_time_before_s : 0.0;
  auto wall_so_far = [&] { return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::unique_ptr<ThermoWriter> thermo;
  double first_total = 0.0, first_scale = 0.0;
  if (ckpt) {
    thermo = std::make_unique<ThermoWriter>((out / "thermo.tsv").string(), &std::cout, ckpt->table_bytes.at("thermo.tsv"));
    first_total = ckpt->first_total_J;
    first_scale = ckpt->first_energy_scale_J;
  } else {
    thermo = std::make_unique<ThermoWriter>((out / "thermo.tsv").string(), &std::cout);
    const ThermoSample first = sample_thermo(sim);
    thermo->write(first);
    summary["initial"] = energies_json(first);
    first_total = first.total_J;
    first_scale = std::max({std::abs(first.total_J), first.kinetic_J + std::abs(first.elastic_J), 1e-300});
  }

  // What a checkpoint needs: the stage in progress, its loop state and its open table.
  const std::string resume_stage = ckpt ? ckpt->stage : "";
  CompressProgress compress_progress = ckpt ? ckpt->compress : CompressProgress{};
  StretchProgress stretch_progress = ckpt ? ckpt->stretch : StretchProgress{};
  std::uint64_t dynamics_steps = ckpt ? ckpt->dynamics_steps : 0;
  std::string stage;
  TableWriter* stage_table = nullptr;
  std::string stage_table_name;
  auto write_checkpoint_now = [&] {
    RunCheckpoint c;
    c.config_toml = config_text;
    c.stage = stage;
    c.compress = compress_progress;
    c.stretch = stretch_progress;
    c.dynamics_steps = dynamics_steps;
    c.table_bytes["thermo.tsv"] = thermo->flushed_size();
    if (stage_table) c.table_bytes[stage_table_name] = stage_table->flushed_size();
    c.summary = summary;
    c.first_total_J = first_total;
    c.first_energy_scale_J = first_scale;
    c.wall_time_before_s = wall_so_far();
    c.state = sim.capture();
    write_checkpoint(out_dir, c, static_cast<int>(cfg.checkpoints_kept));
  };
  // A stage resumes if the checkpoint is in it, is skipped if the checkpoint is past it.
  const std::vector<std::string> order = {"compress", "stretch", "dynamics"};
  auto rank = [&](const std::string& s) { return std::find(order.begin(), order.end(), s) - order.begin(); };
  auto skip_stage = [&](const std::string& s) { return ckpt && rank(s) < rank(resume_stage); };
  auto resuming_stage = [&](const std::string& s) { return ckpt && s == resume_stage; };
  // The current stage's table: continued where the checkpoint left it, or begun afresh.
  auto open_stage_table = [&](const std::string& name, const std::vector<std::string>& columns, char separator) {
    stage_table_name = name;
    const std::string path = (out / name).string();
    return resuming_stage(stage) ? TableWriter::resume(path, columns.size(), ckpt->table_bytes.at(name), separator)
                                 : TableWriter(path, columns, separator);
  };

  // The last good state, kept at every thermo row: written out if a numerical fault stops the run.
  SimulationState last_good = sim.capture();
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  auto last_checkpoint_time = std::chrono::steady_clock::now();
  // For the kill-and-resume tests: DUSTAGG_KILL_AT_STEP=S kills the process (SIGKILL, no
  // clean-up) right after step S, before anything of that step is written.
  const char* kill_env = std::getenv("DUSTAGG_KILL_AT_STEP");
  const std::uint64_t kill_at_step = kill_env ? std::strtoull(kill_env, nullptr, 10) : 0;
  // The energy guard: the balance kinetic + elastic + dissipated - boundary work, against the
  // largest energy that has flowed (the initial energies, the dissipation, the boundary work).
  if (!ckpt) summary["initial_energy_balance_J"] = sim.energy_balance();
  const double balance0 = summary["initial_energy_balance_J"].get<double>();
  auto check_energy = [&](const ThermoSample& s) {
    if (cfg.max_energy_drift <= 0) return;
    const double scale = std::max({first_scale, s.dissipated.total(), std::abs(s.boundary_work_J)});
    const double drift = std::abs(s.total_J - s.boundary_work_J - balance0) / scale;
    if (drift > cfg.max_energy_drift) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "numerical fault at step %llu: the energy balance (kinetic + elastic + dissipated - boundary work) "
                    "has drifted by %.3g of the energy scale %.3g J (limit [integrator] max_energy_drift = %.3g): the "
                    "time step is too large for the forces, or the state blew up",
                    static_cast<unsigned long long>(s.step), drift, scale, cfg.max_energy_drift);
      throw NumericalFault(buf);
    }
  };
  auto thermo_tick = [&] {
    if (kill_at_step && sim.step_count() == kill_at_step) std::raise(SIGKILL);
    if (sim.step_count() % cfg.thermo_every == 0) {
      const ThermoSample s = sample_thermo(sim);
      thermo->write(s);
      check_energy(s);
      last_good = sim.capture();
    }
    const auto now = std::chrono::steady_clock::now();
    const bool by_steps = cfg.checkpoint_every_steps > 0 && sim.step_count() % cfg.checkpoint_every_steps == 0;
    const bool by_time = cfg.checkpoint_every_minutes > 0 &&
                         std::chrono::duration<double>(now - last_checkpoint_time).count() >= 60.0 * cfg.checkpoint_every_minutes;
    if (by_steps || by_time) {
      write_checkpoint_now();
      last_checkpoint_time = now;
    }
    // Last, so that everything this step owes the files is written before stopping; the
    // checkpoint is written here, while the stage and its open table still exist.
    if (const int sig = g_stop_signal.load()) {
      write_checkpoint_now();
      throw Interrupted{sig};
    }
  };
  try {
    if (cfg.compress && !skip_stage("compress")) {
      stage = "compress";
      const CompressConfig& cc = *cfg.compress;
      const auto& cs = summary["compress"];
      if (cs.contains("initial_box_side_rg"))
        std::cout << "compress: box side " << cs["initial_box_side_rg"].get<double>() << " r_g = "
                  << cs["initial_box_side_m"].get<double>() << " m (r_g = " << cs["radius_of_gyration_m"].get<double>()
                  << " m), ";
      else  // from a saved state: its own box
        std::cout << "compress: from the saved state's box, side " << sim.box().length().x << " m, ";
      std::cout << "phi " << sim.filling_factor() << " -> " << cc.target_filling_factor << ", face speed "
                << cc.speed_factor << " c_s,eff(phi)";
      if (cc.min_face_speed_m_s > 0) std::cout << ", at least " << cc.min_face_speed_m_s << " m/s";
      if (cc.max_face_speed_m_s > 0) std::cout << ", at most " << cc.max_face_speed_m_s << " m/s";
      std::cout << "\n";
      TableWriter table = open_stage_table("compress.tsv", {"step", "time_s", "box_side_m", "phi", "pressure_Pa",
                                                            "pressure_virial_Pa", "face_speed_m_s", "contacts",
                                                            "coordination", "settling"}, '\t');
      stage_table = &table;
      ProgressLine progress("compress");
      const auto tc = std::chrono::steady_clock::now();
      const StepTimings timing_before_compress = sim.timings();
      const CompressResult r = run_compression(
          sim, cc,
          [&](const CompressWindow& w) {
            table.write({static_cast<double>(w.step), w.time_s, w.box_side_m, w.filling_factor, w.pressure_Pa,
                         w.pressure_virial_Pa, w.face_speed_m_s, static_cast<double>(w.contacts), w.coordination,
                         w.settling ? 1.0 : 0.0});
          },
          [&](double f) { progress.update(f); thermo_tick(); }, compress_progress,
          [&](const Simulation& settled, double phi) {
            const std::string name = compression_snapshot_file(phi);
            write_file_atomically((out / name).string(), format_state(settled.capture()));
            std::cout << "compress: settled snapshot at phi = " << phi << ": " << name << "\n";
          });
      progress.done();
      table.close();
      stage_table = nullptr;
      write_file_atomically((out / "compressed.state").string(), format_state(sim.capture()));
      write_snapshot(out / "compressed.xyz", sim);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
      auto& sc = summary["compress"];
      sc["phi_init"] = r.filling_factor;
      sc["reached_target"] = r.reached_target;
      sc["speed_factor"] = cc.speed_factor;
      sc["relax_steps"] = r.relax_steps;
      sc["compress_steps"] = r.compress_steps;
      sc["settle_steps"] = r.settle_steps;
      sc["contacts"] = sim.contact_count();
      sc["coordination"] = 2.0 * static_cast<double>(sim.contact_count()) / static_cast<double>(sim.particles().size());
      sc["wall_time_s"] = wall;
      sc["timing"] = timing_json(sim.timings() - timing_before_compress, wall);
      nlohmann::ordered_json snaps = nlohmann::ordered_json::array();
      for (double phi : cc.snapshot_filling_factors) snaps.push_back({{"phi", phi}, {"state", compression_snapshot_file(phi)}});
      if (!snaps.empty()) sc["snapshots"] = snaps;
      std::cout << "compress: phi = " << r.filling_factor << " after " << r.relax_steps << " + " << r.compress_steps << " + " << r.settle_steps
                << " steps, coordination " << sc["coordination"].get<double>() << ", " << wall << " s\n";
      // The compressed state's stability bound (measure/vibration.hpp): what a stretch of it may
      // use, and whether this compression's own step was below it at the end, where the
      // aggregate is stiffest.
      const StabilityBound compressed_bound = stability_bound(sim);
      if (compressed_bound.stable_dt_tc > 0) {
        const double stable_dt_tc = compressed_bound.stable_dt_tc;
        sc["stable_dt_tc"] = stable_dt_tc;
        std::cout << "compress: the compressed state's contacts are stable below dt = " << stable_dt_tc << " t_c\n";
        if (sim.settings().dt_over_tc >= stable_dt_tc)
          std::cout << "compress: warning: [integrator] dt_tc = " << sim.settings().dt_over_tc
                    << " is at or above that bound: the compression's end was integrated unstably; lower dt_tc\n";
      }
      if (!r.reached_target) std::cout << "compress: warning: stopped at max_steps before the target filling factor\n";
    }
    if (cfg.stretch && !skip_stage("stretch")) {
      stage = "stretch";
      const StretchConfig& sc = *cfg.stretch;
      // The stretch's own time step, if it has one (also when resuming within the stretch: the
      // checkpoint's simulation starts with [integrator] dt_tc); later stages get the integrator's back.
      if (sc.dt_tc > 0) sim.set_dt_over_tc(sc.dt_tc);
      std::cout << "stretch: v_b = " << sc.boundary_speed_m_s << " m/s from phi = " << sim.filling_factor();
      if (sc.dt_tc > 0) std::cout << ", dt = " << sc.dt_tc << " t_c";
      std::cout << ", windows of ";
      if (sc.average_strain > 0) std::cout << sc.average_strain << " of strain\n";
      else std::cout << sc.average_steps << " steps\n";
      // The bound at the start (the bound at the end is in the summary too: contacts formed on
      // the way may lower it). Continued from a checkpoint, the stretch checks the state it
      // continues from, and keeps its start's bound for the summary.
      const StabilityBound bound = input_bound ? *input_bound : stability_bound(sim);
      std::cout << "stretch: highest contact frequency omega t_c = " << bound.omega_tc
                << ": stable below dt = " << bound.stable_dt_tc << " t_c (" << bound.hf.iterations << " Lanczos steps)\n";
      if (!stretch_progress.begun || stretch_progress.omega_max_tc_at_start == 0.0)
        stretch_progress.omega_max_tc_at_start = bound.omega_tc;
      refuse_unstable_stretch(bound, sim.dt() / sim.base_constants().t_c, sc.dt_tc > 0, config_path,
                              cfg.compress ? "; the compressed state is in " + (out / "compressed.state").string() +
                                                 ", to stretch with [particles] state = \"...\""
                                           : std::string());
      if (sim.dt() / sim.base_constants().t_c > 0.9 * bound.stable_dt_tc)
        std::cout << "stretch: warning: dt is within 10% of the stability bound, which contacts formed on the way "
                     "can lower (by up to 8% at phi_init = 0.1, results/stable_dt_check_N1024)\n";
      TableWriter table = open_stage_table("stress.csv", {"step", "time_s", "Lx_m", "phi", "Px_Pa", "diss_normal_J",
                                                          "diss_sliding_J", "diss_rolling_J", "diss_twisting_J",
                                                          "diss_damping_J", "contacts"}, ',');
      stage_table = &table;
      ProgressLine progress("stretch");
      const auto ts = std::chrono::steady_clock::now();
      const StepTimings timing_before_stretch = sim.timings();
      const StretchResult r = run_stretch(
          sim, sc,
          [&](const StretchWindow& w) {
            table.write({static_cast<double>(w.step), w.time_s, w.Lx_m, w.filling_factor, w.Px_Pa, w.dissipated.normal,
                         w.dissipated.sliding, w.dissipated.rolling, w.dissipated.twisting, w.dissipated.damping,
                         static_cast<double>(w.contacts)});
          },
          [&](double phi) {
            char name[64];
            std::snprintf(name, sizeof name, "snapshot_phi%.4f.xyz", phi);
            write_snapshot(out / name, sim);
          },
          [&](const std::string& w) { std::cout << "stretch: warning: " << w << "\n"; },
          [&](double f) { progress.update(f); thermo_tick(); }, stretch_progress);
      progress.done();
      table.close();
      stage_table = nullptr;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
      // The bound again at the end: contacts that formed on the way may have lowered it.
      const StabilityBound bound_final = stability_bound(sim);
      summary["tensile_strength_Pa"] = r.tensile_strength_Pa;
      summary["phi_init"] = r.phi_init;
      summary["phi_at_max"] = r.phi_at_max;
      summary["stretch"] = {{"boundary_speed_m_s", sc.boundary_speed_m_s}, {"average_steps", r.window_steps},
                            {"steps", r.steps}, {"phi_final", r.phi_final}, {"stop_reason", r.stop_reason},
                            {"window_at_max", r.window_at_max},
                            {"maximum_may_be_unresolved", maximum_may_be_unresolved(r)},
                            {"strain_at_max", r.strain_at_max}, {"window_strain", r.window_strain},
                            {"dt_s", sim.dt()}, {"omega_max_tc", stretch_progress.omega_max_tc_at_start},
                            {"stable_dt_tc", stretch_progress.omega_max_tc_at_start > 0
                                                 ? measure::verlet_stable_dt(stretch_progress.omega_max_tc_at_start) : 0.0},
                            {"stable_dt_tc_final", bound_final.stable_dt_tc},
                            {"wall_time_s", wall}};
      if (sc.average_strain > 0) summary["stretch"]["average_strain"] = sc.average_strain;
      summary["stretch"]["timing"] = timing_json(sim.timings() - timing_before_stretch, wall);
      std::cout << "stretch: tensile strength " << r.tensile_strength_Pa << " Pa at phi = " << r.phi_at_max
                << " (phi_init = " << r.phi_init << "), " << r.steps << " steps, " << wall << " s; stopped: "
                << r.stop_reason << "\n";
      if (sc.dt_tc > 0) sim.set_dt_over_tc(cfg.dt_tc);
    }
    if (cfg.dynamics) {
      stage = "dynamics";
      ProgressLine progress("dynamics");
      run_dynamics(sim, *cfg.dynamics, [&](double f) { progress.update(f); thermo_tick(); }, dynamics_steps);
      progress.done();
    }
  } catch (const Interrupted& stop) {
    // Between two steps: the state is consistent. The checkpoint written before the throw
    // continues the run with --resume; the state file continues it with another
    // configuration via [particles] state.
    const fs::path saved = out / "interrupted.state";
    write_file_atomically(saved.string(), format_state(sim.capture()));
    std::cout << std::flush;
    throw StoppedBySignal(stop.signal, "stopped by signal " + std::to_string(stop.signal) + " at step " + std::to_string(sim.step_count()) +
                     "; continue with: dustagg run " + config_path + " -o " + out_dir + " --resume (the state alone is in " +
                     saved.string() + ")");
  } catch (const NumericalFault& fault) {
    const fs::path saved = out / "before_fault.state";
    write_file_atomically(saved.string(), format_state(last_good));
    throw NumericalFault(std::string(fault.what()) + "; the last good state (step " + std::to_string(last_good.step) +
                         ") is in " + saved.string());
  }
  const ThermoSample last = sample_thermo(sim);
  if (sim.step_count() % cfg.thermo_every != 0 || sim.step_count() == 0) thermo->write(last);
  thermo->close();
  const double wall = wall_so_far();

  write_snapshot(out / "final.xyz", sim);
  write_file_atomically((out / "final.state").string(), format_state(sim.capture()));
  summary["steps"] = sim.step_count();
  summary["time_s"] = sim.time();
  summary["contacts"] = sim.contact_count();
  summary["filling_factor"] = sim.filling_factor();
  summary["final"] = energies_json(last);
  summary["relative_energy_change"] = (last.total_J - first_total) / first_scale;
  summary["neighbor_rebuilds"] = sim.neighbor_list().build_count();
  summary["wall_time_s"] = wall;
  summary["particle_steps_per_s"] = wall > 0 ? static_cast<double>(sim.particles().size() * sim.step_count()) / wall : 0.0;
  // This process's part only: a resumed run's earlier steps were timed by another.
  const double wall_here = wall - wall_before;
  summary["timing"] = timing_json(sim.timings(), wall_here);
  if (ckpt) summary["resumed_from_step"] = ckpt->state.step;
  write_file_atomically((out / "summary.json").string(), summary.dump(2) + "\n");
  // The run is complete: its checkpoints, and the mid-run state an interruption left, are no
  // longer needed (and the latter would now mislead).
  for (const std::string& c : checkpoint_files(out_dir)) fs::remove(c);
  fs::remove(out / "interrupted.state");
  std::cout << "wrote " << out_dir << "/ (config.toml, thermo.tsv, final.xyz, final.state, summary.json"
            << (cfg.compress ? ", compress.tsv, compressed.state, compressed.xyz" : "")
            << (cfg.stretch ? ", stress.csv" : "") << "); wall time " << wall << " s\n";
  std::cout << timing_line(sim.timings(), wall_here) << "\n";
  return 0;
}

void register_run(CLI::App& app) {
  struct Opts { std::string config, out; bool overwrite = false, resume = false; int threads = 0; };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("run", "run a configuration: generate -> compress -> stretch -> dynamics");
  cmd->add_option("config", o->config, "run configuration (TOML)")->required();
  cmd->add_option("-o,--output", o->out, "output folder")->required();
  cmd->add_flag("--overwrite", o->overwrite, "replace a finished or unfinished run in the output folder");
  cmd->add_flag("--resume", o->resume, "continue the run in the output folder from its newest intact checkpoint");
  cmd->add_option("--threads", o->threads, "OpenMP threads (results do not depend on it; default 1 or OMP_NUM_THREADS)")
      ->check(CLI::Range(1, 1024));
  cmd->callback([o] {
    if (o->threads > 0) omp_set_num_threads(o->threads);
    run_config_file(o->config, o->out, o->overwrite, o->resume);
  });
}

}  // namespace dustagg::app
