#pragma once
// Errors for bad input. Models throw InputError from their validators, naming the field with the
// study path it has in a study file (e.g. "rotor.radius_m"), its value and the allowed range.
#include <stdexcept>
#include <string>

namespace h2vtol {

class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
};

}  // namespace h2vtol
