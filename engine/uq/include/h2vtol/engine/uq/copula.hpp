#pragma once
// Gaussian copula: correlated uniforms from independent ones, with the marginals untouched
// (z = Phi^-1(u), z' = L z, u' = Phi(z'), L the Cholesky factor of the Pearson correlation).
#include <vector>

#include <Eigen/Core>

namespace h2vtol {

// The Pearson correlation of the Gaussian copula whose Spearman rank correlation is `rank`:
// r = 2 sin(pi rho_s / 6).
double spearman_to_pearson(double rank);

class GaussianCopula {
 public:
  static constexpr int kMaxDimensions = 64;

  GaussianCopula() = default;
  // `dimensions`: the positions, in a point, of the correlated coordinates; `pearson`: their
  // correlation matrix (positive definite; checked by whoever built it). Throws InputError for
  // more than kMaxDimensions.
  GaussianCopula(std::vector<int> dimensions, const Eigen::MatrixXd& pearson);

  bool empty() const { return dimensions_.empty(); }
  // The positions of the correlated coordinates, and L with L L^T = the Pearson matrix (the
  // target of the Iman-Conover rearrangement of a Latin hypercube, iman_conover.hpp).
  const std::vector<int>& dimensions() const { return dimensions_; }
  const Eigen::MatrixXd& cholesky() const { return cholesky_; }
  // Replaces the correlated coordinates of `point` (each in (0, 1)) by their correlated values,
  // each kept inside [2^-53, 1 - 2^-53].
  void apply(double* point) const;

 private:
  std::vector<int> dimensions_;
  Eigen::MatrixXd cholesky_;
};

}  // namespace h2vtol
