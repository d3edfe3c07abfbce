#include "h2vtol/engine/flight.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "h2vtol/engine/h5file.hpp"
#include "h2vtol/engine/json.hpp"
#include "h2vtol/models/authority.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/linearize.hpp"
#include "h2vtol/models/mass.hpp"
#include "h2vtol/models/trim.hpp"
#include "h2vtol/models/wing.hpp"

namespace h2vtol {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const char* trim_status_name(TrimStatus s) {
  switch (s) {
    case TrimStatus::trimmed: return "trimmed";
    case TrimStatus::infeasible: return "infeasible";
    case TrimStatus::no_convergence: return "no_convergence";
  }
  return "unknown";
}

std::array<double, kRotorCount> filled(double v) {
  std::array<double, kRotorCount> a{};
  a.fill(v);
  return a;
}

}  // namespace

AircraftDynamicsParams flight_model(const ModelParams& p, double mass_kg) {
  if (p.aircraft.rotor.count != kRotorCount) {
    throw InputError("rotor.count = " + std::to_string(p.aircraft.rotor.count) +
                     ": the 6-DOF model has the seed's five rotors (rotor.count = 5)");
  }
  const FlightStudyParams& f = p.flight;
  AircraftDynamicsParams m;
  m.body.mass_kg = mass_kg;
  m.body.inertia_kg_m2 = diagonal_inertia_tensor(mass_kg, p.aircraft.inertia) * f.inertia_scale;  // eq. (2)
  m.geometry = seed_layout(f.front_rotor_x_m, f.rear_rotor_x_m, f.wing_rotor_y_m,
                           p.aircraft.rotor.radius_m, f.torque_coefficient);
  for (RotorGeometry& r : m.geometry.rotors) {
    r.position_m -= Eigen::Vector3d(f.cg_offset_x_m, f.cg_offset_y_m, 0.0);  // r_i from the CG
  }
  const WingParams& w = p.aircraft.wing;
  m.aero = {w.area_m2,
            w.span_m,
            f.mean_chord_m > 0.0 ? f.mean_chord_m : w.area_m2 / w.span_m,
            w.zero_lift_coefficient,
            lift_curve_slope_per_rad(aspect_ratio(w.span_m, w.area_m2)),  // eq. (15)
            w.zero_lift_drag_coefficient,
            induced_drag_factor(w),  // eq. (17)
            f.roll_moment_beta,
            f.pitch_moment_alpha,
            f.yaw_moment_beta};
  m.aero.max_lift_coefficient = w.max_lift_coefficient;
  m.aero.pitch_moment_zero = f.pitch_moment_zero;
  m.aero.elevator_pitch_moment_per_rad = f.elevator_pitch_moment_per_rad;
  m.aero.elevator_max_rad = f.elevator_pitch_moment_per_rad != 0.0 ? f.elevator_max_deg * kDeg : 0.0;
  m.aero.roll_damping = f.roll_damping;
  m.aero.pitch_damping = f.pitch_damping;
  m.aero.yaw_damping = f.yaw_damping;
  m.density_kg_m3 = study_air(p).density_kg_m3;
  m.rotor_disk_area_m2 = 3.14159265358979323846 * p.aircraft.rotor.radius_m * p.aircraft.rotor.radius_m;
  m.max_thrust_N = p.aircraft.rotor.max_thrust_N;
  m.figure_of_merit = p.aircraft.rotor.figure_of_merit;
  m.motor_efficiency = p.aircraft.rotor.motor_efficiency;
  m.avionics_power_W = p.aircraft.avionics_power_W;
  return m;
}

