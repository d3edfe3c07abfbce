#pragma once
// Control allocators (seed section 7.3, eq. 49-50): the definitions of the templates declared in
// allocation.hpp (private to h2vtol_numerics). Each allocation_MxN.cpp instantiates one size,
// so the three heavy instantiations compile in parallel. The code is the former header code,
// moved and not rewritten (fixed-size Eigen), so every result is bit for bit what it was.
#include "h2vtol/numerics/allocation.hpp"

#include <array>
#include <cmath>

namespace h2vtol {

template <int M, int N>
  requires kPseudoInverseInstantiated<M, N>
Eigen::Matrix<double, N, 1> pseudo_inverse_allocate(const Eigen::Matrix<double, M, N>& B,
                                                   const Eigen::Matrix<double, M, 1>& u) {
  return Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, M, N>>(B).solve(u);
}

template <int M, int N>
  requires kAllocationInstantiated<M, N>
AllocationResult<M, N> bounded_allocate(const Eigen::Matrix<double, M, N>& B,
                                        const Eigen::Matrix<double, M, 1>& u,
                                        const Eigen::Matrix<double, N, 1>& lo,
                                        const Eigen::Matrix<double, N, 1>& hi,
                                        const Eigen::Matrix<double, N, 1>& a_nom,
                                        const BoundedAllocationOptions& o) {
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
