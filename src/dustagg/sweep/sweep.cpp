#include "dustagg/sweep/sweep.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "dustagg/run/config_file.hpp"
#include "dustagg/run/run_folder.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/measure/power_law_fit.hpp"
#include "dustagg/protocol/compress.hpp"
#include "dustagg/physics/strength_model.hpp"

namespace dustagg {

namespace fs = std::filesystem;

namespace {

std::string node_text(const toml::node& n) {
  std::ostringstream o;
  n.visit([&](const auto& v) { o << v; });
  return o.str();
}

std::string slurp(const std::string& path) { return read_text_file(path, "file"); }

}  // namespace

namespace {

const char* const kTargetKey = "compress.target_filling_factor";

// Rewrites the plan so that the runs that differ only in the compression target share one
// compression (see sweep.hpp): a compression per group and seed, and runs that start from its
// snapshots.
void share_compressions(SweepPlan& plan, const std::string& sweep_path) {
  const auto target_at = std::find(plan.grid_keys.begin(), plan.grid_keys.end(), kTargetKey);
  if (target_at == plan.grid_keys.end())
    throw InputError(sweep_path + ": share_compression needs \"" + std::string(kTargetKey) + "\" in [grid]");
  const std::size_t target_key = static_cast<std::size_t>(target_at - plan.grid_keys.begin());
  // Group: the value of every other key the compression depends on, and the seed. Keys of
  // the stages after it ([stretch], [dynamics]) do not split a group: their runs start from
  // the same compressed states.
  auto after_compression = [](const std::string& key) { return key.rfind("stretch.", 0) == 0 || key.rfind("dynamics.", 0) == 0; };
  std::map<std::string, std::vector<std::size_t>> groups;
  std::vector<std::string> group_order;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const SweepRun& r = plan.runs[k];
    std::string g;
    for (std::size_t c = 0; c < plan.grid_keys.size(); ++c)
      if (c != target_key && !after_compression(plan.grid_keys[c])) g += plan.point_values[r.point][c] + "|";
    g += "seed=" + std::to_string(r.seed);
    if (!groups.count(g)) group_order.push_back(g);
    groups[g].push_back(k);
  }
  for (std::size_t gi = 0; gi < group_order.size(); ++gi) {
    const std::vector<std::size_t>& members = groups[group_order[gi]];
    std::vector<std::pair<double, std::size_t>> by_target;  // (target, run index)
    for (std::size_t k : members) {
      const RunConfig rc = parse_run_config(plan.runs[k].config_toml, plan.runs[k].id + "/config.toml", ".");
      if (!rc.compress) throw InputError(sweep_path + ": share_compression needs a [compress] section in the base config");
      by_target.emplace_back(rc.compress->target_filling_factor, k);
    }
    std::sort(by_target.begin(), by_target.end());
    const SweepRun& top = plan.runs[by_target.back().second];
    SweepRun c;
    c.id = "c" + std::to_string(gi) + "_s" + std::to_string(top.seed);
    c.point = gi;
    c.seed = top.seed;
    c.shard_key = gi;
    toml::table ct = toml::parse(top.config_toml);
    ct.erase("stretch");
    ct.erase("dynamics");
    toml::array snaps;
    for (std::size_t m = 0; m + 1 < by_target.size(); ++m)
      if (by_target[m].first < by_target.back().first && (m == 0 || by_target[m].first != by_target[m - 1].first))
        snaps.push_back(by_target[m].first);
    if (!snaps.empty()) ct["compress"].as_table()->insert_or_assign("snapshot_filling_factors", snaps);
    std::ostringstream co;
    co << ct;
    c.config_toml = co.str() + "\n";
    parse_run_config(c.config_toml, c.id + "/config.toml", ".");
    for (const auto& [target, k] : by_target) {
      SweepRun& r = plan.runs[k];
      toml::table rt = toml::parse(r.config_toml);
      rt.erase("generate");
      rt.erase("compress");
      const std::string file = target < by_target.back().first ? compression_snapshot_file(target) : "compressed.state";
      rt.insert_or_assign("particles", toml::table{{"state", "../../compressions/" + c.id + "/" + file}});
      std::ostringstream ro;
      ro << rt;
      r.config_toml = ro.str() + "\n";
      parse_run_config(r.config_toml, r.id + "/config.toml", ".");  // validated up front, as every run
      r.compression = c.id;
      r.shard_key = gi;
    }
    plan.compressions.push_back(std::move(c));
  }
}

}  // namespace