TransitionParams transition_params(const ModelParams& p, uint64_t turbulence_seed) {
  const FlightStudyParams& f = p.flight;
  TransitionParams t;
  t.schedule = f.schedule == TiltScheduleChoice::linear ? TiltSchedule::linear : TiltSchedule::smoothstep;
  t.duration_s = f.duration_s;
  t.max_tilt_rad = f.max_tilt_deg * kDeg;
  t.target_airspeed_m_s = f.target_airspeed_m_s > 0.0 ? f.target_airspeed_m_s : p.mission.cruise_speed_m_s;
  t.step_s = f.step_s;
  t.max_time_s = f.max_time_s;
  t.altitude_m = f.altitude_m;
  t.speed_tolerance = f.speed_tolerance;
  t.hold_s = f.hold_s;
  t.max_altitude_loss_m = f.max_altitude_loss_m;
  t.max_pitch_rad = f.max_pitch_deg * kDeg;
  t.max_saturation_time_s = f.max_saturation_time_s;
  // The aircraft heads north: a wind from the relative bearing b comes from heading b.
  t.wind = steady_wind_from(f.wind_speed_m_s, f.wind_from_deg * kDeg);
  t.gust.amplitude_m_s = f.gust_amplitude_m_s;
  t.gust.start_s = f.gust_start_s;
  t.gust.duration_s = f.gust_duration_s;
  t.gust.direction_ned = f.gust_axis == GustAxis::vertical       ? Eigen::Vector3d(0, 0, -1)  // up
                         : f.gust_axis == GustAxis::longitudinal ? Eigen::Vector3d(-1, 0, 0)  // head-on
                                                                 : Eigen::Vector3d(0, 1, 0);  // from the left
  t.turbulence = f.turbulence_wind_at_20ft_m_s > 0.0;
  if (t.turbulence) t.dryden = dryden_low_altitude(f.altitude_m, f.turbulence_wind_at_20ft_m_s);
  t.turbulence_seed = turbulence_seed;
  t.gains.control_rate_Hz = f.control_rate_Hz;
  validate(t);
  return t;
}

SizedDesign size_with_simulated_transition(const Study& study, TransitionResult* last, int* passes) {
  Study s = study;
  s.flight.transition_model = TransitionModel::hover_power;
  SizedDesign d = size_study(s);
  TransitionResult tr;
  int n = 0;
  for (; n < 10 && d.result.status == SizingStatus::converged; ++n) {
    const AircraftDynamicsParams model = flight_model(s, d.result.masses.total_kg);
    tr = simulate_transition(model, transition_params(s, static_cast<uint64_t>(s.run.seed)));
    const double t = tr.time_to_cruise_s;  // >= transition.duration_s > 0
    s.mission.climb_transition_s = t;
    // E / t > 0 (hover power at least); the floor only keeps it from reading as "not set" (0).
    s.mission.transition_power_W = std::max(tr.energy_J / t, 1e-6);
    s.mission.climb_rate_m_s = 0.0;
    const double before = d.result.masses.total_kg;
    d = size_study(s);
    if (std::abs(d.result.masses.total_kg - before) < s.sizing.tolerance_kg) {
      ++n;
      break;
    }
  }
  d.study.flight.transition_model = TransitionModel::simulated;
  if (last) *last = tr;
  if (passes) *passes = n;
  return d;
}

FlightDesign size_for_flight(const Study& study) {
  FlightDesign fd;
  if (study.flight.transition_model == TransitionModel::simulated) {
    fd.sized = size_with_simulated_transition(study, &fd.transition_result, &fd.transition_passes);
    fd.transition_simulated = true;
  } else {
    fd.sized = size_study(study);
  }
  if (fd.sized.result.status != SizingStatus::converged) {
    throw DesignNotSized(study.source_path + ": the design does not size (status " +
                     std::string(sizing_status_name(fd.sized.result.status)) +
                     "); `h2vtol size` shows why");
  }
  fd.model = flight_model(fd.sized.study, fd.sized.result.masses.total_kg);
  fd.transition = transition_params(fd.sized.study, static_cast<uint64_t>(study.run.seed));
  return fd;
}

// ---- trim ----------------------------------------------------------------------------------

