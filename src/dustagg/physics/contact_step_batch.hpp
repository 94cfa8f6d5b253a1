// The fast contact step over a batch of bonded contacts at once (SIMD across contacts).
//
// Most steps of most contacts take the same path through step_bonded_contact: not broken,
// the JKR root converged within two Halley steps of the last one, small pointer rotations,
// and no clamp acting. The batch computes that path for every contact of a batch in
// vectorisable loops (no branches: both sides of each choice are computed and one picked),
// from the same inline pieces as step_bonded_contact (contact_step.hpp) in the same order,
// so a contact gets the same bits either way: IEEE arithmetic is the same in a SIMD lane as
// in a scalar register (no FMA contraction, nothing reassociated; -ffp-contract=off).
// A contact whose step leaves that path is marked, and the caller runs step_bonded_contact on
// it instead, from the state it had before the batch. test_contact_step.cpp holds the two equal bit for bit.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dustagg/physics/contact_step.hpp"

namespace dustagg::physics {

// The states of consecutive contacts, one array per component: a batch's own arrays, or the
// engine's contact table in pair order (engine/contact_table.hpp), which the batch then reads
// and writes in place.
struct ContactStateArrays {
  double *n1x, *n1y, *n1z;  // pointer fixed in body 1 (unit)
  double *n2x, *n2y, *n2z;  // pointer fixed in body 2 (unit)
  double *twist, *x_jkr;    // twisting angle [rad], a/a0 at the last evaluation

  ContactState get(std::ptrdiff_t l) const {
    return {{n1x[l], n1y[l], n1z[l]}, {n2x[l], n2y[l], n2z[l]}, twist[l], x_jkr[l]};
  }
  void put(std::ptrdiff_t l, const ContactState& s) const {
    n1x[l] = s.n1.x; n1y[l] = s.n1.y; n1z[l] = s.n1.z;
    n2x[l] = s.n2.x; n2y[l] = s.n2.y; n2z[l] = s.n2.z;
    twist[l] = s.twist_rad; x_jkr[l] = s.x_jkr;
  }
  ContactStateArrays offset(std::ptrdiff_t k) const {
    return {n1x + k, n1y + k, n1z + k, n2x + k, n2y + k, n2z + k, twist + k, x_jkr + k};
  }
};

// Structure of arrays: inputs (geometry, angular velocities, the contact's state before the
// step), then outputs (the state after it, forces, energies), per contact.
struct BondedBatch {
  static constexpr int kCapacity = 64;
  // in: r12 and v12 of the image, or (for the engine's batch, which takes the minimum image
  // itself) x1 - x2 and v1 - v2, which that batch replaces by the image's
  alignas(64) double rx[kCapacity], ry[kCapacity], rz[kCapacity];  // r12 = x1 - x2 (image) [m]
  alignas(64) double vx[kCapacity], vy[kCapacity], vz[kCapacity];  // v12 (image velocity) [m/s]
  alignas(64) double sx[kCapacity], sy[kCapacity], sz[kCapacity];  // out there: the image shift k
  alignas(64) double r1[kCapacity], r2[kCapacity];                 // radii [m]
  alignas(64) double w1x[kCapacity], w1y[kCapacity], w1z[kCapacity];  // omega of 1 [rad/s]
  alignas(64) double w2x[kCapacity], w2y[kCapacity], w2z[kCapacity];  // omega of 2 [rad/s]
  alignas(64) double in_contact[kCapacity];  // 1 for a lane that holds a contact, 0 to skip it
  // in, for the per-lane entry points (unlike monomers: each lane its pair's constants): the
  // constants the common path reads, and the damping coefficient
  alignas(64) double c_R[kCapacity], c_delta_c[kCapacity], c_F_c[kCapacity];
  alignas(64) double c_k_s[kCapacity], c_k_r[kCapacity], c_k_t[kCapacity];
  alignas(64) double c_xi_s_crit[kCapacity], c_xi_r_crit[kCapacity], c_phi_t_crit[kCapacity];
  alignas(64) double c_damping[kCapacity];
  // in and out: the contact state, where step_bonded_batch is not given the table's
  alignas(64) double n1x[kCapacity], n1y[kCapacity], n1z[kCapacity];
  alignas(64) double n2x[kCapacity], n2y[kCapacity], n2z[kCapacity];
  alignas(64) double twist[kCapacity], x_jkr[kCapacity];
  // out
  alignas(64) double fx[kCapacity], fy[kCapacity], fz[kCapacity];        // force on 1 [N]
  alignas(64) double t1x[kCapacity], t1y[kCapacity], t1z[kCapacity];     // torque on 1 [N m]
  alignas(64) double t2x[kCapacity], t2y[kCapacity], t2z[kCapacity];     // torque on 2 [N m]
  alignas(64) double e_normal[kCapacity], e_sliding[kCapacity], e_rolling[kCapacity], e_twisting[kCapacity];  // [J]
  alignas(64) double damping_power[kCapacity];                           // [W]
  alignas(64) double loss_rolling[kCapacity];  // step_rolling_slip_batch only: the slip's loss [J]
  // 0 where the step is done (the lane's state then holds the state after it). Otherwise the
  // outputs of the lane are not meaningful and its state is left as it was before the step,
  // from which the contact restarts: 2 where its one event is a rolling slip
  // (step_rolling_slip_batch does it), 1 otherwise (step_bonded_contact does it, and every lane
  // with in_contact 0 is marked 1).
  alignas(64) double needs_scalar[kCapacity];
  // scratch between the two loops of detail::step_batch_lanes: 1/|r12| [1/m], the JKR
  // root y = sqrt(a/a0), and whether the lane is still on the batch's path (1 or 0)
  alignas(64) double inv_dist[kCapacity], y_root[kCapacity];
  alignas(64) double on_path[kCapacity];

