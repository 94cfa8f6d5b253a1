// The `dustagg` binary end to end: a dynamics run writes consistent outputs; bad inputs give
// a one-line error naming the problem and a non-zero exit, and write nothing.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dustagg/core/random.hpp"
#include "dustagg/generate/aggregate.hpp"
#include "dustagg/io/checkpoint.hpp"
#include "dustagg/io/extxyz.hpp"
#include "dustagg/io/state_file.hpp"
#include "support/cli.hpp"

namespace fs = std::filesystem;

namespace {

using dustagg::fixtures::fresh_dir;
using dustagg::fixtures::run_cli;
using dustagg::fixtures::slurp;
using Result = dustagg::fixtures::CliResult;

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

const char* kCluster =
    "2\nLattice=\"4e-6 0 0 0 4e-6 0 0 0 4e-6\" Origin=\"-2e-6 -2e-6 -2e-6\" Properties=species:S:1:pos:R:3:velo:R:3\n"
    "M -1e-7 0 0 0.5 0 0\nM 1e-7 0 0 -0.5 0 0\n";

// Thirteen ice monomers at the equilibrium overlap in a cuboctahedron (the centre touches all
// twelve, each of those four more): their contacts are stable below dt = 0.456 t_c.
std::string cuboctahedron_xyz() {
  const std::string s = "1.4069988754203295e-07";  // (2 r0 - delta_0)/sqrt(2) for ice
  std::string text = "13\nLattice=\"4e-6 0 0 0 4e-6 0 0 0 4e-6\" Origin=\"-2e-6 -2e-6 -2e-6\" Properties=pos:R:3\n0 0 0\n";
  for (const char* a : {"", "-"})
    for (const char* b : {"", "-"})
      text += std::string(a) + s + " " + b + s + " 0\n" + a + s + " 0 " + b + s + "\n0 " + a + s + " " + b + s + "\n";
  return text;
}

}  // namespace

TEST(Cli, DynamicsRunWritesConsistentOutputs) {
  const fs::path d = fresh_dir("run");
  write(d / "pair.xyz", kCluster);
  write(d / "run.toml", "[particles]\nfile = \"pair.xyz\"\n[integrator]\ndamping_kn = 0.0\n[dynamics]\nsteps = 2000\n[output]\nthermo_every = 500\n");
  const Result r = run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string(), d);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"config.toml", "thermo.tsv", "final.xyz", "summary.json"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  EXPECT_FALSE(fs::exists(d / "out" / "thermo.tsv.partial"));
  const auto s = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
  EXPECT_EQ(s["steps"], 2000);
  EXPECT_EQ(s["N"], 2);
  EXPECT_EQ(s["contacts"], 1);
  // A free dimer: no faces, no work; the balance drifts only by the integration error at
  // 0.1 t_c, far below the guard's 0.05.
  EXPECT_LT(s["energy_balance_drift"].get<double>(), 1e-2);
  EXPECT_EQ(s["boundary_work_J"].get<double>(), 0.0);
  EXPECT_FALSE(s.contains("relative_energy_change"));
  // Where the time went: every step counted, the parts and the rest within the wall time,
  // and the same breakdown printed as the run's last line.
  const auto& timing = s["timing"];
  EXPECT_EQ(timing["steps"], 2000);
  double parts = 0.0;
  for (const char* k : {"contact_pass_s", "drift_s", "neighbor_s", "shared_gather_s", "other_s"}) {
    EXPECT_GE(timing[k].get<double>(), 0.0) << k;
    parts += timing[k].get<double>();
  }
  EXPECT_GT(timing["contact_pass_s"].get<double>(), 0.0);
  EXPECT_NEAR(parts, timing["wall_s"].get<double>(), 1e-9 + 1e-12 * parts);
  EXPECT_LE(timing["wall_s"].get<double>(), s["wall_time_s"].get<double>());
  EXPECT_NE(r.out.find("timing: contact pass "), std::string::npos) << r.out;
  // Thermo: header + rows at 0, 500, ..., 2000; its last total equals the summary's.
  std::istringstream thermo(slurp(d / "out" / "thermo.tsv"));
  std::string line, last;
  int rows = -1;
  while (std::getline(thermo, line)) { ++rows; last = line; }
  EXPECT_EQ(rows, 5);
  EXPECT_EQ(last.substr(0, 5), "2000\t");
  // Running again into the same folder is refused (a finished run is never overwritten).
  const Result again = run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string(), d);
  EXPECT_NE(again.code, 0);
  EXPECT_NE(again.err.find("holds a finished run"), std::string::npos) << again.err;
}

