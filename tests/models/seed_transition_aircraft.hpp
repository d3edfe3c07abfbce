#pragma once
// The aircraft the transition tests fly: the seed's layout and wing (13.2.1) with the elevator
// the seed lacks (aircraft_dynamics.hpp), at the seed example's mass by default.
#include <Eigen/Core>

#include "h2vtol/models/aircraft_dynamics.hpp"

namespace h2vtol::testing_aircraft {

inline AircraftDynamicsParams seed_transition_aircraft(double mass_kg = 9.78) {
  constexpr double kPi = 3.14159265358979323846;
  AircraftDynamicsParams p;
  p.body.mass_kg = mass_kg;
  p.body.inertia_kg_m2 = Eigen::Vector3d(1.56, 1.20, 2.44).asDiagonal();
  p.geometry = seed_layout(0.6, -0.4, 0.8, 0.25, 0.01);
  p.aero = {0.8, 2.0, 0.4, 0.0, 2 * kPi / 1.4, 0.025, 0.05, -0.05, -0.5, 0.05};
  p.aero.max_lift_coefficient = 1.4;
  p.aero.elevator_pitch_moment_per_rad = -1.0;
  p.aero.elevator_max_rad = 25.0 * kPi / 180.0;
  p.density_kg_m3 = 1.225;
  p.rotor_disk_area_m2 = kPi * 0.25 * 0.25;
  p.max_thrust_N = 36.0;
  p.figure_of_merit = 0.75;
  p.motor_efficiency = 0.85;
  p.avionics_power_W = 20.0;
  return p;
}

}  // namespace h2vtol::testing_aircraft
