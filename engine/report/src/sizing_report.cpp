#include "h2vtol/engine/report/sizing_report.hpp"


#include <string>

#include "h2vtol/engine/io/json.hpp"
#include "h2vtol/engine/report/format.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/mass.hpp"
#include "h2vtol/models/storage.hpp"
#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/evaluation/hover_split.hpp"

namespace h2vtol {
namespace {

const char* yes_no(bool ok) { return ok ? "ok" : "FAIL"; }

}  // namespace

std::string sizing_report_text(const SizedDesign& d) {
  const SizingResult& r = d.result;
  const MassBreakdown& m = r.masses;
  const MissionResult& mi = r.mission;
  const Metrics& x = r.metrics;
  std::string out;
  out += "h2vtol size: " + d.study.name + (d.study.source_path.empty() ? "" : " (" + d.study.source_path + ")") + "\n";
  out += format_printf("status: %s after %d iteration%s",
             std::string(sizing_status_name(r.status)).c_str(), r.iterations,
             r.iterations == 1 ? "" : "s");
  if (r.status == SizingStatus::infeasible) {
    out += " (" + std::string(infeasibility_name(r.infeasibility)) + ")";
  }
  if (r.closure == SizingClosure::bracketed) {
    out += " (closed by the bracketing root solve: the fixed-point iteration ended " +
           std::string(r.fixed_point == FixedPointStatus::diverged ? "diverged" : "at max_iterations") +
           ")";
  }
  if (r.status == SizingStatus::no_closure) {
    out += format_printf(" (no mass closure below sizing.max_takeoff_mass_kg = %g kg)",
                         d.study.sizing.max_takeoff_mass_kg);
  }
  if (r.status == SizingStatus::converged && !d.checks.all_ok()) {
    out += ", but the design fails: " + failed_criteria(d.checks);
  }
  for (const std::string& w : design_warnings(r)) out += "\nwarning: " + w;
  out += "\n\nMass breakdown (eq. 1, 66)\n";
  auto mass_row = [&](const char* name, double kg) {
    out += format_printf("  %-28s %10.4f kg  %5.1f %%\n", name, kg, 100.0 * kg / m.total_kg);
  };
  mass_row("airframe", m.airframe_kg);
  mass_row("fuel cell stack", m.fuel_cell_kg);
  mass_row("hydrogen (loaded)", m.hydrogen_kg);
  mass_row("tank vessel (dry)", m.tank_vessel_kg);
  mass_row("  tank system m_H2/GD (eq.59)", m.tank_system_kg);
  mass_row("battery", m.battery_kg);
  mass_row("avionics", m.avionics_kg);
  mass_row("payload", m.payload_kg);
  const ComponentBreakdown& cb = m.components;
  if (cb.motors_kg > 0.0) mass_row("motors (Budinger 2020)", cb.motors_kg);
  if (cb.escs_kg > 0.0) mass_row("ESCs (Budinger 2020)", cb.escs_kg);
  if (cb.propellers_kg > 0.0) mass_row("rotor blades", cb.propellers_kg);
  if (cb.wing_kg > 0.0) mass_row("wing structure", cb.wing_kg);
  if (cb.balance_of_plant_kg > 0.0) mass_row("fuel cell balance of plant", cb.balance_of_plant_kg);
  out += format_printf("  %-28s %10.4f kg\n", "takeoff mass", m.total_kg);
  const AircraftParams& ac = r.aircraft;
  out += format_printf("  tank volume %.3f L at %.0f bar (%.2f kg/m3 of hydrogen at %.1f K)\n",
                       m.tank_volume_L, tank_pressure_bar(ac.storage),
                       tank_pressure_bar(ac.storage) > 0.0
                           ? hydrogen_density_kg_m3(tank_pressure_bar(ac.storage) * 1e5,
                                                    ac.storage.temperature_K)
                           : 0.0,
                       ac.storage.temperature_K);
  out += format_printf("  fuel cell rated %.1f W (net %.1f W)%s, battery %.3f kg (%.1f Wh, %.0f W)%s,"
                       " rotor max thrust %.2f N each%s\n",
                       ac.fuel_cell.rated_power_W, net_rated_power_W(ac.fuel_cell),
                       ac.fuel_cell.sizing != FuelCellSizing::given ? " sized" : "",
                       ac.battery.mass_kg, battery_capacity_Wh(ac.battery),
                       battery_max_power_W(ac.battery),
                       ac.battery.sizing != BatterySizing::given ? " sized" : "",
                       ac.rotor.max_thrust_N,
                       ac.rotor.mass_model == PropulsionMassModel::scaled ? " (sized)" : "");
  const Eigen::Matrix3d inertia = diagonal_inertia_tensor(m.total_kg, d.study.aircraft.inertia);
  out += format_printf("  inertia (eq. 2, principal)  I_xx %.4f, I_yy %.4f, I_zz %.4f kg m2\n",
             inertia(0, 0), inertia(1, 1), inertia(2, 2));

  if (mi.status == MissionStatus::ok) {
    out += "\nMission segments (eq. 60, 55)\n";
    out += format_printf("  %-20s %9s %9s %9s %9s %9s %9s %6s %9s\n", "segment", "time min", "V air", "V gnd",
               "power W", "energy Wh", "FC W", "eta", "H2 g");
    for (int i = 0; i < kSegmentCount; ++i) {
      const SegmentResult& s = mi.segments[i];
      out += format_printf("  %-20s %9.2f %9.2f %9.2f %9.1f %9.2f %9.1f %6.3f %9.3f\n",
                 std::string(segment_name(static_cast<Segment>(i))).c_str(), s.duration_s / 60.0,
                 s.airspeed_m_s, s.ground_speed_m_s, s.power_W, s.energy_J / kJoulePerWh,
                 s.fuel_cell_power_W, s.fuel_cell_efficiency, s.hydrogen_kg * 1000.0);
    }
    out += format_printf("  %-20s %9.2f %49.2f %26.3f\n", "total", mi.duration_s / 60.0,
               mi.energy_J / kJoulePerWh, mi.hydrogen_kg * 1000.0);
    out += "\nPowers\n";
    out += format_printf("  hover (eq. 38)            %10.1f W\n", mi.hover_power_W);
    out += format_printf("  climb/transition          %10.1f W\n", mi.transition_power_W);
    const bool winged = r.aircraft.wing.type != WingType::none;
    out += format_printf(winged ? "  cruise (eq. 43)           %10.1f W\n"
                                : "  cruise (eq. 12, edgewise) %10.1f W\n",
                         mi.cruise_power_W);
    out += format_printf("  loiter                    %10.1f W%s\n", mi.loiter_power_W,
               d.study.mission.loiter_mode == LoiterMode::hover ? " (hover)" : "");
    if (winged) {
      const WingFlight& w = mi.cruise_wing;
      out += "\nCruise wing (eq. 14-17, 40-42)\n";
      out += format_printf("  C_L used %.4f, C_L required %.4f, alpha %.2f deg, L/W %.3f, C_D %.5f, D %.3f N%s\n",
                 w.lift_coefficient, w.required_lift_coefficient, w.angle_of_attack_rad * kRadToDeg,
                 w.lift_to_weight, w.drag_coefficient, w.drag_N, w.stalled ? " STALLED" : "");
    }
  }
  out += "\nHydrogen\n";
  out += format_printf("  mission (eq. 57)          %10.5f kg\n", mi.hydrogen_kg);
  out += format_printf("  with reserve (eq. 58)     %10.5f kg (f_reserve %.2f)\n", mi.hydrogen_with_reserve_kg,
             d.study.mission.reserve_fraction);
  out += format_printf("  loaded (eq. 65 / usable)  %10.5f kg (design %.5f kg)\n", r.hydrogen_required_kg,
             m.hydrogen_kg);
  out += format_printf("  battery energy above FC rating %.2f Wh of %.2f Wh capacity\n",
             mi.battery_energy_J / kJoulePerWh, mi.battery_capacity_J / kJoulePerWh);
  if (mi.battery_recharge_J > 0.0 || ac.battery.depth_of_discharge < 1.0 ||
      ac.battery.initial_state_of_charge < 1.0) {
    out += format_printf("  battery recharged %.2f Wh; lowest state of charge %.3f (allowed %.3f)\n",
                         mi.battery_recharge_J / kJoulePerWh, mi.min_state_of_charge,
                         1.0 - ac.battery.depth_of_discharge);
  }

  out += "\nMetrics (section 12, 9.3, 13.3)\n";
  out += format_printf("  disk loading (eq. 79)     %10.2f N/m2\n", x.disk_loading_N_m2);
  out += format_printf("  power loading (eq. 80)    %10.4f N/W = %.2f g/W\n", x.power_loading_N_W,
             x.power_loading_g_W);
  out += format_printf("  wing loading (eq. 81)     %10.2f N/m2\n", x.wing_loading_N_m2);
  out += format_printf("  thrust-to-weight (eq. 82) %10.3f (required >= %.2f)\n", x.thrust_to_weight,
             d.study.requirements.min_thrust_to_weight);
  const double usable_tw = usable_thrust_to_weight(d.study, r.aircraft, r.masses.total_kg);
  if (usable_tw >= 0.0) {
    out += format_printf("  usable thrust-to-weight   %10.3f (moments balanced: pitch, roll, yaw)\n", usable_tw);
  }
  out += format_printf("  energy density (eq. 83)   %10.2f Wh/kg\n", x.energy_density_Wh_kg);
  out += format_printf("  (L/D)max (eq. 61)         %10.3f\n", x.max_lift_to_drag);
  out += format_printf("  max range (eq. 62)        %10.2f km\n", x.max_range_m / 1000.0);
  out += format_printf("  min-power speed V_Pmin    %10.2f m/s (min-drag %.2f m/s; eq. 44 as printed %.2f m/s)\n",
             x.min_power_speed_m_s, x.min_drag_speed_m_s, x.seed_eq44_speed_m_s);
  out += format_printf("  max endurance (eq. 63)    %10.2f h\n", x.max_endurance_s / kSecondsPerHour);
  out += format_printf("  stall speed               %10.2f m/s\n", x.stall_speed_m_s);
  out += format_printf("  hover endurance (13.3)    %10.2f min\n", x.hover_endurance_s / 60.0);
  out += format_printf("  cruise range (13.3)       %10.2f km\n", x.cruise_range_m / 1000.0);

  const DesignChecks& c = d.checks;
  out += "\nChecks\n";
  out += format_printf("  thrust-to-weight %s, cruise stall %s, loiter stall %s, battery energy %s, "
             "peak power %s, fuel cell curve %s, landing hydrogen %s, ground speed %s, "
             "tank volume %s, rotor clearance %s\n",
             yes_no(c.thrust_to_weight_ok), yes_no(c.cruise_stall_ok), yes_no(c.loiter_stall_ok),
             yes_no(c.battery_ok), yes_no(c.power_ok), yes_no(c.fuel_cell_curve_ok),
             yes_no(c.hydrogen_ok), yes_no(c.ground_speed_ok), yes_no(c.tank_volume_ok),
             yes_no(c.rotor_clearance_ok));
  out += c.all_ok() ? "  design meets every check\n" : "  DESIGN FAILS A CHECK\n";

  out += "\nIteration history (eq. 64-68)\n";
  for (int k = 0; k <= r.iterations; ++k) {
    const double mk = r.mass_history_kg.x[k];
    out += format_printf("  m_total^(%d) = %.5f kg", k, mk);
    if (k > 0) out += format_printf("   change %+.5f kg", mk - r.mass_history_kg.x[k - 1]);
    out += "\n";
  }
  return out;
}

void mission_segments_json(JsonWriter& j, const MissionResult& mi) {
  j.begin_array();
  for (int i = 0; i < kSegmentCount; ++i) {
    const SegmentResult& s = mi.segments[i];
    j.begin_object();
    j.field("name", segment_name(static_cast<Segment>(i)));
    j.field("duration_s", s.duration_s);
    j.field("airspeed_m_s", s.airspeed_m_s);
    j.field("ground_speed_m_s", s.ground_speed_m_s);
    j.field("power_W", s.power_W);
    j.field("energy_Wh", s.energy_J / kJoulePerWh);
    j.field("fuel_cell_power_W", s.fuel_cell_power_W);
    j.field("battery_power_W", s.battery_power_W);
    j.field("fuel_cell_efficiency", s.fuel_cell_efficiency);
    j.field("hydrogen_kg", s.hydrogen_kg);
    j.field("recharge_s", s.recharge_s);
    j.field("battery_depletion_J", s.battery_depletion_J);
    j.end_object();
  }
  j.end_array();
}

std::string sizing_report_json(const SizedDesign& d) {
  const SizingResult& r = d.result;
  const MissionResult& mi = r.mission;
  const Metrics& x = r.metrics;
  JsonWriter j;
  j.begin_object();
  j.field("study", d.study.name);
  j.field("status", sizing_status_name(r.status));
  j.field("closure", r.closure == SizingClosure::fixed_point ? "fixed_point"
                     : r.closure == SizingClosure::bracketed ? "bracketed"
                                                             : "none");
  j.field("fails", failed_criteria(d.checks));
  j.key("warnings").begin_array();
  for (const std::string& w : design_warnings(r)) j.value(w);
  j.end_array();
  j.field("infeasibility", infeasibility_name(r.infeasibility));
  j.field("iterations", r.iterations);
  j.field("takeoff_mass_kg", r.masses.total_kg);
  j.field("hydrogen_mass_kg", r.masses.hydrogen_kg);
  j.field("hydrogen_required_kg", r.hydrogen_required_kg);
  j.field("tank_mass_kg", r.masses.tank_system_kg);
  j.field("tank_vessel_mass_kg", r.masses.tank_vessel_kg);
  j.key("masses_kg").begin_object();
  j.field("airframe", r.masses.airframe_kg);
  j.field("fuel_cell", r.masses.fuel_cell_kg);
  j.field("hydrogen", r.masses.hydrogen_kg);
  j.field("tank_vessel", r.masses.tank_vessel_kg);
  j.field("battery", r.masses.battery_kg);
  j.field("avionics", r.masses.avionics_kg);
  j.field("payload", r.masses.payload_kg);
  j.field("motors", r.masses.components.motors_kg);
  j.field("escs", r.masses.components.escs_kg);
  j.field("rotor_blades", r.masses.components.propellers_kg);
  j.field("wing", r.masses.components.wing_kg);
  j.field("fuel_cell_balance_of_plant", r.masses.components.balance_of_plant_kg);
  j.field("total", r.masses.total_kg);
  j.end_object();
  j.field("tank_volume_L", r.masses.tank_volume_L);
  j.field("fuel_cell_rated_power_W", r.aircraft.fuel_cell.rated_power_W);
  j.field("battery_mass_kg", r.aircraft.battery.mass_kg);
  j.field("battery_min_state_of_charge", mi.min_state_of_charge);
  j.field("rotor_max_thrust_N", r.aircraft.rotor.max_thrust_N);
  const Eigen::Matrix3d inertia =
      diagonal_inertia_tensor(r.masses.total_kg, d.study.aircraft.inertia);
  j.key("inertia_kg_m2").begin_object();
  j.field("Ixx", inertia(0, 0));
  j.field("Iyy", inertia(1, 1));
  j.field("Izz", inertia(2, 2));
  j.end_object();
  j.field("hover_power_W", mi.hover_power_W);
  j.field("transition_power_W", mi.transition_power_W);
  j.field("cruise_power_W", mi.cruise_power_W);
  j.field("loiter_power_W", mi.loiter_power_W);
  j.field("mission_energy_Wh", mi.energy_J / kJoulePerWh);
  j.field("mission_hydrogen_kg", mi.hydrogen_kg);
  j.field("battery_energy_used_Wh", mi.battery_energy_J / kJoulePerWh);
  j.field("battery_capacity_Wh", mi.battery_capacity_J / kJoulePerWh);
  j.key("segments");
  mission_segments_json(j, mi);
  j.field("cruise_lift_coefficient", mi.cruise_wing.lift_coefficient);
  j.field("cruise_required_lift_coefficient", mi.cruise_wing.required_lift_coefficient);
  j.field("cruise_drag_N", mi.cruise_wing.drag_N);
  j.field("wing_loading_N_m2", x.wing_loading_N_m2);
  j.field("disk_loading_N_m2", x.disk_loading_N_m2);
  j.field("power_loading_g_W", x.power_loading_g_W);
  j.field("thrust_to_weight", x.thrust_to_weight);
  {
    // The collective thrust with the moments balanced over the weight (hover_split.hpp); only
    // where the 6-DOF layout applies.
    const double usable_tw = usable_thrust_to_weight(d.study, d.result.aircraft, d.result.masses.total_kg);
    if (usable_tw >= 0.0) j.field("usable_thrust_to_weight", usable_tw);
  }
  j.field("energy_density_Wh_kg", x.energy_density_Wh_kg);
  j.field("max_lift_to_drag", x.max_lift_to_drag);
  j.field("max_range_km", x.max_range_m / 1000.0);
  j.field("min_power_speed_m_s", x.min_power_speed_m_s);
  j.field("min_drag_speed_m_s", x.min_drag_speed_m_s);
  j.field("seed_eq44_speed_m_s", x.seed_eq44_speed_m_s);
  j.field("max_endurance_h", x.max_endurance_s / kSecondsPerHour);
  j.field("stall_speed_m_s", x.stall_speed_m_s);
  j.field("hover_endurance_min", x.hover_endurance_s / 60.0);
  j.field("cruise_range_km", x.cruise_range_m / 1000.0);
  j.key("checks").begin_object();
  j.field("thrust_to_weight", d.checks.thrust_to_weight_ok);
  j.field("cruise_stall", d.checks.cruise_stall_ok);
  j.field("loiter_stall", d.checks.loiter_stall_ok);
  j.field("battery", d.checks.battery_ok);
  j.field("power", d.checks.power_ok);
  j.field("fuel_cell_curve", d.checks.fuel_cell_curve_ok);
  j.field("hydrogen", d.checks.hydrogen_ok);
  j.field("ground_speed", d.checks.ground_speed_ok);
  j.field("tank_volume", d.checks.tank_volume_ok);
  j.field("rotor_clearance", d.checks.rotor_clearance_ok);
  j.field("all", d.checks.all_ok());
  j.end_object();
  j.key("mass_history_kg").begin_array();
  for (int k = 0; k <= r.iterations; ++k) j.value(r.mass_history_kg.x[k]);
  j.end_array();
  j.end_object();
  return j.str();
}

}  // namespace h2vtol
