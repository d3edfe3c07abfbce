#include "h2vtol/engine/report/analysis_report.hpp"

#include <cmath>
#include <string>

#include "h2vtol/engine/evaluation/hover_split.hpp"
#include "h2vtol/engine/io/json.hpp"
#include "h2vtol/engine/report/format.hpp"
#include "h2vtol/engine/report/sizing_report.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/units.hpp"

namespace h2vtol {
namespace {

std::string hours(double s) { return format_printf("%.3f h", s / kSecondsPerHour); }

std::string flight_note(const SteadyFlight& f) {
  if (f.limit == FlightLimit::not_flyable) {
    return "not flyable: " + std::string(not_flyable_name(f.reason));
  }
  return "ends on " + std::string(flight_limit_name(f.limit));
}

void flight_json(JsonWriter& j, const SteadyFlight& f) {
  j.begin_object();
  j.field("airspeed_m_s", f.airspeed_m_s);
  j.field("power_W", f.power_W);
  j.field("fuel_cell_power_W", f.fuel_cell_power_W);
  j.field("battery_power_W", f.battery_power_W);
  j.field("hydrogen_flow_g_h", f.hydrogen_flow_kg_s * 1000.0 * kSecondsPerHour);
  j.field("lift_coefficient", f.lift_coefficient);
  j.field("limit", flight_limit_name(f.limit));
  j.field("not_flyable", not_flyable_name(f.reason));
  j.field("endurance_s", f.endurance_s);
  j.field("range_m", f.range_m);
  j.end_object();
}

}  // namespace

std::string analysis_report_text(const AsBuiltDesign& d) {
  const FixedAircraftAnalysis& a = d.analysis;
  const AsBuiltAircraft& b = a.built;
  const MissionResult& mi = a.mission;
  std::string out;
  out += "h2vtol analyze: " + d.study.name +
         (d.study.source_path.empty() ? "" : " (" + d.study.source_path + ")") + "\n";
  out += "the aircraft as built flies the mission (no sizing; mass constant at takeoff, eq. 60)\n";
  const std::string fails = failed_criteria(d.criteria);
  if (mi.status != MissionStatus::ok) {
    out += "status: the mission cannot be flown (" + std::string(infeasibility_name(mi.reason)) + ")\n";
  } else {
    out += fails.empty() ? "status: the mission is flown, every check passes\n"
                         : "status: the mission is flown, but the aircraft fails: " + fails + "\n";
  }

  out += "\nAircraft as built\n";
  out += format_printf("  takeoff mass                 %10.4f kg  (%s)\n", b.takeoff_mass_kg,
                       d.study.as_built.takeoff_mass_kg > 0.0 ? "as weighed" : "the sum of the parts");
  out += format_printf("  parts itemised               %10.4f kg", b.parts.total_kg);
  if (d.study.as_built.takeoff_mass_kg > 0.0) {
    out += format_printf("  (unitemised %+.4f kg%s)", b.unitemised_kg,
                         b.unitemised_kg < 0.0 ? ": the parts weigh more than the aircraft" : "");
  }
  out += "\n";
  out += format_printf("  empty (no payload, no H2)    %10.4f kg\n", b.empty_mass_kg);
  out += format_printf("  payload                      %10.4f kg\n", b.parts.payload_kg);
  out += format_printf("  hydrogen loaded              %10.4f kg  (usable %.4f kg; the tank holds %.4f kg)\n",
                       b.hydrogen_kg, b.usable_hydrogen_kg, b.tank_capacity_kg);
  out += format_printf("  tank vessel                  %10.4f kg  (%.2f L)\n", b.parts.tank_vessel_kg,
                       b.tank_volume_L);
  out += format_printf("  fuel cell net rating         %10.1f W   (gross %.1f W)\n",
                       net_rated_power_W(b.aircraft.fuel_cell), b.aircraft.fuel_cell.rated_power_W);
  out += format_printf("  battery                      %10.4f kg  (%.1f Wh, state of charge %.2f)\n",
                       b.aircraft.battery.mass_kg, battery_capacity_Wh(b.aircraft.battery),
                       b.aircraft.battery.initial_state_of_charge);
  out += format_printf("  thrust-to-weight (eq. 82)    %10.3f\n", a.thrust_to_weight);
  const double usable_tw = usable_thrust_to_weight(d.study, b.aircraft, b.takeoff_mass_kg);
  if (usable_tw >= 0.0) {
    out += format_printf("  usable thrust-to-weight      %10.3f  (moments balanced: pitch, roll, yaw)\n", usable_tw);
  }
  if (d.transition_simulated) {
    out += format_printf("  segment 2: the simulated transition, %.2f s at %.1f W\n",
                         d.study.mission.climb_transition_s, d.study.mission.transition_power_W);
  }

  if (mi.status == MissionStatus::ok) {
    out += "\nMission as built (eq. 60, 55-58)\n";
    out += format_printf("  %-20s %9s %9s %9s %9s %10s %8s\n", "segment", "time s", "power W",
                         "FC W", "batt W", "H2 g", "SoC end");
    const double cap = mi.battery_capacity_J;
    for (int i = 0; i < kSegmentCount; ++i) {
      const SegmentResult& s = mi.segments[i];
      const double soc = cap > 0.0 ? b.aircraft.battery.initial_state_of_charge -
                                         s.battery_depletion_J / cap
                                   : b.aircraft.battery.initial_state_of_charge;
      out += format_printf("  %-20s %9.1f %9.1f %9.1f %9.1f %10.3f %8.3f\n",
                           std::string(segment_name(static_cast<Segment>(i))).c_str(), s.duration_s,
                           s.power_W, s.fuel_cell_power_W, s.battery_power_W, s.hydrogen_kg * 1000.0,
                           soc);
    }
    out += format_printf("  hydrogen: needs %.4f kg, usable %.4f kg, left %.4f kg: reserve %.4f "
                         "of the hydrogen used (mission.reserve_fraction %.4f)\n",
                         a.hydrogen_needed_kg, b.usable_hydrogen_kg, a.hydrogen_left_kg,
                         a.reserve_achieved, d.study.mission.reserve_fraction);
    out += format_printf("  battery: lowest state of charge %.3f (allowed down to %.3f)\n",
                         mi.min_state_of_charge, 1.0 - b.aircraft.battery.depth_of_discharge);
  }

  out += "\nEndurance and range (all usable hydrogen, no reserve kept; still air)\n";
  auto row = [&](const char* name, const SteadyFlight& f) {
    out += format_printf("  %-26s %7.2f m/s %9.1f W  %s  %9.2f km  %s\n", name, f.airspeed_m_s,
                         f.power_W, hours(f.endurance_s).c_str(), f.range_m / 1000.0,
                         flight_note(f).c_str());
  };
  row("hover", a.hover);
  row("loiter (longest endurance)", a.loiter);
  row("cruise (mission speed)", a.cruise);
  row("best range", a.best_range);

  out += "\nEndurance against airspeed\n";
  out += format_printf("  %8s %9s %8s %10s %10s %11s  %s\n", "V m/s", "power W", "C_L", "H2 g/h",
                       "endurance", "range km", "");
  for (const SteadyFlight& f : a.speeds) {
    out += format_printf("  %8.2f %9.1f %8.3f %10.1f %10s %11.2f  %s\n", f.airspeed_m_s, f.power_W,
                         f.lift_coefficient, f.hydrogen_flow_kg_s * 1000.0 * kSecondsPerHour,
                         hours(f.endurance_s).c_str(), f.range_m / 1000.0, flight_note(f).c_str());
  }

  out += format_printf("\nPayload against range at %.4f kg takeoff mass (cruise at %.2f m/s)\n",
                       b.takeoff_mass_kg, d.study.mission.cruise_speed_m_s);
  out += format_printf("  %10s %10s %12s %10s %11s\n", "payload kg", "H2 kg", "takeoff kg",
                       "endurance", "range km");
  for (const PayloadRangePoint& p : a.payload_range) {
    out += format_printf("  %10.4f %10.4f %12.4f %10s %11.2f  %s%s\n", p.payload_kg, p.hydrogen_kg,
                         p.takeoff_mass_kg, hours(p.cruise.endurance_s).c_str(),
                         p.cruise.range_m / 1000.0, p.tank_full ? "tank full" : "",
                         p.cruise.limit == FlightLimit::not_flyable
                             ? (" not flyable: " + std::string(not_flyable_name(p.cruise.reason))).c_str()
                             : "");
  }

  const PublishedFigure& pub = d.study.published;
  if (pub.quantity != PublishedQuantity::none) {
    const double predicted = predicted_value(a, pub.quantity);
    const bool time = pub.quantity != PublishedQuantity::cruise_range_m &&
                      pub.quantity != PublishedQuantity::best_range_m;
    out += "\nPublished figure\n";
    out += format_printf("  %s: published %s, predicted %s, ratio %.3f\n",
                         published_quantity_name(pub.quantity).c_str(),
                         time ? hours(pub.value).c_str() : format_printf("%.1f km", pub.value / 1000.0).c_str(),
                         time ? hours(predicted).c_str() : format_printf("%.1f km", predicted / 1000.0).c_str(),
                         predicted / pub.value);
  }
  return out;
}

std::string analysis_report_json(const AsBuiltDesign& d) {
  const FixedAircraftAnalysis& a = d.analysis;
  const AsBuiltAircraft& b = a.built;
  const MissionResult& mi = a.mission;
  JsonWriter j;
  j.begin_object();
  j.field("study", d.study.name);
  j.field("mission_flown", mi.status == MissionStatus::ok);
  j.field("infeasibility", infeasibility_name(mi.reason));
  const std::string fails = failed_criteria(d.criteria);
  j.field("fails", fails);
  j.key("margins").begin_object();
  for (int k = 0; k < kCriterionCount; ++k) {
    // Only the criteria that apply (the others have no margin: +infinity).
    if (std::isfinite(d.criteria.margin[k])) j.field(criterion_name(k), d.criteria.margin[k]);
  }
  j.end_object();
  j.field("takeoff_mass_kg", b.takeoff_mass_kg);
  j.field("parts_kg", b.parts.total_kg);
  j.field("unitemised_kg", b.unitemised_kg);
  j.field("empty_mass_kg", b.empty_mass_kg);
  j.field("payload_kg", b.parts.payload_kg);
  j.field("hydrogen_loaded_kg", b.hydrogen_kg);
  j.field("hydrogen_usable_kg", b.usable_hydrogen_kg);
  j.field("tank_capacity_kg", b.tank_capacity_kg);
  j.field("tank_volume_L", b.tank_volume_L);
  j.field("tank_vessel_kg", b.parts.tank_vessel_kg);
  j.field("fuel_cell_rated_power_W", b.aircraft.fuel_cell.rated_power_W);
  j.field("fuel_cell_net_power_W", net_rated_power_W(b.aircraft.fuel_cell));
  j.field("battery_mass_kg", b.aircraft.battery.mass_kg);
  j.field("rotor_max_thrust_N", b.aircraft.rotor.max_thrust_N);
  j.field("thrust_to_weight", a.thrust_to_weight);
  if (const double usable_tw = usable_thrust_to_weight(d.study, b.aircraft, b.takeoff_mass_kg); usable_tw >= 0.0) {
    j.field("usable_thrust_to_weight", usable_tw);  // only where the 6-DOF layout applies
  }
  j.field("transition_simulated", d.transition_simulated);
  j.field("hydrogen_needed_kg", a.hydrogen_needed_kg);
  j.field("hydrogen_left_kg", a.hydrogen_left_kg);
  j.field("reserve_achieved", a.reserve_achieved);
  j.field("reserve_fraction", d.study.mission.reserve_fraction);
  j.field("battery_min_state_of_charge", mi.min_state_of_charge);
  j.key("segments");
  mission_segments_json(j, mi);
  j.key("hover");
  flight_json(j, a.hover);
  j.key("loiter");
  flight_json(j, a.loiter);
  j.key("cruise");
  flight_json(j, a.cruise);
  j.key("best_range");
  flight_json(j, a.best_range);
  j.key("speeds").begin_array();
  for (const SteadyFlight& f : a.speeds) flight_json(j, f);
  j.end_array();
  j.key("payload_range").begin_array();
  for (const PayloadRangePoint& p : a.payload_range) {
    j.begin_object();
    j.field("payload_kg", p.payload_kg);
    j.field("hydrogen_kg", p.hydrogen_kg);
    j.field("takeoff_mass_kg", p.takeoff_mass_kg);
    j.field("tank_full", p.tank_full);
    j.key("cruise");
    flight_json(j, p.cruise);
    j.end_object();
  }
  j.end_array();
  const PublishedFigure& pub = d.study.published;
  j.key("published").begin_object();
  j.field("quantity", published_quantity_name(pub.quantity));
  j.field("value", pub.value);
  const double predicted = predicted_value(a, pub.quantity);
  j.field("predicted", predicted);
  j.field("ratio", pub.value > 0.0 ? predicted / pub.value : 0.0);
  j.end_object();
  j.end_object();
  return j.str();
}

}  // namespace h2vtol
