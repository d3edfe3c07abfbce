#include "h2vtol/engine/evaluation/motor_failure_cases.hpp"

#include <algorithm>
#include <cmath>

namespace h2vtol {

int failure_case_cell(double failed_rotor, double failure_phase, double failure_outcome) {
  auto code = [](double v, int count) {
    return std::clamp(static_cast<int>(std::lround(std::isfinite(v) ? v : 0.0)), 0, count - 1);
  };
  const int rotor = code(failed_rotor, kRotorCount + 1);
  const int phase = code(failure_phase, kFailurePhaseCount);
  const int outcome = code(failure_outcome, kFailureOutcomeCount);
  return (rotor * kFailurePhaseCount + phase) * kFailureOutcomeCount + outcome;
}

namespace {

FailureCase finished(FailureCase c) {
  c.flights = c.continued + c.landed + c.lost;
  auto share = [&](uint64_t k) {
    return c.flights ? static_cast<double>(k) / static_cast<double>(c.flights) : 0.0;
  };
  c.p_loss = share(c.lost);
  c.p_continued = share(c.continued);
  c.p_landed = share(c.landed);
  c.p_loss_ci95 = wilson_interval(c.lost, c.flights);
  c.p_continued_ci95 = wilson_interval(c.continued, c.flights);
  c.p_landed_ci95 = wilson_interval(c.landed, c.flights);
  return c;
}

}  // namespace

std::vector<FailureCase> failure_cases(const std::vector<uint64_t>& counts) {
  std::vector<FailureCase> out;
  if (counts.size() != static_cast<size_t>(kFailureCaseCells)) return out;
  FailureCase any, all;
  any.rotor = kAnyFailureCase;
  all.rotor = kAllFlightsCase;
  for (int rotor = 0; rotor <= kRotorCount; ++rotor) {
    for (int phase = 0; phase < kFailurePhaseCount; ++phase) {
      FailureCase c;
      c.rotor = rotor;
      c.phase = static_cast<FailurePhase>(phase);
      const size_t cell = static_cast<size_t>((rotor * kFailurePhaseCount + phase) * kFailureOutcomeCount);
      c.continued = counts[cell + static_cast<size_t>(FailureOutcome::continued)];
      c.landed = counts[cell + static_cast<size_t>(FailureOutcome::landed)];
      c.lost = counts[cell + static_cast<size_t>(FailureOutcome::lost)];
      for (FailureCase* total : {&all, rotor >= 1 ? &any : nullptr}) {
        if (!total) continue;
        total->continued += c.continued;
        total->landed += c.landed;
        total->lost += c.lost;
      }
      if (c.continued + c.landed + c.lost > 0) out.push_back(finished(c));
    }
  }
  if (any.continued + any.landed + any.lost > 0) out.push_back(finished(any));
  out.push_back(finished(all));
  return out;
}

}  // namespace h2vtol
