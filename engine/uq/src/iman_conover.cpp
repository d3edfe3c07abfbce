#include "h2vtol/engine/uq/iman_conover.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <numeric>
#include <vector>

#include "h2vtol/numerics/random.hpp"
#include "math_policy.hpp"

namespace h2vtol {
namespace {

__extension__ typedef unsigned __int128 Uint128;

// Uniform integer in [0, bound), bound >= 1: Lemire's multiply-shift with rejection ("Fast
// random integer generation in an interval", ACM TOMACS 29(1), 2019), exactly unbiased.
uint64_t bounded(Xoshiro256StarStar& rng, uint64_t bound) {
  Uint128 m = static_cast<Uint128>(rng.next()) * bound;
  uint64_t low = static_cast<uint64_t>(m);
  if (low < bound) {
    const uint64_t threshold = (0 - bound) % bound;
    while (low < threshold) {
      m = static_cast<Uint128>(rng.next()) * bound;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

}  // namespace

void iman_conover_strata(uint64_t n, const Eigen::MatrixXd& target_cholesky, uint64_t key,
                         uint32_t* out) {
  const int m = static_cast<int>(target_cholesky.rows());
  const Eigen::Index rows = static_cast<Eigen::Index>(n);
  // van der Waerden scores, and m independent random permutations of them (Fisher-Yates).
  std::vector<double> score(n);
  for (uint64_t k = 0; k < n; ++k) {
    score[k] = detail::normal_quantile(static_cast<double>(k + 1) / static_cast<double>(n + 1));
  }
  Eigen::MatrixXd s(rows, m);
  Xoshiro256StarStar rng(key);
  std::vector<uint32_t> order(n);
  for (int a = 0; a < m; ++a) {
    std::iota(order.begin(), order.end(), 0u);
    for (uint64_t k = n; k > 1; --k) std::swap(order[k - 1], order[bounded(rng, k)]);
    for (uint64_t j = 0; j < n; ++j) s(static_cast<Eigen::Index>(j), a) = score[order[j]];
  }
  // T: the sample correlation of the columns (their means are zero up to rounding, the scores
  // being symmetric; they are subtracted all the same).
  Eigen::MatrixXd centred = s.rowwise() - s.colwise().mean();
  Eigen::MatrixXd cov = centred.transpose() * centred;
  const Eigen::VectorXd sd = cov.diagonal().cwiseSqrt();
  const Eigen::MatrixXd t = cov.cwiseQuotient(sd * sd.transpose());
  // S* = S A, A = (L_T^-1)^T L_C^T = U_T^-1 L_C^T with U_T = L_T^T.
  Eigen::MatrixXd a_matrix = target_cholesky.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(t);
  if (static_cast<int64_t>(n) > m && llt.info() == Eigen::Success) {
    a_matrix = llt.matrixU().solve(target_cholesky.transpose());
  }
  const Eigen::MatrixXd target = s * a_matrix;
  // Each column's strata in the order of its ranks.
  for (int a = 0; a < m; ++a) {
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) {
      const double vx = target(x, a), vy = target(y, a);
      return vx < vy || (vx == vy && x < y);
    });
    for (uint64_t k = 0; k < n; ++k) out[static_cast<uint64_t>(order[k]) * m + a] = static_cast<uint32_t>(k);
  }
}

}  // namespace h2vtol
