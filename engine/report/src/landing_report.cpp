#include "h2vtol/engine/report/landing_report.hpp"

#include "h2vtol/engine/io/json.hpp"
#include "h2vtol/engine/report/flight_report.hpp"
#include "h2vtol/engine/report/format.hpp"
#include "h2vtol/models/units.hpp"

namespace h2vtol {

namespace {

const char* phase_name(TransitionPhase p) {
  return p == TransitionPhase::back ? "back" : p == TransitionPhase::both ? "both" : "forward";
}

// Opens a report's JSON object with the study, the phase and the whole flight's success.
void begin_flight_json(JsonWriter& j, const FlightDesign& d, const TransitionFlight& f) {
  j.begin_object();
  j.field("study", d.sized.study.name);
  j.field("phase", phase_name(f.phase));
  j.field("success", f.success());
}

// The JSON object of one back flight (the landing, or the emergency landing).
void write_landing(JsonWriter& j, const BackTransitionResult& b) {
  j.begin_object();
  j.field("success", b.success());
  j.field("failures", static_cast<double>(b.failures));
  j.field("reached_hover", b.reached_hover);
  j.field("time_to_hover_s", b.time_to_hover_s);
  j.field("touched_down", b.touched_down);
  j.field("touchdown_time_s", b.touchdown_time_s);
  j.field("touchdown_sink_rate_m_s", b.touchdown_sink_rate_m_s);
  j.field("touchdown_ground_speed_m_s", b.touchdown_ground_speed_m_s);
  j.field("touchdown_attitude_deg", b.touchdown_attitude_rad / kDegToRad);
  j.field("energy_Wh", b.energy_J / kJoulePerWh);
  j.field("altitude_loss_m", b.altitude_loss_m);
  j.field("altitude_gain_m", b.altitude_gain_m);
  j.field("max_pitch_deg", b.max_pitch_rad / kDegToRad);
  j.field("max_bank_deg", b.max_bank_rad / kDegToRad);
  j.field("max_heading_deviation_deg", b.max_heading_deviation_rad / kDegToRad);
  j.field("max_track_deviation_m", b.max_track_deviation_m);
  j.field("saturation_time_s", b.saturation_time_s);
  j.field("steps", static_cast<double>(b.steps));
  j.end_object();
}

// One text line of a touchdown against its limits.
std::string touchdown_line(const BackTransitionResult& b, const LandingParams& l) {
  return std::string(b.touched_down ? "at " + format_printf("%.2f", b.touchdown_time_s) + " s" : "none") +
         ", sink " + format_printf("%.3f", b.touchdown_sink_rate_m_s) + " m/s (limit " +
         format_printf("%.3f", l.max_touchdown_sink_rate_m_s) + "), ground speed " +
         format_printf("%.3f", b.touchdown_ground_speed_m_s) + " m/s (limit " +
         format_printf("%g", l.max_touchdown_ground_speed_m_s) + ")\n";
}

}  // namespace

std::string landing_report(const FlightDesign& d, const TransitionFlight& f, bool json) {
  const LandingParams& l = d.transition.landing;
  const BackTransitionResult& b = f.back;
  if (json) {
    JsonWriter j;
    begin_flight_json(j, d, f);
    if (f.phase == TransitionPhase::both) {  // the forward flight's verdict (text: its report)
      j.key("forward").begin_object();
      j.field("status", transition_status_name(f.forward.status));
      j.field("success", f.forward.success());
      j.field("time_to_cruise_s", f.forward.time_to_cruise_s);
      j.field("energy_Wh", f.forward.energy_J / kJoulePerWh);
      j.end_object();
    }
    j.key("landing");
    write_landing(j, b);
    j.end_object();
    return j.str() + "\n";
  }
  std::string o = f.phase == TransitionPhase::both ? transition_report(d, f.forward, false) : "";
  o += "h2vtol simulate: back-transition and landing of " + d.sized.study.name + " from " +
       format_printf("%.1f", d.transition.target_airspeed_m_s) + " m/s at " +
       format_printf("%.1f", d.transition.altitude_m) + " m\n";
  o += "  status            " + std::string(b.success() ? "success" : "FAILED") + " (failure bits " +
       format_printf("0x%x", b.failures) + ")\n";
  o += "  time to hover     " + format_printf("%.2f", b.time_to_hover_s) + " s (limit " +
       format_printf("%g", l.max_time_to_hover_s) + ")\n";
  o += "  touchdown         " + touchdown_line(b, l);
  o += "  altitude loss     " + format_printf("%.3f", b.altitude_loss_m) + " m below the commanded profile\n";
  o += "  max |pitch|, |bank| " + format_printf("%.2f", b.max_pitch_rad / kDegToRad) + ", " +
       format_printf("%.2f", b.max_bank_rad / kDegToRad) + " deg\n";
  o += "  energy            " + format_printf("%.2f", b.energy_J / kJoulePerWh) + " Wh\n";
  return o;
}

std::string failure_report(const FlightDesign& d, const FailureFlight& ff, bool json) {
  const TransitionFlight& f = ff.flight;
  const MotorFailure& m = d.transition.failure;
  const char* outcome = failure_outcome_name(ff.outcome);
  if (json) {
    JsonWriter j;
    begin_flight_json(j, d, f);
    j.field("outcome", std::string(outcome));
    j.key("failure").begin_object();
    j.field("rotor", static_cast<double>(m.rotor));
    j.field("happened", ff.failed_rotor != 0);
    j.field("time_s", ff.failure_time_s);
    j.field("phase", std::string(failure_phase_name(ff.failure_phase)));
    j.field("detection_delay_s", m.detection_delay_s);
    j.field("hover_trim", ff.hover_trim);
    j.end_object();
    if (f.phase != TransitionPhase::back) {
      j.key("forward").begin_object();
      j.field("status", transition_status_name(f.forward.status));
      j.field("success", f.forward.success());
      j.field("failures", static_cast<double>(f.forward.failures));
      j.field("time_to_cruise_s", f.forward.time_to_cruise_s);
      j.field("altitude_loss_m", f.forward.altitude_loss_m);
      j.field("max_pitch_deg", f.forward.max_pitch_rad / kDegToRad);
      j.field("max_bank_deg", f.forward.max_bank_rad / kDegToRad);
      j.end_object();
    }
    if (f.phase != TransitionPhase::forward) {
      j.key("landing");
      write_landing(j, f.back);
    }
    if (ff.emergency_flown) {
      j.key("emergency_landing");
      write_landing(j, ff.emergency);
    }
    j.end_object();
    return j.str() + "\n";
  }
  std::string o = f.phase == TransitionPhase::forward ? transition_report(d, f.forward, false)
                                                      : landing_report(d, f, false);
  o += "h2vtol simulate: motor " + std::to_string(m.rotor) + " failure";
  if (ff.failed_rotor != 0) {
    o += " at " + format_printf("%.3f", ff.failure_time_s) + " s (" + failure_phase_name(ff.failure_phase) +
         "), known " + format_printf("%g", m.detection_delay_s) + " s later\n";
  } else {
    o += ": the flight ended before its time\n";
  }
  o += "  hover trim without it  " + std::string(ff.hover_trim ? "exists" : "none (trim_hover with its bounds [0, 0])") + "\n";
  if (ff.emergency_flown) {
    const BackTransitionResult& e = ff.emergency;
    o += "  emergency landing      from " + format_printf("%.2f", f.forward.simulated_s) + " s at tilt " +
         format_printf("%.1f", f.forward.final_tilt_rad / kDegToRad) + " deg: touchdown " +
         touchdown_line(e, d.transition.landing);
    o += "                         max |pitch|, |bank| " + format_printf("%.2f", e.max_pitch_rad / kDegToRad) +
         ", " + format_printf("%.2f", e.max_bank_rad / kDegToRad) + " deg\n";
  }
  o += "  outcome                " + std::string(outcome) + "\n";
  return o;
}

}  // namespace h2vtol
