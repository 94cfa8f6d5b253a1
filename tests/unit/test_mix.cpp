// Two materials in one run ([mix]): the generator's share and radii, the state file's
// material column, the config's rules, and an ice-silicate pair meeting head on through the
// CLI, which sticks below and separates above the speed its mixed pair constants predict.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "dustagg/generate/aggregate.hpp"
#include "dustagg/io/extxyz.hpp"
#include "dustagg/io/state_file.hpp"
#include "dustagg/physics/jkr.hpp"
#include "dustagg/physics/material.hpp"
#include "support/cli.hpp"

namespace fs = std::filesystem;
using namespace dustagg;

namespace {

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::size_t ones(const std::vector<std::uint8_t>& m) { return static_cast<std::size_t>(std::count(m.begin(), m.end(), std::uint8_t{1})); }

}  // namespace

TEST(Mix, TheDrawnShareIsExactAndFollowsTheSeed) {
  EXPECT_EQ(ones(draw_mix(1000, 0.3, 5)), 300u);
  EXPECT_EQ(ones(draw_mix(1000, 0.3004, 5)), 300u);  // rounded to whole monomers
  EXPECT_EQ(ones(draw_mix(7, 1.0, 5)), 7u);
  EXPECT_EQ(draw_mix(1000, 0.3, 5), draw_mix(1000, 0.3, 5));
  EXPECT_NE(draw_mix(1000, 0.3, 5), draw_mix(1000, 0.3, 6));
  // Spread over the monomers, not the first 300: about 30% in each half.
  const auto m = draw_mix(1000, 0.3, 5);
  const auto first_half = static_cast<std::size_t>(std::count(m.begin(), m.begin() + 500, std::uint8_t{1}));
  EXPECT_GT(first_half, 110u);
  EXPECT_LT(first_half, 190u);
}

// A BCCA of two materials of different radii: each monomer has its material's radius, the
// monomers touch at r_i + r_j without overlapping, the aggregate is connected.
TEST(Mix, AGeneratedMixTakesEachMaterialsRadiusAndIsConnected) {
  for (const char* kind : {"bcca", "bpca"}) {
    GenerateConfig g;
    g.kind = kind;
    g.n = 256;
    g.seed = 9;
    g.mix_number_fraction = 0.25;
    g.mix_radius_m = 3e-7;
    const Aggregate a = generate_aggregate(g, 1e-7);
    ASSERT_EQ(a.material.size(), 256u);
    EXPECT_EQ(ones(a.material), 64u);
    for (std::size_t k = 0; k < 256; ++k) EXPECT_EQ(a.radii_m[k], a.material[k] ? 3e-7 : 1e-7) << kind << " " << k;
    EXPECT_EQ(count_overlaps(a.x, a.radii_m, 1e-9), 0u) << kind;
    EXPECT_TRUE(is_connected(a.x, a.radii_m, 1e-9)) << kind;
  }
}

TEST(Mix, AStateOfTwoMaterialsRoundTripsAndOneMaterialKeepsVersion3) {
  SimulationState s;
  s.box_length = s.box_length_rate = {1e-6, 1e-6, 1e-6};
  s.x = s.v = s.omega = s.force = s.torque = {Vec3{}, Vec3{1e-7, 0, 0}, Vec3{0, 2e-7, 0}};
  s.radius = {1e-7, 1e-7, 6e-7};
  EXPECT_EQ(format_state(s).rfind("dustagg-state 3\n", 0), 0u);
  s.material = {0, 1, 1};
  const std::string text = format_state(s);
  EXPECT_EQ(text.rfind("dustagg-state 4\n", 0), 0u);
  EXPECT_EQ(parse_state(text, "mix.state").material, s.material);
  EXPECT_EQ(format_state(parse_state(text, "mix.state")), text);
}