TEST(Cli, BadInputsGiveOneLineErrors) {
  const fs::path d = fresh_dir("bad");
  write(d / "pair.xyz", kCluster);
  write(d / "broken.xyz", "2\nLattice=\"4e-6 0 0 0 4e-6 0 0 0 4e-6\" Properties=pos:R:3\n0 0 0\n1e-7 0 oops\n");
  write(d / "short.xyz", "2\nLattice=\"4e-6 0 0 0 4e-6 0 0 0 4e-6\" Properties=pos:R:3\n0 0 0\n");
  write(d / "deep.xyz", "2\nLattice=\"4e-6 0 0 0 4e-6 0 0 0 4e-6\" Properties=pos:R:3\n0 0 0\n1.5e-7 0 0\n");
  write(d / "outside.xyz", "2\nLattice=\"4e-6 0 0 0 4e-6 0 0 0 4e-6\" Properties=pos:R:3\n0 0 0\n5e-6 0 0\n");
  write(d / "cubo.xyz", cuboctahedron_xyz());
  struct Case { std::string name, config, expect; };
  const std::vector<Case> cases = {
      {"unknown key", "[particles]\nfile=\"pair.xyz\"\n[dynamics]\nsteps=10\nstpes=3\n", "unknown key 'stpes' in [dynamics] (did you mean 'steps'?)"},
      {"negative radius", "[material]\nradius=-1e-7\n[particles]\nfile=\"pair.xyz\"\n[dynamics]\nsteps=10\n", "radius must be in (0"},
      {"missing file", "[particles]\nfile=\"nothere.xyz\"\n[dynamics]\nsteps=10\n", "nothere.xyz: cannot open particle file"},
      {"malformed xyz", "[particles]\nfile=\"broken.xyz\"\n[dynamics]\nsteps=10\n", "broken.xyz:4: pos: 'oops' is not a finite number"},
      {"wrong type", "[particles]\nfile=\"pair.xyz\"\n[dynamics]\nsteps=\"ten\"\n", "steps must be an integer"},
      {"time step too large", "[particles]\nfile=\"pair.xyz\"\n[integrator]\ndt_tc=0.5\n[dynamics]\nsteps=10\n", "dt_tc must be in (0, 0.3]"},
      {"stretch's time step too large", "[particles]\nfile=\"pair.xyz\"\n[stretch]\ndt_tc=0.6\n", "[stretch] dt_tc must be in [0, 0.5]"},
      {"stretch shorter than half a window", "protocol=\"paper-2019\"\n[particles]\nfile=\"pair.xyz\"\n[stretch]\nmax_steps=10\n",
       "max_steps = 10 ends the stretch before half of its first window (average_steps = 10000)"},
      {"stretch above the stability bound", "[particles]\nfile=\"cubo.xyz\"\n[stretch]\ndt_tc=0.47\nboundary_speed=0.001\n",
       "[stretch] dt_tc = 0.47 is at or above the largest stable time step of this aggregate's contacts, 0.4529 t_c"},
      {"unknown section", "[particles]\nfile=\"pair.xyz\"\n[dynamic]\nsteps=10\n", "unknown section 'dynamic' (did you mean [dynamics]?)"},
      {"v_b above c_s,eff", "[generate]\nkind=\"bcca\"\nn=32\n[compress]\ntarget_filling_factor=0.1\n[stretch]\nboundary_speed=5.0\n",
       "boundary_speed = 5 m/s is not below the effective sound speed"},
      {"too few particle lines", "[particles]\nfile=\"short.xyz\"\n[dynamics]\nsteps=10\n", "short.xyz:4: file ends after 1 of 2 particle lines"},
      {"overlapping monomers", "[particles]\nfile=\"deep.xyz\"\n[dynamics]\nsteps=10\n", "deep.xyz:3 and line 4: monomers overlap by 0.5 of a radius"},
      {"outside the box", "[particles]\nfile=\"outside.xyz\"\n[dynamics]\nsteps=10\n", "outside.xyz:4: monomer lies outside the Lattice box"},
      {"generate n not a power of two", "[generate]\nkind=\"bcca\"\nn=100\n[dynamics]\nsteps=10\n", "power of two"},
      {"unknown order", "[particles]\nfile=\"pair.xyz\"\norder=\"random\"\n[dynamics]\nsteps=10\n",
       "order must be one of input, spatial, got \"random\""},
      {"order of a state", "[particles]\nstate=\"run.state\"\norder=\"spatial\"\n[dynamics]\nsteps=10\n",
       "[particles] order applies to file = \"...\" only"},
  };
  for (const auto& c : cases) {
    write(d / "c.toml", c.config);
    const Result r = run_cli("run " + (d / "c.toml").string() + " -o " + (d / ("out_" + std::to_string(&c - &cases[0]))).string(), d);
    EXPECT_NE(r.code, 0) << c.name;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / ("out_" + std::to_string(&c - &cases[0])))) << c.name << ": output written";
  }
  const Result missing_config = run_cli("run " + (d / "absent.toml").string() + " -o " + (d / "o").string(), d);
  EXPECT_NE(missing_config.code, 0);
  EXPECT_NE(missing_config.err.find("cannot open config file"), std::string::npos);
  const Result bad_option = run_cli("info --material ice --radius -3", d);
  EXPECT_NE(bad_option.code, 0);
  EXPECT_NE(bad_option.err.find("radius must be a positive"), std::string::npos) << bad_option.err;
}

