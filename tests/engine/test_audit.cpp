// The seed audit: its recomputed values checked by hand from the seed's formulas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "h2vtol/engine/evaluation/audit.hpp"

namespace h2vtol {
namespace {

const AuditRow& row(const std::vector<AuditRow>& rows, const std::string& quantity,
                    const std::string& unit = "") {
  auto it = std::find_if(rows.begin(), rows.end(), [&](const AuditRow& r) {
    return r.quantity == quantity && (unit.empty() || r.unit == unit);
  });
  if (it == rows.end()) throw std::runtime_error("no audit row " + quantity);
  return *it;
}

constexpr double g = 9.81;
constexpr double kPiD = 3.14159265358979323846;
// Seed 13.2: 5 rotors of R = 0.25 m, eta_motor 0.85, FM 0.75, P_av 20 W, rho 1.225.
const double kAreaTotal = 5.0 * kPiD * 0.25 * 0.25;  // 0.9817 m^2
double hover_power(double m) {
  // eq. (85): (m g)^(3/2) / (eta_motor FM) sqrt(1 / (2 rho A_total)) + P_av
  return std::pow(m * g, 1.5) / (0.85 * 0.75) * std::sqrt(1.0 / (2.0 * 1.225 * kAreaTotal)) + 20.0;
}
// eq. (87): D = 1/2 rho V^2 S (C_D0 + K C_L^2) = 0.5 1.225 400 0.8 (0.025 + 0.05 0.36) = 8.428 N
const double kDrag = 0.5 * 1.225 * 400.0 * 0.8 * (0.025 + 0.05 * 0.36);
// eq. (88): P_cruise = D V / eta_prop + P_av = 244.75 W (independent of mass: C_L is fixed).
const double kCruisePower = kDrag * 20.0 / 0.75 + 20.0;
// eq. (89): hover 300 s, cruise 50 000 m / 20 m/s = 2500 s.
double energy_Wh(double p_hover) { return p_hover * 300.0 / 3600.0 + kCruisePower * 2500.0 / 3600.0; }
const double kFixed = 5.0 + 1.5 + 0.5 + 0.3 + 2.0;  // eq. (66) without the tank: 9.3 kg

TEST(Audit, IterationOneRecomputedByHand) {
  const auto rows = seed_audit();
  EXPECT_NEAR(row(rows, "initial mass m_total^(0)").recomputed, 21.8, 1e-12);  // eq. 84
  EXPECT_NEAR(row(rows, "total disk area A_total").recomputed, kAreaTotal, 1e-12);
  const double p0 = hover_power(21.8);  // = 3183 W, the seed prints 1450
  EXPECT_NEAR(row(rows, "hover power P_hover at m_total^(0)").recomputed, p0, 1e-9 * p0);
  EXPECT_NEAR(row(rows, "cruise drag D").recomputed, kDrag, 1e-12);
  EXPECT_NEAR(row(rows, "cruise power P_cruise").recomputed, kCruisePower, 1e-9);
  const double e0 = energy_Wh(p0);
  EXPECT_NEAR(row(rows, "mission energy E^(0)").recomputed, e0, 1e-9 * e0);
  // eq. (92): m_H2 = 1.4 E / (0.55 x 33.33 kWh/kg)
  const double h2 = 1.4 * e0 / 1000.0 / (0.55 * 33.33);
  EXPECT_NEAR(row(rows, "hydrogen m_H2^(1)").recomputed, h2, 1e-12);
  EXPECT_NEAR(row(rows, "mass m_total^(1)").recomputed, kFixed + h2 / 0.04, 1e-10);  // eq. 93
}

TEST(Audit, ArithmeticOnThePrintedInputs) {
  const auto rows = seed_audit();
  // eq. (88) does follow from the printed D = 11.8 N: 11.8 x 20 / 0.75 + 20 = 334.67 W.
  EXPECT_NEAR(row(rows, "cruise power P_cruise").from_printed, 11.8 * 20 / 0.75 + 20, 1e-12);
  // eq. (92) follows from the printed E = 0.354 kWh: 0.02704 kg.
  EXPECT_NEAR(row(rows, "hydrogen m_H2^(1)").from_printed, 1.4 * 0.354 / (0.55 * 33.33), 1e-15);
  // 13.3 cruise range on the printed 0.029 kg and 195 W: 196 km, not the printed 109.
  EXPECT_NEAR(row(rows, "cruise range").from_printed, 0.55 * 33.33 * 0.029 * 20 / 0.195 * 3.6,
              1e-9);
}

TEST(Audit, ConvergedSolutionIsTheFixedPointOfTheFormulas) {
  // Iterate m <- 9.3 + 1.4 E(m) / (0.55 LHV) / 0.04 to machine precision, hydrogen on the fuel
  // cell's share of the power (the 2 kW rating is above the hover power near the fixed point).
  double m = 10.0;
  for (int k = 0; k < 200; ++k) {
    const double p_hover = hover_power(m);
    ASSERT_LT(p_hover, 2000.0);
    m = kFixed + 1.4 * energy_Wh(p_hover) / (0.55 * 33330.0) / 0.04;
  }
  const auto rows = seed_audit();
  // The loop stops when a step is below 0.01 kg; the contraction factor here is ~0.02, so the
  // last iterate is within 0.01 x 0.02 / 0.98 of the fixed point; 1e-3 is a safe bound.
  EXPECT_NEAR(row(rows, "takeoff mass m_total").recomputed, m, 1e-3);
  const double h2 = (m - kFixed) * 0.04;
  EXPECT_NEAR(row(rows, "hydrogen m_H2").recomputed, h2, 1e-4);
  EXPECT_NEAR(row(rows, "hover power P_hover").recomputed, hover_power(m), 0.5);
  EXPECT_NEAR(row(rows, "cruise power P_cruise", "W").recomputed, kCruisePower, 1e-9);
  // 13.3: hover time = eta LHV m_H2 / P_hover; cruise range = eta LHV m_H2 V / P_cruise.
  EXPECT_NEAR(row(rows, "hover time", "min").recomputed, 0.55 * 33330 * h2 / hover_power(m) * 60,
              0.05);
  EXPECT_NEAR(row(rows, "cruise range").recomputed, 0.55 * 33330 * h2 / kCruisePower * 72.0, 0.5);
  EXPECT_NEAR(row(rows, "wing loading").recomputed, m * g / 0.8, 0.01);
  const double iterations = row(rows, "iterations to converge").recomputed;
  EXPECT_GE(iterations, 3);  // seed 10.2: typically 3-5
  EXPECT_LE(iterations, 5);
}

TEST(Audit, FlagsExactlyTheRowsBeyondTwoPercent) {
  const auto rows = seed_audit();
  for (const AuditRow& r : rows) {
    EXPECT_NEAR(r.relative_difference, (r.recomputed - r.seed_value) / r.seed_value, 1e-15);
    EXPECT_EQ(r.flagged, std::abs(r.relative_difference) > 0.02) << r.quantity;
    EXPECT_TRUE(std::isfinite(r.recomputed) && std::isfinite(r.from_printed)) << r.quantity;
  }
  EXPECT_FALSE(row(rows, "initial mass m_total^(0)").flagged);
  EXPECT_TRUE(row(rows, "hover power P_hover at m_total^(0)").flagged);  // 1450 vs 3183 W
  EXPECT_TRUE(row(rows, "cruise drag D").flagged);                       // 11.8 vs 8.43 N
}

}  // namespace
}  // namespace h2vtol