// Ice (0.1 um) and silicate (0.6 um, each monomer its material's radius: the file has no
// radius column) meeting head on without damping, in their centre-of-mass frame. The loop of
// making and breaking a contact loses E_loop = 0.9355 F_c delta_c of the mixed pair, so they
// stick below v_crit = sqrt(2 E_loop/mu) (mu the reduced mass) and separate above it, with
// momentum conserved. At 0.02 t_c (of the fastest pair, ice on ice): the contact forms and
// breaks within a step, an error of order F_c v dt in the loop (docs/physics.md), which at
// 0.1 t_c would be a tenth of the pair's kinetic energy and trip the energy guard.
TEST(Mix, AnIceSilicatePairSticksBelowAndSeparatesAboveItsMixedThreshold) {
  const fs::path d = fixtures::fresh_dir("mix_pair");
  const physics::MaterialInputs ice = physics::ice_preset(), sil = physics::silicate_preset();
  const physics::PairConstants pc = physics::derive_pair_constants(ice, sil);
  const double m0 = physics::monomer_mass(ice), m1 = physics::monomer_mass(sil), mu = m0 * m1 / (m0 + m1);
  const double loop = (physics::jkr::energy_over_Fc_deltac(physics::jkr::kXBreak) -
                       physics::jkr::energy_over_Fc_deltac(physics::jkr::kXTouch)) * pc.F_c * pc.delta_c;
  const double v_crit = std::sqrt(2.0 * loop / mu);
  // The pair's own constants (R reduced, gamma = sqrt(gamma_ice gamma_silicate), E* mixed).
  std::printf("ice-silicate pair: R = %.4g m, F_c = %.4g N, delta_c = %.4g m, v_crit = %.4g m/s\n", pc.R, pc.F_c, pc.delta_c, v_crit);
  const double L = 40 * sil.radius_m, gap = 0.2 * pc.delta_c;
  for (double f : {0.9, 1.1}) {
    const double v = f * v_crit;
    const std::vector<Vec3> x{{-ice.radius_m - gap, 0, 0}, {sil.radius_m, 0, 0}};
    const std::vector<Vec3> vel{{v * m1 / (m0 + m1), 0, 0}, {-v * m0 / (m0 + m1), 0, 0}};
    // A material column and no radius column: written by hand.
    char line[400];
    std::string file = "2\nLattice=\"" + std::to_string(L) + " 0 0 0 " + std::to_string(L) + " 0 0 0 " + std::to_string(L) +
                       "\" Origin=\"" + std::to_string(-L / 2) + " " + std::to_string(-L / 2) + " " + std::to_string(-L / 2) +
                       "\" Properties=species:S:1:pos:R:3:velo:R:3:material:I:1 pbc=\"T T T\"\n";
    for (int k = 0; k < 2; ++k) {
      std::snprintf(line, sizeof line, "%s %.17g 0 0 %.17g 0 0 %d\n", k ? "Si" : "O", x[k].x, vel[k].x, k);
      file += line;
    }
    const std::string name = f < 1 ? "slow" : "fast";
    write(d / (name + ".xyz"), file);
    write(d / (name + ".toml"), "[particles]\nfile = \"" + name + ".xyz\"\n[mix]\npreset = \"silicate\"\n"
                                "[integrator]\ndamping_kn = 0.0\ndt_tc = 0.02\n[dynamics]\nsteps = 100000\n[output]\nthermo_every = 50000\n");
    const fixtures::CliResult r = fixtures::run_cli("run " + (d / (name + ".toml")).string() + " -o " + (d / name).string(), d);
    ASSERT_EQ(r.code, 0) << r.err;
    const SimulationState s = read_state_file((d / name / "final.state").string());
    ASSERT_EQ(s.material, (std::vector<std::uint8_t>{0, 1}));
    EXPECT_EQ(s.radius[1], sil.radius_m);
    EXPECT_EQ(s.contacts.size(), f < 1 ? 1u : 0u) << name;
    // Momentum: zero in the centre-of-mass frame, to rounding of the incoming m v.
    EXPECT_LT(std::abs(m0 * s.v[0].x + m1 * s.v[1].x), 1e-9 * m0 * std::abs(vel[0].x)) << name;
    if (f > 1) {  // the rebound keeps (1/2) mu v^2 - E_loop
      const double expected = v_crit * std::sqrt(f * f - 1.0), out = s.v[1].x - s.v[0].x;
      EXPECT_NEAR(out, expected, 0.05 * expected);
    }
    const auto summary = nlohmann::json::parse(fixtures::slurp(d / name / "summary.json"));
    EXPECT_EQ(summary["mix"]["material"], "silicate");
    EXPECT_EQ(summary["mix"]["monomers"], 1);
    const ParticleFile out = read_extxyz((d / name / "final.xyz").string());
    EXPECT_EQ(out.material, (std::vector<std::uint8_t>{0, 1}));
  }
}

TEST(Mix, BadMixesAreRefusedNamingTheKey) {
  const fs::path d = fixtures::fresh_dir("mix_errors");
  const std::string tail = "[compress]\ntarget_filling_factor = 0.1\n";
  struct Case { std::string config, says; };
  write(d / "agg.xyz", "1\nLattice=\"1e-6 0 0 0 1e-6 0 0 0 1e-6\" Properties=species:S:1:pos:R:3:material:I:1\nO 5e-7 5e-7 5e-7 1\n");
  const std::vector<Case> cases = {
      {"[mix]\nnumber_fraction = 0.5\n[generate]\nn = 32\n" + tail, "[mix] preset"},
      {"[mix]\npreset = \"silicate\"\n[generate]\nn = 32\n" + tail, "number_fraction and mass_fraction"},
      {"[mix]\npreset = \"silicate\"\nnumber_fraction = 0.5\nmass_fraction = 0.5\n[generate]\nn = 32\n" + tail, "exactly one of"},
      {"[mix]\npreset = \"silicate\"\nnumber_fraction = 1.5\n[generate]\nn = 32\n" + tail, "number_fraction"},
      {"[mix]\npreset = \"silicate\"\nnumber_fraction = 0.5\n[particles]\nfile = \"agg.xyz\"\n" + tail, "applies to [generate] only"},
      {"[particles]\nfile = \"agg.xyz\"\n" + tail, "needs a [mix] section"},
      {"[mix]\npreset = \"silicate\"\nradious = 1e-7\n[particles]\nfile = \"agg.xyz\"\n" + tail, "did you mean 'radius'"},
      // (radius tables, here beside the mix's: the same [generate] reader)
      {"[generate]\nn = 32\nradius_distribution = \"table\"\n" + tail, "needs it"},
      {"[generate]\nn = 32\nradius_table = [[1.0, 1]]\n" + tail, "radius_table goes with"},
      {"[generate]\nn = 32\nradius_distribution = \"table\"\nradius_table = [[1.0, 1]]\nradius_relative_sd = 0.2\n" + tail,
       "does not apply"},
      {"[generate]\nn = 32\nradius_distribution = \"table\"\nradius_table = [[1.0, 0], [2.0, 0]]\n" + tail, "weight above 0"},
      {"[generate]\nn = 32\nradius_distribution = \"table\"\nradius_table = [1.0, 2.0]\n" + tail, "pairs"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const fs::path cfg = d / fs::path("c").concat(std::to_string(k)).concat(".toml");
    const fs::path out = d / fs::path("o").concat(std::to_string(k));
    write(cfg, cases[k].config);
    const fixtures::CliResult r = fixtures::run_cli("run " + cfg.string() + " -o " + out.string(), d);
    EXPECT_NE(r.code, 0) << k;
    EXPECT_NE(r.err.find(cases[k].says), std::string::npos) << k << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << k;
  }
}
