// The control allocators (allocation_impl.hpp) instantiated for 4 x 5 (see allocation.hpp).
#include "allocation_impl.hpp"

namespace h2vtol {

template Eigen::Matrix<double, 5, 1> pseudo_inverse_allocate<4, 5>(
    const Eigen::Matrix<double, 4, 5>&, const Eigen::Matrix<double, 4, 1>&);
template AllocationResult<4, 5> bounded_allocate<4, 5>(
    const Eigen::Matrix<double, 4, 5>&, const Eigen::Matrix<double, 4, 1>&,
    const Eigen::Matrix<double, 5, 1>&, const Eigen::Matrix<double, 5, 1>&,
    const Eigen::Matrix<double, 5, 1>&, const BoundedAllocationOptions&);

}  // namespace h2vtol
