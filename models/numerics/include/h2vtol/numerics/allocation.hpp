#pragma once
// Control allocators (seed section 7.3, eq. 49-50). They take an effectiveness matrix B and
// actuator limits and know nothing of the aircraft (effectiveness.hpp builds B). Fixed-size
// Eigen throughout: no allocation.
#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace h2vtol {

// eq. (49): a = B^+ u, the minimum-norm least-squares solution, by a rank-revealing complete
// orthogonal decomposition (for full row rank B this is B^T (B B^T)^-1 u).
template <int M, int N>
Eigen::Matrix<double, N, 1> pseudo_inverse_allocate(const Eigen::Matrix<double, M, N>& B,
                                                   const Eigen::Matrix<double, M, 1>& u) {
  return Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, M, N>>(B).solve(u);
}

enum class AllocationStatus { achieved, saturated_least_squares, no_convergence };

template <int M, int N>
struct AllocationResult {
  AllocationStatus status;
  Eigen::Matrix<double, N, 1> a;          // actuator commands (thrusts), within the bounds
  Eigen::Matrix<double, M, 1> achieved;   // B a
  double residual_norm;                   // |B a - u|
  std::array<bool, N> at_lower;           // which actuators sit on a bound
  std::array<bool, N> at_upper;
  int iterations;
};

struct BoundedAllocationOptions {
  // Weight of the command error against the deviation from a_nom (Harkegard's WLS form):
  // min gamma |B a - u|^2 + |a - a_nom|^2 subject to lo <= a <= hi, which tends to eq. (50) as
  // gamma grows. The active set it finds is then polished exactly: the free actuators take
  // the gamma -> infinity solution of that set (least |B a - u|, then least |a - a_nom|), so
  // an attainable command is met to rounding. 1e6 keeps the stacked problem well conditioned
  // (its condition number is ~sqrt(gamma) |B|).
  double gamma = 1e6;
  double achieved_tolerance = 1e-6;  // |B a - u| <= tol (1 + |u|) counts as achieved
  int max_iterations = 100;
};

