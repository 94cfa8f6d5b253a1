// `dustagg model`: JSON answers, warnings outside the fitted range, errors on bad input,
// and a law taken from a sweep table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace fs = std::filesystem;

namespace {

using Result = dustagg::fixtures::CliResult;

Result model(const std::string& args) { return dustagg::fixtures::run_cli("model " + args); }

}  // namespace

TEST(ModelCli, Comet67PRadiusRange) {
  const Result r = model("radius --material silicate --surface-energy 0.02 --phi 0.20 --strength 3..200 --p0 6e5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["radius_m"][0].get<double>(), 3.3e-6, 0.05e-6);
  EXPECT_NEAR(j["radius_m"][1].get<double>(), 220e-6, 5e-6);
  EXPECT_TRUE(j["warnings"].empty());
}

TEST(ModelCli, ForwardAndInverseAgree) {
  const auto P = nlohmann::json::parse(model("strength --material ice --phi 0.1 --json").out)["tensile_strength_Pa"].get<double>();
  EXPECT_NEAR(P, 5.655e5 * std::pow(0.1, 1.8), 10.0);
  const auto phi = nlohmann::json::parse(model("phi --material ice --strength " + std::to_string(P) + " --json").out)["phi"].get<double>();
  EXPECT_NEAR(phi, 0.1, 1e-6);
  const auto g = nlohmann::json::parse(model("gamma --material ice --phi 0.1 --strength " + std::to_string(P) + " --json").out)["gamma_J_m2"].get<double>();
  EXPECT_NEAR(g, 0.1, 1e-7);
}

TEST(ModelCli, WarnsOutsideTheFittedRangeAndRejectsNonsense) {
  const Result low = model("strength --material ice --phi 0.003 --json");
  ASSERT_EQ(low.code, 0);
  EXPECT_NE(low.err.find("warning: phi = 0.003 lies outside 0.01-0.5"), std::string::npos) << low.err;
  EXPECT_FALSE(nlohmann::json::parse(low.out)["warnings"].empty());
  for (const char* bad : {"strength --material ice --phi -0.1", "strength --material ice --phi 0", "strength --material ice --phi 0.9",
                          "radius --material ice --phi 0.1 --strength -5", "strength --material ice --radius -1e-7 --phi 0.1",
                          "strength --material ice --phi 0.5..0.1", "strength --material ice --phi abc"}) {
    const Result r = model(bad);
    EXPECT_NE(r.code, 0) << bad;
    EXPECT_NE(r.err.find("error"), std::string::npos) << bad << ": " << r.err;
  }
}

TEST(ModelCli, LawFromASweepTable) {
  const fs::path t = fs::temp_directory_path() / ("dustagg_fit_" + std::to_string(::getpid()) + ".csv");
  dustagg::fixtures::scratch.add(t);
  {
    std::ofstream f(t);
    f << "phi_init,r0_m,gamma_J_m2,n,P_max_mean_Pa,P_max_std_Pa\n";
    for (double phi : {0.05, 0.1, 0.2, 0.3, 0.5})
      f << phi << ",1e-07,0.1,5," << 0.13 * 4.71238898038469e-8 / 1e-14 * std::pow(phi, 1.7) << ",100\n";
  }
  const Result r = model("strength --material ice --phi 0.1 --json --fit " + t.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["C"].get<double>(), 0.13, 1e-6);
  EXPECT_NEAR(j["beta"].get<double>(), 1.7, 1e-6);
  EXPECT_NE(j["law"].get<std::string>().find("fit of 5 points"), std::string::npos);
}

TEST(ModelCli, PhiRangeWritesATable) {
  const Result r = model("strength --material ice --phi 0.01..0.5 --points 5");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "phi,tensile_strength_Pa,compressive_strength_Pa");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 5);
}

// --law dustagg: C from dustagg's calibration at the material's delta_c/r0 (the constants
// are studies/universality/trend.json's); an inversion for r0 or gamma, on which C depends,
// reaches the fixed point where the forward law gives back the strength; it refuses a C of
// the user's beside it, and says when delta_c/r0 lies outside the calibration.
TEST(ModelCli, TheDustaggLawIsTheStudysCalibrationAndInvertsConsistently) {
  std::ifstream f(std::string(DUSTAGG_SOURCE_DIR) + "/studies/universality/trend.json");
  ASSERT_TRUE(f) << "studies/universality/trend.json";
  const auto t = nlohmann::json::parse(f);
  const auto fwd = nlohmann::json::parse(model("strength --material ice --radius 3e-7 --phi 0.2 --law dustagg --json").out);
  const double x = 8.4224802e-3 / std::pow(3.0, 2.0 / 3.0);  // delta_c/r0 of ice at 0.3 um (~r0^(-2/3))
  const double C = t["a"].get<double>() + t["b"].get<double>() * std::log10(x);
  EXPECT_NEAR(fwd["C"].get<double>(), C, 1e-4 * C);
  const double l = std::log10(x);
  EXPECT_NEAR(fwd["C_sigma"].get<double>(),
              std::sqrt(t["var_a"].get<double>() + l * l * t["var_b"].get<double>() + 2 * l * t["cov_ab"].get<double>()), 1e-3 * C);
  EXPECT_TRUE(fwd["warnings"].empty());
  const double P = fwd["tensile_strength_Pa"].get<double>();
  const auto r = nlohmann::json::parse(model("radius --material ice --phi 0.2 --law dustagg --json --strength " + std::to_string(P)).out);
  EXPECT_NEAR(r["radius_m"].get<double>(), 3e-7, 1e-12);
  const auto g = nlohmann::json::parse(model("gamma --material ice --radius 3e-7 --phi 0.2 --law dustagg --json --strength " + std::to_string(P)).out);
  EXPECT_NEAR(g["gamma_J_m2"].get<double>(), 0.1, 1e-7);
  const Result both = model("strength --material ice --phi 0.2 --law dustagg --C 0.1");
  EXPECT_NE(both.code, 0);
  EXPECT_NE(both.err.find("--law dustagg"), std::string::npos) << both.err;
  const auto far = nlohmann::json::parse(model("radius --material silicate --phi 0.2 --strength 3..200 --law dustagg --json").out);
  ASSERT_EQ(far["warnings"].size(), 2u);  // both ends: 67P's radii put delta_c/r0 below the calibration
  EXPECT_NE(far["warnings"][0].get<std::string>().find("extrapolation"), std::string::npos);
}
