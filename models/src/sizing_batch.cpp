#include "h2vtol/models/sizing_batch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "h2vtol/models/components.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/fuel_cell.hpp"
#include "h2vtol/models/storage.hpp"
#include "h2vtol/numerics/fixed_point.hpp"
#include "h2vtol/numerics/select.hpp"
#include "mission_batch_sample.hpp"

namespace h2vtol {

std::array<double, kSizingLaneCount> sizing_lane_values(const AircraftParams& ac) {
  std::array<double, kSizingLaneCount> v{};
  v[static_cast<int>(SizingLane::rotor_radius_m)] = ac.rotor.radius_m;
  v[static_cast<int>(SizingLane::wing_area_m2)] = ac.wing.area_m2;
  return v;
}

const char* sizing_batch_unsupported(const AircraftParams& ac, const MissionParams& m) {
  if (const char* reason = mission_batch_unsupported(ac, m)) return reason;
  if (ac.fuel_cell.sizing != FuelCellSizing::given) {
    return "fuel_cell.sizing is not \"given\" (a component model)";
  }
  if (ac.battery.sizing != BatterySizing::given) {
    return "battery.sizing is not \"given\" (a component model)";
  }
  if (ac.rotor.mass_model == PropulsionMassModel::scaled) {
    return "rotor.mass_model = \"scaled\" (a component model)";
  }
  return nullptr;
}

SizingBatchDesign sizing_batch_design(const AircraftParams& ac, const MissionParams& m,
                                      const SizingParams& sizing, const Air& air,
                                      double gas_kg_per_L) {
  SizingBatchDesign d{};
  d.mission = mission_batch_design(ac, m, air, 0.0, 0.0, 0.0);
  d.density_kg_m3 = air.density_kg_m3;
  d.reserve_factor = 1.0 + m.reserve_fraction;
  d.usable_fraction = ac.storage.usable_fraction;
  d.gravimetric_tank = ac.storage.tank_model == TankModel::gravimetric;
  d.vessel_kg_per_L = vessel_kg_per_L(ac.storage);
  d.tank_volume_L = ac.storage.tank_volume_L;
  d.gas_kg_per_L = gas_kg_per_L;
  d.initial_hydrogen_kg = sizing.initial_hydrogen_kg;
  d.tolerance_kg = sizing.tolerance_kg;
  d.relaxation = sizing.relaxation;
  d.max_takeoff_mass_kg = sizing.max_takeoff_mass_kg;
  d.max_iterations = std::min(sizing.max_iterations, kMaxFixedPointIterations);
  return d;
}

namespace {

// The states of a design in the loop.
constexpr double kIterating = 0.0;
constexpr double kConverged = 1.0;
constexpr double kNotClosed = 2.0;  // map failed, diverged or max_iterations: size_aircraft

// storage.cpp size_tank for `h` of hydrogen loaded, GD `gd`: the volume and the system mass.
struct Tank {
  double volume_L, system_kg;
};
inline Tank tank_of(const SizingBatchDesign& d, double h, double gd) {
  const double gas_volume_L = pick(d.gas_kg_per_L > 0.0, h / d.gas_kg_per_L, 0.0);
  const double volume_L = pick(d.tank_volume_L > 0.0, d.tank_volume_L, gas_volume_L);
  const double per_litre = d.vessel_kg_per_L * volume_L + h;
  return {volume_L, pick(d.gravimetric_tank, h / gd, per_litre)};  // eq. (59) or per litre
}

template <bool kRecharge>
void size_columns(const SizingBatchDesign& d,
                  const std::array<const double*, kMissionLaneCount>& lanes,
                  const std::array<const double*, kSizingLaneCount>& sizing_lanes, std::size_t n,
                  const SizingBatchColumns& out, double* work) {
  auto lane = [&lanes](MissionLane l) { return lanes[static_cast<int>(l)]; };
  const double* __restrict airframe = lane(MissionLane::airframe_kg);
  const double* __restrict payload = lane(MissionLane::payload_kg);
  const double* __restrict avionics = lane(MissionLane::avionics_kg);
  const double* __restrict avionics_W = lane(MissionLane::avionics_W);
  const double* __restrict fc_eff = lane(MissionLane::fuel_cell_efficiency);
  const double* __restrict gd = lane(MissionLane::gravimetric_density);
  const double* __restrict fm = lane(MissionLane::figure_of_merit);
  const double* __restrict eta_m = lane(MissionLane::motor_efficiency);
  const double* __restrict eta_p = lane(MissionLane::propulsive_efficiency);
  const double* __restrict cd0 = lane(MissionLane::zero_lift_drag_coefficient);
  const double* __restrict k_ind = lane(MissionLane::induced_drag_factor);
  const double* __restrict speed = lane(MissionLane::cruise_speed_m_s);
  const double* __restrict head_out = lane(MissionLane::headwind_out_m_s);
  const double* __restrict head_ret = lane(MissionLane::headwind_return_m_s);
  const double* __restrict radius = sizing_lanes[static_cast<int>(SizingLane::rotor_radius_m)];
  const double* __restrict area = sizing_lanes[static_cast<int>(SizingLane::wing_area_m2)];
  double* __restrict fixed = work;           // fixed_mass_kg
  double* __restrict x = work + n;           // the iterate m_total^(k)
  double* __restrict previous = work + 2 * n;  // the previous step
  double* __restrict same_way = work + 3 * n;  // iterate_fixed_point's counters
  double* __restrict alternating = work + 4 * n;
  double* __restrict state = work + 5 * n;
  const MissionBatchDesign& md = d.mission;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double gs_out_floor = md.cruise_out_m > 0.0 ? 0.0 : -kInf;
  const double gs_ret_floor = md.cruise_return_m > 0.0 ? 0.0 : -kInf;
  const double rho = d.density_kg_m3;
  auto sample_lanes = [&](std::size_t j) {
    return detail::MissionSampleLanes{avionics_W[j], fc_eff[j], fm[j],    eta_m[j],
                                      eta_p[j],      cd0[j],    k_ind[j], speed[j],
                                      head_out[j],   head_ret[j]};
  };
  // rotor.cpp vertical_flight_power: 2 rho A with A = pi R^2 (disk_area_m2).
  auto two_rho_area = [rho](double r) { return 2.0 * rho * (kPi * r * r); };

  // m_total^(0) from the guessed hydrogen, eq. (66) (sizing.cpp fixed_mass_kg, in its order).
#pragma GCC ivdep
  for (std::size_t j = 0; j < n; ++j) {
    const double f = airframe[j] + md.stack_kg + md.battery_kg + avionics[j] + payload[j] +
                     md.components_kg;
    fixed[j] = f;
    x[j] = f + tank_of(d, d.initial_hydrogen_kg, gd[j]).system_kg;
    previous[j] = 0.0;
    same_way[j] = 0.0;
    alternating[j] = 0.0;
    state[j] = kIterating;
  }

  // iterate_fixed_point (fixed_point.hpp), one pass over the designs per iteration.
  const double lambda = d.relaxation, tolerance = d.tolerance_kg, max_x = d.max_takeoff_mass_kg;
  const double reserve = d.reserve_factor, usable = d.usable_fraction;
  std::size_t iterating = n;
  for (int k = 1; k <= d.max_iterations && iterating > 0; ++k) {
    const bool later = k > 1;
    std::size_t still = 0;
#pragma GCC ivdep
    for (std::size_t j = 0; j < n; ++j) {
      const double xj = x[j];
      const detail::MissionSample r = detail::fly_sample<kRecharge>(
          md, xj, two_rho_area(radius[j]), area[j], sample_lanes(j), gs_out_floor, gs_ret_floor);
      // eq. (58), (65): the hydrogen with its reserve, loaded so the usable share covers it.
      const double loaded = reserve * r.hydrogen_kg / usable;
      const double fx = fixed[j] + tank_of(d, loaded, gd[j]).system_kg;  // eq. (66)
      const double next = lambda * fx + (1.0 - lambda) * xj;               // eq. (68)
      const double step = next - xj;
      const double prev = previous[j];
      const bool grows = later && std::abs(step) > std::abs(prev);
      const bool same = (step > 0.0) == (prev > 0.0);
      const double sw = grows && same ? same_way[j] + 1.0 : 0.0;
      const double alt = grows && !same ? alternating[j] + 1.0 : 0.0;
      // In iterate_fixed_point's order: the map fails (a leg not flown), next is not finite or
      // outside [0, max_x] (diverged), the step is below the tolerance (converged, eq. 67), the
      // steps grow (diverged).
      const bool fails = !r.flown || !std::isfinite(next) || next < 0.0 || next > max_x;
      const bool converged = std::abs(step) < tolerance;
      const bool diverged = sw >= 3.0 || alt >= 4.0;
      const double outcome = fails       ? kNotClosed
                             : converged ? kConverged
                             : diverged  ? kNotClosed
                                         : kIterating;
      const bool active = state[j] == kIterating;
      state[j] = active ? outcome : state[j];
      x[j] = active ? next : xj;
      previous[j] = active ? step : prev;
      same_way[j] = active ? sw : same_way[j];
      alternating[j] = active ? alt : alternating[j];
      still += active && outcome == kIterating ? 1u : 0u;
    }
    iterating = still;
  }

  // The design at the closure (size_aircraft after the loop): the mission flown at m_design,
  // the hydrogen for the system mass (eq. 66 exactly), the breakdown (sizing.cpp mass_breakdown).
  MissionBatchColumns o = out.mission;
  double* __restrict o_closed = out.closed;
  double* __restrict o_loaded = out.hydrogen_loaded_kg;
  double* __restrict o_volume = out.tank_volume_L;
  double* __restrict o_mass = o.mass_kg;
  double* __restrict o_tank = o.tank_system_kg;
  double* __restrict o_flown = o.flown;
  double* __restrict o_h2 = o.hydrogen_kg;
  double* __restrict o_energy = o.energy_J;
  double* __restrict o_hover = o.hover_power_W;
  double* __restrict o_cruise = o.cruise_power_W;
  double* __restrict o_peak = o.peak_power_W;
  double* __restrict o_batt = o.battery_energy_J;
  double* __restrict o_time = o.duration_s;
  double* __restrict o_depl = o.max_battery_depletion_J;
  double* __restrict o_cl = o.cruise_lift_coefficient;
  double* __restrict o_cl_req = o.cruise_required_lift_coefficient;
#pragma GCC ivdep
  for (std::size_t j = 0; j < n; ++j) {
    const double m_design = x[j];  // converged: in [0, max_takeoff_mass_kg]
    const detail::MissionSample r = detail::fly_sample<kRecharge>(
        md, m_design, two_rho_area(radius[j]), area[j], sample_lanes(j), gs_out_floor,
        gs_ret_floor);
    // storage.cpp hydrogen_for_system_mass_kg of m_design - fixed_mass_kg, at least 0.
    const double system = m_design - fixed[j];
    const double per_volume = pick(d.tank_volume_L > 0.0, system - d.vessel_kg_per_L * d.tank_volume_L,
                                   system / (1.0 + d.vessel_kg_per_L / d.gas_kg_per_L));
    const double hydrogen = max_of(0.0, pick(d.gravimetric_tank, system * gd[j], per_volume));
    const Tank tank = tank_of(d, hydrogen, gd[j]);
    // eq. (66) in mass_breakdown's order.
    const double total = airframe[j] + md.stack_kg + tank.system_kg + md.battery_kg +
                         avionics[j] + payload[j] + md.components_kg;
    const bool flown = r.flown;
    o_closed[j] = state[j] == kConverged ? 1.0 : 0.0;
    o_loaded[j] = hydrogen;
    o_volume[j] = tank.volume_L;
    o_mass[j] = total;
    o_tank[j] = tank.system_kg;
    o_flown[j] = flown ? 1.0 : 0.0;
    o_h2[j] = flown ? r.hydrogen_kg : 0.0;
    o_energy[j] = flown ? r.energy_J : 0.0;
    o_hover[j] = flown ? r.hover_power_W : 0.0;
    o_cruise[j] = flown ? r.cruise_power_W : 0.0;
    o_peak[j] = flown ? r.peak_power_W : 0.0;
    o_batt[j] = flown ? r.battery_energy_J : 0.0;
    o_time[j] = flown ? r.duration_s : 0.0;
    o_depl[j] = flown ? r.max_battery_depletion_J : 0.0;
    o_cl[j] = flown ? r.cruise_lift_coefficient : 0.0;
    o_cl_req[j] = flown ? r.cruise_required_lift_coefficient : 0.0;
  }
}

}  // namespace

void size_aircraft_batch(const SizingBatchDesign& design,
                         const std::array<const double*, kMissionLaneCount>& mission_lanes,
                         const std::array<const double*, kSizingLaneCount>& sizing_lanes,
                         std::size_t n, const SizingBatchColumns& out, double* work) {
  if (design.mission.recharge_power_W > 0.0) {
    size_columns<true>(design, mission_lanes, sizing_lanes, n, out, work);
  } else {
    size_columns<false>(design, mission_lanes, sizing_lanes, n, out, work);
  }
}

}  // namespace h2vtol
