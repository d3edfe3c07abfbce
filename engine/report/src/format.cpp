#include "h2vtol/engine/report/format.hpp"

#include <cstdarg>
#include <cstdio>

namespace h2vtol {

std::string format_printf(const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

}  // namespace h2vtol
