// The stretch measurement: the virial stress of a bonded chain across the moving boundary
// against a hand calculation, window averaging and the maximum on synthetic series.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include <omp.h>

#include "dustagg/physics/contact_law.hpp"
#include "dustagg/protocol/presets.hpp"
#include "dustagg/protocol/stretch.hpp"
#include "support/fixtures.hpp"
#include "support/same_bits.hpp"

using namespace dustagg;

namespace {

// An infinite straight chain along x through the periodic images: M monomers spaced by
// 2r - delta (delta < 0: stretched), every neighbour pair bonded, including M-1 with the
// image of 0 across the x faces.
Simulation stretched_chain(int M, double delta, double vb) {
  const physics::MaterialInputs ice = physics::ice_preset();
  const double r = ice.radius_m;
  const double d = 2 * r - delta;
  SimulationState s;
  s.box_length = {M * d, 10 * r, 10 * r};
  s.box_length_rate = {2 * vb, 0, 0};
  for (int k = 0; k < M; ++k) {
    s.x.push_back({-0.5 * M * d + (k + 0.5) * d, 0, 0});
    s.v.push_back({});
    s.omega.push_back({});
    s.force.push_back({});
    s.torque.push_back({});
    s.radius.push_back(r);
  }
  for (int k = 0; k + 1 < M; ++k)
    s.contacts.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k + 1), physics::new_contact_state({-1, 0, 0})});
  // Across the boundary: 0 (at the -x end) with M-1 (at the +x end); n_c = (x0 - x_{M-1}) is +x via the image.
  s.contacts.insert(s.contacts.begin() + 1, {0u, static_cast<std::uint32_t>(M - 1), physics::new_contact_state({1, 0, 0})});
  Simulation sim(s, fixtures::ice_settings(0.01));
  sim.refresh();  // evaluate the forces of this configuration (no time passes)
  return sim;
}

}  // namespace

// The converged protocol's compression faces never pass 0.25 v_break, v_b never 0.1 v_break.
// For ice at 0.1 um the compression's other rules keep its faces below 0.20 v_break at every
// phi, so that cap changes nothing there, and v_b = 0.1 c_s,eff(phi_init) is held from
// phi_init = 0.248 on; silicate's faces are held from phi = 0.016 and its v_b from phi_init
// = 0.063 on.
TEST(Protocol, TheConvergedFacesStayUnderTheirShareOfTheBreakingSpeed) {
  const ProtocolPreset p = protocol_preset("converged");
  CompressConfig cc = p.compress;
  cc.speed_phi_min = compression_speed_floor(0.01, cc.speed_phi_max);
  for (const physics::MaterialInputs& m : {physics::ice_preset(), physics::silicate_preset()}) {
    const double K = physics::effective_sound_speed(m, 1.0), v_break = physics::breaking_speed(m);
    const double cap = kStaticCompressionSpeedOverVBreak * v_break, cap_b = kStaticStretchSpeedOverVBreak * v_break;
    const bool ice = m.name == "ice";
    for (double phi : {0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.24, 0.25, 0.3, 0.5}) {
      const double law = cc.speed_factor * K * speed_law_filling_factor(cc, phi);
      EXPECT_EQ(compression_face_speed(cc, K, v_break, phi), ice ? law : std::min(law, cap)) << m.name << " phi " << phi;
      const double v_b = stretch_boundary_speed(p.stretch, m, phi);
      const double law_b = kStaticBoundarySpeedFactor * physics::effective_sound_speed(m, phi);
      EXPECT_EQ(v_b, std::min(law_b, cap_b)) << m.name << " phi_init " << phi;
      if (ice && phi < 0.248) {
        EXPECT_EQ(v_b, law_b) << "ice below phi_init 0.248 keeps 0.1 c_s,eff";
      }
      if (ice && phi > 0.249) {
        EXPECT_EQ(v_b, cap_b) << "ice above phi_init 0.249 is held to the cap";
      }
    }
  }
  const physics::MaterialInputs si = physics::silicate_preset();
  EXPECT_EQ(stretch_boundary_speed(p.stretch, si, 0.5), kStaticStretchSpeedOverVBreak * physics::breaking_speed(si));
  EXPECT_LT(stretch_boundary_speed(p.stretch, si, 0.06), kStaticStretchSpeedOverVBreak * physics::breaking_speed(si));
  // A v_b given in m/s is the user's: not capped.
  StretchConfig given = p.stretch;
  given.boundary_speed_factor = 0.0;
  given.boundary_speed_m_s = 1.0;
  EXPECT_EQ(stretch_boundary_speed(given, si, 0.5), 1.0);
}

