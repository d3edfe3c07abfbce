#include "h2vtol/engine/io/history_file.hpp"

#include "h2vtol/engine/io/h5file.hpp"

namespace h2vtol {

void TransitionHistory::record(const TransitionSample& s) {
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

void write_transition_history(const std::string& path, const FlightDesign& d,
                              const TransitionResult& r, const TransitionHistory& h,
                              const TransitionFlight* flight, const FailureFlight* failure) {
  H5FileWriter f(path);  // FILE.partial, renamed by commit(), removed on an error
  f.attr("/", "format", std::string(kTransitionHistoryFormat));
  f.attr("/", "format_version", std::string(kTransitionHistoryFormatVersion));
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
  if (failure != nullptr) {  // simulate --fail-rotor (results/README.md)
    f.attr("/", "failure_rotor", static_cast<double>(d.transition.failure.rotor));
    f.attr("/", "failure_happened", failure->failed_rotor != 0 ? 1.0 : 0.0);
    f.attr("/", "failure_time_s", failure->failure_time_s);
    f.attr("/", "failure_phase", std::string(failure_phase_name(failure->failure_phase)));
    f.attr("/", "failure_hover_trim", failure->hover_trim ? 1.0 : 0.0);
    f.attr("/", "failure_outcome", std::string(failure_outcome_name(failure->outcome)));
    f.attr("/", "emergency_landing", failure->emergency_flown ? 1.0 : 0.0);
    if (failure->emergency_flown) {
      const BackTransitionResult& e = failure->emergency;
      f.attr("/", "emergency_start_s", flight->forward.simulated_s);
      f.attr("/", "emergency_failures", static_cast<double>(e.failures));
      f.attr("/", "emergency_touchdown_time_s", e.touchdown_time_s);
      f.attr("/", "emergency_touchdown_sink_rate_m_s", e.touchdown_sink_rate_m_s);
      f.attr("/", "emergency_touchdown_ground_speed_m_s", e.touchdown_ground_speed_m_s);
    }
  }
  if (flight != nullptr && flight->phase != TransitionPhase::forward) {  // the back-transition and landing (results/README.md)
    const BackTransitionResult& b = flight->back;
    f.attr("/", "phase", std::string(flight->phase == TransitionPhase::back ? "back" : "both"));
    f.attr("/", "flight_success", flight->success() ? 1.0 : 0.0);
    f.attr("/", "landing_failures", static_cast<double>(b.failures));
    f.attr("/", "landing_time_to_hover_s", b.time_to_hover_s);
    f.attr("/", "landing_touchdown_time_s", b.touchdown_time_s);
    f.attr("/", "landing_touchdown_sink_rate_m_s", b.touchdown_sink_rate_m_s);
    f.attr("/", "landing_touchdown_ground_speed_m_s", b.touchdown_ground_speed_m_s);
    f.attr("/", "landing_altitude_loss_m", b.altitude_loss_m);
    f.attr("/", "landing_energy_J", b.energy_J);
  }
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

}  // namespace h2vtol
