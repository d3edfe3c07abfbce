#include "h2vtol/models/thrust_capacity.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace h2vtol {

double max_balanced_thrust_N(const VehicleGeometry& g, const std::array<double, kRotorCount>& t_max) {
  const Eigen::Matrix<double, 6, kRotorCount> W = wrench_effectiveness(g, {0.0, 0.0, 0.0});
  const Eigen::Matrix<double, 3, kRotorCount> A = W.bottomRows<3>();  // M_x, M_y, M_z per N
  double scale = 0.0;  // of the moments, for the balance tolerance
  for (int i = 0; i < kRotorCount; ++i) {
    scale = std::max(scale, A.col(i).cwiseAbs().maxCoeff() * t_max[static_cast<size_t>(i)]);
  }
  const double tol = 1e-9 * std::max(scale, 1e-300);
  double best = 0.0;  // all thrusts 0 always balances
  // Each rotor: 0 (at 0), 1 (at T_max) or 2 (free); 3^5 = 243 candidates.
  int code_count = 1;
  for (int i = 0; i < kRotorCount; ++i) code_count *= 3;
  for (int code = 0; code < code_count; ++code) {
    std::array<int, kRotorCount> role{};
    int c = code, free = 0;
    for (int i = 0; i < kRotorCount; ++i) {
      role[static_cast<size_t>(i)] = c % 3;
      c /= 3;
      free += role[static_cast<size_t>(i)] == 2;
    }
    if (free > 3) continue;  // a vertex has at most 3 (the moment rows) free
    std::array<double, kRotorCount> T{};
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    Eigen::Matrix<double, 3, Eigen::Dynamic> Af(3, free);
    int k = 0;
    for (int i = 0; i < kRotorCount; ++i) {
      const auto si = static_cast<size_t>(i);
      if (role[si] == 2) {
        Af.col(k++) = A.col(i);
      } else {
        T[si] = role[si] == 1 ? t_max[si] : 0.0;
        rhs -= A.col(i) * T[si];
      }
    }
    if (free > 0) {
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Af);
      if (qr.rank() < free) continue;  // not a vertex: a bounded one with fewer free does it
      const Eigen::VectorXd x = qr.solve(rhs);
      k = 0;
      bool inside = true;
      for (int i = 0; i < kRotorCount; ++i) {
        const auto si = static_cast<size_t>(i);
        if (role[si] != 2) continue;
        T[si] = x[k++];
        const double slack = 1e-12 * std::max(t_max[si], 1.0);
        inside = inside && T[si] >= -slack && T[si] <= t_max[si] + slack;
        T[si] = std::clamp(T[si], 0.0, t_max[si]);
      }
      if (!inside) continue;
    }
    Eigen::Matrix<double, kRotorCount, 1> Tv;
    for (int i = 0; i < kRotorCount; ++i) Tv[i] = T[static_cast<size_t>(i)];
    if ((A * Tv).cwiseAbs().maxCoeff() > tol) continue;  // the moments do not balance
    best = std::max(best, Tv.sum());
  }
  return best;
}

}  // namespace h2vtol
