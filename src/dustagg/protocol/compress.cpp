#include "dustagg/protocol/compress.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dustagg/generate/aggregate.hpp"
#include "dustagg/measure/window_mean.hpp"

namespace dustagg {

double isotropic_pressure(const Sym3& stress) { return -(stress[0] + stress[1] + stress[2]) / 3.0; }

Placement place_in_spanning_box(std::vector<Vec3>& x, const std::vector<double>& radii_m, double side_rg) {
  const double r_max = *std::max_element(radii_m.begin(), radii_m.end());
  const double rg = radius_of_gyration(x);
  const Vec3 c = center_of_mass(x);
  for (auto& p : x) p -= c;
  const std::vector<Vec3> original = x;
  for (int attempt = 0; attempt < 400; ++attempt) {
    const double side_factor = side_rg * std::pow(1.02, attempt);
    const double L = side_factor * rg;
    PeriodicBox box({L, L, L});
    x = original;
    Vec3 unused;
    for (auto& p : x) box.wrap(p, unused);
    // Overlap check among pairs within 2r (the aggregate's own bonds touch at exactly 2r).
    // (For identical monomers r_i + r_j is 2r exactly: the same test as with one radius.)
    VerletList list(2.0 * r_max, 1e-3 * r_max);
    list.build(x, box);
    bool overlap = false;
    for (const auto& pr : list.pairs()) {
      const double min2 = std::pow((radii_m[pr.i] + radii_m[pr.j]) * (1.0 - 1e-9), 2);
      if (norm2(box.minimum_image(x[pr.i] - x[pr.j]).dr) < min2) { overlap = true; break; }
    }
    if (!overlap) return {box, side_factor, rg};
  }
  throw std::runtime_error("could not place the aggregate in a periodic box without overlaps");
}

double speed_law_filling_factor(const CompressConfig& cfg, double phi) {
  // Plain comparisons (not std::clamp), so that a law without bounds gives phi itself.
  if (cfg.speed_phi_min > 0 && phi < cfg.speed_phi_min) phi = cfg.speed_phi_min;
  if (cfg.speed_phi_max > 0 && phi > cfg.speed_phi_max) phi = cfg.speed_phi_max;
  return phi;
}

double compression_face_speed(const CompressConfig& cfg, double K, double v_break, double phi) {
  double v = std::max(cfg.min_face_speed_m_s, cfg.speed_factor * K * speed_law_filling_factor(cfg, phi));
  if (cfg.max_face_speed_m_s > 0) v = std::min(v, cfg.max_face_speed_m_s);
  if (cfg.max_speed_over_v_break > 0) v = std::min(v, cfg.max_speed_over_v_break * v_break);
  return v;
}

std::string compression_snapshot_file(double phi) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "compressed_phi%g.state", phi);
  return buf;
}

CompressResult run_compression(Simulation& sim, const CompressConfig& cfg,
                               const std::function<void(const CompressWindow&)>& on_window,
                               const std::function<void(double)>& after_step) {
  CompressProgress fresh;
  return run_compression(sim, cfg, on_window, after_step, fresh);
}

