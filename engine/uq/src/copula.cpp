#include "h2vtol/engine/uq/copula.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "math_policy.hpp"

namespace h2vtol {

double spearman_to_pearson(double rank) { return 2.0 * std::sin(kPi * rank / 6.0); }

GaussianCopula::GaussianCopula(std::vector<int> dimensions, const Eigen::MatrixXd& pearson)
    : dimensions_(std::move(dimensions)) {
  if (static_cast<int>(dimensions_.size()) > kMaxDimensions) {
    throw InputError("at most 64 correlated fields are supported");
  }
  cholesky_ = pearson.llt().matrixL();
}

void GaussianCopula::apply(double* point) const {
  if (dimensions_.empty()) return;
  const int m = static_cast<int>(dimensions_.size());
  double z[kMaxDimensions];
  for (int a = 0; a < m; ++a) z[a] = detail::normal_quantile(point[dimensions_[a]]);
  for (int a = 0; a < m; ++a) {
    double zc = 0.0;
    for (int b = 0; b <= a; ++b) zc += cholesky_(a, b) * z[b];
    point[dimensions_[a]] = std::clamp(detail::normal_cdf(zc), 0x1p-53, 1.0 - 0x1p-53);
  }
}

}  // namespace h2vtol
