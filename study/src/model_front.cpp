#include "superclothoid/study/model_front.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

// Six significant digits, as the model-choice table has always carried.
std::string number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace

FrontFile modelFront(const SwingStudy& study, const std::string& generatedBy) {
  FrontFile file;
  file.generatedBy = generatedBy;
  file.length = study.options.scenario.length;
  file.gravityNumber = study.options.scenario.gravityNumber;
  file.duration = study.options.scenario.duration;
  file.referenceElements = study.options.referenceElements;
  file.timeStep = study.options.dt;
  for (const SwingPoint& p : study.points) {
    const double cost = study.cpuPerSimulatedSecond(p);
    if (p.variant != SwingVariant::Undamped || !std::isfinite(p.error) || !std::isfinite(cost))
      continue;
    file.front.push_back({p.model, p.elements, p.error, cost});
  }
  return file;
}

std::string modelFrontJson(const FrontFile& file) {
  std::ostringstream out;
  out << "{\n"
      << "  \"description\": \"The speed-accuracy front of the undamped swinging cantilever, "
         "measured by the comparison study: error = RMS centreline distance to the "
         "super-clothoid reference over L, cost = median thread CPU s per simulated s. "
         "chooseModel (pipeline/include/superclothoid/pipeline/model_choice.h) picks from it; the "
         "build compiles it into "
         "the tool.\",\n"
      << "  \"generated_by\": " << jsonString(file.generatedBy) << ",\n"
      << "  \"scenario\": {\"length_m\": " << number(file.length)
      << ", \"gravity_number\": " << number(file.gravityNumber)
      << ", \"duration_s\": " << number(file.duration)
      << ", \"reference_elements\": " << file.referenceElements << "},\n"
      << "  \"time_step_s\": " << number(file.timeStep) << ",\n"
      << "  \"front\": [";
  for (std::size_t i = 0; i < file.front.size(); ++i) {
    const FrontEntry& e = file.front[i];
    out << (i ? "," : "") << "\n    {\"model\": " << jsonString(std::string(rodModelName(e.model)))
        << ", \"elements\": " << e.elements << ", \"rms_error_over_L\": " << number(e.error)
        << ", \"cpu_per_simulated_s\": " << number(e.cpuPerSimulatedSecond) << "}";
  }
  out << "\n  ]\n}\n";
  return out.str();
}

}  // namespace sc::study
