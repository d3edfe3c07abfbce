// The usable collective thrust with the moments balanced (issue 16 item 5,
// models/thrust_capacity.hpp) against closed forms for the seed layout (seed 2.3): rotor 1 at
// (x_f, 0), 2-3 at (x_r, -+y_w), 4-5 at (0, -+y_w); rotors 1-3 spin one way (reaction torque
// +C_Q R T about z), 4-5 the other. At zero tilt the balances are
//   pitch  x_f T1 + x_r (T2 + T3) = 0,   roll  T2 + T4 = T3 + T5,
//   yaw    C_Q R (T1 + T2 + T3 - T4 - T5) = 0.
#include <gtest/gtest.h>

#include <array>

#include "h2vtol/models/thrust_capacity.hpp"

namespace h2vtol {
namespace {

constexpr double kTmax = 36.0;

std::array<double, kRotorCount> all(double t) {
  std::array<double, kRotorCount> a{};
  a.fill(t);
  return a;
}

TEST(ThrustCapacity, SeedLayoutYawBalanceCapsAtFourRotors) {
  // x_f = -x_r = 0.6, C_Q = 0.01. Yaw: T1 + T2 + T3 = T4 + T5 <= 2 T_max, so
  // sum T = 2 (T4 + T5) <= 4 T_max; attained by T1 = T_max, T2 = T3 = T_max / 2 (pitch:
  // 0.6 T_max - 0.6 T_max = 0), T4 = T5 = T_max (roll: T2 + T4 = T3 + T5). 4 x 36 = 144 N, so
  // the usable T/W is 4/5 of eq. (82)'s 5 T_max / W.
  const VehicleGeometry g = seed_layout(0.6, -0.6, 0.8, 0.25, 0.01);
  EXPECT_NEAR(max_balanced_thrust_N(g, all(kTmax)), 4.0 * kTmax, 1e-9);
}

TEST(ThrustCapacity, PitchBalanceBindsWithoutReactionTorque) {
  // x_f = 0.3, x_r = -0.6, C_Q = 0 (no yaw row): pitch gives T2 + T3 = T1 / 2, so
  // sum T = 1.5 T1 + T4 + T5 <= 1.5 T_max + 2 T_max = 3.5 T_max (T2 = T3 = T_max / 4 and
  // T4 = T5 = T_max balance the roll): 126 N.
  const VehicleGeometry g = seed_layout(0.3, -0.6, 0.8, 0.25, 0.0);
  EXPECT_NEAR(max_balanced_thrust_N(g, all(kTmax)), 3.5 * kTmax, 1e-9);
}

TEST(ThrustCapacity, PitchAndYawTogether) {
  // As above with C_Q = 0.01: yaw adds T1 + T2 + T3 = 1.5 T1 = T4 + T5 <= 2 T_max, and
  // sum T = 3 T1 <= 3 T_max at T1 = T_max (T4 = T5 = 0.75 T_max <= T_max): 108 N.
  const VehicleGeometry g = seed_layout(0.3, -0.6, 0.8, 0.25, 0.01);
  EXPECT_NEAR(max_balanced_thrust_N(g, all(kTmax)), 3.0 * kTmax, 1e-9);
}

TEST(ThrustCapacity, FailedFrontRotor) {
  // T1 = 0: pitch forces T2 + T3 = 0; with C_Q > 0 the yaw then forces T4 + T5 = 0: nothing
  // balances but zero. Without reaction torque the wing rotors (x = 0, roll-balanced at
  // T4 = T5) give 2 T_max.
  std::array<double, kRotorCount> t = all(kTmax);
  t[0] = 0.0;
  EXPECT_NEAR(max_balanced_thrust_N(seed_layout(0.6, -0.6, 0.8, 0.25, 0.01), t), 0.0, 1e-9);
  EXPECT_NEAR(max_balanced_thrust_N(seed_layout(0.6, -0.6, 0.8, 0.25, 0.0), t), 2.0 * kTmax, 1e-9);
}

}  // namespace
}  // namespace h2vtol