CompressResult run_compression(Simulation& sim, const CompressConfig& cfg,
                               const std::function<void(const CompressWindow&)>& on_window,
                               const std::function<void(double)>& after_step, CompressProgress& pr,
                               const SnapshotSink& on_snapshot) {
  using Phase = CompressProgress::Phase;
  const physics::MaterialInputs& m = sim.settings().protocol_material();
  const double K = physics::effective_sound_speed(m, 1.0);  // c_s,eff = K phi
  const double v_break = physics::breaking_speed(m);
  double solid = 0.0;
  for (double r : sim.particles().radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double L_target = std::cbrt(solid / cfg.target_filling_factor);
  if (pr.initial_side_m == 0.0) {
    // A saved state continues from its own box (a compressed state compressed further, or
    // reloaded slowly): the speed law and the target side need a cube.
    const Vec3 side = sim.box().length();
    if (std::abs(side.y - side.x) > 1e-12 * side.x || std::abs(side.z - side.x) > 1e-12 * side.x)
      throw std::invalid_argument("[compress] shrinks a cubic box, but this one is " + std::to_string(side.x) + " x " +
                                  std::to_string(side.y) + " x " + std::to_string(side.z) +
                                  " m (a stretched state?): compress from an aggregate or a compressed state");
    const double phi0 = sim.filling_factor();
    if (phi0 >= cfg.target_filling_factor)
      throw std::invalid_argument("[compress] the starting box already has phi = " + std::to_string(phi0) +
                                  " >= target_filling_factor = " + std::to_string(cfg.target_filling_factor) +
                                  ": use more monomers, a larger initial_box_side_rg, or a higher target");
    if (!cfg.snapshot_filling_factors.empty() && phi0 >= cfg.snapshot_filling_factors.front())
      throw std::invalid_argument("[compress] the starting box already has phi = " + std::to_string(phi0) +
                                  " >= snapshot_filling_factors[0] = " + std::to_string(cfg.snapshot_filling_factors.front()) +
                                  ": every snapshot must lie above the starting filling factor");
    pr.initial_side_m = sim.box().length().x;
  }
  const double dt = sim.dt();
  const std::size_t n = sim.particles().size();
  CompressResult& res = pr.result;
  auto tick = [&](double fraction) {
    if (after_step) after_step(fraction);
  };
  if (pr.phase == Phase::Relax) {
    const double k_n = sim.settings().damping_kn;
    sim.set_damping_kn(cfg.relax_damping_kn);
    sim.set_length_rate({0, 0, 0});
    while (res.relax_steps < cfg.relax_steps) {
      sim.step();
      ++res.relax_steps;
      if (res.relax_steps == cfg.relax_steps) {  // the last relaxing step: leave the phase now,
        sim.set_damping_kn(k_n);                 // so a checkpoint here continues in the shrink
        pr.phase = Phase::Shrink;
      }
      tick(0.0);
    }
    sim.set_damping_kn(k_n);
    pr.phase = Phase::Shrink;
  }
  CompressWindow w;
  WindowMean pressure(cfg.average_steps), pressure_virial(cfg.average_steps);
  pressure.restore(pr.pressure_sum, pr.window_count);
  pressure_virial.restore(pr.pressure_virial_sum, pr.window_count);
  auto save_window = [&] {
    pr.pressure_sum = pressure.sum();
    pr.pressure_virial_sum = pressure_virial.sum();
    pr.window_count = pressure.count();
  };
  auto close_window = [&](bool settling, double face_speed) {
    w.step = sim.step_count();
    w.time_s = sim.time();
    w.box_side_m = sim.box().length().x;
    w.filling_factor = sim.filling_factor();
    w.pressure_Pa = pressure.mean();
    w.pressure_virial_Pa = pressure_virial.mean();
    w.face_speed_m_s = face_speed;
    w.contacts = sim.contact_count();
    w.coordination = 2.0 * static_cast<double>(w.contacts) / static_cast<double>(n);
    w.settling = settling;
    on_window(w);
    pressure.reset();
    pressure_virial.reset();
  };
  auto accumulate = [&] {
    pressure.add(isotropic_pressure(sim.stress()));
    const Sym3& vir = sim.pair_virial();
    pressure_virial.add((vir[0] + vir[1] + vir[2]) / (3.0 * sim.box().volume()));
  };
  // Under the speed law the time spent is proportional to L0^4 - L^4: that is the fraction done.
  const double L0_4 = std::pow(pr.initial_side_m, 4), Lt_4 = std::pow(L_target, 4);
  // The snapshots' box sides, computed as L_target is, so that landing on one is landing on
  // the target of a compression to it.
  std::vector<double> L_snapshot;
  for (double phi : cfg.snapshot_filling_factors) L_snapshot.push_back(std::cbrt(solid / phi));
  if (pr.phase == Phase::Shrink) {
    while (res.compress_steps < cfg.max_steps) {
      const double L = sim.box().length().x;
      if (L <= L_target) break;
      const bool snapshot_pending = pr.snapshots_done < L_snapshot.size();
      const double L_land = snapshot_pending ? L_snapshot[pr.snapshots_done] : L_target;
      pr.face_speed_m_s = compression_face_speed(cfg, K, v_break, sim.filling_factor());
      double rate = -2.0 * pr.face_speed_m_s;
      if (L + rate * dt < L_land) rate = (L_land - L) / dt;  // land on the target exactly
      sim.set_length_rate({rate, rate, rate});
      sim.step();
      ++res.compress_steps;
      if (snapshot_pending && sim.box().length().x <= L_land * (1 + 1e-12)) {
        // What a compression to this filling factor would do from here: stop and settle.
        Simulation settled = sim;
        settled.set_length_rate({0, 0, 0});
        for (std::uint64_t s = 0; s < cfg.settle_steps; ++s) settled.step();
        if (on_snapshot) on_snapshot(settled, cfg.snapshot_filling_factors[pr.snapshots_done]);
        ++pr.snapshots_done;
      }
      accumulate();
      if (pressure.full()) close_window(false, pr.face_speed_m_s);
      save_window();
      tick(0.9 * (L0_4 - std::pow(sim.box().length().x, 4)) / (L0_4 - Lt_4));
    }
    sim.set_length_rate({0, 0, 0});
    if (pressure.count() > 0) close_window(false, pr.face_speed_m_s);
    save_window();
    res.reached_target = sim.box().length().x <= L_target * (1 + 1e-12);
    pr.phase = Phase::Settle;
  }
  if (pr.phase == Phase::Settle) {
    while (res.settle_steps < cfg.settle_steps) {
      sim.step();
      ++res.settle_steps;
      accumulate();
      if (pressure.full()) close_window(true, 0.0);
      save_window();
      tick(0.9 + 0.1 * static_cast<double>(res.settle_steps) / static_cast<double>(cfg.settle_steps));
    }
    if (pressure.count() > 0) close_window(true, 0.0);
    save_window();
    pr.phase = Phase::Done;
  }
  res.filling_factor = sim.filling_factor();
  return res;
}

}  // namespace dustagg
