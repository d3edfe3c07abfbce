#pragma once
// Helpers shared by the tests of every layer (models tests use only these and h2vtol::models).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "h2vtol/models/error.hpp"
#include "h2vtol/models/wing.hpp"

namespace h2vtol::test {

inline constexpr double kRelTight = 1e-12;  // relative tolerance where the math is exact
inline double rel(double expected) { return kRelTight * std::abs(expected); }

// Runs f and expects an InputError whose message names `field`.
template <class F>
void expect_input_error_naming(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one naming " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message '" << e.what() << "' does not name " << field;
  }
}

// Seed 13.2.1's wing: S = 0.8 m^2, b = 2 m, C_D0 = 0.025, K = 0.05, C_L fixed at 0.6;
// C_L,max 1.4 (seed silent), e 0.85 (seed 4.1.2: 0.8-0.9).
inline WingParams seed_wing() {
  WingParams w{};
  w.area_m2 = 0.8;
  w.span_m = 2.0;
  w.zero_lift_drag_coefficient = 0.025;
  w.induced_drag_model = InducedDragModel::given;
  w.induced_drag_factor = 0.05;
  w.oswald_efficiency = 0.85;
  w.max_lift_coefficient = 1.4;
  w.zero_lift_coefficient = 0.0;
  w.lift_coefficient_mode = LiftCoefficientMode::fixed;
  w.cruise_lift_coefficient = 0.6;
  return w;
}

// The analytic P(success) of a design flown with a uniformly distributed stack efficiency
// eta ~ U(eta_lo, eta_hi) and nothing else sampled (the tests of issue 12). The constant-efficiency
// stack's hydrogen flow is P / (eta LHV) (eq. 55-56) at powers that do not depend on eta (the
// mass is the design's), so a flight uses H(eta) = H0 eta0 / eta, H0 the design's mission
// hydrogen at its nominal efficiency eta0, and succeeds (no other criterion depends on eta) when
// the usable hydrogen covers it with the landing reserve: eta >= eta* = eta0 H0 (1 + landing) /
// usable, P = clamp((eta_hi - eta*) / (eta_hi - eta_lo), 0, 1).
inline double uniform_efficiency_p_success(double hydrogen_used_kg, double usable_kg,
                                           double landing_reserve_fraction, double eta0,
                                           double eta_lo, double eta_hi) {
  const double eta_star = eta0 * hydrogen_used_kg * (1.0 + landing_reserve_fraction) / usable_kg;
  return std::clamp((eta_hi - eta_star) / (eta_hi - eta_lo), 0.0, 1.0);
}

}  // namespace h2vtol::test
