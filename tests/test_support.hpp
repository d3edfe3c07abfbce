#pragma once
// Helpers shared by the model tests.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "h2vtol/models/error.hpp"

namespace h2vtol::test {

inline constexpr double kRelTight = 1e-12;  // relative tolerance where the math is exact
inline double rel(double expected) { return kRelTight * std::abs(expected); }

// Runs f and expects an InputError whose message names `field`.
template <class F>
void expect_input_error_naming(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one naming " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message '" << e.what() << "' does not name " << field;
  }
}

}  // namespace h2vtol::test