TEST(Cli, InfoJsonHasEveryDerivedConstant) {
  const fs::path d = fresh_dir("info");
  const Result r = run_cli("info --material ice --json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"R", "m0", "E_star", "G_star", "a0", "F_c", "delta_c", "delta_0", "t_c", "k_s", "k_r",
                        "k_t", "xi_s_crit", "phi_crit", "E_roll", "E_break", "v_break"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["F_c"].get<double>(), 4.712e-8, 1e-11);
  const Result over = run_cli("info --material ice --surface-energy 0.05 --json", d);
  EXPECT_NEAR(nlohmann::json::parse(over.out)["F_c"].get<double>(), 0.5 * 4.7124e-8, 1e-11);
}

TEST(Cli, GenerateWritesAReproducibleAnnotatedFile) {
  const fs::path d = fresh_dir("generate");
  ASSERT_EQ(run_cli("generate bcca -n 64 --seed 9 -o " + (d / "a.xyz").string(), d).code, 0);
  ASSERT_EQ(run_cli("generate bcca -n 64 --seed 9 -o " + (d / "b.xyz").string(), d).code, 0);
  ASSERT_EQ(run_cli("generate bcca -n 64 --seed 10 -o " + (d / "c.xyz").string(), d).code, 0);
  const std::string a = slurp(d / "a.xyz");
  EXPECT_EQ(a, slurp(d / "b.xyz"));
  EXPECT_NE(a, slurp(d / "c.xyz"));
  for (const char* k : {"generator=bcca", "N=64", "seed=9", "radius_of_gyration_m=", "r0_m=", "pbc=\"F F F\""})
    EXPECT_NE(a.find(k), std::string::npos) << k;
  EXPECT_EQ(a.substr(0, 3), "64\n");
  const Result bad = run_cli("generate bcca -n 100 -o " + (d / "x.xyz").string(), d);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("BCCA needs a power of two"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(d / "x.xyz"));
  EXPECT_EQ(run_cli("generate bpca -n 100 --seed 2 -o " + (d / "p.xyz").string(), d).code, 0);
}

