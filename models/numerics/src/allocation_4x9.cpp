// The control allocators (allocation_impl.hpp) instantiated for 4 x 9 (see allocation.hpp).
#include "allocation_impl.hpp"

namespace h2vtol {

template AllocationResult<4, 9> bounded_allocate<4, 9>(
    const Eigen::Matrix<double, 4, 9>&, const Eigen::Matrix<double, 4, 1>&,
    const Eigen::Matrix<double, 9, 1>&, const Eigen::Matrix<double, 9, 1>&,
    const Eigen::Matrix<double, 9, 1>&, const BoundedAllocationOptions&);

}  // namespace h2vtol
