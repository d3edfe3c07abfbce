#include "h2vtol/engine/evaluation/hover_split.hpp"

#include <cmath>
#include <string>

#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/thrust_capacity.hpp"
#include "h2vtol/models/trim.hpp"

namespace h2vtol {

namespace {
bool six_dof_layout(const ModelParams& p) {
  return p.aircraft.rotor.layout == RotorLayout::seed_vtol && p.aircraft.rotor.count == kRotorCount;
}
}  // namespace

HoverThrustShares trimmed_hover_shares(const ModelParams& p) {
  if (!six_dof_layout(p)) {
    throw InputError("rotor.hover_thrust_split",
                     "rotor.hover_thrust_split = \"trimmed\": needs the 6-DOF hover trim, "
                     "rotor.layout = \"seed_vtol\" with rotor.count = 5");
  }
  // The shares do not depend on the mass: trim 1 kg with bounds far above its weight (each
  // rotor up to 10 m g: no bound active), so that only the balance sets them.
  constexpr double kMass_kg = 1.0;
  const AircraftDynamicsParams m = flight_model(p, kMass_kg);
  std::array<double, kRotorCount> lo{}, hi{};
  hi.fill(10.0 * kMass_kg * kGravity_m_s2);
  const HoverTrim t = trim_hover(m.geometry, kMass_kg, lo, hi);
  if (t.status != TrimStatus::trimmed) {
    throw InputError("rotor.hover_thrust_split",
                     "rotor.hover_thrust_split = \"trimmed\": the layout has no hover trim "
                     "(residual " + std::to_string(t.residual_norm) + "); use \"equal\"");
  }
  double total = 0.0;
  for (double T : t.thrust_N) total += T;
  HoverThrustShares s{};
  double sum = 0.0;
  for (int i = 0; i < kRotorCount; ++i) {
    const auto si = static_cast<size_t>(i);
    s.share[si] = t.thrust_N[si] / total;
    sum += s.share[si] * std::sqrt(s.share[si]);  // s_i^(3/2)
  }
  // sum_i (s_i T)^(3/2) / (n (T / n)^(3/2)) = sqrt(n) sum_i s_i^(3/2).
  s.power_factor = std::sqrt(static_cast<double>(kRotorCount)) * sum;
  return s;
}

const AircraftParams& hover_split_aircraft(const ModelParams& p, AircraftParams& storage) {
  if (p.aircraft.rotor.hover_thrust_split == HoverThrustSplit::equal) return p.aircraft;
  storage = p.aircraft;
  storage.rotor.hover_split_power_factor = trimmed_hover_shares(p).power_factor;
  return storage;
}

double usable_thrust_to_weight(const ModelParams& p, const AircraftParams& aircraft, double mass) {
  if (!six_dof_layout(p) || !(mass > 0.0)) return -1.0;
  ModelParams built = p;
  built.aircraft = aircraft;  // the sized or built components (thrust limit)
  const AircraftDynamicsParams m = flight_model(built, mass);
  std::array<double, kRotorCount> t_max{};
  t_max.fill(aircraft.rotor.max_thrust_N);
  return max_balanced_thrust_N(m.geometry, t_max) / (mass * kGravity_m_s2);
}

}  // namespace h2vtol
