#include "superclothoid/geometry/number_format.h"

#include <cstdio>

namespace sc::geometry {

std::string formatNumber(double value) {
  char buffer[32];  // "%.6g" of any double: at most 13 characters
  const int n = std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return std::string(buffer, n > 0 ? static_cast<std::size_t>(n) : 0);
}

}  // namespace sc::geometry
