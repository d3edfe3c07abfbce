#include "h2vtol/models/transition_criteria.hpp"

#include <algorithm>
#include <cmath>

#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/transition.hpp"

namespace h2vtol {

void TransitionMetrics::observe(const State12& x, double airspeed, bool tilt_complete) {
  const double h = -x[state::z_E];
  altitude_loss_m = std::max(altitude_loss_m, start_altitude_m - h);
  altitude_gain_m = std::max(altitude_gain_m, h - start_altitude_m);
  max_pitch_rad = std::max(max_pitch_rad, std::abs(x[state::theta]));
  max_bank_rad = std::max(max_bank_rad, std::abs(x[state::phi]));
  // psi wrapped to [-pi, pi] (remainder: psi - 2 pi round(psi / 2 pi)), then its size.
  max_heading_deviation_rad =
      std::max(max_heading_deviation_rad, std::abs(std::remainder(x[state::psi], 2.0 * kPi)));
  max_track_deviation_m = std::max(max_track_deviation_m, std::abs(x[state::y_E]));
  max_airspeed_m_s = std::max(max_airspeed_m_s, airspeed);
  if (tilt_complete) min_wingborne_airspeed_m_s = std::min(min_wingborne_airspeed_m_s, airspeed);
}

std::uint32_t transition_failures(const TransitionParams& p, double stall_speed,
                                  const TransitionMetrics& m, const TransitionEnd& end) {
  std::uint32_t f = 0;
  if (end.diverged) f |= kTransitionDiverged;
  if (!end.reached || end.time_to_cruise_s > p.max_time_to_cruise_s) f |= kTransitionNotReached;
  if (m.altitude_loss_m > p.max_altitude_loss_m || end.hit_ground) f |= kTransitionAltitude;
  if (m.max_pitch_rad > p.max_pitch_rad) f |= kTransitionPitch;
  if (m.max_bank_rad > p.max_bank_rad) f |= kTransitionBank;
  if (m.max_heading_deviation_rad > p.max_heading_deviation_rad) f |= kTransitionHeading;
  if (m.max_track_deviation_m > p.max_track_deviation_m) f |= kTransitionTrack;
  // The wing-borne minimum: none when the tilt never completed (+inf) or the ratio is 0.
  if (p.min_airspeed_stall_ratio > 0.0 &&
      m.min_wingborne_airspeed_m_s < p.min_airspeed_stall_ratio * stall_speed) {
    f |= kTransitionAirspeedLow;
  }
  if (p.max_airspeed_ratio > 0.0 && m.max_airspeed_m_s > p.max_airspeed_ratio * p.target_airspeed_m_s) {
    f |= kTransitionAirspeedHigh;
  }
  if (p.saturation_criterion == SaturationCriterion::limit &&
      m.saturation_time_s > p.max_saturation_time_s) {
    f |= kTransitionSaturation;
  }
  return f;
}

}  // namespace h2vtol
