#include "h2vtol/engine/report/flight_report.hpp"

#include <cmath>
#include <vector>

#include "h2vtol/engine/io/json.hpp"
#include "h2vtol/engine/report/format.hpp"
#include "h2vtol/models/units.hpp"

namespace h2vtol {

std::string trim_report(const FlightDesign& d, const TrimAnalysis& t0, bool json) {
  const double mass = t0.mass_kg;
  const HoverTrim& hover = t0.hover;
  const double hover_power = t0.hover_power_W;
  const double v = t0.airspeed_m_s;
  const CruiseTrim& cruise = t0.cruise;
  const TransitionTrim& full = t0.full_tilt;
  const std::vector<double>& speeds = t0.corridor_speeds_m_s;
  const std::vector<double>& tilts = t0.corridor_tilts_rad;
  const std::vector<TransitionTrim>& grid = t0.corridor;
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
    j.key("tilt_delta_deg").begin_array();  // rotors 1-3 (differential tilt, issue 16)
    for (double t : hover.tilt_delta_rad) j.value(t * kRadToDeg);
    j.end_array();
    j.field("residual_norm", hover.residual_norm);
    j.field("power_W", hover_power);
    j.end_object();
    j.key("cruise").begin_object();
    j.field("status", trim_status_name(cruise.status));
    j.field("airspeed_m_s", v);
    j.field("lift_coefficient_needed", t0.cruise_lift_coefficient_needed);
    j.field("angle_of_attack_deg", cruise.angle_of_attack_rad / kDegToRad);
    j.field("thrust_N", cruise.thrust_N);
    j.field("lift_N", cruise.lift_N);
    j.field("drag_N", cruise.drag_N);
    j.field("lift_coefficient", cruise.lift_coefficient);
    j.end_object();
    auto trim_json = [&](const TransitionTrim& t) {
      j.begin_object();
      j.field("status", trim_status_name(t.status));
      j.field("airspeed_m_s", t.airspeed_m_s);
      j.field("tilt_deg", t.tilt_rad / kDegToRad);
      j.field("angle_of_attack_deg", t.angle_of_attack_rad / kDegToRad);
      j.field("elevator_deg", t.elevator_rad / kDegToRad);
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
  if (hover.tilt_delta_rad[1] != 0.0 || hover.tilt_delta_rad[2] != 0.0) {  // issue 16
    o += "  rotors 2-3 tilted " + format_printf("%+.2f", hover.tilt_delta_rad[1] * kRadToDeg) + " / " +
         format_printf("%+.2f", hover.tilt_delta_rad[2] * kRadToDeg) + " deg (differential tilt for yaw)\n";
  }
  o += "cruise (eq. 40-42) at " + format_printf("%.1f", v) + " m/s: " + trim_status_name(cruise.status);
  if (cruise.status == TrimStatus::trimmed) {
    o += "\n  alpha " + format_printf("%.2f", cruise.angle_of_attack_rad / kDegToRad) + " deg, T " + format_printf("%.2f", cruise.thrust_N) +
         " N, L " + format_printf("%.1f", cruise.lift_N) + " N, D " + format_printf("%.2f", cruise.drag_N) + " N, C_L " +
         format_printf("%.3f", cruise.lift_coefficient) + "\n";
  } else {
    const double cl_needed = t0.cruise_lift_coefficient_needed;  // L = W (eq. 41, 14)
    o += "\n  level flight needs C_L = " + format_printf("%.3f", cl_needed) + " (C_L,max " +
         format_printf("%.3f", t0.max_lift_coefficient) + ")\n";
  }
  o += "full tilt with moments and the elevator: " + std::string(trim_status_name(full.status)) +
       "\n  alpha " + format_printf("%.2f", full.angle_of_attack_rad / kDegToRad) + " deg, elevator " +
       format_printf("%.2f", full.elevator_rad / kDegToRad) + " deg, thrusts";
  for (double t : full.thrust_N) o += format_printf(" %.2f", t);
  o += " N, power " + format_printf("%.0f", full.power_W) + " W\n\n";
  o += "transition corridor: electrical power (W) of the least-power trim; -- none\n  V \\ tilt";
  for (double phi : tilts) o += format_printf(" %7.0f", phi / kDegToRad);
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

std::string stability_report(const FlightDesign& d, const StabilityAnalysis& s, bool json) {
  const double mass = s.mass_kg;
  const HoverTrim& hover = s.hover;
  const std::vector<Mode>& hover_modes = s.hover_modes;
  const double Z_w = s.Z_w_N_s_m;
  const double M_q = s.M_q_N_m_s;
  const double L_p = s.L_p_N_m_s;
  const ControlAuthority& auth = s.authority;
  const std::vector<MotorOutAnalysis>& out = s.motor_out;
  const double v = s.cruise_airspeed_m_s;
  const TransitionTrim& cruise = s.cruise;
  const std::vector<Mode>& cruise_modes = s.cruise_modes;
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
    j.field("stable", all_stable(hover_modes));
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
      const MotorOutAnalysis& mo = out[static_cast<size_t>(i)];
      j.begin_object();
      j.field("failed_rotor", i + 1);
      j.field("trim", trim_status_name(mo.trim.status));
      j.field("residual_norm", mo.trim.residual_norm);
      j.key("thrust_N").begin_array();
      for (double t : mo.trim.thrust_N) j.value(t);
      j.end_array();
      j.key("tilt_delta_deg").begin_array();  // rotors 1-3 (differential tilt, issue 16)
      for (double t : mo.trim.tilt_delta_rad) j.value(t * kRadToDeg);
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
    j.field("stable", cruise.status == TrimStatus::trimmed && all_stable(cruise_modes));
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
       (all_stable(hover_modes) ? "no unstable mode" : "UNSTABLE") + ":\n" + modes_text(hover_modes);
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
    const MotorOutAnalysis& mo = out[static_cast<size_t>(i)];
    o += "  rotor " + std::to_string(i + 1) + ": " +
         (mo.trim.status == TrimStatus::trimmed
              ? std::string("trims") + (all_stable(mo.modes) ? ", no unstable mode" : ", UNSTABLE")
              : "no hover trim (residual " + format_printf("%.2f", mo.trim.residual_norm) + ")");
    o += "; thrusts";
    for (double t : mo.trim.thrust_N) o += format_printf(" %.1f", t);
    o += " N";
    if (mo.trim.tilt_delta_rad[1] != 0.0 || mo.trim.tilt_delta_rad[2] != 0.0) {
      o += "; rotors 2-3 tilted " + format_printf("%+.1f", mo.trim.tilt_delta_rad[1] * kRadToDeg) + " / " +
           format_printf("%+.1f", mo.trim.tilt_delta_rad[2] * kRadToDeg) + " deg";
    }
    o += "\n";
  }
  o += "\ncruise trim at " + format_printf("%.1f", v) + " m/s, full tilt: " + trim_status_name(cruise.status);
  if (cruise.status == TrimStatus::trimmed) {
    o += std::string("; eigenvalues (1/s), ") + (all_stable(cruise_modes) ? "no unstable mode" : "UNSTABLE") +
         ":\n" + modes_text(cruise_modes);
  } else {
    o += "\n";
  }
  return o;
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
    j.field("energy_Wh", r.energy_J / kJoulePerWh);
    j.field("mean_power_W", r.time_to_cruise_s > 0 ? r.energy_J / r.time_to_cruise_s : 0.0);
    j.field("altitude_loss_m", r.altitude_loss_m);
    j.field("altitude_gain_m", r.altitude_gain_m);
    j.field("max_pitch_deg", r.max_pitch_rad / kDegToRad);
    j.field("saturation_time_s", r.saturation_time_s);
    j.field("final_airspeed_m_s", r.final_airspeed_m_s);
    j.field("max_bank_deg", r.max_bank_rad / kDegToRad);
    j.field("max_heading_deviation_deg", r.max_heading_deviation_rad / kDegToRad);
    j.field("max_track_deviation_m", r.max_track_deviation_m);
    j.field("min_wingborne_airspeed_m_s", r.min_wingborne_airspeed_m_s);
    j.field("max_airspeed_m_s", r.max_airspeed_m_s);
    j.field("stall_speed_m_s", r.stall_speed_m_s);
    j.field("hit_ground", r.hit_ground);
    j.field("cruise_pitch_reference_deg", r.cruise_pitch_reference_rad / kDegToRad);
    j.field("steps", static_cast<double>(r.steps));
    j.key("limits").begin_object();
    j.field("max_altitude_loss_m", t.max_altitude_loss_m);
    j.field("max_pitch_deg", t.max_pitch_rad / kDegToRad);
    j.field("max_saturation_time_s", t.max_saturation_time_s);
    j.field("saturation_criterion", t.saturation_criterion == SaturationCriterion::limit ? "limit" : "diagnostic");
    j.field("max_time_s", t.max_time_s);
    j.field("max_bank_deg", t.max_bank_rad / kDegToRad);
    j.field("max_heading_deviation_deg", t.max_heading_deviation_rad / kDegToRad);
    j.field("max_track_deviation_m", t.max_track_deviation_m);
    j.field("min_airspeed_stall_ratio", t.min_airspeed_stall_ratio);
    j.field("max_airspeed_ratio", t.max_airspeed_ratio);
    j.field("max_time_to_cruise_s", t.max_time_to_cruise_s);
    j.end_object();
    j.end_object();
    return j.str() + "\n";
  }
  std::string o = "h2vtol simulate: " + d.sized.study.name + " at " + format_printf("%.3f", d.model.body.mass_kg) +
                  " kg, " + (t.schedule == TiltSchedule::linear ? "linear" : "eq. (39)") + " tilt over " +
                  format_printf("%.1f", t.duration_s) + " s to " + format_printf("%.1f", t.target_airspeed_m_s) + " m/s, step " +
                  format_printf("%g", t.step_s * 1000) + " ms\n";
  o += "  status            " + std::string(transition_status_name(r.status)) + (r.success() ? " (success)" : " (FAILED)") + "\n";
  o += "  time to cruise    " + format_printf("%.2f", r.time_to_cruise_s) + " s (limit " + format_printf("%g", t.max_time_to_cruise_s) + ")\n";
  o += "  energy            " + format_printf("%.2f", r.energy_J / kJoulePerWh) + " Wh (mean " +
       format_printf("%.0f", r.time_to_cruise_s > 0 ? r.energy_J / r.time_to_cruise_s : 0.0) + " W)\n";
  o += "  altitude loss     " + format_printf("%.3f", r.altitude_loss_m) + " m (limit " + format_printf("%g", t.max_altitude_loss_m) +
       "), gain " + format_printf("%.3f", r.altitude_gain_m) + " m\n";
  o += "  max |pitch|       " + format_printf("%.2f", r.max_pitch_rad / kDegToRad) + " deg (limit " + format_printf("%g", t.max_pitch_rad / kDegToRad) +
       "; cruise reference " + format_printf("%.2f", r.cruise_pitch_reference_rad / kDegToRad) + ")\n";
  o += "  time saturated    " + format_printf("%.2f", r.saturation_time_s) + " s (" +
       (t.saturation_criterion == SaturationCriterion::limit ? "limit " + format_printf("%g", t.max_saturation_time_s)
                                                             : std::string("a diagnostic, no limit")) + ")\n";
  o += "  max |bank|        " + format_printf("%.2f", r.max_bank_rad / kDegToRad) + " deg (limit " + format_printf("%g", t.max_bank_rad / kDegToRad) + ")\n";
  o += "  max |heading dev| " + format_printf("%.2f", r.max_heading_deviation_rad / kDegToRad) + " deg (limit " + format_printf("%g", t.max_heading_deviation_rad / kDegToRad) + ")\n";
  o += "  max |track dev|   " + format_printf("%.3f", r.max_track_deviation_m) + " m (limit " + format_printf("%g", t.max_track_deviation_m) + ")\n";
  o += "  airspeed          max " + format_printf("%.2f", r.max_airspeed_m_s) + " m/s (limit " +
       format_printf("%g", t.max_airspeed_ratio * t.target_airspeed_m_s) + "), wing-borne min " +
       format_printf("%.2f", r.min_wingborne_airspeed_m_s) + " m/s (limit " +
       format_printf("%.2f", t.min_airspeed_stall_ratio * r.stall_speed_m_s) + " = " +
       format_printf("%g", t.min_airspeed_stall_ratio) + " V_s, V_s " + format_printf("%.2f", r.stall_speed_m_s) + ")\n";
  o += "  final airspeed    " + format_printf("%.2f", r.final_airspeed_m_s) + " m/s\n";
  if (r.hit_ground) o += "  the aircraft reached the ground (" + format_printf("%g", t.altitude_m) + " m below the start)\n";
  return o;
}

}  // namespace h2vtol
