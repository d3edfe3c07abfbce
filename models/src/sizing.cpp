#include "h2vtol/models/sizing.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"
#include "h2vtol/models/components.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/storage.hpp"

namespace h2vtol {

void validate(const SizingParams& s) {
  detail::require_range("sizing.initial_hydrogen_kg", s.initial_hydrogen_kg,
                        kInitialHydrogenRange_kg);
  detail::require_range("sizing.tolerance_kg", s.tolerance_kg, kSizingToleranceRange_kg);
  detail::require_range("sizing.max_iterations", s.max_iterations, kSizingIterationsRange);
  detail::require_efficiency("sizing.relaxation", s.relaxation);
  detail::require_range("sizing.max_takeoff_mass_kg", s.max_takeoff_mass_kg,
                        kMaxTakeoffMassRange_kg);
}

std::string_view sizing_status_name(SizingStatus s) {
  switch (s) {
    case SizingStatus::converged: return "converged";
    case SizingStatus::max_iterations: return "max_iterations";
    case SizingStatus::diverged: return "diverged";
    case SizingStatus::infeasible: return "infeasible";
    case SizingStatus::no_closure: return "no_closure";
  }
  return "unknown";
}

double fixed_mass_kg(const AircraftParams& ac) {
  return ac.mass.airframe_kg + stack_mass_kg(ac.fuel_cell) + ac.battery.mass_kg +
         ac.mass.avionics_kg + ac.mass.payload_kg + component_breakdown(ac).total_kg;
}

MassBreakdown mass_breakdown(const AircraftParams& ac, double hydrogen_kg) {
  return mass_breakdown(ac, hydrogen_kg, gas_kg_per_L(ac.storage));
}

MassBreakdown mass_breakdown(const AircraftParams& ac, double hydrogen_kg, double rho_L) {
  MassBreakdown b{};
  b.airframe_kg = ac.mass.airframe_kg;
  b.fuel_cell_kg = stack_mass_kg(ac.fuel_cell);
  b.battery_kg = ac.battery.mass_kg;
  b.avionics_kg = ac.mass.avionics_kg;
  b.payload_kg = ac.mass.payload_kg;
  b.hydrogen_kg = hydrogen_kg;
  const TankSizing tank = size_tank(ac.storage, hydrogen_kg, rho_L);  // eq. (59) or per litre
  b.tank_system_kg = tank.system_kg;
  b.tank_vessel_kg = tank.vessel_kg;
  b.tank_volume_L = tank.volume_L;
  b.components = component_breakdown(ac);
  // eq. (66)
  b.total_kg = b.airframe_kg + b.fuel_cell_kg + b.tank_system_kg + b.battery_kg + b.avionics_kg +
               b.payload_kg + b.components.total_kg;
  return b;
}

AircraftParams size_components(const AircraftParams& ac, const MissionParams& mission,
                               const MissionPowers& p, const Air& air) {
  AircraftParams s = ac;
  FuelCellParams& fc = s.fuel_cell;
  if (fc.sizing != FuelCellSizing::given) {
    // The largest power of a segment that is flown (duration > 0).
    auto flown = [&](double seconds, double power) { return seconds > 0.0 ? power : 0.0; };
    const double cruise = std::max(
        {flown(mission.cruise_out_m, p.cruise_power_W), flown(mission.cruise_return_m, p.cruise_power_W),
         flown(mission.loiter_s, p.loiter_power_W)});
    const double peak = std::max(
        {cruise, flown(mission.takeoff_hover_s, p.hover_power_W),
         flown(mission.climb_transition_s, p.transition_power_W),
         flown(mission.transition_landing_s, p.hover_power_W)});
    double need = peak;
    if (fc.sizing == FuelCellSizing::continuous && cruise > 0.0) {
      need = cruise + ac.battery.recharge_power_W;
    }
    if (need > 0.0) {
      const double rating = fc.power_margin * need / (1.0 - fc.parasitic_fraction);
      // The polarization stack grows with its rating: more cell area at the same curve, so each
      // segment sits at the same share of the stack's maximum.
      if (fc.model == FuelCellModel::polarization) fc.cell_area_cm2 *= rating / fc.rated_power_W;
      fc.rated_power_W = rating;
    }
  }
  size_drive(s, p.mass_kg, air);
  return s;
}

void size_drive(AircraftParams& aircraft, double mass_kg, const Air& air) {
  if (aircraft.rotor.mass_model != PropulsionMassModel::scaled) return;
  const PropulsionSizing drive = size_propulsion(aircraft.rotor, mass_kg, air);
  aircraft.rotor.max_thrust_N = drive.max_thrust_per_rotor_N;
  aircraft.components.motors_kg = aircraft.rotor.count * drive.motor_kg;
  aircraft.components.escs_kg = aircraft.rotor.count * drive.esc_kg;
}

double sized_battery_mass_kg(const BatteryParams& b, const MissionResult& flown) {
  const double usable = b.initial_state_of_charge - (1.0 - b.depth_of_discharge);  // > 0
  const double for_energy =
      flown.max_battery_depletion_J / kJoulePerWh / (b.specific_energy_Wh_kg * usable);
  const double for_power = flown.battery_peak_power_W / b.specific_power_W_kg;
  // A hair (1e-12) above the larger need: a battery sized to its depth of discharge (or its
  // power) must not read as below it by the rounding of the criteria's own products.
  return std::max(for_energy, for_power) * (1.0 + 1e-12);
}

bool design_at_mass(const AircraftParams& ac, const MissionParams& mission, double mass_kg,
                    const Air& air, AircraftParams* sized, MissionResult* flown) {
  const MissionPowers powers = mission_powers(ac, mission, mass_kg, air);
  if (powers.status != MissionStatus::ok) {
    *sized = ac;
    *flown = account_mission(ac, mission, powers);
    return false;
  }
  *sized = size_components(ac, mission, powers, air);
  *flown = account_mission(*sized, mission, powers);
  if (ac.battery.sizing == BatterySizing::mission) {
    sized->battery.mass_kg = sized_battery_mass_kg(ac.battery, *flown);
    judge_battery(*sized, *flown);
  }
  return true;
}

AircraftParams with_sized_components(const AircraftParams& as_built, const AircraftParams& sized) {
  AircraftParams a = as_built;
  if (as_built.fuel_cell.sizing != FuelCellSizing::given) {
    a.fuel_cell.rated_power_W = sized.fuel_cell.rated_power_W;
    a.fuel_cell.cell_area_cm2 = sized.fuel_cell.cell_area_cm2;
  }
  if (as_built.battery.sizing == BatterySizing::mission) a.battery.mass_kg = sized.battery.mass_kg;
  if (as_built.rotor.mass_model == PropulsionMassModel::scaled) {
    a.rotor.max_thrust_N = sized.rotor.max_thrust_N;
    a.components = sized.components;
  }
  return a;
}

namespace {
bool any_component_model(const AircraftParams& ac) {
  return ac.fuel_cell.sizing != FuelCellSizing::given ||
         ac.battery.sizing != BatterySizing::given ||
         ac.rotor.mass_model == PropulsionMassModel::scaled;
}
}  // namespace

SizingResult size_aircraft(const AircraftParams& ac, const MissionParams& mission,
                           const SizingParams& sizing, const Air& air, bool with_metrics) {
  return size_aircraft(ac, mission, sizing, air, with_metrics, gas_kg_per_L(ac.storage));
}

SizingResult size_aircraft(const AircraftParams& ac, const MissionParams& mission,
                           const SizingParams& sizing, const Air& air, bool with_metrics,
                           double rho_L) {
  // The storage is never sized (size_components keeps it): one gas density for every tank.
  SizingResult result;  // every member is assigned below (the history only up to its count)
  result.metrics = Metrics{};
  const bool sizes_components = any_component_model(ac);
  const double usable = ac.storage.usable_fraction;
  MissionInfeasibility reason = MissionInfeasibility::none;

  // One pass of eq. (64)-(66), generalised: fly at m with the components sized for m, size the
  // hydrogen, rebuild the mass.
  AircraftParams sized = ac;
  MissionResult flown;
  auto update = [&](double m_total, double* next) {
    if (sizes_components) {
      if (!design_at_mass(ac, mission, m_total, air, &sized, &flown)) {
        reason = flown.reason;
        return false;
      }
    } else {
      flown = fly_mission(ac, mission, m_total, air);
      if (flown.status != MissionStatus::ok) {
        reason = flown.reason;
        return false;
      }
    }
    const AircraftParams& a = sizes_components ? sized : ac;
    // eq. (65): (1 + f_reserve) E / (eta LHV) -- per segment, so a varying eta_FC is honoured;
    // the tank is filled so that the usable share covers it.
    const double hydrogen_loaded = flown.hydrogen_with_reserve_kg / usable;
    *next = fixed_mass_kg(a) + size_tank(a.storage, hydrogen_loaded, rho_L).system_kg;  // eq. (66)
    return true;
  };

  // m_total^(0) from the guessed hydrogen, eq. (66).
  const double fixed0 = fixed_mass_kg(ac);
  const double m0 = fixed0 + size_tank(ac.storage, sizing.initial_hydrogen_kg, rho_L).system_kg;
  const FixedPointOptions options{sizing.tolerance_kg, sizing.max_iterations, sizing.relaxation,
                                  sizing.max_takeoff_mass_kg};
  result.fixed_point = iterate_fixed_point(update, m0, options, result.mass_history_kg);
  result.iterations = result.mass_history_kg.iterations;
  double m_design = result.mass_history_kg.x[result.iterations];
  result.closure = SizingClosure::fixed_point;

  switch (result.fixed_point) {
    case FixedPointStatus::converged: result.status = SizingStatus::converged; break;
    case FixedPointStatus::map_failed:
      result.status = SizingStatus::infeasible;
      result.closure = SizingClosure::none;
      break;
    case FixedPointStatus::max_iterations:
    case FixedPointStatus::diverged: {
      // The iteration does not contract, or ran away from its start: solve F(m) - m = 0 for the
      // lightest closure on [the mass without hydrogen, max takeoff mass]. F(lo) - lo > 0 (the
      // tank weighs something); the first grid point where the residual turns negative brackets
      // the lightest root.
      auto residual = [&](double m) {
        double next = 0.0;
        update(m, &next);
        return next - m;
      };
      const double lo = std::max(fixed0, 1e-6);
      const double hi = sizing.max_takeoff_mass_kg;
      constexpr int kGrid = 64;
      double a = lo;
      double r_a = residual(a);
      result.status = SizingStatus::no_closure;
      result.closure = SizingClosure::none;
      for (int k = 1; k <= kGrid && hi > lo; ++k) {
        const double b = lo * std::pow(hi / lo, static_cast<double>(k) / kGrid);
        const double r_b = residual(b);
        if (r_a >= 0.0 && r_b <= 0.0) {
          m_design = illinois_root(residual, a, b, 0.1 * sizing.tolerance_kg);
          result.status = SizingStatus::converged;
          result.closure = SizingClosure::bracketed;
          break;
        }
        a = b;
        r_a = r_b;
      }
      if (result.status == SizingStatus::no_closure) m_design = m0;
      break;
    }
  }
  result.infeasibility = reason;

  // The design at the closure, its hydrogen consistent with eq. (66) exactly. A run without a
  // closure reports the start point instead (the history keeps the rest).
  if (!(m_design >= 0.0 && m_design <= sizing.max_takeoff_mass_kg)) m_design = m0;
  if (sizes_components) {
    design_at_mass(ac, mission, m_design, air, &sized, &result.mission);
  } else {
    sized = ac;
    result.mission = fly_mission(ac, mission, m_design, air);
  }
  result.aircraft = sized;
  const double hydrogen =
      std::max(0.0, hydrogen_for_system_mass_kg(sized.storage, m_design - fixed_mass_kg(sized), rho_L));
  result.masses = mass_breakdown(sized, hydrogen, rho_L);
  result.hydrogen_required_kg = result.mission.hydrogen_with_reserve_kg / usable;
  if (with_metrics) {
    result.metrics = compute_metrics(sized, m_design, hydrogen, result.mission, air);
  }
  return result;
}

}  // namespace h2vtol