std::string trim_report(const FlightDesign& d, bool json, int* exit_code) {
  const AircraftDynamicsParams& m = d.model;
  const double mass = m.body.mass_kg;
  const HoverTrim hover = trim_hover(m.geometry, mass, filled(0.0), filled(m.max_thrust_N));
  double hover_power = m.avionics_power_W;
  for (double t : hover.thrust_N) hover_power += rotor_electrical_power_W(m, t);
  const Air air = study_air(d.sized.study);
  const double v = d.transition.target_airspeed_m_s;
  const CruiseTrim cruise = trim_cruise(d.sized.study.aircraft.wing, mass, v, air);
  const TransitionTrim full = trim_transition(m, v, d.transition.max_tilt_rad);
  std::vector<double> speeds, tilts;
  for (int k = 0; k <= 8; ++k) speeds.push_back(v * k / 8.0);
  for (int k = 0; k <= 6; ++k) tilts.push_back(d.transition.max_tilt_rad * k / 6.0);
  const std::vector<TransitionTrim> grid = transition_corridor(m, speeds, tilts);
  *exit_code = hover.status == TrimStatus::trimmed && full.status == TrimStatus::trimmed ? 0 : 4;

  if (json) {
    JsonWriter j;
    j.begin_object();
    j.field("study", d.sized.study.name);
    j.field("mass_kg", mass);
    j.key("hover").begin_object();
    j.field("status", trim_status_name(hover.status));
    j.key("thrust_N").begin_array();
    for (double t : hover.thrust_N) j.value(t);
    j.end_array();
    j.field("residual_norm", hover.residual_norm);
    j.field("power_W", hover_power);
    j.end_object();
    j.key("cruise").begin_object();
    j.field("status", trim_status_name(cruise.status));
    j.field("airspeed_m_s", v);
    j.field("lift_coefficient_needed",
            mass * kGravity_m_s2 / (0.5 * air.density_kg_m3 * v * v * m.aero.area_m2));
    j.field("angle_of_attack_deg", cruise.angle_of_attack_rad / kDeg);
    j.field("thrust_N", cruise.thrust_N);
    j.field("lift_N", cruise.lift_N);
    j.field("drag_N", cruise.drag_N);
    j.field("lift_coefficient", cruise.lift_coefficient);
    j.end_object();
    auto trim_json = [&](const TransitionTrim& t) {
      j.begin_object();
      j.field("status", trim_status_name(t.status));
      j.field("airspeed_m_s", t.airspeed_m_s);
      j.field("tilt_deg", t.tilt_rad / kDeg);
      j.field("angle_of_attack_deg", t.angle_of_attack_rad / kDeg);
      j.field("elevator_deg", t.elevator_rad / kDeg);
      j.key("thrust_N").begin_array();
      for (double x : t.thrust_N) j.value(x);
      j.end_array();
      j.field("power_W", t.power_W);
      j.field("residual_norm", t.residual_norm);
      j.end_object();
    };
    j.key("full_tilt");
    trim_json(full);
    j.key("corridor").begin_array();
    for (const TransitionTrim& t : grid) trim_json(t);
    j.end_array();
    j.end_object();
    return j.str() + "\n";
  }
  std::string o;
  o += "h2vtol trim: " + d.sized.study.name + " at " + format_printf("%.3f", mass) + " kg\n\n";
  o += "hover (eq. 35-37, yaw balance): " + std::string(trim_status_name(hover.status)) + "\n  thrusts";
  for (double t : hover.thrust_N) o += format_printf(" %.2f", t);
  o += " N, residual " + format_printf("%.2e", hover.residual_norm) + ", power " + format_printf("%.0f", hover_power) + " W\n";
  o += "cruise (eq. 40-42) at " + format_printf("%.1f", v) + " m/s: " + trim_status_name(cruise.status);
  if (cruise.status == TrimStatus::trimmed) {
    o += "\n  alpha " + format_printf("%.2f", cruise.angle_of_attack_rad / kDeg) + " deg, T " + format_printf("%.2f", cruise.thrust_N) +
         " N, L " + format_printf("%.1f", cruise.lift_N) + " N, D " + format_printf("%.2f", cruise.drag_N) + " N, C_L " +
         format_printf("%.3f", cruise.lift_coefficient) + "\n";
  } else {
    // L = W (eq. 41) needs C_L = m g / (q S) (eq. 14).
    const double cl_needed = mass * kGravity_m_s2 / (0.5 * air.density_kg_m3 * v * v * m.aero.area_m2);
    o += "\n  level flight needs C_L = " + format_printf("%.3f", cl_needed) + " (C_L,max " +
         format_printf("%.3f", m.aero.max_lift_coefficient) + ")\n";
  }
  o += "full tilt with moments and the elevator: " + std::string(trim_status_name(full.status)) +
       "\n  alpha " + format_printf("%.2f", full.angle_of_attack_rad / kDeg) + " deg, elevator " +
       format_printf("%.2f", full.elevator_rad / kDeg) + " deg, thrusts";
  for (double t : full.thrust_N) o += format_printf(" %.2f", t);
  o += " N, power " + format_printf("%.0f", full.power_W) + " W\n\n";
  o += "transition corridor: electrical power (W) of the least-power trim; -- none\n  V \\ tilt";
  for (double phi : tilts) o += format_printf(" %7.0f", phi / kDeg);
  o += "\n";
  for (size_t a = 0; a < speeds.size(); ++a) {
    o += format_printf("  %7.1f", speeds[a]);
    for (size_t b = 0; b < tilts.size(); ++b) {
      const TransitionTrim& t = grid[a * tilts.size() + b];
      o += t.status == TrimStatus::trimmed ? format_printf(" %7.0f", t.power_W) : std::string("      --");
    }
    o += "\n";
  }
  return o;
}

