#include "h2vtol/models/effectiveness.hpp"

#include <cmath>

namespace h2vtol {

VehicleGeometry seed_layout(double x_f, double x_r, double y_w, double radius_m, double c_q) {
  VehicleGeometry g;
  g.torque_coefficient = c_q;
  g.rotors = {{
      {Eigen::Vector3d(x_f, 0.0, 0.0), true, -1, radius_m},
      {Eigen::Vector3d(x_r, -y_w, 0.0), true, -1, radius_m},
      {Eigen::Vector3d(x_r, y_w, 0.0), true, -1, radius_m},
      {Eigen::Vector3d(0.0, -y_w, 0.0), false, +1, radius_m},
      {Eigen::Vector3d(0.0, y_w, 0.0), false, +1, radius_m},
  }};
  return g;
}

Eigen::Vector3d thrust_direction(double tilt_rad) {
  return Eigen::Vector3d(std::sin(tilt_rad), 0.0, -std::cos(tilt_rad));  // eq. (4)
}

Eigen::Matrix<double, 6, kRotorCount> wrench_effectiveness(const VehicleGeometry& g,
                                                           const std::array<double, 3>& tilt) {
  Eigen::Matrix<double, 6, kRotorCount> B;
  for (int i = 0; i < kRotorCount; ++i) {
    const RotorGeometry& r = g.rotors[static_cast<size_t>(i)];
    const double phi = r.tilts && i < 3 ? tilt[static_cast<size_t>(i)] : 0.0;
    const Eigen::Vector3d n = thrust_direction(phi);
    B.col(i).head<3>() = n;                                          // eq. (20)
    B.col(i).tail<3>() = r.position_m.cross(n)                       // eq. (27)
                         - r.spin * g.torque_coefficient * r.radius_m * n;  // eq. (30)-(31)
  }
  return B;
}

Eigen::Matrix<double, 4, kRotorCount> control_effectiveness(const VehicleGeometry& g,
                                                            const std::array<double, 3>& tilt) {
  return wrench_effectiveness(g, tilt).bottomRows<4>();
}

}  // namespace h2vtol
