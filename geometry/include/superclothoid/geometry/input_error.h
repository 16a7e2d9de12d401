#pragma once
// Bad user input: an exception that carries where it came from (file, JSON path, SVG
// element). The apps turn it into one line on stderr and exit code 2.

#include <stdexcept>
#include <string>

namespace sc {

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

}  // namespace sc
