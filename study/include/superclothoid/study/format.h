#pragma once
// How the study's report prints numbers. Every function returns "n/a" for a value that is
// not finite, except general(), which prints like std::ostream ("nan", "inf").

#include <string>

namespace sc::study {

std::string sci(double value, int digits = 2);    // 1.23e-04 (printf %.*e)
std::string fixed(double value, int digits = 2);  // 0.26 (printf %.*f)
std::string percent(double fraction);             // 0.00877 -> 0.877% (3 significant digits)
std::string milliseconds(double seconds);         // 0.0045 -> 4.5 ms (3 significant digits)
std::string general(double value);                // %g: what std::ostream prints by default

}  // namespace sc::study