// A two-material aggregate from the CLI: by number the drawn monomers are draw_mix's for the
// seed, by mass the fraction turns into the number that carries it; the file names each
// monomer's material and species, and runs with [mix]. An existing file is kept unless
// --overwrite; a mix without its share is refused.
TEST(Cli, GenerateWritesAMixByNumberOrMassFractionAndKeepsAnExistingFile) {
  const fs::path d = fresh_dir("generate_mix");
  const std::string mix = "generate bcca -n 256 --seed 5 --mix silicate --mix-radius 1e-7 ";
  ASSERT_EQ(run_cli(mix + "--mix-number-fraction 0.25 -o " + (d / "n.xyz").string(), d).code, 0);
  const dustagg::ParticleFile by_number = dustagg::read_extxyz((d / "n.xyz").string());
  EXPECT_EQ(by_number.material, dustagg::draw_mix(256, 0.25, 5));
  EXPECT_EQ(std::count(by_number.material.begin(), by_number.material.end(), std::uint8_t{1}), 64);
  const std::string text = slurp(d / "n.xyz");
  EXPECT_NE(text.find("material:I:1"), std::string::npos);
  EXPECT_NE(text.find("mix_number_fraction=0.25"), std::string::npos);
  EXPECT_NE(text.find("\nSi "), std::string::npos);
  EXPECT_NE(text.find("\nO "), std::string::npos);
  // By mass: w = 0.5 of equal radii, densities 1000 and 2650 kg/m^3: n1/N = 1000/3650.
  ASSERT_EQ(run_cli(mix + "--mix-mass-fraction 0.5 -o " + (d / "m.xyz").string(), d).code, 0);
  const dustagg::ParticleFile by_mass = dustagg::read_extxyz((d / "m.xyz").string());
  EXPECT_EQ(std::count(by_mass.material.begin(), by_mass.material.end(), std::uint8_t{1}), std::lround(256 * 1000.0 / 3650.0));
  // The file is kept unless --overwrite.
  const Result again = run_cli(mix + "--mix-number-fraction 0.5 -o " + (d / "n.xyz").string(), d);
  EXPECT_NE(again.code, 0);
  EXPECT_NE(again.err.find("exists (--overwrite replaces it)"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(d / "n.xyz"), text);
  ASSERT_EQ(run_cli(mix + "--mix-number-fraction 0.5 --overwrite -o " + (d / "n.xyz").string(), d).code, 0);
  EXPECT_NE(slurp(d / "n.xyz"), text);
  const Result no_share = run_cli("generate bcca -n 16 --mix silicate -o " + (d / "x.xyz").string(), d);
  EXPECT_NE(no_share.code, 0);
  EXPECT_NE(no_share.err.find("--mix-number-fraction"), std::string::npos) << no_share.err;
  EXPECT_FALSE(fs::exists(d / "x.xyz"));
  // The file runs as a mix.
  write(d / "run.toml", "[mix]\npreset = \"silicate\"\nradius = 1e-7\n[particles]\nfile = \"m.xyz\"\n[dynamics]\nsteps = 50\n");
  const Result ran = run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string(), d);
  ASSERT_EQ(ran.code, 0) << ran.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "out" / "summary.json"))["mix"]["material"], "silicate");
}

