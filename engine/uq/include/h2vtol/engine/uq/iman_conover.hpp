#pragma once
// Iman-Conover rank correlation for a Latin hypercube (R. L. Iman and W. J. Conover, "A
// distribution-free approach to inducing rank correlation among input variables", Commun.
// Statist. Simul. Comput. B11(3), 311-334, 1982): the strata of each correlated column are
// rearranged, never moved, so every marginal keeps exactly one point per stratum while the
// columns' rank correlation approaches the target.
#include <cstdint>

#include <Eigen/Core>

namespace h2vtol {

// Fills out[j * m + a] (j < n, a < m = target_cholesky.rows()) with the stratum, in [0, n), of
// point j in column a; each column is a permutation of [0, n). `target_cholesky`: L_C with
// L_C L_C^T = C, the Pearson correlation wanted for the normal scores; `key` seeds the
// independent columns the rearrangement starts from (Xoshiro256**).
//
// Method (Iman and Conover 1982, sec. 3, with the sample-correlation correction of their eq.
// 4.2): S = n x m matrix whose columns are independent random permutations of the van der Waerden
// scores Phi^-1(k / (n + 1)), k = 1..n; T = the sample correlation of S, L_T its Cholesky factor;
// S* = S (L_T^-1)^T L_C^T has sample correlation exactly C; column a's strata follow the ranks of
// S*'s column a (ties, which have probability zero, broken by the point index). Where T is not
// positive definite (n <= m, e.g. n = 2) the correction is skipped: S* = S L_C^T.
void iman_conover_strata(uint64_t n, const Eigen::MatrixXd& target_cholesky, uint64_t key,
                         uint32_t* out);

}  // namespace h2vtol
