// Messages of bad input (input_error.h).
#include "superclothoid/geometry/input_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sc::geometry {

std::string readableNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  if (std::abs(value) < 1e6 && std::floor(value) == value) {  // a count: every digit
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
    return buffer;
  }
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  std::string s = buffer;
  // "1e+308" -> "1e308", "2.5e-09" -> "2.5e-9".
  if (const auto e = s.find('e'); e != std::string::npos) {
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
    const bool negative = exponent[0] == '-';
    if (exponent[0] == '+' || exponent[0] == '-') exponent.erase(0, 1);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    s = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return s;
}

}  // namespace sc::geometry
