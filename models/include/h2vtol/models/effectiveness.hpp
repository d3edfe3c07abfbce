#pragma once
// What the five motors can do: the effectiveness matrix of seed section 7 built from the
// geometry (eq. 4, 27-31) for any tilt state, kept apart from the allocators (allocation.hpp).
#include <Eigen/Dense>
#include <array>
#include <string>

#include "h2vtol/models/error.hpp"
#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

inline constexpr int kRotorCount = 5;

// The 6-DOF model's layout (three tilt rotors, two wing rotors) has kRotorCount rotors: a study
// flown by it (h2vtol simulate, trim, stability; study.kind = "transition") needs rotor.count = 5.
inline void validate_six_dof_rotor_count(int rotor_count) {
  if (rotor_count != kRotorCount) {
    throw InputError("rotor.count", "rotor.count = " + std::to_string(rotor_count) +
                                        ": the 6-DOF model has the seed's five rotors (rotor.count "
                                        "= " + std::to_string(kRotorCount) + ")");
  }
}

struct RotorGeometry {
  Eigen::Vector3d position_m;  // r_i from the CG in body axes (eq. 3)
  bool tilts;                  // rotors 1-3 tilt (section 3.1); 4-5 are fixed at phi = 0
  int spin;                    // +1 or -1, see reaction_torque below
  double radius_m;             // R_i of eq. (31)
};

struct VehicleGeometry {
  std::array<RotorGeometry, kRotorCount> rotors;
  double torque_coefficient = 0.01;  // C_Q of eq. (31)
};

// Allowed range of the torque coefficient.
inline constexpr FieldRange kTorqueCoefficientRange{0.0, false, 0.1, false};

// Seed 2.3's layout: rotor 1 at (x_f, 0, 0), 2 and 3 at (x_r, -+y_w, 0), 4 and 5 at (0, -+y_w, 0),
// spins as appendix B's yaw row (rotors 1-3 one way, 4-5 the other).
VehicleGeometry seed_layout(double x_front_m, double x_rear_m, double y_wing_m, double radius_m,
                            double torque_coefficient);

// Unit thrust direction of a rotor at tilt phi, eq. (4): n = [sin(phi), 0, -cos(phi)].
Eigen::Vector3d thrust_direction(double tilt_rad);

// The 6 x 5 matrix mapping rotor thrusts T_i to the body wrench [F_B; M_B]:
// column i = [n_i; r_i x n_i - spin_i C_Q R_i n_i] (eq. 20, 27, 30-31). The reaction torque
// convention: a rotor with spin = +1 turns about +n_i, so the body feels -C_Q T_i R_i n_i; in
// hover n_i = -z_B and it adds +C_Q T_i R_i to M_z. `tilt_rad` gives rotors 1-3's tilts.
// Sign check against the seed: row M_x is -y_i and row M_y is +x_i cos(phi_i) in hover, as
// eq. (28), (29) and (48) have it; appendix B's pitch row (-x_f, -x_r, ...) has the opposite
// sign -- we follow eq. (27)-(30).
Eigen::Matrix<double, 6, kRotorCount> wrench_effectiveness(const VehicleGeometry& g,
                                                           const std::array<double, 3>& tilt_rad);

// The control channels of eq. (45), u = [F_z, M_x, M_y, M_z] (F_z in body axes, negative up):
// rows 3-6 of the wrench matrix (eq. 47-48).
Eigen::Matrix<double, 4, kRotorCount> control_effectiveness(const VehicleGeometry& g,
                                                            const std::array<double, 3>& tilt_rad);

}  // namespace h2vtol