TEST(Stretch, ChainAcrossTheBoundaryGivesTheHandStress) {
  const physics::PairConstants pc = physics::derive_pair_constants(physics::ice_preset(), physics::ice_preset());
  const double delta = -0.5 * pc.delta_c;
  Simulation sim = stretched_chain(4, delta, 0.0);
  ASSERT_EQ(sim.contact_count(), 4u);
  // Each bond pulls with |F| = -F_JKR(delta) (attractive); the pair virial sums
  // (x_i - x_j) f_x = (-d)(+|F|) over M bonds, -M d |F| = -L_x |F|, so
  // P_x = -(1/V)(-L_x |F|) = |F|/(L_y L_z): tension, positive.
  const double F = -physics::jkr_normal_force(pc, delta);
  ASSERT_GT(F, 0.0);
  const double A = sim.box().length().y * sim.box().length().z;
  EXPECT_NEAR(sim.stress()[0], F / A, 1e-12 * F / A);
  EXPECT_NEAR(sim.stress()[1], 0.0, 1e-12 * F / A);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(norm(sim.particles().force[i]), 0.0, 1e-12 * F);
  // Compressed beyond the equilibrium overlap instead: the sign flips.
  Simulation pushed = stretched_chain(4, 1.5 * pc.delta_0, 0.0);
  EXPECT_LT(pushed.stress()[0], 0.0);
}

TEST(Stretch, MovingBoundaryPullsTheChain) {
  const physics::PairConstants pc = physics::derive_pair_constants(physics::ice_preset(), physics::ice_preset());
  const double vb = 0.05;
  Simulation sim = stretched_chain(4, pc.delta_0, vb);  // at equilibrium, at rest
  // Only the bond across the boundary feels the face motion: the image of monomer 0 moves
  // away at 2 v_b, so its dashpot pulls with c 2 v_b (c = k_n m0/t_c), and
  // P_x = (d c 2 v_b)/V with d the bond length.
  const double c = physics::damping_coefficient(pc, 0.01);
  const double d = 2 * 1e-7 - pc.delta_0;
  EXPECT_NEAR(sim.stress()[0], d * c * 2 * vb / sim.box().volume(), 1e-6 * sim.stress()[0]);
  sim.run(1000);
  ASSERT_EQ(sim.contact_count(), 4u);
  EXPECT_GT(sim.stress()[0], 0.0);
  // The box length follows L_x = L_0 + 2 v_b t.
  EXPECT_NEAR(sim.box().length().x, 4 * d + 2 * vb * sim.time(), 1e-12 * sim.box().length().x);
}

TEST(Stretch, WindowMeansAndTheMaximum) {
  std::vector<double> series;
  for (int k = 0; k < 25; ++k) series.push_back(k);  // 0..24
  const auto full = window_means(series, 10, false);
  ASSERT_EQ(full.size(), 2u);
  EXPECT_DOUBLE_EQ(full[0], 4.5);
  EXPECT_DOUBLE_EQ(full[1], 14.5);
  const auto with_tail = window_means(series, 10, true);
  ASSERT_EQ(with_tail.size(), 3u);
  EXPECT_DOUBLE_EQ(with_tail[2], 22.0);

  StrengthTracker t;
  const double p[] = {1.0, 5.0, 3.0, 7.5, 2.0};
  const double phi[] = {0.1, 0.09, 0.08, 0.07, 0.06};
  for (int k = 0; k < 5; ++k) {
    StretchWindow w;
    w.Px_Pa = p[k];
    w.filling_factor = phi[k];
    t.add(w);
  }
  EXPECT_DOUBLE_EQ(t.max_Pa, 7.5);
  EXPECT_DOUBLE_EQ(t.phi_at_max, 0.07);
  EXPECT_EQ(t.window_at_max, 3u);
}

