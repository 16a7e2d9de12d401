#pragma once
// Bad user input: an exception that carries where it came from (file, JSON path, SVG
// element). The apps turn it into one line on stderr and exit code 2.

#include <stdexcept>
#include <string>

namespace sc::geometry {

class InputError : public std::runtime_error {
 public:
  // source: a file name (or "<string>"); where: a JSON path "$.rods[0].material.EI", an SVG
  // element "path#3 attribute d", a line:column; may be empty.
  InputError(std::string source, std::string where, const std::string& what)
      : std::runtime_error(format(source, where, what)),
        source_(std::move(source)),
        where_(std::move(where)) {}

  const std::string& source() const { return source_; }
  const std::string& where() const { return where_; }

 private:
  static std::string format(const std::string& source, const std::string& where,
                            const std::string& what) {
    std::string message = source.empty() ? std::string("<input>") : source;
    if (!where.empty()) message += ": " + where;
    return message + ": " + what;
  }
  std::string source_;
  std::string where_;
};

// How the libraries report failure, one way each:
// - bad input (a file, a value, an option): InputError, above; options structs say what is
//   wrong with `std::string validate() const` (empty when valid) and the reader that knows
//   the file and path throws the InputError;
// - a run that cannot complete for numerical reasons (a step that fails at the smallest step
//   size, a factorisation that breaks down): NumericalFailure, naming what failed, where and
//   when. The apps exit 1;
// - an expected outcome that is not a failure (a fit that misses its tolerance, a contact
//   solve that fell back): a status in the result (FitStatus, ContactSolution), reported in
//   the run's notes and statistics.
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A number as a person writes it in a message: a whole number below 1e6 in full ("100000"),
// others with 4 significant digits, no trailing zeros and the exponent unpadded ("1e308",
// "0.3", "-2.5e-9", "inf"). Never the 300 digits of a double.
std::string readableNumber(double value);

}  // namespace sc::geometry