// eq. (50) with thrust limits, solved exactly (for the WLS form above) by the primal active-set
// method of Harkegard (2002), "Efficient active set algorithms for solving constrained least
// squares problems in aircraft control allocation". A failed motor is bounds [0, 0].
template <int M, int N>
AllocationResult<M, N> bounded_allocate(const Eigen::Matrix<double, M, N>& B,
                                        const Eigen::Matrix<double, M, 1>& u,
                                        const Eigen::Matrix<double, N, 1>& lo,
                                        const Eigen::Matrix<double, N, 1>& hi,
                                        const Eigen::Matrix<double, N, 1>& a_nom,
                                        const BoundedAllocationOptions& o = {}) {
  constexpr int K = M + N;
  using VN = Eigen::Matrix<double, N, 1>;
  using VK = Eigen::Matrix<double, K, 1>;
  // min |A a - b|^2, A = [sqrt(gamma) B; I], b = [sqrt(gamma) u; a_nom]: A has full column rank.
  const double sg = std::sqrt(o.gamma);
  Eigen::Matrix<double, K, N> A;
  A.template topRows<M>() = sg * B;
  A.template bottomRows<N>().setIdentity();
  VK b;
  b.template head<M>() = sg * u;
  b.template tail<N>() = a_nom;

  // Start at a_nom clamped into the bounds; the clamped ones are the working set.
  VN a = a_nom.cwiseMax(lo).cwiseMin(hi);
  std::array<int, N> w{};  // -1 at lower bound, +1 at upper, 0 free
  for (int i = 0; i < N; ++i) {
    if (lo[i] == hi[i] || a[i] <= lo[i]) w[i] = -1;
    else if (a[i] >= hi[i]) w[i] = +1;
  }
  int iter = 0;
  for (; iter < o.max_iterations; ++iter) {
    // Free columns; solve min |A_f p_f - (b - A a)| with the fixed ones held.
    int nf = 0;
    std::array<int, N> free_index{};
    for (int i = 0; i < N; ++i) {
      if (w[i] == 0) free_index[nf++] = i;
    }
    const VK d = b - A * a;
    VN p = VN::Zero();
    if (nf > 0) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, K, N> Af(K, nf);
      for (int k = 0; k < nf; ++k) Af.col(k) = A.col(free_index[k]);
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, N, 1> pf = Af.colPivHouseholderQr().solve(d);
      for (int k = 0; k < nf; ++k) p[free_index[k]] = pf[k];
    }
    const VN next = a + p;
    bool feasible = true;
    for (int k = 0; k < nf; ++k) {
      const int i = free_index[k];
      if (next[i] < lo[i] || next[i] > hi[i]) feasible = false;
    }
    if (feasible) {
      a = next;
      // Multipliers of the active bounds: gradient g = A^T (A a - b); optimal when g_i >= 0 at
      // a lower bound and g_i <= 0 at an upper one.
      const VN g = A.transpose() * (A * a - b);
      int worst = -1;
      double worst_value = -1e-12 * (1.0 + g.cwiseAbs().maxCoeff());
      for (int i = 0; i < N; ++i) {
        if (w[i] == 0 || lo[i] == hi[i]) continue;
        const double lambda = -w[i] * g[i];
        if (lambda < worst_value) {
          worst_value = lambda;
          worst = i;
        }
      }
      if (worst < 0) break;  // KKT conditions hold: optimal
      w[worst] = 0;
    } else {
      // Step to the first bound on the way and fix that actuator there.
      double alpha = 1.0;
      int blocking = -1;
      for (int k = 0; k < nf; ++k) {
        const int i = free_index[k];
        if (p[i] > 0.0 && a[i] + p[i] > hi[i]) {
          const double s = (hi[i] - a[i]) / p[i];
          if (s < alpha) {
            alpha = s;
            blocking = i;
          }
        } else if (p[i] < 0.0 && a[i] + p[i] < lo[i]) {
          const double s = (lo[i] - a[i]) / p[i];
          if (s < alpha) {
            alpha = s;
            blocking = i;
          }
        }
      }
      a += alpha * p;
      if (blocking >= 0) {
        w[blocking] = p[blocking] > 0.0 ? +1 : -1;
        a[blocking] = w[blocking] > 0 ? hi[blocking] : lo[blocking];
      }
    }
  }
  // Polish: on the final free set F, the exact limit of the WLS subproblem,
  // p = B_F^+ (u - B a) + (I - B_F^+ B_F) (a_nom - a)_F, kept if it stays inside the bounds.
  {
    int nf = 0;
    std::array<int, N> free_index{};
    for (int i = 0; i < N; ++i) {
      if (w[i] == 0) free_index[nf++] = i;
    }
    if (nf > 0) {
      Eigen::Matrix<double, M, Eigen::Dynamic, 0, M, N> Bf(M, nf);
      Eigen::Matrix<double, Eigen::Dynamic, 1, 0, N, 1> dn(nf);
      for (int k = 0; k < nf; ++k) {
        Bf.col(k) = B.col(free_index[k]);
        dn[k] = a_nom[free_index[k]] - a[free_index[k]];
      }
      const Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, M, Eigen::Dynamic, 0, M, N>>
          cod(Bf);
      const Eigen::Matrix<double, M, 1> du = u - B * a;
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, N, 1> p0 = cod.solve(du);
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, N, 1> pn = dn - cod.solve((Bf * dn).eval());
      bool inside = true;
      VN polished = a;
      for (int k = 0; k < nf; ++k) {
        const int i = free_index[k];
        polished[i] = a[i] + p0[k] + pn[k];
        inside = inside && polished[i] >= lo[i] - 1e-12 && polished[i] <= hi[i] + 1e-12;
      }
      if (inside) a = polished;
    }
  }
  AllocationResult<M, N> r;
  r.a = a.cwiseMax(lo).cwiseMin(hi);
  r.achieved = B * r.a;
  r.residual_norm = (r.achieved - u).norm();
  for (int i = 0; i < N; ++i) {
    r.at_lower[i] = r.a[i] <= lo[i];
    r.at_upper[i] = r.a[i] >= hi[i];
  }
  r.iterations = iter;
  if (iter >= o.max_iterations) {
    r.status = AllocationStatus::no_convergence;
  } else {
    r.status = r.residual_norm <= o.achieved_tolerance * (1.0 + u.norm())
                   ? AllocationStatus::achieved
                   : AllocationStatus::saturated_least_squares;
  }
  return r;
}

}  // namespace h2vtol