TEST(Cli, ConvertKeepsAnExistingFileUnlessOverwrite) {
  const fs::path d = fresh_dir("convert_overwrite");
  ASSERT_EQ(run_cli("generate bcca -n 16 -o " + (d / "a.xyz").string(), d).code, 0);
  ASSERT_EQ(run_cli("convert " + (d / "a.xyz").string() + " -o " + (d / "a.data").string(), d).code, 0);
  write(d / "a.data", "mine");
  const Result again = run_cli("convert " + (d / "a.xyz").string() + " -o " + (d / "a.data").string(), d);
  EXPECT_NE(again.code, 0);
  EXPECT_NE(again.err.find("exists (--overwrite replaces it)"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(d / "a.data"), "mine");
  ASSERT_EQ(run_cli("convert " + (d / "a.xyz").string() + " -o " + (d / "a.data").string() + " --overwrite", d).code, 0);
  EXPECT_NE(slurp(d / "a.data"), "mine");
}

TEST(Cli, NumericalFaultStopsWithTheLastGoodState) {
  const fs::path d = fresh_dir("fault");
  // A monomer thrown at 2 km/s: at the largest allowed time step it moves 1.2 radii a step,
  // far past the 0.1 r limit (the overlap check rejects deeply overlapping files up front).
  write(d / "deep.xyz", "2\nLattice=\"4e-6 0 0 0 4e-6 0 0 0 4e-6\" Origin=\"-2e-6 -2e-6 -2e-6\" Properties=pos:R:3:velo:R:3\n"
                        "-0.5e-6 0 0 0 0 0\n0.5e-6 0 0 2000 0 0\n");
  write(d / "run.toml", "[particles]\nfile = \"deep.xyz\"\n[integrator]\ndt_tc = 0.3\n[dynamics]\nsteps = 1000\n[output]\nthermo_every = 100\n");
  const Result r = run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string(), d);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("numerical fault at step"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("before_fault.state"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(d / "out" / "before_fault.state"));
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  EXPECT_FALSE(fs::exists(d / "out" / "thermo.tsv"));  // only the .partial table is left
}

// A stretch at or above its aggregate's stability bound (measure/vibration.hpp) is refused when
// the stretch starts, here after a compression: the compressed state is kept, and stretched
// from that file below the bound it runs, with the same bound in its summary.
TEST(Cli, StretchAboveTheStabilityBoundIsRefusedAfterTheCompression) {
  const fs::path d = fresh_dir("stable_dt");
  const std::string compress =
      "[generate]\nkind = \"bcca\"\nn = 128\nseed = 3\n[integrator]\ndt_tc = 0.2\n[compress]\n"
      "target_filling_factor = 0.5\nspeed_factor = 0.25\nmin_face_speed = 1.0\nsettle_steps = 2000\naverage_steps = 500\n";
  write(d / "run.toml", compress + "[stretch]\ndt_tc = 0.5\nboundary_speed = 0.01\n[output]\nthermo_every = 100000\n");
  const Result r = run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string(), d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("[stretch] dt_tc = 0.5 is at or above the largest stable time step"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the compressed state is in " + (d / "out" / "compressed.state").string()), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(d / "out" / "compressed.state"));
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  EXPECT_FALSE(fs::exists(d / "out" / "stress.csv"));
  const std::size_t at = r.err.find("time step of this aggregate's contacts, ");
  ASSERT_NE(at, std::string::npos);
  const double bound = std::stod(r.err.substr(at + 40));
  EXPECT_LT(bound, 0.5);
  EXPECT_GT(bound, 0.45);
  write(d / "again.toml", "[particles]\nstate = \"" + (d / "out" / "compressed.state").string() +
                              "\"\n[stretch]\ndt_tc = 0.45\nboundary_speed = 0.01\naverage_steps = 100\nmax_steps = 300\n"
                              "[output]\nthermo_every = 100000\n");
  const Result again = run_cli("run " + (d / "again.toml").string() + " -o " + (d / "again").string(), d);
  ASSERT_EQ(again.code, 0) << again.err;
  const auto summary = nlohmann::json::parse(slurp(d / "again" / "summary.json"));
  EXPECT_NEAR(summary["stretch"]["stable_dt_tc"].get<double>(), bound, 1e-3 * bound);  // the message has 4 digits
  EXPECT_GT(summary["stretch"]["stable_dt_tc_final"].get<double>(), 0.0);
}

// `dustagg info --state` describes a state file: its contacts and their stability bound, the
// one a stretch of it is checked against.
TEST(Cli, InfoStateGivesTheContactsAndTheStabilityBound) {
  const fs::path d = fresh_dir("info_state");
  write(d / "cubo.xyz", cuboctahedron_xyz());
  write(d / "run.toml", "[particles]\nfile = \"cubo.xyz\"\n[dynamics]\nsteps = 10\n");
  ASSERT_EQ(run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string(), d).code, 0);
  const Result r = run_cli("info --state " + (d / "out" / "final.state").string() + " --json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["N"].get<int>(), 13);
  EXPECT_EQ(j["contacts"].get<int>(), 36);  // 12 from the centre, 24 along the shell's edges
  EXPECT_NEAR(j["stable_dt_tc"].get<double>(), 0.4529, 1e-4);
  // omega^2 h^2 + 2 lambda h = 4 (k_n = 0.01: lambda t_c = 0.0549, 1.3% of omega t_c).
  const double w = j["omega_max_tc"].get<double>(), l = j["damping_rate_tc"].get<double>(), h = j["stable_dt_tc"].get<double>();
  EXPECT_NEAR(w * w * h * h + 2 * l * h, 4.0, 1e-12);
  EXPECT_NEAR(l, 0.0549, 1e-4);
  const Result text = run_cli("info --state " + (d / "out" / "final.state").string(), d);
  EXPECT_NE(text.out.find("stable below dt = 0.4529 t_c"), std::string::npos) << text.out;
  const Result missing = run_cli("info --state " + (d / "nothere.state").string(), d);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("cannot open state file"), std::string::npos) << missing.err;
}

// The energy guard trips when the balance drifts past [integrator] max_energy_drift; set
// absurdly tight here, the ordinary integration error of a ringing pair exceeds it.
TEST(Cli, EnergyDriftStopsWithTheLastGoodState) {
  const fs::path d = fresh_dir("drift");
  write(d / "pair.xyz", kCluster);
  write(d / "run.toml", "[particles]\nfile = \"pair.xyz\"\n[integrator]\nmax_energy_drift = 1e-12\n[dynamics]\nsteps = 5000\n[output]\nthermo_every = 100\n");
  const Result r = run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string(), d);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("the energy balance (kinetic + elastic + dissipated - boundary work) has drifted"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("max_energy_drift = 1e-12"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(d / "out" / "before_fault.state"));
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  // With the default limit the same run completes.
  write(d / "ok.toml", "[particles]\nfile = \"pair.xyz\"\n[dynamics]\nsteps = 5000\n[output]\nthermo_every = 100\n");
  EXPECT_EQ(run_cli("run " + (d / "ok.toml").string() + " -o " + (d / "ok").string(), d).code, 0);
}

TEST(Cli, SigtermWritesAStateAndStops) {
  const fs::path d = fresh_dir("sigterm");
  write(d / "pair.xyz", kCluster);
  write(d / "run.toml", "[particles]\nfile = \"pair.xyz\"\n[dynamics]\nsteps = 100000000\n[output]\nthermo_every = 1000\n");
  const pid_t pid = fork();
  if (pid == 0) {
    freopen((d / "err.txt").c_str(), "w", stderr);
    freopen((d / "out.txt").c_str(), "w", stdout);
    execl(DUSTAGG_BINARY, DUSTAGG_BINARY, "run", (d / "run.toml").c_str(), "-o", (d / "out").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run is stepping (its thermo table exists), then ask it to stop.
  for (int k = 0; k < 2000 && !fs::exists(d / "out" / "thermo.tsv.partial"); ++k) usleep(5000);
  usleep(200000);
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  EXPECT_TRUE(fs::exists(d / "out" / "interrupted.state"));
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  EXPECT_NE(slurp(d / "err.txt").find("stopped by signal 15"), std::string::npos) << slurp(d / "err.txt");
  EXPECT_NE(slurp(d / "err.txt").find("--resume"), std::string::npos) << slurp(d / "err.txt");
  // ... and a last checkpoint at the step it stopped at, which --resume would continue.
  const auto checkpoints = dustagg::checkpoint_files((d / "out").string());
  ASSERT_EQ(checkpoints.size(), 1u);
  const dustagg::RunCheckpoint c = dustagg::parse_checkpoint(slurp(checkpoints[0]), checkpoints[0]);
  EXPECT_EQ(c.stage, "dynamics");
  EXPECT_EQ(c.dynamics_steps, c.state.step);
  EXPECT_EQ(dustagg::read_state_file((d / "out" / "interrupted.state").string()).step, c.state.step);
  // The state continues: a dynamics run from it starts at the step it stopped at.
  write(d / "more.toml", "[particles]\nstate = \"" + (d / "out" / "interrupted.state").string() + "\"\n[dynamics]\nsteps = 10\n");
  ASSERT_EQ(run_cli("run " + (d / "more.toml").string() + " -o " + (d / "more").string(), d).code, 0);
  const auto s = nlohmann::json::parse(slurp(d / "more" / "summary.json"));
  EXPECT_GT(s["steps"].get<int>(), 10);
}

// Unequal monomers from the CLI and from a run config: the header names the distribution,
// the file's radii are the generator's, a run of them resolves its [generate] keys and
// keeps its energy balance; a distribution without its width is refused.
TEST(Cli, GeneratesAndRunsAggregatesWithASizeDistribution) {
  const fs::path d = fresh_dir("size_distribution");
  ASSERT_EQ(run_cli("generate bcca -n 64 --seed 3 --radius-distribution lognormal --radius-sd 0.47 -o " + (d / "a.xyz").string(), d).code, 0);
  const std::string a = slurp(d / "a.xyz");
  EXPECT_NE(a.find("radius_distribution=\"lognormal sd=0.47 bins=32\""), std::string::npos) << a.substr(0, 600);
  const dustagg::ParticleFile f = dustagg::read_extxyz((d / "a.xyz").string());
  dustagg::RadiusDistribution dist;
  dist.kind = "lognormal";
  dist.relative_sd = 0.47;
  std::vector<double> got = f.radius, want = dustagg::draw_radii(dist, 1e-7, 64, 3);
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-15 * want[k]);
  const Result bad = run_cli("generate bcca -n 64 --radius-distribution normal -o " + (d / "b.xyz").string(), d);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("--radius-sd"), std::string::npos) << bad.err;

  write(d / "run.toml", "[generate]\nn = 32\nseed = 4\nradius_distribution = \"normal\"\nradius_relative_sd = 0.3\n"
                        "radius_min_fraction = 0.5\n[compress]\ntarget_filling_factor = 0.1\n[output]\nthermo_every = 100000\n");
  const Result ok = run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string(), d);
  ASSERT_EQ(ok.code, 0) << ok.err;
  const std::string resolved = slurp(d / "out" / "config.toml");
  for (const char* k : {"radius_distribution = \"normal\"", "radius_relative_sd = 0.29999999999999999", "radius_min_fraction = 0.5", "radius_bins = 32"})
    EXPECT_NE(resolved.find(k), std::string::npos) << k;
  const auto s = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
  EXPECT_LT(s["energy_balance_drift"].get<double>(), 0.05);
  write(d / "bad.toml", "[generate]\nn = 32\nradius_distribution = \"lognormal\"\n[compress]\ntarget_filling_factor = 0.1\n");
  const Result r = run_cli("run " + (d / "bad.toml").string() + " -o " + (d / "bad").string(), d);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("radius_relative_sd"), std::string::npos) << r.err;
}

