#pragma once
// Control allocators (seed section 7.3, eq. 49-50). They take an effectiveness matrix B and
// actuator limits and know nothing of the aircraft (effectiveness.hpp builds B). Fixed-size
// Eigen throughout: no allocation.
//
// The definitions live in models/numerics/src/allocation_impl.hpp and are compiled once, one
// size per models/numerics/src/allocation_MxN.cpp (in parallel), for the (M, N) pairs listed in
// kAllocationInstantiated / kPseudoInverseInstantiated below; every other translation unit only
// sees the declarations and the `extern template` lines. A new size is added in three places:
// the list here, an extern template line here, and an allocation_MxN.cpp.
#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace h2vtol {

// The (rows M, actuators N) pairs compiled in allocation_MxN.cpp. bounded_allocate:
//   4 x 5: hover, [F_z, M_x, M_y, M_z] from the five rotors (trim_hover, authority, tests);
//   5 x 6: [F_x, F_z, M_x, M_y, M_z] from five rotors and the elevator (transition trim, and
//          the transition allocation's pass 2);
//   4 x 6: [F_z, M_x, M_y, M_z] from five rotors and the differential tilt of rotors 2-3
//          (hover trim and authority with differential tilt, models/controls.hpp);
//   5 x 9 and 4 x 9: [F_x, F_z, M_x, M_y, M_z] and [F_z, M_x, M_y, M_z] from five rotors, the
//          differential tilt, elevator, ailerons and rudder (transition allocation, passes 2
//          and 1).
// pseudo_inverse_allocate: 4 x 5 only (the only size called). A call with another size fails
// to compile (constraint not satisfied) rather than to link.
template <int M, int N>
inline constexpr bool kAllocationInstantiated =
    (M == 4 && N == 5) || (M == 5 && N == 6) || (M == 4 && N == 6) || (M == 4 && N == 9) ||
    (M == 5 && N == 9);
template <int M, int N>
inline constexpr bool kPseudoInverseInstantiated = M == 4 && N == 5;

// eq. (49): a = B^+ u, the minimum-norm least-squares solution, by a rank-revealing complete
// orthogonal decomposition (for full row rank B this is B^T (B B^T)^-1 u).
template <int M, int N>
  requires kPseudoInverseInstantiated<M, N>
Eigen::Matrix<double, N, 1> pseudo_inverse_allocate(const Eigen::Matrix<double, M, N>& B,
                                                   const Eigen::Matrix<double, M, 1>& u);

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
  requires kAllocationInstantiated<M, N>
AllocationResult<M, N> bounded_allocate(const Eigen::Matrix<double, M, N>& B,
                                        const Eigen::Matrix<double, M, 1>& u,
                                        const Eigen::Matrix<double, N, 1>& lo,
                                        const Eigen::Matrix<double, N, 1>& hi,
                                        const Eigen::Matrix<double, N, 1>& a_nom,
                                        const BoundedAllocationOptions& o = {});

// Compiled once, in allocation_MxN.cpp (explicit instantiation declarations: no other translation
// unit instantiates them).
extern template Eigen::Matrix<double, 5, 1> pseudo_inverse_allocate<4, 5>(
    const Eigen::Matrix<double, 4, 5>&, const Eigen::Matrix<double, 4, 1>&);
extern template AllocationResult<4, 5> bounded_allocate<4, 5>(
    const Eigen::Matrix<double, 4, 5>&, const Eigen::Matrix<double, 4, 1>&,
    const Eigen::Matrix<double, 5, 1>&, const Eigen::Matrix<double, 5, 1>&,
    const Eigen::Matrix<double, 5, 1>&, const BoundedAllocationOptions&);
extern template AllocationResult<5, 6> bounded_allocate<5, 6>(
    const Eigen::Matrix<double, 5, 6>&, const Eigen::Matrix<double, 5, 1>&,
    const Eigen::Matrix<double, 6, 1>&, const Eigen::Matrix<double, 6, 1>&,
    const Eigen::Matrix<double, 6, 1>&, const BoundedAllocationOptions&);
extern template AllocationResult<4, 6> bounded_allocate<4, 6>(
    const Eigen::Matrix<double, 4, 6>&, const Eigen::Matrix<double, 4, 1>&,
    const Eigen::Matrix<double, 6, 1>&, const Eigen::Matrix<double, 6, 1>&,
    const Eigen::Matrix<double, 6, 1>&, const BoundedAllocationOptions&);
extern template AllocationResult<4, 9> bounded_allocate<4, 9>(
    const Eigen::Matrix<double, 4, 9>&, const Eigen::Matrix<double, 4, 1>&,
    const Eigen::Matrix<double, 9, 1>&, const Eigen::Matrix<double, 9, 1>&,
    const Eigen::Matrix<double, 9, 1>&, const BoundedAllocationOptions&);
extern template AllocationResult<5, 9> bounded_allocate<5, 9>(
    const Eigen::Matrix<double, 5, 9>&, const Eigen::Matrix<double, 5, 1>&,
    const Eigen::Matrix<double, 9, 1>&, const Eigen::Matrix<double, 9, 1>&,
    const Eigen::Matrix<double, 9, 1>&, const BoundedAllocationOptions&);

}  // namespace h2vtol
