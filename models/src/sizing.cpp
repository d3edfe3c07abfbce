#include "h2vtol/models/sizing.hpp"

#include "check.hpp"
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
  }
  return "unknown";
}

double fixed_mass_kg(const AircraftParams& ac) {
  return ac.mass.airframe_kg + stack_mass_kg(ac.fuel_cell) + ac.battery.mass_kg +
         ac.mass.avionics_kg + ac.mass.payload_kg;
}

SizingResult size_aircraft(const AircraftParams& ac, const MissionParams& mission,
                           const SizingParams& sizing, const Air& air, bool with_metrics) {
  SizingResult result;  // every member is assigned below (the history only up to its count)
  result.metrics = Metrics{};
  const double fixed = fixed_mass_kg(ac);
  const double gd = ac.storage.gravimetric_density;
  const double usable = ac.storage.usable_fraction;
  const double fc_kg = stack_mass_kg(ac.fuel_cell);

  // m_total^(0) from the guessed hydrogen, eq. (66).
  const double m0 = fixed + tank_system_mass_kg(sizing.initial_hydrogen_kg, gd);
  MissionInfeasibility reason = MissionInfeasibility::none;

  // One pass of eq. (64)-(66): fly at m, size the hydrogen, rebuild the mass.
  auto update = [&](double m_total, double* next) {
    const MissionResult flown = fly_mission(ac, mission, m_total, air);
    if (flown.status != MissionStatus::ok) {
      reason = flown.reason;
      return false;
    }
    // eq. (65): (1 + f_reserve) E / (eta LHV) -- per segment, so a varying eta_FC is honoured;
    // the tank is filled so that the usable share covers it.
    const double hydrogen_loaded = flown.hydrogen_with_reserve_kg / usable;
    *next = fixed + tank_system_mass_kg(hydrogen_loaded, gd);  // eq. (66)
    return true;
  };

  const FixedPointOptions options{sizing.tolerance_kg, sizing.max_iterations, sizing.relaxation,
                                  sizing.max_takeoff_mass_kg};
  const FixedPointStatus fp = iterate_fixed_point(update, m0, options, result.mass_history_kg);
  result.iterations = result.mass_history_kg.iterations;
  const double m_final = result.mass_history_kg.x[result.iterations];

  switch (fp) {
    case FixedPointStatus::converged: result.status = SizingStatus::converged; break;
    case FixedPointStatus::max_iterations: result.status = SizingStatus::max_iterations; break;
    case FixedPointStatus::diverged: result.status = SizingStatus::diverged; break;
    case FixedPointStatus::map_failed: result.status = SizingStatus::infeasible; break;
  }
  result.infeasibility = reason;

  // The design at the final iterate, its hydrogen consistent with eq. (66) exactly. A run that
  // left [0, max_takeoff_mass_kg] reports the start point instead (the history keeps the rest).
  const double m_design = m_final >= 0.0 && m_final <= sizing.max_takeoff_mass_kg ? m_final : m0;
  const double hydrogen = (m_design - fixed) * gd;
  result.masses = mass_breakdown(ac.mass, fc_kg, ac.battery.mass_kg, hydrogen, gd);
  result.mission = fly_mission(ac, mission, m_design, air);
  result.hydrogen_required_kg = result.mission.hydrogen_with_reserve_kg / usable;
  if (with_metrics) result.metrics = compute_metrics(ac, m_design, hydrogen, result.mission, air);
  return result;
}

}  // namespace h2vtol