// The stress's kinetic part is summed per block of 256 monomers in eight interleaved lanes
// (the last N mod 8 monomers of a block in the first), the blocks in order, on two threads each
// thread its own blocks: it is still sum m v_a v_b, here against a long-double sum, for N = 30
// (one block) and 700 (three, with remainders) in jostled clusters, with the same bits on one
// thread and on two.
TEST(Stretch, StressKineticPartIsTheSumOfMassTimesVelocities) {
  struct Case { std::size_t n; std::uint64_t seed; double box_r0; };
  const int threads_before = omp_get_max_threads();
  for (const Case& k : {Case{30, 12, 30.0}, Case{700, 21, 80.0}}) {
    Simulation cluster = fixtures::jostled_cluster(k.n, 2.0, 8e6, 0.01, k.seed, k.box_r0, false);
    SimulationSettings st = cluster.settings();
    st.tuning.min_particles_per_thread = 1;  // two threads even for 30 monomers
    omp_set_num_threads(2);
    Simulation two(cluster.particles(), cluster.box(), st);
    two.run(50);
    const Sym3 s_two = two.stress();
    omp_set_num_threads(1);
    Simulation sim(cluster.particles(), cluster.box(), st);
    sim.run(50);
    omp_set_num_threads(threads_before);
    for (int c = 0; c < 6; ++c) EXPECT_TRUE(fixtures::same_bits(sim.stress()[c], s_two[c])) << k.n << " " << c;
    // The same monomers as a gas on a lattice (no contacts, no virial), where the stress is
    // the kinetic part alone, to the last bit: one thread against two.
    Particles gas = cluster.particles();
    const double spacing = 3.0 * gas.radius[0];
    const auto side = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(k.n))));
    for (std::size_t i = 0; i < gas.size(); ++i)
      gas.x[i] = Vec3{static_cast<double>(i % side), static_cast<double>(i / side % side), static_cast<double>(i / (side * side))} * spacing;
    omp_set_num_threads(2);
    const Simulation gas_two(gas, cluster.box(), st);
    omp_set_num_threads(1);
    const Simulation gas_one(gas, cluster.box(), st);
    omp_set_num_threads(threads_before);
    ASSERT_EQ(gas_one.contact_count(), 0u);
    EXPECT_EQ(gas_one.pair_virial()[0], 0.0);
    for (int c = 0; c < 6; ++c) EXPECT_TRUE(fixtures::same_bits(gas_one.stress()[c], gas_two.stress()[c])) << k.n << " " << c;
    const Particles& p = sim.particles();
    long double kin[6] = {}, scale[6] = {};
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& v = p.v[i];
      const long double m = p.mass[i];
      const long double terms[6] = {m * v.x * v.x, m * v.y * v.y, m * v.z * v.z, m * v.x * v.y, m * v.x * v.z, m * v.y * v.z};
      for (int c = 0; c < 6; ++c) {
        kin[c] += terms[c];
        scale[c] += std::abs(terms[c]);
      }
    }
    const double V = sim.box().volume();
    const Sym3 s = sim.stress();
    for (int c = 0; c < 6; ++c) {
      // The kinetic part back out of the stress: -s V - virial (to a few ulps of both).
      const long double from_stress = -static_cast<long double>(s[c]) * V - sim.pair_virial()[c];
      const long double tolerance = 1e-14L * scale[c] + 1e-15L * std::abs(sim.pair_virial()[c]);
      EXPECT_NEAR(static_cast<double>(from_stress), static_cast<double>(kin[c]), static_cast<double>(tolerance)) << k.n << " " << c;
      if (c < 3) {
        EXPECT_GT(scale[c], 1e6L * tolerance) << k.n << " " << c;  // the check can see a lost term
      }
    }
  }
}

