#pragma once
// The 6-DOF side of a study (seed sections 5, 6.2, 7, 11): the sized design's flight model,
// trim, stability and the transition simulation, with their reports and the HDF5 time history.
#include <cstdint>
#include <string>

#include "h2vtol/engine/report.hpp"
#include "h2vtol/engine/study.hpp"
#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/transition.hpp"

namespace h2vtol {

// The flight model of a study's aircraft at takeoff mass `mass_kg`: geometry with the CG offset
// applied (every r_i shifted), inertia of eq. (2) times inertia.scale, the wing of the sizing
// model (C_L0, C_La of eq. 15 from the aspect ratio, C_D0, K of eq. 17, C_L,max) and the aero.*
// derivatives, the rotors' radius, disk area, T_max, FM and motor efficiency, air of the study.
AircraftDynamicsParams flight_model(const ModelParams& params, double mass_kg);

// The transition of the study's transition.* fields (degrees converted; target airspeed 0 ->
// mission.cruise_speed_m_s); turbulence seeded with `turbulence_seed`.
TransitionParams transition_params(const ModelParams& params, uint64_t turbulence_seed);

// The sized design with its flight model. With mission.transition_model = "simulated" the
// sizing is repeated with segment 2 flown at the simulated transition's mean power and time
// until the takeoff mass changes by less than sizing.tolerance_kg (at most 10 passes).
struct FlightDesign {
  SizedDesign sized;
  AircraftDynamicsParams model;
  TransitionParams transition;
  bool transition_simulated = false;  // the mission used the simulated transition
  TransitionResult transition_result;  // of the last pass, when simulated
  int transition_passes = 0;
};
// Throws DesignNotSized (an InputError) when the sizing does not converge.
class DesignNotSized : public InputError {
 public:
  using InputError::InputError;
};
FlightDesign size_for_flight(const Study& study);

// The sizing with the simulated transition in segment 2 (called by size_study for
// mission.transition_model = "simulated").
SizedDesign size_with_simulated_transition(const Study& study, TransitionResult* last = nullptr,
                                           int* passes = nullptr);

// h2vtol trim: hover (eq. 35-37), cruise (eq. 40-42), full tilt at the target airspeed with the
// elevator, and the corridor (airspeed x tilt grid). Returns the exit status: 0 when hover and
// cruise trim.
std::string trim_report(const FlightDesign& design, bool json, int* exit_code);

// h2vtol stability: linearisation at the hover trim (eigenvalues, Z_w, M_q, L_p of eq. 73-75),
// control authority (eq. 76-78 and the allocator's limits), motor-out hover trims, and the
// eigenvalues at the full-tilt cruise trim.
std::string stability_report(const FlightDesign& design, bool json);

// h2vtol simulate: the transition; `out_path` non-empty writes the time history (every
// `record_every` steps) to HDF5 (FILE.partial renamed when complete).
TransitionResult simulate_design(const FlightDesign& design, const std::string& out_path,
                                 int record_every);
std::string transition_report(const FlightDesign& design, const TransitionResult& result,
                              bool json);

}  // namespace h2vtol
