#pragma once
// The roles a drawn element can have (docs/FORMATS.md, Sketches): SVG data-role and the JSON
// sketch's "role" accept the same words.
#include <algorithm>
#include <iterator>
#include <string>

namespace sc::fitting {

inline constexpr const char* kSketchRoles[] = {"rod", "attached", "static", "loop", "hidden"};
inline constexpr const char* kSketchRolesText = "expected rod, attached, static, loop or hidden";

inline bool isSketchRole(const std::string& role) {
  return std::find(std::begin(kSketchRoles), std::end(kSketchRoles), role) !=
         std::end(kSketchRoles);
}

}  // namespace sc::fitting