// The kinetic part's order, to the last bit: per block of 256 monomers, eight lanes (lane l
// takes the monomers first + l mod 8, the block's last N mod 8 go to lane 0), the products
// (m v_a) v_b, the lanes added pairwise ((0+1)+(2+3))+((4+5)+(6+7)), the blocks in order. The
// engine loads the lanes in groups of four; this plain loop is the order it must keep. A gas
// of 1003 monomers of two sizes (so two masses) on a lattice, no contacts: the stress is
// -kinetic / V exactly, on one thread and on two.
TEST(Stretch, StressKineticPartAddsInTheDocumentedLaneOrder) {
  const physics::MaterialInputs ice = physics::ice_preset();
  const std::size_t n = 1003, side = 11;
  const double r = ice.radius_m, spacing = 3.0 * 1.3 * r;
  std::mt19937_64 rng(7);
  // A few monomers 1e8 times faster than the rest: a slow one's term added after a fast one's
  // is rounded to the fast one's ulp, before it is not, so a sum in another order comes out
  // different.
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Particles gas;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 at = Vec3{static_cast<double>(i % side), static_cast<double>(i / side % side), static_cast<double>(i / (side * side))} * spacing;
    const double scale = i % 37 == 5 ? 1e8 : 1.0;
    gas.add(at, Vec3{unit(rng), unit(rng), unit(rng)} * scale, {}, i % 3 == 0 ? 1.3 * r : r, ice.density_kg_m3);
  }
  const double L = static_cast<double>(side) * spacing;
  SimulationSettings st;
  st.material = ice;
  st.tuning.min_particles_per_thread = 1;
  std::array<double, 6> kinetic{};
  for (std::size_t first = 0; first < n; first += 256) {
    const std::size_t last = std::min(first + 256, n);
    double lane[6][8] = {};
    for (std::size_t i = first; i < last; ++i) {
      const std::size_t k = i - first, l = k < (last - first) / 8 * 8 ? k % 8 : 0;  // full groups of 8, then lane 0
      const Vec3& v = gas.v[i];
      const double m = gas.mass[i];
      const double terms[6] = {(m * v.x) * v.x, (m * v.y) * v.y, (m * v.z) * v.z, (m * v.x) * v.y, (m * v.x) * v.z, (m * v.y) * v.z};
      for (int c = 0; c < 6; ++c) lane[c][l] += terms[c];
    }
    for (int c = 0; c < 6; ++c) {
      const double* a = lane[c];
      const double block = ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
      kinetic[static_cast<std::size_t>(c)] = first == 0 ? block : kinetic[static_cast<std::size_t>(c)] + block;
    }
  }
  const int threads_before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);  // stress() takes the thread count when it is called
    const Simulation sim(gas, PeriodicBox({L, L, L}), st);
    const Sym3 stress = sim.stress();
    omp_set_num_threads(threads_before);
    ASSERT_EQ(sim.contact_count(), 0u);
    ASSERT_EQ(sim.pair_virial()[0], 0.0);
    for (int c = 0; c < 6; ++c)
      EXPECT_TRUE(fixtures::same_bits(stress[c], -(kinetic[static_cast<std::size_t>(c)] + sim.pair_virial()[c]) / sim.box().volume()))
          << threads << " threads, component " << c;
  }
}

