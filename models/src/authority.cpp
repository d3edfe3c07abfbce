#include "h2vtol/models/authority.hpp"

#include <cmath>

#include "h2vtol/numerics/allocation.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/controls.hpp"

namespace h2vtol {

ControlAuthority hover_control_authority(const VehicleGeometry& g, double mass_kg,
                                         const Eigen::Vector3d& inertia,
                                         const std::array<double, kRotorCount>& min_thrust_N,
                                         const std::array<double, kRotorCount>& max_thrust_N,
                                         double max_tilt) {
  ControlAuthority a{};
  const double y_w = std::abs(g.rotors[4].position_m.y());
  const double x_1 = g.rotors[0].position_m.x();
  const double x_r = g.rotors[1].position_m.x();
  a.seed_roll_moment_Nm = 2.0 * y_w * max_thrust_N[4];                      // eq. (76)
  a.seed_roll_acceleration_rad_s2 = a.seed_roll_moment_Nm / inertia.x();    // eq. (77)
  a.seed_pitch_moment_Nm =
      max_thrust_N[0] * x_1 - 0.5 * (min_thrust_N[1] + min_thrust_N[2]) * x_r;  // eq. (78)

  const Eigen::Matrix<double, 4, kRotorCount> B = control_effectiveness(g, {0.0, 0.0, 0.0});
  Eigen::Matrix<double, kRotorCount, 1> lo, hi, nominal;
  const double weight = mass_kg * kGravity_m_s2;
  for (int i = 0; i < kRotorCount; ++i) {
    lo[i] = min_thrust_N[static_cast<size_t>(i)];
    hi[i] = max_thrust_N[static_cast<size_t>(i)];
    nominal[i] = weight / kRotorCount;
  }
  for (int axis = 0; axis < 3; ++axis) {
    // The attainable moments about one axis at hover form an interval containing 0 (when hover
    // trims at all): bisect its positive end.
    double ok = 0.0, bad = 1.0;
    auto attainable = [&](double moment) {
      Eigen::Matrix<double, 4, 1> u(-weight, 0.0, 0.0, 0.0);
      u[1 + axis] = moment;
      if (max_tilt > 0.0) {
        return allocate_hover_with_tilt(g, u, min_thrust_N, max_thrust_N, max_tilt,
                                        weight / kRotorCount)
            .achieved;
      }
      return bounded_allocate(B, u, lo, hi, nominal).status == AllocationStatus::achieved;
    };
    if (!attainable(0.0)) {
      a.max_moment_Nm[axis] = 0.0;
      continue;
    }
    while (attainable(bad) && bad < 1e6) {
      ok = bad;
      bad *= 2.0;
    }
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (ok + bad);
      (attainable(mid) ? ok : bad) = mid;
    }
    a.max_moment_Nm[axis] = ok;
  }
  a.max_angular_acceleration_rad_s2 = a.max_moment_Nm.cwiseQuotient(inertia);  // eq. (77)
  return a;
}

}  // namespace h2vtol
