#include "superclothoid/study/format.h"

#include <cmath>
#include <cstdio>

namespace sc::study {

std::string sci(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*e", digits, value);
  return buffer;
}

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string percent(double fraction) {
  if (!std::isfinite(fraction)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g%%", 100.0 * fraction);
  return buffer;
}

std::string milliseconds(double seconds) {
  if (!std::isfinite(seconds)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g ms", 1e3 * seconds);
  return buffer;
}

std::string general(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

}  // namespace sc::study
