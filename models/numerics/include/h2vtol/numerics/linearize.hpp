#pragma once
// Linearisation (seed section 11.2, eq. 71-72): A = df/dx and B = df/du by central differences
// at any trim (x0, u0), and the eigenvalues of A (Eigen's EigenSolver). Generic in the state and
// input sizes; f(x, u) returns dx/dt.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace h2vtol {

template <int N, int M>
struct Linearization {
  Eigen::Matrix<double, N, N> A;  // eq. (72) stability matrix
  Eigen::Matrix<double, N, M> B;  // eq. (72) control matrix
};

// Central differences with step h_j = relative_step * max(1, |z_j|): error O(h^2).
template <int N, int M, class F>
Linearization<N, M> linearize(F&& f, const Eigen::Matrix<double, N, 1>& x0,
                              const Eigen::Matrix<double, M, 1>& u0, double relative_step = 1e-6) {
  Linearization<N, M> lin;
  for (int j = 0; j < N; ++j) {
    const double h = relative_step * std::max(1.0, std::abs(x0[j]));
    Eigen::Matrix<double, N, 1> xp = x0, xm = x0;
    xp[j] += h;
    xm[j] -= h;
    lin.A.col(j) = (f(xp, u0) - f(xm, u0)) / (2.0 * h);
  }
  for (int j = 0; j < M; ++j) {
    const double h = relative_step * std::max(1.0, std::abs(u0[j]));
    Eigen::Matrix<double, M, 1> up = u0, um = u0;
    up[j] += h;
    um[j] -= h;
    lin.B.col(j) = (f(x0, up) - f(x0, um)) / (2.0 * h);
  }
  return lin;
}

// Eigenvalues of A (the modes of eq. 72): stable when every real part is negative.
template <int N>
Eigen::Matrix<std::complex<double>, N, 1> eigenvalues(const Eigen::Matrix<double, N, N>& A) {
  return Eigen::EigenSolver<Eigen::Matrix<double, N, N>>(A, false).eigenvalues();
}

}  // namespace h2vtol
