// One of the batch's entry points (physics/contact_step_batch.hpp), compiled alone with the
// build's flags so that GCC's vectorisation report for it can be checked
// (check_batch_vectorised.sh): BATCH_ENTRY 1 is the engine's batch in a box, 2 the batch on
// its own states, 3 the rolling-slip batch, 4 and 5 the per-lane ones (unlike monomers) in a
// box and of rolling slips.
#include "dustagg/physics/contact_step_batch.hpp"

namespace dustagg::physics {

void batch_entry_probe(const PairConstants& pc, double damping_coeff, double dt, BondedBatch& b,
                       const ContactStateArrays& states, int n, const Vec3& length, const Vec3& length_rate) {
#if BATCH_ENTRY == 1
  step_bonded_batch_in_box(pc, damping_coeff, dt, b, states, n, length, length_rate);
#elif BATCH_ENTRY == 2
  (void)states, (void)length, (void)length_rate;
  step_bonded_batch(pc, damping_coeff, dt, b, n);
#elif BATCH_ENTRY == 3
  (void)states, (void)length, (void)length_rate;
  step_rolling_slip_batch(pc, damping_coeff, dt, b, n);
#elif BATCH_ENTRY == 4
  (void)pc, (void)damping_coeff;
  step_bonded_batch_in_box_per_lane(dt, b, states, n, length, length_rate);
#elif BATCH_ENTRY == 5
  (void)pc, (void)damping_coeff, (void)states, (void)length, (void)length_rate;
  step_rolling_slip_batch_per_lane(dt, b, n);
#else
#error "BATCH_ENTRY must be 1 to 5"
#endif
}

}  // namespace dustagg::physics
