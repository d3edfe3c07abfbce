#pragma once
// Boost.Math policy for the hot loop: errors are reported by returning a value (inf or NaN,
// which the callers bound), never by throwing; computation stays in double (the default
// promotes to long double: several times slower, and emulated with less range under valgrind).
#include <boost/math/distributions/normal.hpp>
#include <boost/math/policies/policy.hpp>

namespace h2vtol::detail {

namespace bmp = boost::math::policies;
using FastPolicy =
    bmp::policy<bmp::domain_error<bmp::ignore_error>, bmp::pole_error<bmp::ignore_error>,
                bmp::overflow_error<bmp::ignore_error>, bmp::underflow_error<bmp::ignore_error>,
                bmp::evaluation_error<bmp::ignore_error>, bmp::rounding_error<bmp::ignore_error>,
                bmp::promote_float<false>, bmp::promote_double<false>>;
using StdNormal = boost::math::normal_distribution<double, FastPolicy>;

// Standard normal Phi and Phi^-1 in double.
inline double normal_cdf(double z) { return boost::math::cdf(StdNormal(), z); }
inline double normal_quantile(double p) { return boost::math::quantile(StdNormal(), p); }

}  // namespace h2vtol::detail