// [particles] order = "spatial" renumbers the file's monomers along a Morton curve, says so in
// the summary, and writes input_order.tsv; the run is the input-order run relabelled (same
// dynamics to rounding: the force sums run in another order).
TEST(Cli, SpatialOrderRenumbersTheInputAndMapsItBack) {
  const fs::path d = fresh_dir("spatial_order");
  const double r = 1e-7;
  const dustagg::Aggregate a = dustagg::generate_bcca(64, r, 2);
  // Reversed, and moving: 0.1 m/s in random directions.
  std::vector<dustagg::Vec3> x(a.x.rbegin(), a.x.rend()), v(x.size()), omega(x.size());
  dustagg::RandomGenerator rng(4, dustagg::RandomStream::TestCluster);
  for (auto& u : v) u = {rng.uniform(-0.06, 0.06), rng.uniform(-0.06, 0.06), rng.uniform(-0.06, 0.06)};
  const double L = 40 * r;
  write(d / "agg.xyz", dustagg::format_extxyz({L, L, L}, x, v, omega, std::vector<double>(x.size(), r)));
  const std::string run = "[integrator]\ndamping_kn = 0.01\n[dynamics]\nsteps = 1000\n[output]\nthermo_every = 500\n";
  write(d / "input.toml", "[particles]\nfile = \"agg.xyz\"\n" + run);
  write(d / "spatial.toml", "[particles]\nfile = \"agg.xyz\"\norder = \"spatial\"\n" + run);
  for (const char* c : {"input", "spatial"}) {
    const Result res = run_cli("run " + (d / (std::string(c) + ".toml")).string() + " -o " + (d / c).string(), d);
    ASSERT_EQ(res.code, 0) << c << ": " << res.err;
  }
  EXPECT_FALSE(fs::exists(d / "input" / "input_order.tsv"));
  const auto summary = nlohmann::json::parse(slurp(d / "spatial" / "summary.json"));
  EXPECT_NE(summary.value("particle_order", std::string()).find("spatial"), std::string::npos);

  // input_order.tsv: a comment, a header, then monomer k and its index in the file.
  std::istringstream table(slurp(d / "spatial" / "input_order.tsv"));
  std::string line;
  std::getline(table, line);
  EXPECT_EQ(line[0], '#');
  std::getline(table, line);
  EXPECT_EQ(line, "monomer\tinput_index");
  std::vector<std::size_t> input_index;
  for (std::size_t k = 0; std::getline(table, line); ++k) {
    std::istringstream row(line);
    std::size_t monomer = 0, index = 0;
    row >> monomer >> index;
    ASSERT_EQ(monomer, k);
    input_index.push_back(index);
  }
  ASSERT_EQ(input_index.size(), x.size());
  std::vector<std::size_t> sorted = input_index;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  EXPECT_FALSE(std::is_sorted(input_index.begin(), input_index.end()));

  // The runs agree monomer by monomer. A monomer moves 2e-9 m (0.02 r) in the run, so a
  // relabelling error shows at that size; rounding in another summation order stays ~1e-6 r below.
  const dustagg::ParticleFile in = dustagg::read_extxyz((d / "input" / "final.xyz").string());
  const dustagg::ParticleFile sp = dustagg::read_extxyz((d / "spatial" / "final.xyz").string());
  ASSERT_EQ(sp.position.size(), x.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    worst = std::max(worst, norm(sp.position[k] - in.position[input_index[k]]));
    EXPECT_EQ(sp.radius[k], in.radius[input_index[k]]);
  }
  std::printf("largest position difference: %.3g r\n", worst / r);
  EXPECT_LT(worst, 1e-6 * r);
  // And the relabelling is not the identity: the input-order run's monomer k is elsewhere.
  double moved = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) moved = std::max(moved, norm(sp.position[k] - in.position[k]));
  EXPECT_GT(moved, r);
}
