// The control allocators (allocation_impl.hpp) instantiated for 5 x 6 (see allocation.hpp).
#include "allocation_impl.hpp"

namespace h2vtol {

template AllocationResult<5, 6> bounded_allocate<5, 6>(
    const Eigen::Matrix<double, 5, 6>&, const Eigen::Matrix<double, 5, 1>&,
    const Eigen::Matrix<double, 6, 1>&, const Eigen::Matrix<double, 6, 1>&,
    const Eigen::Matrix<double, 6, 1>&, const BoundedAllocationOptions&);

}  // namespace h2vtol