// ---- stability -----------------------------------------------------------------------------

namespace {

struct Mode {
  double re, im;
};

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
  const RotorControls c{t.thrust_N, {0.0, 0.0, 0.0}, 0.0};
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

std::string stability_report(const FlightDesign& d, bool json) {
  const AircraftDynamicsParams& m = d.model;
  const double mass = m.body.mass_kg;
  const Eigen::Matrix3d& I = m.body.inertia_kg_m2;
  const HoverTrim hover = trim_hover(m.geometry, mass, filled(0.0), filled(m.max_thrust_N));
  const Eigen::Matrix<double, 12, 12> A = hover_jacobian(m, hover);
  const std::vector<Mode> hover_modes = modes_of(A);
  const double Z_w = mass * A(state::w, state::w);     // eq. (73)
  const double M_q = I(1, 1) * A(state::q, state::q);  // eq. (74)
  const double L_p = I(0, 0) * A(state::p, state::p);  // eq. (75)
  const ControlAuthority auth = hover_control_authority(m.geometry, mass, I.diagonal(), filled(0.0),
                                                        filled(m.max_thrust_N));
  struct MotorOut {
    HoverTrim trim;
    ControlAuthority authority;
    std::vector<Mode> modes;
  };
  std::vector<MotorOut> out;
  for (int i = 0; i < kRotorCount; ++i) {
    std::array<double, kRotorCount> hi = filled(m.max_thrust_N);
    hi[static_cast<size_t>(i)] = 0.0;
    MotorOut mo{trim_hover(m.geometry, mass, filled(0.0), hi), {}, {}};
    mo.authority = hover_control_authority(m.geometry, mass, I.diagonal(), filled(0.0), hi);
    if (mo.trim.status == TrimStatus::trimmed) mo.modes = modes_of(hover_jacobian(m, mo.trim));
    out.push_back(mo);
  }
  // Cruise: the full-tilt trim at the target airspeed, states and [5 commands, elevator].
  const double v = d.transition.target_airspeed_m_s;
  const TransitionTrim cruise = trim_transition(m, v, d.transition.max_tilt_rad);
  std::vector<Mode> cruise_modes;
  if (cruise.status == TrimStatus::trimmed) {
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
    cruise_modes = modes_of(linearize<12, 6>(f, x0, u0).A);
  }

  auto stable = [](const std::vector<Mode>& ms) {
    for (const Mode& x : ms) {
      if (x.re > 0.0) return false;
    }
    return true;
  };
  if (json) {
    JsonWriter j;
    auto modes_json = [&](const std::vector<Mode>& ms) {
      j.begin_array();
      for (const Mode& x : ms) {
        j.begin_object();
        j.field("re", x.re);
        j.field("im", x.im);
        j.end_object();
      }
      j.end_array();
    };
    j.begin_object();
    j.field("study", d.sized.study.name);
    j.field("mass_kg", mass);
    j.key("hover").begin_object();
    j.field("trim", trim_status_name(hover.status));
    j.key("eigenvalues");
    modes_json(hover_modes);
    j.field("stable", stable(hover_modes));
    j.key("derivatives").begin_object();
    j.field("Z_w_N_s_m", Z_w);
    j.field("M_q_N_m_s", M_q);
    j.field("L_p_N_m_s", L_p);
    j.end_object();
    j.key("authority").begin_object();
    j.field("seed_roll_moment_Nm", auth.seed_roll_moment_Nm);
    j.field("seed_roll_acceleration_rad_s2", auth.seed_roll_acceleration_rad_s2);
    j.field("seed_pitch_moment_Nm", auth.seed_pitch_moment_Nm);
    j.key("max_moment_Nm").begin_array();
    for (int k = 0; k < 3; ++k) j.value(auth.max_moment_Nm[k]);
    j.end_array();
    j.key("max_angular_acceleration_rad_s2").begin_array();
    for (int k = 0; k < 3; ++k) j.value(auth.max_angular_acceleration_rad_s2[k]);
    j.end_array();
    j.end_object();
    j.end_object();
    j.key("motor_out").begin_array();
    for (int i = 0; i < kRotorCount; ++i) {
      const MotorOut& mo = out[static_cast<size_t>(i)];
      j.begin_object();
      j.field("failed_rotor", i + 1);
      j.field("trim", trim_status_name(mo.trim.status));
      j.field("residual_norm", mo.trim.residual_norm);
      j.key("thrust_N").begin_array();
      for (double t : mo.trim.thrust_N) j.value(t);
      j.end_array();
      j.key("max_moment_Nm").begin_array();
      for (int k = 0; k < 3; ++k) j.value(mo.authority.max_moment_Nm[k]);
      j.end_array();
      j.key("eigenvalues");
      modes_json(mo.modes);
      j.end_object();
    }
    j.end_array();
    j.key("cruise").begin_object();
    j.field("trim", trim_status_name(cruise.status));
    j.field("airspeed_m_s", v);
    j.key("eigenvalues");
    modes_json(cruise_modes);
    j.field("stable", cruise.status == TrimStatus::trimmed && stable(cruise_modes));
    j.end_object();
    j.end_object();
    return j.str() + "\n";
  }
  auto modes_text = [](const std::vector<Mode>& ms) {
    std::string o;
    for (const Mode& x : ms) {
      if (x.im < 0.0) continue;  // one of each conjugate pair
      o += "    " + format_printf("%+10.4f", x.re) + (x.im > 0 ? " +- " + format_printf("%.4f", x.im) + "i" : std::string());
      if (x.im > 0) {
        const double wn = std::hypot(x.re, x.im);
        o += "  (omega_n " + format_printf("%.3f", wn) + " rad/s, zeta " + format_printf("%.3f", -x.re / wn) + ")";
      } else if (x.re != 0.0) {
        o += x.re < 0 ? "  (time to half " + format_printf("%.2f", std::log(2.0) / -x.re) + " s)"
                      : "  (UNSTABLE, time to double " + format_printf("%.2f", std::log(2.0) / x.re) + " s)";
      } else {
        o += "  (neutral)";
      }
      o += "\n";
    }
    return o;
  };
  std::string o = "h2vtol stability: " + d.sized.study.name + " at " + format_printf("%.3f", mass) + " kg\n\n";
  o += "hover trim: " + std::string(trim_status_name(hover.status)) + "; eigenvalues of A (1/s), " +
       (stable(hover_modes) ? "no unstable mode" : "UNSTABLE") + ":\n" + modes_text(hover_modes);
  o += "stability derivatives (eq. 73-75): Z_w " + format_printf("%.3f", Z_w) + " N s/m, M_q " + format_printf("%.3f", M_q) +
       " N m s, L_p " + format_printf("%.3f", L_p) + " N m s" +
       (Z_w < 0 && M_q < 0 && L_p < 0 ? " (all negative: damped)\n" : " (NOT all negative)\n");
  o += "control authority at hover: eq. (76) M_x,max " + format_printf("%.2f", auth.seed_roll_moment_Nm) +
       " N m, eq. (77) p_dot,max " + format_printf("%.2f", auth.seed_roll_acceleration_rad_s2) + " rad/s2, eq. (78) M_y " +
       format_printf("%.2f", auth.seed_pitch_moment_Nm) + " N m\n  with the allocator, holding the weight: M " +
       format_printf("%.2f", auth.max_moment_Nm[0]) + " / " + format_printf("%.2f", auth.max_moment_Nm[1]) + " / " +
       format_printf("%.2f", auth.max_moment_Nm[2]) + " N m, angular acceleration " +
       format_printf("%.2f", auth.max_angular_acceleration_rad_s2[0]) + " / " +
       format_printf("%.2f", auth.max_angular_acceleration_rad_s2[1]) + " / " +
       format_printf("%.2f", auth.max_angular_acceleration_rad_s2[2]) + " rad/s2 (roll / pitch / yaw)\n\n";
  o += "one motor failed (hover, bounds [0, 0]):\n";
  for (int i = 0; i < kRotorCount; ++i) {
    const MotorOut& mo = out[static_cast<size_t>(i)];
    o += "  rotor " + std::to_string(i + 1) + ": " +
         (mo.trim.status == TrimStatus::trimmed
              ? std::string("trims") + (stable(mo.modes) ? ", no unstable mode" : ", UNSTABLE")
              : "no hover trim (residual " + format_printf("%.2f", mo.trim.residual_norm) + ")");
    o += "; thrusts";
    for (double t : mo.trim.thrust_N) o += format_printf(" %.1f", t);
    o += " N\n";
  }
  o += "\ncruise trim at " + format_printf("%.1f", v) + " m/s, full tilt: " + trim_status_name(cruise.status);
  if (cruise.status == TrimStatus::trimmed) {
    o += std::string("; eigenvalues (1/s), ") + (stable(cruise_modes) ? "no unstable mode" : "UNSTABLE") +
         ":\n" + modes_text(cruise_modes);
  } else {
    o += "\n";
  }
  return o;
}

// ---- simulate ------------------------------------------------------------------------------

namespace {

struct History : TransitionObserver {
  std::vector<double> t;
  std::array<std::vector<double>, 12> x;
  std::vector<double> thrust, command, tilt, elevator, power, airspeed;
  std::vector<double> saturated;  // 0 or 1 (float64, as results/README.md documents)
  void record(const TransitionSample& s) override {
    t.push_back(s.t_s);
    for (int k = 0; k < 12; ++k) x[static_cast<size_t>(k)].push_back(s.x[k]);
    for (int i = 0; i < kRotorCount; ++i) {
      thrust.push_back(s.thrust_N[static_cast<size_t>(i)]);
      command.push_back(s.commands.thrust_N[static_cast<size_t>(i)]);
    }
    for (double a : s.commands.tilt_rad) tilt.push_back(a);
    elevator.push_back(s.commands.elevator_rad);
    power.push_back(s.power_W);
    airspeed.push_back(s.airspeed_m_s);
    saturated.push_back(s.saturated ? 1.0 : 0.0);
  }
};

void write_history(const std::string& path, const FlightDesign& d, const TransitionResult& r, const History& h) {
  H5FileWriter f(path);  // FILE.partial, renamed by commit(), removed on an error
  f.attr("/", "format", std::string("h2vtol-transition"));
  f.attr("/", "format_version", std::string("1"));
  f.attr("/", "study_name", d.sized.study.name);
  f.attr("/", "status", std::string(transition_status_name(r.status)));
  f.attr("/", "mass_kg", d.model.body.mass_kg);
  f.attr("/", "step_s", d.transition.step_s);
  f.attr("/", "time_to_cruise_s", r.time_to_cruise_s);
  f.attr("/", "energy_J", r.energy_J);
  f.attr("/", "altitude_loss_m", r.altitude_loss_m);
  f.attr("/", "max_pitch_rad", r.max_pitch_rad);
  f.attr("/", "saturation_time_s", r.saturation_time_s);
  f.attr("/", "success", r.success() ? 1.0 : 0.0);
  f.f64("/time_s", h.t, {"units", "s", "description", "simulation time"});
  static const char* kNames[12] = {"u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "x_N", "y_N", "z_N"};
  static const char* kUnits[12] = {"m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad", "rad", "rad", "m", "m", "m"};
  static const char* kMeaning[12] = {"body-axis velocity x", "body-axis velocity y", "body-axis velocity z",
                                     "roll rate", "pitch rate", "yaw rate", "roll angle", "pitch angle",
                                     "yaw angle", "north position", "east position", "down position"};
  for (size_t k = 0; k < 12; ++k) {
    f.f64(std::string("/state/") + kNames[k], h.x[k], {"units", kUnits[k], "description", kMeaning[k]});
  }
  f.f64_matrix("/thrust_N", h.thrust, kRotorCount, {"units", "N", "description", "allocated thrust of rotors 1-5 [n x 5]"});
  f.f64_matrix("/command_N", h.command, kRotorCount,
               {"units", "N", "description", "thrust commands as still-air thrust (power setting) [n x 5]"});
  f.f64_matrix("/tilt_rad", h.tilt, 3, {"units", "rad", "description", "tilt of rotors 1-3 [n x 3]"});
  f.f64("/elevator_rad", h.elevator, {"units", "rad", "description", "elevator deflection"});
  f.f64("/power_W", h.power,
        {"units", "W", "description", "electrical power (eq. 38 at the commands, avionics included)"});
  f.f64("/airspeed_m_s", h.airspeed, {"units", "m/s", "description", "airspeed"});
  f.f64("/saturated", h.saturated,
        {"units", "-", "description", "1 when an actuator was at a limit holding altitude and attitude"});
  f.commit();
}

}  // namespace

TransitionResult simulate_design(const FlightDesign& d, const std::string& out_path, int record_every) {
  History h;
  const TransitionResult r = simulate_transition(d.model, d.transition, out_path.empty() ? nullptr : &h,
                                                 std::max(1, record_every));
  if (!out_path.empty()) write_history(out_path, d, r, h);
  return r;
}

std::string transition_report(const FlightDesign& d, const TransitionResult& r, bool json) {
  const TransitionParams& t = d.transition;
  if (json) {
    JsonWriter j;
    j.begin_object();
    j.field("study", d.sized.study.name);
    j.field("mass_kg", d.model.body.mass_kg);
    j.field("status", transition_status_name(r.status));
    j.field("success", r.success());
    j.field("time_to_cruise_s", r.time_to_cruise_s);
    j.field("energy_Wh", r.energy_J / 3600.0);
    j.field("mean_power_W", r.time_to_cruise_s > 0 ? r.energy_J / r.time_to_cruise_s : 0.0);
    j.field("altitude_loss_m", r.altitude_loss_m);
    j.field("altitude_gain_m", r.altitude_gain_m);
    j.field("max_pitch_deg", r.max_pitch_rad / kDeg);
    j.field("saturation_time_s", r.saturation_time_s);
    j.field("final_airspeed_m_s", r.final_airspeed_m_s);
    j.field("hit_ground", r.hit_ground);
    j.field("cruise_pitch_reference_deg", r.cruise_pitch_reference_rad / kDeg);
    j.field("steps", static_cast<double>(r.steps));
    j.key("limits").begin_object();
    j.field("max_altitude_loss_m", t.max_altitude_loss_m);
    j.field("max_pitch_deg", t.max_pitch_rad / kDeg);
    j.field("max_saturation_time_s", t.max_saturation_time_s);
    j.field("max_time_s", t.max_time_s);
    j.end_object();
    j.end_object();
    return j.str() + "\n";
  }
  std::string o = "h2vtol simulate: " + d.sized.study.name + " at " + format_printf("%.3f", d.model.body.mass_kg) +
                  " kg, " + (t.schedule == TiltSchedule::linear ? "linear" : "eq. (39)") + " tilt over " +
                  format_printf("%.1f", t.duration_s) + " s to " + format_printf("%.1f", t.target_airspeed_m_s) + " m/s, step " +
                  format_printf("%g", t.step_s * 1000) + " ms\n";
  o += "  status            " + std::string(transition_status_name(r.status)) + (r.success() ? " (success)" : " (FAILED)") + "\n";
  o += "  time to cruise    " + format_printf("%.2f", r.time_to_cruise_s) + " s\n";
  o += "  energy            " + format_printf("%.2f", r.energy_J / 3600.0) + " Wh (mean " +
       format_printf("%.0f", r.time_to_cruise_s > 0 ? r.energy_J / r.time_to_cruise_s : 0.0) + " W)\n";
  o += "  altitude loss     " + format_printf("%.3f", r.altitude_loss_m) + " m (limit " + format_printf("%g", t.max_altitude_loss_m) +
       "), gain " + format_printf("%.3f", r.altitude_gain_m) + " m\n";
  o += "  max |pitch|       " + format_printf("%.2f", r.max_pitch_rad / kDeg) + " deg (limit " + format_printf("%g", t.max_pitch_rad / kDeg) +
       "; cruise reference " + format_printf("%.2f", r.cruise_pitch_reference_rad / kDeg) + ")\n";
  o += "  time saturated    " + format_printf("%.2f", r.saturation_time_s) + " s (limit " + format_printf("%g", t.max_saturation_time_s) + ")\n";
  o += "  final airspeed    " + format_printf("%.2f", r.final_airspeed_m_s) + " m/s\n";
  if (r.hit_ground) o += "  the aircraft reached the ground (" + format_printf("%g", t.altitude_m) + " m below the start)\n";
  return o;
}

}  // namespace h2vtol