// Before any strand carries a load the stress is the contacts' noise: a small jostled cluster
// in a large box, which spans nothing. Without a floor the stop by a fall from the maximum
// takes the noise's largest window for a peak; the default floor (0.05 pull-off forces over
// the box's section, far above that noise) lets the stretch go on and warns; a floor under the
// noise's maximum changes nothing.
TEST(Stretch, TheStopByAFallWaitsForAMaximumAboveTheFloor) {
  auto stretch = [](double floor_Fc, std::vector<std::string>* warnings) {
    Simulation sim = fixtures::jostled_cluster(8, 0.5, 0.0, 0.01);
    StretchConfig cfg;
    cfg.boundary_speed_m_s = 0.01;
    cfg.average_steps = 4;
    cfg.stop_stress_fraction = 0.5;
    cfg.stop_windows_below = 2;
    cfg.stop_stress_floor_Fc = floor_Fc;
    cfg.max_steps = 3000;
    return run_stretch(sim, cfg, [](const StretchWindow&) {}, [](double) {},
                       [&](const std::string& w) { if (warnings) warnings->push_back(w); });
  };
  const StretchResult free = stretch(0.0, nullptr);
  ASSERT_EQ(free.stop_reason, "stress stayed below stop_stress_fraction * maximum");
  ASSERT_GT(free.tensile_strength_Pa, 0.0);
  const Simulation probe = fixtures::jostled_cluster(8, 0.5, 0.0, 0.01);
  const double Fc_per_section = probe.base_constants().F_c / (probe.box().length().y * probe.box().length().z);
  const double peak_Fc = free.tensile_strength_Pa / Fc_per_section;
  ASSERT_LT(peak_Fc, 0.05) << "the cluster's stress is noise, under the default floor";

  const StretchResult under = stretch(0.5 * peak_Fc, nullptr);
  EXPECT_EQ(under.stop_reason, free.stop_reason);
  EXPECT_EQ(under.steps, free.steps);
  EXPECT_EQ(under.tensile_strength_Pa, free.tensile_strength_Pa);
  EXPECT_NEAR(under.stress_floor_Pa, 0.5 * peak_Fc * Fc_per_section, 1e-12 * under.stress_floor_Pa);

  std::vector<std::string> warnings;
  const StretchResult floored = stretch(StretchConfig{}.stop_stress_floor_Fc, &warnings);
  EXPECT_EQ(floored.stop_reason, "max_steps");
  EXPECT_GT(floored.steps, free.steps);
  EXPECT_GE(floored.tensile_strength_Pa, free.tensile_strength_Pa);  // the same steps up to the old stop
  EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(),
                          [](const std::string& w) { return w.find("no strand of contacts carried a load") != std::string::npos; }));
}

// The same cluster stretched on to its stop: where an extension is configured, a stretch that
// reaches stop_phi_fraction phi_init with its maximum still under the floor goes on, as one
// whose stress is still rising, down to extend_phi_fraction phi_init; without the floor it
// stops at stop_phi_fraction, its maximum long past.
TEST(Stretch, AStretchThatTookNoLoadByItsStopGoesOnToTheExtension) {
  auto stretch = [](double floor_Fc) {
    Simulation sim = fixtures::jostled_cluster(8, 0.5, 0.0, 0.01);
    StretchConfig cfg;
    cfg.boundary_speed_m_s = 20.0;  // the cluster spans nothing: the faces pull no contact
    cfg.average_steps = 20;
    cfg.stop_phi_fraction = 0.9;
    cfg.extend_phi_fraction = 0.8;
    cfg.stop_stress_fraction = 0.0;
    cfg.stop_windows_below = 3;
    cfg.stop_stress_floor_Fc = floor_Fc;
    return run_stretch(sim, cfg, [](const StretchWindow&) {}, [](double) {}, [](const std::string&) {});
  };
  const StretchResult free = stretch(0.0);
  EXPECT_EQ(free.stop_reason, "phi fell to stop_phi_fraction * phi_init with the maximum stop_windows_below windows back");
  EXPECT_GT(free.phi_final, 0.85 * free.phi_init);
  const StretchResult floored = stretch(StretchConfig{}.stop_stress_floor_Fc);
  EXPECT_EQ(floored.stop_reason, "phi fell to extend_phi_fraction * phi_init");
  EXPECT_LE(floored.phi_final, 0.8 * floored.phi_init);
  EXPECT_LT(floored.tensile_strength_Pa, floored.stress_floor_Pa);
}