SweepPlan plan_sweep(const std::string& sweep_path) {
  const std::string text = slurp(sweep_path);
  toml::table root;
  try {
    root = toml::parse(text, sweep_path);
  } catch (const toml::parse_error& e) {
    throw InputError(sweep_path + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key != "base" && key != "seeds" && key != "grid" && key != "share_compression")
      throw InputError(sweep_path + ":" + std::to_string(node.source().begin.line) + ": unknown key '" + key +
                       "'; allowed: base, seeds, grid, share_compression");
  }
  bool share = false;
  if (const toml::node* n = root.get("share_compression")) {
    if (!n->is_boolean()) throw InputError(sweep_path + ":" + std::to_string(n->source().begin.line) + ": share_compression must be true or false");
    share = n->value<bool>().value();
  }
  const auto base_name = root["base"].value<std::string>();
  if (!base_name) throw InputError(sweep_path + ": base = \"run.toml\" (the run config every point starts from) is required");
  const fs::path sweep_dir = fs::path(sweep_path).parent_path();
  const fs::path base_path = fs::path(*base_name).is_absolute() ? fs::path(*base_name) : sweep_dir / *base_name;
  toml::table base;
  try {
    base = toml::parse(slurp(base_path.string()), base_path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(base_path.string() + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " + std::string(e.description()));
  }
  // Relative particle paths of the base stay valid from the runs' folders.
  if (auto* part = base["particles"].as_table())
    for (const char* k : {"file", "state"})
      if (auto f = (*part)[k].value<std::string>(); f && fs::path(*f).is_relative())
        part->insert_or_assign(k, fs::absolute(base_path.parent_path() / *f).lexically_normal().string());

  std::vector<std::uint64_t> seeds;
  if (const toml::array* a = root["seeds"].as_array()) {
    for (const auto& e : *a) {
      auto v = e.value<int64_t>();
      if (!v || *v < 0) throw InputError(sweep_path + ": seeds must be non-negative integers");
      seeds.push_back(static_cast<std::uint64_t>(*v));
    }
  }
  if (seeds.empty()) throw InputError(sweep_path + ": seeds = [1, 2, ...] is required (at least one)");
  if (!base["generate"].as_table())
    throw InputError(base_path.string() + ": a sweep over seeds needs a [generate] section in the base config");

  SweepPlan plan;
  std::vector<std::vector<const toml::node*>> values;
  if (const toml::table* grid = root["grid"].as_table()) {
    for (const auto& [k, node] : *grid) {
      const std::string key(k.str());
      const std::size_t dot = key.find('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == key.size())
        throw InputError(sweep_path + ":" + std::to_string(node.source().begin.line) + ": grid key '" + key +
                         "' must be \"section.key\", e.g. \"compress.target_filling_factor\"");
      const toml::array* a = node.as_array();
      if (!a || a->empty())
        throw InputError(sweep_path + ":" + std::to_string(node.source().begin.line) + ": grid key '" + key + "' needs a non-empty array of values");
      plan.grid_keys.push_back(key);
      std::vector<const toml::node*> v;
      for (const auto& e : *a) v.push_back(&e);
      values.push_back(v);
    }
  }
  // Cartesian product, last key fastest.
  std::size_t npoints = 1;
  for (const auto& v : values) npoints *= v.size();
  for (std::size_t p = 0; p < npoints; ++p) {
    toml::table cfg = base;
    std::vector<std::string> texts;
    std::size_t rest = p;
    std::vector<std::size_t> idx(values.size());
    for (std::size_t k = values.size(); k-- > 0;) {
      idx[k] = rest % values[k].size();
      rest /= values[k].size();
    }
    for (std::size_t k = 0; k < values.size(); ++k) {
      const std::string& key = plan.grid_keys[k];
      const std::string section = key.substr(0, key.find('.')), name = key.substr(key.find('.') + 1);
      if (!cfg[section].as_table()) cfg.insert_or_assign(section, toml::table{});
      const toml::node& v = *values[k][idx[k]];
      v.visit([&](const auto& val) { cfg[section].as_table()->insert_or_assign(name, val); });
      texts.push_back(node_text(v));
    }
    plan.point_values.push_back(texts);
    for (std::uint64_t seed : seeds) {
      toml::table run = cfg;
      run["generate"].as_table()->insert_or_assign("seed", static_cast<int64_t>(seed));
      std::ostringstream o;
      o << run;
      SweepRun r{"p" + std::to_string(p) + "_s" + std::to_string(seed), p, seed, o.str() + "\n", "", plan.runs.size()};
      try {
        parse_run_config(r.config_toml, r.id + "/config.toml", ".");
      } catch (const InputError& e) {
        throw InputError(sweep_path + ": grid point " + std::to_string(p) + " (seed " + std::to_string(seed) + ") gives a bad run config: " + e.what());
      }
      plan.runs.push_back(std::move(r));
    }
  }
  if (share) share_compressions(plan, sweep_path);
  return plan;
}

namespace {
int env_int(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) throw InputError(std::string("--shard slurm: ") + name + " is not set (run it as a Slurm array job, sbatch --array=...)");
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (*end != '\0') throw InputError(std::string("--shard slurm: ") + name + " = '" + v + "' is not an integer");
  return static_cast<int>(x);
}
}  // namespace

std::pair<int, int> parse_shard(const std::string& text) {
  if (text == "slurm") {
    // A Slurm array job --array=MIN-MAX: task SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT.
    const int id = env_int("SLURM_ARRAY_TASK_ID"), min = env_int("SLURM_ARRAY_TASK_MIN"), count = env_int("SLURM_ARRAY_TASK_COUNT");
    const int k = id - min + 1;
    if (count < 1 || k < 1 || k > count)
      throw InputError("--shard slurm: task " + std::to_string(id) + " of an array from " + std::to_string(min) + " with " +
                       std::to_string(count) + " tasks: use a contiguous --array=MIN-MAX");
    return {k, count};
  }
  int k = 0, m = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> m) || slash != '/' || !in.eof() || m < 1 || k < 1 || k > m)
    throw InputError("--shard must be K/M with 1 <= K <= M, or slurm (the array task's own number), got '" + text + "'");
  return {k, m};
}

