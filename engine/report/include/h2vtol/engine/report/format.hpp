#pragma once
// Number formatting shared by the reports.
#include <string>

namespace h2vtol {

// printf into a std::string (the reports' number formatting; at most 1023 characters).
std::string format_printf(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace h2vtol
