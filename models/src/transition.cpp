#include "h2vtol/models/transition.hpp"

#include <algorithm>
#include <cmath>

#include "h2vtol/numerics/allocation.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/controls.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/integrators.hpp"
#include "h2vtol/models/trim.hpp"
#include "h2vtol/models/wing.hpp"
#include "check.hpp"
#include "transition_control.hpp"

namespace h2vtol {

double scheduled_tilt_rad(TiltSchedule schedule, double max_tilt, double duration, double t) {
  const double tau = std::clamp(t / duration, 0.0, 1.0);
  if (schedule == TiltSchedule::linear) return max_tilt * tau;
  return max_tilt * tau * tau * (3.0 - 2.0 * tau);  // eq. (39)
}

void validate(const TransitionParams& p) {
  using detail::require_range;
  // The angles are checked in degrees, as a study gives them; phi_max up to 90 deg plus the
  // round-off of 90 deg to radians and back.
  const FieldRange& tilt = kMaxTiltRange_deg;
  require_range("transition.duration_s", p.duration_s, kTransitionDurationRange_s);
  require_range("transition.max_tilt_deg", p.max_tilt_rad * kRadToDeg, tilt.min, tilt.min_open,
                tilt.max + 1e-9, tilt.max_open);
  require_range("transition.target_airspeed_m_s", p.target_airspeed_m_s, kTargetAirspeedRange_m_s);
  require_range("transition.step_s", p.step_s, kTransitionStepRange_s);
  // Each field's range, then the relations between fields: max_time_s >= duration_s, at most
  // 1e8 steps, hold_s < max_time_s, the controller at most once per step.
  const FieldRange& max_time = kTransitionMaxTimeRange_s;
  require_range("transition.max_time_s", p.max_time_s, max_time);
  require_range("transition.max_time_s", p.max_time_s, p.duration_s, false, max_time.max,
                max_time.max_open);
  require_range("transition.hover_hold_s", p.hover_hold_s, kPhaseHoldRange_s);
  require_range("transition.cruise_hold_s", p.cruise_hold_s, kPhaseHoldRange_s);
  require_range("transition.step_s", p.step_s, (p.max_time_s + p.hover_hold_s + p.cruise_hold_s) / 1e8, false,
                kTransitionStepRange_s.max, kTransitionStepRange_s.max_open);
  require_range("transition.hold_s", p.hold_s, kHoldTimeRange_s);
  require_range("transition.hold_s", p.hold_s, kHoldTimeRange_s.min, kHoldTimeRange_s.min_open,
                p.max_time_s, true);
  require_range("transition.control_rate_Hz", p.gains.control_rate_Hz, kControlRateRange_Hz);
  require_range("transition.control_rate_Hz", p.gains.control_rate_Hz, kControlRateRange_Hz.min,
                kControlRateRange_Hz.min_open, 1.0 / p.step_s + 1e-9, false);
  require_range("transition.altitude_m", p.altitude_m, kTransitionAltitudeRange_m);
  require_range("transition.speed_tolerance", p.speed_tolerance, kSpeedToleranceRange);
  require_range("transition.wing_rotor_fraction", p.wing_rotor_fraction, 0.0, true, 1.0, false);
  require_range("transition.max_altitude_loss_m", p.max_altitude_loss_m, kMaxAltitudeLossRange_m);
  require_range("transition.max_pitch_deg", p.max_pitch_rad * kRadToDeg, kMaxPitchRange_deg);
  require_range("transition.max_saturation_time_s", p.max_saturation_time_s,
                kMaxSaturationTimeRange_s);
  require_range("transition.max_bank_deg", p.max_bank_rad * kRadToDeg, kMaxBankRange_deg);
  // Up to 180 deg plus the round-off of 180 deg to radians and back (as phi_max).
  const FieldRange& heading = kMaxHeadingDeviationRange_deg;
  require_range("transition.max_heading_deviation_deg", p.max_heading_deviation_rad * kRadToDeg,
                heading.min, heading.min_open, heading.max + 1e-9, heading.max_open);
  require_range("transition.max_track_deviation_m", p.max_track_deviation_m, kMaxTrackDeviationRange_m);
  require_range("transition.min_airspeed_stall_ratio", p.min_airspeed_stall_ratio,
                kMinAirspeedStallRatioRange);
  require_range("transition.max_airspeed_ratio", p.max_airspeed_ratio, kMaxAirspeedRatioRange);
  require_range("transition.max_time_to_cruise_s", p.max_time_to_cruise_s, kMaxTimeToCruiseRange_s);
  for (int k = 0; k < 3; ++k) {
    require_range("transition.wind_speed_m_s", p.wind.velocity_ned_m_s[k], -INFINITY, true, INFINITY, true);
  }
  if (p.gust.amplitude_m_s != 0.0) validate(p.gust);
  if (p.turbulence) validate(p.dryden);
  validate(p.failure);
}

const char* transition_status_name(TransitionStatus s) {
  switch (s) {
    case TransitionStatus::reached_cruise: return "reached_cruise";
    case TransitionStatus::altitude_loss_exceeded: return "altitude_loss_exceeded";
    case TransitionStatus::pitch_exceeded: return "pitch_exceeded";
    case TransitionStatus::saturation_exceeded: return "saturation_exceeded";
    case TransitionStatus::not_reached: return "not_reached";
    case TransitionStatus::diverged: return "diverged";
    case TransitionStatus::bank_exceeded: return "bank_exceeded";
    case TransitionStatus::heading_exceeded: return "heading_exceeded";
    case TransitionStatus::track_exceeded: return "track_exceeded";
    case TransitionStatus::airspeed_low: return "airspeed_low";
    case TransitionStatus::airspeed_high: return "airspeed_high";
  }
  return "unknown";
}

namespace detail {

constexpr int kActuators = kTransitionActuators;  // controls.hpp

// One controller update (see the header): reference accelerations, dynamic inversion, bounded
// allocation on [F_x, F_z, M_x, M_y, M_z], commands at the current inflow.
Allocated control(const AircraftDynamicsParams& p, const TransitionParams& tp, double theta_cruise,
                  const ControlReference& ref, const State12& x, const Eigen::Vector3d& wind_E,
                  const Eigen::Vector3d& wind_B, const Eigen::Matrix3d& R, double tilt_thrust_N,
                  int failed_known) {
  const TransitionGains& k = tp.gains;
  const double m = p.body.mass_kg;
  const Eigen::Vector3d v_B = x.segment<3>(state::u);
  const Eigen::Vector3d w_B = x.segment<3>(state::p);
  const Eigen::Vector3d v_E = R * v_B;
  const Eigen::Vector3d v_air_B = v_B - wind_B;
  const double tilt = ref.tilt_rad;
  const double progress = ref.progress;

  const double h = -x[state::z_E];
  const double a_up = k.altitude_stiffness_per_s2 * (ref.altitude_m - h) -
                      k.altitude_damping_per_s * (-v_E.z() - ref.climb_rate_m_s);
  const double v_air_north = v_E.x() - wind_E.x();
  const double v_north = ref.ground_speed ? v_E.x() : v_air_north;
  const double a_fwd = std::clamp(k.speed_gain_per_s * (ref.airspeed_m_s - v_north),
                                  -k.max_acceleration_m_s2, k.max_acceleration_m_s2);
  const double a_lat = -k.lateral_stiffness_per_s2 * x[state::y_E] - k.lateral_damping_per_s * v_E.y();
  const double phi_ref = std::clamp(a_lat / kGravity_m_s2, -k.max_roll_reference_rad, k.max_roll_reference_rad);
  // Pitch for altitude once wing-borne (header): the share w of the vertical force is the
  // wing's, at the alpha whose lift gives m (g + a_up) (eq. 14-15), reached by pitching to
  // theta = gamma + alpha_need (gamma = theta - alpha: the air-relative flight path).
  const double V = v_air_B.norm();
  const double qs = 0.5 * p.density_kg_m3 * V * V * p.aero.area_m2;
  const AeroParams& aero = p.aero;
  const double v_stall =
      std::sqrt(2.0 * m * kGravity_m_s2 / (p.density_kg_m3 * aero.area_m2 * aero.max_lift_coefficient));
  // Only with ailerons: without them the roll in cruise needs the wing rotors' differential
  // thrust, which a body-z force of zero from the rotors would forbid.
  const bool has_ailerons = aero.aileron_max_rad > 0.0 && aero.aileron_roll_moment_per_rad != 0.0;
  const double wing_share =
      has_ailerons ? std::clamp((V / v_stall - k.wing_borne_start) /
                                    (k.wing_borne_full - k.wing_borne_start), 0.0, 1.0)
                   : 0.0;
  double theta_scheduled = theta_cruise * progress;
  if (ref.pitch_for_speed) {
    // The pitch of the greatest backward rotor force (W - L(theta)) theta, L = q S (C_L0 +
    // C_La theta): theta* = (W - q S C_L0) / (2 q S C_La) (eq. 14-15).
    const double pitch_limit =
        qs > 0.0 ? std::clamp((m * kGravity_m_s2 - qs * aero.zero_lift_coefficient) /
                                  (2.0 * qs * aero.lift_slope_per_rad),
                              0.0, k.max_roll_reference_rad)
                 : k.max_roll_reference_rad;
    theta_scheduled += (1.0 - progress) * std::clamp(-a_fwd / kGravity_m_s2, -pitch_limit, pitch_limit);
  }
  double theta_ref = theta_scheduled;
  if (wing_share > 0.0) {
    const double alpha_now = std::atan2(v_air_B.z(), v_air_B.x());
    const double cl_need = m * (kGravity_m_s2 + a_up) / (qs * std::max(0.5, std::cos(x[state::phi])));
    const double alpha_stall_margin =
        (0.9 * aero.max_lift_coefficient - aero.zero_lift_coefficient) / aero.lift_slope_per_rad;
    const double alpha_need =
        std::clamp((cl_need - aero.zero_lift_coefficient) / aero.lift_slope_per_rad,
                   theta_scheduled - k.max_pitch_correction_rad,
                   std::max(theta_scheduled, alpha_stall_margin));
    const double theta_wing =
        std::clamp(x[state::theta] - alpha_now + alpha_need, theta_scheduled - k.max_pitch_correction_rad,
                   theta_scheduled + k.max_pitch_correction_rad);
    theta_ref = (1.0 - wing_share) * theta_scheduled + wing_share * theta_wing;
  }

  const BodyWrench wing = wing_wrench(p.aero, p.density_kg_m3, v_air_B, w_B, 0.0);
  Eigen::Vector3d F_need = R.transpose() * (m * Eigen::Vector3d(a_fwd, 0.0, -a_up)) -
                           gravity_body_N(m, x[state::phi], x[state::theta]) - wing.F_B;
  F_need.z() *= 1.0 - wing_share;  // the wing's share is asked of the pitch
  const Eigen::Vector3d angle_error(phi_ref - x[state::phi], theta_ref - x[state::theta], -x[state::psi]);
  const Eigen::Vector3d dw_ref = k.attitude_stiffness_per_s2 * angle_error - k.attitude_damping_per_s * w_B;
  const Eigen::Matrix3d& I = p.body.inertia_kg_m2;
  const Eigen::Vector3d M_need = I * dw_ref + w_B.cross(I * w_B) - wing.M_B;

  // B on [F_x, F_z, M_x, M_y, M_z] over the thrusts, the differential tilt and the surfaces.
  TransitionActuators act = transition_actuators(p, tilt, v_air_B, w_B, tilt_thrust_N);
  if (failed_known >= 0) {  // a failed rotor the controller knows of: bounds [0, 0]
    act.lo[failed_known] = 0.0;
    act.hi[failed_known] = 0.0;
  }
  Eigen::Matrix<double, 5, 1> u(F_need.x(), F_need.z(), M_need.x(), M_need.y(), M_need.z());
  const Eigen::Matrix<double, 5, 1> wts(k.weight_force_x, k.weight_force_z, k.weight_moment,
                                        k.weight_moment, k.weight_moment);
  const Eigen::Matrix<double, 5, kActuators> B = wts.asDiagonal() * act.B;
  u = wts.asDiagonal() * u;
  const Eigen::Matrix<double, kActuators, 1>& lo = act.lo;
  const Eigen::Matrix<double, kActuators, 1>& hi = act.hi;
  // Two passes, so that the speed build-up only uses what altitude and attitude leave over.
  // Pass 1: the primary rows [F_z, M_x, M_y, M_z] alone, with the full limits; saturation here
  // means the aircraft needed an actuator at its limit to hold altitude and attitude.
  const Eigen::Matrix<double, kActuators, 1> zero = Eigen::Matrix<double, kActuators, 1>::Zero();
  const Eigen::Matrix<double, 4, kActuators> B1 = B.bottomRows<4>();
  const Eigen::Matrix<double, 4, 1> u1 = u.tail<4>();
  const auto r1 = bounded_allocate(B1, u1, lo, hi, zero);
  bool saturated = r1.status != AllocationStatus::achieved;
  for (int j = kRotorCount; j < kActuators; ++j) {  // a tilt or surface at a (non-zero) limit
    saturated = saturated || (hi[j] > 0.0 && (r1.at_lower[j] || r1.at_upper[j]));
  }
  for (int i = 0; i < kRotorCount; ++i) saturated = saturated || (r1.at_upper[i] && hi[i] > 0.0);
  // Pass 2: all five rows within a reserve of the limits (but never tighter than pass 1 needed),
  // so the forward force does not spend the last of the control margin.
  constexpr double kReserve = 0.9;
  Eigen::Matrix<double, kActuators, 1> lo2 = lo, hi2 = hi;
  for (int i = 0; i < kActuators; ++i) {
    hi2[i] = std::max(kReserve * hi[i], r1.a[i]);
    lo2[i] = std::min(kReserve * lo[i], r1.a[i]);
  }
  const auto r = bounded_allocate(B, u, lo2, hi2, zero);

  const TransitionCommands c = transition_commands(p, act, tilt, r.a, v_air_B, w_B);
  Allocated out;
  out.commands = c.commands;
  out.thrust_N = c.thrust_N;
  out.tilt_delta_rad = c.tilt_delta_rad;
  out.tilt_thrust_N = std::min(r.a[1], r.a[2]);
  out.saturated = saturated;
  return out;
}

// One RK4 step with the commands held, the wind at the step's start (turbulence per step).
State12 flight_step(const AircraftDynamicsParams& p, const State12& x, const RotorControls& c,
                    const Eigen::Vector3d& wind_E, const Eigen::Vector3d& turb_B, double t,
                    double dt) {
  const bool still_air_E = wind_E.isZero(0.0);
  auto f = [&](double, const State12& xs) -> State12 {
    if (still_air_E) return aircraft_derivative(p, xs, c, turb_B);
    const Eigen::Matrix3d Rs = rotation_ned_from_body(xs[state::phi], xs[state::theta], xs[state::psi]);
    return aircraft_derivative(p, xs, c, (Rs.transpose() * wind_E + turb_B).eval());
  };
  return rk4_step(f, t, x, dt);
}

}  // namespace detail

TransitionResult simulate_transition(const AircraftDynamicsParams& p, const TransitionParams& tp,
                                     TransitionObserver* observer, int record_every) {
  validate(tp);
  TransitionResult res;
  const double m = p.body.mass_kg;
  const double weight = m * kGravity_m_s2;
  const double dt = tp.step_s;
  const double h0 = tp.altitude_m;

  const TransitionTrim cruise = trim_transition(p, tp.target_airspeed_m_s, tp.max_tilt_rad);
  // Without a full-tilt trim this is the alpha of the least residual: the best the aircraft can do.
  const double theta_cruise = cruise.angle_of_attack_rad;
  res.cruise_pitch_reference_rad = theta_cruise;

  State12 x = State12::Zero();
  x[state::z_E] = -h0;
  const bool gust = tp.gust.amplitude_m_s != 0.0;
  DrydenTurbulence turbulence(tp.turbulence ? tp.dryden : DrydenParams{0, 0, 0, 1, 1, 1, 1.0},
                              0.0, dt, tp.turbulence_seed);
  auto wind_ned = [&](double t) -> Eigen::Vector3d {
    return gust ? Eigen::Vector3d(tp.wind.velocity_ned_m_s + one_cosine_gust_ned_m_s(tp.gust, t))
                : tp.wind.velocity_ned_m_s;
  };

  // Steps per controller update (validate bounds the rate to [1, 1 / dt] Hz: at most 1e8 steps).
  const int control_every = static_cast<int>(
      std::clamp(std::round(1.0 / (tp.gains.control_rate_Hz * dt)), 1.0, 1e9));
  // The holds add to the time (motor_failure.hpp; 0 + 0: max_time_s as without them).
  const long max_steps =
      static_cast<long>(std::ceil((tp.max_time_s + tp.hover_hold_s + tp.cruise_hold_s) / dt - 1e-9));
  // The failure: rotor index (-1: none), its time (cruise_reached: set when cruise is reached).
  const int failed = tp.failure.rotor - 1;
  double fail_at = failed >= 0 && tp.failure.reference == FailureReference::flight_start
                       ? tp.failure.time_s
                       : INFINITY;
  double reached_at = 0.0;
  // A failure the controller knows of before the tilt starts aborts it (motor_failure.hpp,
  // README): the aircraft holds the hover for the rest of the flight, to land, the tilt's time
  // held below 0; such a flight never reaches cruise, so its outcome is at best landed.
  const bool hover_abort =
      failed >= 0 && fail_at + tp.failure.detection_delay_s < tp.hover_hold_s;
  detail::Allocated a{};
  // The differential tilt's first bound: the hover trim's share of rotors 2-3.
  double tilt_thrust_N = weight / kRotorCount;
  double hold_start = -1.0, energy_at_hold = 0.0, energy = 0.0;
  bool reached = false, diverged = false;
  long k = 0;
  double t = 0.0;
  TransitionMetrics metrics(h0);  // transition_criteria.hpp
  for (; k <= max_steps; ++k) {
    t = static_cast<double>(k) * dt;
    double t_tilt = t - tp.hover_hold_s;  // the tilt's time (< 0 in the hover hold)
    if (hover_abort && t_tilt >= 0.0) t_tilt = -dt;
    const bool failed_now = t >= fail_at;
    const Eigen::Vector3d wind_E = wind_ned(t);
    const Eigen::Vector3d turb_B = tp.turbulence ? turbulence.current() : Eigen::Vector3d::Zero();
    const Eigen::Matrix3d R = rotation_ned_from_body(x[state::phi], x[state::theta], x[state::psi]);
    const Eigen::Vector3d wind_B = R.transpose() * wind_E + turb_B;
    if (k % control_every == 0) {
      const bool known = failed_now && t >= fail_at + tp.failure.detection_delay_s;
      // t_tilt < 0: the hover hold before the tilt (motor_failure.hpp), at zero airspeed.
      const double tilt = scheduled_tilt_rad(tp.schedule, tp.max_tilt_rad, tp.duration_s, t_tilt);
      const detail::ControlReference ref{tilt, tilt / tp.max_tilt_rad, h0, 0.0,
                                         t_tilt < 0.0 ? 0.0 : tp.target_airspeed_m_s, false};
      a = detail::control(p, tp, theta_cruise, ref, x, wind_E, wind_B, R, tilt_thrust_N,
                          known ? failed : -1);
      tilt_thrust_N = a.tilt_thrust_N;
    }
    if (failed_now) {  // the failed rotor gives nothing, whatever was asked of it
      if (res.failed_rotor == 0) {
        res.failed_rotor = failed + 1;
        res.failure_time_s = t;
        res.failure_phase = t_tilt < 0.0 ? FailurePhase::hover
                            : reached ? FailurePhase::cruise
                                      : FailurePhase::transition;
      }
      a.commands.thrust_N[static_cast<size_t>(failed)] = 0.0;
      a.thrust_N[static_cast<size_t>(failed)] = 0.0;
    }
    const double tilt_now = scheduled_tilt_rad(tp.schedule, tp.max_tilt_rad, tp.duration_s, t_tilt);
    res.final_tilt_rad = tilt_now;
    for (size_t i = 0; i < 3; ++i) a.commands.tilt_rad[i] = tilt_now + a.tilt_delta_rad[i];
    const double power = aircraft_power_W(p, a.commands);
    const double airspeed = (x.segment<3>(state::u) - wind_B).norm();

    // Metrics at t.
    const double h = -x[state::z_E];
    metrics.observe(x, airspeed, t_tilt >= tp.duration_s);
    if (!x.allFinite() || std::abs(x[state::theta]) > 1.4 || std::abs(x[state::phi]) > 1.4 ||
        x.segment<3>(state::u).norm() > 100.0) {
      diverged = true;
      break;
    }
    if (h <= 0.0) {  // the ground: the flight ends there
      res.hit_ground = true;
      break;
    }
    const bool cruising = !reached && t_tilt >= tp.duration_s &&
                          std::abs(airspeed - tp.target_airspeed_m_s) <= tp.speed_tolerance * tp.target_airspeed_m_s &&
                          a.thrust_N[3] + a.thrust_N[4] < tp.wing_rotor_fraction * weight;
    if (cruising && hold_start < 0.0) {
      hold_start = t;
      energy_at_hold = energy;
    } else if (!cruising && !reached) {
      hold_start = -1.0;
    }
    if (observer && (k % record_every == 0)) {
      observer->record({t, x, a.commands, a.thrust_N, power, airspeed, a.saturated});
    }
    if (reached) {
      if (t - reached_at >= tp.cruise_hold_s - 1e-12) break;  // the cruise hold flown
    } else if (hold_start >= 0.0 && t - hold_start >= tp.hold_s - 1e-12) {
      reached = true;
      if (!(tp.cruise_hold_s > 0.0)) break;
      reached_at = t;
      if (failed >= 0 && tp.failure.reference == FailureReference::cruise_reached) {
        fail_at = t + tp.failure.time_s;
      }
    }
    if (k == max_steps) break;

    x = detail::flight_step(p, x, a.commands, wind_E, turb_B, t, dt);
    energy += power * dt;
    if (a.saturated) metrics.saturation_time_s += dt;
    if (tp.turbulence) {
      turbulence.set_airspeed(airspeed);
      turbulence.step();
    }
  }
  if (observer && k % record_every != 0) {
    const Eigen::Matrix3d R = rotation_ned_from_body(x[state::phi], x[state::theta], x[state::psi]);
    const double airspeed = (x.segment<3>(state::u) - R.transpose() * wind_ned(t)).norm();
    observer->record({t, x, a.commands, a.thrust_N, aircraft_power_W(p, a.commands), airspeed, a.saturated});
  }
  res.steps = k;
  res.simulated_s = t;
  res.final_state = x;
  {
    const Eigen::Matrix3d R = rotation_ned_from_body(x[state::phi], x[state::theta], x[state::psi]);
    const Eigen::Vector3d v = x.segment<3>(state::u) - R.transpose() * wind_ned(t);
    res.final_airspeed_m_s = v.allFinite() ? v.norm() : 0.0;
  }
  res.reached_cruise = reached;
  res.final_tilt_thrust_N = tilt_thrust_N;
  res.time_to_cruise_s = reached ? hold_start - tp.hover_hold_s : tp.max_time_s;
  res.energy_J = reached ? energy_at_hold : energy;
  res.altitude_loss_m = metrics.altitude_loss_m;
  res.altitude_gain_m = metrics.altitude_gain_m;
  res.max_pitch_rad = metrics.max_pitch_rad;
  res.saturation_time_s = metrics.saturation_time_s;
  res.max_bank_rad = metrics.max_bank_rad;
  res.max_heading_deviation_rad = metrics.max_heading_deviation_rad;
  res.max_track_deviation_m = metrics.max_track_deviation_m;
  res.min_wingborne_airspeed_m_s =
      std::isfinite(metrics.min_wingborne_airspeed_m_s) ? metrics.min_wingborne_airspeed_m_s : 0.0;
  res.max_airspeed_m_s = metrics.max_airspeed_m_s;
  // V_s of the wing (0 without one: no stall margin to keep).
  res.stall_speed_m_s = p.aero.area_m2 > 0.0 && p.aero.max_lift_coefficient > 0.0
                            ? stall_speed_m_s(m, p.density_kg_m3, p.aero.area_m2, p.aero.max_lift_coefficient)
                            : 0.0;
  res.failures = transition_failures(tp, res.stall_speed_m_s, metrics,
                                     {reached, diverged, res.hit_ground, res.time_to_cruise_s});
  const std::uint32_t f = res.failures;
  res.status = diverged ? TransitionStatus::diverged
               : (f & kTransitionAltitude) ? TransitionStatus::altitude_loss_exceeded
               : (f & kTransitionPitch) ? TransitionStatus::pitch_exceeded
               : (f & kTransitionBank) ? TransitionStatus::bank_exceeded
               : (f & kTransitionHeading) ? TransitionStatus::heading_exceeded
               : (f & kTransitionTrack) ? TransitionStatus::track_exceeded
               : (f & kTransitionAirspeedLow) ? TransitionStatus::airspeed_low
               : (f & kTransitionAirspeedHigh) ? TransitionStatus::airspeed_high
               : (f & kTransitionSaturation) ? TransitionStatus::saturation_exceeded
               : (f & kTransitionNotReached) ? TransitionStatus::not_reached
                                             : TransitionStatus::reached_cruise;
  if (!std::isfinite(res.altitude_loss_m)) res.altitude_loss_m = 0.0;
  return res;
}

}  // namespace h2vtol