  ContactStateArrays own_states() { return {n1x, n1y, n1z, n2x, n2y, n2z, twist, x_jkr}; }
  void set_constants(int l, const PairConstants& pc, double damping_coeff) {
    c_R[l] = pc.R; c_delta_c[l] = pc.delta_c; c_F_c[l] = pc.F_c;
    c_k_s[l] = pc.k_s; c_k_r[l] = pc.k_r; c_k_t[l] = pc.k_t;
    c_xi_s_crit[l] = pc.xi_s_crit; c_xi_r_crit[l] = pc.xi_r_crit; c_phi_t_crit[l] = pc.phi_t_crit;
    c_damping[l] = damping_coeff;
  }
  // Lane l's constants as a PairConstants (the fields the common path reads; the rest zero).
  PairConstants lane_constants(int l) const {
    PairConstants pc;
    pc.R = c_R[l]; pc.delta_c = c_delta_c[l]; pc.F_c = c_F_c[l];
    pc.k_s = c_k_s[l]; pc.k_r = c_k_r[l]; pc.k_t = c_k_t[l];
    pc.xi_s_crit = c_xi_s_crit[l]; pc.xi_r_crit = c_xi_r_crit[l]; pc.phi_t_crit = c_phi_t_crit[l];
    return pc;
  }
  // Copies lane l of `from` into lane m, its state apart: the geometry and spins (radii
  // included), and for the per-lane batch also the constants.
  void copy_lane_geometry(int m, const BondedBatch& from, int l) {
    rx[m] = from.rx[l]; ry[m] = from.ry[l]; rz[m] = from.rz[l];
    vx[m] = from.vx[l]; vy[m] = from.vy[l]; vz[m] = from.vz[l];
    w1x[m] = from.w1x[l]; w1y[m] = from.w1y[l]; w1z[m] = from.w1z[l];
    w2x[m] = from.w2x[l]; w2y[m] = from.w2y[l]; w2z[m] = from.w2z[l];
    r1[m] = from.r1[l]; r2[m] = from.r2[l];
  }
  void copy_lane_constants(int m, const BondedBatch& from, int l) {
    c_R[m] = from.c_R[l]; c_delta_c[m] = from.c_delta_c[l]; c_F_c[m] = from.c_F_c[l];
    c_k_s[m] = from.c_k_s[l]; c_k_r[m] = from.c_k_r[l]; c_k_t[m] = from.c_k_t[l];
    c_xi_s_crit[m] = from.c_xi_s_crit[l]; c_xi_r_crit[m] = from.c_xi_r_crit[l]; c_phi_t_crit[m] = from.c_phi_t_crit[l];
    c_damping[m] = from.c_damping[l];
  }
  ContactState state(int l) const {
    return {{n1x[l], n1y[l], n1z[l]}, {n2x[l], n2y[l], n2z[l]}, twist[l], x_jkr[l]};
  }
  void set_state(int l, const ContactState& s) { own_states().put(l, s); }
  ContactForces forces(int l) const {
    ContactForces f;
    f.force_on_1 = {fx[l], fy[l], fz[l]};
    f.torque_on_1 = {t1x[l], t1y[l], t1z[l]};
    f.torque_on_2 = {t2x[l], t2y[l], t2z[l]};
    f.energy = {e_normal[l], e_sliding[l], e_rolling[l], e_twisting[l]};
    f.damping_power = damping_power[l];
    return f;
  }
};

namespace detail {

// The batch's loops: without kRollingSlip the common path (no clamp); with it the path of
// contacts whose one event is a rolling slip (which is most of the rest: a relaxing network
// slips in 10% of its contact steps, 90% of them by rolling alone).
// With kMinimumImage the lanes hold x1 - x2 and v1 - v2, and the loop first takes the minimum
// image in a box of `length` whose faces move at `length_rate` (PeriodicBox::minimum_image
// and image_velocity, the same operations without branches), writing the image's r12, v12
// and shift back into the lane. With kPerLane each lane takes its own constants and damping
// coefficient (b.c_*; pair_constants and damping_coeff are not read) and its rolling slip
// moves pointer i by D/r_i (rolling_slip for any pair, without its branch).
template <bool kRollingSlip, bool kMinimumImage, bool kPerLane = false>
inline void step_batch_lanes(const PairConstants& pair_constants, double damping_coeff, double dt, BondedBatch& b,
                             const ContactStateArrays states, int n, const Vec3& length, const Vec3& length_rate) {
  // A copy, which no store to the lanes can alias: else the constants are reloaded in the
  // loops, and a reload that the compiler moves to the end of the second loop's body stops
  // it from vectorising that loop.
  const PairConstants shared_pc = pair_constants;
  // Two loops over the lanes, not one: the distance, the overlap and the JKR root are one
  // chain of two square roots and five divisions (about 150 cycles), longer than the CPU's
  // window of instructions reaches in a loop of the whole step. Alone in the first loop, the
  // chains of neighbouring lanes overlap (the batch about 4% faster on a Zen 3). The
  // operations are the same, and so are the bits.
#pragma GCC ivdep
  for (int l = 0; l < n; ++l) {
    const PairConstants pc = kPerLane ? b.lane_constants(l) : shared_pc;
    // Whether the lane stays on the batch's path; each part below may clear it. Flags are
    // 64-bit integers, the width of a double lane (bools would make the vectoriser pick byte
    // lanes and give up).
    std::int64_t common = static_cast<std::int64_t>(b.in_contact[l] != 0.0);
    if constexpr (kMinimumImage) {
      // Beyond half a box the image is k = nearbyint(d / L) = +-1 for |d| < L: exactly, as
      // d / L then rounds into (1/2, 1] (d > L/2 is at least L/2 + ulp(L/2), and L 2^-54 is
      // less than that ulp). So no division; a lane with |d| >= L is handed back.
      auto image = [&common](double& d, double& dv, double& shift, double length, double rate) {
        const std::int64_t inside = std::abs(d) <= 0.5 * length;
        common &= static_cast<std::int64_t>(std::abs(d) < length);
        const double k = d > 0.0 ? 1.0 : -1.0;
        d = inside ? d : d - k * length;
        shift = inside ? 0.0 : k;
        dv = dv - shift * rate;
      };
      image(b.rx[l], b.vx[l], b.sx[l], length.x, length_rate.x);
      image(b.ry[l], b.vy[l], b.sy[l], length.y, length_rate.y);
      image(b.rz[l], b.vz[l], b.sz[l], length.z, length_rate.z);
    }
    const PairGeometry g{{b.rx[l], b.ry[l], b.rz[l]}, {b.vx[l], b.vy[l], b.vz[l]}, b.r1[l], b.r2[l]};
    const BondedKinematics k = bonded_kinematics(g);
    common &= static_cast<std::int64_t>(!is_broken(pc, k.delta));

    // The JKR root: step_bonded_contact's loop returns after the first or the second Halley
    // step when they converge (and stays in the safe region in between); else the scalar step.
    const double x_jkr = states.x_jkr[l];
    const double d = k.delta / pc.delta_c;
    const double c = d / detail::kCbrt6;
    const double y0 = std::sqrt(x_jkr);
    const double step1 = detail::jkr_halley_step(y0, c);
    const double y1 = y0 - step1;
    const double step2 = detail::jkr_halley_step(y1, c);
    const double y2 = y1 - step2;
    const std::int64_t conv1 = detail::jkr_converged(step1, y1);
    const std::int64_t conv2 = detail::jkr_converged(step2, y2);
    const std::int64_t usable = (d > -0.99) & (x_jkr > detail::kYSafe * detail::kYSafe);  // jkr_guess_usable
    const std::int64_t safe1 = y1 > detail::kYSafe;
    common &= usable & (conv1 | (safe1 & conv2));
    b.y_root[l] = conv1 ? y1 : y2;
    b.inv_dist[l] = k.inv_dist;
    b.on_path[l] = common ? 1.0 : 0.0;
  }

#pragma GCC ivdep
  for (int l = 0; l < n; ++l) {
    const PairConstants pc = kPerLane ? b.lane_constants(l) : shared_pc;
    const double damping_l = kPerLane ? b.c_damping[l] : damping_coeff;
    std::int64_t common = static_cast<std::int64_t>(b.on_path[l] != 0.0);
    const PairGeometry g{{b.rx[l], b.ry[l], b.rz[l]}, {b.vx[l], b.vy[l], b.vz[l]}, b.r1[l], b.r2[l]};
    const Vec3 omega1{b.w1x[l], b.w1y[l], b.w1z[l]}, omega2{b.w2x[l], b.w2y[l], b.w2z[l]};
    const ContactState before = states.get(l);
    ContactState s = before;
    const BondedKinematics k = normal_kinematics(g, b.inv_dist[l]);  // delta is not needed here
    const double y = b.y_root[l];

    // Small rotations and near-unit renormalisations only (the series branches of rotate and
    // inverse_norm_near_unit: no sqrt, no division); other lanes are handed back.
    std::int64_t small = 1;
    advance_pointers(
        k, g.v12, omega1, omega2, dt, s,
        [&small](const Vec3& v, const Vec3& theta) {
          const double a2 = norm2(theta);
          small &= static_cast<std::int64_t>(a2 < kSmallRotationAngle2);
          return rotate_with(v, theta, a2, small_angle_sin_over_a(a2), small_angle_one_minus_cos_over_a2(a2));
        },
        [&small](double q) {
          small &= static_cast<std::int64_t>(std::abs(q - 1.0) < detail::kNearUnit);
          return detail::inverse_norm_series(q);
        });
    common &= small;

    double w_n;
    Vec3 zeta = sliding_displacement(g, s, k.n_c, w_n);
    Vec3 xi = pc.R * (s.n1 + s.n2);
    const double xi2 = norm2(xi);
    common &= static_cast<std::int64_t>(!(norm2(zeta) > pc.xi_s_crit * pc.xi_s_crit));
    const std::int64_t rolls = xi2 > pc.xi_r_crit * pc.xi_r_crit;
    common &= static_cast<std::int64_t>(!(std::abs(s.twist_rad) > pc.phi_t_crit));
    if constexpr (kRollingSlip) {
      // Wada's order as in step_bonded_contact: sliding (none here), rolling, twisting (none).
      common &= rolls;
      if constexpr (kPerLane) {
        // rolling_slip(pc, g, ...) without its branch: D/(2R) for equal radii, D/r_i else.
        const bool equal = g.r1 == g.r2;
        const double xi_len = std::sqrt(xi2);
        const Vec3 D = (1.0 - pc.xi_r_crit / xi_len) * xi;
        const double D2 = norm2(D);
        s.n1 = detail::slipped_pointer(s.n1, D, D2, equal ? 2.0 * pc.R : g.r1);
        s.n2 = detail::slipped_pointer(s.n2, D, D2, equal ? 2.0 * pc.R : g.r2);
        xi = pc.R * (s.n1 + s.n2);
        b.loss_rolling[l] = pc.k_r * pc.xi_r_crit * (xi_len - pc.xi_r_crit);
      } else {
        b.loss_rolling[l] = rolling_slip(pc, xi2, xi, s);
      }
      zeta = sliding_displacement(g, s, k.n_c, w_n);
    }

    ContactForces f;
    bonded_forces(pc, damping_l, g, k, y, w_n, zeta, xi, s, f);

    const std::int64_t done = kRollingSlip ? common : common & (1 - rolls);
    b.needs_scalar[l] = done ? 0.0 : ((!kRollingSlip && common) ? 2.0 : 1.0);
    // Where the step is not done the state stays as it was: the contact restarts from it.
    states.put(l, {{done ? s.n1.x : before.n1.x, done ? s.n1.y : before.n1.y, done ? s.n1.z : before.n1.z},
                   {done ? s.n2.x : before.n2.x, done ? s.n2.y : before.n2.y, done ? s.n2.z : before.n2.z},
                   done ? s.twist_rad : before.twist_rad, done ? s.x_jkr : before.x_jkr});
    b.fx[l] = f.force_on_1.x; b.fy[l] = f.force_on_1.y; b.fz[l] = f.force_on_1.z;
    b.t1x[l] = f.torque_on_1.x; b.t1y[l] = f.torque_on_1.y; b.t1z[l] = f.torque_on_1.z;
    b.t2x[l] = f.torque_on_2.x; b.t2y[l] = f.torque_on_2.y; b.t2z[l] = f.torque_on_2.z;
    b.e_normal[l] = f.energy.normal; b.e_sliding[l] = f.energy.sliding;
    b.e_rolling[l] = f.energy.rolling; b.e_twisting[l] = f.energy.twisting;
    b.damping_power[l] = f.damping_power;
  }
}

}  // namespace detail

// The engine's batch: steps the contacts of lanes 0..n-1 (n <= kCapacity) with in_contact 1,
// all with the pair constants pc, on the common path, their states read from and written to
// `states` (lane l at states[l]); marks the others 2 (a rolling slip alone) or 1. The lanes
// hold x1 - x2 and v1 - v2; the minimum image in the box of `length` moving at `length_rate`
// replaces them (and gives the shift) in every lane.
inline void step_bonded_batch_in_box(const PairConstants& pc, double damping_coeff, double dt, BondedBatch& b,
                                     const ContactStateArrays states, int n, const Vec3& length, const Vec3& length_rate) {
  detail::step_batch_lanes<false, true>(pc, damping_coeff, dt, b, states, n, length, length_rate);
}

// The engine's batch for unlike monomers: as step_bonded_batch_in_box, each lane with its
// own radii (b.r1, b.r2) and constants (b.set_constants).
inline void step_bonded_batch_in_box_per_lane(double dt, BondedBatch& b, const ContactStateArrays states, int n,
                                              const Vec3& length, const Vec3& length_rate) {
  detail::step_batch_lanes<false, true, true>(PairConstants{}, 0.0, dt, b, states, n, length, length_rate);
}

// The rolling-slip batch for unlike monomers (each lane its own radii and constants).
inline void step_rolling_slip_batch_per_lane(double dt, BondedBatch& b, int n) {
  for (int l = 0; l < n; ++l) b.in_contact[l] = 1.0;
  detail::step_batch_lanes<true, false, true>(PairConstants{}, 0.0, dt, b, b.own_states(), n, {}, {});
}

// The same with every lane 0..n-1 a contact, its state in the batch's own arrays.
inline void step_bonded_batch(const PairConstants& pc, double damping_coeff, double dt, BondedBatch& b, int n) {
  for (int l = 0; l < n; ++l) b.in_contact[l] = 1.0;
  detail::step_batch_lanes<false, false>(pc, damping_coeff, dt, b, b.own_states(), n, {}, {});
}

// Steps contacts 0..n-1, each given the state it had before (contacts step_bonded_batch
// marked 2) in the batch's own arrays, through a rolling slip; marks 1 any that turns out to
// need more.
inline void step_rolling_slip_batch(const PairConstants& pc, double damping_coeff, double dt, BondedBatch& b, int n) {
  for (int l = 0; l < n; ++l) b.in_contact[l] = 1.0;
  detail::step_batch_lanes<true, false>(pc, damping_coeff, dt, b, b.own_states(), n, {}, {});
}

}  // namespace dustagg::physics
