#include "h2vtol/engine/evaluation/analyses.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include "h2vtol/models/constants.hpp"
#include "h2vtol/numerics/linearize.hpp"

namespace h2vtol {
namespace {

std::array<double, kRotorCount> filled(double v) {
  std::array<double, kRotorCount> a{};
  a.fill(v);
  return a;
}

std::vector<Mode> modes_of(const Eigen::Matrix<double, 12, 12>& A) {
  const auto ev = eigenvalues<12>(A);
  std::vector<Mode> m;
  for (int i = 0; i < 12; ++i) m.push_back({ev[i].real(), ev[i].imag()});
  std::sort(m.begin(), m.end(), [](const Mode& a, const Mode& b) {
    return a.re != b.re ? a.re < b.re : a.im < b.im;
  });
  // The neutral modes (position, heading, and in hover the attitude double integrators) are
  // repeated zeros whose Jordan blocks spread the finite-difference round-off (~1e-8) into
  // eigenvalues of ~sqrt(1e-8): anything within 1e-3 1/s of zero is reported as zero.
  for (Mode& x : m) {
    if (std::hypot(x.re, x.im) < 1e-3) x.re = x.im = 0.0;
  }
  return m;
}

Eigen::Matrix<double, 12, 12> hover_jacobian(const AircraftDynamicsParams& m, const HoverTrim& t) {
  const RotorControls c{t.thrust_N, t.tilt_delta_rad, 0.0};
  Eigen::Matrix<double, 5, 1> u0;
  for (int i = 0; i < 5; ++i) u0[i] = t.thrust_N[static_cast<size_t>(i)];
  auto f = [&](const State12& x, const Eigen::Matrix<double, 5, 1>& u) -> State12 {
    RotorControls cc = c;
    for (int i = 0; i < 5; ++i) cc.thrust_N[static_cast<size_t>(i)] = u[i];
    return aircraft_derivative(m, x, cc);
  };
  return linearize<12, 5>(f, State12::Zero(), u0).A;
}

}  // namespace

const char* trim_status_name(TrimStatus s) {
  switch (s) {
    case TrimStatus::trimmed: return "trimmed";
    case TrimStatus::infeasible: return "infeasible";
    case TrimStatus::no_convergence: return "no_convergence";
  }
  return "unknown";
}

TrimAnalysis analyze_trim(const FlightDesign& d) {
  const AircraftDynamicsParams& m = d.model;
  TrimAnalysis t;
  const double mass = m.body.mass_kg;
  t.mass_kg = mass;
  t.hover = trim_hover(m.geometry, mass, filled(0.0), filled(m.max_thrust_N),
                       m.max_differential_tilt_rad);
  t.hover_power_W = m.avionics_power_W;
  for (double x : t.hover.thrust_N) t.hover_power_W += rotor_electrical_power_W(m, x);
  const Air air = study_air(d.sized.study);
  const double v = d.transition.target_airspeed_m_s;
  t.airspeed_m_s = v;
  t.cruise = trim_cruise(d.sized.study.aircraft.wing, mass, v, air);
  t.cruise_lift_coefficient_needed =
      mass * kGravity_m_s2 / (0.5 * air.density_kg_m3 * v * v * m.aero.area_m2);
  t.max_lift_coefficient = m.aero.max_lift_coefficient;
  t.full_tilt = trim_transition(m, v, d.transition.max_tilt_rad);
  for (int k = 0; k <= 8; ++k) t.corridor_speeds_m_s.push_back(v * k / 8.0);
  for (int k = 0; k <= 6; ++k) t.corridor_tilts_rad.push_back(d.transition.max_tilt_rad * k / 6.0);
  t.corridor = transition_corridor(m, t.corridor_speeds_m_s, t.corridor_tilts_rad);
  return t;
}

bool all_stable(const std::vector<Mode>& ms) {
  for (const Mode& x : ms) {
    if (x.re > 0.0) return false;
  }
  return true;
}

StabilityAnalysis analyze_stability(const FlightDesign& d) {
  const AircraftDynamicsParams& m = d.model;
  StabilityAnalysis s;
  const double mass = m.body.mass_kg;
  s.mass_kg = mass;
  const Eigen::Matrix3d& I = m.body.inertia_kg_m2;
  s.hover = trim_hover(m.geometry, mass, filled(0.0), filled(m.max_thrust_N),
                       m.max_differential_tilt_rad);
  const Eigen::Matrix<double, 12, 12> A = hover_jacobian(m, s.hover);
  s.hover_modes = modes_of(A);
  s.Z_w_N_s_m = mass * A(state::w, state::w);     // eq. (73)
  s.M_q_N_m_s = I(1, 1) * A(state::q, state::q);  // eq. (74)
  s.L_p_N_m_s = I(0, 0) * A(state::p, state::p);  // eq. (75)
  s.authority = hover_control_authority(m.geometry, mass, I.diagonal(), filled(0.0),
                                        filled(m.max_thrust_N), m.max_differential_tilt_rad);
  for (int i = 0; i < kRotorCount; ++i) {
    std::array<double, kRotorCount> hi = filled(m.max_thrust_N);
    hi[static_cast<size_t>(i)] = 0.0;
    MotorOutAnalysis mo{trim_hover(m.geometry, mass, filled(0.0), hi, m.max_differential_tilt_rad),
                        {}, {}};
    mo.authority = hover_control_authority(m.geometry, mass, I.diagonal(), filled(0.0), hi,
                                           m.max_differential_tilt_rad);
    if (mo.trim.status == TrimStatus::trimmed) mo.modes = modes_of(hover_jacobian(m, mo.trim));
    s.motor_out.push_back(mo);
  }
  // Cruise: the full-tilt trim at the target airspeed, states and [5 commands, elevator].
  const double v = d.transition.target_airspeed_m_s;
  s.cruise_airspeed_m_s = v;
  s.cruise = trim_transition(m, v, d.transition.max_tilt_rad);
  if (s.cruise.status == TrimStatus::trimmed) {
    const TransitionTrim& cruise = s.cruise;
    State12 x0 = State12::Zero();
    x0[state::u] = v * std::cos(cruise.angle_of_attack_rad);
    x0[state::w] = v * std::sin(cruise.angle_of_attack_rad);
    x0[state::theta] = cruise.angle_of_attack_rad;
    const double phi = d.transition.max_tilt_rad;
    Eigen::Matrix<double, 6, 1> u0;
    for (int i = 0; i < 5; ++i) u0[i] = cruise.command_N[static_cast<size_t>(i)];
    u0[5] = cruise.elevator_rad;
    auto f = [&](const State12& x, const Eigen::Matrix<double, 6, 1>& u) -> State12 {
      RotorControls c{{}, {phi, phi, phi}, u[5]};
      for (int i = 0; i < 5; ++i) c.thrust_N[static_cast<size_t>(i)] = u[i];
      return aircraft_derivative(m, x, c);
    };
    s.cruise_modes = modes_of(linearize<12, 6>(f, x0, u0).A);
  }
  return s;
}

TransitionResult simulate_design(const FlightDesign& d, TransitionObserver* observer,
                                 int record_every) {
  return simulate_transition(d.model, d.transition, observer, std::max(1, record_every));
}

}  // namespace h2vtol
