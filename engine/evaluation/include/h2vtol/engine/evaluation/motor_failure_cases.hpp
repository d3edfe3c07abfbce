#pragma once
// The motor-failure Monte Carlo's summary (issue 16 item 4): a transition study with
// failure.model other than "none" stores per sample failed_rotor, failure_time_s,
// failure_phase and failure_outcome (models/motor_failure.hpp codes), and counts its flown
// samples per cell (failed rotor 0-5, failure phase 0-5, outcome 0-2): cell
// (rotor * kFailurePhaseCount + phase) * kFailureOutcomeCount + outcome. A failure case is
// (rotor, phase); rotor 0 / phase none: the samples where no motor failed.
#include <cstdint>
#include <vector>

#include "h2vtol/engine/uq/statistics.hpp"
#include "h2vtol/models/motor_failure.hpp"
#include "h2vtol/models/effectiveness.hpp"

namespace h2vtol {

inline constexpr int kFailureCaseCells = (kRotorCount + 1) * kFailurePhaseCount * kFailureOutcomeCount;

// The cell of a row from its stored codes (clamped into range).
int failure_case_cell(double failed_rotor, double failure_phase, double failure_outcome);

struct FailureCase {
  int rotor = 0;  // 0: none failed
  FailurePhase phase = FailurePhase::none;
  uint64_t flights = 0;
  uint64_t continued = 0, landed = 0, lost = 0;
  // Shares of the case's flights and their Wilson 95 % intervals (statistics.hpp).
  double p_loss = 0.0, p_continued = 0.0, p_landed = 0.0;
  Interval p_loss_ci95, p_continued_ci95, p_landed_ci95;
};

inline constexpr int kAnyFailureCase = -1;  // FailureCase::rotor of the total over failures
inline constexpr int kAllFlightsCase = -2;   // and of the total over every flown sample

// The cases with flights, in cell order (rotor, then phase), then the total over the samples
// with a failure (rotor kAnyFailureCase, phase none; when there are any) and over every flown
// sample (kAllFlightsCase): P(loss of aircraft) per flight.
std::vector<FailureCase> failure_cases(const std::vector<uint64_t>& cell_counts);

}  // namespace h2vtol
