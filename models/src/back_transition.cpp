#include "h2vtol/models/back_transition.hpp"

#include <algorithm>
#include <cmath>

#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/trim.hpp"
#include "h2vtol/models/wing.hpp"
#include "check.hpp"
#include "transition_control.hpp"

namespace h2vtol {

double back_duration_s(const LandingParams& landing, double duration_s) {
  return landing.back_duration_s > 0.0 ? landing.back_duration_s : duration_s;
}

void validate(const LandingParams& p) {
  using detail::require_range;
  require_range("transition.back_duration_s", p.back_duration_s, kBackDurationRange_s);
  require_range("transition.back_cruise_hold_s", p.cruise_hold_s, kCruiseHoldRange_s);
  require_range("transition.descent_rate_m_s", p.descent_rate_m_s, kDescentRateRange_m_s);
  require_range("transition.final_descent_rate_m_s", p.final_descent_rate_m_s, kDescentRateRange_m_s);
  require_range("transition.final_altitude_m", p.final_altitude_m, kFinalAltitudeRange_m);
  require_range("transition.max_touchdown_sink_rate_m_s", p.max_touchdown_sink_rate_m_s,
                kMaxTouchdownSinkRateRange_m_s);
  require_range("transition.max_touchdown_ground_speed_m_s", p.max_touchdown_ground_speed_m_s,
                kMaxTouchdownGroundSpeedRange_m_s);
  require_range("transition.max_time_to_hover_s", p.max_time_to_hover_s, kMaxTimeToHoverRange_s);
  require_range("transition.landing_max_time_s", p.landing_max_time_s, kLandingMaxTimeRange_s);
  require_range("transition.motor_out_final_descent_rate_m_s", p.motor_out_final_descent_rate_m_s,
                kMotorOutFinalDescentRateRange_m_s);
}

State12 cruise_trim_state(const AircraftDynamicsParams& p, const TransitionParams& tp) {
  const TransitionTrim trim = trim_transition(p, tp.target_airspeed_m_s, tp.max_tilt_rad);
  const double alpha = trim.angle_of_attack_rad;
  State12 x = State12::Zero();
  x[state::z_E] = -tp.altitude_m;
  x[state::theta] = alpha;  // level: gamma = theta - alpha = 0
  const Eigen::Matrix3d R = rotation_ned_from_body(0.0, alpha, 0.0);
  const Eigen::Vector3d v_air_B(tp.target_airspeed_m_s * std::cos(alpha), 0.0,
                                tp.target_airspeed_m_s * std::sin(alpha));
  x.segment<3>(state::u) = v_air_B + R.transpose() * tp.wind.velocity_ned_m_s;
  return x;
}

namespace {


// The time s in [0, t_b] of the forward schedule at which phi_max - phi_39(s) = tilt: where the
// reversed schedule is entered (0 at full tilt, t_b at 0; bisection on the monotone schedule).
double schedule_entry_s(const TransitionParams& tp, double t_b, double tilt) {
  if (tilt >= tp.max_tilt_rad) return 0.0;
  if (tilt <= 0.0) return t_b;
  const double target = tp.max_tilt_rad - tilt;
  double lo = 0.0, hi = t_b;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (scheduled_tilt_rad(tp.schedule, tp.max_tilt_rad, t_b, mid) < target ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

BackFlightStart back_flight_from_cruise(const AircraftDynamicsParams& p, const TransitionParams& tp) {
  BackFlightStart s;
  s.state = cruise_trim_state(p, tp);
  s.tilt_rad = tp.max_tilt_rad;
  s.cruise_hold_s = tp.landing.cruise_hold_s;
  s.failed_rotor = tp.failure.rotor;
  s.failure_s = tp.failure.time_s;
  s.known_s = tp.failure.time_s + tp.failure.detection_delay_s;
  return s;
}

BackFlightStart back_flight_after(const TransitionParams& tp, const TransitionResult& forward) {
  BackFlightStart s;
  s.state = forward.final_state;
  s.t0_s = forward.simulated_s;
  s.tilt_rad = forward.final_tilt_rad;
  s.tilt_thrust_N = forward.final_tilt_thrust_N;
  s.cruise_hold_s = forward.reached_cruise ? tp.landing.cruise_hold_s : 0.0;
  if (forward.failed_rotor != 0) {  // failed in the forward flight: out from the start
    s.failed_rotor = forward.failed_rotor;
    s.failure_s = -INFINITY;
    s.known_s = forward.failure_time_s + tp.failure.detection_delay_s - s.t0_s;
  } else if (tp.failure.reference == FailureReference::back_start) {
    s.failed_rotor = tp.failure.rotor;
    s.failure_s = tp.failure.time_s;
    s.known_s = tp.failure.time_s + tp.failure.detection_delay_s;
  }
  return s;
}

BackTransitionResult simulate_back_transition(const AircraftDynamicsParams& p,
                                              const TransitionParams& tp, const State12& x0,
                                              double t0, TransitionObserver* observer,
                                              int record_every) {
  BackFlightStart start;
  start.state = x0;
  start.t0_s = t0;
  start.tilt_rad = tp.max_tilt_rad;
  start.cruise_hold_s = tp.landing.cruise_hold_s;
  return simulate_back_transition(p, tp, start, observer, record_every);
}

BackTransitionResult simulate_back_transition(const AircraftDynamicsParams& p,
                                              const TransitionParams& tp,
                                              const BackFlightStart& start,
                                              TransitionObserver* observer, int record_every) {
  validate(tp);
  const LandingParams& lp = tp.landing;
  validate(lp);
  detail::require_range("failure.rotor", start.failed_rotor, 0.0, false, kRotorCount, false);
  BackTransitionResult res;
  const double m = p.body.mass_kg;
  const double dt = tp.step_s;
  const double h0 = tp.altitude_m;
  const double t0 = start.t0_s;
  const double t_c = start.cruise_hold_s;
  const double t_b = back_duration_s(tp.landing, tp.duration_s);
  // The reversed schedule entered at s_0 (0 from full tilt): the tilt is back at t_c + t_b - s_0.
  const double s_0 = schedule_entry_s(tp, t_b, start.tilt_rad);
  const double t_back = t_c + t_b - s_0;
  // The failure (motor_failure.hpp): rotor index (-1: none).
  const int failed = start.failed_rotor - 1;
  const double theta_cruise = trim_transition(p, tp.target_airspeed_m_s, tp.max_tilt_rad).angle_of_attack_rad;

  const bool gust = tp.gust.amplitude_m_s != 0.0;
  DrydenTurbulence turbulence(tp.turbulence ? tp.dryden : DrydenParams{0, 0, 0, 1, 1, 1, 1.0},
                              tp.target_airspeed_m_s, dt, tp.turbulence_seed + 1);
  auto wind_ned = [&](double t) -> Eigen::Vector3d {
    return gust ? Eigen::Vector3d(tp.wind.velocity_ned_m_s + one_cosine_gust_ned_m_s(tp.gust, t))
                : tp.wind.velocity_ned_m_s;
  };
  const int control_every = static_cast<int>(
      std::clamp(std::round(1.0 / (tp.gains.control_rate_Hz * dt)), 1.0, 1e9));
  const long max_steps = static_cast<long>(std::ceil(lp.landing_max_time_s / dt - 1e-9));

  State12 x = start.state;
  detail::Allocated a{};
  const TransitionTrim trim = trim_transition(p, tp.target_airspeed_m_s, tp.max_tilt_rad);
  double tilt_thrust_N =
      start.tilt_thrust_N >= 0.0 ? start.tilt_thrust_N : std::min(trim.thrust_N[1], trim.thrust_N[2]);
  // The metrics of transition_criteria.hpp, fed the altitude relative to the commanded profile
  // (h - h_ref + h_0), so that their altitude loss is max(h_ref - h).
  TransitionMetrics metrics(h0);
  double h_ref = h0, climb_ref = 0.0;
  double hover_start = -1.0, energy = 0.0;
  bool descending = false, diverged = false, known_failure = false;
  long k = 0;
  double tau = 0.0;
  for (; k <= max_steps; ++k) {
    tau = static_cast<double>(k) * dt;
    const double t = t0 + tau;
    const Eigen::Vector3d wind_E = wind_ned(t);
    const Eigen::Vector3d turb_B = tp.turbulence ? turbulence.current() : Eigen::Vector3d::Zero();
    const Eigen::Matrix3d R = rotation_ned_from_body(x[state::phi], x[state::theta], x[state::psi]);
    const Eigen::Vector3d wind_B = R.transpose() * wind_E + turb_B;
    // The reversed schedule of eq. (39) after the cruise hold.
    const double tilt = tp.max_tilt_rad - scheduled_tilt_rad(tp.schedule, tp.max_tilt_rad, t_b, tau - t_c + s_0);
    const bool cruise_hold = tau < t_c;
    const bool failed_now = failed >= 0 && tau >= start.failure_s;
    known_failure = failed_now && tau >= start.known_s;
    if (k % control_every == 0) {
      const detail::ControlReference ref{tilt, tilt / tp.max_tilt_rad, h_ref, climb_ref,
                                         cruise_hold ? tp.target_airspeed_m_s : 0.0, !cruise_hold,
                                         !cruise_hold};
      a = detail::control(p, tp, theta_cruise, ref, x, wind_E, wind_B, R, tilt_thrust_N,
                          known_failure ? failed : -1);
      tilt_thrust_N = a.tilt_thrust_N;
    }
    if (failed_now) {  // the failed rotor gives nothing, whatever was asked of it
      if (res.failed_rotor == 0 && start.failure_s >= 0.0) {
        res.failed_rotor = failed + 1;
        res.failure_time_s = t0 + tau;
        res.failure_phase = cruise_hold ? FailurePhase::cruise
                            : tau < t_back ? FailurePhase::back_transition
                                           : FailurePhase::landing;
      }
      a.commands.thrust_N[static_cast<size_t>(failed)] = 0.0;
      a.thrust_N[static_cast<size_t>(failed)] = 0.0;
    }
    for (size_t i = 0; i < 3; ++i) a.commands.tilt_rad[i] = tilt + a.tilt_delta_rad[i];
    const double power = aircraft_power_W(p, a.commands);
    const Eigen::Vector3d v_air_B = x.segment<3>(state::u) - wind_B;
    const double airspeed = v_air_B.norm();
    const Eigen::Vector3d v_E = R * x.segment<3>(state::u);

    const double h = -x[state::z_E];
    State12 x_rel = x;
    x_rel[state::z_E] = -(h - h_ref + h0);
    metrics.observe(x_rel, airspeed, tilt >= tp.max_tilt_rad);
    if (!x.allFinite() || std::abs(x[state::theta]) > 1.4 || std::abs(x[state::phi]) > 1.4 ||
        x.segment<3>(state::u).norm() > 100.0) {
      diverged = true;
      break;
    }
    if (observer && (k % record_every == 0)) {
      observer->record({t, x, a.commands, a.thrust_N, power, airspeed, a.saturated});
    }
    if (h <= 0.0) {  // contact
      if (descending) {
        res.touched_down = true;
        res.touchdown_time_s = tau;
        res.touchdown_sink_rate_m_s = v_E.z();
        res.touchdown_ground_speed_m_s = std::hypot(v_E.x(), v_E.y());
        res.touchdown_attitude_rad = std::max(std::abs(x[state::phi]), std::abs(x[state::theta]));
      } else {
        res.hit_ground_early = true;
      }
      break;
    }
    // Hover: the tilt back and the horizontal ground speed within the tolerance, held for hold_s
    // (over the ground, as the controller stops: transition_control.hpp).
    if (!descending) {
      const bool hovering = tau >= t_back && std::hypot(v_E.x(), v_E.y()) <=
                                                    tp.speed_tolerance * tp.target_airspeed_m_s;
      if (hovering && hover_start < 0.0) {
        hover_start = tau;
      } else if (!hovering) {
        hover_start = -1.0;
      }
      if (hover_start >= 0.0 && tau - hover_start >= tp.hold_s - 1e-12) {
        res.reached_hover = true;
        res.time_to_hover_s = hover_start - t_c;
        descending = true;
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
    if (descending) {  // the commanded descent, on below the ground (landing.hpp)
      const double final_rate = !known_failure ? lp.final_descent_rate_m_s
                                : lp.motor_out_final_descent_rate_m_s > 0.0 ? lp.motor_out_final_descent_rate_m_s
                                                                             : lp.descent_rate_m_s;
      climb_ref = -(h_ref > lp.final_altitude_m ? lp.descent_rate_m_s : final_rate);
      h_ref += climb_ref * dt;
    }
  }
  res.steps = k;
  res.simulated_s = tau;
  res.final_state = x;
  res.energy_J = energy;
  if (!res.reached_hover) res.time_to_hover_s = lp.landing_max_time_s;
  if (!res.touched_down) res.touchdown_time_s = lp.landing_max_time_s;
  res.altitude_loss_m = std::isfinite(metrics.altitude_loss_m) ? metrics.altitude_loss_m : 0.0;
  res.altitude_gain_m = metrics.altitude_gain_m;
  res.max_pitch_rad = metrics.max_pitch_rad;
  res.max_bank_rad = metrics.max_bank_rad;
  res.max_heading_deviation_rad = metrics.max_heading_deviation_rad;
  res.max_track_deviation_m = metrics.max_track_deviation_m;
  res.max_airspeed_m_s = metrics.max_airspeed_m_s;
  res.saturation_time_s = metrics.saturation_time_s;
  res.stall_speed_m_s = p.aero.area_m2 > 0.0 && p.aero.max_lift_coefficient > 0.0
                            ? stall_speed_m_s(m, p.density_kg_m3, p.aero.area_m2, p.aero.max_lift_coefficient)
                            : 0.0;
  // The consequence bits of the forward criteria (cruise "reached": that bit is the forward
  // flight's), then the landing's own.
  std::uint32_t f = transition_failures(tp, res.stall_speed_m_s, metrics,
                                        {true, diverged, res.hit_ground_early, 0.0}) &
                    ~static_cast<std::uint32_t>(kTransitionNotReached);
  if (!res.reached_hover || res.time_to_hover_s > lp.max_time_to_hover_s) f |= kTransitionHoverNotReached;
  if (!res.touched_down) f |= kTransitionNoTouchdown;
  if (res.touched_down && res.touchdown_sink_rate_m_s > lp.max_touchdown_sink_rate_m_s) {
    f |= kTransitionTouchdownSink;
  }
  if (res.touched_down && res.touchdown_ground_speed_m_s > lp.max_touchdown_ground_speed_m_s) {
    f |= kTransitionTouchdownSpeed;
  }
  res.failures = f;
  return res;
}

TransitionFlight simulate_transition_flight(const AircraftDynamicsParams& p, const TransitionParams& tp,
                                            TransitionObserver* observer, int record_every) {
  TransitionFlight out;
  out.phase = tp.phase;
  out.back_flown = tp.phase != TransitionPhase::forward;  // both: unless cleared below
  if (tp.phase != TransitionPhase::back) {
    out.forward = simulate_transition(p, tp, observer, record_every);
    out.failures |= out.forward.failures;
  }
  if (tp.phase == TransitionPhase::back) {
    out.back = simulate_back_transition(p, tp, back_flight_from_cruise(p, tp), observer, record_every);
    out.failures |= out.back.failures;
  } else if (tp.phase == TransitionPhase::both) {
    // On from the forward flight's last state (cruise reached and held for hold_s, or where it
    // gave up), unless it diverged or met the ground: then no back-transition is flown.
    if (out.forward.failures & kTransitionDiverged || out.forward.hit_ground) {
      out.back_flown = false;
      out.back.time_to_hover_s = tp.landing.landing_max_time_s;
      out.back.touchdown_time_s = tp.landing.landing_max_time_s;
      return out;
    }
    out.back = simulate_back_transition(p, tp, back_flight_after(tp, out.forward), observer,
                                        record_every);
    out.failures |= out.back.failures;
  }
  return out;
}

}  // namespace h2vtol
