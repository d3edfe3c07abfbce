#pragma once
// The 6-DOF analyses of a sized design, as data (engine/report formats them): trim (hover,
// cruise, full tilt, the transition corridor), stability (linearisation, control authority,
// motor out) and the simulated transition.
#include <string>
#include <string_view>
#include <vector>

#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/models/authority.hpp"
#include "h2vtol/models/transition.hpp"
#include "h2vtol/models/trim.hpp"

namespace h2vtol {

const char* trim_status_name(TrimStatus status);

// h2vtol trim: hover (eq. 35-37 and the yaw balance), level cruise (eq. 40-42), full tilt at the
// target airspeed with the elevator, and the corridor (airspeed x tilt grid, least power).
struct TrimAnalysis {
  double mass_kg = 0.0;
  HoverTrim hover{};
  double hover_power_W = 0.0;           // eq. (38) at the hover thrusts, avionics included
  double airspeed_m_s = 0.0;            // the transition's target airspeed
  CruiseTrim cruise{};
  double cruise_lift_coefficient_needed = 0.0;  // L = W (eq. 41): m g / (q S) (eq. 14)
  double max_lift_coefficient = 0.0;
  TransitionTrim full_tilt{};
  std::vector<double> corridor_speeds_m_s;
  std::vector<double> corridor_tilts_rad;
  std::vector<TransitionTrim> corridor;  // [speed][tilt], row-major
  // Hover and full tilt both trim (h2vtol trim exits 4 otherwise).
  bool trimmed() const {
    return hover.status == TrimStatus::trimmed && full_tilt.status == TrimStatus::trimmed;
  }
};
TrimAnalysis analyze_trim(const FlightDesign& design);

// An eigenvalue of a linearisation, 1/s.
struct Mode {
  double re, im;
};
bool all_stable(const std::vector<Mode>& modes);  // no mode with re > 0

struct MotorOutAnalysis {
  HoverTrim trim{};
  ControlAuthority authority{};
  std::vector<Mode> modes;  // when the motor-out hover trims
};

// h2vtol stability: linearisation at the hover trim (eigenvalues, Z_w, M_q, L_p of eq. 73-75),
// control authority (eq. 76-78 and the allocator's limits), motor-out hover trims, and the
// eigenvalues at the full-tilt cruise trim.
struct StabilityAnalysis {
  double mass_kg = 0.0;
  HoverTrim hover{};
  std::vector<Mode> hover_modes;  // sorted by real part; |lambda| < 1e-3 reported as 0
  double Z_w_N_s_m = 0.0;         // eq. (73)
  double M_q_N_m_s = 0.0;         // eq. (74)
  double L_p_N_m_s = 0.0;         // eq. (75)
  ControlAuthority authority{};
  std::vector<MotorOutAnalysis> motor_out;  // rotor 1..5 failed (bounds [0, 0])
  double cruise_airspeed_m_s = 0.0;
  TransitionTrim cruise{};
  std::vector<Mode> cruise_modes;  // when the full-tilt cruise trims
};
StabilityAnalysis analyze_stability(const FlightDesign& design);

// h2vtol simulate: the design's transition; `observer` (may be null) records every
// `record_every` steps.
TransitionResult simulate_design(const FlightDesign& design, TransitionObserver* observer,
                                 int record_every);

}  // namespace h2vtol
