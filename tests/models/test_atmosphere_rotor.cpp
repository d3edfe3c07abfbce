// ISA atmosphere and the rotor momentum-theory model (seed section 3, eq. 4-13, 38, 79, 85).
// Every expected value is derived here from the formula in the comment beside it.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "h2vtol/models/atmosphere.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/rotor.hpp"

namespace h2vtol {
namespace {

// ISA constants (ICAO Doc 7488), restated here so the test does not borrow the model's.
constexpr double kT0 = 288.15;       // K
constexpr double kP0 = 101325.0;     // Pa
constexpr double kLapse = 0.0065;    // K/m
constexpr double kR = 287.05287;     // J/(kg K)
constexpr double kG0 = 9.80665;      // m/s^2
// The model writes rho = 1.225 (p / p0) (T0 / T) so that sea level is the seed's 1.225 exactly;
// p0 / (R T0) = 1.2250000181, so rho = p / (R T) holds to 1.225 / 1.2250000181 - 1 = -1.5e-8.
constexpr double kGasLawRel = 2e-8;

using test::kRelTight;
using test::rel;

// ---------------------------------------------------------------------------------------------
// Atmosphere
// ---------------------------------------------------------------------------------------------

TEST(IsaAtmosphere, SeaLevelStandardDay) {
  const Air air = isa_atmosphere(AtmosphereParams{0.0, 0.0});
  EXPECT_DOUBLE_EQ(air.temperature_K, kT0);
  EXPECT_DOUBLE_EQ(air.pressure_Pa, kP0);
  // rho0 = p0 / (R T0) = 101325 / (287.05287 x 288.15) = 1.2250000181 kg/m^3, the seed's
  // 1.225 kg/m^3 (section 1.1.1) to 1e-4 (the model pins it to 1.225 exactly, see below).
  EXPECT_NEAR(air.density_kg_m3, kSeaLevelDensity_kg_m3, 1e-4);
  EXPECT_NEAR(air.density_kg_m3, kP0 / (kR * kT0), kGasLawRel * (kP0 / (kR * kT0)));
}

TEST(IsaAtmosphere, Tropopause11km) {
  const double h = 11000.0;
  const Air air = isa_atmosphere(AtmosphereParams{h, 0.0});
  // T = T0 - L h = 288.15 - 0.0065 x 11000 = 216.65 K
  const double t = kT0 - kLapse * h;
  EXPECT_NEAR(t, 216.65, 1e-12);
  EXPECT_NEAR(air.temperature_K, t, rel(t));
  // p = p0 (T / T0)^(g0 / (R L)) = 101325 x (216.65 / 288.15)^5.2559 = 22632 Pa
  const double p = kP0 * std::pow(t / kT0, kG0 / (kR * kLapse));
  EXPECT_NEAR(air.pressure_Pa, p, rel(p));
  // rho = p / (R T) = 22632 / (287.05287 x 216.65) = 0.36392 kg/m^3 (gas law, to kGasLawRel)
  const double rho = p / (kR * t);
  EXPECT_NEAR(air.density_kg_m3, rho, kGasLawRel * rho);
  // and exactly the model's normalised form rho = 1.225 (p / p0) (T0 / T)
  const double rho_seed = 1.225 * (p / kP0) * (kT0 / t);
  EXPECT_NEAR(air.density_kg_m3, rho_seed, rel(rho_seed));
  // The tabulated ISA values (ICAO Doc 7488: 22632.06 Pa, 0.363918 kg/m^3), to the table's
  // printed digits.
  EXPECT_NEAR(air.pressure_Pa, 22632.06, 0.05);
  EXPECT_NEAR(air.density_kg_m3, 0.363918, 1e-5);
}

TEST(IsaAtmosphere, OffsetChangesTemperatureAndDensityNotPressure) {
  for (const double h : {0.0, 3000.0, 11000.0}) {
    for (const double dt : {-30.0, 15.0, 40.0}) {
      const Air standard = isa_atmosphere(AtmosphereParams{h, 0.0});
      const Air offset = isa_atmosphere(AtmosphereParams{h, dt});
      // T = T0 - L h + dT
      const double t = kT0 - kLapse * h + dt;
      EXPECT_NEAR(offset.temperature_K, t, rel(t)) << "h=" << h << " dT=" << dt;
      // Pressure altitude kept: p does not depend on dT.
      EXPECT_DOUBLE_EQ(offset.pressure_Pa, standard.pressure_Pa) << "h=" << h << " dT=" << dt;
      // rho = p / (R (T_isa + dT)) (gas law, to kGasLawRel), so rho_offset / rho_std =
      // T_isa / (T_isa + dT) exactly
      const double rho = standard.pressure_Pa / (kR * t);
      EXPECT_NEAR(offset.density_kg_m3, rho, kGasLawRel * rho) << "h=" << h << " dT=" << dt;
      EXPECT_NEAR(offset.density_kg_m3 / standard.density_kg_m3,
                  standard.temperature_K / offset.temperature_K, 1e-12);
    }
  }
  // A hot day is thinner air, a cold day denser.
  EXPECT_LT(isa_atmosphere({0.0, 20.0}).density_kg_m3, isa_atmosphere({0.0, 0.0}).density_kg_m3);
  EXPECT_GT(isa_atmosphere({0.0, -20.0}).density_kg_m3, isa_atmosphere({0.0, 0.0}).density_kg_m3);
}

TEST(IsaAtmosphere, DensityDecreasesWithAltitude) {
  double previous = isa_atmosphere({0.0, 0.0}).density_kg_m3;
  for (double h = 500.0; h <= 11000.0; h += 500.0) {
    const double rho = isa_atmosphere({h, 0.0}).density_kg_m3;
    EXPECT_LT(rho, previous) << "h=" << h;
    previous = rho;
  }
}

TEST(IsaAtmosphere, ValidateNamesTheField) {
  EXPECT_NO_THROW(validate(AtmosphereParams{0.0, 0.0}));
  EXPECT_NO_THROW(validate(AtmosphereParams{11000.0, 0.0}));
  try {
    validate(AtmosphereParams{12000.0, 0.0});
    FAIL() << "altitude above the tropopause accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("atmosphere.altitude_m"), std::string::npos) << e.what();
  }
  try {
    validate(AtmosphereParams{0.0, 100.0});
    FAIL() << "ISA offset of 100 K accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("atmosphere.isa_offset_K"), std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Thrust decomposition, eq. (4)-(6)
// ---------------------------------------------------------------------------------------------

TEST(ThrustComponents, HoverTiltZero) {
  // phi = 0: T_x = T sin 0 = 0, T_z = -T cos 0 = -T (all thrust up)
  const ThrustComponents c = thrust_components(40.0, 0.0);
  EXPECT_DOUBLE_EQ(c.x_N, 0.0);
  EXPECT_DOUBLE_EQ(c.z_N, -40.0);
}

TEST(ThrustComponents, CruiseTiltNinety) {
  // phi = pi/2: T_x = T, T_z = -T cos(pi/2) = 0 (cos(pi/2) is 6e-17 in floating point)
  const double t = 40.0;
  const ThrustComponents c = thrust_components(t, kPi / 2.0);
  EXPECT_NEAR(c.x_N, t, rel(t));
  EXPECT_NEAR(c.z_N, 0.0, 1e-14 * t);
}

TEST(ThrustComponents, ThirtyDegrees) {
  // phi = 30 deg: T_x = T / 2, T_z = -T sqrt(3) / 2
  const double t = 40.0;
  const ThrustComponents c = thrust_components(t, kPi / 6.0);
  EXPECT_NEAR(c.x_N, 0.5 * t, rel(t));
  EXPECT_NEAR(c.z_N, -std::sqrt(3.0) / 2.0 * t, rel(t));
  // |T| is kept: T_x^2 + T_z^2 = T^2
  EXPECT_NEAR(std::hypot(c.x_N, c.z_N), t, rel(t));
}

TEST(ThrustComponents, MagnitudeKeptOverTheTiltRange) {
  for (double phi = 0.0; phi <= kPi / 2.0; phi += kPi / 36.0) {
    const ThrustComponents c = thrust_components(25.0, phi);
    EXPECT_NEAR(std::hypot(c.x_N, c.z_N), 25.0, 1e-12) << "phi=" << phi;
    EXPECT_GE(c.x_N, 0.0);
    EXPECT_LE(c.z_N, 0.0);
  }
  // Zero thrust: no components.
  const ThrustComponents zero = thrust_components(0.0, 0.3);
  EXPECT_EQ(zero.x_N, 0.0);
  EXPECT_EQ(zero.z_N, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Momentum theory, eq. (7)-(11), (38), (79), (85)
// ---------------------------------------------------------------------------------------------

constexpr double kRho = 1.225;  // seed 1.1.1

TEST(RotorGeometry, DiskArea) {
  // A = pi R^2 = pi x 0.25^2 = 0.19635 m^2
  EXPECT_NEAR(disk_area_m2(0.25), kPi * 0.0625, rel(kPi * 0.0625));
  EXPECT_EQ(disk_area_m2(0.0), 0.0);
}

TEST(MomentumTheory, HoverInducedVelocityHandValue) {
  const double t = 20.0;
  const double a = kPi * 0.25 * 0.25;
  // eq. (8): v_i = sqrt(T / (2 rho A)) = sqrt(20 / (2 x 1.225 x 0.19635)) = 6.448 m/s
  const double v = std::sqrt(t / (2.0 * kRho * a));
  EXPECT_NEAR(v, 6.448, 1e-3);  // the hand value, to its printed digits
  EXPECT_NEAR(hover_induced_velocity_m_s(t, 0.0, kRho, a), v, rel(v));
}

TEST(MomentumTheory, TiltedInducedVelocityUsesAxialThrust) {
  const double t = 20.0;
  const double a = kPi * 0.25 * 0.25;
  for (const double phi : {0.0, kPi / 6.0, kPi / 4.0, kPi / 3.0}) {
    // eq. (7): v_i = sqrt(T cos(phi) / (2 rho A))
    const double v = std::sqrt(t * std::cos(phi) / (2.0 * kRho * a));
    EXPECT_NEAR(hover_induced_velocity_m_s(t, phi, kRho, a), v, rel(v)) << "phi=" << phi;
  }
  // Singular points: T = 0 gives no induced flow; a fully tilted rotor (phi = pi/2) has no
  // axial thrust, so v_i ~ sqrt(6e-17) ~ 0 (no NaN).
  EXPECT_EQ(hover_induced_velocity_m_s(0.0, 0.0, kRho, a), 0.0);
  const double v90 = hover_induced_velocity_m_s(t, kPi / 2.0, kRho, a);
  EXPECT_TRUE(std::isfinite(v90));
  EXPECT_NEAR(v90, 0.0, 1e-7);
}

TEST(MomentumTheory, IdealPowerIsThrustTimesInducedVelocity) {
  const double a = kPi * 0.3 * 0.3;
  for (const double t : {1.0, 20.0, 150.0}) {
    for (const double phi : {0.0, kPi / 6.0, kPi / 3.0}) {
      // eq. (9): P = T cos(phi) v_i = (T cos(phi))^(3/2) sqrt(1 / (2 rho A))
      const double v = hover_induced_velocity_m_s(t, phi, kRho, a);
      const double p_tv = t * std::cos(phi) * v;
      const double p_closed = std::pow(t * std::cos(phi), 1.5) * std::sqrt(1.0 / (2.0 * kRho * a));
      const double p = ideal_induced_power_W(t, phi, kRho, a);
      EXPECT_NEAR(p, p_tv, rel(p_tv)) << "T=" << t << " phi=" << phi;
      EXPECT_NEAR(p, p_closed, rel(p_closed)) << "T=" << t << " phi=" << phi;
    }
  }
  EXPECT_EQ(ideal_induced_power_W(0.0, 0.0, kRho, a), 0.0);  // T = 0: no power
}

RotorParams seed_rotor() {
  // Seed 13.2.2: five rotors, R = 0.25 m, FM = 0.75, eta_motor = 0.85; eta_prop = 0.75 (13.2.1).
  RotorParams r{};
  r.count = 5;
  r.radius_m = 0.25;
  r.figure_of_merit = 0.75;
  r.motor_efficiency = 0.85;
  r.propulsive_efficiency = 0.75;
  r.max_thrust_N = 36.0;
  return r;
}

TEST(VerticalFlightPower, EqualShareEqualsSeedTotalDiskForm) {
  const RotorParams rotor = seed_rotor();
  const Air air{288.15, 101325.0, kRho};
  const double w = 10.0 * kGravity_m_s2;  // 10 kg aircraft
  const VerticalFlightPower p = vertical_flight_power(rotor, w, 0.0, air);

  // T_i = W / n = 98.1 / 5 = 19.62 N
  const double t_i = w / rotor.count;
  EXPECT_NEAR(p.thrust_per_rotor_N, t_i, rel(t_i));
  // eq. (8): v_i = sqrt(T_i / (2 rho A_i)) = 6.387 m/s
  const double a_i = kPi * rotor.radius_m * rotor.radius_m;
  const double v_i = std::sqrt(t_i / (2.0 * kRho * a_i));
  EXPECT_NEAR(p.induced_velocity_m_s, v_i, rel(v_i));

  // eq. (38) without P_av: sum_i T_i^(3/2) / (eta FM) sqrt(1 / (2 rho A_i))
  double eq38 = 0.0;
  for (int i = 0; i < rotor.count; ++i) {
    eq38 += std::pow(t_i, 1.5) / (rotor.motor_efficiency * rotor.figure_of_merit) *
            std::sqrt(1.0 / (2.0 * kRho * a_i));
  }
  // eq. (85): (m g)^(3/2) / (eta FM) sqrt(1 / (2 rho A_total)), A_total = n pi R^2 = 0.98 m^2
  const double a_total = rotor.count * a_i;
  const double eq85 = std::pow(w, 1.5) / (rotor.motor_efficiency * rotor.figure_of_merit) *
                      std::sqrt(1.0 / (2.0 * kRho * a_total));
  EXPECT_NEAR(eq38, eq85, 1e-12 * eq85);  // equal shares: n (W/n)^(3/2) / sqrt(A) = W^(3/2)/sqrt(nA)
  EXPECT_NEAR(p.electrical_W, eq38, 1e-12 * eq38);
  EXPECT_NEAR(p.electrical_W, eq85, 1e-12 * eq85);
  // The seed's A_total = 5 pi 0.25^2 = 0.98 m^2 (13.2.2), to its printed digits.
  EXPECT_NEAR(a_total, 0.98, 5e-3);
}

TEST(VerticalFlightPower, FigureOfMeritAndMotorEfficiencyChain) {
  const RotorParams rotor = seed_rotor();
  const Air air{288.15, 101325.0, kRho};
  const double w = 12.0 * kGravity_m_s2;
  const VerticalFlightPower p = vertical_flight_power(rotor, w, 0.0, air);
  // Ideal power of the set: n T_i v_i = W v_i (eq. 9 summed, phi = 0)
  const double a_i = kPi * rotor.radius_m * rotor.radius_m;
  const double v_i = std::sqrt(w / rotor.count / (2.0 * kRho * a_i));
  const double ideal = w * v_i;
  EXPECT_NEAR(p.ideal_W, ideal, rel(ideal));
  EXPECT_EQ(p.climb_W, 0.0);
  // eq. (10): P_mech = P_ind / FM
  EXPECT_NEAR(p.shaft_W, ideal / rotor.figure_of_merit, rel(ideal / rotor.figure_of_merit));
  // eq. (11): P_elec = P_mech / eta_motor
  const double elec = ideal / rotor.figure_of_merit / rotor.motor_efficiency;
  EXPECT_NEAR(p.electrical_W, elec, rel(elec));
  // Perfect rotor and motor (FM = eta = 1): electrical = ideal.
  RotorParams perfect = rotor;
  perfect.figure_of_merit = 1.0;
  perfect.motor_efficiency = 1.0;
  const VerticalFlightPower q = vertical_flight_power(perfect, w, 0.0, air);
  EXPECT_NEAR(q.electrical_W, q.ideal_W, rel(q.ideal_W));
  // No thrust: no power (T = 0 singular point).
  const VerticalFlightPower none = vertical_flight_power(rotor, 0.0, 0.0, air);
  EXPECT_EQ(none.electrical_W, 0.0);
  EXPECT_EQ(none.induced_velocity_m_s, 0.0);
}

TEST(VerticalFlightPower, ClimbAddsWeightTimesRateBeforeLosses) {
  const RotorParams rotor = seed_rotor();
  const Air air{288.15, 101325.0, kRho};
  const double w = 10.0 * kGravity_m_s2;
  const double vc = 2.0;  // m/s
  const VerticalFlightPower hover = vertical_flight_power(rotor, w, 0.0, air);
  const VerticalFlightPower climb = vertical_flight_power(rotor, w, vc, air);
  // P_climb = m g V_c = 98.1 x 2 = 196.2 W
  EXPECT_NEAR(climb.climb_W, w * vc, rel(w * vc));
  EXPECT_NEAR(climb.ideal_W, hover.ideal_W, rel(hover.ideal_W));
  // shaft = (P_ind + m g V_c) / FM, electrical = shaft / eta_motor
  const double shaft = (hover.ideal_W + w * vc) / rotor.figure_of_merit;
  EXPECT_NEAR(climb.shaft_W, shaft, rel(shaft));
  const double elec = shaft / rotor.motor_efficiency;
  EXPECT_NEAR(climb.electrical_W, elec, rel(elec));
  // So the climb increment seen at the battery bus is m g V_c / (FM eta_motor).
  const double increment = w * vc / (rotor.figure_of_merit * rotor.motor_efficiency);
  EXPECT_NEAR(climb.electrical_W - hover.electrical_W, increment, 1e-10 * increment);
}

TEST(DiskLoading, Eq79) {
  // DL = T / (pi R^2) = 19.62 / 0.19635 = 99.92 N/m^2
  const double t = 19.62;
  const double dl = t / (kPi * 0.25 * 0.25);
  EXPECT_NEAR(disk_loading_N_m2(t, 0.25), dl, rel(dl));
  EXPECT_NEAR(dl, 99.92, 0.01);
  // Doubling the radius quarters the disk loading.
  EXPECT_NEAR(disk_loading_N_m2(t, 0.5), dl / 4.0, rel(dl / 4.0));
  EXPECT_EQ(disk_loading_N_m2(0.0, 0.25), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Glauert forward-flight induced velocity, eq. (12)-(13)
// ---------------------------------------------------------------------------------------------

TEST(Glauert, EqualsHoverValueAtZeroSpeed) {
  for (const double vh : {0.5, 6.4, 12.0}) {
    // eq. (12) at V = 0: v = v_h sqrt(sqrt(4 v_h^4) / (2 v_h^2)) = v_h
    EXPECT_NEAR(glauert_induced_velocity_m_s(vh, 0.0), vh, rel(vh)) << "v_h=" << vh;
  }
  // v_h = 0 (no thrust): no induced velocity at any speed.
  EXPECT_EQ(glauert_induced_velocity_m_s(0.0, 0.0), 0.0);
  EXPECT_EQ(glauert_induced_velocity_m_s(0.0, 20.0), 0.0);
}

TEST(Glauert, SatisfiesTheQuarticExactly) {
  const double vh = 6.4;
  for (const double v_air : {0.1, 1.0, 3.0, 6.4, 10.0, 20.0, 50.0, 200.0}) {
    const double v = glauert_induced_velocity_m_s(vh, v_air);
    // eq. (12) is the positive root of v^4 + V^2 v^2 = v_h^4
    const double lhs = v * v * v * v + v_air * v_air * v * v;
    EXPECT_NEAR(lhs, std::pow(vh, 4), 1e-12 * std::pow(vh, 4)) << "V=" << v_air;
    // and agrees with the printed form v_h sqrt((-V^2 + sqrt(V^4 + 4 v_h^4)) / (2 v_h^2)) where
    // that form has no cancellation (V of order v_h).
    if (v_air <= 20.0) {
      const double printed =
          vh * std::sqrt((-v_air * v_air + std::sqrt(std::pow(v_air, 4) + 4.0 * std::pow(vh, 4))) /
                         (2.0 * vh * vh));
      EXPECT_NEAR(v, printed, 1e-10 * printed) << "V=" << v_air;
    }
  }
}

TEST(Glauert, TendsToHighSpeedLimit) {
  const double vh = 6.4;
  double previous_error = std::numeric_limits<double>::infinity();
  for (const double v_air : {20.0, 50.0, 100.0, 1e3, 1e4, 1e6}) {
    const double v = glauert_induced_velocity_m_s(vh, v_air);
    // eq. (13): v ~ v_h^2 / V for V >> v_h
    const double limit = vh * vh / v_air;
    EXPECT_NEAR(high_speed_induced_velocity_m_s(vh, v_air), limit, rel(limit));
    const double relative_error = std::abs(v - limit) / limit;
    // From v^4 + V^2 v^2 = v_h^4, v = (v_h^2/V)(1 - v_h^4/(2 V^4) + ...): error ~ x^2/2, x = (v_h/V)^2
    const double x = vh * vh / (v_air * v_air);
    EXPECT_NEAR(relative_error, 0.5 * x * x, 0.5 * x * x * 0.1 + 1e-15) << "V=" << v_air;
    EXPECT_LE(relative_error, previous_error) << "V=" << v_air;
    previous_error = relative_error;
    if (v_air <= 1e3) {
      EXPECT_LT(v, limit);  // the limit over-estimates v (beyond 1e3 m/s, x^2 is below rounding)
    }
  }
  EXPECT_LT(previous_error, 1e-12);
}

TEST(Glauert, MonotoneDecreasingInAirspeed) {
  const double vh = 6.4;
  double previous = glauert_induced_velocity_m_s(vh, 0.0);
  for (double v_air = 0.25; v_air <= 100.0; v_air += 0.25) {
    const double v = glauert_induced_velocity_m_s(vh, v_air);
    EXPECT_LT(v, previous) << "V=" << v_air;
    previous = v;
  }
}

TEST(Glauert, NoNanAtHugeSpeed) {
  const double vh = 6.4;
  for (const double v_air : {1e50, 1e100, 1e200, std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::infinity()}) {
    const double v = glauert_induced_velocity_m_s(vh, v_air);
    EXPECT_TRUE(std::isfinite(v)) << "V=" << v_air;
    EXPECT_GE(v, 0.0) << "V=" << v_air;
    EXPECT_LE(v, vh) << "V=" << v_air;
  }
  // At V = 1e50 V^4 = 1e200 still fits a double: the result is v_h^2 / V to rounding.
  EXPECT_NEAR(glauert_induced_velocity_m_s(vh, 1e50), vh * vh / 1e50, 1e-12 * vh * vh / 1e50);
}

TEST(RotorValidate, NamesTheField) {
  RotorParams r = seed_rotor();
  EXPECT_NO_THROW(validate(r));
  r.radius_m = -0.2;
  try {
    validate(r);
    FAIL() << "negative radius accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rotor.radius_m"), std::string::npos) << e.what();
  }
  r = seed_rotor();
  r.figure_of_merit = 1.2;
  try {
    validate(r);
    FAIL() << "FM above 1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rotor.figure_of_merit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace h2vtol
