#pragma once
// Errors for bad input. Models throw InputError from their validators, naming the field with the
// study path it has in a study file (e.g. "rotor.radius_m"), its value and the allowed range.
#include <stdexcept>
#include <string>
#include <utility>

namespace h2vtol {

class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
  // `field`: the path of the field at fault ("rotor.radius_m"), which the message names too; the
  // study loader looks it up to say in which file and on which line the field was set.
  InputError(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}

  // The field at fault, "" when the error is not about one field.
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace h2vtol