bool in_shard(std::size_t shard_key, std::pair<int, int> shard) {
  return static_cast<int>(shard_key % static_cast<std::size_t>(shard.second)) == shard.first - 1;
}

namespace {


}  // namespace

std::size_t write_sweep_table(const SweepPlan& plan, const std::string& dir) {
  // lower_bounds: runs whose stretch stopped with the stress still at its maximum.
  struct Point { std::vector<double> strength, phi_at_max; double phi_init = 0, r0 = 0, gamma = 0; std::size_t lower_bounds = 0; };
  std::vector<Point> points(plan.point_values.size());
  std::size_t missing = 0;
  for (const SweepRun& r : plan.runs) {
    const fs::path summary = fs::path(dir) / "runs" / r.id / "summary.json";
    if (!fs::exists(summary)) { ++missing; continue; }
    std::ifstream f(summary);
    const auto j = nlohmann::json::parse(f);
    if (!j.contains("tensile_strength_Pa")) throw InputError(summary.string() + ": the run has no tensile strength (no [stretch] stage?)");
    Point& p = points[r.point];
    p.strength.push_back(j["tensile_strength_Pa"].get<double>());
    p.phi_at_max.push_back(j["phi_at_max"].get<double>());
    p.phi_init = j["phi_init"].get<double>();
    p.r0 = j["r0_m"].get<double>();
    p.gamma = j["gamma_J_m2"].get<double>();
    if (stretch_stopped_at_maximum(summary.parent_path().string(), j)) ++p.lower_bounds;
  }
  std::ostringstream csv;
  csv << "point";
  for (const auto& k : plan.grid_keys) csv << "," << k;
  csv << ",phi_init,r0_m,gamma_J_m2,n,P_max_mean_Pa,P_max_std_Pa,phi_at_max_mean,lower_bounds\n";
  // Groups for the fit: points that agree on every grid key except the filling factor.
  std::map<std::string, std::vector<std::size_t>> groups;
  char buf[256];
  for (std::size_t p = 0; p < points.size(); ++p) {
    const Point& pt = points[p];
    std::string group;
    for (std::size_t k = 0; k < plan.grid_keys.size(); ++k)
      if (plan.grid_keys[k] != "compress.target_filling_factor") group += plan.grid_keys[k] + "=" + plan.point_values[p][k] + " ";
    if (pt.strength.empty()) continue;
    groups[group].push_back(p);
    const double n = static_cast<double>(pt.strength.size());
    double mean = 0, pm = 0, var = 0;
    for (double s : pt.strength) mean += s / n;
    for (double s : pt.phi_at_max) pm += s / n;
    for (double s : pt.strength) var += (s - mean) * (s - mean);
    const double sd = pt.strength.size() > 1 ? std::sqrt(var / (n - 1)) : 0.0;
    csv << p;
    for (const auto& v : plan.point_values[p]) csv << "," << v;
    std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%zu,%.17g,%.17g,%.17g,%zu\n", pt.phi_init, pt.r0, pt.gamma,
                  pt.strength.size(), mean, sd, pm, pt.lower_bounds);
    csv << buf;
  }
  write_file_atomically((fs::path(dir) / "table.csv").string(), csv.str());

  nlohmann::ordered_json fits = nlohmann::ordered_json::array();
  for (const auto& [group, members] : groups) {
    // A point with a lower bound among its runs is no strength: it stays out of the fit.
    std::vector<double> x, y, left_out;
    for (std::size_t p : members) {
      const Point& pt = points[p];
      if (pt.lower_bounds > 0) {
        left_out.push_back(pt.phi_init);
        continue;
      }
      double mean = 0;
      for (double v : pt.strength) mean += v / static_cast<double>(pt.strength.size());
      x.push_back(pt.phi_init);
      y.push_back(mean);
    }
    nlohmann::ordered_json f{{"group", group}, {"points", x.size()}};
    if (!left_out.empty()) {
      f["left_out_phi_init"] = left_out;
      f["left_out_because"] = "a stretch stopped with its stress still at its maximum: a lower bound, not a strength";
    }
    try {
      const PowerLawFit fit = fit_power_law(x, y);
      const Point& pt = points[members.front()];
      const double C = physics::prefactor_from_P0(fit.A, pt.gamma, pt.r0);
      f["P0_Pa"] = fit.A;
      f["beta"] = fit.b;
      f["beta_sigma"] = fit.sigma_b;
      f["C"] = C;
      f["C_sigma"] = C * fit.sigma_logA;
    } catch (const std::invalid_argument& e) {
      f["note"] = std::string("no fit: ") + e.what();
    }
    fits.push_back(f);
  }
  write_file_atomically((fs::path(dir) / "fit.json").string(), fits.dump(2) + "\n");
  return missing;
}

}  // namespace dustagg
