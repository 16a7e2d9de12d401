#pragma once
// RESULTS.md: the prose lives in one template (study/templates/RESULTS.md.in, embedded at
// build time); resultsValues() turns a run's numbers into the template's values, formatted
// (format.h); renderResults() fills the template with them.

#include <filesystem>
#include <string>
#include <string_view>

#include "superclothoid/study/study.h"
#include "superclothoid/study/template.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

// The text of study/templates/RESULTS.md.in.
std::string_view resultsTemplate();

// Every value the template names, from the results.
TemplateValues resultsValues(const StudyResults& results);

// The report. Throws std::invalid_argument when the template names a value resultsValues
// does not set.
std::string renderResults(const StudyResults& results,
                          std::string_view templateText = resultsTemplate());

// Writes dir/RESULTS.md. Throws std::runtime_error naming the file when it cannot be written.
void writeResults(const StudyResults& results, const std::filesystem::path& dir);

}  // namespace sc::study
