#pragma once
// Numbers in messages, written readably: at most 6 significant digits, exponent notation for
// large and small magnitudes (1e+308, not the 309 digits of std::to_string), "nan" and "inf"
// as such. For InputError messages and the limits (limits.h); io and apps use it too.

#include <string>

namespace sc::geometry {

// %g with 6 significant digits: 0.25, 1e+10, -3.14159, 1.79769e+308, inf.
std::string formatNumber(double value);

}  // namespace sc::geometry
