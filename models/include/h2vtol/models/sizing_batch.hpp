#pragma once
// The sizing loop of seed section 10 (eq. 64-68, sizing.cpp size_aircraft) for a block of designs
// at once, in columns (structure of arrays): each iteration of the fixed point is one loop over
// the designs (the batch mission of mission_batch.hpp at each design's own mass, then eq. 65-66
// and 68), the designs that have converged masked (kept, not updated) until every one has left.
// size_aircraft stays the reference: the same operations in the same order, so a design that
// converges here has every column bit-identical to size_aircraft's result
// (tests/engine/test_design_space_batch.cpp holds it).
//
// Covered: what the batch mission covers (mission_batch_unsupported), with no component model
// (fuel_cell.sizing and battery.sizing "given", rotor.mass_model "in_airframe"), per design the
// mission's lanes plus the rotor radius and the wing area. A design whose fixed point does not
// converge (the mission cannot be flown, it diverges or reaches max_iterations: size_aircraft
// then falls back to its bracketing root solve) comes back with closed = 0 and must be sized by
// size_aircraft.
#include <array>
#include <cstddef>

#include "h2vtol/models/aircraft.hpp"
#include "h2vtol/models/atmosphere.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/models/mission_batch.hpp"
#include "h2vtol/models/sizing.hpp"

namespace h2vtol {

// The per-design values the sizing reads besides the mission's lanes (one column each).
enum class SizingLane : int {
  rotor_radius_m,  // the disk area of eq. (8)
  wing_area_m2,    // S of eq. (40)-(43)
};
inline constexpr int kSizingLaneCount = 2;

std::array<double, kSizingLaneCount> sizing_lane_values(const AircraftParams& aircraft);

// Null when size_aircraft_batch covers `aircraft` flying `mission`, else the reason it does not.
// With a hover download (wing.download_drag_coefficient > 0 on the seed_vtol layout) the
// download is the study's (computed once): the caller must not vary the radius or the wing area.
const char* sizing_batch_unsupported(const AircraftParams& aircraft, const MissionParams& mission);

// What is the same for every design.
struct SizingBatchDesign {
  // The mission's fixed parts (stack, battery and component masses, hover, cruise, segments,
  // fuel cell, battery); its two_rho_area and wing_area_m2 are replaced by the lanes.
  MissionBatchDesign mission;
  double density_kg_m3;
  double reserve_factor;  // 1 + f_reserve (eq. 58)
  double usable_fraction;
  bool gravimetric_tank;  // eq. (59), else per litre
  double vessel_kg_per_L, tank_volume_L, gas_kg_per_L;
  // sizing.*: m_H2^(0), epsilon of eq. (67), lambda of eq. (68), the runaway guard.
  double initial_hydrogen_kg, tolerance_kg, relaxation, max_takeoff_mass_kg;
  int max_iterations;  // capped at kMaxFixedPointIterations, as iterate_fixed_point does
};

// `gas_kg_per_L` = gas_kg_per_L(aircraft.storage) (storage.hpp).
SizingBatchDesign sizing_batch_design(const AircraftParams& aircraft, const MissionParams& mission,
                                      const SizingParams& sizing, const Air& air,
                                      double gas_kg_per_L);

// Per design, columns of n doubles.
struct SizingBatchColumns {
  double* closed;  // 1: the fixed point converged; 0: the design needs size_aircraft
  // Where closed: size_aircraft's result. mission.mass_kg = masses.total_kg,
  // mission.tank_system_kg = masses.tank_system_kg, the rest the mission flown at the closure
  // (as MissionBatchColumns: 0 where not flown).
  MissionBatchColumns mission;
  double* hydrogen_loaded_kg;  // masses.hydrogen_kg
  double* tank_volume_L;       // masses.tank_volume_L
};

// The columns of scratch size_aircraft_batch needs: kSizingBatchWorkColumns x n doubles.
inline constexpr int kSizingBatchWorkColumns = 6;

// mission_lanes[k]: the column of MissionLane k; sizing_lanes[k]: of SizingLane k.
void size_aircraft_batch(const SizingBatchDesign& design,
                         const std::array<const double*, kMissionLaneCount>& mission_lanes,
                         const std::array<const double*, kSizingLaneCount>& sizing_lanes,
                         std::size_t n, const SizingBatchColumns& out, double* work);

}  // namespace h2vtol
